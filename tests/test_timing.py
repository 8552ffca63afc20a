"""Time-scaling at named speeds (paper Sec. 5)."""

import numpy as np
import pytest

import incapability.systems.timing as mut

LIMITS = np.array([1.0, 2.0, 0.5])
KNOTS = np.array([[0, 0, 0], [0.5, 0.4, 0.1], [1.0, -0.2, 0.3]], dtype=float)


def _PeakFraction(path):
    rate = path.derivative(1)
    times = np.linspace(path.start_time(), path.end_time(), 2000)
    return max(np.max(np.abs(rate.value(t).ravel()) / LIMITS) for t in times)


@pytest.mark.parametrize("fraction", [0.075, 0.15, 0.3])
def test_peak_velocity_is_the_fraction_of_the_limits(fraction):
    dut = mut.TimeScaledPath(KNOTS, LIMITS, fraction, t0=2.0)
    assert dut.start_time() == 2.0
    assert _PeakFraction(dut) == pytest.approx(fraction, rel=0.01)
    np.testing.assert_allclose(dut.value(dut.end_time()).ravel(), KNOTS[-1])
    np.testing.assert_allclose(
        dut.EvalDerivative(dut.end_time(), 1).ravel(), 0, atol=1e-12
    )
    # It passes through every knot.
    values = [dut.value(t).ravel() for t in dut.get_segment_times()]
    np.testing.assert_allclose(values, KNOTS, atol=1e-12)


def test_fast_and_moderate_time_scale_the_same_path():
    speeds = mut.SpeedSettings()
    assert speeds.fast >= 1.5 * speeds.moderate
    fast = mut.TimeScaledPath(KNOTS, LIMITS, speeds.fast)
    moderate = mut.TimeScaledPath(KNOTS, LIMITS, speeds.moderate)
    ratio = moderate.end_time() / fast.end_time()
    assert ratio == pytest.approx(speeds.fast / speeds.moderate)
    for s in np.linspace(0, 1, 7):
        np.testing.assert_allclose(
            fast.value(s * fast.end_time()),
            moderate.value(s * moderate.end_time()),
            atol=1e-9,
        )


def test_no_motion_holds_for_the_minimum_duration():
    dut = mut.TimeScaledPath(
        [KNOTS[0], KNOTS[0]], LIMITS, 0.3, min_duration=0.2
    )
    assert dut.end_time() == pytest.approx(0.2)
    np.testing.assert_allclose(dut.value(0.1).ravel(), KNOTS[0])


def test_unknown_speed_names_the_choices():
    with pytest.raises(ValueError, match="slow, moderate, fast"):
        mut.SpeedSettings().fraction("brisk")


# Non-square (4 knots of 3 joints), so that a knot count is never mistaken
# for a joint count. Segment 1 is paced by joint 0 (0.5 / 1.0 = 0.5 s at the
# limits), segment 2 by joint 2 (0.2 / 0.5 = 0.4 s), segment 3 by joint 1
# (1.6 / 2.0 = 0.8 s).
PACED = np.array(
    [[0, 0, 0], [0.5, 0.1, 0.1], [0.6, 0.3, 0.3], [0.6, -1.3, 0.3]],
    dtype=float,
)


def test_knot_times_follow_each_segments_slowest_joint():
    dut = mut.TimeScaledPath(PACED, LIMITS, 0.3, t0=1.0)
    durations = np.diff(dut.get_segment_times())
    np.testing.assert_allclose(
        durations / durations.sum(), np.array([0.5, 0.4, 0.8]) / 1.7
    )
    assert _PeakFraction(dut) == pytest.approx(0.3, rel=0.01)
    np.testing.assert_allclose(
        dut.EvalDerivative(dut.start_time(), 1).ravel(), 0, atol=1e-12
    )


def test_the_peak_is_found_in_the_last_segment():
    # A short first segment and a long last one: the last is the fastest.
    knots = np.array([[0, 0, 0], [0.01, 0, 0], [1.0, 0, 0]])
    dut = mut.TimeScaledPath(knots, LIMITS, 0.15)
    assert _PeakFraction(dut) == pytest.approx(0.15, rel=0.01)
    # A short motion (0.015 rad in 0.3 s at Slow) is timed as finely.
    dut = mut.TimeScaledPath([[0, 0, 0], [0.015, 0, 0]], LIMITS, 0.075)
    assert dut.end_time() == pytest.approx(0.3, rel=0.01)
    assert _PeakFraction(dut) == pytest.approx(0.075, rel=0.01)


def test_min_duration_bounds_the_whole_path():
    # Three knots 1 mm apart take 2 ms at the limits: min_duration binds
    # on the total, not on a segment.
    knots = np.array([[0, 0, 0], [1e-3, 0, 0], [2e-3, 0, 0]])
    dut = mut.TimeScaledPath(knots, LIMITS, 0.3, t0=5.0, min_duration=0.4)
    assert dut.end_time() == pytest.approx(5.4)
    # The default minimum is 0.1 s.
    assert mut.TimeScaledPath(knots, LIMITS, 0.3).end_time() == (
        pytest.approx(0.1)
    )


def test_repeated_knots_are_dropped():
    knots = np.array([PACED[0], PACED[1], PACED[1], PACED[2], PACED[2]])
    dut = mut.TimeScaledPath(knots, LIMITS, 0.3)
    assert len(dut.get_segment_times()) == 3
    values = [dut.value(t).ravel() for t in dut.get_segment_times()]
    np.testing.assert_allclose(values, PACED[:3], atol=1e-12)


def test_hold_stays_at_q_for_its_duration():
    q = np.array([0.1, -0.2, 0.3])
    dut = mut.Hold(q, 2.0, 5.0)
    assert (dut.start_time(), dut.end_time()) == (2.0, 7.0)
    for t in (2.0, 4.5, 7.0):
        np.testing.assert_array_equal(dut.value(t).ravel(), q)
    assert dut.value(3.0).shape == (3, 1)


def test_named_speeds_are_ordered_fractions_and_configurable():
    speeds = mut.SpeedSettings()
    # The paper's Slow < Moderate < Fast, each a fraction in (0, 1].
    assert 0 < speeds.slow < speeds.moderate < speeds.fast <= 1
    assert mut.SpeedSettings(fast=0.45).fraction("fast") == 0.45
