"""A diagram in which the robot tracks a commanded trajectory in physics.

The plant is discrete (1 ms). The controller (diagrams/controller.py) is
joint PD plus inverse-dynamics feedforward on a robot-only plant, saturated at
each actuator's effort limit, so that what the robot can and cannot do is
decided by physics.
"""

import dataclasses as dc
import functools

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration, GeometrySet
from pydrake.math import RollPitchYaw
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    DiscreteContactSolver,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    Adder,
    ConstantVectorSource,
    MatrixGain,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from incapability.diagrams.controller import (
    MakeRobotController,
)
from incapability.diagrams.scene import (
    AddRobotAndScene,
    FinalizeTaskPlant,
    GiveGraspContactProperties,
    MakePlanningScene,
    SolveTaskConfigurations,
    TaskHandles,
    UnreachableTarget,
)
from incapability.models.grasp import JointSignsAndOffsets
from incapability.models.scenario import Scenario, ScenarioError
from incapability.systems.kinematics import (
    IkProblem,
    IkResult,
    PointsInBody,
    PoseVector,
    SolveIkFromSeeds,
    WhyUnreachable,
)
from incapability.systems.lock import Lock
from incapability.systems.task_sequencing import NominalTask


def AddRobotController(
    builder: DiagramBuilder,
    plant: MultibodyPlant,
    handles: TaskHandles,
    q_nominal: np.ndarray,
):
    """Adds the robot's controller (see diagrams/controller.py) between the
    plant's robot state and actuation, and gives the plant's robot actuators
    their PD (SAP's, implicit); returns it. Its ``desired_state``
    input is still to be connected. A base with no actuator is driven
    through the plant's applied generalized forces."""
    robot = handles.robot
    controller = builder.AddSystem(
        MakeRobotController(q_nominal, handles.robot_config)
    )
    _SetActuatorPdGains(plant, handles, controller.actuator_pd_gains())
    builder.Connect(
        plant.get_state_output_port(robot),
        controller.get_estimated_state_input_port(),
    )
    builder.Connect(
        controller.get_actuation_output_port(),
        plant.get_actuation_input_port(robot),
    )
    builder.Connect(
        controller.get_actuator_desired_state_output_port(),
        plant.get_desired_state_input_port(robot),
    )
    # The controller's base force and counterbalance force are over the
    # robot's velocities; the plant's port is over all of them.
    robot_model = handles.robot_model
    base_force = robot_model.has_base() and (
        not np.isfinite(
            robot_model.EffortLimits()[robot_model.base_velocities]
        ).all()
    )
    counterbalance = bool(robot_model.counterbalance.any())
    if base_force or counterbalance:
        n_robot = plant.num_velocities(robot)
        S = np.zeros((plant.num_velocities(), n_robot))
        for i in range(n_robot):
            column = np.zeros(plant.num_velocities())
            plant.SetVelocitiesInArray(robot, np.eye(n_robot)[i], column)
            S[:, i] = column
        forces = builder.AddNamedSystem("robot_forces", Adder(2, n_robot))
        builder.Connect(
            controller.get_base_force_output_port(), forces.get_input_port(0)
        )
        builder.Connect(
            controller.get_counterbalance_force_output_port(),
            forces.get_input_port(1),
        )
        to_plant = builder.AddNamedSystem(
            "robot_forces_to_plant", MatrixGain(S)
        )
        builder.Connect(forces.get_output_port(), to_plant.get_input_port())
        builder.Connect(
            to_plant.get_output_port(),
            plant.get_applied_generalized_force_input_port(),
        )
    return controller


@dc.dataclass
class TaskPlant:
    plant: MultibodyPlant
    scene_graph: object
    handles: TaskHandles
    # The latch of a jointed task object (systems/lock.py), or None.
    lock: Lock | None
    # What the scene was given so that the grasp holds (one sentence each;
    # see GiveGraspContactProperties).
    contact_notes: list[str] = dc.field(default_factory=list)


def DefaultPlantConfig() -> MultibodyPlantConfig:
    """The simulated plant: 1 ms discrete steps with SAP, hydroelastic
    contact where both geometries have hydroelastic properties (the finger
    pads on a handle) and point contact elsewhere."""
    return MultibodyPlantConfig(
        time_step=1e-3,
        discrete_contact_approximation="sap",
        contact_model="hydroelastic_with_fallback",
    )


def AddTaskPlant(
    builder,
    scenario: Scenario,
    *,
    capable: bool,
    plant_config: MultibodyPlantConfig | None = None,
    give_way_time: float | None = None,
) -> TaskPlant:
    """Adds the discrete plant with robot and scene, and the latch of a
    jointed object (engaged in the incapable variant, see systems/lock.py),
    wired to the object's joint. The grasp is contact and friction: nothing
    joins the hand to the object. The plant's contact solver must be SAP
    (any approximation but TAMSI): the robot's joint PD is SAP's
    (AddRobotController), which TAMSI would silently ignore.

    Args:
        plant_config: see DefaultPlantConfig.
        give_way_time: when the lock gives way by itself, s (None: never).
    """
    config = plant_config or DefaultPlantConfig()
    if config.time_step <= 0:
        raise ScenarioError(
            "plant.time_step: the task plant is discrete (SAP); expected a "
            f"time step > 0, got {config.time_step}"
        )
    plant, scene_graph = AddMultibodyPlant(config, builder)
    if plant.get_discrete_contact_solver() != DiscreteContactSolver.kSap:
        raise ScenarioError(
            "plant.discrete_contact_approximation: the robot's joints are "
            "held by SAP's PD on their actuators, which the TAMSI solver "
            f"ignores; got {config.discrete_contact_approximation!r}, "
            "expected 'sap', 'similar', 'lagged' or '' (lagged)"
        )
    handles = AddRobotAndScene(
        plant,
        scenario,
        variant=scenario.variant(capable),
        give_way_time=give_way_time,
    )
    FinalizeTaskPlant(plant, scene_graph, handles)
    notes = GiveGraspContactProperties(plant, scene_graph, handles, scenario)
    lock = None
    if handles.lock is not None:
        lock = builder.AddNamedSystem(
            "lock", Lock(parameters=handles.lock.parameters)
        )
        joint = plant.GetJointByName(handles.object_joint_name)
        S = np.zeros((2, plant.num_multibody_states()))
        S[0, joint.position_start()] = 1.0
        S[1, plant.num_positions() + joint.velocity_start()] = 1.0
        select = builder.AddNamedSystem("lock_joint_state", MatrixGain(S))
        builder.Connect(plant.get_state_output_port(), select.get_input_port())
        builder.Connect(
            select.get_output_port(), lock.get_joint_state_input_port()
        )
        builder.Connect(
            lock.get_actuation_output_port(),
            plant.get_actuation_input_port(handles.scene),
        )
    return TaskPlant(plant, scene_graph, handles, lock, contact_notes=notes)


def _SetActuatorPdGains(plant, handles: TaskHandles, gains: dict):
    """Gives each of the robot's actuators in ``plant`` its PD gains (by
    its joint's name; see diagrams/controller.py)."""
    for i in plant.GetJointActuatorIndices(handles.robot):
        actuator = plant.get_joint_actuator(i)
        actuator.set_controller_gains(gains[actuator.joint().name()])


def ObjectPointTracker(plant, handles: TaskHandles, p_W0: np.ndarray):
    """Returns f(plant_context) -> the world position of the object point
    that was at p_W0 when f was made (for displacement measurements)."""

    body = plant.GetBodyByName(handles.object_body_name, handles.scene)

    def Make(context):
        X_WB0 = body.EvalPoseInWorld(context)
        p_B = X_WB0.inverse() @ np.asarray(p_W0)

        def Track(ctx):
            return body.EvalPoseInWorld(ctx) @ p_B

        return Track

    return Make


@dc.dataclass
class NominalTaskResult:
    """What a nominal task execution measured (all in the world frame)."""

    # Displacement of the object point that started at x_f, m.
    object_displacement: np.ndarray
    # Final tool frame position minus x_f, m.
    tool_displacement: np.ndarray
    # The tool target the command went to (x_d).
    target: np.ndarray
    # Largest motion of the tool point in the object's frame from the
    # closed grasp on, m (how far the hand slipped on the object).
    slip: float = 0.0


# How far the tool at x_d may turn from its orientation at q_f when the
# hand slides a grasped object (GoalOrientation), rad. At the IK's default
# 0.02 rad, q_f and q_goal may each sit at the bound, 0.04 rad apart:
# panel_slide_0013 (seed 0) then ended its command 7.0 mm short of x_d,
# 1.7 mm at 1e-3.
SLIDE_ORIENTATION_TOLERANCE = 1e-3


def GoalOrientation(
    planning_scene, context, scenario: Scenario, q_f: np.ndarray
) -> dict:
    """The orientation constraint of the tool at x_d, as IkProblem's
    ``R_WT`` (and ``orientation_tolerance``): ``rpy_d`` when the scenario
    gives it; else, when the hand grasps an object on a prismatic joint,
    R_WT(q_f) within SLIDE_ORIENTATION_TOLERANCE; else none (free).

    A slide translates what it slides, so a grasped handle keeps its
    orientation, and a goal that turns the hand against it is resisted by
    the grip's friction: the arm's joint stiffness is loaded until the
    pads creep, which SAP's regularized friction lets them do slowly.
    With the orientation free, the goal of a generated sliding panel
    (panel_slide_0013, seed 0) turned the hand 0.156 rad about the bar;
    when the command arrived the grip held 3.4 N·m about the bar, the
    wrist was bent 0.087 rad (3.4 / 40 N·m/rad) and the tool stood 24 mm
    short of x_d, closing with a time constant near 6 s (issue 20).

    Args:
        context: a context of ``planning_scene.diagram`` (scratch space).
    """
    if scenario.rpy_d:
        return {"R_WT": RollPitchYaw(scenario.rpy_d).ToRotationMatrix()}
    grasped = scenario.gripper_command != scenario.gripper_open
    if not grasped or scenario.task_object.joint != "prismatic":
        return {}
    plant = planning_scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q_f)
    ee_frame = planning_scene.robot.ee_frame
    return {
        "R_WT": ee_frame.CalcPoseInWorld(plant_context).rotation(),
        "orientation_tolerance": SLIDE_ORIENTATION_TOLERANCE,
    }


def GoalContext(planning_scene):
    """A context of ``planning_scene.diagram`` in which the robot's pairs
    with the task object's collision geometries are filtered, in this
    context only (the planning scene's model and its other contexts keep
    their filters).

    The planning scene welds the task object where it starts, and the
    nominal motion carries it away: at x_d a push's hand stands where the
    object's near face was, a slide's hand where its handle was. Against
    everything else, the fixed scene and the robot itself, q_goal keeps
    the clearance the other task configurations keep (IkProblem's
    min_distance). Solved with no collision constraint at all, the goal
    of a generated forward push (table_box_0442) put the PR2-like's
    tucked left arm 14.4 mm into the table, and the capable run's base
    stopped 43.7 mm short of its command.
    """
    plant = planning_scene.plant
    handles = planning_scene.handles
    robot = GeometrySet()
    for index in plant.GetBodyIndices(handles.robot):
        robot.Add(plant.GetCollisionGeometriesForBody(plant.get_body(index)))
    task_object = plant.GetBodyByName(handles.object_body_name, handles.scene)
    root = planning_scene.diagram.CreateDefaultContext()
    scene_graph = planning_scene.scene_graph
    scene_graph.collision_filter_manager(
        scene_graph.GetMyMutableContextFromRoot(root)
    ).Apply(
        CollisionFilterDeclaration().ExcludeBetween(
            robot,
            GeometrySet(plant.GetCollisionGeometriesForBody(task_object)),
        )
    )
    return root


def GoalProblem(
    planning_scene, goal_context, scenario: Scenario, q_f: np.ndarray
) -> IkProblem:
    """q_goal's IK: the tool at x_d nearest q_f, in the orientation
    GoalOrientation gives, the base moving if the task allows, clear of
    all but the task object (solve it in GoalContext's context)."""
    return IkProblem(
        p_WT=np.asarray(scenario.x_d, dtype=float),
        q_nominal=q_f,
        free=planning_scene.robot.FreeMask(base=scenario.base_free),
        **GoalOrientation(planning_scene, goal_context, scenario, q_f),
    )


def SolveGoal(planning_scene, goal_context, problem: IkProblem) -> IkResult:
    """SolveIkFromSeeds on ``problem`` (GoalProblem's), its first seed the
    goal solved without the collision constraint: the nearest
    configuration at x_d, which the constraint then moves clear when it
    is not. From q_f itself, SNOPT ran out of major iterations
    (IK_MAX_ITERATIONS) on a generated push whose unconstrained goal
    clears the scene by 29 mm (table_box_0085, base free), and from all
    seven further seeds too."""
    free = SolveIkFromSeeds(
        planning_scene,
        goal_context,
        dc.replace(problem, min_distance=None),
        spread=0.3,
    )
    if free.success:
        problem = dc.replace(problem, q_seed=free.q)
    return SolveIkFromSeeds(planning_scene, goal_context, problem, spread=0.3)


def MakeNominalTask(planning_scene, scenario: Scenario) -> NominalTask:
    """q_s, q_pre (tool at x_f + approach_offset), q_f and q_goal (see
    GoalProblem and GoalContext)."""
    robot_model = planning_scene.robot
    configurations = SolveTaskConfigurations(planning_scene, scenario)
    q_f = configurations.q_f
    context = planning_scene.diagram.CreateDefaultContext()
    goal_context = GoalContext(planning_scene)
    # Each problem, the context it is solved in, and how.
    problems = {
        "approach_offset": (
            IkProblem(
                p_WT=np.add(scenario.x_f, scenario.approach_offset),
                q_nominal=q_f,
                R_WT=RollPitchYaw(scenario.rpy_f).ToRotationMatrix(),
                free=robot_model.FreeMask(base=False),
            ),
            context,
            functools.partial(SolveIkFromSeeds, spread=0.3),
        ),
        "displacement": (
            GoalProblem(planning_scene, goal_context, scenario, q_f),
            goal_context,
            SolveGoal,
        ),
    }
    results = {}
    for name, (problem, problem_context, solve) in problems.items():
        result = solve(planning_scene, problem_context, problem)
        if not result.success:
            why = WhyUnreachable(
                planning_scene, problem_context, problem, spread=0.3
            )
            target = (
                "x_f + approach_offset"
                if name != "displacement"
                else ("x_d = x_f + displacement")
            )
            raise UnreachableTarget(
                f"scenario {scenario.name!r}: field {name!r}: the tool "
                f"cannot reach {target} "
                f"{[round(float(v), 4) for v in problem.p_WT]}: {why}",
                field=name,
                p_WT=problem.p_WT,
            )
        results[name] = result
    pre, goal = results["approach_offset"], results["displacement"]
    signs, offsets = JointSignsAndOffsets(robot_model.config.gripper)
    return NominalTask(
        q_s=configurations.q_s,
        q_pre=pre.q,
        q_f=q_f,
        q_goal=goal.q,
        fingers=list(robot_model.gripper_positions),
        mimics=[
            (c.follower, c.driver, c.ratio, c.offset)
            for c in robot_model.couplers
        ],
        gripper_open=scenario.gripper_open,
        gripper_command=scenario.gripper_command,
        finger_signs=list(signs),
        finger_offsets=list(offsets),
    )


def SimulateNominalTask(
    scenario: Scenario,
    *,
    capable: bool,
    close_time: float = 0.5,
    move_time: float = 1.5,
    hold_time: float = 1.5,
) -> NominalTaskResult:
    """The robot starts at q_f (tool at x_f), closes the gripper, then
    commands the nominal task motion and holds it, at its effort limits.

    This is the physical ground truth of a task: the incapable variant's
    object must stay put, the capable variant's must follow, and a grasped
    object must not slip in the hand.
    """
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    q_f, q_goal, target = nominal.q_f, nominal.q_goal, scenario.x_d

    builder = DiagramBuilder()
    task_plant = AddTaskPlant(builder, scenario, capable=capable)
    plant, handles = task_plant.plant, task_plant.handles
    controller = AddRobotController(builder, plant, handles, q_f)
    q_grip = nominal.Closed(q_f)
    q_goal = nominal.Closed(q_goal)
    t_move = 2.0 * close_time
    times = [0.0, close_time, t_move, t_move + move_time]
    knots = np.stack([q_f, q_grip, q_grip, q_goal], axis=1)
    source = builder.AddNamedSystem(
        "command",
        TrajectorySource(
            PiecewisePolynomial.FirstOrderHold(times, knots),
            output_derivative_order=1,
            zero_derivatives_beyond_limits=True,
        ),
    )
    builder.Connect(
        source.get_output_port(), controller.get_desired_state_input_port()
    )
    # The command is piecewise linear: no acceleration feedforward.
    zero = builder.AddNamedSystem(
        "zero_acceleration", ConstantVectorSource(np.zeros(len(q_f)))
    )
    builder.Connect(
        zero.get_output_port(),
        controller.get_desired_acceleration_input_port(),
    )
    diagram = builder.Build()
    simulator = Simulator(diagram)
    plant_context = plant.GetMyMutableContextFromRoot(
        simulator.get_mutable_context()
    )
    plant.SetPositions(plant_context, handles.robot, q_f)
    track = ObjectPointTracker(plant, handles, scenario.x_f)(plant_context)
    simulator.AdvanceTo(t_move)
    tool = handles.robot_model.ee_frame
    body = plant.GetBodyByName(handles.object_body_name, handles.scene)

    def ToolInObject():
        X_WB = body.EvalPoseInWorld(plant_context)
        p_WT = tool.CalcPoseInWorld(plant_context).translation()
        return PointsInBody(p_WT, PoseVector(X_WB))[0]

    p_BT0 = ToolInObject()
    slip = 0.0
    t_end = t_move + move_time + hold_time
    for t in np.arange(t_move, t_end, 0.01) + 0.01:
        simulator.AdvanceTo(t)
        slip = max(slip, float(np.linalg.norm(ToolInObject() - p_BT0)))
    p_WT = tool.CalcPoseInWorld(plant_context).translation()
    return NominalTaskResult(
        object_displacement=track(plant_context) - scenario.x_f,
        tool_displacement=p_WT - scenario.x_f,
        target=target,
        slip=slip,
    )
