"""The computational observer of goals."""

import numpy as np
import pytest

import incapability.diagrams.studies.goal_observer as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.attempt_optimization import PlanAttempt


@pytest.mark.parametrize("task", list(mut.CANDIDATES))
def test_no_motion_is_uniform(task):
    dut = mut.InferGoal([np.zeros(3)] * 4, mut.CANDIDATES[task])
    np.testing.assert_allclose(dut.probabilities, 0.25)
    # Nothing is ranked first: all tie at the worst rank.
    np.testing.assert_array_equal(dut.ranks, 4)


def test_a_motion_along_a_direction_gets_its_candidate():
    candidates = mut.CANDIDATES["lift"]
    for motion, statement in (
        ([0, 0, 0.1], "lift the cup"),
        ([0.1, 0, 0], "push the cup"),
        ([-0.1, 0, 0], "pull the cup"),
        ([0, -0.1, 0], "knock over the cup"),
    ):
        dut = mut.InferGoal([np.array(motion, float)], candidates)
        assert dut.top() == statement
        assert dut.probabilities.max() > 0.8


def test_scores_by_hand():
    # Motion of 2.5 cm straight up: visibility 0.5, cos 1 with "lift".
    lift = mut.Candidate("lift", [np.array([0, 0, 1.0])])
    assert mut.Score([0, 0, 0.025], lift) == pytest.approx(0.5)
    # Orthogonal: 0; opposite: −visibility; no directions: 0.
    assert mut.Score([0.1, 0, 0], lift) == pytest.approx(0.0)
    assert mut.Score([0, 0, -0.1], lift) == pytest.approx(-1.0)
    assert mut.Score([0, 0, 0.1], mut.Candidate("sense")) == 0.0
    # P ∝ exp(β s): two candidates with scores 1 and 0.
    dut = mut.InferGoal(
        [np.array([0, 0, 0.1])], [lift, mut.Candidate("sense")], beta=2.0
    )
    np.testing.assert_allclose(
        dut.probabilities, [np.e**2 / (np.e**2 + 1), 1 / (np.e**2 + 1)]
    )
    np.testing.assert_array_equal(dut.ranks, [1, 2])


@pytest.mark.parametrize("task", BuiltinTaskNames())
def test_the_optimized_attempt_expresses_the_correct_goal(task):
    result = PlanAttempt(MakeAttemptProblem(LoadScenario(task)))
    dut = mut.InferGoal(result.displacements, mut.CANDIDATES[task])
    # The correct goal is listed first.
    assert dut.ranks[0] == 1, (dut.statements, dut.probabilities)
    assert dut.probabilities[0] > 0.5
