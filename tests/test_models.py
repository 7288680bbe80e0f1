"""The assembled rigid-body models: Euler vs quaternion vs longitudinal, wind, mass,
implicit accelerations, guards and bad input (issue 2)."""

import math

import casadi as ca
import numpy as np
import pytest

from aerotraj import frames
from aerotraj.aero.base import ForceModel, NoForces
from aerotraj.model import ModelInputError, SingularityError, Var
from aerotraj.models import (ConstantMass, VariableMass, euler_model, longitudinal_model,
                             quaternion_model)

MASS = ConstantMass(W=2750.0, Ixx=1048.0, Iyy=3000.0, Izz=3530.0, Ixz=120.0)


class ToyAero(ForceModel):
    """A state-dependent force model touching every force and moment channel."""

    name = "toy aero"
    controls = (Var("de", "rad", "elevator"),)
    parameters = (Var("rho", "slug/ft^3", "density", 0.002378),)
    sideslip = "experimental"

    def __init__(self, alpha_dot_gain=0.0, alpha_dot=None):
        self.k = alpha_dot_gain
        self.alpha_dot = alpha_dot          # a number replaces the placeholder expression

    def __call__(self, s):
        alpha_dot = s.alpha_dot if self.alpha_dot is None else self.alpha_dot
        qbar = 0.5 * s.p["rho"] * s.V**2 * 184.0
        CL = 0.4 + 4.4 * s.alpha + 0.3 * s.u["de"] + self.k * alpha_dot * 5.7 / (2 * s.V)
        CD = 0.05 + 0.33 * s.alpha**2
        X = qbar * (-CD * ca.cos(s.alpha) + CL * ca.sin(s.alpha))
        Z = qbar * (-CD * ca.sin(s.alpha) - CL * ca.cos(s.alpha))
        Y = qbar * (-0.56 * s.beta + 0.1 * s.x["r"])
        L = qbar * 33.4 * (-0.07 * s.beta - 0.4 * s.x["p"] * 33.4 / (2 * s.V))
        M = qbar * 5.7 * (-0.68 * s.alpha - 0.9 * s.u["de"] - 9.9 * s.x["q"] * 5.7 / (2 * s.V)
                          - 2.0 * self.k * alpha_dot * 5.7 / (2 * s.V))
        N = qbar * 33.4 * (0.07 * s.beta - 0.12 * s.x["r"] * 33.4 / (2 * s.V))
        return ca.vertcat(X, Y, Z), ca.vertcat(L, M, N)


def random_state(rng, lateral=True):
    x = dict(u=rng.uniform(150, 200), v=rng.uniform(-10, 10) * lateral, w=rng.uniform(-10, 20),
             p=rng.uniform(-0.5, 0.5) * lateral, q=rng.uniform(-0.5, 0.5), r=rng.uniform(-0.5, 0.5) * lateral,
             x_f=rng.uniform(-100, 100), y_f=rng.uniform(-100, 100) * lateral, z_f=rng.uniform(-2000, 0),
             phi=rng.uniform(-1.2, 1.2) * lateral, theta=rng.uniform(-1.2, 1.2),
             psi=rng.uniform(0, 2 * math.pi) * lateral)
    return x


def test_euler_and_quaternion_models_agree_at_random_states():
    euler, quat = euler_model(ToyAero(), MASS), quaternion_model(ToyAero(), MASS)
    e_sym = ca.SX.sym("a", 3)
    q_of_euler = ca.Function("q", [e_sym], [frames.euler_to_quaternion(e_sym[0], e_sym[1], e_sym[2])])
    dq_deuler = q_of_euler.jacobian()
    rng = np.random.default_rng(7)
    for _ in range(20):
        x = random_state(rng)
        angles = np.array([x["phi"], x["theta"], x["psi"]])
        e = np.asarray(q_of_euler(angles)).ravel()
        xq = {k: v for k, v in x.items() if k not in ("phi", "theta", "psi")}
        xq.update(zip(("e0", "ex", "ey", "ez"), e))
        de = euler.derivatives(x, {"de": 0.02})
        dq = quat.derivatives(xq, {"de": 0.02})
        for n in ("u", "v", "w", "p", "q", "r", "x_f", "y_f", "z_f"):
            assert dq[n] == pytest.approx(de[n], rel=1e-12, abs=1e-12)
        euler_rates = np.array([de["phi"], de["theta"], de["psi"]])
        mapped = np.asarray(dq_deuler(angles, 0)).reshape(4, 3) @ euler_rates
        np.testing.assert_allclose([dq[n] for n in ("e0", "ex", "ey", "ez")], mapped, rtol=1e-12, atol=1e-12)


def test_quaternion_outputs_give_the_euler_angles():
    quat = quaternion_model(NoForces(), MASS)
    angles = (0.3, -0.4, 2.0)
    e = frames.euler_to_quaternion(*angles)
    x = dict(u=100, v=0, w=0, p=0, q=0, r=0, x_f=0, y_f=0, z_f=0, **dict(zip(("e0", "ex", "ey", "ez"), e)))
    out = quat.evaluate_outputs(x, p={})
    assert (out["phi"], out["theta"], out["psi"]) == pytest.approx(angles, abs=1e-14)


def test_quaternion_normalisation_term_pulls_the_norm_back_to_one():
    quat = quaternion_model(NoForces(), MASS)
    e = 1.01 * np.asarray(frames.euler_to_quaternion(0.1, 0.2, 0.3))
    x = dict(u=100, v=0, w=0, p=0, q=0, r=0, x_f=0, y_f=0, z_f=0, **dict(zip(("e0", "ex", "ey", "ez"), e)))
    d = quat.derivatives(x)
    norm_rate = 2 * sum(e[i] * d[n] for i, n in enumerate(("e0", "ex", "ey", "ez")))
    assert norm_rate < 0          # d|e|²/dt < 0 when |e| > 1
    # gravity uses the normalised quaternion: same accelerations as at |e| = 1
    d1 = quat.derivatives({**x, **dict(zip(("e0", "ex", "ey", "ez"), e / 1.01))})
    assert d["w"] == pytest.approx(d1["w"], rel=1e-14)


def test_longitudinal_model_is_the_12_state_model_restricted():
    lon, full = longitudinal_model(ToyAero(), MASS), euler_model(ToyAero(), MASS)
    rng = np.random.default_rng(3)
    for _ in range(10):
        x = random_state(rng, lateral=False)
        d_full = full.derivatives(x, {"de": -0.01}, {"V_wx": 5.0, "V_wz": -1.0})
        d_lon = lon.derivatives({n: x[n] for n in lon.state_names}, {"de": -0.01}, {"V_wx": 5.0, "V_wz": -1.0})
        for n in lon.state_names:
            assert d_lon[n] == pytest.approx(d_full[n], rel=1e-13, abs=1e-13)
        for n in ("v", "p", "r", "y_f", "phi", "psi"):      # lateral motion stays zero (7.2.23)
            assert d_full[n] == pytest.approx(0.0, abs=1e-12)


def test_longitudinal_kinematics_are_7_3_24():
    lon = longitudinal_model(NoForces(), ConstantMass(W=10.0, Iyy=1.0))
    x = dict(u=100.0, w=5.0, q=0.2, x_f=0.0, z_f=0.0, theta=0.3)
    d = lon.derivatives(x)
    c, s = math.cos(0.3), math.sin(0.3)
    assert d["x_f"] == pytest.approx(100 * c + 5 * s, rel=1e-15)
    assert d["z_f"] == pytest.approx(-100 * s + 5 * c, rel=1e-15)
    assert d["theta"] == pytest.approx(0.2, rel=1e-15)
    g = 32.174
    assert d["u"] == pytest.approx(-g * s - 0.2 * 5.0, rel=1e-14)    # 7.2.23 with 7.3.15
    assert d["w"] == pytest.approx(g * c + 0.2 * 100.0, rel=1e-14)


def test_wind_changes_only_the_position_rates():
    model = euler_model(ToyAero(), MASS)
    x = random_state(np.random.default_rng(11))
    calm = model.derivatives(x, {"de": 0.0})
    windy = model.derivatives(x, {"de": 0.0}, {"V_wx": 10.0, "V_wy": -4.0, "V_wz": 2.0})
    for n in model.state_names:
        expected = calm[n] + {"x_f": 10.0, "y_f": -4.0, "z_f": 2.0}.get(n, 0.0)
        assert windy[n] == pytest.approx(expected, rel=1e-14, abs=1e-12)


def test_general_inertia_tensor_reduces_to_7_2_20():
    general = euler_model(ToyAero(), ConstantMass(W=2750.0, Ixx=1048.0, Iyy=3000.0, Izz=3530.0, Ixz=120.0,
                                                  products=True))
    symmetric = euler_model(ToyAero(), MASS)
    x = random_state(np.random.default_rng(5))
    d_g = general.derivatives(x, {"de": 0.01}, {"Ixy": 0.0, "Iyz": 0.0})
    d_s = symmetric.derivatives(x, {"de": 0.01})
    for n in symmetric.state_names:
        assert d_g[n] == pytest.approx(d_s[n], rel=1e-12, abs=1e-12)


def test_general_inertia_satisfies_euler_moment_equation():
    model = euler_model(NoForces(), ConstantMass(W=100.0, Ixx=5.0, Iyy=7.0, Izz=9.0, Ixz=0.5, Ixy=0.3,
                                                 Iyz=-0.2, products=True))
    x = random_state(np.random.default_rng(9))
    d = model.derivatives(x)
    I = np.array([[5.0, -0.3, -0.5], [-0.3, 7.0, 0.2], [-0.5, 0.2, 9.0]])
    w = np.array([x["p"], x["q"], x["r"]])
    wdot = np.array([d["p"], d["q"], d["r"]])
    np.testing.assert_allclose(I @ wdot + np.cross(w, I @ w), 0.0, atol=1e-12)   # 7.2.18, M = 0


def test_alpha_dot_terms_are_solved_exactly():
    """The implicit equations (α̇ terms, 7.5.5) hold at the solved accelerations."""
    k = 1.7
    model = euler_model(ToyAero(alpha_dot_gain=k), MASS)
    x = random_state(np.random.default_rng(21))
    d = model.derivatives(x, {"de": 0.03})
    # evaluate the same force model with the accelerations known: it must reproduce them
    alpha_dot = (x["u"] * d["w"] - x["w"] * d["u"]) / (x["u"] ** 2 + x["w"] ** 2)
    explicit = euler_model(ToyAero(k, alpha_dot=alpha_dot), MASS)
    d2 = explicit.derivatives(x, {"de": 0.03})
    for n in model.state_names:
        assert d2[n] == pytest.approx(d[n], rel=1e-12, abs=1e-12)
    plain = euler_model(ToyAero(), MASS).derivatives(x, {"de": 0.03})
    assert abs(plain["q"] - d["q"]) > 1e-6            # the terms matter


def test_variable_mass_weight_state():
    mass = VariableMass(inertia=lambda W, p: {"Ixx": W * p["kx"], "Iyy": W * p["ky"], "Izz": W * p["kz"]},
                        weight_rate_fn=lambda s: -s.p["c"] * s.u["de"] ** 2,
                        extra_parameters=(Var("kx", "ft^2", "", 0.4), Var("ky", "ft^2", "", 1.1),
                                          Var("kz", "ft^2", "", 1.3), Var("c", "lbf/s", "", 2.0)))
    model = euler_model(ToyAero(), mass)
    assert model.state_names[-1] == "W"
    x = random_state(np.random.default_rng(1))
    d = model.derivatives({**x, "W": 2750.0}, {"de": 0.1})
    assert d["W"] == pytest.approx(-2.0 * 0.01)
    ref = euler_model(ToyAero(), ConstantMass(W=2750.0, Ixx=1100.0, Iyy=3025.0, Izz=3575.0))
    d_ref = ref.derivatives(x, {"de": 0.1})
    for n in ref.state_names:
        assert d[n] == pytest.approx(d_ref[n], rel=1e-12, abs=1e-12)
    with pytest.raises(SingularityError, match="'W'"):
        model.derivatives({**x, "W": -1.0}, {"de": 0.1})


def test_gimbal_lock_is_reported_not_garbage():
    model = euler_model(NoForces(), MASS)
    x = random_state(np.random.default_rng(2))
    with pytest.raises(SingularityError, match="quaternion_model"):
        model.derivatives({**x, "theta": math.pi / 2})
    with pytest.raises(SingularityError, match="gimbal lock"):
        model.evaluate_outputs({**x, "theta": -math.pi / 2})
    model.derivatives({**x, "theta": math.pi / 2 - 1e-6})          # close to it is fine


@pytest.mark.parametrize("param, value, match", [
    ("W", -1.0, "'W'"), ("W", 0.0, "'W'"), ("Ixx", 0.0, "'Ixx'"), ("Iyy", -5.0, "'Iyy'"),
    ("Ixz", 2000.0, "not positive definite"),
])
def test_bad_mass_parameters_name_the_argument(param, value, match):
    model = euler_model(NoForces(), MASS)
    with pytest.raises(ModelInputError, match=match):
        model.parameter_vector({param: value})


def test_bad_mass_defaults_are_caught_when_fixed():
    model = euler_model(NoForces(), MASS)
    with pytest.raises(ModelInputError, match="not positive definite"):
        model.fix(Ixx=1048.0, Iyy=3000.0, Izz=3530.0, Ixz=5000.0)
    partly = model.fix(Ixz=5000.0)          # still depends on Ixx, Izz: checked with the values
    with pytest.raises(ModelInputError, match="not positive definite"):
        partly.parameter_vector()


def test_missing_parameter_without_default_is_named():
    model = euler_model(NoForces())
    with pytest.raises(ModelInputError, match="'W'.*weight"):
        model.parameter_vector()


def test_unknown_sideslip_keyword_names_the_argument():
    class Bad(NoForces):
        sideslip = "geometric"
    with pytest.raises(ValueError, match="sideslip"):
        euler_model(Bad(), MASS)


def test_si_units_are_documented():
    model = euler_model(NoForces(), ConstantMass(g=9.80665), units="si")
    assert model.var("u").unit == "m/s"
    assert model.var("W").unit == "N"
    assert model.var("Ixx").unit == "kg*m^2"
    assert model.var("g").unit == "m/s^2"
    assert model.var("h").unit == "m"
    with pytest.raises(ModelInputError, match="units"):
        euler_model(NoForces(), units="imperial")
