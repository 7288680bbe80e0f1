"""Multi-phase problems (aerotraj.ocp.multiphase): Goddard's rocket in three phases equals the
one-phase optimum and the published COPS value; two phases on different models with a dropped
mass equal a hand-written casadi.Opti NLP of the same discretisation; a time phase linked to a
range phase (7.3.37) hits the vacuum closed form; links, guesses and errors."""

import importlib.util
import math
import sys
import tempfile
import unittest.mock
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from aerotraj.model import Var, make_model
from aerotraj.ocp import MultiPhaseProblem, ProblemError

# -- Goddard's rocket, normalised as in COPS 3.0 (Dolan, Moré, Munson, ANL/MCS-TM-273, 2004,
# -- problem 10): COPS reports the final height h_f = 1.01283. The statements (three phases on
# -- three models, one phase with the thrust a control) are those of the worked example.
COPS_HF = 1.01283
_spec = importlib.util.spec_from_file_location(
    "goddard_three_phase", Path(__file__).resolve().parents[1] / "problems" / "goddard_three_phase.py")
example = importlib.util.module_from_spec(_spec)
with unittest.mock.patch.object(sys, "argv", [_spec.origin, "--out", tempfile.mkdtemp(prefix="goddard-")]):
    _spec.loader.exec_module(example)          # the worked example runs once, its figure to a temporary folder
TMAX, MF = example.TMAX, example.MC * example.M0


def goddard_one_phase():
    return example.one_phase(intervals=60).build().solve(
        guess={"h": lambda t: 1 + 0.05 * t / 0.2, "v": 0.3, "m": lambda t: 1 - 0.4 * t / 0.2, "T": TMAX / 2})


goddard_three_phases = example.three_phases


def test_goddard_in_three_phases_equals_the_one_phase_optimum_and_cops():
    one = goddard_one_phase()
    solver = goddard_three_phases().build()
    sol = solver.solve(guess={"arc": {"T": TMAX / 2}})                 # the rest: simulated phase by phase
    assert one.success and sol.success, (one.message, sol.message)
    assert sol["coast"].final["h"] == pytest.approx(one.final["h"], rel=1e-6)
    assert sol.objective == pytest.approx(sol["coast"].final["h"], rel=1e-12)
    assert sol["coast"].final["h"] == pytest.approx(COPS_HF, abs=1e-5)
    assert sol.variables["tf"] == pytest.approx(one.variables["tf"], rel=1e-4)
    t1, t2, tf = (sol.variables[n] for n in ("t1", "t2", "tf"))
    assert 0 < t1 < t2 < tf
    # linked: each phase starts where the one before ended, in time and in every state
    for before, after in (("burn", "arc"), ("arc", "coast")):
        end, start = sol[before].final, {"t": sol[after].start, **sol[after].initial_state}
        for n in ("t", "h", "v", "m"):
            assert start[n] == pytest.approx(end[n], abs=1e-10), (before, after, n)
    # the coast ends with the fuel spent (to the barrier's slack); the whole flight is one trajectory in time
    assert sol["coast"].final["m"] == pytest.approx(MF, abs=1e-5)
    flight = sol.trajectory
    assert flight.final["h"] == pytest.approx(sol["coast"].final["h"]) and np.all(np.diff(flight["t"]) > 0)
    cold = solver.solve()                       # no guess at all: every phase simulated from the one before
    assert cold.success and cold["coast"].final["h"] == pytest.approx(sol["coast"].final["h"], rel=1e-7)
    checks = sol.verify()
    assert set(checks) == {"burn", "arc", "coast"}
    assert max(max(v.state_errors.values()) for v in checks.values()) < 1e-5


def two_phase_models(c=0.1):
    """Burn: ẋ = v, v̇ = a, ṁ = −c a, cost ∫ a²; glide: ẋ = v, v̇ = a, ṁ = 0, cost ∫ m a²."""
    states = [Var("x", "m"), Var("v", "m/s"), Var("m", "kg")]
    burn = make_model("burn", states=states, controls=[Var("a", "m/s^2")], parameters=[], independent=Var("t", "s"),
                      build=lambda s: ({"x": s["v"], "v": s["a"], "m": -c * s["a"]}, [], []))
    glide = make_model("glide", states=states, controls=[Var("a", "m/s^2")], parameters=[],
                       independent=Var("t", "s"), build=lambda s: ({"x": s["v"], "v": s["a"], "m": 0 * s["a"]}, [], []))
    return burn, glide


def dropped_mass_problem(N1=8, N2=12, general=False):
    burn_model, glide_model = two_phase_models()
    mp = MultiPhaseProblem()
    t1, dm = mp.parameter("t1", 0.8, unit="s"), mp.parameter("dm", 0.3, unit="kg")
    burn = mp.phase("burn", burn_model, intervals=N1, control_degree=0)
    glide = mp.phase("glide", glide_model, intervals=N2, control_degree=0)
    burn.span(0.0, t1)
    glide.span(t1, 2.0)
    burn.initial_state({"x": 0.0, "v": 0.0, "m": 1.0})
    glide.final("x", equals=1.0)
    glide.final("v", equals=0.0)
    burn.minimize(integral=burn["a"] ** 2)
    glide.minimize(integral=glide["m"] * glide["a"] ** 2)
    if general:
        for n in ("x", "v"):
            mp.link(burn, glide, expr=lambda end, start, n=n: start[n] - end[n], equals=0.0)
        mp.link(burn, glide, expr=lambda end, start: start["m"] - end["m"] + dm, equals=0.0)
        mp.link(burn, glide, expr=lambda end, start: start["t"] - end["t"], equals=0.0)
    else:
        mp.link(burn, glide, jump={"m": -dm})
    return mp


def opti_dropped_mass(t1, dm, N1=8, N2=12, c=0.1):
    """The same discretisation written by hand: piecewise-constant accelerations integrate exactly."""
    opti = ca.Opti()
    a1, a2 = opti.variable(N1), opti.variable(N2)
    x, v, m = 0.0, 0.0, 1.0
    cost = 0
    h = t1 / N1
    for k in range(N1):
        x, v, m = x + v * h + a1[k] * h**2 / 2, v + a1[k] * h, m - c * a1[k] * h
        cost += h * a1[k] ** 2
    m = m - dm
    h = (2.0 - t1) / N2
    for k in range(N2):
        x, v = x + v * h + a2[k] * h**2 / 2, v + a2[k] * h
        cost += h * m * a2[k] ** 2
    opti.subject_to(x == 1.0)
    opti.subject_to(v == 0.0)
    opti.minimize(cost)
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "tol": 1e-12})
    sol = opti.solve()
    return float(sol.value(cost)), np.asarray(sol.value(a1)), np.asarray(sol.value(a2))


@pytest.mark.parametrize("general", [False, True], ids=["jump", "general links"])
def test_two_phases_with_a_dropped_mass_equal_a_hand_written_opti_nlp(general):
    solver = dropped_mass_problem(general=general).build()
    for dm in (0.3, 0.5):                                            # parameter re-solve, warm
        sol = solver.solve({"dm": dm}, guess=None if dm == 0.5 else {"burn": {"a": 0.0}, "glide": {"a": 0.0}})
        assert sol.success, sol.message
        cost, a1, a2 = opti_dropped_mass(0.8, dm)
        assert sol.objective == pytest.approx(cost, rel=1e-9)
        np.testing.assert_allclose(sol["burn"].controls["a"], a1, atol=1e-7)
        np.testing.assert_allclose(sol["glide"].controls["a"], a2, atol=1e-7)
        assert sol["glide"].initial_state["m"] == pytest.approx(sol["burn"].final_state["m"] - dm, abs=1e-12)
        assert sol.parameters["dm"] == dm
    assert sol.scales["glide"]["x"] == 1.0
    unscaled = dropped_mass_problem(general=general).build(scaling=False).solve(
        {"dm": 0.5}, guess={"burn": {"a": 0.0}, "glide": {"a": 0.0}})
    assert unscaled.objective == pytest.approx(sol.objective, rel=1e-9) and unscaled.scales == {}


def test_a_time_phase_linked_to_a_range_phase_hits_the_vacuum_closed_form():
    # a vacuum shot: 0.5 s in time, then in downrange distance x (7.3.37) to the target at R;
    # ground at R: sin 2θ0 = g R / V0² (low arc). States are polynomials: collocation is exact.
    V0, g = 210.0, 32.174
    model = make_model("vacuum", states=[Var("x", "ft"), Var("z", "ft"), Var("vx", "ft/s"), Var("vz", "ft/s")],
                       controls=[], parameters=[Var("g", "ft/s^2", "gravity", g)], independent=Var("t", "s"),
                       build=lambda s: ({"x": s["vx"], "z": s["vz"], "vx": 0 * s["vx"], "vz": -s["g"]}, [], []))
    mp = MultiPhaseProblem()
    theta = mp.variable("theta0", guess=0.1, lower=0.0, upper=0.7, unit="rad")
    R = mp.parameter("R", 300.0, unit="ft")
    climb = mp.phase("climb", model, intervals=4)
    descent = mp.phase("descent", model.with_independent("x"), intervals=6)
    x1 = descent.variable("x1", guess=100.0, lower=1.0, upper=290.0, unit="ft")    # the descent's own decision
    climb.span(0.0, 0.5)
    descent.span(x1, R)
    climb.initial_state({"x": 0.0, "z": 0.0, "vx": V0 * ca.cos(theta), "vz": V0 * ca.sin(theta)})
    descent.final("z", equals=0.0)
    mp.link(climb, descent)                    # joins x (state → span start), t (span end → state), z, vx, vz
    solver = mp.build()
    sol = solver.solve()                       # the descent's guess: simulated in x from the climb's guessed end
    assert sol.success, sol.message
    exact = 0.5 * math.asin(g * 300.0 / V0**2)
    assert sol.variables["theta0"] == pytest.approx(exact, abs=1e-10)
    assert sol.variables["descent.x1"] == pytest.approx(0.5 * V0 * math.cos(exact), rel=1e-10)
    assert sol["descent"].variables["x1"] == sol.variables["descent.x1"] and sol.parameters["g"] == g
    assert sol["descent"].initial_state["t"] == pytest.approx(0.5, abs=1e-12)
    flight = sol.trajectory                    # along time: the range phase's time state is its grid
    assert flight.independent == "t" and flight.final["t"] == pytest.approx(300.0 / (V0 * math.cos(exact)))
    assert flight.final["z"] == pytest.approx(0.0, abs=1e-9) and "x" in flight
    again = solver.solve({"R": 250.0})
    assert again.variables["theta0"] == pytest.approx(0.5 * math.asin(g * 250.0 / V0**2), abs=1e-10)


def test_bad_multiphase_statements_name_the_fix():
    burn_model, glide_model = two_phase_models()
    mp = MultiPhaseProblem()
    a = mp.phase("a", burn_model, intervals=2)
    b = mp.phase("b", glide_model, intervals=2)
    with pytest.raises(ProblemError, match="already a phase 'a'"):
        mp.phase("a", burn_model)
    with pytest.raises(ProblemError, match="cannot be linked to itself"):
        mp.link(a, a)
    with pytest.raises(ProblemError, match="unknown phase 'c'"):
        mp.link(a, "c")
    with pytest.raises(ProblemError, match="give expr= too"):
        mp.link(a, b, equals=0.0)
    with pytest.raises(ProblemError, match="already used by the model"):
        mp.variable("x", guess=0.0)
    mp.link(a, b, jump={"q": 1.0})
    a.span(0.0, 1.0)
    b.span(1.0, 2.0)
    with pytest.raises(ProblemError, match="unknown name linked from 'a' to 'b' 'q'"):
        mp.build()
    mp.links.clear()
    a.minimize(integral=a["a"] ** 2)
    b.maximize(terminal="x")
    with pytest.raises(ProblemError, match="some phases minimise and others maximise"):
        mp.build()
    with pytest.raises(ProblemError, match="phase 'b': no span"):
        bad = MultiPhaseProblem()
        bad.phase("b", glide_model)
        bad.build()
    mp2 = dropped_mass_problem()
    solver = mp2.build()
    with pytest.raises(ProblemError, match="guess names 'glider'"):
        solver.solve(guess={"glider": {}})
    with pytest.raises(ProblemError, match="unknown parameter 'dM'"):
        solver.solve({"dM": 0.1})
