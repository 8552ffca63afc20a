"""Wall time of making a study's stimuli (`study make`: simulate and render
every task × condition) in one process and in worker processes.

Alternates ``jobs`` = 1 and each of ``--jobs`` run by run, so that a busy
machine slows every setting alike, and prints per setting the median and
range of the whole call and its speed-up over one process. Two workers on
two cores can give at most 2×; a run's physics is single-threaded and VTK's
software renderer uses mostly one core.
"""

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from incapability.diagrams.studies.materials import MakeStudyMaterials


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--tasks", nargs="+", default=["push", "lift"])
    parser.add_argument(
        "--conditions", nargs="+", default=["expressive", "repeated-failure"]
    )
    parser.add_argument("--jobs", type=int, nargs="+", default=[2])
    parser.add_argument("--repeats", type=int, default=2)
    parser.add_argument("--size", type=int, nargs=2, default=(640, 360))
    parser.add_argument("--fps", type=float, default=15.0)
    args = parser.parse_args()
    settings = [1, *[j for j in args.jobs if j != 1]]
    walls = {j: [] for j in settings}
    print(
        f"study make: {len(args.tasks)} tasks × {len(args.conditions)} "
        f"conditions at {args.size[0]}x{args.size[1]}, {args.fps:g} fps; "
        f"{args.repeats} repeats; load average {os.getloadavg()[0]:.1f} on "
        f"{os.cpu_count()} CPUs at the start\n"
    )
    for _ in range(args.repeats):
        for jobs in settings:
            with tempfile.TemporaryDirectory() as out:
                start = time.perf_counter()
                MakeStudyMaterials(
                    tasks=args.tasks,
                    conditions=args.conditions,
                    out=Path(out),
                    fps=args.fps,
                    size=tuple(args.size),
                    jobs=jobs,
                )
                walls[jobs].append(time.perf_counter() - start)
    base = float(np.median(walls[1]))
    print("| jobs | whole call s: median (min–max) | speed-up over 1 |")
    print("|---|---|---|")
    for jobs in settings:
        w = np.asarray(walls[jobs])
        print(
            f"| {jobs} | {np.median(w):.1f} ({w.min():.1f}–{w.max():.1f}) "
            f"| {base / np.median(w):.2f}× |"
        )
    print(f"\nload average {os.getloadavg()[0]:.1f} at the end")


if __name__ == "__main__":
    main()
