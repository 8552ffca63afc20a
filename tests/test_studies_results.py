"""The study's results files: the Markdown beside the paper's numbers, the
CSV and the PNG."""

import csv

import pytest

import incapability.diagrams.studies.analysis as mut
from incapability.diagrams.studies.questionnaire import CSV_COLUMNS
from incapability.diagrams.studies.results import WriteResults

# Per condition, per participant: (rank of the correct goal, rank of the
# true cause, rating of the correct goal, perception item 0 of the
# participant's own robot, of the other robot).
FIXTURE = {
    "attempt": [
        (1, 1, 5, 5, 2),
        (1, 2, 4, 4, 2),
        (1, 1, 5, 5, 3),
        (2, 3, 3, 4, 4),
    ],
    "repeated_failure": [
        (1, 3, 3, 2, 4),
        (2, 4, 2, 1, 5),
        (3, 2, 4, 3, 4),
        (2, 3, 3, 2, 5),
    ],
}


OTHER = {"attempt": "repeated_failure", "repeated_failure": "attempt"}


def _Rows():
    rows = []
    for condition, people in FIXTURE.items():
        for k, (goal, cause, rating, mine, theirs) in enumerate(people):
            pid = f"{condition[0]}{k}"
            base = dict(
                pid=pid,
                block=0,
                task="lift",
                condition=condition,
                rated_condition=condition,
                item="",
                shown_position=1,
                t_shown="2026-01-01T00:00:00Z",
                t_answered="2026-01-01T00:01:00Z",
            )
            rows.append(
                base | dict(question="video_ended", item_index="", value=1)
            )
            rows.append(
                base | dict(question="goal_rank", item_index=0, value=goal)
            )
            rows.append(
                base | dict(question="goal_rank", item_index=1, value=5 - goal)
            )
            rows.append(
                base | dict(question="cause_rank", item_index=0, value=cause)
            )
            rows.append(
                base | dict(question="goal_rating", item_index=0, value=rating)
            )
            rows.append(
                base
                | dict(question="goal_text", item_index="", value='a "b", c')
            )
            rows.append(
                base | dict(question="perception", item_index=0, value=mine)
            )
            rows.append(
                base
                | dict(
                    question="perception",
                    item_index=0,
                    value=theirs,
                    rated_condition=OTHER[condition],
                )
            )
    return rows


def _Write(path, rows, columns=CSV_COLUMNS):
    with open(path, "w", newline="", encoding="utf-8") as f:
        w = csv.DictWriter(f, fieldnames=list(columns), extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    return path


@pytest.fixture
def results(tmp_path):
    rows = _Rows()
    _Write(tmp_path / "a.csv", rows[: len(rows) // 2])
    _Write(tmp_path / "b.csv", rows[len(rows) // 2 :])
    return mut.AnalyzeResponses(
        tmp_path, conditions=["attempt", "repeated_failure"], seed=1
    )


def test_write_results(results, tmp_path):
    paths = WriteResults(results, tmp_path / "out")
    md = paths["markdown"].read_text()
    for paper in ("95 %", "60 %", "1.05", "1.65", "1.98", "3.02"):
        assert paper in md
    assert "75 % [" in md and "Fisher exact" in md
    assert paths["png"].read_bytes()[:4] == b"\x89PNG"
    assert "goal_rank,attempt,1.25" in paths["csv"].read_text()
