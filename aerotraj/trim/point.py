"""The results of a trim: :class:`TrimPoint` (one condition) and :class:`TrimSweep` (many).

A :class:`TrimPoint` carries the states, controls, parameters and outputs at the trim by
name (``linearize`` accepts it directly), the scaled residuals of the nine trim
equations of :mod:`aerotraj.trim.problem` (accelerations of 7.2.20 over g and g/V,
angles in radians), and ``success``, ``status``, ``message`` and solver statistics in the
style of scipy's ``OptimizeResult``. :meth:`TrimPoint.sensitivity` differentiates the
trim by the implicit function theorem on ``G(z, c, p) = 0``: ``dz/dc = −G_z⁻¹ ∂G/∂c``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..aero.aircraft_data import Limits
from ..model import Model
from .conditions import CONDITION_ENTRIES, TrimError, _Condition
from .problem import _problem

__all__ = ["TrimPoint", "TrimSweep"]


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
        return problem.sensitivity(self._z, self.condition, problem.q_vector(self.p, self.x), wrt)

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
        the sweep (NaN where a point did not trim).

        Parameters
        ----------
        name : str
            A field of the swept conditions, or a state, control, output or ``psi_dot``.
        """
        out = []
        for pt in self.points:
            if name in pt.condition.given:
                out.append(getattr(pt.condition, name))
            else:
                out.append(pt[name] if pt.success else math.nan)
        return np.array(out, dtype=float)


def _point(problem, condition, z, cp, limits, success, status, message, stats, limiting=(),
           achievable=None, post=None) -> TrimPoint:
    """The :class:`TrimPoint` of ``problem`` at the unknowns ``z`` (``post``: their evaluation)."""
    model = problem.model
    x, u, y, r, _ = problem.evaluate(z, cp) if post is None else post
    return TrimPoint(model=model, condition=condition, x=dict(zip(model.state_names, x.tolist())),
                     u=dict(zip(model.control_names, u.tolist())),
                     p=dict(zip(model.parameter_names, cp[len(CONDITION_ENTRIES):].tolist())),
                     outputs=dict(zip(model.output_names, y.tolist())), psi_dot=problem.psi_dot(z),
                     residuals=dict(zip(problem.residual_names, r.tolist())), success=success, status=status,
                     message=message, stats=stats, limits=limits, limiting=tuple(limiting),
                     achievable=achievable, _z=z)
