"""Where the air changes between phases: the ground velocity carries across, not the air-relative one.

A model whose velocity states are relative to the air mass says so
(:attr:`~aerotraj.model.Model.air_velocity`, with the position states whose rates are the
velocity relative to the ground, :attr:`~aerotraj.model.Model.ground_position`; the
rigid-body models of 7.3.14, ``[ẋ_f, ẏ_f, ż_f] = R_be [u, v, w] + V_w``). Joining two such
phases whose winds differ keeps the position rates continuous (the body does not feel the
junction of two air masses): the air-relative velocity jumps by ``Δv = J⁻¹ (ṙ_a − ṙ_b)``,
with ``ṙ_a, ṙ_b`` the two models' position rates at the end point and ``J = ∂ṙ_b/∂v``
(``R_be``; the position rates are affine in the velocity, so the jump is exact). The winds
differ when the two position rates differ at the same state and parameters (parameters of
one name are one parameter), compared at a few random points.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..model import Model

__all__ = ["ground_velocity_jump"]

#: Random points at which two models' position rates are compared to tell whether the air differs.
SAMPLES = 3


def _rates(m: Model, x: ca.SX, p: ca.SX) -> ca.SX:
    """``m``'s position rates at the states ``x`` and parameters ``p`` (in ``m``'s order)."""
    rows = ca.vertcat(*[m.rhs[m.state_index(n)] for n in m.ground_position])
    return ca.substitute([rows], [m.x, m.p], [x, p])[0]


def _differ(diff: ca.Function, scale: ca.Function, n_x: int, n_p: int) -> bool:
    rng = np.random.default_rng(0)
    for _ in range(SAMPLES):
        x, p = rng.uniform(-1.0, 1.0, n_x), rng.uniform(0.5, 2.0, n_p)
        d, r = (np.abs(np.asarray(f(x, p))).max(initial=0.0) for f in (diff, scale))
        if d > 1e-12 * (1.0 + r):
            return True
    return False


def ground_velocity_jump(a: Model, b: Model, names, given) -> dict:
    """The jumps of the air-relative velocity that keep the ground velocity continuous (7.3.14).

    Parameters
    ----------
    a, b : Model
        The models of the phase before and after the junction.
    names : sequence of str
        The names the link joins; the jump applies only if every air-relative velocity
        state is among them.
    given : mapping
        The jumps the user stated: a stated jump of any air-relative velocity state is
        kept as stated and turns the automatic jump off.

    Returns
    -------
    dict
        ``{state: jump(end, parameters=None)}``: callables of the end point (a dict of
        ``a``'s states by name, SX or numbers), as the ``jump=`` of
        :meth:`~aerotraj.ocp.multiphase.MultiPhaseProblem.link`; the result is an
        expression of the models' parameter symbols, or of the numbers
        ``parameters`` (by name) when given. Empty when either model declares no
        air-relative velocity (or they declare different ones), when the winds agree,
        when the position rates depend on controls, or when the user stated a jump.
    """
    declared = bool(a.air_velocity) and (a.air_velocity, a.ground_position) == (b.air_velocity, b.ground_position)
    if not declared or any(n in given for n in a.air_velocity) or not all(n in names for n in a.air_velocity) \
            or not all(n in a.state_names for n in b.state_names):
        return {}
    if ca.depends_on(ca.vertcat(*[m.rhs[m.state_index(n)] for m in (a, b) for n in m.ground_position]),
                     ca.vertcat(a.u, b.u)):
        return {}
    pnames = list(dict.fromkeys(a.parameter_names + b.parameter_names))
    x, p = ca.SX.sym("x", a.nx), ca.SX.sym("p", len(pnames))
    xb = ca.vertcat(*[x[a.state_index(n)] for n in b.state_names])
    ra = _rates(a, x, ca.vertcat(*[p[pnames.index(n)] for n in a.parameter_names]))
    rb = _rates(b, xb, ca.vertcat(*[p[pnames.index(n)] for n in b.parameter_names]))
    if not _differ(ca.Function("d", [x, p], [ra - rb]), ca.Function("r", [x, p], [ra]), a.nx, len(pnames)):
        return {}
    v = ca.vertcat(*[x[a.state_index(n)] for n in a.air_velocity])
    J = ca.jacobian(rb, v)
    if ca.depends_on(J, v):
        return {}
    dv = ca.Function("dv", [x, p], [ca.solve(J, ra - rb)])
    symbols = {n: a.p[i] for i, n in enumerate(a.parameter_names)}
    symbols.update({n: b.p[i] for i, n in enumerate(b.parameter_names) if n not in symbols})

    def jump(k):
        def of(end, parameters=None):
            xe = ca.vertcat(*[end[n] for n in a.state_names])
            pe = [symbols[n] if parameters is None else parameters[n] for n in pnames]
            out = dv(xe, ca.vertcat(*pe) if pe else ca.SX(0, 1))[k]
            return out if isinstance(out, ca.SX) and not out.is_constant() else float(ca.evalf(out))
        return of

    return {n: jump(k) for k, n in enumerate(a.air_velocity)}
