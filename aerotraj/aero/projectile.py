"""Aerodynamics of a stable projectile in longitudinal flight (Example 7.3.3, 7.3.33).

With α ≈ w/u (7.3.34) the body-axis force and pitching moment are::

    X = −½ρ u² S_r (k0 + k1 α²)     Z = −½ρ u² S_r k2 α     m = −½ρ u² S_r l_r (k3 α + k4 l_r q/u)

and written with the dimensional constants K0…K4 of 7.3.35 (per unit mass and inertia)::

    X = −(W/g)(K0 u² + K1 w²)     Z = −(W/g) K2 u w     m = −I_yy (K3 u w + K4 q u)
"""

from __future__ import annotations

import math

import casadi as ca

from ..model import Var
from .base import FlightState, ForceModel

__all__ = ["ProjectileForces", "projectile_constants"]




class ProjectileForces(ForceModel):
    """Force model of 7.3.33 in the K0…K4 form of 7.3.35.

    Parameters
    ----------
    K0, K1, K2 : float, optional
        Defaults of ½ρ S_r k_i g/W [1/ft].
    K3 : float, optional
        Default of ½ρ S_r l_r k3/I_yy [1/ft²].
    K4 : float, optional
        Default of ½ρ S_r l_r² k4/I_yy [1/ft].
    """

    name = "projectile 7.3.33"

    def __init__(self, K0=None, K1=None, K2=None, K3=None, K4=None):
        self.parameters = (
            Var("K0", "1/ft", "axial drag constant ½ρS_r k0 g/W (7.3.35)", K0),
            Var("K1", "1/ft", "induced axial drag constant ½ρS_r k1 g/W", K1),
            Var("K2", "1/ft", "normal force constant ½ρS_r k2 g/W", K2),
            Var("K3", "1/ft^2", "pitch stiffness constant ½ρS_r l_r k3/I_yy", K3),
            Var("K4", "1/ft", "pitch damping constant ½ρS_r l_r² k4/I_yy", K4),
        )

    def __call__(self, s: FlightState):
        u, w, q = s.x["u"], s.x["w"], s.x["q"]
        K = s.p
        X = -s.m * (K["K0"] * u**2 + K["K1"] * w**2)
        Z = -s.m * K["K2"] * u * w
        M = -s.inertia["Iyy"] * (K["K3"] * u * w + K["K4"] * q * u)
        return ca.vertcat(X, 0, Z), ca.vertcat(0, M, 0)


def projectile_constants(*, rho, S_r, l_r, k0, k1, k2, k3, k4, W, Iyy, g=32.174) -> dict[str, float]:
    """K0…K4 of 7.3.35 from physical data.

    Parameters
    ----------
    rho : float
        Air density [slug/ft³].
    S_r, l_r : float
        Reference area [ft²] and length [ft].
    k0, k1, k2, k3, k4 : float
        Dimensionless coefficients of 7.3.33.
    W : float
        Weight [lbf].
    Iyy : float
        Pitching moment of inertia [slug·ft²].
    g : float
        Gravity [ft/s²].

    Returns
    -------
    dict
        ``{"K0": ..., ..., "K4": ...}`` in 1/ft (K3 in 1/ft²).
    """
    for name, val in (("rho", rho), ("S_r", S_r), ("l_r", l_r), ("W", W), ("Iyy", Iyy), ("g", g)):
        if not (math.isfinite(val) and val > 0):
            raise ValueError(f"projectile_constants: {name} must be positive and finite, got {val}")
    half = 0.5 * rho * S_r
    return {"K0": half * k0 * g / W, "K1": half * k1 * g / W, "K2": half * k2 * g / W,
            "K3": half * l_r * k3 / Iyy, "K4": half * l_r**2 * k4 / Iyy}
