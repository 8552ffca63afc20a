"""The study's design and sample size (diagrams/studies/design.py)
against hand computation."""

import math

import pytest
from scipy import stats

import incapability.diagrams.studies.design as mut


def test_cohens_d_of_the_papers_goal_rating():
    # d = 2 √(F / df) = 2 √(19.43 / 119) = 0.8081.
    assert mut.CohensD(19.43) == pytest.approx(0.80815, abs=1e-5)
    # F = t² with t = d √(n/2) for two groups of n = (df + 2) / 2.
    n = (mut.PAPER_DF_ERROR + 2) / 2
    t = mut.CohensD(4.0) * math.sqrt(n / 2)
    assert t**2 == pytest.approx(4.0 * n / (n - 1), rel=1e-12)


def _NormalApproximation(d, alpha=mut.ALPHA, power=mut.POWER) -> float:
    """Participants per group by the normal approximation of the two-sample
    t test, n = 2 ((z_{1-α/2} + z_power) / d)²; the t test needs about one
    more."""
    z = stats.norm.ppf(1 - alpha / 2) + stats.norm.ppf(power)
    return 2 * (z / d) ** 2


def _Power(d, n) -> float:
    """The two-sided two-sample t test's power with n per group: the
    noncentral t beyond the critical value (the far tail is negligible)."""
    dof = 2 * n - 2
    crit = stats.t.ppf(1 - mut.ALPHA / 2, dof)
    return 1 - stats.nct.cdf(crit, dof, d * math.sqrt(n / 2))


def test_power_table_is_the_t_tests_sample_size():
    rows = mut.PowerTable()
    assert [r.measure for r in rows] == list(mut.PAPER_F)
    for r in rows:
        assert r.d == pytest.approx(mut.CohensD(r.f))
        approx = _NormalApproximation(r.d)
        assert approx <= r.per_condition <= approx + 2, r
        # And it is the smallest that is enough (solve_power's n rounded up).
        assert _Power(r.d, r.per_condition) >= mut.POWER
        assert _Power(r.d, r.per_condition - 1) < mut.POWER


def test_more_power_needs_more_participants():
    assert mut.NeededPerCondition(0.9) > mut.NeededPerCondition(0.8)
    # The cause rating has the smallest F, so it needs the most.
    rows = {r.measure: r for r in mut.PowerTable()}
    assert mut.NeededPerCondition() == rows["cause_rating"].per_condition


def test_design_text_counts_cells_and_participants():
    tasks = ["lift", "push", "pull"]
    conditions = ["expressive", "repeated-failure"]
    need = mut.NeededPerCondition()
    per_cell = math.ceil(need / len(tasks))
    text = mut.DesignText(tasks=tasks, conditions=conditions)
    assert "one task per participant" in text
    assert f"ids 0 to {len(tasks) * len(conditions) - 1}" in text
    assert (
        f"{need} blocks per condition, {per_cell} per cell (task x "
        f"condition): {per_cell * 6} participants" in text
    )
    every = mut.DesignText(tasks=tasks, conditions=conditions, every_task=True)
    assert "Williams square" in every
    assert f"{math.ceil(need * 2 / 3)} participants" in every
