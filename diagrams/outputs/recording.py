"""Meshcat recordings of finished runs that explain themselves.

``RecordReaction(scenario, runs, meshcat)`` replays one or two finished
runs (``ReactionRun``, from ``reaction_run.RunReaction``; this module
simulates nothing) into a Meshcat recording. The recording is Drake's own
``Meshcat.StaticHtml()`` with an overlay (``overlay.InjectOverlay``): one
self-contained HTML file that opens offline, autoplays and loops.

One clock: every animated element (the robots and objects, the ghost,
the arrows, the captions, the tint) is keyed on one ``timeline.Timeline``
and every clip has its length, so autoplay, looping and seeking agree.
The Timeline plays the try and getting stuck in slow motion (long enough
to read, and the page says "slow motion" while it does), and holds the
last frame before the recording loops. Side by side, both runs are on the
one Timeline, the shorter holding its last frame.

Visual aids, each switchable (words and colours from ``vocabulary``):

- ``goal``: a marker at the measured x_f (yellow; the scenario's if the
  run was never stuck), one at x_d (lime), each ringed
  dark, and the arrow x_f → x_d (what the robot wanted to do), drawn over
  the scene;
- ``body_arrows``: during the attempts, arrows from where the base,
  shoulder and elbow are at ξ_0 along their motion to ξ_T (paper Fig. 5),
  as long as the motion (at least 8 cm), drawn over the scene;
- ``ghost``: during the attempts and rewinds, a translucent cyan robot at
  ξ_0, seen wherever the robot departs from it;
- ``camera``: a view per task framed on x_f, x_d, the robot and its
  moving body points (``camera.FramedCameraPose``);
- ``captions``: a title line (the task, what the robot tries and why it
  fails), a legend (one entry per marker and arrow colour), and the phase
  being played ("attempt 2 of 3: trying"); the task object is translucent during
  the reaction so that what it hides (x_d in ``push``) is seen.

With two runs (the expressive attempt and the repeated-failure baseline,
as the paper's participants compared them), the view is split in two
panes, each seeing its robot with the same camera, each labelled.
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
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph, MultibodyPlant
from pydrake.systems.framework import DiagramBuilder

from incapability.diagrams.outputs.camera import (
    CameraView,
    FramedCameraPose,
    RightOf,
    ViewDirection,
)
from incapability.diagrams.outputs.overlay import (
    Caption,
    InjectOverlay,
    NodeStyle,
    Overlay,
    Track,
    View,
)
from incapability.diagrams.outputs.plots import BodyPaths
from incapability.diagrams.outputs.timeline import MakeTimeline, Timeline
from incapability.diagrams.outputs.vocabulary import (
    COLOURS,
    LABELS,
    Legend,
    PhaseCaptions,
    Subtitle,
    Title,
)
from incapability.diagrams.reaction_run import ReactionRun
from incapability.diagrams.scene import AddRobotAndScene, FinalizeTaskPlant
from incapability.models import InputError
from incapability.models.scenario import Scenario
from incapability.systems.robot_model import AddRobot
from incapability.systems.task_sequencing import REACTING, Phase

# Frames per second of recordings.
RECORDING_FPS = 32.0
# How far apart the attempt and the baseline stand, across the view, m
# (each pane hides the other robot; apart, they do not overlap in a viewer
# without the overlay).
BASELINE_SPACING = 2.4
# Opacity of the task object during the reaction.
OBJECT_OPACITY = 0.3
# How far the ghost is pushed back in depth (polygon offset): it shows only
# where the robot has left ξ_0.
GHOST_DEPTH_OFFSET = 4.0
# Shortest body-point arrow, m.
MIN_ARROW = 0.08
# Radius of the markers at x_f and x_d, and of their dark ring, m.
MARKER_RADIUS = 0.026
RING_RADIUS = 0.034
# Width / height of one pane of a side-by-side view at 1024 × 768.
PANE_ASPECT = 512.0 / 768.0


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
    """Markers at x_f (yellow) and x_d (lime), each in a dark ring, and a
    thin arrow x_f → x_d. The ring is a larger dark sphere drawn before
    the marker (see ``GoalStyles``), so from any view the marker is a disc
    with a dark rim on whatever it sits on."""
    for name, p in (("x_f", x_f), ("x_d", x_d)):
        X = RigidTransform(np.asarray(p, dtype=float))
        meshcat.SetObject(f"{path}/{name}", Sphere(MARKER_RADIUS), _Rgba(name))
        meshcat.SetTransform(f"{path}/{name}", X)
        meshcat.SetObject(
            f"{path}/{name}_ring", Sphere(RING_RADIUS), _Rgba("ring")
        )
        meshcat.SetTransform(f"{path}/{name}_ring", X)
    DrawArrow(
        meshcat, f"{path}/arrow", x_f, x_d, _Rgba("goal_arrow"), radius=0.007
    )


def GoalStyles(path: str) -> list[NodeStyle]:
    """The markers' rings at ``path`` drawn on top before the markers
    (after a style that draws everything under ``path`` on top)."""
    return [
        NodeStyle(path=path, name=f"{name}_ring", on_top=True, render_order=999)
        for name in ("x_f", "x_d")
    ]


class _Ghost:
    """A robot-only scene at ξ_0 under its own prefix, keyed at the start
    and the end of the recording (so that its clip has the timeline's
    length)."""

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

    def Publish(self, q, times):
        context = self.diagram.CreateDefaultContext()
        self.plant.SetPositions(
            self.plant.GetMyMutableContextFromRoot(context), q
        )
        for t in times:
            context.SetTime(t)
            self.visualizer.ForcedPublish(
                self.visualizer.GetMyContextFromRoot(context)
            )


class _Replay:
    """The robot and the task scene of a run, published under ``prefix``
    at given playback times (the run's recorded states, not a new
    simulation)."""

    def __init__(self, meshcat, scenario: Scenario, prefix: str):
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        handles = AddRobotAndScene(plant, scenario)
        FinalizeTaskPlant(plant, scene_graph, handles)
        self.visualizer = MeshcatVisualizer.AddToBuilder(
            builder,
            scene_graph,
            meshcat,
            MeshcatVisualizerParams(role=Role.kIllustration, prefix=prefix),
        )
        self.plant = plant
        self.diagram = builder.Build()
        # Where each free body's quaternion starts in q.
        self.quaternions = [
            plant.get_body(i).floating_positions_start()
            for i in plant.GetFloatingBaseBodies()
        ]

    def Publish(self, run: ReactionRun, run_times, play_times):
        """Keys the scene at ``play_times`` to the run's state at
        ``run_times`` (positions interpolated between samples, clamped to
        the run: a run that has ended holds its last frame)."""
        nq = self.plant.num_positions()
        if run.plant_states is None:
            raise InputError(
                f"run of {run.task!r}: read from its log, it has no plant "
                "states to replay (a recording is made of a run just "
                "simulated)"
            )
        if run.plant_states.shape[1] < nq:
            raise InputError(
                f"run of {run.task!r}: {run.plant_states.shape[1]} state "
                f"values per sample; its scene has {nq} positions"
            )
        q = run.plant_states[:, :nq]
        t = np.asarray(run.times, dtype=float)
        qs = np.column_stack(
            [np.interp(run_times, t, q[:, j]) for j in range(nq)]
        )
        for start in self.quaternions:
            block = qs[:, start : start + 4]
            block /= np.linalg.norm(block, axis=1, keepdims=True)
        context = self.diagram.CreateDefaultContext()
        plant_context = self.plant.GetMyMutableContextFromRoot(context)
        for q_k, tau in zip(qs, play_times, strict=True):
            context.SetTime(float(tau))
            self.plant.SetPositions(plant_context, q_k)
            self.visualizer.ForcedPublish(
                self.visualizer.GetMyContextFromRoot(context)
            )


def ReactionWindow(run: ReactionRun) -> tuple[float, float] | None:
    """(start, end) of the reaction: from the plan phase (or the first
    attempt or rewind) to the end of the run; None if there was none."""
    reacting = run.Windows((Phase.PLAN, Phase.ATTEMPT, Phase.REWIND))
    return (reacting[0][0], run.phases[-1].end) if reacting else None


def _Visible(meshcat, path, windows, end):
    """Keyframes that show ``path`` only inside the time windows, with a
    key at ``end`` (the recording's length: one clock)."""
    meshcat.SetProperty(path, "visible", False, 0.0)
    for start, stop in windows:
        meshcat.SetProperty(path, "visible", True, start)
        if stop < end:
            meshcat.SetProperty(path, "visible", False, stop)
    inside = any(start <= end < stop for start, stop in windows)
    meshcat.SetProperty(path, "visible", inside, end)


def _PlayWindows(timeline: Timeline, windows) -> list[tuple[float, float]]:
    return [
        (float(timeline.Play(s)), float(timeline.Play(e))) for s, e in windows
    ]


def AttemptBodyPoints(run: ReactionRun) -> dict | None:
    """{body point: (p at ξ_0, p at ξ_T)} of the first successful plan of
    an expressive run (world frame of the run, m); None for a baseline or
    a run without a plan."""
    plans = [p for p in run.plans if p.success]
    if run.baseline or not plans:
        return None
    knots = np.asarray(plans[0].knots)
    return {
        b: p for b, p in BodyPaths(run, knots[[0, -1]]).items() if b != "ee"
    }


def DrawAttemptAids(
    meshcat, run: ReactionRun, aids: "VisualAids", *, prefix, offset, timeline
):
    """Arrows of the body points' motion during the attempts and a ghost at
    ξ_0 during the attempts and rewinds, from a finished run, keyed on
    ``timeline`` (needs recording on)."""
    reaction = ReactionWindow(run)
    if reaction is None or not run.plans:
        return
    end = timeline.duration
    if aids.ghost:
        ghost = _Ghost(meshcat, f"{prefix}_ghost", run.robot)
        plans = [p for p in run.plans if p.success]
        xi_0 = (
            np.asarray(plans[0].knots[0])
            if plans
            else run.PositionsAt(reaction[0])
        )
        ghost.Publish(xi_0, [0.0, end])
        path = f"/drake/{prefix}_ghost"
        meshcat.SetTransform(path, RigidTransform(np.asarray(offset, float)))
        # Shown while the robot leaves ξ_0; at rest there it would only
        # z-fight with the robot.
        windows = run.Windows(REACTING)
        _Visible(meshcat, path, _PlayWindows(timeline, windows), end)
    points = AttemptBodyPoints(run) if aids.body_arrows else None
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
        windows = run.Windows(Phase.ATTEMPT)
        _Visible(meshcat, root, _PlayWindows(timeline, windows), end)


def TrackCaptions(
    run: ReactionRun, scenario: Scenario, timeline: Timeline
) -> list[Caption]:
    """The run's phase captions in playback time; the last stays up until
    the recording loops (through the held end)."""
    captions = [
        Caption(
            float(timeline.Play(c.start)), float(timeline.Play(c.end)), c.text
        )
        for c in PhaseCaptions(
            run.phases, scenario, baseline=bool(run.baseline)
        )
    ]
    if captions:
        captions[-1].end = timeline.duration + 1.0
    return captions


def RecordingOverlay(
    scenario: Scenario,
    runs: list[ReactionRun],
    prefixes: list[str],
    offsets: list[np.ndarray],
    aids: "VisualAids",
    timeline: Timeline,
    *,
    capable: bool = False,
) -> Overlay:
    """The title, legend, captions, panes and scene styles of a
    recording."""
    side_by_side = len(runs) > 1
    styles = [NodeStyle(path="/aids", on_top=True)]
    if aids.goal:
        for prefix in prefixes:
            styles += GoalStyles(f"/aids/{prefix}/goal")
    tracks, views = [], []
    for run, prefix, offset in zip(runs, prefixes, offsets, strict=True):
        tracks.append(
            Track(
                label=LABELS[prefix] if side_by_side else "",
                captions=TrackCaptions(run, scenario, timeline),
            )
        )
        if side_by_side:
            views.append(
                View(
                    shift=np.asarray(offset, float).tolist(),
                    hide=[
                        path
                        for other in prefixes
                        if other != prefix
                        for path in (
                            f"/drake/{other}",
                            f"/drake/{other}_ghost",
                            f"/aids/{other}",
                        )
                    ],
                )
            )
        reaction = ReactionWindow(run)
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
                    windows=_PlayWindows(timeline, [reaction])[:1],
                )
            )
    # The object stays translucent through the held end.
    for style in styles:
        if style.windows:
            style.windows = [(style.windows[0][0], timeline.duration + 1.0)]
    overlay = Overlay(
        styles=styles,
        views=views,
        slow=timeline.SlowWindows(),
    )
    if aids.captions:
        overlay.title = Title(scenario)
        overlay.subtitle = Subtitle(scenario, capable=capable)
        overlay.tracks = tracks
        overlay.legend = Legend(
            goal=aids.goal, ghost=aids.ghost, body_arrows=aids.body_arrows
        )
        overlay.controls = True
    return overlay


@dc.dataclass
class Recording:
    """What ``RecordReaction`` published: the overlay of its HTML, its
    Timeline and its camera."""

    # Title, captions, panes and styles added to the static HTML.
    overlay: Overlay
    # Run time ↔ playback time, for every run of the recording.
    timeline: Timeline
    # The runs recorded, in the order given.
    runs: list[ReactionRun]
    # The camera (world frame, m); None: Meshcat's default.
    eye: np.ndarray | None = None
    target: np.ndarray | None = None

    def Html(self, meshcat: Meshcat) -> str:
        """The self-contained HTML of the recording with its overlay."""
        return InjectOverlay(meshcat.StaticHtml(), self.overlay)


def RecordReaction(
    scenario: Scenario,
    runs: list[ReactionRun],
    meshcat: Meshcat,
    *,
    aids: VisualAids | None = None,
) -> Recording:
    """Replays finished ``runs`` of ``scenario`` (the expressive run, then
    optionally the repeated-failure baseline to compare it with) into one
    Meshcat recording on one Timeline, adds the visual aids, and publishes
    it (autoplay, loop). Returns the ``Recording``: its ``Html(meshcat)``
    is the file to write (``meshcat.StaticHtml()`` has no captions)."""
    runs = list(runs)
    if not 1 <= len(runs) <= 2:
        raise ValueError(f"one or two runs to record, got {len(runs)}")
    if len(runs) == 2 and runs[1].baseline is None:
        raise ValueError("the second run of a comparison is a baseline")
    aids = aids or VisualAids()
    view = aids.view if aids.camera else CameraView()
    prefixes = ["attempt", "baseline"][: len(runs)]
    offsets = [np.zeros(3)]
    if len(runs) == 2:
        # Across the view; each pane hides the other robot.
        offsets.append(
            BASELINE_SPACING * RightOf(ViewDirection(scenario, view))
        )
    timeline = MakeTimeline(
        [[(p.name, p.start, p.end) for p in run.phases] for run in runs],
        fps=RECORDING_FPS,
    )
    _PublishRuns(meshcat, scenario, runs, prefixes, offsets, aids, timeline)
    recording = Recording(
        overlay=RecordingOverlay(
            scenario,
            runs,
            prefixes,
            offsets,
            aids,
            timeline,
            capable=runs[0].variant == "capable",
        ),
        timeline=timeline,
        runs=runs,
    )
    if aids.camera:
        # Framed on the first robot (each pane of a comparison sees its
        # robot as the first pane sees the first).
        body = AttemptBodyPoints(runs[0])
        points = np.vstack(list(body.values())) if body else ()
        recording.eye, recording.target = FramedCameraPose(
            scenario,
            view,
            points=points,
            aspect=PANE_ASPECT if len(runs) == 2 else 4.0 / 3.0,
        )
        meshcat.SetCameraPose(recording.eye, recording.target)
    return recording


def _PublishRuns(meshcat, scenario, runs, prefixes, offsets, aids, timeline):
    """Records the runs (each under its prefix, at its offset) and their
    aids into ``meshcat`` on ``timeline``, and publishes the recording
    (autoplay, loop)."""
    frames = int(round(timeline.duration * RECORDING_FPS))
    play_times = np.arange(frames + 1) / RECORDING_FPS
    run_times = timeline.Run(play_times)
    meshcat.Delete()
    meshcat.StartRecording(
        RECORDING_FPS, set_visualizations_while_recording=False
    )
    for run, prefix, offset in zip(runs, prefixes, offsets, strict=True):
        _Replay(meshcat, scenario, prefix).Publish(run, run_times, play_times)
        meshcat.SetTransform(f"/drake/{prefix}", RigidTransform(offset))
        # Aids are drawn in the world frame under /aids/prefix, which is
        # offset like the robot.
        meshcat.SetTransform(f"/aids/{prefix}", RigidTransform(offset))
        if aids.goal:
            DrawGoal(
                meshcat, f"/aids/{prefix}/goal", run.FailurePoint(), run.x_d
            )
        DrawAttemptAids(
            meshcat, run, aids, prefix=prefix, offset=offset, timeline=timeline
        )
    meshcat.StopRecording()
    animation = meshcat.get_mutable_recording()
    animation.set_autoplay(True)
    animation.set_loop_mode(animation.LoopMode.kLoopRepeat)
    animation.set_repetitions(1_000_000)
    meshcat.PublishRecording()
