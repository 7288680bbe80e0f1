"""The balanced field length (problems/balanced_field.py): within 1 % of dymos's published 2197 m,
and equal to a hand-written casadi.Opti NLP of the same five phases.

The Opti NLP shares only the example's data and model equations (its ``Model.f``) with
aerotraj: it is its own transcription (Hermite–Simpson, the climb's angle of attack
continuous and piecewise linear), states the branching as plain equalities between the
phases' end-point variables and the events as plain final conditions, as dymos does (no
first-crossing side constraints). Both discretisations converge to the same optimum (at
the optimum the rotation takes its shortest allowed 1 s): 2196.69 m, Opti with 80
intervals a phase, aerotraj with 40.
"""

import importlib.util
import math
import sys
import tempfile
import unittest.mock
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

_spec = importlib.util.spec_from_file_location(
    "balanced_field", Path(__file__).resolve().parents[1] / "problems" / "balanced_field.py")
example = importlib.util.module_from_spec(_spec)
with unittest.mock.patch.object(sys, "argv", [_spec.origin, "--out", tempfile.mkdtemp(prefix="balanced-")]):
    _spec.loader.exec_module(example)          # the worked example runs once, its figure to a temporary folder

DYMOS_FIELD = 2197.0                           # dymos, examples/balanced_field/test/test_balanced_field_length.py


def opti_balanced_field(N=80):
    """The five phases as one hand-written Opti NLP; (field length [m], V1 [m/s], rotation time [s])."""
    DEG = math.pi / 180
    opti = ca.Opti()
    models = {"roll": example.runway("2", 2 * example.THRUST, example.MU_ROLL),
              "rto": example.runway("0", 0.0, example.MU_BRAKE),
              "go": example.runway("1", example.THRUST, example.MU_ROLL),
              "rotate": example.runway("r", example.THRUST, example.MU_ROLL, rotating=True),
              "climb": example.climb_model(example.THRUST)}
    omega = opti.variable()

    def phase(name, duration, control, guess):
        """Hermite–Simpson on N intervals; ``control(k, s)`` the control at s ∈ {0, ½, 1} of interval k."""
        m = models[name]
        f = m.f
        p = omega if name == "rotate" else ca.DM(0, 1)
        X, Xm = opti.variable(m.nx, N + 1), opti.variable(m.nx, N)
        h = duration / N
        for k in range(N):
            f0, fm, f1 = (f(x, control(k, s), p) for x, s in ((X[:, k], 0), (Xm[:, k], 0.5), (X[:, k + 1], 1)))
            opti.subject_to(Xm[:, k] == (X[:, k] + X[:, k + 1]) / 2 + h / 8 * (f0 - f1))
            opti.subject_to(X[:, k + 1] == X[:, k] + h / 6 * (f0 + 4 * fm + f1))
        a, b = np.asarray(guess[0], float), np.asarray(guess[1], float)
        opti.set_initial(X, np.outer(a, 1 - np.linspace(0, 1, N + 1)) + np.outer(b, np.linspace(0, 1, N + 1)))
        opti.set_initial(Xm, np.outer(a, 1 - (np.arange(N) + 0.5) / N) + np.outer(b, (np.arange(N) + 0.5) / N))
        return X

    def duration(lower, upper, guess):
        d = opti.variable()
        opti.subject_to(opti.bounded(lower, d, upper))
        opti.set_initial(d, guess)
        return d

    none = lambda k, s: ca.DM(0, 1)                                            # noqa: E731
    t1, d_rto, d_go, d_rot, d_climb = duration(1, 1000, 30), duration(1, 1000, 15), duration(1, 1000, 10), \
        duration(1, 5, 3), duration(1, 100, 3)
    roll = phase("roll", t1, none, ([0, 0], [1000, 75]))
    opti.subject_to(roll[:, 0] == 0)
    rto = phase("rto", d_rto, none, ([1000, 75], [2000, 0]))
    go = phase("go", d_go, none, ([1000, 75], [1500, 80]))
    opti.subject_to(rto[:, 0] == roll[:, -1])                       # both branches from the engine failure
    opti.subject_to(go[:, 0] == roll[:, -1])
    opti.subject_to(rto[1, -1] == 0)
    opti.subject_to(go[1, -1] >= 1.2 * example.V_STALL)
    rot = phase("rotate", d_rot, none, ([1500, 80, 0], [1700, 85, 5 * DEG]))
    opti.subject_to(rot[:2, 0] == go[:, -1])
    opti.subject_to(rot[2, 0] == 0)
    opti.subject_to(opti.bounded(0, rot[2, :], 10 * DEG))
    opti.subject_to(opti.bounded(0, omega, 10 * DEG))
    opti.set_initial(omega, 2 * DEG)
    gear = models["rotate"].function("gear", ["F_r"])
    opti.subject_to(gear(rot[:, -1], ca.DM(0, 1), omega, 0) == 0)  # lift-off
    nodes, mids = opti.variable(N + 1), opti.variable(N)
    opti.subject_to(opti.bounded(-10 * DEG, nodes, 15 * DEG))
    opti.subject_to(opti.bounded(-10 * DEG, mids, 15 * DEG))
    opti.set_initial(nodes, 5 * DEG)
    opti.set_initial(mids, 5 * DEG)
    alpha = lambda k, s: nodes[k] if s == 0 else nodes[k + 1] if s == 1 else mids[k]   # noqa: E731
    climb = phase("climb", d_climb, alpha, ([1700, 0, 85, 0], [2000, example.OBSTACLE, 88, 5 * DEG]))
    opti.subject_to(climb[[0, 2], 0] == rot[:2, -1])
    opti.subject_to(climb[[1, 3], 0] == 0)
    opti.subject_to(nodes[0] == rot[2, -1])
    opti.subject_to(opti.bounded(0, climb[3, :], 5 * DEG))
    opti.subject_to(climb[1, -1] == example.OBSTACLE)
    opti.subject_to(climb[3, -1] == 5 * DEG)
    opti.subject_to(climb[2, -1] >= 1.25 * example.V_STALL)
    opti.subject_to(rto[0, -1] == climb[0, -1])                    # the balanced field
    opti.minimize(rto[0, -1] / 1000)
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "tol": 1e-10})
    sol = opti.solve()
    return float(sol.value(rto[0, -1])), float(sol.value(roll[1, -1])), float(sol.value(d_rot))


def test_the_example_is_within_one_percent_of_dymos_and_its_branches_end_alike():
    sol = example.sol
    assert sol.success, sol.message
    field = sol["rto"].final["r"]
    assert field == pytest.approx(DYMOS_FIELD, rel=0.01)
    assert sol["climb"].final["r"] == pytest.approx(field, rel=1e-9)
    assert sol["climb"].final["h"] == pytest.approx(example.OBSTACLE, rel=1e-8)
    assert sol["rto"].final["v"] == pytest.approx(0.0, abs=1e-7)
    assert sol["roll"].final["v"] == pytest.approx(sol.variables["V1"], rel=1e-9)
    assert sol["rotate"].final["F_r"] == pytest.approx(0.0, abs=1e-3)            # [N], of a 775 kN weight
    for branch in ("rto", "v1_to_vr"):
        assert sol[branch].start == pytest.approx(sol.variables["t1"], rel=1e-12)
        for n in ("r", "v"):
            assert sol[branch].initial_state[n] == pytest.approx(sol["roll"].final[n], rel=1e-9, abs=1e-9)
    assert max(max(v.state_errors.values()) for v in sol.verify().values()) < 1e-3


@pytest.mark.slow
def test_the_balanced_field_equals_a_hand_written_opti_nlp():
    field, v1, rotation = opti_balanced_field(N=80)
    assert field == pytest.approx(DYMOS_FIELD, rel=0.01)
    sol = example.balanced_field(intervals=40).build(ipopt={"max_iter": 1000}).solve()
    assert sol.success, sol.message
    assert sol["rto"].final["r"] == pytest.approx(field, rel=1e-5)
    assert sol.variables["V1"] == pytest.approx(v1, rel=1e-5)
    assert sol.variables["rotate_duration"] == pytest.approx(rotation, abs=1e-5)
