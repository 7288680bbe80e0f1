"""The result of a collocation solve: :class:`Solution`, checked by :meth:`Solution.verify`.

A solution carries its solver's verdict (``method``: Ipopt, or Newton for a square
problem; ``success``, ``status``, ``message``, iterations, time), the decision
parameters, the objective, and the trajectory — the same
:class:`~aerotraj.trajectory.Trajectory` type a simulation returns, sampled at the mesh
and collocation points and interpolated between them with the collocation polynomials
(states) and the control polynomials (controls: constant or of degree ``k`` on each
interval, see ``OptimalControlProblem(control_degree=...)``), built on first access
(:meth:`Solution.values` and :attr:`Solution.final` give signals without it).
:meth:`Solution.verify` re-simulates the optimum with CVODES under the same control
signal and reports two figures: the local defect of every interval (CVODES restarted at
each mesh point from the collocation state) and the global open-loop error (one
simulation from the optimal initial state), with the final-condition residuals of the
simulated end point (the miss distance, for a target problem).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..trajectory import Trajectory
from ._resimulation import interval_parameters, local_defects, open_loop
from .errors import NotSolvedError
from .verdict import CONDITION_RTOL, CONVERGED, cap_hint

__all__ = ["Solution", "Verification"]


@dataclass(frozen=True)
class Verification:
    """Re-simulation of an optimum with CVODES: the local defects and the open-loop error.

    Relative figures divide an absolute error of a state by ``1 + max |x|``, the largest
    magnitude of that state over the solution's mesh and collocation points: the
    relative error of Betts (*Practical Methods for Optimal Control*, 2nd ed., §4.7.3,
    with his scale weights) and of GPOPS-II (Patterson, Hager & Rao 2015, eq. 19, which
    takes the maximum over one interval instead of the span). It is an absolute error
    for states of magnitude below 1 and a relative one above.

    Attributes
    ----------
    trajectory : Trajectory
        The open-loop CVODES simulation from the optimal initial state at the mesh
        points (``at(s)`` integrates from the mesh point before ``s``).
    final_residuals : dict
        For each final condition (by name), its violation by the simulated final point
        in the condition's unit: ``value − target`` for an equality, the distance outside
        the bounds (0 inside) for an inequality (the miss distance of a target problem).
    state_errors : dict
        For each state, the largest ``|simulated − collocation|`` of the open-loop
        simulation over the mesh points (the largest of :attr:`global_errors`).
    local_defects : dict
        For each state, an array of ``N`` signed local defects: CVODES restarted at mesh
        point ``i`` from the collocation state with interval ``i``'s own control, minus
        the collocation state at mesh point ``i + 1``.
    global_errors : dict
        For each state, ``|simulated − collocation|`` of the open-loop simulation at the
        ``N + 1`` mesh points.
    scales : dict
        For each state, ``1 + max |x|`` over the solution's points (the divisor of the
        relative figures).
    rtol, atol : float
        The CVODES tolerances: the figures are accurate to about these.
    """

    trajectory: Trajectory
    final_residuals: dict
    state_errors: dict
    local_defects: dict
    global_errors: dict
    scales: dict
    rtol: float
    atol: float

    @property
    def max_residual(self) -> float:
        """Largest absolute final-condition residual (0 without final conditions)."""
        return max((abs(v) for v in self.final_residuals.values()), default=0.0)

    @property
    def relative_local_defects(self) -> np.ndarray:
        """Relative local defect of every interval: ``max over states |e_i| / (1 + max |x|)``, shape ``(N,)``."""
        return np.max([np.abs(e) / self.scales[n] for n, e in self.local_defects.items()], axis=0)

    @property
    def max_local_defect(self) -> float:
        """The largest relative local defect over the intervals (the figure mesh refinement drives down)."""
        return float(np.max(self.relative_local_defects, initial=0.0))

    @property
    def max_global_error(self) -> float:
        """The largest relative open-loop error over the mesh points and states."""
        return max((float(np.max(e)) / self.scales[n] for n, e in self.global_errors.items()), default=0.0)


class Solution:
    """An optimal-control solution (in the style of scipy's ``OptimizeResult``).

    Made by :meth:`CollocationSolver.solve` from the ``solver`` that produced it, the
    raw ``nlp`` result and ``stats`` of the NLP solver, the parameter vector it was
    solved for, its wall ``solve_time`` [s] and a ``note`` for the message (why Ipopt rather
    than Newton, for instance).

    Parameters
    ----------
    solver : CollocationSolver
        The transcribed problem that produced the solution.
    nlp : dict
        Raw NLP result (``x``, ``f``, ``g``, ``lam_x``, ``lam_g``).
    stats : dict
        Statistics of the NLP solver.
    data : ndarray
        The parameter vector it was solved for (problem and model parameters, in the
        solver's ``parameter_names`` order).
    solve_time : float
        Wall time of the solver call [s].
    note : str
        Added to the message (why Ipopt rather than Newton, for instance).
    row_scales : ndarray, optional
        The scale of every constraint row in the solve (the size of a condition on zero,
        :mod:`aerotraj.ocp.verdict`); ones if None.
    options : dict, optional
        The NLP solver's options (the iteration cap a failure message names).
    scales : dict, optional
        The scale of every name in this solve (:mod:`aerotraj.ocp.scaling`).

    Attributes
    ----------
    scales : dict
        The scale of every state, control and decision Ipopt used in this solve (sized
        by the statement and this solve's own starting point); empty without scaling
        or for a Newton solve.
    success : bool
        The solver converged, every initial and final condition holds in natural units
        relative to its own size, and every model guard holds along the solution
        (:mod:`aerotraj.ocp.verdict`).
    method : str
        The solver that produced this answer: ``"ipopt"`` or ``"newton"`` (Newton's
        method on the equations of a square problem, :mod:`aerotraj.ocp.newton`).
    status : str
        Its return status: Ipopt's (``"Solve_Succeeded"``, ``"Infeasible_Problem_Detected"``
        …); ``"Solve_Succeeded"`` for a converged Newton solve.
    message : str
        What happened (which solver, and why), and on failure what to try.
    iterations : int
        Ipopt iterations, or Newton iterations (Jacobian evaluations).
    objective : float
        Value of the stated objective (terminal + integral, with its sign as stated).
    variables : dict
        Decision variables by name.
    parameters : dict
        The problem parameters (and model parameters) the solve used, by name.
    stats : dict
        Solver statistics: ``solver.stats()`` of Ipopt with ``"solver": "ipopt"`` (and
        ``"newton"``: the statistics of a Newton attempt that failed), or those of
        Newton (``"solver": "newton"``, ``linear_solver``, ``iter_count``, ``residual``).
    nlp : dict
        Raw NLP result (``x``, ``f``, ``g``, ``lam_x``, ``lam_g``), what
        ``solve(start=this)`` warm-starts from (a Newton solution has zero multipliers,
        those of a problem without objective).
    solve_time : float
        Wall time of the solver call [s].
    solver : CollocationSolver
        The solver (and problem) this solution belongs to.
    refinement : MeshRefinement or None
        The mesh history when the solution comes from
        :meth:`OptimalControlProblem.refine` (:mod:`aerotraj.ocp.refinement`), else None.
    """

    def __init__(self, solver, nlp: dict, stats: dict, data: np.ndarray, solve_time: float, note: str = "",
                 row_scales=None, options=None, scales=None):
        self.solver = solver
        self.scales = dict(scales or {})
        self.nlp = nlp
        self.refinement = None
        self.stats = dict(stats)
        self.method = str(stats.get("solver", "ipopt"))
        newton = self.method == "newton"
        self.status = "Solve_Succeeded" if newton else str(stats.get("return_status", "unknown"))
        self.iterations = int(stats.get("iter_count", 0))
        self.solve_time = float(solve_time)
        prob = solver.problem
        self._decisions, self._Z, self._U = solver.unpack(nlp["x"])
        self._data = np.asarray(data, dtype=float)
        self.variables = dict(zip(solver.variable_names, self._decisions.tolist()))
        self.parameters = dict(zip(solver.parameter_names, self._data.tolist()))
        self.objective = prob.sense * float(nlp["f"][0])
        start, end, bad = solver.post(nlp["x"], self._data)
        self.start, self.end = float(start[0]), float(end[0])
        converged = bool(stats.get("success", False)) if newton else self.status in CONVERGED
        unmet = solver.unmet_conditions(nlp["g"], self._theta, row_scales)
        if not converged and not unmet and self.status == "Feasible_Point_Found" and not prob.has_objective:
            # a square system: the feasible point is the answer if every row holds
            converged = solver.largest_violation(nlp["g"], row_scales) <= CONDITION_RTOL
        guard = solver.violated_guard(self._Z, self._U, self._theta, self.end) if np.any(bad > 0) else None
        self.success = converged and guard is None and not unmet
        suffix = f" ({note})" if note else ""
        if converged and unmet:
            self.message = (f"{'Newton' if newton else 'Ipopt'} stopped ({self.status}) but in natural units "
                            f"{'; '.join(unmet)}: the target may be out of reach, or give the constrained "
                            f"quantity a scale of the target's size (ocp.scale(name, value)){suffix}")
        elif not converged:
            inf_pr = stats.get("iterations", {}).get("inf_pr", [math.nan])
            ctrl = prob.control
            hint = (f", or control_degree={prob.scheme.degree - 1}: with control_degree equal to the collocation "
                    f"degree the dynamics do not determine the control polynomials"
                    if prob.model.nu and ctrl.degree == prob.scheme.degree else "")
            self.message = (f"Ipopt failed: {self.status} after {self.iterations} iterations (constraint "
                            f"violation {inf_pr[-1] if inf_pr else math.nan:.3g}); the solution holds the "
                            f"last iterate{cap_hint(self.status, self.iterations, options or {})}. Try a better "
                            f"guess, different bounds on the decision parameters, or more intervals{hint}{suffix}")
        else:
            solved = (f"Newton (collocation equations, {stats.get('linear_solver')}): converged in "
                      f"{self.iterations} iterations, largest scaled residual {stats.get('residual', math.nan):.1e}"
                      if newton else f"Ipopt: {self.status} in {self.iterations} iterations")
            if guard is not None:
                self.message = (f"{solved.split(':')[0]} converged but the model's equations are invalid along "
                                f"the solution: {guard}{suffix}")
            else:
                self.message = solved + suffix

    @property
    def _theta(self) -> np.ndarray:
        return np.concatenate([self._decisions, self._data])

    @property
    def model_parameters(self) -> dict:
        """Values of every model parameter (data or decision) by name."""
        values = {**self.parameters, **self.variables}
        return {n: values[n] for n in self.solver.problem.model.parameter_names}

    @property
    def initial_state(self) -> dict:
        """States at the start of the span, by name."""
        return dict(zip(self.solver.problem.model.state_names, map(float, self._Z[:, 0])))

    @property
    def final_state(self) -> dict:
        """States at the end of the span, by name."""
        return dict(zip(self.solver.problem.model.state_names, map(float, self._Z[:, -1])))

    @property
    def controls(self) -> dict:
        """Control values at the control points, by name (see :attr:`control_points`).

        Piecewise-constant controls: one value per mesh interval. Polynomials of degree
        ``k``: the values at the ``k + 1`` Gauss–Lobatto points of each interval, interval
        by interval (``N (k + 1)`` values, or ``N k + 1`` for continuous controls, whose
        neighbouring intervals share the value at their common mesh point).
        """
        return {n: self._U[i].copy() for i, n in enumerate(self.solver.problem.model.control_names)}

    @property
    def control_points(self) -> np.ndarray:
        """Values of the independent variable at the control points (those of :attr:`controls`).

        The interval midpoints for piecewise-constant controls; for discontinuous
        polynomials an interior mesh point appears twice (the end of one interval and
        the start of the next).
        """
        return self.solver.control_points(self.start, self.end)

    def control_at(self, s) -> dict:
        """The control polynomials at values ``s`` of the independent variable, by name.

        At an interior mesh point the interval that starts there applies (the controls
        are right-continuous); at the end of the span, the last interval.

        Parameters
        ----------
        s : float or array_like
            Values inside the span.

        Returns
        -------
        dict of str to ndarray
            One array of ``len(s)`` values per control.
        """
        U, _ = self._control_at(s)
        return {n: U[i] for i, n in enumerate(self.solver.problem.model.control_names)}

    def _interval_of(self, s):
        """Interval index and local coordinate ``τ ∈ [0, 1]`` of values ``s``."""
        prob = self.solver.problem
        mesh = self.mesh
        s = np.atleast_1d(np.asarray(s, dtype=float))
        k = np.clip(np.searchsorted(mesh, s, side="right") - 1, 0, prob.intervals - 1)
        return k, (s - mesh[k]) / np.diff(mesh)[k]

    def _control_at(self, s):
        """Control-polynomial values at ``s``, shape ``(nu, len(s))``, and the intervals."""
        prob = self.solver.problem
        k, tau = self._interval_of(s)
        blocks = self._U[:, prob.control.columns(prob.intervals)]                # (nu, k+1, N)
        return np.einsum("nj,ujn->un", prob.control.basis_matrix(tau), blocks[:, :, k]), k

    @property
    def mesh(self) -> np.ndarray:
        """Mesh points in the independent variable."""
        mesh = self.start + (self.end - self.start) * self.solver.problem.mesh
        mesh[0], mesh[-1] = self.start, self.end             # exact ends: a span need not start at 0
        return mesh

    def _state_at(self, s):
        """Collocation-polynomial interpolation of the states at values ``s``."""
        prob = self.solver.problem
        d = prob.scheme.degree
        k, tau = self._interval_of(s)
        basis = prob.scheme.basis_matrix(tau)                                   # (n, d+1)
        blocks = self._Z[:, :-1].reshape(self._Z.shape[0], prob.intervals, d + 1)  # (nx, N, d+1)
        return np.einsum("nj,xnj->xn", basis, blocks[:, k, :]), k

    @cached_property
    def _points(self):
        """Independent variable, states, controls and outputs at the mesh and collocation points.

        Radau's last point of an interval, which is the next mesh point, is kept once.
        """
        solver, prob = self.solver, self.solver.problem
        m, d = prob.model, prob.scheme.degree
        pts = solver.points(self.start, self.end)
        keep = np.ones(pts.size, dtype=bool)
        if prob.scheme.tau[-1] == 1.0:                                           # Radau: τ_d = next mesh point
            keep[d:-1:d + 1] = False
        U = solver.controls_at_columns(self._U)
        Y = solver.column_outputs(self.nlp["x"], self._data)
        signals = {n: self._Z[i, keep] for i, n in enumerate(m.state_names)}
        signals.update({n: U[i, keep] for i, n in enumerate(m.control_names)})
        signals.update({n: Y[i, keep] for i, n in enumerate(m.output_names)})
        return pts[keep], signals

    def values(self, name: str) -> np.ndarray:
        """A signal at the mesh and collocation points (``trajectory[name]``, without building it).

        Parameters
        ----------
        name : str
            Signal name.
        """
        grid, signals = self._points
        if name == self.solver.problem.model.independent.name:
            return grid.copy()
        if name not in signals:
            raise KeyError(f"unknown signal {name!r}; signals: {', '.join(signals)}")
        return signals[name].copy()

    @property
    def final(self) -> dict:
        """The independent variable, states, controls and outputs at the end of the span, by name.

        The same as ``trajectory.final``, without building the trajectory.
        """
        grid, signals = self._points
        return {self.solver.problem.model.independent.name: float(grid[-1]),
                **{n: float(v[-1]) for n, v in signals.items()}}

    @cached_property
    def trajectory(self) -> Trajectory:
        """States, controls and outputs at the mesh and collocation points.

        ``trajectory.at(s)`` evaluates the states with the collocation polynomials and
        the controls with the control polynomials (outputs are interpolated linearly).
        """
        prob = self.solver.problem
        m, d = prob.model, prob.scheme.degree
        grid, signals = self._points
        if not np.all(np.diff(grid) > 0):
            raise ValueError(f"the solution's span [{self.start}, {self.end}] is empty or reversed "
                             f"({self.message}); no trajectory to show")
        variables = [m.independent, *m.states, *m.controls, *m.outputs]
        states, controls = m.state_names, m.control_names

        def interpolant(s):
            x, _ = self._state_at(s)
            u, _ = self._control_at(s)
            return {**dict(zip(states, x[:, 0])), **dict(zip(controls, u[:, 0]))}

        ctrl = prob.control
        scheme = f"{prob.scheme.points} degree {d}, {prob.intervals} intervals"
        if ctrl.degree:
            scheme += f", {'continuous ' if ctrl.continuous else ''}controls of degree {ctrl.degree}"
        meta = {"solver": f"{self.method} (direct collocation)", "status": self.status, "success": self.success,
                "iterations": self.iterations, "objective": self.objective, "variables": self.variables,
                "scheme": scheme}
        return Trajectory(m.independent.name, grid, {n: v.copy() for n, v in signals.items()},
                          units={v.name: v.unit for v in variables},
                          descriptions={v.name: v.description for v in variables}, meta=meta,
                          interpolant=interpolant)

    def resample(self, points: int = 201) -> Trajectory:
        """The solution on a uniform grid of ``points`` values of the independent variable.

        States come from the collocation polynomials, controls from the control
        polynomials (piecewise constant for ``control_degree=0``), outputs are evaluated
        from them: a smooth curve for plots and tables.

        Parameters
        ----------
        points : int
            Number of grid points, at least 2.
        """
        solver, prob = self.solver, self.solver.problem
        m = prob.model
        if not (isinstance(points, (int, np.integer)) and points >= 2):
            raise ValueError(f"points must be an integer of at least 2, got {points!r}")
        grid = np.linspace(self.start, self.end, int(points))
        X, _ = self._state_at(grid)
        U, _ = self._control_at(grid)
        Y = solver.outputs_at(X, U, self._theta, grid)
        signals = {n: X[i] for i, n in enumerate(m.state_names)}
        signals.update({n: U[i] for i, n in enumerate(m.control_names)})
        signals.update({n: Y[i] for i, n in enumerate(m.output_names)})
        base = self.trajectory
        return Trajectory(m.independent.name, grid, signals, units=dict(base.units),
                          descriptions=dict(base.descriptions), meta=dict(base.meta))

    def _flow_inputs(self, rtol: float, atol: float):
        """The CVODES interval flow, its parameter columns and the collocation states at the mesh points."""
        prob = self.solver.problem
        flow = self.solver.interval_flow(rtol, atol)
        Q = interval_parameters(prob.control, self._U, self.mesh, self.solver.model_p(self._theta))
        return flow, Q, self._Z[:, ::prob.scheme.degree + 1]

    def state_scales(self) -> np.ndarray:
        """``1 + max |x|`` of every state over the mesh and collocation points, shape ``(nx,)``."""
        return 1.0 + np.max(np.abs(self._Z), axis=1)

    def relative_local_defects(self, *, rtol: float = 1e-12, atol: float = 1e-12) -> np.ndarray:
        """The relative local defect of every interval (see :class:`Verification`), shape ``(N,)``.

        What :meth:`verify` reports as ``relative_local_defects``, without the open-loop
        simulation and the trajectory: the figure mesh refinement needs.

        Parameters
        ----------
        rtol, atol : float
            CVODES tolerances.
        """
        flow, Q, Zm = self._flow_inputs(rtol, atol)
        return np.max(np.abs(local_defects(flow, Zm, Q)) / self.state_scales()[:, None], axis=0)

    def verify(self, *, rtol: float = 1e-12, atol: float = 1e-12) -> Verification:
        """Re-simulate the optimum with CVODES: local defect of every interval and open-loop error.

        Two figures, each accurate to the CVODES tolerances (within about 50 times
        ``rtol``, measured against closed forms and scipy's DOP853 in
        ``tests/test_ocp_verify.py``; :mod:`aerotraj.ocp._resimulation`):

        * the **local defect** of interval ``i``: CVODES started at mesh point ``i`` from
          the collocation state, under the interval's own control (its constant or
          polynomial, held up to the next mesh point even if the control jumps there),
          minus the collocation state at mesh point ``i + 1`` — the error the
          collocation made on that interval alone, which mesh refinement drives down;
        * the **global open-loop error**: one simulation from the optimal initial state
          under the solution's control signal, CVODES restarted at every mesh point
          (where the controls may jump), against the collocation states at the mesh
          points — the local defects propagated by the dynamics.

        Parameters
        ----------
        rtol, atol : float
            CVODES tolerances.

        Returns
        -------
        Verification
            The simulated trajectory, the final-condition residuals of the simulated end
            point (e.g. the miss distance at the target), the local defects and the
            open-loop errors (absolute and relative).

        Raises
        ------
        NotSolvedError
            The solve failed (``success`` is false): its last iterate is no trajectory of
            the model to re-simulate; the message says why the solve failed.
        """
        if not self.success:
            raise NotSolvedError(f"verify() re-simulates a converged solution; this solve failed: {self.message}")
        prob = self.solver.problem
        m = prob.model
        flow, Q, Zm = self._flow_inputs(rtol, atol)
        X = open_loop(flow, self._Z[:, 0], Q)
        defects = local_defects(flow, Zm, Q)
        names = m.state_names
        gerr = np.abs(X - Zm)
        scales = dict(zip(names, self.state_scales().tolist()))
        xf = X[:, -1]
        uf = self._U[:, -1] if m.nu else np.zeros(0)
        values = self.solver.boundary_residuals("final", xf, uf, self.end, self._theta)
        residuals = {}
        for c, v in zip(prob.final_conditions, values):
            r = v - c.lower if c.lower == c.upper else max(c.lower - v, 0.0, v - c.upper)
            residuals[c.name] = float(r)
        return Verification(self._simulated_trajectory(X, flow, Q, rtol, atol), residuals,
                            dict(zip(names, np.max(gerr, axis=1).tolist())),
                            {n: defects[i].copy() for i, n in enumerate(names)},
                            {n: gerr[i].copy() for i, n in enumerate(names)}, scales, float(rtol), float(atol))

    def _simulated_trajectory(self, X, flow, Q, rtol, atol) -> Trajectory:
        """The open-loop simulation ``X`` at the mesh points as a trajectory (``at`` integrates on)."""
        solver, prob = self.solver, self.solver.problem
        m = prob.model
        mesh = self.mesh
        N = mesh.size - 1
        U, _ = self._control_at(mesh)
        Y = solver.outputs_at(X, U, self._theta, mesh)
        signals = {n: X[i] for i, n in enumerate(m.state_names)}
        signals.update({n: U[i] for i, n in enumerate(m.control_names)})
        signals.update({n: Y[i] for i, n in enumerate(m.output_names)})
        variables = [m.independent, *m.states, *m.controls, *m.outputs]

        def interpolant(s):
            i = int(np.clip(np.searchsorted(mesh, s, side="right") - 1, 0, N - 1))
            tau = (min(max(s, mesh[i]), mesh[i + 1]) - mesh[i]) / (mesh[i + 1] - mesh[i])
            q = Q[:, i].copy()
            q[m.nu * (prob.control.degree + 1) + 2] = tau            # b, the end of the part integrated
            x = np.asarray(flow(X[:, i], q)).reshape(-1) if tau > 0 else X[:, i]
            u, _ = self._control_at([s])
            y = solver.outputs_at(x[:, None], u, self._theta, [s])[:, 0]
            return {**dict(zip(m.state_names, x)), **dict(zip(m.control_names, u[:, 0])),
                    **dict(zip(m.output_names, y))}

        meta = {"solver": f"CVODES (rtol {rtol:g}, atol {atol:g}), restarted at every mesh point", "runs": N}
        return Trajectory(m.independent.name, mesh.copy(), signals, units={v.name: v.unit for v in variables},
                          descriptions={v.name: v.description for v in variables}, meta=meta,
                          interpolant=interpolant)

    def __repr__(self) -> str:
        params = ", ".join(f"{k}={v:.10g}" for k, v in self.variables.items())
        return (f"<Solution success={self.success} {self.method} {self.status!r} iterations={self.iterations} "
                f"objective={self.objective:.10g} {params}>")

