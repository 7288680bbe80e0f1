"""The eigenvalues of a linearization in the complex plane, each mode labelled."""

from __future__ import annotations

import math

import numpy as np

from ._style import figure_title, plain_ticks

__all__ = ["modes_figure"]


def modes_figure(modes, title: str = ""):
    """The eigenvalues in the complex plane, each mode labelled; a second panel zooms on the slow ones.

    Rays of constant damping ratio ζ are drawn faintly; the neutral modes sit at the
    origin and are listed there.

    Parameters
    ----------
    modes : sequence of Mode
        The modes (:meth:`aerotraj.linearize.LinearModel.modes`).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib.pyplot as plt

    dynamic = [m for m in modes if m.kind != "neutral"]
    neutral = [m for m in modes if m.kind == "neutral"]
    fastest = max((m.wn for m in dynamic), default=1.0)
    slow = [m for m in dynamic if m.wn < 0.15 * fastest]
    fast = [m for m in dynamic if m not in slow]
    fig, axes = plt.subplots(1, 2 if slow else 1, figsize=(12.5 if slow else 7.0, 5.6), layout="constrained",
                             squeeze=False)
    colors = {m.name: f"C{i % 10}" for i, m in enumerate(dynamic)}

    def extent(shown):
        reach = max([-m.eigenvalue.real for m in shown] + [1e-6])
        height = max(abs(m.eigenvalue.imag) for m in shown)
        return -1.2 * reach, 0.45 * reach, 1.35 * height if height > 0 else 0.5 * reach

    def panel(ax, labelled, marked, box):
        re_lo, re_hi, im_hi = box
        for k, zeta in enumerate((0.1, 0.2, 0.4, 0.7)):
            s = math.sqrt(1 - zeta**2)
            r = 3 * max(-re_lo, im_hi)
            for sign in (1, -1):
                ax.plot([0, -r * zeta], [0, sign * r * s], color="0.85", lw=0.8, zorder=0)
            # alternate labels above and below the axis, and at two radii: steep rays crowd
            r_label = (0.9 if k < 2 else 0.65) * min(-re_lo / zeta, im_hi / s)
            side = 1 if k % 2 == 0 else -1
            ax.text(-r_label * zeta, side * r_label * s, f"ζ = {zeta:g}", color="0.55", fontsize=8, ha="center",
                    va="center", bbox=dict(fc="white", ec="none", pad=0.5))
        ax.axhline(0, color="0.6", lw=0.8)
        ax.axvline(0, color="0.6", lw=0.8)
        width = re_hi - re_lo
        for m in marked:
            pts = np.array(m.eigenvalues)
            ax.plot(pts.real, pts.imag, "x", ms=9, mew=2, color=colors[m.name])
        for m in labelled:
            lam = m.eigenvalue
            crowded = any(0 < o.eigenvalue.real - lam.real < 0.3 * width
                          and abs(o.eigenvalue.imag - lam.imag) < 0.25 * im_hi for o in labelled if o is not m)
            text = f"{m.name}\nωn = {m.wn:.3g} rad/s, ζ = {m.zeta:.3g}"
            ax.annotate(text, (lam.real, lam.imag), xytext=(-8 if crowded else 8, 6), textcoords="offset points",
                        ha="right" if crowded else "left", color=colors[m.name], fontsize=9)
        if neutral:
            ax.plot([0], [0], "o", ms=7, mfc="none", color="k")
            names = ", ".join(m.name.replace("position ", "") for m in neutral)
            ax.annotate(f"neutral ({len(neutral)}):\n{names}", (0, 0), xytext=(6, -28), textcoords="offset points",
                        fontsize=8)
        ax.set_xlim(re_lo, re_hi)
        ax.set_ylim(-im_hi, im_hi)
        ax.set_xlabel("Re λ [1/s]")
        ax.set_ylabel("Im λ [rad/s]")
        ax.grid(True, alpha=0.25)
        plain_ticks(ax)

    panel(axes[0, 0], fast, dynamic, extent(dynamic))
    axes[0, 0].set_title("all modes" + (" (slow ones labelled in the zoom)" if slow else ""))
    if slow:
        panel(axes[0, 1], slow, slow, extent(slow))
        axes[0, 1].set_title("slow modes (zoom)")
    if title:
        figure_title(fig, title)
    return fig
