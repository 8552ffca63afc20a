"""The stuck-object detector's default thresholds in simulated runs (not
only in unit tests of its rule): a heavy, damped object that moves slowly
but moves is not stuck (the speed threshold), and a knock that moves a
stuck object sideways is not giving way (the give-way direction)."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from incapability.diagrams.reaction import MakeReactionDiagram
from incapability.diagrams.reaction_run import (
    MakeReactionRun,
    ReactionDone,
    RunReaction,
)
from incapability.diagrams.scene import OBJECT_JOINT_NAME
from incapability.models.scenario import LoadScenario, ObjectVariant
from incapability.systems.stuck_detection import DetectorConfig

CONFIG = DetectorConfig()
FULL_REACTION = [
    "approach",
    "task",
    "plan",
    "attempt_1",
    "rewind_1",
    "attempt_2",
    "rewind_2",
    "attempt_3",
    "rewind_3",
    "hold",
]


def _LongestRun(mask) -> int:
    best = current = 0
    for m in mask:
        current = current + 1 if m else 0
        best = max(best, current)
    return best


@pytest.mark.slow
def test_a_slow_heavy_shelf_that_moves_is_not_stuck():
    """The push task's shelf on a stiff damper (1500 N·s/m): the hand leads
    it by more than min_lead while it slides at 1 to 10 cm/s, i.e. above
    max_object_speed but below ten times it, for longer than the dwell. Not
    stuck; the task gets done. (With max_object_speed ten times too high it
    is detected at once and the run 'resumes'.)"""
    scenario = LoadScenario("push")
    scenario = dc.replace(scenario, capable=ObjectVariant(damping=1500.0))
    run = RunReaction(scenario, capable=True)
    names = list(run.diagnostic_names)
    lead = run.diagnostics[:, names.index("lead")]
    speed = run.diagnostics[:, names.index("object_speed")]
    # The run exercises the threshold: how long it sat between 1× and 10×.
    between = (
        (lead > CONFIG.min_lead)
        & (speed > CONFIG.max_object_speed)
        & (speed < 10 * CONFIG.max_object_speed)
    )
    sample = float(np.median(np.diff(run.times)))
    assert _LongestRun(between) * sample > 2 * CONFIG.dwell_time
    assert run.detection_time is None, run.detection_reason
    assert [p.name for p in run.phases] == ["approach", "task", "hold"]
    assert run.final_ee_error() < CONFIG.goal_tolerance


def _KnockedRun(scenario, knock_speed, knock_delay=0.3):
    """The reaction, with the object's joint given ``knock_speed`` at
    ``knock_delay`` after the detection; returns the run and the largest
    joint displacement after the knock."""
    diagram = MakeReactionDiagram(scenario)
    simulator = Simulator(diagram)
    simulator.Initialize()
    context = simulator.get_mutable_context()
    detector = diagram.detector()
    detector_context = detector.GetMyContextFromRoot(context)
    while not detector.memory(detector_context).stuck:
        simulator.AdvanceTo(context.get_time() + 0.05)
        assert context.get_time() < 10.0, "never detected"
    simulator.AdvanceTo(context.get_time() + knock_delay)
    plant = diagram.plant()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    joint = plant.GetJointByName(OBJECT_JOINT_NAME)
    q0 = joint.get_translation(plant_context)
    joint.set_translation_rate(plant_context, knock_speed)
    knocked = 0.0
    while not ReactionDone(diagram, context):
        simulator.AdvanceTo(context.get_time() + 0.02)
        knocked = max(knocked, abs(joint.get_translation(plant_context) - q0))
        assert context.get_time() < diagram.options.max_duration
    return MakeReactionRun(diagram, context), knocked


@pytest.mark.slow
def test_a_knock_sideways_in_a_run_is_not_giving_way():
    """A shelf on sideways rails, latched (300 N, 2 cm): pushed forward it
    is stuck; knocked along its rails at 0.5 m/s during the first attempt
    it moves sideways by more than the release distance and springs back.
    Not giving way: the reaction plays on. (Measuring the give-way as the
    distance moved in any direction releases it, and the run 'resumes'.)"""
    scenario = LoadScenario("push")
    scenario = dc.replace(
        scenario,
        task_object=dc.replace(
            scenario.task_object,
            axis=[0.0, 1.0, 0.0],
            limits=[-0.5, 0.5],
            lock_strength=300.0,
            lock_deflection=0.02,
        ),
        incapable=ObjectVariant(locked=True),
    )
    run, knocked = _KnockedRun(scenario, knock_speed=0.5)
    assert knocked > 1.5 * CONFIG.release_distance
    assert run.release_time is None
    assert [p.name for p in run.phases] == FULL_REACTION
