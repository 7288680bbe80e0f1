""":func:`simulate`: one run of a model with CVODES, its events, its result or its failure."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from ..events import Event, Stop, candidates, locate
from ..model import Model
from ..trajectory import Trajectory
from ._compiled import Buffered, Options, Post, System, system
from ._controls import ControlLaw
from ._inputs import initial_state, parameters, span_of
from ._errors import GuardViolation, SimulationError, cvodes_flag, hint

__all__ = ["simulate"]


def simulate(model: Model, x0, *, p=None, u=None, span=None, stop: Stop | Sequence[Stop] = (),
             grid=200, rtol: float = 1e-10, atol: float = 1e-10, max_steps: int = 100_000,
             method: str = "adams") -> Trajectory:
    """Integrate ``model`` with CVODES from ``x0`` over ``span`` (or until a stop condition).

    Parameters
    ----------
    model : Model
        Any aerotraj model, in time or in another independent variable (e.g.
        ``model.with_independent("x_f")``, 7.3.37–7.3.39).
    x0 : mapping or sequence
        Initial state, by name (every state) or in model order. A mapping may also
        give the start value of the independent variable by its name (``"t"``, or
        ``"x_f"`` for the range-domain model).
    p : mapping or sequence, optional
        Parameter values (the defaults for the rest).
    u : optional
        Controls: a mapping by name or a sequence (constant); a
        :class:`~aerotraj.simulate.PiecewiseConstant`; or a feedback law — a CasADi
        SX column (or a mapping of control name to SX) in the model's states,
        parameters and independent variable (``model["theta"]``, ``model.s``), or a
        callable ``u(s, x) -> such an expression`` where ``x`` maps state names to
        their symbols.
    span : float or (float, float)
        Final value of the independent variable, or ``(s0, s_end)``; the start is 0
        (or the value in ``x0``). With stop conditions it is the longest run searched.
        May be left out when ``grid`` is an array: its ends are the span.
    stop : Stop or sequence of Stop
        Terminal conditions on states or outputs; the run ends at the first one,
        located to integrator tolerance (not to the output grid).
    grid : int or array_like
        Number of output points evenly spread over the run (over ``[s0, s_stop]`` when
        a stop fires), or an increasing array of output values inside the span (a
        stopped run keeps the points before the stop and ends at the stop).
    rtol, atol : float
        CVODES relative and absolute tolerances.
    max_steps : int
        Maximum CVODES steps between two output points.
    method : {"adams", "bdf"}
        Linear multistep method (Adams for the non-stiff flight equations).

    Returns
    -------
    Trajectory
        States, controls and outputs (airspeed ``V``, angle of attack ``alpha``,
        height ``h``, ...) on the output grid, with units and descriptions.
        ``meta["stop"]`` is ``{"name", "signal", "value", "direction", "s"}`` of the stop
        condition that ended the run (None if it ran to the end of the span),
        ``meta["stats"]`` the integrator statistics; ``at(s)`` integrates from the
        sample before ``s``, so it is as accurate as the samples.

    Raises
    ------
    ModelInputError
        Malformed input; the message names the argument (``x0``, ``p``, ``u``,
        ``span``, ``grid``, ``stop``, ``rtol``, ``atol``, ``max_steps``, ``method``).
    GuardViolation
        A guard of the model was reached (a :class:`~aerotraj.model.SingularityError`
        with the guard's message): gimbal lock at θ = ±90° in the Euler model, ``x_f``
        no longer increasing in the range-domain model, ...
    SimulationError
        CVODES failed; the message says where and what to try, ``error.trajectory``
        holds the run up to there and ``error.s_reached`` the point reached.

    Examples
    --------
    >>> from aerotraj.models import ARROW_7_3_4
    >>> arrow = ARROW_7_3_4.model().with_independent("x_f")
    >>> traj = simulate(arrow, {**ARROW_7_3_4.initial_state(), "t": 0.0}, span=300.0)
    >>> round(traj.final["t"], 4)
    1.5741
    """
    if not isinstance(model, Model):
        raise TypeError(f"simulate: model must be an aerotraj Model, got {type(model).__name__}")
    opts = Options(rtol, atol, max_steps, method)
    stops = (stop,) if isinstance(stop, Stop) else tuple(stop)
    x0v, s0_x0 = initial_state(model, x0)
    pv = parameters(model, p)
    law = ControlLaw(model, u)
    s0, s1, points = span_of(model, span, grid, s0_x0)
    sys_ = system(model, law.key, law.law)
    run = _Run(model, sys_, sys_.post(model, stops), opts, pv, law,
               np.array([s.value for s in stops], dtype=float))
    n = None if points is not None else int(grid)
    samples = run.integrate(x0v, s0, s1, points, n)        # up to a CVODES failure, if any
    vals = run.evaluate(samples)
    hit = run.first_event(samples, vals)
    if hit is None:
        if samples.failure is not None:
            run.failed(samples)
        return run.trajectory(samples, vals, None)
    if hit.event.kind == "guard":
        run.guard_reached(samples, hit)
    if points is not None:
        return run.trajectory(samples.ending_at(hit.s, hit.x), None, hit)
    again = run.integrate(x0v, s0, hit.s, None, n)
    if again.failure is not None:
        run.failed(again)
    again.X[:, -1] = hit.x
    return run.trajectory(again, None, hit)


# --------------------------------------------------------------------------- samples
@dataclass(frozen=True)
class _Failure:
    """CVODES failed on the interval after the last sample: the flag, and that interval."""

    flag: str
    s_start: float
    s_end: float
    u: np.ndarray


@dataclass
class _Samples:
    """The integrator's points: grid ``S`` (K+1,), states ``X`` (nx, K+1), open-loop controls
    on each interval ``U`` (nu, K), the indices ``out`` of the output points in ``S``, and
    the failure that cut the run short (None if it reached the end)."""

    S: np.ndarray
    X: np.ndarray
    U: np.ndarray
    out: np.ndarray
    failure: _Failure | None = None

    def at_points(self) -> np.ndarray:
        """Controls at the points: those of the interval starting there (the last point: those of
        the last interval, unless ``U`` already holds one column per point)."""
        k = self.S.size
        return self.U[:, :k] if self.U.shape[1] >= k else np.concatenate([self.U, self.U[:, -1:]], axis=1)

    def before(self, s: float) -> "_Samples":
        """The points strictly before ``s``."""
        keep = int(np.searchsorted(self.S, s, side="left"))
        return _Samples(self.S[:keep], self.X[:, :keep], self.U[:, :keep], self.out[self.out < keep])

    def ending_at(self, s: float, x: np.ndarray) -> "_Samples":
        """The points before ``s``, then ``(s, x)`` as the last output point."""
        head = self.before(s)
        k = head.S.size
        return _Samples(np.append(head.S, s), np.column_stack([head.X, x]), self.U[:, :k], np.append(head.out, k))


@dataclass(frozen=True)
class _Hit:
    """Where an event fired: the event, the independent variable and the state there."""

    event: Event
    s: float
    x: np.ndarray


#: Events are detected on the output grid refined to at least this many even intervals ...
DETECTION_INTERVALS = 64
#: ... and to about one sample per two CVODES steps where a run takes more than this many
#: steps per sampling interval (fast dynamics: a guard could be crossed and left between samples).
STEPS_PER_SAMPLE = 8
#: Upper limit of the refined detection grid.
MAX_DETECTION_INTERVALS = 2**16
_PATTERNS: dict[tuple, tuple] = {}


def _merged(fixed: tuple, intervals: int) -> tuple[tuple, np.ndarray]:
    """τ grid of the integrator: ``fixed`` points (outputs, breaks) in [0, 1], τ = 0 and 1, and
    ``intervals`` even detection intervals' points not within 1e-12 of them; and the
    positions of ``fixed`` in it."""
    fixed_arr = np.asarray(fixed)
    core = np.unique(np.concatenate([[0.0], fixed_arr, [1.0]]))
    even = np.linspace(0.0, 1.0, intervals + 1)
    pos = np.clip(np.searchsorted(core, even), 1, core.size - 1)
    near = np.minimum(np.abs(even - core[pos - 1]), np.abs(even - core[pos])) <= 1e-12
    taus = np.union1d(core, even[~near])
    return tuple(taus.tolist()), np.searchsorted(taus, fixed_arr)


def _pattern(n: int, intervals: int) -> tuple[tuple, np.ndarray]:
    """:func:`_merged` for ``n`` even output points (cached: the integrators are cached on it)."""
    key = (n, intervals)
    if key not in _PATTERNS:
        _PATTERNS[key] = _merged(tuple(np.linspace(0.0, 1.0, n).tolist()), intervals)
    return _PATTERNS[key]


def _finer(steps: int) -> int:
    """Detection intervals for a run of ``steps`` CVODES steps: a power of two near steps / 2."""
    return int(min(MAX_DETECTION_INTERVALS, 2 ** math.ceil(math.log2(max(steps, 2) / 2))))


# --------------------------------------------------------------------------- the run
class _Run:
    """One call of :func:`simulate`: integrate, find events, build the result."""

    def __init__(self, model: Model, sys_: System, post: Post, opts: Options, p: np.ndarray,
                 law: ControlLaw, values: np.ndarray):
        self.model, self.system, self.post, self.opts = model, sys_, post, opts
        self.p, self.law, self.values = p, law, values
        self.stats = {"integrator_calls": 0, "steps": 0, "rhs_evaluations": 0, "event_probes": 0}

    # -- integration -----------------------------------------------------------------
    def integrate(self, x0, s0: float, s1: float, points, n, intervals: int = DETECTION_INTERVALS) -> _Samples:
        """Integrate from ``(s0, x0)`` to ``s1``, outputs at ``points`` (or ``n`` even ones).

        The integrator also samples the run at ``intervals`` even intervals (for event
        detection) and at the break points of piecewise-constant controls.
        """
        length = s1 - s0
        breaks = self.law.breaks
        inner = breaks[(breaks > s0) & (breaks < s1)] if breaks is not None else np.zeros(0)
        if points is None and inner.size == 0:
            taus, out = _pattern(n, intervals)
            S = s0 + np.asarray(taus) * length
        else:
            fixed = np.concatenate([np.linspace(s0, s1, n) if points is None else points, inner])
            taus, out = _merged(tuple(((fixed - s0) / length).tolist()), intervals)
            S = s0 + np.asarray(taus) * length
            S[np.searchsorted(taus, (fixed - s0) / length)] = fixed      # the given values, exactly
            out = out[:fixed.size - inner.size]
        S[0], S[-1] = s0, s1
        U = self.law.on(S)
        F = self.system.integrator(taus, self.opts)
        try:
            X = F(x0, (), np.concatenate([self.p, [s0, s1 - s0]]), np.concatenate([U[:, :1], U], axis=1))
        except RuntimeError as err:
            return self._walk(cvodes_flag(err), x0, S, U, out)
        steps = self._count(F)
        if self.post.events and steps > STEPS_PER_SAMPLE * (S.size - 1) and S.size - 1 < _finer(steps):
            return self.integrate(x0, s0, s1, points, n, _finer(steps))     # fast dynamics: sample finer
        return _Samples(S, X, U, out)

    def _walk(self, flag: str, x0, S, U, out) -> _Samples:
        """After a failure on the whole grid: integrate interval by interval, up to the failing
        one or to the first interval holding an event (the failure beyond it does not matter)."""
        self._check_initial_guards(self.post.split(self._at(x0, U[:, 0], S[0]))[2][:, 0], float(S[0]))
        xs = [x0]
        for k in range(S.size - 1):
            try:
                piece = self._piece(xs[-1], U[:, k], S[k], S[k + 1])
            except RuntimeError as err:
                flag = cvodes_flag(err)
                break
            if self.post.events and self.first_event(piece, self.evaluate(piece)) is not None:
                n = k + 1                                   # the samples so far, then the piece
                return _Samples(np.concatenate([S[:n], piece.S[1:]]), np.column_stack(xs[:n] + [piece.X[:, 1:]]),
                                np.concatenate([U[:, :n], piece.U[:, 1:]], axis=1), out[out < n])
            xs.append(piece.X[:, -1])
        else:                                               # the restarts got through after all
            return _Samples(S, np.column_stack(xs), U, out)
        n = len(xs)
        return _Samples(S[:n], np.column_stack(xs), U[:, :n - 1], out[out < n],
                        _Failure(flag, float(S[n - 1]), float(S[n]), U[:, n - 1]))

    def _piece(self, x, u, a: float, b: float) -> _Samples:
        """One interval of the walk, sampled finer if CVODES needed many steps on it."""
        F = self.system.integrator((1.0,), self.opts)
        xb = F(x, (), np.concatenate([self.p, [a, b - a]]), u).reshape(-1)
        steps = self._count(F)
        u = np.reshape(u, (-1, 1))
        if not (self.post.events and steps > 2 * STEPS_PER_SAMPLE):
            return _Samples(np.array([a, b]), np.column_stack([x, xb]), u, np.arange(2))
        taus, _ = _pattern(2, _finer(steps))
        X = self.system.integrator(taus, self.opts)(x, (), np.concatenate([self.p, [a, b - a]]), u)
        S = a + np.asarray(taus) * (b - a)
        S[-1] = b
        return _Samples(S, X, np.repeat(u, S.size - 1, axis=1), np.arange(S.size))

    def _count(self, F: Buffered) -> int:
        """Add the statistics of the last call of ``F``; return its number of steps."""
        stats = F.stats()
        steps = int(stats.get("nsteps", 0))
        self.stats["integrator_calls"] += 1
        self.stats["steps"] += steps
        self.stats["rhs_evaluations"] += int(stats.get("nfevals", 0))
        return steps

    def evaluate(self, samples: _Samples, columns=None) -> np.ndarray:
        """Controls, outputs, events and rates at the points (or the given columns)."""
        cols = slice(None) if columns is None else columns
        return self.post(samples.X[:, cols], samples.at_points()[:, cols], self.p, samples.S[cols], self.values)

    def _at(self, x, u, s) -> np.ndarray:
        """:meth:`evaluate` at one point, a column."""
        return self.post(x[:, None], np.reshape(u, (-1, 1)), self.p, np.array([s]), self.values)

    # -- events ------------------------------------------------------------------------
    def _check_initial_guards(self, e0: np.ndarray, s0: float) -> None:
        for j, event in enumerate(self.post.events):
            if event.kind == "guard" and not e0[j] > 0:
                raise GuardViolation(f"model {self.model.name!r} at the initial state: {event.message}",
                                     None, s0, event.name)

    def first_event(self, samples: _Samples, vals: np.ndarray) -> _Hit | None:
        """The first stop or guard along the run, located on the integrator (see :mod:`aerotraj.events`)."""
        events = self.post.events
        if not events:
            return None
        _, _, e, r = self.post.split(vals)
        self._check_initial_guards(e[:, 0], float(samples.S[0]))
        if self.law.breaks is None:
            e_end, r_end = e[:, 1:], r[:, 1:]
        else:                                       # each interval's end, with that interval's controls
            _, _, e_end, r_end = self.post.split(
                self.post(samples.X[:, 1:], samples.U, self.p, samples.S[1:], self.values))
        found, current = [], None
        for c in candidates(e[:, :-1], e_end, r[:, :-1], r_end, [ev.direction for ev in events]):
            if found and c.interval != current:
                break
            current = c.interval
            k, j, sign = c.interval, c.event, c.sign
            S, X, U = samples.S, samples.X, samples.U

            def evaluate(h, k=k, j=j, sign=sign):
                self.stats["event_probes"] += 1
                x = self.system.advance(X[:, k], U[:, k], self.p, S[k], h, self.opts)
                _, _, ee, rr = self.post.split(self._at(x, U[:, k], S[k] + h))
                return sign * float(ee[j, 0]), sign * float(rr[j, 0]), x

            length = S[k + 1] - S[k]
            located = locate(evaluate, length, (sign * e[j, k], sign * r[j, k]),
                             (sign * e_end[j, k], sign * r_end[j, k], X[:, k + 1]), c.crossing,
                             tol=1e-13 * max(abs(S[k]), abs(S[k + 1]), length))
            if located is not None:
                found.append(_Hit(events[j], float(S[k] + located[0]), located[1]))
        return min(found, key=lambda hit: hit.s) if found else None

    def guard_reached(self, samples: _Samples, hit: _Hit):
        """Raise :class:`GuardViolation` for a guard located at ``hit``."""
        indep = self.model.independent
        head = samples.before(hit.s)
        head = _Samples(head.S, head.X, head.U, np.arange(head.S.size))      # every sample, for inspection
        raise GuardViolation(f"model {self.model.name!r}: {hit.event.message} (reached at {indep.name} = "
                             f"{hit.s:.10g} {indep.unit})",
                             self.trajectory(head, None, None, partial=True) if head.out.size else None,
                             hit.s, hit.event.name)

    # -- result --------------------------------------------------------------------------
    def trajectory(self, samples: _Samples, vals: np.ndarray | None, hit: _Hit | None,
                   partial: bool = False) -> Trajectory:
        """The trajectory at the output points (``vals``: the evaluation at all points, if known)."""
        names, out = self.system.names, samples.out
        vals = self.evaluate(samples, out) if vals is None else vals[:, out]
        u_act, y, _, _ = self.post.split(vals)
        X = samples.X[:, out]
        if not partial:
            self._check_finite(samples, X, y)
        signals = dict(zip(names.states, X))
        signals.update(zip(names.controls, u_act))
        signals.update(zip(names.outputs, y))
        stop = None if hit is None else {"name": hit.event.stop.name, "signal": hit.event.stop.signal,
                                         "value": hit.event.stop.value, "direction": hit.event.stop.direction,
                                         "s": hit.s}
        meta = {"model": names.model, "solver": "cvodes", "method": self.opts.method, "rtol": self.opts.rtol,
                "atol": self.opts.atol, "stop": stop, "parameters": dict(zip(names.parameters, self.p.tolist())),
                "stats": dict(self.stats)}
        return Trajectory(names.independent, samples.S[out], signals, units=names.units,
                          descriptions=names.descriptions, meta=meta,
                          interpolant=None if partial or samples.S.size < 2 else self._interpolant(samples))

    def _check_finite(self, samples: _Samples, X, y) -> None:
        if np.isfinite(X).all() and np.isfinite(y).all():
            return
        bad = ~(np.all(np.isfinite(X), axis=0) & np.all(np.isfinite(y), axis=0))
        i = int(np.argmax(bad))
        names = self.model.state_names + self.model.output_names
        which = [n for n, v in zip(names, np.concatenate([X[:, i], y[:, i]])) if not np.isfinite(v)]
        s = float(samples.S[samples.out[i]])
        head = samples.before(s)
        raise SimulationError(f"simulate: {', '.join(which)} not finite at {self.model.independent.name} = "
                              f"{s:.10g} (model {self.model.name!r}); the run up to there is in error.trajectory",
                              self.trajectory(head, None, None, partial=True) if head.out.size else None, s)

    def _interpolant(self, samples: _Samples):
        """Values between samples, integrated from the sample before (CVODES accuracy)."""
        S, X, U = samples.S, samples.X, samples.U
        n = self.system.names
        names = n.states + n.controls + n.outputs

        def interpolant(s):
            k = int(np.clip(np.searchsorted(S, s, side="right") - 1, 0, S.size - 2))
            x = X[:, k] if s == S[k] else self.system.advance(X[:, k], U[:, k], self.p, S[k], s - S[k], self.opts)
            u_act, y, _, _ = self.post.split(self._at(x, U[:, k], s))
            return dict(zip(names, np.concatenate([x, u_act[:, 0], y[:, 0]]).tolist()))

        return interpolant

    # -- failures ------------------------------------------------------------------------
    def failed(self, samples: _Samples):
        """Raise for a run cut short by CVODES (no event before the failure): how far, what to try."""
        fail = samples.failure
        x_k = samples.X[:, -1]
        lo, hi, x_lo = 0.0, fail.s_end - fail.s_start, None
        for _ in range(16):                                 # how far into the failing interval CVODES gets
            mid = 0.5 * (lo + hi)
            try:
                x_lo, lo = self.system.advance(x_k, fail.u, self.p, fail.s_start, mid, self.opts), mid
            except RuntimeError:
                hi = mid
        S, X, U = samples.S, samples.X, samples.U
        if x_lo is not None:
            S, X, U = np.append(S, fail.s_start + lo), np.column_stack([X, x_lo]), np.column_stack([U, fail.u])
        part = _Samples(S, X, U, np.arange(S.size))
        traj = self.trajectory(part, None, None, partial=True)
        s_reached, indep = float(S[-1]), self.model.independent
        _, _, e, r = self.post.split(self._at(X[:, -1], fail.u, s_reached))
        for j, event in enumerate(self.post.events):        # a guard about to be reached where CVODES stalled
            if event.kind == "guard" and e[j, 0] + r[j, 0] * (fail.s_end - s_reached) <= 0:
                raise GuardViolation(
                    f"model {self.model.name!r}: {event.message} (CVODES stalled at {indep.name} = "
                    f"{s_reached:.10g} {indep.unit} with guard {event.name!r} at {e[j, 0]:.3g}, going to zero)",
                    traj, s_reached, event.name)
        raise SimulationError(
            f"simulate: CVODES ({self.opts.method}) failed with {fail.flag} at {indep.name} ≈ {s_reached:.10g} "
            f"{indep.unit} (model {self.model.name!r}): "
            f"{hint(fail.flag, self.opts.rtol, self.opts.atol, self.opts.max_steps)}. "
            f"The run up to there is in error.trajectory.", traj, s_reached)
