"""The hand's freedom at x_f (Scenario.hand_freedom), as the attempt uses
it, and what a weak attempt says is missing (issue 25)."""

import dataclasses as dc

import numpy as np
import pytest

import incapability.systems.attempt_optimization as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import (
    HandFreedom,
    LoadScenario,
    ScenarioError,
    ValidateScenario,
)


@pytest.mark.parametrize(
    "freedom, field",
    [
        (HandFreedom(kind="twist"), "hand_freedom.kind"),
        (HandFreedom(kind="axis", axis=[0, 0, 0]), "hand_freedom.axis"),
        (HandFreedom(kind="axis", axis=[0, 1]), "hand_freedom.axis"),
        (HandFreedom(kind="cone", angle=2.0), "hand_freedom.angle"),
        (HandFreedom(kind="cone", angle=-0.1), "hand_freedom.angle"),
    ],
)
def test_a_malformed_hand_freedom_is_named(freedom, field):
    scenario = dc.replace(LoadScenario("lift"), hand_freedom=freedom)
    with pytest.raises(ScenarioError, match=field):
        ValidateScenario(scenario, "lift.yaml")


def test_the_built_in_tasks_state_none():
    for task in ("lift", "pull_down"):
        freedom = LoadScenario(task).hand_freedom
        assert freedom.kind == "none" and freedom.AsProblemField() is None


def _MeanCos(problem, result):
    d = problem.x_d - problem.target
    m = np.mean(
        [result.displacements[b] for b in ("base", "shoulder", "elbow")], 0
    )
    return float(m @ d / (np.linalg.norm(m) * np.linalg.norm(d)))


@pytest.fixture(scope="module")
def pull_down():
    """mobile_ur on pull_down, held as the options say and free about the
    lever bar's axis (the tool's z: at rpy_f = (π/2, 0, 0) it lies along
    the world's y, the bar)."""
    problem = MakeAttemptProblem(LoadScenario("pull_down", robot="mobile_ur"))
    bar = dc.replace(problem, hand_freedom=("axis", np.array([0.0, 0, 1])))
    return problem, mut.PlanAttempt(problem), bar, mut.PlanAttempt(bar)


def test_a_hand_free_about_the_bar_keeps_the_bar_and_turns_about_it(
    pull_down,
):
    _, _, problem, dut = pull_down
    assert dut.success, dut.status
    plant = problem.planning_scene.plant
    context = plant.CreateDefaultContext()
    tool = problem.planning_scene.robot.ee_frame

    def R(q):
        plant.SetPositions(context, q)
        return tool.CalcPoseInWorld(context).rotation()

    R0 = R(dut.knots[0])
    for q in dut.knots:
        bar = R(q).col(2)
        assert np.arccos(np.clip(bar @ R0.col(2), -1, 1)) <= 0.1 + 1e-6
    # It uses the freedom: the hand rolls about the bar by more than the
    # 0.1 rad a held hand may turn.
    turned = (R0.inverse() @ R(dut.knots[-1])).ToAngleAxis().angle()
    assert turned > 0.1


def test_the_bar_freedom_aligns_mobile_ur_pull_down_better(pull_down):
    """Measured: mean cos 0.62 held, 0.69 free about the bar; the 0.7 of
    test_body_points_mimic_the_end_effector is still not reached
    (README, "The robots")."""
    held_problem, held, bar_problem, bar = pull_down
    assert _MeanCos(bar_problem, bar) > _MeanCos(held_problem, held) + 0.03


def test_a_weak_attempt_names_the_missing_freedom():
    """mobile_ur's lift: a 6-joint arm with the hand held has no redundant
    joint, the base is fixed, the hand may turn 0.1 rad."""
    problem = MakeAttemptProblem(LoadScenario("lift", robot="mobile_ur"))
    dut = mut.PlanAttempt(problem)
    assert dut.status == "weak", dut.status
    for missing in ("redundancy", "base_free", "hand_freedom"):
        assert missing in dut.weakness, dut.weakness
    pr2 = mut.PlanAttempt(
        MakeAttemptProblem(LoadScenario("lift")),
        mut.AttemptOptions(cost="q", distance="l2"),
    )
    assert pr2.status == "weak"
    # The PR2-like's 7-joint arm keeps one redundant joint.
    assert "redundancy" not in pr2.weakness, pr2.weakness


def test_the_reaction_plans_with_the_scenario_hand_freedom():
    """A task stating ``axis`` (the lever bar's) is planned alike by
    ``plan``'s problem and by the reaction diagram's planner: the same
    knots, and not those of a hand held as the options say."""
    from pydrake.systems.analysis import Simulator

    from incapability.diagrams.reaction import (
        MakeReactionDiagram,
        ReactionOptions,
    )
    from incapability.systems.reaction_planning import (
        MAX_CANDIDATE_DISTANCE,
    )

    scenario = dc.replace(
        LoadScenario("pull_down", robot="mobile_ur"),
        hand_freedom=HandFreedom(kind="axis", axis=[0.0, 0.0, 1.0]),
    )
    reaction = MakeReactionDiagram(scenario)
    planner = reaction.GetSubsystemByName("planner")
    problem = MakeAttemptProblem(scenario)
    context = planner.CreateDefaultContext()
    planner.get_stuck_input_port().FixValue(context, [1.0])
    planner.get_replan_request_input_port().FixValue(context, [0.0])
    planner.get_x_f_input_port().FixValue(context, problem.target)
    q_f = problem.q_reference
    planner.get_robot_state_input_port().FixValue(context, np.r_[q_f, 0 * q_f])
    Simulator(planner, context).AdvanceTo(0.001)
    plan = planner.get_plan_output_port().Eval(context)
    assert plan.success, plan.status

    # `plan`'s problem, pressed as the reaction presses (PlanReaction).
    press = ReactionOptions().press_distance
    d = (problem.x_d - problem.target) / np.linalg.norm(
        problem.x_d - problem.target
    )
    pressed = dc.replace(
        problem,
        target=problem.target + press * d,
        x_d=problem.x_d + press * d,
        max_candidate_distance=MAX_CANDIDATE_DISTANCE,
    )
    options = ReactionOptions().attempt
    same = mut.PlanAttempt(pressed, options)
    np.testing.assert_allclose(plan.knots, same.knots, atol=1e-9)
    held = mut.PlanAttempt(dc.replace(pressed, hand_freedom=None), options)
    assert np.max(np.abs(held.knots - same.knots)) > 1e-3
