"""aerotraj.plotting: the figures of the library and the console say what they show.

Checked on the drawn matplotlib objects: labels and units, the marks of a target or a
landing point, the display unit of the height, atomic writing.
"""

import math

import numpy as np
import pytest

from aerotraj import plotting
from aerotraj.trajectory import Trajectory


@pytest.fixture
def plt():
    import matplotlib.pyplot as pyplot
    yield pyplot
    pyplot.close("all")


def parabola(apex_ft: float, range_ft: float = 300.0) -> Trajectory:
    """A flight in range with a parabolic height reaching ``apex_ft`` and constant V, θ, α."""
    x = np.linspace(0.0, range_ft, 41)
    h = 4.0 * apex_ft * x / range_ft * (1.0 - x / range_ft)
    return Trajectory("x_f", x, {"h": h, "V": np.full(41, 200.0), "theta": np.linspace(0.1, -0.1, 41),
                                 "alpha": np.zeros(41)},
                      units={"x_f": "ft", "h": "ft", "V": "ft/s", "theta": "rad", "alpha": "rad"},
                      descriptions={"h": "height", "theta": "elevation angle"})


def legend_texts(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def test_short_labels_use_the_book_symbols():
    assert plotting.short_label("theta", "deg") == "θ [deg]"
    assert plotting.short_label("de", "deg") == "δe [deg]"
    assert plotting.short_label("x_f", "yd") == "x_f [yd]"
    assert plotting.short_label("n") == "n"


def test_a_target_is_marked_as_the_target_in_inches_for_a_low_flight(plt):
    fig = plotting.flight_panels(parabola(5.0), "low", target=(300.0, 0.0))
    height = fig.axes[0]
    assert height.get_ylabel() == "h [in]"
    assert legend_texts(height) == ["target (100.0 yd, 0.0 in)"]
    x, y = height.get_lines()[-1].get_data()
    assert x[0] == pytest.approx(100.0) and y[0] == 0.0
    assert fig.axes[1].get_ylabel() == "V [ft/s]" and legend_texts(fig.axes[1]) == ["end: 200.0 ft/s"]
    assert legend_texts(fig.axes[3]) == ["end: 0.000 deg"]            # no "-0.000"


def test_a_maximum_range_flight_marks_its_landing_point_in_feet(plt):
    fig = plotting.flight_panels(parabola(233.0, 866.0), "max", landing=(866.0, 0.0))
    height = fig.axes[0]
    assert height.get_ylabel() == "h [ft]"                            # not 2800 in
    assert max(height.get_lines()[0].get_ydata()) == pytest.approx(233.0)
    assert legend_texts(height) == ["landing point (288.7 yd, 0.0 ft)"]
    assert all("target" not in text for ax in fig.axes for text in legend_texts(ax))


def test_panels_share_x_and_labels_stay_inside_the_figure(plt):
    traj = parabola(5.0)
    traj = traj.with_signals(x_long=10000.0 + 1e-3 * traj["x_f"], units={"x_long": "ft"})   # long tick labels
    fig = traj.plot(["h", "x_long", "theta"], units={"theta": "deg", "x_f": "yd"})
    axes = fig.axes
    assert axes[0].get_shared_x_axes().joined(axes[0], axes[2])
    assert [ax.get_title(loc="left") for ax in axes] == ["height", "", "elevation angle"]
    assert "10000.1" in [t.get_text() for t in axes[1].get_yticklabels()]
    fig.canvas.draw()
    box = fig.bbox
    for ax in axes:
        label = ax.yaxis.label.get_window_extent()
        assert box.x0 <= label.x0 and label.x1 <= box.x1 and box.y0 <= label.y0 and label.y1 <= box.y1
    for upper, lower in zip(axes, axes[1:]):                 # each description clear of the panel above
        title = lower._left_title.get_window_extent()
        assert title.y1 <= upper.get_window_extent().y0
    assert axes[-1].get_xlabel() == "x_f [yd]"


def test_save_figure_writes_atomically_and_closes(plt, tmp_path):
    fig = parabola(5.0).plot("h")
    path = plotting.save_figure(fig, tmp_path / "h.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert [p.name for p in tmp_path.iterdir()] == ["h.png"]            # no temporary file left
    assert not plt.fignum_exists(fig.number)
    fig = parabola(5.0).plot("h")
    with pytest.raises(OSError):
        plotting.save_figure(fig, tmp_path / "missing" / "h.png")
    assert not (tmp_path / "missing").exists()


def test_show_or_save_writes_into_a_new_directory(plt, tmp_path, capsys):
    fig = parabola(5.0).plot("h")
    path = plotting.show_or_save(fig, tmp_path / "out", "h.png")
    assert path == tmp_path / "out" / "h.png" and path.exists()
    assert f"wrote {path}" in capsys.readouterr().out


def test_constant_zero_signal_gets_a_readable_window(plt):
    traj = Trajectory("t", [0.0, 1.0, 2.0], {"q": [1e-15, -1e-15, 0.0]}, units={"t": "s", "q": "rad/s"})
    ax = traj.plot("q").axes[0]
    assert ax.get_ylim() == pytest.approx((-1.0, 1.0))
    assert math.isclose(ax.get_xlim()[1] - ax.get_xlim()[0], 2.2, rel_tol=0.05)


def test_the_trim_sweep_figure_shades_only_the_speeds_that_do_not_trim():
    """Navion 50 to 300 ft/s at sea level: the speeds that trimmed (the trim results, not the
    figure) lie outside every shaded band, and the band below V_ref is labelled the minimum
    trim speed, the one above the maximum."""
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    from aerotraj.aero.aircraft_data import load_aircraft
    from aerotraj.models import aircraft_model
    from aerotraj.plotting import trim_sweep_figure
    from aerotraj.trim import Level, trim_sweep

    model = aircraft_model("navion")
    sweep = trim_sweep(model, [Level(V, 0.0) for V in np.linspace(50.0, 300.0, 11)])
    trimmed = [pt.condition.V for pt in sweep if pt.success]
    assert trimmed and len(trimmed) < len(sweep)
    fig = trim_sweep_figure(sweep, load_aircraft("navion"), model)
    try:
        bands = [p for p in fig.axes[0].patches if isinstance(p, Rectangle)]
        spans = [(p.get_x(), p.get_x() + p.get_width()) for p in bands]
        assert len(spans) == 2
        for lo, hi in spans:
            assert not any(lo < V < hi for V in trimmed), (lo, hi, trimmed)
        texts = [t.get_text() for t in fig.axes[1].texts]
        V_ref = load_aircraft("navion").V
        lows = [lo for lo, hi in spans if hi < V_ref]
        highs = [hi for lo, hi in spans if lo > V_ref]
        assert len(lows) == 1 and len(highs) == 1
        assert sum("minimum trim speed" in t for t in texts) == 1
        assert sum("maximum trim speed" in t for t in texts) == 1
    finally:
        plt.close(fig)
