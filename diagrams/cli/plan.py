"""``incapability plan``: plan the expressive attempt of a task."""

from incapability.diagrams.cli.exits import EXIT_FAILED
from incapability.diagrams.cli.options import (
    TASK_HELP,
    AddPlanOptions,
    AddRobotOption,
    AttemptOptionsFrom,
)


def Add(parser):
    parser.add_argument("task", help=TASK_HELP)
    parser.add_argument("--json", help="write the plan as JSON to this file")
    AddPlanOptions(parser)
    AddRobotOption(parser)


def CandidateSummary(result, options) -> str:
    """What happened to the ξ_0 candidates, in words."""
    text = (
        f"{result.seeds_tried} ξ_0 candidate(s) at x_f, "
        f"{result.seeds_stage1} passed stage 1, "
        f"{result.seeds_refined} refined, {result.seeds_succeeded} solved"
    )
    if result.success and not options.refine_all_candidates:
        text += " (the best-ranked that solves wins; the rest are not tried)"
    return text


def Run(args) -> int:
    from incapability.diagrams.outputs.io import WriteJson
    from incapability.diagrams.outputs.plan_json import AttemptToJson
    from incapability.diagrams.planning import MakeAttemptProblem
    from incapability.models.scenario import LoadScenario
    from incapability.systems.attempt_optimization import PlanAttempt

    scenario = LoadScenario(args.task, robot=args.robot)
    options = AttemptOptionsFrom(args)
    problem = MakeAttemptProblem(scenario)
    result = PlanAttempt(problem, options)
    if args.json:
        path = WriteJson(
            args.json, AttemptToJson(scenario, problem, options, result)
        )
        print(f"wrote {path}")
    print(
        f"{scenario.name}: {result.status}; objective {result.objective:.4f}; "
        f"{CandidateSummary(result, options)}; {result.solve_time_s:.3f} s"
    )
    if result.weakness:
        print(f"  weak: {result.weakness}")
    for b, d in result.displacements.items():
        print(f"  {b:9s} moves {d[0]:+.3f} {d[1]:+.3f} {d[2]:+.3f} m")
    return 0 if result.success else EXIT_FAILED
