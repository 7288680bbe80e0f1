"""Aircraft data files: a stability-derivative model about a reference flight.

This docstring is the format's documentation page. The format is defined by the JSON
Schema shipped with the package, ``aerotraj/data/aircraft.schema.json`` (draft
2020-12; :data:`SCHEMA`); the loader reads its field tables, required keys, units,
positivity rules and defaults from that file, so the schema, this page and the code
cannot drift apart. The coefficient model itself is that of
:mod:`aerotraj.aero.stability`.

Axes
----
The body axes of a file are chosen to coincide with the **stability axes of the
reference flight**: x along the reference airspeed, z down in the plane of symmetry
(α = β = 0 at the reference). The inertias (``mass``) and every derivative are in these
axes. Inertias given about other body axes (a CAD model's or a textbook's, x along a
fuselage reference line) are rotated into them by the reference angle of attack of
those axes with :func:`inertia_in_stability_axes` (and back with
:func:`inertia_in_body_axes`).

The inertia tensor is ``[[Ixx, 0, -Ixz], [0, Iyy, 0], [-Ixz, 0, Izz]]`` (Phillips's
sign, 7.2.20). It must be positive definite and its principal moments must satisfy the
triangle inequalities of a rigid body, ``I1 <= I2 + I3`` for each (the second-moment
tensor ``∫ r rᵀ dm`` is positive semi-definite): an ``Iyy > Ixx + Izz`` is a typo, not
an airplane.

Performance data (an aerotraj extension)
----------------------------------------
The optional ``performance`` section holds a parabolic drag polar
``CD = CD0 + k CL²`` and the thrust available, ``T <= T_max (ρ/ρ_ref)^m`` on the thrust
control (m the ``density_exponent``; the thrust force is then at most
``T_max (ρ/ρ_ref)^m (V/V_ref)^speed_exponent``). The polar is kept consistent with the
derivatives: along the static lift line ``CL = CL0 + CL_alpha α`` it must reproduce, at
the reference (α = 0), the derivative model's drag ``CD0`` and slope ``CD_alpha``
(``CD0_polar + k CL0² = CD0`` and ``2 k CL0 CL_alpha = CD_alpha``) within 0.5 %; a file
that breaks this is rejected with the consistent values. Trim bounds the thrust control
by the thrust available at its speed and altitude (:mod:`aerotraj.trim`), an optimal
control problem by it along the path, and the envelope's top speed and ceiling follow it
(:mod:`aerotraj.envelope`).

``performance.thrust_available.T_max`` may instead be a table (the form below) over
``mach`` and/or ``h`` only, ``{"T_max": {"table": {"over": ["mach", "h"], ...}}}``: the
largest thrust control itself at the flight's Mach number and altitude
(:meth:`AircraftData.thrust_available`), with no density lapse unless the file gives a
``density_exponent`` (allowed only for a table not over ``h``, which would lapse twice).
Its values must be > 0.

Tabulated coefficients
----------------------
Every entry of ``coefficients`` is a number or a table over one to four flight
variables, ``{"table": {"over": ["alpha", "mach"], "breakpoints": [[...], [...]],
"values": [[...], ...], "method": "cubic", "extrapolate": "clamp"}}``: an
:class:`aerotraj.tables.Table` (:class:`TabulatedCoefficient`) whose value at the flight
replaces the number in the coefficient model, its term keeping its factor (``CL0`` as a
table over ``alpha`` is a whole lift curve, with ``CL_alpha`` 0; ``CL_alpha`` as a table
over ``mach`` still multiplies α). ``values`` is indexed like the breakpoints
(``values[i][j]`` belongs to ``(breakpoints[0][i], breakpoints[1][j])``); the loader
checks its shape, the breakpoints' order and count, and names the field
(``coefficients.CL0.table.values``) of anything wrong. The variables and their units are
in the table after the fields. ``mach`` uses the speed of sound of the US Standard
Atmosphere 1976 at the altitude ``h = -z_f``, whatever the density mode, so the model
then keeps the altitude within that atmosphere's range. The drag-polar check evaluates
the tables at the reference flight (α = β = 0, the reference altitude and its Mach
number, controls and rates 0).

Defaults
--------
Nothing is defaulted silently except the documented cases: a coefficient missing from
``coefficients`` is 0, a missing ``limits`` key and ``performance.thrust_available
.density_exponent`` take the schema's default, ``sideslip`` is ``"experimental"``.
Every other missing, unknown, non-numeric or unphysical entry raises
:class:`AircraftDataError` naming the field by its dotted path (``mass.W``) and saying
how to fix it.

Fields
------
The table below is generated from the schema when the module is imported.
"""

from __future__ import annotations

import dataclasses
import difflib
import json
import math
import types
from collections.abc import Mapping
from pathlib import Path

import casadi as ca
import numpy as np

from .. import atmosphere
from ..tables import Table, TableError

__all__ = [
    "COEFFICIENT_NAMES",
    "SCHEMA",
    "SCHEMA_PATH",
    "TABLE_VARIABLES",
    "AircraftData",
    "AircraftDataError",
    "Limits",
    "Performance",
    "TabulatedCoefficient",
    "builtin_aircraft",
    "inertia_in_body_axes",
    "inertia_in_stability_axes",
    "load_aircraft",
]


def _builtin_dir() -> Path:
    # Beside the package, not importlib.resources: setuptools' editable installs make
    # ``aerotraj`` a namespace-like package whose resource reader fails from scripts.
    return Path(__file__).resolve().parent.parent / "data"


#: The JSON Schema of the format, shipped in the package.
SCHEMA_PATH = _builtin_dir() / "aircraft.schema.json"
#: The schema as a (read-only by convention) dict: the single source of the field tables.
SCHEMA = json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))
_PROPS = SCHEMA["properties"]

_COEFFICIENT_SPEC = _PROPS["coefficients"]["properties"]
#: Every stability derivative of the coefficient model, in the schema's order.
COEFFICIENT_NAMES = tuple(_COEFFICIENT_SPEC)

UNITS = tuple(_PROPS["units"]["enum"])
SIDESLIP = tuple(_PROPS["sideslip"]["enum"])

# Numeric fields of AircraftData by file section: (key in the file, dataclass field).
_SECTIONS = {section: tuple((key, spec.get("x-attribute", key))
                            for key, spec in _PROPS[section]["properties"].items())
             for section in ("geometry", "mass", "reference", "thrust")}
_REQUIRED = tuple(SCHEMA["required"])
_OPTIONAL = tuple(k for k in _PROPS if k not in _REQUIRED)
_PATH = {"g": "g", **{field: f"{section}.{key}"
                      for section, keys in _SECTIONS.items() for key, field in keys}}
_SPEC = {"g": _PROPS["g"], **{field: _PROPS[section]["properties"][key]
                              for section, keys in _SECTIONS.items() for key, field in keys}}
_POSITIVE = tuple(field for field, spec in _SPEC.items() if spec.get("exclusiveMinimum") == 0)
_LIMIT_SPEC = _PROPS["limits"]["properties"]
_TABLE_SPEC = SCHEMA["$defs"]["table"]["properties"]["table"]["properties"]
#: The flight variables a tabulated coefficient may be over (the schema's ``$defs/table_variables``).
TABLE_VARIABLES = tuple(SCHEMA["$defs"]["table_variables"]["enum"])
_PERF_SPEC = _PROPS["performance"]["properties"]
#: Relative tolerance of the drag polar's agreement with CD0 and CD_alpha at the reference.
POLAR_TOLERANCE = 0.005


def _field_table() -> str:
    """The schema's fields as a reStructuredText table (appended to the module docstring)."""
    rows = []

    def walk(props, prefix):
        for key, spec in props.items():
            path = f"{prefix}{key}"
            if spec.get("type") == "object" and "properties" in spec and key != "coefficients":
                walk(spec["properties"], f"{path}.")
                continue
            units = spec.get("x-units", {})
            unit = " / ".join(dict.fromkeys(u for u in units.values() if u)) or "—"
            default = spec.get("default", "")
            if isinstance(default, float):
                default = f"{default:.6g}" + (f" ({math.degrees(default):.4g}°)" if unit == "rad" else "")
            default = f"(default {'null' if default is None else default})" if "default" in spec else ""
            if key == "coefficients":
                unit, text = "per rad", ("stability derivatives, each a number or a table over flight "
                                         "variables (below): " + ", ".join(spec["properties"]))
            else:
                text = spec.get("description", "")
            text = " ".join(t for t in (text, default) if t).replace("|", "\\|")    # not a substitution
            rows.append((f"``{path}``", unit, text))

    walk(_PROPS, "")
    return _rst_table(("field", "units", "meaning"), rows)


def _rst_table(header, rows) -> str:
    """``rows`` under ``header`` as a reStructuredText simple table."""
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(len(header))]
    rule = "  ".join("=" * w for w in widths)
    line = lambda r: "  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip()
    return "\n".join(["", rule, line(header), rule, *map(line, rows), rule, ""])


def _table_form() -> str:
    """The schema's table form and its variables as reStructuredText (after the field table)."""
    keys = [(f"``table.{key}``", spec.get("description", "")
             + (f" (default {spec['default']})" if "default" in spec else ""))
            for key, spec in _TABLE_SPEC.items()]
    variables = SCHEMA["$defs"]["table_variables"]["x-variables"]
    units = [(f"``{name}``", " / ".join(dict.fromkeys(u for u in spec["x-units"].values() if u)) or "—",
              spec["description"]) for name, spec in variables.items()]
    return ("\nThe table form of a coefficient:\n" + _rst_table(("key", "meaning"), keys)
            + "\nThe variables of ``table.over``:\n" + _rst_table(("variable", "units", "meaning"), units))


__doc__ += _field_table() + _table_form()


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
class TabulatedCoefficient:
    """A coefficient of a data file given as a table over flight variables.

    Parameters
    ----------
    over : tuple of str
        The variables of :data:`TABLE_VARIABLES` the table is over, in its axes' order.
    table : aerotraj.tables.Table
        The table (named by the field, ``coefficients.CL0``).
    """

    over: tuple[str, ...]
    table: Table

    def at(self, flight: Mapping):
        """The coefficient at the flight's variables.

        Parameters
        ----------
        flight : Mapping
            A value (number or CasADi expression) for each variable of :attr:`over`.

        Returns
        -------
        float or casadi expression
        """
        return self.table(*(flight[name] for name in self.over))


def _nested_numbers(value, path: str, origin: str) -> np.ndarray:
    """Nested JSON lists of numbers as a rectangular array, or an error naming the entry."""
    if not isinstance(value, list):
        return np.float64(_number(value, path, origin))
    if not value:
        raise AircraftDataError(origin, path, "an empty list; give one value per breakpoint")
    items = [_nested_numbers(item, f"{path}[{i}]", origin) for i, item in enumerate(value)]
    shapes = [np.shape(item) for item in items]
    if len(set(shapes)) > 1:
        odd = next(i for i, shape in enumerate(shapes) if shape != shapes[0])
        raise AircraftDataError(origin, f"{path}[{odd}]", f"has shape {shapes[odd]} but {path}[0] has "
                                f"{shapes[0]}; every row holds one value per breakpoint")
    return np.array(items)


def _tabulated(entry: Mapping, path: str, origin: str) -> TabulatedCoefficient:
    """A coefficient's ``{"table": {...}}`` form, checked field by field."""
    _check_keys(entry, ("table",), ("table",), path, origin)
    where = f"{path}.table"
    spec = entry["table"]
    _check_keys(spec, tuple(_TABLE_SPEC), ("over", "breakpoints", "values"), where, origin)
    over = spec["over"]
    if not isinstance(over, list) or not 1 <= len(over) <= 4:
        raise AircraftDataError(origin, f"{where}.over", f"expected a list of 1 to 4 of "
                                f"{', '.join(TABLE_VARIABLES)}, got {over!r}")
    for name in over:
        _choice(name, TABLE_VARIABLES, f"{where}.over", origin)
    if len(set(over)) != len(over):
        raise AircraftDataError(origin, f"{where}.over", f"lists a variable twice: {over!r}")
    breakpoints = spec["breakpoints"]
    if not isinstance(breakpoints, list) or len(breakpoints) != len(over):
        raise AircraftDataError(origin, f"{where}.breakpoints", f"expected {len(over)} list(s) of "
                                f"breakpoints, one per variable of over ({', '.join(over)}), got {breakpoints!r}")
    grid = []
    for k, axis in enumerate(breakpoints):
        if not isinstance(axis, list):
            raise AircraftDataError(origin, f"{where}.breakpoints[{k}]", f"expected a list of "
                                    f"breakpoints of {over[k]}, got {axis!r}")
        grid.append([_number(v, f"{where}.breakpoints[{k}][{i}]", origin) for i, v in enumerate(axis)])
    values = _nested_numbers(spec["values"], f"{where}.values", origin)
    shape = tuple(len(axis) for axis in grid)
    if values.shape != shape:
        counts = " x ".join(f"{n} {name}" for n, name in zip(shape, over))
        raise AircraftDataError(origin, f"{where}.values", f"has shape {values.shape} but the "
                                f"breakpoints' is {shape} ({counts}); values[i][j] belongs to "
                                "(breakpoints[0][i], breakpoints[1][j])")
    method = _choice(spec.get("method", _TABLE_SPEC["method"]["default"]),
                     tuple(_TABLE_SPEC["method"]["enum"]), f"{where}.method", origin)
    extrapolate = _choice(spec.get("extrapolate", _TABLE_SPEC["extrapolate"]["default"]),
                          tuple(_TABLE_SPEC["extrapolate"]["enum"]), f"{where}.extrapolate", origin)
    try:
        table = Table(path, grid, values, method=method, extrapolate=extrapolate)
    except TableError as err:      # the order or the count of breakpoints (the rest is checked)
        raise AircraftDataError(origin, f"{where}.breakpoints", str(err)) from None
    return TabulatedCoefficient(tuple(over), table)


def _coefficient(value, path: str, origin: str):
    """A coefficient: a number, or a table (a file's mapping or a TabulatedCoefficient)."""
    if isinstance(value, TabulatedCoefficient):
        return value
    if isinstance(value, Mapping):
        return _tabulated(value, path, origin)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise AircraftDataError(origin, path, f"expected a number or a table "
                                '({"table": {"over": [...], "breakpoints": [...], "values": [...]}}), '
                                f"got {value!r}")
    return _number(value, path, origin)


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

    alpha_min: float = _LIMIT_SPEC["alpha_min"]["default"]
    alpha_max: float = _LIMIT_SPEC["alpha_max"]["default"]
    de_max: float = _LIMIT_SPEC["de_max"]["default"]
    da_max: float = _LIMIT_SPEC["da_max"]["default"]
    dr_max: float = _LIMIT_SPEC["dr_max"]["default"]
    T_max: float | None = _LIMIT_SPEC["T_max"]["default"]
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


_LIMIT_KEYS = tuple(_LIMIT_SPEC)
assert _LIMIT_KEYS == tuple(f.name for f in dataclasses.fields(Limits) if f.name != "origin")


@dataclasses.dataclass(frozen=True)
class Performance:
    """Performance data of an aircraft file (the optional ``performance`` section).

    Parameters
    ----------
    CD0, k : float or None
        Parabolic drag polar ``CD = CD0 + k CL²``; both None when the file has none.
    T_max : float, TabulatedCoefficient or None
        Largest thrust control T at the reference density [lbf or N], or a table of the
        largest thrust control over ``mach`` and/or ``h``; None: no thrust-available data.
    density_exponent : float
        Density lapse m of the thrust available, ``T <= T_max (ρ/ρ_ref)^m``
        (:meth:`AircraftData.thrust_available`); 0 for a table over ``h``, which holds
        the lapse itself.
    """

    CD0: float | None = None
    k: float | None = None
    T_max: float | TabulatedCoefficient | None = None
    density_exponent: float = _PERF_SPEC["thrust_available"]["properties"]["density_exponent"]["default"]

    def drag_coefficient(self, CL):
        """``CD = CD0 + k CL²`` of the polar.

        Parameters
        ----------
        CL : float or array_like
            Lift coefficient.

        Returns
        -------
        float or numpy.ndarray
        """
        if self.k is None:
            raise AircraftDataError("<Performance>", "performance.drag_polar",
                                    "this aircraft file has no drag polar; add one to use it")
        return self.CD0 + self.k * CL * CL


def _inertia_rotated(Ixx, Iyy, Izz, Ixz, angle):
    """The (Ixx, Iyy, Izz, Ixz) of the tensor ``[[Ixx,0,-Ixz],[0,Iyy,0],[-Ixz,0,Izz]]`` in
    axes turned by ``angle`` about y: ``I' = R I Rᵀ``, ``R = [[c,0,s],[0,1,0],[-s,0,c]]``."""
    c, s = math.cos(angle), math.sin(angle)
    Ixx_ = Ixx * c * c + Izz * s * s - 2.0 * Ixz * s * c
    Izz_ = Ixx * s * s + Izz * c * c + 2.0 * Ixz * s * c
    Ixz_ = (Ixx - Izz) * s * c + Ixz * (c * c - s * s)
    return Ixx_, Iyy, Izz_, Ixz_


def inertia_in_stability_axes(Ixx: float, Iyy: float, Izz: float, Ixz: float,
                              alpha: float) -> tuple[float, float, float, float]:
    """Rotate body-axis inertias into the stability axes of a flight at angle of attack α.

    The stability axes are the body axes turned by α about y (Phillips 7.1: the
    velocity ``(V cos α, 0, V sin α)`` in body axes is ``(V, 0, 0)`` in stability axes), so
    vectors transform by ``R = [[cos α, 0, sin α], [0, 1, 0], [−sin α, 0, cos α]]`` and the
    tensor by ``I_s = R I_b Rᵀ``::

        Ixx_s = Ixx cos²α + Izz sin²α − 2 Ixz sin α cos α
        Izz_s = Ixx sin²α + Izz cos²α + 2 Ixz sin α cos α
        Ixz_s = (Ixx − Izz) sin α cos α + Ixz (cos²α − sin²α)      Iyy_s = Iyy

    with Phillips's sign (the tensor holds −Ixz, 7.2.20). An aircraft data file wants
    its inertias in the stability axes of its reference flight.

    Parameters
    ----------
    Ixx, Iyy, Izz, Ixz : float
        Moments and product of inertia in the body axes [slug ft² or kg m²].
    alpha : float
        Angle of attack of the body x axis in the reference flight [rad].

    Returns
    -------
    tuple of float
        ``(Ixx, Iyy, Izz, Ixz)`` in the stability axes.

    Examples
    --------
    >>> Ixx, Iyy, Izz, Ixz = inertia_in_stability_axes(1000.0, 3000.0, 3500.0, 0.0, 0.1)
    >>> round(Ixx + Izz, 9) == 4500.0          # the trace is invariant
    True
    """
    return _inertia_rotated(*(float(v) for v in (Ixx, Iyy, Izz, Ixz, alpha)))


def inertia_in_body_axes(Ixx: float, Iyy: float, Izz: float, Ixz: float,
                         alpha: float) -> tuple[float, float, float, float]:
    """Rotate stability-axis inertias back into body axes at angle of attack α.

    The inverse of :func:`inertia_in_stability_axes`: ``I_b = Rᵀ I_s R``, i.e. the same
    rotation by −α.

    Parameters
    ----------
    Ixx, Iyy, Izz, Ixz : float
        Moments and product of inertia in the stability axes [slug ft² or kg m²].
    alpha : float
        Angle of attack of the body x axis [rad].

    Returns
    -------
    tuple of float
        ``(Ixx, Iyy, Izz, Ixz)`` in the body axes.
    """
    return _inertia_rotated(*(float(v) for v in (Ixx, Iyy, Izz, Ixz)), -float(alpha))


def _principal_moments(Ixx, Iyy, Izz, Ixz):
    """Eigenvalues of the tensor: Iyy and those of the xz block."""
    mean, half = 0.5 * (Ixx + Izz), math.hypot(0.5 * (Ixx - Izz), Ixz)
    return mean - half, Iyy, mean + half


def _check_triangle(origin, Ixx, Iyy, Izz, Ixz):
    """Reject principal moments breaking I_i <= I_j + I_k (a rigid body's second moments)."""
    moments = _principal_moments(Ixx, Iyy, Izz, Ixz)
    names = ("Ixx", "Iyy", "Izz") if Ixz == 0.0 else ("I1 (xz plane)", "Iyy", "I3 (xz plane)")
    for i, name in enumerate(names):
        others = sum(moments) - moments[i]
        if moments[i] > others * (1.0 + 1e-12):
            rest = " + ".join(n for j, n in enumerate(names) if j != i)
            field = "mass.Iyy" if name == "Iyy" else ("mass." + name if Ixz == 0.0 else "mass")
            raise AircraftDataError(
                origin, field, f"inertias violate the triangle inequality of a rigid body: "
                f"{name} = {moments[i]:g} > {rest} = {others:g} (principal moments "
                f"{', '.join(f'{m:g}' for m in moments)}); no mass distribution has these "
                f"moments — check for a typo or swapped axes")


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
    coefficients : Mapping[str, float or TabulatedCoefficient]
        Stability derivatives (per rad); keys from :data:`COEFFICIENT_NAMES`; each a
        number or a table (a file's ``{"table": ...}`` mapping or a
        :class:`TabulatedCoefficient`). Stored as a read-only mapping of *all* the names,
        missing ones 0.0.
    sideslip : {"experimental", "analytic"}
        beta = asin(v/V), or beta = atan(v/u).
    limits : Limits
        Trim and optimisation bounds; defaults as documented in :class:`Limits`.
    performance : Performance
        Drag polar and thrust available (optional section; empty by default). The polar
        must agree with CD0 and CD_alpha at the reference (module notes).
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
    sideslip: str = _PROPS["sideslip"]["default"]
    limits: Limits = Limits()
    performance: Performance = Performance()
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
        _check_triangle(origin, self.Ixx, self.Iyy, self.Izz, self.Ixz)
        _check_keys(self.coefficients, COEFFICIENT_NAMES, (), "coefficients", origin)
        coefficients = {name: _coefficient(self.coefficients.get(name, _COEFFICIENT_SPEC[name]["default"]),
                                           f"coefficients.{name}", origin) for name in COEFFICIENT_NAMES}
        object.__setattr__(self, "coefficients", types.MappingProxyType(coefficients))
        if not isinstance(self.limits, Limits):
            raise AircraftDataError(origin, "limits", f"expected a Limits, got {self.limits!r}")
        if not isinstance(self.performance, Performance):
            raise AircraftDataError(origin, "performance",
                                    f"expected a Performance, got {self.performance!r}")
        _check_thrust_table(self.performance, origin)
        self._check_polar()

    def _check_polar(self):
        """The polar along the static lift line must give CD and its α-slope at α = 0.

        The line is ``CL = CL0 + CL_alpha α``, the drag ``CD0 + CD_alpha α + CD_alpha2 α²``,
        each coefficient at the reference flight (tables evaluated there); with numbers
        the conditions are ``CD0_polar + k CL0² = CD0`` and ``2 k CL0 CL_alpha = CD_alpha``.
        """
        perf = self.performance
        if perf.k is None:
            return
        CL, CL_slope, CD, CD_slope = self._reference_line()
        for name, polar, derivative in (("CD0", perf.CD0 + perf.k * CL**2, CD),
                                        ("CD_alpha", 2.0 * perf.k * CL * CL_slope, CD_slope)):
            if abs(polar - derivative) > POLAR_TOLERANCE * max(abs(derivative), 1e-3):
                k = CD_slope / (2.0 * CL * CL_slope) if CL * CL_slope else math.nan
                raise AircraftDataError(
                    self.origin, "performance.drag_polar",
                    f"inconsistent with the derivatives at the reference flight: the polar gives "
                    f"{name} = {polar:.6g} along CL = CL0 + CL_alpha α, the coefficients "
                    f"{name} = {derivative:.6g} (tolerance {POLAR_TOLERANCE:.1%}); the polar "
                    f"matching them is k = {k:.6g}, CD0 = {CD - k * CL ** 2:.6g}")

    def _reference_line(self) -> tuple[float, float, float, float]:
        """CL, dCL/dα, CD, dCD/dα of the static lift line at α = 0 of the reference flight."""
        alpha = ca.SX.sym("alpha")
        flight = {name: 0.0 for name in TABLE_VARIABLES}
        flight.update(alpha=alpha, h=self.h)
        c = self.coefficients
        if any(isinstance(v, TabulatedCoefficient) and "mach" in v.over for v in c.values()):
            try:
                flight["mach"] = self.V / atmosphere.standard_atmosphere(self.h, self.units).a
            except ValueError as err:
                raise AircraftDataError(self.origin, "reference.h", f"a table over mach needs the "
                                        f"reference altitude in the US 1976 atmosphere: {err}") from None
        value = {name: v.at(flight) if isinstance(v, TabulatedCoefficient) else v for name, v in c.items()}
        CL = value["CL0"] + value["CL_alpha"] * alpha
        CD = value["CD0"] + value["CD_alpha"] * alpha + value["CD_alpha2"] * alpha**2
        line = ca.Function("line", [alpha], [CL, ca.jacobian(CL, alpha), CD, ca.jacobian(CD, alpha)])
        return tuple(float(v) for v in line(0.0))

    def thrust_available(self, rho, flight: Mapping | None = None):
        """Largest thrust control [lbf or N] at density ρ and the flight; inf without data.

        A number ``T_max`` gives ``T_max (ρ/ρ_ref)^m`` (ρ_ref the file's ``reference.rho``,
        T_max and m ``performance.thrust_available``); a table gives
        ``T_max(mach, h) (ρ/ρ_ref)^m``, m = 0 unless the file gives it, with
        ``mach = V / a(h)`` in the US Standard Atmosphere 1976. The thrust force is then
        at most this times ``(V/V_ref)^speed_exponent``.

        Parameters
        ----------
        rho : float or casadi expression
            Air density [slug/ft³ or kg/m³].
        flight : Mapping, optional
            ``{"V": airspeed, "h": altitude}`` (numbers or CasADi expressions, the file's
            units); needed when ``T_max`` is a table.

        Returns
        -------
        float or casadi expression

        Raises
        ------
        ValueError
            ``T_max`` is a table and ``flight`` does not give V and h.
        """
        perf = self.performance
        if perf.T_max is None:
            return math.inf
        lapse = (rho / self.rho) ** perf.density_exponent if perf.density_exponent else 1.0
        if not isinstance(perf.T_max, TabulatedCoefficient):
            return perf.T_max * lapse
        if flight is None or not {"V", "h"} <= set(flight):
            raise ValueError(f"flight must give 'V' and 'h' ({self.origin}: performance.thrust_available"
                             f".T_max is a table over {', '.join(perf.T_max.over)}): "
                             "thrust_available(rho, {'V': V, 'h': h})")
        h = flight["h"]
        mach = flight["V"] / atmosphere.standard_atmosphere(h, self.units, smooth=True).a
        return perf.T_max.at({"mach": mach, "h": h}) * lapse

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
        fields["performance"] = _performance(data.get("performance", {}), origin)
        return cls(**fields, origin=origin)


def _performance(section, origin: str) -> Performance:
    """The ``performance`` section, checked against the schema's keys and rules."""
    _check_keys(section, tuple(_PERF_SPEC), (), "performance", origin)
    values = {}
    for part, spec in _PERF_SPEC.items():
        if part not in section:
            continue
        keys = tuple(spec["properties"])
        _check_keys(section[part], keys, spec["required"], f"performance.{part}", origin)
        for key, rule in spec["properties"].items():
            path = f"performance.{part}.{key}"
            given = section[part].get(key, rule.get("default"))
            if key == "T_max" and isinstance(given, Mapping):
                values[key] = _tabulated(given, path, origin)
                continue
            rule = next((r for r in rule.get("anyOf", ()) if r.get("type") == "number"), rule)
            value = _number(given, path, origin)
            if "exclusiveMinimum" in rule and not value > rule["exclusiveMinimum"]:
                raise AircraftDataError(origin, path, f"must be > {rule['exclusiveMinimum']:g}, got {value:g}")
            if "minimum" in rule and not value >= rule["minimum"]:
                raise AircraftDataError(origin, path, f"must be >= {rule['minimum']:g}, got {value:g}")
            values[key] = value
    thrust = section.get("thrust_available", {})
    if isinstance(values.get("T_max"), TabulatedCoefficient) and "density_exponent" not in thrust:
        values["density_exponent"] = 0.0        # the table is the thrust available itself
    return Performance(**values)


#: The flight variables a table of the thrust available may be over (trim and the envelope know V and h).
THRUST_TABLE_VARIABLES = ("mach", "h")


def _check_thrust_table(perf: Performance, origin: str) -> None:
    """A tabulated ``performance.thrust_available.T_max``: over mach and h only, lapsed at most once."""
    table = perf.T_max
    path = "performance.thrust_available"
    if table is None or not isinstance(table, TabulatedCoefficient):
        if table is not None:
            T_max = _number(table, f"{path}.T_max", origin)
            if T_max <= 0.0:
                raise AircraftDataError(origin, f"{path}.T_max", f"must be > 0, got {T_max:g}")
        return
    odd = [name for name in table.over if name not in THRUST_TABLE_VARIABLES]
    if odd:
        raise AircraftDataError(origin, f"{path}.T_max.table.over", f"a thrust table may be over "
                                f"{' and '.join(THRUST_TABLE_VARIABLES)} only, got {', '.join(odd)}; "
                                "tabulate the largest thrust over Mach number and altitude")
    if "h" in table.over and perf.density_exponent != 0.0:
        raise AircraftDataError(origin, f"{path}.density_exponent", f"is {perf.density_exponent:g} but "
                                "the table of T_max is over h, so it already holds the altitude lapse; "
                                "remove density_exponent (or give 0)")
    low = float(np.min(table.table.values))
    if low <= 0.0:
        raise AircraftDataError(origin, f"{path}.T_max.table.values", f"must be > 0 everywhere, got "
                                f"{low:g}; the largest thrust of an engine is positive")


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


def builtin_aircraft() -> tuple[str, ...]:
    """Names of the aircraft data files shipped with aerotraj, e.g. ``("navion",)``."""
    return tuple(sorted(entry.name[:-len(".json")] for entry in _builtin_dir().iterdir()
                        if entry.name.endswith(".json") and entry != SCHEMA_PATH))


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
