"""The robot's joint controller (diagrams/controller.py): its ports by
FixValue and Eval against the control law computed by hand from the
robot-only plant."""

import dataclasses as dc

import numpy as np
import pytest

import incapability.diagrams.controller as mut
from incapability.models.robot import LoadRobotConfig
from incapability.systems.robot_model import MakeRobotOnlyModel


@pytest.fixture(scope="module")
def pr2():
    """(config with a counterbalance of half the first arm joint's gravity,
    its robot-only model, q_nominal, the controller)."""
    config = LoadRobotConfig("pr2_like")
    shoulder = config.arm_joints[1]
    config = dc.replace(config, counterbalance={shoulder: 0.5})
    model = MakeRobotOnlyModel(config)
    q = model.plant.GetDefaultPositions()
    # An arm pose out of the zero configuration: gravity loads the arm.
    pose = [0.3, 0.4, -0.2, -1.0]
    for name, value in zip(config.arm_joints[:4], pose, strict=True):
        joint = model.plant.GetJointByName(name, model.instance)
        q[joint.position_start()] = value
    return config, model, q, mut.MakeRobotController(q, config)


def _Eval(dut, q, v, q_d, v_d, a_d):
    context = dut.CreateDefaultContext()
    x = np.concatenate([q, v])
    dut.get_estimated_state_input_port().FixValue(context, x)
    dut.get_desired_state_input_port().FixValue(
        context, np.concatenate([q_d, v_d])
    )
    dut.get_desired_acceleration_input_port().FixValue(context, a_d)
    return {
        name: port.Eval(context)
        for name, port in [
            ("actuation", dut.get_actuation_output_port()),
            ("base", dut.get_base_force_output_port()),
            ("counterbalance", dut.get_counterbalance_force_output_port()),
            ("desired", dut.get_actuator_desired_state_output_port()),
        ]
    }


def _Gravity(model, q):
    context = model.plant.CreateDefaultContext()
    model.plant.SetPositions(context, q)
    return model.plant.CalcGravityGeneralizedForces(context)


def _Clip(model, tau):
    B = model.plant.MakeActuationMatrix()
    u_max = np.array(
        [
            model.plant.get_joint_actuator(i).effort_limit()
            for i in model.plant.GetJointActuatorIndices()
        ]
    )
    return np.clip(B.T @ tau, -u_max, u_max)


def test_joint_stiffness_follows_the_gains_or_the_effort_rule(pr2):
    config, model, _, _ = pr2
    K = mut.JointStiffness(model)
    for joint, actuator in model.ActuatedJoints():
        i = joint.velocity_start()
        if joint.name() in config.gripper.joints:
            assert K[i] == config.gripper.stiffness > 0
        elif joint.name() in config.gains:
            assert K[i] == config.gains[joint.name()]
        else:
            assert K[i] == pytest.approx(
                actuator.effort_limit() / config.gain_error
            )


def test_every_actuator_gets_its_stiffness_and_critical_damping(pr2):
    """SAP's PD on each actuator: K, and D = 2 √(K M_ii(q_nominal))."""
    _, model, q, dut = pr2
    gains = dut.actuator_pd_gains()
    K = mut.JointStiffness(model)
    context = model.plant.CreateDefaultContext()
    model.plant.SetPositions(context, q)
    M = model.plant.CalcMassMatrix(context)
    joints = [j for j, _ in model.ActuatedJoints()]
    assert sorted(gains) == sorted(j.name() for j in joints)
    for joint in joints:
        i = joint.velocity_start()
        assert gains[joint.name()].p == K[i] > 0
        assert gains[joint.name()].d == pytest.approx(
            2 * np.sqrt(K[i] * M[i, i]), rel=1e-12
        )


def test_holding_still_asks_the_actuators_for_gravity_less_the_counterbalance(
    pr2,
):
    """At q_d = q, v = v_d = 0, a_d = 0: τ = −τ_g, of which the
    counterbalance carries s ⊙ (−τ_g); u = clip(Bᵀ (−(1 − s) ⊙ τ_g))."""
    _, model, q, dut = pr2
    n = model.plant.num_velocities()
    out = _Eval(dut, q, np.zeros(n), q, np.zeros(n), np.zeros(n))
    tau_g = _Gravity(model, q)
    s = model.counterbalance
    assert s.max() == 0.5 and np.abs(tau_g[s > 0]).min() > 0.1
    np.testing.assert_allclose(out["counterbalance"], -s * tau_g, atol=1e-9)
    np.testing.assert_allclose(
        out["actuation"], _Clip(model, -(1 - s) * tau_g), atol=1e-9
    )


def test_the_actuation_is_the_feedforward_alone(pr2):
    """The actuators' PD is the plant's: a position or velocity error
    leaves this Diagram's actuation unchanged (and the desired state goes
    to the plant, below)."""
    config, model, q, dut = pr2
    n = model.plant.num_velocities()
    zero = np.zeros(n)
    rest = _Eval(dut, q, zero, q, zero, zero)["actuation"]
    joint = model.plant.GetJointByName(config.arm_joints[2], model.instance)
    dq = np.zeros(n)
    dq[joint.velocity_start()] = 1e-3
    for moved in [
        _Eval(dut, q, zero, q + dq, zero, zero),
        _Eval(dut, q, zero, q, dq, zero),
    ]:
        np.testing.assert_allclose(moved["actuation"], rest, atol=1e-12)


def test_the_actuator_desired_state_selects_each_actuators_joint(pr2):
    _, model, q, dut = pr2
    n = model.plant.num_velocities()
    v_d = np.arange(n, dtype=float)
    q_d = q + 0.01
    desired = _Eval(dut, q, np.zeros(n), q_d, v_d, np.zeros(n))["desired"]
    joints = [j for j, _ in model.ActuatedJoints()]
    np.testing.assert_allclose(
        desired,
        [q_d[j.position_start()] for j in joints]
        + [v_d[j.velocity_start()] for j in joints],
    )
