"""The point-mass flight-path model of aircraft performance: climb, cruise, descent, energy.

The aircraft is a point of varying mass ``m`` flying at airspeed ``V`` on a flight path
inclined by ``γ``, with heading ``ψ`` in three dimensions; lift ``L`` is normal to the
velocity in the plane tilted by the bank ``μ``, drag ``D`` along it, and the thrust
``T`` at angle of attack ``α`` to it. Over a flat, non-rotating Earth in still air
(Bryson & Ho, *Applied Optimal Control*, 1975, §2.7 and Problem 2.7.2; Vinh, *Flight
Mechanics of High-Performance Aircraft*, 1993, eqs. 2.34–2.39 with the Earth's rotation
and curvature terms dropped)::

    V̇ = (T cos α − D) / m − g sin γ                                (PM.1)
    γ̇ = ((T sin α + L) cos μ) / (m V) − g cos γ / V                (PM.2)
    ψ̇ = (T sin α + L) sin μ / (m V cos γ)                          (PM.3)
    ḣ = V sin γ                                                     (PM.4)
    ṙ = V cos γ cos ψ,    ẏ = V cos γ sin ψ                         (PM.5)
    ṁ = −ṁ_f                                                        (PM.6)

In two dimensions ``μ = ψ = 0`` and (PM.3) and the crossrange ``y`` drop out. Gravity is
constant, ``g = g0``, or the inverse square of the distance from the Earth's centre,
``g = g0 (R/(R + h))²`` (Vinh eq. 2.9); the kinematics stay those of a flat Earth.

Aerodynamics and propulsion are functions of named flight signals (see
:func:`point_mass_model`): lift and drag either as forces or as coefficients times
``q̄ S`` (``L = C_L q̄ S``, ``D = C_D q̄ S``, q̄ = ρ V²/2), the thrust at full throttle
(the model's thrust is ``T = throttle · T_full``), the fuel flow from a specific impulse
(``ṁ_f = T / (g0 I_sp)``) or given. Density ``ρ`` and the speed of sound ``a`` (so the
Mach number ``M = V/a``) come from the US Standard Atmosphere 1976
(:mod:`aerotraj.atmosphere`). Any of these may be an :class:`aerotraj.tables.Table`
called on the signals: ``thrust=lambda s: T_max(s["mach"], s["h"])``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping, Union

import casadi as ca

from .. import atmosphere
from .._checks import finite_number
from ..model import Guard, Model, ModelInputError, Var, make_model

__all__ = ["PointMassModel", "point_mass_model", "SIGNALS"]

#: A lift, drag, thrust or fuel-flow specification: a number, or a function of the signals.
Spec = Union[float, Callable[[Mapping[str, ca.SX]], object]]

#: The flight signals a specification may use, and what they are.
SIGNALS = {
    "h": "altitude", "V": "airspeed", "gamma": "flight-path angle", "m": "mass", "r": "downrange",
    "alpha": "angle of attack", "throttle": "throttle setting", "mu": "bank angle (3-D)",
    "psi": "heading (3-D)", "y": "crossrange (3-D)", "rho": "air density", "a": "speed of sound",
    "mach": "Mach number V/a", "qbar": "dynamic pressure rho V^2/2", "S": "reference area",
    "g": "gravity at h", "T": "thrust (fuel flow only)"}

#: Unit systems: units of length, speed, mass, force, density and the sea-level constants.
_UNITS = {
    "si": dict(length="m", speed="m/s", mass="kg", force="N", area="m^2", density="kg/m^3",
               g0=atmosphere.G0, R=6_371_000.0),
    "english": dict(length="ft", speed="ft/s", mass="slug", force="lbf", area="ft^2", density="slug/ft^3",
                    g0=atmosphere.G0 / atmosphere.FT, R=6_371_000.0 / atmosphere.FT),
}
_GRAVITY = ("constant", "inverse-square")


@dataclass(frozen=True, eq=False, repr=False)
class PointMassModel(Model):
    """A :class:`~aerotraj.model.Model` made by :func:`point_mass_model`.

    Parameters
    ----------
    dimensions : {2, 3}
        Vertical plane, or three dimensions with bank and heading.
    unit_system : {"si", "english"}
        The units of the model (see :func:`point_mass_model`).

    Other parameters are those of :class:`~aerotraj.model.Model`.
    """

    dimensions: int = 2
    unit_system: str = "si"

    def limit_bounds(self) -> tuple:
        """The throttle within ``[0, 1]`` as a path bound ``(expression, lower, upper, name)``.

        :class:`~aerotraj.ocp.problem.OptimalControlProblem` applies it unless told
        ``limits=False``.

        Returns
        -------
        tuple of (str, float, float, str)
        """
        return (("throttle", 0.0, 1.0, "throttle"),)


class _Signals(dict):
    """The signals a specification sees: an unknown name says which names exist."""

    def __init__(self, field: str, values: Mapping[str, ca.SX]):
        super().__init__(values)
        self.field = field

    def __missing__(self, key):
        known = ", ".join(f"{k} ({SIGNALS[k]})" for k in self)
        raise ModelInputError(f"point_mass_model: {self.field} asks for the signal {key!r}, which this "
                              f"model does not have; the signals are {known}")


def _evaluate(field: str, spec: Spec, signals: Mapping[str, ca.SX]) -> ca.SX:
    """The value of ``spec`` (a number or ``spec(signals)``) as a scalar SX, or a clear error."""
    value = spec(_Signals(field, signals)) if callable(spec) else spec
    if isinstance(value, ca.MX):
        raise ModelInputError(f"point_mass_model: {field} returned a casadi.MX expression; the model is "
                              f"SX: build it from the signals it is given (an aerotraj.tables.Table "
                              f"called on them returns SX)")
    try:
        value = ca.SX(value) if isinstance(value, (ca.SX, ca.DM)) else ca.SX(float(value))
    except (TypeError, ValueError):
        raise ModelInputError(f"point_mass_model: {field} must be a number or a function of the signals "
                              f"returning one (e.g. {field}=lambda s: table(s['mach'], s['h'])), got "
                              f"{type(value).__name__}") from None
    if value.numel() != 1:
        raise ModelInputError(f"point_mass_model: {field} must be a scalar, got shape {value.shape}")
    return value


def _force_or_coefficient(name: str, coefficient: Spec | None, force: Spec | None, signals) -> dict:
    """The lift or drag force (and its coefficient, if given as one)."""
    symbol = {"lift": "CL", "drag": "CD"}[name]
    if (coefficient is None) == (force is None):
        given = "both" if coefficient is not None else "neither"
        raise ModelInputError(f"point_mass_model: {given} {symbol}= and {name}= given; give one: the "
                              f"coefficient {symbol}= (the force is {symbol} · qbar · S) or the force "
                              f"{name}= [force units]")
    if force is not None:
        return {name: _evaluate(f"{name}=", force, signals)}
    c = _evaluate(f"{symbol}=", coefficient, signals)
    return {symbol: c, name: c * signals["qbar"] * signals["S"]}


def point_mass_model(*, thrust: Spec, S: float, CL: Spec | None = None, CD: Spec | None = None,
                     lift: Spec | None = None, drag: Spec | None = None, isp: float | None = None,
                     fuel_flow: Spec | None = None, dimensions: int = 2, gravity: str = "constant",
                     units: str = "si", smooth_atmosphere: bool = True,
                     name: str = "point mass") -> PointMassModel:
    """The point-mass flight-path model (PM.1–PM.6 of the module notes).

    Each of ``CL``, ``CD``, ``lift``, ``drag``, ``thrust`` and ``fuel_flow`` is a number
    or a function ``f(s)`` of the flight signals ``s`` (a mapping: ``s["mach"]``,
    ``s["h"]``, ``s["alpha"]``, ... see :data:`SIGNALS`) returning a CasADi SX
    expression, such as an :class:`aerotraj.tables.Table` called on signals::

        thrust=lambda s: max_thrust(s["mach"], s["h"]),
        CL=lambda s: CLa(s["mach"]) * s["alpha"]

    Parameters
    ----------
    thrust : number or callable
        Thrust at full throttle [force units]; the model's thrust is ``throttle`` times it.
    S : float
        Reference area [m² or ft²] (the default of parameter ``S``), > 0.
    CL, CD : number or callable, optional
        Lift and drag coefficients (forces ``C · q̄ S``); give each or ``lift``/``drag``.
    lift, drag : number or callable, optional
        Lift and drag forces [force units], instead of coefficients.
    isp : float, optional
        Specific impulse [s] (the default of parameter ``Isp``): fuel flow ``T/(g0 Isp)``.
    fuel_flow : number or callable, optional
        Fuel mass flow [kg/s or slug/s] instead (it may use the signal ``T``); give
        ``fuel_flow=0.0`` for constant mass. Exactly one of ``isp`` and ``fuel_flow``.
    dimensions : {2, 3}
        2: states ``r h V gamma m``, controls ``alpha throttle``. 3: states ``r y h V
        gamma psi m`` and controls ``alpha mu throttle`` (bank ``mu``, heading ``psi``).
    gravity : {"constant", "inverse-square"}
        ``g = g0`` or ``g = g0 (R/(R + h))²`` (parameters ``g0``, ``R_earth``).
    units : {"si", "english"}
        ``"si"``: m, m/s, kg, N, g0 = 9.80665 m/s²; ``"english"``: ft, ft/s, slug, lbf,
        g0 = 32.174 ft/s². Angles in radians.
    smooth_atmosphere : bool
        Use the US 1976 atmosphere with its layer boundaries smoothed (default; changes
        ρ and a by less than 0.03 %, so that ρ has continuous derivatives for Ipopt; see
        :func:`aerotraj.atmosphere.standard_atmosphere`), or the exact standard.
    name : str
        Model name.

    Returns
    -------
    PointMassModel
        An ordinary model (time as independent variable) with parameters ``S``, ``g0``
        (and ``Isp``, ``R_earth`` when used) and outputs ``mach``, ``qbar``, ``rho``,
        ``a``, ``L``, ``D``, ``T``, ``fuel_flow``, ``n`` (load factor ``L/(m g)``) and
        ``CL``, ``CD`` when given as coefficients.

    Raises
    ------
    ModelInputError
        A missing or doubly given lift, drag or fuel flow (naming the field), a
        specification that asks for a signal the model has not or returns something
        other than a scalar SX expression or number, a non-positive ``S`` or ``isp``,
        or an unknown ``dimensions``, ``gravity`` or ``units``.

    Examples
    --------
    >>> model = point_mass_model(thrust=100e3, S=50.0, CL=lambda s: 3.5 * s["alpha"],
    ...                          CD=lambda s: 0.02 + 0.5 * 3.5 * s["alpha"] ** 2, isp=1600.0)
    >>> model.state_names, model.control_names
    (('r', 'h', 'V', 'gamma', 'm'), ('alpha', 'throttle'))
    """
    if dimensions not in (2, 3):
        raise ModelInputError(f"point_mass_model: dimensions must be 2 or 3, got {dimensions!r}")
    if gravity not in _GRAVITY:
        raise ModelInputError(f"point_mass_model: gravity must be 'constant' or 'inverse-square', "
                              f"got {gravity!r}")
    if units not in _UNITS:
        raise ModelInputError(f"point_mass_model: units must be 'si' or 'english', got {units!r}")
    if (isp is None) == (fuel_flow is None):
        raise ModelInputError(f"point_mass_model: {'both' if isp is not None else 'neither'} isp= and "
                              f"fuel_flow= given; give one: isp= [s] (fuel flow T/(g0 Isp)) or fuel_flow= "
                              f"[mass/s] (fuel_flow=0.0 for constant mass)")
    U = _UNITS[units]
    S = _positive("S", S, U["area"])
    isp = None if isp is None else _positive("isp", isp, "s")
    three = dimensions == 3
    L_, V_, M_, F_ = U["length"], U["speed"], U["mass"], U["force"]
    states = [Var("r", L_, "downrange"), *([Var("y", L_, "crossrange")] if three else []),
              Var("h", L_, "altitude"), Var("V", V_, "airspeed"), Var("gamma", "rad", "flight-path angle"),
              *([Var("psi", "rad", "heading")] if three else []), Var("m", M_, "mass")]
    controls = [Var("alpha", "rad", "angle of attack", 0.0), *([Var("mu", "rad", "bank angle", 0.0)] if three else []),
                Var("throttle", "", "throttle setting (thrust / full thrust)", 1.0)]
    parameters = [Var("S", U["area"], "reference area", S), Var("g0", f"{L_}/s^2", "gravity at sea level", U["g0"]),
                  *([Var("Isp", "s", "specific impulse", isp)] if isp is not None else []),
                  *([Var("R_earth", L_, "radius of the Earth", U["R"])] if gravity == "inverse-square" else [])]

    def build(sym):
        h, V, gamma, m = sym["h"], sym["V"], sym["gamma"], sym["m"]
        air = atmosphere.standard_atmosphere(h, units, smooth=smooth_atmosphere)
        g = sym["g0"] * (sym["R_earth"] / (sym["R_earth"] + h)) ** 2 if gravity == "inverse-square" else sym["g0"]
        signals = {k: sym[k] for k in ("h", "V", "gamma", "m", "r", "alpha", "throttle", "S")}
        if three:
            signals.update(mu=sym["mu"], psi=sym["psi"], y=sym["y"])
        signals.update(rho=air.rho, a=air.a, mach=V / air.a, qbar=0.5 * air.rho * V ** 2, g=g)
        forces = {**_force_or_coefficient("lift", CL, lift, signals),
                  **_force_or_coefficient("drag", CD, drag, signals)}
        T = sym["throttle"] * _evaluate("thrust=", thrust, signals)
        flow = (T / (sym["g0"] * sym["Isp"]) if isp is not None
                else _evaluate("fuel_flow=", fuel_flow, {**signals, "T": T}))
        L, D, alpha = forces["lift"], forces["drag"], sym["alpha"]
        normal = T * ca.sin(alpha) + L                                        # ⟂ velocity
        mu = sym["mu"] if three else 0.0
        rates = {"V": (T * ca.cos(alpha) - D) / m - g * ca.sin(gamma),                       # PM.1
                 "gamma": normal * ca.cos(mu) / (m * V) - g * ca.cos(gamma) / V,           # PM.2
                 "h": V * ca.sin(gamma),                                                  # PM.4
                 "r": V * ca.cos(gamma) * (ca.cos(sym["psi"]) if three else 1.0),          # PM.5
                 "m": -flow}                                                              # PM.6
        if three:
            rates["psi"] = normal * ca.sin(mu) / (m * V * ca.cos(gamma))                    # PM.3
            rates["y"] = V * ca.cos(gamma) * ca.sin(sym["psi"])                            # PM.5
        outputs = [(Var("mach", "", "Mach number"), signals["mach"]),
                   (Var("qbar", f"{F_}/{L_}^2", "dynamic pressure"), signals["qbar"]),
                   (Var("rho", U["density"], "air density (US 1976)"), air.rho),
                   (Var("a", V_, "speed of sound (US 1976)"), air.a),
                   (Var("L", F_, "lift"), L), (Var("D", F_, "drag"), D), (Var("T", F_, "thrust"), T),
                   (Var("fuel_flow", f"{M_}/s", "fuel mass flow"), flow),
                   (Var("n", "", "load factor L/(m g)"), L / (m * g))]
        outputs += [(Var(c, "", what), forces[c]) for c, what in
                    (("CL", "lift coefficient"), ("CD", "drag coefficient")) if c in forces]
        h_lo, h_hi = atmosphere.H_MIN, atmosphere.H_MAX
        if units == "english":
            h_lo, h_hi = h_lo / atmosphere.FT, h_hi / atmosphere.FT
        guards = [Guard("airspeed", V, "the airspeed V must stay positive (PM.2 divides by V)"),
                  Guard("mass", m, "the mass m must stay positive"),
                  Guard("atmosphere_low", h - h_lo, f"h must stay above {h_lo:g} {L_}, the bottom of the "
                                                   f"US 1976 atmosphere"),
                  Guard("atmosphere_high", h_hi - h, f"h must stay below {h_hi:g} {L_}, the top of the "
                                                    f"US 1976 atmosphere")]
        if three:
            guards.append(Guard("vertical_flight", ca.cos(gamma), "|gamma| must stay below 90° (PM.3 "
                                                                  "divides by cos gamma)"))
        return rates, outputs, guards

    model = make_model(name, states=states, controls=controls, parameters=parameters, build=build)
    return PointMassModel(**{k: getattr(model, k) for k in Model.__dataclass_fields__},
                          dimensions=dimensions, unit_system=units)


def _positive(name: str, value, unit: str) -> float:
    value = finite_number(value, f"point_mass_model: {name} [{unit}]", ModelInputError)
    if not value > 0:
        raise ModelInputError(f"point_mass_model: {name} must be a positive number [{unit}], got {value!r}")
    return value
