"""Figures of aerotraj results: the one home of every figure of the library and the console.

Every function here returns a ``matplotlib.figure.Figure`` and writes nothing; only
:func:`save_figure` turns a figure into a file (atomically, :func:`aerotraj.files.atomic_path`)
and :func:`show_or_save` ends a worked example with it. This package is the only part of
aerotraj that imports matplotlib, and it does so on first use, so importing aerotraj (or
any result type) stays light.

:func:`plot_signals` draws named signals of a :class:`~aerotraj.trajectory.Trajectory`
in stacked panels sharing the x axis (it is :meth:`Trajectory.plot
<aerotraj.trajectory.Trajectory.plot>`): each axis carries a short label with its unit
(``θ [deg]``), the signal's full description stands above its panel, the figure title
names the model and the run (wrapped to the figure's width, :func:`figure_title`), tick
labels never use offset notation, and constrained layout keeps every label inside the
figure. :func:`phases_figure` overlays the phases of a multi-phase solution.
The figures of the applications:

- :func:`flight_panels`: the four panels of Example 7.3.4;
- :func:`trim_sweep_figure`, :func:`modes_figure`: trim sweeps and eigenvalues;
- :func:`climb_figure`: a climb over energy heights;
- :func:`envelope_figure`, :func:`envelope_modes_figure`: a flight envelope;
- :func:`dispersion_figure`: a dispersion study;
- :func:`views_figure`, :func:`sight_tape_figure`: a 3-D launch and a sight tape.
"""

from ._style import SYMBOLS, figure_title, plain_ticks, short_label
from .climb import climb_figure
from .dispersion import dispersion_figure
from .envelope import envelope_figure, envelope_modes_figure
from .flight import FLIGHT_PANELS, flight_panels
from .launch import sight_tape_figure, views_figure
from .modes import modes_figure
from .save import save_figure, show_or_save
from .signals import phases_figure, plot_signals
from .trim import trim_sweep_figure

__all__ = ["plot_signals", "phases_figure", "short_label", "plain_ticks", "figure_title", "save_figure",
           "show_or_save", "flight_panels", "FLIGHT_PANELS", "trim_sweep_figure", "modes_figure", "climb_figure",
           "envelope_figure", "envelope_modes_figure", "dispersion_figure", "views_figure", "sight_tape_figure",
           "SYMBOLS"]
