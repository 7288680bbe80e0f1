"""Newton's method on the collocation equations of a square problem (the bow elevation):
the same answer as Ipopt and as CVODES shooting, the choice of solver, the fallback to
Ipopt (not square, root outside the bounds, no convergence), and the shooting reference's
sensitivities."""

import math

import numpy as np
import pytest

from aerotraj.model import Var, make_model
from aerotraj.ocp import OptimalControlProblem, ProblemError, ShootingSolver
from aerotraj.launch import ProjectileLaunch

R100 = 300.0                                          # 100 yd [ft]


@pytest.fixture
def launch():
    return ProjectileLaunch()                         # fresh: no test sees another's built solvers


@pytest.fixture(scope="module")
def reference():
    """An independent scipy root on the 100-yd target (tests/arrow_reference.py: solve_ivp
    flights of 7.3.35 at rtol 1e-12, brentq on θ0)."""
    import arrow_reference
    return arrow_reference.elevation(R100)


def first_solve(launch, solver, R=R100, method="ipopt"):
    theta_g = launch.vacuum_elevation(R, 210.0, 32.174, "low")
    return solver.solve({"R": R}, guess=launch.vacuum_guess(theta_g, 210.0), solver=method)


def degrees(a, b):
    return abs(math.degrees(a - b))


def test_bow_target_is_square_and_the_optimisations_are_not(launch):
    assert launch.solver("target").square and launch.solver("target").square_reason == ""
    assert launch.solver("target_time").square                   # θ0 and T, x_f(T) = R and z_f(T) = −H
    for kind, reason in (("max_range", "it has 583 equality constraints for 584 variables; it has an objective"),
                         ("max_height", "it has 222 equality constraints for 223 variables; it has an objective")):
        solver = launch.solver(kind)
        assert not solver.square and solver.square_reason == reason


def test_newton_warm_resolve_equals_ipopt_and_shooting(launch, reference):
    solver = launch.statement("target").build()
    ipopt = first_solve(launch, solver)
    assert ipopt.method == "ipopt"
    for R in (330.0, 270.0, R100):                              # warm starts for new ranges
        newton = solver.solve({"R": R}, start=ipopt, solver="newton")
        assert newton.success and newton.method == "newton", newton.message
        assert newton.message.startswith("Newton") and newton.stats["solver"] == "newton"
        assert newton.iterations <= 5 and newton.stats["residual"] < 1e-12
        ipopt = solver.solve({"R": R}, start=newton, solver="ipopt")   # warm from Newton's point: no step
        assert ipopt.success and ipopt.method == "ipopt" and ipopt.iterations == 0, ipopt.message
        assert degrees(newton.variables["theta0"], ipopt.variables["theta0"]) < 1e-9
    assert degrees(newton.variables["theta0"], reference) < 1e-7              # the 6 × 5 mesh's own error
    # and Ipopt's warm re-solve of the same range from the previous answer
    other = solver.solve({"R": 330.0}, start=ipopt, solver="newton")
    again = solver.solve({"R": R100}, start=other, solver="ipopt")
    assert again.iterations >= 1 and degrees(again.variables["theta0"], newton.variables["theta0"]) < 1e-9


def test_newton_from_the_vacuum_guess_equals_ipopt_and_on_a_fine_mesh_shooting(reference):
    fine = ProjectileLaunch(intervals=12)                       # error of the 12 × 5 mesh ~ 1e-12°
    solver = fine.statement("target").build()
    newton, ipopt = first_solve(fine, solver, method="newton"), first_solve(fine, solver, method="ipopt")
    assert newton.method == "newton" and ipopt.method == "ipopt", (newton.message, ipopt.message)
    assert degrees(newton.variables["theta0"], ipopt.variables["theta0"]) < 1e-9
    assert degrees(newton.variables["theta0"], reference) < 1e-9
    check = newton.verify()                                     # re-simulated: the arrow hits the target
    assert abs(check.final_residuals["height"]) < 1e-8


def test_newton_on_the_time_domain_problem_with_two_decisions(launch):
    solver = launch.solver("target_time")
    guess = {**launch.vacuum_guess(0.12, 210.0, along="t"), "T": 1.5}
    bounds = {"theta0": (0.0, 0.5)}
    newton = solver.solve({"R": R100}, guess=guess, bounds=bounds, solver="newton")
    ipopt = solver.solve({"R": R100}, guess=guess, bounds=bounds, solver="ipopt")
    assert newton.method == "newton" and newton.success, newton.message
    for name, unit in (("theta0", math.degrees(1.0)), ("T", 1.0)):
        assert abs(newton.variables[name] - ipopt.variables[name]) * unit < 1e-9


def test_auto_uses_ipopt_from_a_guess_and_newton_for_warm_resolves(launch):
    solver = launch.statement("target").build(solver="auto")
    assert solver.default_solver == "auto"
    first = first_solve(launch, solver, method=None)
    assert first.method == "ipopt"
    warm = solver.solve({"R": 320.0}, start=first)
    assert warm.method == "newton" and warm.success
    assert warm.trajectory.meta["solver"] == "newton (direct collocation)"
    assert solver.solve({"R": 320.0}, start=first, solver="ipopt").method == "ipopt"
    assert solver.solve({"R": 320.0}, guess=launch.vacuum_guess(0.1, 210.0)).method == "ipopt"   # a guess: cold


def test_root_outside_the_bounds_falls_back_to_ipopt(launch):
    solver = launch.statement("target").build()
    first_solve(launch, solver)
    sol = solver.solve({"R": R100}, bounds={"theta0": (0.0, 0.1)}, solver="newton")   # the root is 0.1255
    assert sol.method == "ipopt" and not sol.success
    assert "Newton failed: the root lies outside the bounds: theta0 = 0.1255" in sol.message
    assert "solved by Ipopt from the same start" in sol.message
    assert sol.stats["newton"]["solver"] == "newton" and not sol.stats["newton"]["success"]


def test_newton_that_cannot_converge_falls_back_to_ipopt(launch, reference):
    solver = launch.statement("target").build(newton_tol=1e-30)      # below rounding: never met
    sol = first_solve(launch, solver, method="newton")
    assert sol.method == "ipopt" and sol.success, sol.message
    assert "Newton failed" in sol.message and "largest scaled residual" in sol.message
    assert degrees(sol.variables["theta0"], reference) < 1e-7


def test_newton_does_not_apply_to_an_optimisation():
    model = make_model("double integrator", states=[Var("x", "m"), Var("v", "m/s")], controls=[Var("a", "m/s^2")],
                       parameters=[], independent=Var("t", "s"), build=lambda s: ({"x": s["v"], "v": s["a"]}, [], []))
    ocp = OptimalControlProblem(model, intervals=10, degree=2, control_degree=0)
    ocp.span(0.0, 1.0)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=1.0)
    ocp.final("v", equals=0.0)
    ocp.minimize(integral=model["a"] ** 2)
    solver = ocp.build()
    reason = "it has 64 equality constraints for 72 variables; it has an objective"   # 10 controls
    assert not solver.square and solver.square_reason == reason
    sol = solver.solve(guess={"x": lambda t: t, "v": 1.0, "a": 0.0}, solver="newton")
    assert sol.success and sol.method == "ipopt"
    assert f"Newton does not apply: {reason}; solved by Ipopt" in sol.message
    ocp.bound("v", upper=2.0)
    ocp.bound(model["v"] * model["a"], upper=10.0)                    # a path constraint: inequalities
    assert "inequalities" in ocp.build().square_reason
    with pytest.raises(ProblemError, match="solver must be one of"):
        solver.solve(solver="kinsol")
    with pytest.raises(ProblemError, match="solver must be one of"):
        ocp.build(solver="fast")


def test_solution_values_and_final_match_the_trajectory(launch):
    solver = launch.statement("target").build()
    sol = first_solve(launch, solver)
    traj = sol.trajectory
    for name in ("x_f", "u", "z_f", "alpha", "V"):
        np.testing.assert_array_equal(sol.values(name), traj[name])
    assert sol.final == traj.final
    with pytest.raises(KeyError, match="unknown signal"):
        sol.values("speed")


def test_launch_resolve_defaults_to_newton_and_agrees_with_ipopt(launch):
    first = launch.elevation(R100)
    assert first.solution.method == "newton"          # auto: Newton from the vacuum guess (Ipopt if it fails)
    newton = launch.resolve(315.0, height=0.5, start=first)
    ipopt = launch.resolve(315.0, height=0.5, solver="ipopt", start=first)
    assert newton.solution.method == "newton" and "Newton" in newton.message
    assert ipopt.solution.method == "ipopt" and "Ipopt" in ipopt.message
    # both start from `first` (no hidden warm start): Newton converges to a residual of 1e-12, Ipopt stops at
    # its tol 1e-8, a few 1e-9° from that root
    assert degrees(newton.elevation, ipopt.elevation) < 1e-8
    assert newton.time_of_flight == pytest.approx(ipopt.time_of_flight, abs=1e-9)
    assert ProjectileLaunch(solver="ipopt").default_solver == "ipopt"
    with pytest.raises(ProblemError, match="solver must be one of"):
        ProjectileLaunch(solver="fast")
    with pytest.raises(ProblemError, match="solver must be one of"):
        launch.resolve(R100, solver="fast", start=first)


def test_launch_elevation_with_newton_on_both_arcs(launch):
    """The same root of the collocation equations: Newton's to 1e-12, Ipopt's at a tolerance to match
    (at its default 1e-8 Ipopt stops 3e-9° short on the high arc, a step earlier)."""
    tight = ProjectileLaunch(ipopt={"tol": 1e-12})
    for arc in ("low", "high"):
        newton = launch.elevation(R100, arc=arc, solver="newton")
        ipopt = tight.elevation(R100, arc=arc, solver="ipopt")
        assert newton.success and newton.solution.method == "newton", newton.message
        assert degrees(newton.elevation, ipopt.elevation) < 1e-9


# --------------------------------------------------------------------------- shooting reference
def test_shooting_sensitivities_equal_finite_differences(launch):
    shooter = ShootingSolver(launch.statement("target_time"))
    P = np.array([0.3, 4.0])                                     # θ0 [rad], T [s]: dr/dT needs ∂L/∂θ
    D = np.array([float(shooter.problem.parameters[n][2]) for n in shooter.parameter_names])
    _, J, _ = shooter._evaluate(P, D)
    h = 1e-6
    for j in range(2):
        dP = np.zeros(2)
        dP[j] = h
        fd = (shooter._evaluate(P + dP, D)[0] - shooter._evaluate(P - dP, D)[0]) / (2 * h)
        np.testing.assert_allclose(J[:, j], fd, rtol=1e-6, atol=1e-6)


def test_shooting_converges_quadratically_in_few_flights(launch, reference):
    res = ShootingSolver(launch.statement("target")).solve({"R": R100}, guess={"theta0": 0.12})
    assert res.success and res.iterations <= 3 and res.flights == res.iterations + 1, res.message
    assert abs(res.residuals["height"]) < 1e-8 and degrees(res.variables["theta0"], reference) < 1e-9
    far = ShootingSolver(launch.statement("target"), rtol=1e-10, atol=1e-10).solve(
        {"R": R100}, guess={"theta0": 0.5})
    assert far.success and degrees(far.variables["theta0"], reference) < 1e-8, far.message
