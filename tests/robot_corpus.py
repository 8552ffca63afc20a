"""The corpus of robot-description pathologies (tests/robots/), for the
tests: each fixture's fix is its lines marked "# fix" (removed in the copy
without the fix), or, where the fix is a default, a commented-out line
marked "# unfixed" (uncommented in that copy)."""

import re
import struct
from pathlib import Path

import numpy as np

from incapability.models.robot import LoadRobotConfig, RobotConfig

CORPUS = Path(__file__).resolve().parent / "robots"
REPO = CORPUS.parents[1]

# Every physics field of a robot description, on the corpus's pedestal arm
# (a floating root): the tests of the fields, the Counterbalance and the
# statics start from it.
ONE_OF_EVERYTHING = f"""
name: physics
model: {CORPUS / "pedestal_arm.sdf"}
package_xmls: [{REPO / "models" / "package.xml"}]
end_effector: {{frame: tool_frame}}
base: {{type: none, mount: {{body: base_link, xyz: [0.5, 0, 0.1],
        rpy: [0, 0, 1.5708]}}}}
arm_joints: [r_shoulder_pan, r_shoulder_lift, r_upper_arm_roll, r_elbow_flex,
             r_forearm_roll, r_wrist_flex, r_wrist_roll]
torso_joint: torso_lift
gripper: {{joints: [r_gripper_l_finger, r_gripper_r_finger], open: 0.04}}
counterbalance: {{r_shoulder_lift: 0.5, torso_lift: 1.0}}
effort_limits: {{r_shoulder_lift: 12.0}}
velocity_limits: {{r_elbow_flex: 0.5}}
"""


def LoadRobotText(tmp_path: Path, text: str) -> RobotConfig:
    """A robot description written to ``tmp_path`` and loaded."""
    path = tmp_path / "robot.yaml"
    path.write_text(text)
    return LoadRobotConfig(str(path))


def Fixture(name: str, tmp_path: Path, *, fixed: bool = True) -> str:
    """The fixture's description file: as written, or a copy in
    ``tmp_path`` without its "# fix" lines and with its "# unfixed" lines
    uncommented (its relative paths made absolute)."""
    if fixed:
        return str(CORPUS / f"{name}.yaml")
    text = (CORPUS / f"{name}.yaml").read_text()
    assert "# fix" in text or "# unfixed" in text, f"{name} has no fix"
    lines = [
        re.sub(r"^(\s*)# (.*?)\s*# unfixed$", r"\1\2", ln)
        for ln in text.splitlines()
        if not ln.endswith("# fix")
    ]
    text = "\n".join(lines) + "\n"
    text = re.sub(
        r"^model: (?!package://)(\S+)$",
        lambda m: f"model: {CORPUS / m.group(1)}",
        text,
        flags=re.M,
    )
    text = re.sub(
        r"^package_xmls: \[(\S+)\]$",
        lambda m: f"package_xmls: [{(CORPUS / m.group(1)).resolve()}]",
        text,
        flags=re.M,
    )
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return str(path)


# Box corners in the order the mesh writers below index them.
_CORNERS = np.array(
    [[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]
)
_FACES = [(0, 1, 3), (0, 3, 2), (4, 6, 7), (4, 7, 5), (0, 4, 5), (0, 5, 1)]
_FACES += [(2, 3, 7), (2, 7, 6), (0, 2, 6), (0, 6, 4), (1, 5, 7), (1, 7, 3)]


def BoxCorners(size) -> np.ndarray:
    """The 8 corners of a box of ``size`` centred at the origin."""
    return _CORNERS * np.asarray(size, dtype=float) / 2


def StlBox(size, *, ascii_text: bool = False) -> bytes:
    """A box as binary (or ASCII) STL, one facet per triangle."""
    corners = BoxCorners(size)
    if ascii_text:
        lines = ["solid box"]
        for face in _FACES:
            lines += ["facet normal 0 0 0", "outer loop"]
            lines += [
                "vertex " + " ".join(repr(float(v)) for v in corner)
                for corner in corners[list(face)]
            ]
            lines += ["endloop", "endfacet"]
        return ("\n".join([*lines, "endsolid box"]) + "\n").encode()
    out = bytearray(80) + struct.pack("<I", len(_FACES))
    for face in _FACES:
        out += struct.pack("<3f", 0, 0, 0)
        for corner in corners[list(face)]:
            out += struct.pack("<3f", *corner)
        out += b"\0\0"
    return bytes(out)


def ColladaBox(size, rgba) -> str:
    """A box as COLLADA the way exporters write it: y up, in centimetres,
    placed by a node matrix (a quarter turn about the file's y and a shift
    of 1 cm along it), as a polylist of quads, with a diffuse colour. In z
    up and metres it is the box of ``size`` centred at the origin."""
    # The file stores local points L; its node matrix M puts them in the
    # file's frame, F = M L, and y up to z up is Z = (F_x, −F_z, F_y). So
    # the box's corners Z (in cm) are written as L = M⁻¹ (Z_x, Z_z, −Z_y).
    c = BoxCorners(size) * 100.0
    M = np.array([[0.0, 0, 1, 0], [0, 1, 0, 1], [-1, 0, 0, 0], [0, 0, 0, 1]])
    file_points = np.stack([c[:, 0], c[:, 2], -c[:, 1]], axis=1)
    local = (np.linalg.inv(M) @ np.c_[file_points, np.ones(8)].T).T[:, :3]
    quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1)]
    quads += [(2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    positions = " ".join(repr(float(v)) for v in local.reshape(-1))
    p = " ".join(f"{i}" for quad in quads for i in quad)
    matrix = " ".join(f"{v:g}" for v in M.reshape(-1))
    colour = " ".join(f"{v:g}" for v in rgba)
    return f"""<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="centimeter" meter="0.01"/><up_axis>Y_UP</up_axis></asset>
  <library_effects><effect id="paint-effect"><profile_COMMON>
    <technique sid="common"><lambert><diffuse>
      <color sid="diffuse">{colour}</color>
    </diffuse></lambert></technique>
  </profile_COMMON></effect></library_effects>
  <library_materials><material id="paint-material" name="paint">
    <instance_effect url="#paint-effect"/></material></library_materials>
  <library_geometries><geometry id="box-mesh"><mesh>
    <source id="box-positions">
      <float_array id="box-positions-array" count="24">{positions}</float_array>
      <technique_common>
        <accessor source="#box-positions-array" count="8" stride="3">
          <param name="X" type="float"/><param name="Y" type="float"/>
          <param name="Z" type="float"/>
        </accessor>
      </technique_common>
    </source>
    <vertices id="box-vertices">
      <input semantic="POSITION" source="#box-positions"/>
    </vertices>
    <polylist material="paint-material" count="6">
      <input semantic="VERTEX" source="#box-vertices" offset="0"/>
      <vcount>4 4 4 4 4 4</vcount><p>{p}</p>
    </polylist>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="Scene" name="Scene">
    <node id="box" name="box" type="NODE">
      <matrix sid="transform">{matrix}</matrix>
      <instance_geometry url="#box-mesh" name="box">
        <bind_material><technique_common>
          <instance_material symbol="paint-material" target="#paint-material"/>
        </technique_common></bind_material>
      </instance_geometry>
    </node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
"""


# The mimic-fingers fixture's links whose boxes PublishedMeshes writes as
# mesh files (the torso, the upper arm and the forearm: links the lift's
# plan and the camera see).
MESHED_LINKS = (
    "torso_lift_link",
    "r_upper_arm_roll_link",
    "r_forearm_roll_link",
)
# The colour ColladaBox gives them.
MESH_RGBA = (0.9, 0.45, 0.1, 1.0)


def PublishedMeshes(tmp_path: Path, *, collisions: bool = True) -> Path:
    """The mimic-fingers fixture as a published URDF has it: the boxes of
    MESHED_LINKS as STL collision meshes (binary, the first one ASCII;
    ``collisions`` False: boxes still) and COLLADA visuals without a URDF
    material, in ``tmp_path``/meshes/; returns the robot YAML (its other
    files absolute)."""
    urdf = (CORPUS / "mimic_fingers.urdf").read_text()
    meshes = tmp_path / "meshes"
    meshes.mkdir(parents=True, exist_ok=True)
    count = 0

    def Replace(match):
        nonlocal count
        role, name, origin, size = match.groups()
        sizes = [float(v) for v in size.split()]
        stem = f"{link}_{name}"
        if role == "collision":
            if not collisions:
                return match.group(0)
            count += 1
            data = StlBox(sizes, ascii_text=count == 1)
            (meshes / f"{stem}.stl").write_bytes(data)
            geometry = f'<mesh filename="meshes/{stem}.stl"/>'
            return (
                f'<collision name="{name}">{origin}<geometry>{geometry}'
                "</geometry></collision>"
            )
        (meshes / f"{stem}.dae").write_text(ColladaBox(sizes, MESH_RGBA))
        geometry = f'<mesh filename="meshes/{stem}.dae"/>'
        return (
            f'<visual name="{name}">{origin}<geometry>{geometry}'
            "</geometry></visual>"
        )

    pattern = re.compile(
        r'<(collision|visual) name="([a-z_]+)">(<origin[^>]*/>)<geometry><box '
        r'size="([^"]+)"/></geometry>(?:<material[^>]*>.*?</material>)?</\1>'
    )
    out = []
    for block in re.split(r"(?=<link )", urdf):
        found = re.match(r'<link name="([a-z_]+)"', block)
        link = found.group(1) if found else ""
        out.append(
            pattern.sub(Replace, block) if link in MESHED_LINKS else block
        )
    (tmp_path / "published.urdf").write_text("".join(out))
    text = (CORPUS / "mimic_fingers.yaml").read_text()
    text = text.replace("model: mimic_fingers.urdf", "model: published.urdf")
    text = text.replace(
        "package_xmls: [../../models/package.xml]",
        f"package_xmls: [{REPO / 'models' / 'package.xml'}]",
    )
    text = text.replace("name: mimic_fingers", "name: published")
    path = tmp_path / "published.yaml"
    path.write_text(text)
    return path
