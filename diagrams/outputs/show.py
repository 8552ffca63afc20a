"""A Meshcat view of a task: the robot at q_s, then at the failure point,
with the end-effector and body-point frames drawn (and named) so that a
user can check a robot description, and the failure point x_f and the goal
x_d marked (the markers and the words of recordings: ``vocabulary``).

The triads are short (8 cm; the end-effector's 6 cm) so that they do not
cross the arm, in the usual x red, y green, z blue, which no marker
uses; x_f and x_d are drawn over the scene (x_f is inside the cup), and
x_f's name sits below it, clear of the end-effector's."""

import dataclasses as dc

import numpy as np
from pydrake.geometry import (
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Rgba,
    Role,
    Sphere,
)
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder
from pydrake.visualization import AddFrameTriadIllustration

from incapability.diagrams.approach import PathWarnings
from incapability.diagrams.outputs.camera import CameraView, FramedCameraPose
from incapability.diagrams.outputs.overlay import (
    Caption,
    LegendItem,
    NodeStyle,
    Overlay,
    Track,
)
from incapability.diagrams.outputs.recording import DrawGoal, GoalStyles
from incapability.diagrams.outputs.vocabulary import (
    AXIS_COLOURS,
    COLOURS,
    Legend,
    Rgb,
    Subtitle,
    Title,
)
from incapability.diagrams.scene import (
    AddRobotAndScene,
    FinalizeTaskPlant,
    MakePlanningScene,
    StartConfiguration,
    UnreachableTarget,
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


@dc.dataclass
class ShownTask:
    """What RecordTaskPosesOrUnreachable published: its overlay, the error
    of a target out of reach (None: every target reached), and what
    ``simulate`` would warn of the task's paths (PathWarnings; [] when
    they clear the scene, or when a target is out of reach)."""

    overlay: Overlay
    unreachable: UnreachableTarget | None = None
    warnings: list[str] = dc.field(default_factory=list)


def RecordTaskPoses(
    scenario: Scenario, meshcat: Meshcat, *, view: CameraView | None = None
) -> Overlay:
    """Publishes to ``meshcat`` a recording that holds the robot at q_s,
    moves it to the failure configuration q_f (tool frame at x_f), holds it
    there and moves it back, with a triad at the end-effector and at each
    body point (x red, y green, z blue) and markers at x_f and x_d; the
    camera frames x_f, x_d and the body points (``view``: another one).
    Returns the overlay (``overlay.InjectOverlay``) that names the body
    points while the robot holds still, and says which pose is shown; its
    subtitle carries the path warnings (ShownTask.warnings)."""
    return _RecordNominal(scenario, meshcat, view).overlay


def _RecordNominal(scenario, meshcat, view) -> ShownTask:
    # The whole nominal task (x_f, the approach pose, x_d), as `simulate`
    # needs it: show refuses what simulate would, and warns as it does.
    planning_scene = MakePlanningScene(scenario)
    nominal = MakeNominalTask(planning_scene, scenario)
    warnings = PathWarnings(
        planning_scene, nominal, scenario_name=scenario.name
    )
    overlay = _Record(scenario, meshcat, nominal.q_s, nominal.q_f, view=view)
    if warnings:
        overlay.subtitle = " ".join(
            [overlay.subtitle, *(f"Warning: {w}." for w in warnings)]
        ).strip()
    return ShownTask(overlay, warnings=warnings)


def RecordTaskPosesOrUnreachable(
    scenario: Scenario, meshcat: Meshcat, *, view: CameraView | None = None
) -> ShownTask:
    """RecordTaskPoses; when a target is out of reach, the scene with the
    robot held at q_s and the failing target marked (a translucent magenta
    sphere around it, named with its field) instead, and the error beside
    the overlay, so that a user sees the scene when IK fails."""
    try:
        return _RecordNominal(scenario, meshcat, view)
    except UnreachableTarget as e:
        unreachable = e
    planning_scene = MakePlanningScene(scenario)
    q_s = StartConfiguration(planning_scene, scenario)
    _Record(scenario, meshcat, q_s, q_s, view=view, target=unreachable.p_WT)
    meshcat.SetObject(
        "/aids/unreachable", Sphere(0.05), Rgba(*COLOURS["unreachable"])
    )
    meshcat.SetTransform("/aids/unreachable", RigidTransform(unreachable.p_WT))
    return ShownTask(UnreachableOverlay(scenario, unreachable), unreachable)


def UnreachableOverlay(scenario: Scenario, e: UnreachableTarget) -> Overlay:
    """The failing target named where it is, x_f and x_d, and the error."""
    tracks = [
        Track(
            label=f"cannot reach: {e.field}",
            anchor=(e.p_WT + [0.0, 0.0, 0.05]).tolist(),
        ),
        *(
            Track(
                label=name,
                anchor=(np.asarray(p) + [0.0, 0.0, 0.05]).tolist(),
                small=True,
            )
            for name, p in (("x_f", scenario.x_f), ("x_d", scenario.x_d))
        ),
        Track(captions=[Caption(0.0, sum(_TIMES) + 1.0, "q_s")]),
    ]
    return Overlay(
        title=f"{scenario.name}: the robot cannot reach {e.field}",
        subtitle=str(e),
        tracks=tracks,
        legend=[
            LegendItem(list(Rgb("unreachable")), f"cannot reach {e.field}"),
            *Legend(ghost=False, body_arrows=False),
        ],
    )


def _Record(scenario, meshcat, q_s, q_f, *, view, target=None) -> Overlay:
    """Records the robot from q_s to q_f and back (see RecordTaskPoses);
    ``target``, when given, is framed by the camera too."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    handles = AddRobotAndScene(plant, scenario)
    FinalizeTaskPlant(plant, scene_graph, handles)
    frames = handles.robot_model.frames()
    for name, frame in frames.items():
        AddFrameTriadIllustration(
            scene_graph=scene_graph,
            frame=frame,
            length=0.06 if name == "ee" else 0.08,
            radius=0.003,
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

    def Points(q) -> dict:
        plant.SetPositions(plant_context, handles.robot, q)
        return {
            name: frame.CalcPoseInWorld(plant_context).translation()
            for name, frame in frames.items()
        }

    points = {"q_s": Points(q_s), "q_f": Points(q_f)}
    DrawGoal(meshcat, "/aids/goal", scenario.x_f, scenario.x_d)
    framed = [list(p.values()) for p in points.values()]
    if target is not None:
        framed.append([target])
    eye, look_at = FramedCameraPose(
        scenario, view, points=np.vstack([np.vstack(f) for f in framed])
    )
    meshcat.SetCameraPose(eye, look_at)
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
            anchor=(np.asarray(p) + [0.0, 0.0, dz]).tolist(),
            small=True,
        )
        for name, text, p, dz in (
            # Below x_f: the end-effector is named at x_f at q_f.
            ("x_f", "where the hand gets stuck", scenario.x_f, -0.1),
            ("x_d", "where it was going", scenario.x_d, 0.05),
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
                Caption(
                    0.0,
                    hold_s,
                    "q_s: the start configuration (the pose "
                    "each run starts in)",
                ),
                Caption(hold_s, hold_s + move, "moving to x_f"),
                Caption(
                    *windows["q_f"],
                    "q_f: the failure configuration (the hand at x_f, "
                    "where the task fails)",
                ),
                Caption(windows["q_f"][1], end, "back to q_s"),
            ]
        )
    )
    return Overlay(
        title=Title(scenario),
        subtitle=Subtitle(scenario),
        tracks=tracks,
        legend=[
            *Legend(ghost=False, body_arrows=False),
            *(
                LegendItem(list(rgb), f"frame {axis} axis")
                for rgb, axis in zip(AXIS_COLOURS, "xyz", strict=True)
            ),
        ],
        styles=[
            NodeStyle(path="/aids", on_top=True),
            *GoalStyles("/aids/goal"),
        ],
        controls=True,
    )
