"""Trajectory optimisation by direct collocation and Ipopt on any aerotraj model.

State the question with :class:`OptimalControlProblem`, ``build()`` it once into a
:class:`CollocationSolver`, and ``solve(data)`` as often as needed (warm-started);
each :class:`Solution` carries the trajectory and ``verify()`` re-simulates it with
CVODES.
"""

from .collocation import CollocationScheme
from .problem import OptimalControlProblem, ProblemError
from .solution import Solution, Verification
from .transcription import CollocationSolver

__all__ = ["OptimalControlProblem", "ProblemError", "CollocationScheme", "CollocationSolver", "Solution",
           "Verification"]
