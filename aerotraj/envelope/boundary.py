"""The boundary of the flight envelope: least and greatest trim speeds and the ceiling.

At each altitude h, the least trim speed is the nearest speed to a very slow request
that trims steady, level flight within the limits, and the greatest the nearest to a
very fast one (the feasibility search of :mod:`aerotraj.trim.nearest`, which names
the limit in the way): typically α_max (stall) below and the thrust available above.
The ceiling is the altitude at which the two meet, where the thrust available equals
the least thrust required (the absolute ceiling); above it no speed trims. The greatest
excess thrust (available − required) at an altitude is found by golden section on V from
the stall speed (trims without a thrust limit, the drag bucket; the thrust available at
each speed, so a table of it over Mach counts), the ceiling by bisection on altitude
of the excess thrust.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..aero.aircraft_data import TabulatedCoefficient
from ..model import Model
from ..trim import Level, trim
from ..trim.thrust import thrust_available

__all__ = ["Boundary", "envelope_boundary", "LIMIT_KINDS"]

#: What each limit means at the envelope's boundary.
LIMIT_KINDS = {"alpha_max": "stall", "T_max": "thrust", "de_max": "elevator", "alpha_min": "alpha_min",
               "T_min": "idle thrust"}
#: Requests well outside any envelope, as multiples of the reference speed.
SLOW, FAST = 0.2, 4.0


def _edge(model: Model, V: float, h: float, towards: str):
    """(speed, limit kind) nearest to the probe speed V that trims at h.

    (nan, "no trim") if none does; (nan, "no limit up to V") (or "down to") if V itself
    trims: no boundary was found between the reference speed and the probe, and the probe
    speed is not presented as one.
    """
    point = trim(model, Level(V, h))
    if towards == "up to" and _thrust_over_mach(model) and not point.success:
        top = _thrust_top_speed(model, V, h)
        if top is not None:
            return top, "thrust"
    if point.status == "limited":
        names = point.limiting
        return point.achievable.V, ",".join(LIMIT_KINDS.get(n, n) for n in names) or "limit"
    if point.success:
        return math.nan, f"no limit {towards} {V:.4g}"
    return math.nan, "no trim"


def _thrust_over_mach(model: Model) -> bool:
    """Whether the thrust available is a table over Mach number (so it changes with V)."""
    T_max = model.data.performance.T_max
    return isinstance(T_max, TabulatedCoefficient) and "mach" in T_max.over


def _thrust_top_speed(model: Model, V: float, h: float) -> float | None:
    """Greatest speed below the probe V at which the thrust required meets the available.

    The nearest-trim search holds the thrust limit of the probe speed; with a thrust
    available that changes with Mach number the top speed is instead the root of
    ``T_required(V) − T_available(V)`` (thrust unlimited in the trims), bracketed by the
    reference speed and the probe, found by bisection; None without a bracket (another
    limit sets the edge).
    """
    lifted = dataclasses.replace(model.data.limits, T_max=None)

    def shortfall(speed):
        point = trim(model, Level(speed, h), limits=lifted)
        return point["T"] - _available(model, speed, h) if point.success else math.nan

    low, high = model.data.V, V
    if not shortfall(low) < 0.0 < shortfall(high):
        return None
    while high - low > 1e-7 * high:                  # bisection: the shortfall grows with V here
        mid = 0.5 * (low + high)
        low, high = (mid, high) if shortfall(mid) < 0.0 else (low, mid)
    return 0.5 * (low + high)


@dataclass(frozen=True)
class Boundary:
    """The envelope's boundary (:func:`envelope_boundary`).

    Attributes
    ----------
    altitudes : numpy.ndarray
        Altitudes [ft or m].
    V_min, V_max : numpy.ndarray
        Least and greatest trim speeds at each altitude [ft/s or m/s]; NaN above the
        ceiling, and NaN where no limit was found within the search (0.2 to 4 times the
        reference speed: a file without thrust data has no greatest trim speed).
    min_limit, max_limit : tuple of str
        What sets each: ``"stall"`` (α_max), ``"thrust"`` (the thrust available),
        ``"elevator"`` (δe limit), ``"no trim"`` (above the ceiling), ``"no limit up to
        704"`` (the search's probe speed trims), ...
    ceiling : float
        Altitude above which no speed trims [ft or m]; NaN when none was found below
        the highest altitude searched (no thrust data, or beyond the atmosphere model).
    V_ceiling : float
        The only trim speed at the ceiling.
    """

    altitudes: np.ndarray
    V_min: np.ndarray
    V_max: np.ndarray
    min_limit: tuple
    max_limit: tuple
    ceiling: float
    V_ceiling: float

    def to_dict(self) -> dict:
        """The boundary as JSON-ready lists (NaN as None)."""
        clean = lambda a: [None if not math.isfinite(v) else float(v) for v in np.ravel(a)]
        return {"altitudes": clean(self.altitudes), "V_min": clean(self.V_min), "V_max": clean(self.V_max),
                "min_limit": list(self.min_limit), "max_limit": list(self.max_limit),
                "ceiling": clean([self.ceiling])[0], "V_ceiling": clean([self.V_ceiling])[0]}


def _available(model: Model, V: float, h: float) -> float:
    """Thrust available at V, h: the performance data's, capped by the file's ``limits.T_max``."""
    p = dict(zip(model.parameter_names, model.parameter_vector()))
    available = thrust_available(model, h, p, V)
    return min(available, math.inf if model.data.limits.T_max is None else model.data.limits.T_max)


def _excess(model: Model, h: float, V_ref: float) -> tuple[float, float]:
    """(greatest excess thrust, available − required, over V; its speed) at h, level flight.

    The speed range starts at the least trim speed without a thrust limit (stall); the
    excess is unimodal in V (the drag bucket under a thrust available smooth in Mach),
    maximised by golden section. With a thrust available independent of V this is the
    thrust available less the least thrust required.
    """
    lifted = dataclasses.replace(model.data.limits, T_max=None)
    slow = trim(model, Level(SLOW * V_ref, h), limits=lifted)
    if not (slow.success or slow.status == "limited"):
        return -math.inf, math.nan
    a = slow.achievable.V if slow.status == "limited" else SLOW * V_ref
    b = 3.0 * a

    def shortfall(V):
        point = trim(model, Level(V, h), limits=lifted)
        return point["T"] - _available(model, V, h) if point.success else math.inf

    r = (math.sqrt(5) - 1) / 2
    c, d = b - r * (b - a), a + r * (b - a)
    fc, fd = shortfall(c), shortfall(d)
    while b - a > 1e-4 * b:           # T is flat at its minimum: 1e-4 in V is ~1e-8 in T
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - r * (b - a)
            fc = shortfall(c)
        else:
            a, c, fc = c, d, fd
            d = a + r * (b - a)
            fd = shortfall(d)
    V = 0.5 * (a + b)
    at_V, at_a = shortfall(V), shortfall(a)
    return (-at_V, V) if at_V <= at_a else (-at_a, a)


def envelope_boundary(model: Model, altitudes, *, ceiling_tol: float = 1.0, h_top: float | None = None) -> Boundary:
    """Least and greatest trim speeds at each altitude, and the ceiling.

    Parameters
    ----------
    model : Model
        An aircraft model with the atmosphere's density
        (``aircraft_model(data, density="atmosphere")``).
    altitudes : array_like
        Altitudes [ft or m] at which to find the speed range.
    ceiling_tol : float
        Bisection tolerance of the ceiling [ft or m].
    h_top : float, optional
        Highest altitude searched for the ceiling; default 80 km in the model's units
        (inside the atmosphere model).

    Returns
    -------
    Boundary
    """
    if getattr(model, "density", None) != "atmosphere":
        raise ValueError("envelope_boundary needs a model with density='atmosphere' (the density must "
                         "change with altitude): aircraft_model(data, density='atmosphere')")
    altitudes = np.asarray(altitudes, dtype=float)
    V_ref = model.data.V
    low = [_edge(model, SLOW * V_ref, h, "down to") for h in altitudes]
    high = [_edge(model, FAST * V_ref, h, "up to") for h in altitudes]
    ceiling, V_ceiling = _ceiling(model, altitudes, V_ref, ceiling_tol, h_top)
    return Boundary(altitudes=altitudes, V_min=np.array([v for v, _ in low]), V_max=np.array([v for v, _ in high]),
                    min_limit=tuple(k for _, k in low), max_limit=tuple(k for _, k in high),
                    ceiling=ceiling, V_ceiling=V_ceiling)


def _ceiling(model, altitudes, V_ref, tol, h_top):
    """Bisection on h of the excess thrust (available − least required) = 0."""
    if model.data.performance.T_max is None and model.data.limits.T_max is None:
        return math.nan, math.nan
    top = h_top if h_top is not None else (80e3 if model.data.units == "si" else 80e3 / 0.3048)
    lo = float(min(altitudes))
    if _excess(model, lo, V_ref)[0] < 0:
        return math.nan, math.nan                      # nothing trims even at the lowest altitude
    hi, step = None, max(1000.0, abs(lo))
    for h in sorted(altitudes):                        # the grid brackets it first
        if h > lo and _excess(model, h, V_ref)[0] < 0:
            hi = h
            break
        lo = max(lo, h)
    while hi is None:                                  # climb until the thrust runs out
        probe = min(lo + step, top)
        if _excess(model, probe, V_ref)[0] >= 0:
            if probe >= top:
                return math.nan, math.nan
            lo, step = probe, 2 * step
        else:
            hi = probe
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if _excess(model, mid, V_ref)[0] >= 0:
            lo = mid
        else:
            hi = mid
    return lo, _excess(model, lo, V_ref)[1]
