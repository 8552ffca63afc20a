"""The five tasks: their configurations, and that they fail physically."""

import dataclasses as dc
from pathlib import Path

import numpy as np
import pytest
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

import incapability.diagrams.scene as scene
from incapability.diagrams.task_execution import (
    AddRobotController,
    AddTaskPlant,
    GoalContext,
    GoalOrientation,
    GoalProblem,
    MakeNominalTask,
    SimulateNominalTask,
)
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.kinematics import IkProblem, SolveIkFromSeeds
from incapability.systems.robot_model import CollidingPairs

TASKS = BuiltinTaskNames()
# A generated forward push (bench generate, seed 0, task 442) whose goal,
# solved without the collision constraint, put the PR2-like's tucked left
# arm 14.4 mm into the table.
GOAL_IN_TABLE = Path(__file__).parent / "tasks" / "table_box_0442.yaml"
# The clearance IK demands, less SNOPT's constraint tolerance, m.
MARGIN = IkProblem.min_distance - 1e-5


def _MinDistance(planning_scene, context, q):
    """Smallest signed distance over the unfiltered geometry pairs (the
    gripper–object pair and neighbouring links are filtered)."""
    plant = planning_scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q)
    query = plant.get_geometry_query_input_port().Eval(plant_context)
    pairs = query.ComputeSignedDistancePairwiseClosestPoints(0.1)
    return min((p.distance for p in pairs), default=np.inf)


@pytest.mark.parametrize("task", TASKS)
def test_configurations(task):
    scenario = LoadScenario(task)
    planning_scene = scene.MakePlanningScene(scenario)
    plant = planning_scene.plant
    dut = scene.SolveTaskConfigurations(planning_scene, scenario)
    context = planning_scene.diagram.CreateDefaultContext()
    lower = plant.GetPositionLowerLimits()
    upper = plant.GetPositionUpperLimits()
    for q in (dut.q_s, dut.q_f):
        assert np.all(q >= lower) and np.all(q <= upper)
        assert _MinDistance(planning_scene, context, q) >= 0.0
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, dut.q_f)
    p_WT = planning_scene.robot.ee_frame.CalcPoseInWorld(plant_context)
    assert np.linalg.norm(p_WT.translation() - scenario.x_f) <= 1e-3
    # The base stays where q_s puts it.
    np.testing.assert_array_equal(dut.q_f[:3], dut.q_s[:3])


@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("capable", [False, True], ids=["incapable", "capable"])
def test_failure_is_physical(task, capable):
    """The robot holds x_f and commands the task motion at its effort
    limits: the incapable object stays, the capable one follows, and a
    grasped one does not slip out of the hand."""
    scenario = LoadScenario(task)
    result = SimulateNominalTask(scenario, capable=capable)
    moved = np.linalg.norm(result.object_displacement)
    if capable:
        assert moved > 0.05
    else:
        assert moved < 0.005
    grasped = scenario.gripper_command < scenario.gripper_open
    if grasped:
        # Held by friction alone: the hand slips at most 3 mm on the object
        # while the arm pulls at its limits (or carries the light object).
        assert result.slip <= 0.003, result.slip


def test_max_tool_force_by_hand():
    from incapability.models.robot import LoadRobotConfig
    from incapability.systems.kinematics import MaxToolForce
    from incapability.systems.robot_model import MakeRobotOnlyModel

    robot_model = MakeRobotOnlyModel(LoadRobotConfig("pr2_like"))
    plant = robot_model.plant
    # All joints at zero, arm straight along x: a force along +y at the tool
    # loads only the shoulder pan (vertical axis, 1.001 m lever, no gravity).
    q = np.zeros(plant.num_positions())
    f = MaxToolForce(robot_model, plant.CreateDefaultContext(), q, [0, 1, 0])
    assert f == pytest.approx(30.0 / 1.001)


def test_lift_is_beyond_the_arms_strength():
    scenario = LoadScenario("lift")
    strength = scene.TaskStrength(scenario)
    assert (
        scenario.capable.mass * 9.81 < strength < scenario.incapable.mass * 9.81
    )


@pytest.mark.parametrize(
    "task, expected",
    [
        ("push", "free"),
        ("pull", "free"),
        ("pull_down", "rpy_d"),
        ("lift", "free"),
    ],
)
def test_goal_orientation(task, expected):
    """Only a grasped object on a prismatic joint keeps the hand's
    orientation at x_d (tests/integration/test_generated_slides.py): a
    push (no grasp), a door on its hinge and a free cup leave it free; a
    given rpy_d is kept."""
    scenario = LoadScenario(task)
    planning_scene = scene.MakePlanningScene(scenario)
    context = planning_scene.diagram.CreateDefaultContext()
    q_f = scene.SolveTaskConfigurations(planning_scene, scenario).q_f
    dut = GoalOrientation(planning_scene, context, scenario, q_f)
    if expected == "free":
        assert dut == {}
    else:
        R = RollPitchYaw(scenario.rpy_d).ToRotationMatrix()
        np.testing.assert_array_equal(dut["R_WT"].matrix(), R.matrix())
        assert "orientation_tolerance" not in dut


def _RobotPairs(planning_scene, context, q, max_distance=0.05):
    """The unfiltered pairs with a robot body at q in ``context``."""
    plant = planning_scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q)
    return CollidingPairs(
        plant,
        plant_context,
        max_distance=max_distance,
        instance=planning_scene.robot.instance,
    )


def _ToolAt(planning_scene, context, q):
    plant = planning_scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q)
    ee_frame = planning_scene.robot.ee_frame
    return ee_frame.CalcPoseInWorld(plant_context).translation()


def test_the_goal_clears_the_fixed_scene():
    """q_goal keeps IK's clearance from everything but the task object
    (here the table the box stands on), with the tool at x_d."""
    scenario = LoadScenario(str(GOAL_IN_TABLE))
    planning_scene = scene.MakePlanningScene(scenario)
    dut = MakeNominalTask(planning_scene, scenario)
    context = GoalContext(planning_scene)
    # The fixture still shows the fault: unconstrained, the goal overlaps
    # the table.
    unconstrained = SolveIkFromSeeds(
        planning_scene,
        context,
        dc.replace(
            GoalProblem(planning_scene, context, scenario, dut.q_f),
            min_distance=None,
        ),
        spread=0.3,
    )
    assert unconstrained.success
    nearest = _RobotPairs(planning_scene, context, unconstrained.q)[0]
    assert nearest.distance < -0.01, nearest
    assert "table_box_scene::table" in (nearest.body_a, nearest.body_b)
    pairs = _RobotPairs(planning_scene, context, dut.q_goal)
    assert all(p.distance >= MARGIN for p in pairs), pairs[0]
    p_WT = _ToolAt(planning_scene, context, dut.q_goal)
    assert np.linalg.norm(p_WT - scenario.x_d) <= 1e-3


def test_the_goal_may_lie_where_the_object_was():
    """The task object's pairs are filtered in the goal's context only: at
    the built-in push's goal the wrist stands 40 mm inside the shelf's
    start pose, which the planning scene's own contexts still count."""
    scenario = LoadScenario("push")
    planning_scene = scene.MakePlanningScene(scenario)
    dut = MakeNominalTask(planning_scene, scenario)
    shelf = f"push_scene::{scenario.task_object.body}"
    default = planning_scene.diagram.CreateDefaultContext()
    into_shelf = [
        p
        for p in _RobotPairs(planning_scene, default, dut.q_goal)
        if shelf in (p.body_a, p.body_b) and p.distance < -0.02
    ]
    assert into_shelf, "no robot body where the shelf was"
    goal_pairs = _RobotPairs(
        planning_scene, GoalContext(planning_scene), dut.q_goal
    )
    assert not [p for p in goal_pairs if shelf in (p.body_a, p.body_b)]
    assert all(p.distance >= MARGIN for p in goal_pairs)


def test_a_goal_only_in_the_fixed_scene_is_unreachable_naming_the_pair():
    """x_d inside the table top: the error names the field and the pair."""
    scenario = LoadScenario(str(GOAL_IN_TABLE))
    scenario.displacement = [0.1533, 0.0, -0.15]
    planning_scene = scene.MakePlanningScene(scenario)
    with pytest.raises(
        scene.UnreachableTarget,
        match=r"field 'displacement'.*reachable only in collision.*"
        r"table_box_scene::table",
    ) as e:
        MakeNominalTask(planning_scene, scenario)
    assert e.value.field == "displacement"
    np.testing.assert_allclose(e.value.p_WT, scenario.x_d)


def test_the_arm_holds_still_with_its_elbow_nearly_straight():
    """The joint PD is stable at every inertia, not only near the start
    configuration that set its damping: with the elbow nearly straight the
    upper-arm and forearm rolls counter-rotate moving almost no mass, and
    an explicit PD (damping held over each 1 ms step) diverged there and
    saturated the upper-arm roll (the open-hand pushes that slid 15-18 mm
    in the benchmark)."""
    scenario = LoadScenario("lift")
    builder = DiagramBuilder()
    task_plant = AddTaskPlant(builder, scenario, capable=True)
    plant, handles = task_plant.plant, task_plant.handles
    # The damping is set at the description's start pose (elbow at -2.1),
    # as in a reaction.
    start = handles.robot_config.start_positions
    q_start = scene.DefaultRobotPositions(plant, handles.robot, start)
    straight = {
        "torso_lift": 0.05,
        "r_shoulder_pan": -1.4,
        "r_shoulder_lift": -0.2,
        "r_upper_arm_roll": -1.5,
        "r_elbow_flex": -0.16,
        "r_forearm_roll": 0.5,
        "r_wrist_flex": -0.8,
    }
    q = scene.DefaultRobotPositions(plant, handles.robot, {**start, **straight})
    plant.SetDefaultPositions(handles.robot, q)
    controller = AddRobotController(builder, plant, handles, q_start)
    # Commanded 10 mrad of upper-arm roll away: a step that excites the
    # counter-rotation.
    q_d = scene.DefaultRobotPositions(
        plant, handles.robot, {**start, **straight, "r_upper_arm_roll": -1.49}
    )
    n = plant.num_velocities(handles.robot)
    hold = builder.AddSystem(
        ConstantVectorSource(np.concatenate([q_d, np.zeros(n)]))
    )
    still = builder.AddSystem(ConstantVectorSource(np.zeros(n)))
    builder.Connect(
        hold.get_output_port(), controller.get_desired_state_input_port()
    )
    builder.Connect(
        still.get_output_port(),
        controller.get_desired_acceleration_input_port(),
    )
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = plant.GetMyContextFromRoot(simulator.get_context())
    contacts = plant.get_contact_results_output_port().Eval(context)
    assert contacts.num_point_pair_contacts() == 0
    simulator.AdvanceTo(0.5)
    settled = []
    for t in np.arange(0.55, 1.0, 0.05):
        simulator.AdvanceTo(t)
        settled.append(plant.GetPositions(context, handles.robot) - q_d)
    worst = np.abs(settled).max(axis=0)
    assert worst.max() < 1e-3, np.round(worst * 1e3, 2)


def test_a_plant_without_sap_is_refused_naming_the_field():
    """TAMSI ignores the actuators' PD (the robot would fall limp): the
    task plant and the reaction's options refuse it, naming the field."""
    from pydrake.multibody.plant import MultibodyPlantConfig

    from incapability.diagrams.reaction import (
        ReactionOptions,
        ValidateReactionOptions,
    )
    from incapability.models import InputError

    tamsi = MultibodyPlantConfig(
        time_step=1e-3, discrete_contact_approximation="tamsi"
    )
    with pytest.raises(scene.ScenarioError, match="discrete_contact_approx"):
        AddTaskPlant(
            DiagramBuilder(),
            LoadScenario("lift"),
            capable=True,
            plant_config=tamsi,
        )
    with pytest.raises(InputError, match="discrete_contact_approximation"):
        ValidateReactionOptions(ReactionOptions(plant=tamsi))
    for ok in ["", "sap", "similar", "lagged"]:
        ValidateReactionOptions(
            ReactionOptions(
                plant=MultibodyPlantConfig(
                    time_step=1e-3, discrete_contact_approximation=ok
                )
            )
        )
