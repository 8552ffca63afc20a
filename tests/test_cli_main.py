"""The command line's words: option help in plain language with the
paper's symbol in brackets, examples, --version, and plan's directions."""

import pytest

from incapability.diagrams.cli import main as cli


def _Help(capsys, argv) -> str:
    with pytest.raises(SystemExit) as exit_:
        cli.main(argv)
    assert exit_.value.code == 0
    return " ".join(capsys.readouterr().out.split())


def test_version(capsys):
    text = _Help(capsys, ["--version"])
    assert text.startswith("incapability ") and text != "incapability"


def test_top_level_help_has_examples(capsys):
    text = _Help(capsys, ["--help"])
    assert "examples:" in text
    assert "incapability simulate lift --record" in text


def test_option_help_says_what_it_does_then_the_symbol(capsys):
    text = _Help(capsys, ["plan", "--help"])
    for words, symbol in (
        ("how the body's motion is compared", "(c_ee, c_b or c_q"),
        ("how alike two motions count", "(d_proj, d_dot or d_l2"),
        ("counts against it", "(d_proj's k)"),
        ("lets the body move farther", "(λ)"),
        ("changes no plan here", "(bias α)"),
    ):
        assert words in text and symbol in text
        assert text.index(words) < text.index(symbol)
    run = _Help(capsys, ["simulate", "--help"])
    assert "how many times the robot tries before it gives up (N)" in run
