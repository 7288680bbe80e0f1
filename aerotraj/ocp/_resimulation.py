"""Re-simulating a collocation solution with CVODES, one fresh run per mesh interval.

On mesh interval ``i`` (start ``s_i``, length ``h_i``, local coordinate ``τ``) the
control is the interval's own polynomial ``u_i(τ)`` through its values at the control
points (a constant for ``control_degree=0``). The model ``dx/ds = f(x, u, p)`` is
autonomous (Phillips 7.3.1–7.3.9 and every model of :mod:`aerotraj.models`), so the
flow over the part ``[a, b]`` of the interval is, in the coordinate ``σ ∈ [0, 1]``
with ``τ = a + (b − a) σ``,

    dx/dσ = (b − a) h_i f(x, u_i(a + (b − a) σ), p),

one CasADi CVODES integrator (with the settings every simulation uses,
:func:`aerotraj.simulate.cvodes_options`) whose parameters are the interval's control values,
``h_i``, ``a``, ``b`` and the model parameters (:func:`interval_flow`). Every call is a
fresh CVODES run: it starts at the mesh point with the interval's own control and ends
exactly at the next one, whatever the control does there. The local defects of all
intervals are one mapped call, the open-loop simulation across the mesh one
``mapaccum`` call (:func:`local_defects`, :func:`open_loop`).

Why not :func:`aerotraj.simulate.simulate` with piecewise-constant inputs: a single
CVODES run across the mesh steps over the control jumps with the previous control
(CVODES integrates past an output time and interpolates back), and keeps its multistep
history across them: on Van der Pol with 160 intervals the re-simulated states ended
1.2e-4 off the collocation states while a restarted integration (scipy's DOP853 at
1e-13) puts the collocation states within 3e-10, and the local defects at 1e-12.
"""

from __future__ import annotations

from collections import OrderedDict

import casadi as ca
import numpy as np

from ..model import Model
from ..simulate import cvodes_options
from .collocation import ControlScheme

__all__ = ["interval_flow", "interval_parameters", "local_defects", "open_loop"]

#: The flows built so far, newest last: ``(id(model), control, rtol, atol) -> (model, flow)``
#: (the model is kept so that its id stays its own). Every solver of one statement — the
#: passes of a mesh refinement, the re-solves of a parametric study — shares one CVODES.
_FLOWS: OrderedDict = OrderedDict()
_FLOWS_KEPT = 32


def _lagrange_sx(nodes: np.ndarray, tau: ca.SX) -> list:
    """The Lagrange basis on ``nodes`` as SX expressions of ``tau``."""
    basis = []
    for j, nj in enumerate(nodes):
        term = ca.SX(1.0)
        for r, nr in enumerate(nodes):
            if r != j:
                term = term * (tau - nr) / (nj - nr)
        basis.append(term)
    return basis


def interval_flow(model: Model, control: ControlScheme, *, rtol: float, atol: float) -> ca.Function:
    """CVODES over part ``[a, b]`` of one mesh interval under the interval's control polynomial.

    Built once per model, control parametrisation and tolerances (the mesh is a parameter)
    and kept for the next caller.

    Parameters
    ----------
    model : Model
        An autonomous model ``dx/ds = f(x, u, p)``.
    control : ControlScheme
        The control parametrisation (degree ``k``).
    rtol, atol : float
        CVODES relative and absolute tolerances.

    Returns
    -------
    casadi.Function
        ``flow(x0, q) -> xf``: ``x0`` the state at ``τ = a``, ``q`` the column
        :func:`interval_parameters` builds (control values at the ``k + 1`` control
        points, ``h``, ``a``, ``b``, model parameters), ``xf`` the state at ``τ = b``.
    """
    key = (id(model), control, float(rtol), float(atol))
    if key in _FLOWS:
        _FLOWS.move_to_end(key)
        return _FLOWS[key][1]
    nu, k = model.nu, control.degree
    sigma = ca.SX.sym("sigma")
    values = ca.SX.sym("c", nu, k + 1)
    h, a, b = ca.SX.sym("h"), ca.SX.sym("a"), ca.SX.sym("b")
    tau = a + (b - a) * sigma
    basis = ca.vertcat(*_lagrange_sx(control.nodes, tau))
    u = ca.mtimes(values, basis) if nu else ca.SX(0, 1)
    rhs = ca.substitute(model.rhs, model.u, u) if nu else model.rhs
    q = ca.vertcat(ca.vec(values), h, a, b, model.p)
    dae = {"x": model.x, "p": q, "t": sigma, "ode": (b - a) * h * rhs}
    F = ca.integrator("interval_cvodes", "cvodes", dae, 0.0, 1.0, cvodes_options(rtol, atol))
    x0, qm = ca.MX.sym("x0", model.nx), ca.MX.sym("q", q.numel())
    flow = ca.Function("interval_flow", [x0, qm], [F(x0=x0, p=qm)["xf"]], ["x0", "q"], ["xf"])
    _FLOWS[key] = (model, flow)
    while len(_FLOWS) > _FLOWS_KEPT:
        _FLOWS.popitem(last=False)
    return flow


def interval_parameters(control: ControlScheme, U: np.ndarray, mesh: np.ndarray, p: np.ndarray,
                        a=0.0, b=1.0) -> np.ndarray:
    """The parameter columns of :func:`interval_flow` for every interval, shape ``(nq, N)``.

    Parameters
    ----------
    control : ControlScheme
        The control parametrisation.
    U : ndarray, shape (nu, ncu)
        Control values at the control points.
    mesh : ndarray, shape (N + 1,)
        Mesh points in the independent variable.
    p : ndarray
        Model parameter vector.
    a, b : float or ndarray
        Part of each interval to integrate over, in its local coordinate.
    """
    N = mesh.size - 1
    blocks = U[:, control.columns(N)]                                    # (nu, k+1, N)
    values = blocks.transpose(1, 0, 2).reshape(-1, N)                    # column-major vec of (nu, k+1)
    ones = np.ones(N)
    return np.vstack([values, np.diff(mesh), a * ones, b * ones, np.repeat(np.reshape(p, (-1, 1)), N, axis=1)])


def _call(fn, what: str, *args) -> np.ndarray:
    try:
        return np.asarray(fn(*args))
    except RuntimeError as err:
        raise RuntimeError(f"verify: CVODES failed during {what} ({str(err).splitlines()[-1]}); the solution "
                           f"may leave the model's domain between the collocation points: refine the mesh or "
                           f"check the model's guards") from None


def local_defects(flow: ca.Function, Z_mesh: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """CVODES from the collocation state at every mesh point to the next, minus the collocation state there.

    Parameters
    ----------
    flow : casadi.Function
        :func:`interval_flow`.
    Z_mesh : ndarray, shape (nx, N + 1)
        Collocation states at the mesh points.
    Q : ndarray, shape (nq, N)
        :func:`interval_parameters`.

    Returns
    -------
    ndarray, shape (nx, N)
        Signed defects ``x_sim(s_{i+1}) − x_i+1`` of every interval.
    """
    N = Q.shape[1]
    ends = _call(flow.map(N), "the local re-simulation of the intervals", Z_mesh[:, :-1], Q)
    return ends.reshape(Z_mesh.shape[0], N) - Z_mesh[:, 1:]


def open_loop(flow: ca.Function, x0: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """One simulation from ``x0`` across the mesh, CVODES restarted at every mesh point.

    Parameters
    ----------
    flow : casadi.Function
        :func:`interval_flow`.
    x0 : ndarray, shape (nx,)
        Initial state.
    Q : ndarray, shape (nq, N)
        :func:`interval_parameters`.

    Returns
    -------
    ndarray, shape (nx, N + 1)
        The simulated states at the mesh points.
    """
    N = Q.shape[1]
    X = _call(flow.mapaccum(N), "the open-loop simulation", x0, Q).reshape(len(x0), N)
    return np.column_stack([x0, X])
