"""`incapability sweep`'s command: one task (push by default), refused
with exit 2 naming it before anything is planned or written when it
cannot be loaded. (The sweep itself: test_studies_comparison.py and
test_outputs_figures.py.)"""

import pytest

from incapability.diagrams.cli.main import MakeParser, main


def test_a_task_it_cannot_load_is_exit_2_and_nothing_written(tmp_path, capsys):
    out = tmp_path / "sweep"
    assert main(["sweep", "--task", "no_such_task", "--out", str(out)]) == 2
    assert "no_such_task" in capsys.readouterr().err
    assert not out.exists()


def test_the_default_task_is_push():
    assert MakeParser().parse_args(["sweep", "--out", "x"]).task == "push"


def test_one_task_only(capsys):
    with pytest.raises(SystemExit) as e:
        main(["sweep", "--task", "lift", "push", "--out", "x"])
    assert (
        e.value.code == 2
        and "unrecognized arguments: push" in capsys.readouterr().err
    )
