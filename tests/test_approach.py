"""The approach check: a generated crate push whose approach sweeps the
arm into the crate is found (bodies, time, segment) and redrawn; the
built-in tasks and the drawer tutorial pass; simulate, plan and show
warn. The task
motion's check: a crate push whose elbow the task motion presses into the
stuck crate, and a table push that sweeps the tucked arm into the table,
are found and redrawn."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

import incapability.diagrams.approach as mut
from incapability.diagrams.bench.generate import (
    DrawTask,
    Reachable,
    ReachCenter,
)
from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.reaction import MakeReactionDiagram
from incapability.diagrams.reaction_run import JudgeRun, Outcome, RunReaction
from incapability.diagrams.scene import MakePlanningScene
from incapability.diagrams.task_execution import MakeNominalTask
from incapability.models.robot import LoadRobotConfig
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.robot_model import CollidingPairs
from incapability.systems.task_sequencing import (
    SequencerOptions,
    Sequencing,
)

REPO = Path(__file__).resolve().parents[1]
DRAWER = str(REPO / "tutorials" / "drawer" / "drawer.yaml")
# Two generated tasks of `bench generate --seed 0` (before the task
# motion's check), copied from the benchmark folder.
ELBOW_INTO_CRATE = REPO / "tests" / "tasks" / "crate_push_0389.yaml"
ARM_INTO_TABLE = REPO / "tests" / "tasks" / "table_box_0421.yaml"


def _Crate(out, max_draws, i=95):
    """crate_push_0095 (or crate_push_{i}) of `bench generate --seed 0`,
    drawn at most max_draws times (0095's first draw is the one whose
    approach hits)."""
    return DrawTask(
        out=out,
        family="crate_push",
        seed=0,
        i=i,
        p_WS=ReachCenter(LoadRobotConfig("pr2_like")),
        robot_field="pr2_like",
        max_draws=max_draws,
    )


@pytest.fixture(scope="module")
def first_draw(tmp_path_factory):
    out = tmp_path_factory.mktemp("crate")
    task = _Crate(out, max_draws=1)
    scenario = LoadScenario(str(out / task.task))
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    return task, out / task.task, scenario, planning_scene, nominal


def test_the_first_draw_of_crate_push_0095_runs_its_arm_into_the_crate(
    first_draw,
):
    task, path, scenario, planning_scene, nominal = first_draw
    assert not task.reachable and task.draws == 1
    why = Reachable(str(path), None)
    check = mut.CheckApproach(planning_scene, nominal)
    assert check.hits and why == f"scenario 'crate_push_0095': {check}"
    first = check.first_hit
    # The wrist, on the way to q_pre, long before the hand is near x_f.
    assert first.robot_body == "pr2_like::r_wrist_flex_link"
    assert first.other_body == "crate_scene::crate"
    assert first.segment == "q_s → q_pre" and first.fraction < 0.5
    for words in (first.robot_body, first.other_body, "% of the approach"):
        assert words in why
    assert check.field == "start_positions"
    # The approach's duration is the sequencer's: time / fraction.
    seq = Sequencing(
        nominal,
        mut.RobotVelocityLimits(
            planning_scene.plant, planning_scene.handles.robot
        ),
        SequencerOptions(),
    )
    t_end = seq.InitialState().trajectory.end_time() - 0.5
    assert first.time / first.fraction == pytest.approx(t_end)


def test_the_check_sees_the_gripper_pairs_the_planning_scene_filters(
    first_draw,
):
    _, _, _, planning_scene, nominal = first_draw
    check = mut.CheckApproach(planning_scene, nominal)
    deepest = check.nearest
    gripper = {
        f"pr2_like::{b.name()}" for b in planning_scene.robot.gripper_bodies
    }
    assert deepest.robot_body in gripper and deepest.distance < -0.01
    # The planning scene itself does not see that pair at that moment.
    plant = planning_scene.plant
    seq = Sequencing(
        nominal,
        mut.RobotVelocityLimits(plant, planning_scene.handles.robot),
        SequencerOptions(),
    )
    root = planning_scene.diagram.CreateDefaultContext()
    context = plant.GetMyMutableContextFromRoot(root)
    q = seq.InitialState().trajectory.value(deepest.time).ravel()
    plant.SetPositions(context, planning_scene.handles.robot, q)
    seen = {(p.body_a, p.body_b) for p in CollidingPairs(plant, context)} | {
        (p.body_b, p.body_a) for p in CollidingPairs(plant, context)
    }
    assert (deepest.robot_body, deepest.other_body) not in seen


def test_the_generator_redraws_crate_push_0095(tmp_path):
    task = _Crate(tmp_path, max_draws=30)
    assert task.reachable and task.draws > 1
    scenario = LoadScenario(str(tmp_path / task.task))
    planning_scene = MakePlanningScene(scenario)
    check = mut.CheckApproach(
        planning_scene, MakeNominalTask(planning_scene, scenario)
    )
    assert not check.hits and check.clearance >= mut.APPROACH_MARGIN


@pytest.mark.parametrize("robot", ["pr2_like", "mobile_ur"])
def test_the_builtin_tasks_and_the_drawer_clear_their_approach(robot):
    for task in [*BuiltinTaskNames(), DRAWER]:
        scenario = LoadScenario(task, robot=robot)
        planning_scene = MakePlanningScene(scenario)
        check = mut.CheckApproach(
            planning_scene, MakeNominalTask(planning_scene, scenario)
        )
        assert not check.hits, f"{task} ({robot}): {check}"
        assert check.clearance >= mut.APPROACH_MARGIN
        task_motion = mut.CheckTaskMotion(
            planning_scene, MakeNominalTask(planning_scene, scenario)
        )
        assert not task_motion.hits, f"{task} ({robot}): {task_motion}"
        assert Reachable(task, robot) is None


def test_a_push_touches_its_face_only_where_contact_is_expected():
    scenario = LoadScenario("push")
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    assert not mut.CheckApproach(planning_scene, nominal).hits
    # Without the exemption near x_f, the fingers meet the shelf they push
    # at the end of q_pre → q_f: the check measures gripper–object pairs.
    strict = mut.CheckApproach(planning_scene, nominal, contact_reach=0.0)
    assert strict.hits and strict.field == "approach_offset"
    assert strict.first_hit.other_body == "push_scene::shelf"
    assert strict.first_hit.fraction > 0.8
    assert abs(strict.nearest.distance) < 2e-3


def _FirstContact(diagram, body_name, object_name, t_max, step=0.01):
    """When the simulated body first touches the object (None: not by
    t_max)."""
    simulator = Simulator(diagram)
    plant = diagram.plant()
    context = plant.GetMyContextFromRoot(simulator.get_mutable_context())
    for t in np.arange(step, t_max, step):
        simulator.AdvanceTo(t)
        results = plant.get_contact_results_output_port().Eval(context)
        for i in range(results.num_point_pair_contacts()):
            info = results.point_pair_contact_info(i)
            names = {
                plant.get_body(info.bodyA_index()).name(),
                plant.get_body(info.bodyB_index()).name(),
            }
            if names == {body_name, object_name}:
                return t
    return None


def test_simulate_warns_of_an_approach_that_hits(first_draw, caplog):
    _, _, scenario, planning_scene, nominal = first_draw
    diagram = MakeReactionDiagram(scenario, capable=True)
    (warning,) = diagram.warnings
    assert "field 'start_positions'" in warning
    assert "pr2_like::r_wrist_flex_link" in warning
    assert warning in caplog.text
    assert MakeReactionDiagram(LoadScenario("push")).warnings == []
    # The simulated wrist meets the crate when the check says it comes
    # within the margin (the check samples every 10 ms, the run's contact
    # is read every 10 ms).
    first = mut.CheckApproach(planning_scene, nominal).first_hit
    t = _FirstContact(diagram, "r_wrist_flex_link", "crate", t_max=1.0)
    assert t is not None and abs(t - first.time) <= 0.03


def test_a_capable_run_that_hits_says_so_in_its_log_and_verdict(first_draw):
    _, _, scenario, _, _ = first_draw
    run = RunReaction(scenario, capable=True)
    (warning,) = run.warnings
    assert mut.FINDING in warning
    assert ReactionRunToJson(run)["warnings"] == [warning]
    verdict = JudgeRun(run)
    # The hand is pinned against the crate, far from x_f (465 mm in the
    # seed-0 benchmark's run), and the verdict points at the approach.
    assert verdict.outcome is Outcome.NEVER_REACHED_X_F
    assert verdict.closest_to_x_f > 0.3
    assert "its approach runs into the scene" in verdict.messages[0]


def _Checked(path):
    scenario = LoadScenario(str(path))
    planning_scene = MakePlanningScene(scenario)
    return scenario, planning_scene, MakeNominalTask(planning_scene, scenario)


def test_a_task_motion_that_presses_the_elbow_into_the_stuck_crate():
    """crate_push_0389: the approach is clear, but while the crate holds
    the hand at x_f the task motion's base turn swings the elbow into the
    crate before the detection (in the benchmark's run the elbow met the
    crate, no attempt could be planned from there, and the fallback
    drifted 119 mm)."""
    _, planning_scene, nominal = _Checked(ELBOW_INTO_CRATE)
    assert not mut.CheckApproach(planning_scene, nominal).hits
    check = mut.CheckTaskMotion(planning_scene, nominal)
    assert check.hits and check.motion == "task motion"
    first = check.first_hit
    assert first.robot_body == "pr2_like::r_elbow_flex_link"
    assert first.other_body == "crate_scene::crate"
    assert first.segment == mut.TASK_SEGMENT
    assert first.time <= mut.TASK_CONTACT_TIME
    assert check.field == "rpy_f"
    assert str(check).startswith(mut.TASK_FINDING)
    assert "% of the task motion" in str(check)
    # As commanded, with the hand not held (the capable variant, whose
    # crate moves ahead of it), nothing comes near: it is the held hand.
    commanded = mut.CheckTaskMotion(planning_scene, nominal, contact_time=-1)
    assert not commanded.hits
    assert Reachable(str(ELBOW_INTO_CRATE), None) == (
        f"scenario 'crate_push_0389': {check}"
    )


def test_plan_and_show_warn_of_the_task_motion_as_simulate_does(
    tmp_path, capsys
):
    """plan and show run both path checks too: crate_push_0389's warning
    (the one MakeReactionDiagram logs) on stderr, and in the page's
    subtitle; exit 0 (a warning, as in simulate); none for push."""
    from incapability.diagrams.cli.main import main

    _, planning_scene, nominal = _Checked(ELBOW_INTO_CRATE)
    (warning,) = mut.PathWarnings(
        planning_scene, nominal, scenario_name="crate_push_0389"
    )
    assert mut.TASK_FINDING in warning and "field 'rpy_f'" in warning
    html = tmp_path / "show.html"
    assert main(["show", str(ELBOW_INTO_CRATE), "--html", str(html)]) == 0
    assert f"warning: {warning}" in capsys.readouterr().err
    assert "Warning: scenario" in html.read_text()
    assert main(["plan", str(ELBOW_INTO_CRATE), "--seeds", "1"]) == 0
    out = capsys.readouterr()
    assert f"warning: {warning}" in out.err
    assert "crate_push_0389: success" in out.out
    assert main(["show", "push", "--html", str(tmp_path / "push.html")]) == 0
    assert "warning" not in capsys.readouterr().err


def test_a_task_motion_that_sweeps_the_tucked_arm_into_the_table():
    """table_box_0421: its capable run ended 30.8 mm from x_d, the
    q_f → q_goal line taking the tucked left arm through the table top
    after the hand has left x_f (the fixed scene counts throughout)."""
    _, planning_scene, nominal = _Checked(ARM_INTO_TABLE)
    check = mut.CheckTaskMotion(planning_scene, nominal, contact_time=-1)
    assert check.hits
    assert check.first_hit.robot_body == "pr2_like::l_arm_tucked"
    assert check.first_hit.other_body == "table_box_scene::table"
    # Half-way through the line: the hand has long left x_f.
    assert check.first_hit.fraction > 0.5
    assert check.nearest.distance < 0


def test_the_generator_redraws_crate_push_0389(tmp_path):
    task = _Crate(tmp_path, max_draws=30, i=389)
    # Draw 4 was the fixture's, kept before the task motion's check.
    assert task.reachable and task.draws > 4
    _, planning_scene, nominal = _Checked(tmp_path / task.task)
    assert not mut.CheckTaskMotion(planning_scene, nominal).hits


@pytest.mark.slow
def test_the_simulated_elbow_meets_the_crate_when_the_check_says(caplog):
    scenario = LoadScenario(str(ELBOW_INTO_CRATE))
    diagram = MakeReactionDiagram(scenario)
    (warning,) = diagram.warnings
    assert mut.TASK_FINDING in warning and "field 'rpy_f'" in warning
    assert warning in caplog.text
    nominal = diagram.nominal
    seq = Sequencing(
        nominal,
        mut.RobotVelocityLimits(
            diagram.plant(), diagram.task_plant.handles.robot
        ),
        SequencerOptions(),
    )
    task_start = seq.InitialState().trajectory.end_time()
    first = mut.CheckTaskMotion(diagram.planning_scene, nominal).first_hit
    t = _FirstContact(diagram, "r_elbow_flex_link", "crate", t_max=8.0)
    # In the task phase, before its detection (0.28 s in), within 0.1 s of
    # the sample the check flags.
    assert t is not None and t > task_start
    assert abs((t - task_start) - first.time) <= 0.1


def test_a_path_at_the_ik_clearance_does_not_hit():
    """IK's knots stand at the 2 mm clearance to its solver's tolerance
    (two generated task motions end 2 mm − 4e-11 m from the table)."""

    def At(distance):
        return mut.ApproachClearance(
            robot_body="r::a",
            other_body="s::b",
            distance=distance,
            time=1.0,
            fraction=1.0,
            segment=mut.TASK_SEGMENT,
        )

    assert not At(mut.APPROACH_MARGIN - 4e-11).Hits()
    assert At(mut.APPROACH_MARGIN - 1e-5).Hits()
    assert At(-1e-3).Hits()
