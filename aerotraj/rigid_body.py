"""Newton's second law in body axes (Phillips 7.2).

Pure functions of numbers or CasADi symbols; no state and no solver. Velocities are
relative to the air mass, which moves with a constant wind and is therefore an inertial
frame (7.1.1); forces and moments are the *pseudo* force and moment of 7.2.12–7.2.19, so
the equations hold as written for a vehicle whose mass changes with time.

The inertia tensor uses Phillips's sign convention (7.2.17)::

    [I] = [[ Ixx, -Ixy, -Ixz],
           [-Ixy,  Iyy, -Iyz],
           [-Ixz, -Iyz,  Izz]]

so ``Ixz`` is the product of inertia ∫xz dm (positive for a nose-down principal axis).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ._backend import dispatch

__all__ = [
    "inertia_tensor",
    "check_inertia",
    "translational_acceleration",
    "rotational_acceleration",
    "symmetric_accelerations",
    "longitudinal_accelerations",
]


def inertia_tensor(Ixx, Iyy, Izz, Ixy=0.0, Ixz=0.0, Iyz=0.0):
    """The body-axis inertia tensor of 7.2.17 (products enter with a minus sign).

    Parameters
    ----------
    Ixx, Iyy, Izz : float or casadi.SX
        Moments of inertia about the CG [slug·ft² or kg·m²].
    Ixy, Ixz, Iyz : float or casadi.SX
        Products of inertia ∫xy dm, ∫xz dm, ∫yz dm [same unit].

    Returns
    -------
    numpy.ndarray or casadi.SX
        3×3 tensor; numeric input is checked with :func:`check_inertia`.
    """
    ops = dispatch(Ixx, Iyy, Izz, Ixy, Ixz, Iyz)
    tensor = ops.mat([[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]])
    if not ops.is_casadi:
        check_inertia(tensor)
    return tensor


def check_inertia(tensor, name: str = "inertia") -> None:
    """Raise ``ValueError`` unless a numeric inertia tensor is symmetric positive definite.

    Parameters
    ----------
    tensor : array_like
        3×3 inertia tensor (7.2.17 sign convention).
    name : str
        Name of the argument, used in the message.
    """
    tensor = np.asarray(tensor, dtype=float)
    if tensor.shape != (3, 3):
        raise ValueError(f"{name} must be a 3×3 tensor, got shape {tensor.shape}")
    if not np.all(np.isfinite(tensor)):
        raise ValueError(f"{name} has non-finite elements: {tensor.tolist()}")
    if not np.allclose(tensor, tensor.T, rtol=0, atol=1e-12 * np.abs(tensor).max()):
        raise ValueError(f"{name} must be symmetric, got {tensor.tolist()}")
    diag = np.diag(tensor)
    for axis, value in zip(("Ixx", "Iyy", "Izz"), diag):
        if not value > 0:
            raise ValueError(f"{name}: {axis} must be positive, got {value}")
    eig = np.linalg.eigvalsh(tensor)
    if not eig.min() > 0:
        raise ValueError(f"{name} is not positive definite (principal moments {eig.tolist()}): "
                         f"check the products of inertia, e.g. Ixx*Izz - Ixz**2 must be positive")


def _vec3(ops, a):
    """A 3-vector argument (sequence, array or CasADi column) as one vector of `ops`."""
    return ops.vertcat(a[0], a[1], a[2])


def _cross(ops, a, b):
    return ops.vertcat(a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def translational_acceleration(F, W_b, m, v_b, omega_b):
    """Body-axis acceleration from ``m(V̇ + ω × V) = F + W`` (7.2.1, 7.2.20 rows 1–3).

    Parameters
    ----------
    F : 3-vector
        Pseudo-aerodynamic force including thrust, body axes [lbf or N].
    W_b : 3-vector
        Weight in body axes (7.3.15) [lbf or N].
    m : scalar
        Mass W/g [slug or kg].
    v_b : 3-vector
        Velocity relative to the air (u, v, w) [ft/s or m/s].
    omega_b : 3-vector
        Body rates (p, q, r) [rad/s].

    Returns
    -------
    3-vector
        (u̇, v̇, ẇ) [ft/s² or m/s²], of the same kind as the inputs.
    """
    ops = dispatch(F, W_b, m, v_b, omega_b)
    F, W_b, v_b, omega_b = (_vec3(ops, a) for a in (F, W_b, v_b, omega_b))
    return (F + W_b) / m - _cross(ops, omega_b, v_b)


def rotational_acceleration(M, inertia, omega_b):
    """Angular acceleration from ``[I] ω̇ + ω × ([I] ω) = M`` (7.2.18), general tensor.

    Parameters
    ----------
    M : 3-vector
        Pseudo moment about the CG, body axes (M_x, M_y, M_z) [ft·lbf or N·m].
    inertia : 3×3
        Inertia tensor, 7.2.17 sign convention (see :func:`inertia_tensor`).
    omega_b : 3-vector
        Body rates (p, q, r) [rad/s].

    Returns
    -------
    3-vector
        (ṗ, q̇, ṙ) [rad/s²].
    """
    ops = dispatch(M, inertia, omega_b)
    M, omega_b = (_vec3(ops, a) for a in (M, omega_b))
    if ops.is_casadi:
        return ca.solve(ca.SX(inertia) if not isinstance(inertia, ca.MX) else inertia,
                        M - _cross(ops, omega_b, ca.mtimes(inertia, omega_b)))
    inertia = np.asarray(inertia, dtype=float)
    return np.linalg.solve(inertia, M - _cross(ops, omega_b, inertia @ omega_b))


def symmetric_accelerations(F, W_b, m, v_b, omega_b, Ixx, Iyy, Izz, Ixz, M):
    """7.2.20: Newton's law for a body with an x_b–z_b plane of symmetry (Ixy = Iyz = 0).

    The moment equations are solved in closed form::

        A = M_x + (Iyy − Izz) q r + Ixz p q
        B = M_y + (Izz − Ixx) p r + Ixz (r² − p²)
        C = M_z + (Ixx − Iyy) p q − Ixz q r
        ṗ = (Izz A + Ixz C) / (Ixx Izz − Ixz²),  q̇ = B / Iyy,  ṙ = (Ixz A + Ixx C) / (Ixx Izz − Ixz²)

    Parameters
    ----------
    F, W_b, m, v_b, omega_b
        As in :func:`translational_acceleration`.
    Ixx, Iyy, Izz, Ixz : scalar
        Moments and product of inertia [slug·ft² or kg·m²].
    M : 3-vector
        Moment about the CG (M_x, M_y, M_z) [ft·lbf or N·m].

    Returns
    -------
    (vdot, omegadot) : pair of 3-vectors
        (u̇, v̇, ẇ) [ft/s²] and (ṗ, q̇, ṙ) [rad/s²].
    """
    ops = dispatch(F, W_b, m, v_b, omega_b, Ixx, Iyy, Izz, Ixz, M)
    p, q, r = omega_b[0], omega_b[1], omega_b[2]
    A = M[0] + (Iyy - Izz) * q * r + Ixz * p * q
    B = M[1] + (Izz - Ixx) * p * r + Ixz * (r**2 - p**2)
    C = M[2] + (Ixx - Iyy) * p * q - Ixz * q * r
    det = Ixx * Izz - Ixz**2
    omegadot = ops.vertcat((Izz * A + Ixz * C) / det, B / Iyy, (Ixz * A + Ixx * C) / det)
    return translational_acceleration(F, W_b, m, v_b, omega_b), omegadot


def longitudinal_accelerations(F_x, F_z, M_y, W_x, W_z, m, u, w, q, Iyy):
    """7.2.23: longitudinal motion (v = p = r = 0, F_y + W_y = M_x = M_z = 0).

    ``m u̇ = F_x + W_x − q w m``, ``m ẇ = F_z + W_z + q u m``, ``Iyy q̇ = M_y``.

    Parameters
    ----------
    F_x, F_z : scalar
        Body-axis force components incl. thrust [lbf or N].
    M_y : scalar
        Pitching moment about the CG [ft·lbf or N·m].
    W_x, W_z : scalar
        Weight components in body axes [lbf or N].
    m : scalar
        Mass [slug or kg].
    u, w : scalar
        Air-relative velocity components [ft/s or m/s].
    q : scalar
        Pitch rate [rad/s].
    Iyy : scalar
        Pitching moment of inertia [slug·ft² or kg·m²].

    Returns
    -------
    (udot, wdot, qdot)
        [ft/s², ft/s², rad/s²].
    """
    return (F_x + W_x) / m - q * w, (F_z + W_z) / m + q * u, M_y / Iyy
