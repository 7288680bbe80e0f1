"""Tabulated coefficients in aircraft data files: schema and loader agree, the model uses them.

Independent routes: the Navion with its linear coefficients rewritten as tables (linear
in the data, so every method reproduces them) must give the same right-hand side, trim
and outputs as the Navion file; a random 2-D table's coefficient is compared with scipy
at the model's own α and Mach (α = atan2(w, u), Mach = V / a(h) computed here).
"""

import copy
import dataclasses
import json
import math
import pickle

import jsonschema
import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

import aerotraj
from aerotraj import atmosphere
from aerotraj.aero import aircraft_data as ad
from aerotraj.aero.aircraft_data import AircraftData, AircraftDataError, TabulatedCoefficient
from aerotraj.models import aircraft_model

NAVION = json.loads((ad.SCHEMA_PATH.parent / "navion.json").read_text(encoding="utf-8"))
VALIDATOR = jsonschema.Draft202012Validator(ad.SCHEMA)
ALPHAS = [-0.2, -0.1, 0.0, 0.05, 0.15, 0.3]


def with_coefficients(**entries):
    data = copy.deepcopy(NAVION)
    data["coefficients"].update(entries)
    return data


def table(over, breakpoints, values, **options):
    return {"table": {"over": over, "breakpoints": breakpoints, "values": values, **options}}


def tabulated_navion(method):
    """The Navion with CL0 + CL_alpha α, Cm0 + Cm_alpha α over alpha and Cm_de over mach."""
    c = NAVION["coefficients"]
    mach = [0.1, 0.15, 0.2, 0.25, 0.3]
    return with_coefficients(
        CL0=table(["alpha"], [ALPHAS], [c["CL0"] + c["CL_alpha"] * a for a in ALPHAS], method=method,
                  extrapolate="linear"),
        CL_alpha=0.0,
        Cm0=table(["alpha", "de"], [ALPHAS, [-0.4, -0.1, 0.0, 0.2, 0.4]],
                  [[c["Cm_alpha"] * a] * 5 for a in ALPHAS], method=method, extrapolate="linear"),
        Cm_alpha=0.0,
        Cm_de=table(["mach"], [mach], [c["Cm_de"]] * len(mach), method=method),
        Cl_p=table(["p", "h"], [[-1.0, -0.5, 0.0, 0.5, 1.0], [-1000.0, 0.0, 1000.0, 5000.0]],
                   [[c["Cl_p"]] * 4] * 5, method=method))


def random_states(rng, count):
    for _ in range(count):
        x = {"u": rng.uniform(150, 200), "v": rng.uniform(-5, 5), "w": rng.uniform(-10, 20),
             "p": rng.uniform(-0.3, 0.3), "q": rng.uniform(-0.2, 0.2), "r": rng.uniform(-0.2, 0.2),
             "x_f": 0.0, "y_f": 0.0, "z_f": rng.uniform(-800, 0), "phi": rng.uniform(-0.5, 0.5),
             "theta": rng.uniform(-0.2, 0.3), "psi": rng.uniform(-1, 1)}
        u = {"de": rng.uniform(-0.2, 0.2), "da": rng.uniform(-0.1, 0.1), "dr": rng.uniform(-0.1, 0.1),
             "T": rng.uniform(0, 400)}
        yield x, u


@pytest.mark.parametrize("method", ["linear", "pchip", "cubic"])
def test_tabulated_navion_is_the_navion(method):
    data = tabulated_navion(method)
    VALIDATOR.validate(data)
    tabulated = AircraftData.from_dict(data, origin="tabulated.json")
    assert isinstance(tabulated.coefficients["CL0"], TabulatedCoefficient)
    reference, model = aircraft_model("navion"), aircraft_model(tabulated)
    for x, u in random_states(np.random.default_rng(7), 12):
        expected, got = reference.derivatives(x, u), model.derivatives(x, u)
        for name in expected:
            assert got[name] == pytest.approx(expected[name], rel=1e-12, abs=1e-12), name
        outputs = model.evaluate_outputs(x, u)
        for name, value in reference.evaluate_outputs(x, u).items():
            assert outputs[name] == pytest.approx(value, rel=1e-12, abs=1e-12), name


def test_tabulated_navion_trims_and_linearizes_as_the_navion():
    model = aircraft_model(AircraftData.from_dict(tabulated_navion("cubic")))
    point, expected = (aerotraj.trim(m, aerotraj.Level(V=176.0, h=0.0)) for m in (model, aircraft_model("navion")))
    assert point.success
    for name, value in expected.x.items():
        assert point.x[name] == pytest.approx(value, rel=1e-9, abs=1e-9), name
    for name, value in expected.u.items():
        assert point.u[name] == pytest.approx(value, rel=1e-9, abs=1e-9), name
    lin, lin_expected = aerotraj.linearize(point), aerotraj.linearize(expected)
    np.testing.assert_allclose(lin.A, lin_expected.A, rtol=1e-8, atol=1e-9)
    np.testing.assert_allclose(lin.B, lin_expected.B, rtol=1e-8, atol=1e-9)


def test_a_2d_table_over_alpha_and_mach_matches_scipy_at_the_models_own_alpha_and_mach():
    rng = np.random.default_rng(3)
    mach = [0.1, 0.14, 0.18, 0.22, 0.26]
    values = (NAVION["coefficients"]["CD0"] + 0.02 * rng.normal(size=(len(ALPHAS), len(mach)))).tolist()
    data = with_coefficients(CD0=table(["alpha", "mach"], [ALPHAS, mach], values))
    del data["performance"]         # the random drag is no longer the polar's
    VALIDATOR.validate(data)
    model = aircraft_model(AircraftData.from_dict(data))
    reference = RegularGridInterpolator([ALPHAS, mach], np.array(values), method="cubic_legacy")
    c = NAVION["coefficients"]
    for x, u in random_states(np.random.default_rng(8), 10):
        V = math.sqrt(x["u"] ** 2 + x["v"] ** 2 + x["w"] ** 2)
        alpha = math.atan2(x["w"], x["u"])
        M = V / float(atmosphere.standard_atmosphere(-x["z_f"], "english", smooth=True).a)
        u_hat = (V - NAVION["reference"]["V"]) / NAVION["reference"]["V"]
        expected = float(reference([alpha, M])[0]) + c["CD_alpha"] * alpha + c["CD_u"] * u_hat
        assert model.evaluate_outputs(x, u)["CD"] == pytest.approx(expected, abs=1e-12)


def test_a_table_over_mach_keeps_the_altitude_in_the_atmosphere():
    data = with_coefficients(Cm_de=table(["mach"], [[0.1, 0.2, 0.3, 0.4]], [-0.9, -0.92, -0.95, -1.0]))
    model = aircraft_model(AircraftData.from_dict(data))
    x, u = next(random_states(np.random.default_rng(1), 1))
    with pytest.raises(Exception, match="tabulated over mach"):
        model.check({**x, "z_f": 400000.0}, u)


def test_tables_survive_pickling_and_compare_equal():
    """As the envelope ships a file's fields to its workers: coefficients as a plain dict."""
    first = AircraftData.from_dict(tabulated_navion("pchip"))
    fields = {f.name: getattr(first, f.name) for f in dataclasses.fields(first)}
    fields["coefficients"] = dict(first.coefficients)
    again = AircraftData(**pickle.loads(pickle.dumps(fields)))
    assert again == first and hash(again.coefficients["CL0"].table) == hash(first.coefficients["CL0"].table)
    assert again.coefficients["CL0"].at({"alpha": 0.1}) == first.coefficients["CL0"].at({"alpha": 0.1})
    assert again != AircraftData.from_dict(tabulated_navion("cubic"))


def test_drag_polar_is_checked_along_the_tabulated_lift_line():
    # the Navion's polar holds for its lift line written as a table ...
    AircraftData.from_dict(tabulated_navion("linear"))
    # ... and fails for a line with a different slope at the reference, as for numbers
    c = NAVION["coefficients"]
    steeper = with_coefficients(CL0=table(["alpha"], [ALPHAS], [c["CL0"] + 5.0 * a for a in ALPHAS],
                                          method="linear"), CL_alpha=0.0)
    with pytest.raises(AircraftDataError, match="the polar gives CD_alpha") as error:
        AircraftData.from_dict(steeper)
    assert error.value.field == "performance.drag_polar"


GRID = [[-0.2, 0.0, 0.2, 0.4]]
BAD_FILES = [
    # (entry of CL0, field named, message; rejected by the schema too?)
    (table(["alpha"], GRID, [0.1, 0.2, 0.3]), "coefficients.CL0.table.values",
     r"shape \(3,\) but the breakpoints' is \(4,\)", False),
    (table(["alpha", "mach"], [GRID[0], [0.1, 0.2, 0.3, 0.4]], [[0.1] * 4] * 3),
     "coefficients.CL0.table.values", r"\(3, 4\) but the breakpoints' is \(4, 4\) \(4 alpha x 4 mach\)", False),
    (table(["alpha", "mach"], [GRID[0], [0.1, 0.2]], [[0.1, 0.2], [0.3], [0.1, 0.2], [0.1, 0.2]],
           method="linear"), "coefficients.CL0.table.values[1]", "every row holds one value", False),
    (table(["alpha"], [[-0.2, 0.2, 0.0, 0.4]], [0.1, 0.2, 0.3, 0.4]), "coefficients.CL0.table.breakpoints",
     "not strictly increasing", False),
    (table(["alpha"], [[-0.2, 0.0, 0.2]], [0.1, 0.2, 0.3]), "coefficients.CL0.table.breakpoints",
     "method 'cubic' needs at least 4", False),
    (table(["alpha", "mach"], GRID, [0.1, 0.2, 0.3, 0.4]), "coefficients.CL0.table.breakpoints",
     "expected 2 list", False),
    (table(["alpfa"], GRID, [0.1, 0.2, 0.3, 0.4]), "coefficients.CL0.table.over", "use one of", True),
    (table(["alpha", "alpha"], GRID * 2, [[0.1] * 4] * 4), "coefficients.CL0.table.over", "twice", True),
    (table(["alpha"], GRID, [0.1, "x", 0.3, 0.4]), "coefficients.CL0.table.values[1]", "expected a number", True),
    (table(["alpha"], GRID, [0.1, True, 0.3, 0.4]), "coefficients.CL0.table.values[1]", "expected a number", True),
    (table(["alpha"], GRID, [0.1, 0.2, 0.3, 0.4], method="spline"), "coefficients.CL0.table.method", "use one of",
     True),
    (table(["alpha"], GRID, [0.1, 0.2, 0.3, 0.4], extrapolate="hold"), "coefficients.CL0.table.extrapolate",
     "use one of", True),
    ({"table": {"over": ["alpha"], "values": [0.1]}}, "coefficients.CL0.table.breakpoints", "missing required", True),
    ({"table": {"over": ["alpha"], "breakpoints": GRID, "values": [0.1] * 4, "kind": "x"}},
     "coefficients.CL0.table.kind", "unknown key", True),
    ({"tabel": {}}, "coefficients.CL0.tabel", "unknown key", True),
    ([0.1, 0.2], "coefficients.CL0", "expected a number or a table", True),
]


@pytest.mark.parametrize("entry, field, message, schema_rejects", BAD_FILES,
                         ids=[f"{f}:{m}" for _, f, m, _ in BAD_FILES])
def test_bad_tables_in_a_file_name_the_field(entry, field, message, schema_rejects):
    data = with_coefficients(CL0=entry, CL_alpha=0.0)
    with pytest.raises(AircraftDataError, match=message) as error:
        AircraftData.from_dict(data, origin="bad.json")
    assert error.value.field == field
    # the schema rejects all it can express; shapes and order only the loader sees
    assert VALIDATOR.is_valid(data) is not schema_rejects


def test_the_format_page_documents_the_table_form_from_the_schema():
    for text in ("``table.over``", "``table.method``", "``mach``", "Tabulated coefficients"):
        assert text in ad.__doc__
    assert ad.TABLE_VARIABLES == tuple(ad.SCHEMA["$defs"]["table_variables"]["enum"])
