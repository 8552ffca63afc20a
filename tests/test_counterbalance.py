"""The Counterbalance system: the force carrying its share of gravity, and
the controller leaving that share to it."""

import numpy as np
import pytest
from robot_corpus import ONE_OF_EVERYTHING, LoadRobotText

from incapability.diagrams.controller import MakeRobotController
from incapability.systems.counterbalance import Counterbalance
from incapability.systems.robot_model import MakeRobotOnlyModel


def test_counterbalance_force_carries_its_share_of_gravity(tmp_path):
    robot = MakeRobotOnlyModel(LoadRobotText(tmp_path, ONE_OF_EVERYTHING))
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
    config = LoadRobotText(tmp_path, ONE_OF_EVERYTHING)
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
