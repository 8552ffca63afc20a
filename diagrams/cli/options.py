"""What several commands share: numeric option types, output paths, the
help formatter, and the flags that set fields of the option dataclasses.

A flag that sets a dataclass field is declared once, as a ``FieldFlag``:
its default is read from the dataclass (``AttemptOptions``,
``SequencerOptions``), and ``Apply`` writes the parsed value back into a
copy of it, so that ``--help`` and the code cannot drift apart.
"""

import argparse
import dataclasses as dc
import math
from collections.abc import Callable
from typing import Any

from incapability.models import InputError
from incapability.systems.attempt_optimization import (
    COSTS,
    SOLVERS,
    AttemptOptions,
)
from incapability.systems.similarity import DISTANCES
from incapability.systems.task_sequencing import BASELINES, SequencerOptions
from incapability.systems.timing import SPEED_NAMES

# What a task argument may be, for every command that takes one.
TASK_HELP = "a built-in task name or a scenario YAML file"


def Bounded(kind, lo, hi):
    """An argparse type: a finite ``kind`` (int or float) in [lo, hi]; the
    message names the range. Every numeric option goes through it (NaN,
    inf and sizes that would exhaust memory are usage errors)."""

    def Parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected {'an integer' if kind is int else 'a number'} "
                f"in [{lo}, {hi}], got {text!r}"
            ) from None
        if not (math.isfinite(value) and lo <= value <= hi):
            raise argparse.ArgumentTypeError(
                f"expected a value in [{lo}, {hi}], got {text}"
            )
        return value

    Parse.__name__ = kind.__name__
    return Parse


def _Same(value):
    return value


@dc.dataclass(frozen=True)
class FieldFlag:
    """A command-line flag that sets one field of an options dataclass."""

    # The dataclass field it sets (also the argparse dest).
    field: str
    # The flag, e.g. "--knots".
    flag: str
    # What it does; the formatter appends the default.
    help: str
    # An argparse type (a Bounded for numbers); None for choices and flags.
    type: Callable[[str], Any] | None = None
    # The allowed values of a string field.
    choices: tuple[str, ...] | None = None
    # A boolean field set by the flag's presence.
    store_true: bool = False
    # The metavar shown in --help.
    metavar: str | None = None
    # The flag's value from the field's (e.g. knots = num_steps + 1), and
    # back.
    from_field: Callable[[Any], Any] = _Same
    to_field: Callable[[Any], Any] = _Same

    @property
    def dest(self) -> str:
        """The argparse attribute: the flag's name (``args.knots``)."""
        return self.flag.lstrip("-").replace("-", "_")

    def AddTo(self, parser, defaults):
        """Adds the flag to ``parser`` with the default of ``defaults``."""
        default = self.from_field(getattr(defaults, self.field))
        if self.store_true:
            parser.add_argument(
                self.flag, action="store_true", default=default, help=self.help
            )
            return
        parser.add_argument(
            self.flag,
            type=self.type,
            choices=self.choices,
            default=default,
            metavar=self.metavar,
            help=self.help + (" (default: none)" if default is None else ""),
        )


def AddFlags(parser, flags, defaults):
    for flag in flags:
        flag.AddTo(parser, defaults)


def Apply(flags, args, defaults):
    """A copy of ``defaults`` with every field of ``flags`` from ``args``."""
    return dc.replace(
        defaults,
        **{f.field: f.to_field(getattr(args, f.dest)) for f in flags},
    )


def OutputPathArg(text: str) -> str:
    """An argparse type for an output path: not empty (an empty path would
    silently write into the current folder, or nothing at all)."""
    if not text.strip() or "\0" in text:
        raise argparse.ArgumentTypeError(
            f"expected a file or folder path, got {text!r}"
        )
    return text


# Options that name a file or folder to write.
OUTPUT_OPTIONS = ("--out", "--json", "--log", "--record", "--html")


class DefaultsHelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Appends each option's default to its help, unless the help already
    says it or there is none to say (a flag, a required option); keeps the
    line breaks of descriptions and epilogs (the examples)."""

    def _get_help_string(self, action):
        text = action.help or ""
        default = action.default
        if (
            action.option_strings
            and default not in (None, False, argparse.SUPPRESS)
            and "default" not in text
        ):
            shown = " ".join(default) if isinstance(default, list) else default
            text += f" (default: {shown})"
        return text


def FinishParser(parser: argparse.ArgumentParser):
    """Gives every command the same treatment: output paths are checked
    (OutputPathArg) and every --help shows the defaults."""
    parser.formatter_class = DefaultsHelpFormatter
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for child in action.choices.values():
                FinishParser(child)
            continue
        if set(action.option_strings) & set(OUTPUT_OPTIONS):
            action.type = OutputPathArg
        if action.help is None and action.default not in (None, False):
            action.help = action.dest.replace("_", " ")


def AddRobotOption(p, *, default=None):
    p.add_argument(
        "--robot",
        default=default,
        metavar="NAME|FILE",
        help="a built-in robot (see `incapability robots`) or a robot YAML "
        "file" + ("" if default else "; default: the scenario's robot"),
    )


def AddSceneOffsetOption(p):
    p.add_argument(
        "--scene-offset",
        type=Bounded(float, -10.0, 10.0),
        nargs=3,
        default=None,
        metavar=("X", "Y", "Z"),
        help="place the task's scene (and x_f, x_d) this far from where the "
        "scenario puts it, m, world frame (over the scenario's "
        "scene_offset): for an arm of another reach",
    )


def AddCameraOption(p):
    from incapability.diagrams.outputs.camera import VIEWS, ParseCameraView

    p.add_argument(
        "--camera",
        type=ParseCameraView,
        default=ParseCameraView("task"),
        metavar="VIEW",
        help=f"the view: one of {', '.join(VIEWS)} or an eye:target pair "
        "EX,EY,EZ:TX,TY,TZ in m (default: task, framed on x_f, x_d and "
        "the robot)",
    )


def Size(text: str) -> tuple[int, int]:
    """WIDTHxHEIGHT of a video: even numbers from 16 to 3840 (4K)."""
    try:
        width, height = (int(v) for v in text.lower().split("x"))
    except ValueError:
        width = height = None
    if width is None or not all(
        16 <= v <= 3840 and v % 2 == 0 for v in (width, height)
    ):
        raise InputError(
            f"--size {text!r}: expected WIDTHxHEIGHT, even numbers from 16 "
            "to 3840, e.g. 1280x720"
        )
    return width, height


def AddVideoOptions(p):
    """The frame rate and size of rendered videos (video, study make)."""
    p.add_argument(
        "--fps",
        type=Bounded(float, 1.0, 240.0),
        default=30.0,
        help="frames per second",
    )
    p.add_argument("--size", default="1280x720", help="WIDTHxHEIGHT")


# The attempt's options (AttemptOptions), for plan, compare and sweep.
PLAN_FLAGS = (
    FieldFlag(
        "cost",
        "--cost",
        "how the body's motion is compared with the motion to the goal: "
        "the end-effector's motion carried by base, shoulder and elbow, "
        "those body points alone, or the joints (c_ee, c_b or c_q; "
        "Sec. 3)",
        choices=COSTS,
    ),
    FieldFlag(
        "distance",
        "--distance",
        "how alike two motions count: by their directions' cosine "
        "raised to k, by their dot product, or by the distance between "
        "them (d_proj, d_dot or d_l2; Sec. 3)",
        choices=DISTANCES,
    ),
    FieldFlag(
        "k",
        "--k",
        "how strongly a motion off the goal's direction counts against it; "
        "larger keeps the body closer to that direction (d_proj's k)",
        type=Bounded(float, 1.0, 20.0),
    ),
    FieldFlag(
        "lam",
        "--lam",
        "how much larger motion is worth over smoothness: larger lets the "
        "body move farther (λ)",
        type=Bounded(float, 1e-6, 1e6),
    ),
    FieldFlag(
        "alpha",
        "--alpha",
        "a constant added to the objective; it changes no plan here, as "
        "the README explains (bias α)",
        type=Bounded(float, -1e6, 1e6),
    ),
    FieldFlag(
        "num_steps",
        "--knots",
        "how many poses the attempt passes through (knots, T + 1)",
        type=Bounded(int, 2, 200),
        from_field=lambda steps: steps + 1,
        to_field=lambda knots: knots - 1,
    ),
    FieldFlag(
        "num_seeds",
        "--seeds",
        "how many other starting poses with the hand at x_f are tried "
        "(IK seeds for ξ_0 candidates)",
        type=Bounded(int, 0, 64),
    ),
    FieldFlag(
        "fixed_base_fk",
        "--fixed-base-fk",
        "compare the shoulder's and elbow's motion as if the base stayed "
        "where the attempt starts (ξ_0; paper fn. 3)",
        store_true=True,
    ),
    FieldFlag(
        "orientation_tolerance",
        "--orientation-tolerance",
        "how far the hand may turn from ξ_0, rad (π or none: the position "
        "only, as in the paper's Eq. 1)",
        type=Bounded(float, 1e-4, math.pi),
        metavar="RAD",
    ),
    FieldFlag(
        "solver", "--solver", "nonlinear solver of the attempt", choices=SOLVERS
    ),
)

# The defaults of the paper's Section 4 comparisons (compare, sweep),
# whose Eq. 1 constrains the hand's position only.
SECTION_4_DEFAULTS = dc.replace(AttemptOptions(), orientation_tolerance=None)


# The defaults of plan and the reaction.
PLAN_DEFAULTS = AttemptOptions()


# compare and sweep choose the kinematics with --kinematics instead of
# --fixed-base-fk (AddKinematicsOption).
SECTION_4_FLAGS = tuple(f for f in PLAN_FLAGS if f.field != "fixed_base_fk")


def AddPlanOptions(p, *, defaults=PLAN_DEFAULTS, flags=PLAN_FLAGS):
    AddFlags(p, flags, defaults)


def AttemptOptionsFrom(
    args, *, defaults=PLAN_DEFAULTS, flags=PLAN_FLAGS
) -> AttemptOptions:
    return Apply(flags, args, defaults)


# --kinematics of compare and sweep: the settings (studies.comparison's
# KINEMATICS names) each choice plans.
KINEMATICS_CHOICES = {
    "full": ("full",),
    "fixed-base": ("fixed_base",),
    "both": ("full", "fixed_base"),
}


def AddKinematicsOption(p):
    p.add_argument(
        "--kinematics",
        choices=list(KINEMATICS_CHOICES),
        default="both",
        help="how the cost sees the shoulder and elbow move: full (the "
        "whole robot, the base's motion included), fixed-base (as if the "
        "base stayed where the attempt starts, as the paper computes them, "
        "its footnote 3), or both, side by side",
    )


# The reaction's timing and repetition (SequencerOptions), for simulate
# and video.
RUN_FLAGS = (
    FieldFlag(
        "baseline",
        "--baseline",
        "play the repeated-failure baseline instead of the attempt",
        choices=BASELINES,
    ),
    FieldFlag(
        "repetitions",
        "--repetitions",
        "how many times the robot tries before it gives up (N)",
        type=Bounded(int, 1, 100),
    ),
    FieldFlag(
        "attempt_speed",
        "--attempt-speed",
        "how fast each try moves (the paper's Fast is twice Moderate)",
        choices=SPEED_NAMES,
    ),
    FieldFlag(
        "rewind_speed",
        "--rewind-speed",
        "how fast the robot moves back before it tries again",
        choices=SPEED_NAMES,
    ),
)


def AddRunOptions(p):
    """The options of a reaction run that simulate and video share."""
    p.add_argument("--capable", action="store_true", help="the capable variant")
    AddFlags(p, RUN_FLAGS, SequencerOptions())


def RunOptionsFrom(args, defaults, **sequencer):
    """``defaults`` (ReactionOptions) with the sequencer options of
    AddRunOptions, then ``sequencer``'s fields."""
    return dc.replace(
        defaults,
        sequencer=dc.replace(
            Apply(RUN_FLAGS, args, defaults.sequencer), **sequencer
        ),
    )


def LoadProblems(names, robot):
    """The scenarios and attempt problems of the tasks ``names`` (compare,
    sweep); an error in one names the task (and its file) it comes from."""
    from incapability.diagrams.planning import MakeAttemptProblem
    from incapability.models.scenario import LoadScenario

    scenarios, problems = {}, {}
    for name in names:
        try:
            s = LoadScenario(name, robot=robot)
            problems[s.name] = MakeAttemptProblem(s)
        except InputError as e:
            file = name.partition(":")[0]
            if file in str(e):
                raise
            raise type(e)(f"{name}: {e}") from None
        scenarios[name] = s
    return scenarios, problems
