"""Re-simulating piecewise-polynomial controls: one CVODES run per mesh interval.

A control polynomial of degree ``k`` on each mesh interval is simulated through a
transformation of the model: the polynomial's values at the interval's control points,
its start ``s_i`` and inverse length ``1 / h_i`` become the controls (constant on the
interval), and a clock state ``σ`` with ``dσ/ds = 1``, started at the span's start,
gives the local coordinate ``τ = (σ − s_i) / h_i`` without making the model depend on
``s`` explicitly. The original controls are outputs of the transformed model, so a
simulation reports them under their own names. The transformed model is built once per
problem, so CVODES is compiled once for all re-simulations.

Each interval is a run of its own, from the state the previous one ended in: CVODES
starts afresh at every mesh point, where the controls may jump or kink. A single run
across the mesh (piecewise-constant inputs, or the polynomials as a feedback law of
``s``) keeps CVODES's multistep history across a jump, and a jump too small to make it
reject a step spoils the accuracy: on the brachistochrone of ``tests/test_ocp_controls.py``
(jumps of 1.5e-7 rad) the states end 5e-8 off at rtol 1e-10, against 3e-9 — the
collocation's own error — with restarts, at the same cost.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..model import Guard, Model, Var
from ..trajectory import Trajectory
from .collocation import ControlScheme

__all__ = ["polynomial_control_model", "resimulate"]


def _fresh(name: str, taken: set) -> str:
    while name in taken:
        name += "_"
    taken.add(name)
    return name


def polynomial_control_model(model: Model, control: ControlScheme) -> Model:
    """``model`` with its controls replaced by the control polynomial of one mesh interval.

    Parameters
    ----------
    model : Model
        A model with controls.
    control : ControlScheme
        The control parametrisation (degree ``k``).

    Returns
    -------
    Model
        States: the model's, then the clock ``σ`` (the independent variable as a state).
        Controls: for each control ``c`` its values ``c__0 … c__k`` at the control points,
        then ``s__start`` and ``s__rate`` (the interval's start and inverse length).
        Outputs: the original controls (the polynomial at ``σ``), then the model's outputs.
    """
    taken = set(model.signal_names)
    indep = model.independent
    unit = indep.unit
    clock = ca.SX.sym(_fresh(f"{indep.name}__clock", taken))
    values = {c.name: [ca.SX.sym(_fresh(f"{c.name}__{j}", taken)) for j in range(control.degree + 1)]
              for c in model.controls}
    start, rate = ca.SX.sym(_fresh(f"{indep.name}__start", taken)), ca.SX.sym(_fresh(f"{indep.name}__rate", taken))
    tau = (clock - start) * rate
    nodes = control.nodes
    basis = []
    for j, nj in enumerate(nodes):
        term = ca.SX(1.0)
        for r, nr in enumerate(nodes):
            if r != j:
                term = term * (tau - nr) / (nj - nr)
        basis.append(term)
    u = ca.vertcat(*[sum(v * b for v, b in zip(values[c.name], basis)) for c in model.controls])
    exprs = ca.substitute([model.rhs, model.y] + [g.expr for g in model.guards], [model.u], [u])
    controls = [Var(str(v), c.unit, f"{c.name} at control point {j} of the interval")
                for c in model.controls for j, v in enumerate(values[c.name])]
    controls += [Var(str(start), unit, f"start of the mesh interval [{unit}]"),
                 Var(str(rate), f"1/{unit}" if unit else "", "inverse length of the mesh interval")]
    return Model(name=f"{model.name} (controls of degree {control.degree} on a mesh)",
                 states=(*model.states, Var(str(clock), unit, f"{indep.name} as a state (d/d{indep.name} = 1)")),
                 controls=tuple(controls), parameters=model.parameters,
                 x=ca.vertcat(model.x, clock),
                 u=ca.vertcat(*[v for c in model.controls for v in values[c.name]], start, rate),
                 p=model.p, s=model.s, independent=indep, rhs=ca.vertcat(exprs[0], ca.SX(1.0)),
                 outputs=(*model.controls, *model.outputs), y=ca.vertcat(u, exprs[1]),
                 guards=tuple(Guard(g.name, e, g.message) for g, e in zip(model.guards, exprs[2:])))


def resimulate(transformed: Model, model: Model, control: ControlScheme, x0, p, U, mesh, *, rtol: float,
               atol: float) -> Trajectory:
    """Simulate ``model`` under piecewise-polynomial controls, one run of ``transformed`` per interval.

    Parameters
    ----------
    transformed : Model
        :func:`polynomial_control_model` of ``model`` and ``control``.
    model : Model
        The original model.
    control : ControlScheme
        The control parametrisation.
    x0 : ndarray
        Initial state of ``model``.
    p : mapping
        Parameter values.
    U : ndarray, shape (nu, ncu)
        Control values at the control points.
    mesh : ndarray
        Mesh points in the independent variable (the span is ``mesh[0] … mesh[-1]``).
    rtol, atol : float
        CVODES tolerances.

    Returns
    -------
    Trajectory
        The states, controls and outputs of ``model`` at the mesh points (the controls
        of the interval starting there; at the end, of the last one). ``at(s)``
        integrates from the sample before ``s`` within its interval's run;
        ``meta["stats"]`` sums the runs' integrator statistics.
    """
    from ..simulate import simulate

    N = mesh.size - 1
    blocks = U[:, control.columns(N)]                                     # (nu, k+1, N)
    table = np.column_stack([blocks.reshape(-1, N).T, mesh[:-1], 1.0 / np.diff(mesh)])
    names = [*model.state_names, *model.control_names, *model.output_names]
    states = transformed.state_names
    x = np.append(x0, mesh[0])
    runs = []
    for i in range(N):
        run = simulate(transformed, x, p=p, u=table[i], span=(mesh[i], mesh[i + 1]), grid=2, rtol=rtol, atol=atol)
        runs.append(run)
        x = np.array([run[n][-1] for n in states])
    signals = {n: np.append([r[n][0] for r in runs], runs[-1][n][-1]) for n in names}
    variables = [model.independent, *model.states, *model.controls, *model.outputs]
    stats: dict = {}
    for r in runs:
        for key, val in r.meta.get("stats", {}).items():
            stats[key] = stats.get(key, 0) + val
    meta = {**runs[-1].meta, "stats": stats, "runs": N}

    def interpolant(s):
        i = int(np.clip(np.searchsorted(mesh, s, side="right") - 1, 0, N - 1))
        at = runs[i].at(min(max(s, mesh[i]), mesh[i + 1]))
        return {n: at[n] for n in names}

    return Trajectory(model.independent.name, mesh.copy(), signals, units={v.name: v.unit for v in variables},
                      descriptions={v.name: v.description for v in variables}, meta=meta, interpolant=interpolant)
