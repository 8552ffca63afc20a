"""TaskSequencer: the trajectory source that plays the task and reaction."""

import copy
import dataclasses as dc

import numpy as np
from pydrake.common.value import Value
from pydrake.systems.framework import BasicVector, LeafSystem
from pydrake.trajectories import PiecewisePolynomial

from incapability.systems.reaction_planning import AttemptPlan
from incapability.systems.task_sequencing import (
    BaselineRewindKnots,
    NominalTask,
    PhaseRecord,
    SequencerOptions,
    ValidateSequencerOptions,
)
from incapability.systems.timing import Hold, TimeScaledPath


@dc.dataclass
class SequencerState:
    """The sequencer's abstract state."""

    phase: str
    # The current command, in absolute time.
    trajectory: PiecewisePolynomial
    # Repetition k of attempt_k / rewind_k (0 before the first).
    repetition: int = 0
    # The plan being played and its knots (None before any).
    plan: AttemptPlan | None = None
    knots: np.ndarray | None = None
    # What the sequencer asks the planner for (a repetition number).
    replan_request: int = 0
    # Phase to start when the current trajectory ends (after a transition).
    next_phase: str | None = None
    # Whether the reaction plays the repeated-failure baseline.
    baseline: bool = False
    log: list[PhaseRecord] = dc.field(default_factory=list)


class TaskSequencer(LeafSystem):
    """Outputs the robot's desired state: the nominal task, then the
    reaction to its failure (``incapability.systems.task_sequencing``).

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
    sequencer needs a plan for.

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
        self._nominal = nominal
        self._limits = np.asarray(velocity_limits, dtype=float)
        self._options = options or SequencerOptions()
        ValidateSequencerOptions(self._options)
        n = len(nominal.q_s)
        self._n = n
        self._plan_port = self.DeclareAbstractInputPort(
            "plan", Value(AttemptPlan())
        )
        self._stuck_port = self.DeclareVectorInputPort("stuck", 1)
        self._robot_state_port = self.DeclareVectorInputPort(
            "robot_state", 2 * n
        )
        self._state_index = self.DeclareAbstractState(
            Value(self._InitialState())
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._Update)
        prerequisites = {self.abstract_state_ticket(self._state_index)}
        self.DeclareVectorOutputPort(
            "desired_state",
            2 * n,
            self._CalcDesiredState,
            prerequisites_of_calc=prerequisites | {self.time_ticket()},
        )
        self.DeclareVectorOutputPort(
            "desired_acceleration",
            n,
            self._CalcDesiredAcceleration,
            prerequisites_of_calc=prerequisites | {self.time_ticket()},
        )
        self.DeclareVectorOutputPort(
            "replan_request",
            1,
            self._CalcReplanRequest,
            prerequisites_of_calc=prerequisites,
        )
        self.DeclareAbstractOutputPort(
            "phase",
            lambda: Value(""),
            self._CalcPhase,
            prerequisites_of_calc=prerequisites,
        )

    # --- Trajectories -----------------------------------------------------

    def _Path(self, knots, speed: str, t0: float):
        return TimeScaledPath(
            knots,
            self._limits,
            self._options.speeds.fraction(speed),
            t0=t0,
            min_duration=self._options.min_duration,
        )

    def _InitialState(self) -> SequencerState:
        n = self._nominal
        q_s = n.Opened(n.q_s)
        approach = self._Path(
            [q_s, n.Opened(n.q_pre), n.Opened(n.q_f)], "moderate", 0.0
        )
        t = approach.end_time()
        close = PiecewisePolynomial.FirstOrderHold(
            [t, t + self._options.grasp_time],
            np.stack([n.Opened(n.q_f), n.Closed(n.q_f)], axis=1),
        )
        approach.ConcatenateInTime(close)
        return SequencerState(
            phase="approach",
            trajectory=approach,
            log=[PhaseRecord("approach", 0.0)],
        )

    def initial_trajectory(self) -> PiecewisePolynomial:
        """The approach (q_s → q_pre → q_f, then the gripper closes)."""
        return self._InitialState().trajectory

    # --- Ports ------------------------------------------------------------

    def sequencer_state(self, context) -> SequencerState:
        return context.get_abstract_state(self._state_index).get_value()

    def _CalcDesiredState(self, context, output: BasicVector):
        traj = self.sequencer_state(context).trajectory
        t = min(max(context.get_time(), traj.start_time()), traj.end_time())
        q = traj.value(t).ravel()
        v = traj.EvalDerivative(t, 1).ravel()
        if context.get_time() >= traj.end_time():
            v = np.zeros_like(v)
        output.SetFromVector(np.concatenate([q, v]))

    def _CalcDesiredAcceleration(self, context, output: BasicVector):
        traj = self.sequencer_state(context).trajectory
        t = context.get_time()
        if t < traj.start_time() or t >= traj.end_time():
            output.SetFromVector(np.zeros(self._n))
        else:
            output.SetFromVector(traj.EvalDerivative(t, 2).ravel())

    def _CalcReplanRequest(self, context, output: BasicVector):
        output.SetAtIndex(0, self.sequencer_state(context).replan_request)

    def _CalcPhase(self, context, output):
        output.set_value(self.sequencer_state(context).phase)

    # --- Switching --------------------------------------------------------

    def _Enter(self, s: SequencerState, phase: str, trajectory, t: float):
        s.log[-1].end = t
        s.log.append(PhaseRecord(phase, t))
        s.phase = phase
        s.trajectory = trajectory

    def _Commanded(self, s: SequencerState, t: float) -> np.ndarray:
        traj = s.trajectory
        return traj.value(
            min(max(t, traj.start_time()), traj.end_time())
        ).ravel()

    def _Knots(self, knots) -> np.ndarray:
        """Plan knots with the gripper commanded closed (the planner keeps
        the fingers where they were measured)."""
        return np.array([self._nominal.Closed(q) for q in knots]).reshape(
            -1, self._n
        )

    def _StartAttempt(self, s, k, t):
        # From wherever the command is (ξ_0, or the previous ξ_0 when a
        # re-plan moved it by the tracking error) into the attempt.
        if s.baseline:
            knots = BaselineRewindKnots(self._nominal, s.knots[0])[::-1]
        else:
            knots = s.knots
        knots = np.vstack([self._Commanded(s, t)[None, :], knots])
        s.repetition = k
        self._Enter(
            s,
            f"attempt_{k}",
            self._Path(knots, self._options.attempt_speed, t),
            t,
        )

    def _StartRewind(self, s, k, t):
        if s.baseline:
            knots = BaselineRewindKnots(self._nominal, s.knots[0])
        else:
            knots = s.knots[::-1]
        knots = np.vstack([self._Commanded(s, t)[None, :], knots])
        s.repetition = k
        self._Enter(
            s,
            f"rewind_{k}",
            self._Path(knots, self._options.rewind_speed, t),
            t,
        )

    def _Resume(self, s, q_measured, t):
        n = self._nominal
        knots = [n.Closed(q_measured), n.Closed(n.q_goal)]
        self._Enter(s, "resumed", self._Path(knots, "moderate", t), t)

    def _Update(self, context, state):
        s = copy.copy(self.sequencer_state(context))
        s.log = [copy.copy(r) for r in s.log]
        t = context.get_time()
        stuck = self._stuck_port.Eval(context)[0] > 0.5
        plan = self._plan_port.Eval(context)
        q = self._robot_state_port.Eval(context)[: self._n]
        ended = t >= s.trajectory.end_time()
        reacting = s.phase == "plan" or s.phase.startswith(
            ("attempt", "rewind")
        )
        n, o = self._nominal, self._options
        if s.phase == "approach" and ended:
            task = self._Path(
                [n.Closed(n.q_f), n.Closed(n.q_goal)], "moderate", t
            )
            self._Enter(s, "task", task, t)
        elif s.phase == "task" and stuck:
            # Stop pushing: hold where the robot is, gripper still closed.
            self._Enter(s, "plan", Hold(n.Closed(q), t), t)
        elif s.phase == "task" and ended:
            self._Enter(s, "hold", Hold(n.Closed(n.q_goal), t), t)
        elif (reacting or s.phase == "hold") and not stuck and s.plan:
            # The object gave way: abandon the attempt, resume the task.
            self._Resume(s, q, t)
        elif s.phase == "plan" and s.next_phase is None:
            if plan.plan_id > 0:
                s.plan = plan
                s.baseline = plan.fallback or o.baseline is not None
                s.knots = self._Knots(
                    np.array([q]) if plan.fallback else plan.knots
                )
                # Move to ξ_0 (through the plan's transition, if any) within
                # the plan phase; the first attempt (or, for the baseline,
                # the first rewind) then starts exactly at ξ_0.
                transition = (
                    np.zeros((0, self._n))
                    if plan.fallback
                    else self._Knots(plan.transition.reshape(-1, self._n))
                )
                knots = np.vstack(
                    [self._Commanded(s, t)[None, :], transition, s.knots[:1]]
                )
                s.trajectory = self._Path(knots, "moderate", t)
                s.next_phase = "rewind_1" if s.baseline else "attempt_1"
        elif s.phase == "plan" and ended:
            start = self._StartRewind if s.baseline else self._StartAttempt
            s.next_phase = None
            start(s, 1, t)
        elif s.phase.startswith("attempt") and ended:
            if not s.baseline:
                self._StartRewind(s, s.repetition, t)
            elif s.repetition < o.repetitions:
                self._StartRewind(s, s.repetition + 1, t)
            else:
                self._Enter(s, "hold", Hold(self._Commanded(s, t), t), t)
        elif s.phase.startswith("rewind") and ended:
            k = s.repetition
            if s.baseline:
                self._StartAttempt(s, k, t)
            elif k >= o.repetitions:
                self._Enter(s, "hold", Hold(self._Commanded(s, t), t), t)
            elif not o.replan:
                self._StartAttempt(s, k + 1, t)
            elif s.replan_request < k + 1:
                s.replan_request = k + 1
            elif plan.repetition == k + 1:
                if plan.success:
                    s.plan, s.knots = plan, self._Knots(plan.knots)
                self._StartAttempt(s, k + 1, t)
        state.get_mutable_abstract_state(self._state_index).set_value(s)
