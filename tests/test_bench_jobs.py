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
