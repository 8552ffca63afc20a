"""The attempt does not depend on rounding: the same attempt from any
equal start (issue 25). ξ_T = ξ_0 is a stationary point of d_proj, and a
1e-16 change of its gradient once turned a 0.46 m elbow motion into a
`weak` attempt; stage 1 now starts from several steps that break that
symmetry (attempt_optimization._Starts), and every candidate ξ_0 is
rounded to a 1e-4 grid (attempt_optimization._Canonical), so that a change
of the input below the grid leaves every solve's numbers the same.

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

# The rows that moved under a 1e-9 change before the candidates were
# rounded (seeds 1–5): c_q with d_proj on lift (SNOPT info 41 on a flat
# optimum, 0.8–4.4 mm, and 454 mm for seed 5 where a stage-1 start fell
# into another basin) and c_q with d_dot on push_sideways (0.2–1.06 mm;
# once 28 mm between two local optima). Planned for several seeds. Both
# still move for larger changes (1e-5 and 1e-4: see _Canonical).
ONCE_UNSTABLE = (
    ("pr2_like", "lift", "q", "proj"),
    ("pr2_like", "push_sideways", "q", "dot"),
)
SEEDS = (1, 2, 3)

# The rows CI plans (about 15 s of plans on a quiet machine; the full 90
# took 3–4 min here at a load average of 3–7): each robot and task once,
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


def Moved(problem, a, b) -> float:
    """The largest distance of a body point between attempts a and b at
    any knot, m; NaN if either failed."""
    if not (a.success and b.success):
        return np.nan
    robot = problem.planning_scene.robot
    pa, pb = robot.PointPaths(a.knots), robot.PointPaths(b.knots)
    return float(max(np.max(np.linalg.norm(pa[k] - pb[k], axis=1)) for k in pa))


def Compare(problem, moved, options):
    """(a, b, Moved(problem, a, b)) for PlanAttempt on both problems."""
    a, b = mut.PlanAttempt(problem, options), mut.PlanAttempt(moved, options)
    return a, b, Moved(problem, a, b)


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


def test_the_ci_rows_cover_every_robot_task_cost_and_distance():
    assert {r[:2] for r in CI_ROWS} == {r[:2] for r in AllRows()}
    assert {r[2:] for r in CI_ROWS} == {r[2:] for r in AllRows()}


def _AssertStable(a, b, worst):
    assert a.success == b.success, (a.status, b.status)
    assert a.status == b.status
    if not a.success:
        return
    assert worst <= 1e-3, (worst, a.objective, b.objective)


@pytest.mark.slow
@pytest.mark.parametrize("robot, task, cost, distance", _ROWS)
def test_a_1e_9_change_of_the_start_changes_nothing(
    robot, task, cost, distance, problems
):
    """Every Section 4 row (SECTION_4: the position constraint only):
    every body point within 1 mm at every knot, the status the same."""
    problem, moved = problems[robot, task]
    options = dc.replace(SECTION_4, cost=cost, distance=distance)
    _AssertStable(*Compare(problem, moved, options))


@pytest.fixture(scope="module")
def once_unstable():
    """Per row of ONCE_UNSTABLE: its problem, options and plan."""
    out = {}
    for robot, task, cost, distance in ONCE_UNSTABLE:
        problem = MakeAttemptProblem(LoadScenario(task, robot=robot))
        options = dc.replace(SECTION_4, cost=cost, distance=distance)
        out[robot, task, cost, distance] = (
            problem,
            options,
            mut.PlanAttempt(problem, options),
        )
    return out


@pytest.mark.slow
@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("row", ONCE_UNSTABLE, ids="-".join)
def test_the_rows_that_moved_stay_for_several_perturbations(
    row, seed, once_unstable
):
    """Not only the seed of the other test: the two rows that moved before
    the candidates were rounded stay within 1 mm for each of SEEDS."""
    problem, options, a = once_unstable[row]
    b = mut.PlanAttempt(Perturbed(problem, seed=seed), options)
    _AssertStable(a, b, Moved(problem, a, b))
