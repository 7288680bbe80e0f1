"""When a solve counts as a success: the solver's own verdict, re-checked in natural units.

Ipopt's convergence test runs on the scaled NLP (:mod:`aerotraj.ocp.scaling`), where a
boundary condition's row is divided by the scale of the variable it constrains: a final
condition ``x(1) = 1e-9`` on a state of scale 1 is then "met" by ``x(1) = 0`` to Ipopt's
1e-8, and a restoration phase may stop at ``Feasible_Point_Found`` with a target beyond
reach. So a solve succeeds only if

* the solver says it converged — Ipopt's ``Solve_Succeeded`` or
  ``Solved_To_Acceptable_Level`` (:data:`CONVERGED`), a converged Newton solve, or another
  status (``Feasible_Point_Found``) only with no objective to optimise (a square system,
  where a feasible point is the answer) and every constraint row met to
  :data:`CONDITION_RTOL` of its row's scale (:func:`largest_violation`): the
  restoration phase of a target beyond reach stops with collocation defects of 2e-5; and
* every initial and final condition holds in its own units relative to its own size:
  violation ``≤`` :data:`CONDITION_RTOL` ``× size`` (plus :data:`ROUNDOFF` times the
  row's scale), the size being the largest finite
  magnitude of its bounds and of its right-hand side (a parameter or variable
  expression), or, for a condition on zero, the scale of its constraint row (the scale
  of the variable it constrains, :mod:`aerotraj.ocp.scaling`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["CONVERGED", "CONDITION_RTOL", "ROUNDOFF", "largest_violation", "unmet_conditions", "cap_hint"]

#: Ipopt statuses that are a converged solve on their own.
CONVERGED = ("Solve_Succeeded", "Solved_To_Acceptable_Level")
#: Largest violation of a boundary condition, relative to its own size, that counts as met.
CONDITION_RTOL = 1e-6
#: Rounding allowance, relative to the scale of the condition's row (a computed target of
#: 6e-16 that is a rounded zero is met by 5e-14 on a row of scale 1).
ROUNDOFF = 1e-12


def unmet_conditions(conditions, values, offsets, row_scales) -> list[str]:
    """Descriptions of the boundary conditions a point violates (empty if all hold).

    Parameters
    ----------
    conditions : sequence of Condition
        ``lower <= expr - offset <= upper``.
    values : array_like
        ``expr - offset`` of each at the point, in natural units.
    offsets : array_like
        The value of each condition's ``offset`` at the point.
    row_scales : array_like
        The scale of each condition's row (1 without scaling): the size of a condition
        on zero.
    """
    unmet = []
    for c, v, off, scale in zip(conditions, np.asarray(values, dtype=float), np.asarray(offsets, dtype=float),
                                np.asarray(row_scales, dtype=float)):
        bounds = [abs(b + off) for b in (c.lower, c.upper) if np.isfinite(b)]
        size = max(bounds, default=0.0)
        size = size if size > 0 else float(scale)
        violation = max(c.lower - v, v - c.upper, 0.0) if np.isfinite(v) else np.inf
        if not violation <= CONDITION_RTOL * size + ROUNDOFF * scale:
            target = (f"= {c.lower + off:.6g}" if c.lower == c.upper else
                      f"in [{c.lower + off:.6g}, {c.upper + off:.6g}]")
            unmet.append(f"condition {c.name!r} {target} is missed by {violation:.3g} ({violation / size:.2g} of "
                         f"its size {size:.3g})")
    return unmet


def largest_violation(g, lower, upper, row_scales) -> float:
    """The largest violation of the rows ``lower <= g <= upper``, each divided by its row's scale.

    Parameters
    ----------
    g, lower, upper : array_like
        The rows at a point and their bounds (natural units).
    row_scales : array_like or None
        The scale of every row (ones if None).
    """
    g = np.asarray(g, dtype=float).reshape(-1)
    violation = np.maximum(np.maximum(np.asarray(lower) - g, g - np.asarray(upper)), 0.0)
    violation[~np.isfinite(g)] = np.inf
    scales = np.ones(g.size) if row_scales is None else np.asarray(row_scales, dtype=float)
    return float(np.max(violation / scales, initial=0.0))


def cap_hint(status: str, iterations: int, options: dict) -> str:
    """What to change when Ipopt stopped at its iteration or time cap ("" otherwise).

    Parameters
    ----------
    status : str
        Ipopt's return status.
    iterations : int
        Iterations taken.
    options : dict
        The solver's options (``ipopt.max_iter``, ``ipopt.max_wall_time``).
    """
    if status == "Maximum_Iterations_Exceeded":
        cap = options.get("ipopt.max_iter", iterations)
        return (f"; Ipopt stopped at its cap of {cap} iterations: raise it with build(ipopt={{'max_iter': "
                f"{4 * int(cap)}}}) or start closer (solve(start=...))")
    if status in ("Maximum_WallTime_Exceeded", "Maximum_CpuTime_Exceeded"):
        return "; Ipopt stopped at its time cap: raise it with build(ipopt={'max_wall_time': ...})"
    return ""
