"""CalcStaticStrength: the statics at a configuration, checked by hand."""

import numpy as np
import pytest
from pydrake.multibody.tree import JacobianWrtVariable
from robot_corpus import ONE_OF_EVERYTHING, LoadRobotText

from incapability.systems.robot_model import MakeRobotOnlyModel
from incapability.systems.statics import CalcStaticStrength


def test_statics_by_hand_for_a_pushing_arm(tmp_path):
    config = LoadRobotText(tmp_path, ONE_OF_EVERYTHING)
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
