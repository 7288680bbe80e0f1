"""Single shooting with CVODES and Newton's method: an independent reference solution.

For a problem without controls whose initial conditions fix every state (as
expressions of the decisions and data) and whose final conditions are as many
equalities as there are decision variables, the decisions are the root of
``r(θ) = final conditions(x(s_f; θ))``. :class:`ShootingSolver` builds one CVODES
integrator, once, over the span scaled to ``τ ∈ [0, 1]`` (``dx/dτ = L f``, ``L = s_f − s_0``
an expression of the decisions and data: a fixed range ``0 → R`` in the range domain, a
free final time in the time domain; no events), and integrates with the state the
forward sensitivities ``S = ∂x/∂θ`` (``dS/dτ = L (f_x S + f_p ∂p/∂θ) + f ∂L/∂θ``, with
``f_x``, ``f_p`` by CasADi AD of the model and ``S(0) = ∂x_0/∂θ``): one flight gives the
residual and its exact Jacobian. Newton's method with a backtracking line search runs
in a small Python loop, each trial point one such flight (an accepted trial point
already carries the Jacobian of the next step). It shares only the problem statement
and the model with the collocation solver, so agreement of the two is a check of the
transcription.

The sensitivities are integrated as ordinary states rather than through CasADi's
derivative of the integrator (``integrator.factory(..., "fwd:x0")``), which gives the
same numbers at about 3.5 times the cost for this model (2.0 against 0.57 ms for one
flight at rtol 1e-12; the solve went from 7.2 to 2.5 ms with it).
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Mapping

import casadi as ca
import numpy as np

from ..simulate import cvodes_options
from .errors import ProblemError
from .problem import OptimalControlProblem

__all__ = ["ShootingSolver", "ShootingResult"]


@dataclass(frozen=True)
class ShootingResult:
    """Result of :meth:`ShootingSolver.solve`.

    Attributes
    ----------
    success : bool
        Newton converged to a root.
    message : str
        What happened.
    variables : dict
        The decision variables at the root, by name.
    final_state : dict
        The state at the end of the span, by name.
    residuals : dict
        Final-condition residuals at the root, by condition name.
    solve_time : float
        Wall time of the root finding [s].
    iterations : int
        Newton steps taken.
    flights : int
        CVODES integrations (each with its sensitivities).
    """

    success: bool
    message: str
    variables: dict
    final_state: dict
    residuals: dict
    solve_time: float
    iterations: int = 0
    flights: int = 0


class ShootingSolver:
    """CVODES single shooting for the decision variables of a square problem.

    Parameters
    ----------
    problem : OptimalControlProblem
        No controls; equality initial conditions on every state; as many equality
        final conditions as decision variables; no objective is used.
    rtol, atol : float
        CVODES tolerances.
    tol : float
        Newton tolerance on the residuals (in their units, e.g. ft).
    method : {"adams", "bdf"}
        CVODES linear multistep method.
    max_iter : int
        Newton iterations before giving up.
    """

    def __init__(self, problem: OptimalControlProblem, *, rtol: float = 1e-12, atol: float = 1e-12,
                 tol: float = 1e-8, method: str = "adams", max_iter: int = 50):
        problem.validate()
        m = problem.model
        if m.nu:
            raise ProblemError("shooting reference: the problem has controls; only control-free problems "
                               "are solved by this root finder")
        finals = problem.final_conditions
        if any(c.lower != c.upper for c in finals) or len(finals) != len(problem.variables):
            raise ProblemError(f"shooting reference: needs as many final equalities as decision variables "
                               f"({len(problem.variables)}), got {len(finals)} final conditions")
        x0 = [None] * m.nx
        for c in problem.initial_conditions:
            if c.lower == c.upper and c.expr.is_symbolic():
                for i in range(m.nx):
                    if ca.is_equal(c.expr, m.x[i]):
                        x0[i] = c.offset + c.lower
        missing = [n for n, v in zip(m.state_names, x0) if v is None]
        if missing:
            raise ProblemError(f"shooting reference: the initial conditions do not fix state {missing[0]!r}")
        self.problem = problem
        self.variable_names = tuple(problem.variables)
        self.parameter_names = tuple(problem.parameters)
        self.tol, self.max_iter = float(tol), int(max_iter)
        nx, nd = m.nx, len(self.variable_names)
        P = ca.vertcat(*[d.symbol for d in problem.variables.values()])
        D = ca.vertcat(*[v[1] for v in problem.parameters.values()]) if self.parameter_names else ca.SX(0, 1)
        x0, L = ca.vertcat(*x0), problem.end - problem.start
        static = ca.Function("static", [P, D], [x0, ca.jacobian(x0, P), m.p, ca.jacobian(m.p, P), L,
                                                 ca.jacobian(L, P), problem.end, ca.jacobian(problem.end, P)])
        # the flight over τ ∈ [0, 1] with its sensitivities S = ∂x/∂θ as further states
        S, p_P = ca.SX.sym("S", nx, nd), ca.SX.sym("p_P", m.p.numel(), nd)
        length, L_P = ca.SX.sym("L"), ca.SX.sym("L_P", 1, nd)
        f = m.f(m.x, ca.SX(0, 1), m.p)
        dS = length * (ca.mtimes(ca.jacobian(f, m.x), S) + ca.mtimes(ca.jacobian(f, m.p), p_P)) + ca.mtimes(f, L_P)
        dae = {"x": ca.vertcat(m.x, ca.vec(S)), "p": ca.vertcat(m.p, length, ca.vec(p_P), ca.vec(L_P)),
               "ode": ca.vertcat(length * f, ca.vec(dS))}
        F = ca.integrator("shoot", "cvodes", dae, 0.0, 1.0, cvodes_options(atol=atol, rtol=rtol, method=method))
        # residual of the final conditions and its Jacobian d r/dθ = r_x S(1) + r_s ∂s_f/∂θ + ∂r/∂θ
        r = ca.vertcat(*[c.expr - c.offset - c.lower for c in finals])
        final = ca.Function("final", [m.x, m.s, P, D], [r, ca.jacobian(r, m.x), ca.jacobian(r, m.s),
                                                         ca.jacobian(r, P)])
        Pm, Dm = ca.MX.sym("P", nd), ca.MX.sym("D", D.numel())
        x0_m, x0_P, p_m, p_Pm, L_m, L_Pm, sf, sf_P = static(Pm, Dm)
        out = F(x0=ca.vertcat(x0_m, ca.vec(x0_P)), p=ca.vertcat(p_m, L_m, ca.vec(p_Pm), ca.vec(L_Pm)))["xf"]
        xf, Sf = out[:nx], ca.reshape(out[nx:], nx, nd)
        rf, r_x, r_s, r_P = final(xf, sf, Pm, Dm)
        self._flight = ca.Function("shooting_flight", [Pm, Dm], [rf, ca.mtimes(r_x, Sf) + ca.mtimes(r_s, sf_P) + r_P,
                                                                  xf], ["P", "D"], ["r", "jac_r_P", "xf"])

    def _evaluate(self, P, D):
        r, J, xf = self._flight(P, D)
        return r.full().ravel(), J.full(), xf.full().ravel()

    def solve(self, parameters: Mapping | None = None, *, guess: Mapping | None = None) -> ShootingResult:
        """Find the decision variables for the given data.

        Parameters
        ----------
        parameters : mapping, optional
            Problem data and model parameters by name (defaults otherwise).
        guess : mapping, optional
            Starting values of the decision variables (default: their declared guesses);
            Newton converges to the root nearest in its basin, so the guess picks e.g. the
            low or high arc.
        """
        data = dict(parameters or {})
        guess = dict(guess or {})
        for what, given, known in (("parameter", data, self.parameter_names), ("guess", guess, self.variable_names)):
            unknown = [k for k in given if k not in known]
            if unknown:
                raise ProblemError(f"shooting reference: unknown {what} {unknown[0]!r}; known: {', '.join(known)}")
        D = np.array([float(data.get(n, self.problem.parameters[n][2])) for n in self.parameter_names])
        P = np.array([float(guess.get(n, d.guess)) for n, d in self.problem.variables.items()])
        names = self.variable_names
        tic = time.perf_counter()
        try:
            r, J, xf = self._evaluate(P, D)
        except RuntimeError as err:                # CVODES failed (e.g. a guard crossed)
            return ShootingResult(False, f"Newton (CVODES shooting) failed: the integration failed at the "
                                         f"guess ({str(err).splitlines()[-1]}); try another guess of "
                                         f"{', '.join(names)}", dict(zip(names, P.tolist())),
                                  {}, {}, time.perf_counter() - tic, 0, 1)
        flights, iterations, failure = 1, 0, None
        while True:
            worst = float(np.max(np.abs(r))) if r.size else 0.0
            if not np.isfinite(worst):
                failure = "non-finite residual"
                break
            if worst <= self.tol:
                break
            if iterations >= self.max_iter:
                failure = f"no convergence in {iterations} iterations"
                break
            try:
                step = np.linalg.solve(J, -r)
            except np.linalg.LinAlgError:
                failure = "singular Jacobian"
                break
            alpha, accepted = 1.0, None
            while accepted is None and alpha >= 1e-6:              # backtracking on max |r|
                trial = P + alpha * step
                try:
                    r_t, J_t, xf_t = self._evaluate(trial, D)
                    flights += 1
                    if np.all(np.isfinite(r_t)) and np.max(np.abs(r_t)) <= (1.0 - 0.5 * alpha) * worst:
                        accepted = (trial, r_t, J_t, xf_t)
                except RuntimeError:                                # the integration failed: shorter step
                    flights += 1
                alpha *= 0.5
            iterations += 1
            if accepted is None:
                failure = "the line search found no descent step"
                break
            P, r, J, xf = accepted
        elapsed = time.perf_counter() - tic
        residuals = dict(zip([c.name for c in self.problem.final_conditions], r.tolist()))
        ok = failure is None and bool(np.all(np.isfinite(P)))
        worst = max((abs(v) for v in residuals.values()), default=0.0)
        message = (f"Newton (CVODES shooting) converged in {iterations} iterations ({flights} flights)" if ok else
                   f"Newton (CVODES shooting) failed ({failure}, largest residual {worst:.3g} after {iterations} "
                   f"iterations); try another guess of {', '.join(names)} or a looser tol")
        return ShootingResult(ok, message, dict(zip(names, P.tolist())),
                              dict(zip(self.problem.model.state_names, xf.tolist())), residuals, elapsed,
                              iterations, flights)
