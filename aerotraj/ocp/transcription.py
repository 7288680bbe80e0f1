"""Direct-collocation transcription of an :class:`OptimalControlProblem` and its Ipopt solver.

The NLP variables are the decision variables, the states at every mesh and collocation
point (one column each, ``N (d+1) + 1`` columns) and the controls at their control
points (:class:`~aerotraj.ocp.collocation.ControlScheme`: one value per interval for
piecewise-constant controls, ``k + 1`` per interval — ``k`` with continuity — for
polynomials of degree ``k``). The rows of one interval — collocation defects
``h f(x_r, u(τ_r)) − Σ_j C[j, r] x_j`` with the interval's control polynomial evaluated
at the collocation points (a constant matrix times its control values), continuity with
the next mesh point, path constraints — and its quadrature of the integral cost are one
CasADi SX Function (its linear part a constant matrix), evaluated on all ``N`` intervals
at once with ``Function.map``: no Python loop over intervals. Its derivatives are taken
once on the single interval and mapped too (:mod:`aerotraj.ocp.blocks`). The NLP is
built once, with the problem parameters (model parameters and
:meth:`OptimalControlProblem.parameter`) as NLP parameters, so a re-solve for new data never
rebuilds. :class:`PhaseTranscription` is one phase's part (layout, blocks, scales);
:class:`CollocationSolver` assembles it into one NLP solved by
:class:`~aerotraj.ocp.nlp.NLPCore`, as a multi-phase problem assembles several. A solver
keeps no answer: ``solve(..., start=previous)`` is the one warm start.

A square problem (as many equality constraints as variables, no objective — a target
problem such as the bow elevation) can also be solved by Newton's method on the same
equations (:mod:`aerotraj.ocp.newton`), with Ipopt as the fallback: ``solve(...,
solver="ipopt" | "newton" | "auto")``, and each :class:`Solution` says which solver
produced it.
"""

from __future__ import annotations

import math
from typing import Mapping

import casadi as ca
import numpy as np

from ._buffers import BufferedCall
from ._resimulation import interval_flow
from .blocks import Block, assemble_nlp
from .guess import initial_guess
from .newton import SquareNewton, square_reason
from .nlp import IPOPT_DEFAULTS, IPOPT_WARM, NLPCore
from .errors import ProblemError
from .scaling import NEGLIGIBLE, Scales, name_scale, propagated_scales, scaling_mode, sized
from .solution import Solution
from .verdict import largest_violation, unmet_conditions

__all__ = ["PhaseTranscription", "CollocationSolver", "IPOPT_DEFAULTS", "IPOPT_WARM", "SOLVERS", "parameter_values",
           "start_point"]

#: Values of ``solver=``: ``"ipopt"`` always; ``"newton"`` on a square problem (Ipopt if
#: it is not square or Newton fails); ``"auto"``: Newton for the warm re-solves of a square
#: problem, Ipopt for everything else.
SOLVERS = ("ipopt", "newton", "auto")

def parameter_values(parameters: Mapping | None, declared: Mapping, decisions=()) -> np.ndarray:
    """The NLP parameter vector: values by name, declared defaults for the rest.

    Parameters
    ----------
    parameters : mapping, optional
        Values by name.
    declared : mapping of name to (Var, symbol, default)
        Every parameter in NLP order.
    decisions : sequence of str
        Decision names (for the hint when one is given as a parameter).
    """
    data = dict(parameters or {})
    unknown = [k for k in data if k not in declared]
    if unknown:
        hint = " (it is a decision variable: bound it with bounds=)" if unknown[0] in decisions else ""
        raise ProblemError(f"unknown parameter {unknown[0]!r}{hint}; parameters of this problem: "
                           f"{', '.join(declared)}")
    values = []
    for name, (var, _, default) in declared.items():
        val = data.get(name, default)
        try:
            val = float(val)
        except (TypeError, ValueError):
            raise ProblemError(f"parameter {name!r} must be a number, got {val!r}") from None
        if not math.isfinite(val):
            raise ProblemError(f"parameter {name!r} [{var.unit}] ({var.description}) has no finite value "
                               f"({val}): pass it as solve(parameters={{{name!r}: ...}})")
        values.append(val)
    return np.array(values)


class PhaseTranscription:
    """The direct-collocation transcription of one phase: its layout, blocks and scales.

    What one phase contributes to an NLP — the NLP variables' layout (decisions, states
    at every column, controls at every control point), the interval and boundary
    blocks with their row bounds, the variable bounds, and the rule that sizes every
    variable and row (:mod:`aerotraj.ocp.scaling`) — and the numeric helpers a
    :class:`~aerotraj.ocp.solution.Solution` reads its answer with. Solving is not its
    job: :class:`CollocationSolver` (one phase) and
    :class:`~aerotraj.ocp.multiphase_solver.MultiPhaseSolver` (many) assemble the blocks
    into one NLP and solve it with :class:`~aerotraj.ocp.nlp.NLPCore`.

    Parameters
    ----------
    problem : OptimalControlProblem
        The validated statement.
    scaling : bool or {"auto", "none"}
        ``True``/``"auto"`` (default): Ipopt solves the NLP in scaled variables, rows and
        objective (:mod:`aerotraj.ocp.scaling`; user scales by name from
        :meth:`OptimalControlProblem.scale`); ``False``/``"none"``: in natural units.

    Attributes
    ----------
    problem : OptimalControlProblem
    n_variables, n_constraints : int
        Size of the phase's part of the NLP.
    blocks : list of Block
        Its interval and boundary blocks (:mod:`aerotraj.ocp.blocks`).
    lbg, ubg, lbx, ubx : ndarray
        Bounds of its rows and variables.
    shape : tuple of int
        ``(decisions, nx, state columns, nu, control points)``.
    scaling : bool
        Ipopt sees the scaled NLP.
    """

    def __init__(self, problem, *, scaling=True):
        self.scaling = scaling_mode(scaling)
        self.problem = problem
        m, sch, ctrl = problem.model, problem.scheme, problem.control
        d, N, nx, nu = sch.degree, problem.intervals, m.nx, m.nu
        k, ncu = ctrl.degree, ctrl.count(N)
        self.variable_names = tuple(problem.variables)
        self.parameter_names = tuple(problem.parameters)
        P = ca.vertcat(*[dec.symbol for dec in problem.variables.values()]) if self.variable_names \
            else ca.SX(0, 1)
        D = ca.vertcat(*[v[1] for v in problem.parameters.values()]) if self.parameter_names else ca.SX(0, 1)
        theta = ca.vertcat(P, D)
        ncol = N * (d + 1) + 1
        n_dec = len(self.variable_names)
        self.span_function = ca.Function("span", [theta], [problem.start, problem.end])

        # pointwise expressions: path bounds and integrand
        x, u, s = m.x, m.u, m.s
        path_exprs = [b.expr - b.offset for b in self._path_constraints()]
        pointwise = ca.Function("pointwise", [x, u, s, theta],
                                [ca.vertcat(*path_exprs) if path_exprs else ca.SX(0, 1),
                                 problem.integral_cost])
        # one interval: states at its d+1 points, controls at its k+1 control points
        Xc, uk = ca.SX.sym("Xc", nx, d + 1), ca.SX.sym("u", nu, k + 1)
        sk, hk = ca.SX.sym("s"), ca.SX.sym("h")
        tau = sch.tau
        s_pts = sk + hk * ca.DM(tau).T
        # controls at the d+1 points: the constant itself, or the polynomial through the control points
        u_pts = uk if k == 0 else ca.mtimes(uk, ca.DM(ctrl.basis_matrix(tau).T))
        rates = hk * m.f.map(d)(Xc[:, 1:], u_pts if k == 0 else u_pts[:, 1:], m.p)   # nonlinear part of the defects
        path_pts, integrand = pointwise.map(d + 1)(Xc, u_pts, s_pts, theta)
        quad = hk * ca.mtimes(integrand[:, 1:], ca.DM(sch.B))
        # Path rows at every collocation point with the interval's own control. Radau's τ_d = 1 is a
        # collocation point: its rows are the interval's own unless continuous controls make them the
        # next interval's first rows (the same state and control), and the last interval's then stand
        # for the final point's.
        shared_end = tau[-1] == 1.0 and ctrl.continuous
        self._path_cols = list(range(d)) if shared_end else list(range(d + 1))
        self._final_path = tau[-1] < 1.0 or shared_end
        interval = ca.Function("interval", [Xc, uk, sk, hk, theta], [rates, quad, path_pts[:, self._path_cols]])

        self._boundary = {}
        for side, conds in (("initial", problem.initial_conditions), ("final", problem.final_conditions)):
            self._boundary[side] = ca.Function(side, [x, u, s, theta], [
                ca.vertcat(*[c.expr - c.offset for c in conds]) if conds else ca.SX(0, 1)])
        self._offsets = {side: ca.Function(f"{side}_offsets", [theta], [
            ca.vertcat(*[c.offset for c in conds]) if conds else ca.SX(0, 1)])
            for side, conds in (("initial", problem.initial_conditions), ("final", problem.final_conditions))}
        terminal = ca.Function("terminal", [x, u, s, theta], [problem.terminal_cost])
        self.blocks, lbg, ubg = self._blocks(interval, pointwise, terminal)
        self.lbg, self.ubg = np.concatenate(lbg), np.concatenate(ubg)
        self.lbx, self.ubx = self._variable_bounds(ncol)
        self.n_variables, self.n_constraints = n_dec + nx * ncol + nu * ncu, self.lbg.size
        self.shape = (len(self.variable_names), nx, ncol, nu, ncu)
        self._column_interval = np.minimum(np.arange(ncol) // (d + 1), N - 1)
        self._column_controls = self._column_control_points(ncol) if k else None
        self._guards = m.guard_function.map(ncol) if m.guards else None
        self._theta_to_p = ca.Function("model_p", [theta], [m.p])
        fixed = [(self._plain(c.expr), c) for c in problem.initial_conditions if c.lower == c.upper]
        fixed = [(kind_i[1], c) for kind_i, c in fixed if kind_i is not None and kind_i[0] == "state"]
        self.fixed_states = [i for i, _ in fixed]
        self.fixed_values = ca.Function("fixed_x0", [theta], [ca.vertcat(*[c.offset + c.lower for _, c in fixed])
                                                               if fixed else ca.SX(0, 1)])
        self.post = self._post_function(ncol)
        self._column_outputs = None

    # -- construction helpers ----------------------------------------------------------
    def _column_control_points(self, ncol):
        """Which control points make the controls at every state column, and with what weights.

        ``(points, weights)``, each of shape ``(k + 1, ncol)``: the controls at column ``c`` are
        ``Σ_m weights[m, c] U[:, points[m, c]]``. A column at a mesh point takes the polynomial of
        the interval it starts (the last column: the end of the last interval), as the interval
        blocks do. Storage is ``O(k N)``, not the ``O(N²)`` of a dense matrix.
        """
        prob = self.problem
        d, N, ctrl = prob.scheme.degree, prob.intervals, prob.control
        cols = ctrl.columns(N)                                                   # (k+1, N)
        basis = ctrl.basis_matrix(prob.scheme.tau)                               # (d+1, k+1)
        points = np.concatenate([np.repeat(cols, d + 1, axis=1), cols[:, -1:]], axis=1)
        weights = np.concatenate([np.tile(basis.T, (1, N)), ctrl.basis_matrix([1.0]).T], axis=1)
        assert points.shape[1] == ncol
        return points, weights

    def controls_at_columns(self, U):
        """Controls at every state column from the control-point values ``U`` (nu, ncu).

        Parameters
        ----------
        U : ndarray or casadi.SX
            Values at the control points; the result has one column per state column.
        """
        if self._column_controls is None:                     # piecewise constant: the interval's value
            return U[:, self._column_interval.tolist()] if isinstance(U, ca.SX) else U[:, self._column_interval]
        points, weights = self._column_controls
        if isinstance(U, ca.SX):
            ncu, ncol = U.shape[1], points.shape[1]
            keep = weights != 0.0
            matrix = ca.DM(ca.Sparsity.triplet(ncu, ncol, points[keep].tolist(),
                                               np.nonzero(keep)[1].tolist()), weights[keep])
            return ca.mtimes(U, matrix)
        return np.einsum("mc,umc->uc", weights, np.asarray(U)[:, points])

    def _blocks(self, interval, pointwise, terminal):
        """The interval and boundary blocks of the NLP with their constraint bounds."""
        prob = self.problem
        m, d, N = prob.model, prob.scheme.degree, prob.intervals
        k, ncu = prob.control.degree, prob.control.count(N)
        nx, nu, n_dec = m.nx, m.nu, len(self.variable_names)
        ncol = N * (d + 1) + 1
        n_p = len(self.parameter_names)
        z_index = n_dec + np.arange(nx * ncol).reshape(ncol, nx).T                # (nx, ncol)
        u_index = n_dec + nx * ncol + np.arange(nu * ncu).reshape(ncu, nu).T      # (nu, ncu)
        p_index = np.arange(n_dec)
        Pv, Dv = ca.SX.sym("P", n_dec), ca.SX.sym("D", n_p)
        th = ca.vertcat(Pv, Dv)
        s0, sf = self.span_function(th)
        sense = prob.sense

        # interval i: v = [states at its d+1 points; state at the next mesh point; controls at its k+1
        # control points; decisions], rows = [collocation defects h f(x_r, u_r) − Σ_j C[j, r] x_j;
        # continuity x_next − Σ_j D[j] x_j; path]
        Xc, x_next, c = ca.SX.sym("Xc", nx, d + 1), ca.SX.sym("xn", nx), ca.SX.sym("c", 2)
        uk = ca.SX.sym("u", nu, k + 1)
        rates, quad, path = interval(Xc, uk, s0 + (sf - s0) * c[0], (sf - s0) * c[1], th)
        fn = ca.Function("interval_rows", [ca.vertcat(ca.vec(Xc), x_next, ca.vec(uk), Pv), Dv, c],
                         [ca.vertcat(ca.vec(rates), ca.SX.zeros(nx), ca.vec(path)), sense * quad])
        eye = np.eye(nx)
        linear = np.zeros((fn.size1_out(0), fn.size1_in(0)))
        linear[:nx * d, :nx * (d + 1)] = -np.kron(prob.scheme.C.T, eye)
        linear[nx * d:nx * (d + 1), :nx * (d + 1)] = -np.kron(prob.scheme.D[None, :], eye)
        linear[nx * d:nx * (d + 1), nx * (d + 1):nx * (d + 2)] = eye
        cols = np.arange(N)[None, :] * (d + 1) + np.arange(d + 1)[:, None]       # (d+1, N)
        ucols = prob.control.columns(N)                                          # (k+1, N)
        index = np.vstack([z_index[:, cols].transpose(1, 0, 2).reshape((d + 1) * nx, N),
                           z_index[:, (d + 1)::(d + 1)],
                           u_index[:, ucols].transpose(1, 0, 2).reshape((k + 1) * nu, N),
                           np.repeat(p_index[:, None], N, axis=1)])
        consts = np.vstack([prob.mesh[:-1], np.diff(prob.mesh)])
        blocks = [Block(fn, index, consts, linear)]
        path_lb = [b.lower for b in self._path_constraints()]
        path_ub = [b.upper for b in self._path_constraints()]
        per = nx * (d + 1)
        npc = len(self._path_cols)
        lbg = [np.tile(np.concatenate([np.zeros(per), np.tile(path_lb, npc)]), N)]
        ubg = [np.tile(np.concatenate([np.zeros(per), np.tile(path_ub, npc)]), N)]
        # an event's side holds before the final point: the last interval's rows at τ = 1 (Radau) are that point
        before = [i for i, b in enumerate(self._path_constraints()) if not b.final]
        ends = [j for j, c in enumerate(self._path_cols) if prob.scheme.tau[c] == 1.0]
        rows = [(N - 1) * (per + len(path_lb) * npc) + per + j * len(path_lb) + i for j in ends for i in before]
        lbg[0][rows], ubg[0][rows] = -np.inf, np.inf

        # boundary points: v = [state; control; decisions] (the first and the last control point are
        # the controls at the start and the end of the span: a degree-0 control's own value, or the
        # polynomial's value at the interval's end)
        x, u = ca.SX.sym("x", nx), ca.SX.sym("u", nu)
        for side, conds, col, ucol, s_b in (("initial", prob.initial_conditions, 0, 0, s0),
                                            ("final", prob.final_conditions, ncol - 1, ncu - 1, sf)):
            rows = [self._boundary[side](x, u, s_b, th)]
            lo, hi = [c_.lower for c_ in conds], [c_.upper for c_ in conds]
            objective = ca.SX(0)
            if side == "final":
                path_end, _ = pointwise(x, u, sf, th)
                at_end = self._final_path_rows()
                rows.append(path_end[at_end.tolist()] if at_end.size else ca.SX(0, 1))
                lo, hi = lo + [path_lb[i] for i in at_end], hi + [path_ub[i] for i in at_end]
                objective = sense * terminal(x, u, sf, th)
            g_side = ca.vertcat(*rows)
            if g_side.numel() == 0 and not ca.depends_on(objective, ca.vertcat(x, u, Pv)):
                continue
            fn = ca.Function(f"{side}_rows", [ca.vertcat(x, u, Pv), Dv, ca.SX.sym("c", 0)], [g_side, objective])
            index = np.concatenate([z_index[:, col], u_index[:, ucol] if nu else [], p_index]).astype(int)
            blocks.append(Block(fn, index[:, None], np.zeros((0, 1))))
            lbg.append(np.asarray(lo, dtype=float))
            ubg.append(np.asarray(hi, dtype=float))
        return blocks, lbg, ubg

    def _post_function(self, ncol) -> ca.Function:
        """``(w, p) -> (start, end, violations per guard)``: what every Solution needs, in one call."""
        n_dec, nx, _, nu, ncu = self.shape
        w, D = ca.SX.sym("w", self.n_variables), ca.SX.sym("p", len(self.parameter_names))
        th = ca.vertcat(w[:n_dec], D)
        s0, sf = self.span_function(th)
        bad = ca.SX(0, 1)
        if self._guards is not None:
            Z = ca.reshape(w[n_dec:n_dec + nx * ncol], nx, ncol)
            U = ca.reshape(w[n_dec + nx * ncol:], nu, ncu)
            pts = s0 + (sf - s0) * ca.DM(self.points(0.0, 1.0)).T
            G = self._guards(Z, self.controls_at_columns(U), self._theta_to_p(th), pts)
            bad = ncol - ca.sum2(G > 0)                         # NaN counts as a violation
        post = ca.Function("solution_post", [w, D], [s0, sf, bad], ["w", "p"], ["start", "end", "bad"])
        return BufferedCall(post)

    def row_groups(self) -> np.ndarray:
        """What every constraint row is about, as an index into a table of scales.

        The table is ``[states (nx), controls (nu), decisions, path constraints on
        expressions, boundary conditions, 1]``: collocation and continuity rows belong
        to their state, a path row to its constraint, a boundary condition on a plain
        state, control or decision to that variable, any other condition to itself.
        """
        prob = self.problem
        n_dec, nx, _, nu, _ = self.shape
        d, N = prob.scheme.degree, prob.intervals
        npath = len(self._path_constraints())
        path = nx + nu + n_dec + np.arange(npath)
        per = np.concatenate([np.tile(np.arange(nx), d), np.arange(nx), np.tile(path, len(self._path_cols))])
        conds = prob.initial_conditions + prob.final_conditions

        def group(j, c):
            kind = self._plain(c.expr)
            if kind is None:
                return nx + nu + n_dec + npath + j
            return {"state": 0, "control": nx, "decision": nx + nu}[kind[0]] + kind[1]

        groups = np.concatenate([np.tile(per, N), [group(j, c) for j, c in enumerate(conds)],
                                 path[self._final_path_rows()]]).astype(int)
        assert groups.size == self.n_constraints, (groups.size, self.n_constraints)
        return groups

    def _row_scale_function(self) -> ca.Function:
        """``w -> s``: each constraint row's scale for Newton, ``max(1, max |v|)`` of the variable it is about.

        Rows about no single variable (path constraints, conditions on expressions) have scale 1.
        """
        n_dec, nx, ncol, nu, ncu = self.shape
        w = ca.SX.sym("w", self.n_variables)
        Z = ca.reshape(w[n_dec:n_dec + nx * ncol], nx, ncol)
        U = ca.reshape(w[n_dec + nx * ncol:], nu, ncu)
        mags = [ca.mmax(ca.fabs(Z[i, :])) for i in range(nx)] + [ca.mmax(ca.fabs(U[j, :])) for j in range(nu)]
        mags += [ca.fabs(w[k]) for k in range(n_dec)]
        others = len(self._path_constraints()) + len(self.problem.initial_conditions + self.problem.final_conditions)
        scales = ca.vertcat(*[ca.fmax(1.0, v) for v in mags], ca.SX.ones(others + 1))
        return ca.Function("row_scale", [w], [scales[self.row_groups().tolist()]], ["w"], ["s"])

    # -- scaling ---------------------------------------------------------------------------
    def name_scales(self, x0=None, parameters=None) -> dict:
        """The scale of every state, control and decision variable by name (:mod:`aerotraj.ocp.scaling`).

        Parameters
        ----------
        x0 : ndarray, optional
            A starting point whose magnitudes size the names; without it, names the
            statement does not size (no user scale, no numeric boundary condition) are
            ``None``.
        parameters : ndarray, optional
            The parameter vector of the solve: with ``x0``, states and controls that
            nothing sizes take the scale the dynamics give them
            (:func:`~aerotraj.ocp.scaling.propagated_scales`).
        """
        prob = self.problem
        m = prob.model
        n_dec, nx, ncol, nu, ncu = self.shape
        user = prob.scales
        unsized = []
        conds = {}
        for c in prob.initial_conditions + prob.final_conditions:
            kind = self._plain(c.expr)
            if kind is not None and c.offset.is_zero():
                conds.setdefault(kind, []).extend([c.lower, c.upper])
        if x0 is not None:
            decisions, Z, U = self.unpack(x0)
        lbx, ubx = self.lbx, self.ubx
        out = {}
        for kind, names, first, count in (("state", m.state_names, n_dec, ncol),
                                          ("control", m.control_names, n_dec + nx * ncol, ncu),
                                          ("decision", self.variable_names, 0, 1)):
            width = len(names)
            for i, name in enumerate(names):
                at = first + i + width * np.arange(count)
                values = conds.get((kind, i), [])
                if x0 is None:
                    mags = []
                    if user.get(name) is None and not any(math.isfinite(v) and v != 0 for v in values):
                        out[name] = None
                        continue
                else:
                    mags = np.abs({"state": lambda: Z[i], "control": lambda: U[i],
                                   "decision": lambda: decisions[i:i + 1]}[kind]()).tolist()
                bounds = [lbx[at].min(), ubx[at].max()]
                out[name] = name_scale(user.get(name), values, mags, bounds)
                if not sized(user.get(name), values, mags, bounds):
                    unsized.append(name)
        if x0 is not None and parameters is not None and unsized:
            # the states whose conditions the starting point misses by more than its own values:
            # the dynamics must carry them there, through the unsized names in their rates
            missed = set()
            for col, side in ((0, prob.initial_conditions), (-1, prob.final_conditions)):
                for c in side:
                    kind = self._plain(c.expr)
                    if kind is None or kind[0] != "state" or not c.offset.is_zero():
                        continue
                    i = kind[1]
                    if any(math.isfinite(v) and abs(v - Z[i, col]) > max(NEGLIGIBLE, np.max(np.abs(Z[i])))
                           for v in (c.lower, c.upper)):
                        missed.add(i)
            missed = sorted(missed)
            if missed:
                out.update(self._propagated(out, unsized, missed, decisions, Z, U, parameters))
        return out

    def _propagated(self, scales: dict, unsized: list, sources: list, decisions, Z, U, parameters) -> dict:
        """Scales of the unsized states and controls from the rates of the ``sources`` states (at ``x0``)."""
        m = self.problem.model
        if self.__dict__.get("_rate_jacobian") is None:
            self._rate_jacobian = ca.Function("rate_jacobian", [m.x, m.u, m.p],
                                              [ca.densify(ca.jacobian(m.rhs, ca.vertcat(m.x, m.u)))])
        theta = np.concatenate([decisions, parameters])
        s0, sf = self.span_values(decisions, parameters)
        p = self.model_p(theta)
        cols = sorted({0, Z.shape[1] // 2, Z.shape[1] - 1})
        ucols = self.controls_at_columns(U)[:, cols] if m.nu else np.zeros((0, len(cols)))
        J = np.max([np.abs(np.asarray(self._rate_jacobian(Z[:, c], ucols[:, j], p))) for j, c in enumerate(cols)],
                   axis=0)
        names = (*m.state_names, *m.control_names)
        return propagated_scales([scales[n] for n in m.state_names], names, J, abs(sf - s0), unsized, sources)

    @property
    def scales(self) -> dict:
        """The scales the statement alone gives the names (states, controls, decisions).

        Names only a starting point can size are ``None``; a solve sizes them from its
        own starting point (:attr:`Solution.scales`). Empty without scaling.
        """
        return self.name_scales() if self.scaling else {}

    def row_scales(self, names: Mapping) -> np.ndarray:
        """The scale of every constraint row from the scales of the names (see :meth:`row_groups`).

        Parameters
        ----------
        names : mapping
            Scale of every state, control and decision by name (:meth:`name_scales`).
        """
        prob = self.problem
        m = prob.model
        table = [names[n] for n in (*m.state_names, *m.control_names, *self.variable_names)]
        for b in self._path_constraints():
            table.append(name_scale(b.scale, [b.lower, b.upper], [], []))
        for c in prob.initial_conditions + prob.final_conditions:
            table.append(name_scale(None, [c.lower, c.upper], [], []))
        table.append(1.0)
        return np.asarray(table)[self.row_groups()]

    def variable_scales(self, names: Mapping) -> np.ndarray:
        """The scale of every NLP variable from the scales of the names.

        Parameters
        ----------
        names : mapping
            Scale of every state, control and decision by name (:meth:`name_scales`).
        """
        m = self.problem.model
        _, _, ncol, _, ncu = self.shape
        return self.pack([names[n] for n in self.variable_names],
                         np.repeat(np.array([[names[n]] for n in m.state_names]).reshape(-1, 1), ncol, axis=1),
                         np.repeat(np.array([[names[n]] for n in m.control_names]).reshape(-1, 1), ncu, axis=1))

    def scales_for(self, x0, parameters=None) -> tuple[dict, Scales]:
        """The scales of a solve from the statement and its own starting point ``x0``.

        Returns the scale of every name and the :class:`~aerotraj.ocp.scaling.Scales` of
        every variable and row: a function of the statement and ``x0`` only.

        Parameters
        ----------
        x0 : ndarray
            The starting point of the solve.
        parameters : ndarray, optional
            Its parameter vector (sizes what only the dynamics size, :meth:`name_scales`).
        """
        names = self.name_scales(x0, parameters)
        return names, Scales(self.variable_scales(names), self.row_scales(names), self.problem.objective_scale)

    def interval_flow(self, rtol: float, atol: float):
        """The CVODES flow over one mesh interval that :meth:`Solution.verify` uses.

        See :func:`aerotraj.ocp._resimulation.interval_flow` (built once per model,
        control parametrisation and tolerances).

        Parameters
        ----------
        rtol, atol : float
            CVODES tolerances.
        """
        return interval_flow(self.problem.model, self.problem.control, rtol=rtol, atol=atol)

    def variable_name(self, i: int) -> str:
        """What NLP variable ``i`` is (``"theta0"``, ``"z_f at point 12 of 37"``, ``"control a in interval 3"``).

        A control of degree ``k ≥ 1`` is named by its control point: ``"control a at
        control point 4 of 21"``.

        Parameters
        ----------
        i : int
            Index into the NLP vector.
        """
        n_dec, nx, ncol, nu, ncu = self.shape
        m = self.problem.model
        if i < n_dec:
            return self.variable_names[i]
        if i < n_dec + nx * ncol:
            col, state = divmod(i - n_dec, nx)
            return f"{m.state_names[state]} at point {col} of {ncol}"
        k, j = divmod(i - n_dec - nx * ncol, nu)
        if self.problem.control.degree == 0:
            return f"control {m.control_names[j]} in interval {k}"
        return f"control {m.control_names[j]} at control point {k} of {ncu}"

    def _plain(self, expr):
        """``("state"|"control"|"decision", index)`` if ``expr`` is one of those symbols."""
        if not expr.is_symbolic():
            return None
        kinds = self.__dict__.get("_symbol_kinds")
        if kinds is None:                                # built once: is_equal per symbol is slow
            m = self.problem.model
            kinds = {}
            for kind, syms in (("decision", [d.symbol for d in self.problem.variables.values()]),
                               ("control", [m.u[j] for j in range(m.nu)]), ("state", [m.x[i] for i in range(m.nx)])):
                kinds.update({sym.element_hash(): (kind, i) for i, sym in enumerate(syms)})
            self._symbol_kinds = kinds
        return kinds.get(expr.element_hash())

    def _is_variable_bound(self, b) -> bool:
        return b.offset.is_zero() and self._plain(b.expr) is not None

    def _path_constraints(self):
        return [b for b in self.problem.path_bounds if not self._is_variable_bound(b)]

    def _final_path_rows(self) -> np.ndarray:
        """The path constraints with a row at the final point: none where the last interval's rows stand for
        it (Radau with continuous controls), else those that hold there too (an event's side stops before it)."""
        if not self._final_path:
            return np.zeros(0, dtype=int)
        return np.array([i for i, b in enumerate(self._path_constraints()) if b.final], dtype=int)

    def _variable_bounds(self, ncol):
        prob = self.problem
        m = prob.model
        lp = np.array([dec.lower for dec in prob.variables.values()])
        up = np.array([dec.upper for dec in prob.variables.values()])
        lz, uz = np.full((m.nx, ncol), -np.inf), np.full((m.nx, ncol), np.inf)
        ncu = prob.control.count(prob.intervals)
        lu, uu = np.full((m.nu, ncu), -np.inf), np.full((m.nu, ncu), np.inf)
        for b in prob.path_bounds:
            if not self._is_variable_bound(b):
                continue
            kind, i = self._plain(b.expr)
            lo_arr, up_arr = {"state": (lz, uz), "control": (lu, uu), "decision": (lp, up)}[kind]
            # an event's side: not at the final point (nor at the last interval's τ = 1, Radau's copy of it)
            at = i if b.final or kind == "decision" else \
                (i, self.points(0.0, 1.0) < 1.0) if kind == "state" else (i, slice(0, -1))
            lo_arr[at] = np.maximum(lo_arr[at], b.lower)
            up_arr[at] = np.minimum(up_arr[at], b.upper)
        return (np.concatenate([lp, lz.T.ravel(), lu.T.ravel()]),
                np.concatenate([up, uz.T.ravel(), uu.T.ravel()]))

    # -- numeric helpers ------------------------------------------------------------------
    def parameter_vector(self, parameters: Mapping | None) -> np.ndarray:
        """Problem parameters by name (defaults for the rest) as the NLP parameter vector.

        Parameters
        ----------
        parameters : mapping, optional
            Values by name.
        """
        return parameter_values(parameters, {n: self.problem.parameters[n] for n in self.parameter_names},
                                self.variable_names)

    def span_values(self, decisions: np.ndarray, data: np.ndarray) -> tuple[float, float]:
        """Numeric ``(start, end)`` of the span for decision and data values.

        Parameters
        ----------
        decisions : ndarray
            Decision values, in ``variable_names`` order.
        data : ndarray
            Problem-parameter values, in ``parameter_names`` order.
        """
        s0, sf = self.span_function(np.concatenate([decisions, data]))
        return float(s0), float(sf)

    def unpack(self, w: np.ndarray):
        """Split an NLP vector into decisions, states ``(nx, ncol)`` and controls ``(nu, ncu)``.

        ``ncu`` is the number of control points (``N`` for piecewise-constant controls).

        Parameters
        ----------
        w : ndarray
            The NLP variable vector.
        """
        n_dec, nx, ncol, nu, ncu = self.shape
        w = np.asarray(w, dtype=float).reshape(-1)
        Z = w[n_dec:n_dec + nx * ncol].reshape(ncol, nx).T
        U = w[n_dec + nx * ncol:].reshape(ncu, nu).T
        return w[:n_dec], Z, U

    def pack(self, decisions, Z, U) -> np.ndarray:
        """Inverse of :meth:`unpack`.

        Parameters
        ----------
        decisions : array_like
            Decision values, in ``variable_names`` order.
        Z : array_like, shape (nx, ncol)
            States at every state column.
        U : array_like, shape (nu, ncu)
            Controls at every control point.
        """
        return np.concatenate([np.asarray(decisions, dtype=float).reshape(-1), np.asarray(Z).T.ravel(),
                               np.asarray(U).T.ravel()])

    def points(self, start: float, end: float) -> np.ndarray:
        """Values of the independent variable at every state column, shape ``(ncol,)``.

        Parameters
        ----------
        start, end : float
            The span of the independent variable.
        """
        frac, tau = self.problem.mesh, self.problem.scheme.tau
        local = (frac[:-1, None] + np.diff(frac)[:, None] * tau[None, :]).ravel()
        return start + (end - start) * np.append(local, 1.0)

    def control_points(self, start: float, end: float) -> np.ndarray:
        """Values of the independent variable at every control point, shape ``(ncu,)``.

        Piecewise-constant controls: the interval midpoints. Polynomials: the
        Gauss–Lobatto points of each interval (twice at an interior mesh point unless
        the controls are continuous).

        Parameters
        ----------
        start, end : float
            The span.
        """
        prob = self.problem
        if prob.control.degree == 0:
            mesh = start + (end - start) * prob.mesh
            return 0.5 * (mesh[:-1] + mesh[1:])
        return start + (end - start) * prob.control.fractions(prob.mesh)

    def model_p(self, theta) -> np.ndarray:
        """Model parameter vector from decisions and data ``theta``.

        Parameters
        ----------
        theta : array_like
            Decision values followed by the problem-parameter values (``variable_names`` then
            ``parameter_names``).
        """
        return np.asarray(self._theta_to_p(theta)).reshape(-1)

    def outputs_at(self, X, U_cols, theta, pts) -> np.ndarray:
        """Model outputs at state columns ``X`` (controls ``U_cols``, points ``pts``), shape ``(ny, n)``.

        Parameters
        ----------
        X : array_like, shape (nx, n)
            States at `n` columns.
        U_cols : array_like, shape (nu, n)
            Controls at the same columns.
        theta : array_like
            Decision values followed by the problem-parameter values (``variable_names`` then
            ``parameter_names``).
        pts : array_like, shape (n,)
            Independent variable at the columns.
        """
        h = self.problem.model.h
        pts = np.reshape(pts, (1, -1))
        return np.asarray(h(X, U_cols, self.model_p(theta), pts)).reshape(h.size1_out(0), pts.shape[1])

    def column_outputs(self, w, data) -> np.ndarray:
        """Model outputs at every state column of the NLP vector ``w``, shape ``(ny, ncol)``.

        One call of a function built once (the span and the model parameters from the
        decisions and ``data``, the outputs mapped over the columns).

        Parameters
        ----------
        w : array_like
            The NLP variable vector.
        data : array_like
            Problem-parameter values, in ``parameter_names`` order.
        """
        if self._column_outputs is None:
            prob = self.problem
            m = prob.model
            n_dec, nx, ncol, nu, ncu = self.shape
            ws, D = ca.SX.sym("w", self.n_variables), ca.SX.sym("p", len(self.parameter_names))
            th = ca.vertcat(ws[:n_dec], D)
            s0, sf = self.span_function(th)
            Z = ca.reshape(ws[n_dec:n_dec + nx * ncol], nx, ncol)
            U = self.controls_at_columns(ca.reshape(ws[n_dec + nx * ncol:], nu, ncu))
            pts = s0 + (sf - s0) * ca.DM(self.points(0.0, 1.0)).T
            Y = m.h.map(ncol)(Z, U, self._theta_to_p(th), pts)
            outputs = ca.Function("column_outputs", [ws, D], [ca.densify(Y)], ["w", "p"], ["y"])
            self._column_outputs = BufferedCall(outputs)
        return self._column_outputs(w, data)[0]

    def violated_guard(self, Z, U, theta, end) -> str | None:
        """Message of the first model guard violated at a state column, or None (``U`` at the control points).

        Parameters
        ----------
        Z : ndarray, shape (nx, ncol)
            States at every state column.
        U : ndarray, shape (nu, ncu)
            Controls at the control points.
        theta : array_like
            Decision values followed by the problem-parameter values (``variable_names`` then
            ``parameter_names``).
        end : float
            End of the span.
        """
        if self._guards is None:
            return None
        prob = self.problem
        s0, _ = self.span_values(theta[:len(self.variable_names)], theta[len(self.variable_names):])
        vals = np.asarray(self._guards(Z, self.controls_at_columns(U), self.model_p(theta), self.points(s0, end)))
        for g, row in zip(prob.model.guards, vals):
            bad = np.flatnonzero(~(row > 0))
            if bad.size:
                return f"{g.message} (at {prob.model.independent.name} = {self.points(s0, end)[bad[0]]:.6g})"
        return None

    def fixed_initial_state(self, theta) -> np.ndarray | None:
        """The initial state fixed by equality initial conditions, or None if one is free.

        Parameters
        ----------
        theta : array_like
            Decision values followed by the problem-parameter values (``variable_names`` then
            ``parameter_names``).
        """
        x0 = np.full(self.problem.model.nx, np.nan)
        x0[self.fixed_states] = np.asarray(self.fixed_values(theta)).reshape(-1)
        return None if np.any(np.isnan(x0)) else x0

    def boundary_residuals(self, side: str, x, u, s, theta) -> np.ndarray:
        """Values ``expr - offset`` of the initial or final conditions at a point.

        Parameters
        ----------
        side : {"initial", "final"}
            Which conditions.
        x : array_like
            State vector at that point.
        u : array_like
            Control vector at that point.
        s : float
            Independent variable at that point.
        theta : array_like
            Decision values followed by the problem-parameter values (``variable_names`` then
            ``parameter_names``).
        """
        if side not in self._boundary:
            return np.zeros(0)
        return np.asarray(self._boundary[side](x, u, s, theta)).reshape(-1)

    def condition_rows(self) -> np.ndarray:
        """Constraint rows of the initial then the final conditions, in statement order."""
        prob = self.problem
        n_cond = len(prob.initial_conditions) + len(prob.final_conditions)
        first = prob.intervals * (prob.model.nx * (prob.scheme.degree + 1)
                                  + len(self._path_constraints()) * len(self._path_cols))
        return first + np.arange(n_cond)

    def unmet_conditions(self, g, theta, row_scales=None) -> list[str]:
        """The initial and final conditions that rows ``g`` violate (see :mod:`aerotraj.ocp.verdict`).

        Parameters
        ----------
        g : array_like
            The constraint rows at the solution (natural units).
        theta : array_like
            Decision values followed by the problem-parameter values.
        row_scales : array_like, optional
            The scale of every constraint row the solve used (ones if None).
        """
        prob = self.problem
        rows = self.condition_rows()
        scales = np.ones(rows.size) if row_scales is None else np.asarray(row_scales)[rows]
        offsets = np.concatenate([np.asarray(self._offsets[side](theta)).reshape(-1) for side in ("initial", "final")])
        return unmet_conditions(prob.initial_conditions + prob.final_conditions, np.asarray(g).reshape(-1)[rows],
                                offsets, scales)

    def largest_violation(self, g, row_scales=None) -> float:
        """The largest violation of the constraint rows ``g``, each relative to its row's scale.

        Parameters
        ----------
        g : array_like
            The constraint rows at a point (natural units).
        row_scales : array_like, optional
            The scale of every row (ones if None).
        """
        return largest_violation(g, self.lbg, self.ubg, row_scales)

    # -- solve ----------------------------------------------------------------------------
def start_point(start, guess, owner):
    """What a ``start=`` argument means: ``(guess, multipliers)`` of a solve.

    A :class:`~aerotraj.ocp.solution.Solution` of the same solver (``owner``) is a warm
    start: its primal point and multipliers. Anything else given as ``start`` (a
    Solution of another mesh, a Trajectory, a guess mapping) is a guess, as ``guess=``.

    Parameters
    ----------
    start : Solution, Trajectory, mapping or None
        The ``start=`` argument.
    guess : object or None
        The ``guess=`` argument (at most one of the two).
    owner : object
        The solver being called.
    """
    if start is None:
        return guess, None
    if guess is not None:
        raise ProblemError("give either guess= (a starting trajectory) or start= (a previous solution, or a "
                           "guess), not both")
    nlp = getattr(start, "nlp", None)
    if getattr(start, "solver", None) is owner and isinstance(nlp, dict):
        return None, (np.asarray(nlp["x"], dtype=float), (np.asarray(nlp["lam_x"]), np.asarray(nlp["lam_g"])))
    return start, None


class CollocationSolver(PhaseTranscription):
    """A one-phase problem's NLP, built once, and its solvers (Ipopt; Newton for a square system).

    The transcription (:class:`PhaseTranscription`) assembled into one NLP
    (:func:`~aerotraj.ocp.blocks.assemble_nlp`) and solved by
    :class:`~aerotraj.ocp.nlp.NLPCore` — the same core a multi-phase problem uses.
    A solver holds no answer: every :meth:`solve` depends only on its arguments; pass
    ``start=`` a previous solution to warm-start from it.

    Parameters
    ----------
    problem : OptimalControlProblem
        The validated statement.
    tol : float
        Ipopt's convergence tolerance (scaled NLP error). The default, Ipopt's own
        1e-8, ends the bow-elevation solve one Newton step earlier than 1e-10 with the
        same elevation to 1e-9°: the discretisation, not the solver, sets the error.
    ipopt : mapping, optional
        Further Ipopt options (without the ``ipopt.`` prefix), overriding
        :data:`~aerotraj.ocp.nlp.IPOPT_DEFAULTS`.
    solver : {"ipopt", "newton", "auto"}
        Default of :meth:`solve`'s ``solver``.
    newton_tol : float
        Newton's tolerance on the largest scaled residual (rows scaled by the magnitude
        of their state, at least 1; see :mod:`aerotraj.ocp.newton`).
    linear_solver : str
        CasADi sparse linear solver of the Newton steps (``"qr"``; ``"csparse"``).
    scaling : bool or {"auto", "none"}
        Automatic scaling (:class:`PhaseTranscription`).

    Attributes
    ----------
    core : NLPCore
        The assembled NLP and its Ipopt instances.
    options : dict
        Ipopt's options (``ipopt.`` prefixed).
    default_solver : str
        The ``solver`` option.
    square : bool
        The NLP is a square system of equations (as many equality constraints as
        variables, no inequality, no objective, no fixed variable): Newton applies.
    square_reason : str
        Why it is not square ("" if it is).
    """

    def __init__(self, problem, *, tol: float = 1e-8, ipopt: Mapping | None = None,
                 solver: str = "ipopt", newton_tol: float = 1e-12, linear_solver: str = "qr",
                 scaling=True):
        self.default_solver = self._check_solver(solver)
        super().__init__(problem, scaling=scaling)
        nlp, derivatives = assemble_nlp(self.blocks, self.n_variables, len(self.parameter_names))
        self.core = NLPCore(nlp, derivatives, name="ocp", tol=tol, ipopt=ipopt, scaling=self.scaling)
        self.options = self.core.options
        reason = square_reason(self.n_variables, self.lbg, self.ubg, self.lbx, self.ubx,
                               not ca.depends_on(nlp["f"], nlp["x"]))
        self.square, self.square_reason = reason is None, reason or ""
        self._newton_options = {"tol": float(newton_tol), "linear_solver": linear_solver}
        self._square_newton = None

    @staticmethod
    def _check_solver(solver):
        if solver not in SOLVERS:
            raise ProblemError(f"solver must be one of {', '.join(map(repr, SOLVERS))}, got {solver!r}")
        return solver

    def _newton(self) -> SquareNewton:
        """The Newton solver of the square NLP, created on first use (it holds no answer)."""
        if self._square_newton is None:
            self._square_newton = SquareNewton(self.core.nlp, self.core.derivatives["jac_g"], self.lbg,
                                               self._row_scale_function(), **self._newton_options)
        return self._square_newton

    def solve(self, parameters: Mapping | None = None, *, guess=None, start=None, bounds: Mapping | None = None,
              solver: str | None = None) -> Solution:
        """Solve the NLP for the given parameter values.

        Parameters
        ----------
        parameters : mapping, optional
            Values of problem parameters (:meth:`OptimalControlProblem.parameter`) and
            model parameters by name; the others keep their defaults.
        guess : Trajectory, Solution, mapping or None
            Initial guess (see :func:`aerotraj.ocp.guess.initial_guess`). ``None``: a
            simulation of the decision variables' guesses (never an earlier answer).
        start : Solution, Trajectory or mapping, optional
            The one way to warm-start: a previous :class:`Solution` of this solver
            starts Ipopt from its primal-dual point (warm options,
            :data:`~aerotraj.ocp.nlp.IPOPT_WARM`); a solution of another solver, a
            trajectory or a mapping is a guess, as ``guess=`` (give one of the two).
        bounds : mapping of decision name to (lower, upper), optional
            New bounds of decision variables for this solve.
        solver : {"ipopt", "newton", "auto"}, optional
            ``"ipopt"``: Ipopt. ``"newton"``: Newton's method on the equations of a square
            problem (:mod:`aerotraj.ocp.newton`), from the same starting point; Ipopt if
            the problem is not square, or if Newton fails or its root lies outside the
            bounds. ``"auto"``: Newton for a warm start (``start=`` a solution of this
            solver) of a square problem, Ipopt otherwise. Default: the solver's
            ``solver`` option. ``Solution.method`` says which solver produced the answer.

        Returns
        -------
        Solution
            Check ``success``; on failure ``message`` gives Ipopt's status and the
            solution holds the last iterate. The answer depends on the arguments only.
        """
        method = self.default_solver if solver is None else self._check_solver(solver)
        p = self.parameter_vector(parameters)
        lbx, ubx = self.lbx, self.ubx
        if bounds:
            lbx, ubx = lbx.copy(), ubx.copy()
            for name, (lo, hi) in dict(bounds).items():
                if name not in self.variable_names:
                    raise ProblemError(f"bounds given for {name!r}, which is not a decision variable; "
                                       f"decisions: {', '.join(self.variable_names) or '(none)'}")
                if not float(lo) < float(hi):
                    raise ProblemError(f"bounds of {name!r}: lower {lo} must be below upper {hi}")
                i = self.variable_names.index(name)
                lbx[i], ubx[i] = float(lo), float(hi)
        guess, warm = start_point(start, guess, self)
        x0 = warm[0] if warm is not None else initial_guess(self, guess, p)
        note, newton_stats = "", None
        if method == "newton" or (method == "auto" and warm is not None):
            if self.square:
                w, info, failure = self._newton().solve(x0, p, lbx, ubx, self.variable_name)
                if failure is None:
                    nlp = {"x": w, "f": info.pop("f"), "g": info.pop("g"), "lam_x": np.zeros(self.n_variables),
                           "lam_g": np.zeros(self.n_constraints)}
                    return Solution(self, nlp, info, p, info["t_wall_total"])
                note = f"Newton failed: {failure}; solved by Ipopt from the same start"
                newton_stats = {k: v for k, v in info.items() if k not in ("f", "g")}
            elif method == "newton":
                note = f"Newton does not apply: {self.square_reason}; solved by Ipopt"
        names, scales = self.scales_for(x0, p) if self.scaling else ({}, None)
        result = self.core.solve(x0=x0, p=p, lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg, scales=scales,
                                 multipliers=None if warm is None else warm[1])
        stats = dict(result.stats)
        if newton_stats is not None:
            stats["newton"] = newton_stats
        return Solution(self, result.nlp, stats, p, result.elapsed, note=note, row_scales=result.row_scales,
                        options=self.options, scales=names)
