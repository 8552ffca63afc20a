"""``incapability tasks``: the built-in tasks, and with ``--strength`` the
arm's statics at x_f: whether it holds itself against gravity (its
counterbalance included) and its static force toward x_d."""

from incapability.diagrams.cli.options import AddRobotOption


def Add(parser):
    AddRobotOption(parser)
    parser.add_argument(
        "--strength",
        action="store_true",
        help="also print whether the arm holds itself at x_f and its "
        "static force toward x_d there",
    )


def Run(args) -> int:
    """Every task is listed; with --strength, a task that cannot be set up
    for the robot says why on its line, and the command exits 1 at the end
    (2 for a malformed robot description, which no task can use)."""
    from incapability.models.robot import RobotConfigError
    from incapability.models.scenario import (
        BuiltinTaskNames,
        LoadScenario,
        ScenarioError,
    )

    if args.strength:
        from incapability.diagrams.scene import TaskStatics

    failed = 0
    for name in BuiltinTaskNames():
        s = LoadScenario(name, robot=args.robot)
        base = "base moves" if s.base_free else "base fixed"
        line = f"{name:14s} tries to {s.attempt}; fails: {s.reason}; {base}"
        if args.strength:
            try:
                statics = TaskStatics(s)
                line += f"; {statics.Describe()}"
                failed += not statics.holds()
            except RobotConfigError:
                raise
            except ScenarioError as e:
                line += f"; cannot be set up: {e}"
                failed += 1
        print(line, flush=True)
    return 1 if failed else 0
