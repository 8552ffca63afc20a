"""``incapability report``: the paper's results reproduced in simulation,
every table and figure in one REPORT.md."""

from pathlib import Path

from incapability.diagrams.cli.options import AddRobotOption


def Add(parser):
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument(
        "--quick", action="store_true", help="a reduced version (lift, push)"
    )
    AddRobotOption(parser)


def Run(args) -> int:
    from incapability.diagrams.outputs.io import WrittenTogether
    from incapability.diagrams.outputs.progress import Progress
    from incapability.diagrams.studies.report import MakeReport, ReportSteps

    with WrittenTogether():
        with Progress(ReportSteps(args.quick), "report") as progress:
            path = MakeReport(
                Path(args.out),
                quick=args.quick,
                progress=progress,
                robot=args.robot,
            )
        print(f"wrote {path}")
        return 0
