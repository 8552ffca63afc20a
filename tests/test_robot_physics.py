"""The robot description's physics fields (counterbalance, effort and
velocity limits, the mount), the Counterbalance system, the statics at a
configuration, and the verdict of a run."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable

import incapability.models.robot as mut
from incapability.diagrams.controller import MakeRobotController
from incapability.diagrams.reaction_run import (
    JudgeRun,
    Outcome,
    ReactionRun,
    VerdictConfig,
)
from incapability.systems.counterbalance import Counterbalance
from incapability.systems.robot_model import MakeRobotOnlyModel
from incapability.systems.statics import CalcStaticStrength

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


def test_counterbalance_force_carries_its_share_of_gravity(tmp_path):
    robot = MakeRobotOnlyModel(_Load(tmp_path, ONE_OF_EVERYTHING))
    plant = robot.plant
    dut = Counterbalance(robot_model=robot)
    context = dut.CreateDefaultContext()
    q = plant.GetPositions(plant.CreateDefaultContext())
    q[plant.GetJointByName("r_shoulder_lift").position_start()] = 0.4
    dut.get_state_input_port().FixValue(
        context, np.concatenate([q, np.zeros(plant.num_velocities())])
    )
    tau = dut.get_generalized_force_output_port().Eval(context)
    # By hand: the shoulder lift carries the weight of everything beyond
    # it, whose centre of mass is at p_C; its gravity torque about the
    # joint axis is ((p_C − p_J) × m g) · axis, and the counterbalance
    # carries half of it; the torso carries all of the arm and torso.
    plant_context = plant.CreateDefaultContext()
    plant.SetPositions(plant_context, q)
    lift = plant.GetJointByName("r_shoulder_lift")
    beyond = plant.GetBodiesKinematicallyAffectedBy([lift.index()])
    bodies = [plant.get_body(b) for b in beyond]
    m = sum(b.get_mass(plant_context) for b in bodies)
    p_C = (
        sum(
            b.get_mass(plant_context)
            * (
                b.EvalPoseInWorld(plant_context)
                @ b.CalcCenterOfMassInBodyFrame(plant_context)
            )
            for b in bodies
        )
        / m
    )
    X_WJ = lift.frame_on_child().CalcPoseInWorld(plant_context)
    axis_W = X_WJ.rotation() @ lift.revolute_axis()
    g = np.array([0, 0, -9.81 * m])
    torque = np.cross(p_C - X_WJ.translation(), g) @ axis_W
    assert tau[lift.velocity_start()] == pytest.approx(-0.5 * torque, rel=1e-6)
    torso = plant.GetJointByName("torso_lift")
    everything = sum(
        plant.get_body(b).get_mass(plant_context)
        for b in plant.GetBodiesKinematicallyAffectedBy([torso.index()])
    )
    assert tau[torso.velocity_start()] == pytest.approx(9.81 * everything)
    others = np.ones(len(tau), dtype=bool)
    others[[lift.velocity_start(), torso.velocity_start()]] = False
    assert not tau[others].any()


def test_the_controller_leaves_the_counterbalance_share_to_it(tmp_path):
    config = _Load(tmp_path, ONE_OF_EVERYTHING)
    # Strong enough that nothing saturates here.
    config.effort_limits = {"r_shoulder_lift": 100.0}
    robot = MakeRobotOnlyModel(config)
    n_v = robot.plant.num_velocities()
    q = robot.plant.GetPositions(robot.plant.CreateDefaultContext())
    x = np.concatenate([q, np.zeros(n_v)])

    def Actuation(config):
        dut = MakeRobotController(q, config)
        context = dut.CreateDefaultContext()
        dut.get_estimated_state_input_port().FixValue(context, x)
        dut.get_desired_state_input_port().FixValue(context, x)
        dut.get_desired_acceleration_input_port().FixValue(
            context, np.zeros(n_v)
        )
        return (
            dut.get_actuation_output_port().Eval(context),
            dut.get_counterbalance_force_output_port().Eval(context),
        )

    with_cb, tau_cb = Actuation(config)
    config.counterbalance = {}
    without, zero = Actuation(config)
    assert not zero.any() and tau_cb.any()
    # At rest on the command the actuators hold −τ_g without, and
    # −τ_g − τ_cb with a counterbalance (B maps actuators to velocities).
    tau_g = robot.plant.CalcGravityGeneralizedForces(
        robot.plant.CreateDefaultContext()
    )
    B = robot.plant.MakeActuationMatrix()
    np.testing.assert_allclose(B @ without, -tau_g, atol=1e-9)
    np.testing.assert_allclose(B @ with_cb, -tau_g - tau_cb, atol=1e-9)


def test_statics_by_hand_for_a_pushing_arm(tmp_path):
    config = _Load(tmp_path, ONE_OF_EVERYTHING)
    config.counterbalance, config.effort_limits = {}, {}
    robot = MakeRobotOnlyModel(config)
    plant = robot.plant
    context = plant.CreateDefaultContext()
    q = plant.GetPositions(context)
    d = np.array([1.0, 0.0, 0.0])
    dut = CalcStaticStrength(robot, context, q, d)
    tau_g = plant.CalcGravityGeneralizedForces(context)
    J = plant.CalcJacobianTranslationalVelocity(
        context,
        JacobianWrtVariable.kV,
        robot.ee_frame,
        np.zeros(3),
        plant.world_frame(),
        plant.world_frame(),
    )
    a = J.T @ d
    effort = robot.EffortLimits()
    bounds = [
        (effort[i] + np.sign(a[i]) * tau_g[i]) / abs(a[i])
        for i in (
            plant.GetJointByName(n).velocity_start() for n in config.arm_joints
        )
        if abs(a[i]) > 1e-12
    ]
    assert dut.holds()
    assert dut.max_force == pytest.approx(max(min(bounds), 0.0))
    # A weaker shoulder lift than its gravity load cannot hold the arm.
    lift = plant.GetJointByName("r_shoulder_lift").velocity_start()
    load = abs(tau_g[lift])
    assert load > 1.0
    config.effort_limits = {"r_shoulder_lift": 0.5 * load}

    def Statics(config):
        robot = MakeRobotOnlyModel(config)
        context = robot.plant.CreateDefaultContext()
        return CalcStaticStrength(robot, context, q, d)

    weak = Statics(config)
    assert not weak.holds() and weak.max_force == 0.0
    assert [j.joint for j in weak.failing()] == ["r_shoulder_lift"]
    # A counterbalance that carries the rest makes it hold again.
    config.counterbalance = {"r_shoulder_lift": 0.6}
    held = Statics(config)
    assert held.holds()
    (line,) = [j for j in held.joints if j.joint == "r_shoulder_lift"]
    assert line.actuator == pytest.approx(0.4 * line.gravity)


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
