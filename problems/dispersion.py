"""
Dispersion of the Example 7.3.4 arrow at 100 yd: how many arrows hit the gold?
==============================================================================

An archer's bow throws the arrow of Example 7.3.4 at 210 ft/s, give or take 3 ft/s from
shot to shot, and the archer's elevation wanders by 0.1°. Aimed at the centre of a
target 100 yd away (the bow elevation that hits it), where do the arrows land, and what
fraction lands inside the gold, a circle of 4.8 in radius (the 10 and 9 rings of a
122-cm face)?

The arrow flies the longitudinal equations 7.3.35 with downrange distance as the
independent variable (7.3.37), so every flight ends exactly at the target plane; 20 000
sampled launches are flown by the compiled RK4 batch engine, whose accuracy is checked
against CVODES on a sample of them.

The check is the linear-covariance estimate: the exact sensitivities of the impact
height to the launch speed and elevation (CasADi AD through CVODES) give
σ_h² = (∂h/∂V0 σ_V)² + (∂h/∂θ0 σ_θ)², which the Monte Carlo σ must match for spreads
this small.

Run ``python problems/dispersion.py [--out DIR]``.
"""
import argparse
import math
from pathlib import Path

from aerotraj.dispersion import Dispersion, Normal, PlanarLaunch
from aerotraj.plotting import dispersion_figure, show_or_save
from aerotraj.units import convert

parser = argparse.ArgumentParser(description="Monte Carlo dispersion of the Example 7.3.4 arrow at 100 yd")
parser.add_argument("--out", type=Path, help="directory to write the figure into (default: show it)")
out = parser.parse_args().out

# %%
# The model and the aimed launch
# ------------------------------
# The nominal launch is the low-arc bow elevation that puts the arrow on the target
# centre (direct collocation of 7.3.35 in range, as ``aerotraj bow-elevation`` does).
R = convert(100.0, "yd", "ft")
launch = PlanarLaunch.aimed(R)
print(f"aimed elevation θ0 = {math.degrees(launch.elevation):.6f}° for a target {R:g} ft downrange")

# %%
# The question
# ------------
# Deviations of the launch speed (normal, σ = 3 ft/s) and of the elevation (normal,
# σ = 0.1°) about the aimed launch; 20 000 samples from seed 2026 (the same seed gives
# the same samples however the work is split: chunks, threads, Dask workers).
study = Dispersion(launch, {"speed": Normal(3.0), "elevation": Normal(math.radians(0.1))},
                   samples=20_000, seed=2026)

# %%
# Solve
# -----
result = study.run()
height = result.summary("height")
gold = convert(4.8, "in", "ft")
p_hit, p_se = result.hit_probability(gold)
print(f"engine: RK4 with {result.steps} steps in range, height error against CVODES "
      f"{result.check.errors['h']:.1e} ft on {len(result.check.flights)} flights")
print(f"impact height: mean {convert(height['mean'], 'ft', 'in'):.3f} in, "
      f"sd {convert(height['sd'], 'ft', 'in'):.4f} in, 90 % between {convert(height['p05'], 'ft', 'in'):.2f} "
      f"and {convert(height['p95'], 'ft', 'in'):.2f} in")
print(f"time of flight {result.summary('time')['mean']:.4f} s ± {result.summary('time')['sd']:.4f} s")
print(f"inside the gold (r = 4.8 in): {p_hit:.3f} ± {p_se:.3f}")

# %%
# Check: the linear-covariance estimate
# -------------------------------------
linear = study.linear()
ratio = height["sd"] / linear.sd("height")
print(f"linear estimate: sd {convert(linear.sd('height'), 'ft', 'in'):.4f} in "
      f"(∂h/∂V0 = {linear.jacobian[0, 0] * 12:.4f} in per ft/s, "
      f"∂h/∂θ0 = {linear.jacobian[0, 1] * 12 * math.pi / 180:.3f} "
      f"in per degree); Monte Carlo / linear = {ratio:.4f}")
assert abs(ratio - 1.0) < 0.03                      # the sampling error of an sd at n = 20 000 is 0.5 %

# %%
# Plot: impacts, height histogram and a fan of flights
# ----------------------------------------------------
fan = study.trajectories(range(30))
title = f"{result.samples} arrows at 100 yd: σ_V = 3 ft/s, σ_θ = 0.1° (seed {result.seed})"
fig = dispersion_figure(result, trajectories=fan, target_radius=gold, title=title)
show_or_save(fig, out, "dispersion.png")
