"""Recovery from a CVODES failure: walk the run interval by interval, search the part of the
failing interval CVODES reaches for an event, find a guard it stalled at, or report how far it got."""

from __future__ import annotations

import numpy as np

from ._options import Options
from ._errors import GuardViolation, SimulationError, cvodes_flag, hint
from ._grid import DETECTION_INTERVALS, STEPS_PER_SAMPLE, finer
from ._samples import Failure, Hit, Samples

__all__ = ["Recovery", "REACH_STEPS"]

#: Steps allowed to each probe when searching how far into a failing interval CVODES gets, for
#: an event there (the failure itself is then measured with ``max_steps``).
REACH_STEPS = 5000


class Recovery:
    """The failure handling of a :class:`~aerotraj.simulate._run.Run` (a mixin: it uses the run's
    system, options, post-evaluation, event search and trajectory assembly)."""

    def _walk(self, flag: str, x0, S, U, out) -> Samples:
        """After a failure on the whole grid: integrate interval by interval, up to the failing
        one or to the first interval holding an event (the failure beyond it does not matter)."""
        self._check_initial_guards(self.post.split(self._at(x0, U[:, 0], S[0]))[2][:, 0], float(S[0]))
        xs = [x0]
        for k in range(S.size - 1):
            if S.size == 2:                                 # the one interval that just failed
                break
            try:
                piece = self._piece(xs[-1], U[:, k], S[k], S[k + 1])
            except RuntimeError as err:
                flag = cvodes_flag(err)
                break
            if self.post.events and self.first_event(piece) is not None:
                n = k + 1                                   # the samples so far, then the piece
                return Samples(np.concatenate([S[:n], piece.S[1:]]), np.column_stack(xs[:n] + [piece.X[:, 1:]]),
                                np.concatenate([U[:, :n], piece.U[:, 1:]], axis=1), out[out < n], walked=True)
            xs.append(piece.X[:, -1])
        else:                                               # the restarts got through after all
            return Samples(S, np.column_stack(xs), U, out, walked=True)
        n = len(xs)
        return Samples(S[:n], np.column_stack(xs), U[:, :n - 1], out[out < n],
                        Failure(flag, float(S[n - 1]), float(S[n]), U[:, n - 1]), walked=True)

    def _piece(self, x, u, a: float, b: float) -> Samples:
        """One interval of the walk, sampled finer if CVODES needed many steps on it."""
        F = self.system.integrator((0.0, 1.0), self.opts)        # outputs at both ends, as _call expects
        u = np.reshape(u, (-1, 1))
        X, steps = self._call(F, x, a, b - a, u)
        xb = X[:, -1]
        if not (self.post.events and steps > 2 * STEPS_PER_SAMPLE):
            return Samples(np.array([a, b]), np.column_stack([x, xb]), u, np.arange(2))
        taus = self.system.patterns.pattern(2, finer(steps))[0]
        S = a + np.asarray(taus) * (b - a)
        S[-1] = b
        U = np.repeat(u, S.size - 1, axis=1)
        X, _ = self._call(self.system.integrator(taus, self.opts), x, a, b - a, U)
        return Samples(S, X, U, np.arange(S.size))

    def failed(self, samples: Samples, search: bool = True) -> Hit:
        """For a run cut short by CVODES (no event before the failing interval): the first event
        in the part of the failing interval CVODES reaches (with ``search``), or raise — how
        far, what to try.

        How far CVODES gets is measured first with probes of at most ``REACH_STEPS`` steps:
        enough to find an event there, or a guard going to zero where CVODES stalls; only a
        plain failure is measured again with ``max_steps`` for its report.
        """
        fail = samples.failure
        x_k = samples.X[:, -1]
        quick = Options.of(self.opts.rtol, self.opts.atol, min(self.opts.max_steps, REACH_STEPS), self.opts.method)
        lo, x_lo = self._reach(x_k, fail, quick)
        if search and self.post.events and x_lo is not None:    # an event before the failure ends the run
            hit = self._search_reached(x_k, fail, lo)
            if hit is not None:
                return hit
        self._stalled(samples, lo, x_lo)
        if quick != self.opts:
            lo, x_lo = self._reach(x_k, fail, self.opts)
            self._stalled(samples, lo, x_lo)
        S, X, U = samples.S, samples.X, samples.U
        if x_lo is not None:
            S, X, U = np.append(S, fail.s_start + lo), np.column_stack([X, x_lo]), np.column_stack([U, fail.u])
        traj = self.trajectory(Samples(S, X, U, np.arange(S.size)), None, partial=True)
        s_reached, indep = float(S[-1]), self.model.independent
        raise SimulationError(
            f"simulate: CVODES ({self.opts.method}) failed with {fail.flag} at {indep.name} ≈ {s_reached:.10g} "
            f"{indep.unit} (model {self.model.name!r}): "
            f"{hint(fail.flag, self.opts.rtol, self.opts.atol, self.opts.max_steps)}. "
            f"The run up to there is in error.trajectory.", traj, s_reached)

    def _stalled(self, samples: Samples, lo: float, x_lo) -> None:
        """Raise :class:`GuardViolation` if a guard is going to zero where CVODES stalled (``lo``
        into the failing interval, state ``x_lo``; the last sample if None)."""
        fail = samples.failure
        S, X, U = samples.S, samples.X, samples.U
        if x_lo is not None:
            S, X, U = np.append(S, fail.s_start + lo), np.column_stack([X, x_lo]), np.column_stack([U, fail.u])
        s_reached, indep = float(S[-1]), self.model.independent
        _, _, e, r = self.post.split(self._at(X[:, -1], fail.u, s_reached))
        for j, event in enumerate(self.post.events):
            if event.kind == "guard" and e[j, 0] + r[j, 0] * (fail.s_end - s_reached) <= 0:
                raise GuardViolation(
                    f"model {self.model.name!r}: {event.message} (CVODES stalled at {indep.name} = "
                    f"{s_reached:.10g} {indep.unit} with guard {event.name!r} at {e[j, 0]:.3g}, going to zero)",
                    self.trajectory(Samples(S, X, U, np.arange(S.size)), None, partial=True), s_reached, event.name)

    def _reach(self, x, fail: Failure, opts: Options) -> tuple[float, np.ndarray | None]:
        """How far into the failing interval CVODES gets with ``opts`` from ``x`` (bisection, 16
        halvings): the length and the state there (None if not even the first half-width)."""
        lo, hi, x_lo = 0.0, fail.s_end - fail.s_start, None
        for _ in range(16):
            mid = 0.5 * (lo + hi)
            try:
                x_lo, lo = self.system.advance(x, fail.u, self.p, fail.s_start, mid, opts), mid
            except RuntimeError:
                self.stats["failed_calls"] += 1
                hi = mid
        return lo, x_lo

    def _search_reached(self, x, fail: Failure, reach: float) -> Hit | None:
        """The first event on ``[s_start, s_start + reach]`` of a failing interval, sampled at
        ``DETECTION_INTERVALS`` even intervals (None if none, or if CVODES fails there too)."""
        if not reach > 0:
            return None
        taus = self.system.patterns.pattern(2, DETECTION_INTERVALS)[0]
        S = fail.s_start + np.asarray(taus) * reach
        S[0] = fail.s_start
        U = np.repeat(np.reshape(fail.u, (-1, 1)), S.size - 1, axis=1)
        F = self.system.integrator(taus, self.opts)
        try:
            X, _ = self._call(F, x, fail.s_start, reach, U)
        except RuntimeError:
            return None
        return self.first_event(Samples(S, X, U, np.arange(S.size)))
