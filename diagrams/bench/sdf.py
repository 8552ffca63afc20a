"""SDFormat text of generated scenes, from plain shape descriptions.

Pure functions: a scene is a list of ``Link`` s, ``Frame`` s and collision
filter groups; ``SceneSdf`` renders them in the style of the built-in
scenes (models/scenes/*.sdf): a welded floor, welded furniture, the task
object unwelded (the scenario adds its joint), and rigid-hydroelastic
handles for the finger pads to grasp.
"""

import dataclasses as dc

# Contact surfaces: Coulomb friction, and whether the surface is a rigid
# hydroelastic one (a handle the compliant finger pads hold with a patch).
SURFACES = {
    "plain": (0.6, False),
    "grip": (1.0, False),
    "handle": (1.0, True),
}
WOOD = (0.62, 0.45, 0.30)
LIGHT_WOOD = (0.78, 0.66, 0.48)
METAL = (0.55, 0.57, 0.60)
WALL = (0.86, 0.82, 0.74)
CERAMIC = (0.96, 0.96, 0.94)
RED = (0.80, 0.15, 0.12)


@dc.dataclass
class Shape:
    """A box (size = 3 extents) or a cylinder (size = radius, length)."""

    name: str
    kind: str
    size: tuple
    # Pose in the link frame: x y z roll pitch yaw (m, rad).
    pose: tuple = (0, 0, 0, 0, 0, 0)
    color: tuple = WOOD
    # A key of SURFACES, or None for a visual-only shape.
    surface: str | None = "plain"


@dc.dataclass
class Link:
    name: str
    # Pose of the link frame in the model (= world) frame.
    pose: tuple
    mass: float
    # Diagonal rotational inertia about the centre of mass, kg·m².
    inertia: tuple
    shapes: list[Shape]
    # Centre of mass in the link frame.
    com: tuple = (0, 0, 0)
    # Welded to the world (furniture) or not (the task object).
    welded: bool = True


@dc.dataclass
class Frame:
    name: str
    attached_to: str
    # Pose relative to the model frame.
    pose: tuple


def BoxInertia(mass: float, size) -> tuple:
    """Diagonal inertia of a solid box about its centre."""
    x, y, z = size
    return (
        mass * (y * y + z * z) / 12,
        mass * (x * x + z * z) / 12,
        mass * (x * x + y * y) / 12,
    )


def _Num(v: float) -> str:
    text = f"{float(v):.6g}"
    return "0" if text == "-0" else text


def _Pose(pose) -> str:
    return " ".join(_Num(v) for v in pose)


def _Geometry(shape: Shape) -> str:
    if shape.kind == "box":
        return f"<box><size>{_Pose(shape.size)}</size></box>"
    radius, length = shape.size
    return (
        f"<cylinder><radius>{_Num(radius)}</radius>"
        f"<length>{_Num(length)}</length></cylinder>"
    )


def _ShapeSdf(shape: Shape) -> list[str]:
    r, g, b = shape.color
    geometry = _Geometry(shape)
    lines = [
        f'      <visual name="{shape.name}">',
        f"        <pose>{_Pose(shape.pose)}</pose>",
        f"        <geometry>{geometry}</geometry>",
        f"        <material><diffuse>{_Num(r)} {_Num(g)} {_Num(b)} 1"
        "</diffuse></material>",
        "      </visual>",
    ]
    if shape.surface is None:
        return lines
    mu, rigid = SURFACES[shape.surface]
    lines += [
        f'      <collision name="{shape.name}">',
        f"        <pose>{_Pose(shape.pose)}</pose>",
        f"        <geometry>{geometry}</geometry>",
        "        <drake:proximity_properties>",
    ]
    if rigid:
        lines += [
            "          <drake:rigid_hydroelastic/>",
            "          <drake:mesh_resolution_hint>0.02"
            "</drake:mesh_resolution_hint>",
        ]
    lines += [
        f"          <drake:mu_dynamic>{_Num(mu)}</drake:mu_dynamic>",
        f"          <drake:mu_static>{_Num(mu)}</drake:mu_static>",
        "        </drake:proximity_properties>",
        "      </collision>",
    ]
    return lines


def _LinkSdf(link: Link) -> list[str]:
    ixx, iyy, izz = link.inertia
    lines = [
        f'    <link name="{link.name}">',
        f"      <pose>{_Pose(link.pose)}</pose>",
        "      <inertial>",
        f"        <pose>{_Pose(tuple(link.com) + (0, 0, 0))}</pose>",
        f"        <mass>{_Num(link.mass)}</mass>",
        f"        <inertia><ixx>{_Num(ixx)}</ixx><iyy>{_Num(iyy)}</iyy>"
        f"<izz>{_Num(izz)}</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz>"
        "</inertia>",
        "      </inertial>",
    ]
    for shape in link.shapes:
        lines += _ShapeSdf(shape)
    lines.append("    </link>")
    if link.welded:
        lines += [
            f'    <joint name="{link.name}_weld" type="fixed">',
            f"      <parent>world</parent><child>{link.name}</child>",
            "    </joint>",
        ]
    return lines


def FloorLink() -> Link:
    """The floor of the built-in scenes: a 6 m × 6 m slab, top at z = 0."""
    return Link(
        name="floor",
        pose=(0, 0, -0.05, 0, 0, 0),
        mass=1.0,
        inertia=(1.0, 1.0, 1.0),
        shapes=[Shape("floor", "box", (6, 6, 0.1), color=(0.9, 0.9, 0.88))],
    )


def SceneSdf(
    name: str,
    comment: str,
    links: list[Link],
    frames: list[Frame] = (),
    filter_groups: dict[str, list[str]] | None = None,
) -> str:
    """The SDFormat text of one model holding ``links`` and ``frames``;
    each filter group's members never collide with each other."""
    lines = [
        '<?xml version="1.0"?>',
        f"<!-- {comment} (generated by `incapability bench generate`) -->",
        '<sdf version="1.9" xmlns:drake="http://drake.mit.edu">',
        f'  <model name="{name}">',
    ]
    for link in links:
        lines += _LinkSdf(link)
    for frame in frames:
        lines += [
            f'    <frame name="{frame.name}" attached_to="'
            f'{frame.attached_to}">',
            f'      <pose relative_to="__model__">{_Pose(frame.pose)}</pose>',
            "    </frame>",
        ]
    for group, members in (filter_groups or {}).items():
        lines.append(f'    <drake:collision_filter_group name="{group}">')
        lines += [f"      <drake:member>{m}</drake:member>" for m in members]
        lines += [
            "      <drake:ignored_collision_filter_group>"
            f"{group}</drake:ignored_collision_filter_group>",
            "    </drake:collision_filter_group>",
        ]
    lines += ["  </model>", "</sdf>", ""]
    return "\n".join(lines)
