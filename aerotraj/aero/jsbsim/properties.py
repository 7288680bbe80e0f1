"""JSBSim's property names bound to the states, controls and parameters of the model.

The aerodynamics read JSBSim properties (``aero/alpha-rad``, ``fcs/elevator-pos-rad``,
``velocities/mach``, ...). :class:`Properties` gives each one an expression of the
flight inputs, JSBSim's definitions (FGAuxiliary, FGAerodynamics, FGFCS):

* air-relative body velocity ``u v w`` and rates ``p q r`` (no wind gradient: JSBSim's
  ``*-aero`` rates equal the body rates), ``V = |(u, v, w)|``, ``α = atan2(w, u)``,
  ``β = atan2(v, √(u² + w²))`` (= Phillips 7.1.4), ``q̄ = ½ρV²``, ``M = V/a``;
* the flight-path angle ``γ = atan2(−v_D, √(v_N² + v_E²))`` of the velocity over the
  ground (wind included);
* the equivalent and calibrated airspeeds (``p = ρ a²/γ``, the impact pressure
  isentropic below Mach 1, Rayleigh's pitot formula above);
* ``α̇ = (u ẇ − w u̇)/(u² + w²)``, ``β̇ = (v̇ (u² + w²) − v (u u̇ + w ẇ))/(V² √(u² + w²))``;
* ``bi2vel = b/(2V)``, ``ci2vel = c̄/(2V)``, ``h_b-cg-ft = h/b``,
  ``h_b-mac-ft = (h − d)/b`` with d the down component of the reference point's
  offset from the CG, h the height above the ground (in the model, as the altitude
  ``position/h-sl-ft``, −z_f: flat ground at sea level);
* the surfaces: ``fcs/elevator-pos-rad`` is the control ``de``, ``fcs/left-aileron-pos-rad``
  ``da`` (the right aileron ``−da``), ``fcs/rudder-pos-rad`` ``dr``;
* every other ``fcs/`` and ``gear/`` property (flaps, speed brake, spoilers, gear), the
  discrete state ``aero/stall-hyst-norm``, the outputs of the aircraft's ``<system>``
  logic (``systems/...``) and thrust-reverser angles a parameter named after it
  (``fcs/flap-pos-deg`` → ``flap_pos_deg``), held fixed;
* the file's named functions, in dependency order, and its declared
  ``<property value="...">`` as parameters.

A property that none of these covers is an error naming it, the element that reads it,
its file and line.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping

import casadi as ca

from ...model import Var
from .xml import Node

__all__ = ["CONTROLS", "CONTROL_DESCRIPTIONS", "Properties", "parameter_name"]

#: The surface controls: JSBSim property -> (control, sign).
CONTROLS = {"fcs/elevator-pos-rad": ("de", 1.0), "fcs/left-aileron-pos-rad": ("da", 1.0),
            "fcs/right-aileron-pos-rad": ("da", -1.0), "fcs/rudder-pos-rad": ("dr", 1.0)}
#: The surface controls' descriptions, in the model's order.
CONTROL_DESCRIPTIONS = {"de": "elevator position (fcs/elevator-pos-rad)",
                         "da": "aileron position (fcs/left-aileron-pos-rad; right = -da)",
                         "dr": "rudder position (fcs/rudder-pos-rad)"}
#: Parameters whose default is not 0.
_DEFAULTS = {"gear/gear-pos-norm": 1.0}
_R_DEG = 180.0 / math.pi
#: JSBSim's gas constant of air [ft²/(s² °R)], ratio of specific heats, Sutherland's law.
R_AIR = 1716.56
GAMMA = 1.4
_SUTHERLAND_BETA, _SUTHERLAND_S = 2.269690e-08, 198.72


def parameter_name(prop: str) -> str:
    """The model parameter of a JSBSim property: its last path part as an identifier.

    Parameters
    ----------
    prop : str
        Property name (``"fcs/flap-pos-deg"``).
    """
    indices = "".join(f"_{i}" for i in re.findall(r"\[(\d+)\]", prop))
    return re.sub(r"\W", "_", prop.rsplit("/", 1)[-1]) + indices


class Properties:
    """The expressions of JSBSim properties for one aircraft.

    Parameters
    ----------
    inputs : dict of str to casadi.SX
        The flight inputs: ``u v w p q r udot vdot wdot h h_agl h_rho rp_down v_north
        v_east v_down rho a W phi theta`` (``h`` above sea level, ``h_agl`` above the
        ground, ``h_rho`` the density altitude, ``v_*`` the velocity over the ground in
        local axes).
    constants : dict of str to float
        Properties with a fixed value (``metrics/Sw-sqft``, ...).
    functions : dict of str to Node
        The file's named ``<function>`` elements by property name.
    declared : dict of str to (float, Node)
        The file's ``<property value=...>`` declarations.
    build : callable
        ``build(node, prop) -> SX``: the expression of a function element.
    special : dict of str to callable, optional
        Properties computed by the caller on demand (``aero/cl-squared``).
    """

    def __init__(self, inputs: Mapping[str, ca.SX], constants: Mapping[str, float],
                 functions: Mapping[str, Node], declared: Mapping[str, tuple[float, Node]],
                 build: Callable, special: Mapping[str, Callable[[], ca.SX]] | None = None):
        self.inputs = inputs
        self.constants = dict(constants)
        self.functions = functions
        self.declared = declared
        self.build = build
        self.special = dict(special or {})
        self.controls: dict[str, ca.SX] = {}
        self.parameters: dict[str, tuple[Var, ca.SX]] = {}
        self._parameter_props: dict[str, str] = {}
        self._cache: dict[str, ca.SX] = {}
        self._busy: list[str] = []
        self._flight = self._flight_properties()

    def control(self, name: str) -> ca.SX:
        """The symbol of surface control ``name`` (``de``, ``da`` or ``dr``), made on first use.

        Parameters
        ----------
        name : str
            Control name.
        """
        if name not in self.controls:
            self.controls[name] = ca.SX.sym(name)
        return self.controls[name]

    def parameter(self, prop: str, default: float, description: str = "") -> ca.SX:
        """The symbol of the parameter standing for property ``prop``, made on first use.

        Parameters
        ----------
        prop : str
            JSBSim property name.
        default : float
            Default value.
        description : str
            For the parameter's description (default: the property name).
        """
        name = parameter_name(prop)
        if name in self.parameters and self._parameter_props[name] != prop:
            name = re.sub(r"\W", "_", prop)                  # two properties end alike
        if name in self.parameters:
            return self.parameters[name][1]
        self._parameter_props[name] = prop
        unit = "rad" if prop.endswith("-rad") else "deg" if prop.endswith("-deg") else ""
        var = Var(name, unit, description or f"JSBSim property {prop}", default)
        self.parameters[name] = (var, ca.SX.sym(name))
        return self.parameters[name][1]

    def __call__(self, prop: str, node: Node | None = None) -> ca.SX:
        """The expression of property ``prop``.

        Parameters
        ----------
        prop : str
            JSBSim property name.
        node : Node, optional
            The element that reads it (for the error message).

        Raises
        ------
        JSBSimError
            If the property is unknown, or functions depend on each other in a cycle.
        """
        if prop in self._cache:
            return self._cache[prop]
        if prop in self._busy:
            cycle = " -> ".join(self._busy[self._busy.index(prop):] + [prop])
            where = node if node is not None else self.functions.get(prop)
            raise where.error(f"functions depend on each other in a cycle: {cycle}")
        self._busy.append(prop)
        try:
            value = self._resolve(prop, node)
        finally:
            self._busy.pop()
        self._cache[prop] = value
        return value

    def _resolve(self, prop: str, node: Node | None) -> ca.SX:
        if prop in self.functions:
            return self.build(self.functions[prop], self)
        if prop in self.special:
            return self.special[prop]()
        if prop in self.constants:
            return ca.SX(self.constants[prop])
        if prop in self._flight:
            return self._flight[prop]()
        if prop in CONTROLS:
            name, sign = CONTROLS[prop]
            return sign * self.control(name)
        mag = re.fullmatch(r"fcs/mag-(elevator|left-aileron|right-aileron|rudder)-pos-rad", prop)
        if mag:
            return ca.fabs(self(f"fcs/{mag.group(1)}-pos-rad", node))
        if prop in self.declared:
            return self.parameter(prop, self.declared[prop][0])
        if prop.startswith(("fcs/", "gear/")) or prop == "aero/stall-hyst-norm":
            return self.parameter(prop, _DEFAULTS.get(prop, 0.0))
        if prop.startswith("systems/"):
            return self.parameter(prop, 0.0, f"output of the aircraft's <system> logic {prop}, held fixed")
        if re.fullmatch(r"propulsion/engine(\[\d+\])?/reverser-angle-rad", prop):
            return self.parameter(prop, 0.0, f"thrust-reverser angle {prop} (0: stowed)")
        what = f"property {prop!r} is not one the importer can bind (not a flight quantity, " \
               f"surface, flap/gear parameter, or a function defined in the aerodynamics)"
        if node is None:
            raise ValueError(what)
        raise node.error(what)

    def _flight_properties(self) -> dict[str, Callable[[], ca.SX]]:
        x = self.inputs
        u, v, w = x["u"], x["v"], x["w"]
        uw2 = u**2 + w**2
        V = ca.sqrt(uw2 + v**2)
        qbar = 0.5 * x["rho"] * V**2
        c = self.constants
        T = x["a"] ** 2 / (GAMMA * R_AIR)                          # temperature [°R] from a
        mu = _SUTHERLAND_BETA * T**1.5 / (T + _SUTHERLAND_S)        # viscosity [slug/(ft s)]
        alpha, beta = ca.atan2(w, u), ca.atan2(v, ca.sqrt(uw2))
        rates = {"p": x["p"], "q": x["q"], "r": x["r"]}
        out: dict[str, Callable[[], ca.SX]] = {
            "aero/alpha-rad": lambda: alpha, "aero/alpha-deg": lambda: alpha * _R_DEG,
            "aero/beta-rad": lambda: beta, "aero/beta-deg": lambda: beta * _R_DEG,
            "aero/mag-beta-rad": lambda: ca.fabs(beta), "aero/mag-beta-deg": lambda: ca.fabs(beta) * _R_DEG,
            "aero/alphadot-rad_sec": lambda: (u * x["wdot"] - w * x["udot"]) / uw2,
            "aero/alphadot-deg_sec": lambda: (u * x["wdot"] - w * x["udot"]) / uw2 * _R_DEG,
            "aero/betadot-rad_sec": lambda: (x["vdot"] * uw2 - v * (u * x["udot"] + w * x["wdot"]))
            / (V**2 * ca.sqrt(uw2)),
            "aero/qbar-psf": lambda: qbar, "aero/qbar-area": lambda: qbar * c["metrics/Sw-sqft"],
            "aero/bi2vel": lambda: c["metrics/bw-ft"] / (2 * V),
            "aero/ci2vel": lambda: c["metrics/cbarw-ft"] / (2 * V),
            "aero/alpha-wing-rad": lambda: alpha + c["metrics/iw-rad"],
            "aero/h_b-cg-ft": lambda: x["h_agl"] / c["metrics/bw-ft"],
            "aero/h_b-mac-ft": lambda: (x["h_agl"] - x["rp_down"]) / c["metrics/bw-ft"],
            "aero/Re": lambda: V * c["metrics/cbarw-ft"] * x["rho"] / mu,
            "velocities/vt-fps": lambda: V, "velocities/mach": lambda: V / x["a"],
            "velocities/ve-fps": lambda: V * ca.sqrt(x["rho"] / RHO_SL),
            "velocities/ve-kts": lambda: V * ca.sqrt(x["rho"] / RHO_SL) / KTS,
            "velocities/vc-fps": lambda: _calibrated(V / x["a"], x["rho"] * x["a"] ** 2 / GAMMA),
            "velocities/vc-kts": lambda: _calibrated(V / x["a"], x["rho"] * x["a"] ** 2 / GAMMA) / KTS,
            "atmosphere/rho-slugs_ft3": lambda: x["rho"], "atmosphere/a-fps": lambda: x["a"],
            "flight-path/gamma-rad": lambda: ca.atan2(-x["v_down"], ca.sqrt(x["v_north"] ** 2 + x["v_east"] ** 2)),
            "velocities/v-down-fps": lambda: x["v_down"], "velocities/v-north-fps": lambda: x["v_north"],
            "velocities/v-east-fps": lambda: x["v_east"],
            "atmosphere/T-R": lambda: T, "atmosphere/density-altitude": lambda: x["h_rho"],
            "inertia/weight-lbs": lambda: x["W"], "inertia/mass-slugs": lambda: x["W"] / 32.174049,
            "position/h-sl-ft": lambda: x["h"], "position/h-agl-ft": lambda: x["h_agl"],
            "attitude/phi-rad": lambda: x["phi"], "attitude/roll-rad": lambda: x["phi"],
            "attitude/theta-rad": lambda: x["theta"], "attitude/pitch-rad": lambda: x["theta"],
        }
        for axis, sym in zip("uvw", (u, v, w)):
            out[f"velocities/{axis}-aero-fps"] = (lambda s=sym: s)
        for name, sym in rates.items():
            for form in (f"velocities/{name}-aero-rad_sec", f"velocities/{name}-rad_sec"):
                out[form] = (lambda s=sym: s)
            for form in (f"velocities/{name}-aero-deg_sec", f"velocities/{name}-deg_sec"):
                out[form] = (lambda s=sym: s * _R_DEG)
        return out


#: JSBSim's sea-level standard density [slug/ft³], pressure [lbf/ft²], speed of sound
#: [ft/s], and the knot [ft/s].
RHO_SL = 0.0023768907688269184
P_SL = 2116.228
A_SL = 1116.4485575897318
KTS = 1852.0 / 0.3048 / 3600.0


def _calibrated(mach, p):
    """Calibrated airspeed [ft/s] at Mach ``mach`` and static pressure ``p`` [lbf/ft²].

    The impact pressure ``q_c`` is isentropic below Mach 1 and behind a normal shock
    (Rayleigh's pitot formula) above; the calibrated speed is the sea-level speed with
    the same impact pressure, ``a₀ √(5 ((q_c/p₀ + 1)^(2/7) − 1))`` (exact while that speed
    is subsonic).
    """
    total = ca.if_else(mach < 1.0, p * (1.0 + 0.2 * mach**2) ** 3.5,
                       p * 166.92158009316827 * mach**7 / ca.fmax(7.0 * mach**2 - 1.0, 1e-12) ** 2.5)
    return A_SL * ca.sqrt(5.0 * ((( total - p) / P_SL + 1.0) ** (2.0 / 7.0) - 1.0))
