"""An open-hand push presses less than a grasp and hardly turns the hand,
so that the fingertips do not rock and slide on the face
(diagrams/reaction.py, AttemptPressDistance and AttemptOptionsFor)."""

import dataclasses as dc

import pytest

import incapability.diagrams.reaction as mut
from incapability.diagrams.reaction_run import RunReaction
from incapability.models.scenario import LoadScenario


@pytest.mark.parametrize("task", ["push", "push_sideways"])
def test_an_open_hand_push_presses_the_push_distance(task):
    options = mut.ReactionOptions()
    assert mut.AttemptPressDistance(LoadScenario(task), options) == 0.005
    # Never deeper than the press a grasp gets.
    shallow = dc.replace(options, press_distance=0.002)
    assert mut.AttemptPressDistance(LoadScenario(task), shallow) == 0.002


@pytest.mark.parametrize("task", ["lift", "pull", "pull_down"])
def test_a_grasp_presses_the_full_distance(task):
    options = mut.ReactionOptions()
    assert mut.AttemptPressDistance(LoadScenario(task), options) == 0.015


@pytest.mark.parametrize(
    "task, tolerance",
    [("push", 0.01), ("push_sideways", 0.01), ("lift", 0.1), ("pull", 0.1)],
)
def test_only_a_push_holds_the_hand_turn_tighter(task, tolerance):
    options = mut.ReactionOptions(
        random_seed=7, push_orientation_tolerance=0.01
    )
    attempt = mut.AttemptOptionsFor(LoadScenario(task), options)
    assert attempt.orientation_tolerance == tolerance
    assert attempt.random_seed == 7


@pytest.mark.slow
def test_the_built_in_push_keeps_the_hand_at_x_f():
    """Issue 20's target for pushes: drift ≤ 5 mm during the attempts
    (7.5 mm with a grasp's 15 mm press; 3.2 mm measured with 5 mm)."""
    run = RunReaction(LoadScenario("push"))
    assert [p.name for p in run.phases][-2:] == ["rewind_3", "hold"]
    assert run.max_ee_drift_attempt() <= 0.005
    assert run.max_object_displacement() < 0.005
