"""``incapability robots convert FILE --out DIR``: a copy of a robot
description whose STL and COLLADA meshes are OBJ files that Drake reads
everywhere: its collision queries, Meshcat and the video renderer
(models/meshes.py says which reads what; README, "Your own robot").

- DIR/<the model file's name> is the model, each converted mesh named by
  its path in DIR/meshes/ (relative);
- beside it is a copy of every model file it includes (SDFormat
  ``<include>``s, transitively, a model folder through its model.config:
  a wrapper's URDF is converted too), each include naming its copy's
  absolute path (Drake's SDFormat parser does not resolve an include's
  relative path against its file);
- every other file the models name by a relative path is named by its
  absolute path (package:// and model:// URLs are kept);
- DIR/<the YAML's name> is the description, ``model`` the copy and its
  package paths absolute.

A COLLADA visual without a material of its own in the model takes the
diffuse colour of the COLLADA material that covers most of its triangles
(an OBJ carries no colour here). Nothing written replaces a file the
description or its models name. Files are written meshes first, then the
model files, and the YAML last, each atomically, so that a run that fails
leaves no description pointing at a file that is not there.
"""

import dataclasses as dc
import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

from incapability.diagrams.outputs.io import WriteAtomically
from incapability.models.meshes import (
    CONVERTIBLE_FORMATS,
    MeshError,
    ObjText,
    ReadCollada,
    ReadStl,
)
from incapability.models.model_files import ModelFiles, ResolveModelUri
from incapability.models.robot import LoadRobotConfig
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
    # Every model file written: the model's copy first, then the copies
    # of the files it includes.
    models: list[Path] = dc.field(default_factory=list)


def _Colour(visual, *, urdf: bool, rgba, name: str):
    """Gives a visual without a material the colour ``rgba``."""
    if visual is None or rgba is None or visual.find("material") is not None:
        return
    material = ET.SubElement(visual, "material")
    text = " ".join(f"{c:.4g}" for c in rgba)
    if urdf:
        material.set("name", name)
        ET.SubElement(material, "color").set("rgba", text)
    else:
        ET.SubElement(material, "diffuse").text = text


def ConvertRobot(robot: str, *, out: str) -> Converted:
    """Writes the converted copy of the robot YAML ``robot`` to the folder
    ``out`` (see the module's docstring); a MeshError or RobotConfigError
    names what cannot be read."""
    config = LoadRobotConfig(robot)
    # The YAML file itself (a built-in name too).
    source_yaml = Path(config.source_file).resolve()
    package_map = RobotPackageMap(config)
    model_path = Path(RobotModelFile(config, package_map)).resolve()
    out = Path(out)
    files = ModelFiles(model_path, package_map)
    # Each model file's copy: out/<its name> (numbered when two share one).
    names: set[str] = set()
    copies = {
        f.path: (out / _Unique(f.path.name, names)).resolve() for f in files
    }
    robot_out = (out / source_yaml.name).resolve()
    originals = {source_yaml, *copies}
    for target in [*copies.values(), robot_out]:
        if target in originals:
            raise MeshError(
                f"--out {out}: the copy {target} would replace the "
                "original; give another folder"
            )
    # Every mesh of every model file, resolved once; no OBJ written may
    # replace a file the models name.
    references = [
        (f, ref, _Source(ref, f, package_map))
        for f in files
        for ref in f.Meshes()
    ]
    named = {source for _, _, source in references}
    meshes = _Meshes(out, originals=originals | named)
    absolute = {}
    for f, ref, source in references:
        meshes.Convert(ref, f, source, absolute)
    for f in files:
        # Every included model file (strict ModelFiles: each resolved) is
        # copied beside this one, and named by its absolute path (Drake's
        # SDFormat parser does not resolve an include's relative path
        # against its file).
        for element, included in f.includes:
            element.text = str(copies[included])
    # The model files after the meshes, the YAML last.
    for f in files:
        text = ET.tostring(f.tree.getroot(), encoding="unicode")
        WriteAtomically(copies[f.path], '<?xml version="1.0"?>\n' + text + "\n")
    model_out = copies[model_path]
    try:
        description = yaml.safe_load(
            LoadYamlText(str(source_yaml), error=MeshError)
        )
    except yaml.YAMLError as e:
        # Drake's loader read it; PyYAML, which writes the copy, does not.
        raise MeshError(f"{source_yaml}: cannot be copied: {e}") from None
    description["model"] = model_out.name
    if config.package_xmls:
        description["package_xmls"] = list(config.package_xmls)
    if config.packages:
        description["packages"] = dict(config.packages)
    header = (
        f"# Converted from {source_yaml} by `incapability robots "
        f"convert`: {len(meshes.done)} mesh reference(s) now OBJ files in "
        "meshes/.\n# The original's comments are not kept.\n"
    )
    WriteAtomically(
        robot_out,
        header
        + yaml.safe_dump(description, sort_keys=False, allow_unicode=True),
    )
    return Converted(
        robot_out,
        model_out,
        meshes.done,
        absolute,
        models=[copies[f.path] for f in files],
    )


class _Meshes:
    """The OBJ files written to out/meshes, each source converted once."""

    def __init__(self, out: Path, *, originals: set):
        self.out = out
        self.originals = {Path(p).resolve() for p in originals}
        self.written: dict[Path, tuple] = {}
        self.names: set[str] = set()
        # (role, link, URI, OBJ) per converted reference.
        self.done: list[tuple[str, str, str, Path]] = []

    def Convert(self, ref, model_file, source: Path, absolute: dict):
        """Points ``ref`` (whose file is ``source``) at its OBJ copy
        (written on first use), or, for a format Drake reads, at its
        absolute path when it was relative."""
        if ref.extension not in CONVERTIBLE_FORMATS:
            if not _IsUrl(ref.uri) and not Path(ref.uri).is_absolute():
                absolute[ref.uri] = str(source)
                ref.SetUri(str(source))
            return
        if source not in self.written:
            if ref.extension == ".stl":
                vertices, triangles = ReadStl(source)
                rgba = None
            else:
                mesh = ReadCollada(source)
                vertices, triangles = mesh.vertices, mesh.triangles
                rgba = mesh.rgba
            base = source.stem
            if source.parent.name:
                # The folder tells visual/ from collision/ copies apart.
                base = f"{source.parent.name}_{base}"
            target = self.out / "meshes" / _Unique(f"{base}.obj", self.names)
            obj = ObjText(vertices, triangles, comment=f"from {source}")
            if target.resolve() in self.originals:
                raise MeshError(
                    f"--out {self.out}: the converted {target} would replace "
                    "a file the model names; give another folder"
                )
            WriteAtomically(target, obj)
            self.written[source] = (target.resolve(), rgba)
        target, rgba = self.written[source]
        self.done.append((ref.role, ref.link, ref.uri, target))
        ref.SetUri(f"meshes/{target.name}")
        if ref.role == "visual":
            visual = _Visual(model_file.tree, ref.element)
            link = ref.link.replace("::", "_")
            name = f"converted_{link}_{target.stem}"
            urdf = model_file.tree.getroot().tag == "robot"
            _Colour(visual, urdf=urdf, rgba=rgba, name=name)


def _Source(ref, model_file, package_map) -> Path:
    """The file a mesh reference names, or a MeshError naming its link."""
    try:
        return Path(
            ResolveModelUri(ref.uri, model_file.path.parent, package_map)
        )
    except MeshError as e:
        raise MeshError(
            f"{model_file.path}: {ref.role} mesh of link {ref.link!r}: {e}"
        ) from None


def _Visual(tree, element):
    """The <visual> that holds ``element``."""
    for visual in tree.getroot().iter("visual"):
        if any(e is element for e in visual.iter()):
            return visual
    return None


def _IsUrl(uri: str) -> bool:
    return "://" in uri


def _Unique(name: str, names: set) -> str:
    """``name``, or name_2, name_3 … when taken; remembered in ``names``."""
    path = Path(name)
    candidate, i = name, 2
    while candidate in names:
        candidate, i = f"{path.stem}_{i}{path.suffix}", i + 1
    names.add(candidate)
    return candidate
