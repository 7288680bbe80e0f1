"""The `Trajectory` result type, shared by `simulate` and `ocp`.

A trajectory is a set of named signals sampled on a strictly monotonic grid of one
independent variable (time ``t`` [s], or range ``x_f`` [ft] when the equations are
written with range as the independent variable, Phillips eq. 7.3.37). It knows the unit
and description of every signal, reads values at any point inside its range, writes
and reads CSV and JSON exactly, and plots itself: a result is an object, not a tuple.

Trajectories are immutable: the arrays are stored read-only and derived signals are
added by `Trajectory.with_signals`, which returns a new object.
"""

import csv
import difflib
import io
import json
import re
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from aerotraj.files import atomic_path
from aerotraj.units import convert, UnitError

__all__ = ["Trajectory"]


def _readonly(values, name, n):
    """Return `values` as a new read-only 1-D float array of length `n`."""
    if isinstance(values, (list, tuple)) and any(v is None for v in values):
        i = next(i for i, v in enumerate(values) if v is None)
        raise ValueError(f"{name}[{i}] is None, not a number (a missing value is not read as NaN; "
                         f"give float('nan') explicitly)")
    arr = np.array(values, dtype=float)
    if arr.ndim != 1 or (n is not None and arr.shape[0] != n):
        want = "a 1-D array" if n is None else f"a 1-D array of {n} values like grid"
        raise ValueError(f"{name} must be {want}, got shape {arr.shape}")
    arr.flags.writeable = False
    return arr


def _strict_direction(values):
    """+1 if `values` strictly increase, -1 if they strictly decrease, else 0."""
    if values.size < 2:
        return 1
    steps = np.diff(values)
    if np.all(steps > 0):
        return 1
    if np.all(steps < 0):
        return -1
    return 0


def _jsonable(obj, where):
    """Copy `obj` into plain JSON types (numpy scalars and arrays become floats/lists)."""
    if isinstance(obj, np.ndarray):
        return _jsonable(obj.tolist(), where)
    if isinstance(obj, np.generic):
        return obj.item()
    if obj is None or isinstance(obj, (str, bool, int, float)):
        return obj
    if isinstance(obj, Mapping):
        out = {}
        for key, val in obj.items():
            if not isinstance(key, str):
                raise TypeError(f"{where} has a non-string key {key!r}; JSON keys are strings")
            out[key] = _jsonable(val, f"{where}[{key!r}]")
        return out
    if isinstance(obj, (list, tuple)):
        return [_jsonable(val, f"{where}[{i}]") for i, val in enumerate(obj)]
    raise TypeError(f"{where} of type {type(obj).__name__} is not JSON-serialisable")


def _csv_row(fields):
    """Format one CSV row (quoted where needed) without a line terminator."""
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="").writerow(fields)
    return buffer.getvalue()


def _parse_csv_row(line):
    """Parse one CSV row."""
    return next(csv.reader([line]))


_CSV_UNITS = "# units: "
_CSV_DESCRIPTIONS = "# descriptions: "
_CSV_META = "# meta: "
_CSV_ROWS = "# rows: "
_CSV_END = "# end"
# A value as `to_csv` (format ".17g") or a spreadsheet writes it: a decimal number, or
# nan/inf. What float() would also take (spaces, "1_000", "infinity") is refused.
_CSV_NUMBER = re.compile(r"[-+]?(?:(?:\d+\.?\d*|\.\d+)(?:e[-+]?\d+)?|nan|inf)", re.IGNORECASE)


def _read_text(path):
    """The text of `path` as lines, or a ValueError naming the file and the bad line."""
    raw = open(path, "rb").read()
    try:
        return raw.decode("utf-8").split("\n")
    except UnicodeDecodeError as err:
        line = raw[:err.start].count(b"\n") + 1
        raise ValueError(f"{path}, line {line}: not UTF-8 text (byte {raw[err.start]:#04x} at "
                         f"offset {err.start}); is this a trajectory file?") from None


def _json_line(path, number, line, prefix, what):
    """Parse the JSON object after `prefix` in a comment row, naming the file and line."""
    try:
        value = json.loads(line[len(prefix):])
    except json.JSONDecodeError as err:
        raise ValueError(f"{path}, line {number}: malformed {what} JSON ({err.msg} at "
                         f"column {err.colno + len(prefix)})") from None
    if not isinstance(value, dict):
        raise ValueError(f"{path}, line {number}: {what} must be a JSON object, got "
                         f"{type(value).__name__}")
    return value


def _json_signal(values, where):
    """A list of JSON numbers as floats; null, text, booleans or nesting are refused."""
    if not isinstance(values, list):
        raise ValueError(f"{where} must be a list of numbers, got {type(values).__name__}")
    for i, x in enumerate(values):
        if isinstance(x, bool) or not isinstance(x, (int, float)):
            raise ValueError(f"{where}[{i}] is {json.dumps(x)}, not a number (a missing "
                             f"value is not read as NaN; write NaN explicitly)")
    return values


class Trajectory:
    """Named signals sampled on a grid of one independent variable.

    Parameters
    ----------
    independent : str
        Name of the independent variable, e.g. ``"t"`` [s] or ``"x_f"`` [ft].
    grid : array_like, shape (n,)
        Finite, strictly monotonic (increasing or decreasing) values of the independent
        variable, ``n >= 1``.
    signals : mapping of str to array_like, shape (n,)
        Sampled signals by name, e.g. ``{"theta": ..., "u": ...}``. Must not contain
        `independent` (it is `grid`, and is readable as ``traj[independent]``).
    units : mapping of str to str, optional
        Unit string of each signal or of the independent variable (e.g. ``"ft/s"``,
        ``"rad"``); names not given get ``""``. Units in `aerotraj.units.UNITS` can be
        converted for display by `plot`.
    descriptions : mapping of str to str, optional
        Human-readable description of each signal (used as axis label); default ``""``.
    meta : mapping, optional
        Free information about how the trajectory was made: solver status and
        statistics, the event that stopped a run (``meta["stop"]``), and so on. It must
        be JSON-serialisable (numpy scalars and arrays allowed) to write `to_json`.
    interpolant : callable, optional
        ``interpolant(s) -> dict[name, value]`` giving signals at a value ``s`` of the
        independent variable inside the grid range, e.g. the collocation polynomial of
        an optimal-control solution or the dense output of an integrator. Used by
        `at`; signals it does not return are interpolated linearly. It is not written
        to files.

    Raises
    ------
    ValueError
        If `grid` is not finite and strictly monotonic, a signal's length differs from
        the grid's (the message names the signal), or `units`/`descriptions` name an
        unknown signal.
    TypeError
        If a name, unit or description is not a string, or `interpolant` is not callable.

    Examples
    --------
    >>> traj = Trajectory("t", [0.0, 1.0, 2.0], {"x_f": [0.0, 10.0, 20.0]},
    ...                   units={"t": "s", "x_f": "ft"})
    >>> traj.final["x_f"], traj.units["x_f"]
    (20.0, 'ft')
    >>> traj.at(1.5)["x_f"]
    15.0
    """

    def __init__(self, independent, grid, signals, units=None, descriptions=None,
                 meta=None, interpolant=None):
        if not isinstance(independent, str) or not independent:
            raise TypeError(f"independent must be a non-empty str, got {independent!r}")
        grid = _readonly(grid, "grid", None)
        if grid.size == 0:
            raise ValueError("grid must hold at least one point, got an empty array")
        if not np.all(np.isfinite(grid)):
            raise ValueError("grid must be finite, got NaN or infinite values")
        if _strict_direction(grid) == 0:
            steps = np.diff(grid)
            bad = int(np.flatnonzero(steps * np.sign(steps[0]) <= 0)[0])
            raise ValueError(
                f"grid must be strictly monotonic (increasing or decreasing); "
                f"grid[{bad}] = {float(grid[bad])!r} and "
                f"grid[{bad + 1}] = {float(grid[bad + 1])!r} "
                f"break the order"
            )
        if interpolant is not None and not callable(interpolant):
            raise TypeError(f"interpolant must be callable or None, got {interpolant!r}")

        data = {independent: grid}
        for name, values in dict(signals).items():
            if not isinstance(name, str) or not name:
                raise TypeError(f"signal names must be non-empty str, got {name!r}")
            if name == independent:
                raise ValueError(
                    f"signals must not contain the independent variable {name!r}; "
                    f"it is given by grid"
                )
            data[name] = _readonly(values, f"signal {name!r}", grid.size)

        self._independent = independent
        self._data = data
        self._names = tuple(data)
        self._units = MappingProxyType(self._labels(units, "units"))
        self._descriptions = MappingProxyType(self._labels(descriptions, "descriptions"))
        self._meta = MappingProxyType(dict(meta or {}))
        self._interpolant = interpolant

    @classmethod
    def _checked(cls, independent, data, units, descriptions, meta, interpolant) -> "Trajectory":
        """A trajectory from arrays its producer has already checked, without copies.

        For producers inside aerotraj (``simulate``) whose arrays are new, finite, one
        length and on a strictly monotonic grid: ``data`` maps every name, the
        independent variable first, to a float array (made read-only here, not copied);
        ``units`` and ``descriptions`` are read-only mappings of every name.
        """
        for values in data.values():
            values.flags.writeable = False
        traj = cls.__new__(cls)
        traj._independent, traj._data, traj._names = independent, data, tuple(data)
        traj._units, traj._descriptions = units, descriptions
        traj._meta, traj._interpolant = MappingProxyType(dict(meta)), interpolant
        return traj

    def _labels(self, given, argument):
        """Complete mapping name -> str from the partial mapping `given`."""
        given = dict(given or {})
        for name, text in given.items():
            if name not in self._data:
                raise ValueError(
                    f"{argument} names {name!r}, which is not a signal; "
                    f"signals: {', '.join(self._names)}"
                )
            if not isinstance(text, str):
                raise TypeError(f"{argument}[{name!r}] must be a str, got {text!r}")
        return {name: given.get(name, "") for name in self._names}

    # ------------------------------------------------------------------ access
    @property
    def independent(self):
        """str: Name of the independent variable."""
        return self._independent

    @property
    def grid(self):
        """ndarray: The (read-only) values of the independent variable."""
        return self._data[self._independent]

    @property
    def names(self):
        """tuple of str: All signal names, the independent variable first."""
        return self._names

    @property
    def units(self):
        """Mapping: Unit string of every name (``""`` where none was given)."""
        return self._units

    @property
    def descriptions(self):
        """Mapping: Description of every name (``""`` where none was given)."""
        return self._descriptions

    @property
    def meta(self):
        """Mapping: Free information (solver status, stop event, ...), read-only view."""
        return self._meta

    def __len__(self):
        """Number of grid points."""
        return self.grid.size

    def __contains__(self, name):
        return name in self._data

    def __getitem__(self, name):
        """The read-only array of signal `name` (the independent variable included).

        Raises
        ------
        KeyError
            If there is no such signal; the message lists close matches and all names.
        TypeError
            If `name` is not a str (signals are indexed by name, not position).
        """
        if not isinstance(name, str):
            raise TypeError(
                f"signals are indexed by name (str), got {type(name).__name__} {name!r}; "
                f"names: {', '.join(self._names)}"
            )
        try:
            return self._data[name]
        except KeyError:
            raise KeyError(self._unknown(name)) from None

    def _unknown(self, name):
        """Message for an unknown signal `name`."""
        close = difflib.get_close_matches(name, self._names, n=3)
        hint = f" (did you mean {' or '.join(map(repr, close))}?)" if close else ""
        return (f"no signal {name!r} in this trajectory{hint}; "
                f"available: {', '.join(self._names)}")

    def check_signal(self, name, argument="name"):
        """Raise a helpful KeyError if `name`, given as the argument `argument`, is not a signal.

        Parameters
        ----------
        name : str
            The signal name to check.
        argument : str
            The caller's argument that gave it, named in the message.

        Raises
        ------
        KeyError
            If there is no such signal; the message names `argument`, close matches and
            all signals.
        """
        if name not in self._data:
            raise KeyError(f"{argument}: {self._unknown(name)}")

    @property
    def initial(self):
        """dict: Value of every signal at the first grid point."""
        return {name: float(arr[0]) for name, arr in self._data.items()}

    @property
    def final(self):
        """dict: Value of every signal at the last grid point."""
        return {name: float(arr[-1]) for name, arr in self._data.items()}

    def at(self, value, along=None):
        """Values of all signals where the independent variable (or `along`) is `value`.

        Parameters
        ----------
        value : float
            Value of the independent variable, or of signal `along`, in its unit.
        along : str, optional
            Name of a strictly monotonic signal to locate the point by, e.g.
            ``at(300.0, along="x_f")`` for the state at a range of 300 ft. Default: the
            independent variable.

        Returns
        -------
        dict of str to float
            Every signal at that point; the locating signal equals `value` exactly.
            With `along` None (or the independent variable) and an `interpolant` given
            at construction, the signals it returns come from it; all others (and
            every signal when `along` names another signal) are interpolated linearly
            between grid points.

        Raises
        ------
        ValueError
            If `value` lies outside the range covered by the locating signal (nothing
            is extrapolated or clipped), or `along` is not strictly monotonic.
        KeyError
            If `along` is not a signal.
        """
        value = float(value)
        name = self._independent if along is None else along
        self.check_signal(name, "along")
        key = self._data[name]
        if _strict_direction(key) == 0:
            raise ValueError(
                f"signal {name!r} is not strictly monotonic, so at(..., along={name!r}) "
                f"is ambiguous; locate the point by a monotonic signal or by "
                f"{self._independent!r}"
            )
        low, high = float(key.min()), float(key.max())
        if not low <= value <= high:
            unit = f" {self._units[name]}" if self._units[name] else ""
            raise ValueError(
                f"{name} = {value!r} is outside the range covered by this trajectory: "
                f"{name} from {low!r} to {high!r}{unit}"
            )
        out = self._linear(key, value)
        if name == self._independent and self._interpolant is not None:
            out.update(self._from_interpolant(value))
        out[name] = value
        return out

    def _linear(self, key, value):
        """Linear interpolation of every signal where monotonic array `key` is `value`."""
        if key.size == 1:
            return {name: float(arr[0]) for name, arr in self._data.items()}
        ascending = key if key[-1] > key[0] else key[::-1]
        i = int(np.clip(np.searchsorted(ascending, value, side="right") - 1,
                        0, key.size - 2))
        w = (value - ascending[i]) / (ascending[i + 1] - ascending[i])
        if ascending is not key:  # map the segment back onto the original order
            i, w = key.size - 2 - i, 1.0 - w
        return {name: float((1.0 - w) * arr[i] + w * arr[i + 1])
                for name, arr in self._data.items()}

    def _from_interpolant(self, value):
        """Signals returned by the interpolant at `value`, checked and as floats."""
        result = {}
        for name, val in dict(self._interpolant(value)).items():
            if name not in self._data:
                raise ValueError(
                    f"the trajectory's interpolant returned {name!r}, which is not a "
                    f"signal; signals: {', '.join(self._names)}"
                )
            try:
                result[name] = float(np.asarray(val, dtype=float).reshape(()))
            except (TypeError, ValueError) as err:
                raise ValueError(
                    f"the trajectory's interpolant returned {val!r} for {name!r}; "
                    f"expected one number"
                ) from err
        return result

    def with_signals(self, *, units=None, descriptions=None, **arrays):
        """A new trajectory with extra (derived) signals on the same grid.

        Parameters
        ----------
        units, descriptions : mapping of str to str, optional
            Units and descriptions of the new signals.
        **arrays : array_like, shape (n,)
            New signals by name, e.g. ``with_signals(V=np.hypot(traj["u"], traj["w"]),
            units={"V": "ft/s"})``.

        Returns
        -------
        Trajectory
            This trajectory's signals, units, descriptions, meta and interpolant plus
            the new signals (which `at` interpolates linearly). `self` is unchanged.

        Raises
        ------
        ValueError
            If a new name is already a signal, `units`/`descriptions` name a signal
            that is not new, or an array's length differs from the grid's.
        """
        for name in arrays:
            if name in self._data:
                raise ValueError(f"signal {name!r} already exists; trajectories are "
                                 f"immutable, give the derived signal a new name")
        for argument, given in (("units", units), ("descriptions", descriptions)):
            for name in dict(given or {}):
                if name not in arrays:
                    raise ValueError(f"{argument} names {name!r}, which is not one of "
                                     f"the new signals {', '.join(arrays) or '(none)'}")
        signals = {n: a for n, a in self._data.items() if n != self._independent}
        return type(self)(
            self._independent, self.grid, {**signals, **arrays},
            units={**self._units, **dict(units or {})},
            descriptions={**self._descriptions, **dict(descriptions or {})},
            meta=self._meta, interpolant=self._interpolant,
        )

    # ------------------------------------------------------------------ files
    def to_dict(self):
        """The trajectory as a JSON-ready dict (the interpolant is not included).

        Returns
        -------
        dict
            Keys ``independent`` (str), ``grid`` (list of float), ``signals`` (name ->
            list of float, the independent variable excluded), ``units`` and
            ``descriptions`` (name -> str, every name) and ``meta`` (plain JSON types:
            numpy scalars become numbers, arrays and tuples become lists).

        Raises
        ------
        TypeError
            If `meta` holds something JSON cannot represent (the message names it).
        """
        return {
            "independent": self._independent,
            "grid": self.grid.tolist(),
            "signals": {n: a.tolist() for n, a in self._data.items()
                        if n != self._independent},
            "units": dict(self._units),
            "descriptions": dict(self._descriptions),
            "meta": _jsonable(dict(self._meta), "meta"),
        }

    @classmethod
    def from_dict(cls, data):
        """Build a trajectory from the dict written by `to_dict`.

        Parameters
        ----------
        data : mapping
            With keys ``independent``, ``grid``, ``signals`` and optionally ``units``,
            ``descriptions``, ``meta``.

        Returns
        -------
        Trajectory

        Raises
        ------
        ValueError
            If `data` is not a dict, a required key is missing, a grid or signal value
            is not a number (``null`` is refused, not read as NaN), or the contents are
            invalid as in the constructor.
        """
        if not isinstance(data, Mapping):
            raise ValueError(f"trajectory data must be a JSON object (dict), got "
                             f"{type(data).__name__}")
        missing = [k for k in ("independent", "grid", "signals") if k not in data]
        if missing:
            raise ValueError(f"trajectory data lacks {', '.join(missing)}; "
                             f"found keys: {', '.join(map(str, data))}")
        signals = data["signals"]
        if not isinstance(signals, Mapping):
            raise ValueError(f"trajectory data 'signals' must map names to lists of numbers, "
                             f"got {type(signals).__name__}")
        for key in ("units", "descriptions", "meta"):
            if data.get(key) is not None and not isinstance(data[key], Mapping):
                raise ValueError(f"trajectory data {key!r} must be an object (dict), got "
                                 f"{type(data[key]).__name__}")
        grid = _json_signal(data["grid"], "grid")
        signals = {name: _json_signal(values, f"signals[{name!r}]")
                   for name, values in signals.items()}
        return cls(data["independent"], grid, signals,
                   units=data.get("units"), descriptions=data.get("descriptions"),
                   meta=data.get("meta"))

    def to_json(self, path):
        """Write the trajectory to a JSON file (see `to_dict`); `from_json` reads it.

        Floats are written with full precision, so the round trip is exact; non-finite
        signal values are written as ``NaN``/``Infinity`` (Python's JSON extension).

        Parameters
        ----------
        path : str or path-like
            File to write, atomically (:func:`aerotraj.files.atomic_path`): an
            interrupted write leaves the previous file as it was.

        Raises
        ------
        TypeError
            If `meta` is not JSON-serialisable.
        aerotraj.files.FileWriteError
            If the file cannot be written (the message names the path).
        """
        data = self.to_dict()
        text = json.dumps(data)
        with atomic_path(path) as tmp:
            tmp.write_text(text, encoding="utf-8")

    @classmethod
    def from_json(cls, path):
        """Read a trajectory written by `to_json`.

        Parameters
        ----------
        path : str or path-like
            JSON file.

        Returns
        -------
        Trajectory
            Equal to the one written, without its interpolant.

        Raises
        ------
        ValueError
            If the file is not UTF-8, not complete JSON (e.g. cut short), or not a
            trajectory (see `from_dict`); the message names the file and the line.
        """
        text = "\n".join(_read_text(path))
        try:
            data = json.loads(text)
        except json.JSONDecodeError as err:
            raise ValueError(f"{path}, line {err.lineno}: not a complete JSON trajectory "
                             f"({err.msg} at column {err.colno}); was the file cut short?"
                             ) from None
        try:
            return cls.from_dict(data)
        except (TypeError, ValueError) as err:
            raise ValueError(f"{path}: {err}") from None

    def to_csv(self, path):
        """Write the trajectory to a CSV file; `read_csv` reads it back exactly.

        The first row holds the names (the independent variable first), the second,
        a comment row ``# units: ...``, the units in the same order; two more comment
        rows hold the descriptions and meta as JSON, and ``# rows: N`` the number of
        data rows. Values are written with 17 significant digits (``%.17g``), enough to
        round-trip every float. The last line is ``# end``: a file cut short (at a line
        boundary or inside a number) lacks it, and `read_csv` refuses it instead of
        reading a shorter flight. Readers that skip ``#`` comments
        (``pandas.read_csv(path, comment="#")``,
        ``numpy.genfromtxt(path, delimiter=",", names=True)``) read the table.

        Parameters
        ----------
        path : str or path-like
            File to write, atomically (:func:`aerotraj.files.atomic_path`): an
            interrupted write leaves the previous file as it was.

        Raises
        ------
        TypeError
            If `meta` is not JSON-serialisable.
        aerotraj.files.FileWriteError
            If the file cannot be written (the message names the path).
        """
        meta = json.dumps(_jsonable(dict(self._meta), "meta"))
        columns = [self._data[name] for name in self._names]
        with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(_csv_row(self._names) + "\n")
            f.write(_CSV_UNITS + _csv_row([self._units[n] for n in self._names]) + "\n")
            f.write(_CSV_DESCRIPTIONS + json.dumps(dict(self._descriptions)) + "\n")
            f.write(_CSV_META + meta + "\n")
            f.write(f"{_CSV_ROWS}{len(self)}\n")
            for row in zip(*columns):
                f.write(",".join(format(x, ".17g") for x in row) + "\n")
            f.write(_CSV_END + "\n")

    @classmethod
    def read_csv(cls, path):
        """Read a trajectory written by `to_csv`.

        The first column is the independent variable. A file with a ``# rows: N`` row
        (every file `to_csv` writes) must hold exactly N data rows and end with the
        ``# end`` row, so a file cut short is refused. Files without it (written by
        aerotraj before the row count, or by hand) are read if their last line is
        complete; the ``# units:``, ``# descriptions:`` and ``# meta:`` comment rows are
        optional. Values are parsed strictly: decimal numbers, ``nan``, ``inf``.

        Parameters
        ----------
        path : str or path-like
            CSV file.

        Returns
        -------
        Trajectory

        Raises
        ------
        ValueError
            If the file is not UTF-8 text, is cut short (``# end`` missing, fewer rows
            than ``# rows:`` says, or a last line without its line end), a row's number
            of fields differs from the header's, a value is not a number, or a comment
            row is malformed; the message names the file and the line.
        """
        lines = _read_text(path)
        if lines == [""]:
            raise ValueError(f"{path}: empty file, expected a header row of names")
        if lines[-1] != "":
            raise ValueError(f"{path}, line {len(lines)}: the last line has no line end, "
                             f"so the file was cut short (inside {lines[-1][-20:]!r})")
        lines = [line[:-1] if line.endswith("\r") else line for line in lines[:-1]]
        names = _parse_csv_row(lines[0])
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ValueError(f"{path}: the header repeats {', '.join(repeated)}")
        units, descriptions, meta, rows = None, None, None, []
        count, ended = None, False
        for number, line in enumerate(lines[1:], start=2):
            if ended and line.strip():
                raise ValueError(f"{path}, line {number}: text after the '# end' row")
            if line.startswith(_CSV_UNITS):
                given = _parse_csv_row(line[len(_CSV_UNITS):])
                if len(given) != len(names):
                    raise ValueError(f"{path}, line {number}: {len(given)} units, but the header "
                                     f"names {len(names)} columns")
                units = dict(zip(names, given))
            elif line.startswith(_CSV_DESCRIPTIONS):
                descriptions = _json_line(path, number, line, _CSV_DESCRIPTIONS,
                                          "descriptions")
            elif line.startswith(_CSV_META):
                meta = _json_line(path, number, line, _CSV_META, "meta")
            elif line.startswith(_CSV_ROWS):
                text = line[len(_CSV_ROWS):]
                if not text.isdigit():
                    raise ValueError(f"{path}, line {number}: the row count must be a "
                                     f"whole number, got {text!r}")
                count = int(text)
            elif line.rstrip() == _CSV_END:
                ended = True
            elif line.strip() and not line.startswith("#"):
                fields = line.split(",")
                if len(fields) != len(names):
                    raise ValueError(f"{path}, line {number}: {len(fields)} values, "
                                     f"but the header names {len(names)} columns")
                bad = next((x for x in fields if not _CSV_NUMBER.fullmatch(x)), None)
                if bad is not None:
                    raise ValueError(f"{path}, line {number}: {bad!r} is not a number")
                rows.append([float(x) for x in fields])
        if count is not None and not ended:
            raise ValueError(f"{path}: no '# end' row after the data ({len(rows)} of "
                             f"{count} rows present), so the file was cut short")
        if count is not None and count != len(rows):
            raise ValueError(f"{path}: {len(rows)} data rows, but the '# rows:' row says "
                             f"{count}")
        table = np.array(rows, dtype=float).reshape(len(rows), len(names))
        try:
            return cls(names[0], table[:, 0],
                       {name: table[:, j] for j, name in enumerate(names) if j > 0},
                       units=units, descriptions=descriptions, meta=meta)
        except (TypeError, ValueError) as err:
            raise ValueError(f"{path}: {err}") from None

    # ------------------------------------------------------------------ display
    def values(self, name, unit=None):
        """Signal `name` in the display unit `unit` (default: as stored).

        Parameters
        ----------
        name : str
            The signal.
        unit : str, optional
            Unit to convert to with `aerotraj.units.convert`; None for the stored unit.

        Returns
        -------
        numpy.ndarray
            The samples.

        Raises
        ------
        KeyError
            If there is no such signal.
        UnitError
            If `unit` is unknown or of another dimension than the stored unit.
        """
        self.check_signal(name)
        if unit is None:
            return self._data[name]
        try:
            return convert(self._data[name], self._units[name], unit)
        except UnitError as err:
            raise UnitError(f"cannot display signal {name!r} (stored in "
                            f"{self._units[name]!r}) in {unit!r}: {err}") from err

    def plot(self, signals, against=None, units=None, labels=None, axes=None,
             title=None, **line_kw):
        """Plot signals against the independent variable (or any other signal).

        One panel per signal, stacked and sharing the x axis; short axis labels with
        units (``θ [deg]``), each signal's description above its panel, a title naming
        the model and the run, plain tick labels (:func:`aerotraj.plotting.plot_signals`).

        Parameters
        ----------
        signals : str or sequence of str
            Signal(s) to plot, one panel each.
        against : str, optional
            Signal for the x axis; default the independent variable.
        units : mapping of str to str, optional
            Display unit by signal name, converted with `aerotraj.units.convert`, e.g.
            ``{"x_f": "yd", "z_f": "in", "theta": "deg"}``. Applies to `against` too;
            names not plotted are ignored, so one mapping can serve several plots.
        labels : mapping of str to str, optional
            Axis label text by signal name (default its book symbol); the display unit
            is appended in brackets.
        axes : Axes or sequence of Axes, optional
            Axes to draw into, one per signal (e.g. to overlay two trajectories);
            default a new figure.
        title : str, optional
            Figure title (default: the model and the run, from `meta`); with `axes`
            given, the title of the top panel.
        **line_kw
            Passed to ``Axes.plot`` (``color``, ``linestyle``, ...). When ``label`` is
            given, a legend is drawn on every panel.

        Returns
        -------
        Figure
            The figure holding the panels (never shown; call ``savefig`` or
            ``pyplot.show``).

        Raises
        ------
        KeyError
            If a signal, `against`, or a key of `units` or `labels` is not in the
            trajectory.
        UnitError
            If a display unit is unknown or of another dimension than the stored unit.
        ValueError
            If `signals` is empty or `axes` does not hold one Axes per signal.
        """
        from .plotting.signals import plot_signals

        return plot_signals(self, signals, against=against, units=units, labels=labels, axes=axes,
                            title=title, **line_kw)

    def __repr__(self):
        grid = self.grid
        unit = f" {self._units[self._independent]}" if self._units[self._independent] else ""
        others = [n for n in self._names if n != self._independent]
        shown = ", ".join(others[:12]) + (f", ... (+{len(others) - 12})" if len(others) > 12 else "")
        return (f"<Trajectory {self._independent} = {grid[0]:g} .. {grid[-1]:g}{unit}, "
                f"{grid.size} points, signals: {shown or '(none)'}>")
