"""``incapability study``: make a user study's stimuli and questionnaire,
or analyze its answers."""

from pathlib import Path

from incapability.diagrams.cli.options import (
    TASK_HELP,
    AddRobotOption,
    AddVideoOptions,
    Bounded,
    Size,
)
from incapability.models.scenario import BuiltinTaskNames


def Add(parser):
    study = parser.add_subparsers(dest="study_command", required=True)
    q = study.add_parser(
        "make", help="videos of every condition and a questionnaire page"
    )
    q.add_argument(
        "--tasks", nargs="+", default=BuiltinTaskNames(), help=TASK_HELP
    )
    q.add_argument(
        "--conditions",
        default="expressive,repeated-failure",
        help="comma-separated, of expressive and repeated-failure "
        "(default: both; the first is the paper's attempt)",
    )
    q.add_argument("--out", required=True, help="output directory")
    q.add_argument(
        "--post-url", default=None, help="also POST the answers there"
    )
    AddVideoOptions(q)
    AddRobotOption(q)
    q = study.add_parser(
        "analyze", help="the paper-style results of downloaded answers"
    )
    q.add_argument("responses", nargs="+", help="CSV files or folders")
    q.add_argument("--out", required=True, help="output directory")
    q.add_argument(
        "--seed",
        type=Bounded(int, 0, 2**32 - 1),
        default=0,
        help="bootstrap seed",
    )


def Run(args) -> int:
    return {"make": _Make, "analyze": _Analyze}[args.study_command](args)


def _Make(args) -> int:
    from incapability.diagrams.outputs.io import WrittenTogether
    from incapability.diagrams.studies.materials import MakeStudyMaterials

    with WrittenTogether():
        page = MakeStudyMaterials(
            tasks=args.tasks,
            conditions=[c.strip() for c in args.conditions.split(",") if c],
            out=Path(args.out),
            robot=args.robot,
            fps=args.fps,
            size=Size(args.size),
            post_url=args.post_url,
            progress=lambda message: print(message, flush=True),
        )
        print(
            f"wrote {page}; open it in a browser, add ?pid=1 for participant 1"
        )
        return 0


def _Analyze(args) -> int:
    from incapability.diagrams.studies.analysis import AnalyzeResponses
    from incapability.diagrams.studies.results import WriteResults

    results = AnalyzeResponses(
        [Path(r) for r in args.responses], seed=args.seed
    )
    for path in WriteResults(results, Path(args.out)).values():
        print(f"wrote {path}")
    print((Path(args.out) / "RESULTS.md").read_text())
    return 0
