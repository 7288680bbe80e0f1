"""The envelope's grid sweep: trim and linearize at every altitude × speed point.

One altitude is one chunk of work (:func:`aerotraj.parallel.map_chunks`): along it the
speeds are trimmed in increasing order, each started from its neighbour's trim
(steady, level flight within the data file's limits and the thrust available at that
altitude, US Standard Atmosphere 1976), linearized exactly (7.5) and its modes named
(:mod:`aerotraj.modes`). A chunk carries the aircraft data as plain fields, so it
travels to Dask workers, which build (and cache) the model once each.
"""

from __future__ import annotations

import dataclasses
from typing import Callable, Sequence

import numpy as np

from ..aero.aircraft_data import AircraftData, load_aircraft
from ..linearize import linearize
from ..models.aircraft import aircraft_model
from ..parallel import map_chunks
from ..trim import Level, trim
from .boundary import LIMIT_KINDS, envelope_boundary
from .table import MODES, Envelope

__all__ = ["flight_envelope", "DEFAULT_OUTPUTS"]

#: Outputs of C and D unless told otherwise.
DEFAULT_OUTPUTS = ("V", "alpha", "beta", "gamma", "h", "n")
_MODELS: dict = {}


def _model(data: AircraftData):
    """The atmosphere-density Euler model of ``data``, built once per process."""
    if data not in _MODELS:
        _MODELS[data] = aircraft_model(data, density="atmosphere")
    return _MODELS[data]


def _portable(data: AircraftData) -> dict:
    """The data's fields as picklable plain values (the coefficients as a dict)."""
    fields = {f.name: getattr(data, f.name) for f in dataclasses.fields(data)}
    fields["coefficients"] = dict(data.coefficients)
    return fields


def _status(point) -> str:
    if point.success:
        return "trimmed"
    if point.status == "limited":
        return ",".join(LIMIT_KINDS.get(n, n) for n in point.limiting) or "limit"
    return "no trim"


def _row(task) -> dict:
    """Trim, linearize and analyse one altitude's speeds (a chunk of :func:`flight_envelope`)."""
    fields, h, speeds, outputs = task
    model = _model(AircraftData(**fields))
    nx, nu, ny, n = model.nx, model.nu, len(outputs), len(speeds)
    nan = lambda *shape: np.full(shape, np.nan)
    row = {"status": [], "x": nan(n, nx), "u": nan(n, nu), "A": nan(n, nx, nx), "B": nan(n, nx, nu),
           "C": nan(n, ny, nx), "D": nan(n, ny, nu), "wn": nan(n, len(MODES)), "zeta": nan(n, len(MODES))}
    start = None
    for j in np.argsort(speeds):
        point = trim(model, Level(float(speeds[j]), float(h)), guess=start)
        row["status"].append((j, _status(point)))
        if not point.success:
            continue
        start = point
        lin = linearize(model, point, outputs=outputs)
        for key in ("A", "B", "C", "D"):
            row[key][j] = getattr(lin, key)
        row["x"][j], row["u"][j] = lin.x0, lin.u0
        modes = {m.name: m for m in lin.modes()}
        for k, name in enumerate(MODES):
            if name in modes:
                row["wn"][j, k], row["zeta"][j, k] = modes[name].wn, modes[name].zeta
    row["status"] = [s for _, s in sorted(row["status"])]
    return row


def flight_envelope(aircraft, altitudes: Sequence[float], speeds: Sequence[float], *,
                    outputs: Sequence[str] = DEFAULT_OUTPUTS, workers: int | None = None,
                    scheduler: str | None = None, progress: Callable[[int, int], None] | None = None) -> Envelope:
    """Trim and linearize an airplane on an altitude × speed grid; find the envelope's boundary.

    Parameters
    ----------
    aircraft : AircraftData, str or pathlib.Path
        The aircraft data (:func:`~aerotraj.aero.aircraft_data.load_aircraft`), a
        built-in name or a file path.
    altitudes : sequence of float
        Altitudes [ft or m, the file's units], within the atmosphere model.
    speeds : sequence of float
        Airspeeds [ft/s or m/s], > 0.
    outputs : sequence of str
        Outputs of C and D (states, controls or model outputs).
    workers : int, optional
        Run on a Dask ``LocalCluster`` of this many processes.
    scheduler : str, optional
        Run on an existing Dask scheduler (``tcp://host:8786``).
    progress : callable, optional
        ``progress(done, total)`` after each altitude.

    Returns
    -------
    Envelope
        The gain-scheduling table and the boundary; identical wherever it ran.

    Raises
    ------
    ValueError
        Empty, non-finite or non-positive speeds, or empty altitudes (the message
        names the argument).
    """
    data = aircraft if isinstance(aircraft, AircraftData) else load_aircraft(aircraft)
    altitudes = _grid("altitudes", altitudes, positive=False)
    speeds = _grid("speeds", speeds, positive=True)
    model = _model(data)
    outputs = tuple(outputs)
    unknown = [o for o in outputs if o not in model.state_names + model.control_names + model.output_names]
    if unknown:
        raise ValueError(f"outputs: unknown name {unknown[0]!r}; use states, controls or outputs of the model "
                         f"({', '.join(model.output_names)})")
    fields = _portable(data)
    rows = map_chunks(_row, [(fields, h, speeds, outputs) for h in altitudes], workers=workers,
                      scheduler=scheduler, progress=progress)
    stack = lambda key: np.stack([r[key] for r in rows])
    boundary = envelope_boundary(model, altitudes)
    status = np.array([r["status"] for r in rows], dtype=object)
    status[(altitudes > boundary.ceiling)[:, None] & (status == "no trim")] = "ceiling"
    return Envelope(aircraft=data.name, units=data.units, altitudes=altitudes, speeds=speeds,
                    status=status.astype(str), **{k: stack(k) for k in ("x", "u", "A", "B", "C", "D", "wn", "zeta")},
                    state_names=model.state_names, input_names=model.control_names, output_names=outputs,
                    boundary=boundary)


def _grid(name: str, values, positive: bool) -> np.ndarray:
    try:
        array = np.asarray(values, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers, got {values!r}") from None
    if array.size == 0:
        raise ValueError(f"{name}: give at least one value")
    if not np.all(np.isfinite(array)) or (positive and np.any(array <= 0)):
        raise ValueError(f"{name} must be finite{' and > 0' if positive else ''}, got {array.tolist()}")
    if len(set(array.tolist())) != array.size:
        raise ValueError(f"{name}: repeated value in {array.tolist()}")
    return array
