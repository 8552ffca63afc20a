"""The stuck-object detector's decision rule, as a pure function."""

import dataclasses as dc

import numpy as np
import pytest

import incapability.systems.stuck_detection as mut

CONFIG = mut.DetectorConfig()
UP = np.array([0.0, 0.0, 1.0])
X_D = np.array([0.6, 0.0, 1.0])


def _Obs(t, *, force=20.0, lead=0.03, p_WO=(0.6, 0, 0.8), speed=0.0, p_WE=None):
    p_WE = np.array([0.6, 0.0, 0.8]) if p_WE is None else np.asarray(p_WE)
    return mut.DetectorObservation(
        time=t,
        contact_force=force,
        p_WE=p_WE,
        p_WE_cmd=p_WE + lead * UP,
        direction=UP,
        x_d=X_D,
        p_WO=np.asarray(p_WO, dtype=float),
        object_speed=speed,
    )


def _Run(observations, memory=None, config=CONFIG):
    memory = memory or mut.DetectorMemory()
    history = []
    for obs in observations:
        memory = mut.UpdateDetector(memory, obs, config)
        history.append(memory)
    return history


def _Times(duration, period=CONFIG.period):
    return np.arange(0.0, duration + 1e-9, period)


def test_stuck_after_the_dwell_time():
    history = _Run([_Obs(t) for t in _Times(0.2)])
    stuck = [m.stuck for m in history]
    first = stuck.index(True)
    # Conditions hold from t = 0; the flag rises once they held 0.1 s.
    assert abs(_Times(0.2)[first] - CONFIG.dwell_time) < 1e-9
    assert all(stuck[first:])
    m = history[-1]
    assert m.detection_time == _Times(0.2)[first]
    np.testing.assert_array_equal(m.x_f, [0.6, 0.0, 0.8])


def test_no_contact_no_detection():
    history = _Run([_Obs(t, force=0.0) for t in _Times(1.0)])
    assert not any(m.stuck for m in history)


def test_no_lead_no_detection():
    # Commanded and actual agree (or the command lags): not stuck.
    for lead in (0.0, 0.005, -0.05):
        history = _Run([_Obs(t, lead=lead) for t in _Times(1.0)])
        assert not any(m.stuck for m in history)


def test_transient_contact_shorter_than_the_dwell():
    obs = [
        _Obs(t, force=20.0 if (t % 0.2) < 0.08 else 0.0) for t in _Times(2.0)
    ]
    assert not any(m.stuck for m in _Run(obs))


def test_moving_object_is_not_stuck():
    # Following the end-effector at 5 cm/s (speed above the threshold).
    obs = [
        _Obs(t, p_WO=(0.6, 0, 0.8 + 0.05 * t), speed=0.05) for t in _Times(1)
    ]
    assert not any(m.stuck for m in _Run(obs))
    # Creeping below the speed threshold but moving 6 mm in 0.1 s.
    obs = [
        _Obs(t, p_WO=(0.6, 0, 0.8 + 0.06 * t), speed=0.005) for t in _Times(1)
    ]
    assert not any(m.stuck for m in _Run(obs))


def test_near_the_goal_is_not_stuck():
    obs = [_Obs(t, p_WE=X_D - 0.02 * UP) for t in _Times(1.0)]
    assert not any(m.stuck for m in _Run(obs))


def test_release_when_the_object_gives_way():
    stuck = _Run([_Obs(t) for t in _Times(0.3)])[-1]
    assert stuck.stuck
    moving = [
        _Obs(0.3 + t, p_WO=(0.6, 0, 0.8 + 0.1 * t), speed=0.1)
        for t in _Times(0.2)
    ]
    history = _Run(moving, memory=stuck)
    released = [not m.stuck for m in history]
    first = released.index(True)
    # 8 mm at 10 cm/s: 0.08 s, plus the low-pass filter's lag (≤ 2 τ).
    lag = 2 * CONFIG.filter_time_constant
    assert 0.08 <= _Times(0.2)[first] <= 0.09 + lag
    assert history[-1].release_time == 0.3 + _Times(0.2)[first]


def test_a_knock_sideways_is_not_giving_way():
    stuck = _Run([_Obs(t) for t in _Times(0.3)])[-1]
    knocked = [
        _Obs(0.3 + t, p_WO=(0.6 + 0.1 * t, 0, 0.8), speed=0.1)
        for t in _Times(0.5)
    ]
    assert all(m.stuck for m in _Run(knocked, memory=stuck))


def test_sensor_noise_does_not_change_the_decision():
    rng = np.random.default_rng(3)

    # 1 mm of position noise, 2 N of force noise, 2 mm/s of speed noise.
    def Noisy(t, stuck_object):
        p_WO = np.array([0.6, 0, 0.8]) + rng.normal(0, 0.001, 3)
        if not stuck_object:
            p_WO[2] += 0.05 * t
        return dc.replace(
            _Obs(t, p_WO=p_WO, speed=abs(rng.normal(0, 0.002))),
            contact_force=20.0 + rng.normal(0, 2.0),
            p_WE=np.array([0.6, 0, 0.8]) + rng.normal(0, 0.001, 3),
        )

    stuck = _Run([Noisy(t, True) for t in _Times(1.0)])
    assert stuck[-1].stuck and stuck[-1].detection_time <= 0.2
    moving = _Run([Noisy(t, False) for t in _Times(1.0)])
    assert not any(m.stuck for m in moving)


@pytest.mark.parametrize("factor, stuck", [(0.5, True), (2.0, False)])
def test_the_speed_condition_on_its_own(factor, stuck):
    """A still object (position constant, so the motion condition holds)
    whose measured speed is half, or twice, the threshold: the speed alone
    decides."""
    speed = factor * CONFIG.max_object_speed
    obs = [_Obs(t, speed=speed) for t in _Times(1)]
    assert any(m.stuck for m in _Run(obs)) == stuck
    # A 2 mm creep at 5 cm/s (five times the threshold) is not stuck either.
    obs = [
        _Obs(t, p_WO=(0.6, 0, 0.8 + min(0.05 * t, 0.002)), speed=0.05)
        for t in _Times(1)
    ]
    assert not any(m.stuck for m in _Run(obs))
