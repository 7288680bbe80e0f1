"""Single shooting with CVODES and Newton's method: an independent reference solution.

For a problem without controls whose initial conditions fix every state (as
expressions of the decisions and data) and whose final conditions are as many
equalities as there are decision parameters, the decisions are the root of
``r(θ) = final conditions(x(s_f; θ))``. :class:`ShootingSolver` integrates the model
with CVODES over the (time-scaled) span and solves ``r(θ) = 0`` with CasADi's Newton
root finder, the Jacobian coming from CVODES forward sensitivities. It shares only the
problem statement and the model with the collocation solver, so agreement of the two
is a check of the transcription.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Mapping

import casadi as ca
import numpy as np

from .problem import OptimalControlProblem, ProblemError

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
    parameters : dict
        The decision parameters at the root, by name.
    final_state : dict
        The state at the end of the span, by name.
    residuals : dict
        Final-condition residuals at the root, by condition name.
    solve_time : float
        Wall time of the root finding [s].
    """

    success: bool
    message: str
    parameters: dict
    final_state: dict
    residuals: dict
    solve_time: float


class ShootingSolver:
    """CVODES single shooting for the decision parameters of a square problem.

    Parameters
    ----------
    problem : OptimalControlProblem
        No controls; equality initial conditions on every state; as many equality
        final conditions as decision parameters; no objective is used.
    rtol, atol : float
        CVODES tolerances.
    tol : float
        Newton tolerance on the residuals (in their units, e.g. ft).
    method : {"adams", "bdf"}
        CVODES linear multistep method.
    """

    def __init__(self, problem: OptimalControlProblem, *, rtol: float = 1e-12, atol: float = 1e-12,
                 tol: float = 1e-8, method: str = "adams"):
        problem.validate()
        m = problem.model
        if m.nu:
            raise ProblemError("shooting reference: the problem has controls; only control-free problems "
                               "are solved by this root finder")
        finals = problem.final_conditions
        if any(c.lower != c.upper for c in finals) or len(finals) != len(problem.decisions):
            raise ProblemError(f"shooting reference: needs as many final equalities as decision parameters "
                               f"({len(problem.decisions)}), got {len(finals)} final conditions")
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
        self.decision_names = tuple(problem.decisions)
        self.data_names = tuple(problem.data_vars)
        P = ca.vertcat(*[d.symbol for d in problem.decisions.values()])
        D = ca.vertcat(*[v[1] for v in problem.data_vars.values()]) if self.data_names else ca.SX(0, 1)
        theta = ca.vertcat(P, D)
        length = ca.SX.sym("L")
        dae = {"x": m.x, "p": ca.vertcat(m.p, length), "ode": length * m.f(m.x, ca.SX(0, 1), m.p)}
        opts = {"abstol": atol, "reltol": rtol, "linear_multistep_method": method, "max_num_steps": 100000}
        F = ca.integrator("shoot", "cvodes", dae, 0.0, 1.0, opts)
        Pm, Dm = ca.MX.sym("P", P.numel()), ca.MX.sym("D", D.numel())
        thm = ca.vertcat(Pm, Dm)
        static = ca.Function("static", [theta], [ca.vertcat(*x0), m.p, problem.start, problem.end])
        x0_m, p_m, s0, sf = static(thm)
        xf = F(x0=x0_m, p=ca.vertcat(p_m, sf - s0))["xf"]
        final = ca.Function("final", [m.x, m.s, theta], [ca.vertcat(*[c.expr - c.offset - c.lower for c in finals])])
        residual = ca.Function("residual", [Pm, Dm], [final(xf, sf, thm)])
        self._final_state = ca.Function("xf", [Pm, Dm], [xf])
        self._residual = residual
        self._rootfinder = ca.rootfinder("shooting", "newton", residual,
                                         {"abstol": tol, "max_iter": 50, "error_on_fail": False})

    def solve(self, data: Mapping | None = None, *, guess: Mapping | None = None) -> ShootingResult:
        """Find the decision parameters for the given data.

        Parameters
        ----------
        data : mapping, optional
            Problem data and model parameters by name (defaults otherwise).
        guess : mapping, optional
            Starting values of the decision parameters (default: their declared guesses);
            Newton converges to the root nearest in its basin, so the guess picks e.g. the
            low or high arc.
        """
        data = dict(data or {})
        guess = dict(guess or {})
        for what, given, known in (("data", data, self.data_names), ("guess", guess, self.decision_names)):
            unknown = [k for k in given if k not in known]
            if unknown:
                raise ProblemError(f"shooting reference: unknown {what} {unknown[0]!r}; known: {', '.join(known)}")
        D = np.array([float(data.get(n, self.problem.data_vars[n][2])) for n in self.data_names])
        P0 = np.array([float(guess.get(n, d.guess)) for n, d in self.problem.decisions.items()])
        tic = time.perf_counter()
        try:
            root = np.asarray(self._rootfinder(P0, D)).reshape(-1)
        except RuntimeError as err:                # CVODES failed on an iterate (e.g. a guard crossed)
            return ShootingResult(False, f"Newton (CVODES shooting) failed: the integration failed at an "
                                         f"iterate ({str(err).splitlines()[-1]}); try another guess of "
                                         f"{', '.join(self.decision_names)}", dict(zip(self.decision_names, P0)),
                                  {}, {}, time.perf_counter() - tic)
        elapsed = time.perf_counter() - tic
        stats = self._rootfinder.stats()
        xf = np.asarray(self._final_state(root, D)).reshape(-1)
        names = [c.name for c in self.problem.final_conditions]
        residuals = dict(zip(names, np.asarray(self._residual(root, D)).reshape(-1).tolist()))
        ok = bool(stats.get("success", False)) and np.all(np.isfinite(root))
        worst = max((abs(v) for v in residuals.values()), default=0.0)
        message = ("Newton (CVODES shooting) converged" if ok else
                   f"Newton (CVODES shooting) failed ({stats.get('return_status') or 'no convergence'}, largest "
                   f"residual {worst:.3g} after {stats.get('iter_count', '?')} iterations); try another guess "
                   f"of {', '.join(self.decision_names)} or a looser tol")
        return ShootingResult(ok, message, dict(zip(self.decision_names, root.tolist())),
                              dict(zip(self.problem.model.state_names, xf.tolist())), residuals, elapsed)
