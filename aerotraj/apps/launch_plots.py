"""Figures of the 3-D launch apps: the flight in top and side view, and a sight tape.

Used by ``aerotraj bow-elevation`` (top and side view with the aim line, the wind arrow
and the target) and ``aerotraj sight-tape`` (elevation and azimuth of the marks against
distance, with the gaps). Files are written atomically (:func:`aerotraj.plotting.save_figure`).
"""

from __future__ import annotations

import math

import numpy as np

from ..plotting import save_figure
from ..units import convert

__all__ = ["plot_views", "plot_tape"]


def plot_views(track: dict, path, title: str, *, elevation: float, azimuth: float, target: tuple,
               wind: tuple[float, float, float], line_of_sight: float | None = None) -> None:
    """Top view (crossrange against downrange) and side view (height against downrange) of a flight.

    Parameters
    ----------
    track : dict
        ``x_f, y_f, h`` arrays [ft] in the frame of the shot (:meth:`AimResult.track`).
    path : str or path-like
        PNG file to write.
    title : str
        Figure title.
    elevation, azimuth : float
        Launch angles [rad]: the aim line leaves the origin along them.
    target : (float, float, float)
        Downrange, crossrange and height of the target [ft].
    wind : (float, float, float)
        Earth-axis wind ``V_wx, V_wy, V_wz`` [ft/s] at the launch point, drawn as an arrow.
    line_of_sight : float, optional
        Inclination of the line of sight [rad], drawn in the side view.
    """
    import matplotlib.pyplot as plt

    x = convert(np.asarray(track["x_f"]), "ft", "yd")
    y = convert(np.asarray(track["y_f"]), "ft", "in")
    h = convert(np.asarray(track["h"]), "ft", "in")
    R, Y, H = convert(target[0], "ft", "yd"), convert(target[1], "ft", "in"), convert(target[2], "ft", "in")
    fig, (top, side) = plt.subplots(2, 1, figsize=(10.0, 7.5), layout="constrained", sharex=True)
    reach = np.array([0.0, x[-1]])
    for ax, lateral, aim, goal, label in (
            (top, y, convert(reach * 3 * math.tan(azimuth), "ft", "in"), Y, "crossrange (right) [in]"),
            (side, h, convert(reach * 3 * math.tan(elevation) / math.cos(azimuth), "ft", "in"), H,
             "height above launch [in]")):
        ax.plot(x, lateral, color="C0", linewidth=1.8, label="flight")
        ax.plot(reach, aim, "--", color="C1", linewidth=1.2, label="aim line")
        ax.plot([R], [goal], "x", color="k", markersize=9, markeredgewidth=1.8, label="target", zorder=4)
        ax.axhline(0.0, color="0.6", linewidth=0.8, zorder=1)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    if line_of_sight is not None:
        side.plot(reach, convert(reach * 3 * math.tan(line_of_sight), "ft", "in"), ":", color="C2",
                  label="line of sight")
    for ax, values, goal in ((side, h, H), (top, y, Y)):        # room around the flight and the target
        lo, hi = min(values.min(), goal, 0.0), max(values.max(), goal, 0.0)
        pad = 0.1 * (hi - lo) + 2.0
        ax.set_ylim(lo - pad, hi + pad)
    speed = math.hypot(wind[0], wind[1])
    if speed > 0:                       # the horizontal wind's direction, in the top view's axes fraction
        ux, uy = wind[0] / speed, wind[1] / speed
        top.annotate("", xy=(0.1 + 0.08 * ux, 0.8 + 0.08 * uy), xytext=(0.1, 0.8), xycoords="axes fraction",
                     arrowprops={"arrowstyle": "->", "color": "C3", "linewidth": 2})
        top.text(0.1, 0.92, f"wind {speed:.3g} ft/s", transform=top.transAxes, color="C3", ha="center",
                 fontsize=9)
    if wind[2] != 0.0:
        side.text(0.02, 0.95, f"vertical wind {-wind[2]:+.3g} ft/s (up)", transform=side.transAxes,
                  color="C3", va="top", fontsize=9)
    top.set_title("top view")
    side.set_title("side view")
    side.set_xlabel("downrange [yd]")
    top.legend(loc="lower right", fontsize=8)
    side.legend(loc="upper right", fontsize=8)
    fig.suptitle(title, fontsize=12)
    save_figure(fig, path, dpi=110)


def plot_tape(records: list[dict], path, title: str) -> None:
    """A sight tape: elevation marks with their gaps, and azimuths, against distance.

    Parameters
    ----------
    records : list of dict
        :meth:`SightTape.records` (``distance_yd``, ``elevation_deg``, ``azimuth_deg``,
        ``gap_deg``; ``None`` for a mark without an answer).
    path : str or path-like
        PNG file to write.
    title : str
        Figure title.
    """
    import matplotlib.pyplot as plt

    ok = [r for r in records if r["elevation_deg"] is not None]
    d = [r["distance_yd"] for r in ok]
    fig, (tape, az) = plt.subplots(1, 2, figsize=(10.0, 6.0), layout="constrained")
    for r in ok:
        tape.plot([0, 1], [r["elevation_deg"]] * 2, color="k", linewidth=1.5)
        tape.text(1.05, r["elevation_deg"], f"{r['distance_yd']:g} yd", va="center", fontsize=9)
        if r["gap_deg"] is not None:
            tape.text(-0.05, r["elevation_deg"] - 0.5 * r["gap_deg"], f"{r['gap_deg']:.3f}°", va="center",
                      ha="right", fontsize=8, color="C0")
    tape.set_xlim(-0.8, 1.8)
    tape.set_xticks([])
    tape.set_ylabel("launch elevation [deg] (gaps in blue)")
    tape.set_title("sight marks")
    az.plot(d, [r["azimuth_deg"] for r in ok], "o-", color="C1")
    az.axhline(0.0, color="0.6", linewidth=0.8)
    az.set_xlabel("distance [yd]")
    az.set_ylabel("launch azimuth [deg] (right positive)")
    az.set_title("azimuth (wind lead)")
    az.grid(True, alpha=0.3)
    fig.suptitle(title, fontsize=12)
    save_figure(fig, path, dpi=110)
