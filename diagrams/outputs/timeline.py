"""One playback clock for a recording: run time mapped to playback time.

A run's events come faster than a viewer reads: in lift the task motion
lasts 0.26 s and "stuck" 0.20 s. A ``Timeline`` plays each phase a viewer
must notice (``MUST_READ``: the try, getting stuck) that is
shorter than ``min_read`` in slow motion, stretched to ``min_read`` (the run is
not changed: the same samples are shown more slowly, and the recording
says "slow motion" while it does), and holds the last frame for
``end_hold`` before the recording loops. Every animated element of a
recording (robots, object, ghost, arrows, captions, tint) is keyed on the
same Timeline, so they share one length; side by side, both runs share
one Timeline (the union of their phase boundaries), and the shorter holds
its last frame.

The map is piecewise linear: between consecutive boundaries b_i < b_i+1
(run time) it advances ``rate_i`` ≥ 1 seconds of playback per second of
run. For each must-read phase [s, e) of each run shorter than ``min_read``, the
rates of the intervals inside it are multiplied by
``min_read / (P(e) − P(s))``; multiplying only ever lengthens, so a phase
stretched earlier stays long enough.
"""

import dataclasses as dc

import numpy as np

# Seconds at 1× that a caption a viewer must read stays on screen.
MIN_READ = 1.5
# Seconds the last frame is held before the recording loops.
END_HOLD = 2.5
# The kinds of phase a viewer must notice and that pass too fast: the try
# ("task") and getting stuck ("plan"). Giving up ("hold") is a run's last
# phase, on screen until the loop (at least END_HOLD). Attempts and
# rewinds play at their own speed: their timing (Fast, then Moderate) is
# what they express (paper Sec. 5).
MUST_READ = ("task", "plan")


@dc.dataclass(frozen=True)
class Timeline:
    """Run time (s) ↔ playback time (s), and the slow-motion windows."""

    # Run-time boundaries, increasing, from the first run's start to the
    # longest run's end.
    run_times: np.ndarray
    # Playback time at each boundary.
    play_times: np.ndarray
    # Seconds the last frame is held after the run's end.
    end_hold: float = END_HOLD

    @property
    def duration(self) -> float:
        """Playback length: the runs, stretched, then the held end."""
        return float(self.play_times[-1]) + self.end_hold

    def Play(self, t):
        """Playback time of run time ``t`` (clamped to the runs)."""
        return np.interp(t, self.run_times, self.play_times)

    def Run(self, tau):
        """Run time shown at playback time ``tau`` (the last run time in
        the held end)."""
        return np.interp(tau, self.play_times, self.run_times)

    def SlowWindows(self, min_factor: float = 1.05) -> list:
        """[(playback start, end, factor)] of the slow-motion intervals
        (factor: playback seconds per run second), adjacent ones of the
        same factor merged."""
        windows = []
        dt = np.diff(self.run_times)
        dp = np.diff(self.play_times)
        for k in range(len(dt)):
            if dt[k] <= 0:
                continue
            factor = dp[k] / dt[k]
            if factor < min_factor:
                continue
            start, end = (
                float(self.play_times[k]),
                float(self.play_times[k + 1]),
            )
            if (
                windows
                and abs(windows[-1][1] - start) < 1e-9
                and (abs(windows[-1][2] - factor) < 1e-6 * factor)
            ):
                windows[-1] = (windows[-1][0], end, factor)
            else:
                windows.append((start, end, float(factor)))
        return windows


def MakeTimeline(
    phase_lists,
    *,
    min_read: float = MIN_READ,
    must_read=MUST_READ,
    end_hold: float = END_HOLD,
    fps: float | None = None,
) -> Timeline:
    """The Timeline of one or more runs, each given as its phases
    [(name, start, end)] in run time (see the module doc); phases whose
    name (before "_k") is in ``must_read`` are stretched. With ``fps``, the
    held end is lengthened so that the duration is a whole number of
    frames."""
    if min_read < 0 or end_hold < 0:
        raise ValueError("min_read and end_hold must be ≥ 0")
    phase_lists = [list(phases) for phases in phase_lists]
    bounds = sorted(
        {
            float(t)
            for phases in phase_lists
            for _, *span in phases
            for t in span
        }
    )
    spans = [
        [
            (float(s), float(e))
            for name, s, e in phases
            if e > s and name.partition("_")[0] in must_read
        ]
        for phases in phase_lists
    ]
    if len(bounds) < 2:
        raise ValueError("a timeline needs at least one phase of length > 0")
    b = np.asarray(bounds)
    rates = np.ones(len(b) - 1)
    for phases in spans:
        for s, e in phases:
            inside = (b[:-1] >= s - 1e-12) & (b[1:] <= e + 1e-12)
            played = float(np.sum(np.diff(b)[inside] * rates[inside]))
            if 0 < played < min_read:
                rates[inside] *= min_read / played
    play = np.concatenate([[0.0], np.cumsum(np.diff(b) * rates)])
    if fps:
        total = play[-1] + end_hold
        frames = np.ceil(total * fps - 1e-9)
        end_hold = float(frames / fps - play[-1])
    return Timeline(run_times=b, play_times=play, end_hold=end_hold)
