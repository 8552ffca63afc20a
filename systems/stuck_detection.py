"""The decision rule of the stuck-object detector, as a pure function.

The task is *stuck* (paper Sec. 3: the end-effector cannot make progress
beyond the failure point x_f) when, for at least ``dwell_time``, all hold
(on low-pass filtered measurements, time constant
``filter_time_constant``):

1. the gripper touches the task object (contact force > ``min_contact_force``),
2. the commanded end-effector leads the actual one toward x_d:
   (p_WE_cmd − p_WE) · d > ``min_lead``, with d the unit vector of x_d − x_f,
3. the object does not move: its speed < ``max_object_speed`` and it has
   moved less than ``max_object_motion`` since the conditions began,
4. the end-effector is farther than ``goal_tolerance`` from x_d (a robot
   that is there has done the task, even if it still pushes),
5. the robot is still trying: its commanded end-effector advanced toward
   x_d by at least ``min_command_advance`` during the dwell, or, when the
   command is at rest (the task motion has ended), the conditions hold for
   ``rest_dwell_time`` and the lead has not shrunk by more than
   ``max_lead_drop`` in that time, and the gripper pushes the object toward
   x_d with at least ``min_push_force``. A hand that closes on a command
   that has stopped is the end of a motion, with the object coming to rest
   with the hand (a damped object creeps below ``max_object_speed`` while
   the lead decays), and a hand that lags its command without pushing the
   object is a capable motion that ended short: neither is an object that
   holds the hand back.

Once stuck, the flag latches; it is *released* (the object gave way) when
the object has moved more than ``release_distance`` toward x_d (along d)
from where it was at the detection; a knock sideways is not giving way.
x_f is the actual end-effector position at the detection, and
``DetectorMemory.reason`` says which signals crossed which thresholds.
"""

import dataclasses as dc
import math

import numpy as np

from incapability.models.yaml_input import Range


@dc.dataclass
class DetectorConfig:
    """Thresholds of the stuck-object detector."""

    # How long the conditions must hold, s.
    dwell_time: float = dc.field(default=0.1, metadata=Range(0.0, 60.0))
    # Smallest commanded-minus-actual end-effector lead toward x_d, m.
    min_lead: float = 0.01
    # Smallest contact force between gripper and object, N.
    min_contact_force: float = 1.0
    # Largest object speed that counts as not moving, m/s.
    max_object_speed: float = 0.01
    # Largest object motion during the dwell that counts as not moving, m.
    max_object_motion: float = 0.003
    # Closer than this to x_d, the task counts as done, m.
    goal_tolerance: float = 0.03
    # Object motion toward x_d since the detection that releases the flag, m.
    release_distance: float = 0.008
    # Smallest advance of the commanded end-effector toward x_d during the
    # dwell for the robot to count as still moving toward the goal, m.
    min_command_advance: float = 0.002
    # With the command at rest (it advanced less than that), how long the
    # conditions must hold, s ...
    rest_dwell_time: float = 0.5
    # ... and by how much the lead may shrink in that time, m (the hand
    # catching up with its command means the object still yields) ...
    max_lead_drop: float = 0.001
    # ... and the smallest force with which the gripper pushes the object
    # toward x_d, N (an object at rest with the hand that nothing holds
    # back is not pushed: a capable motion that ended short of x_d).
    min_push_force: float = 5.0
    # Update period of the detector, s.
    period: float = dc.field(default=0.005, metadata=Range(1e-4, 1.0))
    # Time constant of the first-order low-pass filter on the measured
    # positions and speed, s; 0 for none. It keeps sensor noise from
    # breaking the "not moving" test.
    filter_time_constant: float = 0.03


@dc.dataclass
class SensorNoise:
    """Gaussian noise on what the detector measures (0: none)."""

    # On the measured end-effector and object positions, m.
    position_std: float = 0.0
    # On each component of the object point's velocity, m/s.
    velocity_std: float = 0.0
    # On the measured gripper–object contact force, N.
    force_std: float = 0.0
    # Seed of the noise; the noise at an update depends only on the seed
    # and the update's index, so runs are repeatable.
    seed: int = dc.field(default=0, metadata=Range(0, 2**31 - 1))


@dc.dataclass
class DetectorObservation:
    """What the detector sees at one instant (world frame)."""

    time: float
    # Total force magnitude between gripper bodies and the object, N.
    contact_force: float
    # Actual and commanded end-effector positions, m.
    p_WE: np.ndarray
    p_WE_cmd: np.ndarray
    # Unit direction of x_d − x_f.
    direction: np.ndarray
    # The goal x_d, m.
    x_d: np.ndarray
    # Position, speed and velocity of the tracked object point, m and m/s.
    p_WO: np.ndarray
    object_speed: float
    v_WO: np.ndarray = dc.field(default_factory=lambda: np.zeros(3))
    # The gripper's net contact force on the object along x_d − x_f, N
    # (NaN: not measured).
    push_force: float = math.nan


@dc.dataclass(frozen=True)
class DetectorMemory:
    """The detector's state between updates."""

    # When the conditions began to hold (NaN: they do not).
    since: float = math.nan
    # The object point when the conditions began.
    p_WO_since: np.ndarray | None = None
    # The lead, and the commanded end-effector's position along x_d − x_f,
    # when the conditions began.
    lead_since: float = math.nan
    command_since: float = math.nan
    # Why the (last) detection fired: each signal against its threshold.
    reason: str = ""
    stuck: bool = False
    # x_f, the object point and the time at the (last) detection.
    x_f: np.ndarray | None = None
    p_WO_detected: np.ndarray | None = None
    detection_time: float = math.nan
    # When the object gave way after a detection (NaN: it has not).
    release_time: float = math.nan
    # The low-pass filtered observation (None before the first update).
    filtered: DetectorObservation | None = None
    # Diagnostics of the last update: contact force, lead, object speed,
    # object motion (since the conditions began or since the detection).
    contact_force: float = 0.0
    lead: float = 0.0
    object_speed: float = 0.0
    object_motion: float = 0.0

    def __deepcopy__(self, memo):
        # Frozen, and UpdateDetector builds a new memory (dc.replace, new
        # arrays) rather than writing one, so the copies Drake makes of
        # abstract state need not copy this one.
        return self


def AddNoise(obs: DetectorObservation, noise: SensorNoise, index: int):
    """``obs`` as a noisy sensor would report it at update ``index``."""
    if not (noise.position_std or noise.velocity_std or noise.force_std):
        return obs
    rng = np.random.default_rng([noise.seed, index])
    p_std, v_std = noise.position_std, noise.velocity_std
    return dc.replace(
        obs,
        contact_force=max(
            0.0, obs.contact_force + rng.normal(0.0, noise.force_std)
        ),
        p_WE=obs.p_WE + rng.normal(0.0, p_std, 3),
        p_WO=obs.p_WO + rng.normal(0.0, p_std, 3),
        object_speed=float(
            np.linalg.norm(obs.v_WO + rng.normal(0.0, v_std, 3))
        ),
    )


def Lead(obs: DetectorObservation) -> float:
    """How far the commanded end-effector is ahead of the actual one
    toward x_d, m."""
    return float((obs.p_WE_cmd - obs.p_WE) @ obs.direction)


def Filter(
    previous: DetectorObservation | None,
    obs: DetectorObservation,
    config: DetectorConfig,
) -> DetectorObservation:
    """First-order low-pass: y ← y + a (x − y), a = h / (τ + h)."""
    if previous is None or config.filter_time_constant <= 0:
        return obs
    a = config.period / (config.filter_time_constant + config.period)

    def Mix(old, new):
        return old + a * (np.asarray(new) - old)

    # The contact force is not filtered: a filtered force outlasts a
    # transient contact, and noise alone cannot hold it above the threshold
    # for a whole dwell time.
    return dc.replace(
        obs,
        p_WE=Mix(previous.p_WE, obs.p_WE),
        p_WO=Mix(previous.p_WO, obs.p_WO),
        object_speed=float(Mix(previous.object_speed, obs.object_speed)),
    )


def UpdateDetector(
    memory: DetectorMemory, obs: DetectorObservation, config: DetectorConfig
) -> DetectorMemory:
    """Returns the detector's next memory (see the module docstring); the
    rule sees the low-pass filtered observation. ``memory`` is not changed
    (it is frozen)."""
    obs = Filter(memory.filtered, obs, config)
    m = dc.replace(
        memory,
        filtered=obs,
        contact_force=float(obs.contact_force),
        lead=Lead(obs),
        object_speed=float(obs.object_speed),
    )
    if m.stuck:
        return _AfterDetection(m, obs, config)
    conditions = (
        m.contact_force > config.min_contact_force
        and m.lead > config.min_lead
        and m.object_speed < config.max_object_speed
        and np.linalg.norm(obs.p_WE - obs.x_d) > config.goal_tolerance
    )
    if conditions and m.p_WO_since is not None:
        m = dc.replace(
            m, object_motion=float(np.linalg.norm(obs.p_WO - m.p_WO_since))
        )
        conditions = m.object_motion < config.max_object_motion
    if not conditions:
        return dc.replace(m, since=math.nan, p_WO_since=None)
    command = float(obs.p_WE_cmd @ obs.direction)
    if m.p_WO_since is None:
        m = dc.replace(
            m,
            since=obs.time,
            p_WO_since=np.array(obs.p_WO, dtype=float),
            lead_since=m.lead,
            command_since=command,
            object_motion=0.0,
        )
    elapsed = obs.time - m.since
    advance = command - m.command_since
    lead_drop = m.lead_since - m.lead
    if advance >= config.min_command_advance:
        trying = elapsed >= config.dwell_time - 1e-9
        why = (
            f"the command advanced {1000 * advance:.1f} mm toward x_d "
            f"(>= {1000 * config.min_command_advance:g})"
        )
    else:
        pushed = not obs.push_force < config.min_push_force  # NaN: pushed
        trying = (
            elapsed >= config.rest_dwell_time - 1e-9
            and lead_drop <= config.max_lead_drop
            and pushed
        )
        why = (
            f"the command at rest, the lead shrinking by only "
            f"{1000 * lead_drop:.1f} mm (<= "
            f"{1000 * config.max_lead_drop:g}) and the object pushed toward "
            f"x_d with {obs.push_force:.1f} N (>= {config.min_push_force:g})"
        )
    if not trying:
        return m
    m = dc.replace(
        m,
        stuck=True,
        x_f=np.array(obs.p_WE, dtype=float),
        p_WO_detected=np.array(obs.p_WO, dtype=float),
        detection_time=obs.time,
    )
    return dc.replace(m, reason=ExplainDetection(m, obs, config, elapsed, why))


def _AfterDetection(
    m: DetectorMemory, obs: DetectorObservation, config: DetectorConfig
) -> DetectorMemory:
    """After a detection: the object's motion since, and the release when
    it gives way toward x_d by ``release_distance``."""
    moved = obs.p_WO - m.p_WO_detected
    m = dc.replace(m, object_motion=float(np.linalg.norm(moved)))
    if moved @ obs.direction > config.release_distance:
        m = dc.replace(
            m,
            stuck=False,
            release_time=obs.time,
            since=math.nan,
            p_WO_since=None,
        )
    return m


def ExplainDetection(
    m: DetectorMemory,
    obs: DetectorObservation,
    config: DetectorConfig,
    elapsed: float,
    why: str,
) -> str:
    """One sentence: each signal of the rule against its threshold."""
    to_goal = float(np.linalg.norm(obs.p_WE - obs.x_d))
    return (
        f"stuck at t = {obs.time:.3f} s: for {elapsed:.3f} s, contact "
        f"{m.contact_force:.1f} N (> {config.min_contact_force:g}), lead "
        f"{1000 * m.lead:.1f} mm (> {1000 * config.min_lead:g}), object "
        f"speed {1000 * m.object_speed:.1f} mm/s (< "
        f"{1000 * config.max_object_speed:g}), object moved "
        f"{1000 * m.object_motion:.1f} mm (< "
        f"{1000 * config.max_object_motion:g}), hand {1000 * to_goal:.0f} "
        f"mm from x_d (> {1000 * config.goal_tolerance:g}); {why}"
    )
