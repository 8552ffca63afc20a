"""`incapability robots`: a line per built-in robot, and `robots check`'s
exit status: 0 when nothing needs attention, 1 with the things to fix
listed, 2 for a malformed description. (Every corpus description through
the command in a subprocess: tests/integration/test_cli_robots.py.)"""

import re
from pathlib import Path

import pytest
from robot_corpus import Fixture

from incapability.diagrams.cli.main import main
from incapability.models.robot import BuiltinRobotNames


def test_a_line_per_builtin_robot(capsys):
    assert main(["robots"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == list(BuiltinRobotNames())
    (pr2,) = [line for line in lines if line.startswith("pr2_like ")]
    assert "7-joint arm, base on three joints" in pr2 and "pr2_like.sdf" in pr2


def test_check_is_0_for_a_robot_with_nothing_to_fix(capsys):
    assert main(["robots", "check", "pr2_like", "--task", "lift"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("robot pr2_like: ") and "thing(s) to fix" not in out
    assert "  lift: arm force toward x_d" in out and "  push" not in out


def test_check_is_1_listing_what_to_fix(tmp_path, capsys):
    robot = Fixture("second_arm", tmp_path, fixed=False)
    assert main(["robots", "check", robot, "--task", "lift"]) == 1
    out = capsys.readouterr().out
    assert "2 thing(s) to fix:\n  start pose in collision: " in out
    assert "  joint l_arm_lift is not listed (held at 0)" in out


def test_check_is_2_for_a_malformed_description(tmp_path, capsys):
    robot = tmp_path / "robot.yaml"
    robot.write_text("name: x\nmodel: nowhere.sdf\nend_effector: {frame: f}\n")
    assert main(["robots", "check", str(robot)]) == 2
    err = capsys.readouterr().err
    assert err.startswith("incapability: error: ") and "robot.yaml" in err


def test_convert_needs_out_and_names_what_it_cannot_read(tmp_path, capsys):
    # (What the copy holds: test_outputs_robot_convert.py; a published
    # fixture through check, convert, plan and a video frame:
    # tests/integration/test_robot_corpus.py.)
    with pytest.raises(SystemExit) as e:
        main(["robots", "convert", "pr2_like"])
    assert e.value.code == 2 and "--out" in capsys.readouterr().err
    # The corpus's mimic-fingers URDF description, its model not there.
    text = Path(Fixture("mimic_fingers", tmp_path, fixed=False)).read_text()
    robot = tmp_path / "robot.yaml"
    robot.write_text(re.sub(r"(?m)^model: .*$", "model: nowhere.urdf", text))
    out = tmp_path / "out"
    assert main(["robots", "convert", str(robot), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "nowhere.urdf" in err and "cannot be read" in err
    assert not out.exists()
