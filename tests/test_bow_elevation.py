"""The main job: bow elevation for the Example 7.3.4 arrow (V0 = 210 ft/s, K0 = 0.00061,
K1 = 0.0058, K2 = 0.00059 ft⁻¹, K3 = 0.0016 ft⁻², K4 = 0.0064 ft⁻¹) to hit a target.

Checked against an independent scipy solution (tests/arrow_reference.py: 7.3.35 written
again, solve_ivp flights, brentq on θ0), which also checks aerotraj's CVODES shooting
solver, the vacuum closed form, the convergence order of the collocation scheme, free final time in the
time domain, and by re-simulating the answer.
"""

import json
import math
import re

import numpy as np
import pytest

from aerotraj import cli
from aerotraj.models.projectile import ProjectileCase
from aerotraj.launch import ProjectileLaunch, launch_state
from aerotraj.ocp.shooting import ShootingSolver

import arrow_reference as scipy_arrow

G = 32.174
R100 = 300.0                                    # 100 yd [ft]


@pytest.fixture(scope="module")
def launch():
    return ProjectileLaunch()


@pytest.fixture(scope="module")
def shooting():
    """The independent scipy roots (DOP853 at rtol 1e-12, brentq): both arcs to 100 yd."""
    low = scipy_arrow.elevation(R100)
    return {"low": low, "high": scipy_arrow.high_arc_elevation(R100),
            "low_time": scipy_arrow.at_range(low, R100)[0]}


def test_cvodes_shooting_solver_matches_the_scipy_root(launch, shooting):
    # aerotraj's shooting reference (CVODES + Newton) against scipy, not against itself
    low = ShootingSolver(launch.statement("target")).solve({"R": R100}, guess={"theta0": 0.12})
    high = ShootingSolver(launch.statement("target_time")).solve(
        {"R": R100}, guess={"theta0": math.radians(79.3), "T": 11.0})
    assert low.success and high.success, (low.message, high.message)
    assert math.degrees(low.variables["theta0"] - shooting["low"]) == pytest.approx(0.0, abs=1e-9)
    assert math.degrees(high.variables["theta0"] - shooting["high"]) == pytest.approx(0.0, abs=1e-8)


def test_low_arc_default_discretisation_matches_shooting_to_1e7_degree(launch, shooting):
    res = launch.elevation(R100, arc="low")
    assert res.success, res.message
    err = math.degrees(res.elevation - shooting["low"])
    print(f"low arc θ0 = {math.degrees(res.elevation):.10f}°, shooting {math.degrees(shooting['low']):.10f}°, "
          f"difference {err:.2e}°")
    assert abs(err) < 1e-7
    assert 7.0 < math.degrees(res.elevation) < 7.4            # above the vacuum 6.31°: drag
    assert res.time_of_flight == pytest.approx(shooting["low_time"], abs=1e-8)


def test_high_arc_matches_shooting_to_1e6_degree(launch, shooting):
    res = launch.elevation(R100, arc="high")
    assert res.success, res.message
    err = math.degrees(res.elevation - shooting["high"])
    print(f"high arc θ0 = {math.degrees(res.elevation):.10f}°, difference {err:.2e}°")
    assert abs(err) < 1e-6
    assert res.elevation > res.max_range[1] and res.theta < -math.radians(70)   # comes down steeply


def test_default_answer_resimulated_misses_by_less_than_a_millimetre(launch):
    res = launch.elevation(R100)
    miss = res.miss()
    print(f"re-simulated miss at 100 yd: {miss * 304.8:.2e} mm")
    assert abs(miss) < 0.001 / 0.3048
    check = res.solution.verify()
    assert max(check.state_errors.values()) < 1e-5          # collocation vs CVODES at the mesh points
    assert check.state_errors["z_f"] < 1e-7


def test_free_final_time_in_time_domain_gives_the_same_elevation(launch, shooting):
    solver = launch.solver("target_time")
    guess = {**launch.vacuum_guess(0.12, 210.0, along="t"), "T": 1.5}
    sol = solver.solve({"R": R100}, guess=guess, bounds={"theta0": (0.0, 0.5)})
    assert sol.success, sol.message
    assert math.degrees(sol.variables["theta0"] - shooting["low"]) == pytest.approx(0.0, abs=1e-7)
    assert sol.variables["T"] == pytest.approx(launch.elevation(R100).time_of_flight, abs=1e-8)


def test_vacuum_elevations_are_the_closed_form():
    vacuum = ProjectileLaunch(ProjectileCase(V0=210.0, theta0=0.0, K0=0, K1=0, K2=0, K3=0, K4=0))
    low = 0.5 * math.asin(G * R100 / 210.0**2)
    assert vacuum.elevation(R100, arc="low").elevation == pytest.approx(low, abs=1e-11)
    assert vacuum.elevation(R100, arc="high").elevation == pytest.approx(0.5 * math.pi - low, abs=1e-10)
    # the envelope of vacuum flights: y = V0²/2g − g x²/2V0², touched by tan θ0 = V0²/(g x)
    theta, top = vacuum.envelope(R100)
    assert theta == pytest.approx(math.atan(210.0**2 / (G * R100)), abs=1e-9)
    assert top == pytest.approx(210.0**2 / (2 * G) - G * R100**2 / (2 * 210.0**2), rel=1e-10)
    raised = vacuum.elevation(R100, height=100.0)             # tan θ0 = (V0² − √(V0⁴ − g(gR² + 2HV0²)))/gR
    exact = math.atan((210.0**2 - math.sqrt(210.0**4 - G * (G * R100**2 + 200.0 * 210.0**2))) / (G * R100))
    assert raised.elevation == pytest.approx(exact, abs=1e-10)
    best = vacuum.max_range()
    assert math.degrees(best.elevation) == pytest.approx(45.0, abs=1e-8)
    assert best.range == pytest.approx(210.0**2 / G, rel=1e-10)


@pytest.mark.parametrize("points,degree", [("legendre", 1), ("radau", 2), ("legendre", 2)])
def test_error_falls_at_the_order_of_the_scheme(points, degree, shooting):
    errors, reference = [], shooting["low"]                  # the scipy root
    for N in (8, 16, 32):
        L = ProjectileLaunch(intervals=N, degree=degree, points=points)
        statement = L.statement("target")
        sol = statement.build().solve({"R": R100}, guess=L.vacuum_guess(0.12, 210.0))
        errors.append(abs(sol.variables["theta0"] - reference))
    observed = math.log2(errors[-2] / errors[-1])
    expected = statement.scheme.order
    print(f"{points} d={degree}: errors {['%.2e' % e for e in errors]}, observed order {observed:.2f}, "
          f"theoretical {expected}")
    assert abs(observed - expected) < 0.5


def test_raised_target_both_arcs_above_the_maximum_range_angle(launch):
    # 333 ft up at 50 yd: the low arc meets it climbing, above θ* of the maximum range at that height
    R, H = 150.0, 4000.0 / 12
    best = launch.max_range(height=H)
    low, high = launch.elevation(R, height=H), launch.elevation(R, height=H, arc="high")
    assert low.success and high.success, (low.message, high.message)
    assert best.elevation < low.elevation < high.elevation
    assert low.theta > 0 > high.theta                        # climbing through the target / coming down
    for res, ref in zip((low, high), scipy_arrow.elevations_through(R, H)):
        assert math.degrees(res.elevation - ref) == pytest.approx(0.0, abs=1e-6)


def test_unreachable_target_reports_the_maximum_range(launch):
    res = launch.elevation(1200.0)                            # 400 yd at 210 ft/s
    assert not res.success and math.isnan(res.elevation)
    theta, R = scipy_arrow.max_range()                        # independent: scipy
    printed = re.search(r"beyond the maximum range (\S+) yd \(reached at θ0 = (\S+)°\)", res.message)
    assert printed, res.message
    assert float(printed.group(1)) == pytest.approx(R / 3.0, abs=0.005)          # printed to 0.01 yd
    assert float(printed.group(2)) == pytest.approx(math.degrees(theta), abs=2e-4)
    assert res.max_range[0] == pytest.approx(R, abs=1e-5)


def test_headwind_needs_more_elevation_tailwind_less(launch):
    still = launch.elevation(R100).elevation
    head = launch.elevation(R100, wind=10.0).elevation
    tail = launch.elevation(R100, wind=-10.0).elevation
    assert head > still > tail


def test_launch_state_is_ground_speed_along_the_axis():
    state = launch_state(210.0, 0.3, V_wx=-10.0, V_wz=2.0)
    ground_b = np.array([state["u"], state["w"]]) + np.array(
        [-10.0 * math.cos(0.3) - 2.0 * math.sin(0.3), -10.0 * math.sin(0.3) + 2.0 * math.cos(0.3)])
    np.testing.assert_allclose(ground_b, [210.0, 0.0], atol=1e-12)


def test_warm_resolve_for_a_new_target_equals_a_cold_solve(launch):
    first = launch.elevation(R100)
    warm = launch.resolve(330.0, height=1.0, start=first)
    cold = ProjectileLaunch().elevation(330.0, height=1.0)
    assert warm.success and cold.success
    assert warm.elevation == pytest.approx(cold.elevation, abs=1e-10)     # both to Ipopt tol 1e-8
    assert warm.solution.iterations <= 4


def test_bad_requests_name_the_field(launch):
    from aerotraj.ocp import ProblemError

    with pytest.raises(ProblemError, match="arc must be"):
        launch.elevation(R100, arc="middle")
    with pytest.raises(ProblemError, match="range must be a positive"):
        launch.elevation(-5.0)
    with pytest.raises(ProblemError, match="speed must be positive"):
        launch.elevation(R100, speed=0.0)


def test_command_writes_result_json_and_plot(tmp_path, capsys):
    assert cli.main(["bow-elevation", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "launch elevation" in printed and "miss" in printed
    result = json.loads((tmp_path / "result.json").read_text())
    for key in ("success", "message", "elevation_deg", "time_of_flight_s", "speed_ft_s", "theta_deg",
                "alpha_deg", "miss_in"):
        assert key in result
    assert result["success"] and 7.0 < result["elevation_deg"] < 7.4
    assert abs(result["miss_in"]) < 0.04
    assert (tmp_path / "bow_elevation.png").stat().st_size > 10_000


def test_command_newton_solver_gives_the_ipopt_answer(tmp_path):
    answers = {}
    for solver in ("ipopt", "newton"):
        out = tmp_path / solver
        assert cli.main(["bow-elevation", "--solver", solver, "--out", str(out)]) == 0
        answers[solver] = json.loads((out / "result.json").read_text())
    assert "Newton" in answers["newton"]["message"] and "Ipopt" in answers["ipopt"]["message"]
    assert answers["newton"]["elevation_deg"] == pytest.approx(answers["ipopt"]["elevation_deg"], abs=1e-9)


def test_command_unreachable_target_exits_1_with_message(tmp_path, capsys):
    assert cli.main(["bow-elevation", "--range", "400", "--out", str(tmp_path)]) == 1
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["success"] is False and result["elevation_deg"] is None
    assert "beyond the maximum range" in result["message"] and result["max_range_yd"] == pytest.approx(288.72, abs=0.01)
    assert "beyond the maximum range" in capsys.readouterr().err


def test_command_high_arc_with_height_speed_and_wind(tmp_path):
    assert cli.main(["bow-elevation", "--range", "80", "--target-height", "24", "--speed", "220", "--wind", "5",
                     "--arc", "high", "--out", str(tmp_path)]) == 0
    result = json.loads((tmp_path / "result.json").read_text())
    assert result["success"] and result["elevation_deg"] > result["max_range_elevation_deg"]
    assert abs(result["miss_in"]) < 0.04


@pytest.mark.parametrize("yards", [50.0, 200.0, 280.0])
def test_both_arcs_match_shooting_across_the_reachable_ranges(launch, yards):
    R = 3.0 * yards
    for arc in ("low", "high"):
        res = launch.elevation(R, arc=arc)
        assert res.success, res.message
        ref = scipy_arrow.elevation(R) if arc == "low" else scipy_arrow.high_arc_elevation(R)
        assert math.degrees(res.elevation - ref) == pytest.approx(0.0, abs=1e-6), arc
        assert abs(res.miss()) < 0.001 / 0.3048
