"""Benchmark: tabulated data (:class:`aerotraj.tables.Table`).

Run ``python benchmarks/tables.py [--repeats N] [--points N] [--section NAME ...]``
(``--help`` for the options; progress on stderr). Every figure is a median over
repeats, measured interleaved with its baselines in this run, and printed as a ratio (no
absolute timing is asserted anywhere).

Sections (``SECTIONS``; each a function of the parsed options returning table rows):

``evaluation``
    The cost of one evaluation of a table's value, gradient and Hessian, for
    ``Table`` with each method against ``casadi.interpolant`` with ``"linear"`` and
    ``"bspline"``, over 1-D (20 breakpoints), 2-D (20 x 10) and 3-D (10 x 10 x 10)
    grids of random data. Each variant is written the same way: an ``SX`` expression of
    the arguments (the interpolants enter it as calls), its gradient or Hessian by
    CasADi's AD, one ``casadi.Function`` mapped over ``--points`` random points and
    called once with them; the figure is the time per point. Target: ``Table`` no slower
    than ``casadi.interpolant("linear")`` for the value and the gradient (ratio <= 1).
    The linear interpolant's Hessian is zero almost everywhere, so its Hessian figure is
    a floor, not a like-for-like cost.

``climb``
    Bryson's minimum time to climb end to end (``problems/min_time_climb.py``): build +
    solve with aerotraj on the mesh ``refine(tol=1e-6)`` reaches, against a hand-written
    ``casadi.Opti`` transcription of the same discretisation (Legendre degree 3, quadratic
    α, states scaled by hand) with the thrust a ``casadi.interpolant("bspline")`` (and,
    for the record, ``"linear"``: the kinked lookups of issue 15), and against dymos's
    own ``min_time_climb`` example (Radau, ``--dymos-segments``, OpenMDAO's SLSQP: the
    IPOPT route needs pyoptsparse, not on PyPI). Targets: >= 10x faster than dymos,
    >= 3x faster than the Opti version, at equal accuracy (the t_f column against the
    refined answer says how equal).

A further section is added by registering a function in ``SECTIONS``.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import math
import statistics
import sys
import tempfile
import time
import warnings
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ocp_suite import _lagrange, collocation_matrices  # noqa: E402
from trim_linearize import median_times, progress  # noqa: E402

from aerotraj.atmosphere import FT, LBF, standard_atmosphere  # noqa: E402
from aerotraj.models.interceptor import (CLIMB, ISP, MIN_TIME_DYMOS, S_REF, THRUST_ALTITUDES_FT,  # noqa: E402
                                         THRUST_LBF, THRUST_MACH, cd0, cla, interceptor_model, kappa)
from aerotraj.ocp import OptimalControlProblem  # noqa: E402
from aerotraj.tables import METHODS, Table  # noqa: E402

GRIDS = {"1-D": (20,), "2-D": (20, 10), "3-D": (10, 10, 10)}
BASELINES = ("linear", "bspline")
DERIVATIVES = ("value", "gradient", "Hessian")


def expression(variant: tuple[str, str], grid, values, x: ca.SX) -> ca.SX:
    """The table's value at the symbols ``x``: ``("interpolant", kind)`` or ``("Table", method)``."""
    source, kind = variant
    if source == "interpolant":
        # casadi.interpolant wants the values in Fortran order (first axis fastest)
        return ca.interpolant(kind, kind, [list(a) for a in grid], values.ravel(order="F"))(x)
    return Table("bench", grid, values, method=kind)(*ca.vertsplit(x))


VARIANTS = tuple(("interpolant", kind) for kind in BASELINES) + tuple(("Table", m) for m in METHODS)
REFERENCE = ("interpolant", "linear")


def evaluation_rows(options) -> list[tuple]:
    """Rows ``(grid, what, variant, ns per point, ratio to the linear interpolant, target)``."""
    rng = np.random.default_rng(0)
    rows = []
    for label, shape in GRIDS.items():
        grid = [np.sort(rng.uniform(0.0, 1.0, n)) for n in shape]
        for axis in grid:
            axis[0], axis[-1] = 0.0, 1.0
        values = rng.normal(size=shape)
        points = ca.DM(rng.uniform(0.0, 1.0, (len(shape), options.points)))
        x = ca.SX.sym("x", len(shape))
        for what in DERIVATIVES:
            progress(f"{label} {what}")
            calls = []
            for variant in VARIANTS:
                f = expression(variant, grid, values, x)
                out = {"value": f, "gradient": ca.gradient(f, x), "Hessian": ca.hessian(f, x)[0]}[what]
                mapped = ca.Function(f"{variant[1]}_{what}", [x], [out]).map(options.points)
                calls.append(lambda mapped=mapped, points=points: mapped(points))
            times = dict(zip(VARIANTS, median_times(calls, options.repeats)))
            for variant in VARIANTS:
                target = "<= 1" if variant[0] == "Table" and what != "Hessian" else ""
                rows.append((label, what, " ".join(variant), times[variant] / options.points * 1e9,
                             times[variant] / times[REFERENCE], target))
    return rows


def print_evaluation(rows) -> None:
    """The evaluation rows as one table."""
    print(f"{'grid':5} {'what':9} {'variant':22} {'ns/point':>10} {'/ linear':>9} {'target':>7}")
    for label, what, name, ns, ratio, target in rows:
        met = ("met" if ratio <= 1.0 else "missed") if target else ""
        print(f"{label:5} {what:9} {name:22} {ns:10.0f} {ratio:9.2f} {target:>7} {met}")


# --------------------------------------------------------------------------- the minimum-time climb, end to end
#: The climb's Ipopt settings for the hand-written Opti version (aerotraj: the same tolerance).
CLIMB_TOL = 1e-8


def climb_guess(T: float = 350.0):
    """dymos's guess: straight lines over 350 s to 20 km at 283 m/s, level, α = 0 (by time fraction)."""
    start = CLIMB["initial"]
    ends = {"r": (0.0, 111_319.54), "h": (start["h"], 20_000.0), "V": (start["V"], 283.159),
            "gamma": (0.0, 0.0), "m": (start["m"], 16_841.431), "alpha": (0.0, 0.0), "throttle": (1.0, 1.0)}
    return lambda f: {n: a + (b - a) * np.asarray(f, dtype=float) for n, (a, b) in ends.items()}


def climb_statement(mesh=None, intervals: int = 30) -> OptimalControlProblem:
    """The minimum-time climb as ``problems/min_time_climb.py`` states it."""
    model = interceptor_model()
    ocp = OptimalControlProblem(model, intervals=intervals, mesh=mesh, degree=3)
    t_f = ocp.variable("t_f", guess=350.0, lower=50.0, upper=400.0, unit="s")
    ocp.span(0.0, t_f)
    ocp.initial_state(CLIMB["initial"])
    ocp.bound("throttle", lower=1.0, upper=1.0)
    ocp.bound("alpha", lower=-CLIMB["alpha_max"], upper=CLIMB["alpha_max"])
    ocp.bound("h", lower=CLIMB["h_min"], upper=CLIMB["h_max"])
    ocp.bound("mach", lower=CLIMB["mach_min"], upper=CLIMB["mach_max"])
    for name, value in CLIMB["final"].items():
        ocp.final(name, equals=value)
    ocp.minimize(terminal=t_f)
    return ocp


def climb_aerotraj_guess() -> dict:
    line = climb_guess()
    return {"t_f": 350.0, **{n: (lambda t, n=n: line(np.asarray(t) / 350.0)[n]) for n in line(0.0)}}


def run_climb_aerotraj(mesh) -> dict:
    """Statement, build and solve on ``mesh`` from the straight-line guess."""
    tic = time.perf_counter()
    solver = climb_statement(mesh=mesh).build(tol=CLIMB_TOL)
    built = time.perf_counter()
    sol = solver.solve(guess=climb_aerotraj_guess())
    done = time.perf_counter()
    return {"build": built - tic, "solve": done - built, "iterations": sol.stats.get("iter_count", -1),
            "t_f": sol.variables["t_f"], "ok": sol.success}


def run_climb_refine() -> dict:
    """``refine(tol=1e-6)`` from 30 uniform intervals: every pass (build, solve, CVODES check)."""
    tic = time.perf_counter()
    sol = climb_statement().refine(tol=1e-6, guess=climb_aerotraj_guess())
    return {"total": time.perf_counter() - tic, "t_f": sol.variables["t_f"], "ok": sol.success,
            "mesh": sol.solver.problem.mesh, "defect": sol.refinement.max_error}


def run_climb_opti(mesh, interpolation: str = "bspline", max_iter: int = 1000) -> dict:
    """The climb written by hand in ``casadi.Opti`` on the same discretisation as aerotraj's
    (Legendre degree 3 on ``mesh``, quadratic α at the Gauss–Lobatto points of each
    interval), the thrust a ``casadi.interpolant`` (``"bspline"``: cubic B-splines, MX
    only; ``"linear"``: the kinked lookups of the issue), states scaled by hand."""
    tic = time.perf_counter()
    d, N = 3, len(mesh) - 1
    tau, C, D, _ = collocation_matrices(d)
    Lc = _lagrange(np.array([0.0, 0.5, 1.0]), tau)
    h_grid, mach_grid = THRUST_ALTITUDES_FT * FT, THRUST_MACH
    thrust = ca.interpolant("thrust", interpolation, [h_grid, mach_grid], (THRUST_LBF * LBF).ravel(order="F"))
    x, alpha = ca.MX.sym("x", 5), ca.MX.sym("alpha")
    r, h, V, gamma, m = ca.vertsplit(x)
    air = standard_atmosphere(h, smooth=True)
    mach = V / air.a
    qS = 0.5 * air.rho * V ** 2 * S_REF
    CLa = cla(mach)
    L, Dr = CLa * alpha * qS, (cd0(mach) + kappa(mach) * CLa * alpha ** 2) * qS
    T = thrust(ca.vertcat(h, mach))
    g = 9.80665
    f = ca.Function("f", [x, alpha], [ca.vertcat(V * ca.cos(gamma), V * ca.sin(gamma),
                                                 (T * ca.cos(alpha) - Dr) / m - g * ca.sin(gamma),
                                                 (T * ca.sin(alpha) + L) / (m * V) - g * ca.cos(gamma) / V,
                                                 -T / (g * ISP))])
    mach_of = ca.Function("mach", [x], [mach])
    scale = ca.DM([1e5, 1e4, 300.0, 1.0, 2e4])
    opti = ca.Opti()
    X = ca.repmat(scale, 1, N * (d + 1) + 1) * opti.variable(5, N * (d + 1) + 1)
    U = opti.variable(1, 3 * N)
    T_f = 100.0 * opti.variable()
    for i in range(N):
        dt = (mesh[i + 1] - mesh[i]) * T_f
        Xi = X[:, i * (d + 1):(i + 1) * (d + 1)]
        Upts = ca.mtimes(U[:, 3 * i:3 * i + 3], ca.DM(Lc.T))
        for k in range(1, d + 1):
            opti.subject_to((dt * f(Xi[:, k], Upts[:, k]) - ca.mtimes(Xi, ca.DM(C[:, k - 1]))) / scale == 0)
            opti.subject_to(opti.bounded(CLIMB["mach_min"], mach_of(Xi[:, k]), CLIMB["mach_max"]))
        opti.subject_to((X[:, (i + 1) * (d + 1)] - ca.mtimes(Xi, ca.DM(D))) / scale == 0)
    start = CLIMB["initial"]
    opti.subject_to(X[:, 0] == ca.DM([start[n] for n in ("r", "h", "V", "gamma", "m")]))
    opti.subject_to(X[1, -1] / 1e4 == CLIMB["final"]["h"] / 1e4)
    opti.subject_to(mach_of(X[:, -1]) == CLIMB["final"]["mach"])
    opti.subject_to(X[3, -1] == CLIMB["final"]["gamma"])
    opti.subject_to(opti.bounded(CLIMB["h_min"] / 1e4, X[1, :] / 1e4, CLIMB["h_max"] / 1e4))
    opti.subject_to(opti.bounded(-CLIMB["alpha_max"], U, CLIMB["alpha_max"]))
    opti.subject_to(opti.bounded(0.5, T_f / 100.0, 4.0))
    opti.minimize(T_f / 100.0)
    line = climb_guess()
    frac = np.concatenate([(mesh[i] + (mesh[i + 1] - mesh[i]) * tau) for i in range(N)] + [[1.0]])
    g_x = line(frac)
    opti.set_initial(X / ca.repmat(scale, 1, X.shape[1]),
                     np.array([g_x[n] for n in ("r", "h", "V", "gamma", "m")]) / np.array(scale).reshape(-1, 1))
    opti.set_initial(T_f / 100.0, 3.5)
    opti.set_initial(U, 0.0)
    opti.solver("ipopt", {"print_time": False},
                {"print_level": 0, "sb": "yes", "tol": CLIMB_TOL, "max_iter": max_iter})
    built = time.perf_counter()
    try:
        sol = opti.solve()
        ok, stats, value = True, sol.stats(), float(sol.value(T_f))
    except RuntimeError:
        ok, stats, value = False, opti.stats(), float(opti.debug.value(T_f))
    done = time.perf_counter()
    return {"build": built - tic, "solve": done - built, "iterations": int(stats.get("iter_count", -1)),
            "t_f": value, "ok": ok and bool(stats.get("success", False)), "status": stats.get("return_status", "")}


def run_climb_dymos(num_segments: int) -> dict:
    """dymos's own ``min_time_climb`` example (its ODE, its data, its settings: Radau order 3,
    ``num_segments`` segments, its scaling and guess), solved by OpenMDAO's SLSQP
    (``ScipyOptimizeDriver``; dymos's IPOPT route needs pyoptsparse, not on PyPI)."""
    import dymos as dm
    import openmdao.api as om
    from dymos.examples.min_time_climb.min_time_climb_ode import MinTimeClimbODE

    tic = time.perf_counter()
    with tempfile.TemporaryDirectory() as work, contextlib.chdir(work), warnings.catch_warnings(), \
            contextlib.redirect_stdout(io.StringIO()):
        warnings.simplefilter("ignore")
        p = om.Problem(model=om.Group(), reports=False)
        p.driver = om.ScipyOptimizeDriver(optimizer="SLSQP", tol=CLIMB_TOL, maxiter=1000, disp=False)
        p.driver.declare_coloring()
        phase = dm.Phase(ode_class=MinTimeClimbODE, transcription=dm.Radau(num_segments=num_segments, order=3))
        traj = dm.Trajectory()
        traj.add_phase("phase0", phase)
        p.model.add_subsystem("traj", traj)
        phase.set_time_options(fix_initial=True, duration_bounds=(50, 400), duration_ref=100.0)
        for name, rate, lo, hi, ref, units, targets in (
                ("r", "flight_dynamics.r_dot", 0, 1e6, 1e3, "m", None),
                ("h", "flight_dynamics.h_dot", 0, 20_000.0, 20_000, "m", ["h"]),
                ("v", "flight_dynamics.v_dot", 10.0, None, 1e2, "m/s", ["v"]),
                ("gam", "flight_dynamics.gam_dot", -1.5, 1.5, 1.0, "rad", ["gam"]),
                ("m", "prop.m_dot", 10.0, 1e5, 1e4, "kg", ["m"])):
            phase.add_state(name, fix_initial=True, lower=lo, upper=hi, ref=ref, defect_ref=ref, units=units,
                            rate_source=rate, **({"targets": targets} if targets else {}))
        phase.add_control("alpha", units="deg", lower=-8.0, upper=8.0, scaler=1.0, rate_continuity=True,
                          rate_continuity_scaler=100.0, rate2_continuity=False, targets=["alpha"])
        phase.add_parameter("S", val=S_REF, units="m**2", opt=False, targets=["S"])
        phase.add_parameter("Isp", val=ISP, units="s", opt=False, targets=["Isp"])
        phase.add_parameter("throttle", val=1.0, opt=False, targets=["throttle"])
        phase.add_boundary_constraint("h", loc="final", equals=20_000, scaler=1e-3)
        phase.add_boundary_constraint("aero.mach", loc="final", equals=1.0)
        phase.add_boundary_constraint("gam", loc="final", equals=0.0)
        phase.add_path_constraint(name="h", lower=100.0, upper=20_000, ref=20_000)
        phase.add_path_constraint(name="aero.mach", lower=0.1, upper=1.8)
        phase.add_objective("time", loc="final", ref=1.0)
        p.model.linear_solver = om.DirectSolver()
        p.setup(check=False)
        phase.set_time_val(initial=0.0, duration=350.0)
        for name, ends in (("r", [0.0, 111_319.54]), ("h", [100.0, 20_000.0]), ("v", [135.964, 283.159]),
                           ("gam", [0.0, 0.0]), ("m", [19_030.468, 16_841.431])):
            phase.set_state_val(name, ends)
        phase.set_control_val("alpha", [0.0, 0.0])
        built = time.perf_counter()
        result = p.run_driver()
        done = time.perf_counter()
        t_f = float(p.get_val("traj.phase0.timeseries.time")[-1, 0])
    return {"build": built - tic, "solve": done - built, "iterations": -1, "t_f": t_f,
            "ok": bool(getattr(result, "success", False))}


def climb_rows(options) -> list[tuple]:
    """Rows ``(method, build [s], solve [s], iterations, t_f [s], ok, note)``: the climb end to end.

    The mesh is the one ``refine(tol=1e-6)`` reaches from 30 intervals (found first, not
    timed with the rest); aerotraj and the Opti version then build and solve on it from
    the same straight-line guess, dymos its own example; ``--climb-repeats`` interleaved
    rounds, medians.
    """
    progress("climb: refine(tol=1e-6) finds the mesh")
    refined = run_climb_refine()
    mesh = refined["mesh"]
    runs = {"aerotraj": [], "Opti (bspline)": [], "dymos": []}
    have_dymos = importlib.util.find_spec("dymos") is not None and importlib.util.find_spec("openmdao") is not None
    for k in range(options.climb_repeats):
        progress(f"climb round {k + 1}/{options.climb_repeats}: aerotraj, Opti"
                 + (f", dymos ({options.dymos_segments} segments, SLSQP: minutes)" if have_dymos else ""))
        runs["aerotraj"].append(run_climb_aerotraj(mesh))
        runs["Opti (bspline)"].append(run_climb_opti(mesh))
        if have_dymos:
            runs["dymos"].append(run_climb_dymos(options.dymos_segments))
    progress("climb: Opti with linear casadi.interpolant tables")
    linear = run_climb_opti(mesh, "linear", max_iter=3000)
    rows = [("aerotraj refine(tol=1e-6)", math.nan, refined["total"], -1, refined["t_f"], refined["ok"],
             f"all passes (build, solve, CVODES check) from 30 intervals to {len(mesh) - 1}, largest local "
             f"defect {refined['defect']:.1e}")]
    for name, rs in runs.items():
        if not rs:
            rows.append((name, math.nan, math.nan, -1, math.nan, False,
                         "not installed (pip install 'aerotraj[bench]')"))
            continue
        note = (f"Radau order 3, {options.dymos_segments} segments (its test's setting)" if name == "dymos"
                else f"Legendre degree 3 on the refined mesh ({len(mesh) - 1} intervals)")
        rows.append((name, statistics.median(r["build"] for r in rs), statistics.median(r["solve"] for r in rs),
                     rs[-1]["iterations"], rs[-1]["t_f"], all(r["ok"] for r in rs), note))
    rows.append(("Opti (linear tables)", linear["build"], linear["solve"], linear["iterations"], linear["t_f"],
                 linear["ok"], linear["status"]))
    return rows


def print_climb(rows) -> None:
    """The climb rows, then the two targets as ratios with MET / NOT MET."""
    reference = rows[0][4]
    print(f"Bryson's minimum-time climb (dymos's metric data; dymos publishes {MIN_TIME_DYMOS:.1f} s)")
    print(f"{'method':26} {'build [s]':>9} {'solve [s]':>9} {'total [s]':>9} {'iter':>5} {'t_f [s]':>10} "
          f"{'vs refined':>10}  ok  note")
    total = {}
    for name, build, solve, iterations, t_f, ok, note in rows:
        total[name] = solve if math.isnan(build) else build + solve     # refine: all passes in one figure
        print(f"{name:26} {build:9.3f} {solve:9.3f} {total[name]:9.3f} {iterations if iterations >= 0 else '-':>5} "
              f"{t_f:10.4f} {t_f / reference - 1:+10.1e}  {'yes' if ok else 'no ':3} {note}")
    print("dymos runs a coarser discretisation than aerotraj's refined mesh (its answer differs more from the "
          "converged time): at equal accuracy its cost would be higher, so its ratio is a lower bound")
    for name, target in (("dymos", 10.0), ("Opti (bspline)", 3.0)):
        ratio = total[name] / total["aerotraj"]
        verdict = "NOT MEASURED" if math.isnan(ratio) else ("MET" if ratio >= target else "NOT MET")
        print(f"target: build + solve >= {target:g}x faster than {name}: {ratio:.1f}x {verdict}")


SECTIONS = {"evaluation": (evaluation_rows, print_evaluation), "climb": (climb_rows, print_climb)}


def main(argv=None) -> int:
    """Run the chosen sections and print their tables."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="timing rounds (median; default 15)")
    parser.add_argument("--points", type=int, default=2000, help="points per evaluation call (default 2000)")
    parser.add_argument("--climb-repeats", type=int, default=1,
                        help="rounds of the climb section (median; default 1: dymos takes minutes)")
    parser.add_argument("--dymos-segments", type=int, default=15, help="dymos's Radau segments (default 15)")
    parser.add_argument("--section", nargs="+", choices=tuple(SECTIONS), default=tuple(SECTIONS),
                        help="sections to run (default all)")
    options = parser.parse_args(argv)
    for name in options.section:
        rows_of, show = SECTIONS[name]
        print(f"\n== {name}")
        show(rows_of(options))
    return 0


if __name__ == "__main__":
    sys.exit(main())
