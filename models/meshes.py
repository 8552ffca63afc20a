"""The mesh files published robot descriptions carry, and the two formats
among them that Drake does not read.

Drake 1.51 reads a collision mesh only as .obj, .vtk or .gltf (any other
extension fails the parse: "MakeConvexHull only applies to …"); its Meshcat
draws .obj, .gltf and .dae, and its VTK renderer (the videos) .obj and
.gltf, each skipping the rest with a warning. Published URDFs (the ROS
descriptions of UR, Franka, PR2) carry STL collision meshes and COLLADA
(.dae) visuals, so such a robot does not load, or is drawn without its
links in videos. ``incapability robots convert`` writes OBJ copies of them
with the readers here (README, "Your own robot"); models/model_files.py
finds them in a model.

- ReadStl: binary or ASCII STL.
- ReadCollada: the triangles of a COLLADA file's visual scene (triangles,
  polylist and polygons; node matrices, translate, rotate, scale; unit
  and up axis), and the diffuse colour of the material that covers most of
  them.
- ObjText: a Wavefront OBJ with face normals.
Every reader bounds the file's size and names the file and what is wrong
in its error (MeshError).
"""

import dataclasses as dc
import math
import xml.etree.ElementTree as ET

import numpy as np

from incapability.models import InputError
from incapability.models.user_files import ReadUserBytes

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


def ReadBounded(path, *, max_bytes: int, kind: str = "mesh") -> bytes:
    """The bytes of ``path``, or a MeshError when it cannot be read or has
    more than ``max_bytes`` (a ``kind`` may have at most …)."""
    return ReadUserBytes(path, max_bytes=max_bytes, kind=kind, error=MeshError)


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
    data = ReadBounded(path, max_bytes=max_bytes)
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


def _Int(element, name, default, path, lo: int, hi: int) -> int:
    """An integer attribute within [lo, hi], or a MeshError naming it."""
    value = element.get(name, default)
    try:
        number = int(value)
    except ValueError:
        number = None
    if number is None or not lo <= number <= hi:
        raise MeshError(
            f"{path}: <{element.tag} {name}={value!r}>: not an integer in "
            f"[{lo}, {hi}]"
        )
    return number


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
        elif child.tag in ("lookat", "skew"):
            raise MeshError(
                f"{path}: a node's <{child.tag}> is not read (matrix, "
                "translate, rotate and scale are)"
            )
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

    def Positions(self, mesh, key: str) -> np.ndarray:
        """The (n, 3) points a VERTEX input names: a <vertices> (its
        POSITION source) or a <source> of ``mesh``. Only sources used as
        positions are read (texture coordinates have rows of 2)."""
        for vertices in mesh.findall("vertices"):
            if vertices.get("id") == key:
                position = [
                    i
                    for i in vertices.findall("input")
                    if i.get("semantic") == "POSITION"
                ]
                if not position:
                    raise MeshError(
                        f"{self.path}: <vertices id={key!r}> has no POSITION"
                    )
                key = position[0].get("source", "").lstrip("#")
                break
        for source in mesh.findall("source"):
            if source.get("id") == key:
                return self._Points(source)
        raise MeshError(f"{self.path}: position source {key!r} is missing")

    def _Points(self, source) -> np.ndarray:
        array = source.find("float_array")
        accessor = source.find("technique_common/accessor")
        stride = (
            3
            if accessor is None
            else _Int(accessor, "stride", "3", self.path, 3, 64)
        )
        values = _Numbers(
            "" if array is None else array.text, self.path, "<float_array>"
        )
        if values.size % stride:
            raise MeshError(
                f"{self.path}: <source id={source.get('id')!r}>: "
                f"{values.size} values in rows of {stride}"
            )
        return values.reshape(-1, stride)[:, :3]

    def Primitive(self, primitive, mesh):
        """(points, triangles) of a <triangles>, <polylist> or <polygons>
        (each polygon a fan from its first corner)."""
        kind, path = primitive.tag, self.path
        inputs = primitive.findall("input")
        offsets = [_Int(i, "offset", "0", path, 0, 63) for i in inputs]
        stride = 1 + max(offsets, default=0)
        vertex = [
            (i, o)
            for i, o in zip(inputs, offsets, strict=True)
            if i.get("semantic") == "VERTEX"
        ]
        if not vertex:
            raise MeshError(f"{path}: <{kind}> without a VERTEX input")
        points = self.Positions(
            mesh, vertex[0][0].get("source", "").lstrip("#")
        )
        texts = [p.text or "" for p in primitive.findall("p")]
        index = _Numbers(" ".join(texts), path, f"<{kind}>'s <p>", int)
        if index.size % stride:
            raise MeshError(f"{path}: <{kind}>'s <p> is not whole vertices")
        corners = index.reshape(-1, stride)[:, vertex[0][1]]
        if len(corners) and (corners.min() < 0 or corners.max() >= len(points)):
            raise MeshError(
                f"{path}: <{kind}> names vertex {int(corners.max())} of "
                f"{len(points)}"
            )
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
        return points, np.array(triangles).reshape(-1, 3)

    def Geometry(self, geometry, bound: dict):
        """[(points, triangles, material id)] of a <geometry>'s mesh."""
        mesh = geometry.find("mesh")
        if mesh is None:
            return []
        parts = []
        for primitive in mesh:
            if primitive.tag in ("triangles", "polylist", "polygons"):
                p, t = self.Primitive(primitive, mesh)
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
    document = _Collada(path, ReadBounded(path, max_bytes=max_bytes))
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
