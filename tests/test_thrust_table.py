"""A table of the thrust available (``performance.thrust_available.T_max`` over mach and h)
in an aircraft data file: the schema and the loader agree on it, a table equal to the
number × lapse at its grid gives the same trims, limits and envelope as the number (a
second route), and a table over Mach sets the thrust-limited top speed that a hand
solution of the level-flight equations with scipy's brentq gives."""

import copy
import json
import math

import casadi as ca
import jsonschema
import numpy as np
import pytest
from scipy.optimize import brentq

from aerotraj import atmosphere
from aerotraj.aero import aircraft_data as ad
from aerotraj.aero.aircraft_data import AircraftData, AircraftDataError, TabulatedCoefficient
from aerotraj.envelope import envelope_boundary
from aerotraj.models.aircraft import aircraft_model
from aerotraj.trim import Level, trim

NAVION = json.loads((ad.SCHEMA_PATH.parent / "navion.json").read_text(encoding="utf-8"))
VALIDATOR = jsonschema.Draft202012Validator(ad.SCHEMA)
HEIGHTS = [0.0, 5000.0, 10000.0, 15000.0, 20000.0, 25000.0]
MACHS = [0.05, 0.15, 0.3, 0.45]


def with_thrust(thrust_available):
    data = copy.deepcopy(NAVION)
    data["performance"]["thrust_available"] = thrust_available
    return data


def sigma(h):
    """ρ/ρ_ref from the US 1976 troposphere closed form, English units."""
    return (1 - 6.87559e-6 * h) ** 4.25588 * 0.0023769 / NAVION["reference"]["rho"]


def speed_of_sound(h):
    """US 1976 troposphere, English units: a = sqrt(γ R T), T = 518.67 (1 − 6.87559e-6 h) °R."""
    return math.sqrt(1.4 * 1716.49 * 518.67 * (1 - 6.87559e-6 * h))


def lapse_table():
    """462 ρ(h)/ρ_ref at each altitude, the same at every Mach number: the number × lapse,
    tabulated (ρ the model's own atmosphere, so the two routes meet exactly at the grid)."""
    rho = [float(atmosphere.density(h, "english", smooth=True)) / NAVION["reference"]["rho"] for h in HEIGHTS]
    values = [[462.0 * r for r in rho] for _ in MACHS]
    return {"T_max": {"table": {"over": ["mach", "h"], "breakpoints": [MACHS, HEIGHTS], "values": values}}}


MACH_TABLE = {"T_max": {"table": {"over": ["mach"], "breakpoints": [[0.1, 0.2, 0.3]],
                                  "values": [560.0, 430.0, 260.0], "method": "linear"}},
              "density_exponent": 1.0}


def test_schema_and_loader_accept_a_thrust_table():
    for thrust in (lapse_table(), MACH_TABLE):
        data = with_thrust(thrust)
        VALIDATOR.validate(data)
        loaded = AircraftData.from_dict(data)
        assert isinstance(loaded.performance.T_max, TabulatedCoefficient)
    assert AircraftData.from_dict(with_thrust(lapse_table())).performance.density_exponent == 0.0
    assert "over mach and/or h" in ad.__doc__                 # the generated field table documents it


BAD = [("over alpha", {"T_max": {"table": {"over": ["alpha"], "breakpoints": [[0.0, 0.1]],
                                            "values": [400.0, 300.0], "method": "linear"}}},
         "T_max.table.over"),
       ("lapsed twice", {**lapse_table(), "density_exponent": 0.7}, "thrust_available.density_exponent"),
       ("unknown key", {"T_max": {"table": {"over": ["h"], "breakpoints": [[0.0, 1e4]], "values": [400.0, 300.0],
                                            "lapse": 1}}}, "T_max.table.lapse"),
       ("method", {"T_max": {"table": {"over": ["h"], "breakpoints": [[0.0, 1e4]], "values": [400.0, 300.0],
                                       "method": "spline"}}}, "T_max.table.method")]


@pytest.mark.parametrize("thrust, field", [b[1:] for b in BAD], ids=[b[0] for b in BAD])
def test_schema_and_loader_reject_the_same_thrust_tables(thrust, field):
    data = with_thrust(thrust)
    assert not VALIDATOR.is_valid(data)
    with pytest.raises(AircraftDataError, match=field.replace(".", r"\.")) as err:
        AircraftData.from_dict(data)
    assert err.value.field.startswith("performance.thrust_available")


@pytest.mark.parametrize("values, field", [([400.0, 300.0], "T_max.table.values"),     # 2 values, 3 breakpoints
                                           ([400.0, 300.0, -1.0], "T_max.table.values")])  # not positive
def test_loader_checks_the_values_of_a_thrust_table(values, field):
    data = with_thrust({"T_max": {"table": {"over": ["h"], "breakpoints": [[0.0, 1e4, 2e4]], "values": values,
                                                     "method": "linear"}}})
    with pytest.raises(AircraftDataError, match=field.replace(".", r"\.")):
        AircraftData.from_dict(data)


def test_thrust_available_of_a_table_needs_the_flight():
    table = AircraftData.from_dict(with_thrust(MACH_TABLE))
    h, V = 5000.0, 0.25 * speed_of_sound(5000.0)
    rho = NAVION["reference"]["rho"] * sigma(h)
    assert table.thrust_available(rho, {"V": V, "h": h}) == pytest.approx(345.0 * sigma(h), rel=1e-4)
    with pytest.raises(ValueError, match="flight must give 'V' and 'h'"):
        table.thrust_available(rho)


@pytest.fixture(scope="module")
def models():
    numeric = aircraft_model(AircraftData.from_dict(NAVION), density="atmosphere")
    tabulated = aircraft_model(AircraftData.from_dict(with_thrust(lapse_table())), density="atmosphere")
    return numeric, tabulated


def test_tabulated_lapse_gives_the_numbers_trims(models):
    numeric, tabulated = models
    for h in HEIGHTS[:3]:
        for V in (150.0, 300.0):                        # within the thrust, then beyond it
            a, b = trim(numeric, Level(V, h)), trim(tabulated, Level(V, h))
            assert (a.status, a.limiting) == (b.status, b.limiting)
            assert a.message == b.message              # "... exceeds the N lbf available ..." alike
            assert b["T"] == pytest.approx(a["T"], rel=1e-9)
    assert "exceeds the" in trim(tabulated, Level(300.0, 0.0)).message


def test_tabulated_lapse_gives_the_numbers_limit_bound(models):
    numeric, tabulated = models
    bounds = [next(b for b in m.limit_bounds() if b[3] == "performance.thrust_available") for m in models]
    f = [ca.Function("g", [m.x, m.u, m.p], [expr]) for m, (expr, *_) in zip(models, bounds)]
    for h in HEIGHTS:
        for V in (100.0, 250.0):
            x = np.zeros(12)
            x[0], x[8] = V, -h                         # u = V along x, z_f = −h
            u = np.array([0.0, 0.0, 0.0, 400.0])
            values = [float(g(x, u, m.parameter_vector())) for g, m in zip(f, models)]
            assert values[1] == pytest.approx(values[0], rel=1e-9, abs=1e-9)
            assert 400.0 - values[0] == pytest.approx(462.0 * sigma(h), rel=2e-3)   # the 5-digit closed form


def test_tabulated_lapse_gives_the_numbers_top_speed(models):
    numeric, tabulated = models
    a, b = (envelope_boundary(m, HEIGHTS[:3], ceiling_tol=1.0) for m in models)
    np.testing.assert_allclose(b.V_max, a.V_max, rtol=1e-6)
    np.testing.assert_allclose(b.V_min, a.V_min, rtol=1e-6)
    assert b.max_limit == a.max_limit == ("thrust",) * 3
    assert b.ceiling == pytest.approx(a.ceiling, rel=5e-3)  # between grid points the spline is not the power law


def level_thrust_required(V, h):
    """Thrust control for steady level flight of the Navion's derivative model, by hand.

    Stability-axis body frame, θ = α, no rates: Cm = Cm_α α + Cm_δe δe = 0 gives δe;
    Z: q̄S(CD sin α + CL cos α) = W − T sin α ... with T along x_b; solved with X for (α, T).
    """
    c, S, W = NAVION["coefficients"], NAVION["geometry"]["S"], NAVION["mass"]["W"]
    qS = 0.5 * NAVION["reference"]["rho"] * sigma(h) * V * V * S

    def coefficients(alpha):
        de = -c["Cm_alpha"] * alpha / c["Cm_de"]
        return c["CL0"] + c["CL_alpha"] * alpha + c["CL_de"] * de, c["CD0"] + c["CD_alpha"] * alpha

    def thrust(alpha):                                 # X = 0: qS(−CD cos α + CL sin α) + T − W sin θ = 0
        CL, CD = coefficients(alpha)
        return qS * (CD * math.cos(alpha) - CL * math.sin(alpha)) + W * math.sin(alpha)

    def z_force(alpha):                                # Z = 0: qS(−CD sin α − CL cos α) + W cos θ = 0
        CL, CD = coefficients(alpha)
        return qS * (-CD * math.sin(alpha) - CL * math.cos(alpha)) + W * math.cos(alpha)

    alpha_max = ad.Limits().alpha_max                  # the file has no limits: the defaults
    if z_force(alpha_max) > 0.0:
        return math.inf                                # below the stall speed: no level flight
    return thrust(brentq(z_force, -0.5, alpha_max, xtol=1e-14))


def test_mach_table_sets_the_top_speed_as_the_hand_solution():
    h = 5000.0
    numeric = aircraft_model(AircraftData.from_dict(NAVION), density="atmosphere")
    model = aircraft_model(AircraftData.from_dict(with_thrust(MACH_TABLE)), density="atmosphere")
    boundary = envelope_boundary(model, [h])
    table = lambda V: float(np.interp(V / speed_of_sound(h), [0.1, 0.2, 0.3], [560.0, 430.0, 260.0])) * sigma(h)
    hand = brentq(lambda V: level_thrust_required(V, h) - table(V), 150.0, 330.0, xtol=1e-10)
    assert boundary.max_limit == ("thrust",)
    assert boundary.V_max[0] == pytest.approx(hand, rel=1e-4)
    fast = trim(model, Level(boundary.V_max[0], h), limits=ad.Limits())
    assert fast["T"] == pytest.approx(table(boundary.V_max[0]), rel=1e-4)
    assert abs(envelope_boundary(numeric, [h]).V_max[0] / hand - 1) > 0.02    # the table changed it


def mach_table_thrust(V, h):
    """The MACH_TABLE thrust available by hand: linear in Mach, clamped, lapsed by σ(h)."""
    return float(np.interp(V / speed_of_sound(h), [0.1, 0.2, 0.3], [560.0, 430.0, 260.0])) * sigma(h)


def test_mach_table_trims_within_the_thrust_at_the_conditions_speed():
    h = 5000.0
    model = aircraft_model(AircraftData.from_dict(with_thrust(MACH_TABLE)), density="atmosphere")
    hand = brentq(lambda V: level_thrust_required(V, h) - mach_table_thrust(V, h), 150.0, 330.0, xtol=1e-10)
    assert trim(model, Level(0.99 * hand, h)).success
    fast = trim(model, Level(1.01 * hand, h))
    assert fast.status == "limited" and fast.limiting == ("T_max",)
    assert f"exceeds the {mach_table_thrust(1.01 * hand, h):.4g}" in fast.message


def test_mach_table_sets_the_ceiling_as_the_hand_solution():
    model = aircraft_model(AircraftData.from_dict(with_thrust(MACH_TABLE)), density="atmosphere")
    ceiling = envelope_boundary(model, [0.0], ceiling_tol=1.0).ceiling

    def excess(h):                                   # greatest excess thrust over speed, by hand
        speeds = np.linspace(80.0, 260.0, 721)
        return max(mach_table_thrust(V, h) - level_thrust_required(V, h) for V in speeds)

    hand = brentq(excess, 10000.0, 40000.0, xtol=1.0)
    assert ceiling == pytest.approx(hand, rel=5e-3)   # the 5-digit closed-form σ and a 0.25 ft/s scan


def test_trim_thrust_available_of_a_table_needs_the_speed():
    from aerotraj.trim.thrust import thrust_available

    model = aircraft_model(AircraftData.from_dict(with_thrust(MACH_TABLE)), density="atmosphere")
    p = dict(zip(model.parameter_names, model.parameter_vector()))
    V = 0.25 * speed_of_sound(5000.0)
    assert thrust_available(model, 5000.0, p, V) == pytest.approx(mach_table_thrust(V, 5000.0), rel=1e-4)
    with pytest.raises(ValueError, match="V must be given"):
        thrust_available(model, 5000.0, p)
