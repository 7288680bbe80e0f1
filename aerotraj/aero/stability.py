"""A stability-derivative (coefficient) aircraft model read from an aircraft data file.

The coefficient model is the one written out below (the file format is that of
:mod:`aerotraj.aero.aircraft_data`). Body axes coincide with the stability axes of the
reference flight. With ``V = |(u, v, w)|`` (7.1.2), ``α = atan2(w, u)`` (7.1.3), β by
the file's ``sideslip`` (7.1.4 analytic or 7.1.5 experimental), ``q̄ = ½ρV²`` and ::

    û = (V − V_ref)/V_ref     p̂ = p b/(2V)    q̂ = q c̄/(2V)    r̂ = r b/(2V)
    α̇ = (u ẇ − w u̇)/(u² + w²)                 α̇̂ = α̇ c̄/(2V)

the coefficients are ::

    CL = CL0 + CL_alpha α + CL_alphadot α̇̂ + CL_q q̂ + CL_u û + CL_de δe
    CD = CD0 + CD_alpha α + CD_alpha2 α² + CD_u û
    Cm = Cm0 + Cm_alpha α + Cm_alphadot α̇̂ + Cm_q q̂ + Cm_u û + Cm_de δe
    CY = CY_beta β + CY_p p̂ + CY_r r̂ + CY_da δa + CY_dr δr
    Cl = Cl_beta β + Cl_p p̂ + Cl_r r̂ + Cl_da δa + Cl_dr δr
    Cn = Cn_beta β + Cn_p p̂ + Cn_r r̂ + Cn_da δa + Cn_dr δr

and the body-axis force and moment about the CG are ::

    X = q̄S(−CD cos α + CL sin α) + T_x     Y = q̄S CY      Z = q̄S(−CD sin α − CL cos α)
    L = q̄Sb Cl                            M = q̄Sc̄ Cm     N = q̄Sb Cn

with the thrust along x_b through the CG, ``T_x = T (V/V_ref)^k`` (k the file's
``thrust.speed_exponent``: 0 constant thrust, −1 constant power).

A coefficient given as a table (:class:`~aerotraj.aero.aircraft_data.TabulatedCoefficient`)
takes, in its place, its table's value at the flight: α, β, the Mach number
``V / a(h)`` (speed of sound of the US Standard Atmosphere 1976 at ``h = −z_f``), the
altitude ``h``, the controls ``de, da, dr, T`` or the body rates ``p, q, r``; the term
keeps its factor. The tables are CasADi expressions like the rest of the model, so
simulation, trim, optimisation and linearization see them unchanged and differentiate
them exactly.

The α̇ terms (downwash lag, Phillips 7.5.5) make the force depend on the accelerations
u̇ and ẇ; they are written with the placeholders of :attr:`FlightState.alpha_dot`, and
the model assembly (:func:`aerotraj.models.assemble.assemble`) solves the resulting
linear-implicit equations exactly.
"""

from __future__ import annotations

import casadi as ca

from .. import atmosphere
from ..model import Guard, Var
from .aircraft_data import AircraftData, TabulatedCoefficient
from .base import FlightState, ForceModel

__all__ = ["StabilityDerivatives", "DENSITY_MODES"]

#: Ways of obtaining the air density: the file's constant reference density (as the
#: parameter ``rho``) or the US Standard Atmosphere 1976 at h = −z_f.
DENSITY_MODES = ("constant", "atmosphere")

#: Smallest u² + w² [ft²/s² or m²/s²] at which the model evaluates (α̇ divides by it).
MIN_SPEED_SQUARED = 1e-6


class StabilityDerivatives(ForceModel):
    """Forces and moments of the stability-derivative model of an aircraft data file.

    Parameters
    ----------
    data : AircraftData
        The checked data file (:func:`aerotraj.aero.aircraft_data.load_aircraft`).
    density : {"constant", "atmosphere"}
        ``"constant"``: the density is the parameter ``rho`` [slug/ft³ or kg/m³],
        default the file's ``reference.rho``. ``"atmosphere"``: the density of the US
        Standard Atmosphere 1976 (:mod:`aerotraj.atmosphere`, smooth variant, so the
        model can sit inside an NLP) at the geometric altitude ``h = −z_f`` [ft or m];
        the file's ``reference.h`` is then only a starting altitude for the caller
        (trim conditions give their own h). The altitude must stay in the model's
        range (−5 km to 86 km), which a guard enforces.

    Attributes
    ----------
    controls : tuple of Var
        ``de, da, dr`` [rad] (elevator, aileron, rudder) and ``T`` [lbf or N], the
        thrust at V_ref.
    parameters : tuple of Var
        ``rho`` with ``density="constant"``, none otherwise.

    Notes
    -----
    Outputs (see :meth:`outputs`): the six coefficients, the dynamic pressure ``qbar``,
    the thrust force ``T_x``, the load factor ``n`` and, with the atmosphere, ``rho``.
    """

    def __init__(self, data: AircraftData, density: str = "constant"):
        if not isinstance(data, AircraftData):
            raise TypeError(f"StabilityDerivatives needs an AircraftData (from load_aircraft), "
                            f"got {type(data).__name__}")
        if density not in DENSITY_MODES:
            raise ValueError(f"density must be one of {', '.join(map(repr, DENSITY_MODES))}, "
                             f"got density={density!r}")
        self.data = data
        self.density = density
        self.name = f"stability derivatives, {data.name}"
        self.sideslip = data.sideslip
        self.controls = (
            Var("de", "rad", "elevator deflection (positive trailing edge down)"),
            Var("da", "rad", "aileron deflection"),
            Var("dr", "rad", "rudder deflection"),
            Var("T", "lbf", "thrust along x_b at V_ref (T_x = T (V/V_ref)^k)"),
        )
        self.parameters = ((Var("rho", "slug/ft^3", "air density", data.rho),)
                           if density == "constant" else ())
        tables = (*data.coefficients.values(), data.performance.T_max)    # the thrust bounds T
        self._tables_over = frozenset(name for value in tables
                                      if isinstance(value, TabulatedCoefficient) for name in value.over)

    def _flight_variable(self, s: FlightState, name: str) -> ca.SX:
        """The flight variable ``name`` of a table (:data:`~aerotraj.aero.aircraft_data.TABLE_VARIABLES`)."""
        if name == "mach":
            return s.V / atmosphere.standard_atmosphere(s.height, self.data.units, smooth=True).a
        if name in ("alpha", "beta"):
            return getattr(s, name)
        if name == "h":
            return s.height
        return s.u[name] if name in s.u else s.x[name]

    # -- the coefficient model -------------------------------------------------------------
    def rho(self, s: FlightState) -> ca.SX:
        """Air density [slug/ft³ or kg/m³]: the parameter, or US 1976 at h = −z_f.

        Parameters
        ----------
        s : FlightState
            The symbols of the flight (states, controls, parameters, V, α, β, ...).
        """
        if self.density == "constant":
            return s.p["rho"]
        return atmosphere.density(s.height, self.data.units, smooth=True)

    def coefficients(self, s: FlightState) -> dict[str, ca.SX]:
        """CL, CD, Cm, CY, Cl, Cn (README coefficient model) as expressions of the state.

        The α̇ terms use :attr:`FlightState.alpha_dot`, i.e. the acceleration
        placeholders; the assembly replaces them by the exact solution.

        Parameters
        ----------
        s : FlightState
            The symbols of the flight (states, controls, parameters, V, α, β, ...).
        """
        d = self.data
        flight = {name: self._flight_variable(s, name) for name in sorted(self._tables_over)}
        c = {name: value.at(flight) if isinstance(value, TabulatedCoefficient) else value
             for name, value in d.coefficients.items()}
        V, alpha, beta = s.V, s.alpha, s.beta
        u_hat = (V - d.V) / d.V
        p_hat = s.x["p"] * d.b / (2 * V)
        q_hat = s.x["q"] * d.cbar / (2 * V)
        r_hat = s.x["r"] * d.b / (2 * V)
        alphadot_hat = s.alpha_dot * d.cbar / (2 * V)
        de, da, dr = s.u["de"], s.u["da"], s.u["dr"]
        return {
            "CL": (c["CL0"] + c["CL_alpha"] * alpha + c["CL_alphadot"] * alphadot_hat
                   + c["CL_q"] * q_hat + c["CL_u"] * u_hat + c["CL_de"] * de),
            "CD": c["CD0"] + c["CD_alpha"] * alpha + c["CD_alpha2"] * alpha**2 + c["CD_u"] * u_hat,
            "Cm": (c["Cm0"] + c["Cm_alpha"] * alpha + c["Cm_alphadot"] * alphadot_hat
                   + c["Cm_q"] * q_hat + c["Cm_u"] * u_hat + c["Cm_de"] * de),
            "CY": (c["CY_beta"] * beta + c["CY_p"] * p_hat + c["CY_r"] * r_hat
                   + c["CY_da"] * da + c["CY_dr"] * dr),
            "Cl": (c["Cl_beta"] * beta + c["Cl_p"] * p_hat + c["Cl_r"] * r_hat
                   + c["Cl_da"] * da + c["Cl_dr"] * dr),
            "Cn": (c["Cn_beta"] * beta + c["Cn_p"] * p_hat + c["Cn_r"] * r_hat
                   + c["Cn_da"] * da + c["Cn_dr"] * dr),
        }

    def thrust(self, s: FlightState) -> ca.SX:
        """Thrust force along x_b, ``T_x = T (V/V_ref)^k`` [lbf or N].

        Parameters
        ----------
        s : FlightState
            The symbols of the flight (states, controls, parameters, V, α, β, ...).
        """
        k = self.data.thrust_speed_exponent
        return s.u["T"] if k == 0.0 else s.u["T"] * (s.V / self.data.V) ** k

    def dynamic_pressure(self, s: FlightState) -> ca.SX:
        """``q̄ = ½ ρ V²`` [lbf/ft² or N/m²].

        Parameters
        ----------
        s : FlightState
            The symbols of the flight (states, controls, parameters, V, α, β, ...).
        """
        return 0.5 * self.rho(s) * s.V**2

    def __call__(self, s: FlightState) -> tuple[ca.SX, ca.SX]:
        """Body-axis force (X, Y, Z) incl. thrust [lbf or N] and moment (L, M, N) [ft·lbf or N·m]."""
        d, C = self.data, self.coefficients(s)
        qS = self.dynamic_pressure(s) * d.S
        ca_, sa = ca.cos(s.alpha), ca.sin(s.alpha)
        X = qS * (-C["CD"] * ca_ + C["CL"] * sa) + self.thrust(s)
        Y = qS * C["CY"]
        Z = qS * (-C["CD"] * sa - C["CL"] * ca_)
        return ca.vertcat(X, Y, Z), ca.vertcat(qS * d.b * C["Cl"], qS * d.cbar * C["Cm"],
                                               qS * d.b * C["Cn"])

    def outputs(self, s: FlightState) -> list[tuple[Var, ca.SX]]:
        """Coefficients, ``qbar``, ``T_x``, load factor ``n`` (and ``rho`` with the atmosphere).

        The load factor is the force normal to the flight path in the plane of symmetry
        per unit weight, ``n = (L + T_x sin α)/W`` with the lift ``L = q̄ S CL``: the
        component of aerodynamic force plus thrust along −z of the stability axes. It is
        exactly ``cos γ`` in a steady wings-level climb and 1 in level flight.

        Parameters
        ----------
        s : FlightState
            The symbols of the flight (states, controls, parameters, V, α, β, ...).
        """
        C = self.coefficients(s)
        qbar, T_x = self.dynamic_pressure(s), self.thrust(s)
        n = (qbar * self.data.S * C["CL"] + T_x * ca.sin(s.alpha)) / s.W
        described = {
            "CL": "lift coefficient", "CD": "drag coefficient", "Cm": "pitching-moment coefficient",
            "CY": "side-force coefficient", "Cl": "rolling-moment coefficient",
            "Cn": "yawing-moment coefficient",
        }
        out = [(Var(k, "", text), C[k]) for k, text in described.items()]
        out += [(Var("qbar", "lbf/ft^2", "dynamic pressure ½ρV²"), qbar),
                (Var("T_x", "lbf", "thrust force along x_b"), T_x),
                (Var("n", "", "load factor (L + T_x sin α)/W, normal to the flight path"), n)]
        if self.density == "atmosphere":
            out.append((Var("rho", "slug/ft^3", "air density, US 1976 at h = -z_f"), self.rho(s)))
        return out

    def guards(self, s: FlightState) -> list[Guard]:
        """Positive airspeed in the plane of symmetry; altitude within the atmosphere model.

        Parameters
        ----------
        s : FlightState
            The symbols of the flight (states, controls, parameters, V, α, β, ...).
        """
        u, w = s.x["u"], s.x["w"]
        guards = [Guard("airspeed_xz", u**2 + w**2 - MIN_SPEED_SQUARED,
                        "the stability-derivative model needs u² + w² > 0 (α, α̇ and the "
                        "non-dimensional rates divide by the airspeed): give a positive airspeed")]
        if self.density == "atmosphere" or "mach" in self._tables_over:
            scale = 1.0 if self.data.units == "si" else atmosphere.FT
            lo, hi = atmosphere.H_MIN / scale, atmosphere.H_MAX / scale
            unit = "m" if self.data.units == "si" else "ft"
            text = (f"the altitude h = -z_f must lie in [{lo:g}, {hi:g}] {unit}, the range of the "
                    "US Standard Atmosphere 1976"
                    + ("; use density='constant' outside it" if self.density == "atmosphere"
                       else " (a coefficient is tabulated over mach)"))
            guards += [Guard("atmosphere_floor", s.height - lo, text),
                       Guard("atmosphere_ceiling", hi - s.height, text)]
        return guards
