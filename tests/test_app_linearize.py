"""The ``aerotraj linearize`` console command (issue 5, items 6–7)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from aerotraj import export
from aerotraj.apps.linearize import main
from aerotraj.cli import main as cli_main

import navion_reference

REPO = Path(__file__).resolve().parents[1]

#: navion.json level at V_ref, constant density (data README, "Checked values").
ROOTS = {"short period": (-2.4972, 2.5568), "phugoid": (-0.016734, 0.21388), "roll": (-8.4367, 0.0),
         "spiral": (-0.0083575, 0.0), "Dutch roll": (-0.48590, 2.3470)}


def test_json_output_has_the_named_modes_and_matrices(capsys):
    assert cli_main(["linearize", "navion", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["trim"]["success"] and result["trim"]["condition"]["type"] == "Level"
    modes = {m["name"]: m for m in result["modes"]}
    for name, (re, _) in ROOTS.items():
        got = complex(*modes[name]["eigenvalue"])
        navion_reference.assert_root_matches(name, got)
        assert modes[name]["wn"] == pytest.approx(abs(got)) and modes[name]["zeta"] == pytest.approx(-re / abs(got),
                                                                                                      rel=1e-3)
    assert modes["phugoid"]["period"] == pytest.approx(2 * math.pi / 0.21388, rel=1e-3)
    assert modes["heading"]["kind"] == "neutral" and modes["heading"]["generalized"]
    assert [s["name"] for s in result["states"]][:3] == ["u", "v", "w"]
    assert np.array(result["A"]).shape == (12, 12) and np.array(result["B"]).shape == (12, 4)
    assert [o["name"] for o in result["outputs"]] == ["V", "alpha", "beta", "gamma", "h", "n"]
    # the JSON is a linear model aerotraj reads back
    back = export.from_dict(result)
    np.testing.assert_array_equal(back.A, np.array(result["A"]))


def test_export_option_writes_only_the_chosen_formats(tmp_path, capsys):
    assert main(["navion", "--export", str(tmp_path / "lin"), "--format", "npz,casadi", "--speed", "150",
                 "--atmosphere", "--altitude", "5000"]) == 0
    out = capsys.readouterr().out
    assert sorted(p.name for p in (tmp_path / "lin").iterdir()) == ["navion.casadi", "navion.npz"]
    assert "height" in out                    # z_f couples with the atmosphere (aerotraj.modes)
    lin = export.load_npz(tmp_path / "lin" / "navion.npz")
    u, v, w = (lin.x0[lin.state_names.index(n)] for n in ("u", "v", "w"))
    assert math.sqrt(u * u + v * v + w * w) == pytest.approx(150.0, rel=1e-12)
    assert lin.x0[lin.state_names.index("z_f")] == pytest.approx(-5000.0)


def test_a_turn_is_coupled(capsys):
    assert main(["navion", "--bank", "30"]) == 0
    out = capsys.readouterr().out
    assert "coupled: not a symmetric flight" in out and "Dutch roll" in out


def test_bad_requests_say_what_is_wrong(tmp_path, capsys):
    assert main(["navion", "--outputs", "V,Vel"]) == 2                  # bad input
    assert "outputs: 'Vel' is not a state, control or output" in capsys.readouterr().err
    assert main([str(tmp_path / "missing.json")]) == 2
    assert "no aircraft data file" in capsys.readouterr().err
    assert main(["navion", "--speed", "40"]) == 1          # below the stall speed: no trim
    err = capsys.readouterr().err
    assert "no trim to linearize about" in err and "alpha_max" in err
    assert main(["navion", "--format", "c,mat"]) == 2
    assert "unknown format 'mat'; choose from c, casadi, npz, json, matlab" in capsys.readouterr().err
