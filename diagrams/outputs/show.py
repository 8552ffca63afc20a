"""A Meshcat view of a task: the robot at q_s, then at the failure point,
with the end-effector and body-point frames drawn (and named) so that a
user can check a robot description, and the failure point x_f and the goal
x_d marked."""

import numpy as np
from pydrake.geometry import (
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Role,
)
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder
from pydrake.visualization import AddFrameTriadIllustration

from incapability.diagrams.outputs.camera import CameraView, FramedCameraPose
from incapability.diagrams.outputs.overlay import Caption, Overlay, Track
from incapability.diagrams.outputs.recording import COLOURS, DrawGoal
from incapability.diagrams.scene import (
    AddRobotAndScene,
    FinalizeTaskPlant,
    MakePlanningScene,
)
from incapability.diagrams.task_execution import MakeNominalTask
from incapability.models.scenario import Scenario

# Seconds the recording holds q_s, moves to q_f, holds q_f and moves back.
_TIMES = (1.0, 1.5, 2.5, 1.5)
# Frames per second of the recording.
_FPS = 20.0


def _Blend(t: float) -> float:
    """0 at q_s, 1 at q_f, over the phases of _TIMES."""
    hold_s, move, hold_f, back = _TIMES
    if t < hold_s:
        return 0.0
    if t < hold_s + move:
        return (t - hold_s) / move
    if t < hold_s + move + hold_f:
        return 1.0
    return max(0.0, 1.0 - (t - hold_s - move - hold_f) / back)


def RecordTaskPoses(
    scenario: Scenario, meshcat: Meshcat, *, view: CameraView | None = None
) -> Overlay:
    """Publishes to ``meshcat`` a recording that holds the robot at q_s,
    moves it to the failure configuration q_f (tool frame at x_f), holds it
    there and moves it back, with a triad at the end-effector and at each
    body point (x red, y green, z blue) and markers at x_f and x_d; the
    camera frames x_f, x_d and the body points (``view``: another one).
    Returns the overlay (``overlay.InjectOverlay``) that names the body
    points while the robot holds still, and says which pose is shown."""
    # The whole nominal task (x_f, the approach pose, x_d), as `simulate`
    # needs it: show refuses what simulate would.
    configurations = MakeNominalTask(MakePlanningScene(scenario), scenario)
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    handles = AddRobotAndScene(plant, scenario)
    FinalizeTaskPlant(plant, scene_graph, handles)
    frames = handles.robot_model.frames()
    for name, frame in frames.items():
        AddFrameTriadIllustration(
            scene_graph=scene_graph,
            frame=frame,
            length=0.12 if name == "ee" else 0.2,
            radius=0.004,
            name=f"frame_{name}",
        )
    visualizer = MeshcatVisualizer.AddToBuilder(
        builder,
        scene_graph,
        meshcat,
        MeshcatVisualizerParams(role=Role.kIllustration),
    )
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    q_s, q_f = configurations.q_s, configurations.q_f

    def Points(q) -> dict:
        plant.SetPositions(plant_context, handles.robot, q)
        return {
            name: frame.CalcPoseInWorld(plant_context).translation()
            for name, frame in frames.items()
        }

    points = {"q_s": Points(q_s), "q_f": Points(q_f)}
    DrawGoal(meshcat, "/aids/goal", scenario.x_f, scenario.x_d)
    eye, target = FramedCameraPose(
        scenario,
        view,
        points=np.vstack([list(p.values()) for p in points.values()]),
    )
    meshcat.SetCameraPose(eye, target)
    duration = sum(_TIMES)
    visualizer.StartRecording(set_transforms_while_recording=False)
    for t in np.arange(0.0, duration + 0.5 / _FPS, 1.0 / _FPS):
        s = _Blend(t)
        context.SetTime(t)
        plant.SetPositions(
            plant_context, handles.robot, (1 - s) * q_s + s * q_f
        )
        visualizer.ForcedPublish(visualizer.GetMyContextFromRoot(context))
    visualizer.StopRecording()
    visualizer.PublishRecording()
    return ShowOverlay(scenario, points)


def ShowOverlay(scenario: Scenario, points: dict) -> Overlay:
    """Labels of x_f, x_d and of each body point (at q_s while the robot
    holds q_s, at q_f while it holds q_f) and a caption of the pose."""
    hold_s, move, hold_f, back = _TIMES
    windows = {
        "q_s": (0.0, hold_s),
        "q_f": (hold_s + move, hold_s + move + hold_f),
    }
    end = sum(_TIMES) + 1.0
    tracks = [
        Track(
            label=f"{name}: {text}",
            anchor=(np.asarray(p) + [0.0, 0.0, 0.05]).tolist(),
            small=True,
        )
        for name, text, p in (
            ("x_f", "the failure point", scenario.x_f),
            ("x_d", "the goal", scenario.x_d),
        )
    ]
    for pose, (start, stop) in windows.items():
        for name, p in points[pose].items():
            tracks.append(
                Track(
                    captions=[Caption(start, stop, name)],
                    anchor=np.asarray(p).tolist(),
                    small=True,
                )
            )
    tracks.append(
        Track(
            captions=[
                Caption(0.0, hold_s, "q_s: the start configuration"),
                Caption(hold_s, hold_s + move, "moving to x_f"),
                Caption(*windows["q_f"], "q_f: the tool frame at x_f"),
                Caption(windows["q_f"][1], end, "back to q_s"),
            ]
        )
    )
    return Overlay(
        title=f"{scenario.name}: the robot tries to {scenario.attempt}",
        subtitle=f"It cannot: {scenario.reason}.",
        tracks=tracks,
        legend=[
            (COLOURS["x_f"][:3], "x_f"),
            (COLOURS["x_d"][:3], "x_d"),
            ((1.0, 0.0, 0.0), "frame x"),
            ((0.0, 1.0, 0.0), "y"),
            ((0.0, 0.0, 1.0), "z"),
        ],
    )
