"""ObjectPoint: the point fixed to a body, from the plant's ports."""

import numpy as np
import pytest
from object_point_inputs import ObjectPointAt
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import SpatialInertia
from pydrake.systems.framework import DiagramBuilder

import incapability.systems.object_point as mut


def _FreeBody():
    plant = MultibodyPlant(0.0)
    body = plant.AddRigidBody(
        "box", SpatialInertia.SolidBoxWithMass(1.0, 0.1, 0.2, 0.3)
    )
    plant.Finalize()
    return plant, body


def test_the_point_moves_with_the_body_by_hand_and_by_differences():
    plant, body = _FreeBody()
    # At the default pose (identity) the point is at p_WO0 = p_BO.
    p_WO0 = np.array([0.1, -0.2, 0.3])
    X_WB = RigidTransform(RollPitchYaw(0.3, -0.5, 1.1), [1.0, 2.0, -0.5])
    q = np.r_[X_WB.rotation().ToQuaternion().wxyz(), X_WB.translation()]
    w, v_Bo = np.array([0.4, -1.2, 0.7]), np.array([0.5, 0.1, -0.3])
    p_WO, v_WO = ObjectPointAt(plant, body, p_WO0, np.r_[q, w, v_Bo])
    dut = mut.ObjectPoint(plant=plant, body=body, p_WO0=p_WO0)
    np.testing.assert_allclose(dut.p_BO(), p_WO0, atol=1e-15)
    # By hand: p_WO = p_WBo + R_WB p_BO, v_WO = v_WBo + ω × (R_WB p_BO).
    r = X_WB.rotation().matrix() @ p_WO0
    np.testing.assert_allclose(p_WO, X_WB.translation() + r, atol=1e-12)
    np.testing.assert_allclose(v_WO, v_Bo + np.cross(w, r), atol=1e-12)
    # By central differences of the point along the motion.
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    qdot = plant.MapVelocityToQDot(context, np.r_[w, v_Bo])
    h = 1e-6
    p = [
        ObjectPointAt(plant, body, p_WO0, np.r_[q + s * h * qdot, w, v_Bo])[0]
        for s in (1, -1)
    ]
    np.testing.assert_allclose((p[0] - p[1]) / (2 * h), v_WO, atol=1e-6)


def test_ports_connect_to_a_plant_in_a_diagram():
    builder = DiagramBuilder()
    plant = builder.AddSystem(MultibodyPlant(0.0))
    body = plant.AddRigidBody(
        "box", SpatialInertia.SolidBoxWithMass(1.0, 0.1, 0.2, 0.3)
    )
    plant.Finalize()
    dut = builder.AddSystem(
        mut.ObjectPoint(plant=plant, body=body, p_WO0=[0.0, 0.0, 0.1])
    )
    builder.Connect(
        plant.get_body_poses_output_port(), dut.get_body_poses_input_port()
    )
    builder.Connect(
        plant.get_body_spatial_velocities_output_port(),
        dut.get_body_spatial_velocities_input_port(),
    )
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant.SetFreeBodyPose(
        plant.GetMyMutableContextFromRoot(context),
        body,
        RigidTransform([1.0, 0.0, 0.0]),
    )
    point = dut.get_point_output_port().Eval(dut.GetMyContextFromRoot(context))
    assert point == pytest.approx([1.0, 0.0, 0.1])


def test_cross_gives_numpys_floats():
    rng = np.random.default_rng(0)
    for scale in (1e-12, 1.0, 1e9):
        for _ in range(200):
            a, b = scale * rng.normal(size=(2, 3))
            np.testing.assert_array_equal(mut.Cross(a, b), np.cross(a, b))
