"""Videos of recorded runs, rendered with Drake's VTK renderer.

The study shows participants videos (Sec. 7: "in video form"). A video is
made from a finished run (a ReactionRun, simulated or read back from its
log with ``LoadReactionRun``), not from a new simulation: the run's
sampled robot positions are interpolated
linearly to the frame times ``t_k = t_0 + k / fps``, k = 0 … ⌊T·fps⌋, so a
run of T seconds has ⌊T·fps⌋ + 1 frames. The task object follows the run's
``object_poses`` ([qw, qx, qy, qz, x, y, z] of its body in the world per
sample, normalized-lerp between samples) when it has them (a log of
schema 1 has not), and stays at its scene pose otherwise.

The camera is the task's default view (``camera.CameraPose``: from the
side for motions along x or z, from behind and to the right for y), lit
by a light at the camera and one from above (``LIGHTS``: without them
VTK's single headlight left the table nearly black). Burnt into each
frame, each optional, in the words and colours of recordings
(``vocabulary``): a title line (the task, what the robot tries, why it
cannot; by default shown with the captions, so a study stimulus without
captions has none), the phase's caption ("stuck: …", "repeat 2 of 3:
backs off"), markers at the measured x_f (yellow; the scenario's if the
run was never stuck) and x_d (lime) in dark rings, projected with
the camera's intrinsics (drawn on top, never occluded), and a legend of
the markers. With ``baseline_run`` the two runs play side by side
("expressive attempt" | "repeated failure"), the shorter holding its
last frame.

Output by the file's suffix: ``.mp4`` (H.264, yuv420p, plays in browsers)
or ``.gif``, written through a temporary file and renamed.

Speed (``benchmarks/video_speed.py --profile``): VTK's software render is
about nine tenths of a frame's time. The title, captions, legend and
markers are drawn once per distinct text and set into each rendered frame
as the pixels they set (``_LayerOf``: the same pixels as drawing them on
the frame), and VTK's RGBA frame goes to the encoder without a copy to
RGB. With ``workers`` the frames are rendered in worker processes
(``video_workers``) and reach the one encoder in order: the same file.
"""

import contextlib
import dataclasses as dc
import logging
from fractions import Fraction
from pathlib import Path

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis, Quaternion
from pydrake.geometry import (
    ClippingRange,
    ColorRenderCamera,
    LightParameter,
    MakeRenderEngineVtk,
    RenderCameraCore,
    RenderEngineVtkParams,
    Rgba,
)
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.sensors import CameraInfo

from incapability.diagrams.outputs.camera import CameraPose
from incapability.diagrams.outputs.io import AtomicPath
from incapability.diagrams.outputs.vocabulary import (
    LABELS,
    Legend,
    PhaseCaptions,
    Rgb255,
    Subtitle,
    Title,
)
from incapability.diagrams.reaction_run import ReactionRun
from incapability.diagrams.scene import AddRobotAndScene, FinalizeTaskPlant
from incapability.models import InputError
from incapability.models.scenario import Scenario

_LOG = logging.getLogger(__name__)
RENDERER = "vtk"
# Vertical field of view of the camera, rad.
FOV_Y = np.pi / 4
# A light at the camera and a softer one from above (world frame), so that
# the wooden table and the white-and-red cup are lit and told apart.
LIGHTS = (
    LightParameter(type="directional", frame="camera", intensity=0.75),
    LightParameter(
        type="directional",
        frame="world",
        direction=[0.3, 0.4, -1.0],
        intensity=0.6,
        color=Rgba(1.0, 0.98, 0.95, 1.0),
    ),
)


@dc.dataclass
class RunFrames:
    """A run resampled at the frame times."""

    times: np.ndarray
    # (F, n) robot positions.
    positions: np.ndarray
    # (F, 7) [qw, qx, qy, qz, x, y, z] of the object, or None.
    object_poses: np.ndarray | None
    # Phase name at each frame ("" before the first phase).
    phases: list[str]


def FrameCount(duration: float, fps: float) -> int:
    """⌊T · fps⌋ + 1 frames for a run of ``duration`` seconds."""
    return int(np.floor(duration * fps + 1e-9)) + 1


def _Check(run: ReactionRun, where: str = "run"):
    t, q = np.asarray(run.times, float), np.asarray(run.positions, float)
    if t.ndim != 1 or len(t) < 2 or q.ndim != 2 or len(q) != len(t):
        raise InputError(
            f"{where}: 'times' and 'positions' must be samples of equal "
            f"number (at least 2), got {t.shape} and {q.shape}"
        )
    if np.any(np.diff(t) < 0):
        raise InputError(f"{where}: 'times' must not decrease")


def ResampleRun(run: ReactionRun, *, times: np.ndarray) -> RunFrames:
    """The run at ``times`` (clamped to the run): linear interpolation of
    positions, normalized lerp of object orientations."""
    _Check(run)
    t = np.asarray(run.times, float)
    q = np.asarray(run.positions, float)
    positions = np.column_stack(
        [np.interp(times, t, q[:, j]) for j in range(q.shape[1])]
    )
    poses = None
    if run.object_poses is not None and len(run.object_poses):
        raw = np.array(run.object_poses, dtype=float)
        # Keep consecutive quaternions in one hemisphere before blending.
        for k in range(1, len(raw)):
            if raw[k, :4] @ raw[k - 1, :4] < 0:
                raw[k, :4] *= -1
        poses = np.column_stack(
            [np.interp(times, t, raw[:, j]) for j in range(7)]
        )
        poses[:, :4] /= np.linalg.norm(poses[:, :4], axis=1, keepdims=True)
    phases = []
    for time in times:
        name = ""
        for p in run.phases:
            if p.start <= time + 1e-9:
                name = p.name
        phases.append(name)
    return RunFrames(np.asarray(times), positions, poses, phases)


def LookAt(eye, target) -> RigidTransform:
    """X_WC of a camera at ``eye`` looking at ``target``, world z up
    (Drake's camera frame: +z forward, +x right, +y down)."""
    z = np.asarray(target, float) - np.asarray(eye, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return RigidTransform(RotationMatrix(np.column_stack([x, y, z])), eye)


def Project(info: CameraInfo, X_WC: RigidTransform, p_W) -> tuple | None:
    """Pixel (u, v) of the world point ``p_W``, None behind the camera."""
    p_C = X_WC.inverse() @ np.asarray(p_W, float)
    if p_C[2] <= 1e-6:
        return None
    u = info.focal_x() * p_C[0] / p_C[2] + info.center_x()
    v = info.focal_y() * p_C[1] / p_C[2] + info.center_y()
    return float(u), float(v)


class SceneRenderer:
    """The robot and the task scene in a plant with a VTK renderer; renders
    colour images of given robot positions and object poses.

    Args:
        scenario: the task (its robot is the one drawn).
    """

    def __init__(self, *, scenario: Scenario):
        self.scenario = scenario
        builder = DiagramBuilder()
        plant, scene_graph = AddMultibodyPlantSceneGraph(builder, 0.0)
        handles = AddRobotAndScene(plant, scenario)
        FinalizeTaskPlant(plant, scene_graph, handles)
        scene_graph.AddRenderer(
            RENDERER, MakeRenderEngineVtk(RenderEngineVtkParams(lights=LIGHTS))
        )
        self._diagram = builder.Build()
        self._context = self._diagram.CreateDefaultContext()
        self._plant, self._scene_graph = plant, scene_graph
        self._plant_context = plant.GetMyMutableContextFromRoot(self._context)
        self._sg_context = scene_graph.GetMyContextFromRoot(self._context)
        self._robot = handles.robot
        self._body = plant.GetBodyByName(
            handles.object_body_name, handles.scene
        )
        self._joint = (
            plant.GetJointByName(
                handles.object_joint_name, self._body.model_instance()
            )
            if handles.object_joint_name
            else None
        )
        self._default_positions = plant.GetPositions(self._plant_context)
        self.num_robot_positions = plant.num_positions(self._robot)
        # The robot's default positions, in the order a log keeps them.
        self.default_robot_positions = plant.GetPositions(
            self._plant_context, self._robot
        )

    def _SetObject(self, pose):
        X_WB = RigidTransform(Quaternion(pose[:4]), pose[4:])
        ctx, plant = self._plant_context, self._plant
        if self._joint is None:
            plant.SetFreeBodyPose(ctx, self._body, X_WB)
            return
        # A 1-DoF joint: the coordinate that puts the body at X_WB, from the
        # body's motion per unit of the coordinate.
        X0 = self._PoseAt(0.0)
        X1 = self._PoseAt(0.1)
        if self._joint.type_name() == "prismatic":
            d = X1.translation() - X0.translation()
            value = float((X_WB.translation() - X0.translation()) @ d) / (
                0.1 * (d @ d)
            )
        else:
            a_B = AngleAxis((X0.rotation().inverse() @ X1.rotation()).matrix())
            rel = AngleAxis(
                (X0.rotation().inverse() @ X_WB.rotation()).matrix()
            )
            value = rel.angle() * np.sign(rel.axis() @ a_B.axis())
        self._SetJoint(value)

    def _SetJoint(self, value: float):
        q = self._plant.GetPositions(self._plant_context)
        q[self._joint.position_start()] = value
        self._plant.SetPositions(self._plant_context, q)

    def _PoseAt(self, value) -> RigidTransform:
        self._SetJoint(value)
        return self._plant.EvalBodyPoseInWorld(self._plant_context, self._body)

    def RenderRgba(
        self, *, q, object_pose, size, X_WC: RigidTransform
    ) -> np.ndarray:
        """As ``Render``, the (h, w, 4) RGBA image as VTK drew it (alpha
        255), without the copy that drops the alpha channel."""
        self.Pose(q=q, object_pose=object_pose)
        return self.RenderPosed(size=size, X_WC=X_WC)

    def Pose(self, *, q, object_pose):
        """Puts the robot at positions ``q`` and the object at
        ``object_pose`` (None: the scene's pose)."""
        q = np.asarray(q, float)
        if q.size != self.num_robot_positions:
            raise InputError(
                f"run: {q.size} robot positions per sample; the robot has "
                f"{self.num_robot_positions}"
            )
        self._plant.SetPositions(self._plant_context, self._default_positions)
        self._plant.SetPositions(self._plant_context, self._robot, q)
        if object_pose is not None:
            self._SetObject(object_pose)

    def RenderPosed(self, *, size, X_WC: RigidTransform) -> np.ndarray:
        """The (h, w, 4) RGBA image of the scene as last posed."""
        camera = ColorRenderCamera(
            RenderCameraCore(
                RENDERER,
                CameraInfo(int(size[0]), int(size[1]), FOV_Y),
                ClippingRange(0.05, 30.0),
                RigidTransform(),
            ),
            False,
        )
        query = self._scene_graph.get_query_output_port().Eval(self._sg_context)
        image = query.RenderColorImage(
            camera, self._scene_graph.world_frame_id(), X_WC
        )
        # The image's own pixels (no copy); the array keeps it alive.
        return image.mutable_data

    def Render(
        self, *, q, object_pose, size, X_WC: RigidTransform
    ) -> np.ndarray:
        """An (h, w, 3) uint8 image of robot positions ``q`` (the robot's
        position order) with the object at ``object_pose`` (None: the
        scene's pose)."""
        rgba = self.RenderRgba(
            q=q, object_pose=object_pose, size=size, X_WC=X_WC
        )
        return np.array(rgba[:, :, :3], dtype=np.uint8)


def _Font(height: int, scale: float = 1.0):
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=max(10, int(scale * height / 22)))
    except (TypeError, OSError):
        return ImageFont.load_default()


def _Wrap(draw, text: str, font, width: float) -> list[str]:
    """``text`` broken at spaces into lines at most ``width`` pixels wide
    (a word longer than that stays on its own line)."""
    lines, line = [], ""
    for word in text.split():
        trial = f"{line} {word}".strip()
        if line and draw.textlength(trial, font=font) > width:
            lines.append(line)
            line = word
        else:
            line = trial
    return lines + ([line] if line else [])


def _TextBox(draw, xy, lines, font, pad, fill=(20, 20, 20)):
    """Lines of white text on a dark box from its top-left ``xy``; returns
    the box's bottom."""
    x, y = xy
    if not lines:
        return y
    step = font.size + pad if hasattr(font, "size") else 14
    width = max(draw.textlength(line, font=font) for line in lines)
    bottom = y + step * len(lines) + pad
    draw.rectangle([x, y, x + width + 2 * pad, bottom], fill=fill)
    for k, line in enumerate(lines):
        draw.text(
            (x + pad, y + pad // 2 + k * step),
            line,
            fill=(255, 255, 255),
            font=font,
        )
    return bottom


def Annotate(
    image: np.ndarray,
    *,
    caption: str | None,
    markers: list[tuple[tuple[float, float], tuple[int, int, int]]],
    title: list[str] | None = None,
    legend: list | None = None,
    panes: list[tuple[int, int, str]] | None = None,
) -> np.ndarray:
    """Draws onto a copy of ``image``: disc ``markers`` ((u, v), rgb) in
    dark rings, the ``title`` lines (top, across the image), ``caption``
    below the title (or one caption per pane, ``panes`` = [(left, width,
    text)], each wrapped to its pane) and the ``legend``
    (vocabulary.LegendEntry, bottom), each on a dark box."""
    from PIL import Image, ImageDraw

    h, w = image.shape[:2]
    picture = Image.fromarray(image)
    draw = ImageDraw.Draw(picture)
    r = max(3, h // 80)
    ring = max(2, r // 2)
    for (u, v), rgb in markers:
        draw.ellipse(
            [u - r - ring, v - r - ring, u + r + ring, v + r + ring],
            fill=(20, 20, 26),
        )
        draw.ellipse([u - r, v - r, u + r, v + r], fill=rgb)
    pad = max(3, h // 90)
    top = pad
    if title:
        font = _Font(h, 0.8)
        lines = [
            line
            for text in title
            for line in _Wrap(draw, text, font, w - 4 * pad)
        ]
        top = _TextBox(draw, (pad, top), lines, font, pad) + pad
    if caption:
        panes = [(0, w, caption)]
    for left, width, text in panes or []:
        if not text:
            continue
        font = _Font(h)
        lines = _Wrap(draw, text, font, width - 4 * pad)
        _TextBox(draw, (left + pad, top), lines, font, pad)
    if legend:
        font = _Font(h, 0.6)
        size = font.size if hasattr(font, "size") else 10
        x, y = pad, h - pad - size - pad
        draw.rectangle([0, y - pad, w, h], fill=(20, 20, 20))
        for entry in legend:
            rgb = tuple(round(255 * c) for c in entry.rgb)
            cx, cy, rr = x + size // 2, y + size // 2 + 1, size // 2
            draw.ellipse([cx - rr, cy - rr, cx + rr, cy + rr], fill=rgb)
            x += size + pad
            draw.text((x, y), entry.text, fill=(255, 255, 255), font=font)
            x += int(draw.textlength(entry.text, font=font)) + 3 * pad
    return np.asarray(picture)


def _CaptionAt(captions, t: float) -> str:
    text = ""
    for c in captions:
        if c.start <= t + 1e-9:
            text = c.text
    return text


def _Markers(run: ReactionRun, info: CameraInfo, X_WC) -> list:
    """The pixels and colours of the run's measured x_f and its x_d, those
    in front of the camera."""
    marks = []
    for key, p in (("x_f", run.FailurePoint()), ("x_d", run.x_d)):
        uv = Project(info, X_WC, p)
        if uv is not None:
            marks.append((uv, Rgb255(key)))
    return marks


def _PaneTexts(captions, labels, widths, t) -> list:
    """(left, width, text) of each pane's caption at run time ``t``."""
    texts, left = [], 0
    for k, width in enumerate(widths):
        text = "" if captions is None else _CaptionAt(captions[k], t)
        text = f"{labels[k]}: {text}" if labels[k] and captions else text
        texts.append((left, width, text))
        left += width
    return texts


@dc.dataclass
class _Layer:
    """What an annotation draws, as the pixels it sets: the pixels
    ``pixels`` (indices into the frame's rows × columns, row-major) of a
    frame of ``shape`` (h, w) become ``values`` (one RGB row each)."""

    shape: tuple[int, int]
    pixels: np.ndarray
    values: np.ndarray

    def __post_init__(self):
        # The values as RGBA words (alpha 255), for setting an RGBA frame
        # one 32-bit word per pixel.
        rgba = np.empty((len(self.values), 4), np.uint8)
        rgba[:, :3] = self.values
        rgba[:, 3] = 255
        self._words = rgba.view(np.uint32).reshape(-1)

    def Apply(self, image: np.ndarray):
        """Sets the layer's pixels of ``image`` (a C-contiguous (h, w, 3 or
        4) uint8 array of the layer's shape), in place; an RGBA image's
        alpha becomes 255 there (VTK's frames are opaque throughout)."""
        if image.shape[:2] != self.shape or not image.flags.c_contiguous:
            raise ValueError(
                f"a layer of {self.shape} set into an image of {image.shape}"
            )
        if image.shape[2] == 4:
            image.view(np.uint32).reshape(-1)[self.pixels] = self._words
        else:
            image.reshape(-1, 3)[self.pixels] = self.values


# Uniform backgrounds an annotation is drawn on to find the pixels it sets.
_BACKGROUNDS = (0, 255, 97)


def _LayerOf(draw, shape) -> _Layer | None:
    """The pixels that ``draw`` (an (h, w, 3) image -> the annotated image)
    sets whatever the image under them: drawn on black, white and grey, a
    pixel that changed on any of them must come out the same on all three.
    None when some pixel is blended with what is under it (then the
    annotation is drawn on each frame instead). The dark boxes and discs
    are opaque and the white text is drawn on its box, so in practice
    every annotation is a layer; the tests check it against ``Annotate``
    on rendered frames."""
    drawn = [
        np.asarray(draw(np.full(shape, b, np.uint8))) for b in _BACKGROUNDS
    ]
    touched = np.zeros(shape[:2], bool)
    for b, image in zip(_BACKGROUNDS, drawn, strict=True):
        touched |= (image != b).any(axis=-1)
    same = np.ones(shape[:2], bool)
    for image in drawn[1:]:
        same &= (image == drawn[0]).all(axis=-1)
    if (touched & ~same).any():
        return None
    pixels = np.flatnonzero(touched)
    return _Layer(
        tuple(shape[:2]), pixels, drawn[0].reshape(-1, 3)[pixels].copy()
    )


class _VideoPlan:
    """The frames of one video (module doc): their times, each run
    resampled at them, the camera, and the annotations of each frame, drawn
    once per distinct text as layers (``_LayerOf``) and set into the
    rendered frames.

    ``Frame(renderer, i)`` is frame i as an (h, w, 4) RGBA array. Every
    process that renders frames of the video (``video_workers``) builds
    the same plan from the same arguments."""

    def __init__(
        self,
        *,
        run: ReactionRun,
        scenario: Scenario,
        fps: float,
        size,
        caption: bool,
        markers: bool,
        title: bool | None,
        baseline_run: ReactionRun | None,
    ):
        w, h = int(size[0]), int(size[1])
        self.size = (w, h)
        title = caption if title is None else title
        runs = [run] if baseline_run is None else [run, baseline_run]
        self._labels = (
            [""]
            if baseline_run is None
            else [LABELS["attempt"], LABELS["baseline"]]
        )
        for k, r in enumerate(runs):
            _Check(r, where=f"run {k + 1}")
        self._widths = [w] if len(runs) == 1 else [w // 2, w - w // 2]
        self._X_WC = LookAt(*CameraPose(scenario, wide=len(runs) > 1))
        t0 = min(float(r.times[0]) for r in runs)
        t1 = max(float(r.times[-1]) for r in runs)
        self.times = t0 + np.arange(FrameCount(t1 - t0, fps)) / fps
        self._frames = [ResampleRun(r, times=self.times) for r in runs]
        self._captions = (
            [
                PhaseCaptions(r.phases, scenario, baseline=bool(r.baseline))
                for r in runs
            ]
            if caption
            else None
        )
        self._title = (
            [
                Title(scenario),
                Subtitle(scenario, capable=run.variant == "capable"),
            ]
            if title
            else None
        )
        self._legend = (
            Legend(goal=True, ghost=False, body_arrows=False)
            if markers
            else None
        )
        self._marks = [
            _Markers(r, CameraInfo(width, h, FOV_Y), self._X_WC)
            if markers
            else []
            for r, width in zip(runs, self._widths, strict=True)
        ]
        # Drawn at the first frame (a plan that only counts frames draws
        # nothing).
        self._marker_layers = None
        self._text_layers = {}

    def __len__(self) -> int:
        return len(self.times)

    @staticmethod
    def _Cached(draw, shape):
        """A layer of ``draw``, or ``draw`` itself when it blends."""
        layer = _LayerOf(draw, shape)
        return draw if layer is None else layer

    def _Text(self, i: int):
        """The title, captions and legend of frame i, as a layer (cached
        per caption text) or a function drawing them; None: no text."""
        if not (self._captions or self._title or self._legend):
            return None
        panes = _PaneTexts(
            self._captions, self._labels, self._widths, self.times[i]
        )
        key = tuple(text for _, _, text in panes)
        if key not in self._text_layers:

            def Draw(image):
                return Annotate(
                    image,
                    caption=None,
                    markers=[],
                    title=self._title,
                    legend=self._legend,
                    panes=panes,
                )

            w, h = self.size
            self._text_layers[key] = self._Cached(Draw, (h, w, 3))
        return self._text_layers[key]

    def _Markers(self) -> list:
        """Each pane's markers, as a layer or a function drawing them."""
        if self._marker_layers is None:
            h = self.size[1]
            self._marker_layers = [
                self._Cached(
                    lambda image, m=m: Annotate(image, caption=None, markers=m),
                    (h, width, 3),
                )
                for m, width in zip(self._marks, self._widths, strict=True)
            ]
        return self._marker_layers

    def Frame(self, renderer: SceneRenderer, i: int) -> np.ndarray:
        """Frame i, (h, w, 4) uint8 RGBA (alpha 255)."""
        h = self.size[1]
        panes = []
        for f, width, m, layer in zip(
            self._frames,
            self._widths,
            self._marks,
            self._Markers(),
            strict=True,
        ):
            image = renderer.RenderRgba(
                q=f.positions[i],
                object_pose=None
                if f.object_poses is None
                else f.object_poses[i],
                size=(width, h),
                X_WC=self._X_WC,
            )
            if m:
                image = _Drawn(layer, image)
            panes.append(image)
        frame = np.concatenate(panes, axis=1) if len(panes) > 1 else panes[0]
        text = self._Text(i)
        return frame if text is None else _Drawn(text, frame)


def _Drawn(layer, image: np.ndarray) -> np.ndarray:
    """``image`` (RGBA) with a layer set into it in place, or with a
    drawing function's result (on its RGB) in a new RGBA array."""
    if isinstance(layer, _Layer):
        layer.Apply(image)
        return image
    rgba = np.empty(image.shape, np.uint8)
    rgba[:, :, :3] = layer(np.ascontiguousarray(image[:, :, :3]))
    rgba[:, :, 3] = 255
    return rgba


def RunVideoFrames(
    *,
    run: ReactionRun,
    scenario: Scenario,
    fps: float = 30.0,
    size=(1280, 720),
    caption: bool = True,
    markers: bool = True,
    title: bool | None = None,
    baseline_run: ReactionRun | None = None,
    renderer: SceneRenderer | None = None,
):
    """Yields the frames of the video, (h, w, 3) uint8 (module doc).
    ``title`` None: a title line exactly when there are captions."""
    plan = _VideoPlan(
        run=run,
        scenario=scenario,
        fps=fps,
        size=size,
        caption=caption,
        markers=markers,
        title=title,
        baseline_run=baseline_run,
    )
    renderer = renderer or SceneRenderer(scenario=scenario)
    for i in range(len(plan)):
        yield np.array(plan.Frame(renderer, i)[:, :, :3])


def _VideoFrame(image):
    """A PyAV frame of an (h, w, 3) RGB or (h, w, 4) RGBA uint8 array (its
    alpha ignored: "rgb0", which libswscale converts to yuv420p exactly as
    it does the same pixels in "rgb24"), or ``image`` if it is one."""
    import av

    if isinstance(image, av.VideoFrame):
        return image
    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] not in (3, 4):
        raise InputError(
            f"a video frame must be (h, w, 3) or (h, w, 4), got {image.shape}"
        )
    if image.shape[2] == 3:
        return av.VideoFrame.from_ndarray(image, format="rgb24")
    h, w = image.shape[:2]
    frame = av.VideoFrame(w, h, "rgb0")
    plane = frame.planes[0]
    rows = np.frombuffer(plane, np.uint8).reshape(h, -1)
    rows[:, : 4 * w] = image.reshape(h, 4 * w)
    return frame


def EncodeVideo(frames, *, out, fps: float, size) -> Path:
    """Encodes ``frames`` ((h, w, 3) RGB or (h, w, 4) RGBA uint8 arrays, or
    PyAV frames) into ``out`` (.mp4: H.264 yuv420p; .gif) through a
    temporary file beside it; returns the path."""
    import av

    out = Path(out).resolve()
    suffix = out.suffix.lower()
    if suffix not in (".mp4", ".gif"):
        raise InputError(f"{out}: the video must end in .mp4 or .gif")
    with AtomicPath(out, suffix=suffix) as tmp:
        if suffix == ".mp4":
            container = av.open(
                str(tmp),
                mode="w",
                format="mp4",
                options={"movflags": "faststart"},
            )
            stream = container.add_stream(
                "libx264", rate=Fraction(fps).limit_denominator(1001)
            )
            stream.pix_fmt = "yuv420p"
            stream.options = {"crf": "23", "preset": "veryfast"}
        else:
            container = av.open(str(tmp), mode="w", format="gif")
            stream = container.add_stream(
                "gif", rate=Fraction(fps).limit_denominator(1001)
            )
            stream.pix_fmt = "rgb8"
        stream.width, stream.height = int(size[0]), int(size[1])
        count = 0
        try:
            for image in frames:
                for packet in stream.encode(_VideoFrame(image)):
                    container.mux(packet)
                count += 1
            for packet in stream.encode():
                container.mux(packet)
        finally:
            container.close()
    _LOG.info("wrote %s (%d frames)", out, count)
    return out


def EncoderPixelFormat(out) -> str:
    """The pixel format the encoder of ``out`` takes (by its suffix)."""
    return "rgb8" if Path(out).suffix.lower() == ".gif" else "yuv420p"


def RenderRunVideo(
    *,
    run: ReactionRun,
    scenario: Scenario,
    out,
    fps: float = 30.0,
    size=(1280, 720),
    caption: bool = True,
    markers: bool = True,
    title: bool | None = None,
    baseline_run: ReactionRun | None = None,
    renderer: SceneRenderer | None = None,
    workers=None,
) -> Path:
    """Renders ``run`` (and ``baseline_run`` beside it) into
    ``out`` (.mp4 or .gif); see the module doc. ``title`` None: a title
    line exactly when there are captions (a study stimulus without
    captions has none). ``renderer`` reuses a SceneRenderer of the same
    scenario across videos. ``workers``: a ``video_workers.RenderWorkers``
    whose processes render the frames (the same frames, in order, to the
    same encoder: the same file), or their number for this video alone
    (None or 1: rendered in this process)."""
    w, h = int(size[0]), int(size[1])
    if w < 16 or h < 16 or w % 2 or h % 2:
        raise InputError(f"video size {w}x{h}: expected even numbers ≥ 16")
    if not (np.isfinite(fps) and fps > 0):
        raise InputError(f"video fps {fps}: expected a positive number")
    job = dict(
        run=run,
        scenario=scenario,
        fps=fps,
        size=(w, h),
        caption=caption,
        markers=markers,
        title=title,
        baseline_run=baseline_run,
    )
    if workers is None or isinstance(workers, int):
        count = 1 if workers is None else workers
        if isinstance(count, bool) or count < 1:
            raise InputError(f"workers: expected at least 1, got {workers!r}")
        if count > 1:
            from incapability.diagrams.outputs.video_workers import (
                RenderWorkers,
            )

            with RenderWorkers(workers=count) as pool:
                return RenderRunVideo(**job, out=out, workers=pool)
        plan = _VideoPlan(**job)
        renderer = renderer or SceneRenderer(scenario=scenario)
        frames = (plan.Frame(renderer, i) for i in range(len(plan)))
    else:
        frames = workers.Frames(job, pixel_format=EncoderPixelFormat(out))
    # Closed however the encoding ends, so that the workers' job ends too.
    with contextlib.closing(frames):
        return EncodeVideo(frames, out=out, fps=fps, size=(w, h))
