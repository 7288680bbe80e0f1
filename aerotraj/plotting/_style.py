"""The house style of aerotraj figures: book symbols in axis labels, plain ticks, titles that fit."""

from __future__ import annotations

import textwrap

import numpy as np

__all__ = ["SYMBOLS", "short_label", "plain_ticks", "figure_title"]

#: Book symbols of signal names, used in short axis labels.
SYMBOLS = {"alpha": "α", "beta": "β", "gamma": "γ", "theta": "θ", "phi": "φ", "psi": "ψ", "rho": "ρ",
           "de": "δe", "da": "δa", "dr": "δr", "theta0": "θ0", "psi_dot": "ψ̇"}


def short_label(name: str, unit: str = "") -> str:
    """The short axis label of signal ``name`` in ``unit``: its book symbol and the unit.

    Parameters
    ----------
    name : str
        Signal name (``"theta"``, ``"x_f"``, ...); Greek names become their letters.
    unit : str
        Display unit; empty for none.

    Returns
    -------
    str
        E.g. ``"θ [deg]"`` or ``"x_f [yd]"``.
    """
    text = SYMBOLS.get(name, name)
    return f"{text} [{unit}]" if unit else text


def plain_ticks(ax) -> None:
    """Plain tick labels on both axes of ``ax``: no offset, and a readable span for constant data.

    A signal that is constant up to rounding (a span below 1e-9 of its size) would
    otherwise get limits a few ulps wide and ticks like ``+5.0000000001``; its limits
    are widened to ±5 % of its value (±1 around zero).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes whose lines are already drawn.
    """
    from matplotlib.ticker import ScalarFormatter

    for axis in (ax.xaxis, ax.yaxis):
        formatter = ScalarFormatter(useOffset=False)
        formatter.set_powerlimits((-4, 5))
        axis.set_major_formatter(formatter)
    values = [np.asarray(line.get_ydata(), dtype=float) for line in ax.get_lines()]
    values = [v[np.isfinite(v)] for v in values if v.size]
    values = [v for v in values if v.size]
    if not values:
        return
    low, high = min(float(v.min()) for v in values), max(float(v.max()) for v in values)
    center = 0.5 * (low + high)
    if high - low <= 1e-9 * max(1.0, abs(center)):
        pad = 0.05 * abs(center) if abs(center) > 1e-6 else 1.0
        ax.set_ylim(center - pad, center + pad)


def figure_title(figure, text: str, *, fontsize: float = 11.0) -> None:
    """Set ``text`` as the title of ``figure``, wrapped so that every line fits its width.

    A title longer than the figure is wide was cut off at both edges; each line is
    wrapped at the number of characters of this font size that fit the figure's width
    (about 0.55 em a character, an upper bound for the default sans-serif font).

    Parameters
    ----------
    figure : Figure
        The figure.
    text : str
        The title; its own line breaks are kept.
    fontsize : float
        Font size [pt].
    """
    width_pt = figure.get_figwidth() * 72.0
    columns = max(20, int(0.92 * width_pt / (0.55 * fontsize)))
    lines = [textwrap.fill(line, columns) or line for line in str(text).splitlines()]
    figure.suptitle("\n".join(lines), fontsize=fontsize)
