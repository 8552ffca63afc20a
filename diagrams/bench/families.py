"""Families of generated incompletable tasks (issue 14).

Each family is a pure function ``(rng, p_WS) -> TaskDraft`` that samples
one task around the robot's shoulder p_WS (world frame, robot at q_s; x
forward, y left, z up): the point x_f where the hand meets the object, the
direction the family allows, the object's size and height, and writes the
scene around x_f. Whether x_f is reachable is decided afterwards by IK
(generate.py), never assumed.

The scenes follow the built-in ones (models/scenes/*.sdf): a pushed object
is touched 2 cm in front of its face by the closed fingertips (no grasp,
like ``push``); a grasped handle is a rigid-hydroelastic bar of radius
11 mm that each finger squeezes with 400 N (like the tutorial's drawer); a
lifted cup is squeezed with 200 N per finger under its lip (like ``lift``).
Grasps are in the object's terms (``grasp: {width, force, open_width}``,
models/scenario.py's Grasp), so that every robot's description maps them
to its own gripper (models/grasp.py).
Incapable variants are a locked joint (a latch stronger than the robot) or,
for the free cup, a mass beyond the arm's effort limits.
"""

import dataclasses as dc
import functools
import math

import numpy as np
from pydrake.common.yaml import yaml_load_file

from incapability.diagrams.bench.sdf import (
    CERAMIC,
    LIGHT_WOOD,
    METAL,
    RED,
    WALL,
    WOOD,
    BoxInertia,
    FloorLink,
    Frame,
    Link,
    SceneSdf,
    Shape,
)
from incapability.models.scenario import TasksFile

HALF_PI = math.pi / 2
# How far in front of a pushed face the tool point is (the closed
# fingertips reach 2 cm beyond it; models/tasks.yaml `push`).
PUSH_STANDOFF = 0.02
# Handle bars: radius, m.
BAR_RADIUS = 0.011
# The grasp of a handle bar: its diameter, each finger's squeeze (N) and
# the fingers' opening on arrival, clear of the bar (m).
BAR_GRASP = {"width": 2 * BAR_RADIUS, "force": 400.0, "open_width": 0.08}
# The open hand pushes: no grasp.
NO_GRASP = {"width": 0.0}

# Each kind of hand pose starts from the start pose of the built-in task
# that uses it (models/tasks.yaml, per_robot), for every robot listed
# there; a robot not listed starts in its own default pose. The robot's
# joints are named only in data, never here.
START_TEMPLATES = {
    # Hand forward, fingers closing sideways (lift, pull).
    "side_grasp": "lift",
    # Fingers closing vertically (pull_down).
    "top_grasp": "pull_down",
    "push_forward": "push",
    "push_left": "push_sideways",
}


@functools.cache
def _BuiltinTasks() -> dict:
    return yaml_load_file(TasksFile())


def StartOverrides(kind: str) -> dict:
    """The ``per_robot`` entries that give each robot the start pose of the
    built-in task of ``kind`` (START_TEMPLATES)."""
    task = _BuiltinTasks()[START_TEMPLATES[kind]]
    return {
        robot: {"start_positions": dict(o["start_positions"])}
        for robot, o in task.get("per_robot", {}).items()
        if o.get("start_positions")
    }


@dc.dataclass
class TaskDraft:
    """One sampled task before its reachability is checked."""

    # Direction label (DirectionLabel of the displacement).
    direction: str
    # Scenario fields (models/scenario.py) except name, robot and scene.
    scenario: dict
    # The scene's SDFormat text.
    sdf: str
    # The sampled parameters, for the manifest.
    params: dict


def DirectionLabel(displacement) -> str:
    """'up' or 'down' when mostly vertical, else the nearest of eight
    horizontal compass words in the robot's frame (forward = +x, left =
    +y): forward, forward-left, left, back-left, back, back-right, right,
    forward-right."""
    d = np.asarray(displacement, dtype=float)
    horizontal = math.hypot(d[0], d[1])
    if abs(d[2]) > horizontal:
        return "up" if d[2] > 0 else "down"
    names = [
        "forward",
        "forward-left",
        "left",
        "back-left",
        "back",
        "back-right",
        "right",
        "forward-right",
    ]
    sector = round(math.atan2(d[1], d[0]) / (math.pi / 4)) % 8
    return names[sector]


def _R(values) -> list[float]:
    return [round(float(v), 4) for v in values]


def _U(rng, lo, hi) -> float:
    return round(float(rng.uniform(lo, hi)), 4)


def _Reach(rng, p_WS, dz) -> np.ndarray:
    """A point in front of the shoulder: 0.62–0.85 m ahead, ±0.2 m to the
    side, ``dz`` (lo, hi) above it (the built-in tasks' x_f lie in it)."""
    return np.round(
        np.asarray(p_WS)
        + [rng.uniform(0.62, 0.85), rng.uniform(-0.2, 0.2), rng.uniform(*dz)],
        4,
    )


def _Yaw(u) -> float:
    return math.atan2(u[1], u[0])


def _Table(top_center, top_size, z_top) -> Link:
    """A welded table whose top's upper face is at height z_top."""
    x, y = top_center
    sx, sy = top_size
    legs = [
        Shape(
            f"leg_{i}",
            "box",
            (0.05, 0.05, z_top - 0.04),
            pose=(a * (sx / 2 - 0.04), b * (sy / 2 - 0.04), (z_top - 0.04) / 2)
            + (0, 0, 0),
        )
        for i, (a, b) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1)))
    ]
    return Link(
        name="table",
        pose=(x, y, 0, 0, 0, 0),
        mass=20.0,
        inertia=BoxInertia(20.0, (sx, sy, 0.04)),
        shapes=[
            Shape(
                "top",
                "box",
                (sx, sy, 0.04),
                pose=(0, 0, z_top - 0.02, 0, 0, 0),
                surface="grip",
            )
        ]
        + legs,
    )


def _SlideFrames(parent, child, pose) -> list[Frame]:
    """The frames of a prismatic joint, coincident at q = 0."""
    return [
        Frame(f"slide_on_{parent}", parent, pose),
        Frame(f"slide_on_{child}", child, pose),
    ]


def _Prismatic(parent: str, child: str, axis, limits) -> dict:
    return {
        "body": child,
        "joint": "prismatic",
        "parent_frame": f"slide_on_{parent}",
        "child_frame": f"slide_on_{child}",
        "axis": _R(axis),
        "limits": _R(limits),
    }


def _Bar(name, pose, length, vertical: bool) -> Shape:
    """A handle bar along z (vertical) or y."""
    roll = 0.0 if vertical else HALF_PI
    return Shape(
        name,
        "cylinder",
        (BAR_RADIUS, length),
        pose=tuple(pose) + (roll, 0, 0),
        color=METAL,
        surface="handle",
    )


def CupLift(rng, p_WS) -> TaskDraft:
    """A cup on a table, grasped from the side under its lip and lifted;
    too heavy in the incapable variant (like the built-in ``lift``)."""
    x_f = _Reach(rng, p_WS, (-0.15, 0.0))
    radius = _U(rng, 0.032, 0.036)
    rise = _U(rng, 0.15, 0.2)
    heavy = _U(rng, 15.0, 25.0)
    z_top = x_f[2] - 0.06
    cup = Link(
        name="cup",
        pose=tuple(x_f) + (0, 0, 0),
        mass=0.25,
        inertia=(3.77e-4, 3.77e-4, 1.53e-4),
        welded=False,
        shapes=[
            Shape("cup", "cylinder", (radius, 0.12), color=CERAMIC),
            Shape(
                "cup_lip",
                "cylinder",
                (radius + 0.01, 0.015),
                pose=(0, 0, 0.0375, 0, 0, 0),
                color=RED,
                surface="grip",
            ),
            Shape(
                "cup_foot",
                "cylinder",
                (radius + 0.02, 0.02),
                pose=(0, 0, -0.05, 0, 0, 0),
                color=RED,
                surface="grip",
            ),
        ],
    )
    cup.shapes[0].surface = "grip"
    table = _Table((x_f[0] + 0.15, x_f[1]), (0.6, 1.1), z_top)
    sdf = SceneSdf(
        "cup_lift_scene", "a cup on a table", [FloorLink(), table, cup]
    )
    return TaskDraft(
        direction="up",
        scenario={
            "attempt": f"lift the cup {rise:.2f} m off the table",
            "reason": f"the cup ({heavy:.0f} kg) is too heavy for the arm",
            "task_object": {"body": "cup", "joint": "free"},
            "incapable": {"mass": heavy},
            "capable": {"mass": 0.25},
            "x_f": _R(x_f),
            "rpy_f": [0.0, 0.0, 0.0],
            "displacement": [0.0, 0.0, rise],
            "base_free": False,
            "approach_offset": [-0.08, 0.0, 0.0],
            # The gripper opens fully on arrival; 200 N per finger.
            "grasp": {"width": round(2 * radius, 4), "force": 200.0},
            "per_robot": StartOverrides("side_grasp"),
        },
        sdf=sdf,
        params={"radius": radius, "rise": rise, "mass": heavy, "table": z_top},
    )


def _PushKind(u) -> str:
    return "push_left" if _Yaw(u) > math.pi / 4 else "push_forward"


def _PushScenario(body, u, x_f, distance, what, base_free=True) -> dict:
    return {
        "attempt": f"push the {what} {distance:.2f} m {DirectionLabel(u)}",
        "reason": f"the {what} will not move (it is fixed in place)",
        "incapable": {"locked": True},
        "capable": {"damping": 20.0},
        "x_f": _R(x_f),
        "rpy_f": [0.0, 0.0, round(_Yaw(u), 4)],
        "displacement": _R(distance * np.asarray(u)),
        "base_free": base_free,
        "approach_offset": _R(-0.12 * np.asarray(u)),
        "grasp": dict(NO_GRASP),
        "per_robot": StartOverrides(_PushKind(u)),
    }


def _TableBoxSdf(way: str, x_f, size, u):
    """TableBox's scene: the box of ``size`` beside x_f for a motion
    ``way`` along u (a handle bar in front of it to pull it back), on a
    table whose top is returned with the SDFormat text."""
    z_top = x_f[2] - size[2] / 2
    if way == "back":
        # The handle bar sits 5 cm in front of the box's near face.
        center = x_f + [0.05 + size[0] / 2, 0.0, 0.0]
    else:
        half = size[0] / 2 if way == "forward" else size[1] / 2
        center = x_f + np.asarray(u) * (PUSH_STANDOFF + half)
    # 5 mm above the table top: the slide, not friction, holds it.
    center[2] = z_top + 0.005 + size[2] / 2
    shapes = [
        Shape("box", "box", tuple(size), color=LIGHT_WOOD, surface="grip")
    ]
    if way == "back":
        shapes.append(
            _Bar(
                "handle",
                (x_f[0] - center[0], 0, x_f[2] - center[2]),
                0.14,
                False,
            )
        )
    box = Link(
        "box",
        tuple(center) + (0, 0, 0),
        2.0,
        BoxInertia(2.0, size),
        shapes,
        welded=False,
    )
    table = _Table((center[0], center[1]), (0.8, 1.2), z_top)
    pose = tuple(center) + (0, 0, 0)
    sdf = SceneSdf(
        "table_box_scene",
        f"a box on a table, {way}",
        [FloorLink(), table, box],
        _SlideFrames("table", "box", pose),
    )
    return sdf, z_top


def TableBox(rng, p_WS) -> TaskDraft:
    """A box on a table pushed forward, slid left or right with the closed
    fingertips, or pulled back by a handle on its near face; it is stuck to
    the table in the incapable variant."""
    way = ["forward", "left", "right", "back"][int(rng.integers(4))]
    x_f = _Reach(rng, p_WS, (-0.15, 0.0))
    size = np.round(
        [
            rng.uniform(0.15, 0.3),
            rng.uniform(0.15, 0.3),
            rng.uniform(0.14, 0.25),
        ],
        4,
    )
    distance = _U(rng, 0.15, 0.2)
    u = {
        "forward": [1.0, 0.0, 0.0],
        "left": [0.0, 1.0, 0.0],
        "right": [0.0, -1.0, 0.0],
        "back": [-1.0, 0.0, 0.0],
    }[way]
    sdf, z_top = _TableBoxSdf(way, x_f, size, u)
    task_object = {
        **_Prismatic("table", "box", u, [0.0, 0.4]),
        "lock_strength": 5000.0,
        "lock_deflection": 0.001,
    }
    if way == "back":
        scenario = {
            "attempt": f"pull the box {distance:.2f} m toward the robot",
            "reason": "the box will not move (it is stuck to the table)",
            "incapable": {"locked": True},
            "capable": {"damping": 5.0},
            "x_f": _R(x_f),
            "rpy_f": [round(HALF_PI, 4), 0.0, 0.0],
            "displacement": [-distance, 0.0, 0.0],
            "base_free": True,
            "approach_offset": [-0.08, 0.0, 0.0],
            "grasp": dict(BAR_GRASP),
            "per_robot": StartOverrides("top_grasp"),
        }
    else:
        scenario = _PushScenario("box", u, x_f, distance, "box")
    scenario["task_object"] = task_object
    return TaskDraft(
        direction=DirectionLabel(u),
        scenario=scenario,
        sdf=sdf,
        params={"size": size.tolist(), "distance": distance, "table": z_top},
    )


def DrawerPull(rng, p_WS) -> TaskDraft:
    """A cabinet drawer pulled open by its horizontal handle (the
    tutorial's drawer, 04_your_own_task); locked in the incapable one."""
    x_f = _Reach(rng, p_WS, (-0.2, 0.1))
    width = _U(rng, 0.35, 0.55)
    distance = _U(rng, 0.15, 0.25)
    front = x_f + [0.05, 0.0, 0.0]
    cabinet_height = round(x_f[2] + 0.12, 4)
    cabinet = Link(
        "cabinet",
        (front[0] + 0.27, x_f[1], 0, 0, 0, 0),
        30.0,
        BoxInertia(30.0, (0.5, width + 0.1, cabinet_height)),
        [
            Shape(
                "body",
                "box",
                (0.5, width + 0.1, cabinet_height),
                pose=(0, 0, cabinet_height / 2, 0, 0, 0),
                color=LIGHT_WOOD,
            )
        ],
    )
    drawer = Link(
        "drawer",
        tuple(front) + (0, 0, 0),
        2.0,
        (0.02, 0.02, 0.02),
        [
            Shape("front", "box", (0.04, width, 0.16)),
            _Bar("handle", (-0.05, 0, 0), 0.2, False),
        ],
        welded=False,
    )
    pose = tuple(front) + (0, 0, 0)
    sdf = SceneSdf(
        "drawer_scene",
        "a cabinet drawer",
        [FloorLink(), cabinet, drawer],
        _SlideFrames("cabinet", "drawer", pose),
        {"drawer_in_cabinet": ["cabinet", "drawer"]},
    )
    return TaskDraft(
        direction="back",
        scenario={
            "attempt": f"pull the drawer open {distance:.2f} m",
            "reason": "the drawer is locked",
            "task_object": _Prismatic(
                "cabinet", "drawer", [1.0, 0.0, 0.0], [-0.4, 0.0]
            ),
            "incapable": {"locked": True},
            "capable": {"damping": 5.0},
            "x_f": _R(x_f),
            "rpy_f": [round(HALF_PI, 4), 0.0, 0.0],
            "displacement": [-distance, 0.0, 0.0],
            "base_free": True,
            "approach_offset": [-0.08, 0.0, 0.0],
            "grasp": dict(BAR_GRASP),
            "per_robot": StartOverrides("top_grasp"),
        },
        sdf=sdf,
        params={"width": width, "distance": distance},
    )


def _LeverSdf(pivot, length: float) -> str:
    """LeverDown's scene: a wall and a lever of ``length`` on a revolute
    joint at ``pivot``."""
    wall = Link(
        "wall",
        (pivot[0] + 0.04, pivot[1], 0, 0, 0, 0),
        50.0,
        BoxInertia(50.0, (0.04, 1.4, 2.1)),
        [
            Shape(
                "wall",
                "box",
                (0.04, 1.4, 2.1),
                pose=(0, 0, 1.05, 0, 0, 0),
                color=WALL,
            )
        ],
    )
    lever = Link(
        "lever",
        tuple(pivot) + (0, 0, 0),
        0.3,
        (0.3 * length**2 / 12 + 1e-5, 1e-4, 0.3 * length**2 / 12 + 1e-4),
        [
            Shape(
                "lever_hub",
                "cylinder",
                (0.018, 0.05),
                pose=(-0.025, 0, 0, 0, HALF_PI, 0),
                color=METAL,
            ),
            _Bar("lever_bar", (-0.06, -length / 2, 0), length, False),
        ],
        com=(-0.05, -length / 2 + 0.015, 0),
        welded=False,
    )
    pose = tuple(pivot) + (0, 0, 0)
    sdf = SceneSdf(
        "lever_scene",
        "a door's lever handle",
        [FloorLink(), wall, lever],
        [
            Frame("pivot_on_wall", "wall", pose),
            Frame("pivot_on_lever", "lever", pose),
        ],
        {"lever_in_door": ["wall", "lever"]},
    )
    return sdf


def LeverDown(rng, p_WS) -> TaskDraft:
    """A door's lever handle grasped near its tip and turned down (the
    built-in ``pull_down``); locked in the incapable variant.

    The grasp point is r from the pivot; a drop h turns the lever by
    θ = asin(h / r) about x, so x_d − x_f = (0, r (1 − cos θ), −h) and the
    hand turns with it (rpy_d roll = π/2 + θ)."""
    x_f = _Reach(rng, p_WS, (-0.05, 0.15))
    length = _U(rng, 0.13, 0.17)
    r = length - 0.03
    drop = _U(rng, 0.07, min(0.1, 0.8 * r))
    theta = math.asin(drop / r)
    pivot = x_f + [0.06, r, 0.0]
    sdf = _LeverSdf(pivot, length)
    return TaskDraft(
        direction="down",
        scenario={
            "attempt": f"turn the door handle down {drop:.2f} m",
            "reason": "the door handle is locked",
            "task_object": {
                "body": "lever",
                "joint": "revolute",
                "parent_frame": "pivot_on_wall",
                "child_frame": "pivot_on_lever",
                "axis": [1.0, 0.0, 0.0],
                "limits": [0.0, 1.2],
                "lock_strength": 100.0,
                "lock_deflection": 0.01,
            },
            "incapable": {"locked": True},
            "capable": {"damping": 0.2, "stiffness": 3.0},
            "x_f": _R(x_f),
            "rpy_f": [round(HALF_PI, 4), 0.0, 0.0],
            "displacement": _R([0.0, r * (1 - math.cos(theta)), -drop]),
            "rpy_d": [round(HALF_PI + theta, 4), 0.0, 0.0],
            "base_free": False,
            "approach_offset": [-0.12, 0.0, 0.0],
            # A lighter squeeze than a pulled handle's (like pull_down).
            "grasp": {**BAR_GRASP, "force": 200.0},
            "per_robot": StartOverrides("top_grasp"),
        },
        sdf=sdf,
        params={"length": length, "drop": drop, "theta": round(theta, 4)},
    )


def CratePush(rng, p_WS) -> TaskDraft:
    """A crate or shelf on the floor pushed in a horizontal direction θ
    (−45° right of forward to 90° left) with the closed fingertips, its
    face turned toward the hand; bolted down in the incapable variant."""
    theta = _U(rng, -math.pi / 4, HALF_PI)
    u = np.array([math.cos(theta), math.sin(theta), 0.0])
    x_f = _Reach(rng, p_WS, (-0.1, 0.15))
    depth, width = _U(rng, 0.3, 0.5), _U(rng, 0.35, 0.8)
    height = round(max(x_f[2] + _U(rng, 0.1, 0.4), 0.6), 4)
    distance = _U(rng, 0.15, 0.25)
    center = x_f + u * (PUSH_STANDOFF + depth / 2)
    crate = Link(
        "crate",
        (center[0], center[1], 0, 0, 0, theta),
        40.0,
        BoxInertia(40.0, (depth, width, height)),
        [
            Shape(
                "crate",
                "box",
                (depth, width, height),
                pose=(0, 0, 0.005 + height / 2, 0, 0, 0),
                color=LIGHT_WOOD,
                surface="grip",
            )
        ],
        com=(0, 0, 0.005 + height / 2),
        welded=False,
    )
    pose = (center[0], center[1], 0, 0, 0, theta)
    sdf = SceneSdf(
        "crate_scene",
        f"a crate pushed at {math.degrees(theta):.0f} degrees",
        [FloorLink(), crate],
        _SlideFrames("floor", "crate", pose),
    )
    scenario = _PushScenario("crate", u, x_f, distance, "crate")
    # The joint frames are turned by θ: the slide is their x axis.
    scenario["task_object"] = {
        **_Prismatic("floor", "crate", [1.0, 0.0, 0.0], [0.0, 0.5]),
        "lock_strength": 5000.0,
        "lock_deflection": 0.001,
    }
    return TaskDraft(
        direction=DirectionLabel(u),
        scenario=scenario,
        sdf=sdf,
        params={
            "theta_deg": round(math.degrees(theta), 2),
            "size": [depth, width, height],
            "distance": distance,
        },
    )


def _PanelScene(name, comment, x_f, panel_size, panel_offset, bar_vertical):
    """A wall with a panel (a window sash or a sliding door) in front of
    it; the panel's handle bar is at x_f, 5 cm in front of its centre."""
    front = x_f + [0.05, 0.0, 0.0] + np.asarray(panel_offset)
    wall = Link(
        "wall",
        (front[0] + 0.04, x_f[1], 0, 0, 0, 0),
        50.0,
        BoxInertia(50.0, (0.04, 2.0, 2.2)),
        [
            Shape(
                "wall",
                "box",
                (0.04, 2.0, 2.2),
                pose=(0, 0, 1.1, 0, 0, 0),
                color=WALL,
            )
        ],
    )
    bar = _Bar("handle", tuple(x_f - front), 0.16, bar_vertical)
    panel = Link(
        "panel",
        tuple(front) + (0, 0, 0),
        2.0,
        BoxInertia(2.0, panel_size),
        [Shape("panel", "box", tuple(panel_size), color=WOOD), bar],
        welded=False,
    )
    pose = tuple(front) + (0, 0, 0)
    return SceneSdf(
        name,
        comment,
        [FloorLink(), wall, panel],
        _SlideFrames("wall", "panel", pose),
        {"panel_in_wall": ["wall", "panel"]},
    )


def WindowUp(rng, p_WS) -> TaskDraft:
    """A window sash slid up by a horizontal handle on its lower rail;
    jammed in the incapable variant."""
    x_f = _Reach(rng, p_WS, (-0.1, 0.1))
    width, height = _U(rng, 0.4, 0.7), _U(rng, 0.3, 0.5)
    rise = _U(rng, 0.12, 0.2)
    sdf = _PanelScene(
        "window_scene",
        "a sliding window sash",
        x_f,
        (0.04, width, height),
        (0, 0, height / 2 - 0.06),
        bar_vertical=False,
    )
    return TaskDraft(
        direction="up",
        scenario={
            "attempt": f"slide the window up {rise:.2f} m",
            "reason": "the window is jammed",
            "task_object": _Prismatic("wall", "panel", [0, 0, 1.0], [0.0, 0.4]),
            "incapable": {"locked": True},
            # A light sash: its weight (4.9 N) is a small part of what the
            # arm lifts at x_f (28-37 N, TaskStrength); a 2 kg sash left
            # the capable variant at the arm's limit, and it stalled.
            "capable": {"damping": 5.0, "mass": 0.5},
            "x_f": _R(x_f),
            "rpy_f": [round(HALF_PI, 4), 0.0, 0.0],
            "displacement": [0.0, 0.0, rise],
            "base_free": False,
            "approach_offset": [-0.08, 0.0, 0.0],
            "grasp": dict(BAR_GRASP),
            "per_robot": StartOverrides("top_grasp"),
        },
        sdf=sdf,
        params={"size": [width, height], "rise": rise},
    )


def PanelSlide(rng, p_WS) -> TaskDraft:
    """A sliding panel (a wardrobe door) slid left or right by a vertical
    bar handle; locked in the incapable variant."""
    sign = 1.0 if rng.uniform() < 0.5 else -1.0
    x_f = _Reach(rng, p_WS, (-0.15, 0.1))
    width, height = _U(rng, 0.4, 0.7), _U(rng, 0.6, 1.0)
    distance = _U(rng, 0.15, 0.2)
    # The handle is near the panel's trailing edge.
    offset = (0, sign * (width / 2 - 0.06), 0)
    sdf = _PanelScene(
        "panel_scene",
        "a sliding panel",
        x_f,
        (0.04, width, height),
        offset,
        bar_vertical=True,
    )
    u = [0.0, sign, 0.0]
    return TaskDraft(
        direction=DirectionLabel(u),
        scenario={
            "attempt": f"slide the panel {distance:.2f} m {DirectionLabel(u)}",
            "reason": "the panel is locked",
            "task_object": _Prismatic("wall", "panel", u, [0.0, 0.5]),
            "incapable": {"locked": True},
            "capable": {"damping": 5.0},
            "x_f": _R(x_f),
            "rpy_f": [0.0, 0.0, 0.0],
            "displacement": _R(distance * np.asarray(u)),
            "base_free": True,
            "approach_offset": [-0.08, 0.0, 0.0],
            "grasp": dict(BAR_GRASP),
            "per_robot": StartOverrides("side_grasp"),
        },
        sdf=sdf,
        params={"size": [width, height], "distance": distance},
    )


# The generated families, in the order tasks are dealt to them.
FAMILIES = {
    "cup_lift": CupLift,
    "table_box": TableBox,
    "drawer_pull": DrawerPull,
    "lever_down": LeverDown,
    "crate_push": CratePush,
    "window_up": WindowUp,
    "panel_slide": PanelSlide,
}
# The built-in tasks form a family of their own.
BUILTIN_FAMILY = "builtin"
