"""`--scene-offset`: a task's scene placed relative to the robot from the
command line."""

import json

import numpy as np

from incapability.diagrams.cli import main as cli
from incapability.models.scenario import LoadScenario


def test_plan_places_the_scene_by_the_flag(tmp_path):
    path = tmp_path / "plan.json"
    argv = ["plan", "pull", "--json", str(path), "--scene-offset"]
    assert cli.main([*argv, "0.05", "0", "-0.03"]) == 0
    plan = json.loads(path.read_text())
    base = LoadScenario("pull")
    np.testing.assert_allclose(
        np.subtract(plan["x_f"], base.x_f), [0.05, 0, -0.03], atol=1e-12
    )
    assert plan["success"]
