"""Launch angle for the maximum range of the Example 7.3.4 arrow: an optimal-control problem.

``aerotraj max-range [--target-height IN] [--speed FT/S] [--wind FT/S] [--out DIR] [--json] [--quiet]``

Maximises the downrange distance at which the arrow comes back to the launch height
(level ground; or to ``--target-height``): the range is the free end of the span of
the range-domain model (7.3.37), solved by direct collocation and Ipopt. Prints the
optimal elevation and the range; with ``--out`` writes ``result.json`` and
``max_range.png``; ``--json`` prints what result.json holds.
"""

from __future__ import annotations

import argparse
import math

from ..launch import ProjectileLaunch
from ..units import convert
from ._common import add_output_arguments, format_table, make_main, open_output, reports_errors
from .bow_elevation import add_launch_arguments, finish, launch_data

__all__ = ["add_arguments", "run", "main"]

PROG = "aerotraj max-range"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``aerotraj max-range``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    """
    add_launch_arguments(parser)
    add_output_arguments(parser, "max_range.png")


@reports_errors(PROG)
def run(args: argparse.Namespace) -> int:
    """Solve, verify, print, and write the result files; exit status 1 if no answer.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    out = open_output(args.out)
    launch = ProjectileLaunch()
    result = launch.max_range(**launch_data(args))
    record = {"success": bool(result.success), "message": result.message,
              "elevation_deg": math.degrees(result.elevation) if result.success else None,
              "range_ft": result.range if result.success else None}
    record.update({k: v for k, v in result.record().items() if k not in record})
    title = text = None
    if result.success:
        text = f"maximum range to a height of {args.target_height:g} in:\n" + format_table(["quantity", "value"], [
            ["launch elevation θ0 [deg]", f"{record['elevation_deg']:.6f}"],
            ["range [ft]", f"{result.range:.4f}"],
            ["range [yd]", f"{convert(result.range, 'ft', 'yd'):.4f}"],
            ["time of flight [s]", f"{result.time_of_flight:.5f}"],
            ["re-simulated miss, height above target [in]", f"{record['miss_in']:.3e}"],
        ])
        title = f"maximum range {convert(result.range, 'ft', 'yd'):.2f} yd at θ0 = {record['elevation_deg']:.4f}°"
    return finish(args, PROG, result, record, text, out, "max_range.png", title)


main = make_main(add_arguments, run, prog="max_range.py", description=__doc__.splitlines()[0])
