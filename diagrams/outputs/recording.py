"""Meshcat views of a reaction that explain themselves: live and recorded.

A recording is Drake's own ``Meshcat.StaticHtml()``: one self-contained HTML
file that opens offline, autoplays and loops. Visual aids, each switchable:

- ``goal``: a marker at x_f, one at x_d and the arrow x_f → x_d (what the
  robot wanted to do);
- ``body_arrows``: during the attempts, arrows from where the base,
  shoulder and elbow are at ξ_0 to where they are at ξ_T (paper Fig. 5);
- ``ghost``: during the reaction, a faded robot at ξ_0;
- ``camera``: a default view per task, from the side and slightly above.

``RecordReaction`` can put the repeated-failure baseline of the same task
beside the attempt (two robots, offset), as the paper's participants
compared them.
"""

import dataclasses as dc

import numpy as np
from pydrake.geometry import (
    Cylinder,
    Meshcat,
    MeshcatCone,
    MeshcatParams,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Rgba,
    Role,
    SceneGraph,
    Sphere,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import MultibodyPlant
from pydrake.systems.framework import DiagramBuilder

from incapability.diagrams.outputs.camera import CameraPose
from incapability.diagrams.outputs.plots import BodyPaths
from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.reaction import (
    ReactionOptions,
)
from incapability.diagrams.reaction_run import RunReaction
from incapability.models.robot import LoadRobotConfig
from incapability.models.scenario import Scenario
from incapability.systems.robot_model import AddRobot

# Frames per second of recordings.
RECORDING_FPS = 32.0
# Where the baseline robot stands beside the attempt, m (world frame).
BASELINE_OFFSET = np.array([0.0, 2.6, 0.0])
_COLOURS = {
    "x_f": Rgba(0.85, 0.1, 0.1, 1.0),
    "x_d": Rgba(0.1, 0.65, 0.2, 1.0),
    "goal_arrow": Rgba(0.1, 0.65, 0.2, 0.9),
    "base": Rgba(0.2, 0.7, 0.2, 0.95),
    "shoulder": Rgba(0.95, 0.55, 0.1, 0.95),
    "elbow": Rgba(0.9, 0.15, 0.15, 0.95),
}


@dc.dataclass
class VisualAids:
    """Which aids a view shows (all on by default)."""

    # Markers at x_f and x_d and the arrow x_f → x_d.
    goal: bool = True
    # Body-point motion arrows during the attempts.
    body_arrows: bool = True
    # A faded robot at ξ_0 during the reaction.
    ghost: bool = True
    # The default camera of the task.
    camera: bool = True


def MakeMeshcat(port: int | None = None) -> Meshcat:
    """A Meshcat on localhost only. With ``port`` None, Meshcat takes the
    first free port from 7000 on, so a busy port is not an error."""
    params = MeshcatParams(host="localhost")
    if port is not None:
        params.port = port
    return Meshcat(params)


def DrawArrow(meshcat, path, p_start, p_end, rgba, *, radius=0.012):
    """An arrow (a cylinder and a cone) from p_start to p_end."""
    v = np.asarray(p_end, float) - np.asarray(p_start, float)
    length = float(np.linalg.norm(v))
    if length < 1e-6:
        return
    head = min(0.06, 0.4 * length)
    z = v / length
    # Any rotation that maps +z to the arrow's direction.
    x = np.cross(z, [1.0, 0.0, 0.0])
    if np.linalg.norm(x) < 1e-6:
        x = np.cross(z, [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    R = RotationMatrix(np.column_stack([x, np.cross(z, x), z]))
    meshcat.SetObject(f"{path}/shaft", Cylinder(radius, length - head), rgba)
    meshcat.SetTransform(
        f"{path}/shaft",
        RigidTransform(R, np.asarray(p_start) + 0.5 * (length - head) * z),
    )
    meshcat.SetObject(
        f"{path}/head", MeshcatCone(head, 2.2 * radius, 2.2 * radius), rgba
    )
    # MeshcatCone points along +z from its apex at the origin: flip it.
    flip = RotationMatrix.MakeXRotation(np.pi)
    meshcat.SetTransform(
        f"{path}/head", RigidTransform(R @ flip, np.asarray(p_end))
    )


def DrawGoal(meshcat, path, x_f, x_d):
    meshcat.SetObject(f"{path}/x_f", Sphere(0.02), _COLOURS["x_f"])
    meshcat.SetTransform(f"{path}/x_f", RigidTransform(np.asarray(x_f)))
    meshcat.SetObject(f"{path}/x_d", Sphere(0.02), _COLOURS["x_d"])
    meshcat.SetTransform(f"{path}/x_d", RigidTransform(np.asarray(x_d)))
    DrawArrow(
        meshcat, f"{path}/arrow", x_f, x_d, _COLOURS["goal_arrow"], radius=0.006
    )


class _Ghost:
    """A robot-only scene published once, at ξ_0, under its own prefix."""

    def __init__(self, meshcat, prefix: str, robot_config):
        builder = DiagramBuilder()
        self.plant = builder.AddSystem(MultibodyPlant(0.0))
        scene_graph = builder.AddSystem(SceneGraph())
        self.plant.RegisterAsSourceForSceneGraph(scene_graph)
        AddRobot(self.plant, robot_config)
        self.plant.Finalize()
        builder.Connect(
            self.plant.get_geometry_pose_output_port(),
            scene_graph.get_source_pose_port(self.plant.get_source_id()),
        )
        self.visualizer = MeshcatVisualizer.AddToBuilder(
            builder,
            scene_graph,
            meshcat,
            MeshcatVisualizerParams(role=Role.kIllustration, prefix=prefix),
        )
        self.diagram = builder.Build()

    def Publish(self, q):
        context = self.diagram.CreateDefaultContext()
        self.plant.SetPositions(
            self.plant.GetMyMutableContextFromRoot(context), q
        )
        self.visualizer.ForcedPublish(
            self.visualizer.GetMyContextFromRoot(context)
        )


def _ReactionWindows(log):
    """(start, end) of the reaction (first attempt or rewind to the end)
    and of each attempt phase."""
    phases = log["phases"]
    attempts = [
        (p["start"], p["end"])
        for p in phases
        if p["name"].startswith("attempt")
    ]
    moving = [p for p in phases if p["name"].startswith(("attempt", "rewind"))]
    reaction = (moving[0]["start"], phases[-1]["end"]) if moving else None
    return reaction, attempts


def _Visible(meshcat, path, windows, end):
    """Keyframes that show ``path`` only inside the time windows."""
    meshcat.SetProperty(path, "visible", False, 0.0)
    for start, stop in windows:
        meshcat.SetProperty(path, "visible", True, start)
        if stop < end:
            meshcat.SetProperty(path, "visible", False, stop)


def DrawAttemptAids(meshcat, log: dict, aids: VisualAids, *, prefix, offset):
    """Arrows of the body points' motion during the attempts and a ghost at
    ξ_0 during the reaction, from a reaction log (needs recording on)."""
    plans = [p for p in log["plans"] if p["success"]]
    reaction, attempts = _ReactionWindows(log)
    if reaction is None or not log["plans"]:
        return
    end = log["phases"][-1]["end"]
    shift = RigidTransform(np.asarray(offset, dtype=float))
    knots = np.array(plans[0]["knots"]) if plans else None
    if aids.ghost:
        ghost = _Ghost(meshcat, f"{prefix}_ghost", _LogRobot(log))
        xi_0 = knots[0] if knots is not None else _Nearest(log, reaction[0])
        ghost.Publish(xi_0)
        path = f"/drake/{prefix}_ghost"
        meshcat.SetTransform(path, shift)
        meshcat.SetProperty(path, "modulated_opacity", 0.3)
        _Visible(meshcat, path, [reaction], end)
    if aids.body_arrows and knots is not None:
        points = BodyPaths(log, knots[[0, -1]])
        root = f"/aids/{prefix}/body_arrows"
        for b in points:
            if b == "ee":
                continue
            p0, pT = points[b]
            # Long enough to see: at least 15 cm along the motion.
            v = pT - p0
            n = np.linalg.norm(v)
            if n < 1e-3:
                continue
            tip = p0 + v * max(1.0, 0.15 / n)
            DrawArrow(
                meshcat,
                f"{root}/{b}",
                p0,
                tip,
                _COLOURS.get(b, _COLOURS["elbow"]),
            )
        _Visible(meshcat, root, attempts, end)


def _LogRobot(log):
    return LoadRobotConfig(
        log.get("robot_file") or log.get("robot") or "pr2_like"
    )


def _Nearest(log, t):
    times = np.asarray(log["times"])
    return np.asarray(log["positions"])[int(np.argmin(np.abs(times - t)))]


def RecordReaction(
    scenario: Scenario,
    meshcat: Meshcat,
    *,
    capable: bool = False,
    options: ReactionOptions | None = None,
    aids: VisualAids | None = None,
    compare_baseline: bool = False,
    live: bool = False,
    should_stop=None,
) -> list[dict]:
    """Simulates the reaction (and, with ``compare_baseline``, the
    repeated-failure baseline beside it) into one Meshcat recording, adds
    the visual aids, and publishes the recording (autoplay, loop). Returns
    the run logs. With ``live``, the simulation is paced at real time and
    shown as it runs."""
    options = options or ReactionOptions()
    aids = aids or VisualAids()
    runs = [("attempt", None, np.zeros(3))]
    if compare_baseline:
        runs.append(("baseline", "repeated-failure", BASELINE_OFFSET))
    meshcat.Delete()
    meshcat.StartRecording(
        RECORDING_FPS, set_visualizations_while_recording=live
    )
    logs = []
    for prefix, baseline, offset in runs:
        run = RunReaction(
            scenario,
            capable=capable,
            options=options,
            baseline=baseline,
            meshcat=meshcat,
            visualizer_prefix=prefix,
            realtime_rate=1.0 if live else 0.0,
            should_stop=should_stop,
        )
        log = ReactionRunToJson(run)
        meshcat.SetTransform(f"/drake/{prefix}", RigidTransform(offset))
        # Aids are drawn in the world frame under /aids/prefix, which is
        # offset like the robot.
        meshcat.SetTransform(f"/aids/{prefix}", RigidTransform(offset))
        if aids.goal:
            DrawGoal(
                meshcat, f"/aids/{prefix}/goal", scenario.x_f, scenario.x_d
            )
        DrawAttemptAids(meshcat, log, aids, prefix=prefix, offset=offset)
        logs.append(log)
    meshcat.StopRecording()
    animation = meshcat.get_mutable_recording()
    animation.set_autoplay(True)
    animation.set_loop_mode(animation.LoopMode.kLoopRepeat)
    animation.set_repetitions(1_000_000)
    meshcat.PublishRecording()
    if aids.camera:
        eye, target = CameraPose(
            scenario, 0.5 * runs[-1][2], wide=compare_baseline
        )
        meshcat.SetCameraPose(eye, target)
    return logs
