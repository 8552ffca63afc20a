"""The paper's distance metrics d(v1, v2) with analytic gradients (Sec. 3).

Every metric returns ``(d, ∂d/∂v1)``; v2 is a constant of the optimization
(the desired motion).

- d_l2(v1, v2) = ||v1 − v2||²                         (Eq. 6)
- d_dot(v1, v2) = −v1·v2 = −||v1|| ||v2|| cos θ       (Eq. 7)
- d_proj(v1, v2; k) = −||v1|| ||v2|| cos(θ)^k         (Eq. 8)

For d_proj we use the signed power sgn(cos θ)|cos θ|^k, which equals cos^k
for the paper's odd k and keeps "moving against v2" a penalty for any k.
Norms are smoothed as sqrt(||v||² + ε²) so that the metric is defined at
v1 = 0 (where its gradient vanishes, the trap the initial guess avoids).
"""

import numpy as np

from incapability.models import InputError

DISTANCES = ("proj", "dot", "l2")

# Smoothing of norms, m (or rad); far below any motion that matters.
_EPS = 1e-9


def DistanceL2(v1: np.ndarray, v2: np.ndarray):
    r = v1 - v2
    return float(r @ r), 2.0 * r


def DistanceDot(v1: np.ndarray, v2: np.ndarray):
    return -float(v1 @ v2), -np.asarray(v2, dtype=float)


def DistanceProj(v1: np.ndarray, v2: np.ndarray, k: float):
    """d = −a · |c|^(k−1) with a = v1·v2 and c = a / (n1 n2) = cos θ."""
    n1 = np.sqrt(v1 @ v1 + _EPS**2)
    n2 = np.sqrt(v2 @ v2 + _EPS**2)
    a = float(v1 @ v2)
    c = a / (n1 * n2)
    ck = abs(c) ** (k - 1.0)
    d = -a * ck
    # ∂c/∂v1 = v2/(n1 n2) − a v1/(n1³ n2); ∂|c|^(k−1)/∂c = (k−1)|c|^(k−2)
    # sgn c. At c = 0 the product a · ∂|c|^(k−1)/∂c is 0 for every k ≥ 1
    # (it equals (k−1) n1 n2 |c|^(k−1)); written as below it would be
    # inf · 0 = NaN there for 1 < k < 2, so c = 0 is taken apart. (The
    # arithmetic elsewhere is kept as it was: the attempt optimization of
    # c_q on lift changes its winning candidate under a 1e-16 change.)
    dc = v2 / (n1 * n2) - a * v1 / (n1**3 * n2)
    if k == 1.0 or c == 0.0:
        dck = 0.0
    else:
        dck = (k - 1.0) * abs(c) ** (k - 2.0) * np.sign(c)
    grad = -(ck * v2 + a * dck * dc)
    return d, grad


def Distance(name: str, v1, v2, k: float = 3.0):
    """Dispatches on ``name`` in DISTANCES; returns (d, ∂d/∂v1)."""
    v1 = np.asarray(v1, dtype=float)
    v2 = np.asarray(v2, dtype=float)
    if name == "l2":
        return DistanceL2(v1, v2)
    if name == "dot":
        return DistanceDot(v1, v2)
    if name == "proj":
        return DistanceProj(v1, v2, k)
    raise InputError(
        f"unknown distance {name!r}: expected one of {', '.join(DISTANCES)}"
    )
