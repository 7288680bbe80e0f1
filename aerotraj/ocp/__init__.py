"""Trajectory optimisation by direct collocation and Ipopt on any aerotraj model.

State the question with :class:`OptimalControlProblem` (controls piecewise constant or
piecewise polynomial on the mesh, :class:`ControlScheme`), ``build()`` it once into a
:class:`CollocationSolver`, and ``solve(parameters)`` as often as needed (each solve depends on
its arguments only; ``solve(..., start=previous)`` warm-starts from a previous solution);
each :class:`Solution` carries the trajectory and ``verify()`` re-simulates it with
CVODES. A flight in stages (boost then coast, a dropped mass, a time phase then a range
phase) is a :class:`MultiPhaseProblem`, solved as one NLP by the same core: a
:class:`PhaseTranscription` per phase, one :class:`NLPCore` for the NLP. Ipopt sees every NLP
automatically scaled (:mod:`aerotraj.ocp.scaling`). :class:`ShootingSolver` is an independent
CVODES + Newton reference for square problems. The package is generic: it knows no
application (the launch problems of the arrow live in :mod:`aerotraj.launch`).
"""

from .collocation import CollocationScheme, ControlScheme
from .multiphase import MultiPhaseProblem
from .multiphase_solver import MultiPhaseSolution, MultiPhaseSolver
from .errors import NotSolvedError
from .problem import OptimalControlProblem, ProblemError
from .refinement import MeshPass, MeshRefinement
from .shooting import ShootingResult, ShootingSolver
from .solution import Solution, Verification
from .nlp import NLPCore
from .transcription import SOLVERS, CollocationSolver, PhaseTranscription

__all__ = ["OptimalControlProblem", "ProblemError", "NotSolvedError", "CollocationScheme", "ControlScheme",
           "CollocationSolver", "PhaseTranscription", "NLPCore", "Solution", "Verification", "MeshPass",
           "MeshRefinement", "ShootingSolver", "ShootingResult", "SOLVERS", "MultiPhaseProblem",
           "MultiPhaseSolver", "MultiPhaseSolution"]
