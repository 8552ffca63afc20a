"""NextSequencerState, the sequencer's state machine, case by case and
without a Diagram."""

import dataclasses as dc

import numpy as np
import pytest
from toy_task import N, ToyNominal

import incapability.systems.task_sequencing as mut
from incapability.systems.reaction_planning import AttemptPlan


def _Sequencing(**options):
    nominal = ToyNominal()
    return mut.Sequencing(nominal, np.ones(N), mut.SequencerOptions(**options))


KNOTS = np.array([[0.6, 0.0, 0, 0], [0.6, 0.1, 0, 0], [0.6, 0.3, 0, 0]])


def _Plan(plan_id=1, repetition=1, *, success=True, knots=KNOTS):
    return AttemptPlan(
        plan_id=plan_id,
        repetition=repetition,
        success=success,
        fallback=not success,
        status="success" if success else "injected failure",
        transition=np.zeros((0, N)),
        knots=knots if success else np.zeros((0, N)),
    )


def _Inputs(t, *, stuck=False, plan=None, q=None):
    return mut.SequencerInputs(
        time=t,
        stuck=stuck,
        plan=plan or AttemptPlan(),
        q=np.array([0.6, 0.0, 0.0, 0.0]) if q is None else q,
    )


def _State(seq, phase, t, **fields):
    """A state in ``phase`` whose trajectory ends at t (so it has ended)."""
    s = seq.InitialState()
    record = mut.PhaseRecord.FromName(phase, t - 1)
    fields.setdefault("repetition", record.repetition)
    s = dc.replace(
        s,
        kind=record.kind,
        trajectory=mut.Hold(seq.nominal.Closed(seq.nominal.q_f), t - 1, 1.0),
        log=[record],
        **fields,
    )
    return s


def test_the_approach_ends_in_the_task():
    seq = _Sequencing()
    s = seq.InitialState()
    assert s.phase == "approach"
    end = s.trajectory.end_time()
    assert mut.NextSequencerState(s, _Inputs(end - 0.01), seq).phase == (
        "approach"
    )
    after = mut.NextSequencerState(s, _Inputs(end), seq)
    assert after.phase == "task"
    assert [r.name for r in after.log] == ["approach", "task"]
    assert after.log[0].end == end
    # The argument is not changed.
    assert s.phase == "approach" and len(s.log) == 1


def test_stuck_in_the_task_holds_and_plans():
    seq = _Sequencing()
    s = _State(seq, "task", 10.0)
    q = np.array([0.65, 0.0, 0.01, 0.01])
    after = mut.NextSequencerState(s, _Inputs(5.0, stuck=True, q=q), seq)
    assert after.phase == "plan"
    # It holds where the robot is, with the gripper commanded closed.
    np.testing.assert_allclose(mut.Commanded(after, 7.0), [0.65, 0.0, 0.0, 0.0])


def test_a_task_that_ends_unstuck_holds_and_a_late_detection_plans():
    seq = _Sequencing()
    held = mut.NextSequencerState(_State(seq, "task", 5.0), _Inputs(5.0), seq)
    assert held.phase == "hold"
    # The detector may notice after the command has arrived.
    late = mut.NextSequencerState(held, _Inputs(5.5, stuck=True), seq)
    assert late.phase == "plan"


def test_the_plan_is_adopted_then_attempted_from_xi_0():
    seq = _Sequencing()
    s = _State(seq, "plan", 5.0)
    waiting = mut.NextSequencerState(s, _Inputs(5.0, stuck=True), seq)
    assert waiting.phase == "plan" and waiting.plan is None
    adopted = mut.NextSequencerState(
        waiting, _Inputs(5.1, stuck=True, plan=_Plan()), seq
    )
    assert adopted.phase == "plan" and adopted.next_phase is mut.Phase.ATTEMPT
    np.testing.assert_allclose(
        mut.Commanded(adopted, 100.0), seq.nominal.Closed(KNOTS[0])
    )
    t = adopted.trajectory.end_time()
    attempt = mut.NextSequencerState(adopted, _Inputs(t, stuck=True), seq)
    assert attempt.phase == "attempt_1" and attempt.repetition == 1
    np.testing.assert_allclose(
        mut.Commanded(attempt, attempt.trajectory.end_time()),
        seq.nominal.Closed(KNOTS[-1]),
    )


def test_attempts_alternate_with_rewinds_and_ask_for_re_plans():
    seq = _Sequencing(repetitions=2)
    s = _State(seq, "attempt_1", 8.0, plan=_Plan(), knots=KNOTS, repetition=1)
    rewind = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    assert rewind.phase == "rewind_1"
    np.testing.assert_allclose(
        mut.Commanded(rewind, rewind.trajectory.end_time()),
        KNOTS[0],
        atol=1e-12,
    )
    t = rewind.trajectory.end_time()
    asked = mut.NextSequencerState(rewind, _Inputs(t, stuck=True), seq)
    assert asked.phase == "rewind_1" and asked.replan_request == 2
    # The first plan (repetition 1) is not the answer: it keeps waiting.
    still = mut.NextSequencerState(
        asked, _Inputs(t + 0.1, stuck=True, plan=_Plan()), seq
    )
    assert still.phase == "rewind_1"
    replan = _Plan(2, 2, knots=KNOTS * [1, 2, 1, 1])
    attempt = mut.NextSequencerState(
        still, _Inputs(t + 0.2, stuck=True, plan=replan), seq
    )
    assert attempt.phase == "attempt_2"
    np.testing.assert_allclose(attempt.knots, KNOTS * [1, 2, 1, 1])


def test_a_failed_re_plan_keeps_the_previous_knots():
    """Adopting a failed re-plan's empty knots would make attempts 2 and 3
    stand still while the phase names stay right."""
    seq = _Sequencing()
    s = _State(
        seq,
        "rewind_1",
        8.0,
        plan=_Plan(),
        knots=KNOTS,
        repetition=1,
        replan_request=2,
    )
    failed = _Plan(2, 2, success=False)
    attempt = mut.NextSequencerState(
        s, _Inputs(8.0, stuck=True, plan=failed), seq
    )
    assert attempt.phase == "attempt_2"
    np.testing.assert_array_equal(attempt.knots, KNOTS)
    end = attempt.trajectory.end_time()
    np.testing.assert_allclose(mut.Commanded(attempt, end), KNOTS[-1])


def test_the_last_rewind_holds():
    seq = _Sequencing(repetitions=3)
    s = _State(seq, "rewind_3", 8.0, plan=_Plan(), knots=KNOTS, repetition=3)
    assert mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq).phase == (
        "hold"
    )


@pytest.mark.parametrize("phase", ["plan", "attempt_2", "rewind_1", "hold"])
def test_giving_way_resumes_the_task(phase):
    seq = _Sequencing()
    s = _State(seq, phase, 20.0, plan=_Plan(), knots=KNOTS, repetition=1)
    after = mut.NextSequencerState(s, _Inputs(9.0, stuck=False), seq)
    assert after.phase == "resumed"
    np.testing.assert_allclose(
        mut.Commanded(after, after.trajectory.end_time()),
        seq.nominal.Closed(seq.nominal.q_goal),
    )


def test_the_baseline_rewinds_first_along_the_approach():
    seq = _Sequencing(baseline="repeated-failure")
    s = _State(seq, "plan", 5.0)
    adopted = mut.NextSequencerState(
        s, _Inputs(5.0, stuck=True, plan=_Plan()), seq
    )
    assert adopted.baseline and adopted.next_phase is mut.Phase.REWIND
    t = adopted.trajectory.end_time()
    rewind = mut.NextSequencerState(adopted, _Inputs(t, stuck=True), seq)
    assert rewind.phase == "rewind_1"
    # Back to q_pre with the gripper open.
    np.testing.assert_allclose(
        mut.Commanded(rewind, rewind.trajectory.end_time()),
        seq.nominal.Opened(seq.nominal.q_pre),
    )


def test_coupled_fingers_follow_their_driver():
    # A follower finger q[3] = −2 q[2] + 0.1 (a mimic joint).
    nominal = dc.replace(
        _Sequencing().nominal, fingers=[2], mimics=[(3, 2, -2.0, 0.1)]
    )
    q = np.array([0.6, 0.1, 0.5, 0.5])
    np.testing.assert_allclose(nominal.Closed(q), [0.6, 0.1, 0.0, 0.1])
    np.testing.assert_allclose(nominal.Opened(q), [0.6, 0.1, 0.04, 0.02])
    # The argument is not changed.
    np.testing.assert_array_equal(q, [0.6, 0.1, 0.5, 0.5])


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("repetitions", 0, "repetitions: expected at least 1, got 0"),
        ("attempt_speed", "brisk", "unknown speed 'brisk'"),
        ("rewind_speed", "brisk", "unknown speed 'brisk'"),
        ("baseline", "repeated", "unknown baseline 'repeated'"),
    ],
)
def test_bad_options_are_named(field, value, message):
    with pytest.raises(mut.InputError, match=message):
        mut.ValidateSequencerOptions(mut.SequencerOptions(**{field: value}))


@pytest.mark.parametrize("name", ["slow", "moderate", "fast"])
@pytest.mark.parametrize("value", [0.0, -0.1, 1.01])
def test_speeds_are_fractions_of_the_limits(name, value):
    speeds = dc.replace(mut.SpeedSettings(), **{name: value})
    with pytest.raises(mut.InputError, match=f"speeds.{name}: expected"):
        mut.ValidateSequencerOptions(mut.SequencerOptions(speeds=speeds))


def test_the_edge_of_valid_options_is_accepted():
    speeds = mut.SpeedSettings(slow=1e-3, moderate=1.0, fast=1.0)
    for options in (
        mut.SequencerOptions(),
        mut.SequencerOptions(repetitions=1, speeds=speeds),
        mut.SequencerOptions(baseline="repeated-failure", rewind_speed="slow"),
    ):
        mut.ValidateSequencerOptions(options)


def test_by_default_three_attempts_then_a_hold():
    """The paper's N = 3: after rewind_2 the sequencer asks for the re-plan
    of repetition 3; after rewind_3 it holds."""
    seq = _Sequencing()
    fields = dict(plan=_Plan(), knots=KNOTS, replan_request=2)
    s = _State(seq, "rewind_2", 8.0, repetition=2, **fields)
    asked = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    assert asked.phase == "rewind_2" and asked.replan_request == 3
    attempt = mut.NextSequencerState(
        asked, _Inputs(8.1, stuck=True, plan=_Plan(3, 3)), seq
    )
    assert (attempt.phase, attempt.repetition) == ("attempt_3", 3)
    s = _State(
        seq, "rewind_3", 8.0, repetition=3, **dict(fields, replan_request=3)
    )
    assert mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq).phase == (
        "hold"
    )


def test_only_the_re_plan_of_the_next_repetition_is_played():
    seq = _Sequencing()
    s = _State(
        seq,
        "rewind_1",
        8.0,
        plan=_Plan(),
        knots=KNOTS,
        repetition=1,
        replan_request=2,
    )
    # A plan for repetition 3 does not answer the request for 2.
    after = mut.NextSequencerState(
        s, _Inputs(8.0, stuck=True, plan=_Plan(3, 3)), seq
    )
    assert after.phase == "rewind_1"


def test_without_re_planning_the_next_attempt_follows_the_rewind():
    seq = _Sequencing(replan=False)
    s = _State(seq, "rewind_1", 8.0, plan=_Plan(), knots=KNOTS, repetition=1)
    after = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    assert (after.phase, after.repetition) == ("attempt_2", 2)
    assert after.replan_request == 0
    np.testing.assert_array_equal(after.knots, KNOTS)


def test_the_baseline_attempts_n_times_then_holds():
    """Baseline: rewind_k → attempt_k → rewind_{k+1} …, attempt_N → hold."""
    seq = _Sequencing(baseline="repeated-failure", repetitions=3)
    fields = dict(plan=_Plan(), knots=KNOTS, baseline=True)
    s = _State(seq, "attempt_1", 8.0, repetition=1, **fields)
    after = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    assert (after.phase, after.repetition) == ("rewind_2", 2)
    s = _State(seq, "attempt_3", 8.0, repetition=3, **fields)
    after = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    assert after.phase == "hold"


def test_a_failed_first_plan_falls_back_from_where_the_robot_is():
    """No plan at all: the baseline from the measured configuration, with
    no transition (in particular, not through q = 0)."""
    seq = _Sequencing()
    s = _State(seq, "plan", 5.0)
    q = np.array([0.62, 0.05, 0.01, 0.01])
    adopted = mut.NextSequencerState(
        s, _Inputs(5.0, stuck=True, q=q, plan=_Plan(success=False)), seq
    )
    assert adopted.baseline and adopted.next_phase is mut.Phase.REWIND
    xi_0 = seq.nominal.Closed(q)
    np.testing.assert_allclose(adopted.knots, [xi_0])
    start = mut.Commanded(s, 5.0)
    # From the held command straight to ξ_0: every point of the motion
    # lies between the two.
    traj = adopted.trajectory
    for t in np.linspace(traj.start_time(), traj.end_time(), 50):
        point = traj.value(t).ravel()
        low, high = np.minimum(start, xi_0), np.maximum(start, xi_0)
        assert np.all(point >= low - 1e-9) and np.all(point <= high + 1e-9)


def test_the_baseline_returns_to_xi_0_after_each_rewind():
    seq = _Sequencing(baseline="repeated-failure")
    fields = dict(plan=_Plan(), knots=KNOTS, baseline=True)
    s = _State(seq, "rewind_2", 8.0, repetition=2, **fields)
    after = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    assert (after.phase, after.repetition) == ("attempt_2", 2)
    # Along the approach, back to ξ_0 with the gripper closed.
    end = after.trajectory.end_time()
    # (atol: the retimed cubic's ends are exact up to rounding.)
    np.testing.assert_allclose(
        mut.Commanded(after, end), seq.nominal.Closed(KNOTS[0]), atol=1e-12
    )
    np.testing.assert_allclose(
        after.trajectory.value(after.trajectory.get_segment_times()[2]).ravel(),
        seq.nominal.Opened(seq.nominal.q_f),
    )


def test_resumed_is_final():
    """Once resumed, later updates (also after the motion ended) neither
    restart the motion nor change the phase."""
    seq = _Sequencing()
    s = _State(seq, "attempt_2", 20.0, plan=_Plan(), knots=KNOTS, repetition=2)
    resumed = mut.NextSequencerState(s, _Inputs(9.0, stuck=False), seq)
    assert resumed.phase == "resumed"
    end = resumed.trajectory.end_time()
    for t in (9.5, end, end + 1.0):
        after = mut.NextSequencerState(resumed, _Inputs(t, q=KNOTS[1]), seq)
        assert after.phase == "resumed"
        assert after.trajectory is resumed.trajectory
        assert len(after.log) == len(resumed.log)
        assert after.replan_request == resumed.replan_request


def test_the_log_chains_the_phases():
    seq = _Sequencing()
    s = seq.InitialState()
    assert s.log == [mut.PhaseRecord(mut.Phase.APPROACH, 0.0)]
    t1 = s.trajectory.end_time()
    s = mut.NextSequencerState(s, _Inputs(t1), seq)
    s = mut.NextSequencerState(s, _Inputs(t1 + 0.3, stuck=True), seq)
    assert [(r.name, r.start, r.end) for r in s.log] == [
        ("approach", 0.0, t1),
        ("task", t1, t1 + 0.3),
        ("plan", t1 + 0.3, None),
    ]


def test_the_approach_starts_at_zero_and_ends_with_the_grasp():
    seq = _Sequencing()
    n = seq.nominal
    traj = seq.InitialState().trajectory
    assert traj.start_time() == 0.0
    np.testing.assert_allclose(traj.value(0.0).ravel(), n.Opened(n.q_s))
    # The gripper closes at q_f during the last grasp_time = 0.5 s.
    end = traj.end_time()
    np.testing.assert_allclose(traj.value(end - 0.5).ravel(), n.Opened(n.q_f))
    np.testing.assert_allclose(traj.value(end).ravel(), n.Closed(n.q_f))
    assert mut.SequencerOptions().grasp_time == 0.5


def test_the_attempt_is_fast_and_its_rewind_moderate():
    # The same knots at Fast (0.3) and Moderate (0.15): the rewind takes
    # twice as long as the attempt.
    seq = _Sequencing()
    s = _State(
        seq,
        "plan",
        5.0,
        plan=_Plan(),
        knots=KNOTS,
        next_phase=mut.Phase.ATTEMPT,
    )
    s = dc.replace(s, trajectory=mut.Hold(seq.nominal.Closed(KNOTS[0]), 4, 1))
    attempt = mut.NextSequencerState(s, _Inputs(5.0, stuck=True), seq)
    assert attempt.phase == "attempt_1"
    t = attempt.trajectory.end_time()
    rewind = mut.NextSequencerState(attempt, _Inputs(t, stuck=True), seq)
    assert rewind.phase == "rewind_1"
    duration = [
        x.trajectory.end_time() - x.trajectory.start_time()
        for x in (attempt, rewind)
    ]
    assert duration[1] == pytest.approx(2 * duration[0])
    # The rewind retraces the attempt's knots backwards.
    traj = rewind.trajectory
    values = [traj.value(t).ravel() for t in traj.get_segment_times()]
    np.testing.assert_allclose(values, KNOTS[::-1], atol=1e-12)


def test_the_move_to_xi_0_goes_through_the_plans_transition():
    seq = _Sequencing()
    s = _State(seq, "plan", 5.0)
    via = np.array([0.7, 0.2, 0.0, 0.0])
    knots = KNOTS + [0.0, 0.1, 0.0, 0.0]  # ξ_0 away from the command
    plan = dc.replace(_Plan(knots=knots), transition=via[None, :])
    adopted = mut.NextSequencerState(
        s, _Inputs(5.0, stuck=True, plan=plan), seq
    )
    traj = adopted.trajectory
    values = [traj.value(t).ravel() for t in traj.get_segment_times()]
    np.testing.assert_allclose(
        values, [seq.nominal.Closed(seq.nominal.q_f), via, knots[0]]
    )


def test_the_shortest_motion_takes_0_2_s():
    # SequencerOptions.min_duration: a 1 mm motion still takes 0.2 s.
    seq = _Sequencing()
    q = seq.nominal.Closed(seq.nominal.q_f)
    path = seq.Path([q, q + [1e-3, 0, 0, 0]], "fast", 3.0)
    assert (path.start_time(), path.end_time()) == (3.0, pytest.approx(3.2))


def test_the_baseline_has_the_attempts_timing():
    """Sec. 7: the repeated failure's rewind lasts as long as the
    attempt's (moderate) rewind and its return as long as the (fast)
    attempt, when the velocity limits allow."""
    seq = _Sequencing(baseline="repeated-failure")
    fields = dict(plan=_Plan(), knots=KNOTS, baseline=True)
    expressive = _Sequencing()
    s = _State(seq, "attempt_1", 8.0, repetition=1, **fields)
    rewind = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    assert rewind.phase == "rewind_2"
    want = expressive.Path(KNOTS[::-1], "moderate", 0.0).end_time()
    got = rewind.trajectory.end_time() - rewind.trajectory.start_time()
    assert got == pytest.approx(want, rel=1e-6)
    s = _State(seq, "rewind_2", 8.0, repetition=2, **fields)
    back = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    assert back.phase == "attempt_2"
    want = expressive.Path(KNOTS, "fast", 0.0).end_time()
    got = back.trajectory.end_time() - back.trajectory.start_time()
    assert got == pytest.approx(want, rel=1e-6)
    # Never faster than the limits: a tiny attempt does not rush the
    # baseline's longer motion.
    tiny = KNOTS[:1] + np.array([[0, 0, 0, 0], [0, 1e-4, 0, 0]])
    s = _State(
        seq,
        "rewind_2",
        8.0,
        repetition=2,
        plan=_Plan(),
        knots=tiny,
        baseline=True,
    )
    back = mut.NextSequencerState(s, _Inputs(8.0, stuck=True), seq)
    limits = np.asarray(seq._limits)
    rate = back.trajectory.derivative(1)
    times = np.linspace(
        back.trajectory.start_time(), back.trajectory.end_time(), 200
    )
    peak = max(np.max(np.abs(rate.value(x).ravel()) / limits) for x in times)
    assert peak <= 1.0 + 1e-6
