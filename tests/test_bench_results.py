"""The bench's result table and the observer's candidates (no physics)."""

import numpy as np
import pytest

from incapability.diagrams.bench.jobs import ObserverCandidates
from incapability.diagrams.bench.report import Rates
from incapability.diagrams.bench.results import (
    COLUMNS,
    ColumnsMarkdown,
    LoadResultsCsv,
    RowsToCsv,
)
from incapability.diagrams.studies.goal_observer import CANDIDATES, InferGoal
from incapability.models import InputError


def _Row(**cells):
    row = dict.fromkeys(COLUMNS)
    row.update(
        task_id="t",
        family="f",
        direction="up",
        variant="plan",
        status="ok",
        reason="",
        plan_status="",
        plan_json="",
        log_json="",
        command="",
    )
    row.update(cells)
    return row


def test_csv_round_trip(tmp_path):
    rows = [
        _Row(task_id="b", plan_success=True, mean_cos=0.5, observer_top1=True),
        _Row(task_id="a", variant="incapable", detected=False, latency_s=None),
    ]
    path = tmp_path / "results.csv"
    path.write_text(RowsToCsv(rows))
    back = LoadResultsCsv(path)
    assert [r["task_id"] for r in back] == ["a", "b"]
    assert back[1] == rows[0] and back[0] == rows[1]
    assert ColumnsMarkdown().count("\n") == len(COLUMNS) + 2


def test_corrupt_cells_name_the_line_and_column(tmp_path):
    path = tmp_path / "results.csv"
    path.write_text(RowsToCsv([_Row(mean_cos=0.1)]).replace("0.1", "zero"))
    with pytest.raises(InputError, match="line 2: column 'mean_cos'"):
        LoadResultsCsv(path)
    path.write_text(RowsToCsv([_Row(variant="lunch")]))
    with pytest.raises(InputError, match="column 'variant'"):
        LoadResultsCsv(path)


def test_rates_count_failed_jobs_against_them():
    rows = [
        _Row(task_id="a", plan_success=True, observer_top1=True),
        _Row(task_id="b", status="crashed", reason="boom"),
        _Row(
            task_id="c", variant="incapable", detected=True, hand_drift_m=0.01
        ),
    ]
    rates = {r.name: r for r in Rates(rows)}
    assert (
        rates["plan success (of reachable)"].k,
        rates["plan success (of reachable)"].n,
    ) == (1, 2)
    assert rates["hand drift ≤ 5 mm"].k == 0
    assert rates["incapable detected"].Text().startswith("1/1 = 100.0 %")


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
