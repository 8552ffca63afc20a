"""The recording's timeline: the try and the stuck phase stretched to be
read, nothing else."""

import pytest

from incapability.diagrams.outputs.timeline import (
    END_HOLD,
    MIN_READ,
    MakeTimeline,
)


def test_timeline_stretches_the_try_and_the_stuck_phase_only():
    phases = [
        ("approach", 0.0, 3.0),
        ("task", 3.0, 3.25),
        ("plan", 3.25, 3.45),
        ("attempt_1", 3.45, 4.1),
        ("rewind_1", 4.1, 5.4),
        ("hold", 5.4, 6.4),
    ]
    dut = MakeTimeline([phases], fps=32.0)
    played = {n: dut.Play(e) - dut.Play(s) for n, s, e in phases}
    assert played["task"] == pytest.approx(MIN_READ)
    assert played["plan"] == pytest.approx(MIN_READ)
    for n in ("approach", "attempt_1", "rewind_1", "hold"):
        # The attempts keep their speed: Fast then Moderate is the message.
        assert played[n] == pytest.approx(
            dict((n, e - s) for n, s, e in phases)[n]
        )
    assert dut.Play(0.0) == 0.0
    # The end is held, and the length is a whole number of frames.
    assert dut.duration >= dut.Play(6.4) + END_HOLD
    assert dut.duration * 32 == pytest.approx(round(dut.duration * 32))
    assert dut.Run(dut.duration) == 6.4
    for t in (1.0, 3.1, 3.3, 5.0):
        assert dut.Run(dut.Play(t)) == pytest.approx(t)
    (a, b, fa), (c, d, fb) = dut.SlowWindows()
    assert (a, b, c, d) == pytest.approx((3.0, 4.5, 4.5, 6.0))
    assert fa == pytest.approx(6.0) and fb == pytest.approx(7.5)
    # Side by side: one timeline; a phase already long enough in one run
    # is not stretched by the other.
    other = [(n, s, e + (1.0 if n == "hold" else 0.0)) for n, s, e in phases]
    both = MakeTimeline([phases, other], fps=32.0)
    assert both.Run(both.duration) == 7.4
