"""Assemble a rigid-body :class:`~aerotraj.model.Model` from a force model, a mass model
and an attitude layout (Euler angles, quaternion, or longitudinal plane).

The layouts differ only in how attitude is carried and which states exist; Newton's
law (7.2.20/7.2.18/7.2.23), the position equations with wind (7.3.14), the implicit
acceleration solve and the standard outputs are written once here.
"""

from __future__ import annotations

from dataclasses import replace

import casadi as ca

from .. import rigid_body
from ..model import Guard, Model, Var, make_model
from ..aero.base import FlightState, ForceModel
from .flight import ACCELERATIONS, TIME, WIND, flight_state, in_unit_system, solve_accelerations
from .wind import Wind

__all__ = ["Layout", "assemble"]


class Layout:
    """How a model carries attitude and which states it has (subclass per attitude form)."""

    name: str
    #: True for the longitudinal plane (7.2.23, 7.3.24): no v, p, r, y_f, phi, psi.
    longitudinal: bool = False
    #: States in order, including the velocity, rate and position states.
    states: tuple[Var, ...]

    def R_be(self, sym) -> ca.SX:
        """Body → Earth direction cosines (7.3.12).

        Parameters
        ----------
        sym : mapping of str to casadi.SX
            The model's symbols by name (states, controls, parameters).
        """
        raise NotImplementedError

    def attitude_rates(self, sym) -> dict[str, ca.SX]:
        """Rates of the attitude states.

        Parameters
        ----------
        sym : mapping of str to casadi.SX
            The model's symbols by name (states, controls, parameters).
        """
        raise NotImplementedError

    def euler_angles(self, sym) -> dict[str, ca.SX]:
        """phi, theta, psi as expressions, for those not carried as states.

        Parameters
        ----------
        sym : mapping of str to casadi.SX
            The model's symbols by name (states, controls, parameters).
        """
        return {}

    def guards(self, sym) -> list[Guard]:
        """Where the attitude equations are singular.

        Parameters
        ----------
        sym : mapping of str to casadi.SX
            The model's symbols by name (states, controls, parameters).
        """
        return []

    def outputs(self, sym) -> list[tuple[Var, ca.SX]]:
        """Layout-specific outputs (e.g. Euler angles of a quaternion model).

        Parameters
        ----------
        sym : mapping of str to casadi.SX
            The model's symbols by name (states, controls, parameters).
        """
        return []


_ZERO_LATERAL = ("v", "p", "r", "y_f")


def assemble(name: str, layout: Layout, forces: ForceModel, mass, units: str = "english",
             wind: Wind | None = None) -> Model:
    """Build the model ``d/dt [states] = f(x, u, p)`` for a layout, force and mass model.

    Parameters
    ----------
    name : str
        Model name.
    layout : Layout
        Euler, quaternion or longitudinal attitude (see :mod:`aerotraj.models`).
    forces : ForceModel
        Body-axis force and moment model (thrust included).
    mass : ConstantMass or VariableMass
        Weight and inertia.
    units : {"english", "si"}
        Unit system the variables are documented in (the equations are the same).
    wind : Wind, optional
        Wind profile and default wind vector (:mod:`.wind`); default a constant wind,
        zero unless given as the parameters ``V_wx, V_wy, V_wz``. A wind varying with
        height adds the acceleration of the air mass to Newton's law (see :mod:`.wind`).
    """
    lon = layout.longitudinal
    profile = wind or Wind()
    wind_vars = tuple(w for w in (WIND if wind is None else wind.parameters())
                      if not (lon and w.name == "V_wy"))
    parameters = (*mass.parameters(lon), *wind_vars, *forces.parameters)
    states = (*layout.states, *mass.states(lon))

    states, parameters, controls = ([in_unit_system(v, units) for v in vs]
                                    for vs in (states, parameters, forces.controls))

    def build(sym):
        x = {v.name: sym[v.name] for v in states}
        for n in _ZERO_LATERAL:
            x.setdefault(n, ca.SX(0))
        x.update({k: e for k, e in layout.euler_angles(sym).items() if k not in x})
        accel = ca.vertcat(*[ca.SX.sym(f"{n}_dot") if n in sym else ca.SX(0) for n in ACCELERATIONS])
        carried = [i for i, n in enumerate(ACCELERATIONS) if not _is_zero(accel[i])]
        xdot = dict(zip(ACCELERATIONS, ca.vertsplit(accel)))
        W, inertia, mass_guards = mass.properties(sym, lon)
        R_be = layout.R_be(sym)
        state = flight_state(x, {v.name: sym[v.name] for v in forces.controls},
                             {v.name: sym[v.name] for v in parameters}, xdot,
                             R_be=R_be, sideslip=forces.sideslip, W=W, g=sym["g"], inertia=inertia)
        F, M = forces(state)
        W_b = ca.mtimes(R_be.T, ca.vertcat(0, 0, W))            # 7.3.15
        v_b = ca.vertcat(x["u"], x["v"], x["w"])
        h = -x["z_f"]
        V_w_ref = ca.vertcat(*[sym.get(w.name, 0.0) for w in WIND])
        v_e = ca.mtimes(R_be, v_b) + profile.factor(h) * V_w_ref                       # 7.3.14
        acc = _newton(state, F, M, W_b, lon)
        if profile.profile != "constant":     # the air mass accelerates: dV_w/dt = (dV_w/dh) ḣ, ḣ = −ż_f
            shear = ca.mtimes(R_be.T, profile.factor_slope(h) * V_w_ref * -v_e[2])
            acc = acc - ca.vertcat(shear, 0, 0, 0)
        placeholders = ca.vertcat(*[accel[i] for i in carried])
        solved = solve_accelerations(ca.vertcat(*[acc[i] for i in carried]), placeholders, forces.name)
        rates = {ACCELERATIONS[i]: solved[j] for j, i in enumerate(carried)}
        rates.update({"x_f": v_e[0], "z_f": v_e[2]})
        if not lon:
            rates["y_f"] = v_e[1]
        rates.update(layout.attitude_rates(sym))
        rates.update(mass.weight_rate(state))
        outputs = [
            (Var("V", "ft/s", "airspeed (7.1.2)"), state.V),
            (Var("alpha", "rad", "angle of attack (7.1.3)"), state.alpha),
        ]
        if not lon:
            outputs.append((Var("beta", "rad", f"sideslip angle ({forces.sideslip}, "
                                f"{'7.1.4' if forces.sideslip == 'analytic' else '7.1.5'})"), state.beta))
        outputs += [
            (Var("h", "ft", "height above the origin, -z_f"), -x["z_f"]),
            (Var("gamma", "rad", "flight-path angle relative to the ground"),
             ca.atan2(-v_e[2], ca.sqrt(v_e[0] ** 2 + v_e[1] ** 2))),
            *layout.outputs(sym),
        ]
        # force-model outputs and guards may contain the placeholders: evaluate them at the solution
        extra = forces.outputs(state)
        guards = [*mass_guards, *layout.guards(sym), *forces.guards(state), *profile.guards(h)]
        exprs = ca.substitute([ca.SX(e) for _, e in extra] + [ca.SX(g.expr) for g in guards],
                              [placeholders], [solved])
        extra = [(in_unit_system(v, units), e) for (v, _), e in zip(extra, exprs)]
        guards = [Guard(g.name, e, g.message) for g, e in zip(guards, exprs[len(extra):])]
        outputs = [(in_unit_system(v, units), e) for v, e in outputs]
        return rates, outputs + extra, guards

    model = make_model(name, states=states, controls=controls, parameters=parameters,
                       independent=TIME, build=build)
    # u, v, w are relative to the air, x_f, y_f, z_f's rates relative to the ground (7.3.14)
    return replace(model, air_velocity=("u", "w") if lon else ("u", "v", "w"),
                   ground_position=("x_f", "z_f") if lon else ("x_f", "y_f", "z_f"))


def _is_zero(e) -> bool:
    return isinstance(e, ca.SX) and e.is_zero()


def _newton(state: FlightState, F, M, W_b, longitudinal: bool) -> ca.SX:
    """Accelerations (u̇ v̇ ẇ ṗ q̇ ṙ) from Newton's second law in body axes."""
    x, I = state.x, state.inertia
    if longitudinal:                                                       # 7.2.23
        udot, wdot, qdot = rigid_body.longitudinal_accelerations(
            F[0], F[2], M[1], W_b[0], W_b[2], state.m, x["u"], x["w"], x["q"], I["Iyy"])
        return ca.vertcat(udot, 0, wdot, 0, qdot, 0)
    v_b = ca.vertcat(x["u"], x["v"], x["w"])
    omega = ca.vertcat(x["p"], x["q"], x["r"])
    if _is_zero(ca.SX(I["Ixy"])) and _is_zero(ca.SX(I["Iyz"])):          # 7.2.20
        vdot, omegadot = rigid_body.symmetric_accelerations(F, W_b, state.m, v_b, omega, I["Ixx"],
                                                            I["Iyy"], I["Izz"], I["Ixz"], M)
    else:                                                                  # 7.2.18
        vdot = rigid_body.translational_acceleration(F, W_b, state.m, v_b, omega)
        tensor = rigid_body.inertia_tensor(I["Ixx"], I["Iyy"], I["Izz"], I["Ixy"], I["Ixz"], I["Iyz"])
        omegadot = rigid_body.rotational_acceleration(M, tensor, omega)
    return ca.vertcat(vdot, omegadot)
