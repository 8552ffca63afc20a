"""`robots check`'s report, on real plants: the joints' roles, limits and
efforts as the plant has them, the start pose's collisions, the tasks'
statics (a task that cannot be set up is a line, not an error), and the
problems it asks the user to look at. (The command on every corpus
description is tests/integration/test_robots_end_to_end.py.)"""

import pytest
from robot_corpus import Fixture

import incapability.diagrams.outputs.robot_check as mut
from incapability.models.robot import RobotConfigError
from incapability.models.scenario import LoadScenario


@pytest.fixture(scope="module")
def pr2_like():
    return mut.CheckRobot("pr2_like", tasks=["lift", "no_such_task"])


def test_the_pr2_like_is_reported_as_the_plant_has_it(pr2_like):
    assert pr2_like.frames == {
        "base": "base",
        "shoulder": "shoulder",
        "elbow": "elbow",
        "ee": "tool_frame",
    }
    joints = {j.name: j for j in pr2_like.joints}
    assert joints["base_x"].role == "base" and joints["base_x"].effort == 2000
    assert joints["torso_lift"].role == "torso"
    assert joints["r_wrist_flex"].effort == 10
    assert joints["r_forearm_roll"].continuous
    assert not joints["r_elbow_flex"].continuous
    assert joints["r_elbow_flex"].lower == [pytest.approx(-2.121)]
    assert {j.role for j in pr2_like.joints} == {
        "base",
        "torso",
        "arm",
        "gripper",
    }
    assert pr2_like.collisions == []
    assert mut.ReportProblems(pr2_like) == []


def test_tasks_are_lines_even_when_they_cannot_be_set_up(pr2_like):
    lift, missing = pr2_like.tasks
    assert lift.task == "lift" and lift.statics.holds()
    # The incapable lift's cup: its weight, all of it against a pure lift.
    assert lift.resistance == pytest.approx(15.0 * 9.81)
    assert not lift.WithinStrength()
    assert (
        missing.statics is None
        and "unknown task 'no_such_task'" in missing.error
    )
    text = "\n".join(mut.FormatReport(pr2_like))
    assert "start pose collisions:\n  none" in text
    assert "r_forearm_roll (revolute, arm): continuous; effort 30" in text
    assert (
        "lift: arm force toward x_d at x_f" in text and "against 147 N" in text
    )
    assert "no_such_task: cannot be set up: unknown task" in text


def test_resistance_is_the_lock_or_the_lifted_weight_or_none():
    assert mut.Resistance(LoadScenario("lift")) == pytest.approx(147.15)
    push = LoadScenario("push")
    assert mut.Resistance(push) == float(push.task_object.lock_strength)


def test_problems_name_the_collision_and_the_unlisted_joint(tmp_path):
    report = mut.CheckRobot(
        Fixture("second_arm", tmp_path, fixed=False), tasks=[]
    )
    problems = mut.ReportProblems(report)
    assert len(problems) == 2
    assert problems[0].startswith("start pose in collision: ")
    assert "l_arm_tucked" in problems[0]
    assert problems[1] == "joint l_arm_lift is not listed (held at 0)"
    (line,) = [j for j in report.joints if j.name == "l_arm_lift"]
    assert line.role == "unlisted"
    # Fixed (held_positions lists it): held, and no problem left.
    fixed = mut.CheckRobot(Fixture("second_arm", tmp_path), tasks=[])
    assert mut.ReportProblems(fixed) == []
    (line,) = [j for j in fixed.joints if j.name == "l_arm_lift"]
    assert (line.role, line.held_at) == ("held", 0.25)


def test_a_malformed_description_raises_naming_the_field(tmp_path):
    path = tmp_path / "robot.yaml"
    path.write_text("name: x\nmodel: nowhere.sdf\nend_effector: {frame: f}\n")
    with pytest.raises(RobotConfigError, match="robot.yaml"):
        mut.CheckRobot(str(path), tasks=[])
