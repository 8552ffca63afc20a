import numpy as np
import pytest
from synthetic_run import SyntheticRun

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


def _Log(renderer, *, joint_move, duration=2.0, object_lift=None, phases=None):
    """A short synthetic run: the robot moves from its default positions by
    ``joint_move`` (rad or m per position)."""
    t = np.linspace(0.0, duration, 41)
    q0 = renderer.default_robot_positions
    q = q0 + np.outer(t / duration, joint_move)
    poses = None
    if object_lift is not None:
        z = 0.76 + object_lift * t / duration
        poses = [[1, 0, 0, 0, 0.65, -0.2, zk] for zk in z]
    return SyntheticRun(
        task="lift",
        times=t,
        positions=q,
        phases=phases
        or [
            ("approach", 0.0, duration / 2),
            ("attempt_1", duration / 2, duration),
        ],
        x_f=[0.65, -0.2, 0.76],
        x_d=[0.65, -0.2, 0.96],
        object_poses=poses,
    )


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
        run=log,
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
        run=still,
        scenario=scenario,
        out=tmp_path / "still.mp4",
        fps=FPS,
        size=SIZE,
        caption=False,
        markers=False,
        renderer=renderer,
    )
    b = mut.RenderRunVideo(
        run=moving,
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
        run=moving,
        baseline_run=_Log(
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
    plain = list(mut.RunVideoFrames(run=log, markers=False, **kw))
    moved = list(mut.RunVideoFrames(run=lifted, markers=False, **kw))
    assert np.array_equal(plain[0], moved[0])
    assert np.abs(plain[-1].astype(int) - moved[-1].astype(int)).max() > 40


def _Near(image, uv, radius):
    h, w = image.shape[:2]
    v, u = np.mgrid[:h, :w]
    return (u - uv[0]) ** 2 + (v - uv[1]) ** 2 < radius**2


def _Yellow(image):
    r, g, b = np.moveaxis(image.astype(float), -1, 0)
    return (r > 200) & (g > 160) & (b < 90)


def _Lime(image):
    r, g, b = np.moveaxis(image.astype(float), -1, 0)
    return (g > 200) & (r > 90) & (r < 190) & (b < 110)


def test_markers_are_ringed_and_stand_out_on_the_cup(renderer, scenario):
    """x_f (yellow) sits on the white-and-red cup, x_d (lime) above it;
    each is a disc in a dark ring, unlike the pixels around it."""
    log = _Log(renderer, joint_move=np.zeros(renderer.num_robot_positions))
    size = (640, 360)
    kw = dict(run=log, scenario=scenario, fps=1.0, size=size, renderer=renderer)
    bare = next(mut.RunVideoFrames(caption=False, markers=False, **kw))
    marked = next(mut.RunVideoFrames(caption=False, markers=True, **kw))
    eye, target = mut.CameraPose(scenario)
    info = mut.CameraInfo(*size, mut.FOV_Y)
    X_WC = mut.LookAt(eye, target)
    r = max(3, size[1] // 80)
    for key, Mask in (("x_f", _Yellow), ("x_d", _Lime)):
        uv = mut.Project(info, X_WC, getattr(log, key))
        disc = _Near(marked, uv, r)
        ring = _Near(marked, uv, r + 2) & ~_Near(marked, uv, r + 0.5)
        assert (Mask(marked) & disc).sum() >= 0.6 * disc.sum(), key
        # Nothing of the marker's colour there without the markers.
        assert (Mask(bare) & _Near(bare, uv, 3 * r)).sum() == 0, key
        # The ring is dark: luminance well under the disc's and the scene's.
        lum = marked.astype(float).mean(axis=-1) / 255
        around = _Near(bare, uv, 4 * r) & ~_Near(bare, uv, r + 2)
        scene_lum = bare.astype(float).mean(axis=-1)[around].mean() / 255
        # (The median: the annulus is cut from a pixel grid.)
        rim = np.median(lum[ring])
        assert rim < 0.15
        assert lum[disc].mean() - rim > 0.4
        assert scene_lum - rim > 0.2, key


def test_table_and_cup_are_lit_and_distinct(renderer, scenario):
    """Under the video's lights the wooden table is not black and its
    colour differs from the cup's."""
    size = (640, 360)
    eye, target = mut.CameraPose(scenario)
    X_WC = mut.LookAt(eye, target)
    info = mut.CameraInfo(*size, mut.FOV_Y)
    image = (
        renderer.Render(
            q=renderer.default_robot_positions,
            object_pose=None,
            size=size,
            X_WC=X_WC,
        ).astype(float)
        / 255
    )
    # On the table top (z = 0.70), clear of the cup, and on the cup.
    table = [
        mut.Project(info, X_WC, p)
        for p in ([0.95, -0.45, 0.701], [1.0, -0.2, 0.701])
    ]
    cup = mut.Project(info, X_WC, [0.65, -0.235, 0.76])

    def Mean(uv):
        return image[_Near(image, uv, 3)].mean(axis=0)

    for uv in table:
        wood = Mean(uv)
        assert wood.mean() > 0.3, wood
        # Brown: red over blue.
        assert wood[0] - wood[2] > 0.1, wood
        assert np.linalg.norm(wood - Mean(cup)) > 0.15


def _PhasesLog(renderer):
    """A still robot through the phases of a reaction, 1 s each."""
    names = ["approach", "task", "plan", "attempt_1", "rewind_1", "hold"]
    return _Log(
        renderer,
        joint_move=np.zeros(renderer.num_robot_positions),
        duration=float(len(names)),
        phases=[(n, float(k), k + 1.0) for k, n in enumerate(names)],
    )


def test_decoded_frames_have_their_phase_caption_and_the_legend(
    renderer, scenario, tmp_path
):
    from incapability.diagrams.outputs import vocabulary

    log = _PhasesLog(renderer)
    size = (640, 360)
    path = mut.RenderRunVideo(
        run=log,
        scenario=scenario,
        out=tmp_path / "phases.mp4",
        fps=4.0,
        size=size,
        renderer=renderer,
    )
    _, frames = _Decode(path)
    captions = vocabulary.PhaseCaptions(log.phases, scenario, baseline=False)
    title = [vocabulary.Title(scenario), vocabulary.Subtitle(scenario)]
    legend = vocabulary.Legend(ghost=False, body_arrows=False)
    blank = np.zeros((size[1], size[0], 3), np.uint8)

    def Reference(text):
        return mut.Annotate(
            blank,
            caption=None,
            markers=[],
            title=title,
            legend=legend,
            panes=[(0, size[0], text)],
        ).astype(float)

    references = [Reference(c.text) for c in captions]
    for k, c in enumerate(captions):
        frame = frames[int(4 * (c.start + 0.5))].astype(float)
        for j, other in enumerate(references):
            if j == k:
                continue
            own = references[k]
            # Where the two captions' texts differ, on both text boxes.
            mask = (
                (np.abs(own - other).max(axis=-1) > 60)
                & (own.max(axis=-1) > 0)
                & (other.max(axis=-1) > 0)
            )
            assert mask.sum() > 30, (c.text, captions[j].text)
            near_own = np.abs(frame[mask] - own[mask]).mean()
            near_other = np.abs(frame[mask] - other[mask]).mean()
            assert near_own < 0.5 * near_other, (c.text, captions[j].text)
        # The legend: the bottom band as drawn, with both marker swatches.
        band = slice(size[1] - 22, size[1])
        assert np.abs(frame[band] - own[band]).mean() < 25
        assert _Yellow(frame[band]).sum() > 10 and _Lime(frame[band]).sum() > 10
    # The title line, on its box, in the first frame and the last.
    box = references[0][:20].max(axis=-1) > 0
    assert box.sum() > 2000
    for frame in (frames[0], frames[-1]):
        assert np.abs(frame[:20][box] - references[0][:20][box]).mean() < 25


def test_no_caption_means_no_title(renderer, scenario):
    log = _Log(renderer, joint_move=np.zeros(renderer.num_robot_positions))
    kw = dict(run=log, scenario=scenario, fps=1.0, size=SIZE, renderer=renderer)
    bare = next(mut.RunVideoFrames(caption=False, markers=False, **kw))
    titled = next(
        mut.RunVideoFrames(caption=False, markers=False, title=True, **kw)
    )
    # A study stimulus (captions off) has no title; asked for, it has one.
    assert not np.array_equal(bare[:20], titled[:20])
    assert np.array_equal(
        bare, next(mut.RunVideoFrames(caption=False, markers=False, **kw))
    )
    plain = mut.SceneRenderer(scenario=scenario)
    assert np.array_equal(
        bare,
        next(
            mut.RunVideoFrames(
                caption=False, markers=False, **{**kw, "renderer": plain}
            )
        ),
    )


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
            run=log, scenario=scenario, out=tmp_path / "x.mp4", size=(321, 180)
        )
    with pytest.raises(InputError, match=".mp4 or .gif"):
        mut.RenderRunVideo(
            run=log,
            scenario=scenario,
            out=tmp_path / "x.avi",
            size=SIZE,
            renderer=renderer,
        )


def test_mp4_plays_in_chromium(renderer, scenario, tmp_path):
    from study_browser import LaunchOrSkip

    log = _Log(renderer, joint_move=_ArmMove(renderer), duration=1.0)
    mut.RenderRunVideo(
        run=log,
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


def _AnnotatedByHand(renderer, scenario, run, *, size, fps, baseline=None):
    """The frames as Annotate draws them on each rendered frame (the
    drawing the cached layers stand for): markers on each pane, then the
    title, captions and legend on the whole frame."""
    from incapability.diagrams.outputs import vocabulary

    runs = [run] if baseline is None else [run, baseline]
    w, h = size
    widths = [w] if baseline is None else [w // 2, w - w // 2]
    X_WC = mut.LookAt(*mut.CameraPose(scenario, wide=baseline is not None))
    t0 = min(r.times[0] for r in runs)
    t1 = max(r.times[-1] for r in runs)
    times = t0 + np.arange(mut.FrameCount(t1 - t0, fps)) / fps
    resampled = [mut.ResampleRun(r, times=times) for r in runs]
    captions = [
        vocabulary.PhaseCaptions(r.phases, scenario, baseline=bool(r.baseline))
        for r in runs
    ]
    labels = (
        [""]
        if baseline is None
        else [vocabulary.LABELS["attempt"], vocabulary.LABELS["baseline"]]
    )
    frames = []
    for i, t in enumerate(times):
        panes = []
        for r, f, width in zip(runs, resampled, widths, strict=True):
            image = renderer.Render(
                q=f.positions[i],
                object_pose=None
                if f.object_poses is None
                else f.object_poses[i],
                size=(width, h),
                X_WC=X_WC,
            )
            markers = mut._Markers(r, mut.CameraInfo(width, h, mut.FOV_Y), X_WC)
            panes.append(mut.Annotate(image, caption=None, markers=markers))
        frames.append(
            mut.Annotate(
                np.concatenate(panes, axis=1),
                caption=None,
                markers=[],
                title=[
                    vocabulary.Title(scenario),
                    vocabulary.Subtitle(scenario),
                ],
                legend=vocabulary.Legend(
                    goal=True, ghost=False, body_arrows=False
                ),
                panes=mut._PaneTexts(captions, labels, widths, t),
            )
        )
    return frames


@pytest.mark.parametrize("side_by_side", [False, True])
def test_cached_annotations_are_exactly_the_drawn_ones(
    renderer, scenario, side_by_side
):
    """The title, captions, legend and markers set into each frame as
    layers are, pixel for pixel, what Annotate draws on that frame."""
    log = _PhasesLog(renderer)
    moving = _Log(renderer, joint_move=_ArmMove(renderer), duration=3.0)
    baseline = moving if side_by_side else None
    size = (330, 186)  # not a multiple of 16; side by side: 165 + 165
    kw = dict(scenario=scenario, fps=2.0, size=size, renderer=renderer)
    ours = list(mut.RunVideoFrames(run=log, baseline_run=baseline, **kw))
    drawn = _AnnotatedByHand(
        renderer, scenario, log, size=size, fps=2.0, baseline=baseline
    )
    assert len(ours) == len(drawn) == mut.FrameCount(6.0, 2.0)
    for k, (a, b) in enumerate(zip(ours, drawn, strict=True)):
        assert np.array_equal(a, b), k


def test_a_drawing_that_blends_is_no_layer():
    shape = (20, 30, 3)

    def Box(image):
        image = image.copy()
        image[2:5, 3:9] = (20, 20, 20)
        return image

    layer = mut._LayerOf(Box, shape)
    assert len(layer.pixels) == 18 and (layer.values == 20).all()
    for channels in (3, 4):
        image = np.full((20, 30, channels), 200, np.uint8)
        layer.Apply(image)
        box = Box(np.full(shape, 200, np.uint8))
        assert np.array_equal(image[:, :, :3], box)
    assert np.array_equal(image[:, :, 3] == 255, (box == 20).all(axis=-1))
    with pytest.raises(ValueError, match="a layer of"):
        layer.Apply(np.zeros((20, 31, 4), np.uint8))
    # Half of what is under it: no layer (drawn on each frame instead).
    assert mut._LayerOf(lambda im: im // 2 + 10, shape) is None


@pytest.mark.parametrize("width", [330, 320, 64])
def test_rgba_frames_encode_as_their_rgb_does(width):
    """libswscale's RGBA ("rgb0") to yuv420p is its RGB24 one, so frames
    handed over with VTK's alpha channel give the same video."""
    rng = np.random.default_rng(width)
    rgb = rng.integers(0, 256, (50, width, 3), dtype=np.uint8)
    rgba = np.concatenate([rgb, np.full((50, width, 1), 7, np.uint8)], axis=2)
    a = av.VideoFrame.from_ndarray(rgb, format="rgb24")
    b = mut._VideoFrame(rgba)
    assert np.array_equal(
        a.reformat(format="yuv420p").to_ndarray(),
        b.reformat(format="yuv420p").to_ndarray(),
    )
    with pytest.raises(InputError, match=r"\(h, w, 3\) or \(h, w, 4\)"):
        mut._VideoFrame(rgb[:, :, 0])


def test_bad_worker_counts(renderer, scenario, tmp_path):
    log = _Log(renderer, joint_move=np.zeros(renderer.num_robot_positions))
    for workers in (0, -2):
        with pytest.raises(InputError, match="workers: expected at least 1"):
            mut.RenderRunVideo(
                run=log,
                scenario=scenario,
                out=tmp_path / "x.mp4",
                size=SIZE,
                workers=workers,
            )
    assert not list(tmp_path.iterdir())
