"""Distance metrics of the paper (Eqs. 6–8) against hand computation and
finite differences."""

import numpy as np
import pytest

import incapability.systems.similarity as mut


def _FiniteDifference(f, v, h=1e-6):
    return np.array(
        [(f(v + h * e) - f(v - h * e)) / (2 * h) for e in np.eye(3)]
    )


def test_values_by_hand():
    v1, v2 = np.array([1.0, 1.0, 0.0]), np.array([2.0, 0.0, 0.0])
    # ||v1|| = √2, ||v2|| = 2, cos θ = 1/√2.
    assert mut.Distance("l2", v1, v2)[0] == pytest.approx(2.0)
    assert mut.Distance("dot", v1, v2)[0] == pytest.approx(-2.0)
    assert mut.Distance("proj", v1, v2, 3)[0] == pytest.approx(
        -np.sqrt(2) * 2 * (1 / np.sqrt(2)) ** 3
    )
    # d_proj(k = 1) is d_dot.
    assert mut.Distance("proj", v1, v2, 1)[0] == pytest.approx(-2.0)
    # Moving against v2 is a penalty for odd and for fractional k.
    for k in (3, 2.5):
        assert mut.Distance("proj", -v1, v2, k)[0] > 0


@pytest.mark.parametrize("name", mut.DISTANCES)
@pytest.mark.parametrize("k", [1.0, 3.0, 9.0, 2.5])
def test_gradients_match_finite_differences(name, k):
    rng = np.random.default_rng(7)
    for _ in range(5):
        v1, v2 = rng.normal(size=3), rng.normal(size=3)
        _, grad = mut.Distance(name, v1, v2, k)
        fd = _FiniteDifference(
            lambda v, v2=v2: mut.Distance(name, v, v2, k)[0], v1
        )
        np.testing.assert_allclose(grad, fd, atol=1e-6)


def test_zero_motion_is_defined_and_flat():
    d, grad = mut.Distance("proj", np.zeros(3), np.array([0, 0, 0.2]), 3)
    assert d == 0 and np.all(np.isfinite(grad))
    np.testing.assert_allclose(grad, 0, atol=1e-9)


def test_unknown_distance_names_the_choices():
    with pytest.raises(ValueError, match="proj, dot, l2"):
        mut.Distance("cosine", np.ones(3), np.ones(3))


def test_smoothing_is_negligible_for_micrometre_motions():
    # The norms are smoothed by ε = 1e-9 m: a 1 µm step along v2 still has
    # cos θ = 1, so d_proj = −||v1|| ||v2|| for any k.
    um = np.array([1e-6, 0.0, 0.0])
    for k in (1.0, 3.0):
        assert mut.Distance("proj", um, um, k)[0] == pytest.approx(
            -1e-12, rel=1e-5
        )
    # A 1 µm step against a 20 cm desired motion, and the other way round.
    assert mut.Distance("proj", um, 2e5 * um, 3)[0] == pytest.approx(
        -2e-7, rel=1e-5
    )
    assert mut.Distance("proj", 2e5 * um, um, 3)[0] == pytest.approx(
        -2e-7, rel=1e-5
    )


@pytest.mark.parametrize("k", [1.0, 3.0])
def test_no_desired_motion_costs_nothing(k):
    d, grad = mut.Distance("proj", np.array([0.1, 0.0, 0.0]), np.zeros(3), k)
    assert d == 0
    np.testing.assert_array_equal(grad, 0)


def test_d_proj_with_k_1_is_d_dot_even_for_orthogonal_motion():
    v1, v2 = np.array([1.0, 0.0, 0.0]), np.array([0.0, 2.0, 0.0])
    # cos θ = 0: d = −v1·v2 = 0 and ∂d/∂v1 = −v2, as for d_dot.
    d, grad = mut.Distance("proj", v1, v2, 1.0)
    assert d == 0
    np.testing.assert_array_equal(grad, -v2)
    np.testing.assert_array_equal(mut.Distance("dot", v1, v2)[1], -v2)


def test_the_default_exponent_is_3():
    v1, v2 = np.array([1.0, 1.0, 0.0]), np.array([2.0, 0.0, 0.0])
    # −||v1|| ||v2|| cos³θ = −√2 · 2 · (1/√2)³ = −1.
    assert mut.Distance("proj", v1, v2)[0] == pytest.approx(-1.0)


@pytest.mark.parametrize("name", ["projection", "z", "L2", ""])
def test_a_misspelt_distance_is_rejected(name):
    with pytest.raises(ValueError, match="unknown distance"):
        mut.Distance(name, np.ones(3), np.ones(3))


@pytest.mark.parametrize("k", [2.0, 1.5])
def test_gradients_for_even_and_fractional_k(k):
    # The signed power |c|^(k−1) sgn(c) of an even or fractional k.
    rng = np.random.default_rng(11)
    for _ in range(5):
        v1, v2 = rng.normal(size=3), rng.normal(size=3)
        _, grad = mut.Distance("proj", v1, v2, k)
        fd = _FiniteDifference(
            lambda v, v2=v2: mut.Distance("proj", v, v2, k)[0], v1
        )
        np.testing.assert_allclose(grad, fd, atol=1e-6)


@pytest.mark.parametrize("k", [1.0, 1.2, 1.5, 1.9, 2.0, 3.0, 9.0])
@pytest.mark.parametrize(
    "v1, v2",
    [([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), ([0.0, 0.0, 0.0], [0.0, 0.0, 1.0])],
    ids=["orthogonal", "no_motion"],
)
def test_proj_gradient_is_finite_where_cos_is_zero(k, v1, v2):
    """At cos θ = 0 (orthogonal motion, or none) d_proj's gradient is its
    limit for every k ≥ 1 (it was NaN for 1 < k < 2: |c|^(k−2) · sgn c =
    inf · 0). By hand: d = −n1 n2 sgn(c) |c|^k, so for k > 1 the gradient
    at c = 0 is 0, and for k = 1 (d = −v1·v2) it is −v2."""
    _, grad = mut.Distance("proj", v1, v2, k)
    expected = -np.asarray(v2) if k == 1.0 else np.zeros(3)
    np.testing.assert_allclose(grad, expected, atol=1e-12)


def test_each_distance_is_a_class_named_by_its_option():
    """The option strings stay what users type (AttemptOptions.distance);
    each selects one metric class, whose value is the paper's."""
    assert mut.DISTANCES == ("proj", "dot", "l2")
    v1, v2 = np.array([1.0, 1.0, 0.0]), np.array([2.0, 0.0, 0.0])
    by_hand = {"proj": -1.0, "dot": -2.0, "l2": 2.0}  # k = 3, as above.
    for name in mut.DISTANCES:
        dut = mut.MakeDistance(name, 3.0)
        assert isinstance(dut, mut.DISTANCE_METRICS[name])
        assert dut.name == name
        assert dut(v1, v2)[0] == pytest.approx(by_hand[name])
    assert mut.MakeDistance("proj", 9.0).k == 9.0
    with pytest.raises(ValueError, match="unknown distance 'cos'"):
        mut.MakeDistance("cos")


def test_each_cost_is_a_class_named_by_its_option():
    assert mut.COSTS == ("ee", "b", "q")
    for name, cls in mut.SIMILARITY_COSTS.items():
        assert cls.name == name
        assert issubclass(cls, mut.SimilarityCost)
    # The paper's body points (Sec. 4.1).
    assert mut.EndEffectorCost.default_body_points == (
        "base",
        "elbow",
        "shoulder",
    )
    assert mut.BodyPointCost.default_body_points == ("elbow", "shoulder")
    assert mut.ConfigurationCost.default_body_points == ()


def test_proj_of_3_vectors_is_the_array_arithmetic_to_the_bit():
    # _DistanceProj3 (floats) must give the bits of _DistanceProjArrays:
    # the attempt optimization of c_q on lift changes its winning
    # candidate under a 1e-16 change. Lengths from 1e-9 to 10, and the
    # cases taken apart: v1 = 0 and v1 ⟂ v2 (c = 0).
    rng = np.random.default_rng(3)
    scales = [1e-9, 1e-6, 1e-3, 0.1, 1.0, 10.0]
    pairs = [
        (rng.normal(size=3) * rng.choice(scales), rng.normal(size=3))
        for _ in range(2000)
    ]
    v2 = np.array([0.2, -0.1, 0.05])
    pairs += [(np.zeros(3), v2), (np.cross(v2, [1.0, 2.0, 3.0]), v2)]
    for i, (v1, v2) in enumerate(pairs):
        k = (1.0, 3.0, 2.5, 9.0, 1.5)[i % 5]
        d3, g3 = mut._DistanceProj3(v1, v2, k)
        d, g = mut._DistanceProjArrays(v1, v2, k)
        assert d3 == d and np.array_equal(g3, g), (v1, v2, k)


@pytest.mark.parametrize("k", [1.0, 3.0, 2.5])
def test_proj_gradient_of_longer_vectors_matches_finite_differences(k):
    # c_q compares configurations: the array path, n ≠ 3.
    rng = np.random.default_rng(11)
    v1, v2 = rng.normal(size=7), rng.normal(size=7)
    _, grad = mut.Distance("proj", v1, v2, k)
    h = 1e-6
    fd = [
        (
            mut.Distance("proj", v1 + h * e, v2, k)[0]
            - mut.Distance("proj", v1 - h * e, v2, k)[0]
        )
        / (2 * h)
        for e in np.eye(7)
    ]
    np.testing.assert_allclose(grad, fd, atol=1e-6)


class _CountingCost(mut.ConfigurationCost):
    """c_q that counts its evaluations."""

    def Eval(self, q):
        self.evaluations = getattr(self, "evaluations", 0) + 1
        return super().Eval(q)


def test_the_cost_evaluates_a_repeated_point_once():
    class _NoKinematics:
        def Points(self, q, xi_0, names, *, jacobians=True):
            return {}

    xi_0, q_d = np.zeros(4), np.array([0.1, 0.2, 0.0, -0.1])
    cost = _CountingCost(
        kinematics=_NoKinematics(),
        distance=mut.MakeDistance("proj"),
        points=(),
        xi_0=xi_0,
        q_d=q_d,
        x_f=np.zeros(3),
        x_d=np.ones(3),
    )
    q = np.array([0.05, 0.1, 0.01, 0.0])
    first = cost(q)
    assert cost(q.copy()) == first == cost.Eval(q)[0]
    assert cost.evaluations == 2  # The direct Eval, not the repeat.
    # One ulp away is another point.
    other = q.copy()
    other[2] = np.nextafter(other[2], 1.0)
    assert cost(other) == cost.Eval(other)[0]
    assert cost.evaluations == 4
