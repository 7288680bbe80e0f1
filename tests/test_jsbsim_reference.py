"""The JSBSim reference harness (tests/jsbsim_reference.py) checked against closed forms.

Before the importer is compared with these numbers, the harness itself must say what
JSBSim does: the effective gravity it measures is the WGS84 normal gravity, the
atmosphere is the standard troposphere, the surfaces it holds stay held, its trims are
trims, and its silence is real.
"""

import math

import numpy as np
import pytest

import jsbsim_reference as ref

FT = 0.3048


def normal_gravity(latitude_deg: float, h_ft: float) -> float:
    """WGS84 normal gravity (Somigliana) with the second-order free-air term [ft/s²]."""
    s2 = math.sin(math.radians(latitude_deg)) ** 2
    g0 = 9.7803253359 * (1 + 0.00193185265241 * s2) / math.sqrt(1 - 0.00669437999013 * s2)
    a, f, m = 6378137.0, 1 / 298.257223563, 0.00344978650684
    h = h_ft * FT
    return g0 * (1 - 2 / a * (1 + f + m - 2 * f * s2) * h + 3 * h * h / (a * a)) / FT


@pytest.mark.parametrize("h", [1000.0, 10000.0, 35000.0])
def test_effective_gravity_is_wgs84_normal_gravity(h):
    env = ref.environment("c172p", h)
    # J2 gravitation plus the centrifugal term is the normal gravity to ~1e-5 (J2 only, no J4)
    assert env["g"] == pytest.approx(normal_gravity(45.0, h), rel=2e-5)
    assert env["gravitation"] > env["g"] + 0.04          # the centrifugal part is not negligible
    assert env["g_tilt"] < 2e-5                          # along the geodetic vertical (< 0.001°)


def test_atmosphere_is_the_standard_troposphere():
    h = 8000.0
    env = ref.environment("c172p", h)
    hgp = 20925646.3 * h / (20925646.3 + h)             # geopotential altitude [ft]
    T = 518.67 - 0.00356616 * hgp                        # [°R]
    assert env["T_air"] == pytest.approx(T, rel=1e-4)
    assert env["P"] == pytest.approx(2116.22 * (T / 518.67) ** 5.255876, rel=1e-4)
    assert env["rho"] == pytest.approx(env["P"] / (1716.5 * T), rel=2e-4)
    assert env["a"] == pytest.approx(math.sqrt(1.4 * 1716.49 * T), rel=1e-4)


def test_held_surfaces_stay_and_change_the_forces():
    state = {"u": 150.0, "v": 0.0, "w": 8.0, "h": 5000.0, "theta": 0.05}
    neutral = ref.aerodynamics("c172p", **state)
    up = ref.aerodynamics("c172p", **state, surfaces={"fcs/elevator-pos-rad": -0.1},
                          read=("fcs/elevator-pos-rad",))
    assert up["read"]["fcs/elevator-pos-rad"] == -0.1
    assert up["moment"][1] > neutral["moment"][1] + 500      # trailing edge up: nose-up moment
    assert up["air"]["alpha"] == pytest.approx(math.atan2(8.0, 150.0), abs=1e-12)
    qbar = 0.5 * up["air"]["rho"] * (150.0 ** 2 + 8.0 ** 2)
    assert up["air"]["qbar"] == pytest.approx(qbar, rel=1e-9)


def test_jsbsim_trim_is_a_trim_and_balances_the_forces():
    trim = ref.trim("c172p", 169.0, 4000.0)
    assert np.all(np.abs(trim.residual[:3]) < 1e-3) and np.all(np.abs(trim.residual[3:]) < 1e-5)
    assert abs(trim.gamma) < 1e-6 and trim.alpha == pytest.approx(trim.theta, abs=1e-5)
    g = ref.environment("c172p", 4000.0)["g"]
    force = trim.aero_force + trim.prop_force                # balances m g_eff along the vertical
    assert np.linalg.norm(force) == pytest.approx(trim.m * g, rel=1e-5)
    assert trim.total_thrust == pytest.approx(trim.prop_force[0], rel=1e-9)   # c172p: thrust along x


def test_glide_trim_zeroes_jsbsim_accelerations():
    trim = ref.glide_trim("SGS", 80.0, 3000.0)
    assert trim.thrust == () and trim.gamma < 0
    assert np.all(np.abs(trim.residual[[0, 2, 4]]) < 1e-8)
    # a steady glide: drag / lift = −tan γ, up to the effective gravity's tilt from the
    # geodetic vertical (2.4e-6 rad at 45°: 5e-5 of tan γ here)
    lift_drag = np.array([[math.cos(trim.alpha), math.sin(trim.alpha)], [-math.sin(trim.alpha), math.cos(trim.alpha)]])
    drag, lift = -(lift_drag @ trim.aero_force[[0, 2]])
    assert drag / lift == pytest.approx(-math.tan(trim.gamma), abs=5e-6)


def test_doublet_holds_thrust_and_moves_the_elevator():
    run = ref.doublet("c172p", 169.0, 4000.0, duration=3.0)
    de0 = run["trim"].elevator
    assert np.all(run["thrust"] == run["thrust"][0])
    assert np.allclose(run["elevator"][run["t"] < 1.0], de0)
    assert run["elevator"].max() == pytest.approx(de0 + math.radians(1), abs=1e-12)
    assert run["alpha"].max() > run["trim"].alpha + 0.005           # trailing edge down: α rises


def test_harness_prints_nothing(capfd):
    ref.trim("c172p", 169.0, 4000.0)
    with pytest.raises(ref.JSBSimError, match="udot"):
        ref.trim("c172p", 400.0, 4000.0)                             # beyond its speed: no trim
    out, err = capfd.readouterr()
    assert out == "" and err == ""
