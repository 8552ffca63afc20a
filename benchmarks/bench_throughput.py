"""Throughput of `incapability bench run`: jobs per minute on 1 and 2
workers, plan jobs and reaction jobs, in one run.

Generates a small bench once, then, per repeat, runs its plan jobs and
then the reaction jobs (``incapable`` and ``capable`` of the first
``--reaction-tasks`` tasks) from scratch on 1 and on 2 workers (the
runner's pool of long-lived worker processes, started and warm before the
clock starts, as in the steady state of a long run; their start-up is
printed apart), and, as the reference,
the same on 1 and 2 workers with a fresh process per job (the runner
before the pool, ``fresh_processes=True``). Right after each repeat's
runs, a pure-CPU control: plain busy loops, one process alone and then
two processes at the same moment; its ratio is what the machine's free
cores allowed just then (2.00× on an idle 2-core machine). Prints the
median and min–max over the repeats and the ratios each is judged by:
2 workers ≥ 1.7× one (issue 23), beside a control ≥ 1.9×.

    python benchmarks/bench_throughput.py --tasks 8 --reaction-tasks 2 \\
        --repeats 3
"""

import argparse
import dataclasses as dc
import multiprocessing
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

from incapability.diagrams.bench.generate import (
    GenerateBench,
    LoadManifest,
    WriteManifest,
)
from incapability.diagrams.bench.runner import LoadRows, RunBench
from incapability.diagrams.bench.worker import WorkerPool
from incapability.diagrams.cli.options import Bounded

REACTIONS = ("incapable", "capable")


def _Burn(n: int, barrier, out) -> None:
    """A busy loop of n steps; puts its wall time, s, counted from the
    moment every process of ``barrier`` is ready, on the queue ``out``."""
    barrier.wait()
    start = time.perf_counter()
    x = 0
    for i in range(n):
        x += i
    out.put(time.perf_counter() - start)


def ControlSpeedup(n: int = 20_000_000, pairs: int = 3) -> float:
    """Two processes' busy loops against one's: how much more work two
    processes finish per second than one, right now (the median of
    ``pairs`` alternations of one and two). The two start together (a
    barrier, after both processes are up) and each times its own loop, so
    that neither the processes' start-up nor a late start is counted."""
    ratios = []
    for _ in range(pairs):
        alone = _Run(n, 1)[0]
        both = max(_Run(n, 2))
        ratios.append(2.0 * alone / both)
    return float(np.median(ratios))


def _Run(n: int, processes: int) -> list[float]:
    barrier = multiprocessing.Barrier(processes)
    out = multiprocessing.Queue()
    started = [
        multiprocessing.Process(target=_Burn, args=(n, barrier, out))
        for _ in range(processes)
    ]
    for p in started:
        p.start()
    times = [out.get(timeout=600.0) for _ in started]
    for p in started:
        p.join()
    return times


@dc.dataclass(frozen=True)
class Throughput:
    """One timed run of a folder's jobs."""

    jobs_per_minute: float
    # The pool's start-up (its children started and imported), s; 0 for
    # fresh processes.
    startup_s: float
    # The jobs' own wall time (each job's, in its process), mean, s: if it
    # grows with the workers, they slow each other down.
    job_s: float
    # Σ job time / (workers × elapsed): how much of the workers' time went
    # to jobs (the rest: hand-over, a worker idle at the tail).
    busy: float


def JobsPerMinute(folder: Path, workers: int, variants, fresh: bool):
    """Runs the folder's jobs of ``variants`` from scratch on a copy and
    returns a Throughput. The pool's children are started and have
    imported everything before the clock starts (the steady state of a
    long run, which starts them once); their start-up is timed apart.
    ``fresh``: a new process per job, start-up and all."""
    run = folder.parent / f"run_{workers}_{int(fresh)}"
    shutil.copytree(folder, run)
    try:
        with WorkerPool() as pool:
            start = time.perf_counter()
            if not fresh:
                pool.Start(workers)
            startup = time.perf_counter() - start
            start = time.perf_counter()
            summary = RunBench(
                run,
                workers=workers,
                variants=variants,
                fresh_processes=fresh,
                pool=pool,
            )
            elapsed = time.perf_counter() - start
            # No child was started (or replaced) inside the timed run.
            assert pool.started == (0 if fresh else workers), pool.started
        assert summary.failed == 0, f"{summary.failed} jobs failed in {run}"
        job_times = [r["wall_time_s"] for r in LoadRows(run)]
        return Throughput(
            jobs_per_minute=60.0 * summary.ran / elapsed,
            startup_s=startup,
            job_s=float(np.mean(job_times)),
            busy=float(np.sum(job_times)) / (workers * elapsed),
        )
    finally:
        shutil.rmtree(run)


def _Cell(values) -> tuple[str, str]:
    values = np.asarray(values)
    return (
        f"{np.median(values):.1f}",
        f"{values.min():.1f}–{values.max():.1f}",
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--tasks", type=Bounded(int, 1, 10000), default=8)
    parser.add_argument(
        "--reaction-tasks", type=Bounded(int, 1, 10000), default=2
    )
    parser.add_argument("--repeats", type=Bounded(int, 1, 100), default=3)
    parser.add_argument("--seed", type=Bounded(int, 0, 2**32 - 1), default=0)
    parser.add_argument(
        "--kinds",
        nargs="+",
        choices=("plan", "reaction"),
        default=["plan", "reaction"],
        help="which jobs to time (default: both)",
    )
    parser.add_argument(
        "--no-fresh",
        action="store_true",
        help="skip the fresh-process reference rows",
    )
    args = parser.parse_args()
    modes = [("pool", False)] + ([] if args.no_fresh else [("fresh", True)])
    with tempfile.TemporaryDirectory(prefix="bench_throughput_") as tmp:
        plans = Path(tmp) / "plans"
        GenerateBench(n=args.tasks, seed=args.seed, out=plans, builtin=False)
        reactions = Path(tmp) / "reactions"
        shutil.copytree(plans, reactions)
        manifest = LoadManifest(reactions)
        manifest.tasks = manifest.tasks[: args.reaction_tasks]
        WriteManifest(reactions, manifest)
        kinds = [
            (kind, folder, variants)
            for kind, folder, variants in (
                ("plan", plans, ("plan",)),
                ("reaction", reactions, REACTIONS),
            )
            if kind in args.kinds
        ]
        rates = {
            (kind, mode, w): []
            for kind, _, _ in kinds
            for mode, _ in modes
            for w in (1, 2)
        }
        details = {key: [] for key in rates}
        control, startups = [], []
        for k in range(args.repeats):
            for kind, folder, variants in kinds:
                for mode, fresh in modes:
                    for workers in (1, 2):
                        t = JobsPerMinute(folder, workers, variants, fresh)
                        rates[kind, mode, workers].append(t.jobs_per_minute)
                        details[kind, mode, workers].append(t)
                        if not fresh:
                            startups.append(t.startup_s)
                        print(
                            f"repeat {k + 1}: {kind} {mode} {workers} "
                            f"worker(s): {t.jobs_per_minute:.1f} jobs/min, "
                            f"job {t.job_s:.2f} s, busy {t.busy:.2f}"
                            + (
                                ""
                                if fresh
                                else f" (start-up {t.startup_s:.1f} s)"
                            ),
                            flush=True,
                        )
            control.append(ControlSpeedup())
            print(f"repeat {k + 1}: CPU control {control[-1]:.2f}×", flush=True)
        timed = {
            "plan": f"{args.tasks} generated tasks' plan jobs",
            "reaction": f"{2 * len(manifest.tasks)} reaction jobs "
            f"(incapable and capable of {len(manifest.tasks)} tasks)",
        }
        print(
            f"\n{'; '.join(timed[kind] for kind, _, _ in kinds)}; "
            f"{args.repeats} repeats; jobs/min"
        )
        print(
            "| jobs | processes | 1 worker | min–max | 2 workers | min–max "
            "| 2 / 1 (≥ 1.7×) | CPU control 2 / 1 (≥ 1.9×) |"
        )
        print("|---|---|---|---|---|---|---|---|")
        control = np.asarray(control)
        c_range = f"{control.min():.2f}–{control.max():.2f}"
        for kind, _, _ in kinds:
            for mode, _ in modes:
                one = np.asarray(rates[kind, mode, 1])
                two = np.asarray(rates[kind, mode, 2])
                ratio = two / one
                print(
                    f"| {kind} | {mode} | {' | '.join(_Cell(one))} | "
                    f"{' | '.join(_Cell(two))} | {np.median(ratio):.2f}× "
                    f"({ratio.min():.2f}–{ratio.max():.2f}) | "
                    f"{np.median(control):.2f}× ({c_range}) |"
                )
        print(
            "\nWhere a second worker's time goes (median of the repeats): "
            "the jobs' own wall time (each in its process; if it grows with "
            "the workers, they slow each other down) and busy = Σ job time / "
            "(workers × elapsed) (the rest: hand-over, a worker idle at the "
            "tail)"
        )
        print(
            "| jobs | processes | job s, 1 worker | job s, 2 workers | "
            "2 / 1 | busy, 1 worker | busy, 2 workers |"
        )
        print("|---|---|---|---|---|---|---|")
        for kind, _, _ in kinds:
            for mode, _ in modes:
                one = [t.job_s for t in details[kind, mode, 1]]
                two = [t.job_s for t in details[kind, mode, 2]]
                b1 = [t.busy for t in details[kind, mode, 1]]
                b2 = [t.busy for t in details[kind, mode, 2]]
                print(
                    f"| {kind} | {mode} | {np.median(one):.2f} | "
                    f"{np.median(two):.2f} | "
                    f"{np.median(np.divide(two, one)):.2f}× | "
                    f"{np.median(b1):.2f} | {np.median(b2):.2f} |"
                )
        print(
            "\npool start-up (children started and imported, before the "
            f"clock): median {np.median(startups):.1f} s "
            f"({min(startups):.1f}–{max(startups):.1f})"
        )
        if not args.no_fresh:
            print("\npool / fresh processes, same workers (median of ratios):")
            for kind, _, _ in kinds:
                cells = []
                for w in (1, 2):
                    gain = np.asarray(rates[kind, "pool", w]) / np.asarray(
                        rates[kind, "fresh", w]
                    )
                    cells.append(f"{w} worker(s) {np.median(gain):.2f}×")
                print(f"- {kind}: {', '.join(cells)}")


if __name__ == "__main__":
    main()
