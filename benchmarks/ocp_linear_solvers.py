"""Ipopt's HSL-free linear solvers on collocation NLPs: MUMPS (the default) against SPRAL.

Both ship with CasADi's wheel. Each problem is built once per linear solver and solved
cold ``--repeat`` times (median wall time of the Ipopt call), with the
same tolerance; the objective of each is printed against the closed form so that a faster
solver that stops elsewhere is seen. Problems: the rest-to-rest double integrator
(x'' = u, min ∫u², J* = 12) at 500 and 5000 intervals, and the brachistochrone (least time
0.805564 s to (2, 1) m, the cycloid) at 40 intervals. SPRAL runs with its defaults (it
may use several threads; set ``OMP_NUM_THREADS`` to compare on one core).

Usage: ``python benchmarks/ocp_linear_solvers.py [--repeat N]``.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys

import casadi as ca

from aerotraj.model import Var, make_model
from aerotraj.ocp import OptimalControlProblem

SOLVERS = ("mumps", "spral")


def double_integrator(N):
    model = make_model("double integrator", states=[Var("x", "m"), Var("v", "m/s")], controls=[Var("u", "m/s^2")],
                       parameters=[], independent=Var("t", "s"), build=lambda s: ({"x": s["v"], "v": s["u"]}, [], []))
    ocp = OptimalControlProblem(model, intervals=N)
    ocp.span(0.0, 1.0)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=1.0)
    ocp.final("v", equals=0.0)
    ocp.minimize(integral=ocp["u"] ** 2)
    return ocp, None, lambda sol: sol.objective, 12.0


def brachistochrone(N):
    g = 9.81
    bead = make_model("bead", states=[Var("x", "m"), Var("y", "m"), Var("v", "m/s")], controls=[Var("theta", "rad")],
                      parameters=[], independent=Var("t", "s"),
                      build=lambda s: ({"x": s["v"] * ca.cos(s["theta"]), "y": s["v"] * ca.sin(s["theta"]),
                                        "v": g * ca.sin(s["theta"])}, [], []))
    ocp = OptimalControlProblem(bead, intervals=N)
    T = ocp.variable("T", guess=1.0, lower=0.1, upper=5.0, unit="s")
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "y": 0.0, "v": 0.0})
    ocp.final("x", equals=2.0)
    ocp.final("y", equals=1.0)
    ocp.bound("theta", lower=-math.pi / 2, upper=math.pi / 2)
    ocp.minimize(terminal=T)
    guess = {"x": lambda t: 2.0 * t, "y": lambda t: 1.0 * t, "v": lambda t: 4.0 * t, "theta": 0.5}
    return ocp, guess, lambda sol: sol.variables["T"], 0.805564


PROBLEMS = {"double integrator, N = 500": lambda: double_integrator(500),
            "double integrator, N = 5000": lambda: double_integrator(5000),
            "brachistochrone, N = 40": lambda: brachistochrone(40)}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    for title, make in PROBLEMS.items():
        times = {}
        for linear in SOLVERS:
            ocp, guess, figure, exact = make()
            solver = ocp.build(ipopt={"linear_solver": linear})
            runs = [solver.solve(guess=guess) for _ in range(args.repeat)]
            ok = all(r.success for r in runs)
            times[linear] = statistics.median(r.solve_time for r in runs)
            print(f"{title:30s} {linear:6s}: solve {1e3 * times[linear]:8.1f} ms, {runs[0].iterations:3d} iterations, "
                  f"success {ok}, figure {figure(runs[0]):.9g} (closed form {exact:g})")
        print(f"{title:30s} SPRAL / MUMPS solve time: {times['spral'] / times['mumps']:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
