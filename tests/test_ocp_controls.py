"""Control parametrisation of the collocation NLP: piecewise-constant and piecewise-polynomial
controls (``OptimalControlProblem(control_degree=k, continuous_controls=...)``), against closed
forms: the brachistochrone (a cycloid, its path angle linear in time) and the minimum-energy
double integrator (u* = 6 − 12 t, J* = 12)."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

from aerotraj.model import Var, make_model
from aerotraj.ocp import ControlScheme, OptimalControlProblem, ProblemError
from aerotraj.ocp.guess import initial_guess

G = 9.81                                   # [m/s²]
END = (2.0, 1.0)                           # end point of the wire: 2 m across, 1 m down [m]


# --------------------------------------------------------------------------- brachistochrone
def bead():
    """A bead sliding without friction on a wire in a vertical plane (y downwards).

    ẋ = v cos θ, ẏ = v sin θ, v̇ = g sin θ, the control θ the path angle below the horizontal.
    """
    return make_model("bead on a wire", states=[Var("x", "m"), Var("y", "m", "depth"), Var("v", "m/s")],
                      controls=[Var("theta", "rad", "path angle below the horizontal")], parameters=[],
                      independent=Var("t", "s"),
                      build=lambda s: ({"x": s["v"] * ca.cos(s["theta"]), "y": s["v"] * ca.sin(s["theta"]),
                                        "v": G * ca.sin(s["theta"])}, [], []))


def cycloid(xf, yf):
    """The brachistochrone from rest at the origin to ``(xf, yf)``: the cycloid
    x = a (φ − sin φ), y = a (1 − cos φ) with φ = ω t, ω = √(g/a), through the end point.

    Returns ``(a, ω, T)``: the radius of the rolling circle, the rate of φ and the minimum
    time T = φ_f / ω, where φ_f solves (φ − sin φ) / (1 − cos φ) = xf / yf.
    """
    phi_f = brentq(lambda p: (p - math.sin(p)) / (1 - math.cos(p)) - xf / yf, 1e-6, 2 * math.pi - 1e-6,
                   xtol=1e-15, rtol=4 * np.finfo(float).eps)
    a = yf / (1 - math.cos(phi_f))
    omega = math.sqrt(G / a)
    return a, omega, phi_f / omega


A, OMEGA, T_STAR = cycloid(*END)


def brachistochrone(N=8, degree=3, tol=1e-12, **controls):
    ocp = OptimalControlProblem(bead(), intervals=N, degree=degree, **controls)
    T = ocp.variable("T", guess=1.0, lower=0.1, upper=5.0, unit="s")
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "y": 0.0, "v": 0.0})
    ocp.final("x", equals=END[0])
    ocp.final("y", equals=END[1])
    ocp.bound("theta", lower=-math.pi / 2, upper=math.pi / 2)      # θ is an angle: no turns of 2π
    ocp.minimize(terminal=T)
    sol = ocp.build(tol=tol).solve(guess={"x": lambda t: END[0] * t, "y": lambda t: END[1] * t,
                                          "v": lambda t: 3.0 * t, "theta": 0.5})
    assert sol.success, sol.message
    return sol


CONTROLS = {"constant": dict(control_degree=0), "linear": dict(control_degree=1),
            "linear, continuous": dict(control_degree=1, continuous_controls=True),
            "quadratic, continuous": dict(control_degree=2, continuous_controls=True)}


@pytest.fixture(scope="module")
def bead_solutions():
    return {name: brachistochrone(**kw) for name, kw in CONTROLS.items()}


def test_brachistochrone_time_is_far_more_accurate_with_polynomial_controls(bead_solutions):
    # the closed form itself: the end point is on the cycloid, the bottom (φ = π) passed
    assert A * (OMEGA * T_STAR - math.sin(OMEGA * T_STAR)) == pytest.approx(END[0], abs=1e-13)
    assert A * (1 - math.cos(OMEGA * T_STAR)) == pytest.approx(END[1], abs=1e-13)
    assert OMEGA * T_STAR > math.pi
    errors = {name: abs(sol.variables["T"] - T_STAR) for name, sol in bead_solutions.items()}
    # piecewise-constant θ (8 intervals): second order, T off by 1.6e-3 s
    assert 1e-3 < errors["constant"] < 3e-3
    for name in ("linear", "linear, continuous", "quadratic, continuous"):
        # the optimal θ = π/2 − ω t / 2 is linear: the states' collocation error alone, 4.4e-10 s
        assert errors[name] < 2e-9, name
        assert errors["constant"] / errors[name] > 1e5, name


def test_brachistochrone_follows_the_cycloid(bead_solutions):
    for name, sol in bead_solutions.items():
        t = sol.values("t")
        theta = math.pi / 2 - OMEGA * t / 2
        mesh = sol.mesh
        at_mesh = [sol.trajectory.at(s) for s in mesh]
        x_mesh = np.array([p["x"] for p in at_mesh])
        y_mesh = np.array([p["y"] for p in at_mesh])
        if name == "constant":
            # a step function against a linear θ: off by up to ω h / 4 at the interval ends
            h = T_STAR / 8
            assert np.max(np.abs(sol.values("theta") - theta)) < 1.2 * OMEGA * h / 4
            assert np.max(np.abs(x_mesh - A * (OMEGA * mesh - np.sin(OMEGA * mesh)))) < 1e-2
            continue
        # at the mesh points (3e-9 m at Ipopt's tol 1e-13; θ is ill determined while v ≈ 0, and the
        # tolerance 1e-12 leaves 2e-8 m)
        np.testing.assert_allclose(x_mesh, A * (OMEGA * mesh - np.sin(OMEGA * mesh)), atol=5e-8, err_msg=name)
        np.testing.assert_allclose(y_mesh, A * (1 - np.cos(OMEGA * mesh)), atol=5e-8, err_msg=name)
        # at every mesh and collocation point (stage order d + 1 = 4 between the mesh points: 1e-5 m)
        np.testing.assert_allclose(sol.values("x"), A * (OMEGA * t - np.sin(OMEGA * t)), atol=3e-5, err_msg=name)
        np.testing.assert_allclose(sol.values("y"), A * (1 - np.cos(OMEGA * t)), atol=3e-5, err_msg=name)
        np.testing.assert_allclose(sol.values("theta"), theta, atol=1e-5, err_msg=name)
        # the control polynomial between the points too
        s = np.linspace(0.0, sol.end, 97)
        np.testing.assert_allclose(sol.control_at(s)["theta"], math.pi / 2 - OMEGA * s / 2, atol=1e-5, err_msg=name)


def test_brachistochrone_time_converges_with_the_order_of_the_collocation():
    # Legendre degree 3: order 2d = 6 at the mesh points once θ is represented exactly
    coarse, fine = (abs(brachistochrone(N=N, control_degree=1).variables["T"] - T_STAR) for N in (4, 8))
    assert coarse / fine > 40                                            # 2^6 = 64
    coarse, fine = (abs(brachistochrone(N=N, control_degree=0).variables["T"] - T_STAR) for N in (4, 8))
    assert 3 < coarse / fine < 5                                         # piecewise constant: 2^2


# --------------------------------------------------------------------------- double integrator
def double_integrator():
    """ẍ = u: position x [m], speed v [m/s], acceleration u [m/s²]."""
    return make_model("double integrator", states=[Var("x", "m"), Var("v", "m/s")], controls=[Var("u", "m/s^2")],
                      parameters=[], independent=Var("t", "s"),
                      build=lambda s: ({"x": s["v"], "v": s["u"]}, [], []))


def minimum_energy(N=8, **kw):
    """min ∫ u² dt, x(0) = v(0) = 0, x(1) = 1, v(1) = 0: u* = 6 − 12 t, J* = 12."""
    model = double_integrator()
    ocp = OptimalControlProblem(model, intervals=N, **kw)
    ocp.span(0.0, 1.0)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=1.0)
    ocp.final("v", equals=0.0)
    ocp.minimize(integral=model["u"] ** 2)
    return ocp


def collocation_points(sol):
    """Values of t at the collocation points (the mesh points left out)."""
    d = sol.solver.problem.scheme.degree
    pts = sol.solver.points(sol.start, sol.end)
    inner = np.ones(pts.size, dtype=bool)
    inner[::d + 1] = False
    return pts[inner], inner


@pytest.mark.parametrize("points", ["legendre", "radau"])
@pytest.mark.parametrize("degree, control_degree", [(2, 1), (3, 1), (3, 2)])
@pytest.mark.parametrize("continuous", [False, True])
def test_minimum_energy_is_exact_with_polynomial_controls(points, degree, control_degree, continuous):
    ocp = minimum_energy(degree=degree, points=points, control_degree=control_degree, continuous_controls=continuous)
    sol = ocp.build(tol=1e-12).solve(guess={"x": lambda t: t, "v": 1.0, "u": 0.0})
    assert sol.success, sol.message
    assert sol.objective == pytest.approx(12.0, abs=1e-10)
    t_col, inner = collocation_points(sol)
    u_cols = sol.solver.controls_at_columns(sol._U)[0]
    np.testing.assert_allclose(u_cols[inner], 6 - 12 * t_col, atol=1e-10)
    # the control points themselves, the control polynomials and the trajectory's interpolant
    np.testing.assert_allclose(sol.controls["u"], 6 - 12 * sol.control_points, atol=1e-10)
    assert sol.controls["u"].size == 8 * control_degree + 1 if continuous else 8 * (control_degree + 1)
    s = np.linspace(0.0, 1.0, 41)
    np.testing.assert_allclose(sol.control_at(s)["u"], 6 - 12 * s, atol=1e-10)
    np.testing.assert_allclose(sol.values("u"), 6 - 12 * sol.values("t"), atol=1e-10)
    for t in (0.13, 0.5, 0.77):
        at = sol.trajectory.at(t)
        assert at["u"] == pytest.approx(6 - 12 * t, abs=1e-10)
        assert at["v"] == pytest.approx(6 * t - 6 * t**2, abs=1e-10)
        if degree >= 3:                                    # x = 3t² − 2t³ is a cubic
            assert at["x"] == pytest.approx(3 * t**2 - 2 * t**3, abs=1e-10)
    dense = sol.resample(21)
    np.testing.assert_allclose(dense["u"], 6 - 12 * dense.grid, atol=1e-10)
    np.testing.assert_allclose(dense["v"], 6 * dense.grid - 6 * dense.grid**2, atol=1e-10)
    if degree >= 3:
        np.testing.assert_allclose(dense["x"], 3 * dense.grid**2 - 2 * dense.grid**3, atol=1e-10)


def test_piecewise_constant_controls_keep_their_discrete_optimum():
    # the step function of the same problem: a_k = (6 − 12 t_k)/(1 − h²), cost 12/(1 − h²)
    sol = minimum_energy(degree=3, control_degree=0).build(tol=1e-12).solve(guess={"x": lambda t: t, "v": 1.0,
                                                                                   "u": 0.0})
    h = 1 / 8
    assert sol.objective == pytest.approx(12 / (1 - h**2), rel=1e-10)
    np.testing.assert_allclose(sol.control_points, np.arange(8) * h + h / 2, atol=1e-15)
    np.testing.assert_allclose(sol.control_at([0.0, 0.01, 0.124, 0.125])["u"],
                               np.repeat(sol.controls["u"][:2], [3, 1]), atol=0)


def test_control_of_the_collocation_degree_is_fixed_at_the_collocation_points():
    # k = d: one coefficient more than collocation points; still J = 12 and u* at the collocation points
    sol = minimum_energy(degree=3, control_degree=3).build(tol=1e-12).solve(
        guess={"x": lambda t: t, "v": 1.0, "u": 0.0})
    assert sol.success, sol.message
    assert sol.objective == pytest.approx(12.0, abs=1e-10)
    t_col, inner = collocation_points(sol)
    np.testing.assert_allclose(sol.solver.controls_at_columns(sol._U)[0][inner], 6 - 12 * t_col, atol=1e-7)
    # continuous, with the initial control given, the polynomials are unique: u* everywhere
    ocp = minimum_energy(degree=3, control_degree=3, continuous_controls=True)
    ocp.initial("u", equals=6.0)
    sol = ocp.build(tol=1e-12).solve(guess={"x": lambda t: t, "v": 1.0, "u": 0.0})
    s = np.linspace(0.0, 1.0, 41)
    assert sol.objective == pytest.approx(12.0, abs=1e-10)
    np.testing.assert_allclose(sol.control_at(s)["u"], 6 - 12 * s, atol=1e-10)


# --------------------------------------------------------------------------- verify
@pytest.mark.parametrize("name", ["linear", "linear, continuous", "quadratic, continuous"])
def test_verify_resimulates_the_control_polynomials(bead_solutions, name):
    sol = bead_solutions[name]
    check = sol.verify()
    # CVODES under the same piecewise-polynomial θ(t), restarted at every mesh point, ends on the
    # target and on the collocation states to the collocation's own error (3e-9 m)
    assert check.max_residual < 1e-8, check.final_residuals
    assert max(check.state_errors.values()) < 1e-8, check.state_errors
    assert check.trajectory.meta["runs"] == 8
    assert check.trajectory.names == ("t", "x", "y", "v", "theta")                  # the model's signals
    np.testing.assert_allclose(check.trajectory["theta"], sol.control_at(sol.mesh)["theta"], atol=1e-14)
    # piecewise-constant θ re-simulates just as well (its own, coarser, trajectory)
    assert max(bead_solutions["constant"].verify().state_errors.values()) < 1e-8


def bang_bang(intervals=20, degree=3, control_degree=1):
    """min T with |u| <= 1 from rest to rest over 1 m: u = +1 then −1, T = 2 s."""
    ocp = OptimalControlProblem(double_integrator(), intervals=intervals, degree=degree,
                                control_degree=control_degree)
    T = ocp.variable("T", guess=3.0, lower=0.1, upper=10.0)
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=1.0)
    ocp.final("v", equals=0.0)
    ocp.bound("u", lower=-1.0, upper=1.0)
    ocp.minimize(terminal=T)
    return ocp


def test_verify_follows_jumps_of_discontinuous_polynomial_controls():
    # the switch at T/2 = 1 s on a mesh point; linear controls bounded at their control points hold ±1
    # exactly, the states are quadratic, so collocation and CVODES agree to the integrator's tolerance
    # across the jump
    solver = bang_bang().build(tol=1e-12)
    assert np.all(solver.lbx[-40:] == -1.0) and np.all(solver.ubx[-40:] == 1.0)   # at all 40 control points
    sol = solver.solve(guess={"x": lambda t: t / 3, "v": 0.3, "u": 0.0})
    assert sol.success, sol.message
    assert sol.variables["T"] == pytest.approx(2.0, abs=1e-7)
    np.testing.assert_allclose(sol.controls["u"], [1.0] * 20 + [-1.0] * 20, atol=1e-6)
    assert sol.control_at(1.0)["u"][0] == pytest.approx(-1.0, abs=1e-6)       # right-continuous at the jump
    check = sol.verify()
    assert check.max_residual < 1e-8 and max(check.state_errors.values()) < 1e-8


def test_path_bound_on_a_control_expression_holds_at_the_collocation_points():
    # |u|² <= 36 on the minimum-energy problem with quadratic controls: the bound is active at t = 0
    # and 1 only (u* = ±6 there), so the optimum is u* itself; the rows are at every point
    ocp = minimum_energy(degree=3, control_degree=2)
    model = ocp.model
    ocp.bound(model["u"] ** 2, upper=36.0 + 1e-9)
    solver = ocp.build(tol=1e-12)
    # rows: collocation N·d·n_x, continuity N·n_x, the bound at every mesh and collocation
    # point N·(d + 1) + 1, the four boundary conditions
    N, d, n_x = 8, 3, 2
    assert solver.n_constraints == N * d * n_x + N * n_x + (N * (d + 1) + 1) + 4
    sol = solver.solve(guess={"x": lambda t: t, "v": 1.0, "u": 0.0})
    assert sol.success, sol.message
    assert sol.objective == pytest.approx(12.0, abs=1e-8)
    assert np.max(sol.values("u") ** 2) <= 36.0 + 2e-9


# --------------------------------------------------------------------------- guesses, layout, derivatives
def test_guesses_are_sampled_at_the_control_points():
    solver = minimum_energy(N=4, degree=3, control_degree=2).build()
    p = solver.parameter_vector({})
    _, Z, U = solver.unpack(initial_guess(solver, {"x": lambda t: t, "v": 1.0, "u": lambda t: 6 - 12 * t}, p))
    cp = solver.control_points(0.0, 1.0)
    np.testing.assert_allclose(cp[:3], [0.0, 0.125, 0.25])
    np.testing.assert_allclose(U[0], 6 - 12 * cp)
    # from the optimum itself, one iteration: the guess is already the answer
    sol = solver.solve(guess={"x": lambda t: 3 * t**2 - 2 * t**3, "v": lambda t: 6 * t - 6 * t**2,
                              "u": lambda t: 6 - 12 * t})
    assert sol.success and sol.iterations <= 1
    # a piecewise-constant solution's trajectory guesses the polynomial problem, and the reverse
    constant = minimum_energy(N=4, degree=3, control_degree=0).build().solve(
        guess={"x": lambda t: t, "v": 1.0, "u": 0.0})
    again = solver.solve(guess=constant)
    assert again.success and again.objective == pytest.approx(12.0, abs=1e-9)
    assert constant.solver.solve(guess=again).success


def test_variable_names_say_the_control_point():
    solver = minimum_energy(N=4, degree=3, control_degree=2, continuous_controls=True).build()
    assert solver.n_variables == 2 * (4 * 4 + 1) + (4 * 2 + 1)
    assert solver.variable_name(solver.n_variables - 1) == "control u at control point 8 of 9"
    assert minimum_energy(N=4, control_degree=0).build().variable_name(2 * 17 + 3) == "control u in interval 3"
    assert "controls of degree 2" in repr(solver.problem)


@pytest.mark.parametrize("points, control_degree, continuous", [("legendre", 1, False), ("radau", 2, True),
                                                                ("legendre", 3, True)])
def test_assembled_derivatives_with_polynomial_controls_equal_casadi_ad(points, control_degree, continuous):
    model = double_integrator()
    ocp = OptimalControlProblem(model, intervals=3, degree=3, points=points, control_degree=control_degree,
                                continuous_controls=continuous)
    T = ocp.variable("T", guess=2.0, lower=0.1, upper=5.0)
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.initial(model["u"] * T, upper=3.0)
    ocp.final("x", equals=1.0)
    ocp.final(model["v"] * model["u"], upper=0.5)
    ocp.bound(model["v"] * model["u"] ** 2, upper=3.0)
    ocp.minimize(terminal=T**2, integral=model["u"] ** 4 * model["t"] + model["x"] * model["u"])
    solver = ocp.build()
    nlp, derivs = solver.core.nlp, solver.core.derivatives
    w, p = nlp["x"], nlp["p"]
    lam, sigma = ca.MX.sym("lam", nlp["g"].numel()), ca.MX.sym("sigma")
    ref_J = ca.Function("J", [w, p], [ca.jacobian(nlp["g"], w)])
    ref_G = ca.Function("G", [w, p], [ca.gradient(nlp["f"], w)])
    ref_H = ca.Function("H", [w, p, sigma, lam],
                        [ca.triu(ca.hessian(sigma * nlp["f"] + ca.dot(lam, nlp["g"]), w)[0])])
    rng = np.random.default_rng(2)
    wv, pv, lv = rng.uniform(0.2, 1.5, w.numel()), solver.parameter_vector({}), rng.uniform(-1, 1, lam.numel())
    np.testing.assert_allclose(np.array(derivs["jac_g"](wv, pv)[1]), np.array(ca.densify(ref_J(wv, pv))), atol=1e-12)
    np.testing.assert_allclose(np.array(derivs["grad_f"](wv, pv)[1]), np.array(ref_G(wv, pv)), atol=1e-12)
    np.testing.assert_allclose(np.array(ca.densify(derivs["hess_lag"](wv, pv, 0.7, lv))),
                               np.array(ca.densify(ref_H(wv, pv, 0.7, lv))), atol=1e-11)


def test_integral_cost_uses_the_control_polynomial_at_the_collocation_points():
    # with u = 6 − 12 t given at the control points, the NLP's cost is ∫ u² = 12 for every degree ≥ 1
    for k in (1, 2, 3):
        solver = minimum_energy(N=5, degree=3, control_degree=k).build()
        p = solver.parameter_vector({})
        w = initial_guess(solver, {"x": 0.0, "v": 0.0, "u": lambda t: 6 - 12 * t}, p)
        f = float(solver.core.derivatives["grad_f"](w, p)[0])
        assert f == pytest.approx(12.0, abs=1e-12), k


# --------------------------------------------------------------------------- the scheme and its errors
@pytest.mark.parametrize("degree", [0, 1, 2, 3, 5, 9])
def test_control_scheme_nodes_and_layout(degree):
    s = ControlScheme(degree)
    assert s.nodes.size == degree + 1 and np.all(np.diff(s.nodes) > 0)
    if degree:
        assert s.nodes[0] == 0.0 and s.nodes[-1] == 1.0
        np.testing.assert_allclose(s.nodes, 1 - s.nodes[::-1], atol=1e-15)          # symmetric
        if degree >= 2:                                                           # roots of P_k'
            inner = 2 * s.nodes[1:-1] - 1
            np.testing.assert_allclose(np.polynomial.legendre.Legendre.basis(degree).deriv()(inner), 0, atol=1e-12)
    else:
        assert s.nodes.tolist() == [0.5]
    tau = np.linspace(0, 1, 7)
    for q in range(degree + 1):                                                   # exact on degree <= k
        np.testing.assert_allclose(s.basis_matrix(tau) @ s.nodes**q, tau**q, atol=1e-12)
    mesh = np.array([0.0, 0.2, 0.5, 1.0])
    assert s.count(3) == 3 * (degree + 1) and s.columns(3).shape == (degree + 1, 3)
    np.testing.assert_allclose(s.fractions(mesh), (mesh[:-1, None] + np.diff(mesh)[:, None] * s.nodes).ravel())
    if degree:
        c = ControlScheme(degree, continuous=True)
        assert c.count(3) == 3 * degree + 1
        assert c.columns(3)[-1, 0] == c.columns(3)[0, 1]                          # shared at the mesh point
        np.testing.assert_allclose(c.fractions(mesh)[::degree], mesh)


@pytest.mark.parametrize("kw, match", [
    (dict(control_degree=4), "control_degree must be an integer from 0 .* collocation degree 3, got 4"),
    (dict(control_degree=-1), "control_degree .* got -1"),
    (dict(control_degree=1.0), "control_degree .* got 1.0"),
    (dict(control_degree=True), "control_degree .* got True"),
    (dict(control_degree=0, continuous_controls=True), "continuous_controls=True needs control_degree >= 1"),
    (dict(control_degree=1, continuous_controls="yes"), "continuous_controls must be True or False"),
])
def test_bad_control_parametrisation_names_the_field(kw, match):
    with pytest.raises(ProblemError, match=match):
        OptimalControlProblem(double_integrator(), degree=3, **kw)


def test_bad_control_scheme_names_the_field():
    with pytest.raises(ValueError, match="degree must be an integer from 0 to 9"):
        ControlScheme(10)
    with pytest.raises(ValueError, match="continuous controls need a degree of at least 1"):
        ControlScheme(0, continuous=True)
