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
