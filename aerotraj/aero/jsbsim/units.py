"""JSBSim's unit attributes (``unit="IN"``) converted to the importer's English units.

The importer works in ft, slug, lbf, s and radians (the units JSBSim computes in); every
number read from a file is converted from its ``unit`` attribute with JSBSim's own
factors, so the imported model reproduces JSBSim's arithmetic.
"""

from __future__ import annotations

import math

from .xml import Node

__all__ = ["INCH", "SLUG_PER_LB", "to_unit"]

#: JSBSim's pound-to-slug factor (``lbtoslug = 1/32.174049``).
SLUG_PER_LB = 1.0 / 32.174049
#: One inch [ft].
INCH = 1.0 / 12.0

# target unit -> {source unit: factor}
_FACTORS = {
    "FT": {"FT": 1.0, "IN": INCH, "M": 3.2808399, "CM": 0.032808399, "MM": 0.0032808399, "KM": 3280.8399},
    "IN": {"IN": 1.0, "FT": 12.0, "M": 39.3700787, "CM": 0.393700787, "MM": 0.0393700787},
    "FT2": {"FT2": 1.0, "M2": 10.7639104, "IN2": 1.0 / 144.0, "CM2": 0.001076391},
    "FT3": {"FT3": 1.0, "M3": 35.3146667, "IN3": 1.0 / 1728.0, "CC": 0.0000353146667, "L": 0.0353146667},
    "LBS": {"LBS": 1.0, "KG": 2.20462262185, "SLUG": 32.174049},
    "SLUG*FT2": {"SLUG*FT2": 1.0, "KG*M2": 0.737562149277},
    "RAD": {"RAD": 1.0, "DEG": math.pi / 180.0},
    "FT/SEC": {"FT/SEC": 1.0, "FT/S": 1.0, "KTS": 1.68781, "M/S": 3.2808399, "M/SEC": 3.2808399},
    "LBS/FT": {"LBS/FT": 1.0, "N/M": 0.0685218},
    "LBS/FT/SEC": {"LBS/FT/SEC": 1.0, "N/M/SEC": 0.0685218},
    "HP": {"HP": 1.0, "WATTS": 1.0 / 745.7, "KW": 1000.0 / 745.7},
}


def to_unit(node: Node, target: str, default: str | None = None) -> float:
    """The number in ``node`` converted from its ``unit`` attribute to ``target``.

    Parameters
    ----------
    node : Node
        An element holding one number, with an optional ``unit`` attribute.
    target : str
        JSBSim's name of the wanted unit (``"FT"``, ``"SLUG*FT2"``, ``"RAD"``, ...).
    default : str, optional
        Unit assumed when the attribute is absent (default: ``target``).

    Raises
    ------
    JSBSimError
        If the unit is not one of ``target``'s dimension.
    """
    unit = node.attrib.get("unit", default or target).strip().upper()
    factors = _FACTORS[target]
    if unit not in factors:
        raise node.error(f"unit {unit!r} cannot be converted to {target}: use one of "
                         f"{', '.join(sorted(factors))}")
    return node.number() * factors[unit]
