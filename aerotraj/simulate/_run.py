""":func:`simulate`: one run of a model with CVODES, its events, its result or its failure."""

from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from ..events import Stop
from ..model import Model
from ..trajectory import Trajectory
from ._compiled import Buffered, Post, System, system
from ._options import Options
from ._controls import ControlLaw
from ._inputs import initial_state, parameters, span_of
from ._detect import Detection
from ._errors import SimulationError, cvodes_flag
from ._grid import (CHUNK_GROWTH, DETECTION_INTERVALS, MAX_DETECTION_INTERVALS, START_STEPS, STEPS_PER_SAMPLE,
                    finer, first_zero, merged)
from ._recovery import Recovery
from ._samples import Hit, Samples, assemble, joined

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
        (or the value in ``x0``). With stop conditions it is the longest run searched:
        the run is integrated chunk by chunk and ends in the chunk where a stop fires,
        so a generous span costs nothing past the stop.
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
        Maximum CVODES steps between two output (or event sampling) points.
    method : {"adams", "bdf"}
        Linear multistep method (Adams for the non-stiff flight equations).

    Returns
    -------
    Trajectory
        States, controls and outputs (airspeed ``V``, angle of attack ``alpha``,
        height ``h``, ...) on the output grid, with units and descriptions.
        ``meta["stop"]`` is ``{"name", "signal", "value", "direction", "s"}`` of the stop
        condition that ended the run (None if it ran to the end of the span),
        ``meta["stats"]`` the integrator statistics (CVODES calls and steps, right-hand
        side evaluations, integrations of the event search, and CVODES calls that
        failed and were recovered from); ``at(s)`` integrates from the sample before
        ``s``, so it is as accurate as the samples.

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

    Notes
    -----
    Stops and guards are detected on samples: the output grid refined to at least 64
    even intervals of the span, and finer where CVODES needs more than 8 steps per
    sampling interval (about one sample per two steps, up to 2**16 intervals). An
    interval holds an event when the event function changes sign across it, or when
    its rates at the two ends show an extremum in between that reaches the value. A
    signal that crosses the value and crosses back inside one sampling interval, with
    no such extremum visible in the rates at its ends (a double crossing, or a touch
    between two kinks), is not seen: refine the output grid if the dynamics can do
    that. Runs with stop conditions are integrated in chunks of sampling intervals —
    one interval first, then four times longer each, but ending at the first sample
    past the point where an event function would reach its value, extrapolated from the
    chunk before — and end in the first chunk that holds an event: nothing is integrated
    past the end of that chunk. A run without stop conditions is integrated in one CVODES call (a guard
    there is an error, found afterwards). A chunk that CVODES cannot integrate (a model
    blowing up after the event, with a sampling interval, span / 64, longer than the
    time from the event to the blow-up) costs that failure (up to ``max_steps`` steps),
    then is walked interval by interval, and the part of the failing interval CVODES
    reaches is searched before the run fails.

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
    opts = Options.of(rtol, atol, max_steps, method)
    stops = (stop,) if isinstance(stop, Stop) else tuple(stop)
    law = ControlLaw(model, u)
    sys_ = system(model, law.key, law.law)
    x0v, s0_x0 = initial_state(model, x0, sys_.names)
    pv = parameters(model, p)
    s0, s1, points = span_of(model, span, grid, s0_x0)
    run = Run(model, sys_, sys_.post(model, stops), opts, pv, law,
               np.array([s.value for s in stops], dtype=float))
    n = None if points is not None else int(grid)
    if stops:
        return run.progressive(x0v, s0, s1, points, n)
    return run.whole(x0v, s0, s1, points, n)


# --------------------------------------------------------------------------- the run
class Run(Detection, Recovery):
    """One call of :func:`simulate`: the output grid, its chunks and sweeps, and the result; the
    event search (:class:`Detection`) and the failure recovery (:class:`Recovery`) are its mixins."""

    def __init__(self, model: Model, sys_: System, post: Post, opts: Options, p: np.ndarray,
                 law: ControlLaw, values: np.ndarray):
        self.model, self.system, self.post, self.opts = model, sys_, post, opts
        self.p, self.law, self.values = p, law, values
        self.pext = np.empty(p.size + 2)
        self.pext[:p.size] = p
        self.stats = {"integrator_calls": 0, "steps": 0, "rhs_evaluations": 0, "event_probes": 0, "failed_calls": 0}

    # -- the two ways of running ------------------------------------------------------
    def whole(self, x0, s0: float, s1: float, points, n) -> Trajectory:
        """A run without stop conditions: one CVODES call over the span, then the screen."""
        samples = self.integrate(x0, s0, s1, points, n)
        if not samples.flagged:
            return self.trajectory(samples, None)
        hit = self.first_event(samples)
        if hit is None and samples.failure is not None:
            hit = self.failed(samples)
        if hit is None:
            return self.trajectory(samples, None)
        return self.finish(samples, hit, x0, s0, points, n)

    def progressive(self, x0, s0: float, s1: float, points, n) -> Trajectory:
        """A run with stop conditions: chunk by chunk, up to the chunk holding the first event.

        Chunks are runs of consecutive sampling intervals of the grid that :meth:`integrate`
        would use: the first one interval long, each next one ``CHUNK_GROWTH`` times as
        long as the one before, but ending at the first sample past the point where an
        event function would reach its value, extrapolated from the chunk before
        (:meth:`_next_length`). Each chunk is integrated by one CVODES call from the state
        where the last one ended and screened; the first chunk whose screen finds an
        interval that may hold an event is searched (:meth:`first_event`), and the run ends
        there if one fires. A chunk needing more than ``STEPS_PER_SAMPLE`` CVODES steps per
        sampling interval (beyond ``START_STEPS``) is integrated again with its intervals
        split (about one sample per two steps), and the next chunk is as dense as the last
        one needed. A chunk CVODES fails on is walked interval by interval (:meth:`_walk`)
        and, if that fails too, the part of the failing interval CVODES reaches is searched
        (:meth:`failed`).
        """
        S, U, out, taus, key = self._grid(s0, s1, points, n, DETECTION_INTERVALS)
        is_out = np.zeros(S.size, dtype=bool)
        is_out[out] = True
        last, width = S.size - 1, (s1 - s0) / DETECTION_INTERVALS
        f_max = max(1, 2 ** int(math.floor(math.log2(max(1, MAX_DETECTION_INTERVALS // last)))))
        parts: list[Samples] = []
        k, x, length, f = 0, x0, 1, 1
        while k < last:
            j = int(np.searchsorted(S, S[k] + (length - 1e-9) * width))
            j = min(last, max(k + 1, j))
            try:
                part = self._chunk(x, S, U, is_out, taus, key, k, j, f,
                                   lambda steps: self._density(steps, j - k, f_max) > f)
            except RuntimeError as err:
                Sc, Uc, outs, _, _ = self._chunk_grid(S, U, is_out, taus, key, k, j, f)
                part = self._walk(cvodes_flag(err), x, Sc, Uc, outs)
                hit = self.first_event(part)
                if hit is None and part.failure is not None:
                    hit = self.failed(joined(parts + [part]))
                if hit is not None:
                    return self.finish(joined(parts + [part]), hit, x0, s0, points, n)
                parts.append(part)
                x, k = part.X[:, -1], j
                continue
            need = self._density(part.steps, j - k, f_max)
            if need > f:
                f = need
                continue                                     # this chunk again, sampled finer
            f = need                                         # the next chunk as dense as this one needs
            if part.flagged:
                hit = self.first_event(part)
                if hit is not None:
                    return self.finish(joined(parts + [part]), hit, x0, s0, points, n)
            parts.append(part)
            x, k = part.X[:, -1], j
            length = self._next_length(CHUNK_GROWTH * length, part, width)
        return self.trajectory(joined(parts), None)

    @staticmethod
    def _density(steps: int, intervals: int, f_max: int) -> int:
        """How many parts each of a chunk's ``intervals`` sampling intervals needs: 1, or about one
        sample per two CVODES steps (a power of two up to ``f_max``) when the chunk took more than
        ``STEPS_PER_SAMPLE`` steps per interval beyond the ``START_STEPS`` of a CVODES start."""
        if steps <= STEPS_PER_SAMPLE * intervals + START_STEPS:
            return 1
        return int(min(f_max, 2 ** math.ceil(math.log2((steps - START_STEPS) / (2 * intervals)))))

    def _next_length(self, length: int, part: Samples, width: float) -> int:
        """The next chunk's length in sampling intervals: ``length``, but ending at the first
        sampling point past the nearest point where an event function would reach its value,
        extrapolated from the chunk just done: its value and rate at the end, and the change
        of the rate over the chunk (a parabola; a straight line when it bends away)."""
        ne, D = self.post.ne, part.D
        span = part.S[-1] - part.S[0]
        horizon = length * width
        for j, sign in self.post.pairs:
            g, rate, rate0 = sign * D[j, -1], sign * D[ne + j, -1], sign * D[ne + j, 0]
            if not g > 0:
                continue
            curve = (rate - rate0) / span if span > 0 else 0.0
            reach = first_zero(g, rate, curve)
            if reach < horizon:
                length = min(length, int(math.ceil(reach / width)))
        return max(1, length)

    def finish(self, samples: Samples, hit: Hit, x0, s0: float, points, n) -> Trajectory:
        """The result of a run ended by ``hit`` (a stop; a guard raises :class:`GuardViolation`)."""
        if hit.event.kind == "guard":
            self.guard_reached(samples, hit)
        if points is not None:
            return self.trajectory(samples.ending_at(hit.s, hit.x), hit)
        breaks = self.law.breaks
        if n == 2 and (breaks is None or not np.any((breaks > s0) & (breaks < hit.s))):
            S = np.array([s0, hit.s])
            return self.trajectory(Samples(S, np.column_stack([x0, hit.x]), self.law.on(S), np.arange(2)), hit)
        again = self.integrate(x0, s0, hit.s, None, n, plain=True)
        if again.failure is not None:
            self.failed(again, search=False)
        again.X[:, -1] = hit.x
        return self.trajectory(again, hit)

    # -- integration -----------------------------------------------------------------
    def _grid(self, s0: float, s1: float, points, n, intervals: int):
        """The sampling grid of a run: ``(S, U, out, taus, key)`` — points, controls on each
        interval, output positions, the τ pattern and its cache key (None if not cached)."""
        length = s1 - s0
        breaks = self.law.breaks
        inner = breaks[(breaks > s0) & (breaks < s1)] if breaks is not None else None
        if points is None and (inner is None or inner.size == 0):
            taus, out, _, arr = self.system.patterns.pattern(n, intervals)
            S = s0 + arr * length
            key = (n, intervals)
        else:
            inner = np.zeros(0) if inner is None else inner
            fixed = np.concatenate([np.linspace(s0, s1, n) if points is None else points, inner])
            taus, out = merged(tuple(((fixed - s0) / length).tolist()), intervals)
            S = s0 + np.asarray(taus) * length
            S[np.searchsorted(taus, (fixed - s0) / length)] = fixed      # the given values, exactly
            out = out[:fixed.size - inner.size]
            key = None
        S[0], S[-1] = s0, s1
        return S, self.law.on(S), out, taus, key

    def _call(self, F: Buffered, x, s0: float, length: float, U) -> tuple[np.ndarray, int]:
        """Integrate with ``F`` from ``x`` at ``s0`` over ``length``, controls ``U`` per interval:
        the states and the number of steps (counted in the run's statistics)."""
        self.pext[-2], self.pext[-1] = s0, length
        U_in = np.concatenate([U[:, :1], U], axis=1) if U.shape[0] else ()
        return self._counted(F.counted, x, (), self.pext, U_in)

    def _counted(self, integrate, *args):
        """``integrate(*args) -> (X, steps, evaluations)`` with the call counted in the stats;
        returns ``(X, steps)``; a CVODES failure (RuntimeError) is counted and re-raised."""
        try:
            X, steps, evaluations = integrate(*args)
        except RuntimeError:
            self.stats["failed_calls"] += 1
            raise
        self.stats["integrator_calls"] += 1
        self.stats["steps"] += steps
        self.stats["rhs_evaluations"] += evaluations
        return X, steps

    def integrate(self, x0, s0: float, s1: float, points, n, intervals: int = DETECTION_INTERVALS,
                  plain: bool = False) -> Samples:
        """Integrate from ``(s0, x0)`` to ``s1``, outputs at ``points`` (or ``n`` even ones).

        The integrator also samples the run at ``intervals`` even intervals (for event
        detection; none with ``plain``) and at the break points of piecewise-constant
        controls; with many CVODES steps per sampling interval it samples finer.
        """
        S, U, out, taus, key = self._grid(s0, s1, points, n, 1 if plain else intervals)
        if plain:
            F = self.system.integrator(taus, self.opts)
            try:
                X, steps = self._call(F, x0, s0, s1 - s0, U)
            except RuntimeError as err:
                return self._walk(cvodes_flag(err), x0, S, U, out)
            return Samples(S, X, U, out, steps=steps)

        def refine(steps):                                  # fast dynamics: sample finer, skip the screen
            return bool(self.post.events) and steps > STEPS_PER_SAMPLE * (S.size - 1) and S.size - 1 < finer(steps)

        try:
            samples = self._sweep(taus, self.system.patterns.pattern(*key)[2] if key else tuple(out.tolist()), x0, S, U,
                                  out, True, key, refine)
        except RuntimeError as err:
            return self._walk(cvodes_flag(err), x0, S, U, out)
        if samples.block is None:
            return self.integrate(x0, s0, s1, points, n, finer(samples.steps))
        return samples

    def _sweep(self, taus: tuple, out_key: tuple, x, S, U, out, first: bool, key=None,
               check=None) -> Samples:
        """Integrate over the samples ``S`` and screen them (:class:`~aerotraj.simulate._compiled.Sweep`);
        raises RuntimeError when CVODES fails. ``key`` names a cached pattern ``(taus, out_key)``;
        ``check(steps)`` true skips the screen (the samples are to be refined)."""
        breaks = self.law.breaks is not None
        sweep = self.system.sweep(taus, out_key, self.opts, self.post, breaks, key)
        self.pext[-2], self.pext[-1] = S[0], S[-1] - S[0]
        nu = U.shape[0]
        X, steps = self._counted(sweep.integrate, x, self.pext, np.concatenate([U[:, :1], U], axis=1) if nu else ())
        if check is not None and check(steps):
            return Samples(S, X, U, out, steps=steps)
        flags, block, D = sweep.evaluate(X, np.concatenate([U, U[:, -1:]], axis=1) if nu else (), self.p, S,
                                         self.values, U if nu else ())
        flagged = bool(flags[0, 0] > 0 or (first and flags[1, 0] > 0))
        return Samples(S, X, U, out, block=block, steps=steps, flagged=flagged, D=D)

    def _chunk_grid(self, S, U, is_out, taus, key, k: int, j: int, f: int):
        """``(S, U, out)`` of the chunk ``k .. j`` of the grid, intervals split in ``f``, and its τ pattern."""
        rel, outs, own = self.system.patterns.chunk(key, taus, is_out, k, j, f)
        if f == 1:
            Sc = S[k:j + 1].copy()
            Uc = U[:, k:j]
        else:
            Sc = S[k] + np.asarray(rel) * (S[j] - S[k])
            Sc[own] = S[k:j + 1]                                  # the grid's own points, exactly
            Uc = np.repeat(U[:, k:j], f, axis=1)
        return Sc, Uc, np.asarray(outs, dtype=int), rel, outs

    def _chunk(self, x, S, U, is_out, taus, key, k: int, j: int, f: int, check=None) -> Samples:
        """Integrate the chunk ``k .. j`` of the grid from ``x`` and screen it unless ``check(steps)``
        (raises RuntimeError on failure)."""
        Sc, Uc, outs, rel, out_key = self._chunk_grid(S, U, is_out, taus, key, k, j, f)
        return self._sweep(rel, out_key, x, Sc, Uc, outs, k == 0, None if key is None else (key, k, j, f), check)

    def evaluate(self, samples: Samples, columns=None) -> np.ndarray:
        """Controls, outputs, events and rates at the points (or the given columns)."""
        cols = slice(None) if columns is None else columns
        return self.post(samples.X[:, cols], samples.at_points()[:, cols], self.p, samples.S[cols], self.values)

    def _at(self, x, u, s) -> np.ndarray:
        """:meth:`evaluate` at one point, a column."""
        return self.post(x[:, None], np.reshape(u, (-1, 1)), self.p, np.array([s]), self.values)

    # -- result --------------------------------------------------------------------------
    def trajectory(self, samples: Samples, hit: Hit | None, partial: bool = False) -> Trajectory:
        """The trajectory at the output points of ``samples``."""
        names, out, post = self.system.names, samples.out, self.post
        block = samples.block
        if block is None or block.base is not None or not block.flags.writeable:   # a fresh array, or a copy
            block = np.concatenate([samples.X[:, out], self.evaluate(samples, out)[:post.nu + post.ny]]
                                   if block is None else [block])
        if not partial and not np.isfinite(block).all():
            self._check_finite(samples, block)
        stop = None if hit is None else {"name": hit.event.stop.name, "signal": hit.event.stop.signal,
                                         "value": hit.event.stop.value, "direction": hit.event.stop.direction,
                                         "s": hit.s}
        meta = {"model": names.model, "solver": "cvodes", "method": self.opts.method, "rtol": self.opts.rtol,
                "atol": self.opts.atol, "stop": stop, "parameters": dict(zip(names.parameters, self.p.tolist())),
                "stats": dict(self.stats)}
        return assemble(names, samples.S[out], block, meta,
                           None if partial or samples.S.size < 2 else self._interpolant(samples))

    def _check_finite(self, samples: Samples, block) -> None:
        """Raise :class:`SimulationError` at the first output point with a state or output not finite."""
        nx, nu = self.system.nx, self.post.nu
        checked = np.concatenate([block[:nx], block[nx + nu:]])
        bad = ~np.all(np.isfinite(checked), axis=0)
        if not bad.any():                                   # only a control (a feedback law) is not finite
            return
        i = int(np.argmax(bad))
        names = self.model.state_names + self.model.output_names
        which = [n for n, v in zip(names, checked[:, i]) if not np.isfinite(v)]
        s = float(samples.S[samples.out[i]])
        head = samples.before(s)
        raise SimulationError(f"simulate: {', '.join(which)} not finite at {self.model.independent.name} = "
                              f"{s:.10g} (model {self.model.name!r}); the run up to there is in error.trajectory",
                              self.trajectory(head, None, partial=True) if head.out.size else None, s)

    def _interpolant(self, samples: Samples):
        """Values between samples, integrated from the sample before (CVODES accuracy)."""
        S, X, U = samples.S, samples.X, samples.U
        names = self.system.names.signals

        def interpolant(s):
            k = int(np.clip(np.searchsorted(S, s, side="right") - 1, 0, S.size - 2))
            x = X[:, k] if s == S[k] else self.system.advance(X[:, k], U[:, k], self.p, S[k], s - S[k], self.opts)
            u_act, y, _, _ = self.post.split(self._at(x, U[:, k], s))
            return dict(zip(names, np.concatenate([x, u_act[:, 0], y[:, 0]]).tolist()))

        return interpolant
