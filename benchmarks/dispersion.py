"""Benchmark: the batch engine of aerotraj.dispersion against RK4 baselines, and Dask scaling.

(a) N flights of the Example 7.3.4 arrow (V0 ~ N(210, 3) ft/s, θ0 ~ N(7.19°, 0.1°)) to the
    target plane at 300 ft, each engine at the step count that meets ≤ 1e-6 ft final
    height error against a DOP853 reference (rtol 1e-13) on a sample, µs per flight on
    the given threads, medians of interleaved rounds:

    * aerotraj ``BatchEngine`` (the model's RK4 step compiled to C, sin/cos of θ carried
      as states; threads over slices);
    * numba: RK4 of 7.3.35 in the range domain written by hand, ``prange`` over flights;
    * numpy: the same RK4 vectorised over the flights;
    * CasADi: the model's RK4 flight unrolled in SX, ``jit`` (gcc -O1), ``map(n, "thread")``;
    * aerotraj ``simulate_batch`` (lockstep CVODES) at rtol 1e-6 and 1e-8, on a subset, scaled.

    Build times: the engine's first compilation (empty cache), its build for a new batch
    size (a cached load), the CasADi jit, numba's first call.
(b) ``Dispersion.run`` of M flights (default 10⁶) in chunks of 50 000: in this process on
    one thread, and on Dask LocalClusters of 1 and 2 workers; the scheduling overhead per
    chunk is ``(T_dask,1 − T_process) / chunks``, the efficiency of 2 workers
    ``T_dask,1 / (2 T_dask,2)``.

Timings are noisy when the machine is shared: read the ratios (all measured in this run).

    python benchmarks/dispersion.py [--flights 100000] [--threads 2] [--rounds 5] [--dask-flights 1000000]
    python benchmarks/dispersion.py --quick      # small counts, about a minute
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from simulate_arrow import G, K0, K1, K2, K3, K4, RANGE, median_times, reference  # noqa: E402

from aerotraj.dispersion import Dispersion, Normal, PlanarLaunch  # noqa: E402
from aerotraj.parallel import map_chunks  # noqa: E402
from aerotraj.simulate import BatchEngine, simulate_batch  # noqa: E402

TOL = 1e-6
TARGET_US = 2.5


def say(text):
    print(text, file=sys.stderr, flush=True)


def samples(n, elevation, seed=1):
    rng = np.random.default_rng(seed)
    return 210.0 + 3.0 * rng.standard_normal(n), elevation + math.radians(0.1) * rng.standard_normal(n)


# -- baselines written by hand -------------------------------------------------------------------
def numpy_rk4(V0, th0, steps):
    """RK4 of 7.3.35 in the range domain, vectorised over the flights: height at 300 ft."""
    h = RANGE / steps

    def f(y):
        u, w, q, t, z, th = y
        s, c = np.sin(th), np.cos(th)
        r = 1.0 / (u * c + w * s)
        return np.array([(-K0 * u * u - K1 * w * w - G * s - q * w) * r, (-K2 * u * w + G * c + q * u) * r,
                         (-K3 * u * w - K4 * q * u) * r, r, (-u * s + w * c) * r, q * r])

    y = np.array([V0, 0 * V0, 0 * V0, 0 * V0, 0 * V0, th0])
    for _ in range(steps):
        k1 = f(y)
        k2 = f(y + 0.5 * h * k1)
        k3 = f(y + 0.5 * h * k2)
        k4 = f(y + h * k3)
        y = y + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
    return -y[4]


def numba_rk4(threads):
    """The same RK4 in numba, ``prange`` over the flights (None if numba is missing)."""
    try:
        import numba
    except ImportError:
        return None
    numba.set_num_threads(threads)

    @numba.njit(inline="always")
    def f(u, w, q, th, out):
        s, c = math.sin(th), math.cos(th)
        r = 1.0 / (u * c + w * s)
        out[0] = (-K0 * u * u - K1 * w * w - G * s - q * w) * r
        out[1] = (-K2 * u * w + G * c + q * u) * r
        out[2] = (-K3 * u * w - K4 * q * u) * r
        out[3] = r
        out[4] = (-u * s + w * c) * r
        out[5] = q * r

    @numba.njit(parallel=True)
    def run(V0, th0, steps):
        n = V0.size
        out = np.empty(n)
        h = RANGE / steps
        for i in numba.prange(n):
            y = np.array([V0[i], 0.0, 0.0, 0.0, 0.0, th0[i]])
            k1, k2, k3, k4, tmp = np.empty(6), np.empty(6), np.empty(6), np.empty(6), np.empty(6)
            for _ in range(steps):
                f(y[0], y[1], y[2], y[5], k1)
                tmp[:] = y + 0.5 * h * k1
                f(tmp[0], tmp[1], tmp[2], tmp[5], k2)
                tmp[:] = y + 0.5 * h * k2
                f(tmp[0], tmp[1], tmp[2], tmp[5], k3)
                tmp[:] = y + h * k3
                f(tmp[0], tmp[1], tmp[2], tmp[5], k4)
                y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            out[i] = -y[4]
        return out

    return run


def casadi_jit(model, steps, n, threads):
    """The model's RK4 flight unrolled in SX, jit-compiled, mapped on threads: ``(fn, build s)``."""
    import casadi as ca

    h = RANGE / steps
    f = ca.Function("f", [model.x, model.p], [model.rhs])
    x = model.x
    for _ in range(steps):
        k1 = f(x, model.p)
        k2 = f(x + h / 2 * k1, model.p)
        k3 = f(x + h / 2 * k2, model.p)
        k4 = f(x + h * k3, model.p)
        x = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    t0 = time.perf_counter()
    flight = ca.Function("flight", [model.x, model.p], [x],
                         {"jit": True, "compiler": "shell", "jit_options": {"flags": ["-O1"], "verbose": False}})
    build = time.perf_counter() - t0
    return flight.map(n, "thread", threads), build


def first_build(steps):
    """Seconds of a first engine build with an empty kernel cache, in a new process."""
    code = ("import time; from aerotraj.models import ARROW_7_3_4; from aerotraj.simulate import BatchEngine; "
            "m = ARROW_7_3_4.model().with_independent('x_f'); t = time.perf_counter(); "
            f"BatchEngine(m, {steps}); print(time.perf_counter() - t)")
    with tempfile.TemporaryDirectory() as cache:
        out = subprocess.run([sys.executable, "-c", code], env={**os.environ, "AEROTRAJ_CACHE": cache},
                             capture_output=True, text=True, check=True)
    return float(out.stdout.split()[-1])


# -- (a) ---------------------------------------------------------------------------------------------
def engines(n, threads, rounds):
    launch = PlanarLaunch.aimed(RANGE)
    V0, th0 = samples(n, launch.elevation)
    model = launch.model
    x0 = {"u": V0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": th0}
    check = np.unique(np.r_[np.linspace(0, n - 1, 12).astype(int), np.argmin(V0), np.argmax(V0)])
    ref = np.array([-reference(V0[k], th0[k])[4] for k in check])
    say("(a) choosing step counts for the tolerance ...")

    def steps_for(height_of, start=16):
        steps = start
        while True:
            err = float(np.max(np.abs(height_of(steps) - ref)))
            if err <= TOL:
                return steps, err
            steps += max(1, steps // 16)

    sub = {k: (v[check] if np.ndim(v) else v) for k, v in x0.items()}
    s_engine, e_engine = steps_for(lambda s: BatchEngine(model, s).run(sub, span=RANGE)["h"])
    s_plain, e_plain = steps_for(lambda s: numpy_rk4(V0[check], th0[check], s))

    cold = first_build(s_engine)
    t0 = time.perf_counter()
    engine = BatchEngine(model, s_engine)
    engine.run({k: (v[:777] if np.ndim(v) else v) for k, v in x0.items()}, span=RANGE)    # a new batch size
    warm = time.perf_counter() - t0

    say("(a) building the baselines ...")
    nb = numba_rk4(threads)
    t0 = time.perf_counter()
    if nb is not None:
        nb(V0[:10], th0[:10], s_plain)
    nb_build = time.perf_counter() - t0
    X0 = np.vstack([V0, 0 * V0, 0 * V0, 0 * V0, 0 * V0, th0])
    P = np.tile(model.parameter_vector()[:, None], (1, n))
    cas, cas_build = casadi_jit(model, s_plain, n, threads)

    subset = min(n, 5000)
    xs = {k: (v[:subset] if np.ndim(v) else v) for k, v in x0.items()}
    fns = {"aerotraj BatchEngine": lambda: engine.run(x0, span=RANGE, threads=threads)["h"],
           "numpy RK4 (vectorised)": lambda: numpy_rk4(V0, th0, s_plain),
           "CasADi RK4 jit + map(thread)": lambda: -np.asarray(cas(X0, P))[4]}
    if nb is not None:
        fns["numba RK4 (prange)"] = lambda: nb(V0, th0, s_plain)
    cv = {"simulate_batch rtol 1e-6": 1e-6, "simulate_batch rtol 1e-8": 1e-8}
    for label, tol in cv.items():
        simulate_batch(model, xs, span=RANGE, rtol=tol, atol=tol, threads=threads)      # build once
        fns[label] = (lambda tol=tol: simulate_batch(model, xs, span=RANGE, rtol=tol, atol=tol, threads=threads))
    say(f"(a) timing {len(fns)} engines in {rounds} interleaved rounds ...")
    times = median_times(fns, rounds)
    per = {k: t / (subset if k in cv else n) * 1e6 for k, t in times.items()}
    errs = {"aerotraj BatchEngine": e_engine, "numpy RK4 (vectorised)": e_plain, "numba RK4 (prange)": e_plain,
            "CasADi RK4 jit + map(thread)": float(np.max(np.abs(-np.asarray(cas(X0, P))[4][check] - ref)))}
    for label, tol in cv.items():
        out = simulate_batch(model, sub, span=RANGE, rtol=tol, atol=tol)["h"]
        errs[label] = float(np.max(np.abs(out - ref)))
    steps = {"aerotraj BatchEngine": s_engine, "numpy RK4 (vectorised)": s_plain, "numba RK4 (prange)": s_plain,
             "CasADi RK4 jit + map(thread)": s_plain}
    print(f"(a) {n} flights to 300 ft on {threads} threads, ≤ {TOL:g} ft height error against DOP853 (rtol 1e-13) "
          f"on {check.size} flights; medians of {rounds} interleaved rounds")
    print(f"    {'engine':34s} {'steps':>6s} {'µs/flight':>10s} {'height error [ft]':>18s} {'vs engine':>10s}")
    for k in fns:
        print(f"    {k:34s} {steps.get(k, '-')!s:>6s} {per[k]:10.2f} {errs[k]:18.1e} "
              f"{per[k] / per['aerotraj BatchEngine']:9.1f}x"
              + ("  (timed on a subset of %d)" % subset if k in cv else ""))
    print(f"    builds: engine first compile {cold:.2f} s (empty cache), new batch size {warm * 1e3:.1f} ms (cached); "
          f"CasADi jit {cas_build:.2f} s; numba first call {nb_build:.2f} s")
    return per, errs, cold, warm


def burn(seconds):
    """CPU work of a given process time (the machine's capacity for parallel workers)."""
    start, x = time.process_time(), 0
    while time.process_time() - start < seconds:
        x += 1
    return x


# -- (b) ---------------------------------------------------------------------------------------------
def dask_scaling(m, chunk):
    try:
        from dask.distributed import LocalCluster
    except ImportError:
        print("(b) skipped: Dask is not installed (pip install 'aerotraj[distributed]')")
        return None
    launch = PlanarLaunch.aimed(RANGE)
    spread = {"speed": Normal(3.0), "elevation": Normal(math.radians(0.1))}
    study = Dispersion(launch, spread, samples=m, seed=3, chunk=chunk)
    steps = study.engine().steps
    chunks = -(-m // chunk)
    timed = {}
    say("(b) in process, 1 thread ...")
    t0 = time.perf_counter()
    result = study.run(steps=steps, threads=1)
    timed["in process, 1 thread"] = (time.perf_counter() - t0, result.impacts["height"])
    per_chunk = timed["in process, 1 thread"][0] / chunks
    burned = {}
    for workers in (1, 2):
        say(f"(b) Dask LocalCluster of {workers} worker(s): starting and warming up ...")
        with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                          silence_logs=40) as cluster:
            address = cluster.scheduler_address
            Dispersion(launch, spread, samples=2 * workers, seed=3, chunk=1).run(scheduler=address, steps=steps)
            t0 = time.perf_counter()
            result = study.run(steps=steps, scheduler=address, threads=1)
            timed[f"Dask, {workers} worker{'s' if workers > 1 else ''}"] = (time.perf_counter() - t0,
                                                                          result.impacts["height"])
            t0 = time.perf_counter()
            map_chunks(burn, [per_chunk] * chunks, scheduler=address)
            burned[workers] = time.perf_counter() - t0
    same = all(np.array_equal(v[1], timed["in process, 1 thread"][1]) for v in timed.values())
    base, one, two = (timed[k][0] for k in ("in process, 1 thread", "Dask, 1 worker", "Dask, 2 workers"))
    print(f"\n(b) Dispersion.run of {m} flights in {chunks} chunks of {chunk} ({steps} RK4 steps, 1 thread per "
          f"process), wall time on warm clusters")
    for label, (t, _) in timed.items():
        print(f"    {label:24s} {t:8.2f} s  {t / m * 1e6:7.2f} µs/flight")
    print(f"    overhead per chunk (Dask 1 worker − in process) / chunks: {(one - base) / chunks * 1e3:.1f} ms; "
          f"2-worker efficiency T1 / (2 T2): {one / (2 * two):.0%}; bit-identical results: {same}")
    capacity = burned[1] / (2 * burned[2])
    print(f"    the machine's capacity: {chunks} chunks of pure CPU work ({per_chunk * 1e3:.0f} ms each) on the same "
          f"clusters: 1 worker {burned[1]:.2f} s, 2 workers {burned[2]:.2f} s, efficiency {capacity:.0%}"
          + (" (a shared machine: no program can show two free cores' worth now)" if capacity < 0.9 else ""))
    return one / (2 * two)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--flights", type=int, default=100_000, help="flights of (a) (default 100000)")
    parser.add_argument("--threads", type=int, default=2, help="threads of every engine (default 2)")
    parser.add_argument("--rounds", type=int, default=5, help="interleaved timing rounds (default 5)")
    parser.add_argument("--dask-flights", type=int, default=1_000_000, help="flights of (b) (default 10^6)")
    parser.add_argument("--chunk", type=int, default=50_000, help="flights per chunk in (b) (default 50000)")
    parser.add_argument("--quick", action="store_true", help="small counts: 10^4 flights, 2·10^5 on Dask")
    args = parser.parse_args(argv)
    if args.quick:
        args.flights, args.dask_flights, args.chunk, args.rounds = 10_000, 200_000, 25_000, 3
    per, errs, cold, warm = engines(args.flights, args.threads, args.rounds)
    efficiency = dask_scaling(args.dask_flights, args.chunk)
    ours = per["aerotraj BatchEngine"]

    def verdict(ok):
        return "MET" if ok else "NOT MET"

    print("\ntargets (judged on the numbers above)")
    met = ours <= TARGET_US and errs['aerotraj BatchEngine'] <= TOL
    print(f"    ≤ {TARGET_US} µs per flight at ≤ {TOL:g} ft: {verdict(met)}"
          f" - {ours:.2f} µs")
    if "numba RK4 (prange)" in per:
        print(f"    faster than numba RK4 on the same threads: {verdict(ours < per['numba RK4 (prange)'])} - "
              f"{per['numba RK4 (prange)'] / ours:.2f}x")
    print(f"    ≥ 3x the numpy-vectorised RK4: {verdict(per['numpy RK4 (vectorised)'] / ours >= 3)} - "
          f"{per['numpy RK4 (vectorised)'] / ours:.2f}x")
    print(f"    build ≤ 1 s for any batch size, cached across processes: {verdict(cold <= 1.0 and warm <= 1.0)} - "
          f"first {cold:.2f} s, cached {warm * 1e3:.1f} ms")
    if efficiency is not None:
        print(f"    2 Dask workers ≥ 90 % efficient: {verdict(efficiency >= 0.9)} - {efficiency:.0%}")


if __name__ == "__main__":
    main()
