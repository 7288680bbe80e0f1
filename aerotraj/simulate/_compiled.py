"""The compiled parts of a simulation, built once per model and control law and cached.

* :class:`Buffered` — a CasADi Function called through its zero-copy buffer (about a
  microsecond of overhead instead of twenty: the Example 7.3.4 flight takes 0.23 ms);
* :class:`System` — the model with its control law, time-scaled to ``τ ∈ [0, 1]``:
  ``dx/dτ = L f(x, u, p, s0 + τ L)``, so one integrator serves every span ``L``;
  integrators per relative output grid and options;
* :class:`Post` — controls, outputs, event functions and their rates at sample points,
  and the *screen* of a run: the rows of its trajectory at the output points, the event
  functions and rates at all its samples, and the count of sampling intervals that may
  hold an event (the test of :func:`~aerotraj.events.candidates`, compiled), in one call;
* :class:`Sweep` — a run over one τ grid: one CVODES call and one screen call, cached per
  model, control law, grid pattern, stop conditions and options.

A sweep is two calls, not one MX Function around the integrator: the step count of the
CVODES call decides the sampling density and is only at hand from the integrator's own
buffer, and a CVODES failure inside an MX Function makes CasADi print the failing call's
inputs on the terminal.

The cache is keyed weakly by the model (models are immutable); a :class:`System` keeps
the model's symbols, never the model itself.
"""

from __future__ import annotations

import threading
import weakref
from collections import OrderedDict
from types import MappingProxyType

import casadi as ca
import numpy as np

from ..events import Stop, event_expressions, signed_pairs
from ..model import Model
from ._grid import Patterns
from ._options import Options

__all__ = ["SCREEN_SAMPLES", "Buffered", "Names", "System", "Post", "Sweep", "system",
           "default_parameters"]

#: Screens of up to this many samples are expanded into one SX function (:meth:`Post.screen`:
#: fast to evaluate, but built in about 25 µs per sample for the arrow); longer ones stay maps.
SCREEN_SAMPLES = 256
#: Compiled functions kept per model and control law (the oldest dropped first): a run with
#: stop conditions uses one sweep per chunk pattern (:mod:`aerotraj.simulate`).
CACHE_SIZE = 128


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
        self._live = [i for i, a in enumerate(self._args) if a.size]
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
            self._set(args)
            self._eval()
            return self._res[0].reshape(self._shapes[0], order="F").copy()

    def _set(self, args) -> None:
        for i in self._live:
            if i < len(args):
                self._args[i][:] = np.ravel(args[i], order="F")

    def counted(self, *args) -> tuple[np.ndarray, int, int]:
        """``(first output, steps, rhs evaluations)``: a call of an integrator and its statistics,
        read under the same lock (no other call in between)."""
        with self._lock:
            self._set(args)
            self._eval()
            stats = self._buf.stats()
            return (self._res[0].reshape(self._shapes[0], order="F").copy(), int(stats.get("nsteps", 0)),
                    int(stats.get("nfevals", 0)))

    def outputs(self, *args) -> tuple:
        """All outputs for the given leading inputs, as arrays of their shapes (copies)."""
        with self._lock:
            self._set(args)
            self._eval()
            return tuple(r.reshape(shape, order="F").copy() for r, shape in zip(self._res, self._shapes))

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
        #: The signals of a trajectory in order (states, controls, outputs), and all its names.
        self.signals = self.states + self.controls + self.outputs
        self.order = (self.independent,) + self.signals
        #: Read-only views of the units and descriptions, shared by the trajectories of the model.
        self.units_view = MappingProxyType({n: self.units[n] for n in self.order})
        self.descriptions_view = MappingProxyType({n: self.descriptions[n] for n in self.order})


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
        #: The τ grids of this system's runs (its integrators are cached on them).
        self.patterns = Patterns()

    def cached(self, key, build):
        """``build()`` once per key (the oldest entries dropped beyond ``CACHE_SIZE``)."""
        value = self._compiled.get(key)                 # a look-up needs no lock
        if value is not None:
            return value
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

    def sweep(self, taus: tuple, out: tuple, opts: Options, post: "Post", with_end: bool, key=None) -> "Sweep":
        """The :class:`Sweep` over the τ grid ``taus`` with output columns ``out``; ``key``, if
        given, stands for ``(taus, out)`` in the cache (a cached grid pattern's name)."""
        key = ("sweep", (taus, out) if key is None else key, opts, post, with_end)
        return self.cached(key, lambda: Sweep(self, taus, out, opts, post, with_end))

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
        self.values = values.numel()
        self.fn = ca.Function("post", [x, u, p, s, values], [ca.vertcat(system.u_act, y, e, rate)])
        self._detect = ca.Function("detect", [x, u, p, s, values], [ca.vertcat(e, rate)])
        self._outputs = ca.Function("outputs", [x, u, p, s], [ca.vertcat(system.u_act, y)])
        self._guards = [j for j, ev in enumerate(self.events) if ev.kind == "guard"]
        #: The ``(event, sign)`` pairs of :func:`~aerotraj.events.signed_pairs`.
        self.pairs = signed_pairs([ev.direction for ev in self.events])
        self._maps: OrderedDict = OrderedDict()
        self._screens: OrderedDict = OrderedDict()
        self._lock = threading.Lock()

    def __call__(self, X, U, p, S, values) -> np.ndarray:
        """Evaluate at the columns of ``X`` (nx, N) and ``U`` (nu, N), at ``S`` (N,)."""
        n = X.shape[1]
        fn = self._maps.get(n)
        if fn is None:
            fn = Buffered(self.fn.map("post_map", "serial", n, [2, 4], []))
            with self._lock:
                self._maps[n] = fn
                while len(self._maps) > CACHE_SIZE:
                    self._maps.popitem(last=False)
        return fn(X, U, p, S, values)

    def split(self, vals):
        """The row blocks ``(u_act, y, e, rate)`` of an evaluation."""
        a, b, c = self.nu, self.nu + self.ny, self.nu + self.ny + self.ne
        return vals[:a], vals[a:b], vals[b:c], vals[c:]

    def screen(self, n: int, out: tuple, with_end: bool) -> ca.Function:
        """The screen of ``n`` samples with output points ``out`` (cached).

        ``(X (nx, n), U (nu, n), p, S (1, n), stop values, U_end (nu, n - 1)) ->
        (flags (2, 1), block (nx + nu + ny, len(out)), D (2 ne, n))``: ``block`` the states,
        controls and outputs at the output points (the rows of a trajectory); ``D`` the
        event functions over their rates at every sample, with the controls ``U`` acting
        there; ``flags[0]`` the number of (interval, event) pairs that may hold an event
        (the test of :func:`~aerotraj.events.candidates`, evaluated in the graph) and
        ``flags[1]`` the number of guards not positive at the first sample. With
        ``with_end`` the ends of the intervals are also evaluated with the controls of the
        interval they end, ``U_end`` (piecewise-constant controls); otherwise that input is
        ignored. Up to :data:`SCREEN_SAMPLES` samples the function is expanded into one SX
        function.

        Parameters
        ----------
        n : int
            Number of samples (at least 2).
        out : tuple of int
            Columns of the output points.
        with_end : bool
            Whether the controls change at the samples.
        """
        key = (n, out, with_end)
        fn = self._screens.get(key)
        if fn is None:
            fn = self._build_screen(n, list(out), with_end)
            with self._lock:
                self._screens[key] = fn
                while len(self._screens) > CACHE_SIZE:
                    self._screens.popitem(last=False)
        return fn

    def _build_screen(self, n: int, out: list, with_end: bool) -> ca.Function:
        ne, nx = self.ne, self._detect.size1_in(0)
        X, U = ca.MX.sym("X", nx, n), ca.MX.sym("U", self.nu, n)
        P, S = ca.MX.sym("p", self._detect.size1_in(2)), ca.MX.sym("S", 1, n)
        V, U_end = ca.MX.sym("values", self._detect.size1_in(4)), ca.MX.sym("U_end", self.nu, n - 1)
        if out:
            Y = self._outputs.map(len(out))(X[:, out], U[:, out], ca.repmat(P, 1, len(out)), S[:, out])
        else:
            Y = ca.MX(self.nu + self.ny, 0)
        if ne == 0:
            D, flags = ca.MX(0, n), ca.MX.zeros(2, 1)
        else:
            D = self._detect.map(n)(X, U, ca.repmat(P, 1, n), S, ca.repmat(V, 1, n))
            if with_end:
                D_end = self._detect.map(n - 1)(X[:, 1:], U_end, ca.repmat(P, 1, n - 1), S[:, 1:],
                                                ca.repmat(V, 1, n - 1))
            else:
                D_end = D[:, 1:]
            rows, signs = zip(*self.pairs)
            rows, sign = list(rows), ca.repmat(ca.DM(signs), 1, n - 1)
            a, ra = sign * D[:ne, :-1][rows, :], sign * D[ne:, :-1][rows, :]
            b, rb = sign * D_end[:ne, :][rows, :], sign * D_end[ne:, :][rows, :]
            valid = ca.logic_or(a > 0, ca.logic_and(a == 0, ra > 0))
            crossing = ca.logic_and(valid, b <= 0)
            extremum = ca.logic_and(ca.logic_and(a > 0, b > 0), ca.logic_and(ra < 0, rb > 0))
            count = ca.sum1(ca.sum2(ca.logic_or(crossing, extremum)))
            bad = ca.sum1(1 - (D[self._guards, 0] > 0)) if self._guards else ca.MX(0)
            flags = ca.vertcat(count, bad)
        fn = ca.Function("screen", [X, U, P, S, V, U_end], [flags, ca.vertcat(X[:, out], Y), D])
        return fn.expand() if n <= SCREEN_SAMPLES else fn


class Sweep:
    """A run over a τ grid in two compiled calls: CVODES, then the :meth:`Post.screen` of its samples.

    The integrator is called through its own buffer, not inside an MX Function: a CVODES
    failure then raises with its message and prints nothing (inside an MX Function,
    CasADi would print the failing call's inputs on the terminal), and the statistics of
    the call (the step count decides the sampling density) are at hand.

    Parameters
    ----------
    system : System
        The compiled model and control law.
    taus : tuple of float
        The τ grid, from 0 to 1.
    out : tuple of int
        The output columns.
    opts : Options
        CVODES settings.
    post : Post
        The evaluation of the run's events and outputs.
    with_end : bool
        Whether the controls change at the samples (piecewise constant).
    """

    def __init__(self, system: System, taus: tuple, out: tuple, opts: Options, post: Post, with_end: bool):
        self.integrator = system.integrator(taus, opts)
        self.screen = Buffered(post.screen(len(taus), out, with_end))

    def integrate(self, x0, pext, U_in) -> tuple[np.ndarray, int, int]:
        """``(X (nx, n), steps, rhs evaluations)`` from ``x0`` with ``[p; s0; L]`` and the
        integrator's controls ``U_in`` (nu, n) (raises RuntimeError when CVODES fails)."""
        return self.integrator.counted(x0, (), pext, U_in)

    def evaluate(self, X, U, p, S, values, U_end) -> tuple:
        """``(flags, block, D)`` of the samples (see :meth:`Post.screen`)."""
        return self.screen.outputs(X, U, p, S, values, U_end)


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
