"""The figure of a dispersion: impact scatter with ellipse and target, height histogram, trajectory fan."""

from __future__ import annotations

import math

import numpy as np

from ..plotting import save_figure
from ..units import convert

__all__ = ["plot_dispersion"]


def plot_dispersion(result, path=None, *, trajectories=(), target_radius: float | None = None,
                    probability: float = 0.95, title: str | None = None, max_points: int = 20_000):
    """The three-panel figure of a dispersion study, written to ``path`` (atomically) or returned.

    The impacts in the target plane [in] (at most ``max_points`` of them), the
    ``probability`` ellipse of their covariance and the target circle; the histogram of
    the impact height; the fan of ``trajectories`` (height against downrange, [in] and
    [yd]) and, for 3-D flights, their top view (crossrange against downrange).

    Parameters
    ----------
    result : DispersionResult
        The study's result.
    path : str or Path, optional
        The image file (its suffix picks the format); None: return the figure instead.
    trajectories : sequence of Trajectory
        Range-domain flights of some samples (:meth:`Dispersion.trajectories`).
    target_radius : float, optional
        Radius of the target circle [ft].
    probability : float
        Probability of the ellipse.
    title : str, optional
        Figure title.
    max_points : int
        Most impacts drawn in the scatter (the first ones).

    Returns
    -------
    matplotlib.figure.Figure or None
        The figure when no ``path`` is given.
    """
    import matplotlib.pyplot as plt

    inch = convert(1.0, "ft", "in")
    y = result.impacts["crossrange"][:max_points] * inch
    h = result.impacts["height"][:max_points] * inch
    top = any("y_f" in traj for traj in trajectories)          # a 3-D flight: its top view too
    fig, axes = plt.subplots(1, 4 if top else 3, figsize=(20 if top else 15, 4.6), layout="constrained")
    ax = axes[0]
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
    ax.set_xlabel("crossrange [in]")
    ax.set_ylabel("height at the target plane [in]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend(loc="best", fontsize=8)
    ax = axes[1]
    ax.hist(result.impacts["height"] * inch, bins=60, color="tab:blue", alpha=0.8)
    ax.axvline(result.launch.height * inch, color="k", lw=1, label="target height")
    ax.set_xlabel("impact height [in]")
    ax.set_ylabel("samples")
    ax.legend(loc="best", fontsize=8)
    ax = axes[2]
    for traj in trajectories:
        ax.plot(convert(traj.grid, "ft", "yd"), traj["h"] * inch, lw=0.7, color="tab:blue", alpha=0.6)
    ax.plot([convert(result.launch.range, "ft", "yd")], [result.launch.height * inch], "k+", ms=12, label="target")
    ax.set_xlabel("downrange [yd]")
    ax.set_ylabel("height [in]")
    ax.legend(loc="best", fontsize=8)
    if top:
        ax = axes[3]
        for traj in trajectories:
            ax.plot(convert(traj.grid, "ft", "yd"), traj["y_f"] * inch, lw=0.7, color="tab:blue", alpha=0.6)
        ax.plot([convert(result.launch.range, "ft", "yd")], [0.0], "k+", ms=12, label="target")
        ax.set_xlabel("downrange [yd]")
        ax.set_ylabel("crossrange [in]")
        ax.set_title("top view", fontsize=9)
        ax.legend(loc="best", fontsize=8)
    if title:
        fig.suptitle(title)
    if path is None:
        return fig
    save_figure(fig, path, dpi=110)
    return None
