"""The mesh files a published robot description refers to, and the two
formats such descriptions use that Drake does not read.

Drake 1.51 reads a collision mesh only as .obj, .vtk or .gltf (any other
extension fails the parse: "MakeConvexHull only applies to …"); its Meshcat
draws .obj, .gltf and .dae, and its VTK renderer (the videos) .obj and
.gltf, each skipping the rest with a warning. Published URDFs (the ROS
descriptions of UR, Franka, PR2) carry STL collision meshes and COLLADA
(.dae) visuals, so such a robot does not load, or is drawn without its
links in videos. ``incapability robots convert`` writes OBJ copies of them
with the readers here (README, "Your own robot").

- MeshReferences: every ``<mesh>`` of a URDF or SDFormat file, by role and
  link, with the XML element that names it (to rewrite).
- ReadStl: binary or ASCII STL.
- ReadCollada: the triangles of a COLLADA file's visual scene (triangles,
  polylist and polygons; node matrices, translate, rotate, scale; unit
  and up axis), and the diffuse colour of the material that covers most of
  them.
Every reader bounds the file's size and names the file and what is wrong
in its error (MeshError).
"""

import dataclasses as dc
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from incapability.models import InputError

# What Drake reads, by use (see the module's docstring).
PROXIMITY_FORMATS = (".obj", ".vtk", ".gltf")
MESHCAT_FORMATS = (".obj", ".gltf", ".dae")
VIDEO_FORMATS = (".obj", ".gltf")
# What ``robots convert`` turns into OBJ.
CONVERTIBLE_FORMATS = (".stl", ".dae")
# The largest mesh file read, bytes (a published arm's visual meshes are
# 0.1–5 MB each).
MAX_MESH_BYTES = 256 * 2**20
# The largest model file read, bytes.
MAX_MODEL_BYTES = 16 * 2**20


class MeshError(InputError):
    """A mesh or model file that cannot be read, and why."""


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
    or a MeshError naming ``where``."""
    # Keep the prefix Drake's own elements are written with (drake:...).
    ET.register_namespace("drake", "http://drake.mit.edu")
    parser = ET.XMLParser(target=ET.TreeBuilder(insert_comments=True))
    try:
        root = ET.fromstring(text, parser=parser)
    except (ET.ParseError, LookupError, ValueError) as e:
        # LookupError: an encoding the XML declaration names that is none.
        raise MeshError(f"{where}: not well-formed XML: {e}") from None
    if root.tag not in ("robot", "sdf"):
        raise MeshError(
            f"{where}: the root element is <{root.tag}>, not a URDF <robot> "
            "or an SDFormat <sdf>"
        )
    return ET.ElementTree(root)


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


def ResolveModelUri(uri: str, folder, package_map) -> str:
    """The file a model names (a mesh, an include): a package:// or
    model:// URL through ``package_map`` (a pydrake PackageMap), a file://
    URL, or a path (relative to the model's ``folder``); a MeshError naming
    the URI when it does not resolve to a file."""
    if uri.startswith(("package://", "model://")):
        try:
            path = Path(package_map.ResolveUrl(uri))
        except RuntimeError as e:
            raise MeshError(
                f"{uri}: does not resolve: {e}{PackageHint(str(e))}"
            ) from None
    elif uri.startswith("file://"):
        path = Path(uri[len("file://") :])
    elif "://" in uri:
        raise MeshError(f"{uri}: only package://, model:// and file:// URLs")
    else:
        path = Path(folder) / uri
    if not path.is_file():
        raise MeshError(f"{uri}: no file {path}")
    return str(path.resolve())


@dc.dataclass
class ModelFile:
    """A model file as ModelFiles read it."""

    path: Path
    tree: ET.ElementTree
    # Its SDFormat <include>s: (the <uri> element, the model file it names;
    # None for a model folder, or, when not strict, a URI that does not
    # resolve).
    includes: list

    def Meshes(self) -> list[MeshReference]:
        found = MeshReferences(self.tree)
        for r in found:
            r.file = str(self.path)
        return found


def ReadModelFile(path, *, max_bytes: int = MAX_MODEL_BYTES) -> ET.ElementTree:
    """A model file's XML (ParseModelXml), its size bounded and its text
    UTF-8, or a MeshError naming it."""
    data = _ReadBytes(path, max_bytes)
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise MeshError(f"{path}: byte {e.start} is not UTF-8") from None
    return ParseModelXml(text, where=str(path))


def ModelFiles(
    path, package_map, *, strict: bool = True, max_files: int = 64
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


def _ResolveInclude(uri, folder, package_map) -> Path | None:
    """The model file an <include> names; None for a model folder (its
    model.config names the file; left as it is)."""
    if uri.startswith(("package://", "model://")):
        try:
            path = Path(package_map.ResolveUrl(uri))
        except RuntimeError as e:
            raise MeshError(
                f"{uri}: does not resolve: {e}{PackageHint(str(e))}"
            ) from None
    else:
        path = Path(uri[len("file://") :] if uri.startswith("file://") else uri)
        path = path if path.is_absolute() else Path(folder) / path
    if path.is_dir():
        return None
    if not path.is_file():
        raise MeshError(f"{uri}: no file {path}")
    return path.resolve()


def _ReadBytes(path, max_bytes: int) -> bytes:
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > max_bytes:
            raise MeshError(
                f"{path}: {size} bytes; a mesh may have at most {max_bytes}"
            )
        return path.read_bytes()
    except OSError as e:
        raise MeshError(f"{path}: cannot be read: {e.strerror}") from None


def _Checked(path, vertices, triangles):
    """(vertices, triangles) with vertices shared, or a MeshError."""
    vertices = np.asarray(vertices, dtype=float).reshape(-1, 3)
    triangles = np.asarray(triangles, dtype=np.int64).reshape(-1, 3)
    if len(triangles) == 0:
        raise MeshError(f"{path}: no triangles")
    if not np.all(np.isfinite(vertices)):
        raise MeshError(f"{path}: a vertex coordinate is not finite")
    if triangles.min() < 0 or triangles.max() >= len(vertices):
        raise MeshError(f"{path}: a triangle names a vertex that is not there")
    # Shared vertices (STL repeats them per facet), unused ones dropped.
    used, inverse = np.unique(triangles, return_inverse=True)
    shared, first = np.unique(vertices[used], axis=0, return_inverse=True)
    return shared, first.reshape(-1)[inverse.reshape(-1)].reshape(-1, 3)


def ReadStl(path, *, max_bytes: int = MAX_MESH_BYTES):
    """The (vertices (N, 3), triangles (M, 3)) of a binary or ASCII STL file,
    or a MeshError saying what is wrong with it."""
    data = _ReadBytes(path, max_bytes)
    if len(data) >= 84:
        (count,) = np.frombuffer(data, dtype="<u4", count=1, offset=80)
        if len(data) == 84 + 50 * int(count):
            records = np.frombuffer(
                data,
                dtype=np.dtype(
                    [("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]
                ),
                count=int(count),
                offset=84,
            )
            vertices = records["v"].reshape(-1, 3).astype(float)
            return _Checked(path, vertices, np.arange(len(vertices)))
    head = data[:512].lstrip()
    if not head.startswith(b"solid"):
        raise MeshError(
            f"{path}: neither binary STL (84 + 50 × triangles bytes, "
            f"{len(data)} here) nor ASCII STL (starting 'solid')"
        )
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError as e:
        raise MeshError(
            f"{path}: ASCII STL with a byte that is not ASCII at {e.start}"
        ) from None
    vertices = []
    for number, line in enumerate(text.splitlines(), start=1):
        words = line.split()
        if words[:1] != ["vertex"]:
            continue
        try:
            if len(words) != 4:
                raise ValueError
            vertices.append([float(w) for w in words[1:]])
        except ValueError:
            raise MeshError(
                f"{path}: line {number}: expected 'vertex x y z', got "
                f"{line.strip()[:80]!r}"
            ) from None
    if len(vertices) % 3:
        raise MeshError(
            f"{path}: {len(vertices)} vertices, not a whole number of triangles"
        )
    return _Checked(path, vertices, np.arange(len(vertices)))


@dc.dataclass
class ColladaMesh:
    vertices: np.ndarray
    triangles: np.ndarray
    # RGBA of the material covering the most triangles (None: no colour).
    rgba: tuple | None = None


def _Local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1]


def _Numbers(text, path, what, kind=float) -> np.ndarray:
    """The whitespace-separated numbers of ``text`` (finite), or a
    MeshError naming ``what``."""
    try:
        values = np.array([kind(v) for v in (text or "").split()], dtype=kind)
    except (ValueError, OverflowError):
        raise MeshError(
            f"{path}: {what}: {(text or '')[:40]!r} is not numbers"
        ) from None
    if kind is float and not np.all(np.isfinite(values)):
        raise MeshError(f"{path}: {what}: a value is not finite")
    return values


def _Int(element, name, default, path) -> int:
    value = element.get(name, default)
    try:
        return int(value)
    except ValueError:
        raise MeshError(
            f"{path}: <{element.tag} {name}={value!r}>: not an integer"
        ) from None


def _Sized(element, path, size) -> np.ndarray:
    values = _Numbers(element.text, path, f"<{element.tag}>")
    if values.size != size:
        raise MeshError(
            f"{path}: <{element.tag}> with {values.size} values, not {size}"
        )
    return values


def _AxisAngle(axis, degrees) -> np.ndarray:
    n = np.linalg.norm(axis)
    if n == 0:
        return np.eye(3)
    k = axis / n
    K = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    a = math.radians(degrees)
    return np.eye(3) + math.sin(a) * K + (1 - math.cos(a)) * K @ K


def _NodeTransform(node, path) -> np.ndarray:
    """The 4×4 transform of a <node>'s own transform elements, in order."""
    X = np.eye(4)
    for child in node:
        T = np.eye(4)
        if child.tag == "matrix":
            T = _Sized(child, path, 16).reshape(4, 4)
        elif child.tag == "translate":
            T[:3, 3] = _Sized(child, path, 3)
        elif child.tag == "rotate":
            r = _Sized(child, path, 4)
            T[:3, :3] = _AxisAngle(r[:3], r[3])
        elif child.tag == "scale":
            T = np.diag([*_Sized(child, path, 3), 1.0])
        X = X @ T
    return X


# COLLADA's up axis to z up (Y_UP is the format's default).
_TO_Z_UP = {
    "Z_UP": np.eye(3),
    "Y_UP": np.array([[1.0, 0, 0], [0, 0, -1], [0, 1, 0]]),
    "X_UP": np.array([[0.0, -1, 0], [0, 0, -1], [1, 0, 0]]),
}


class _Collada:
    """One COLLADA document, its elements by id (namespaces dropped)."""

    def __init__(self, path, data: bytes):
        self.path = path
        try:
            self.root = ET.fromstring(data)
        except (ET.ParseError, LookupError, ValueError) as e:
            # LookupError: an encoding the XML declaration names that is
            # none.
            raise MeshError(f"{path}: not well-formed XML: {e}") from None
        if _Local(self.root.tag) != "COLLADA":
            raise MeshError(f"{path}: the root element is not <COLLADA>")
        for element in self.root.iter():
            element.tag = _Local(element.tag)
        self.ids = {e.get("id"): e for e in self.root.iter() if e.get("id")}

    def Target(self, url, what):
        element = self.ids.get((url or "").lstrip("#"))
        if element is None:
            raise MeshError(f"{self.path}: {what} {url!r} is not in the file")
        return element

    def Sources(self, mesh) -> dict:
        """{id: (n, 3) points} of a <mesh>'s sources and <vertices>."""
        points = {}
        for source in mesh.findall("source"):
            array = source.find("float_array")
            accessor = source.find("technique_common/accessor")
            stride = (
                3
                if accessor is None
                else _Int(accessor, "stride", "3", self.path)
            )
            values = _Numbers(
                "" if array is None else array.text, self.path, "<float_array>"
            )
            if stride < 3 or values.size % stride:
                raise MeshError(
                    f"{self.path}: <source id={source.get('id')!r}>: "
                    f"{values.size} values in rows of {stride}"
                )
            points[source.get("id")] = values.reshape(-1, stride)[:, :3]
        for vertices in mesh.findall("vertices"):
            for i in vertices.findall("input"):
                key = i.get("source", "").lstrip("#")
                if i.get("semantic") == "POSITION":
                    if key not in points:
                        raise MeshError(
                            f"{self.path}: POSITION source {key!r} is missing"
                        )
                    points[vertices.get("id")] = points[key]
        return points

    def Primitive(self, primitive, points):
        """(points, triangles) of a <triangles>, <polylist> or <polygons>
        (each polygon a fan from its first corner)."""
        kind, path = primitive.tag, self.path
        inputs = primitive.findall("input")
        offsets = [_Int(i, "offset", "0", path) for i in inputs]
        stride = 1 + max(offsets, default=0)
        vertex = [
            (i, o)
            for i, o in zip(inputs, offsets, strict=True)
            if i.get("semantic") == "VERTEX"
        ]
        if not vertex:
            raise MeshError(f"{path}: <{kind}> without a VERTEX input")
        key = vertex[0][0].get("source", "").lstrip("#")
        if key not in points:
            raise MeshError(f"{path}: VERTEX source {key!r} is missing")
        texts = [p.text or "" for p in primitive.findall("p")]
        index = _Numbers(" ".join(texts), path, f"<{kind}>'s <p>", int)
        if index.size % stride:
            raise MeshError(f"{path}: <{kind}>'s <p> is not whole vertices")
        corners = index.reshape(-1, stride)[:, vertex[0][1]]
        if kind == "triangles":
            counts = np.full(len(corners) // 3, 3)
        elif kind == "polylist":
            counts = _Numbers(
                primitive.findtext("vcount"), path, "<vcount>", int
            )
        else:
            counts = np.array([len(t.split()) // stride for t in texts])
        if counts.sum() != len(corners) or np.any(counts < 3):
            raise MeshError(
                f"{path}: <{kind}>: its polygon sizes do not match its indices"
            )
        triangles, start = [], 0
        for n in counts:
            for j in range(1, n - 1):
                triangles.append(corners[[start, start + j, start + j + 1]])
            start += n
        return points[key], np.array(triangles).reshape(-1, 3)

    def Geometry(self, geometry, bound: dict):
        """[(points, triangles, material id)] of a <geometry>'s mesh."""
        mesh = geometry.find("mesh")
        if mesh is None:
            return []
        points = self.Sources(mesh)
        parts = []
        for primitive in mesh:
            if primitive.tag in ("triangles", "polylist", "polygons"):
                p, t = self.Primitive(primitive, points)
                symbol = primitive.get("material")
                parts.append((p, t, bound.get(symbol, symbol)))
            elif primitive.tag in ("trifans", "tristrips"):
                raise MeshError(
                    f"{self.path}: <{primitive.tag}> primitives are not read "
                    "(triangles, polylist and polygons are)"
                )
        return parts

    def Placed(self):
        """[(points in the document's frame, triangles, material id)] as its
        visual scene places its geometries (all of them, untransformed,
        when it has none)."""
        placed = []

        def Visit(node, X, depth):
            if depth > 64:
                raise MeshError(f"{self.path}: nodes nested over 64 deep")
            X = X @ _NodeTransform(node, self.path)
            for child in node:
                if child.tag == "instance_geometry":
                    bound = {
                        m.get("symbol"): m.get("target", "").lstrip("#")
                        for m in child.iter("instance_material")
                    }
                    geometry = self.Target(child.get("url"), "geometry")
                    for p, t, m in self.Geometry(geometry, bound):
                        placed.append((p @ X[:3, :3].T + X[:3, 3], t, m))
                elif child.tag == "instance_node":
                    target = self.Target(child.get("url"), "node")
                    Visit(target, X, depth + 1)
                elif child.tag == "node":
                    Visit(child, X, depth + 1)

        instance = self.root.find("scene/instance_visual_scene")
        scene = (
            self.Target(instance.get("url"), "visual scene")
            if instance is not None
            else self.root.find("library_visual_scenes/visual_scene")
        )
        if scene is None:
            for geometry in self.root.iter("geometry"):
                placed += self.Geometry(geometry, {})
        else:
            for node in scene.findall("node"):
                Visit(node, np.eye(4), 0)
        return placed

    def Colours(self) -> dict[str, tuple]:
        """{material id: RGBA} of the materials whose effect has a diffuse
        <color>."""
        colours = {}
        for material in self.root.iter("material"):
            url = material.find("instance_effect")
            effect = (
                None
                if url is None
                else self.ids.get((url.get("url") or "").lstrip("#"))
            )
            colour = None if effect is None else effect.find(".//diffuse/color")
            if colour is None:
                continue
            try:
                values = [float(v) for v in (colour.text or "").split()]
            except ValueError:
                continue
            if len(values) in (3, 4) and all(map(math.isfinite, values)):
                colours[material.get("id")] = tuple(
                    min(max(v, 0.0), 1.0) for v in (*values, 1.0)[:4]
                )
        return colours


def ReadCollada(path, *, max_bytes: int = MAX_MESH_BYTES) -> ColladaMesh:
    """The triangles of a COLLADA (.dae) file as its visual scene places
    them, in metres with z up, and the diffuse colour of the material that
    covers most of them; or a MeshError saying what is wrong."""
    document = _Collada(path, _ReadBytes(path, max_bytes))
    unit = document.root.find("asset/unit")
    try:
        scale = 1.0 if unit is None else float(unit.get("meter", "1"))
    except ValueError:
        raise MeshError(f"{path}: <unit meter=…> is not a number") from None
    if not (math.isfinite(scale) and scale > 0):
        raise MeshError(f"{path}: <unit meter={scale}> is not positive")
    up = (document.root.findtext("asset/up_axis") or "Y_UP").strip()
    if up not in _TO_Z_UP:
        raise MeshError(f"{path}: <up_axis> {up!r} is not X_UP, Y_UP or Z_UP")
    placed = document.Placed()
    if not placed:
        raise MeshError(f"{path}: no triangles")
    vertices, triangles, counts, offset = [], [], {}, 0
    for points, tris, material in placed:
        vertices.append(points)
        triangles.append(tris + offset)
        offset += len(points)
        counts[material] = counts.get(material, 0) + len(tris)
    vertices = scale * np.concatenate(vertices) @ _TO_Z_UP[up].T
    shared, tris = _Checked(path, vertices, np.concatenate(triangles))
    colours = document.Colours()
    known = {m: n for m, n in counts.items() if m in colours}
    rgba = colours[max(known, key=known.get)] if known else None
    return ColladaMesh(shared, tris, rgba)


def ObjText(vertices: np.ndarray, triangles: np.ndarray, *, comment="") -> str:
    """A Wavefront OBJ of the triangles (1-based faces), each with its
    face's normal (Drake's video renderer requires normals; a face's own
    normal draws the mesh flat-shaded, as the triangles are)."""
    vertices = np.asarray(vertices, dtype=float)
    triangles = np.asarray(triangles, dtype=np.int64)
    a, b, c = (vertices[triangles[:, i]] for i in range(3))
    normals = np.cross(b - a, c - a)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    # A degenerate triangle gets any unit normal (it covers no pixel).
    normals = np.where(length > 0, normals / np.where(length > 0, length, 1), 0)
    normals[length[:, 0] == 0] = [0.0, 0.0, 1.0]
    lines = [f"# {comment}"] if comment else []
    lines += [f"v {x:.9g} {y:.9g} {z:.9g}" for x, y, z in vertices]
    lines += [f"vn {x:.6g} {y:.6g} {z:.6g}" for x, y, z in normals]
    lines += [
        f"f {i + 1}//{n} {j + 1}//{n} {k + 1}//{n}"
        for n, (i, j, k) in enumerate(triangles.tolist(), start=1)
    ]
    return "\n".join(lines) + "\n"
