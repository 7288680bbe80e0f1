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
* the samples of a run are the output grid refined to at least 64 even intervals (and
  the break points of piecewise-constant controls, which enter as the integrator's
  control input, constant on each interval); a *sweep* over them is one CVODES call and
  one call of a compiled *screen* that evaluates the outputs at the output points and
  the event functions — stop conditions (:class:`Stop`) and the model's guards — with
  their rates at every sample, and counts the intervals that may hold an event. A run
  whose screen counts none costs those two calls and the assembly of its trajectory;
* without stop conditions the whole span is one sweep (sampled finer, about one sample
  per two CVODES steps, when the dynamics are fast); with stop conditions the span is
  swept in chunks — one sampling interval, then four times longer each, but no further
  than an extrapolation of the event functions says one may fire — and the run ends in
  the first chunk holding an event: nothing is integrated past the end of that chunk,
  so a span much longer than the flight costs little, and a model that blows up after
  the event (an arrow after landing) is not integrated into the blow-up unless one
  sampling interval (span / 64) already reaches it;
* an event is located on the integrator to its tolerance (:mod:`aerotraj.events`); with
  ``grid=n`` a stopped run is integrated again so that its ``n`` points span
  ``[s0, s_stop]`` (not needed for ``n = 2``);
* when CVODES fails, the run (or chunk) is repeated interval by interval: an event
  before the failure ends the run as usual, and the part of the failing interval CVODES
  reaches is searched for one too; otherwise :class:`SimulationError` keeps the part
  integrated (and a guard CVODES stalled at is reported as a :class:`GuardViolation`).
  CasADi's own warnings about such failures (a right-hand side returning inf) are off;
* the trajectory's ``at()`` integrates from the sample before, so values between samples
  are as accurate as the samples.

Detection has one blind spot, stated in :func:`simulate`: an event function that crosses
its value and crosses back within one sampling interval, with no extremum visible in
its rates at the interval's ends, is not seen.

:func:`simulate_batch` integrates many flights of one model over a common span in
lockstep (one CVODES run of the stacked states), for dispersion studies;
:class:`BatchEngine` is the fast one: the model's RK4 step compiled to C (cached on disk
across processes), at a step count chosen for a stated accuracy and checked against
CVODES on a sample; :func:`flow_function` is the compiled flow ``(x0, u, p, s0, h) -> x(s0 + h)`` as a
CasADi Function (differentiable, mappable); :func:`cvodes_options` is the one set of CVODES
options every integration in aerotraj uses (simulate, batches, the OCP re-simulations).
"""

from ..events import Stop
from ._batch import flow_function, simulate_batch
from ._controls import PiecewiseConstant
from ._engine import BatchEngine, EngineCheck
from ._native import CompilerUnavailable
from ._options import cvodes_options
from ._errors import GuardViolation, SimulationError
from ._run import simulate

__all__ = ["simulate", "simulate_batch", "flow_function", "BatchEngine", "EngineCheck", "Stop",
           "PiecewiseConstant", "SimulationError", "GuardViolation", "CompilerUnavailable", "cvodes_options"]
