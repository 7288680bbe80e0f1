"""Issue 18's launch items: no optimum beyond the truth, one check per rule, no false "no answer".

Independent references: scipy shooting of 7.3.35 (tests/arrow_reference.py: solve_ivp
and brentq, sharing no code with aerotraj), the maximum range 288.7217 yd of the same
shooting, closed forms (a target's own coordinates, the count of marks), and the
physical limits of the model (a wind faster than the arrow, the 89.5° elevation limit).
"""

import math
import subprocess
import sys

import numpy as np
import pytest

import arrow_reference as ar
from aerotraj.launch import Launch3D, ProjectileLaunch, inclined_shot, mark_distances, sight_tape
from aerotraj.models import Wind
from aerotraj.ocp import ProblemError
from aerotraj.units import convert

YD = 3.0


def _cli(*args):
    code = "import sys; from aerotraj.cli import main; sys.exit(main())"
    return subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True, timeout=300)


# -- an optimum that beats the truth ----------------------------------------------------------------
def test_just_beyond_the_maximum_range_is_no_answer_planar():
    """288.73 yd is 0.008 yd beyond the scipy maximum range (288.7217 yd): Feasible_Point_Found is not a hit."""
    _, best = ar.max_range()
    R = convert(288.73, "yd", "ft")
    assert R > best
    res = ProjectileLaunch().elevation(R)
    assert not res.success
    assert "beyond the maximum range" in res.message
    assert res.max_range[0] == pytest.approx(best, rel=1e-7)


def test_just_beyond_the_maximum_range_is_no_answer_on_the_console():
    proc = _cli("bow-elevation", "--range", "288.73")
    assert proc.returncode == 1, proc.stdout + proc.stderr
    assert "beyond the maximum range 288.72 yd" in proc.stderr
    assert "Traceback" not in proc.stderr


# -- one check, one message ---------------------------------------------------------------------------
def test_sight_tape_refuses_the_inclination_inclined_shot_refuses():
    launch = Launch3D()
    with pytest.raises(ProblemError) as shot:
        inclined_shot(launch, 300.0, 100.0)
    with pytest.raises(ProblemError) as tape:
        sight_tape(launch, [300.0], inclination=100.0)
    assert str(tape.value) == str(shot.value)
    assert "inclination" in str(tape.value) and "radians" in str(tape.value)


def test_far_target_is_refused_before_any_memory_is_asked_for():
    with pytest.raises(ProblemError, match="distance"):
        Launch3D().aim(300.0, 1e6, 0.0)
    with pytest.raises(ProblemError, match="distance"):
        ProjectileLaunch().elevation(1e7)


def test_mesh_rule_is_capped():
    launch = Launch3D()
    assert launch.target_intervals(300.0) == 6
    assert launch.target_intervals(750.0) == 18
    with pytest.raises(ProblemError):
        launch.target_intervals(1e9)


# -- false "no answer" ----------------------------------------------------------------------------------
@pytest.mark.parametrize("degrees,bracket", [(-85.0, (-86.0, -84.0)), (-89.0, (-89.0, -88.0)),
                                             (88.0, (88.0, 88.5))])
def test_steep_line_of_sight_shots_match_scipy(degrees, bracket):
    i = math.radians(degrees)
    R, H = 100 * YD * math.cos(i), 100 * YD * math.sin(i)
    expected = ar.elevation(R, H, bracket=tuple(math.radians(b) for b in bracket))
    shot = inclined_shot(Launch3D(), 100 * YD, i)
    assert shot.success, shot.aim.message
    assert math.degrees(shot.aim.elevation) == pytest.approx(math.degrees(expected), abs=1e-6)


def test_high_arc_uphill_is_answered_though_its_compensated_distance_is_not():
    i = math.radians(45.0)
    R, H = 100 * YD * math.cos(i), 100 * YD * math.sin(i)
    expected = ar.elevation(R, H, bracket=(math.radians(60.0), math.radians(89.0)))
    shot = inclined_shot(Launch3D(), 100 * YD, i, arc="high")
    assert shot.success, shot.aim.message
    assert math.degrees(shot.aim.elevation) == pytest.approx(math.degrees(expected), abs=1e-6)   # 81.341468°
    assert math.isnan(shot.compensated_distance)
    assert "unavailable" in shot.message


def test_high_arc_uphill_on_the_console_exits_0_and_says_why_the_figure_is_missing():
    proc = _cli("bow-elevation", "--distance", "100", "--inclination", "45", "--arc", "high", "--json")
    assert proc.returncode == 0, proc.stderr
    import json
    record = json.loads(proc.stdout)
    assert record["elevation_deg"] == pytest.approx(81.341468, abs=1e-5)
    assert record["compensated_distance_yd"] is None
    assert "unavailable" in record["compensated_distance_note"]


# -- outside the model: said before any solver call --------------------------------------------------
@pytest.mark.parametrize("wind", [Wind(cross=1e6), Wind(vertical=1000.0), Wind(head=-300.0)])
def test_a_wind_faster_than_the_arrow_is_outside_the_model(wind):
    with pytest.raises(ProblemError, match="outside the model"):
        Launch3D(wind=wind).aim(300.0)


def test_a_line_of_sight_above_the_elevation_limit_names_the_limit():
    with pytest.raises(ProblemError, match=r"89\.5°"):
        inclined_shot(Launch3D(), 300.0, math.radians(89.7))


def test_a_high_arc_above_the_elevation_limit_names_the_limit():
    """scipy: the flight launched at 89.5° still passes above the target at 88° (its high arc is steeper)."""
    i = math.radians(88.0)
    R, H = 100 * YD * math.cos(i), 100 * YD * math.sin(i)
    assert ar.height_at_range(math.radians(89.5), R) > H
    shot = inclined_shot(Launch3D(), 100 * YD, i, arc="high")
    assert not shot.success
    assert "89.5°" in shot.aim.message


def test_wind_of_the_wrong_type_is_a_clear_error():
    with pytest.raises(ProblemError, match="Wind"):
        Launch3D(wind="x")


# -- mutation survivors ---------------------------------------------------------------------------------
@pytest.mark.parametrize("wind", [Wind(), Wind(cross=8.0)])
def test_track_ends_on_the_target(wind):
    """Closed form: whatever the wind, the aimed flight ends at the target's own coordinates."""
    res = Launch3D(wind=wind).aim(200.0, 100.0, 2.0)
    assert res.success, res.message
    track = res.track()
    assert track["x_f"][-1] == pytest.approx(200.0, abs=1e-6)
    assert track["y_f"][-1] == pytest.approx(100.0, abs=1e-6)
    assert track["h"][-1] == pytest.approx(2.0, abs=1e-6)
    assert track["x_f"][0] == pytest.approx(0.0, abs=1e-9) and track["y_f"][0] == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("start,stop,step,count", [(0.1, 0.7, 0.1, 7), (1.1, 1.7, 0.1, 7), (5.0, 5.3, 0.1, 4),
                                                   (10.0, 100.0, 10.0, 10), (10.0, 95.0, 10.0, 9)])
def test_mark_distances_keep_the_last_mark(start, stop, step, count):
    """(to − from)/step rounds down to 5.999… for 0.1 → 0.7 by 0.1: the 0.7 mark must stay (counted by hand)."""
    marks = mark_distances(start, stop, step)
    assert len(marks) == count
    assert marks[0] == start
    assert marks[-1] == pytest.approx(start + (count - 1) * step, abs=1e-12)
    assert np.all(np.diff(marks) > 0)
