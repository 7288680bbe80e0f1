"""Trim: steady flight of a rigid-body model within its limits, sweeps and sensitivities.

A trim is a state and control set at which the body-axis accelerations vanish,
``u̇ = v̇ = ẇ = ṗ = q̇ = ṙ = 0`` (7.2.20), with the Euler rates of the condition
(``φ̇ = θ̇ = 0``, ``ψ̇ = Ω``) and so the body rates of 7.3.17. :func:`trim` solves the nine
trim equations for the attitude and the four controls by Newton's method, within the
limits; :func:`trim_sweep` trims a sequence of conditions, each warm-started from its
neighbour. Sensitivities follow from the implicit function theorem,
``dz/dc = −G_z⁻¹ G_c`` (:meth:`TrimPoint.sensitivity`). A point-mass model
(:func:`aerotraj.models.point_mass_model`) trims in the same way in Level and Climb:
``V̇ = γ̇ = 0`` (PM.1–PM.2) at the condition and a given mass, for α and the throttle.

The package, one job a module (each imports only those listed before it):

* :mod:`~aerotraj.trim.conditions` — :class:`Level`, :class:`Climb`, :class:`Turn`
  (level or climbing), :class:`Sideslip`, :class:`PullUp` and the ninth equation each
  sets (the table of conditions);
* :mod:`~aerotraj.trim.thrust` — the thrust available at the condition's altitude as
  the default thrust limit;
* :mod:`~aerotraj.trim.problem` — the trim equations ``G(z, c, p) = 0`` of one model and
  kind of condition (7.1.13–7.1.15, 7.2.20, 7.3.14, 7.3.17; PM.1–PM.3 of a point mass),
  their scaling, the cached Newton solver, the limits' box on the unknowns, the Ipopt problem of the nearest
  feasible condition and the sensitivities;
* :mod:`~aerotraj.trim.point` — the results, :class:`TrimPoint` and :class:`TrimSweep`;
* :mod:`~aerotraj.trim.messages` — the words: condition, limiting constraint, best
  achievable figure;
* :mod:`~aerotraj.trim.guess` — Newton's starting point (point-mass turn, or the caller's);
* :mod:`~aerotraj.trim.nearest` — when a limit is in the way: the nearest condition that
  can be trimmed within the limits (Ipopt), and the result naming the limiting
  constraint and that best achievable figure;
* this module — :func:`trim`, :func:`trim_sweep` and :func:`trim_at_thrust` (the speed
  at which a given thrust trims).

If the Newton solution breaks a limit (angle of attack, control deflections, thrust
≥ 0 and ≤ T_max; :class:`~aerotraj.aero.aircraft_data.Limits`), the result says which
and gives the best achievable figure, with ``success`` False and ``status``
``"limited"``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Sequence

import numpy as np

from ..aero.aircraft_data import Limits
from ..model import Model, SingularityError
from .conditions import _CONDITIONS, CONDITION_ENTRIES, Climb, Level, PullUp, Sideslip, TrimError, Turn
from .continuation import _continued
from .guess import _initial
from .messages import _describe
from .nearest import _limited
from .point import TrimPoint, TrimSweep, _point
from .problem import _PointMassProblem, _problem, _solved
from .thrust import _default_limits

__all__ = ["Level", "Climb", "Turn", "Sideslip", "PullUp", "TrimPoint", "TrimSweep", "trim", "trim_sweep",
           "trim_at_thrust", "TrimError"]


def _limits_of(model: Model, limits: Limits | None, condition, pv) -> Limits:
    if limits is not None:
        if not isinstance(limits, Limits):
            raise TrimError(f"limits must be an aerotraj.aero.aircraft_data.Limits, got {type(limits).__name__}")
        return limits
    return _default_limits(model, condition.h, dict(zip(model.parameter_names, pv)))


def trim(model: Model, condition, *, guess=None, limits: Limits | None = None, p=None,
         mass: float | None = None) -> TrimPoint:
    """Trim ``model`` in a steady flight condition, within limits.

    Parameters
    ----------
    model : Model
        A 12-state Euler or 13-state quaternion rigid-body model with four controls
        (elevator, aileron, rudder, thrust), such as
        :func:`~aerotraj.models.aircraft.aircraft_model`; or a point-mass model
        (:func:`~aerotraj.models.point_mass.point_mass_model`), trimmed in Level or
        Climb for α and the throttle (and the bank, zero, in 3-D) with ``V̇ = γ̇ = 0``.
    condition : Level, Climb, Turn, Sideslip or PullUp
        The steady flight (model units; angles in radians).
    guess : TrimPoint or mapping, optional
        Starting point: a neighbouring trim (warm start), or some of the unknowns by
        name (``alpha``, ``beta``, ``phi``, ``theta``, ``psi_dot`` and the controls).
    limits : Limits, optional
        Bounds on α, the control deflections and thrust; default the model's data
        file limits (``model.data.limits``) with ``T_max`` lowered to the thrust
        available at the condition's altitude (:mod:`aerotraj.trim.thrust`), or the
        documented defaults. Given explicitly, they are used as they are (no thrust
        available applied: this lifts it).
    p : mapping or sequence, optional
        Parameter overrides (``{"W": 2500.0}``); the rest take their defaults.
    mass : float, optional
        The mass of a point-mass model [kg or slug] (its state ``m``; required there).
        A rigid body's weight is its parameter ``W``.

    Returns
    -------
    TrimPoint
        ``success`` True with residuals below 1e-9 (scaled); otherwise ``status``
        and ``message`` say which limit is in the way and the best achievable figure.

    Raises
    ------
    TrimError
        The model cannot be trimmed this way, or the condition or guess is malformed.
    SingularityError
        The condition lies where the model is invalid (e.g. outside the atmosphere).

    Examples
    --------
    >>> import math
    >>> from aerotraj.models.aircraft import aircraft_model
    >>> point = trim(aircraft_model("navion"), Level(V=176.0, h=0.0))
    >>> round(math.degrees(point["alpha"]), 4), round(point["T"], 1)
    (-0.057, 336.6)
    """
    if not isinstance(condition, _CONDITIONS):
        raise TrimError(f"condition must be Level, Climb, Turn, Sideslip or PullUp, got {type(condition).__name__}")
    problem = _problem(model, condition.kind)
    pv = problem.default_p if p is None and problem.default_p is not None else model.parameter_vector(p)
    limits = _limits_of(model, limits, condition, pv)
    cp = np.r_[condition.vector(), pv, _mass(problem, mass)]
    z0 = _initial(problem, condition, pv, guess)
    try:
        _check_guards(problem, problem.evaluate(z0, cp)[4], condition)  # the condition itself
    except SingularityError:
        near = _below_singular_speed(model, condition, limits, p)
        if near is None:
            raise
        return near
    z = np.asarray(problem.newton(z0, cp)).ravel()
    stats = {"solver": "casadi rootfinder 'newton'", "iterations": problem.newton.stats()["iter_count"]}
    post, start_c = problem.evaluate(z, cp), None
    converged = _solved(post[3])
    if not converged and guess is None:         # far from the reference: a path from an easy trim
        z_path, converged, z_within, c_path, c_within = _continued(problem, condition, cp, limits)
        stats["continuation"] = "reached" if converged else ("stopped" if z_path is not None else "failed")
        if z_path is not None and not converged:
            stats["continuation_reached"] = dict(zip(CONDITION_ENTRIES, c_path.tolist()))
            if "T" in problem.unknown_names and "W" in model.parameter_names:     # how big the forces got
                stats["continuation_reached"]["T_over_W"] = float(
                    z_path[problem.unknown_names.index("T")] / pv[model.parameter_names.index("W")])
            start_c = c_path if z_within is None else c_within
        if z_path is not None:
            z0 = z = z_path if converged or z_within is None else z_within
            post = problem.evaluate(z, cp)
    broken = problem.violations(z, limits) if converged else []
    if converged and not broken:    # a trim beyond the limits (θ = 90° below stall) goes to the search
        _check_guards(problem, post[4], condition)
        return _point(problem, condition, z, cp, limits, True, "converged",
                      f"trimmed: {_describe(model, condition)}", stats, post=post)
    return _limited(problem, condition, z if converged else z0, cp, limits, broken, stats,
                    newton_converged=converged, c_start=start_c,
                    z_guess=z0 if converged else None)


def _mass(problem, mass) -> list[float]:
    """``[mass]`` for a point-mass model (required), ``[]`` for a rigid body (refused)."""
    if not isinstance(problem, _PointMassProblem):
        if mass is not None:
            raise TrimError(f"mass= is for point-mass models; the weight of model {problem.model.name!r} is its "
                            f"parameter W: give p={{'W': ...}}")
        return []
    if mass is None:
        raise TrimError(f"trim of the point-mass model {problem.model.name!r} needs mass= "
                        f"[{problem.model.var('m').unit}], the mass m it flies at")
    return [_finite_positive("trim", "mass", mass)]


def _below_singular_speed(model, condition, limits, p) -> TrimPoint | None:
    """A speed so low the model is singular there (``V -> 0``) is first of all below the stall.

    The trim is asked for a stand-in request at a third of the file's reference speed (low
    enough to be below the stall of any airplane, high enough that the thrust it needs stays
    within the thrust available, so that the binding limit found is the stall);
    if a limit is in the way there (the angle of attack: the stall), the verdict, the
    limit and the minimum trim speed are reported for the request as asked. None if not
    (then the model's own reason stands).
    """
    V_sub = float(getattr(getattr(model, "data", None), "V", 0.0) or 0.0) / 3.0
    if not condition.V < V_sub:
        return None
    stand_in = condition.replace(V=V_sub)
    near = trim(model, stand_in, limits=limits, p=p)
    if near.status != "limited" or not near.achievable.V > V_sub:
        return None
    return dataclasses.replace(near, condition=condition, message=near.message.replace(
        _describe(model, stand_in), _describe(model, condition)))


def _check_guards(problem, values, condition):
    for guard, value in zip(problem.model.guards, values):
        if not value > 0:
            raise SingularityError(f"cannot trim {_describe(problem.model, condition)}: {guard.message}")


def trim_sweep(model: Model, conditions: Sequence, *, guess=None, limits: Limits | None = None,
               p=None, progress=None, mass: float | None = None) -> TrimSweep:
    """Trim a sequence of conditions, each started from its neighbour's trim.

    Parameters
    ----------
    model : Model
        As for :func:`trim`.
    conditions : sequence of conditions
        E.g. ``[Level(V, 0.0) for V in speeds]``; ordered so that neighbours are close.
    guess, limits, p, mass
        As for :func:`trim`; ``guess`` starts the first point only.
    progress : callable, optional
        ``progress(done, total)`` after each point (a console progress bar).

    Returns
    -------
    TrimSweep
        The points in order; a point that fails (limits) does not start the next one.
    """
    points, start = [], guess
    for condition in conditions:
        point = trim(model, condition, guess=start, limits=limits, p=p, mass=mass)
        points.append(point)
        if point.success:
            start = point
        if progress is not None:
            progress(len(points), len(conditions))
    return TrimSweep(tuple(points))


def trim_at_thrust(model: Model, T: float, h: float, gamma: float = 0.0, *, V_guess: float | None = None,
                   limits: Limits | None = None, p=None, tol: float = 1e-10, max_iter: int = 40) -> TrimPoint:
    """Trim at a given thrust: find the airspeed of a steady climb (or level flight) at ``T``.

    Newton's method on the airspeed V solves ``T_trim(V) = T``, with ``T_trim`` the trim
    thrust of :class:`Climb` ``(V, h, gamma)`` and its derivative ``dT/dV`` from the trim
    sensitivity (implicit function theorem, :meth:`TrimPoint.sensitivity`). The thrust
    required has a minimum (the bottom of the drag bucket), so a thrust above it trims at
    two speeds: the root found is the one Newton reaches from ``V_guess`` (default 1.25
    times the data file's reference speed: the fast branch).

    Parameters
    ----------
    model : Model
        As for :func:`trim`.
    T : float
        The thrust control [lbf or N], > 0.
    h : float
        Altitude [ft or m].
    gamma : float
        Flight-path angle [rad]; default 0 (level flight).
    V_guess : float, optional
        Starting airspeed [ft/s or m/s] (picks the branch).
    limits, p
        As for :func:`trim`; the final point is trimmed with them (status ``"limited"``
        if the speed found breaks one, e.g. α beyond stall on the slow branch).
    tol : float
        Relative tolerance on V.
    max_iter : int
        Newton iterations before giving up.

    Returns
    -------
    TrimPoint
        The trim of ``Climb(V, h, gamma)`` (``Level(V, h)`` when gamma is 0) at the
        speed found (``point["V"]``).

    Raises
    ------
    TrimError
        ``T`` not positive, or no speed trims at ``T`` (below the least thrust
        required; the message gives the least thrust found and its speed).
    """
    T = _finite_positive("trim_at_thrust", "T", T)
    V = _finite_positive("trim_at_thrust", "V_guess",
                         V_guess if V_guess is not None else 1.25 * getattr(getattr(model, "data", None), "V", 100.0))
    steady = (lambda V: Level(V, h)) if gamma == 0.0 else (lambda V: Climb(V, h, gamma))
    free = dataclasses.replace(_limits_of(model, limits, steady(V), model.parameter_vector(p)),
                               T_max=None, alpha_max=math.radians(89.0), alpha_min=-math.radians(89.0))
    point, least, why = None, (math.inf, V), f"Newton on V did not converge in {max_iter} iterations"
    for _ in range(max_iter):
        point = trim(model, steady(V), guess=point, limits=free, p=p)
        if not point.success:
            why = f"at V = {V:.5g} no trim exists even without thrust and α limits ({point.message})"
            break
        least = min(least, (point["T"], V))
        slope = point.sensitivity("V")["T"]
        step = -(point["T"] - T) / slope if slope != 0.0 else math.inf
        step = max(-0.3 * V, min(0.3 * V, step))
        V += step
        if abs(step) <= tol * V:
            return trim(model, steady(V), guess=point, limits=limits, p=p)
    force, length = model.var("T").unit, model.var("x_f").unit
    raise TrimError(f"no airspeed trims at T = {T:g} {force}, h = {h:g} {length}, gamma = {math.degrees(gamma):.4g}°: "
                    f"{why}; the least thrust met was {least[0]:.5g} {force} at V = {least[1]:.5g} (a thrust "
                    f"below the least thrust required has no trim): give a larger T or another V_guess")


def _finite_positive(where: str, name: str, value) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise TrimError(f"{where}: {name} must be a number, got {value!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise TrimError(f"{where}: {name} must be a positive finite number, got {value!r}")
    return value
