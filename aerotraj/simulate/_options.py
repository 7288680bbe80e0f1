"""The CVODES settings of every integration in aerotraj, in one place.

:class:`Options` holds a run's tolerances, step limit and linear multistep method
(checked once); :func:`cvodes_options` gives the options dictionary of
``casadi.integrator(..., "cvodes", ...)`` that :func:`~aerotraj.simulate.simulate`,
:func:`~aerotraj.simulate.simulate_batch` and the optimal-control re-simulations
(``Solution.verify()``, the shooting reference) all use, so a collocation answer is
checked by the same integrator settings a user's simulation runs with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..model import ModelInputError

__all__ = ["METHODS", "MAX_STEPS", "Options", "cvodes_options"]

#: CVODES linear multistep methods: Adams–Moulton (non-stiff) or BDF (stiff).
METHODS = ("adams", "bdf")
#: Default limit of CVODES steps between two output points.
MAX_STEPS = 100_000


@dataclass(frozen=True)
class Options:
    """CVODES settings of a run (hashable: part of the cache keys).

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute tolerances (positive).
    max_steps : int
        Maximum steps between two output points.
    method : {"adams", "bdf"}
        Linear multistep method.
    """

    rtol: float
    atol: float
    max_steps: int
    method: str
    #: Options already checked, by their argument values (:meth:`of`).
    _checked: ClassVar[dict] = {}

    def __post_init__(self):
        for name in ("rtol", "atol"):
            val = getattr(self, name)
            if not (isinstance(val, (int, float)) and not isinstance(val, bool) and math.isfinite(val) and val > 0):
                raise ModelInputError(f"{name} must be a positive finite number, got {val!r}")
            object.__setattr__(self, name, float(val))
        if not (isinstance(self.max_steps, (int, np.integer)) and not isinstance(self.max_steps, bool)
                and self.max_steps > 0):
            raise ModelInputError(f"max_steps must be a positive integer, got {self.max_steps!r}")
        if self.method not in METHODS:
            raise ModelInputError(f"method must be one of {', '.join(map(repr, METHODS))}, got {self.method!r}")

    @classmethod
    def of(cls, rtol, atol, max_steps, method) -> "Options":
        """``Options(rtol, atol, max_steps, method)``, checked once per distinct argument values."""
        key = (type(rtol), rtol, type(atol), atol, type(max_steps), max_steps, method)
        known = cls._checked
        try:
            return known[key]
        except (KeyError, TypeError):                   # new, or unhashable (then checked and refused)
            opts = cls(rtol, atol, max_steps, method)
            if len(known) > 256:
                known.clear()
            known[key] = opts
            return opts

    def cvodes(self, **extra) -> dict:
        """Options of ``casadi.integrator(..., "cvodes", ...)``."""
        return {"reltol": self.rtol, "abstol": self.atol, "max_num_steps": int(self.max_steps),
                "linear_multistep_method": self.method, "quad_err_con": True,
                # a right-hand side returning inf or NaN is a recoverable failure for CVODES, and
                # the failures of a run are reported by simulate itself: no warnings on the terminal
                "disable_internal_warnings": True, "show_eval_warnings": False, **extra}


def cvodes_options(rtol: float, atol: float, max_steps: int = MAX_STEPS, method: str = "adams", **extra) -> dict:
    """The options of ``casadi.integrator(name, "cvodes", ...)`` for these settings.

    Adams–Moulton by default (flights are not stiff), the quadratures in the error test
    (``quad_err_con``), and CVODES's own warnings off: a failure is reported by the caller.

    Parameters
    ----------
    rtol, atol : float
        Relative and absolute tolerances (positive, finite).
    max_steps : int, optional
        Maximum steps between two output points.
    method : {"adams", "bdf"}, optional
        Linear multistep method.
    **extra
        Further CVODES options, added as given (e.g. ``{"nonlinear_solver_iteration": ...}``).

    Returns
    -------
    dict
        The options dictionary.

    Raises
    ------
    aerotraj.model.ModelInputError
        A tolerance that is not a positive finite number, a step limit that is not a
        positive integer or an unknown method (the message names it).
    """
    return Options.of(rtol, atol, max_steps, method).cvodes(**extra)
