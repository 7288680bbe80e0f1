"""Benchmark: the Example 7.3.4 arrow with aerotraj (CVODES) against scipy's solve_ivp.

(a) One flight to 100 yd (300 ft): aerotraj ``simulate`` in range (7.3.37, the run ends at
    300 ft) and in time with ``Stop("x_f", 300)``, the bare compiled flow
    (``flow_function``, final state only: the cost of CVODES itself), and scipy's DOP853
    and LSODA on 7.3.35 written by hand, stopped by an event, all at rtol = atol = 1e-10;
    and aerotraj again at the loosest tolerance of the ladder 1e-10, 5e-11, 2e-11, 1e-11,
    5e-12, 2e-12, 1e-12 whose error is not above that of the most accurate scipy run
    (the equal-accuracy pairing the target is judged on; CVODES needs a tighter
    tolerance than DOP853 for the same error).
(c) One steep flight in time to the ground (θ0 = 85°, ``Stop("h", 0, -1)``) with a span of
    100 s, ten times the flight: aerotraj integrates chunk by chunk up to the landing
    (past it, the model blows up), scipy DOP853 stops at its terminal event.
(b) 10,000 flights with dispersed V0 and θ0: aerotraj ``simulate_batch`` (lockstep CVODES
    in range) and ``flow_function(...).map(n, "thread", 2)`` (each flight with its own
    error control) against a scipy loop (timed on a subset and scaled, as printed).

Errors are against a tight reference: DOP853 at rtol = atol = 1e-13 on the range form
7.3.38 written by hand (for (c): in time, to its ground event). The error of a flight is
the largest of the relative errors of its six states at 300 ft (u, w, q, t, z_f, θ; for
(c) u, w, q, x_f, θ and t at landing). Timings are medians of interleaved rounds;
ratios are scipy time / aerotraj time, all measured in this run, and the targets are
judged on these numbers at the end.

    .venv/bin/python benchmarks/simulate_arrow.py [--flights 10000] [--subset 200] [--repeat 100]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from scipy.integrate import solve_ivp

from aerotraj.models import ARROW_7_3_4
from aerotraj.simulate import Stop, flow_function, simulate, simulate_batch

G = ARROW_7_3_4.g
K0, K1, K2, K3, K4 = (ARROW_7_3_4.constants[k] for k in ("K0", "K1", "K2", "K3", "K4"))
RANGE = 300.0
STATES = ("u", "w", "q", "t", "z_f", "theta")


def rhs_time(t, y):
    """7.3.35 by hand."""
    u, w, q, _, _, th = y
    s, c = math.sin(th), math.cos(th)
    return [-K0 * u * u - K1 * w * w - G * s - q * w, -K2 * u * w + G * c + q * u,
            -K3 * u * w - K4 * q * u, u * c + w * s, -u * s + w * c, q]


def rhs_range(x, y):
    """7.3.38–7.3.39 by hand: states (u, w, q, t, z_f, θ) against x_f."""
    u, w, q, _, z, th = y
    d = rhs_time(0.0, [u, w, q, x, z, th])
    r = d[3]
    return [d[0] / r, d[1] / r, d[2] / r, 1.0 / r, d[4] / r, d[5] / r]


def at_range(t, y):
    return y[3] - RANGE


at_range.terminal, at_range.direction = True, 1


def scipy_flight(V0, th0, method, tol):
    """(u, w, q, t, z_f, θ) at 300 ft: solve_ivp in time, stopped by an event."""
    sol = solve_ivp(rhs_time, (0.0, 5.0), [V0, 0.0, 0.0, 0.0, 0.0, th0], method=method, rtol=tol, atol=tol,
                    events=at_range)
    y = sol.y_events[0][0]
    return np.array([y[0], y[1], y[2], sol.t_events[0][0], y[4], y[5]])


def reference(V0, th0):
    sol = solve_ivp(rhs_range, (0.0, RANGE), [V0, 0.0, 0.0, 0.0, 0.0, th0], method="DOP853",
                    rtol=1e-13, atol=1e-13)
    return sol.y[:, -1]


def error(x, ref):
    return float(np.max(np.abs(np.asarray(x) - ref) / np.abs(ref)))


def median_time(fn, repeat):
    return median_times({"": fn}, repeat)[""]


def median_times(fns, rounds, block=None):
    """Median wall time per call of each function, timed in interleaved rounds so that a
    change of machine load affects all of them alike; in each round a function runs
    ``block[name]`` times in a row (default 1) and the mean of that block is one sample."""
    block = block or {}
    for fn in fns.values():
        fn()
    times = {k: [] for k in fns}
    for _ in range(rounds):
        for k, fn in fns.items():
            reps = block.get(k, 1)
            t0 = time.perf_counter()
            for _ in range(reps):
                fn()
            times[k].append((time.perf_counter() - t0) / reps)
    return {k: float(np.median(v)) for k, v in times.items()}


def x0_range_states(case):
    """The launch state of 7.3.36 for the range-domain model (t in the place of x_f)."""
    state = case.initial_state()
    state.pop("x_f")
    return {**state, "t": 0.0}


LADDER = (1e-10, 5e-11, 2e-11, 1e-11, 5e-12, 2e-12, 1e-12)


def single_flight(repeat):
    """(a): one flight to 300 ft; returns the rows ``{label: (time, error)}`` and the pairing."""
    case = ARROW_7_3_4
    V0, th0 = case.V0, case.theta0
    ref = reference(V0, th0)
    timed = case.model()
    ranged = timed.with_independent("x_f")
    x0_range = {**case.initial_state(), "t": 0.0}

    def in_range(tol):
        return lambda: simulate(ranged, x0_range, span=RANGE, grid=2, rtol=tol, atol=tol)

    def in_time(tol):
        return lambda: simulate(timed, case.initial_state(), span=5.0, grid=2, stop=Stop("x_f", RANGE, +1),
                                rtol=tol, atol=tol)

    x0_vec = ranged.state_vector(x0_range_states(case))
    p_vec = ranged.parameter_vector()

    def bare(tol):
        flow = flow_function(ranged, rtol=tol, atol=tol)
        return lambda: flow(x0_vec, [], p_vec, 0.0, RANGE)

    def err_of(label, fn):
        out = fn()
        if label.startswith("scipy"):
            return error(out, ref)
        if "flow_function" in label:
            return error(np.asarray(out).ravel(), ref)
        return error([out.final[n] for n in STATES], ref)

    scipy = {f"scipy {m}, event": (lambda m=m: scipy_flight(V0, th0, m, 1e-10)) for m in ("DOP853", "LSODA")}
    scipy_err = {k: err_of(k, fn) for k, fn in scipy.items()}
    target_err = min(scipy_err.values())
    ladder = [(tol, err_of("range", in_range(tol))) for tol in LADDER]
    matched = next((tol for tol, err in ladder if err <= target_err), LADDER[-1])
    fns = {"simulate, range domain (7.3.37)": in_range(1e-10),
           "simulate, time + Stop(x_f = 300)": in_time(1e-10),
           "flow_function, final state only": bare(1e-10),
           f"simulate, range domain, rtol {matched:g}": in_range(matched),
           f"simulate, time + Stop, rtol {matched:g}": in_time(matched),
           f"flow_function, rtol {matched:g}": bare(matched),
           **scipy}
    times = median_times(fns, repeat, block={k: 10 for k in fns if not k.startswith("scipy")})
    rows = {label: (times[label], scipy_err[label] if label in scipy_err else err_of(label, fn))
            for label, fn in fns.items()}
    best = min(scipy, key=lambda k: times[k])
    print(f"(a) one Example 7.3.4 flight to 100 yd, rtol = atol = 1e-10 unless stated "
          f"(medians of {repeat} interleaved rounds: 10 aerotraj runs, 1 scipy run each)")
    print("    error of simulate in range against its tolerance: " +
          ", ".join(f"{tol:g}: {err:.1e}" for tol, err in ladder))
    print(f"    the loosest with an error not above the most accurate scipy run's ({target_err:.1e}): "
          f"rtol = atol = {matched:g}")
    print(f"    {'method':42s} {'time [ms]':>10s} {'error':>10s} {'speed-up vs ' + best:>30s}")
    for label, (t, err) in rows.items():
        print(f"    {label:42s} {t * 1e3:10.3f} {err:10.1e} {times[best] / t:29.1f}x")
    return rows, best, matched


def steep_flight(repeat, theta_deg=85.0, span=100.0):
    """(c): a steep flight in time to the ground over a span ten times the flight."""
    case = ARROW_7_3_4
    th0 = math.radians(theta_deg)
    timed = case.model()
    x0 = {**case.initial_state(), "theta": th0}
    y0 = [case.V0, 0.0, 0.0, 0.0, 0.0, th0]

    def ground(t, y):
        return -y[4]

    ground.terminal, ground.direction = True, -1

    def scipy_landing(tol):
        sol = solve_ivp(rhs_time, (0.0, span), y0, method="DOP853", rtol=tol, atol=tol, events=ground)
        y = sol.y_events[0][0]
        return np.array([y[0], y[1], y[2], y[3], y[5], sol.t_events[0][0]])

    ref = scipy_landing(1e-13)

    def ours():
        return simulate(timed, x0, span=span, grid=2, stop=Stop("h", 0.0, -1), rtol=1e-10, atol=1e-10)

    fns = {"simulate, time + Stop(h = 0)": ours, "scipy DOP853, ground event": lambda: scipy_landing(1e-10)}
    times = median_times(fns, max(5, repeat // 5), block={"simulate, time + Stop(h = 0)": 5})
    traj = ours()
    errs = {"simulate, time + Stop(h = 0)": error([traj.final[n] for n in ("u", "w", "q", "x_f", "theta", "t")], ref),
            "scipy DOP853, ground event": error(scipy_landing(1e-10), ref)}
    stats = traj.meta["stats"]
    print(f"\n(c) one steep flight (θ0 = {theta_deg:g}°) in time to the ground, span {span:g} s "
          f"(landing at t = {ref[-1]:.3f} s), rtol = atol = 1e-10")
    print(f"    {'method':42s} {'time [ms]':>10s} {'error':>10s} {'speed-up':>10s}")
    for label, t in times.items():
        print(f"    {label:42s} {t * 1e3:10.3f} {errs[label]:10.1e} {times['scipy DOP853, ground event'] / t:9.1f}x")
    print(f"    simulate: {stats['integrator_calls']} CVODES calls ({stats['failed_calls']} failed), "
          f"{stats['steps']} steps, ended by "
          f"{traj.meta['stop']['name'] if traj.meta['stop'] else 'the end of the span'} at t = {traj.final['t']:.6f} s")
    return times, errs, traj


def dispersed(n, seed=7):
    rng = np.random.default_rng(seed)
    return rng.normal(210.0, 5.0, n), np.radians(rng.normal(5.0, 0.5, n))


def batch(n, subset, repeat):
    V0, th0 = dispersed(n)
    ranged = ARROW_7_3_4.model().with_independent("x_f")
    x0 = {"u": V0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": th0}
    check = np.linspace(0, n - 1, min(100, n)).astype(int)
    refs = np.array([reference(V0[k], th0[k]) for k in check])

    t0 = time.perf_counter()
    simulate_batch(ranged, x0, span=RANGE)                       # builds and caches the integrator
    build = time.perf_counter() - t0
    tight = dict(span=RANGE, rtol=1e-12, atol=1e-12)
    simulate_batch(ranged, x0, **tight)
    picks = np.linspace(0, n - 1, subset).astype(int)
    chunks = np.array_split(picks, repeat)

    def scipy_loop(method):
        chunk = iter(chunks * 2)                                     # a different chunk each round
        return lambda: [scipy_flight(V0[k], th0[k], method, 1e-10) for k in next(chunk)]

    times = median_times({"lock": lambda: simulate_batch(ranged, x0, span=RANGE),
                          "tight": lambda: simulate_batch(ranged, x0, **tight),
                          "DOP853": scipy_loop("DOP853"), "LSODA": scipy_loop("LSODA")}, repeat)
    t_lock, t_tight = times["lock"], times["tight"]
    lock = simulate_batch(ranged, x0, span=RANGE)
    err_lock = max(error([lock[s][k] for s in STATES], r) for k, r in zip(check, refs))
    lock = simulate_batch(ranged, x0, **tight)
    err_tight = max(error([lock[s][k] for s in STATES], r) for k, r in zip(check, refs))

    flow = flow_function(ranged).map(n, "thread", 2)
    X0 = np.vstack([V0, 0 * V0, 0 * V0, 0 * V0, 0 * V0, th0])
    P = np.tile(ranged.parameter_vector()[:, None], (1, n))
    t_map = median_time(lambda: flow(X0, np.zeros((0, n)), P, 0.0, RANGE), 1)
    XF = np.asarray(flow(X0, np.zeros((0, n)), P, 0.0, RANGE))
    err_map = max(error(XF[:, k], r) for k, r in zip(check, refs))

    results = {}
    for method in ("DOP853", "LSODA"):
        per = times[method] / np.mean([c.size for c in chunks])
        err = max(error(scipy_flight(V0[k], th0[k], method, 1e-10), r) for k, r in zip(check[:20], refs[:20]))
        results[method] = (per * n, err)
    best_name = min(results, key=lambda m: results[m][0])
    best_t = results[best_name][0]

    def stacked():                                                # not in the brief's comparison
        y0 = np.vstack([V0, 0 * V0, 0 * V0, 0 * V0, 0 * V0, th0]).ravel()

        def f(x, y):
            u, w, q, _, z, th = y.reshape(6, n)
            s, c = np.sin(th), np.cos(th)
            r = u * c + w * s
            return np.concatenate([(-K0 * u * u - K1 * w * w - G * s - q * w) / r,
                                   (-K2 * u * w + G * c + q * u) / r, (-K3 * u * w - K4 * q * u) / r,
                                   1.0 / r, (-u * s + w * c) / r, q / r])
        return solve_ivp(f, (0.0, RANGE), y0, method="DOP853", rtol=1e-10, atol=1e-10).y[:, -1].reshape(6, n)

    t_stack = median_time(stacked, 1)
    err_stack = max(error(stacked()[:, k], r) for k, r in zip(check, refs))

    print(f"\n(b) {n} flights, V0 ~ N(210, 5) ft/s, θ0 ~ N(5°, 0.5°), to 300 ft, rtol = atol = 1e-10")
    print(f"    errors: largest over {check.size} flights checked against the reference")
    print(f"    {'method':52s} {'time [s]':>9s} {'error':>9s} {'speed-up':>9s}")
    lines = [("aerotraj simulate_batch (lockstep, range domain)", t_lock, err_lock),
             ("aerotraj simulate_batch, rtol 1e-12", t_tight, err_tight),
             ("aerotraj flow_function().map(n, 'thread', 2)", t_map, err_map)]
    for method, (t, err) in results.items():
        lines.append((f"scipy {method} loop ({subset} flights timed, scaled x{n / subset:.0f})", t, err))
    for label, t, err in lines:
        print(f"    {label:52s} {t:9.3f} {err:9.1e} {best_t / t:8.1f}x")
    print(f"    (lockstep integrator build, once per model and batch size: {build:.2f} s)")
    print(f"    for reference, outside the comparison asked for: scipy DOP853 on the {n} flights stacked into "
          f"one vectorised numpy ODE: {t_stack:.3f} s, error {err_stack:.1e} ({best_t / t_stack:.0f}x the loop)")
    return t_lock, (t_tight, err_tight), best_name, best_t, err_lock, results


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--flights", type=int, default=10_000, help="batch size (default 10000)")
    parser.add_argument("--subset", type=int, default=200, help="scipy flights timed in (b) (default 200)")
    parser.add_argument("--repeat", type=int, default=100, help="rounds of single flights (default 100)")
    args = parser.parse_args(argv)
    rows, best, matched = single_flight(args.repeat)
    steep_times, steep_errs, steep = steep_flight(args.repeat)
    t_lock, (t_tight, err_tight), best_name, best_t, err_lock, results = batch(args.flights, args.subset, 5)

    def verdict(ok):
        return "MET" if ok else "NOT MET"

    t_best, e_best = rows[best]
    same = rows["simulate, range domain (7.3.37)"]
    eq = rows[f"simulate, range domain, rtol {matched:g}"]
    eq_time = rows[f"simulate, time + Stop, rtol {matched:g}"]
    ceiling = rows[f"flow_function, rtol {matched:g}"]
    print("\ntargets (judged on the numbers above)")
    met = t_best / eq[0] >= 10 and eq[1] <= e_best
    print(f"    single flight >= 10x {best} at equal or better accuracy: {verdict(met)} - simulate "
          f"{t_best / eq[0]:.1f}x at rtol {matched:g} (error {eq[1]:.1e} vs {e_best:.1e})")
    print(f"        for comparison: CVODES alone at that tolerance (flow_function) {t_best / ceiling[0]:.1f}x; "
          f"simulate at the same tolerance 1e-10 {t_best / same[0]:.1f}x (error {same[1]:.1e}, "
          f"{'not ' if same[1] > e_best else ''}as accurate); in time with Stop at rtol {matched:g} "
          f"{t_best / eq_time[0]:.1f}x (error {eq_time[1]:.1e})")
    ended = steep.meta["stop"] is not None and steep.meta["stats"]["failed_calls"] == 0
    ratio = steep_times["scipy DOP853, ground event"] / steep_times["simulate, time + Stop(h = 0)"]
    print(f"    steep flight, span 10x the flight, ends at the landing without integrating into the blow-up: "
          f"{verdict(ended)} - {steep.meta['stats']['integrator_calls']} CVODES calls, "
          f"{steep.meta['stats']['failed_calls']} failed, {ratio:.1f}x DOP853 "
          f"(error {steep_errs['simulate, time + Stop(h = 0)']:.1e} vs {steep_errs['scipy DOP853, ground event']:.1e})")
    print(f"    batch >= 50x at equal or better accuracy: "
          f"{verdict(best_t / t_tight >= 50 and err_tight <= results[best_name][1])} - lockstep rtol 1e-12 "
          f"{best_t / t_tight:.1f}x (error {err_tight:.1e} vs {results[best_name][1]:.1e} for scipy {best_name}); "
          f"at the same tolerance {best_t / t_lock:.1f}x (error {err_lock:.1e})")


if __name__ == "__main__":
    main()
