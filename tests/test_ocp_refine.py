"""Mesh refinement (OptimalControlProblem.refine): from a coarse mesh to a requested relative local
defect, against known optima — the brachistochrone's cycloid (closed form, tests/test_ocp_controls.py)
and Goddard's rocket in the normalised COPS form (Dolan & Moré, *Benchmarking Optimization Software
with COPS 3.0*, 2004: h_f = 1.01283; to 1e-10 by its bang–singular–coast structure, integrated here
with scipy) — with the mesh finer at Goddard's switching points."""

import math
from functools import lru_cache

import casadi as ca
import numpy as np
import pytest

from scipy.integrate import solve_ivp

from aerotraj.model import Var, make_model
from aerotraj.ocp import MeshRefinement, OptimalControlProblem, ProblemError
from aerotraj.ocp.refinement import local_order, observed_order, split_mesh
from test_ocp_controls import END, T_STAR, bead


def brachistochrone(N=4):
    ocp = OptimalControlProblem(bead(), intervals=N, degree=3)              # quadratic θ by default
    T = ocp.variable("T", guess=1.0, lower=0.1, upper=5.0, unit="s")
    ocp.span(0.0, T)
    ocp.initial_state({"x": 0.0, "y": 0.0, "v": 0.0})
    ocp.final("x", equals=END[0])
    ocp.final("y", equals=END[1])
    ocp.bound("theta", lower=-math.pi / 2, upper=math.pi / 2)
    ocp.minimize(terminal=T)
    return ocp


BEAD_GUESS = {"x": lambda t: END[0] * t, "y": lambda t: END[1] * t, "v": lambda t: 3.0 * t, "theta": 0.5}


def goddard_rocket():
    """COPS: h' = v, v' = (T − D)/m − 1/h², m' = −T/c, D = ½·620 v² exp(−500 (h − 1)), c = ½."""
    def build(s):
        drag = 0.5 * 620 * s["v"] ** 2 * ca.exp(-500 * (s["h"] - 1))
        return {"h": s["v"], "v": (s["T"] - drag) / s["m"] - 1 / s["h"] ** 2, "m": -s["T"] / 0.5}, [], []
    return make_model("Goddard rocket (COPS)", states=[Var("h"), Var("v"), Var("m")], controls=[Var("T")],
                      parameters=[], independent=Var("t"), build=build)


def goddard(N=10):
    m = goddard_rocket()
    ocp = OptimalControlProblem(m, intervals=N, degree=3)
    tf = ocp.variable("tf", guess=0.2, lower=0.05, upper=1.0)
    ocp.span(0.0, tf)
    ocp.initial_state({"h": 1.0, "v": 0.0, "m": 1.0})
    ocp.final("m", equals=0.6)
    ocp.bound("T", lower=0.0, upper=3.5)
    ocp.bound("v", lower=0.0)
    ocp.bound("m", lower=0.6, upper=1.0)
    ocp.maximize(terminal=m["h"])
    return ocp


@lru_cache(maxsize=None)
def goddard_optimum():
    """``(t1, t2, tf, h_f)`` of Goddard's rocket from the structure of its optimal thrust, by scipy.

    Full thrust until the state reaches the singular surface, the singular thrust that keeps it
    there until the fuel is out (m = 0.6), then a coast to the apogee (v = 0). The surface: with
    H = λh v + λv ((T − D)/m − g) − λm T/c, the switching function φ = λv/m − λm/c, φ = φ' = 0 and
    H = 0 (free final time) give v (∂D/∂v + D/c) = D + m g, which for D = D0 v² e^{−β(h−1)} is
    S = D (1 + v/c) − m g = 0; the singular thrust is the T that makes dS/dt = 0.
    """
    D0, beta, c, Tmax = 310.0, 500.0, 0.5, 3.5

    def forces(h, v):
        return D0 * v * v * math.exp(-beta * (h - 1)), 1 / h**2

    def surface(t, y):
        (_, v, m), (D, g) = y, forces(y[0], y[1])
        return D * (1 + v / c) - m * g

    def singular(h, v, m):
        D, g = forces(h, v)
        S_h, S_v, S_m = -beta * D * (1 + v / c) + 2 * m / h**3, 2 * D / v * (1 + v / c) + D / c, -g
        return (S_v * (D / m + g) - S_h * v) / (S_v / m - S_m / c)    # S_h h' + S_v v' + S_m m' = 0

    def flight(thrust):
        def rates(t, y):
            (_, v, m), (D, g), T = y, forces(y[0], y[1]), thrust(*y)
            return [v, (T - D) / m - g, -T / c]
        return rates

    def leg(thrust, t0, y0, event):
        event.terminal = True
        run = solve_ivp(flight(thrust), (t0, 2.0), y0, events=event, method="DOP853", rtol=1e-13, atol=1e-13)
        return run.t_events[0][0], run.y_events[0][0], run

    t1, y1, _ = leg(lambda h, v, m: Tmax, 0.0, [1.0, 0.0, 1.0], surface)
    t2, y2, arc = leg(singular, t1, y1, lambda t, y: y[2] - 0.6)
    assert all(0 < singular(*y) < Tmax for y in arc.y.T)                       # inside the bounds throughout
    tf, y3, _ = leg(lambda h, v, m: 0.0, t2, y2, lambda t, y: y[1])
    return t1, t2, tf, y3[0]


GODDARD_GUESS = {"h": lambda t: 1 + 0.06 * t, "v": 0.05, "m": lambda t: 1 - 2 * t, "T": 1.75}


def test_brachistochrone_refines_to_1e_8_of_the_cycloid():
    sol = brachistochrone(N=4).refine(tol=1e-8, guess=BEAD_GUESS)
    assert sol.success, sol.message
    history = sol.refinement
    assert isinstance(history, MeshRefinement) and history.converged
    assert history.passes[0].intervals == 4 and history.passes[0].max_error > 1e-8     # the coarse start misses
    assert history.passes[-1].max_error < 1e-8 and len(history.passes) >= 2
    assert [p.intervals for p in history.passes] == sorted(p.intervals for p in history.passes)
    assert abs(sol.variables["T"] - T_STAR) / T_STAR < 1e-8
    # the claim re-checked by the full verification of the returned solution
    assert sol.verify().max_local_defect < 1e-8
    assert "met tol=1e-08" in sol.message and "pass  intervals" in history.table()


@pytest.fixture(scope="module")
def goddard_refined():
    return goddard(N=10).refine(tol=1e-8, guess=GODDARD_GUESS)


def test_goddard_structure_reference_is_the_published_optimum():
    t1, t2, tf, hf = goddard_optimum()
    assert hf == pytest.approx(1.01283, abs=1e-5)                              # COPS's six digits
    assert 0.0 < t1 < t2 < tf


def test_goddard_refines_to_1e_8_of_its_optimum(goddard_refined):
    sol = goddard_refined
    assert sol.success, sol.message
    assert sol.refinement.passes[0].max_error > 1e-7 and sol.refinement.max_error < 1e-8
    t1, t2, tf, hf = goddard_optimum()
    assert abs(sol.final["h"] - hf) / hf < 1e-8
    assert sol.variables["tf"] == pytest.approx(tf, abs=1e-5)
    assert sol.objective == pytest.approx(sol.final["h"], abs=1e-14)
    check = sol.verify()
    assert check.max_local_defect < 1e-8
    assert abs(check.trajectory.final["h"] - sol.final["h"]) < 1e-7            # open loop lands on it
    assert abs(check.final_residuals["m"]) < 1e-8                              # burnout at m = 0.6


def test_goddard_mesh_is_finer_at_the_switching_points(goddard_refined):
    # full thrust until t1, a singular arc, burnout (m = 0.6) at t2, then coast: the refined intervals
    # at t1 and t2 (from the scipy structure solution) are much shorter than those of the smooth coast
    sol = goddard_refined
    t1, t2, _, _ = goddard_optimum()
    mesh, h = sol.mesh, np.diff(sol.mesh)

    def near(s):                                     # the shortest interval within 0.005 of s
        return h[(mesh[1:] > s - 0.005) & (mesh[:-1] < s + 0.005)].min()

    coast = h[mesh[:-1] > t2 + 0.03]
    arc = h[(mesh[:-1] > 0.04) & (mesh[1:] < 0.06)]                             # the singular arc's middle
    for switch in (t1, t2):
        assert near(switch) < coast.max() / 5 and near(switch) < arc.min() / 2, switch
    assert 10 < sol.refinement.passes[-1].intervals < 100


def test_refinement_never_claims_success_when_the_budget_ends():
    sol = brachistochrone(N=4).refine(tol=1e-13, guess=BEAD_GUESS, max_passes=1)
    assert not sol.success and not sol.refinement.converged
    assert "did NOT meet tol=1e-13" in sol.message and "max_passes=1" in sol.message
    assert sol.refinement.max_error == pytest.approx(sol.relative_local_defects().max(), rel=1e-3)
    small = brachistochrone(N=4).refine(tol=1e-13, guess=BEAD_GUESS, max_intervals=6)
    assert not small.success and "max_intervals=6" in small.message


def test_a_global_p_step_when_the_intervals_run_out():
    sol = brachistochrone(N=4).refine(tol=1e-10, guess=BEAD_GUESS, max_intervals=6, max_degree=5)
    degrees = [p.degree for p in sol.refinement.passes]
    assert degrees[0] == 3 and max(degrees) > 3
    assert [p.control_degree - p.degree for p in sol.refinement.passes] == [-1] * len(degrees)
    assert sol.success, sol.message
    assert abs(sol.variables["T"] - T_STAR) / T_STAR < 1e-9


def test_split_mesh_follows_the_error_ratio_and_the_order():
    mesh = np.array([0.0, 0.25, 0.5, 1.0])
    tol, q = 1e-8, 4
    # e < tol: kept; (2e/tol)^(1/4) = 2.0 → 2 pieces; 2e/tol = 3^4·1.01 → 4 pieces (ceil of 3.0025)
    errors = np.array([0.5e-8, 8e-8, 0.5 * 81 * 1.01 * 1e-8])
    new, parent, pieces = split_mesh(mesh, errors, tol, q)
    np.testing.assert_allclose(new, [0.0, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875, 1.0])
    assert parent.tolist() == [0, 1, 1, 2, 2, 2, 2] and pieces.tolist() == [1, 2, 4]
    assert split_mesh(mesh, np.array([1.0, 0.0, 0.0]), tol, q)[0].size == 3 + 10    # at most 10 pieces
    # per-interval orders: order 1 on the second interval makes 2e/tol = 16 pieces, clipped to 10
    assert split_mesh(mesh, errors, tol, np.array([4.0, 1.0, 4.0]))[2].tolist() == [1, 10, 4]
    # the order an interval showed: halved (2 pieces) with the defect down 16× is order 4, down 2× order 1
    q_seen = observed_order(np.array([1e-9, 5e-9, 3e-9]), np.array([16e-9, 10e-9, math.nan]),
                            np.array([2, 2, 1]), 4)
    np.testing.assert_allclose(q_seen, [4.0, 1.0, 4.0])
    assert local_order(goddard().scheme, goddard().control) == 4                   # min(2·3 + 1, 2 + 2)


@pytest.mark.parametrize("kw, match", [(dict(tol=-1.0), "tol must be a positive number"),
                                       (dict(tol="x"), "tol must be a positive number"),
                                       (dict(max_passes=0), "max_passes must be a positive integer"),
                                       (dict(max_intervals=2.5), "max_intervals must be a positive integer"),
                                       (dict(max_degree=2), "max_degree must be from the problem's"),
                                       (dict(nlp_tol=0.0), "nlp_tol must be a positive number")])
def test_bad_refinement_arguments_name_the_argument(kw, match):
    with pytest.raises(ProblemError, match=match):
        brachistochrone().refine(**kw)
