"""Launch problems of a projectile: an application of the simulation and OCP layers.

:class:`ProjectileLaunch` answers the archer's questions about the arrow of Example
7.3.4 in the vertical plane (7.3.35): the bow elevation that hits a target (low and
high arc), the maximum range, and the envelope angle parting the two arcs. It uses only
the public API of :mod:`aerotraj.ocp` and :mod:`aerotraj.simulate`; nothing in those
generic packages imports it.

:class:`Launch3D` answers them in three dimensions with the six-degree-of-freedom arrow
in a wind vector: elevation and azimuth for a target (:mod:`.aim`), uphill and downhill
shots (:func:`inclined_shot`) and sight tapes (:func:`sight_tape`).
"""

from .aim import AimResult, Launch3D
from .inclined import InclinedShot, inclined_shot
from .planar import LaunchResult, ProjectileLaunch, launch_state
from .sight_tape import SightMark, SightTape, mark_distances, sight_tape

__all__ = ["ProjectileLaunch", "LaunchResult", "launch_state", "Launch3D", "AimResult", "InclinedShot",
           "inclined_shot", "SightMark", "SightTape", "sight_tape", "mark_distances"]
