"""Signals of a trajectory in stacked panels (:meth:`Trajectory.plot <aerotraj.trajectory.Trajectory.plot>`)."""

from __future__ import annotations

import numpy as np

from ._style import figure_title, plain_ticks, short_label

__all__ = ["plot_signals", "phases_figure"]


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
        traj.check_signal(name, "signals")
    traj.check_signal(against, "against")
    for argument, given in (("units", units), ("labels", labels)):
        for name in given:
            traj.check_signal(name, argument)

    if axes is None:
        import matplotlib.pyplot as plt

        figure, array = plt.subplots(len(names), 1, sharex=True, squeeze=False,
                                     figsize=(6.4, 1.4 + 1.9 * len(names)), layout="constrained")
        panels = list(array[:, 0])
        x_labelled = panels[-1:]
        figure_title(figure, _run_title(traj) if title is None else title, fontsize=10)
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

    x = traj.values(against, units.get(against))
    for ax, name in zip(panels, names):
        ax.plot(x, traj.values(name, units.get(name)), **line_kw)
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


def phases_figure(phases, signals, title: str, *, units=None):
    """The phases of a multi-phase solution on shared axes: one colour a phase, the joins marked.

    Parameters
    ----------
    phases : mapping of str to Trajectory
        Phase trajectories by name, in the order flown, all with the same independent
        variable and every signal of ``signals`` (a signal constant in a phase, such as
        a fixed thrust, added with :meth:`~aerotraj.trajectory.Trajectory.with_signals`).
    signals : sequence of str
        One panel each, top to bottom.
    title : str
        Figure title.
    units : mapping of str to str, optional
        Display unit by signal name (as :func:`plot_signals`).

    Returns
    -------
    Figure
        The panels; a dotted line at every join between two phases.

    Raises
    ------
    ValueError
        If ``phases`` is empty.
    KeyError
        If a phase lacks one of ``signals`` (the message names the phase).
    """
    import matplotlib.pyplot as plt

    phases = dict(phases)
    names = [signals] if isinstance(signals, str) else list(signals)
    if not phases:
        raise ValueError("phases must hold at least one phase trajectory")
    for phase, traj in phases.items():
        for name in names:
            try:
                traj.check_signal(name, "signals")
            except KeyError as err:
                raise KeyError(f"phase {phase!r}: {err.args[0]}") from None
    figure, array = plt.subplots(len(names), 1, sharex=True, squeeze=False,
                                 figsize=(6.4, 1.4 + 1.9 * len(names)), layout="constrained")
    axes = list(array[:, 0])
    for k, (phase, traj) in enumerate(phases.items()):
        plot_signals(traj, names, units=units, axes=axes, label=phase, color=f"C{k}", linewidth=1.8)
    for ax in axes:                     # the limits of all phases together, not of the first one drawn
        ax.relim()
        ax.autoscale()
        plain_ticks(ax)
    for traj in list(phases.values())[:-1]:
        for ax in axes:
            ax.axvline(float(traj.grid[-1]), color="0.5", linestyle=":", linewidth=0.9)
    for ax in axes[1:]:                 # one legend, on the top panel
        ax.get_legend().remove()
    for ax in axes[:-1]:
        ax.set_xlabel("")
    figure_title(figure, title)
    return figure
