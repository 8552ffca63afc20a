"""What the robot does once it is stuck: the attempt plan, as pure functions.

``PlanReaction`` wraps PlanAttempt for a robot that is stuck *now*: the
measured configuration is a ξ_0 candidate; if another candidate wins, the
plan starts with a transition from the measured configuration to ξ_0 that
keeps the end-effector at x_f. The attempt is planned for the tool point
``press_distance`` beyond x_f toward x_d, so that the robot keeps pressing
(it is *trying*): when the object gives way, it moves, and the detector
sees it. If planning fails for any reason the plan says so and asks for the
repeated-failure motion instead (paper Sec. 7's baseline).
"""

import dataclasses as dc
import logging
import time

import numpy as np

from incapability.systems.attempt_optimization import (
    AttemptOptions,
    AttemptProblem,
    PlanAttempt,
)
from incapability.systems.kinematics import IkProblem, SolveIk

log = logging.getLogger(__name__)

# The robot is at the measured configuration: an IK candidate for ξ_0 more
# than this from it in any joint (rad or m) needs a long transition first
# (a UR-style wrist flipped to another IK branch moved 3.2 rad in 11 s).
MAX_CANDIDATE_DISTANCE = 1.5


@dc.dataclass(frozen=True)
class AttemptPlan:
    """One (re)plan of the reaction (frozen: a change is a new plan, made
    with dataclasses.replace)."""

    # 0 for "no plan yet", then 1, 2, … in the order planned.
    plan_id: int = 0
    # The repetition this plan is for (1 for the first attempt).
    repetition: int = 0
    # Whether an attempt was found; if not, ``fallback`` is True.
    success: bool = False
    fallback: bool = False
    # "success", or why planning failed.
    status: str = "no plan"
    # Knots from the measured configuration to ξ_0 (empty if they match).
    transition: np.ndarray = dc.field(default_factory=lambda: np.zeros((0, 0)))
    # The attempt ξ_0 … ξ_T.
    knots: np.ndarray = dc.field(default_factory=lambda: np.zeros((0, 0)))
    # The x_f the plan is for (the detector's), and the pressed target.
    x_f: np.ndarray | None = None
    target: np.ndarray | None = None
    # Wall time of the planning, s.
    planning_time_s: float = 0.0
    # Where ξ_0 came from ("supplied_0" is the measured configuration).
    xi_0_source: str = ""

    def __deepcopy__(self, memo):
        # Frozen (its arrays are never written either), so the copies
        # Drake makes of abstract state need not copy it (deep copies were
        # a quarter of a run's wall time).
        return self


def _WithResult(
    plan: AttemptPlan, result, planning_scene, q_measured, min_distance
) -> AttemptPlan:
    """The plan with PlanAttempt's result: its knots and the transition from
    the measured configuration to ξ_0 when it succeeded (and a transition
    exists), else why not."""
    if not result.success:
        return dc.replace(plan, status=result.status)
    transition = np.zeros((0, len(q_measured)))
    if result.xi_0_source != "supplied_0":
        transition = _Transition(
            planning_scene,
            np.asarray(q_measured),
            result.xi_0,
            plan.target,
            0.5 * min_distance,
        )
    if transition is None:
        return dc.replace(plan, status="no transition keeps the tool at x_f")
    return dc.replace(
        plan,
        success=True,
        # "success" or "weak" (the attempt hardly moves the body).
        status=result.status,
        transition=transition,
        knots=result.knots,
        xi_0_source=result.xi_0_source,
    )


def _Transition(planning_scene, q_from, q_to, x_f, min_distance, steps=6):
    """Knots from q_from to q_to with the tool at x_f at each (IK of the
    straight line), collision-free. Returns None if a knot is not."""
    context = planning_scene.diagram.CreateDefaultContext()
    free = np.abs(np.asarray(q_to) - np.asarray(q_from)) > 1e-12
    knots = [np.asarray(q_from, dtype=float)]
    for s in np.linspace(0.0, 1.0, steps + 1)[1:-1]:
        q_line = (1 - s) * q_from + s * q_to
        result = SolveIk(
            planning_scene,
            context,
            IkProblem(
                p_WT=x_f,
                q_nominal=q_line,
                free=free,
                position_tolerance=5e-4,
                min_distance=min_distance,
            ),
        )
        if not result.success:
            return None
        knots.append(result.q)
    knots.append(np.asarray(q_to, dtype=float))
    return np.array(knots)


def PlanReaction(
    planning_scene,
    *,
    q_measured: np.ndarray,
    x_f: np.ndarray,
    x_d: np.ndarray,
    base_free: bool,
    options: AttemptOptions,
    plan_id: int,
    repetition: int,
    press_distance: float = 0.015,
    R_WT=None,
    hand_freedom: tuple | None = None,
    warm_start: "AttemptPlan | None" = None,
) -> AttemptPlan:
    """Plans the attempt from the measured configuration (see module doc).

    ``hand_freedom`` is AttemptProblem.hand_freedom (the scenario's
    ``hand_freedom.AsProblemField()``), so that the reaction turns the
    hand as ``plan`` does. With ``warm_start`` (a previous plan), only the
    measured configuration is a ξ_0 candidate, and the previous ξ_T seeds
    the final knot. Never raises for a planning failure: the plan has
    ``fallback=True``.
    """
    start = time.perf_counter()
    x_f = np.asarray(x_f, dtype=float)
    x_d = np.asarray(x_d, dtype=float)
    direction = (x_d - x_f) / np.linalg.norm(x_d - x_f)
    target = x_f + press_distance * direction
    if warm_start is not None:
        options = dc.replace(options, num_seeds=0)
    problem = AttemptProblem(
        planning_scene=planning_scene,
        target=target,
        x_d=x_d + press_distance * direction,
        q_reference=np.asarray(q_measured, dtype=float),
        base_free=base_free,
        R_WT=R_WT,
        initial_configurations=[np.asarray(q_measured, dtype=float)],
        xi_T_guess=None if warm_start is None else warm_start.knots[-1],
        max_candidate_distance=MAX_CANDIDATE_DISTANCE,
        hand_freedom=hand_freedom,
    )
    plan = AttemptPlan(
        plan_id=plan_id, repetition=repetition, x_f=x_f, target=target
    )
    try:
        result = PlanAttempt(problem, options)
    except Exception as e:  # A bug or a solver crash must not stop the robot.
        log.exception("planning raised")
        result = None
        plan = dc.replace(
            plan, status=f"planner raised {type(e).__name__}: {e}"
        )
    if result is not None:
        plan = _WithResult(
            plan, result, planning_scene, q_measured, options.min_distance
        )
    if not plan.success:
        log.warning(
            "attempt planning failed (%s); falling back to repeated failure",
            plan.status,
        )
    return dc.replace(
        plan,
        fallback=not plan.success,
        planning_time_s=time.perf_counter() - start,
    )
