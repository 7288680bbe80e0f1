"""The 6-state longitudinal model: 7.2.23 with the kinematics 7.3.24.

States ``u w q x_f z_f theta``: pure longitudinal motion, v = p = r = φ = ψ = 0. A force
model written for six degrees of freedom works unchanged: it sees v = p = r = 0 and
only its X, Z and pitching moment are used (by the aircraft's symmetry the others
vanish in this plane, 7.2.21–7.2.25). Wind is in the vertical plane (V_wx, V_wz).
"""

from __future__ import annotations

import casadi as ca

from .. import frames
from ..aero.base import ForceModel
from ..model import Model, Var
from .assemble import Layout, assemble
from .flight import ConstantMass

__all__ = ["longitudinal_model"]


class LongitudinalLayout(Layout):
    """Attitude as the elevation angle θ alone (7.3.20–7.3.24)."""

    name = "longitudinal"
    longitudinal = True
    states = (Var("u", "ft/s", "body x velocity relative to the air"),
              Var("w", "ft/s", "body z velocity relative to the air"),
              Var("q", "rad/s", "pitch rate"),
              Var("x_f", "ft", "downrange position (Earth x)"),
              Var("z_f", "ft", "down position (Earth z; height is -z_f)"),
              Var("theta", "rad", "elevation angle"))

    def R_be(self, sym):
        return frames.body_to_earth(0.0, sym["theta"], 0.0)

    def euler_angles(self, sym):
        return {"phi": ca.SX(0), "psi": ca.SX(0)}

    def attitude_rates(self, sym):
        return {"theta": sym["q"]}                                        # 7.3.24



def longitudinal_model(forces: ForceModel, mass=None, name: str | None = None, units: str = "english") -> Model:
    """The 6-state longitudinal model (7.2.23 + 7.3.24).

    Parameters
    ----------
    forces : ForceModel
        Force and moment model; F_x, F_z and M_y are used.
    mass : ConstantMass or VariableMass, optional
        Weight and pitching inertia (parameters W, g, Iyy by default).
    name : str, optional
        Model name.
    units : {"english", "si"}
        Unit system of the variables' documentation (the caller's numbers must match).

    Returns
    -------
    Model
        States ``u w q x_f z_f theta``; parameters W, g, Iyy, V_wx, V_wz and the force
        model's; outputs V, alpha, h, gamma and the force model's.
    """
    return assemble(name or f"longitudinal ({forces.name})", LongitudinalLayout(), forces,
                    mass or ConstantMass(), units)
