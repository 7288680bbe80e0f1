"""Benchmark of the main job: bow elevation for the Example 7.3.4 arrow at 100 yd.

One run measures, on this machine and in this process:

* aerotraj's direct-collocation NLP (range domain, 6 × 5 Legendre points): build,
  first solve from the vacuum guess, build + first solve, and the warm re-solve for a
  new target range (same NLP, new data);
* the full ``ProjectileLaunch.elevation`` call of the app (maximum range first to pick
  the arc, then the target) from a fresh object;
* aerotraj's CVODES shooting reference (Newton on θ0 with CVODES sensitivities);
* a scipy baseline: ``solve_ivp`` with a terminal event at x_f = R and ``brentq`` on
  θ0, with DOP853 (scipy's best at tight tolerances) and RK45 (its default), each at
  the loosest tolerance that meets the accuracy target;
* when ``aerosandbox`` is installed (it is optional, not a dependency): the same
  6-state problem as an AeroSandbox user writes it (``asb.Opti``, free final time,
  ``constrain_derivative`` with Simpson's rule, N = 100 points).

Times are medians of repeated runs; each method's elevation error is against the
CVODES shooting solution at rtol = atol = 1e-12 (whose own uncertainty, Adams vs BDF,
is printed). Ratios are against aerotraj's NLP build + first solve from the model (the
model is built once and shared by simulation, trim and linearization; its own time
is printed, and the totals with it).

Usage: ``python benchmarks/bow_elevation.py [--repeat N]``
"""

from __future__ import annotations

import argparse
import importlib.util
import math
import statistics
import time
import warnings

from aerotraj.models import ARROW_7_3_4
from aerotraj.ocp.launch import ProjectileLaunch
from aerotraj.ocp.shooting import ShootingSolver

R = 300.0                       # 100 yd [ft]
V0, G = ARROW_7_3_4.V0, ARROW_7_3_4.g
K = ARROW_7_3_4.constants
TARGET_DEG = 1e-7               # elevation accuracy every method must meet


def timed(fn, repeat):
    """Median wall time [s] of ``fn()`` over ``repeat`` calls, and its last result."""
    times, result = [], None
    for _ in range(repeat):
        tic = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - tic)
    return statistics.median(times), result


# --------------------------------------------------------------------------- aerotraj
def aerotraj_build():
    launch = ProjectileLaunch()
    return launch, launch.solver("target")


def aerotraj_first_solve(launch, solver):
    theta_g = launch.vacuum_elevation(R, V0, G, "low")
    return solver.solve({"R": R}, guess=launch.vacuum_guess(theta_g, V0))


def aerotraj_build_and_solve():
    return aerotraj_first_solve(*aerotraj_build())


# --------------------------------------------------------------------------- scipy
def scipy_elevation(rtol, method):
    """θ0 [rad] by solve_ivp (``method``, event x_f = R) and brentq on z_f(R; θ0) = 0."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq

    def rhs(t, y):                                                   # 7.3.35
        u, w, q, x, z, th = y
        s, c = math.sin(th), math.cos(th)
        return [-K["K0"] * u * u - K["K1"] * w * w - G * s - q * w, -K["K2"] * u * w + G * c + q * u,
                -K["K3"] * u * w - K["K4"] * q * u, u * c + w * s, -u * s + w * c, q]

    def at_range(t, y):
        return y[3] - R
    at_range.terminal, at_range.direction = True, 1

    def height_miss(theta0):
        sol = solve_ivp(rhs, (0.0, 10.0), [V0, 0.0, 0.0, 0.0, 0.0, theta0], method=method, rtol=rtol,
                        atol=rtol, events=at_range)
        return float(sol.y_events[0][0][4])

    return brentq(height_miss, 0.0, math.radians(20.0), xtol=1e-12, rtol=1e-14)


# --------------------------------------------------------------------------- AeroSandbox
def aerosandbox_elevation(N=100):
    """θ0 [rad] from the problem written with asb.Opti: free final time, Simpson, N points."""
    import aerosandbox as asb
    import aerosandbox.numpy as anp

    opti = asb.Opti()
    theta_g = 0.5 * math.asin(G * R / V0**2)
    T = opti.variable(init_guess=R / V0, lower_bound=0.1)
    theta0 = opti.variable(init_guess=theta_g)
    time_ = anp.linspace(0, T, N)
    u = opti.variable(init_guess=V0 * anp.ones(N))
    w = opti.variable(init_guess=anp.zeros(N))
    q = opti.variable(init_guess=anp.zeros(N))
    x = opti.variable(init_guess=anp.linspace(0, R, N))
    z = opti.variable(init_guess=anp.zeros(N))
    th = opti.variable(init_guess=theta_g * anp.ones(N))
    for var, rate in ((u, -K["K0"] * u**2 - K["K1"] * w**2 - G * anp.sin(th) - q * w),
                      (w, -K["K2"] * u * w + G * anp.cos(th) + q * u),
                      (q, -K["K3"] * u * w - K["K4"] * q * u),
                      (x, u * anp.cos(th) + w * anp.sin(th)),
                      (z, -u * anp.sin(th) + w * anp.cos(th)),
                      (th, q)):
        opti.constrain_derivative(derivative=rate, variable=var, with_respect_to=time_, method="simpson")
    opti.subject_to([u[0] == V0, w[0] == 0, q[0] == 0, x[0] == 0, z[0] == 0, th[0] == theta0,
                     x[-1] == R, z[-1] == 0])
    sol = opti.solve(verbose=False)
    return float(sol(theta0))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20, help="rounds of timings (default 20)")
    args = parser.parse_args(argv)
    n = args.repeat

    # reference: CVODES shooting, and its own uncertainty (Adams vs BDF)
    statement = ProjectileLaunch().statement("target")
    shooter = ShootingSolver(statement)
    reference = shooter.solve({"R": R}, guess={"theta0": 0.12}).parameters["theta0"]
    bdf = ShootingSolver(statement, method="bdf", rtol=1e-13, atol=1e-13).solve(
        {"R": R}, guess={"theta0": 0.12}).parameters["theta0"]

    def err_deg(theta):
        return abs(math.degrees(theta - reference))

    # untimed warm-up (plugins, caches) and the loosest scipy tolerance meeting the target
    aerotraj_build_and_solve()
    tolerance = {}
    for method in ("DOP853", "RK45"):                 # scipy's most efficient at tight tolerances; its default
        tolerance[method] = next(rtol for rtol in (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12)
                                 if err_deg(scipy_elevation(rtol, method)) <= TARGET_DEG)
    have_asb = importlib.util.find_spec("aerosandbox") is not None
    if have_asb:
        with warnings.catch_warnings():              # AeroSandbox's import notices are not ours
            warnings.simplefilter("ignore")
            aerosandbox_elevation()

    # the methods run in turn within each round, so a busy machine slows them alike
    times = {k: [] for k in ("model", "build", "first", "total", "with_model", "shoot", "DOP853", "RK45", "asb")}
    errors = {}
    for _ in range(n):
        tic = time.perf_counter()
        L = ProjectileLaunch()                       # the 7.3.35 model and its range-domain form (7.3.37)
        t1 = time.perf_counter()
        solver = L.solver("target")                  # problem statement and NLP
        t2 = time.perf_counter()
        first = aerotraj_first_solve(L, solver)
        t3 = time.perf_counter()
        assert first.success, first.message
        for key, value in (("model", t1 - tic), ("build", t2 - t1), ("first", t3 - t2), ("total", t3 - t1),
                           ("with_model", t3 - tic)):
            times[key].append(value)
        errors["first"] = err_deg(first.parameters["theta0"])
        t, shot = timed(lambda: shooter.solve({"R": R}, guess={"theta0": 0.12}), 1)
        times["shoot"].append(t)
        errors["shoot"] = err_deg(shot.parameters["theta0"])
        for method in ("DOP853", "RK45"):
            t, theta = timed(lambda: scipy_elevation(tolerance[method], method), 1)
            times[method].append(t)
            errors[method] = err_deg(theta)
        if have_asb:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                t, theta = timed(aerosandbox_elevation, 1)
            times["asb"].append(t)
            errors["asb"] = err_deg(theta)
    med = {k: statistics.median(v) for k, v in times.items() if v}

    # warm re-solves for alternating new ranges on one NLP, and the app's whole call
    aerotraj_first_solve(L, solver)
    ranges = iter([R + 30.0 * ((k % 2) * 2 - 1) for k in range(10 * n)])
    med["warm"], _ = timed(lambda: solver.solve({"R": next(ranges)}), 5 * n)
    errors["warm"] = err_deg(solver.solve({"R": R}).parameters["theta0"])
    med["app"], app = timed(lambda: ProjectileLaunch().elevation(R), max(3, n // 4))
    errors["app"] = err_deg(app.elevation)
    med["shoot_build"], _ = timed(lambda: ShootingSolver(statement), max(3, n // 4))

    rows = [("aerotraj model (7.3.35, range domain)", "model", None),
            ("aerotraj NLP build (statement + transcription)", "build", None),
            ("aerotraj first solve (vacuum guess)", "first", "first"),
            ("aerotraj NLP build + first solve", "total", "first"),
            ("aerotraj model + NLP build + first solve", "with_model", "first"),
            ("aerotraj warm re-solve, new range", "warm", "warm"),
            ("aerotraj elevation() incl. max range and envelope", "app", "app"),
            ("CVODES shooting (build)", "shoot_build", None),
            ("CVODES shooting (solve)", "shoot", "shoot")]
    rows += [(f"scipy solve_ivp {m} rtol {tolerance[m]:.0e} + brentq", m, m) for m in ("DOP853", "RK45")]
    if have_asb:
        rows.append(("AeroSandbox Opti, Simpson, N=100 (build + solve)", "asb", "asb"))

    print(f"bow elevation, Example 7.3.4 arrow, target at 100 yd: θ0 = {math.degrees(reference):.10f}° "
          f"(CVODES shooting; Adams vs BDF {err_deg(bdf):.1e}°)")
    print(f"aerotraj NLP: {solver.n_variables} variables, {solver.n_constraints} constraints; "
          f"first solve {first.iterations} Ipopt iterations; medians of {n} interleaved rounds")
    print(f"{'method':52s} {'time [ms]':>10s} {'error [deg]':>12s} {'/ aerotraj NLP build+solve':>27s}")
    for name, key, err in rows:
        err_s = "" if err is None else f"{errors[err]:.1e}"
        print(f"{name:52s} {med[key] * 1e3:10.3f} {err_s:>12s} {med[key] / med['total']:27.2f}")
    print()
    total = med["total"]
    print(f"targets: NLP build + first solve {total * 1e3:.1f} ms ({med['with_model'] * 1e3:.1f} ms with the "
          f"model; <= 25 ms) at error {errors['first']:.1e}° (<= {TARGET_DEG:g}°); warm re-solve "
          f"{med['warm'] * 1e3:.2f} ms (<= 5 ms); scipy / aerotraj = {med['DOP853'] / total:.1f} (DOP853), "
          f"{med['RK45'] / total:.1f} (RK45) (>= 10)"
          + (f"; AeroSandbox / aerotraj = {med['asb'] / total:.1f} ({med['asb'] / med['with_model']:.1f} with "
             f"the model; >= 2)" if have_asb else
             "; AeroSandbox not installed (pip install aerosandbox to compare)"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
