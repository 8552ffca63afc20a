"""Meshcat recordings: the overlay, the camera, the captions, and each
visual aid checked by pixels and DOM in a real headless Chromium."""

import argparse
import logging
import re

import numpy as np
import pytest
from browser import RecordingPage, XdPixels

import incapability.diagrams.outputs.recording as mut
from incapability.diagrams.cli import exits
from incapability.diagrams.cli import main as cli
from incapability.diagrams.outputs.camera import (
    MESHCAT_FOV_Y,
    CameraView,
    FramedCameraPose,
    ParseCameraView,
    RightOf,
    RobotPoints,
    ViewDirection,
)
from incapability.diagrams.outputs.overlay import (
    Caption,
    InjectOverlay,
    Overlay,
    Track,
)
from incapability.diagrams.reaction import ReactionOptions
from incapability.models.scenario import LoadScenario
from incapability.systems.task_sequencing import SequencerOptions

# Two repetitions keep each recording to a few seconds of simulation.
REPETITIONS = 2
# The PR2 blue of the joints in models/pr2_like.sdf (0.16, 0.32, 0.72).
BLUE = np.array([0.16, 0.32, 0.72])


# --- Pure parts ---------------------------------------------------------


def test_overlay_is_injected_before_the_body_ends_and_escaped():
    page = "<html><body><p>scene</p></body></html>"
    overlay = Overlay(
        title="lift & carry",
        tracks=[Track(captions=[Caption(1.0, 2.0, "a </script> b")])],
    )
    dut = InjectOverlay(page, overlay)
    assert dut.startswith("<html><body><p>scene</p>")
    assert dut.endswith("</body></html>")
    assert "<b>lift &amp; carry</b>" in dut
    assert 'id="incapability-caption-0"' in dut
    # The caption's text is data, and cannot end the script early.
    assert "a <\\/script> b" in dut and "a </script> b" not in dut
    # Nothing is loaded from the network.
    assert not re.search(r"<script[^>]+src=|https?://", dut)
    with pytest.raises(ValueError, match="</body>"):
        InjectOverlay("<html></html>", overlay)


def test_camera_views_parse_and_bad_ones_are_usage_errors():
    assert ParseCameraView("side") == CameraView(name="side")
    view = ParseCameraView("2,1,1.5:0.6,0,0.8")
    assert view.eye == (2.0, 1.0, 1.5) and view.target == (0.6, 0.0, 0.8)
    for bad in ("sideways", "1,2:3,4,5", "1,2,3", "a,b,c:1,2,3", "1,1,1:1,1,1"):
        with pytest.raises(argparse.ArgumentTypeError):
            ParseCameraView(bad)
    parser = cli.MakeParser()
    with pytest.raises(SystemExit) as exit_:
        parser.parse_args(["show", "lift", "--html", "x", "--camera", "up"])
    assert exit_.value.code == exits.EXIT_USAGE


def test_capsys_names_the_camera_option(capsys):
    with pytest.raises(SystemExit):
        cli.MakeParser().parse_args(
            ["simulate", "lift", "--record", "x.html", "--camera", "0,0"]
        )
    assert "--camera" in capsys.readouterr().err


def test_framed_camera_sees_every_point():
    scenario = LoadScenario("push")
    points = np.array([[0.1, -0.3, 1.0], [0.3, -0.25, 0.9]])
    eye, target = FramedCameraPose(scenario, points=points)
    forward = (target - eye) / np.linalg.norm(target - eye)
    np.testing.assert_allclose(-forward, ViewDirection(scenario, CameraView()))
    half_fov = np.radians(MESHCAT_FOV_Y) / 2
    for p in [scenario.x_f, scenario.x_d, *points]:
        v = np.asarray(p) - eye
        # Inside the vertical field of view (the horizontal one is wider).
        up = np.cross(RightOf(-forward), forward)
        angle = np.arctan2(abs(v @ up), v @ forward)
        assert v @ forward > 0 and angle < half_fov
    # The baseline's offset is across the view: at the same depth.
    assert abs(RightOf(-forward) @ forward) < 1e-12


def test_phase_captions_say_what_is_played():
    scenario = LoadScenario("push")
    names = ["approach", "task", "plan", "attempt_1", "rewind_1", "hold"]
    log = {
        "phases": [
            {"name": n, "start": float(i), "end": i + 1.0}
            for i, n in enumerate(names)
        ],
        "baseline": None,
    }
    texts = [c.text for c in mut.PhaseCaptions(log, scenario)]
    assert texts == [
        "reaching for the shelf",
        "trying to push the shelf 0.2 m forward",
        "stuck: the shelf will not move (it is bolted to the floor)",
        "attempt 1 of 1",
        "rewind 1 of 1",
        "gives up: the shelf will not move (it is bolted to the floor)",
    ]
    log["baseline"] = "repeated-failure"
    texts = [c.text for c in mut.PhaseCaptions(log, scenario)]
    assert texts[3:5] == ["tries again 1 of 1", "backs off 1 of 1"]


def test_meshcat_is_quiet_on_loopback_unless_live(caplog):
    with caplog.at_level(logging.INFO, logger="drake"):
        quiet = mut.MakeMeshcat()
    assert "Meshcat listening" not in caplog.text
    assert quiet.web_url().startswith("http://127.0.0.1:")
    with caplog.at_level(logging.INFO, logger="drake"):
        mut.MakeMeshcat(live=True)
    assert "Meshcat listening" in caplog.text


# --- Recordings in a browser -------------------------------------------


def _Options():
    return ReactionOptions(sequencer=SequencerOptions(repetitions=REPETITIONS))


@pytest.fixture(scope="module", params=["lift", "push"])
def recording(request, tmp_path_factory):
    task = request.param
    meshcat = mut.MakeMeshcat()
    dut = mut.RecordReaction(LoadScenario(task), meshcat, options=_Options())
    html = tmp_path_factory.mktemp("recording") / f"{task}.html"
    html.write_text(dut.Html(meshcat))
    return task, html, dut[0]


def _Phase(log, name):
    (phase,) = [p for p in log["phases"] if p["name"] == name]
    return phase["start"], phase["end"]


def _Scene(image):
    """The image without the title and the legend (which show the aids'
    colours too)."""
    return image[90:-40]


def GhostPixels(image):
    """Pixels of the ghost's translucent cyan: green and blue alike and
    above red by about half of the cyan's."""
    r, g, b = np.moveaxis(_Scene(image), -1, 0)
    return (
        (np.abs(g - b) < 0.06) & (g - r > 0.15) & (g - r < 0.6) & (b - r > 0.15)
    ).sum()


def BluePixels(image):
    return (np.linalg.norm(image - BLUE, axis=-1) < 0.12).sum()


def test_recording_is_self_contained_and_small(recording):
    _, html, log = recording
    text = html.read_text()
    assert not re.search(r"<script[^>]+src=", text)
    size_mb = html.stat().st_size / 1e6
    # 20 MB for a 20 s scenario, at most.
    assert size_mb < 20 * log["sim_time"] / 20.0


def test_every_aid_is_seen_at_its_time(recording, tmp_path):
    task, html, log = recording
    scenario = LoadScenario(task)
    attempt = _Phase(log, "attempt_1")
    rewind = _Phase(log, "rewind_2")
    with RecordingPage(html) as page:
        assert scenario.attempt in page.Text()
        assert scenario.reason in page.Text()
        page.Seek(1.0)
        before = page.Frame()
        assert (
            page.Caption(0) == f"reaching for the {scenario.task_object.body}"
        )
        # Late in the first attempt: the body has left ξ_0.
        page.Seek(attempt[1] - 0.05)
        during = page.Frame(tmp_path / f"{task}_attempt.png")
        uv = page.Project(scenario.x_d)
        assert page.Time() == pytest.approx(attempt[1] - 0.05, abs=0.05)
        assert page.Caption(0) == f"attempt 1 of {REPETITIONS}"
        page.Seek(0.5 * sum(rewind))
        assert page.Caption(0) == f"rewind 2 of {REPETITIONS}"
    # The x_d marker is seen where x_d is, also in push where it is inside
    # the shelf: a 3 cm sphere at ~1.3 m is ~500 pixels in this view.
    assert XdPixels(during, uv) > 250
    # The ghost at ξ_0 shows where the robot has left it, and only during
    # the reaction.
    assert GhostPixels(before) < 50
    assert GhostPixels(during) > 500
    # The animation plays: the robot's blue joints moved.
    assert abs(BluePixels(before) - BluePixels(during)) > 200


def test_side_by_side_robots_are_labelled_timed_and_reported(tmp_path, capsys):
    """`incapability simulate lift --record … --compare-baseline`, with one
    repetition: what it prints and what the recording shows."""
    html = tmp_path / "lift.html"
    code = cli.main(
        [
            "simulate",
            "lift",
            "--record",
            str(html),
            "--compare-baseline",
            "--repetitions",
            "1",
        ]
    )
    assert code == 0
    printed = capsys.readouterr().out
    attempt, baseline = printed.split("beside it, the baseline:")
    assert "plan 1" in attempt and "drift" in attempt
    # The baseline's numbers, without a plan it did not play or an
    # attempt it did not make.
    assert "repeated-failure baseline" in baseline
    assert "stuck at t =" in baseline and "object moved" in baseline
    assert "plan " not in baseline.replace("phases:", "")
    assert "drift" not in baseline
    assert "Meshcat listening" not in printed
    with RecordingPage(html) as page:
        assert "expressive attempt" in page.Text()
        assert "repeated failure" in page.Text()
        page.Seek(4.3)
        assert page.Caption(0) == "attempt 1 of 1"
        assert page.Caption(1) == "backs off 1 of 1"
        image = page.Frame(tmp_path / "side_by_side.png")
        scenario = LoadScenario("lift")
        offset = mut.BASELINE_SPACING * RightOf(
            ViewDirection(scenario, CameraView())
        )
        heights = []
        for o in (np.zeros(3), offset):
            (u0, v0), (u1, v1) = (page.Project(p) for p in RobotPoints(o))
            assert 0 < u0 < 1024 and 0 < u1 < 1024
            heights.append(abs(v1 - v0))
    # The same size: the robots' heights in the view agree within 10 %,
    # and each half of the view shows one robot's blue joints.
    assert heights[0] == pytest.approx(heights[1], rel=0.1)
    w = image.shape[1]
    assert BluePixels(image[:, : w // 2]) > 200
    assert BluePixels(image[:, w // 2 :]) > 200


def _NonLoopbackAddress():
    """This machine's address on a network interface, or None."""
    import socket

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            # No packet is sent: connect() on UDP only picks the route.
            s.connect(("192.0.2.123", 9))
            address = s.getsockname()[0]
        except OSError:
            return None
    return None if address.startswith("127.") else address


def test_meshcat_is_not_reachable_from_the_network():
    """Bound to 127.0.0.1: the port answers on loopback and refuses a
    connection to the machine's network address."""
    import socket
    from urllib.parse import urlparse

    address = _NonLoopbackAddress()
    if address is None:
        pytest.skip("this machine has no non-loopback IPv4 address")
    meshcat = mut.MakeMeshcat()  # kept: the server lives with the object
    port = urlparse(meshcat.web_url()).port
    socket.create_connection(("127.0.0.1", port), timeout=2).close()
    with pytest.raises(OSError):
        socket.create_connection((address, port), timeout=2).close()
