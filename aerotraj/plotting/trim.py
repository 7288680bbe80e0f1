"""The figure of a trim sweep: angles, elevator and thrust against speed, untrimmable speeds shaded."""

from __future__ import annotations

import math

import numpy as np

from ._style import figure_title, plain_ticks, short_label

__all__ = ["trim_sweep_figure"]


def trim_sweep_figure(sweep, data, model):
    """Angles, elevator and thrust of a trim sweep against speed; untrimmable speeds shaded.

    A point that breaks a limit contributes its nearest trim within the limits (at the
    limiting speed), so the curves run up to the boundary, which is marked.

    Parameters
    ----------
    sweep : TrimSweep
        Trim points of level flight or a climb (:func:`aerotraj.trim_sweep`).
    data : AircraftData
        The airplane (name, reference speed and density; ``data.V`` None, as for an
        aircraft imported from JSBSim, draws no reference-speed line).
    model : Model
        The trimmed model (for the units).

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    speed, force, length = model.var("u").unit, model.var("T").unit, model.var("x_f").unit
    ok = [pt for pt in sweep if pt.success]
    edges = {round(pt.achievable.V, 9): pt for pt in sweep
             if pt.status == "limited" and pt.achievable is not None}
    curve = sorted([(pt.condition.V, pt) for pt in ok] + [(pt.achievable.V, pt) for pt in edges.values()],
                   key=lambda item: item[0])
    V = np.array([v for v, _ in curve])

    def values(name, scale=1.0):
        return np.array([pt[name] * scale for _, pt in curve])

    deg = 180.0 / math.pi
    fig, axes = plt.subplots(3, 1, sharex=True, figsize=(7.0, 8.0), layout="constrained")
    axes[0].plot(V, values("alpha", deg), color="C0", label="α: angle of attack")
    axes[0].plot(V, values("theta", deg), color="C1", linestyle="--", label="θ: elevation")
    axes[0].set_ylabel("α, θ [deg]")
    axes[0].legend(loc="best", fontsize=8)
    axes[1].plot(V, values("de", deg), color="C2")
    axes[1].set_ylabel(short_label("de", "deg"))
    axes[1].set_title("elevator deflection", loc="left", fontsize=9, color="0.3")
    axes[2].plot(V, values("T"), color="C3")
    axes[2].set_ylabel(short_label("T", force))
    axes[2].set_title("thrust", loc="left", fontsize=9, color="0.3")
    axes[2].set_xlabel(short_label("V", speed))
    V_all = [pt.condition.V for pt in sweep]
    for a in axes:
        a.grid(True, alpha=0.3)
        a.set_xlim(min(V_all), max(V_all))
        if data.V is not None:                      # an imported JSBSim aircraft has no V_ref
            a.axvline(data.V, color="0.5", linewidth=0.8, linestyle=":")
        plain_ticks(a)
    if data.V is not None:
        axes[2].annotate(r"$V_{ref}$", (data.V, 0.0), xycoords=("data", "axes fraction"),
                         xytext=(3, 4), textcoords="offset points", color="0.4")
    for edge, pt in edges.items():
        below = pt.condition.V < edge       # asked slower than the edge: the least trim speed
        lo, hi = (min(V_all), edge) if below else (edge, max(V_all))
        for a in axes:
            a.axvspan(lo, hi, color="0.88", zorder=0)
            a.axvline(edge, color="k", linewidth=0.8)
        for a, name, scale in zip(axes, ("alpha", "de", "T"), (deg, deg, 1.0)):
            a.plot([edge], [pt[name] * scale], "kx")
        side = "minimum" if below else "maximum"
        arrow = "◀ " if below else ""
        axes[1].annotate(f"{arrow}shaded: no trim ({', '.join(pt.limiting)}){'' if below else ' ▶'}\n"
                         f"{side} trim speed {edge:.1f} {speed}", (edge, 0.92),
                         xycoords=("data", "axes fraction"), xytext=(6 if below else -6, 0),
                         textcoords="offset points", ha="left" if below else "right", va="top", fontsize=8)
    first = sweep[0].condition
    gamma = getattr(first, "gamma", 0.0)
    what = "level flight" if gamma == 0.0 else f"climb γ = {math.degrees(gamma):g}°"
    rho = "US 1976 density" if "rho" in sweep[0].outputs else f"ρ = {data.rho:g} {model.var('rho').unit}"
    figure_title(fig, f"{data.name}: trim in {what}\nh = {first.h:g} {length}, {rho}")
    return fig
