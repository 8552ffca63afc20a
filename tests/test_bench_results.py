"""The bench's result table and the observer's candidates (no physics)."""

import pytest
from bench_rows import Row

from incapability.diagrams.bench.results import (
    COLUMNS,
    ColumnsMarkdown,
    LoadResultsCsv,
    RowsToCsv,
)
from incapability.models import InputError


def test_csv_round_trip(tmp_path):
    rows = [
        Row(task_id="b", plan_success=True, mean_cos=0.5, observer_top1=True),
        Row(task_id="a", variant="incapable", detected=False, latency_s=None),
    ]
    path = tmp_path / "results.csv"
    path.write_text(RowsToCsv(rows))
    back = LoadResultsCsv(path)
    assert [r["task_id"] for r in back] == ["a", "b"]
    assert back[1] == rows[0] and back[0] == rows[1]
    assert ColumnsMarkdown().count("\n") == len(COLUMNS) + 2


def test_corrupt_cells_name_the_line_and_column(tmp_path):
    path = tmp_path / "results.csv"
    path.write_text(RowsToCsv([Row(mean_cos=0.1)]).replace("0.1", "zero"))
    with pytest.raises(InputError, match="line 2: column 'mean_cos'"):
        LoadResultsCsv(path)
    path.write_text(RowsToCsv([Row(variant="lunch")]))
    with pytest.raises(InputError, match="column 'variant'"):
        LoadResultsCsv(path)
