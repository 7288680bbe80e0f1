"""Figures of aerotraj results: one module for the library and the console.

:func:`plot_signals` draws named signals of a :class:`~aerotraj.trajectory.Trajectory`
in stacked panels sharing the x axis (it is :meth:`Trajectory.plot
<aerotraj.trajectory.Trajectory.plot>`): each axis carries a short label with its unit
(``θ [deg]``), the signal's full description stands above its panel, the figure title
names the model and the run, tick labels never use offset notation (a constant signal
reads ``5``, not ``1e-9 + 5``), and constrained layout keeps every label inside the
figure. :func:`flight_panels`, :func:`trim_sweep_figure` and :func:`modes_figure` are
the figures of the launch problems, trim sweeps and modal analysis, used alike by the
console commands and the worked examples in ``problems/``; :func:`save_figure` writes a
figure atomically (:func:`aerotraj.files.atomic_path`).

matplotlib is imported on first use, so importing aerotraj stays light.
"""

from __future__ import annotations

import math

import numpy as np

from .files import atomic_path
from .units import convert

__all__ = ["plot_signals", "short_label", "plain_ticks", "save_figure", "show_or_save", "flight_panels",
           "trim_sweep_figure", "modes_figure", "SYMBOLS"]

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


def _run_title(traj) -> str:
    """``model: solver, scheme or stop`` from what the trajectory's producer recorded."""
    meta = traj.meta
    solver = str(meta.get("solver", "") or "")
    solver = solver.upper() if solver == "cvodes" else solver
    run = [f"{solver} ({meta['method']})" if solver and meta.get("method") else solver] if solver else []
    run += [str(meta["scheme"])] if meta.get("scheme") else []
    stop = meta.get("stop")
    if isinstance(stop, dict) and stop.get("name"):
        run.append(f"stopped at {stop['name']}")
    head = str(meta.get("model", "")) or f"trajectory in {traj.independent}"
    return f"{head}: {', '.join(run)}" if run else head


def plot_signals(traj, signals, against=None, units=None, labels=None, axes=None, title=None, **line_kw):
    """Plot signals of ``traj`` against its independent variable (or any other signal).

    Parameters
    ----------
    traj : Trajectory
        The signals.
    signals : str or sequence of str
        Signal(s) to plot, one panel each (stacked, sharing the x axis).
    against : str, optional
        Signal for the x axis; default the independent variable.
    units : mapping of str to str, optional
        Display unit by signal name, converted with :func:`aerotraj.units.convert`, e.g.
        ``{"x_f": "yd", "z_f": "in", "theta": "deg"}``. Applies to ``against`` too;
        names not plotted are ignored, so one mapping can serve several plots.
    labels : mapping of str to str, optional
        Axis label text by signal name (default the short symbol, :func:`short_label`);
        the display unit is appended in brackets.
    axes : matplotlib Axes or sequence of Axes, optional
        Axes to draw into, one per signal (e.g. to overlay two trajectories);
        default a new figure.
    title : str, optional
        Figure title (default: the model and the run, from ``traj.meta``; with
        ``axes`` given, no default and the title goes on the top panel).
    **line_kw
        Passed to ``Axes.plot`` (``color``, ``linestyle``, ...). When ``label`` is
        given, a legend is drawn on every panel.

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding the panels (never shown; call ``savefig`` or ``pyplot.show``).

    Raises
    ------
    KeyError
        If a signal, ``against``, or a key of ``units`` or ``labels`` is not in the trajectory.
    UnitError
        If a display unit is unknown or of another dimension than the stored unit.
    ValueError
        If ``signals`` is empty or ``axes`` does not hold one Axes per signal.
    """
    names = [signals] if isinstance(signals, str) else list(signals)
    if not names:
        raise ValueError("signals must name at least one signal to plot")
    against = traj.independent if against is None else against
    units = dict(units or {})
    labels = dict(labels or {})
    for name in names:
        traj._check_name(name, "signals")
    traj._check_name(against, "against")
    for argument, given in (("units", units), ("labels", labels)):
        for name in given:
            traj._check_name(name, argument)

    if axes is None:
        import matplotlib.pyplot as plt

        figure, array = plt.subplots(len(names), 1, sharex=True, squeeze=False,
                                     figsize=(6.4, 1.4 + 1.9 * len(names)), layout="constrained")
        panels = list(array[:, 0])
        x_labelled = panels[-1:]
        figure.suptitle(_run_title(traj) if title is None else title, fontsize=10)
    else:
        panels = [axes] if hasattr(axes, "plot") else list(np.ravel(axes))
        if len(panels) != len(names):
            raise ValueError(f"axes holds {len(panels)} Axes but {len(names)} "
                             f"signals are plotted; give one Axes per signal")
        figure = panels[0].figure
        x_labelled = panels
        if title is not None:
            panels[0].set_title(title)

    def label(name):
        unit = units.get(name, traj.units[name])
        return f"{labels[name]} [{unit}]" if name in labels and unit else labels.get(name) or short_label(name, unit)

    x = traj._display(against, units)
    for ax, name in zip(panels, names):
        ax.plot(x, traj._display(name, units), **line_kw)
        ax.set_ylabel(label(name))
        if traj.descriptions[name] and axes is None:
            ax.set_title(traj.descriptions[name], loc="left", fontsize=9, color="0.3")
        ax.grid(True)
        plain_ticks(ax)
        if "label" in line_kw:
            ax.legend(loc="best")
    for ax in x_labelled:
        ax.set_xlabel(label(against))
    return figure


def save_figure(figure, path, *, dpi: int = 130):
    """Write ``figure`` to ``path`` atomically (format from the suffix) and close it.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    path : str or path-like
        File to write, e.g. ``out/arrow.png``; its directory must exist.
    dpi : int
        Resolution of raster formats.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    import matplotlib.pyplot as plt
    from pathlib import Path

    with atomic_path(path) as tmp:
        figure.savefig(tmp, dpi=dpi, format=Path(path).suffix.lstrip(".") or "png")
    plt.close(figure)
    return Path(path)


def show_or_save(figure, out, name: str):
    """Show ``figure`` (``out`` None) or write it as ``out/name`` and say so: the end of a worked example.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure.
    out : path-like or None
        Directory to write into (created if missing); None shows the figure with
        ``pyplot.show`` (which the documentation gallery captures).
    name : str
        File name, e.g. ``"glide.png"``.

    Returns
    -------
    pathlib.Path or None
        The file written, if any.
    """
    import matplotlib.pyplot as plt
    from pathlib import Path

    if out is None:
        plt.show()
        return None
    directory = Path(out)
    directory.mkdir(parents=True, exist_ok=True)
    path = save_figure(figure, directory / name)
    print(f"wrote {path}")
    return path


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
    fig.suptitle(title, fontsize=12)
    return fig


def trim_sweep_figure(sweep, data, model):
    """Angles, elevator and thrust of a trim sweep against speed; untrimmable speeds shaded.

    A point that breaks a limit contributes its nearest trim within the limits (at the
    limiting speed), so the curves run up to the boundary, which is marked.

    Parameters
    ----------
    sweep : TrimSweep
        Trim points of level flight or a climb (:func:`aerotraj.trim_sweep`).
    data : AircraftData
        The airplane (name, reference speed and density).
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
        a.axvline(data.V, color="0.5", linewidth=0.8, linestyle=":")
        plain_ticks(a)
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
    fig.suptitle(f"{data.name}: trim in {what}\nh = {first.h:g} {length}, {rho}")
    return fig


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
        fig.suptitle(title)
    return fig
