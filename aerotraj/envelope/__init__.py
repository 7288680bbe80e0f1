"""The flight envelope: trim and linearize an airplane on an altitude × speed grid.

:func:`flight_envelope` trims steady, level flight (:mod:`aerotraj.trim`, within the
data file's limits and its thrust available) at every point of an altitude × speed
grid with the US Standard Atmosphere 1976, linearizes the model exactly at each trim
(7.5) and names its modes; :func:`envelope_boundary` finds the boundary the grid points
lie within: the least speed at each altitude (stall: α_max, or another limit), the
greatest (the thrust available) and the ceiling (where the two meet). The work runs in
this process or on a Dask cluster (:func:`aerotraj.parallel.map_chunks`, one altitude a
chunk).

The result, an :class:`Envelope`, is a gain-scheduling table: the trim state, control
and ``A, B, C, D`` at each point (NaN where the point does not trim), written as npz
and JSON (:meth:`Envelope.save`), with the short-period, phugoid and Dutch-roll natural
frequency and damping ratio across the envelope. :func:`aerotraj.plotting.envelope_figure` draws
the envelope with its boundary, :func:`~aerotraj.plotting.envelope_modes_figure` the modes across it.

Modules, one job each: :mod:`~aerotraj.envelope.boundary` (the boundary and ceiling),
:mod:`~aerotraj.envelope.table` (the gain table and its files),
:mod:`~aerotraj.envelope.grid` (the grid sweep).
"""

from .boundary import Boundary, envelope_boundary
from .grid import DEFAULT_OUTPUTS, flight_envelope
from .table import MODES, Envelope

__all__ = ["Boundary", "envelope_boundary", "flight_envelope", "Envelope", "DEFAULT_OUTPUTS", "MODES"]
