"""The stuck-object detector's decision rule, as a pure function."""

import dataclasses as dc

import numpy as np
import pytest

import incapability.systems.stuck_detection as mut

CONFIG = mut.DetectorConfig()
UP = np.array([0.0, 0.0, 1.0])
X_D = np.array([0.6, 0.0, 1.0])


# The commanded end-effector of a task motion in progress, m/s.
ADVANCING = 0.05


def _Obs(
    t,
    *,
    force=20.0,
    lead=0.03,
    p_WO=(0.6, 0, 0.8),
    speed=0.0,
    p_WE=None,
    command_speed=0.0,
):
    """The hand held at p_WE; its command ``lead`` ahead toward x_d, and
    moving on at ``command_speed`` (0: the command at rest)."""
    p_WE = np.array([0.6, 0.0, 0.8]) if p_WE is None else np.asarray(p_WE)
    return mut.DetectorObservation(
        time=t,
        contact_force=force,
        p_WE=p_WE,
        p_WE_cmd=p_WE + (lead + command_speed * t) * UP,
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


def _Stuck(duration=0.3):
    """The memory of a hand blocked while its command moves on."""
    return _Run([_Obs(t, command_speed=ADVANCING) for t in _Times(duration)])


def test_stuck_after_the_dwell_time():
    history = _Run([_Obs(t, command_speed=ADVANCING) for t in _Times(0.2)])
    stuck = [m.stuck for m in history]
    first = stuck.index(True)
    # Conditions hold from t = 0, the command advancing: the flag rises once
    # they held 0.1 s.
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
    stuck = _Stuck()[-1]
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
    stuck = _Stuck()[-1]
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
            _Obs(
                t,
                p_WO=p_WO,
                speed=abs(rng.normal(0, 0.002)),
                command_speed=ADVANCING,
            ),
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


def test_the_low_pass_filter_by_hand():
    # a = h / (τ + h) = 0.005 / 0.035 = 1/7.
    previous = _Obs(0.0, p_WO=(0.0, 0.0, 0.0), speed=0.0, p_WE=(0, 0, 0))
    obs = _Obs(0.005, force=7.0, p_WO=(0.7, 0, 0), speed=0.7, p_WE=(0, 1.4, 0))
    dut = mut.Filter(previous, obs, CONFIG)
    np.testing.assert_allclose(dut.p_WO, [0.1, 0, 0])
    np.testing.assert_allclose(dut.p_WE, [0, 0.2, 0])
    assert dut.object_speed == pytest.approx(0.1)
    # The contact force is not filtered; the time and the goal pass through.
    assert (dut.contact_force, dut.time) == (7.0, 0.005)
    # τ = 0, or no previous observation: no filter.
    unfiltered = dc.replace(CONFIG, filter_time_constant=0.0)
    assert mut.Filter(previous, obs, unfiltered) is obs
    assert mut.Filter(None, obs, CONFIG) is obs


def test_sensor_noise_has_the_given_spread_and_is_repeatable():
    noise = mut.SensorNoise(position_std=0.01, velocity_std=0.02, force_std=2)
    obs = dc.replace(_Obs(0.0), v_WO=np.array([0.0, 0.0, 0.5]))
    noisy = [mut.AddNoise(obs, noise, i) for i in range(2000)]
    for field, std in (("p_WE", 0.01), ("p_WO", 0.01)):
        values = np.array([getattr(n, field) for n in noisy])
        error = values - getattr(obs, field)
        np.testing.assert_allclose(error.mean(axis=0), 0, atol=0.1 * std)
        np.testing.assert_allclose(error.std(axis=0), std, rtol=0.1)
    force = np.array([n.contact_force for n in noisy])
    assert force.mean() == pytest.approx(20.0, abs=0.2)
    assert force.std() == pytest.approx(2.0, rel=0.1)
    # The speed is that of the noisy velocity: about 0.5 m/s ± 0.02.
    speed = np.array([n.object_speed for n in noisy])
    assert speed.mean() == pytest.approx(0.5, abs=0.002)
    assert speed.std() == pytest.approx(0.02, rel=0.1)
    # The same seed and update index give the same noise; a new index not.
    again = mut.AddNoise(obs, noise, 7)
    np.testing.assert_array_equal(again.p_WO, noisy[7].p_WO)
    assert not np.array_equal(noisy[8].p_WO, noisy[7].p_WO)
    # No noise: the observation itself (its speed is not recomputed).
    assert mut.AddNoise(obs, mut.SensorNoise(), 7) is obs


def test_a_force_at_the_threshold_is_not_contact():
    # Rule 1 is strict: contact force > min_contact_force.
    at = [_Obs(t, force=CONFIG.min_contact_force) for t in _Times(1.0)]
    assert not any(m.stuck for m in _Run(at))
    above = [_Obs(t, force=1.01 * CONFIG.min_contact_force) for t in _Times(1)]
    assert _Run(above)[-1].stuck


def test_a_fresh_memory_reports_nothing():
    m = mut.DetectorMemory()
    assert not m.stuck and m.x_f is None and np.isnan(m.detection_time)
    assert (m.contact_force, m.lead, m.object_speed, m.object_motion) == (
        0.0,
        0.0,
        0.0,
        0.0,
    )


def test_a_configured_dwell_time_is_honoured():
    config = mut.DetectorConfig(dwell_time=0.3)
    history = _Run(
        [_Obs(t, command_speed=ADVANCING) for t in _Times(0.5)], config=config
    )
    first = [m.stuck for m in history].index(True)
    assert _Times(0.5)[first] == pytest.approx(0.3)


@pytest.mark.parametrize(
    "channel", ["position_std", "velocity_std", "force_std"]
)
def test_each_noise_channel_on_its_own_is_applied(channel):
    obs = _Obs(0.0)
    noisy = mut.AddNoise(obs, mut.SensorNoise(**{channel: 0.5}), 3)
    assert noisy is not obs
    changed = {
        "position_std": not np.array_equal(noisy.p_WO, obs.p_WO),
        "velocity_std": noisy.object_speed != obs.object_speed,
        "force_std": noisy.contact_force != obs.contact_force,
    }
    assert changed[channel]


def test_giving_way_must_exceed_the_release_distance():
    # Unfiltered, with distances exact in binary: 2⁻⁷ m = 7.8125 mm.
    config = dc.replace(
        CONFIG, filter_time_constant=0.0, release_distance=2.0**-7
    )
    stuck = _Run(
        [
            _Obs(t, p_WO=(0.6, 0, 0.75), command_speed=ADVANCING)
            for t in _Times(0.2)
        ],
        None,
        config,
    )[-1]
    assert stuck.stuck

    def After(dz):
        return _Run([_Obs(0.3, p_WO=(0.6, 0, 0.75 + dz))], stuck, config)[-1]

    assert After(2.0**-7).stuck
    assert not After(2.0**-7 + 2.0**-20).stuck


def test_noise_never_makes_a_negative_force():
    # No contact (0 N) with 0.5 N of noise: about half the draws are 0 N.
    obs = _Obs(0.0, force=0.0)
    noise = mut.SensorNoise(force_std=0.5)
    force = np.array(
        [mut.AddNoise(obs, noise, i).contact_force for i in range(400)]
    )
    assert force.min() == 0.0
    assert 0.4 < np.mean(force == 0.0) < 0.6


def test_the_motion_diagnostic_starts_at_zero():
    # The first update at which the conditions hold starts the dwell: the
    # object has not moved since then.
    m = _Run([_Obs(0.0, p_WO=(0.6, 0.0, 0.8))])[-1]
    assert m.since == 0.0 and m.object_motion == 0.0


# Values exact in binary, so that "at the threshold" is exact.
_EXACT = dc.replace(
    CONFIG,
    filter_time_constant=0.0,
    min_lead=2.0**-7,
    max_object_speed=2.0**-7,
    max_object_motion=2.0**-9,
    goal_tolerance=2.0**-5,
)


def _ExactObs(t, *, lead=2.0**-6, speed=0.0, dz_object=0.0, to_goal=0.25):
    p_WE = np.array([0.5, 0.0, 0.75])
    return mut.DetectorObservation(
        time=t,
        contact_force=20.0,
        p_WE=p_WE,
        p_WE_cmd=p_WE + lead * UP,
        direction=UP,
        x_d=p_WE + to_goal * UP,
        p_WO=np.array([0.5, 0.0, 0.5 + dz_object * (t > 0)]),
        object_speed=speed,
    )


@pytest.mark.parametrize(
    "condition, at_threshold",
    [
        ("lead > min_lead", dict(lead=2.0**-7)),
        ("speed < max_object_speed", dict(speed=2.0**-7)),
        ("distance to x_d > goal_tolerance", dict(to_goal=2.0**-5)),
    ],
)
def test_each_condition_is_strict_at_its_threshold(condition, at_threshold):
    # The command at rest: the rest dwell applies.
    times = _Times(0.6)
    assert _Run([_ExactObs(t) for t in times], config=_EXACT)[-1].stuck
    at = [_ExactObs(t, **at_threshold) for t in times]
    assert not any(m.stuck for m in _Run(at, config=_EXACT)), condition


def test_moving_by_the_motion_threshold_restarts_the_dwell():
    # The object jumps by exactly max_object_motion after t = 0, then stays:
    # "moved less than" fails at t = h, the dwell restarts at 2 h (the
    # command at rest: the rest dwell).
    h = _EXACT.period
    obs = [_ExactObs(t, dz_object=2.0**-9) for t in _Times(0.8)]
    m = _Run(obs, config=_EXACT)[-1]
    assert m.detection_time == pytest.approx(2 * h + _EXACT.rest_dwell_time)


def test_a_light_touch_is_contact():
    # 1 N is the default threshold: a 1.5 N touch counts, a 0.5 N graze not.
    assert _Run([_Obs(t, force=1.5) for t in _Times(0.6)])[-1].stuck
    assert not any(
        m.stuck for m in _Run([_Obs(t, force=0.5) for t in _Times(1)])
    )


def test_a_command_at_rest_needs_the_rest_dwell():
    """The same blocked hand, its command no longer moving: detected once
    the conditions held rest_dwell_time, not dwell_time."""
    history = _Run([_Obs(t) for t in _Times(1.0)])
    first = [m.stuck for m in history].index(True)
    assert _Times(1.0)[first] == pytest.approx(CONFIG.rest_dwell_time)
    assert "command at rest" in history[-1].reason


def test_a_hand_closing_on_a_stopped_command_is_not_stuck():
    """The end of a capable motion: the command has stopped 3 cm ahead and
    the hand creeps after it with the damped object at 4 mm/s (below the
    speed threshold, 2 mm per 0.5 s: below the motion threshold too); the
    lead shrinks, so the object comes to rest with the hand."""
    obs = [
        _Obs(
            t,
            lead=0.03 - 0.004 * t,
            p_WE=(0.6, 0, 0.8 + 0.004 * t),
            p_WO=(0.6, 0, 0.8 + 0.004 * t),
            speed=0.004,
        )
        for t in _Times(2.0)
    ]
    assert not any(m.stuck for m in _Run(obs))
    # Held back instead (the lead stays): stuck.
    held = [_Obs(t, lead=0.03, speed=0.004) for t in _Times(2.0)]
    assert _Run(held)[-1].stuck


def test_a_detection_names_each_signal_and_threshold():
    m = _Stuck()[-1]
    assert m.reason.startswith(f"stuck at t = {m.detection_time:.3f} s")
    for part in (
        "contact 20.0 N (> 1)",
        "(> 10)",  # lead, mm
        "object speed 0.0 mm/s (< 10)",
        "(< 3)",  # motion, mm
        "mm from x_d (> 30)",
        "the command advanced",
    ):
        assert part in m.reason, part


@pytest.mark.parametrize("push_force, stuck", [(0.5, False), (20.0, True)])
def test_a_hand_that_lags_without_pushing_is_not_held_back(push_force, stuck):
    """The command at rest 3 cm ahead and the lead not shrinking, the
    object still: only a gripper that pushes it toward x_d (at least
    min_push_force) is held back by it; one that does not has ended its
    motion short of the goal."""
    obs = [dc.replace(_Obs(t), push_force=push_force) for t in _Times(1.0)]
    assert _Run(obs)[-1].stuck == stuck
