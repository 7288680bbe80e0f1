"""Bow elevation that puts the Example 7.3.4 arrow on a target: direct collocation + Ipopt.

``aerotraj bow-elevation [--range YD] [--target-height IN] [--speed FT/S] [--wind FT/S]
[--crosswind FT/S] [--wind-vertical FT/S] [--distance YD --inclination DEG] [--arc low|high]
[--out DIR] [--json] [--quiet]``

The arrow (V0 = 210 ft/s, K0…K4 of Example 7.3.4) leaves the bow along its axis at
``--speed`` relative to the ground; ``--wind`` is a constant horizontal wind, headwind
positive. Both a low and a high arc reach a target inside the maximum range; the low
arc is solved directly and checked (dθ0/dH > 0), the maximum range and the envelope
part the arcs when needed (:meth:`ProjectileLaunch.elevation`). The answer is re-simulated
with CVODES and the miss at the target range is printed. With ``--out`` the app writes
``result.json`` and ``bow_elevation.png`` (the four panels of Example 7.3.4 against
downrange, :func:`aerotraj.apps.arrow.plot_panels`: height, airspeed, elevation and
angle of attack, with the target marked). A target beyond the maximum range ends with
``success: false`` and the maximum range and its angle (and, with ``--out``, that
result.json replaces the earlier run's files: see :mod:`aerotraj.apps._common`).
``--json`` prints what result.json holds.

In three dimensions (:class:`~aerotraj.launch.Launch3D`, the six-degree-of-freedom
arrow): ``--crosswind`` blows from left to right, ``--wind-vertical`` upward; the answer
gains the launch azimuth (``azimuth_deg``, right positive: a crosswind from the left is
met by aiming left) and ``drift_in``, the crossrange drift at the target if the arrow
were aimed straight at it with the same elevation. ``--distance`` (line of sight) with
``--inclination`` (uphill positive) replaces ``--range``/``--target-height`` and adds the
horizontal range, the height, the rifleman's horizontal distance and the
angle-compensated distance an archer would dial (:func:`~aerotraj.launch.inclined_shot`).
``result.json`` always has ``azimuth_deg`` and ``drift_in`` (0 in the vertical plane);
a 3-D run also writes ``bow_elevation_views.png``, the flight in top and side view with
the aim line, the wind and the target (the default run's files stay as they were).

:func:`add_launch_arguments`, :func:`launch_data`, :func:`plot_flight` and
:func:`finish` are shared with ``max-range``; the records are the answers' own
(:meth:`~aerotraj.launch.LaunchResult.record`, :meth:`~aerotraj.launch.AimResult.record`).
"""

from __future__ import annotations

import argparse
import math
from dataclasses import replace

from ..launch import Launch3D, LaunchResult, ProjectileLaunch, inclined_shot
from ..models import ARROW_7_3_4
from ..models.wind import Wind
from ..ocp.transcription import SOLVERS
from ..plotting import save_figure, views_figure
from ..units import convert
from ._common import (UsageError, add_output_arguments, finite_float, format_table, make_main, open_output,
                      positive_float, publish, reports_errors)
from .arrow import plot_panels

__all__ = ["add_arguments", "run", "main", "add_launch_arguments", "add_wind_arguments", "launch_data", "console_wind",
           "plot_flight", "finish"]

PROG = "aerotraj bow-elevation"


def add_launch_arguments(parser: argparse.ArgumentParser) -> None:
    """``--target-height``, ``--speed`` and ``--wind`` (shared with ``max-range``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    """
    parser.add_argument("--target-height", type=finite_float, default=0.0, metavar="IN",
                        help="target height above the launch point [in] (default 0)")
    parser.add_argument("--speed", type=positive_float, default=None, metavar="FT/S",
                        help="launch speed relative to the ground [ft/s] (default 210, Example 7.3.4)")
    parser.add_argument("--wind", type=finite_float, default=0.0, metavar="FT/S",
                        help="constant horizontal wind [ft/s], headwind positive (default 0)")


def add_wind_arguments(parser: argparse.ArgumentParser) -> None:
    """``--crosswind`` and ``--wind-vertical`` (shared with ``sight-tape``).

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    """
    parser.add_argument("--crosswind", type=finite_float, default=0.0, metavar="FT/S",
                        help="crosswind [ft/s], from left to right positive (default 0; 3-D, 6-DOF arrow)")
    parser.add_argument("--wind-vertical", type=finite_float, default=0.0, metavar="FT/S",
                        help="vertical wind [ft/s], upward positive (default 0; 3-D, 6-DOF arrow)")


def launch_data(args: argparse.Namespace) -> dict:
    """Keyword arguments of :class:`ProjectileLaunch` methods from the parsed options (ft).

    A tailwind at least as fast as the launch speed is refused: the air would overtake the
    arrow from behind (airspeed ``speed + wind <= 0`` along a level axis, 7.3.13), outside
    the small-angle-of-attack model 7.3.35.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    speed = args.speed if args.speed is not None else ARROW_7_3_4.V0
    if not speed + args.wind > 0:
        raise UsageError(f"--wind {args.wind:g}: a tailwind at least as fast as the launch speed ({speed:g} ft/s) "
                         f"overtakes the arrow (airspeed {speed + args.wind:g} ft/s at a level launch); the arrow "
                         f"model 7.3.35 needs speed + wind > 0: give a weaker tailwind or a faster --speed")
    return {"height": convert(args.target_height, "in", "ft"), "speed": args.speed, "wind": console_wind(args)}


def console_wind(args: argparse.Namespace) -> Wind:
    """The :class:`~aerotraj.models.Wind` of the console's wind options: the one place they are read.

    ``--wind`` is the headwind as archers say it (against the shot positive, ``V_wx = −wind``),
    ``--crosswind`` from left to right (``V_wy``), ``--wind-vertical`` upward (``V_wz = −up``);
    a command without the last two has them zero.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    return Wind(head=args.wind, cross=getattr(args, "crosswind", 0.0), vertical=getattr(args, "wind_vertical", 0.0))


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``aerotraj bow-elevation``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser (or subcommand parser) to add the options to.
    """
    parser.add_argument("--range", type=positive_float, default=None, metavar="YD",
                        help="downrange distance of the target [yd] (default 100)")
    add_launch_arguments(parser)
    add_wind_arguments(parser)
    parser.add_argument("--distance", type=positive_float, default=None, metavar="YD",
                        help="line-of-sight distance of the target [yd], with --inclination, instead of "
                             "--range and --target-height")
    parser.add_argument("--inclination", type=finite_float, default=None, metavar="DEG",
                        help="inclination of the line of sight [deg], uphill positive (with --distance)")
    parser.add_argument("--arc", choices=("low", "high"), default="low",
                        help="low or high arc (default low)")
    parser.add_argument("--solver", choices=SOLVERS, default="ipopt",
                        help="solver of the collocation equations: ipopt (default), newton (the square "
                             "system by Newton, Ipopt if that fails) or auto")
    add_output_arguments(parser, "bow_elevation.png")


def plot_flight(result: LaunchResult, path, title: str) -> None:
    """The Example 7.3.4 panels of the answer (:func:`~aerotraj.apps.arrow.plot_panels`).

    A target problem marks its target; a maximum-range problem (the range is a decision
    variable) marks its landing point.

    Parameters
    ----------
    result : LaunchResult
        A solved launch problem.
    path : str or Path
        The image file to write.
    title : str
        Figure title.
    """
    point = (result.range, result.height)
    landing = "R" in result.solution.variables
    plot_panels(result.solution.resample(301), path, title, target=None if landing else point,
                landing=point if landing else None)


def finish(args: argparse.Namespace, prog: str, result: LaunchResult, record: dict, text: str | None, out,
           plot_name: str, title: str | None) -> int:
    """The end of a launch app: the answer ``text`` and the solver's message, or why there is
    no answer; with ``out`` (:func:`~aerotraj.apps._common.open_output`), the plot
    ``plot_name`` titled ``title`` (if solved) and ``result.json``, committed as one set
    (:func:`~aerotraj.apps._common.publish`). Returns the exit status, 0 if
    ``result.success`` and 1 if not.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    prog : str
        Program name for the "no answer" line.
    result : LaunchResult
        The answer (or the failure).
    record : dict
        The ``result.json`` record (:meth:`~aerotraj.launch.LaunchResult.record`).
    text : str or None
        The answer as printed text (a table), or None.
    out : output set or None
        From :func:`~aerotraj.apps._common.open_output`, or None to write nothing.
    plot_name : str
        File name of the plot in the output set.
    title : str or None
        Plot title.
    """
    if result.success and out is not None:
        with out.path(plot_name) as tmp:
            plot_flight(result, tmp, title)
    if result.success:
        text = f"{text}\n{result.message}" if text else result.message
    return publish(args, record, text, out, success=result.success, message=result.message, prog=prog)


def _check_combination(args: argparse.Namespace) -> None:
    """Refuse --distance/--inclination without each other or with --range/--target-height (exit 2)."""
    if (args.distance is None) != (args.inclination is None):
        raise UsageError("--distance and --inclination go together: give both (line of sight), or --range instead")
    if args.distance is not None and (args.range is not None or args.target_height != 0.0):
        raise UsageError("--distance/--inclination replace --range/--target-height: give one pair or the other")
    if args.inclination is not None and not -90.0 < args.inclination < 90.0:
        raise UsageError(f"--inclination must lie strictly between -90 and 90 degrees, got {args.inclination:g}")


def _run_3d(args: argparse.Namespace, out) -> int:
    """The 6-DOF answer: crosswind, vertical wind, or a line-of-sight target."""
    wind = console_wind(args)
    launch = Launch3D(wind=wind, speed=args.speed, solver=args.solver)
    shot = None
    if args.distance is not None:
        shot = inclined_shot(launch, convert(args.distance, "yd", "ft"), math.radians(args.inclination), arc=args.arc)
        aim = shot.aim
    else:
        aim = launch.aim(convert(args.range or 100.0, "yd", "ft"), 0.0, convert(args.target_height, "in", "ft"),
                         arc=args.arc)
    drift = launch.drift(aim) if aim.success else math.nan
    if aim.success and aim.max_range is None:            # the direct low-arc solve skips it; report it
        best = launch.max_range(aim.bearing, height=aim.height)
        aim = replace(aim, max_range=best.max_range if best.success else None)
    record = aim.record(drift)
    if shot is not None:
        record.update({**shot.record(), "distance_yd": args.distance, "inclination_deg": args.inclination})
    text = None
    if aim.success:
        where = (f"{args.distance:g} yd along a line of sight inclined {args.inclination:g}°" if shot is not None
                 else f"{args.range or 100.0:g} yd downrange, {args.target_height:g} in above the launch point")
        rows = [["launch elevation θ0 [deg]", f"{record['elevation_deg']:.9f}"],
                ["launch azimuth ψ0 [deg] (right +)", f"{record['azimuth_deg']:.9f}"],
                ["time of flight [s]", f"{record['time_of_flight_s']:.6f}"],
                ["airspeed at the target [ft/s]", f"{record['speed_ft_s']:.4f}"],
                ["drift if aimed straight [in]", f"{record['drift_in']:.4f}"],
                ["re-simulated miss, height above target [in]", f"{record['miss_in']:.3e}"],
                ["re-simulated miss, right of target [in]", f"{record['crossrange_miss_in']:.3e}"]]
        if shot is not None:
            rows += [["horizontal range [yd]", f"{record['horizontal_range_yd']:.4f}"],
                     ["height of the target [in]", f"{record['height_in']:.4f}"],
                     ["horizontal distance (rifleman) [yd]", f"{record['rifleman_distance_yd']:.4f}"],
                     ["angle-compensated distance [yd]", "—" if record["compensated_distance_yd"] is None
                      else f"{record['compensated_distance_yd']:.4f}"]]

        text = "\n".join([f"bow elevation and azimuth for a target {where} ({args.arc} arc), wind {args.wind:g} "
                           f"ft/s head, {args.crosswind:g} ft/s cross, {args.wind_vertical:g} ft/s up (6-DOF arrow):",
                           format_table(["quantity", "value"], rows), aim.message]
                         + ([shot.message] if shot is not None and record["compensated_distance_yd"] is None else []))
        if out is not None:
            title = (f"arrow at {launch.speed:g} ft/s, θ0 = {record['elevation_deg']:.4f}°, "
                     f"ψ0 = {record['azimuth_deg']:.4f}° ({args.arc} arc)")
            with out.path("bow_elevation.png") as tmp:
                plot_panels(aim.solution.resample(301), tmp, title, target=(aim.distance, aim.height))
            with out.path("bow_elevation_views.png") as tmp:
                save_figure(views_figure(aim.track(), title, elevation=aim.elevation, azimuth=aim.azimuth,
                                         target=(aim.range, aim.crossrange, aim.height), wind=tuple(wind.at(0.0)),
                                         line_of_sight=None if shot is None else shot.inclination), tmp, dpi=110)
    return publish(args, record, text, out, success=aim.success, message=aim.message, prog=PROG)


@reports_errors(PROG)
def run(args: argparse.Namespace) -> int:
    """Solve, verify, print, and write the result files; exit status 1 if no answer, 2 if bad input.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    out = open_output(args.out)
    _check_combination(args)
    if args.crosswind != 0.0 or args.wind_vertical != 0.0 or args.distance is not None:
        launch_data(args)                                  # the same refusal of an overtaking tailwind
        return _run_3d(args, out)
    args.range = 100.0 if args.range is None else args.range
    launch = ProjectileLaunch(solver=args.solver)
    R = convert(args.range, "yd", "ft")
    result = launch.elevation(R, arc=args.arc, **launch_data(args))
    if result.success and result.max_range is None:       # the direct low-arc solve skips it; report it
        best = launch.max_range(**launch_data(args))
        result = replace(result, max_range=best.max_range if best.success else None)
    record = result.record()
    record.update({"azimuth_deg": 0.0 if result.success else None, "drift_in": 0.0 if result.success else None})
    title = text = None
    if result.success:
        text = "\n".join([
            f"bow elevation for a target {args.range:g} yd downrange, {args.target_height:g} in above the "
            f"launch point ({args.arc} arc):",
            format_table(["quantity", "value"], [
                ["launch elevation θ0 [deg]", f"{record['elevation_deg']:.9f}"],
                ["time of flight [s]", f"{record['time_of_flight_s']:.6f}"],
                ["airspeed at the target [ft/s]", f"{record['speed_ft_s']:.4f}"],
                ["elevation angle at the target [deg]", f"{record['theta_deg']:.4f}"],
                ["angle of attack at the target [deg]", f"{record['alpha_deg']:.5f}"],
                ["re-simulated miss, height above target [in]", f"{record['miss_in']:.3e}"],
            ])])
        title = (f"arrow at {args.speed or launch.case.V0:g} ft/s, θ0 = {record['elevation_deg']:.4f}° "
                 f"({args.arc} arc)")
    return finish(args, PROG, result, record, text, out, "bow_elevation.png", title)


main = make_main(add_arguments, run, prog="bow_elevation.py", description=__doc__.splitlines()[0])
