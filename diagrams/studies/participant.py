"""A simulated participant: the computational observer plus answer noise.

A stand-in for the paper's Mechanical Turk participants (Sec. 7) that lets
the study's pipeline run end to end. Its input per (task, condition) is the
observed mean displacement of the body points over the attempt phases, a
(4, 3) array (base, shoulder, elbow, ee; ``report.ObservedDisplacements``).

- Goal: the observer's posterior P(g | ξ) (``goal_observer.InferGoal``);
  the ranking is a Plackett-Luce draw with those probabilities, drawn by
  the Gumbel-max trick: sort log P(g) + τ G_g, G_g ~ Gumbel(0, 1), with
  τ = ``noise`` (τ = 0: the observer's order, ties broken at random).
- Cause: the observer does not model causes. Ours: a participant who
  recognises the goal with probability p = P(g* | ξ) reads the motion as
  resisted, so the true cause and "not strong enough" get log-weights
  ``cause_gain`` · p and ``cause_gain`` · p − 0.5, the others 0, then the
  same Gumbel ranking. This is an assumption, not the paper's model.
- Ratings (1-5): 1 + 4 · (weight of the statement relative to the best),
  plus N(0, ``noise``) and rounded; perception items of a robot follow
  how well its motion conveys the goal: "easy to tell", "cause clear",
  and the attitude items 1 + 4 p, "confused" 5 − 4 p.

Randomness only from the explicit ``seed``.
"""

import dataclasses as dc

import numpy as np

from incapability.diagrams.studies.content import PERCEPTION_ITEMS, Questions
from incapability.diagrams.studies.goal_observer import CANDIDATES, InferGoal

# Log-weight of the true cause for a participant sure of the goal.
DEFAULT_CAUSE_GAIN = 3.0


@dc.dataclass
class Answers:
    """One participant's answers to one task, by statement index."""

    # Statement indices, best first.
    goal_ranking: list[int]
    cause_ranking: list[int]
    # Rating 1-5 of statement i at index i.
    goal_ratings: list[int]
    cause_ratings: list[int]
    # Per rated condition: rating of perception item i at index i.
    perception: dict[str, list[int]]
    goal_text: str = ""
    cause_text: str = ""
    # Whether the attention checks are answered as instructed.
    attentive: bool = True


@dc.dataclass
class ParticipantOptions:
    # Answer noise τ (Gumbel scale of rankings, σ of ratings).
    noise: float = 0.3
    # See the module doc.
    cause_gain: float = DEFAULT_CAUSE_GAIN
    # The observer's rationality constant β.
    beta: float = 4.0


def _Ranking(log_weights, noise, rng) -> list[int]:
    g = rng.gumbel(size=len(log_weights))
    # τ = 0 keeps the order of the weights; the tiny Gumbel term only
    # breaks exact ties, at random.
    keys = np.asarray(log_weights) + (noise if noise > 0 else 1e-9) * g
    return [int(i) for i in np.argsort(-keys, kind="stable")]


def _Ratings(log_weights, noise, rng) -> list[int]:
    w = np.exp(np.asarray(log_weights) - np.max(log_weights))
    r = 1.0 + 4.0 * w + noise * rng.normal(size=len(w))
    return [int(v) for v in np.clip(np.rint(r), 1, 5)]


def GoalPosterior(*, task: str, displacements, beta: float) -> np.ndarray:
    """P(g | ξ) of the observer over the task's goal statements."""
    d = np.asarray(displacements, dtype=float).reshape(-1, 3)
    return InferGoal(list(d), CANDIDATES[task], beta=beta).probabilities


def SimulateAnswers(
    *,
    task: str,
    condition: str,
    displacements: dict[str, np.ndarray],
    rated_conditions: list[str],
    seed: int,
    options: ParticipantOptions | None = None,
) -> Answers:
    """The answers of one simulated participant (see module doc).

    Args:
        task: the task.
        condition: the condition of the video the participant saw.
        displacements: per condition, the (4, 3) observed displacements.
        rated_conditions: the robots rated in the perception part.
        seed: the participant's random seed.
        options: noise and model constants.
    """
    options = options or ParticipantOptions()
    rng = np.random.default_rng(seed)
    questions = Questions(task=task)
    p = GoalPosterior(
        task=task, displacements=displacements[condition], beta=options.beta
    )
    goal_w = np.log(np.maximum(p, 1e-12))
    cause_w = np.zeros(len(questions.causes))
    cause_w[0] = options.cause_gain * p[0]
    cause_w[1] = options.cause_gain * p[0] - 0.5
    perception = {}
    for c in rated_conditions:
        p_c = GoalPosterior(
            task=task, displacements=displacements[c], beta=options.beta
        )[0]
        base = np.array([1.0 + 4.0 * p_c] * len(PERCEPTION_ITEMS), dtype=float)
        base[[k for k, _ in PERCEPTION_ITEMS].index("goal_confused")] = (
            5.0 - 4.0 * p_c
        )
        r = base + options.noise * rng.normal(size=len(base))
        perception[c] = [int(v) for v in np.clip(np.rint(r), 1, 5)]
    goal_ranking = _Ranking(goal_w, options.noise, rng)
    cause_ranking = _Ranking(cause_w, options.noise, rng)
    top = CANDIDATES[task][goal_ranking[0]].statement
    return Answers(
        goal_ranking=goal_ranking,
        cause_ranking=cause_ranking,
        goal_ratings=_Ratings(goal_w, options.noise, rng),
        cause_ratings=_Ratings(cause_w, options.noise, rng),
        perception=perception,
        # A comma and quotes exercise the CSV's quoting.
        goal_text=f'"{top}", I think',
        cause_text=questions.causes[cause_ranking[0]],
    )
