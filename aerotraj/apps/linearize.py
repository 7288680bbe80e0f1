"""Linearize an aircraft data file at a trim: named modes, eigenvalue plot and export.

``aerotraj linearize AIRCRAFT [--speed V] [--altitude H] [--gamma DEG | --bank DEG |
--turn-rate DEG/S | --load-factor N | --beta DEG] [--atmosphere] [--outputs NAMES]
[--export DIR] [--format c,npz,json,matlab] [--json] [--out DIR] [--quiet]``

The airplane is trimmed as by ``aerotraj trim`` (same options; default: level flight at
the file's reference speed and altitude with its constant density), its 12-state model
is linearized exactly at the trim (7.5), and the modes (short period, phugoid, roll,
spiral, Dutch roll and the neutral modes) are printed with their eigenvalue, natural
frequency, damping ratio, period and time to half (or double) amplitude.

``--export DIR`` writes the linear model in the ``--format`` list: ``c`` (C source and
header of f, A, B, C, D from CasADi code generation), ``casadi`` (serialized Function),
``npz``, ``json`` and ``matlab`` (a ``.m`` script). ``--out DIR`` writes
``result.json`` (what ``--json`` prints), the eigenvalue plot ``eigenvalues.png`` and
the same exported files. Both directories are checked before the work and committed as
sets (:mod:`aerotraj.apps._common`). Without a trim the run has no answer (exit 1; with
``--out``, a result.json with ``success: false``).
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from .. import export
from ..linearize import linearize
from ..plotting import modes_figure, save_figure
from ..trim import trim
from ._common import add_out_argument, add_output_arguments, format_table, make_main, open_output, publish, \
    reports_errors
from .trim import add_aircraft_arguments, aircraft_from_args, condition_from_args, console_message

__all__ = ["add_arguments", "run", "main", "plot_modes", "modes_table"]

PROG = "aerotraj linearize"
#: Outputs of C and D unless ``--outputs`` says otherwise.
DEFAULT_OUTPUTS = ("V", "alpha", "beta", "gamma", "h", "n")
#: Formats written by ``--export`` / ``--out`` unless ``--format`` says otherwise.
DEFAULT_FORMATS = ("c", "npz", "json", "matlab")
#: Cross terms below this fraction of the largest entry of A count as zero (rounding in the trim).
COUPLING_TOLERANCE = 1e-12


def _names(text: str) -> tuple[str, ...]:
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise argparse.ArgumentTypeError("give at least one name, comma-separated (e.g. V,alpha,beta)")
    return names


def _formats(text: str) -> tuple[str, ...]:
    formats = _names(text)
    unknown = [f for f in formats if f not in export.FORMATS]
    if unknown:
        raise argparse.ArgumentTypeError(f"unknown format {unknown[0]!r}; choose from {', '.join(export.FORMATS)}")
    return formats


def add_arguments(parser: argparse.ArgumentParser, *, aircraft_default: str | None = None) -> None:
    """Add the options of ``aerotraj linearize`` (module docstring) to ``parser``.

    ``aircraft_default`` makes AIRCRAFT optional with that default (the problem script).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    aircraft_default : str, optional
        Makes AIRCRAFT optional with this default (the problem script).
    """
    add_aircraft_arguments(parser, aircraft_default=aircraft_default)
    parser.add_argument("--outputs", type=_names, default=None, metavar="NAMES",
                        help=f"comma-separated outputs for C and D: states, controls or model outputs "
                             f"(default {','.join(DEFAULT_OUTPUTS)}, those the model has)")
    add_out_argument(parser, "", option="--export",
                     help="write the linear model into DIR in the --format list (created if missing; "
                          "checked before the work starts)")
    parser.add_argument("--format", type=_formats, default=DEFAULT_FORMATS, metavar="LIST",
                        help=f"export formats, comma-separated, from {', '.join(export.FORMATS)} "
                             f"(default {','.join(DEFAULT_FORMATS)})")
    add_output_arguments(parser, "eigenvalues.png and the exported linear model")


@reports_errors(PROG)
def run(args: argparse.Namespace) -> int:
    """Trim, linearize, print the modes, export; exit status 1 if there is no trim.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    out = open_output(args.out)
    same = args.export is not None and out is not None and Path(args.export).resolve() == out.directory.resolve()
    exported = None if same else open_output(args.export, "--export", manifest=False)
    data, model = aircraft_from_args(args)
    point = trim(model, condition_from_args(args, data))
    if not point.success:
        message = f"no trim to linearize about: {console_message(point.message)}"
        record = {"aircraft": data.name, "units": data.units, "success": False, "message": message,
                  "trim": point.to_dict()}
        if exported is not None:
            exported.discard()
        return publish(args, record, None, out, success=False, message=message, prog=PROG)
    known = (*model.state_names, *model.control_names, *model.output_names)
    outputs = args.outputs or tuple(n for n in DEFAULT_OUTPUTS if n in known)
    lin = linearize(model, point, outputs=outputs)
    modes = lin.modes()
    result = {"aircraft": data.name, "units": data.units, "success": True, "trim": point.to_dict(),
              **export.to_dict(lin, modes=False), "modes": [m.to_dict() for m in modes]}
    name = export.c_identifier(Path(args.aircraft).stem)
    for target in (exported, out):
        if target is not None:
            export.export(lin, target.staging, args.format, name=name)
    if out is not None:
        condition = point.message.removeprefix("trimmed: ")
        with out.path("eigenvalues.png") as tmp:
            plot_modes(modes, tmp, title=f"{data.name}: modes at the trim, {condition}")
    return publish(args, result, _report(point, lin, modes, data), out, extra=[exported], prog=PROG)


def _eigenvalue_text(mode) -> str:
    lam = mode.eigenvalue
    if mode.oscillatory:
        return f"{lam.real:.5g} ± {abs(lam.imag):.5g}i"
    return f"{lam.real:.5g}" if lam != 0 else "0"


def _maybe(value, fmt: str = "{:.4g}") -> str:
    return "-" if value is None or not math.isfinite(value) else fmt.format(value)


def modes_table(modes, time_unit: str = "s") -> str:
    """The modes as a printed table: eigenvalue, wn, zeta, period, time to half / double amplitude.

    Times are in ``time_unit``, the unit of the independent variable.

    A neutral mode whose shape is a generalised eigenvector (heading) is marked ``*``.

    Parameters
    ----------
    modes : sequence of Mode
        The named modes (:meth:`LinearModel.modes`).
    time_unit : str
        Unit of the independent variable, for the periods and times.
    """
    rows = []
    for m in modes:
        kind = m.kind + ("*" if m.generalized else "")
        rows.append((m.name, _eigenvalue_text(m), _maybe(m.wn) if m.kind != "neutral" else "0",
                     _maybe(m.zeta, "{:.4f}"), _maybe(m.period), _maybe(m.time_to_half), _maybe(m.time_to_double),
                     kind))
    table = format_table(("mode", f"eigenvalue [1/{time_unit}]", f"wn [rad/{time_unit}]", "zeta",
                          f"period [{time_unit}]", f"t_half [{time_unit}]", f"t_double [{time_unit}]", "kind"), rows)
    if any(m.generalized for m in modes):
        table += ("\n* generalised eigenvector: the zero root is defective (a heading change makes the "
                  "track drift sideways)")
    return table


def _report(point, lin, modes, data) -> str:
    deg = math.degrees
    force = point.model.var("T").unit
    lines = [f"{data.name}: {point.message}",
             f"linearized at alpha = {deg(point['alpha']):.4f} deg, theta = {deg(point['theta']):.4f} deg, "
             f"de = {deg(point['de']):.4f} deg, T = {point['T']:.2f} {force} ({lin.nx} states, "
             f"{lin.nu} inputs, outputs {', '.join(lin.output_names)})",
             modes_table(modes, lin.independent_unit)]
    coupling = max(float(np.abs(b).max(initial=0.0)) for b in lin.cross_coupling().values())
    decoupled = coupling <= COUPLING_TOLERANCE * float(np.abs(lin.A).max())
    lines.append(f"largest longitudinal-lateral cross term of A, B: {coupling:.3g}"
                 + (" (decoupled, 7.5)" if decoupled else " (coupled: not a symmetric flight)"))
    return "\n".join(lines)


def plot_modes(modes, path: Path, title: str = "") -> Path:
    """The eigenvalue plot (:func:`aerotraj.plotting.modes_figure`) under ``title``, written to ``path``.

    Parameters
    ----------
    modes : sequence of Mode
        The named modes.
    path : Path
        The image file to write.
    title : str
        Figure title.
    """
    return save_figure(modes_figure(modes, title), path, dpi=120)


main = make_main(add_arguments, run, prog=PROG, description=__doc__.splitlines()[0])
