import csv

import pytest
from scipy import stats

import incapability.diagrams.studies.analysis as mut
from incapability.diagrams.studies.questionnaire import CSV_COLUMNS
from incapability.diagrams.studies.results import WriteResults
from incapability.models import InputError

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


def test_estimates_by_hand(results):
    e = results.estimates
    assert e["goal_top1"]["attempt"].mean == pytest.approx(3 / 4)
    assert e["goal_top1"]["repeated_failure"].mean == pytest.approx(1 / 4)
    assert e["goal_rank"]["attempt"].mean == pytest.approx(5 / 4)
    assert e["goal_rank"]["repeated_failure"].mean == pytest.approx(8 / 4)
    assert e["cause_rank"]["attempt"].mean == pytest.approx(7 / 4)
    assert e["cause_rank"]["repeated_failure"].mean == pytest.approx(12 / 4)
    assert e["goal_rating"]["attempt"].mean == pytest.approx(17 / 4)
    # Every participant rated both robots: 8 ratings each.
    p = results.perception["goal_easy"]
    assert p["attempt"].n == 8
    assert p["attempt"].mean == pytest.approx(
        (5 + 4 + 5 + 4 + 4 + 5 + 4 + 5) / 8
    )
    assert p["repeated_failure"].mean == pytest.approx(
        (2 + 2 + 3 + 4 + 2 + 1 + 3 + 2) / 8
    )
    assert results.num_participants == 8 and results.num_blocks == 8


def test_intervals_bracket_the_estimates(results):
    for by_condition in list(results.estimates.values()) + list(
        results.perception.values()
    ):
        for e in by_condition.values():
            if e.n:
                assert e.low <= e.mean <= e.high


def test_p_values_equal_scipy(results):
    tests = {c.measure: c for c in results.comparisons}
    a, b = FIXTURE["attempt"], FIXTURE["repeated_failure"]
    expected = stats.mannwhitneyu(
        [r[0] for r in a], [r[0] for r in b], alternative="two-sided"
    )
    assert tests["goal_rank"].p_value == pytest.approx(expected.pvalue)
    assert tests["goal_rank"].test == "Mann-Whitney U"
    expected = stats.mannwhitneyu(
        [r[1] for r in a], [r[1] for r in b], alternative="two-sided"
    )
    assert tests["cause_rank"].p_value == pytest.approx(expected.pvalue)
    expected = stats.fisher_exact([[3, 1], [1, 3]])
    assert tests["goal_top1"].p_value == pytest.approx(expected.pvalue)
    # Pairs (attempt robot, repeated-failure robot) of each participant.
    pairs = [(r[3], r[4]) for r in a] + [(r[4], r[3]) for r in b]
    expected = stats.wilcoxon([x for x, _ in pairs], [y for _, y in pairs])
    assert tests["perception:goal_easy"].p_value == pytest.approx(
        expected.pvalue
    )


def test_bootstrap_is_seeded():
    v = [0.1, 0.7, 1.3, 2.9, 4.4, 6.1, 8.3]
    one = mut.BootstrapCi(v, seed=4, n_resamples=300)
    assert one == mut.BootstrapCi(v, seed=4, n_resamples=300)
    assert one != mut.BootstrapCi(v, seed=5, n_resamples=300)


def test_bad_files_name_file_and_line(tmp_path):
    rows = _Rows()
    path = _Write(
        tmp_path / "x.csv", rows, [c for c in CSV_COLUMNS if c != "value"]
    )
    with pytest.raises(InputError, match=r"x\.csv:1: missing columns value"):
        mut.AnalyzeResponses(path)
    rows[2]["value"] = "seven"
    path = _Write(tmp_path / "y.csv", rows)
    with pytest.raises(InputError, match=r"y\.csv:4: column 'value'"):
        mut.AnalyzeResponses(path)
    rows[2]["value"] = 1
    rows[3]["value"] = 7
    path = _Write(tmp_path / "z.csv", rows)
    with pytest.raises(InputError, match=r"z\.csv:5: .*outside \[1, 5\]"):
        mut.AnalyzeResponses(path)


def test_write_results(results, tmp_path):
    paths = WriteResults(results, tmp_path / "out")
    md = paths["markdown"].read_text()
    for paper in ("95 %", "60 %", "1.05", "1.65", "1.98", "3.02"):
        assert paper in md
    assert "75 % [" in md and "Fisher exact" in md
    assert paths["png"].read_bytes()[:4] == b"\x89PNG"
    assert "goal_rank,attempt,1.25" in paths["csv"].read_text()
