"""One NLP core for one phase and many, and no hidden state between solves (issue 17).

* A one-phase problem and the same statement as a one-phase MultiPhaseProblem go through
  the same core: identical iterates, bit for bit.
* A solve depends on its arguments only: a cold solve gives the same bits on a fresh
  solver, after other solves, and in a fresh process; ``start=`` a previous solution is
  the one warm start, and gives the same bits whatever ran in between.
"""

import json
import os
import subprocess
import sys

import casadi as ca
import numpy as np
import pytest

from aerotraj.model import Var, make_model
from aerotraj.ocp import MultiPhaseProblem, OptimalControlProblem, ProblemError

HERE = os.path.dirname(os.path.abspath(__file__))


def pendulum():
    """θ'' = u − sin θ (a pendulum driven by a torque): nonlinear, so Ipopt takes several steps."""
    return make_model("pendulum", states=[Var("th", "rad"), Var("om", "rad/s")], controls=[Var("u", "1/s^2")],
                      parameters=[Var("target", "rad", default=1.0)], independent=Var("t", "s"),
                      build=lambda s: ({"th": s["om"], "om": s["u"] - ca.sin(s["th"])}, [], []))


def state(ocp):
    ocp.span(0.0, 2.0)
    ocp.initial_state({"th": 0.0, "om": 0.0})
    ocp.final("th", equals=ocp["target"])
    ocp.final("om", equals=0.0)
    ocp.bound("u", lower=-1.5, upper=1.5)
    ocp.minimize(integral=ocp["u"] ** 2)
    return ocp


def one_phase():
    return state(OptimalControlProblem(pendulum(), intervals=8))


def test_one_phase_and_a_one_phase_multiphase_problem_take_identical_iterates():
    single = one_phase().build().solve()
    mp = MultiPhaseProblem()
    state(mp.phase("swing", pendulum(), intervals=8))
    multi = mp.build().solve()
    assert single.success and multi.success, (single.message, multi.message)
    assert single.iterations == multi.iterations > 3
    for key in ("obj", "inf_pr", "inf_du"):
        assert single.stats["iterations"][key] == multi.stats["iterations"][key], key
    assert np.array_equal(single.nlp["x"], multi.nlp["x"])
    assert np.array_equal(single.nlp["lam_g"], multi["swing"].nlp["lam_g"])


def bits(sol):
    return np.asarray(sol.nlp["x"], dtype=float).tobytes().hex()


def test_a_cold_solve_is_the_same_after_other_solves_and_on_a_fresh_solver():
    solver = one_phase().build()
    first = solver.solve({"target": 1.0})
    solver.solve({"target": 0.5})
    solver.solve({"target": 0.7}, guess={"th": 0.3, "om": 0.0, "u": 0.0})
    again = solver.solve({"target": 1.0})
    fresh = one_phase().build().solve({"target": 1.0})
    assert first.success
    assert bits(first) == bits(again) == bits(fresh)


def test_a_warm_start_is_explicit_and_the_same_whatever_ran_between():
    solver = one_phase().build()
    base = solver.solve({"target": 1.0})
    warm = solver.solve({"target": 1.1}, start=base)
    solver.solve({"target": 0.2})
    solver.solve({"target": 0.4}, start=warm)
    warm_again = solver.solve({"target": 1.1}, start=base)
    cold = solver.solve({"target": 1.1})
    assert warm.success and cold.success
    assert bits(warm) == bits(warm_again)
    assert warm.iterations < cold.iterations                   # the warm start is used ...
    assert warm.objective == pytest.approx(cold.objective, rel=1e-8)    # ... and the optimum is the same
    other = one_phase().build().solve({"target": 1.1}, start=base)      # another solver's solution: a guess
    assert other.success and other.objective == pytest.approx(cold.objective, rel=1e-8)


def test_start_and_guess_are_one_or_the_other():
    solver = one_phase().build()
    with pytest.raises(ProblemError, match="either guess= .* or start="):
        solver.solve(guess={"th": 0.0}, start={"th": 0.0})
    mapping = solver.solve(start={"th": lambda t: 0.5 * t, "om": 0.5, "u": 0.0})
    as_guess = solver.solve(guess={"th": lambda t: 0.5 * t, "om": 0.5, "u": 0.0})
    assert bits(mapping) == bits(as_guess)


def test_the_same_bits_in_a_fresh_process():
    code = ("import sys, json; sys.path.insert(0, %r); import test_ocp_core as t; "
            "s = t.one_phase().build(); b = s.solve({'target': 1.0}); w = s.solve({'target': 1.1}, start=b); "
            "print(json.dumps([t.bits(b), t.bits(w)]))") % HERE
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([os.path.dirname(HERE), os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, check=True)
    cold, warm = json.loads(out.stdout.strip().splitlines()[-1])
    solver = one_phase().build()
    solver.solve({"target": 0.3})                               # something else first, here
    base = solver.solve({"target": 1.0})
    assert bits(base) == cold
    assert bits(solver.solve({"target": 1.1}, start=base)) == warm


def test_a_multiphase_warm_start_is_explicit_too():
    def problem():
        mp = MultiPhaseProblem()
        state(mp.phase("swing", pendulum(), intervals=8))
        return mp.build()

    solver = problem()
    base = solver.solve({"target": 1.0})
    warm = solver.solve({"target": 1.1}, start=base)
    cold = solver.solve({"target": 1.1})
    assert warm.success and cold.success
    assert warm.iterations < cold.iterations
    assert warm.objective == pytest.approx(cold.objective, rel=1e-8)
    fresh = problem()
    assert bits(warm) == bits(fresh.solve({"target": 1.1}, start=fresh.solve({"target": 1.0})))
    other = problem().solve({"target": 1.1}, start=base)        # another solver's answer: a guess per phase
    assert other.success and other.objective == pytest.approx(cold.objective, rel=1e-8)
