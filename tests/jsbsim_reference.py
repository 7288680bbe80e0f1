"""JSBSim itself as the reference for aircraft imported from JSBSim XML.

Every function here runs the installed ``jsbsim`` Python package (1.3.3) in a fresh
``FGFDMExec`` whose root directory is the package's own data (``aircraft/``,
``engine/``, ``systems/``), with JSBSim's log routed to a silent logger (its errors are
kept and raised as :class:`JSBSimError`). Nothing here imports aerotraj: these are the
numbers the importer is checked against.

What was found about JSBSim 1.3.3, and how the state is set
-----------------------------------------------------------
* **Forces and moments.** ``forces/fbx-aero-lbs`` ... ``fbz`` are the aerodynamic forces
  in body axes [lbf] (whatever axes the XML uses: LIFT/DRAG/SIDE are rotated by
  ``Tw2b``). ``moments/l-aero-lbsft`` ... ``n`` are the aerodynamic moments in body
  axes **about the CG** [lbf ft]: JSBSim sums the ROLL/PITCH/YAW functions (about the
  aerodynamic reference point) and adds ``r x F`` with ``r`` the reference point minus
  the CG in body axes (``FGAerodynamics::Run``: ``vMoments = vMomentsMRC +
  vDXYZcg * vForces``); the moments about the reference point are not a property.
  ``forces/f[bw]?-prop-lbs`` / ``moments/?-prop-lbsft`` hold the propulsion part.
* **State.** The initial-condition properties (``ic/u-fps`` ... ``ic/r-rad_sec``,
  ``ic/h-sl-ft`` (geometric, above sea level), ``ic/phi-rad`` ..., ``ic/lat-geod-deg``)
  followed by ``run_ic()``. Without wind, ``u v w`` are the aerodynamic velocities;
  the body rates the aerodynamics read are ``velocities/p-aero-rad_sec`` ... (reported).
* **Holding the surfaces.** The flight control system (``<flight_control>`` and every
  ``<system>``) is one JSBSim model, ``FGFCS``. Setting
  ``simulation/models/FGFCS/enabled`` to 0 stops it, after which ``fcs/elevator-pos-rad``,
  ``fcs/left-aileron-pos-rad``, ``fcs/right-aileron-pos-rad``, ``fcs/rudder-pos-rad``,
  ``fcs/flap-pos-deg`` ... are plain values that stay as set. With the integration
  suspended (``suspend_integration()``), ``run()`` then re-evaluates every model at the
  same state and time (dt = 0).
* **α̇ and cl².** ``aero/alphadot-rad_sec`` is computed by ``FGAuxiliary`` from the
  previous frame's ``u̇`` and ``ẇ``, and ``aero/cl-squared`` from the previous frame's
  lift; each dt = 0 pass uses the last one. :func:`aerodynamics` repeats the pass until
  α̇, β̇ and every force and moment stop changing (a fixed point: the α̇ and the lift
  that the forces themselves produce) and reports the α̇ and β̇ it used.
* **Trim.** ``simulation/do_simple_trim = 1`` is JSBSim's full trim (``FGTrim`` tFull:
  ẇ with α, u̇ with throttle, q̇ with pitch trim, v̇ with φ, ṗ with aileron, ṙ with
  rudder, heading minus track with β) at the initial condition's speed, altitude and γ.
  It raises ``TrimFailureError`` when it fails. The engines must be running
  (``propulsion/set-running = -1``). A glider has no throttle: :func:`glide_trim` solves
  JSBSim's own accelerations for α, γ and the elevator by Newton's method instead.
* **The Earth.** JSBSim flies over a rotating WGS84 Earth with J2 gravitation
  (``simulation/gravity-model`` 1). At latitude 45° the gravitation
  (``accelerations/gravity-ft_sec2``, 32.216 ft/s² near sea level) is not what a flat-Earth
  model should use: the centrifugal acceleration of the Earth's rotation takes off about
  0.05 ft/s² and tilts it by some 0.1° (``forces/fbx-weight-lbs`` is not zero at θ = 0).
  :func:`environment` measures the effective gravity JSBSim applies, the acceleration
  of the aircraft at rest relative to the Earth with no forces (aerodynamics, propulsion
  and ground reactions off), and its tilt from the geodetic vertical. A flat-Earth
  model matches JSBSim's trim when its ``g`` is that magnitude and its weight
  ``W = m g`` with JSBSim's mass. Flying north keeps the Coriolis acceleration
  (2ΩV sin 45°, 0.02 ft/s² at 170 ft/s) lateral.
* **Atmosphere.** JSBSim's US Standard Atmosphere 1976 at the geometric altitude:
  ``atmosphere/rho-slugs_ft3``, ``atmosphere/a-fps``, ``atmosphere/T-R``, ``atmosphere/P-psf``
  (reported with every result).
* **Quiet.** ``jsbsim.set_logger`` takes a :class:`jsbsim.FGLogger` subclass; the one
  here keeps the records and prints nothing (the banner, the INFO lines and the
  ``Trim Failed`` text included).
"""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass, field

import numpy as np

try:
    import jsbsim
except ImportError:                                 # pragma: no cover - test dependency
    jsbsim = None

#: Latitude of every reference run [deg] (the issue's).
LATITUDE = 45.0
#: The surfaces :func:`aerodynamics` and :func:`doublet` hold, JSBSim property -> meaning.
SURFACES = ("fcs/elevator-pos-rad", "fcs/left-aileron-pos-rad", "fcs/right-aileron-pos-rad",
            "fcs/rudder-pos-rad")
_FORCES = ("forces/fbx-aero-lbs", "forces/fby-aero-lbs", "forces/fbz-aero-lbs")
_MOMENTS = ("moments/l-aero-lbsft", "moments/m-aero-lbsft", "moments/n-aero-lbsft")
_PROP_FORCES = ("forces/fbx-prop-lbs", "forces/fby-prop-lbs", "forces/fbz-prop-lbs")
_PROP_MOMENTS = ("moments/l-prop-lbsft", "moments/m-prop-lbsft", "moments/n-prop-lbsft")
_ACCELERATIONS = ("accelerations/udot-ft_sec2", "accelerations/vdot-ft_sec2", "accelerations/wdot-ft_sec2",
                  "accelerations/pdot-rad_sec2", "accelerations/qdot-rad_sec2", "accelerations/rdot-rad_sec2")
#: What the aerodynamics read, reported with every evaluation.
_AIR_DATA = {"alpha": "aero/alpha-rad", "beta": "aero/beta-rad", "V": "velocities/vt-fps",
             "qbar": "aero/qbar-psf", "mach": "velocities/mach", "alphadot": "aero/alphadot-rad_sec",
             "betadot": "aero/betadot-rad_sec", "p_aero": "velocities/p-aero-rad_sec",
             "q_aero": "velocities/q-aero-rad_sec", "r_aero": "velocities/r-aero-rad_sec",
             "bi2vel": "aero/bi2vel", "ci2vel": "aero/ci2vel", "h_agl": "position/h-agl-ft",
             "rho": "atmosphere/rho-slugs_ft3", "a": "atmosphere/a-fps", "T_air": "atmosphere/T-R",
             "P": "atmosphere/P-psf"}


class JSBSimError(RuntimeError):
    """JSBSim refused (a model that does not load, a trim that fails); the message is JSBSim's."""


def available() -> bool:
    """True if the jsbsim package can be imported."""
    return jsbsim is not None


if jsbsim is not None:
    class _SilentLog(jsbsim.FGLogger):
        """Keeps JSBSim's log records (level, text) and prints nothing."""

        def __init__(self):
            super().__init__()
            self.records: list[tuple[int, str]] = []
            self._level = 0
            self._parts: list[str] = []

        def set_level(self, level):
            self._level, self._parts = int(level), []

        def file_location(self, filename, line):
            self._parts.append(f"[{filename}:{line}] ")

        def message(self, message):
            self._parts.append(message)

        def format(self, format):
            pass

        def flush(self):
            text = "".join(self._parts).strip()
            if text:
                self.records.append((self._level, text))
            self._parts = []

        def errors(self) -> str:
            return "; ".join(text for level, text in self.records if level >= int(jsbsim.LogLevel.WARN))


@contextlib.contextmanager
def _quiet():
    log = _SilentLog()
    jsbsim.set_logger(log)
    try:
        yield log
    finally:
        jsbsim.set_logger(_SilentLog())     # the next run starts clean; nothing is ever printed


def _new(aircraft: str, log) -> jsbsim.FGFDMExec:
    """A fresh FGFDMExec on the package's data with `aircraft` loaded."""
    if jsbsim is None:
        raise JSBSimError("the jsbsim package is not installed: pip install 'aerotraj[jsbsim]'")
    fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
    fdm.set_debug_level(0)
    if not fdm.load_model(aircraft):
        raise JSBSimError(f"JSBSim could not load {aircraft!r}: {log.errors() or 'no message'}")
    return fdm


def _set_state(fdm, *, h: float, V: float | None = None, uvw=None, pqr=(0.0, 0.0, 0.0),
               phi: float = 0.0, theta: float = 0.0, psi: float = 0.0, gamma: float | None = None,
               latitude: float = LATITUDE) -> None:
    fdm["ic/lat-geod-deg"] = latitude
    fdm["ic/long-gc-deg"] = 0.0
    fdm["ic/h-sl-ft"] = h
    fdm["ic/psi-true-rad"] = psi
    fdm["ic/phi-rad"] = phi
    fdm["ic/theta-rad"] = theta
    if uvw is not None:
        fdm["ic/u-fps"], fdm["ic/v-fps"], fdm["ic/w-fps"] = uvw
    else:
        fdm["ic/vt-fps"] = V
    if gamma is not None:
        fdm["ic/gamma-rad"] = gamma
    fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = pqr
    try:
        ok = fdm.run_ic()
    except jsbsim.BaseError as err:
        raise JSBSimError(f"JSBSim's run_ic failed: {err}") from None
    if not ok:
        raise JSBSimError("JSBSim's run_ic failed")


def _hold(fdm, surfaces: dict[str, float]) -> None:
    """Stop the FCS and the integration; set the surface positions (held from now on)."""
    fdm["simulation/models/FGFCS/enabled"] = 0
    fdm.suspend_integration()
    for name, value in surfaces.items():
        fdm[name] = value


def _read(fdm, names) -> np.ndarray:
    """The properties `names`; one that this aircraft does not have (no engine: no prop force) reads 0."""
    manager = fdm.get_property_manager()
    return np.array([fdm[name] if manager.hasNode(name) else 0.0 for name in names], dtype=float)


def _air_data(fdm) -> dict[str, float]:
    return {key: float(fdm[name]) for key, name in _AIR_DATA.items()}


def mass_properties(aircraft: str) -> dict[str, float]:
    """JSBSim's mass properties of `aircraft` as loaded (fuel and point masses included).

    Returns
    -------
    dict
        ``W`` [lbf] (JSBSim's weight, mass × 32.174), ``m`` [slug], CG ``cg_x cg_y cg_z``
        [in, structural frame: x aft, y right, z up], ``Ixx Iyy Izz Ixy Ixz Iyz``
        [slug ft²] as JSBSim reports them (body axes; JSBSim's sign of the products).
    """
    with _quiet() as log:
        fdm = _new(aircraft, log)
        _set_state(fdm, h=10000.0, V=200.0)
        names = {"W": "inertia/weight-lbs", "m": "inertia/mass-slugs", "cg_x": "inertia/cg-x-in",
                 "cg_y": "inertia/cg-y-in", "cg_z": "inertia/cg-z-in", "Ixx": "inertia/ixx-slugs_ft2",
                 "Iyy": "inertia/iyy-slugs_ft2", "Izz": "inertia/izz-slugs_ft2",
                 "Ixy": "inertia/ixy-slugs_ft2", "Ixz": "inertia/ixz-slugs_ft2", "Iyz": "inertia/iyz-slugs_ft2"}
        return {key: float(fdm[name]) for key, name in names.items()}


def environment(aircraft: str, h: float, latitude: float = LATITUDE) -> dict[str, float]:
    """The atmosphere and the effective gravity JSBSim applies at altitude `h`.

    Parameters
    ----------
    aircraft : str
        A JSBSim aircraft name (any: only its model is loaded to run the environment).
    h : float
        Geometric altitude above sea level [ft].
    latitude : float
        Geodetic latitude [deg].

    Returns
    -------
    dict
        ``rho`` [slug/ft³], ``a`` [ft/s], ``T_air`` [°R], ``P`` [psf] (JSBSim's standard
        atmosphere), ``gravitation`` [ft/s²] (``accelerations/gravity-ft_sec2``, J2), ``g``
        [ft/s²] the effective gravity: the magnitude of the acceleration of a body at rest
        relative to the Earth with no forces on it (gravitation plus the centrifugal
        acceleration of the Earth's rotation), and ``g_tilt`` [rad] its angle from the
        geodetic vertical.
    """
    with _quiet() as log:
        fdm = _new(aircraft, log)
        _set_state(fdm, h=h, uvw=(0.0, 0.0, 0.0), latitude=latitude)
        for model in ("FGAerodynamics", "FGPropulsion", "FGGroundReactions", "FGExternalReactions",
                      "FGBuoyantForces"):
            fdm[f"simulation/models/{model}/enabled"] = 0
        _hold(fdm, {})
        fdm.run()
        acc = _read(fdm, _ACCELERATIONS[:3])            # body = local NED here (φ = θ = ψ = 0)
        g = float(np.linalg.norm(acc))
        return {**{k: float(fdm[_AIR_DATA[k]]) for k in ("rho", "a", "T_air", "P")},
                "gravitation": float(fdm["accelerations/gravity-ft_sec2"]), "g": g,
                "g_tilt": math.acos(min(1.0, acc[2] / g))}


def aerodynamics(aircraft: str, *, u: float, v: float, w: float, p: float = 0.0, q: float = 0.0,
                 r: float = 0.0, h: float = 5000.0, phi: float = 0.0, theta: float = 0.0, psi: float = 0.0,
                 surfaces: dict[str, float] | None = None, properties: dict[str, float] | None = None,
                 read: tuple[str, ...] = (), latitude: float = LATITUDE) -> dict:
    """JSBSim's aerodynamic forces and moments at a state, surfaces held, engines off.

    Parameters
    ----------
    aircraft : str
        JSBSim aircraft name (``"c172p"``).
    u, v, w : float
        Body-axis velocity relative to the (still) air [ft/s].
    p, q, r : float
        Body rates relative to the Earth [rad/s].
    h : float
        Geometric altitude [ft].
    phi, theta, psi : float
        Euler angles [rad].
    surfaces : dict, optional
        Surface positions held fixed, JSBSim property -> value (``{"fcs/elevator-pos-rad":
        -0.05}``); those not given are held at 0.
    properties : dict, optional
        Other properties set after the FCS is stopped (``{"fcs/flap-pos-deg": 10,
        "gear/gear-pos-norm": 0}``).
    read : tuple of str
        More properties to report (``"aero/cl-squared"``).
    latitude : float
        Geodetic latitude [deg].

    Returns
    -------
    dict
        ``force`` (X, Y, Z) [lbf] and ``moment`` (L, M, N) about the CG [lbf ft], body
        axes; ``air``: the air data JSBSim's aerodynamics used (``alpha beta V qbar mach
        alphadot betadot p_aero q_aero r_aero bi2vel ci2vel h_agl rho a T_air P``);
        ``read``: the properties asked for; ``iterations`` of the dt = 0 pass (α̇ fixed point).
    """
    held = {name: 0.0 for name in SURFACES}
    held.update(surfaces or {})
    with _quiet() as log:
        fdm = _new(aircraft, log)
        _set_state(fdm, h=h, uvw=(u, v, w), pqr=(p, q, r), phi=phi, theta=theta, psi=psi, latitude=latitude)
        _hold(fdm, {**held, **(properties or {})})
        previous = None
        for iteration in range(1, 101):  # noqa: B007 (the count is reported after the loop)
            fdm.run()
            now = np.concatenate([[fdm["aero/alphadot-rad_sec"], fdm["aero/betadot-rad_sec"]],
                                  _read(fdm, _FORCES), _read(fdm, _MOMENTS)])
            if previous is not None and np.all(np.abs(now - previous) <= 1e-13 * (1 + np.abs(now))):
                break
            previous = now
        else:
            raise JSBSimError(f"alphadot did not settle in 100 passes at {aircraft} u={u} v={v} w={w}")
        return {"force": _read(fdm, _FORCES), "moment": _read(fdm, _MOMENTS), "air": _air_data(fdm),
                "read": {name: float(fdm[name]) for name in read}, "iterations": iteration}


@dataclass(frozen=True)
class Trim:
    """A trim JSBSim found (angles [rad], forces [lbf], lengths [in]).

    Attributes
    ----------
    aircraft, V, h : str, float, float
        The request: true airspeed [ft/s], geometric altitude [ft].
    alpha, beta, theta, phi, gamma : float
        The trimmed attitude and air angles [rad].
    elevator, left_aileron, right_aileron, rudder : float
        The surface positions ``fcs/*-pos-rad`` the FCS produced [rad].
    throttle : tuple of float
        ``fcs/throttle-pos-norm[i]`` of each engine.
    thrust : tuple of float
        ``propulsion/engine[i]/thrust-lbs`` of each engine [lbf] (along its thrust axis).
    prop_force, prop_moment : numpy.ndarray
        Total propulsion force [lbf] and moment about the CG [lbf ft], body axes.
    aero_force, aero_moment : numpy.ndarray
        Aerodynamic force [lbf] and moment about the CG [lbf ft], body axes.
    residual : numpy.ndarray
        u̇ v̇ ẇ [ft/s²], ṗ q̇ ṙ [rad/s²] left at the trim.
    m, W : float
        Mass [slug] and JSBSim's weight [lbf].
    air : dict
        The air data at the trim (as :func:`aerodynamics` reports).
    controls : dict
        The cockpit commands the trim set (``fcs/pitch-trim-cmd-norm`` ...).
    held : dict
        Every ``fcs/``, ``gear/`` and ``systems/`` property and ``aero/stall-hyst-norm``
        at the trim (an imported model holds these as parameters: flaps, the leading-edge
        flap an FCS schedules, ...).
    """

    aircraft: str
    V: float
    h: float
    alpha: float
    beta: float
    theta: float
    phi: float
    gamma: float
    elevator: float
    left_aileron: float
    right_aileron: float
    rudder: float
    throttle: tuple
    thrust: tuple
    prop_force: np.ndarray
    prop_moment: np.ndarray
    aero_force: np.ndarray
    aero_moment: np.ndarray
    residual: np.ndarray
    m: float
    W: float
    air: dict
    controls: dict = field(default_factory=dict)
    held: dict = field(default_factory=dict)

    @property
    def total_thrust(self) -> float:
        """Sum of the engines' thrust [lbf]."""
        return float(sum(self.thrust))


_COMMANDS = ("fcs/elevator-cmd-norm", "fcs/pitch-trim-cmd-norm", "fcs/aileron-cmd-norm",
             "fcs/roll-trim-cmd-norm", "fcs/rudder-cmd-norm", "fcs/yaw-trim-cmd-norm")


def _engines(fdm) -> int:
    count = 0
    while fdm.get_property_manager().hasNode(f"propulsion/engine[{count}]/thrust-lbs"):
        count += 1
    return count


def _held(fdm) -> dict[str, float]:
    """The values of every ``fcs/``, ``gear/``, ``systems/`` property and the stall hysteresis."""
    names = [line.split(" (")[0] for prefix in ("fcs/", "gear/", "systems/", "aero/stall-hyst-norm")
             for line in fdm.query_property_catalog(prefix).splitlines() if line.startswith(prefix)]
    values = {}
    for name in names:
        try:
            values[name] = float(fdm[name])
        except (KeyError, TypeError, ValueError):      # a write-only or non-numeric node
            continue
    return values


def _trim_record(fdm, aircraft: str, V: float, h: float) -> Trim:
    n = _engines(fdm)
    return Trim(aircraft=aircraft, V=V, h=h, alpha=fdm["aero/alpha-rad"], beta=fdm["aero/beta-rad"],
                theta=fdm["attitude/theta-rad"], phi=fdm["attitude/phi-rad"],
                gamma=fdm["flight-path/gamma-rad"], elevator=fdm["fcs/elevator-pos-rad"],
                left_aileron=fdm["fcs/left-aileron-pos-rad"], right_aileron=fdm["fcs/right-aileron-pos-rad"],
                rudder=fdm["fcs/rudder-pos-rad"],
                throttle=tuple(fdm[f"fcs/throttle-pos-norm[{i}]"] for i in range(n)),
                thrust=tuple(fdm[f"propulsion/engine[{i}]/thrust-lbs"] for i in range(n)),
                prop_force=_read(fdm, _PROP_FORCES), prop_moment=_read(fdm, _PROP_MOMENTS),
                aero_force=_read(fdm, _FORCES), aero_moment=_read(fdm, _MOMENTS),
                residual=_read(fdm, _ACCELERATIONS), m=fdm["inertia/mass-slugs"], W=fdm["inertia/weight-lbs"],
                air=_air_data(fdm), controls={name: float(fdm[name]) for name in _COMMANDS}, held=_held(fdm))


def _trimmed(aircraft: str, V: float, h: float, gamma: float, properties, log):
    fdm = _new(aircraft, log)
    _set_state(fdm, h=h, V=V, gamma=gamma)
    for name, value in (properties or {}).items():
        fdm[name] = value
    fdm["propulsion/set-running"] = -1
    try:
        fdm["simulation/do_simple_trim"] = 1
    except jsbsim.TrimFailureError:
        raise JSBSimError(f"JSBSim's full trim of {aircraft} at V = {V} ft/s, h = {h} ft failed: "
                          f"{log.errors() or 'no message'}") from None
    return fdm


def trim(aircraft: str, V: float, h: float, *, gamma: float = 0.0,
         properties: dict[str, float] | None = None) -> Trim:
    """JSBSim's own full trim (``simulation/do_simple_trim = 1``), heading north, latitude 45°.

    Parameters
    ----------
    aircraft : str
        JSBSim aircraft name.
    V : float
        True airspeed [ft/s].
    h : float
        Geometric altitude [ft] (well above the ground: no gear forces).
    gamma : float
        Flight-path angle [rad] (0: level).
    properties : dict, optional
        Properties set before the trim (``{"fcs/flap-cmd-norm": 0, "gear/gear-cmd-norm": 0}``).

    Returns
    -------
    Trim
    """
    with _quiet() as log:
        return _trim_record(_trimmed(aircraft, V, h, gamma, properties, log), aircraft, V, h)


def glide_trim(aircraft: str, V: float, h: float, *, guess=(0.05, -0.05, 0.0),
               properties: dict[str, float] | None = None) -> Trim:
    """Steady wings-level glide of an aircraft without engine, solved on JSBSim's accelerations.

    JSBSim's full trim needs a throttle for u̇. Here α, γ and the elevator position
    (FCS stopped, surfaces held) are found by Newton's method with central differences
    such that JSBSim's own u̇, ẇ and q̇ vanish (β = φ = p = q = r = 0, θ = α + γ).

    Parameters
    ----------
    aircraft : str
        JSBSim aircraft name (a glider).
    V : float
        True airspeed [ft/s].
    h : float
        Geometric altitude [ft].
    guess : tuple of float
        Starting α, γ, elevator [rad].
    properties : dict, optional
        Properties held with the surfaces.

    Returns
    -------
    Trim
        With no engines (``throttle`` and ``thrust`` empty).
    """
    def evaluate(z, log):
        alpha, gamma, de = z
        fdm = _new(aircraft, log)
        _set_state(fdm, h=h, uvw=(V * math.cos(alpha), 0.0, V * math.sin(alpha)), theta=alpha + gamma)
        _hold(fdm, {**{name: 0.0 for name in SURFACES}, "fcs/elevator-pos-rad": de, **(properties or {})})
        for _ in range(30):                         # α̇ settles (it is ~0 at the solution)
            fdm.run()
        return fdm, _read(fdm, _ACCELERATIONS)[[0, 2, 4]]

    z = np.array(guess, dtype=float)
    with _quiet() as log:
        for _ in range(30):
            fdm, f0 = evaluate(z, log)
            if np.all(np.abs(f0) < [1e-9, 1e-9, 1e-11]):
                break
            jac = np.empty((3, 3))
            for j in range(3):
                dz = np.zeros(3)
                dz[j] = 1e-6
                jac[:, j] = (evaluate(z + dz, log)[1] - evaluate(z - dz, log)[1]) / 2e-6
            z = z - np.linalg.solve(jac, f0)
        else:
            raise JSBSimError(f"no steady glide of {aircraft} at V = {V} ft/s, h = {h} ft (residual {f0})")
        return _trim_record(fdm, aircraft, V, h)


def _induced_velocity(V: float, thrust: float, rho: float, area: float) -> float:
    """Momentum theory (JSBSim's FGPropeller): v_i = ½(−V + √(V² + 2T/(ρA))) [ft/s]."""
    return 0.5 * (-V + math.sqrt(V * V + 2.0 * thrust / (rho * area)))


def _propeller_wash(fdm, engines: int) -> list[tuple[str, float, float]]:
    """(induced-velocity property, thrust, disc area) of each propeller, the area from the trim.

    At the trim JSBSim's propeller has ``v_i`` from its own thrust; the disc area that
    momentum theory needs is ``A = T/(2ρ v_i (V + v_i))`` there.
    """
    out = []
    for i in range(engines):
        name = f"propulsion/engine[{i}]/prop-induced-velocity_fps"
        if not fdm.get_property_manager().hasNode(name) or fdm[name] <= 0.0:
            continue
        vi, thrust = fdm[name], fdm[f"propulsion/engine[{i}]/thrust-lbs"]
        V, rho = fdm["velocities/u-aero-fps"], fdm["atmosphere/rho-slugs_ft3"]
        out.append((name, thrust, thrust / (2.0 * rho * vi * (V + vi))))
    return out


#: JSBSim's integrator code for Adams-Bashforth 4 (FGPropagate::eAdamsBashforth4).
ADAMS_BASHFORTH_4 = 5
_INTEGRATORS = ("simulation/integrator/rate/rotational", "simulation/integrator/rate/translational",
                "simulation/integrator/position/rotational", "simulation/integrator/position/translational")


def doublet(aircraft: str, V: float, h: float, *, amplitude: float = math.radians(1.0), start: float = 1.0,
            width: float = 0.5, duration: float = 10.0, hold_thrust: bool = True, dt: float = 1e-3,
            properties: dict[str, float] | None = None) -> dict[str, np.ndarray]:
    """JSBSim's response to an elevator doublet from its own trim, the surfaces held.

    After :func:`trim`, the FCS is stopped and the elevator position set to the trim
    value plus ``+amplitude`` on ``[start, start + width)``, ``−amplitude`` on ``[start +
    width, start + 2 width)``; ailerons and rudder stay at their trim positions.

    Parameters
    ----------
    aircraft : str
        JSBSim aircraft name.
    V, h : float
        Trim speed [ft/s] and altitude [ft].
    amplitude : float
        Doublet amplitude [rad] (positive first: JSBSim's positive elevator, trailing edge down).
    start, width, duration : float
        Doublet start, half-width and run length [s], rounded to whole steps (the edges
        fall on steps: the net area of the doublet, to which the speed responds, is
        exactly zero).
    hold_thrust : bool
        True: the propulsion model is stopped after the trim, so its force and moment stay
        at their trim values (an aerotraj model with a constant ``T`` sees the same), and a
        propeller's induced velocity (``prop-induced-velocity_fps``, which the c172p's
        tail reads) follows the airspeed by JSBSim's momentum theory at that thrust (the
        stopped propulsion would hold it); False: the engines keep running.
    dt : float
        JSBSim's time step [s]; every integrator is set to Adams-Bashforth 4 (JSBSim's
        default 1/120 s with Euler for the rates is 1 % off in the short period).
    properties : dict, optional
        As for :func:`trim`.

    Returns
    -------
    dict
        Arrays ``t`` [s], ``alpha`` [rad], ``q`` [rad/s], ``V`` [ft/s], ``theta`` [rad],
        ``h`` [ft], ``elevator`` [rad] and ``thrust`` [lbf] at every JSBSim step, and
        ``trim``: the :class:`Trim` it started from.
    """
    with _quiet() as log:
        fdm = _trimmed(aircraft, V, h, 0.0, properties, log)
        start_point = _trim_record(fdm, aircraft, V, h)
        fdm["simulation/models/FGFCS/enabled"] = 0
        if hold_thrust:
            fdm["simulation/models/FGPropulsion/enabled"] = 0
        fdm.set_dt(dt)
        for name in _INTEGRATORS:
            fdm[name] = ADAMS_BASHFORTH_4
        n = _engines(fdm)
        wash = _propeller_wash(fdm, n) if hold_thrust else []
        steps = round(duration / dt)
        edges = [round(start / dt), round((start + width) / dt), round((start + 2 * width) / dt)]
        rows = []
        for k in range(steps + 1):               # step k holds the elevator over [k dt, (k + 1) dt)
            offset = amplitude if edges[0] <= k < edges[1] else -amplitude if edges[1] <= k < edges[2] else 0.0
            fdm["fcs/elevator-pos-rad"] = start_point.elevator + offset
            rows.append((k * dt, fdm["aero/alpha-rad"], fdm["velocities/q-rad_sec"], fdm["velocities/vt-fps"],
                         fdm["attitude/theta-rad"], fdm["position/h-sl-ft"], fdm["fcs/elevator-pos-rad"],
                         sum(fdm[f"propulsion/engine[{i}]/thrust-lbs"] for i in range(n))))
            if k < steps:
                for name, thrust, area in wash:    # the wash follows the speed at the held thrust
                    fdm[name] = _induced_velocity(fdm["velocities/u-aero-fps"], thrust,
                                                  fdm["atmosphere/rho-slugs_ft3"], area)
                fdm.run()
        table = np.array(rows)
        keys = ("t", "alpha", "q", "V", "theta", "h", "elevator", "thrust")
        return {**{key: table[:, i] for i, key in enumerate(keys)}, "trim": start_point}
