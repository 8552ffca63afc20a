"""The robot description's physics fields (counterbalance, effort and
velocity limits, the mount), the Counterbalance system, the statics at a
configuration, and the verdict of a run."""

from pathlib import Path

import numpy as np
import pytest

import incapability.models.robot as mut
from incapability.diagrams.reaction_run import (
    JudgeRun,
    Outcome,
    ReactionRun,
    VerdictConfig,
)
from incapability.systems.robot_model import MakeRobotOnlyModel

REPO = Path(__file__).resolve().parents[1]
CORPUS = REPO / "tests" / "robots"

# Every physics field, on the corpus's pedestal arm (a floating root).
ONE_OF_EVERYTHING = f"""
name: physics
model: {CORPUS / "pedestal_arm.sdf"}
package_xmls: [{REPO / "models" / "package.xml"}]
end_effector: {{frame: tool_frame}}
base: {{type: none, mount: {{body: base_link, xyz: [0.5, 0, 0.1],
        rpy: [0, 0, 1.5708]}}}}
arm_joints: [r_shoulder_pan, r_shoulder_lift, r_upper_arm_roll, r_elbow_flex,
             r_forearm_roll, r_wrist_flex, r_wrist_roll]
torso_joint: torso_lift
gripper: {{joints: [r_gripper_l_finger, r_gripper_r_finger], open: 0.04}}
counterbalance: {{r_shoulder_lift: 0.5, torso_lift: 1.0}}
effort_limits: {{r_shoulder_lift: 12.0}}
velocity_limits: {{r_elbow_flex: 0.5}}
"""


def _Load(tmp_path, text):
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    return mut.LoadRobotConfig(str(path))


def test_defaults_have_no_counterbalance_and_no_overrides():
    config = mut.RobotConfig()
    assert config.counterbalance == {} and config.effort_limits == {}
    assert config.velocity_limits == {} and config.base.mount is None


def test_one_of_everything(tmp_path):
    robot = MakeRobotOnlyModel(_Load(tmp_path, ONE_OF_EVERYTHING))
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
        _Load(tmp_path, ONE_OF_EVERYTHING.replace(old, new))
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
    config = _Load(tmp_path, ONE_OF_EVERYTHING.replace(old, new))
    with pytest.raises(mut.RobotConfigError) as e:
        MakeRobotOnlyModel(config)
    assert "robot.yaml" in str(e.value) and f"'{field}'" in str(e.value)


def _Run(**fields) -> ReactionRun:
    """A synthetic run record: the hand goes from 0.3 m away to x_f."""
    n = 50
    x_f = np.array([0.6, -0.2, 0.8])
    ee = x_f + np.linspace(0.3, 0.0, n)[:, None] * np.array([[-1, 0, 0]])
    base = dict(
        task="toy",
        variant="incapable",
        baseline=None,
        robot=None,
        robot_fields={},
        times=np.linspace(0, 1, n),
        plant_states=np.zeros((n, 1)),
        positions=np.zeros((n, 1)),
        commanded_positions=np.zeros((n, 1)),
        ee_positions=ee,
        object_positions=np.tile(x_f, (n, 1)),
        object_poses=np.zeros((n, 7)),
        ee_in_object=np.zeros((n, 3)),
        diagnostic_names=[],
        diagnostics=np.zeros((n, 0)),
        stuck=np.zeros(n, dtype=bool),
        phases=[],
        plans=[],
        detection_time=0.5,
        release_time=None,
        x_f=x_f.copy(),
        x_f_scenario=x_f,
        x_d=x_f + [0, 0, 0.2],
        lock_release_time=None,
        sim_time=1.0,
        wall_time=1.0,
        finished=True,
    )
    base.update(fields)
    return ReactionRun(**base)


def test_verdicts_tell_the_outcomes_apart():
    x_f = np.array([0.6, -0.2, 0.8])
    assert JudgeRun(_Run()).outcome is Outcome.AS_DESIGNED
    assert JudgeRun(_Run()).exit_code == 0
    far = JudgeRun(_Run(x_f=x_f + [0, 0, -0.52]))
    assert far.outcome is Outcome.X_F_FAR and "520 mm" in far.Describe()
    assert JudgeRun(_Run(detection_time=None)).outcome is Outcome.NOT_STUCK
    short = JudgeRun(_Run(finished=False))
    assert short.outcome is Outcome.CUT_SHORT and short.exit_code == 7
    sagged = _Run(
        ee_positions=np.tile(x_f + [0, 0, -0.075], (50, 1)),
        detection_time=None,
        x_f=None,
        finished=False,
    )
    verdict = JudgeRun(sagged)
    assert verdict.outcome is Outcome.NEVER_REACHED_X_F
    assert verdict.problems == [
        Outcome.NEVER_REACHED_X_F,
        Outcome.NOT_STUCK,
        Outcome.CUT_SHORT,
    ]
    assert "within 75 mm" in verdict.Describe()
    capable = _Run(variant="capable", detection_time=None, x_f=None)
    away = JudgeRun(capable)
    assert away.outcome is Outcome.AWAY_FROM_X_D
    assert "200 mm from x_d" in away.Describe()
    assert JudgeRun(capable, VerdictConfig(goal_tolerance=0.3)).exit_code == 0
    # Every outcome has its own exit status, none of them 1, 2 or 128+.
    codes = [o.exit_code for o in Outcome]
    assert len(set(codes)) == len(codes)
    assert not {1, 2} & set(codes) and max(codes) < 128


def test_the_verdict_tolerances_are_reaction_options(tmp_path):
    """simulate judges with ReactionOptions.verdict, loadable from its
    --options YAML and checked like every other option."""
    from incapability.diagrams.reaction import LoadReactionOptions
    from incapability.models import InputError

    path = tmp_path / "options.yaml"
    path.write_text("verdict: {goal_tolerance: 0.3}\n")
    options = LoadReactionOptions(str(path))
    assert options.verdict == VerdictConfig(goal_tolerance=0.3)
    capable = _Run(variant="capable", detection_time=None, x_f=None)
    assert JudgeRun(capable, options.verdict).exit_code == 0
    path.write_text("verdict: {reach_tolerance: -0.01}\n")
    with pytest.raises(InputError, match="verdict.reach_tolerance"):
        LoadReactionOptions(str(path))
