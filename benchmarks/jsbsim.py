"""Benchmark of issue 16's targets: aircraft imported from JSBSim against JSBSim itself.

One run measures, in this process, interleaved round by round (machine load hits both
sides alike; compare the ratios of one run, not the absolute times):

* **import**: ``aircraft_model("jsbsim:NAME")`` for each aircraft, the first build in
  this process (XML, function trees, the CasADi expression; target: c172p ≤ 1 s);
* **trim**: ``aerotraj.trim`` of the c172p and the 737 in level flight at a new speed each
  round (the trim problem built once, as in a sweep) against JSBSim's
  ``simulation/do_simple_trim`` (full trim after ``run_ic`` at the same speed); target
  ≥ 10× faster. The first trim (building the root finder) is printed beside it;
* **linearization**: ``aerotraj.linearize`` at the trim (exact: CasADi's AD) against
  JSBSim's ``FGLinearization`` (finite differences of its simulation) at its own trim,
  with the agreement of the short-period and roll eigenvalues; target ≥ 100× faster;
* **right-hand side**: evaluations per second of the model's ``f(x, u, p)`` (the CasADi
  function called on one numeric point, and mapped over 1000 points) against JSBSim's
  time steps per second (``run()``, all its models, at dt = 1/120 s).

Usage: ``python benchmarks/jsbsim.py [--repeat N] [--aircraft NAME ...]``; progress goes
to stderr, the table and the MET / NOT MET lines to stdout.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
# this file is named jsbsim.py: its folder must not shadow the jsbsim package
sys.path[:] = [entry for entry in sys.path if Path(entry or ".").resolve() != HERE]
sys.path.insert(0, str(HERE.parent / "tests"))

import jsbsim  # noqa: E402
import jsbsim_reference as ref  # noqa: E402

import aerotraj  # noqa: E402
from aerotraj.models.aircraft import aircraft_model  # noqa: E402

AIRCRAFT = ("c172p", "737", "A320", "F4N", "f15", "SGS", "c310", "f16")
TARGETS = {"import_c172p_s": 1.0, "trim_ratio": 10.0, "linearize_ratio": 100.0}
#: Level trims timed: aircraft -> (speeds [ft/s], altitude [ft]).
TRIMS = {"c172p": ((130.0, 150.0, 169.0, 185.0, 200.0), 4000.0),
         "737": ((700.0, 740.0, 780.0, 800.0, 820.0), 35000.0)}
H = 4000.0


def log(text: str) -> None:
    print(text, file=sys.stderr, flush=True)


def stopwatch(work):
    start = time.perf_counter()
    result = work()
    return time.perf_counter() - start, result


def import_times(names) -> dict[str, float | str]:
    times = {}
    for name in names:
        log(f"import jsbsim:{name}")
        try:
            times[name] = stopwatch(lambda: aircraft_model(f"jsbsim:{name}"))[0]
        except ValueError as err:                 # an aircraft the importer refuses says why
            times[name] = f"not imported: {str(err)[:70]}"
    return times


def jsbsim_trim_time(name: str, V: float, h: float) -> float:
    """JSBSim's run_ic + full trim at V, h (a model loaded beforehand, as a sweep would)."""
    with ref._quiet() as quiet:
        fdm = ref._new(name, quiet)
        fdm["ic/lat-geod-deg"], fdm["ic/h-sl-ft"], fdm["ic/vt-fps"] = 45.0, h, V
        fdm["gear/gear-cmd-norm"] = 0.0
        start = time.perf_counter()
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        fdm["simulation/do_simple_trim"] = 1
        return time.perf_counter() - start


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="rounds of the timings (default 5)")
    parser.add_argument("--aircraft", nargs="+", default=AIRCRAFT, help="aircraft whose import is timed")
    args = parser.parse_args(argv)

    aerotraj.trim(aircraft_model("navion"), aerotraj.Level(V=176.0, h=0.0))    # modules loaded, not timed
    imports = import_times(args.aircraft)

    trims = {}
    for name, (speeds, h) in TRIMS.items():
        model = aircraft_model(f"jsbsim:{name}")
        first, _ = stopwatch(lambda: aerotraj.trim(model, aerotraj.Level(V=speeds[0], h=h)))
        ours, theirs = [], []
        for k in range(args.repeat):
            log(f"trim {name} round {k + 1}/{args.repeat}")
            for V in speeds:
                ours.append(stopwatch(lambda: aerotraj.trim(model, aerotraj.Level(V=V + 0.1 * k, h=h)))[0])
                theirs.append(jsbsim_trim_time(name, V + 0.1 * k, h))
        trims[name] = (statistics.median(ours), statistics.median(theirs), first, len(speeds), h)
    model = aircraft_model("jsbsim:c172p")

    log("linearization")
    jsb = ref.trim("c172p", 169.0, H, properties={"gear/gear-cmd-norm": 0.0})
    env = ref.environment("c172p", H)
    exact = aircraft_model("jsbsim:c172p", density="constant")
    point = aerotraj.trim(exact, aerotraj.Level(V=169.0, h=H),
                          p={"rho": env["rho"], "a": env["a"], "g": env["g"], "W": jsb.m * env["g"]})
    aerotraj.linearize(point)                                  # its Jacobian functions built once
    lin_ours, lin_theirs, eig_theirs = [], [], None
    for k in range(args.repeat):
        log(f"linearization round {k + 1}/{args.repeat}")
        t, lin = stopwatch(lambda: aerotraj.linearize(point))
        lin_ours.append(t)
        with ref._quiet() as quiet:
            fdm = ref._trimmed("c172p", 169.0, H, 0.0, {"gear/gear-cmd-norm": 0.0}, quiet)
            t, L = stopwatch(lambda: jsbsim.FGLinearization(fdm))
        lin_theirs.append(t)
        eig_theirs = np.linalg.eigvals(np.array(L.system_matrix))
    modes = {m.name: m.eigenvalue for m in lin.modes()}
    agreement = {name: float(np.min(np.abs(eig_theirs - modes[name])) / abs(modes[name]))
                 for name in ("short period", "roll", "Dutch roll", "phugoid")}

    log("right-hand side")
    f = model.f
    x = np.array([point[n] for n in model.state_names])
    u = np.array([point[n] for n in model.control_names])
    p = model.parameter_vector()
    n_calls = 2000
    t_single, _ = stopwatch(lambda: [f(x, u, p) for _ in range(n_calls)])
    batch = f.map(1000)
    X, U = np.tile(x[:, None], 1000), np.tile(u[:, None], 1000)
    P = np.tile(p[:, None], 1000)
    t_batch, _ = stopwatch(lambda: [batch(X, U, P) for _ in range(10)])
    with ref._quiet() as quiet:
        fdm = ref._trimmed("c172p", 169.0, H, 0.0, {"gear/gear-cmd-norm": 0.0}, quiet)
        steps = 5000
        t_steps, _ = stopwatch(lambda: [fdm.run() for _ in range(steps)])

    print("import (first build in this process):")
    for name, t in imports.items():
        print(f"  {name:10s} {t:.3f} s" if isinstance(t, float) else f"  {name:10s} {t}")
    for name, (ours, theirs, first, n, h) in trims.items():
        print(f"trim, {name} level at {n} speeds, {h:g} ft x {args.repeat} rounds (medians): aerotraj "
              f"{ours * 1e3:.2f} ms (first, building the solver: {first * 1e3:.0f} ms), JSBSim {theirs * 1e3:.2f} ms: "
              f"ratio {theirs / ours:.1f}x")
    print(f"linearization at 169 ft/s, 4000 ft (medians): aerotraj {statistics.median(lin_ours) * 1e3:.2f} ms, "
          f"JSBSim FGLinearization {statistics.median(lin_theirs) * 1e3:.0f} ms: ratio "
          f"{statistics.median(lin_theirs) / statistics.median(lin_ours):.0f}x")
    print("  eigenvalue agreement |λ_aerotraj − λ_JSBSim|/|λ|: "
          + ", ".join(f"{k} {v:.1e}" for k, v in agreement.items())
          + " (JSBSim's phugoid also feels the propeller's thrust changing with speed)")
    rate_single, rate_batch, rate_jsb = n_calls / t_single, 10_000 / t_batch, steps / t_steps
    print(f"right-hand side: aerotraj f(x, u, p) {rate_single:,.0f}/s one point at a time, {rate_batch:,.0f}/s "
          f"mapped over 1000 points; JSBSim {rate_jsb:,.0f} steps/s: ratios {rate_single / rate_jsb:.1f}x, "
          f"{rate_batch / rate_jsb:.1f}x")

    c172p = imports.get("c172p")
    checks = [("import of the c172p <= 1 s", isinstance(c172p, float) and c172p <= TARGETS["import_c172p_s"],
               f"{c172p:.3f} s" if isinstance(c172p, float) else str(c172p)),
              *[(f"trim of the {name} >= 10x faster than JSBSim's", theirs / ours >= TARGETS["trim_ratio"],
                 f"{theirs / ours:.1f}x") for name, (ours, theirs, *_) in trims.items()],
              ("linearization >= 100x faster than JSBSim's", statistics.median(lin_theirs) / statistics.median(lin_ours)
               >= TARGETS["linearize_ratio"], f"{statistics.median(lin_theirs) / statistics.median(lin_ours):.0f}x"),
              ("linearization agrees (short period, roll within 1e-3)",
               max(agreement["short period"], agreement["roll"]) <= 1e-3,
               f"{max(agreement['short period'], agreement['roll']):.1e}")]
    for what, met, figure in checks:
        print(f"{'MET' if met else 'NOT MET':7s} {what}: {figure}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
