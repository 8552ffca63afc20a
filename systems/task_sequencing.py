"""The phases of a task and of the reaction to its failure, as pure data.

The robot approaches x_f, does the task toward x_d, and if it gets stuck:
plans, then attempts (Fast) and rewinds (Moderate) N times, then holds at
ξ_0 (paper Sec. 3 "Overall Attempt", Sec. 5–6). The repeated-failure
baseline (paper Sec. 7) instead rewinds back along its approach at Moderate
and moves to ξ_0 again at Fast, N times. If the object gives way, the robot
resumes the task.
"""

import dataclasses as dc

import numpy as np

from incapability.models import InputError
from incapability.systems.timing import SpeedSettings

BASELINES = ("repeated-failure",)


@dc.dataclass
class SequencerOptions:
    """Timing and repetition of the reaction."""

    # Number of attempt–rewind repetitions N.
    repetitions: int = 3
    # Speed of the attempt (paper: fast).
    attempt_speed: str = "fast"
    # Speed of the rewind (paper: moderate).
    rewind_speed: str = "moderate"
    # The named speeds.
    speeds: SpeedSettings = dc.field(default_factory=SpeedSettings)
    # None (the expressive attempt) or "repeated-failure".
    baseline: str | None = None
    # Re-plan from the measured state before each repetition.
    replan: bool = True
    # Time to close the gripper at x_f, s.
    grasp_time: float = 0.5
    # Shortest motion segment, s.
    min_duration: float = 0.2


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

    def _Gripper(self, q, value) -> np.ndarray:
        q = np.array(q, dtype=float)
        q[self.fingers] = value
        for follower, driver, ratio, offset in self.mimics:
            q[follower] = ratio * q[driver] + offset
        return q

    def Closed(self, q) -> np.ndarray:
        return self._Gripper(q, self.gripper_command)

    def Opened(self, q) -> np.ndarray:
        return self._Gripper(q, self.gripper_open)


@dc.dataclass
class PhaseRecord:
    name: str
    start: float
    end: float | None = None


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
