"""A bow-sight tape: elevation (and azimuth in a wind) for a list of distances.

Each mark is a shot of :class:`Launch3D` at its distance (level ground, or line of sight
with an inclination, placed as :func:`~aerotraj.launch.inclined.inclined_shot` does);
consecutive marks are warm re-solves of the same configuration. The gap of a mark is
its elevation minus that of the previous mark: the spacing of the marks on the sight.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..ocp import ProblemError
from ..units import convert
from .aim import AimResult, Launch3D
from .inclined import check_inclination

__all__ = ["SightMark", "SightTape", "sight_tape", "mark_distances"]


@dataclass(frozen=True)
class SightMark:
    """One mark of a sight tape (radians, feet, seconds).

    Attributes
    ----------
    distance : float
        Distance of the mark [ft] (line of sight for an inclined tape).
    elevation, azimuth : float
        Launch elevation and azimuth [rad] (NaN if the shot failed).
    gap : float
        Elevation minus that of the previous mark [rad] (NaN for the first).
    time_of_flight : float
        [s].
    aim : AimResult
        The solved shot.
    """

    distance: float
    elevation: float
    azimuth: float
    gap: float
    time_of_flight: float
    aim: AimResult


@dataclass(frozen=True)
class SightTape:
    """The marks of a sight tape, in the order of the distances.

    Attributes
    ----------
    marks : tuple of SightMark
        One per distance.
    inclination : float
        Inclination of the lines of sight [rad] (0: level ground).
    """

    marks: tuple
    inclination: float = 0.0

    @property
    def success(self) -> bool:
        """Every mark was solved."""
        return all(m.aim.success for m in self.marks)

    def records(self) -> list[dict]:
        """The marks as JSON records (yards, degrees, seconds; ``None`` where there is no number)."""
        def number(x):
            return float(x) if math.isfinite(x) else None

        return [{"distance_yd": number(convert(m.distance, "ft", "yd")),
                 "elevation_deg": number(math.degrees(m.elevation)),
                 "azimuth_deg": number(math.degrees(m.azimuth)),
                 "gap_deg": number(math.degrees(m.gap)),
                 "time_of_flight_s": number(m.time_of_flight)} for m in self.marks]

    def rows(self) -> list[list[str]]:
        """Table rows: distance [yd], elevation, azimuth, gap [deg], time of flight [s]."""
        def fmt(x, spec):
            return "—" if x is None else format(x, spec)

        return [[fmt(r["distance_yd"], "g"), fmt(r["elevation_deg"], ".6f"), fmt(r["azimuth_deg"], ".6f"),
                 fmt(r["gap_deg"], ".6f"), fmt(r["time_of_flight_s"], ".4f")] for r in self.records()]


def mark_distances(start: float, stop: float, step: float) -> list[float]:
    """The distances of the marks ``start, start + step, …`` up to ``stop`` (kept when reached to rounding).

    The count is ``floor((stop − start)/step) + 1`` with a relative allowance of 1e-9, so
    that a quotient such as ``(0.7 − 0.1)/0.1 = 5.999…`` keeps its last mark.

    Parameters
    ----------
    start, stop, step : float
        First and last distance and the spacing, in any one unit (``step > 0``, ``stop ≥ start``).
    """
    for name, value in (("start", start), ("stop", stop), ("step", step)):
        if not math.isfinite(value):
            raise ProblemError(f"{name} must be finite, got {value}")
    if not step > 0:
        raise ProblemError(f"step must be positive, got {step}")
    if stop < start:
        raise ProblemError(f"stop {stop:g} must not be below start {start:g}")
    count = int(math.floor((stop - start) / step * (1.0 + 1e-9) + 1e-9)) + 1
    return [start + k * step for k in range(count)]


def sight_tape(launch: Launch3D, distances, *, inclination: float = 0.0, arc: str = "low",
               progress=None) -> SightTape:
    """Sight marks of a launch configuration for a list of distances.

    Parameters
    ----------
    launch : Launch3D
        Projectile, speed and wind.
    distances : sequence of float
        Distances of the marks [ft], positive (horizontal, or line of sight when
        ``inclination`` is not 0).
    inclination : float
        Inclination of the lines of sight [rad], positive uphill.
    arc : {"low", "high"}
        Low or high arc.
    progress : callable, optional
        ``progress(done, total)`` after each mark.

    Returns
    -------
    SightTape
        A mark that could not be solved has NaN figures and its aim's message.
    """
    check_inclination(inclination)
    distances = [float(d) for d in distances]
    if not distances:
        raise ProblemError("distances: give at least one distance")
    bad = [d for d in distances if not (math.isfinite(d) and d > 0)]
    if bad:
        raise ProblemError(f"distances must be positive, got {bad[0]} ft")
    marks, previous = [], math.nan
    for k, d in enumerate(distances):
        aim = launch.aim(d * math.cos(inclination), 0.0, d * math.sin(inclination), arc=arc)   # as inclined_shot
        marks.append(SightMark(d, aim.elevation, aim.azimuth, aim.elevation - previous, aim.time_of_flight, aim))
        previous = aim.elevation
        if progress is not None:
            progress(k + 1, len(distances))
    return SightTape(tuple(marks), inclination)
