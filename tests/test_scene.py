"""The scene builder's own parts on real plants: the scene's SDFormat text
moved and made heavier, the robot's default positions, the planning
scene, and the task configurations (q_f puts the tool at x_f; an
unreachable x_f is refused naming the field). (Building and simulating
the full task plant is tested in test_task_execution.py.)"""

import dataclasses as dc
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
import pytest

import incapability.diagrams.scene as mut
from incapability.models.scenario import LoadScenario, ScenarioError

LIFT_SDF = (
    Path(mut.__file__).resolve().parents[1] / "models" / "scenes" / "lift.sdf"
)
SCENE = """<sdf version="1.9"><model name="m">{pose}
<link name="a"/></model></sdf>"""


def _ModelPose(text):
    return [
        float(v)
        for v in ElementTree.fromstring(text).find("model/pose").text.split()
    ]


def test_scene_moved_translates_the_models_own_pose():
    moved = mut.SceneMoved(SCENE.format(pose=""), [0.1, -0.2, 0.0], "here")
    assert _ModelPose(moved) == [0.1, -0.2, 0.0, 0, 0, 0]
    posed = SCENE.format(pose="<pose>1 2 3 0 0 0.5</pose>")
    assert _ModelPose(mut.SceneMoved(posed, [1, 1, 1], "here")) == [
        2,
        3,
        4,
        0,
        0,
        0.5,
    ]


@pytest.mark.parametrize(
    "text, words",
    [
        ("<sdf><model", "here: "),
        ('<sdf version="1.9"><world name="w"/></sdf>', "no top-level <model>"),
        (
            SCENE.format(pose='<pose relative_to="a">0 0 0 0 0 0</pose>'),
            "six numbers",
        ),
        (SCENE.format(pose="<pose>0 0 0</pose>"), "six numbers"),
    ],
)
def test_a_scene_that_cannot_be_moved_is_named(text, words):
    with pytest.raises(ScenarioError, match=words):
        mut.SceneMoved(text, [0, 0, 0.1], "here")


def test_scene_with_mass_scales_the_inertia_too():
    root = ElementTree.fromstring(
        mut.SceneWithMass(str(LIFT_SDF), "cup", 1.0, "w")
    )
    (cup,) = [link for link in root.iter("link") if link.get("name") == "cup"]
    assert float(cup.find("inertial/mass").text) == 1.0
    # 0.25 kg in the file: four times the mass, four times the inertia.
    ixx = float(cup.find("inertial/inertia/ixx").text)
    assert ixx == pytest.approx(4 * 0.000376562)
    with pytest.raises(ScenarioError, match="no <link name='mug'>"):
        mut.SceneWithMass(str(LIFT_SDF), "mug", 1.0, "w")
    with pytest.raises(ScenarioError, match="w: .*missing.sdf"):
        mut.SceneWithMass(
            str(LIFT_SDF.with_name("missing.sdf")), "cup", 1.0, "w"
        )


@pytest.fixture(scope="module")
def lift():
    scenario = LoadScenario("lift")
    return scenario, mut.MakePlanningScene(scenario)


def test_default_positions_are_zero_or_mid_range_then_overridden(lift):
    _, scene = lift
    plant, robot = scene.plant, scene.handles.robot
    q = mut.DefaultRobotPositions(plant, robot, {})
    names = plant.GetPositionNames(robot, add_model_instance_prefix=False)
    by_name = dict(zip(names, q, strict=True))
    # r_elbow_flex's limits [-2.121, -0.15] exclude 0: mid-range.
    assert by_name["r_elbow_flex_q"] == pytest.approx(0.5 * (-2.121 - 0.15))
    assert by_name["base_x_x"] == 0.0
    q = mut.DefaultRobotPositions(
        plant, robot, {"base_x": 0.3}, {"base_x": 0.1}
    )
    assert dict(zip(names, q, strict=True))["base_x_x"] == 0.3
    with pytest.raises(ScenarioError, match="start_positions.r_elbow_flex"):
        mut.DefaultRobotPositions(plant, robot, {"r_elbow_flex": 0.5})
    with pytest.raises(ScenarioError, match="unknown joint.*elbow_nope"):
        mut.DefaultRobotPositions(plant, robot, {"elbow_nope": 0.0})


def test_the_planning_scene_welds_the_object(lift):
    scenario, scene = lift
    assert scene.diagram.get_name() == "planning_scene_lift"
    # The robot's positions only: the cup is welded, not free.
    assert scene.plant.num_positions() == scene.plant.num_positions(
        scene.handles.robot
    )
    assert scene.robot.config.name == "pr2_like"


def test_q_f_puts_the_tool_at_x_f_and_an_unreachable_x_f_is_named(lift):
    scenario, scene = lift
    configurations = mut.SolveTaskConfigurations(scene, scenario)
    context = scene.plant.CreateDefaultContext()
    scene.plant.SetPositions(context, configurations.q_f)
    p_WT = scene.robot.ee_frame.CalcPoseInWorld(context).translation()
    np.testing.assert_allclose(p_WT, scenario.x_f, atol=1e-3)
    # The base stays where q_s has it.
    base = scene.robot.base_positions
    np.testing.assert_array_equal(
        configurations.q_f[base], configurations.q_s[base]
    )
    far = dc.replace(scenario, x_f=np.array([3.0, 0.0, 0.8]))
    with pytest.raises(mut.UnreachableTarget, match="field 'x_f'") as e:
        mut.SolveTaskConfigurations(scene, far)
    assert e.value.field == "x_f"
    np.testing.assert_array_equal(e.value.p_WT, [3.0, 0.0, 0.8])
