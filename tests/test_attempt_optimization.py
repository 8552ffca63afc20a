"""The attempt optimizer (paper Sec. 3–4) on the five tasks."""

import dataclasses as dc
from pathlib import Path

import numpy as np
import pytest

import incapability.models
import incapability.systems.attempt_optimization as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.diagrams.scene import MakePlanningScene
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario

TASKS = BuiltinTaskNames()
ROBOTS = BuiltinRobotNames()


@pytest.fixture(scope="module")
def problems():
    return {task: MakeAttemptProblem(LoadScenario(task)) for task in TASKS}


@pytest.fixture(scope="module")
def results(problems):
    return {task: mut.PlanAttempt(p) for task, p in problems.items()}


@pytest.fixture(scope="module")
def robot_results():
    """Every built-in robot on every task: {(robot, task): (problem,
    result)}."""
    out = {}
    for robot in ROBOTS:
        for task in TASKS:
            problem = MakeAttemptProblem(LoadScenario(task, robot=robot))
            out[robot, task] = problem, mut.PlanAttempt(problem)
    return out


def _ToolPositions(problem, configurations):
    plant = problem.planning_scene.plant
    context = plant.CreateDefaultContext()
    tool = problem.planning_scene.robot.ee_frame
    out = []
    for q in configurations:
        plant.SetPositions(context, q)
        out.append(tool.CalcPoseInWorld(context).translation())
    return np.array(out)


def _MinDistance(problem, q):
    ps = problem.planning_scene
    context = ps.diagram.CreateDefaultContext()
    plant_context = ps.plant.GetMyMutableContextFromRoot(context)
    ps.plant.SetPositions(plant_context, q)
    query = ps.plant.get_geometry_query_input_port().Eval(plant_context)
    pairs = query.ComputeSignedDistancePairwiseClosestPoints(0.1)
    return min((p.distance for p in pairs), default=np.inf)


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("task", TASKS)
def test_attempt_keeps_the_end_effector_at_x_f(robot, task, robot_results):
    problem, dut = robot_results[robot, task]
    assert dut.success, dut.status
    plant = problem.planning_scene.plant
    assert dut.knots.shape == (11, plant.num_positions())
    drift = np.linalg.norm(
        _ToolPositions(problem, dut.knots) - problem.target, axis=1
    )
    assert np.max(drift) <= 1e-3
    s = np.linspace(0, 1, 12)[1:-1]
    between = [
        (1 - a) * q0 + a * q1
        for q0, q1 in zip(dut.knots[:-1], dut.knots[1:], strict=True)
        for a in s
    ]
    drift = np.linalg.norm(
        _ToolPositions(problem, between) - problem.target, axis=1
    )
    assert np.max(drift) <= 5e-3
    assert np.all(dut.knots >= plant.GetPositionLowerLimits() - 1e-9)
    assert np.all(dut.knots <= plant.GetPositionUpperLimits() + 1e-9)
    for q in dut.knots:
        # Only the gripper–object pair is filtered (see MakePlanningScene).
        assert _MinDistance(problem, q) >= 0.0


# Known shortfalls, measured: the UR-style arm has no upper-arm roll, so
# with the hand at x_f its elbow moves only with the wrist centre. Its lift
# attempt raises the elbow 1 cm (cos 0.49 to x_d − x_f); its pull_down
# attempt (base free) moves the body points at cos 0.70, just under the 0.7
# asked for. Strict: a fix makes these fail.
_WEAK = {
    ("mobile_ur", "lift"): "UR-style arm: the elbow rises 1 cm",
    ("mobile_ur", "pull_down"): "UR-style arm: body points at cos 0.70",
}


@pytest.mark.parametrize(
    "robot, task",
    [
        pytest.param(
            r,
            t,
            marks=[pytest.mark.xfail(reason=_WEAK[r, t], strict=True)]
            if (r, t) in _WEAK
            else [],
        )
        for r in ROBOTS
        for t in TASKS
    ],
)
def test_body_points_mimic_the_end_effector(robot, task, robot_results):
    problem, dut = robot_results[robot, task]
    direction = problem.x_d - problem.target
    direction /= np.linalg.norm(direction)
    moves = [dut.displacements[b] for b in ("base", "shoulder", "elbow")]
    mean = np.mean(moves, axis=0)
    assert mean @ direction / np.linalg.norm(mean) >= 0.7
    assert max(np.linalg.norm(m) for m in moves) >= 0.05


def test_each_task_moves_as_in_the_paper(results):
    # Fig. 5: lift raises the elbow, push leans the body forward, pull moves
    # it back, pull_down lowers the elbow, push_sideways moves it sideways.
    d = {task: r.displacements for task, r in results.items()}
    assert d["lift"]["elbow"][2] > 0.05
    assert d["push"]["base"][0] > 0.05 and d["push"]["elbow"][0] > 0.05
    assert d["pull"]["base"][0] < -0.05
    assert d["pull_down"]["elbow"][2] < -0.05
    assert d["push_sideways"]["base"][1] > 0.05
    for task in ("lift", "pull_down"):
        np.testing.assert_array_equal(d[task]["base"], 0)


def test_goal_configuration_reaches_x_d(problems, results):
    for task, dut in results.items():
        (p_WT,) = _ToolPositions(problems[task], [dut.q_d])
        assert np.linalg.norm(p_WT - problems[task].x_d) <= 1e-3


def test_the_attempt_beats_standing_still(problems, results):
    """The similarity reward must pay for the smoothness cost: the reported
    objective is below that of not moving at all (c = 0 for d_proj), which
    is what makes the attempt worth doing."""
    for dut in results.values():
        assert dut.terms["similarity"] < 0
        assert dut.objective < 0.3  # α + 0 + 0 for ξ_t = ξ_0.
        assert 1 <= dut.seeds_succeeded <= dut.seeds_tried


def test_deterministic(problems, results):
    again = mut.PlanAttempt(problems["push"])
    np.testing.assert_array_equal(again.knots, results["push"].knots)
    assert again.objective == results["push"].objective


def test_every_candidate_is_on_the_xi_0_grid(problems, results):
    """ξ_0 is rounded to xi_0_resolution (see _Canonical), so that a
    change of the input below it leaves every solve's data the same: the
    winner's ξ_0 is a multiple of the grid in every position, and q_f
    with its free positions moved within their grid cells (to 3e-6 rad
    from the grid point) gives the same candidate."""
    g = mut.AttemptOptions().xi_0_resolution
    for task, dut in results.items():
        np.testing.assert_allclose(
            dut.xi_0, np.round(dut.xi_0 / g) * g, atol=1e-12, err_msg=task
        )
    problem = problems["push"]
    ctx = mut._MakeContext(problem, mut.AttemptOptions())
    q_f = problem.initial_configurations[0]
    near = (np.round(q_f / g) + 0.03) * g  # 3e-6 off the grid point
    off = ctx.free & (np.abs(q_f / g - np.round(q_f / g)) < 0.4)
    moved = np.where(off, near, q_f)
    a = mut._Canonical(ctx, q_f, problem.target)
    b = mut._Canonical(ctx, moved, problem.target)
    np.testing.assert_array_equal(a, b)
    assert np.any(moved != q_f)


def test_a_zero_xi_0_resolution_plans_from_the_candidates_as_found(problems):
    problem = problems["push"]
    options = mut.AttemptOptions(xi_0_resolution=0.0)
    ctx = mut._MakeContext(problem, options)
    q_f = problem.initial_configurations[0]
    np.testing.assert_array_equal(mut._Canonical(ctx, q_f, problem.target), q_f)
    with pytest.raises(ValueError, match="xi_0_resolution"):
        mut.PlanAttempt(problem, mut.AttemptOptions(xi_0_resolution=-1e-4))


@pytest.mark.parametrize("cost", mut.COSTS)
@pytest.mark.parametrize("fixed_base_fk", [False, True])
def test_similarity_gradient_matches_finite_differences(
    cost, fixed_base_fk, problems, results
):
    problem, result = problems["push"], results["push"]
    options = mut.AttemptOptions(cost=cost, fixed_base_fk=fixed_base_fk)
    ctx = mut._MakeContext(problem, options)
    xi_0, q_d = result.xi_0, result.q_d
    dut = mut.SimilarityCostFor(
        ctx.kinematics, options, xi_0, q_d, problem.target, problem.x_d
    )
    q = result.knots[5]
    _, grad = dut.Eval(q)
    h = 1e-6
    fd = np.array(
        [
            (dut.Eval(q + h * e)[0] - dut.Eval(q - h * e)[0]) / (2 * h)
            for e in np.eye(len(q))
        ]
    )
    np.testing.assert_allclose(grad, fd, atol=1e-6)
    if fixed_base_fk and cost == "b":
        # c_b has no base body point, and the others hold the base at ξ_0.
        np.testing.assert_array_equal(grad[:3], 0)
    if cost == "ee":
        assert np.any(grad[:2] != 0)


@pytest.mark.parametrize("cost", mut.COSTS)
def test_each_cost_is_the_papers_formula(cost, problems, results):
    """c_q, c_b and c_ee (Eqs. 3–5) computed by hand from the body points
    at ξ_0, q_d and a knot; and, with d_dot, the first stage-1 start
    (RewardDirection) is −∇c at ξ_0, the way the reward grows first."""
    problem, result = problems["push"], results["push"]
    options = mut.AttemptOptions(cost=cost, distance="dot")
    ctx = mut._MakeContext(problem, options)
    xi_0, q_d, q = result.xi_0, result.q_d, result.knots[5]
    dut = mut.SimilarityCostFor(
        ctx.kinematics, options, xi_0, q_d, problem.target, problem.x_d
    )
    assert dut.name == cost
    points = mut.BodyPointsFor(ctx.kinematics, options)

    def P(x):
        return {
            b: p for b, (p, _) in ctx.kinematics.Points(x, x, points).items()
        }

    p0, pd, pq = P(xi_0), P(q_d), P(q)
    if cost == "q":
        expected = -(q - xi_0) @ (q_d - xi_0)
    elif cost == "b":
        expected = sum(-(pq[b] - p0[b]) @ (pd[b] - p0[b]) for b in points)
    else:
        u = problem.x_d - problem.target
        expected = sum(-(pq[b] - p0[b]) @ u for b in points)
    assert dut.Eval(q)[0] == pytest.approx(expected, rel=1e-12, abs=1e-12)
    np.testing.assert_allclose(
        dut.RewardDirection(), -dut.Eval(xi_0)[1], atol=1e-12
    )


def test_fixed_base_fk_option_runs(problems):
    dut = mut.PlanAttempt(
        problems["push"], mut.AttemptOptions(fixed_base_fk=True)
    )
    assert dut.success, dut.status
    assert dut.displacements["base"][0] > 0.05


def test_ipopt_also_solves(problems):
    dut = mut.PlanAttempt(problems["lift"], mut.AttemptOptions(solver="ipopt"))
    assert dut.success, dut.status
    assert dut.solver == "Ipopt"
    assert dut.displacements["elbow"][2] > 0.05


def test_invalid_input_is_named(problems):
    problem = problems["lift"]
    with pytest.raises(ValueError, match="target"):
        mut.PlanAttempt(
            dc.replace(problem, target=np.array([0.6, np.nan, 0.7]))
        )
    with pytest.raises(ValueError, match="x_d: must differ"):
        mut.PlanAttempt(dc.replace(problem, x_d=problem.target.copy()))
    with pytest.raises(ValueError, match="ee, b, q"):
        mut.PlanAttempt(problem, mut.AttemptOptions(cost="legibility"))
    with pytest.raises(ValueError, match="proj, dot, l2"):
        mut.PlanAttempt(problem, mut.AttemptOptions(distance="cos"))
    with pytest.raises(ValueError, match="unknown body point 'wrist'"):
        mut.PlanAttempt(problem, mut.AttemptOptions(body_points=("wrist",)))


def test_unreachable_x_f_is_a_failed_status(problems):
    problem = dc.replace(
        problems["lift"],
        target=np.array([2.5, 0.0, 0.8]),
        x_d=np.array([2.5, 0.0, 1.0]),
        initial_configurations=[],
    )
    dut = mut.PlanAttempt(problem)
    assert not dut.success
    assert "x_f unreachable" in dut.status
    assert dut.knots.shape[0] == 0


def test_far_candidates_are_not_used(problems):
    """With max_candidate_distance, IK candidates farther from q_reference
    than that (in any joint) are skipped: only the supplied one is left
    when the limit is tiny, and every candidate is within a loose one."""
    problem = dc.replace(problems["lift"], max_candidate_distance=1e-6)
    dut = mut.PlanAttempt(problem)
    assert dut.success and dut.seeds_tried == 1
    assert dut.xi_0_source == "supplied_0"
    loose = mut.PlanAttempt(
        dc.replace(problems["lift"], max_candidate_distance=1.5)
    )
    assert np.max(np.abs(loose.xi_0 - problem.q_reference)) <= 1.5 + 1e-9


@pytest.mark.parametrize("task", TASKS)
def test_knot_steps_are_near_uniform(task, results):
    """The smoothness term (1/λ) Σ ||ξ_{t+1} − ξ_t||² spreads the motion
    over all T steps; a similarity cost put on the wrong knot leaves the
    last step (or any) empty."""
    steps = np.linalg.norm(np.diff(results[task].knots, axis=0), axis=1)
    assert steps.min() > 0.5 * steps.mean(), steps
    assert steps.max() < 1.5 * steps.mean(), steps


def test_an_attempt_that_hardly_moves_is_weak(problems, results):
    """c_q with d_l2 on lift keeps the arm almost still: planned, but weak
    (with the largest body-point motion and what to try); the default
    attempt is not."""
    assert results["lift"].status == "success"
    assert results["lift"].max_body_motion >= mut.WEAK_MOTION
    dut = mut.PlanAttempt(
        problems["lift"], mut.AttemptOptions(cost="q", distance="l2")
    )
    assert dut.success and dut.status == "weak"
    assert dut.max_body_motion < mut.WEAK_MOTION
    assert "base_free" in dut.weakness and "rpy_f" in dut.weakness
    largest = max(
        np.linalg.norm(d) for b, d in dut.displacements.items() if b != "ee"
    )
    assert dut.max_body_motion == pytest.approx(largest)


def _ObstacleScene(tmp_path, center, size):
    """lift's scene with a static box of ``size`` (m) at ``center``."""
    source = LoadScenario("lift").scene
    prefix = "package://incapability/"
    assert source.startswith(prefix)
    models = Path(incapability.models.__file__).parent
    text = (models / source.removeprefix(prefix)).read_text()
    box = f"""
    <link name="obstacle">
      <pose>{center[0]} {center[1]} {center[2]} 0 0 0</pose>
      <collision name="obstacle">
        <geometry><box><size>{size} {size} {size}</size></box></geometry>
      </collision>
    </link>
    <joint name="obstacle_weld" type="fixed">
      <parent>world</parent><child>obstacle</child>
    </joint>
  </model>"""
    path = tmp_path / "lift_obstacle.sdf"
    path.write_text(text.replace("</model>", box, 1))
    return str(path)


def test_the_attempt_goes_around_an_obstacle_in_its_way(
    tmp_path, problems, results
):
    """A box where the unobstructed attempt puts the elbow: the attempt
    must stop short of it (the collision constraint at every knot decides)
    and keep the margin; without the constraint it would end inside."""
    free = results["lift"]
    robot = problems["lift"].planning_scene.robot
    elbow_T = robot.PointPaths(free.knots[-1:])["elbow"][0]
    scenario = dc.replace(
        LoadScenario("lift"), scene=_ObstacleScene(tmp_path, elbow_T, 0.06)
    )
    # The same problem (ξ_0 candidates, x_f, x_d) in the scene with the box
    # (the robot's start pose q_s passes through it, so the scenario as a
    # whole is refused; the attempt never goes there).
    problem = dc.replace(
        problems["lift"], planning_scene=MakePlanningScene(scenario)
    )
    assert _MinDistance(problem, free.knots[0]) > 0.005
    blocked = _MinDistance(problem, free.knots[-1])
    assert blocked < 0, "the box must be where the free attempt ends"
    dut = mut.PlanAttempt(problem)
    assert dut.success, dut.status
    for q in dut.knots:
        assert _MinDistance(problem, q) >= 0.5 * 0.005
    moved = robot.PointPaths(dut.knots[-1:])["elbow"][0]
    assert np.linalg.norm(moved - elbow_T) > 0.03


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("task", TASKS)
def test_every_knot_keeps_the_collision_margin(robot, task, robot_results):
    """Not only no penetration: at least half the 5 mm margin of the
    constraint (what _Verified accepts) at every knot, and the straight
    line between knots (what the sequencer's spline nearly follows) clear
    of penetration."""
    problem, dut = robot_results[robot, task]
    assert dut.success, dut.status
    for q in dut.knots:
        assert _MinDistance(problem, q) >= 0.5 * 0.005
    for q0, q1 in zip(dut.knots[:-1], dut.knots[1:], strict=True):
        assert _MinDistance(problem, 0.5 * (q0 + q1)) >= 0.0


@pytest.mark.parametrize("robot", ROBOTS)
@pytest.mark.parametrize("task", TASKS)
def test_the_last_step_still_gains_similarity(robot, task, robot_results):
    """The similarity cost is on ξ_T (Eq. 1: c(ξ; x_f, x_d) compares ξ_T
    with ξ_0): the last step improves it by at least a quarter of the mean
    step's gain. Put on ξ_{T−1}, the smoothness term would make the last
    step empty and its gain 0."""
    problem, dut = robot_results[robot, task]
    ctx = mut._MakeContext(problem, mut.AttemptOptions())
    cost = mut.SimilarityCostFor(
        ctx.kinematics,
        mut.AttemptOptions(),
        dut.xi_0,
        dut.q_d,
        problem.target,
        problem.x_d,
    )
    c = [cost.Eval(q)[0] for q in dut.knots]
    mean_gain = (c[0] - c[-1]) / (len(c) - 1)
    assert mean_gain > 0
    assert c[-2] - c[-1] >= 0.25 * mean_gain, c


def test_a_weak_attempt_on_a_fixed_arm_does_not_suggest_base_free():
    """The pedestal arm has no mobile base (base_free would be refused):
    its weak attempt says so instead of suggesting base_free."""
    from robot_corpus import Fixture

    scenario = LoadScenario("lift", robot=Fixture("pedestal_arm", None))
    dut = mut.PlanAttempt(
        MakeAttemptProblem(scenario),
        mut.AttemptOptions(cost="q", distance="l2"),
    )
    assert dut.status == "weak", dut.status
    assert "base_free" not in dut.weakness, dut.weakness
    assert "no mobile base" in dut.weakness, dut.weakness


BASE_TO_TABLE = Path(__file__).parent / "tasks" / "table_box_0162.yaml"


def _BaseDistance(problem, q):
    """The base's smallest distance to non-robot geometry at q."""
    ps = problem.planning_scene
    plant = ps.plant
    context = ps.diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q)
    query = plant.get_geometry_query_input_port().Eval(plant_context)
    inspector = query.inspector()
    base = {b.index() for b in ps.robot.BaseBodies()}
    robot = ps.robot.instance

    def Body(geometry):
        return plant.GetBodyFromFrameId(inspector.GetFrameId(geometry))

    distances = [
        p.distance
        for p in query.ComputeSignedDistancePairwiseClosestPoints(0.2)
        for a, b in [(Body(p.id_A), Body(p.id_B))]
        if (a.index() in base and b.model_instance() != robot)
        or (b.index() in base and a.model_instance() != robot)
    ]
    return min(distances, default=np.inf)


def test_a_moving_base_keeps_its_clearance_from_the_scene():
    """A forward box push whose attempt drove the base toward the table
    (table_box_0162 of the benchmark: 5 mm at the knots, the base's corner
    then hit the table in physics and the hand left x_f by 155 mm): every
    knot keeps the base 3 cm clear; without base_clearance it does not."""
    problem = MakeAttemptProblem(LoadScenario(str(BASE_TO_TABLE)))
    assert problem.base_free
    assert [b.name() for b in problem.planning_scene.robot.BaseBodies()][
        0
    ] == "base_link"
    kept = mut.PlanAttempt(problem)
    assert kept.success
    assert min(_BaseDistance(problem, q) for q in kept.knots) >= 0.029
    loose = mut.PlanAttempt(problem, mut.AttemptOptions(base_clearance=0.0))
    assert loose.success
    assert min(_BaseDistance(problem, q) for q in loose.knots) < 0.01
