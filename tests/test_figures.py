"""One home for figures: aerotraj.plotting alone imports matplotlib, returns figures, and draws them right.

Each figure's content is checked against the data it shows, through matplotlib's own
transforms rather than pixels: which way the right of a shot lies in a top view, the
order of the marks on a sight tape, that every panel of a planar dispersion holds
something, that a title fits its figure, that every phase of a multi-phase solution
shows its thrust.
"""

import math
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from aerotraj import plotting
from aerotraj.dispersion.statistics import ellipse
from aerotraj.trajectory import Trajectory
from aerotraj.units import convert

PACKAGE = Path(__file__).resolve().parents[1] / "aerotraj"


@pytest.fixture
def plt():
    import matplotlib.pyplot as pyplot
    yield pyplot
    pyplot.close("all")


def test_only_the_plotting_package_mentions_matplotlib():
    """``grep -rl matplotlib aerotraj`` lists only aerotraj/plotting/."""
    found = sorted(str(p.relative_to(PACKAGE.parent)) for p in PACKAGE.rglob("*.py")
                   if "matplotlib" in p.read_text(encoding="utf-8"))
    assert found and all(name.startswith("aerotraj/plotting/") for name in found), found


def test_the_domain_packages_import_without_matplotlib():
    code = ("import sys\n"
            "import aerotraj, aerotraj.envelope, aerotraj.dispersion, aerotraj.launch, aerotraj.trajectory\n"
            "import aerotraj.plotting\n"
            "print('matplotlib' in sys.modules)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_the_plotting_package_reads_no_trajectory_privates():
    for path in (PACKAGE / "plotting").glob("*.py"):
        text = path.read_text(encoding="utf-8")
        assert "traj._" not in text and "._data" not in text, path.name


def test_trajectory_plot_is_plot_signals(plt):
    traj = Trajectory("t", np.linspace(0, 1, 5), {"x": np.arange(5.0)}, units={"t": "s", "x": "ft"})
    fig = traj.plot("x", units={"x": "in"})
    assert isinstance(fig, plt.Figure)
    np.testing.assert_allclose(fig.axes[0].get_lines()[0].get_ydata(), 12.0 * np.arange(5.0))
    assert traj.values("x", "in")[-1] == pytest.approx(48.0)
    with pytest.raises(KeyError, match="signals: no signal 'y'"):
        plotting.plot_signals(traj, "y")


# --------------------------------------------------------------------------- the 3-D launch
def crosswind_track():
    """A flight drifting to the right (y_f > 0) in a wind toward +y, aimed slightly left."""
    x = np.linspace(0.0, 180.0, 61)
    return {"x_f": x, "y_f": 0.5 * (x / 180.0) ** 2, "h": 3.0 * x / 180.0 * (1 - x / 180.0)}


def test_the_top_view_is_seen_from_above_the_right_of_the_shot_downward(plt):
    track = crosswind_track()
    fig = plotting.views_figure(track, "drift", elevation=0.05, azimuth=-0.001, target=(180.0, 0.5, 0.0),
                                wind=(0.0, 10.0, 0.0))
    top = fig.axes[0]
    flight = top.get_lines()[0]
    np.testing.assert_allclose(flight.get_ydata(), convert(track["y_f"], "ft", "in"))   # plotted as y_f, right +
    # seen from above with downrange to the right, a point to the right of the shot lies below the axis
    (_, y_origin), (_, y_right) = top.transData.transform([(30.0, 0.0), (30.0, 5.0)])
    assert y_right < y_origin
    arrow = next(child for child in top.get_children() if type(child).__name__ == "Annotation")
    assert arrow.xy[1] < arrow.xyann[1]                   # the wind toward +y (the right) points down too


def test_the_side_view_shows_height_upward(plt):
    fig = plotting.views_figure(crosswind_track(), "drift", elevation=0.05, azimuth=0.0, target=(180.0, 0.0, 0.0),
                                wind=(0.0, 0.0, 0.0))
    side = fig.axes[1]
    (_, y0), (_, y1) = side.transData.transform([(30.0, 0.0), (30.0, 5.0)])
    assert y1 > y0


def tape_records(distances=(10, 20, 30, 40)):
    """Marks whose elevation grows with distance, as a real arrow's do."""
    rows = [{"distance_yd": d, "elevation_deg": 0.065 * d + 0.0002 * d * d, "azimuth_deg": -0.001 * d}
            for d in distances]
    for a, b in zip(rows, rows[1:]):
        a["gap_deg"] = b["elevation_deg"] - a["elevation_deg"]
    rows[-1]["gap_deg"] = None
    return rows


def test_the_sight_tape_reads_as_a_bow_sight_near_marks_on_top(plt):
    fig = plotting.sight_tape_figure(tape_records(), "tape")
    tape = fig.axes[0]
    labels = [t for t in tape.texts if t.get_text().endswith(" yd")]
    heights = {t.get_text(): tape.transData.transform(t.get_position())[1] for t in labels}
    top_down = sorted(heights, key=heights.get, reverse=True)
    assert top_down == ["10 yd", "20 yd", "30 yd", "40 yd"]
    marks = sorted(line.get_ydata()[0] for line in tape.get_lines())
    assert marks == pytest.approx(sorted(r["elevation_deg"] for r in tape_records()))


# --------------------------------------------------------------------------- dispersion
def dispersion_result(crossrange_sd: float, samples: int = 400):
    rng = np.random.default_rng(3)
    impacts = {"height": rng.normal(0.1, 0.8, samples), "crossrange": rng.normal(0.0, crossrange_sd, samples)}
    data = np.vstack([impacts["crossrange"], impacts["height"]])
    centre = data.mean(axis=1)

    def result_ellipse(probability=0.95):
        return {**ellipse(np.cov(data), probability), "center": tuple(centre)}

    return SimpleNamespace(impacts=impacts, ellipse=result_ellipse, launch=SimpleNamespace(height=0.0, range=300.0))


def fan(three_d: bool):
    x = np.linspace(0.0, 300.0, 31)
    flights = []
    for k in range(3):
        signals = {"h": 4.0 * (9 + k) * x / 300.0 * (1 - x / 300.0)}
        if three_d:
            signals["y_f"] = 0.01 * k * x / 300.0
        flights.append(Trajectory("x_f", x, signals, units={name: "ft" for name in ("x_f", *signals)}))
    return flights


def drawn_extent(ax):
    """Width and height of the data ax's artists cover (lines, collections, patches)."""
    ax.figure.canvas.draw()
    boxes = [a.get_window_extent() for a in (*ax.lines, *ax.collections, *ax.patches)]
    boxes = [b for b in boxes if np.all(np.isfinite(b.get_points()))]
    if not boxes:
        return 0.0, 0.0
    x0 = min(b.x0 for b in boxes); x1 = max(b.x1 for b in boxes)       # noqa: E702
    y0 = min(b.y0 for b in boxes); y1 = max(b.y1 for b in boxes)       # noqa: E702
    return x1 - x0, y1 - y0


def test_a_planar_dispersion_has_no_empty_panel(plt):
    fig = plotting.dispersion_figure(dispersion_result(0.0), trajectories=fan(False), target_radius=0.2)
    assert len(fig.axes) == 2                       # the heights and the side view; no crossrange line
    for ax in fig.axes:
        width, height = drawn_extent(ax)
        assert width > 0.3 * ax.bbox.width and height > 0.3 * ax.bbox.height, ax.get_xlabel()
    legend = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "central 95%" in legend and "target (± 2.4 in)" in legend


def test_the_planar_heights_interval_holds_the_probability(plt):
    result = dispersion_result(0.0)
    fig = plotting.dispersion_figure(result, probability=0.9)
    lines = [line for line in fig.axes[0].get_lines() if line.get_linestyle() == "--"]
    low, high = sorted(line.get_xdata()[0] for line in lines)
    heights = result.impacts["height"] * 12.0
    assert np.mean((heights >= low) & (heights <= high)) == pytest.approx(0.9, abs=0.01)


def test_a_3d_dispersion_is_two_panels_a_row_with_its_top_view_from_above(plt):
    result = dispersion_result(0.3)
    fig = plotting.dispersion_figure(result, trajectories=fan(True), title="3-D")
    assert len(fig.axes) == 4 and fig.get_figwidth() <= 11.0
    columns = {round(ax.get_position().x0, 2) for ax in fig.axes}
    assert len(columns) == 2
    top = fig.axes[3]
    (_, y0), (_, y1) = top.transData.transform([(50.0, 0.0), (50.0, 1.0)])
    assert y1 < y0                                                # the right of the shot downward
    scatter = fig.axes[0].collections[0].get_offsets()
    np.testing.assert_allclose(scatter[:, 0], result.impacts["crossrange"] * 12.0)


# --------------------------------------------------------------------------- titles and phases
def test_a_long_title_is_wrapped_to_fit_its_figure(plt):
    fig = plt.figure(figsize=(6.4, 3.0), layout="constrained")
    fig.add_subplot().plot([0, 1])
    text = "Navion at 176 ft/s, θ0 = 4.0719°, ψ0 = -0.1571°, crosswind 10 ft/s from the left, low arc, CVODES BDF"
    plotting.figure_title(fig, text)
    fig.canvas.draw()
    box = fig._suptitle.get_window_extent()
    assert 0.0 <= box.x0 and box.x1 <= fig.bbox.width
    assert fig._suptitle.get_text().replace("\n", " ") == text


def phase(t0, t1, thrust=None):
    """A phase on [t0, t1] with its height and, unless ``thrust`` is None, a constant thrust signal."""
    t = np.linspace(t0, t1, 11)
    signals = {"h": 1.0 + t, **({} if thrust is None else {"T": np.full(t.size, thrust)})}
    return Trajectory("t", t, signals)


def test_the_phases_figure_shows_each_phase_and_names_a_phase_without_the_signal(plt):
    phases = {"burn": phase(0.0, 1.0, 3.5), "arc": phase(1.0, 2.0, 1.0), "coast": phase(2.0, 3.0, 0.0)}
    fig = plotting.phases_figure(phases, ["T", "h"], "three phases")
    thrust_lines = [line for line in fig.axes[0].get_lines() if line.get_label() in phases]
    assert [line.get_label() for line in thrust_lines] == ["burn", "arc", "coast"]
    assert [line.get_ydata()[0] for line in thrust_lines] == [3.5, 1.0, 0.0]
    low, high = fig.axes[0].get_ylim()
    assert low <= 0.0 and high >= 3.5                 # the limits hold every phase, not the first drawn
    joins = sorted({line.get_xdata()[0] for line in fig.axes[0].get_lines() if line.get_linestyle() == ":"})
    assert joins == [1.0, 2.0]
    with pytest.raises(KeyError, match="phase 'coast'"):
        plotting.phases_figure({**phases, "coast": phase(2.0, 3.0)}, ["T"], "no thrust in the coast")


def figure_calls():
    """A call of every figure function that needs no solved model: name -> thunk."""
    traj = fan(True)[0]
    flight = Trajectory("x_f", traj.grid, {"h": traj["h"], "V": traj["h"] + 200, "theta": traj["h"] * 0,
                                           "alpha": traj["h"] * 0},
                        units={"x_f": "ft", "h": "ft", "V": "ft/s", "theta": "rad", "alpha": "rad"})
    return {
        "plot_signals": lambda: plotting.plot_signals(traj, "h"),
        "phases_figure": lambda: plotting.phases_figure({"a": traj}, ["h"], "t"),
        "flight_panels": lambda: plotting.flight_panels(flight, "f"),
        "views_figure": lambda: plotting.views_figure(crosswind_track(), "v", elevation=0.05, azimuth=0.0,
                                                      target=(180, 0, 0), wind=(0, 1, 0)),
        "sight_tape_figure": lambda: plotting.sight_tape_figure(tape_records(), "s"),
        "dispersion_figure": lambda: plotting.dispersion_figure(dispersion_result(0.1)),
    }


#: Figures of a solved model, each returned and saved by its console test (test_app_trim,
#: test_app_linearize, test_envelope_console) and its worked example (test_problems).
OF_A_SOLVED_MODEL = {"trim_sweep_figure", "modes_figure", "climb_figure", "envelope_figure",
                     "envelope_modes_figure"}
NOT_FIGURES = {"SYMBOLS", "FLIGHT_PANELS", "short_label", "plain_ticks", "figure_title", "save_figure",
               "show_or_save"}


def test_every_figure_function_is_checked_here_or_by_its_console_test():
    assert set(plotting.__all__) == set(figure_calls()) | OF_A_SOLVED_MODEL | NOT_FIGURES


@pytest.mark.parametrize("name", sorted(figure_calls()))
def test_every_figure_function_returns_a_figure_and_writes_nothing(plt, name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert isinstance(figure_calls()[name](), plt.Figure)
    assert list(tmp_path.iterdir()) == []


def test_figure_titles_wrap_by_the_figure_width(plt):
    narrow, wide = plt.figure(figsize=(4.0, 3.0)), plt.figure(figsize=(12.0, 3.0))
    text = " ".join(["word"] * 40)
    plotting.figure_title(narrow, text)
    plotting.figure_title(wide, text)
    assert narrow._suptitle.get_text().count("\n") > wide._suptitle.get_text().count("\n") >= 1
    assert math.isclose(narrow._suptitle.get_fontsize(), 11.0)
