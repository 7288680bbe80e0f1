"""Issue 9, "no false no answer": a failed pre-check never vetoes a reachable target.

`aerotraj bow-elevation --wind 150 --range 50` used to say "no answer" because the
maximum-range NLP did not converge; a scipy shooting written here (solve_ivp of 7.3.35
with the wind in the position rates, 7.3.14, and brentq on θ0) hits those targets. A
target is reported unreachable only when proven: beyond a converged maximum range or
above a converged envelope.
"""

import json
import math

import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from aerotraj import cli
from aerotraj.launch import LaunchResult, ProjectileLaunch

K = dict(K0=0.00061, K1=0.0058, K2=0.00059, K3=0.0016, K4=0.0064)
G, V0 = 32.174, 210.0


def scipy_low_arc(R, headwind, H=0.0):
    """θ0 [rad] of the low arc: the first sign change of the height miss over a θ0 grid, then brentq."""
    V_wx = -headwind

    def rhs(_, y):
        u, w, q, x, z, th = y
        s, c = math.sin(th), math.cos(th)
        return [-K["K0"] * u * u - K["K1"] * w * w - G * s - q * w, -K["K2"] * u * w + G * c + q * u,
                -K["K3"] * u * w - K["K4"] * q * u, u * c + w * s + V_wx, -u * s + w * c, q]

    def miss(theta0):
        at = lambda _, y: y[3] - R                         # noqa: E731
        at.terminal, at.direction = True, 1
        y0 = [V0 - math.cos(theta0) * V_wx, -math.sin(theta0) * V_wx, 0.0, 0.0, 0.0, theta0]  # 7.3.36 + wind
        sol = solve_ivp(rhs, (0.0, 20.0), y0, method="DOP853", rtol=1e-12, atol=1e-12, events=at)
        return -sol.y_events[0][0][4] - H

    grid = [math.radians(d) for d in (0.0, 2.0, 4.0, 6.0, 8.0, 10.0)]
    lo = next(a for a, b in zip(grid, grid[1:]) if miss(a) < 0 < miss(b))
    return brentq(miss, lo, lo + math.radians(2.0), xtol=1e-13)


#: wind [ft/s, headwind positive], range [ft]: the cases of issue 9 (and a still-air control)
CASES = [(150.0, 150.0), (210.0, 150.0), (300.0, 150.0), (-200.0, 150.0), (0.0, 150.0)]


@pytest.mark.parametrize("wind,R", CASES)
def test_no_false_no_answer_against_scipy_shooting(wind, R):
    res = ProjectileLaunch().elevation(R, wind=wind)
    assert res.success, res.message
    reference = scipy_low_arc(R, wind)
    print(f"wind {wind:+6.0f} ft/s, {R / 3:g} yd: θ0 = {math.degrees(res.elevation):.9f}°, scipy "
          f"{math.degrees(reference):.9f}°")
    assert math.degrees(res.elevation - reference) == pytest.approx(0.0, abs=1e-6)     # mesh error at 300 ft/s: 5e-7°


def test_issue_9_number_on_the_console(tmp_path):
    assert cli.main(["bow-elevation", "--wind", "150", "--range", "50", "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["success"] and result["elevation_deg"] == pytest.approx(3.7697, abs=1e-4)


def failing_max_range(*args, **kwargs):
    return LaunchResult(False, "maximum range: planted failure", math.nan, math.nan, 0.0)


def test_a_failed_pre_check_vetoes_nothing(monkeypatch):
    launch = ProjectileLaunch()
    monkeypatch.setattr(launch, "max_range", failing_max_range)
    monkeypatch.setattr(launch, "_direct_low_arc", lambda *a: None)      # force the careful path
    res = launch.elevation(150.0, wind=150.0)
    assert res.success, res.message
    assert math.degrees(res.elevation) == pytest.approx(math.degrees(scipy_low_arc(150.0, 150.0)), abs=1e-7)


def test_unreachable_only_when_proven(monkeypatch):
    launch = ProjectileLaunch()
    beyond = launch.elevation(300.0, speed=90.0)          # 100 yd at 90 ft/s: beyond the converged maximum range
    assert not beyond.success and "beyond the maximum range 74.8" in beyond.message
    # with the maximum range unknown, the converged envelope proves it (the highest point at 100 yd is
    # below the ground) and the message gives that best figure
    monkeypatch.setattr(launch, "max_range", failing_max_range)
    res = launch.elevation(300.0, speed=90.0)
    assert not res.success and "above the highest point any launch reaches" in res.message
    # with neither check converged, the answer says so rather than "unreachable"
    monkeypatch.setattr(launch, "envelope", lambda *a, **k: None)
    res = launch.elevation(300.0, speed=90.0)
    assert not res.success and "not proven" in res.message


def test_direct_low_arc_is_checked_to_be_the_low_arc():
    """dθ0/dH > 0 on the low arc; a range-domain root on the high arc (79° at 100 yd) is told apart."""
    launch = ProjectileLaunch()
    data = launch._data(0.0, None, 0.0)
    target = launch.solver("target", launch.target_intervals(300.0))
    low = launch.elevation(300.0)
    assert launch.on_low_arc(target, low.solution, {**data, "R": 300.0})
    high = launch.elevation(300.0, arc="high")
    guess = launch.simulated_guess(high.elevation, data)
    guess.pop("R")
    sol = target.solve({"R": 300.0}, guess=guess, bounds={"theta0": (math.radians(30), math.radians(89))},
                       solver="ipopt")
    assert sol.success and sol.variables["theta0"] > math.radians(75)
    assert not launch.on_low_arc(target, sol, {**data, "R": 300.0})


def test_above_the_vacuum_apex_in_still_air_is_out_of_reach():
    """In still air drag only removes energy: no target above V0²/2g (685.3 ft at 210 ft/s) is reachable."""
    res = ProjectileLaunch().elevation(300.0, height=V0**2 / (2 * G) + 0.1)
    assert not res.success and "out of reach" in res.message and "8224 in" in res.message
    assert res.solution is None                            # proven without a solve
