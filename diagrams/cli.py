"""incapability: robots that express their incapability (Kwon, Huang and
Dragan, HRI 2018), simulated in Drake."""

import argparse
import logging
import sys

from incapability.models.scenario import (
    BuiltinTaskNames,
    LoadScenario,
    ScenarioError,
)

# Exit code for bad input (usage errors and malformed scenarios).
EXIT_USAGE = 2


def _Tasks(args) -> int:
    for name in BuiltinTaskNames():
        s = LoadScenario(name)
        base = "base moves" if s.base_free else "base fixed"
        print(f"{name:14s} tries to {s.attempt}; fails: {s.reason}; {base}")
    return 0


def _Show(args) -> int:
    from pydrake.geometry import Meshcat

    from incapability.diagrams.io import WriteTextAtomically
    from incapability.diagrams.show import RecordTaskPoses

    scenario = LoadScenario(args.task)
    meshcat = Meshcat()
    RecordTaskPoses(scenario, meshcat)
    path = WriteTextAtomically(args.html, meshcat.StaticHtml())
    print(f"wrote {path}")
    return 0


def MakeParser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="incapability", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("tasks", help="list the built-in tasks")
    p.set_defaults(run=_Tasks)
    p = sub.add_parser(
        "show", help="write a Meshcat HTML of a task's scene and poses"
    )
    p.add_argument("task", help="a built-in task name or a scenario YAML")
    p.add_argument("--html", required=True, help="output HTML file")
    p.set_defaults(run=_Show)
    return parser


def main(argv=None) -> int:
    logging.basicConfig(level=logging.INFO, format="%(levelname)s %(message)s")
    args = MakeParser().parse_args(argv)
    try:
        return args.run(args)
    except ScenarioError as e:
        print(f"incapability: error: {e}", file=sys.stderr)
        return EXIT_USAGE


if __name__ == "__main__":
    sys.exit(main())
