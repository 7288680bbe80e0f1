"""
Cessna 172 from JSBSim: import, trim against JSBSim's own trim, modes, export
=============================================================================

JSBSim ships a Cessna 172P (``aircraft/c172p``): its aerodynamics as function trees of
tables, its mass balance and its engine, in XML. ``aircraft_model("jsbsim:c172p")``
reads it into the same 12-state rigid-body model (7.3.19) as any aircraft here, exactly
and differentiably. Does the imported airplane fly as JSBSim's does? Trim it in level
cruise at 169 ft/s (100 kt), 4000 ft, compare with JSBSim's own trim of its own model,
then linearize exactly (7.5), name the modes, check them against JSBSim's finite-
difference linearization and export the linear model.

JSBSim flies over a rotating round Earth (latitude 45° here); the flat-Earth model is put
in the same air and gravity through its parameters: JSBSim's density and speed of sound
at 4000 ft, and the effective gravity JSBSim applies there (gravitation plus the
centrifugal part of the Earth's rotation, measured as the acceleration of the airplane
at rest with every force off) with ``W = m g``.

Run ``python problems/c172_from_jsbsim.py [--out DIR]`` (needs ``pip install 'aerotraj[jsbsim]'``).
"""
import argparse
import math
import tempfile
from pathlib import Path

import jsbsim
import numpy as np

import aerotraj
from aerotraj import export
from aerotraj.models import aircraft_model
from aerotraj.plotting import modes_figure, show_or_save

parser = argparse.ArgumentParser(description="Cessna 172 from JSBSim")
parser.add_argument("--out", type=Path, help="directory for the figure and the export (default: show it, "
                                             "export to a temporary directory)")
out = parser.parse_args().out
V, h = 169.0, 4000.0                       # [ft/s], [ft]


class Silent(jsbsim.FGLogger):
    """JSBSim's log, kept out of the console."""

    def set_level(self, level): pass
    def file_location(self, filename, line): pass
    def message(self, message): pass
    def format(self, format): pass
    def flush(self): pass


def jsbsim_at(speed, altitude, *, forces=True):
    """A fresh JSBSim c172p at (speed, altitude), latitude 45°, heading north, level."""
    jsbsim.set_logger(Silent())
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.load_model("c172p")
    for name, value in {"ic/lat-geod-deg": 45.0, "ic/h-sl-ft": altitude, "ic/vt-fps": speed,
                        "ic/gamma-deg": 0.0, "gear/gear-cmd-norm": 0.0}.items():
        fdm[name] = value
    if not forces:                         # nothing but gravity and the Earth's rotation
        for model in ("FGAerodynamics", "FGPropulsion", "FGGroundReactions"):
            fdm[f"simulation/models/{model}/enabled"] = 0
    fdm.run_ic()
    return fdm


# %%
# The model, and JSBSim's own trim of its own c172p
# -------------------------------------------------
model = aircraft_model("jsbsim:c172p", density="constant")
print(f"{model.name}: states {', '.join(model.state_names)}; controls {', '.join(model.control_names)}")

rest = jsbsim_at(0.0, h, forces=False)
rest.suspend_integration()
rest.run()
g = float(np.linalg.norm([rest[f"accelerations/{a}dot-ft_sec2"] for a in "uvw"]))

fdm = jsbsim_at(V, h)
fdm["propulsion/set-running"] = -1
fdm["simulation/do_simple_trim"] = 1       # JSBSim's full trim (raises if it fails)
jsb = {"alpha": fdm["aero/alpha-rad"], "de": fdm["fcs/elevator-pos-rad"], "T": fdm["propulsion/engine/thrust-lbs"]}
air = {"rho": fdm["atmosphere/rho-slugs_ft3"], "a": fdm["atmosphere/a-fps"], "g": g,
       "W": fdm["inertia/mass-slugs"] * g}
print(f"JSBSim's air and gravity at {h:g} ft: rho = {air['rho']:.6g} slug/ft^3, a = {air['a']:.2f} ft/s, "
      f"g = {g:.5f} ft/s^2 (its gravitation alone {fdm['accelerations/gravity-ft_sec2']:.5f})")

# %%
# The question: aerotraj's trim of the imported model
# ---------------------------------------------------
point = aerotraj.trim(model, aerotraj.Level(V=V, h=h), p=air)
print(point.message)
print(f"{'':22s} {'aerotraj':>10s} {'JSBSim':>10s} {'difference':>11s}")
rows = [("alpha [deg]", math.degrees(point["alpha"]), math.degrees(jsb["alpha"])),
        ("elevator de [deg]", math.degrees(point["de"]), math.degrees(jsb["de"])),
        ("thrust T [lbf]", point["T"], jsb["T"])]
for label, ours, theirs in rows:
    print(f"{label:22s} {ours:10.4f} {theirs:10.4f} {ours - theirs:+11.5f}")

# %%
# Check: the same flight to the tolerances
# ------------------------------------------------
# 0.02° in α, 0.03° in the elevator position (JSBSim's ``fcs/elevator-pos-rad``, the
# model's ``de``), 1 lbf in thrust.
assert abs(rows[0][1] - rows[0][2]) <= 0.02 and abs(rows[1][1] - rows[1][2]) <= 0.03
assert abs(rows[2][1] - rows[2][2]) <= 1.0

# %%
# The linear model and its modes, against JSBSim's finite differences
# --------------------------------------------------------------------
# ``aerotraj.linearize`` differentiates the model exactly; JSBSim's ``FGLinearization``
# perturbs its own simulation (with its engine's rpm and its controls as extra states).
# The short period and the roll agree; JSBSim's phugoid also feels the propeller's
# thrust changing with speed (here the thrust is a control, held).
lin = aerotraj.linearize(point, outputs=["V", "alpha", "beta", "gamma"])
modes = {m.name: m for m in lin.modes()}
theirs = np.linalg.eigvals(np.array(jsbsim.FGLinearization(fdm).system_matrix))
print(f"{'mode':14s} {'aerotraj':>24s} {'JSBSim':>24s}")
for name in ("short period", "roll", "Dutch roll", "phugoid", "spiral"):
    lam = modes[name].eigenvalue
    near = theirs[np.argmin(np.abs(theirs - lam))]
    print(f"{name:14s} {lam.real:11.5f} {lam.imag:+11.5f}i {near.real:11.5f} {near.imag:+11.5f}i")
for name in ("short period", "roll"):
    lam = modes[name].eigenvalue
    assert np.min(np.abs(theirs - lam)) <= 2e-3 * abs(lam), name

# %%
# Export the linear model
# -----------------------
with tempfile.TemporaryDirectory() as scratch:
    directory = out if out is not None else Path(scratch)
    written = export.export(lin, directory, formats=["c", "npz", "json", "matlab"], name="c172p")
    print("exported:", ", ".join(p.name for paths in written.values() for p in paths))
    assert np.array_equal(export.load_npz(directory / "c172p.npz").A, lin.A)

# %%
# Plot: the eigenvalues in the complex plane
# ------------------------------------------
show_or_save(modes_figure(list(modes.values()), f"JSBSim c172p imported: modes at level trim, V = {V:g} ft/s, "
                          f"h = {h:g} ft"), out, "c172_modes.png")
