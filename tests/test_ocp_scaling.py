"""Automatic scaling of the collocation NLP (aerotraj.ocp.scaling): the answer does not change,
multipliers come back in natural units, and a published problem stated in natural units
(Betts's Space Shuttle reentry: altitude 1e5 ft, speed 1e4 ft/s, angles 1e-1 rad) converges
from a linear guess as a hand-scaled statement of it does, to the published optimum."""

import math

import casadi as ca
import numpy as np
import pytest

from aerotraj.model import Var, make_model
from aerotraj.ocp import OptimalControlProblem, ProblemError

DEG = math.pi / 180


# -- Betts, Practical Methods for Optimal Control and Estimation Using Nonlinear Programming,
# -- 2nd ed. (SIAM 2010), Example 6.1, Space Shuttle reentry, maximum crossrange without the
# -- heating constraint: final latitude 34.1412°, final time 2008.59 s (Table 6.1).
BETTS_LATITUDE, BETTS_TIME = 34.1412, 2008.59


def shuttle(L=1.0, V=1.0, T=1.0):
    """Betts's equations (6.1)-(6.6) with altitude in units of ``L`` ft, speed ``V`` ft/s, time ``T`` s."""
    def build(s):
        h, v = s["h"] * L, s["v"] * V
        th, gam, psi, a, b = s["theta"], s["gamma"], s["psi"], s["alpha"], s["beta"]
        Re, mu, S, m = 20902900.0, 0.14076539e17, 2690.0, 203000.0 / 32.174
        r, a_deg = Re + h, a / DEG
        g, rho = mu / r**2, 0.002378 * ca.exp(-h / 23800.0)
        qS = 0.5 * rho * v**2 * S
        lift = qS * (-0.20704 + 0.029244 * a_deg)
        drag = qS * (0.07854 - 0.61592e-2 * a_deg + 0.621408e-3 * a_deg**2)
        rates = {"h": T / L * v * ca.sin(gam),
                 "phi": T * v / r * ca.cos(gam) * ca.sin(psi) / ca.cos(th),
                 "theta": T * v / r * ca.cos(gam) * ca.cos(psi),
                 "v": T / V * (-drag / m - g * ca.sin(gam)),
                 "gamma": T * (lift / (m * v) * ca.cos(b) + ca.cos(gam) * (v / r - g / v)),
                 "psi": T * (lift * ca.sin(b) / (m * v * ca.cos(gam))
                             + v / (r * ca.cos(th)) * ca.cos(gam) * ca.sin(psi) * ca.sin(th))}
        return rates, [], []
    states = [Var("h", f"{L:g} ft"), Var("phi", "rad"), Var("theta", "rad"), Var("v", f"{V:g} ft/s"),
              Var("gamma", "rad"), Var("psi", "rad")]
    return make_model("shuttle reentry", states=states, controls=[Var("alpha", "rad"), Var("beta", "rad")],
                      parameters=[], independent=Var("t", f"{T:g} s"), build=build)


def reentry(L=1.0, V=1.0, T=1.0, N=30):
    """The maximum-crossrange problem and the linear guess between its boundary conditions."""
    ocp = OptimalControlProblem(shuttle(L, V, T), intervals=N, degree=3, control_degree=0)
    tf = ocp.variable("tf", guess=2000.0 / T, lower=1000.0 / T, upper=3000.0 / T)
    ocp.span(0.0, tf)
    ocp.initial_state({"h": 260000 / L, "phi": 0.0, "theta": 0.0, "v": 25600 / V, "gamma": -DEG, "psi": 90 * DEG})
    ocp.final("h", equals=80000 / L)
    ocp.final("v", equals=2500 / V)
    ocp.final("gamma", equals=-5 * DEG)
    ocp.bound("alpha", lower=-90 * DEG, upper=90 * DEG)
    ocp.bound("beta", lower=-89 * DEG, upper=DEG)
    ocp.bound("h", lower=0.0)
    ocp.bound("v", lower=1.0 / V)
    ocp.bound("theta", lower=-89 * DEG, upper=89 * DEG)
    ocp.bound("gamma", lower=-89 * DEG, upper=89 * DEG)
    ocp.maximize(terminal="theta")

    def line(a, b):
        return lambda t: a + (b - a) * t / (2000.0 / T)

    guess = {"h": line(260000 / L, 80000 / L), "v": line(25600 / V, 2500 / V), "gamma": line(-DEG, -5 * DEG),
             "phi": 0.0, "theta": 0.0, "psi": 90 * DEG, "alpha": 17 * DEG, "beta": -75 * DEG}
    return ocp, guess


def test_shuttle_in_natural_units_converges_like_the_hand_scaled_statement_to_betts_optimum():
    natural, guess = reentry()
    auto = natural.build().solve(guess=guess)                          # automatic scaling (the default)
    hand_ocp, hand_guess = reentry(L=1e5, V=1e4, T=1e3)                # the model written in scaled units
    hand = hand_ocp.build(scaling=False).solve(guess=hand_guess)
    assert auto.success and hand.success, (auto.message, hand.message)
    assert 0.7 * hand.iterations <= auto.iterations <= 1.3 * hand.iterations, (auto.iterations, hand.iterations)
    # the same optimum, and Betts's to what 30 intervals give (the latitude rises with N: 34.131° at
    # N = 20, 34.136° at 30, 34.138° at 40)
    assert math.degrees(auto.final["theta"]) == pytest.approx(math.degrees(hand.final["theta"]), abs=1e-7)
    assert auto.variables["tf"] == pytest.approx(1e3 * hand.variables["tf"], rel=1e-8)
    assert math.degrees(auto.final["theta"]) == pytest.approx(BETTS_LATITUDE, abs=0.01)
    assert auto.variables["tf"] == pytest.approx(BETTS_TIME, abs=1.0)
    # the scales come from the statement: boundary conditions, two-sided bounds
    scales = auto.scales
    assert scales["h"] == 260000.0 and scales["v"] == 25600.0 and scales["tf"] == 3000.0
    assert scales["alpha"] == pytest.approx(math.pi / 2)


def test_shuttle_in_natural_units_without_scaling_hits_the_iteration_limit():
    natural, guess = reentry()
    unscaled = natural.build(scaling=False).solve(guess=guess)        # Ipopt's own gradient scaling only
    assert not unscaled.success and unscaled.status == "Maximum_Iterations_Exceeded", unscaled.message


def double_integrator(unit):
    """ẋ = v, v̇ = a with lengths in metres / unit (unit = 1e-4: tenths of a millimetre)."""
    return make_model("double integrator", states=[Var("x", "m"), Var("v", "m/s")], controls=[Var("a", "m/s^2")],
                      parameters=[], independent=Var("t", "s"),
                      build=lambda s: ({"x": s["v"], "v": s["a"]}, [], []))


def rest_to_rest(D, N=20, objective_scale=None, **build):
    ocp = OptimalControlProblem(double_integrator(D), intervals=N, control_degree=0)   # the step-function closed form
    ocp.span(0.0, 1.0)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=D)
    ocp.final("v", equals=0.0)
    ocp.bound("a", lower=-10 * D, upper=10 * D)
    ocp.minimize(integral=ocp["a"] ** 2)
    if objective_scale is not None:
        ocp.scale_objective(objective_scale)
    return ocp.build(**build)


def closed_form(D, N=20):
    """min ∫ a² over 1 s from rest to rest over D: the best step function (steps h = 1/N meeting
    the end conditions exactly) is a_k = D (6 − 12 t_k)/(1 − h²) at the step midpoints, cost 12 D²/(1 − h²)."""
    h = 1 / N
    return D * (6 - 12 * (np.arange(N) + 0.5) * h) / (1 - h**2), 12 * D**2 / (1 - h**2)


def test_scaling_never_changes_the_answer_nor_the_multipliers():
    D = 1e4
    a_exact, cost = closed_form(D)
    solved = {}
    for scaling in (True, False):
        sol = rest_to_rest(D, scaling=scaling).solve(guess={"x": lambda t: D * t, "v": D, "a": 0.0})
        assert sol.success, sol.message
        assert sol.objective == pytest.approx(cost, rel=1e-9)
        np.testing.assert_allclose(sol.controls["a"], a_exact, rtol=1e-9)
        solved[scaling] = sol
    auto, none = solved[True], solved[False]
    np.testing.assert_allclose(auto.nlp["x"], none.nlp["x"], rtol=1e-9, atol=1e-9 * D)
    # multipliers reported in natural units: those of the unscaled NLP
    lam = np.asarray(none.nlp["lam_g"])
    np.testing.assert_allclose(auto.nlp["lam_g"], lam, rtol=1e-6, atol=1e-6 * np.max(np.abs(lam)))
    # the final-position multiplier is −∂J/∂D = −24 D/(1 − h²) (the sensitivity of the cost)
    row = auto.solver.n_constraints - 2
    assert auto.nlp["lam_g"][row] == pytest.approx(-24 * D / (1 - 1 / 20**2), rel=1e-6)
    assert auto.scales["x"] == D and auto.scales["a"] == 10 * D
    assert none.scales == {}


def test_a_tiny_objective_needs_its_scale():
    # D = 1 mm: cost 1.2e-5 m²/s³; Ipopt's tolerance is absolute on the objective's gradient, so
    # without an objective scale the controls are right only to ~3e-4 (scaled or not)
    D = 1e-3
    a_exact, _ = closed_form(D)
    guess = {"x": lambda t: D * t, "v": D, "a": 0.0}
    loose = rest_to_rest(D).solve(guess=guess)
    tight = rest_to_rest(D, objective_scale=12 * D**2).solve(guess=guess)
    assert loose.success and tight.success
    assert np.max(np.abs(loose.controls["a"] - a_exact)) > 1e-5 * D
    np.testing.assert_allclose(tight.controls["a"], a_exact, rtol=1e-8)


def test_user_scales_win_and_warm_starts_keep_them():
    ocp = OptimalControlProblem(double_integrator(1.0), intervals=10)
    T = ocp.variable("T", guess=3.0, lower=0.1, upper=10.0, scale=2.0)
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=1.0)
    ocp.final("v", equals=0.0)
    ocp.bound("a", lower=-1.0, upper=1.0, scale=0.5)
    ocp.scale("v", 0.25)
    ocp.minimize(terminal=T)
    solver = ocp.build()
    assert solver.scales == {"x": 1.0, "v": 0.25, "a": 0.5, "T": 2.0}
    first = solver.solve(guess={"x": lambda t: t / 3, "v": 0.3, "a": 0.0})
    again = solver.solve(start=first)
    assert first.success and again.success and again.iterations <= 2
    assert first.variables["T"] == pytest.approx(2.0, abs=1e-7) and again.variables["T"] == pytest.approx(2.0, 1e-7)
    assert first.scales == again.scales == {"x": 1.0, "v": 0.25, "a": 0.5, "T": 2.0}


def test_bad_scales_name_the_argument():
    ocp = OptimalControlProblem(double_integrator(1.0), intervals=4)
    with pytest.raises(ProblemError, match="scale of 'v' must be a positive"):
        ocp.scale("v", -1.0)
    with pytest.raises(ProblemError, match="unknown state, control or decision variable 'w'"):
        ocp.scale("w", 1.0)
    with pytest.raises(ProblemError, match="scale of 'T' must be a positive finite"):
        ocp.variable("T", guess=1.0, scale=math.inf)
    with pytest.raises(ProblemError, match="scale of 'objective'"):
        ocp.scale_objective(0.0)
    ocp.span(0.0, 1.0)
    with pytest.raises(ProblemError, match="scaling must be True/'auto'"):
        ocp.build(scaling="yes")
