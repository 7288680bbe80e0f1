"""aerotraj's trim of imported JSBSim aircraft against JSBSim's own trim (issue 16, item 2).

JSBSim (``tests/jsbsim_reference.py``) trims with ``simulation/do_simple_trim`` (full
trim, latitude 45°, heading north, γ = 0, wings level, gear up, flaps 0); aerotraj trims
the imported model in level flight (:class:`aerotraj.trim.Level`). What must be matched
for the two to describe the same flight, and how:

* the atmosphere: the model's parameters ``rho`` and ``a`` are JSBSim's at that altitude;
* the gravity: JSBSim's Earth rotates and its gravitation is J2; the effective gravity
  (gravitation + centrifugal, :func:`jsbsim_reference.environment`) is along the
  geodetic vertical to 2e-6 rad and is the model's ``g``, with ``W = m g`` for JSBSim's
  mass (the file's W is m × 32.174);
* the configuration JSBSim's systems set (flaps, gear, speed brake, leading-edge flaps,
  stall hysteresis) is held in the model's parameters of those names at JSBSim's values.
  Properties that are functions of the trimmed unknowns (``fcs/elevator-pos-norm``, the
  throttle, a propeller's thrust coefficient) are not copied: that would hand aerotraj
  JSBSim's answer.

JSBSim's propeller torque and the Coriolis acceleration (lateral when flying north) need
a little aileron, rudder and bank in its trim; the imported model has no engine torque,
so the lateral trims differ and are not compared.

Tolerances (the issue's): 0.02° in α, 0.03° in elevator position, 1 lbf in thrust for
the c172p and 0.5 % otherwise.
"""

import math
import re

import numpy as np
import pytest
from scipy.optimize import fsolve

import jsbsim_reference as ref

import aerotraj
from aerotraj.models.aircraft import aircraft_model
from aerotraj.trim import Level

#: Properties JSBSim's systems set that are configuration, not functions of the trim.
CONFIGURATION = re.compile(r"flap|gear|speedbrake|spoiler|stall-hyst|lef-pos")
GEAR_UP = {"gear/gear-cmd-norm": 0.0, "fcs/flap-cmd-norm": 0.0}

#: (aircraft, V [ft/s], h [ft], thrust tolerance [lbf] or None for 0.5 %): kinds of aircraft.
CASES = [
    ("c172p", 110.0, 2000.0, 1.0),            # single piston, slow
    ("c172p", 169.0, 4000.0, 1.0),            # cruise
    ("c172p", 200.0, 8000.0, 1.0),            # fast, higher
    ("737", 780.0, 35000.0, None),            # airliner at cruise (Mach 0.80)
    ("737", 700.0, 25000.0, None),
    ("c310", 300.0, 8000.0, None),            # piston twin
    ("A320", 700.0, 30000.0, None),           # twin jet
    ("F4N", 600.0, 20000.0, None),            # jet fighter
    ("f15", 600.0, 20000.0, None),            # jet fighter
    ("A4", 500.0, 15000.0, None),             # attack jet
]


def _property_of(model, name: str) -> str | None:
    """The JSBSim property a model parameter holds (its description names it)."""
    found = re.search(r"JSBSim property (\S+)", model.var(name).description or "")
    return found.group(1) if found else None


def matched_parameters(model, trim: ref.Trim, env: dict) -> dict:
    """The model parameters that make it fly in JSBSim's world (module docstring)."""
    p = {"rho": env["rho"], "a": env["a"], "g": env["g"], "W": trim.m * env["g"]}
    for name in model.parameter_names:
        prop = _property_of(model, name)
        if prop is not None and CONFIGURATION.search(prop) and prop in trim.held:
            p[name] = trim.held[prop]
    return p


@pytest.fixture(scope="module")
def models():
    cache = {}

    def get(name):
        if name not in cache:
            cache[name] = aircraft_model(f"jsbsim:{name}", density="constant")
        return cache[name]
    return get


@pytest.mark.parametrize("aircraft, V, h, thrust_tol", CASES,
                         ids=lambda v: f"{v:g}" if isinstance(v, float) else str(v))
def test_level_trim_matches_jsbsim(models, aircraft, V, h, thrust_tol):
    model = models(aircraft)
    jsb = ref.trim(aircraft, V, h, properties=GEAR_UP)
    env = ref.environment(aircraft, h)
    point = aerotraj.trim(model, Level(V, h), p=matched_parameters(model, jsb, env))
    assert point.success, point.message
    assert math.degrees(abs(point["alpha"] - jsb.alpha)) <= 0.02
    assert math.degrees(abs(point["de"] - jsb.elevator)) <= 0.03
    assert abs(point["T"] - jsb.total_thrust) <= (thrust_tol or 0.005 * jsb.total_thrust)


def test_matching_the_gravity_matters(models):
    """With the file's W and g = 32.174 (not JSBSim's effective gravity) the c172p's thrust
    is off by more than the tolerance: the comparison can tell the difference."""
    model = models("c172p")
    jsb = ref.trim("c172p", 169.0, 4000.0, properties=GEAR_UP)
    env = ref.environment("c172p", 4000.0)
    wrong = matched_parameters(model, jsb, env)
    wrong.update(g=32.174, W=jsb.W)                 # the flat-Earth standard: 0.04 % heavier
    point = aerotraj.trim(model, Level(169.0, 4000.0), p=wrong)
    right = aerotraj.trim(model, Level(169.0, 4000.0), p=matched_parameters(model, jsb, env))
    assert abs(point["alpha"] - right["alpha"]) > 1e-5
    assert abs(right["alpha"] - jsb.alpha) < abs(point["alpha"] - jsb.alpha)


def test_glider_glide_matches_jsbsim(models):
    """The SGS 1-26 glider has no engine (no throttle: JSBSim's full trim cannot run, and
    aerotraj.trim needs a thrust control): both steady glides are solved for α, γ and
    the elevator, JSBSim's on its own accelerations (:func:`jsbsim_reference.glide_trim`),
    aerotraj's on the imported model's right-hand side (scipy's fsolve)."""
    V, h = 80.0, 3000.0
    model = models("SGS")
    assert "T" not in model.control_names
    jsb = ref.glide_trim("SGS", V, h)
    env = ref.environment("SGS", h)
    p = model.parameter_vector({**matched_parameters(model, jsb, env)})
    f = model.f
    index = {n: i for i, n in enumerate(model.state_names)}

    def steady(z):
        alpha, gamma, de = z
        x = np.zeros(model.nx)
        x[index["u"]], x[index["w"]] = V * math.cos(alpha), V * math.sin(alpha)
        x[index["theta"]], x[index["z_f"]] = alpha + gamma, -h
        u = np.zeros(model.nu)
        u[model.control_names.index("de")] = de
        xdot = np.asarray(f(x, u, p)).ravel()
        return [xdot[index["u"]], xdot[index["w"]], xdot[index["q"]] * 100.0]

    z, info, ok, message = fsolve(steady, [jsb.alpha, jsb.gamma, jsb.elevator], xtol=1e-13, full_output=True)
    assert ok == 1, message
    alpha, gamma, de = z
    assert math.degrees(abs(alpha - jsb.alpha)) <= 0.02
    assert math.degrees(abs(de - jsb.elevator)) <= 0.03
    assert math.degrees(abs(gamma - jsb.gamma)) <= 0.02
