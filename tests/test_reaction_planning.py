"""PlanReaction on the lift's real planning scene: the plan presses
`press_distance` beyond x_f toward x_d, starts at the measured
configuration, replans warm, and never raises for a planner failure
(it asks for the repeated-failure motion instead). (The reaction in
simulation is tested in test_reaction.py.)"""

import logging

import numpy as np
import pytest

import incapability.systems.reaction_planning as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import LoadScenario
from incapability.systems.attempt_optimization import AttemptOptions


@pytest.fixture(scope="module")
def lift():
    return MakeAttemptProblem(LoadScenario("lift"))


def _Plan(problem, **kwargs):
    kw = dict(
        q_measured=problem.q_reference,
        x_f=problem.target,
        x_d=problem.x_d,
        base_free=False,
        options=AttemptOptions(),
        plan_id=1,
        repetition=1,
        R_WT=problem.R_WT,
        hand_freedom=problem.hand_freedom,
    )
    return mut.PlanReaction(problem.planning_scene, **{**kw, **kwargs})


def _Tool(problem, q):
    scene = problem.planning_scene
    context = scene.plant.CreateDefaultContext()
    scene.plant.SetPositions(context, q)
    return scene.robot.ee_frame.CalcPoseInWorld(context).translation()


def test_the_plan_presses_beyond_x_f_from_the_measured_configuration(lift):
    plan = _Plan(lift, press_distance=0.02)
    assert plan.success and not plan.fallback
    assert (plan.plan_id, plan.repetition) == (1, 1)
    np.testing.assert_array_equal(plan.x_f, lift.target)
    direction = (lift.x_d - lift.target) / np.linalg.norm(
        lift.x_d - lift.target
    )
    np.testing.assert_allclose(plan.target, lift.target + 0.02 * direction)
    # ξ_0 from the measured configuration, moved to press the target:
    # near it, so no transition.
    assert plan.xi_0_source == "supplied_0" and len(plan.transition) == 0
    assert np.abs(plan.knots[0] - lift.q_reference).max() < 0.05
    np.testing.assert_allclose(
        _Tool(lift, plan.knots[0]), plan.target, atol=1e-3
    )
    assert plan.knots.shape[1] == len(lift.q_reference)
    assert plan.planning_time_s > 0
    # A replan warm-started from it keeps the measured start.
    again = _Plan(lift, plan_id=2, repetition=2, warm_start=plan)
    assert again.success and again.xi_0_source == "supplied_0"
    assert (again.plan_id, again.repetition) == (2, 2)


def test_a_planner_failure_is_a_fallback_plan_not_an_exception(lift, caplog):
    with caplog.at_level(logging.WARNING, logger=mut.__name__):
        plan = _Plan(lift, q_measured=lift.q_reference[:5])
    assert plan.fallback and not plan.success
    assert plan.status.startswith("planner raised InputError: q_reference")
    assert len(plan.knots) == 0
    assert "falling back to repeated failure" in caplog.text


def test_a_transition_keeps_the_tool_at_x_f(lift):
    scene = lift.planning_scene
    q_from = lift.q_reference
    q_to = np.array(q_from)
    roll = scene.plant.GetJointByName("r_wrist_roll").position_start()
    q_to[roll] += 0.4
    knots = mut._Transition(scene, q_from, q_to, lift.target, 0.0025)
    assert knots.shape == (7, len(q_from))
    np.testing.assert_array_equal(knots[0], q_from)
    np.testing.assert_array_equal(knots[-1], q_to)
    for q in knots:
        np.testing.assert_allclose(_Tool(lift, q), lift.target, atol=1e-3)
