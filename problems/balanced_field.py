"""
The balanced field length of a twin-engine airliner
===================================================

An engine fails during the takeoff run. Below the decision speed V1 the crew stops on
the runway (a rejected takeoff); above it they continue on one engine, rotate, lift off
and climb over a 35 ft obstacle. The balanced field length is the runway for which both
choices need the same distance: the flight *branches* at the engine failure, and the two
branches must *end* at the same range. This is dymos's balanced field length example
(``dymos/examples/balanced_field``, dymos 1.x: its aircraft data, its ground-roll and
climb equations after Raymer, *Aircraft Design: A Conceptual Approach*, AIAA 2012, and
its five phases), which reports a field length of 2197 m. We state it as one
multi-phase problem, solve it by direct collocation and Ipopt, and check the range
against dymos's figure and every phase against a CVODES re-simulation.

Run ``python problems/balanced_field.py [--out DIR]``.
"""
import argparse
import math
import sys
from pathlib import Path

import casadi as ca
import matplotlib.pyplot as plt

from aerotraj.model import Var, make_model
from aerotraj.ocp import MultiPhaseProblem
from aerotraj.plotting import show_or_save
from aerotraj.units import DEG, FT, G_SI, convert

parser = argparse.ArgumentParser(description="The balanced field length of a twin-engine airliner")
parser.add_argument("--out", type=Path, help="directory to write the figure into (default: show it)")
out = parser.parse_args().out

# %%
# The aircraft
# ------------
# dymos's data, in SI units (1 lb = 0.45359237 kg exactly): a 174 200 lb airliner with
# two 27 000 lbf engines, on a runway with rolling friction 0.03 (0.3 braking).
LB = 0.45359237                          # [kg]
MASS = 174200 * LB                       # [kg]
THRUST = convert(27000.0, "lbf", "N")    # one engine [N]
RHO, S, SPAN, AR, E = 1.225, 124.7, 35.7, 9.45, 0.801     # [kg/m³], [m²], [m], [-], [-]
CD0, CL0, CL_MAX, ALPHA_MAX = 0.03, 0.5, 2.0, 10 * DEG     # drag, lift at α = 0, linear lift up to α_max
H_WING = 1.0                             # wing height above the centre of gravity [m]
MU_ROLL, MU_BRAKE = 0.03, 0.3
OBSTACLE = 35 * FT                       # [m]
V_STALL = math.sqrt(2 * MASS * G_SI / (RHO * S * CL_MAX))    # [m/s]
DYMOS_FIELD = 2197.0                     # dymos's published balanced field length [m]


# %%
# The model
# ---------
# Lift grows linearly with the angle of attack, CL = CL0 + (α/α_max)(CL_max − CL0); the
# induced drag CD = CD0 + K CL² falls near the ground with McCormick's ground-effect
# factor K = K0 · 33 (h_b)^1.5 / (1 + 33 (h_b)^1.5), h_b = (h + h_w)/(b/2), K0 = 1/(π AR e).
# On the runway the gear carries F_r = W − L cos α − T sin α and friction μ F_r holds
# the aircraft back; in the air the point-mass equations of the flight path hold
# (Phillips's translational equations 7.2.20 in the vertical plane, thrust along the
# body axis at α):
#
#     dV/dt = (T cos α − D)/m − g sin γ,   dγ/dt = (T sin α + L)/(m V) − (g/V) cos γ,
#     dh/dt = V sin γ,   dr/dt = V cos γ.
def lift_and_drag(v, h, alpha):
    """Lift and drag [N] at speed ``v`` [m/s], height ``h`` [m] and angle of attack ``alpha`` [rad]."""
    cl = CL0 + alpha / ALPHA_MAX * (CL_MAX - CL0)
    ground = 33 * ((h + H_WING) / (SPAN / 2)) ** 1.5
    k = ground / (1 + ground) / (math.pi * AR * E)
    q = 0.5 * RHO * v ** 2
    return q * S * cl, q * S * (CD0 + k * cl ** 2)


def runway(name, thrust, mu, rotating=False):
    """The ground roll at a fixed thrust and friction; ``rotating``: α grows at the rate ``omega``."""
    states = [Var("r", "m", "range"), Var("v", "m/s", "airspeed")]
    if rotating:
        states.append(Var("alpha", "rad", "angle of attack"))

    def build(s):
        alpha = s["alpha"] if rotating else 0 * s["v"]
        lift, drag = lift_and_drag(s["v"], 0.0, alpha)
        gear = MASS * G_SI - lift * ca.cos(alpha) - thrust * ca.sin(alpha)
        rates = {"r": s["v"], "v": (thrust * ca.cos(alpha) - drag - mu * gear) / MASS}
        if rotating:
            rates["alpha"] = s["omega"]
        outputs = [(Var("F_r", "N", "runway normal force"), gear),
                   (Var("v_over_v_stall", "", "speed over the stall speed"), s["v"] / V_STALL)]
        return rates, outputs, []
    return make_model(name, states=states, build=build,
                      parameters=[Var("omega", "rad/s", "rotation rate")] if rotating else [])


def climb_model(thrust):
    """The climb after lift-off, the angle of attack the control."""
    def build(s):
        v, gam, alpha = s["v"], s["gam"], s["alpha"]
        lift, drag = lift_and_drag(v, s["h"], alpha)
        rates = {"r": v * ca.cos(gam), "h": v * ca.sin(gam),
                 "v": (thrust * ca.cos(alpha) - drag) / MASS - G_SI * ca.sin(gam),
                 "gam": (thrust * ca.sin(alpha) + lift) / (MASS * v) - G_SI / v * ca.cos(gam)}
        return rates, [(Var("v_over_v_stall", "", "speed over the stall speed"), v / V_STALL)], []
    return make_model("climb on one engine", build=build,
                      states=[Var("r", "m", "range"), Var("h", "m", "height"), Var("v", "m/s", "airspeed"),
                              Var("gam", "rad", "flight-path angle")],
                      controls=[Var("alpha", "rad", "angle of attack", 5 * DEG)])


# %%
# The question
# ------------
# Five phases, as dymos states them. The takeoff run on both engines ends at the event
# V = V1 (V1 free); from there the flight branches: the *rejected takeoff* brakes with
# the engines off until it stops (the event V = 0); the *continued takeoff* rolls on one
# engine to the rotation speed (at least 1.2 V_stall), rotates (α growing linearly,
# for 1 to 5 s) until the gear is unloaded (the event F_r = 0), and climbs with
# 0 ≤ γ ≤ 5° until it clears the obstacle (the event h = 35 ft) at γ = 5° and at least
# 1.25 V_stall. The two branches end at the same range, and that range is minimised.
def balanced_field(intervals=20):
    """The five phases, their links and the branches' common final range."""
    mp = MultiPhaseProblem()
    t1 = mp.variable("t1", guess=30.0, lower=1.0, upper=1000.0, unit="s", description="engine failure")
    v1 = mp.variable("V1", guess=70.0, lower=1.0, upper=200.0, unit="m/s", description="decision speed")

    def after(start, phase, guess, lower, upper):
        """``phase.span(start, start + duration)``, the duration a free shared variable; the end."""
        name = next(n for n, p in mp.phases.items() if p is phase)
        end = start + mp.variable(f"{name}_duration", guess=guess, lower=lower, upper=upper, unit="s")
        phase.span(start, end)
        return end

    roll = mp.phase("roll", runway("two engines", 2 * THRUST, MU_ROLL), intervals=intervals)
    roll.span(0.0, t1)
    roll.initial_state({"r": 0.0, "v": 0.0})
    roll.end_when("v", v1, direction="rising")

    rto = mp.phase("rto", runway("engines off, braking", 0.0, MU_BRAKE), intervals=intervals)
    after(t1, rto, 15.0, 1.0, 1000.0)
    rto.end_when("v", 0.0, direction="falling")

    v1_to_vr = mp.phase("v1_to_vr", runway("one engine", THRUST, MU_ROLL), intervals=intervals)
    t_vr = after(t1, v1_to_vr, 10.0, 1.0, 1000.0)
    v1_to_vr.final("v_over_v_stall", lower=1.2)

    rotate = mp.phase("rotate", runway("rotation on one engine", THRUST, MU_ROLL, rotating=True),
                      intervals=max(2, intervals // 2))
    rotate.variable("omega", guess=2 * DEG, lower=0.0, upper=10 * DEG)
    t_lo = after(t_vr, rotate, 3.0, 1.0, 5.0)
    rotate.initial("alpha", equals=0.0)
    rotate.bound("alpha", lower=0.0, upper=10 * DEG)
    rotate.end_when("F_r", 0.0, direction="falling")

    climb = mp.phase("climb", climb_model(THRUST), intervals=intervals, continuous_controls=True)
    after(t_lo, climb, 3.0, 1.0, 100.0)
    climb.initial_state({"h": 0.0, "gam": 0.0})
    climb.bound("alpha", lower=-10 * DEG, upper=15 * DEG)
    climb.bound("gam", lower=0.0, upper=5 * DEG)
    climb.end_when("h", OBSTACLE, direction="rising")
    climb.final("gam", equals=5 * DEG)
    climb.final("v_over_v_stall", lower=1.25)

    mp.link(roll, rto)                                     # both branches start at the engine failure
    mp.link(roll, v1_to_vr)
    mp.link(v1_to_vr, rotate)
    mp.link(rotate, climb, names=["t", "r", "v", "alpha"])  # α: a state while rotating, then the control
    mp.link(rto, climb, at=("final", "final"), names=["r"])  # both branches need the same runway
    rto.minimize(terminal="r")
    return mp


# %%
# Solve
# -----
# The guess of every phase is a simulation from the end of the phase it is linked
# from (the climb from the guessed lift-off, at the control's default α = 5°).
sol = balanced_field().build(ipopt={"max_iter": 500}).solve()
if not sol.success:
    print(f"no answer: {sol.message}")
    sys.exit(1)
field = sol["rto"].final["r"]
print(f"decision speed V1 = {sol.variables['V1']:.2f} m/s at t = {sol.variables['t1']:.2f} s; "
      f"rotation at {sol['rotate'].start:.2f} s, lift-off at {sol['climb'].start:.2f} s")

# %%
# Check: dymos, the two branches, CVODES
# --------------------------------------
# dymos reports 2197 m; the continued takeoff must clear the obstacle exactly where
# the rejected takeoff stops, and every phase re-simulated by CVODES from its start
# must follow the collocated states.
print(f"balanced field length: {field:.1f} m (rejected takeoff), {sol['climb'].final['r']:.1f} m "
      f"(continued takeoff)")
print(f"dymos: {DYMOS_FIELD:.0f} m, difference {100 * (field / DYMOS_FIELD - 1):+.2f} %")
worst = max(max(v.state_errors.values()) for v in sol.verify().values())
print(f"CVODES re-simulation of every phase: largest state difference {worst:.1e}")

# %%
# Plot: the two branches
# ----------------------
# ``sol.path`` joins the phases of one branch into one trajectory (a flight that
# branches has no single ``sol.trajectory``).
rejected = sol.path("roll", "rto")
continued = sol.path("roll", "v1_to_vr", "rotate", "climb")
fig, axes = plt.subplots(2, 1, sharex=True, figsize=(6, 6))
axes[0].plot(rejected["r"], rejected["v"], label="rejected takeoff")
axes[0].plot(continued["r"], continued["v"], label="continued takeoff")
axes[0].axvline(field, color="k", lw=0.8, ls=":")
axes[0].set_ylabel("airspeed [m/s]")
axes[0].legend()
climb = sol["climb"].trajectory
axes[1].plot(climb["r"], convert(climb["h"], "m", "ft"))
axes[1].set_xlabel("range [m]")
axes[1].set_ylabel("height [ft]")
axes[0].set_title("Balanced field: rejected and continued takeoff")
show_or_save(fig, out, "balanced_field.png")
