"""Tabulated functions of one to four variables that enter CasADi models (:class:`Table`).

Aircraft and engine data come as tables: lift over angle of attack and Mach, thrust over
Mach and altitude. A :class:`Table` is such a function written as a CasADi expression,
so the same object is evaluated on Python floats, element-wise on numpy arrays, and on
CasADi ``SX`` / ``MX`` / ``DM``, and inside a ``make_model`` build it is differentiated
exactly, to second order, like every other term of the model (``casadi.interpolant``'s
smooth ``"bspline"`` cannot enter ``SX`` at all).

How a table interpolates
------------------------
Along one axis with breakpoints :math:`x_0 < \\dots < x_{n-1}` and cell width
:math:`h_m = x_{m+1} - x_m`, each method is a piecewise polynomial:

``"linear"``
    straight lines between breakpoints, as JSBSim interpolates; continuous only (C⁰):
    the slope jumps at every breakpoint.
``"pchip"``
    the piecewise cubic Hermite interpolant of Fritsch and Carlson (*SIAM J. Numer.
    Anal.* 17, 1980, as in scipy's ``PchipInterpolator``): node slopes are weighted
    harmonic means of the neighbouring secant slopes, zero at a local extremum, so the
    curve never overshoots monotone data; C¹.
``"cubic"``
    the not-a-knot cubic spline (de Boor, *A Practical Guide to Splines*, ch. IV, as in
    scipy's ``CubicSpline``); C², the default for optimisation.

On cell :math:`m`, with :math:`t = (x - x_m)/h_m`, pchip and cubic are the cubic
Hermite form with node values :math:`y` and node slopes :math:`s`

.. math:: f = y_m h_{00}(t) + h_m s_m h_{10}(t) + y_{m+1} h_{01}(t) + h_m s_{m+1} h_{11}(t),

:math:`h_{00} = (1+2t)(1-t)^2`, :math:`h_{10} = t(1-t)^2`, :math:`h_{01} = t^2(3-2t)`,
:math:`h_{11} = t^2(t-1)`. The spline's slopes are a fixed linear map of the values
(:math:`s = S y`, the not-a-knot system solved once for every unit datum), so the spline
and the straight lines are linear in the data: a value is :math:`\\sum_i w_i(x) y_i` with
cardinal weights :math:`w_i`. In several dimensions these apply axis by axis (a tensor
product, as scipy's ``RegularGridInterpolator``): the last axis is interpolated for
every index of the others, then the next axis on the folded values, down to the first.
Pchip slopes depend non-linearly on the data, so after the first fold they are computed
symbolically from the folded values, exactly as ``RegularGridInterpolator(method="pchip")``
does with numbers; a node's slope needs only its neighbours, so a cell needs the values
at the breakpoints ``m-1 .. m+2`` of each axis.

Evaluation: the cell is the count, per axis, of interior breakpoints at or left of the
argument (comparisons: piecewise constant and structurally non-differentiable); a
``casadi.interpolant`` evaluated at the cell's integer number (weights exactly 0 and 1)
looks up what the cell needs (its polynomial coefficients, or for multi-dimensional
pchip its stencil's cell polynomials along the last axis), and enters the SX graph as a
call; the local coordinates and the polynomial are SX arithmetic. So the expression
stays small whatever the size of the table, and every derivative CasADi takes of it is
exact.

Outside the grid
----------------
``extrapolate="clamp"`` holds the end values, as JSBSim does: each argument is clamped
to its axis, :math:`c = \\min(\\max(x, x_0), x_{n-1})`, and the derivative along an axis
is zero beyond it. ``"linear"`` continues the table as its tangent plane at the nearest
grid point, :math:`f(x) = f(c) + \\nabla f(c) \\cdot (x - c)`: along one axis, the end
slope of the interpolant (the end cell's slope for straight lines, the spline's end
slope for the cubic), with the value and the slope continuous across the face.
"""

from __future__ import annotations

import functools
import math
import numbers
import re
from collections.abc import Sequence

import casadi as ca
import numpy as np

__all__ = ["EXTRAPOLATIONS", "FEWEST_BREAKPOINTS", "METHODS", "Table", "TableError"]

METHODS = ("linear", "pchip", "cubic")
EXTRAPOLATIONS = ("clamp", "linear")
#: the fewest breakpoints an axis needs for each method
FEWEST_BREAKPOINTS = {"linear": 2, "pchip": 3, "cubic": 4}
MAX_DIMENSIONS = 4


class TableError(ValueError):
    """A table that cannot be built or called as asked; the message names the table and the fix."""


# ----------------------------------------------------------------------------- one axis


def _secants(breakpoints: Sequence[float]) -> np.ndarray:
    """``D`` with ``D @ y`` the secant slopes ``(y[k+1] - y[k]) / h[k]``."""
    n = len(breakpoints)
    h = np.diff(breakpoints)
    secants = np.zeros((n - 1, n))
    secants[np.arange(n - 1), np.arange(n - 1)] = -1.0 / h
    secants[np.arange(n - 1), np.arange(1, n)] = 1.0 / h
    return secants


def _spline_slopes(breakpoints: Sequence[float]) -> np.ndarray:
    """``S`` with ``S @ y`` the node slopes of the not-a-knot cubic spline through ``y``.

    The interior rows are continuity of the second derivative,
    ``h_i s_{i-1} + 2 (h_{i-1} + h_i) s_i + h_{i-1} s_{i+1} = 3 (h_i δ_{i-1} + h_{i-1} δ_i)``;
    the end rows make the third derivative continuous at the second and the last but one
    breakpoint (not-a-knot).
    """
    n = len(breakpoints)
    h = np.diff(breakpoints)
    secant = _secants(breakpoints)
    lhs = np.zeros((n, n))
    rhs = np.zeros((n, n))
    for i in range(1, n - 1):
        lhs[i, i - 1:i + 2] = h[i], 2.0 * (h[i - 1] + h[i]), h[i - 1]
        rhs[i] = 3.0 * (h[i] * secant[i - 1] + h[i - 1] * secant[i])
    span = h[0] + h[1]
    lhs[0, :2] = h[1], span
    rhs[0] = ((h[0] + 2.0 * span) * h[1] * secant[0] + h[0] ** 2 * secant[1]) / span
    span = h[-1] + h[-2]
    lhs[-1, -2:] = span, h[-2]
    rhs[-1] = (h[-1] ** 2 * secant[-2] + (2.0 * span + h[-1]) * h[-2] * secant[-1]) / span
    return np.linalg.solve(lhs, rhs)


def _pchip_slopes(breakpoints: Sequence[float], y: list) -> list:
    """Fritsch-Carlson node slopes of the columns ``y`` (one per breakpoint; DM or SX).

    Written with CasADi operations so the same rule serves numbers (the first fold) and
    symbols (the folded values of the later axes). Branches that are not taken are kept
    finite (a NaN there would leak into CasADi's derivatives).
    """
    h = np.diff(breakpoints)
    n = len(breakpoints)
    secant = [(y[k + 1] - y[k]) / h[k] for k in range(n - 1)]
    slopes = [None] * n
    for k in range(1, n - 1):
        slopes[k] = _pchip_interior(h[k - 1], h[k], secant[k - 1], secant[k])
    slopes[0] = _pchip_end(h[0], h[1], secant[0], secant[1])
    slopes[-1] = _pchip_end(h[-1], h[-2], secant[-1], secant[-2])
    return slopes


def _pchip_interior(h_left, h_right, left, right):
    """Interior node slope of pchip: the weighted harmonic mean of the two secants, or 0.

    Zero where the secants differ in sign or one is zero (a local extremum or a flat);
    the widths may be numbers or symbols.
    """
    monotone = ca.logic_and(ca.sign(left) == ca.sign(right), left != 0)
    w1, w2 = 2.0 * h_right + h_left, h_right + 2.0 * h_left
    safe_left = ca.if_else(monotone, left, 1.0)
    safe_right = ca.if_else(monotone, right, 1.0)
    return ca.if_else(monotone, (w1 + w2) / (w1 / safe_left + w2 / safe_right), 0.0)


def _pchip_end(h0, h1, m0, m1):
    """End slope of pchip: the three-point estimate, kept the secant's sign and ≤ 3 secants."""
    slope = ((2.0 * h0 + h1) * m0 - h0 * m1) / (h0 + h1)
    flips = ca.sign(slope) != ca.sign(m0)
    steep = ca.logic_and(ca.sign(m0) != ca.sign(m1), ca.fabs(slope) > 3.0 * ca.fabs(m0))
    return ca.if_else(flips, 0.0, ca.if_else(steep, 3.0 * m0, slope))


def _clamp(x, low: float, high: float):
    """``x`` held in ``[low, high]``, passing its derivative on at the ends themselves.

    (``fmin``/``fmax`` would halve it there: CasADi splits a tie's derivative.)
    """
    return ca.if_else(x < low, low, ca.if_else(x > high, high, x))


def _hermite_coefficients(breakpoints: Sequence[float], values: np.ndarray,
                          slopes: np.ndarray) -> np.ndarray:
    """Cell polynomials in the local coordinate ``t`` of cubic Hermite data along axis 0.

    ``values`` and ``slopes`` have the breakpoints on axis 0; the result has the cells on
    axis 0 and the coefficients of ``1, t, t², t³`` on axis 1 (the Hermite form, expanded).
    """
    h = np.diff(breakpoints).reshape((-1,) + (1,) * (values.ndim - 1))
    y0, y1 = values[:-1], values[1:]
    s0, s1 = h * slopes[:-1], h * slopes[1:]
    return np.stack([y0, s0, 3.0 * (y1 - y0) - 2.0 * s0 - s1, 2.0 * (y0 - y1) + s0 + s1], axis=1)


def _cell_coefficients(method: str, breakpoints: Sequence[float], values: np.ndarray) -> np.ndarray:
    """The polynomial of each cell along axis 0 of ``values`` (cells, then coefficients)."""
    if method == "linear":
        return np.stack([values[:-1], values[1:] - values[:-1]], axis=1)
    if method == "cubic":
        slopes = np.tensordot(_spline_slopes(breakpoints), values, axes=1)
    else:
        rows = values.reshape(len(breakpoints), -1).T
        slopes = np.array(ca.horzcat(*_pchip_slopes(breakpoints, [ca.DM(c) for c in rows.T])))
        slopes = slopes.T.reshape(values.shape)
    return _hermite_coefficients(breakpoints, values, slopes)


def _horner(coefficients: ca.SX, local: list) -> ca.SX:
    """The tensor polynomial ``Σ c[a, b, ...] t0^a t1^b ...`` (``coefficients`` in C order)."""
    order = round(coefficients.numel() ** (1.0 / len(local)))
    folded = coefficients
    for t in reversed(local):
        rows = ca.reshape(folded, order, folded.numel() // order).T   # C order: last index fastest
        value = rows[:, order - 1]
        for power in range(order - 2, -1, -1):
            value = rows[:, power] + t * value
        folded = value
    return folded


# ----------------------------------------------------------------------------- the table


def _table_error(name, message):
    return TableError(f"table {name!r}: {message}")


def _check_axis(name: str, k: int, axis, method: str) -> tuple[float, ...]:
    if isinstance(axis, (str, bytes)) or not isinstance(axis, Sequence | np.ndarray):
        raise _table_error(name, f"grid[{k}] must be a sequence of breakpoints, got {axis!r}; "
                                 "write grid=[[x0, x1, ...], ...], one list per dimension")
    try:
        points = np.asarray(axis, dtype=float)
    except (TypeError, ValueError):
        raise _table_error(name, f"grid[{k}] must hold numbers, got {axis!r}") from None
    if points.ndim != 1:
        raise _table_error(name, f"grid[{k}] must be a flat sequence of breakpoints, "
                                 f"got an array of shape {points.shape}")
    if not np.all(np.isfinite(points)):
        bad = int(np.flatnonzero(~np.isfinite(points))[0])
        raise _table_error(name, f"grid[{k}][{bad}] is {points[bad]}; breakpoints must be finite")
    fewest = FEWEST_BREAKPOINTS[method]
    if points.size < fewest:
        raise _table_error(name, f"grid[{k}] has {points.size} breakpoint(s); method {method!r} "
                                 f"needs at least {fewest} per axis (add breakpoints or use "
                                 f"method='linear', which needs 2)")
    steps = np.diff(points)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0])
        raise _table_error(name, f"grid[{k}] is not strictly increasing: breakpoint {i + 1} "
                                 f"({points[i + 1]!r}) does not exceed breakpoint {i} "
                                 f"({points[i]!r}); sort the breakpoints and remove repeats "
                                 "(and reorder values to match)")
    return tuple(float(p) for p in points)


class Table:
    """A function of one to four variables tabulated on a grid, for numbers and CasADi symbols.

    Parameters
    ----------
    name : str
        What the table is (``"CL"``, ``"thrust"``), used in its error messages and as the
        name of its CasADi function.
    grid : sequence of sequences of float
        One strictly increasing sequence of breakpoints per independent variable (1 to 4
        of them), in the units of that variable (angles in [rad]).
    values : array_like of float
        The tabulated values, indexed like the grid in numpy C order: ``values[i][j]``
        belongs to ``(grid[0][i], grid[1][j])``; its shape is
        ``(len(grid[0]), len(grid[1]), ...)``.
    method : {"cubic", "pchip", "linear"}
        ``"cubic"``: the not-a-knot cubic spline, C² (the default: what an optimiser
        wants); ``"pchip"``: the shape-preserving cubic (C¹, never overshoots monotone
        data); ``"linear"``: straight lines as JSBSim interpolates (C⁰).
    extrapolate : {"clamp", "linear"}
        Outside the grid: ``"clamp"`` holds the end values (as JSBSim does; zero
        derivative there) or ``"linear"`` continues with the end slopes (the tangent
        plane at the nearest grid point).

    Raises
    ------
    TableError
        Naming the table and the fix: a grid that is not strictly increasing, too few
        breakpoints for the method, ``values`` not of the grid's shape, NaN or infinity
        in the grid or the values, an unknown method or extrapolation.

    Notes
    -----
    Call it with one argument per dimension: Python numbers give a float, numpy arrays
    (broadcast together) an array element-wise, CasADi ``SX``, ``MX`` or ``DM`` a matrix
    of the same kind, element-wise. The interpolation is described in the module
    docstring.

    Examples
    --------
    >>> import casadi as ca
    >>> from aerotraj.tables import Table
    >>> CL = Table("CL", [[-0.1, 0.0, 0.1, 0.2]], [-0.4, 0.1, 0.6, 1.0])
    >>> round(CL(0.05), 6)
    0.353125
    >>> alpha = ca.SX.sym("alpha")
    >>> dCL = ca.jacobian(CL(alpha), alpha)     # exact, in the model's SX graph
    """

    def __init__(self, name: str, grid, values, *, method: str = "cubic",
                 extrapolate: str = "clamp"):
        if not isinstance(name, str) or not name.strip():
            raise TableError(f"a table's name must be a non-empty string, got {name!r}")
        if method not in METHODS:
            raise _table_error(name, f"method must be one of {', '.join(map(repr, METHODS))}, "
                                     f"got {method!r}")
        if extrapolate not in EXTRAPOLATIONS:
            raise _table_error(name, "extrapolate must be one of "
                                     f"{', '.join(map(repr, EXTRAPOLATIONS))}, got {extrapolate!r}")
        if isinstance(grid, (str, bytes)) or not isinstance(grid, Sequence | np.ndarray):
            raise _table_error(name, f"grid must be a list of breakpoint sequences, got {grid!r}")
        if len(grid) and all(isinstance(axis, numbers.Real) for axis in grid):
            raise _table_error(name, "grid must be a list of breakpoint sequences, one per "
                                     f"dimension; for a table of one variable write grid=[{list(grid)!r}]")
        if not 1 <= len(grid) <= MAX_DIMENSIONS:
            raise _table_error(name, f"grid has {len(grid)} axes; a table has 1 to {MAX_DIMENSIONS}")
        self._name = name
        self._method = method
        self._extrapolate = extrapolate
        self._grid = tuple(_check_axis(name, k, axis, method) for k, axis in enumerate(grid))
        shape = tuple(len(axis) for axis in self._grid)
        try:
            data = np.array(values, dtype=float)
        except (TypeError, ValueError):
            raise _table_error(name, "values must be an array of numbers of shape "
                                     f"{shape} (one per grid point)") from None
        if data.shape != shape:
            raise _table_error(name, f"values have shape {data.shape} but the grid's is {shape} "
                                     "(len of each grid axis, in order; values[i][j] belongs "
                                     "to (grid[0][i], grid[1][j]))")
        if not np.all(np.isfinite(data)):
            bad = tuple(int(i) for i in np.argwhere(~np.isfinite(data))[0])
            raise _table_error(name, f"values{list(bad)} is {data[bad]}; every value must be finite")
        data.setflags(write=False)
        self._values = data
        symbols = [ca.SX.sym(f"x{k}") for k in range(len(shape))]
        self._function = ca.Function(self._function_name(), symbols, [self._expression(symbols)],
                                     [f"x{k}" for k in range(len(shape))], ["value"])
        self._maps: dict[int, ca.Function] = {}

    # -- what it is

    @property
    def name(self) -> str:
        """The table's name."""
        return self._name

    @property
    def grid(self) -> tuple[tuple[float, ...], ...]:
        """The breakpoints of each axis."""
        return self._grid

    @property
    def values(self) -> np.ndarray:
        """The tabulated values (read-only), of shape ``(len(grid[0]), ...)``."""
        return self._values

    @property
    def method(self) -> str:
        """``"linear"``, ``"pchip"`` or ``"cubic"``."""
        return self._method

    @property
    def extrapolate(self) -> str:
        """``"clamp"`` or ``"linear"``."""
        return self._extrapolate

    @property
    def ndim(self) -> int:
        """The number of independent variables."""
        return len(self._grid)

    @property
    def function(self) -> ca.Function:
        """The table as a CasADi function of scalars ``x0, x1, ...`` (an ``SX`` graph)."""
        return self._function

    def _key(self):
        return (self._name, self._grid, self._values.tobytes(), self._method, self._extrapolate)

    def __eq__(self, other) -> bool:
        return isinstance(other, Table) and self._key() == other._key()

    def __hash__(self) -> int:
        return hash(self._key())

    def __reduce__(self):
        # rebuilt from its data (a worker process gets the same table, not CasADi objects)
        return functools.partial(Table, method=self._method, extrapolate=self._extrapolate), \
            (self._name, [list(axis) for axis in self._grid], self._values.tolist())

    def __repr__(self) -> str:
        shape = "x".join(str(len(axis)) for axis in self._grid)
        return (f"Table({self._name!r}, {shape}, method={self._method!r}, "
                f"extrapolate={self._extrapolate!r})")

    # -- the expression

    def _expression(self, symbols):
        """The table's value at the scalar symbols: clamped, then continued as asked."""
        inside = [_clamp(x, axis[0], axis[-1]) for axis, x in zip(self._grid, symbols)]
        evaluate = self._stencils if self._method == "pchip" and self.ndim > 1 else self._piecewise
        if self._extrapolate == "clamp":
            return evaluate(inside)
        # continue as the tangent plane at the nearest grid point: f(c) + ∇f(c)·(x - c)
        nearest = [ca.SX.sym(f"c{k}") for k in range(self.ndim)]
        value = evaluate(nearest)
        tangent = ca.Function("tangent", nearest, [value, ca.gradient(value, ca.vertcat(*nearest))])
        value, slope = tangent(*inside)
        return value + ca.dot(slope, ca.vertcat(*symbols) - ca.vertcat(*inside))

    def _piecewise(self, points):
        """A tensor product of fixed cell polynomials (straight lines, the spline, 1-D pchip).

        The cell along each axis is the count of interior breakpoints at or left of the
        argument (comparisons: piecewise constant, structurally non-differentiable, so
        CasADi never differentiates what they select); a CasADi linear interpolant,
        evaluated at the cell's integer number, looks up the cell's polynomial
        coefficients, left ends and inverse widths (its weights are exactly 0 and 1) and
        enters the SX graph as a call. The local coordinates ``t_k = (x_k - x_m) / h_m``
        and the polynomial are SX arithmetic, so every derivative is exact.
        """
        found = self._look_up()(self._cell(points))
        width = found.numel() - 2 * self.ndim
        local = [(x - found[width + 2 * k]) * found[width + 2 * k + 1] for k, x in enumerate(points)]
        return _horner(found[:width], local)

    def _look_up(self) -> ca.Function:
        """The cell look-up: per cell, its polynomial data, then per axis x_m and 1/h_m.

        The polynomial data are the tensor coefficients (C order) of the cell, or for
        pchip in several dimensions the last axis's cell polynomials of the cell's
        stencil rows followed (after x_m, 1/h_m) by ``h_{m-1}, h_m, h_{m+1}``, *first*,
        *last* of each other axis (see :meth:`_stencils`).
        """
        cells = [len(a) - 1 for a in self._grid]
        where = [i.ravel() for i in np.meshgrid(*(np.arange(n) for n in cells), indexing="ij")]
        ends = [np.stack([np.asarray(a)[i], 1.0 / np.diff(a)[i]], axis=1) for a, i in zip(self._grid, where)]
        if self._method == "pchip" and self.ndim > 1:
            parts = [self._stencil_polynomials(), *ends]
            for axis, i in zip(self._grid[:-1], where):
                h = np.concatenate([[1.0], np.diff(axis), [1.0]])      # 1.0: no cell there (unused)
                parts.append(np.stack([h[i], h[i + 1], h[i + 2], i == 0, i == len(axis) - 2], axis=1))
        else:
            data = self._values
            for k, axis in enumerate(self._grid):       # cells and coefficients along axis k
                data = np.moveaxis(_cell_coefficients(self._method, axis, np.moveaxis(data, 2 * k, 0)),
                                   (0, 1), (2 * k, 2 * k + 1))
            # (cell_0, c_0, cell_1, c_1, ...) -> (cells, coefficients), both in C order
            data = data.transpose([2 * k for k in range(self.ndim)] + [2 * k + 1 for k in range(self.ndim)])
            parts = [data.reshape(math.prod(cells), -1), *ends]
        table = np.hstack([np.asarray(part, dtype=float) for part in parts])
        if table.shape[0] == 1:                     # an interpolant needs two grid points
            table = np.vstack([table, table])
        numbers = np.arange(table.shape[0], dtype=float)
        return ca.interpolant(f"{self._function_name()}_cells", "linear", [list(numbers)],
                              table.T.ravel(order="F"), {"lookup_mode": ["exact"]})

    def _stencil_polynomials(self) -> np.ndarray:
        """Per cell, the last axis's pchip cell polynomials of its ``4^(d-1)`` stencil rows.

        A row of the stencil is a choice of breakpoint ``m-1 .. m+2`` (clipped to the axis)
        on each axis but the last; the polynomials are those of ``_cell_coefficients``.
        """
        last = np.moveaxis(_cell_coefficients("pchip", self._grid[-1], np.moveaxis(self._values, -1, 0)),
                           (0, 1), (-2, -1))                  # (n_0, ..., n_{d-2}, cells, 4)
        ndim = self.ndim
        index = []
        for k, axis in enumerate(self._grid[:-1]):
            stencil = np.clip(np.arange(len(axis) - 1)[:, None] + np.arange(-1, 3), 0, len(axis) - 1)
            shape = [1] * (2 * ndim)
            shape[2 * k:2 * k + 2] = stencil.shape
            index.append(stencil.reshape(shape))
        for position, size in ((2 * ndim - 2, len(self._grid[-1]) - 1), (2 * ndim - 1, 4)):
            shape = [1] * (2 * ndim)
            shape[position] = size
            index.append(np.arange(size).reshape(shape))
        blocks = last[tuple(index)]        # (cells_0, 4, ..., cells_{d-2}, 4, cells_last, 4)
        order = [2 * k for k in range(ndim)] + [2 * k + 1 for k in range(ndim)]
        return blocks.transpose(order).reshape(math.prod(len(a) - 1 for a in self._grid), -1)

    def _function_name(self) -> str:
        return "table_" + re.sub(r"\W", "_", self._name)

    def _cell(self, points):
        """The cell's flat number (C order): per axis, the interior breakpoints at or left of it.

        Comparisons are piecewise constant and structurally non-differentiable, so CasADi
        never differentiates what the number selects.
        """
        cell, stride = 0, 1
        for k in reversed(range(self.ndim)):
            axis = self._grid[k]
            cell += stride * sum(points[k] >= breakpoint for breakpoint in axis[1:-1])
            stride *= len(axis) - 1
        return cell

    def _stencils(self, points):
        """Pchip in several dimensions: axis by axis, the last first, as scipy does.

        After the first axis the data are values at the query point, and pchip's node
        slopes depend on them non-linearly; but a cell's slopes need only the values at
        the four breakpoints ``m-1 .. m+2`` of each axis. The look-up returns, for the
        cell, the last axis's cell polynomials of those ``4^(d-1)`` rows (their slopes
        precomputed from the data), and per axis the widths around the cell and whether
        it is the first or the last; each later axis is then folded symbolically on four
        values per row.
        """
        found = self._look_up()(self._cell(points))
        ndim, rows = self.ndim, 4 ** (self.ndim - 1)
        local = [(x - found[4 * rows + 2 * k]) * found[4 * rows + 2 * k + 1] for k, x in enumerate(points)]
        polynomials = ca.reshape(found[:4 * rows], 4, rows).T          # one row per stencil
        value = polynomials[:, 3]
        for power in (2, 1, 0):
            value = polynomials[:, power] + local[-1] * value
        folded = value
        widths = found[4 * rows + 2 * ndim:]
        for k in reversed(range(ndim - 1)):
            before, width, after, first, last = ca.vertsplit(widths[5 * k:5 * k + 5])
            stencil = ca.reshape(folded, 4, folded.numel() // 4).T      # rows over axis k's stencil
            v = [stencil[:, i] for i in range(4)]
            secants = [(v[1] - v[0]) / before, (v[2] - v[1]) / width, (v[3] - v[2]) / after]
            start = ca.if_else(first, _pchip_end(width, after, secants[1], secants[2]),
                               _pchip_interior(before, width, secants[0], secants[1]))
            end = ca.if_else(last, _pchip_end(width, before, secants[1], secants[0]),
                             _pchip_interior(width, after, secants[1], secants[2]))
            t = local[k]
            rest = 1 - t
            folded = (v[1] * ((1 + 2 * t) * rest * rest) + width * start * (t * rest * rest)
                      + v[2] * (t * t * (3 - 2 * t)) - width * end * (t * t * rest))
        return folded

    # -- calling it

    def __call__(self, *args):
        """The table's value at ``args``, one per dimension.

        Parameters
        ----------
        *args : float, numpy.ndarray, casadi.SX, casadi.MX or casadi.DM
            One argument per dimension, in the order of ``grid``. Numbers and arrays
            broadcast together; CasADi matrices must share one shape (or be scalars).

        Returns
        -------
        float, numpy.ndarray or casadi matrix
            The value, element-wise, of the kind of the arguments.
        """
        if len(args) != self.ndim:
            raise _table_error(self._name, f"takes {self.ndim} argument(s), one per grid axis, "
                                           f"got {len(args)}; call it as "
                                           f"{self._name}({', '.join(f'x{k}' for k in range(self.ndim))})")
        symbolic = [a for a in args if isinstance(a, (ca.SX, ca.MX))]
        if symbolic or any(isinstance(a, ca.DM) for a in args):
            return self._call_casadi(args, symbolic)
        return self._call_numbers(args)

    def _mapped(self, count: int) -> ca.Function:
        if count not in self._maps:
            if len(self._maps) > 16:
                self._maps.clear()
            self._maps[count] = self._function.map(count)
        return self._maps[count]

    def _call_casadi(self, args, symbolic):
        kinds = {type(a) for a in symbolic}
        if len(kinds) > 1:
            raise _table_error(self._name, "cannot mix SX and MX arguments; build the model in "
                                           "one of them")
        kind = kinds.pop() if kinds else ca.DM
        matrices = []
        for k, a in enumerate(args):
            if not isinstance(a, (ca.SX, ca.MX, ca.DM)):
                a = self._number(k, a)
            matrices.append(a if isinstance(a, kind) else kind(a))
        shapes = {m.shape for m in matrices if m.shape != (1, 1)}
        if len(shapes) > 1:
            raise _table_error(self._name, f"arguments have shapes {sorted(shapes)}; give one "
                                           "shape (or scalars)")
        if kind is ca.DM:
            for k, m in enumerate(matrices):
                self._check_finite(k, np.array(m))
        if not shapes:
            return self._function(*matrices)
        rows, cols = shapes.pop()
        count = rows * cols
        flat = [ca.repmat(m, 1, count) if m.shape == (1, 1) else ca.vec(m).T for m in matrices]
        return ca.reshape(self._mapped(count)(*flat), rows, cols)

    def _number(self, k, a):
        try:
            return np.asarray(a, dtype=float)
        except (TypeError, ValueError):
            raise _table_error(self._name, f"argument {k} must be a number, an array or a CasADi "
                                           f"matrix, got {a!r}") from None

    def _check_finite(self, k, a):
        if not np.all(np.isfinite(a)):
            raise _table_error(self._name, f"argument {k} holds {a[~np.isfinite(a)].flat[0]}; "
                                           "a table is evaluated at finite numbers only")

    def _call_numbers(self, args):
        arrays = [self._number(k, a) for k, a in enumerate(args)]
        for k, a in enumerate(arrays):
            self._check_finite(k, a)
        try:
            arrays = np.broadcast_arrays(*arrays)
        except ValueError:
            raise _table_error(self._name, "argument shapes "
                                           f"{[a.shape for a in arrays]} do not broadcast together") from None
        shape = arrays[0].shape
        if not shape:
            return float(self._function(*(float(a) for a in arrays)))
        count = math.prod(shape)
        if count == 0:
            return np.zeros(shape)
        out = self._mapped(count)(*(ca.DM(a.reshape(1, -1)) for a in arrays))
        return np.array(out).reshape(shape)
