"""US Standard Atmosphere 1976: table values, layer continuity, hydrostatics, input kinds,
smoothness of density and the smooth variant."""

from decimal import Decimal

import casadi
import numpy as np
import pytest

from aerotraj.atmosphere import AtmosphereState, density, standard_atmosphere

R0 = 6_356_766.0
G0 = 9.80665
BOUNDARIES_GEOPOTENTIAL = (11e3, 20e3, 32e3, 47e3, 51e3, 71e3)  # lapse rate changes [m]


def geometric(H):
    """Geometric altitude [m] of geopotential altitude H [m] (US 1976 eq. 18 inverted)."""
    return R0 * H / (R0 - H)


def assert_printed(value, printed):
    """value agrees with a table entry to the digits the table prints."""
    tol = 0.5 * 10.0 ** Decimal(printed).as_tuple().exponent
    assert abs(value - float(printed)) <= tol, (value, printed)


# (geometric altitude [m], T [K], p [Pa], rho [kg/m^3]) from the US 1976 tables. The rows
# at 11, 20 and 32 km geopotential are the layer bases (Table 4); the others are
# geometric-altitude table entries.
TABLE = [
    (0.0, "288.15", "101325", "1.2250"),
    (5_000.0, "255.68", "54048", "0.73643"),
    (geometric(11_000.0), "216.65", "22632", "0.36392"),
    (11_000.0, "216.77", "22700", "0.36480"),
    (geometric(20_000.0), "216.65", "5474.9", "0.088035"),
    (20_000.0, "216.65", "5529.3", "0.088910"),
    (geometric(32_000.0), "228.65", "868.02", "0.013225"),
    (32_000.0, "228.49", "889.06", "0.013555"),
]


@pytest.mark.parametrize("h, T, p, rho", TABLE)
def test_table_values(h, T, p, rho):
    state = standard_atmosphere(h)
    assert_printed(state.T, T)
    assert_printed(state.p, p)
    assert_printed(state.rho, rho)


def test_sea_level_speed_of_sound_and_english_units():
    assert_printed(standard_atmosphere(0.0).a, "340.29")
    T, p, rho, a = standard_atmosphere(0.0, units="english")
    assert_printed(T, "518.67")
    assert_printed(p, "2116.22")
    assert_printed(rho, "0.0023769")
    assert_printed(a, "1116.45")
    si = standard_atmosphere(3_000.0)
    english = standard_atmosphere(3_000.0 / 0.3048, "english")
    assert english.rho == pytest.approx(si.rho * 0.3048**3 / 14.593902937, rel=1e-13)
    assert density(0.0, "english") == rho


def test_layer_base_temperatures_and_pressures():
    """Table 4 of US 1976: T_b [K] and P_b [Pa] at each layer base (geopotential)."""
    bases = [(11e3, 216.65, "22632.06"), (20e3, 216.65, "5474.889"), (32e3, 228.65, "868.0187"),
             (47e3, 270.65, "110.9063"), (51e3, 270.65, "66.93887"), (71e3, 214.65, "3.956420"),
             (84_852.0, 186.946, "0.3733836")]
    for H, T, p in bases:
        state = standard_atmosphere(geometric(H))
        assert state.T == pytest.approx(T, abs=1e-9)
        assert state.p == pytest.approx(float(p), rel=1e-6)


@pytest.mark.parametrize("smooth", [False, True])
def test_continuous_across_every_layer_boundary(smooth):
    for H in BOUNDARIES_GEOPOTENTIAL:
        h = geometric(H)
        below, above = (standard_atmosphere(h + d, smooth=smooth) for d in (-1e-6, 1e-6))
        for name, lo, hi in zip(AtmosphereState._fields, below, above):
            assert hi == pytest.approx(lo, rel=1e-9), (name, H)


def test_hydrostatic_equilibrium():
    """dp/dh = -rho g(h), g = g0 (r0/(r0+h))^2, by central differences inside every layer."""
    step = 0.5
    for h in (-4e3, 3e3, 15e3, 25e3, 40e3, 49e3, 60e3, 78e3, 85e3):
        dp_dh = (standard_atmosphere(h + step).p - standard_atmosphere(h - step).p) / (2 * step)
        g = G0 * (R0 / (R0 + h)) ** 2
        assert dp_dh == pytest.approx(-density(h) * g, rel=1e-7), h


def test_numpy_and_casadi_match_float():
    heights = np.array([[-5e3, 0.0, 1.1e4], [2.5e4, 6e4, 8.6e4]])
    floats = np.array([[list(standard_atmosphere(float(h))) for h in row] for row in heights])
    array = standard_atmosphere(heights)
    assert all(isinstance(v, np.ndarray) and v.shape == (2, 3) for v in array)
    assert isinstance(standard_atmosphere(0.0).T, float)
    np.testing.assert_allclose(np.moveaxis(np.array(array), 0, -1), floats, rtol=1e-14)
    flat = heights.ravel()
    for sym in (casadi.SX.sym("h"), casadi.MX.sym("h")):
        state = standard_atmosphere(sym)
        assert all(isinstance(v, type(sym)) for v in state)
        f = casadi.Function("atm", [sym], list(state))
        values = np.array([[float(v) for v in f(h)] for h in flat])
        np.testing.assert_allclose(values, floats.reshape(-1, 4), rtol=1e-14)
    dm = standard_atmosphere(casadi.DM(flat))
    assert isinstance(dm.rho, casadi.DM)
    np.testing.assert_allclose(np.array(dm.rho).ravel(), floats.reshape(-1, 4)[:, 2], rtol=1e-14)


def test_symbolic_english_matches_numeric():
    h = casadi.SX.sym("h")
    f = casadi.Function("rho", [h], [density(h, "english", smooth=True)])
    assert float(f(20_000.0)) == pytest.approx(density(20_000.0, "english", smooth=True),
                                               rel=1e-14)


def _density_derivatives():
    h = casadi.SX.sym("h")
    outputs = []
    for smooth in (False, True):
        d1 = casadi.jacobian(density(h, smooth=smooth), h)
        outputs += [d1, casadi.jacobian(d1, h)]
    return casadi.Function("drho", [h], outputs)


def test_exact_density_derivative_jumps_at_lapse_rate_changes():
    """rho = p/(R T) with dp/dh continuous and dT/dh stepping: drho/dh jumps by
    -rho (L_above - L_below)/T (L per geometric metre)."""
    derivatives = _density_derivatives()
    lapse_steps = (6.5e-3, 1e-3, 1.8e-3, -2.8e-3, -2.8e-3, 0.8e-3)  # L_above - L_below [K/m]
    for H, lapse_step in zip(BOUNDARIES_GEOPOTENTIAL, lapse_steps):
        h = geometric(H)
        jump = float(derivatives(h + 1e-6)[0] - derivatives(h - 1e-6)[0])
        state = standard_atmosphere(h)
        expected = -state.rho * lapse_step / state.T * (R0 / (R0 + h)) ** 2
        assert jump == pytest.approx(expected, rel=1e-4), H
    h = geometric(11e3)
    jump = float(derivatives(h + 1e-6)[0] - derivatives(h - 1e-6)[0])
    assert abs(jump / float(derivatives(h - 1e-6)[0])) > 0.2  # 23 % at the tropopause


def test_smooth_density_has_continuous_first_and_second_derivatives():
    derivatives = _density_derivatives()
    for H in BOUNDARIES_GEOPOTENTIAL:
        h = geometric(H)
        below, above = derivatives(h - 1e-6), derivatives(h + 1e-6)
        for k in (2, 3):
            assert float(above[k]) == pytest.approx(float(below[k]), rel=1e-6, abs=1e-20), (H, k)
    # The exact derivative is recovered away from the 100 m blend zones.
    for h in (5e3, 15e3, 40e3, 80e3):
        d = derivatives(h)
        assert float(d[2]) == pytest.approx(float(d[0]), rel=1e-12)


def test_smooth_changes_density_by_less_than_a_tenth_of_a_percent():
    h = np.linspace(-5e3, 86e3, 91_001)
    exact, smooth = density(h), density(h, smooth=True)
    change = np.abs(smooth / exact - 1.0)
    assert change.max() < 1e-3
    H = R0 * h / (R0 + h)
    far = np.min(np.abs(H[:, None] - np.array(BOUNDARIES_GEOPOTENTIAL)), axis=1) > 200.0
    assert change[far].max() < 1e-14


@pytest.mark.parametrize("h, units", [(-5_001.0, "si"), (86_001.0, "si"), (np.nan, "si"),
                                       ([0.0, 1e5], "si"), (300_000.0, "english"),
                                       (casadi.DM(-6e3), "si")])
def test_altitude_out_of_range_is_an_error(h, units):
    with pytest.raises(ValueError, match=r"h = .* must lie in \[-?\d+\.?\d*, \d+\.?\d*\]"):
        standard_atmosphere(h, units)


def test_range_ends_are_accepted_and_message_gives_the_range():
    standard_atmosphere([-5e3, 86e3])
    standard_atmosphere(-5e3 / 0.3048, "english")
    with pytest.raises(ValueError, match=r"\[-5000, 86000\] m"):
        density(1e5)
    with pytest.raises(ValueError, match=r"\[-16404.2, 282152\] ft"):
        density(-2e4, "english")


def test_unknown_units_is_an_error():
    with pytest.raises(ValueError, match="units"):
        standard_atmosphere(0.0, units="metric")
