"""``incapability sweep``: the paper's λ × α grid for one cost and
distance."""

from pathlib import Path

from incapability.diagrams.cli.options import (
    SECTION_4_DEFAULTS,
    TASK_HELP,
    AddPlanOptions,
    AddRobotOption,
    AttemptOptionsFrom,
    LoadProblems,
)


def Add(parser):
    parser.add_argument("--task", default="push", help=TASK_HELP)
    parser.add_argument("--out", required=True, help="output directory")
    AddPlanOptions(parser, defaults=SECTION_4_DEFAULTS)
    AddRobotOption(parser)


def Run(args) -> int:
    from incapability.diagrams.outputs.figures import SweepPng
    from incapability.diagrams.outputs.io import (
        WriteAtomically,
        WrittenTogether,
    )
    from incapability.diagrams.outputs.progress import Progress
    from incapability.diagrams.studies.comparison import (
        MakeSweepGrid,
        RowsToCsv,
        RowsToMarkdown,
        RunSweep,
        SweepCells,
    )

    with WrittenTogether():
        _, problems = LoadProblems([args.task], args.robot)
        ((task, problem),) = problems.items()
        options = AttemptOptionsFrom(args, defaults=SECTION_4_DEFAULTS)
        with Progress(len(SweepCells()), "sweep") as progress:
            rows = RunSweep(task, problem, base=options, progress=progress)
        out = Path(args.out)
        stem = f"sweep_{task}_{args.cost}_{args.distance}"
        WriteAtomically(out / f"{stem}.csv", RowsToCsv(rows))
        WriteAtomically(out / f"{stem}.md", RowsToMarkdown(rows))
        # Full kinematics, and the paper's fixed-base FK (footnote 3).
        WriteAtomically(
            out / f"{stem}.png", SweepPng(MakeSweepGrid(rows, "full"))
        )
        WriteAtomically(
            out / f"{stem}_fixed_base.png",
            SweepPng(MakeSweepGrid(rows, "fixed_base")),
        )
        print(RowsToMarkdown(rows))
        print(
            f"wrote {out.resolve()}/{stem}.csv, .md, .png and _fixed_base.png"
        )
        return 0
