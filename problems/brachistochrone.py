"""
Your own model: the brachistochrone with make_model
===================================================

Every consumer of aerotraj (simulation, optimisation, trim, linearization) takes any
:class:`~aerotraj.model.Model`, and :func:`~aerotraj.model.make_model` builds one from a
few lines of CasADi. Here: a bead sliding without friction under gravity along a wire,
whose slope θ we choose at every instant. Which wire takes it from rest at the origin to
a point (x_B, y_B) in the least time? Bernoulli's answer is a cycloid; for the end point
(π r, 2 r) — the cycloid's lowest point — the time is π √(r/g).

Run ``python problems/brachistochrone.py [--out DIR]``.
"""
import argparse
import math
from pathlib import Path

import casadi as ca
import numpy as np

from aerotraj import OptimalControlProblem
from aerotraj.model import Guard, Var, make_model
from aerotraj.plotting import show_or_save
from aerotraj.units import G_ENGLISH

parser = argparse.ArgumentParser(description="the brachistochrone, a model of your own")
parser.add_argument("--out", type=Path, help="directory to write the figure into (default: show it)")
out = parser.parse_args().out


# %%
# The model
# ---------
# States x (across), y (down) and the speed v; the control θ is the wire's slope below
# the horizontal; gravity g is a parameter with a default. ``build`` receives the
# symbols by name and returns the rates, extra outputs and guards (conditions the
# equations need; none here).
def build(s):
    rates = {"x": s["v"] * ca.cos(s["theta"]),      # ẋ = v cos θ
             "y": s["v"] * ca.sin(s["theta"]),      # ẏ = v sin θ (y down)
             "v": s["g"] * ca.sin(s["theta"])}      # v̇ = g sin θ: gravity along the wire
    outputs = [(Var("h", "ft", "height above the start"), -s["y"])]
    guards: list[Guard] = []
    return rates, outputs, guards


bead = make_model("bead on a wire", independent=Var("t", "s", "time"),
                  states=[Var("x", "ft", "horizontal position"), Var("y", "ft", "depth below the start"),
                          Var("v", "ft/s", "speed along the wire")],
                  controls=[Var("theta", "rad", "slope of the wire below the horizontal")],
                  parameters=[Var("g", "ft/s^2", "gravity", default=G_ENGLISH)],
                  build=build)
print(bead)

# %%
# The question
# ------------
# Minimum time T from rest at the origin to (π r, 2 r), r = 3 ft: a free final time
# (a decision variable as the end of the span), fixed initial and final states.
r = 3.0
# The slope is a continuous piecewise-quadratic control (a constant per interval would
# limit the accuracy to first order in the interval length).
ocp = OptimalControlProblem(bead, intervals=20, degree=3, control_degree=2, continuous_controls=True)
T = ocp.variable("T", guess=1.0, lower=0.1, upper=10.0, unit="s", description="time of descent")
ocp.span(0.0, T)
ocp.initial_state({"x": 0.0, "y": 0.0, "v": 0.0})
ocp.final("x", equals=math.pi * r)
ocp.final("y", equals=2.0 * r)
ocp.bound("theta", lower=-math.pi / 2, upper=math.pi / 2)
ocp.minimize(terminal=T)

# %%
# Solve
# -----
# The guess: a straight wire at 45° held for the guessed time.
sol = ocp.build().solve(guess={"T": 1.0, "theta": math.pi / 4})
print(sol.message)
exact = math.pi * math.sqrt(r / G_ENGLISH)
print(f"least time of descent T = {sol.variables['T']:.6f} s (collocation)")

# %%
# Check: Bernoulli's cycloid
# --------------------------
print(f"cycloid: T = π √(r/g) = {exact:.6f} s; difference {sol.variables['T'] - exact:.1e} s")
straight = math.sqrt(2.0 * math.hypot(math.pi * r, 2.0 * r) ** 2 / (G_ENGLISH * 2.0 * r))
print(f"(a straight wire takes {straight:.4f} s)")
assert abs(sol.variables["T"] - exact) < 1e-4

# %%
# Plot: the optimal wire against the cycloid
# ------------------------------------------
path = sol.resample(101)
phi = np.linspace(0.0, math.pi, 101)
fig = path.plot("y", against="x", labels={"y": "y (down)"}, lw=2.5, label="collocation (20 intervals)",
                title=f"brachistochrone: T = {sol.variables['T']:.5f} s (cycloid {exact:.5f} s)")
ax = fig.axes[0]
ax.plot(r * (phi - np.sin(phi)), r * (1 - np.cos(phi)), "k--", lw=1, label="cycloid x = r(φ − sin φ), y = r(1 − cos φ)")
ax.invert_yaxis()
ax.set_aspect("equal", adjustable="datalim")
ax.legend(loc="upper right", fontsize=8)
show_or_save(fig, out, "brachistochrone.png")
