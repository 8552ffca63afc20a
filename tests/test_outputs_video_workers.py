"""Frames rendered in worker processes make the same video as frames
rendered in the encoder's process."""

import numpy as np
import pytest
from synthetic_run import SyntheticRun

import incapability.diagrams.outputs.video as video
import incapability.diagrams.outputs.video_workers as mut
from incapability.models import InputError
from incapability.models.scenario import LoadScenario

av = pytest.importorskip("av", reason="PyAV is needed (pip install av)")

SIZE = (330, 186)
FPS = 10.0


@pytest.fixture(scope="module")
def scenario():
    return LoadScenario("lift")


@pytest.fixture(scope="module")
def renderer(scenario):
    return video.SceneRenderer(scenario=scenario)


@pytest.fixture(scope="module")
def workers():
    with mut.RenderWorkers(workers=2, lp_threads=1) as pool:
        yield pool


def _Run(renderer, *, duration=2.0, positions=None):
    """The arm swinging through an approach and an attempt, the cup
    rising."""
    t = np.linspace(0.0, duration, 41)
    move = np.zeros(renderer.num_robot_positions)
    move[4:8] = [0.6, -0.5, 0.4, 0.8]
    q = renderer.default_robot_positions + np.outer(t / duration, move)
    if positions is not None:
        q = q[:, :positions]
    z = 0.76 + 0.2 * t / duration
    return SyntheticRun(
        task="lift",
        times=t,
        positions=q,
        phases=[
            ("approach", 0.0, duration / 2),
            ("attempt_1", duration / 2, duration),
        ],
        x_f=[0.65, -0.2, 0.76],
        x_d=[0.65, -0.2, 0.96],
        object_poses=[[1, 0, 0, 0, 0.65, -0.2, zk] for zk in z],
    )


def _Decoded(path):
    with av.open(str(path)) as c:
        stream = c.streams.video[0]
        frames = list(c.decode(video=0))
        return (
            stream.time_base,
            [f.pts for f in frames],
            [f.to_ndarray(format="rgb24") for f in frames],
        )


@pytest.mark.parametrize(
    "name, options",
    [
        ("one.mp4", {}),
        ("both.mp4", {"side_by_side": True}),
        ("plain.gif", {"caption": False, "markers": False}),
    ],
)
def test_the_workers_video_is_the_serial_one(
    renderer, scenario, workers, tmp_path, name, options
):
    run = _Run(renderer)
    options = dict(options)
    baseline = (
        _Run(renderer, duration=1.3) if options.pop("side_by_side", 0) else None
    )
    kw = dict(
        run=run,
        baseline_run=baseline,
        scenario=scenario,
        fps=FPS,
        size=SIZE,
        **options,
    )
    serial = video.RenderRunVideo(
        **kw, out=tmp_path / "serial" / name, renderer=renderer
    )
    parallel = video.RenderRunVideo(
        **kw, out=tmp_path / "parallel" / name, workers=workers
    )
    # The same frames in the same order to the same encoder: the same file.
    assert parallel.read_bytes() == serial.read_bytes()
    base, pts, frames = _Decoded(parallel)
    assert (base, pts) == _Decoded(serial)[:2]
    assert len(frames) == video.FrameCount(2.0, FPS)
    # Frames of both workers' shares differ (the arm moves).
    assert np.abs(frames[1].astype(int) - frames[2].astype(int)).max() > 40
    assert workers.cpu_seconds > 0
    assert not list((tmp_path / "parallel").glob(".*"))


def test_three_workers_split_unevenly(renderer, scenario, tmp_path):
    run = _Run(renderer, duration=0.7)
    kw = dict(run=run, scenario=scenario, fps=FPS, size=(64, 36))
    serial = video.RenderRunVideo(
        **kw, out=tmp_path / "a.mp4", renderer=renderer
    )
    parallel = video.RenderRunVideo(**kw, out=tmp_path / "b.mp4", workers=3)
    assert video.FrameCount(0.7, FPS) % 3 != 0
    assert parallel.read_bytes() == serial.read_bytes()


def test_prepared_workers_render_the_same_video(renderer, scenario, tmp_path):
    run = _Run(renderer, duration=0.5)
    kw = dict(run=run, scenario=scenario, fps=FPS, size=(64, 36))
    with mut.RenderWorkers(workers=2) as pool:
        pool.Prepare(scenario)
        parallel = video.RenderRunVideo(
            **kw, out=tmp_path / "b.mp4", workers=pool
        )
    serial = video.RenderRunVideo(
        **kw, out=tmp_path / "a.mp4", renderer=renderer
    )
    assert parallel.read_bytes() == serial.read_bytes()
    with pytest.raises(InputError, match="closed"):
        pool.Prepare(scenario)


def test_a_workers_error_is_raised_and_nothing_written(
    renderer, scenario, workers, tmp_path
):
    bad = _Run(renderer, positions=3)
    with pytest.raises(InputError, match="robot positions per sample"):
        video.RenderRunVideo(
            run=bad,
            scenario=scenario,
            out=tmp_path / "bad.mp4",
            fps=FPS,
            size=SIZE,
            workers=workers,
        )
    assert not list(tmp_path.iterdir())
    # The workers still render the next video.
    good = video.RenderRunVideo(
        run=_Run(renderer, duration=0.5),
        scenario=scenario,
        out=tmp_path / "good.mp4",
        fps=FPS,
        size=SIZE,
        workers=workers,
    )
    assert len(_Decoded(good)[2]) == video.FrameCount(0.5, FPS)


def test_stopping_early_cancels_the_job(renderer, scenario, workers):
    job = dict(
        run=_Run(renderer),
        scenario=scenario,
        fps=FPS,
        size=SIZE,
        caption=True,
        markers=True,
        title=None,
        baseline_run=None,
    )
    frames = workers.Frames(job, pixel_format="rgb24")
    first = np.array(next(frames))
    frames.close()
    # The next job starts from its own first frame.
    again = next(workers.Frames(job, pixel_format="rgb24"))
    assert np.array_equal(first, again)
    plan = video._VideoPlan(**job)
    assert np.array_equal(first, plan.Frame(renderer, 0)[:, :, :3])


def test_an_encoder_that_fails_midway_ends_the_workers_job(
    renderer, scenario, workers, tmp_path, monkeypatch
):
    encode = video.EncodeVideo

    def Failing(frames, **kw):
        for k, _ in enumerate(frames):
            if k == 2:
                raise OSError("disk full")
        return encode(frames, **kw)

    kw = dict(scenario=scenario, fps=FPS, size=SIZE, workers=workers)
    monkeypatch.setattr(video, "EncodeVideo", Failing)
    with pytest.raises(OSError, match="disk full") as failed:
        video.RenderRunVideo(run=_Run(renderer), out=tmp_path / "a.mp4", **kw)
    monkeypatch.setattr(video, "EncodeVideo", encode)
    # (The traceback, kept, keeps the frames' generator from being
    # collected: only closing it ends the job.)
    assert failed.tb is not None
    # Nothing of that job is left in the workers: the next video is whole.
    run = _Run(renderer, duration=0.5)
    path = video.RenderRunVideo(run=run, out=tmp_path / "b.mp4", **kw)
    serial = video.RenderRunVideo(
        **{**kw, "workers": None},
        run=run,
        out=tmp_path / "c.mp4",
        renderer=renderer,
    )
    assert path.read_bytes() == serial.read_bytes()
    del failed


@pytest.mark.parametrize(
    "kw, words",
    [
        (dict(workers=0), "workers: expected at least 1, got 0"),
        (dict(workers=-1), "workers: expected at least 1"),
        (dict(workers=2.0), "workers: expected an integer"),
        (dict(workers=True), "workers: expected an integer"),
        (dict(workers=2, lp_threads=0), "lp_threads: expected an integer"),
    ],
)
def test_bad_options(kw, words):
    with pytest.raises(InputError, match=words):
        mut.RenderWorkers(**kw)


def test_closed_workers_refuse_jobs(renderer, scenario):
    pool = mut.RenderWorkers(workers=1)
    pool.Close()
    with pytest.raises(InputError, match="closed"):
        next(pool.Frames({"size": SIZE}, pixel_format="yuv420p"))
