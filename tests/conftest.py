"""Shared test set-up: the ``slow`` marker and fixtures several test modules use.

Habits (add fixtures here when a second module needs them):

- A fixture may share an *immutable* object (a :class:`aerotraj.model.Model`, a data
  file) across tests; anything that solves (an OCP solver, a launch object) is created
  fresh by each test or module that uses it, so no test depends on what another solved.
- Tests over about 10 s carry ``@pytest.mark.slow``; they still run in CI
  (``-m "not slow"`` skips them while working).
"""
from __future__ import annotations

import contextlib
import io
import os
from pathlib import Path

import pytest

#: The checkout under test: imported from here in this process (pyproject's pytest
#: ``pythonpath``) and in every child process (``PYTHONPATH``), never from an install elsewhere.
ROOT = Path(__file__).resolve().parents[1]


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: a test over about 10 s (still run in CI; deselect with -m 'not slow')")
    paths = [p for p in os.environ.get("PYTHONPATH", "").split(os.pathsep) if p]
    if not any(Path(p).resolve() == ROOT for p in paths):
        os.environ["PYTHONPATH"] = os.pathsep.join([str(ROOT), *paths])
    import aerotraj
    if Path(aerotraj.__file__).resolve().parent != ROOT / "aerotraj":
        pytest.exit(f"the tests import aerotraj from {aerotraj.__file__}, not from this checkout {ROOT}; "
                    f"run them from the checkout (python -m pytest) or with PYTHONPATH={ROOT}", returncode=4)


@pytest.fixture(scope="session")
def navion_model():
    """The built-in Navion as a 12-state Euler model (immutable, safe to share)."""
    from aerotraj.models import aircraft_model
    return aircraft_model("navion")


@pytest.fixture
def console():
    """Run the console in this process: ``console(argv) -> (status, stdout, stderr)``."""
    from aerotraj import cli

    def run(argv):
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = cli.main([str(a) for a in argv])
        return status, out.getvalue(), err.getvalue()
    return run
