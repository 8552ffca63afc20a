"""Figures of a simulate log."""

import json

import matplotlib.image
import numpy as np
import pytest

import incapability.diagrams.plots as mut
from incapability.diagrams.reaction import ReactionLog, SimulateReaction
from incapability.models.scenario import LoadScenario


@pytest.fixture(scope="module")
def log():
    scenario = LoadScenario("pull_down")
    return ReactionLog(scenario, *SimulateReaction(scenario))


def _Image(png: bytes, path):
    assert png.startswith(b"\x89PNG\r\n\x1a\n")
    path.write_bytes(png)
    return matplotlib.image.imread(str(path))[..., :3]


def test_timeline(log, tmp_path):
    image = _Image(mut.TimelinePng(log), tmp_path / "timeline.png")
    assert image.shape[0] > 400 and image.std() > 0.05
    # Not blank: many distinct colours (shaded phases, curves, text).
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 20


def test_body_paths(log, tmp_path):
    image = _Image(mut.BodyPathsPng(log), tmp_path / "paths.png")
    assert image.std() > 0.05
    # The elbow's path is drawn in matplotlib's red (0.84, 0.15, 0.16).
    red = np.linalg.norm(image - [0.839, 0.153, 0.157], axis=-1) < 0.1
    assert red.sum() > 50


def test_load_log_names_what_is_missing(tmp_path):
    path = tmp_path / "plan.json"
    path.write_text(json.dumps({"task": "lift", "knots": []}))
    with pytest.raises(ValueError, match="not a simulate log.*times"):
        mut.LoadLog(path)
