"""Camera views of a task, shared by Meshcat recordings, ``show`` and
videos.

``CameraPose`` is the videos' fixed view. ``FramedCameraPose`` is the view
of recordings and ``show``: a named direction (``VIEWS``) or an explicit
eye/target pair, and for a named direction a distance chosen so that the
points of interest (x_f, x_d, the robot and its moving body points) fill
the view.
"""

import argparse
import dataclasses as dc
import math

import numpy as np

from incapability.models.scenario import Scenario

# Named view directions (from the target toward the eye, world frame, x
# forward, y left, z up); "task" picks "side" or "behind" from the motion.
VIEWS = ("task", "side", "front", "top", "behind")
_DIRECTIONS = {
    # From the robot's right, a little in front and above (paper Fig. 5).
    "side": (0.25, -1.0, 0.45),
    # Facing the robot across the task object.
    "front": (1.0, -0.35, 0.45),
    # From above, slightly from the right so that z is not the view axis.
    "top": (0.05, -0.35, 1.0),
    # From behind and to the right, for motions along y.
    "behind": (-1.0, -0.55, 0.7),
}
# Meshcat's vertical field of view (three.js PerspectiveCamera), degrees.
MESHCAT_FOV_Y = 75.0


def CameraPose(scenario: Scenario, offset=(0.0, 0.0, 0.0), *, wide=False):
    """Camera and target in the world: from the robot's right side and a
    little above for motions along x or z, from behind and to the right for
    motions along y (the paper's figures are side views)."""
    target = 0.5 * np.asarray(scenario.x_f) + np.array([0.0, 0.0, 0.35])
    target = target + np.asarray(offset)
    d = np.abs(np.asarray(scenario.displacement))
    eye = (
        np.array([-1.7, -1.0, 0.8])
        if d[1] > max(d[0], d[2])
        else np.array([0.3, -1.9, 0.6])
    )
    if wide:
        eye = 1.8 * eye
    return target + eye, target


@dc.dataclass(frozen=True)
class CameraView:
    """A view: a name of ``VIEWS``, or ``eye`` and ``target`` (world, m)."""

    name: str = "task"
    eye: tuple[float, float, float] | None = None
    target: tuple[float, float, float] | None = None


def ParseCameraView(text: str) -> CameraView:
    """An argparse type: a name of ``VIEWS`` or ``EX,EY,EZ:TX,TY,TZ`` (eye
    and target in the world frame, m)."""
    text = text.strip()
    if text in VIEWS:
        return CameraView(name=text)
    usage = (
        f"expected one of {', '.join(VIEWS)} or an eye:target pair "
        f"EX,EY,EZ:TX,TY,TZ in m, e.g. 2,1,1.5:0.6,0,0.8; got {text!r}"
    )
    try:
        eye, target = (
            tuple(float(v) for v in part.split(",")) for part in text.split(":")
        )
    except ValueError:
        raise argparse.ArgumentTypeError(usage) from None
    values = eye + target
    if len(eye) != 3 or len(target) != 3:
        raise argparse.ArgumentTypeError(usage)
    if not all(math.isfinite(v) and abs(v) <= 1e3 for v in values):
        raise argparse.ArgumentTypeError(
            f"eye and target: finite and within 1000 m; got {text!r}"
        )
    if np.linalg.norm(np.subtract(eye, target)) < 1e-3:
        raise argparse.ArgumentTypeError(
            f"eye and target must differ; got {text!r}"
        )
    return CameraView(name="custom", eye=eye, target=target)


def ViewDirection(scenario: Scenario, view: CameraView) -> np.ndarray:
    """Unit vector from the target toward the eye of a named view."""
    name = view.name
    if name == "task":
        d = np.abs(np.asarray(scenario.displacement, dtype=float))
        name = "behind" if d[1] > max(d[0], d[2]) else "side"
    u = np.asarray(_DIRECTIONS[name], dtype=float)
    return u / np.linalg.norm(u)


def RightOf(direction) -> np.ndarray:
    """The horizontal unit vector pointing right in an image seen from
    ``direction`` (target toward eye)."""
    right = np.cross(-np.asarray(direction, dtype=float), [0.0, 0.0, 1.0])
    n = np.linalg.norm(right)
    return right / n if n > 1e-9 else np.array([1.0, 0.0, 0.0])


def RobotPoints(offset=(0.0, 0.0, 0.0)) -> np.ndarray:
    """Points that bound a mobile manipulator standing at the origin: its
    base on the floor and its head (m)."""
    return np.array([[0.0, 0.0, 0.1], [0.0, 0.0, 1.35]]) + np.asarray(offset)


def FramedCameraPose(
    scenario: Scenario,
    view: CameraView | None = None,
    *,
    points=(),
    fov_y_deg: float = MESHCAT_FOV_Y,
    aspect: float = 4.0 / 3.0,
    margin: float = 1.3,
):
    """(eye, target) in the world. An explicit view is returned as given.
    A named view looks along its direction at the centre of the bounding
    box of x_f, x_d, ``RobotPoints()`` and ``points`` (an (n, 3) array,
    m), from the nearest distance at which all of them are inside the
    field of view (``fov_y_deg`` vertical, ``aspect`` width/height) with
    ``margin`` to spare."""
    view = view or CameraView()
    if view.eye is not None:
        return np.asarray(view.eye, float), np.asarray(view.target, float)
    p = np.vstack(
        [
            np.asarray(scenario.x_f, dtype=float),
            np.asarray(scenario.x_d, dtype=float),
            RobotPoints(),
            np.asarray(points, dtype=float).reshape(-1, 3),
        ]
    )
    target = 0.5 * (p.min(axis=0) + p.max(axis=0))
    back = ViewDirection(scenario, view)
    right = RightOf(back)
    up = np.cross(back, right)
    r = p - target
    tan_y = math.tan(math.radians(fov_y_deg) / 2)
    tan_x = tan_y * aspect
    # A point at depth z (toward the eye) is in view from distance D when
    # |x| ≤ (D − z)·tan_x and |y| ≤ (D − z)·tan_y.
    x, y, z = r @ right, r @ up, r @ back
    distance = float(
        np.max(margin * np.maximum(np.abs(x) / tan_x, np.abs(y) / tan_y) + z)
    )
    return target + max(distance, 0.5) * back, target
