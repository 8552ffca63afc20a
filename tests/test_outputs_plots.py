"""Figures of a run, simulated or read back from its log."""

import itertools
import json

import matplotlib.image
import numpy as np
import pytest
from reaction_runs import DEFAULT_RUNS

import incapability.diagrams.outputs.plots as mut
from incapability.diagrams.outputs.reaction_log import (
    LoadLog,
    LoadReactionRun,
    ReactionRunToJson,
)
from incapability.diagrams.outputs.vocabulary import Rgb, ShortPhaseText
from incapability.diagrams.reaction import ReactionOptions
from incapability.models.scenario import LoadScenario

# pull_down's default run, which test_reaction.py reads too.
pytestmark = pytest.mark.xdist_group(DEFAULT_RUNS)


@pytest.fixture(scope="module")
def run(reaction_runs):
    return reaction_runs.Run(
        LoadScenario("pull_down"), options=ReactionOptions()
    )


@pytest.fixture(scope="module")
def log(run):
    return ReactionRunToJson(run)


def _Image(png: bytes, path):
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    path.write_bytes(png)
    return matplotlib.image.imread(str(path))[..., :3]


def test_timeline(run, tmp_path):
    image = _Image(mut.TimelinePng(run), tmp_path / "timeline.png")
    assert image.shape[0] > 400 and image.std() > 0.05
    # Not blank: many distinct colours (shaded phases, curves, text).
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 20


def test_timeline_labels_do_not_overprint_and_are_explained(run):
    import matplotlib.pyplot as plt

    fig = mut.TimelineFigure(run)
    try:
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        names = {ShortPhaseText(p.name, baseline=False) for p in run.phases}
        labels = [t for t in fig.axes[0].texts if t.get_text() in names]
        assert len(labels) == len(run.phases)
        boxes = [t.get_window_extent(renderer) for t in labels]
        for a, b in itertools.combinations(boxes, 2):
            assert not a.overlaps(b)
        legend = [t.get_text() for t in fig.texts]
        assert any("stuck" in t and "try k" in t for t in legend)
    finally:
        plt.close(fig)


def test_body_paths(run, tmp_path):
    image = _Image(mut.BodyPathsPng(run), tmp_path / "paths.png")
    assert image.std() > 0.05
    # The elbow's path is in the recordings' magenta, not x_f's colour.
    elbow = np.linalg.norm(image - Rgb("elbow"), axis=-1) < 0.1
    assert elbow.sum() > 50
    assert np.linalg.norm(np.subtract(Rgb("elbow"), Rgb("x_f"))) > 0.5


def test_load_log_names_what_is_missing(tmp_path):
    path = tmp_path / "plan.json"
    path.write_text(json.dumps({"schema_version": 2, "task": "lift"}))
    with pytest.raises(ValueError, match="not a simulate log.*variant"):
        LoadLog(path)
    path.write_text(json.dumps({"schema_version": 7}))
    with pytest.raises(ValueError, match="schema_version 7.*1, 2"):
        LoadLog(path)


def test_load_log_reads_both_versions(log, tmp_path):
    assert LoadLog(_Write(tmp_path / "v2.json", log))["schema_version"] == 2
    # A version 1 log (written before the run became one Diagram) has no
    # robot description and is of the PR2-like robot.
    v1 = {k: v for k, v in log.items() if not k.startswith("robot")}
    v1["schema_version"] = 1
    loaded = LoadReactionRun(_Write(tmp_path / "v1.json", v1))
    assert loaded.robot.name == "pr2_like"
    assert mut.BodyPaths(loaded, loaded.positions[:2])["elbow"].shape == (
        2,
        3,
    )


def test_load_log_names_a_malformed_key(log, tmp_path):
    bad = dict(log, times=log["times"][:-1])
    with pytest.raises(ValueError, match="'object_positions' has"):
        LoadLog(_Write(tmp_path / "bad.json", bad))
    bad = dict(log, phases=[{"name": 3}])
    with pytest.raises(ValueError, match="'phases' is malformed"):
        LoadLog(_Write(tmp_path / "bad.json", bad))


def _Write(path, log):
    path.write_text(json.dumps(log))
    return path
