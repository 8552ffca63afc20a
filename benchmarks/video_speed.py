"""Video rendering speed, and the wall time of making the user study.

Frames per second: the lift attempt's log rendered at 1280x720 (VTK
render, title, captions, markers, H.264 encode; no simulation), median
and spread over repeats of a cut of ``--seconds`` of it, rendered here
("serial") and by ``--workers`` render processes feeding this process's
encoder ("workers"), alternated in one run, beside the 30 frames/s
target and with the load average (1 min) after each repeat. The workers'
processes are started once, before timing (like the serial path's
SceneRenderer), and their start is printed apart. CPU ms per frame is
this process's CPU time plus the workers' (all threads) over the frames:
on c free cores no path can exceed c * 1000 / (CPU ms per frame) frames/s.
A CPU-bound control (spinning processes, 1 against ``--workers``) shows
how much of a second core the machine had to give in the same run.

``--profile``: where a serial frame's time goes (render, annotation,
conversion, encode), per frame.

Study: every task × condition video at the study's size from the logs in
``--logs`` (``<task>_<condition>.json``; missing ones are made with
``incapability simulate``), then the page.
"""

import argparse
import dataclasses as dc
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from incapability.diagrams.outputs.reaction_log import LoadReactionRun
from incapability.diagrams.outputs.video import (
    FrameCount,
    RenderRunVideo,
    SceneRenderer,
)
from incapability.diagrams.outputs.video_workers import RenderWorkers
from incapability.diagrams.reaction_run import ReactionRun
from incapability.diagrams.studies.questionnaire import WriteStudy
from incapability.models.scenario import BuiltinTaskNames, LoadScenario

CONDITIONS = {
    "attempt": [],
    "repeated_failure": ["--baseline", "repeated-failure"],
}


def _Log(logs: Path, task: str, condition: str) -> ReactionRun | None:
    path = logs / f"{task}_{condition}.json"
    if not path.exists():
        command = [
            str(Path(sys.executable).with_name("incapability")),
            "simulate",
            task,
            "--log",
            str(path),
            *CONDITIONS[condition],
        ]
        done = subprocess.run(command, capture_output=True, text=True)
        if done.returncode != 0:
            print(
                f"  {task}/{condition}: simulate failed: "
                f"{done.stderr.strip().splitlines()[-1:]}"
            )
            return None
    return LoadReactionRun(path)


def _Cut(run: ReactionRun, seconds: float) -> ReactionRun:
    """The first ``seconds`` of a run (the samples a video reads)."""
    keep = run.times <= run.times[0] + seconds
    return dc.replace(
        run,
        times=run.times[keep],
        positions=run.positions[keep],
        object_poses=(
            None if run.object_poses is None else run.object_poses[keep]
        ),
    )


def _Count(text: str) -> int:
    """An argparse type: an integer ≥ 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected an integer ≥ 1, got {text!r}"
        ) from None
    if value < 1:
        raise argparse.ArgumentTypeError(
            f"expected an integer ≥ 1, got {value}"
        )
    return value


def _Seconds(text: str) -> float:
    """An argparse type: a duration in (0, 600] s."""
    try:
        value = float(text)
    except ValueError:
        value = float("nan")
    if not (0 < value <= 600):
        raise argparse.ArgumentTypeError(
            f"expected seconds in (0, 600], got {text!r}"
        )
    return value


def _Load() -> float:
    return os.getloadavg()[0]


def _Spread(values) -> str:
    return f"{np.median(values):.1f} | {min(values):.1f} | {max(values):.1f}"


def _Spin(seconds: float) -> int:
    """Loop iterations of pure Python in ``seconds`` of wall time."""
    count, end = 0, time.perf_counter() + seconds
    while time.perf_counter() < end:
        count += 1
    return count


def _Control(workers: int, seconds: float = 1.5) -> float:
    """How many times one process's work ``workers`` spinning processes
    do in the same wall time (on idle cores: ``workers``; a busy machine
    shows here)."""
    import multiprocessing

    one = _Spin(seconds)
    context = multiprocessing.get_context("spawn")
    with context.Pool(workers) as pool:
        # Started before timing: the pool's processes are up.
        pool.map(_Spin, [0.01] * workers)
        many = sum(pool.map(_Spin, [seconds] * workers))
    return many / one


def _Profile(clip, scenario, renderer, frames: int):
    """Milliseconds per frame of each stage of a serial frame, the stages
    of the code before the layers beside the ones that replaced them."""
    import av

    from incapability.diagrams.outputs import video

    plan = video._VideoPlan(
        run=clip,
        scenario=scenario,
        fps=30.0,
        size=(1280, 720),
        caption=True,
        markers=True,
        title=None,
        baseline_run=None,
    )
    f = plan._frames[0]
    stages = {
        "posing the scene from the log": 0.0,
        "VTK render (with Drake's readback)": 0.0,
        "before: RGBA to an RGB copy": 0.0,
        "before: annotations drawn (PIL)": 0.0,
        "now: annotations set as layers": 0.0,
        "RGBA into a PyAV frame": 0.0,
        "RGB to yuv420p (libswscale)": 0.0,
        "H.264 encode (libx264 veryfast)": 0.0,
    }
    names = list(stages)
    cpu = dict.fromkeys(stages, 0.0)
    with tempfile.TemporaryDirectory() as tmp:
        container = av.open(str(Path(tmp) / "p.mp4"), mode="w")
        stream = container.add_stream("libx264", rate=30)
        stream.pix_fmt = "yuv420p"
        stream.options = {"crf": "23", "preset": "veryfast"}
        stream.width, stream.height = 1280, 720
        n = min(frames, len(plan))
        for i in range(n):
            marks, text = plan._Markers()[0], plan._Text(i)
            t, c = [time.perf_counter()], [time.process_time()]
            renderer.Pose(q=f.positions[i], object_pose=f.object_poses[i])
            t.append(time.perf_counter())
            c.append(time.process_time())
            rgba = renderer.RenderPosed(size=plan.size, X_WC=plan._X_WC)
            t.append(time.perf_counter())
            c.append(time.process_time())
            rgb = np.array(rgba[:, :, :3])
            t.append(time.perf_counter())
            c.append(time.process_time())
            video.Annotate(
                video.Annotate(rgb, caption=None, markers=plan._marks[0]),
                caption=None,
                markers=[],
                title=plan._title,
                legend=plan._legend,
                panes=video._PaneTexts(
                    plan._captions, plan._labels, plan._widths, plan.times[i]
                ),
            )
            t.append(time.perf_counter())
            c.append(time.process_time())
            video._Drawn(text, video._Drawn(marks, rgba))
            t.append(time.perf_counter())
            c.append(time.process_time())
            frame = video._VideoFrame(rgba)
            t.append(time.perf_counter())
            c.append(time.process_time())
            yuv = frame.reformat(format="yuv420p")
            t.append(time.perf_counter())
            c.append(time.process_time())
            for packet in stream.encode(yuv):
                container.mux(packet)
            t.append(time.perf_counter())
            c.append(time.process_time())
            for k, name in enumerate(names):
                stages[name] += t[k + 1] - t[k]
                cpu[name] += c[k + 1] - c[k]
        start, own = time.perf_counter(), time.process_time()
        for packet in stream.encode():
            container.mux(packet)
        stages[names[-1]] += time.perf_counter() - start
        cpu[names[-1]] += time.process_time() - own
        container.close()
    now = sum(v for k, v in stages.items() if not k.startswith("before"))
    before = (
        sum(v for k, v in stages.items() if not k.startswith("now"))
        - stages["RGBA into a PyAV frame"]
    )
    print(
        f"Per frame, {n} serial frames at 1280x720 (load {_Load():.2f}; "
        "CPU: this process's, all its threads):"
    )
    print()
    print("| stage | ms per frame | CPU ms per frame | share of now |")
    print("|---|---|---|---|")
    for name, value in stages.items():
        share = "" if name.startswith("before") else f"{value / now:.0%}"
        print(
            f"| {name} | {1000 * value / n:.1f} | "
            f"{1000 * cpu[name] / n:.1f} | {share} |"
        )
    print(f"| total now | {1000 * now / n:.1f} | | 100% |")
    print(f"| total before | {1000 * before / n:.1f} | | |")
    print()


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--logs", type=Path, default=Path("out/logs"))
    parser.add_argument("--repeats", type=_Count, default=3)
    parser.add_argument("--seconds", type=_Seconds, default=3.0)
    parser.add_argument(
        "--workers", type=_Count, default=2, help="render processes"
    )
    parser.add_argument(
        "--lp-threads",
        type=_Count,
        default=None,
        help="llvmpipe threads per worker (default: Mesa's)",
    )
    parser.add_argument("--profile", action="store_true")
    parser.add_argument("--study-size", type=int, nargs=2, default=(1280, 720))
    parser.add_argument("--skip-study", action="store_true")
    args = parser.parse_args()
    args.logs.mkdir(parents=True, exist_ok=True)
    scenario = LoadScenario("lift")
    log = _Log(args.logs, "lift", "attempt")
    if log is None:
        sys.exit("no lift log to render")
    clip = _Cut(log, args.seconds)
    frames = FrameCount(clip.times[-1] - clip.times[0], 30.0)
    renderer = SceneRenderer(scenario=scenario)
    if args.profile:
        _Profile(clip, scenario, renderer, frames)
    start = time.perf_counter()
    workers = RenderWorkers(workers=args.workers, lp_threads=args.lp_threads)
    paths = {"serial": {"renderer": renderer}, "workers": {"workers": workers}}
    rates = {name: [] for name in paths}
    cpu = {name: [] for name in paths}
    loads = {name: [] for name in paths}
    files = {}
    with workers, tempfile.TemporaryDirectory() as tmp:
        # One untimed video each: the workers build their renderers.
        for kw in paths.values():
            RenderRunVideo(
                run=_Cut(log, 0.2),
                scenario=scenario,
                out=Path(tmp) / "w.mp4",
                **kw,
            )
            if "workers" in kw:
                print(
                    f"{args.workers} render workers started and their "
                    f"renderers built in {time.perf_counter() - start:.1f} s "
                    f"(load {_Load():.2f})"
                )
        for _ in range(args.repeats):
            for name, kw in paths.items():
                out = Path(tmp) / f"{name}.mp4"
                start, own = time.perf_counter(), time.process_time()
                RenderRunVideo(run=clip, scenario=scenario, out=out, **kw)
                wall = time.perf_counter() - start
                used = time.process_time() - own
                if name == "workers":
                    used += workers.cpu_seconds
                rates[name].append(frames / wall)
                cpu[name].append(1000 * used / frames)
                loads[name].append(_Load())
                files[name] = out.read_bytes()
        same = files["serial"] == files["workers"]
        size = len(files["serial"])
    ratio = np.divide(rates["workers"], rates["serial"])
    control = _Control(args.workers)
    print()
    print(
        f"1280x720, 30 fps, H.264 (libx264 veryfast, CRF 23), {frames} "
        f"frames, {args.repeats} repeats; target 30 frames/s:"
    )
    print()
    print(
        "| path | frames/s median | min | max | CPU ms/frame median | "
        "load (1 min) per repeat | target 30 |"
    )
    print("|---|---|---|---|---|---|---|")
    for name in paths:
        label = name if name == "serial" else f"{args.workers} workers"
        met = "met" if np.median(rates[name]) >= 30 else "not met"
        print(
            f"| {label} | {_Spread(rates[name])} | "
            f"{np.median(cpu[name]):.0f} | "
            f"{', '.join(f'{x:.2f}' for x in loads[name])} | {met} |"
        )
    print()
    print(
        "workers / serial frames/s, per repeat: "
        + ", ".join(f"{r:.2f}" for r in ratio)
        + f" (median {np.median(ratio):.2f})"
    )
    print(
        f"CPU-bound control: {args.workers} spinning processes do "
        f"{control:.2f}x one's work (idle cores: {args.workers}; load "
        f"{_Load():.2f})"
    )
    print(
        f"the two files are {'identical' if same else 'DIFFERENT'} "
        f"({size / 1e6:.2f} MB)"
    )
    print(
        f"bound on 2 free cores from the workers' CPU time: "
        f"{2000 / np.median(cpu['workers']):.1f} frames/s"
    )
    if args.skip_study:
        return
    print()
    print(f"Study videos, {args.workers} render workers:")
    print()
    print("| task | condition | run s | frames | render s | load |")
    print("|---|---|---|---|---|---|")
    total, videos = 0.0, {}
    out = args.logs.parent / "study"
    start = time.perf_counter()
    pool = RenderWorkers(workers=args.workers, lp_threads=args.lp_threads)
    total += time.perf_counter() - start
    with pool:
        for task in BuiltinTaskNames():
            scenario = LoadScenario(task)
            for condition in CONDITIONS:
                run = _Log(args.logs, task, condition)
                if run is None:
                    continue
                start = time.perf_counter()
                RenderRunVideo(
                    run=run,
                    scenario=scenario,
                    out=out / "videos" / f"{task}_{condition}.mp4",
                    size=tuple(args.study_size),
                    workers=pool,
                )
                wall = time.perf_counter() - start
                total += wall
                duration = run.times[-1] - run.times[0]
                print(
                    f"| {task} | {condition} | {duration:.1f} | "
                    f"{FrameCount(duration, 30.0)} | {wall:.1f} | "
                    f"{_Load():.2f} |"
                )
                videos[task, condition] = f"videos/{task}_{condition}.mp4"
    tasks = sorted(
        {
            t
            for t, _ in videos
            if (t, "repeated_failure") in videos and (t, "attempt") in videos
        }
    )
    start = time.perf_counter()
    if tasks:
        WriteStudy(tasks=tasks, videos=videos, out_dir=out)
    total += time.perf_counter() - start
    print(
        f"\nstudy of {len(tasks)} tasks x 2 conditions: {total:.1f} s "
        f"(rendering from logs; {out})"
    )


if __name__ == "__main__":
    main()
