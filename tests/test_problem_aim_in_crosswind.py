"""problems/aim_in_crosswind.py: the printed aim against a scipy shooting of the 6-DOF equations."""

import math
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

import reference_6dof as ref

SCRIPT = Path(__file__).resolve().parents[1] / "problems" / "aim_in_crosswind.py"


def test_printed_aim_matches_scipy_shooting(tmp_path):
    run = subprocess.run([sys.executable, str(SCRIPT), "--out", str(tmp_path)], capture_output=True, text=True,
                         env={"MPLBACKEND": "Agg", "PATH": "", "PYTHONPATH": os.environ["PYTHONPATH"]}, timeout=600)
    assert run.returncode == 0, run.stderr
    azimuth = float(re.search(r"aim azimuth\s+ψ0 = (-?[\d.]+)°", run.stdout).group(1))
    elevation = float(re.search(r"aim elevation θ0 = (-?[\d.]+)°", run.stdout).group(1))
    theta, psi = ref.scipy_aim(300.0, 0.0, 0.0, (0.0, 10.0, 0.0), [0.12, 0.0])
    assert azimuth == pytest.approx(math.degrees(psi), abs=1e-7)
    assert elevation == pytest.approx(math.degrees(theta), abs=1e-7)
    assert (tmp_path / "aim_in_crosswind.png").stat().st_size > 10_000
