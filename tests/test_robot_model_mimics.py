"""Mimic joints wherever the robot's files declare them (issue 19: "mimic
joints read from the plant, whatever file declares them"): in the model
file itself, in a file it includes, behind a ``package://`` URL.

pydrake does not expose a coupler constraint's joints, so
systems/robot_model.py reads the ``<mimic>``s from the files; these tests
pin that every file the plant was parsed from is read, by comparing with
the plant's own count of constraints."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.multibody.plant import MultibodyPlant
from robot_corpus import CORPUS

from incapability.models.robot import LoadRobotConfig
from incapability.systems.robot_model import (
    AddRobotModelFile,
    MakeRobotOnlyModel,
    ReadMimics,
    RobotPackageMap,
)

# The follower finger and the two fingertips (which turn back by the
# finger's angle, keeping the pads parallel), in the file's order.
MIMICS = [
    ("r_gripper_l_finger_tip", "r_gripper_l_finger", -1.0, 0.0),
    ("r_gripper_r_finger", "r_gripper_l_finger", 1.0, 0.0),
    ("r_gripper_r_finger_tip", "r_gripper_l_finger", -1.0, 0.0),
]


def _Constraints(config) -> int:
    """The constraints Drake makes when it parses the robot's model alone
    (a URDF <mimic> is one coupler constraint)."""
    plant = MultibodyPlant(0.001)
    AddRobotModelFile(plant, config)
    return plant.num_constraints()


def test_a_mimic_in_the_model_file_itself():
    config = LoadRobotConfig(str(CORPUS / "mimic_fingers.yaml"))
    assert ReadMimics(config.model, RobotPackageMap(config)) == MIMICS
    assert _Constraints(config) == 3


def test_a_mimic_in_a_file_the_model_includes():
    """The wrapper declares no joint; its include has the mimic. Before,
    only the named file was read: no coupler, and the follower was left
    where the planner put it."""
    config = LoadRobotConfig(str(CORPUS / "wrapped_mimic_fingers.yaml"))
    assert ReadMimics(config.model, RobotPackageMap(config)) == MIMICS
    assert _Constraints(config) == 3
    robot = MakeRobotOnlyModel(config)
    coupler = robot.couplers[1]
    plant = robot.plant
    follower = plant.GetJointByName("r_gripper_r_finger")
    driver = plant.GetJointByName("r_gripper_l_finger")
    assert coupler.follower == follower.position_start()
    assert coupler.driver == driver.position_start()
    q = np.zeros(plant.num_positions())
    q[driver.position_start()] = 0.4
    assert robot.FollowMimics(q)[follower.position_start()] == 0.4
    tip = plant.GetJointByName("r_gripper_l_finger_tip").position_start()
    assert robot.FollowMimics(q)[tip] == -0.4


def test_the_wrapped_and_the_bare_description_command_the_same_fingers():
    bare = MakeRobotOnlyModel(
        LoadRobotConfig(str(CORPUS / "mimic_fingers.yaml"))
    )
    wrapped = MakeRobotOnlyModel(
        LoadRobotConfig(str(CORPUS / "wrapped_mimic_fingers.yaml"))
    )
    for value in (0.0, 0.3, 0.7):
        q = np.zeros(bare.plant.num_positions())
        a, b = bare.SetGripper(q, value), wrapped.SetGripper(q, value)
        assert list(a) == pytest.approx(list(b))


def test_a_mimic_behind_a_package_url(tmp_path):
    """The model named as package://incapability_robot_corpus/… (a package
    the description declares) is read like a path; before, the URL was
    handed to the XML reader as a file name and no mimic was found."""
    (tmp_path / "package.xml").write_text(
        '<?xml version="1.0"?><package format="2">'
        "<name>incapability_robot_corpus</name></package>"
    )
    config = LoadRobotConfig(str(CORPUS / "wrapped_mimic_fingers.yaml"))
    config = dc.replace(
        config,
        model="package://incapability_robot_corpus/wrapped_mimic_fingers.sdf",
        packages={
            "incapability_robot_corpus": str(CORPUS),
            "robot_corpus": str(CORPUS),
        },
    )
    assert ReadMimics(config.model, RobotPackageMap(config)) == MIMICS
    couplers = MakeRobotOnlyModel(config).couplers
    assert [c.ratio for c in couplers] == [-1.0, 1.0, -1.0]


def test_an_include_cycle_or_a_missing_file_reads_what_it_can(tmp_path):
    a, b = tmp_path / "a.sdf", tmp_path / "b.sdf"
    a.write_text(
        "<sdf version='1.9'><model name='a'><include><uri>b.sdf</uri>"
        "</include><include><uri>missing.sdf</uri></include></model></sdf>"
    )
    b.write_text(
        "<sdf version='1.9'><model name='b'><include><uri>a.sdf</uri>"
        "</include><joint name='f' type='revolute'><drake:mimic "
        "xmlns:drake='http://drake.mit.edu' joint='d' multiplier='-1' "
        "offset='0.1'/></joint></model></sdf>"
    )
    assert ReadMimics(str(a)) == [("f", "d", -1.0, 0.1)]
