"""The phases of a task and of the reaction to its failure, as pure data.

The robot approaches x_f, does the task toward x_d, and if it gets stuck:
plans, then attempts (Fast) and rewinds (Moderate) N times, then holds at
ξ_0 (paper Sec. 3 "Overall Attempt", Sec. 5–6). The repeated-failure
baseline (paper Sec. 7) instead rewinds back along its approach at Moderate
and moves to ξ_0 again at Fast, N times. If the object gives way, the robot
resumes the task.
"""

import dataclasses as dc
import enum

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from incapability.models import InputError
from incapability.models.robot import FollowMimics
from incapability.models.yaml_input import OneOf, Range
from incapability.systems.reaction_planning import AttemptPlan
from incapability.systems.timing import (
    SPEED_NAMES,
    Hold,
    SpeedSettings,
    TimeScaledPath,
)

BASELINES = ("repeated-failure",)
# A re-planned ξ_0 within this of the command (every joint, rad or m) is
# where the command already is: the measured configuration it is planned
# from lags the command by the joints' tracking error (a few mrad).
SAME_XI_0 = 0.01


@dc.dataclass
class SequencerOptions:
    """Timing and repetition of the reaction."""

    # Number of attempt–rewind repetitions N.
    repetitions: int = dc.field(default=3, metadata=Range(1, 100))
    # Speed of the attempt (paper: fast).
    attempt_speed: str = dc.field(default="fast", metadata=OneOf(SPEED_NAMES))
    # Speed of the rewind (paper: moderate).
    rewind_speed: str = dc.field(
        default="moderate", metadata=OneOf(SPEED_NAMES)
    )
    # The named speeds.
    speeds: SpeedSettings = dc.field(default_factory=SpeedSettings)
    # None (the expressive attempt) or "repeated-failure".
    baseline: str | None = dc.field(default=None, metadata=OneOf(BASELINES))
    # Re-plan from the measured state before each repetition.
    replan: bool = True
    # Time to close the gripper at x_f, s.
    grasp_time: float = dc.field(default=0.5, metadata=Range(0.0, 60.0))
    # Shortest motion segment, s.
    min_duration: float = dc.field(default=0.2, metadata=Range(1e-3, 60.0))


@dc.dataclass
class NominalTask:
    """The configurations of the nominal task (robot positions)."""

    # Start configuration q_s.
    q_s: np.ndarray
    # Pre-contact configuration (tool at x_f + approach_offset).
    q_pre: np.ndarray
    # Configuration at x_f, gripper open.
    q_f: np.ndarray
    # Configuration at x_d (the task done), gripper closed.
    q_goal: np.ndarray
    # Indices of the driving gripper positions, and their open and acting
    # values.
    fingers: list[int]
    gripper_open: float
    gripper_command: float
    # Mimic joints (follower, driver, ratio, offset position indices): a
    # follower is set to ratio · q[driver] + offset with the fingers.
    mimics: list[tuple[int, int, float, float]] = dc.field(default_factory=list)
    # Per finger, the sign and offset of q_finger = offset + sign · value
    # (GripperSpec.signs, .offsets); empty: +1 and 0.
    finger_signs: list[float] = dc.field(default_factory=list)
    finger_offsets: list[float] = dc.field(default_factory=list)

    def _Gripper(self, q, value) -> np.ndarray:
        q = np.array(q, dtype=float)
        n = len(self.fingers)
        signs = np.asarray(self.finger_signs or [1.0] * n, dtype=float)
        offsets = np.asarray(self.finger_offsets or [0.0] * n, dtype=float)
        q[self.fingers] = offsets + signs * value
        return FollowMimics(q, self.mimics)

    def Closed(self, q) -> np.ndarray:
        return self._Gripper(q, self.gripper_command)

    def Opened(self, q) -> np.ndarray:
        return self._Gripper(q, self.gripper_open)


class Phase(enum.Enum):
    """The kinds of phase (the value is the name a log writes; an attempt
    and a rewind carry their repetition k beside it: ``attempt_k``)."""

    APPROACH = "approach"
    TASK = "task"
    PLAN = "plan"
    ATTEMPT = "attempt"
    REWIND = "rewind"
    HOLD = "hold"
    RESUMED = "resumed"

    @property
    def repeated(self) -> bool:
        """Whether phases of this kind are numbered by repetition."""
        return self in (Phase.ATTEMPT, Phase.REWIND)


# The phases of the reaction proper.
REACTING = (Phase.ATTEMPT, Phase.REWIND)


def PhaseName(kind: Phase, repetition: int = 0) -> str:
    """The name a log writes: ``attempt_2``, ``hold``."""
    return f"{kind.value}_{repetition}" if kind.repeated else kind.value


def ParsePhaseName(name: str) -> tuple[Phase, int]:
    """(kind, repetition) of a logged phase name (PhaseName's inverse);
    InputError for a name that is none."""
    kind, _, k = name.partition("_")
    try:
        phase = Phase(kind)
    except ValueError:
        raise InputError(
            f"unknown phase {name!r}: expected one of "
            f"{', '.join(p.value for p in Phase)} (attempt and rewind with "
            "_k)"
        ) from None
    if phase.repeated != bool(k) or (k and not k.isdigit()):
        raise InputError(
            f"phase {name!r}: attempt and rewind carry their repetition "
            "(attempt_2), the others none"
        )
    return phase, int(k) if k else 0


@dc.dataclass(frozen=True)
class PhaseRecord:
    """One phase of a run: its kind, repetition (attempts and rewinds;
    0 otherwise) and time span, s (``end`` None while it lasts)."""

    kind: Phase
    start: float
    end: float | None = None
    repetition: int = 0

    @property
    def name(self) -> str:
        return PhaseName(self.kind, self.repetition)

    @classmethod
    def FromName(cls, name: str, start: float, end: float | None = None):
        """The record of a logged phase name (``attempt_2``)."""
        kind, repetition = ParsePhaseName(name)
        return cls(kind, start, end, repetition)


def BaselineRewindKnots(nominal: NominalTask, xi_0) -> np.ndarray:
    """Back along the approach: open the gripper at ξ_0, then retrace the
    approach's last segment (q_f → q_pre) backwards."""
    q = np.asarray(xi_0, dtype=float)
    return np.array(
        [
            nominal.Closed(q),
            nominal.Opened(q),
            nominal.Opened(nominal.q_f),
            nominal.Opened(nominal.q_pre),
        ]
    )


def ValidateSequencerOptions(options: SequencerOptions):
    if options.repetitions < 1:
        raise InputError(
            f"repetitions: expected at least 1, got {options.repetitions}"
        )
    options.speeds.fraction(options.attempt_speed)
    options.speeds.fraction(options.rewind_speed)
    if options.baseline is not None and options.baseline not in BASELINES:
        raise InputError(
            f"unknown baseline {options.baseline!r}: expected one of "
            f"{', '.join(BASELINES)}"
        )
    for name in ("slow", "moderate", "fast"):
        value = getattr(options.speeds, name)
        if not 0 < value <= 1:
            raise InputError(
                f"speeds.{name}: expected a fraction of the velocity limits "
                f"in (0, 1], got {value}"
            )


# --- The sequencer's state machine, as a pure function ----------------------


@dc.dataclass(frozen=True)
class SequencerState:
    """The sequencer's abstract state (frozen: a transition builds the next
    one with dataclasses.replace)."""

    # The current phase's kind (its repetition is ``repetition``).
    kind: Phase
    # The current command, in absolute time.
    trajectory: PiecewisePolynomial
    # Repetition k of attempt_k / rewind_k (0 before the first).
    repetition: int = 0
    # The plan being played and its knots (None before any).
    plan: AttemptPlan | None = None
    knots: np.ndarray | None = None
    # What the sequencer asks the planner for (a repetition number).
    replan_request: int = 0
    # Phase to start when the current trajectory ends (after a transition).
    next_phase: Phase | None = None
    # Whether the reaction plays the repeated-failure baseline.
    baseline: bool = False
    # The phases so far, the last one lasting (a new list at each change).
    log: list[PhaseRecord] = dc.field(default_factory=list)

    @property
    def phase(self) -> str:
        """The current phase's name (``attempt_2``), as a log writes it."""
        return PhaseName(
            self.kind, self.repetition if self.kind.repeated else 0
        )

    def __deepcopy__(self, memo):
        # Frozen, and its arrays and trajectory are never changed in place
        # (updates build new values), so the copies Drake makes of abstract
        # state need not copy it (deep copies were a quarter of a run's
        # wall time).
        return self


@dc.dataclass
class SequencerInputs:
    """What the sequencer reads at an update."""

    time: float
    # Whether the detector says the task is stuck.
    stuck: bool
    # The planner's latest plan (plan_id 0: none yet).
    plan: AttemptPlan
    # The measured robot configuration.
    q: np.ndarray


class Sequencing:
    """The sequencer's fixed data: the task, the options and how a motion
    through knots is timed (TimeScaledPath at a named speed)."""

    def __init__(self, nominal: NominalTask, velocity_limits, options):
        self.nominal = nominal
        self.options = options
        self._limits = np.asarray(velocity_limits, dtype=float)

    def Path(self, knots, speed: str, t0: float) -> PiecewisePolynomial:
        return TimeScaledPath(
            knots,
            self._limits,
            self.options.speeds.fraction(speed),
            t0=t0,
            min_duration=self.options.min_duration,
        )

    def PathLasting(self, knots, duration: float, t0: float):
        """The path through ``knots`` stretched to last ``duration`` (or as
        long as the velocity limits need, if that is longer)."""
        path = TimeScaledPath(
            knots,
            self._limits,
            1.0,
            t0=0.0,
            min_duration=self.options.min_duration,
        )
        path.ScaleTime(max(duration, path.end_time()) / path.end_time())
        path.shiftRight(t0)
        return path

    def Closed(self, knots) -> np.ndarray:
        """Plan knots with the gripper commanded closed (the planner keeps
        the fingers where they were measured)."""
        n = len(self.nominal.q_s)
        return np.array([self.nominal.Closed(q) for q in knots]).reshape(-1, n)

    def InitialState(self) -> SequencerState:
        """The approach (q_s → q_pre → q_f), then the gripper closes."""
        n = self.nominal
        approach = self.Path(
            [n.Opened(n.q_s), n.Opened(n.q_pre), n.Opened(n.q_f)],
            "moderate",
            0.0,
        )
        t = approach.end_time()
        approach.ConcatenateInTime(
            PiecewisePolynomial.FirstOrderHold(
                [t, t + self.options.grasp_time],
                np.stack([n.Opened(n.q_f), n.Closed(n.q_f)], axis=1),
            )
        )
        return SequencerState(
            kind=Phase.APPROACH,
            trajectory=approach,
            log=[PhaseRecord(Phase.APPROACH, 0.0)],
        )


def Commanded(s: SequencerState, t: float) -> np.ndarray:
    """The commanded configuration at time t (clamped to the trajectory)."""
    traj = s.trajectory
    return traj.value(min(max(t, traj.start_time()), traj.end_time())).ravel()


def _Enter(
    s: SequencerState, kind: Phase, trajectory, t: float, **fields
) -> SequencerState:
    """``s`` in a new phase of ``kind`` from time t (its repetition is
    ``s.repetition``, or the one in ``fields``)."""
    s = dc.replace(s, kind=kind, trajectory=trajectory, **fields)
    k = s.repetition if kind.repeated else 0
    return dc.replace(
        s,
        log=[
            *s.log[:-1],
            dc.replace(s.log[-1], end=t),
            PhaseRecord(kind, t, repetition=k),
        ],
    )


def _StartMotion(
    s: SequencerState, kind: Phase, k: int, t: float, seq
) -> SequencerState:
    """attempt_k or rewind_k from wherever the command is (ξ_0, or the
    previous ξ_0 when a re-plan moved it by the tracking error). The
    expressive attempt plays ξ_0 → ξ_T fast and rewinds it moderately; the
    baseline rewinds along the approach and returns to ξ_0 with the same
    timing as the attempt (paper Sec. 7: "the timing and number of
    iterations are the same as for our approach"): its rewind lasts as
    long as the attempt's moderate rewind, its return as long as the fast
    attempt (never faster than the velocity limits allow)."""
    attempt = kind is Phase.ATTEMPT
    speed = seq.options.attempt_speed if attempt else seq.options.rewind_speed
    if s.baseline:
        knots = BaselineRewindKnots(seq.nominal, s.knots[0])
        knots = np.vstack(
            [Commanded(s, t)[None, :], knots[::-1] if attempt else knots]
        )
        if len(s.knots) > 1:
            same = seq.Path(s.knots, speed, 0.0).end_time()
            path = seq.PathLasting(knots, same, t)
            return _Enter(s, kind, path, t, repetition=k)
    else:
        knots = s.knots if attempt else s.knots[::-1]
        start = Commanded(s, t)
        if len(knots) > 1 and np.max(np.abs(knots[0] - start)) <= SAME_XI_0:
            # A re-plan's ξ_0 a tracking error away from the command: the
            # attempt starts from the command. A first segment that short
            # would be a velocity peak of the spline (zero end velocities),
            # which slowed the whole attempt by 20 % (built-in push, the
            # hand's turn held within 0.01 rad: ξ_0 moved by 4 mrad).
            knots = knots[1:]
        knots = np.vstack([start[None, :], knots])
    return _Enter(s, kind, seq.Path(knots, speed, t), t, repetition=k)


def _Hold(s: SequencerState, t: float) -> SequencerState:
    return _Enter(s, Phase.HOLD, Hold(Commanded(s, t), t), t)


def _AdoptFirstPlan(s: SequencerState, x: SequencerInputs, seq):
    """Moves to ξ_0 (through the plan's transition, if any) within the plan
    phase; the first attempt (or, for the baseline, the first rewind) then
    starts exactly at ξ_0."""
    plan = x.plan
    baseline = plan.fallback or seq.options.baseline is not None
    knots = seq.Closed(np.array([x.q]) if plan.fallback else plan.knots)
    n = len(seq.nominal.q_s)
    transition = (
        np.zeros((0, n))
        if plan.fallback
        else seq.Closed(plan.transition.reshape(-1, n))
    )
    path = np.vstack([Commanded(s, x.time)[None, :], transition, knots[:1]])
    return dc.replace(
        s,
        plan=plan,
        baseline=baseline,
        knots=knots,
        trajectory=seq.Path(path, "moderate", x.time),
        next_phase=Phase.REWIND if baseline else Phase.ATTEMPT,
    )


def _AfterRewind(s: SequencerState, x: SequencerInputs, seq):
    """The end of rewind_k: the baseline attempts again; the expressive
    attempt holds after N, or asks for (and waits for) the re-plan of
    repetition k + 1 and plays it (or the previous knots if it failed)."""
    k, o, t = s.repetition, seq.options, x.time
    if s.baseline:
        return _StartMotion(s, Phase.ATTEMPT, k, t, seq)
    if k >= o.repetitions:
        return _Hold(s, t)
    if not o.replan:
        return _StartMotion(s, Phase.ATTEMPT, k + 1, t, seq)
    if s.replan_request < k + 1:
        return dc.replace(s, replan_request=k + 1)
    if x.plan.repetition == k + 1:
        if x.plan.success:
            s = dc.replace(s, plan=x.plan, knots=seq.Closed(x.plan.knots))
        return _StartMotion(s, Phase.ATTEMPT, k + 1, t, seq)
    return s


def NextSequencerState(
    s: SequencerState, x: SequencerInputs, seq: Sequencing
) -> SequencerState:
    """One update of the sequencer: returns the next state (the argument,
    frozen, is not changed; it is returned if nothing changes).

    approach ─ended→ task ─stuck→ plan ─plan adopted, at ξ_0→ attempt_1
    task ─ended, not stuck→ hold (the task succeeded); hold ─stuck, no plan
    yet→ plan (the detector noticed after the command had arrived);
    attempt_k ─ended→ rewind_k ─ended→ attempt_{k+1} … rewind_N → hold
    (the baseline: rewind_k → attempt_k → rewind_{k+1}); and from plan,
    attempt, rewind or a reaction's hold, once the object gives way
    (stuck falls after a plan) → resumed.
    """
    t, n = x.time, seq.nominal
    ended = t >= s.trajectory.end_time()
    reacting = s.kind is Phase.PLAN or s.kind in REACTING
    if (reacting or s.kind is Phase.HOLD) and not x.stuck and s.plan:
        # The object gave way: abandon the attempt, resume the task.
        knots = [n.Closed(x.q), n.Closed(n.q_goal)]
        return _Enter(s, Phase.RESUMED, seq.Path(knots, "moderate", t), t)
    if s.kind is Phase.APPROACH and ended:
        task = seq.Path([n.Closed(n.q_f), n.Closed(n.q_goal)], "moderate", t)
        return _Enter(s, Phase.TASK, task, t)
    if s.kind in (Phase.TASK, Phase.HOLD) and x.stuck and s.plan is None:
        # Stop pushing: hold where the robot is, gripper still closed.
        return _Enter(s, Phase.PLAN, Hold(n.Closed(x.q), t), t)
    if s.kind is Phase.TASK and ended:
        return _Enter(s, Phase.HOLD, Hold(n.Closed(n.q_goal), t), t)
    if s.kind is Phase.PLAN and s.next_phase is None:
        return _AdoptFirstPlan(s, x, seq) if x.plan.plan_id > 0 else s
    if s.kind is Phase.PLAN and ended:
        kind = Phase.REWIND if s.baseline else Phase.ATTEMPT
        return _StartMotion(dc.replace(s, next_phase=None), kind, 1, t, seq)
    if s.kind is Phase.ATTEMPT and ended:
        if not s.baseline:
            return _StartMotion(s, Phase.REWIND, s.repetition, t, seq)
        if s.repetition < seq.options.repetitions:
            return _StartMotion(s, Phase.REWIND, s.repetition + 1, t, seq)
        return _Hold(s, t)
    if s.kind is Phase.REWIND and ended:
        return _AfterRewind(s, x, seq)
    return s
