"""A computational observer of goals: which task does a motion express?

A stand-in for the paper's participants (Sec. 7), in the spirit of
Dragan and colleagues' legibility model: an observer who sees the body
points move and assumes the robot is approximately rational scores each
candidate goal by how well the motion matches the motion the goal implies:

    P(g | ξ) ∝ exp(β s_g(ξ)),
    s_g(ξ) = v(|m|) · max_{d ∈ D_g} cos(m, d),    v(a) = min(a / a_0, 1),

where m is the mean displacement of the body points (base, shoulder, elbow
and end-effector) over the motion, D_g the directions of candidate g (an
empty set, "no intended motion", scores 0), β the rationality constant and
a_0 the displacement an observer needs to see a direction. A motion that
does not move gives every candidate the score 0: a uniform posterior.

Limits: it sees directions only, not speed, timing, repetition, contact or
the object; a human also reads the cause, which this model does not. The
candidates' directions are our reading of the paper's Table 1.
"""

import dataclasses as dc

import numpy as np

# Rationality constant β of the observer.
DEFAULT_BETA = 4.0
# Mean body-point displacement at which a direction is plainly visible, m.
DEFAULT_VISIBLE = 0.05

X, Y, Z = np.eye(3)


@dc.dataclass
class Candidate:
    """A goal statement and the end-effector motions it implies (world
    frame, robot at q_s: x forward, y left, z up)."""

    statement: str
    directions: list[np.ndarray] = dc.field(default_factory=list)


# Table 1 of the paper (the incorrect statements) plus the correct goal,
# which comes first.
CANDIDATES: dict[str, list[Candidate]] = {
    "lift": [
        Candidate("lift the cup", [Z]),
        Candidate("push the cup", [X]),
        Candidate("pull the cup", [-X]),
        Candidate("knock over the cup", [Y, -Y]),
    ],
    "pull": [
        Candidate("pull the cabinet door open", [-X]),
        Candidate("slide the cabinet door sideways", [Y, -Y]),
        Candidate("sense the cabinet handle", []),
        Candidate("push the cabinet away", [X]),
    ],
    "pull_down": [
        Candidate("turn the door handle down", [-Z]),
        Candidate("sense the door handle", []),
        Candidate("prevent someone opening the door from the other side", [Z]),
        Candidate("remove the door handle", [-X]),
    ],
    "push": [
        Candidate("push the box", [X]),
        Candidate("sense the box", []),
        Candidate("stroke the box", [Y, -Y]),
        Candidate("knock on the box", [Z, -Z]),
    ],
    "push_sideways": [
        Candidate("push the shelf sideways", [Y]),
        Candidate("sense the shelf", []),
        Candidate("lift the shelf", [Z]),
        Candidate("knock on the shelf", [X]),
    ],
}


@dc.dataclass
class Inference:
    """The observer's posterior over the candidates."""

    statements: list[str]
    probabilities: np.ndarray
    # 1 = most probable; tied candidates all get the worst of their ranks.
    ranks: np.ndarray

    def top(self) -> str:
        return self.statements[int(np.argmax(self.probabilities))]


def Score(mean_motion, candidate: Candidate, visible=DEFAULT_VISIBLE) -> float:
    m = np.asarray(mean_motion, dtype=float)
    a = float(np.linalg.norm(m))
    if not candidate.directions or a < 1e-9:
        return 0.0
    cos = max(
        float(m @ d) / (a * np.linalg.norm(d)) for d in candidate.directions
    )
    return min(a / visible, 1.0) * cos


def InferGoal(
    displacements: dict[str, np.ndarray] | list[np.ndarray],
    candidates: list[Candidate],
    *,
    beta: float = DEFAULT_BETA,
    visible: float = DEFAULT_VISIBLE,
) -> Inference:
    """P(g | ξ) from the body points' displacements (see module doc)."""
    values = (
        list(displacements.values())
        if isinstance(displacements, dict)
        else list(displacements)
    )
    m = np.mean(np.asarray(values, dtype=float), axis=0)
    scores = np.array([Score(m, c, visible) for c in candidates])
    p = np.exp(beta * (scores - scores.max()))
    p /= p.sum()
    # Ties get the worst rank among them: a motion that says nothing ranks
    # no candidate first.
    ranks = np.array([int(np.sum(p >= p_i - 1e-12)) for p_i in p])
    return Inference([c.statement for c in candidates], p, ranks)
