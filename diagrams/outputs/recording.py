"""Meshcat views of a reaction that explain themselves: live and recorded.

A recording is Drake's own ``Meshcat.StaticHtml()`` with an overlay
(``overlay.InjectOverlay``): one self-contained HTML file that opens
offline, autoplays and loops. Visual aids, each switchable:

- ``goal``: a marker at x_f (red), one at x_d (green) and the arrow
  x_f → x_d (what the robot wanted to do), drawn over the scene;
- ``body_arrows``: during the attempts, arrows from where the base,
  shoulder and elbow are at ξ_0 along their motion to ξ_T (paper Fig. 5),
  as long as the motion (at least 8 cm), drawn over the scene;
- ``ghost``: during the reaction, a translucent cyan robot at ξ_0, seen
  wherever the robot departs from it;
- ``camera``: a view per task framed on x_f, x_d, the robot and its
  moving body points (``camera.FramedCameraPose``);
- ``captions``: a title line (the task, what the robot tries and why it
  fails), a legend, and the phase being played ("attempt 2 of 3"), in
  time with the animation; the task object is translucent during the
  reaction so that what it hides (x_d in ``push``) is seen.

``RecordReaction`` can put the repeated-failure baseline of the same task
beside the attempt, as the paper's participants compared them: the two
robots side by side across the view (the same size), each labelled, both
starting at time 0 (the same timing).
"""

import contextlib
import dataclasses as dc
import logging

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

from incapability.diagrams.outputs.camera import (
    CameraView,
    FramedCameraPose,
    RightOf,
    RobotPoints,
    ViewDirection,
)
from incapability.diagrams.outputs.overlay import (
    Caption,
    InjectOverlay,
    NodeStyle,
    Overlay,
    Track,
)
from incapability.diagrams.outputs.plots import BodyPaths
from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.reaction import ReactionOptions
from incapability.diagrams.reaction_run import RunReaction
from incapability.models import InputError
from incapability.models.robot import LoadRobotConfig
from incapability.models.scenario import Scenario
from incapability.systems.robot_model import AddRobot

# Frames per second of recordings.
RECORDING_FPS = 32.0
# How far apart the attempt and the baseline stand, across the view, m.
BASELINE_SPACING = 2.4
# The labels of the two robots of a side-by-side recording.
LABELS = {"attempt": "expressive attempt", "baseline": "repeated failure"}
# RGBA of the aids; the pixel tests look for these colours.
COLOURS = {
    "x_f": (0.9, 0.1, 0.1, 1.0),
    "x_d": (0.1, 0.8, 0.15, 1.0),
    "goal_arrow": (0.1, 0.8, 0.15, 0.9),
    "base": (0.55, 0.25, 0.9, 0.95),
    "shoulder": (1.0, 0.5, 0.0, 0.95),
    "elbow": (0.95, 0.2, 0.65, 0.95),
    "ghost": (0.0, 0.85, 0.9, 0.5),
}
# Opacity of the task object during the reaction.
OBJECT_OPACITY = 0.3
# How far the ghost is pushed back in depth (polygon offset): it shows only
# where the robot has left ξ_0.
GHOST_DEPTH_OFFSET = 4.0
# Shortest body-point arrow, m.
MIN_ARROW = 0.08


def _Rgba(name) -> Rgba:
    return Rgba(*COLOURS[name])


@dc.dataclass
class VisualAids:
    """Which aids a view shows (all on by default)."""

    # Markers at x_f and x_d and the arrow x_f → x_d.
    goal: bool = True
    # Body-point motion arrows during the attempts.
    body_arrows: bool = True
    # A translucent cyan robot at ξ_0 during the reaction.
    ghost: bool = True
    # The task's framed camera (or ``view``).
    camera: bool = True
    # Title, legend and phase captions in the recording.
    captions: bool = True
    # The camera view when ``camera`` is on.
    view: CameraView = dc.field(default_factory=CameraView)


@contextlib.contextmanager
def _DrakeLogLevel(level):
    """Drake's C++ log (synchronised with the "drake" Python logger) at
    ``level`` inside the block."""
    logger = logging.getLogger("drake")
    previous = logger.level
    logger.setLevel(level)
    try:
        yield
    finally:
        logger.setLevel(previous)


def MakeMeshcat(
    port: int | None = None, *, live: bool = False, host: str = "127.0.0.1"
) -> Meshcat:
    """A Meshcat bound to ``host`` (loopback by default). With ``port``
    None, Meshcat takes the first free port from 7000 on, so a busy port is
    not an error. Drake logs "Meshcat listening …" only with ``live``: a
    recording or ``show --html`` serves no page worth opening."""
    params = MeshcatParams(host=host)
    if port is not None:
        params.port = port
    with _DrakeLogLevel(logging.INFO if live else logging.WARNING):
        try:
            return Meshcat(params)
        except RuntimeError as e:
            if port is None:
                raise
            raise InputError(
                f"--port {port}: Meshcat cannot listen on {host}:{port} "
                "(in use, or privileged); leave --port out to take the "
                "first free port from 7000"
            ) from e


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
        f"{path}/head", MeshcatCone(head, 2.5 * radius, 2.5 * radius), rgba
    )
    # MeshcatCone points along +z from its apex at the origin: flip it.
    flip = RotationMatrix.MakeXRotation(np.pi)
    meshcat.SetTransform(
        f"{path}/head", RigidTransform(R @ flip, np.asarray(p_end))
    )


def DrawGoal(meshcat, path, x_f, x_d):
    """Markers at x_f (red) and x_d (green) and a thin arrow x_f → x_d."""
    for name, p in (("x_f", x_f), ("x_d", x_d)):
        meshcat.SetObject(f"{path}/{name}", Sphere(0.03), _Rgba(name))
        meshcat.SetTransform(f"{path}/{name}", RigidTransform(np.asarray(p)))
    DrawArrow(
        meshcat, f"{path}/arrow", x_f, x_d, _Rgba("goal_arrow"), radius=0.007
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


def _Windows(log, kinds) -> list[tuple[float, float]]:
    return [
        (p["start"], p["end"])
        for p in log["phases"]
        if p["name"].startswith(kinds)
    ]


def ReactionWindow(log) -> tuple[float, float] | None:
    """(start, end) of the reaction: from the plan phase (or the first
    attempt or rewind) to the end of the run; None if there was none."""
    phases = log["phases"]
    reacting = _Windows(log, ("plan", "attempt", "rewind"))
    return (reacting[0][0], phases[-1]["end"]) if reacting else None


def _Visible(meshcat, path, windows, end):
    """Keyframes that show ``path`` only inside the time windows."""
    meshcat.SetProperty(path, "visible", False, 0.0)
    for start, stop in windows:
        meshcat.SetProperty(path, "visible", True, start)
        if stop < end:
            meshcat.SetProperty(path, "visible", False, stop)


def AttemptBodyPoints(log) -> dict | None:
    """{body point: (p at ξ_0, p at ξ_T)} of the first successful plan of
    an expressive run (world frame of the run, m); None for a baseline or
    a run without a plan."""
    plans = [p for p in log["plans"] if p["success"]]
    if log.get("baseline") or not plans:
        return None
    knots = np.array(plans[0]["knots"])
    return {
        b: p for b, p in BodyPaths(log, knots[[0, -1]]).items() if b != "ee"
    }


def DrawAttemptAids(meshcat, log: dict, aids: VisualAids, *, prefix, offset):
    """Arrows of the body points' motion during the attempts and a ghost at
    ξ_0 during the reaction, from a reaction log (needs recording on)."""
    reaction = ReactionWindow(log)
    if reaction is None or not log["plans"]:
        return
    end = log["phases"][-1]["end"]
    if aids.ghost:
        ghost = _Ghost(meshcat, f"{prefix}_ghost", _LogRobot(log))
        plans = [p for p in log["plans"] if p["success"]]
        xi_0 = (
            np.array(plans[0]["knots"][0])
            if plans
            else _Nearest(log, reaction[0])
        )
        ghost.Publish(xi_0)
        path = f"/drake/{prefix}_ghost"
        meshcat.SetTransform(path, RigidTransform(np.asarray(offset, float)))
        meshcat.SetProperty(path, "color", list(COLOURS["ghost"]))
        _Visible(meshcat, path, [reaction], end)
    points = AttemptBodyPoints(log) if aids.body_arrows else None
    if points:
        root = f"/aids/{prefix}/body_arrows"
        for b, (p0, pT) in points.items():
            v = pT - p0
            n = np.linalg.norm(v)
            if n < 1e-3:
                continue
            DrawArrow(
                meshcat,
                f"{root}/{b}",
                p0,
                p0 + v * max(1.0, MIN_ARROW / n),
                _Rgba(b if b in COLOURS else "elbow"),
            )
        _Visible(meshcat, root, _Windows(log, "attempt"), end)


def _LogRobot(log):
    return LoadRobotConfig(
        log.get("robot_file") or log.get("robot") or "pr2_like"
    )


def _Nearest(log, t):
    times = np.asarray(log["times"])
    return np.asarray(log["positions"])[int(np.argmin(np.abs(times - t)))]


def PhaseText(name: str, scenario: Scenario, *, repetitions, baseline) -> str:
    """What a phase shows, in words (the caption of a recording)."""
    kind, _, k = name.partition("_")
    body = scenario.task_object.body
    if kind == "approach":
        return f"reaching for the {body}"
    if kind == "task":
        return f"trying to {scenario.attempt}"
    if kind == "plan":
        return f"stuck: {scenario.reason}"
    if kind == "attempt":
        verb = "tries again" if baseline else "attempt"
        return f"{verb} {k} of {repetitions}"
    if kind == "rewind":
        verb = "backs off" if baseline else "rewind"
        return f"{verb} {k} of {repetitions}"
    if kind == "resumed":
        return f"the {body} gave way: finishing the task"
    return name.replace("_", " ")


def PhaseCaptions(log: dict, scenario: Scenario) -> list[Caption]:
    """One caption per phase of a run; the last hold of a reaction says
    why the robot stopped, that of a run without one that it is done."""
    phases = log["phases"]
    repetitions = sum(p["name"].startswith("attempt") for p in phases)
    reacted = ReactionWindow(log) is not None
    captions = []
    for p in phases:
        if p["name"] == "hold":
            text = f"gives up: {scenario.reason}" if reacted else "task done"
        else:
            text = PhaseText(
                p["name"],
                scenario,
                repetitions=repetitions,
                baseline=bool(log.get("baseline")),
            )
        captions.append(Caption(p["start"], p["end"], text))
    # The last caption stays up until the recording loops.
    if captions:
        captions[-1].end += 1.0
    return captions


def RecordingOverlay(
    scenario: Scenario,
    logs: list[dict],
    prefixes: list[str],
    offsets: list[np.ndarray],
    aids: VisualAids,
    *,
    capable: bool = False,
) -> Overlay:
    """The title, legend, captions and scene styles of a recording."""
    subtitle = (
        "The capable variant: the same motion succeeds."
        if capable
        else f"It cannot: {scenario.reason}."
    )
    legend = []
    if aids.goal:
        legend += [
            (COLOURS["x_f"][:3], "x_f: where it got stuck"),
            (COLOURS["x_d"][:3], "x_d: where it was going"),
        ]
    if aids.ghost:
        legend.append((COLOURS["ghost"][:3], "ghost: where attempts start"))
    if aids.body_arrows:
        legend.append(
            (COLOURS["elbow"][:3], "arrows: base, shoulder, elbow motion")
        )
    side_by_side = len(logs) > 1
    tracks, styles = [], [NodeStyle(path="/aids", on_top=True)]
    for log, prefix, offset in zip(logs, prefixes, offsets, strict=True):
        tracks.append(
            Track(
                label=LABELS[prefix] if side_by_side else "",
                captions=PhaseCaptions(log, scenario),
                anchor=(
                    (RobotPoints(offset)[1] + [0.0, 0.0, 0.3]).tolist()
                    if side_by_side
                    else None
                ),
            )
        )
        reaction = ReactionWindow(log)
        if reaction is not None and aids.ghost:
            # Meshcat's "color" property set in Python does not survive into
            # a static HTML: the overlay tints the ghost.
            styles.append(
                NodeStyle(
                    path=f"/drake/{prefix}_ghost",
                    color=list(COLOURS["ghost"][:3]),
                    opacity=COLOURS["ghost"][3],
                    depth_offset=GHOST_DEPTH_OFFSET,
                )
            )
        if reaction is not None:
            styles.append(
                NodeStyle(
                    path=f"/drake/{prefix}",
                    name=scenario.task_object.body,
                    opacity=OBJECT_OPACITY,
                    windows=[reaction],
                )
            )
    return Overlay(
        title=f"{scenario.name}: the robot tries to {scenario.attempt}",
        subtitle=subtitle,
        tracks=tracks,
        legend=legend,
        styles=styles,
    )


class Recording(list):
    """The run logs of a recording (the attempt's, then the baseline's),
    with the overlay of its HTML and its camera. A list, so that
    ``(log,) = RecordReaction(...)`` reads the log."""

    def __init__(self, logs, overlay: Overlay, eye=None, target=None):
        super().__init__(logs)
        # Title, captions and styles added to the static HTML.
        self.overlay = overlay
        # The camera (world frame, m); None: Meshcat's default.
        self.eye, self.target = eye, target

    def Html(self, meshcat: Meshcat) -> str:
        """The self-contained HTML of the recording with its overlay."""
        return InjectOverlay(meshcat.StaticHtml(), self.overlay)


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
) -> Recording:
    """Simulates the reaction (and, with ``compare_baseline``, the
    repeated-failure baseline beside it) into one Meshcat recording, adds
    the visual aids, and publishes the recording (autoplay, loop). With
    ``live``, the simulation is paced at real time and shown as it runs.
    Returns the logs as a ``Recording``: its ``Html(meshcat)`` is the file
    to write (``meshcat.StaticHtml()`` has no title or captions)."""
    options = options or ReactionOptions()
    aids = aids or VisualAids()
    view = aids.view if aids.camera else CameraView()
    runs = [("attempt", None, np.zeros(3))]
    if compare_baseline:
        # Across the view, so that both robots are at the same depth.
        right = RightOf(ViewDirection(scenario, view))
        offset = BASELINE_SPACING * right
        runs.append(("baseline", "repeated-failure", offset))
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
    recording = Recording(
        logs,
        RecordingOverlay(
            scenario,
            logs,
            [r[0] for r in runs],
            [r[2] for r in runs],
            aids,
            capable=capable,
        ),
    )
    if not aids.captions:
        recording.overlay = Overlay(styles=recording.overlay.styles)
    if aids.camera:
        points = [RobotPoints(offset) for _, _, offset in runs[1:]]
        body = AttemptBodyPoints(logs[0])
        if body:
            points.append(np.vstack(list(body.values())))
        for _, _, offset in runs[1:]:
            points.append(np.vstack([scenario.x_f, scenario.x_d]) + offset)
        recording.eye, recording.target = FramedCameraPose(
            scenario, view, points=np.vstack(points) if points else ()
        )
        meshcat.SetCameraPose(recording.eye, recording.target)
    return recording
