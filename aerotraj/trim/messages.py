"""Words of the trim results: the condition, the limit in the way, the best achievable figure.

Degrees and the model's units appear only here, at the edge; the messages name each
limit as :class:`~aerotraj.aero.aircraft_data.Limits` does (``alpha_max``, ``de_max``,
``T_max``, ...) and the best achievable figure found by :mod:`aerotraj.trim.nearest`
(minimum or maximum trim speed, steepest climb or descent, largest turn rate, load factor,
bank or sideslip).
"""

from __future__ import annotations

import math

from ..aero.aircraft_data import Limits
from ..model import Model
from .conditions import Climb, Level, PullUp, Sideslip
from .problem import _NEAR_90

__all__: list[str] = []          # package-internal: the messages of aerotraj.trim


#: What a caller of :func:`aerotraj.trim.trim` can try when no trim is found (the console
#: replaces it by its own options).
FAILED_ADVICE = ("try a guess= close to the expected trim, a condition nearer the reference flight, or wider "
                 "limits=")


def _speed_unit(model: Model) -> str:
    return model.var("u" if "u" in model.state_names else "V").unit


def _describe(model: Model, c) -> str:
    length = model.var("x_f" if "x_f" in model.state_names else "h").unit
    speed = f"V = {c.V:.6g} {_speed_unit(model)}, h = {c.h:.6g} {length}"
    if isinstance(c, Level):
        return f"level flight at {speed}"
    if isinstance(c, Climb):
        return f"{'climb' if c.gamma >= 0 else 'descent'} at gamma = {math.degrees(c.gamma):.4g}°, {speed}"
    if isinstance(c, Sideslip):
        return f"steady sideslip at beta = {math.degrees(c.beta):.4g}°, {speed}"
    path = f" at gamma = {math.degrees(c.gamma):.4g}°" if c.gamma else ""
    if isinstance(c, PullUp):
        return f"symmetric pull-up at load factor {c.load_factor:.4g}{path}, {speed}"
    spec = {"bank": f"bank {math.degrees(c.bank or 0):.4g}°",
            "turn_rate": f"turn rate {math.degrees(c.turn_rate or 0):.4g}°/s",
            "load_factor": f"load factor {c.load_factor}"}[c.kind]
    climb = "climbing " if c.gamma > 0 else "descending " if c.gamma < 0 else "level "
    return f"coordinated {climb}turn with {spec}{path}, {speed}"


def _limit_text(model: Model, name: str, limits: Limits) -> str:
    deg = math.degrees
    texts = {
        "alpha_max": f"the angle of attack reaches its {deg(limits.alpha_max):.4g}° limit (alpha_max)",
        "alpha_min": f"the angle of attack reaches its {deg(limits.alpha_min):.4g}° limit (alpha_min)",
        "de_max": f"the elevator reaches its ±{deg(limits.de_max):.4g}° limit (de_max)",
        "da_max": f"the aileron reaches its ±{deg(limits.da_max):.4g}° limit (da_max)",
        "dr_max": f"the rudder reaches its ±{deg(limits.dr_max):.4g}° limit (dr_max)",
        "T_min": "the thrust would have to be negative (thrust >= 0)",
        "throttle_min": "the throttle would have to be negative (throttle >= 0)",
        "throttle_max": "the throttle reaches full thrust (throttle <= 1)",
        "T_max": (f"the thrust reaches its limit T_max = {limits.T_max:g} {model.var('T').unit}"
                  if limits.T_max is not None else "the thrust limit"),
    }
    for angle, what in (("beta", "sideslip"), ("phi", "bank angle"), ("theta", "elevation angle"),
                        ("mu", "bank angle")):
        texts[f"{angle}_min"] = texts[f"{angle}_max"] = f"the {what} reaches ±{deg(_NEAR_90):.0f}°"
    return texts.get(name, name)


def _path_text(model: Model, stats: dict) -> str:
    """Where the continuation from the reference flight stopped (:mod:`aerotraj.trim.continuation`)."""
    c = stats.get("continuation_reached")
    if c is None:
        return ""
    parts = [f"V = {c['V']:.6g} {_speed_unit(model)}"]
    parts += [f"{k} = {math.degrees(c[k]):.4g}°" for k in ("gamma", "beta") if c.get(k)]
    why = "beyond it the trim equations are not solved to the tolerance"
    ratio = c.get("T_over_W")
    if ratio is not None and abs(ratio) > 1e3:
        why = (f"there the thrust is {ratio:.3g} times the weight, and beyond it the rounding of forces that "
               f"large exceeds the trim tolerance (scaled residuals below 1e-9 of the weight, 7.2.20)")
    return (f"; Newton's method followed a path of conditions from the reference flight only up to "
            f"{', '.join(parts)}: {why}")


def _best_text(model: Model, entry: str, best: float, asked: float) -> str:
    higher = best > asked
    if entry == "V":
        return f"{'minimum' if higher else 'maximum'} trim speed ≈ {best:.4g} {_speed_unit(model)}"
    if entry == "gamma":
        if higher:
            what = "steepest achievable descent" if best < 0 else "lowest achievable flight-path angle"
        else:
            what = "steepest achievable climb" if best > 0 else "highest achievable flight-path angle"
        return f"{what} ≈ {math.degrees(best):.4g}°"
    size = "smallest" if abs(best) > abs(asked) else "largest"
    if entry == "turn_rate":
        return f"{size} achievable turn rate ≈ {math.degrees(best):.4g}°/s"
    if entry == "load_factor":
        return f"{size} achievable load factor ≈ {best:.4g}"
    what = {"bank": "bank angle", "beta": "sideslip"}[entry]
    return f"{size} achievable {what} ≈ {math.degrees(best):.4g}°"
