"""The launch a dispersion study flies, to the target plane: the arrow in the plane or in 3-D.

A launch is the nominal launch (speed, aimed elevation, wind, the case's K0…K4) and the
map from the deviations of the dispersed variables to the initial state and parameters
of a range-domain model (7.3.37): the span ends at the target plane ``x_f = R``, so every
sample's impact is its state there. The map is one CasADi function of the deviations,
evaluated for the batches and differentiated for the linear-covariance estimate — the
same expressions in both.

* :class:`PlanarLaunch` — 7.3.35 in the vertical plane, launch state
  :func:`aerotraj.launch.launch_state` (7.3.36 with the wind, 7.3.13); no azimuth or
  crosswind, the crossrange of every impact is zero;
* :class:`SpatialLaunch` — the six-degree-of-freedom arrow
  (:func:`aerotraj.models.projectile6dof_model`: quaternion rigid body 7.2.20 with the
  axisymmetric 7.3.33), launch state :func:`~aerotraj.models.projectile6dof.launch_state_6dof`
  with azimuth and the wind vector: the crossrange ``y_f`` at the target plane.

The mass enters through ``K0, K1, K2 = ρ S_r k / (2 m)`` (7.3.33 per unit mass): a mass
``m`` scales them by ``m_0 / m``; the moments of inertia (K3, K4) are held.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..launch import Launch3D, ProjectileLaunch, launch_state
from ..models.projectile import ARROW_7_3_4, ARROW_DATA, ProjectileCase
from ..models.projectile6dof import launch_state_6dof, projectile6dof_model
from ..models.wind import Wind, along_wind

__all__ = ["Launch", "PlanarLaunch", "SpatialLaunch", "VARIABLES", "UNITS", "DispersionError"]

#: Every variable a study may disperse, in a fixed order (its position is its random stream).
VARIABLES = ("speed", "elevation", "azimuth", "wind_x", "wind_y", "wind_z", "K0", "K1", "K2", "K3", "K4", "mass")
#: Units of the deviations.
UNITS = {"speed": "ft/s", "elevation": "rad", "azimuth": "rad", "wind_x": "ft/s", "wind_y": "ft/s",
         "wind_z": "ft/s", "K0": "1/ft", "K1": "1/ft", "K2": "1/ft", "K3": "1/ft^2", "K4": "1/ft", "mass": "slug"}


#: Samples per evaluation of the input map (its buffers are reused block after block).
MAP_BLOCK = 4096


class DispersionError(ValueError):
    """A dispersion study cannot be set up or run (the message says why and what to change)."""


class Launch:
    """The nominal launch of a projectile at a target plane, and its dispersed inputs (a base).

    Subclasses give :attr:`variables`, :attr:`signals`, :meth:`_build_model` and
    :meth:`_launch` (the initial state and parameters of the model for given values).

    Parameters
    ----------
    range : float
        Distance of the target plane [ft] (positive).
    elevation : float
        Nominal launch elevation θ0 [rad].
    case : ProjectileCase
        The projectile (default Example 7.3.4).
    height : float
        Target height above the launch point [ft].
    speed : float, optional
        Nominal launch speed relative to the ground [ft/s] (default the case's V0).
    wind_x, wind_z : float
        Nominal constant wind in Earth axes [ft/s]: the model's ``V_wx, V_wz`` (7.3.14), the
        physical vector (``wind_x`` > 0 blows toward the target, a tailwind; ``wind_z`` > 0 down).
    """

    #: The variables this model can disperse.
    variables: tuple = ()
    #: The model's final signals behind each impact result (for the accuracy check and AD).
    signals: dict = {}

    def __init__(self, range: float, elevation: float, *, case: ProjectileCase = ARROW_7_3_4, height: float = 0.0,
                 speed: float | None = None, wind_x: float = 0.0, wind_z: float = 0.0):
        for name, val in (("range", range), ("elevation", elevation), ("height", height), ("wind_x", wind_x),
                          ("wind_z", wind_z)):
            if not math.isfinite(val):
                raise DispersionError(f"{name} must be finite, got {val}")
        if not range > 0:
            raise DispersionError(f"range must be a positive distance [ft], got {range}")
        self.range, self.elevation, self.case, self.height = float(range), float(elevation), case, float(height)
        self.speed = case.V0 if speed is None else float(speed)
        if not self.speed > 0:
            raise DispersionError(f"speed must be positive [ft/s], got {self.speed}")
        self.wind_x, self.wind_z = float(wind_x), float(wind_z)
        self.mass = ARROW_DATA["W"] / case.g
        self._model = None

    @property
    def key(self) -> tuple:
        """What defines the launch: its class and data (equal keys fly the same flights)."""
        return (type(self).__name__, self.range, self.elevation, self.case, self.height, self.speed, self.wind_x,
                self.wind_z)

    def __getstate__(self):
        state = dict(self.__dict__)
        state["_model"] = None                        # rebuilt where it is used (a Dask worker)
        state.pop("_maps", None)
        return state

    @classmethod
    def aimed(cls, range: float, *, case: ProjectileCase = ARROW_7_3_4, height: float = 0.0,
              speed: float | None = None, wind: "Wind | float" = 0.0) -> "PlanarLaunch":
        """The launch aimed at the target: the low-arc bow elevation of :mod:`aerotraj.launch`.

        Parameters
        ----------
        range : float
            Target range [ft].
        case : ProjectileCase
            The projectile.
        height : float
            Target height [ft].
        speed : float, optional
            Launch speed [ft/s].
        wind : Wind or float
            The constant head- or tailwind, as :meth:`ProjectileLaunch.elevation` takes it (a
            :class:`~aerotraj.models.Wind`, or a number: the headwind [ft/s]); the launch
            keeps its vector, ``wind_x = V_wx``.

        Raises
        ------
        DispersionError
            No elevation hits the target (the launch problem's message).
        """
        hit = ProjectileLaunch(case).elevation(range, height=height, speed=speed, wind=wind)
        if not hit.success:
            raise DispersionError(f"cannot aim at the target: {hit.message}")
        return cls(range, hit.elevation, case=case, height=height, speed=speed, wind_x=along_wind(wind))

    @property
    def model(self):
        """The range-domain model (7.3.37) the samples fly (built once per object)."""
        if self._model is None:
            self._model = self._build_model()
        return self._model

    def _build_model(self):
        raise NotImplementedError

    def _launch(self, val: dict) -> tuple[dict, dict]:
        raise NotImplementedError

    @property
    def nominal(self) -> dict[str, float]:
        """The nominal value of each variable (azimuth and crosswind 0)."""
        K = self.case.constants
        return {"speed": self.speed, "elevation": self.elevation, "azimuth": 0.0, "wind_x": self.wind_x,
                "wind_y": 0.0, "wind_z": self.wind_z, **K, "mass": self.mass}

    def inputs_function(self, names: tuple) -> ca.Function:
        """``(deviations of names) -> (x0, p)`` of the range-domain model, as a CasADi Function.

        Parameters
        ----------
        names : tuple of str
            The dispersed variables, in order (a subset of :attr:`variables`).
        """
        dv = ca.SX.sym("d", len(names))
        val = {k: ca.SX(v) for k, v in self.nominal.items()}
        for i, k in enumerate(names):
            val[k] = val[k] + dv[i]
        m = self.model
        start, par = self._launch(val)
        scale = self.mass / val["mass"]                  # K0..K2 ∝ 1/m (7.3.33)
        par = {**m.defaults(), **{k: v for k, v in par.items()}, "g": self.case.g, "K0": val["K0"] * scale,
               "K1": val["K1"] * scale, "K2": val["K2"] * scale, "K3": val["K3"], "K4": val["K4"]}
        x0 = ca.vertcat(*[start[k] for k in m.state_names])
        p = ca.vertcat(*[par[k] for k in m.parameter_names])
        return ca.Function("inputs", [dv], [x0, p])

    def inputs(self, deviations: dict, n: int) -> tuple[np.ndarray, np.ndarray]:
        """``(X0 (n, nx), P (n, np))`` of ``n`` samples with the given deviations.

        Parameters
        ----------
        deviations : dict of str to ndarray (n,)
            Deviation of each dispersed variable (none: ``n`` nominal flights).
        n : int
            Number of samples.
        """
        names = tuple(deviations)
        D = np.array([np.asarray(deviations[k], dtype=float).reshape(n) for k in names]).reshape(len(names), n)
        nx, np_ = self.model.nx, self.model.np
        X0, P = np.empty((n, nx)), np.empty((n, np_))
        buf, evaluate, d, x, p = self._mapped(names)
        for a in range(0, n, MAP_BLOCK):
            b = min(a + MAP_BLOCK, n)
            d.reshape(MAP_BLOCK, len(names))[:b - a] = D[:, a:b].T
            evaluate()
            X0[a:b], P[a:b] = x.reshape(MAP_BLOCK, nx)[:b - a], p.reshape(MAP_BLOCK, np_)[:b - a]
        return X0.reshape(n, self.model.nx), P.reshape(n, self.model.np)

    def _mapped(self, names: tuple):
        """The input map over ``MAP_BLOCK`` samples with its zero-copy buffers (built once per names)."""
        cache = self.__dict__.setdefault("_maps", {})
        if names not in cache:
            fn = self.inputs_function(names).map(MAP_BLOCK)
            d, x, p = (np.zeros(fn.nnz_in(0)), np.zeros(fn.nnz_out(0)), np.zeros(fn.nnz_out(1)))
            buf, evaluate = fn.buffer()
            buf.set_arg(0, memoryview(d))
            buf.set_res(0, memoryview(x))
            buf.set_res(1, memoryview(p))
            cache[names] = (buf, evaluate, d, x, p)
        return cache[names]

    def impacts(self, final: dict) -> dict[str, np.ndarray]:
        """The results at the target plane from the final states and outputs of the flights.

        Parameters
        ----------
        final : dict of str to ndarray
            Final states and outputs of the range-domain model at ``x_f = R``.

        Returns
        -------
        dict
            ``height`` [ft] above the launch point, ``crossrange`` [ft] (zero: the vertical
            plane), ``time`` of flight [s], ``speed`` (airspeed, 7.1.2) [ft/s], ``angle``
            (flight-path angle relative to the ground) [rad].
        """
        out = {k: np.asarray(final[self.signals[k]], dtype=float) if k in self.signals else None
               for k in ("height", "crossrange", "time", "speed", "angle")}
        if out["crossrange"] is None:                    # the vertical plane
            out["crossrange"] = np.zeros_like(out["height"])
        return out


class PlanarLaunch(Launch):
    """The nominal launch of a 7.3.35 projectile in the vertical plane, and its dispersed inputs.

    Parameters as for :class:`Launch`.
    """

    variables = ("speed", "elevation", "wind_x", "wind_z", "K0", "K1", "K2", "K3", "K4", "mass")
    signals = {"height": "h", "time": "t", "speed": "V", "angle": "gamma"}

    def _build_model(self):
        """7.3.35 in range: states ``u w q t z_f theta``."""
        return self.case.model().with_independent("x_f")

    def _launch(self, val):
        start = {**launch_state(val["speed"], val["elevation"], val["wind_x"], val["wind_z"]), "t": 0.0, "z_f": 0.0}
        return start, {"V_wx": val["wind_x"], "V_wz": val["wind_z"]}


class SpatialLaunch(Launch):
    """The nominal launch of the 6-DOF arrow, and its dispersed inputs: azimuth and crosswind too.

    :meth:`aimed` gives the elevation and azimuth for a wind vector (a crosswind needs an
    azimuth); without a crosswind the aim is the vertical plane's (the 6-DOF model
    reproduces 7.3.35 there).

    Parameters
    ----------
    range, elevation
        As for :class:`Launch`.
    azimuth : float
        Nominal launch azimuth ψ0 [rad], right of ``x_f`` positive (default 0).
    wind_y : float
        Nominal crosswind ``V_wy`` [ft/s], the model's (7.3.14): from left to right positive.
    **launch
        ``case``, ``height``, ``speed``, ``wind_x``, ``wind_z`` as for :class:`Launch`.
    """

    variables = VARIABLES
    signals = {"height": "h", "crossrange": "y_f", "time": "t", "speed": "V", "angle": "gamma"}

    def __init__(self, range: float, elevation: float, *, azimuth: float = 0.0, wind_y: float = 0.0, **launch):
        super().__init__(range, elevation, **launch)
        for name, val in (("azimuth", azimuth), ("wind_y", wind_y)):
            if not math.isfinite(val):
                raise DispersionError(f"{name} must be finite, got {val}")
        self.azimuth, self.wind_y = float(azimuth), float(wind_y)

    @property
    def key(self) -> tuple:
        """What defines the launch: its class and data, azimuth and crosswind too."""
        return (*super().key, self.azimuth, self.wind_y)

    @property
    def nominal(self) -> dict[str, float]:
        """The nominal value of each variable: the aim's azimuth and the wind vector too."""
        return {**super().nominal, "azimuth": self.azimuth, "wind_y": self.wind_y}

    @classmethod
    def aimed(cls, range: float, *, case: ProjectileCase = ARROW_7_3_4, height: float = 0.0,
              speed: float | None = None, wind: "Wind | float" = 0.0) -> "SpatialLaunch":
        """The launch aimed at the target in 3-D: elevation and azimuth for the wind vector.

        Without a crosswind or vertical wind the aim is the planar low-arc elevation (the
        6-DOF arrow reproduces 7.3.35 in the vertical plane); with one it is the low-arc
        elevation and azimuth of :meth:`aerotraj.launch.Launch3D.aim`, so the nominal
        flight ends on the target.

        Parameters
        ----------
        range, case, height, speed
            As for :meth:`Launch.aimed`; the target is straight ahead (``y_f = 0``).
        wind : Wind or float
            A constant :class:`~aerotraj.models.Wind`, or a number: the headwind [ft/s].

        Raises
        ------
        DispersionError
            No aim hits the target, or the wind is not constant (the dispersed model's wind).
        """
        if not isinstance(wind, Wind):
            wind = Wind.from_vector(along_wind(wind))
        if wind.profile != "constant":
            raise DispersionError(f"wind: the dispersion flies a constant wind, got the {wind.profile!r} profile; "
                                  f"give Wind(profile='constant')")
        if wind.cross == 0.0 and wind.vertical == 0.0:
            return super().aimed(range, case=case, height=height, speed=speed, wind=wind)
        aim = Launch3D(case, wind=wind, speed=speed).aim(range, 0.0, height)
        if not aim.success:
            raise DispersionError(f"cannot aim at the target: {aim.message}")
        V_wx, V_wy, V_wz = wind.vector
        return cls(range, aim.elevation, azimuth=aim.azimuth, wind_y=V_wy, case=case, height=height, speed=speed,
                   wind_x=V_wx, wind_z=V_wz)

    def _build_model(self):
        """The 6-DOF arrow in range: states ``u v w p q r t y_f z_f e0 ex ey ez``."""
        return projectile6dof_model(self.case).with_independent("x_f")

    def _launch(self, val):
        wind = (val["wind_x"], val["wind_y"], val["wind_z"])
        start = launch_state_6dof(val["speed"], val["elevation"], val["azimuth"], wind)
        start.pop("x_f")
        return {**start, "t": 0.0}, {"V_wx": wind[0], "V_wy": wind[1], "V_wz": wind[2]}
