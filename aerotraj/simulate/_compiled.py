"""The compiled parts of a simulation, built once per model and control law and cached.

* :class:`Options` — CVODES tolerances, step limit and method, checked;
* :class:`Buffered` — a CasADi Function called through its zero-copy buffer (about a
  microsecond of overhead instead of twenty: the Example 7.3.4 flight takes 0.23 ms);
* :class:`System` — the model with its control law, time-scaled to ``τ ∈ [0, 1]``:
  ``dx/dτ = L f(x, u, p, s0 + τ L)``, so one integrator serves every span ``L``;
  integrators per relative output grid and options;
* :class:`Post` — controls, outputs, event functions and their rates at sample points.

The cache is keyed weakly by the model (models are immutable); a :class:`System` keeps
the model's symbols, never the model itself.
"""

from __future__ import annotations

import math
import threading
import weakref
from collections import OrderedDict
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..events import Stop, event_expressions
from ..model import Model, ModelInputError

__all__ = ["METHODS", "Options", "Buffered", "Names", "System", "Post", "system", "default_parameters"]

#: CVODES linear multistep methods: Adams–Moulton (non-stiff) or BDF (stiff).
METHODS = ("adams", "bdf")
#: Compiled functions kept per model and control law (least recently used dropped).
CACHE_SIZE = 32


@dataclass(frozen=True)
class Options:
    """CVODES settings of a run (hashable: part of the cache keys).

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute tolerances (positive).
    max_steps : int
        Maximum steps between two output points.
    method : {"adams", "bdf"}
        Linear multistep method.
    """

    rtol: float
    atol: float
    max_steps: int
    method: str

    def __post_init__(self):
        for name in ("rtol", "atol"):
            val = getattr(self, name)
            if not (isinstance(val, (int, float)) and not isinstance(val, bool) and math.isfinite(val) and val > 0):
                raise ModelInputError(f"{name} must be a positive finite number, got {val!r}")
            object.__setattr__(self, name, float(val))
        if not (isinstance(self.max_steps, (int, np.integer)) and not isinstance(self.max_steps, bool)
                and self.max_steps > 0):
            raise ModelInputError(f"max_steps must be a positive integer, got {self.max_steps!r}")
        if self.method not in METHODS:
            raise ModelInputError(f"method must be one of {', '.join(map(repr, METHODS))}, got {self.method!r}")

    def cvodes(self, **extra) -> dict:
        """Options of ``casadi.integrator(..., "cvodes", ...)``."""
        return {"reltol": self.rtol, "abstol": self.atol, "max_num_steps": int(self.max_steps),
                "linear_multistep_method": self.method, "quad_err_con": True,
                "disable_internal_warnings": True, **extra}


class Buffered:
    """A CasADi Function evaluated through its zero-copy buffer (thread-safe by a lock).

    Parameters
    ----------
    fn : casadi.Function
        A function with dense inputs and outputs.
    """

    def __init__(self, fn: ca.Function):
        self.fn = fn
        self._buf, self._eval = fn.buffer()
        self._args = [np.zeros(fn.nnz_in(i)) for i in range(fn.n_in())]
        self._res = [np.zeros(fn.nnz_out(i)) for i in range(fn.n_out())]
        self._shapes = [fn.size_out(i) for i in range(fn.n_out())]
        for i, a in enumerate(self._args):
            self._buf.set_arg(i, memoryview(a))
        for i, r in enumerate(self._res):
            self._buf.set_res(i, memoryview(r))
        self._lock = threading.Lock()

    def __call__(self, *args) -> np.ndarray:
        """The first output for the given leading inputs (column-major); the others are zero.

        Inputs the function does not have (size 0, e.g. the controls of a feedback run)
        are ignored.
        """
        with self._lock:
            for a, v in zip(self._args, args):
                if a.size:
                    a[:] = np.ravel(v, order="F")
            self._eval()
            return self._res[0].reshape(self._shapes[0], order="F").copy()

    def stats(self) -> dict:
        """Solver statistics of the last call (integrators)."""
        return self._buf.stats()


class Names:
    """Signal names, units and descriptions of a model, gathered once (for the trajectories).

    Parameters
    ----------
    model : Model
        The model.
    """

    def __init__(self, model: Model):
        self.model = model.name
        self.independent = model.independent.name
        self.states, self.controls = model.state_names, model.control_names
        self.outputs, self.parameters = model.output_names, model.parameter_names
        variables = (model.independent, *model.states, *model.controls, *model.outputs)
        self.units = {v.name: v.unit for v in variables}
        self.descriptions = {v.name: v.description for v in variables}


class System:
    """A model with its control law, time-scaled and compiled for CVODES.

    Parameters
    ----------
    model : Model
        The model.
    u_law : casadi.SX or None
        Feedback law (nu, 1) in the states, parameters and ``s``; None for open loop
        (the controls are an input of the integrator, constant on each interval).
    """

    def __init__(self, model: Model, u_law: ca.SX | None):
        self.open_loop = u_law is None
        self.nx, self.nu, self.np = model.nx, model.nu, model.np
        self.names = Names(model)
        x, u, p, s = model.x, model.u, model.p, model.s
        self.symbols = (x, u, p, s)
        self.u_act = ca.densify(u if self.open_loop else u_law)
        self.rhs = model.rhs if self.open_loop else ca.substitute(model.rhs, u, u_law)
        tau, s0, length = ca.SX.sym("tau"), ca.SX.sym("s0"), ca.SX.sym("span")
        self.dae = {"x": x, "p": ca.vertcat(p, s0, length), "t": tau,
                    "ode": length * ca.substitute(self.rhs, s, s0 + tau * length)}
        if self.open_loop and self.nu:
            self.dae["u"] = u
        self._compiled: OrderedDict = OrderedDict()
        self._lock = threading.Lock()

    def cached(self, key, build):
        """``build()`` once per key (least recently used entries dropped)."""
        with self._lock:
            if key in self._compiled:
                self._compiled.move_to_end(key)
                return self._compiled[key]
        value = build()
        with self._lock:
            self._compiled[key] = value
            while len(self._compiled) > CACHE_SIZE:
                self._compiled.popitem(last=False)
        return value

    def integrator(self, taus: tuple, opts: Options) -> Buffered:
        """CVODES over ``τ ∈ [0, 1]`` with outputs at ``taus``: ``(x0, z0, [p; s0; L], u) -> X``."""
        return self.cached(("integrator", taus, opts), lambda: Buffered(
            ca.integrator("simulate", "cvodes", self.dae, 0.0, list(taus), opts.cvodes())))

    def advance(self, x, u, p, s0, h, opts: Options) -> np.ndarray:
        """The state at ``s0 + h`` from ``x`` at ``s0`` (controls ``u`` held), shape (nx,)."""
        F = self.integrator((1.0,), opts)
        return F(x, (), np.concatenate([p, [s0, h]]), u).reshape(-1)

    def flow(self, opts: Options) -> ca.Function:
        """``(x0, u, p, s0, h) -> x(s0 + h)`` as an MX Function (differentiable, mappable)."""
        def build():
            F = self.integrator((1.0,), opts).fn
            x0, u, p = ca.MX.sym("x0", self.nx), ca.MX.sym("u", self.nu), ca.MX.sym("p", self.np)
            s0, h = ca.MX.sym("s0"), ca.MX.sym("h")
            xf = F(x0=x0, p=ca.vertcat(p, s0, h), u=u if self.open_loop else ca.MX(0, 1))["xf"]
            return ca.Function("flow", [x0, u, p, s0, h], [xf], ["x0", "u", "p", "s0", "h"], ["xf"])
        return self.cached(("flow", opts), build)

    def post(self, model: Model, stops: tuple[Stop, ...]) -> "Post":
        """The :class:`Post` evaluation for these stop conditions."""
        key = ("post", tuple((s.signal, s.direction, s.name) for s in stops))
        return self.cached(key, lambda: Post(self, model, stops))


class Post:
    """``(x, u, p, s, stop values) -> [u_act; y; e; de/ds]`` at sample points.

    Parameters
    ----------
    system : System
        The compiled model and control law.
    model : Model
        The same model (outputs, guards, signal names).
    stops : tuple of Stop
        The stop conditions of the run (their values are an input).
    """

    def __init__(self, system: System, model: Model, stops: tuple[Stop, ...]):
        x, u, p, s = system.symbols
        self.events, e, rate, values = event_expressions(model, stops, system.u_act, system.rhs)
        y = ca.densify(ca.substitute(model.y, u, system.u_act))
        self.nu, self.ny, self.ne = system.nu, y.numel(), e.numel()
        self.fn = ca.Function("post", [x, u, p, s, values], [ca.vertcat(system.u_act, y, e, rate)])
        self._maps: OrderedDict = OrderedDict()

    def __call__(self, X, U, p, S, values) -> np.ndarray:
        """Evaluate at the columns of ``X`` (nx, N) and ``U`` (nu, N), at ``S`` (N,)."""
        n = X.shape[1]
        fn = self._maps.get(n)
        if fn is None:
            fn = self._maps[n] = Buffered(self.fn.map("post_map", "serial", n, [2, 4], []))
            while len(self._maps) > CACHE_SIZE:
                self._maps.popitem(last=False)
        return fn(X, U, p, S, values)

    def split(self, vals):
        """The row blocks ``(u_act, y, e, rate)`` of an evaluation."""
        a, b, c = self.nu, self.nu + self.ny, self.nu + self.ny + self.ne
        return vals[:a], vals[a:b], vals[b:c], vals[c:]


_SYSTEMS: "weakref.WeakKeyDictionary[Model, dict]" = weakref.WeakKeyDictionary()


def system(model: Model, law_key, u_law: ca.SX | None) -> System:
    """The cached :class:`System` of ``model`` with the control law named ``law_key``.

    Parameters
    ----------
    model : Model
        The model.
    law_key : hashable
        ``"open"`` for open-loop controls, or a key identifying the feedback law.
    u_law : casadi.SX or None
        The feedback law (None for open loop).
    """
    systems = _SYSTEMS.setdefault(model, {})
    if law_key not in systems:
        if len(systems) >= CACHE_SIZE:
            systems.pop(next(iter(systems)))
        systems[law_key] = System(model, u_law)
    return systems[law_key]


_DEFAULTS: "weakref.WeakKeyDictionary[Model, np.ndarray]" = weakref.WeakKeyDictionary()


def default_parameters(model: Model) -> np.ndarray:
    """``model.parameter_vector()`` (the defaults, guards checked), computed once per model.

    Parameters
    ----------
    model : Model
        The model (immutable, so its defaults never change).
    """
    if model not in _DEFAULTS:
        _DEFAULTS[model] = model.parameter_vector()
    return _DEFAULTS[model].copy()
