"""ExpressiveAttemptPlanner: plans the attempt when the task gets stuck."""

import logging
import time

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import EventStatus, LeafSystem

from incapability.systems.attempt_optimization import AttemptOptions
from incapability.systems.reaction_planning import AttemptPlan, PlanReaction

log = logging.getLogger(__name__)


class ExpressiveAttemptPlanner(LeafSystem):
    """On the rising edge of ``stuck``, plans the expressive attempt from the
    measured configuration (``PlanReaction``); when ``replan_request`` asks
    for repetition k > 1, re-plans from the measured configuration, warm
    started from the previous plan (receding horizon).

    .. pydrake_system::

        name: ExpressiveAttemptPlanner
        input_ports:
        - stuck
        - x_f
        - robot_state
        - replan_request
        output_ports:
        - plan

    ``plan`` is an AttemptPlan (plan_id 0 until the first plan). A planning
    failure gives a plan with ``fallback=True`` and the reason; the
    simulation goes on. Every plan made is kept (see ``plans``).

    Args:
        planning_scene: the robot and scene with the task object welded.
        x_d: the task's goal, world frame.
        base_free: whether the base may move.
        options: the attempt's hyperparameters.
        press_distance: how far beyond x_f the attempt presses, m.
        R_WT: tool orientation for the IK candidates (None: free).
        hand_freedom: how the hand may turn at x_f (AttemptProblem's
            field; None: as the options' orientation tolerance says).
        period: update period, s.
        plan_function: replaces PlanReaction (for fault-injection tests).
    """

    def __init__(
        self,
        *,
        planning_scene,
        x_d,
        base_free: bool,
        options: AttemptOptions | None = None,
        press_distance: float = 0.015,
        R_WT=None,
        hand_freedom: tuple | None = None,
        period: float = 0.005,
        plan_function=PlanReaction,
    ):
        LeafSystem.__init__(self)
        self._scene = planning_scene
        self._x_d = np.asarray(x_d, dtype=float)
        self._base_free = base_free
        self._options = options or AttemptOptions()
        self._press = press_distance
        self._R_WT = R_WT
        self._hand_freedom = hand_freedom
        self._plan_function = plan_function
        n = planning_scene.plant.num_positions()
        self._stuck_port = self.DeclareVectorInputPort(name="stuck", size=1)
        self._x_f_port = self.DeclareVectorInputPort(name="x_f", size=3)
        self._robot_state_port = self.DeclareVectorInputPort(
            name="robot_state", size=2 * n
        )
        self._replan_port = self.DeclareVectorInputPort(
            name="replan_request", size=1
        )
        # All plans so far (the last is the current one).
        self._plans_index = self.DeclareAbstractState(
            model_value=Value([AttemptPlan()])
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(
            period_sec=period, offset_sec=0.0, update=self._Update
        )
        self._plan_port = self.DeclareAbstractOutputPort(
            name="plan",
            alloc=lambda: Value(AttemptPlan()),
            calc=self._CalcPlan,
            prerequisites_of_calc={
                self.abstract_state_ticket(self._plans_index)
            },
        )

    def get_stuck_input_port(self):
        return self._stuck_port

    def get_x_f_input_port(self):
        return self._x_f_port

    def get_robot_state_input_port(self):
        return self._robot_state_port

    def get_replan_request_input_port(self):
        return self._replan_port

    def get_plan_output_port(self):
        return self._plan_port

    def plans(self, context) -> list[AttemptPlan]:
        """Every plan made so far, in order (the first is an empty plan)."""
        return context.get_abstract_state(self._plans_index).get_value()

    def _Update(self, context, state):
        plans = self.plans(context)
        last = plans[-1]
        stuck = self._stuck_port.Eval(context)[0] > 0.5
        request = int(self._replan_port.Eval(context)[0])
        first = stuck and last.plan_id == 0
        # Warm starts come from the last plan that succeeded; a failed
        # re-plan is answered (with fallback=True) so the sequencer goes on.
        good = next((p for p in reversed(plans) if p.success), None)
        replan = (
            stuck
            and good is not None
            and last.plan_id > 0
            and request > last.repetition
        )
        if not (first or replan):
            # Nothing to plan: leaving the state unwritten keeps ``plan``
            # cached.
            return EventStatus.DidNothing()
        n = self._scene.plant.num_positions()
        q = self._robot_state_port.Eval(context)[:n]
        x_f = self._x_f_port.Eval(context)
        if replan:
            # Re-plan for the same failure point, from where the robot is.
            x_f = good.x_f
        plan_id, repetition = last.plan_id + 1, request if replan else 1
        start = time.perf_counter()
        try:
            plan = self._plan_function(
                self._scene,
                q_measured=q,
                x_f=x_f,
                x_d=self._x_d,
                base_free=self._base_free,
                options=self._options,
                plan_id=plan_id,
                repetition=repetition,
                press_distance=self._press,
                R_WT=self._R_WT,
                hand_freedom=self._hand_freedom,
                warm_start=good if replan else None,
            )
        except Exception as e:  # The robot must not stop for a planner bug.
            log.exception("the attempt planner raised")
            plan = AttemptPlan(
                plan_id=plan_id,
                repetition=repetition,
                fallback=True,
                status=f"planner raised {type(e).__name__}: {e}",
                x_f=np.asarray(x_f, dtype=float),
                planning_time_s=time.perf_counter() - start,
            )
        state.get_mutable_abstract_state(self._plans_index).set_value(
            plans + [plan]
        )
        return EventStatus.Succeeded()

    def _CalcPlan(self, context, output):
        output.set_value(self.plans(context)[-1])
