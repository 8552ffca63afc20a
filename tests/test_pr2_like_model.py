"""The PR2-like robot model file (models/pr2_like.sdf): structure, limits
and kinematics against the table in the foundation issue (facts from
pr2_description). A test of the model file names its parts."""

import numpy as np
import pytest
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.multibody.tree import PrismaticJoint, RevoluteJoint
from pydrake.systems.framework import DiagramBuilder

from incapability.models.robot import LoadRobotConfig
from incapability.systems.robot_model import AddRobot

# name: (type, axis, origin in parent, lower, upper, effort)
EXPECTED = {
    "base_x": (PrismaticJoint, [1, 0, 0], [0, 0, 0], -10, 10, None),
    "base_y": (PrismaticJoint, [0, 1, 0], [0, 0, 0], -10, 10, None),
    "base_yaw": (RevoluteJoint, [0, 0, 1], [0, 0, 0], -np.pi, np.pi, None),
    "torso_lift": (
        PrismaticJoint,
        [0, 0, 1],
        [-0.05, 0, 0.7907],
        0.0115,
        0.325,
        10000,
    ),
    "r_shoulder_pan": (
        RevoluteJoint,
        [0, 0, 1],
        [0, -0.188, 0],
        -2.135,
        0.565,
        30,
    ),
    "r_shoulder_lift": (
        RevoluteJoint,
        [0, 1, 0],
        [0.1, 0, 0],
        -0.354,
        1.296,
        30,
    ),
    "r_upper_arm_roll": (RevoluteJoint, [1, 0, 0], [0, 0, 0], -3.75, 0.65, 30),
    "r_elbow_flex": (RevoluteJoint, [0, 1, 0], [0.4, 0, 0], -2.121, -0.15, 30),
    # Continuous, as on the real PR2.
    "r_forearm_roll": (
        RevoluteJoint,
        [1, 0, 0],
        [0, 0, 0],
        -np.inf,
        np.inf,
        30,
    ),
    "r_wrist_flex": (RevoluteJoint, [0, 1, 0], [0.321, 0, 0], -2.0, -0.1, 10),
    "r_wrist_roll": (RevoluteJoint, [1, 0, 0], [0, 0, 0], -np.inf, np.inf, 10),
}


@pytest.fixture(scope="module")
def plant():
    plant, _ = AddMultibodyPlantSceneGraph(DiagramBuilder(), time_step=0.0)
    AddRobot(plant, LoadRobotConfig("pr2_like"))
    plant.Finalize()
    return plant


def test_joints_match_the_table(plant):
    for name, (cls, axis, origin, lo, hi, effort) in EXPECTED.items():
        joint = plant.GetJointByName(name)
        assert isinstance(joint, cls), name
        np.testing.assert_allclose(
            joint.frame_on_parent()
            .CalcPoseInBodyFrame(plant.CreateDefaultContext())
            .translation(),
            origin,
            atol=1e-9,
            err_msg=name,
        )
        # Both joint frames are aligned with their links here.
        np.testing.assert_allclose(
            joint.translation_axis()
            if cls is PrismaticJoint
            else joint.revolute_axis(),
            axis,
            err_msg=name,
        )
        np.testing.assert_allclose(
            [
                joint.position_lower_limits()[0],
                joint.position_upper_limits()[0],
            ],
            [lo, hi],
            atol=1e-6,
            err_msg=name,
        )
        actuator = plant.GetJointActuatorByName(name)
        if effort is not None:
            assert actuator.effort_limit() == effort, name
        else:
            assert actuator.effort_limit() >= 1000, name
    finger_names = set(LoadRobotConfig("pr2_like").gripper.joints)
    dof_names = {
        plant.get_joint(i).name()
        for i in plant.GetJointIndices()
        if plant.get_joint(i).num_positions() == 1
    }
    assert dof_names == set(EXPECTED) | finger_names
    assert plant.num_positions() == 13
    assert plant.num_actuators() == 13


def test_velocity_limits_are_pr2s(plant):
    # PR2's URDF velocity limits, rad/s (m/s for the torso).
    expected = {
        "r_shoulder_pan": 2.088,
        "r_shoulder_lift": 2.082,
        "r_upper_arm_roll": 3.27,
        "r_elbow_flex": 3.3,
        "r_forearm_roll": 3.6,
        "r_wrist_flex": 3.078,
        "r_wrist_roll": 3.6,
        "torso_lift": 0.013,
    }
    for name, v in expected.items():
        assert plant.GetJointByName(name).velocity_upper_limits()[0] == v


def _Tool(plant, **positions):
    context = plant.CreateDefaultContext()
    q = np.zeros(plant.num_positions())
    for name, value in positions.items():
        q[plant.GetJointByName(name).position_start()] = value
    plant.SetPositions(context, q)
    tool = plant.GetFrameByName("tool_frame").CalcPoseInWorld(context)
    pan = plant.GetFrameByName("shoulder").CalcPoseInWorld(context)
    return tool.translation(), pan.translation()


def test_forward_kinematics_by_hand(plant):
    # All joints at zero: the tool is 0.1 + 0.4 + 0.321 + 0.18 = 1.001 m in
    # front of the shoulder pan axis, which is at (-0.05, -0.188, 0.7907).
    p_WT, p_WS = _Tool(plant)
    np.testing.assert_allclose(p_WS, [-0.05, -0.188, 0.7907], atol=1e-12)
    np.testing.assert_allclose(p_WT - p_WS, [1.001, 0, 0], atol=1e-12)
    # Pan by +90°: the arm points left (+y).
    p_WT, p_WS = _Tool(plant, r_shoulder_pan=np.pi / 2)
    np.testing.assert_allclose(p_WT - p_WS, [0, 1.001, 0], atol=1e-12)
    # Elbow flex -90° about +y turns the forearm up: R_y(-π/2) x = +z.
    p_WT, p_WS = _Tool(plant, r_elbow_flex=-np.pi / 2)
    np.testing.assert_allclose(p_WT - p_WS, [0.5, 0, 0.501], atol=1e-12)
    # The base and torso carry the shoulder: yaw 90° maps x to y, so the
    # shoulder's (-0.05, -0.188) in the base becomes (0.188, -0.05).
    p_WT, p_WS = _Tool(
        plant, base_x=1.0, base_y=2.0, base_yaw=np.pi / 2, torso_lift=0.2
    )
    np.testing.assert_allclose(p_WS, [1.188, 1.95, 0.9907], atol=1e-12)
    np.testing.assert_allclose(p_WT - p_WS, [0, 1.001, 0], atol=1e-12)


def test_masses_are_plausible(plant):
    masses = {
        plant.get_body(i).name(): plant.get_body(i).default_mass()
        for i in plant.GetBodyIndices(plant.GetModelInstanceByName("pr2_like"))
    }
    assert len(set(masses.values())) > 5
    assert 100 <= sum(masses.values()) <= 250
    assert (
        masses["base_link"]
        > masses["torso_lift_link"]
        > masses["r_upper_arm_roll_link"]
    )


def test_links_that_can_touch_the_world_collide(plant):
    for name in (
        "base_link",
        "torso_lift_link",
        "l_arm_tucked",
        "r_shoulder_pan_link",
        "r_upper_arm_roll_link",
        "r_elbow_flex_link",
        "r_forearm_roll_link",
        "r_wrist_roll_link",
        "r_gripper_l_finger_link",
        "r_gripper_r_finger_link",
    ):
        assert plant.GetCollisionGeometriesForBody(plant.GetBodyByName(name)), (
            name
        )


def test_public_frames_exist(plant):
    config = LoadRobotConfig("pr2_like")
    names = [config.end_effector.frame] + [
        spec.frame for spec in config.body_points.values()
    ]
    assert names == ["tool_frame", "base", "shoulder", "elbow"]
    for name in names:
        assert plant.HasFrameNamed(name)
