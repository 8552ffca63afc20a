"""The run record: a ReactionRun read back from its JSON log is the run
(LoadReactionRun), its time windows, and the x_f every output shows."""

import json

import numpy as np
import pytest
from synthetic_run import SyntheticRun

import incapability.diagrams.outputs.reaction_log as mut
from incapability.diagrams.outputs.plots import BodyPaths
from incapability.diagrams.reaction_run import (
    FiniteOrNone,
    JudgeRun,
    RunReaction,
)
from incapability.models import InputError
from incapability.models.scenario import LoadScenario
from incapability.systems.task_sequencing import Phase


@pytest.fixture(scope="module")
def run():
    return RunReaction(LoadScenario("lift"))


def _Write(path, log):
    path.write_text(json.dumps(log))
    return path


def test_a_loaded_run_is_the_run(run, tmp_path):
    log = mut.ReactionRunToJson(run)
    loaded = mut.LoadReactionRun(_Write(tmp_path / "run.json", log))
    assert loaded.plant_states is None
    assert loaded.robot.name == run.robot.name
    assert loaded.robot.model == run.robot.model
    for field in (
        "times",
        "positions",
        "ee_positions",
        "object_positions",
        "object_poses",
        "diagnostics",
        "x_f",
        "x_f_scenario",
        "x_d",
    ):
        np.testing.assert_allclose(
            getattr(loaded, field), getattr(run, field), err_msg=field
        )
    # The slip, recomputed from the object's logged poses.
    np.testing.assert_allclose(loaded.ee_in_object, run.ee_in_object, atol=1e-9)
    assert loaded.phases == run.phases
    assert [p.knots.tolist() for p in loaded.plans] == [
        p.knots.tolist() for p in run.plans
    ]
    # Written again, the log is the same (the documented JSON).
    again = mut.ReactionRunToJson(loaded)
    assert again.keys() == log.keys()
    for key in log:
        if key == "max_slip_attempt":
            assert again[key] == pytest.approx(log[key], abs=1e-9)
        else:
            assert again[key] == log[key], key
    assert JudgeRun(loaded).ToJson() == JudgeRun(run).ToJson()


def test_a_version_1_log_is_of_the_pr2_like_without_poses(run, tmp_path):
    log = mut.ReactionRunToJson(run)
    v1 = {
        k: v
        for k, v in log.items()
        if k not in mut._ROBOT_KEYS and k != "object_poses"
    }
    v1["schema_version"] = 1
    loaded = mut.LoadReactionRun(_Write(tmp_path / "v1.json", v1))
    assert loaded.robot.name == "pr2_like"
    assert loaded.object_poses is None and loaded.ee_in_object is None
    assert loaded.max_slip_attempt() is None
    assert BodyPaths(loaded, loaded.positions[:1])["ee"].shape == (1, 3)


def test_a_log_whose_robot_is_gone_names_it(run, tmp_path):
    log = dict(mut.ReactionRunToJson(run), robot_file="/no/such/robot.yaml")
    path = _Write(tmp_path / "gone.json", log)
    with pytest.raises(InputError, match="gone.json: its robot.*no/such"):
        mut.LoadReactionRun(path)


def test_windows_merge_adjacent_phases_and_mask_the_samples():
    dut = SyntheticRun(
        times=np.arange(7.0),
        positions=np.zeros((7, 2)),
        phases=[
            ("task", 0.0, 1.0),
            ("attempt_1", 1.0, 2.0),
            ("rewind_1", 2.0, 3.0),
            ("hold", 3.0, 4.0),
            ("attempt_2", 4.0, 5.0),
            ("hold", 5.0, 6.0),
        ],
        x_f=[0, 0, 0],
        x_d=[1, 0, 0],
    )
    assert dut.Windows() == [(1.0, 3.0), (4.0, 5.0)]
    assert dut.Windows(Phase.ATTEMPT) == [(1.0, 2.0), (4.0, 5.0)]
    assert dut.reacting().tolist() == [0, 1, 1, 1, 1, 1, 0]
    assert dut.InWindows(Phase.HOLD).tolist() == [0, 0, 0, 1, 1, 1, 1]


def test_the_shown_x_f_is_the_measured_one():
    kw = dict(
        times=[0.0, 1.0],
        positions=np.zeros((2, 2)),
        phases=[("task", 0.0, 1.0)],
        x_d=[1, 0, 0],
    )
    dut = SyntheticRun(x_f=[0.1, 0.2, 0.3], **kw)
    dut.x_f_scenario = np.array([0.0, 0.2, 0.3])
    np.testing.assert_array_equal(dut.FailurePoint(), [0.1, 0.2, 0.3])
    dut.x_f = None
    np.testing.assert_array_equal(dut.FailurePoint(), [0.0, 0.2, 0.3])


def test_finite_or_none():
    assert FiniteOrNone(None) is None
    assert FiniteOrNone(float("nan")) is None
    assert FiniteOrNone(float("inf")) is None
    assert FiniteOrNone(np.float64(2.5)) == 2.5
    assert type(FiniteOrNone(np.float64(2.5))) is float
