"""The reaction diagram, simulated end to end (paper Fig. 2)."""

import logging

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from reaction_runs import DEFAULT_RUNS, RUNS

import incapability.diagrams.reaction as mut
from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.reaction_run import (
    MakeReactionRun,
    RunReaction,
)
from incapability.diagrams.scene import MakePlanningScene
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.attempt_optimization import AttemptOptions

TASKS = BuiltinTaskNames()
EXPECTED_PHASES = [
    "approach", "task", "plan",
    "attempt_1", "rewind_1", "attempt_2", "rewind_2", "attempt_3", "rewind_3",
    "hold",
]  # fmt: skip

# The tests that read the default runs of the five tasks, which the
# study's stimuli and the plots read too (tests/reaction_runs.py).
default_runs = pytest.mark.xdist_group(DEFAULT_RUNS)


def Run(task, capable=False, robot=None, **kwargs):
    """The log of one run, simulated once per session (and per distinct
    task, variant, robot and keywords)."""
    options = kwargs.pop("options", None) or mut.ReactionOptions()
    return RUNS.Log(
        LoadScenario(task, robot=robot),
        capable=capable,
        options=options,
        **kwargs,
    )


def _Phase(log, name):
    return next(p for p in log["phases"] if p["name"] == name)


def _Samples(log, start, end):
    t = np.array(log["times"])
    return (t >= start) & (t <= end)


def test_smoke_diagram_builds_with_dotted_ports():
    diagram = mut.MakeReactionDiagram(LoadScenario("pull"))
    names = [
        diagram.get_output_port(i).get_name()
        for i in range(diagram.num_output_ports())
    ]
    for name in (
        "robot.state",
        "sequencer.phase",
        "detector.stuck",
        "detector.diagnostics",
        "object_point.point",
        "object_point.velocity",
        "planner.plan",
        "lock.engaged",
    ):
        assert name in names
    assert diagram.get_input_port(0).get_name() == "lock.release"
    assert diagram.get_name() == "reaction_pull"
    # Nothing joins the hand to the object: the grasp is contact.
    assert diagram.plant().num_constraints() == 0
    context = diagram.CreateDefaultContext()
    assert diagram.GetOutputPort("sequencer.phase").Eval(context) == "approach"
    assert diagram.GetOutputPort("lock.engaged").Eval(context)[0] == 1.0


def test_the_default_context_is_the_experiments_start():
    """A bare Simulator starts where `simulate` does: the robot at q_s with
    the gripper open, the object's variant chosen at build time."""
    scenario = LoadScenario("lift")
    diagram = mut.MakeReactionDiagram(scenario)
    plant = diagram.plant()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyContextFromRoot(context)
    q = plant.GetPositions(plant_context, diagram.task_plant.handles.robot)
    np.testing.assert_allclose(q, diagram.nominal.Opened(diagram.nominal.q_s))
    cup = plant.GetBodyByName(scenario.task_object.body)
    assert cup.get_mass(plant_context) == scenario.incapable.mass
    capable = mut.MakeReactionDiagram(scenario, capable=True)
    cup = capable.plant().GetBodyByName(scenario.task_object.body)
    assert (
        cup.get_mass(
            capable.plant().GetMyContextFromRoot(capable.CreateDefaultContext())
        )
        == scenario.capable.mass
    )


@default_runs
@pytest.mark.slow
@pytest.mark.parametrize("task", TASKS)
def test_a_plain_simulator_runs_the_same_experiment(task):
    """Simulator(diagram).AdvanceTo(T) and nothing else: the same phases
    and detection as `simulate` (SimulateReaction only stops it early)."""
    log = Run(task)
    diagram = mut.MakeReactionDiagram(LoadScenario(task))
    simulator = Simulator(diagram)
    simulator.AdvanceTo(log["sim_time"])
    run = MakeReactionRun(diagram, simulator.get_context())
    assert [p.name for p in run.phases] == EXPECTED_PHASES
    assert [p.name for p in run.phases] == [p["name"] for p in log["phases"]]
    assert run.detection_time == pytest.approx(log["detection_time"])
    np.testing.assert_allclose(
        run.ee_positions[-1], log["ee_positions"][-1], atol=1e-6
    )


@default_runs
@pytest.mark.slow
@pytest.mark.parametrize("task", ["lift", "pull", "pull_down"])
def test_the_grasp_holds_by_contact(task):
    """The hand holds the cup or the handle by friction: it slips at most
    3 mm on the object during the attempts, and the object stays put."""
    log = Run(task)
    assert log["max_slip_attempt"] <= 0.003
    assert log["max_object_displacement_attempt"] <= 0.005


@default_runs
@pytest.mark.slow
@pytest.mark.parametrize("task", TASKS)
def test_incapable_task_expresses_incapability(task):
    log = Run(task)
    assert [p["name"] for p in log["phases"]] == EXPECTED_PHASES
    # The object stops the end-effector once the robot tries to move it: the
    # commanded end-effector is 5 mm ahead of the actual one toward x_d.
    t = np.array(log["times"])
    lead = np.array(log["detector"]["values"])[:, 1]
    task_start = _Phase(log, "task")["start"]
    stopped = t[np.argmax((t >= task_start) & (lead > 0.005))]
    assert 0 < log["detection_time"] - stopped <= 0.3
    assert np.linalg.norm(np.subtract(log["x_f"], log["x_f_scenario"])) < 0.01
    assert log["max_ee_drift_attempt"] <= 0.01
    assert log["max_object_displacement"] < 0.005
    assert all(p["success"] for p in log["plans"])
    assert [p["repetition"] for p in log["plans"]] == [1, 2, 3]
    for k in (1, 2, 3):
        attempt = _Phase(log, f"attempt_{k}")
        rewind = _Phase(log, f"rewind_{k}")
        ratio = (rewind["end"] - rewind["start"]) / (
            attempt["end"] - attempt["start"]
        )
        # Moderate rewinds take fast / moderate = 2 × the attempt's time.
        assert ratio == pytest.approx(2.0, rel=0.15)


@default_runs
@pytest.mark.slow
@pytest.mark.parametrize("task", TASKS)
def test_body_points_move_along_the_desired_motion(task):
    """In simulation, from the start to the end of attempt_1."""
    log = Run(task)
    scenario = LoadScenario(task)
    planning_scene = MakePlanningScene(scenario)
    plant = planning_scene.plant
    context = plant.CreateDefaultContext()
    t = np.array(log["times"])
    attempt = _Phase(log, "attempt_1")
    moves = []
    for frame in planning_scene.robot.body_point_frames.values():
        p = []
        for time in (attempt["start"], attempt["end"]):
            q = np.array(log["positions"])[np.argmin(np.abs(t - time))]
            plant.SetPositions(context, q)
            p.append(frame.CalcPoseInWorld(context).translation())
        moves.append(p[1] - p[0])
    direction = scenario.x_d - np.asarray(scenario.x_f)
    mean = np.mean(moves, axis=0)
    assert (
        mean @ direction / (np.linalg.norm(mean) * np.linalg.norm(direction))
        >= 0.7
    )
    assert max(np.linalg.norm(m) for m in moves) >= 0.05


@default_runs
@pytest.mark.slow
@pytest.mark.parametrize("task", TASKS)
def test_capable_task_succeeds_without_detection(task):
    log = Run(task, capable=True)
    assert log["detection_time"] is None
    assert [p["name"] for p in log["phases"]] == ["approach", "task", "hold"]
    assert log["final_ee_error"] <= 0.02
    assert log["max_object_displacement"] > 0.05
    assert log["plans"] == []
    # The object ends where the task puts it (it does not coast on).
    objects = np.asarray(log["object_positions"])
    wanted = np.subtract(log["x_d"], log["x_f_scenario"])
    assert np.linalg.norm(objects[-1] - objects[0] - wanted) <= 0.03


@pytest.mark.slow
def test_object_giving_way_resumes_the_task():
    options = mut.ReactionOptions(give_way_time=6.0)
    log = Run("pull", options=options)
    names = [p["name"] for p in log["phases"]]
    assert names[:4] == ["approach", "task", "plan", "attempt_1"]
    assert names[-1] == "resumed"
    assert log["lock_release_time"] == pytest.approx(6.0)
    assert log["release_time"] is not None and log["release_time"] > 6.0
    # The door opens: the handle reaches x_d.
    assert log["final_ee_error"] <= 0.02
    assert log["max_object_displacement"] > 0.1


@pytest.mark.slow
def test_the_lock_gives_way_when_its_input_port_says_so():
    """A user unlocks a live run (e.g. from a Meshcat button) through the
    diagram's lock.release input: the robot resumes and reaches x_d."""
    diagram = mut.MakeReactionDiagram(LoadScenario("push"))
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    release = diagram.GetInputPort("lock.release").FixValue(context, [0.0])
    simulator.AdvanceTo(6.0)
    assert (
        diagram.GetOutputPort("sequencer.phase")
        .Eval(context)
        .startswith(("attempt", "rewind"))
    )
    release.GetMutableData().set_value(np.array([1.0]))
    simulator.AdvanceTo(12.0)
    run = MakeReactionRun(diagram, context)
    assert run.phases[-1].name == "resumed"
    assert 6.0 <= run.lock_release_time <= 6.02
    assert run.final_ee_error() <= 0.02


@pytest.mark.slow
def test_repeated_failure_baseline_has_the_same_timing_and_repetitions():
    log = Run("push", baseline="repeated-failure")
    assert log["baseline"] == "repeated-failure"
    names = [p["name"] for p in log["phases"]]
    assert names == [
        "approach", "task", "plan",
        "rewind_1", "attempt_1", "rewind_2", "attempt_2",
        "rewind_3", "attempt_3", "hold",
    ]  # fmt: skip
    for k in (1, 2, 3):
        attempt = _Phase(log, f"attempt_{k}")
        rewind = _Phase(log, f"rewind_{k}")
        ratio = (rewind["end"] - rewind["start"]) / (
            attempt["end"] - attempt["start"]
        )
        assert ratio == pytest.approx(2.0, rel=0.15)
    # It backs off along the approach: the hand leaves x_f by ~12 cm.
    ee = np.array(log["ee_positions"])
    rewind = _Samples(
        log, *(_Phase(log, "rewind_1")[k] for k in ("start", "end"))
    )
    assert np.max(np.linalg.norm(ee[rewind] - log["x_f"], axis=1)) > 0.08
    assert log["max_object_displacement"] < 0.005


def _RaisingPlanner(*args, **kwargs):
    raise RuntimeError("injected solver crash")


@pytest.mark.slow
def test_planner_crash_falls_back_to_repeated_failure(caplog):
    with caplog.at_level(logging.WARNING):
        log = Run("lift", plan_function=_RaisingPlanner)
    (plan,) = log["plans"]
    assert plan["fallback"] and "injected solver crash" in plan["status"]
    assert "the attempt planner raised" in caplog.text
    names = [p["name"] for p in log["phases"]]
    assert names[3:] == [
        "rewind_1", "attempt_1", "rewind_2", "attempt_2",
        "rewind_3", "attempt_3", "hold",
    ]  # fmt: skip


@pytest.mark.slow
def test_infeasible_attempt_falls_back_to_repeated_failure():
    # A 1 m collision margin cannot be met: every candidate fails.
    options = mut.ReactionOptions(
        attempt=AttemptOptions(orientation_tolerance=0.1, min_distance=1.0)
    )
    log = Run("pull_down", options=options)
    (plan,) = log["plans"]
    assert plan["fallback"] and not plan["success"]
    assert plan["status"] != "success"
    assert [p["name"] for p in log["phases"]][-1] == "hold"
    assert log["max_object_displacement"] < 0.005


# The sensor noise of the robustness suite: on the measured positions (m),
# the object's velocity (m/s) and the contact force (N).
NOISE = dict(position_std=0.002, velocity_std=0.003, force_std=5.0)


@pytest.mark.slow
@pytest.mark.parametrize("task", TASKS)
@pytest.mark.parametrize("capable", [False, True], ids=["incapable", "capable"])
def test_detection_under_sensor_noise(task, capable):
    from incapability.systems.stuck_detection import SensorNoise

    options = mut.ReactionOptions(noise=SensorNoise(**NOISE), random_seed=7)
    log = Run(task, capable=capable, options=options)
    if capable:
        assert log["detection_time"] is None
        assert log["final_ee_error"] <= 0.02
    else:
        assert log["detection_time"] is not None
        assert [p["name"] for p in log["phases"]][-1] == "hold"
        assert log["max_object_displacement"] < 0.005


ROBOTS = BuiltinRobotNames()
OTHER_ROBOTS = [r for r in ROBOTS if r != "pr2_like"]


def _ExpressesAndSucceeds(robot, task):
    log = Run(task, robot=robot)
    assert [p["name"] for p in log["phases"]] == EXPECTED_PHASES, robot
    assert log["max_object_displacement_attempt"] < 0.005
    capable = Run(task, capable=True, robot=robot)
    assert capable["detection_time"] is None
    assert capable["final_ee_error"] <= 0.02


@pytest.mark.parametrize("robot", OTHER_ROBOTS)
@pytest.mark.parametrize("task", ["lift", "push"])
def test_another_robot_expresses_and_succeeds(robot, task):
    _ExpressesAndSucceeds(robot, task)


@pytest.mark.slow
@pytest.mark.parametrize("robot", OTHER_ROBOTS)
@pytest.mark.parametrize("task", ["pull", "pull_down", "push_sideways"])
def test_another_robot_on_every_task(robot, task):
    _ExpressesAndSucceeds(robot, task)


@default_runs
def test_a_run_cut_short_says_so():
    """A reaction that reaches max_duration before it is done is marked
    unfinished (the command line warns), a complete one finished."""
    options = mut.ReactionOptions(max_duration=2.0)
    log = ReactionRunToJson(RunReaction(LoadScenario("lift"), options=options))
    assert log["sim_time"] == pytest.approx(2.0)
    assert log["finished"] is False
    assert Run("lift", capable=True)["finished"] is True
