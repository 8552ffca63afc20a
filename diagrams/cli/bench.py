"""`incapability bench`: generate, run and report a benchmark of generated
incompletable tasks (issue 14).

    incapability bench generate --n 500 --seed 0 --out bench/
    incapability bench run bench/ --workers 2
    incapability bench report bench/ --out bench/report

Errors, signals and exit codes as for every command (``exits``).
"""

import sys

from incapability.diagrams.bench.results import VARIANTS
from incapability.diagrams.cli.options import AddRobotOption, Bounded


def _Stderr(message: str):
    print(message, file=sys.stderr, flush=True)


def _Generate(args) -> int:
    from incapability.diagrams.bench.generate import GenerateBench

    manifest = GenerateBench(
        n=args.n,
        seed=args.seed,
        out=args.out,
        robot=args.robot,
        builtin=not args.no_builtin,
        progress=_Stderr if args.verbose else None,
    )
    unreachable = sum(not t.reachable for t in manifest.tasks)
    draws = sum(t.draws for t in manifest.tasks)
    print(
        f"wrote {len(manifest.tasks)} tasks ({args.n} generated in {draws} "
        f"draws, {unreachable} unreachable) to {args.out}"
    )
    return 0


def _RunJobs(args) -> int:
    from incapability.diagrams.bench.runner import RunBench

    variants = ("plan",) if args.only_plan else tuple(args.variants)
    summary = RunBench(
        args.folder,
        workers=args.workers,
        scheduler=args.scheduler,
        timeout=args.timeout,
        variants=variants,
        reaction_sample=args.reaction_sample,
        families=args.families,
        retry_failed=args.retry_failed,
        progress=_Stderr,
    )
    print(
        f"{summary.ran} jobs run ({summary.failed} failed), "
        f"{summary.skipped} already done, in {summary.wall_time_s:.1f} s; "
        f"wrote {summary.csv}"
    )
    return 0


def _Report(args) -> int:
    from incapability.diagrams.bench.report import MakeBenchReport

    path = MakeBenchReport(args.folder, args.out, against=args.against)
    print(path.read_text(encoding="utf-8").split("## Per family")[0])
    print(f"wrote {path}")
    return 0


def Run(args) -> int:
    return {"generate": _Generate, "run": _RunJobs, "report": _Report}[
        args.bench_command
    ](args)


def Add(parser):
    bench = parser.add_subparsers(dest="bench_command", required=True)

    q = bench.add_parser("generate", help="write a folder of generated tasks")
    q.add_argument(
        "--n",
        type=Bounded(int, 0, 100000),
        default=500,
        help="number of generated tasks (default 500)",
    )
    q.add_argument(
        "--seed",
        type=Bounded(int, 0, 2**32 - 1),
        default=0,
        help="random seed (default 0)",
    )
    AddRobotOption(q, default="pr2_like")
    q.add_argument("--out", required=True, help="the bench folder to write")
    q.add_argument(
        "--no-builtin",
        action="store_true",
        help="leave out the five built-in tasks",
    )
    q.add_argument(
        "--verbose", action="store_true", help="a line per task to stderr"
    )

    q = bench.add_parser("run", help="plan and simulate every task")
    q.add_argument("folder", help="a folder from `bench generate`")
    q.add_argument(
        "--workers",
        type=Bounded(int, 1, 256),
        default=1,
        help="local worker processes (default 1)",
    )
    q.add_argument(
        "--scheduler",
        default=None,
        metavar="tcp://HOST:PORT",
        help="run the jobs on this Dask distributed scheduler instead",
    )
    q.add_argument(
        "--timeout",
        type=Bounded(float, 1.0, 86400.0),
        default=600.0,
        help="per-job timeout, s (default 600)",
    )
    q.add_argument(
        "--only-plan",
        action="store_true",
        help="only the plans (no reaction runs)",
    )
    q.add_argument(
        "--variants",
        nargs="+",
        choices=VARIANTS,
        default=list(VARIANTS),
        help="which jobs to run per task (default: all three)",
    )
    q.add_argument(
        "--families",
        nargs="+",
        default=None,
        metavar="FAMILY",
        help="only the tasks of these families (builtin: the built-in "
        "tasks; default: all)",
    )
    q.add_argument(
        "--reaction-sample",
        type=Bounded(int, 0, 100000),
        default=None,
        metavar="N",
        help="simulate the reactions of a seeded random N generated tasks "
        "(and the built-in ones) only; plans run for all",
    )
    q.add_argument(
        "--retry-failed",
        action="store_true",
        help="run failed, timed-out and crashed jobs again",
    )

    q = bench.add_parser("report", help="rates, plots and worst cases")
    q.add_argument("folder", help="a folder from `bench run`")
    q.add_argument(
        "--against",
        default=None,
        metavar="FOLDER",
        help="compare with another bench folder's results",
    )
    q.add_argument("--out", required=True, help="output directory")
