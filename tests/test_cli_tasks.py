"""`incapability tasks`: a line per built-in task (what it tries, why it
fails, whether the base moves); a malformed robot is exit 2 naming it."""

import pytest

from incapability.diagrams.cli.main import main
from incapability.models.scenario import BuiltinTaskNames, LoadScenario


def test_a_line_per_task_saying_what_it_tries_and_why_it_fails(capsys):
    assert main(["tasks"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == BuiltinTaskNames()
    for name, line in zip(BuiltinTaskNames(), lines, strict=True):
        s = LoadScenario(name)
        assert f"tries to {s.attempt}; fails: {s.reason};" in line
        assert line.endswith("base moves" if s.base_free else "base fixed")


def test_a_robot_that_is_not_one_is_exit_2(tmp_path, capsys):
    robot = tmp_path / "robot.yaml"
    robot.write_text("name: x\n")
    assert main(["tasks", "--robot", str(robot)]) == 2
    assert "robot.yaml" in capsys.readouterr().err


def test_strength_is_a_flag(capsys):
    with pytest.raises(SystemExit):
        main(["tasks", "--strength", "yes"])
    assert "unrecognized arguments: yes" in capsys.readouterr().err
