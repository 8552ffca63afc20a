"""The benchmark's jobs: the goal observer's candidate goals, generated and
the paper's."""

import numpy as np
import pytest

from incapability.diagrams.bench.jobs import ObserverCandidates
from incapability.diagrams.studies.goal_observer import CANDIDATES, InferGoal


@pytest.mark.parametrize(
    "displacement", [[0, 0, 0.2], [-0.2, 0, 0], [0.1, 0.17, 0], [0, 0.05, -0.1]]
)
def test_generated_candidates(displacement):
    candidates = ObserverCandidates("x", "do it", displacement)
    assert candidates[0].statement == "do it"
    u = candidates[0].directions[0]
    a = candidates[2].directions[0]
    b = candidates[3].directions[0]
    np.testing.assert_allclose(
        np.array([u, a, b]) @ np.array([u, a, b]).T, np.eye(3), atol=1e-12
    )
    # A motion along the goal ranks it first; a motion across does not.
    assert InferGoal([0.1 * u], candidates).ranks[0] == 1
    assert InferGoal([0.1 * a], candidates).ranks[0] > 1


def test_builtin_tasks_use_the_papers_candidates():
    assert ObserverCandidates("lift", "", [0, 0, 1]) is CANDIDATES["lift"]


@pytest.mark.slow
def test_a_plan_row_carries_the_legibility_observers_reading():
    """The plan row's legibility columns are Dragan and Srinivasa's
    legibility of the planned path (the mean body point), recomputed here
    from the plan JSON's knots; on the built-in push it ranks the true
    goal first."""
    from incapability.diagrams.bench.jobs import RunPlanJob
    from incapability.diagrams.planning import MakeAttemptProblem
    from incapability.diagrams.studies.legibility_observer import (
        Legibility,
        SeenPath,
    )
    from incapability.models.scenario import LoadScenario

    job = dict(
        task_id="push",
        family="builtin",
        direction="forward",
        variant="plan",
        task="push",
        builtin="push",
    )
    result = RunPlanJob(job)
    row = result["row"]
    assert row["plan_success"] and row["legibility_top1"] is True
    scenario = LoadScenario("push")
    robot = MakeAttemptProblem(scenario).planning_scene.robot
    path = SeenPath(robot.PointPaths(np.array(result["plan"]["knots"])))
    expected = Legibility(
        path,
        CANDIDATES["push"],
        reach=float(np.linalg.norm(scenario.displacement)),
    )
    assert row["legibility_p"] == pytest.approx(expected.probabilities[0])
    assert row["legibility_p"] > 1.0 / len(CANDIDATES["push"])
