"""Meshcat recordings, opened in a real headless Chromium."""

import re

import numpy as np
import pytest
from browser import Screenshot

import incapability.diagrams.outputs.recording as mut
from incapability.models.scenario import LoadScenario

# The PR2 blue of the joints in models/pr2_like.sdf (0.16, 0.32, 0.72).
BLUE = np.array([0.16, 0.32, 0.72])


@pytest.fixture(scope="module")
def recording(tmp_path_factory):
    out = tmp_path_factory.mktemp("recording")
    meshcat = mut.MakeMeshcat()
    (log,) = mut.RecordReaction(LoadScenario("lift"), meshcat)
    html = out / "lift.html"
    html.write_text(meshcat.StaticHtml())
    return html, log


def test_recording_is_self_contained_and_small(recording):
    html, log = recording
    text = html.read_text()
    assert not re.search(r"<script[^>]+src=", text)
    size_mb = html.stat().st_size / 1e6
    # 20 MB for a 20 s scenario, at most.
    assert size_mb < 20 * log["sim_time"] / 20.0
    assert log["sim_time"] > 5


def _BluePixels(image):
    distance = np.linalg.norm(image - BLUE, axis=-1)
    return distance < 0.12


def test_recording_renders_and_plays_in_a_browser(recording, tmp_path):
    html, _ = recording
    early = Screenshot(html, tmp_path / "early.png", virtual_time_ms=1500)
    late = Screenshot(html, tmp_path / "late.png", virtual_time_ms=6000)
    for image in (early, late):
        # Not blank: a scene with contrast.
        assert image.std() > 0.05
        # The robot's blue joints are in the middle of the default view.
        h, w = image.shape[:2]
        centre = _BluePixels(image[h // 6 : 5 * h // 6, w // 6 : 5 * w // 6])
        assert centre.sum() > 400
    # The animation plays: the robot moved between the two times (about
    # 700 blue pixels change in this view; a still image changes none).
    assert np.abs(early - late).mean() > 0.001
    assert (_BluePixels(early) != _BluePixels(late)).sum() > 200
