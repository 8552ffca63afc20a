"""The attempt does not depend on rounding: the same attempt from any
equal start (issue 25). ξ_T = ξ_0 is a stationary point of d_proj, and a
1e-16 change of its gradient once turned a 0.46 m elbow motion into a
`weak` attempt; stage 1 now starts from several steps that break that
symmetry (attempt_optimization._Starts).

CI plans the ten rows of ``CI_ROWS`` (every robot, task, cost and distance
among them, and the rows that moved before the starts were added); with
``INCAPABILITY_ALL_START_ROWS=1`` it plans all 90 (both robots × five
tasks × three costs × three distances), as
``benchmarks/attempt_starts.py`` does with a table (README, "The same
attempt from any equal start")."""

import dataclasses as dc
import os

import numpy as np
import pytest

import incapability.systems.attempt_optimization as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.diagrams.studies.comparison import SECTION_4
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.similarity import DISTANCES

# Measured (1e-9 rad, seed 1; benchmarks/attempt_starts.py), the same
# with main's optimizer before this round's changes: of the 90 rows these
# end elsewhere. Strict: a fix makes them fail.
UNSTABLE = {
    ("pr2_like", "lift", "q", "proj"): (
        "c_q with d_proj: both ends are SNOPT info 41 (cannot be improved) "
        "on a flat optimum, objectives 0.16122 / 0.16123, 2.2 mm apart"
    ),
    ("pr2_like", "push_sideways", "q", "dot"): (
        "c_q with d_dot: two local optima, objectives 0.2414 / 0.2382, "
        "28 mm apart"
    ),
}

# The rows CI plans (about 15 s of plans on a quiet machine; the full 90
# take 7 min, a few c_q rows 10–100 s each): each robot and task once,
# each cost × distance pair at least once, and the two rows that moved
# most before the stage-1 starts and stage 2's held ξ_T (c_b d_proj on
# lift, 46 mm; c_ee d_dot on push, 72 mm).
CI_ROWS = (
    ("pr2_like", "lift", "b", "proj"),
    ("pr2_like", "push", "ee", "dot"),
    ("pr2_like", "pull", "b", "dot"),
    ("pr2_like", "pull_down", "q", "l2"),
    ("pr2_like", "push_sideways", "b", "l2"),
    ("mobile_ur", "lift", "ee", "proj"),
    ("mobile_ur", "push", "b", "proj"),
    ("mobile_ur", "pull", "q", "dot"),
    ("mobile_ur", "pull_down", "ee", "l2"),
    ("mobile_ur", "push_sideways", "q", "proj"),
)


def AllRows():
    for robot in BuiltinRobotNames():
        for task in BuiltinTaskNames():
            for cost in mut.COSTS:
                for distance in DISTANCES:
                    yield robot, task, cost, distance


def Perturbed(problem, scale=1e-9, seed=1):
    """The problem with q_reference and the supplied ξ_0 moved by ``scale``
    rad (or m) in the free positions."""
    rng = np.random.default_rng(seed)
    e = scale * rng.standard_normal(len(problem.q_reference))
    free = problem.planning_scene.robot.FreeMask(base=problem.base_free)
    e[~free] = 0.0
    return dc.replace(
        problem,
        q_reference=problem.q_reference + e,
        initial_configurations=[q + e for q in problem.initial_configurations],
    )


def Compare(problem, moved, options):
    """(a, b, the largest distance of a body point between the two at any
    knot, m) for PlanAttempt on both problems; NaN if either failed."""
    a, b = mut.PlanAttempt(problem, options), mut.PlanAttempt(moved, options)
    worst = np.nan
    if a.success and b.success:
        robot = problem.planning_scene.robot
        pa, pb = robot.PointPaths(a.knots), robot.PointPaths(b.knots)
        worst = max(np.max(np.linalg.norm(pa[k] - pb[k], axis=1)) for k in pa)
    return a, b, float(worst)


_ROWS = (
    list(AllRows())
    if os.environ.get("INCAPABILITY_ALL_START_ROWS") == "1"
    else CI_ROWS
)


@pytest.fixture(scope="module")
def problems():
    """Per (robot, task): the problem and Perturbed(problem)."""
    out = {}
    for robot, task in dict.fromkeys(r[:2] for r in _ROWS):
        problem = MakeAttemptProblem(LoadScenario(task, robot=robot))
        out[robot, task] = problem, Perturbed(problem)
    return out


def _Cases():
    for key in _ROWS:
        marks = [pytest.mark.slow]
        if key in UNSTABLE:
            marks.append(pytest.mark.xfail(reason=UNSTABLE[key], strict=True))
        yield pytest.param(*key, marks=marks)


def test_the_ci_rows_cover_every_robot_task_cost_and_distance():
    assert {r[:2] for r in CI_ROWS} == {r[:2] for r in AllRows()}
    assert {r[2:] for r in CI_ROWS} == {r[2:] for r in AllRows()}


@pytest.mark.parametrize("robot, task, cost, distance", list(_Cases()))
def test_a_1e_9_change_of_the_start_changes_nothing(
    robot, task, cost, distance, problems
):
    """Every Section 4 row (SECTION_4: the position constraint only):
    every body point within 1 mm at every knot, the status the same."""
    problem, moved = problems[robot, task]
    options = dc.replace(SECTION_4, cost=cost, distance=distance)
    a, b, worst = Compare(problem, moved, options)
    assert a.success == b.success, (a.status, b.status)
    assert a.status == b.status
    if not a.success:
        return
    assert worst <= 1e-3, (worst, a.objective, b.objective)
