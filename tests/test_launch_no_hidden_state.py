"""Issue 17 item 2: a launch answer depends only on its arguments, never on what ran before.

Every public launch solve (tests/launch_answers.py) is computed four ways — in a fresh
process on fresh objects; in another fresh process alone or in the reverse order; here on
shared objects in reverse order; and again on the same objects in forward order, after
every other call — and the four must agree to the last bit (``float.hex``).
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import launch_answers as answers

HERE = Path(__file__).resolve().parent


def _subprocess(*names):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(HERE.parent), str(HERE)])}
    proc = subprocess.run([sys.executable, str(HERE / "launch_answers.py"), *names], capture_output=True,
                          text=True, timeout=900, env=env, check=False)
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def fresh():
    return _subprocess()


@pytest.mark.slow
def test_every_launch_answer_is_the_same_in_any_order_and_process(fresh):
    assert set(fresh) == set(answers.CALLS)
    shared = answers.objects()
    names = list(answers.CALLS)
    backward = {name: answers.hexed(answers.CALLS[name](shared)) for name in reversed(names)}
    forward = {name: answers.hexed(answers.CALLS[name](shared)) for name in names}
    alone = _subprocess(*reversed(names[-4:]), "elevation_newton_high")
    for name in names:
        assert backward[name] == fresh[name], name
        assert forward[name] == fresh[name], name
    for name, value in alone.items():
        assert value == fresh[name], name


def test_the_issue_17_case_alone_equals_inside_its_file():
    """test_ocp_newton's both-arcs check failed alone (3.28e-9° against 1e-9°): warm state carried over."""
    from aerotraj.launch import ProjectileLaunch

    first = ProjectileLaunch()
    alone = first.elevation(300.0, arc="high", solver="newton")
    other = ProjectileLaunch()
    other.elevation(300.0)
    other.elevation(320.0, arc="high")
    other.max_range()
    after = other.elevation(300.0, arc="high", solver="newton")
    assert alone.elevation.hex() == after.elevation.hex()
    assert alone.time_of_flight.hex() == after.time_of_flight.hex()
