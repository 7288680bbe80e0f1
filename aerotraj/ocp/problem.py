"""The problem statement: :class:`OptimalControlProblem`.

A trajectory question about any :class:`~aerotraj.model.Model` is stated with symbols:

* **parameters** (:meth:`~OptimalControlProblem.parameter`, as in CasADi ``Opti`` and
  rockit): numbers the answer depends on and a re-solve may change without rebuilding
  (target range, launch speed). Every model parameter (gravity, wind, K0 …) is a problem
  parameter too, under its own name, defaulting to the model's default;
* **decision variables** (:meth:`~OptimalControlProblem.variable`): static unknowns
  such as the launch elevation θ0 or a free final time; naming a model parameter makes
  that parameter a decision;
* the **span** of the independent variable (:meth:`~OptimalControlProblem.span`), whose
  ends are numbers or expressions of parameters and variables (a decision end is a free final
  time, or a free final range);
* **initial and final conditions** (:meth:`~OptimalControlProblem.initial_state`,
  :meth:`~OptimalControlProblem.initial`, :meth:`~OptimalControlProblem.final`), fixed
  or bounded; states not mentioned are free;
* **path bounds** on states, controls and any expression
  (:meth:`~OptimalControlProblem.bound`);
* an **event** ending a free span where an expression first reaches a value
  (:meth:`~OptimalControlProblem.end_when`: ``h = 35 ft``, ``V = V1``);
* an **objective** with terminal and integral terms
  (:meth:`~OptimalControlProblem.minimize`, :meth:`~OptimalControlProblem.maximize`);
* the **control parametrisation** (``control_degree``, ``continuous_controls``):
  constant on each mesh interval, or a polynomial of degree ``k`` on each interval
  (:class:`~aerotraj.ocp.collocation.ControlScheme`), optionally continuous.

Expressions are CasADi SX expressions of the model's symbols (``model["z_f"]``, outputs
such as ``model["alpha"]``, the independent variable, model parameters) and of the data
and decision symbols; a string names any of these. :meth:`~OptimalControlProblem.build`
transcribes the statement once into a direct-collocation NLP
(:class:`~aerotraj.ocp.transcription.CollocationSolver`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Mapping

import casadi as ca
import numpy as np

from ..model import Model, Var, _unknown
from .collocation import CollocationScheme, ControlScheme
from .errors import ProblemError
from .scaling import check_scale

__all__ = ["OptimalControlProblem", "ProblemError", "Decision", "Condition", "PathBound", "Event", "DIRECTIONS"]

#: How an event's expression reaches its value: from below or from above.
DIRECTIONS = ("rising", "falling")


@dataclass(frozen=True)
class Decision:
    """A static decision variable.

    Attributes
    ----------
    var : Var
        Name, unit and description.
    symbol : casadi.SX
        Its symbol in the problem's expressions.
    lower, upper : float
        Bounds (``±inf`` for none).
    guess : float
        Initial guess for the first solve.
    """

    var: Var
    symbol: ca.SX
    lower: float
    upper: float
    guess: float


@dataclass(frozen=True)
class Condition:
    """A boundary condition ``lower <= expr - offset <= upper`` at the initial or final point.

    ``offset`` is an expression of parameters and variables (``0`` when the bounds are plain
    numbers); ``name`` labels the condition in :meth:`Solution.verify` reports.

    Attributes
    ----------
    name : str
        Label of the condition in reports.
    expr : casadi.SX
        The constrained expression.
    lower, upper : float
        Bounds on ``expr - offset`` (``±inf`` for none).
    offset : casadi.SX
        Expression of parameters and variables subtracted from `expr` (``0`` for plain
        numeric bounds).
    """

    name: str
    expr: ca.SX
    lower: float
    upper: float
    offset: ca.SX


@dataclass(frozen=True)
class PathBound:
    """``lower <= expr - offset <= upper`` at every mesh and collocation point.

    ``name`` labels the bound; ``offset`` is an expression of parameters and variables;
    ``final=False`` leaves the final point out (the side of an event, which its final
    condition meets there: the bound would repeat that row, a degenerate NLP).

    Attributes
    ----------
    name : str
        Label of the condition in reports.
    expr : casadi.SX
        The constrained expression.
    lower, upper : float
        Bounds on ``expr - offset`` (``±inf`` for none).
    offset : casadi.SX
        Expression of parameters and variables subtracted from `expr` (``0`` for plain
        numeric bounds).
    scale : float or None
        The user's scale of its rows (None: automatic, :mod:`aerotraj.ocp.scaling`).
    final : bool
        Whether it holds at the final point too (default) or only before it.
    """

    name: str
    expr: ca.SX
    lower: float
    upper: float
    offset: ca.SX
    scale: float | None = None
    final: bool = True


@dataclass(frozen=True)
class Event:
    """The end of a phase at the first point where an expression reaches a value.

    Attributes
    ----------
    name : str
        Label (``"h = 10.668"``), of its final condition and path bound in reports.
    expr : casadi.SX
        The expression (a state, an output, any expression of the model's symbols).
    value : casadi.SX
        The value it reaches: a number or an expression of parameters and variables.
    direction : {"rising", "falling"}
        ``"rising"``: ``expr <= value`` until the end; ``"falling"``: ``expr >= value``.
    """

    name: str
    expr: ca.SX
    value: ca.SX
    direction: str


def _sx(value, what: str) -> ca.SX:
    if isinstance(value, ca.SX):
        if value.numel() != 1:
            raise ProblemError(f"{what} must be a scalar expression, got shape {value.shape}")
        return value
    if isinstance(value, (ca.MX, ca.DM)):
        raise ProblemError(f"{what} must be an SX expression or a number, got {type(value).__name__}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ProblemError(f"{what} must be a number or an SX expression, got {value!r}") from None
    if math.isnan(number):
        raise ProblemError(f"{what} is NaN")
    return ca.SX(number)


def _number(value, what: str, *, finite: bool = True) -> float:
    """``float(value)``, refusing text that is no number, NaN and (if `finite`) ±inf."""
    if isinstance(value, (ca.SX, ca.MX, ca.DM)) or isinstance(value, (str, bytes)):
        raise ProblemError(f"{what} must be a number, got {value!r}")
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ProblemError(f"{what} must be a number, got {value!r}") from None
    if math.isnan(number) or (finite and math.isinf(number)):
        raise ProblemError(f"{what} must be a finite number, got {number}")
    return number


def _constant_difference(a: ca.SX, b: ca.SX) -> float | None:
    """``a - b`` if it simplifies to a number (``theta0 + 1`` vs ``theta0``), else None."""
    diff = ca.simplify(a - b)
    return float(diff) if diff.is_constant() else None


class OptimalControlProblem:
    """An optimal-control problem on a model, transcribed by direct collocation.

    Parameters
    ----------
    model : Model
        The dynamics ``dx/ds = f(x, u, p)``; ``s`` may be time or, after
        ``model.with_independent("x_f")`` (7.3.37), downrange distance.
    intervals : int
        Number ``N`` of mesh intervals.
    degree : int
        Collocation points per interval.
    points : {"legendre", "radau"}
        Collocation point family (order ``2d`` or ``2d − 1`` at the mesh points).
    mesh : array_like, optional
        Mesh as ``N + 1`` increasing fractions of the span from 0 to 1 (default
        uniform); overrides ``intervals``.
    control_degree : int, optional
        Parametrisation of the controls (:class:`~aerotraj.ocp.collocation.ControlScheme`):
        ``0``, one constant value per interval; ``k`` with ``1 ≤ k ≤ degree``, in each
        interval the Lagrange polynomial of degree ``k`` through its values at ``k + 1``
        Gauss–Lobatto control points (the interval's ends included). Default
        ``min(2, degree − 1)``: quadratic controls for the default cubic collocation,
        chosen by measurement (relative error of the optimum, Legendre degree 3, the
        same Ipopt iterations within ±5; ``benchmarks/ocp_suite.py`` has the problems):

        ==================  ======  ========  ========  ========
        problem             N       ``k=0``   ``k=1``   ``k=2``
        ==================  ======  ========  ========  ========
        brachistochrone     10      1.3e-3    1.4e-10   1.4e-10
        brachistochrone     40      8.0e-5    1.1e-13   1.1e-13
        Goddard (COPS)      10      2.7e-5    6.0e-6    1.3e-6
        Goddard (COPS)      40      8.6e-7    2.3e-7    1.8e-7
        Van der Pol         10      9.1e-2    7.0e-3    2.9e-4
        Van der Pol         40      5.1e-3    9.9e-6    1.1e-6
        ==================  ======  ========  ========  ========

        Piecewise-constant controls cap every problem at second order; degree 2 is
        5–10⁹ times more accurate at the same cost, and ``k ≤ degree − 1`` keeps the
        controls unique. It can cost iterations where a path constraint is active: the
        Navion maximum-range glide of ``tests/test_ocp_limits.py`` (α riding its limit,
        10 intervals) takes 219 Ipopt iterations with ``k = 2`` against 78 with
        ``k = 0`` — and glides 6.6 % farther, the error of the piecewise constants. The same
        polynomials enter the collocation equations and the
        quadrature of the integral cost (both evaluated at the collocation points),
        the path constraints on expressions, the solution's trajectory and its
        re-simulation by :meth:`Solution.verify`. With ``k = degree`` a polynomial has
        one coefficient more than its interval has collocation points, and the
        dynamics and the integral cost see only its values there: discontinuous
        controls are then determined only up to, in each interval, a polynomial
        vanishing at its collocation points, continuous ones up to one such mode
        (which an initial condition on the control removes).
        The states, the cost and the controls at the collocation points are unaffected;
        the polynomials between them, the signal :meth:`Solution.verify` re-simulates,
        are not.
    continuous_controls : bool
        For ``control_degree ≥ 1``: make the controls continuous across the mesh
        points (neighbouring intervals share the value at their common mesh point).
        Default ``False``: each interval has its own polynomial.
    limits : bool
        Apply the model's own limits as path bounds (default ``True``): a model with a
        ``limit_bounds()`` method (an aircraft model: α range, deflections, thrust)
        bounds the path by them; ``False`` lifts them.

    Attributes
    ----------
    model : Model
        The dynamics.
    scheme : CollocationScheme
        Collocation points and coefficients.
    control : ControlScheme
        The control parametrisation.
    mesh : ndarray
        The ``N + 1`` mesh fractions of the span.

    Notes
    -----
    A plain numeric bound on a control (``bound("delta", lower=..., upper=...)``)
    bounds its values at the control points; between them a polynomial of degree
    ``k ≥ 2`` may overshoot (degrees 0 and 1 stay within the bounds everywhere). A
    bound on an expression of the controls is enforced at the mesh and collocation
    points, where the polynomials are evaluated.

    Examples
    --------
    >>> from aerotraj.models import ARROW_7_3_4            # doctest: +SKIP
    >>> m = ARROW_7_3_4.model().with_independent("x_f")    # doctest: +SKIP
    >>> ocp = OptimalControlProblem(m, intervals=10)        # doctest: +SKIP
    >>> R = ocp.parameter("R", 300.0, unit="ft")                  # doctest: +SKIP
    >>> th = ocp.variable("theta0", guess=0.05, lower=0, upper=1.5)   # doctest: +SKIP
    >>> ocp.span(0.0, R)                                     # doctest: +SKIP
    >>> ocp.initial_state({"u": 210.0, "w": 0, "q": 0, "t": 0, "z_f": 0, "theta": th})  # doctest: +SKIP
    >>> ocp.final("z_f", equals=0.0)                         # doctest: +SKIP
    >>> sol = ocp.build().solve()                            # doctest: +SKIP
    """

    def __init__(self, model: Model, *, intervals: int = 20, degree: int = 3, points: str = "legendre",
                 mesh=None, control_degree: int | None = None, continuous_controls: bool = False,
                 limits: bool = True):
        if not isinstance(model, Model):
            raise ProblemError(f"model must be an aerotraj Model, got {type(model).__name__}")
        self.model = model
        self.scheme = CollocationScheme(degree, points)
        if control_degree is None:
            control_degree = min(2, self.scheme.degree - 1)
        self.control = self._control(control_degree, continuous_controls, self.scheme.degree)
        self.mesh = self._mesh(intervals, mesh)
        self.parameters: dict[str, tuple[Var, ca.SX, float]] = {}
        for var in model.parameters:
            self.parameters[var.name] = (var, model[var.name], np.nan if var.default is None else var.default)
        self.variables: dict[str, Decision] = {}
        self.start: ca.SX | None = None
        self.end: ca.SX | None = None
        self.initial_conditions: list[Condition] = []
        self.final_conditions: list[Condition] = []
        self.path_bounds: list[PathBound] = []
        self.events: list[Event] = []
        self.terminal_cost = ca.SX(0)
        self.integral_cost = ca.SX(0)
        self.sense = 1.0
        self._objective_set: str | None = None
        self.scales: dict[str, float] = {}
        self.objective_scale = 1.0
        if not isinstance(limits, (bool, np.bool_)):
            raise ProblemError(f"limits must be True (the model's limits) or False, got {limits!r}")
        for expr, lower, upper, name in (model.limit_bounds() if limits and hasattr(model, "limit_bounds") else ()):
            self.bound(expr, lower=lower, upper=upper, name=name)

    @staticmethod
    def _control(degree, continuous, collocation_degree: int) -> ControlScheme:
        if isinstance(degree, bool) or not isinstance(degree, (int, np.integer)) \
                or not 0 <= degree <= collocation_degree:
            raise ProblemError(f"control_degree must be an integer from 0 (piecewise-constant controls) to the "
                               f"collocation degree {collocation_degree}, got {degree!r}")
        if not isinstance(continuous, (bool, np.bool_)):
            raise ProblemError(f"continuous_controls must be True or False, got {continuous!r}")
        if continuous and degree == 0:
            raise ProblemError("continuous_controls=True needs control_degree >= 1: piecewise-constant "
                               "controls (control_degree=0) cannot be continuous across the mesh points")
        return ControlScheme(int(degree), bool(continuous))

    @staticmethod
    def _mesh(intervals, mesh) -> np.ndarray:
        if mesh is None:
            if isinstance(intervals, bool) or not (isinstance(intervals, (int, np.integer))
                                                   and intervals >= 1):
                raise ProblemError(f"intervals must be a positive integer, got {intervals!r}")
            return np.linspace(0.0, 1.0, int(intervals) + 1)
        try:
            mesh = np.asarray(mesh, dtype=float).reshape(-1)
        except (TypeError, ValueError):
            raise ProblemError(f"mesh must be an array of numbers, got {mesh!r}") from None
        if (mesh.size < 2 or not np.all(np.isfinite(mesh)) or mesh[0] != 0.0 or mesh[-1] != 1.0
                or np.any(np.diff(mesh) <= 0)):
            raise ProblemError("mesh must be increasing fractions of the span from 0.0 to 1.0 "
                               f"(at least two values), got {mesh.tolist()}")
        return mesh

    @property
    def intervals(self) -> int:
        """Number of mesh intervals ``N``."""
        return self.mesh.size - 1

    # -- symbols -------------------------------------------------------------------
    def _check_new_name(self, name: str) -> None:
        if not isinstance(name, str) or not name.isidentifier():
            raise ProblemError(f"name must be an identifier string, got {name!r}")
        taken = set(self.model.signal_names) | set(self.parameters) | set(self.variables)
        if name in taken and name not in self.model.parameter_names:
            raise ProblemError(f"name {name!r} is already used by the model or this problem")

    def parameter(self, name: str, value: float, *, unit: str = "", description: str = "") -> ca.SX:
        """Declare numeric problem parameters: an NLP parameter a re-solve may change.

        Parameters
        ----------
        name : str
            Identifier (not a model signal).
        value : float
            Default value, in the model's units; finite.
        unit, description : str
            Documentation.

        Returns
        -------
        casadi.SX
            Its symbol, for use in expressions.

        Raises
        ------
        ProblemError
            If the name is taken or `value` is not a finite number.
        """
        self._check_new_name(name)
        if name in self.model.parameter_names:
            raise ProblemError(f"{name!r} is a model parameter and already a problem parameter: pass its value to "
                               f"solve(parameters={{{name!r}: ...}})")
        value = _number(value, f"parameter {name!r} value")
        symbol = ca.SX.sym(name)
        self.parameters[name] = (Var(name, unit, description, value), symbol, value)
        return symbol

    def variable(self, name: str, *, guess: float, lower: float = -math.inf, upper: float = math.inf,
                  unit: str = "", description: str = "", scale: float | None = None) -> ca.SX:
        """Declare a static decision variable (launch elevation, free final time, ...).

        Naming a model parameter turns it from a problem parameter into a decision.

        Parameters
        ----------
        name : str
            Identifier.
        guess : float
            Initial guess, finite and within the bounds.
        lower, upper : float
            Bounds (default none); ``lower <= upper``.
        unit, description : str
            Documentation.
        scale : float, optional
            Its typical magnitude, the scale Ipopt sees it in (default automatic, see
            :meth:`scale`).

        Returns
        -------
        casadi.SX
            Its symbol, for use in expressions.

        Raises
        ------
        ProblemError
            If the name is taken, a value is NaN or not a number, the bounds are empty
            or the guess lies outside them.
        """
        self._check_new_name(name)
        if scale is not None:
            self.scales[name] = check_scale(name, scale)
        guess = _number(guess, f"variable {name!r} guess")
        lower = _number(lower, f"variable {name!r} lower", finite=False)
        upper = _number(upper, f"variable {name!r} upper", finite=False)
        if lower == math.inf or upper == -math.inf:
            raise ProblemError(f"variable {name!r}: lower={lower}, upper={upper} admit no value; "
                               f"leave out a side for no bound")
        if lower > upper:
            raise ProblemError(f"variable {name!r}: lower {lower} exceeds upper {upper}")
        if not lower <= guess <= upper:
            raise ProblemError(f"variable {name!r}: guess {guess} is outside its bounds [{lower}, {upper}]")
        if name in self.model.parameter_names:
            var, symbol, _ = self.parameters.pop(name)
        else:
            var, symbol = Var(name, unit, description), ca.SX.sym(name)
        self.variables[name] = Decision(var, symbol, lower, upper, guess)
        return symbol

    def __getitem__(self, name: str) -> ca.SX:
        """Symbol of a model signal, parameter or decision variable by name."""
        if name in self.variables:
            return self.variables[name].symbol
        if name in self.parameters:
            return self.parameters[name][1]
        try:
            return self.model[name]
        except KeyError:
            known = tuple(self.model.signal_names) + tuple(self.parameters) + tuple(self.variables)
            raise ProblemError(_unknown("name", name, known)) from None

    def _expr(self, value, what: str) -> ca.SX:
        return self[value] if isinstance(value, str) else _sx(value, what)

    # -- statement -------------------------------------------------------------------
    def span(self, start, end) -> None:
        """Set the span of the independent variable, ``start < end``.

        Parameters
        ----------
        start, end : float or SX
            Numbers or expressions of parameters and variables; a decision variable as ``end``
            makes the final time (or final range) free.

        Raises
        ------
        ProblemError
            If an end is infinite, NaN, depends on states or controls, or the end is
            provably not after the start (numbers, or expressions differing by one).
        """
        start, end = _sx(start, "span start"), _sx(end, "span end")
        for side, expr in (("start", start), ("end", end)):
            self._check_static(expr, f"span {side}")
            if expr.is_constant() and math.isinf(float(expr)):
                raise ProblemError(f"span {side} must be finite, got {float(expr)}")
        length = _constant_difference(end, start)
        if length is not None and length <= 0:
            raise ProblemError(f"span: the end must exceed the start, got span({start}, {end}) "
                               f"(length {length})")
        self.start, self.end = start, end

    def _check_static(self, expr: ca.SX, what: str) -> None:
        pointwise = ca.vertcat(self.model.x, self.model.u, self.model.s)
        if ca.depends_on(expr, pointwise):
            raise ProblemError(f"{what} may depend only on parameters and decision variables, not on "
                               f"states, controls or the independent variable")

    def _condition(self, cls, name, expr, equals, lower, upper, what):
        e = self._expr(expr, what)
        if name is None:
            name = expr if isinstance(expr, str) else str(e)
        if equals is not None:
            if lower is not None or upper is not None:
                raise ProblemError(f"{what} {name!r}: give either equals= or lower=/upper=, not both")
            fixed = _sx(equals, f"{what} {name!r} equals value")
            if fixed.is_constant() and math.isinf(float(fixed)):
                raise ProblemError(f"{what} {name!r}: equals={float(fixed)} is no value to reach; "
                                   f"give a finite number, or lower=/upper= for a one-sided bound")
            lower = upper = equals
        if lower is None and upper is None:
            raise ProblemError(f"{what} {name!r}: give equals=, lower= or upper=")
        sides = []
        for side, val in (("lower", lower), ("upper", upper)):
            sides.append(None if val is None else _sx(val, f"{what} {name!r} {side} value"))
            if sides[-1] is not None:
                self._check_static(sides[-1], f"{what} {name!r} {side} value")
        lo, hi = sides
        if lo is not None and lo.is_constant() and float(lo) == math.inf:
            raise ProblemError(f"{what} {name!r}: lower=inf admits no value; leave lower out for "
                               f"no bound")
        if hi is not None and hi.is_constant() and float(hi) == -math.inf:
            raise ProblemError(f"{what} {name!r}: upper=-inf admits no value; leave upper out for "
                               f"no bound")
        both = lo is not None and hi is not None
        gap = _constant_difference(hi, lo) if both and not (lo.is_constant() and hi.is_constant()) \
            else None
        if gap is not None and gap < 0:
            raise ProblemError(f"{what} {name!r}: lower {lo} exceeds upper {hi} (by {-gap})")
        numeric = all(s is None or s.is_constant() for s in sides)
        if numeric:
            lo_v = -math.inf if lo is None else float(lo)
            hi_v = math.inf if hi is None else float(hi)
            if lo_v > hi_v:
                raise ProblemError(f"{what} {name!r}: lower {lo_v} exceeds upper {hi_v}")
            return [cls(name, e, lo_v, hi_v, ca.SX(0))]
        if lo is not None and hi is not None and ca.is_equal(lo, hi, 20):
            return [cls(name, e, 0.0, 0.0, lo)]
        out = []
        if lo is not None:
            out.append(cls(name, e, 0.0, math.inf, lo))
        if hi is not None:
            out.append(cls(name, e, -math.inf, 0.0, hi))
        return out

    def initial(self, expr, *, equals=None, lower=None, upper=None, name: str | None = None) -> None:
        """Add an initial condition on a state or expression (fixed or bounded).

        Parameters
        ----------
        expr : str or casadi.SX
            A state, output or parameter name, or an SX expression of the model's symbols and
            the problem's parameters and variables.
        equals : float or SX, optional
            The value to reach (finite), a number or an expression of parameters and variables.
        lower, upper : float or SX, optional
            One-sided or two-sided bounds instead of `equals` (``lower <= upper``).
        name : str, optional
            Label in :meth:`Solution.verify` reports (default: `expr`).
        """
        self.initial_conditions += self._condition(Condition, name, expr, equals, lower, upper,
                                                   "initial condition")

    def initial_state(self, values: Mapping[str, object]) -> None:
        """Fix initial states by name to numbers or expressions of parameters and variables.

        Parameters
        ----------
        values : mapping of state name to float or SX
            E.g. ``{"u": V0, "theta": theta0}``; states not given are free unless
            bounded with :meth:`initial`.
        """
        if not isinstance(values, Mapping):
            raise ProblemError(f"initial_state takes a mapping of state names to values, e.g. "
                               f"{{{self.model.state_names[0]!r}: 0.0}}, got {type(values).__name__}"
                               if self.model.state_names else
                               f"initial_state takes a mapping, got {type(values).__name__}")
        for state, value in values.items():
            if state not in self.model.state_names:
                raise ProblemError(_unknown("state", state, self.model.state_names))
            self.initial(state, equals=value)

    def final(self, expr, *, equals=None, lower=None, upper=None, name: str | None = None) -> None:
        """Add a final condition on a state or expression (fixed or bounded).

        Parameters
        ----------
        expr : str or casadi.SX
            A state, output or parameter name, or an SX expression of the model's symbols and
            the problem's parameters and variables.
        equals : float or SX, optional
            The value to reach (finite), a number or an expression of parameters and variables.
        lower, upper : float or SX, optional
            One-sided or two-sided bounds instead of `equals` (``lower <= upper``).
        name : str, optional
            Label in :meth:`Solution.verify` reports (default: `expr`).
        """
        self.final_conditions += self._condition(Condition, name, expr, equals, lower, upper,
                                                 "final condition")

    def bound(self, expr, *, lower=None, upper=None, name: str | None = None, scale: float | None = None) -> None:
        """Bound a state, control or expression along the whole path.

        Plain numeric bounds on a state or control become bounds of the NLP variables
        (for a control: at its control points, see ``control_degree``); anything else
        becomes a constraint at every mesh and collocation point.

        Parameters
        ----------
        expr : str or casadi.SX
            A state, control, decision or output name, or an SX expression of them.
        lower, upper : float or SX, optional
            Bounds (numbers or expressions of parameters and variables; ``lower <= upper``).
        name : str, optional
            Label in :meth:`Solution.verify` reports (default: `expr`).
        scale : float, optional
            Typical magnitude: of the state, control or decision ``expr`` names (as
            :meth:`scale`), or of the constraint rows of an expression (default
            automatic: the magnitude of its bounds, :mod:`aerotraj.ocp.scaling`).
        """
        bounds = self._condition(PathBound, name, expr, None, lower, upper, "path bound")
        if scale is not None:
            plain = self._scaled_name(self._expr(expr, "path bound"))
            if plain is not None:
                self.scale(plain, scale)
            else:
                bounds = [replace(b, scale=check_scale(b.name, scale)) for b in bounds]
        self.path_bounds += bounds

    def end_when(self, expr, value, *, direction: str, name: str | None = None) -> None:
        """End the span when ``expr`` first reaches ``value``: an event (``h = 35 ft``, ``V = V1``).

        The span's end must be free (``span(start, tf)`` with ``tf`` a decision
        variable). The event is the first crossing, as a terminal event of an
        integrator (scipy's ``solve_ivp`` events) is: the end satisfies
        ``expr = value`` and, before it, the expression stays on the side it comes
        from — ``expr <= value`` along the whole span for a ``"rising"`` event,
        ``expr >= value`` for a ``"falling"`` one (a path bound at every mesh and
        collocation point before the final one). A final condition alone (:meth:`final`) may instead stop
        at a later crossing, wherever the solver's guess leads.

        Parameters
        ----------
        expr : str or casadi.SX
            A state or output name, or an expression of the model's symbols.
        value : float or SX
            The value reached: a number or an expression of parameters and variables
            (a shared decision such as a decision speed ``V1``).
        direction : {"rising", "falling"}
            The expression rises to the value (stays below it before the end) or falls
            to it (stays above it).
        name : str, optional
            Label in reports (default ``"expr = value"``).
        """
        if direction not in DIRECTIONS:
            raise ProblemError(f"end_when: direction must be 'rising' (the expression stays below the value "
                               f"until the end) or 'falling' (above it), got {direction!r}")
        e = self._expr(expr, "event")
        target = _sx(value, "event value")
        if name is None:
            name = f"{expr if isinstance(expr, str) else e} = {value}"
        self.final(e, equals=target, name=f"event {name}")
        lower, upper = (None, target) if direction == "rising" else (target, None)
        before = self._condition(PathBound, f"before event {name}", e, None, lower, upper, "path bound")
        self.path_bounds += [replace(b, final=False) for b in before]
        self.events.append(Event(name, e, target, direction))

    def _scaled_name(self, expr: ca.SX) -> str | None:
        """The name of the state, control or decision ``expr`` is, or None."""
        if expr.is_symbolic():
            for name in (*self.model.state_names, *self.model.control_names, *self.variables):
                if ca.is_equal(expr, self[name]):
                    return name
        return None

    def scale(self, name: str, value: float) -> None:
        """Set the scale of a state, control or decision variable: its typical magnitude.

        Ipopt then sees ``name / value`` instead of ``name`` (and the collocation
        defects of a state divided by the same value), whatever the automatic rule
        (:mod:`aerotraj.ocp.scaling`) would choose. ``solver.scales`` shows every
        scale in use; ``build(scaling=False)`` turns scaling off.

        Parameters
        ----------
        name : str
            A state, control or decision variable.
        value : float
            Positive, in the unit of ``name``.
        """
        names = (*self.model.state_names, *self.model.control_names, *self.variables)
        if name not in names:
            raise ProblemError(_unknown("state, control or decision variable", name, names))
        self.scales[name] = check_scale(name, value)

    def minimize(self, terminal=0.0, integral=0.0) -> None:
        """Minimise ``terminal + ∫ integral ds``.

        Parameters
        ----------
        terminal : float, str or SX
            Expression evaluated at the final point (final states, final value of the
            independent variable, decisions, data).
        integral : float, str or SX
            Integrand, a function of states, controls and the independent variable,
            integrated by the collocation quadrature.

        Raises
        ------
        ProblemError
            If the objective is already stated: a second ``minimize``/``maximize``
            call is refused rather than replacing (silently dropping) the first one
            or adding to it; state the whole objective in one call.
        """
        self._objective(terminal, integral, 1.0)

    def maximize(self, terminal=0.0, integral=0.0) -> None:
        """Maximise ``terminal + ∫ integral ds`` (see :meth:`minimize`).

        Parameters
        ----------
        terminal : float, str or SX
            Expression evaluated at the final point.
        integral : float, str or SX
            Integrand, integrated over the span.

        Raises
        ------
        ProblemError
            If the objective is already stated (see :meth:`minimize`).
        """
        self._objective(terminal, integral, -1.0)

    def _objective(self, terminal, integral, sense: float) -> None:
        if self._objective_set is not None:
            raise ProblemError(
                f"the objective is already stated by {self._objective_set}; a problem has one "
                f"objective: state it in one call, e.g. minimize(terminal=a + b, integral=c + d) "
                f"(maximize(f) is minimize(-f))")
        terminal_cost = self._expr(terminal, "terminal cost")
        integral_cost = self._expr(integral, "integral cost")
        self.terminal_cost, self.integral_cost, self.sense = terminal_cost, integral_cost, sense
        self._objective_set = f"{'minimize' if sense > 0 else 'maximize'}(...)"

    @property
    def has_objective(self) -> bool:
        """An objective is stated (a terminal or integral term that is not zero)."""
        return not (self.terminal_cost.is_zero() and self.integral_cost.is_zero())

    def scale_objective(self, value: float) -> None:
        """Set the objective's scale: Ipopt minimises ``objective / value``.

        The default is 1, not automatic (:mod:`aerotraj.ocp.scaling` says why).

        Parameters
        ----------
        value : float
            Positive: a typical magnitude of the objective.
        """
        self.objective_scale = check_scale("objective", value)

    # -- build -----------------------------------------------------------------------
    def validate(self) -> None:
        """Check that the statement is complete and uses only known symbols."""
        if self.start is None:
            raise ProblemError("no span: call span(start, end) with the limits of the independent "
                               f"variable {self.model.independent.name!r} "
                               f"[{self.model.independent.unit}]")
        decisions = [d.symbol for d in self.variables.values()]
        if self.events and not (decisions and ca.depends_on(self.end, ca.vertcat(*decisions))):
            raise ProblemError(f"the span ends at the event {self.events[0].name!r}, so its end must be free: "
                               f"span(start, tf) with tf = variable('tf', guess=...) (got the end {self.end})")
        known = [self.model.x, self.model.u, self.model.p, self.model.s,
                 *[d.symbol for d in self.variables.values()], *[v[1] for v in self.parameters.values()]]
        known_set = {s.element_hash() for s in ca.symvar(ca.vertcat(*known))}
        exprs = [("span", ca.vertcat(self.start, self.end)), ("terminal cost", self.terminal_cost),
                 ("integral cost", self.integral_cost)]
        exprs += [(f"condition {c.name!r}", ca.vertcat(c.expr, c.offset))
                  for c in self.initial_conditions + self.final_conditions + self.path_bounds]
        for what, e in exprs:
            for s in ca.symvar(e):
                if s.element_hash() not in known_set:
                    raise ProblemError(f"{what} uses the symbol {s} that belongs neither to the model "
                                       f"nor to this problem (made with another model?)")

    def build(self, **options):
        """Transcribe into a direct-collocation NLP and create the Ipopt solver (once).

        Parameters
        ----------
        **options
            Passed to :class:`~aerotraj.ocp.transcription.CollocationSolver`
            (``ipopt`` options, ``tol``; ``scaling=False`` to hand Ipopt the NLP in
            natural units; ``solver``, ``newton_tol``, ``linear_solver`` of the Newton
            solve of a square problem).

        Returns
        -------
        CollocationSolver
            Reusable: ``solve(parameters, guess=...)`` re-solves with new parameter values, warm-started.
        """
        from .transcription import CollocationSolver

        self.validate()
        return CollocationSolver(self, **options)

    def refine(self, *, tol: float = 1e-8, **options):
        """Solve with mesh refinement until the largest relative local defect is below ``tol``.

        See :func:`aerotraj.ocp.refinement.refine` (budget, warm starts, the mesh history
        on ``Solution.refinement``).

        Parameters
        ----------
        tol : float
            Target of the largest relative local defect.
        **options
            ``parameters``, ``guess``, ``max_passes``, ``max_intervals``, ``max_degree``,
            ``check_rtol``, ``nlp_tol`` and build options.
        """
        from .refinement import refine

        self.validate()
        return refine(self, tol=tol, **options)

    def __repr__(self) -> str:
        controls = "" if self.control.degree == 0 else \
            f", {'continuous ' if self.control.continuous else ''}controls of degree {self.control.degree}"
        return (f"OptimalControlProblem({self.model.name!r}, {self.intervals} intervals × "
                f"{self.scheme.points} degree {self.scheme.degree}{controls}, decisions "
                f"[{', '.join(self.variables)}], {len(self.final_conditions)} final conditions)")

