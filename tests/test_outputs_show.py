"""`incapability show`: the task's poses, framed, with x_f, x_d and the
body points named, in headless Chromium."""

import numpy as np
from browser import Greens, RecordingPage, XdPixels

import incapability.diagrams.outputs.show as mut
from incapability.diagrams.cli import main as cli
from incapability.diagrams.outputs.recording import MakeMeshcat
from incapability.models.scenario import LoadScenario


def test_show_frames_the_task_and_names_the_body_points(tmp_path, capsys):
    html = tmp_path / "lift.html"
    assert cli.main(["show", "lift", "--html", str(html)]) == 0
    assert "Meshcat listening" not in capsys.readouterr().out
    scenario = LoadScenario("lift")
    hold_s, move, hold_f, _ = mut._TIMES
    with RecordingPage(html) as page:
        page.Seek(hold_s + move + 0.5 * hold_f)
        image = page.Frame()
        text = page.Text()
        uv_f, uv_d = (page.Project(p) for p in (scenario.x_f, scenario.x_d))
        boxes = page.page.evaluate(
            "Array.from(document.querySelectorAll('.track')).map(b => { "
            "const r = b.getBoundingClientRect(); return [b.innerText, "
            "r.x, r.y, r.width, r.height]; }).filter(b => b[3] > 0)"
        )
    # x_f's name and the end-effector's (both at x_f at q_f) do not overlap.
    (x_f,) = [b[1:] for b in boxes if b[0].startswith("x_f")]
    (ee,) = [b[1:] for b in boxes if b[0] == "ee"]
    assert (
        x_f[0] + x_f[2] <= ee[0]
        or ee[0] + ee[2] <= x_f[0]
        or x_f[1] + x_f[3] <= ee[1]
        or ee[1] + ee[3] <= x_f[1]
    ), (x_f, ee)
    # x_f's yellow marker is seen, though it is inside the cup.
    h, w = image.shape[:2]
    v, u = np.mgrid[:h, :w]
    near = (u - uv_f[0]) ** 2 + (v - uv_f[1]) ** 2 < 20**2
    r, g, b = np.moveaxis(image, -1, 0)
    yellow = (r > 0.75) & (g > 0.6) & (b < 0.35) & (r - b > 0.45)
    assert (yellow & near).sum() > 50
    for name in ("ee", "shoulder", "elbow", "x_f", "x_d", "q_f"):
        assert name in text
    # x_f and x_d are in the view, x_d's marker is seen there.
    for u, v in (uv_f, uv_d):
        assert 0 < u < 1024 and 0 < v < 768
    assert XdPixels(image, uv_d) > 200
    assert Greens(image).sum() > 300


def test_show_overlay_names_each_body_point_at_both_poses():
    scenario = LoadScenario("push")
    points = {
        pose: {"ee": np.zeros(3), "elbow": np.ones(3)}
        for pose in ("q_s", "q_f")
    }
    overlay = mut.ShowOverlay(scenario, points)
    named = [
        (c.text, c.start)
        for track in overlay.tracks
        for c in track.captions
        if c.text in ("ee", "elbow")
    ]
    assert sorted(named) == sorted(
        [("ee", 0.0), ("elbow", 0.0), ("ee", 2.5), ("elbow", 2.5)]
    )
    assert scenario.reason in overlay.subtitle


def test_show_camera_option(tmp_path):
    meshcat = MakeMeshcat()
    view = (
        cli.MakeParser()
        .parse_args(["show", "lift", "--html", "x", "--camera", "top"])
        .camera
    )
    assert view.name == "top"
    overlay = mut.RecordTaskPoses(LoadScenario("lift"), meshcat, view=view)
    assert overlay.tracks
