"""aerotraj.tables.Table against scipy's interpolators, to 1e-12.

References: ``CubicSpline`` (not-a-knot), ``PchipInterpolator``, ``RectBivariateSpline``
(s=0: the not-a-knot tensor spline) and ``RegularGridInterpolator`` ("linear", "pchip";
"cubic_legacy", the same tensor spline by sequential 1-D splines: the default "cubic"
solves its system iteratively and differs by ~1e-5). Derivatives come from CasADi's AD
of the table's SX graph and are compared with the references' own derivatives.
"""

import math

import casadi as ca
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import (
    CubicSpline,
    PchipInterpolator,
    RectBivariateSpline,
    RegularGridInterpolator,
)
from scipy.sparse.linalg import spsolve

from aerotraj.tables import Table, TableError

TOL = 1e-12
RGI_METHOD = {"linear": "linear", "pchip": "pchip", "cubic": "cubic_legacy"}


def uneven_grid(rng, n, start=0.0):
    return start + np.cumsum(rng.uniform(0.3, 1.5, n)) - 0.5


def derivatives(table):
    """Function x -> (value, gradient, Hessian) of a table by CasADi's AD."""
    x = ca.SX.sym("x", table.ndim)
    value = table(*ca.vertsplit(x))
    hess, grad = ca.hessian(value, x)
    return ca.Function("d", [x], [value, grad, hess])


def between_and_at(rng, grid, count=40):
    """Points at every breakpoint and random points between them, inside the grid."""
    at = np.array(np.meshgrid(*grid, indexing="ij")).reshape(len(grid), -1).T
    between = np.column_stack([rng.uniform(axis[0], axis[-1], count) for axis in grid])
    return at, between


# ----------------------------------------------------------------------------- 1-D

ONE_D_REFERENCE = {
    "cubic": lambda x, y: CubicSpline(x, y),
    "pchip": lambda x, y: PchipInterpolator(x, y),
}


@pytest.mark.parametrize("method", ["cubic", "pchip"])
def test_1d_values_and_derivatives_match_scipy(method):
    rng = np.random.default_rng(1)
    x = uneven_grid(rng, 9)
    y = np.sin(x) + 0.3 * rng.normal(size=x.size)
    reference = ONE_D_REFERENCE[method](x, y)
    table = Table("f", [x], y, method=method)
    d = derivatives(table)
    between = rng.uniform(x[0], x[-1], 50)
    # values at the breakpoints and between
    np.testing.assert_allclose(table(x), y, rtol=0, atol=TOL)
    np.testing.assert_allclose(table(between), reference(between), rtol=0, atol=TOL)
    for q in np.concatenate([x, between]):
        value, grad, hess = (float(v) for v in d(q))
        assert value == pytest.approx(float(reference(q)), abs=TOL)
        assert grad == pytest.approx(float(reference(q, 1)), abs=1e-11)
        if method == "cubic" or q not in x:   # pchip's second derivative jumps at a breakpoint
            assert hess == pytest.approx(float(reference(q, 2)), abs=1e-10)


def test_1d_linear_matches_numpy_and_slopes_are_the_secants():
    rng = np.random.default_rng(2)
    x = uneven_grid(rng, 7)
    y = rng.normal(size=x.size)
    table = Table("f", [x], y, method="linear")
    q = np.concatenate([x, rng.uniform(x[0], x[-1], 50)])
    np.testing.assert_allclose(table(q), np.interp(q, x, y), rtol=0, atol=TOL)
    d = derivatives(table)
    for m in range(x.size - 1):
        mid = 0.5 * (x[m] + x[m + 1])
        _, grad, hess = d(mid)
        assert float(grad) == pytest.approx((y[m + 1] - y[m]) / (x[m + 1] - x[m]), abs=TOL)
        assert float(hess) == 0.0


def test_cubic_second_derivative_is_continuous_across_breakpoints():
    rng = np.random.default_rng(3)
    x = uneven_grid(rng, 8)
    table = Table("f", [x], rng.normal(size=x.size))
    d = derivatives(table)
    for xb in x[1:-1]:
        left = [float(v) for v in d(xb - 1e-9)]
        right = [float(v) for v in d(xb + 1e-9)]
        assert right[2] == pytest.approx(left[2], abs=1e-6)
    # while the straight lines' slope jumps there (the test can tell the difference)
    kinked = derivatives(Table("g", [x], np.abs(x - x[3]), method="linear"))
    assert float(kinked(x[3] + 1e-9)[1]) - float(kinked(x[3] - 1e-9)[1]) == pytest.approx(2.0)


# ----------------------------------------------------------------------------- n-D


@pytest.mark.parametrize("ndim", [1, 2, 3, 4])
@pytest.mark.parametrize("method", ["linear", "pchip", "cubic"])
def test_nd_values_match_regular_grid_interpolator(ndim, method):
    rng = np.random.default_rng(10 * ndim + len(method))
    grid = [uneven_grid(rng, n) for n in rng.integers(4, 7, ndim)]
    values = rng.normal(size=[len(axis) for axis in grid])
    table = Table("f", grid, values, method=method)
    reference = RegularGridInterpolator(grid, values, method=RGI_METHOD[method])
    at, between = between_and_at(rng, grid)
    np.testing.assert_allclose(table(*at.T), values.reshape(-1), rtol=0, atol=TOL)
    np.testing.assert_allclose(table(*between.T), reference(between), rtol=0, atol=TOL)


def test_2d_cubic_derivatives_match_rect_bivariate_spline():
    rng = np.random.default_rng(5)
    gx, gy = uneven_grid(rng, 6), uneven_grid(rng, 7)
    values = rng.normal(size=(6, 7))
    reference = RectBivariateSpline(gx, gy, values, s=0)
    d = derivatives(Table("f", [gx, gy], values))
    at, between = between_and_at(rng, [gx, gy], 30)
    for px, py in np.concatenate([at, between]):
        value, grad, hess = (np.array(v).ravel() for v in d([px, py]))
        ev = lambda dx, dy, px=px, py=py: reference(px, py, dx=dx, dy=dy, grid=False)
        np.testing.assert_allclose(value, ev(0, 0), rtol=0, atol=TOL)
        np.testing.assert_allclose(grad, [ev(1, 0), ev(0, 1)], rtol=0, atol=1e-11)
        np.testing.assert_allclose(hess, [ev(2, 0), ev(1, 1), ev(1, 1), ev(0, 2)], rtol=0, atol=1e-10)


@pytest.mark.parametrize("ndim", [2, 3, 4])
@pytest.mark.parametrize("method", ["linear", "cubic"])
def test_nd_gradients_match_tensor_spline_derivatives(ndim, method):
    """RegularGridInterpolator's spline derivatives (nu) with a direct solver, per axis."""
    rng = np.random.default_rng(20 * ndim + len(method))
    grid = [uneven_grid(rng, n) for n in rng.integers(4, 6, ndim)]
    values = rng.normal(size=[len(axis) for axis in grid])
    reference = RegularGridInterpolator(grid, values, method="slinear" if method == "linear" else "cubic",
                                        solver=spsolve)
    d = derivatives(Table("f", grid, values, method=method))
    _, between = between_and_at(rng, grid, 15)
    for point in between:
        grad = np.array(d(point)[1]).ravel()
        for k in range(ndim):
            nu = [0] * ndim
            nu[k] = 1
            assert grad[k] == pytest.approx(float(reference(point, nu=nu)[0]), abs=1e-10)


@pytest.mark.parametrize("ndim", [2, 3])
def test_nd_pchip_gradient(ndim):
    """Along the first axis: the 1-D pchip of the folded values (scipy, exact); along the
    others, whose slopes depend on the folds, a fourth-order central difference of RGI."""
    rng = np.random.default_rng(30 + ndim)
    grid = [uneven_grid(rng, n) for n in rng.integers(4, 7, ndim)]
    values = rng.normal(size=[len(axis) for axis in grid])
    reference = RegularGridInterpolator(grid, values, method="pchip")
    d = derivatives(Table("f", grid, values, method="pchip"))
    _, between = between_and_at(rng, grid, 10)
    step = 1e-5   # small: pchip's slope rule switches branch between some points
    for point in between:
        grad = np.array(d(point)[1]).ravel()
        rest = point[1:]
        folded = [RegularGridInterpolator(grid[1:], values[i], method="pchip")(rest)[0]
                  for i in range(len(grid[0]))]
        assert grad[0] == pytest.approx(float(PchipInterpolator(grid[0], folded)(point[0], 1)), abs=1e-11)
        for k in range(1, ndim):
            e = np.zeros(ndim)
            e[k] = step
            f = lambda s, point=point, e=e: reference(point + s * e)[0]
            central = (8 * (f(1) - f(-1)) - (f(2) - f(-2))) / (12 * step)
            assert grad[k] == pytest.approx(central, abs=1e-7)


# ----------------------------------------------------------------------------- outside


@pytest.mark.parametrize("method", ["linear", "pchip", "cubic"])
def test_clamp_holds_the_face_value_with_zero_derivative_at_every_face(method):
    rng = np.random.default_rng(40)
    grid = [uneven_grid(rng, 5), uneven_grid(rng, 4), uneven_grid(rng, 6)]
    values = rng.normal(size=(5, 4, 6))
    table = Table("f", grid, values, method=method)
    reference = RegularGridInterpolator(grid, values, method=RGI_METHOD[method])
    d = derivatives(table)
    inner = np.array([0.5 * (axis[1] + axis[2]) for axis in grid])
    for k, axis in enumerate(grid):
        for face, beyond in ((axis[0], axis[0] - 0.7), (axis[-1], axis[-1] + 0.7)):
            outside, on_face = inner.copy(), inner.copy()
            outside[k], on_face[k] = beyond, face
            value, grad, _ = d(outside)
            assert float(value) == pytest.approx(reference(on_face)[0], abs=TOL)
            assert float(grad[k]) == 0.0
            assert table(*outside) == pytest.approx(reference(on_face)[0], abs=TOL)


@pytest.mark.parametrize("method", ["linear", "pchip", "cubic"])
def test_linear_extrapolation_continues_the_tangent_plane_at_every_face(method):
    rng = np.random.default_rng(41)
    grid = [uneven_grid(rng, 5), uneven_grid(rng, 6)]
    values = rng.normal(size=(5, 6))
    table = Table("f", grid, values, method=method, extrapolate="linear")
    clamped = derivatives(Table("f", grid, values, method=method))
    inner = np.array([0.5 * (axis[1] + axis[2]) for axis in grid])
    for k, axis in enumerate(grid):
        for face, beyond in ((axis[0], axis[0] - 0.7), (axis[-1], axis[-1] + 0.7)):
            outside, on_face = inner.copy(), inner.copy()
            outside[k], on_face[k] = beyond, face
            face_value, face_grad, _ = clamped(on_face)
            # inside slope at the face, from the clamped table an epsilon inside
            inward = on_face.copy()
            inward[k] += 1e-12 * np.sign(inner[k] - face)
            slope = float(clamped(inward)[1][k]) if method == "linear" else float(face_grad[k])
            expected = float(face_value) + slope * (beyond - face)
            assert table(*outside) == pytest.approx(expected, abs=1e-11)
    # at a corner: value plus both slopes
    corner = np.array([grid[0][-1] + 0.4, grid[1][0] - 0.3])
    face_value, face_grad, _ = clamped([grid[0][-1], grid[1][0]])
    expected = float(face_value) + float(face_grad[0]) * 0.4 - float(face_grad[1]) * 0.3
    if method != "linear":   # straight lines: the one-sided slopes at a corner; checked in 1-D
        assert table(*corner) == pytest.approx(expected, abs=1e-11)


@pytest.mark.parametrize("method, reference", [
    ("cubic", lambda x, y: CubicSpline(x, y)),
    ("pchip", lambda x, y: PchipInterpolator(x, y)),
])
def test_1d_linear_extrapolation_uses_the_interpolants_end_slope(method, reference):
    x = np.array([0.0, 0.4, 1.1, 1.5, 2.6])
    y = np.array([1.0, 0.2, -0.3, 0.8, 2.0])
    spline = reference(x, y)
    table = Table("f", [x], y, method=method, extrapolate="linear")
    assert table(3.6) == pytest.approx(spline(2.6) + spline(2.6, 1) * 1.0, abs=TOL)
    assert table(-0.5) == pytest.approx(spline(0.0) - spline(0.0, 1) * 0.5, abs=TOL)
    line = Table("f", [x], y, method="linear", extrapolate="linear")
    assert line(3.6) == pytest.approx(2.0 + (2.0 - 0.8) / 1.1, abs=TOL)
    assert line(-0.5) == pytest.approx(1.0 + 0.5 * 0.8 / 0.4, abs=TOL)


# ----------------------------------------------------------------------------- shape


@settings(max_examples=60, deadline=None)
@given(steps=st.lists(st.floats(0.05, 5.0), min_size=3, max_size=12),
       rises=st.lists(st.floats(0.0, 10.0), min_size=12, max_size=12),
       decreasing=st.booleans())
def test_pchip_never_overshoots_monotone_data(steps, rises, decreasing):
    x = np.concatenate([[0.0], np.cumsum(steps)])
    y = np.concatenate([[0.0], np.cumsum(rises[:len(steps)])])
    if decreasing:
        y = -y
    table = Table("f", [x], y, method="pchip")
    q = np.linspace(x[0], x[-1], 400)
    f = table(q)
    lo, hi = min(y[0], y[-1]), max(y[0], y[-1])
    assert np.all(f >= lo - 1e-12) and np.all(f <= hi + 1e-12)
    assert np.all(np.diff(f) * (-1 if decreasing else 1) >= -1e-12)
    # within every cell, between its two end values
    cell = np.clip(np.searchsorted(x, q, side="right") - 1, 0, len(x) - 2)
    low = np.minimum(y[cell], y[cell + 1]) - 1e-12
    high = np.maximum(y[cell], y[cell + 1]) + 1e-12
    assert np.all((f >= low) & (f <= high))


# ----------------------------------------------------------------------------- kinds


def test_every_kind_of_argument_gives_the_same_number_back_in_its_kind():
    table = Table("CL", [[0.0, 0.1, 0.2, 0.3], [0.2, 0.5, 0.9, 1.0]],
                  [[0.1, 0.2, 0.3, 0.2], [0.5, 0.6, 0.7, 0.8], [0.9, 1.0, 1.2, 1.1], [1.1, 1.3, 1.4, 1.6]])
    expected = float(table(0.15, 0.6))
    assert isinstance(table(0.15, 0.6), float)
    assert isinstance(table(np.float64(0.15), 1), float)
    dm = table(ca.DM(0.15), 0.6)
    assert isinstance(dm, ca.DM) and float(dm) == pytest.approx(expected, abs=1e-15)
    a, m = ca.SX.sym("a"), ca.MX.sym("m")
    sx = table(a, 0.6)
    assert isinstance(sx, ca.SX)
    assert float(ca.Function("f", [a], [sx])(0.15)) == pytest.approx(expected, abs=1e-15)
    mx = table(m, 0.6)
    assert isinstance(mx, ca.MX)
    assert float(ca.Function("f", [m], [mx])(0.15)) == pytest.approx(expected, abs=1e-15)
    # element-wise: numpy broadcasting, and CasADi matrices of one shape
    grid = table(np.array([[0.15], [0.25]]), np.array([0.3, 0.6, 0.8]))
    assert grid.shape == (2, 3) and grid[0, 1] == pytest.approx(expected, abs=1e-15)
    sxm = ca.SX.sym("a", 2, 2)
    out = table(sxm, 0.6)
    assert isinstance(out, ca.SX) and out.shape == (2, 2)
    f = ca.Function("f", [sxm], [out])
    assert float(f(ca.DM([[0.15, 0.0], [0.3, 0.1]]))[0, 0]) == pytest.approx(expected, abs=1e-15)
    assert table(np.zeros((0,)), np.zeros((0,))).shape == (0,)


def test_a_table_sits_inside_an_sx_model_and_is_differentiated_to_second_order():
    from aerotraj.model import Var, make_model
    CL = Table("CL", [[-0.2, 0.0, 0.1, 0.3, 0.5]], [-0.9, 0.2, 0.7, 1.4, 1.2])
    model = make_model("m", states=[Var("x", "m")], controls=[Var("alpha", "rad")],
                       build=lambda sym: {"x": CL(sym["alpha"]) * sym["x"]})
    spline = CubicSpline(CL.grid[0], CL.values)
    rate = model.derivatives({"x": 2.0}, {"alpha": 0.2})["x"]
    assert rate == pytest.approx(2.0 * float(spline(0.2)), abs=1e-12)
    alpha = ca.SX.sym("alpha")
    second = ca.hessian(CL(alpha), alpha)[0]
    assert float(ca.Function("h", [alpha], [second])(0.2)) == pytest.approx(float(spline(0.2, 2)), abs=1e-10)


# ----------------------------------------------------------------------------- errors

BAD_TABLES = [
    ({"grid": [[0.0, 2.0, 1.0, 3.0]], "values": [1, 2, 3, 4]}, "not strictly increasing"),
    ({"grid": [[0.0, 1.0, 1.0, 3.0]], "values": [1, 2, 3, 4]}, "remove repeats"),
    ({"grid": [[0.0, 1.0, 2.0, 3.0]], "values": [1, 2, 3]}, r"shape \(3,\) but the grid's is \(4,\)"),
    ({"grid": [[0, 1, 2, 3], [0, 1]], "values": np.zeros((2, 4)), "method": "linear"},
     r"shape \(2, 4\) but the grid's is \(4, 2\)"),
    ({"grid": [[0.0, 1.0, 2.0, 3.0]], "values": [1, math.nan, 3, 4]}, r"values\[1\] is nan"),
    ({"grid": [[0.0, 1.0, 2.0, 3.0]], "values": [1, 2, math.inf, 4]}, "must be finite"),
    ({"grid": [[0.0, math.nan, 2.0, 3.0]], "values": [1, 2, 3, 4]}, r"grid\[0\]\[1\] is nan"),
    ({"grid": [[0.0, 1.0, 2.0]], "values": [1, 2, 3]}, "method 'cubic' needs at least 4"),
    ({"grid": [[0.0, 1.0]], "values": [1, 2], "method": "pchip"}, "method 'pchip' needs at least 3"),
    ({"grid": [[0.0]], "values": [1], "method": "linear"}, "needs at least 2"),
    ({"grid": [0.0, 1.0, 2.0, 3.0], "values": [1, 2, 3, 4]}, r"write grid=\[\[0.0, 1.0"),
    ({"grid": [], "values": []}, "1 to 4"),
    ({"grid": [[0, 1]] * 5, "values": np.zeros((2,) * 5), "method": "linear"}, "1 to 4"),
    ({"grid": [[0, 1, 2, 3]], "values": [1, 2, 3, 4], "method": "spline"}, "method must be one of"),
    ({"grid": [[0, 1, 2, 3]], "values": [1, 2, 3, 4], "extrapolate": "nearest"}, "extrapolate must be one of"),
    ({"grid": [[0, 1, 2, 3]], "values": ["a", "b", "c", "d"]}, "values must be an array of numbers"),
    ({"grid": ["abcd"], "values": [1, 2, 3, 4]}, r"grid\[0\] must be a sequence"),
]


@pytest.mark.parametrize("arguments, message", BAD_TABLES)
def test_bad_tables_are_refused_naming_the_table_and_the_fix(arguments, message):
    with pytest.raises(TableError, match=message) as error:
        Table("Cm_de", **arguments)
    assert "'Cm_de'" in str(error.value)


BAD_CALLS = [
    ((0.1,), "takes 2 argument"),
    ((0.1, 0.2, 0.3), "takes 2 argument"),
    ((math.nan, 0.2), "argument 0 holds nan"),
    ((0.1, np.array([0.1, math.inf])), "argument 1 holds inf"),
    ((np.zeros(2), np.zeros(3)), "do not broadcast"),
    ((ca.SX.sym("a"), ca.MX.sym("b")), "cannot mix SX and MX"),
    ((ca.SX.sym("a", 2), ca.SX.sym("b", 3)), "give one shape"),
    (("high", 0.2), "argument 0 must be a number"),
]


@pytest.mark.parametrize("arguments, message", BAD_CALLS)
def test_bad_calls_are_refused_naming_the_table(arguments, message):
    table = Table("CD", [[0, 1, 2, 3], [0, 1, 2, 3]], np.zeros((4, 4)))
    with pytest.raises(TableError, match=message) as error:
        table(*arguments)
    assert "'CD'" in str(error.value)


def test_name_must_be_a_string():
    with pytest.raises(TableError, match="non-empty string"):
        Table("", [[0, 1]], [0, 1], method="linear")


def test_the_tabulated_data_page_runs():
    """Each code block of docs/guide/tables.rst runs as written (its asserts included)."""
    from pathlib import Path

    from test_guide_examples import code_blocks
    page = Path(__file__).resolve().parents[1] / "docs" / "guide" / "tables.rst"
    blocks = code_blocks(page.read_text(encoding="utf-8"))
    assert len(blocks) == 2
    for block in blocks:
        exec(compile(block, str(page), "exec"), {"__name__": "guide"})


@pytest.mark.parametrize("shape", [(3, 4), (3, 3), (4, 3, 5)])
def test_nd_pchip_on_short_axes_is_the_sequential_1d_pchip(shape):
    """Three breakpoints (RegularGridInterpolator wants four): 1-D pchips folded by hand,
    the last axis first; every cell is then a first or a last one on the short axes."""
    rng = np.random.default_rng(sum(shape))
    grid = [uneven_grid(rng, n) for n in shape]
    values = rng.normal(size=shape)
    table = Table("f", grid, values, method="pchip")

    def folded(point):
        data = values
        for k in reversed(range(len(shape))):
            rows = data.reshape(-1, shape[k])
            data = np.array([PchipInterpolator(grid[k], row)(point[k]) for row in rows]).reshape(shape[:k])
        return float(data)

    at, between = between_and_at(rng, grid, 25)
    for point in np.concatenate([at, between]):
        assert table(*point) == pytest.approx(folded(point), abs=TOL)
