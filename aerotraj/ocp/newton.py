"""Newton's method on the collocation equations of a square problem.

A problem whose NLP has as many constraints as variables, all of them equalities, no
objective and no fixed variables is a system of nonlinear equations ``g(w; p) = 0``:
the bow elevation is one (θ0 and the states at every mesh and collocation point, fixed
by the collocation equations, the launch state and the target height). Its solution is
the NLP's (with zero multipliers: without an objective, ``∇f + Jᵀλ = 0`` and a regular
Jacobian give ``λ = 0``), so Newton's method on the *same* transcription finds the same
point as Ipopt, from a warm start in a few quadratically converging steps, and at a
fraction of the cost of an Ipopt call: Ipopt builds its algorithm objects and has MUMPS
analyse and factorise the KKT matrix (twice the size) on every call, where here a sparse
QR factorisation of the Jacobian is analysed once, when the solver is created.

:class:`SquareNewton` uses CasADi's ``rootfinder("newton")`` (with its backtracking line
search on the residual) on the NLP's constraint function, with the block-assembled
``jac_g`` Ipopt also uses as its Jacobian. Each row is scaled by the magnitude of the
state (control, decision) it belongs to, ``max(1, max |x_i|)`` over the trajectory, so
the tolerance is relative for large states and absolute for small ones; row scaling
does not change the Newton step, only the convergence test and the line search. The
answer is accepted only if it is finite, its scaled residual meets the tolerance (or the
steps have fallen to rounding level, :data:`STEP_TOL`) and it lies within the variable
bounds; otherwise :meth:`SquareNewton.solve` says why, and the collocation solver falls
back to Ipopt.
"""

from __future__ import annotations

import time

import casadi as ca
import numpy as np

from ._buffers import BufferedCall

__all__ = ["SquareNewton", "square_reason"]

#: A Newton step this small (in the variables' units) ends the iteration: the iterate is
#: converged to rounding, and is accepted with a scaled residual up to ``ROUNDING_SLACK``
#: times the tolerance (a residual at the tolerance ends it first in every other case).
STEP_TOL = 1e-14
ROUNDING_SLACK = 1e3


def square_reason(n_variables: int, lbg, ubg, lbx, ubx, objective_free: bool) -> str | None:
    """Why an NLP is not a square system of equations (None if it is one), all reasons.

    Parameters
    ----------
    n_variables : int
        Number of NLP variables.
    lbg, ubg : ndarray
        Constraint bounds.
    lbx, ubx : ndarray
        Variable bounds.
    objective_free : bool
        The objective does not depend on the variables.
    """
    lbg, ubg = np.asarray(lbg), np.asarray(ubg)
    reasons = []
    inequalities = int(np.count_nonzero(lbg != ubg))
    if inequalities:
        reasons.append(f"{inequalities} of its {lbg.size} constraints are inequalities")
    elif lbg.size != n_variables:
        reasons.append(f"it has {lbg.size} equality constraints for {n_variables} variables")
    if not objective_free:
        reasons.append("it has an objective")
    fixed = int(np.count_nonzero(np.asarray(lbx) == np.asarray(ubx)))
    if fixed:
        reasons.append(f"{fixed} variables are fixed by their bounds")
    return "; ".join(reasons) or None


class SquareNewton:
    """Newton's method on the constraint equations of a square NLP.

    Parameters
    ----------
    nlp : dict
        ``{"x", "p", "g"}`` MX expressions of the NLP (variables ``w``, parameters ``p``).
    jac_g : casadi.Function
        ``(w, p) -> (g, ∂g/∂w)``, the Jacobian Ipopt uses.
    lbg : ndarray
        Right-hand sides: the equations are ``g(w, p) = lbg``.
    row_scale : casadi.Function
        ``w -> s`` (positive), the scale of every row for the convergence test.
    tol : float
        Tolerance on the largest scaled residual ``|g_i − lbg_i| / s_i``.
    linear_solver : str
        CasADi sparse linear solver of the Newton steps (``"qr"``, ``"csparse"`` …).
    max_iter : int
        Newton iterations before giving up.

    Attributes
    ----------
    linear_solver : str
    tol : float
    """

    def __init__(self, nlp: dict, jac_g: ca.Function, lbg, row_scale: ca.Function, *, tol: float = 1e-12,
                 linear_solver: str = "qr", max_iter: int = 20):
        W, P = nlp["x"], nlp["p"]
        self.tol, self.linear_solver = float(tol), linear_solver
        inv = 1.0 / row_scale(W)
        rhs = ca.DM(np.asarray(lbg, dtype=float))
        residual = (nlp["g"] - rhs) * inv
        g, J = jac_g(W, P)
        check = ca.Function("collocation_residual", [W, P], [residual, nlp["g"], nlp["f"]], ["w", "p"],
                            ["r", "g", "f"])
        self._residual = BufferedCall(check)
        oracle = ca.Function("collocation_equations", [W, P], [residual], ["w", "p"], ["r"])
        jacobian = ca.Function("collocation_jacobian", [W, P], [ca.mtimes(ca.diag(inv), J), (g - rhs) * inv],
                               ["w", "p"], ["jac_r_w", "r"])
        self._rootfinder = BufferedCall(ca.rootfinder("collocation_newton", "newton", oracle, {
            "linear_solver": linear_solver, "jacobian_function": jacobian, "abstol": self.tol,
            "abstolStep": STEP_TOL, "max_iter": int(max_iter), "line_search": True, "error_on_fail": False,
            "print_time": False}))

    def solve(self, w0, p, lbx, ubx, names=None) -> tuple[np.ndarray, dict, str | None]:
        """Newton from ``w0`` for the parameters ``p``; the root must lie within ``[lbx, ubx]``.

        Parameters
        ----------
        w0, p : ndarray
            Starting point and NLP parameters.
        lbx, ubx : ndarray
            Variable bounds the root must satisfy.
        names : callable, optional
            ``names(i)``: a description of variable ``i`` for messages.

        Returns
        -------
        w : ndarray
            The last iterate.
        stats : dict
            ``solver``, ``linear_solver``, ``return_status``, ``success``, ``iter_count``,
            ``residual`` (largest scaled residual), ``t_wall_total`` [s], and the NLP's
            constraint values ``g`` and objective ``f`` at ``w``.
        failure : str or None
            Why the answer is not accepted (None if it is).
        """
        tic = time.perf_counter()
        failure = None
        try:
            w = self._rootfinder(w0, p)[0]
            stats = self._rootfinder.stats()
        except RuntimeError as err:                   # an evaluation failed at an iterate
            w, stats = np.asarray(w0, dtype=float), {"return_status": "evaluation_failed", "iter_count": 0}
            failure = f"an evaluation failed ({str(err).splitlines()[-1]})"
        if failure is None:
            residual, g, f = self._residual(w, p)
        else:
            residual, g, f = np.full(np.size(w0), np.nan), None, None
        worst = float(np.max(np.abs(residual))) if residual.size else 0.0
        status = str(stats.get("return_status", "unknown"))
        iterations = int(stats.get("iter_count", 0))
        if failure is not None:
            pass
        elif not (np.all(np.isfinite(w)) and np.all(np.isfinite(residual))):
            failure = f"non-finite values after {iterations} iterations"
        elif not bool(stats.get("success", False)):
            why = status.replace("_", " ") or "the line search found no descent step"     # CasADi leaves it empty
            failure = (f"{why} after {iterations} iterations, largest scaled residual {worst:.3g} "
                       f"(tolerance {self.tol:g})")
        elif worst > ROUNDING_SLACK * self.tol:
            failure = (f"the steps fell below {STEP_TOL:g} after {iterations} iterations with the largest "
                       f"scaled residual {worst:.3g} above the tolerance {self.tol:g}")
        else:
            outside = np.flatnonzero((w < lbx) | (w > ubx))
            if outside.size:
                i = int(outside[0])
                failure = (f"the root lies outside the bounds: {names(i) if names else f'variable {i}'} = "
                           f"{w[i]:.10g} not in [{lbx[i]:.10g}, {ubx[i]:.10g}]")
        info = {"solver": "newton", "linear_solver": self.linear_solver, "return_status": status,
                "success": failure is None, "iter_count": iterations, "residual": worst, "g": g, "f": f,
                "t_wall_total": time.perf_counter() - tic}
        return w, info, failure
