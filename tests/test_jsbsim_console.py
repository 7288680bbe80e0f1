"""The console commands on aircraft imported from JSBSim (issue 16, item 3), as a user runs them.

``aerotraj trim jsbsim:c172p --speed 100 --altitude 4000``, ``aerotraj linearize jsbsim:737
... --export DIR``, trim sweeps and named modes; the AIRCRAFT argument as ``jsbsim:NAME``,
an ``.xml`` path or its folder; every bad argument one line on stderr with exit status 2.
The numbers are checked against JSBSim itself (``tests/jsbsim_reference.py``) where the
console prints them.
"""

import importlib.util
import json
import math
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import jsbsim_reference as ref
from test_jsbsim_trim import GEAR_UP

from aerotraj.apps.linearize import main as linearize_main
from aerotraj.apps.trim import main as trim_main
from aerotraj.cli import main as cli_main

ROOT = Path(__file__).resolve().parents[1]
C172P = Path(importlib.util.find_spec("jsbsim").origin).parent / "aircraft" / "c172p"


def console(*argv: str) -> subprocess.CompletedProcess:
    """``aerotraj ARGV`` in a fresh interpreter, as typed at a terminal."""
    env = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", "aerotraj.cli", *argv], capture_output=True, text=True,
                          env=env, timeout=300)


def test_trim_jsbsim_c172p_at_the_console_matches_jsbsim():
    done = console("trim", "jsbsim:c172p", "--speed", "169", "--altitude", "4000", "--json")
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""
    result = json.loads(done.stdout)
    assert result["success"] and result["aircraft"] == "c172" and result["units"] == "english"
    jsb = ref.trim("c172p", 169.0, 4000.0, properties=GEAR_UP)
    # the console flies the standard atmosphere and g = 32.174 (not JSBSim's 45° Earth):
    # the same flight to what that changes (0.04 % in weight: ~0.01° in α)
    assert math.degrees(abs(result["x"]["theta"] - jsb.alpha)) < 0.03
    assert math.degrees(abs(result["u"]["de"] - jsb.elevator)) < 0.05
    assert result["u"]["T"] == pytest.approx(jsb.total_thrust, rel=0.005)


def test_trim_table_of_an_imported_aircraft_shows_its_outputs(capsys):
    assert cli_main(["trim", "jsbsim:c172p", "--speed", "100", "--altitude", "4000"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("c172: trimmed: level flight at V = 100 ft/s, h = 4000 ft")
    rows = {line[:23].strip(): line[23:].split() for line in out.splitlines()[3:] if line[:1].isalpha()}
    assert rows["lift L"][1] == "lbf" and rows["drag D"][1] == "lbf" and "Mach number" in rows
    lift, alpha = float(rows["lift L"][0]), math.radians(float(rows["angle of attack alpha"][0]))
    thrust, drag = float(rows["thrust T"][0]), float(rows["drag D"][0])
    # level flight: lift + T sin α carries the weight (W = 1880 lbf), T cos α = D
    assert lift + thrust * math.sin(alpha) == pytest.approx(1880.0, rel=2e-3)
    assert thrust * math.cos(alpha) == pytest.approx(drag, rel=2e-3)


def test_the_xml_file_and_its_folder_are_the_same_aircraft(capsys):
    results = []
    for source in (str(C172P / "c172p.xml"), str(C172P), "jsbsim:c172p"):
        assert trim_main([source, "--speed", "150", "--altitude", "2000", "--json"]) == 0
        results.append(json.loads(capsys.readouterr().out))
    assert results[0]["x"] == results[1]["x"] == results[2]["x"]


def test_trim_sweep_of_an_imported_aircraft(capsys, tmp_path):
    assert trim_main(["jsbsim:c172p", "--speeds", "100", "180", "--points", "5", "--altitude", "3000",
                      "--json", "--out", str(tmp_path)]) == 0
    result = json.loads(capsys.readouterr().out)
    assert [pt["success"] for pt in result["points"]] == [True] * 5
    alphas = [pt["x"]["theta"] for pt in result["points"]]
    assert np.all(np.diff(alphas) < 0)                          # slower needs more α
    assert (tmp_path / "trim_sweep.png").stat().st_size > 0
    jsb = ref.trim("c172p", 140.0, 3000.0, properties=GEAR_UP)
    assert math.degrees(abs(result["points"][2]["x"]["theta"] - jsb.alpha)) < 0.03


def test_linearize_jsbsim_737_exports_and_names_the_modes(capsys, tmp_path):
    export = tmp_path / "export"
    assert linearize_main(["jsbsim:737", "--speed", "780", "--altitude", "35000", "--export", str(export),
                           "--format", "npz,json", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    names = {m["name"] for m in result["modes"]}
    assert {"short period", "phugoid", "Dutch roll", "roll", "spiral"} <= names
    saved = np.load(export / "jsbsim_737.npz")
    A = saved["A"]
    assert A.shape == (12, 12) and np.all(np.isfinite(A))
    assert np.allclose(json.loads((export / "jsbsim_737.json").read_text())["A"], A, rtol=1e-12, atol=0)
    assert [o["name"] for o in result["outputs"]] == ["V", "alpha", "beta", "gamma", "h", "n"]


@pytest.mark.parametrize("argv, message", [
    (["trim", "jsbsim:nosuch", "--speed", "100"], r"no aircraft 'nosuch' in the jsbsim package; shipped: 737"),
    (["trim", "/no/such/plane.xml", "--speed", "100"], r"'/no/such/plane.xml': no such file or folder"),
    (["trim", "jsbsim:c172p"], r"--speed: c172 has no reference speed .*give --speed V in ft/s"),
    (["linearize", "jsbsim:c172p", "--altitude", "1000"], r"--speed: c172 has no reference speed"),
    (["envelope", "jsbsim:c172p"], r"the envelope needs the limits and thrust data"),
])
def test_bad_aircraft_arguments_are_one_line(argv, message):
    done = console(*argv)
    assert done.returncode == 2, done.stderr
    assert done.stdout == "" and len(done.stderr.strip().splitlines()) == 1
    assert re.search(message, done.stderr), done.stderr
    assert "Traceback" not in done.stderr


def test_an_xml_that_is_not_an_aircraft_is_one_line(tmp_path):
    path = tmp_path / "engine.xml"
    path.write_text('<?xml version="1.0"?>\n<turbine_engine name="x"/>\n')
    done = console("trim", str(path), "--speed", "100")
    assert done.returncode == 2
    assert done.stderr.strip() == (f"aerotraj trim: error: AIRCRAFT '{path}': {path}:2: <turbine_engine name=\"x\">: "
                                   f"not a JSBSim aircraft: the root element is <turbine_engine>, not <fdm_config>")


def test_jsbsim_not_installed_gives_the_install_command(monkeypatch, capsys):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec", lambda name, *a: None if name == "jsbsim" else real(name, *a))
    assert trim_main(["jsbsim:c172p", "--speed", "100"]) == 2
    err = capsys.readouterr().err
    assert "pip install 'aerotraj[jsbsim]'" in err and len(err.strip().splitlines()) == 1
