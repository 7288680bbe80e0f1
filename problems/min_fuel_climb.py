"""
Bryson's minimum-fuel climb, beside the minimum-time climb
==========================================================

The interceptor of the minimum-time climb (dymos's metric data,
:mod:`aerotraj.models.interceptor`) flies the same climb — level at 100 m and Mach 0.4
to 20 km, Mach 1, level — burning as little fuel as it can: the final mass is maximised,
the throttle is free between 0 and 1 and the time is free. Side by side with the
minimum-time climb: how much fuel the slower climb saves and what it costs in time.

The check is the same as for the minimum-time climb: the optimal α(t) and throttle(t)
are re-simulated with CVODES (``verify``) and the final mass of the simulation is
compared with the optimum's. Two bounds bracket the fuel burnt: no more than the
minimum-time climb's (that path is feasible here too), and no less than the fuel whose
thrust work, at the engine's I_sp, pays for the mechanical energy gained (an energy
argument, below).

Run ``python problems/min_fuel_climb.py [--out DIR]``.
"""
import argparse
from pathlib import Path

import numpy as np

from aerotraj.models.interceptor import CLIMB, ISP, interceptor_model
from aerotraj.ocp import OptimalControlProblem
from aerotraj.plotting import climb_figure, show_or_save

parser = argparse.ArgumentParser(description="Bryson's minimum-fuel climb beside the minimum-time climb")
parser.add_argument("--out", type=Path, help="directory to write the figure into (default: show it)")
out = parser.parse_args().out

# %%
# The model and the two questions
# -------------------------------
# One statement for both: the climb's initial state, final conditions and path limits.
# The minimum-time climb holds the throttle at 1 and minimises t_f; the minimum-fuel
# climb leaves the throttle free in [0, 1] (the model's own limit) and maximises the
# final mass.
model = interceptor_model()


def climb(objective: str, t_guess: float) -> OptimalControlProblem:
    """The climb, minimising ``"time"`` or ``"fuel"``."""
    ocp = OptimalControlProblem(model, intervals=30, degree=3)
    t_f = ocp.variable("t_f", guess=t_guess, lower=50.0, upper=1000.0, unit="s", description="time to climb")
    ocp.span(0.0, t_f)
    ocp.initial_state(CLIMB["initial"])
    ocp.bound("alpha", lower=-CLIMB["alpha_max"], upper=CLIMB["alpha_max"])
    ocp.bound("h", lower=CLIMB["h_min"], upper=CLIMB["h_max"])
    ocp.bound("mach", lower=CLIMB["mach_min"], upper=CLIMB["mach_max"])
    for name, value in CLIMB["final"].items():
        ocp.final(name, equals=value)
    if objective == "time":
        ocp.bound("throttle", lower=1.0, upper=1.0)
        ocp.minimize(terminal=t_f)
    else:
        ocp.maximize(terminal=model["m"])
    return ocp


# %%
# Solve
# -----
# The minimum-time climb from the straight-line guess (as in its own example), then the
# minimum-fuel climb from the minimum-time answer; each refined until the CVODES local
# defects are below 1e-6 relative.
start = CLIMB["initial"]


def line(a, b, T=350.0):
    return lambda t: a + (b - a) * t / T


guess = {"t_f": 350.0, "r": line(0.0, 111_319.54), "h": line(start["h"], 20_000.0),
         "V": line(start["V"], 283.159), "gamma": 0.0, "m": line(start["m"], 16_841.431),
         "alpha": 0.0, "throttle": 1.0}
fast = climb("time", 350.0).refine(tol=1e-6, guess=guess)
print(f"minimum time: {fast.message}")
frugal = climb("fuel", fast.variables["t_f"]).refine(tol=1e-6, guess=fast.trajectory)
print(f"minimum fuel: {frugal.message}")
print(frugal.refinement.table())

m0 = start["m"]
fuel_fast, fuel_frugal = m0 - fast.final["m"], m0 - frugal.final["m"]
t_fast, t_frugal = fast.variables["t_f"], frugal.variables["t_f"]
print(f"minimum time: {t_fast:.2f} s, fuel {fuel_fast:.1f} kg, final mass {fast.final['m']:.1f} kg")
print(f"minimum fuel: {t_frugal:.2f} s, fuel {fuel_frugal:.1f} kg, final mass {frugal.final['m']:.1f} kg")
print(f"throttle of the minimum-fuel climb: from {np.min(frugal.resample(401)['throttle']):.6f} to 1")
print(f"fuel saved {fuel_fast - fuel_frugal:.1f} kg ({1 - fuel_frugal / fuel_fast:.1%}) for "
      f"{t_frugal - t_fast:.1f} s more ({t_frugal / t_fast - 1:.1%})")

# %%
# Check: CVODES and the energy bound
# ----------------------------------
# The CVODES re-simulation of the optimal controls ends at the optimum's final mass.
# The energy bound: with the energy height h_e = h + V²/2g0, m g0 dh_e/dt = (T − D) V,
# so the thrust work is ∫ T V dt ≥ ∫ m g0 ḣ_e dt = g0 [m h_e] + g0 ∫ ṁ_f h_e dt
# ≥ g0 (m_f h_e,f − m_0 h_e,0); and ∫ T V dt ≤ V_max ∫ T dt = V_max g0 I_sp Δm. Hence
# Δm ≥ (m_f h_e,f − m_0 h_e,0) / (V_max I_sp), V_max the fastest speed flown.
check = frugal.verify()
simulated_mass = check.trajectory.final["m"]
print(f"verify: largest local defect {check.max_local_defect:.1e} (relative), open-loop error "
      f"{check.max_global_error:.1e}; final mass simulated {simulated_mass:.3f} kg, "
      f"optimum {frugal.final['m']:.3f} kg")
g0 = model.defaults()["g0"]
end_state = frugal.final
h_e0, h_ef = start["h"] + start["V"] ** 2 / (2 * g0), end_state["h"] + end_state["V"] ** 2 / (2 * g0)
path = frugal.resample(401)
least_fuel = (end_state["m"] * h_ef - m0 * h_e0) / (float(np.max(path["V"])) * ISP)
print(f"energy bound: at least {least_fuel:.1f} kg of fuel for h_e {h_e0:.0f} m -> {h_ef:.0f} m; "
      f"burnt {fuel_frugal:.1f} kg")
assert frugal.success and check.max_local_defect < 1e-5
assert abs(simulated_mass - frugal.final["m"]) < 1e-3 * fuel_frugal
assert least_fuel < fuel_frugal < fuel_fast and t_frugal > t_fast

# %%
# Plot: two climbs
# ----------------
# The frugal climb keeps the throttle at full (the least value along it is printed above):
# with a fixed I_sp the fuel is ∫ T dt / (g0 I_sp), and it saves fuel by flying where the
# full thrust is smaller — higher, crossing Mach 1 at 12–14 km instead of in a dive to
# 7 km — at the cost of a longer climb.
fig = climb_figure({f"minimum time ({t_fast:.0f} s, {fuel_fast:.0f} kg)": fast.resample(401),
                    f"minimum fuel ({t_frugal:.0f} s, {fuel_frugal:.0f} kg)": path},
                   title="Bryson's interceptor: minimum-time and minimum-fuel climbs")
show_or_save(fig, out, "min_fuel_climb.png")
