"""
Goddard's rocket in three phases
================================

Full thrust, singular arc, coast — the highest climb. A rocket climbs vertically against
drag and inverse-square gravity (the point-mass form of Phillips's translational
equations, 7.2.20 along the vertical, with a varying mass), normalised as in COPS 3.0
(Dolan, Moré & Munson, ANL/MCS-TM-273, 2004, problem 10). The optimal thrust is
bang–singular–bang; we state it as three phases joined at free switching times, solve
them as one NLP, and check the final height against the published COPS optimum
h(tf) = 1.01283 and against the one-phase problem.

Run ``python problems/goddard_three_phase.py [--out DIR]``.
"""
import argparse
import math
import sys
from pathlib import Path

import casadi as ca
import numpy as np

from aerotraj.model import Var, make_model
from aerotraj.ocp import MultiPhaseProblem, OptimalControlProblem
from aerotraj.plotting import phases_figure, show_or_save

parser = argparse.ArgumentParser(description="Goddard's rocket in three phases")
parser.add_argument("--out", type=Path, help="directory to write the figure into (default: show it)")
out = parser.parse_args().out

# %%
# The model
# ---------
# In COPS units (h0 = v0 = m0 = g0 = 1; heights in h0, masses in m0, times in
# sqrt(h0/g0)) the climb is::
#
#     dh/dt = v
#     dv/dt = (T − D)/m − g0 (h0/h)²,   D = Dc v² exp(−hc (h − h0)/h0)
#     dm/dt = −T/c
#
# the vertical component of 7.2.20 with the thrust along the flight path. ``make_model``
# writes it; three models differ only in the thrust — ``Tmax`` (no control), free
# ``0 ≤ T ≤ Tmax`` (a control), ``0`` (no control).
H0, M0, G0 = 1.0, 1.0, 1.0
TC, HC, VC, MC = 3.5, 500.0, 620.0, 0.6
DC = 0.5 * VC * M0 / G0                 # drag coefficient
C = 0.5 * math.sqrt(G0 * H0)            # exhaust speed
TMAX = TC * G0 * M0                     # full thrust
COPS_HF = 1.01283                       # published final height


def rocket(thrust):
    """The climb with a fixed thrust (a number) or a free one (``"control"``)."""
    controls = [Var("T", "", "thrust")] if thrust == "control" else []

    def build(s):
        T = s["T"] if thrust == "control" else thrust
        drag = DC * s["v"] ** 2 * ca.exp(-HC * (s["h"] - H0) / H0)
        rates = {"h": s["v"], "v": (T - drag) / s["m"] - G0 * (H0 / s["h"]) ** 2, "m": -T / C}
        return rates, [], []
    return make_model(f"Goddard rocket, T = {thrust}", states=[Var("h", "", "height"), Var("v", "", "speed"),
                                                                 Var("m", "", "mass")],
                      controls=controls, parameters=[], independent=Var("t", "", "time"), build=build)


# %%
# The question
# ------------
# Maximise the final height h(tf) with the final mass at least mc m0, over a free final
# time. The thrust is full, then singular (balancing drag), then zero: three phases on
# their own models, joined at the free switching times t1 and t2, with h, v, m and the
# time continuous at the joins. The full-thrust phase's end t1 is not unique in
# continuous time (the arc may itself begin at full thrust, as the figure shows); the
# height, the cut-off time t2 and tf are.
def three_phases():
    """Full thrust on [0, t1], singular arc on [t1, t2], coast on [t2, tf]."""
    mp = MultiPhaseProblem()
    t1 = mp.variable("t1", guess=0.02, lower=0.0, upper=0.3, description="end of full thrust")
    t2 = mp.variable("t2", guess=0.08, lower=0.0, upper=0.5, description="engine cut-off")
    tf = mp.variable("tf", guess=0.2, lower=0.01, upper=1.0, description="top of the climb")
    burn = mp.phase("burn", rocket(TMAX), intervals=10)
    arc = mp.phase("arc", rocket("control"), intervals=20)
    coast = mp.phase("coast", rocket(0.0), intervals=20)
    burn.span(0.0, t1)
    arc.span(t1, t2)
    coast.span(t2, tf)
    burn.initial_state({"h": H0, "v": 0.0, "m": M0})
    arc.bound("T", lower=0.0, upper=TMAX)
    for phase in (burn, arc, coast):
        phase.bound("m", lower=MC * M0)      # no more fuel than there is
    mp.link(burn, arc)                       # h, v, m and the time continuous at t1 ...
    mp.link(arc, coast)                      # ... and at t2
    coast.maximize(terminal="h")
    return mp


# %%
# The same question in one phase, for the check: one model with the thrust a control
# over the whole flight.
def one_phase(intervals=60):
    """The same question with one model, the thrust a control over the whole flight."""
    ocp = OptimalControlProblem(rocket("control"), intervals=intervals)
    tf = ocp.variable("tf", guess=0.2, lower=0.01, upper=1.0)
    ocp.span(0.0, tf)
    ocp.initial_state({"h": H0, "v": 0.0, "m": M0})
    ocp.bound("T", lower=0.0, upper=TMAX)
    ocp.bound("m", lower=MC * M0)
    ocp.bound("h", lower=H0)                 # it climbs (keeps Ipopt's trial steps out of exp overflow)
    ocp.maximize(terminal="h")
    return ocp


# %%
# Solve
# -----
# Both by direct collocation and Ipopt. The singular arc's thrust is guessed at half;
# the coast is guessed by simulation from the arc's end.
sol = three_phases().build().solve(guess={"arc": {"T": TMAX / 2}})
ref = one_phase().build().solve(guess={"h": lambda t: 1 + 0.05 * t / 0.2, "v": 0.3,
                                       "m": lambda t: 1 - 0.4 * t / 0.2, "T": TMAX / 2})
if not (sol.success and ref.success):
    print(f"no answer: {sol.message}; one phase: {ref.message}")
    sys.exit(1)
hf = sol["coast"].final["h"]
print(f"switching times t1 = {sol.variables['t1']:.5f}, t2 = {sol.variables['t2']:.5f}, "
      f"tf = {sol.variables['tf']:.5f}")

# %%
# Check: COPS, the one-phase problem, CVODES
# ------------------------------------------
# COPS reports h(tf) = 1.01283; the one-phase solution must agree too, and every phase
# re-simulated with CVODES from its start must follow the collocated states.
print(f"final height, three phases: {hf:.6f}")
print(f"final height, one phase:    {ref.final['h']:.6f}")
print(f"final height, COPS:         {COPS_HF:.5f}")
worst = max(max(v.state_errors.values()) for v in sol.verify().values())
print(f"CVODES re-simulation of every phase: largest state difference {worst:.1e}")

# %%
# Plot: the phases on shared axes
# -------------------------------
# The thrust is a signal only where it is a control (the singular arc); in the other two
# phases it is the constant of their model, added as a signal to show all three.
# The singular arc's thrust saw-tooths from point to point: collocation leaves a singular
# control weakly determined (the height, the switching times and the states are not).
thrust = {"burn": TMAX, "coast": 0.0}
phases = {name: phase.trajectory if name not in thrust else
          phase.trajectory.with_signals(T=np.full(phase.trajectory.grid.size, thrust[name]),
                                        descriptions={"T": "thrust"})
          for name, phase in sol.phases.items()}
fig = phases_figure(phases, ["T", "h", "v", "m"], "Goddard's rocket: full thrust, singular arc, coast")
show_or_save(fig, out, "goddard_three_phase.png")
