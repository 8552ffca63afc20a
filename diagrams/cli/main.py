"""incapability: robots that express their incapability (Kwon, Huang and
Dragan, HRI 2018), simulated in Drake."""

import argparse
import logging
import sys

from incapability.diagrams.cli.exits import CommandRun
from incapability.diagrams.cli.options import FinishParser
from incapability.diagrams.cli.registry import COMMANDS


def MakeParser() -> argparse.ArgumentParser:
    """The parser of every command in ``registry.COMMANDS``: each module's
    ``Add(parser)`` declares its arguments, and ``args.run`` is its
    ``Run``."""
    parser = argparse.ArgumentParser(prog="incapability", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    for info in COMMANDS:
        command = info.Load()
        p = sub.add_parser(info.name, help=info.summary)
        p.set_defaults(run=command.Run)
        command.Add(p)
    FinishParser(parser)
    return parser


def main(argv=None) -> int:
    logging.basicConfig(
        level=logging.WARNING, format="%(levelname)s %(message)s"
    )
    args = MakeParser().parse_args(argv)
    args.command_run = CommandRun()
    return args.command_run.Run(args)


if __name__ == "__main__":
    sys.exit(main())
