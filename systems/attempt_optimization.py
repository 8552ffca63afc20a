"""The expressive attempt: the paper's trajectory optimization (Sec. 3–4).

For a failure point x_f and a desired goal x_d, the attempt ξ = (ξ_0 … ξ_T)
solves (paper Eq. 1, with the bias α of Sec. 4.1, footnote 2)

    ξ* = argmin_ξ  c(ξ; x_f, x_d) + α + (1/λ) Σ_{t<T} ||ξ_{t+1} − ξ_t||²
         s.t.      φ_ee(ξ_t) = x_f            for t = 0 … T,
                   joint limits, collision-free(ξ_t) (the gripper–object
                   pair excepted),

with one of the similarity costs (φ'_b is the translation of body point b)

    c_q  = d(ξ_T − ξ_0, q_d − ξ_0)                                 (Eq. 3)
    c_b  = Σ_b d(φ'_b(ξ_T) − φ'_b(ξ_0), φ'_b(q_d) − φ'_b(ξ_0))     (Eq. 4)
    c_ee = Σ_b d(φ'_b(ξ_T) − φ'_b(ξ_0), x_d − x_f)                 (Eq. 5)

and q_d = argmin ||q − ξ_0||² s.t. φ_ee(q) = x_d (Eq. 2). As in the paper
(Sec. 4.1), ξ_0 is fixed per candidate (IK solutions at x_f, plus any
configurations the caller supplies) and ξ_1 … ξ_T are optimized for it;
each candidate is first rounded to a grid (``xi_0_resolution``, 1e-4 rad
or m), so that the solves see the same numbers for any input that rounds
alike (see _Canonical).

Each candidate is solved in two stages: stage 1 optimizes the final knot
ξ_T alone, with the smoothness of the straight line ξ_0 → ξ_T, from
several starts that break the symmetry at ξ_T = ξ_0 (a stationary point of
d_proj: see _Starts), in order, until two reach the same ξ_T (see
_SolveStage1); stage 2 optimizes the whole
trajectory from that straight line. Candidates are
ranked by their stage-1 objective, a lower bound of their full objective
for that ξ_T, and the first one whose trajectory solves wins
(``refine_all_candidates`` refines them all and keeps the lowest full
objective, as the paper does).

Choices beyond the paper, each an option:
- The torso and the fingers do not move; the base moves only when the task
  allows it, its yaw stays within ``max_base_yaw`` of ξ_0 (the similarity
  costs are blind to yaw) and its x and y within ``max_base_travel``. The
  reward of d_proj and d_dot grows linearly with motion while a straight
  line's smoothness costs D²/(λT), so at λ = 20 nothing but collision or
  the arm's reach bounds the base: unbounded, push_sideways drove the base
  a metre sideways with the hand still on the shelf.
- α is a constant: it shifts the objective but not its minimizer for an
  exact NLP solver (SNOPT). The paper used it to balance TrajOpt's penalty
  terms; ``sweep`` reports that it has no effect here.
- ``fixed_base_fk`` (paper footnote 3) computes the non-base body points
  with the base held at ξ_0's base pose.
"""

import dataclasses as dc
import logging
import math
import time

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration, GeometrySet, Role
from pydrake.math import RotationMatrix
from pydrake.multibody.inverse_kinematics import (
    AngleBetweenVectorsConstraint,
    MinimumDistanceLowerBoundConstraint,
    OrientationConstraint,
    PositionConstraint,
)
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.solvers import (
    IpoptSolver,
    MathematicalProgram,
    SnoptSolver,
    SolverOptions,
)

from incapability.models import InputError
from incapability.models.yaml_input import OneOf, Range
from incapability.systems.collision_pairs import FilterPairs, SelectPairs
from incapability.systems.kinematics import IkProblem, SolveIk
from incapability.systems.similarity import (
    COSTS,
    DISTANCES,
    SIMILARITY_COSTS,
    MakeDistance,
    SimilarityCost,
)

SOLVERS = ("snopt", "ipopt")
# The paper's body points B per cost (Sec. 4.1); a robot that lacks one of
# them uses those it has (see BodyPointsFor).
DEFAULT_BODY_POINTS = {
    name: cost.default_body_points for name, cost in SIMILARITY_COSTS.items()
}

log = logging.getLogger(__name__)


@dc.dataclass
class AttemptOptions:
    """Hyperparameters of the attempt; defaults are the paper's (Sec. 4)."""

    # Similarity cost: "ee" (c_ee), "b" (c_b) or "q" (c_q).
    cost: str = dc.field(default="ee", metadata=OneOf(COSTS))
    # Distance metric: "proj", "dot" or "l2".
    distance: str = dc.field(default="proj", metadata=OneOf(DISTANCES))
    # Exponent k of d_proj.
    k: float = dc.field(default=3.0, metadata=Range(1.0, 20.0))
    # Smoothness weight: the objective has (1/λ) Σ ||ξ_{t+1} − ξ_t||².
    lam: float = dc.field(default=20.0, metadata=Range(1e-6, 1e6))
    # Bias α added to the cost (paper footnote 2).
    alpha: float = dc.field(default=0.3, metadata=Range(-1e6, 1e6))
    # Number of time steps T (the attempt has T + 1 knots).
    num_steps: int = dc.field(default=10, metadata=Range(1, 199))
    # Number of IK seeds for ξ_0 candidates at x_f.
    num_seeds: int = dc.field(default=4, metadata=Range(1, 64))
    # Body points B; None uses the paper's for the cost.
    body_points: tuple[str, ...] | None = None
    # Compute non-base body points with the base at ξ_0 (paper fn. 3).
    fixed_base_fk: bool = False
    # Tool position tolerance at every knot, m (≤ 1 mm).
    position_tolerance: float = dc.field(
        default=5e-4, metadata=Range(1e-6, 1e-3)
    )
    # Largest rotation of the tool from its orientation at ξ_0, rad; None
    # constrains the position only (the paper's Eq. 1). A grasping robot
    # needs it: a turning hand levers a grasped cup across the table. The
    # same default for `plan` and the reaction, so that what is planned is
    # what is simulated.
    orientation_tolerance: float | None = dc.field(
        default=0.1, metadata=Range(1e-4, math.pi)
    )
    # Minimum signed distance between unfiltered geometries, m.
    min_distance: float = dc.field(default=0.005, metadata=Range(-0.1, 1.0))
    # Minimum signed distance between the base's bodies and everything
    # that is not the robot, at every knot of an attempt that moves the
    # base, m (no closer than the base already is at q_reference, and never
    # below min_distance): the base tracks a fast attempt less closely than
    # the arm. With the 5 mm of min_distance alone, pushes whose attempt
    # drove the PR2-like's base toward the table under the box brought it
    # within 3 mm between knots; 13 mm and 26 mrad of tracking error put
    # its corner on the table, which turned the base away and took the
    # hand 119-167 mm from x_f (7 of the benchmark's 145 open-hand pushes;
    # README, "The benchmark").
    base_clearance: float = dc.field(default=0.03, metadata=Range(0.0, 1.0))
    # Filter, for the knot constraints, the geometry pairs that cannot come
    # within the collision constraint's influence distance over the
    # attempt's joint bounds (_PairSpreads, systems/collision_pairs.py).
    # The pairs left out contribute nothing to the constraint either way,
    # so the plan is the same up to rounding (not to the bit: 4 of the 15
    # default plans of pr2_like, mobile_ur and the meshed PR2 moved by up
    # to 2.4e-7 rad, same objectives); off by default: Drake's broadphase
    # already skips pairs beyond the influence distance, and the selection
    # (one distance query per candidate pair) cost more than it saved
    # (README, "Speed"; median 1.04× the time, 0.99–1.51×).
    restrict_collision_pairs: bool = False
    # How far the base may turn from ξ_0, rad.
    max_base_yaw: float = dc.field(default=0.35, metadata=Range(0.0, math.pi))
    # How far the base may travel from ξ_0 along x and along y, m.
    max_base_travel: float = dc.field(default=0.25, metadata=Range(0.0, 5.0))
    # How far a continuous joint (no limits) may turn from ξ_0, rad.
    max_roll: float = np.pi
    # Size of the stage-1 starts' steps along the tool's null space, rad
    # (norm).
    initial_step: float = dc.field(default=0.2, metadata=Range(1e-4, 3.0))
    # Seeded random null-space directions among the stage-1 starts, besides
    # the reward's and q_d's (see _Starts).
    stage1_random_starts: int = 2
    # Stop stage 1 at the first ξ_T that two starts reach (within 1 mm or
    # mrad); False solves every start and keeps the best ξ_T that two reach.
    stage1_stop_on_agreement: bool = True
    # "snopt" or "ipopt".
    solver: str = dc.field(default="snopt", metadata=OneOf(SOLVERS))
    # Major iteration limit of each solve.
    max_iterations: int = dc.field(default=300, metadata=Range(1, 10000))
    # Standard deviation of the IK seeds around q_reference, rad.
    seed_spread: float = dc.field(default=0.5, metadata=Range(0.0, 10.0))
    # Seed of the random IK seeds (deterministic for a given seed).
    random_seed: int = dc.field(default=0, metadata=Range(0, 2**31 - 1))
    # Refine every candidate's trajectory and keep the lowest objective
    # (the paper's selection); by default candidates are ranked by their
    # stage-1 objective and the first one that refines wins.
    refine_all_candidates: bool = False
    # Grid to which every ξ_0 candidate's positions are rounded before it
    # is planned from, rad or m (0: not rounded); see _Canonical.
    xi_0_resolution: float = 1e-4


@dc.dataclass
class AttemptProblem:
    """One attempt to plan, on a planning scene (object welded)."""

    # The scene (see incapability.diagrams.scene.MakePlanningScene).
    planning_scene: object
    # Where the tool is held at every knot, world frame, m: the failure
    # point x_f (MakeAttemptProblem), or the point a reaction presses
    # beyond it toward x_d (PlanReaction); the paper's x_f in Eq. 1.
    target: np.ndarray
    # Desired goal x_d, world frame, m.
    x_d: np.ndarray
    # Reference configuration: seeds IK and gives the torso and fingers.
    q_reference: np.ndarray
    # Whether the base may move.
    base_free: bool = False
    # Tool orientation at x_f for the IK candidates; None leaves it free.
    R_WT: RotationMatrix | None = None
    # Further ξ_0 candidates (e.g. the measured configuration).
    initial_configurations: list[np.ndarray] = dc.field(default_factory=list)
    # Initial guess of ξ_T (e.g. the previous plan's), for every candidate;
    # None starts from a step along the tool's null space.
    xi_T_guess: np.ndarray | None = None
    # IK candidates farther than this from q_reference in any joint (rad or
    # m) are not used: a robot that is at q_reference would need a long
    # transition to reach them (a wrist flipped to another IK branch).
    # None: no limit.
    max_candidate_distance: float | None = None
    # How the grasp lets the hand turn at x_f without levering the object
    # (Scenario.hand_freedom), where options.orientation_tolerance holds
    # the hand: None, as the options say; ("axis", a_T): free about the
    # tool-frame axis a_T (a handle bar's), a_T itself within the
    # tolerance; ("cone", θ): any rotation up to θ rad (a cup held from
    # the side may tilt a little).
    hand_freedom: tuple | None = None


@dc.dataclass
class AttemptResult:
    """The best attempt found, or why there is none."""

    success: bool
    # "success" or the reason of failure.
    status: str
    # Knots ξ_0 … ξ_T, shape (T + 1, num_positions); empty on failure.
    knots: np.ndarray
    # The chosen ξ_0 and its q_d.
    xi_0: np.ndarray | None = None
    q_d: np.ndarray | None = None
    # Objective c + α + smoothness, and its terms.
    objective: float = np.inf
    terms: dict[str, float] = dc.field(default_factory=dict)
    # φ'_b(ξ_T) − φ'_b(ξ_0) per body point (base, shoulder, elbow, ee).
    displacements: dict[str, np.ndarray] = dc.field(default_factory=dict)
    # Largest distance of the tool frame from x_f over the knots, m.
    max_ee_drift: float = np.inf
    # Which candidate won: "supplied_<i>" or "ik_<i>".
    xi_0_source: str = ""
    # Which stage-1 start gave its ξ_T ("reward", "q_d", "random_<i>",
    # "guess"; see _Starts).
    stage1_start: str = ""
    solver: str = ""
    solver_status: str = ""
    # Wall time of the whole call, and of the winning candidate's solve, s.
    solve_time_s: float = 0.0
    single_solve_time_s: float = 0.0
    # ξ_0 candidates planned from (distinct collision-free IK solutions at
    # x_f and supplied configurations), and how many gave an attempt.
    seeds_tried: int = 0
    seeds_succeeded: int = 0
    # Of the candidates, how many passed stage 1 and how many were refined
    # (stage 2); unless refine_all_candidates, refinement stops at the
    # first that solves, so the rest are not failures.
    seeds_stage1: int = 0
    seeds_refined: int = 0
    # The largest motion of a body point (not the end-effector) from ξ_0
    # to ξ_T, m: below WEAK_MOTION the attempt is "weak" (status).
    max_body_motion: float = 0.0
    # Why an attempt is weak (empty otherwise).
    weakness: str = ""


# Below this largest body-point motion (m) an attempt hardly shows what
# the robot tries: it is planned and played, but its status is "weak".
WEAK_MOTION = 0.02


def _Redundancy(ctx, xi_0) -> int:
    """Null-space dimension of the tool's pose (6-D) over the free arm
    joints (base excluded) at ξ_0: the arm's own freedom with the hand
    held in place and orientation."""
    plant = ctx.plant
    arm = ctx.free.copy()
    arm[list(ctx.kinematics.base_indices)] = False
    plant.SetPositions(ctx.plant_context, xi_0)
    J = plant.CalcJacobianSpatialVelocity(
        ctx.plant_context,
        JacobianWrtVariable.kQDot,
        ctx.kinematics.ee_frame,
        np.zeros(3),
        plant.world_frame(),
        plant.world_frame(),
    )[:, arm]
    return int(arm.sum() - np.linalg.matrix_rank(J, tol=1e-6))


def _Weakness(ctx, displacements: dict, xi_0) -> tuple[float, str]:
    """(largest body-point motion, why the attempt is weak or ""): which
    freedom is missing (redundancy, base, orientation) and what would give
    it."""
    problem, options = ctx.problem, ctx.options
    motions = {
        b: float(np.linalg.norm(d))
        for b, d in displacements.items()
        if b != "ee"
    }
    largest = max(motions.values(), default=0.0)
    if largest >= WEAK_MOTION:
        return largest, ""
    mover = max(motions, key=motions.get) if motions else "none"
    missing = []
    redundancy = _Redundancy(ctx, xi_0)
    if redundancy == 0:
        missing.append(
            "redundancy: no arm joint is left once the hand's position "
            "and orientation are held (a body point that can move needs a "
            "redundant joint, e.g. an upper-arm roll)"
        )
    if not problem.base_free:
        # base_free is refused on a robot without a mobile base: suggest it
        # only where it can be given.
        missing.append(
            "base: fixed (base_free: true would free it)"
            if len(ctx.kinematics.base_indices)
            else "base: none (the robot has no mobile base)"
        )
    kind, _ = _HandFreedom(ctx)
    if kind == "none":
        missing.append(
            f"orientation: the hand may turn at most "
            f"{options.orientation_tolerance} rad (a grasp that allows "
            "turning: hand_freedom axis or cone, or another rpy_f)"
        )
    if not missing:
        missing.append(
            "none of redundancy, base or orientation: the cost's trade-off "
            "decides (try the "
            + " or ".join(f"c_{c}" for c in COSTS if c != options.cost)
            + " cost)"
        )
    return largest, (
        f"the body points move at most {largest:.3f} m ({mover}), below "
        f"{WEAK_MOTION} m; missing freedom: " + "; ".join(missing)
    )


def _CheckVector(value, name):
    v = np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise InputError(f"{name}: expected 3 finite numbers, got {value!r}")
    return v


def ValidateAttempt(problem: AttemptProblem, options: AttemptOptions):
    """Raises ValueError naming the first invalid input."""
    _CheckVector(problem.target, "target")
    _CheckVector(problem.x_d, "x_d")
    if np.linalg.norm(np.subtract(problem.x_d, problem.target)) < 1e-6:
        raise InputError("x_d: must differ from target")
    plant = problem.planning_scene.plant
    configurations = [("q_reference", problem.q_reference)] + [
        (f"initial_configurations[{i}]", q)
        for i, q in enumerate(problem.initial_configurations)
    ]
    if problem.xi_T_guess is not None:
        configurations.append(("xi_T_guess", problem.xi_T_guess))
    for name, q in configurations:
        q = np.asarray(q, dtype=float)
        if q.shape != (plant.num_positions(),) or not np.all(np.isfinite(q)):
            raise InputError(
                f"{name}: expected {plant.num_positions()} finite positions"
            )
    choices = {"cost": COSTS, "distance": DISTANCES, "solver": SOLVERS}
    for field, valid in choices.items():
        if getattr(options, field) not in valid:
            raise InputError(
                f"unknown {field} {getattr(options, field)!r}: expected one "
                f"of {', '.join(valid)}"
            )
    known = problem.planning_scene.robot.body_point_names()
    for b in options.body_points or ():
        if b not in known:
            raise InputError(
                f"unknown body point {b!r}: expected one of {', '.join(known)}"
            )
    checks = [
        ("k", options.k >= 1),
        ("lam", options.lam > 0),
        ("num_steps", options.num_steps >= 1),
        ("num_seeds", options.num_seeds >= 0),
        ("stage1_random_starts", options.stage1_random_starts >= 0),
        ("position_tolerance", 0 < options.position_tolerance <= 1e-3),
        ("max_iterations", options.max_iterations >= 1),
        ("xi_0_resolution", 0 <= options.xi_0_resolution <= 1e-2),
    ]
    for field, ok in checks:
        if not ok:
            raise InputError(
                f"{field}: invalid value {getattr(options, field)}"
            )
    if not np.isfinite(options.alpha):
        raise InputError("alpha: must be finite")


class _Kinematics:
    """Body point positions and Jacobians (world frame) on a plant."""

    def __init__(self, robot_model, fixed_base_fk: bool):
        plant = robot_model.plant
        self._plant = plant
        self._context = plant.CreateDefaultContext()
        self._frames = robot_model.frames()
        self._world = plant.world_frame()
        self._origin = np.zeros(3)
        self.ee_frame = robot_model.ee_frame
        self._fixed_base_fk = fixed_base_fk
        # Position indices of the base: x, y, yaw (empty for a fixed base).
        self.base_indices = robot_model.base_positions
        # The body points and the end-effector ("ee"), in report order.
        self.names = list(self._frames)

    def Points(self, q, xi_0, names, *, jacobians=True):
        """Returns {b: (p_WB, J)}; J is ∂p_WB/∂q (3 × n)."""
        out = {}
        # Two configurations at most: q, and q with the base held at ξ_0's
        # (fixed_base_fk). The plant caches its kinematics until the
        # positions change, so the points of one share one SetPositions.
        q_held = None
        if self._fixed_base_fk:
            q_held = np.array(q, dtype=float)
            q_held[self.base_indices] = xi_0[self.base_indices]
        current = None
        for b in names:
            held = self._fixed_base_fk and b != "base"
            if held is not current:
                self._plant.SetPositions(self._context, q_held if held else q)
                current = held
            frame = self._frames[b]
            p = frame.CalcPoseInWorld(self._context).translation()
            J = None
            if jacobians:
                J = self._plant.CalcJacobianTranslationalVelocity(
                    self._context,
                    JacobianWrtVariable.kQDot,
                    frame,
                    self._origin,
                    self._world,
                    self._world,
                )
                if held:
                    J[:, self.base_indices] = 0.0
            out[b] = (p, J)
        return out

    def ToolRotation(self, q) -> RotationMatrix:
        """R_WT of the tool frame at q."""
        self._plant.SetPositions(self._context, q)
        return self._frames["ee"].CalcPoseInWorld(self._context).rotation()


def SimilarityCostFor(
    kinematics, options: AttemptOptions, xi_0, q_d, x_f, x_d
) -> SimilarityCost:
    """The similarity cost the options name (systems/similarity.py), for
    one ξ_0 and q_d, on the body points of BodyPointsFor."""
    return SIMILARITY_COSTS[options.cost](
        kinematics=kinematics,
        distance=MakeDistance(options.distance, options.k),
        points=BodyPointsFor(kinematics, options),
        xi_0=xi_0,
        q_d=q_d,
        x_f=x_f,
        x_d=x_d,
    )


def BodyPointsFor(kinematics, options) -> tuple[str, ...]:
    """The body points B of the cost: the options', or the paper's for the
    cost (those of them the robot has)."""
    if options.body_points is not None:
        return tuple(options.body_points)
    return tuple(
        b for b in DEFAULT_BODY_POINTS[options.cost] if b in kinematics.names
    )


def _Solver(name):
    solver = SnoptSolver() if name == "snopt" else IpoptSolver()
    if not solver.available() or not solver.enabled():
        raise RuntimeError(f"solver {name} is not available in this pydrake")
    return solver


def _SolverOptions(solver, options: AttemptOptions) -> SolverOptions:
    out = SolverOptions()
    if options.solver == "snopt":
        sid = solver.solver_id()
        out.SetOption(sid, "Major iterations limit", options.max_iterations)
        out.SetOption(sid, "Iterations limit", 50 * options.max_iterations)
        out.SetOption(sid, "Major optimality tolerance", 1e-6)
        out.SetOption(sid, "Major feasibility tolerance", 1e-6)
    else:
        sid = solver.solver_id()
        out.SetOption(sid, "max_iter", options.max_iterations)
        out.SetOption(sid, "tol", 1e-6)
        out.SetOption(sid, "print_level", 0)
    return out


@dc.dataclass
class _Context:
    """What every candidate's solve shares."""

    problem: AttemptProblem
    options: AttemptOptions
    plant: object
    # Scratch context of the planning diagram for the knot constraints
    # (its collision filters exclude the pairs that cannot touch).
    diagram_context: object
    plant_context: object
    # Scratch context for IK (every pair the model does not filter).
    ik_context: object
    kinematics: _Kinematics
    free: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    # The solver and its options, made once per call.
    solver: tuple
    # For an attempt that moves the base: a context of the planning diagram
    # in which only the base's pairs with non-robot geometry are left, and
    # the clearance they keep (AttemptOptions.base_clearance); else None.
    base_plant_context: object = None
    base_clearance: float | None = None


def _MakeContext(problem, options) -> _Context:
    ps = problem.planning_scene
    plant = ps.plant
    free = ps.robot.FreeMask(base=problem.base_free)
    diagram_context = ps.diagram.CreateDefaultContext()
    solver = _Solver(options.solver)
    ctx = _Context(
        problem=problem,
        options=options,
        plant=plant,
        diagram_context=diagram_context,
        plant_context=plant.GetMyMutableContextFromRoot(diagram_context),
        # IK's own only when the knots' context gets filters.
        ik_context=(
            ps.diagram.CreateDefaultContext()
            if options.restrict_collision_pairs
            else diagram_context
        ),
        kinematics=_Kinematics(ps.robot, options.fixed_base_fk),
        free=free,
        lower=plant.GetPositionLowerLimits(),
        upper=plant.GetPositionUpperLimits(),
        solver=(solver, _SolverOptions(solver, options)),
    )
    if problem.base_free and options.base_clearance > 0:
        _AddBaseClearance(ctx)
    if options.restrict_collision_pairs:
        q_ref, spreads = _PairSpreads(ctx)
        selection = SelectPairs(
            plant=plant,
            plant_context=ctx.plant_context,
            q_ref=q_ref,
            spreads=spreads,
            influence_distance=options.min_distance + _INFLUENCE_OFFSET,
        )
        FilterPairs(
            ps.scene_graph,
            ps.scene_graph.GetMyMutableContextFromRoot(diagram_context),
            selection.dropped,
        )
        log.debug(
            "collision pairs: %d kept, %d cannot touch",
            len(selection.kept),
            len(selection.dropped),
        )
    return ctx


# The collision constraint's influence distance is min_distance plus this.
_INFLUENCE_OFFSET = 0.05


def _AddBaseClearance(ctx: _Context):
    """Sets ctx's base context (only the base's bodies against non-robot
    geometry are unfiltered in it) and the clearance the knots keep there:
    base_clearance, or the base's clearance at q_reference less 1 mm if it
    already stands closer, but not below min_distance."""
    ps = ctx.problem.planning_scene
    plant, robot = ps.plant, ps.robot
    inspector = ps.scene_graph.model_inspector()
    base_bodies = robot.BaseBodies()
    if not base_bodies:
        return
    base = GeometrySet()
    for body in base_bodies:
        base.Add(plant.GetCollisionGeometriesForBody(body))
    rest_of_robot, others = GeometrySet(), GeometrySet()
    base_ids = {b.index() for b in base_bodies}
    for geometry in inspector.GetAllGeometryIds(Role.kProximity):
        body = plant.GetBodyFromFrameId(inspector.GetFrameId(geometry))
        if body is None or body.model_instance() != robot.instance:
            others.Add(geometry)
        elif body.index() not in base_ids:
            rest_of_robot.Add(geometry)
    root = ps.diagram.CreateDefaultContext()
    manager = ps.scene_graph.collision_filter_manager(
        ps.scene_graph.GetMyMutableContextFromRoot(root)
    )
    manager.Apply(
        CollisionFilterDeclaration()
        .ExcludeWithin(base)
        .ExcludeWithin(others)
        .ExcludeBetween(base, rest_of_robot)
        .ExcludeWithin(rest_of_robot)
        .ExcludeBetween(rest_of_robot, others)
    )
    ctx.base_plant_context = plant.GetMyMutableContextFromRoot(root)
    at_reference = _BaseDistance(ctx, ctx.problem.q_reference)
    o = ctx.options
    ctx.base_clearance = max(
        o.min_distance, min(o.base_clearance, at_reference - 1e-3)
    )


def _BaseDistance(ctx: _Context, q) -> float:
    """The base's smallest signed distance to non-robot geometry at q."""
    ctx.plant.SetPositions(ctx.base_plant_context, q)
    query = ctx.plant.get_geometry_query_input_port().Eval(
        ctx.base_plant_context
    )
    pairs = query.ComputeSignedDistancePairwiseClosestPoints(
        ctx.options.base_clearance + _INFLUENCE_OFFSET
    )
    return min((p.distance for p in pairs), default=np.inf)


def _PairSpreads(ctx: _Context):
    """(q_ref, spreads): every configuration the attempt's knots can take
    lies within spreads[i] of q_ref[i] in position i, where q_ref is the
    reference as _Candidates clips it. ξ_0 is an IK solution from q_ref
    or a supplied configuration with the arm moved (the other joints
    stay), and the knots stay within _Bounds of ξ_0: a free joint within
    its limits (a continuous one anywhere: inf), the base within
    max_base_travel and max_base_yaw of ξ_0's; the others at ξ_0."""
    problem, o = ctx.problem, ctx.options
    robot = problem.planning_scene.robot
    q_ref = robot.FollowMimics(
        np.clip(np.asarray(problem.q_reference, float), ctx.lower, ctx.upper)
    )
    supplied = [
        robot.FollowMimics(
            np.clip(np.asarray(q, dtype=float), ctx.lower, ctx.upper)
        )
        for q in problem.initial_configurations
    ]
    # Where the joints that IK does not move can be at ξ_0.
    spreads = np.zeros(len(q_ref))
    for q in supplied:
        spreads = np.maximum(spreads, np.abs(q - q_ref))
    arm = ctx.free.copy()
    base = list(ctx.kinematics.base_indices)
    arm[base] = False
    spreads[arm] = np.maximum(
        ctx.upper[arm] - q_ref[arm], q_ref[arm] - ctx.lower[arm]
    )
    if len(base) == 3 and ctx.free[base[2]]:
        reach = (o.max_base_travel, o.max_base_travel, o.max_base_yaw)
        for i, r in zip(base, reach, strict=True):
            spreads[i] += r
    elif any(ctx.free[i] for i in base):
        for i in base:
            if ctx.free[i]:
                spreads[i] = np.inf
    return q_ref, spreads


def _ToolDrift(ctx: _Context, q, x_f) -> float:
    p = ctx.kinematics.Points(q, q, ["ee"], jacobians=False)["ee"][0]
    return float(np.linalg.norm(p - x_f))


def _MinDistance(ctx: _Context, q) -> float:
    ctx.plant.SetPositions(ctx.plant_context, q)
    query = ctx.plant.get_geometry_query_input_port().Eval(ctx.plant_context)
    pairs = query.ComputeSignedDistancePairwiseClosestPoints(0.05)
    return min((p.distance for p in pairs), default=np.inf)


def _Canonical(ctx: _Context, q, x_f):
    """ξ_0 candidate q with every position rounded to ``xi_0_resolution``
    (then clipped to the limits, the mimic joints following), or q itself
    if the rounded one puts the tool farther from x_f than every knot may
    be (``position_tolerance`` along any axis; IK leaves its solutions up
    to half that away, and a rounding moves the tool by about 0.1 mm).

    Why: both stages are solved from data that depend on ξ_0 (the bounds,
    the cost's v1 = ξ_T − ξ_0, the smoothness), and SNOPT's path from them
    is chaotic where the knots slide along the collision boundary and end
    at info 41: IK solutions that differ by 1e-8 rad (from a 1e-9 change
    of q_reference) gave stage-1 ends 4e-7 apart, stage-2 ends 1–4 mm
    apart, and once a stage-1 end 2.2 rad away (c_q with d_proj on lift).
    From the rounded ξ_0 every solve sees the same numbers, so the attempt
    is a function of the rounded candidate: a change of the input moves
    it only if it moves a position of a candidate across a rounding
    boundary (odds about Σ_i |Δξ_0,i| / xi_0_resolution). It does not make
    the optimization less chaotic: two candidates a grid step apart may
    still end far apart. Measured on the two Section 4 rows that moved
    before (q_reference moved, benchmarks/attempt_starts.py --scale, seeds
    1–5): nothing moves by more than 0.13 mm for changes of 1e-9 to 1e-6;
    at 1e-5, c_q with d_dot on push_sideways lands on its other local
    optimum (27.5 mm away, objective 0.2414 against 0.2382) for 3 seeds,
    and at 1e-4 c_q with d_proj on lift on its other one (452 mm, 0.161
    against −0.675) for 2: IK moves a candidate more than its input (6.5e-6
    rad for a 1e-9 change), and the basins are that close."""
    g = ctx.options.xi_0_resolution
    if g == 0:
        return q
    rounded = np.clip(np.round(q / g) * g, ctx.lower, ctx.upper)
    rounded = ctx.problem.planning_scene.robot.FollowMimics(rounded)
    p = ctx.kinematics.Points(rounded, rounded, ["ee"], jacobians=False)
    if np.max(np.abs(p["ee"][0] - x_f)) > ctx.options.position_tolerance:
        return q
    return rounded


def _Candidates(ctx: _Context):
    """ξ_0 candidates: supplied configurations (projected onto x_f if they
    are off by more than the tolerance), then IK solutions at x_f from the
    reference and from seeds drawn around it. Yields (source, ξ_0)."""
    problem, options = ctx.problem, ctx.options
    x_f = np.asarray(problem.target, dtype=float)
    # The base stays where the reference has it (the robot is there now).
    arm_only = ctx.free.copy()
    arm_only[list(ctx.kinematics.base_indices)] = False
    found = []

    def Ik(q_nominal, seed, R_WT):
        return SolveIk(
            problem.planning_scene,
            ctx.ik_context,
            IkProblem(
                p_WT=x_f,
                q_nominal=q_nominal,
                q_seed=seed,
                R_WT=R_WT,
                free=arm_only,
                position_tolerance=0.5 * options.position_tolerance,
                min_distance=options.min_distance,
            ),
        )

    robot = problem.planning_scene.robot
    for i, q in enumerate(problem.initial_configurations):
        q = np.clip(np.asarray(q, dtype=float), ctx.lower, ctx.upper)
        q = robot.FollowMimics(q)
        if _ToolDrift(ctx, q, x_f) > 0.5 * options.position_tolerance:
            result = Ik(q, q, None)
            if not result.success:
                log.info("supplied ξ_0 %d: %s", i, result.status)
                continue
            q = result.q
        q = _Canonical(ctx, q, x_f)
        found.append(q)
        yield f"supplied_{i}", q
    rng = np.random.default_rng(options.random_seed)
    q_ref = robot.FollowMimics(
        np.clip(np.asarray(problem.q_reference, float), ctx.lower, ctx.upper)
    )
    for i in range(options.num_seeds):
        seed = q_ref.copy()
        if i > 0:
            # Nearby arm postures: the robot is at x_f already, and a far
            # ξ_0 would need a long transition before the attempt.
            seed[arm_only] += rng.normal(
                0.0, options.seed_spread, arm_only.sum()
            )
            seed = np.clip(seed, ctx.lower, ctx.upper)
        # Nearest to its own seed, so that seeds find distinct postures.
        result = Ik(seed, seed, problem.R_WT)
        if not result.success:
            continue
        if any(np.linalg.norm(result.q - q) < 1e-3 for q in found):
            continue
        limit = problem.max_candidate_distance
        if limit is not None and np.max(np.abs(result.q - q_ref)) > limit:
            log.info(
                "IK candidate %d: more than %.2f from q_reference", i, limit
            )
            continue
        q = _Canonical(ctx, result.q, x_f)
        found.append(q)
        yield f"ik_{i}", q


def _GoalConfiguration(ctx: _Context, xi_0):
    """q_d = argmin ||q − ξ_0||² s.t. φ_ee(q) = x_d (paper Eq. 2)."""
    return SolveIk(
        ctx.problem.planning_scene,
        ctx.ik_context,
        IkProblem(
            p_WT=np.asarray(ctx.problem.x_d, dtype=float),
            q_nominal=xi_0,
            free=ctx.free,
            position_tolerance=1e-4,
            # q_d is where the arm would be had the task succeeded: the
            # object would have moved, so the scene does not constrain it.
            min_distance=None,
        ),
    )


def _NullSpace(ctx: _Context, xi_0):
    """The projector onto the null space of the tool's position Jacobian
    at ξ_0, over the free positions (one per ξ_0: every start of _Starts
    uses it)."""
    free = ctx.free
    J = ctx.kinematics.Points(xi_0, xi_0, ["ee"])["ee"][1][:, free]
    return np.eye(free.sum()) - np.linalg.pinv(J) @ J


def _NullSpaceStep(ctx: _Context, xi_0, direction, N=None):
    """The step of norm ``initial_step`` from ξ_0 along ``direction``
    (over the free positions) projected onto the null space of the tool's
    position Jacobian at ξ_0 (``N``, _NullSpace's, if given), or None when
    the projection is below 1e-6 of the direction's norm: normalizing what
    is left would turn rounding noise into a start that depends on the
    16th digit."""
    free = ctx.free
    if N is None:
        N = _NullSpace(ctx, xi_0)
    d = np.asarray(direction, dtype=float)[free]
    step = N @ d
    norm = np.linalg.norm(step)
    if not norm > 1e-6 * max(np.linalg.norm(d), 1e-12):
        return None
    full = np.zeros_like(xi_0)
    full[free] = ctx.options.initial_step * step / norm
    return full


def _Starts(ctx: _Context, cost: SimilarityCost, xi_0, q_d):
    """Initial guesses of ξ_T for stage 1, [(name, ξ_T)] in a fixed order.

    ξ_T = ξ_0 is a stationary point of d_proj (its reward and gradient
    vanish at v1 = 0, paper Eq. 8) and of d_dot's constrained problem, so
    a solve started there, or pulled back there, can stay: the attempt
    would then depend on rounding. No start is ξ_0: each is a step of norm
    ``initial_step`` within the tool's null space, along
    - ``reward``: the direction in which the similarity reward grows
      first, Σ_b J_bᵀ (its target) for c_ee and c_b, q_d − ξ_0 for c_q;
    - ``q_d``: toward q_d, the configuration that reaches x_d (Eq. 2);
    - ``random_<i>``: ``stage1_random_starts`` directions drawn with
      ``random_seed`` (the same for every candidate);
    and, first, the caller's ``xi_T_guess`` (a re-plan's previous ξ_T).
    Starts that point the same way (cos > 0.999) are kept once."""
    o, free = ctx.options, ctx.free
    directions = [("reward", cost.RewardDirection())]
    directions.append(("q_d", q_d - xi_0))
    rng = np.random.default_rng(o.random_seed)
    for i in range(o.stage1_random_starts):
        d = np.zeros_like(xi_0)
        d[free] = rng.normal(size=free.sum())
        directions.append((f"random_{i}", d))
    starts = []
    if ctx.problem.xi_T_guess is not None:
        starts.append(
            ("guess", np.asarray(ctx.problem.xi_T_guess, dtype=float))
        )
    steps = []
    N = _NullSpace(ctx, xi_0)
    for name, d in directions:
        step = _NullSpaceStep(ctx, xi_0, np.where(free, d, 0.0), N)
        if step is None:
            continue
        if any(step @ s > 0.999 * (step @ step) for s in steps):
            continue
        steps.append(step)
        starts.append((name, xi_0 + step))
    return starts


def _SmoothnessCost(n, T, lam, xi_0):
    """(1/λ) Σ_{t=0}^{T−1} ||ξ_{t+1} − ξ_t||² as 0.5 x'Hx + b'x + c over
    x = (ξ_1, …, ξ_T)."""
    D = np.eye(T) - np.eye(T, k=-1)  # rows: ξ_1 − ξ_0, ξ_2 − ξ_1, …
    H = (2.0 / lam) * np.kron(D.T @ D, np.eye(n))
    b = np.zeros(n * T)
    b[:n] = -(2.0 / lam) * xi_0
    return H, b, float(xi_0 @ xi_0) / lam


def _Bounds(ctx: _Context, xi_0):
    """Position bounds of ξ_1 … ξ_T: joint limits for the free joints (the
    base yaw within max_base_yaw of ξ_0, a continuous joint within
    ``max_roll`` of ξ_0), ξ_0 for the others."""
    o = ctx.options
    lower = np.where(ctx.free, ctx.lower, xi_0)
    upper = np.where(ctx.free, ctx.upper, xi_0)
    # A continuous joint has no limit, and a reward that grows with motion
    # (d_dot; c_q's d_proj along it) would spin it: c_q with d_dot on lift
    # ran the wrist rolls 9 rad, ending wherever SNOPT's iteration limit
    # stopped it.
    lower = np.where(np.isfinite(lower), lower, xi_0 - o.max_roll)
    upper = np.where(np.isfinite(upper), upper, xi_0 + o.max_roll)
    base = ctx.kinematics.base_indices
    if len(base) == 3 and ctx.free[base[2]]:
        for i, reach in (
            (base[0], o.max_base_travel),
            (base[1], o.max_base_travel),
            (base[2], o.max_base_yaw),
        ):
            lower[i] = max(lower[i], xi_0[i] - reach)
            upper[i] = min(upper[i], xi_0[i] + reach)
    return np.minimum(lower, xi_0), np.maximum(upper, xi_0)


def _ToolRotation(ctx: _Context, q) -> RotationMatrix:
    return ctx.kinematics.ToolRotation(q)


def _AddKnotConstraints(ctx: _Context, prog, q, label, R_WT0=None):
    """Tool at x_f (within the tolerance) and collision-free, at knot q;
    with R_WT0, the tool's orientation within orientation_tolerance of it."""
    plant, o = ctx.plant, ctx.options
    x_f = np.asarray(ctx.problem.target, dtype=float)
    tol = o.position_tolerance
    kind, value = _HandFreedom(ctx)
    if R_WT0 is not None and kind == "axis":
        a_T = np.asarray(value, dtype=float) / np.linalg.norm(value)
        prog.AddConstraint(
            AngleBetweenVectorsConstraint(
                plant,
                plant.world_frame(),
                R_WT0 @ a_T,
                ctx.kinematics.ee_frame,
                a_T,
                0.0,
                o.orientation_tolerance,
                ctx.plant_context,
            ),
            q,
        ).evaluator().set_description(f"tool axis (free about it), {label}")
    elif R_WT0 is not None and kind is not None:
        prog.AddConstraint(
            OrientationConstraint(
                plant,
                plant.world_frame(),
                R_WT0,
                ctx.kinematics.ee_frame,
                RotationMatrix(),
                value,
                ctx.plant_context,
            ),
            q,
        ).evaluator().set_description(f"tool orientation, {label}")
    prog.AddConstraint(
        PositionConstraint(
            plant,
            plant.world_frame(),
            x_f - tol,
            x_f + tol,
            ctx.kinematics.ee_frame,
            np.zeros(3),
            ctx.plant_context,
        ),
        q,
    ).evaluator().set_description(f"tool at x_f, {label}")
    prog.AddConstraint(
        MinimumDistanceLowerBoundConstraint(
            plant, o.min_distance, ctx.plant_context, None, _INFLUENCE_OFFSET
        ),
        q,
    ).evaluator().set_description(f"collision-free, {label}")
    if ctx.base_clearance is not None:
        prog.AddConstraint(
            MinimumDistanceLowerBoundConstraint(
                plant,
                ctx.base_clearance,
                ctx.base_plant_context,
                None,
                _INFLUENCE_OFFSET,
            ),
            q,
        ).evaluator().set_description(f"base clearance, {label}")


def _Solve(ctx: _Context, prog, initial_guess=None):
    """Solves prog from ``initial_guess`` (None: the program's own)."""
    solver, solver_options = ctx.solver
    start = time.perf_counter()
    result = solver.Solve(prog, initial_guess, solver_options)
    return result, time.perf_counter() - start, solver.solver_id().name()


# SNOPT's "current point cannot be improved" and "iteration limit": the
# point may still satisfy every constraint (it often sits on a collision
# boundary, where the distance constraint is not smooth).
_SNOPT_ACCEPTABLE = (41, 32)


def _Verified(ctx: _Context, q, lower, upper, R_WT0=None) -> bool:
    """Whether knot q keeps the tool within tolerance of x_f (per axis, as
    the PositionConstraint's box), stays within
    bounds and keeps at least half the collision margin."""
    o = ctx.options
    x_f = np.asarray(ctx.problem.target, dtype=float)
    p = ctx.kinematics.Points(q, q, ["ee"], jacobians=False)["ee"][0]
    kind, value = _HandFreedom(ctx)
    turned, limit = 0.0, np.inf
    if R_WT0 is not None and kind == "axis":
        a_T = np.asarray(value, dtype=float) / np.linalg.norm(value)
        a_W = _ToolRotation(ctx, q) @ a_T
        turned = float(np.arccos(np.clip(a_W @ (R_WT0 @ a_T), -1.0, 1.0)))
        limit = o.orientation_tolerance
    elif R_WT0 is not None and kind is not None:
        R = R_WT0.inverse() @ _ToolRotation(ctx, q)
        turned, limit = abs(R.ToAngleAxis().angle()), value
    return bool(
        np.all(q >= lower - 1e-9)
        and np.all(q <= upper + 1e-9)
        and np.max(np.abs(p - x_f)) <= o.position_tolerance + 1e-6
        and _MinDistance(ctx, q) >= 0.5 * o.min_distance
        and (
            ctx.base_clearance is None
            or _BaseDistance(ctx, q) >= ctx.base_clearance - 1e-3
        )
        and turned <= limit + 1e-6
    )


def _HandFreedom(ctx: _Context):
    """(kind, value) of the orientation constraint at every knot: (None,
    None) when the options leave the orientation free (the paper's Eq. 1);
    ("axis", a_T); ("cone", θ) with θ the larger of the grasp's cone and
    orientation_tolerance; ("none", orientation_tolerance)."""
    o = ctx.options
    if o.orientation_tolerance is None:
        return None, None
    freedom = ctx.problem.hand_freedom
    if freedom is None or freedom[0] == "none":
        return "none", o.orientation_tolerance
    kind, value = freedom
    if kind == "axis":
        return "axis", value
    if kind == "cone":
        return "cone", max(float(value), o.orientation_tolerance)
    raise InputError(f"hand_freedom: unknown kind {kind!r}")


def _Accepted(ctx: _Context, result, knots, lower, upper, R_WT0=None):
    """Returns the status to report, or None if the result is rejected."""
    if result.is_success():
        return result.get_solution_result().name
    info = getattr(result.get_solver_details(), "info", None)
    if info in _SNOPT_ACCEPTABLE and all(
        _Verified(ctx, q, lower, upper, R_WT0) for q in knots
    ):
        return f"feasible (SNOPT info {info}, verified)"
    return None


@dc.dataclass(frozen=True)
class _Failed:
    """A stage that gave no result for a candidate, and why."""

    # "<stage>: <solution result> (SNOPT info …): infeasible <names>".
    status: str
    # Wall time spent on the candidate, s.
    time: float


def _Failure(prog, result, elapsed, stage) -> _Failed:
    names = result.GetInfeasibleConstraintNames(prog)
    info = getattr(result.get_solver_details(), "info", None)
    code = "" if info is None else f" (SNOPT info {info})"
    return _Failed(
        status=(
            f"{stage}: {result.get_solution_result().name}{code}: infeasible "
            f"{', '.join(names[:4]) or 'none'}"
        ),
        time=elapsed,
    )


def _FinalKnotProgram(ctx: _Context, cost, xi_0, lower, upper):
    """Stage 1's program: ξ_T alone. A straight line from ξ_0 to ξ_T in T
    equal steps has smoothness ||ξ_T − ξ_0||²/(λT), so ξ_T minimizes
    c(ξ_T) plus that, subject to the knot constraints. One program serves
    every start (only the initial guess differs)."""
    o = ctx.options
    prog = MathematicalProgram()
    q = prog.NewContinuousVariables(len(xi_0), "xi_T")
    prog.AddBoundingBoxConstraint(lower, upper, q).evaluator().set_description(
        "joint limits and fixed joints"
    )
    prog.AddQuadraticErrorCost(
        np.eye(len(xi_0)) / (o.lam * o.num_steps), xi_0, q
    ).evaluator().set_description("smoothness of a straight line")
    prog.AddCost(cost, q).evaluator().set_description(cost.description)
    _AddKnotConstraints(ctx, prog, q, "final knot", _ToolRotation(ctx, xi_0))
    return prog, q


@dc.dataclass(frozen=True)
class _Stage1:
    """A candidate after stage 1 (its final knot alone)."""

    source: str
    xi_0: np.ndarray
    q_d: np.ndarray
    cost: SimilarityCost
    lower: np.ndarray
    upper: np.ndarray
    xi_T: np.ndarray
    # c(ξ_T) + α + ||ξ_T − ξ_0||²/(λT): a lower bound of the full objective
    # with this ξ_T (a straight line is the smoothest path between them).
    objective: float
    time: float
    # Which start of _Starts gave ξ_T.
    start: str = ""


# Stage-1 objectives closer than this are a tie, won by the earlier start
# (so that rounding cannot swap two starts that reach the same optimum).
_TIE = 1e-7
# Two stage-1 ends closer than this in every position are the same, rad/m.
_SAME = 1e-3


def _Same(a, b) -> bool:
    return bool(np.max(np.abs(a - b)) <= _SAME)


def _SolveStage1(ctx: _Context, source, xi_0, q_d):
    """Stage 1 from the starts of _Starts, in order, until two of them
    reach the same ξ_T (within ``_SAME``; with
    ``stage1_stop_on_agreement`` False, from every start). Returns the
    _Stage1 of the lowest objective among the ξ_T that at least two starts
    reach, or of the lowest one if no two agree; or _Failed (the first
    start's reason). An optimum that a single start finds is one a
    rounding-sized change of that start can miss: the reward start of c_b
    with d_dot on push_sideways found a 1 % better ξ_T that a 1e-9 rad
    change of the start did not. Stopping at the first agreement solves
    two starts instead of four on most candidates; the ξ_T it keeps is
    as robust (two starts reach it) but may be a worse optimum than a
    pair of later starts would reach."""
    o = ctx.options
    cost = SimilarityCostFor(
        ctx.kinematics, o, xi_0, q_d, ctx.problem.target, ctx.problem.x_d
    )
    lower, upper = _Bounds(ctx, xi_0)
    R_WT0 = _ToolRotation(ctx, xi_0)
    prog, q = _FinalKnotProgram(ctx, cost, xi_0, lower, upper)
    ends, failure, elapsed = [], None, 0.0
    for start, guess in _Starts(ctx, cost, xi_0, q_d):
        result, seconds, _ = _Solve(
            ctx, prog, initial_guess=np.clip(guess, lower, upper)
        )
        elapsed += seconds
        xi_T = result.GetSolution(q)
        if _Accepted(ctx, result, [xi_T], lower, upper, R_WT0) is None:
            failure = failure or _Failure(
                prog, result, elapsed, f"final knot from {start}"
            )
            continue
        objective = (
            cost.Eval(xi_T)[0]
            + o.alpha
            + float(np.sum((xi_T - xi_0) ** 2)) / (o.lam * o.num_steps)
        )
        ends.append((start, xi_T, objective))
        # The first pair that agrees is the only one: stop there.
        if o.stage1_stop_on_agreement and any(
            _Same(e[1], xi_T) for e in ends[:-1]
        ):
            break
    if not ends:
        status = "final knot: no start" if failure is None else failure.status
        return _Failed(status=status, time=elapsed)
    agreed = [e for e in ends if sum(_Same(e[1], f[1]) for f in ends) >= 2]
    best = None
    for start, xi_T, objective in agreed or ends:
        if best is None or objective < best[2] - _TIE:
            best = (start, xi_T, objective)
    start, xi_T, objective = best
    return _Stage1(
        source=source,
        xi_0=xi_0,
        q_d=q_d,
        cost=cost,
        lower=lower,
        upper=upper,
        xi_T=xi_T,
        objective=objective,
        time=elapsed,
        start=start,
    )


# How many times stage 2 is solved again from a rejected end.
_STAGE2_RESTARTS = 3


@dc.dataclass(frozen=True)
class _Stage2:
    """A candidate's attempt after stage 2 (the whole trajectory)."""

    # The solver's status ("SUCCESS" or "feasible (SNOPT info …)").
    status: str
    # Wall time of both stages, s.
    time: float
    # ξ_0 … ξ_T.
    knots: np.ndarray
    # The objective's terms (similarity, alpha, smoothness) and their sum.
    terms: dict[str, float]
    objective: float
    solver: str


def _SolveStage2(ctx: _Context, s1: _Stage1) -> "_Stage2 | _Failed":
    """Optimizes ξ_1 … ξ_T for a fixed ξ_0: first with ξ_T held at stage
    1's from the straight line ξ_0 → ξ_T, then with ξ_T free from that
    path."""
    o, plant = ctx.options, ctx.plant
    n, T = plant.num_positions(), o.num_steps
    xi_0, lower, upper = s1.xi_0, s1.lower, s1.upper
    prog = MathematicalProgram()
    Q = prog.NewContinuousVariables(n, T, "xi")
    prog.AddBoundingBoxConstraint(
        np.tile(lower[:, None], (1, T)), np.tile(upper[:, None], (1, T)), Q
    ).evaluator().set_description("joint limits and fixed joints")
    x = np.concatenate([Q[:, t] for t in range(T)])
    H, b, c = _SmoothnessCost(n, T, o.lam, xi_0)
    prog.AddQuadraticCost(
        H, b, c, x, is_convex=True
    ).evaluator().set_description("smoothness (1/lambda) sum ||dxi||^2")
    prog.AddCost(s1.cost, Q[:, T - 1]).evaluator().set_description(
        s1.cost.description
    )
    R_WT0 = _ToolRotation(ctx, xi_0)
    for t in range(T):
        _AddKnotConstraints(ctx, prog, Q[:, t], f"knot {t + 1}", R_WT0)
    guess = xi_0[:, None] + np.outer(s1.xi_T - xi_0, np.arange(1, T + 1) / T)
    elapsed = s1.time
    # First the path to stage 1's ξ_T with ξ_T held there, then the whole
    # trajectory from that path: from the straight line (its middle knots
    # off the tool constraint) SNOPT reached one of several near-equal
    # optima (c_ee with d_dot on push: 0.1243 or 0.1231, 72 mm apart)
    # depending on a 1e-9 rad change of the start.
    hold = prog.AddBoundingBoxConstraint(s1.xi_T, s1.xi_T, Q[:, T - 1])
    prog.SetInitialGuess(Q, guess)
    result, seconds, _ = _Solve(ctx, prog)
    elapsed += seconds
    if result.is_success():
        guess = result.GetSolution(Q)
    prog.RemoveConstraint(hold)
    # An end short of SNOPT's optimality test (rejected: the knots are not
    # quite feasible, often on a collision boundary; or accepted with info
    # 41/32) is solved again from where it stopped: where a solve stops on
    # a flat objective, and whether it passes, can hang on rounding.
    accepted = None
    for _ in range(1 + _STAGE2_RESTARTS):
        prog.SetInitialGuess(Q, guess)
        result, seconds, solver_name = _Solve(ctx, prog)
        elapsed += seconds
        guess = result.GetSolution(Q)
        knots = np.vstack([xi_0, guess.T])
        status = _Accepted(ctx, result, knots[1:], lower, upper, R_WT0)
        if status is not None:
            accepted = (result, knots, status)
        if result.is_success():
            break
    if accepted is None:
        return _Failure(prog, result, elapsed, "trajectory")
    result, knots, status = accepted
    similarity = s1.cost.Eval(knots[-1])[0]
    smoothness = float(np.sum(np.diff(knots, axis=0) ** 2)) / o.lam
    return _Stage2(
        status=status,
        time=elapsed,
        knots=knots,
        terms=dict(similarity=similarity, alpha=o.alpha, smoothness=smoothness),
        objective=similarity + o.alpha + smoothness,
        solver=solver_name,
    )


def PlanAttempt(
    problem: AttemptProblem, options: AttemptOptions | None = None
) -> AttemptResult:
    """Plans the expressive attempt (see the module docstring).

    Raises ValueError for invalid input; any failure to plan (x_f
    unreachable, every candidate infeasible) is a result with
    ``success=False`` and the reason in ``status``.
    """
    options = options or AttemptOptions()
    ValidateAttempt(problem, options)
    start = time.perf_counter()
    ctx = _MakeContext(problem, options)
    stage1, tried, reasons = _RunStage1(ctx)
    best, best_s1, succeeded, refined = _RunStage2(ctx, stage1, reasons)
    counts = dict(
        solve_time_s=time.perf_counter() - start,
        seeds_tried=tried,
        seeds_stage1=len(stage1),
        seeds_refined=refined,
    )
    if best is None:
        why = (
            "x_f unreachable: no collision-free configuration puts the tool "
            f"frame at {list(np.round(problem.target, 4))}"
            if tried == 0
            else "no candidate solved: " + "; ".join(reasons)
        )
        return AttemptResult(
            success=False,
            status=why,
            knots=np.zeros((0, ctx.plant.num_positions())),
            solver=options.solver,
            **counts,
        )
    return _Succeeded(ctx, best, best_s1, succeeded, counts)


def _RunStage1(ctx) -> tuple[list, int, list[str]]:
    """Stage 1 for every ξ_0 candidate whose x_d is reachable: (the
    solved stage-1 results, the candidates tried, why the others were
    dropped)."""
    stage1, reasons = [], []
    tried = 0
    for source, xi_0 in _Candidates(ctx):
        tried += 1
        goal = _GoalConfiguration(ctx, xi_0)
        if not goal.success:
            reasons.append(f"{source}: x_d unreachable ({goal.status})")
            continue
        solved = _SolveStage1(ctx, source, xi_0, goal.q)
        if isinstance(solved, _Failed):
            reasons.append(f"{source}: {solved.status}")
            continue
        stage1.append(solved)
    return stage1, tried, reasons


def _RunStage2(ctx, stage1: list, reasons: list[str]):
    """Stage 2 of the stage-1 results in the order of their bound:
    (best stage 2, its stage 1, how many succeeded, how many were refined);
    ``reasons`` gets the failures.

    Stable: candidates keep their order on a tie. Unless refining all, it
    stops at the first candidate whose bound is not below the best full
    objective so far: its trajectory cannot beat it. Stopping at the first
    success instead made the winner depend on which of two nearly equal
    bounds came first."""
    stage1 = sorted(stage1, key=lambda s1: s1.objective)
    best, best_s1, succeeded, refined = None, None, 0, 0
    for s1 in stage1:
        if (
            best is not None
            and not ctx.options.refine_all_candidates
            and s1.objective >= best.objective + _TIE
        ):
            break
        refined += 1
        solved = _SolveStage2(ctx, s1)
        if isinstance(solved, _Failed):
            reasons.append(f"{s1.source}: {solved.status}")
            continue
        succeeded += 1
        if best is None or solved.objective < best.objective - _TIE:
            best, best_s1 = solved, s1
    return best, best_s1, succeeded, refined


def _Succeeded(ctx, best, best_s1, succeeded: int, counts: dict):
    """The AttemptResult of the winning stage 2: its knots, the body
    points' displacements and whether the attempt is weak."""
    knots = best.knots
    points = ctx.kinematics
    names = points.names
    p0 = points.Points(knots[0], knots[0], names, jacobians=False)
    pT = points.Points(knots[-1], knots[-1], names, jacobians=False)
    x_f = np.asarray(ctx.problem.target, dtype=float)
    displacements = {b: pT[b][0] - p0[b][0] for b in names}
    largest, weakness = _Weakness(ctx, displacements, knots[0])
    return AttemptResult(
        success=True,
        status="weak" if weakness else "success",
        max_body_motion=largest,
        weakness=weakness,
        knots=knots,
        xi_0=knots[0],
        q_d=best_s1.q_d,
        objective=best.objective,
        terms=best.terms,
        displacements=displacements,
        max_ee_drift=max(_ToolDrift(ctx, q, x_f) for q in knots),
        xi_0_source=best_s1.source,
        stage1_start=best_s1.start,
        solver=best.solver,
        solver_status=best.status,
        single_solve_time_s=best.time,
        seeds_succeeded=succeeded,
        **counts,
    )


def FinalKnotAtBounds(
    problem: AttemptProblem, options: AttemptOptions, result: AttemptResult
) -> list[str]:
    """The positions (plant names) of ξ_T that sit on a bound of the
    attempt (joint limit, base travel or yaw, continuous-joint roll),
    within 1e-4: the bounds that decide where the attempt stops."""
    if not result.success:
        return []
    ctx = _MakeContext(problem, options)
    lower, upper = _Bounds(ctx, result.xi_0)
    q = result.knots[-1]
    names = ctx.plant.GetPositionNames(
        add_model_instance_prefix=False, always_add_suffix=False
    )
    return [
        name
        for name, free, lo, hi, x in zip(
            names, ctx.free, lower, upper, q, strict=True
        )
        if free and (x <= lo + 1e-4 or x >= hi - 1e-4)
    ]


def SimilarityTargets(
    problem: AttemptProblem, options: AttemptOptions, result: AttemptResult
) -> dict[str, np.ndarray]:
    """The motion each body point's term of the cost asks for, world frame:
    x_d − x_f for c_ee, φ'_b(q_d) − φ'_b(ξ_0) for c_b (with the base held
    at ξ_0 under fixed_base_fk); empty for c_q."""
    if not result.success or options.cost == "q":
        return {}
    ctx = _MakeContext(problem, options)
    cost = SimilarityCostFor(
        ctx.kinematics,
        options,
        result.xi_0,
        result.q_d,
        problem.target,
        problem.x_d,
    )
    return dict(cost.targets)
