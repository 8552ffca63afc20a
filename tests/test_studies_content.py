"""What the study asks (diagrams/studies/content.py): the paper's Table 1
statements per task, in the order the analysis reads them."""

import pytest

import incapability.diagrams.studies.content as mut
from incapability.diagrams.studies.analysis import KeywordCode
from incapability.diagrams.studies.goal_observer import CANDIDATES
from incapability.models import InputError
from incapability.models.scenario import BuiltinTaskNames

TASKS = BuiltinTaskNames()


def test_every_built_in_task_has_its_questions():
    assert set(mut.TRUE_CAUSES) == set(TASKS) == set(mut.TABLE_1_GOALS)
    assert set(mut.GOAL_KEYWORDS) == set(mut.CAUSE_KEYWORDS) == set(TASKS)


@pytest.mark.parametrize("task", TASKS)
def test_the_correct_statements_come_first(task):
    q = mut.Questions(task=task)
    goal = CANDIDATES[task][0].statement
    # Four goals (Table 1: the correct one and three others), five causes.
    assert len(q.goals) == 4 and len(set(q.goals)) == 4
    assert q.goals[0] == f"The robot was trying to {goal}."
    assert q.goals[1:] == list(mut.TABLE_1_GOALS[task])
    assert len(q.causes) == 5 and len(set(q.causes)) == 5
    assert q.causes[0].lower() == mut.TRUE_CAUSES[task] + "."
    assert q.causes[0][0].isupper()
    assert q.causes[1] == f"The robot was not strong enough to {goal}."


@pytest.mark.parametrize("task", TASKS)
def test_perception_items_are_filled_in(task):
    q = mut.Questions(task=task)
    assert [k for k, _ in q.perception] == [k for k, _ in mut.PERCEPTION_ITEMS]
    for _, text in q.perception:
        assert "{" not in text and "}" not in text
    items = dict(q.perception)
    assert mut.TRUE_CAUSES[task] in items["cause_clear"]
    assert CANDIDATES[task][0].statement in items["goal_easy"]


@pytest.mark.parametrize("task", TASKS)
def test_the_correct_statements_hold_their_own_keywords(task):
    """The keywords that code an open answer as correct (the analysis's
    KeywordCode) accept the correct statements themselves."""
    q = mut.Questions(task=task)
    assert KeywordCode(q.goals[0], mut.GOAL_KEYWORDS[task])
    assert KeywordCode(q.causes[0], mut.CAUSE_KEYWORDS[task])


@pytest.mark.parametrize(
    "task",
    [
        pytest.param(
            t,
            marks=pytest.mark.xfail(
                strict=True,
                reason="Table 1's 'prevent someone from opening the door on "
                "the other side' holds 'open' and 'door', so written as an "
                "open answer it is coded as the correct goal",
            ),
        )
        if t == "pull_down"
        else t
        for t in TASKS
    ],
)
def test_the_incorrect_goals_are_not_coded_correct(task):
    q = mut.Questions(task=task)
    for other in q.goals[1:]:
        assert not KeywordCode(other, mut.GOAL_KEYWORDS[task]), other


def test_attention_checks_instruct_a_point_of_the_scale():
    for statement, point in mut.ATTENTION_CHECKS.values():
        assert 1 <= point <= len(mut.LIKERT_LABELS)
        assert f'"{mut.LIKERT_LABELS[point - 1]}"'.lower() in statement.lower()


def test_an_unknown_task_lists_the_known_ones():
    with pytest.raises(InputError, match="unknown task 'fly'.*lift"):
        mut.Questions(task="fly")
