"""The attempt does not depend on rounding: the same attempt from any
equal start (issue 25). ξ_T = ξ_0 is a stationary point of d_proj, and a
1e-16 change of its gradient once turned a 0.46 m elbow motion into a
`weak` attempt; stage 1 now starts from several steps that break that
symmetry (attempt_optimization._Starts)."""

import dataclasses as dc

import numpy as np
import pytest

import incapability.systems.attempt_optimization as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.diagrams.studies.comparison import SECTION_4
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.similarity import DISTANCES

# Measured (1e-9 rad, seed 1): of the 90 rows this one still ends at
# another optimum (59 mm; objective -1.074 / -1.037, the second an
# accepted SNOPT info 41): c_q with d_dot rewards every joint's motion
# along q_d − ξ_0 linearly, so the optimum lies on bounds (the wrist roll's
# ±π about ξ_0 among them), where the trajectory has several. Strict: a
# fix makes it fail.
_UNSTABLE = {
    ("pr2_like", "lift", "q", "dot"): "c_q with d_dot: several optima",
}


@pytest.fixture(scope="module")
def problems():
    """Per (robot, task): the problem and the same problem with q_reference
    and the supplied ξ_0 moved by 1e-9 rad (or m) in the free positions."""
    out = {}
    for robot in BuiltinRobotNames():
        for task in BuiltinTaskNames():
            problem = MakeAttemptProblem(LoadScenario(task, robot=robot))
            rng = np.random.default_rng(1)
            e = 1e-9 * rng.standard_normal(len(problem.q_reference))
            free = problem.planning_scene.robot.FreeMask(base=problem.base_free)
            e[~free] = 0.0
            moved = dc.replace(
                problem,
                q_reference=problem.q_reference + e,
                initial_configurations=[
                    q + e for q in problem.initial_configurations
                ],
            )
            out[robot, task] = problem, moved
    return out


def _Cases():
    for robot in BuiltinRobotNames():
        for task in BuiltinTaskNames():
            for cost in mut.COSTS:
                for distance in DISTANCES:
                    key = (robot, task, cost, distance)
                    marks = (
                        [pytest.mark.xfail(reason=_UNSTABLE[key], strict=True)]
                        if key in _UNSTABLE
                        else []
                    )
                    yield pytest.param(*key, marks=[pytest.mark.slow, *marks])


@pytest.mark.parametrize("robot, task, cost, distance", list(_Cases()))
def test_a_1e_9_change_of_the_start_changes_nothing(
    robot, task, cost, distance, problems
):
    """Every Section 4 row (SECTION_4: the position constraint only):
    every body point within 1 mm at every knot, the status the same."""
    problem, moved = problems[robot, task]
    options = dc.replace(SECTION_4, cost=cost, distance=distance)
    a, b = mut.PlanAttempt(problem, options), mut.PlanAttempt(moved, options)
    assert a.success == b.success, (a.status, b.status)
    assert a.status == b.status
    if not a.success:
        return
    robot_model = problem.planning_scene.robot
    pa, pb = robot_model.PointPaths(a.knots), robot_model.PointPaths(b.knots)
    worst = max(np.max(np.linalg.norm(pa[k] - pb[k], axis=1)) for k in pa)
    assert worst <= 1e-3, (worst, a.objective, b.objective)
