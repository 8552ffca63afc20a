"""The legibility observer (Dragan and Srinivasa's P(G | ξ_{S→Q}))."""

import numpy as np
import pytest

import incapability.diagrams.studies.legibility_observer as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.diagrams.studies.goal_observer import CANDIDATES, Candidate
from incapability.diagrams.task_execution import MakeNominalTask
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.attempt_optimization import PlanAttempt

X, Y, Z = np.eye(3)


def test_probabilities_by_hand():
    """A straight motion a along +z with reach L: the goal S + L z costs
    a + (L − a) − L = 0, the goal S (no motion) a + a, the goals S ± L x
    a + sqrt(L² + a²) − L; "either way" splits its prior in two."""
    L, a, beta = 0.2, 0.1, 3.0
    path = np.array([[0, 0, 0], [0, 0, a / 2], [0, 0, a]])
    candidates = [
        Candidate("up", [Z]),
        Candidate("stay", []),
        Candidate("sideways", [X, -X]),
    ]
    dut = mut.InferGoalFromPath(path, candidates, reach=L, beta=beta)
    side = -beta * (a + np.hypot(L, a) - L) / L
    logs = np.array([0.0, -beta * 2 * a / L, side])
    expected = np.exp(logs) / np.exp(logs).sum()
    np.testing.assert_allclose(dut.probabilities, expected)
    np.testing.assert_array_equal(dut.ranks, [1, 3, 2])


def test_a_detour_costs_legibility_not_the_last_posterior():
    """At one instant only S and Q count (C(ξ_{S→Q}) is common to every
    goal); the legibility of the motion (Dragan and Srinivasa's integral,
    early points weighted more) drops for a path that heads sideways
    first, to the same end."""
    candidates = [Candidate("up", [Z]), Candidate("side", [X])]
    straight = np.array([[0, 0, 0], [0, 0, 0.05], [0, 0, 0.1]])
    detour = np.array([[0, 0, 0], [0.1, 0, 0.05], [0, 0, 0.1]])
    end = [
        mut.InferGoalFromPath(path, candidates, reach=0.2).probabilities
        for path in (straight, detour)
    ]
    np.testing.assert_allclose(end[0], end[1])
    legible = [
        mut.Legibility(path, candidates, reach=0.2).probabilities[0]
        for path in (straight, detour)
    ]
    assert legible[0] > legible[1] + 0.1
    # By hand for the straight path: weights 2, 1 on its two points.
    p = [
        mut.InferGoalFromPath(straight[: t + 1], candidates, reach=0.2)
        for t in (1, 2)
    ]
    np.testing.assert_allclose(
        legible[0], (2 * p[0].probabilities[0] + p[1].probabilities[0]) / 3
    )


def test_no_motion_favours_no_goal_and_bad_input_is_named():
    candidates = CANDIDATES["pull"]
    dut = mut.InferGoalFromPath(np.zeros((3, 3)), candidates, reach=0.2)
    # Every goal costs 0 extra when nothing moved: the priors decide.
    np.testing.assert_allclose(dut.probabilities, 0.25)
    with pytest.raises(ValueError, match="path"):
        mut.InferGoalFromPath(np.zeros((3, 2)), candidates, reach=0.2)
    with pytest.raises(ValueError, match="reach"):
        mut.InferGoalFromPath(np.zeros((3, 3)), candidates, reach=0.0)


@pytest.fixture(scope="module")
def seen():
    """Per task: the seen path of the planned attempt (its knots) and of
    the repeated-failure baseline's fast phase (the straight joint-space
    line from the pre-contact pose q_pre back to ξ_0 = q_f, 11 points)."""
    out = {}
    for task in BuiltinTaskNames():
        scenario = LoadScenario(task)
        problem = MakeAttemptProblem(scenario)
        robot = problem.planning_scene.robot
        attempt = PlanAttempt(problem)
        assert attempt.success, attempt.status
        nominal = MakeNominalTask(problem.planning_scene, scenario)
        s = np.linspace(0, 1, 11)[:, None]
        baseline = (1 - s) * nominal.q_pre + s * nominal.q_f
        reach = float(np.linalg.norm(problem.x_d - problem.target))
        out[task] = (
            mut.SeenPath(robot.PointPaths(attempt.knots)),
            mut.SeenPath(robot.PointPaths(baseline)),
            reach,
        )
    return out


@pytest.mark.parametrize("task", BuiltinTaskNames())
def test_the_attempt_is_legible_and_the_baseline_less(task, seen):
    attempt, baseline, reach = seen[task]
    a = mut.InferGoalFromPath(attempt, CANDIDATES[task], reach=reach)
    b = mut.InferGoalFromPath(baseline, CANDIDATES[task], reach=reach)
    # The correct goal is listed first.
    assert a.ranks[0] == 1, (a.statements, a.probabilities)
    assert a.probabilities[0] > b.probabilities[0], (
        a.probabilities,
        b.probabilities,
    )


def test_the_report_reads_a_log_as_the_planned_path():
    """report.ObservedLegibility on a log whose attempt phase plays the
    knots equals Legibility of their seen path; no attempt phase: None."""
    from incapability.diagrams.studies.report import ObservedLegibility

    problem = MakeAttemptProblem(LoadScenario("push"))
    attempt = PlanAttempt(problem)
    robot = problem.planning_scene.robot
    knots = attempt.knots
    from synthetic_run import SyntheticRun

    def Run(phase):
        return SyntheticRun(
            task="push",
            times=np.arange(len(knots), dtype=float),
            positions=knots,
            phases=[(phase, 0.0, len(knots) - 1.0)],
            x_f=problem.target,
            x_d=problem.x_d,
        )

    reach = float(np.linalg.norm(problem.x_d - problem.target))
    expected = mut.Legibility(
        mut.SeenPath(robot.PointPaths(knots)), CANDIDATES["push"], reach=reach
    ).probabilities[0]
    assert ObservedLegibility(Run("attempt_1"), "push") == pytest.approx(
        expected
    )
    assert ObservedLegibility(Run("hold"), "push") is None
