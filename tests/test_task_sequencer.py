"""TaskSequencer's phases and timing, with fixed inputs."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, EventStatus, LeafSystem
from pydrake.systems.primitives import LogVectorOutput, Multiplexer
from toy_task import N, ToyNominal

import incapability.systems.task_sequencer as mut
from incapability.systems.reaction_planning import AttemptPlan
from incapability.systems.task_sequencing import SequencerOptions

LIMITS = np.ones(N)


def _Plan(plan_id=1, repetition=1, fallback=False, shift=0.0):
    knots = np.array([[0.6, 0.0, 0, 0], [0.6, 0.1, 0, 0], [0.6, 0.3, 0, 0]])
    knots[:, 1] -= shift
    return AttemptPlan(
        plan_id=plan_id,
        repetition=repetition,
        success=not fallback,
        fallback=fallback,
        status="success" if not fallback else "injected failure",
        transition=np.zeros((0, N)),
        knots=knots if not fallback else np.zeros((0, N)),
    )


class _Harness:
    def __init__(self, options):
        self.dut = mut.TaskSequencer(
            nominal=ToyNominal(), velocity_limits=LIMITS, options=options
        )
        self.context = self.dut.CreateDefaultContext()
        self.simulator = Simulator(self.dut, self.context)
        self.Set(stuck=False, plan=AttemptPlan(), q=ToyNominal().q_s)

    def Set(self, *, stuck, plan, q):
        dut, context = self.dut, self.context
        dut.GetInputPort("stuck").FixValue(context, [float(stuck)])
        dut.GetInputPort("plan").FixValue(context, plan)
        dut.GetInputPort("robot_state").FixValue(context, np.r_[q, np.zeros(N)])

    def Phase(self):
        return self.dut.GetOutputPort("phase").Eval(self.context)

    def Run(self, until):
        self.simulator.AdvanceTo(until)

    def Log(self):
        return self.dut.sequencer_state(self.context).log


def test_starts_at_q_s_with_the_gripper_open():
    h = _Harness(SequencerOptions())
    x = h.dut.GetOutputPort("desired_state").Eval(h.context)
    np.testing.assert_allclose(
        x, np.r_[ToyNominal().q_s, np.zeros(N)], atol=1e-12
    )
    assert h.Phase() == "approach"


def test_capable_task_ends_in_hold_at_q_goal():
    h = _Harness(SequencerOptions())
    h.Run(20.0)
    assert [p.name for p in h.Log()] == ["approach", "task", "hold"]
    x = h.dut.GetOutputPort("desired_state").Eval(h.context)
    np.testing.assert_allclose(x[:N], ToyNominal().q_goal, atol=1e-12)


# A re-plan is made from the measured configuration, which lags the
# command by the tracking error: its ξ_0 is a few mrad behind where the
# rewind ended, along the attempt's own direction.
@pytest.mark.parametrize(
    "replan, shift", [(False, 0.0), (True, 0.0), (True, 0.004)]
)
def test_stuck_attempt_rewind_three_times_then_hold(replan, shift):
    h = _Harness(SequencerOptions(replan=replan))
    approach_end = h.dut.initial_trajectory().end_time()
    h.Run(approach_end + 0.1)
    assert h.Phase() == "task"
    q_stuck = np.array([0.6, 0.0, 0.01, 0.01])
    h.Set(stuck=True, plan=AttemptPlan(), q=q_stuck)
    h.Run(approach_end + 0.2)
    assert h.Phase() == "plan"
    # Holding where it is, with the gripper still commanded closed.
    x = h.dut.GetOutputPort("desired_state").Eval(h.context)
    np.testing.assert_allclose(x[:N], [0.6, 0.0, 0.0, 0.0])
    plan = _Plan()
    h.Set(stuck=True, plan=plan, q=q_stuck)
    for k in (2, 3):
        # Serve each re-plan request as the planner would.
        while h.dut.GetOutputPort("replan_request").Eval(h.context)[0] < k:
            h.Run(h.context.get_time() + 0.05)
            if h.Phase() == "hold":
                break
        if replan:
            plan = _Plan(plan_id=k, repetition=k, shift=shift * (k - 1))
            h.Set(stuck=True, plan=plan, q=q_stuck)
    h.Run(h.context.get_time() + 20.0)
    names = [p.name for p in h.Log()]
    assert names == [
        "approach", "task", "plan",
        "attempt_1", "rewind_1", "attempt_2", "rewind_2",
        "attempt_3", "rewind_3", "hold",
    ]  # fmt: skip
    log = {p.name: p for p in h.Log()}
    for k in (1, 2, 3):
        attempt = log[f"attempt_{k}"].end - log[f"attempt_{k}"].start
        rewind = log[f"rewind_{k}"].end - log[f"rewind_{k}"].start
        # Fast = 0.3 and moderate = 0.15 of the limits: twice as long.
        assert rewind / attempt == pytest.approx(2.0, rel=0.05)
    assert h.dut.GetOutputPort("replan_request").Eval(h.context)[0] == (
        3 if replan else 0
    )


class _Probe(LeafSystem):
    """Records, in a 1 ms discrete update (after the sequencer's
    unrestricted update at the same time, where a plant's step reads its
    actuation), the sequencer's Python outputs and its player's."""

    def __init__(self):
        LeafSystem.__init__(self)
        self.python = self.DeclareVectorInputPort("python", 3 * N)
        self.player = self.DeclareVectorInputPort("player", 3 * N)
        self.rows = []
        self.DeclareDiscreteState(1)
        self.DeclarePeriodicDiscreteUpdateEvent(1e-3, 0.0, self._Record)

    def _Record(self, context, state):
        self.rows.append(
            (
                context.get_time(),
                self.python.Eval(context).copy(),
                self.player.Eval(context).copy(),
            )
        )
        return EventStatus.DidNothing()


def test_the_player_plays_what_the_sequencer_outputs_at_every_step():
    """The C++ player (AddPlayer) gives the sequencer's desired state and
    acceleration exactly, at every plant step through every phase switch,
    even when a logger has read its output at that time before the switch
    (a player that cached its old trajectory's value would fail this)."""
    builder = DiagramBuilder()
    dut = builder.AddSystem(
        mut.TaskSequencer(
            nominal=ToyNominal(),
            velocity_limits=LIMITS,
            options=SequencerOptions(replan=False),
        )
    )
    state, acceleration = dut.AddPlayer(builder)
    probe = builder.AddSystem(_Probe())
    python = builder.AddSystem(Multiplexer([2 * N, N]))
    builder.Connect(
        dut.get_desired_state_output_port(), python.get_input_port(0)
    )
    builder.Connect(
        dut.get_desired_acceleration_output_port(), python.get_input_port(1)
    )
    player = builder.AddSystem(Multiplexer([2 * N, N]))
    builder.Connect(state, player.get_input_port(0))
    builder.Connect(acceleration, player.get_input_port(1))
    builder.Connect(python.get_output_port(), probe.python)
    builder.Connect(player.get_output_port(), probe.player)
    LogVectorOutput(player.get_output_port(), builder, 1e-3)
    for name in ("stuck", "plan", "robot_state"):
        builder.ExportInput(dut.GetInputPort(name), name)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    q_stuck = np.array([0.6, 0.0, 0.01, 0.01])

    def Set(stuck, plan, q):
        diagram.GetInputPort("stuck").FixValue(context, [float(stuck)])
        diagram.GetInputPort("plan").FixValue(context, plan)
        diagram.GetInputPort("robot_state").FixValue(
            context, np.r_[q, np.zeros(N)]
        )

    Set(False, AttemptPlan(), ToyNominal().q_s)
    approach_end = dut.initial_trajectory().end_time()
    simulator.AdvanceTo(approach_end + 0.1)
    Set(True, _Plan(), q_stuck)
    simulator.AdvanceTo(approach_end + 25.0)
    log = dut.sequencer_state(dut.GetMyContextFromRoot(context)).log
    assert [p.name for p in log][-2:] == ["rewind_3", "hold"]
    switches = {round(p.start, 6) for p in log}
    assert len(probe.rows) > 1000
    checked = set()
    for t, expected, played in probe.rows:
        np.testing.assert_array_equal(played, expected, err_msg=f"t = {t}")
        checked.add(round(t, 6))
    # Every phase switch was looked at, where a stale value would show.
    assert switches <= checked


def test_fallback_plays_the_repeated_failure_motion():
    h = _Harness(SequencerOptions())
    approach_end = h.dut.initial_trajectory().end_time()
    h.Run(approach_end + 0.1)
    q_stuck = np.array([0.6, 0.0, 0.0, 0.0])
    h.Set(stuck=True, plan=_Plan(fallback=True), q=q_stuck)
    h.Run(approach_end + 30.0)
    names = [p.name for p in h.Log()]
    assert names[3:] == [
        "rewind_1", "attempt_1", "rewind_2", "attempt_2",
        "rewind_3", "attempt_3", "hold",
    ]  # fmt: skip
    assert h.dut.sequencer_state(h.context).baseline
    # It holds at ξ_0 (here the measured configuration), gripper closed.
    x = h.dut.GetOutputPort("desired_state").Eval(h.context)
    np.testing.assert_allclose(x[:N], q_stuck, atol=1e-12)


def test_baseline_rewind_goes_back_along_the_approach():
    from incapability.systems.task_sequencing import BaselineRewindKnots

    nominal = ToyNominal()
    knots = BaselineRewindKnots(nominal, [0.6, 0.0, 0.01, 0.01])
    np.testing.assert_allclose(knots[0], [0.6, 0, 0, 0])
    np.testing.assert_allclose(knots[1], [0.6, 0, 0.04, 0.04])
    np.testing.assert_allclose(knots[2], nominal.q_f)
    np.testing.assert_allclose(knots[-1], nominal.q_pre)


def test_object_giving_way_resumes_the_task():
    h = _Harness(SequencerOptions())
    approach_end = h.dut.initial_trajectory().end_time()
    h.Run(approach_end + 0.1)
    q_stuck = np.array([0.6, 0.0, 0.0, 0.0])
    h.Set(stuck=True, plan=_Plan(), q=q_stuck)
    h.Run(approach_end + 1.0)
    assert h.Phase().startswith(("plan", "attempt", "rewind"))
    h.Set(stuck=False, plan=_Plan(), q=q_stuck)
    h.Run(h.context.get_time() + 10.0)
    assert h.Phase() == "resumed"
    x = h.dut.GetOutputPort("desired_state").Eval(h.context)
    np.testing.assert_allclose(x[:N], ToyNominal().q_goal, atol=1e-12)


def test_bad_options_are_named():
    with pytest.raises(ValueError, match="repetitions"):
        mut.TaskSequencer(
            nominal=ToyNominal(),
            velocity_limits=LIMITS,
            options=SequencerOptions(repetitions=0),
        )
    with pytest.raises(ValueError, match="repeated-failure"):
        mut.TaskSequencer(
            nominal=ToyNominal(),
            velocity_limits=LIMITS,
            options=SequencerOptions(baseline="shrug"),
        )
