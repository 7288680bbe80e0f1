"""Wind for the rigid-body models: a vector in Earth axes, constant or varying with height.

The wind enters as in 7.3.14: the states u, v, w are the velocity relative to the air,
and the position rates are ``[ẋ_f, ẏ_f, ż_f] = R_be [u, v, w] + V_w``. A shot is
described in the frame of the line of fire: x_f downrange (north at azimuth ψ = 0),
y_f to the right (east), z_f down, so

* a **headwind** ``W_h > 0`` blows against the shot: ``V_wx = −W_h`` (a tailwind is
  ``W_h < 0``);
* a **crosswind** ``W_c > 0`` blows from the left to the right (toward +y_f):
  ``V_wy = +W_c``;
* a **vertical wind** ``W_v > 0`` is an updraft: ``V_wz = −W_v``.

Profiles: ``"constant"`` (the same vector everywhere: the air mass moves uniformly and
is an inertial frame, 7.1.1) or ``"power"``, the power law of the atmospheric surface
layer, ``V_w(h) = V_w,ref ((h_0 + h)/h_ref)^a`` with ``h`` the height above the launch
point (−z_f), ``h_0`` the launch height above the ground, ``h_ref`` the height at which
the wind vector is given and the exponent ``a`` (1/7 over open level ground, the
classical neutral-stability value; 0.1–0.4 from smooth to rough terrain). When the
wind varies with height, the air mass accelerates along the flight: the body-axis
velocity relative to the air obeys Newton's law (7.2.20) with the extra term
``−R_eb dV_w/dt``, ``dV_w/dt = (dV_w/dh) ḣ``, which the model assembly adds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..model import Guard, ModelInputError, Var

__all__ = ["Wind", "PROFILES", "along_wind"]

#: Wind profiles a :class:`Wind` may have.
PROFILES = ("constant", "power")


@dataclass(frozen=True)
class Wind:
    """A wind vector in the frame of the line of fire, constant or a power law of height.

    Parameters
    ----------
    head : float
        Headwind [ft/s] at the reference height, against the shot (``V_wx = −head``).
    cross : float
        Crosswind [ft/s] at the reference height, from left to right (``V_wy = +cross``).
    vertical : float
        Vertical wind [ft/s] at the reference height, upward (``V_wz = −vertical``).
    profile : {"constant", "power"}
        Constant everywhere, or ``V_w,ref ((h_0 + h)/h_ref)^a`` (see the module).
    exponent : float
        Power-law exponent ``a`` (default 1/7, open level ground).
    reference_height : float
        ``h_ref`` [ft] above the ground at which the vector is given (default 5 ft, the
        height of an archer's bow hand).
    launch_height : float
        ``h_0`` [ft] of the launch point above the ground (default 5 ft).
    """

    head: float = 0.0
    cross: float = 0.0
    vertical: float = 0.0
    profile: str = "constant"
    exponent: float = 1.0 / 7.0
    reference_height: float = 5.0
    launch_height: float = 5.0

    def __post_init__(self):
        for name in ("head", "cross", "vertical", "exponent", "reference_height", "launch_height"):
            if not math.isfinite(getattr(self, name)):
                raise ModelInputError(f"Wind: {name} must be finite, got {getattr(self, name)}")
        if self.profile not in PROFILES:
            raise ModelInputError(f"Wind: profile must be one of {PROFILES}, got {self.profile!r}")
        if self.profile == "power":
            for name in ("reference_height", "launch_height"):
                if not getattr(self, name) > 0:
                    raise ModelInputError(f"Wind: {name} must be positive for the power-law profile "
                                          f"(height above the ground), got {getattr(self, name)} ft")
            if not 0 <= self.exponent < 1:
                raise ModelInputError(f"Wind: exponent must lie in [0, 1) (1/7 over open ground), "
                                      f"got {self.exponent}")

    @classmethod
    def from_vector(cls, V_wx: float = 0.0, V_wy: float = 0.0, V_wz: float = 0.0, **profile) -> "Wind":
        """The wind of the physical vector ``V_w = (V_wx, V_wy, V_wz)`` in Earth axes (7.3.14).

        The book's sign: ``V_wx > 0`` blows toward the target (a tailwind), ``V_wy > 0`` from
        left to right, ``V_wz > 0`` down. ``Wind.from_vector(*w.vector) == w`` for every wind.

        Parameters
        ----------
        V_wx, V_wy, V_wz : float
            Components [ft/s] at the reference height, x_f downrange, y_f right, z_f down.
        **profile
            ``profile``, ``exponent``, ``reference_height``, ``launch_height`` as for :class:`Wind`.
        """
        return cls(head=-float(V_wx), cross=float(V_wy), vertical=-float(V_wz), **profile)

    @property
    def vector(self) -> tuple[float, float, float]:
        """``(V_wx, V_wy, V_wz)`` [ft/s] at the reference height, Earth axes (7.3.14)."""
        return (-float(self.head), float(self.cross), -float(self.vertical))

    def parameters(self) -> tuple[Var, ...]:
        """The wind parameters ``V_wx, V_wy, V_wz`` with this wind as their defaults."""
        what = "" if self.profile == "constant" else f" at {self.reference_height:g} ft above the ground"
        return tuple(Var(n, "ft/s", f"wind velocity{what}, {d} component", val) for n, d, val in zip(
            ("V_wx", "V_wy", "V_wz"), ("downrange (x_f)", "crossrange (y_f)", "down (z_f)"), self.vector))

    def factor(self, h):
        """Ratio of the wind at height ``h`` above the launch point to the reference wind.

        Parameters
        ----------
        h : float, array_like or casadi.SX
            Height above the launch point, −z_f [ft].
        """
        if self.profile == "constant":
            return 1.0
        above = self.launch_height + h
        if isinstance(h, (ca.SX, ca.MX)):
            return (above / self.reference_height) ** self.exponent
        return (np.asarray(above, dtype=float) / self.reference_height) ** self.exponent

    def factor_slope(self, h):
        """``d factor/dh`` [1/ft] (0 for the constant profile).

        Parameters
        ----------
        h : float or casadi.SX
            Height above the launch point [ft].
        """
        if self.profile == "constant":
            return 0.0
        return self.exponent * self.factor(h) / (self.launch_height + h)

    def at(self, h: float = 0.0) -> np.ndarray:
        """Earth-axis wind ``V_w(h)`` [ft/s] at height ``h`` above the launch point.

        Parameters
        ----------
        h : float
            Height above the launch point [ft].
        """
        return np.asarray(self.vector) * float(self.factor(float(h)))

    def guards(self, h) -> list[Guard]:
        """Where the profile holds: above the ground for the power law.

        Parameters
        ----------
        h : casadi.SX
            Height above the launch point [ft].
        """
        if self.profile == "constant":
            return []
        return [Guard("above_ground", self.launch_height + h,
                      f"the power-law wind profile needs the projectile above the ground (height above "
                      f"the launch point > −{self.launch_height:g} ft): stop the flight at the ground")]


def along_wind(wind) -> float:
    """``V_wx`` [ft/s] of the wind of a planar (x_f, z_f) shot: a :class:`Wind` or a headwind.

    The planar launch and dispersion take ``wind=`` as a :class:`Wind`; a plain number is
    kept as the documented shorthand for a headwind (``wind=5.0`` is ``Wind(head=5.0)``,
    ``V_wx = −5``). A wind the plane cannot hold is refused, not dropped.

    Parameters
    ----------
    wind : Wind or float
        The wind; a number is a headwind [ft/s], against the shot positive.

    Raises
    ------
    ModelInputError
        A crosswind, a vertical wind or a power-law profile (give them to ``Launch3D``), or a
        number that is not finite.
    """
    if not isinstance(wind, Wind):
        try:
            wind = Wind(head=float(wind))
        except (TypeError, ValueError):
            raise ModelInputError(f"wind must be an aerotraj.models.Wind or a headwind in ft/s "
                                  f"(e.g. Wind(head=5.0) or 5.0), got {wind!r}") from None
    if wind.cross != 0.0 or wind.vertical != 0.0 or wind.profile != "constant":
        raise ModelInputError(f"wind: the planar shot holds only a constant head- or tailwind, got {wind}; "
                              f"give a crosswind, a vertical wind or a power-law profile to Launch3D")
    return wind.vector[0]
