"""``incapability sweep``: the paper's λ × α grid for one cost and
distance."""

from pathlib import Path

from incapability.diagrams.cli.options import (
    KINEMATICS_CHOICES,
    SECTION_4_DEFAULTS,
    SECTION_4_FLAGS,
    TASK_HELP,
    AddKinematicsOption,
    AddPlanOptions,
    AddRobotOption,
    AttemptOptionsFrom,
    LoadProblems,
)


def Add(parser):
    parser.add_argument("--task", default="push", help=TASK_HELP)
    parser.add_argument("--out", required=True, help="output directory")
    AddPlanOptions(parser, defaults=SECTION_4_DEFAULTS, flags=SECTION_4_FLAGS)
    AddKinematicsOption(parser)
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
        options = AttemptOptionsFrom(
            args, defaults=SECTION_4_DEFAULTS, flags=SECTION_4_FLAGS
        )
        kinematics = KINEMATICS_CHOICES[args.kinematics]
        with Progress(len(SweepCells(kinematics)), "sweep") as progress:
            rows = RunSweep(
                task,
                problem,
                base=options,
                progress=progress,
                kinematics=kinematics,
            )
        out = Path(args.out)
        stem = f"sweep_{task}_{args.cost}_{args.distance}"
        WriteAtomically(out / f"{stem}.csv", RowsToCsv(rows))
        WriteAtomically(out / f"{stem}.md", RowsToMarkdown(rows))
        # One figure per setting: full kinematics in {stem}.png, the
        # paper's fixed-base FK (footnote 3) in {stem}_fixed_base.png.
        written = []
        for kin in kinematics:
            name = f"{stem}.png" if kin == "full" else f"{stem}_{kin}.png"
            WriteAtomically(out / name, SweepPng(MakeSweepGrid(rows, kin)))
            written.append(name)
        print(RowsToMarkdown(rows))
        print(
            f"wrote {out.resolve()}/{stem}.csv, {stem}.md and "
            + ", ".join(written)
        )
        return 0
