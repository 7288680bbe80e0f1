"""The OCP API on problems with closed-form answers: controls, integral and terminal costs,
free final time, path constraints, parametric re-solve, the assembled derivatives, errors."""

import math

import casadi as ca
import numpy as np
import pytest

from aerotraj.model import Var, make_model
from aerotraj.ocp import OptimalControlProblem, ProblemError


def double_integrator():
    """ẋ = v, v̇ = a: position [m], speed [m/s], acceleration control [m/s²]."""
    return make_model("double integrator", states=[Var("x", "m"), Var("v", "m/s")],
                      controls=[Var("a", "m/s^2")], parameters=[Var("k", "", "gain on a", 1.0)],
                      independent=Var("t", "s"),
                      build=lambda s: ({"x": s["v"], "v": s["k"] * s["a"]}, [(Var("E", "J"), 0.5 * s["v"] ** 2)], []))


def rest_to_rest(model, N=40, **kw):
    ocp = OptimalControlProblem(model, intervals=N, **kw)
    D = ocp.parameter("D", 1.0, unit="m", description="distance")
    ocp.span(0.0, 1.0)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=D)
    ocp.final("v", equals=0.0)
    return ocp, D


def test_minimum_energy_rest_to_rest_matches_closed_form():
    # min ∫ a² dt, x: 0 → D in 1 s from rest to rest: a = D (6 − 12 t), cost 12 D².
    model = double_integrator()
    ocp, _ = rest_to_rest(model, control_degree=0)                 # piecewise-constant a: a step function
    ocp.minimize(integral=model["a"] ** 2)
    solver = ocp.build()
    sol = solver.solve(guess={"x": lambda t: t, "v": 1.0, "a": 0.0})
    assert sol.success, sol.message
    # the best step function (N steps h = 1/N, meeting the end conditions exactly) is
    # a_k = (6 − 12 t_k)/(1 − h²) at the step midpoints t_k, with cost 12/(1 − h²)
    h = 1 / 40
    assert sol.objective == pytest.approx(12.0 / (1 - h**2), rel=1e-9)
    mid = (solver.problem.mesh[:-1] + solver.problem.mesh[1:]) / 2
    np.testing.assert_allclose(sol.controls["a"], (6 - 12 * mid) / (1 - h**2), atol=1e-8)
    # parametric re-solve for a new distance: cost scales with D², no rebuild
    again = solver.solve({"D": 2.0})
    assert again.success and again.objective == pytest.approx(4 * sol.objective, rel=1e-9)
    assert again.iterations <= sol.iterations


def test_minimum_time_bang_bang_with_free_final_time_and_control_bounds():
    # min T with |a| <= 1 from rest to rest over 1 m: T = 2 s, switch at 1 s.
    model = double_integrator()
    ocp = OptimalControlProblem(model, intervals=20, degree=3, control_degree=0)     # one a per interval
    T = ocp.variable("T", guess=3.0, lower=0.1, upper=10.0, unit="s")
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=1.0)
    ocp.final("v", equals=0.0)
    ocp.bound("a", lower=-1.0, upper=1.0)
    ocp.minimize(terminal=T)
    sol = ocp.build().solve(guess={"x": lambda t: t / 3, "v": 0.3, "a": 0.0})
    assert sol.success, sol.message
    assert sol.variables["T"] == pytest.approx(2.0, abs=1e-7)
    assert sol.trajectory.final["t"] == pytest.approx(2.0, abs=1e-7)
    np.testing.assert_allclose(sol.controls["a"], [1.0] * 10 + [-1.0] * 10, atol=1e-6)


def test_path_bound_on_an_expression_is_enforced_at_every_point():
    # same race with the kinetic energy E = v²/2 <= 0.18 (v <= 0.6): a trapezoid, T = 0.6 + 1/0.6
    model = double_integrator()
    ocp = OptimalControlProblem(model, intervals=60, degree=2)
    T = ocp.variable("T", guess=3.0, lower=0.1, upper=10.0)
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=1.0)
    ocp.final("v", equals=0.0)
    ocp.bound("a", lower=-1.0, upper=1.0)
    ocp.bound("E", upper=0.18)                       # an output: a path constraint, not a variable bound
    ocp.minimize(terminal=T)
    solver = ocp.build()
    # rows: collocation N·d·n_x, continuity N·n_x, the bound on E at every mesh and
    # collocation point N·(d + 1) + 1, the four boundary conditions (the bound on the
    # control a is a variable bound, no row)
    N, d, n_x = 60, 2, 2
    assert solver.n_constraints == N * d * n_x + N * n_x + (N * (d + 1) + 1) + 4
    sol = solver.solve(guess={"x": lambda t: t / 3, "v": 0.3, "a": 0.0})
    assert sol.success, sol.message
    assert np.max(sol.trajectory["E"]) <= 0.18 * (1 + 1e-7)          # Ipopt's bound relaxation
    assert sol.variables["T"] == pytest.approx(0.6 + 1 / 0.6, rel=2e-3)   # switch times off the mesh


def test_collocation_polynomial_interpolates_exactly_between_points():
    # ẋ = v with v linear is a quadratic: the degree-3 polynomial reproduces it anywhere
    model = double_integrator()
    ocp, _ = rest_to_rest(model, N=4, degree=3, control_degree=0)
    ocp.minimize(integral=model["a"] ** 2)
    sol = ocp.build().solve(guess={"x": lambda t: t, "v": 1.0, "a": 0.0})
    a = sol.controls["a"][0]
    for t in (0.01, 0.1, 0.2):                       # inside the first interval, a constant
        at = sol.trajectory.at(t)
        assert at["x"] == pytest.approx(0.5 * a * t**2, abs=1e-12)
        assert at["v"] == pytest.approx(a * t, abs=1e-12)
    dense = sol.resample(11)
    assert dense.grid[-1] == 1.0 and dense["x"][-1] == pytest.approx(1.0, abs=1e-10)


def test_assembled_derivatives_equal_casadi_ad_of_the_whole_nlp():
    """The per-block Jacobian, gradient and Hessian scattered into the NLP equal plain AD."""
    model = double_integrator()
    ocp = OptimalControlProblem(model, intervals=3, degree=2, points="radau")
    T = ocp.variable("T", guess=2.0, lower=0.1, upper=5.0)
    k = ocp.variable("k", guess=1.0, lower=0.5, upper=2.0)       # a model parameter as a decision
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "v": 0.1 * k})
    ocp.final("x", equals=1.0)
    ocp.final(model["v"] * T, upper=0.5)
    ocp.bound(model["v"] * model["a"], upper=3.0)
    ocp.minimize(terminal=T**2 * k, integral=model["a"] ** 2 * model["t"])
    solver = ocp.build()
    nlp, derivs = solver.core.nlp, solver.core.derivatives
    w, p = nlp["x"], nlp["p"]
    lam, sigma = ca.MX.sym("lam", nlp["g"].numel()), ca.MX.sym("sigma")
    ref_J = ca.Function("J", [w, p], [ca.jacobian(nlp["g"], w)])
    ref_G = ca.Function("G", [w, p], [ca.gradient(nlp["f"], w)])
    ref_H = ca.Function("H", [w, p, sigma, lam], [ca.triu(ca.hessian(sigma * nlp["f"] + ca.dot(lam, nlp["g"]), w)[0])])
    rng = np.random.default_rng(1)
    wv, pv, lv = rng.uniform(0.2, 1.5, w.numel()), solver.parameter_vector({}), rng.uniform(-1, 1, lam.numel())
    np.testing.assert_allclose(np.array(derivs["jac_g"](wv, pv)[1]), np.array(ca.densify(ref_J(wv, pv))),
                               atol=1e-12)
    np.testing.assert_allclose(np.array(derivs["grad_f"](wv, pv)[1]), np.array(ref_G(wv, pv)), atol=1e-12)
    np.testing.assert_allclose(np.array(ca.densify(derivs["hess_lag"](wv, pv, 0.7, lv))),
                               np.array(ca.densify(ref_H(wv, pv, 0.7, lv))), atol=1e-11)


def test_bad_statements_name_the_field():
    model = double_integrator()
    ocp = OptimalControlProblem(model, intervals=4)
    with pytest.raises(ProblemError, match="no span"):
        ocp.build()
    with pytest.raises(ProblemError, match="unknown state 'y'"):
        ocp.initial_state({"y": 0.0})
    with pytest.raises(ProblemError, match="unknown name 'vv'.*Did you mean 'v'"):
        ocp.final("vv", equals=0.0)
    with pytest.raises(ProblemError, match="either equals= or lower="):
        ocp.final("v", equals=0.0, lower=1.0)
    with pytest.raises(ProblemError, match="lower 2.0 exceeds upper 1.0"):
        ocp.bound("a", lower=2.0, upper=1.0)
    with pytest.raises(ProblemError, match="guess 5.0 is outside its bounds"):
        ocp.variable("T", guess=5.0, lower=0.0, upper=1.0)
    with pytest.raises(ProblemError, match="model parameter and already a problem parameter"):
        ocp.parameter("k", 2.0)
    with pytest.raises(ProblemError, match="only on parameters and decision variables"):
        ocp.span(0.0, model["x"])
    with pytest.raises(ProblemError, match="mesh must be increasing"):
        OptimalControlProblem(model, mesh=[0.0, 0.5, 0.4, 1.0])
    other = double_integrator()
    ocp.span(0.0, 1.0)
    ocp.final(other["x"], equals=1.0)
    with pytest.raises(ProblemError, match="belongs neither to the model"):
        ocp.build()


def test_bad_solve_arguments_name_the_field():
    model = double_integrator()
    ocp, _ = rest_to_rest(model, N=4)
    solver = ocp.build()
    with pytest.raises(ProblemError, match="unknown parameter 'DD'"):
        solver.solve({"DD": 1.0}, guess={"x": 0.0, "v": 0.0})
    with pytest.raises(ProblemError, match="parameter 'D' must be a number"):
        solver.solve({"D": "far"}, guess={"x": 0.0, "v": 0.0})
    with pytest.raises(ProblemError, match="not a decision variable"):
        solver.solve(bounds={"D": (0, 1)}, guess={"x": 0.0, "v": 0.0})
    with pytest.raises(ProblemError, match="guess names 'speed'"):
        solver.solve(guess={"speed": 1.0})


def test_ipopt_failure_reports_status_and_keeps_last_iterate():
    # x(1) = 1 from rest with |a| <= 1 is impossible (at most 0.5 m in 1 s)
    model = double_integrator()
    ocp, _ = rest_to_rest(model, N=8)
    ocp.bound("a", lower=-1.0, upper=1.0)
    sol = ocp.build(ipopt={"max_iter": 50}).solve(guess={"x": 0.0, "v": 0.0, "a": 0.0})
    assert not sol.success
    assert "Ipopt failed" in sol.message and sol.status in sol.message
    assert "guess" in sol.message                       # what to try
    assert math.isfinite(sol.final_state["x"])          # the last iterate is there


# --------------------------------------------------------------------------- guesses, mesh, verify
def arrow_target(**kw):
    """The Example 7.3.4 arrow (range domain, 7.3.37) aimed at z_f = 0 at 300 ft."""
    from aerotraj.models import ARROW_7_3_4

    model = ARROW_7_3_4.model().with_independent("x_f")
    ocp = OptimalControlProblem(model, **kw)
    theta0 = ocp.variable("theta0", guess=0.12, lower=0.0, upper=0.5)
    ocp.span(0.0, 300.0)
    ocp.initial_state({"u": 210.0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": theta0})
    ocp.final("z_f", equals=0.0)
    return ocp


@pytest.fixture(scope="module")
def arrow_reference():
    from aerotraj.ocp.shooting import ShootingSolver

    return ShootingSolver(arrow_target(intervals=1, degree=1)).solve().variables["theta0"]


def test_default_guess_is_a_simulation_of_the_decision_guesses(arrow_reference):
    solver = arrow_target(intervals=6, degree=5).build()
    sol = solver.solve()                                       # no guess: CVODES flight at θ0 = 0.12
    assert sol.success, sol.message
    assert math.degrees(sol.variables["theta0"] - arrow_reference) == pytest.approx(0.0, abs=1e-7)
    assert sol.iterations <= 3                                 # the simulated states satisfy the dynamics


def test_trajectory_guess_and_user_mesh(arrow_reference):
    from aerotraj.simulate import simulate

    flight = simulate(arrow_target().model, {"u": 210.0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0,
                                             "theta": 0.125}, span=300.0)
    ocp = arrow_target(mesh=[0.0, 0.1, 0.25, 0.45, 0.7, 1.0], degree=5)
    sol = ocp.build().solve(guess=flight)
    assert sol.success, sol.message
    assert math.degrees(sol.variables["theta0"] - arrow_reference) == pytest.approx(0.0, abs=1e-6)
    np.testing.assert_allclose(sol.mesh, 300.0 * np.array([0.0, 0.1, 0.25, 0.45, 0.7, 1.0]))


def test_verify_resimulates_piecewise_constant_controls():
    # x'' = a with a constant per interval: collocation of degree 2 is exact, so CVODES agrees
    model = double_integrator()
    ocp, _ = rest_to_rest(model, N=10, degree=2, control_degree=0)
    ocp.minimize(integral=model["a"] ** 2)
    sol = ocp.build().solve(guess={"x": lambda t: t, "v": 1.0, "a": 0.0})
    check = sol.verify()
    assert check.max_residual < 1e-9 and max(check.state_errors.values()) < 1e-9
    assert set(check.final_residuals) == {"x", "v"}
    assert check.trajectory.final["x"] == pytest.approx(1.0, abs=1e-9)
