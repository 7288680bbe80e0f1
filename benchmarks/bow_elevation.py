"""Benchmark of the main job: bow elevation for the Example 7.3.4 arrow at 100 yd.

One run measures, on this machine and in this process:

* aerotraj's direct-collocation NLP (range domain, 6 × 5 Legendre points): build,
  first solve from the vacuum guess (Ipopt), build + first solve, and the warm re-solve
  for a new target range (same NLP, new data, alternately 90 and 110 yd) with Ipopt and
  with Newton on the same collocation equations (``solver="newton"``), and the app's
  ``ProjectileLaunch.resolve`` (its default ``solver="auto"``: Newton, Ipopt if it fails);
* the full ``ProjectileLaunch.elevation`` call from a fresh object (its NLP built, the
  low arc solved directly and checked; issue 11 dropped the maximum range and the
  envelope from this path, see ``benchmarks/aim3d.py``);
* aerotraj's CVODES shooting (Newton on θ0, sensitivities integrated with the flight) at
  the reference tolerance and at the loosest tolerance that meets the accuracy target;
* the scipy baseline of issue #4: ``solve_ivp`` with a terminal event at x_f = R and
  ``brentq`` on θ0, with DOP853 (scipy's best at tight tolerances) and RK45 (its
  default), each at the loosest tolerance that meets the accuracy target; and, for a
  like-for-like warm re-solve, the secant method started from the previous range's θ0;
* when ``aerosandbox`` is installed (it is optional, not a dependency): the same
  6-state problem as an AeroSandbox user writes it (``asb.Opti``, free final time,
  ``constrain_derivative`` with Simpson's rule, N = 100 points).

Times are medians of repeated runs of the whole call (Python included), the methods
interleaved round by round so machine load affects them alike. Each method's elevation
error is against CVODES shooting at rtol = atol = 1e-12 for its own target range (the
reference's own uncertainty, Adams vs BDF, is printed). The last column is the speed-up
over the scipy baseline (DOP853 + brentq), the measure of the ">= 10x" target.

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
from aerotraj.launch import ProjectileLaunch
from aerotraj.ocp.shooting import ShootingSolver

R = 300.0                       # 100 yd [ft]
WARM = (270.0, 330.0)           # the warm re-solves alternate between 90 and 110 yd [ft]
V0, G = ARROW_7_3_4.V0, ARROW_7_3_4.g
K = ARROW_7_3_4.constants
TARGET_DEG = 1e-7               # elevation accuracy every method must meet
TOLERANCES = (1e-6, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12)


# --------------------------------------------------------------------------- aerotraj
def aerotraj_first_solve(launch, solver):
    theta_g = launch.vacuum_elevation(R, V0, G, "low")
    return solver.solve({"R": R}, guess=launch.vacuum_guess(theta_g, V0))


# --------------------------------------------------------------------------- scipy
def scipy_elevation(rtol, method, target=R, start=None):
    """θ0 [rad] by solve_ivp (``method``, event x_f = target) and a scalar root finder on z_f(target; θ0) = 0.

    ``start=None``: brentq on [0°, 20°] (the baseline of issue #4); otherwise the secant
    method from ``start`` (a warm re-solve from the previous answer).
    """
    from scipy.integrate import solve_ivp
    from scipy.optimize import brentq, newton

    def rhs(t, y):                                                   # 7.3.35
        u, w, q, x, z, th = y
        s, c = math.sin(th), math.cos(th)
        return [-K["K0"] * u * u - K["K1"] * w * w - G * s - q * w, -K["K2"] * u * w + G * c + q * u,
                -K["K3"] * u * w - K["K4"] * q * u, u * c + w * s, -u * s + w * c, q]

    def at_range(t, y):
        return y[3] - target
    at_range.terminal, at_range.direction = True, 1

    def height_miss(theta0):
        sol = solve_ivp(rhs, (0.0, 10.0), [V0, 0.0, 0.0, 0.0, 0.0, theta0], method=method, rtol=rtol,
                        atol=rtol, events=at_range)
        return float(sol.y_events[0][0][4])

    if start is None:
        return brentq(height_miss, 0.0, math.radians(20.0), xtol=1e-12, rtol=1e-14)
    return newton(height_miss, start, x1=start * (1 + 1e-3), tol=1e-12, rtol=1e-14, maxiter=50)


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


def stopwatch(fn):
    """Wall time [s] of ``fn()`` and its result."""
    tic = time.perf_counter()
    result = fn()
    return time.perf_counter() - tic, result


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=20, help="rounds of timings (default 20)")
    args = parser.parse_args(argv)
    n = args.repeat

    # references: CVODES shooting at 1e-12 for every target range, and its own uncertainty (Adams vs BDF)
    statement = ProjectileLaunch().statement("target")
    shooter = ShootingSolver(statement)
    reference = {r: shooter.solve({"R": r}, guess={"theta0": 0.12}).variables["theta0"] for r in (R, *WARM)}
    bdf = ShootingSolver(statement, method="bdf", rtol=1e-13, atol=1e-13).solve(
        {"R": R}, guess={"theta0": 0.12}).variables["theta0"]

    def err_deg(theta, target=R):
        return abs(math.degrees(theta - reference[target]))

    # untimed warm-up (plugins, caches) and the loosest tolerances meeting the accuracy target
    L0 = ProjectileLaunch()
    aerotraj_first_solve(L0, L0.solver("target"))
    tolerance = {}
    for method in ("DOP853", "RK45"):                 # scipy's most efficient at tight tolerances; its default
        tolerance[method] = next(rtol for rtol in TOLERANCES
                                 if err_deg(scipy_elevation(rtol, method)) <= TARGET_DEG)
    shooters = {rtol: ShootingSolver(statement, rtol=rtol, atol=rtol) for rtol in TOLERANCES}
    tolerance["shoot"] = next(rtol for rtol in TOLERANCES if err_deg(
        shooters[rtol].solve({"R": R}, guess={"theta0": 0.12}).variables["theta0"]) <= TARGET_DEG)
    fair_shooter = shooters[tolerance["shoot"]]
    have_asb = importlib.util.find_spec("aerosandbox") is not None
    if have_asb:
        with warnings.catch_warnings():              # AeroSandbox's import notices are not ours
            warnings.simplefilter("ignore")
            aerosandbox_elevation()
    app = ProjectileLaunch()                         # the app's object for resolve(): elevation() once
    app_first = app.elevation(R)                     # resolve() starts from it, passed explicitly
    assert app_first.success

    keys = ("model", "build", "first", "total", "with_model", "warm_ipopt", "warm_newton", "resolve", "app",
            "shoot", "shoot_fair", "DOP853", "RK45", "scipy_warm", "asb")
    times = {k: [] for k in keys}
    errors = {k: 0.0 for k in keys}
    iterations = {}

    def record(key, seconds, theta=None, target=R):
        times[key].append(seconds)
        if theta is not None:
            errors[key] = max(errors[key], err_deg(theta, target))

    for k in range(n):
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
            record(key, value, first.variables["theta0"] if key in ("first", "total", "with_model") else None)
        iterations["first"] = first.iterations
        # warm re-solves for new ranges on this NLP: each starts from the previous answer at the other range,
        # methods in the order I N N I I N N I so both meet both ranges (the first Newton call of a fresh NLP
        # also builds the Newton solver: untimed)
        solver.solve({"R": WARM[0]}, solver="newton")
        for j in range(8):
            target = WARM[(j + 1) % 2]
            key = "warm_ipopt" if j % 4 in (0, 3) else "warm_newton"
            t, sol = stopwatch(lambda: solver.solve({"R": target}, solver=key[5:]))
            assert sol.success and sol.method == key[5:], sol.message
            record(key, t, sol.variables["theta0"], target)
            iterations[key] = sol.iterations
        t, res = stopwatch(lambda: app.resolve(WARM[k % 2], start=app_first))
        assert res.success and res.solution.method == "newton", res.message
        record("resolve", t, res.elevation, WARM[k % 2])
        t, shot = stopwatch(lambda: shooter.solve({"R": R}, guess={"theta0": 0.12}))
        record("shoot", t, shot.variables["theta0"])
        iterations["shoot"] = shot.flights
        t, shot = stopwatch(lambda: fair_shooter.solve({"R": R}, guess={"theta0": 0.12}))
        record("shoot_fair", t, shot.variables["theta0"])
        iterations["shoot_fair"] = shot.flights
        for method in ("DOP853", "RK45"):
            t, theta = stopwatch(lambda: scipy_elevation(tolerance[method], method))
            record(method, t, theta)
        target = WARM[k % 2]
        t, theta = stopwatch(lambda: scipy_elevation(tolerance["DOP853"], "DOP853", target,
                                                     start=reference[WARM[(k + 1) % 2]]))
        record("scipy_warm", t, theta, target)
        if have_asb:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                t, theta = stopwatch(aerosandbox_elevation)
            record("asb", t, theta)
        if k % 4 == 0:                               # the app's whole call from a fresh object: 4 times rarer
            t, res = stopwatch(lambda: ProjectileLaunch().elevation(R))
            record("app", t, res.elevation)
    med = {k: statistics.median(v) for k, v in times.items() if v}
    med["shoot_build"] = statistics.median(stopwatch(lambda: ShootingSolver(statement))[0] for _ in range(5))

    rows = [("aerotraj model (7.3.35, range domain)", "model", None),
            ("aerotraj NLP build (statement + transcription)", "build", None),
            (f"aerotraj first solve, Ipopt ({iterations['first']} it., vacuum guess)", "first", "first"),
            ("aerotraj NLP build + first solve", "total", "total"),
            ("aerotraj model + NLP build + first solve", "with_model", "with_model"),
            (f"aerotraj warm re-solve, Ipopt ({iterations['warm_ipopt']} it.)", "warm_ipopt", "warm_ipopt"),
            (f"aerotraj warm re-solve, Newton ({iterations['warm_newton']} it.)", "warm_newton", "warm_newton"),
            ("aerotraj ProjectileLaunch.resolve() (auto: Newton)", "resolve", "resolve"),
            ("aerotraj elevation() from a fresh object (builds its NLP)", "app", "app"),
            ("CVODES shooting (build)", "shoot_build", None),
            (f"CVODES shooting rtol 1e-12 ({iterations['shoot']} flights)", "shoot", "shoot"),
            (f"CVODES shooting rtol {tolerance['shoot']:.0e} ({iterations['shoot_fair']} flights)", "shoot_fair",
             "shoot_fair")]
    rows += [(f"scipy solve_ivp {m} rtol {tolerance[m]:.0e} + brentq", m, m) for m in ("DOP853", "RK45")]
    rows.append((f"scipy DOP853 rtol {tolerance['DOP853']:.0e} + secant from last θ0", "scipy_warm", "scipy_warm"))
    if have_asb:
        rows.append(("AeroSandbox Opti, Simpson, N=100 (build + solve)", "asb", "asb"))

    base = med["DOP853"]
    print(f"bow elevation, Example 7.3.4 arrow, target at 100 yd: θ0 = {math.degrees(reference[R]):.10f}° "
          f"(CVODES shooting; Adams vs BDF {err_deg(bdf):.1e}°)")
    print(f"aerotraj NLP: {solver.n_variables} variables, {solver.n_constraints} constraints; warm re-solves "
          f"alternate {WARM[0] / 3:g} and {WARM[1] / 3:g} yd; medians of {n} interleaved rounds")
    print(f"{'method':58s} {'time [ms]':>10s} {'error [deg]':>12s} {'scipy DOP853 / this':>20s}")
    for name, key, err in rows:
        err_s = "" if err is None else f"{errors[err]:.1e}"
        print(f"{name:58s} {med[key] * 1e3:10.3f} {err_s:>12s} {base / med[key]:20.2f}")
    print()

    def verdict(ok):
        return "MET" if ok else "MISSED"

    total, warm_i, warm_n, res = med["total"], med["warm_ipopt"], med["warm_newton"], med["resolve"]
    print("targets of issue #4:")
    print(f"  NLP build + first solve <= 25 ms at error <= {TARGET_DEG:g}°: {total * 1e3:.1f} ms "
          f"({med['with_model'] * 1e3:.1f} ms with the model) at {errors['total']:.1e}°: "
          f"{verdict(total <= 0.025 and errors['total'] <= TARGET_DEG)}")
    print(f"  warm re-solve for a new target <= 5 ms: Ipopt {warm_i * 1e3:.2f} ms {verdict(warm_i <= 0.005)}, "
          f"Newton {warm_n * 1e3:.2f} ms {verdict(warm_n <= 0.005)}, resolve() {res * 1e3:.2f} ms "
          f"{verdict(res <= 0.005)}")
    print(f"  >= 10x faster than the scipy baseline (DOP853 + brentq, {base * 1e3:.2f} ms): warm re-solve with "
          f"Newton {base / warm_n:.1f}x {verdict(base / warm_n >= 10)}, resolve() {base / res:.1f}x "
          f"{verdict(base / res >= 10)}, warm re-solve with Ipopt {base / warm_i:.1f}x "
          f"{verdict(base / warm_i >= 10)}, NLP build + first solve {base / total:.1f}x "
          f"{verdict(base / total >= 10)}")
    print(f"  like for like, warm against warm: scipy secant from the last θ0 {med['scipy_warm'] * 1e3:.2f} ms, "
          f"{med['scipy_warm'] / warm_n:.1f}x Newton's and {med['scipy_warm'] / warm_i:.1f}x Ipopt's warm re-solve")
    if have_asb:
        print(f"  AeroSandbox / aerotraj NLP build + first solve >= 2: {med['asb'] / total:.1f} "
              f"({med['asb'] / med['with_model']:.1f} with the model): {verdict(med['asb'] / total >= 2)}")
    else:
        print("  AeroSandbox not installed (pip install aerosandbox to compare)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
