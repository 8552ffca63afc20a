"""NextSequencerState, the sequencer's state machine, case by case and
without a Diagram."""

import dataclasses as dc

import numpy as np
import pytest

import incapability.systems.task_sequencing as mut
from incapability.systems.reaction_planning import AttemptPlan

N = 4  # A toy robot: two arm joints and two fingers.


def _Sequencing(**options):
    nominal = mut.NominalTask(
        q_s=np.array([0.0, 0.0, 0.04, 0.04]),
        q_pre=np.array([0.5, 0.0, 0.04, 0.04]),
        q_f=np.array([0.6, 0.0, 0.04, 0.04]),
        q_goal=np.array([0.8, 0.0, 0.0, 0.0]),
        fingers=[2, 3],
        gripper_open=0.04,
        gripper_command=0.0,
    )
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
    s = dc.replace(
        s,
        phase=phase,
        trajectory=mut.Hold(seq.nominal.Closed(seq.nominal.q_f), t - 1, 1.0),
        log=[mut.PhaseRecord(phase, t - 1)],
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
    assert adopted.phase == "plan" and adopted.next_phase == "attempt_1"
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
    assert adopted.baseline and adopted.next_phase == "rewind_1"
    t = adopted.trajectory.end_time()
    rewind = mut.NextSequencerState(adopted, _Inputs(t, stuck=True), seq)
    assert rewind.phase == "rewind_1"
    # Back to q_pre with the gripper open.
    np.testing.assert_allclose(
        mut.Commanded(rewind, rewind.trajectory.end_time()),
        seq.nominal.Opened(seq.nominal.q_pre),
    )
