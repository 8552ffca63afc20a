"""Video rendering speed, and the wall time of making the user study.

Frames per second: the lift attempt's log rendered at 1280x720 (VTK
render, caption, markers, H.264 encode), median and spread over repeats of
a cut of ``--seconds`` of it. Study: every task × condition video at the
study's size from the logs in ``--logs`` (``<task>_<condition>.json``;
missing ones are made with ``incapability simulate``), then the page.
"""

import argparse
import dataclasses as dc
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


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--logs", type=Path, default=Path("out/logs"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=3.0)
    parser.add_argument("--study-size", type=int, nargs=2, default=(1280, 720))
    parser.add_argument("--skip-study", action="store_true")
    args = parser.parse_args()
    args.logs.mkdir(parents=True, exist_ok=True)
    scenario = LoadScenario("lift")
    log = _Log(args.logs, "lift", "attempt")
    if log is None:
        sys.exit("no lift log to render")
    clip = _Cut(log, args.seconds)
    renderer = SceneRenderer(scenario=scenario)
    rates = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(args.repeats):
            start = time.perf_counter()
            RenderRunVideo(
                run=clip,
                scenario=scenario,
                out=Path(tmp) / "a.mp4",
                renderer=renderer,
            )
            wall = time.perf_counter() - start
            rates.append(FrameCount(args.seconds, 30.0) / wall)
    print("| video | frames/s median | min | max | repeats |")
    print("|---|---|---|---|---|")
    print(
        f"| 1280x720, 30 fps, H.264 | {np.median(rates):.1f} | "
        f"{min(rates):.1f} | {max(rates):.1f} | {args.repeats} |"
    )
    if args.skip_study:
        return
    print()
    print("| task | condition | run s | frames | render s |")
    print("|---|---|---|---|---|")
    total, videos = 0.0, {}
    out = args.logs.parent / "study"
    for task in BuiltinTaskNames():
        scenario = LoadScenario(task)
        renderer = SceneRenderer(scenario=scenario)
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
                renderer=renderer,
            )
            wall = time.perf_counter() - start
            total += wall
            duration = run.times[-1] - run.times[0]
            print(
                f"| {task} | {condition} | {duration:.1f} | "
                f"{FrameCount(duration, 30.0)} | {wall:.1f} |"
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
