"""``incapability plan``: plan the expressive attempt of a task."""

import sys

from incapability.diagrams.cli.exits import EXIT_FAILED
from incapability.diagrams.cli.options import (
    TASK_HELP,
    AddPlanOptions,
    AddRobotOption,
    AddSceneOffsetOption,
    AttemptOptionsFrom,
)


def Add(parser):
    parser.add_argument("task", help=TASK_HELP)
    parser.add_argument("--json", help="write the plan as JSON to this file")
    AddPlanOptions(parser)
    AddRobotOption(parser)
    AddSceneOffsetOption(parser)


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


def MotionText(d, goal) -> str:
    """A body point's motion in words: along each axis, its length, and
    its cosine with the goal's motion ``goal`` (x_d − x_f)."""
    import numpy as np

    d, goal = np.asarray(d, float), np.asarray(goal, float)
    n = float(np.linalg.norm(d))
    text = f"moves x {d[0]:+.3f}  y {d[1]:+.3f}  z {d[2]:+.3f}  ({n:.3f} m"
    if n < 1e-3:
        return text + ": still)"
    cos = float(d @ goal) / (n * float(np.linalg.norm(goal)))
    return text + f", cos {cos:+.2f})"


def Run(args) -> int:
    from incapability.diagrams.approach import PathWarnings
    from incapability.diagrams.outputs.io import WriteJson
    from incapability.diagrams.outputs.plan_json import AttemptToJson
    from incapability.diagrams.planning import AttemptProblemFor
    from incapability.diagrams.reaction import (
        AttemptOptionsFor,
        ReactionOptions,
    )
    from incapability.diagrams.scene import MakePlanningScene
    from incapability.diagrams.task_execution import MakeNominalTask
    from incapability.models.scenario import LoadScenario
    from incapability.systems.attempt_optimization import PlanAttempt

    scenario = LoadScenario(
        args.task, robot=args.robot, scene_offset=args.scene_offset
    )
    # The reaction's rule for its attempts (an open-hand push turns its
    # hand less: diagrams/reaction.py), so that plan shows what simulate
    # plays.
    attempt = AttemptOptionsFrom(args)
    options = AttemptOptionsFor(
        scenario,
        ReactionOptions(attempt=attempt, random_seed=attempt.random_seed),
    )
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    # What simulate warns of, before the plan (the attempt starts at x_f,
    # which a path that hits the scene may never reach).
    for warning in PathWarnings(
        planning_scene, nominal, scenario_name=scenario.name
    ):
        print(f"warning: {warning}", file=sys.stderr)
    problem = AttemptProblemFor(planning_scene, scenario, nominal=nominal)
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
    print(
        "  from ξ_0 to ξ_T, world frame (x forward, y left, z up), m; cos: "
        "with x_d − x_f, the motion the task needed"
    )
    for b, d in result.displacements.items():
        print(f"  {b:9s} {MotionText(d, scenario.displacement)}")
    return 0 if result.success else EXIT_FAILED
