"""The study's results files: the Markdown beside the paper's numbers, the
CSV and the PNG."""

import pytest
from study_answers import Analyzed

import incapability.diagrams.studies.analysis as mut
from incapability.diagrams.studies.results import WriteResults


@pytest.fixture
def results(tmp_path):
    return Analyzed(tmp_path, mut)


def test_write_results(results, tmp_path):
    paths = WriteResults(results, tmp_path / "out")
    md = paths["markdown"].read_text()
    for paper in ("95 %", "60 %", "1.05", "1.65", "1.98", "3.02"):
        assert paper in md
    assert "75 % [" in md and "Fisher exact" in md
    assert paths["png"].read_bytes()[:4] == b"\x89PNG"
    assert "goal_rank,attempt,1.25" in paths["csv"].read_text()
