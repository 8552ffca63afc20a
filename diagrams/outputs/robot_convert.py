"""``incapability robots convert FILE --out DIR``: a copy of a robot
description whose STL and COLLADA meshes are OBJ files that Drake reads
everywhere: its collision queries, Meshcat and the video renderer
(models/meshes.py says which reads what; README, "Your own robot").

The copy is DIR/<the model file's name>, with each converted mesh in
DIR/meshes/ and named by a relative path; every other file the model names
by a relative path is named by its absolute path instead (package:// and
model:// URLs are kept), and DIR/<the YAML's name> is the description with
``model`` pointing at the copy and its package paths absolute. A COLLADA
visual without a material of its own in the model takes the diffuse
colour of the COLLADA material that covers most of its triangles (an OBJ
carries no colour here). Files are written meshes first and the YAML last,
each atomically, so that a run that fails leaves no description pointing
at a file that is not there.
"""

import dataclasses as dc
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

from incapability.diagrams.outputs.io import WriteAtomically
from incapability.models.meshes import (
    CONVERTIBLE_FORMATS,
    MAX_MODEL_BYTES,
    MeshError,
    MeshReferences,
    ObjText,
    ParseModelXml,
    ReadCollada,
    ReadStl,
    ResolveModelUri,
)
from incapability.models.robot import LoadRobotConfig
from incapability.models.user_files import ReadUserText
from incapability.models.yaml_input import LoadYamlText
from incapability.systems.robot_model import RobotModelFile, RobotPackageMap


@dc.dataclass
class Converted:
    """What ConvertRobot wrote."""

    robot: Path
    model: Path
    # (role, link, the model's URI, the OBJ written) per converted mesh.
    meshes: list[tuple[str, str, str, Path]]
    # Relative references made absolute (URI as written -> absolute path).
    absolute: dict[str, str]


def _Colour(visual: ET.Element, tag_urdf: bool, rgba, name: str):
    """Gives a visual without a material the colour ``rgba``."""
    if rgba is None or visual.find("material") is not None:
        return
    material = ET.SubElement(visual, "material")
    text = " ".join(f"{c:.4g}" for c in rgba)
    if tag_urdf:
        material.set("name", name)
        ET.SubElement(material, "color").set("rgba", text)
    else:
        ET.SubElement(material, "diffuse").text = text


def ConvertRobot(robot: str, out: str) -> Converted:
    """Writes the converted copy of the robot YAML ``robot`` to the folder
    ``out`` (see the module's docstring); a MeshError or RobotConfigError
    names what cannot be read."""
    config = LoadRobotConfig(robot)
    # The YAML file itself (a built-in name too).
    source_yaml = Path(config.source_file).resolve()
    package_map = RobotPackageMap(config)
    model_path = Path(RobotModelFile(config, package_map))
    out = Path(out)
    targets = {
        "model": (out / model_path.name).resolve(),
        "robot": (out / source_yaml.name).resolve(),
    }
    for what, target in targets.items():
        if target in (model_path.resolve(), source_yaml):
            raise MeshError(
                f"--out {out}: the copy's {what} file {target} would "
                "replace the original; give another folder"
            )
    text = ReadUserText(
        model_path,
        max_bytes=MAX_MODEL_BYTES,
        kind="model file",
        error=MeshError,
    )
    tree = ParseModelXml(text, where=str(model_path))
    urdf = tree.getroot().tag == "robot"
    visuals = {
        mesh: visual
        for visual in tree.getroot().iter("visual")
        for mesh in visual.iter()
    }
    written: dict[Path, tuple] = {}
    names: set[str] = set()
    meshes, absolute = [], {}
    references = MeshReferences(tree)
    for ref in references:
        try:
            source = Path(
                ResolveModelUri(ref.uri, model_path.parent, package_map)
            )
        except MeshError as e:
            raise MeshError(
                f"{model_path}: {ref.role} mesh of link {ref.link!r}: {e}"
            ) from None
        if ref.extension not in CONVERTIBLE_FORMATS:
            if not _IsUrl(ref.uri) and not Path(ref.uri).is_absolute():
                absolute[ref.uri] = str(source)
                ref.SetUri(str(source))
            continue
        if source not in written:
            if ref.extension == ".stl":
                vertices, triangles = ReadStl(source)
                rgba = None
            else:
                mesh = ReadCollada(source)
                vertices, triangles = mesh.vertices, mesh.triangles
                rgba = mesh.rgba
            target = out / "meshes" / _UniqueName(source, names)
            obj = ObjText(vertices, triangles, comment=f"from {source}")
            WriteAtomically(target, obj)
            written[source] = (target, rgba)
        target, rgba = written[source]
        meshes.append((ref.role, ref.link, ref.uri, target))
        ref.SetUri(f"meshes/{target.name}")
        if ref.role == "visual" and ref.element in visuals:
            link = ref.link.replace("::", "_")
            _Colour(
                visuals[ref.element],
                urdf,
                rgba,
                f"converted_{link}_{target.stem}",
            )
    # SDFormat's includes of other files, by relative path.
    for uri in tree.getroot().iter("uri"):
        text = (uri.text or "").strip()
        if text and all(uri is not r.element for r in references):
            if not _IsUrl(text) and not Path(text).is_absolute():
                resolved = str((model_path.parent / text).resolve())
                absolute[text] = resolved
                uri.text = resolved
    model_text = ET.tostring(tree.getroot(), encoding="unicode")
    model_out = WriteAtomically(
        targets["model"], '<?xml version="1.0"?>\n' + model_text + "\n"
    )
    description = yaml.safe_load(
        LoadYamlText(str(source_yaml), error=MeshError)
    )
    description["model"] = model_out.name
    if config.package_xmls:
        description["package_xmls"] = list(config.package_xmls)
    if config.packages:
        description["packages"] = dict(config.packages)
    header = (
        f"# Converted from {source_yaml} by `incapability robots "
        f"convert`: {len(meshes)} mesh reference(s) now OBJ files in "
        "meshes/.\n# The original's comments are not kept.\n"
    )
    robot_out = WriteAtomically(
        targets["robot"],
        header
        + yaml.safe_dump(description, sort_keys=False, allow_unicode=True),
    )
    return Converted(robot_out, model_out, meshes, absolute)


def _IsUrl(uri: str) -> bool:
    return "://" in uri


def _UniqueName(source: Path, names: set) -> str:
    """<folder>_<stem>.obj (the folder tells visual/ from collision/ copies
    of one name apart), with a number when that is taken."""
    base = (
        f"{source.parent.name}_{source.stem}"
        if source.parent.name
        else source.stem
    )
    name, i = f"{base}.obj", 2
    while name in names:
        name, i = f"{base}_{i}.obj", i + 1
    names.add(name)
    return name
