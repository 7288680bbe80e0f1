"""aerotraj: the aircraft equations of motion of Phillips, *Mechanics of Flight*, Ch. 7,
as symbolic CasADi models, reused for simulation, trajectory optimisation, trim and
linearization."""

__version__ = "0.1.0"

from .linearize import LinearModel, linearize  # noqa: E402
from .trim import Climb, Level, Sideslip, TrimPoint, Turn, trim, trim_sweep  # noqa: E402
from .simulate import Stop, simulate  # noqa: E402
from .ocp import OptimalControlProblem, Solution  # noqa: E402
