"""The starting point of the trim's Newton iteration: a default guess, or the caller's.

For a rigid body the default is the stability axes of the reference flight and a
point-mass turn: α = 0, θ = γ, and for a turn the bank and rate of a point mass,
``tan φ = V Ω/g`` and ``n = cos γ/cos φ`` (so ``Ω = g tan φ/V``), with thrust a tenth of
the weight plus the climb's share, ``T = W (0.1 + sin γ)``; for a point-mass model
α = 3° and half throttle. A caller's guess is a neighbouring
:class:`~aerotraj.trim.point.TrimPoint` (warm start) or some of the unknowns by name.
"""

from __future__ import annotations

import math
from typing import Mapping

import numpy as np

from .conditions import CONDITION_ENTRIES, TrimError, _Condition, _finite
from .point import TrimPoint
from .problem import _PointMassProblem, _TrimProblem

__all__: list[str] = []          # package-internal: the starting points of aerotraj.trim.trim


def _default_guess(problem: _TrimProblem, condition: _Condition, p: np.ndarray) -> np.ndarray:
    """α = 0 (stability axes of the reference), θ = γ, bank and rate of a point-mass turn,
    thrust a tenth of the weight plus W sin γ; a point mass starts at α = 3°, half throttle."""
    if isinstance(problem, _PointMassProblem):
        return np.array([{"alpha": math.radians(3.0), "throttle": 0.5}.get(n, 0.0) for n in problem.unknown_names])
    model = problem.model
    par = dict(zip(model.parameter_names, p))
    W, g = par["W"], par["g"]
    c = dict(zip(CONDITION_ENTRIES, condition.vector()))
    kind = condition.kind
    if kind == "bank":
        phi = c["bank"]
    elif kind == "turn_rate":
        phi = math.atan(c["V"] * c["turn_rate"] / g)
    elif kind == "load_factor":          # n = C_γ / cos μ (a climbing turn)
        phi = math.acos(min(1.0, math.cos(c["gamma"]) / c["load_factor"]))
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
