"""The thrust available at a trim condition: the data file's performance data as a limit.

An aircraft data file with ``performance.thrust_available`` bounds the thrust control by
``T <= T_max (ρ/ρ_ref)^m``, or by its table of Mach number and altitude
(:meth:`~aerotraj.aero.aircraft_data.AircraftData.thrust_available`), at the condition's
speed and altitude, ρ the density there: the model's parameter ``rho`` with constant
density, the US Standard Atmosphere 1976 at the condition's altitude otherwise. :func:`_default_limits`
lowers the file's ``limits.T_max`` to it, so a trim that needs more thrust than the
engine gives is refused (status ``"limited"``) and its message says by how much.
"""

from __future__ import annotations

import dataclasses
import math

from .. import atmosphere
from ..aero.aircraft_data import Limits, TabulatedCoefficient
from ..model import Model

__all__ = ["thrust_available"]


def _density(model: Model, h: float, p: dict) -> float:
    """Air density of ``model`` at altitude ``h`` with parameters ``p`` (by name)."""
    if getattr(model, "density", "constant") == "atmosphere":
        try:
            return float(atmosphere.density(h, model.data.units, smooth=True))
        except ValueError:       # outside the atmosphere: the model's guard says so
            return math.nan
    return float(p["rho"])


def thrust_available(model: Model, h: float, p: dict, V: float | None = None) -> float:
    """The largest thrust control at altitude ``h`` (and airspeed ``V``) [force units]; inf without data.

    Parameters
    ----------
    model : Model
        An aircraft model carrying its data file (``model.data``).
    h : float
        Altitude [ft or m].
    p : dict
        Parameter values by name (``rho`` with constant density).
    V : float, optional
        Airspeed [ft/s or m/s]; needed when the file tabulates the thrust available
        (over the Mach number ``V / a(h)``).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        The thrust available is a table and ``V`` is not given.
    """
    data = getattr(model, "data", None)
    if data is None or data.performance.T_max is None:
        return math.inf
    if V is None and isinstance(data.performance.T_max, TabulatedCoefficient):
        raise ValueError(f"V must be given: {data.origin}: performance.thrust_available.T_max is a table over "
                         f"{', '.join(data.performance.T_max.over)}; call thrust_available(model, h, p, V=...)")
    rho = _density(model, h, p)
    if math.isnan(rho):
        return math.nan
    try:
        return float(data.thrust_available(rho, None if V is None else {"V": V, "h": h}))
    except ValueError:           # a table over mach outside the atmosphere: the model's guard says so
        return math.nan


def _default_limits(model: Model, V: float, h: float, p: dict) -> Limits:
    """The data file's limits with T_max lowered to the thrust available at ``V``, ``h``."""
    data = getattr(model, "data", None)
    if data is None:
        return Limits()
    available = thrust_available(model, h, p, V)
    if math.isnan(available):
        return data.limits
    if available < (math.inf if data.limits.T_max is None else data.limits.T_max):
        return dataclasses.replace(data.limits, T_max=available)
    return data.limits
