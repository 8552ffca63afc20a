"""The benchmark's task generator: deterministic, loadable, reachable."""

import dataclasses as dc

import numpy as np
import pytest

import incapability.diagrams.bench.generate as mut
from incapability.diagrams.bench.families import FAMILIES, DirectionLabel
from incapability.diagrams.cli.main import main
from incapability.diagrams.scene import (
    MakePlanningScene,
    SolveTaskConfigurations,
)
from incapability.models.scenario import LoadScenario

N = len(FAMILIES)


@pytest.fixture(scope="module")
def bench(tmp_path_factory):
    out = tmp_path_factory.mktemp("bench")
    return out, mut.GenerateBench(n=N, seed=0, out=out)


def _Files(folder):
    return {
        p.relative_to(folder): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def test_every_family_and_the_builtin_tasks(bench):
    _, manifest = bench
    families = [t.family for t in manifest.tasks]
    assert families[:N] == list(FAMILIES)
    assert families[N:] == ["builtin"] * 5
    assert all(t.reachable for t in manifest.tasks)


def test_generation_is_deterministic_for_a_seed(bench, tmp_path):
    folder, manifest = bench
    again = mut.GenerateBench(n=N, seed=0, out=tmp_path / "a")
    assert _Files(folder) == _Files(tmp_path / "a")
    assert dc.asdict(again) == dc.asdict(manifest)
    other = mut.GenerateBench(n=2, seed=1, out=tmp_path / "b", builtin=False)
    assert (tmp_path / "b" / "tasks" / "cup_lift_0000.yaml").read_bytes() != (
        folder / "tasks" / "cup_lift_0000.yaml"
    ).read_bytes()
    # A task does not depend on how many are generated.
    assert other.tasks[0].seed == [1, 0]
    fewer = mut.GenerateBench(n=2, seed=0, out=tmp_path / "c", builtin=False)
    assert fewer.tasks[1] == manifest.tasks[1]


def test_every_scene_loads_and_every_x_f_is_reachable(bench):
    folder, manifest = bench
    for task in manifest.tasks[:N]:
        scenario = LoadScenario(str(folder / task.task))
        # The scene is resolved against the YAML's folder.
        assert scenario.scene == str(folder / "scenes" / f"{task.task_id}.sdf")
        planning_scene = MakePlanningScene(scenario)
        assert planning_scene.plant.HasBodyNamed(scenario.task_object.body)
        q_f = SolveTaskConfigurations(planning_scene, scenario).q_f
        context = planning_scene.plant.CreateDefaultContext()
        planning_scene.plant.SetPositions(context, q_f)
        p_WT = planning_scene.robot.ee_frame.CalcPoseInWorld(
            context
        ).translation()
        np.testing.assert_allclose(p_WT, scenario.x_f, atol=2e-3)
        assert task.direction == DirectionLabel(scenario.displacement)


def test_manifest_round_trip(bench):
    folder, manifest = bench
    assert dc.asdict(mut.LoadManifest(folder)) == dc.asdict(manifest)


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--n", "-3"], ["--n", "[0, 100000]"]),
        (["--n", "lots"], ["--n", "'lots'"]),
        (["--robot", "no_such_robot"], ["no_such_robot"]),
    ],
)
def test_bad_input_exits_2(argv, words, tmp_path, capsys):
    try:
        code = main(["bench", "generate", "--out", str(tmp_path)] + argv)
    except SystemExit as e:
        code = e.code
    assert code == 2
    err = capsys.readouterr().err
    assert all(w in err for w in words), err


# What each family's grasp was in the PR2-like's gripper values before the
# families wrote it in the object's terms: (open, command) per finger, m.
PR2_GRIPPER = {
    "cup_lift": lambda p: (0.045, round(p["radius"] - 0.002, 4)),
    "table_box": lambda p: (0.0, 0.0),
    "drawer_pull": lambda p: (0.04, 0.007),
    "lever_down": lambda p: (0.04, 0.009),
    "crate_push": lambda p: (0.0, 0.0),
    "window_up": lambda p: (0.04, 0.007),
    "panel_slide": lambda p: (0.04, 0.007),
}


def test_grasps_are_in_the_objects_terms(bench):
    """A generated task says what it grasps (width and squeeze), not a
    robot's gripper values: the PR2-like gets the values it had, and
    mobile_ur its own, with no per-robot gripper entries."""
    folder, manifest = bench
    for task in manifest.tasks[:N]:
        text = (folder / task.task).read_text()
        assert "grasp:" in text, task.task_id
        assert "gripper_open" not in text, task.task_id
        assert "gripper_command" not in text, task.task_id
        pr2 = LoadScenario(str(folder / task.task), robot="pr2_like")
        expected = PR2_GRIPPER[task.family](task.params)
        if task.family == "table_box" and task.direction == "back":
            expected = (0.04, 0.007)
        assert (pr2.gripper_open, pr2.gripper_command) == pytest.approx(
            expected, abs=1e-9
        ), task.task_id
        ur = LoadScenario(str(folder / task.task), robot="mobile_ur")
        assert (ur.gripper_open, ur.gripper_command) == pytest.approx(
            expected, abs=1e-9
        ), task.task_id
