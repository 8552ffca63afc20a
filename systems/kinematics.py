"""Inverse kinematics of the tool frame on a planning scene.

Pure functions used by the task setup (q at x_f), by the attempt optimizer
(ξ_0 candidates and q_d, paper Eq. 2) and by the reaction diagram.
"""

import dataclasses as dc

import numpy as np
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RotationMatrix
from pydrake.multibody.inverse_kinematics import InverseKinematics
from pydrake.solvers import SnoptSolver, Solve, SolverOptions

from incapability.systems.robot_model import CollidingPairs
from incapability.systems.statics import CalcStaticStrength

# SNOPT's major iteration limit for one IK solve.
IK_MAX_ITERATIONS = 100


@dc.dataclass
class IkProblem:
    """Find q nearest to q_nominal with the tool frame at p_WT (and R_WT)."""

    # Target position of the tool frame in the world, m.
    p_WT: np.ndarray
    # Nominal configuration (the cost is ||q - q_nominal||², or with
    # ``weights`` Σ w_i (q_i - q_nominal_i)²), plant order.
    q_nominal: np.ndarray
    # Initial guess; defaults to q_nominal.
    q_seed: np.ndarray | None = None
    # Target orientation of the tool frame; None leaves it free.
    R_WT: RotationMatrix | None = None
    # Which positions may move (the others stay at q_nominal).
    free: np.ndarray | None = None
    # Tool position tolerance, m.
    position_tolerance: float = 1e-4
    # Tool orientation tolerance, rad.
    orientation_tolerance: float = 0.02
    # Minimum signed distance between unfiltered geometry pairs, m;
    # None disables the collision constraint.
    min_distance: float | None = 0.002
    # The cost's weight per position (plant order, > 0); None: all 1.
    weights: np.ndarray | None = None


@dc.dataclass
class IkResult:
    success: bool
    q: np.ndarray
    # Solver's status, or the reason of failure.
    status: str


def SolveIk(planning_scene, context, problem: IkProblem) -> IkResult:
    """Solves ``problem`` on ``planning_scene`` (see MakePlanningScene).

    Args:
        planning_scene: the robot and scene with the task object welded.
        context: a context of ``planning_scene.diagram``; it is used as
            scratch space for the constraints.
    """
    plant = planning_scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    ik = InverseKinematics(plant, plant_context, with_joint_limits=True)
    q = ik.q()
    prog = ik.get_mutable_prog()
    p_WT = np.asarray(problem.p_WT, dtype=float)
    tol = problem.position_tolerance
    tool = planning_scene.robot.ee_frame
    ik.AddPositionConstraint(
        tool, np.zeros(3), plant.world_frame(), p_WT - tol, p_WT + tol
    ).evaluator().set_description("tool frame at target")
    if problem.R_WT is not None:
        ik.AddOrientationConstraint(
            tool,
            RotationMatrix(),
            plant.world_frame(),
            problem.R_WT,
            problem.orientation_tolerance,
        ).evaluator().set_description("tool frame orientation")
    if problem.min_distance is not None:
        ik.AddMinimumDistanceLowerBoundConstraint(
            problem.min_distance, 0.05
        ).evaluator().set_description("collision-free")
    # Mimic joints where their drivers put them: InverseKinematics keeps
    # the plant's coupler constraints, which a measured configuration (SAP
    # couples them compliantly) violates by a little.
    robot = planning_scene.robot
    q_nominal = robot.FollowMimics(np.asarray(problem.q_nominal, dtype=float))
    if problem.free is not None:
        fixed = ~np.asarray(problem.free, dtype=bool)
        prog.AddBoundingBoxConstraint(
            q_nominal[fixed], q_nominal[fixed], q[fixed]
        ).evaluator().set_description("fixed joints")
    weights = (
        np.ones(len(q))
        if problem.weights is None
        else np.asarray(problem.weights, dtype=float)
    )
    prog.AddQuadraticErrorCost(
        np.diag(weights), q_nominal, q
    ).evaluator().set_description("distance to nominal")
    seed = q_nominal if problem.q_seed is None else problem.q_seed
    seed = robot.FollowMimics(seed)
    lower = plant.GetPositionLowerLimits()
    upper = plant.GetPositionUpperLimits()
    prog.SetInitialGuess(q, np.clip(seed, lower, upper))
    solver = SnoptSolver()
    if solver.available():
        # A solvable IK converges in a few dozen major iterations; an
        # infeasible one otherwise runs to SNOPT's default limit (2.3 s on
        # a mesh-collision robot, the whole plan's time).
        options = SolverOptions()
        options.SetOption(
            solver.solver_id(), "Major iterations limit", IK_MAX_ITERATIONS
        )
        result = solver.Solve(prog, None, options)
    else:
        result = Solve(prog)
    if not result.is_success():
        names = result.GetInfeasibleConstraintNames(prog)
        return IkResult(
            False,
            result.GetSolution(q),
            f"{result.get_solution_result().name}: "
            f"infeasible {', '.join(names) or 'unknown'}",
        )
    q_solution = planning_scene.robot.Unwrap(result.GetSolution(q), q_nominal)
    return IkResult(True, q_solution, "success")


def MaxToolForce(robot_model, context, q, direction) -> float:
    """The largest static force the end-effector can exert along
    ``direction`` at configuration q while holding the arm against gravity
    within its effort limits, counterbalance included (0 when it cannot
    hold itself); see incapability.systems.statics.CalcStaticStrength."""
    return CalcStaticStrength(robot_model, context, q, direction).max_force


def SolveIkFromSeeds(
    planning_scene,
    context,
    problem: IkProblem,
    *,
    num_seeds: int = 8,
    spread: float | None = None,
    random_seed: int = 0,
) -> IkResult:
    """SolveIk from ``problem.q_seed`` (or q_nominal), then from further
    seeds with the free joints drawn (with a fixed random seed) uniformly
    within their limits, or normally around q_nominal with std ``spread``.
    Returns the successful solution nearest to q_nominal, or the last
    failure."""
    plant = planning_scene.plant
    rng = np.random.default_rng(random_seed)
    lower = np.maximum(plant.GetPositionLowerLimits(), -np.pi)
    upper = np.minimum(plant.GetPositionUpperLimits(), np.pi)
    q_nominal = np.asarray(problem.q_nominal, dtype=float)
    free = (
        np.ones(len(q_nominal), dtype=bool)
        if problem.free is None
        else np.asarray(problem.free, dtype=bool)
    )
    best, last = None, None
    for i in range(max(num_seeds, 1)):
        seed = q_nominal.copy() if problem.q_seed is None else problem.q_seed
        if i > 0:
            seed = q_nominal.copy()
            if spread is None:
                seed[free] = rng.uniform(lower[free], upper[free])
            else:
                seed[free] += rng.normal(0.0, spread, free.sum())
        result = SolveIk(
            planning_scene, context, dc.replace(problem, q_seed=seed)
        )
        last = result
        if result.success and (
            best is None
            or np.linalg.norm(result.q - q_nominal)
            < np.linalg.norm(best.q - q_nominal)
        ):
            best = result
    return best or last


def WhyUnreachable(
    planning_scene, context, problem: IkProblem, **kwargs
) -> str:
    """Why ``problem`` (which SolveIkFromSeeds failed) has no solution:
    re-solved without the collision constraint, it is either reachable
    only in collision (the pairs named), out of reach in that orientation,
    or reachable after all: the configuration found ignoring collisions
    clears every pair by ``min_distance``, so the collision-avoiding IK
    stopped short of it (at its iteration limit or in a local minimum)
    from every seed, and no collision is to blame."""
    if problem.min_distance is None:
        return "out of reach in that orientation"
    free = dc.replace(problem, min_distance=None)
    result = SolveIkFromSeeds(planning_scene, context, free, **kwargs)
    if not result.success:
        return "out of reach in that orientation, even ignoring collisions"
    plant = planning_scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, result.q)
    # Every unfiltered pair, as the IK's collision constraint has them;
    # the robot's named first.
    pairs = CollidingPairs(
        plant, plant_context, max_distance=problem.min_distance
    )
    if not pairs:
        return (
            "reachable without collision (ignoring collisions, IK found a "
            f"configuration clearing every pair by {problem.min_distance} "
            "m), but the collision-avoiding IK stopped short of it from "
            f"every seed (at its {IK_MAX_ITERATIONS}-iteration limit or in a "
            "local minimum); a target a few mm away, or another "
            "orientation, may solve"
        )
    robot = CollidingPairs(
        plant,
        plant_context,
        max_distance=problem.min_distance,
        instance=planning_scene.robot.instance,
    )
    named = "; ".join(map(str, (robot or pairs)[:3]))
    return (
        "reachable only in collision (nearest such configuration: "
        f"{named}); move it or change the orientation"
    )


def PointsInBody(p_W: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """Points in a body's frame, p_B = R_WB⁻¹ (p_W − p_WB), per sample:
    ``p_W`` (N, 3) and the body's poses ``poses`` (N, 7), [qw qx qy qz x y
    z] as a run's record keeps them (the quaternion normalized here). The
    one home of "the hand in the object's frame", whose change is slip
    (the run's record, its log's reader and the nominal task's slip)."""
    p_W = np.asarray(p_W, dtype=float).reshape(-1, 3)
    poses = np.asarray(poses, dtype=float).reshape(-1, 7)
    if len(p_W) != len(poses):
        raise ValueError(f"{len(p_W)} points for {len(poses)} poses")
    inside = np.empty_like(p_W)
    for i, (p, pose) in enumerate(zip(p_W, poses, strict=True)):
        wxyz = pose[:4] / np.linalg.norm(pose[:4])
        R_WB = RotationMatrix(Quaternion(wxyz))
        inside[i] = R_WB.inverse() @ (p - pose[4:])
    return inside


def PoseVector(X_WB) -> np.ndarray:
    """A RigidTransform as [qw qx qy qz x y z] (a run's record's form)."""
    return np.concatenate(
        [X_WB.rotation().ToQuaternion().wxyz(), X_WB.translation()]
    )
