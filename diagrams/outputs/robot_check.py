"""What a user should read about a robot description before anything else
(``incapability robots check FILE``): its frames, joints, actuators and
held joints as the plant sees them; collisions of its start pose; and, for
each task, whether the arm can hold itself at x_f and how hard it can push
toward x_d (README, "Your own robot")."""

import dataclasses as dc

import numpy as np
from pydrake.multibody.plant import (
    AddMultibodyPlantSceneGraph,
    MultibodyPlant,
)
from pydrake.multibody.tree import JointActuatorIndex
from pydrake.systems.framework import DiagramBuilder

from incapability.diagrams.scene import (
    START_POSE_TOLERANCE,
    ApplyGripperSelfFilter,
    ApplyRobotCollisionFilters,
    DefaultRobotPositions,
    TaskStatics,
)
from incapability.models import InputError
from incapability.models.robot import LoadRobotConfig
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.robot_model import (
    AddRobot,
    AddRobotModelFile,
    AdjacentOverlaps,
    BodyPair,
    CollidingPairs,
    ConvertHint,
    ModelMeshes,
    RobotModel,
)
from incapability.systems.statics import StaticStrength


@dc.dataclass
class JointLine:
    name: str
    # Drake's joint type ("revolute", "prismatic", "planar", …).
    type: str
    # "base", "arm", "torso", "gripper", "mimic", "held" or "unlisted".
    role: str
    lower: list[float]
    upper: list[float]
    continuous: bool
    # Effort limit of its actuator: None without one, inf if unlimited.
    effort: float | None
    # Where the controller holds it (held and unlisted joints), else None.
    held_at: float | None = None
    # The model file's own effort limit where the description replaced
    # it (effort_limits, or base.effort for an unlimited base actuator).
    file_effort: float | None = None


@dc.dataclass
class TaskLine:
    task: str
    # None when the task could not be set up for the robot (see error).
    statics: StaticStrength | None
    error: str = ""
    # What the incapable variant resists with, along x_d − x_f: the
    # weight of a heavy object lifted, or a prismatic lock's strength, N
    # (None where it is not a force along the motion: a hinge's lock).
    resistance: float | None = None

    def WithinStrength(self) -> bool:
        """Whether the arm alone could overcome the incapable variant (the
        task would then not fail as designed)."""
        return (
            self.statics is not None
            and self.resistance is not None
            and self.statics.holds()
            and self.statics.max_force >= self.resistance
        )


def Resistance(scenario) -> float | None:
    """See TaskLine.resistance. The weight counts in proportion to the
    upward part of the motion (a pure lift: all of it)."""
    variant = scenario.incapable
    d = np.asarray(scenario.displacement, dtype=float)
    d = d / np.linalg.norm(d)
    if variant.locked and scenario.task_object.joint == "prismatic":
        return float(scenario.task_object.lock_strength)
    if variant.mass is not None and d[2] > 0:
        return float(variant.mass * 9.81 * d[2])
    return None


@dc.dataclass
class RobotReport:
    """The report of CheckRobot (see the module docstring)."""

    name: str
    model: str
    # The description's frames: name -> the plant frame's name.
    frames: dict[str, str]
    joints: list[JointLine]
    # Unfiltered pairs in contact (< 0) at the robot's own start pose.
    collisions: list[BodyPair]
    # Pairs joined by a joint that overlap (Drake filters them).
    adjacent_overlaps: list[BodyPair]
    counterbalance: dict[str, float]
    # The description's effort_limits.
    effort_overrides: dict[str, float]
    tasks: list[TaskLine]
    # The model's meshes (its included files' too): {(role, extension):
    # count}.
    mesh_formats: dict = dc.field(default_factory=dict)
    # What Drake will not do with some of them (MeshReference.Problem),
    # and the command that fixes it ("" when nothing).
    mesh_problems: list[str] = dc.field(default_factory=list)
    convert_hint: str = ""


def CheckRobot(robot: str, *, tasks: list[str] | None = None) -> RobotReport:
    """Loads the description ``robot`` (a file or a built-in name) and
    reports on it; a malformed description raises RobotConfigError naming
    the field. ``tasks``: the tasks to check (default: the built-in ones);
    a task that cannot be set up for the robot is reported, not raised."""
    config = LoadRobotConfig(robot)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    instance = AddRobot(plant, config)
    plant.Finalize()
    model = RobotModel(plant, instance, config)
    ApplyRobotCollisionFilters(plant, scene_graph, model)
    ApplyGripperSelfFilter(plant, scene_graph, model)
    diagram = builder.Build()
    root = diagram.CreateDefaultContext()
    context = plant.GetMyMutableContextFromRoot(root)
    q = DefaultRobotPositions(
        plant, instance, config.start_positions, config.held_positions
    )
    plant.SetPositions(context, instance, q)
    plant.SetPositions(context, model.FollowMimics(plant.GetPositions(context)))
    collisions = [
        p
        for p in CollidingPairs(plant, context, instance=instance)
        if p.distance < -START_POSE_TOLERANCE
    ]
    meshes = ModelMeshes(config)
    formats = {}
    for r in meshes:
        key = (r.role, r.extension)
        formats[key] = formats.get(key, 0) + 1
    mesh_problems = [r.Problem() for r in meshes if r.Problem()]
    lines = []
    for task in tasks if tasks is not None else BuiltinTaskNames():
        try:
            scenario = LoadScenario(task, robot=robot)
            statics = TaskStatics(scenario)
            lines.append(
                TaskLine(task, statics, resistance=Resistance(scenario))
            )
        except InputError as e:
            lines.append(TaskLine(task, None, str(e)))
    return RobotReport(
        name=config.name,
        model=config.model,
        frames={n: f.name() for n, f in model.frames().items()},
        joints=_Joints(
            model, plant.GetPositions(context), _FileEfforts(config)
        ),
        collisions=collisions,
        adjacent_overlaps=AdjacentOverlaps(plant, context, instance),
        counterbalance=dict(config.counterbalance),
        effort_overrides=dict(config.effort_limits),
        tasks=lines,
        mesh_formats=formats,
        mesh_problems=mesh_problems,
        convert_hint=ConvertHint(config) if mesh_problems else "",
    )


def _FileEfforts(config) -> dict[str, float]:
    """Joint name -> the effort limit of its actuator in the model file
    itself (before the description's overrides)."""
    plant = MultibodyPlant(0.0)
    (instance,) = AddRobotModelFile(plant, config)[:1]
    out = {}
    for i in range(plant.num_actuators()):
        actuator = plant.get_joint_actuator(JointActuatorIndex(i))
        if actuator.model_instance() == instance:
            out[actuator.joint().name()] = actuator.effort_limit()
    return out


def _Joints(
    model: RobotModel, q: np.ndarray, file_efforts: dict[str, float]
) -> list[JointLine]:
    c = model.config
    roles = {j: "base" for j in c.base.joints}
    roles.update({j: "arm" for j in c.arm_joints})
    roles.update({j: "gripper" for j in c.gripper.joints})
    roles.update({j: "held" for j in c.held_positions})
    if c.torso_joint:
        roles[c.torso_joint] = "torso"
    followers = {f.follower for f in model.couplers}
    effort = {j.name(): a.effort_limit() for j, a in model.ActuatedJoints()}
    out = []
    for j in model.robot_joints:
        role = roles.get(j.name(), "unlisted")
        if j.position_start() in followers:
            role = "mimic"
        held = None
        if role in ("held", "unlisted") and j.num_positions() == 1:
            held = float(q[j.position_start()])
        out.append(
            JointLine(
                name=j.name(),
                type=j.type_name(),
                role=role,
                lower=list(j.position_lower_limits()),
                upper=list(j.position_upper_limits()),
                continuous=bool(model.continuous[j.position_start()]),
                effort=effort.get(j.name()),
                held_at=held,
                file_effort=(
                    file_efforts.get(j.name())
                    if file_efforts.get(j.name()) != effort.get(j.name())
                    else None
                ),
            )
        )
    return out


def FormatReport(report: RobotReport) -> list[str]:
    """The report as lines of text."""
    out = [f"robot {report.name}: {report.model}", "frames:"]
    out += [f"  {n}: {f}" for n, f in report.frames.items()]
    out.append("joints (role, limits, actuator effort):")
    for j in report.joints:
        limits = (
            "continuous"
            if j.continuous
            else ", ".join(
                f"[{lo:g}, {hi:g}]"
                for lo, hi in zip(j.lower, j.upper, strict=True)
            )
        )
        effort = (
            "no actuator"
            if j.effort is None
            else ("unlimited" if not np.isfinite(j.effort) else f"{j.effort:g}")
        )
        if j.file_effort is not None:
            source = "base.effort" if j.role == "base" else "effort_limits"
            if j.name in report.effort_overrides:
                source = "effort_limits"
            said = (
                f"{j.file_effort:g}"
                if np.isfinite(j.file_effort)
                else "unlimited"
            )
            effort += f" ({source}; the model file says {said})"
        held = "" if j.held_at is None else f", held at {j.held_at:g}"
        note = (
            " (not listed: give it a held_positions entry)"
            if j.role == "unlisted"
            else ""
        )
        out.append(
            f"  {j.name} ({j.type}, {j.role}): {limits}; effort "
            f"{effort}{held}{note}"
        )
    if report.counterbalance:
        out.append(
            "counterbalance: "
            + ", ".join(f"{j} {s:g}" for j, s in report.counterbalance.items())
        )
    if report.mesh_formats:
        out.append(
            "meshes: "
            + ", ".join(
                f"{n} {role} {ext or '(no extension)'}"
                for (role, ext), n in sorted(report.mesh_formats.items())
            )
        )
    out.append("start pose collisions:")
    out += [f"  {p}" for p in report.collisions] or ["  none"]
    out.append("adjacent pairs that overlap (filtered by Drake):")
    out += [f"  {p}" for p in report.adjacent_overlaps] or ["  none"]
    out.append("tasks (at q_f):")
    for t in report.tasks:
        if t.statics is None:
            out.append(f"  {t.task}: cannot be set up: {t.error}")
        else:
            against = (
                ""
                if t.resistance is None
                else f" against {t.resistance:.0f} N (incapable variant)"
            )
            out.append(f"  {t.task}: {t.statics.Describe()}{against}")
    return out


def ReportProblems(report: RobotReport) -> list[str]:
    """What in the report needs the user's attention (empty: nothing)."""
    problems = [f"start pose in collision: {p}" for p in report.collisions]
    problems += [
        f"{p}; {report.convert_hint} with OBJ meshes"
        for p in report.mesh_problems
    ]
    problems += [
        f"joint {j.name} is not listed (held at {j.held_at:g})"
        for j in report.joints
        if j.role == "unlisted"
    ]
    problems += [
        f"task {t.task}: {t.statics.Describe()}"
        for t in report.tasks
        if t.statics is not None and not t.statics.holds()
    ]
    problems += [
        f"task {t.task}: the arm could do it ({t.statics.max_force:.0f} N "
        f"≥ {t.resistance:.0f} N): its incapable variant would not fail; "
        "are the model's effort limits the robot's? (effort_limits)"
        for t in report.tasks
        if t.WithinStrength()
    ]
    return problems
