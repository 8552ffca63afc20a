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

What the participant sees (``VideoEvidence``): the motion of the robot's
body, from the run's log (the observed displacements of the attempt
phases, the same motion the video shows), and whatever the decoded video
frames show besides: if they carry the x_f (yellow) and x_d (lime) marker
discs of ``study make --aids``, the participant reads the goal from the
picture as a person would, the direction from the x_f disc to the x_d
one, and scores each candidate goal by the cosine between that picture
direction and the candidate's directions projected through the video's
camera (``MarkerScores``). The scores add to the observer's,
s_g = s_g(ξ) + ``marker_weight`` · cos_g, so with the aids on every
condition reads its goal off the markers (a ceiling), and with them off
only the motion informs. It never reads the captions' text or the
condition's name.

Randomness only from the explicit ``seed``.
"""

import dataclasses as dc

import numpy as np

from incapability.diagrams.outputs.vocabulary import Rgb255
from incapability.diagrams.studies.content import PERCEPTION_ITEMS, Questions
from incapability.diagrams.studies.goal_observer import (
    CANDIDATES,
    DEFAULT_VISIBLE,
    Score,
)

# The marker colours of ``outputs/video.py`` (the shared vocabulary's x_f
# and x_d) and how far a decoded pixel may be from them, per channel.
MARKER_RGB = {"x_f": Rgb255("x_f"), "x_d": Rgb255("x_d")}
MARKER_TOLERANCE = 50
# Pixels of a colour in a frame for a marker to count as seen.
MARKER_MIN_PIXELS = 3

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
    # Weight of what the markers show against the motion (module doc).
    marker_weight: float = 2.0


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


def GoalPosterior(
    *, task: str, displacements, beta: float, marker_scores=None
) -> np.ndarray:
    """P(g | ξ) ∝ exp(β s_g) over the task's goal statements: the
    observer's scores of the mean body displacement (goal_observer), plus
    ``marker_scores`` (already weighted) when the video showed markers."""
    d = np.asarray(displacements, dtype=float).reshape(-1, 3)
    m = d.mean(axis=0)
    scores = np.array([Score(m, c, DEFAULT_VISIBLE) for c in CANDIDATES[task]])
    if marker_scores is not None:
        scores = scores + np.asarray(marker_scores, dtype=float)
    p = np.exp(beta * (scores - scores.max()))
    return p / p.sum()


# The legend band of ``outputs/video.py``: full-width rows of this colour
# at the bottom of the picture, whose swatches are not the scene's markers.
LEGEND_RGB, LEGEND_SHARE = (20, 20, 20), 0.4


def SceneRows(frame) -> int:
    """The number of rows above the video's legend band (all of them when
    there is none): a person reads the markers in the scene, not the
    legend's swatches."""
    near = np.abs(frame.astype(int) - np.asarray(LEGEND_RGB)).max(axis=-1)
    dark = (near < MARKER_TOLERANCE).mean(axis=1) >= LEGEND_SHARE
    rows = len(dark)
    while rows > 0 and dark[rows - 1]:
        rows -= 1
    return rows


def MarkerPixels(frame, rgb) -> np.ndarray:
    """(u, v) of the pixels of ``frame`` (h, w, 3) within the tolerance of
    ``rgb``, above the legend band."""
    frame = frame[: SceneRows(frame)]
    near = np.abs(frame.astype(int) - np.asarray(rgb)).max(axis=-1)
    v, u = np.nonzero(near < MARKER_TOLERANCE)
    return np.stack([u, v], axis=1).astype(float)


def ReadMarkers(frames) -> tuple[np.ndarray, np.ndarray] | None:
    """The picture positions (u, v) of the x_f and the x_d disc, the
    mean over the frames that show both; None if no frame does."""
    seen = {k: [] for k in MARKER_RGB}
    for frame in frames:
        pixels = {k: MarkerPixels(frame, rgb) for k, rgb in MARKER_RGB.items()}
        if all(len(p) >= MARKER_MIN_PIXELS for p in pixels.values()):
            for k, p in pixels.items():
                seen[k].append(p.mean(axis=0))
    if not seen["x_f"]:
        return None
    return np.mean(seen["x_f"], axis=0), np.mean(seen["x_d"], axis=0)


def MarkerScores(*, task, markers, project, x_f, weight) -> np.ndarray:
    """weight · max_d (shown_d · seen) / (|seen| L) per candidate: seen is
    the picture direction x_f → x_d, shown_d the picture of a 0.1 m step
    from x_f along the candidate's direction d (``project``: world point →
    (u, v) or None), L the longest shown_d of the task, so a direction
    along the line of sight (seen foreshortened) scores little; 0 for a
    candidate without directions."""
    uv_f, uv_d = markers
    seen = np.asarray(uv_d) - np.asarray(uv_f)
    x_f = np.asarray(x_f, dtype=float)
    origin = project(x_f)
    shown = []
    for c in CANDIDATES[task]:
        vectors = []
        for d in c.directions:
            tip = project(x_f + 0.1 * np.asarray(d))
            if origin is not None and tip is not None:
                vectors.append(np.asarray(tip) - np.asarray(origin))
        shown.append(vectors)
    longest = max((np.linalg.norm(v) for vs in shown for v in vs), default=0)
    if np.linalg.norm(seen) < 1e-9 or longest < 1e-9:
        return np.zeros(len(CANDIDATES[task]))
    scale = np.linalg.norm(seen) * longest
    return np.array(
        [
            weight * max([float(v @ seen) / scale for v in vs] + [0.0])
            for vs in shown
        ]
    )


def VideoEvidence(*, task, run, scenario, frames, weight) -> dict:
    """What a participant takes from one video: the body displacements of
    its run (``report.ObservedDisplacements``; a ReactionRun, simulated or
    read with ``LoadReactionRun``) and, if the
    frames show markers, their weighted scores (module doc)."""
    from pydrake.systems.sensors import CameraInfo

    from incapability.diagrams.outputs.camera import CameraPose
    from incapability.diagrams.outputs.video import FOV_Y, LookAt, Project
    from incapability.diagrams.studies.report import ObservedDisplacements

    frames = list(frames)
    markers = ReadMarkers(frames)
    scores = None
    if markers is not None:
        h, w = frames[0].shape[:2]
        info = CameraInfo(w, h, FOV_Y)
        X_WC = LookAt(*CameraPose(scenario))
        x_f = run.FailurePoint()
        scores = MarkerScores(
            task=task,
            markers=markers,
            project=lambda p: Project(info, X_WC, p),
            x_f=x_f,
            weight=weight,
        )
    return dict(
        displacements=ObservedDisplacements(run),
        marker_scores=scores,
    )


def SimulateAnswers(
    *,
    task: str,
    condition: str,
    displacements: dict[str, np.ndarray],
    rated_conditions: list[str],
    seed: int,
    options: ParticipantOptions | None = None,
    marker_scores: dict | None = None,
) -> Answers:
    """The answers of one simulated participant (see module doc).

    Args:
        task: the task.
        condition: the condition of the video the participant saw.
        displacements: per condition, the (4, 3) observed displacements.
        rated_conditions: the robots rated in the perception part.
        seed: the participant's random seed.
        options: noise and model constants.
        marker_scores: per condition, ``VideoEvidence``'s marker scores
            (None or absent: its video showed no markers).
    """
    marker_scores = marker_scores or {}
    options = options or ParticipantOptions()
    rng = np.random.default_rng(seed)
    questions = Questions(task=task)
    p = GoalPosterior(
        task=task,
        displacements=displacements[condition],
        beta=options.beta,
        marker_scores=marker_scores.get(condition),
    )
    goal_w = np.log(np.maximum(p, 1e-12))
    cause_w = np.zeros(len(questions.causes))
    cause_w[0] = options.cause_gain * p[0]
    cause_w[1] = options.cause_gain * p[0] - 0.5
    perception = {}
    for c in rated_conditions:
        p_c = GoalPosterior(
            task=task,
            displacements=displacements[c],
            beta=options.beta,
            marker_scores=marker_scores.get(c),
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
