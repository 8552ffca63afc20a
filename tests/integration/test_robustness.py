"""Bad input, faults and long runs (the reliability suite).

Each bad input gets one error that names the file, the field and what is
expected, exit code 2 and no traceback; faults during a run fall back to a
safe behaviour; output files are never half-written; runs are repeatable.
"""

import json
import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from log_compare import Timeless
from reaction_runs import DEFAULT_RUNS

import incapability.diagrams.outputs.io as io
from incapability.diagrams.scene import MakePlanningScene
from incapability.models.scenario import LoadScenario
from incapability.systems.attempt_optimization import (
    AttemptOptions,
    AttemptProblem,
    PlanAttempt,
)

LIFT = open(
    os.path.join(os.path.dirname(__file__), "..", "..", "models", "tasks.yaml")
).read()


def _Cli(*args, timeout=300, **kwargs):
    return subprocess.run(
        [sys.executable, "-m", "incapability.diagrams.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
        **kwargs,
    )


def _LiftYaml(tmp_path, replace=None, append=""):
    """The built-in lift scenario as a file, with edits."""
    block = LIFT.split("\n\npush:")[0].split("lift:\n", 1)[1]
    text = "\n".join(line[2:] for line in block.splitlines())
    for old, new in (replace or {}).items():
        assert old in text, old
        text = text.replace(old, new)
    path = tmp_path / "mine.yaml"
    path.write_text(text + append)
    return path


@pytest.mark.parametrize(
    "replace, append, expected",
    [
        ({}, "\nx_ff: [0, 0, 0]\n", "x_ff"),
        ({"x_f: [0.65, -0.20, 0.76]": "x_f: hello"}, "", "x_f"),
        ({"x_f: [0.65, -0.20, 0.76]": "x_f: [.nan, -0.2, 0.76]"}, "", "'x_f'"),
        ({"x_f: [0.65, -0.20, 0.76]": "x_f: [.inf, -0.2, 0.76]"}, "", "'x_f'"),
        (
            {"x_f: [0.65, -0.20, 0.76]": "x_f: [2.5, -0.2, 0.76]"},
            "",
            "field 'x_f': the tool frame cannot reach",
        ),
        (
            {"displacement: [0.0, 0.0, 0.2]": "displacement: [0, 0, 0]"},
            "",
            "x_d must differ from x_f",
        ),
        (
            {"task_object: {body: cup, joint: free}": "task_object: {body: a}"},
            "",
            "'task_object.body': no body 'a'",
        ),
        (
            {
                "task_object: {body: cup, joint: free}": (
                    "task_object: {body: cup, joint: revolute, "
                    "parent_frame: nope, child_frame: nope}"
                )
            },
            "",
            "frame 'nope' does not exist",
        ),
        (
            {
                "scene: package://incapability/scenes/lift.sdf": (
                    "scene: /no/such/scene.sdf"
                )
            },
            "",
            "field 'scene': expected an existing file",
        ),
        (
            {"{mass: 15.0}": "{mass: 15.0, locked: true}"},
            "",
            "'incapable.locked': expected no lock on a free object",
        ),
        (
            {"r_elbow_flex: -2.1": "r_elbow_fleks: -2.1"},
            "",
            "unknown joint(s) r_elbow_fleks; valid:",
        ),
        (
            {
                "approach_offset: [-0.08, 0.0, 0.0]": (
                    "approach_offset: [-0.9, 0, 0]"
                )
            },
            "",
            "field 'approach_offset': the tool cannot reach x_f + "
            "approach_offset [-0.25, -0.2, 0.76]: out of reach",
        ),
        (
            {
                "approach_offset: [-0.08, 0.0, 0.0]": (
                    "approach_offset: [0, 0, 0]"
                )
            },
            "",
            "field 'approach_offset': expected an offset of at least",
        ),
        (
            {"displacement: [0.0, 0.0, 0.2]": "displacement: [0, 0, 1.5]"},
            "",
            "field 'displacement': the tool cannot reach x_d",
        ),
        (
            {"x_f: [0.65, -0.20, 0.76]": "x_f: [0.65, -0.20, 0.70]"},
            "",
            "field 'x_f': the tool frame cannot reach [0.65, -0.2, 0.7] in "
            "orientation rpy_f [0.0, 0.0, 0.0]: reachable only in collision",
        ),
        (
            {"name: lift": "name: ../escape"},
            "",
            "field 'name': expected 1 to 100 letters",
        ),
        (
            {"incapable: {mass: 15.0}": "incapable: .nan"},
            "",
            "field 'incapable': expected a mapping of ObjectVariant fields",
        ),
    ],
    ids=[
        "unknown_key",
        "wrong_type",
        "nan",
        "inf",
        "out_of_reach",
        "x_d_equals_x_f",
        "unknown_body",
        "unknown_frame",
        "missing_scene",
        "lock_on_free_object",
        "unknown_joint",
        "approach_out_of_reach",
        "no_approach",
        "x_d_out_of_reach",
        "x_f_in_collision",
        "name_with_a_path",
        "scalar_for_a_mapping",
    ],  # fmt: skip
)
def test_bad_scenario_is_one_clear_error(tmp_path, replace, append, expected):
    path = _LiftYaml(tmp_path, replace, append)
    result = _Cli("plan", str(path), "--json", str(tmp_path / "out.json"))
    assert result.returncode == 2, result.stdout + result.stderr
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and expected in lines[0], lines
    assert str(path) in lines[0]
    assert not (tmp_path / "out.json").exists()


def test_unknown_names_list_the_choices():
    result = _Cli("plan", "lfit")
    assert result.returncode == 2 and "lift, push, pull" in result.stderr
    for flag, value, choices in (
        ("--cost", "cq", "'ee', 'b', 'q'"),
        ("--distance", "cos", "'proj', 'dot', 'l2'"),
    ):
        result = _Cli("plan", "lift", flag, value)
        assert result.returncode == 2 and choices in result.stderr


# Random reachable failure points: x_f = φ_ee(q) for random arm postures q
# of the built-in robot, and random desired motions x_d − x_f.
_SCENE = {}


def _Scene():
    if not _SCENE:
        scenario = LoadScenario("lift")
        _SCENE["scene"] = MakePlanningScene(scenario)
    return _SCENE["scene"]


@settings(
    max_examples=25,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
    derandomize=True,
)
@given(
    arm=st.lists(st.floats(0.05, 0.95), min_size=7, max_size=7),
    direction=st.lists(st.floats(-1, 1), min_size=3, max_size=3),
    length=st.floats(0.05, 0.3),
)
def test_plan_attempt_succeeds_or_says_why(arm, direction, length):
    scene = _Scene()
    plant = scene.plant
    lower, upper = (
        plant.GetPositionLowerLimits(),
        plant.GetPositionUpperLimits(),
    )
    q = np.zeros(plant.num_positions())
    q[3] = 0.05
    arm_lo = np.maximum(lower[4:11], -np.pi)
    arm_hi = np.minimum(upper[4:11], np.pi)
    q[4:11] = arm_lo + np.asarray(arm) * (arm_hi - arm_lo)
    q[11:] = 0.04
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    x_f = (
        plant.GetFrameByName("tool_frame")
        .CalcPoseInWorld(context)
        .translation()
    )
    d = np.asarray(direction)
    if np.linalg.norm(d) < 1e-3:
        d = np.array([0.0, 0.0, 1.0])
    x_d = x_f + length * d / np.linalg.norm(d)
    problem = AttemptProblem(
        planning_scene=scene, target=x_f, x_d=x_d, q_reference=q,
        initial_configurations=[q],
    )  # fmt: skip
    start = time.perf_counter()
    result = PlanAttempt(problem, AttemptOptions(num_seeds=2))
    # Bounded: 300 major iterations per solve, a few candidates.
    assert time.perf_counter() - start < 30
    if result.success:
        assert np.all(np.isfinite(result.knots))
        assert result.max_ee_drift <= 1e-3
        assert np.all(result.knots >= lower - 1e-9)
        assert np.all(result.knots <= upper + 1e-9)
        assert np.isfinite(result.objective)
    else:
        assert result.status and result.status != "success"
        assert len(result.knots) == 0


def test_busy_port_is_not_an_error():
    from incapability.diagrams.outputs.recording import MakeMeshcat

    blocker = socket.socket()
    try:
        blocker.bind(("localhost", 7000))
        blocker.listen()
    except OSError:
        pass  # Already taken by someone else: just as good.
    try:
        meshcat = MakeMeshcat()
        assert meshcat.port() != 7000
    finally:
        blocker.close()


def test_an_explicit_busy_port_is_a_clear_error(capsys):
    """--port names a port: if it is taken, exit 2 saying so (not another
    port silently, not a traceback)."""
    from incapability.diagrams.cli.main import main

    blocker = socket.socket()
    blocker.bind(("127.0.0.1", 0))
    blocker.listen()
    port = blocker.getsockname()[1]
    try:
        code = main(["simulate", "lift", "--meshcat", "--port", str(port)])
    finally:
        blocker.close()
    assert code == 2
    assert f"--port {port}: Meshcat cannot listen" in capsys.readouterr().err


def test_record_into_a_missing_directory(tmp_path):
    out = tmp_path / "new" / "dir" / "lift.html"
    result = _Cli("simulate", "lift", "--capable", "--record", str(out))
    assert result.returncode == 0, result.stderr
    assert out.stat().st_size > 100_000
    assert [p.name for p in out.parent.iterdir()] == ["lift.html"]


def test_interrupted_write_leaves_no_file(tmp_path, monkeypatch):
    target = tmp_path / "out.json"

    def Crash(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(io.os, "replace", Crash)
    with pytest.raises(KeyboardInterrupt):
        io.WriteJson(target, {"a": 1})
    assert list(tmp_path.iterdir()) == []


def test_ctrl_c_during_simulate_exits_cleanly(tmp_path):
    out = tmp_path / "push.html"
    process = subprocess.Popen(
        [
            sys.executable, "-m", "incapability.diagrams.cli",
            "simulate", "push", "--record", str(out),
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )  # fmt: skip
    # Interrupt once the simulation has started (the recording says so),
    # not while Python is still importing (tests/integration/test_signals.py
    # covers that moment).
    try:
        first = process.stderr.readline()
        assert "recording" in first, first
        time.sleep(2.0)
        process.send_signal(signal.SIGINT)
        _, stderr = process.communicate(timeout=60)
    finally:
        process.kill()
    assert process.returncode == 130, stderr
    assert "interrupted" in stderr and "Traceback" not in stderr
    assert list(tmp_path.iterdir()) == []


# The default pull_down run, which test_reaction.py and the study's stimuli
# read too: on their xdist worker it is simulated once.
@pytest.mark.xdist_group(DEFAULT_RUNS)
@pytest.mark.slow
def test_same_command_same_log(tmp_path, reaction_runs):
    """`simulate pull_down --log` in a new process writes the log that the
    same run, simulated earlier in this test process (the session's
    default run), writes through the same WriteJson: two processes, two
    hash seeds, and one of them has run other simulations before."""
    from incapability.diagrams.reaction import ReactionOptions
    from incapability.diagrams.reaction_run import JudgeRun

    path = tmp_path / "cli.json"
    result = _Cli("simulate", "pull_down", "--log", str(path))
    assert result.returncode == 0, result.stderr
    scenario = LoadScenario("pull_down")
    run = reaction_runs.Run(scenario)
    here = dict(
        reaction_runs.Log(scenario),
        verdict=JudgeRun(run, ReactionOptions().verdict).ToJson(),
    )
    io.WriteJson(tmp_path / "here.json", here)
    logs = [
        Timeless(json.loads((tmp_path / name).read_text()))
        for name in ("cli.json", "here.json")
    ]
    assert logs[0] == logs[1]


# The default lift run, which test_reaction.py and the study's stimuli read
# too: on their xdist worker it is simulated once (tests/reaction_runs.py).
@pytest.mark.xdist_group(DEFAULT_RUNS)
@pytest.mark.slow
def test_lift_grasp_creeps_under_a_millimetre_per_repetition(reaction_runs):
    """The ten-repetition bound (10 mm over ten, then a hold to 60 s;
    the whole run is benchmarks/repetition_drift.py), read per repetition
    on the default three-repetition run: where the hand is at the end of
    each rewind (back at x_f), it may have crept at most 1 mm per
    repetition since the attempts began. (With the cup rigid hydroelastic
    it crept 1.36 mm per repetition; point contact, which the scene keeps
    for a cup lifted along its axis, holds it: scene.PulledAlongItsAxis.)"""
    run = reaction_runs.Run(LoadScenario("lift"))
    distance = np.linalg.norm(run.ee_positions - run.x_f, axis=1)
    first = next(p for p in run.phases if p.name == "attempt_1")
    start = distance[np.flatnonzero(run.times >= first.start)[0]]
    ends = [
        distance[np.flatnonzero(run.times <= p.end)[-1]]
        for p in run.phases
        if p.name.startswith("rewind_")
    ]
    if len(ends) != 3:
        pytest.fail(f"expected three rewinds, got {len(ends)}")
    creep = (ends[-1] - start) / len(ends)
    assert creep <= 0.001, f"{1e3 * creep:.2f} mm per repetition"
