"""aerotraj.dispersion against an independent scipy Monte Carlo of the same samples.

The reference flies 7.3.35, written out below (not taken from the package), with scipy's
DOP853 in the range domain (d/dx = f / ẋ_f, 7.3.37 derived here) at rtol 1e-12, from the
launch state of 7.3.36 with the wind (7.3.13) written out too, for the deviations the
study drew. Linear covariance: its Jacobian against central differences of the scipy
flights, and its σ against the Monte Carlo σ for small spreads. Reproducibility: the
same seed gives bit-identical samples for any chunk size and on a LocalCluster of two
workers.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from aerotraj.dispersion import (BLOCK, Dispersion, DispersionError, Normal, PlanarLaunch, Samples, SpatialLaunch,
                                 Uniform, draw, ellipse, hit_fraction, summary)
from aerotraj.models import ARROW_7_3_4

import reference_6dof

G = 32.174
R = 300.0
M0 = 0.0697 / G                                  # the arrow's mass [slug] (weight 0.0697 lbf)
K = dict(K0=0.00061, K1=0.0058, K2=0.00059, K3=0.0016, K4=0.0064)   # Example 7.3.4


def scipy_flight(V0, theta0, Vwx=0.0, Vwz=0.0, K0=K["K0"], K1=K["K1"], K2=K["K2"], K3=K["K3"], K4=K["K4"],
                 mass=M0):
    """(height, time, airspeed, flight-path angle) at x_f = R: 7.3.35 by DOP853 in the range domain."""
    s = M0 / mass
    k0, k1, k2 = K0 * s, K1 * s, K2 * s

    def rates(x, y):
        u, w, q, t, z, th = y
        c, sn = math.cos(th), math.sin(th)
        dx = u * c + w * sn + Vwx
        d = [-k0 * u * u - k1 * w * w - G * sn - q * w, -k2 * u * w + G * c + q * u, -K3 * u * w - K4 * q * u,
             1.0, -u * sn + w * c + Vwz, q]
        return [v / dx for v in d]

    c, sn = math.cos(theta0), math.sin(theta0)
    y0 = [V0 - (c * Vwx - sn * Vwz), -(sn * Vwx + c * Vwz), 0.0, 0.0, 0.0, theta0]
    u, w, q, t, z, th = solve_ivp(rates, (0.0, R), y0, method="DOP853", rtol=1e-12, atol=1e-12).y[:, -1]
    c, sn = math.cos(th), math.sin(th)
    return -z, t, math.hypot(u, w), math.atan2(-(-u * sn + w * c + Vwz), u * c + w * sn + Vwx)


@pytest.fixture(scope="module")
def launch():
    return PlanarLaunch.aimed(R)


SPREAD = {"speed": Normal(3.0), "elevation": Normal(math.radians(0.1)), "wind_x": Normal(2.0),
          "K0": Uniform(-5e-5, 5e-5), "mass": Normal(2e-5)}


def test_aimed_launch_is_the_bow_elevation(launch):
    assert math.degrees(launch.elevation) == pytest.approx(7.191258635, abs=1e-8)
    assert abs(scipy_flight(210.0, launch.elevation)[0]) < 1e-7            # it hits the target


def test_every_sample_matches_an_independent_scipy_monte_carlo(launch):
    n = 200
    result = Dispersion(launch, SPREAD, samples=n, seed=11, chunk=64).run()
    d = result.deviations
    ref = np.array([scipy_flight(210.0 + d["speed"][i], launch.elevation + d["elevation"][i], Vwx=d["wind_x"][i],
                                 K0=K["K0"] + d["K0"][i], mass=M0 + d["mass"][i]) for i in range(n)])
    imp = result.impacts
    assert np.max(np.abs(imp["height"] - ref[:, 0])) < 1e-6
    assert np.max(np.abs(imp["time"] - ref[:, 1])) < 1e-7
    assert np.max(np.abs(imp["speed"] - ref[:, 2])) < 1e-5
    assert np.max(np.abs(imp["angle"] - ref[:, 3])) < 1e-7
    assert np.all(imp["crossrange"] == 0.0)
    mine, theirs = result.summary("height"), summary(ref[:, 0])
    for key in ("mean", "sd", "p05", "p50", "p95"):
        assert mine[key] == pytest.approx(theirs[key], abs=1e-6)
    assert mine["sd"] == pytest.approx(np.std(ref[:, 0], ddof=1), abs=1e-6)
    radius = 0.5
    assert result.hit_probability(radius)[0] == pytest.approx(np.mean(np.abs(ref[:, 0]) <= radius), abs=1.5 / n)
    assert result.check.passed and result.check.errors["h"] <= 1e-6


def scipy_6dof(V0, theta0, psi0, wind):
    """(height, crossrange) at x_f = R of the 6-DOF arrow written out in tests/reference_6dof.py, in range."""
    K = {**dict(K0=0.00061, K1=0.0058, K2=0.00059, K3=0.0016, K4=0.0064), "K5": 0.05, "K6": 0.0}
    c, s, cp, sp = math.cos(theta0 / 2), math.sin(theta0 / 2), math.cos(psi0 / 2), math.sin(psi0 / 2)
    e = np.array([cp * c, -sp * s, cp * s, sp * c])          # (φ, θ, ψ) = (0, θ0, ψ0), 3-2-1
    body_wind = reference_6dof.dcm(e).T @ np.asarray(wind, float)
    x0 = np.concatenate([[V0 - body_wind[0], -body_wind[1], -body_wind[2], 0, 0, 0, 0, 0, 0], e])

    def rates(x, y):                                          # y: the state with x_f replaced by t
        full = np.concatenate([y[:6], [x], y[7:]])
        d = reference_6dof.rhs(full, K, wind)
        return np.concatenate([d[:6], [1.0], d[7:]]) / d[6]

    y = solve_ivp(rates, (0.0, R), x0, method="DOP853", rtol=1e-12, atol=1e-12).y[:, -1]
    return -y[8], y[7]


def test_spatial_samples_match_the_6dof_equations_written_out(launch):
    spatial = SpatialLaunch(R, launch.elevation)
    n = 24
    result = Dispersion(spatial, {"speed": Normal(3.0), "elevation": Normal(math.radians(0.1)),
                                  "azimuth": Normal(math.radians(0.2)), "wind_x": Normal(2.0), "wind_y": Normal(3.0)},
                        samples=n, seed=9).run()
    d = result.deviations
    ref = np.array([scipy_6dof(210.0 + d["speed"][i], launch.elevation + d["elevation"][i], d["azimuth"][i],
                               (d["wind_x"][i], d["wind_y"][i], 0.0)) for i in range(n)])
    assert np.max(np.abs(result.impacts["height"] - ref[:, 0])) < 1e-6
    assert np.max(np.abs(result.impacts["crossrange"] - ref[:, 1])) < 1e-6
    assert np.std(ref[:, 1]) > 0.1                            # a real crossrange spread [ft]


def test_linear_covariance_jacobian_is_the_derivative_of_the_flight(launch):
    names = ("speed", "elevation", "wind_x")
    study = Dispersion(launch, {k: SPREAD[k] for k in names}, samples=10)
    lin = study.linear()
    steps = {"speed": 1e-3, "elevation": 1e-6, "wind_x": 1e-3}
    args = {"speed": lambda e: dict(V0=210.0 + e, theta0=launch.elevation),
            "elevation": lambda e: dict(V0=210.0, theta0=launch.elevation + e),
            "wind_x": lambda e: dict(V0=210.0, theta0=launch.elevation, Vwx=e)}
    for j, name in enumerate(names):
        e = steps[name]
        fd = (np.array(scipy_flight(**args[name](e))) - np.array(scipy_flight(**args[name](-e)))) / (2 * e)
        rows = [lin.names.index(k) for k in ("height", "time", "speed", "angle")]
        np.testing.assert_allclose(lin.jacobian[rows, j], fd, rtol=1e-5, atol=1e-9)


def test_linear_sigma_agrees_with_monte_carlo_for_small_spreads(launch):
    small = {"speed": Normal(0.3), "elevation": Normal(math.radians(0.01)), "wind_x": Normal(0.2)}
    study = Dispersion(launch, small, samples=4000, seed=5)
    result, lin = study.run(), study.linear()
    for name in ("height", "time", "speed", "angle"):
        mc = result.summary(name)["sd"]
        assert lin.sd(name) == pytest.approx(mc, rel=0.05)              # sampling error of sd: 1.1 %
        # on the same samples the linear prediction differs from the flights only by the curvature
        row = lin.jacobian[lin.names.index(name)]
        predicted = sum(row[j] * result.deviations[k] for j, k in enumerate(lin.variables))
        assert np.std(predicted, ddof=1) == pytest.approx(mc, rel=2e-3)
    assert lin.mean["height"] == pytest.approx(result.summary("height")["mean"], abs=4 * lin.sd("height") / 60)


def test_linear_crossrange_of_the_6dof_arrow_agrees_with_monte_carlo(launch):
    spatial = SpatialLaunch(R, launch.elevation)
    study = Dispersion(spatial, {"azimuth": Normal(math.radians(0.02)), "wind_y": Normal(0.3),
                                 "speed": Normal(0.3)}, samples=3000, seed=6)
    result, lin = study.run(), study.linear()
    for name in ("crossrange", "height"):
        assert lin.sd(name) == pytest.approx(result.summary(name)["sd"], rel=0.06)    # sampling error 1.3 %
    # a crosswind from the left (V_wy > 0) drifts the arrow to the right (+y): Didion's lag, not weathervaning
    assert lin.jacobian[lin.names.index("crossrange"), lin.variables.index("wind_y")] > 0
    assert lin.jacobian[lin.names.index("crossrange"), lin.variables.index("azimuth")] == pytest.approx(R, rel=0.02)


def test_the_same_seed_gives_the_same_bits_for_any_split_and_on_a_two_worker_cluster(launch):
    spread = {"speed": Normal(3.0), "elevation": Normal(math.radians(0.1))}
    n = 2 * BLOCK + 500                                   # chunks that start inside later random blocks
    base = Dispersion(launch, spread, samples=n, seed=7, chunk=n).run().impacts["height"]
    small = Dispersion(launch, spread, samples=n, seed=7, chunk=1777).run(threads=3).impacts["height"]
    from dask.distributed import LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster:                       # "a cluster": reached by its address
        dask = Dispersion(launch, spread, samples=n, seed=7, chunk=3000).run(
            scheduler=cluster.scheduler_address).impacts["height"]
    assert np.array_equal(base, small) and np.array_equal(base, dask)
    other = Dispersion(launch, spread, samples=n, seed=8).run().impacts["height"]
    assert not np.array_equal(base, other)


def test_draws_are_keyed_by_sample_and_variable():
    codes = {"speed": 0, "wind_x": 3}
    a = draw({"speed": Normal(1.0)}, codes, 3, 0, 2 * BLOCK + 5)
    b = draw({"speed": Normal(1.0), "wind_x": Normal(1.0)}, codes, 3, BLOCK + 1, 2 * BLOCK + 3)
    assert np.array_equal(a["speed"][BLOCK + 1:2 * BLOCK + 3], b["speed"])  # other variables change nothing
    assert not np.array_equal(b["speed"], b["wind_x"])


def test_distributions_have_their_moments():
    codes = {"speed": 0}
    n = 40_000
    for dist, mean, var in ((Normal(2.0, mean=1.0), 1.0, 4.0), (Uniform(-1.0, 3.0), 1.0, 16 / 12),
                            (Samples([1.0, 2.0, 6.0]), 3.0, 14 / 3)):
        x = draw({"speed": dist}, codes, 1, 0, n)["speed"]
        assert dist.moments == pytest.approx((mean, var))
        assert np.mean(x) == pytest.approx(mean, abs=5 * math.sqrt(var / n))
        assert np.var(x) == pytest.approx(var, rel=0.05)
    assert set(draw({"speed": Samples([1.0, 2.0, 6.0])}, codes, 1, 0, 500)["speed"]) == {1.0, 2.0, 6.0}


def test_statistics_against_closed_forms():
    s = summary([1.0, 2.0, 3.0, 4.0, 5.0])
    assert s == pytest.approx({"mean": 3.0, "sd": math.sqrt(2.5), "p05": 1.2, "p50": 3.0, "p95": 4.8})
    ell = ellipse([[4.0, 0.0], [0.0, 1.0]], 0.95)
    k = math.sqrt(-2.0 * math.log(0.05))                 # χ²(2) quantile
    assert ell["semi_axes"] == pytest.approx((2.0 * k, k)) and abs(math.cos(ell["angle"])) == pytest.approx(1.0)
    assert hit_fraction([0.0, 0.0, 3.0, 0.0], [0.0, 0.9, 0.0, -2.0], (0.0, 0.0), 1.0) == pytest.approx(
        (0.5, math.sqrt(0.25 / 4)))


def test_bad_studies_are_refused_with_the_reason(launch):
    with pytest.raises(DispersionError, match="6-DOF"):
        Dispersion(launch, {"azimuth": Normal(0.01)}, samples=10)
    with pytest.raises(DispersionError, match="unknown variable"):
        Dispersion(launch, {"spin": Normal(0.01)}, samples=10)
    with pytest.raises(DispersionError, match="samples"):
        Dispersion(launch, {}, samples=0)
    with pytest.raises(DispersionError, match="Normal, Uniform or Samples"):
        Dispersion(launch, {"speed": 3.0}, samples=10)
    with pytest.raises(ValueError, match="sd"):
        Normal(-1.0)
    with pytest.raises(ValueError, match="swap"):
        Uniform(2.0, 1.0)
    with pytest.raises(DispersionError, match="cannot aim"):
        PlanarLaunch.aimed(1200.0)
    assert PlanarLaunch(R, 0.1, case=ARROW_7_3_4).nominal["K3"] == K["K3"]


def test_spatial_aim_in_a_crosswind_puts_the_mean_impact_on_the_target():
    from aerotraj.models import Wind
    wind = Wind(cross=8.0)                                    # from the left, V_wy = +8 ft/s
    aimed = SpatialLaunch.aimed(R, wind=wind)
    assert aimed.azimuth < 0 and aimed.wind_y == 8.0          # aimed left, into the wind
    height, cross = scipy_6dof(210.0, aimed.elevation, aimed.azimuth, wind.vector)   # independent re-flight
    assert abs(height) < 1e-3 and abs(cross) < 1e-3          # [ft]
    study = Dispersion(aimed, {"wind_y": Normal(0.5), "azimuth": Normal(math.radians(0.05))}, samples=400, seed=3)
    result, lin = study.run(), study.linear()
    s = result.summary("crossrange")
    se = s["sd"] / math.sqrt(400)
    assert abs(s["mean"]) < 3 * se and abs(lin.mean["crossrange"]) < 1e-3
    # the planar aim (azimuth 0) would land downwind, many standard errors off the target
    _, drift = scipy_6dof(210.0, SpatialLaunch.aimed(R).elevation, 0.0, wind.vector)
    assert drift > 20 * se
