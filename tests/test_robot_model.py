"""RobotModel, a robot description resolved on a real plant: its index
sets (arm, base, gripper), the continuous joints and their unwrapping,
the gripper's values and mimic joints, the effort limits, and the mimics
read from a model file. (The PR2-like's own numbers are in
test_pr2_like_model.py, binding errors in test_robot.py.)"""

import numpy as np
import pytest
from robot_corpus import CORPUS

import incapability.systems.robot_model as mut
from incapability.models.robot import LoadRobotConfig


@pytest.fixture(scope="module")
def pr2_like():
    return mut.MakeRobotOnlyModel(LoadRobotConfig("pr2_like"))


@pytest.fixture(scope="module")
def mimic():
    return mut.MakeRobotOnlyModel(
        LoadRobotConfig(str(CORPUS / "mimic_fingers.yaml"))
    )


def _Position(model, joint):
    return model.plant.GetJointByName(joint).position_start()


def test_index_sets_and_the_free_mask(pr2_like):
    assert pr2_like.has_base()
    assert (
        len(pr2_like.arm_positions) == 7 and len(pr2_like.base_positions) == 3
    )
    assert pr2_like.torso_position == _Position(pr2_like, "torso_lift")
    arm_only = pr2_like.FreeMask(base=False)
    assert arm_only.sum() == 7 and arm_only[pr2_like.arm_positions].all()
    with_base = pr2_like.FreeMask(base=True)
    assert with_base.sum() == 10 and not with_base[pr2_like.torso_position]
    assert not with_base[pr2_like.gripper_positions].any()
    assert list(pr2_like.frames()) == ["base", "shoulder", "elbow", "ee"]


def test_continuous_joints_unwrap_to_within_pi_of_the_reference(pr2_like):
    roll = _Position(pr2_like, "r_forearm_roll")
    flex = _Position(pr2_like, "r_elbow_flex")
    assert pr2_like.continuous[roll] and not pr2_like.continuous[flex]
    assert pr2_like.continuous.sum() == 2
    q = np.zeros(pr2_like.plant.num_positions())
    q[roll], q[flex] = 7.0, -1.0
    dut = pr2_like.Unwrap(q, np.zeros_like(q))
    assert dut[roll] == pytest.approx(7.0 - 2 * np.pi) and dut[flex] == -1.0
    assert pr2_like.Unwrap(q, q)[roll] == 7.0


def test_effort_limits_per_velocity(pr2_like):
    effort = pr2_like.EffortLimits()
    v = pr2_like.plant.GetJointByName("r_wrist_flex").velocity_start()
    assert effort[v] == 10.0
    assert np.isfinite(effort).all()  # the PR2-like actuates every joint
    assert len(pr2_like.ActuatedJoints()) == pr2_like.plant.num_actuators()
    assert not pr2_like.counterbalance.any()
    context = pr2_like.plant.CreateDefaultContext()
    assert not pr2_like.CounterbalanceForce(context).any()


def test_gripper_values_are_checked_against_the_finger_limits(pr2_like):
    assert pr2_like.GripperValueProblem(0.02, command=False) == ""
    problem = pr2_like.GripperValueProblem(0.06, command=False)
    assert (
        "'r_gripper_l_finger' at 0.06" in problem and "[0.0, 0.045]" in problem
    )
    # A command may press one stroke beyond the limits, not more.
    assert pr2_like.GripperValueProblem(0.06, command=True) == ""
    assert pr2_like.GripperValueProblem(0.1, command=True) != ""
    assert "not a finite" in pr2_like.GripperValueProblem(np.nan, command=False)


def test_mimic_fingers_follow_their_driver(mimic):
    assert mut.ReadMimics(str(CORPUS / "mimic_fingers.urdf")) == [
        ("r_gripper_l_finger_tip", "r_gripper_l_finger", -1.0, 0.0),
        ("r_gripper_r_finger", "r_gripper_l_finger", 1.0, 0.0),
        ("r_gripper_r_finger_tip", "r_gripper_l_finger", -1.0, 0.0),
    ]
    driver = _Position(mimic, "r_gripper_l_finger")
    followers = {
        _Position(mimic, name): ratio
        for name, ratio in (
            ("r_gripper_l_finger_tip", -1.0),
            ("r_gripper_r_finger", 1.0),
            ("r_gripper_r_finger_tip", -1.0),
        )
    }
    assert {c.follower: c.ratio for c in mimic.couplers} == followers
    assert all(c.driver == driver for c in mimic.couplers)
    q = mimic.SetGripper(np.zeros(mimic.plant.num_positions()), 0.45)
    assert q[driver] == pytest.approx(0.45)
    for follower, ratio in followers.items():
        assert q[follower] == pytest.approx(ratio * 0.45)
    # The followers are not unlisted joints: their driver sets them.
    assert mimic.UnlistedJoints() == []


def test_read_mimics_of_a_file_without_them_or_unreadable(tmp_path):
    assert mut.ReadMimics(str(CORPUS / "pedestal_arm.sdf")) == []
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot><joint")
    assert mut.ReadMimics(str(bad)) == []
    assert mut.ReadMimics(str(tmp_path / "missing.urdf")) == []
