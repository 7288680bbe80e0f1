"""The :class:`Model` type: one symbolic right-hand side, four uses.

A flight model is a CasADi SX expression ``dx/ds = f(x, u, p)`` with named, unit-
annotated states ``x``, controls ``u`` and parameters ``p``, and an independent variable
``s`` (time unless the model was transformed). The same expression is integrated by
CVODES, transcribed by collocation, set to zero by trim and differentiated by
linearize; nothing downstream re-derives the dynamics.

Transformations return new models (models are immutable):

* :meth:`Model.with_independent` changes the independent variable to a monotonic
  state (Phillips 7.3.37–7.3.39); the old independent variable becomes a state.
* :meth:`Model.fix` substitutes numeric values for parameters and removes them.
* :meth:`Model.with_outputs` adds named output expressions.

Outputs (airspeed, angle of attack, height, ...) and guards (conditions the equations
need, such as ``cos θ ≠ 0`` for Euler angles) are functions of ``(x, u, p, s)``.
"""

from __future__ import annotations

import difflib
import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Callable, Iterable, Mapping, Sequence

import casadi as ca
import numpy as np

__all__ = ["Var", "Guard", "Model", "make_model", "SingularityError", "ModelInputError"]


class ModelInputError(ValueError):
    """A state, control or parameter value given by the user is malformed."""


class SingularityError(ArithmeticError):
    """The equations of a model are singular (or invalid) at the requested point."""


@dataclass(frozen=True)
class Var:
    """A named model variable.

    Parameters
    ----------
    name : str
        Identifier, from the book where it has one (``u``, ``theta``, ``x_f``).
    unit : str
        Unit in the model's consistent unit system (``"ft/s"``, ``"rad"``, ``""``).
    description : str
        One line for tables, plot labels and docs.
    default : float or None
        Default value (used for parameters); ``None`` means the user must give it.
    """

    name: str
    unit: str = ""
    description: str = ""
    default: float | None = None


@dataclass(frozen=True)
class Guard:
    """A condition the model's equations need: valid while ``expr > 0``.

    Parameters
    ----------
    name : str
        Short identifier (``"gimbal_lock"``).
    expr : casadi.SX
        Scalar expression of the model's ``x, u, p, s`` symbols.
    message : str
        What is wrong when ``expr <= 0`` and what to do instead.
    """

    name: str
    expr: ca.SX
    message: str


def _names(vars_: Sequence[Var]) -> tuple[str, ...]:
    return tuple(v.name for v in vars_)


def _unknown(kind: str, name: str, known: Sequence[str]) -> str:
    close = difflib.get_close_matches(name, known, n=3)
    hint = f" Did you mean {', '.join(map(repr, close))}?" if close else ""
    return f"unknown {kind} {name!r}.{hint} Known {kind}s: {', '.join(known)}."


@dataclass(frozen=True, eq=False)
class Model:
    """An immutable symbolic flight model ``dx/ds = f(x, u, p)``.

    Parameters
    ----------
    name : str
        Human-readable model name.
    states, controls, parameters : tuple of Var
        Ordered variables; the symbol vectors ``x``, ``u``, ``p`` follow this order.
    x, u, p : casadi.SX
        Column vectors of the state, control and parameter symbols.
    s : casadi.SX
        Scalar symbol of the independent variable.
    independent : Var
        Name, unit and description of the independent variable.
    rhs : casadi.SX
        ``dx/ds`` as an expression of ``x, u, p`` (autonomous: no ``s``).
    outputs : tuple of Var
        Named outputs; ``y`` holds their expressions (of ``x, u, p, s``).
    y : casadi.SX
        Column of output expressions.
    guards : tuple of Guard
        Validity conditions checked by numeric evaluation and by the consumers.
    air_velocity : tuple of str
        The states that are the velocity relative to the air mass (``u, v, w`` of
        7.3.14), if any; where two phases' winds differ, these jump and the ground
        velocity carries across (:mod:`aerotraj.ocp.airmass`).
    ground_position : tuple of str
        The position states whose rates are the velocity relative to the ground
        (``x_f, y_f, z_f``), one per ``air_velocity`` state.
    """

    name: str
    states: tuple[Var, ...]
    controls: tuple[Var, ...]
    parameters: tuple[Var, ...]
    x: ca.SX
    u: ca.SX
    p: ca.SX
    s: ca.SX
    independent: Var
    rhs: ca.SX
    outputs: tuple[Var, ...] = ()
    y: ca.SX = field(default_factory=lambda: ca.SX(0, 1))
    guards: tuple[Guard, ...] = ()
    air_velocity: tuple[str, ...] = ()
    ground_position: tuple[str, ...] = ()

    def __post_init__(self):
        for kind in ("air_velocity", "ground_position"):
            stray = [n for n in getattr(self, kind) if n not in self.state_names]
            if stray:
                raise ValueError(f"{kind} names {stray[0]!r}, which is not a state of model {self.name!r}")
        if len(self.air_velocity) != len(self.ground_position):
            raise ValueError(f"air_velocity {self.air_velocity} and ground_position {self.ground_position} "
                             f"must name as many states")
        for kind, vars_, sym in (("state", self.states, self.x), ("control", self.controls, self.u),
                                 ("parameter", self.parameters, self.p)):
            if sym.shape != (len(vars_), 1) and not (len(vars_) == 0 and sym.numel() == 0):
                raise ValueError(f"{kind} symbols have shape {sym.shape}, expected ({len(vars_)}, 1)")
            if not sym.is_valid_input():
                raise ValueError(f"{kind} vector must consist of purely symbolic SX elements")
        if self.rhs.shape != (len(self.states), 1):
            raise ValueError(f"rhs has shape {self.rhs.shape}, expected ({len(self.states)}, 1)")
        if self.y.numel() != len(self.outputs):
            raise ValueError(f"{len(self.outputs)} outputs named but y has {self.y.numel()} rows")
        if ca.depends_on(self.rhs, self.s):
            raise ValueError("rhs must not depend on the independent variable s (autonomous models)")
        names = self.state_names + self.control_names + self.parameter_names + self.output_names
        names += (self.independent.name,)
        dupes = sorted({n for n in names if names.count(n) > 1})
        if dupes:
            raise ValueError(f"duplicate variable names in model {self.name!r}: {dupes}")

    # -- names -----------------------------------------------------------------------
    @property
    def state_names(self) -> tuple[str, ...]:
        """Ordered state names."""
        return _names(self.states)

    @property
    def control_names(self) -> tuple[str, ...]:
        """Ordered control names."""
        return _names(self.controls)

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Ordered parameter names."""
        return _names(self.parameters)

    @property
    def output_names(self) -> tuple[str, ...]:
        """Ordered output names."""
        return _names(self.outputs)

    @property
    def nx(self) -> int:
        """Number of states."""
        return len(self.states)

    @property
    def nu(self) -> int:
        """Number of controls."""
        return len(self.controls)

    @property
    def np(self) -> int:
        """Number of parameters."""
        return len(self.parameters)

    def var(self, name: str) -> Var:
        """The :class:`Var` describing any state, control, parameter, output or ``s``.

        Parameters
        ----------
        name : str
            A state, control, parameter or output name, or the independent variable's.
        """
        for v in (self.independent, *self.states, *self.controls, *self.parameters, *self.outputs):
            if v.name == name:
                return v
        raise KeyError(_unknown("signal", name, self.signal_names))

    @property
    def signal_names(self) -> tuple[str, ...]:
        """Every name the model knows: independent, states, controls, parameters, outputs."""
        return ((self.independent.name,) + self.state_names + self.control_names
                + self.parameter_names + self.output_names)

    def state_index(self, name: str) -> int:
        """Position of state ``name`` in ``x``.

        Parameters
        ----------
        name : str
            A state name.
        """
        try:
            return self.state_names.index(name)
        except ValueError:
            raise KeyError(_unknown("state", name, self.state_names)) from None

    @cached_property
    def symbols(self) -> dict[str, ca.SX]:
        """Every symbol and output expression by name (for building expressions)."""
        out = {self.independent.name: self.s}
        for vars_, vec in ((self.states, self.x), (self.controls, self.u), (self.parameters, self.p),
                           (self.outputs, self.y)):
            out.update({v.name: vec[i] for i, v in enumerate(vars_)})
        return out

    def __getitem__(self, name: str) -> ca.SX:
        """Symbol (or output expression) ``name``: ``model["theta"]``."""
        try:
            return self.symbols[name]
        except KeyError:
            raise KeyError(_unknown("signal", name, self.signal_names)) from None

    # -- CasADi functions ------------------------------------------------------------
    @cached_property
    def f(self) -> ca.Function:
        """Right-hand side ``f(x, u, p) -> xdot`` as a CasADi Function (from SX)."""
        return ca.Function("f", [self.x, self.u, self.p], [self.rhs], ["x", "u", "p"], ["xdot"])

    @cached_property
    def h(self) -> ca.Function:
        """Outputs ``h(x, u, p, s) -> y`` as a CasADi Function (from SX)."""
        return ca.Function("h", [self.x, self.u, self.p, self.s], [self.y], ["x", "u", "p", "s"], ["y"])

    @cached_property
    def guard_function(self) -> ca.Function:
        """Guard values ``g(x, u, p, s)`` (valid while every element is positive)."""
        expr = ca.vertcat(*[g.expr for g in self.guards]) if self.guards else ca.SX(0, 1)
        return ca.Function("guards", [self.x, self.u, self.p, self.s], [expr], ["x", "u", "p", "s"], ["g"])

    def function(self, name: str, expressions: Mapping[str, ca.SX] | Sequence[str]) -> ca.Function:
        """A CasADi Function ``(x, u, p, s) -> expressions``.

        Parameters
        ----------
        name : str
            Name of the Function.
        expressions : mapping of str to SX, or sequence of signal names
            Expressions of the model symbols; names are looked up with ``model[name]``.
        """
        if not isinstance(expressions, Mapping):
            expressions = {n: self[n] for n in expressions}
        return ca.Function(name, [self.x, self.u, self.p, self.s], list(expressions.values()),
                           ["x", "u", "p", "s"], list(expressions.keys()))

    # -- numeric vectors by name -----------------------------------------------------
    def _vector(self, kind: str, vars_: Sequence[Var], values, *, use_defaults: bool) -> np.ndarray:
        names = _names(vars_)
        if values is None:
            values = {}
        if isinstance(values, Mapping):
            unknown = [k for k in values if k not in names]
            if unknown:
                raise ModelInputError(_unknown(kind, unknown[0], names))
            out = []
            for v in vars_:
                if v.name in values:
                    out.append(values[v.name])
                elif use_defaults and v.default is not None:
                    out.append(v.default)
                else:
                    raise ModelInputError(f"{kind} {v.name!r} [{v.unit}] ({v.description}) has no "
                                          f"value: give it by name")
            vec = np.array([_as_float(kind, n, val) for n, val in zip(names, out)])
        else:
            vec = np.asarray(values, dtype=float).reshape(-1)
            if vec.size != len(names):
                raise ModelInputError(f"{kind} vector has {vec.size} elements, model {self.name!r} "
                                      f"has {len(names)}: {', '.join(names)}")
        bad = [n for n, val in zip(names, vec) if not math.isfinite(val)]
        if bad:
            raise ModelInputError(f"{kind} {bad[0]!r} is not finite ({vec[names.index(bad[0])]})")
        return vec

    def state_vector(self, values) -> np.ndarray:
        """States as a vector, from a mapping by name (all required) or a sequence.

        Parameters
        ----------
        values : mapping or sequence of float
            Every state by name, or all of them in model order.
        """
        return self._vector("state", self.states, values, use_defaults=False)

    def control_vector(self, values=None) -> np.ndarray:
        """Controls as a vector, from a mapping by name (all required) or a sequence.

        Parameters
        ----------
        values : mapping or sequence of float, optional
            Every control by name, or all of them in model order (None for a model without
            controls).
        """
        return self._vector("control", self.controls, values, use_defaults=False)

    def parameter_vector(self, values=None) -> np.ndarray:
        """Parameters as a vector: defaults overridden by ``values`` (mapping or sequence).

        Parameter-only guards (positive weight, positive-definite inertia, ...) are
        checked here, so a bad value is reported by name before any solver runs.

        Parameters
        ----------
        values : mapping or sequence of float, optional
            Parameters to override by name (the others keep their defaults), or all of them in
            model order.
        """
        vec = self._vector("parameter", self.parameters, values, use_defaults=True)
        self._check_parameter_guards(vec)
        return vec

    @cached_property
    def _parameter_guards(self) -> tuple[tuple[Guard, ...], ca.Function]:
        """The guards that depend on the parameters only, and one Function evaluating them."""
        others = ca.vertcat(self.x, self.u, self.s)
        guards = tuple(g for g in self.guards if not ca.depends_on(g.expr, others))
        expr = ca.vertcat(*[g.expr for g in guards]) if guards else ca.SX(0, 1)
        return guards, ca.Function("parameter_guards", [self.p], [expr])

    def _check_parameter_guards(self, p: np.ndarray) -> None:
        guards, fn = self._parameter_guards
        if not guards:
            return
        for g, val in zip(guards, np.asarray(fn(p)).reshape(-1)):
            if not val > 0:
                raise ModelInputError(g.message)

    def defaults(self) -> dict[str, float]:
        """Default parameter values by name (parameters without a default are left out)."""
        return {v.name: v.default for v in self.parameters if v.default is not None}

    # -- numeric evaluation ------------------------------------------------------------
    def check(self, x, u=None, p=None, s: float = 0.0) -> None:
        """Raise :class:`SingularityError` if a guard is violated at this point.

        Parameters
        ----------
        x : mapping or sequence of float
            The state (see :meth:`state_vector`).
        u : mapping or sequence of float, optional
            The controls (see :meth:`control_vector`).
        p : mapping or sequence of float, optional
            Parameters overriding the defaults (see :meth:`parameter_vector`).
        s : float
            The independent variable.
        """
        xv, uv, pv = self.state_vector(x), self.control_vector(u), self.parameter_vector(p)
        self._check_guards(xv, uv, pv, s)

    def _check_guards(self, xv, uv, pv, s) -> None:
        if not self.guards:
            return
        vals = np.asarray(self.guard_function(xv, uv, pv, s)).reshape(-1)
        for g, val in zip(self.guards, vals):
            if not val > 0:
                raise SingularityError(f"model {self.name!r}: {g.message}")

    def derivatives(self, x, u=None, p=None) -> dict[str, float]:
        """``dx/ds`` by state name at a numeric point (guards checked first).

        Parameters
        ----------
        x : mapping or sequence
            States (all of them), by name or in order.
        u : mapping or sequence, optional
            Controls (required if the model has any).
        p : mapping or sequence, optional
            Parameter overrides; the rest take their defaults.
        """
        xv, uv, pv = self.state_vector(x), self.control_vector(u), self.parameter_vector(p)
        self._check_guards(xv, uv, pv, 0.0)
        xdot = np.asarray(self.f(xv, uv, pv)).reshape(-1)
        return dict(zip(self.state_names, xdot))

    def evaluate_outputs(self, x, u=None, p=None, s: float = 0.0) -> dict[str, float]:
        """Outputs by name at a numeric point (guards checked first).

        Parameters
        ----------
        x : mapping or sequence of float
            The state (see :meth:`state_vector`).
        u : mapping or sequence of float, optional
            The controls (see :meth:`control_vector`).
        p : mapping or sequence of float, optional
            Parameters overriding the defaults (see :meth:`parameter_vector`).
        s : float
            The independent variable.
        """
        xv, uv, pv = self.state_vector(x), self.control_vector(u), self.parameter_vector(p)
        self._check_guards(xv, uv, pv, s)
        return dict(zip(self.output_names, np.asarray(self.h(xv, uv, pv, s)).reshape(-1)))

    # -- transformations ---------------------------------------------------------------
    def _substituted(self, old: ca.SX, new: ca.SX, **changes) -> "Model":
        """A copy with symbols ``old`` replaced by ``new`` in rhs, outputs and guards."""
        rhs = changes.pop("rhs", self.rhs)
        exprs = ca.substitute([rhs, self.y] + [g.expr for g in self.guards], [old], [new])
        guards = tuple(replace(g, expr=e) for g, e in zip(self.guards, exprs[2:]))
        return replace(self, rhs=exprs[0], y=exprs[1], guards=guards, **changes)

    def fix(self, **values: float) -> "Model":
        """A new model with the given parameters replaced by numbers and removed.

        Parameters
        ----------
        **values : float
            Parameter name = value, for each parameter to remove.

        Examples
        --------
        >>> still_air = model.fix(V_wx=0.0, V_wz=0.0)     # doctest: +SKIP
        """
        unknown = [k for k in values if k not in self.parameter_names]
        if unknown:
            raise ModelInputError(_unknown("parameter", unknown[0], self.parameter_names))
        keep = [i for i, n in enumerate(self.parameter_names) if n not in values]
        fixed = [i for i, n in enumerate(self.parameter_names) if n in values]
        vals = [_as_float("parameter", self.parameter_names[i], values[self.parameter_names[i]]) for i in fixed]
        p_old = ca.vertcat(*[self.p[i] for i in fixed])
        new = self._substituted(p_old, ca.DM(vals),
                                p=ca.vertcat(*[self.p[i] for i in keep]) if keep else ca.SX(0, 1),
                                parameters=tuple(self.parameters[i] for i in keep))
        # parameter-only guards that became constant are checked now and dropped
        consts = [g for g in new.guards if not ca.depends_on(g.expr, ca.vertcat(new.x, new.u, new.p, new.s))]
        for g in consts:
            if not float(ca.evalf(g.expr)) > 0:
                raise ModelInputError(g.message)
        return replace(new, guards=tuple(g for g in new.guards if g not in consts))

    def with_independent(self, state: str, *, name: str | None = None) -> "Model":
        """Change the independent variable to the monotonic state ``state`` (7.3.37–7.3.39).

        Every state ``F`` obeys ``dF/d(state) = (dF/ds) / (d state/ds)``; the old
        independent variable ``s`` takes the place of ``state`` in the state vector,
        with ``ds/d(state) = 1 / (d state/ds)``. A guard requires ``d state/ds > 0``
        (the new variable must increase monotonically).

        Parameters
        ----------
        state : str
            The state that becomes the independent variable (e.g. ``"x_f"``).
        name : str, optional
            Name of the new model (default: ``"<name> vs <state>"``).
        """
        k = self.state_index(state)
        if ca.depends_on(self.rhs, self.x[k]):
            raise ModelInputError(
                f"state {state!r} appears in the right-hand side of model {self.name!r}; only a "
                f"state the equations do not depend on (such as a position) can become the "
                f"independent variable")
        rate = self.rhs[k]
        new_rhs = self.rhs / rate
        new_rhs[k] = 1 / rate
        old_s, old_indep = self.s, self.independent
        new_s = ca.SX.sym(state)
        xs = [self.x[i] for i in range(self.nx)]
        xs[k] = old_s
        states = list(self.states)
        states[k] = old_indep
        guard = Guard(f"monotonic_{state}", rate,
                      f"{state} must increase monotonically to serve as the independent variable "
                      f"(d{state}/d{old_indep.name} <= 0 here, 7.3.37); use {old_indep.name} as the "
                      f"independent variable for this part of the flight")
        renamed = self._substituted(self.x[k], new_s, rhs=new_rhs)
        # the rates are no longer velocities in time: no air-relative velocity is declared
        return replace(renamed, name=name or f"{self.name} vs {state}", x=ca.vertcat(*xs), s=new_s,
                       states=tuple(states), independent=self.states[k],
                       guards=renamed.guards + (guard,), air_velocity=(), ground_position=())

    def with_outputs(self, **outputs: tuple[Var, ca.SX] | Callable[["Model"], tuple[Var, ca.SX]]) -> "Model":
        """A new model with extra outputs ``name=(Var, expr)``; ``expr`` uses this model's symbols.

        Parameters
        ----------
        **outputs : (Var, casadi.SX) or callable
            ``name=(Var, expr)``, or ``name=f`` with ``f(model) -> (Var, expr)``.
        """
        vars_, exprs = list(self.outputs), [self.y]
        for key, val in outputs.items():
            var, expr = val(self) if callable(val) else val
            if var.name != key:
                var = replace(var, name=key)
            vars_.append(var)
            exprs.append(ca.SX(expr))
        return replace(self, outputs=tuple(vars_), y=ca.vertcat(*exprs))

    def __repr__(self) -> str:
        return (f"Model({self.name!r}, d/d{self.independent.name} of [{', '.join(self.state_names)}], "
                f"controls [{', '.join(self.control_names)}], {self.np} parameters, "
                f"outputs [{', '.join(self.output_names)}])")


def _as_float(kind: str, name: str, value) -> float:
    try:
        return float(value)
    except (TypeError, ValueError):
        raise ModelInputError(f"{kind} {name!r} must be a number, got {value!r}") from None


def _vars(kind: str, given) -> tuple[Var, ...]:
    """`given` as a tuple of Var, refusing names given as plain strings and bad names."""
    if isinstance(given, (str, Var)):
        given = (given,)
    try:
        items = tuple(given)
    except TypeError:
        raise ModelInputError(f"{kind} must be a list of Var, e.g. [Var('x', 'm')], got {given!r}") from None
    for v in items:
        if isinstance(v, str):
            raise ModelInputError(f"{kind} must be Var objects, got the string {v!r}: write "
                                  f"Var({v!r}, 'unit', 'description')")
        if not isinstance(v, Var):
            raise ModelInputError(f"{kind} must be Var objects, got {type(v).__name__} {v!r}")
        if not isinstance(v.name, str) or not v.name.isidentifier():
            raise ModelInputError(f"{kind}: the name {v.name!r} is not an identifier; names are the "
                                  f"keys of sym and of the rates, e.g. 'theta' or 'x_f'")
    return items


def _scalar_sx(expr, what: str, fix: str) -> ca.SX:
    """A scalar SX from a number or an SX expression; MX and other kinds say what to write."""
    if isinstance(expr, ca.MX):
        raise ModelInputError(f"{what} is a casadi.MX expression, but a model is an SX expression: "
                              f"{fix}")
    if isinstance(expr, (ca.SX, ca.DM)):
        value = ca.SX(expr)
    else:
        try:
            value = ca.SX(float(expr))
        except (TypeError, ValueError):
            raise ModelInputError(f"{what} must be an SX expression of sym[...] or a number, got "
                                  f"{type(expr).__name__} {expr!r:.60}") from None
    if value.numel() != 1:
        raise ModelInputError(f"{what} must be a scalar expression, got shape {value.shape}")
    return value


class _Symbols(dict):
    """``sym`` of :func:`make_model`: an unknown name says which names exist."""

    def __missing__(self, key):
        raise ModelInputError(f"build(sym) asks for sym[{key!r}]: "
                              + _unknown("variable", str(key), tuple(self))
                              + f" Declare it as a state, control or parameter (Var({key!r}, ...))")


def make_model(name: str, *, states: Iterable[Var], build: Callable[[dict[str, ca.SX]], object],
               controls: Iterable[Var] = (), parameters: Iterable[Var] = (),
               independent: Var = Var("t", "s", "time")) -> Model:
    """Write your own model: name its variables, give their rates, get a :class:`Model`.

    ``make_model`` creates one CasADi SX symbol per variable, calls ``build(sym)`` with
    them, checks what comes back and assembles the immutable model that simulation,
    optimal control, trim and linearization all use. A brachistochrone bead (a state
    per line, ``v̇ = g sin θ`` with the path angle θ as the control)::

        import casadi as ca
        from aerotraj.model import Var, make_model

        bead = make_model(
            "bead", states=[Var("x", "m"), Var("y", "m", "depth"), Var("v", "m/s")],
            controls=[Var("theta", "rad", "path angle below the horizontal")],
            parameters=[Var("g", "m/s^2", "gravity", 9.81)],
            build=lambda sym: {"x": sym["v"] * ca.cos(sym["theta"]),
                               "y": sym["v"] * ca.sin(sym["theta"]),
                               "v": sym["g"] * ca.sin(sym["theta"])})

    Parameters
    ----------
    name : str
        Human-readable model name (messages, plots, exported file names).
    states : iterable of Var
        The states ``x``, in order; each needs a rate.
    build : callable
        ``build(sym)`` where ``sym`` maps every variable name (states, controls,
        parameters and the independent variable) to its SX symbol. It returns either
        the mapping ``rates`` (state name → rate expression ``d state / d s``) or the
        tuple ``(rates, outputs, guards)``: ``outputs`` a list of ``(Var, expr)``
        (named expressions such as an airspeed) and ``guards`` a list of
        :class:`Guard`. Expressions are SX expressions of ``sym[...]`` and numbers
        (``casadi.sin``, ``casadi.sqrt``, ... work on them); the rates must not depend
        on the independent variable.
    controls : iterable of Var, optional
        The controls ``u`` (default none); a control's ``default`` is the value an
        optimal-control guess starts from.
    parameters : iterable of Var, optional
        The parameters ``p`` (default none); ``default`` is the value used when a
        caller does not give one (``None``: the caller must).
    independent : Var, optional
        The independent variable ``s`` (default ``Var("t", "s", "time")``).

    Returns
    -------
    Model

    Raises
    ------
    ModelInputError
        With what to write instead, if a variable is not a :class:`Var` (e.g. a plain
        string), ``build`` returns something else than ``rates`` or
        ``(rates, outputs, guards)``, a state has no rate, a rate names no state, an
        expression is CasADi MX (a model is SX: use ``sym[...]``), not scalar, or uses
        a symbol that is not in ``sym`` (made with ``casadi.SX.sym`` outside).
    ValueError
        If names repeat (see :class:`Model`).
    """
    states, controls = _vars("states", states), _vars("controls", controls)
    parameters, (independent,) = _vars("parameters", parameters), _vars("independent", independent)
    if not callable(build):
        raise ModelInputError(f"model {name!r}: build must be a function build(sym) -> rates, got "
                              f"{type(build).__name__}")
    sym = _Symbols({v.name: ca.SX.sym(v.name) for v in (*states, *controls, *parameters, independent)})
    result = build(sym)
    if isinstance(result, Mapping):
        rates, outputs, guards = result, [], []
    elif isinstance(result, tuple) and len(result) == 3 and isinstance(result[0], Mapping):
        rates, outputs, guards = result
    else:
        raise ModelInputError(f"model {name!r}: build(sym) must return the rates {{state name: "
                              f"expression}} or (rates, outputs, guards), got {type(result).__name__}")
    state_names = _names(states)
    extra = [k for k in rates if k not in state_names]
    if extra:
        raise ModelInputError(f"model {name!r}: build gives a rate for {extra[0]!r}, which is not a "
                              f"state. {_unknown('state', extra[0], state_names)} Add Var({extra[0]!r}) "
                              f"to states= or rename the rate")
    missing = [n for n in state_names if n not in rates]
    if missing:
        raise ModelInputError(f"model {name!r}: no rate given for states {missing}; build must return a "
                              f"rate for every state, e.g. {{{missing[0]!r}: sym[...]}}")
    fix = "write it with the symbols make_model passes, sym['name'] (SX), not casadi.MX.sym"
    rhs = [_scalar_sx(rates[n], f"model {name!r}: the rate of {n!r}", fix) for n in state_names]
    outs = []
    for item in outputs:
        if not (isinstance(item, tuple) and len(item) == 2 and isinstance(item[0], Var)):
            raise ModelInputError(f"model {name!r}: outputs must be (Var, expression) pairs, e.g. "
                                  f"(Var('V', 'm/s'), ca.sqrt(...)), got {item!r:.60}")
        outs.append((item[0], _scalar_sx(item[1], f"model {name!r}: output {item[0].name!r}", fix)))
    for g in guards:
        if not isinstance(g, Guard):
            raise ModelInputError(f"model {name!r}: guards must be Guard(name, expr, message) objects, "
                                  f"got {type(g).__name__}")
        _scalar_sx(g.expr, f"model {name!r}: guard {g.name!r}", fix)
    own = {sym[n].element_hash() for n in sym}
    for what, e in [*((f"the rate of {n!r}", r) for n, r in zip(state_names, rhs)),
                    *((f"output {v.name!r}", e) for v, e in outs),
                    *((f"guard {g.name!r}", g.expr) for g in guards)]:
        for s_ in ca.symvar(e):
            if s_.element_hash() not in own:
                raise ModelInputError(
                    f"model {name!r}: {what} uses a symbol {s_.name()!r} that make_model did not "
                    f"create (a casadi.SX.sym made outside build?); use sym[{s_.name()!r}] and declare "
                    f"{s_.name()!r} as a state, control or parameter"
                    if s_.name() not in sym else
                    f"model {name!r}: {what} uses a symbol {s_.name()!r} that is not sym[{s_.name()!r}] "
                    f"(made outside build with the same name); use sym[{s_.name()!r}]")

    def vec(vars_):
        return ca.vertcat(*[sym[v.name] for v in vars_]) if vars_ else ca.SX(0, 1)

    return Model(name=name, states=states, controls=controls, parameters=parameters,
                 x=vec(states), u=vec(controls), p=vec(parameters), s=sym[independent.name],
                 independent=independent, rhs=ca.vertcat(*rhs),
                 outputs=tuple(o for o, _ in outs),
                 y=ca.vertcat(*[e for _, e in outs]) if outs else ca.SX(0, 1),
                 guards=tuple(guards))
