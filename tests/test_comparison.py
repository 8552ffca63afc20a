"""The paper's Section 4 contrasts, as far as this model reproduces them.

README ("Reproducing Section 4") lists the contrasts this model does not
reproduce and why; these tests assert the ones it does.
"""

import numpy as np
import pytest

import incapability.diagrams.studies.comparison as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import LoadScenario


@pytest.fixture(scope="module")
def comparison():
    """The rows of lift and push, and the messages of ``progress``."""
    problems = {
        t: MakeAttemptProblem(LoadScenario(t)) for t in ("lift", "push")
    }
    messages = []
    rows, _ = mut.RunComparison(problems, progress=messages.append)
    return rows, messages


@pytest.fixture(scope="module")
def rows(comparison):
    return {(r.task, r.cost, r.distance): r for r in comparison[0]}


def test_progress_names_each_plan_in_order(comparison):
    rows, messages = comparison
    cells = mut.ComparisonCells({"lift": None, "push": None})
    assert len(cells) == 2 * 3 * 3
    assert messages == [f"{t} {c} {d}" for t, c, d in cells]
    assert [(r.task, r.cost, r.distance) for r in rows] == cells


def test_every_combination_was_planned(rows):
    assert len(rows) == 2 * 3 * 3
    # c_ee and c_b solve with every distance on both tasks.
    for task in ("lift", "push"):
        for cost in ("ee", "b"):
            for distance in ("proj", "dot", "l2"):
                assert rows[task, cost, distance].success


def test_c_ee_with_d_proj_is_aligned_on_both_tasks(rows):
    for task in ("lift", "push"):
        assert rows[task, "ee", "proj"].mean_alignment >= 0.9


def test_d_dot_trades_direction_for_magnitude_on_push(rows):
    # The paper: d_dot over-exaggerates. On push it moves the body more and
    # less along x_d − x_f than d_proj.
    proj, dot = rows["push", "ee", "proj"], rows["push", "ee", "dot"]
    assert dot.magnitude["base"] > proj.magnitude["base"]
    assert dot.mean_alignment < proj.mean_alignment - 0.1


def test_c_b_swings_sideways_on_push_more_than_c_ee(rows):
    sideways = {
        cost: abs(rows["push", cost, "proj"].motion["base"][1])
        for cost in ("ee", "b")
    }
    assert sideways["b"] > sideways["ee"]


def test_c_q_moves_the_elbow_down_on_lift(rows):
    # The paper: c_q on lift moves the elbow down instead of up. Here it
    # does with d_proj; with d_l2 it does not raise it either.
    assert rows["lift", "ee", "proj"].motion["elbow"][2] > 0.05
    assert rows["lift", "q", "proj"].motion["elbow"][2] < -0.05
    assert rows["lift", "q", "l2"].motion["elbow"][2] < 0.01


def test_tables(rows):
    table = list(rows.values())
    csv = mut.RowsToCsv(table)
    assert csv.splitlines()[0].startswith("task,cost,distance,lam,alpha")
    assert len(csv.splitlines()) == len(table) + 1
    md = mut.RowsToMarkdown(table)
    assert md.count("\n") == len(table) + 2
    assert np.isfinite(rows["push", "ee", "proj"].objective)
