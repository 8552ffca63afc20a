"""What a viewer reads, in one place: the words for each phase of a run,
the legend's entries and the colours of the aids.

Recordings (Meshcat), videos (VTK), plots and ``show`` all take their
captions, legend and colours from here, so that "repeat 2 of 3: backs off" in
a recording is the same words in a video and in a plot, and the marker
of x_f has one colour everywhere. The phase names are the sequencer's
(``systems/task_sequencing.py``: approach, task, plan, attempt_k,
rewind_k, hold, resumed); the paper's baseline (Sec. 6) rewinds and then
tries again, so its phases keep those names and its captions say
"backs off" and "tries again".

Colours: the markers are yellow (x_f, where the hand got stuck) and lime
(x_d, where it was going), each with a dark ring, so that neither is the
red, green or blue of a frame's axes nor disappears on the white-and-red
cup or the wooden shelf; the body-point arrows are purple (base), orange
(shoulder) and magenta (elbow); the ghost at ξ_0 is cyan.
"""

import dataclasses as dc

from incapability.models.scenario import Scenario
from incapability.systems.task_sequencing import (
    REACTING,
    ParsePhaseName,
    Phase,
    PhaseRecord,
)

# RGBA in [0, 1] of every aid; the pixel tests look for these colours.
COLOURS = {
    "x_f": (1.0, 0.82, 0.0, 1.0),
    "x_d": (0.55, 1.0, 0.15, 1.0),
    # The dark ring around both markers.
    "ring": (0.08, 0.08, 0.1, 1.0),
    "goal_arrow": (0.15, 0.15, 0.18, 0.9),
    "base": (0.55, 0.25, 0.9, 0.95),
    "shoulder": (1.0, 0.5, 0.0, 0.95),
    "elbow": (0.95, 0.2, 0.65, 0.95),
    # The end-effector's path in plots.
    "ee": (0.35, 0.35, 0.35, 1.0),
    "ghost": (0.0, 0.85, 0.9, 0.5),
    # A target the robot cannot reach (``show`` when IK fails).
    "unreachable": (0.85, 0.0, 0.85, 0.6),
}
# The frame axes of ``show`` (x, y, z): the convention, and no marker's.
AXIS_COLOURS = ((0.9, 0.1, 0.1), (0.1, 0.75, 0.1), (0.1, 0.2, 0.95))
# The body points an observer reads (paper Sec. 3), in order.
BODY_POINTS = ("base", "shoulder", "elbow")
# The labels of the two robots of a side-by-side view.
LABELS = {"attempt": "expressive attempt", "baseline": "repeated failure"}
# The shade behind each kind of phase in plots (RGB), light enough for
# black text on it.
PHASE_SHADES = {
    "approach": (0.93, 0.93, 0.93),
    "task": (0.85, 0.92, 1.0),
    "plan": (1.0, 0.93, 0.8),
    "attempt": (0.97, 0.78, 0.78),
    "rewind": (0.85, 0.94, 0.83),
    "hold": (0.95, 0.95, 0.95),
    "resumed": (0.9, 0.9, 1.0),
}


def Rgb(name: str) -> tuple[float, float, float]:
    """The RGB of the aid ``name`` in [0, 1]."""
    return tuple(COLOURS[name][:3])


def Rgb255(name: str) -> tuple[int, int, int]:
    """The RGB of the aid ``name`` in 0 … 255."""
    return tuple(round(255 * v) for v in COLOURS[name][:3])


@dc.dataclass(frozen=True)
class LegendEntry:
    """One swatch of a legend: its colour (RGB in [0, 1]) and words."""

    rgb: tuple[float, float, float]
    text: str
    # Drawn as a ring (a marker) rather than a bar (an arrow).
    marker: bool = False


def Legend(
    *, goal: bool = True, ghost: bool = True, body_arrows: bool = True
) -> list[LegendEntry]:
    """The legend of the aids shown: one entry per marker and per arrow
    colour, each saying what it means."""
    entries = []
    if goal:
        entries += [
            LegendEntry(Rgb("x_f"), "x_f: where the hand got stuck", True),
            LegendEntry(Rgb("x_d"), "x_d: where it was going", True),
        ]
    if ghost:
        entries.append(LegendEntry(Rgb("ghost"), "ghost: pose each try starts"))
    if body_arrows:
        entries += [
            LegendEntry(Rgb(b), f"{b} motion in a try") for b in BODY_POINTS
        ]
    return entries


def Title(scenario: Scenario) -> str:
    """The title line of a recording or a video."""
    return f"{scenario.name}: the robot tries to {scenario.attempt}"


def Subtitle(scenario: Scenario, *, capable: bool = False) -> str:
    """Why it cannot (or that it can, in the capable variant)."""
    if capable:
        return "The capable variant: the same motion succeeds."
    return f"It cannot: {scenario.reason}."


def _Record(phase) -> PhaseRecord:
    """A PhaseRecord, or one from a log's {"name", "start", "end"}."""
    if isinstance(phase, dict):
        return PhaseRecord.FromName(
            phase["name"], float(phase["start"]), float(phase["end"])
        )
    return phase


def Reacted(phases) -> bool:
    """Whether a run reacted: it had a plan, attempt or rewind phase."""
    return any(_Record(p).kind in (Phase.PLAN, *REACTING) for p in phases)


def PhaseText(
    name: str,
    scenario: Scenario,
    *,
    repetitions: int,
    baseline: bool,
    reacted: bool = True,
) -> str:
    """What the phase ``name`` (as a log writes it: ``attempt_2``) shows, in
    words (the caption of recordings and videos)."""
    kind, k = ParsePhaseName(name)
    body = scenario.task_object.body
    # An attempt and its rewind share a prefix, so that "attempt 2 of 3"
    # stays on screen for the whole cycle (long enough to read) while the
    # suffix names the part being played.
    cycle = f"{'repeat' if baseline else 'attempt'} {k} of {repetitions}"
    return {
        Phase.APPROACH: f"reaching for the {body}",
        Phase.TASK: f"trying to {scenario.attempt}",
        Phase.PLAN: f"stuck: {scenario.reason}",
        Phase.ATTEMPT: (f"{cycle}: {'tries again' if baseline else 'trying'}"),
        Phase.REWIND: (f"{cycle}: {'backs off' if baseline else 'rewinding'}"),
        Phase.RESUMED: f"the {body} gave way: finishing the task",
        Phase.HOLD: (
            f"gives up: {scenario.reason}" if reacted else "task done"
        ),
    }[kind]


def ShortPhaseText(name: str, *, baseline: bool) -> str:
    """A short label of a phase for a plot's timeline ("try 1", "back 1"),
    explained by ``ShortPhaseLegend``."""
    kind, k = ParsePhaseName(name)
    short = {
        Phase.APPROACH: "reach",
        Phase.TASK: "task",
        Phase.PLAN: "stuck",
        Phase.ATTEMPT: "again" if baseline else "try",
        Phase.REWIND: "back",
        Phase.HOLD: "stop",
        Phase.RESUMED: "go",
    }[kind]
    return f"{short} {k}" if kind.repeated else short


def ShortPhaseLegend(*, baseline: bool) -> str:
    """What the short labels of ``ShortPhaseText`` mean."""
    attempt = (
        "again k: tries again" if baseline else "try k: expressive attempt k"
    )
    return (
        f"reach: reaching, task: the task motion, stuck: stuck and planning, "
        f"{attempt}, back k: backs off (rewind) k, stop: gives up"
    )


@dc.dataclass
class PhaseCaption:
    """A caption shown while start ≤ t < end (run time, s)."""

    start: float
    end: float
    text: str
    # The phase it names ("attempt_2").
    phase: str


def PhaseCaptions(
    phases, scenario: Scenario, *, baseline: bool
) -> list[PhaseCaption]:
    """One caption per phase of a run (``phases``: PhaseRecords or the
    log's dicts), in run time; the last hold of a reaction says why the
    robot stopped, that of a run without one that it is done."""
    phases = [_Record(p) for p in phases]
    repetitions = sum(p.kind is Phase.ATTEMPT for p in phases)
    reacted = Reacted(phases)
    return [
        PhaseCaption(
            float(p.start),
            float(p.end),
            PhaseText(
                p.name,
                scenario,
                repetitions=repetitions,
                baseline=baseline,
                reacted=reacted,
            ),
            p.name,
        )
        for p in phases
    ]
