"""How a simulation fails: CVODES gave up, or the run reached a guard of the model."""

from __future__ import annotations

import re

from ..model import SingularityError
from ..trajectory import Trajectory

__all__ = ["SimulationError", "GuardViolation", "cvodes_flag", "hint"]


class SimulationError(RuntimeError):
    """CVODES failed during a run.

    Parameters
    ----------
    message : str
        Which solver failed, where, and what to try.
    trajectory : Trajectory or None
        The run up to the last point the integrator reached, for inspection.
    s_reached : float or None
        The value of the independent variable reached.
    """

    def __init__(self, message: str, trajectory: Trajectory | None = None, s_reached: float | None = None):
        super().__init__(message)
        self.trajectory = trajectory
        self.s_reached = s_reached


class GuardViolation(SingularityError):
    """A run reached a guard of the model: its equations are singular or invalid there.

    Parameters
    ----------
    message : str
        The guard's message (what is wrong, what to use instead) and where it was hit.
    trajectory : Trajectory or None
        The run up to the last sample before the guard (None if the initial state
        already violates it).
    s_reached : float
        Where the guard was reached (located to integrator tolerance).
    guard : str
        The guard's name (``"gimbal_lock"``, ``"monotonic_x_f"``, ...).
    """

    def __init__(self, message: str, trajectory: Trajectory | None, s_reached: float, guard: str):
        super().__init__(message)
        self.trajectory = trajectory
        self.s_reached = s_reached
        self.guard = guard


def cvodes_flag(err: Exception) -> str:
    """The CVODES return flag in a CasADi error message (or its last line)."""
    found = re.search(r'CVode returned "(\w+)"', str(err))
    return found.group(1) if found else str(err).strip().splitlines()[-1]


def hint(flag: str, rtol: float, atol: float, max_steps: int) -> str:
    """What to try after a CVODES failure with return flag ``flag``."""
    if flag == "CV_TOO_MUCH_WORK":
        return (f"more than max_steps={max_steps} steps between two output points: the solution may be "
                f"blowing up (look at the last states), or raise max_steps or use a finer grid")
    if flag == "CV_TOO_MUCH_ACC":
        return f"rtol={rtol:g}, atol={atol:g} are tighter than the arithmetic allows: loosen them"
    if flag in ("CV_ERR_FAILURE", "CV_CONV_FAILURE"):
        return ("the step size collapsed: the right-hand side may be singular or discontinuous here, or "
                "the problem stiff (try method='bdf')")
    if flag in ("CV_RHSFUNC_FAIL", "CV_REPTD_RHSFUNC_ERR", "CV_UNREC_RHSFUNC_ERR", "CV_FIRST_RHSFUNC_ERR"):
        return "the right-hand side returned NaN or inf: the model is singular or invalid at this state"
    return "see the CVODES documentation of this flag"
