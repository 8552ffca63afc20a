"""ExpressiveAttemptPlanner's ports and (re)planning, with fixed inputs."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

import incapability.systems.expressive_attempt_planner as mut
from incapability.diagrams.scene import (
    MakePlanningScene,
    SolveTaskConfigurations,
)
from incapability.models.scenario import LoadScenario
from incapability.systems.reaction_planning import AttemptPlan, PlanReaction


@pytest.fixture(scope="module")
def lift():
    scenario = LoadScenario("lift")
    scene = MakePlanningScene(scenario)
    q_f = SolveTaskConfigurations(scene, scenario).q_f
    return scenario, scene, q_f


def _Harness(lift, plan_function=PlanReaction):
    scenario, scene, q_f = lift
    dut = mut.ExpressiveAttemptPlanner(
        planning_scene=scene,
        x_d=scenario.x_d,
        base_free=False,
        plan_function=plan_function,
    )
    context = dut.CreateDefaultContext()
    dut.GetInputPort("x_f").FixValue(context, scenario.x_f)
    dut.GetInputPort("robot_state").FixValue(context, np.r_[q_f, q_f * 0])
    return dut, context, Simulator(dut, context)


def _Inputs(dut, context, *, stuck, request):
    dut.GetInputPort("stuck").FixValue(context, [float(stuck)])
    dut.GetInputPort("replan_request").FixValue(context, [float(request)])


def test_plans_on_the_rising_edge_and_for_each_request(lift):
    dut, context, simulator = _Harness(lift)
    _Inputs(dut, context, stuck=False, request=0)
    simulator.AdvanceTo(0.05)
    assert dut.GetOutputPort("plan").Eval(context).plan_id == 0
    _Inputs(dut, context, stuck=True, request=0)
    simulator.AdvanceTo(0.1)
    plan = dut.GetOutputPort("plan").Eval(context)
    assert (plan.plan_id, plan.repetition, plan.success) == (1, 1, True)
    # The attempt presses 1.5 cm beyond x_f toward x_d (up).
    np.testing.assert_allclose(plan.target - plan.x_f, [0, 0, 0.015])
    # If another ξ_0 won, the transition goes from the measured q (tool at
    # x_f) to it with the tool at the pressed target after the first knot.
    _, scene, q_f = lift
    if plan.xi_0_source != "supplied_0":
        np.testing.assert_allclose(plan.transition[0], q_f)
        np.testing.assert_allclose(plan.transition[-1], plan.knots[0])
        plant = scene.plant
        context_p = plant.CreateDefaultContext()
        for q in plan.transition[1:]:
            plant.SetPositions(context_p, q)
            p_WT = plant.GetFrameByName("tool_frame").CalcPoseInWorld(context_p)
            assert np.linalg.norm(p_WT.translation() - plan.target) < 2e-3
    simulator.AdvanceTo(0.2)
    assert dut.GetOutputPort("plan").Eval(context).plan_id == 1
    _Inputs(dut, context, stuck=True, request=2)
    simulator.AdvanceTo(0.3)
    plan = dut.GetOutputPort("plan").Eval(context)
    assert (plan.plan_id, plan.repetition, plan.success) == (2, 2, True)
    assert len(dut.plans(context)) == 3


def test_a_failed_replan_is_answered_and_the_next_one_warm_starts(lift):
    calls = []

    def FailSecond(*args, repetition, warm_start, **kwargs):
        calls.append((repetition, warm_start))
        if repetition == 2:
            return AttemptPlan(
                plan_id=kwargs["plan_id"],
                repetition=2,
                fallback=True,
                status="injected failure",
            )
        return PlanReaction(
            *args, repetition=repetition, warm_start=warm_start, **kwargs
        )

    dut, context, simulator = _Harness(lift, FailSecond)
    for request, until in ((0, 0.05), (2, 0.1), (3, 0.15)):
        _Inputs(dut, context, stuck=True, request=request)
        simulator.AdvanceTo(until)
    plans = dut.plans(context)[1:]
    assert [(p.repetition, p.success) for p in plans] == [
        (1, True),
        (2, False),
        (3, True),
    ]
    # Repetition 3 was warm-started from plan 1, the last that succeeded.
    assert calls[2][1].plan_id == plans[0].plan_id == 1


def test_a_crashing_planner_gives_a_fallback_plan(lift):
    def Crash(*args, **kwargs):
        raise RuntimeError("injected")

    dut, context, simulator = _Harness(lift, Crash)
    _Inputs(dut, context, stuck=True, request=0)
    simulator.AdvanceTo(0.05)
    plan = dut.GetOutputPort("plan").Eval(context)
    assert plan.fallback and "RuntimeError: injected" in plan.status


def test_a_replan_is_seeded_with_the_previous_xi_T(lift, monkeypatch):
    """A warm-started re-plan (receding horizon) has the measured
    configuration as its only ξ_0 candidate and the previous plan's ξ_T —
    not its ξ_0 — as the guess of the final knot."""
    import incapability.systems.reaction_planning as planning

    scenario, scene, q_f = lift
    kwargs = dict(
        x_f=scenario.x_f,
        x_d=scenario.x_d,
        base_free=False,
        options=planning.AttemptOptions(),
    )
    first = PlanReaction(
        scene, q_measured=q_f, plan_id=1, repetition=1, **kwargs
    )
    assert first.success
    seen = []
    real = planning.PlanAttempt

    def Spy(problem, options):
        seen.append((problem, options))
        return real(problem, options)

    monkeypatch.setattr(planning, "PlanAttempt", Spy)
    q_now = first.knots[0] + 0.01  # The arm came back a little off ξ_0.
    second = PlanReaction(
        scene,
        q_measured=q_now,
        plan_id=2,
        repetition=2,
        warm_start=first,
        **kwargs,
    )
    ((problem, options),) = seen
    np.testing.assert_array_equal(problem.xi_T_guess, first.knots[-1])
    assert not np.allclose(problem.xi_T_guess, first.knots[0])
    assert options.num_seeds == 0
    np.testing.assert_array_equal(problem.initial_configurations[0], q_now)
    assert second.success
    # Seeded there, the new ξ_T lands near the old one.
    change = np.linalg.norm(second.knots[-1] - first.knots[-1])
    travel = np.linalg.norm(first.knots[-1] - first.knots[0])
    assert change < 0.5 * travel, (change, travel)
