import pytest
from scipy import stats
from study_answers import FIXTURE, Analyzed, Rows, WriteRows

import incapability.diagrams.studies.analysis as mut
from incapability.diagrams.studies.questionnaire import CSV_COLUMNS
from incapability.diagrams.studies.results import WriteResults
from incapability.models import InputError


@pytest.fixture
def results(tmp_path):
    return Analyzed(tmp_path, mut)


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
    tests = {c.measure: c for c in results.comparisons if "ANOVA" not in c.test}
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
    expected = stats.wilcoxon([x - y for x, y in pairs])
    assert tests["perception:goal_easy"].p_value == pytest.approx(
        expected.pvalue
    )


def test_bootstrap_is_seeded():
    v = [0.1, 0.7, 1.3, 2.9, 4.4, 6.1, 8.3]
    one = mut.BootstrapCi(v, seed=4, n_resamples=300)
    assert one == mut.BootstrapCi(v, seed=4, n_resamples=300)
    assert one != mut.BootstrapCi(v, seed=5, n_resamples=300)


def test_bad_files_name_file_and_line(tmp_path):
    rows = Rows()
    path = WriteRows(
        tmp_path / "x.csv", rows, [c for c in CSV_COLUMNS if c != "value"]
    )
    with pytest.raises(InputError, match=r"x\.csv:1: missing columns value"):
        mut.AnalyzeResponses(path)
    rows[3]["value"] = "seven"
    path = WriteRows(tmp_path / "y.csv", rows)
    with pytest.raises(InputError, match=r"y\.csv:5: column 'value'"):
        mut.AnalyzeResponses(path)
    rows[3]["value"] = 1
    rows[4]["value"] = 7
    path = WriteRows(tmp_path / "z.csv", rows)
    with pytest.raises(InputError, match=r"z\.csv:6: .*outside \[1, 5\]"):
        mut.AnalyzeResponses(path)
    # Not UTF-8: the shared reader names the file and the line.
    text = WriteRows(tmp_path / "u.csv", rows[:3]).read_bytes()
    (tmp_path / "u.csv").write_bytes(text + b"p,0,lift,\xff\xfe\n")
    with pytest.raises(InputError, match=r"u\.csv: line 5: .* not UTF-8"):
        mut.AnalyzeResponses(tmp_path / "u.csv")


def test_anova_equals_hand_computation(results):
    """One task: the between-subjects ANOVA is the one-way ANOVA, and the
    repeated-measures ANOVA of two robots is the paired t test squared."""
    tests = {(c.measure, c.test): c for c in results.comparisons}
    a, b = FIXTURE["attempt"], FIXTURE["repeated_failure"]
    anova = tests["goal_rank", "ANOVA"]
    expected = stats.f_oneway([r[0] for r in a], [r[0] for r in b])
    assert anova.statistic == pytest.approx(expected.statistic)
    assert anova.p_value == pytest.approx(expected.pvalue)
    assert anova.df == (1, 6)
    f = expected.statistic
    assert anova.effect == pytest.approx(f / (f + 6))
    assert anova.effect_low <= anova.effect <= anova.effect_high
    mine = [r[3] for r in a] + [r[4] for r in b]
    theirs = [r[4] for r in a] + [r[3] for r in b]
    t = stats.ttest_rel(mine, theirs)
    rm = tests["perception:goal_easy", "repeated-measures ANOVA"]
    assert rm.statistic == pytest.approx(t.statistic**2)
    assert rm.p_value == pytest.approx(t.pvalue)
    mwu = tests["goal_rank", "Mann-Whitney U"]
    u = stats.mannwhitneyu([r[0] for r in a], [r[0] for r in b]).statistic
    assert mwu.effect == pytest.approx(2 * u / 16 - 1)


def _Swapped(rows):
    """The same answers with the other condition's participants first."""
    return [r for r in rows if r["condition"] == "repeated_failure"] + [
        r for r in rows if r["condition"] == "attempt"
    ]


def _Cells(line):
    return [c.strip() for c in line.strip().strip("|").split("|")]


def test_same_table_and_figure_whichever_condition_comes_first(tmp_path):
    rows = Rows()
    for name, order in (("one", rows), ("two", _Swapped(rows))):
        (tmp_path / name).mkdir()
        WriteRows(tmp_path / name / "a.csv", order)
    outs = []
    for name in ("one", "two"):
        r = mut.AnalyzeResponses(tmp_path / name, seed=1, n_resamples=200)
        assert r.conditions == ["attempt", "repeated_failure"]
        outs.append(WriteResults(r, tmp_path / f"out_{name}"))
    for kind in ("markdown", "csv", "png"):
        assert outs[0][kind].read_bytes() == outs[1][kind].read_bytes(), kind
    md = outs[0]["markdown"].read_text()
    head = next(
        line for line in md.splitlines() if line.startswith("| measure")
    )
    assert _Cells(head)[1:5] == [
        "attempt",
        "paper (attempt)",
        "repeated_failure",
        "paper (repeated failure)",
    ]
    top1 = next(line for line in md.splitlines() if "ranked first" in line)
    cells = _Cells(top1)
    assert cells[1].startswith("75 %") and cells[2] == "95 %"
    assert cells[3].startswith("25 %") and cells[4].startswith("60 %")


def test_names_of_the_paper_conditions():
    assert mut.PaperValue("goal_rank", "expressive") == 1.05
    assert mut.PaperValue("goal_rank", "repeated-failure") == 1.65
    assert mut.PaperValue("goal_rank", "other") is None
    assert mut.CanonicalOrder(["repeated-failure", "zzz", "expressive"]) == [
        "expressive",
        "repeated-failure",
        "zzz",
    ]


def test_exclusions_are_applied_and_counted(tmp_path):
    rows = Rows()
    first = rows[0]["pid"]
    # One participant fails the attention check, another did not watch.
    rows.append(
        rows[0]
        | dict(question="attention", item="cause", item_index=2, value=4)
    )
    unwatched = next(r["pid"] for r in rows if r["pid"] != first)
    rows = [
        r
        for r in rows
        if not (r["pid"] == unwatched and r["question"] == "video_ended")
    ]
    WriteRows(tmp_path / "a.csv", rows)
    r = mut.AnalyzeResponses(tmp_path, n_resamples=100)
    assert r.num_participants == 6
    assert list(r.excluded.values()) == [1, 1]
    md = WriteResults(r, tmp_path / "out")["markdown"].read_text()
    assert "1 participants who failed an attention check" in md


def test_small_samples_are_warned_about(results):
    assert len(results.warnings) == 2
    assert "need" in results.warnings[0]


def test_keyword_coding_and_kappa(tmp_path):
    assert mut.KeywordCode("It tried lifting the cup", [("lift",), ("cup",)])
    assert not mut.KeywordCode("It pushed the cup", [("lift",), ("cup",)])
    assert mut.KeywordCode("to pick up a Cup", [("lift", "pick up"), ("cup",)])
    assert mut.CohensKappa([1, 0, 1, 0], [1, 0, 1, 0]) == 1.0
    # p_o = 3/4, p_e = 1/2: kappa = 1/2.
    assert mut.CohensKappa([1, 1, 0, 0], [1, 0, 0, 0]) == pytest.approx(0.5)
    rows = Rows()
    for row in rows:
        if row["question"] == "goal_text":
            row["value"] = (
                "lift the cup" if row["condition"] == "attempt" else "push"
            )
    WriteRows(tmp_path / "a.csv", rows)
    codes = tmp_path.parent / f"{tmp_path.name}_codes.csv"
    pids = sorted({r["pid"] for r in rows})
    codes.write_text(
        "pid,task,question,code\n"
        + "".join(f"{p},lift,goal_text,{int(p[0] == 'a')}\n" for p in pids)
    )
    r = mut.AnalyzeResponses(tmp_path, n_resamples=100, second_coder=codes)
    assert r.estimates["goal_text"]["attempt"].mean == 1.0
    assert r.estimates["goal_text"]["repeated_failure"].mean == 0.0
    assert r.kappa["goal_text"] == (1.0, 8)
