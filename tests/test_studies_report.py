"""`incapability report --quick` (diagrams/studies/report.py) through the
command line's ``main``: every section, the observer's rows and the
figures.

The report simulates through the session's reaction runs: its code runs
whole, and the runs it shares with test_reaction.py and the study's
stimuli (the default runs of lift and push, and their baselines) are not
simulated again; so its section 4 real-time factors are not measured
here (benchmarks/simulate_speed.py measures them)."""

import re

import pytest
from reaction_runs import DEFAULT_RUNS

import incapability.diagrams.studies.report as mut
from incapability.diagrams.cli.main import main

pytestmark = pytest.mark.xdist_group(DEFAULT_RUNS)


@pytest.mark.slow
def test_report_quick(tmp_path, monkeypatch, reaction_runs, capsys):
    monkeypatch.setattr(mut, "RunReaction", reaction_runs.Run)
    assert main(["report", "--out", str(tmp_path), "--quick"]) == 0, (
        capsys.readouterr().err
    )
    report = (tmp_path / "REPORT.md").read_text()
    for heading in ("## 1.", "## 2.", "## 3.", "## 4."):
        assert heading in report
    # The observer's own overall rows, with a rate and a mean rank each.
    for condition in ("attempt", "baseline"):
        assert re.search(
            rf"\| {condition} \| \d+% \| 95%|\| {condition} \| \d+% \| 60%",
            report,
        ), condition
    for png in ("compare_lift.png", "timeline_lift.png", "paths_lift.png"):
        assert (tmp_path / png).read_bytes().startswith(b"\x89PNG")
