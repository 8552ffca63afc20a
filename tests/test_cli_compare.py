"""`incapability compare`'s command: every task is loaded and its problem
made before anything is planned or written; a bad one is exit 2 naming
it. (The comparison itself: test_studies_comparison.py.)"""

import pytest

from incapability.diagrams.cli.main import MakeParser, main
from incapability.diagrams.cli.options import (
    SECTION_4_DEFAULTS,
    SECTION_4_FLAGS,
    AttemptOptionsFrom,
)
from incapability.models.scenario import BuiltinTaskNames


def test_a_task_it_cannot_load_is_exit_2_and_nothing_written(tmp_path, capsys):
    out = tmp_path / "compare"
    assert (
        main(["compare", "--tasks", "lift", "no_such_task", "--out", str(out)])
        == 2
    )
    assert "no_such_task" in capsys.readouterr().err
    assert not out.exists()


def test_the_defaults_are_every_task_both_kinematics_section_4s_options():
    args = MakeParser().parse_args(["compare", "--out", "x"])
    assert args.tasks == BuiltinTaskNames()
    assert args.kinematics == "both"
    options = AttemptOptionsFrom(
        args, defaults=SECTION_4_DEFAULTS, flags=SECTION_4_FLAGS
    )
    # Section 4 plans without the reaction's orientation tolerance.
    assert options == SECTION_4_DEFAULTS
    assert options.orientation_tolerance is None


def test_out_is_required(capsys):
    with pytest.raises(SystemExit) as e:
        main(["compare", "--tasks", "lift"])
    assert e.value.code == 2 and "--out" in capsys.readouterr().err
