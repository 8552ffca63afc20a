"""Inverse kinematics of the tool frame (systems/kinematics.py) on the lift
task's planning scene, checked by forward kinematics and by SceneGraph's
signed distances."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.math import RollPitchYaw

import incapability.systems.kinematics as mut
from incapability.diagrams.scene import (
    MakePlanningScene,
    SolveTaskConfigurations,
)
from incapability.models.scenario import LoadScenario


@pytest.fixture(scope="module")
def lift():
    """(planning scene, context, the IK problem of x_f as the task sets it
    up: base fixed, gripper open, nominal q_s)."""
    scenario = LoadScenario("lift")
    scene = MakePlanningScene(scenario)
    q_s = SolveTaskConfigurations(scene, scenario).q_s
    problem = mut.IkProblem(
        p_WT=np.asarray(scenario.x_f),
        q_nominal=scene.robot.SetGripper(q_s, scenario.gripper_open),
        R_WT=RollPitchYaw(scenario.rpy_f).ToRotationMatrix(),
        free=scene.robot.FreeMask(base=False),
    )
    return scene, scene.diagram.CreateDefaultContext(), problem


def _ToolPose(scene, context, q):
    plant = scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q)
    return scene.robot.ee_frame.CalcPoseInWorld(plant_context)


def _MinDistance(scene, context, q) -> float:
    """The smallest signed distance of the unfiltered pairs within 5 cm."""
    plant = scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q)
    query = plant.get_geometry_query_input_port().Eval(plant_context)
    pairs = query.ComputeSignedDistancePairwiseClosestPoints(0.05)
    return min((p.distance for p in pairs), default=np.inf)


def test_the_solution_meets_every_constraint(lift):
    scene, context, problem = lift
    result = mut.SolveIk(scene, context, problem)
    assert result.success, result.status
    assert result.status == "success"
    X_WT = _ToolPose(scene, context, result.q)
    # The position box is ±tol per axis.
    assert np.all(
        np.abs(X_WT.translation() - problem.p_WT)
        <= problem.position_tolerance + 1e-9
    )
    angle = (problem.R_WT.inverse() @ X_WT.rotation()).ToAngleAxis().angle()
    assert angle <= problem.orientation_tolerance + 1e-6
    fixed = ~problem.free
    np.testing.assert_allclose(
        result.q[fixed], problem.q_nominal[fixed], atol=1e-9
    )
    plant = scene.plant
    assert np.all(result.q >= plant.GetPositionLowerLimits() - 1e-9)
    assert np.all(result.q <= plant.GetPositionUpperLimits() + 1e-9)
    assert _MinDistance(scene, context, result.q) >= problem.min_distance - 1e-5
    # The arm moved: q_nominal itself does not put the tool at x_f.
    start = _ToolPose(scene, context, problem.q_nominal).translation()
    assert np.linalg.norm(start - problem.p_WT) > 0.05


def test_more_seeds_find_no_farther_solution(lift):
    scene, context, problem = lift
    one = mut.SolveIk(scene, context, problem)
    best = mut.SolveIkFromSeeds(scene, context, problem, num_seeds=3)
    assert best.success
    q0 = problem.q_nominal
    assert np.linalg.norm(best.q - q0) <= np.linalg.norm(one.q - q0) + 1e-9


def test_a_target_out_of_reach_fails_and_says_why(lift):
    scene, context, problem = lift
    far = dc.replace(problem, p_WT=problem.p_WT + [5.0, 0.0, 0.0])
    result = mut.SolveIk(scene, context, far)
    assert not result.success
    assert "tool frame at target" in result.status
    why = mut.WhyUnreachable(scene, context, far, num_seeds=2)
    assert why == "out of reach in that orientation, even ignoring collisions"
    without_collisions = dc.replace(far, min_distance=None)
    assert (
        mut.WhyUnreachable(scene, context, without_collisions)
        == "out of reach in that orientation"
    )


def test_a_target_reachable_without_collision_is_not_blamed_on_one(lift):
    # WhyUnreachable's verdict comes from the IK without collisions: when
    # that configuration clears every pair (here lift's x_f, which the
    # collision-avoiding IK also solves), no pair is to blame, and the
    # message says the IK did not converge instead of "only in collision".
    scene, context, problem = lift
    assert mut.SolveIk(scene, context, problem).success
    why = mut.WhyUnreachable(scene, context, problem, num_seeds=1)
    assert why.startswith("reachable without collision"), why
    assert f"at its {mut.IK_MAX_ITERATIONS}-iteration limit" in why
    assert "only in collision" not in why


def test_points_in_body_is_the_inverse_pose_applied_per_sample():
    from pydrake.math import RigidTransform, RollPitchYaw

    from incapability.systems.kinematics import PointsInBody, PoseVector

    rng = np.random.default_rng(0)
    poses, points, expected = [], [], []
    for _ in range(5):
        X_WB = RigidTransform(
            RollPitchYaw(rng.uniform(-3, 3, 3)), rng.uniform(-1, 1, 3)
        )
        p_W = rng.uniform(-1, 1, 3)
        poses.append(PoseVector(X_WB))
        points.append(p_W)
        expected.append(X_WB.inverse() @ p_W)
    np.testing.assert_allclose(
        PointsInBody(points, poses), expected, atol=1e-12
    )
    # A logged quaternion that lost its unit length (rounding) still
    # means a rotation.
    scaled = np.array(poses)
    scaled[:, :4] *= 1.001
    np.testing.assert_allclose(
        PointsInBody(points, scaled), expected, atol=1e-12
    )
    with pytest.raises(ValueError, match="2 points for 5 poses"):
        PointsInBody(points[:2], poses)
