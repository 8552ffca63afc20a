"""`robots check`, `tasks --strength` and simulate's verdict on the
command line, on the corpus of description pathologies (tests/robots/)."""

import json
from pathlib import Path

import pytest
from robot_corpus import CORPUS, Fixture

from incapability.diagrams.cli.main import main
from incapability.models.robot import LoadRobotConfig


def test_robots_check_reports_a_description(capsys):
    code = main(
        [
            "robots",
            "check",
            str(CORPUS / "unlimited_base.yaml"),
            "--task",
            "lift",
        ]
    )
    out = capsys.readouterr().out
    assert code == 0, out
    for text in (
        "frames:",
        "ee: tool_frame",
        "r_forearm_roll (revolute, arm): continuous",
        "base_x (prismatic, base): [-10, 10]; effort 1500 (base.effort; "
        "the model file says unlimited)",
        "start pose collisions:\n  none",
        "r_upper_arm_roll_link ↔ r_elbow_flex_link (overlap by 5.0 mm)",
        "lift: arm force toward x_d at x_f ≤ 38 N",
    ):
        assert text in out


def test_robots_check_lists_what_to_fix(capsys, tmp_path):
    code = main(
        [
            "robots",
            "check",
            Fixture("second_arm", tmp_path, fixed=False),
            "--task",
            "lift",
        ]
    )
    out = capsys.readouterr().out
    assert code == 1
    assert (
        "l_arm_lift (prismatic, unlisted): [0, 0.3]; effort 500, held at 0"
        in out
    )
    assert "second_arm::base_link ↔ second_arm::l_arm_tucked (overlap by" in out
    assert "thing(s) to fix:" in out


@pytest.mark.parametrize(
    "name, fixed_text, unfixed_code, unfixed_text",
    [
        # Finger against finger: reported while the gripper does not filter
        # its own bodies, gone with gripper.filter_self (the default).
        (
            "overlapping_fingers",
            "start pose collisions:\n  none",
            1,
            "start pose in collision: overlapping_fingers::"
            "r_gripper_l_finger_link ↔ overlapping_fingers::"
            "r_gripper_r_finger_link (overlap by 20.0 mm)",
        ),
        # Without gripper.signs one value cannot drive both fingers.
        (
            "opposite_signs",
            "r_gripper_r_finger (prismatic, gripper): [-0.045, 0]",
            2,
            "field 'gripper.open': 0.045 puts 'r_gripper_r_finger' at 0.045",
        ),
        # The mimic follower is listed as such; without gripper.widths the
        # lift's grasp (a 7 cm cup) cannot become finger angles.
        (
            "mimic_fingers",
            "r_gripper_r_finger (revolute, mimic): [0, 0.7]; effort no "
            "actuator",
            0,
            "lift: cannot be set up: ",
        ),
    ],
)
def test_robots_check_reports_a_finger_pathology(
    capsys, tmp_path, name, fixed_text, unfixed_code, unfixed_text
):
    code = main(
        ["robots", "check", str(CORPUS / f"{name}.yaml"), "--task", "lift"]
    )
    out = capsys.readouterr().out
    assert code == 0, out
    assert fixed_text in out
    assert "lift: arm force toward x_d at x_f ≤ 38 N" in out
    assert "thing(s) to fix" not in out
    unfixed = Fixture(name, tmp_path, fixed=False)
    code = main(["robots", "check", unfixed, "--task", "lift"])
    captured = capsys.readouterr()
    assert code == unfixed_code, captured
    assert unfixed_text in captured.out + captured.err
    if name == "mimic_fingers":
        assert "field 'gripper.widths'" in captured.out


def test_robots_check_names_the_field_of_a_malformed_description(
    capsys, tmp_path
):
    code = main(
        ["robots", "check", Fixture("pedestal_arm", tmp_path, fixed=False)]
    )
    assert code == 2
    assert "field 'base.mount'" in capsys.readouterr().err


def test_tasks_strength_says_when_the_arm_cannot_hold_itself(capsys, tmp_path):
    code = main(
        [
            "tasks",
            "--strength",
            "--robot",
            Fixture("weak_shoulder", tmp_path, fixed=False),
        ]
    )
    out = capsys.readouterr().out.splitlines()
    assert code == 1
    assert len(out) == 5
    assert "lift" in out[0] and "the arm cannot hold itself at x_f" in out[0]
    assert "r_shoulder_lift needs 12." in out[0]


def test_tasks_strength_does_not_stop_at_a_task_that_fails(capsys):
    code = main(
        ["tasks", "--strength", "--robot", str(CORPUS / "pedestal_arm.yaml")]
    )
    out = capsys.readouterr().out.splitlines()
    assert code == 1 and len(out) == 5
    lines = dict(line.split(maxsplit=1) for line in out)
    assert "arm force toward x_d at x_f ≤ 38 N" in lines["lift"]
    assert (
        "cannot be set up" in lines["push"] and "'base_free'" in lines["push"]
    )


@pytest.mark.slow
def test_simulate_exits_with_the_verdict(capsys, tmp_path):
    log = tmp_path / "run.json"
    code = main(
        [
            "simulate",
            "lift",
            "--robot",
            Fixture("weak_shoulder", tmp_path, fixed=False),
            "--log",
            str(log),
        ]
    )
    out = capsys.readouterr().out
    assert code == 3
    assert "verdict: never_reached_x_f: the hand never reached x_f" in out
    verdict = json.loads(log.read_text())["verdict"]
    assert (
        verdict["outcome"] == "never_reached_x_f" and verdict["exit_code"] == 3
    )
    assert verdict["closest_to_x_f"] > 0.02


@pytest.mark.parametrize("command", ["plan", "simulate"])
@pytest.mark.parametrize(
    "name, field",
    [
        ("pedestal_arm", "base.mount"),
        ("no_collision_link", "start_positions"),
        ("second_arm", "start_positions"),
        ("overlapping_fingers", "start_positions"),
        ("opposite_signs", "gripper.open"),
        ("mimic_fingers", "gripper.widths"),
    ],
)
def test_without_the_fix_plan_and_simulate_name_the_field(
    capsys, tmp_path, command, name, field
):
    code = main(
        [command, "lift", "--robot", Fixture(name, tmp_path, fixed=False)]
    )
    err = capsys.readouterr().err
    assert code == 2
    assert f"field '{field}'" in err and "Traceback" not in err


@pytest.mark.parametrize(
    "name",
    [
        "no_collision_link",
        "second_arm",
        "shadowing_package",
        "overlapping_fingers",
        "opposite_signs",
        "mimic_fingers",
    ],
)
def test_with_the_fix_plan_works(capsys, name):
    code = main(["plan", "lift", "--robot", str(CORPUS / f"{name}.yaml")])
    assert code == 0, capsys.readouterr()


@pytest.mark.slow
@pytest.mark.parametrize(
    "name",
    [
        "no_collision_link",
        "second_arm",
        "shadowing_package",
        "unlimited_base",
        "overlapping_fingers",
        "opposite_signs",
        "mimic_fingers",
    ],
)
def test_with_the_fix_simulate_plays_the_reaction(capsys, name):
    """One repetition (smoke size): the reaction plays through to hold."""
    robot = str(CORPUS / f"{name}.yaml")
    code = main(["simulate", "lift", "--robot", robot, "--repetitions", "1"])
    out = capsys.readouterr().out
    assert code == 0, out
    assert "verdict: as designed" in out
    assert "rewind_1" in out and "attempt_2" not in out


def test_robots_check_says_when_the_task_would_not_fail(capsys, tmp_path):
    # Efforts as the Jaco's URDF claims them (2000 N·m): the 15 kg cup is
    # within the arm's strength, and the check says so.
    path = Fixture("weak_shoulder", tmp_path, fixed=False)
    arm = LoadRobotConfig(path).arm_joints
    text = (
        Path(path)
        .read_text()
        .replace(
            "effort_limits: {r_shoulder_lift: 8.0}",
            "effort_limits: {" + ", ".join(f"{j}: 2000" for j in arm) + "}",
        )
    )
    Path(path).write_text(text)
    code = main(["robots", "check", path, "--task", "lift"])
    out = capsys.readouterr().out
    assert code == 1
    assert "against 147 N (incapable variant)" in out
    assert "task lift: the arm could do it (" in out
    assert "its incapable variant would not fail" in out


@pytest.mark.parametrize(
    "path", sorted(CORPUS.glob("*.yaml")), ids=lambda p: p.stem
)
def test_robots_check_reads_every_corpus_description(capsys, path):
    """Every fixture as written (its fix in place), a package:// model
    included (shadowing_package crashed in reading the file's own effort
    limits): a report, no traceback."""
    code = main(["robots", "check", str(path)])
    captured = capsys.readouterr()
    assert code in (0, 1), captured
    assert "frames:" in captured.out
    assert "Traceback" not in captured.err
