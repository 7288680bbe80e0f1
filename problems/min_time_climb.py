"""
Bryson's minimum time to climb
==============================

A supersonic interceptor (an F-4 with two J79 engines) starts level at 100 m and
Mach 0.4 and must reach 20 km, Mach 1, level, as fast as it can. This is the classic
problem of Bryson, Desai & Hoffman (*J. Aircraft*, 1969) that dymos, PSOPT, GPOPS-II and
ICLOCS2 all ship; here with the data of dymos's metric version
(``dymos/examples/min_time_climb``): its thrust table over altitude and Mach, its
C_Lα, C_D0 and κ fits over Mach, S = 49.2386 m², I_sp = 1600 s
(:mod:`aerotraj.models.interceptor`). The model is the point-mass flight-path model
(:func:`aerotraj.models.point_mass_model`) in the US 1976 atmosphere.

The answer to check against is dymos's published 321.0 s; independently, the optimal
control is re-simulated with CVODES (``verify``). The famous shape of the answer: the
airplane climbs subsonic, then *dives* through the transonic drag rise to gain speed,
and zooms up to 20 km on the energy it gathered.

Run ``python problems/min_time_climb.py [--out DIR]``.
"""
import argparse
import math
from pathlib import Path

import numpy as np

from aerotraj.models.interceptor import CLIMB, MIN_TIME_DYMOS, interceptor_model
from aerotraj.ocp import OptimalControlProblem
from aerotraj.plotting import climb_figure, show_or_save

parser = argparse.ArgumentParser(description="Bryson's minimum time to climb")
parser.add_argument("--out", type=Path, help="directory to write the figure into (default: show it)")
out = parser.parse_args().out

# %%
# The model
# ---------
# States downrange r, altitude h, airspeed V, flight-path angle γ and mass m; controls
# the angle of attack α and the throttle (held at 1: full thrust all the way). The
# thrust table is a cubic :class:`~aerotraj.tables.Table`: C², so Ipopt's Newton steps
# see continuous first and second derivatives. With linear lookups the gradient jumps at
# every breakpoint of the table: a plain Opti transcription with them cycled for 3000
# iterations between 317 and 325 s without converging; scaled by hand it
# converges, in twice the iterations of the smooth table (``benchmarks/tables.py``).
model = interceptor_model()
print(model)

# %%
# The question
# ------------
# Minimise the final time t_f, from the initial state to h = 20 km, M = 1, γ = 0, with
# −8° ≤ α ≤ 8°, 100 m ≤ h ≤ 20 km and 0.1 ≤ M ≤ 1.8 along the way.
ocp = OptimalControlProblem(model, intervals=30, degree=3)
t_f = ocp.variable("t_f", guess=350.0, lower=50.0, upper=400.0, unit="s", description="time to climb")
ocp.span(0.0, t_f)
ocp.initial_state(CLIMB["initial"])
ocp.bound("throttle", lower=1.0, upper=1.0)
ocp.bound("alpha", lower=-CLIMB["alpha_max"], upper=CLIMB["alpha_max"])
ocp.bound("h", lower=CLIMB["h_min"], upper=CLIMB["h_max"])
ocp.bound("mach", lower=CLIMB["mach_min"], upper=CLIMB["mach_max"])
for name, value in CLIMB["final"].items():
    ocp.final(name, equals=value)
ocp.minimize(terminal=t_f)

# %%
# Solve
# -----
# The guess is dymos's: straight lines from the initial state to the final altitude at
# 283 m/s over 350 s, level, α = 0, as simple as a guess gets. Mesh refinement splits
# the intervals where the CVODES re-simulation finds the largest local defects until
# every one is below 1e-6 relative.
start, T_g = CLIMB["initial"], 350.0


def line(a, b):
    return lambda t: a + (b - a) * t / T_g


guess = {"t_f": T_g, "r": line(0.0, 111_319.54), "h": line(start["h"], 20_000.0),
         "V": line(start["V"], 283.159), "gamma": 0.0, "m": line(start["m"], 16_841.431),
         "alpha": 0.0, "throttle": 1.0}
sol = ocp.refine(tol=1e-6, guess=guess)
print(sol.refinement.table())
print(sol.message)
time = sol.variables["t_f"]
end = sol.final
print(f"minimum time to climb {time:.2f} s (dymos {MIN_TIME_DYMOS:.1f} s, "
      f"{(time / MIN_TIME_DYMOS - 1):+.2%}); final mass {end['m']:.1f} kg")

# %%
# Check: CVODES and dymos
# -----------------------
# Re-simulate the optimal α(t) with CVODES from the initial state: the largest local
# defect (relative), the open-loop error, and how far the simulated end misses the
# final conditions. The time agrees with dymos's published figure.
check = sol.verify()
print(f"verify: largest local defect {check.max_local_defect:.1e} (relative), open-loop error "
      f"{check.max_global_error:.1e}, final-condition residuals "
      + ", ".join(f"{k} {v:.1e}" for k, v in check.final_residuals.items()))
assert sol.success and check.max_local_defect < 1e-5
assert abs(time / MIN_TIME_DYMOS - 1.0) < 0.01

# %%
# Plot: the energy climb
# ----------------------
# Altitude against Mach, with lines of constant specific energy h + V²/2g: the
# airplane climbs to about 11 km subsonic, dives through Mach 1 and zooms. Below, α and
# γ against time.
path = sol.resample(401)
fig = climb_figure({"minimum time": path}, title=f"Bryson's minimum time to climb: {time:.1f} s")
show_or_save(fig, out, "min_time_climb.png")
dive = np.max(np.maximum.accumulate(path["h"]) - path["h"])      # the deepest descent from a peak
print(f"transonic dive: {dive:.0f} m of height traded for speed; largest |α| "
      f"{math.degrees(np.max(np.abs(path['alpha']))):.2f}°")
