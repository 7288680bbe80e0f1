"""A bow-sight tape for the Example 7.3.4 arrow: elevation and azimuth marks for a list of distances.

``aerotraj sight-tape [--from YD] [--to YD] [--step YD] [--speed FT/S] [--wind FT/S]
[--crosswind FT/S] [--wind-vertical FT/S] [--inclination DEG] [--out DIR] [--json] [--quiet]``

One launch configuration (speed and wind) is prepared once and each mark is a warm
re-solve (:func:`aerotraj.launch.sight_tape`, the six-degree-of-freedom arrow of
:class:`~aerotraj.launch.Launch3D`; in the vertical plane its equations are exactly
7.3.35). The table lists, for every distance from ``--from`` to ``--to`` in steps of
``--step`` (line of sight with ``--inclination``), the launch elevation, the azimuth
(right positive: a crosswind from the left is met by aiming left), the gap to the
previous mark and the time of flight. With ``--out`` the app writes ``result.json``
(``{"marks": [{"distance_yd", "elevation_deg", "azimuth_deg", "gap_deg",
"time_of_flight_s"}, ...]}``, the first gap ``null``) and ``sight_tape.png``.
"""

from __future__ import annotations

import argparse
import math

from ..launch import Launch3D, mark_distances, sight_tape
from ..plotting import save_figure, sight_tape_figure
from ..units import convert
from ._common import (UsageError, add_output_arguments, finite_float, format_table, make_main, open_output,
                      positive_float, progress_bar, publish, reports_errors)
from .bow_elevation import add_launch_arguments, add_wind_arguments, console_wind, launch_data

__all__ = ["add_arguments", "run", "main", "MAX_MARKS"]

PROG = "aerotraj sight-tape"
#: Most marks one tape may have.
MAX_MARKS = 200


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``aerotraj sight-tape``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    """
    parser.add_argument("--from", dest="start", type=positive_float, default=10.0, metavar="YD",
                        help="distance of the first mark [yd] (default 10)")
    parser.add_argument("--to", dest="stop", type=positive_float, default=100.0, metavar="YD",
                        help="distance of the last mark [yd] (default 100)")
    parser.add_argument("--step", type=positive_float, default=10.0, metavar="YD",
                        help="distance between marks [yd] (default 10)")
    add_launch_arguments(parser)
    add_wind_arguments(parser)
    parser.add_argument("--inclination", type=finite_float, default=0.0, metavar="DEG",
                        help="inclination of the lines of sight [deg], uphill positive (default 0)")
    add_output_arguments(parser, "sight_tape.png")


def _distances(args) -> list[float]:
    """The distances of the marks [yd]; bad input raises :class:`UsageError` (exit 2)."""
    if args.stop < args.start:
        raise UsageError(f"--to {args.stop:g} must not be below --from {args.start:g}")
    if (args.stop - args.start) / args.step + 1 > MAX_MARKS + 1:
        raise UsageError(f"more than {MAX_MARKS} marks from --from, --to and --step: at most {MAX_MARKS}; give a "
                         f"larger --step")
    distances = mark_distances(args.start, args.stop, args.step)
    if len(distances) > MAX_MARKS:
        raise UsageError(f"{len(distances)} marks from --from, --to and --step: at most {MAX_MARKS}; give a larger "
                         f"--step")
    if not -90.0 < args.inclination < 90.0:
        raise UsageError(f"--inclination must lie strictly between -90 and 90 degrees, got {args.inclination:g}")
    if args.target_height != 0.0:
        raise UsageError("--target-height does not apply to a sight tape (marks are on level ground or a line "
                         "of sight): leave it out, or use --inclination")
    launch_data(args)                                      # refuses a tailwind that overtakes the arrow
    return distances


@reports_errors(PROG)
def run(args: argparse.Namespace) -> int:
    """Solve the marks, print the table, write the files; exit 1 if a mark has no answer, 2 if bad input.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    out = open_output(args.out)
    distances = _distances(args)
    wind = console_wind(args)
    launch = Launch3D(wind=wind, speed=args.speed)
    tape = sight_tape(launch, [convert(d, "yd", "ft") for d in distances], inclination=math.radians(args.inclination),
                      progress=progress_bar("sight tape", quiet=getattr(args, "quiet", False)))
    records = tape.records()
    failed = [m for m in tape.marks if not m.aim.success]
    lines = [f"sight tape: arrow at {launch.speed:g} ft/s, wind {args.wind:g} ft/s head, {args.crosswind:g} ft/s "
             f"cross, {args.wind_vertical:g} ft/s up, lines of sight inclined {args.inclination:g}°:",
             format_table(["distance [yd]", "elevation [deg]", "azimuth [deg]", "gap [deg]", "time of flight [s]"],
                          tape.rows())]
    message = "; ".join(f"no answer at {convert(m.distance, 'ft', 'yd'):g} yd: {m.aim.message}" for m in failed)
    if out is not None and any(r["elevation_deg"] is not None for r in records):
        with out.path("sight_tape.png") as tmp:
            title = f"sight tape, {launch.speed:g} ft/s, crosswind {args.crosswind:g} ft/s"
            save_figure(sight_tape_figure(records, title), tmp, dpi=110)
    record = {"success": not failed, "message": message or "every mark solved", "marks": records}
    return publish(args, record, "\n".join(lines), out, success=not failed, message=message, prog=PROG)


main = make_main(add_arguments, run, prog="sight_tape.py", description=__doc__.splitlines()[0])
