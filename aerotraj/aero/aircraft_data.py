"""Aircraft data files: a stability-derivative model about a reference flight.

The file format and the coefficient model are specified in
``shared/data/aircraft/README.md``: one JSON object with ``name``, ``source``,
``units`` (``"english"``: ft, slug, lbf, s; or ``"si"``: m, kg, N, s), ``g``, and the
sections ``geometry`` (``S``, ``b``, ``cbar``), ``mass`` (``W``, ``Ixx``, ``Iyy``,
``Izz``, ``Ixz``, Phillips's sign: the inertia tensor holds -Ixz), ``reference``
(``V``, ``rho``, ``h``), ``thrust`` (``speed_exponent``) and ``coefficients``; plus an
optional ``sideslip`` (``"experimental"``, the default, or ``"analytic"``).

Limits (an aerotraj extension)
------------------------------
An optional ``limits`` section bounds trim and optimisation; each key is optional:

=============  ==============================================  ==========
key            meaning                                         default
=============  ==============================================  ==========
``alpha_min``  lowest angle of attack [rad]                    -10° = -0.17453
``alpha_max``  highest angle of attack [rad]                   20° = 0.34907
``de_max``     elevator deflection bound, ±de_max [rad]        25° = 0.43633
``da_max``     aileron deflection bound, ±da_max [rad]         25°
``dr_max``     rudder deflection bound, ±dr_max [rad]          25°
``T_max``      highest thrust [force units]; null: unbounded   null
=============  ==============================================  ==========

The defaults are typical of a light airplane below stall (angles in the reference
flight's stability axes). Thrust is never negative.

Defaults
--------
Nothing is defaulted silently except the two documented cases: a coefficient missing
from ``coefficients`` is 0, and a missing ``limits`` key takes the default above.
Every other missing, unknown, non-numeric or unphysical entry raises
:class:`AircraftDataError` naming the field by its dotted path (``mass.W``) and saying
how to fix it.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import types
from collections.abc import Mapping
from pathlib import Path

__all__ = [
    "COEFFICIENT_NAMES",
    "AircraftData",
    "AircraftDataError",
    "Limits",
    "builtin_aircraft",
    "load_aircraft",
]

#: Every stability derivative of the coefficient model, in the README's order.
COEFFICIENT_NAMES = (
    "CL0", "CL_alpha", "CL_alphadot", "CL_q", "CL_u", "CL_de",
    "CD0", "CD_alpha", "CD_alpha2", "CD_u",
    "Cm0", "Cm_alpha", "Cm_alphadot", "Cm_q", "Cm_u", "Cm_de",
    "CY_beta", "CY_p", "CY_r", "CY_da", "CY_dr",
    "Cl_beta", "Cl_p", "Cl_r", "Cl_da", "Cl_dr",
    "Cn_beta", "Cn_p", "Cn_r", "Cn_da", "Cn_dr",
)

UNITS = ("english", "si")
SIDESLIP = ("experimental", "analytic")

# Numeric fields of AircraftData by file section: (key in the file, dataclass field).
_SECTIONS = {
    "geometry": (("S", "S"), ("b", "b"), ("cbar", "cbar")),
    "mass": (("W", "W"), ("Ixx", "Ixx"), ("Iyy", "Iyy"), ("Izz", "Izz"), ("Ixz", "Ixz")),
    "reference": (("V", "V"), ("rho", "rho"), ("h", "h")),
    "thrust": (("speed_exponent", "thrust_speed_exponent"),),
}
_REQUIRED = ("name", "source", "units", "g", *_SECTIONS, "coefficients")
_OPTIONAL = ("sideslip", "limits")
_PATH = {"g": "g", **{field: f"{section}.{key}"
                      for section, keys in _SECTIONS.items() for key, field in keys}}
_POSITIVE = ("g", "S", "b", "cbar", "W", "V", "rho", "Ixx", "Iyy", "Izz")


class AircraftDataError(ValueError):
    """An aircraft data file (or dict) is malformed or unphysical.

    Parameters
    ----------
    origin, field : str
        As the attributes below.
    problem : str
        What is wrong and how to fix it (the message after ``origin: field:``).

    Attributes
    ----------
    origin : str
        Where the data came from (file path, ``builtin:<name>`` or the ``origin`` given
        to :meth:`AircraftData.from_dict`).
    field : str
        Dotted path of the offending entry, e.g. ``"mass.W"``; ``""`` for the whole file.
    """

    def __init__(self, origin: str, field: str, problem: str):
        self.origin = origin
        self.field = field
        where = f"{origin}: {field}" if field else origin
        super().__init__(f"{where}: {problem}")


def _number(value, path: str, origin: str) -> float:
    """``value`` as a finite float, or AircraftDataError naming ``path``."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise AircraftDataError(origin, path, f"expected a number, got {value!r}; "
                                "write a plain JSON number such as 1.25")
    if not math.isfinite(value):
        raise AircraftDataError(origin, path, f"expected a finite number, got {value!r}")
    return float(value)


def _check_keys(section: Mapping, allowed, required, path: str, origin: str) -> None:
    """Reject a non-object, unknown keys (suggesting a close match) and missing keys."""
    if not isinstance(section, Mapping):
        raise AircraftDataError(origin, path, f"expected a JSON object, got {section!r}")
    prefix = f"{path}." if path else ""
    for key in section:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = (f"did you mean {close[0]!r}?" if close
                    else f"known keys: {', '.join(allowed)}")
            raise AircraftDataError(origin, f"{prefix}{key}", f"unknown key; {hint}")
    for key in required:
        if key not in section:
            raise AircraftDataError(origin, f"{prefix}{key}", "missing required key; add it")


def _choice(value, allowed, path: str, origin: str) -> str:
    if value not in allowed:
        raise AircraftDataError(origin, path, f"got {value!r}; use one of "
                                + ", ".join(repr(a) for a in allowed))
    return value


@dataclasses.dataclass(frozen=True)
class Limits:
    """Bounds on angle of attack, control deflections and thrust (see the module notes).

    Parameters
    ----------
    alpha_min, alpha_max : float
        Angle-of-attack range [rad], ``-pi/2 < alpha_min < alpha_max < pi/2``.
    de_max, da_max, dr_max : float
        Elevator, aileron and rudder bounds: ``|delta| <= max`` [rad], in (0, pi/2].
    T_max : float or None
        Highest thrust [force units], > 0; ``None``: unbounded. Thrust is always >= 0.
    origin : str
        Where the limits came from, for error messages; not compared.
    """

    alpha_min: float = math.radians(-10.0)
    alpha_max: float = math.radians(20.0)
    de_max: float = math.radians(25.0)
    da_max: float = math.radians(25.0)
    dr_max: float = math.radians(25.0)
    T_max: float | None = None
    origin: str = dataclasses.field(default="<Limits>", compare=False, repr=False)

    def __post_init__(self):
        def fail(key, problem):
            raise AircraftDataError(self.origin, f"limits.{key}", problem)

        for key in ("alpha_min", "alpha_max", "de_max", "da_max", "dr_max"):
            angle = _number(getattr(self, key), f"limits.{key}", self.origin)
            object.__setattr__(self, key, angle)
            low, low_text = (-math.pi / 2, "-pi/2") if key.startswith("alpha") else (0.0, "0")
            if not low < angle <= math.pi / 2:
                fail(key, f"{angle:g} rad is outside ({low_text}, pi/2]; angles are in "
                          f"radians ({angle:g}° would be {math.radians(angle):.5g} rad)")
        if self.alpha_min >= self.alpha_max:
            fail("alpha_min", f"must be less than limits.alpha_max = {self.alpha_max:g} rad")
        if self.T_max is not None:
            T_max = _number(self.T_max, "limits.T_max", self.origin)
            if T_max <= 0.0:
                fail("T_max", f"must be > 0, got {T_max:g}; use null for unbounded thrust")
            object.__setattr__(self, "T_max", T_max)


_LIMIT_KEYS = tuple(f.name for f in dataclasses.fields(Limits) if f.name != "origin")


@dataclasses.dataclass(frozen=True)
class AircraftData:
    """Content of an aircraft data file, checked; all quantities in the file's ``units``.

    Parameters
    ----------
    name, source : str
        Airplane and flight condition; where the numbers come from.
    units : {"english", "si"}
        ft, slug, lbf, s — or m, kg, N, s.
    g : float
        Gravitational acceleration [ft/s² or m/s²], > 0.
    S, b, cbar : float
        Wing area [ft² or m²], span and mean aerodynamic chord [ft or m], > 0.
    W : float
        Weight [lbf or N], > 0.
    Ixx, Iyy, Izz, Ixz : float
        Moments and product of inertia about the CG in body axes [slug ft² or kg m²],
        Phillips's sign convention (Mechanics of Flight, eq. 7.2.20): the inertia tensor
        is ``[[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]]`` and must be positive
        definite.
    V, rho, h : float
        Reference airspeed [ft/s or m/s], density [slug/ft³ or kg/m³] and altitude
        [ft or m] of the reference flight.
    thrust_speed_exponent : float
        ``T_x = T (V/V_ref)**thrust_speed_exponent``: 0 constant thrust, -1 constant power.
    coefficients : Mapping[str, float]
        Stability derivatives (per rad); keys from :data:`COEFFICIENT_NAMES`. Stored as
        a read-only mapping of *all* the names, missing ones 0.0.
    sideslip : {"experimental", "analytic"}
        beta = asin(v/V), or beta = atan(v/u).
    limits : Limits
        Trim and optimisation bounds; defaults as documented in :class:`Limits`.
    origin : str
        Where the data came from, for messages; not compared.

    Raises
    ------
    AircraftDataError
        On any invalid value, naming the file's dotted path (``mass.W``); also when a
        variant is made with :func:`dataclasses.replace`.
    """

    name: str
    source: str
    units: str
    g: float
    S: float
    b: float
    cbar: float
    W: float
    Ixx: float
    Iyy: float
    Izz: float
    Ixz: float
    V: float
    rho: float
    h: float
    thrust_speed_exponent: float
    coefficients: Mapping[str, float] = dataclasses.field(hash=False)
    sideslip: str = "experimental"
    limits: Limits = Limits()
    origin: str = dataclasses.field(default="<AircraftData>", compare=False, repr=False)

    def __post_init__(self):
        origin = self.origin
        for key in ("name", "source"):
            if not isinstance(getattr(self, key), str):
                raise AircraftDataError(origin, key, f"expected text, got {getattr(self, key)!r}")
        if not self.name.strip():
            raise AircraftDataError(origin, "name", "must not be empty")
        _choice(self.units, UNITS, "units", origin)
        _choice(self.sideslip, SIDESLIP, "sideslip", origin)
        for field, path in _PATH.items():
            value = _number(getattr(self, field), path, origin)
            if field in _POSITIVE and value <= 0.0:
                raise AircraftDataError(origin, path, f"must be > 0, got {value:g}")
            object.__setattr__(self, field, value)
        if self.Ixx * self.Izz - self.Ixz**2 <= 0.0:
            raise AircraftDataError(
                origin, "mass.Ixz", f"inertia tensor not positive definite: "
                f"Ixx*Izz - Ixz^2 = {self.Ixx * self.Izz - self.Ixz**2:g} <= 0; "
                f"|Ixz| must be less than sqrt(Ixx*Izz) = {math.sqrt(self.Ixx * self.Izz):g}")
        _check_keys(self.coefficients, COEFFICIENT_NAMES, (), "coefficients", origin)
        coefficients = {name: _number(self.coefficients.get(name, 0.0), f"coefficients.{name}",
                                      origin) for name in COEFFICIENT_NAMES}
        object.__setattr__(self, "coefficients", types.MappingProxyType(coefficients))
        if not isinstance(self.limits, Limits):
            raise AircraftDataError(origin, "limits", f"expected a Limits, got {self.limits!r}")

    @property
    def mass(self) -> float:
        """Mass W/g [slug or kg]."""
        return self.W / self.g

    @classmethod
    def from_dict(cls, data: Mapping, origin: str = "<dict>") -> AircraftData:
        """Check and convert the parsed JSON object of an aircraft data file.

        Parameters
        ----------
        data : Mapping
            The file's top-level object (format in the module docstring).
        origin : str
            Name of the data's source, used in error messages.

        Returns
        -------
        AircraftData

        Raises
        ------
        AircraftDataError
            Missing or unknown key, wrong type, non-finite or unphysical value; the
            message names the dotted path and the fix.
        """
        _check_keys(data, _REQUIRED + _OPTIONAL, _REQUIRED, "", origin)
        fields = {key: data[key] for key in ("name", "source", "units", "g", "coefficients")}
        for section, keys in _SECTIONS.items():
            names = tuple(key for key, _ in keys)
            _check_keys(data[section], names, names, section, origin)
            fields.update({field: data[section][key] for key, field in keys})
        if "sideslip" in data:
            fields["sideslip"] = data["sideslip"]
        limits = data.get("limits", {})
        _check_keys(limits, _LIMIT_KEYS, (), "limits", origin)
        fields["limits"] = Limits(**limits, origin=origin)
        return cls(**fields, origin=origin)


def _reject_duplicates(pairs):
    """JSON object hook: a repeated key would silently keep only its last value."""
    result = {}
    for key, value in pairs:
        if key in result:
            raise ValueError(f"duplicate key {key!r}")
        result[key] = value
    return result


def _parse(text: str, origin: str) -> AircraftData:
    try:
        data = json.loads(text, object_pairs_hook=_reject_duplicates)
    except json.JSONDecodeError as err:
        raise AircraftDataError(f"{origin}:{err.lineno}:{err.colno}", "",
                                f"JSON syntax error: {err.msg}") from None
    except ValueError as err:  # from _reject_duplicates
        raise AircraftDataError(origin, "", f"{err}; keep one of them") from None
    return AircraftData.from_dict(data, origin=origin)


def _builtin_dir() -> Path:
    # Beside the package, not importlib.resources: setuptools' editable installs make
    # ``aerotraj`` a namespace-like package whose resource reader fails from scripts.
    return Path(__file__).resolve().parent.parent / "data"


def builtin_aircraft() -> tuple[str, ...]:
    """Names of the aircraft data files shipped with aerotraj, e.g. ``("navion",)``."""
    return tuple(sorted(entry.name[:-len(".json")] for entry in _builtin_dir().iterdir()
                        if entry.name.endswith(".json")))


def load_aircraft(source: str | Path) -> AircraftData:
    """Load and check an aircraft data file.

    Parameters
    ----------
    source : str or pathlib.Path
        A built-in name (see :func:`builtin_aircraft`; a ``str`` only), or the path of a
        JSON file in the format of the module docstring.

    Returns
    -------
    AircraftData

    Raises
    ------
    FileNotFoundError
        If ``source`` is neither a built-in name nor an existing file.
    AircraftDataError
        If the file is not valid JSON (message gives file, line and column) or its
        content is invalid (message gives the dotted field path).
    """
    if isinstance(source, str) and source in builtin_aircraft():
        text = _builtin_dir().joinpath(f"{source}.json").read_text(encoding="utf-8")
        return _parse(text, f"builtin:{source}")
    path = Path(source)
    if not path.is_file():
        raise FileNotFoundError(f"no aircraft data file {str(path)!r}, and not a built-in "
                                f"name ({', '.join(builtin_aircraft())})")
    return _parse(path.read_text(encoding="utf-8"), str(path))
