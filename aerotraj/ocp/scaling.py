"""Automatic scaling of a collocation NLP, so that Ipopt sees numbers of order one.

A problem stated in its natural units (altitude ~1e5 ft, speed ~1e4 ft/s, angles ~1e-1
rad, a final time ~1e3 s) gives Ipopt variables, constraint rows and an objective that
differ by many orders of magnitude; its convergence test and its barrier then weigh them
very unequally and it may stop at its iteration limit. The NLP handed to Ipopt is
therefore written in scaled quantities:

* every variable ``w = S w̃`` (one positive scale per state, control and decision variable
  by name, repeated over the mesh and control points);
* every constraint row ``g̃ = g / R``: a collocation defect or continuity row of state
  ``i`` (``h f − C x``, in the units of state ``i``) by the scale of state ``i``; a path
  constraint on an expression by the magnitude of its bounds; a boundary condition on a
  plain state, control or decision by that variable's scale, on an expression by the
  magnitude of its value;
* the objective ``f̃ = f / F``, with ``F = 1`` unless the user sets it
  (:meth:`~aerotraj.ocp.problem.OptimalControlProblem.scale_objective`).

**Pure scale, no shift.** dymos (``ref0``/``ref``) and GPOPS-II map each variable
affinely onto a unit interval. A shift buys nothing for Ipopt's Newton steps (the
Jacobian and Hessian see only the scale) and it would move bounds at zero (a mass, a
speed, a control bounded by 0) off zero, where Ipopt's bound push then acts on a
shifted quantity; a scale keeps zero at zero, keeps signs, and keeps the scaled
multipliers a plain rescaling of the natural ones. So each name gets one factor.

**The objective is not scaled automatically.** Ipopt's dual-infeasibility test is
then a test in the objective's own units, and an objective with large gradients is
already scaled down by Ipopt's gradient-based scaling (``nlp_scaling_max_gradient``).
Dividing by the objective's magnitude at the guess was tried and measured: it loosened
the vacuum maximum range (the closed-form 45°) from 3e-10° to 3e-8° at the same ``tol``.

**The rule for a name without a user scale** (:func:`name_scale`). Its *values* are the
largest magnitude the statement gives it: its numeric boundary conditions and its
magnitudes at the starting point of the first solve (the guess: a simulation, a linear
interpolation between boundary conditions, a user's trajectory), magnitudes below
:data:`NEGLIGIBLE` counting as zero. With two finite bounds no more than
:data:`PLACEHOLDER` times its values apart from them, the larger of its bound magnitude
and its values sizes it (the range the statement allows, as in GPOPS-II); otherwise its
values do, or, when they are zero, its bound magnitude, or else 1. Measured on the
shuttle reentry (``tests/test_ocp_scaling.py``): sizing the angles by their values
(−5° for the flight path angle) instead of their bounds took 87–250 Ipopt iterations
and found a local optimum where the bound rule takes 81; a placeholder bound (a free
range below 1e6 ft, values 1.4e3 ft) sizing the range loosened the vacuum maximum range
from 3e-10° to 2e-7°. Each solve sizes its names from the statement and its own
starting point (for ``solve(start=previous)``, the previous answer), so the scales, like
the answer, depend on the solve's arguments only.

The wrapped NLP (:func:`scaled_nlp`) calls the block-assembled derivative functions of
:mod:`aerotraj.ocp.blocks` at ``S w̃`` and rescales their results: ``∇f̃ = S ∇f / F``,
``J̃ = R⁻¹ J S`` and ``∇²L̃ = S ∇²L(σ / F, λ̃ / R) S``, with the scales as extra NLP
parameters. :class:`Scales` converts a starting point, bounds and multipliers into
scaled quantities and Ipopt's answer back: ``λ̃ = R λ / F``, ``λ̃_x = S λ_x / F``.
Everything outside the Ipopt call — solutions, guesses, warm starts, the Newton solve
of a square problem, multipliers as reported — stays in natural units.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from .errors import ProblemError

__all__ = ["Scales", "scaled_nlp", "name_scale", "scaling_mode", "check_scale", "sized", "propagated_scales",
           "SCALE_RANGE", "NEGLIGIBLE", "PLACEHOLDER"]

#: The user scales accepted: a scale's square (in the scaled Hessian) stays far inside double range.
SCALE_RANGE = (1e-30, 1e30)
#: Values below this magnitude size nothing (a guess's 1e-30 rounding residue of a zero).
NEGLIGIBLE = 1e-8
#: Two bounds more than this many times the values are a placeholder ("R below 1e6 ft"),
#: not the range the name moves in; the values size it then.
PLACEHOLDER = 100.0


def scaling_mode(value) -> bool:
    """``True`` for automatic scaling, ``False`` for none, from a ``scaling=`` option.

    Parameters
    ----------
    value : bool or {"auto", "none"}
        ``True``/``"auto"``: scale automatically (user scales still apply);
        ``False``/``"none"``: hand the NLP to Ipopt in natural units.
    """
    if value is True or value == "auto":
        return True
    if value is False or value == "none":
        return False
    raise ProblemError(f"scaling must be True/'auto' (automatic scaling) or False/'none' (none), got {value!r}")


def check_scale(name: str, value) -> float:
    """A user scale as a positive finite float, or a :class:`ProblemError` naming ``name``.

    Parameters
    ----------
    name : str
        What is scaled (for the message).
    value : float
        The scale: a typical magnitude of the quantity, in its unit.
    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ProblemError(f"scale of {name!r} must be a positive number (a typical magnitude), "
                           f"got {value!r}") from None
    if not (math.isfinite(number) and number > 0):
        raise ProblemError(f"scale of {name!r} must be a positive finite number (a typical magnitude), "
                           f"got {value!r}")
    if not SCALE_RANGE[0] <= number <= SCALE_RANGE[1]:
        raise ProblemError(f"scale of {name!r} is {number:g}, outside {SCALE_RANGE[0]:g} … {SCALE_RANGE[1]:g}: "
                           f"give a typical magnitude of the quantity in its unit (or change the unit), so that "
                           f"the scaled quantity, its bounds and their products stay representable")
    return number


def sized(user, conditions, magnitudes, bounds) -> bool:
    """Whether :func:`name_scale` has anything to size a name by (else it falls back to 1).

    Parameters
    ----------
    user, conditions, magnitudes, bounds
        As for :func:`name_scale`.
    """
    values = [abs(float(v)) for v in (*conditions, *magnitudes) if math.isfinite(float(v))]
    return (user is not None or max(values, default=0.0) > NEGLIGIBLE
            or any(math.isfinite(float(v)) and v != 0 for v in bounds))


def propagated_scales(state_scales, names, jacobian, span: float, unsized, sources) -> dict:
    """Scales of states and controls nothing sizes, from the rates of the states that are sized.

    A collocation row of state ``i`` is ``h f_i − C x_i``, scaled by the state's scale
    ``S_i``; a variable ``j`` enters it through ``h ∂f_i/∂w_j``. The scale that makes that
    entry of order one over the span ``T`` is ``S_j = S_i / (T |∂f_i/∂w_j|)``: a target
    of 1e8 m for a double integrator from rest sizes the speed and the acceleration at
    1e8 too (with their guesses at zero, they would otherwise take 1 and Ipopt would report
    the target infeasible). Each unsized name takes the largest such scale over the sized
    states whose rates it enters, repeated until no more names are sized (a chain
    x ← v ← u); names that enter no sized rate keep their fallback. The fallback 1 stays
    the floor: the dynamics raise a scale for a large target, never lower it below what an
    unsized name had (measured: lowering them made the Navion glide with its α limit lifted
    end in Ipopt's restoration failure).

    Parameters
    ----------
    state_scales : sequence of float
        Current scales of the states, in model order.
    names : sequence of str
        The states then the controls (the columns of ``jacobian``).
    jacobian : ndarray, shape (nx, nx + nu)
        ``|∂f/∂(x, u)|`` at the starting point.
    span : float
        Length of the span of the independent variable.
    unsized : iterable of str
        Names nothing in the statement or the starting point sizes.
    sources : iterable of int
        The states whose boundary conditions the starting point misses by more than its
        own values (a target it does not reach): only they size others (a state that is
        zero along a symmetric flight stays unsized, rightly).
    """
    nx = len(state_scales)
    scales = list(state_scales)
    todo = [n for n in names if n in set(unsized)]
    known = [i for i in sources if names[i] not in todo]
    out = {}
    while todo and span > 0:
        found = {}
        for name in todo:
            j = names.index(name)
            candidates = [scales[i] / (span * jacobian[i, j]) for i in known if jacobian[i, j] > 0]
            if candidates:
                found[name] = max(candidates)
        if not found:
            break
        for name, value in found.items():
            out[name] = float(min(max(value, 1.0), SCALE_RANGE[1]))
            todo.remove(name)
            j = names.index(name)
            if j < nx:
                scales[j] = out[name]
                known.append(j)
    return out


def name_scale(user, conditions, magnitudes, bounds) -> float:
    """The scale of one name (state, control, decision) by the rule of the module docstring.

    Parameters
    ----------
    user : float or None
        The user's scale, which wins.
    conditions : iterable of float
        Numeric values its boundary conditions give it (infinite ones are ignored).
    magnitudes : iterable of float
        Its values at the starting point (non-finite ones are ignored).
    bounds : iterable of float
        Its numeric bounds (infinite ones are ignored).

    Returns
    -------
    float
        A positive scale.
    """
    if user is not None:
        return float(user)
    values = [abs(float(v)) for v in (*conditions, *magnitudes) if math.isfinite(float(v))]
    value = max(values, default=0.0)
    value = value if value > NEGLIGIBLE else 0.0
    bounds = [abs(float(v)) for v in bounds if math.isfinite(float(v))]
    bound = max(bounds, default=0.0)
    if len(bounds) == 2 and bound > 0 and (value == 0 or bound <= PLACEHOLDER * value):
        return max(bound, value)
    if value > 0:
        return value
    if bound > 0:
        return bound
    return 1.0


@dataclass(frozen=True)
class Scales:
    """The scales of every NLP variable, every constraint row and the objective.

    Attributes
    ----------
    w : ndarray
        ``S``: natural variable = ``S`` × scaled variable.
    g : ndarray
        ``R``: natural row = ``R`` × scaled row.
    f : float
        ``F``: natural objective = ``F`` × scaled objective.
    """

    w: np.ndarray
    g: np.ndarray
    f: float

    @property
    def parameters(self) -> np.ndarray:
        """The scales as the extra NLP parameters of :func:`scaled_nlp`: ``[S; R; F]``."""
        return np.concatenate([self.w, self.g, [self.f]])

    def scaled_arguments(self, *, x0, p, lbx, ubx, lbg, ubg, lam_x0, lam_g0) -> dict:
        """Ipopt's arguments for the scaled NLP from natural ones.

        Parameters
        ----------
        x0, p, lbx, ubx, lbg, ubg, lam_x0, lam_g0 : ndarray
            The natural starting point, parameters, bounds and multipliers.
        """
        S, R, F = self.w, self.g, self.f
        return {"x0": np.asarray(x0) / S, "p": np.concatenate([np.asarray(p, dtype=float).reshape(-1),
                                                               self.parameters]),
                "lbx": np.asarray(lbx) / S, "ubx": np.asarray(ubx) / S, "lbg": np.asarray(lbg) / R,
                "ubg": np.asarray(ubg) / R, "lam_x0": np.asarray(lam_x0) * S / F,
                "lam_g0": np.asarray(lam_g0) * R / F}

    def natural_result(self, result: dict) -> dict:
        """Ipopt's answer on the scaled NLP in natural units (``x``, ``f``, ``g``, ``lam_x``, ``lam_g``).

        Parameters
        ----------
        result : dict
            The named outputs of the scaled solver.
        """
        S, R, F = self.w, self.g, self.f
        out = dict(result)
        out["x"] = result["x"] * S
        out["f"] = result["f"] * F
        out["g"] = result["g"] * R
        out["lam_x"] = result["lam_x"] * F / S
        out["lam_g"] = result["lam_g"] * F / R
        return out


def scaled_nlp(nlp: dict, derivatives: dict) -> tuple[dict, dict]:
    """The NLP in scaled variables, rows and objective, with the scales as extra parameters.

    Parameters
    ----------
    nlp : dict
        ``{"x", "p", "f", "g"}`` of :func:`aerotraj.ocp.blocks.assemble_nlp`.
    derivatives : dict
        Its ``grad_f``, ``jac_g`` and ``hess_lag`` Functions.

    Returns
    -------
    nlp, derivatives : dict
        The same for ``nlpsol``, whose parameters are ``[p; S; R; F]``
        (:attr:`Scales.parameters`).
    """
    n_w, n_p, n_g = nlp["x"].numel(), nlp["p"].numel(), nlp["g"].numel()
    ws, ps = ca.MX.sym("w_scaled", n_w), ca.MX.sym("p_scaled", n_p + n_w + n_g + 1)
    p, S, R, F = ps[:n_p], ps[n_p:n_p + n_w], ps[n_p + n_w:n_p + n_w + n_g], ps[-1]
    w = S * ws
    # inlined, not called: the scaled functions then share one work vector with the natural ones
    f, g = ca.substitute([nlp["f"], nlp["g"]], [nlp["x"], nlp["p"]], [w, p])

    def inline(name, *args):
        return derivatives[name].call(list(args), True, False)

    f0, grad = inline("grad_f", w, p)
    g0, J = inline("jac_g", w, p)
    sigma, lam = ca.MX.sym("sigma"), ca.MX.sym("lam_g", n_g)
    H, = inline("hess_lag", w, p, sigma / F, lam / R)
    Ds = ca.diag(S)
    scaled = {
        "grad_f": ca.Function("nlp_grad_f", [ws, ps], [f0 / F, S * grad / F], ["x", "p"], ["f", "grad_f_x"]),
        "jac_g": ca.Function("nlp_jac_g", [ws, ps], [g0 / R, ca.mtimes([ca.diag(1.0 / R), J, Ds])],
                             ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [ws, ps, sigma, lam], [ca.triu(ca.mtimes([Ds, H, Ds]))],
                                ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]),
    }
    return {"x": ws, "p": ps, "f": f / F, "g": g / R}, scaled
