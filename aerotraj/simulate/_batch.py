"""Many flights at once: the compiled flow as a CasADi Function, and lockstep batches."""

from __future__ import annotations

import os
import casadi as ca
import numpy as np

from ..model import Model, ModelInputError
from ._compiled import Buffered, system
from ._options import Options
from ._errors import GuardViolation, SimulationError, cvodes_flag
from ._inputs import batch_parameters, batch_states, span_of

__all__ = ["flow_function", "simulate_batch"]


def flow_function(model: Model, *, rtol: float = 1e-10, atol: float = 1e-10, max_steps: int = 100_000,
                  method: str = "adams") -> ca.Function:
    """The compiled flow of ``model``: ``(x0, u, p, s0, h) -> x(s0 + h)`` with CVODES.

    The cached integrator :func:`~aerotraj.simulate.simulate` uses, as a CasADi
    Function: differentiable (CVODES sensitivities) and mappable
    (``flow_function(m).map(n, "thread", 2)`` runs n flights, each with its own error
    control). The controls ``u`` are held constant over the step.

    Parameters
    ----------
    model : Model
        The model (open loop: its controls are the ``u`` input).
    rtol, atol : float
        CVODES tolerances.
    max_steps : int
        Maximum CVODES steps.
    method : {"adams", "bdf"}
        Linear multistep method.
    """
    return system(model, "open", None).flow(Options(rtol, atol, max_steps, method))


def simulate_batch(model: Model, x0, *, p=None, span, rtol: float = 1e-10, atol: float = 1e-10,
                   max_steps: int = 100_000, method: str = "adams", threads: int | None = None
                   ) -> dict[str, np.ndarray]:
    """Integrate many flights of one model over a common span, in lockstep, in one CVODES run.

    For dispersion studies of models without controls — the arrow of Example 7.3.4 with
    scattered launch speed and angle, integrated in range (7.3.37) to a fixed distance.
    The flights are split into one group per thread; each group's states are stacked
    into one ODE (its right-hand side expanded into a single SX function) integrated by
    one CVODES call (Adams with functional iteration; BDF with Newton and a sparse
    block-diagonal Jacobian), and the groups run in parallel. The cost per flight is
    little more than its right-hand side. CVODES controls the root-mean-square of the
    local errors over a group: flights of similar behaviour are each as accurate as
    alone at the same tolerances, but an outlier may be less accurate — check it with
    :func:`~aerotraj.simulate.simulate`. Guards are checked at the start and the end of
    every flight. The integrator is built once per model, batch size, thread count and
    options (about 0.1 ms per flight) and cached.

    Parameters
    ----------
    model : Model
        A model without controls.
    x0 : mapping of str to array_like, or array_like (n, nx)
        Initial states: by name, each a scalar (shared) or an array over the n flights,
        or a table with one row per flight and the states in model order. A mapping
        may also name the independent variable (its start value, one number), as
        ``simulate`` accepts: ``{**ARROW_7_3_4.initial_state(), "t": 0.0}`` for the
        range-domain arrow.
    p : mapping of str to float or array_like (n,), optional
        Parameters, shared (scalar) or per flight; the defaults for the rest.
    span : float or (float, float)
        Final value of the independent variable (or ``(s0, s_end)``), the same for all.
    rtol, atol, max_steps, method
        As for :func:`~aerotraj.simulate.simulate`.
    threads : int, optional
        Parallel groups (default: the number of CPUs).

    Returns
    -------
    dict of str to ndarray (n,)
        Final states and outputs by name.

    Raises
    ------
    ModelInputError
        Malformed input (naming the argument) or a model with controls.
    GuardViolation
        A flight violates a guard of the model at the start or the end.
    SimulationError
        CVODES failed (one failing flight fails the batch: find it with ``simulate``).
    """
    if model.nu:
        raise ModelInputError(f"simulate_batch: model {model.name!r} has controls {list(model.control_names)}; "
                              f"batches are for models without controls (use simulate per flight)")
    opts = Options(rtol, atol, max_steps, method)
    X0, s0_x0 = batch_states(model, x0)
    n = X0.shape[1]
    P = batch_parameters(model, p, n)
    s0, s1, _ = span_of(model, span, 2, s0_x0)
    sys_ = system(model, "open", None)
    check = sys_.cached(("batch_out", n), lambda: ca.Function(
        "batch_out", [model.x, model.p, model.s], [ca.densify(ca.vertcat(model.y, *[g.expr for g in model.guards]))]
    ).map(n, [False, False, True], [False]))

    def checked(X, s, where):
        vals = np.asarray(check(X, P, s)).reshape(-1, n)
        bad = np.argwhere(~(vals[len(model.outputs):] > 0))
        if bad.size:
            i, k = bad[0]
            raise GuardViolation(f"simulate_batch: flight {k} of model {model.name!r} at the {where}: "
                                 f"{model.guards[i].message}", None, s, model.guards[i].name)
        return vals[:len(model.outputs)]

    checked(X0, s0, "start")
    groups = max(1, min(int(threads or os.cpu_count() or 1), n))
    size = -(-n // groups)                                   # flights per group; the last padded
    F = sys_.cached(("batch", size, groups, opts), lambda: _lockstep(model, size, groups, opts))
    pad = size * groups - n
    X0g = np.concatenate([X0, np.repeat(X0[:, -1:], pad, axis=1)], axis=1).reshape(model.nx * size, groups, order="F")
    Pg = np.concatenate([P, np.repeat(P[:, -1:], pad, axis=1)], axis=1).reshape(model.np * size, groups, order="F")
    try:
        XF = F(X0g, (), np.vstack([Pg, np.full((1, groups), s0), np.full((1, groups), s1 - s0)]))
    except RuntimeError as err:
        raise SimulationError(f"simulate_batch: CVODES ({method}) failed with {cvodes_flag(err)} for the batch "
                              f"of {n} flights of model {model.name!r}; run the suspect flights with simulate() "
                              f"to see where and why") from None
    XF = XF.reshape(model.nx, size * groups, order="F")[:, :n]
    Y = checked(XF, s1, "end")
    return {**dict(zip(model.state_names, XF)), **dict(zip(model.output_names, Y))}


def _lockstep(model: Model, size: int, groups: int, opts: Options) -> Buffered:
    """CVODES for ``size`` stacked copies of the model (time-scaled to τ ∈ [0, 1]), mapped
    over ``groups`` threads: ``(x0 (nx·size, groups), [p (np·size); s0; L] per group) -> x``."""
    X, P = ca.SX.sym("X", model.nx, size), ca.SX.sym("P", model.np, size)
    s0, length = ca.SX.sym("s0"), ca.SX.sym("span")
    f = ca.Function("f", [model.x, model.p], [model.rhs]).map(size)
    dae = {"x": ca.reshape(X, -1, 1), "p": ca.vertcat(ca.reshape(P, -1, 1), s0, length),
           "ode": length * ca.reshape(f(X, P), -1, 1)}
    extra = {"nonlinear_solver_iteration": "functional"} if opts.method == "adams" else {"linear_solver": "csparse"}
    F = ca.integrator("simulate_batch", "cvodes", dae, 0.0, [1.0], opts.cvodes(**extra))
    return Buffered(F.map(groups, "thread", groups) if groups > 1 else F)
