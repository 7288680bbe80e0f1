"""The four panels of Example 7.3.4: a flight's height, airspeed, θ and α against downrange."""

from __future__ import annotations

import numpy as np

from ..units import convert
from ._style import figure_title
from .signals import plot_signals

__all__ = ["flight_panels", "FLIGHT_PANELS"]

#: The four panels of Example 7.3.4: signal -> description.
FLIGHT_PANELS = {"h": "height above the launch point", "V": "airspeed", "theta": "elevation angle",
                 "alpha": "angle of attack"}
_END_FORMAT = {"in": ".1f", "ft": ".2f", "ft/s": ".1f", "deg": ".3f"}


def _plain_number(value: float, fmt: str) -> str:
    text = f"{value:{fmt}}"
    return text.lstrip("-") if float(text) == 0.0 else text          # no "-0.0" for a tiny negative


def flight_panels(traj, title: str, *, target=None, landing=None):
    """The four panels of Example 7.3.4 (height, airspeed, θ, α) against downrange in yards.

    The end of the flight is marked on every panel with its value in the legend
    (placed where it covers least of the curve); height is in inches while the flight
    stays within 20 ft, in feet beyond.

    Parameters
    ----------
    traj : Trajectory
        A flight with signals ``h``, ``V``, ``theta``, ``alpha`` and ``x_f`` (as the
        independent variable or a signal), in ft, ft/s and rad.
    title : str
        Figure title.
    target : (float, float), optional
        Downrange distance and height of a target [ft], marked ``x`` on the height panel.
    landing : (float, float), optional
        Downrange distance and height of the landing point [ft] (maximum range), marked
        on the height panel.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    height_unit = "in" if float(np.max(np.abs(traj["h"]))) <= 20.0 else "ft"
    units = {"x_f": "yd", "h": height_unit, "V": "ft/s", "theta": "deg", "alpha": "deg"}
    fig, axes = plt.subplots(2, 2, figsize=(10.0, 7.0), layout="constrained", sharex=True)
    panels = list(FLIGHT_PANELS)
    plot_signals(traj, panels, against="x_f", units=units, axes=axes.ravel(), color="C0", linewidth=1.8)
    x_end = convert(traj.final["x_f"], "ft", "yd")
    for ax, name in zip(axes.ravel(), panels):
        ax.set_title(FLIGHT_PANELS[name], loc="left", fontsize=9, color="0.3")
        ax.set_xlim(0.0, x_end * 1.02)
        if name in ("h", "alpha"):
            ax.axhline(0.0, color="0.45", linewidth=0.8, zorder=1)
        if name == "h" and (target is not None or landing is not None):
            continue                                  # the end is the marked target or landing point
        y_end = convert(traj.final[name], traj.units[name], units[name])
        ax.plot([x_end], [y_end], "o", color="C3", markersize=5, zorder=3,
                label=f"end: {_plain_number(y_end, _END_FORMAT[units[name]])} {units[name]}")
    ax = axes.ravel()[panels.index("h")]
    for point, marker, text in ((target, "x", "target"), (landing, "v", "landing point")):
        if point is not None:
            x, y = convert(point[0], "ft", "yd"), convert(point[1], "ft", height_unit)
            ax.plot([x], [y], marker, color="k", markersize=9, markeredgewidth=1.8, zorder=4, clip_on=False,
                    label=f"{text} ({x:.1f} yd, {_plain_number(y, '.1f')} {height_unit})")
    for a in axes.ravel():
        a.legend(loc="best", fontsize=8)
    for a in axes[0]:
        a.set_xlabel("")
    figure_title(fig, title, fontsize=12)
    return fig
