"""The files a robot description's model names: the ``<mesh>`` of each
visual and collision by role and link, the model files its SDFormat
``<include>``s bring in (a model folder through its model.config), and
where each URI points (package:// and model:// through the description's
package map, file:// URLs, relative paths). What Drake reads of each mesh
format is models/meshes.py's.

Drake's parsers ignore XML namespaces; ElementTree does not, so a model
that writes ``drake:`` (or any) prefixed elements without declaring the
prefix is read with the prefix declared (ParseModelXml).
"""

import dataclasses as dc
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from incapability.models.meshes import (
    MAX_MODEL_BYTES,
    MESHCAT_FORMATS,
    PROXIMITY_FORMATS,
    VIDEO_FORMATS,
    MeshError,
    ReadBounded,
)

# How deep includes may nest, and how many files a model may bring in.
MAX_MODEL_FILES = 64
# The URI given to a prefix a model uses without declaring it.
_UNDECLARED = "urn:incapability:undeclared:{}"
_DRAKE = "http://drake.mit.edu"


@dc.dataclass
class MeshReference:
    """One ``<mesh>`` of a model file."""

    # "visual" or "collision".
    role: str
    # The link it belongs to (scoped by its models in SDFormat: a::b).
    link: str
    # The file as the model names it (a path, file:// or package:// URL).
    uri: str
    # The element holding ``uri``: URDF's <mesh> (attribute filename) or
    # SDFormat's <uri>.
    element: ET.Element
    # The model file it is in ("" when not known: MeshReferences' trees).
    file: str = ""

    @property
    def extension(self) -> str:
        return Path(self.uri.split("?")[0]).suffix.lower()

    @property
    def _where(self) -> str:
        where = f"link {self.link!r}"
        return f"{where} in {Path(self.file).name}" if self.file else where

    def Problem(self) -> str | None:
        """What Drake will not do with this mesh (None: it reads it)."""
        ext = self.extension
        if self.role == "collision" and ext not in PROXIMITY_FORMATS:
            return (
                f"collision mesh {self.uri} of {self._where}: Drake "
                f"reads collision meshes only as {', '.join(PROXIMITY_FORMATS)}"
                ", so the model does not load"
            )
        if self.role == "visual" and ext not in MESHCAT_FORMATS:
            return (
                f"visual mesh {self.uri} of {self._where}: Drake draws "
                f"{', '.join(MESHCAT_FORMATS)} only, so the link is not drawn "
                "(live, in recordings or in videos)"
            )
        if self.role == "visual" and ext not in VIDEO_FORMATS:
            return (
                f"visual mesh {self.uri} of {self._where}: Drake's video "
                f"renderer reads {', '.join(VIDEO_FORMATS)} only, so the link "
                "is missing from videos (Meshcat draws it)"
            )
        return None

    def SetUri(self, uri: str):
        if self.element.tag == "mesh":
            self.element.set("filename", uri)
        else:
            self.element.text = uri
        self.uri = uri


def ParseModelXml(text: str, *, where: str) -> ET.ElementTree:
    """A URDF or SDFormat file's XML, comments kept (for a rewritten copy),
    or a MeshError naming ``where``. A namespace prefix the file uses
    without declaring it (Drake's parsers ignore namespaces; ``drake:`` in
    a URDF commonly goes undeclared) is declared for the read."""
    ET.register_namespace("drake", _DRAKE)
    try:
        root = _Parse(text)
    except ET.ParseError as e:
        if "unbound prefix" not in str(e):
            raise MeshError(f"{where}: not well-formed XML: {e}") from None
        try:
            root = _Parse(_Declared(text))
        except ET.ParseError as again:
            raise MeshError(f"{where}: not well-formed XML: {again}") from None
    except (LookupError, ValueError) as e:
        # LookupError: an encoding the XML declaration names that is none.
        raise MeshError(f"{where}: not well-formed XML: {e}") from None
    if root.tag not in ("robot", "sdf"):
        raise MeshError(
            f"{where}: the root element is <{root.tag}>, not a URDF <robot> "
            "or an SDFormat <sdf>"
        )
    return ET.ElementTree(root)


def _Parse(text: str) -> ET.Element:
    parser = ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))
    return ET.fromstring(text, parser=parser)


def _Declared(text: str) -> str:
    """``text`` with each namespace prefix it uses but does not declare
    declared on its root element (drake: as Drake's own namespace)."""
    used = set(re.findall(r"</?([A-Za-z_][\w.-]*):[A-Za-z_]", text))
    used |= set(re.findall(r"\s([A-Za-z_][\w.-]*):[A-Za-z_][\w.-]*\s*=", text))
    declared = set(re.findall(r"xmlns:([A-Za-z_][\w.-]*)\s*=", text))
    missing = sorted(used - declared - {"xml", "xmlns"})
    attributes = "".join(
        f' xmlns:{prefix}="'
        f'{_DRAKE if prefix == "drake" else _UNDECLARED.format(prefix)}"'
        for prefix in missing
    )
    for prefix in missing:
        if prefix != "drake":
            ET.register_namespace(prefix, _UNDECLARED.format(prefix))
    # After the root element's name (past an XML declaration and comments).
    root = re.search(r"<(robot|sdf)\b", text)
    if root is None:
        return text
    return text[: root.end()] + attributes + text[root.end() :]


def MeshReferences(tree: ET.ElementTree) -> list[MeshReference]:
    """Every <mesh> of a model file's visuals and collisions (ParseModelXml),
    in document order."""
    root = tree.getroot()
    found = []
    if root.tag == "robot":
        for link in root.iter("link"):
            for role in ("visual", "collision"):
                for element in link.findall(f"{role}/geometry/mesh"):
                    uri = element.get("filename", "")
                    found.append(
                        MeshReference(role, link.get("name", ""), uri, element)
                    )
        return found

    def Walk(node, scope):
        for child in node:
            if child.tag in ("model", "world"):
                name = child.get("name", "")
                Walk(child, [*scope, name] if child.tag == "model" else scope)
            elif child.tag == "link":
                link = "::".join([*scope, child.get("name", "")])
                for role in ("visual", "collision"):
                    for uri in child.findall(f"{role}/geometry/mesh/uri"):
                        text = (uri.text or "").strip()
                        found.append(MeshReference(role, link, text, uri))

    Walk(root, [])
    return found


def PackageHint(message: str) -> str:
    """What to write in the robot description when Drake's ``message``
    says a package is unknown ("" otherwise)."""
    # Drake's URDF and mesh resolution, and SDFormat's includes.
    found = re.search(r"unknown package '([^']+)'", message) or re.search(
        r"Unable to find uri\[package://([^/\]]+)", message
    )
    if not found:
        return ""
    name = found.group(1)
    return (
        f"; name its folder in the description's packages ({{{name}: "
        f"FOLDER}}) or its package.xml in package_xmls"
    )


def _Named(uri: str, folder, package_map) -> Path:
    """The path a model's URI names: a package:// or model:// URL through
    ``package_map`` (a pydrake PackageMap), a file:// URL, or a path
    (relative to the model's ``folder``); a MeshError naming the URI when
    it does not resolve."""
    if uri.startswith(("package://", "model://")):
        try:
            return Path(package_map.ResolveUrl(uri))
        except RuntimeError as e:
            raise MeshError(
                f"{uri}: does not resolve: {e}{PackageHint(str(e))}"
            ) from None
    if uri.startswith("file://"):
        return Path(uri[len("file://") :])
    if "://" in uri:
        raise MeshError(f"{uri}: only package://, model:// and file:// URLs")
    path = Path(uri)
    return path if path.is_absolute() else Path(folder) / path


def ResolveModelUri(uri: str, folder, package_map) -> str:
    """The file a model names (a mesh): _Named's path, absolute, or a
    MeshError naming the URI when it is not a file."""
    path = _Named(uri, folder, package_map)
    if not path.is_file():
        raise MeshError(f"{uri}: no file {path}")
    return str(path.resolve())


@dc.dataclass
class ModelFile:
    """A model file as ModelFiles read it."""

    path: Path
    tree: ET.ElementTree
    # Its SDFormat <include>s: (the <uri> element, the model file it names;
    # None when, not strict, the URI does not resolve).
    includes: list

    def Meshes(self) -> list[MeshReference]:
        found = MeshReferences(self.tree)
        for r in found:
            r.file = str(self.path)
        return found


def ReadModelFile(path, *, max_bytes: int = MAX_MODEL_BYTES) -> ET.ElementTree:
    """A model file's XML (ParseModelXml), its size bounded and its text
    UTF-8, or a MeshError naming it."""
    data = ReadBounded(path, max_bytes=max_bytes, kind="model file")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise MeshError(f"{path}: byte {e.start} is not UTF-8") from None
    return ParseModelXml(text, where=str(path))


def ModelFiles(
    path, package_map, *, strict: bool = True, max_files: int = MAX_MODEL_FILES
) -> list[ModelFile]:
    """The model file ``path`` and every model file its SDFormat
    ``<include>``s name, transitively (each once, in the order first
    reached). ``strict``: a file that cannot be read or an include that
    does not resolve is a MeshError naming it; otherwise it is left out
    (for advice on a model whose own load already failed)."""
    found: dict[Path, ModelFile] = {}
    pending = [Path(path).resolve()]
    while pending:
        current = pending.pop(0)
        if current in found:
            continue
        if len(found) >= max_files:
            raise MeshError(f"{path}: includes more than {max_files} files")
        try:
            tree = ReadModelFile(current)
        except MeshError:
            if strict:
                raise
            continue
        includes = []
        for include in tree.getroot().iter("include"):
            element = include.find("uri")
            text = "" if element is None else (element.text or "").strip()
            if not text:
                continue
            try:
                included = _ResolveInclude(text, current.parent, package_map)
            except MeshError as e:
                if strict:
                    raise MeshError(f"{current}: <include> {e}") from None
                included = None
            includes.append((element, included))
            if included is not None:
                pending.append(included)
        found[current] = ModelFile(current, tree, includes)
    return list(found.values())


def _ResolveInclude(uri, folder, package_map) -> Path:
    """The model file an <include> names: a file, or a model folder's file
    (the ``<sdf>`` its model.config names)."""
    path = _Named(uri, folder, package_map)
    if path.is_dir():
        path = _ModelConfigFile(uri, path)
    if not path.is_file():
        raise MeshError(f"{uri}: no file {path}")
    return path.resolve()


def _ModelConfigFile(uri, folder: Path) -> Path:
    """The model file a model folder's model.config names (its first
    ``<sdf>``), or a MeshError."""
    config = folder / "model.config"
    try:
        root = ET.fromstring(
            ReadBounded(config, max_bytes=2**20, kind="model.config")
        )
    except (ET.ParseError, LookupError, ValueError) as e:
        raise MeshError(f"{uri}: {config}: not well-formed XML: {e}") from None
    name = (root.findtext("sdf") or "").strip()
    if not name:
        raise MeshError(f"{uri}: {config} names no <sdf> file")
    return folder / name
