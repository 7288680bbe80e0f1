"""Unit conversions for the edges of aerotraj: plots, printed tables and CLI flags.

Inside the toolkit every quantity is in the consistent units chosen by the caller and
angles are in radians (the user guide, *Model and units*). This module converts numbers at the
boundary, e.g. a range in feet to yards for a table, or a pitch angle in radians to
degrees for a plot::

    >>> convert(300.0, "ft", "yd")
    100.0
    >>> convert(180.0, "deg", "rad")
    3.141592653589793

Each unit is one row of a single table: its dimension and its factor to SI. Factors
that are exact by definition (1 ft = 0.3048 m, 1 lb = 0.45359237 kg,
g_n = 9.80665 m/s², 1 nmi = 1852 m) are stored as exact fractions, so ratios between
them are correctly rounded: ``convert(1.0, "ft", "in")`` is exactly 12.0.
"""

from difflib import get_close_matches
from fractions import Fraction
from functools import lru_cache
from math import pi
from types import MappingProxyType

import numpy as np

__all__ = ["convert", "UnitError", "UNITS", "G_ENGLISH", "G_SI", "FT", "YD", "IN", "DEG"]

G_ENGLISH = 32.174
"""Gravitational acceleration used in Phillips's English-unit examples [ft/s²]."""
G_SI = 9.80665
"""Standard gravitational acceleration [m/s²]."""
FT = 0.3048
"""One foot [m]."""
YD = 3.0
"""One yard [ft]."""
IN = 1.0 / 12.0
"""One inch [ft]."""
DEG = pi / 180.0
"""One degree [rad]."""

_M_PER_FT = Fraction("0.3048")
_KG_PER_LB = Fraction("0.45359237")
_N_PER_LBF = _KG_PER_LB * Fraction("9.80665")
_KG_PER_SLUG = _N_PER_LBF / _M_PER_FT  # slug = lbf s²/ft

UNITS = MappingProxyType({
    # unit: (dimension, factor to SI)
    "": ("dimensionless", Fraction(1)),
    "-": ("dimensionless", Fraction(1)),
    "rad": ("angle", Fraction(1)),
    "deg": ("angle", DEG),
    "m": ("length", Fraction(1)),
    "km": ("length", Fraction(1000)),
    "ft": ("length", _M_PER_FT),
    "in": ("length", _M_PER_FT / 12),
    "yd": ("length", _M_PER_FT * 3),
    "mi": ("length", _M_PER_FT * 5280),
    "nmi": ("length", Fraction(1852)),
    "m/s": ("speed", Fraction(1)),
    "ft/s": ("speed", _M_PER_FT),
    "kn": ("speed", Fraction(1852, 3600)),
    "km/h": ("speed", Fraction(1000, 3600)),
    "mph": ("speed", _M_PER_FT * 5280 / 3600),
    "s": ("time", Fraction(1)),
    "min": ("time", Fraction(60)),
    "h": ("time", Fraction(3600)),
    "kg": ("mass", Fraction(1)),
    "slug": ("mass", _KG_PER_SLUG),
    "N": ("force", Fraction(1)),
    "lbf": ("force", _N_PER_LBF),
    "kg/m^3": ("density", Fraction(1)),
    "slug/ft^3": ("density", _KG_PER_SLUG / _M_PER_FT**3),
    "rad/s": ("angular rate", Fraction(1)),
    "deg/s": ("angular rate", DEG),
})
"""The unit table: unit string -> (dimension, factor to the SI unit of that dimension)."""


class UnitError(ValueError):
    """An unknown unit, or a conversion between units of different dimensions."""


def _units_of(dimension):
    """Comma-separated list of the known units of one dimension (for messages)."""
    return ", ".join(repr(u) for u, (dim, _) in UNITS.items() if dim == dimension)


def _lookup(unit, argument, other):
    """Return ``(dimension, factor)`` of `unit`, or raise a `UnitError` that helps.

    `other` is the unit on the other side of the conversion; when it is known, the
    message lists the known units of its dimension, which is what the caller meant.
    """
    if isinstance(unit, str) and unit in UNITS:
        return UNITS[unit]
    if isinstance(other, str) and other in UNITS:
        dimension = UNITS[other][0]
        hint = f"known {dimension} units: {_units_of(dimension)}"
    else:
        dims = dict.fromkeys(dim for dim, _ in UNITS.values())
        hint = "known units: " + "; ".join(f"{d}: {_units_of(d)}" for d in dims)
    close = get_close_matches(str(unit), UNITS, n=3)
    if close:
        hint = f"did you mean {' or '.join(map(repr, close))}? {hint}"
    raise UnitError(f"unknown unit {unit!r} for {argument}; {hint}")


@lru_cache(maxsize=None)
def _ratio(from_unit, to_unit):
    """Factor that takes a value in `from_unit` to `to_unit` (correctly rounded)."""
    dim_from, f_from = _lookup(from_unit, "from_unit", to_unit)
    dim_to, f_to = _lookup(to_unit, "to_unit", from_unit)
    if dim_from != dim_to:
        raise UnitError(
            f"cannot convert {from_unit!r} ({dim_from}) to {to_unit!r} ({dim_to}): "
            f"different dimensions; known {dim_from} units: {_units_of(dim_from)}"
        )
    return float(Fraction(f_from) / Fraction(f_to))


def convert(value, from_unit, to_unit):
    """Convert `value` from `from_unit` to `to_unit`.

    Parameters
    ----------
    value : float or array_like
        Quantity expressed in `from_unit`. Lists and tuples are converted to arrays;
        anything that multiplies by a float (numpy arrays, CasADi expressions) works.
    from_unit, to_unit : str
        Unit strings, keys of `UNITS`: angles ``rad deg``; lengths
        ``m km ft in yd mi nmi``; speeds ``m/s ft/s kn km/h mph``; time ``s min h``;
        mass ``kg slug``; force ``N lbf``; density ``kg/m^3 slug/ft^3``; angular rate
        ``rad/s deg/s``; dimensionless ``""`` or ``"-"``.

    Returns
    -------
    float or ndarray
        `value` expressed in `to_unit` (a new object; `value` is not modified).

    Raises
    ------
    UnitError
        If a unit is unknown (the message lists the known units of the same
        dimension) or the two units have different dimensions.
    """
    ratio = _ratio(from_unit, to_unit)
    if isinstance(value, (list, tuple)):
        value = np.asarray(value, dtype=float)
    return value * ratio
