"""Monte Carlo dispersion of the Example 7.3.4 arrow at a target: where do the arrows land?

``aerotraj dispersion [--range YD] [--target-height IN] [--speed FT/S] [--wind FT/S]
[--crosswind FT/S] [--wind-vertical FT/S] [--samples N] [--speed-sd FT/S] [--elevation-sd DEG]
[--azimuth-sd DEG] [--wind-sd FT/S] [--seed N]
[--workers N | --scheduler ADDRESS] [--target-radius IN] [--json] [--out DIR]``

Aims at the target first (the low-arc bow elevation of ``aerotraj bow-elevation``; with
``--crosswind`` or ``--wind-vertical`` its elevation and azimuth for that wind), then
flies ``--samples`` launches of the six-degree-of-freedom arrow whose speed, elevation,
azimuth and horizontal wind (along and across the range, each with ``--wind-sd``)
scatter normally about the aimed launch (:mod:`aerotraj.dispersion`: the compiled batch
engine, checked against CVODES; reproducible from ``--seed`` however the work is split).
Prints the statistics of the impact height, crossrange, time of flight, speed and angle
at the target plane beside the linear-covariance estimate, the 95 % impact ellipse, and
the probability of hitting a circle of ``--target-radius``
(default 4.8 in, the gold of a 122-cm target face) centred on the aim point.
``--workers N`` runs the chunks on a Dask ``LocalCluster`` of N processes,
``--scheduler ADDRESS`` on an existing cluster (Dask: ``pip install 'aerotraj[distributed]'``).
With ``--out`` the app writes ``result.json`` and ``dispersion.png`` (impact scatter with
the ellipse and the target, histogram of the impact height, fan of 30 trajectories).
``--json`` prints what ``result.json`` holds; a progress bar shows on a terminal (not with ``--quiet``).
"""

from __future__ import annotations

import argparse
import math

from ..dispersion import Dispersion, DispersionError, Normal, SpatialLaunch
from ..parallel import DistributedUnavailable
from ..plotting import dispersion_figure, save_figure
from ..units import convert
from ._common import (UsageError, add_cluster_arguments, add_output_arguments, check_cluster, count, finite_float,
                      format_table, make_main, open_output, positive_float, progress_bar, publish, reports_errors)
from .bow_elevation import add_launch_arguments, add_wind_arguments, launch_data

__all__ = ["add_arguments", "run", "main", "result_json", "MAX_SAMPLES"]

PROG = "aerotraj dispersion"
#: Most samples a run accepts: the per-sample results and deviations it keeps (about ten
#: numbers a flight) take 0.4 GB at this count; the work itself is bounded by the chunks.
MAX_SAMPLES = 5_000_000
#: Trajectories in the fan of the figure.
FAN = 30


def _spread(text: str) -> float:
    value = finite_float(text)
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} is a standard deviation: it must be ≥ 0")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """Options of ``aerotraj dispersion``.

    Parameters
    ----------
    parser : argparse.ArgumentParser
        The parser to add them to.
    """
    parser.add_argument("--range", type=positive_float, default=100.0, metavar="YD",
                        help="downrange distance of the target [yd] (default 100)")
    add_launch_arguments(parser)
    add_wind_arguments(parser)
    parser.add_argument("--samples", type=count(2, MAX_SAMPLES, "samples"), default=10_000, metavar="N",
                        help=f"Monte Carlo samples (default 10000, at most {MAX_SAMPLES})")
    parser.add_argument("--speed-sd", type=_spread, default=3.0, metavar="FT/S",
                        help="standard deviation of the launch speed [ft/s] (default 3)")
    parser.add_argument("--elevation-sd", type=_spread, default=0.1, metavar="DEG",
                        help="standard deviation of the launch elevation [deg] (default 0.1)")
    parser.add_argument("--azimuth-sd", type=_spread, default=0.1, metavar="DEG",
                        help="standard deviation of the launch azimuth [deg] (default 0.1)")
    parser.add_argument("--wind-sd", type=_spread, default=0.0, metavar="FT/S",
                        help="standard deviation of each horizontal wind component, along and across the "
                             "range [ft/s] (default 0)")
    parser.add_argument("--seed", type=count(0, 2**63 - 1, "as a seed"), default=0, metavar="N",
                        help="seed of the samples (default 0)")
    add_cluster_arguments(parser, "the chunks of samples")
    parser.add_argument("--target-radius", type=positive_float, default=4.8, metavar="IN",
                        help="radius of the target circle for the hit probability [in] (default 4.8)")
    add_output_arguments(parser, "dispersion.png")


def _inches(stats: dict) -> dict:
    return {k: convert(v, "ft", "in") for k, v in stats.items()}


def _degrees(stats: dict) -> dict:
    return {k: math.degrees(v) for k, v in stats.items()}


def result_json(args: argparse.Namespace, study: Dispersion, result, linear) -> dict:
    """The ``result.json`` record: per-result ``{"mean", "sd", "p05", "p50", "p95"}`` in inches,
    seconds, ft/s and degrees, the linear-covariance sd beside, the hit probability and the seed.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    study : Dispersion
        The study that ran.
    result : DispersionResult
        Its Monte Carlo result.
    linear : LinearEstimate
        Its linear-covariance estimate.
    """
    radius_ft = convert(args.target_radius, "in", "ft")
    p_hit, p_se = result.hit_probability(radius_ft)
    ell = result.ellipse(0.95)
    return {
        "success": True,
        "samples": result.samples,
        "seed": result.seed,
        "range_yd": args.range,
        "target_height_in": args.target_height,
        "elevation_deg": math.degrees(study.launch.elevation),
        "azimuth_deg": math.degrees(study.launch.azimuth),
        "wind_ft_s": [study.launch.wind_x, study.launch.wind_y, study.launch.wind_z],   # V_wx, V_wy, V_wz (7.3.14)
        "dispersions": {"speed_sd_ft_s": args.speed_sd, "elevation_sd_deg": args.elevation_sd,
                        "azimuth_sd_deg": args.azimuth_sd, "wind_sd_ft_s": args.wind_sd},
        "model": "6-DOF arrow (quaternion 7.2.20, axisymmetric 7.3.33), range domain",
        "impact_height_in": _inches(result.summary("height")),
        "impact_crossrange_in": _inches(result.summary("crossrange")),
        "time_of_flight_s": result.summary("time"),
        "impact_speed_ft_s": result.summary("speed"),
        "impact_angle_deg": _degrees(result.summary("angle")),
        "ellipse_95": {"semi_major_in": convert(ell["semi_axes"][0], "ft", "in"),
                       "semi_minor_in": convert(ell["semi_axes"][1], "ft", "in"),
                       "angle_deg": math.degrees(ell["angle"])},
        "target_radius_in": args.target_radius,
        "hit_probability": p_hit,
        "hit_probability_se": p_se,
        "linear": {"impact_height_sd_in": convert(linear.sd("height"), "ft", "in"),
                   "impact_crossrange_sd_in": convert(linear.sd("crossrange"), "ft", "in"),
                   "time_of_flight_sd_s": linear.sd("time"), "impact_speed_sd_ft_s": linear.sd("speed"),
                   "impact_angle_sd_deg": math.degrees(linear.sd("angle"))},
        "engine": {"method": "RK4 (range domain), compiled", "steps": result.steps,
                   "checked_flights": list(result.check.flights),
                   "max_height_error_ft": result.check.errors["h"], "tolerance_ft": result.check.tolerance["h"]},
    }


def _table(record: dict) -> str:
    rows = []
    for key, label, fmt in (("impact_height_in", "impact height [in]", ".3f"),
                            ("impact_crossrange_in", "crossrange [in]", ".3f"),
                            ("time_of_flight_s", "time of flight [s]", ".5f"),
                            ("impact_speed_ft_s", "speed [ft/s]", ".3f"),
                            ("impact_angle_deg", "angle [deg]", ".4f")):
        s = record[key]
        rows.append([label] + [f"{s[k]:{fmt}}" for k in ("mean", "sd", "p05", "p50", "p95")])
    linear = record["linear"]
    rows[0].append(f"{linear['impact_height_sd_in']:.3f}")
    rows[1].append(f"{linear['impact_crossrange_sd_in']:.3f}")
    rows[2].append(f"{linear['time_of_flight_sd_s']:.5f}")
    rows[3].append(f"{linear['impact_speed_sd_ft_s']:.3f}")
    rows[4].append(f"{linear['impact_angle_sd_deg']:.4f}")
    return format_table(["at the target plane", "mean", "sd", "p05", "p50", "p95", "linear sd"], rows)


@reports_errors(PROG)
def run(args: argparse.Namespace) -> int:
    """Aim, fly the samples, print the statistics and write the result files.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed options.
    """
    check_cluster(args)                                             # before the work, not after
    out = open_output(args.out)
    try:
        launch = SpatialLaunch.aimed(convert(args.range, "yd", "ft"), **launch_data(args))
    except DispersionError as err:                                  # the target is out of reach
        return publish(args, {"success": False, "message": str(err), "samples": args.samples, "seed": args.seed},
                       None, out, success=False, message=str(err), prog=PROG)
    spreads = {"speed": Normal(args.speed_sd), "elevation": Normal(math.radians(args.elevation_sd)),
               "azimuth": Normal(math.radians(args.azimuth_sd)), "wind_x": Normal(args.wind_sd),
               "wind_y": Normal(args.wind_sd)}
    study = Dispersion(launch, {k: v for k, v in spreads.items() if v.sd > 0}, samples=args.samples, seed=args.seed)
    try:
        result = study.run(workers=args.workers, scheduler=args.scheduler,
                           progress=progress_bar("dispersion", quiet=args.quiet))
    except (DistributedUnavailable, ConnectionError) as err:       # no Dask, or no scheduler there
        raise UsageError(str(err)) from None
    linear = study.linear()
    record = result_json(args, study, result, linear)
    ell = record["ellipse_95"]
    text = "\n".join([
        f"dispersion of {result.samples} arrows aimed at θ0 = {record['elevation_deg']:.6f}° for a target "
        f"{args.range:g} yd downrange (seed {result.seed}; sd: speed {args.speed_sd:g} ft/s, elevation "
        f"{args.elevation_sd:g}°, azimuth {args.azimuth_sd:g}°, wind {args.wind_sd:g} ft/s):",
        _table(record),
        f"95 % impact ellipse: semi-axes {ell['semi_major_in']:.3f} in and {ell['semi_minor_in']:.3f} in, "
        f"major axis at {ell['angle_deg']:.2f}° from the crossrange axis",
        f"hit probability (r = {args.target_radius:g} in): {record['hit_probability']:.4f} "
        f"± {record['hit_probability_se']:.4f}",
        f"engine: RK4, {result.steps} steps; height error against CVODES on {len(result.check.flights)} flights "
        f"{record['engine']['max_height_error_ft']:.2e} ft (tolerance {record['engine']['tolerance_ft']:g} ft)"])
    if out is not None:
        fan = study.trajectories(range(min(FAN, result.samples)))
        with out.path("dispersion.png") as tmp:
            save_figure(dispersion_figure(result, trajectories=fan,
                                          target_radius=convert(args.target_radius, "in", "ft"),
                                          title=f"{result.samples} arrows at {args.range:g} yd (seed {result.seed})"),
                        tmp, dpi=110)
    return publish(args, record, text, out, prog=PROG)


main = make_main(add_arguments, run, prog="dispersion.py", description=__doc__.splitlines()[0])
