"""TaskSequencer: the trajectory source that plays the task and reaction."""

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import (
    BasicVector,
    EventStatus,
    LeafSystem,
    ValueProducer,
)
from pydrake.trajectories import PiecewisePolynomial

from incapability.systems.reaction_planning import AttemptPlan
from incapability.systems.task_sequencing import (
    NextSequencerState,
    NominalTask,
    SequencerInputs,
    SequencerOptions,
    SequencerState,
    Sequencing,
    ValidateSequencerOptions,
)


class TaskSequencer(LeafSystem):
    """Outputs the robot's desired state: the nominal task, then the
    reaction to its failure (the state machine is the pure function
    ``incapability.systems.task_sequencing.NextSequencerState``).

    .. pydrake_system::

        name: TaskSequencer
        input_ports:
        - plan
        - stuck
        - robot_state
        output_ports:
        - desired_state
        - desired_acceleration
        - replan_request
        - phase

    The current trajectory (a PiecewisePolynomial in absolute time) and the
    phase live in abstract state, switched by a periodic unrestricted
    update; ``desired_state`` evaluates the trajectory at the context's
    time. ``phase`` is the phase name; ``replan_request`` the repetition the
    sequencer needs a plan for (the handshake is described in
    diagrams/reaction.py).

    Args:
        nominal: the task's configurations.
        velocity_limits: the robot's joint velocity limits.
        options: timing and repetition.
        period: update period, s.
    """

    def __init__(
        self,
        *,
        nominal: NominalTask,
        velocity_limits,
        options: SequencerOptions | None = None,
        period: float = 0.005,
    ):
        LeafSystem.__init__(self)
        options = options or SequencerOptions()
        ValidateSequencerOptions(options)
        self._sequencing = Sequencing(nominal, velocity_limits, options)
        n = len(nominal.q_s)
        self._n = n
        self._plan_port = self.DeclareAbstractInputPort(
            name="plan", model_value=Value(AttemptPlan())
        )
        self._stuck_port = self.DeclareVectorInputPort(name="stuck", size=1)
        self._robot_state_port = self.DeclareVectorInputPort(
            name="robot_state", size=2 * n
        )
        self._state_index = self.DeclareAbstractState(
            model_value=Value(self._sequencing.InitialState())
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(
            period_sec=period, offset_sec=0.0, update=self._Update
        )
        state = {self.abstract_state_ticket(self._state_index)}
        # [q; v; v̇] of the trajectory at the context's time, evaluated once
        # per time and state for both outputs below.
        self._desired_cache = self.DeclareCacheEntry(
            description="desired",
            value_producer=ValueProducer(
                allocate=lambda: Value[object](np.zeros(3 * n)),
                calc=self._CalcDesired,
            ),
            prerequisites_of_calc=state | {self.time_ticket()},
        )
        desired = {self._desired_cache.ticket()}
        self._desired_state_port = self.DeclareVectorOutputPort(
            name="desired_state",
            size=2 * n,
            calc=self._CalcDesiredState,
            prerequisites_of_calc=desired,
        )
        self._desired_acceleration_port = self.DeclareVectorOutputPort(
            name="desired_acceleration",
            size=n,
            calc=self._CalcDesiredAcceleration,
            prerequisites_of_calc=desired,
        )
        self._replan_request_port = self.DeclareVectorOutputPort(
            name="replan_request",
            size=1,
            calc=self._CalcReplanRequest,
            prerequisites_of_calc=state,
        )
        self._phase_port = self.DeclareAbstractOutputPort(
            name="phase",
            alloc=lambda: Value(""),
            calc=self._CalcPhase,
            prerequisites_of_calc=state,
        )

    def get_plan_input_port(self):
        return self._plan_port

    def get_stuck_input_port(self):
        return self._stuck_port

    def get_robot_state_input_port(self):
        return self._robot_state_port

    def get_desired_state_output_port(self):
        return self._desired_state_port

    def get_desired_acceleration_output_port(self):
        return self._desired_acceleration_port

    def get_replan_request_output_port(self):
        return self._replan_request_port

    def get_phase_output_port(self):
        return self._phase_port

    def initial_trajectory(self) -> PiecewisePolynomial:
        """The approach (q_s → q_pre → q_f, then the gripper closes)."""
        return self._sequencing.InitialState().trajectory

    def sequencer_state(self, context) -> SequencerState:
        return context.get_abstract_state(self._state_index).get_value()

    def _CalcDesired(self, context, abstract_value):
        """[q; v; v̇] of the current trajectory at the context's time: q
        clamped to the trajectory's span, v zero after its end, v̇ zero
        outside it."""
        traj = self.sequencer_state(context).trajectory
        time = context.get_time()
        t = min(max(time, traj.start_time()), traj.end_time())
        desired = np.zeros(3 * self._n)
        desired[: self._n] = traj.value(t).ravel()
        if time < traj.end_time():
            desired[self._n : 2 * self._n] = traj.EvalDerivative(t, 1).ravel()
            if time >= traj.start_time():
                desired[2 * self._n :] = traj.EvalDerivative(t, 2).ravel()
        abstract_value.set_value(desired)

    def _CalcDesiredState(self, context, output: BasicVector):
        desired = self._desired_cache.Eval(context)
        output.SetFromVector(desired[: 2 * self._n])

    def _CalcDesiredAcceleration(self, context, output: BasicVector):
        desired = self._desired_cache.Eval(context)
        output.SetFromVector(desired[2 * self._n :])

    def _CalcReplanRequest(self, context, output: BasicVector):
        output.SetAtIndex(0, self.sequencer_state(context).replan_request)

    def _CalcPhase(self, context, output):
        output.set_value(self.sequencer_state(context).phase)

    def _Update(self, context, state):
        inputs = SequencerInputs(
            time=context.get_time(),
            stuck=self._stuck_port.Eval(context)[0] > 0.5,
            plan=self._plan_port.Eval(context),
            q=self._robot_state_port.Eval(context)[: self._n],
        )
        current = self.sequencer_state(context)
        following = NextSequencerState(current, inputs, self._sequencing)
        if following is current:
            # Nothing changed: leaving the state unwritten keeps the
            # outputs that depend on it cached.
            return EventStatus.DidNothing()
        state.get_mutable_abstract_state(self._state_index).set_value(following)
        return EventStatus.Succeeded()
