"""Simulation of any aerotraj model with CVODES, in time or in downrange distance.

:func:`simulate` integrates a :class:`~aerotraj.model.Model` ``dx/ds = f(x, u, p)`` with
CasADi's ``cvodes`` plugin (Adams by default: flights are not stiff) and returns a
:class:`~aerotraj.trajectory.Trajectory` of the states, controls and outputs. The
independent variable ``s`` is whatever the model says: time ``t`` [s], or downrange
``x_f`` [ft] for a model transformed by ``model.with_independent("x_f")`` (Phillips
7.3.37–7.3.39), where "stop at 300 ft" is simply the end of the span.

How a run works:

* the span ``[s0, s1]`` is mapped onto ``τ ∈ [0, 1]`` (``dx/dτ = (s1 − s0) f``), so one
  compiled integrator serves every span with the same relative output grid; integrators
  are built once per model, control law, grid pattern and options, cached, and called
  through CasADi's zero-copy buffers;
* one CVODES call integrates the whole grid; piecewise-constant controls enter as the
  integrator's control input, constant on each interval;
* stop conditions (:class:`Stop`) and the model's guards are detected on the samples —
  the output grid refined to at least 64 even intervals, and to about one sample per
  two CVODES steps when the dynamics are fast — and located on the integrator to its
  tolerance (:mod:`aerotraj.events`); with ``grid=n`` a stopped run is integrated again
  so that its ``n`` points span ``[s0, s_stop]``;
* when CVODES fails, the run is repeated interval by interval: an event before the
  failure ends the run as usual, otherwise :class:`SimulationError` keeps the part
  integrated (and a guard CVODES stalled at is reported as a :class:`GuardViolation`);
* the outputs (airspeed, angle of attack, height, ...) are evaluated on all points in one
  call; the trajectory's ``at()`` integrates from the sample before, so values between
  samples are as accurate as the samples.

:func:`simulate_batch` integrates many flights of one model over a common span in
lockstep (one CVODES run of the stacked states), for dispersion studies;
:func:`flow_function` is the compiled flow ``(x0, u, p, s0, h) -> x(s0 + h)`` as a
CasADi Function (differentiable, mappable).
"""

from ..events import Stop
from ._batch import flow_function, simulate_batch
from ._controls import PiecewiseConstant
from ._errors import GuardViolation, SimulationError
from ._run import simulate

__all__ = ["simulate", "simulate_batch", "flow_function", "Stop", "PiecewiseConstant",
           "SimulationError", "GuardViolation"]
