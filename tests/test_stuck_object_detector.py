"""StuckObjectDetector's ports, with fixed inputs from a real plant."""

import numpy as np
import pytest
from object_point_inputs import FixObjectPoint
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

import incapability.systems.stuck_object_detector as mut
from incapability.diagrams.scene import MakePlanningScene
from incapability.diagrams.task_execution import AddTaskPlant, MakeNominalTask
from incapability.models.scenario import LoadScenario


@pytest.fixture(scope="module")
def setup():
    scenario = LoadScenario("push")
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    builder = DiagramBuilder()
    task_plant = AddTaskPlant(builder, scenario, capable=False)
    diagram = builder.Build()
    return scenario, nominal, task_plant, diagram


def _Inputs(setup, *, q_robot, pressed):
    """Contact results and state of the plant with the robot at q_robot,
    the fingertips pressed 2 mm into the shelf (or not), after one step
    (a discrete plant reports the contact results of its last step)."""
    scenario, nominal, task_plant, diagram = setup
    plant = task_plant.plant
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    q = np.array(q_robot)
    plant.SetPositions(plant_context, task_plant.handles.robot, q)
    if pressed:
        plant.SetPositions(
            plant_context,
            task_plant.handles.robot,
            q + np.r_[0.002, np.zeros(len(q) - 1)],
        )
    robot = task_plant.handles.robot
    plant.get_actuation_input_port(robot).FixValue(
        plant_context, np.zeros(plant.num_actuators(robot))
    )
    Simulator(diagram, context).AdvanceTo(plant.time_step())
    contacts = plant.get_contact_results_output_port().Eval(plant_context)
    return contacts, plant.GetPositionsAndVelocities(plant_context)


def _MakeDut(setup):
    scenario, nominal, task_plant, _ = setup
    plant = task_plant.plant
    return mut.StuckObjectDetector(
        robot_model=task_plant.handles.robot_model,
        object_body=plant.GetBodyByName("shelf"),
        x_f=scenario.x_f,
        x_d=scenario.x_d,
    )


def _Simulate(setup, dut, contacts, x, commanded, duration):
    scenario, _, task_plant, _ = setup
    plant = task_plant.plant
    context = dut.CreateDefaultContext()
    dut.GetInputPort("contact_results").FixValue(context, contacts)
    dut.GetInputPort("plant_state").FixValue(context, x)
    dut.GetInputPort("commanded_state").FixValue(context, commanded)
    # The object point that the diagram's ObjectPoint feeds it.
    FixObjectPoint(
        dut, context, plant, plant.GetBodyByName("shelf"), scenario.x_f, x
    )
    simulator = Simulator(dut, context)
    simulator.AdvanceTo(duration)
    return context


def test_ports_before_any_update(setup):
    dut = _MakeDut(setup)
    context = dut.CreateDefaultContext()
    assert dut.GetOutputPort("stuck").Eval(context)[0] == 0
    assert np.all(np.isnan(dut.GetOutputPort("x_f").Eval(context)))
    assert np.isnan(dut.GetOutputPort("detection_time").Eval(context)[0])
    assert len(dut.GetOutputPort("diagnostics").Eval(context)) == 4


def test_pushing_a_locked_shelf_is_stuck(setup):
    scenario, nominal, _, _ = setup
    dut = _MakeDut(setup)
    contacts, x = _Inputs(setup, q_robot=nominal.q_f, pressed=True)
    assert contacts.num_point_pair_contacts() > 0
    # The command is 3 cm further along x_d − x_f than the hand: the base
    # (base_x is position 0) moved ahead.
    # The command is fixed (at rest), so the rest dwell applies.
    commanded = np.r_[nominal.q_f + np.r_[0.03, np.zeros(12)], np.zeros(13)]
    context = _Simulate(setup, dut, contacts, x, commanded, 0.8)
    assert dut.GetOutputPort("stuck").Eval(context)[0] == 1
    t = dut.GetOutputPort("detection_time").Eval(context)[0]
    assert t == pytest.approx(dut.config().rest_dwell_time, abs=1e-9)
    x_f = dut.GetOutputPort("x_f").Eval(context)
    assert np.linalg.norm(x_f - scenario.x_f) < 0.005
    force, lead, speed, motion = dut.GetOutputPort("diagnostics").Eval(context)
    assert force > 1.0 and lead == pytest.approx(0.03, abs=0.003)
    # The shelf's lock is a stiff latch (1 mm at 5 kN): it barely moves.
    assert speed < 0.005 and motion < 0.0005


def test_no_contact_or_no_lead_is_not_stuck(setup):
    _, nominal, _, _ = setup
    dut = _MakeDut(setup)
    # The hand 12 cm back from the shelf (q_pre): no contact.
    contacts, x = _Inputs(setup, q_robot=nominal.q_pre, pressed=False)
    assert contacts.num_point_pair_contacts() == 0
    commanded = np.r_[nominal.q_f + np.r_[0.03, np.zeros(12)], np.zeros(13)]
    context = _Simulate(setup, dut, contacts, x, commanded, 0.5)
    assert dut.GetOutputPort("stuck").Eval(context)[0] == 0
    # In contact, but the command is where the hand is.
    contacts, x = _Inputs(setup, q_robot=nominal.q_f, pressed=True)
    context = _Simulate(
        setup, dut, contacts, x, np.r_[x[:13], np.zeros(13)], 0.5
    )
    assert dut.GetOutputPort("stuck").Eval(context)[0] == 0
