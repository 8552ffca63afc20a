"""Meshcat recordings: the overlay, the camera, the captions, and each
visual aid checked by pixels and DOM in a real headless Chromium."""

import itertools
import logging
import re

import numpy as np
import pytest
from browser import CaptionBoxes, RecordingPage, WatchAutoplay, XdPixels
from network import NonLoopbackAddress

import incapability.diagrams.outputs.recording as mut
from incapability.diagrams.cli import main as cli
from incapability.diagrams.outputs import vocabulary
from incapability.diagrams.outputs.camera import (
    RobotPoints,
)
from incapability.diagrams.outputs.timeline import (
    MIN_READ,
)
from incapability.diagrams.reaction import ReactionOptions
from incapability.diagrams.reaction_run import RunReaction
from incapability.models.scenario import LoadScenario
from incapability.systems.task_sequencing import SequencerOptions

# Two repetitions keep each recording to a few seconds of simulation.
REPETITIONS = 2
# The PR2 blue of the joints in models/pr2_like.sdf (0.16, 0.32, 0.72).
BLUE = np.array([0.16, 0.32, 0.72])


# --- Pure parts ---------------------------------------------------------


def test_meshcat_is_quiet_on_loopback_unless_live(caplog):
    with caplog.at_level(logging.INFO, logger="drake"):
        quiet = mut.MakeMeshcat()
    assert "Meshcat listening" not in caplog.text
    assert quiet.web_url().startswith("http://127.0.0.1:")
    with caplog.at_level(logging.INFO, logger="drake"):
        mut.MakeMeshcat(live=True)
    assert "Meshcat listening" in caplog.text


# --- Recordings in a browser -------------------------------------------


def _Options(repetitions=REPETITIONS):
    return ReactionOptions(sequencer=SequencerOptions(repetitions=repetitions))


@pytest.fixture(scope="module", params=["lift", "push"])
def recording(request, tmp_path_factory):
    task = request.param
    scenario = LoadScenario(task)
    meshcat = mut.MakeMeshcat()
    run = RunReaction(scenario, options=_Options())
    dut = mut.RecordReaction(scenario, [run], meshcat)
    html = tmp_path_factory.mktemp("recording") / f"{task}.html"
    html.write_text(dut.Html(meshcat))
    return task, html, dut


@pytest.fixture(scope="module")
def side_by_side(tmp_path_factory):
    """lift, one repetition, the attempt and the baseline."""
    scenario = LoadScenario("lift")
    options = _Options(1)
    runs = [
        RunReaction(scenario, options=options),
        RunReaction(scenario, options=options, baseline="repeated-failure"),
    ]
    meshcat = mut.MakeMeshcat()
    dut = mut.RecordReaction(scenario, runs, meshcat)
    html = tmp_path_factory.mktemp("recording") / "lift_vs_baseline.html"
    html.write_text(dut.Html(meshcat))
    return html, dut


def _Phase(recording, name, run=0):
    """(start, end) of the phase ``name`` in playback time."""
    (phase,) = [p for p in recording.runs[run].phases if p.name == name]
    return tuple(
        float(recording.timeline.Play(t)) for t in (phase.start, phase.end)
    )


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
    _, html, dut = recording
    run = dut.runs[0]
    text = html.read_text()
    assert not re.search(r"<script[^>]+src=", text)
    size_mb = html.stat().st_size / 1e6
    # 20 MB for a 20 s scenario, at most.
    assert size_mb < 20 * run.sim_time / 20.0


def test_every_aid_is_seen_at_its_time(recording, tmp_path):
    task, html, dut = recording
    scenario = LoadScenario(task)
    attempt = _Phase(dut, "attempt_1")
    rewind = _Phase(dut, "rewind_2")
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
        assert page.Caption(0) == f"attempt 1 of {REPETITIONS}: trying"
        page.Seek(0.5 * sum(rewind))
        assert page.Caption(0) == f"attempt 2 of {REPETITIONS}: rewinding"
    # The x_d marker is seen where x_d is, also in push where it is inside
    # the shelf: a 3 cm sphere at ~1.3 m is ~500 pixels in this view.
    assert XdPixels(during, uv) > 250
    # The ghost at ξ_0 shows where the robot has left it, and only during
    # the reaction.
    assert GhostPixels(before) < 50
    assert GhostPixels(during) > 500
    # The animation plays: the robot's blue joints moved.
    assert abs(BluePixels(before) - BluePixels(during)) > 200


def test_side_by_side_panes_see_each_robot_alike_and_large(
    side_by_side, tmp_path
):
    html, dut = side_by_side
    scenario = LoadScenario("lift")
    attempt = _Phase(dut, "attempt_1")
    with RecordingPage(html) as page:
        assert "expressive attempt" in page.Text()
        assert "repeated failure" in page.Text()
        # Reaching: both runs move alike, so the two panes show the same
        # picture (the same camera relative to each robot).
        page.Seek(1.0)
        image = page.Frame(tmp_path / "side_by_side_reach.png")
        (u0, v0), (u1, v1) = (page.Project(p) for p in RobotPoints())
        page.Seek(0.5 * sum(attempt))
        assert page.Caption(0) == "attempt 1 of 1: trying"
        t = dut.timeline.Run(0.5 * sum(attempt))
        (phase,) = [p for p in dut.runs[1].phases if p.start <= t < p.end]
        assert page.Caption(1) == vocabulary.PhaseText(
            phase.name, scenario, repetitions=1, baseline=True
        )
        during = page.Frame(tmp_path / "side_by_side.png")
    h, w = image.shape[:2]
    left, right = image[:, : w // 2], image[:, w - w // 2 :]
    # The scene, not the overlay's text boxes.
    rows = slice(110, h - 120)
    assert np.mean(np.abs(left[rows] - right[rows])) < 0.02
    assert BluePixels(left) > 200 and BluePixels(right) > 200
    # Large: the robot (floor to head) is more than half the view's height.
    assert abs(v1 - v0) > 0.5 * h
    # During the attempt the panes differ: the robots do different things.
    assert np.mean(
        np.abs(during[rows, : w // 2] - during[rows, w - w // 2 :])
    ) > (np.mean(np.abs(left[rows] - right[rows])))


def test_simulate_compare_baseline_runs_both_then_records(tmp_path, capsys):
    """`incapability simulate lift --record … --compare-baseline`, with one
    repetition: what it prints, and a recording of both runs on one
    timeline."""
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
    text = html.read_text()
    assert "expressive attempt" in text and "repeated failure" in text
    assert '"views": [{' in text


def _Boxes_overlap(a, b):
    return not (
        a[0] + a[2] <= b[0]
        or b[0] + b[2] <= a[0]
        or a[1] + a[3] <= b[1]
        or b[1] + b[3] <= a[1]
    )


def test_side_by_side_captions_fit_and_do_not_overlap(side_by_side):
    """The longest captions ("stuck: …", "gives up: …") at 1024×768,
    1280×720 and 1920×1080: inside the viewport, apart (DOM boxes)."""
    html, dut = side_by_side
    times = [0.5 * sum(_Phase(dut, "plan")), dut.timeline.duration - 0.5]
    sizes = [(1024, 768), (1280, 720), (1920, 1080)]
    boxes = CaptionBoxes(html, times=times, sizes=sizes)
    for (w, h), frames in boxes.items():
        for captions in frames:
            assert len(captions) == 2
            texts = [c[4] for c in captions]
            assert any(t.startswith(("stuck", "gives up")) for t in texts)
            for x, y, bw, bh, text in captions:
                assert text and bw > 0 and bh > 0
                assert 0 <= x and x + bw <= w, (w, h, text)
                assert 0 <= y and y + bh <= h, (w, h, text)
            assert not _Boxes_overlap(captions[0], captions[1]), (w, h)
            # Each caption stays under its own robot's pane.
            assert captions[0][0] + captions[0][2] <= w / 2 + 1
            assert captions[1][0] >= w / 2 - 1


# --- Autoplay: what a person sees, two full loops, no seeking ----------

# One recording frame, s: a caption or an aid may change up to one frame
# apart from the phase it belongs to.
FRAME = 1.0 / mut.RECORDING_FPS


def _Inside(windows, t, tolerance=0.0):
    return any(s - tolerance <= t < e + tolerance for s, e in windows)


def _PlayWindows(dut, run, kinds):
    return [
        _Phase(dut, p.name, run)
        for p in dut.runs[run].phases
        if p.name.startswith(kinds)
    ]


def _Expected(dut, run, scenario, t):
    """The caption of the phase that run ``run`` is in at playback time t
    (the robot shows run time Timeline.Run(t))."""
    log = dut.runs[run]
    r = float(dut.timeline.Run(t))
    phases = log.phases
    current = phases[-1]
    for p in phases:
        if p.start <= r < p.end:
            current = p
            break
    return vocabulary.PhaseText(
        current.name,
        scenario,
        repetitions=sum(p.name.startswith("attempt") for p in phases),
        baseline=bool(log.baseline),
    )


# Cyan pixels (every second pixel of every second row of a canvas at half
# resolution: 1/16 of the view's pixels) of a ghost that is seen.
GHOST_SEEN = 20


def _GhostWindows(dut):
    """The last three quarters of each attempt, in playback time."""
    return [(s + 0.25 * (e - s), e) for s, e in _PlayWindows(dut, 0, "attempt")]


def _EverySampled(dut):
    """Whether samples fall in every window the ghost is checked in."""

    def Enough(samples):
        return all(
            any(s <= x["t"] < e for x in samples) for s, e in _GhostWindows(dut)
        )

    return Enough


def _CheckAutoplay(dut, watched, scenario, runs):
    duration = dut.timeline.duration
    # One clock: every clip that moves has the recording's length.
    clips = [c for c in watched["clips"] if c > 0]
    assert clips and max(clips) - min(clips) < 1e-6, clips
    assert clips[0] == pytest.approx(duration, abs=FRAME)
    samples = [s for s in watched["samples"] if s["overlay_t"] is not None]
    assert all(s["playing"] for s in samples)
    wraps = sum(b["t"] < a["t"] for a, b in itertools.pairwise(samples))
    assert wraps >= 2
    gap = max(
        (b["t"] - a["t"]) % duration for a, b in itertools.pairwise(samples)
    )
    for s in samples:
        t = s["overlay_t"]
        for run in range(runs):
            expected = {
                _Expected(dut, run, scenario, (t + d) % duration)
                for d in (-FRAME, 0.0, FRAME)
            }
            assert s["captions"][run] in expected, (t, s["captions"], run)
        attempts = _PlayWindows(dut, 0, "attempt")
        reacting = _PlayWindows(dut, 0, ("attempt", "rewind"))
        t = s["t"]
        if not _Inside(attempts, t, FRAME) or _Inside(attempts, t, -FRAME):
            # Arrows only during the attempts; the ghost during the
            # attempts and rewinds.
            assert s["arrows"][0] == _Inside(attempts, t), t
        if not _Inside(reacting, t, FRAME) or _Inside(reacting, t, -FRAME):
            assert s["ghost"][0] == _Inside(reacting, t), t
        if t < _Phase(dut, "approach")[1] - FRAME:
            assert s["cyan"][0] < GHOST_SEEN
    # The ghost is seen in every attempt: once the robot has left ξ_0 (the
    # last three quarters of it), in every sample, and each attempt was
    # sampled there.
    for window in _GhostWindows(dut):
        later = [s for s in samples if window[0] <= s["t"] < window[1]]
        assert later, (window, gap)
        assert all(s["cyan"][0] > GHOST_SEEN for s in later), [
            s["cyan"] for s in later
        ]
    # Every caption a viewer must read stays up at least MIN_READ: in the
    # recording's data, and as watched (less the sampling's resolution).
    for run in range(runs):
        for c in dut.overlay.tracks[run].captions:
            if c.text.startswith(("trying", "stuck", "gives up")):
                assert c.end - c.start >= MIN_READ - 1e-9, c
                seen = [
                    s["overlay_t"]
                    for s in samples
                    if s["captions"][run] == c.text
                ]
                assert seen, c
                # Seen from its start to its end (as far as frames drawn
                # a gap apart can tell).
                assert max(seen) - min(seen) >= MIN_READ - 2 * gap - FRAME
        # Which attempt is played ("attempt 2 of 3") stays up for the
        # attempt and its rewind, long enough to read.
        cycles = {}
        for c in dut.overlay.tracks[run].captions:
            if c.text.startswith(("attempt", "repeat")):
                times = cycles.setdefault(c.text.split(":")[0], [])
                times += [c.start, c.end]
        assert cycles
        for prefix, times in cycles.items():
            assert max(times) - min(times) >= MIN_READ, prefix
    return len(samples), gap


@pytest.mark.slow
def test_autoplay_two_loops_keeps_every_aid_on_one_clock(recording):
    task, html, dut = recording
    if task != "lift":
        pytest.skip("autoplay is watched on lift only (40 s of browser)")
    watched = WatchAutoplay(html, enough=_EverySampled(dut))
    n, gap = _CheckAutoplay(dut, watched, LoadScenario(task), runs=1)
    logging.getLogger(__name__).info("%d samples, largest gap %.3f s", n, gap)


@pytest.mark.slow
def test_autoplay_two_loops_side_by_side_on_one_clock(side_by_side):
    html, dut = side_by_side
    watched = WatchAutoplay(html, enough=_EverySampled(dut))
    _CheckAutoplay(dut, watched, LoadScenario("lift"), runs=2)
    samples = watched["samples"]
    # The baseline makes no expressive attempt: no arrows in its pane; its
    # ghost (where each of its tries starts) is shown only while it moves.
    assert all(s["arrows"][1] is None for s in samples)
    reacting = _PlayWindows(dut, 1, ("attempt", "rewind"))
    for s in samples:
        t = s["t"]
        if not _Inside(reacting, t, FRAME) or _Inside(reacting, t, -FRAME):
            assert s["ghost"][1] == _Inside(reacting, t), t


def test_page_says_how_to_pause_seek_and_slow_down(recording):
    _, html, dut = recording
    text = html.read_text()
    for word in ("pauses", "seek", "slow down", "timeScale"):
        assert word in text
    assert dut.overlay.controls and dut.overlay.slow


def test_meshcat_is_not_reachable_from_the_network():
    """Bound to 127.0.0.1: the port answers on loopback and refuses a
    connection to the machine's network address."""
    import socket
    from urllib.parse import urlparse

    address = NonLoopbackAddress()
    if address is None:
        pytest.skip("this machine has no non-loopback IPv4 address")
    meshcat = mut.MakeMeshcat()  # kept: the server lives with the object
    port = urlparse(meshcat.web_url()).port
    socket.create_connection(("127.0.0.1", port), timeout=2).close()
    with pytest.raises(OSError):
        socket.create_connection((address, port), timeout=2).close()
