"""Every numeric option of the command line is finite and in a stated
range; anything else is a usage error (exit 2) that names the option and
the range. A property-based test over all of them, without running a
command (argparse alone decides)."""

import argparse
import contextlib
import io
import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from incapability.diagrams.cli.main import MakeParser
from incapability.diagrams.cli.options import Bounded

# (command prefix, option): every numeric option of every command.
NUMERIC = [
    *(
        (prefix, option)
        for prefix in (
            ["plan", "lift"],
            ["compare", "--out", "c"],
            ["sweep", "--out", "s"],
        )
        for option in (
            "--k",
            "--lam",
            "--alpha",
            "--knots",
            "--seeds",
            "--orientation-tolerance",
        )
    ),
    (["plan", "lift"], "--scene-offset"),
    (["show", "lift", "--html", "x"], "--scene-offset"),
    (["simulate", "lift"], "--scene-offset"),
    (["simulate", "lift"], "--repetitions"),
    (["simulate", "lift"], "--give-way"),
    (["simulate", "lift"], "--port"),
    (["video", "lift", "--out", "x.mp4"], "--fps"),
    (["video", "lift", "--out", "x.mp4"], "--repetitions"),
    (["video", "lift", "--out", "x.mp4"], "--workers"),
    (["study", "make", "--out", "s"], "--fps"),
    (["study", "make", "--out", "s"], "--jobs"),
    (["study", "analyze", "r.csv", "--out", "s"], "--seed"),
    (["study", "serve", "s"], "--port"),
    (["bench", "generate", "--out", "b"], "--n"),
    (["bench", "generate", "--out", "b"], "--seed"),
    (["bench", "run", "b"], "--workers"),
    (["bench", "run", "b"], "--timeout"),
    (["bench", "run", "b"], "--reaction-sample"),
]


def _Numeric(parser, prefix, option):
    """The option's argparse action (its type and dest)."""
    sub = parser
    for word in prefix:
        actions = [
            a for a in sub._actions if isinstance(a, argparse._SubParsersAction)
        ]
        if not actions or word not in actions[0].choices:
            break
        sub = actions[0].choices[word]
    return next(a for a in sub._actions if option in a.option_strings)


def _Parse(argv):
    """(args or None, stderr)."""
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        try:
            return MakeParser().parse_args(argv), err.getvalue()
        except SystemExit as e:
            assert e.code == 2, (argv, e.code)
            return None, err.getvalue()


@pytest.mark.parametrize("prefix, option", NUMERIC)
@pytest.mark.parametrize("text", ["nan", "inf", "-inf", "1e400", "x", ""])
def test_non_finite_and_garbage_are_usage_errors(prefix, option, text):
    args, err = _Parse([*prefix, option, text])
    assert args is None
    assert option in err and "expected" in err


@pytest.mark.parametrize("prefix, option", NUMERIC)
def test_every_numeric_option_is_bounded(prefix, option):
    action = _Numeric(MakeParser(), prefix, option)
    assert action.type.__qualname__.startswith("Bounded")
    # The default is within the range.
    if action.default is not None:
        assert action.type(str(action.default)) == action.default


@settings(max_examples=250, deadline=None)
@given(
    case=st.sampled_from(NUMERIC),
    value=st.one_of(
        st.floats(allow_nan=True, allow_infinity=True),
        st.integers(min_value=-(10**30), max_value=10**30),
        st.text(max_size=12),
    ),
)
def test_any_value_parses_in_range_or_exits_2(case, value):
    prefix, option = case
    args, err = _Parse([*prefix, option, str(value)])
    if args is None:
        assert option in err
        return
    parsed = getattr(args, option.lstrip("-").replace("-", "_"))
    assert math.isfinite(parsed)


def test_bounded_by_hand():
    k = Bounded(float, 1.0, 20.0)
    assert k("3") == 3.0 and k("20") == 20.0
    for bad in ("0.5", "21", "nan"):
        with pytest.raises(argparse.ArgumentTypeError, match=r"\[1.0, 20.0\]"):
            k(bad)
    knots = Bounded(int, 2, 200)
    with pytest.raises(argparse.ArgumentTypeError, match="an integer"):
        knots("2.5")
    assert knots("10000"[:3]) == 100


def _AllOptions(parser, prefix=()):
    """(command words, action) of every option of every command."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for word, child in action.choices.items():
                yield from _AllOptions(child, (*prefix, word))
        elif action.option_strings:
            yield prefix, action


def test_the_list_above_is_every_numeric_option():
    """An option with a numeric default or a Bounded type is in NUMERIC (so
    a new numeric option cannot slip past the tests above)."""
    listed = {(prefix[0], option) for prefix, option in NUMERIC}
    listed |= {
        (" ".join(prefix[:2]), option)
        for prefix, option in NUMERIC
        if prefix[0] in ("study", "bench")
    }
    for prefix, action in _AllOptions(MakeParser()):
        numeric = isinstance(action.default, (int, float)) and not isinstance(
            action.default, bool
        )
        bounded = getattr(action.type, "__qualname__", "").startswith("Bounded")
        if numeric or bounded:
            command = (
                " ".join(prefix)
                if prefix[0] in ("study", "bench")
                else prefix[0]
            )
            assert (command, action.option_strings[-1]) in listed, (
                prefix,
                action.option_strings,
            )


def test_every_help_shows_the_defaults():
    """Each option with a default that means something says it in --help
    (issue: λ = 20, k = 3, … were invisible): the formatter appends it,
    or the option's own help states it."""
    for prefix, action in _AllOptions(MakeParser()):
        if action.default in (None, False, argparse.SUPPRESS):
            continue
        parser = MakeParser()
        for word in prefix:
            sub = next(
                a
                for a in parser._actions
                if isinstance(a, argparse._SubParsersAction)
            )
            parser = sub.choices[word]
        text = parser._get_formatter()._get_help_string(action)
        assert "default" in text, (prefix, action.option_strings, text)
        out = io.StringIO()
        parser.print_help(out)
        assert " ".join(text.split()[:3]) in " ".join(out.getvalue().split())
