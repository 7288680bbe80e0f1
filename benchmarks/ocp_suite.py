"""Benchmark of the optimal-control layer (issue 8 §5): aerotraj against the transcriptions users write.

Problems (each stated once below as a :class:`Spec` and transcribed by every method):

* the brachistochrone (bead on a wire, free final time; closed form: the cycloid);
* Goddard's rocket in the normalised COPS form (Dolan & Moré; published h_f = 1.01283),
  one phase; the three-phase statement (full thrust, singular arc, coast) needs
  ``aerotraj.ocp.MultiPhaseProblem`` and is reported "not available" without it;
* a vertical rocket ascent in SI units, states of very different magnitudes
  (h ~ 1e5 m, v ~ 1e3 m/s, m ~ 1e4 kg, thrust ~ 1e5 N), unscaled by the user;
* Van der Pol (min ∫ x1² + x2² + u² over 10 s, |u| ≤ 1);
* dymos's balanced field length (``problems/balanced_field.py``: five phases, two
  branches from the engine failure ending at the same range; dymos publishes 2197 m),
  aerotraj only.

Each runs at the mesh that meets a 1e-6 relative local defect: ``refine(tol=1e-6)`` of
aerotraj from 10 intervals picks it at the start of the run. The methods, interleaved
round by round so that machine load affects them alike (medians of ``--repeat`` runs):

* **aerotraj**: ``OptimalControlProblem(...).build()`` then ``solve()`` (Legendre
  degree 3, quadratic controls, the default);
* **Opti**: a plain ``casadi.Opti`` transcription of the SAME discretisation written
  here (same mesh, Legendre degree 3, discontinuous quadratic controls at the
  Gauss–Lobatto points, Ipopt with the same tolerance and exact Hessian): the ">= 3x"
  target;
* **rockit** (``rockit-meco``), **AeroSandbox** and **dymos**, when installed
  (optional, import-guarded), as their users write them: rockit's
  ``DirectCollocation`` (Legendre degree 3, its piecewise-constant controls),
  AeroSandbox's ``Opti`` with trapezoidal derivative constraints on ``3N + 1`` points,
  dymos's Gauss–Lobatto transcription (order 3, ``N`` segments) of an OpenMDAO
  component that evaluates the same rates with CasADi (exact partials), solved by
  OpenMDAO's SLSQP (``ScipyOptimizeDriver``: dymos's IPOPT route needs pyoptsparse,
  which PyPI does not have). The ">= 10x" target is against rockit and dymos.

Errors are relative to each problem's reference optimum (printed with its source). The
refinement target compares ``refine(tol=1e-8)`` from 10 intervals (every pass: build,
solve, defect check) with one cold build + solve at its final mesh (with the same Ipopt
tolerance, 1e-10, that refine uses for 1e-8). Every target line
says MET or NOT MEASURED / NOT MET from this run's numbers. Timings on a shared machine
are noisy: run it twice.

Usage: ``python benchmarks/ocp_suite.py [--repeat N] [--quick]`` (progress on stderr).
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import math
import os
import statistics
import sys
import tempfile
import time
import warnings
from dataclasses import dataclass
from typing import Callable

import casadi as ca
import numpy as np
from scipy.optimize import brentq

from aerotraj.model import Var, make_model
from aerotraj.ocp import OptimalControlProblem

IPOPT = {"print_level": 0, "sb": "yes", "tol": 1e-8, "max_iter": 500, "hessian_approximation": "exact"}


def progress(msg: str) -> None:
    print(msg, file=sys.stderr, flush=True)


# --------------------------------------------------------------------------- problem statements
@dataclass
class Spec:
    """One problem, in terms every transcription below understands.

    ``rates(s)`` maps every state to its rate (CasADi expressions of ``s``, a dict of
    symbols by name); ``T`` is the fixed final time or ``(guess, lower, upper)``;
    ``objective`` is ``("min_T",)``, ``("max_final", state)`` or ``("min_integral",
    L)``; ``guess(f)`` gives every state and control at fractions ``f`` of the span.
    """

    name: str
    states: tuple
    controls: tuple
    rates: Callable
    initial: dict
    final: dict
    bounds: dict
    T: object
    objective: tuple
    guess: Callable
    reference: float = math.nan
    source: str = ""


def brachistochrone() -> Spec:
    g, xf, yf = 9.81, 2.0, 1.0
    phi = brentq(lambda p: (p - math.sin(p)) / (1 - math.cos(p)) - xf / yf, 1e-6, 2 * math.pi - 1e-6, xtol=1e-15)
    a = yf / (1 - math.cos(phi))
    return Spec("brachistochrone", ("x", "y", "v"), ("theta",),
                lambda s: {"x": s["v"] * ca.cos(s["theta"]), "y": s["v"] * ca.sin(s["theta"]),
                           "v": g * ca.sin(s["theta"])},
                {"x": 0.0, "y": 0.0, "v": 0.0}, {"x": xf, "y": yf}, {"theta": (-math.pi / 2, math.pi / 2)},
                (1.0, 0.1, 5.0), ("min_T",),
                lambda f: {"x": xf * f, "y": yf * f, "v": 3.0 * f, "theta": 0.5 + 0 * f},
                phi / math.sqrt(g / a), "cycloid closed form")


def goddard() -> Spec:
    def rates(s):
        drag = 0.5 * 620 * s["v"] ** 2 * ca.exp(-500 * (s["h"] - 1))
        return {"h": s["v"], "v": (s["T"] - drag) / s["m"] - 1 / s["h"] ** 2, "m": -s["T"] / 0.5}
    return Spec("Goddard (COPS)", ("h", "v", "m"), ("T",), rates, {"h": 1.0, "v": 0.0, "m": 1.0}, {"m": 0.6},
                {"T": (0.0, 3.5), "v": (0.0, math.inf), "m": (0.6, 1.0)}, (0.2, 0.05, 1.0), ("max_final", "h"),
                lambda f: {"h": 1 + 0.012 * f, "v": 0.05 + 0 * f, "m": 1 - 0.4 * f, "T": 1.75 + 0 * f},
                1.01283691832, "bang-singular-coast structure by scipy, tests/test_ocp_refine.py; COPS: 1.01283")


def si_ascent() -> Spec:
    """Vertical ascent, SI units: thrust <= 800 kN, c = 2500 m/s, 30 t → 10 t, exponential atmosphere."""
    R, g0 = 6.371e6, 9.81

    def rates(s):
        drag = 1.225 * s["v"] ** 2 * ca.exp(-s["h"] / 7500.0)                 # ½ ρ0 C_D A v², C_D A = 2 m²
        return {"h": s["v"], "v": (s["F"] - drag) / s["m"] - g0 * (R / (R + s["h"])) ** 2, "m": -s["F"] / 2500.0}
    return Spec("SI ascent (1e5/1e3/1e4)", ("h", "v", "m"), ("F",), rates, {"h": 0.0, "v": 0.0, "m": 3e4},
                {"m": 1e4}, {"F": (0.0, 8e5), "v": (0.0, math.inf), "m": (1e4, 3e4)}, (200.0, 50.0, 600.0),
                ("max_final", "h"), lambda f: {"h": 2e5 * f, "v": 1000.0 + 0 * f, "m": 3e4 - 2e4 * np.minimum(3 * f, 1),
                                               "F": 3e5 + 0 * f}, math.nan, "aerotraj refined to 1e-10 in this run")


def van_der_pol() -> Spec:
    return Spec("Van der Pol", ("x1", "x2"), ("u",),
                lambda s: {"x1": (1 - s["x2"] ** 2) * s["x1"] - s["x2"] + s["u"], "x2": s["x1"]},
                {"x1": 0.0, "x2": 1.0}, {}, {"u": (-1.0, 1.0)}, 10.0,
                ("min_integral", lambda s: s["x1"] ** 2 + s["x2"] ** 2 + s["u"] ** 2),
                lambda f: {"x1": 0 * f, "x2": 1 + 0 * f, "u": 0 * f}, math.nan, "aerotraj refined to 1e-10 in this run")


def sense(spec: Spec) -> float:
    return -1.0 if spec.objective[0] == "max_final" else 1.0


# --------------------------------------------------------------------------- aerotraj
def aerotraj_problem(spec: Spec, mesh=None, intervals: int = 10) -> OptimalControlProblem:
    model = make_model(spec.name, states=[Var(n) for n in spec.states], controls=[Var(n) for n in spec.controls],
                       parameters=[], independent=Var("t", "s"), build=lambda s: (spec.rates(s), [], []))
    ocp = OptimalControlProblem(model, intervals=intervals, mesh=mesh, degree=3)
    if isinstance(spec.T, tuple):
        end = ocp.variable("t_final", guess=spec.T[0], lower=spec.T[1], upper=spec.T[2])
    else:
        end = spec.T
    ocp.span(0.0, end)
    ocp.initial_state(spec.initial)
    for n, v in spec.final.items():
        ocp.final(n, equals=v)
    for n, (lo, hi) in spec.bounds.items():
        ocp.bound(n, lower=None if lo == -math.inf else lo, upper=None if hi == math.inf else hi)
    kind = spec.objective[0]
    if kind == "min_T":
        ocp.minimize(terminal=end)
    elif kind == "max_final":
        ocp.maximize(terminal=model[spec.objective[1]])
    else:
        ocp.minimize(integral=spec.objective[1]({n: model[n] for n in spec.states + spec.controls}))
    return ocp


def aerotraj_guess(spec: Spec) -> dict:
    T = spec.T[0] if isinstance(spec.T, tuple) else spec.T
    guess = {n: (lambda t, n=n: spec.guess(np.asarray(t) / T)[n]) for n in spec.states + spec.controls}
    if isinstance(spec.T, tuple):
        guess["t_final"] = T
    return guess


def run_aerotraj(spec: Spec, mesh, nlp_tol: float = IPOPT["tol"]) -> dict:
    tic = time.perf_counter()
    solver = aerotraj_problem(spec, mesh=mesh).build(tol=nlp_tol, ipopt={"max_iter": IPOPT["max_iter"]})
    built = time.perf_counter()
    sol = solver.solve(guess=aerotraj_guess(spec))
    done = time.perf_counter()
    return {"build": built - tic, "solve": done - built, "iterations": sol.iterations, "objective": sol.objective,
            "ok": sol.success}


# --------------------------------------------------------------------------- plain casadi.Opti, same discretisation
def _lagrange(nodes, x):
    """Lagrange basis on ``nodes`` at ``x``: shape (len(x), len(nodes))."""
    out = np.ones((len(x), len(nodes)))
    for j, nj in enumerate(nodes):
        for r, nr in enumerate(nodes):
            if r != j:
                out[:, j] *= (np.asarray(x) - nr) / (nj - nr)
    return out


def collocation_matrices(d: int = 3):
    """Legendre points, derivative matrix C[j, r], continuity D[j], quadrature B[r] (numpy polynomials)."""
    tau = np.append(0.0, ca.collocation_points(d, "legendre"))
    C, D, B = np.zeros((d + 1, d)), np.zeros(d + 1), np.zeros(d)
    for j in range(d + 1):
        p = np.poly1d([1.0])
        for r in range(d + 1):
            if r != j:
                p *= np.poly1d([1.0, -tau[r]]) / (tau[j] - tau[r])
        D[j] = p(1.0)
        C[j] = np.polyder(p)(tau[1:])
    for r in range(d):
        p = np.poly1d([1.0])
        for q in range(d):
            if q != r:
                p *= np.poly1d([1.0, -tau[q + 1]]) / (tau[r + 1] - tau[q + 1])
        B[r] = np.polyint(p)(1.0)
    return tau, C, D, B


def run_opti(spec: Spec, mesh) -> dict:
    tic = time.perf_counter()
    d, N = 3, len(mesh) - 1
    tau, C, D, B = collocation_matrices(d)
    Lc = _lagrange(np.array([0.0, 0.5, 1.0]), tau)                               # quadratic control at τ_r
    nx, nu = len(spec.states), len(spec.controls)
    x, u = ca.MX.sym("x", nx), ca.MX.sym("u", nu)
    sym = {**{n: x[i] for i, n in enumerate(spec.states)}, **{n: u[i] for i, n in enumerate(spec.controls)}}
    rates = spec.rates(sym)
    f = ca.Function("f", [x, u], [ca.vertcat(*[rates[n] for n in spec.states])])
    L = ca.Function("L", [x, u], [spec.objective[1](sym)]) if spec.objective[0] == "min_integral" else None
    opti = ca.Opti()
    X = opti.variable(nx, N * (d + 1) + 1)
    U = opti.variable(nu, 3 * N)
    T = opti.variable() if isinstance(spec.T, tuple) else spec.T
    J = 0
    for i in range(N):
        h = (mesh[i + 1] - mesh[i]) * T
        Xi = X[:, i * (d + 1):(i + 1) * (d + 1)]
        Upts = ca.mtimes(U[:, 3 * i:3 * i + 3], ca.DM(Lc.T))
        for r in range(1, d + 1):
            opti.subject_to(h * f(Xi[:, r], Upts[:, r]) == ca.mtimes(Xi, ca.DM(C[:, r - 1])))
            if L is not None:
                J += h * B[r - 1] * L(Xi[:, r], Upts[:, r])
        opti.subject_to(X[:, (i + 1) * (d + 1)] == ca.mtimes(Xi, ca.DM(D)))
    for i, n in enumerate(spec.states):
        opti.subject_to(X[i, 0] == spec.initial[n])
        if n in spec.final:
            opti.subject_to(X[i, -1] == spec.final[n])
    for n, (lo, hi) in spec.bounds.items():
        row = X[spec.states.index(n), :] if n in spec.states else U[spec.controls.index(n), :]
        if lo > -math.inf:
            opti.subject_to(row >= lo)
        if hi < math.inf:
            opti.subject_to(row <= hi)
    if isinstance(spec.T, tuple):
        opti.subject_to(opti.bounded(spec.T[1], T, spec.T[2]))
        opti.set_initial(T, spec.T[0])
    kind = spec.objective[0]
    opti.minimize(T if kind == "min_T" else -X[spec.states.index(spec.objective[1]), -1] if kind == "max_final"
                  else J)
    frac = np.concatenate([(mesh[i] + (mesh[i + 1] - mesh[i]) * tau) for i in range(N)] + [[1.0]])
    g = spec.guess(frac)
    for i, n in enumerate(spec.states):
        opti.set_initial(X[i, :], g[n])
    cfrac = np.concatenate([mesh[i] + (mesh[i + 1] - mesh[i]) * np.array([0.0, 0.5, 1.0]) for i in range(N)])
    gc = spec.guess(cfrac)
    for i, n in enumerate(spec.controls):
        opti.set_initial(U[i, :], gc[n])
    opti.solver("ipopt", {"print_time": False}, dict(IPOPT))
    built = time.perf_counter()
    try:
        sol = opti.solve()
        ok, stats, value = True, sol.stats(), float(sol.value(opti.f))
    except RuntimeError:
        ok, stats, value = False, opti.stats(), float(opti.debug.value(opti.f))
    done = time.perf_counter()
    return {"build": built - tic, "solve": done - built, "iterations": int(stats.get("iter_count", -1)),
            "objective": sense(spec) * value, "ok": ok and bool(stats.get("success", False))}


# --------------------------------------------------------------------------- rockit (optional)
def run_rockit(spec: Spec, mesh) -> dict:
    import rockit

    tic = time.perf_counter()
    N = len(mesh) - 1
    free = isinstance(spec.T, tuple)
    ocp = rockit.Ocp(T=rockit.FreeTime(spec.T[0]) if free else spec.T)
    sym = {n: ocp.state() for n in spec.states}
    sym.update({n: ocp.control() for n in spec.controls})
    rates = spec.rates(sym)
    for n in spec.states:
        ocp.set_der(sym[n], rates[n])
        ocp.subject_to(ocp.at_t0(sym[n]) == spec.initial[n])
        if n in spec.final:
            ocp.subject_to(ocp.at_tf(sym[n]) == spec.final[n])
    for n, (lo, hi) in spec.bounds.items():
        if lo > -math.inf:
            ocp.subject_to(sym[n] >= lo)
        if hi < math.inf:
            ocp.subject_to(sym[n] <= hi)
    if free:
        ocp.subject_to(ocp.T >= spec.T[1])
        ocp.subject_to(ocp.T <= spec.T[2])
    kind = spec.objective[0]
    if kind == "min_T":
        ocp.add_objective(ocp.T)
    elif kind == "max_final":
        ocp.add_objective(-ocp.at_tf(sym[spec.objective[1]]))
    else:
        ocp.add_objective(ocp.integral(spec.objective[1](sym)))
    T0 = spec.T[0] if free else spec.T
    guess = spec.guess(np.linspace(0.0, 1.0, 3))                                  # linear guesses in t
    for n in spec.states + spec.controls:
        g0, g1 = float(guess[n][0]), float(2 * guess[n][1] - guess[n][0])
        ocp.set_initial(sym[n], g0 + (g1 - g0) * ocp.t / T0)
    ocp.solver("ipopt", {"print_time": False, "ipopt": dict(IPOPT)})
    ocp.method(rockit.DirectCollocation(N=N, degree=3, scheme="legendre"))
    built = time.perf_counter()
    try:
        sol = ocp.solve()
        ok, value = True, float(sol.value(ocp.objective))
        stats = sol.stats
    except RuntimeError:
        ok, value, stats = False, math.nan, {}
    done = time.perf_counter()
    stats = stats() if callable(stats) else stats
    return {"build": built - tic, "solve": done - built, "iterations": int(stats.get("iter_count", -1)),
            "objective": sense(spec) * value, "ok": ok}


# --------------------------------------------------------------------------- AeroSandbox (optional)
def run_aerosandbox(spec: Spec, mesh) -> dict:
    import aerosandbox as asb

    tic = time.perf_counter()
    n = 3 * (len(mesh) - 1) + 1
    opti = asb.Opti()
    free = isinstance(spec.T, tuple)
    T = opti.variable(init_guess=spec.T[0], lower_bound=spec.T[1], upper_bound=spec.T[2]) if free else spec.T
    frac = np.linspace(0.0, 1.0, n)
    t = frac * T
    guess = spec.guess(frac)
    sym = {}
    for name in spec.states + spec.controls:
        lo, hi = spec.bounds.get(name, (-math.inf, math.inf))
        sym[name] = opti.variable(init_guess=np.asarray(guess[name], dtype=float),
                                  lower_bound=None if lo == -math.inf else lo,
                                  upper_bound=None if hi == math.inf else hi)
    rates = spec.rates(sym)
    for name in spec.states:
        opti.constrain_derivative(derivative=rates[name], variable=sym[name], with_respect_to=t,
                                  method="trapezoidal")
        opti.subject_to(sym[name][0] == spec.initial[name])
        if name in spec.final:
            opti.subject_to(sym[name][-1] == spec.final[name])
    kind = spec.objective[0]
    if kind == "min_T":
        opti.minimize(T)
    elif kind == "max_final":
        opti.maximize(sym[spec.objective[1]][-1])
    else:
        integrand = spec.objective[1](sym)
        dt = ca.diff(t) if free else np.diff(t)
        opti.minimize(ca.sum1(0.5 * (integrand[1:] + integrand[:-1]) * dt))
    built = time.perf_counter()
    try:
        sol = opti.solve(verbose=False, max_iter=IPOPT["max_iter"], options={"ipopt.tol": IPOPT["tol"]})
        ok, stats, value = True, sol.stats(), float(sol.value(opti.f))
    except RuntimeError:
        ok, stats, value = False, opti.stats(), math.nan
    done = time.perf_counter()
    return {"build": built - tic, "solve": done - built, "iterations": int(stats.get("iter_count", -1)),
            "objective": sense(spec) * value, "ok": ok}


# --------------------------------------------------------------------------- dymos (optional)
def dymos_ode(spec: Spec):
    """An OpenMDAO component evaluating ``spec.rates`` (and an integrand ``L``) with CasADi, exact partials."""
    import openmdao.api as om

    names = spec.states + spec.controls
    z = ca.SX.sym("z", len(names))
    sym = {n: z[i] for i, n in enumerate(names)}
    rates = spec.rates(sym)
    outs = [rates[n] for n in spec.states]
    if spec.objective[0] == "min_integral":
        outs.append(spec.objective[1](sym))
    rhs = ca.vertcat(*outs)
    f, jac = ca.Function("f", [z], [rhs]), ca.Function("J", [z], [ca.densify(ca.jacobian(rhs, z))])
    out_names = [f"{n}_dot" for n in spec.states] + (["L"] if spec.objective[0] == "min_integral" else [])

    class CasadiODE(om.ExplicitComponent):
        def initialize(self):
            self.options.declare("num_nodes", types=int)

        def setup(self):
            nn = self.options["num_nodes"]
            self._f, self._jac = f.map(nn), jac.map(nn)
            nodes = np.arange(nn)
            for n in names:
                self.add_input(n, shape=(nn,))
            for o in out_names:
                self.add_output(o, shape=(nn,))
                for n in names:
                    self.declare_partials(o, n, rows=nodes, cols=nodes)

        def compute(self, inputs, outputs):
            F = np.asarray(self._f(np.vstack([inputs[n] for n in names])))
            for i, o in enumerate(out_names):
                outputs[o] = F[i]

        def compute_partials(self, inputs, partials):
            nn = self.options["num_nodes"]
            J = np.asarray(self._jac(np.vstack([inputs[n] for n in names]))).reshape(len(out_names), nn, len(names))
            for i, o in enumerate(out_names):
                for j, n in enumerate(names):
                    partials[o, n] = J[i, :, j]

    return CasadiODE


def run_dymos(spec: Spec, mesh) -> dict:
    """dymos (Gauss–Lobatto, order 3, N segments) with OpenMDAO's ScipyOptimizeDriver (SLSQP): no
    pyoptsparse/IPOPT on PyPI, so this is what a pip user of dymos gets."""
    import dymos as dm
    import openmdao.api as om

    tic = time.perf_counter()
    N = len(mesh) - 1
    prob = om.Problem(reports=False)
    prob.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", maxiter=200, tol=IPOPT["tol"], disp=False)
    prob.driver.declare_coloring()
    phase = dm.Phase(ode_class=dymos_ode(spec), transcription=dm.GaussLobatto(num_segments=N, order=3))
    traj = dm.Trajectory()
    traj.add_phase("phase0", phase)
    prob.model.add_subsystem("traj", traj)
    free = isinstance(spec.T, tuple)
    if free:
        phase.set_time_options(fix_initial=True, duration_bounds=(spec.T[1], spec.T[2]), units=None)
    else:
        phase.set_time_options(fix_initial=True, fix_duration=True, units=None)
    for n in spec.states:
        lo, hi = spec.bounds.get(n, (-math.inf, math.inf))
        phase.add_state(n, rate_source=f"{n}_dot", targets=[n], fix_initial=True, fix_final=n in spec.final,
                        lower=None if lo == -math.inf else lo, upper=None if hi == math.inf else hi)
    for n in spec.controls:
        lo, hi = spec.bounds.get(n, (-math.inf, math.inf))
        phase.add_control(n, targets=[n], lower=None if lo == -math.inf else lo,
                          upper=None if hi == math.inf else hi, continuity=True, rate_continuity=False)
    kind = spec.objective[0]
    if kind == "min_T":
        phase.add_objective("time", loc="final")
    elif kind == "max_final":
        phase.add_objective(spec.objective[1], loc="final", scaler=-1.0)
    else:
        phase.add_state("J", rate_source="L", fix_initial=True)
        phase.add_objective("J", loc="final")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        prob.setup(check=False)
    T0 = spec.T[0] if free else spec.T
    phase.set_time_val(initial=0.0, duration=T0)
    ends = spec.guess(np.array([0.0, 1.0]))
    for n in spec.states:
        start = spec.initial[n]
        phase.set_state_val(n, [start, spec.final.get(n, float(ends[n][1]))])
    for n in spec.controls:
        phase.set_control_val(n, [float(ends[n][0]), float(ends[n][1])])
    if kind == "min_integral":
        phase.set_state_val("J", [0.0, 1.0])
    built = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()), warnings.catch_warnings():  # OpenMDAO's coloring report
        warnings.simplefilter("ignore")
        result = prob.run_driver()
    done = time.perf_counter()
    ok = bool(getattr(result, "success", not result))
    if kind == "min_T":
        value = float(prob.get_val("traj.phase0.timeseries.time")[-1, 0])
    else:
        name = spec.objective[1] if kind == "max_final" else "J"
        value = float(prob.get_val(f"traj.phase0.timeseries.{name}")[-1, 0])
    iters = getattr(result, "iter_count", getattr(prob.driver, "iter_count", -1))
    return {"build": built - tic, "solve": done - built, "iterations": int(iters), "objective": value,
            "ok": ok}


# --------------------------------------------------------------------------- Goddard in three phases
def run_goddard_three_phases(MultiPhaseProblem) -> dict:
    """Full thrust on [0, t1] (no control), singular arc on [t1, t2] (0 <= T <= 3.5), coast on [t2, tf]."""
    def rocket(thrust):
        def build(s):
            T = s["T"] if thrust is None else thrust
            drag = 0.5 * 620 * s["v"] ** 2 * ca.exp(-500 * (s["h"] - 1))
            return {"h": s["v"], "v": (T - drag) / s["m"] - 1 / s["h"] ** 2, "m": -T / 0.5}, [], []
        return make_model(f"Goddard, T = {thrust}", states=[Var("h"), Var("v"), Var("m")],
                          controls=[Var("T")] if thrust is None else [], parameters=[], independent=Var("t"),
                          build=build)

    tic = time.perf_counter()
    mp = MultiPhaseProblem()
    t1 = mp.variable("t1", guess=0.02, lower=0.0, upper=0.3)
    t2 = mp.variable("t2", guess=0.08, lower=0.0, upper=0.5)
    tf = mp.variable("tf", guess=0.2, lower=0.01, upper=1.0)
    burn = mp.phase("burn", rocket(3.5), intervals=10)
    arc = mp.phase("arc", rocket(None), intervals=20)
    coast = mp.phase("coast", rocket(0.0), intervals=20)
    burn.span(0.0, t1)
    arc.span(t1, t2)
    coast.span(t2, tf)
    burn.initial_state({"h": 1.0, "v": 0.0, "m": 1.0})
    arc.bound("T", lower=0.0, upper=3.5)
    for phase in (burn, arc, coast):
        phase.bound("m", lower=0.6)
    mp.link(burn, arc)
    mp.link(arc, coast)
    coast.maximize(terminal="h")
    solver = mp.build()
    built = time.perf_counter()
    sol = solver.solve(guess={"arc": {"T": 1.75}})
    done = time.perf_counter()
    return {"build": built - tic, "solve": done - built, "iterations": sol.iterations,
            "objective": sol["coast"].final["h"], "ok": sol.success}


# --------------------------------------------------------------------------- the balanced field
def balanced_field_example():
    """``problems/balanced_field.py`` as a module (it runs once on loading: its printout and figure discarded)."""
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir, "problems", "balanced_field.py")
    spec = importlib.util.spec_from_file_location("balanced_field", path)
    module = importlib.util.module_from_spec(spec)
    argv, sys.argv = sys.argv, [path, "--out", tempfile.mkdtemp(prefix="balanced-field-")]
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            spec.loader.exec_module(module)
    finally:
        sys.argv = argv
    return module


def run_balanced_field(example) -> dict:
    """The example's statement (20 intervals a phase): build, then solve from its simulated guess."""
    tic = time.perf_counter()
    solver = example.balanced_field().build(ipopt={"max_iter": 500})
    built = time.perf_counter()
    sol = solver.solve()
    done = time.perf_counter()
    return {"build": built - tic, "solve": done - built, "iterations": sol.iterations,
            "objective": sol["rto"].final["r"], "ok": sol.success}


# --------------------------------------------------------------------------- the run
def installed(module: str) -> bool:
    return importlib.util.find_spec(module) is not None


def median(runs, key):
    return statistics.median(r[key] for r in runs)


def main(argv=None) -> int:
    """Run the suite; OpenMDAO's scratch output (coloring files) goes to a temporary folder."""
    with tempfile.TemporaryDirectory(prefix="ocp_suite_openmdao_") as work:
        os.environ["OPENMDAO_WORKDIR"] = work
        return run_suite(argv)


def run_suite(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                     epilog="Prints a table per problem and MET/NOT MET per target.")
    parser.add_argument("--repeat", type=int, default=3, help="interleaved rounds (median of them; default 3)")
    parser.add_argument("--quick", action="store_true", help="one round, and no Van der Pol")
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    repeat = 1 if args.quick else args.repeat
    warnings.filterwarnings("ignore")
    specs = [brachistochrone(), goddard(), si_ascent()] + ([] if args.quick else [van_der_pol()])
    methods = {"aerotraj": run_aerotraj, "Opti": run_opti}
    optional = {"rockit": ("rockit", run_rockit), "AeroSandbox": ("aerosandbox", run_aerosandbox),
                "dymos": ("dymos", run_dymos)}
    for label, (module, fn) in optional.items():
        if installed(module):
            methods[label] = fn
        else:
            progress(f"{label}: not installed (pip install {'rockit-meco' if module == 'rockit' else module}): "
                     f"NOT MEASURED")

    meshes, refine_runs = {}, {}
    for spec in specs:
        progress(f"{spec.name}: choosing the mesh (refine to 1e-6 from 10 intervals)")
        sol = aerotraj_problem(spec).refine(tol=1e-6, guess=aerotraj_guess(spec))
        meshes[spec.name] = sol.solver.problem.mesh
        if not sol.success:
            progress(f"  {sol.message}")
        if math.isnan(spec.reference):
            ref = aerotraj_problem(spec).refine(tol=1e-10, guess=aerotraj_guess(spec), max_intervals=4000)
            spec.reference = ref.objective if ref.success else math.nan
            spec.source += "" if ref.success else f" (FAILED: {ref.message})"

    try:
        from aerotraj.ocp import MultiPhaseProblem
    except ImportError:
        MultiPhaseProblem = None
    results = {(s.name, m): [] for s in specs for m in methods}
    three, field = [], []
    progress("loading problems/balanced_field.py (it solves once)")
    field_example = balanced_field_example()
    for r in range(repeat):
        if MultiPhaseProblem is not None:
            progress(f"round {r + 1}/{repeat}: Goddard in three phases: aerotraj")
            three.append(run_goddard_three_phases(MultiPhaseProblem))
        progress(f"round {r + 1}/{repeat}: balanced field length: aerotraj")
        field.append(run_balanced_field(field_example))
        for spec in specs:
            for label, fn in methods.items():
                progress(f"round {r + 1}/{repeat}: {spec.name}: {label}")
                try:
                    results[spec.name, label].append(fn(spec, meshes[spec.name]))
                except Exception as err:                                       # a baseline that cannot run
                    results[spec.name, label].append({"build": math.nan, "solve": math.nan, "iterations": -1,
                                                      "objective": math.nan, "ok": False,
                                                      "error": f"{type(err).__name__}: {err}"[:120]})
            progress(f"round {r + 1}/{repeat}: {spec.name}: refine to 1e-8 and one solve at its final mesh")
            tic = time.perf_counter()
            fine = aerotraj_problem(spec).refine(tol=1e-8, guess=aerotraj_guess(spec))
            refine_time = time.perf_counter() - tic
            once = run_aerotraj(spec, fine.solver.problem.mesh, nlp_tol=1e-10)      # refine's Ipopt tol for 1e-8
            refine_runs.setdefault(spec.name, []).append(
                {"refine": refine_time, "once": once["build"] + once["solve"], "ok": fine.success,
                 "intervals": fine.solver.problem.intervals, "passes": len(fine.refinement.passes),
                 "error": abs(fine.objective - spec.reference) / abs(spec.reference)})

    print("aerotraj optimal-control suite (times: medians of", repeat, "interleaved rounds; a shared machine is noisy)")
    targets = []
    for spec in specs:
        N = len(meshes[spec.name]) - 1
        print(f"\n{spec.name}: {N} intervals (meets 1e-6), reference {spec.reference:.12g} ({spec.source})")
        print(f"  {'method':<12} {'build [s]':>10} {'solve [s]':>10} {'total [s]':>10} {'iters':>6} {'rel. error':>11}"
              f" {'aerotraj x':>11}")
        base = results[spec.name, "aerotraj"]
        base_total = median(base, "build") + median(base, "solve")
        for label in methods:
            runs = results[spec.name, label]
            total = median(runs, "build") + median(runs, "solve")
            err = abs(runs[-1]["objective"] - spec.reference) / abs(spec.reference)
            failure = runs[-1].get("error", "solver did not converge")
            note = "" if all(r["ok"] for r in runs) else f"  (FAILED: {failure})"
            print(f"  {label:<12} {median(runs, 'build'):10.4f} {median(runs, 'solve'):10.4f} {total:10.4f} "
                  f"{runs[-1]['iterations']:6d} {err:11.2e} {total / base_total:11.2f}{note}")
            if label in ("Opti", "rockit", "dymos"):
                need = 3.0 if label == "Opti" else 10.0
                ratio = total / base_total
                if not all(r["ok"] for r in base):
                    verdict = "NOT MET (aerotraj failed)"
                elif not all(r["ok"] for r in runs):
                    verdict = f"NOT MEASURED ({label} failed)"
                else:
                    verdict = "MET" if ratio >= need else "NOT MET"
                targets.append((f"{spec.name}: build+solve >= {need:g}x faster than {label}", f"{ratio:.2f}x",
                                verdict))
        for label in ("rockit", "dymos"):
            if label not in methods:
                targets.append((f"{spec.name}: >= 10x faster than {label}", "-", "NOT MEASURED (not installed)"))
        rr = refine_runs[spec.name]
        ratio = statistics.median(r["refine"] for r in rr) / statistics.median(r["once"] for r in rr)
        print(f"  refine to 1e-8 from 10 intervals: {statistics.median(r['refine'] for r in rr):.4f} s in "
              f"{rr[-1]['passes']} passes to {rr[-1]['intervals']} intervals (objective error {rr[-1]['error']:.1e}); "
              f"one build+solve there {statistics.median(r['once'] for r in rr):.4f} s: ratio {ratio:.2f}"
              f"{'' if rr[-1]['ok'] else ' (refinement did NOT meet 1e-8)'}")
        targets.append((f"{spec.name}: refinement to 1e-8 <= 3x the solve at its final mesh", f"{ratio:.2f}x",
                        "MET" if rr[-1]["ok"] and ratio <= 3.0 else "NOT MET"))
    print("\nGoddard, three phases (full thrust, singular arc, coast; 10 + 20 + 20 intervals): ", end="")
    if three:
        total = median(three, "build") + median(three, "solve")
        one = results[goddard().name, "aerotraj"]
        err = abs(three[-1]["objective"] - goddard().reference) / goddard().reference
        print(f"build {median(three, 'build'):.4f} s, solve {median(three, 'solve'):.4f} s, total {total:.4f} s, "
              f"{three[-1]['iterations']} iterations, rel. error {err:.2e}"
              f"{'' if all(r['ok'] for r in three) else ' (FAILED)'}; the one-phase aerotraj solve above "
              f"{median(one, 'build') + median(one, 'solve'):.4f} s. The baselines are not transcribed in three "
              f"phases: NOT MEASURED")
    else:
        print("not available (aerotraj.ocp.MultiPhaseProblem is not on this branch)")
    total = median(field, "build") + median(field, "solve")
    dymos_field = field_example.DYMOS_FIELD
    off = field[-1]["objective"] / dymos_field - 1
    solved = all(r["ok"] for r in field)
    print(f"\nBalanced field length (five phases, two branches; 20 intervals a phase): build "
          f"{median(field, 'build'):.4f} s, solve {median(field, 'solve'):.4f} s, total {total:.4f} s, "
          f"{field[-1]['iterations']} iterations, {field[-1]['objective']:.1f} m against dymos's {dymos_field:.0f} m "
          f"({off:+.2%}){'' if solved else ' (FAILED)'}. The baselines are not transcribed: NOT MEASURED")
    targets.append(("balanced field length within 1 % of dymos's 2197 m", f"{off:+.2%}",
                    "MET" if solved and abs(off) <= 0.01 else "NOT MET"))
    print("\nTargets")
    for what, figure, verdict in targets:
        print(f"  {what:<70} {figure:>8}  {verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
