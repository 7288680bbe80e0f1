"""The trim equations G(z, c, p) = 0 of one model and kind of condition, and their solvers.

A trim is a state and control set at which the body-axis accelerations vanish,
``u̇ = v̇ = ẇ = ṗ = q̇ = ṙ = 0`` (7.2.20), with Euler rates consistent with the
condition: ``φ̇ = θ̇ = 0`` and ``ψ̇ = Ω`` (0 in straight flight, the turn rate in a turn;
in a symmetric pull-up ``θ̇ = g (n − C_γ)/V`` and Ω = 0), so the body rates follow from
7.3.17::

    p = −S_θ Ω      q = S_φ C_θ Ω      r = C_φ C_θ Ω

The unknowns are ``z = (α, β, φ, θ, Ω, controls)``: nine for the four controls of an
aircraft model (δe, δa, δr, T). The velocity is ``(u, v, w) = V (C_α C_β, S_β, S_α C_β)``
(7.1.13–7.1.15; the β of the condition is the model's own output ``beta``, whichever
sideslip definition the model uses), the heading is ψ = 0 and the position
``(0, 0, −h)``. The nine equations are the six accelerations, the flight-path angle
relative to the air mass, ``−ż_air/V = sin γ`` (ż_air the z_f rate without wind, 7.3.14),
the lateral condition and the ninth equation of the condition
(:mod:`aerotraj.trim.conditions`); in a turn the lateral condition is no side force,
``(r u − p w)/g − S_φ C_θ = 0`` (v̇ = 0 in 7.2.20).

Equation scaling (the ``residuals`` of a :class:`~aerotraj.trim.point.TrimPoint`):
translational accelerations divided by g, angular accelerations by g/V, angles in
radians, the load factor as it is. The square system is solved by Newton's method
(CasADi ``rootfinder``), built once per model and kind of condition and cached, so a
trim costs a few tenths of a millisecond.

The same problem holds the box on z set by the limits (angle of attack, control
deflections, thrust ≥ 0 and ≤ T_max; :class:`~aerotraj.aero.aircraft_data.Limits`;
|β|, |φ|, |θ| < 89°), the Ipopt problem for the nearest condition that can be trimmed
within it (:mod:`aerotraj.trim.nearest`), and the sensitivities of the trim to the
condition or a parameter by the implicit function theorem: with ``G(z, c, p) = 0`` at
the trim, ``dz/dc = −G_z⁻¹ G_c``.

A point-mass model (:mod:`aerotraj.models.point_mass`) has its own equations
(:class:`_PointMassProblem`: ``V̇ = γ̇ = 0``, and ``ψ̇ = 0`` in 3-D, for α and the
throttle, and the bank) on the same solvers, limits box and sensitivities.
"""

from __future__ import annotations

import math
import weakref

import casadi as ca
import numpy as np

from .. import frames
from ..aero.aircraft_data import Limits
from ..model import Model, ModelInputError
from .conditions import CONDITION_ENTRIES, TrimError

__all__ = ["ATTITUDE_UNKNOWNS", "NEWTON_TOL", "RESIDUAL_TOL"]

#: The unknowns besides the controls, in order.
ATTITUDE_UNKNOWNS = ("alpha", "beta", "phi", "theta", "psi_dot")
_EULER = ("u", "v", "w", "p", "q", "r", "x_f", "y_f", "z_f", "phi", "theta", "psi")
_QUATERNION = ("u", "v", "w", "p", "q", "r", "x_f", "y_f", "z_f", "e0", "ex", "ey", "ez")
#: The last equation of each kind of condition: (unknown or output, condition entry).
_KIND_EQUATION = {"straight": ("psi_dot", "turn_rate"), "turn_rate": ("psi_dot", "turn_rate"),
                  "bank": ("phi", "bank"), "load_factor": ("n", "load_factor"),
                  "pull_up": ("psi_dot", "turn_rate")}
#: Newton tolerance on the scaled residuals, and the success threshold.
NEWTON_TOL = 1e-13
RESIDUAL_TOL = 1e-9
_NEAR_90 = math.radians(89.0)


def _solved(residuals: np.ndarray) -> bool:
    """True if every scaled residual is finite and below :data:`RESIDUAL_TOL`."""
    return bool(np.all(np.isfinite(residuals))) and np.max(np.abs(residuals)) < RESIDUAL_TOL


_CACHE: "weakref.WeakKeyDictionary[Model, dict]" = weakref.WeakKeyDictionary()


def _problem(model: Model, kind: str) -> "_TrimProblem":
    per_model = _CACHE.setdefault(model, {})
    if kind not in per_model:
        per_model[kind] = (_PointMassProblem if _is_point_mass(model) else _TrimProblem)(model, kind)
    return per_model[kind]


def _limit_name(name: str, side: str) -> str:
    if name in ("alpha", "throttle"):
        return f"{name}_{side}"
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
                            f"(states {', '.join(_EULER)}) or a point-mass model "
                            f"(aerotraj.models.point_mass_model); model {model.name!r} has states "
                            f"{', '.join(names)}")
        if model.nu != 4:
            raise TrimError(f"trim solves for the attitude and 4 controls (elevator, aileron, rudder, "
                            f"thrust); model {model.name!r} has {model.nu}: {', '.join(model.control_names)}")
        if "beta" not in model.output_names or (kind == "load_factor" and "n" not in model.output_names):
            raise TrimError(f"model {model.name!r} lacks the output 'beta'"
                            f"{' or n' if kind == 'load_factor' else ''} the trim conditions use")
        unknown_names = ATTITUDE_UNKNOWNS + model.control_names
        z, c = ca.SX.sym("z", len(unknown_names)), ca.SX.sym("c", len(CONDITION_ENTRIES))
        alpha, beta_e, phi, theta, psi_dot = ca.vertsplit(z[:5])
        V, h, gamma, beta_c = c[0], c[1], c[2], c[3]
        u, v, w = frames.body_velocity(V, alpha, beta_e, "experimental")          # 7.1.13-15
        g = model["g"]
        # a pull-up turns the velocity in the vertical plane: m V γ̇ = W (n − C_γ), γ̇ = θ̇
        theta_dot = (g * (c[CONDITION_ENTRIES.index("load_factor")] - ca.cos(gamma)) / V
                     if kind == "pull_up" else 0)
        p_, q_, r_ = frames.body_rates(phi, theta, 0, theta_dot, psi_dot)          # 7.3.17
        if names == _EULER:
            attitude = [phi, theta, 0]
        else:
            attitude = ca.vertsplit(frames.euler_to_quaternion(phi, theta, ca.SX(0)))
        x = ca.vertcat(u, v, w, p_, q_, r_, 0, 0, -h, *attitude)
        controls = z[5:]
        xdot = ca.substitute(model.rhs, ca.vertcat(model.x, model.u), ca.vertcat(x, controls))
        y = ca.substitute(model.y, ca.vertcat(model.x, model.u, model.s), ca.vertcat(x, controls, 0))
        out = dict(zip(model.output_names, ca.vertsplit(y)))
        sin_gamma = -ca.mtimes(frames.body_to_earth(phi, theta, 0)[2, :], ca.vertcat(u, v, w)) / V
        var, entry = _KIND_EQUATION[kind]
        last = (out["n"] if var == "n" else z[unknown_names.index(var)]) - c[CONDITION_ENTRIES.index(entry)]
        if kind in ("straight", "pull_up"):
            lateral, lateral_name = out["beta"] - beta_c, "beta"
        else:   # coordinated: no side force, F_y/m = r u − p w − g S_φ C_θ = 0 where v̇ = 0 (7.2.20)
            lateral, lateral_name = (r_ * u - p_ * w) / g - ca.sin(phi) * ca.cos(theta), "side_force"
        G = ca.vertcat(xdot[:3] / g, xdot[3:6] * V / g, sin_gamma - ca.sin(gamma), lateral, last)
        residual_names = ("u_dot", "v_dot", "w_dot", "p_dot", "q_dot", "r_dot", "gamma", lateral_name,
                          {"psi_dot": "psi_dot", "phi": "bank", "n": "load_factor"}[var])
        self._equations(model, kind, unknown_names, residual_names, z, c, model.p, G, x, controls, y, psi_dot)

    def _equations(self, model, kind, unknown_names, residual_names, z, c, q, G, x, controls, y, psi_dot):
        """Set up the solvers of ``G(z, c, q) = 0``: ``q`` the symbols after the condition
        (the model's parameters, and the mass of a point-mass model); ``x, controls, y`` the
        state, controls and outputs at the unknowns ``z``."""
        self.model, self.kind = model, kind
        self.unknown_names, self.residual_names = unknown_names, residual_names
        self._z, self._c, self._q, self._G = z, c, q, G
        self._xuy = ca.vertcat(x, controls, y, psi_dot)
        self.result_names = model.state_names + model.control_names + model.output_names + ("psi_dot",)
        cp = ca.vertcat(c, q)
        self.G = ca.Function("trim_residual", [z, cp], [G])
        self.newton = ca.rootfinder("trim_newton", "newton", self.G,
                                    {"error_on_fail": False, "abstol": NEWTON_TOL, "max_iter": 50})
        guards = ca.substitute(model.guard_function(model.x, model.u, model.p, model.s),
                               ca.vertcat(model.x, model.u, model.s), ca.vertcat(x, controls, 0))
        #: (x, u, y, G, guards) at the unknowns z: everything a TrimPoint needs, in one call
        self.post = ca.Function("trim_point", [z, cp], [x, controls, y, G, guards])
        self._psi_dot = ca.Function("trim_psi_dot", [z], [psi_dot])
        try:                  # the default parameter vector, checked once (None: some have no default)
            self.default_p = model.parameter_vector()
        except ModelInputError:
            self.default_p = None
        self._nearest: dict[int, ca.Function] = {}
        self._sens: ca.Function | None = None
        self._bounds: dict[Limits, tuple] = {}

    def psi_dot(self, z) -> float:
        """The turn rate ψ̇ [rad/s] at the unknowns ``z``."""
        return float(self._psi_dot(z))

    def evaluate(self, z, cp) -> list[np.ndarray]:
        """x, u, y, scaled residuals G and guard values at the unknowns z."""
        return [np.asarray(v).ravel() for v in self.post(z, cp)]

    # -- limits ---------------------------------------------------------------------------
    def bounds(self, limits: Limits):
        """(lower, upper) bounds on z: α and the control limits, |φ|, |θ|, |β| < 89°."""
        if limits not in self._bounds:
            lo = np.full(len(self.unknown_names), -np.inf)
            hi = np.full(len(self.unknown_names), np.inf)
            for i, name in enumerate(self.unknown_names):
                if name in ("beta", "phi", "theta", "mu"):
                    lo[i], hi[i] = -_NEAR_90, _NEAR_90
                elif name == "throttle":
                    lo[i], hi[i] = 0.0, 1.0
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
            c_req, p = ca.SX.sym("c_req", len(CONDITION_ENTRIES)), ca.SX.sym("p", self._q.numel())
            c = ca.vertcat(c_req[:k], ck, c_req[k + 1:])
            scale = ca.fmax(ca.fabs(c_req[k]), 1.0) if CONDITION_ENTRIES[k] in ("V", "h") else 1.0
            nlp = {"x": ca.vertcat(self._z, ck), "p": ca.vertcat(c_req, p),
                   "f": ((ck - c_req[k]) / scale) ** 2,
                   "g": ca.substitute(self._G, ca.vertcat(self._c, self._q), ca.vertcat(c, p))}
            self._nearest[k] = ca.nlpsol(f"trim_nearest_{CONDITION_ENTRIES[k]}", "ipopt", nlp, {
                "print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.tol": 1e-12,
                "ipopt.constr_viol_tol": 1e-12, "ipopt.max_iter": 500})
        return self._nearest[k]

    # -- sensitivities ----------------------------------------------------------------------
    @property
    def q_names(self) -> tuple[str, ...]:
        """Names of the values after the condition in ``cp``: the model's parameters."""
        return self.model.parameter_names

    def q_vector(self, p: dict, x: dict) -> np.ndarray:
        """The values after the condition in ``cp`` from a trim's parameters and states by name."""
        return np.array([p[n] for n in self.q_names])

    def sensitivity(self, z, condition, p, wrt: str) -> dict[str, float]:
        """d(name)/d(wrt) for every entry of :attr:`result_names` at the trim ``z`` (``p``: :meth:`q_vector`)."""
        if self._sens is None:
            cp = ca.vertcat(self._c, self._q)
            self._sens = ca.Function("trim_sensitivity", [self._z, cp], [
                ca.jacobian(self._G, self._z), ca.jacobian(self._G, cp),
                ca.jacobian(self._xuy, self._z), ca.jacobian(self._xuy, cp)])
        if wrt in condition.given:
            col = CONDITION_ENTRIES.index(wrt)
        elif wrt in self.q_names:
            col = len(CONDITION_ENTRIES) + self.q_names.index(wrt)
        else:
            raise TrimError(f"sensitivity wrt {wrt!r}: give a field of the {type(condition).__name__} "
                            f"condition ({', '.join(condition.given)}) or a parameter "
                            f"({', '.join(self.q_names)})")
        Gz, Gc, Qz, Qc = (np.asarray(m) for m in self._sens(z, np.r_[condition.vector(), p]))
        dz = -np.linalg.solve(Gz, Gc[:, col])
        return dict(zip(self.result_names, (Qz @ dz + Qc[:, col]).tolist()))


#: The states of the point-mass models (aerotraj.models.point_mass), 2-D and 3-D.
_POINT_MASS = (("r", "h", "V", "gamma", "m"), ("r", "y", "h", "V", "gamma", "psi", "m"))


def _is_point_mass(model: Model) -> bool:
    return model.state_names in _POINT_MASS


class _PointMassProblem(_TrimProblem):
    """Steady straight flight of a point-mass model: ``V̇ = γ̇ (= ψ̇) = 0`` at given V, h, γ and mass.

    The unknowns are the angle of attack and the throttle (and the bank ``mu`` in 3-D,
    which straight flight sets to zero); the equations are the flight-path equations
    PM.1–PM.3 of :mod:`aerotraj.models.point_mass` scaled like the rigid body's,
    ``V̇/g0`` and ``V γ̇/g0`` (``V ψ̇/g0``). The state is ``r = y = ψ = 0`` at the
    condition's h, V and γ with the mass given to :func:`~aerotraj.trim.trim` (the last
    entry of ``cp``, after the parameters).
    """

    def __init__(self, model: Model, kind: str):
        if kind != "straight":
            raise TrimError(f"a point-mass model trims in steady straight flight (Level or Climb); "
                            f"model {model.name!r} cannot be trimmed in a {kind.replace('_', ' ')} condition")
        three = len(model.state_names) == 7
        unknown_names = ("alpha", "mu", "throttle") if three else ("alpha", "throttle")
        z, c = ca.SX.sym("z", len(unknown_names)), ca.SX.sym("c", len(CONDITION_ENTRIES))
        mass = ca.SX.sym("m")
        V, h, gamma = c[0], c[1], c[2]
        x = ca.vertcat(0, 0, h, V, gamma, 0, mass) if three else ca.vertcat(0, h, V, gamma, mass)
        controls = z
        xdot = dict(zip(model.state_names, ca.vertsplit(
            ca.substitute(model.rhs, ca.vertcat(model.x, model.u), ca.vertcat(x, controls)))))
        y = ca.substitute(model.y, ca.vertcat(model.x, model.u, model.s), ca.vertcat(x, controls, 0))
        g = model["g0"]
        rates = ("V", "gamma", "psi") if three else ("V", "gamma")
        G = ca.vertcat(xdot["V"] / g, *(xdot[k] * V / g for k in rates[1:]))
        self._equations(model, kind, unknown_names, tuple(f"{k}_dot" for k in rates), z, c,
                        ca.vertcat(model.p, mass), G, x, controls, y, ca.SX(0))

    @property
    def q_names(self) -> tuple[str, ...]:
        """The model's parameters and the mass ``m``."""
        return self.model.parameter_names + ("m",)

    def q_vector(self, p: dict, x: dict) -> np.ndarray:
        """The parameters and the mass of a trim, by name."""
        return np.r_[[p[n] for n in self.model.parameter_names], x["m"]]
