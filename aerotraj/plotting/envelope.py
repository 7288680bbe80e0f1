"""Figures of a flight envelope: the grid and its boundary; the modes across it.

:func:`envelope_figure` draws altitude against airspeed: each grid point marked by its
status (trimmed, stall, thrust, above the ceiling), the least and greatest trim speeds
at each altitude joined as the boundary, and the ceiling. :func:`envelope_modes_figure`
draws the natural frequency ω_n and damping ratio ζ of the short-period, phugoid and Dutch-roll
modes against airspeed, one curve per altitude.
"""

from __future__ import annotations

import math

import numpy as np

from ..envelope.table import MODES
from ._style import figure_title

__all__ = ["envelope_figure", "envelope_modes_figure"]

_MARKERS = {"trimmed": ("o", "C0"), "stall": ("v", "C3"), "thrust": ("^", "C1"), "ceiling": ("x", "0.5")}


def _units(env) -> tuple[str, str]:
    return ("m/s", "m") if env.units == "si" else ("ft/s", "ft")


def envelope_figure(env):
    """Altitude against airspeed: grid points by status, the boundary and the ceiling.

    Parameters
    ----------
    env : Envelope
        From :func:`~aerotraj.envelope.flight_envelope`.

    Returns
    -------
    Figure
        One panel, airspeed across, altitude up, the legend outside on the right.
    """
    import matplotlib.pyplot as plt

    speed, length = _units(env)
    fig, ax = plt.subplots(figsize=(7.5, 5.5), constrained_layout=True)
    H, V = np.meshgrid(env.altitudes, env.speeds, indexing="ij")
    for status in sorted(set(env.status.ravel())):
        marker, color = _MARKERS.get(status, ("s", "C4"))
        mask = env.status == status
        label = {"ceiling": "above the ceiling", "stall": "below stall speed",
                 "thrust": "beyond the thrust"}.get(status, status)
        ax.scatter(V[mask], H[mask], marker=marker, color=color, s=28, label=label, zorder=3)
    b = env.boundary
    ok = np.isfinite(b.V_min) & np.isfinite(b.V_max)
    hs = list(b.altitudes[ok])
    left, right = list(b.V_min[ok]), list(b.V_max[ok])
    if math.isfinite(b.ceiling):
        hs.append(b.ceiling)
        left.append(b.V_ceiling)
        right.append(b.V_ceiling)
        ax.axhline(b.ceiling, color="0.4", ls=":", lw=1, label=f"ceiling {b.ceiling:,.0f} {length}")
    if hs:
        ax.plot(left + right[::-1], hs + hs[::-1], color="k", lw=1.5, label="boundary", zorder=2)
    ax.set_xlabel(f"airspeed V [{speed}]")
    ax.set_ylabel(f"altitude h [{length}]")
    ax.ticklabel_format(useOffset=False, style="plain")
    figure_title(fig, f"{env.aircraft}: steady level flight envelope")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=9)
    return fig


def envelope_modes_figure(env):
    """ω_n and ζ of the short-period, phugoid and Dutch-roll modes against airspeed.

    Parameters
    ----------
    env : Envelope
        From :func:`~aerotraj.envelope.flight_envelope`; altitudes where nothing trims
        are left out.

    Returns
    -------
    Figure
        ω_n in the top row and ζ in the bottom row, one column a mode.
    """
    import matplotlib.pyplot as plt

    speed, length = _units(env)
    fig, axes = plt.subplots(2, len(MODES), figsize=(12, 6.5), sharex=True, constrained_layout=True, squeeze=False)
    for i, h in enumerate(env.altitudes):
        if not np.any(np.isfinite(env.wn[i])):
            continue
        for k in range(len(MODES)):
            axes[0, k].plot(env.speeds, env.wn[i, :, k], marker=".", label=f"h = {h:,.0f} {length}")
            axes[1, k].plot(env.speeds, env.zeta[i, :, k], marker=".")
    for k, mode in enumerate(MODES):
        axes[0, k].set_title(mode)
        axes[0, k].set_ylabel("ω_n [rad/s]")
        axes[1, k].set_ylabel("ζ")
        axes[1, k].set_xlabel(f"airspeed V [{speed}]")
    axes[0, 0].legend(fontsize=8)
    figure_title(fig, f"{env.aircraft}: modes across the envelope (steady level flight)")
    return fig
