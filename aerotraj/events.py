"""Terminal events of a simulation: the user's stop conditions and the model's guards.

A run ends early when a **stop condition** fires (``Stop("h", 0.0, direction=-1)``: the
height comes down through zero) or fails when a **guard** of the model is reached (the
Euler model's gimbal lock, 7.3.18; ``x_f`` no longer increasing in the range-domain
model, 7.3.37). Both are scalar event functions ``e(x, u, p, s)``:

* a stop on signal ``y`` at value ``v`` has ``e = y − v`` and fires when ``e`` crosses
  zero in its direction (``-1`` descending, ``+1`` ascending, ``0`` either);
* a guard ``g`` (valid while ``g > 0``) fires when ``g`` comes down to zero.

**Detection.** The integrator returns the state on a sampling grid; each event function
``e`` and its rate ``ė = ∂e/∂x · f + ∂e/∂s`` are evaluated at both ends of every
interval. An interval holds an event if ``e`` changes sign the right way, or if ``e``
stays on its valid side at both ends while ``ė`` shows an extremum in between (the
signal may touch the value and come back, as ``|cos θ|`` does at θ = 90°). The sampling
grid is the output grid refined to at least 64 even intervals, and to about one sample
per two CVODES steps when the integrator needs many steps per interval; runs with stop
conditions are sampled chunk by chunk and end in the first chunk holding an event
(:mod:`aerotraj.simulate`). The test of :func:`candidates` is also compiled into
simulate's screen, which counts the intervals it would return for every chunk. A
crossing and a return inside one sampling interval, with no extremum visible in the
rates at its ends (two crossings, or a touch between two kinks of the rate), is not
seen.

**Location.** Inside the interval the event is located on the integrator itself, not
on the samples: :func:`locate` runs a safeguarded Newton iteration on
``G(h) = e(x(s_a + h))`` where ``x(s_a + h)`` comes from a CVODES integration from the
interval start and ``G'(h) = ė`` exactly, starting from the zero of the cubic Hermite
interpolant of ``G`` and ``G'`` at the interval's ends; an extremum is searched first (Illinois
iteration on the rate) and dismissed when the minimum stays on the valid side. The
located point is as accurate as the integration, whatever the sampling grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import casadi as ca
import numpy as np

from .model import Model, ModelInputError

__all__ = ["Stop", "Event", "event_expressions", "signed_pairs", "candidates", "locate", "EventLocationError"]

#: Iteration limit of the root and extremum searches (bisection alone needs ~60 for a double).
MAX_ITERATIONS = 100


class EventLocationError(RuntimeError):
    """The event search did not converge (it should not happen: bisection is the fallback)."""


@dataclass(frozen=True)
class Stop:
    """Stop the run when ``signal`` reaches ``value``.

    Parameters
    ----------
    signal : str
        A state or output of the model (``"x_f"``, ``"h"``, ``"V"``, ...).
    value : float
        The value to stop at, in the signal's unit (radians for angles).
    direction : {-1, 0, 1}
        ``-1``: only while the signal decreases through ``value`` (a descent);
        ``+1``: only while it increases; ``0``: either way. A run that *starts* exactly
        at ``value`` does not stop there: the signal must come from the other side
        (``Stop("h", 0.0, -1)`` after a launch from the ground fires on landing).
    name : str, optional
        Label recorded in the trajectory (default ``"<signal> = <value>"``).

    Examples
    --------
    >>> Stop("x_f", 300.0, direction=+1).name
    'x_f = 300 (ascending)'
    """

    signal: str
    value: float
    direction: int = 0
    name: str | None = None

    def __post_init__(self):
        if not isinstance(self.signal, str) or not self.signal:
            raise ModelInputError(f"Stop: signal must be a state or output name, got {self.signal!r}")
        try:
            value = float(self.value)
        except (TypeError, ValueError):
            raise ModelInputError(f"Stop({self.signal!r}): value must be a number, got {self.value!r}") from None
        if not math.isfinite(value):
            raise ModelInputError(f"Stop({self.signal!r}): value must be finite, got {value}")
        if self.direction not in (-1, 0, 1) or isinstance(self.direction, bool):
            raise ModelInputError(f"Stop({self.signal!r}): direction must be -1 (descending), 0 (either) "
                                  f"or +1 (ascending), got {self.direction!r}")
        object.__setattr__(self, "value", value)
        if self.name is None:
            way = {-1: " (descending)", 0: "", 1: " (ascending)"}[self.direction]
            object.__setattr__(self, "name", f"{self.signal} = {value:g}{way}")


@dataclass(frozen=True)
class Event:
    """One terminal condition of a run.

    Attributes
    ----------
    name : str
        The stop's name or the guard's name.
    kind : {"stop", "guard"}
        A user's stop condition ends the run; a guard makes it fail.
    direction : int
        Crossing direction of the event function that fires (guards: ``-1``).
    stop : Stop or None
        The stop condition (``None`` for a guard).
    message : str
        For a guard, what is wrong and what to do instead.
    """

    name: str
    kind: str
    direction: int
    stop: Stop | None = None
    message: str = ""


def event_expressions(model: Model, stops: Sequence[Stop], u_act: ca.SX, rhs: ca.SX):
    """Event functions and their rates as expressions of ``(x, u, p, s)`` and the stop values.

    Parameters
    ----------
    model : Model
        The model (its states, outputs and guards).
    stops : sequence of Stop
        The user's stop conditions; each signal must be a state or output.
    u_act : SX
        The controls acting on the model: ``model.u`` itself (open loop) or a feedback
        law in ``x, p, s`` (substituted into the event functions).
    rhs : SX
        ``dx/ds`` with the same controls.

    Returns
    -------
    events : tuple of Event
        Stops first, then the guards that depend on the state, controls or ``s``
        (parameter-only guards are checked before the run).
    e, rate : SX
        Column vectors of the event functions and their rates ``de/ds``.
    values : SX
        Symbols of the stop values (an input of the compiled functions, so one
        compiled function serves every value).
    """
    known = model.state_names + model.output_names
    for stop in stops:
        if not isinstance(stop, Stop):
            raise ModelInputError(f"stop: expected Stop(...) conditions, got {stop!r}")
        if stop.signal not in known:
            raise ModelInputError(f"stop: {stop.name!r} is on unknown signal {stop.signal!r}; a stop "
                                  f"condition can watch a state ({', '.join(model.state_names)}) or an "
                                  f"output ({', '.join(model.output_names) or 'none'})")
    values = ca.SX.sym("stop_value", len(stops))
    dynamic = ca.vertcat(model.x, model.u, model.s)
    guards = [g for g in model.guards if ca.depends_on(g.expr, dynamic)]
    events = tuple(Event(s.name, "stop", s.direction, s) for s in stops) + tuple(
        Event(g.name, "guard", -1, None, g.message) for g in guards)
    exprs = [model[s.signal] - values[i] for i, s in enumerate(stops)] + [g.expr for g in guards]
    e = ca.vertcat(*exprs) if exprs else ca.SX(0, 1)
    e = ca.substitute(e, model.u, u_act)
    rate = ca.jtimes(e, model.x, rhs) + ca.jacobian(e, model.s) if exprs else ca.SX(0, 1)
    return events, ca.densify(e), ca.densify(rate), values


@dataclass(frozen=True)
class Candidate:
    """An interval of the sampling grid that may hold an event.

    Attributes
    ----------
    interval : int
        Index ``k`` of the interval ``[s_k, s_{k+1}]``.
    event : int
        Index of the event function.
    sign : int
        ``+1`` if the event fires when ``e`` comes down from ``e > 0`` to zero, ``-1``
        when it comes up from ``e < 0``; the search works on ``sign * e``.
    crossing : bool
        True if ``e`` changes sign in the interval; False for an extremum that may
        reach zero between the samples.
    """

    interval: int
    event: int
    sign: int
    crossing: bool


def signed_pairs(directions: Sequence[int]) -> list[tuple[int, int]]:
    """The ``(event, sign)`` pairs searched: ``sign * e`` must come down from ``> 0`` to zero.

    Parameters
    ----------
    directions : sequence of int
        Firing direction of each event (-1 descending, 0 either, +1 ascending).

    Returns
    -------
    list of (int, int)
        ``(j, +1)`` for an event firing on a descent, ``(j, -1)`` on an ascent, both for
        either way; in event order.

    Examples
    --------
    >>> signed_pairs([-1, 0, 1])
    [(0, 1), (1, 1), (1, -1), (2, -1)]
    """
    return [(j, sign) for j, direction in enumerate(directions)
            for sign in ((1,) if direction == -1 else (-1,) if direction == 1 else (1, -1))]


def candidates(e_left: np.ndarray, e_right: np.ndarray, r_left: np.ndarray, r_right: np.ndarray,
               directions: Sequence[int]) -> list[Candidate]:
    """Intervals where an event may fire, in order along the run.

    Parameters
    ----------
    e_left, e_right : ndarray, shape (m, K)
        Event functions at the start and the end of each of the K intervals (with the
        controls of that interval).
    r_left, r_right : ndarray, shape (m, K)
        Their rates ``de/ds`` at the same points.
    directions : sequence of int
        Firing direction of each event (-1, 0, +1).

    Returns
    -------
    list of Candidate
        Sorted by interval; within an interval, crossings before extrema.
    """
    found = []
    for j, sign in signed_pairs(directions):          # the same test is compiled into simulate's screen
        a, b = sign * e_left[j], sign * e_right[j]
        ra, rb = sign * r_left[j], sign * r_right[j]
        valid_start = (a > 0) | ((a == 0) & (ra > 0))       # leaving the value counts as valid
        crossing = valid_start & (b <= 0)
        extremum = (a > 0) & (b > 0) & (ra < 0) & (rb > 0)
        found += [Candidate(int(k), j, sign, True) for k in np.flatnonzero(crossing)]
        found += [Candidate(int(k), j, sign, False) for k in np.flatnonzero(extremum)]
    return sorted(found, key=lambda c: (c.interval, not c.crossing))


def locate(evaluate: Callable[[float], tuple[float, float, object]], length: float,
           start: tuple[float, float], end: tuple[float, float, object], crossing: bool, tol: float):
    """Locate the first zero of ``G(h) = sign * e`` on ``(0, length]`` (see the module notes).

    Parameters
    ----------
    evaluate : callable
        ``evaluate(h) -> (G, G', payload)``: integrates from the interval start over
        ``h`` and returns the signed event function, its rate and whatever the caller
        needs at that point (the state).
    length : float
        Interval length ``H > 0``.
    start : (float, float)
        ``(G, G')`` at ``h = 0``: ``G > 0``, or ``G == 0`` with ``G' > 0``.
    end : (float, float, payload)
        ``(G, G', payload)`` at ``h = H``.
    crossing : bool
        True if ``G(H) <= 0`` (a sign change); False for an extremum candidate.
    tol : float
        Absolute tolerance on ``h``.

    Returns
    -------
    (h, payload) or None
        The zero and the caller's payload there, or None if an extremum stays on the
        valid side.

    Raises
    ------
    EventLocationError
        If the iteration limit is reached.
    """
    g0, r0 = start
    lo, g_lo, r_lo = 0.0, g0, r0
    if g0 == 0.0:                                   # starts on the value: find a valid point
        h = length
        for _ in range(MAX_ITERATIONS):
            h *= 0.5
            g, r, _ = evaluate(h)
            if g > 0:
                lo, g_lo, r_lo = h, g, r
                break
        else:
            raise EventLocationError("event search: no point on the valid side next to the start")
    hi, g_hi, r_hi, payload = length, end[0], end[1], end[2]
    if not crossing:
        found = _extremum(evaluate, lo, g_lo, r_lo, hi, g_hi, r_hi, tol)
        if found is None:
            return None
        hi, g_hi, r_hi, payload = found
    if g_hi == 0.0:
        return hi, payload
    return _root(evaluate, lo, g_lo, hi, g_hi, tol, r_lo, r_hi)


def _hermite_root(lo, g_lo, r_lo, hi, g_hi, r_hi) -> float:
    """The zero in ``(lo, hi)`` of the cubic through ``G`` and ``G'`` at both ends (``G(lo) > 0 >= G(hi)``),
    by bisection on the cubic; the secant point if the rates are not finite."""
    width = hi - lo
    if not (math.isfinite(r_lo) and math.isfinite(r_hi)):
        return lo + width * g_lo / (g_lo - g_hi)
    a, b = 0.0, 1.0
    for _ in range(40):                             # Hermite basis on t in [0, 1]
        t = 0.5 * (a + b)
        t2, t3 = t * t, t * t * t
        p = (2 * t3 - 3 * t2 + 1) * g_lo + (t3 - 2 * t2 + t) * width * r_lo + (3 * t2 - 2 * t3) * g_hi \
            + (t3 - t2) * width * r_hi
        if p > 0:
            a = t
        else:
            b = t
    return lo + 0.5 * (a + b) * width


def _root(evaluate, lo, g_lo, hi, g_hi, tol, r_lo=math.nan, r_hi=math.nan):
    """Safeguarded Newton on ``G`` with the bracket ``G(lo) > 0 >= G(hi)``; the last iterate. It
    starts at the zero of the cubic Hermite interpolant when the rates ``r_lo``, ``r_hi`` at the
    ends are known (the secant point otherwise)."""
    h = _hermite_root(lo, g_lo, r_lo, hi, g_hi, r_hi)
    if not lo < h < hi:
        h = lo + (hi - lo) * g_lo / (g_lo - g_hi)                  # secant start
    g_prev = math.inf
    for _ in range(MAX_ITERATIONS):
        g, r, point = evaluate(h)
        if g > 0:
            lo = h
        else:
            hi = h
        if g == 0.0:
            return h, point
        new = h - g / r if r != 0 and math.isfinite(r) else math.nan
        if not lo < new < hi or abs(g) > 0.5 * g_prev:             # Newton left the bracket or stalled
            new = 0.5 * (lo + hi)
        if abs(new - h) <= tol or hi - lo <= tol:
            return h, point
        g_prev, h = abs(g), new
    raise EventLocationError(f"event search: Newton iteration did not converge in {MAX_ITERATIONS} "
                             f"steps (bracket {lo!r} .. {hi!r})")


def _extremum(evaluate, lo, g_lo, r_lo, hi, g_hi, r_hi, tol):
    """Search the minimum of ``G`` (``G' < 0`` at lo, ``> 0`` at hi) for a point with ``G <= 0``.

    Illinois iteration on ``G'`` (superlinear at a smooth minimum, bisection-like at a
    kink such as ``|cos θ|`` at 90°). Returns ``(h, G, G', payload)`` of the first point
    found with ``G <= 0``, or None when the minimum is located (bracket below ``tol``, or
    ``G' = 0``) with ``G > 0``.
    """
    side = 0
    for _ in range(MAX_ITERATIONS):
        h = (lo * r_hi - hi * r_lo) / (r_hi - r_lo)
        margin = 1e-3 * (hi - lo)                                     # keep clear of the ends
        if not lo + margin < h < hi - margin:
            h = 0.5 * (lo + hi)
        g, r, point = evaluate(h)
        if g <= 0:
            return h, g, r, point
        if r == 0:
            return None
        if r < 0:
            lo, r_lo = h, r
            if side == -1:
                r_hi *= 0.5
            side = -1
        else:
            hi, r_hi = h, r
            if side == 1:
                r_lo *= 0.5
            side = 1
        if hi - lo <= tol:
            return None
    raise EventLocationError(f"event search: extremum bracket did not converge in {MAX_ITERATIONS} steps")
