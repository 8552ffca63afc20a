"""Whether the approach runs the robot into the task object or the scene.

The approach (q_s → q_pre → q_f, paper Sec. 3: the robot first reaches
x_f) is a joint-space path, and nothing in its making keeps it clear of
what the robot is about to act on: IK makes q_pre and q_f collision-free,
not the spline between them. A generated crate push (crate_push_0095 of
``bench generate --seed 0``) swept the PR2-like's wrist into the side of
the crate 0.6 s into its approach, on the way to q_pre; the arm stopped
there, 0.47 m from x_f, and its task then pushed the crate with it.

CheckApproach samples the very trajectory the sequencer plays
(Sequencing.InitialState) and measures the signed distance between the
robot's collision geometries, the gripper's included, and every other
collision geometry (the task object, the scene). The planning scene
filters gripper–object pairs (the grasp touches by design); the check
allows them again in its own context only. On the last segment (q_pre →
q_f) the gripper is meant to meet the object: gripper–object pairs count
there only while the tool frame is farther from x_f than CONTACT_REACH.
"""

import dataclasses as dc

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration, GeometrySet

from incapability.diagrams.controller import JointStiffness
from incapability.systems.kinematics import IkProblem, SolveIk
from incapability.systems.task_sequencing import (
    NominalTask,
    SequencerOptions,
    Sequencing,
)

# Closer than this, a robot body and a non-robot geometry count as running
# into each other on the approach, m: the clearance IK demands of q_pre and
# q_f (IkProblem.min_distance), demanded between them. Sampled every
# SAMPLE_PERIOD, a point within 0.3 m of its body's origin moves at most
# 4.4 mm between samples on the built-in tasks' approaches (push, the
# fastest), and a signed distance changes no faster than the points do,
# so a sampled 2 mm leaves at most a touch between samples. The joint PD
# tracks the approach within 0.1 mm (body origins, four generated tasks'
# logs), so tracking needs no margin of its own. Of the 185 runs of a
# seed-0 sample, the two whose approach disturbed the task overlapped by
# 85.2 mm (crate_push_0095, stopped 465 mm short of x_f) and 4.9 mm
# (crate_push_0011, the crate pushed 20.8 mm, its task done all the same);
# grazes of 2.4 to 4.5 mm (cup lifts) were harmless.
APPROACH_MARGIN = 0.002
# IK meets its clearance to the solver's tolerance: the knots it makes
# (q_pre, q_f, q_goal) stand at APPROACH_MARGIN less a few 1e-11 m (the
# task motions of table_box_0246 and 0449 end 1.99999996 mm from the
# table), which is not coming closer than the margin, m.
SLACK = 1e-6
# On q_pre → q_f, the gripper may touch the task object once the tool
# frame is this near x_f (the fingers reach about 2 cm beyond it), m.
CONTACT_REACH = 0.03
# Time between samples of the approach, s.
SAMPLE_PERIOD = 0.01
# How a finding begins (a run's warnings are told apart by it).
FINDING = "the approach runs"
TASK_FINDING = "the task motion runs"
# The task motion's segment name (CheckTaskMotion).
TASK_SEGMENT = "q_f → q_goal"
# How long into the task motion a robot body other than the gripper's must
# clear the task object where it stands, s: the incapable variant plays the
# task motion until the detector fires, 0.21-0.56 s after it starts (median
# 0.33 s; the levers the latest, 0.39-0.56 s) over the 505 incapable
# reactions of seed 0's benchmark; after that only a capable object is
# still moving, ahead of the hand.
TASK_CONTACT_TIME = 0.6
# How near x_f the held hand's IK puts the tool, m.
HELD_TOLERANCE = 1e-3


@dc.dataclass(frozen=True)
class ApproachClearance:
    """The smallest signed distance between a robot body and a non-robot
    body over the checked approach, and where it occurred."""

    # Scoped body names (``pr2_like::r_forearm_link``).
    robot_body: str
    other_body: str
    # Signed distance, m (negative: the geometries overlap).
    distance: float
    # Time from the approach's start, s, and as a fraction of its duration
    # (q_s → q_f, the gripper still open).
    time: float
    fraction: float
    # "q_s → q_pre", "q_pre → q_f" or, for CheckTaskMotion, TASK_SEGMENT.
    segment: str

    def Hits(self, margin: float = APPROACH_MARGIN) -> bool:
        """Whether the path comes closer than ``margin`` (by more than
        SLACK)."""
        return self.distance < margin - SLACK

    @property
    def task_motion(self) -> bool:
        return self.segment == TASK_SEGMENT

    def __str__(self) -> str:
        what = "overlaps" if self.distance < 0 else "comes within"
        finding, motion = (
            (TASK_FINDING, "task motion")
            if self.task_motion
            else (FINDING, "approach")
        )
        return (
            f"{finding} {self.robot_body} into {self.other_body}: "
            f"it {what} {1000 * abs(self.distance):.1f} mm at "
            f"t = {self.time:.2f} s ({100 * self.fraction:.0f} % of the "
            f"{motion}, segment {self.segment})"
        )


def _ScopedName(plant, inspector, geometry_id) -> tuple[str, object]:
    body = plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id))
    if body is None:
        return inspector.GetName(geometry_id), None
    name = plant.GetModelInstanceName(body.model_instance())
    return f"{name}::{body.name()}", body


def RobotVelocityLimits(plant, robot) -> np.ndarray:
    """The velocity upper limits of the robot instance's joints, in the
    order of its velocities (what the sequencer times its paths with)."""
    return plant.GetVelocitiesFromArray(robot, plant.GetVelocityUpperLimits())


def _Distances(query, max_distance: float):
    """(id_A, id_B, signed distance) of the unfiltered pairs closer than
    ``max_distance`` (penetrations only for shapes without a signed
    distance, as CollidingPairs does)."""
    try:
        results = query.ComputeSignedDistancePairwiseClosestPoints(max_distance)
        return [(r.id_A, r.id_B, r.distance) for r in results]
    except RuntimeError:
        return [
            (p.id_A, p.id_B, -p.depth)
            for p in query.ComputePointPairPenetration()
        ]


@dc.dataclass(frozen=True)
class ApproachCheck:
    """What CheckApproach found: the nearest pair over the approach, and
    the first sample closer than ``margin`` (None: none is)."""

    # None when nothing comes within the query's max_distance.
    nearest: ApproachClearance | None
    first_hit: ApproachClearance | None
    margin: float = APPROACH_MARGIN
    # What was checked: "approach" or "task motion".
    motion: str = "approach"

    @property
    def hits(self) -> bool:
        return self.first_hit is not None

    @property
    def field(self) -> str | None:
        """The scenario field that shapes the path where it first hits:
        ``start_positions`` (q_s → q_pre), ``approach_offset`` (q_pre →
        q_f) or, for the task motion (q_f → q_goal, made by IK of x_f with
        rpy_f and of x_d), ``rpy_f``; None when it does not hit."""
        if not self.hits:
            return None
        if self.first_hit.task_motion:
            return "rpy_f"
        if self.first_hit.segment == "q_s → q_pre":
            return "start_positions"
        return "approach_offset"

    def Warning(self, scenario_name: str) -> str | None:
        """What `incapability simulate` says of a task whose approach or
        task motion hits (None when it does not)."""
        if not self.hits:
            return None
        if self.first_hit.task_motion:
            return (
                f"scenario {scenario_name!r}: field {self.field!r}: {self}; "
                "the simulated robot will push or stop against it during "
                "its task: change 'rpy_f', 'x_f' or 'displacement' (the "
                "arm's posture at x_f and at x_d) so that the task motion "
                "clears it"
            )
        return (
            f"scenario {scenario_name!r}: field {self.field!r}: {self}; "
            "the simulated robot will push or stop against it before its "
            f"task starts: change {self.field!r} so that the path clears it"
        )

    @property
    def clearance(self) -> float:
        """The smallest signed distance, m (inf: beyond max_distance)."""
        return np.inf if self.nearest is None else self.nearest.distance

    def __str__(self) -> str:
        if not self.hits:
            if self.nearest is None:
                return f"the {self.motion} stays clear of the scene"
            return (
                f"the {self.motion} stays clear: nearest "
                f"{self.nearest.robot_body}"
                f" ↔ {self.nearest.other_body}, "
                f"{1000 * self.nearest.distance:.1f} mm at "
                f"t = {self.nearest.time:.2f} s"
            )
        text = str(self.first_hit)
        deepest = self.nearest
        if deepest != self.first_hit:
            text += (
                f"; nearest: {deepest.robot_body} ↔ {deepest.other_body}, "
                f"{1000 * deepest.distance:.1f} mm at t = {deepest.time:.2f} s"
            )
        return text + f" (margin {1000 * self.margin:.0f} mm)"


def CheckApproach(
    planning_scene,
    nominal: NominalTask,
    *,
    options: SequencerOptions | None = None,
    margin: float = APPROACH_MARGIN,
    contact_reach: float = CONTACT_REACH,
    sample_period: float = SAMPLE_PERIOD,
    max_distance: float = 0.1,
) -> ApproachCheck:
    """How near the approach the sequencer plays for ``nominal`` (with
    ``options``, default SequencerOptions()) brings a robot body to a
    non-robot body of ``planning_scene`` (see the module's docstring),
    sampled every ``sample_period`` s; pairs farther than ``max_distance``
    are not measured. Gripper–object pairs are not counted on q_pre → q_f
    once the tool frame is within ``contact_reach`` of x_f.

    The planning scene's object is welded where the scene puts it, as it
    stands when the approach starts.
    """
    plant = planning_scene.plant
    handles = planning_scene.handles
    robot = handles.robot
    seq = _Sequencing(planning_scene, nominal, options)
    # The approach proper: the sequencer's trajectory up to q_f (the grasp
    # that follows only closes the fingers at x_f).
    trajectory = seq.InitialState().trajectory
    t_end = trajectory.end_time() - seq.options.grasp_time
    q_pre = nominal.Opened(nominal.q_pre)
    breaks = [t for t in trajectory.get_segment_times() if t <= t_end]
    t_pre = min(
        breaks,
        key=lambda t: np.linalg.norm(trajectory.value(t).ravel() - q_pre),
    )

    root = planning_scene.diagram.CreateDefaultContext()
    context = plant.GetMyMutableContextFromRoot(root)
    scene_graph = planning_scene.scene_graph
    gripper_bodies = planning_scene.robot.gripper_bodies
    gripper = GeometrySet()
    for body in gripper_bodies:
        gripper.Add(plant.GetCollisionGeometriesForBody(body))
    object_body = plant.GetBodyByName(handles.object_body_name, handles.scene)
    # Only this context: the planning scene keeps its filter.
    scene_graph.collision_filter_manager(
        scene_graph.GetMyMutableContextFromRoot(root)
    ).Apply(
        CollisionFilterDeclaration().AllowBetween(
            gripper,
            GeometrySet(plant.GetCollisionGeometriesForBody(object_body)),
        )
    )
    grasp_pair = ({b.index() for b in gripper_bodies}, object_body.index())
    ee_frame = planning_scene.robot.ee_frame
    # The tool frame at q_f (x_f as IK reached it).
    plant.SetPositions(context, robot, nominal.Opened(nominal.q_f))
    x_f = _ToolAt(plant, context, ee_frame)

    def Sample(t):
        plant.SetPositions(context, robot, trajectory.value(t).ravel())
        exempt = (
            t > t_pre
            and np.linalg.norm(_ToolAt(plant, context, ee_frame) - x_f)
            < contact_reach
        )
        segment = "q_s → q_pre" if t <= t_pre else "q_pre → q_f"
        yield (grasp_pair if exempt else None), segment

    return _Sweep(
        plant, context, robot, t_end, sample_period, max_distance, margin,
        Sample,
    )  # fmt: skip


def CheckTaskMotion(
    planning_scene,
    nominal: NominalTask,
    *,
    options: SequencerOptions | None = None,
    margin: float = APPROACH_MARGIN,
    contact_time: float = TASK_CONTACT_TIME,
    sample_period: float = SAMPLE_PERIOD,
    max_distance: float = 0.1,
) -> ApproachCheck:
    """How near the task motion the sequencer plays (q_f → q_goal, the
    gripper closed, at the task's speed) brings a robot body to a
    non-robot body of ``planning_scene``, sampled every ``sample_period``
    s, as the two variants play it:
    - capable: as commanded, every robot body against the scene (the
      object moves with the hand, so no robot body counts against it);
    - incapable, for the first ``contact_time`` s (until its detection):
      the object stays and holds the hand at x_f while the joints press
      toward the command, so the arm is where the PD's springs balance
      with the tool at x_f (IK nearest the commanded q(t), weighted by the
      joints' stiffness, the joints the task motion moves free); every
      robot body but the gripper's counts against the object, and every
      one against the rest of the scene.

    A generated crate push (crate_push_0389 of ``bench generate --seed
    0``) has its base move and turn in the task motion so that the elbow,
    11 mm from the crate at q_f, was commanded 6 mm into it by the time of
    detection (0.28 s): the elbow met the crate, and no attempt could be
    planned from there (the run fell back to repeated failure, drift 119
    mm). The planning scene's object is welded where the scene puts it.
    """
    plant = planning_scene.plant
    handles = planning_scene.handles
    robot = handles.robot
    seq = _Sequencing(planning_scene, nominal, options)
    trajectory = seq.Path(
        [nominal.Closed(nominal.q_f), nominal.Closed(nominal.q_goal)],
        "moderate",
        0.0,
    )
    root = planning_scene.diagram.CreateDefaultContext()
    context = plant.GetMyMutableContextFromRoot(root)
    object_body = plant.GetBodyByName(handles.object_body_name, handles.scene)
    gripper = {b.index() for b in planning_scene.robot.gripper_bodies}
    everyone = set(plant.GetBodyIndices(robot))

    # The tool held where q_f puts it; the joints the task motion moves are
    # free (the gripper stays closed).
    q_f, q_goal = nominal.Closed(nominal.q_f), nominal.Closed(nominal.q_goal)
    plant.SetPositions(context, robot, q_f)
    x_f = _ToolAt(plant, context, planning_scene.robot.ee_frame)
    moving = np.abs(q_goal - q_f) > 1e-12
    weights = _SpringWeights(planning_scene.robot)

    def Sample(t):
        q = trajectory.value(t).ravel()
        # As commanded: the capable object moves with the hand.
        plant.SetPositions(context, robot, q)
        yield (everyone, object_body.index()), TASK_SEGMENT
        if t > contact_time:
            return
        # The incapable variant before its detection: the object stays and
        # holds the hand at x_f while the joints' PD presses toward q(t), so
        # the arm settles where the PD's springs balance with the tool at
        # x_f: least Σ K_j (q_j − q_j(t))² (gravity is fed forward).
        held = SolveIk(
            planning_scene,
            root,
            IkProblem(
                p_WT=x_f,
                q_nominal=q,
                free=moving,
                position_tolerance=HELD_TOLERANCE,
                min_distance=None,
                weights=weights,
            ),
        )
        plant.SetPositions(context, robot, held.q if held.success else q)
        yield (gripper, object_body.index()), TASK_SEGMENT

    return _Sweep(
        plant, context, robot, trajectory.end_time(), sample_period,
        max_distance, margin, Sample, motion="task motion",
    )  # fmt: skip


def _SpringWeights(robot_model) -> np.ndarray | None:
    """The joints' PD stiffness per position (controller.JointStiffness),
    floored at 1e-3 of the largest so that no free joint is without cost;
    None (equal weights) when positions and velocities differ."""
    plant = robot_model.plant
    if plant.num_positions() != plant.num_velocities():
        return None
    K = JointStiffness(robot_model)
    if not np.any(K > 0):
        return None
    return np.maximum(K, 1e-3 * K.max())


def _Sweep(
    plant,
    context,
    robot,
    t_end,
    sample_period,
    max_distance,
    margin,
    sample,
    motion="approach",
) -> ApproachCheck:
    """The nearest and first-hitting samples of a path over [0, t_end];
    ``sample(t)`` yields, for each configuration it sets the context to at
    t, the pairs exempt there (as _NearestPair takes them) and the
    segment's name."""
    nearest = first_hit = None
    for t in np.append(np.arange(0.0, t_end, sample_period), t_end):
        for exempt, segment in sample(t):
            pair = _NearestPair(plant, context, robot, max_distance, exempt)
            if pair is None:
                continue
            name_a, name_b, distance = pair
            found = ApproachClearance(
                robot_body=name_a,
                other_body=name_b,
                distance=distance,
                time=float(t),
                fraction=float(t / t_end) if t_end > 0 else 1.0,
                segment=segment,
            )
            if nearest is None or distance < nearest.distance:
                nearest = found
            if first_hit is None and found.Hits(margin):
                first_hit = found
    return ApproachCheck(
        nearest=nearest, first_hit=first_hit, margin=margin, motion=motion
    )


def _Sequencing(planning_scene, nominal, options) -> Sequencing:
    """The sequencer's paths for ``nominal`` (options: SequencerOptions()
    when None), timed by the robot's velocity limits."""
    plant = planning_scene.plant
    return Sequencing(
        nominal,
        RobotVelocityLimits(plant, planning_scene.handles.robot),
        options or SequencerOptions(),
    )


def _NearestPair(plant, context, robot, max_distance, exempt):
    """(robot body, other body, signed distance) of the nearest pair of a
    robot body and a non-robot body at the context's configuration, or
    None beyond max_distance; ``exempt`` (gripper body indices, the
    object's body index) names pairs not counted."""
    query = plant.get_geometry_query_input_port().Eval(context)
    inspector = query.inspector()
    best = None
    for id_a, id_b, distance in _Distances(query, max_distance):
        if best is not None and distance >= best[2]:
            continue
        name_a, body_a = _ScopedName(plant, inspector, id_a)
        name_b, body_b = _ScopedName(plant, inspector, id_b)
        robot_a = body_a is not None and body_a.model_instance() == robot
        robot_b = body_b is not None and body_b.model_instance() == robot
        if robot_a == robot_b:
            continue
        if not robot_a:
            name_a, name_b, body_a, body_b = name_b, name_a, body_b, body_a
        if (
            exempt is not None
            and body_a.index() in exempt[0]
            and body_b is not None
            and body_b.index() == exempt[1]
        ):
            continue
        best = (name_a, name_b, float(distance))
    return best


def _ToolAt(plant, context, ee_frame) -> np.ndarray:
    return ee_frame.CalcPoseInWorld(context).translation()


def PathWarnings(
    planning_scene,
    nominal: NominalTask,
    *,
    scenario_name: str,
    options: SequencerOptions | None = None,
) -> list[str]:
    """What ``simulate``, ``plan`` and ``show`` say of a task whose
    approach or task motion comes within the margin of the scene
    (CheckApproach, CheckTaskMotion, each ApproachCheck.Warning): one line
    per check that hits, [] when both paths clear."""
    found = []
    for check in (CheckApproach, CheckTaskMotion):
        warning = check(planning_scene, nominal, options=options).Warning(
            scenario_name
        )
        if warning:
            found.append(warning)
    return found
