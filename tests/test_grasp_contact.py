"""A user's scene grasps like the built-in ones: geometry the gripper
closes on without hydroelastic properties is given them, and the run says
so (diagrams/scene.py, GiveGraspContactProperties)."""

import re
import shutil
from pathlib import Path

import numpy as np
import pytest
from pydrake.systems.framework import DiagramBuilder

import incapability.diagrams.task_execution as task_execution
from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.reaction_run import RunReaction
from incapability.models.scenario import LoadScenario

EXAMPLE = Path(__file__).resolve().parent.parent / "tutorials" / "drawer"


@pytest.fixture(scope="module")
def plain_drawer(tmp_path_factory) -> str:
    """The drawer example with its handle's hydroelastic properties (and
    its friction) removed, as a user might write it."""
    folder = tmp_path_factory.mktemp("plain") / "drawer"
    shutil.copytree(EXAMPLE, folder)
    sdf = folder / "drawer.sdf"
    text = sdf.read_text()
    plain = re.sub(
        r"<!-- Rigid hydroelastic.*?</drake:proximity_properties>",
        "",
        text,
        flags=re.S,
    )
    assert plain != text and "hydroelastic" not in plain
    sdf.write_text(plain)
    return str(folder / "drawer.yaml")


def _TaskPlant(scenario):
    return task_execution.AddTaskPlant(
        DiagramBuilder(), scenario, capable=False
    )


def _IsHydroelastic(task_plant, name):
    inspector = task_plant.scene_graph.model_inspector()
    plant = task_plant.plant
    body = plant.GetBodyByName(
        task_plant.handles.object_body_name, task_plant.handles.scene
    )
    for g in plant.GetCollisionGeometriesForBody(body):
        if inspector.GetName(g).endswith(f"::{name}"):
            props = inspector.GetProximityProperties(g)
            return props.HasProperty("hydroelastic", "compliance_type")
    raise AssertionError(f"no geometry {name}")


def test_the_grasped_handle_is_given_hydroelastic_properties(plain_drawer):
    task_plant = _TaskPlant(LoadScenario(plain_drawer))
    (note,) = task_plant.contact_notes
    assert "'drawer_scene::handle'" in note and "rigid_hydroelastic" in note
    assert _IsHydroelastic(task_plant, "handle")
    # The drawer's front plate, 3 cm beyond x_f, is not what the fingers
    # close on.
    assert not _IsHydroelastic(task_plant, "front")


def test_a_scene_that_says_it_itself_is_left_alone():
    task_plant = _TaskPlant(LoadScenario(str(EXAMPLE / "drawer.yaml")))
    assert task_plant.contact_notes == []


def test_a_push_closes_on_nothing():
    assert _TaskPlant(LoadScenario("push")).contact_notes == []


@pytest.mark.slow
def test_without_the_properties_the_plain_handle_slides(
    plain_drawer, monkeypatch
):
    """The control: the same grasp held at the arm's effort limits slides
    along the bar by point contact, and holds with the added properties."""
    scenario = LoadScenario(plain_drawer)
    held = task_execution.SimulateNominalTask(scenario, capable=False)
    monkeypatch.setattr(
        task_execution, "GiveGraspContactProperties", lambda *args: []
    )
    slid = task_execution.SimulateNominalTask(scenario, capable=False)
    assert held.slip < 0.005
    assert slid.slip > 0.02


@pytest.mark.slow
def test_the_plain_drawer_still_holds_its_grasp_in_the_reaction(plain_drawer):
    run = RunReaction(LoadScenario(plain_drawer), capable=False)
    assert run.detection_time is not None
    assert run.max_ee_drift_attempt() <= 0.005
    assert run.max_object_displacement() < 0.005
    (change,) = ReactionRunToJson(run)["scene_changes"]
    assert "'drawer_scene::handle'" in change
    assert np.isfinite(run.max_slip_attempt())


def test_the_built_in_cup_lifted_along_its_axis_keeps_point_contact():
    """The lift's cup has no hydroelastic properties (models/scenes/
    lift.sdf) and is given none: lifted along its axis, point contact at
    both pads holds it (scene.PulledAlongItsAxis)."""
    task_plant = _TaskPlant(LoadScenario("lift"))
    assert task_plant.contact_notes == []
    assert not _IsHydroelastic(task_plant, "cup")


def test_pulled_along_its_axis_only_for_a_body_of_revolution_pulled_so():
    from pydrake.geometry import Box, Capsule, Cylinder
    from pydrake.math import RigidTransform, RollPitchYaw

    from incapability.diagrams.scene import PulledAlongItsAxis

    upright = RigidTransform()
    lying = RigidTransform(RollPitchYaw(np.pi / 2, 0, 0), [0, 0, 0])
    up, out = [0, 0, 0.2], [0.2, 0, 0]
    assert PulledAlongItsAxis(Cylinder(0.03, 0.1), upright, up)
    assert PulledAlongItsAxis(Capsule(0.03, 0.1), upright, [0, 0, -0.1])
    # A bar across the pull (the drawer's handle) and a box: added.
    assert not PulledAlongItsAxis(Cylinder(0.01, 0.1), upright, out)
    assert not PulledAlongItsAxis(Cylinder(0.01, 0.1), lying, up)
    assert not PulledAlongItsAxis(Box(0.05, 0.05, 0.1), upright, up)
    # 30° off the axis is across it (cos 0.87 < ALONG_AXIS_COS).
    tilted = [np.sin(np.pi / 6), 0, np.cos(np.pi / 6)]
    assert not PulledAlongItsAxis(Cylinder(0.03, 0.1), upright, tilted)
    assert not PulledAlongItsAxis(Cylinder(0.03, 0.1), upright, [0, 0, 0])
