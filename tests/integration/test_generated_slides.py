"""Generated slides whose hand grasps the object (a sliding panel, a
window sash, a drawer; `incapability bench generate`, seed 0): the task's
goal keeps the hand's orientation, and a capable panel gets to x_d in the
task's own time (issue 20: with the goal's orientation free, the hand
turned about the panel's bar against its grip and the run ended 20 mm
short of x_d, still closing with a time constant near 6 s)."""

import numpy as np
import pytest

from incapability.diagrams.bench.families import FAMILIES
from incapability.diagrams.bench.generate import GenerateBench
from incapability.diagrams.reaction_run import RunReaction
from incapability.diagrams.scene import MakePlanningScene
from incapability.diagrams.task_execution import (
    SLIDE_ORIENTATION_TOLERANCE,
    MakeNominalTask,
)
from incapability.models.scenario import LoadScenario
from incapability.systems.task_sequencing import Phase

SLIDES = ["drawer_pull", "window_up", "panel_slide"]


@pytest.fixture(scope="module")
def tasks(tmp_path_factory) -> dict:
    """One generated task per family (seed 0), by family: its YAML path."""
    out = tmp_path_factory.mktemp("slides")
    manifest = GenerateBench(n=len(FAMILIES), seed=0, out=out, builtin=False)
    return {t.family: str(out / t.task) for t in manifest.tasks}


def _ToolRotation(planning_scene, q):
    plant = planning_scene.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    return planning_scene.robot.ee_frame.CalcPoseInWorld(context).rotation()


@pytest.mark.parametrize("family", SLIDES)
def test_the_goal_of_a_grasped_slide_keeps_the_hand_orientation(tasks, family):
    """The tool's rotation from q_f to q_goal (the angle of R_f⁻¹ R_goal).
    With the orientation free it was 0.017 (drawer), 0.314 (window) and
    0.136 rad (panel) on these tasks."""
    scenario = LoadScenario(tasks[family])
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    R_f = _ToolRotation(planning_scene, nominal.q_f)
    R_goal = _ToolRotation(planning_scene, nominal.q_goal)
    angle = (R_f.inverse() @ R_goal).ToAngleAxis().angle()
    assert angle <= SLIDE_ORIENTATION_TOLERANCE + 1e-6


@pytest.mark.slow
def test_a_capable_sliding_panel_reaches_its_goal(tasks):
    """The capable panel (panel_slide_0006), default options: no detection,
    and the hand within 5 mm of x_d when the task's command has arrived
    (the hold begins) and when the run ends, settle_time later. Before:
    23.2 mm at the hold, 19.8 mm at the end."""
    scenario = LoadScenario(tasks["panel_slide"])
    run = RunReaction(scenario, capable=True)
    assert run.detection_time is None, run.detection_reason
    assert [p.kind for p in run.phases] == [
        Phase.APPROACH,
        Phase.TASK,
        Phase.HOLD,
    ]
    hold = run.phases[-1].start
    i = int(np.argmin(np.abs(run.times - hold)))
    assert np.linalg.norm(run.ee_positions[i] - run.x_d) <= 0.005
    assert run.final_ee_error() <= 0.005
    # The panel followed the hand (it is what moved the hand there).
    span = np.linalg.norm(scenario.displacement)
    assert run.max_object_displacement() >= span - 0.005
