import numpy as np
import pytest

import incapability.diagrams.outputs.video as mut
from incapability.models import InputError
from incapability.models.scenario import LoadScenario

av = pytest.importorskip("av", reason="PyAV is needed (pip install av)")

SIZE = (320, 180)
FPS = 15.0


@pytest.fixture(scope="module")
def scenario():
    return LoadScenario("lift")


@pytest.fixture(scope="module")
def renderer(scenario):
    return mut.SceneRenderer(scenario=scenario)


def _Log(renderer, *, joint_move, duration=2.0, object_lift=None):
    """A short synthetic log: the robot moves from its default positions by
    ``joint_move`` (rad or m per position)."""
    t = np.linspace(0.0, duration, 41)
    q0 = renderer.default_robot_positions
    q = q0 + np.outer(t / duration, joint_move)
    log = dict(
        task="lift",
        times=list(t),
        positions=q.tolist(),
        phases=[
            dict(name="approach", start=0.0, end=duration / 2),
            dict(name="attempt_1", start=duration / 2, end=duration),
        ],
        x_f=[0.65, -0.2, 0.76],
        x_d=[0.65, -0.2, 0.96],
    )
    if object_lift is not None:
        z = 0.76 + object_lift * t / duration
        log["object_poses"] = [[1, 0, 0, 0, 0.65, -0.2, zk] for zk in z]
    return log


def _Decode(path):
    with av.open(str(path)) as c:
        stream = c.streams.video[0]
        frames = [f.to_ndarray(format="rgb24") for f in c.decode(video=0)]
        return stream, frames


def _ArmMove(renderer):
    move = np.zeros(renderer.num_robot_positions)
    move[4:8] = [0.6, -0.5, 0.4, 0.8]  # shoulder pan/lift, roll, elbow
    return move


def test_mp4_decodes_with_the_frames_asked(renderer, scenario, tmp_path):
    log = _Log(renderer, joint_move=_ArmMove(renderer))
    out = mut.RenderRunVideo(
        log=log,
        scenario=scenario,
        out=tmp_path / "a.mp4",
        fps=FPS,
        size=SIZE,
        renderer=renderer,
    )
    stream, frames = _Decode(out)
    assert stream.codec_context.name == "h264"
    assert stream.codec_context.format.name == "yuv420p"
    assert abs(len(frames) - 2.0 * FPS) <= 1
    assert frames[0].shape == (SIZE[1], SIZE[0], 3)
    for f in (frames[0], frames[-1]):
        assert f.std() > 20  # not blank
    # The robot visibly moves between the first and the last frame.
    diff = np.abs(frames[0].astype(int) - frames[-1].astype(int)).max(axis=2)
    assert (diff > 40).mean() > 0.01
    assert not list(tmp_path.glob(".a*"))  # no temporary file left


def test_different_runs_differ_and_side_by_side(renderer, scenario, tmp_path):
    still = _Log(renderer, joint_move=np.zeros(renderer.num_robot_positions))
    moving = _Log(renderer, joint_move=_ArmMove(renderer))
    a = mut.RenderRunVideo(
        log=still,
        scenario=scenario,
        out=tmp_path / "still.mp4",
        fps=FPS,
        size=SIZE,
        caption=False,
        markers=False,
        renderer=renderer,
    )
    b = mut.RenderRunVideo(
        log=moving,
        scenario=scenario,
        out=tmp_path / "moving.mp4",
        fps=FPS,
        size=SIZE,
        caption=False,
        markers=False,
        renderer=renderer,
    )
    fa, fb = _Decode(a)[1], _Decode(b)[1]
    assert np.abs(fa[-1].astype(int) - fb[-1].astype(int)).mean() > 1.0
    # Still robot: first and last frames equal up to compression.
    assert np.abs(fa[0].astype(int) - fa[-1].astype(int)).mean() < 1.0
    sbs = mut.RenderRunVideo(
        log=moving,
        baseline_log=_Log(
            renderer, joint_move=0 * _ArmMove(renderer), duration=1.0
        ),
        scenario=scenario,
        out=tmp_path / "both.gif",
        fps=FPS,
        size=SIZE,
        renderer=renderer,
    )
    _, frames = _Decode(sbs)
    assert abs(len(frames) - 2.0 * FPS) <= 1
    assert frames[0].shape == (SIZE[1], SIZE[0], 3)


def test_object_poses_move_the_object(renderer, scenario):
    log = _Log(renderer, joint_move=np.zeros(renderer.num_robot_positions))
    lifted = _Log(
        renderer,
        joint_move=np.zeros(renderer.num_robot_positions),
        object_lift=0.3,
    )
    kw = dict(
        scenario=scenario, fps=2.0, size=SIZE, caption=False, renderer=renderer
    )
    plain = list(mut.RunVideoFrames(log=log, markers=False, **kw))
    moved = list(mut.RunVideoFrames(log=lifted, markers=False, **kw))
    assert np.array_equal(plain[0], moved[0])
    assert np.abs(plain[-1].astype(int) - moved[-1].astype(int)).max() > 40


def test_markers_and_caption_are_drawn(renderer, scenario):
    log = _Log(renderer, joint_move=np.zeros(renderer.num_robot_positions))
    kw = dict(log=log, scenario=scenario, fps=1.0, size=SIZE, renderer=renderer)
    bare = next(mut.RunVideoFrames(caption=False, markers=False, **kw))
    marked = next(mut.RunVideoFrames(caption=False, markers=True, **kw))
    captioned = next(mut.RunVideoFrames(caption=True, markers=False, **kw))
    red = (marked[..., 0] > 200) & (marked[..., 1] < 60) & (marked[..., 2] < 60)
    assert red.sum() > 5 and not np.array_equal(bare, marked)
    assert not np.array_equal(bare[:30, :120], captioned[:30, :120])


def test_projection_of_the_target_is_the_image_centre():
    info = mut.CameraInfo(320, 180, mut.FOV_Y)
    X_WC = mut.LookAt([1.0, -2.0, 1.0], [0.5, 0.0, 0.8])
    u, v = mut.Project(info, X_WC, [0.5, 0.0, 0.8])
    assert (u, v) == pytest.approx((info.center_x(), info.center_y()))
    # World up is image up (v decreases).
    assert mut.Project(info, X_WC, [0.5, 0.0, 1.0])[1] < v


def test_bad_sizes(renderer, scenario, tmp_path):
    log = _Log(renderer, joint_move=np.zeros(renderer.num_robot_positions))
    with pytest.raises(InputError, match="even"):
        mut.RenderRunVideo(
            log=log, scenario=scenario, out=tmp_path / "x.mp4", size=(321, 180)
        )
    with pytest.raises(InputError, match=".mp4 or .gif"):
        mut.RenderRunVideo(
            log=log,
            scenario=scenario,
            out=tmp_path / "x.avi",
            size=SIZE,
            renderer=renderer,
        )


def test_mp4_plays_in_chromium(renderer, scenario, tmp_path):
    from study_browser import LaunchOrSkip

    log = _Log(renderer, joint_move=_ArmMove(renderer), duration=1.0)
    mut.RenderRunVideo(
        log=log,
        scenario=scenario,
        out=tmp_path / "v.mp4",
        fps=FPS,
        size=SIZE,
        renderer=renderer,
    )
    (tmp_path / "p.html").write_text('<video id="v" src="v.mp4" muted></video>')
    with LaunchOrSkip() as browser:
        page = browser.new_page()
        page.goto((tmp_path / "p.html").as_uri())
        page.wait_for_function(
            "document.getElementById('v').readyState >= 2", timeout=15000
        )
        w, h = page.evaluate(
            "[document.getElementById('v').videoWidth,"
            " document.getElementById('v').videoHeight]"
        )
    assert (w, h) == SIZE
