"""The schema of an incompletable task (a *scenario*), loaded from YAML.

A task follows the paper's definition (Sec. 3, "Incompletable Task
Definition"): a start configuration q_s, a failure point x_f where the
end-effector cannot make progress, and the desired end-effector goal x_d.
Built-in tasks live in ``models/tasks.yaml``; a user's own task is a YAML
file with the same fields (see README, "Your own task").
"""

import dataclasses as dc
import math
import re
from pathlib import Path

import numpy as np
from pydrake.common.yaml import (
    yaml_dump,
    yaml_load,
    yaml_load_file,
)

from incapability.models import InputError, ResolveUrl, TasksFile
from incapability.models.grasp import GraspMappingError, GripperValuesForGrasp
from incapability.models.robot import (
    BuiltinRobotNames,
    LoadRobotConfig,
    RobotConfig,
)
from incapability.models.yaml_input import LoadTyped, LoadYamlText

JOINT_TYPES = ("free", "prismatic", "revolute")


class ScenarioError(InputError):
    """A scenario is malformed; the message names the file and the field."""


@dc.dataclass
class ObjectVariant:
    """How the task object behaves in one variant (capable or incapable)."""

    # The object's mass in kg; None keeps the mass in the scene file.
    mass: float | None = None
    # Whether the object's lock holds it (systems/lock.py: a latch on the
    # joint that gives way at a time or on request).
    locked: bool = False
    # Viscous damping of the object's joint, N·s/m or N·m·s/rad.
    damping: float = 0.0
    # A spring pulling the joint back to 0 (a lever's return spring),
    # N/m or N·m/rad; 0 for none.
    stiffness: float = 0.0


@dc.dataclass
class TaskObject:
    """The object the robot acts on, and the joint that holds it."""

    # Name of the object's body in the scene file.
    body: str = "cup"
    # One of "free", "prismatic", "revolute".
    joint: str = "free"
    # Scene frame on the parent ("world" or a scene body) for the joint.
    parent_frame: str = ""
    # Scene frame on the object, coincident with parent_frame at q = 0.
    child_frame: str = ""
    # Joint axis, expressed in the joint frames.
    axis: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 1.0])
    # Joint position limits [lower, upper] (m or rad); empty: unlimited.
    limits: list[float] = dc.field(default_factory=list)
    # The lock's holding strength (N or N·m): the largest force it resists.
    lock_strength: float = 1000.0
    # How far the lock gives under its holding strength (m or rad).
    lock_deflection: float = 0.002


# --- The hand's freedom at x_f (issue 25) -------------------------------
HAND_FREEDOM_KINDS = ("none", "axis", "cone")


@dc.dataclass
class HandFreedom:
    """How the hand may turn at x_f without levering the object, beyond
    the attempt's orientation tolerance (AttemptOptions)."""

    # "none": the tolerance only; "axis": free about `axis` (a hand on a
    # handle bar can roll about the bar); "cone": any turn up to `angle`
    # (a cup held from the side may tilt a little).
    kind: str = "none"
    # For "axis": the axis in the tool frame (any length).
    axis: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 1.0])
    # For "cone": the largest turn of the hand, rad.
    angle: float = 0.3

    def AsProblemField(self):
        """AttemptProblem.hand_freedom: None, ("axis", a_T), ("cone", θ)."""
        if self.kind == "axis":
            return ("axis", np.asarray(self.axis, dtype=float))
        if self.kind == "cone":
            return ("cone", float(self.angle))
        return None


def ValidateHandFreedom(freedom: HandFreedom, where: str):
    """Raises ScenarioError naming the malformed hand_freedom field."""
    _Check(
        freedom.kind in HAND_FREEDOM_KINDS,
        where,
        "hand_freedom.kind",
        f"one of {', '.join(HAND_FREEDOM_KINDS)}, got {freedom.kind!r}",
    )
    if freedom.kind == "axis":
        _CheckVector(freedom.axis, 3, where, "hand_freedom.axis")
        _Check(
            np.linalg.norm(freedom.axis) > 1e-6,
            where,
            "hand_freedom.axis",
            f"a non-zero axis, got {freedom.axis!r}",
        )
    if freedom.kind == "cone":
        _Check(
            isinstance(freedom.angle, (int, float))
            and 0.0 <= freedom.angle <= np.pi / 2,
            where,
            "hand_freedom.angle",
            f"an angle from 0 to pi/2 rad, got {freedom.angle!r}",
        )


# --- end of the hand's freedom ----------------------------------------


@dc.dataclass
class Grasp:
    """How the hand holds the task object, in the object's terms (the
    robot's description maps it to its gripper: models/grasp.py)."""

    # Width of what the fingers close on, m (a bar's diameter, a cup's);
    # 0: no grasp, the hand acts with its gripper closed (a push).
    width: float = 0.0
    # Force with which each finger squeezes the object, N.
    force: float = 0.0
    # Opening of the fingers on arrival at x_f, m (clear of the object);
    # None: the gripper's own open value.
    open_width: float | None = None


@dc.dataclass
class RobotTaskOverrides:
    """What a task changes for one robot (``per_robot``): each field given
    replaces the scenario's own; ``start_positions`` are merged over the
    robot's default start pose."""

    # Start configuration q_s by joint name, over the robot's default.
    start_positions: dict[str, float] = dc.field(default_factory=dict)
    # Failure point x_f, m.
    x_f: list[float] | None = None
    # Gripper orientation at x_f, rad.
    rpy_f: list[float] | None = None
    # Desired motion x_d - x_f, m.
    displacement: list[float] | None = None
    # Gripper orientation at x_d, rad.
    rpy_d: list[float] | None = None
    # Where the tool approaches from, m.
    approach_offset: list[float] | None = None
    # Gripper joint position on arrival at x_f, the robot's units (over
    # the grasp).
    gripper_open: float | None = None
    # Gripper joint command while acting, the robot's units (over the
    # grasp).
    gripper_command: float | None = None
    # Whether the base may move.
    base_free: bool | None = None
    # Where the scene stands relative to this robot (see
    # Scenario.scene_offset), m.
    scene_offset: list[float] | None = None


@dc.dataclass
class Scenario:
    """One incompletable task: scene, object, start, x_f and x_d."""

    # Short name of the task.
    name: str = "lift"
    # What the robot tries to do, one line.
    attempt: str = "lift the cup 0.2 m"
    # Why it cannot, one line.
    reason: str = "the cup is too heavy for the arm's effort limits"
    # The robot: a built-in name (`incapability robots`) or a robot YAML
    # file (relative to this file's folder).
    robot: str = "pr2_like"
    # Per-robot changes of this task, by robot name (see
    # RobotTaskOverrides); the one for the robot in use is applied when the
    # scenario is loaded.
    per_robot: dict[str, RobotTaskOverrides] = dc.field(default_factory=dict)
    # The scene's SDFormat file (package://incapability/..., or a path
    # relative to this file's folder).
    scene: str = "package://incapability/scenes/lift.sdf"
    # The object acted on and its joint.
    task_object: TaskObject = dc.field(default_factory=TaskObject)
    # The object in the incapable variant (the one the paper studies).
    incapable: ObjectVariant = dc.field(
        default_factory=lambda: ObjectVariant(mass=5.0)
    )
    # The object in the capable variant (the same motion succeeds).
    capable: ObjectVariant = dc.field(default_factory=ObjectVariant)
    # Robot joint positions of q_s by joint name, over the robot's default
    # start pose; others are mid-range.
    start_positions: dict[str, float] = dc.field(default_factory=dict)
    # Failure point x_f: tool frame position in the world, m.
    x_f: list[float] = dc.field(default_factory=lambda: [0.65, -0.2, 0.76])
    # Gripper orientation at x_f, roll-pitch-yaw of R_WTool, rad.
    rpy_f: list[float] = dc.field(default_factory=lambda: [0.0, 0.0, 0.0])
    # Desired motion of the end-effector x_d - x_f in the world, m.
    displacement: list[float] = dc.field(
        default_factory=lambda: [0.0, 0.0, 0.2]
    )
    # Gripper orientation at x_d had the task succeeded, roll-pitch-yaw of
    # R_WTool, rad (a lever turns the hand with it); empty: the hand keeps
    # its orientation at x_f when it grasps an object on a prismatic joint
    # (task_execution.GoalOrientation), else free.
    rpy_d: list[float] = dc.field(default_factory=list)
    # Whether the base may move (base_x, base_y, base_yaw).
    base_free: bool = False
    # How the hand holds the object, in the object's terms (Grasp: width
    # and squeeze force; width 0: no grasp); the robot's description maps
    # it to its gripper. None: gripper_open / gripper_command below, or the
    # robot's gripper.open / gripper.squeeze.
    grasp: Grasp | None = None
    # Gripper joint position on arrival at x_f, in the robot's units (over
    # the grasp); None: from the grasp, or the robot's gripper.open.
    gripper_open: float | None = None
    # Gripper joint command while acting, the robot's units (over the
    # grasp); a value inside the object squeezes it (the finger PD then
    # acts as a stiff spring); None: from the grasp, or the robot's
    # gripper.squeeze.
    gripper_command: float | None = None
    # Where the tool approaches from: offset from x_f in the world, m.
    approach_offset: list[float] = dc.field(
        default_factory=lambda: [-0.12, 0.0, 0.0]
    )
    # Where the scene stands relative to the robot: the scene and x_f (so
    # x_d and the approach) are moved by this translation of the world, m,
    # for an arm of another reach (per robot under per_robot, or
    # --scene-offset). Applied once, by ForRobot: x_f is then in the world.
    scene_offset: list[float] = dc.field(
        default_factory=lambda: [0.0, 0.0, 0.0]
    )
    # How the grasp lets the hand turn at x_f during the attempt (issue 25).
    hand_freedom: HandFreedom = dc.field(default_factory=HandFreedom)

    @property
    def x_d(self) -> np.ndarray:
        """The desired goal x_d = x_f + displacement."""
        return np.asarray(self.x_f) + np.asarray(self.displacement)

    def variant(self, capable: bool) -> ObjectVariant:
        return self.capable if capable else self.incapable


def _Check(cond: bool, where: str, field: str, expected: str):
    if not cond:
        raise ScenarioError(f"{where}: field '{field}': expected {expected}")


# The largest magnitude of a position, displacement or angle read from a
# scenario: a robot's task lies within metres, not kilometres.
MAX_COORDINATE = 100.0
# Upper bounds of the physical parameters (far above any household object;
# beyond them a 1 ms time step cannot be stable).
MAX_MASS = 10_000.0
MAX_GAIN = 1e6
MAX_LOCK_STRENGTH = 1e6
MAX_LOCK_DEFLECTION = 0.1
# The hand approaches x_f from at least this far (m): a grasp or push that
# starts at x_f has no approach to close on.
MIN_APPROACH = 0.01
# Scenario names become file names (compare's PNGs, a study's videos).
_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,99}")


def _CheckVector(value, n: int, where: str, field: str):
    ok = len(value) == n and all(
        isinstance(v, (int, float))
        and not isinstance(v, bool)
        and math.isfinite(v)
        and abs(v) <= MAX_COORDINATE
        for v in value
    )
    _Check(
        ok,
        where,
        field,
        f"{n} finite numbers of magnitude <= {MAX_COORDINATE:g}, got {value!r}",
    )


def _CheckRange(value, lo, hi, where, field, what):
    _Check(
        isinstance(value, (int, float))
        and math.isfinite(value)
        and lo <= value <= hi,
        where,
        field,
        f"{what} in [{lo:g}, {hi:g}], got {value!r}",
    )


def ValidateScenario(scenario: Scenario, where: str = "<scenario>"):
    """Raises ScenarioError naming the first malformed field.

    Checks what can be checked without building a plant; frame and body
    names are checked when the scene is built.
    """
    _ValidateGeometry(scenario, where)
    _ValidateTaskObject(scenario.task_object, where)
    _ValidateVariants(scenario, where)
    ValidateHandFreedom(scenario.hand_freedom, where)
    scene = ResolveUrl(scenario.scene)
    _Check(Path(scene).is_file(), where, "scene", f"an existing file: {scene}")


def _ValidateGeometry(scenario: Scenario, where: str):
    """ValidateScenario's checks of the name, x_f, the orientations,
    the displacement and the approach offset, in that order."""
    _Check(
        isinstance(scenario.name, str) and bool(_NAME.fullmatch(scenario.name)),
        where,
        "name",
        "1 to 100 letters, digits, '_', '.', '+' or '-' starting with a "
        f"letter or digit (it becomes part of file names), got "
        f"{scenario.name!r}",
    )
    _CheckVector(scenario.x_f, 3, where, "x_f")
    _CheckVector(scenario.rpy_f, 3, where, "rpy_f")
    _CheckVector(scenario.displacement, 3, where, "displacement")
    if scenario.rpy_d:
        _CheckVector(scenario.rpy_d, 3, where, "rpy_d")
    _CheckVector(scenario.approach_offset, 3, where, "approach_offset")
    _Check(
        np.linalg.norm(scenario.approach_offset) >= MIN_APPROACH,
        where,
        "approach_offset",
        f"an offset of at least {MIN_APPROACH} m from x_f to start the "
        f"approach from, got {scenario.approach_offset!r}",
    )
    _Check(
        np.linalg.norm(scenario.displacement) > 1e-3,
        where,
        "displacement",
        "a motion of at least 1 mm (x_d must differ from x_f)",
    )


def _ValidateTaskObject(obj: TaskObject, where: str):
    """ValidateScenario's checks of task_object: its joint, axis and
    frames, limits, and lock."""
    _Check(
        obj.joint in JOINT_TYPES,
        where,
        "task_object.joint",
        f"one of {', '.join(JOINT_TYPES)}, got {obj.joint!r}",
    )
    if obj.joint != "free":
        _CheckVector(obj.axis, 3, where, "task_object.axis")
        _Check(
            np.linalg.norm(obj.axis) > 0,
            where,
            "task_object.axis",
            "a nonzero vector",
        )
        for f in ("parent_frame", "child_frame"):
            _Check(
                bool(getattr(obj, f)),
                where,
                f"task_object.{f}",
                f"a frame name for a {obj.joint} joint",
            )
    if obj.limits:
        _CheckVector(obj.limits, 2, where, "task_object.limits")
        _Check(
            obj.limits[0] < obj.limits[1],
            where,
            "task_object.limits",
            f"[lower, upper] with lower < upper, got {obj.limits!r}",
        )
    _CheckRange(
        obj.lock_strength,
        1e-3,
        MAX_LOCK_STRENGTH,
        where,
        "task_object.lock_strength",
        "a force (N) or torque (N m)",
    )
    _CheckRange(
        obj.lock_deflection,
        1e-6,
        MAX_LOCK_DEFLECTION,
        where,
        "task_object.lock_deflection",
        "a deflection (m or rad)",
    )


def _ValidateVariants(scenario: Scenario, where: str):
    """ValidateScenario's checks of the gripper values, the variants'
    locks, masses and gains, and the start positions."""
    obj = scenario.task_object
    for name in ("gripper_open", "gripper_command"):
        value = getattr(scenario, name)
        _Check(
            value is None or math.isfinite(value),
            where,
            name,
            f"a finite number (the robot's units), got {value!r}",
        )
    if obj.joint == "free":
        for name in ("incapable", "capable"):
            _Check(
                not scenario.variant(name == "capable").locked,
                where,
                f"{name}.locked",
                "no lock on a free object (only a prismatic or revolute "
                "joint can be locked)",
            )
    for name, v in (
        ("incapable", scenario.incapable),
        ("capable", scenario.capable),
    ):
        if v.mass is not None:
            _CheckRange(
                v.mass, 1e-3, MAX_MASS, where, f"{name}.mass", "a mass (kg)"
            )
        for field in ("damping", "stiffness"):
            _CheckRange(
                getattr(v, field),
                0.0,
                MAX_GAIN,
                where,
                f"{name}.{field}",
                f"a {field}",
            )
    for joint, value in scenario.start_positions.items():
        _CheckRange(
            value,
            -MAX_COORDINATE,
            MAX_COORDINATE,
            where,
            f"start_positions.{joint}",
            "a joint position",
        )


def BuiltinTaskNames() -> list[str]:
    """The names of the built-in tasks, in the order of tasks.yaml."""
    return list(yaml_load_file(TasksFile()).keys())


def _ResolvePath(path: str, folder: Path) -> str:
    """A path relative to a YAML file's folder, made absolute; package://
    URLs, absolute paths and built-in robot names are returned unchanged."""
    if (
        not path
        or path.startswith("package://")
        or Path(path).is_absolute()
        or path in BuiltinRobotNames()
    ):
        return path
    return str((folder / path).resolve())


def ForRobot(
    scenario: Scenario,
    robot: RobotConfig,
    where: str = "<scenario>",
    *,
    scene_offset: list[float] | None = None,
) -> Scenario:
    """The scenario as it applies to ``robot``: the robot's default start
    pose under the scenario's, the scenario's ``per_robot`` entry for the
    robot over everything, and gripper values in the robot's units: those
    given (per robot, then the scenario's own), else the grasp mapped by
    the robot's description (models/grasp.py), else the robot's
    gripper.open and gripper.squeeze. The scene offset (``scene_offset``
    when given, else per robot, else the scenario's) moves x_f."""
    override = scenario.per_robot.get(robot.name, RobotTaskOverrides())
    out = dc.replace(
        scenario,
        start_positions={
            **robot.start_positions,
            **scenario.start_positions,
            **override.start_positions,
        },
    )
    for field in (
        "x_f",
        "rpy_f",
        "displacement",
        "rpy_d",
        "approach_offset",
        "gripper_open",
        "gripper_command",
        "base_free",
        "scene_offset",
    ):
        value = getattr(override, field)
        if value is not None:
            setattr(out, field, value)
    if scene_offset is not None:
        out.scene_offset = list(scene_offset)
    _CheckVector(out.scene_offset, 3, where, "scene_offset")
    out.x_f = [float(v) for v in np.add(out.x_f, out.scene_offset)]
    if out.grasp is not None and (
        out.gripper_open is None or out.gripper_command is None
    ):
        _CheckGrasp(out.grasp, where)
        try:
            values = GripperValuesForGrasp(
                robot.gripper,
                robot.gains,
                width=out.grasp.width,
                force=out.grasp.force,
                open_width=out.grasp.open_width,
                where=robot.source_file or f"robot {robot.name!r}",
            )
        except GraspMappingError as e:
            raise ScenarioError(
                f"{where}: field 'grasp' (robot {robot.name!r}): {e}"
            ) from None
        if out.gripper_open is None:
            out.gripper_open = values.open
        if out.gripper_command is None:
            out.gripper_command = values.command
    if out.gripper_open is None:
        out.gripper_open = robot.gripper.open
    if out.gripper_command is None:
        out.gripper_command = robot.gripper.squeeze
    return out


def _CheckGrasp(grasp: Grasp, where: str):
    _CheckRange(
        grasp.width, 0.0, 1.0, where, "grasp.width", "a width (m, 0: none)"
    )
    _CheckRange(
        grasp.force, 0.0, 1e4, where, "grasp.force", "a force per finger (N)"
    )
    if grasp.open_width is not None:
        _CheckRange(
            grasp.open_width,
            grasp.width,
            1.0,
            where,
            "grasp.open_width",
            "an opening (m) at least the grasp's width",
        )


def LoadScenario(
    task: str,
    *,
    robot: str | None = None,
    scene_offset: list[float] | None = None,
) -> Scenario:
    """Loads a built-in task by name, or a scenario YAML file by path, for
    the scenario's robot or ``robot`` (a built-in name or a robot YAML
    path) when given; ``scene_offset`` (m) places the scene relative to the
    robot over the scenario's own (Scenario.scene_offset).

    A YAML file holds either one scenario at top level or several under
    names; in the latter case use ``path.yaml:name``. Relative paths in the
    file (``scene``, ``robot``) are relative to the file's folder.
    """
    if task in BuiltinTaskNames():
        filename, child = TasksFile(), task
    else:
        filename, _, child = task.partition(":")
        if not Path(filename).is_file():
            raise ScenarioError(
                f"unknown task {task!r}: expected one of "
                f"{', '.join(BuiltinTaskNames())} or a scenario YAML file"
            )
    text = LoadYamlText(filename, error=ScenarioError)
    try:
        raw = yaml_load(data=text)
    except RuntimeError as e:
        raise ScenarioError(f"{filename}: not valid YAML: {e}") from None
    if child:
        if not isinstance(raw, dict) or child not in raw:
            names = sorted(map(str, raw)) if isinstance(raw, dict) else []
            raise ScenarioError(
                f"{filename}: no scenario named {child!r}; the file has "
                f"{', '.join(map(str, names)) or 'none'}"
            )
        text = yaml_dump(raw[child]) if raw[child] is not None else "{}"
    scenario = LoadTyped(Scenario, text, filename, error=ScenarioError)
    folder = Path(filename).resolve().parent
    scenario.scene = _ResolvePath(scenario.scene, folder)
    if robot is None:
        scenario.robot = _ResolvePath(scenario.robot, folder)
    else:
        scenario.robot = _ResolvePath(robot, Path.cwd())
    config = LoadRobotConfig(scenario.robot)
    scenario = ForRobot(
        scenario, config, where=filename, scene_offset=scene_offset
    )
    ValidateScenario(scenario, where=filename)
    return scenario
