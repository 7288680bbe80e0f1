"""Branching multi-phase problems, links between any two phase end points and event-ended phases
(aerotraj.ocp.multiphase, OptimalControlProblem.end_when), each against a closed form.

The dynamics are constant accelerations and straight lines, which cubic collocation
integrates exactly, so the optimal-control answers equal the closed forms to the solver's
tolerance: a disagreement is a wrong statement, not a discretisation error.
"""

import math

import numpy as np
import pytest

from aerotraj.model import Var, make_model
from aerotraj.ocp import MultiPhaseProblem, OptimalControlProblem, ProblemError


def constant_acceleration(a):
    """ẋ = v, v̇ = a: a runway roll (a > 0 accelerating, a < 0 braking)."""
    return make_model(f"roll at {a}", states=[Var("x", "m"), Var("v", "m/s")], independent=Var("t", "s"),
                      build=lambda s: {"x": s["v"], "v": a + 0 * s["v"]})


# -- a balanced stop: accelerate at A to V1, then either brake at D to a stop or keep accelerating at
# -- A2 to VR; the two branches start at the same point (V1) and must end at the same distance. With
# -- x1 = V1²/2A: the stop needs x1 + V1²/2D, the go x1 + (VR² − V1²)/2A2, equal when
# -- V1² = VR² D / (A2 + D); the field is then V1²/2 (1/A + 1/D).
A, D, A2, VR = 2.0, 5.0, 1.0, 10.0
V1_EXACT = VR * math.sqrt(D / (A2 + D))
FIELD_EXACT = V1_EXACT ** 2 / 2 * (1 / A + 1 / D)


def balanced_stop(intervals=4):
    mp = MultiPhaseProblem()
    t1 = mp.variable("t1", guess=3.0, lower=0.1, upper=20.0)
    v1 = mp.variable("V1", guess=6.0, lower=0.0, upper=VR)
    roll = mp.phase("roll", constant_acceleration(A), intervals=intervals)
    stop = mp.phase("stop", constant_acceleration(-D), intervals=intervals)
    go = mp.phase("go", constant_acceleration(A2), intervals=intervals)
    roll.span(0.0, t1)
    roll.initial_state({"x": 0.0, "v": 0.0})
    roll.end_when("v", v1, direction="rising")                         # the event speed is a decision
    stop.span(t1, stop.variable("tf", guess=5.0, lower=0.1, upper=40.0))
    stop.end_when("v", 0.0, direction="falling")
    go.span(t1, go.variable("tf", guess=8.0, lower=0.1, upper=40.0))
    go.end_when("v", VR, direction="rising")
    mp.link(roll, stop)                                               # two branches from the roll's end
    mp.link(roll, go)
    mp.link(stop, go, at=("final", "final"), names=["x"])             # both end at the same distance
    stop.minimize(terminal="x")
    return mp


def test_a_balanced_stop_branches_from_one_point_and_its_branches_end_alike():
    sol = balanced_stop().build().solve()
    assert sol.success, sol.message
    assert sol.variables["V1"] == pytest.approx(V1_EXACT, rel=1e-8)
    assert sol["stop"].final["x"] == pytest.approx(FIELD_EXACT, rel=1e-8)
    assert sol["go"].final["x"] == pytest.approx(FIELD_EXACT, rel=1e-8)
    assert sol.variables["t1"] == pytest.approx(V1_EXACT / A, rel=1e-8)
    # both branches start at the roll's end, in time and in every state
    for branch in ("stop", "go"):
        start = {"t": sol[branch].start, **sol[branch].initial_state}
        for n in ("t", "x", "v"):
            assert start[n] == pytest.approx(sol["roll"].final[n], abs=1e-9), (branch, n)
    # each branch ends at its event: stopped, at VR
    assert sol["stop"].final["v"] == pytest.approx(0.0, abs=1e-9)
    assert sol["go"].final["v"] == pytest.approx(VR, rel=1e-9)
    assert sol["stop"].final["t"] == pytest.approx(V1_EXACT / A + V1_EXACT / D, rel=1e-8)
    # a branched flight is no single trajectory; each branch is
    with pytest.raises(ValueError, match=r"phase 'go' starts from the final point of 'roll'.*path\('roll', 'go'\)"):
        _ = sol.trajectory
    branch = sol.path("roll", "go")
    assert branch["x"][-1] == pytest.approx(FIELD_EXACT, rel=1e-8) and np.all(np.diff(branch["t"]) > 0)
    checks = sol.verify()
    assert max(max(v.state_errors.values()) for v in checks.values()) < 1e-8


def test_the_default_guess_of_a_branch_starts_at_its_source_not_at_the_phase_added_before():
    solver = balanced_stop().build()
    w = solver._guess(None, solver.parameter_vector(None))
    _, Z_roll, _ = solver.phases["roll"].unpack(w[solver.variable_map["roll"]])
    _, Z_go, _ = solver.phases["go"].unpack(w[solver.variable_map["go"]])
    # "go" was added after "stop" but is linked from "roll": its guess starts at the roll's guessed end
    assert Z_go[:, 0] == pytest.approx(Z_roll[:, -1])


# -- two phases leaving the same free point: ẋ = u from x(0) = s, cost ∫ u², to x(1) = 1 in one and to
# -- x(2) = 3 in the other. Straight lines cost (1 − s)² and (3 − s)²/2; the best start is s = 5/3,
# -- the cost 4/3.
def line_model():
    return make_model("line", states=[Var("x")], controls=[Var("u")], independent=Var("t"),
                      build=lambda s: {"x": s["u"]})


def test_phases_linked_at_their_initial_points_share_a_free_start():
    mp = MultiPhaseProblem()
    near = mp.phase("near", line_model(), intervals=3)
    far = mp.phase("far", line_model(), intervals=3)
    near.span(0.0, 1.0)
    far.span(0.0, 2.0)
    near.final("x", equals=1.0)
    far.final("x", equals=3.0)
    mp.link(near, far, at=("initial", "initial"))
    near.minimize(integral=near["u"] ** 2)
    far.minimize(integral=far["u"] ** 2)
    sol = mp.build().solve(guess={"near": {"x": 0.0, "u": 0.0}, "far": {"x": 0.0, "u": 0.0}})
    assert sol.success, sol.message
    assert sol["near"].initial_state["x"] == pytest.approx(5 / 3, rel=1e-9)
    assert sol["far"].initial_state["x"] == pytest.approx(5 / 3, rel=1e-9)
    assert sol.objective == pytest.approx(4 / 3, rel=1e-9)


# -- two branches from x = 0 that must end at the same free time T: to x = 1 and to x = 3 with ẋ = u,
# -- cost ∫ u² of both plus T. Straight lines cost 1/T + 9/T; the best T is √10, the cost 2√10.
def test_branches_linked_at_their_final_points_end_at_the_same_free_time():
    mp = MultiPhaseProblem()
    near = mp.phase("near", line_model(), intervals=3)
    far = mp.phase("far", line_model(), intervals=3)
    near.span(0.0, near.variable("T", guess=2.0, lower=0.1, upper=10.0))
    far.span(0.0, far.variable("T", guess=5.0, lower=0.1, upper=10.0))
    for phase, target in ((near, 1.0), (far, 3.0)):
        phase.initial_state({"x": 0.0})
        phase.final("x", equals=target)
    mp.link(near, far, at=("final", "final"), names=["t"])
    near.minimize(integral=near["u"] ** 2, terminal="t")
    far.minimize(integral=far["u"] ** 2)
    sol = mp.build().solve()
    assert sol.success, sol.message
    assert sol.variables["near.T"] == pytest.approx(math.sqrt(10), rel=1e-9)
    assert sol.variables["far.T"] == pytest.approx(math.sqrt(10), rel=1e-9)
    assert sol.objective == pytest.approx(2 * math.sqrt(10), rel=1e-9)


# -- a vertical throw, h = V0 t − g t²/2: it passes h = 15 at t = 1 going up and at t = 3 coming
# -- down, and tops out (climb rate 0) at t = 2, h = 20.
G, V0 = 10.0, 20.0


def throw():
    model = make_model("throw", states=[Var("h", "m"), Var("v", "m/s")], independent=Var("t", "s"),
                       build=lambda s: ({"h": s["v"], "v": -G + 0 * s["v"]}, [(Var("climb_rate", "m/s"), s["v"])],
                                        []))
    ocp = OptimalControlProblem(model, intervals=4)
    ocp.span(0.0, ocp.variable("tf", guess=2.9, lower=0.1, upper=5.0))      # the guess is near the later crossing
    ocp.initial_state({"h": 0.0, "v": V0})
    return ocp


def test_an_event_ends_the_phase_at_the_first_crossing_where_a_final_condition_takes_the_nearest():
    event = throw()
    event.end_when("h", 15.0, direction="rising")
    sol = event.build(tol=1e-10).solve()        # from the far guess the barrier ends at its tolerance: ask for 1e-10
    assert sol.success and sol.variables["tf"] == pytest.approx(1.0, rel=1e-9)
    plain = throw()
    plain.final("h", equals=15.0)
    other = plain.build().solve()
    assert other.success and other.variables["tf"] == pytest.approx(3.0, rel=1e-9)


def test_an_event_on_an_output_falling_to_zero_is_the_apex():
    ocp = throw()
    ocp.end_when("climb_rate", 0.0, direction="falling")
    sol = ocp.build(tol=1e-10).solve()
    assert sol.success
    assert sol.variables["tf"] == pytest.approx(V0 / G, rel=1e-9)
    assert sol.final["h"] == pytest.approx(V0 ** 2 / (2 * G), rel=1e-9)


def test_bad_events_and_end_point_links_name_the_fix():
    ocp = throw()
    with pytest.raises(ProblemError, match="direction must be 'rising'"):
        ocp.end_when("h", 15.0, direction="up")
    with pytest.raises(ProblemError, match="event value is NaN"):
        ocp.end_when("h", math.nan, direction="rising")
    with pytest.raises(ProblemError, match="may depend only on parameters and decision variables"):
        ocp.end_when("h", ocp["v"], direction="rising")
    fixed = OptimalControlProblem(throw().model, intervals=2)
    fixed.span(0.0, 2.0)
    fixed.end_when("h", 15.0, direction="rising")
    with pytest.raises(ProblemError, match="its end must be free"):
        fixed.build()
    mp = MultiPhaseProblem()
    a, b = mp.phase("a", line_model(), intervals=2), mp.phase("b", line_model(), intervals=2)
    with pytest.raises(ProblemError, match="at= must be a pair of ends"):
        mp.link(a, b, at=("end", "start"))
    with pytest.raises(ProblemError, match="at= must be a pair of ends"):
        mp.link(a, b, at="final")
    with pytest.raises(ProblemError, match="not both"):
        mp.link(a, b, names=["x"], expr=lambda p, q: p["x"] - q["x"], equals=0.0)
    mp.link(a, b, at=("final", "final"), names=["y"])
    a.span(0.0, 1.0)
    b.span(0.0, 1.0)
    with pytest.raises(ProblemError, match="names= has 'y'.*they share: x, u, t"):
        mp.build()
