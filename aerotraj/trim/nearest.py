"""No trim within the limits: the nearest condition that can be trimmed, and the verdict.

When Newton's solution breaks a limit, or Newton does not converge, one entry c_k of the
condition is moved (:func:`_varied_entry`: the speed, or the flight-path angle when the
thrust limits a climb, the sideslip when a lateral control limits a sideslip, the turn
specification in a turn) and Ipopt solves::

    minimise ((c_k − c_k,requested) / scale)²   subject to   G(z, c, p) = 0,   lo ≤ z ≤ hi

with G the trim equations and (lo, hi) the limits' box on the unknowns
(:mod:`aerotraj.trim.problem`). Newton then polishes Ipopt's point. The result is a
:class:`~aerotraj.trim.point.TrimPoint` with ``status`` ``"limited"`` (the active limits
and the best achievable condition), ``"converged"`` (the request was feasible after all)
or ``"failed"``.
"""

from __future__ import annotations

import numpy as np

from .conditions import CONDITION_ENTRIES, Climb, PullUp, Sideslip, Turn
from .messages import FAILED_ADVICE, _best_text, _describe, _limit_text, _path_text
from .point import TrimPoint, _point
from .problem import _NEAR_90, _solved

__all__: list[str] = []          # package-internal: the feasibility search of aerotraj.trim.trim


def _varied_entry(condition, limiting) -> str:
    """Which condition entry to move to find the nearest trim within the limits.

    ``limiting`` lists the names of the limits the trim breaks (empty: Newton failed);
    any lateral one makes a sideslip move its β, any thrust (or throttle) one a climb its γ."""
    if isinstance(condition, Turn):
        return condition.kind
    if isinstance(condition, PullUp):
        return "load_factor"
    lateral = {"da_max", "dr_max", "beta_min", "beta_max", "phi_min", "phi_max"}
    if isinstance(condition, Sideslip) and (not limiting or lateral.intersection(limiting)):  # none: Newton failed
        return "beta"
    if isinstance(condition, Climb) and {"T_min", "T_max", "throttle_min", "throttle_max"}.intersection(limiting):
        return "gamma"
    return "V"


def _limited(problem, condition, z0, cp, limits, broken, stats, newton_converged, c_start=None,
             z_guess=None) -> TrimPoint:
    """No trim within the limits (or Newton failed): find the nearest feasible condition.

    ``c_start`` is the condition vector ``z0`` trims when it is not the requested one (a
    point of the continuation path); Ipopt starts its varied entry there. Ipopt starts
    from ``z0`` (Newton's point) and, if it fails from there, from ``z_guess`` (Newton's
    starting point: a neighbouring trim in a sweep)."""
    model = problem.model
    entry = _varied_entry(condition, [name for _, name in broken])
    k = CONDITION_ENTRIES.index(entry)
    lo, hi = problem.bounds(limits)
    c_req = cp[:len(CONDITION_ENTRIES)]
    c_lo, c_hi = {"V": (1e-3 * c_req[0], np.inf), "gamma": (-_NEAR_90, _NEAR_90), "beta": (-_NEAR_90, _NEAR_90),
                  "bank": (-_NEAR_90, _NEAR_90),
                  "load_factor": ((-np.inf, np.inf) if isinstance(condition, PullUp)
                                  else (np.cos(c_req[2]), np.inf))}.get(entry, (-np.inf, np.inf))
    solver = problem.nearest(k)
    c0 = c_req[k] if c_start is None else float(np.clip(c_start[k], c_lo, c_hi))
    for start in (z0, *(() if z_guess is None else (z_guess,))):     # Newton's point, then the guess
        sol = solver(x0=np.r_[np.clip(start, lo, hi), c0], p=cp, lbx=np.r_[lo, c_lo], ubx=np.r_[hi, c_hi],
                     lbg=0.0, ubg=0.0)
        ipopt = solver.stats()
        if ipopt["success"]:
            break
    stats = {**stats, "feasibility_search": "ipopt", "ipopt_status": ipopt["return_status"],
             "ipopt_iterations": ipopt["iter_count"]}
    w = np.asarray(sol["x"]).ravel()
    z, ck = w[:-1], float(w[-1])
    what = _describe(model, condition)
    if not ipopt["success"]:
        reason = (f"Newton's method (casadi rootfinder) converged to a trim that breaks "
                  f"{_limit_text(model, broken[0][1], limits)}" if broken else
                  f"Newton's method (casadi rootfinder) did not converge in {stats['iterations']} iterations")
        return _point(problem, condition, z, cp, limits, False, "failed",
                      f"no trim found for {what}: {reason}{_path_text(model, stats)}, and the search for the "
                      f"nearest trim within the limits (Ipopt) failed with '{ipopt['return_status']}'; "
                      f"{FAILED_ADVICE}"
                      + (" (if no speed trims at this altitude within the thrust available, it is above "
                         "the ceiling: aerotraj.envelope finds it)" if "T_max" in (n for _, n in broken) else ""),
                      stats, limiting=tuple(n for _, n in broken))
    cp_best = np.r_[c_req[:k], ck, c_req[k + 1:], cp[len(CONDITION_ENTRIES):]]
    z_best = np.asarray(problem.newton(z, cp_best)).ravel()           # polish Ipopt's point
    if not _solved(problem.evaluate(z_best, cp_best)[3]):
        z_best = z
    active = problem.active(z_best, limits)
    same = abs(ck - c_req[k]) <= 1e-9 * max(1.0, abs(c_req[k]))
    if same and not problem.violations(z_best, limits):
        return _point(problem, condition, z_best, cp_best, limits, True, "converged",
                      f"trimmed: {what} (found by the feasibility search; Newton from the guess "
                      f"{'left the limits' if newton_converged else 'did not converge'})", stats)
    best = condition.replace(**{entry: ck})
    limiting = active or tuple(n for _, n in broken)
    reasons = " and ".join(_limit_text(model, n, limits) for n in limiting) or "a limit"
    message = f"no {what} within the limits: {reasons}; {_best_text(model, entry, ck, c_req[k])}"
    if newton_converged and "T_max" in (n for _, n in broken):
        needed, cap = z0[problem.unknown_names.index("T")], limits.T_max
        unit = model.var("T").unit
        message += (f"; the thrust needed, {needed:.5g} {unit}, exceeds the {cap:.5g} {unit} available "
                    f"by {needed - cap:.4g} {unit} ({needed / cap - 1:.1%})")
    return _point(problem, condition, z_best, cp_best, limits, False, "limited", message, stats,
                  limiting=limiting, achievable=best)
