"""The worked examples in ``problems/``: each runs as a program and a number it prints is right.

Every ``problems/*.py`` (whoever wrote it) is run as ``python problems/NAME.py --out DIR``
and must exit 0 and write its figure. For the examples of the docs set, a printed
number is checked against a reference that shares nothing with aerotraj: a scipy
integration of 7.3.35 written out by hand (``test_projectile.rhs_7_3_35``), Bernoulli's
cycloid, the Navion's trim and glide equations written out by hand from its data file,
the mode digits of the data file (Nelson's Navion), dymos's published minimum time to
climb.
"""

import json
import math
import os
import re
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, fsolve, minimize_scalar

from aerotraj.models import ARROW_7_3_4
from test_projectile import rhs_7_3_35, scipy_reference

ROOT = Path(__file__).resolve().parents[1]
PROBLEMS = sorted((ROOT / "problems").glob("*.py"))
G = 32.174
NAVION = json.loads((ROOT / "aerotraj" / "data" / "navion.json").read_text())


def run(name: str, out: Path) -> str:
    """Run ``problems/name`` with ``--out out``; its standard output."""
    done = subprocess.run([sys.executable, str(ROOT / "problems" / name), "--out", str(out)], capture_output=True,
                          text=True, cwd=out.parent, env={**os.environ, "MPLBACKEND": "Agg"}, timeout=300)
    assert done.returncode == 0, done.stderr[-3000:]
    return done.stdout


def number(pattern: str, text: str) -> float:
    """The number captured by ``pattern`` in ``text``."""
    found = re.search(pattern, text)
    assert found, f"{pattern!r} not in the output:\n{text}"
    return float(found.group(1))


@pytest.fixture(scope="module")
def outputs(tmp_path_factory):
    """Each example run once: name -> (stdout, output directory)."""
    cache = {}

    def get(name):
        if name not in cache:
            out = tmp_path_factory.mktemp(Path(name).stem) / "out"
            cache[name] = (run(name, out), out)
        return cache[name]
    return get


@pytest.mark.parametrize("path", PROBLEMS, ids=[p.stem for p in PROBLEMS])
def test_example_runs_and_writes_its_figure(path, outputs):
    text = path.read_text()
    assert "aerotraj.apps" not in text, "examples use the library, not the console apps"
    title = text.split('"""')[1].strip().splitlines()
    assert len(title) >= 2 and set(title[1]) == {"="}, "a sphinx-gallery title: a line underlined with ="
    assert "# %%" in text, "sphinx-gallery cells"
    stdout, out = outputs(path.name)
    assert stdout.strip(), "an example prints its numbers"
    figures = list(out.glob("*.png"))
    assert figures, f"{path.name} wrote no figure"
    assert all(f.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and f.stat().st_size > 10_000 for f in figures)


def test_example_7_3_4_in_time_and_range_matches_scipy(outputs):
    stdout, _ = outputs("arrow_example_7_3_4.py")
    ref = scipy_reference(ARROW_7_3_4, 300.0)
    assert number(r"time of flight to 100 yd: ([-\d.]+) s", stdout) == pytest.approx(ref["t"], abs=1e-6)
    assert number(r"height at 100 yd: ([-\d.]+) in", stdout) == pytest.approx(-12.0 * ref["z_f"], abs=1e-4)
    assert number(r"\(in time: ([-\d.]+) s\)", stdout) == pytest.approx(ref["t"], abs=1e-6)
    assert number(r"\(in time: ([-\d.]+) in\)", stdout) == pytest.approx(-12.0 * ref["z_f"], abs=1e-4)


def test_bow_elevation_matches_a_scipy_root_of_the_hand_written_flight(outputs):
    stdout, _ = outputs("bow_elevation.py")
    theta = brentq(lambda th: scipy_reference(replace(ARROW_7_3_4, theta0=th), 300.0)["z_f"],
                   math.radians(3.0), math.radians(12.0), xtol=1e-14)
    printed = number(r"θ0 = ([\d.]+)° \(collocation", stdout)
    assert printed == pytest.approx(math.degrees(theta), abs=1e-8)
    assert number(r"θ0 = ([\d.]+)° \(CVODES shooting", stdout) == pytest.approx(math.degrees(theta), abs=1e-8)


def scipy_landing(theta0: float) -> float:
    """Downrange [ft] where the hand-written 7.3.35 flight from ``theta0`` comes back to z_f = 0."""
    def down(t, y):
        return y[4]
    down.terminal, down.direction = True, 1
    K = ARROW_7_3_4.constants
    sol = solve_ivp(lambda t, y: rhs_7_3_35(y, K, G), (0.0, 20.0), [ARROW_7_3_4.V0, 0.0, 0.0, 0.0, -1e-12, theta0],
                    method="DOP853", rtol=1e-12, atol=1e-12, events=down)
    assert sol.status == 1
    return float(sol.y_events[0][0][3])


def test_maximum_range_matches_scipy_maximisation_of_the_hand_written_flight(outputs):
    stdout, _ = outputs("max_range.py")
    best = minimize_scalar(lambda th: -scipy_landing(th), bounds=(math.radians(35.0), math.radians(45.0)),
                           method="bounded", options={"xatol": 1e-9})
    found = re.search(r"maximum range ([\d.]+) ft = [\d.]+ yd at θ0 = ([\d.]+)°", stdout)
    assert found, stdout
    assert float(found.group(1)) == pytest.approx(-best.fun, abs=1e-3)
    # the range is flat at its maximum: θ0 is known to about sqrt(tolerance), here 1e-4 rad
    assert float(found.group(2)) == pytest.approx(math.degrees(best.x), abs=5e-3)


def test_brachistochrone_time_is_the_cycloids(outputs):
    stdout, _ = outputs("brachistochrone.py")
    r = 3.0
    assert number(r"least time of descent T = ([\d.]+) s", stdout) == pytest.approx(math.pi * math.sqrt(r / G),
                                                                                   abs=2e-6)


def navion_coefficients(alpha, de):
    """CL, CD, Cm of the Navion in steady flight (q = α̇ = 0, V = V_ref), written out from the data file."""
    c = NAVION["coefficients"]
    CL = c["CL0"] + c["CL_alpha"] * alpha + c["CL_de"] * de
    CD = c["CD0"] + c["CD_alpha"] * alpha + c.get("CD_alpha2", 0.0) * alpha**2
    Cm = c["Cm0"] + c["Cm_alpha"] * alpha + c["Cm_de"] * de
    return CL, CD, Cm


def test_navion_trim_matches_fsolve_of_the_hand_written_level_flight(outputs):
    stdout, _ = outputs("navion_trim.py")
    V, W, S, rho = 176.0, NAVION["mass"]["W"], NAVION["geometry"]["S"], NAVION["reference"]["rho"]
    qS = 0.5 * rho * V**2 * S

    def level(z):               # body x, body z force and pitching moment with θ = α (γ = 0)
        alpha, de, T = z
        CL, CD, Cm = navion_coefficients(alpha, de)
        return [qS * (-CD * math.cos(alpha) + CL * math.sin(alpha)) + T - W * math.sin(alpha),
                qS * (-CD * math.sin(alpha) - CL * math.cos(alpha)) + W * math.cos(alpha), Cm]

    alpha, de, T = fsolve(level, [0.0, 0.0, 300.0], xtol=1e-13)
    found = re.search(r"at 176 ft/s: α = ([-\d.]+)°, δe = ([-\d.]+)°, T = ([\d.]+) lbf", stdout)
    assert found, stdout
    assert float(found.group(1)) == pytest.approx(math.degrees(alpha), abs=1e-4)
    assert float(found.group(2)) == pytest.approx(math.degrees(de), abs=1e-4)
    assert float(found.group(3)) == pytest.approx(T, abs=0.01)
    assert "no trim" in stdout and "alpha_max" in stdout      # the slow end of the sweep is beyond the stall limit


#: Navion roots at level flight, V = 176 ft/s, sea level (the data file's checked values, Nelson's airplane).
ROOTS = {"short period": complex(-2.4972, 2.5568), "phugoid": complex(-0.016734, 0.21388),
         "Dutch roll": complex(-0.48590, 2.3470), "roll": complex(-8.4367, 0.0), "spiral": complex(-0.0083575, 0.0)}
#: Nelson, Flight Stability and Automatic Control, the Navion's longitudinal roots (2 digits).
NELSON = {"short period": complex(-2.51, 2.59), "phugoid": complex(-0.017, 0.213)}


def test_navion_modes_are_the_published_roots_and_the_export_reads_back(outputs):
    stdout, out = outputs("navion_modes.py")
    for name, root in ROOTS.items():
        line = next(line for line in stdout.splitlines() if line.startswith(name + " "))
        parts = re.findall(r"-?\d+\.?\d*(?:e-?\d+)?", line.split("  ", 1)[1])
        got = complex(float(parts[0]), float(parts[1]) if root.imag else 0.0)
        assert abs(got - root) <= 2e-4 * abs(root), (name, got, root)
        if name in NELSON:
            assert abs(got - NELSON[name]) <= 0.03 * abs(NELSON[name]), (name, got)
    assert {"navion.c", "navion.h", "navion.npz", "navion.json", "navion.m"} <= {p.name for p in out.iterdir()}
    A = np.load(out / "navion.npz")["A"]
    lam = np.linalg.eigvals(A)
    assert np.min(np.abs(lam - ROOTS["short period"])) < 1e-3


def test_navion_glide_reaches_the_energy_bound_of_a_steady_glide(outputs):
    """The glide range against (L/D)·Δh_e, with L/D of the steady glide at α = 10° by hand."""
    stdout, _ = outputs("navion_glide.py")
    found = re.search(r"glide range ([\d.]+) ft = [\d.]+ mi in [\d.]+ s; touchdown at ([\d.]+) ft/s", stdout)
    assert found, stdout
    distance, V_end = float(found.group(1)), float(found.group(2))
    alpha = math.radians(10.0)
    c = NAVION["coefficients"]
    de = -(c["Cm0"] + c["Cm_alpha"] * alpha) / c["Cm_de"]          # Cm = 0
    CL, CD, _ = navion_coefficients(alpha, de)
    bound = CL / CD * (3000.0 + (176.0**2 - V_end**2) / (2.0 * G))
    assert 0.985 * bound < distance < 1.005 * bound, (distance, bound)     # 99.0 % here; 97.9 % at α ≤ 9°


#: dymos's minimum time to climb (examples/min_time_climb, test_ex_min_time_climb.py: 321.0 s).
DYMOS_MIN_TIME = 321.0


def test_min_time_climb_lands_within_1_percent_of_dymos_and_passes_verify(outputs):
    stdout, _ = outputs("min_time_climb.py")
    assert number(r"minimum time to climb ([\d.]+) s", stdout) == pytest.approx(DYMOS_MIN_TIME, rel=0.01)
    assert number(r"largest local defect ([\d.e+-]+) \(relative\)", stdout) < 1e-5
    assert "mesh refinement met tol=1e-06" in stdout
    assert number(r"transonic dive: (\d+) m", stdout) > 500.0       # the energy climb dives through Mach 1


def test_min_fuel_climb_saves_fuel_and_its_final_mass_is_what_cvodes_flies(outputs):
    stdout, _ = outputs("min_fuel_climb.py")
    t_fast = number(r"minimum time: ([\d.]+) s, fuel", stdout)
    fuel_fast = number(r"minimum time: [\d.]+ s, fuel ([\d.]+) kg", stdout)
    t_frugal = number(r"minimum fuel: ([\d.]+) s, fuel", stdout)
    fuel_frugal = number(r"minimum fuel: [\d.]+ s, fuel ([\d.]+) kg", stdout)
    assert t_fast == pytest.approx(DYMOS_MIN_TIME, rel=0.01)
    assert fuel_frugal < fuel_fast and t_frugal > t_fast
    simulated = number(r"final mass simulated ([\d.]+) kg", stdout)
    optimum = number(r"final mass simulated [\d.]+ kg, optimum ([\d.]+) kg", stdout)
    assert simulated == pytest.approx(optimum, abs=0.05)
    assert optimum == pytest.approx(19030.468 - fuel_frugal, abs=0.2)


def test_c172_from_jsbsim_prints_jsbsims_own_trim_and_exports(outputs):
    """The example's JSBSim column is JSBSim's trim (the reference harness's, run again), its
    aerotraj column within the issue's tolerances of it, and the export reads back."""
    import jsbsim_reference as ref             # tests/: JSBSim itself, the reference
    stdout, out = outputs("c172_from_jsbsim.py")
    jsb = ref.trim("c172p", 169.0, 4000.0, properties={"gear/gear-cmd-norm": 0.0})
    printed = {}
    for label in ("alpha [deg]", "elevator de [deg]", "thrust T [lbf]"):
        line = next(line for line in stdout.splitlines() if line.startswith(label))
        printed[label] = [float(v) for v in line[len(label):].split()]
    assert printed["alpha [deg]"][1] == pytest.approx(math.degrees(jsb.alpha), abs=1e-4)
    assert printed["elevator de [deg]"][1] == pytest.approx(math.degrees(jsb.elevator), abs=1e-4)
    assert printed["thrust T [lbf]"][1] == pytest.approx(jsb.total_thrust, abs=1e-4)
    assert abs(printed["alpha [deg]"][0] - printed["alpha [deg]"][1]) <= 0.02
    assert abs(printed["thrust T [lbf]"][0] - printed["thrust T [lbf]"][1]) <= 1.0
    assert {"c172p.c", "c172p.h", "c172p.npz", "c172p.json", "c172p.m", "c172_modes.png"} <= \
        {p.name for p in out.iterdir()}
