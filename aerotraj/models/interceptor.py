"""Bryson's supersonic interceptor: the point-mass data of the minimum-time-to-climb problem.

The aircraft of Bryson, Desai & Hoffman, "Energy-state approximations in performance
optimization of supersonic aircraft", *J. Aircraft* 6 (6), 1969 — an F-4 with two J79
engines — in the metric form of the dymos example ``dymos/examples/min_time_climb``
(OpenMDAO/dymos, Apache-2.0; files ``aero/cd0_comp.py``, ``aero/cla_comp.py``,
``aero/kappa_comp.py``, ``prop/max_thrust_comp.py``, ``prop/mdot_comp.py`` and
``test/test_ex_min_time_climb.py``), transcribed here as data:

* full thrust of the two engines over altitude (0–70 000 ft) and Mach (0–1.8), the
  table ``THRUST_LBF`` [lbf] (dymos interpolates it with a cubic spline; so does
  :data:`THRUST`, an :class:`~aerotraj.tables.Table` in SI units);
* lift and drag ``C_L = C_Lα(M) α``, ``C_D = C_D0(M) + κ(M) C_Lα(M) α²`` with the fits
  over Mach of :func:`cd0`, :func:`cla` and :func:`kappa` (tanh steps through the
  transonic drag rise, straight lines above M = 1.15);
* reference area S = 49.2386 m², specific impulse 1600 s (fuel flow ``T/(g0 Isp)``);
* the climb of :data:`CLIMB`: from h = 100 m, V = 135.964 m/s, level, m = 19 030.468 kg
  to h = 20 km, M = 1, level, with −8° ≤ α ≤ 8°, 100 m ≤ h ≤ 20 km, 0.1 ≤ M ≤ 1.8.

dymos's test accepts the minimum time within 2 % of 321.0 s ("an externally verified
solution").
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..atmosphere import FT, LBF
from ..tables import Table
from .point_mass import PointMassModel, point_mass_model

__all__ = ["interceptor_model", "cd0", "cla", "kappa", "THRUST", "THRUST_LBF", "THRUST_ALTITUDES_FT",
           "THRUST_MACH", "CLIMB", "MIN_TIME_DYMOS"]

#: Breakpoints of the thrust table: altitude [ft] and Mach number.
THRUST_ALTITUDES_FT = np.array([0.0, 5e3, 10e3, 15e3, 20e3, 25e3, 30e3, 40e3, 50e3, 70e3])
THRUST_MACH = np.array([0.0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8])
#: Full thrust of both engines [lbf]: row i at altitude i, column j at Mach j (dymos ``THR_DATA``).
THRUST_LBF = np.array([
    [30210.0, 26880.064, 28242.384, 31584.864, 34915.024, 36960.0, 37166.544, 35701.024, 33449.424, 32017.344],
    [28391.175, 25005.861467, 25144.153572, 27434.067627, 30723.757952, 34081.516875, 36795.774732,
     38375.099867, 38548.198632, 37263.915387],
    [24464.8, 22128.759472, 22005.577152, 23722.970032, 26812.239232, 30708.27, 34749.531712, 38178.077872,
     40139.546112, 39683.158192],
    [19553.925, 18777.500827, 18952.033332, 20404.355787, 23187.984112, 27083.116875, 31596.635292,
     35962.103227, 39139.767192, 39816.556347],
    [14554.8, 15375.527552, 16080.162432, 17434.192512, 19854.691712, 23410.32, 27821.323392, 32459.533952,
     36348.369792, 38162.835072],
    [10136.875, 12240.980875, 13457.8665, 14771.630875, 16812.244, 19855.546875, 23823.2515, 28282.940875,
     32448.069, 35177.960875],
    [6742.8, 9586.701232, 11124.309312, 12379.004592, 14056.705792, 16545.87, 19917.492672, 23925.107632,
     28004.787072, 31275.141552],
    [3662.8, 6043.800832, 7336.374912, 8268.808192, 9371.531392, 10977.12, 13220.294272, 16037.919232,
     19169.004672, 22154.705152],
    [4320.0, 4343.534, 4454.904, 4865.934, 5691.344, 6948.75, 8558.664, 10344.494, 12032.544, 13252.014],
    [-5277.2, -3566.331728, -1933.530048, -513.881168, 609.260032, 1404.27, 1891.256512, 2142.058672,
     2280.246912, 2481.122992]])

#: The full thrust [N] over altitude [m] and Mach: a cubic (C²) table, so that Ipopt sees
#: continuous second derivatives (linear lookups' gradients jump at every breakpoint).
THRUST = Table("interceptor full thrust", [THRUST_ALTITUDES_FT * FT, THRUST_MACH], THRUST_LBF * LBF,
               method="cubic")

#: Reference area [m²] and specific impulse [s].
S_REF, ISP = 49.2386, 1600.0

#: The climb: initial state, final conditions and path limits (SI units, radians).
CLIMB = {"initial": {"r": 0.0, "h": 100.0, "V": 135.964, "gamma": 0.0, "m": 19030.468},
         "final": {"h": 20_000.0, "mach": 1.0, "gamma": 0.0},
         "alpha_max": math.radians(8.0), "h_min": 100.0, "h_max": 20_000.0, "mach_min": 0.1, "mach_max": 1.8}

#: The minimum time to climb that dymos's test checks against [s].
MIN_TIME_DYMOS = 321.0

_M_BREAK = 1.15          # the fits change from tanh steps to straight lines here


def _where(mach, below, above):
    """``below`` for M < 1.15, else ``above``: numbers, numpy arrays or CasADi expressions."""
    if isinstance(mach, (ca.SX, ca.MX, ca.DM)):
        return ca.if_else(mach < _M_BREAK, below, above)
    return np.where(np.asarray(mach) < _M_BREAK, below, above)


def _tanh(x):
    return ca.tanh(x) if isinstance(x, (ca.SX, ca.MX, ca.DM)) else np.tanh(x)


def cd0(mach):
    """Zero-lift drag coefficient over Mach (dymos ``CD0Comp``).

    ``C_D0 = 0.013 + 0.0144 (1 + tanh((M − 0.98)/0.06))`` below M = 1.15, then falling
    by 0.011 per unit Mach.

    Parameters
    ----------
    mach : float, numpy array or CasADi expression
        Mach number.
    """
    below = 0.013 + 0.0144 * (1.0 + _tanh((mach - 0.98) / 0.06))
    above = 0.013 + 0.0144 * (1.0 + math.tanh(0.17 / 0.06)) - 0.011 * (mach - _M_BREAK)
    return _where(mach, below, above)


def cla(mach):
    """Lift-curve slope ``C_Lα`` [1/rad] over Mach (dymos ``CLaComp``).

    ``C_Lα = 3.44 + sech²((M − 1)/0.06)`` below M = 1.15, then falling by 0.96/0.63 per
    unit Mach.

    Parameters
    ----------
    mach : float, numpy array or CasADi expression
        Mach number.
    """
    below = 3.44 + 1.0 / _cosh((mach - 1.0) / 0.06) ** 2
    above = 3.44 + 1.0 / math.cosh(0.15 / 0.06) ** 2 - 0.96 / 0.63 * (mach - _M_BREAK)
    return _where(mach, below, above)


def _cosh(x):
    return ca.cosh(x) if isinstance(x, (ca.SX, ca.MX, ca.DM)) else np.cosh(x)


def kappa(mach):
    """Induced-drag factor κ over Mach (dymos ``KappaComp``), ``C_D = C_D0 + κ C_Lα α²``.

    ``κ = 0.54 + 0.15 (1 + tanh((M − 0.9)/0.06))`` below M = 1.15, then rising by 0.14
    per unit Mach.

    Parameters
    ----------
    mach : float, numpy array or CasADi expression
        Mach number.
    """
    below = 0.54 + 0.15 * (1.0 + _tanh((mach - 0.9) / 0.06))
    above = 0.54 + 0.15 * (1.0 + math.tanh(0.25 / 0.06)) + 0.14 * (mach - _M_BREAK)
    return _where(mach, below, above)


def interceptor_model(*, smooth_atmosphere: bool = True) -> PointMassModel:
    """The interceptor as a 2-D point-mass model (SI units, constant gravity).

    Parameters
    ----------
    smooth_atmosphere : bool
        Passed to :func:`~aerotraj.models.point_mass.point_mass_model`.

    Returns
    -------
    PointMassModel
        States ``r h V gamma m``, controls ``alpha throttle``; the thrust is
        ``throttle ·`` :data:`THRUST` ``(h, M)``.
    """
    return point_mass_model(
        thrust=lambda s: THRUST(s["h"], s["mach"]), S=S_REF, isp=ISP,
        CL=lambda s: cla(s["mach"]) * s["alpha"],
        CD=lambda s: cd0(s["mach"]) + kappa(s["mach"]) * cla(s["mach"]) * s["alpha"] ** 2,
        smooth_atmosphere=smooth_atmosphere, name="Bryson's interceptor (point mass)")
