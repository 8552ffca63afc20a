"""``incapability compare``: every cost × distance on tasks, the paper's
Section 4 comparison."""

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
from incapability.models.scenario import BuiltinTaskNames


def Add(parser):
    parser.add_argument(
        "--tasks", nargs="+", default=BuiltinTaskNames(), help=TASK_HELP
    )
    parser.add_argument("--out", required=True, help="output directory")
    AddPlanOptions(parser, defaults=SECTION_4_DEFAULTS, flags=SECTION_4_FLAGS)
    AddKinematicsOption(parser)
    AddRobotOption(parser)


def Run(args) -> int:
    from incapability.diagrams.outputs.figures import AttemptGridPng
    from incapability.diagrams.outputs.io import (
        WriteAtomically,
        WrittenTogether,
    )
    from incapability.diagrams.outputs.progress import Progress
    from incapability.diagrams.studies.comparison import (
        ComparisonCells,
        ComparisonMarkdown,
        RowsToCsv,
        RunComparison,
    )
    from incapability.systems.attempt_optimization import COSTS
    from incapability.systems.similarity import DISTANCES

    with WrittenTogether():
        _, problems = LoadProblems(args.tasks, args.robot)
        options = AttemptOptionsFrom(
            args, defaults=SECTION_4_DEFAULTS, flags=SECTION_4_FLAGS
        )
        kinematics = KINEMATICS_CHOICES[args.kinematics]
        cells = ComparisonCells(problems, kinematics)
        with Progress(len(cells), "compare") as progress:
            rows, results = RunComparison(
                problems,
                base=options,
                progress=progress,
                kinematics=kinematics,
            )
        out = Path(args.out)
        WriteAtomically(out / "comparison.csv", RowsToCsv(rows))
        md = ComparisonMarkdown(rows, results, problems)
        WriteAtomically(out / "comparison.md", md)
        for task, problem in problems.items():
            png = AttemptGridPng(
                problem.planning_scene.robot,
                results,
                task,
                problem.target,
                problem.x_d,
                COSTS,
                DISTANCES,
            )
            WriteAtomically(out / f"{task}.png", png)
        print(md)
        print(f"wrote {out.resolve()}/comparison.csv, comparison.md and PNGs")
        return 0
