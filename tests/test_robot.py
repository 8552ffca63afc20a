"""Robot descriptions: the schema, the built-in robots, clear errors, and
the rule that no code outside models/ names a particular robot's parts."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from pydrake.common.yaml import yaml_load_typed
from pydrake.multibody.plant import MultibodyPlant
from robot_corpus import CORPUS

import incapability.models.robot as mut
from incapability.systems.robot_model import AddRobot, RobotModel

REPO = Path(__file__).resolve().parents[1]
MODELS = REPO / "models"

ONE_OF_EVERYTHING = f"""
name: mine
model: {MODELS / "pr2_like.sdf"}
package_xmls: [{MODELS / "package.xml"}]
packages: {{incapability: {MODELS}}}
model_instance: pr2_like
end_effector: {{body: r_wrist_roll_link, xyz: [0.18, 0, 0], rpy: [0, 0, 0]}}
body_points:
  base: {{frame: base}}
  elbow: {{frame: elbow}}
  wrist: {{body: r_wrist_flex_link, xyz: [0, 0, 0], rpy: [0, 0, 0.1]}}
base: {{type: joints, joints: [base_x, base_y, base_yaw], effort: [1, 2, 3]}}
arm_joints: [r_shoulder_pan, r_shoulder_lift, r_elbow_flex]
torso_joint: torso_lift
gripper:
  joints: [r_gripper_l_finger]
  open: 0.04
  closed: 0.0
  squeeze: -0.01
  bodies: [r_gripper_l_finger_link]
  signs: [1.0]
  offsets: [0.0]
  widths: [[0.0, 0.0], [0.045, 0.09]]
  stiffness: 100000.0
  filter_self: true
held_positions: {{r_upper_arm_roll: -1.5, r_gripper_r_finger: 0.04}}
start_positions: {{r_elbow_flex: -1.0}}
gains: {{r_elbow_flex: 100.0}}
gain_error: 0.2
collision_filter_groups: [[base_link, torso_lift_link]]
"""


def _Load(tmp_path, text, name="robot.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return mut.LoadRobotConfig(str(path))


def _Bind(config):
    plant = MultibodyPlant(0.0)
    robot = AddRobot(plant, config)
    plant.Finalize()
    return RobotModel(plant, robot, config)


def test_defaults():
    dut = yaml_load_typed(schema=mut.RobotConfig, data="{}")
    assert dut == mut.RobotConfig()
    # The defaults are not a usable robot: the model file is missing.
    with pytest.raises(mut.RobotConfigError, match="'model'"):
        mut.ValidateRobotConfig(dut)


def test_one_of_everything(tmp_path):
    dut = _Load(tmp_path, ONE_OF_EVERYTHING)
    assert list(dut.body_points) == ["base", "elbow", "wrist"]
    assert dut.gripper.squeeze == -0.01 and dut.gain_error == 0.2
    robot = _Bind(dut)
    assert robot.ee_frame.name() == "incapability_ee"
    assert robot.body_point_names() == ["base", "elbow", "wrist"]
    assert len(robot.base_positions) == 3 and len(robot.arm_positions) == 3
    free = robot.FreeMask(base=False)
    assert free.sum() == 3 and not free[robot.base_positions].any()
    # The added end-effector is 0.18 m in front of the wrist roll link, as
    # the model's own tool_frame is.
    context = robot.plant.CreateDefaultContext()
    np.testing.assert_allclose(
        robot.ee_frame.CalcPoseInWorld(context).translation(),
        robot.plant.GetFrameByName("tool_frame")
        .CalcPoseInWorld(context)
        .translation(),
        atol=1e-12,
    )


@pytest.mark.parametrize("name", mut.BuiltinRobotNames())
def test_builtin_robots_bind(name):
    config = mut.LoadRobotConfig(name)
    robot = _Bind(config)
    assert robot.body_point_names()[:3] == ["base", "shoulder", "elbow"]
    assert len(robot.arm_positions) >= 6
    # Every actuator drives a joint the description knows of.
    actuated = {j.name() for j, _ in robot.ActuatedJoints()}
    roles = set(config.arm_joints) | set(config.gripper.joints)
    assert roles - set(config.base.joints) <= actuated


def test_the_pr2_like_rolls_are_continuous():
    robot = _Bind(mut.LoadRobotConfig("pr2_like"))
    names = [
        robot.plant.get_joint(j.index()).name()
        for j in robot.robot_joints
        if robot.continuous[j.position_start()]
    ]
    assert sorted(names) == ["r_forearm_roll", "r_wrist_roll"]


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("{frame: elbow}", "{frame: no_such_frame}", "body_points.elbow.frame"),
        ("r_shoulder_lift,", "r_no_such_joint,", "arm_joints"),
        ("body: r_wrist_roll_link", "body: no_link", "end_effector.body"),
        ("squeeze: -0.01", "squeeze: -0.5", "gripper.squeeze"),
        ("open: 0.04", "open: 0.09", "gripper.open"),
        (
            "[base_link, torso_lift_link]",
            "[base_link, nope]",
            "collision_filter_groups[0]",
        ),
        ("r_upper_arm_roll: -1.5", "r_nope: -1.5", "held_positions.r_nope"),
    ],
)
def test_wrong_names_and_values_are_named(tmp_path, old, new, field):
    assert old in ONE_OF_EVERYTHING
    config = _Load(tmp_path, ONE_OF_EVERYTHING.replace(old, new))
    with pytest.raises(mut.RobotConfigError) as e:
        _Bind(config)
    assert "robot.yaml" in str(e.value) and f"'{field}'" in str(e.value)


@pytest.mark.parametrize(
    "old, new, field",
    [
        (
            "end_effector: {body: r_wrist_roll_link, xyz: [0.18, 0, 0], "
            "rpy: [0, 0, 0]}",
            "end_effector: {}",
            "end_effector",
        ),
        ("type: joints", "type: wheels", "base.type"),
        (
            "joints: [base_x, base_y, base_yaw]",
            "joints: [base_x]",
            "base.joints",
        ),
        (
            "arm_joints: [r_shoulder_pan, r_shoulder_lift, r_elbow_flex]",
            "arm_joints: []",
            "arm_joints",
        ),
        ("gain_error: 0.2", "gain_error: .nan", "gain_error"),
        ("r_elbow_flex: 100.0", "r_elbow_flex: -1.0", "gains.r_elbow_flex"),
        ("r_upper_arm_roll: -1.5", "r_elbow_flex: -1.5", "held_positions"),
    ],
)
def test_malformed_fields_are_named_on_load(tmp_path, old, new, field):
    assert old in ONE_OF_EVERYTHING
    with pytest.raises(mut.RobotConfigError) as e:
        _Load(tmp_path, ONE_OF_EVERYTHING.replace(old, new))
    assert "robot.yaml" in str(e.value) and f"'{field}'" in str(e.value)


def test_unknown_package_and_model_are_named(tmp_path):
    config = _Load(
        tmp_path,
        ONE_OF_EVERYTHING.replace(
            f"model: {MODELS / 'pr2_like.sdf'}",
            "model: package://no_such_package/robot.urdf",
        ),
    )
    with pytest.raises(mut.RobotConfigError, match="robot.yaml.*'model'"):
        _Bind(config)


def _Incapability(*args):
    return subprocess.run(
        [sys.executable, "-m", "incapability.diagrams.cli", *args],
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_the_command_line_exits_2_naming_the_field(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text(ONE_OF_EVERYTHING.replace("{frame: elbow}", "{frame: x}"))
    result = _Incapability("plan", "lift", "--robot", str(path))
    assert result.returncode == 2, result.stderr
    assert "robot.yaml" in result.stderr
    assert "'body_points.elbow.frame'" in result.stderr
    assert "Traceback" not in result.stderr
    result = _Incapability("robots")
    assert result.returncode == 0
    for name in mut.BuiltinRobotNames():
        assert name in result.stdout


def test_no_code_outside_models_names_a_robots_parts():
    """The robot is data: joint, link and frame names of the built-in robots
    appear only in models/ (and in the tests of the model files)."""
    names = set()
    for robot in mut.BuiltinRobotNames():
        config = mut.LoadRobotConfig(robot)
        model = _Bind(config)
        plant = model.plant
        for i in plant.GetJointIndices(model.instance):
            names.add(plant.get_joint(i).name())
        for i in plant.GetBodyIndices(model.instance):
            names.add(plant.get_body(i).name())
    # Names that are also plain words of the method.
    names -= {"base", "shoulder", "elbow", "world"}
    pattern = re.compile(
        r"\b(" + "|".join(sorted(map(re.escape, names))) + r")\b"
    )
    offenders = []
    for folder in ("systems", "diagrams", "tutorials", "benchmarks"):
        for path in (REPO / folder).rglob("*"):
            if path.suffix not in (".py", ".ipynb") or not path.is_file():
                continue
            for number, line in enumerate(path.read_text().splitlines(), 1):
                if pattern.search(line):
                    offenders.append(f"{path.relative_to(REPO)}:{number}")
    assert not offenders, offenders


def test_a_model_naming_an_unknown_package_names_the_fields_to_fix(tmp_path):
    # The corpus's wrapper includes package://robot_corpus/…; without the
    # description's packages entry Drake cannot resolve it.
    from incapability.systems.robot_model import MakeRobotOnlyModel

    text = (CORPUS / "wrapped_mimic_fingers.yaml").read_text()
    text = text.replace("packages: {robot_corpus: .}", "")
    model = CORPUS / "wrapped_mimic_fingers.sdf"
    text = text.replace(f"model: {model.name}", f"model: {model}")
    package_xml = MODELS / "package.xml"
    text = text.replace("[../../models/package.xml]", f"[{package_xml}]")
    robot = tmp_path / "robot.yaml"
    robot.write_text(text)
    with pytest.raises(mut.RobotConfigError) as e:
        MakeRobotOnlyModel(mut.LoadRobotConfig(str(robot)))
    message = str(e.value)
    assert "field 'model'" in message, message
    # SDFormat's words for it (an <include>), and the fields to write.
    assert "Unable to find uri[package://robot_corpus/" in message
    assert "; name its folder in the description's packages " in message
    assert "({robot_corpus: FOLDER}) or its package.xml in" in message
