"""The batch engine: a compiled fixed-step Runge–Kutta integrator for many flights at once.

:class:`BatchEngine` integrates a model without controls over a common span with the
classical fourth-order Runge–Kutta method at ``steps`` equal steps — in the range
domain (7.3.37) the span ends exactly at the target plane. Its step is generated from
the model's own right-hand side (CasADi ``CodeGenerator``), with the sines and cosines
of angle states carried as states (:mod:`._lift`), compiled with the system C compiler
and cached on disk across processes (:mod:`._native`); a C loop runs the flights of a
slice, and threads run slices in parallel (the ctypes call releases the GIL). Building
an engine for any batch size is the load of a cached library (milliseconds; the first
compilation of a model about a second).

Accuracy is stated, not assumed: :meth:`BatchEngine.for_tolerance` picks the step count
from the error of a sample of flights against CVODES at tight tolerances (the error of
RK4 falls as ``steps⁻⁴``), and :meth:`BatchEngine.check` measures a batch's error
against CVODES on a sample and raises when it exceeds the tolerance. Every step checks
the model's guards and the finiteness of the state: a flight that leaves the model's
domain is reported, never returned as numbers.
"""

from __future__ import annotations

import ctypes
import math
import os
import weakref
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .._checks import count, positive_number
from ..model import Model, ModelInputError
from ._errors import GuardViolation, SimulationError
from ._inputs import batch_parameters, batch_states, span_of
from ._emit import LANES, PRELUDE, lanes_function
from ._lift import lift_trigonometry
from ._native import compile_kernel

__all__ = ["BatchEngine", "EngineCheck", "STEPS_CAP"]

#: Most RK4 steps over a span: the C kernel counts steps in an ``int``, and far fewer steps
#: already reach double-precision round-off for any smooth flight (RK4's error falls as h⁴).
STEPS_CAP = 10_000_000

_DRIVER = """
#define NX {nx}
#define NE {ne}
#define NP {np}
#define NG {ng}
#define NY {ny}
#define LANES {lanes}
/* n flights: X0 (n, NX), P (n, NP) row-major -> XF (n, NX), Y (n, NY), status (n): 0 finished,
   k > 0: a guard or a non-finite state after step k (the flight's XF and Y are then meaningless).
   Flights run in blocks of LANES, each step on all lanes of a block at once (rk4_lanes). */
int aerotraj_batch(long n, int nsteps, double s0, double h, const double* X0, const double* P,
                   double* XF, double* Y, int* status) {{
  double x[NE * LANES], xn[NE * LANES], p[NP * LANES], g[(NG > 0 ? NG : 1) * LANES];
  const casadi_real* arg[{sz_arg}]; casadi_real* res[{sz_res}];
  casadi_int iw[{sz_iw}]; casadi_real w[{sz_w}];
  for (long b0 = 0; b0 < n; b0 += LANES) {{
    int nb = n - b0 < LANES ? (int)(n - b0) : LANES;
    for (int l = 0; l < nb; ++l) {{
      for (int j = 0; j < NX; ++j) x[j * LANES + l] = X0[(b0 + l) * NX + j];
      for (int j = 0; j < NP; ++j) p[j * LANES + l] = P[(b0 + l) * NP + j];
{lift}
      status[b0 + l] = 0;
    }}
    for (int k = 0; k < nsteps; ++k) {{
      rk4_lanes(nb, x, p, s0 + k * h, h, xn, g);
      for (int l = 0; l < nb; ++l) {{
        int bad = 0;
        for (int j = 0; j < NE; ++j) bad |= !(xn[j * LANES + l] - xn[j * LANES + l] == 0);
        for (int j = 0; j < NG; ++j) bad |= !(g[j * LANES + l] > 0);
        if (bad && !status[b0 + l]) status[b0 + l] = k + 1;
      }}
      for (int j = 0; j < NE * LANES; ++j) x[j] = xn[j];
    }}
    for (int l = 0; l < nb; ++l) {{
      double xl[NE], pl[NP], s1 = s0 + nsteps * h;
      for (int j = 0; j < NE; ++j) xl[j] = x[j * LANES + l];
      for (int j = 0; j < NP; ++j) pl[j] = p[j * LANES + l];
      for (int j = 0; j < NX; ++j) XF[(b0 + l) * NX + j] = xl[j];
      arg[0] = xl; arg[1] = pl; arg[2] = &s1; res[0] = Y + (b0 + l) * NY;
      rk4_outputs(arg, res, iw, w, 0);
    }}
  }}
  return 0;
}}
"""


@dataclass(frozen=True)
class EngineCheck:
    """A batch's accuracy measured against CVODES on a sample of its flights.

    Attributes
    ----------
    flights : tuple of int
        Indices of the flights checked.
    errors : dict of str to float
        Largest absolute error of each final state over the sample [model units].
    tolerance : dict of str to float
        The stated tolerance of each checked state.
    """

    flights: tuple
    errors: dict
    tolerance: dict

    @property
    def passed(self) -> bool:
        """Every checked state within its tolerance."""
        return all(self.errors[k] <= tol for k, tol in self.tolerance.items())


class BatchEngine:
    """Many flights of one model over a common span: compiled RK4 at fixed steps.

    Parameters
    ----------
    model : Model
        A model without controls (e.g. 7.3.35 in the range domain, 7.3.37).
    steps : int
        Equal RK4 steps over the span.
    lift : bool
        Carry ``sin``/``cos`` of the angle states as states (:mod:`aerotraj.simulate._lift`);
        the same solution, about half the cost for the arrow.

    Notes
    -----
    The RK4 step is ``x_{k+1} = x_k + h (k1 + 2 k2 + 2 k3 + k4) / 6`` with the stages at
    ``s_k, s_k + h/2, s_k + h/2, s_k + h``; the global error falls as ``h⁴``.
    """

    def __init__(self, model: Model, steps: int, *, lift: bool = True):
        if not isinstance(model, Model):
            raise ModelInputError(f"BatchEngine: model must be an aerotraj Model (e.g. "
                                  f"ARROW_7_3_4.model().with_independent('x_f')), got {model!r}")
        if model.nu:
            raise ModelInputError(f"BatchEngine: model {model.name!r} has controls {list(model.control_names)}; "
                                  f"the engine flies models without controls")
        self.steps = count(steps, "steps", ModelInputError, cap=STEPS_CAP,
                           why="more steps gain nothing in double precision")
        self.model = model
        self._lib, self.lifted = _kernel(model, lift)

    # -- construction at a stated accuracy -------------------------------------------------
    @classmethod
    def for_tolerance(cls, model: Model, x0, *, p=None, span, tolerance: dict, lift: bool = True,
                      start: int = 16, max_steps: int = 4096) -> "BatchEngine":
        """The engine with the fewest steps (of a doubling search refined by the ``h⁴`` law)
        whose error on the sample ``x0`` is within ``tolerance`` (against CVODES).

        Parameters
        ----------
        model : Model
            The model.
        x0, p, span
            A sample of flights, as for :meth:`run` (the extremes of the batch to come).
        tolerance : dict of str to float
            Largest absolute error allowed on each named final state [model units].
        lift : bool
            As for the constructor.
        start, max_steps : int
            First step count tried and the limit of the search.

        Returns
        -------
        BatchEngine

        Raises
        ------
        SimulationError
            No step count up to ``max_steps`` meets the tolerance.
        """
        tolerance = _tolerances(tolerance)
        steps = count(start, "start", ModelInputError, cap=STEPS_CAP)
        max_steps = count(max_steps, "max_steps", ModelInputError, low=steps, cap=STEPS_CAP)
        ref = _reference(model, x0, p, span)
        while steps <= max_steps:
            engine = cls(model, steps, lift=lift)
            worst = float(np.max(engine._errors(x0, p, span, ref, tolerance) / np.array(list(tolerance.values()))))
            if worst <= 0.5:
                return engine
            # RK4: error ∝ steps⁻⁴; aim at half the tolerance, never less than 1.25× more steps
            steps = max(int(math.ceil(steps * 1.25)), int(math.ceil(steps * (2.0 * worst) ** 0.25)))
        raise SimulationError(f"BatchEngine: no step count up to {max_steps} meets the tolerance {tolerance} "
                              f"on model {model.name!r}; use simulate_batch (CVODES)")

    # -- running ------------------------------------------------------------------------------
    def run(self, x0, *, p=None, span, threads: int | None = None) -> dict[str, np.ndarray]:
        """Final states and outputs of every flight.

        Parameters
        ----------
        x0, p, span
            The flights, as for :func:`~aerotraj.simulate.simulate_batch`.
        threads : int, optional
            Threads running slices of the batch in parallel (default: the CPU count).

        Returns
        -------
        dict of str to ndarray (n,)
            Final states and outputs by name.

        Raises
        ------
        ModelInputError
            Malformed input, naming the argument.
        GuardViolation
            A flight reached a guard of the model (or a non-finite state): the first
            such flight, the step and the guard.
        """
        X0, s0x = batch_states(self.model, x0)
        n = X0.shape[1]
        P = batch_parameters(self.model, p, n)
        s0, s1, _ = span_of(self.model, span, 2, s0x)
        XF, Y = self._integrate(np.ascontiguousarray(X0.T), np.ascontiguousarray(P.T), s0, s1, threads)
        return {**dict(zip(self.model.state_names, XF.T)), **dict(zip(self.model.output_names, Y.T))}

    def _integrate(self, X0: np.ndarray, P: np.ndarray, s0: float, s1: float, threads):
        m, n = self.model, X0.shape[0]
        h = (s1 - s0) / self.steps
        XF, Y = np.empty((n, m.nx)), np.empty((n, max(1, len(m.outputs))))
        status = np.zeros(n, dtype=np.intc)
        groups = max(1, min(int(threads or os.cpu_count() or 1), n))
        bounds = np.linspace(0, n, groups + 1).astype(int)

        def go(k):
            a, b = bounds[k], bounds[k + 1]
            if b > a:
                self._lib.aerotraj_batch(b - a, self.steps, s0, h, _ptr(X0[a:]), _ptr(P[a:]), _ptr(XF[a:]),
                                         _ptr(Y[a:]), status[a:].ctypes.data_as(ctypes.POINTER(ctypes.c_int)))

        if groups == 1:
            go(0)
        else:
            with ThreadPoolExecutor(groups) as pool:
                list(pool.map(go, range(groups)))
        bad = np.flatnonzero(status)
        if bad.size:
            self._report(bad, status, X0, P, s0, h)
        return XF, Y[:, :len(m.outputs)]

    def _report(self, bad, status, X0, P, s0, h):
        m, i = self.model, int(bad[0])
        k = int(status[i])
        s = s0 + k * h
        x, y, st = np.empty((1, m.nx)), np.empty((1, max(1, len(m.outputs)))), np.zeros(1, dtype=np.intc)
        self._lib.aerotraj_batch(1, k, s0, h, _ptr(X0[i:i + 1].copy()), _ptr(P[i:i + 1].copy()), _ptr(x), _ptr(y),
                                 st.ctypes.data_as(ctypes.POINTER(ctypes.c_int)))   # the state after step k
        where = f"flight {i} (of {bad.size} failing) of model {m.name!r} in RK4 step {k} of {self.steps}"
        for g in m.guards:
            val = float(ca.Function("g", [m.x, m.p, m.s], [g.expr])(x[0], P[i], s))
            if not val > 0:
                raise GuardViolation(f"BatchEngine: {where}, near {m.independent.name} = {s:g}: {g.message}",
                                     None, s, g.name)
        raise GuardViolation(f"BatchEngine: {where}, near {m.independent.name} = {s:g}: the state became "
                             f"non-finite or left the domain of a guard within the step; fly the flight with "
                             f"simulate() to see where", None, s, "finite")

    # -- accuracy ---------------------------------------------------------------------------------
    def check(self, x0, *, p=None, span, tolerance: dict, result: dict | None = None, samples: int = 8,
              raise_on_failure: bool = True) -> EngineCheck:
        """The error of a batch against CVODES on a sample of its flights.

        Parameters
        ----------
        x0, p, span
            The batch, as for :meth:`run`.
        tolerance : dict of str to float
            Largest absolute error allowed on each named final state [model units].
        result : dict, optional
            The batch's :meth:`run` result (run again on the sample if not given).
        samples : int
            Flights checked: evenly spread over the batch (first and last included).
        raise_on_failure : bool
            Raise :class:`SimulationError` when a state exceeds its tolerance.

        Returns
        -------
        EngineCheck
        """
        tolerance = _tolerances(tolerance)
        samples = count(samples, "samples", ModelInputError)
        X0, s0x = batch_states(self.model, x0)
        n = X0.shape[1]
        P = batch_parameters(self.model, p, n)
        pick = np.unique(np.linspace(0, n - 1, min(samples, n)).astype(int))
        names = self.model.state_names
        sample_x = {k: X0[j, pick] for j, k in enumerate(names)}
        if s0x is not None:
            sample_x[self.model.independent.name] = s0x
        sample_p = {k: P[j, pick] for j, k in enumerate(self.model.parameter_names)}
        ref = _reference(self.model, sample_x, sample_p, span)
        got = None if result is None else {k: np.asarray(result[k])[pick] for k in tolerance}
        errors = self._errors(sample_x, sample_p, span, ref, tolerance, got)
        out = EngineCheck(tuple(int(i) for i in pick), {k: float(v) for k, v in zip(tolerance, errors)},
                          dict(tolerance))
        if raise_on_failure and not out.passed:
            raise SimulationError(f"BatchEngine: RK4 with {self.steps} steps misses the stated tolerance "
                                  f"{tolerance} against CVODES (errors {out.errors}) on flights {out.flights}; "
                                  f"use more steps (BatchEngine.for_tolerance)")
        return out

    def _errors(self, x0, p, span, ref, tolerance, got=None) -> np.ndarray:
        if got is None:
            got = self.run(x0, p=p, span=span, threads=1)
        unknown = [k for k in tolerance if k not in ref]
        if unknown:
            raise ModelInputError(f"tolerance: {unknown[0]!r} is not a state or output of model "
                                  f"{self.model.name!r}")
        return np.array([float(np.max(np.abs(np.asarray(got[k]) - ref[k]))) for k in tolerance])


def _tolerances(tolerance) -> dict:
    """``tolerance`` checked: a non-empty mapping of names to positive finite numbers."""
    if not isinstance(tolerance, dict) or not tolerance:
        raise ModelInputError(f"tolerance must be a non-empty dict of final-state names to the largest error "
                              f"allowed (e.g. {{'h': 1e-4}}), got {tolerance!r}")
    return {k: positive_number(v, f"tolerance[{k!r}]", ModelInputError) for k, v in tolerance.items()}


def _ptr(a: np.ndarray):
    return a.ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def _reference(model: Model, x0, p, span) -> dict:
    """CVODES final states and outputs of each flight at rtol = atol = 1e-12 (one by one)."""
    from ._run import simulate

    X0, s0x = batch_states(model, x0)
    n = X0.shape[1]
    P = batch_parameters(model, p, n)
    s0, s1, _ = span_of(model, span, 2, s0x)
    finals = []
    for i in range(n):
        traj = simulate(model, dict(zip(model.state_names, X0[:, i])), p=dict(zip(model.parameter_names, P[:, i])),
                        span=(s0, s1), grid=2, rtol=1e-12, atol=1e-12)
        finals.append(traj.final)
    return {k: np.array([f[k] for f in finals]) for k in finals[0]}


_KERNELS: "weakref.WeakKeyDictionary[Model, dict]" = weakref.WeakKeyDictionary()


def _kernel(model: Model, lift: bool):
    """The compiled library of the model's RK4 step and outputs (cached per model, and on disk)."""
    found = _KERNELS.setdefault(model, {}).get(lift)
    if found is not None:
        return found
    guards = ca.vertcat(*[g.expr for g in model.guards]) if model.guards else ca.SX(0, 1)
    rhs = ca.Function("rhs", [model.x, model.p, model.s], [model.rhs, ca.densify(guards)])
    lifted = lift_trigonometry(rhs) if lift else None
    if lifted is None or not lifted.angles:
        lifted = None
        f, ne = rhs, model.nx
    else:
        f, ne = lifted.function, lifted.nx
    X, P, s, h = ca.SX.sym("x", ne), ca.SX.sym("p", model.np), ca.SX.sym("s"), ca.SX.sym("h")
    k1 = f(X, P, s)[0]
    k2 = f(X + h / 2 * k1, P, s + h / 2)[0]
    k3 = f(X + h / 2 * k2, P, s + h / 2)[0]
    k4 = f(X + h * k3, P, s + h)[0]
    xn = X + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    step = ca.Function("rk4_step", [X, P, s, h], [xn, f(xn, P, s + h)[1]])
    lanes = lanes_function(step, "rk4_lanes", (True, True, False, False))
    xo = ca.SX.sym("x", ne)
    y = ca.substitute(ca.densify(model.y), ca.vertcat(model.x, model.p, model.s), ca.vertcat(xo[:model.nx], P, s))
    outputs = ca.Function("rk4_outputs", [xo, P, s], [y])
    lift_c = "" if lifted is None else "\n".join(
        f"      x[{model.nx + i} * LANES + l] = sin(x[{a} * LANES + l]); "
        f"x[{model.nx + len(lifted.angles) + i} * LANES + l] = cos(x[{a} * LANES + l]);"
        for i, a in enumerate(lifted.angles))
    sizes = dict(sz_arg=outputs.sz_arg(), sz_res=outputs.sz_res(), sz_iw=max(1, outputs.sz_iw()),
                 sz_w=max(1, outputs.sz_w()))
    driver = _DRIVER.format(nx=model.nx, ne=ne, np=model.np, ng=guards.numel(), ny=max(1, model.y.numel()),
                            lanes=LANES, lift=lift_c, **sizes)
    lib = compile_kernel("rk4", [outputs], PRELUDE + lanes + "\n" + driver)
    dp = ctypes.POINTER(ctypes.c_double)
    lib.aerotraj_batch.argtypes = [ctypes.c_long, ctypes.c_int, ctypes.c_double, ctypes.c_double, dp, dp, dp, dp,
                                   ctypes.POINTER(ctypes.c_int)]
    lib.aerotraj_batch.restype = ctypes.c_int
    _KERNELS[model][lift] = (lib, lifted)
    return lib, lifted
