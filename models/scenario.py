"""The schema of an incompletable task (a *scenario*), loaded from YAML.

A task follows the paper's definition (Sec. 3, "Incompletable Task
Definition"): a start configuration q_s, a failure point x_f where the
end-effector cannot make progress, and the desired end-effector goal x_d.
Built-in tasks live in ``models/tasks.yaml``; a user's own task is a YAML
file with the same fields (see README, "Your own task").
"""

import dataclasses as dc
import math
from pathlib import Path

import numpy as np
from pydrake.common.yaml import yaml_dump, yaml_load_file, yaml_load_typed

from incapability.models import InputError, ResolveUrl, TasksFile

JOINT_TYPES = ("free", "prismatic", "revolute")
GRASP_TYPES = ("none", "ball", "weld")


class ScenarioError(InputError):
    """A scenario is malformed; the message names the file and the field."""


@dc.dataclass
class ObjectVariant:
    """How the task object behaves in one variant (capable or incapable)."""

    # The object's mass in kg; None keeps the mass in the scene file.
    mass: float | None = None
    # Whether the object's joint is locked (Drake joint locking).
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


@dc.dataclass
class Scenario:
    """One incompletable task: scene, object, start, x_f and x_d."""

    # Short name of the task.
    name: str = "lift"
    # What the robot tries to do, one line.
    attempt: str = "lift the cup 0.2 m"
    # Why it cannot, one line.
    reason: str = "the cup is too heavy for the arm's effort limits"
    # The scene's SDFormat file (package://incapability/... or a path).
    scene: str = "package://incapability/scenes/lift.sdf"
    # The object acted on and its joint.
    task_object: TaskObject = dc.field(default_factory=TaskObject)
    # The object in the incapable variant (the one the paper studies).
    incapable: ObjectVariant = dc.field(
        default_factory=lambda: ObjectVariant(mass=5.0)
    )
    # The object in the capable variant (the same motion succeeds).
    capable: ObjectVariant = dc.field(default_factory=ObjectVariant)
    # Robot joint positions of q_s by joint name; others are mid-range.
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
    # R_WTool, rad (a lever turns the hand with it); empty leaves it free.
    rpy_d: list[float] = dc.field(default_factory=list)
    # Whether the base may move (base_x, base_y, base_yaw).
    base_free: bool = False
    # Finger joint position on arrival at x_f, m (0 is closed).
    gripper_open: float = 0.045
    # Finger joint command while acting, m; a value below the object's
    # half-width squeezes it (the finger PD then acts as a stiff spring).
    gripper_command: float = 0.0
    # How the closed gripper holds the object: "none" (it only pushes),
    # "ball" (a ball constraint at the tool point) or "weld" (a weld of the
    # tool frame), made active once the fingers have closed.
    grasp: str = "weld"
    # Where the tool approaches from: offset from x_f in the world, m.
    approach_offset: list[float] = dc.field(
        default_factory=lambda: [-0.12, 0.0, 0.0]
    )

    @property
    def x_d(self) -> np.ndarray:
        """The desired goal x_d = x_f + displacement."""
        return np.asarray(self.x_f) + np.asarray(self.displacement)

    def variant(self, capable: bool) -> ObjectVariant:
        return self.capable if capable else self.incapable


def _Check(cond: bool, where: str, field: str, expected: str):
    if not cond:
        raise ScenarioError(f"{where}: field '{field}': expected {expected}")


def _CheckVector(value, n: int, where: str, field: str):
    ok = len(value) == n and all(
        isinstance(v, (int, float)) and math.isfinite(v) for v in value
    )
    _Check(ok, where, field, f"{n} finite numbers, got {value!r}")


def ValidateScenario(scenario: Scenario, where: str = "<scenario>"):
    """Raises ScenarioError naming the first malformed field.

    Checks what can be checked without building a plant; frame and body
    names are checked when the scene is built.
    """
    _CheckVector(scenario.x_f, 3, where, "x_f")
    _CheckVector(scenario.rpy_f, 3, where, "rpy_f")
    _CheckVector(scenario.displacement, 3, where, "displacement")
    if scenario.rpy_d:
        _CheckVector(scenario.rpy_d, 3, where, "rpy_d")
    _CheckVector(scenario.approach_offset, 3, where, "approach_offset")
    _Check(
        np.linalg.norm(scenario.displacement) > 1e-3,
        where,
        "displacement",
        "a motion of at least 1 mm (x_d must differ from x_f)",
    )
    _Check(
        scenario.grasp in GRASP_TYPES,
        where,
        "grasp",
        f"one of {', '.join(GRASP_TYPES)}, got {scenario.grasp!r}",
    )
    obj = scenario.task_object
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
    for name, v in (
        ("incapable", scenario.incapable),
        ("capable", scenario.capable),
    ):
        if v.mass is not None:
            _Check(
                math.isfinite(v.mass) and v.mass > 0,
                where,
                f"{name}.mass",
                f"a positive mass in kg, got {v.mass!r}",
            )
        for field in ("damping", "stiffness"):
            _Check(
                math.isfinite(getattr(v, field)) and getattr(v, field) >= 0,
                where,
                f"{name}.{field}",
                f"a finite {field} >= 0",
            )
    for joint, value in scenario.start_positions.items():
        _Check(
            math.isfinite(value),
            where,
            f"start_positions.{joint}",
            "a finite number",
        )
    scene = ResolveUrl(scenario.scene)
    _Check(Path(scene).is_file(), where, "scene", f"an existing file: {scene}")


def _NameTheField(filename: str, child: str) -> str | None:
    """Finds the top-level field of a scenario file that does not load, and
    says what it expected (yaml_load_typed's own messages may not name it)."""
    raw = yaml_load_file(filename)
    if child:
        raw = raw.get(child) if isinstance(raw, dict) else None
    if not isinstance(raw, dict):
        return "expected a mapping of Scenario fields"
    fields = {f.name: f for f in dc.fields(Scenario)}
    for key, value in raw.items():
        if key not in fields:
            return f"unknown field {key!r}; valid: {', '.join(sorted(fields))}"
        try:
            yaml_load_typed(schema=Scenario, data=yaml_dump({key: value}))
        except (RuntimeError, ValueError, TypeError) as e:
            expected = getattr(fields[key].type, "__name__", None) or str(
                fields[key].type
            )
            return f"field {key!r}: expected {expected}, got {value!r} ({e})"
    return None


def BuiltinTaskNames() -> list[str]:
    """The names of the built-in tasks, in the order of tasks.yaml."""
    return list(yaml_load_file(TasksFile()).keys())


def LoadScenario(task: str) -> Scenario:
    """Loads a built-in task by name, or a scenario YAML file by path.

    A YAML file holds either one scenario at top level or several under
    names; in the latter case use ``path.yaml:name``.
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
    try:
        scenario = yaml_load_typed(
            schema=Scenario, filename=filename, child_name=child or None
        )
    except (RuntimeError, ValueError, TypeError) as e:
        raise ScenarioError(
            f"{filename}: {_NameTheField(filename, child) or e}"
        ) from None
    ValidateScenario(scenario, where=filename)
    return scenario
