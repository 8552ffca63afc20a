"""The scenario schema: defaults, every field, and clear errors."""

import math

import numpy as np
import pytest
from pydrake.common.yaml import yaml_load_typed

import incapability.models.scenario as mut

ONE_OF_EVERYTHING = """
name: drawer
attempt: open the drawer
reason: the drawer is locked
robot: pr2_like
per_robot:
  pr2_like:
    start_positions: {torso_lift: 0.25}
    x_f: [0.7, -0.2, 0.9]
    rpy_f: [0.1, 0.2, 0.3]
    displacement: [-0.3, 0.0, 0.0]
    rpy_d: [0.1, 0.2, 0.4]
    approach_offset: [-0.1, 0.0, 0.05]
    gripper_open: 0.04
    gripper_command: 0.005
    base_free: true
    scene_offset: [0.0, 0.0, 0.0]
scene: package://incapability/scenes/push.sdf
task_object:
  body: shelf
  joint: prismatic
  parent_frame: slide_on_floor
  child_frame: slide_on_shelf
  axis: [1.0, 0.0, 0.0]
  limits: [-0.1, 0.4]
incapable: {mass: 30.0, locked: true, damping: 0.0}
capable: {mass: 2.0, locked: false, damping: 5.0}
start_positions: {torso_lift: 0.2, r_elbow_flex: -1.0}
x_f: [0.7, -0.2, 0.9]
rpy_f: [0.1, 0.2, 0.3]
displacement: [-0.3, 0.0, 0.0]
base_free: true
grasp: {width: 0.02, force: 100.0, open_width: 0.06}
gripper_open: 0.03
gripper_command: 0.01
approach_offset: [-0.1, 0.0, 0.05]
scene_offset: [0.0, 0.0, 0.0]
"""


def test_defaults():
    dut = yaml_load_typed(schema=mut.Scenario, data="{}")
    assert dut == mut.Scenario()
    mut.ValidateScenario(dut)
    np.testing.assert_allclose(dut.x_d, np.add(dut.x_f, dut.displacement))


def test_one_of_everything():
    dut = yaml_load_typed(schema=mut.Scenario, data=ONE_OF_EVERYTHING)
    mut.ValidateScenario(dut)
    assert dut.task_object.limits == [-0.1, 0.4]
    assert dut.capable.damping == 5.0 and dut.incapable.locked
    assert dut.start_positions == {"torso_lift": 0.2, "r_elbow_flex": -1.0}
    assert dut.base_free
    np.testing.assert_allclose(dut.x_d, [0.4, -0.2, 0.9])
    assert dut.robot == "pr2_like"
    override = dut.per_robot["pr2_like"]
    assert override.start_positions == {"torso_lift": 0.25}
    assert override.rpy_d == [0.1, 0.2, 0.4]


def test_per_robot_overrides_apply_to_their_robot_only():
    dut = yaml_load_typed(schema=mut.Scenario, data=ONE_OF_EVERYTHING)
    robot = mut.LoadRobotConfig("pr2_like")
    applied = mut.ForRobot(dut, robot)
    # The override's start position wins over the scenario's, which wins
    # over the robot's default start pose.
    assert applied.start_positions["torso_lift"] == 0.25
    assert applied.start_positions["r_elbow_flex"] == -1.0
    assert (
        applied.start_positions["r_wrist_roll"]
        == (robot.start_positions["r_wrist_roll"])
    )
    assert applied.gripper_command == 0.005 and applied.gripper_open == 0.04
    assert applied.rpy_d == [0.1, 0.2, 0.4]
    # Another robot's entry changes nothing; gripper values then come from
    # the robot's description.
    other = yaml_load_typed(
        schema=mut.Scenario,
        data=ONE_OF_EVERYTHING.replace("  pr2_like:\n", "  other_robot:\n", 1),
    )
    other.gripper_open = other.gripper_command = None
    applied = mut.ForRobot(other, robot)
    assert applied.start_positions["torso_lift"] == 0.2
    # From the grasp: open 6 cm, 2 cm at 100 N per finger (1e5 N/m).
    assert applied.gripper_open == pytest.approx(0.03)
    assert applied.gripper_command == pytest.approx(0.01 - 0.001)
    other.grasp = None
    applied = mut.ForRobot(other, robot)
    assert applied.gripper_open == robot.gripper.open
    assert applied.gripper_command == robot.gripper.squeeze


def test_builtin_tasks_load():
    names = mut.BuiltinTaskNames()
    assert names == ["lift", "push", "pull", "pull_down", "push_sideways"]
    for name in names:
        scenario = mut.LoadScenario(name)
        assert scenario.name == name
    assert not mut.LoadScenario("lift").base_free
    assert not mut.LoadScenario("pull_down").base_free
    for name in ("push", "pull", "push_sideways"):
        assert mut.LoadScenario(name).base_free


def test_load_from_file(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(ONE_OF_EVERYTHING)
    assert mut.LoadScenario(str(path)).name == "drawer"
    path.write_text(
        "mine:\n"
        + "\n".join("  " + line for line in ONE_OF_EVERYTHING.splitlines())
    )
    assert mut.LoadScenario(f"{path}:mine").name == "drawer"


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("x_f", [0.1, math.nan, 0.2], "'x_f'"),
        ("x_f", [0.1, 0.2], "'x_f'"),
        ("displacement", [0.0, 0.0, 0.0], "x_d must differ from x_f"),
        ("rpy_f", [math.inf, 0, 0], "'rpy_f'"),
        ("scene", "/no/such/scene.sdf", "an existing file"),
        ("gripper_open", math.nan, "'gripper_open'"),
        ("gripper_command", math.inf, "'gripper_command'"),
    ],
)
def test_bad_fields_are_named(field, value, message):
    dut = mut.Scenario()
    setattr(dut, field, value)
    with pytest.raises(mut.ScenarioError, match=message):
        mut.ValidateScenario(dut, where="my.yaml")


def test_bad_object_joint_is_named():
    dut = mut.Scenario()
    dut.task_object.joint = "hinge"
    with pytest.raises(mut.ScenarioError, match="task_object.joint.*free"):
        mut.ValidateScenario(dut)
    dut.task_object.joint = "revolute"
    with pytest.raises(mut.ScenarioError, match="task_object.parent_frame"):
        mut.ValidateScenario(dut)


def test_a_lock_on_a_free_object_is_rejected():
    dut = mut.Scenario()
    dut.incapable.locked = True
    with pytest.raises(mut.ScenarioError, match="incapable.locked"):
        mut.ValidateScenario(dut)


def test_relative_paths_are_relative_to_the_file(tmp_path, monkeypatch):
    folder = tmp_path / "my_task"
    folder.mkdir()
    scene = folder / "scene.sdf"
    scene.write_bytes(
        (mut.Path(mut.ResolveUrl(mut.Scenario().scene))).read_bytes()
    )
    (folder / "task.yaml").write_text("scene: scene.sdf\n")
    monkeypatch.chdir(tmp_path)
    dut = mut.LoadScenario(str(folder / "task.yaml"))
    assert dut.scene == str(scene.resolve())


def test_unknown_scenario_name_lists_the_names(tmp_path):
    path = tmp_path / "two.yaml"
    path.write_text("a: {name: a}\nb: {name: b}\n")
    with pytest.raises(mut.ScenarioError, match="no scenario named 'c'.*a, b"):
        mut.LoadScenario(f"{path}:c")


def test_anchors_and_aliases_are_refused(tmp_path):
    path = tmp_path / "bomb.yaml"
    path.write_text("a: &a [1, 2]\nb: [*a, *a]\n")
    with pytest.raises(mut.ScenarioError, match="line 1.*anchor"):
        mut.LoadScenario(str(path))


def test_unknown_key_and_unknown_task(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("x_ff: [0, 0, 0]\n")
    with pytest.raises(mut.ScenarioError, match="bad.yaml.*x_ff"):
        mut.LoadScenario(str(path))
    with pytest.raises(mut.ScenarioError, match="one of lift, push"):
        mut.LoadScenario("lfit")
