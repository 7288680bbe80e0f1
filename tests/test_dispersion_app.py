"""``aerotraj dispersion``: result.json keys and values, the figure, exit statuses, no Dask."""

import importlib.util
import json
import math

import numpy as np
import pytest

from aerotraj import cli
from aerotraj.dispersion import Dispersion, Normal, SpatialLaunch
from aerotraj.launch import Launch3D
from aerotraj.models import Wind


def test_json_holds_the_statistics_of_the_study_it_ran(capsys, tmp_path):
    assert cli.main(["dispersion", "--samples", "300", "--seed", "4", "--wind-sd", "1", "--target-radius", "6",
                     "--json", "--out", str(tmp_path)]) == 0
    printed = json.loads(capsys.readouterr().out)
    written = json.loads((tmp_path / "result.json").read_text())
    assert printed == written
    assert (tmp_path / "dispersion.png").stat().st_size > 10_000
    assert printed["samples"] == 300 and printed["seed"] == 4
    assert printed["elevation_deg"] == pytest.approx(7.191258635, abs=1e-8)      # the bow-elevation answer
    for key in ("impact_height_in", "impact_crossrange_in"):
        assert set(printed[key]) == {"mean", "sd", "p05", "p50", "p95"}
    # the same study through the library, in inches
    launch = SpatialLaunch.aimed(300.0)
    result = Dispersion(launch, {"speed": Normal(3.0), "elevation": Normal(math.radians(0.1)),
                                 "azimuth": Normal(math.radians(0.1)), "wind_x": Normal(1.0), "wind_y": Normal(1.0)},
                        samples=300, seed=4).run()
    h_in, y_in = result.impacts["height"] * 12.0, result.impacts["crossrange"] * 12.0
    assert printed["impact_height_in"]["sd"] == pytest.approx(np.std(h_in, ddof=1), rel=1e-12)
    assert printed["impact_height_in"]["p95"] == pytest.approx(np.percentile(h_in, 95), rel=1e-12)
    assert printed["impact_crossrange_in"]["sd"] == pytest.approx(np.std(y_in, ddof=1), rel=1e-12)
    assert printed["hit_probability"] == pytest.approx(np.mean(np.hypot(h_in, y_in) <= 6.0))


def test_table_and_unreachable_target(capsys):
    assert cli.main(["dispersion", "--samples", "50", "--elevation-sd", "0"]) == 0
    out = capsys.readouterr().out
    assert "impact height [in]" in out and "hit probability" in out and "linear sd" in out
    assert cli.main(["dispersion", "--range", "400", "--samples", "50"]) == 1
    assert "no answer: cannot aim at the target" in capsys.readouterr().err


@pytest.mark.parametrize("argv", [["--samples", "0"], ["--speed-sd", "-1"], ["--seed", "x"],
                                  ["--workers", "0"], ["--workers", "2", "--scheduler", "tcp://h:1"]])
def test_bad_options_exit_2_naming_the_option(argv, capsys):
    assert cli.main(["dispersion", *argv]) == 2
    assert argv[0].lstrip("-").split("-")[0] in capsys.readouterr().err


def test_workers_without_dask_say_how_to_install_it(monkeypatch, capsys):
    real = importlib.util.find_spec
    monkeypatch.setattr(importlib.util, "find_spec",
                        lambda name, *args: None if name.split(".")[0] in ("dask", "distributed")
                        else real(name, *args))
    assert cli.main(["dispersion", "--samples", "10", "--workers", "2"]) == 2
    assert "pip install 'aerotraj[distributed]'" in capsys.readouterr().err


def test_an_out_directory_that_cannot_be_made_is_refused_before_the_work(capsys):
    assert cli.main(["dispersion", "--samples", "10", "--out", "/proc/aerotraj-nope"]) == 2
    err = capsys.readouterr()
    assert "--out '/proc/aerotraj-nope'" in err.err and err.out == ""


def test_crosswind_is_aimed_off_so_the_mean_impact_is_on_the_target(capsys):
    assert cli.main(["dispersion", "--crosswind", "8", "--samples", "300", "--seed", "2", "--json", "--quiet"]) == 0
    printed = json.loads(capsys.readouterr().out)
    assert printed["wind_ft_s"] == [0.0, 8.0, 0.0]                  # from the left: V_wy = +8 (7.3.14)
    aim = Launch3D(wind=Wind(cross=8.0)).aim(300.0)                  # the library's 3-D aim
    assert printed["azimuth_deg"] == pytest.approx(math.degrees(aim.azimuth), abs=1e-9) and aim.azimuth < 0
    assert printed["elevation_deg"] == pytest.approx(math.degrees(aim.elevation), abs=1e-9)
    # 8 ft/s from the left drifts an arrow aimed straight about 13.5 in to the right at 100 yd
    cross = printed["impact_crossrange_in"]
    assert abs(cross["mean"]) < 3 * cross["sd"] / math.sqrt(300)
