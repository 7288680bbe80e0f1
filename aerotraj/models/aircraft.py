"""The rigid-body aircraft: a data file's stability-derivative model on the 6-DOF body.

:func:`aircraft_model` assembles :class:`~aerotraj.aero.stability.StabilityDerivatives`
with the file's weight and inertia (:class:`~aerotraj.models.flight.ConstantMass`) into
the 12-state Euler-angle model (7.2.20 + 7.3.14 + 7.3.18) or the 13-state quaternion
model. The α̇ (downwash-lag, 7.5.5) terms make the equations linear-implicit in u̇ and
ẇ; the assembly solves them exactly (no term is dropped).

The result is an :class:`AircraftModel`: an ordinary :class:`~aerotraj.model.Model`
that also carries the :class:`~aerotraj.aero.aircraft_data.AircraftData` it came from,
so consumers find the file's limits and reference flight (``model.data.limits``,
``model.data.V``) without being told twice. Transformations (``fix``,
``with_independent``, ...) keep it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..aero.aircraft_data import AircraftData, load_aircraft
from ..aero.jsbsim import JSBSimAircraft, JSBSimForces, is_jsbsim_source, load_jsbsim
from ..aero.stability import DENSITY_MODES, StabilityDerivatives
from ..model import Model
from .euler import euler_model
from .flight import ConstantMass
from .quaternion import quaternion_model

__all__ = ["ATTITUDES", "AircraftModel", "aircraft_model"]

#: Attitude representations: Euler angles (12 states) or a quaternion (13 states).
ATTITUDES = {"euler": euler_model, "quaternion": quaternion_model}


@dataclass(frozen=True, eq=False, repr=False)
class AircraftModel(Model):
    """A :class:`~aerotraj.model.Model` built from an aircraft data file.

    Parameters
    ----------
    data : AircraftData
        The file the model was built from (limits, reference flight, geometry).
    attitude : {"euler", "quaternion"}
        How attitude is carried.
    density : {"constant", "atmosphere"}
        Density parameter ``rho`` or US 1976 at h = −z_f.
    jsbsim : JSBSimAircraft or None
        The JSBSim aircraft the model was imported from (``data`` is then None).

    Other parameters are those of :class:`~aerotraj.model.Model`.
    """

    data: AircraftData | None = None
    attitude: str = "euler"
    density: str = "constant"
    jsbsim: JSBSimAircraft | None = None

    def limit_bounds(self) -> tuple:
        """The data file's limits as path bounds ``(expression, lower, upper, name)``.

        :class:`~aerotraj.ocp.problem.OptimalControlProblem` applies them unless told
        ``limits=False``: the angle of attack within ``[alpha_min, alpha_max]``, each
        deflection within ``±max``, the thrust control ``0 <= T <= T_max`` and, with
        performance data, ``T <= T_max (ρ/ρ_ref)^m`` at the density along the path
        (:meth:`~aerotraj.aero.aircraft_data.AircraftData.thrust_available`).

        Returns
        -------
        tuple of (str or casadi.SX, float or None, float or None, str)
        """
        if self.data is None:
            return ()
        lim = self.data.limits
        bounds = [("alpha", lim.alpha_min, lim.alpha_max, "limits.alpha"),
                  ("de", -lim.de_max, lim.de_max, "limits.de_max"),
                  ("da", -lim.da_max, lim.da_max, "limits.da_max"),
                  ("dr", -lim.dr_max, lim.dr_max, "limits.dr_max"),
                  ("T", 0.0, lim.T_max, "limits.T_max")]
        if self.data.performance.T_max is not None:
            rho = self["rho"]                      # the parameter, or the atmosphere's output
            bounds.append((self["T"] - self.data.thrust_available(rho), None, 0.0,
                           "performance.thrust_available"))
        return tuple(bounds)


def aircraft_model(data: AircraftData | str | Path, attitude: str = "euler",
                   density: str = "constant", name: str | None = None, *,
                   masses: dict | None = None, table_method: str = "linear",
                   thrust: str = "control") -> AircraftModel:
    """The rigid-body model of an aircraft data file or of a JSBSim aircraft.

    Parameters
    ----------
    data : AircraftData, str or pathlib.Path
        Checked data (:func:`~aerotraj.aero.aircraft_data.load_aircraft`), a built-in
        name (``"navion"``), the path of a data file, or a JSBSim aircraft:
        ``"jsbsim:NAME"`` (shipped with the jsbsim package), the path of its XML file or
        its folder (:mod:`aerotraj.aero.jsbsim`).
    attitude : {"euler", "quaternion"}
        ``"euler"``: states ``u v w p q r x_f y_f z_f phi theta psi`` (7.3.19);
        ``"quaternion"``: ``u v w p q r x_f y_f z_f e0 ex ey ez``.
    density : {"constant", "atmosphere"}
        ``"constant"``: parameter ``rho`` (default the file's ``reference.rho``);
        ``"atmosphere"``: US Standard Atmosphere 1976 at the geometric altitude
        ``h = −z_f`` (the file's ``reference.h`` is not used by the model).
    name : str, optional
        Model name (default: the airplane's name and the attitude).
    masses : dict, optional
        JSBSim aircraft only: weights [lbf] of point masses and tanks by name, replacing
        the file's (the fuel in the tanks is at its declared contents otherwise).
    table_method : {"linear", "cubic", "pchip"}
        JSBSim aircraft only: interpolation of the tables; ``"linear"`` is JSBSim's.
    thrust : {"control", "engines"}
        JSBSim aircraft only: the total thrust ``T`` as a control, or turbine engines at
        a ``throttle`` control (their thrust tables; outputs ``T`` and ``fuel_flow``).

    Returns
    -------
    AircraftModel
        Controls ``de, da, dr`` [rad] and ``T`` [lbf or N]; parameters W, g, Ixx, Iyy,
        Izz, Ixz (defaults from the file), wind V_wx V_wy V_wz (0) and, with constant
        density, ``rho``; outputs V, alpha, beta, h, gamma (+ phi, theta, psi for the
        quaternion), CL, CD, Cm, CY, Cl, Cn, qbar, T_x, n (+ rho with the atmosphere).
        Units are the file's (``english`` or ``si``). A JSBSim aircraft has instead the
        controls and parameters of :class:`~aerotraj.aero.jsbsim.forces.JSBSimForces`
        (``de da dr`` [rad], ``T`` [lbf] with engines; ``rho`` and ``a`` with constant
        density; flaps, gear, ... by property name), the weight and inertia of its mass
        balance (products of inertia included), English units.

    Examples
    --------
    >>> model = aircraft_model("navion")                 # doctest: +SKIP
    >>> model.control_names                              # doctest: +SKIP
    ('de', 'da', 'dr', 'T')
    """
    if attitude not in ATTITUDES:
        raise ValueError(f"attitude must be one of {', '.join(map(repr, ATTITUDES))}, "
                         f"got attitude={attitude!r}")
    if density not in DENSITY_MODES:
        raise ValueError(f"density must be one of {', '.join(map(repr, DENSITY_MODES))}, "
                         f"got density={density!r}")
    if is_jsbsim_source(data):
        return _jsbsim_model(load_jsbsim(data, masses), attitude, density, name, table_method, thrust)
    if masses is not None or table_method != "linear" or thrust != "control":
        raise ValueError("masses=, table_method= and thrust= apply to JSBSim aircraft only ('jsbsim:NAME' "
                         "or an XML file); leave them out for an aircraft data file")
    if not isinstance(data, AircraftData):
        data = load_aircraft(data)
    mass = ConstantMass(W=data.W, Ixx=data.Ixx, Iyy=data.Iyy, Izz=data.Izz, Ixz=data.Ixz, g=data.g)
    model = ATTITUDES[attitude](StabilityDerivatives(data, density), mass,
                                name=name or f"{data.name} ({attitude}, {density} density)",
                                units=data.units)
    return AircraftModel(**{k: getattr(model, k) for k in Model.__dataclass_fields__},
                         data=data, attitude=attitude, density=density)


def _jsbsim_model(aircraft: JSBSimAircraft, attitude: str, density: str, name: str | None,
                  table_method: str, thrust: str) -> AircraftModel:
    """The rigid-body model of an imported JSBSim aircraft (see :func:`aircraft_model`)."""
    inertia = aircraft.mass.inertia
    products = abs(inertia["Ixy"]) > 0.0 or abs(inertia["Iyz"]) > 0.0
    mass = ConstantMass(W=aircraft.mass.W, **{k: float(v) for k, v in inertia.items()}, products=products)
    forces = JSBSimForces(aircraft, density=density, table_method=table_method, thrust=thrust)
    model = ATTITUDES[attitude](forces, mass, name=name or f"{aircraft.name} (JSBSim, {attitude}, {density} density)",
                                units="english")
    return AircraftModel(**{k: getattr(model, k) for k in Model.__dataclass_fields__},
                         attitude=attitude, density=density, jsbsim=aircraft)
