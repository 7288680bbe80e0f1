"""Joining phases whose models differ in wind: the ground-relative velocity is what carries across.

The arrow of Example 7.3.4 (7.3.35, states u w q x_f z_f θ with u, w relative to the air)
flies 0.6 s in still air, then 0.6 s in a 20 ft/s headwind. At the junction its velocity
relative to the ground is continuous, so its air-relative body velocity jumps. The
reference integrates the two segments with scipy (DOP853) and finds the new u, w at the
junction by solving "model b's position rates = model a's position rates" with
scipy.optimize.fsolve (no rotation written by hand); the multi-phase problem states the
jump as a callable of the end point.
"""


import casadi as ca
import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import fsolve

from aerotraj.models.projectile import ARROW_7_3_4
from aerotraj.ocp import MultiPhaseProblem, ProblemError

HEADWIND = -20.0                          # V_wx of the second zone [ft/s] (the arrow flies along +x_f)
SWITCH, END = 0.6, 1.2                    # [s]


def models():
    base = ARROW_7_3_4.model()
    return base.fix(V_wx=0.0, V_wz=0.0), base.fix(V_wx=HEADWIND, V_wz=0.0)


def reference():
    still, windy = models()
    names = still.state_names

    def rates(model):
        f, p = model.f, model.parameter_vector()
        return lambda t, x: np.asarray(f(x, np.zeros(0), p)).ravel()

    x0 = [ARROW_7_3_4.initial_state()[n] for n in names]
    a = solve_ivp(rates(still), (0.0, SWITCH), x0, method="DOP853", rtol=1e-12, atol=1e-12)
    xa = dict(zip(names, a.y[:, -1]))
    ground = [still.derivatives(xa)[n] for n in ("x_f", "z_f")]         # velocity relative to the ground

    def mismatch(uw):
        xb = {**xa, "u": uw[0], "w": uw[1]}
        d = windy.derivatives(xb)
        return [d["x_f"] - ground[0], d["z_f"] - ground[1]]

    u, w = fsolve(mismatch, [xa["u"], xa["w"]], xtol=1e-14)
    xb0 = [{**xa, "u": u, "w": w}[n] for n in names]
    b = solve_ivp(rates(windy), (SWITCH, END), xb0, method="DOP853", rtol=1e-12, atol=1e-12)
    return dict(zip(names, b.y[:, -1]))


def two_zones(jump):
    still, windy = models()
    mp = MultiPhaseProblem()
    a = mp.phase("still", still, intervals=10, degree=4)
    a.span(0.0, SWITCH)
    a.initial_state(ARROW_7_3_4.initial_state())
    b = mp.phase("headwind", windy, intervals=10, degree=4)
    b.span(SWITCH, END)
    mp.link("still", "headwind", jump=jump)
    return mp.build(tol=1e-12).solve()


def test_a_stated_jump_of_the_air_relative_velocity_matches_the_reference():
    dW = HEADWIND - 0.0
    # the body components of the wind change, removed from the air-relative velocity (7.3.14)
    sol = two_zones({"u": lambda end: -dW * ca.cos(end["theta"]), "w": lambda end: -dW * ca.sin(end["theta"])})
    assert sol.success, sol.message
    ref = reference()
    final = sol["headwind"].final_state
    for n in ("u", "w", "x_f", "z_f", "theta"):
        assert final[n] == pytest.approx(ref[n], abs=1e-6), n


def test_the_natural_statement_carries_the_ground_velocity_across():
    """``link(a, b)`` with no jump: the models declare u, w air-relative, so the ground velocity carries across."""
    sol = two_zones(None)
    assert sol.success, sol.message
    ref = reference()
    final = sol["headwind"].final_state
    for n in ("u", "w", "x_f", "z_f", "theta"):
        assert final[n] == pytest.approx(ref[n], abs=1e-6), n
    # the ground-relative flight-path angle, the figure the 0.23° error was seen in
    gamma = sol["headwind"].trajectory["gamma"][-1]
    assert np.degrees(gamma) == pytest.approx(np.degrees(np.arctan2(
        -(-ref["u"] * np.sin(ref["theta"]) + ref["w"] * np.cos(ref["theta"])),
        ref["u"] * np.cos(ref["theta"]) + ref["w"] * np.sin(ref["theta"]) + HEADWIND)), abs=1e-5)


def test_the_same_air_on_both_sides_is_plain_continuity():
    """Equal winds: no jump is added (u, w continuous), whatever the models' parameters are called."""
    from aerotraj.ocp.airmass import ground_velocity_jump
    still, _ = models()
    calm = ARROW_7_3_4.model().fix(V_wx=0.0, V_wz=0.0)
    assert ground_velocity_jump(still, calm, still.state_names, {}) == {}
    free = ARROW_7_3_4.model()                 # V_wx, V_wz free: one parameter of both phases
    assert ground_velocity_jump(free, free, free.state_names, {}) == {}
    assert set(ground_velocity_jump(still, free, free.state_names, {})) == {"u", "w"}


def test_a_change_of_independent_variable_declares_no_air_velocity():
    still, windy = models()
    by_range = windy.with_independent("x_f")
    assert by_range.air_velocity == () and still.air_velocity == ("u", "w")


def test_a_jump_of_an_unknown_symbol_is_refused_with_the_way_to_write_it():
    theta = ca.SX.sym("theta")
    with pytest.raises(ProblemError, match=r"jump=\{name: lambda end: \.\.\.\}"):
        two_zones({"u": 20.0 * ca.cos(theta)})


def test_the_jump_in_three_dimensions_is_the_launch_state_in_the_new_wind():
    """6-DOF arrow: still air → wind (−5, 7, 2) ft/s. Jumping the still-air launch state gives the
    air-relative launch state in the wind (launch_state_6dof, 7.1.1 with 7.3.13), and the same
    position rates."""
    from aerotraj.models.projectile6dof import launch_state_6dof, projectile6dof_model
    from aerotraj.ocp.airmass import ground_velocity_jump
    wind = (-5.0, 7.0, 2.0)
    base = projectile6dof_model()
    still, windy = base.fix(V_wx=0.0, V_wy=0.0, V_wz=0.0), base.fix(V_wx=wind[0], V_wy=wind[1], V_wz=wind[2])
    jumps = ground_velocity_jump(still, windy, still.state_names, {})
    assert set(jumps) == {"u", "v", "w"}
    before = {n: float(v) for n, v in launch_state_6dof(180.0, 0.3, 0.2).items()}
    after = {**before, **{n: before[n] + j(before) for n, j in jumps.items()}}
    expected = launch_state_6dof(180.0, 0.3, 0.2, wind=wind)
    for n in ("u", "v", "w"):
        assert after[n] == pytest.approx(float(expected[n]), abs=1e-10), n
    for n in ("x_f", "y_f", "z_f"):
        assert windy.derivatives(after)[n] == pytest.approx(still.derivatives(before)[n], abs=1e-10), n
