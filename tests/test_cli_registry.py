"""The command registry (cli/registry.py): every command is one module
with ``Add`` and ``Run``, listed once, and ``--help`` lists them all."""

import argparse
import contextlib
import io

from incapability.diagrams.cli.main import MakeParser
from incapability.diagrams.cli.registry import COMMANDS


def test_every_command_is_a_module_with_add_and_run():
    names = [info.name for info in COMMANDS]
    assert len(names) == len(set(names))
    for info in COMMANDS:
        module = info.Load()
        assert callable(module.Add) and callable(module.Run), info
        assert module.__doc__, f"{info.module} has no docstring"


def test_the_parser_dispatches_to_the_command_modules_run():
    parser = MakeParser()
    (sub,) = [
        a for a in parser._actions if isinstance(a, argparse._SubParsersAction)
    ]
    assert list(sub.choices) == [info.name for info in COMMANDS]
    args = parser.parse_args(["plan", "lift", "--knots", "6"])
    assert args.run is COMMANDS[3].Load().Run and args.knots == 6
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        parser.print_help()
    for info in COMMANDS:
        assert info.summary in " ".join(out.getvalue().split())


def test_a_field_flag_sets_its_dataclass_field():
    """--knots is T + 1 and sets AttemptOptions.num_steps = T; every other
    planning flag sets the field of its name."""
    from incapability.diagrams.cli.options import AttemptOptionsFrom

    args = MakeParser().parse_args(
        ["plan", "lift", "--knots", "6", "--lam", "7", "--fixed-base-fk"]
    )
    options = AttemptOptionsFrom(args)
    assert options.num_steps == 5 and options.lam == 7.0
    assert options.fixed_base_fk
    default = AttemptOptionsFrom(MakeParser().parse_args(["plan", "lift"]))
    from incapability.systems.attempt_optimization import AttemptOptions

    assert default == AttemptOptions()


def test_the_run_flags_default_to_the_sequencers_defaults():
    from incapability.diagrams.cli.options import RunOptionsFrom
    from incapability.diagrams.reaction import ReactionOptions

    args = MakeParser().parse_args(["simulate", "lift"])
    options = RunOptionsFrom(args, ReactionOptions())
    assert options.sequencer == ReactionOptions().sequencer
    args = MakeParser().parse_args(
        ["video", "lift", "--out", "v.mp4", "--rewind-speed", "slow"]
    )
    options = RunOptionsFrom(args, ReactionOptions(), baseline="x")
    assert options.sequencer.rewind_speed == "slow"
    assert options.sequencer.baseline == "x"
