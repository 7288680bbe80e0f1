"""The force model of an imported JSBSim aircraft.

:class:`JSBSimForces` translates a :class:`~aerotraj.aero.jsbsim.aircraft.JSBSimAircraft`
once into a CasADi function of the flight inputs (air-relative body velocity and rates,
their rates for α̇ and β̇, height, attitude, density and speed of sound, weight), the
controls and the parameters, and evaluates it on each :class:`~aerotraj.aero.base.FlightState`:
body force ``F`` [lbf] (aerodynamics and thrust) and moment about the CG ``M`` [ft·lbf].
No flight-control-system dynamics: the surfaces are the controls ``de da dr`` [rad],
the positions JSBSim calls ``fcs/*-pos-rad``.
"""

from __future__ import annotations

import re

import casadi as ca
import numpy as np

from ... import atmosphere
from ...model import Guard, Var
from ..base import FlightState, ForceModel
from .aerodynamics import wind_to_body
from .aircraft import JSBSimAircraft
from .functions import function_expression
from .properties import A_SL, CONTROL_DESCRIPTIONS, RHO_SL, Properties
from .tables import TABLE_METHODS
from .xml import JSBSimError

__all__ = ["DENSITY_MODES", "THRUST_MODES", "JSBSimForces"]

#: Thrust modes: the total thrust ``T`` as a control, or turbine engines at a ``throttle``.
THRUST_MODES = ("control", "engines")
#: Density modes: parameters ``rho`` and ``a``, or the US 1976 atmosphere at h = −z_f.
DENSITY_MODES = ("constant", "atmosphere")
_INPUTS = ("u", "v", "w", "p", "q", "r", "udot", "vdot", "wdot", "h", "h_agl", "h_rho", "rp_down",
           "v_north", "v_east", "v_down", "rho", "a", "W", "phi", "theta", "T")


class JSBSimForces(ForceModel):
    """Aerodynamic and thrust force and moment of a JSBSim aircraft.

    Parameters
    ----------
    aircraft : JSBSimAircraft
        The aircraft read by :func:`~aerotraj.aero.jsbsim.aircraft.load_jsbsim`.
    density : {"constant", "atmosphere"}
        ``"constant"``: parameters ``rho`` [slug/ft³] and ``a`` [ft/s] (defaults: sea
        level); ``"atmosphere"``: the US Standard Atmosphere 1976 at h = −z_f.
    table_method : {"linear", "cubic", "pchip"}
        Interpolation of the tables: ``"linear"`` is JSBSim's own (exact); the others are
        smooth for optimisation.
    thrust : {"control", "engines"}
        ``"control"``: the total thrust ``T`` [lbf] is a control, shared equally by the
        engines; ``"engines"``: turbine engines give their steady thrust at the control
        ``throttle`` (:class:`~aerotraj.aero.jsbsim.propulsion.Turbine`), with outputs
        ``T`` and ``fuel_flow``.

    Attributes
    ----------
    controls : tuple of Var
        ``de, da, dr`` [rad] and, with engines, ``T`` [lbf] (total thrust) or ``throttle``.
    parameters : tuple of Var
        ``rho, a`` (constant density) and one per flap, gear, speed-brake or other
        ``fcs/`` property the aerodynamics read, and declared properties.
    linearized_cl_squared : bool
        True if the model's ``aero/cl-squared`` is first order in α̇ (the lift has α̇ terms
        and the drag reads ``cl-squared``: exactly, the forces would be quadratic in the
        accelerations); exact at every steady state.
    """

    sideslip = "analytic"

    def __init__(self, aircraft: JSBSimAircraft, density: str = "constant", table_method: str = "linear",
                 thrust: str = "control"):
        if thrust not in THRUST_MODES:
            raise ValueError(f"thrust must be one of {', '.join(map(repr, THRUST_MODES))}, got {thrust!r}")
        if thrust == "engines":
            other = sorted({e.kind for e in aircraft.engines if e.turbine is None})
            if other or not aircraft.engines:
                raise ValueError(f"thrust='engines' needs turbine engines; {aircraft.name} has "
                                 f"{', '.join(other) or 'no engines'}: use thrust='control' (the thrust T "
                                 f"as a control)")
        if density not in DENSITY_MODES:
            raise ValueError(f"density must be one of {', '.join(map(repr, DENSITY_MODES))}, got {density!r}")
        if table_method not in TABLE_METHODS:
            raise ValueError(f"table_method must be one of {', '.join(map(repr, TABLE_METHODS))}, "
                             f"got {table_method!r}")
        self.aircraft, self.density, self.table_method, self.thrust = aircraft, density, table_method, thrust
        self.name = aircraft.name
        x = {n: ca.SX.sym(n) for n in _INPUTS}
        m, mass, aero = aircraft.metrics, aircraft.mass, aircraft.aero
        r_rp = mass.to_body(m.aero_rp)
        constants = {"metrics/Sw-sqft": m.S, "metrics/bw-ft": m.b, "metrics/cbarw-ft": m.cbar,
                     "metrics/iw-rad": m.iw, "metrics/iw-deg": np.degrees(m.iw), "metrics/Sh-sqft": m.Sh,
                     "metrics/lh-ft": m.lh, "metrics/Sv-sqft": m.Sv, "metrics/lv-ft": m.lv}
        if aero.alpha_limits:
            constants["aero/alpha-min-rad"], constants["aero/alpha-max-rad"] = aero.alpha_limits
        build = lambda node, prop: function_expression(node, prop, table_method)
        alpha = ca.atan2(x["w"], x["u"])
        beta = ca.atan2(x["v"], ca.sqrt(x["u"] ** 2 + x["w"] ** 2))
        shares: list = []                      # each engine's thrust, once the properties exist
        special = self._engine_properties(x, shares)
        props = Properties(x, constants, aero.functions, aero.declared, build, special)
        if thrust == "engines":
            shares += [e.turbine.thrust(x["T"], lambda node: build(node, props)) for e in aircraft.engines]
        else:
            shares += [x["T"] / len(aircraft.engines)] * len(aircraft.engines)
        total: dict = {}

        def force_moment():
            if not total:
                total["F"], total["M"] = aero.forces(props, build, alpha, beta, r_rp, m.cbar)
            return total["F"], total["M"]

        c2 = ca.SX.sym("cl_squared")               # stands for aero/cl-squared until the lift is known
        props.special["aero/cl-squared"] = lambda: c2
        F_aero, M_aero = force_moment()
        F_T, M_T = self._thrust(shares)
        lift_drag = wind_to_body(alpha, beta).T @ F_aero
        normal = -(wind_to_body(alpha, beta).T @ (F_aero + F_T))[2]      # total force normal to the path
        self._props = props
        controls = [Var(n, "rad", d) for n, d in CONTROL_DESCRIPTIONS.items()]
        syms = [props.control(v.name) for v in controls]
        if thrust == "engines":
            controls.append(Var("throttle", "", f"throttle position of the {len(aircraft.engines)} engine(s) "
                                                f"(0 idle, 1 military)"))
            syms.append(x["T"])
        elif aircraft.engines:
            controls.append(Var("T", "lbf", f"total thrust of the {len(aircraft.engines)} engine(s)"))
            syms.append(x["T"])
        self.controls = tuple(controls)
        own = [Var("rho", "slug/ft^3", "air density", RHO_SL), Var("a", "ft/s", "speed of sound", A_SL)] \
            if density == "constant" else []
        self.parameters = tuple(own) + tuple(v for v, _ in props.parameters.values())
        self._inputs = [x[n] for n in _INPUTS if n != "T"]
        self._param_syms = [s for _, s in props.parameters.values()]
        qbar = props("aero/qbar-psf")
        outs = [F_aero + F_T, M_aero + M_T, F_aero, M_aero,
                ca.vertcat(qbar, props("velocities/mach"), -lift_drag[2], -lift_drag[0], normal / x["W"],
                           sum(shares, 0.0), self._fuel_flow(shares))]
        exact, model = self._cl_squared(outs, c2, props, build, alpha, x)
        name = "jsbsim_" + re.sub(r"[^A-Za-z0-9]+", "_", aircraft.path.stem)
        args = [ca.vertcat(*self._inputs), ca.vertcat(*syms), ca.vertcat(*self._param_syms)]
        names = (["inputs", "controls", "parameters"], ["F", "M", "F_aero", "M_aero", "extra"])
        self._function = ca.Function(name, args, exact, *names)
        self._model_function = ca.Function(f"{name}_model", args, model, *names)
        self._control_names = [v.name for v in controls]

    def _cl_squared(self, outs, c2, props, build, alpha, x):
        """``outs`` with ``aero/cl-squared`` replaced: exactly, and as the model uses them.

        The lift coefficient squared is ``(L/(q̄ S))²`` of the lift itself. The model's
        outputs are written ``G(x, 0) + ∂G/∂a(x, 0) a`` in the accelerations ``a`` (u̇ v̇ ẇ,
        through α̇ and β̇), the linear-implicit form the model assembly solves: the same
        expressions wherever the forces are linear in α̇ and β̇. They are not where the
        lift has α̇ terms and the drag reads ``cl-squared``; the model's ``cl-squared`` is
        then first order in α̇ (exact at every steady state; JSBSim itself takes the
        previous time step's lift) and :attr:`linearized_cl_squared` is True.
        """
        aero, m = self.aircraft.aero, self.aircraft.metrics
        acc = ca.vertcat(x["udot"], x["vdot"], x["wdot"])
        self.linearized_cl_squared = False
        exact = outs
        if any(ca.depends_on(o, c2) for o in outs):
            lift = aero.lift(props, build, alpha)
            if ca.depends_on(lift, c2):
                raise JSBSimError(str(self.aircraft.path), "<axis name=\"LIFT\">",
                                  "the lift reads aero/cl-squared, which is computed from the lift: a cycle")
            exact = [ca.substitute(o, c2, (lift / (m.S * props("aero/qbar-psf"))) ** 2) for o in outs]
            self.linearized_cl_squared = bool(ca.depends_on(lift, acc))
        zero = ca.DM.zeros(3)
        model = [ca.substitute(o, acc, zero) + ca.substitute(ca.jacobian(o, acc), acc, zero) @ acc
                 if ca.depends_on(o, acc) else o for o in exact]
        return exact, model

    def _fuel_flow(self, shares) -> ca.SX:
        """Fuel flow [lbm/s] of the turbines, thrust × tsfc (0 with the thrust as a control)."""
        if self.thrust != "engines":
            return ca.SX(0.0)
        return sum((T * e.turbine.tsfc / 3600.0 for T, e in zip(shares, self.aircraft.engines)), ca.SX(0.0))

    def _engine_properties(self, x, shares: list) -> dict:
        """Properties of the engines: each one's thrust and propeller induced velocity.

        ``shares`` (each engine's thrust) is filled by the caller before any is read.
        """
        engines, mass = self.aircraft.engines, self.aircraft.mass
        out = {}
        for i, eng in enumerate(engines):
            names = [f"propulsion/engine[{i}]"] + (["propulsion/engine"] if i == 0 else [])
            r_b = mass.to_body(eng.location)
            omega = ca.vertcat(x["p"], x["q"], x["r"])
            V_local = ca.vertcat(x["u"], x["v"], x["w"]) + ca.cross(omega, ca.DM(r_b))
            V_a = ca.dot(ca.DM(eng.direction), V_local)
            for base in names:
                out[f"{base}/thrust-lbs"] = (lambda k=i: shares[k])
                if eng.diameter:
                    out[f"{base}/prop-induced-velocity_fps"] = (
                        lambda e=eng, k=i, va=V_a: e.induced_velocity(shares[k], x["rho"], va))
        return out

    def _thrust(self, shares):
        engines, mass = self.aircraft.engines, self.aircraft.mass
        F, M = ca.SX.zeros(3), ca.SX.zeros(3)
        for eng, share in zip(engines, shares):
            f = share * ca.DM(eng.direction)
            F += f
            M += ca.cross(ca.DM(mass.to_body(eng.location)), f)
        return F, M

    def _evaluate(self, s: FlightState):
        R = s.R_be
        r_rp = self.aircraft.mass.to_body(self.aircraft.metrics.aero_rp)
        if self.density == "constant":
            rho, a = s.p["rho"], s.p["a"]
        else:
            air = atmosphere.standard_atmosphere(s.height, "english", smooth=True)
            rho, a = air.rho, air.a
        wind = [s.p.get(n, 0.0) for n in ("V_wx", "V_wy", "V_wz")]
        v_e = [R[i, 0] * s.x["u"] + R[i, 1] * s.x["v"] + R[i, 2] * s.x["w"] + wind[i] for i in range(3)]
        values = {"v_north": v_e[0], "v_east": v_e[1], "v_down": v_e[2],
                  "u": s.x["u"], "v": s.x["v"], "w": s.x["w"], "p": s.x["p"], "q": s.x["q"], "r": s.x["r"],
                  "udot": s.xdot["u"], "vdot": s.xdot["v"], "wdot": s.xdot["w"],
                  "h": s.height, "h_agl": s.height, "h_rho": s.height,
                  "rp_down": R[2, 0] * r_rp[0] + R[2, 1] * r_rp[1] + R[2, 2] * r_rp[2], "rho": rho, "a": a,
                  "W": s.W, "phi": ca.atan2(R[2, 1], R[2, 2]), "theta": -ca.asin(R[2, 0])}
        inputs = ca.vertcat(*[values[n] for n in _INPUTS if n != "T"])
        controls = ca.vertcat(*[s.u[n] for n in self._control_names])
        params = ca.vertcat(*[s.p[v.name] for v, _ in self._props.parameters.values()])
        return self._model_function(inputs, controls, params), rho

    def __call__(self, state: FlightState):
        """Body force [lbf] and moment about the CG [ft·lbf].

        Parameters
        ----------
        state : FlightState
            The symbols of the flight.
        """
        out, _ = self._evaluate(state)
        return out[0], out[1]

    def outputs(self, state: FlightState) -> list[tuple[Var, ca.SX]]:
        """``qbar`` [lbf/ft²], ``mach``, ``lift``, ``drag`` [lbf], ``n``, ``CL``, ``CD`` (+ ``rho``).

        The load factor is the total force (aerodynamics and thrust) normal to the flight
        path in the plane of symmetry over the weight, ``−(T_bw F)_z / W``.

        Parameters
        ----------
        state : FlightState
            The symbols of the flight.
        """
        out, rho = self._evaluate(state)
        extra = out[4]
        result = [(Var("qbar", "lbf/ft^2", "dynamic pressure"), extra[0]), (Var("mach", "", "Mach number"), extra[1]),
                  (Var("lift", "lbf", "aerodynamic lift (wind axes)"), extra[2]),
                  (Var("drag", "lbf", "aerodynamic drag (wind axes)"), extra[3]),
                  (Var("n", "", "load factor (force normal to the path / weight)"), extra[4]),
                  (Var("CL", "", "lift coefficient, lift/(q̄ S)"), extra[2] / (extra[0] * self.aircraft.metrics.S)),
                  (Var("CD", "", "drag coefficient, drag/(q̄ S)"), extra[3] / (extra[0] * self.aircraft.metrics.S))]
        if self.thrust == "engines":
            result += [(Var("T", "lbf", "total thrust of the engines"), extra[5]),
                       (Var("fuel_flow", "lbm/s", "fuel flow, thrust x tsfc"), extra[6])]
        if self.density == "atmosphere":
            result.append((Var("rho", "slug/ft^3", "air density (US 1976)"), rho))
        return result

    def guards(self, state: FlightState) -> list[Guard]:
        """Positive forward airspeed ``u`` (α, the tables and q̄ divide by the speed).

        Parameters
        ----------
        state : FlightState
            The symbols of the flight.
        """
        guards = [Guard("positive_airspeed", state.x["u"] ** 2 + state.x["w"] ** 2 - 1e-6,
                        "the airspeed in the plane of symmetry must be positive: start from a flying state")]
        if self.density == "atmosphere":
            guards.append(Guard("atmosphere_range", state.height + 5000 / atmosphere.FT,
                                "the altitude must stay above -5 km for the standard atmosphere"))
        return guards

    @property
    def parameter_properties(self) -> dict[str, str]:
        """The JSBSim property each property parameter stands for, by parameter name."""
        return dict(self._props._parameter_props)

    def aerodynamics(self):
        """The CasADi function ``(inputs, controls, parameters) -> F, M, F_aero, M_aero, extra``.

        Its inputs are, in order, ``u v w p q r u̇ v̇ ẇ h h_agl h_ρ d v_N v_E v_D ρ a W φ θ``
        (h above sea level, h_agl above the ground and the density altitude h_ρ, all −z_f
        in the model; d the reference point's down offset from the CG [ft]; v_N v_E v_D
        the velocity relative to the ground, local axes [ft/s]); the controls; controls as :attr:`controls`; parameters
        the property parameters (without ``rho``, ``a``); ``extra`` holds q̄, Mach, lift,
        drag, the load factor, the total thrust and the fuel flow. For comparing with JSBSim at given states.
        """
        return self._function
