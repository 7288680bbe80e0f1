"""
Where to aim in a crosswind
===========================

The Example 7.3.4 arrow, in six degrees of freedom, with a target 100 yd straight
downrange and a crosswind from the left. At which elevation θ0 and azimuth ψ0 must it
leave the bow? :class:`aerotraj.launch.Launch3D` answers by collocation in the range
domain (7.3.37) and Newton on (θ0, ψ0); we check the answer by re-simulating it with
CVODES, and compare the drift of the same shot aimed straight with Didion's lag law.

Run ``python problems/aim_in_crosswind.py [--crosswind FT/S] [--range YD] [--out DIR]``.
"""
import argparse
import math
import sys
from pathlib import Path

from aerotraj.launch import Launch3D
from aerotraj.models import ARROW_7_3_4, Wind, launch_state_6dof, projectile6dof_model
from aerotraj.plotting import show_or_save, views_figure
from aerotraj.simulate import Stop, simulate
from aerotraj.units import convert

parser = argparse.ArgumentParser(description="where to aim the Example 7.3.4 arrow in a crosswind")
parser.add_argument("--crosswind", type=float, default=10.0, help="crosswind from the left [ft/s] (10)")
parser.add_argument("--range", type=float, default=100.0, help="distance of the target [yd] (100)")
parser.add_argument("--out", type=Path, help="directory to write the figure into (default: show it)")
args = parser.parse_args()
out = args.out
R = convert(args.range, "yd", "ft")

# %%
# The model
# ---------
# The arrow of Example 7.3.4 (K0…K4 of 7.3.35) as a rigid body: Newton's law in body
# axes (7.2.20) with quaternion attitude, the axisymmetric extension of 7.3.33 (side
# force −m K2 u v, yawing moment I (K3 u v − K4 u r), roll damping) and the wind in the
# position rates (7.3.14). A crosswind "from the left" blows toward +y_f (to the right).
wind = Wind(cross=args.crosswind)
model = projectile6dof_model(ARROW_7_3_4, wind=wind)

# %%
# The question
# ------------
# θ0 and ψ0 that put the arrow on a target at (R, 0, 0), launched along its axis at
# V0 = 210 ft/s relative to the ground (7.3.36 in 3-D).
launch = Launch3D(ARROW_7_3_4, wind=wind)

# %%
# Solve
# -----
# Collocation in the range domain (7.3.37), Newton on (θ0, ψ0).
aim = launch.aim(R)
if not aim.success:
    print(f"no answer: {aim.message}")
    sys.exit(1)
print(f"arrow at {launch.speed:g} ft/s, target {args.range:g} yd downrange, crosswind "
      f"{args.crosswind:g} ft/s from the left:")
print(f"  aim elevation θ0 = {math.degrees(aim.elevation):.9f}°")
print(f"  aim azimuth   ψ0 = {math.degrees(aim.azimuth):.9f}° (negative: left, into the wind)")
print(f"  time of flight   = {aim.time_of_flight:.6f} s")

# %%
# Check: re-simulate the answer, and the drift of a straight shot
# ---------------------------------------------------------------
# (a) Re-simulate the answer with CVODES from its launch state to the target range: it
# must arrive at y_f = 0 and z_f = 0. (b) The same shot aimed straight (ψ0 = 0) drifts
# downwind; Didion's lag law, drift ≈ W (t − x/V0), gives its order of magnitude.
x0 = launch_state_6dof(launch.speed, aim.elevation, aim.azimuth, wind.at(0.0))
flight = simulate(model, x0, span=10.0, stop=Stop("x_f", R), grid=201, rtol=1e-10, atol=1e-10)
end = flight.final
print(f"  re-simulated miss: {convert(end['y_f'], 'ft', 'in'):.2e} in crossrange, "
      f"{convert(-end['z_f'], 'ft', 'in'):.2e} in height")
drift = launch.drift(aim)
lag = args.crosswind * (aim.time_of_flight - R / (launch.speed * math.cos(aim.elevation)))
print(f"  drift if aimed straight: {convert(drift, 'ft', 'in'):.3f} in (lag law {convert(lag, 'ft', 'in'):.3f} in)")

# %%
# Plot: the flight from above and from the side
# ---------------------------------------------
# The re-simulated flight from above (downrange to the right, so the right of the shot,
# where the wind blows, is downward) and from the side.
track = {"x_f": flight["x_f"], "y_f": flight["y_f"], "h": -flight["z_f"]}
fig = views_figure(track, f"aim in a crosswind of {args.crosswind:g} ft/s from the left, target at "
                   f"{args.range:g} yd", elevation=aim.elevation, azimuth=aim.azimuth, target=(R, 0.0, 0.0),
                   wind=tuple(wind.at(0.0)))
show_or_save(fig, out, "aim_in_crosswind.png")
