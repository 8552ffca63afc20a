"""Time-scaling a path of knots at a named speed (paper Sec. 5).

A speed is a fraction of each joint's velocity limit: the path through the
knots is a cubic spline with zero end velocities whose duration is chosen
so that its fastest joint peaks at that fraction of its limit. The same
path at two speeds differs only by the time scale, so durations scale by
the inverse ratio of the fractions.
"""

import dataclasses as dc

import numpy as np
from pydrake.trajectories import PiecewisePolynomial

from incapability.models import InputError
from incapability.models.yaml_input import Range

SPEED_NAMES = ("slow", "moderate", "fast")


@dc.dataclass
class SpeedSettings:
    """Named speeds as fractions of the joint velocity limits."""

    # The paper's Slow.
    slow: float = dc.field(default=0.075, metadata=Range(1e-3, 1.0))
    # The paper's Moderate (rewinds, approach and task).
    moderate: float = dc.field(default=0.15, metadata=Range(1e-3, 1.0))
    # The paper's Fast (attempts): 2 × moderate (the issue asks ≥ 1.5 ×).
    fast: float = dc.field(default=0.3, metadata=Range(1e-3, 1.0))

    def fraction(self, name: str) -> float:
        if name not in SPEED_NAMES:
            raise InputError(
                f"unknown speed {name!r}: expected one of "
                f"{', '.join(SPEED_NAMES)}"
            )
        return getattr(self, name)


def _Dedupe(knots):
    out = [knots[0]]
    for q in knots[1:]:
        if np.max(np.abs(q - out[-1])) > 1e-9:
            out.append(q)
    return np.array(out)


def TimeScaledPath(
    knots,
    velocity_limits,
    fraction: float,
    *,
    t0: float = 0.0,
    min_duration: float = 0.1,
) -> PiecewisePolynomial:
    """A trajectory through ``knots`` (rows) starting at ``t0``, at rest at
    both ends, whose largest |q̇_j| / velocity_limits_j is ``fraction``
    (or slower, when ``min_duration`` binds)."""
    knots = _Dedupe(np.atleast_2d(np.asarray(knots, dtype=float)))
    limits = np.asarray(velocity_limits, dtype=float)
    if len(knots) == 1:
        return PiecewisePolynomial.ZeroOrderHold(
            [t0, t0 + min_duration], np.stack([knots[0], knots[0]], axis=1)
        )
    # Knot times proportional to each segment's slowest joint at its limit.
    seg = np.max(np.abs(np.diff(knots, axis=0)) / limits, axis=1)
    times = np.concatenate([[0.0], np.cumsum(np.maximum(seg, 1e-6))])
    path = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        times, knots.T, np.zeros(knots.shape[1]), np.zeros(knots.shape[1])
    )
    rate = path.derivative(1)
    samples = np.linspace(0.0, times[-1], 200)
    peak = max(np.max(np.abs(rate.value(s).ravel()) / limits) for s in samples)
    scale = max(peak / fraction, min_duration / times[-1])
    return PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        t0 + scale * times,
        knots.T,
        np.zeros(knots.shape[1]),
        np.zeros(knots.shape[1]),
    )


def Hold(q, t0: float, duration: float = 1e3) -> PiecewisePolynomial:
    """Stays at q from t0 for ``duration``."""
    q = np.asarray(q, dtype=float)
    return PiecewisePolynomial.ZeroOrderHold(
        [t0, t0 + duration], np.stack([q, q], axis=1)
    )
