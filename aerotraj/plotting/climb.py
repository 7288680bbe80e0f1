"""The classic figures of a climb: altitude against Mach over energy heights, α and γ against time."""

from __future__ import annotations

import numpy as np

from ._style import figure_title, plain_ticks, short_label

__all__ = ["climb_figure"]


def climb_figure(paths, title: str, *, signals=("alpha", "gamma"), g0: float = 9.80665):
    """The classic figures of a climb: altitude against Mach over energy heights, α and γ against time.

    Left, altitude against Mach number with lines of constant specific energy
    ``h_e = h + V²/(2 g0)`` (an energy climb crosses them; a dive at constant energy
    runs along one); right, ``signals`` against time (angles in degrees).

    Parameters
    ----------
    paths : mapping of str to Trajectory
        Climbs by label, each with signals ``h`` [m], ``mach`` and ``signals`` against
        time [s].
    title : str
        Figure title.
    signals : sequence of str
        The panels on the right, top to bottom (default the angle of attack and the
        flight-path angle; ``"throttle"`` for a climb at part throttle).
    g0 : float
        Gravity of the energy height [m/s²].

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    from ..atmosphere import standard_atmosphere

    fig = plt.figure(figsize=(11.0, 6.0), layout="constrained")
    grid = fig.add_gridspec(len(signals), 2, width_ratios=(1.3, 1.0))
    ax_h = fig.add_subplot(grid[:, 0])
    right = [fig.add_subplot(grid[k, 1]) for k in range(len(signals))]
    mach_top = max(float(np.max(p["mach"])) for p in paths.values()) * 1.1
    h_top = max(float(np.max(p["h"])) for p in paths.values()) * 1.1
    M, H = np.meshgrid(np.linspace(0.0, mach_top, 80), np.linspace(0.0, h_top, 80))
    energy = (H + (M * standard_atmosphere(H).a) ** 2 / (2.0 * g0)) / 1000.0
    lines = ax_h.contour(M, H / 1000.0, energy, levels=8, colors="0.75", linewidths=0.7)
    ax_h.clabel(lines, fmt="%.0f km", fontsize=7)
    for i, (label, p) in enumerate(paths.items()):
        ax_h.plot(p["mach"], p["h"] / 1000.0, color=f"C{i}", linewidth=1.8, label=label)
        for ax, name in zip(right, signals):
            angle = p.units[name] == "rad"
            ax.plot(p.grid, np.degrees(p[name]) if angle else p[name], color=f"C{i}", linewidth=1.5, label=label)
            ax.set_ylabel(short_label(name, "deg" if angle else p.units[name]))
    ax_h.set_xlabel("Mach number")
    ax_h.set_ylabel("h [km]")
    ax_h.set_title("altitude against Mach; grey: energy height h + V²/2g [km] (US 1976 speed of sound)",
                   loc="left", fontsize=9, color="0.3")
    right[-1].set_xlabel("t [s]")
    for ax in (ax_h, *right):
        ax.grid(True)
        plain_ticks(ax)
        ax.legend(loc="best", fontsize=8)
    figure_title(fig, title, fontsize=12)
    return fig
