"""The 12-state Euler-angle rigid body: 7.2.20 with the kinematic equations 7.3.19.

States ``u v w p q r x_f y_f z_f phi theta psi``. The Euler-rate equations (7.3.18)
are singular at θ = ±90° (gimbal lock); the model carries a guard there, so numeric
evaluation and the consumers stop with a :class:`~aerotraj.model.SingularityError`
pointing to :func:`~aerotraj.models.quaternion.quaternion_model` instead of returning
garbage.
"""

from __future__ import annotations

import casadi as ca

from .. import frames
from ..aero.base import ForceModel
from ..model import Guard, Model, Var
from .assemble import Layout, assemble
from .flight import POSITION_STATES, RATE_STATES, VELOCITY_STATES, ConstantMass

__all__ = ["euler_model", "GIMBAL_LOCK_COS"]

#: |cos θ| below which the Euler model refuses to evaluate (θ within ~0.06″ of ±90°).
GIMBAL_LOCK_COS = 1e-9


class EulerLayout(Layout):
    """Attitude as the Euler angles φ, θ, ψ (7.3.12, 7.3.18)."""

    name = "Euler angles"
    states = (*VELOCITY_STATES, *RATE_STATES, *POSITION_STATES,
              Var("phi", "rad", "bank angle"), Var("theta", "rad", "elevation angle"),
              Var("psi", "rad", "azimuth angle"))

    def R_be(self, sym):
        return frames.body_to_earth(sym["phi"], sym["theta"], sym["psi"])

    def attitude_rates(self, sym):
        phi_dot, theta_dot, psi_dot = frames.euler_rates(sym["phi"], sym["theta"], sym["p"], sym["q"], sym["r"])
        return {"phi": phi_dot, "theta": theta_dot, "psi": psi_dot}

    def guards(self, sym):
        return [Guard("gimbal_lock", ca.fabs(ca.cos(sym["theta"])) - GIMBAL_LOCK_COS,
                      "the Euler-angle equations (7.3.18) are singular at theta = ±90° (gimbal lock); "
                      "use aerotraj.models.quaternion_model for flight through the vertical")]



def euler_model(forces: ForceModel, mass=None, name: str | None = None, units: str = "english") -> Model:
    """The 12-state Euler-angle rigid-body model (7.2.20 + 7.3.14 + 7.3.18).

    Parameters
    ----------
    forces : ForceModel
        Body-axis force and moment (thrust included); its controls and parameters
        become the model's.
    mass : ConstantMass or VariableMass, optional
        Weight and inertia (default :class:`ConstantMass` with W and inertia required).
    name : str, optional
        Model name.
    units : {"english", "si"}
        Unit system of the variables' documentation (the caller's numbers must match).

    Returns
    -------
    Model
        States ``u v w p q r x_f y_f z_f phi theta psi`` in ft/s, rad/s, ft, rad;
        parameters W, g, Ixx, Iyy, Izz, Ixz, wind V_wx V_wy V_wz and the force model's;
        outputs V, alpha, beta, h, gamma and the force model's.
    """
    return assemble(name or f"Euler rigid body ({forces.name})", EulerLayout(), forces,
                    mass or ConstantMass(), units)
