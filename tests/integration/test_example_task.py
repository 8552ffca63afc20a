"""The worked example of a user's own task (tutorials/drawer/, README
"Your own task"), end to end from a copy of its folder elsewhere: it
plans, the locked drawer is detected and expressed, the capable one
opens to x_d."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

EXAMPLE = Path(__file__).resolve().parents[2] / "tutorials" / "drawer"


def _Cli(*args, cwd):
    return subprocess.run(
        [sys.executable, "-m", "incapability.diagrams.cli", *args],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=cwd,
    )


@pytest.fixture(scope="module")
def moved(tmp_path_factory):
    """The example folder copied somewhere else: relative paths hold."""
    folder = tmp_path_factory.mktemp("elsewhere") / "drawer"
    shutil.copytree(EXAMPLE, folder)
    return folder


def test_it_plans_and_shows(moved):
    result = _Cli("plan", "drawer.yaml", "--json", "out/plan.json", cwd=moved)
    assert result.returncode == 0, result.stderr
    assert "drawer: success" in result.stdout
    plan = json.loads((moved / "out/plan.json").read_text())
    np.testing.assert_allclose(plan["x_f"], [0.73, -0.2, 0.80])
    np.testing.assert_allclose(plan["x_d"], [0.53, -0.2, 0.80])
    result = _Cli("show", "drawer.yaml", "--html", "out/show.html", cwd=moved)
    assert result.returncode == 0, result.stderr


@pytest.mark.slow
@pytest.mark.parametrize("capable", [False, True])
def test_it_runs_end_to_end(moved, capable):
    log_path = moved / f"out/{capable}.json"
    result = _Cli(
        "simulate",
        "drawer.yaml",
        *(["--capable"] if capable else []),
        "--log",
        str(log_path),
        cwd=moved,
    )
    assert result.returncode == 0, result.stderr
    log = json.loads(log_path.read_text())
    names = [p["name"] for p in log["phases"]]
    objects = np.asarray(log["object_positions"])
    if capable:
        assert log["detection_time"] is None
        assert names == ["approach", "task", "hold"]
        moved_by = objects[-1] - objects[0]
        np.testing.assert_allclose(moved_by, [-0.2, 0.0, 0.0], atol=0.02)
    else:
        assert log["detection_time"] is not None
        assert names.count("attempt_1") == 1 and "rewind_3" in names
        assert log["max_object_displacement"] < 0.005
        assert log["max_ee_drift_attempt"] < 0.01
        assert all(p["success"] for p in log["plans"])
