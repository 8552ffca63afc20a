"""``incapability tasks``: the built-in tasks, and with ``--strength`` the
arm's static force toward x_d at x_f."""

from incapability.diagrams.cli.options import AddRobotOption


def Add(parser):
    AddRobotOption(parser)
    parser.add_argument(
        "--strength",
        action="store_true",
        help="also print the arm's static force toward x_d at x_f",
    )


def Run(args) -> int:
    from incapability.models.scenario import BuiltinTaskNames, LoadScenario

    if args.strength:
        from incapability.diagrams.scene import TaskStrength

    for name in BuiltinTaskNames():
        s = LoadScenario(name, robot=args.robot)
        base = "base moves" if s.base_free else "base fixed"
        line = f"{name:14s} tries to {s.attempt}; fails: {s.reason}; {base}"
        if args.strength:
            line += f"; arm force toward x_d at x_f ≤ {TaskStrength(s):.0f} N"
        print(line)
    return 0
