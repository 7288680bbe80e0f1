"""The projectile of Examples 7.3.3–7.3.4: the model is 7.3.35, the constants are the book's.

Checks the assembled model against 7.3.35 and its range form 7.3.38–7.3.39 written out by
hand, the K constants from the physical arrow data against the digits printed in
Example 7.3.4, and the simulated Example 7.3.4 flight against an independent scipy
integration of 7.3.35.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from aerotraj.models import ARROW_7_3_4, ProjectileCase, projectile_model
from aerotraj.models.projectile import ARROW_DATA, projectile_constants
from aerotraj.simulate import Stop, simulate

G = 32.174
#: Example 7.3.4 as printed: K0, K2 [1/ft], K3 [1/ft²], K4 [1/ft] (K1 is illegible in the scan).
PRINTED = {"K0": 0.00061, "K2": 0.00059, "K3": 0.0016, "K4": 0.0064}


def rhs_7_3_35(x, K, g=G, V_wx=0.0, V_wz=0.0):
    """7.3.35 written out by hand (plus the wind in the position rates, 7.3.14)."""
    u, w, q, _, _, th = x
    return np.array([
        -K["K0"] * u**2 - K["K1"] * w**2 - g * math.sin(th) - q * w,
        -K["K2"] * u * w + g * math.cos(th) + q * u,
        -K["K3"] * u * w - K["K4"] * q * u,
        u * math.cos(th) + w * math.sin(th) + V_wx,
        -u * math.sin(th) + w * math.cos(th) + V_wz,
        q,
    ])


def random_states(n, seed=1):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(50, 300, n), rng.uniform(-20, 20, n), rng.uniform(-2, 2, n),
                            rng.uniform(0, 300, n), rng.uniform(-50, 50, n), rng.uniform(-1.2, 1.2, n)])


@pytest.mark.parametrize("wind", [(0.0, 0.0), (-12.0, 3.5)])
def test_projectile_model_is_7_3_35(wind):
    K = ARROW_7_3_4.constants
    model = projectile_model(**K)
    p = {"V_wx": wind[0], "V_wz": wind[1]}
    for x in random_states(20):
        got = np.array(list(model.derivatives(x, p=p).values()))
        np.testing.assert_allclose(got, rhs_7_3_35(x, K, V_wx=wind[0], V_wz=wind[1]), rtol=1e-13, atol=1e-12)


def test_range_domain_model_is_7_3_38_and_7_3_39():
    """d/dx_f of (u, w, q, t, z_f, θ) = (dF/dt) / (u cosθ + w sinθ), dt/dx_f = 1 / (u cosθ + w sinθ)."""
    K = ARROW_7_3_4.constants
    model = ARROW_7_3_4.model().with_independent("x_f")
    assert model.state_names == ("u", "w", "q", "t", "z_f", "theta")
    assert model.independent.name == "x_f" and model.independent.unit == "ft"
    for x in random_states(20, seed=2):
        rate = rhs_7_3_35(x, K)
        expected = rate / rate[3]
        expected[3] = 1.0 / rate[3]
        state = dict(zip(model.state_names, [x[0], x[1], x[2], 0.7, x[4], x[5]]))
        got = np.array(list(model.derivatives(state).values()))
        np.testing.assert_allclose(got, expected, rtol=1e-13, atol=1e-13)


def test_constants_from_the_arrow_data_reproduce_example_7_3_4():
    """K_i = ½ρS_r k_i g/W (i = 0..2), K3 = ½ρS_r l_r k3/I_yy, K4 = ½ρS_r l_r² k4/I_yy, to the printed digits."""
    K = projectile_constants(**ARROW_DATA)
    for name, printed in PRINTED.items():
        assert f"{K[name]:.2g}" == f"{printed:.2g}", (name, K[name], printed)
    assert f"{K['K1']:.2g}" == "0.0058"          # the value phillips-ch7.md adopts for the illegible K1
    half = 0.5 * ARROW_DATA["rho"] * ARROW_DATA["S_r"]
    assert K["K3"] == pytest.approx(half * ARROW_DATA["l_r"] * ARROW_DATA["k3"] / ARROW_DATA["Iyy"], rel=1e-15)


def test_model_from_physical_data_equals_model_from_constants():
    from_data = projectile_model(**projectile_constants(**ARROW_DATA))
    K = projectile_constants(**ARROW_DATA)
    for x in random_states(5, seed=3):
        got = np.array(list(from_data.derivatives(x).values()))
        np.testing.assert_allclose(got, rhs_7_3_35(x, K), rtol=1e-13, atol=1e-12)


def test_example_7_3_4_case_and_initial_state_7_3_36():
    case = ARROW_7_3_4
    assert case.V0 == 210.0 and case.theta0 == pytest.approx(math.radians(5.0), rel=1e-15)
    assert case.constants == {"K0": 0.00061, "K1": 0.0058, "K2": 0.00059, "K3": 0.0016, "K4": 0.0064}
    assert case.initial_state(x0=1.0, z0=-2.0) == {"u": 210.0, "w": 0.0, "q": 0.0, "x_f": 1.0, "z_f": -2.0,
                                                   "theta": case.theta0}
    assert case.model().defaults()["K3"] == 0.0016


@pytest.mark.parametrize("name", ["rho", "S_r", "l_r", "W", "Iyy", "g"])
def test_bad_physical_data_names_the_argument(name):
    with pytest.raises(ValueError, match=name):
        projectile_constants(**{**ARROW_DATA, name: -1.0})


def scipy_reference(case: ProjectileCase, range_ft: float, rtol=1e-12):
    """7.3.35 by hand, integrated in time by scipy's DOP853 and stopped at x_f = range_ft."""
    def hit(t, y):
        return y[3] - range_ft
    hit.terminal, hit.direction = True, 1
    sol = solve_ivp(lambda t, y: rhs_7_3_35(y, case.constants, case.g), (0.0, 10.0),
                    [case.V0, 0.0, 0.0, 0.0, 0.0, case.theta0], method="DOP853", rtol=rtol, atol=rtol,
                    events=hit)
    assert sol.status == 1
    y = sol.y_events[0][0]
    return {"t": sol.t_events[0][0], "u": y[0], "w": y[1], "q": y[2], "z_f": y[4], "theta": y[5]}


def test_example_7_3_4_matches_an_independent_scipy_integration():
    """The arrow 100 yd downrange (Example 7.3.4): aerotraj in range vs scipy in time with an event."""
    ref = scipy_reference(ARROW_7_3_4, 300.0)
    model = ARROW_7_3_4.model().with_independent("x_f")
    end = simulate(model, {**ARROW_7_3_4.initial_state(), "t": 0.0}, span=300.0, grid=2, rtol=1e-12,
                   atol=1e-12).final
    scale = {"t": 1.0, "u": 210.0, "w": 210.0, "q": 1.0, "z_f": 10.0, "theta": 1.0}
    for name, value in ref.items():
        assert abs(end[name] - value) <= 1e-9 * scale[name], (name, end[name], value)
    # and in time, stopped by a stop condition
    timed = simulate(ARROW_7_3_4.model(), ARROW_7_3_4.initial_state(), span=3.0,
                     stop=Stop("x_f", 300.0, +1), grid=2, rtol=1e-12, atol=1e-12).final
    assert timed["t"] == pytest.approx(ref["t"], rel=1e-10)
    assert timed["z_f"] == pytest.approx(ref["z_f"], rel=1e-9)
