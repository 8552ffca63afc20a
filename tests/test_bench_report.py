"""The benchmark report: the Wilson interval and the rates."""

import math

import pytest
from bench_rows import Row

from incapability.diagrams.bench.report import Rates, WhatRanMarkdown, Wilson


def test_wilson_interval_by_hand():
    # k = 0: the upper bound is z² / (n + z²).
    z = 1.959964
    lo, hi = Wilson(0, 10)
    assert lo == 0.0
    assert hi == pytest.approx(z * z / (10 + z * z))
    # k = n/2: symmetric about 1/2.
    lo, hi = Wilson(50, 100)
    assert 0.5 - lo == pytest.approx(hi - 0.5)
    half = z * math.sqrt(0.25 / 100 + z * z / 40000) / (1 + z * z / 100)
    assert hi - 0.5 == pytest.approx(half)
    assert all(math.isnan(v) for v in Wilson(0, 0))


def test_rates_count_failed_jobs_against_them():
    rows = [
        Row(task_id="a", plan_success=True, observer_top1=True),
        Row(task_id="b", status="crashed", reason="boom"),
        Row(task_id="c", variant="incapable", detected=True, hand_drift_m=0.01),
    ]
    rates = {r.name: r for r in Rates(rows)}
    assert (
        rates["plan success (of reachable)"].k,
        rates["plan success (of reachable)"].n,
    ) == (1, 2)
    assert rates["hand drift ≤ 5 mm"].k == 0
    assert rates["incapable detected"].Text().startswith("1/1 = 100.0 %")


def test_what_ran_counts_rows_per_variant_and_family():
    """A run of some variants or families says so beside its rates."""
    rows = [
        Row(task_id="a", family="cup_lift", variant="plan"),
        Row(task_id="b", family="table_box", variant="plan"),
        Row(task_id="b", family="table_box", variant="incapable"),
        Row(task_id="a", family="cup_lift", variant="capable"),
        Row(task_id="b", family="table_box", variant="capable"),
    ]
    text = WhatRanMarkdown(rows)
    assert "- plan: 2 (cup_lift 1, table_box 1)" in text
    assert "- incapable: 1 (cup_lift 0, table_box 1)" in text
    assert "- capable: 2 (cup_lift 1, table_box 1)" in text
