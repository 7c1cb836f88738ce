"""twotail.plot: each picture draws its result's own numbers (checked on
the drawn artists' data), matplotlib stays an optional extra, and nothing
is shown or saved."""

import math
import subprocess
import sys

import numpy as np
import pytest

matplotlib = pytest.importorskip("matplotlib")
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import twotail  # noqa: E402
from twotail import plot  # noqa: E402

RATIOS = "1:2:11"
FREQS = "1:20:20"


@pytest.fixture(autouse=True)
def close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def swept():
    return twotail.sweep(RATIOS, FREQS, progress=False)


@pytest.fixture(scope="module")
def reversals():
    return twotail.reversal(RATIOS, FREQS, progress=False)


@pytest.fixture(scope="module")
def compared():
    return twotail.compare(models="steady", geometry=["fixed-short", "fixed-long"])


@pytest.fixture(scope="module")
def fitted():
    return twotail.fit()


@pytest.fixture(scope="module")
def mc():
    return twotail.uncertainty(samples=100, progress=False)


def span_x(patch):
    """The x extent (data) of a patch drawn by axvspan, whichever class
    this matplotlib uses for it."""
    xy = patch.get_patch_transform().transform(patch.get_path().vertices)
    return xy[:, 0].min(), xy[:, 0].max()


def labelled(ax, start):
    """The artists of ``ax`` whose label starts with ``start``."""
    found = [a for a in ax.get_children() if str(a.get_label()).startswith(start)]
    assert found, f"nothing labelled {start!r} in {[a.get_label() for a in ax.get_children()]}"
    return found


def error_segments(container):
    """The (vertical, horizontal) error bar segments of an errorbar."""
    _, _, bars = container.lines
    segments = [np.asarray(b.get_segments()) for b in bars]
    vertical = [s for s in segments if np.allclose(s[:, 0, 0], s[:, 1, 0])]
    horizontal = [s for s in segments if not np.allclose(s[:, 0, 0], s[:, 1, 0])]
    return vertical, horizontal


def legend_texts(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


# matplotlib is optional ------------------------------------------------------------


def test_import_twotail_does_not_import_matplotlib(tmp_path):
    code = "import twotail, sys; assert 'matplotlib' not in sys.modules, 'matplotlib imported'"
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_plot_without_matplotlib_says_how_to_install(tmp_path):
    code = (
        "import sys; sys.modules['matplotlib'] = None\n"
        "try:\n    import twotail.plot\nexcept ImportError as e:\n    print(e)\n"
        "else:\n    raise SystemExit('imported')\n"
    )
    done = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert "twotail.plot needs matplotlib: pip install 'twotail[plot]'" in done.stdout


# The velocity map --------------------------------------------------------------------


def test_sweep_map_is_the_velocity_grid(swept):
    ax = plot.sweep(swept)
    mesh = ax.collections[0]
    velocity = swept.grid("velocity_um_s")
    np.testing.assert_array_equal(np.asarray(mesh.get_array()).reshape(velocity.T.shape), velocity.T)
    limit = np.abs(velocity).max()
    assert (mesh.norm.vmin, mesh.norm.vmax) == (-limit, limit)
    assert mesh.norm(0.0) == pytest.approx(0.5)  # white at zero
    assert ax.get_yscale() == "log"
    bar = mesh.colorbar
    assert bar.ax.get_ylabel() == "velocity (µm/s)"
    ticks = [t.get_text() for t in bar.ax.get_yticklabels()]
    assert ticks[0] == f"{-limit:.3g}" and ticks[-1] == f"{limit:.3g}"


def test_sweep_curve_is_the_given_reversal_table(swept, reversals):
    ax = plot.sweep(swept, reversals=reversals)
    (points,) = labelled(ax, "reversal frequency")
    ok = np.isfinite(reversals["reversal_hz"])
    np.testing.assert_array_equal(points.get_xdata(), reversals["ratio"][ok])
    np.testing.assert_array_equal(points.get_ydata(), reversals["reversal_hz"][ok])


def test_sweep_curve_without_a_table_is_the_grids_sign_changes(swept, reversals):
    (points,) = labelled(plot.sweep(swept), "reversal frequency")
    x, y = np.asarray(points.get_xdata()), np.asarray(points.get_ydata())
    # Identical tails (ratio 1) balance: no reversal from round-off signs.
    assert 1.0 not in x
    ok = np.isfinite(reversals["reversal_hz"])
    np.testing.assert_array_equal(x, reversals["ratio"][ok])
    # Interpolated on the 1 Hz grid: within a grid step of the refined roots.
    assert np.all(np.abs(y - reversals["reversal_hz"][ok]) < 1.0)
    velocity = swept.grid("velocity_um_s")
    for r, f in zip(x, y):
        i, j = np.flatnonzero(swept.ratio == r)[0], np.searchsorted(swept.freq, f)
        assert np.sign(velocity[i, j - 1]) != np.sign(velocity[i, j])


def test_sweep_paper_dots_are_figure_2a(swept):
    (dots,) = labelled(plot.sweep(swept, paper=True), "paper's model")
    np.testing.assert_array_equal(dots.get_xdata(), [1.25, 1.5, 1.75])
    np.testing.assert_array_equal(dots.get_ydata(), [3.2, 4.2, 6.4])


def test_a_given_axes_is_drawn_on_and_returned(swept, reversals):
    fig, ax = plt.subplots()
    assert plot.sweep(swept, ax=ax) is ax
    assert plot.reversal(reversals, ax=ax) is ax
    assert plt.get_fignums() == [fig.number]


def test_reversal_line_is_the_tables_columns(reversals):
    ax = plot.reversal(reversals)
    joined, points = ax.lines
    ok = np.isfinite(reversals["reversal_hz"])
    np.testing.assert_array_equal(points.get_xdata(), reversals["ratio"][ok])
    np.testing.assert_array_equal(points.get_ydata(), reversals["reversal_hz"][ok])
    # One reversal per ratio here, so the line joins every point.
    np.testing.assert_array_equal(joined.get_ydata(), reversals["reversal_hz"][ok])
    none = int((~ok).sum())
    assert none == 1 and f"{none} of {len(ok)} ratios" in ax.get_title()
    assert ax.get_ylabel() == "reversal frequency (Hz)"


def test_reversal_line_breaks_at_a_ratio_with_two():
    table = {"ratio": np.array([1.1, 1.2, 1.2, 1.3]), "reversal_hz": np.array([5.0, 2.0, 9.0, 4.0])}
    joined, points = plot.reversal(table).lines
    np.testing.assert_array_equal(points.get_ydata(), [5.0, 2.0, 9.0, 4.0])
    np.testing.assert_array_equal(joined.get_ydata(), [5.0, np.nan, np.nan, 4.0])


# Measurements and models ----------------------------------------------------------------


def test_compare_draws_the_measurements_error_bars_and_each_model(compared):
    fig = plot.compare(compared)
    left, right = fig.axes
    table = compared["compare_reversals"]
    ok = np.isfinite(table["measured_reversal_hz"])
    (container,) = left.containers
    (vertical,), _ = error_segments(container)
    np.testing.assert_allclose(vertical[:, 0, 0], table["ratio"][ok])
    np.testing.assert_allclose(vertical[:, 0, 1], (table["measured_reversal_hz"] - table["measured_sd_hz"])[ok])
    np.testing.assert_allclose(vertical[:, 1, 1], (table["measured_reversal_hz"] + table["measured_sd_hz"])[ok])
    for name in ("steady fixed short", "steady fixed long"):
        (line,) = labelled(left, name)
        np.testing.assert_array_equal(line.get_ydata(), table[name.replace(" ", "_") + "_reversal_hz"])
    (paper,) = labelled(left, "paper's model")
    np.testing.assert_array_equal(paper.get_ydata(), [3.2, 4.2, 6.4])

    speeds = compared["compare_speeds"]
    (container,) = right.containers
    (vertical,), _ = error_segments(container)
    np.testing.assert_allclose(vertical[:, 0, 0], speeds["frequency_hz"])
    np.testing.assert_allclose(vertical[:, 0, 1], speeds["measured_velocity_um_s"] - speeds["measured_sd_um_s"])
    np.testing.assert_allclose(vertical[:, 1, 1], speeds["measured_velocity_um_s"] + speeds["measured_sd_um_s"])
    (model,) = labelled(right, "steady")
    np.testing.assert_array_equal(model.get_ydata(), speeds["steady_velocity_um_s"])
    assert right.get_ylabel() == "mean velocity (µm/s)" and left.get_ylabel() == "reversal frequency (Hz)"


def expected_estimate(fitted):
    e = fitted["fitted"]["radius_um"]
    places = 1 - math.floor(math.log10(e["stderr_headline"]))
    return f"radius {e['value']:.{places}f} ± {e['stderr_headline']:.{places}f} µm"


def test_fit_legend_states_the_fitted_value_with_its_unit(fitted):
    ax = plot.fit(fitted)
    texts = legend_texts(ax)
    estimate = expected_estimate(fitted)
    assert f"steady fit, fixed-short: {estimate}" in texts
    assert "measured" in texts and "measured: no reversal in the band" in texts


def test_fit_draws_the_measured_reversals_and_the_predictions(fitted):
    ax = plot.fit(fitted)
    rows = [r for r in fitted["residuals"] if r["kind"] == "reversal"]
    (container,) = ax.containers
    (vertical,), (horizontal,) = error_segments(container)
    np.testing.assert_allclose(vertical[:, 0, 1], [r["observed"] - r["sd"] for r in rows])
    np.testing.assert_allclose(vertical[:, 1, 1], [r["observed"] + r["sd"] for r in rows])
    np.testing.assert_allclose(horizontal[:, 0, 0], [r["ratio"] - r["ratio_sd"] for r in rows])
    np.testing.assert_allclose(horizontal[:, 1, 0], [r["ratio"] + r["ratio_sd"] for r in rows])
    (line,) = labelled(ax, "steady fit")
    absent = fitted["no_reversal"][0]
    np.testing.assert_allclose(line.get_xdata(), [r["ratio"] for r in rows] + [absent["ratio"]])
    np.testing.assert_allclose(line.get_ydata(), [r["predicted"] for r in rows] + absent["predicted_hz"])
    (grey,) = labelled(ax, "measured: no reversal")
    np.testing.assert_array_equal(grey.get_ydata(), [fitted["robot"]["drive"]["band_hz"][1]])


def test_plus_minus_reads_as_the_command_line_prints():
    assert plot._plus_minus(2.5895815931727024, 0.2517091940811676) == "2.59 ± 0.25"
    assert plot._plus_minus(2.4443, 0.0978) == "2.444 ± 0.098"
    assert plot._plus_minus(5.8e8, 5.4e7) == "(5.80 ± 0.54)e8"
    assert plot._name_and_unit("youngs_modulus_pa") == ("youngs modulus", "Pa")


# Monte Carlo ---------------------------------------------------------------------------


def test_uncertainty_histograms_count_the_in_band_samples(mc):
    fig = plot.uncertainty(mc, bins=20)
    runs = mc["runs"]
    assert len(fig.axes) == len(runs)
    for ax, run in zip(fig.axes, runs):
        (bars,) = ax.containers
        assert len(bars) == 20
        assert sum(p.get_height() for p in bars) == run["in_band"]
        (mean,) = labelled(ax, "model mean")
        assert mean.get_xdata()[0] == run["reversal_in_band_hz"]["mean"]


def test_uncertainty_leaves_out_the_samples_outside_the_band():
    result = twotail.uncertainty(vary=["radius_um=2.2:0.5"], samples=200, progress=False)
    (run,) = result["runs"]
    assert 0 < run["in_band"] < 200  # some reverse outside the band
    (ax,) = plot.uncertainty(result).axes
    (bars,) = ax.containers
    assert sum(p.get_height() for p in bars) == run["in_band"]
    low, high = run["band_hz"]
    assert bars[0].get_x() >= low and bars[-1].get_x() + bars[-1].get_width() <= high
    assert f"{run['in_band']} of 200 reverse in the 1-20 Hz band" in " ".join(legend_texts(ax))
    assert "no measured reversal frequency" in legend_texts(ax)


def test_uncertainty_shades_the_measured_sd_and_puts_units_on_numbers(mc):
    fig = plot.uncertainty(mc)
    fig.canvas.draw()
    for ax, run in zip(fig.axes, mc["runs"]):
        texts = legend_texts(ax)
        measured, sd = run["measured_reversal_hz"], run["measured_sd_hz"]
        if measured is None:
            assert "no measured reversal frequency" in texts
        else:
            (band,) = labelled(ax, "measured")
            assert span_x(band) == pytest.approx((measured - sd, measured + sd))
        for text in texts:
            # Every number is a frequency but the histogram's counts.
            if any(c.isdigit() for c in text) and not text.endswith("bins"):
                assert "Hz" in text, text
        # The legend is outside the data, to the right of the axes.
        assert ax.get_legend().get_window_extent().x0 >= ax.get_window_extent().x1


# The coils' field ---------------------------------------------------------------------


def test_field_map_is_the_field_magnitude_with_windings_blank():
    m = twotail.field_map(resolution=21)
    ax = plot.field_map(m)
    mesh = ax.collections[0]
    magnitude = np.linalg.norm(m["b_mt"], axis=-1)
    drawn = mesh.get_array().reshape(magnitude.shape)
    inside = np.isnan(magnitude)
    assert inside.any()
    np.testing.assert_array_equal(np.ma.getmaskarray(drawn), inside)
    np.testing.assert_array_equal(drawn[~inside], magnitude[~inside])
    high = np.nanmax(magnitude)
    low = max(np.nanmin(magnitude), high / 1000)
    assert isinstance(mesh.norm, matplotlib.colors.LogNorm)
    assert (mesh.norm.vmin, mesh.norm.vmax) == (low, high)
    ticks = [t.get_text() for t in mesh.colorbar.ax.get_yticklabels()]
    assert ticks[0] == f"{low:.3g}" and ticks[-1] == f"{high:.3g}"
    assert mesh.colorbar.ax.get_ylabel() == "|B| (mT), log scale"
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("x (mm)", "y (mm)")
    for arrows in ax.collections[1:]:
        np.testing.assert_allclose(np.hypot(arrows.U, arrows.V), 1.0)
    assert len(plot.field_map(m, arrows=False).collections) == 1


def test_field_map_axes_follow_the_plane():
    ax = plot.field_map(twotail.field_map(plane="xz", resolution=5), arrows=False)
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("x (mm)", "z (mm)")


# One robot in the time domain -------------------------------------------------------------


def test_strobe_draws_the_head_path_and_angle():
    run = twotail.simulate(freq=2.0)
    fig = plot.strobe(run)
    path, angle = fig.axes
    (line,) = labelled(path, "head centre")
    np.testing.assert_array_equal(line.get_xdata(), run["x_um"])
    np.testing.assert_array_equal(line.get_ydata(), run["y_um"])
    np.testing.assert_array_equal(angle.lines[0].get_xdata(), run["time_s"])
    np.testing.assert_array_equal(angle.lines[0].get_ydata(), run["head_angle_rad"])
    (period,) = labelled(angle, "last period")
    end = run["time_s"][-1]
    assert span_x(period) == pytest.approx((end - 0.5, end))
    assert f"{run['mean_velocity_um_s']:.3f} µm/s" in fig._suptitle.get_text()


# Designs -------------------------------------------------------------------------------------


def test_design_steer_draws_the_windows_and_their_speeds():
    result = twotail.design_steer(ratio="1.1:3:5", short_um="100:400:4", progress=False)
    ax = plot.design_steer(result)
    pair = result["pairs"][0]
    windows = [pair["window_a"], pair["window_b"]]
    centres = [0.5 * (w["low_hz"] + w["high_hz"]) for w in windows]
    for k, line in zip((1, 2), ax.lines[:2]):
        np.testing.assert_allclose(line.get_xdata(), centres)
        np.testing.assert_allclose(line.get_ydata(), [w[f"velocity_{k}_um_s"] for w in windows])
        (cross,) = [c for c in ax.lines[2:4] if c.get_color() == line.get_color()]
        np.testing.assert_allclose(cross.get_xdata(), pair[f"robot_{k}"]["reversals_hz"])
    for name, w in zip("AB", windows):
        (span,) = labelled(ax, f"window {name}")
        assert span_x(span) == pytest.approx((w["low_hz"], w["high_hz"]))
    assert labelled(ax, "robot 1: ratio 1.100, tails 200/220 µm")
