"""Launch angle for the maximum range of the Example 7.3.4 arrow: an optimal-control problem.

``aerotraj max-range [--target-height IN] [--speed FT/S] [--wind FT/S] [--out DIR]``

Maximises the downrange distance at which the arrow comes back to the launch height
(level ground; or to ``--target-height``): the range is the free end of the span of
the range-domain model (7.3.37), solved by direct collocation and Ipopt. Prints the
optimal elevation and the range; with ``--out`` writes ``result.json`` and
``max_range.png``.
"""

from __future__ import annotations

import argparse
import math

from ..ocp.launch import ProjectileLaunch
from ..units import convert
from ._common import add_out_argument, format_table, make_main, output_directory, reports_errors, write_result
from .bow_elevation import add_launch_arguments, launch_data, plot_flight, result_json

__all__ = ["add_arguments", "run", "main"]

PROG = "aerotraj max-range"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``aerotraj max-range``."""
    add_launch_arguments(parser)
    add_out_argument(parser, "max_range.png")


@reports_errors(PROG)
def run(args: argparse.Namespace) -> int:
    """Solve, verify, print, and write the result files; exit status 1 if no answer."""
    launch = ProjectileLaunch()
    result = launch.max_range(**launch_data(args))
    miss = result.miss() if result.success else math.nan
    record = {"success": bool(result.success), "message": result.message,
              "elevation_deg": math.degrees(result.elevation) if result.success else None,
              "range_ft": result.range if result.success else None}
    record.update({k: v for k, v in result_json(result, miss).items() if k not in record})
    if result.success:
        print(f"maximum range to a height of {args.target_height:g} in:")
        print(format_table(["quantity", "value"], [
            ["launch elevation θ0 [deg]", f"{record['elevation_deg']:.6f}"],
            ["range [ft]", f"{result.range:.4f}"],
            ["range [yd]", f"{convert(result.range, 'ft', 'yd'):.4f}"],
            ["time of flight [s]", f"{result.time_of_flight:.5f}"],
            ["re-simulated miss (CVODES) [in]", f"{record['miss_in']:.3e}"],
        ]))
        print(result.message)
    else:
        print(f"{PROG}: no answer: {result.message}")
    if args.out is not None:
        out = output_directory(args.out)
        write_result(out, record)
        if result.success:
            plot_flight(result, out / "max_range.png",
                        f"maximum range {convert(result.range, 'ft', 'yd'):.2f} yd at θ0 = "
                        f"{record['elevation_deg']:.4f}°")
    return 0 if result.success else 1


main = make_main(add_arguments, run, prog="max_range.py", description=__doc__.splitlines()[0])
