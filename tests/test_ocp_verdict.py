"""When a solve is a success: judged in natural units against each condition's own size, never
on Ipopt's word alone (issue 18), and the clear errors of bad statements around it."""

import math

import pytest

from aerotraj.model import Var, make_model
from aerotraj.ocp import MultiPhaseProblem, OptimalControlProblem, ProblemError


def double_integrator():
    return make_model("double integrator", states=[Var("x", "m"), Var("v", "m/s")], controls=[Var("u", "m/s^2")],
                      parameters=[], independent=Var("t", "s"),
                      build=lambda s: ({"x": s["v"], "v": s["u"]}, [], []))


def rest_to_rest(target, *, parameter=False, intervals=10, power=2):
    """x'' = u from rest at 0 to rest at ``target`` in 1 s, min ∫u²: J* = 12 target² (u* = target (6 − 12 t))."""
    ocp = OptimalControlProblem(double_integrator(), intervals=intervals)
    ocp.span(0.0, 1.0)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=ocp.parameter("X", target) if parameter else target)
    ocp.final("v", equals=0.0)
    ocp.minimize(integral=ocp["u"] ** power)
    return ocp


@pytest.mark.parametrize("parameter", [False, True])
def test_a_tiny_final_condition_is_not_met_by_zero(parameter):
    ocp = rest_to_rest(1e-9, parameter=parameter)
    sol = ocp.build().solve()
    if sol.success:                                  # then it must really be met, to its own size
        assert sol.final["x"] == pytest.approx(1e-9, rel=1e-6)
    else:
        assert "missed" in sol.message and "'x'" in sol.message, sol.message


def test_a_tiny_target_is_reached_with_a_scale_of_its_size():
    ocp = rest_to_rest(1e-9)
    ocp.scale("x", 1e-9)
    ocp.scale("v", 1e-9)
    ocp.scale("u", 1e-8)
    sol = ocp.build().solve()
    assert sol.success, sol.message
    assert sol.final["x"] == pytest.approx(1e-9, rel=1e-6)
    assert sol.objective == pytest.approx(12e-18, rel=1e-6)           # closed form 12 X²


@pytest.mark.parametrize("value", [1e300, 1e-300])
def test_an_absurd_scale_is_refused(value):
    ocp = rest_to_rest(1.0)
    with pytest.raises(ProblemError, match=r"scale of 'x'.*typical magnitude"):
        ocp.scale("x", value)


def test_the_iteration_cap_is_named_with_the_way_to_raise_it():
    ocp = rest_to_rest(1.0, power=4)                     # no longer a QP: Ipopt needs several iterations
    sol = ocp.build(ipopt={"max_iter": 1}).solve()
    assert not sol.success
    assert sol.status == "Maximum_Iterations_Exceeded"
    assert "cap of 1 iterations" in sol.message and "max_iter" in sol.message, sol.message


def test_feasible_point_found_beyond_the_maximum_range_is_no_success():
    """Ipopt's restoration phase ends at Feasible_Point_Found for a target 0.008 yd beyond the
    maximum range of the arrow (288.7217 yd): not an answer."""
    from aerotraj.launch import ProjectileLaunch

    res = ProjectileLaunch().elevation(288.73 * 3.0, arc="low")
    assert not res.success
    assert "beyond the maximum range" in res.message


def two_phases():
    mp = MultiPhaseProblem()
    for name in ("a", "b"):
        ph = mp.phase(name, double_integrator(), intervals=4)
        ph.span(0.0 if name == "a" else 1.0, 1.0 if name == "a" else 2.0)
    return mp


@pytest.mark.parametrize("kw, words", [({"equals": math.nan}, "NaN"), ({"lower": math.inf}, "admits no value"),
                                       ({"upper": -math.inf}, "admits no value"),
                                       ({"equals": math.inf}, "no value to reach"),
                                       ({"lower": "x"}, "must be a number")])
def test_bad_link_bounds_are_refused_clearly(kw, words):
    mp = two_phases()
    with pytest.raises(ProblemError, match=words):
        mp.link("a", "b", expr=lambda end, start: start["x"] - end["x"], **kw)


def test_verify_on_a_failed_solve_is_a_clear_error():
    from aerotraj.ocp import NotSolvedError

    sol = rest_to_rest(1.0, power=4).build(ipopt={"max_iter": 1}).solve()
    assert not sol.success
    with pytest.raises(NotSolvedError, match="this solve failed: Ipopt failed: Maximum_Iterations_Exceeded"):
        sol.verify()


def test_multipliers_are_reported_in_natural_units():
    """Rest to rest over x = X in time T ≤ 1, min ∫u²: J*(X, T) = 12 X² / T³ (closed form), so at the
    active bound T = 1 the bound multiplier is -∂J/∂T = 36 X² and the final condition's multiplier
    is -∂J/∂X = -24 X (Ipopt's sign: ∇f + Jᵀλ_g + λ_x = 0). T and x have scales far from 1."""
    X = 3.0
    ocp = OptimalControlProblem(double_integrator(), intervals=6)
    T = ocp.variable("T", guess=0.8, lower=0.1, upper=1.0, unit="s")
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "v": 0.0})
    ocp.final("x", equals=X)
    ocp.final("v", equals=0.0)
    ocp.scale("T", 10.0)
    ocp.minimize(integral=ocp["u"] ** 2)
    solver = ocp.build(tol=1e-12)
    sol = solver.solve()
    assert sol.success, sol.message
    assert sol.variables["T"] == pytest.approx(1.0, abs=1e-6)             # Ipopt relaxes bounds by 1e-8
    assert sol.objective == pytest.approx(12 * X ** 2, rel=1e-6)
    assert sol.nlp["lam_x"][0] == pytest.approx(36 * X ** 2, rel=1e-6)
    row = solver.condition_rows()[len(ocp.initial_conditions)]              # the final condition on x
    assert sol.nlp["lam_g"][row] == pytest.approx(-24 * X, rel=1e-6)


def test_an_inequality_final_condition_met_inside_its_bounds_has_no_miss():
    """x(1) in [0.5, 2] while the optimum (min ∫(u - 1)², x' = u from 0) ends at x(1) = 1, inside:
    the re-simulated miss is 0, not the distance to a bound."""
    model = make_model("integrator", states=[Var("x", "m")], controls=[Var("u", "m/s")], parameters=[],
                       independent=Var("t", "s"), build=lambda s: ({"x": s["u"]}, [], []))
    ocp = OptimalControlProblem(model, intervals=4)
    ocp.span(0.0, 1.0)
    ocp.initial_state({"x": 0.0})
    ocp.final("x", lower=0.5, upper=2.0)
    ocp.minimize(integral=(ocp["u"] - 1.0) ** 2)
    sol = ocp.build().solve()
    assert sol.success and sol.final["x"] == pytest.approx(1.0, abs=1e-7)
    assert sol.verify().final_residuals["x"] == 0.0


def test_a_large_target_sizes_the_speed_and_the_acceleration_through_the_dynamics():
    """x(1) = 1e8 m from rest: J* = 12 X² = 1.2e17 (closed form). The guess (a simulation with
    u = 0) gives v and u nothing to be sized by; the dynamics do (scaling.propagated_scales)."""
    sol = rest_to_rest(1e8).build().solve()
    assert sol.success, sol.message
    assert sol.final["x"] == pytest.approx(1e8, rel=1e-9)
    assert sol.objective == pytest.approx(1.2e17, rel=1e-8)
    assert sol.scales["v"] == pytest.approx(1e8) and sol.scales["u"] == pytest.approx(1e8)
