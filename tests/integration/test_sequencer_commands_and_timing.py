"""TaskSequencer's command outputs and update timing: tests that kill the
surviving mutants of benchmarks/mutation.py."""

import dataclasses as dc

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator
from toy_task import N, ToyNominal

import incapability.systems.task_sequencer as mut
from incapability.systems.reaction_planning import AttemptPlan
from incapability.systems.task_sequencing import (
    SequencerOptions,
    TimeScaledPath,
)

LIMITS = np.ones(N)


def _Dut(**kwargs):
    dut = mut.TaskSequencer(
        nominal=kwargs.pop("nominal", ToyNominal()),
        velocity_limits=LIMITS,
        options=SequencerOptions(),
        **kwargs,
    )
    context = dut.CreateDefaultContext()
    dut.get_stuck_input_port().FixValue(context, [0.0])
    dut.get_plan_input_port().FixValue(context, AttemptPlan())
    dut.get_robot_state_input_port().FixValue(context, np.zeros(2 * N))
    return dut, context


def _WithTrajectory(dut, context, trajectory):
    state = dc.replace(dut.sequencer_state(context), trajectory=trajectory)
    context.SetAbstractState(0, state)


def _Outputs(dut, context, t):
    context.SetTime(t)
    x = dut.get_desired_state_output_port().Eval(context)
    a = dut.get_desired_acceleration_output_port().Eval(context)
    return x[:N], x[N:], a


def test_the_command_is_the_trajectory_and_its_derivatives():
    dut, context = _Dut()
    knots = [[0.0, 0.0, 0, 0], [0.3, 0.2, 0, 0], [0.5, -0.1, 0, 0]]
    path = TimeScaledPath(knots, LIMITS, 0.3, t0=1.0)
    _WithTrajectory(dut, context, path)
    start, end = path.start_time(), path.end_time()
    for t in (start, 0.7 * start + 0.3 * end, 0.5 * (start + end)):
        q, v, a = _Outputs(dut, context, t)
        np.testing.assert_allclose(q, path.value(t).ravel())
        # The velocity and acceleration by central differences (one-sided
        # at the start).
        h = 1e-5
        t0, t1 = max(t - h, start), t + h
        v_fd = (path.value(t1) - path.value(t0)).ravel() / (t1 - t0)
        np.testing.assert_allclose(v, v_fd, atol=1e-4)
        a_fd = (
            path.EvalDerivative(t1, 1) - path.EvalDerivative(t0, 1)
        ).ravel() / (t1 - t0)
        np.testing.assert_allclose(a, a_fd, atol=1e-3)
    # The spline starts at rest but accelerating.
    assert np.linalg.norm(_Outputs(dut, context, start)[2]) > 0.1


def test_before_and_after_the_trajectory_the_command_is_at_rest():
    dut, context = _Dut()
    knots = [[0.0, 0.0, 0, 0], [0.3, 0.2, 0, 0], [0.5, -0.1, 0, 0]]
    path = TimeScaledPath(knots, LIMITS, 0.3, t0=1.0)
    _WithTrajectory(dut, context, path)
    # Before the start: the first knot, at rest (the spline's own zero
    # start velocity), no acceleration.
    q, v, a = _Outputs(dut, context, 0.5)
    np.testing.assert_allclose(q, knots[0], atol=1e-12)
    np.testing.assert_allclose(v, 0, atol=1e-12)
    np.testing.assert_array_equal(a, 0)
    # From the end on: the last knot, exactly at rest.
    for t in (path.end_time(), path.end_time() + 1.0):
        q, v, a = _Outputs(dut, context, t)
        np.testing.assert_allclose(q, knots[-1], atol=1e-12)
        np.testing.assert_array_equal(v, 0)
        np.testing.assert_array_equal(a, 0)


def test_at_the_end_of_the_grasp_the_command_stops():
    # The approach ends with the gripper closing linearly: its velocity is
    # not zero just before the end, and is zero from the end on.
    dut, context = _Dut()
    end = dut.initial_trajectory().end_time()
    assert np.linalg.norm(_Outputs(dut, context, end - 0.01)[1]) > 0.01
    np.testing.assert_array_equal(_Outputs(dut, context, end)[1], 0)


def test_ports_have_the_documented_sizes():
    dut, _ = _Dut()
    assert dut.get_replan_request_output_port().size() == 1
    assert dut.get_stuck_input_port().size() == 1
    assert dut.get_desired_state_output_port().size() == 2 * N
    assert dut.get_desired_acceleration_output_port().size() == N


def test_updates_run_every_period_from_zero():
    # A short approach (q_s next to q_pre and q_f): the task begins at the
    # first update at or after the approach's end, on the grid k · 0.3 s.
    nominal = ToyNominal(
        q_s=np.array([0.58, 0.0, 0.04, 0.04]),
        q_pre=np.array([0.59, 0.0, 0.04, 0.04]),
    )
    dut, context = _Dut(nominal=nominal, period=0.3)
    end = dut.initial_trajectory().end_time()
    Simulator(dut, context).AdvanceTo(end + 0.35)
    log = dut.sequencer_state(context).log
    assert [r.name for r in log] == ["approach", "task"]
    first = np.ceil(end / 0.3 - 1e-9) * 0.3
    assert log[1].start == pytest.approx(first)


def test_a_stuck_input_of_one_half_is_not_stuck():
    # Stuck is read as > 0.5: at exactly 0.5 the task goes on.
    dut, context = _Dut()
    simulator = Simulator(dut, context)
    end = dut.initial_trajectory().end_time()
    simulator.AdvanceTo(end + 0.1)
    assert dut.get_phase_output_port().Eval(context) == "task"
    dut.get_stuck_input_port().FixValue(context, [0.5])
    simulator.AdvanceTo(end + 0.2)
    assert dut.get_phase_output_port().Eval(context) == "task"
    dut.get_stuck_input_port().FixValue(context, [1.0])
    simulator.AdvanceTo(end + 0.3)
    assert dut.get_phase_output_port().Eval(context) == "plan"
