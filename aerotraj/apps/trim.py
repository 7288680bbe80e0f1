"""Trim an aircraft data file in steady flight: level, climb, coordinated turn or sideslip.

``aerotraj trim AIRCRAFT [--speed V] [--altitude H] [--gamma DEG | --bank DEG |
--turn-rate DEG/S | --load-factor N | --beta DEG] [--atmosphere] [--json] [--out DIR] [--quiet]``

AIRCRAFT is a data file (format: :mod:`aerotraj.aero.aircraft_data`), a built-in name
(``navion``) or an aircraft from JSBSim (``jsbsim:c172p``, a JSBSim ``.xml`` file or its
folder: :mod:`aerotraj.apps._aircraft`). Speeds and altitudes are in the file's units
(ft/s and ft for an English file, m/s and m for SI; a JSBSim aircraft is English), angles
in degrees. Without a condition the airplane is trimmed in level flight at the file's
reference speed and altitude with its constant density; ``--atmosphere`` takes the
density from the US Standard Atmosphere 1976 at the altitude. A JSBSim aircraft has no
reference flight (``--speed`` is required, ``--altitude`` defaults to 0) and always flies
in the atmosphere (its aerodynamics read the Mach number).

``--speeds VMIN VMAX`` trims a level (or climbing, with ``--gamma``) sweep over a speed
range instead, each point warm-started from its neighbour, and prints the table of α,
θ, δe and T; with ``--out`` it also plots it (``trim_sweep.png``). A sweep
shows a progress bar on a terminal (not with ``--quiet``); ``--points`` is capped at
:data:`MAX_SWEEP_POINTS`. ``--json`` prints what result.json holds.

The helpers :func:`add_aircraft_arguments`, :func:`aircraft_from_args` and
:func:`condition_from_args` are shared with the ``linearize`` app.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from ..plotting import save_figure, trim_sweep_figure
from ..trim import Climb, Level, Sideslip, TrimPoint, Turn, trim, trim_sweep
from ..trim.messages import FAILED_ADVICE
from ._aircraft import AIRCRAFT_HELP, load_aircraft_argument
from ._common import (UsageError, add_output_arguments, count, finite_float, format_table, make_main,
                      open_output, positive_float, progress_bar, publish, reports_errors)

__all__ = ["add_arguments", "run", "main", "add_aircraft_arguments",
           "aircraft_from_args", "condition_from_args", "console_message", "MAX_SWEEP_POINTS"]

PROG = "aerotraj trim"
#: What the console can try when no trim is found (instead of the library's guess=/limits=).
CONSOLE_ADVICE = ("try a condition nearer the file's reference flight (--speed, --altitude, --gamma, --bank, "
                  "--beta), or approach it with a sweep (--speeds VMIN VMAX)")
#: Speeds at or above light's [m/s] are refused: no Newtonian answer (and V² would overflow).
SPEED_OF_LIGHT = 299_792_458.0
#: Cap of ``--points`` in a sweep (10 000 points take ~15 s and ~40 MB of JSON).
MAX_SWEEP_POINTS = 10_000
#: Report rows of the outputs a model may have (label, output, format): a data file's model
#: has the coefficients and the load factor, a JSBSim import its lift, drag and Mach number.
OPTIONAL_ROWS = (("load factor n", "n", "{:.5f}"), ("lift coefficient CL", "CL", "{:.5f}"),
                 ("drag coefficient CD", "CD", "{:.5f}"), ("lift L", "lift", "{:.2f}"),
                 ("drag D", "drag", "{:.2f}"), ("Mach number", "mach", "{:.4f}"), ("density rho", "rho", "{:.6g}"))


# ------------------------------------------------------------------------------------------
# Arguments shared with the linearize app
# ------------------------------------------------------------------------------------------

def add_aircraft_arguments(parser: argparse.ArgumentParser, *, aircraft_default: str | None = None) -> None:
    """AIRCRAFT, the flight condition (speed, altitude, γ / turn / β) and ``--atmosphere``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    aircraft_default : str, optional
        Makes AIRCRAFT optional with this default (the problem script).
    """
    if aircraft_default is None:
        parser.add_argument("aircraft", metavar="AIRCRAFT", help=AIRCRAFT_HELP)
    else:
        parser.add_argument("aircraft", metavar="AIRCRAFT", nargs="?", default=aircraft_default,
                            help=f"{AIRCRAFT_HELP} (default {aircraft_default})")
    parser.add_argument("--speed", type=positive_float, metavar="V",
                        help="airspeed in the file's units: ft/s (English) or m/s (SI); default: "
                             "the file's reference speed (required for a JSBSim aircraft)")
    parser.add_argument("--altitude", type=finite_float, metavar="H",
                        help="geometric altitude in ft (English) or m (SI); default: the file's "
                             "reference altitude (0 for a JSBSim aircraft)")
    parser.add_argument("--atmosphere", action="store_true",
                        help="density from the US Standard Atmosphere 1976 at the altitude "
                             "(default: the file's constant reference density)")
    condition = parser.add_argument_group("flight condition (default: level flight)")
    condition.add_argument("--gamma", type=finite_float, metavar="DEG",
                           help="flight-path angle of a steady climb (> 0) or descent (< 0) [deg]")
    condition.add_argument("--bank", type=finite_float, metavar="DEG",
                           help="coordinated level turn at this bank angle [deg] (> 0: right)")
    condition.add_argument("--turn-rate", type=finite_float, metavar="DEG/S",
                           help="coordinated level turn at this turn rate [deg/s] (> 0: right)")
    condition.add_argument("--load-factor", type=finite_float, metavar="N",
                           help="coordinated level turn at this load factor (> 1)")
    condition.add_argument("--beta", type=finite_float, metavar="DEG",
                           help="steady straight sideslip at this sideslip angle [deg]")


def aircraft_from_args(args: argparse.Namespace):
    """``(data, model)``: the aircraft (data file or JSBSim import) and its 12-state model.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    return load_aircraft_argument(args.aircraft, density="atmosphere" if args.atmosphere else "constant")


def condition_from_args(args: argparse.Namespace, data, *, speed: float | None = None):
    """The trim condition the options ask for (radians inside), checked for conflicts.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    data : AircraftData or ImportedAircraft
        The aircraft (its reference speed and altitude are the defaults; without them
        ``--speed`` is required and the altitude is 0).
    speed : float, optional
        Airspeed instead of ``--speed`` (one point of a sweep).
    """
    V = speed if speed is not None else (args.speed if args.speed is not None else data.V)
    if V is None:
        raise UsageError(f"--speed: {data.name} has no reference speed (an aircraft imported from JSBSim); "
                         f"give --speed V in ft/s")
    light = SPEED_OF_LIGHT / (0.3048 if data.units == "english" else 1.0)
    if V >= light:
        raise UsageError(f"--speed {V:g}: faster than light ({light:.4g} {'ft/s' if data.units == 'english' else 'm/s'}"
                         f"); the rigid-body equations (7.2.20) are Newtonian: give a smaller speed")
    h = args.altitude if args.altitude is not None else (data.h if data.h is not None else 0.0)
    turn = {k: getattr(args, k) for k in ("bank", "turn_rate", "load_factor") if getattr(args, k) is not None}
    chosen = [f"--{k.replace('_', '-')}" for k in turn] + [f"--{k}" for k in ("gamma", "beta")
                                                            if getattr(args, k) is not None]
    if len(chosen) > 1:
        raise UsageError(f"give one flight condition, got {' and '.join(chosen)} (turns and sideslips "
                         f"are level; a climb is straight and without sideslip)")
    if turn:
        (key, value), = turn.items()
        return Turn(V, h, **{key: value if key == "load_factor" else math.radians(value)})
    if args.beta is not None:
        return Sideslip(V, h, beta=math.radians(args.beta))
    if args.gamma is not None:
        return Climb(V, h, gamma=math.radians(args.gamma))
    return Level(V, h)


# ------------------------------------------------------------------------------------------
# The app
# ------------------------------------------------------------------------------------------

def add_arguments(parser: argparse.ArgumentParser, *, aircraft_default: str | None = None,
                  speeds_default: tuple[float, float] | None = None) -> None:
    """Options of ``aerotraj trim`` (see the module docstring).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    aircraft_default : str, optional
        Makes AIRCRAFT optional with this default (the problem script).
    speeds_default : (float, float), optional
        Default of ``--speeds VMIN VMAX`` (the problem script's sweep).
    """
    add_aircraft_arguments(parser, aircraft_default=aircraft_default)
    parser.add_argument("--speeds", type=positive_float, nargs=2, metavar=("VMIN", "VMAX"),
                        default=speeds_default,
                        help="trim a sweep over this speed range instead (file units), warm-started "
                             "point to point" + (f" (default {speeds_default[0]:g} {speeds_default[1]:g})"
                                                 if speeds_default else ""))
    parser.add_argument("--points", type=count(2, MAX_SWEEP_POINTS, "speeds"), default=39, metavar="N",
                        help=f"number of speeds in the sweep, 2 to {MAX_SWEEP_POINTS} (default 39)")
    add_output_arguments(parser, "trim_sweep.png (with --speeds)")


@reports_errors(PROG)
def run(args: argparse.Namespace) -> int:
    """Trim (or sweep), print the answer, write ``--out``; exit status 1 if no trim exists.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    out = open_output(args.out)
    data, model = aircraft_from_args(args)
    if args.speeds is not None:
        return _run_sweep(args, data, model, out)
    point = trim(model, condition_from_args(args, data))
    return publish(args, _result(point, data), _report(point, data), out, success=point.success,
                   message=console_message(point.message), prog=PROG)


def console_message(message: str) -> str:
    """A trim message with the library's advice replaced by options the console has.

    Parameters
    ----------
    message : str
        :attr:`TrimPoint.message`.

    Returns
    -------
    str
        The message for the console.
    """
    return message.replace(FAILED_ADVICE, CONSOLE_ADVICE)


def _units(model) -> dict[str, str]:
    return {n: model.var(n).unit for n in (*model.state_names, *model.control_names, *model.output_names)}


def _result(point: TrimPoint, data) -> dict:
    return {"aircraft": data.name, "units": data.units, **point.to_dict(),
            "signal_units": {**_units(point.model), "psi_dot": "rad/s"}}


def _rows(point: TrimPoint, data) -> list[tuple[str, str, str]]:
    """The printed report: (quantity, value, display unit), angles in degrees."""
    speed, length, force = point.model.var("u").unit, point.model.var("x_f").unit, point.model.var("T").unit
    deg = math.degrees
    spec = [("airspeed V", point["V"], speed, "{:.4f}"), ("altitude h", point["h"], length, "{:.1f}"),
            ("angle of attack alpha", deg(point["alpha"]), "deg", "{:.4f}"),
            ("sideslip beta", deg(point["beta"]), "deg", "{:.4f}"),
            ("bank phi", deg(point["phi"]), "deg", "{:.4f}"),
            ("elevation theta", deg(point["theta"]), "deg", "{:.4f}"),
            ("flight-path angle gamma", deg(point["gamma"]), "deg", "{:.4f}"),
            ("turn rate psi_dot", deg(point.psi_dot), "deg/s", "{:.4f}"),
            ("roll rate p", deg(point["p"]), "deg/s", "{:.4f}"),
            ("pitch rate q", deg(point["q"]), "deg/s", "{:.4f}"),
            ("yaw rate r", deg(point["r"]), "deg/s", "{:.4f}"),
            ("elevator de", deg(point["de"]), "deg", "{:.4f}"),
            ("aileron da", deg(point["da"]), "deg", "{:.4f}"),
            ("rudder dr", deg(point["dr"]), "deg", "{:.4f}"),
            ("thrust T", point["T"], force, "{:.2f}")]
    spec += [(label, point[name], point.model.var(name).unit, fmt) for label, name, fmt in OPTIONAL_ROWS
             if name in point.outputs]
    return [(label, _number(fmt, value), unit) for label, value, unit, fmt in spec]


def _number(fmt: str, value: float) -> str:
    """``fmt.format(value)`` without the sign of a value that rounds to zero ("-0.0000")."""
    text = fmt.format(value)
    return text[1:] if text.startswith("-") and not any(c in "123456789" for c in text) else text


def _report(point: TrimPoint, data) -> str:
    head = f"{data.name}: {console_message(point.message)}"
    if not point.success and point.achievable is not None:
        head += "\nnearest trim within the limits:"
    table = format_table(("quantity", "value", "unit"), _rows(point, data))
    return f"{head}\n{table}\nlargest scaled residual {point.max_residual:.1e}"


# ------------------------------------------------------------------------------------------
# Sweeps
# ------------------------------------------------------------------------------------------

def _run_sweep(args, data, model, out) -> int:
    vmin, vmax = args.speeds
    if not vmin < vmax:
        raise UsageError(f"--speeds VMIN VMAX needs VMIN < VMAX, got {vmin:g} {vmax:g}")
    speeds = np.linspace(vmin, vmax, args.points)
    conditions = [condition_from_args(args, data, speed=V) for V in speeds]
    if not isinstance(conditions[0], (Level, Climb)):
        raise UsageError("--speeds sweeps level flight or a climb (--gamma); turns and sideslips are "
                         "trimmed one at a time")
    sweep = trim_sweep(model, conditions, progress=progress_bar("trim sweep", quiet=args.quiet))
    result = {"aircraft": data.name, "units": data.units,
              "condition": sweep[0].to_dict()["condition"] | {"V": [float(v) for v in speeds]},
              "points": [pt.to_dict() for pt in sweep],
              "signal_units": {**_units(model), "psi_dot": "rad/s"}}
    if out is not None:
        with out.path("trim_sweep.png") as tmp:
            plot_sweep(sweep, data, model, tmp)
    success = bool(sweep.success.any())
    return publish(args, result, _sweep_report(sweep, data, model), out, success=success, prog=PROG,
                   message=None if success else f"no speed of {vmin:g}..{vmax:g} trims: {sweep[0].message}")


def _sweep_report(sweep, data, model) -> str:
    speed, force = model.var("u").unit, model.var("T").unit
    lift = "CL" if "CL" in model.output_names else "lift"
    rows = []
    for pt in sweep:
        V = pt.condition.V
        if pt.success:
            rows.append((f"{V:.1f}", _number("{:.3f}", math.degrees(pt["alpha"])),
                         _number("{:.3f}", math.degrees(pt["theta"])), _number("{:.3f}", math.degrees(pt["de"])),
                         f"{pt['T']:.1f}", f"{pt[lift]:.4f}" if lift == "CL" else f"{pt[lift]:.1f}", ""))
        else:
            rows.append((f"{V:.1f}", "-", "-", "-", "-", "-", f"no trim ({', '.join(pt.limiting) or pt.status})"))
    first = sweep[0].condition
    what = "level flight" if isinstance(first, Level) else f"climb at gamma = {math.degrees(first.gamma):g}°"
    lift_column = "CL" if lift == "CL" else f"lift [{force}]"
    columns = (f"V [{speed}]", "alpha [deg]", "theta [deg]", "de [deg]", f"T [{force}]", lift_column, "note")
    table = format_table(columns, rows)
    lines = [f"{data.name}: trim sweep, {what}, h = {first.h:g} {model.var('x_f').unit}", table]
    failed = [pt for pt in sweep if not pt.success]
    for reason in dict.fromkeys(pt.message.split(" within the limits: ", 1)[-1] for pt in failed):
        speeds = [pt.condition.V for pt in failed if pt.message.endswith(reason)]
        lines.append(f"no trim at V = {min(speeds):g}..{max(speeds):g} {speed}: {reason}")
    return "\n".join(lines)


def plot_sweep(sweep, data, model, path: Path) -> Path:
    """The sweep's figure (:func:`aerotraj.plotting.trim_sweep_figure`) written to ``path``."""
    return save_figure(trim_sweep_figure(sweep, data, model), path, dpi=120)


main = make_main(add_arguments, run, prog=PROG, description=__doc__.splitlines()[0])
