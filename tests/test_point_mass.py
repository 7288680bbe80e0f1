"""The point-mass flight-path model (issue 15, item 3): its equations against hand-written
ones, closed forms (vacuum parabola, energy in a banked glide, the coordinated turn rate),
trim in steady climb against scipy's root of the force balance, linearization against
finite differences, and the errors that name the missing field."""

import math

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import fsolve

import aerotraj
from aerotraj import atmosphere
from aerotraj.linearize import linearize
from aerotraj.model import ModelInputError
from aerotraj.models import point_mass_model
from aerotraj.simulate import simulate
from aerotraj.tables import Table
from aerotraj.trim import Climb, Level, TrimError

G0 = 9.80665
CLA, CD0, K = 3.5, 0.02, 0.4


def aero(**extra):
    """A fighter-like model: CL = CLa α, CD = CD0 + K CL², thrust falling with density."""
    return point_mass_model(thrust=lambda s: 120e3 * s["rho"] / 1.225, S=50.0, CL=lambda s: CLA * s["alpha"],
                            CD=lambda s: CD0 + K * (CLA * s["alpha"]) ** 2, isp=1800.0, **extra)


def hand_rates(x, u, three=False, inverse_square=False):
    """PM.1–PM.6 written out with numpy (Vinh 1993, flat non-rotating Earth)."""
    h, V, gam, m = x["h"], x["V"], x["gamma"], x["m"]
    alpha, mu, thr = u["alpha"], u.get("mu", 0.0), u["throttle"]
    state = atmosphere.standard_atmosphere(h, smooth=True)
    q = 0.5 * state.rho * V ** 2
    L, D = CLA * alpha * q * 50.0, (CD0 + K * (CLA * alpha) ** 2) * q * 50.0
    T = thr * 120e3 * state.rho / 1.225
    g = G0 * (6_371_000.0 / (6_371_000.0 + h)) ** 2 if inverse_square else G0
    psi = x.get("psi", 0.0)
    out = {"V": (T * math.cos(alpha) - D) / m - g * math.sin(gam),
           "gamma": (T * math.sin(alpha) + L) * math.cos(mu) / (m * V) - g * math.cos(gam) / V,
           "h": V * math.sin(gam), "r": V * math.cos(gam) * math.cos(psi), "m": -T / (G0 * 1800.0)}
    if three:
        out["psi"] = (T * math.sin(alpha) + L) * math.sin(mu) / (m * V * math.cos(gam))
        out["y"] = V * math.cos(gam) * math.sin(psi)
    return out


@pytest.mark.parametrize("three", [False, True])
@pytest.mark.parametrize("gravity", ["constant", "inverse-square"])
def test_rates_are_the_flight_path_equations(three, gravity):
    model = aero(dimensions=3 if three else 2, gravity=gravity)
    x = {"r": 10.0, "h": 7300.0, "V": 260.0, "gamma": 0.21, "m": 17500.0}
    u = {"alpha": 0.07, "throttle": 0.8}
    if three:
        x.update(y=-40.0, psi=0.6)
        u["mu"] = 0.5
    got = model.derivatives(x, u)
    want = hand_rates(x, u, three, gravity == "inverse-square")
    assert set(got) == set(want)
    for k in want:
        assert got[k] == pytest.approx(want[k], rel=1e-12, abs=1e-12), k


def test_three_dimensions_wings_level_is_the_vertical_plane():
    flat, space = aero(), aero(dimensions=3)
    x = {"r": 0.0, "h": 2000.0, "V": 200.0, "gamma": -0.1, "m": 16000.0}
    u = {"alpha": 0.05, "throttle": 0.3}
    planar = flat.derivatives(x, u)
    spatial = space.derivatives({**x, "y": 0.0, "psi": 0.0}, {**u, "mu": 0.0})
    for k, v in planar.items():
        assert spatial[k] == pytest.approx(v, rel=1e-14)
    assert spatial["psi"] == 0.0 and spatial["y"] == 0.0


def test_no_forces_flies_the_vacuum_parabola():
    vacuum = point_mass_model(thrust=0.0, S=1.0, lift=0.0, drag=0.0, fuel_flow=0.0)
    V0, gam0, h0, t = 300.0, 0.6, 1000.0, 20.0
    end = simulate(vacuum, {"r": 0.0, "h": h0, "V": V0, "gamma": gam0, "m": 1.0},
                   u={"alpha": 0.0, "throttle": 0.0}, span=t, rtol=1e-12, atol=1e-12).final
    assert end["r"] == pytest.approx(V0 * math.cos(gam0) * t, rel=1e-9)
    assert end["h"] == pytest.approx(h0 + V0 * math.sin(gam0) * t - G0 * t ** 2 / 2, rel=1e-9)
    assert end["m"] == 1.0


def test_lift_does_no_work_in_a_banked_glide():
    """Without thrust and drag the energy height h + V²/2g is constant, whatever the lift and bank."""
    glider = point_mass_model(thrust=0.0, S=20.0, CL=lambda s: 4.0 * s["alpha"], drag=0.0, fuel_flow=0.0,
                              dimensions=3)
    x0 = {"r": 0.0, "y": 0.0, "h": 3000.0, "V": 150.0, "gamma": 0.05, "psi": 0.0, "m": 5000.0}
    traj = simulate(glider, x0, u={"alpha": 0.04, "mu": 0.7, "throttle": 0.0}, span=30.0)
    energy = traj["h"] + traj["V"] ** 2 / (2 * G0)
    assert np.ptp(energy) < 1e-7 * energy[0]
    assert abs(traj.final["psi"]) > 0.5          # it did turn


def test_coordinated_level_turn_rate_is_g_tan_mu_over_V():
    """L cos μ = m g holds γ; then ψ̇ = L sin μ /(m V) = g tan μ / V (the textbook turn rate)."""
    model = point_mass_model(thrust=0.0, S=1.0, lift=lambda s: s["m"] * s["g"] / ca.cos(s["mu"]), drag=0.0,
                             fuel_flow=0.0, dimensions=3)
    mu, V = math.radians(40.0), 180.0
    rates = model.derivatives({"r": 0.0, "y": 0.0, "h": 500.0, "V": V, "gamma": 0.0, "psi": 0.0, "m": 9000.0},
                              {"alpha": 0.0, "mu": mu, "throttle": 0.0})
    assert rates["gamma"] == pytest.approx(0.0, abs=1e-15)
    assert rates["psi"] == pytest.approx(G0 * math.tan(mu) / V, rel=1e-14)


def test_fuel_flow_is_thrust_over_g0_isp_and_a_table_enters_the_model():
    thrust = Table("thrust", [[0.0, 0.5, 1.0, 1.5, 2.0], [0.0, 10e3, 20e3]],
                   [[60e3, 40e3, 20e3], [62e3, 42e3, 21e3], [66e3, 45e3, 23e3], [70e3, 50e3, 26e3],
                    [72e3, 52e3, 28e3]], method="pchip")
    model = point_mass_model(thrust=lambda s: thrust(s["mach"], s["h"]), S=30.0, CL=lambda s: 3.0 * s["alpha"],
                             CD=0.03, isp=2000.0)
    x, u = {"r": 0.0, "h": 6000.0, "V": 250.0, "gamma": 0.0, "m": 12000.0}, {"alpha": 0.05, "throttle": 0.7}
    out = model.evaluate_outputs(x, u)
    mach = 250.0 / atmosphere.standard_atmosphere(6000.0, smooth=True).a
    assert out["mach"] == pytest.approx(mach, rel=1e-12)
    assert out["T"] == pytest.approx(0.7 * float(thrust(mach, 6000.0)), rel=1e-12)
    assert model.derivatives(x, u)["m"] == pytest.approx(-out["T"] / (G0 * 2000.0), rel=1e-12)
    assert out["fuel_flow"] == pytest.approx(out["T"] / (G0 * 2000.0), rel=1e-12)


def test_english_units_use_slugs_feet_and_32_174():
    model = point_mass_model(thrust=0.0, S=1.0, lift=0.0, drag=0.0, fuel_flow=0.0, units="english")
    assert model.defaults()["g0"] == pytest.approx(32.174, abs=1e-3)
    assert model.var("h").unit == "ft" and model.var("m").unit == "slug"
    rates = model.derivatives({"r": 0.0, "h": 0.0, "V": 100.0, "gamma": math.pi / 2, "m": 1.0},
                              {"alpha": 0.0, "throttle": 0.0})
    assert rates["V"] == pytest.approx(-G0 / atmosphere.FT, rel=1e-12)


def force_balance(model, V, h, gamma, m):
    """scipy's root of the steady-climb balance T cos α − D = m g sin γ, T sin α + L = m g cos γ,
    written out from the model's data (not its equations)."""
    rho = atmosphere.standard_atmosphere(h, smooth=True).rho
    q = 0.5 * rho * V ** 2 * 50.0

    def residual(z):
        alpha, thr = z
        T = thr * 120e3 * rho / 1.225
        return [T * math.cos(alpha) - (CD0 + K * (CLA * alpha) ** 2) * q - m * G0 * math.sin(gamma),
                T * math.sin(alpha) + CLA * alpha * q - m * G0 * math.cos(gamma)]
    return fsolve(residual, [0.05, 0.5], xtol=1e-14)


@pytest.mark.parametrize("condition", [Level(V=220.0, h=3000.0), Climb(V=240.0, h=6000.0, gamma=math.radians(8.0))])
def test_steady_climb_trim_solves_the_force_balance(condition):
    model = aero()
    point = aerotraj.trim(model, condition, mass=16000.0)
    assert point.success, point.message
    alpha, thr = force_balance(model, condition.V, condition.h, getattr(condition, "gamma", 0.0), 16000.0)
    assert point["alpha"] == pytest.approx(alpha, abs=1e-10)
    assert point["throttle"] == pytest.approx(thr, abs=1e-10)
    rates = model.derivatives(point.x, point.u)
    assert abs(rates["V"]) < 1e-8 and abs(rates["gamma"]) < 1e-10


def test_steady_climb_trim_in_three_dimensions_flies_wings_level():
    point = aerotraj.trim(aero(dimensions=3), Climb(V=240.0, h=6000.0, gamma=math.radians(8.0)), mass=16000.0)
    assert point.success and point["mu"] == pytest.approx(0.0, abs=1e-14)
    alpha, thr = force_balance(aero(), 240.0, 6000.0, math.radians(8.0), 16000.0)
    assert point["alpha"] == pytest.approx(alpha, abs=1e-10) and point["throttle"] == pytest.approx(thr, abs=1e-10)


def test_trim_beyond_full_throttle_reports_the_steepest_climb():
    """The steepest climb at V: full throttle and both balance equations (scipy, with γ unknown)."""
    model = aero()
    point = aerotraj.trim(model, Climb(V=240.0, h=6000.0, gamma=math.radians(60.0)), mass=16000.0)
    assert point.status == "limited" and "throttle_max" in point.limiting
    rho = atmosphere.standard_atmosphere(6000.0, smooth=True).rho
    q, T = 0.5 * rho * 240.0 ** 2 * 50.0, 120e3 * rho / 1.225

    def residual(z):
        alpha, gamma = z
        return [T * math.cos(alpha) - (CD0 + K * (CLA * alpha) ** 2) * q - 16000.0 * G0 * math.sin(gamma),
                T * math.sin(alpha) + CLA * alpha * q - 16000.0 * G0 * math.cos(gamma)]
    alpha, gamma = fsolve(residual, [0.05, 0.3], xtol=1e-14)
    assert point.achievable.gamma == pytest.approx(gamma, abs=1e-8)
    assert f"steepest achievable climb ≈ {math.degrees(gamma):.4g}°" in point.message


def test_trim_sensitivity_to_the_mass_matches_a_finite_difference():
    model, c = aero(), Climb(V=240.0, h=6000.0, gamma=0.1)
    point = aerotraj.trim(model, c, mass=16000.0)
    dm = 1.0
    up, down = (aerotraj.trim(model, c, mass=16000.0 + s * dm) for s in (1, -1))
    assert point.sensitivity("m")["throttle"] == pytest.approx((up["throttle"] - down["throttle"]) / (2 * dm),
                                                               rel=1e-6)


def test_trim_needs_a_mass_and_straight_flight():
    with pytest.raises(TrimError, match="needs mass="):
        aerotraj.trim(aero(), Level(V=200.0, h=0.0))
    with pytest.raises(TrimError, match="steady straight flight"):
        aerotraj.trim(aero(dimensions=3), aerotraj.Turn(V=200.0, h=0.0, bank=0.3), mass=1e4)
    with pytest.raises(TrimError, match="mass= is for point-mass models"):
        aerotraj.trim(aerotraj.models.aircraft_model("navion"), Level(V=176.0, h=0.0), mass=1.0)


def test_linearization_at_a_steady_climb_matches_finite_differences():
    model = aero()
    point = aerotraj.trim(model, Climb(V=240.0, h=6000.0, gamma=0.1), mass=16000.0)
    lin = linearize(point)
    x0, u0 = model.state_vector(point.x), model.control_vector(point.u)
    f = lambda x, u: np.asarray(model.f(x, u, model.parameter_vector())).ravel()   # noqa: E731
    for j in range(model.nx):
        dx = np.zeros(model.nx)
        dx[j] = 1e-4 * max(1.0, abs(x0[j]))
        column = (f(x0 + dx, u0) - f(x0 - dx, u0)) / (2 * dx[j])
        np.testing.assert_allclose(np.asarray(lin.A)[:, j], column, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("kwargs, field", [
    (dict(CD=0.02, isp=1000.0), "CL= and lift="),
    (dict(CL=0.1, lift=1.0, CD=0.02, isp=1000.0), "both CL= and lift="),
    (dict(CL=0.1, isp=1000.0), "CD= and drag="),
    (dict(CL=0.1, CD=0.02), "isp= and\nfuel_flow=".replace("\n", " ")),
    (dict(CL=lambda s: s["beta"], CD=0.02, isp=1000.0), "CL= asks for the signal 'beta'"),
    (dict(CL=lambda s: ca.MX.sym("a"), CD=0.02, isp=1000.0), "CL= returned a casadi.MX"),
    (dict(CL=lambda s: ca.vertcat(s["alpha"], 1), CD=0.02, isp=1000.0), "CL= must be a scalar"),
    (dict(CL=lambda s: "lots", CD=0.02, isp=1000.0), "CL= must be a number"),
    (dict(CL=0.1, CD=0.02, isp=-3.0), "isp must be a positive"),
    (dict(CL=0.1, CD=0.02, isp=math.nan), r"isp \[s\] must be finite"),
])
def test_a_missing_or_malformed_field_is_named(kwargs, field):
    with pytest.raises(ModelInputError, match=field.replace("(", r"\(").replace(".", r"\.")):
        point_mass_model(thrust=1.0, S=10.0, **kwargs)


@pytest.mark.parametrize("kwargs, message", [
    (dict(S=0.0), "S must be a positive"), (dict(S="big"), "S .m.2. must be a number"),
    (dict(dimensions=4), "dimensions must be 2 or 3"),
    (dict(gravity="round"), "gravity must be"), (dict(units="imperial"), "units must be"),
])
def test_bad_options_are_refused(kwargs, message):
    base = dict(thrust=1.0, S=10.0, CL=0.1, CD=0.02, isp=1000.0)
    with pytest.raises(ModelInputError, match=message):
        point_mass_model(**{**base, **kwargs})
