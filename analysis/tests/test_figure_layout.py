"""Figure glitches seen at 1400 px (issue 13): the NEES y label clipped, legends covering data, repeated colours in
the sigma-vs-sweep plots. The figures are drawn from synthetic layout files and inspected before they are saved."""

import matplotlib.colors
import numpy as np
import pytest

from layout_fixture import write_results
from vfe_report import figures
from vfe_report.results import load

# 2 x 6 points: against the first key there are 6 series (one per value of the second), more than the 5 pairs of
# lines matplotlib's 10-colour cycle can tell apart
SIX_SERIES = {"imu.velocity_white_sigma_mps": [0.01, 0.1],
              "imu.gyro_white_sigma_radps": [1e-4, 2e-4, 4e-4, 8e-4, 1.6e-3, 3.2e-3]}


@pytest.fixture
def kept_figures(monkeypatch):
    """The matplotlib figures the report functions draw, kept open instead of saved."""
    kept = []

    def keep(fig, out_dir, file):
        kept.append(fig)
        return file

    monkeypatch.setattr(figures, "_save", keep)
    yield kept
    for fig in kept:
        figures.plt.close(fig)


def _inside_figure(fig, artist):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = artist.get_tightbbox(renderer) if hasattr(artist, "get_tightbbox") else artist.get_window_extent(renderer)
    width, height = fig.canvas.get_width_height()
    return box.x0 >= 0 and box.y0 >= 0 and box.x1 <= width and box.y1 <= height


@pytest.mark.parametrize("n_values", [1, 4, 12, 30])
@pytest.mark.parametrize("lever_arm_sigma_scale", [1.0, 0.2])
def test_nees_y_label_is_not_clipped(tmp_path, kept_figures, n_values, lever_arm_sigma_scale):
    # scale 0.2: lever-arm sigmas reported 5x too small put the mean NEES far above its bounds, on a log axis
    # whose tick labels pushed the y label out of the figure
    spec = {"imu.velocity_white_sigma_mps": list(np.geomspace(0.01, 1.0, n_values))} if n_values > 1 else {}
    s = lever_arm_sigma_scale
    write_results(tmp_path / "r.h5", spec=spec, trials_per_point=8, reported_scale=(1, 1, 1, s, s, s))
    figures.nees(load(tmp_path / "r.h5"), tmp_path)
    (fig,) = kept_figures
    ax = fig.axes[0]
    assert _inside_figure(fig, ax.yaxis.label), "the NEES y label is clipped"
    assert _inside_figure(fig, ax), "the NEES axes (tick labels included) leave the figure"


@pytest.mark.parametrize("draw", [figures.sigma_vs_key, figures.bias_vs_key, figures.accuracy_vs_key])
def test_sweep_plots_one_colour_per_series_and_legend_off_the_data(tmp_path, kept_figures, draw):
    write_results(tmp_path / "r.h5", spec=SIX_SERIES, trials_per_point=8)
    results = load(tmp_path / "r.h5")
    draw(results, "imu.velocity_white_sigma_mps", tmp_path)
    (fig,) = kept_figures
    ax = fig.axes[1]  # pitch (roll is undetermined in the fixture)
    # the colour of every drawn series, by the series name in its legend label ("... (key=value)" or "key=value")
    colours = {}
    for line in ax.get_lines():
        label = line.get_label()
        if label.startswith("_"):
            continue
        series = label[label.find("(") + 1:-1] if "(" in label else label
        colours.setdefault(series, set()).add(matplotlib.colors.to_hex(line.get_color()))
    for container in ax.containers:  # errorbar containers carry the label
        label = container.get_label()
        if label and not label.startswith("_"):
            series = label[label.find("(") + 1:-1] if "(" in label else label
            colours.setdefault(series, set()).add(matplotlib.colors.to_hex(container.lines[0].get_color()))
    assert len(colours) == 6, colours
    assert all(len(c) == 1 for c in colours.values()), f"a series drawn in more than one colour: {colours}"
    assert len({next(iter(c)) for c in colours.values()}) == 6, f"two series share a colour: {colours}"
    # no legend inside a panel; the figure's legend overlaps no panel
    assert all(a.get_legend() is None for a in fig.axes)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    (legend,) = fig.legends
    box = legend.get_window_extent(renderer)
    for a in fig.axes:
        assert not box.overlaps(a.get_tightbbox(renderer)), "the legend covers a panel"
    assert _inside_figure(fig, legend), (box, fig.canvas.get_width_height())
