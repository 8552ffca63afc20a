"""Builds the robot and a task scene into a MultibodyPlant.

The scene file holds geometry and inertia; the scenario decides how the task
object is held (free, prismatic, revolute), and whether it is locked or how
heavy it is in each variant. The planner uses the same scene with the task
object welded in place, so that its decision variables are the robot's
positions only.
"""

import dataclasses as dc
import logging
from xml.etree import ElementTree

import numpy as np
from pydrake.geometry import (
    AddRigidHydroelasticProperties,
    Box,
    Capsule,
    CollisionFilterDeclaration,
    Cylinder,
    GeometrySet,
    ProximityProperties,
    RoleAssign,
    SceneGraph,
    Sphere,
)
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import (
    AddMultibodyPlantSceneGraph,
    CoulombFriction,
    MultibodyPlant,
)
from pydrake.multibody.tree import (
    ModelInstanceIndex,
    PrismaticJoint,
    PrismaticSpring,
    RevoluteJoint,
    RevoluteSpring,
    WeldJoint,
)
from pydrake.systems.framework import DiagramBuilder

from incapability.models import PackageXml, ResolveUrl
from incapability.models.robot import LoadRobotConfig, RobotConfig
from incapability.models.scenario import ObjectVariant, Scenario, ScenarioError
from incapability.systems.kinematics import (
    IkProblem,
    SolveIkFromSeeds,
    WhyUnreachable,
)
from incapability.systems.lock import LockParameters, LockParametersFor
from incapability.systems.robot_model import (
    AddRobot,
    CollidingPairs,
    RobotModel,
)
from incapability.systems.statics import CalcStaticStrength, StaticStrength

OBJECT_JOINT_NAME = "task_object_joint"
# A start pose whose bodies overlap by less than this (m) is not "in
# collision": bodies modelled touching (a foot on the floor) may overlap by
# rounding.
START_POSE_TOLERANCE = 1e-4

log = logging.getLogger(__name__)


@dc.dataclass
class TaskHandles:
    """What the builders hand back about the models they added."""

    robot: ModelInstanceIndex
    scene: ModelInstanceIndex
    object_body_name: str
    # None when the object is free (it then has a floating joint).
    object_joint_name: str | None
    # The robot's description, and (after FinalizeTaskPlant) its binding to
    # the plant.
    robot_config: RobotConfig
    robot_model: RobotModel | None = None
    # The latch of a jointed object (None for a free or welded one).
    lock: "LockHandles | None" = None


def MakeParser(plant: MultibodyPlant) -> Parser:
    """A parser that resolves ``package://incapability/``."""
    parser = Parser(plant)
    parser.package_map().AddPackageXml(PackageXml())
    return parser


def FinalizeTaskPlant(plant, scene_graph, handles: TaskHandles):
    """Finalizes the plant, binds the robot's description to it
    (``handles.robot_model``) and applies the description's collision
    filter groups."""
    plant.Finalize()
    handles.robot_model = RobotModel(plant, handles.robot, handles.robot_config)
    ApplyRobotCollisionFilters(plant, scene_graph, handles.robot_model)
    ApplyGripperSelfFilter(plant, scene_graph, handles.robot_model)


def ApplyGripperSelfFilter(plant, scene_graph, robot_model: RobotModel):
    """The gripper's bodies (``gripper.bodies``) never collide with each
    other, unless the description says ``gripper.filter_self: false``:
    published grippers' fingers and palm overlap by construction, and a
    finger touching the other finger is not a collision a plan must avoid.
    """
    if scene_graph is None or not robot_model.config.gripper.filter_self:
        return
    geometries = GeometrySet()
    for body in robot_model.gripper_bodies:
        geometries.Add(plant.GetCollisionGeometriesForBody(body))
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeWithin(geometries)
    )


def ApplyRobotCollisionFilters(plant, scene_graph, robot_model: RobotModel):
    """Each of the description's collision_filter_groups never collides
    within itself."""
    if scene_graph is None:
        return
    for group in robot_model.config.collision_filter_groups:
        geometries = GeometrySet()
        for name in group:
            geometries.Add(
                plant.GetCollisionGeometriesForBody(
                    plant.GetBodyByName(name, robot_model.instance)
                )
            )
        scene_graph.collision_filter_manager().Apply(
            CollisionFilterDeclaration().ExcludeWithin(geometries)
        )


def _Frame(plant, name, scene, where, field):
    if name == "world":
        return plant.world_frame()
    if not plant.HasFrameNamed(name, scene):
        frames = sorted(
            plant.get_frame(i).name()
            for i in plant.GetFrameIndices(scene)
            if plant.get_frame(i).name()
        )
        raise ScenarioError(
            f"{where}: field {field!r}: frame {name!r} does not exist in "
            f"the scene; it has {', '.join(frames)}"
        )
    return plant.GetFrameByName(name, scene)


def AddRobotAndScene(
    plant: MultibodyPlant,
    scenario: Scenario,
    *,
    variant: ObjectVariant | None = None,
    weld_object: bool = False,
    give_way_time: float | None = None,
) -> TaskHandles:
    """Adds the robot, the scene and the task object's joint (unfinalized).

    Args:
        plant: an unfinalized plant registered with a SceneGraph.
        scenario: the task.
        variant: the object's variant: its mass is set here (the scene's
            inertia scaled to it), and a jointed object gets its damping,
            spring and the latch of its lock (see systems/lock.py; engaged
            when the variant is locked). None: the scene as it is.
        weld_object: weld the object where the scene puts it (planning).
        give_way_time: when the lock gives way by itself, s.
    """
    robot_config = LoadRobotConfig(scenario.robot)
    robot = AddRobot(plant, robot_config)
    obj = scenario.task_object
    where = f"scenario {scenario.name!r}"
    scene = _AddScene(plant, scenario, variant)
    if not plant.HasBodyNamed(obj.body, scene):
        raise ScenarioError(
            f"{where}: field 'task_object.body': no body {obj.body!r} in "
            f"{scenario.scene}"
        )
    body = plant.GetBodyByName(obj.body, scene)
    for i in plant.GetJointIndices(scene):
        joint = plant.get_joint(i)
        if body.index() in (
            joint.child_body().index(),
            joint.parent_body().index(),
        ):
            raise ScenarioError(
                f"{where}: field 'scene': the object {obj.body!r} already "
                f"has a joint ({joint.name()!r}) in {scenario.scene}; the "
                "scenario adds the task object's joint (field "
                "'task_object.joint'), so remove it from the file"
            )
    joint_name, lock = None, None
    if obj.joint == "free":
        if weld_object:
            X_WB = plant.GetDefaultFloatingBaseBodyPose(body)
            plant.WeldFrames(plant.world_frame(), body.body_frame(), X_WB)
    else:
        parent = _Frame(
            plant, obj.parent_frame, scene, where, "task_object.parent_frame"
        )
        child = _Frame(
            plant, obj.child_frame, scene, where, "task_object.child_frame"
        )
        if plant.HasJointNamed(OBJECT_JOINT_NAME):
            raise ScenarioError(
                f"{where}: field 'scene': it already has a joint "
                f"{OBJECT_JOINT_NAME!r}; the scenario adds the task "
                "object's joint"
            )
        if weld_object:
            plant.AddJoint(
                WeldJoint(OBJECT_JOINT_NAME, parent, child, RigidTransform())
            )
        else:
            joint_name = OBJECT_JOINT_NAME
            lock = _AddJointAndLock(
                plant, scenario, variant, parent, child, give_way_time
            )
    return TaskHandles(
        robot, scene, obj.body, joint_name, robot_config, lock=lock
    )


def _AddScene(plant, scenario: Scenario, variant: ObjectVariant | None):
    """Parses the scene; with a variant's mass, the object's inertia in the
    file is scaled to it first (the mass is a choice made before the run,
    not a change of the context)."""
    path = ResolveUrl(scenario.scene)
    where = f"scenario {scenario.name!r}: field 'scene'"
    mass = None if variant is None else variant.mass
    offset = list(scenario.scene_offset)
    try:
        if mass is None and not any(offset):
            (scene,) = MakeParser(plant).AddModels(path)
        else:
            text = (
                SceneWithMass(path, scenario.task_object.body, mass, where)
                if mass is not None
                else _ReadText(path, where)
            )
            if any(offset):
                text = SceneMoved(text, offset, where)
            (scene,) = MakeParser(plant).AddModelsFromString(text, "sdf")
    except (RuntimeError, ValueError) as e:
        raise ScenarioError(
            f"{where}: {path} is not a loadable SDFormat model with one "
            f"model: {str(e).splitlines()[0] if str(e) else type(e).__name__}"
        ) from None
    return scene


def _ReadText(path: str, where: str) -> str:
    try:
        return open(path, encoding="utf-8").read()
    except OSError as e:
        raise ScenarioError(f"{where}: {path}: {e}") from None


def SceneMoved(text: str, offset, where: str) -> str:
    """The scene's SDFormat text with its model moved by ``offset`` (m,
    world frame): the model's own <pose> translated, so that its links,
    welds to the world and frames all move with it (``scene_offset``:
    where the scene stands relative to the robot)."""
    ElementTree.register_namespace("drake", "http://drake.mit.edu")
    try:
        root = ElementTree.fromstring(text)
    except ElementTree.ParseError as e:
        raise ScenarioError(f"{where}: {e}") from None
    model = root.find("model")
    if model is None:
        raise ScenarioError(f"{where}: no top-level <model> to move")
    pose = model.find("pose")
    if pose is None:
        pose = ElementTree.Element("pose")
        pose.text = "0 0 0 0 0 0"
        model.insert(0, pose)
    values = (pose.text or "").split()
    if pose.attrib.get("relative_to") or len(values) != 6:
        raise ScenarioError(
            f"{where}: the model's <pose> must be six numbers in the world "
            "to move it by scene_offset"
        )
    values = [float(v) for v in values]
    for i in range(3):
        values[i] += float(offset[i])
    pose.text = " ".join(repr(v) for v in values)
    return ElementTree.tostring(root, encoding="unicode")


def SceneWithMass(path: str, body: str, mass: float, where: str) -> str:
    """The scene file's text with ``body``'s mass set to ``mass`` and its
    rotational inertia scaled by the same factor."""
    ElementTree.register_namespace("drake", "http://drake.mit.edu")
    try:
        tree = ElementTree.parse(path)
    except (ElementTree.ParseError, OSError) as e:
        raise ScenarioError(f"{where}: {path}: {e}") from None
    links = [
        link
        for link in tree.getroot().iter("link")
        if link.attrib.get("name") == body
    ]
    inertial = links[0].find("inertial") if links else None
    element = inertial.find("mass") if inertial is not None else None
    if element is None:
        raise ScenarioError(
            f"{where}: {path} has no <link name={body!r}> with an "
            "<inertial><mass> to change for the variant's mass"
        )
    factor = mass / float(element.text)
    element.text = repr(float(mass))
    inertia = inertial.find("inertia")
    if inertia is not None:
        for entry in inertia:
            entry.text = repr(float(entry.text) * factor)
    return ElementTree.tostring(tree.getroot(), encoding="unicode")


@dc.dataclass
class LockHandles:
    """The latch of a jointed task object (systems/lock.py)."""

    actuator_name: str
    parameters: LockParameters


LOCK_ACTUATOR_NAME = "task_object_lock"


def _AddJointAndLock(plant, scenario, variant, parent, child, give_way_time):
    """Adds the object's prismatic or revolute joint, its damping and
    spring, and the actuator its latch acts through."""
    obj = scenario.task_object
    variant = variant or ObjectVariant()
    axis = np.asarray(obj.axis, dtype=float)
    axis /= np.linalg.norm(axis)
    lower, upper = obj.limits or [-np.inf, np.inf]
    prismatic = obj.joint == "prismatic"
    cls = PrismaticJoint if prismatic else RevoluteJoint
    joint = plant.AddJoint(
        cls(
            OBJECT_JOINT_NAME,
            parent,
            child,
            axis,
            lower,
            upper,
            variant.damping,
        )
    )
    if variant.stiffness > 0:
        spring = PrismaticSpring if prismatic else RevoluteSpring
        plant.AddForceElement(spring(joint, 0.0, variant.stiffness))
    parameters, added = LockParametersFor(
        holding=obj.lock_strength,
        deflection=obj.lock_deflection,
        inertia=_JointInertia(child, axis, prismatic),
        time_step=plant.time_step() or 1e-3,
        engaged=variant.locked,
        give_way_time=give_way_time,
    )
    actuator = plant.AddJointActuator(
        LOCK_ACTUATOR_NAME, joint, effort_limit=obj.lock_strength
    )
    actuator.set_default_rotor_inertia(added)
    return LockHandles(LOCK_ACTUATOR_NAME, parameters)


def _JointInertia(child_frame, axis_C, prismatic: bool) -> float:
    """The object's inertia along its joint: its mass for a prismatic joint,
    its moment of inertia about the axis through the child frame's origin
    for a revolute one."""
    body = child_frame.body()
    M_BBo_B = body.default_spatial_inertia()
    if prismatic:
        return float(M_BBo_B.get_mass())
    X_BC = child_frame.GetFixedPoseInBodyFrame()
    M_BCo_C = M_BBo_B.Shift(X_BC.translation()).ReExpress(
        X_BC.rotation().inverse()
    )
    I_C = M_BCo_C.CalcRotationalInertia().CopyToFullMatrix3()
    return float(axis_C @ I_C @ axis_C)


def DefaultRobotPositions(
    plant, robot, overrides: dict[str, float], held: dict[str, float] = None
):
    """Robot positions (in the robot's own order): each joint at mid-range
    (or 0 when unbounded or when 0 is within its limits), then the held
    positions of the robot's description, then overrides.
    """
    overrides = {**(held or {}), **overrides}
    q = np.zeros(plant.num_positions(robot))
    known = set()
    for joint_index in plant.GetJointIndices(robot):
        joint = plant.get_joint(joint_index)
        if joint.num_positions() != 1:
            continue
        known.add(joint.name())
        lo, hi = (
            joint.position_lower_limits()[0],
            joint.position_upper_limits()[0],
        )
        value = 0.0 if lo <= 0.0 <= hi else 0.5 * (lo + hi)
        if joint.name() in overrides:
            value = overrides[joint.name()]
            if not lo <= value <= hi:
                raise ScenarioError(
                    f"field 'start_positions.{joint.name()}': {value} is "
                    f"outside the joint's limits [{lo}, {hi}]"
                )
        q[_RobotIndex(plant, robot, joint)] = value
    unknown = set(overrides) - known
    if unknown:
        raise ScenarioError(
            f"field 'start_positions': unknown joint(s) "
            f"{', '.join(sorted(unknown))}; valid: {', '.join(sorted(known))}"
        )
    return q


def _RobotIndex(plant, robot, joint) -> int:
    """Index of a 1-dof joint's position within the robot's positions."""
    selector = np.zeros(plant.num_positions())
    selector[joint.position_start()] = 1.0
    return int(np.argmax(plant.GetPositionsFromArray(robot, selector)))


def ExcludeGripperObjectCollisions(plant, scene_graph, handles):
    """Filters the intended gripper–object contact pair out of collisions."""
    gripper = GeometrySet()
    for body in handles.robot_model.gripper_bodies:
        gripper.Add(plant.GetCollisionGeometriesForBody(body))
    obj = GeometrySet(
        plant.GetCollisionGeometriesForBody(
            plant.GetBodyByName(handles.object_body_name, handles.scene)
        )
    )
    scene_graph.collision_filter_manager().Apply(
        CollisionFilterDeclaration().ExcludeBetween(gripper, obj)
    )


class UnreachableTarget(ScenarioError):
    """A task's target is out of the robot's reach: the scenario ``field``
    (x_f, approach_offset, displacement) and the tool position ``p_WT``
    (world frame) that IK could not reach, for a view to mark it."""

    def __init__(self, message: str, *, field: str, p_WT):
        super().__init__(message)
        self.field = field
        self.p_WT = np.asarray(p_WT, dtype=float)


@dc.dataclass
class PlanningScene:
    """A continuous plant with the task object welded, for IK and planning."""

    diagram: object
    plant: MultibodyPlant
    scene_graph: SceneGraph
    handles: TaskHandles

    @property
    def robot(self) -> RobotModel:
        """The robot's description bound to this plant."""
        return self.handles.robot_model


def MakePlanningScene(scenario: Scenario) -> PlanningScene:
    """Robot + scene, object welded, gripper–object contact filtered."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    handles = AddRobotAndScene(plant, scenario, weld_object=True)
    FinalizeTaskPlant(plant, scene_graph, handles)
    ExcludeGripperObjectCollisions(plant, scene_graph, handles)
    diagram = builder.Build()
    diagram.set_name(f"planning_scene_{scenario.name}")
    return PlanningScene(diagram, plant, scene_graph, handles)


@dc.dataclass
class TaskConfigurations:
    """The robot configurations that define a task (plant order, robot
    positions of the planning scene)."""

    # Start configuration q_s.
    q_s: np.ndarray
    # A configuration with the tool frame at x_f in the scenario's
    # orientation, nearest to q_s (the base stays at q_s).
    q_f: np.ndarray


def SolveTaskConfigurations(
    planning_scene: PlanningScene, scenario: Scenario, *, num_seeds: int = 8
) -> TaskConfigurations:
    """Computes q_s and q_f; raises ScenarioError if x_f is unreachable.

    q_f solves IK (tool frame at x_f in orientation rpy_f, collision-free,
    base and torso at q_s) from q_s and from ``num_seeds - 1`` further seeds
    drawn with a fixed seed; the solution nearest to q_s wins.
    """
    robot_model = planning_scene.robot
    CheckBaseFree(robot_model, scenario)
    q_s = StartConfiguration(planning_scene, scenario)
    context = planning_scene.diagram.CreateDefaultContext()
    free = robot_model.FreeMask(base=False)
    q_nominal = robot_model.SetGripper(q_s, scenario.gripper_open)
    problem = IkProblem(
        p_WT=np.asarray(scenario.x_f),
        q_nominal=q_nominal,
        R_WT=RollPitchYaw(scenario.rpy_f).ToRotationMatrix(),
        free=free,
    )
    result = SolveIkFromSeeds(
        planning_scene, context, problem, num_seeds=num_seeds
    )
    if not result.success:
        why = WhyUnreachable(
            planning_scene, context, problem, num_seeds=num_seeds
        )
        raise UnreachableTarget(
            f"scenario {scenario.name!r}: field 'x_f': the tool frame cannot "
            f"reach {list(scenario.x_f)} in orientation rpy_f "
            f"{list(scenario.rpy_f)}: {why}",
            field="x_f",
            p_WT=scenario.x_f,
        )
    return TaskConfigurations(
        q_s=q_s, q_f=robot_model.Unwrap(result.q, q_nominal)
    )


def StartConfiguration(planning_scene, scenario: Scenario) -> np.ndarray:
    """q_s of the planning scene's plant: the scenario's start positions
    over the robot's held positions, mimic joints following, and the
    scenario's gripper values checked against the gripper's limits."""
    plant = planning_scene.plant
    robot_model = planning_scene.robot
    q_s = DefaultRobotPositions(
        plant,
        planning_scene.handles.robot,
        scenario.start_positions,
        robot_model.config.held_positions,
    )
    for field in ("gripper_open", "gripper_command"):
        problem = robot_model.GripperValueProblem(
            getattr(scenario, field), command=field == "gripper_command"
        )
        if problem:
            raise ScenarioError(
                f"scenario {scenario.name!r}: field {field!r}: {problem} "
                f"(robot {robot_model.config.name!r})"
            )
    q_s = robot_model.FollowMimics(q_s)
    CheckStartPose(planning_scene, scenario, q_s)
    return q_s


def CheckBaseFree(robot_model: RobotModel, scenario: Scenario):
    """A task that frees a base the robot does not have is refused."""
    if scenario.base_free and not robot_model.has_base():
        name = robot_model.config.name
        raise ScenarioError(
            f"scenario {scenario.name!r}: field 'base_free': robot "
            f"{name!r} has a fixed base (base.type 'none'), so the base "
            "cannot move; set base_free: false (for this robot only: "
            f"per_robot: {{{name}: {{base_free: false}}}})"
        )


def CheckStartPose(planning_scene, scenario: Scenario, q_s: np.ndarray):
    """The start pose q_s (the robot's held and start positions under the
    scenario's) must be free of collision; the error names every pair."""
    plant = planning_scene.plant
    root = planning_scene.diagram.CreateDefaultContext()
    context = plant.GetMyMutableContextFromRoot(root)
    plant.SetPositions(context, q_s)
    pairs = [
        p
        for p in CollidingPairs(
            plant, context, instance=planning_scene.handles.robot
        )
        if p.distance < -START_POSE_TOLERANCE
    ]
    if pairs:
        config = planning_scene.robot.config
        instance = plant.GetModelInstanceName(planning_scene.handles.robot)
        gripper = {f"{instance}::{b}" for b in config.gripper.bodies}
        hint = (
            "; the gripper's own bodies overlap: gripper.filter_self: true "
            "(the default) filters them"
            if any({p.body_a, p.body_b} <= gripper for p in pairs)
            else ""
        )
        raise ScenarioError(
            f"scenario {scenario.name!r}: field 'start_positions': the "
            f"start pose of robot {config.name!r} "
            f"(its held_positions and start_positions under the "
            f"scenario's) is in collision: "
            f"{'; '.join(map(str, pairs))}; move the joints, or filter "
            "pairs that overlap by construction (collision_filter_groups "
            f"in the robot's description){hint}"
        )


# Task-object geometry closer than this to x_f is what the fingers close
# on (they reach about 2 cm beyond the tool frame), m.
GRASP_REACH = 0.01
# The mesh resolution of the built-in handles' rigid hydroelastic bars, m.
GRASP_RESOLUTION_HINT = 0.02


def GraspedGeometries(plant, scene_graph, handles, p_WG) -> dict:
    """The task object's collision geometries within GRASP_REACH of the
    grasp point p_WG (world frame) with the object as the scene draws it,
    each with its pose in the world: a signed-distance query of SceneGraph
    on the finalized plant's default context (any shape)."""
    plant_context = plant.CreateDefaultContext()
    sg_context = scene_graph.CreateDefaultContext()
    scene_graph.get_source_pose_port(plant.get_source_id()).FixValue(
        sg_context, plant.get_geometry_pose_output_port().Eval(plant_context)
    )
    query = scene_graph.get_query_output_port().Eval(sg_context)
    body = plant.GetBodyByName(handles.object_body_name, handles.scene)
    mine = set(plant.GetCollisionGeometriesForBody(body))
    return {
        d.id_G: query.GetPoseInWorld(d.id_G)
        for d in query.ComputeSignedDistanceToPoint(
            np.asarray(p_WG, dtype=float), GRASP_REACH
        )
        if d.id_G in mine and d.distance <= GRASP_REACH
    }


# A body of revolution whose axis is within this angle's cosine of the
# task's motion is pulled along its axis (a cup lifted by its side).
ALONG_AXIS_COS = 0.9


def PulledAlongItsAxis(shape, X_WG, displacement) -> bool:
    """Whether ``shape`` (posed X_WG) is a cylinder or capsule that the
    task's motion pulls along its own axis.

    Two finger pads across such a body hold it with point contact: the pull
    meets friction at both pads and passes through the line between them,
    so nothing turns the body about that line. Rigid hydroelastic contact
    then holds worse, not better (measured, lift with the PR2-like over 4
    repetitions: drift 5.42 mm with the cup rigid hydroelastic, 1.54 mm
    with point contact; a 5 mm press instead of 15 mm: 4.36 vs 0.93 mm):
    SAP's friction on a compliant pad's patch lets the load creep. Pulled
    across its axis (a handle bar), point contact lets the bar roll and
    slide out (a user's drawer: 47.6 mm, 3.9 mm with the property)."""
    if not isinstance(shape, (Cylinder, Capsule)):
        return False
    d = np.asarray(displacement, dtype=float)
    if np.linalg.norm(d) == 0.0:
        return False
    axis = X_WG.rotation().matrix()[:, 2]
    return abs(axis @ d) / np.linalg.norm(d) >= ALONG_AXIS_COS


def GiveGraspContactProperties(
    plant, scene_graph, handles, scenario: Scenario
) -> list[str]:
    """Gives the geometry the gripper closes on what a contact grasp needs,
    and returns one sentence per change (also logged as a warning).

    The robot's finger pads are compliant hydroelastic; against geometry
    without hydroelastic properties they fall back to point contact, which
    on a bar touches each pad at one point and lets the bar roll and slide
    out (a user's drawer drifted 47.6 mm, 3.9 mm with the property). So the
    task object's geometry within GRASP_REACH of x_f gets
    ``rigid_hydroelastic`` (resolution hint GRASP_RESOLUTION_HINT, or the
    shape's size if smaller) when it has no hydroelastic properties, and
    a friction coefficient of 1 when it has none; except a cylinder or
    capsule the task pulls along its axis (a cup lifted), which point
    contact holds better (PulledAlongItsAxis). Only when the hand
    closes on the object (gripper_command differs from gripper_open).
    Call on the finalized plant, before the diagram is built.
    """
    if scenario.gripper_command == scenario.gripper_open:
        return []
    inspector = scene_graph.model_inspector()
    source = plant.get_source_id()
    notes = []
    grasped = GraspedGeometries(plant, scene_graph, handles, scenario.x_f)
    for g, X_WG in grasped.items():
        old = inspector.GetProximityProperties(g)
        if old is not None and old.HasProperty(
            "hydroelastic", "compliance_type"
        ):
            continue
        if PulledAlongItsAxis(
            inspector.GetShape(g), X_WG, scenario.displacement
        ):
            continue
        props = ProximityProperties(old) if old is not None else None
        props = props or ProximityProperties()
        added = ["rigid_hydroelastic"]
        hint = min(GRASP_RESOLUTION_HINT, _ShapeSize(inspector.GetShape(g)))
        AddRigidHydroelasticProperties(resolution_hint=hint, properties=props)
        if not props.HasProperty("material", "coulomb_friction"):
            props.AddProperty(
                "material", "coulomb_friction", CoulombFriction(1.0, 1.0)
            )
            added.append("friction 1.0")
        scene_graph.AssignRole(source, g, props, RoleAssign.kReplace)
        note = (
            f"scenario {scenario.name!r}: the gripper closes on "
            f"{inspector.GetName(g)!r} of {handles.object_body_name!r}, "
            "which has no hydroelastic properties (point contact lets a "
            f"grasp slide); gave it {', '.join(added)} (mesh resolution "
            f"{hint:g} m). Add <drake:rigid_hydroelastic/> to its "
            "<collision> in the scene to say so yourself."
        )
        log.warning(note)
        notes.append(note)
    return notes


def _ShapeSize(shape) -> float:
    """A small dimension of a shape (the resolution a rigid mesh of it
    needs), m; the built-in hint for shapes without one."""
    if isinstance(shape, (Cylinder, Capsule)):
        return 2.0 * shape.radius()
    if isinstance(shape, Sphere):
        return 2.0 * shape.radius()
    if isinstance(shape, Box):
        return float(min(shape.size()))
    return GRASP_RESOLUTION_HINT


def TaskStrength(scenario: Scenario) -> float:
    """The arm's largest static force along x_d − x_f at q_f, N (see
    MaxToolForce; base and torso are taken as strong enough; 0 when the
    arm cannot hold itself there)."""
    return TaskStatics(scenario).max_force


def TaskStatics(scenario: Scenario) -> StaticStrength:
    """The arm's statics at q_f pushing toward x_d: whether it holds
    itself against gravity at x_f (counterbalance included), joint by
    joint, and its largest static force along x_d − x_f."""
    planning_scene = MakePlanningScene(scenario)
    q_f = SolveTaskConfigurations(planning_scene, scenario).q_f
    return CalcStaticStrength(
        planning_scene.robot,
        planning_scene.plant.CreateDefaultContext(),
        q_f,
        scenario.displacement,
    )
