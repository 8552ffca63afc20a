"""A diagram in which the robot tracks a commanded trajectory in physics.

The plant is discrete (1 ms). The controller (diagrams/controller.py) is
joint PD plus inverse-dynamics feedforward on a robot-only plant, saturated at
each actuator's effort limit, so that what the robot can and cannot do is
decided by physics.
"""

import dataclasses as dc

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import (
    AddMultibodyPlant,
    MultibodyPlant,
    MultibodyPlantConfig,
)
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import (
    ConstantVectorSource,
    MatrixGain,
    TrajectorySource,
)
from pydrake.trajectories import PiecewisePolynomial

from incapability.diagrams.controller import MakeRobotController
from incapability.diagrams.scene import (
    AddRobotAndScene,
    ApplyObjectVariant,
    FinalizeTaskPlant,
    MakePlanningScene,
    ObjectPose,
    SolveTaskConfigurations,
    TaskHandles,
)
from incapability.models.scenario import Scenario, ScenarioError
from incapability.systems.kinematics import IkProblem, SolveIkFromSeeds
from incapability.systems.robot_model import EndEffectorFrameName
from incapability.systems.task_sequencing import NominalTask

# Time step of the simulated plant, s.
TIME_STEP = 1e-3


def AddRobotController(
    builder: DiagramBuilder,
    plant: MultibodyPlant,
    handles: TaskHandles,
    q_nominal: np.ndarray,
):
    """Adds the robot's controller (see diagrams/controller.py) between the
    plant's robot state and actuation; returns it. Its ``desired_state``
    input is still to be connected. A base with no actuator is driven
    through the plant's applied generalized forces."""
    robot = handles.robot
    controller = builder.AddSystem(
        MakeRobotController(q_nominal, handles.robot_config)
    )
    builder.Connect(
        plant.get_state_output_port(robot),
        controller.get_estimated_state_input_port(),
    )
    builder.Connect(
        controller.get_actuation_output_port(),
        plant.get_actuation_input_port(robot),
    )
    # The controller's base force is over the robot's velocities; the
    # plant's port is over all of them.
    robot_model = handles.robot_model
    if (
        robot_model.has_base()
        and not np.isfinite(
            robot_model.EffortLimits()[robot_model.base_velocities]
        ).all()
    ):
        n_robot = plant.num_velocities(robot)
        S = np.zeros((plant.num_velocities(), n_robot))
        for i in range(n_robot):
            column = np.zeros(plant.num_velocities())
            plant.SetVelocitiesInArray(robot, np.eye(n_robot)[i], column)
            S[:, i] = column
        to_plant = builder.AddNamedSystem("base_force_to_plant", MatrixGain(S))
        builder.Connect(
            controller.get_base_force_output_port(),
            to_plant.get_input_port(),
        )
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
    # The grasp's constraint (inactive by default), or None.
    grasp_constraint: object | None


def AddTaskPlant(
    builder, scenario: Scenario, *, capable: bool, X_WO: RigidTransform
) -> TaskPlant:
    """Adds the discrete plant with robot and scene.

    The variant's mass and lock are context values: apply them with
    ``ApplyObjectVariant`` on the plant's context. When the scenario grasps,
    a ball constraint (or a weld) joins the tool frame to the object at x_f.
    It starts inactive (``SetConstraintActiveStatus`` turns it on once the
    fingers have closed): a friction grasp of compliant point contacts did
    not hold under saturated joints in a prototype, and the grasp's strength
    is not what these tasks are about.

    Args:
        X_WO: the task object's pose in the scene (from the planning scene),
            used to express the grasp in the object's frame.
    """
    config = MultibodyPlantConfig(
        time_step=TIME_STEP,
        # SAP supports joint locking (the locked door, handle, shelf) and
        # the grasp's weld constraint.
        discrete_contact_approximation="sap",
    )
    plant, scene_graph = AddMultibodyPlant(config, builder)
    handles = AddRobotAndScene(
        plant, scenario, variant=scenario.variant(capable)
    )
    grasp = None
    tool = plant.GetFrameByName(
        EndEffectorFrameName(handles.robot_config), handles.robot
    )
    obj = plant.GetBodyByName(handles.object_body_name, handles.scene)
    X_BT = tool.GetFixedPoseInBodyFrame()
    if scenario.grasp == "ball":
        grasp = plant.AddBallConstraint(
            tool.body(),
            X_BT.translation(),
            obj,
            X_WO.inverse() @ np.asarray(scenario.x_f),
        )
    elif scenario.grasp == "weld":
        X_WT = RigidTransform(RollPitchYaw(scenario.rpy_f), scenario.x_f)
        grasp = plant.AddWeldConstraint(
            tool.body(), X_BT, obj, X_WO.inverse() @ X_WT
        )
    FinalizeTaskPlant(plant, scene_graph, handles)
    return TaskPlant(plant, scene_graph, handles, grasp)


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


def MakeNominalTask(planning_scene, scenario: Scenario) -> NominalTask:
    """q_s, q_pre (tool at x_f + approach_offset), q_f and q_goal (tool at
    x_d nearest q_f, the base moving if the task allows)."""
    robot_model = planning_scene.robot
    configurations = SolveTaskConfigurations(planning_scene, scenario)
    q_f = configurations.q_f
    context = planning_scene.diagram.CreateDefaultContext()
    pre = SolveIkFromSeeds(
        planning_scene,
        context,
        IkProblem(
            p_WT=np.add(scenario.x_f, scenario.approach_offset),
            q_nominal=q_f,
            R_WT=RollPitchYaw(scenario.rpy_f).ToRotationMatrix(),
            free=robot_model.FreeMask(base=False),
        ),
        spread=0.3,
    )
    goal = SolveIkFromSeeds(
        planning_scene,
        context,
        IkProblem(
            p_WT=scenario.x_d,
            q_nominal=q_f,
            R_WT=(
                RollPitchYaw(scenario.rpy_d).ToRotationMatrix()
                if scenario.rpy_d
                else None
            ),
            free=robot_model.FreeMask(base=scenario.base_free),
            min_distance=None,
        ),
        spread=0.3,
    )
    for name, result in (("approach_offset", pre), ("displacement", goal)):
        if not result.success:
            raise ScenarioError(
                f"scenario {scenario.name!r}: field {name!r}: the tool cannot "
                f"reach it ({result.status})"
            )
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
    object must stay put, the capable variant's must follow.
    """
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    q_f, q_goal, target = nominal.q_f, nominal.q_goal, scenario.x_d
    X_WO = ObjectPose(planning_scene, scenario)

    builder = DiagramBuilder()
    task_plant = AddTaskPlant(builder, scenario, capable=capable, X_WO=X_WO)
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
    ApplyObjectVariant(plant, plant_context, handles, scenario.variant(capable))
    track = ObjectPointTracker(plant, handles, scenario.x_f)(plant_context)
    if task_plant.grasp_constraint is not None:
        plant.SetConstraintActiveStatus(
            plant_context, task_plant.grasp_constraint, False
        )
    simulator.AdvanceTo(close_time)
    if task_plant.grasp_constraint is not None:
        plant.SetConstraintActiveStatus(
            plant_context, task_plant.grasp_constraint, True
        )
    simulator.AdvanceTo(t_move + move_time + hold_time)
    p_WT = handles.robot_model.ee_frame.CalcPoseInWorld(
        plant_context
    ).translation()
    return NominalTaskResult(
        object_displacement=track(plant_context) - scenario.x_f,
        tool_displacement=p_WT - scenario.x_f,
        target=target,
    )
