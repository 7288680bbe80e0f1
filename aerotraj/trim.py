"""Trim: steady flight of a rigid-body model within its limits, sweeps and sensitivities.

A trim is a state and control set at which the body-axis accelerations vanish,
``u̇ = v̇ = ẇ = ṗ = q̇ = ṙ = 0`` (7.2.20), with Euler rates consistent with the
condition: ``φ̇ = θ̇ = 0`` and ``ψ̇ = Ω`` (0 in straight flight, the turn rate in a turn),
so the body rates follow from 7.3.17::

    p = −S_θ Ω      q = S_φ C_θ Ω      r = C_φ C_θ Ω

The unknowns are ``z = (α, β, φ, θ, Ω, controls)``: nine for the four controls of an
aircraft model (δe, δa, δr, T). The velocity is ``(u, v, w) = V (C_α C_β, S_β, S_α C_β)``
(7.1.13–7.1.15; the β of the condition is the model's own output ``beta``, whichever
sideslip definition the model uses), the heading is ψ = 0 and the position
``(0, 0, −h)``. The nine equations are the six accelerations, the flight-path angle
relative to the air mass, ``−ż_air/V = sin γ`` (ż_air the z_f rate without wind, 7.3.14),
a lateral condition (the sideslip ``β = β_c`` in straight flight; no side force in a
turn) and one equation set by the condition:

=================================  ========================  =====================
condition                          lateral condition         ninth equation
=================================  ========================  =====================
``Level(V, h)``                    β = 0                     Ω = 0   (γ = 0)
``Climb(V, h, gamma)``             β = 0                     Ω = 0
``Sideslip(V, h, beta)``           β = beta                  Ω = 0   (γ = 0)
``Turn(V, h, bank=φ)``             F_y = 0 (coordinated)     φ = bank   (γ = 0)
``Turn(V, h, turn_rate=Ω)``        F_y = 0                   Ω = turn_rate   (γ = 0)
``Turn(V, h, load_factor=n)``      F_y = 0                   n = load_factor   (γ = 0)
=================================  ========================  =====================

Straight flight leaves the bank φ free: it is 0 for a symmetric airplane and holds the
sideslip in a steady sideslip. A coordinated turn is one with the slip ball centred:
the resultant of aerodynamic force and thrust has no body y component. With v̇ = 0 in
7.2.20 that is the kinematic condition ``r u − p w = g S_φ C_θ``; the resultant then
lies in the plane of symmetry normal to the flight path, so the load factor ``n`` (the
model output, ``(L + T_x sin α)/W`` for the aircraft model) is exactly its magnitude per
unit weight, ``n = sqrt(1 + (V Ω/g)²)``, and the sideslip is whatever the side force
of the rudder needs (a fraction of a degree).

Equation scaling (the ``residuals`` of a :class:`TrimPoint`): translational
accelerations divided by g, angular accelerations by g/V, angles in radians, the load
factor as it is. The square system is solved by Newton's method (CasADi
``rootfinder``), built once per model and kind of condition and cached, so a trim
costs a few tenths of a millisecond. If the solution breaks a limit (angle of attack, control
deflections, thrust ≥ 0 and ≤ T_max; :class:`~aerotraj.aero.aircraft_data.Limits`),
an Ipopt problem finds the nearest condition that can be trimmed within the limits,
and the result names the limiting constraint and that best achievable figure.

Sensitivities of the trim to the condition or a parameter follow from the implicit
function theorem: with ``G(z, c, p) = 0`` at the trim, ``dz/dc = −G_z⁻¹ G_c``.
"""

from __future__ import annotations

import dataclasses
import math
import weakref
from dataclasses import dataclass
from typing import Mapping, Sequence

import casadi as ca
import numpy as np

from . import frames
from .aero.aircraft_data import Limits
from .model import Model, ModelInputError, SingularityError

__all__ = ["Level", "Climb", "Turn", "Sideslip", "TrimPoint", "TrimSweep", "trim", "trim_sweep",
           "TrimError"]

#: Entries of the condition vector c, in order.
CONDITION_ENTRIES = ("V", "h", "gamma", "beta", "bank", "turn_rate", "load_factor")
#: The unknowns besides the controls, in order.
ATTITUDE_UNKNOWNS = ("alpha", "beta", "phi", "theta", "psi_dot")
_EULER = ("u", "v", "w", "p", "q", "r", "x_f", "y_f", "z_f", "phi", "theta", "psi")
_QUATERNION = ("u", "v", "w", "p", "q", "r", "x_f", "y_f", "z_f", "e0", "ex", "ey", "ez")
#: The last equation of each kind of condition: (unknown or output, condition entry).
_KIND_EQUATION = {"straight": ("psi_dot", "turn_rate"), "turn_rate": ("psi_dot", "turn_rate"),
                  "bank": ("phi", "bank"), "load_factor": ("n", "load_factor")}
#: Newton tolerance on the scaled residuals, and the success threshold.
NEWTON_TOL = 1e-13
RESIDUAL_TOL = 1e-9
_NEAR_90 = math.radians(89.0)


class TrimError(ModelInputError):
    """A trim request that cannot be set up (wrong model, malformed condition or guess)."""


# ------------------------------------------------------------------------------------------
# Conditions
# ------------------------------------------------------------------------------------------

def _finite(cls: str, name: str, value, *, positive=False, below_90=False) -> float:
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise TrimError(f"{cls}.{name} must be a number, got {value!r}") from None
    if not math.isfinite(value):
        raise TrimError(f"{cls}.{name} must be finite, got {value!r}")
    if positive and value <= 0:
        raise TrimError(f"{cls}.{name} must be a positive airspeed, got {value:g}")
    if below_90 and not abs(value) < math.pi / 2:
        hint = (f"; angles are in radians: {value:g}° would be {math.radians(value):.6g} rad"
                if abs(value) > 2 * math.pi else "")
        raise TrimError(f"{cls}.{name} = {value:g} rad ({math.degrees(value):.4g}°) is not within "
                        f"±90°{hint}")
    return value


@dataclass(frozen=True)
class _Condition:
    """Common part of the steady-flight conditions: airspeed and altitude."""

    V: float
    h: float

    def __post_init__(self):
        name = type(self).__name__
        object.__setattr__(self, "V", _finite(name, "V", self.V, positive=True))
        object.__setattr__(self, "h", _finite(name, "h", self.h))

    @property
    def kind(self) -> str:
        """Which ninth equation the condition uses (see the module table)."""
        return "straight"

    def vector(self) -> np.ndarray:
        """The condition vector c (:data:`CONDITION_ENTRIES`); unused entries are 0."""
        values = dict.fromkeys(CONDITION_ENTRIES, 0.0)
        values.update({f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                       if getattr(self, f.name) is not None})
        return np.array([values[k] for k in CONDITION_ENTRIES])

    @property
    def given(self) -> tuple[str, ...]:
        """Names of the fields this condition sets (those sensitivities can be taken to)."""
        return tuple(f.name for f in dataclasses.fields(self) if getattr(self, f.name) is not None)

    def replace(self, **changes) -> "_Condition":
        """A copy with some fields changed (checked again)."""
        return dataclasses.replace(self, **changes)


@dataclass(frozen=True)
class Level(_Condition):
    """Steady, straight, level flight.

    Parameters
    ----------
    V : float
        Airspeed [ft/s or m/s, the model's units], > 0.
    h : float
        Geometric altitude [ft or m]; sets z_f = −h (and the density of an
        atmosphere model).
    """


@dataclass(frozen=True)
class Climb(_Condition):
    """Steady, straight, wings-level climb (γ > 0) or descent (γ < 0).

    Parameters
    ----------
    V, h : float
        Airspeed [ft/s or m/s] and altitude [ft or m].
    gamma : float
        Flight-path angle relative to the air mass [rad], within ±90°; equal to the
        ground-path angle in still air.
    """

    gamma: float = 0.0

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "gamma", _finite("Climb", "gamma", self.gamma, below_90=True))


@dataclass(frozen=True)
class Turn(_Condition):
    """Steady, coordinated (zero-sideslip), level turn; give exactly one of the three.

    Parameters
    ----------
    V, h : float
        Airspeed [ft/s or m/s] and altitude [ft or m].
    bank : float, optional
        Bank angle φ [rad], within ±90° (positive: right wing down, a right turn).
    turn_rate : float, optional
        ψ̇ [rad/s] (positive: turning right).
    load_factor : float, optional
        Load factor n, the model's output ``n`` (> 1; the turn is to the right).

    Notes
    -----
    Coordinated means no side force (slip ball centred; see the module notes). The
    point-mass relations ``n = 1/cos μ`` and ``ψ̇ = g tan μ/V`` then hold exactly for the
    tilt μ of the resultant force from the vertical. The Euler bank φ is related to it
    by ``tan μ = S_φ C_θ / (a · y_b)``, a the horizontal unit vector toward the turn
    centre and y_b the right-wing axis; because the velocity is inclined to x_b by α,
    φ and μ differ: by 3·10⁻⁵ at 30° bank and 0.3 % at 60° for the Navion.
    """

    bank: float | None = None
    turn_rate: float | None = None
    load_factor: float | None = None

    def __post_init__(self):
        super().__post_init__()
        given = [k for k in ("bank", "turn_rate", "load_factor") if getattr(self, k) is not None]
        if len(given) != 1:
            raise TrimError(f"Turn needs exactly one of bank, turn_rate, load_factor; got "
                            f"{', '.join(given) if given else 'none'}")
        key = given[0]
        value = _finite("Turn", key, getattr(self, key), below_90=key == "bank")
        if key == "load_factor" and not value > 1.0:
            raise TrimError(f"Turn.load_factor must exceed 1 (n = 1 is straight flight: use Level), "
                            f"got {value:g}")
        object.__setattr__(self, key, value)

    @property
    def kind(self) -> str:
        return next(k for k in ("bank", "turn_rate", "load_factor") if getattr(self, k) is not None)


@dataclass(frozen=True)
class Sideslip(_Condition):
    """Steady, straight, level sideslip at a given sideslip angle (bank and cross controls follow).

    Parameters
    ----------
    V, h : float
        Airspeed [ft/s or m/s] and altitude [ft or m].
    beta : float
        Sideslip angle [rad], by the model's definition (7.1.4 or 7.1.5), within ±90°.
    """

    beta: float = 0.0

    def __post_init__(self):
        super().__post_init__()
        object.__setattr__(self, "beta", _finite("Sideslip", "beta", self.beta, below_90=True))


_CONDITIONS = (Level, Climb, Turn, Sideslip)


# ------------------------------------------------------------------------------------------
# Results
# ------------------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class TrimPoint:
    """The result of :func:`trim`, in the style of scipy's ``OptimizeResult``.

    Attributes
    ----------
    model : Model
        The model trimmed.
    condition : Level, Climb, Turn or Sideslip
        The condition asked for.
    x, u, p : dict
        States, controls and parameters by name (model units, radians). ``linearize``
        accepts the point directly.
    outputs : dict
        The model's outputs at the point (V, alpha, beta, gamma, CL, n, ...).
    psi_dot : float
        Turn rate ψ̇ [rad/s] (0 in straight flight).
    residuals : dict
        Scaled residuals of the nine trim equations (see the module notes).
    success : bool
        True if a trim within the limits was found (all residuals below 1e-9).
    status : {"converged", "limited", "failed"}
        ``"limited"``: no trim exists within the limits at the condition; ``x``, ``u``
        are then the trim at :attr:`achievable`, the nearest condition that can be
        trimmed, and :attr:`limiting` names the constraint(s) in the way.
        ``"failed"``: the solvers did not converge (see :attr:`message`).
    message : str
        What happened, in words (limiting constraint and best achievable figure).
    stats : dict
        Solver statistics: ``solver``, ``iterations``, and the feasibility search's
        Ipopt status when one ran.
    limits : Limits
        The limits used.
    limiting : tuple of str
        Names of the active limits (``"alpha_max"``, ``"de_max"``, ``"T_min"``, ...).
    achievable : condition or None
        The nearest condition within the limits when ``status == "limited"``.
    _z : numpy.ndarray
        The unknowns in solver order (internal: warm starts and sensitivities; read
        them by name with :attr:`unknowns`).
    """

    model: Model
    condition: _Condition
    x: dict
    u: dict
    p: dict
    outputs: dict
    psi_dot: float
    residuals: dict
    success: bool
    status: str
    message: str
    stats: dict
    limits: Limits
    limiting: tuple = ()
    achievable: _Condition | None = None
    _z: np.ndarray = dataclasses.field(default=None, repr=False)

    @property
    def x_vector(self) -> np.ndarray:
        """States in model order."""
        return np.array(list(self.x.values()))

    @property
    def u_vector(self) -> np.ndarray:
        """Controls in model order."""
        return np.array(list(self.u.values()))

    @property
    def p_vector(self) -> np.ndarray:
        """Parameters in model order."""
        return np.array(list(self.p.values()))

    @property
    def unknowns(self) -> dict:
        """The trim unknowns α, β, φ, θ, ψ̇ and the controls, by name."""
        return dict(zip(_problem(self.model, self.condition.kind).unknown_names, self._z))

    @property
    def max_residual(self) -> float:
        """Largest scaled residual magnitude."""
        return max(abs(v) for v in self.residuals.values())

    def __getitem__(self, name: str) -> float:
        """A state, control, output or ``psi_dot`` by name: ``point["alpha"]``."""
        for table in (self.x, self.u, self.outputs):
            if name in table:
                return table[name]
        if name == "psi_dot":
            return self.psi_dot
        raise KeyError(f"unknown name {name!r}; states {', '.join(self.x)}, controls "
                       f"{', '.join(self.u)}, outputs {', '.join(self.outputs)}, or psi_dot")

    def sensitivity(self, wrt: str = "V") -> dict[str, float]:
        """Derivatives of the trim with respect to a condition field or a model parameter.

        By the implicit function theorem on the trim equations ``G(z, c, p) = 0``:
        ``dz/dc = −G_z⁻¹ ∂G/∂c``, and every state, control and output follows by the
        chain rule.

        Parameters
        ----------
        wrt : str
            A field the condition sets (``"V"``, ``"h"``, ``"gamma"``, ``"bank"``,
            ``"turn_rate"``, ``"load_factor"``, ``"beta"``) or a parameter name
            (``"W"``, ``"rho"``, ...).

        Returns
        -------
        dict
            d(name)/d(wrt) for every state, control, output and ``psi_dot``, in model
            units per unit of ``wrt`` (radians for angles).

        Raises
        ------
        TrimError
            If the point is not a successful trim, or ``wrt`` is unknown.
        """
        if not self.success:
            raise TrimError(f"no sensitivity at a failed trim ({self.message})")
        problem = _problem(self.model, self.condition.kind)
        return problem.sensitivity(self._z, self.condition, self.p_vector, wrt)

    def to_dict(self) -> dict:
        """Plain-JSON summary: condition, success, message, states, controls, outputs, residuals."""
        def cond(c):
            return None if c is None else {"type": type(c).__name__, **dataclasses.asdict(c)}

        return {"condition": cond(self.condition), "success": bool(self.success), "status": self.status,
                "message": self.message, "limiting": list(self.limiting),
                "achievable": cond(self.achievable),
                "x": _floats(self.x), "u": _floats(self.u), "outputs": _floats(self.outputs),
                "psi_dot": float(self.psi_dot), "residuals": _floats(self.residuals),
                "max_residual": float(self.max_residual), "stats": self.stats}


def _floats(d: Mapping) -> dict:
    return {k: float(v) for k, v in d.items()}


@dataclass(frozen=True)
class TrimSweep:
    """Trim points over a sequence of conditions (:func:`trim_sweep`).

    Attributes
    ----------
    points : tuple of TrimPoint
        One per condition, in order.
    """

    points: tuple

    def __len__(self) -> int:
        return len(self.points)

    def __iter__(self):
        return iter(self.points)

    def __getitem__(self, i) -> TrimPoint:
        return self.points[i]

    @property
    def success(self) -> np.ndarray:
        """Boolean array: which points trimmed within the limits."""
        return np.array([pt.success for pt in self.points])

    def values(self, name: str) -> np.ndarray:
        """A condition field (as asked), or a state, control, output or ``psi_dot`` across
        the sweep (NaN where a point did not trim)."""
        out = []
        for pt in self.points:
            if name in pt.condition.given:
                out.append(getattr(pt.condition, name))
            else:
                out.append(pt[name] if pt.success else math.nan)
        return np.array(out, dtype=float)


# ------------------------------------------------------------------------------------------
# The trim problem of a model (built once per model and kind of condition)
# ------------------------------------------------------------------------------------------

_CACHE: "weakref.WeakKeyDictionary[Model, dict]" = weakref.WeakKeyDictionary()


def _problem(model: Model, kind: str) -> "_TrimProblem":
    per_model = _CACHE.setdefault(model, {})
    if kind not in per_model:
        per_model[kind] = _TrimProblem(model, kind)
    return per_model[kind]


def _limit_name(name: str, side: str) -> str:
    if name == "alpha":
        return f"alpha_{side}"
    if name == "T":
        return "T_min" if side == "min" else "T_max"
    if name in ("de", "da", "dr"):
        return f"{name}_max"
    return f"{name}_{side}"


class _TrimProblem:
    """Symbolic trim equations G(z, c, p) of one model and kind, and their solvers."""

    def __init__(self, model: Model, kind: str):
        names = model.state_names
        if names not in (_EULER, _QUATERNION):
            raise TrimError(f"trim needs a 12-state Euler or 13-state quaternion rigid-body model "
                            f"(states {', '.join(_EULER)}); model {model.name!r} has states "
                            f"{', '.join(names)}")
        if model.nu != 4:
            raise TrimError(f"trim solves for the attitude and 4 controls (elevator, aileron, rudder, "
                            f"thrust); model {model.name!r} has {model.nu}: {', '.join(model.control_names)}")
        if "beta" not in model.output_names or (kind == "load_factor" and "n" not in model.output_names):
            raise TrimError(f"model {model.name!r} lacks the output 'beta'"
                            f"{' or n' if kind == 'load_factor' else ''} the trim conditions use")
        self.model, self.kind = model, kind
        self.unknown_names = ATTITUDE_UNKNOWNS + model.control_names
        z, c = ca.SX.sym("z", len(self.unknown_names)), ca.SX.sym("c", len(CONDITION_ENTRIES))
        alpha, beta_e, phi, theta, psi_dot = ca.vertsplit(z[:5])
        V, h, gamma, beta_c = c[0], c[1], c[2], c[3]
        u, v, w = frames.body_velocity(V, alpha, beta_e, "experimental")          # 7.1.13-15
        p_, q_, r_ = frames.body_rates(phi, theta, 0, 0, psi_dot)                  # 7.3.17
        if names == _EULER:
            attitude = [phi, theta, 0]
        else:
            attitude = ca.vertsplit(frames.euler_to_quaternion(phi, theta, ca.SX(0)))
        x = ca.vertcat(u, v, w, p_, q_, r_, 0, 0, -h, *attitude)
        controls = z[5:]
        xdot = ca.substitute(model.rhs, ca.vertcat(model.x, model.u), ca.vertcat(x, controls))
        y = ca.substitute(model.y, ca.vertcat(model.x, model.u, model.s), ca.vertcat(x, controls, 0))
        out = dict(zip(model.output_names, ca.vertsplit(y)))
        g = model["g"]
        sin_gamma = -ca.mtimes(frames.body_to_earth(phi, theta, 0)[2, :], ca.vertcat(u, v, w)) / V
        var, entry = _KIND_EQUATION[kind]
        last = (out["n"] if var == "n" else z[self.unknown_names.index(var)]) - c[CONDITION_ENTRIES.index(entry)]
        if kind == "straight":
            lateral, lateral_name = out["beta"] - beta_c, "beta"
        else:   # coordinated: no side force, F_y/m = r u − p w − g S_φ C_θ = 0 where v̇ = 0 (7.2.20)
            lateral, lateral_name = (r_ * u - p_ * w) / g - ca.sin(phi) * ca.cos(theta), "side_force"
        G = ca.vertcat(xdot[:3] / g, xdot[3:6] * V / g, sin_gamma - ca.sin(gamma), lateral, last)
        self.residual_names = ("u_dot", "v_dot", "w_dot", "p_dot", "q_dot", "r_dot", "gamma", lateral_name,
                               {"psi_dot": "psi_dot", "phi": "bank", "n": "load_factor"}[var])
        self._z, self._c, self._G = z, c, G
        self._xuy = ca.vertcat(x, controls, y, psi_dot)
        self.result_names = names + model.control_names + model.output_names + ("psi_dot",)
        cp = ca.vertcat(c, model.p)
        self.G = ca.Function("trim_residual", [z, cp], [G])
        self.newton = ca.rootfinder("trim_newton", "newton", self.G,
                                    {"error_on_fail": False, "abstol": NEWTON_TOL, "max_iter": 50})
        guards = ca.substitute(model.guard_function(model.x, model.u, model.p, model.s),
                               ca.vertcat(model.x, model.u, model.s), ca.vertcat(x, controls, 0))
        #: (x, u, y, G, guards) at the unknowns z: everything a TrimPoint needs, in one call
        self.post = ca.Function("trim_point", [z, cp], [x, controls, y, G, guards])
        try:                  # the default parameter vector, checked once (None: some have no default)
            self.default_p = model.parameter_vector()
        except ModelInputError:
            self.default_p = None
        self._nearest: dict[int, ca.Function] = {}
        self._sens: ca.Function | None = None
        self._bounds: dict[Limits, tuple] = {}

    # -- limits ---------------------------------------------------------------------------
    def bounds(self, limits: Limits):
        """(lower, upper) bounds on z: α and the control limits, |φ|, |θ|, |β| < 89°."""
        if limits not in self._bounds:
            lo = np.full(len(self.unknown_names), -np.inf)
            hi = np.full(len(self.unknown_names), np.inf)
            for i, name in enumerate(self.unknown_names):
                if name in ("beta", "phi", "theta"):
                    lo[i], hi[i] = -_NEAR_90, _NEAR_90
                elif name == "alpha":
                    lo[i], hi[i] = limits.alpha_min, limits.alpha_max
                elif name in ("de", "da", "dr"):
                    bound = getattr(limits, f"{name}_max")
                    lo[i], hi[i] = -bound, bound
                elif name == "T":
                    lo[i], hi[i] = 0.0, np.inf if limits.T_max is None else limits.T_max
            self._bounds[limits] = (lo, hi)
        return self._bounds[limits]

    def violations(self, z: np.ndarray, limits: Limits) -> list[tuple[float, str]]:
        """``(relative violation, limit name)`` of every broken bound, largest first."""
        lo, hi = self.bounds(limits)
        scale = np.maximum(1.0, np.maximum(np.abs(np.where(np.isfinite(lo), lo, 1.0)),
                                           np.abs(np.where(np.isfinite(hi), hi, 1.0))))
        below, above = (lo - z) / scale, (z - hi) / scale
        if not (np.any(below > 1e-12) or np.any(above > 1e-12)):
            return []
        out = [(float(b), _limit_name(n, "min")) for n, b in zip(self.unknown_names, below) if b > 1e-12]
        out += [(float(a), _limit_name(n, "max")) for n, a in zip(self.unknown_names, above) if a > 1e-12]
        return sorted(out, reverse=True)

    def active(self, z: np.ndarray, limits: Limits, tol: float = 1e-6) -> tuple[str, ...]:
        """Names of the bounds z sits on (within ``tol`` relative)."""
        lo, hi = self.bounds(limits)
        out = []
        for i, name in enumerate(self.unknown_names):
            for bound, side in ((lo[i], "min"), (hi[i], "max")):
                if np.isfinite(bound) and abs(z[i] - bound) <= tol * max(1.0, abs(bound)):
                    out.append(_limit_name(name, side))
        return tuple(out)

    # -- the nearest feasible condition ------------------------------------------------------
    def nearest(self, k: int) -> ca.Function:
        """Ipopt: the condition entry c[k] closest to the request with a trim within bounds."""
        if k not in self._nearest:
            ck = ca.SX.sym("ck")
            c_req, p = ca.SX.sym("c_req", len(CONDITION_ENTRIES)), ca.SX.sym("p", self.model.np)
            c = ca.vertcat(c_req[:k], ck, c_req[k + 1:])
            scale = ca.fmax(ca.fabs(c_req[k]), 1.0) if CONDITION_ENTRIES[k] in ("V", "h") else 1.0
            nlp = {"x": ca.vertcat(self._z, ck), "p": ca.vertcat(c_req, p),
                   "f": ((ck - c_req[k]) / scale) ** 2,
                   "g": ca.substitute(self._G, ca.vertcat(self._c, self.model.p), ca.vertcat(c, p))}
            self._nearest[k] = ca.nlpsol(f"trim_nearest_{CONDITION_ENTRIES[k]}", "ipopt", nlp, {
                "print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.tol": 1e-12,
                "ipopt.constr_viol_tol": 1e-12, "ipopt.max_iter": 500})
        return self._nearest[k]

    # -- sensitivities ----------------------------------------------------------------------
    def sensitivity(self, z, condition, p, wrt: str) -> dict[str, float]:
        if self._sens is None:
            cp = ca.vertcat(self._c, self.model.p)
            self._sens = ca.Function("trim_sensitivity", [self._z, cp], [
                ca.jacobian(self._G, self._z), ca.jacobian(self._G, cp),
                ca.jacobian(self._xuy, self._z), ca.jacobian(self._xuy, cp)])
        if wrt in condition.given:
            col = CONDITION_ENTRIES.index(wrt)
        elif wrt in self.model.parameter_names:
            col = len(CONDITION_ENTRIES) + self.model.parameter_names.index(wrt)
        else:
            raise TrimError(f"sensitivity wrt {wrt!r}: give a field of the {type(condition).__name__} "
                            f"condition ({', '.join(condition.given)}) or a parameter "
                            f"({', '.join(self.model.parameter_names)})")
        Gz, Gc, Qz, Qc = (np.asarray(m) for m in self._sens(z, np.r_[condition.vector(), p]))
        dz = -np.linalg.solve(Gz, Gc[:, col])
        return dict(zip(self.result_names, (Qz @ dz + Qc[:, col]).tolist()))


# ------------------------------------------------------------------------------------------
# trim
# ------------------------------------------------------------------------------------------

def _default_guess(problem: _TrimProblem, condition: _Condition, p: np.ndarray) -> np.ndarray:
    """α = 0 (stability axes of the reference), θ = γ, bank and rate of a point-mass turn,
    thrust a tenth of the weight plus W sin γ."""
    model = problem.model
    par = dict(zip(model.parameter_names, p))
    W, g = par["W"], par["g"]
    c = dict(zip(CONDITION_ENTRIES, condition.vector()))
    kind = condition.kind
    if kind == "bank":
        phi = c["bank"]
    elif kind == "turn_rate":
        phi = math.atan(c["V"] * c["turn_rate"] / g)
    elif kind == "load_factor":
        phi = math.acos(1.0 / c["load_factor"])
    else:
        phi = 0.0
    psi_dot = c["turn_rate"] if kind == "turn_rate" else g * math.tan(phi) / c["V"]
    start = {"alpha": 0.0, "beta": c["beta"], "phi": phi, "theta": c["gamma"], "psi_dot": psi_dot,
             "T": W * (0.1 + math.sin(c["gamma"]))}
    return np.array([start.get(n, 0.0) for n in problem.unknown_names])


def _initial(problem: _TrimProblem, condition, p, guess) -> np.ndarray:
    z0 = _default_guess(problem, condition, p)
    if guess is None:
        return z0
    if isinstance(guess, TrimPoint):
        if guess.model.state_names != problem.model.state_names:
            raise TrimError("guess is a trim point of a different model")
        return np.array(guess._z, dtype=float)
    if isinstance(guess, Mapping):
        unknown = [k for k in guess if k not in problem.unknown_names]
        if unknown:
            raise TrimError(f"guess: unknown name {unknown[0]!r}; the trim unknowns are "
                            f"{', '.join(problem.unknown_names)}")
        for k, v in guess.items():
            z0[problem.unknown_names.index(k)] = _finite("guess", k, v)
        return z0
    raise TrimError(f"guess must be a TrimPoint or a mapping of unknowns by name "
                    f"({', '.join(problem.unknown_names)}), got {type(guess).__name__}")


def _limits_of(model: Model, limits: Limits | None) -> Limits:
    if limits is not None:
        if not isinstance(limits, Limits):
            raise TrimError(f"limits must be an aerotraj.aero.aircraft_data.Limits, got {type(limits).__name__}")
        return limits
    data = getattr(model, "data", None)
    return data.limits if data is not None else Limits()


def trim(model: Model, condition, *, guess=None, limits: Limits | None = None, p=None) -> TrimPoint:
    """Trim ``model`` in a steady flight condition, within limits.

    Parameters
    ----------
    model : Model
        A 12-state Euler or 13-state quaternion rigid-body model with four controls
        (elevator, aileron, rudder, thrust), such as
        :func:`~aerotraj.models.aircraft.aircraft_model`.
    condition : Level, Climb, Turn or Sideslip
        The steady flight (model units; angles in radians).
    guess : TrimPoint or mapping, optional
        Starting point: a neighbouring trim (warm start), or some of the unknowns by
        name (``alpha``, ``beta``, ``phi``, ``theta``, ``psi_dot`` and the controls).
    limits : Limits, optional
        Bounds on α, the control deflections and thrust; default the model's data
        file limits (``model.data.limits``) or the documented defaults.
    p : mapping or sequence, optional
        Parameter overrides (``{"W": 2500.0}``); the rest take their defaults.

    Returns
    -------
    TrimPoint
        ``success`` True with residuals below 1e-9 (scaled); otherwise ``status``
        and ``message`` say which limit is in the way and the best achievable figure.

    Raises
    ------
    TrimError
        The model cannot be trimmed this way, or the condition or guess is malformed.
    SingularityError
        The condition lies where the model is invalid (e.g. outside the atmosphere).

    Examples
    --------
    >>> import math
    >>> from aerotraj.models.aircraft import aircraft_model
    >>> point = trim(aircraft_model("navion"), Level(V=176.0, h=0.0))
    >>> round(math.degrees(point["alpha"]), 4), round(point["T"], 1)
    (-0.057, 336.6)
    """
    if not isinstance(condition, _CONDITIONS):
        raise TrimError(f"condition must be Level, Climb, Turn or Sideslip, got {type(condition).__name__}")
    problem = _problem(model, condition.kind)
    limits = _limits_of(model, limits)
    pv = problem.default_p if p is None and problem.default_p is not None else model.parameter_vector(p)
    cp = np.r_[condition.vector(), pv]
    z0 = _initial(problem, condition, pv, guess)
    z = np.asarray(problem.newton(z0, cp)).ravel()
    stats = {"solver": "casadi rootfinder 'newton'", "iterations": problem.newton.stats()["iter_count"]}
    post = _evaluate(problem, z, cp)
    converged = bool(np.all(np.isfinite(post[3]))) and np.max(np.abs(post[3])) < RESIDUAL_TOL
    _check_guards(problem, post[4] if converged else _evaluate(problem, z0, cp)[4], condition)
    broken = problem.violations(z, limits) if converged else []
    if converged and not broken:
        return _point(problem, condition, z, cp, limits, True, "converged",
                      f"trimmed: {_describe(model, condition)}", stats, post=post)
    return _limited(problem, condition, z if converged else z0, cp, limits, broken, stats,
                    newton_converged=converged)


def _evaluate(problem, z, cp) -> list[np.ndarray]:
    """x, u, y, scaled residuals G and guard values at the unknowns z."""
    return [np.asarray(v).ravel() for v in problem.post(z, cp)]


def _check_guards(problem, values, condition):
    for guard, value in zip(problem.model.guards, values):
        if not value > 0:
            raise SingularityError(f"cannot trim {_describe(problem.model, condition)}: {guard.message}")


def _point(problem, condition, z, cp, limits, success, status, message, stats, limiting=(),
           achievable=None, post=None) -> TrimPoint:
    model = problem.model
    x, u, y, r, _ = _evaluate(problem, z, cp) if post is None else post
    return TrimPoint(model=model, condition=condition, x=dict(zip(model.state_names, x.tolist())),
                     u=dict(zip(model.control_names, u.tolist())),
                     p=dict(zip(model.parameter_names, cp[len(CONDITION_ENTRIES):].tolist())),
                     outputs=dict(zip(model.output_names, y.tolist())), psi_dot=float(z[4]),
                     residuals=dict(zip(problem.residual_names, r.tolist())), success=success, status=status,
                     message=message, stats=stats, limits=limits, limiting=tuple(limiting),
                     achievable=achievable, _z=z)


def _varied_entry(condition, limiting: str | None) -> str:
    """Which condition entry to move to find the nearest trim within the limits."""
    if isinstance(condition, Turn):
        return condition.kind
    if isinstance(condition, Sideslip) and limiting in ("da_max", "dr_max", "beta_min", "beta_max",
                                                        "phi_min", "phi_max"):
        return "beta"
    if isinstance(condition, Climb) and limiting in ("T_min", "T_max"):
        return "gamma"
    return "V"


def _limited(problem, condition, z0, cp, limits, broken, stats, newton_converged) -> TrimPoint:
    """No trim within the limits (or Newton failed): find the nearest feasible condition."""
    model = problem.model
    entry = _varied_entry(condition, broken[0][1] if broken else None)
    k = CONDITION_ENTRIES.index(entry)
    lo, hi = problem.bounds(limits)
    c_req = cp[:len(CONDITION_ENTRIES)]
    c_lo, c_hi = {"V": (1e-3 * c_req[0], np.inf), "gamma": (-_NEAR_90, _NEAR_90), "beta": (-_NEAR_90, _NEAR_90),
                  "bank": (-_NEAR_90, _NEAR_90), "load_factor": (1.0, np.inf)}.get(entry, (-np.inf, np.inf))
    solver = problem.nearest(k)
    sol = solver(x0=np.r_[np.clip(z0, lo, hi), c_req[k]], p=cp, lbx=np.r_[lo, c_lo], ubx=np.r_[hi, c_hi],
                 lbg=0.0, ubg=0.0)
    ipopt = solver.stats()
    stats = {**stats, "feasibility_search": "ipopt", "ipopt_status": ipopt["return_status"],
             "ipopt_iterations": ipopt["iter_count"]}
    w = np.asarray(sol["x"]).ravel()
    z, ck = w[:-1], float(w[-1])
    what = _describe(model, condition)
    if not ipopt["success"]:
        reason = (f"Newton's method (casadi rootfinder) converged to a trim that breaks "
                  f"{_limit_text(model, broken[0][1], limits)}" if broken else
                  f"Newton's method (casadi rootfinder) did not converge in {stats['iterations']} iterations")
        return _point(problem, condition, z, cp, limits, False, "failed",
                      f"no trim found for {what}: {reason}, and the search for the nearest trim within "
                      f"the limits (Ipopt) failed with '{ipopt['return_status']}'; try a guess= close to "
                      f"the expected trim, a condition nearer the reference flight, or wider limits=",
                      stats, limiting=tuple(n for _, n in broken))
    cp_best = np.r_[c_req[:k], ck, c_req[k + 1:], cp[len(CONDITION_ENTRIES):]]
    z_best = np.asarray(problem.newton(z, cp_best)).ravel()           # polish Ipopt's point
    if not np.max(np.abs(_evaluate(problem, z_best, cp_best)[3])) < RESIDUAL_TOL:
        z_best = z
    active = problem.active(z_best, limits)
    same = abs(ck - c_req[k]) <= 1e-9 * max(1.0, abs(c_req[k]))
    if same and not problem.violations(z_best, limits):
        return _point(problem, condition, z_best, cp_best, limits, True, "converged",
                      f"trimmed: {what} (found by the feasibility search; Newton from the guess "
                      f"{'left the limits' if newton_converged else 'did not converge'})", stats)
    best = condition.replace(**{entry: ck})
    limiting = active or tuple(n for _, n in broken)
    reasons = " and ".join(_limit_text(model, n, limits) for n in limiting) or "a limit"
    message = f"no {what} within the limits: {reasons}; {_best_text(model, entry, ck, c_req[k])}"
    return _point(problem, condition, z_best, cp_best, limits, False, "limited", message, stats,
                  limiting=limiting, achievable=best)


# ------------------------------------------------------------------------------------------
# Words (degrees and model units only here, at the edge)
# ------------------------------------------------------------------------------------------

def _speed_unit(model: Model) -> str:
    return model.var("u").unit


def _describe(model: Model, c) -> str:
    speed = f"V = {c.V:.6g} {_speed_unit(model)}, h = {c.h:.6g} {model.var('x_f').unit}"
    if isinstance(c, Level):
        return f"level flight at {speed}"
    if isinstance(c, Climb):
        return f"{'climb' if c.gamma >= 0 else 'descent'} at gamma = {math.degrees(c.gamma):.4g}°, {speed}"
    if isinstance(c, Sideslip):
        return f"steady sideslip at beta = {math.degrees(c.beta):.4g}°, {speed}"
    spec = {"bank": f"bank {math.degrees(c.bank or 0):.4g}°",
            "turn_rate": f"turn rate {math.degrees(c.turn_rate or 0):.4g}°/s",
            "load_factor": f"load factor {c.load_factor}"}[c.kind]
    return f"coordinated level turn with {spec}, {speed}"


def _limit_text(model: Model, name: str, limits: Limits) -> str:
    deg = math.degrees
    texts = {
        "alpha_max": f"the angle of attack reaches its {deg(limits.alpha_max):.4g}° limit (alpha_max)",
        "alpha_min": f"the angle of attack reaches its {deg(limits.alpha_min):.4g}° limit (alpha_min)",
        "de_max": f"the elevator reaches its ±{deg(limits.de_max):.4g}° limit (de_max)",
        "da_max": f"the aileron reaches its ±{deg(limits.da_max):.4g}° limit (da_max)",
        "dr_max": f"the rudder reaches its ±{deg(limits.dr_max):.4g}° limit (dr_max)",
        "T_min": "the thrust would have to be negative (thrust >= 0)",
        "T_max": (f"the thrust reaches its limit T_max = {limits.T_max:g} {model.var('T').unit}"
                  if limits.T_max is not None else "the thrust limit"),
    }
    for angle, what in (("beta", "sideslip"), ("phi", "bank angle"), ("theta", "elevation angle")):
        texts[f"{angle}_min"] = texts[f"{angle}_max"] = f"the {what} reaches ±{deg(_NEAR_90):.0f}°"
    return texts.get(name, name)


def _best_text(model: Model, entry: str, best: float, asked: float) -> str:
    higher = best > asked
    if entry == "V":
        return f"{'minimum' if higher else 'maximum'} trim speed ≈ {best:.4g} {_speed_unit(model)}"
    if entry == "gamma":
        if higher:
            what = "steepest achievable descent" if best < 0 else "lowest achievable flight-path angle"
        else:
            what = "steepest achievable climb" if best > 0 else "highest achievable flight-path angle"
        return f"{what} ≈ {math.degrees(best):.4g}°"
    size = "smallest" if abs(best) > abs(asked) else "largest"
    if entry == "turn_rate":
        return f"{size} achievable turn rate ≈ {math.degrees(best):.4g}°/s"
    if entry == "load_factor":
        return f"{size} achievable load factor ≈ {best:.4g}"
    what = {"bank": "bank angle", "beta": "sideslip"}[entry]
    return f"{size} achievable {what} ≈ {math.degrees(best):.4g}°"


# ------------------------------------------------------------------------------------------
# Sweeps
# ------------------------------------------------------------------------------------------

def trim_sweep(model: Model, conditions: Sequence, *, guess=None, limits: Limits | None = None,
               p=None) -> TrimSweep:
    """Trim a sequence of conditions, each started from its neighbour's trim.

    Parameters
    ----------
    model : Model
        As for :func:`trim`.
    conditions : sequence of conditions
        E.g. ``[Level(V, 0.0) for V in speeds]``; ordered so that neighbours are close.
    guess, limits, p
        As for :func:`trim`; ``guess`` starts the first point only.

    Returns
    -------
    TrimSweep
        The points in order; a point that fails (limits) does not start the next one.
    """
    points, start = [], guess
    for condition in conditions:
        point = trim(model, condition, guess=start, limits=limits, p=p)
        points.append(point)
        if point.success:
            start = point
    return TrimSweep(tuple(points))
