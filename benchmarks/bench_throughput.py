"""Throughput of `incapability bench run`: tasks per minute, 1 vs N workers.

Generates a small bench once, then runs its jobs from scratch ``--repeats``
times per worker count and prints the median and the min–max of tasks per
minute, and the speedup over one worker. Plan jobs by default (each is a
child process that builds its plants and plans); ``--reactions`` times
whole tasks (plan and both reaction runs; about a minute of CPU per task).
The machine's other load counts: the last column, a pure-CPU control
(``workers`` busy loops against one), says how many free cores there were;
the runner cannot scale beyond it.

    python benchmarks/bench_throughput.py --tasks 12 --workers 1 2
"""

import argparse
import multiprocessing
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from incapability.diagrams.bench.generate import GenerateBench
from incapability.diagrams.bench.runner import RunBench


def _Burn(_) -> float:
    start = time.perf_counter()
    x = 0
    for i in range(10_000_000):
        x += i
    return time.perf_counter() - start


def ControlSpeedup(workers: int) -> float:
    """How much faster ``workers`` pure-CPU processes finish their loops
    than one process would in sequence: what the machine's free cores
    allow right now (a shared machine gives less than ``workers``)."""
    with multiprocessing.Pool(1) as pool:
        alone = pool.map(_Burn, [0])[0]
    start = time.perf_counter()
    with multiprocessing.Pool(workers) as pool:
        pool.map(_Burn, range(workers))
    return workers * alone / (time.perf_counter() - start)


def Measure(folder: Path, workers: int, variants, repeats: int) -> np.ndarray:
    """Tasks per minute of each repeat."""
    rates = []
    for k in range(repeats):
        run = folder.parent / f"run_{workers}_{k}"
        shutil.copytree(folder, run)
        start = time.perf_counter()
        summary = RunBench(run, workers=workers, variants=variants)
        elapsed = time.perf_counter() - start
        assert summary.failed == 0, f"{summary.failed} jobs failed in {run}"
        n_tasks = summary.ran / len(variants)
        rates.append(60.0 * n_tasks / elapsed)
        shutil.rmtree(run)
    return np.array(rates)


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--tasks", type=int, default=12)
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--reactions", action="store_true")
    args = parser.parse_args()
    variants = ("plan", "incapable", "capable") if args.reactions else ("plan",)
    with tempfile.TemporaryDirectory(prefix="bench_throughput_") as tmp:
        folder = Path(tmp) / "bench"
        GenerateBench(n=args.tasks, seed=args.seed, out=folder, builtin=False)
        print(
            f"{args.tasks} generated tasks, jobs: {', '.join(variants)}; "
            f"{args.repeats} repeats"
        )
        print(
            "| workers | tasks/min (median) | min–max | speedup | CPU control |"
        )
        print("|---|---|---|---|---|")
        base = None
        for workers in args.workers:
            rates = Measure(folder, workers, variants, args.repeats)
            control = ControlSpeedup(workers)
            median = float(np.median(rates))
            base = base or median
            print(
                f"| {workers} | {median:.1f} | {rates.min():.1f}–"
                f"{rates.max():.1f} | {median / base:.2f}× | "
                f"{control:.2f}× |",
                flush=True,
            )


if __name__ == "__main__":
    main()
