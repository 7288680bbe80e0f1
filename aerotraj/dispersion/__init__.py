"""Monte Carlo dispersion of a launch: where do the arrows land when the launch scatters?

A study (:class:`Dispersion`) is a nominal launch — aimed at the target with the bow
elevation of :mod:`aerotraj.launch` (:meth:`PlanarLaunch.aimed`, :meth:`SpatialLaunch.aimed`)
— and distributions of the deviations of its variables (:class:`Normal`, :class:`Uniform`,
:class:`Samples`): launch speed, elevation, azimuth, wind components, the constants K0…K4
of 7.3.33 and the mass. Every sample is flown with the same model as every other use
(7.3.35 in the vertical plane, or the 6-DOF arrow for azimuth, crosswind and crossrange;
in the range domain, 7.3.37, so each flight ends at the target plane) by the compiled batch engine
(:class:`aerotraj.simulate.BatchEngine`), checked against CVODES; the work runs in
chunks in this process or on Dask workers, reproducible from the seed however it is
split. The result (:class:`DispersionResult`) holds each sample's impact height,
crossrange, time of flight, speed and angle at the target plane, with summaries, the
impact ellipse and the probability of hitting a target circle (its figure:
:func:`aerotraj.plotting.dispersion_figure`); :meth:`Dispersion.linear`
is the linear-covariance estimate from the exact sensitivities beside it.

Example::

    from aerotraj.dispersion import Dispersion, Normal, PlanarLaunch
    launch = PlanarLaunch.aimed(300.0)                      # 100 yd [ft]
    study = Dispersion(launch, {"speed": Normal(3.0), "elevation": Normal(math.radians(0.1))},
                       samples=10_000, seed=1)
    result = study.run()
    result.summary("height"), result.hit_probability(0.5), study.linear().sd("height")
"""

from .distributions import BLOCK, Distribution, Normal, Samples, Uniform, draw
from .launches import UNITS, VARIABLES, DispersionError, Launch, PlanarLaunch, SpatialLaunch
from .statistics import ellipse, hit_fraction, summary
from .study import CHUNK, Dispersion, DispersionResult, LinearEstimate

__all__ = ["Dispersion", "DispersionResult", "LinearEstimate", "Launch", "PlanarLaunch", "SpatialLaunch",
           "Distribution", "Normal", "Uniform", "Samples",
           "DispersionError", "VARIABLES", "UNITS", "BLOCK", "CHUNK", "draw", "summary", "ellipse", "hit_fraction"]
