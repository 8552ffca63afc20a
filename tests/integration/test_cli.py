"""The command line, run as a user would, in a subprocess."""

import re
import subprocess
import sys

import numpy as np

from incapability.models.scenario import BuiltinTaskNames, LoadScenario


def _Run(*args, cwd=None, timeout=300):
    return subprocess.run(
        [sys.executable, "-m", "incapability.diagrams.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=timeout,
    )


def test_tasks():
    result = _Run("tasks")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.strip().splitlines()
    assert [line.split()[0] for line in lines] == BuiltinTaskNames()
    assert "base fixed" in lines[0] and "base moves" in lines[1]


def test_show_writes_self_contained_html(tmp_path):
    out = tmp_path / "sub" / "lift.html"
    result = _Run("show", "lift", "--html", str(out))
    assert result.returncode == 0, result.stderr
    html = out.read_text()
    assert len(html) > 100_000
    # Self-contained: every script is inline, no tag loads a URL.
    assert not re.search(r"<script[^>]+src=", html)
    assert not re.search(r"<link[^>]+href=[\"']https?:", html)


def test_unknown_task_is_a_usage_error(tmp_path):
    result = _Run("show", "lfit", "--html", str(tmp_path / "x.html"))
    assert result.returncode == 2
    assert "unknown task 'lfit'" in result.stderr
    assert "Traceback" not in result.stderr
    assert not (tmp_path / "x.html").exists()


def test_plan_writes_the_documented_json(tmp_path):
    import json

    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    out = tmp_path / "lift.json"
    result = _Run("plan", "lift", "--json", str(out), "--knots", "6")
    assert result.returncode == 0, result.stderr
    plan = json.loads(out.read_text())
    for key in (
        "schema_version task robot robot_file model_file package_xmls "
        "position_names knots ee_frame body_frames x_f x_d cost distance k "
        "lambda alpha objective solve_time_s seeds_tried success status"
    ).split():
        assert key in plan, key
    assert plan["schema_version"] == 2
    assert plan["success"] and plan["task"] == "lift"
    assert plan["robot"] == "pr2_like"
    # The values are the scenario's, not just the keys.
    scenario = LoadScenario("lift")
    np.testing.assert_allclose(plan["x_f"], scenario.x_f)
    np.testing.assert_allclose(plan["x_d"], scenario.x_d)
    assert plan["k"] == 3.0 and plan["lambda"] == 20.0
    assert len(plan["knots"]) == 6
    assert plan["body_frames"] == {
        "base": "base",
        "shoulder": "shoulder",
        "elbow": "elbow",
    }
    # The model file loads in a bare pydrake Parser and matches the names.
    plant = MultibodyPlant(0.0)
    parser = Parser(plant)
    for package_xml in plan["package_xmls"]:
        parser.package_map().AddPackageXml(package_xml)
    parser.AddModels(plan["model_file"])
    plant.Finalize()
    assert list(plant.GetPositionNames()) == plan["position_names"]


def test_plan_rejects_bad_options(tmp_path):
    result = _Run("plan", "lift", "--cost", "nope")
    assert result.returncode == 2 and "invalid choice" in result.stderr
    result = _Run("plan", "lift", "--lam", "-1")
    assert result.returncode == 2 and "lam" in result.stderr
    assert "Traceback" not in result.stderr


def test_compare_writes_tables_and_figures(tmp_path):
    result = _Run("compare", "--tasks", "lift", "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    lines = (tmp_path / "comparison.csv").read_text().splitlines()
    header = lines[0].split(",")
    rows = [
        dict(zip(header, line.split(","), strict=True)) for line in lines[1:]
    ]
    # 3 costs × 3 distances, each with full and with fixed-base kinematics
    # (the paper's footnote 3).
    assert sorted(
        (r["kinematics"], r["cost"], r["distance"]) for r in rows
    ) == sorted(
        (k, c, d)
        for k in ("full", "fixed_base")
        for c in ("ee", "b", "q")
        for d in ("proj", "dot", "l2")
    )
    assert "| lift |" in (tmp_path / "comparison.md").read_text()
    png = (tmp_path / "lift.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 20_000


def test_sweep_covers_the_papers_grid(tmp_path):
    result = _Run("sweep", "--task", "lift", "--out", str(tmp_path))
    assert result.returncode == 0, result.stderr
    lines = (tmp_path / "sweep_lift_ee_proj.csv").read_text().splitlines()
    # The 5 × 5 grid, with full and with fixed-base kinematics.
    assert len(lines) == 1 + 2 * 5 * 5
    header = lines[0].split(",")
    rows = [
        dict(zip(header, line.split(","), strict=True)) for line in lines[1:]
    ]
    for kinematics in ("full", "fixed_base"):
        mine = [r for r in rows if r["kinematics"] == kinematics]
        grid = {(float(r["lam"]), float(r["alpha"])) for r in mine}
        assert grid == {
            (lam, alpha)
            for lam in (10, 20, 40, 80, 160)
            for alpha in (0, 0.3, 0.6, 1, 2)
        }
        assert all(r["success"] == "True" for r in mine)
    # A weaker smoothness term (larger λ) never moves the elbow less.
    full = [r for r in rows if r["kinematics"] == "full"]
    by_lam = {float(r["lam"]): float(r["elbow_norm"]) for r in full}
    norms = [by_lam[lam] for lam in sorted(by_lam)]
    assert all(b >= a - 1e-3 for a, b in zip(norms, norms[1:], strict=False))


def test_simulate_log_and_plot(tmp_path):
    import json

    log_path = tmp_path / "lift.json"
    result = _Run("simulate", "lift", "--capable", "--log", str(log_path))
    assert result.returncode == 0, result.stderr
    assert "not stuck" in result.stdout
    log = json.loads(log_path.read_text())
    for key in (
        "schema_version task variant baseline model_file package_xmls "
        "position_names ee_frame body_frames times positions "
        "object_positions detection_time x_f x_d plans phases "
        "max_ee_drift_attempt max_object_displacement"
    ).split():
        assert key in log, key
    assert log["variant"] == "capable" and log["detection_time"] is None
    assert np.diff(log["times"]).max() <= 0.02 + 1e-9
    assert len(log["positions"]) == len(log["times"])
    assert len(log["positions"][0]) == len(log["position_names"])
    result = _Run("plot", str(log_path), "--out", str(tmp_path / "plots"))
    assert result.returncode == 0, result.stderr
    for name in ("timeline.png", "body_paths.png"):
        assert (tmp_path / "plots" / name).read_bytes().startswith(b"\x89PNG")
    result = _Run(
        "plot", str(tmp_path / "missing.json"), "--out", str(tmp_path)
    )
    assert result.returncode == 2 and "Traceback" not in result.stderr


def test_simulate_that_drake_cannot_step_exits_2_naming_the_cause(tmp_path):
    """A run Drake stops (here strict hydroelastic contact, asked for in
    the options, meets the scene's point-contact boxes at the first step):
    exit 2 with the time and Drake's reason, no traceback, no log."""
    options = tmp_path / "options.yaml"
    options.write_text("plant: {contact_model: hydroelastic}\n")
    log_path = tmp_path / "push.json"
    result = _Run(
        "simulate", "push", "--options", str(options), "--log", str(log_path)
    )
    assert result.returncode == 2, (result.stdout, result.stderr)
    assert "the simulation failed at t = 0.001 s" in result.stderr
    assert "without hydroelastic representation" in result.stderr
    assert "Traceback" not in result.stderr
    assert not log_path.exists()
