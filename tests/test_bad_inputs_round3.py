"""Hostile inputs of issue 18 (round 3), one row each, with the class of failure each row guards.

Classes: ``traceback`` (no traceback, one clear line), ``wrong`` (no silent wrong answer),
``file`` (no lost file), ``crash`` (no crash), ``hang`` (no hang). Library rows expect an
exception type and a message pattern naming the argument; console rows an exit status and
a pattern of the last stderr line. The earlier rounds' tables stay in
tests/test_bad_inputs_library.py and tests/test_bad_inputs_console.py; the file and cache
rows are tests/test_output_trust.py and tests/test_kernel_cache.py (counted in CLASSES).
"""
import collections
import math
import re

import pytest

from aerotraj.model import ModelInputError
from aerotraj.models import ARROW_7_3_4
from aerotraj.simulate import BatchEngine

RANGED = ARROW_7_3_4.model().with_independent("x_f")
X0 = {"u": 210.0, "w": 0.0, "q": 0.0, "t": 0.0, "z_f": 0.0, "theta": 0.1}

LIBRARY = []
CONSOLE = []
#: Rows of other files, by class: tests/test_output_trust.py (6 file rows) and
#: tests/test_kernel_cache.py (6 crash rows: damaged, foreign, other owner, symlink, mode) and the
#: two scheduler rows below (a fixture each).
ELSEWHERE = {"file": 6, "crash": 6, "traceback": 1, "hang": 1}


def lib(cls, name, call, exc, pattern):
    LIBRARY.append(pytest.param(call, exc, pattern, id=f"{cls}: {name}"))


def con(cls, name, argv, status, pattern):
    CONSOLE.append(pytest.param(argv, status, pattern, id=f"{cls}: {name}"))


# ----------------------------------------------------------------------------- batch engine
lib("wrong", "BatchEngine steps 2**31 (a C int wraps)", lambda: BatchEngine(RANGED, 2**31), ModelInputError,
    r"steps must be at most 10,000,000 .*got 2,147,483,648")
lib("wrong", "BatchEngine steps 10.5", lambda: BatchEngine(RANGED, 10.5), ModelInputError,
    r"steps must be a whole number, got 10\.5")
lib("traceback", "BatchEngine(None, 10)", lambda: BatchEngine(None, 10), ModelInputError,
    r"model must be an aerotraj Model .*got None")
for bad in (-1, 0, math.nan, "a", None):
    lib("wrong" if bad in (-1, 0) else "traceback", f"for_tolerance tolerance h={bad!r}",
        lambda bad=bad: BatchEngine.for_tolerance(RANGED, X0, span=300.0, tolerance={"h": bad}),
        ModelInputError, r"tolerance\['h'\] must be (greater than zero|a number|finite)")
lib("traceback", "for_tolerance tolerance {}", lambda: BatchEngine.for_tolerance(RANGED, X0, span=300.0,
                                                                                  tolerance={}),
    ModelInputError, r"tolerance must be a non-empty dict")
lib("wrong", "check tolerance h=-1", lambda: BatchEngine(RANGED, 10).check(X0, span=300.0, tolerance={"h": -1}),
    ModelInputError, r"tolerance\['h'\] must be greater than zero, got -1")
lib("wrong", "for_tolerance max_steps below start",
    lambda: BatchEngine.for_tolerance(RANGED, X0, span=300.0, tolerance={"h": 1e-3}, start=64, max_steps=8),
    ModelInputError, r"max_steps must be at least 64, got 8")


# ----------------------------------------------------------------------------- dispersion
def _dispersion(samples):
    from aerotraj.dispersion import Dispersion, Normal, PlanarLaunch
    return Dispersion(PlanarLaunch(300.0, math.radians(1.0)), {"speed": Normal(3.0)}, samples=samples)


lib("wrong", "Dispersion samples=1 (a NaN ellipse)", lambda: _dispersion(1), ValueError,
    r"samples must be an integer ≥ 2 \(the statistics need a spread\), got 1")
con("wrong", "dispersion --samples 1", ["dispersion", "--samples", "1"], 2,
    r"argument --samples: 1 samples: give 2 to ")
con("traceback", "dispersion samples flying backwards", ["dispersion", "--samples", "200", "--wind-sd", "300"], 1,
    r"no answer: .*does not reach the target plane.* spreads are too wide")

# ----------------------------------------------------------------------------- caps that follow the machine
con("hang", "dispersion --workers 64 on this machine", ["dispersion", "--workers", "64"], 2,
    r"argument --workers: 64 workers on a machine with \d+ cores?; give at most \d+, or add --force-workers")
con("hang", "envelope --workers 64", ["envelope", "navion", "--workers", "64"], 2,
    r"--force-workers")
con("hang", "envelope grid of 101 x 100 points", ["envelope", "navion", "--altitudes", *map(str, range(101)),
                                                  "--speeds", *map(str, range(100, 200))], 2,
    r"--altitudes × --speeds: 10100 grid points: give at most 10000")


@pytest.mark.parametrize("call, exc, pattern", LIBRARY)
def test_library_row(call, exc, pattern):
    with pytest.raises(exc, match=pattern) as info:
        result = call()
        pytest.fail(f"no error; returned {result!r:.200}")
    assert "assertion" not in str(info.value).lower()


@pytest.mark.parametrize("argv, status, pattern", CONSOLE)
def test_console_row(console, argv, status, pattern):
    got, out, err = console(argv)
    assert "Traceback" not in out + err
    assert got == status, err
    lines = err.strip().splitlines()
    assert lines and re.search(pattern, lines[-1]), err
    if status == 2:
        assert len(lines) == 1, err


def test_the_table_by_class():
    """The totals the lead's note quotes (printed with -s)."""
    classes = collections.Counter(ELSEWHERE)
    for row in LIBRARY + CONSOLE:
        classes[row.id.split(":")[0]] += 1
    print("\nround-3 hostile-input rows by class:", dict(sorted(classes.items())),
          "total", sum(classes.values()))
    assert set(classes) <= {"traceback", "wrong", "file", "crash", "hang"}


# ----------------------------------------------------------------------------- a scheduler that is not one
@pytest.fixture
def not_a_scheduler():
    """A TCP server on a free local port that answers like a web server, or says nothing."""
    import socket
    import threading

    servers = []

    def start(reply: bytes | None):
        sock = socket.socket()
        sock.bind(("127.0.0.1", 0))
        sock.listen(4)
        held = []

        def serve():
            while True:
                try:
                    conn, _ = sock.accept()
                except OSError:
                    return
                held.append(conn)
                if reply is not None:
                    conn.sendall(reply)

        threading.Thread(target=serve, daemon=True).start()
        servers.append((sock, held))
        return f"tcp://127.0.0.1:{sock.getsockname()[1]}"

    yield start
    for sock, held in servers:
        for conn in held:
            conn.close()
        sock.close()


HTTP = b"HTTP/1.1 400 Bad Request\r\nContent-Type: text/html\r\nContent-Length: 11\r\n\r\nBad request" * 4


@pytest.mark.parametrize("reply", [HTTP, None], ids=["traceback: an HTTP server answers", "hang: a silent server"])
def test_a_scheduler_address_that_is_no_scheduler_is_one_line(console, not_a_scheduler, monkeypatch, reply):
    from aerotraj import parallel
    monkeypatch.setattr(parallel, "CONNECT_SECONDS", 3.0)
    address = not_a_scheduler(reply)
    status, out, err = console(["dispersion", "--samples", "10", "--scheduler", address])
    assert "Traceback" not in out + err and status == 2, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and ("answered, but not as a Dask scheduler" in lines[0] if reply else
                                "did not answer as a Dask scheduler" in lines[0]), err
    assert address in lines[0]
