"""StuckObjectDetector's observation and update timing with real plants:
tests that kill the surviving mutants of benchmarks/mutation.py."""

import dataclasses as dc

import numpy as np
import pytest
from object_point_inputs import FixObjectPoint
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

import incapability.systems.stuck_object_detector as mut
from incapability.diagrams.scene import MakePlanningScene
from incapability.diagrams.task_execution import AddTaskPlant, MakeNominalTask
from incapability.models.scenario import LoadScenario
from incapability.systems.stuck_detection import (
    AddNoise,
    DetectorConfig,
    SensorNoise,
)


@dc.dataclass
class _Setup:
    scenario: object
    nominal: object
    task_plant: object
    diagram: object


def _MakeSetup(task):
    scenario = LoadScenario(task)
    nominal = MakeNominalTask(MakePlanningScene(scenario), scenario)
    builder = DiagramBuilder()
    task_plant = AddTaskPlant(builder, scenario, capable=False)
    return _Setup(scenario, nominal, task_plant, builder.Build())


@pytest.fixture(scope="module")
def lift():
    return _MakeSetup("lift")


@pytest.fixture(scope="module")
def pull():
    return _MakeSetup("pull")


def _Step(setup, q_robot, duration):
    """Contact results and plant state after ``duration`` with the robot
    held at q_robot (unactuated)."""
    plant = setup.task_plant.plant
    robot = setup.task_plant.handles.robot
    context = setup.diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, robot, q_robot)
    plant.get_actuation_input_port(robot).FixValue(
        plant_context, np.zeros(plant.num_actuators(robot))
    )
    Simulator(setup.diagram, context).AdvanceTo(duration)
    contacts = plant.get_contact_results_output_port().Eval(plant_context)
    return contacts, plant.GetPositionsAndVelocities(plant_context)


def _Dut(setup, contacts, x, **kwargs):
    plant = setup.task_plant.plant
    s = setup.scenario
    dut = mut.StuckObjectDetector(
        robot_model=setup.task_plant.handles.robot_model,
        object_body=plant.GetBodyByName(s.task_object.body),
        x_f=s.x_f,
        x_d=s.x_d,
        **kwargs,
    )
    context = dut.CreateDefaultContext()
    dut.get_contact_results_input_port().FixValue(context, contacts)
    dut.get_plant_state_input_port().FixValue(context, x)
    FixObjectPoint(
        dut, context, plant, plant.GetBodyByName(s.task_object.body), s.x_f, x
    )
    n = plant.num_multibody_states(setup.task_plant.handles.robot)
    dut.get_commanded_state_input_port().FixValue(context, np.zeros(n))
    return dut, context


def test_the_object_on_its_support_is_not_a_grasp(lift):
    # The cup settles on the table; the hand is 8 cm away at q_pre.
    n = lift.nominal
    contacts, x = _Step(lift, n.Opened(n.q_pre), 0.05)
    assert contacts.num_point_pair_contacts() > 0
    dut, context = _Dut(lift, contacts, x)
    assert dut.Observe(context).contact_force == 0.0


def test_a_hydroelastic_grasp_counts(pull):
    # The finger pads (compliant hydroelastic) closed on the door's handle
    # (rigid hydroelastic): the force is the sum of the patches' forces.
    n = pull.nominal
    contacts, x = _Step(pull, n.Closed(n.q_f), 1e-3)
    assert contacts.num_hydroelastic_contacts() > 0
    expected = sum(
        np.linalg.norm(
            contacts.hydroelastic_contact_info(i).F_Ac_W().translational()
        )
        for i in range(contacts.num_hydroelastic_contacts())
    )
    assert expected > 1.0
    dut, context = _Dut(pull, contacts, x)
    assert dut.Observe(context).contact_force == pytest.approx(expected)


def test_the_tracked_point_velocity_by_finite_differences(pull):
    # The door turns about its hinge at 0.5 rad/s: the tracked point (the
    # handle, at x_f) moves at ω × r, checked by central differences.
    plant = pull.task_plant.plant
    joint = plant.GetJointByName(pull.task_plant.handles.object_joint_name)
    contacts, x = _Step(pull, pull.nominal.Opened(pull.nominal.q_pre), 1e-3)
    context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(context, x)
    theta, omega, h = -0.3, 0.5, 1e-6

    def Observed(angle, rate):
        joint.set_angle(context, angle)
        joint.set_angular_rate(context, rate)
        dut, dut_context = _Dut(
            pull, contacts, plant.GetPositionsAndVelocities(context)
        )
        return dut.Observe(dut_context)

    obs = Observed(theta, omega)
    v_fd = (
        Observed(theta + omega * h, 0).p_WO
        - Observed(theta - omega * h, 0).p_WO
    ) / (2 * h)
    assert np.linalg.norm(v_fd) > 0.2  # 0.53 m from the hinge
    np.testing.assert_allclose(obs.v_WO, v_fd, atol=1e-6)
    assert obs.object_speed == pytest.approx(np.linalg.norm(v_fd), abs=1e-6)


def test_update_k_draws_the_noise_of_index_k(pull):
    """The noise at an update depends on the seed and the update's index
    k = t / period (SensorNoise): the force seen at each update is
    AddNoise's for that index."""
    n = pull.nominal
    contacts, x = _Step(pull, n.Closed(n.q_f), 1e-3)
    noise = SensorNoise(force_std=2.0, seed=4)
    dut, context = _Dut(pull, contacts, x, noise=noise)
    simulator = Simulator(dut, context)
    clean = dut.Observe(context)
    seen = []
    for k in range(1, 6):
        simulator.AdvanceTo(k * dut.config().period + 1e-6)
        seen.append(dut.memory(context).contact_force)
        expected = AddNoise(clean, noise, k).contact_force
        assert seen[-1] == pytest.approx(expected)
    assert len(set(seen)) == len(seen)


def test_updates_run_every_period_from_zero(pull):
    n = pull.nominal
    contacts, x = _Step(pull, n.Opened(n.q_pre), 1e-3)
    dut, context = _Dut(pull, contacts, x, config=DetectorConfig(period=0.3))
    assert dut.memory(context).filtered is None
    Simulator(dut, context).AdvanceTo(0.1)
    # One update, at t = 0.
    assert dut.memory(context).filtered is not None
    assert dut.memory(context).filtered.time == 0.0


def test_ports_have_the_documented_sizes(pull):
    n = pull.nominal
    contacts, x = _Step(pull, n.Opened(n.q_pre), 1e-3)
    dut, _ = _Dut(pull, contacts, x)
    assert dut.get_stuck_output_port().size() == 1
    assert dut.get_x_f_output_port().size() == 3
    assert dut.get_detection_time_output_port().size() == 1
