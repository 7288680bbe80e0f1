"""Figures of a 3-D launch: the flight from above and from the side, and a sight tape.

The top view is the flight seen from above with downrange to the right, so the right of
the shot (``y_f`` positive) lies *below* the downrange axis, as on a map; the tape is drawn
as the marks sit on a bow sight: the near marks at the top, each farther mark lower
(to hit farther the bow is raised, which lowers the sight pin that covers the target).
"""

from __future__ import annotations

import math

import numpy as np

from ..units import convert
from ._style import figure_title

__all__ = ["views_figure", "sight_tape_figure"]


def views_figure(track: dict, title: str, *, elevation: float, azimuth: float, target: tuple,
                 wind: tuple[float, float, float], line_of_sight: float | None = None):
    """Top view (from above: the right of the shot downward) and side view of a flight.

    Parameters
    ----------
    track : dict
        ``x_f, y_f, h`` arrays [ft] in the frame of the shot (:meth:`AimResult.track`):
        downrange, crossrange to the right, height.
    title : str
        Figure title.
    elevation, azimuth : float
        Launch angles [rad] (azimuth to the right positive): the aim line leaves the
        origin along them.
    target : (float, float, float)
        Downrange, crossrange (right) and height of the target [ft].
    wind : (float, float, float)
        Earth-axis wind ``V_wx, V_wy, V_wz`` [ft/s] at the launch point (the direction it
        blows toward; ``V_wz`` down), drawn as an arrow in the top view.
    line_of_sight : float, optional
        Inclination of the line of sight [rad], drawn in the side view.

    Returns
    -------
    Figure
        Two panels, the top view first.
    """
    import matplotlib.pyplot as plt

    x = convert(np.asarray(track["x_f"]), "ft", "yd")
    y = convert(np.asarray(track["y_f"]), "ft", "in")
    h = convert(np.asarray(track["h"]), "ft", "in")
    R, Y, H = convert(target[0], "ft", "yd"), convert(target[1], "ft", "in"), convert(target[2], "ft", "in")
    fig, (top, side) = plt.subplots(2, 1, figsize=(10.0, 7.5), layout="constrained", sharex=True)
    reach = np.array([0.0, x[-1]])
    for ax, lateral, aim, goal, label in (
            (top, y, convert(reach * 3 * math.tan(azimuth), "ft", "in"), Y, "crossrange (right, downward) [in]"),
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
    top.invert_yaxis()                  # seen from above with downrange to the right: the right is down
    speed = math.hypot(wind[0], wind[1])
    if speed > 0:                       # the horizontal wind's direction in axes fraction (y up, so -V_wy)
        ux, uy = wind[0] / speed, -wind[1] / speed
        top.annotate("", xy=(0.1 + 0.08 * ux, 0.8 + 0.08 * uy), xytext=(0.1, 0.8), xycoords="axes fraction",
                     arrowprops={"arrowstyle": "->", "color": "C3", "linewidth": 2})
        top.text(0.1, 0.92, f"wind {speed:.3g} ft/s", transform=top.transAxes, color="C3", ha="center",
                 fontsize=9)
    if wind[2] != 0.0:
        side.text(0.02, 0.95, f"vertical wind {-wind[2]:+.3g} ft/s (up)", transform=side.transAxes,
                  color="C3", va="top", fontsize=9)
    top.set_title("top view, from above", loc="left", fontsize=10)
    side.set_title("side view", loc="left", fontsize=10)
    side.set_xlabel("downrange [yd]")
    top.legend(loc="lower right", fontsize=8)
    side.legend(loc="upper right", fontsize=8)
    figure_title(fig, title, fontsize=12)
    return fig


def sight_tape_figure(records: list[dict], title: str):
    """A sight tape as it sits on the bow (near marks at the top), and the azimuths against distance.

    The tape's axis is the launch elevation growing downward: a farther mark needs a
    higher elevation, and on a bow sight it sits lower, because raising the bow until a
    lower pin covers the target is what raises the arrow's launch angle.

    Parameters
    ----------
    records : list of dict
        :meth:`SightTape.records` (``distance_yd``, ``elevation_deg``, ``azimuth_deg``,
        ``gap_deg``; ``None`` for a mark without an answer).
    title : str
        Figure title.

    Returns
    -------
    Figure
        The tape (left) and the azimuths (right).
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
    if ok:
        low, high = min(r["elevation_deg"] for r in ok), max(r["elevation_deg"] for r in ok)
        pad = 0.06 * (high - low) + 0.05
        tape.set_ylim(high + pad, low - pad)         # elevation grows downward: near marks on top
    tape.set_ylabel("launch elevation [deg], growing downward (gaps in blue)")
    tape.set_title("sight marks as on the bow (near on top)", fontsize=10)
    az.plot(d, [r["azimuth_deg"] for r in ok], "o-", color="C1")
    az.axhline(0.0, color="0.6", linewidth=0.8)
    az.set_xlabel("distance [yd]")
    az.set_ylabel("launch azimuth [deg] (right positive)")
    az.set_title("azimuth (wind lead)", fontsize=10)
    az.grid(True, alpha=0.3)
    figure_title(fig, title, fontsize=12)
    return fig
