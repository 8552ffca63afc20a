"""The schema of a robot description (a *robot config*), loaded from YAML.

The paper's method needs of a robot only an end-effector frame, the body
points whose motion an observer reads (base, shoulder, elbow: paper Sec. 3),
the joints a motion may move, and a gripper. A ``RobotConfig`` names these
in the robot's own model file (URDF or SDFormat); nothing else in the
project knows a joint or link name. Built-in robots live in
``models/robots/<name>.yaml``; a user's robot is a YAML file with the same
fields (README, "Your own robot").

Paths in a robot file (the model, package folders, package.xml files) are
relative to the YAML file's folder unless absolute or ``package://``.
"""

import dataclasses as dc
import math
from pathlib import Path

import numpy as np

from incapability.models import InputError
from incapability.models.grasp import WidthTableProblem
from incapability.models.yaml_input import LoadTyped, LoadYamlText

BASE_TYPES = ("none", "joints", "planar")
_HERE = Path(__file__).resolve().parent
ROBOTS_DIR = _HERE / "robots"


class RobotConfigError(InputError):
    """A robot description is malformed; the message names the file and
    the field."""


@dc.dataclass
class FrameSpec:
    """A frame of the robot: an existing frame of the model (``frame``), or
    a new one fixed to ``body`` at the pose (``xyz``, ``rpy``) in the body's
    frame. Exactly one of ``frame`` and ``body`` is given."""

    # Name of an existing frame of the model (a link's frame, or an
    # SDFormat <frame>).
    frame: str = ""
    # Or: name of the body (link) the new frame is fixed to.
    body: str = ""
    # Position of the new frame in the body frame, m.
    xyz: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Orientation of the new frame in the body frame, roll-pitch-yaw, rad.
    rpy: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])


@dc.dataclass
class MountSpec:
    """Where a fixed base stands: the model's root body welded to the world
    at the pose (``xyz``, ``rpy``) of the body's frame in the world (an arm
    on a table or a pedestal)."""

    # The root body (link) to weld; empty: the model's one body that no
    # joint of the file moves (its root).
    body: str = ""
    # Position of the root body's frame in the world, m.
    xyz: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Orientation of the root body's frame in the world, roll-pitch-yaw,
    # rad.
    rpy: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])


@dc.dataclass
class BaseSpec:
    """How the robot's base moves in the plane."""

    # "none" (the base is fixed to the world), "joints" (three joints:
    # translation along world x, along world y, rotation about world z, in
    # that order) or "planar" (one PlanarJoint).
    type: str = "none"
    # The joints: three names for "joints", one for "planar".
    joints: list[str] = dc.field(default_factory=list)
    # The force and torque limits of the drive that moves the base, [x N,
    # y N, yaw N·m], for any base type: a base whose joints have no
    # actuators (a PlanarJoint cannot have one in Drake) is driven by
    # generalized forces within them, and a base joint whose actuator is
    # unlimited (a URDF joint without <limit effort=>) gets its limit.
    effort: list[float] = dc.field(
        default_factory=lambda: [2000.0, 2000.0, 1000.0]
    )
    # For type "none": where the model's root is welded to the world. A
    # model whose root no joint holds (a bare arm URDF) needs one; a model
    # that welds its root itself (to a "world" link) must not have one.
    mount: MountSpec | None = None


@dc.dataclass
class GripperSpec:
    """The gripper: the joints the controller drives, in the model's units
    (m for prismatic fingers, rad for revolute ones). Mimic joints (URDF
    <mimic>, which Drake makes coupler constraints) are not listed: they
    follow their driving joint."""

    # The driving joints; one value of open/closed/squeeze applies to all.
    joints: list[str] = dc.field(default_factory=list)
    # Position of the open gripper.
    open: float = 0.0
    # Position of the gripper closed on nothing.
    closed: float = 0.0
    # Command that squeezes a held object (beyond `closed` it presses the
    # fingers into the object; the joint stiffness sets the force).
    squeeze: float = 0.0
    # Bodies that may touch the task object on purpose (fingers, palm).
    bodies: list[str] = dc.field(default_factory=list)
    # Per driving joint, the sign of q_joint = offset + sign · value (-1 for
    # a finger whose position falls as the gripper opens, such as a WSG's
    # second finger); empty: +1 for every joint.
    signs: list[float] = dc.field(default_factory=list)
    # Per driving joint, the offset of that map; empty: 0 for every joint.
    offsets: list[float] = dc.field(default_factory=list)
    # The opening between the finger pads, m, at gripper values, as rows
    # [value, width] (at least two, the width strictly monotonic in the
    # value; interpolated linearly, extended beyond the ends). A revolute
    # finger: sample its arc at a few angles. It turns a task's grasp in
    # the object's terms (models/grasp.py) into this robot's values;
    # empty: tasks that grasp must give gripper values per_robot.
    widths: list[list[float]] = dc.field(default_factory=list)
    # Whether the gripper's bodies (`bodies`) are filtered from colliding
    # with each other (fingers that overlap the palm or each other by
    # construction).
    filter_self: bool = True
    # Stiffness of the PD on the driving joints' actuators (SAP's implicit
    # PD, as every actuator's: diagrams/controller.py; critically damped
    # for the joint's inertia), N/m or N·m/rad; 0: the joint's `gains`
    # entry, else its effort limit / gain_error. A grip that holds a load
    # by friction needs a stiff one (an explicit PD much stiffer than
    # 5000 N/m on a 0.1 kg finger was unstable at a 1 ms time step).
    stiffness: float = 0.0


@dc.dataclass
class RobotConfig:
    """A robot for the expressive attempt: what the method needs to know of
    it, by name, in its own model file."""

    # Short name of the robot (used in file names and logs).
    name: str = "robot"
    # The model file: a URDF or SDFormat path (relative to this YAML file)
    # or a package:// URL.
    model: str = ""
    # package.xml files that the model's package:// URLs need.
    package_xmls: list[str] = dc.field(default_factory=list)
    # Or packages by name: name -> folder.
    packages: dict[str, str] = dc.field(default_factory=dict)
    # Name of the model instance; empty: the one model in the file.
    model_instance: str = ""
    # The end-effector point whose position x_f and x_d refer to.
    end_effector: FrameSpec = dc.field(default_factory=FrameSpec)
    # The body points b of the paper (Sec. 3), name -> frame, in order.
    # The attempt costs use "base", "shoulder" and "elbow" by default.
    body_points: dict[str, FrameSpec] = dc.field(default_factory=dict)
    # The mobile base.
    base: BaseSpec = dc.field(default_factory=BaseSpec)
    # The arm joints a motion may move (any number, in chain order).
    arm_joints: list[str] = dc.field(default_factory=list)
    # A torso joint, held at its start value by the attempt; empty: none.
    torso_joint: str = ""
    # The gripper.
    gripper: GripperSpec = dc.field(default_factory=GripperSpec)
    # Every other joint's position (a second arm, a head): held there by
    # the controller and fixed in planning. Joints not listed anywhere are
    # held at mid-range (or 0 when within limits); `robots check` lists
    # them, and a start pose in collision is refused naming each pair.
    held_positions: dict[str, float] = dc.field(default_factory=dict)
    # The default start configuration q_s by joint name (tasks may
    # override it per robot); unlisted joints as for held_positions.
    start_positions: dict[str, float] = dc.field(default_factory=dict)
    # Joint stiffness of the controller by joint name (N/m or N·m/rad);
    # a joint not listed gets effort_limit / gain_error.
    gains: dict[str, float] = dc.field(default_factory=dict)
    # The joint error at which a derived gain reaches the effort limit.
    gain_error: float = 0.1
    # Extra collision filter groups: each a list of bodies that never
    # collide with each other.
    collision_filter_groups: list[list[str]] = dc.field(default_factory=list)
    # Arm (or torso) joints whose gravity load a passive mechanism carries,
    # as PR2's spring counterbalance does: joint -> the share of the
    # robot's own gravity torque on that joint it carries (1.0: all of
    # it). Applied as a generalized force that is not drawn from the
    # actuators' effort limits (the controller's feedforward leaves that
    # share to it). Empty (the default): no counterbalance.
    counterbalance: dict[str, float] = dc.field(default_factory=dict)
    # Effort limits by joint name, N or N·m, overriding the model file's
    # (the joint must have an actuator).
    effort_limits: dict[str, float] = dc.field(default_factory=dict)
    # Velocity limits by joint name, m/s or rad/s (symmetric), overriding
    # the model file's.
    velocity_limits: dict[str, float] = dc.field(default_factory=dict)
    # Set by LoadRobotConfig: the file this description was read from (for
    # error messages); leave empty in YAML.
    source_file: str = ""


def BuiltinRobotNames() -> list[str]:
    """The built-in robots, by file name in models/robots/."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml"))


def _Fail(where: str, field: str, message: str):
    raise RobotConfigError(f"{where}: field '{field}': {message}")


def _CheckFrameSpec(spec: FrameSpec, where: str, field: str):
    if bool(spec.frame) == bool(spec.body):
        _Fail(where, field, "give exactly one of 'frame' and 'body'")
    for name in ("xyz", "rpy"):
        value = getattr(spec, name)
        if len(value) != 3 or not all(math.isfinite(v) for v in value):
            _Fail(
                where,
                f"{field}.{name}",
                f"expected 3 finite numbers, got {value!r}",
            )


def ValidateRobotConfig(config: RobotConfig, where: str = "<robot>"):
    """Raises RobotConfigError naming the first malformed field. Names of
    frames, joints and bodies are checked when the model is loaded (see
    incapability.diagrams.robot_model)."""
    if not config.model:
        _Fail(where, "model", "the robot's URDF or SDFormat file is missing")
    _CheckFrameSpec(config.end_effector, where, "end_effector")
    for name, spec in config.body_points.items():
        _CheckFrameSpec(spec, where, f"body_points.{name}")
    if config.base.type not in BASE_TYPES:
        _Fail(
            where,
            "base.type",
            f"expected one of {', '.join(BASE_TYPES)}, "
            f"got {config.base.type!r}",
        )
    expected = {"none": 0, "joints": 3, "planar": 1}[config.base.type]
    if len(config.base.joints) != expected:
        _Fail(
            where,
            "base.joints",
            f"a {config.base.type!r} base has "
            f"{expected} joint(s), got {config.base.joints!r}",
        )
    if len(config.base.effort) != 3 or not all(
        math.isfinite(v) and v > 0 for v in config.base.effort
    ):
        _Fail(
            where,
            "base.effort",
            f"expected 3 positive limits, got {config.base.effort!r}",
        )
    _CheckMount(config, where)
    if not config.arm_joints:
        _Fail(where, "arm_joints", "at least one arm joint")
    for name in ("open", "closed", "squeeze"):
        if not math.isfinite(getattr(config.gripper, name)):
            _Fail(where, f"gripper.{name}", "expected a finite number")
    if not (
        math.isfinite(config.gripper.stiffness)
        and config.gripper.stiffness >= 0
    ):
        _Fail(where, "gripper.stiffness", "expected a finite stiffness >= 0")
    _CheckGripperMaps(config.gripper, where)
    for table in ("held_positions", "start_positions", "gains"):
        for joint, value in getattr(config, table).items():
            if not math.isfinite(value):
                _Fail(where, f"{table}.{joint}", "expected a finite number")
    for joint, value in config.gains.items():
        if value <= 0:
            _Fail(
                where,
                f"gains.{joint}",
                f"expected a stiffness > 0, got {value}",
            )
    if not (math.isfinite(config.gain_error) and config.gain_error > 0):
        _Fail(where, "gain_error", "expected a finite error > 0")
    used = (
        config.base.joints
        + config.arm_joints
        + config.gripper.joints
        + ([config.torso_joint] if config.torso_joint else [])
    )
    twice = sorted({j for j in used if used.count(j) > 1})
    if twice:
        _Fail(
            where,
            "arm_joints",
            f"joint(s) listed in more than one role: {', '.join(twice)}",
        )
    held_twice = sorted(set(used) & set(config.held_positions))
    if held_twice:
        _Fail(
            where,
            "held_positions",
            f"joint(s) that move cannot be held: {', '.join(held_twice)}",
        )
    _CheckPhysicsTables(config, where)


def _CheckMount(config: RobotConfig, where: str):
    mount = config.base.mount
    if mount is None:
        return
    if config.base.type != "none":
        _Fail(
            where,
            "base.mount",
            f"a mount fixes the base; a {config.base.type!r} base moves "
            "(use base.type: none, or remove the mount)",
        )
    for name in ("xyz", "rpy"):
        value = getattr(mount, name)
        if len(value) != 3 or not all(math.isfinite(v) for v in value):
            _Fail(
                where,
                f"base.mount.{name}",
                f"expected 3 finite numbers, got {value!r}",
            )


def _CheckPhysicsTables(config: RobotConfig, where: str):
    """counterbalance, effort_limits and velocity_limits (names are
    checked on the plant, see systems/robot_model.py)."""
    moving = set(config.arm_joints) | (
        {config.torso_joint} if config.torso_joint else set()
    )
    for joint, share in config.counterbalance.items():
        if joint not in moving:
            _Fail(
                where,
                f"counterbalance.{joint}",
                "a counterbalance carries an arm or torso joint "
                "(arm_joints, torso_joint)",
            )
        if not (math.isfinite(share) and 0.0 <= share <= 1.0):
            _Fail(
                where,
                f"counterbalance.{joint}",
                f"expected the share of gravity carried, 0 to 1, got {share}",
            )
    for table in ("effort_limits", "velocity_limits"):
        for joint, value in getattr(config, table).items():
            if not (math.isfinite(value) and value > 0):
                _Fail(
                    where,
                    f"{table}.{joint}",
                    f"expected a finite limit > 0, got {value}",
                )


def _CheckGripperMaps(gripper: GripperSpec, where: str):
    """The per-joint signs and offsets and the width table."""
    n = len(gripper.joints)
    for name in ("signs", "offsets"):
        value = getattr(gripper, name)
        if value and len(value) != n:
            _Fail(
                where,
                f"gripper.{name}",
                f"one entry per gripper joint ({n}), got {value!r}",
            )
        if not all(math.isfinite(v) for v in value):
            _Fail(where, f"gripper.{name}", "expected finite numbers")
    if any(abs(abs(s) - 1.0) > 1e-12 for s in gripper.signs):
        _Fail(where, "gripper.signs", f"expected +1 or -1, got {gripper.signs}")
    problem = WidthTableProblem(gripper)
    if problem:
        _Fail(where, "gripper.widths", problem)


def _Resolve(path: str, folder: Path) -> str:
    if path.startswith("package://") or Path(path).is_absolute():
        return path
    return str((folder / path).resolve())


def LoadRobotConfig(robot: str) -> RobotConfig:
    """Loads a built-in robot by name, or a robot YAML file by path.

    Relative paths inside the file are made absolute against the file's
    folder, so that a robot folder can be moved or shared.
    """
    if robot in BuiltinRobotNames():
        filename = ROBOTS_DIR / f"{robot}.yaml"
    else:
        filename = Path(robot)
        if not filename.is_file():
            raise RobotConfigError(
                f"unknown robot {robot!r}: expected one of "
                f"{', '.join(BuiltinRobotNames())} or a robot YAML file"
            )
    text = LoadYamlText(str(filename), error=RobotConfigError)
    config = LoadTyped(RobotConfig, text, str(filename), error=RobotConfigError)
    config.source_file = str(filename)
    ValidateRobotConfig(config, where=str(filename))
    folder = filename.resolve().parent
    config.model = _Resolve(config.model, folder)
    config.package_xmls = [_Resolve(p, folder) for p in config.package_xmls]
    config.packages = {
        k: _Resolve(v, folder) for k, v in config.packages.items()
    }
    return config


def FollowMimics(q, mimics) -> np.ndarray:
    """A copy of ``q`` with each mimic joint where its driver puts it:
    q[follower] = ratio · q[driver] + offset, for each (follower, driver,
    ratio, offset) of ``mimics`` (position indices; the coupler
    constraints Drake makes of a model's ``<mimic>``). The one home of the
    coupling: RobotModel.FollowMimics and NominalTask's gripper use it."""
    q = np.array(q, dtype=float)
    for follower, driver, ratio, offset in mimics:
        q[follower] = ratio * q[driver] + offset
    return q
