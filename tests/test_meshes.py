"""The mesh readers of published descriptions (models/meshes.py): STL,
binary and ASCII, and COLLADA's placed triangles (up axis, unit, node
transforms, polylists and polygons, the dominant material's colour) give
the box they were written from; a malformed file is a MeshError naming
it and the fault (generated damage: tests/integration/test_fuzz.py); the
mesh references of URDF and SDFormat files are found by role and link."""

import numpy as np
import pytest
from robot_corpus import BoxCorners, ColladaBox, StlBox

import incapability.models.meshes as mut


def _SameVertices(vertices, expected):
    """The vertex sets are equal (in any order), to float32's precision."""
    key = np.lexsort(np.asarray(vertices).T)
    want = np.lexsort(np.asarray(expected).T)
    np.testing.assert_allclose(
        np.asarray(vertices)[key], np.asarray(expected)[want], atol=1e-6
    )


@pytest.mark.parametrize("ascii_text", [False, True])
def test_stl_gives_the_box_with_shared_vertices(tmp_path, ascii_text):
    path = tmp_path / "box.stl"
    path.write_bytes(StlBox([0.2, 0.4, 0.6], ascii_text=ascii_text))
    vertices, triangles = mut.ReadStl(path)
    # STL repeats each corner per facet (36 vertices); the OBJ shares 8.
    _SameVertices(vertices, BoxCorners([0.2, 0.4, 0.6]))
    assert triangles.shape == (12, 3)
    # Every triangle's corners are three distinct vertices of the box.
    assert all(len(set(t)) == 3 for t in triangles.tolist())


def test_a_binary_stl_whose_header_says_solid_is_read_as_binary(tmp_path):
    data = bytearray(StlBox([1, 1, 1]))
    data[:5] = b"solid"  # as many exporters write it
    (tmp_path / "b.stl").write_bytes(bytes(data))
    vertices, _ = mut.ReadStl(tmp_path / "b.stl")
    _SameVertices(vertices, BoxCorners([1, 1, 1]))


@pytest.mark.parametrize(
    "data, message",
    [
        (b"", "neither binary STL"),
        (b"solid x\nvertex 1 2\n", "line 2: expected 'vertex x y z'"),
        (b"solid x\nvertex 1 2 3\nvertex 1 2 3\n", "not a whole number"),
        (b"solid x\nendsolid x\n", "no triangles"),
        (b"solid x\nvertex nan 0 0\nvertex 0 0 0\nvertex 1 0 0\n", "finite"),
    ],
)
def test_a_malformed_stl_names_the_file_and_the_fault(tmp_path, data, message):
    path = tmp_path / "bad.stl"
    path.write_bytes(data)
    with pytest.raises(mut.MeshError) as e:
        mut.ReadStl(path)
    assert str(path) in str(e.value) and message in str(e.value)


def test_a_file_over_the_size_bound_is_refused_unread(tmp_path):
    path = tmp_path / "big.stl"
    path.write_bytes(StlBox([1, 1, 1]))
    with pytest.raises(mut.MeshError, match="at most 100"):
        mut.ReadStl(path, max_bytes=100)
    with pytest.raises(mut.MeshError, match="cannot be read"):
        mut.ReadStl(tmp_path / "missing.stl")


def test_collada_gives_the_box_in_metres_with_z_up(tmp_path):
    # Y up, centimetres, a node matrix, quads: the reader undoes them all.
    path = tmp_path / "box.dae"
    path.write_text(ColladaBox([0.1, 0.3, 0.5], (0.2, 0.4, 0.6, 1.0)))
    mesh = mut.ReadCollada(path)
    _SameVertices(mesh.vertices, BoxCorners([0.1, 0.3, 0.5]))
    assert mesh.triangles.shape == (12, 3)
    assert mesh.rgba == (0.2, 0.4, 0.6, 1.0)


def _Document(body: str, up="Z_UP", asset="") -> str:
    return f"""<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema">
<asset>{asset}<up_axis>{up}</up_axis></asset>{body}</COLLADA>"""


_SQUARE = """<library_geometries><geometry id="g"><mesh>
<source id="s"><float_array id="a" count="12">0 0 0 1 0 0 1 1 0 0 1 0
</float_array></source>
<vertices id="v"><input semantic="POSITION" source="#s"/></vertices>
{primitive}</mesh></geometry></library_geometries>"""


@pytest.mark.parametrize(
    "primitive",
    [
        '<polygons count="1"><input semantic="VERTEX" source="#v" '
        'offset="0"/><p>0 1 2 3</p></polygons>',
        '<triangles count="2"><input semantic="VERTEX" source="#v" '
        'offset="0"/><input semantic="NORMAL" source="#s" offset="1"/>'
        "<p>0 9 1 9 2 9 0 9 2 9 3 9</p></triangles>",
    ],
)
def test_collada_without_a_scene_reads_every_geometry(tmp_path, primitive):
    # No visual scene: the geometries as they are; a second input (the
    # normals' offset) interleaves the indices.
    path = tmp_path / "square.dae"
    path.write_text(_Document(_SQUARE.format(primitive=primitive)))
    mesh = mut.ReadCollada(path)
    _SameVertices(mesh.vertices, [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]])
    assert len(mesh.triangles) == 2 and mesh.rgba is None


def test_collada_node_transforms_compose_in_order(tmp_path):
    # translate then rotate (90° about z) then scale: p' = T R S p.
    scene = """<library_visual_scenes><visual_scene id="S"><node>
<translate>1 2 3</translate><rotate>0 0 1 90</rotate><scale>2 2 2</scale>
<instance_geometry url="#g"/></node></visual_scene></library_visual_scenes>
<scene><instance_visual_scene url="#S"/></scene>"""
    primitive = (
        '<triangles count="1"><input semantic="VERTEX" source="#v" '
        'offset="0"/><p>0 1 2</p></triangles>'
    )
    path = tmp_path / "t.dae"
    path.write_text(_Document(_SQUARE.format(primitive=primitive) + scene))
    mesh = mut.ReadCollada(path)
    # (1,0,0) -> scale (2,0,0) -> rotate (0,2,0) -> translate (1,4,3).
    _SameVertices(mesh.vertices, [[1, 2, 3], [1, 4, 3], [-1, 4, 3]])


@pytest.mark.parametrize(
    "document, message",
    [
        ("<COLLADA", "not well-formed XML"),
        ("<mesh/>", "not <COLLADA>"),
        (_Document("", up="W_UP"), "'W_UP' is not X_UP, Y_UP or Z_UP"),
        (_Document("", asset='<unit meter="-1"/>'), "is not positive"),
        (_Document(""), "no triangles"),
        (
            _Document(
                _SQUARE.format(
                    primitive='<tristrips count="1"><input semantic="VERTEX" '
                    'source="#v" offset="0"/><p>0 1 2 3</p></tristrips>'
                )
            ),
            "<tristrips> primitives are not read",
        ),
        (
            _Document(
                _SQUARE.format(
                    primitive='<triangles count="1"><input semantic="VERTEX" '
                    'source="#v" offset="0"/><p>0 1 7</p></triangles>'
                )
            ),
            "names a vertex that is not there",
        ),
        (
            _Document(
                _SQUARE.format(
                    primitive='<polylist count="1"><input semantic="VERTEX" '
                    'source="#v" offset="0"/><vcount>5</vcount><p>0 1 2 3</p>'
                    "</polylist>"
                )
            ),
            "polygon sizes do not match",
        ),
        (
            _Document(
                "<library_visual_scenes><visual_scene id='S'><node>"
                "<instance_geometry url='#nowhere'/></node></visual_scene>"
                "</library_visual_scenes>"
            ),
            "geometry '#nowhere' is not in the file",
        ),
    ],
)
def test_a_malformed_collada_names_the_file_and_the_fault(
    tmp_path, document, message
):
    path = tmp_path / "bad.dae"
    path.write_text(document)
    with pytest.raises(mut.MeshError) as e:
        mut.ReadCollada(path)
    assert str(path) in str(e.value) and message in str(e.value)


_URDF = """<robot name="r"><link name="a">
<visual><geometry><mesh filename="package://p/a.dae"/></geometry></visual>
<collision><geometry><mesh filename="meshes/a.STL" scale="1 1 1"/></geometry>
</collision><collision><geometry><box size="1 1 1"/></geometry></collision>
</link><link name="b"><visual><geometry><mesh filename="b.obj"/></geometry>
</visual></link></robot>"""

_SDF = """<sdf version="1.9"><model name="m"><link name="a"><collision
name="c"><geometry><mesh><uri>a.stl</uri></mesh></geometry></collision>
</link><model name="inner"><link name="b"><visual name="v"><geometry><mesh>
<uri> b.gltf </uri></mesh></geometry></visual></link></model></model></sdf>"""


def test_mesh_references_by_role_and_link():
    found = mut.MeshReferences(mut.ParseModelXml(_URDF, where="r.urdf"))
    assert [(r.role, r.link, r.uri, r.extension) for r in found] == [
        ("visual", "a", "package://p/a.dae", ".dae"),
        ("collision", "a", "meshes/a.STL", ".stl"),
        ("visual", "b", "b.obj", ".obj"),
    ]
    problems = [r.Problem() for r in found]
    assert "missing from videos (Meshcat draws it)" in problems[0]
    assert "so the model does not load" in problems[1]
    assert problems[2] is None
    # SDFormat: links scoped by their nested models.
    found = mut.MeshReferences(mut.ParseModelXml(_SDF, where="m.sdf"))
    assert [(r.role, r.link, r.uri) for r in found] == [
        ("collision", "m::a", "a.stl"),
        ("visual", "m::inner::b", "b.gltf"),
    ]
    found[0].SetUri("meshes/a.obj")
    assert found[0].element.text == "meshes/a.obj"


def test_a_model_file_that_is_not_a_model_is_named():
    with pytest.raises(mut.MeshError, match="x.urdf: not well-formed XML"):
        mut.ParseModelXml("<robot", where="x.urdf")
    with pytest.raises(mut.MeshError, match="root element is <mujoco>"):
        mut.ParseModelXml("<mujoco/>", where="x.xml")


def test_model_uris_resolve_or_name_the_missing_file(tmp_path):
    from pydrake.multibody.parsing import PackageMap

    (tmp_path / "a.stl").write_bytes(b"")
    packages = PackageMap.MakeEmpty()
    packages.Add("p", str(tmp_path))
    for uri in ("a.stl", f"file://{tmp_path}/a.stl", "package://p/a.stl"):
        assert mut.ResolveModelUri(uri, tmp_path, packages) == str(
            (tmp_path / "a.stl").resolve()
        )
    with pytest.raises(mut.MeshError, match="b.stl: no file"):
        mut.ResolveModelUri("b.stl", tmp_path, packages)
    with pytest.raises(mut.MeshError) as e:
        mut.ResolveModelUri("package://q/a.stl", tmp_path, packages)
    # Drake's words, and the description's fields that would fix it.
    assert "package://q/a.stl: does not resolve: " in str(e.value)
    assert "refers to unknown package 'q'; name its folder in the " in str(
        e.value
    )
    assert "packages ({q: FOLDER}) or its package.xml in package_xmls" in str(
        e.value
    )
    with pytest.raises(mut.MeshError, match="only package://"):
        mut.ResolveModelUri("http://x/a.stl", tmp_path, packages)


def test_obj_text_is_one_based_with_face_normals():
    text = mut.ObjText(np.eye(3), np.array([[0, 1, 2]]), comment="c")
    n = 1 / np.sqrt(3)
    assert text.splitlines() == [
        "# c",
        "v 1 0 0",
        "v 0 1 0",
        "v 0 0 1",
        f"vn {n:.6g} {n:.6g} {n:.6g}",
        "f 1//1 2//1 3//1",
    ]
