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
