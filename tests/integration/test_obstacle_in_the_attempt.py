"""A collision constraint that decides the attempt (issue 19 item 5, the
"pair that can touch" kept): lift with a board welded above the elbow's
path. Without it the PR2-like's attempt raises the elbow 12 cm; with it the
elbow stops below the board, every knot keeps the constraint's clearance
from it (checked here with SceneGraph's own distance query), and
restricting the constraint to the pairs that can touch
(``restrict_collision_pairs``) keeps the board's pairs: the same knots. A
rule that dropped them would let the elbow pass through the board."""

import dataclasses as dc
from pathlib import Path

import numpy as np
import pytest

import incapability.systems.attempt_optimization as mut
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models import ResolveUrl
from incapability.models.scenario import LoadScenario

# A 30 × 30 × 2 cm board, its centre 1 m up, over the elbow at q_f.
BOARD = """
    <link name="board">
      <pose>0.35 -0.47 1.0 0 0 0</pose>
      <inertial><mass>1.0</mass><inertia><ixx>0.01</ixx><iyy>0.01</iyy>
        <izz>0.01</izz><ixy>0</ixy><ixz>0</ixz><iyz>0</iyz></inertia>
      </inertial>
      <visual name="board">
        <geometry><box><size>0.3 0.3 0.02</size></box></geometry>
      </visual>
      <collision name="board">
        <geometry><box><size>0.3 0.3 0.02</size></box></geometry>
      </collision>
    </link>
    <joint name="board_weld" type="fixed">
      <parent>floor</parent><child>board</child>
    </joint>
"""


@pytest.fixture(scope="module")
def scenarios(tmp_path_factory):
    """(lift, lift with the board), both starting with the arm at q_f (the
    built-in start pose holds the elbow where the board is)."""
    lift = LoadScenario("lift")
    robot = MakeAttemptProblem(lift).planning_scene.robot
    q_f = MakeAttemptProblem(lift).q_reference
    start = {
        name: float(q_f[robot.plant.GetJointByName(name).position_start()])
        for name in robot.config.arm_joints
    }
    lift = dc.replace(lift, start_positions={**lift.start_positions, **start})
    text = Path(ResolveUrl(lift.scene)).read_text()
    anchor = '    <link name="table">'
    assert anchor in text
    scene = tmp_path_factory.mktemp("board") / "lift_board.sdf"
    scene.write_text(text.replace(anchor, BOARD + anchor, 1))
    return lift, dc.replace(lift, scene=str(scene))


def _ElbowRise(problem, attempt) -> float:
    elbow = problem.planning_scene.robot.PointPaths(attempt.knots)["elbow"]
    return float(elbow[-1, 2] - elbow[0, 2])


def _BoardClearance(problem, knots) -> float:
    """The smallest signed distance between the board and any robot
    geometry over the knots, m (SceneGraph's query on the planning
    diagram, its model's filters)."""
    ps = problem.planning_scene
    context = ps.diagram.CreateDefaultContext()
    plant_context = ps.plant.GetMyMutableContextFromRoot(context)
    inspector = ps.scene_graph.model_inspector()
    board = ps.plant.GetBodyByName("board")
    (board_geometry,) = ps.plant.GetCollisionGeometriesForBody(board)
    robot = {
        g
        for b in ps.plant.GetBodyIndices(ps.robot.instance)
        for g in ps.plant.GetCollisionGeometriesForBody(ps.plant.get_body(b))
    }
    assert robot and inspector.GetName(board_geometry).endswith("board")
    worst = np.inf
    for q in knots:
        ps.plant.SetPositions(plant_context, q)
        query = ps.plant.get_geometry_query_input_port().Eval(plant_context)
        for pair in query.ComputeSignedDistancePairwiseClosestPoints(0.2):
            ids = {pair.id_A, pair.id_B}
            if board_geometry in ids and ids & robot:
                worst = min(worst, pair.distance)
    return worst


def test_the_board_decides_the_attempt_and_the_restriction_keeps_it(
    scenarios,
):
    free, boarded = (MakeAttemptProblem(s) for s in scenarios)
    options = mut.AttemptOptions()
    restricted = dc.replace(options, restrict_collision_pairs=True)

    open_air = mut.PlanAttempt(free, options)
    assert open_air.success and _ElbowRise(free, open_air) > 0.10

    under = mut.PlanAttempt(boarded, options)
    assert under.success
    # The board, not the similarity, stops the elbow.
    assert _ElbowRise(boarded, under) < 0.08
    clearance = _BoardClearance(boarded, under.knots)
    assert clearance >= options.min_distance - 1e-3
    assert clearance < options.min_distance + 0.02  # it is binding

    kept = mut.PlanAttempt(boarded, restricted)
    assert kept.success
    np.testing.assert_allclose(kept.knots, under.knots, atol=1e-6)
