"""The Lock: its force law by hand, its parameters, and its release."""

import math

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

import incapability.systems.lock as mut
from incapability.models import InputError


def _Parameters(**kwargs):
    values = dict(holding=100.0, stiffness=1e4, damping=50.0)
    values.update(kwargs)
    return mut.LockParameters(**values)


def test_force_by_hand():
    p = _Parameters()
    # −K q − D v = −1e4 · 0.002 − 50 · 0.1 = −25.
    assert mut.LockForce(0.002, 0.1, p) == pytest.approx(-25.0)
    # Saturated at the holding strength, both ways.
    assert mut.LockForce(0.05, 0.0, p) == -100.0
    assert mut.LockForce(-0.05, 0.0, p) == 100.0
    assert mut.LockForce(0.0, 0.0, _Parameters(q_locked=0.001)) == (
        pytest.approx(10.0)
    )


def test_parameters_from_holding_strength_and_inertia():
    # K = 50 / 0.01 = 5000; ω dt = 0.5 needs I = K (dt / 0.5)² = 0.02.
    p, added = mut.LockParametersFor(
        holding=50.0,
        deflection=0.01,
        inertia=0.005,
        time_step=1e-3,
        engaged=True,
    )
    assert p.stiffness == pytest.approx(5000.0)
    assert added == pytest.approx(0.015)
    assert p.damping == pytest.approx(2 * 0.5 * math.sqrt(5000.0 * 0.02))
    # A heavy object needs no added inertia.
    _, added = mut.LockParametersFor(
        holding=50.0,
        deflection=0.01,
        inertia=1.0,
        time_step=1e-3,
        engaged=True,
    )
    assert added == 0.0


@pytest.mark.parametrize(
    "field, value",
    [("holding", 0.0), ("deflection", math.nan), ("time_step", -1.0)],
)
def test_bad_parameters_are_named(field, value):
    kwargs = dict(
        holding=50.0,
        deflection=0.01,
        inertia=0.005,
        time_step=1e-3,
        engaged=True,
    )
    kwargs[field] = value
    with pytest.raises(InputError, match=field):
        mut.LockParametersFor(**kwargs)
    kwargs[field] = {"holding": 50.0, "deflection": 0.01}.get(field, 1e-3)
    with pytest.raises(InputError, match="give-way"):
        mut.LockParametersFor(**kwargs, give_way_time=-5.0)


def _Output(dut, context):
    return (
        dut.get_actuation_output_port().Eval(context)[0],
        dut.get_engaged_output_port().Eval(context)[0],
    )


def test_ports_hold_then_release_at_the_give_way_time():
    dut = mut.Lock(parameters=_Parameters(give_way_time=0.5))
    context = dut.CreateDefaultContext()
    dut.get_joint_state_input_port().FixValue(context, [0.002, 0.1])
    assert _Output(dut, context) == (pytest.approx(-25.0), 1.0)
    assert dut.ReleaseTime(context) is None
    simulator = Simulator(dut, context)
    simulator.AdvanceTo(0.6)
    assert _Output(dut, context) == (0.0, 0.0)
    assert dut.ReleaseTime(context) == pytest.approx(0.5)


def test_release_port_releases_and_stays_released():
    dut = mut.Lock(parameters=_Parameters())
    context = dut.CreateDefaultContext()
    dut.get_joint_state_input_port().FixValue(context, [0.002, 0.0])
    release = dut.get_release_input_port().FixValue(context, [0.0])
    simulator = Simulator(dut, context)
    simulator.AdvanceTo(0.2)
    assert _Output(dut, context)[1] == 1.0
    release.GetMutableData().set_value(np.array([1.0]))
    simulator.AdvanceTo(0.3)
    assert _Output(dut, context) == (0.0, 0.0)
    t_released = dut.ReleaseTime(context)
    assert 0.2 <= t_released <= 0.21
    # Latched: asking again (or no longer asking) changes nothing.
    release.GetMutableData().set_value(np.array([0.0]))
    simulator.AdvanceTo(0.5)
    assert _Output(dut, context)[1] == 0.0
    assert dut.ReleaseTime(context) == t_released


def test_an_unlocked_object_is_never_held():
    dut = mut.Lock(parameters=_Parameters(engaged=False))
    context = dut.CreateDefaultContext()
    dut.get_joint_state_input_port().FixValue(context, [0.01, 0.0])
    assert _Output(dut, context) == (0.0, 0.0)
    assert dut.ReleaseTime(context) is None


def test_ports_are_scalars():
    # The actuation feeds a one-joint actuator; engaged is a single flag.
    dut = mut.Lock(parameters=_Parameters())
    assert dut.get_actuation_output_port().size() == 1
    assert dut.get_engaged_output_port().size() == 1
    assert dut.get_joint_state_input_port().size() == 2
    assert dut.get_release_input_port().size() == 1


def test_release_needs_more_than_half():
    dut = mut.Lock(parameters=_Parameters())
    context = dut.CreateDefaultContext()
    dut.get_joint_state_input_port().FixValue(context, [0.0, 0.0])
    dut.get_release_input_port().FixValue(context, [0.5])
    Simulator(dut, context).AdvanceTo(0.1)
    assert _Output(dut, context)[1] == 1.0
    assert dut.ReleaseTime(context) is None


def test_the_give_way_time_is_the_release_time_between_updates():
    dut = mut.Lock(parameters=_Parameters(give_way_time=0.5))
    context = dut.CreateDefaultContext()
    dut.get_joint_state_input_port().FixValue(context, [0.002, 0.0])
    # No update has run: the release is known from the time alone.
    for t in (0.5, 0.7):
        context.SetTime(t)
        assert dut.ReleaseTime(context) == 0.5
        assert _Output(dut, context) == (0.0, 0.0)
    context.SetTime(0.49)
    assert dut.ReleaseTime(context) is None


def test_an_unlocked_object_never_records_a_release():
    dut = mut.Lock(parameters=_Parameters(engaged=False, give_way_time=0.05))
    context = dut.CreateDefaultContext()
    dut.get_joint_state_input_port().FixValue(context, [0.01, 0.0])
    Simulator(dut, context).AdvanceTo(0.1)
    assert _Output(dut, context) == (0.0, 0.0)
    assert dut.ReleaseTime(context) is None


def test_a_give_way_time_just_below_zero_is_rejected():
    kwargs = dict(holding=50.0, deflection=0.01, inertia=0.005, time_step=1e-3)
    with pytest.raises(InputError, match="give-way"):
        mut.LockParametersFor(**kwargs, engaged=True, give_way_time=-0.5)
    for t in (0.0, 0.5, 2.5):
        p, _ = mut.LockParametersFor(**kwargs, engaged=True, give_way_time=t)
        assert p.give_way_time == t


def test_release_is_read_from_the_start_every_period():
    dut = mut.Lock(parameters=_Parameters(), period=0.3)
    context = dut.CreateDefaultContext()
    dut.get_joint_state_input_port().FixValue(context, [0.0, 0.0])
    dut.get_release_input_port().FixValue(context, [1.0])
    Simulator(dut, context).AdvanceTo(0.1)
    assert dut.ReleaseTime(context) == 0.0
