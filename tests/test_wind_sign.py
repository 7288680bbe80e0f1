"""One wind, one sign: every wind input checked against physics, not against the code.

* ``Wind.vector`` is the book's physical vector (7.3.14): a headwind blows toward −x_f.
* Galilean invariance: a uniform wind W is the still-air flight of the same air-relative
  state, carried along by W t (7.1.1), so x_f(t) − W t and z_f(t) match the still-air run.
* A headwind needs more elevation than still air, a tailwind less, whichever way given.
* The console's ``--wind 5`` (headwind, as archers say) is the library's ``Wind(head=5)``.
"""

import json
import math

import numpy as np
import pytest

from aerotraj import cli
from aerotraj.launch import ProjectileLaunch, launch_state
from aerotraj.model import ModelInputError
from aerotraj.models import Wind
from aerotraj.models.projectile import ARROW_7_3_4
from aerotraj.models.wind import along_wind
from aerotraj.ocp import ProblemError
from aerotraj.simulate import simulate
from aerotraj.units import convert


def test_vector_is_the_physical_wind_and_from_vector_inverts_it():
    w = Wind(head=4.0, cross=3.0, vertical=2.0)
    assert w.vector == (-4.0, 3.0, -2.0)        # blowing toward −x_f, +y_f (right), −z_f (up)
    assert Wind.from_vector(*w.vector) == w
    assert along_wind(5.0) == -5.0 and along_wind(Wind.from_vector(7.0)) == 7.0


def test_planar_wind_refuses_what_the_plane_cannot_hold():
    for bad in (Wind(cross=1.0), Wind(vertical=1.0), Wind(profile="power")):
        with pytest.raises(ModelInputError, match="Launch3D"):
            along_wind(bad)
    with pytest.raises(ModelInputError, match="wind must be"):
        along_wind("north")
    with pytest.raises(ProblemError, match="Launch3D"):
        ProjectileLaunch().elevation(300.0, wind=Wind(cross=2.0))


def test_uniform_wind_is_the_still_air_flight_carried_along():
    model, W, theta0 = ARROW_7_3_4.model(), -12.0, 0.2          # a 12 ft/s headwind
    x0 = {**launch_state(200.0, theta0, W), "x_f": 0.0, "z_f": 0.0}
    # the launch state by hand: ground velocity R_be [u, w] + V_w along the launch axis
    c, s = math.cos(theta0), math.sin(theta0)
    ground = np.array([c * x0["u"] + s * x0["w"] + W, -s * x0["u"] + c * x0["w"]])
    np.testing.assert_allclose(ground, 200.0 * np.array([c, -s]), atol=1e-12)
    windy = simulate(model, x0, p={"V_wx": W}, span=(0.0, 1.5), grid=31)
    still = simulate(model, x0, p={"V_wx": 0.0}, span=(0.0, 1.5), grid=31)
    t = windy["t"]
    np.testing.assert_allclose(windy["x_f"] - W * t, still["x_f"], atol=1e-6)
    np.testing.assert_allclose(windy["z_f"], still["z_f"], atol=1e-6)
    assert windy["x_f"][-1] < still["x_f"][-1] - 17.0                # the headwind took 18 ft


def test_headwind_raises_the_elevation_in_every_spelling():
    launch = ProjectileLaunch()
    still = launch.elevation(300.0).elevation
    for head in (10.0, Wind(head=10.0), Wind.from_vector(-10.0)):
        assert launch.elevation(300.0, wind=head).elevation > still
    for tail in (-10.0, Wind(head=-10.0), Wind.from_vector(10.0)):
        assert launch.elevation(300.0, wind=tail).elevation < still


def test_console_wind_5_is_the_library_headwind_of_5(tmp_path):
    assert cli.main(["bow-elevation", "--wind", "5", "--out", str(tmp_path), "--quiet"]) == 0
    result = json.loads((tmp_path / "result.json").read_text())
    R = convert(100.0, "yd", "ft")
    lib = ProjectileLaunch().elevation(R, wind=Wind(head=5.0)).elevation
    still = ProjectileLaunch().elevation(R).elevation
    assert result["elevation_deg"] == pytest.approx(math.degrees(lib), abs=1e-6)
    assert abs(result["elevation_deg"] - math.degrees(still)) > 1e-3
