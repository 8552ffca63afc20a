"""The robot description's physics fields (counterbalance, effort and
velocity limits, the mount): loaded, checked and bound to the model.
(The Counterbalance system is tested in test_counterbalance.py, the
statics in test_statics.py, the verdict in test_reaction_run.py.)"""

import numpy as np
import pytest
from robot_corpus import ONE_OF_EVERYTHING, LoadRobotText

import incapability.models.robot as mut
from incapability.systems.robot_model import MakeRobotOnlyModel


def test_defaults_have_no_counterbalance_and_no_overrides():
    config = mut.RobotConfig()
    assert config.counterbalance == {} and config.effort_limits == {}
    assert config.velocity_limits == {} and config.base.mount is None


def test_one_of_everything(tmp_path):
    robot = MakeRobotOnlyModel(LoadRobotText(tmp_path, ONE_OF_EVERYTHING))
    plant = robot.plant
    lift = plant.GetJointByName("r_shoulder_lift")
    assert robot.EffortLimits()[lift.velocity_start()] == 12.0
    elbow = plant.GetJointByName("r_elbow_flex")
    assert plant.GetVelocityUpperLimits()[elbow.velocity_start()] == 0.5
    assert plant.GetVelocityLowerLimits()[elbow.velocity_start()] == -0.5
    shares = robot.counterbalance
    assert shares[lift.velocity_start()] == 0.5 and shares.sum() == 1.5
    X_WB = plant.GetBodyByName("base_link").EvalPoseInWorld(
        plant.CreateDefaultContext()
    )
    np.testing.assert_allclose(X_WB.translation(), [0.5, 0, 0.1])
    np.testing.assert_allclose(
        X_WB.rotation().matrix()[:, 0], [0, 1, 0], atol=1e-4
    )


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("r_shoulder_lift: 0.5", "r_shoulder_lift: 1.5", "counterbalance"),
        ("torso_lift: 1.0}", "base_x: 1.0}", "counterbalance.base_x"),
        ("r_shoulder_lift: 12.0", "r_shoulder_lift: -1", "effort_limits"),
        ("r_elbow_flex: 0.5", "r_elbow_flex: .inf", "velocity_limits"),
        ("type: none", "type: planar, joints: [x]", "base.mount"),
        ("xyz: [0.5, 0, 0.1]", "xyz: [0.5, 0]", "base.mount.xyz"),
    ],
)
def test_malformed_fields_are_named_on_load(tmp_path, old, new, field):
    assert old in ONE_OF_EVERYTHING
    with pytest.raises(mut.RobotConfigError) as e:
        LoadRobotText(tmp_path, ONE_OF_EVERYTHING.replace(old, new))
    assert "robot.yaml" in str(e.value) and f"'{field}" in str(e.value)


@pytest.mark.parametrize(
    "old, new, field",
    [
        ("r_shoulder_lift: 12.0", "r_nope: 12.0", "effort_limits.r_nope"),
        ("r_elbow_flex: 0.5", "r_nope: 0.5", "velocity_limits.r_nope"),
        ("body: base_link", "body: r_elbow_flex_link", "base.mount.body"),
        ("body: base_link", "body: no_link", "base.mount.body"),
    ],
)
def test_wrong_names_are_named_on_bind(tmp_path, old, new, field):
    config = LoadRobotText(tmp_path, ONE_OF_EVERYTHING.replace(old, new))
    with pytest.raises(mut.RobotConfigError) as e:
        MakeRobotOnlyModel(config)
    assert "robot.yaml" in str(e.value) and f"'{field}'" in str(e.value)
