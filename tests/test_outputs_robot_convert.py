"""``robots convert``'s copy of a description (diagrams/outputs/
robot_convert.py): STL collisions and COLLADA visuals become OBJ files with
the geometry they had, a COLLADA visual keeps its colour, the copy's
other relative references are absolute, a mesh it cannot read leaves no
description behind, and it never writes over the original."""

from pathlib import Path

import numpy as np
import pytest
from pydrake.geometry import Mesh, Role
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder
from robot_corpus import (
    CORPUS,
    MESH_RGBA,
    MESHED_LINKS,
    BoxCorners,
    PublishedMeshes,
)

import incapability.diagrams.outputs.robot_convert as mut
from incapability.models.meshes import MeshError, ReadStl
from incapability.models.model_files import MeshReferences, ParseModelXml
from incapability.models.robot import LoadRobotConfig, RobotConfigError
from incapability.systems.robot_model import AddRobot


def _References(path):
    return MeshReferences(ParseModelXml(path.read_text(), where=str(path)))


def _CollisionShapes(robot_yaml) -> list:
    """The robot's collision shapes as Drake loads them."""
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    AddRobot(plant, LoadRobotConfig(str(robot_yaml)))
    plant.Finalize()
    inspector = scene_graph.model_inspector()
    return [
        inspector.GetShape(g)
        for g in inspector.GetAllGeometryIds(Role.kProximity)
    ]


def test_the_copy_has_obj_meshes_of_the_same_boxes(tmp_path):
    robot = PublishedMeshes(tmp_path / "published")
    done = mut.ConvertRobot(str(robot), out=str(tmp_path / "out"))
    assert done.robot == (tmp_path / "out" / "published.yaml").resolve()
    assert done.model == (tmp_path / "out" / "published.urdf").resolve()
    # Every mesh of the copy is an OBJ under out/meshes, named relatively.
    references = _References(done.model)
    assert references and all(
        r.uri.startswith("meshes/") and r.extension == ".obj"
        for r in references
    )
    assert {link for _, link, _, _ in done.meshes} == set(MESHED_LINKS)
    # The torso column's collision box, corner for corner.
    (column,) = [
        obj
        for role, link, _, obj in done.meshes
        if role == "collision" and "torso_column" in obj.name
    ]
    vertices = np.array(
        [
            [float(v) for v in line.split()[1:]]
            for line in column.read_text().splitlines()
            if line.startswith("v ")
        ]
    )
    corners = BoxCorners([0.26, 0.30, 0.76])
    assert len(vertices) == 8
    assert max(np.min(np.abs(corners - v).sum(1)) for v in vertices) < 1e-6
    # The COLLADA visuals' colour is the copy's material.
    text = done.model.read_text()
    rgba = " ".join(f"{c:.4g}" for c in MESH_RGBA)
    assert text.count(f'<color rgba="{rgba}" />') == sum(
        r.role == "visual" for r in references
    )
    # The copy loads: its collisions are the OBJ files (Drake's queries
    # use a Mesh's convex hull).
    assert LoadRobotConfig(str(done.robot)).model == str(done.model)
    meshes = [
        str(s.source().path())
        for s in _CollisionShapes(done.robot)
        if isinstance(s, Mesh)
    ]
    assert len(meshes) == sum(r.role == "collision" for r in references)
    assert all(m.startswith(str(tmp_path / "out" / "meshes")) for m in meshes)


def test_a_mesh_it_cannot_read_leaves_no_description(tmp_path):
    robot = PublishedMeshes(tmp_path / "published")
    broken = sorted((tmp_path / "published" / "meshes").glob("*.stl"))[-1]
    broken.write_bytes(b"solid broken\nvertex 1 2\n")
    with pytest.raises(MeshError) as e:
        mut.ConvertRobot(str(robot), out=str(tmp_path / "out"))
    assert str(broken) in str(e.value) and "line 2" in str(e.value)
    assert not (tmp_path / "out" / "published.yaml").exists()
    assert not (tmp_path / "out" / "published.urdf").exists()


def test_it_never_writes_over_the_original(tmp_path):
    robot = PublishedMeshes(tmp_path / "published")
    before = robot.read_text()
    with pytest.raises(MeshError, match="would replace the original"):
        mut.ConvertRobot(str(robot), out=str(tmp_path / "published"))
    assert robot.read_text() == before


def test_relative_references_become_absolute(tmp_path):
    # meshed_pr2's OBJ meshes need no conversion, but the copy lives in
    # another folder: its relative <uri>s name the originals absolutely,
    # and it loads the same 21 collision meshes.
    done = mut.ConvertRobot(
        str(CORPUS / "meshed_pr2.yaml"), out=str(tmp_path / "out")
    )
    assert done.meshes == []
    references = _References(done.model)
    assert len(done.absolute) == len(references) == 21
    for r in references:
        assert r.uri == str((CORPUS / "meshed_pr2" / r.uri.split("/")[-1]))
    assert len(_CollisionShapes(done.robot)) == 21


def test_an_stl_used_twice_is_converted_once(tmp_path):
    robot = PublishedMeshes(tmp_path / "published")
    urdf = tmp_path / "published" / "published.urdf"
    stls = sorted((tmp_path / "published" / "meshes").glob("*.stl"))
    # Two links' collisions name the same file.
    text = urdf.read_text().replace(stls[1].name, stls[0].name)
    urdf.write_text(text)
    done = mut.ConvertRobot(str(robot), out=str(tmp_path / "out"))
    objs = [obj for role, _, uri, obj in done.meshes if uri.endswith(".stl")]
    assert len(objs) == len(stls) and len(set(objs)) == len(stls) - 1
    vertices, _ = ReadStl(stls[0])
    assert len(vertices) == 8


def test_a_builtin_robot_is_copied_by_name(tmp_path):
    done = mut.ConvertRobot("pr2_like", out=str(tmp_path / "out"))
    assert done.robot == (tmp_path / "out" / "pr2_like.yaml").resolve()
    assert LoadRobotConfig(str(done.robot)).name == "pr2_like"
    assert _CollisionShapes(done.robot) and done.meshes == []


def test_a_missing_mesh_names_its_link(tmp_path):
    robot = PublishedMeshes(tmp_path / "published")
    missing = sorted((tmp_path / "published" / "meshes").glob("*.dae"))[0]
    missing.unlink()
    with pytest.raises(MeshError) as e:
        mut.ConvertRobot(str(robot), out=str(tmp_path / "out"))
    assert "visual mesh of link 'r_forearm_roll_link'" in str(e.value)
    assert f"no file {missing}" in str(e.value)


def _Wrapped(tmp_path) -> Path:
    """The corpus's wrapper SDFormat (wrapped_mimic_fingers) around the
    published-style URDF, which it includes by its absolute path."""
    PublishedMeshes(tmp_path)
    wrapper = (CORPUS / "wrapped_mimic_fingers.sdf").read_text()
    wrapper = wrapper.replace(
        "package://robot_corpus/mimic_fingers.urdf",
        str(tmp_path / "published.urdf"),
    )
    (tmp_path / "wrapper.sdf").write_text(wrapper)
    text = (CORPUS / "wrapped_mimic_fingers.yaml").read_text()
    text = text.replace(
        "model: wrapped_mimic_fingers.sdf", "model: wrapper.sdf"
    )
    text = text.replace("packages: {robot_corpus: .}", "")
    text = text.replace(
        "[../../models/package.xml]",
        f"[{CORPUS.parents[1]}/models/package.xml]",
    )
    robot = tmp_path / "wrapped.yaml"
    robot.write_text(text)
    return robot


def test_the_files_a_wrapper_includes_are_converted_too(tmp_path):
    robot = _Wrapped(tmp_path / "wrapped")
    # Unconverted, the load names the included file's mesh.
    with pytest.raises(RobotConfigError) as e:
        _CollisionShapes(robot)
    assert "of link 'torso_lift_link' in published.urdf" in str(e.value)
    done = mut.ConvertRobot(str(robot), out=str(tmp_path / "out"))
    assert [p.name for p in done.models] == ["wrapper.sdf", "published.urdf"]
    assert f"<uri>{done.models[1]}</uri>" in done.model.read_text()
    assert {link for _, link, _, _ in done.meshes} == set(MESHED_LINKS)
    shapes = _CollisionShapes(done.robot)
    assert sum(isinstance(s, Mesh) for s in shapes) == 5


def test_a_package_include_is_followed_and_copied(tmp_path):
    # The corpus wrapper includes package://robot_corpus/mimic_fingers.urdf.
    robot = CORPUS / "wrapped_mimic_fingers.yaml"
    done = mut.ConvertRobot(str(robot), out=str(tmp_path / "out"))
    assert [p.name for p in done.models] == [
        "wrapped_mimic_fingers.sdf",
        "mimic_fingers.urdf",
    ]
    assert len(_CollisionShapes(done.robot)) == len(_CollisionShapes(robot))


def test_an_obj_it_writes_never_replaces_a_file_the_model_names(tmp_path):
    # The torso column's collision is an OBJ the user keeps in
    # out/meshes/, and its COLLADA visual, meshes/torso_column.dae, would
    # be converted to the same name there.
    robot = PublishedMeshes(tmp_path / "published")
    urdf = tmp_path / "published" / "published.urdf"
    kept = tmp_path / "out" / "meshes" / "meshes_torso_column.obj"
    kept.parent.mkdir(parents=True)
    kept.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    meshes = tmp_path / "published" / "meshes"
    (meshes / "torso_lift_link_torso_column.dae").rename(
        meshes / "torso_column.dae"
    )
    text = urdf.read_text()
    text = text.replace("meshes/torso_lift_link_torso_column.stl", str(kept))
    text = text.replace(
        "meshes/torso_lift_link_torso_column.dae", "meshes/torso_column.dae"
    )
    urdf.write_text(text)
    with pytest.raises(MeshError, match="would replace a file the model"):
        mut.ConvertRobot(str(robot), out=str(tmp_path / "out"))
    assert kept.read_text().startswith("v 0 0 0")
