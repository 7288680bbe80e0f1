"""BatchEngine: the compiled RK4 batch integrator against closed forms, CVODES and its own order.

Closed form: the vacuum flight in the range domain (K0…K4 = 0), whose height at x is
``x tan θ0 − g x² / (2 V0² cos² θ0)``. Cross-checks: the Example 7.3.4 arrow against
CVODES at tight tolerances; the error falls as steps⁻⁴ (the method is fourth order);
sin/cos carried as states give the same solution as without. Failures: a guard reached
mid-flight, a tolerance the step count misses, controls, bad input. The kernel cache is
shared across processes.
"""

import math
import os
import subprocess
import sys

import numpy as np
import pytest

from aerotraj.model import ModelInputError
from aerotraj.models import ARROW_7_3_4, aircraft_model, projectile_model
from aerotraj.simulate import BatchEngine, GuardViolation, SimulationError, simulate, simulate_batch

G = 32.174
ARROW = ARROW_7_3_4.model().with_independent("x_f")
R = 300.0


def launches(n, seed=3):
    rng = np.random.default_rng(seed)
    V0 = 210.0 + 3.0 * rng.standard_normal(n)
    th = math.radians(5.0) + math.radians(0.5) * rng.standard_normal(n)
    return {"u": V0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": th}, V0, th


def test_vacuum_flight_meets_the_parabola_in_the_range_domain():
    vacuum = projectile_model(0.0, 0.0, 0.0, 0.0, 0.0).with_independent("x_f")
    x0, V0, th = launches(50)
    out = BatchEngine(vacuum, 40).run(x0, span=R)
    height = R * np.tan(th) - G * R**2 / (2.0 * V0**2 * np.cos(th) ** 2)
    np.testing.assert_allclose(out["h"], height, rtol=0, atol=1e-9)
    np.testing.assert_allclose(out["t"], R / (V0 * np.cos(th)), rtol=1e-12)


def test_arrow_batch_matches_cvodes_flight_by_flight():
    x0, _, _ = launches(6)
    out = BatchEngine(ARROW, 60).run(x0, span=R, threads=2)
    for i in range(6):
        ref = simulate(ARROW, {k: (v[i] if np.ndim(v) else v) for k, v in x0.items()}, span=R, rtol=1e-12,
                       atol=1e-12).final
        assert abs(out["h"][i] - ref["h"]) < 1e-6
        assert abs(out["t"][i] - ref["t"]) < 1e-7


def test_error_falls_as_the_fourth_power_of_the_step():
    x0, _, _ = launches(1)
    ref = simulate(ARROW, {k: (v[0] if np.ndim(v) else v) for k, v in x0.items()}, span=R, rtol=1e-13,
                   atol=1e-13).final["h"]
    e1 = abs(BatchEngine(ARROW, 20).run(x0, span=R)["h"][0] - ref)
    e2 = abs(BatchEngine(ARROW, 40).run(x0, span=R)["h"][0] - ref)
    assert 12.0 < e1 / e2 < 20.0                          # 2⁴ = 16


def test_sin_cos_as_states_give_the_same_solution():
    # two discretisations of one ODE: each within RK4's error of the other, converging together
    x0, _, _ = launches(20)
    lifted, plain = BatchEngine(ARROW, 50, lift=True), BatchEngine(ARROW, 50, lift=False)
    assert lifted.lifted.angles == (ARROW.state_names.index("theta"),) and plain.lifted is None
    gap = np.max(np.abs(lifted.run(x0, span=R)["h"] - plain.run(x0, span=R)["h"]))
    assert 0 < gap < 1e-6
    fine = np.max(np.abs(BatchEngine(ARROW, 400, lift=True).run(x0, span=R)["h"]
                         - BatchEngine(ARROW, 400, lift=False).run(x0, span=R)["h"]))
    assert fine < gap / 1000                               # (400/50)⁴ = 4096


def test_threads_and_slices_give_identical_bits():
    x0, _, _ = launches(1001)
    engine = BatchEngine(ARROW, 46)
    one, two = engine.run(x0, span=R, threads=1), engine.run(x0, span=R, threads=3)
    part = engine.run({k: (v[500:] if np.ndim(v) else v) for k, v in x0.items()}, span=R)
    assert np.array_equal(one["h"], two["h"]) and np.array_equal(one["h"][500:], part["h"])


def test_for_tolerance_picks_enough_steps_and_check_measures_them():
    x0, _, _ = launches(4)
    engine = BatchEngine.for_tolerance(ARROW, x0, span=R, tolerance={"h": 1e-6})
    check = engine.check(x0, span=R, tolerance={"h": 1e-6})
    assert check.passed and check.errors["h"] <= 1e-6 and 20 < engine.steps < 120
    with pytest.raises(SimulationError, match="misses the stated tolerance"):
        BatchEngine(ARROW, 8).check(x0, span=R, tolerance={"h": 1e-6})


def test_a_flight_turning_back_reaches_the_range_domain_guard():
    x0 = {"u": 210.0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": np.array([0.1, math.radians(88.0)])}
    with pytest.raises(GuardViolation, match="flight 1 .*monotonic|flight 1"):
        BatchEngine(ARROW, 200).run(x0, span=2000.0)


def test_bad_input_is_named():
    with pytest.raises(ModelInputError, match="controls"):
        BatchEngine(aircraft_model("navion"), 10)
    with pytest.raises(ModelInputError, match="steps"):
        BatchEngine(ARROW, 0)
    with pytest.raises(ModelInputError, match="x0"):
        BatchEngine(ARROW, 10).run({"u": 1.0}, span=R)
    with pytest.raises(ModelInputError, match="tolerance"):
        BatchEngine(ARROW, 10).check(launches(2)[0], span=R, tolerance={"nope": 1.0})


def test_simulate_batch_takes_the_range_domain_x0_of_the_readme():
    x0 = {**ARROW_7_3_4.initial_state(), "t": 0.0}           # names x_f, the independent variable
    out = simulate_batch(ARROW, x0, span=R)
    assert out["h"][0] == pytest.approx(simulate(ARROW, x0, span=R).final["h"], abs=1e-8)
    with pytest.raises(ModelInputError, match="span starts"):
        simulate_batch(ARROW, {**x0, "x_f": 5.0}, span=(0.0, R))


def test_the_kernel_is_compiled_once_and_reused_by_another_process(tmp_path):
    env = {**os.environ, "AEROTRAJ_CACHE": str(tmp_path)}
    code = ("from aerotraj.models import ARROW_7_3_4; from aerotraj.simulate import BatchEngine; "
            "BatchEngine(ARROW_7_3_4.model().with_independent('x_f'), 10)")
    subprocess.run([sys.executable, "-c", code], env=env, check=True)
    libs = sorted((tmp_path / "kernels").glob("*.so"))
    assert len(libs) == 1 and len(list((tmp_path / "kernels").glob("*.sha256"))) == 1
    stamp = libs[0].stat().st_mtime_ns
    subprocess.run([sys.executable, "-c", code.replace("10)", "77)")], env=env, check=True)
    assert sorted((tmp_path / "kernels").glob("*.so")) == libs and libs[0].stat().st_mtime_ns == stamp


def test_an_unwritable_cache_falls_back_to_a_private_temporary_directory(tmp_path):
    env = {**os.environ, "AEROTRAJ_CACHE": "/proc/aerotraj-cannot-be-here", "TMPDIR": str(tmp_path)}
    code = ("from aerotraj.models import ARROW_7_3_4; from aerotraj.simulate import BatchEngine; "
            "print(BatchEngine(ARROW_7_3_4.model().with_independent('x_f'), 10).run("
            "{'u': 210.0, 'w': 0.0, 'q': 0.0, 't': 0.0, 'z_f': 0.0, 'theta': 0.1}, span=300.0)['h'][0])")
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert math.isfinite(float(done.stdout))
    assert "is not used" in done.stderr and str(tmp_path / "aerotraj-kernels-") in done.stderr
    assert not list(tmp_path.glob("aerotraj-*"))          # private to the run, removed at its exit
