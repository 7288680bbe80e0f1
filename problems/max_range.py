"""
Maximum range of the arrow over level ground
============================================

At which elevation does the Example 7.3.4 arrow fly farthest before it comes back to
the launch height, and how far? In a vacuum the answer is 45° and V0²/g = 1371 ft; drag
(7.3.33) shortens it and lowers the angle. The range is the free end of the span of the
range-domain model (7.3.37), maximised by direct collocation and Ipopt. We check the
optimum by flying neighbouring launches with CVODES: each must land shorter.

Run ``python problems/max_range.py [--out DIR]``.
"""
import argparse
import math
from pathlib import Path

from aerotraj.launch import ProjectileLaunch
from aerotraj.models import ARROW_7_3_4
from aerotraj.plotting import flight_panels, show_or_save
from aerotraj.simulate import Stop, simulate
from aerotraj.units import convert

parser = argparse.ArgumentParser(description="maximum range of the Example 7.3.4 arrow")
parser.add_argument("--out", type=Path, help="directory to write the figure into (default: show it)")
out = parser.parse_args().out

# %%
# The model and the question
# --------------------------
# :class:`~aerotraj.launch.ProjectileLaunch` states the launch problems on the arrow of
# 7.3.35: here the span 0 → R of the range-domain model with R a decision variable,
# maximised, with the final height fixed at the launch height. Its statement is an
# ordinary :class:`~aerotraj.OptimalControlProblem`:
launch = ProjectileLaunch(ARROW_7_3_4)
print(launch.statement("max_range"))

# %%
# Solve
# -----
# The first guess is a CVODES flight at 40°; Ipopt then maximises R.
best = launch.max_range()
print(best.message)
print(f"maximum range {best.range:.4f} ft = {convert(best.range, 'ft', 'yd'):.4f} yd "
      f"at θ0 = {math.degrees(best.elevation):.6f}°, time of flight {best.time_of_flight:.5f} s")


# %%
# Check: neighbouring launches land shorter
# -----------------------------------------
# Fly 7.3.35 in time from θ0 ± 0.5° until the arrow descends through the launch height.
def landing(theta0):
    """Downrange distance [ft] where a launch at ``theta0`` [rad] comes back to h = 0."""
    state = {**ARROW_7_3_4.initial_state(), "theta": theta0}
    flight = simulate(launch.time_model, state, span=20.0, stop=Stop("h", 0.0, direction=-1), grid=2)
    return flight.final["x_f"]


for step in (-0.5, 0.0, 0.5):
    print(f"θ0 = {math.degrees(best.elevation) + step:8.4f}°: "
          f"lands at {landing(best.elevation + math.radians(step)):.4f} ft")
assert landing(best.elevation) > max(landing(best.elevation + math.radians(s)) for s in (-0.5, 0.5))

# %%
# Plot: the flight of maximum range
# ---------------------------------
fig = flight_panels(best.solution.resample(301), f"maximum range {convert(best.range, 'ft', 'yd'):.2f} yd "
                    f"at θ0 = {math.degrees(best.elevation):.4f}°", landing=(best.range, 0.0))
show_or_save(fig, out, "max_range.png")
