"""Trajectory optimisation by direct collocation and Ipopt on any aerotraj model.

State the question with :class:`OptimalControlProblem` (controls piecewise constant or
piecewise polynomial on the mesh, :class:`ControlScheme`), ``build()`` it once into a
:class:`CollocationSolver`, and ``solve(data)`` as often as needed (warm-started);
each :class:`Solution` carries the trajectory and ``verify()`` re-simulates it with
CVODES. :class:`ShootingSolver` is an independent CVODES + Newton reference for square
problems; :class:`ProjectileLaunch` holds the launch-angle problems of the arrow of
Example 7.3.4 (bow elevation, maximum range).
"""

from .collocation import CollocationScheme, ControlScheme
from .launch import LaunchResult, ProjectileLaunch
from .problem import OptimalControlProblem, ProblemError
from .shooting import ShootingResult, ShootingSolver
from .solution import Solution, Verification
from .transcription import CollocationSolver

__all__ = ["OptimalControlProblem", "ProblemError", "CollocationScheme", "ControlScheme", "CollocationSolver",
           "Solution", "Verification", "ShootingSolver", "ShootingResult", "ProjectileLaunch", "LaunchResult"]
