"""The attempt's collision pairs (systems/collision_pairs.py): the pairs it
leaves out cannot come within the influence distance, and a pair that comes
near the plan is kept."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.geometry import Convex, Role
from robot_corpus import CORPUS

import incapability.systems.attempt_optimization as ao
import incapability.systems.collision_pairs as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.scenario import LoadScenario

MESHED = str(CORPUS / "meshed_pr2.yaml")


def _Selection(problem, options):
    ctx = ao._MakeContext(
        problem, dc.replace(options, restrict_collision_pairs=False)
    )
    q_ref, spreads = ao._PairSpreads(ctx)
    influence = options.min_distance + ao._INFLUENCE_OFFSET
    selection = mut.SelectPairs(
        plant=ctx.plant,
        plant_context=ctx.plant_context,
        q_ref=q_ref,
        spreads=spreads,
        influence_distance=influence,
    )
    return ctx, q_ref, spreads, influence, selection


def _Distances(ctx, q, pairs):
    ctx.plant.SetPositions(ctx.plant_context, q)
    query = ctx.plant.get_geometry_query_input_port().Eval(ctx.plant_context)
    return [
        query.ComputeSignedDistancePairClosestPoints(a, b).distance
        for a, b in pairs
    ]


@pytest.mark.parametrize(
    "task, robot",
    [("lift", "pr2_like"), ("push", "pr2_like"), ("lift", MESHED)],
)
def test_dropped_pairs_stay_beyond_influence(task, robot):
    """Sampled configurations within the spreads (the continuous joints
    anywhere): no dropped pair comes within the influence distance."""
    problem = MakeAttemptProblem(LoadScenario(task, robot=robot))
    ctx, q_ref, spreads, influence, selection = _Selection(
        problem, ao.AttemptOptions()
    )
    assert selection.dropped, "nothing dropped: the rule does nothing here"
    assert selection.kept
    rng = np.random.default_rng(0)
    lo = np.maximum(ctx.lower, q_ref - spreads)
    hi = np.minimum(ctx.upper, q_ref + spreads)
    lo = np.where(np.isfinite(lo), lo, q_ref - np.pi)
    hi = np.where(np.isfinite(hi), hi, q_ref + np.pi)
    closest, colliding = np.inf, set()
    for _ in range(30):
        q = rng.uniform(lo, hi)
        d = _Distances(ctx, q, selection.dropped)
        closest = min(closest, min(d))
        kept = zip(
            selection.kept, _Distances(ctx, q, selection.kept), strict=True
        )
        colliding |= {pair for pair, dk in kept if dk < 0}
    assert closest > influence
    # The samples do reach collisions, all of them among the kept pairs.
    assert colliding


def test_bound_is_not_vacuous():
    """The motion bound of a pair across the shoulder is at least the
    shoulder-pan turn's chord (a hand computation: an arm reaching 0.8 m
    turned by its pan range moves more than 0.8 m), and the fixed base's
    pairs with the scene move by 0."""
    problem = MakeAttemptProblem(LoadScenario("lift", robot="pr2_like"))
    ctx, q_ref, spreads, influence, selection = _Selection(
        problem, ao.AttemptOptions()
    )
    bounds = sorted(b for _, b in selection.margins.values())
    assert bounds[0] == 0.0
    assert bounds[-1] > 0.8


def test_meshed_fixture_is_convex_meshes():
    """Every robot collision shape of the meshed fixture is a Convex (the
    OBJ declared convex), none a primitive."""
    scene = MakeAttemptProblem(
        LoadScenario("lift", robot=MESHED)
    ).planning_scene
    plant, robot = scene.plant, scene.robot.instance
    inspector = scene.scene_graph.model_inspector()
    shapes = [
        inspector.GetShape(g)
        for body in plant.GetBodyIndices(robot)
        if plant.GetBodyFrameIdIfExists(body) is not None
        for g in inspector.GetGeometries(
            plant.GetBodyFrameIdIfExists(body), Role.kProximity
        )
    ]
    assert len(shapes) == 21
    assert all(isinstance(s, Convex) for s in shapes)


def test_pair_near_the_plan_is_kept():
    """On push (pr2_like) the plan's knots come within the influence
    distance of some pair (none is binding on the built-in tasks: no pair
    within 1 cm at any knot); the selection keeps it."""
    problem = MakeAttemptProblem(LoadScenario("push", robot="pr2_like"))
    options = ao.AttemptOptions(restrict_collision_pairs=True)
    ctx, q_ref, spreads, influence, selection = _Selection(problem, options)
    result = ao.PlanAttempt(problem, options)
    assert result.success, result.status
    pairs = list(selection.kept) + list(selection.dropped)
    d = np.array([_Distances(ctx, q, pairs) for q in result.knots])
    closest = np.argmin(d.min(axis=0))
    active = pairs[closest]
    assert d[:, closest].min() < influence
    assert active in selection.kept
