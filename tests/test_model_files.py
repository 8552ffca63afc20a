"""The files a model names (models/model_files.py): its meshes by role and
link in URDF and SDFormat, what Drake will not do with each format, the
files its includes bring in (a model folder through its model.config,
cycles once), URIs resolved or named when they do not, and a prefix the
file uses undeclared read as Drake reads it."""

import xml.etree.ElementTree as ET

import pytest
from pydrake.multibody.parsing import PackageMap

import incapability.models.model_files as mut
from incapability.models.meshes import MeshError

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
    with pytest.raises(MeshError, match="x.urdf: not well-formed XML"):
        mut.ParseModelXml("<robot", where="x.urdf")
    with pytest.raises(MeshError, match="root element is <mujoco>"):
        mut.ParseModelXml("<mujoco/>", where="x.xml")


def test_model_uris_resolve_or_name_the_missing_file(tmp_path):
    (tmp_path / "a.stl").write_bytes(b"")
    packages = _Packages(tmp_path)
    for uri in ("a.stl", f"file://{tmp_path}/a.stl", "package://p/a.stl"):
        assert mut.ResolveModelUri(uri, tmp_path, packages) == str(
            (tmp_path / "a.stl").resolve()
        )
    with pytest.raises(MeshError, match="b.stl: no file"):
        mut.ResolveModelUri("b.stl", tmp_path, packages)
    with pytest.raises(MeshError) as e:
        mut.ResolveModelUri("package://q/a.stl", tmp_path, packages)
    # Drake's words, and the description's fields that would fix it.
    assert "package://q/a.stl: does not resolve: " in str(e.value)
    assert "refers to unknown package 'q'; name its folder in the " in str(
        e.value
    )
    assert "packages ({q: FOLDER}) or its package.xml in package_xmls" in str(
        e.value
    )
    with pytest.raises(MeshError, match="only package://"):
        mut.ResolveModelUri("http://x/a.stl", tmp_path, packages)


def test_an_undeclared_prefix_is_read_as_drake_reads_it():
    # drake: without xmlns:drake, as URDFs written for Drake often have it.
    text = (
        '<robot name="r"><link name="a"><collision><geometry><mesh '
        'filename="a.stl"><drake:declare_convex/></mesh></geometry>'
        '</collision></link><other:tag other:x="1"/></robot>'
    )
    tree = mut.ParseModelXml(text, where="r.urdf")
    (found,) = mut.MeshReferences(tree)
    assert found.uri == "a.stl" and found.role == "collision"
    # Written back, the prefixes are the file's own.
    written = ET.tostring(tree.getroot(), encoding="unicode")
    assert "<drake:declare_convex />" in written and "<other:tag" in written


def _Packages(tmp_path):
    packages = PackageMap.MakeEmpty()
    packages.Add("p", str(tmp_path))
    return packages


def test_includes_are_followed_once_a_folder_through_its_model_config(
    tmp_path,
):
    # top.sdf includes arm/ (a model folder) and, twice, a.urdf by a
    # package URL; a.urdf is a URDF (no includes); arm/model.sdf includes
    # top.sdf back (a cycle).
    (tmp_path / "arm").mkdir()
    (tmp_path / "arm" / "model.config").write_text(
        "<model><name>arm</name><sdf version='1.9'>model.sdf</sdf></model>"
    )
    (tmp_path / "arm" / "model.sdf").write_text(
        f"<sdf version='1.9'><model name='arm'><include><uri>"
        f"{tmp_path}/top.sdf</uri></include></model></sdf>"
    )
    (tmp_path / "a.urdf").write_text('<robot name="a"><link name="l"/></robot>')
    (tmp_path / "top.sdf").write_text(
        "<sdf version='1.9'><model name='top'>"
        "<include><uri>arm</uri></include>"
        "<include><uri>package://p/a.urdf</uri></include>"
        "<include><uri>package://p/a.urdf</uri></include></model></sdf>"
    )
    files = mut.ModelFiles(tmp_path / "top.sdf", _Packages(tmp_path))
    assert [f.path.name for f in files] == ["top.sdf", "model.sdf", "a.urdf"]
    assert [p.name for _, p in files[0].includes] == [
        "model.sdf",
        "a.urdf",
        "a.urdf",
    ]
    # An include that does not resolve: named when strict, left out not.
    (tmp_path / "bad.sdf").write_text(
        "<sdf version='1.9'><model name='b'><include><uri>package://q/x.sdf"
        "</uri></include></model></sdf>"
    )
    with pytest.raises(MeshError) as e:
        mut.ModelFiles(tmp_path / "bad.sdf", _Packages(tmp_path))
    assert "bad.sdf: <include> package://q/x.sdf: does not resolve" in str(
        e.value
    )
    lenient = mut.ModelFiles(
        tmp_path / "bad.sdf", _Packages(tmp_path), strict=False
    )
    assert [(f.path.name, f.includes[0][1]) for f in lenient] == [
        ("bad.sdf", None)
    ]
    (tmp_path / "arm" / "model.config").write_text("<model/>")
    with pytest.raises(MeshError, match="model.config names no <sdf> file"):
        mut.ModelFiles(tmp_path / "top.sdf", _Packages(tmp_path))
