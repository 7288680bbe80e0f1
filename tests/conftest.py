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

import pytest


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: a test over about 10 s (still run in CI; deselect with -m 'not slow')")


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
