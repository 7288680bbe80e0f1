"""Every public launch solve, as a function of its arguments: for the no-hidden-state tests.

``python tests/launch_answers.py`` prints, as JSON, the answers of :data:`CALLS` each
computed on fresh objects (``float.hex``, so that equality is to the last bit).
"""

import json
import math
import sys

from aerotraj.launch import Launch3D, ProjectileLaunch, inclined_shot, sight_tape
from aerotraj.models import Wind

CROSS = Wind(head=2.0, cross=8.0)


def objects():
    """Fresh launch objects: planar, 3-D in still air, 3-D in a crosswind."""
    return {"plane": ProjectileLaunch(), "still": Launch3D(), "cross": Launch3D(wind=CROSS)}


def _aim(res):
    return [res.elevation, res.azimuth, res.time_of_flight]


def _launch(res):
    return [res.elevation, res.time_of_flight, res.speed]


CALLS = {
    "elevation": lambda o: _launch(o["plane"].elevation(300.0)),
    "elevation_wind_height": lambda o: _launch(o["plane"].elevation(250.0, height=1.0, wind=5.0)),
    "elevation_high": lambda o: _launch(o["plane"].elevation(300.0, arc="high")),
    "elevation_newton_high": lambda o: _launch(o["plane"].elevation(300.0, arc="high", solver="newton")),
    "max_range": lambda o: _launch(o["plane"].max_range(height=1.0)),
    "envelope": lambda o: list(o["plane"].envelope(200.0)),
    "resolve": lambda o: _launch(o["plane"].resolve(330.0, height=0.5, start=o["plane"].elevation(300.0))),
    "aim_still": lambda o: _aim(o["still"].aim(240.0, 30.0, 1.0)),
    "aim_cross": lambda o: _aim(o["cross"].aim(250.0, 20.0, 1.0)),
    "aim_cross_far": lambda o: _aim(o["cross"].aim(600.0)),
    "max_range_cross": lambda o: _aim(o["cross"].max_range(0.1)),
    "inclined": lambda o: [inclined_shot(o["still"], 300.0, math.radians(20.0)).aim.elevation,
                           inclined_shot(o["still"], 300.0, math.radians(20.0)).compensated_distance],
    "tape": lambda o: [m.elevation for m in sight_tape(o["cross"], [90.0, 150.0, 210.0]).marks],
    "drift": lambda o: [o["cross"].drift(o["cross"].aim(200.0))],
}


def hexed(values):
    """The numbers as ``float.hex`` strings (equal strings: equal to the last bit)."""
    return [float(v).hex() for v in values]


def fresh(names):
    """Each call on fresh objects."""
    return {name: hexed(CALLS[name](objects())) for name in names}


if __name__ == "__main__":
    print(json.dumps(fresh(sys.argv[1:] or list(CALLS))))
