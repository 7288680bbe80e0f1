"""Collocation schemes: exactness of the differentiation, continuity and quadrature coefficients."""

import math

import casadi as ca
import numpy as np
import pytest

from aerotraj.ocp import CollocationScheme


@pytest.mark.parametrize("points", ["legendre", "radau"])
@pytest.mark.parametrize("degree", [1, 2, 3, 5, 9])
def test_coefficients_exact_on_polynomials(points, degree):
    s = CollocationScheme(degree, points)
    assert s.tau[0] == 0.0 and np.all(np.diff(s.tau) > 0) and s.tau[-1] <= 1.0
    assert s.C.shape == (degree + 1, degree) and s.D.shape == (degree + 1,) and s.B.shape == (degree,)
    for k in range(degree + 1):                      # the interpolant of degree d is exact
        values = s.tau**k
        np.testing.assert_allclose(values @ s.C, k * s.tau[1:] ** max(k - 1, 0) * (k > 0), atol=1e-12)
        assert s.D @ values == pytest.approx(1.0, abs=1e-13)
        assert (s.basis_matrix([0.37]) @ values)[0] == pytest.approx(0.37**k, abs=1e-13)
    exact_to = 2 * degree - 1 if points == "legendre" else 2 * degree - 2     # Gauss / Radau quadrature
    for k in range(exact_to + 1):
        assert s.B @ s.tau[1:] ** k == pytest.approx(1.0 / (k + 1), abs=1e-14)
    assert abs(s.B @ s.tau[1:] ** (exact_to + 1) - 1.0 / (exact_to + 2)) > 1e-11   # and no further


def test_points_match_casadi_and_order():
    for points, order in (("legendre", 6), ("radau", 5)):
        s = CollocationScheme(3, points)
        np.testing.assert_array_equal(s.tau[1:], ca.collocation_points(3, points))
        assert s.order == order
    assert CollocationScheme(4, "radau").tau[-1] == 1.0          # Radau IIA ends on the mesh point


def test_basis_matrix_interpolates_nodes():
    s = CollocationScheme(4, "legendre")
    np.testing.assert_array_equal(s.basis_matrix(s.tau), np.eye(5))
    assert np.all(np.isfinite(s.basis_matrix(np.linspace(0, 1, 11))))


@pytest.mark.parametrize("bad", [dict(degree=0), dict(degree=10), dict(degree=2.5), dict(points="lobatto")])
def test_bad_scheme_names_the_field(bad):
    with pytest.raises(ValueError, match="degree|points"):
        CollocationScheme(**{"degree": 3, "points": "legendre", **bad})


def test_euler_degree_one_radau_is_implicit_euler():
    s = CollocationScheme(1, "radau")
    np.testing.assert_allclose(s.C, [[-1.0], [1.0]])
    assert s.B[0] == 1.0 and math.isclose(s.tau[1], 1.0)
