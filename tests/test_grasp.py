"""Grasps in the object's terms, mapped by the robot's description."""

import dataclasses as dc
import math

import numpy as np
import pytest
from pydrake.common.yaml import yaml_load_file

import incapability.models.grasp as mut
from incapability.diagrams.scene import (
    MakePlanningScene,
)
from incapability.diagrams.task_execution import MakeNominalTask
from incapability.models import TasksFile
from incapability.models.robot import GripperSpec, LoadRobotConfig
from incapability.models.scenario import (
    ForRobot,
    Grasp,
    LoadScenario,
    ScenarioError,
)

DRAWER = "tutorials/drawer/drawer.yaml"

# The per-robot gripper values the tasks gave before grasps were written in
# the object's terms (models/tasks.yaml and the drawer at commit 07d0e88):
# (gripper_open, gripper_command), identical for pr2_like and mobile_ur.
BEFORE = {
    "lift": (0.045, 0.033),
    "push": (0.0, 0.0),
    "pull": (0.04, 0.007),
    "pull_down": (0.04, 0.009),
    "push_sideways": (0.0, 0.0),
    DRAWER: (0.04, 0.007),
}


@pytest.mark.parametrize("robot", ["pr2_like", "mobile_ur"])
@pytest.mark.parametrize("task", list(BEFORE))
def test_object_terms_give_the_per_robot_values_of_before(task, robot):
    scenario = LoadScenario(task, robot=robot)
    assert scenario.grasp is not None
    assert scenario.gripper_open == pytest.approx(BEFORE[task][0], abs=1e-12)
    assert scenario.gripper_command == pytest.approx(BEFORE[task][1], abs=1e-12)


def test_no_task_keeps_gripper_values_per_robot():
    for name, task in yaml_load_file(TasksFile()).items():
        for robot, override in task.get("per_robot", {}).items():
            assert "gripper_open" not in override, (name, robot)
            assert "gripper_command" not in override, (name, robot)


@pytest.mark.parametrize("task", ["lift", "pull"])
def test_the_nominal_task_commands_the_finger_joints_as_before(task):
    """On the PR2-like both driven fingers get the old command (through
    the plan's NominalTask, the command the sequencer sends)."""
    scenario = LoadScenario(task, robot="pr2_like")
    scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(scene, scenario)
    fingers = scene.robot.gripper_positions
    assert len(fingers) == 2
    np.testing.assert_allclose(
        nominal.Closed(nominal.q_f)[fingers], [BEFORE[task][1]] * 2, atol=1e-12
    )
    np.testing.assert_allclose(
        nominal.Opened(nominal.q_f)[fingers], [BEFORE[task][0]] * 2, atol=1e-12
    )


def _Spec(**kwargs) -> GripperSpec:
    base = dict(
        joints=["a"],
        open=0.045,
        closed=0.0,
        squeeze=0.0,
        widths=[[0.0, 0.0], [0.045, 0.09]],
        stiffness=1e5,
    )
    return GripperSpec(**{**base, **kwargs})


def test_a_squeeze_is_force_over_stiffness_inside_the_object():
    # Width 2v: a 3 cm bar at 300 N per finger, 1e5 N/m: 3 mm inside it.
    values = mut.GripperValuesForGrasp(
        _Spec(), {}, width=0.03, force=300.0, open_width=0.07, where="r"
    )
    assert values.open == pytest.approx(0.035)
    assert values.command == pytest.approx(0.015 - 0.003)


def test_a_revolute_finger_closes_with_a_rising_angle():
    """A finger of 0.1 m turning by θ from open: the pad is 0.1 cos θ from
    the midplane (sampled), so dp/dθ = -0.1 sin θ; a force F needs Δθ =
    F r / K with r the lever arm at the grasp."""
    angles = np.linspace(0.0, 1.2, 7)
    table = [[a, 2 * 0.1 * math.cos(a)] for a in angles]
    spec = _Spec(widths=table, open=0.0, closed=1.2, stiffness=50.0)
    values = mut.GripperValuesForGrasp(
        spec, {}, width=0.12, force=10.0, open_width=None, where="r"
    )
    v_at, slope = mut.ValueAtWidth(spec, 0.12)
    assert 0.0 < v_at < 1.2 and slope < 0
    # The table is linear between samples; the angle is near acos(0.6).
    assert v_at == pytest.approx(math.acos(0.6), abs=0.02)
    lever = -slope / 2  # dp/dθ
    assert values.command == pytest.approx(v_at + 10.0 * lever / 50.0)
    assert values.command > v_at  # closing is toward larger angles
    assert values.open == 0.0


def test_no_grasp_is_the_closed_gripper():
    values = mut.GripperValuesForGrasp(
        _Spec(closed=0.01), {}, width=0.0, force=0.0, open_width=None, where=""
    )
    assert values == mut.GripperValues(open=0.01, command=0.01)


@pytest.mark.parametrize(
    "spec, width, field",
    [
        (_Spec(widths=[]), 0.02, "gripper.widths"),
        (_Spec(), 0.2, "gripper.widths"),
        (_Spec(stiffness=0.0), 0.02, "gripper.stiffness"),
    ],
)
def test_a_grasp_the_robot_cannot_map_names_the_robot_field(spec, width, field):
    with pytest.raises(mut.GraspMappingError, match=f"'{field}'"):
        mut.GripperValuesForGrasp(
            spec, {}, width=width, force=100.0, open_width=None, where="r"
        )


def test_the_stiffness_may_come_from_the_controller_gain():
    values = mut.GripperValuesForGrasp(
        _Spec(stiffness=0.0),
        {"a": 1e4},
        width=0.02,
        force=10.0,
        open_width=None,
        where="r",
    )
    assert values.command == pytest.approx(0.01 - 0.001)


@pytest.mark.parametrize(
    "widths",
    [[[0.0, 0.0]], [[0.0, 0.0], [0.01, 0.0]], [[0.0, 0.0, 1.0], [1, 1]]],
)
def test_a_bad_width_table_is_refused(widths):
    assert mut.WidthTableProblem(_Spec(widths=widths))


def test_a_robot_without_a_width_table_is_told_which_field_to_add():
    robot = LoadRobotConfig("pr2_like")
    robot.gripper.widths = []
    scenario = LoadScenario("lift")
    scenario = dc.replace(scenario, gripper_open=None, gripper_command=None)
    with pytest.raises(ScenarioError, match="'grasp'.*'gripper.widths'"):
        ForRobot(scenario, robot)


def test_per_robot_values_override_the_grasp():
    robot = LoadRobotConfig("pr2_like")
    scenario = LoadScenario("lift")
    scenario = dc.replace(
        scenario,
        gripper_open=None,
        gripper_command=0.02,
        grasp=Grasp(width=0.07, force=200.0),
    )
    applied = ForRobot(scenario, robot)
    assert applied.gripper_command == 0.02
    assert applied.gripper_open == pytest.approx(0.045)


def test_fingers_with_opposite_signs_get_their_own_positions():
    """A gripper value drives each joint through its sign and offset; a
    joint put outside its limits is named."""
    scenario = LoadScenario("lift")
    scene = MakePlanningScene(scenario)
    robot_model = scene.robot
    q = scene.plant.GetPositions(scene.plant.CreateDefaultContext())
    fingers = robot_model.gripper_positions
    robot_model.config.gripper.signs = [1.0, -1.0]
    robot_model.config.gripper.offsets = [0.0, 0.045]
    np.testing.assert_allclose(
        robot_model.SetGripper(q, 0.01)[fingers], [0.01, 0.035]
    )
    assert robot_model.GripperValueProblem(0.01, command=False) == ""
    problem = robot_model.GripperValueProblem(0.044, command=False)
    assert problem == ""
    robot_model.config.gripper.offsets = [0.0, 0.0]
    problem = robot_model.GripperValueProblem(0.01, command=False)
    assert "'r_gripper_r_finger'" in problem and "-0.01" in problem


def test_signs_and_offsets_are_checked_per_joint(tmp_path):
    from incapability.models.robot import RobotConfigError

    spec = LoadRobotConfig("pr2_like")
    text = (
        open(spec.source_file)
        .read()
        .replace("  stiffness: 100000.0", "  stiffness: 1e5\n  signs: [1.0]")
    )
    path = tmp_path / "robot.yaml"
    path.write_text(text.replace("../pr2_like.sdf", spec.model))
    with pytest.raises(RobotConfigError, match="'gripper.signs'"):
        LoadRobotConfig(str(path))


def test_a_scene_offset_moves_the_scene_and_the_task_with_it():
    """Placed 5 cm further and 3 cm lower, the pull task's door and x_f,
    x_d move by the same; the robot's q_f still reaches x_f."""
    from incapability.diagrams.scene import SolveTaskConfigurations

    offset = [0.05, 0.0, -0.03]
    base = LoadScenario("pull")
    moved = LoadScenario("pull", scene_offset=offset)
    np.testing.assert_allclose(np.subtract(moved.x_f, base.x_f), offset)
    np.testing.assert_allclose(np.subtract(moved.x_d, base.x_d), offset)
    scenes = [MakePlanningScene(s) for s in (base, moved)]
    doors = [
        s.plant.GetBodyByName("door")
        .EvalPoseInWorld(s.plant.CreateDefaultContext())
        .translation()
        for s in scenes
    ]
    np.testing.assert_allclose(doors[1] - doors[0], offset, atol=1e-12)
    q_f = SolveTaskConfigurations(scenes[1], moved).q_f
    context = scenes[1].plant.CreateDefaultContext()
    scenes[1].plant.SetPositions(context, q_f)
    p_WT = scenes[1].robot.ee_frame.CalcPoseInWorld(context).translation()
    np.testing.assert_allclose(p_WT, moved.x_f, atol=1e-3)


def test_a_scene_offset_per_robot():
    from incapability.models.scenario import RobotTaskOverrides

    robot = LoadRobotConfig("mobile_ur")
    base = LoadScenario("lift", robot="mobile_ur")
    raw = dc.replace(
        base,
        x_f=[0.65, -0.2, 0.76],
        per_robot={"mobile_ur": RobotTaskOverrides(scene_offset=[-0.1, 0, 0])},
    )
    placed = ForRobot(raw, robot)
    assert placed.scene_offset == [-0.1, 0, 0]
    np.testing.assert_allclose(placed.x_f, [0.55, -0.2, 0.76])
    # Another robot's entry does not move it.
    other = ForRobot(raw, LoadRobotConfig("pr2_like"))
    np.testing.assert_allclose(other.x_f, [0.65, -0.2, 0.76])
