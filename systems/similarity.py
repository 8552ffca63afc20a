"""The paper's similarity (Sec. 3): the distance metrics d(v1, v2) and the
costs c(ξ_T) built on them, each a small class with analytic gradients.

Every metric returns ``(d, ∂d/∂v1)``; v2 is a constant of the optimization
(the desired motion).

- d_l2(v1, v2) = ||v1 − v2||²                         (Eq. 6)
- d_dot(v1, v2) = −v1·v2 = −||v1|| ||v2|| cos θ       (Eq. 7)
- d_proj(v1, v2; k) = −||v1|| ||v2|| cos(θ)^k         (Eq. 8)

For d_proj we use the signed power sgn(cos θ)|cos θ|^k, which equals cos^k
for the paper's odd k and keeps "moving against v2" a penalty for any k.
Norms are smoothed as sqrt(||v||² + ε²) so that the metric is defined at
v1 = 0 (where its gradient vanishes, the trap the initial guess avoids).

The costs compare the attempt's motion ξ_0 → ξ_T with the motion to the
goal (φ'_b is the translation of body point b, q_d the configuration that
reaches x_d, Eq. 2):

- c_q  = d(ξ_T − ξ_0, q_d − ξ_0)                                 (Eq. 3)
- c_b  = Σ_b d(φ'_b(ξ_T) − φ'_b(ξ_0), φ'_b(q_d) − φ'_b(ξ_0))     (Eq. 4)
- c_ee = Σ_b d(φ'_b(ξ_T) − φ'_b(ξ_0), x_d − x_f)                 (Eq. 5)

A cost is shaped like mink's ``Task``: an object made once per ξ_0 with
the few methods the optimizer calls (``Eval`` for the value and gradient,
``RewardDirection`` for the first stage-1 start, and the object itself as
a MathematicalProgram cost), so that the choice of cost is made once, by
``SIMILARITY_COSTS[name]``, instead of in every method.
"""

import dataclasses as dc
import math
from typing import ClassVar

import numpy as np
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, ExtractValue

from incapability.models import InputError

# Smoothing of norms, m (or rad); far below any motion that matters.
_EPS = 1e-9


def DistanceL2(v1: np.ndarray, v2: np.ndarray):
    r = v1 - v2
    return float(r @ r), 2.0 * r


def DistanceDot(v1: np.ndarray, v2: np.ndarray):
    return -float(v1 @ v2), -np.asarray(v2, dtype=float)


def DistanceProj(v1: np.ndarray, v2: np.ndarray, k: float):
    """d = −a · |c|^(k−1) with a = v1·v2 and c = a / (n1 n2) = cos θ."""
    if v1.shape == (3,) and v2.shape == (3,):
        return _DistanceProj3(v1, v2, k)
    return _DistanceProjArrays(v1, v2, k)


def _DistanceProjArrays(v1: np.ndarray, v2: np.ndarray, k: float):
    """DistanceProj of vectors of any length (c_q's), in numpy arrays."""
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
    dc_dv1 = v2 / (n1 * n2) - a * v1 / (n1**3 * n2)
    if k == 1.0 or c == 0.0:
        dck = 0.0
    else:
        dck = (k - 1.0) * abs(c) ** (k - 2.0) * np.sign(c)
    grad = -(ck * v2 + a * dck * dc_dv1)
    return d, grad


def _DistanceProj3(v1: np.ndarray, v2: np.ndarray, k: float):
    """DistanceProj of two 3-vectors (a body point's motion: c_ee, c_b) in
    Python floats, _DistanceProjArrays' operations in the same order, so
    the same bits (tests/test_similarity.py): numpy's 3-element dot
    equals x0·y0 + x1·y1 + x2·y2 and its float64 power equals Python's
    (both checked on 3e5 random inputs). A fifth of the time of the array
    arithmetic (about 3 µs against 15; SNOPT evaluates the cost a few
    hundred times per attempt)."""
    x0, x1, x2 = v1.tolist()
    y0, y1, y2 = v2.tolist()
    n1 = math.sqrt(x0 * x0 + x1 * x1 + x2 * x2 + _EPS**2)
    n2 = math.sqrt(y0 * y0 + y1 * y1 + y2 * y2 + _EPS**2)
    a = x0 * y0 + x1 * y1 + x2 * y2
    n12 = n1 * n2
    c = a / n12
    ck = abs(c) ** (k - 1.0)
    d = -a * ck
    n312 = n1**3 * n2
    if k == 1.0 or c == 0.0:
        dck = 0.0
    elif c != c:
        dck = math.nan  # np.sign(nan)
    else:
        dck = (k - 1.0) * abs(c) ** (k - 2.0) * math.copysign(1.0, c)
    adck = a * dck
    grad = np.array(
        [
            -(ck * y0 + adck * (y0 / n12 - a * x0 / n312)),
            -(ck * y1 + adck * (y1 / n12 - a * x1 / n312)),
            -(ck * y2 + adck * (y2 / n12 - a * x2 / n312)),
        ]
    )
    return d, grad


class DistanceMetric:
    """d(v1, v2) and ∂d/∂v1: one subclass per metric of the paper."""

    # The option string (AttemptOptions.distance) that selects it.
    name: ClassVar[str]

    def __call__(self, v1: np.ndarray, v2: np.ndarray):
        raise NotImplementedError


@dc.dataclass(frozen=True)
class L2Distance(DistanceMetric):
    """d_l2 (Eq. 6): asks for v2 itself, its length included."""

    name: ClassVar[str] = "l2"

    def __call__(self, v1, v2):
        return DistanceL2(v1, v2)


@dc.dataclass(frozen=True)
class DotDistance(DistanceMetric):
    """d_dot (Eq. 7): rewards length as much as direction."""

    name: ClassVar[str] = "dot"

    def __call__(self, v1, v2):
        return DistanceDot(v1, v2)


@dc.dataclass(frozen=True)
class ProjDistance(DistanceMetric):
    """d_proj (Eq. 8): rewards length along v2, misalignment punished
    through the power k."""

    name: ClassVar[str] = "proj"
    # The exponent k (AttemptOptions.k).
    k: float = 3.0

    def __call__(self, v1, v2):
        return DistanceProj(v1, v2, self.k)


# The metrics by option string, in the order the tables list them.
DISTANCE_METRICS = {m.name: m for m in (ProjDistance, DotDistance, L2Distance)}
DISTANCES = tuple(DISTANCE_METRICS)


def MakeDistance(name: str, k: float = 3.0) -> DistanceMetric:
    """The metric ``name`` of DISTANCES (k is d_proj's exponent)."""
    if name not in DISTANCE_METRICS:
        raise InputError(
            f"unknown distance {name!r}: expected one of {', '.join(DISTANCES)}"
        )
    if name == ProjDistance.name:
        return ProjDistance(k=k)
    return DISTANCE_METRICS[name]()


def Distance(name: str, v1, v2, k: float = 3.0):
    """d_name(v1, v2) and ∂d/∂v1, for a name in DISTANCES."""
    metric = MakeDistance(name, k)
    return metric(np.asarray(v1, dtype=float), np.asarray(v2, dtype=float))


class SimilarityCost:
    """c(ξ_T) with its analytic gradient, for one ξ_0 and q_d.

    ``kinematics`` gives body point positions and their Jacobians:
    ``Points(q, xi_0, names, jacobians=True) -> {b: (p_WB, ∂p_WB/∂q)}``
    (xi_0 for the fixed-base variant of paper footnote 3); ``points`` are
    the body points B; x_f is where the tool is held, x_d the goal."""

    # The option string (AttemptOptions.cost) that selects it.
    name: ClassVar[str]
    # The paper's body points B for the cost (Sec. 4.1).
    default_body_points: ClassVar[tuple[str, ...]]

    def __init__(
        self,
        *,
        kinematics,
        distance: DistanceMetric,
        points: tuple[str, ...],
        xi_0: np.ndarray,
        q_d: np.ndarray,
        x_f: np.ndarray,
        x_d: np.ndarray,
    ):
        self._kin = kinematics
        self.distance = distance
        self.points = tuple(points)
        self._xi_0 = xi_0
        self._q_d = q_d
        self._p0 = {
            b: p
            for b, (p, _) in kinematics.Points(
                xi_0, xi_0, self.points, jacobians=False
            ).items()
        }
        # The motion each body point's term asks for (world frame, m);
        # empty for c_q.
        self.targets = self._Targets(x_f, x_d)
        # (q's bytes, Eval(q)) of the last call through __call__.
        self._last = None

    @property
    def description(self) -> str:
        return f"similarity c_{self.name} with d_{self.distance.name}"

    def _Targets(self, x_f, x_d) -> dict[str, np.ndarray]:
        return {}

    def Eval(self, q: np.ndarray):
        """Returns (c, ∂c/∂q)."""
        raise NotImplementedError

    def RewardDirection(self) -> np.ndarray:
        """The direction of ξ_T from ξ_0 in which the similarity reward
        grows first (a stage-1 start, before the null-space projection)."""
        raise NotImplementedError

    def __call__(self, x):
        """The cost as MathematicalProgram calls it (float or AutoDiff)."""
        if x.dtype == object:
            value, grad = self._EvalOnce(ExtractValue(x).ravel())
            return AutoDiffXd(value, grad @ ExtractGradient(x))
        return self._EvalOnce(np.asarray(x, dtype=float))[0]

    def _EvalOnce(self, q):
        """Eval(q), or the last call's result if q is the last call's q to
        the bit: SNOPT evaluates the same point twice in a row in about
        one call in ten (27 of 219 on lift, 59 of 575 on push_sideways
        with the defaults), and Eval is a function of q alone."""
        key = q.tobytes()
        if self._last is not None and self._last[0] == key:
            return self._last[1]
        out = self.Eval(q)
        self._last = (key, out)
        return out


class _BodyPointCost(SimilarityCost):
    """Σ_b d(φ'_b(ξ_T) − φ'_b(ξ_0), target_b): c_ee and c_b."""

    def Eval(self, q):
        value, grad = 0.0, np.zeros_like(q)
        for b, (p, J) in self._kin.Points(q, self._xi_0, self.points).items():
            d, dd = self.distance(p - self._p0[b], self.targets[b])
            value += d
            grad += dd @ J
        return value, grad

    def RewardDirection(self):
        """Σ_b J_bᵀ target_b at ξ_0."""
        reward = np.zeros_like(self._xi_0)
        points = self._kin.Points(self._xi_0, self._xi_0, self.points)
        for b, (_, Jb) in points.items():
            reward += Jb.T @ self.targets[b]
        return reward


class EndEffectorCost(_BodyPointCost):
    """c_ee (Eq. 5): every body point along the hand's motion x_d − x_f."""

    name: ClassVar[str] = "ee"
    default_body_points: ClassVar[tuple[str, ...]] = (
        "base",
        "elbow",
        "shoulder",
    )

    def _Targets(self, x_f, x_d):
        target = np.asarray(x_d) - np.asarray(x_f)
        return {b: target for b in self.points}


class BodyPointCost(_BodyPointCost):
    """c_b (Eq. 4): every body point toward where it is at q_d."""

    name: ClassVar[str] = "b"
    default_body_points: ClassVar[tuple[str, ...]] = ("elbow", "shoulder")

    def _Targets(self, x_f, x_d):
        pd = self._kin.Points(
            self._q_d, self._xi_0, self.points, jacobians=False
        )
        return {b: pd[b][0] - self._p0[b] for b in self.points}


class ConfigurationCost(SimilarityCost):
    """c_q (Eq. 3): the joints' motion against q_d − ξ_0."""

    name: ClassVar[str] = "q"
    default_body_points: ClassVar[tuple[str, ...]] = ()

    def Eval(self, q):
        return self.distance(q - self._xi_0, self._q_d - self._xi_0)

    def RewardDirection(self):
        return self._q_d - self._xi_0


# The costs by option string, in the order the tables list them.
SIMILARITY_COSTS = {
    c.name: c for c in (EndEffectorCost, BodyPointCost, ConfigurationCost)
}
COSTS = tuple(SIMILARITY_COSTS)
