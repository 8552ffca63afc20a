"""TaskSequencer: the trajectory source that plays the task and reaction."""

import copy

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import (
    BasicVector,
    EventStatus,
    InputPortIndex,
    LeafSystem,
    ValueProducer,
)
from pydrake.systems.primitives import (
    Demultiplexer,
    PortSwitch,
    TrajectorySource,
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
        - player_selector

    The current trajectory (a PiecewisePolynomial in absolute time) and the
    phase live in abstract state, switched by a periodic unrestricted
    update; ``desired_state`` evaluates the trajectory at the context's
    time. ``phase`` is the phase name; ``replan_request`` the repetition the
    sequencer needs a plan for (the handshake is described in
    diagrams/reaction.py).

    ``AddPlayer`` gives the same two signals without Python on the plant's
    step: C++ TrajectorySources that the sequencer hands each new
    trajectory in the update that starts it (see AddPlayer).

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
        # The player (AddPlayer): two TrajectorySources, one holding the
        # context's trajectory and passed by a PortSwitch, the other free
        # for the next one. A new trajectory goes to the free source, so
        # that no value the passed one cached at this time is reused.
        initial = self._sequencing.InitialState().trajectory
        self._sources = [
            TrajectorySource(_Played(initial), output_derivative_order=2)
            for _ in range(2)
        ]
        # What each source holds (_Key: a context's state may hold a copy).
        self._held = [_Key(initial), _Key(initial)]
        self._slots = (InputPortIndex(1), InputPortIndex(2))
        self._selector_port = self.DeclareAbstractOutputPort(
            name="player_selector",
            alloc=lambda: Value(self._slots[0]),
            calc=self._CalcSelector,
            prerequisites_of_calc=state,
        )
        self.DeclareInitializationUnrestrictedUpdateEvent(self._Initialize)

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

    def get_player_selector_output_port(self):
        return self._selector_port

    def AddPlayer(self, builder):
        """Adds the C++ player of the sequencer's trajectory to ``builder``
        (which holds the sequencer); returns its (desired_state,
        desired_acceleration) output ports, equal to the sequencer's own
        at every time and state, evaluated without Python.

        The sequencer hands each new trajectory to the player in the
        update that starts it (and at initialization), so the player
        follows the context that was last updated or initialized: simulate
        one context of a diagram at a time. Call once."""
        n = self._n
        switch = builder.AddNamedSystem("player_switch", PortSwitch(3 * n))
        for i, source in enumerate(self._sources):
            builder.AddNamedSystem(f"player_source_{i}", source)
            port = switch.DeclareInputPort(f"source_{i}")
            if port.get_index() != self._slots[i]:
                raise RuntimeError("AddPlayer: PortSwitch numbering changed")
            builder.Connect(source.get_output_port(), port)
        builder.Connect(
            self._selector_port, switch.get_port_selector_input_port()
        )
        split = builder.AddNamedSystem(
            "player_split", Demultiplexer([2 * n, n])
        )
        builder.Connect(switch.get_output_port(), split.get_input_port())
        return split.get_output_port(0), split.get_output_port(1)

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

    def _CalcSelector(self, context, output):
        output.set_value(self._slots[self._SlotOf(context)])

    def _SlotOf(self, context) -> int:
        """The source holding the context's trajectory; if none does (a
        context not initialized by a Simulator, or not the one last
        updated), it is handed over now."""
        traj = self.sequencer_state(context).trajectory
        key = _Key(traj)
        if key not in self._held:
            self._Install(traj, keep=None)
        return self._held.index(key)

    def _Install(self, traj, keep):
        """Hands ``traj`` to the source that does not hold ``keep`` (a
        _Key, or None)."""
        slot = 1 if self._held[0] == keep else 0
        self._sources[slot].UpdateTrajectory(_Played(traj))
        self._held[slot] = _Key(traj)

    def _Initialize(self, context, state):
        self._SlotOf(context)
        return EventStatus.DidNothing()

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
        if following.trajectory is not current.trajectory:
            self._Install(following.trajectory, keep=_Key(current.trajectory))
        state.get_mutable_abstract_state(self._state_index).set_value(following)
        return EventStatus.Succeeded()


def _Key(traj: PiecewisePolynomial) -> tuple:
    """What tells one of a run's trajectories from another: its breaks and
    its first and last values (each starts at the update that made it)."""
    return (
        tuple(traj.get_segment_times()),
        traj.value(traj.start_time()).tobytes(),
        traj.value(traj.end_time()).tobytes(),
    )


# How long the player holds a trajectory's last value after its end, s.
_FOREVER = 1e9


def _Played(traj: PiecewisePolynomial) -> PiecewisePolynomial:
    """``traj`` as the sequencer's outputs read it: after its end, its last
    value with zero derivatives (a constant segment appended; the
    trajectory's own segments are copied unchanged)."""
    played = copy.copy(traj)
    end = traj.end_time()
    last = traj.value(end)
    played.ConcatenateInTime(
        PiecewisePolynomial.ZeroOrderHold(
            [end, end + _FOREVER], np.hstack([last, last])
        )
    )
    return played
