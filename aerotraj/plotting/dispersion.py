"""The figure of a dispersion: impacts in the target plane, their heights, the trajectory fan."""

from __future__ import annotations

import math

import numpy as np

from ..units import convert
from ._style import figure_title

__all__ = ["dispersion_figure"]


def _impacts_panel(ax, result, inch, target_radius, probability, max_points):
    """Impacts in the target plane [in] with the ``probability`` ellipse and the target circle."""
    y = result.impacts["crossrange"][:max_points] * inch
    h = result.impacts["height"][:max_points] * inch
    ax.scatter(y, h, s=2, alpha=0.3, color="tab:blue", label=f"impacts ({y.size} shown)")
    ell = result.ellipse(probability)
    t = np.linspace(0.0, 2.0 * math.pi, 181)
    a, b = ell["semi_axes"]
    c, s = math.cos(ell["angle"]), math.sin(ell["angle"])
    ex, ez = a * np.cos(t), b * np.sin(t)
    ax.plot((ell["center"][0] + c * ex - s * ez) * inch, (ell["center"][1] + s * ex + c * ez) * inch,
            color="tab:red", label=f"{probability:.0%} ellipse")
    if target_radius is not None:
        ax.plot(target_radius * inch * np.cos(t), (result.launch.height + target_radius * np.sin(t)) * inch,
                color="k", label=f"target (r = {target_radius * inch:g} in)")
    ax.set_xlabel("crossrange (right) [in]")
    ax.set_ylabel("height at the target plane [in]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_title("impacts, seen from the archer", loc="left", fontsize=9, color="0.3")
    ax.legend(loc="best", fontsize=8)


def _heights_panel(ax, result, inch, target_radius, probability):
    """Histogram of the impact heights [in], the target's height band and the central ``probability``."""
    heights = result.impacts["height"] * inch
    ax.hist(heights, bins=60, color="tab:blue", alpha=0.8)
    centre = result.launch.height * inch
    if target_radius is not None:
        r = target_radius * inch
        ax.axvspan(centre - r, centre + r, color="0.85", zorder=0, label=f"target (± {r:g} in)")
    low, high = np.quantile(heights, [0.5 - probability / 2, 0.5 + probability / 2])
    for x in (low, high):
        ax.axvline(x, color="tab:red", lw=1, ls="--", label=f"central {probability:.0%}" if x == low else None)
    ax.axvline(centre, color="k", lw=1, label="target height")
    ax.set_xlabel("impact height [in]")
    ax.set_ylabel("samples")
    ax.set_title("heights at the target plane", loc="left", fontsize=9, color="0.3")
    ax.legend(loc="best", fontsize=8)


def _fan_panel(ax, result, trajectories, inch, signal, label, goal):
    """Flights of ``trajectories`` (``signal`` [in] against downrange [yd]) and the target."""
    for traj in trajectories:
        ax.plot(convert(traj.grid, "ft", "yd"), traj[signal] * inch, lw=0.7, color="tab:blue", alpha=0.6)
    ax.plot([convert(result.launch.range, "ft", "yd")], [goal * inch], "k+", ms=12, label="target")
    ax.set_xlabel("downrange [yd]")
    ax.set_ylabel(label)
    ax.legend(loc="best", fontsize=8)


def dispersion_figure(result, *, trajectories=(), target_radius: float | None = None,
                      probability: float = 0.95, title: str | None = None, max_points: int = 20_000):
    """The figure of a dispersion study, two panels a row so that each stays readable.

    For impacts that scatter in crossrange: the impacts in the target plane [in] as the
    archer sees them (at most ``max_points``), the ``probability`` ellipse of their
    covariance and the target circle; the histogram of the impact height; the fan of
    ``trajectories`` (height against downrange, [in] and [yd]) and, for 3-D flights,
    their top view (crossrange against downrange, drawn as seen from above: the right
    of the shot downward). For a study in the vertical plane (every crossrange zero) the
    target-plane scatter would be a line, so the heights' histogram carries the target's
    band and the central ``probability`` of the impacts instead.

    Parameters
    ----------
    result : DispersionResult
        The study's result.
    trajectories : sequence of Trajectory
        Range-domain flights of some samples (:meth:`Dispersion.trajectories`).
    target_radius : float, optional
        Radius of the target circle [ft].
    probability : float
        Probability of the ellipse and of the central interval of the heights.
    title : str, optional
        Figure title.
    max_points : int
        Most impacts drawn in the scatter (the first ones).

    Returns
    -------
    Figure
    """
    import matplotlib.pyplot as plt

    inch = convert(1.0, "ft", "in")
    spread = bool(np.any(result.impacts["crossrange"] != 0.0))
    top = any("y_f" in traj for traj in trajectories)             # a 3-D flight: its top view too
    panels = (["impacts"] if spread else []) + ["heights"] + (["fan"] if trajectories else []) + \
        (["top"] if top else [])
    rows = math.ceil(len(panels) / 2)
    fig, grid = plt.subplots(rows, 2 if len(panels) > 1 else 1, figsize=(11.0 if len(panels) > 1 else 6.0,
                                                                          0.6 + 4.2 * rows),
                             layout="constrained", squeeze=False)
    axes = list(grid.ravel())
    for ax in axes[len(panels):]:
        ax.remove()
    for ax, panel in zip(axes, panels):
        if panel == "impacts":
            _impacts_panel(ax, result, inch, target_radius, probability, max_points)
        elif panel == "heights":
            _heights_panel(ax, result, inch, target_radius, probability)
        elif panel == "fan":
            _fan_panel(ax, result, trajectories, inch, "h", "height [in]", result.launch.height)
            ax.set_title("side view", loc="left", fontsize=9, color="0.3")
        else:
            _fan_panel(ax, result, trajectories, inch, "y_f", "crossrange (right, downward) [in]", 0.0)
            ax.invert_yaxis()
            ax.set_title("top view, from above (right of the shot downward)", loc="left", fontsize=9,
                         color="0.3")
    if title:
        figure_title(fig, title)
    return fig
