"""Tests that kill the mutants of issue 18 which survived the earlier suite.

Each test names the planted bug it catches and checks against a reference that does
not come from the code under test: Galilean invariance of flight in a constant wind,
the 1976 standard atmosphere's printed density, central differences of CVODES flights,
a hand count of impacts, the closed form of a linear ODE (and RK4's h⁴ order), a
permutation of the same grid, and the order of system calls.
"""
import copy
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]


# --- an updraft entered with the sign of a downdraft (Wind.vector) ---------------------------
def test_an_updraft_lifts_the_arrow_by_its_speed_times_the_time():
    """Galilean invariance: with the same air-relative start, a constant updraft W only adds
    W·t to the height of the still-air flight (h = −z_f)."""
    from aerotraj.models.projectile6dof import launch_state_6dof, projectile6dof_model
    from aerotraj.models.wind import Wind
    from aerotraj.simulate import simulate

    W, T = 4.0, 1.2
    still = projectile6dof_model(wind=Wind())
    up = projectile6dof_model(wind=Wind(vertical=W))
    x0 = launch_state_6dof(200.0, math.radians(5.0))          # air-relative body velocities
    a = simulate(still, x0, span=T, rtol=1e-11, atol=1e-11).final
    b = simulate(up, x0, span=T, rtol=1e-11, atol=1e-11).final
    assert -b["z_f"] == pytest.approx(-a["z_f"] + W * T, abs=1e-7)
    assert b["x_f"] == pytest.approx(a["x_f"], abs=1e-7) and b["u"] == pytest.approx(a["u"], abs=1e-9)


# --- the thrust lapse exponent ignored ---------------------------------------------------------
def test_thrust_available_lapses_with_the_density_ratio_to_the_files_exponent():
    """T = T_max (ρ/ρ_ref)^m with m = 0.6 at 10 000 ft, ρ from the 1976 standard atmosphere's
    table (1.7556e-3 slug/ft³), not from the code's atmosphere."""
    from aerotraj.aero.aircraft_data import AircraftData
    from aerotraj.models.aircraft import aircraft_model
    from aerotraj.trim.thrust import thrust_available

    raw = json.loads((ROOT / "aerotraj" / "data" / "navion.json").read_text())
    edited = copy.deepcopy(raw)
    edited["performance"]["thrust_available"]["density_exponent"] = 0.6
    data = AircraftData.from_dict(edited, origin="edited.json")
    expect = 462.0 * (1.7556e-3 / 0.002378) ** 0.6
    assert data.thrust_available(1.7556e-3) == pytest.approx(expect, rel=1e-12)
    model = aircraft_model(data, density="atmosphere")
    p = dict(zip(model.parameter_names, model.parameter_vector()))
    assert thrust_available(model, 10_000.0, p) == pytest.approx(expect, rel=2e-4)


# --- the linear-covariance mean without J μ, its covariance without the cross terms ----------------
def test_the_linear_estimate_is_y0_plus_J_mu_and_J_sigma_J_transpose():
    """J from central differences of CVODES flights (simulate), independent of the AD flow."""
    from aerotraj.dispersion import Dispersion, Normal, PlanarLaunch, Uniform
    from aerotraj.simulate import simulate

    launch = PlanarLaunch(300.0, math.radians(1.2))
    spreads = {"speed": Uniform(-1.0, 3.0), "elevation": Normal(math.radians(0.05), mean=math.radians(0.02))}
    est = Dispersion(launch, spreads, samples=2).linear()
    names, model = list(spreads), launch.model
    results = ("height", "time")

    def flight(dev):
        X0, P = launch.inputs({k: np.array([v]) for k, v in zip(names, dev)}, 1)
        final = simulate(model, dict(zip(model.state_names, X0[0])), p=dict(zip(model.parameter_names, P[0])),
                         span=(0.0, launch.range), rtol=1e-12, atol=1e-12).final
        return np.array([final[launch.signals[r]] for r in results])

    steps = [1e-3, 1e-6]
    J = np.column_stack([(flight(np.eye(2)[i] * s) - flight(-np.eye(2)[i] * s)) / (2 * s)
                         for i, s in enumerate(steps)])
    mu = np.array([1.0, math.radians(0.02)])
    sigma = np.diag([16.0 / 12.0, math.radians(0.05) ** 2])
    y0 = flight(np.zeros(2))
    for i, r in enumerate(results):
        assert est.mean[r] == pytest.approx(y0[i] + J[i] @ mu, abs=1e-6)
    cov = J @ sigma @ J.T
    idx = [est.names.index(r) for r in results]
    got = est.covariance[np.ix_(idx, idx)]
    assert got[0, 1] == pytest.approx(cov[0, 1], rel=1e-4)          # the cross term
    np.testing.assert_allclose(np.diag(got), np.diag(cov), rtol=1e-4)


# --- the hit fraction with the target centre's coordinates swapped ------------------------------
def test_the_hit_fraction_of_a_raised_target_counts_by_hand():
    from aerotraj.dispersion import PlanarLaunch
    from aerotraj.dispersion.statistics import hit_fraction
    from aerotraj.dispersion.study import DispersionResult

    cross = np.array([1.0, 1.0, 1.3, 1.0])
    height = np.array([3.0, 3.2, 3.0, 9.0])          # three within 0.4 of (1, 3), one far above
    p, se = hit_fraction(cross, height, (1.0, 3.0), 0.4)
    assert p == 0.75 and se == pytest.approx(math.sqrt(0.75 * 0.25 / 4))
    launch = PlanarLaunch(300.0, 0.02, height=3.0)     # a target 3 ft up, on the line of fire
    impacts = {"crossrange": np.zeros(4), "height": height, "time": np.ones(4), "speed": np.ones(4),
               "angle": np.zeros(4)}
    result = DispersionResult(launch, 0, 4, impacts, {}, 10, None)
    assert result.hit_probability(0.4)[0] == 0.75   # 3.0, 3.2, 3.0 within 0.4 of (0, 3); 9.0 is not


# --- the RK4 third stage at s + h instead of s + h/2 ---------------------------------------------
def test_the_batch_engine_is_fourth_order():
    """x' = x², x(0) = 1/2: x(s) = 1/(2 − s), x(1) = 1. Halving the step divides the error by
    ≈ 16 (2⁴); a third stage taken at the full step (x + h k2 at s + h) drops the order."""
    from aerotraj.model import Var, make_model
    from aerotraj.simulate import BatchEngine

    model = make_model("x' = x^2", states=[Var("x", "1")], build=lambda sym: {"x": sym["x"] ** 2})
    errors = [abs(BatchEngine(model, n).run({"x": 0.5}, span=1.0)["x"][0] - 1.0) for n in (16, 32, 64)]
    ratios = [errors[0] / errors[1], errors[1] / errors[2]]
    assert all(14.0 < r < 18.5 for r in ratios), (errors, ratios)


# --- the envelope's status row misaligned with speeds given unsorted ------------------------------
@pytest.mark.slow
def test_the_envelope_status_follows_the_speeds_in_the_order_given():
    from aerotraj.envelope import flight_envelope

    speeds = [300.0, 60.0, 176.0, 120.0]
    given = flight_envelope("navion", [0.0], speeds)
    order = np.argsort(speeds)
    ordered = flight_envelope("navion", [0.0], np.array(speeds)[order])
    assert len(set(given.status[0])) > 1                          # the row is not uniform
    assert list(given.status[0][order]) == list(ordered.status[0])
    np.testing.assert_array_equal(given.trimmed[0][order], ordered.trimmed[0])
    np.testing.assert_allclose(given.x[0][order], ordered.x[0], rtol=1e-9, atol=1e-9, equal_nan=True)


# --- no fsync before the rename in aerotraj.files ------------------------------------------------
def test_a_file_is_flushed_to_disk_before_it_is_renamed_into_place(tmp_path, monkeypatch):
    from aerotraj import files

    calls = []
    real_fsync, real_replace = os.fsync, os.replace

    def fsync(fd):
        calls.append(("fsync", os.path.realpath(f"/proc/self/fd/{fd}")))
        return real_fsync(fd)

    def replace(src, dst):
        calls.append(("replace", os.path.realpath(src)))
        return real_replace(src, dst)

    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "replace", replace)
    files.write_text(tmp_path / "a.txt", "hello")
    assert (tmp_path / "a.txt").read_text() == "hello"
    renamed = [path for kind, path in calls if kind == "replace"]
    assert len(renamed) == 1
    assert calls.index(("fsync", renamed[0])) < calls.index(("replace", renamed[0]))


# --- the envelope's V_max of a file without thrust data ------------------------------------------
def test_without_thrust_data_the_greatest_speed_is_reported_as_not_found():
    """The search's probe speed (4 V_ref) trims — so no greatest trim speed was found below
    it; the boundary says so instead of presenting the probe speed "set by none"."""
    from aerotraj.aero.aircraft_data import AircraftData
    from aerotraj.envelope import envelope_boundary
    from aerotraj.models.aircraft import aircraft_model
    from aerotraj.trim import Level, trim

    raw = json.loads((ROOT / "aerotraj" / "data" / "navion.json").read_text())
    del raw["performance"]["thrust_available"]
    model = aircraft_model(AircraftData.from_dict(raw, origin="no-thrust.json"), density="atmosphere")
    probe = 4.0 * model.data.V
    assert trim(model, Level(probe, 0.0)).success                   # the probe itself trims
    b = envelope_boundary(model, [0.0])
    assert math.isnan(b.V_max[0])
    assert b.max_limit[0] == f"no limit up to {probe:.4g}"
    assert b.to_dict()["V_max"] == [None]
