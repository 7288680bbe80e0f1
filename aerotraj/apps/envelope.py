"""Flight envelope of an aircraft data file: trim and linearize on an altitude × speed grid.

``aerotraj envelope AIRCRAFT [--altitudes H ...] [--speeds V ...] [--workers N |
--scheduler ADDRESS] [--json] [--out DIR] [--quiet]``

Every grid point is trimmed in steady, level flight (US Standard Atmosphere 1976, the
file's limits and its thrust available) and linearized exactly; the table printed gives,
at each altitude, the least and greatest trim speeds and what sets them (stall, thrust)
and how many grid points trimmed; then the ceiling. Altitudes and speeds are in the
file's units (ft and ft/s for an English file). ``--workers N`` runs the altitudes on a
Dask LocalCluster of N processes, ``--scheduler`` on an existing cluster (Dask is the
optional extra ``aerotraj[distributed]``).

``--out DIR`` writes the gain-scheduling table ``envelope.npz`` and ``envelope.json``
(trim state, control and A, B, C, D at each point), ``result.json`` (the boundary and
the ceiling: what ``--json`` prints), ``envelope.png`` (the grid and its boundary) and
``modes.png`` (short-period, phugoid and Dutch-roll ω_n and ζ across the envelope).
Exit status 1 if no grid point trims, 2 for bad input (an option, a data file, an unusable
``--out``, Dask missing or its scheduler unreachable).
"""

from __future__ import annotations

import argparse
import math

import numpy as np

from ..aero.aircraft_data import load_aircraft
from ..aero.jsbsim import is_jsbsim_source
from ..envelope import flight_envelope
from ..plotting import envelope_figure, envelope_modes_figure, save_figure
from ..parallel import DistributedUnavailable
from ._common import UsageError, add_cluster_arguments, add_output_arguments, check_cluster, finite_float, \
    format_table, open_output, positive_float, progress_bar, publish, reports_errors

__all__ = ["add_arguments", "run"]

PROG = "aerotraj envelope"
#: Most grid points (altitudes × speeds) a run trims: the cap bounds its time and memory.
MAX_GRID = 10_000
#: The default grid: altitudes from sea level up, speeds around the file's reference speed.
DEFAULT_ALTITUDES, DEFAULT_SPEEDS = 9, 12


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options of ``aerotraj envelope`` (module docstring) to ``parser``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    """
    parser.add_argument("aircraft", metavar="AIRCRAFT", help="aircraft data file (JSON) or built-in name, e.g. navion")
    parser.add_argument("--altitudes", type=finite_float, nargs="+", metavar="H",
                        help="altitudes in ft (English) or m (SI); default 0 to 20000 ft (6000 m) in 9 steps "
                             "(at most 10000 grid points in all)")
    parser.add_argument("--speeds", type=positive_float, nargs="+", metavar="V",
                        help="airspeeds in ft/s or m/s; default 0.4 to 1.5 times the file's reference "
                             "speed in 12 steps")
    add_cluster_arguments(parser, "the altitudes")
    add_output_arguments(parser, "envelope.npz, envelope.json, envelope.png and modes.png")


@reports_errors(PROG)
def run(args: argparse.Namespace) -> int:
    """Compute, print and write the envelope; 1 if no point trims.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    grid = len(args.altitudes or range(DEFAULT_ALTITUDES)) * len(args.speeds or range(DEFAULT_SPEEDS))
    if grid > MAX_GRID:
        raise UsageError(f"--altitudes × --speeds: {grid} grid points: give at most {MAX_GRID} (the cap bounds "
                         f"the time and memory of a run)")
    check_cluster(args)
    out = open_output(args.out)
    if is_jsbsim_source(args.aircraft):
        raise UsageError(f"AIRCRAFT {args.aircraft!r}: the envelope needs the limits and thrust data of an "
                         f"aircraft data file (JSON); a JSBSim aircraft's stall and engine thrust are not "
                         f"imported as limits yet: trim it at each speed with aerotraj trim "
                         f"{args.aircraft} --speeds VMIN VMAX")
    data = load_aircraft(args.aircraft)
    top = 6000.0 if data.units == "si" else 20000.0
    altitudes = args.altitudes if args.altitudes is not None else np.linspace(0.0, top, DEFAULT_ALTITUDES)
    speeds = args.speeds if args.speeds is not None else np.linspace(0.4, 1.5, DEFAULT_SPEEDS) * data.V
    try:
        env = flight_envelope(data, altitudes, speeds, workers=args.workers, scheduler=args.scheduler,
                              progress=progress_bar("altitudes", quiet=args.quiet))
    except (DistributedUnavailable, ConnectionError) as err:      # no Dask, or no scheduler there
        raise ValueError(str(err)) from None
    result = {"aircraft": data.name, "units": data.units, "trimmed_points": int(env.trimmed.sum()),
              "grid_points": int(env.status.size), "boundary": env.boundary.to_dict()}
    if out is not None:
        env.save(out.staging)
        out.adopt()
        for name, figure in (("envelope.png", envelope_figure), ("modes.png", envelope_modes_figure)):
            with out.path(name) as tmp:
                save_figure(figure(env), tmp, dpi=110)
    return publish(args, result, _report(env), out, success=bool(env.trimmed.any()), prog=PROG,
                   message="no grid point trims in steady level flight within the limits; choose speeds "
                           "between the least and greatest trim speeds above")


def _report(env) -> str:
    speed, length = ("m/s", "m") if env.units == "si" else ("ft/s", "ft")
    b = env.boundary
    show = lambda v: "-" if not math.isfinite(v) else f"{v:.4g}"
    rows = [(f"{h:g}", show(lo), lim_lo, show(hi), lim_hi, f"{int(n)}/{len(env.speeds)}")
            for h, lo, lim_lo, hi, lim_hi, n in zip(b.altitudes, b.V_min, b.min_limit, b.V_max, b.max_limit,
                                                      env.trimmed.sum(axis=1))]
    table = format_table((f"h [{length}]", f"V_min [{speed}]", "set by", f"V_max [{speed}]", "set by",
                          "trimmed"), rows)
    ceiling = (f"ceiling {b.ceiling:.6g} {length} at V = {b.V_ceiling:.4g} {speed} (thrust available = "
               f"least thrust required)" if math.isfinite(b.ceiling) else "ceiling: none found (no thrust data, "
               "or above the atmosphere model)")
    return f"{env.aircraft}: steady level flight envelope\n{table}\n{ceiling}"
