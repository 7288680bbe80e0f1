"""The Model type: naming, numeric evaluation by name, transformations (7.3.37–7.3.39)."""

import math
from dataclasses import FrozenInstanceError

import casadi as ca
import numpy as np
import pytest

from aerotraj.model import Guard, ModelInputError, SingularityError, Var, make_model
from aerotraj.models import ARROW_7_3_4, projectile_model


def arrow():
    return ARROW_7_3_4.model()


def book_7_3_35(x, K, g=32.174):
    """Example 7.3.3's equations 7.3.35, written out by hand."""
    u, w, q, _, _, th = x
    return np.array([
        -K["K0"] * u**2 - K["K1"] * w**2 - g * math.sin(th) - q * w,
        -K["K2"] * u * w + g * math.cos(th) + q * u,
        -K["K3"] * u * w - K["K4"] * q * u,
        u * math.cos(th) + w * math.sin(th),
        -u * math.sin(th) + w * math.cos(th),
        q,
    ])


def test_projectile_model_is_7_3_35():
    model = arrow()
    K = ARROW_7_3_4.constants
    rng = np.random.default_rng(0)
    for _ in range(10):
        x = np.array([rng.uniform(150, 220), rng.uniform(-5, 5), rng.uniform(-1, 1), 0.0, -3.0,
                      rng.uniform(-0.5, 0.5)])
        got = np.asarray(model.f(x, [], model.parameter_vector())).ravel()
        np.testing.assert_allclose(got, book_7_3_35(x, K), rtol=1e-13, atol=1e-13)


def test_names_units_and_lookup():
    model = arrow()
    assert model.state_names == ("u", "w", "q", "x_f", "z_f", "theta")
    assert model.independent.name == "t" and model.independent.unit == "s"
    assert model.var("K3").unit == "1/ft^2"
    assert "V" in model.output_names and "alpha" in model.output_names
    assert isinstance(model["theta"], ca.SX)
    with pytest.raises(KeyError, match="theta"):
        model["thetta"]
    with pytest.raises(FrozenInstanceError):
        model.name = "other"


def test_vectors_by_name_and_errors():
    model = arrow()
    x = model.state_vector(ARROW_7_3_4.initial_state())
    assert x[0] == 210.0 and x[5] == pytest.approx(math.radians(5))
    with pytest.raises(ModelInputError, match="'theta'"):
        model.state_vector({k: v for k, v in ARROW_7_3_4.initial_state().items() if k != "theta"})
    with pytest.raises(ModelInputError, match="unknown state 'thta'.*'theta'"):
        model.state_vector({**ARROW_7_3_4.initial_state(), "thta": 0.0})
    with pytest.raises(ModelInputError, match="5 elements.*6"):
        model.state_vector([1, 2, 3, 4, 5])
    with pytest.raises(ModelInputError, match="'u' is not finite"):
        model.state_vector([math.nan, 0, 0, 0, 0, 0])
    with pytest.raises(ModelInputError, match="'K0' must be a number"):
        model.parameter_vector({"K0": "fast"})
    assert model.parameter_vector({"K0": 0.0})[model.parameter_names.index("K0")] == 0.0


def test_outputs():
    model = arrow()
    out = model.evaluate_outputs({"u": 200.0, "w": 10.0, "q": 0.0, "x_f": 0.0, "z_f": -4.0, "theta": 0.0})
    assert out["V"] == pytest.approx(math.hypot(200, 10))
    assert out["alpha"] == pytest.approx(math.atan2(10, 200))
    assert out["h"] == 4.0


def test_with_independent_is_7_3_37():
    model = arrow()
    ranged = model.with_independent("x_f")
    assert ranged.independent.name == "x_f"
    assert ranged.state_names == ("u", "w", "q", "t", "z_f", "theta")
    assert ranged.var("t").unit == "s"
    x = np.array([205.0, 1.5, 0.01, 0.2, -1.0, 0.05])
    p = model.parameter_vector()
    d_t = np.asarray(model.f(x, [], p)).ravel()
    d_x = np.asarray(ranged.f(x, [], p)).ravel()             # slot 3 is t instead of x_f (unused)
    rate = x[0] * math.cos(x[5]) + x[1] * math.sin(x[5])      # dx_f/dt (7.3.38)
    expected = d_t / rate
    expected[3] = 1 / rate                                     # dt/dx_f (7.3.39)
    np.testing.assert_allclose(d_x, expected, rtol=1e-14)


def test_with_independent_guard_requires_monotonic_range():
    ranged = arrow().with_independent("x_f")
    backwards = {"u": -50.0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": 0.0}
    with pytest.raises(SingularityError, match="monotonically"):
        ranged.derivatives(backwards)


def test_with_independent_rejects_a_state_in_the_equations():
    with pytest.raises(ModelInputError, match="'theta' appears in the right-hand side"):
        arrow().with_independent("theta")


def test_with_independent_round_trip_and_outputs_follow():
    model = arrow()
    model = model.with_outputs(range_yd=(Var("range_yd", "yd", "downrange"), model["x_f"] / 3))
    ranged = model.with_independent("x_f")
    out = ranged.evaluate_outputs({"u": 200.0, "w": 0.0, "q": 0.0, "t": 0.5, "z_f": 0.0, "theta": 0.0}, s=300.0)
    assert out["range_yd"] == pytest.approx(100.0)
    back = ranged.with_independent("t")
    assert back.state_names == model.state_names and back.independent.name == "t"
    x = np.array([205.0, 1.5, 0.01, 12.0, -1.0, 0.05])
    p = model.parameter_vector()
    np.testing.assert_allclose(np.asarray(back.f(x, [], p)), np.asarray(model.f(x, [], p)), rtol=1e-14)


def test_fix_removes_parameters():
    model = arrow()
    vac = model.fix(K0=0.0, K1=0.0, K2=0.0, K3=0.0, K4=0.0)
    assert not set(vac.parameter_names) & {"K0", "K1", "K2", "K3", "K4"}
    x = [200.0, 0.0, 0.0, 0.0, 0.0, 0.3]
    d = vac.derivatives(x)
    assert d["u"] == pytest.approx(-32.174 * math.sin(0.3))
    with pytest.raises(ModelInputError, match="unknown parameter 'K9'"):
        model.fix(K9=1.0)


def test_constructor_validates():
    with pytest.raises(ValueError, match="no rate given"):
        make_model("bad", states=[Var("a"), Var("b")], controls=[], parameters=[], independent=Var("t"),
                   build=lambda s: ({"a": s["b"]}, [], []))
    with pytest.raises(ValueError, match="duplicate"):
        make_model("bad", states=[Var("a")], controls=[], parameters=[Var("a")], independent=Var("t"),
                   build=lambda s: ({"a": 0}, [], []))


def test_guard_on_custom_model():
    model = make_model("sqrt", states=[Var("a")], controls=[], parameters=[], independent=Var("t"),
                       build=lambda s: ({"a": ca.sqrt(s["a"])}, [],
                                        [Guard("positive_a", s["a"], "a must stay positive")]))
    assert model.derivatives([4.0])["a"] == 2.0
    with pytest.raises(SingularityError, match="a must stay positive"):
        model.derivatives([-1.0])


def test_projectile_constants_need_positive_physical_data():
    from aerotraj.models.projectile import projectile_constants, ARROW_DATA
    with pytest.raises(ValueError, match="S_r"):
        projectile_constants(**{**ARROW_DATA, "S_r": -1.0})
    assert projectile_model(**ARROW_7_3_4.constants).np == 8


def test_check_reports_a_violated_guard_without_evaluating():
    ranged = arrow().with_independent("x_f")
    ranged.check({"u": 200.0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": 0.0})
    with pytest.raises(SingularityError, match="monotonically"):
        ranged.check({"u": 200.0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": math.pi})
