"""Which geometry pairs a collision constraint must see: the pairs that can
come within its influence distance while the joints move within given
spreads of a reference configuration (issue 19 item 5).

The rule (sound: it never drops a pair that can come that close). A point
P fixed to body A moves, when the joints between A and the world move from
q_ref to q, by at most the sum over those joints J of

- prismatic: |Δq_J| (its travel);
- revolute: min(|Δq_J|, 2) · R_J(P), the chord of a turn by |Δq_J| about
  an axis through J's origin at a distance of at most R_J(P) from P;
- planar: |Δx| + |Δy| + min(|Δθ|, 2) · R_J(P);
- weld: 0; any other joint: unbounded (the pair is kept),

where R_J(P) is a bound of |p_JP| that holds in every configuration: the
lengths of the rigid segments between J and the next joints down the
chain to A (each measured in its body, so constant), plus the largest
travel of any prismatic joint among them, plus the distance of the
geometry's points from the last joint's frame. Changing the joints one at
a time and adding the bounds (triangle inequality) bounds the whole move.
Joints shared by the paths of A and B to the world (their common
ancestors) move both bodies rigidly together and leave their distance
unchanged, so for a pair (A, B) only the joints on one path and not the
other count. The signed distance is 1-Lipschitz in the motion of either
geometry, so d(q) ≥ d(q_ref) − move_A − move_B; a pair with
d(q_ref) − move_A − move_B > influence distance is beyond the influence
distance everywhere in the box, contributes nothing to Drake's
MinimumDistanceLowerBoundConstraint there (its penalty is zero beyond the
influence distance) and can be filtered without changing any value or
gradient of the constraint.
"""

import dataclasses as dc

import numpy as np
from pydrake.geometry import (
    Box,
    Capsule,
    CollisionFilterDeclaration,
    Convex,
    Cylinder,
    Ellipsoid,
    GeometrySet,
    Mesh,
    Sphere,
)
from pydrake.multibody.tree import (
    PlanarJoint,
    PrismaticJoint,
    RevoluteJoint,
    WeldJoint,
)


@dc.dataclass(frozen=True)
class PairSelection:
    """The outcome of SelectPairs: the collision candidates kept and those
    filtered, as (geometry id, geometry id) tuples, each with its distance
    at q_ref and its bound of the relative motion, m."""

    kept: tuple
    dropped: tuple
    # {(id_A, id_B): (distance at q_ref, motion bound)}.
    margins: dict


def GeometryRadius(inspector, geometry_id) -> float:
    """The largest distance of a point of the geometry from its frame's
    origin (the frame of the body it is fixed to), m; inf for a shape whose
    extent is not bounded here."""
    shape = inspector.GetShape(geometry_id)
    p = float(
        np.linalg.norm(inspector.GetPoseInFrame(geometry_id).translation())
    )
    if isinstance(shape, Box):
        return p + 0.5 * float(np.linalg.norm(shape.size()))
    if isinstance(shape, Sphere):
        return p + shape.radius()
    if isinstance(shape, Cylinder):
        return p + float(np.hypot(shape.radius(), 0.5 * shape.length()))
    if isinstance(shape, Capsule):
        return p + shape.radius() + 0.5 * shape.length()
    if isinstance(shape, Ellipsoid):
        return p + max(shape.a(), shape.b(), shape.c())
    if isinstance(shape, (Convex, Mesh)):
        # The hull's vertices are in the shape's frame, scale applied.
        X_FG = inspector.GetPoseInFrame(geometry_id)
        hull = shape.GetConvexHull()
        return max(
            float(np.linalg.norm(X_FG.multiply(hull.vertex(i))))
            for i in range(hull.num_vertices())
        )
    return np.inf


def _Chain(plant, body, joint_of):
    """The joints from the world down to ``body``, root first; None for a
    body with no joint to its parent (Drake's implicit floating joint).
    ``joint_of`` maps a child body's index to its joint."""
    chain = []
    while body.index() != plant.world_body().index():
        joint = joint_of.get(body.index())
        if joint is None:
            return None
        chain.append(joint)
        body = joint.parent_body()
    return chain[::-1]


def _Travel(joint) -> float:
    """Largest length the joint puts between its parent and child frames."""
    if isinstance(joint, (RevoluteJoint, WeldJoint)):
        return 0.0
    if isinstance(joint, PrismaticJoint):
        return float(
            max(
                abs(joint.position_lower_limit()),
                abs(joint.position_upper_limit()),
            )
        )
    return np.inf


def _Motion(joint, spread, reach) -> float:
    """Bound of a point's motion when ``joint`` moves by at most
    ``spread`` (its positions' spreads), the point at most ``reach`` from
    the joint's origin."""
    if isinstance(joint, WeldJoint):
        return 0.0
    if isinstance(joint, PrismaticJoint):
        return float(spread[0])
    if isinstance(joint, RevoluteJoint):
        return float(min(spread[0], 2.0) * reach) if reach > 0 else 0.0
    if isinstance(joint, PlanarJoint):
        turn = min(spread[2], 2.0) * reach if reach > 0 else 0.0
        return float(spread[0] + spread[1] + turn)
    return np.inf


def _Moves(chain, radius, spreads):
    """{joint index: motion bound of the geometry when that joint moves}
    for every joint of ``chain`` (world to the geometry's body), the
    geometry's points within ``radius`` of its body's origin."""

    def Offset(frame):
        return frame.GetFixedPoseInBodyFrame().translation()

    moves = {}
    if not chain:
        return moves
    # reach: bound of the distance from the joint's child frame origin to
    # any point of the geometry, in every configuration.
    reach = float(np.linalg.norm(Offset(chain[-1].frame_on_child()))) + radius
    for k in range(len(chain) - 1, -1, -1):
        joint = chain[k]
        start = joint.position_start()
        spread = spreads[start : start + joint.num_positions()]
        moves[joint.index()] = _Motion(joint, spread, reach)
        if k > 0:
            # Up the chain: the rigid segment, in the body between the
            # two joints, from the upper joint's child frame to this
            # joint's parent frame, plus this joint's own travel.
            segment = Offset(joint.frame_on_parent()) - Offset(
                chain[k - 1].frame_on_child()
            )
            reach += float(np.linalg.norm(segment)) + _Travel(joint)
    return moves


def SelectPairs(
    *,
    plant,
    plant_context,
    q_ref,
    spreads,
    influence_distance: float,
) -> PairSelection:
    """The collision candidates of ``plant``'s scene (those not filtered in
    ``plant_context``) split into those that can come within
    ``influence_distance`` while every position i stays within
    ``spreads[i]`` of ``q_ref[i]`` (inf: anywhere), and those that cannot
    (module docstring). ``plant_context``'s positions are set to q_ref."""
    plant.SetPositions(plant_context, q_ref)
    query = plant.get_geometry_query_input_port().Eval(plant_context)
    inspector = query.inspector()
    spreads = np.asarray(spreads, dtype=float)
    moves = {}
    joint_of = {
        plant.get_joint(j).child_body().index(): plant.get_joint(j)
        for j in plant.GetJointIndices()
    }

    def Moves(g):
        if g not in moves:
            body = plant.GetBodyFromFrameId(inspector.GetFrameId(g))
            chain = _Chain(plant, body, joint_of)
            if chain is None:
                moves[g] = None
            else:
                moves[g] = _Moves(chain, GeometryRadius(inspector, g), spreads)
        return moves[g]

    kept, dropped, margins = [], [], {}
    for a, b in inspector.GetCollisionCandidates():
        ma, mb = Moves(a), Moves(b)
        if ma is None or mb is None:
            kept.append((a, b))
            continue
        # Joints on one path and not the other.
        bound = sum(v for j, v in ma.items() if j not in mb) + sum(
            v for j, v in mb.items() if j not in ma
        )
        if not np.isfinite(bound):
            kept.append((a, b))
            continue
        try:
            d0 = query.ComputeSignedDistancePairClosestPoints(a, b).distance
        except RuntimeError:
            # A shape pair Drake has no distance for: keep it.
            kept.append((a, b))
            continue
        margins[(a, b)] = (float(d0), float(bound))
        if d0 - bound > influence_distance:
            dropped.append((a, b))
        else:
            kept.append((a, b))
    return PairSelection(tuple(kept), tuple(dropped), margins)


def FilterPairs(scene_graph, scene_graph_context, pairs) -> None:
    """Excludes each (id_A, id_B) of ``pairs`` from proximity queries in
    ``scene_graph_context`` only (the model's filters are unchanged)."""
    manager = scene_graph.collision_filter_manager(scene_graph_context)
    declaration = CollisionFilterDeclaration()
    for a, b in pairs:
        declaration.ExcludeBetween(GeometrySet(a), GeometrySet(b))
    manager.Apply(declaration)
