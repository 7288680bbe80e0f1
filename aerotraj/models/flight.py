"""What the assembled rigid-body models share: the force-model and mass-model interfaces.

A rigid-body model (:mod:`.euler`, :mod:`.quaternion`, :mod:`.longitudinal`) is
assembled from

* a **force model** (:class:`~aerotraj.aero.base.ForceModel`): a function of the flight state returning the
  body-axis pseudo-aerodynamic force ``F`` (thrust included) and moment ``M`` about the
  CG, with the controls and parameters it needs;
* a **mass model** (:class:`ConstantMass` or :class:`VariableMass`): weight and inertia
  as parameters, or as functions of a weight state (fuel burn; 7.2.14 and 7.2.19 hold as
  written when F and M are the pseudo force and moment);
* constant wind ``V_wx, V_wy, V_wz`` in Earth axes (7.3.14) as parameters.

Force models may depend on the accelerations ``u̇ … ṙ`` (downwash lag, the α̇ terms of
7.5.5): :attr:`FlightState.xdot` holds placeholder symbols for them, and
:func:`solve_accelerations` solves the resulting linear-implicit equations exactly.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace

import casadi as ca

from .. import frames
from ..aero.base import FlightState
from ..model import Guard, ModelInputError, Var
from ..units import G_ENGLISH

__all__ = ["ACCELERATIONS", "WIND", "ConstantMass", "VariableMass", "flight_state", "solve_accelerations"]

#: Names of the acceleration placeholders in :attr:`FlightState.xdot`.
ACCELERATIONS = ("u", "v", "w", "p", "q", "r")

#: Constant wind in Earth axes (7.3.14), parameters of every rigid-body model.
WIND = (
    Var("V_wx", "ft/s", "wind velocity, north (x_f) component", 0.0),
    Var("V_wy", "ft/s", "wind velocity, east (y_f) component", 0.0),
    Var("V_wz", "ft/s", "wind velocity, down (z_f) component", 0.0),
)


def _positive(name: str, expr, what: str) -> Guard:
    return Guard(f"positive_{name}", expr, f"parameter {name!r} ({what}) must be positive: give a "
                                           f"positive value")


@dataclass(frozen=True)
class ConstantMass:
    """Weight and inertia as parameters (7.2.20; with ``products=True`` the general 7.2.18).

    Parameters
    ----------
    W : float, optional
        Default weight [lbf or N]; ``None`` means the user must give it.
    Ixx, Iyy, Izz, Ixz, Ixy, Iyz : float, optional
        Default moments and products of inertia [slug·ft² or kg·m²].
    products : bool
        Also carry Ixy and Iyz (no plane of symmetry).
    g : float
        Default gravity [ft/s² or m/s²].
    """

    W: float | None = None
    Ixx: float | None = None
    Iyy: float | None = None
    Izz: float | None = None
    Ixz: float | None = 0.0
    Ixy: float | None = 0.0
    Iyz: float | None = 0.0
    products: bool = False
    g: float = G_ENGLISH

    def _names(self, longitudinal: bool) -> tuple[str, ...]:
        if longitudinal:
            return ("Iyy",)
        return ("Ixx", "Iyy", "Izz", "Ixz") + (("Ixy", "Iyz") if self.products else ())

    def states(self, longitudinal: bool) -> tuple[Var, ...]:
        """Extra states (none).

        Parameters
        ----------
        longitudinal : bool
            For the longitudinal model (7.2.23: only Iyy of the inertia).
        """
        return ()

    def parameters(self, longitudinal: bool) -> tuple[Var, ...]:
        """W, g and the inertia entries the model needs.

        Parameters
        ----------
        longitudinal : bool
            For the longitudinal model (7.2.23: only Iyy of the inertia).
        """
        inertia = tuple(Var(n, "slug*ft^2", f"{'product' if n in ('Ixz', 'Ixy', 'Iyz') else 'moment'} "
                                            f"of inertia {n[1:]}", getattr(self, n))
                        for n in self._names(longitudinal))
        return (Var("W", "lbf", "weight", self.W), Var("g", "ft/s^2", "acceleration of gravity", self.g),
                *inertia)

    def properties(self, sym: Mapping[str, ca.SX], longitudinal: bool):
        """``(W, inertia dict, guards)`` from the parameter symbols.

        Parameters
        ----------
        sym : mapping of str to casadi.SX
            The model's symbols by name (states, controls, parameters).
        longitudinal : bool
            For the longitudinal model (7.2.23: only Iyy of the inertia).
        """
        inertia = {n: sym.get(n, 0.0) for n in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")}
        return sym["W"], inertia, [_positive("W", sym["W"], "weight"), _positive("g", sym["g"], "gravity"),
                                   *_inertia_guards(inertia, longitudinal, source="parameter")]

    def weight_rate(self, state: FlightState):
        """No weight state.

        Parameters
        ----------
        state : FlightState
            The symbols of the flight.
        """
        return {}


@dataclass(frozen=True)
class VariableMass:
    """Weight as a state ``W`` [lbf], inertia as a function of it (fuel burn).

    Parameters
    ----------
    inertia : callable
        ``inertia(W, p) -> dict`` with keys among Ixx Iyy Izz Ixz Ixy Iyz (missing = 0),
        SX expressions of the weight ``W`` and the parameter symbols ``p`` (dict).
    weight_rate_fn : callable
        ``weight_rate_fn(state) -> Ẇ`` [lbf/s] (negative for fuel burn) as an expression of
        the :class:`FlightState` (e.g. proportional to a thrust control).
    extra_parameters : tuple of Var
        Parameters used by the two callables.
    g : float
        Default gravity [ft/s²].
    """

    inertia: Callable[[ca.SX, Mapping[str, ca.SX]], Mapping[str, ca.SX]]
    weight_rate_fn: Callable[[FlightState], ca.SX]
    extra_parameters: tuple[Var, ...] = field(default=())
    g: float = G_ENGLISH

    def states(self, longitudinal: bool) -> tuple[Var, ...]:
        """The weight state.

        Parameters
        ----------
        longitudinal : bool
            For the longitudinal model (7.2.23: only Iyy of the inertia).
        """
        return (Var("W", "lbf", "weight (varies: fuel burn, 7.2.14)"),)

    def parameters(self, longitudinal: bool) -> tuple[Var, ...]:
        """g and the callables' parameters.

        Parameters
        ----------
        longitudinal : bool
            For the longitudinal model (7.2.23: only Iyy of the inertia).
        """
        return (Var("g", "ft/s^2", "acceleration of gravity", self.g), *self.extra_parameters)

    def properties(self, sym, longitudinal: bool):
        """``(W, inertia dict, guards)`` with inertia evaluated at the weight state.

        Parameters
        ----------
        sym : mapping of str to casadi.SX
            The model's symbols by name (states, controls, parameters).
        longitudinal : bool
            For the longitudinal model (7.2.23: only Iyy of the inertia).
        """
        given = dict(self.inertia(sym["W"], sym))
        unknown = set(given) - {"Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"}
        if unknown:
            raise ModelInputError(f"VariableMass.inertia returned unknown keys {sorted(unknown)}; "
                                  f"use Ixx Iyy Izz Ixy Ixz Iyz")
        inertia = {n: given.get(n, 0.0) for n in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz")}
        guards = [Guard("positive_W", sym["W"], "the weight state 'W' must stay positive"),
                  _positive("g", sym["g"], "gravity"), *_inertia_guards(inertia, longitudinal, source="state")]
        return sym["W"], inertia, guards

    def weight_rate(self, state: FlightState):
        """``{"W": Ẇ}``.

        Parameters
        ----------
        state : FlightState
            The symbols of the flight.
        """
        return {"W": self.weight_rate_fn(state)}


def _inertia_guards(I: Mapping[str, ca.SX], longitudinal: bool, source: str) -> list[Guard]:
    """Positive-definiteness of the inertia tensor (7.2.17) as leading-minor guards."""
    what = "parameter" if source == "parameter" else "inertia function value"
    if longitudinal:
        return [Guard("positive_Iyy", ca.SX(I["Iyy"]), f"{what} 'Iyy' must be positive")]
    tensor = ca.SX(3, 3)
    tensor[0, 0], tensor[1, 1], tensor[2, 2] = I["Ixx"], I["Iyy"], I["Izz"]
    tensor[0, 1] = tensor[1, 0] = -ca.SX(I["Ixy"])
    tensor[0, 2] = tensor[2, 0] = -ca.SX(I["Ixz"])
    tensor[1, 2] = tensor[2, 1] = -ca.SX(I["Iyz"])
    guards = [Guard(f"positive_{n}", ca.SX(I[n]), f"{what} {n!r} (moment of inertia) must be positive")
              for n in ("Ixx", "Iyy", "Izz")]
    guards.append(Guard("inertia_positive_definite", ca.det(tensor),
                        f"inertia tensor ({what}s Ixx Iyy Izz Ixz Ixy Iyz) is not positive definite: "
                        f"check the products of inertia (Ixx*Izz - Ixz**2 must be positive)"))
    guards.append(Guard("inertia_minor_2", ca.det(tensor[:2, :2]),
                        "inertia tensor is not positive definite: Ixx*Iyy - Ixy**2 must be positive"))
    return guards


def flight_state(x, u, p, xdot, *, R_be, sideslip: str, W, g, inertia) -> FlightState:
    """Assemble a :class:`FlightState` from state, control and parameter symbol dicts.

    Parameters
    ----------
    x, u, p : dict
        States (with zeros for those the model does not carry), controls, parameters.
    xdot : dict
        Acceleration placeholders u̇ … ṙ.
    R_be : SX
        Body → Earth direction cosines (7.3.12).
    sideslip : {"analytic", "experimental"}
        Definition of β (7.1.4 or 7.1.5).
    W, g : SX
        Weight and gravity.
    inertia : dict
        Ixx Iyy Izz Ixy Ixz Iyz.
    """
    V, alpha, beta = frames.aero_angles(x["u"], x["v"], x["w"], sideslip=sideslip)
    return FlightState(x=x, u=u, p=p, xdot=xdot, V=V, alpha=alpha, beta=beta, R_be=R_be, W=W, g=g,
                       inertia=inertia)


def solve_accelerations(rates: ca.SX, placeholders: ca.SX, what: str) -> ca.SX:
    """Solve ``a = G(x, a)`` for the accelerations ``a`` when G is linear in them.

    Force models with downwash-lag terms (7.5.5) make the right-hand side depend on the
    accelerations; the dependence is linear (α̇ is linear in u̇ and ẇ), so
    ``(I − ∂G/∂a) a = G(x, 0)`` is solved exactly, symbolically.

    Parameters
    ----------
    rates : SX
        Acceleration expressions G, possibly containing ``placeholders``.
    placeholders : SX
        The placeholder symbols, in the order of ``rates``.
    what : str
        Name of the force model, for the error message.
    """
    if not ca.depends_on(rates, placeholders):
        return rates
    zero = ca.SX.zeros(placeholders.shape)
    J = ca.jacobian(rates, placeholders)
    G0 = ca.substitute(rates, placeholders, zero)
    if ca.depends_on(J, placeholders):
        # Structurally, J also "depends" on a through the zero-seeded derivatives of call
        # nodes (a table's cell look-up) multiplied by a; whether G is linear is then
        # decided by evaluating G(x, a) − G(x, 0) − J(x, 0) a at a few points.
        J = ca.substitute(J, placeholders, zero)
        if not _linear(rates, placeholders, G0 + J @ placeholders):
            raise ModelInputError(f"force model {what!r} is nonlinear in the accelerations u̇..ṙ; "
                                  f"only linear dependence (such as α̇ terms, 7.5.5) is supported")
    return ca.solve(ca.SX.eye(rates.shape[0]) - J, G0)


def _linear(rates: ca.SX, placeholders: ca.SX, linear: ca.SX) -> bool:
    """Whether ``rates`` equals its linear part ``linear`` in ``placeholders`` at random points.

    The other symbols are drawn in [0.5, 1.5] (a speed, a density, ... of order one), the
    accelerations in [−1, 1]; points where the model is not finite are skipped.
    """
    import numpy as np

    others = [s for s in ca.symvar(rates) if not ca.depends_on(s, placeholders)]
    check = ca.Function("linearity", [ca.vertcat(*others), placeholders], [rates - linear, rates])
    rng = np.random.default_rng(7)
    for _ in range(6):
        gap, value = (np.array(v).ravel() for v in check(rng.uniform(0.5, 1.5, len(others)),
                                                         rng.uniform(-1.0, 1.0, placeholders.numel())))
        finite = np.isfinite(gap) & np.isfinite(value)
        if np.any(np.abs(gap[finite]) > 1e-9 * (1.0 + np.abs(value[finite]))):
            return False
    return True


#: Body-axis velocity and rate states shared by the 6-DOF models (7.2.20).
VELOCITY_STATES = (
    Var("u", "ft/s", "body x velocity relative to the air"),
    Var("v", "ft/s", "body y velocity relative to the air"),
    Var("w", "ft/s", "body z velocity relative to the air"),
)
RATE_STATES = (
    Var("p", "rad/s", "roll rate"),
    Var("q", "rad/s", "pitch rate"),
    Var("r", "rad/s", "yaw rate"),
)
POSITION_STATES = (
    Var("x_f", "ft", "north position (Earth x)"),
    Var("y_f", "ft", "east position (Earth y)"),
    Var("z_f", "ft", "down position (Earth z; height is -z_f)"),
)
TIME = Var("t", "s", "time")


UNIT_SYSTEMS = ("english", "si")
_SI_UNITS = {"ft": "m", "slug": "kg", "lbf": "N"}


def in_unit_system(var: Var, system: str) -> Var:
    """``var`` with its unit written in ``system`` ("english": ft, slug, lbf; "si": m, kg, N)."""
    if system not in UNIT_SYSTEMS:
        raise ModelInputError(f"units must be 'english' or 'si', got {system!r}")
    if system == "english":
        return var
    return replace(var, unit=re.sub(r"\b(ft|slug|lbf)\b", lambda m: _SI_UNITS[m.group(1)], var.unit))
