"""The one NLP of a :class:`~aerotraj.ocp.multiphase.MultiPhaseProblem`, its solver and its solution.

:class:`MultiPhaseSolver` transcribes every phase with its own collocation blocks
(:class:`~aerotraj.ocp.transcription.PhaseTranscription`), places them on
one NLP vector ``[shared and phase decisions; states and controls of phase 1; …]`` with
the phases' parameters mapped onto one parameter vector, adds one block per link (see
:mod:`aerotraj.ocp.multiphase` for what a link joins), assembles them with
:func:`~aerotraj.ocp.blocks.assemble_nlp` and solves with the same
:class:`~aerotraj.ocp.nlp.NLPCore` as a one-phase problem, automatically scaled
(:mod:`aerotraj.ocp.scaling`). :class:`MultiPhaseSolution` holds one
:class:`~aerotraj.ocp.solution.Solution` per phase and the whole flight's trajectory.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Mapping

import casadi as ca
import numpy as np

from ..model import _unknown
from ..trajectory import Trajectory
from ._buffers import BufferedCall
from .airmass import ground_velocity_jump
from .blocks import Block, assemble_nlp, block_terms
from .errors import ProblemError
from .guess import initial_guess
from .scaling import Scales, name_scale, scaling_mode
from .solution import Solution
from .verdict import CONVERGED
from .nlp import NLPCore
from .transcription import PhaseTranscription, parameter_values, start_point

__all__ = ["MultiPhaseSolver", "MultiPhaseSolution", "GUESS_STEPS"]

#: CVODES step limit of a guess simulation: a guessed phase that blows up (a rocket falling
#: into exponentially dense air) gives up quickly and the guess holds its start instead.
GUESS_STEPS = 5000


def _point(solver: PhaseTranscription, side: str, x: ca.SX, u: ca.SX, theta: ca.SX) -> dict:
    """The states, controls and independent variable of a phase at its ``"initial"`` or ``"final"`` point."""
    m = solver.problem.model
    s0, sf = solver.span_function(theta)
    point = {n: x[i] for i, n in enumerate(m.state_names)}
    point.update({n: u[j] for j, n in enumerate(m.control_names)})
    point[m.independent.name] = s0 if side == "initial" else sf
    return point


def _jump_value(link, name: str, end: dict) -> ca.SX:
    """The jump of ``name`` across ``link`` as an SX: a number, an SX, or a callable of the end point."""
    jump = link.jump.get(name, 0.0)
    if callable(jump):
        try:
            jump = jump(dict(end))
        except (KeyError, TypeError) as err:
            raise ProblemError(f"the jump of {name!r} across link {link.before!r} → {link.after!r} failed: {err!r}; "
                               f"the end point has {', '.join(end)}") from None
    if isinstance(jump, ca.SX):
        if jump.numel() != 1:
            raise ProblemError(f"the jump of {name!r} across link {link.before!r} → {link.after!r} must be a scalar, "
                               f"got shape {jump.shape}")
        return jump
    try:
        value = float(jump)
    except (TypeError, ValueError):
        raise ProblemError(f"the jump of {name!r} across link {link.before!r} → {link.after!r} must be a number, an "
                           f"SX or a callable jump(end) -> SX, got {jump!r}") from None
    if not np.isfinite(value):
        raise ProblemError(f"the jump of {name!r} across link {link.before!r} → {link.after!r} is {value}: give a "
                           f"finite number")
    return ca.SX(value)


class MultiPhaseSolver:
    """The one NLP of a :class:`~aerotraj.ocp.multiphase.MultiPhaseProblem` and its Ipopt solver.

    Parameters
    ----------
    problem : aerotraj.ocp.multiphase.MultiPhaseProblem
        The validated statement.
    tol : float
        Ipopt's tolerance.
    ipopt : mapping, optional
        Further Ipopt options.
    scaling : bool or {"auto", "none"}
        Automatic scaling (:mod:`aerotraj.ocp.scaling`), as for a single phase.

    Attributes
    ----------
    phases : dict of str to PhaseTranscription
        The transcription of every phase.
    variable_names : tuple of str
        The decisions: shared ones by name, a phase's own as ``"phase.name"``.
    parameter_names : tuple of str
        The parameters (shared, and the phases' by name).
    n_variables, n_constraints : int
        Size of the NLP.
    core : NLPCore
        The one NLP and its Ipopt instances (:mod:`aerotraj.ocp.nlp`).
    """

    def __init__(self, problem, *, tol: float = 1e-8, ipopt: Mapping | None = None,
                 scaling=True):
        self.problem = problem
        self.scaling = scaling_mode(scaling)
        self.phases = {n: PhaseTranscription(p, scaling=scaling) for n, p in problem.phases.items()}
        self._layout()
        self.sense = self._common_sense()
        blocks = [self._phase_block(n, b) for n, ps in self.phases.items() for b in ps.blocks]
        link_blocks, self._link_rows = self._link_blocks()
        blocks += link_blocks
        nlp, derivatives = assemble_nlp(blocks, self.n_variables, len(self.parameter_names))
        self.lbg = np.concatenate([ps.lbg for ps in self.phases.values()] + [r[0] for r in self._link_rows])
        self.ubg = np.concatenate([ps.ubg for ps in self.phases.values()] + [r[1] for r in self._link_rows])
        self.n_constraints = self.lbg.size
        self.phase_objectives = self._phase_objectives(blocks)
        self.core = NLPCore(nlp, derivatives, name="multiphase", tol=tol, ipopt=ipopt, scaling=self.scaling)
        self.options = self.core.options

    # -- layout ------------------------------------------------------------------------
    def _layout(self) -> None:
        """Global decision and parameter vectors and where every phase's variables and rows go."""
        shared = list(self.problem.variables)
        names = list(shared)
        for pname, ps in self.phases.items():
            names += [f"{pname}.{n}" for n in ps.variable_names if n not in shared]
        self.variable_names = tuple(names)
        params = list(self.problem.parameters)
        for ps in self.phases.values():
            params += [n for n in ps.parameter_names if n not in params]
        self.parameter_names = tuple(params)
        self._declared = {n: self._declaration(n) for n in params}
        offset, row = len(names), 0
        self.variable_map, self.parameter_map, self.row_map = {}, {}, {}
        for pname, ps in self.phases.items():
            dec = [names.index(n if n in shared else f"{pname}.{n}") for n in ps.variable_names]
            n_own = ps.n_variables - len(dec)
            self.variable_map[pname] = np.concatenate([dec, offset + np.arange(n_own)]).astype(int)
            self.parameter_map[pname] = np.array([params.index(n) for n in ps.parameter_names], dtype=int)
            self.row_map[pname] = np.arange(row, row + ps.n_constraints)
            offset += n_own
            row += ps.n_constraints
        self.n_variables = offset
        self.lbx, self.ubx = np.full(offset, -np.inf), np.full(offset, np.inf)
        for pname, ps in self.phases.items():
            self.lbx[self.variable_map[pname]] = ps.lbx
            self.ubx[self.variable_map[pname]] = ps.ubx

    def _declaration(self, name: str) -> tuple:
        """``(Var, symbol, default)`` of a parameter: the first phase's with a finite default."""
        entries = [ps.problem.parameters[name] for ps in self.phases.values() if name in ps.parameter_names]
        return next((e for e in entries if math.isfinite(e[2])), entries[0])

    def _common_sense(self) -> float:
        senses = {p.sense for p in self.problem.phases.values()
                  if not (p.terminal_cost.is_zero() and p.integral_cost.is_zero())}
        if len(senses) > 1:
            raise ProblemError("some phases minimise and others maximise: state every phase's objective in one "
                               "sense (maximize(J) is minimize(-J)); the NLP minimises their sum")
        return senses.pop() if senses else 1.0

    def _phase_block(self, pname: str, b: Block) -> Block:
        """A phase's block on the global variable and parameter vectors."""
        v, P, c = ca.SX.sym("v", b.index.shape[0]), ca.SX.sym("P", len(self.parameter_names)), \
            ca.SX.sym("c", b.consts.shape[0])
        g, f = b.fn(v, P[self.parameter_map[pname].tolist()], c)
        fn = ca.Function(f"{pname}_{b.fn.name()}", [v, P, c], [g, f])
        return Block(fn, self.variable_map[pname][b.index], b.consts, b.linear)

    def _theta(self, pname: str, P: ca.SX) -> ca.SX:
        """A phase's ``[decisions; parameters]`` from the global decision symbols and parameters ``P``."""
        ps = self.phases[pname]
        decs = [ps.problem.variables[n].symbol for n in ps.variable_names]
        return ca.vertcat(*decs, P[self.parameter_map[pname].tolist()])

    def _decision_symbols(self) -> ca.SX:
        syms = [self.problem.variables[n].symbol for n in self.problem.variables]
        for ps in self.phases.values():
            syms += [ps.problem.variables[n].symbol for n in ps.variable_names if n not in self.problem.variables]
        return ca.vertcat(*syms) if syms else ca.SX(0, 1)

    def _end_indices(self, pname: str, side: str) -> np.ndarray:
        """Global indices of a phase's states and controls at its ``"initial"`` or ``"final"`` point."""
        ps = self.phases[pname]
        n_dec, nx, ncol, nu, ncu = ps.shape
        col, ucol = (0, 0) if side == "initial" else (ncol - 1, ncu - 1)
        local = np.concatenate([n_dec + col * nx + np.arange(nx), n_dec + nx * ncol + ucol * nu + np.arange(nu)])
        return self.variable_map[pname][local.astype(int)]

    def _link_blocks(self):
        """One block per link (rows only), its bounds and the scale group of every row."""
        blocks, rows = [], []
        dec = self._decision_symbols()
        P = ca.SX.sym("P", len(self.parameter_names))
        n_dec = dec.numel()
        for link in self.problem.links:
            a, b = self.phases[link.before], self.phases[link.after]
            xa, ua = ca.SX.sym("xa", a.problem.model.nx), ca.SX.sym("ua", a.problem.model.nu)
            xb, ub = ca.SX.sym("xb", b.problem.model.nx), ca.SX.sym("ub", b.problem.model.nu)
            end = _point(a, link.at[0], xa, ua, self._theta(link.before, P))
            start = _point(b, link.at[1], xb, ub, self._theta(link.after, P))
            what = f"from {link.before!r} to {link.after!r}" + \
                ("" if link.at == ("final", "initial") else f" ({link.at[0]} to {link.at[1]})")
            if link.expr is None:
                names = self._linked_names(link, end, start, what)
                link = self._with_air_jump(link, names)
                exprs, kept = [], []
                for n in names:
                    jump = _jump_value(link, n, end)
                    e = start[n] - end[n] - jump
                    if not ca.simplify(e).is_zero():
                        exprs.append(e)
                        kept.append(n)
                lo = hi = np.zeros(len(exprs))
                scale = [None] * len(kept)                  # the linked state's scale, known at the first solve
                link_names = kept
            else:
                try:
                    e = link.expr(dict(end), dict(start))
                except (KeyError, TypeError) as err:
                    raise ProblemError(f"the expression of the link {what} failed: {err!r}; the points have "
                                       f"{', '.join(end)} ({link.before}) and {', '.join(start)} ({link.after})") \
                        from None
                e = e if isinstance(e, ca.SX) else ca.SX(e)
                exprs = [] if ca.simplify(e).is_zero() else [e]        # identically zero: constrains nothing
                lo, hi = np.array([link.lower]), np.array([link.upper])
                scale = [name_scale(None, [link.lower, link.upper], [], [])]
                link_names = ["expression"]
            if not exprs:
                continue
            g = ca.vertcat(*exprs)
            subs_from, subs_to = self._parameter_substitution(P)
            g = ca.substitute(g, subs_from, subs_to)
            v = ca.vertcat(xa, ua, xb, ub, dec)
            known = {s.element_hash() for s in ca.symvar(ca.vertcat(v, P))}
            stray = [str(s) for s in ca.symvar(g) if s.element_hash() not in known]
            if stray:
                raise ProblemError(f"link {link.before!r} → {link.after!r} uses {stray[0]!r}, which is neither a "
                                   f"point of the two phases nor a shared variable or parameter: write a jump of "
                                   f"the end point as a callable, jump={{name: lambda end: ...}} (end holds "
                                   f"{', '.join(end)}), and share variables with MultiPhaseProblem.variable()")
            fn = ca.Function(f"link_{link.before}_{link.after}", [v, P, ca.SX.sym("c", 0)], [g, ca.SX(0)])
            index = np.concatenate([self._end_indices(link.before, link.at[0]),
                                    self._end_indices(link.after, link.at[1]), np.arange(n_dec)]).astype(int)
            blocks.append(Block(fn, index[:, None], np.zeros((0, 1))))
            rows.append((lo, hi, scale, link, link_names))
        return blocks, rows

    def _with_air_jump(self, link, names):
        """``link`` with the jump of the air-relative velocity where the phases' winds differ (airmass)."""
        models = (self.phases[link.before].problem.model, self.phases[link.after].problem.model)
        auto = ground_velocity_jump(*models, names, link.jump)
        return replace(link, jump={**link.jump, **auto}) if auto else link

    def _linked_names(self, link, point_a: dict, point_b: dict, what: str) -> list:
        """The names a continuity link joins: ``link.names``, or every state and independent variable both have."""
        if link.names is not None:
            missing = [n for n in link.names if n not in point_a or n not in point_b]
            if missing:
                common = [n for n in point_b if n in point_a]
                raise ProblemError(f"link {what}: names= has {missing[0]!r}, which is not a state, control or "
                                   f"independent variable of both phases; they share: {', '.join(common)}")
            names = list(link.names)
        else:
            models = (self.phases[link.before].problem.model, self.phases[link.after].problem.model)
            a_names, b_names = ((*m.state_names, m.independent.name) for m in models)
            names = [n for n in b_names if n in a_names]
        unknown = [n for n in link.jump if n not in names]
        if unknown:
            raise ProblemError(_unknown(f"name linked {what}", unknown[0], names))
        return names

    def _parameter_substitution(self, P: ca.SX):
        """Every phase's parameter symbols and their entries of the global parameter vector ``P``."""
        seen, src, dst = set(), [], []
        for pname, ps in self.phases.items():
            for name, j in zip(ps.parameter_names, self.parameter_map[pname]):
                sym = ps.problem.parameters[name][1]
                if sym.element_hash() not in seen:
                    seen.add(sym.element_hash())
                    src.append(sym)
                    dst.append(P[int(j)])
        return (ca.vertcat(*src), ca.vertcat(*dst)) if src else (ca.SX(0, 1), ca.SX(0, 1))

    def _phase_objectives(self, blocks) -> BufferedCall:
        """``(w, p) -> f``: every phase's objective term (with its sense), in phase order."""
        w, p = ca.MX.sym("w", self.n_variables), ca.MX.sym("p", len(self.parameter_names))
        terms, i = [], 0
        for ps in self.phases.values():
            f = ca.MX(0)
            for _ in ps.blocks:
                f += ca.sum2(block_terms(blocks[i], w, p)[1])
                i += 1
            terms.append(f)
        return BufferedCall(ca.Function("phase_objectives", [w, p], [ca.densify(ca.vertcat(*terms))]))

    # -- numbers -----------------------------------------------------------------------
    def parameter_vector(self, parameters: Mapping | None) -> np.ndarray:
        """Parameter values by name (defaults for the rest) as the NLP parameter vector.

        Parameters
        ----------
        parameters : mapping, optional
            Values of shared and phase parameters by name.
        """
        return parameter_values(parameters, self._declared)

    def _guess(self, guess, p) -> np.ndarray:
        """The NLP starting point: each phase's guess, or a simulation from the point it is linked from."""
        guess = dict(guess or {})
        unknown = [k for k in guess if k not in self.phases and k not in self.problem.variables]
        if unknown:
            raise ProblemError(f"guess names {unknown[0]!r}, which is neither a phase nor a shared variable; "
                               f"phases: {', '.join(self.phases)}; shared variables: "
                               f"{', '.join(self.problem.variables) or '(none)'}")
        shared = {n: float(guess.get(n, d.guess)) for n, d in self.problem.variables.items()}
        w = np.zeros(self.n_variables)
        guessed: dict = {}
        for pname, ps in self.phases.items():
            mine = guess.get(pname)
            p_local = p[self.parameter_map[pname]]
            if mine is None or isinstance(mine, Mapping):
                mine = {**shared, **dict(mine or {})}
                source = self._guess_source(pname, guessed)
                if source is not None:
                    mine = self._continued(pname, ps, mine, source, guessed[source[0]], p, shared)
            x = initial_guess(ps, mine, p_local)
            w[self.variable_map[pname]] = x
            guessed[pname] = x
        w[:len(shared)] = list(shared.values())
        return w

    def _guess_source(self, pname: str, guessed: dict) -> tuple | None:
        """``(phase, end)`` whose guessed point a phase's guess starts from: its source, else the phase before."""
        source = self.problem.source(pname)
        if source is not None and source[0] in guessed:
            return source
        return (list(guessed)[-1], "final") if guessed else None

    def _continued(self, pname, ps, given: dict, source: tuple, x_prev, p, shared: dict) -> dict:
        """A phase's guess from its source phase's guessed end point (plus jumps), by simulation."""
        from ..simulate import simulate

        m = ps.problem.model
        before, side = source
        prev = self.phases[before]
        p_local = p[self.parameter_map[pname]]
        decisions = np.array([float(given.get(n, d.guess)) for n, d in ps.problem.variables.items()])
        s0, sf = ps.span_values(decisions, p_local)
        dec_prev, Z_prev, _ = prev.unpack(x_prev)
        col, end = (0, 0) if side == "initial" else (-1, 1)
        point = dict(zip(prev.problem.model.state_names, Z_prev[:, col]))
        point[prev.problem.model.independent.name] = prev.span_values(dec_prev, p[self.parameter_map[before]])[end]
        for link in self.problem.links:
            if link.before == before and link.after == pname and link.continues and link.at[0] == side:
                values = {**dict(zip(prev.parameter_names, p[self.parameter_map[before]])),
                          **dict(zip(ps.parameter_names, p_local))}
                auto = ground_velocity_jump(prev.problem.model, m, list(point), link.jump)
                for n, jump in auto.items():
                    point[n] = point[n] + jump(dict(point), values)
                for n, jump in link.jump.items():
                    value = jump(dict(point)) if callable(jump) else self._shared_value(jump, shared, p)
                    point[n] = point.get(n, np.nan) + float(value)
        theta = np.concatenate([decisions, p_local])
        x0 = np.array([point.get(n, np.nan) for n in m.state_names])
        x0[ps.fixed_states] = np.asarray(ps.fixed_values(theta)).reshape(-1)
        missing = [n for n, v in zip(m.state_names, x0) if not np.isfinite(v) and n not in given]
        if missing:
            raise ProblemError(f"phase {pname!r}: no guess of state {missing[0]!r} (neither an initial condition "
                               f"nor a state of the phase it starts from); pass "
                               f"guess={{{pname!r}: {{{missing[0]!r}: ...}}}}")
        x0 = np.array([float(given[n]) if n in given and not callable(given[n]) else v
                       for n, v in zip(m.state_names, x0)])
        # the controls the phase's own guess rule gives (the states held at the start meanwhile), held constant
        held = {n: float(v) for n, v in zip(m.state_names, np.nan_to_num(x0))}
        _, _, U = ps.unpack(initial_guess(ps, {**held, **{n: v for n, v in given.items() if n not in held}},
                                          p_local))
        controls = {n: float(U[j, 0]) for j, n in enumerate(m.control_names)}
        values = dict(zip(ps.variable_names, decisions))
        values.update(zip(ps.parameter_names, p_local))
        try:
            sim = simulate(m, np.nan_to_num(x0), p={n: values[n] for n in m.parameter_names}, u=controls or None,
                           span=(s0, sf), grid=max(50, 4 * ps.problem.intervals), rtol=1e-6, atol=1e-8,
                           max_steps=GUESS_STEPS)
            track = {n: (lambda s, k=n: np.interp(s, sim[m.independent.name], sim[k])) for n in m.state_names}
        except Exception:                     # noqa: BLE001 - a failed guess simulation falls back to the end point
            track = {n: float(v) for n, v in zip(m.state_names, np.nan_to_num(x0))}
        return {**track, **given}

    def _shared_value(self, expr, shared: dict, p) -> float:
        """The value of a number or an SX of shared variables and parameters."""
        if not isinstance(expr, ca.SX):
            return float(expr)
        syms = [d.symbol for d in self.problem.variables.values()]
        syms += [self.problem.parameters[n][1] for n in self.problem.parameters]
        values = list(shared.values()) + [p[self.parameter_names.index(n)] for n in self.problem.parameters]
        f = ca.Function("shared_value", [ca.vertcat(*syms)] if syms else [ca.SX(0, 1)], [expr])
        return float(f(values))

    def scales_for(self, w0, p) -> tuple[dict, Scales]:
        """The scales of a solve from the statement and its own starting point ``w0``.

        Returns ``{phase: {name: scale}}`` and the :class:`~aerotraj.ocp.scaling.Scales`
        of every variable and row (a link row by its expression's bounds, or the scale of
        the state it joins).

        Parameters
        ----------
        w0 : ndarray
            The starting point of the solve.
        p : ndarray
            Its parameter vector.
        """
        S, R = np.ones(self.n_variables), np.ones(self.n_constraints)
        names = {}
        for pname, ps in self.phases.items():
            names[pname] = ps.name_scales(w0[self.variable_map[pname]], p[self.parameter_map[pname]])
            S[self.variable_map[pname]] = ps.variable_scales(names[pname])
            R[self.row_map[pname]] = ps.row_scales(names[pname])
        link_scales = []
        for _, _, scale, link, link_names in self._link_rows:
            link_scales += [s if s is not None else names[link.after].get(n) or names[link.before].get(n) or 1.0
                            for s, n in zip(scale, link_names)]
        if link_scales:
            R[-len(link_scales):] = link_scales
        return names, Scales(S, R, 1.0)

    @property
    def scales(self) -> dict:
        """The scales the statement alone gives every phase's names, ``{phase: {name: scale}}``.

        Names only a starting point can size are ``None``; a solve's own scales are
        :attr:`MultiPhaseSolution.scales`. Empty without scaling.
        """
        if not self.scaling:
            return {}
        return {n: ps.name_scales() for n, ps in self.phases.items()}

    def solve(self, parameters: Mapping | None = None, *, guess: Mapping | None = None,
              start=None) -> "MultiPhaseSolution":
        """Solve the one NLP of all phases.

        Parameters
        ----------
        parameters : mapping, optional
            Values of shared and phase parameters by name.
        guess : mapping, optional
            By phase name, each phase's guess as for a single phase
            (:func:`aerotraj.ocp.guess.initial_guess`: a mapping, a Trajectory, a
            Solution), and shared decision guesses by name. A phase without a guess (or
            with a mapping that leaves states out) is simulated from the guessed point
            it is linked from (:meth:`~aerotraj.ocp.multiphase.MultiPhaseProblem.source`;
            else the previous phase's end), after the links' jumps, with its own
            initial conditions. ``None``: all simulated (never an earlier answer).
        start : MultiPhaseSolution or mapping, optional
            The one way to warm-start: a previous solution of this solver starts Ipopt
            from its primal-dual point; a mapping, or a solution of another solver
            (each phase's solution then guesses that phase), is a guess, as ``guess=``.

        Returns
        -------
        MultiPhaseSolution
            It depends on the arguments only.
        """
        p = self.parameter_vector(parameters)
        guess, warm = start_point(start, guess, self)
        if isinstance(guess, MultiPhaseSolution):            # another solver's answer: each phase's a guess
            guess = {**guess.phases, **{n: v for n, v in guess.variables.items() if n in self.problem.variables}}
        x0 = warm[0] if warm is not None else self._guess(guess, p)
        names, scales = self.scales_for(x0, p) if self.scaling else ({}, None)
        result = self.core.solve(x0=x0, p=p, lbx=self.lbx, ubx=self.ubx, lbg=self.lbg, ubg=self.ubg,
                                 scales=scales, multipliers=None if warm is None else warm[1])
        return MultiPhaseSolution(self, result.nlp, result.stats, p, result.elapsed, scales=names,
                                  row_scales=result.row_scales)


class MultiPhaseSolution:
    """The answer of a multi-phase problem: one :class:`~aerotraj.ocp.solution.Solution` per phase.

    Made by :meth:`MultiPhaseSolver.solve` from the ``solver``, Ipopt's ``nlp`` result on
    the whole vector, its ``stats``, the ``data`` (parameter vector) and the wall
    ``solve_time`` [s].

    Parameters
    ----------
    solver : MultiPhaseSolver
        The transcribed multi-phase problem.
    nlp : dict
        Ipopt's result on the whole NLP vector (natural units).
    stats : dict
        Ipopt's statistics.
    data : ndarray
        The parameter vector of the solve.
    solve_time : float
        Wall time of the solve [s].
    scales : dict, optional
        ``{phase: {name: scale}}`` of this solve.
    row_scales : ndarray, optional
        The scale of every constraint row in this solve.

    Attributes
    ----------
    scales : dict
        ``{phase: {name: scale}}`` Ipopt used in this solve (empty without scaling).
    phases : dict of str to Solution
        Per phase (also ``solution[name]``): trajectory, ``final``, ``verify()`` …
    success : bool
        Ipopt converged and every phase's model guards hold.
    status, message : str
        Ipopt's status; what happened (and which phase's guard failed).
    iterations : int
    objective : float
        The sum of the phases' objectives, in the sense they are stated.
    variables : dict
        Decisions by name (a phase's own as ``"phase.name"``).
    parameters : dict
        Parameter values by name.
    nlp : dict
        Raw NLP result (natural units), what ``solve(start=this)`` warm-starts from.
    """

    def __init__(self, solver: MultiPhaseSolver, nlp: dict, stats: dict, data: np.ndarray, solve_time: float,
                 scales=None, row_scales=None):
        self.solver, self.nlp, self.stats = solver, nlp, dict(stats)
        self.scales = {n: dict(v) for n, v in (scales or {}).items()}
        self.solve_time = float(solve_time)
        self.status = str(stats.get("return_status", "unknown"))
        self.iterations = int(stats.get("iter_count", 0))
        x = np.asarray(nlp["x"]).reshape(-1)
        f = solver.phase_objectives(x, data)[0]
        self.phases: dict[str, Solution] = {}
        for k, (pname, ps) in enumerate(solver.phases.items()):
            rows = solver.row_map[pname]
            local = {"x": x[solver.variable_map[pname]], "f": np.array([f[k]]), "g": nlp["g"][rows],
                     "lam_x": nlp["lam_x"][solver.variable_map[pname]], "lam_g": nlp["lam_g"][rows]}
            self.phases[pname] = Solution(ps, local, stats, data[solver.parameter_map[pname]], solve_time,
                                          row_scales=None if row_scales is None else row_scales[rows],
                                          options=solver.options, scales=self.scales.get(pname))
        self.variables = dict(zip(solver.variable_names, x[:len(solver.variable_names)].tolist()))
        self.parameters = dict(zip(solver.parameter_names, np.asarray(data, dtype=float).tolist()))
        self.objective = solver.sense * float(np.sum(f))
        converged = self.status in CONVERGED
        bad = [f"phase {n!r}: {s.message}" for n, s in self.phases.items() if converged and not s.success]
        self.success = converged and not bad
        first = next(iter(self.phases.values()))
        self.message = "; ".join(bad) if bad else first.message

    def __getitem__(self, name: str) -> Solution:
        """The solution of phase ``name``."""
        if name not in self.phases:
            raise KeyError(_unknown("phase", name, list(self.phases)))
        return self.phases[name]

    def verify(self, **options) -> dict:
        """Re-simulate every phase with CVODES (:meth:`Solution.verify`), by phase name.

        Parameters
        ----------
        **options
            ``rtol``, ``atol`` of :meth:`Solution.verify`.
        """
        return {n: s.verify(**options) for n, s in self.phases.items()}

    @property
    def trajectory(self) -> Trajectory:
        """The whole flight: the phases' trajectories joined in order (:meth:`path` of every phase).

        Raises
        ------
        ValueError
            If the flight branches (a phase starts elsewhere than where the one before it ends): join
            one branch with :meth:`path`.
        """
        problem, names = self.solver.problem, list(self.phases)
        for before, name in zip(names, names[1:]):
            source = problem.source(name)
            if source is not None and source != (before, "final"):
                branch = [name]
                while (problem.source(branch[0]) or (None, ""))[1] == "final" \
                        and problem.source(branch[0])[0] not in branch:
                    branch.insert(0, problem.source(branch[0])[0])
                raise ValueError(f"the flight branches: phase {name!r} starts from the {source[1]} point of "
                                 f"{source[0]!r}, not from the end of {before!r}; join one branch with path(), "
                                 f"e.g. path({', '.join(map(repr, branch))})")
        return self.path(*self.phases)

    def path(self, *names: str) -> Trajectory:
        """Phases' trajectories joined along the first one's independent variable: one branch of the flight.

        A later phase in another independent variable (range, 7.3.37) has the first
        one as a state and is sampled along it. At a junction the later phase's first
        point is kept (after a jump, the value just after it). The signals are those
        every phase has.

        Parameters
        ----------
        *names : str
            Phase names, in the order of the flight (``path("roll", "rejected")``).
        """
        if not names:
            raise ValueError(f"path() needs phase names, in the order of the flight; phases: {', '.join(self.phases)}")
        trajs = [self[n].trajectory for n in names]
        indep = trajs[0].independent
        common = [n for n in trajs[0].names if n != indep and all(n in t for t in trajs)]
        for name, t in zip(names, trajs):
            if indep not in t:
                raise ValueError(f"phase {name!r} has no signal {indep!r} (the first phase's independent variable) "
                                 f"to join the phases by")
        grid, signals = [], {n: [] for n in common}
        for k, t in enumerate(trajs):
            keep = slice(0, -1) if k < len(trajs) - 1 else slice(None)
            grid.append(np.asarray(t[indep])[keep])
            for n in common:
                signals[n].append(np.asarray(t[n])[keep])
        first = trajs[0]
        return Trajectory(indep, np.concatenate(grid), {n: np.concatenate(v) for n, v in signals.items()},
                          units={n: first.units.get(n, "") for n in (indep, *common)},
                          descriptions={n: first.descriptions.get(n, "") for n in (indep, *common)},
                          meta={"solver": "ipopt (multi-phase direct collocation)", "status": self.status,
                                "success": self.success, "phases": list(names),
                                "objective": self.objective, "variables": self.variables})

    def __repr__(self) -> str:
        return (f"<MultiPhaseSolution success={self.success} {self.status!r} iterations={self.iterations} "
                f"objective={self.objective:.10g} phases={list(self.phases)}>")
