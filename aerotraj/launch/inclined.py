"""Uphill and downhill shots: a target given by line-of-sight distance and inclination.

A rangefinder gives the line-of-sight distance ``d`` and the inclination ``i`` of the
line of sight (positive uphill), so the target lies at the horizontal range
``R = d cos i`` and the height ``H = d sin i``. The shot is solved for that point
(:meth:`Launch3D.aim`), and the archer's two dial figures are reported:

* the **horizontal distance** ``d cos i`` (the "rifleman's rule": gravity acts across the
  horizontal projection of the flight), and
* the **angle-compensated distance** ``D_c``: the level-ground distance whose sight
  setting is the same as this shot's. The sight setting is the angle between the arrow
  and the line of sight, ``θ0 − i``; ``D_c`` solves ``θ_level(D_c) = θ0 − i`` (secant
  iterations on warm re-solves of the level-ground aim). With drag and in still air it
  lies close to, but not exactly at, the rifleman's figure.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..models.wind import Wind
from ..ocp import ProblemError
from ..units import convert
from .aim import AimResult, Launch3D
from .base import json_number

__all__ = ["InclinedShot", "inclined_shot", "check_inclination"]

#: Secant iterations and tolerance [rad] of the angle-compensated distance (Ipopt solves to about 1e-10 rad).
SECANT_STEPS, SECANT_TOL = 30, 1e-9


@dataclass(frozen=True)
class InclinedShot:
    """An uphill or downhill shot (radians and feet).

    Attributes
    ----------
    distance : float
        Line-of-sight distance [ft].
    inclination : float
        Inclination of the line of sight, positive uphill [rad].
    range, height : float
        Horizontal range ``d cos i`` and height ``d sin i`` of the target [ft].
    aim : AimResult
        The solved shot (elevation from the horizontal, azimuth).
    sight_angle : float
        ``θ0 − i``, the angle between the arrow and the line of sight [rad].
    compensated_distance : float
        Level-ground distance with the same sight angle [ft] (NaN if none was found: the
        shot itself stands, and ``message`` says why the figure is unavailable).
    message : str
        How the compensated distance was found, or why not.
    """

    distance: float
    inclination: float
    range: float
    height: float
    aim: AimResult
    sight_angle: float
    compensated_distance: float
    message: str

    @property
    def success(self) -> bool:
        """The shot was solved."""
        return self.aim.success

    @property
    def rifleman_distance(self) -> float:
        """The horizontal distance ``d cos i`` [ft] (the rifleman's rule)."""
        return self.range

    def record(self) -> dict:
        """The shot's own figures as JSON (yards, inches, degrees; ``None`` where no number).

        ``compensated_distance_note`` says how the compensated distance was found, or why
        it is unavailable.
        """
        return {"distance_yd": json_number(convert(self.distance, "ft", "yd")),
                "inclination_deg": json_number(math.degrees(self.inclination)),
                "horizontal_range_yd": json_number(convert(self.range, "ft", "yd")),
                "height_in": json_number(convert(self.height, "ft", "in")),
                "rifleman_distance_yd": json_number(convert(self.rifleman_distance, "ft", "yd")),
                "compensated_distance_yd": json_number(convert(self.compensated_distance, "ft", "yd")),
                "compensated_distance_note": self.message,
                "sight_angle_deg": json_number(math.degrees(self.sight_angle))}


def check_inclination(inclination: float) -> None:
    """Refuse an inclination of a line of sight outside (−90°, 90°) (one check for every launch caller).

    Parameters
    ----------
    inclination : float
        Inclination of the line of sight [rad], positive uphill.
    """
    if not (math.isfinite(inclination) and abs(inclination) < 0.5 * math.pi):
        raise ProblemError(f"inclination must lie strictly between -90° and 90° (it is given in radians: "
                           f"between -{0.5 * math.pi:.6f} and {0.5 * math.pi:.6f}), got {inclination} rad "
                           f"= {math.degrees(inclination)}°; use math.radians(degrees)")


def inclined_shot(launch: Launch3D, distance: float, inclination: float, *, crossrange: float = 0.0,
                  arc: str = "low", wind: Wind | None = None) -> InclinedShot:
    """Solve a shot at line-of-sight ``distance`` and ``inclination``.

    Parameters
    ----------
    launch : Launch3D
        The launch configuration (projectile, speed, wind).
    distance : float
        Line-of-sight distance [ft], positive.
    inclination : float
        Inclination of the line of sight [rad], positive uphill, inside (−90°, 90°).
    crossrange : float
        Offset of the target to the right [ft].
    arc : {"low", "high"}
        Low or high arc.
    wind : Wind, optional
        Another wind vector of the configuration's profile.

    Returns
    -------
    InclinedShot
    """
    if not (math.isfinite(distance) and distance > 0):
        raise ProblemError(f"distance must be a positive line-of-sight distance, got {distance} ft")
    check_inclination(inclination)
    R, H = distance * math.cos(inclination), distance * math.sin(inclination)
    aim = launch.aim(R, crossrange, H, arc=arc, wind=wind)
    if not aim.success:
        return InclinedShot(distance, inclination, R, H, aim, math.nan, math.nan, aim.message)
    sight = aim.elevation - inclination
    if inclination == 0.0:
        return InclinedShot(distance, inclination, R, H, aim, sight, R, "level shot")
    D_c, message = _level_distance(launch, sight, R, arc, wind)
    return InclinedShot(distance, inclination, R, H, aim, sight, D_c, message)


def _level_distance(launch: Launch3D, sight: float, start: float, arc: str, wind) -> tuple[float, str]:
    """The level distance whose elevation is ``sight`` (secant method from ``start``)."""
    if sight <= 0.0:
        return math.nan, (f"the sight angle {math.degrees(sight):.4f}° is not above the line of sight: no level "
                          f"distance has it")

    class Unavailable(Exception):
        pass

    def miss(D):
        try:
            res = launch.aim(D, 0.0, 0.0, arc=arc, wind=wind)
        except ProblemError as err:              # a secant step outside the model (beyond the mesh cap)
            raise Unavailable(f"the level shot at {D:.6g} ft is refused: {err}") from None
        if not res.success:
            raise Unavailable(f"the level shot at {D:.6g} ft has no {arc}-arc answer: {res.message}")
        return res.elevation - sight

    try:
        a, b = start, start * 1.02
        fa, fb = miss(a), miss(b)
        for step in range(SECANT_STEPS):
            if abs(fb) <= SECANT_TOL:
                return b, f"secant method, {step} steps"
            if fb == fa:
                break
            a, b, fa = b, max(b - fb * (b - a) / (fb - fa), 1e-3 * start), fb
            fb = miss(b)
    except Unavailable as why:
        return math.nan, (f"angle-compensated distance unavailable: no level {arc}-arc shot with the sight angle "
                          f"{math.degrees(sight):.4f}° was found ({why})")
    if abs(fb) <= SECANT_TOL:
        return b, f"secant method, {SECANT_STEPS} steps"
    return math.nan, f"the secant method did not converge (last miss {math.degrees(fb):.3g}°)"
