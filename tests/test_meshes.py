"""The mesh readers of published descriptions (models/meshes.py): STL,
binary and ASCII, and COLLADA's placed triangles (up axis, unit, node
transforms, polylists and polygons, the dominant material's colour) give
the box they were written from; a malformed file is a MeshError naming
it and the fault (generated damage: tests/integration/test_fuzz.py)."""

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


_TRIANGLE = """<library_geometries><geometry id="g"><mesh>
<source id="s"><float_array id="a" count="9">1 2 3 4 2 3 1 5 3</float_array>
</source>
<source id="uv"><float_array id="t" count="6">0 0 1 0 0 1</float_array>
<technique_common><accessor source="#t" count="3" stride="2"/>
</technique_common></source>
<vertices id="v"><input semantic="POSITION" source="#s"/></vertices>
<triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/>
<input semantic="TEXCOORD" source="#uv" offset="1"/><p>0 0 1 1 2 2</p>
</triangles></mesh></geometry></library_geometries>"""


@pytest.mark.parametrize(
    "up, expected",
    [
        # Z_UP as is; Y_UP (right +x, up +y, in +z) and X_UP (right −y, up
        # +x, in +z) turned to right +x, up +z, in −y (the spec's axes).
        ("Z_UP", [[1, 2, 3], [4, 2, 3], [1, 5, 3]]),
        ("Y_UP", [[1, -3, 2], [4, -3, 2], [1, -3, 5]]),
        ("X_UP", [[-2, -3, 1], [-2, -3, 4], [-5, -3, 1]]),
    ],
)
def test_collada_up_axes_and_texture_coordinates(tmp_path, up, expected):
    # An off-centre triangle (a centred box is the same under ±90°); its
    # texture coordinates (rows of 2, interleaved) are not positions.
    path = tmp_path / "t.dae"
    path.write_text(_Document(_TRIANGLE, up=up))
    _SameVertices(mut.ReadCollada(path).vertices, expected)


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
            "<triangles> names vertex 7 of 4",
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
        (
            _Document(_TRIANGLE.replace('offset="1"', 'offset="-1"')),
            "offset='-1'>: not an integer in [0, 63]",
        ),
        (
            _Document(_TRIANGLE.replace('offset="1"', f'offset="{10**20}"')),
            "not an integer in [0, 63]",
        ),
        (
            _Document(
                _TRIANGLE.replace(
                    '<float_array id="a" count="9">',
                    f'<technique_common><accessor stride="{10**20}"/>'
                    '</technique_common><float_array id="a" count="9">',
                )
            ),
            f"stride='{10**20}'>: not an integer in [3, 64]",
        ),
        (
            # Index 5 of a 3-vertex geometry (a second geometry follows).
            _Document(
                _TRIANGLE.replace(
                    "<p>0 0 1 1 2 2</p>", "<p>0 0 1 1 5 2</p>"
                ).replace("</library_geometries>", "")
                + _SQUARE.format(primitive="")
                .replace("<library_geometries>", "")
                .replace('id="g"', 'id="g2"')
            ),
            "<triangles> names vertex 5 of 3",
        ),
        (
            _Document(
                _TRIANGLE + "<library_visual_scenes><visual_scene id='S'><node>"
                "<lookat>0 0 1 0 0 0 0 1 0</lookat>"
                "<instance_geometry url='#g'/></node></visual_scene>"
                "</library_visual_scenes><scene>"
                "<instance_visual_scene url='#S'/></scene>"
            ),
            "a node's <lookat> is not read",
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
