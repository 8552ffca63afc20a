"""The run record's JSON log: a ReactionRun read back from it is the run
(LoadReactionRun), version 1 logs included, and a log whose robot is
gone is named."""

import json

import numpy as np
import pytest

import incapability.diagrams.outputs.reaction_log as mut
from incapability.diagrams.outputs.plots import BodyPaths
from incapability.diagrams.reaction_run import (
    JudgeRun,
    RunReaction,
)
from incapability.models import InputError
from incapability.models.scenario import LoadScenario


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
