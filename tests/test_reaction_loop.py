"""The reaction diagram's loop around the plant (issue 23): how often its
Python systems are evaluated during an attempt, what the sequencer plays
when a re-plan fails inside a simulated run, and when SimulateReaction
ends a run."""

import dataclasses as dc
import functools
import inspect
from collections import defaultdict

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus, LeafSystem

from incapability.diagrams.reaction import (
    MakeReactionDiagram,
    ReactionOptions,
)
from incapability.diagrams.reaction_run import ReactionDone, SimulateReaction
from incapability.models.scenario import LoadScenario
from incapability.systems.reaction_planning import AttemptPlan, PlanReaction
from incapability.systems.task_sequencing import Phase


def _PythonLeafSystems():
    """Every LeafSystem subclass defined in incapability's modules."""
    found, todo = [], list(LeafSystem.__subclasses__())
    while todo:
        cls = todo.pop()
        todo += cls.__subclasses__()
        if cls.__module__.startswith("incapability."):
            found.append(cls)
    return found


def _FailingReplan(scene, **kwargs):
    """PlanReaction for the first plan; every re-plan fails with no knots
    (what a re-plan that finds nothing answers)."""
    if kwargs["repetition"] == 1:
        return PlanReaction(scene, **kwargs)
    return AttemptPlan(
        plan_id=kwargs["plan_id"],
        repetition=kwargs["repetition"],
        fallback=True,
        status="injected re-plan failure",
        x_f=np.asarray(kwargs["x_f"], dtype=float),
    )


def _Closed(diagram, knots) -> np.ndarray:
    """Plan knots as the sequencer plays them (gripper closed)."""
    return np.array([diagram.nominal.Closed(q) for q in knots])


@dc.dataclass
class _Run:
    diagram: object
    context: object
    # (class.method) -> the times its calls were made at.
    calls: dict
    # The sequencer's phase log when the run was stopped.
    phases: list
    knots_after: np.ndarray


@pytest.fixture(scope="module")
def run():
    """mobile_ur's push (its drawer has a Lock) until rewind_2 begins, with
    every output calculation of the Python systems counted and every
    re-plan failing."""
    calls = defaultdict(list)

    def Counted(name, calc):
        @functools.wraps(calc)
        def Wrapper(self, context, *args):
            calls[name].append(context.get_time())
            return calc(self, context, *args)

        return Wrapper

    with pytest.MonkeyPatch.context() as patch:
        for cls in _PythonLeafSystems():
            for name, calc in inspect.getmembers(cls, inspect.isfunction):
                if name.startswith("_Calc"):
                    patch.setattr(
                        cls, name, Counted(f"{cls.__name__}.{name}", calc)
                    )
        diagram = MakeReactionDiagram(
            LoadScenario("push", robot="mobile_ur"),
            plan_function=_FailingReplan,
        )
    simulator = Simulator(diagram)
    context = simulator.get_context()
    sequencer = diagram.sequencer()
    state = lambda: sequencer.sequencer_state(  # noqa: E731
        sequencer.GetMyContextFromRoot(context)
    )
    knots_first = None
    while not (state().kind is Phase.REWIND and state().repetition == 2):
        assert context.get_time() < 15.0, f"stuck in {state().phase}"
        simulator.AdvanceTo(context.get_time() + 0.05)
        if knots_first is None and state().kind is Phase.ATTEMPT:
            knots_first = state().knots
    s = state()
    planner = diagram.planner()
    plans = planner.plans(planner.GetMyContextFromRoot(context))
    assert [p.repetition for p in plans[1:]] == [1, 2]
    assert plans[1].success and not plans[2].success
    assert np.array_equal(knots_first, _Closed(diagram, plans[1].knots))
    return _Run(diagram, context, dict(calls), s.log, s.knots)


def _Window(run, name):
    phase = next(p for p in run.phases if p.name == name)
    return phase.start, phase.end


@pytest.mark.slow
def test_no_python_output_at_the_plant_rate(run):
    start, end = _Window(run, "attempt_1")
    h = run.diagram.plant().time_step()
    steps = (end - start) / h
    counted = {
        name: sum(start <= t < end for t in times)
        for name, times in run.calls.items()
    }
    # Every Python output (the sequencer's, read by the detector and the
    # loggers; the detector, planner, object point and latch): at most
    # once per 5 ms (the detector's period), 5 plant steps. The controller
    # reads the sequencer's trajectory from its C++ player.
    assert "TaskSequencer._CalcDesiredState" in counted, sorted(counted)
    assert max(counted.values()) <= steps / 5 + 2, counted


@pytest.mark.slow
def test_a_failed_replan_keeps_the_previous_knots(run):
    # attempt_2 was played (its re-plan failed), with the first plan's
    # knots: the sequencer still holds them.
    names = [p.name for p in run.phases]
    assert names[-3:] == ["rewind_1", "attempt_2", "rewind_2"]
    planner = run.diagram.planner()
    plans = planner.plans(planner.GetMyContextFromRoot(run.context))
    expected = _Closed(run.diagram, plans[1].knots)
    assert run.knots_after.shape == expected.shape
    np.testing.assert_array_equal(run.knots_after, expected)


def _EndWithPerStepMonitor(diagram) -> float:
    """When a run ends if ReactionDone is checked after every step (as
    SimulateReaction did before it looked only every CHECK_PERIOD)."""
    simulator = Simulator(diagram)

    def Monitor(context):
        if ReactionDone(diagram, context):
            return EventStatus.ReachedTermination(diagram, "reaction done")
        return EventStatus.Succeeded()

    simulator.set_monitor(Monitor)
    simulator.AdvanceTo(diagram.options.max_duration)
    return simulator.get_context().get_time()


@pytest.mark.slow
@pytest.mark.parametrize("settle_time", [1.0, 0.0505])
def test_a_run_ends_at_the_step_a_per_step_monitor_ends_it(settle_time):
    # The capable push of mobile_ur: the task succeeds and holds (4 s).
    scenario = LoadScenario("push", robot="mobile_ur")
    options = ReactionOptions(settle_time=settle_time)
    run = SimulateReaction(
        MakeReactionDiagram(scenario, capable=True, options=options)
    )
    expected = _EndWithPerStepMonitor(
        MakeReactionDiagram(scenario, capable=True, options=options)
    )
    assert run.finished
    assert run.sim_time == expected


def test_should_stop_ends_a_run_with_keyboard_interrupt():
    diagram = MakeReactionDiagram(LoadScenario("push", robot="mobile_ur"))
    polls = []

    def ShouldStop():
        polls.append(True)
        return len(polls) > 3

    with pytest.raises(KeyboardInterrupt):
        SimulateReaction(diagram, should_stop=ShouldStop)
    # Polled every CHECK_PERIOD of simulated time: stopped at the fourth.
    assert len(polls) == 4
