"""A Monte Carlo dispersion study of a launch, and its linear-covariance twin.

:class:`Dispersion` draws the deviations of the dispersed variables from a seed
(:mod:`.distributions`: bit-identical however the work is split), flies every sample
with the compiled batch engine (:class:`aerotraj.simulate.BatchEngine`: RK4 in the range
domain, its step count chosen for the stated tolerance on the impact height against
CVODES) in chunks — in this process or on Dask workers (:func:`aerotraj.parallel.map_chunks`)
— and checks the gathered batch against CVODES on a sample of its flights (spread over
the batch, and its highest and lowest impacts): a batch beyond the tolerance is an
error, never a result.

Bit-identical however the work is split: each sample's random numbers depend only on
the seed and its index, and each flight's arithmetic only on its own inputs (the
engine's lanes run the operations of one flight in a fixed order, IEEE without
contraction). Across machines this holds where the C math library's ``sin``/``cos``
agree (the same glibc, as on the workers of one cluster image).

:meth:`Dispersion.linear` is the linear-covariance estimate: the exact sensitivities
``J = ∂(impact)/∂(deviations)`` of the CVODES flight (CasADi AD of the same model and
the same input map) give the mean ``y(0) + J μ`` and covariance ``J Σ Jᵀ`` of the impact
results for deviations of means ``μ`` and covariance ``Σ`` (independent variables:
``Σ`` diagonal). It holds when the impact is close to linear over the spread; the
study shows both so a user sees when it suffices.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import casadi as ca
import numpy as np

from ..parallel import map_chunks
from ..simulate import BatchEngine, EngineCheck, GuardViolation, flow_function
from .distributions import Distribution, draw
from .launches import VARIABLES, DispersionError, Launch
from .statistics import ellipse, hit_fraction, summary

__all__ = ["Dispersion", "DispersionResult", "LinearEstimate", "CHUNK"]

#: Flights per chunk of work: ≥ 50 000 keeps 2 Dask workers ≥ 90 % busy (~10 ms overhead a chunk).
CHUNK = 50_000
#: The impact results of every sample.
RESULTS = ("height", "crossrange", "time", "speed", "angle")
_CODES = {name: i for i, name in enumerate(VARIABLES)}


@dataclass(frozen=True)
class _Task:
    launch: Launch
    distributions: dict
    seed: int
    start: int
    stop: int
    steps: int
    threads: int | None


#: The launches this process has flown, by their key: a Dask worker builds each model (and
#: loads its kernel) once, not once per chunk (the oldest dropped beyond ``RESIDENT``).
_RESIDENT: dict = {}
RESIDENT = 16


def _fly(task: _Task) -> dict:
    """One chunk: draw its samples' deviations, fly them, return impacts and deviations."""
    dev = draw(task.distributions, _CODES, task.seed, task.start, task.stop)
    launch = _RESIDENT.setdefault(task.launch.key, task.launch)
    while len(_RESIDENT) > RESIDENT:
        _RESIDENT.pop(next(iter(_RESIDENT)))
    X0, P = launch.inputs(dev, task.stop - task.start)
    engine = BatchEngine(launch.model, task.steps)
    final = engine.run(X0, p=dict(zip(launch.model.parameter_names, P.T)), span=launch.range, threads=task.threads)
    return {"impacts": launch.impacts(final), "deviations": dev}


@dataclass(frozen=True)
class LinearEstimate:
    """The linear-covariance estimate of the impact results.

    Attributes
    ----------
    names : tuple of str
        The results (rows of ``jacobian``).
    variables : tuple of str
        The dispersed variables (columns).
    nominal : dict of str to float
        Results of the nominal flight.
    jacobian : ndarray (len(names), len(variables))
        Exact sensitivities ``∂ result / ∂ deviation`` (CVODES forward sensitivities via AD).
    mean : dict of str to float
        ``nominal + J μ``.
    covariance : ndarray
        ``J Σ Jᵀ`` over ``names``.
    """

    names: tuple
    variables: tuple
    nominal: dict
    jacobian: np.ndarray
    mean: dict
    covariance: np.ndarray

    def sd(self, name: str) -> float:
        """Standard deviation of one result.

        Parameters
        ----------
        name : str
            One of :attr:`names`.
        """
        i = self.names.index(name)
        return float(math.sqrt(max(self.covariance[i, i], 0.0)))

    def impact_covariance(self) -> np.ndarray:
        """Covariance of (crossrange, height) [ft²]."""
        idx = [self.names.index("crossrange"), self.names.index("height")]
        return self.covariance[np.ix_(idx, idx)]


@dataclass(frozen=True)
class DispersionResult:
    """The samples of a Monte Carlo dispersion and their statistics.

    Attributes
    ----------
    launch : Launch
        The nominal launch.
    seed : int
        The seed (the same seed and distributions give bit-identical samples).
    samples : int
        Number of samples.
    impacts : dict of str to ndarray
        Per sample: ``height`` [ft], ``crossrange`` [ft], ``time`` [s], ``speed`` [ft/s],
        ``angle`` [rad] at the target plane.
    deviations : dict of str to ndarray
        The drawn deviation of each dispersed variable per sample.
    steps : int
        RK4 steps of the engine.
    check : EngineCheck
        The batch against CVODES on a sample of its flights.
    """

    launch: Launch
    seed: int
    samples: int
    impacts: dict = field(repr=False)
    deviations: dict = field(repr=False)
    steps: int = 0
    check: EngineCheck | None = None

    def summary(self, name: str) -> dict[str, float]:
        """Mean, sd, 5th, 50th and 95th percentiles of one impact result.

        Parameters
        ----------
        name : str
            ``height``, ``crossrange``, ``time``, ``speed`` or ``angle``.
        """
        if name not in self.impacts:
            raise KeyError(f"unknown result {name!r}; known: {', '.join(self.impacts)}")
        return summary(self.impacts[name])

    def covariance(self) -> np.ndarray:
        """Sample covariance of the impact point (crossrange, height) [ft²]."""
        return np.cov(np.vstack([self.impacts["crossrange"], self.impacts["height"]]))

    def ellipse(self, probability: float = 0.95) -> dict:
        """The impact ellipse of :meth:`covariance` (see :func:`statistics.ellipse`), centred at the mean.

        Parameters
        ----------
        probability : float
            Enclosed probability of a normal scatter.
        """
        out = ellipse(self.covariance(), probability)
        out["center"] = (float(np.mean(self.impacts["crossrange"])), float(np.mean(self.impacts["height"])))
        return out

    def hit_probability(self, radius: float) -> tuple[float, float]:
        """Fraction of samples inside a target circle centred on the aim point, and its standard error.

        Parameters
        ----------
        radius : float
            Radius of the target circle [ft].
        """
        return hit_fraction(self.impacts["crossrange"], self.impacts["height"], (0.0, self.launch.height), radius)


class Dispersion:
    """A Monte Carlo study: a nominal launch, dispersed variables, a sample count and a seed.

    Parameters
    ----------
    launch : Launch
        The nominal (aimed) launch (:class:`PlanarLaunch` or :class:`SpatialLaunch`).
    dispersions : dict of str to Normal, Uniform or Samples
        Deviation of each dispersed variable from its nominal value (names from
        :data:`VARIABLES` the launch's model has; units in :data:`UNITS`).
    samples : int
        Number of samples (at least 2: the statistics need a spread).
    seed : int
        Seed of the random streams (non-negative).
    tolerance : float
        Largest error of the impact height allowed against CVODES [ft].
    chunk : int
        Samples per chunk of work (bounds the memory of a chunk).
    """

    def __init__(self, launch: Launch, dispersions: dict, *, samples: int, seed: int = 0,
                 tolerance: float = 1e-6, chunk: int = CHUNK):
        for name, dist in dispersions.items():
            if name not in VARIABLES:
                raise DispersionError(f"dispersions: unknown variable {name!r}; known: {', '.join(VARIABLES)}")
            if name not in launch.variables:
                raise DispersionError(f"dispersions: {name!r} needs the 6-DOF projectile model (SpatialLaunch); "
                                      f"the planar model 7.3.35 flies in the vertical plane and disperses only "
                                      f"{', '.join(launch.variables)}")
            if not isinstance(dist, Distribution):
                raise DispersionError(f"dispersions[{name!r}]: give a Normal, Uniform or Samples, got {dist!r}")
        for what, val, low, why in (("samples", samples, 2, " (the statistics need a spread)"), ("seed", seed, 0, ""),
                                    ("chunk", chunk, 1, "")):
            if isinstance(val, bool) or not isinstance(val, (int, np.integer)) or val < low:
                raise DispersionError(f"{what} must be an integer ≥ {low}{why}, got {val!r}")
        if not (math.isfinite(tolerance) and tolerance > 0):
            raise DispersionError(f"tolerance must be a positive distance [ft], got {tolerance}")
        self.launch = launch
        self.dispersions = {k: dispersions[k] for k in VARIABLES if k in dispersions}    # fixed order
        self.samples, self.seed, self.tolerance, self.chunk = int(samples), int(seed), float(tolerance), int(chunk)

    # -- the engine at the stated accuracy ------------------------------------------------
    def flights(self, indices) -> tuple[np.ndarray, np.ndarray]:
        """Initial states and parameters ``(X0 (k, nx), P (k, np))`` of the samples at ``indices``.

        Regenerated from the seed: the same as in :meth:`run`, whatever its chunks.

        Parameters
        ----------
        indices : sequence of int
            Sample indices.
        """
        rows = [draw(self.dispersions, _CODES, self.seed, int(i), int(i) + 1) for i in indices]
        dev = {k: np.array([r[k][0] for r in rows]) for k in self.dispersions}
        return self.launch.inputs(dev, len(rows))

    def engine(self) -> BatchEngine:
        """The engine with the fewest RK4 steps meeting half the tolerance on the first samples."""
        X0, P = self.flights(range(min(8, self.samples)))
        model = self.launch.model
        return BatchEngine.for_tolerance(model, X0, p=dict(zip(model.parameter_names, P.T)), span=self.launch.range,
                                         tolerance={"h": self.tolerance})

    # -- Monte Carlo ----------------------------------------------------------------------------
    def run(self, *, workers: int | None = None, scheduler: str | None = None, threads: int | None = None,
            progress: Callable[[int, int], None] | None = None, steps: int | None = None) -> DispersionResult:
        """Fly every sample (in chunks, in this process or on Dask) and check the batch.

        Parameters
        ----------
        workers : int, optional
            A Dask ``LocalCluster`` of this many worker processes.
        scheduler : str, optional
            Address of an existing Dask scheduler.
        threads : int, optional
            Threads of the engine in each process (default: its CPU count; 1 on Dask
            workers started here, which are one process per core).
        progress : callable, optional
            ``progress(done, total)`` after each chunk.
        steps : int, optional
            RK4 steps (default: chosen for the tolerance by :meth:`engine`); the batch is
            checked against CVODES either way.

        Returns
        -------
        DispersionResult

        Raises
        ------
        SimulationError
            The batch misses the tolerance against CVODES.
        GuardViolation
            A sample leaves the model's domain (a near-vertical or stalled flight).
        """
        if threads is None and workers is not None:
            threads = 1
        try:
            steps = self.engine().steps if steps is None else steps
            tasks = [_Task(self.launch, self.dispersions, self.seed, a, min(a + self.chunk, self.samples), steps,
                           threads) for a in range(0, self.samples, self.chunk)]
            parts = map_chunks(_fly, tasks, workers=workers, scheduler=scheduler, progress=progress)
            impacts = {k: np.concatenate([p["impacts"][k] for p in parts]) for k in RESULTS}
            deviations = {k: np.concatenate([p["deviations"][k] for p in parts]) for k in self.dispersions}
            check = self._check(steps, impacts)
        except GuardViolation as err:
            raise self._in_flight_terms(err) from None
        return DispersionResult(self.launch, self.seed, self.samples, impacts, deviations, steps, check)

    def _in_flight_terms(self, err: GuardViolation) -> GuardViolation:
        """A sample that leaves the range-domain model, said as what happened to the arrow."""
        if not err.guard.startswith("monotonic_"):
            return err
        where = "" if err.s_reached is None else f" (it stopped advancing at {err.s_reached:.4g} ft)"
        spreads = ", ".join(self.dispersions) or "none"
        return GuardViolation(f"a sample does not reach the target plane at {self.launch.range:g} ft: its arrow "
                              f"flies backwards or stops advancing towards the target{where}; the spreads are "
                              f"too wide for this flight (dispersed: {spreads}); give smaller spreads",
                              err.trajectory, err.s_reached, err.guard)

    def _check(self, steps: int, impacts: dict) -> EngineCheck:
        h = impacts["height"]
        pick = np.unique(np.concatenate([np.linspace(0, self.samples - 1, min(6, self.samples)).astype(int),
                                         [int(np.argmin(h)), int(np.argmax(h))]]))
        X0, P = self.flights(pick)
        model = self.launch.model
        engine = BatchEngine(model, steps)
        result = {"h": h[pick]}
        check = engine.check(X0, p=dict(zip(model.parameter_names, P.T)), span=self.launch.range,
                             tolerance={"h": self.tolerance}, result=result, samples=len(pick))
        return EngineCheck(tuple(int(pick[i]) for i in check.flights), check.errors, check.tolerance)

    def trajectories(self, indices, points: int = 101) -> list:
        """The flights of the samples at ``indices`` to the target plane, by CVODES.

        Parameters
        ----------
        indices : sequence of int
            Sample indices.
        points : int
            Output points along the range.

        Returns
        -------
        list of Trajectory
            Range-domain trajectories (independent variable ``x_f`` [ft]).
        """
        from ..simulate import simulate

        X0, P = self.flights(indices)
        model = self.launch.model
        return [simulate(model, dict(zip(model.state_names, x)), p=dict(zip(model.parameter_names, p)),
                         span=self.launch.range, grid=points) for x, p in zip(X0, P)]

    # -- linear covariance ----------------------------------------------------------------------
    def linear(self) -> LinearEstimate:
        """The linear-covariance estimate from the exact sensitivities of the CVODES flight.

        Returns
        -------
        LinearEstimate
        """
        launch, model = self.launch, self.launch.model
        names = tuple(self.dispersions)
        d = ca.MX.sym("d", len(names))
        x0, p = launch.inputs_function(names)(d)
        flow = flow_function(model, rtol=1e-12, atol=1e-12)
        xf = flow(x0, ca.MX(0, 1), p, 0.0, launch.range)
        y = model.h(xf, ca.MX(0, 1), p, launch.range)
        signal = {**{k: xf[i] for i, k in enumerate(model.state_names)},
                  **{k: y[i] for i, k in enumerate(model.output_names)}}
        results = ("height", "crossrange", "time", "speed", "angle")
        expr = ca.vertcat(*[signal[launch.signals[k]] if k in launch.signals else ca.MX(0.0) for k in results])
        fn = ca.Function("linear", [d], [expr, ca.jacobian(expr, d)])
        y0, J = (np.asarray(v, dtype=float) for v in fn(np.zeros(len(names))))
        y0 = y0.reshape(-1)
        mu = np.array([self.dispersions[k].moments[0] for k in names])
        var = np.array([self.dispersions[k].moments[1] for k in names])
        cov = (J * var) @ J.T
        mean = y0 + J @ mu
        return LinearEstimate(results, names, dict(zip(results, map(float, y0))), J,
                              dict(zip(results, map(float, mean))), cov)
