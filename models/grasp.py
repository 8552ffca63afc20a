"""A grasp in the object's terms, mapped to a robot's gripper values.

A task says how the hand holds its object without knowing the robot: no
grasp (the hand pushes with the gripper closed), or the *width* of what the
fingers close on (a bar's diameter, a cup's) and the *force* with which each
finger squeezes it (``Grasp`` in models/scenario.py). A robot description
says how its gripper value maps to an opening between the finger pads
(``GripperSpec.widths``, a table interpolated linearly, which also serves a
revolute finger sampled along its arc) and to each driving joint's position
(``GripperSpec.signs`` and ``offsets``: q_joint = offset + sign · value).

The squeeze is a command inside the object's surface: the gripper's PD
(stiffness K per unit of gripper value, ``GripperSpec.stiffness``) presses
each pad with F = K · Δv / (dp/dv), p = w / 2 the pad's distance from the
midplane, so a force F needs

    v_command = V(w) − F · W'(V(w)) / (2 K),

with V the value at width w and W' = dw/dv (for the PR2-like, W' = 2 and
K = 1e5 N/m: 200 N is 2 mm inside the object per finger).
"""

import dataclasses as dc
import math
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # models.robot imports this module
    from incapability.models.robot import GripperSpec


class GraspMappingError(ValueError):
    """The robot's description cannot turn a grasp into gripper values;
    the message names the robot field that is missing or malformed."""


@dc.dataclass(frozen=True)
class GripperValues:
    """A grasp as the robot's gripper values (the robot's units)."""

    # The gripper value on arrival at x_f.
    open: float
    # The gripper value while acting.
    command: float


def WidthTableProblem(spec: "GripperSpec") -> str:
    """Why ``spec.widths`` is not a usable table ("" if it is, or empty)."""
    if not spec.widths:
        return ""
    if len(spec.widths) < 2 or any(len(row) != 2 for row in spec.widths):
        return f"expected at least two [value, width] rows, got {spec.widths!r}"
    values = [row[0] for row in spec.widths]
    widths = [row[1] for row in spec.widths]
    if not all(math.isfinite(v) for v in values + widths):
        return "expected finite numbers"
    if any(w < 0 for w in widths):
        return f"widths are openings (m >= 0), got {widths!r}"
    dv, dw = np.diff(values), np.diff(widths)
    if not (np.all(dv > 0) or np.all(dv < 0)):
        return f"values must be strictly monotonic, got {values!r}"
    if not (np.all(dw * dv > 0) or np.all(dw * dv < 0)):
        return (
            "the width must be strictly monotonic in the value, got "
            f"{spec.widths!r}"
        )
    return ""


def JointSignsAndOffsets(spec: "GripperSpec") -> tuple[np.ndarray, np.ndarray]:
    """Per driving joint, the sign and offset of q = offset + sign · value
    (+1 and 0 where the description gives none)."""
    n = len(spec.joints)
    signs = np.array(spec.signs if spec.signs else [1.0] * n, dtype=float)
    offsets = np.array(spec.offsets if spec.offsets else [0.0] * n, dtype=float)
    return signs, offsets


def GripperJointPositions(spec: "GripperSpec", value: float) -> np.ndarray:
    """The driving joints' positions (in ``spec.joints`` order) for one
    gripper value."""
    signs, offsets = JointSignsAndOffsets(spec)
    return offsets + signs * float(value)


def _Sorted(spec: "GripperSpec"):
    rows = sorted(spec.widths, key=lambda row: row[1])
    return (
        np.array([r[1] for r in rows], dtype=float),
        np.array([r[0] for r in rows], dtype=float),
    )


def ValueAtWidth(spec: "GripperSpec", width: float) -> tuple[float, float]:
    """The gripper value at an opening ``width`` (m) and the slope dw/dv
    there; beyond the table the end segments are extended linearly (a
    command inside the object lies past where the fingers meet)."""
    widths, values = _Sorted(spec)
    i = int(np.clip(np.searchsorted(widths, width) - 1, 0, len(widths) - 2))
    w0, w1, v0, v1 = widths[i], widths[i + 1], values[i], values[i + 1]
    slope = (w1 - w0) / (v1 - v0)
    return float(v0 + (width - w0) / slope), float(slope)


def MaxWidth(spec: "GripperSpec") -> float:
    """The widest opening the table lists, m."""
    return float(max(row[1] for row in spec.widths))


def GraspStiffness(spec: "GripperSpec", gains: dict[str, float]) -> float:
    """The gripper's stiffness per unit of gripper value: SAP's implicit PD
    (``gripper.stiffness``), else the controller's gain of the first
    driving joint; 0 when neither is given."""
    if spec.stiffness > 0:
        return float(spec.stiffness)
    if spec.joints and spec.joints[0] in gains:
        return float(gains[spec.joints[0]])
    return 0.0


def GripperValuesForGrasp(
    spec: "GripperSpec",
    gains: dict[str, float],
    *,
    width: float,
    force: float,
    open_width: float | None,
    where: str,
) -> GripperValues:
    """The robot's gripper values for a grasp in the object's terms (see
    the module docstring). ``width`` 0 is no grasp: the gripper stays at
    ``spec.closed`` (a closed hand pushes). ``where`` names the robot file
    in errors."""
    if width <= 0:
        return GripperValues(open=spec.closed, command=spec.closed)
    if not spec.widths:
        raise GraspMappingError(
            f"{where}: field 'gripper.widths': the task gives its grasp in "
            "the object's terms (width, force) and this robot does not say "
            "how wide its gripper opens at which value; add "
            "gripper.widths: [[value, width], ...] or give the task's "
            "gripper_open/gripper_command under per_robot"
        )
    problem = WidthTableProblem(spec)
    if problem:
        raise GraspMappingError(f"{where}: field 'gripper.widths': {problem}")
    if width > MaxWidth(spec) + 1e-9:
        raise GraspMappingError(
            f"{where}: field 'gripper.widths': the gripper opens at most "
            f"{MaxWidth(spec):g} m, the task grasps {width:g} m"
        )
    if open_width is None:
        v_open = spec.open
    else:
        v_open, _ = ValueAtWidth(spec, open_width)
    v_at, slope = ValueAtWidth(spec, width)
    if force <= 0:
        return GripperValues(open=v_open, command=v_at)
    stiffness = GraspStiffness(spec, gains)
    if stiffness <= 0:
        raise GraspMappingError(
            f"{where}: field 'gripper.stiffness': a squeeze force needs the "
            "gripper's stiffness (gripper.stiffness, or a gain of "
            f"{spec.joints[0] if spec.joints else 'its joint'!r})"
        )
    return GripperValues(
        open=v_open, command=v_at - force * slope / (2.0 * stiffness)
    )
