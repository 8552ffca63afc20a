"""A legibility observer: which goal does a motion, as seen so far, reach for?

Beside the direction observer (goal_observer), the model of Dragan and
Srinivasa ("Generating Legible Motion", RSS 2013; "Legibility and
Predictability of Robot Motion", HRI 2013): an observer who assumes the
robot moves efficiently toward its goal G infers

    P(G | ξ_{S→Q}) ∝ exp(−C(ξ_{S→Q}) − V_G(Q)) / exp(−V_G(S)) · P(G),

with C the cost of the motion seen from its start S to the current point Q
and V_G(x) the cost of the cheapest motion from x to G. A motion that
spends its cost approaching G keeps −C − V_G(Q) + V_G(S) near 0 for G and
makes it negative for every other goal. C is common to all goals, so at
one instant P depends on S and Q only; the path counts through the
legibility of the motion, Σ_t P(G | ξ_{S→ξ_t}) f(t) / Σ_t f(t) with
f(t) = K − t (``Legibility``).

What the observer sees is the mean of the body points (base, shoulder,
elbow, end-effector), as the direction observer does; the cost is path
length in units of the task's reach L = |x_d − x_f|, scaled by the
rationality β: C(ξ) = β Σ ||p_{i+1} − p_i|| / L, V_G(x) = β ||G − x|| / L.
Each candidate statement of the study (goal_observer.CANDIDATES, the paper's
Table 1 plus the correct goal) is read as goals G = S + L d for its
directions d ("knock over the cup": sideways, either way), and as G = S for
a statement that implies no motion ("sense the handle"); a statement's
prior P is split equally among its goals, and its probability is the sum
over them.

Limits, as for the direction observer: it sees the body points' path only,
not timing, contact or the object, and the goals are our reading of
Table 1. Path length is Dragan and Srinivasa's simplest cost; they also use
the integral of squared velocity, which would weigh speed, which a
planner's knots do not have.
"""

import numpy as np

from incapability.diagrams.studies.goal_observer import Candidate, Inference

# Rationality β (per reach L of path length).
DEFAULT_BETA = 4.0


def CandidateGoals(
    start: np.ndarray, candidate: Candidate, reach: float
) -> list[np.ndarray]:
    """The goal points of a statement: S + L d per direction d, or S."""
    start = np.asarray(start, dtype=float)
    if not candidate.directions:
        return [start]
    return [
        start + reach * np.asarray(d, float) / np.linalg.norm(d)
        for d in candidate.directions
    ]


def PathLength(path: np.ndarray) -> float:
    path = np.asarray(path, dtype=float)
    return float(np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1)))


def _Posterior(start, current, candidates, reach, beta) -> np.ndarray:
    """P(statement | a motion from start to current). The cost of the
    motion seen, C(ξ_{S→Q}), is the same for every goal and cancels in the
    normalization: at one instant only S and Q matter (the path enters
    through Legibility)."""
    logs = []
    for c in candidates:
        goals = CandidateGoals(start, c, reach)
        terms = [
            -beta * np.linalg.norm(g - current) / reach
            + beta * np.linalg.norm(g - start) / reach
            - np.log(len(goals))
            for g in goals
        ]
        top = max(terms)
        logs.append(top + np.log(np.sum(np.exp(np.subtract(terms, top)))))
    logs = np.array(logs)
    p = np.exp(logs - logs.max())
    return p / p.sum()


def _Checked(path, reach) -> np.ndarray:
    path = np.asarray(path, dtype=float)
    if path.ndim != 2 or path.shape[1] != 3 or len(path) < 1:
        raise ValueError(f"path: expected (K, 3) positions, got {path.shape}")
    if not reach > 0:
        raise ValueError(f"reach: expected a positive length, got {reach}")
    return path


def _Inference(statements, p) -> Inference:
    # Ties get the worst rank among them (as the direction observer).
    ranks = np.array([int(np.sum(p >= p_i - 1e-12)) for p_i in p])
    return Inference(statements, p, ranks)


def InferGoalFromPath(
    path: np.ndarray,
    candidates: list[Candidate],
    *,
    reach: float,
    beta: float = DEFAULT_BETA,
) -> Inference:
    """P(statement | the path so far), (K, 3) world positions of the seen
    point from its start S = path[0] to Q = path[-1] (see module doc)."""
    path = _Checked(path, reach)
    p = _Posterior(path[0], path[-1], candidates, reach, beta)
    return _Inference([c.statement for c in candidates], p)


def Legibility(
    path: np.ndarray,
    candidates: list[Candidate],
    *,
    reach: float,
    beta: float = DEFAULT_BETA,
) -> Inference:
    """Dragan and Srinivasa's legibility of the path for each statement:
    Σ_t P(statement | ξ_{S→ξ_t}) f(t) / Σ_t f(t) over the points after the
    start, with f(t) = K − t (what is seen early counts more); the
    "probabilities" of the result are these scores, normalized."""
    path = _Checked(path, reach)
    K = len(path)
    if K < 2:
        return InferGoalFromPath(path, candidates, reach=reach, beta=beta)
    weights = np.arange(K - 1, 0, -1, dtype=float)
    scores = (
        sum(
            w * _Posterior(path[0], path[t], candidates, reach, beta)
            for t, w in zip(range(1, K), weights, strict=True)
        )
        / weights.sum()
    )
    return _Inference([c.statement for c in candidates], scores)


def SeenPath(point_paths: dict[str, np.ndarray]) -> np.ndarray:
    """The mean of the body points' paths ({b: (K, 3)}): what is seen."""
    return np.mean(np.asarray(list(point_paths.values()), float), axis=0)
