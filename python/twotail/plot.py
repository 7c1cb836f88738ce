"""Pictures of twotail's results with matplotlib (an optional extra:
``pip install 'twotail[plot]'``).

One function per picture of the command line, each taking what the
matching ``twotail`` function returns and drawing only what that result
holds:

sweep
    the velocity map over ratio x frequency, with the reversal curve
reversal
    the reversal frequency against the ratio
compare
    measured reversals and speeds against each model's (two panels)
fit
    measured reversals against each fitted hypothesis, with the values
uncertainty
    the Monte Carlo reversal frequencies of each group (one panel each)
field_map
    |B| of the four coils over a plane, on a log colour scale
strobe
    the head's path and angle from a time-domain run (two panels)
design_steer
    the frequency windows of a steering pair and its speeds in them

A function given ``ax=`` (a matplotlib Axes) draws there; without one it
makes a new figure. Each returns its Axes, or its Figure for several
panels, and never shows or saves anything. Units are those of the results:
Hz, µm/s, mT, mm.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, List, Mapping, Optional, Sequence, Tuple

import numpy as np

try:
    import matplotlib.colors as _colors
    import matplotlib.ticker as _ticker
    import matplotlib.pyplot as _plt
except ImportError as _error:  # pragma: no cover - depends on the environment
    raise ImportError("twotail.plot needs matplotlib: pip install 'twotail[plot]'") from _error

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from ._results import SweepResult

__all__ = ["compare", "design_steer", "field_map", "fit", "reversal", "strobe", "sweep", "uncertainty"]

#: Fixed colours, in the order series take them (red, blue, green, ...).
COLOURS = ["#b2182b", "#2166ac", "#1b7837", "#762a83", "#e08214", "#01665e"]
#: The colour of measurements.
MEASURED = "black"
#: The colour of what is measured not to happen (no reversal in the band).
ABSENT = "0.55"


def _axes(ax: Optional[Axes], size: Tuple[float, float] = (7.0, 4.8)) -> Axes:
    """``ax``, or the Axes of a new figure of ``size`` (inches)."""
    if ax is not None:
        return ax
    _, new = _plt.subplots(figsize=size, constrained_layout=True)
    return new


def _finite(*columns: Any) -> np.ndarray:
    """The rows where every one of ``columns`` is finite (a boolean mask)."""
    ok = np.ones(len(columns[0]), dtype=bool)
    for c in columns:
        ok &= np.isfinite(np.asarray(c, dtype=np.float64))
    return ok


def _reversal_points(ax: Axes, ratio: np.ndarray, freq_hz: np.ndarray, colour: str = "black") -> None:
    """Draws reversal frequencies (Hz) against ratio as points, joined by a
    line through the ratios that have exactly one (as the command line's
    pictures do); NaN rows are left out."""
    ok = _finite(ratio, freq_hz)
    ratio, freq_hz = np.asarray(ratio)[ok], np.asarray(freq_hz)[ok]
    values, counts = np.unique(ratio, return_counts=True)
    single = np.isin(ratio, values[counts == 1])
    joined = np.where(single, freq_hz, np.nan)
    ax.plot(ratio, joined, "-", color=colour, linewidth=1.5)
    ax.plot(ratio, freq_hz, "o", color=colour, markersize=3, label="reversal frequency")


# The velocity map -------------------------------------------------------------


def _grid_sign_changes(result: SweepResult) -> Tuple[np.ndarray, np.ndarray]:
    """The sign changes of the velocity along frequency on the sweep's
    grid, linearly interpolated: ``(ratio, frequency in Hz)``, one entry
    per change. Samples with ``|U|`` at most the model's zero tolerance
    times the velocity scale are skipped, as the library's reversal scan
    skips them (a robot with identical tails has no direction)."""
    velocity = result.grid("velocity_um_s")
    tolerance = result.manifest["job"]["model"].get("zero_tolerance", 1e-9) if result.manifest else 1e-9
    scale = result.grid("velocity_scale_um_s") if "velocity_scale_um_s" in result else np.zeros_like(velocity)
    ratios: List[float] = []
    freqs: List[float] = []
    for i, r in enumerate(result.ratio):
        keep = np.abs(velocity[i]) > tolerance * scale[i]
        f, u = result.freq[keep], velocity[i][keep]
        for j in np.flatnonzero(np.sign(u[:-1]) != np.sign(u[1:])):
            ratios.append(float(r))
            freqs.append(float(f[j] - u[j] * (f[j + 1] - f[j]) / (u[j + 1] - u[j])))
    return np.array(ratios), np.array(freqs)


def _velocity_norm(limit: float) -> Any:
    """The colour scale of the velocity map: symmetric ``+-limit`` (µm/s),
    white at zero, colours following ``sign(U) sqrt(|U| / limit)`` (the
    command line's compression, since ``|U|`` spans orders of magnitude)."""

    def forward(u: np.ndarray) -> Any:
        return np.sign(u) * np.sqrt(np.abs(u))

    def inverse(c: np.ndarray) -> Any:
        return np.sign(c) * c * c

    return _colors.FuncNorm((forward, inverse), vmin=-limit, vmax=limit)


def _velocity_ticks(limit: float) -> List[float]:
    """Colour bar ticks (µm/s): zero, the ends ``+-limit`` and the round
    values 1, 2, 5 x 10^k below 0.8 limit, downwards while they stay an
    eighth of the bar's half apart (in the compressed colour coordinate)."""
    top = math.floor(math.log10(limit))
    candidates = [c * 10.0**k for k in range(top, top - 4, -1) for c in (5, 2, 1)]
    inner: List[float] = []
    last = 1.0
    for v in candidates:
        c = math.sqrt(v / limit)
        if v <= 0.8 * limit and last - c >= 0.125 and c >= 0.125:
            inner.insert(0, v)
            last = c
    return [-limit] + [-v for v in reversed(inner)] + [0.0] + inner + [limit]


def sweep(
    result: SweepResult,
    reversals: Optional[Mapping[str, np.ndarray]] = None,
    paper: bool = False,
    ax: Optional[Axes] = None,
) -> Axes:
    """The velocity map of a sweep: the mean velocity (µm/s) over length
    ratio (x) and drive frequency (Hz, y, log scale), with the reversal
    curve on top.

    Parameters
    ----------
    result : SweepResult
        What :func:`twotail.sweep` returns.
    reversals : Table, optional
        What :func:`twotail.reversal` returns over the same robot (the
        refined roots, drawn as the curve). Without it the curve is the
        grid's own sign changes along frequency, linearly interpolated
        between neighbouring frequencies.
    paper : bool, optional
        Also draw the paper's own model predictions of Figure 2a
        (reversal at 3.2, 4.2 and 6.4 Hz for ratios 1.25, 1.5, 1.75) as
        open diamonds; they are those of ``twotail.compare``'s
        ``paper_model_reversal_hz`` column (a steady compare is run to
        read them, about 10 ms). They belong to the Figure 2a robot.
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The map is ``ax.collections[0]`` (a QuadMesh of
        ``result.grid("velocity_um_s").T``). Colours are diverging and
        symmetric about zero (``+-max|U|``, red for positive ``U``, the
        long tail pushing, blue for negative), compressed as
        ``sign(U) sqrt(|U| / max|U|)``; the colour bar is labelled in µm/s.
    """
    ax = _axes(ax, (7.0, 5.0))
    velocity = result.grid("velocity_um_s")
    limit = float(np.nanmax(np.abs(velocity))) or 1.0
    mesh = ax.pcolormesh(
        result.ratio, result.freq, velocity.T, cmap="RdBu_r", norm=_velocity_norm(limit), shading="nearest"
    )
    bar = ax.figure.colorbar(mesh, ax=ax, ticks=_velocity_ticks(limit))
    bar.set_label("velocity (µm/s)")
    bar.ax.set_yticklabels([f"{t:.3g}" for t in _velocity_ticks(limit)])
    if reversals is not None:
        _reversal_points(ax, reversals["ratio"], reversals["reversal_hz"])
    else:
        _reversal_points(ax, *_grid_sign_changes(result))
    if paper:
        _paper_points(ax)
    ax.set_yscale("log")
    ax.yaxis.set_major_locator(_ticker.LogLocator(subs=(1.0, 2.0, 5.0)))
    ax.yaxis.set_major_formatter(_ticker.FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(_ticker.NullFormatter())
    ax.set_xlabel("length ratio l_long / l_short")
    ax.set_ylabel("frequency (Hz)")
    model = result.manifest["job"]["model"]["kind"] if result.manifest else "steady"
    ax.set_title(f"mean velocity, {model} model (+: long tail pushes)")
    ax.legend(loc="upper right")
    return ax


def _paper_points(ax: Axes) -> None:
    """Draws the paper's Figure 2a model reversals (Hz) against ratio, as
    ``twotail.compare`` gives them."""
    from . import compare as _compare

    table = _compare(models="steady")["compare_reversals"]
    ok = _finite(table["paper_model_reversal_hz"])
    ax.plot(
        table["ratio"][ok],
        table["paper_model_reversal_hz"][ok],
        "D",
        markerfacecolor="none",
        markeredgecolor="black",
        markersize=7,
        label="paper's model (Fig. 2a)",
    )


def reversal(table: Mapping[str, np.ndarray], ax: Optional[Axes] = None) -> Axes:
    """The reversal frequency (Hz) against the length ratio.

    Parameters
    ----------
    table : Table
        What :func:`twotail.reversal` returns (``ratio``, ``reversal_hz``).
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        Every reversal as a point (``ax.lines[1]``, label "reversal
        frequency"), joined by a line (``ax.lines[0]``) through the ratios
        that have exactly one. Ratios without a reversal in the scan (NaN)
        are not drawn; the title counts them.
    """
    ax = _axes(ax)
    _reversal_points(ax, table["ratio"], table["reversal_hz"])
    none = int(np.sum(~np.isfinite(table["reversal_hz"])))
    ax.set_xlabel("length ratio l_long / l_short")
    ax.set_ylabel("reversal frequency (Hz)")
    ax.set_title(f"reversal frequency ({none} of {len(table['ratio'])} ratios without one in the scan)")
    ax.legend(loc="best")
    return ax


# Measurements and models -----------------------------------------------------------


def _model_columns(table: Mapping[str, np.ndarray], suffix: str, skip: Sequence[str]) -> List[str]:
    """The columns of ``table`` ending in ``suffix``, other than ``skip``:
    one per model (``steady_fixed_short_reversal_hz``, ...)."""
    return [n for n in table if n.endswith(suffix) and n not in skip]


def _measured(ax: Axes, x: Any, y: Any, sd: Any, label: str, xerr: Any = None) -> None:
    """Draws measurements ``y +- sd`` at ``x`` (rows with a value) as black
    points with error bars."""
    ok = _finite(x, y)
    sd = np.where(np.isfinite(sd), sd, 0.0)[ok]
    xerr = None if xerr is None else np.asarray(xerr)[ok]
    ax.errorbar(
        np.asarray(x)[ok], np.asarray(y)[ok], yerr=sd, xerr=xerr,
        fmt="o", color=MEASURED, capsize=4, zorder=5, label=label,
    )


def _compare_reversals(ax: Axes, table: Mapping[str, np.ndarray]) -> None:
    """The reversal panel of :func:`compare`."""
    skip = ["measured_reversal_hz", "paper_model_reversal_hz"]
    for colour, name in zip(COLOURS, _model_columns(table, "_reversal_hz", skip)):
        ok = _finite(table[name])
        label = name[: -len("_reversal_hz")].replace("_", " ")
        ax.plot(table["ratio"][ok], table[name][ok], "o-", color=colour, markersize=4, label=label)
    ok = _finite(table["paper_model_reversal_hz"])
    ax.plot(
        table["ratio"][ok], table["paper_model_reversal_hz"][ok], "s--",
        color="0.35", markersize=4, label="paper's model (Fig. 2a)",
    )
    _measured(ax, table["ratio"], table["measured_reversal_hz"], table["measured_sd_hz"], "measured")
    ax.set_xlabel("length ratio l_long / l_short")
    ax.set_ylabel("reversal frequency (Hz)")
    ax.set_title("reversal frequency")
    ax.legend(loc="best", fontsize="small")


def _compare_speeds(ax: Axes, table: Mapping[str, np.ndarray]) -> None:
    """The speed panel of :func:`compare`."""
    for colour, name in zip(COLOURS, _model_columns(table, "_velocity_um_s", ["measured_velocity_um_s"])):
        label = name[: -len("_velocity_um_s")].replace("_", " ")
        ax.plot(table["frequency_hz"], table[name], "o-", color=colour, markersize=4, label=label)
    _measured(ax, table["frequency_hz"], table["measured_velocity_um_s"], table["measured_sd_um_s"], "measured")
    ax.axhline(0.0, color="black", linestyle=":", linewidth=1)
    ratios = ", ".join(f"{r:.3f}" for r in np.unique(table["ratio"]))
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("mean velocity (µm/s)")
    ax.set_title(f"speed at ratio {ratios}")
    ax.legend(loc="best", fontsize="small")


def compare(result: Mapping[str, Any]) -> Figure:
    """Measurements and models side by side, in two panels.

    Parameters
    ----------
    result : dict
        What :func:`twotail.compare` returns (its tables
        ``compare_reversals`` and ``compare_speeds``).

    Returns
    -------
    matplotlib.figure.Figure
        Left (``fig.axes[0]``): the measured reversal frequencies (Hz,
        points with error bars of ± their sd), the paper's model (dashed)
        and each of this project's models (one line per
        ``<model>_reversal_hz`` column, at the table's ratios), against
        the length ratio. Right (``fig.axes[1]``): the measured speeds
        (µm/s, ± their sd) and each model's, against frequency (Hz).
    """
    fig, (left, right) = _plt.subplots(1, 2, figsize=(12.0, 4.8), constrained_layout=True)
    _compare_reversals(left, result["compare_reversals"])
    _compare_speeds(right, result["compare_speeds"])
    return fig


_UNITS = [("_a_m2", "A m²"), ("_pa_s", "Pa s"), ("_pa", "Pa"), ("_um", "µm"), ("_mt", "mT"), ("_rad", "rad"), ("_hz", "Hz")]


def _name_and_unit(name: str) -> Tuple[str, str]:
    """A parameter's name as words and its unit: ``radius_um`` ->
    (``radius``, ``µm``)."""
    for suffix, unit in _UNITS:
        if name.endswith(suffix):
            return name[: -len(suffix)].replace("_", " "), unit
    return name.replace("_", " "), ""


def _plus_minus(value: float, se: Optional[float]) -> str:
    """``value ± se`` as people read it: the error to two significant
    digits, the value to the same decimal place, a shared power of ten
    outside [1e-3, 1e5) (``2.59 ± 0.25``, ``(5.80 ± 0.54)e8``)."""
    if se is None or not math.isfinite(se) or se <= 0 or se >= abs(value):
        return f"{value:.2g} ± {se:.2g}" if se is not None else f"{value:.4g}"
    power = math.floor(math.log10(abs(value)))
    exp = 0 if -3 <= power < 5 else power
    v, s = value / 10.0**exp, se / 10.0**exp
    places = min(max(1 - math.floor(math.log10(s)), 0), 12)
    pair = f"{v:.{places}f} ± {s:.{places}f}"
    return pair if exp == 0 else f"({pair})e{exp}"


def _estimates(hypothesis: Mapping[str, Any]) -> str:
    """A hypothesis's fitted values with their units and headline standard
    errors: ``radius 2.59 ± 0.25 µm``."""
    parts = []
    for name, e in hypothesis["fitted"].items():
        words, unit = _name_and_unit(name)
        text = f"{words} {_plus_minus(e['value'], e.get('stderr_headline'))} {unit}".rstrip()
        if e.get("stderr_headline") is None:
            text += ", not identifiable"
        parts.append(text)
    return "; ".join(parts)


def _fit_points(hypothesis: Mapping[str, Any]) -> Tuple[np.ndarray, np.ndarray]:
    """A hypothesis's predicted reversals ``(ratio, Hz)``, sorted by ratio:
    those at the measured reversals, and those at the groups measured
    without one (``no_reversal``)."""
    pts = [(r["ratio"], r["predicted"]) for r in hypothesis["residuals"] if r["kind"] == "reversal"]
    pts += [(n["ratio"], f) for n in hypothesis.get("no_reversal", []) for f in n["predicted_hz"]]
    pts.sort()
    return np.array([p[0] for p in pts], dtype=float), np.array([p[1] for p in pts], dtype=float)


def _fit_measured(ax: Axes, hypothesis: Mapping[str, Any], band_top: float) -> None:
    """Draws the fitted measurements: reversals ± sd (Hz, with the ratio
    sd), and the groups without a reversal as grey points at the band top."""
    rows = [r for r in hypothesis["residuals"] if r["kind"] == "reversal"]
    ratio = np.array([r["ratio"] for r in rows], dtype=float)
    _measured(
        ax, ratio, np.array([r["observed"] for r in rows], dtype=float),
        np.array([r["sd"] for r in rows], dtype=float), "measured",
        xerr=np.array([r["ratio_sd"] or 0.0 for r in rows], dtype=float),
    )
    absent = [n["ratio"] for n in hypothesis.get("no_reversal", [])]
    if absent:
        ax.plot(absent, [band_top] * len(absent), "o", color=ABSENT, label="measured: no reversal in the band")


def fit(result: Mapping[str, Any], ax: Optional[Axes] = None) -> Axes:
    """The measured reversal frequencies and each fitted hypothesis's.

    Parameters
    ----------
    result : dict
        What :func:`twotail.fit` returns (``hypotheses``, each with its
        ``fitted`` values, ``residuals`` and ``no_reversal`` groups).
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        The measured reversals (Hz, points with error bars ± sd and ± the
        ratio sd), the groups measured without a reversal (grey, at the
        top of the drive band, dotted), and for each hypothesis its
        predicted reversals at the measured ratios (points joined by a
        line; the fit holds no curve between them), labelled with the
        model, the geometry and the fitted values ± their headline
        standard errors, with units (``steady fit, fixed-short: radius
        2.59 ± 0.25 µm``). Speed observations of a joint fit are not
        drawn.
    """
    ax = _axes(ax)
    hypotheses = result["hypotheses"]
    band_top = float(hypotheses[0]["robot"]["drive"]["band_hz"][1])
    for colour, h in zip(COLOURS, hypotheses):
        ratio, hz = _fit_points(h)
        label = f"{h['model']} fit, {h['geometry']}: {_estimates(h)}"
        ax.plot(ratio, hz, "o-", color=colour, markersize=4, label=label)
    _fit_measured(ax, hypotheses[0], band_top)
    ax.axhline(band_top, color="black", linestyle=":", linewidth=1)
    ax.annotate(f"drive band top, {band_top:g} Hz", (0.01, band_top), xycoords=("axes fraction", "data"),
                xytext=(0, 3), textcoords="offset points", fontsize="small", color="0.3")
    ax.set_xlabel("length ratio l_long / l_short")
    ax.set_ylabel("reversal frequency (Hz)")
    ax.set_title("reversal frequency: measured and fitted")
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.15), fontsize="small")
    return ax


# Monte Carlo -----------------------------------------------------------------------


def _run_samples(result: Mapping[str, Any]) -> List[np.ndarray]:
    """The reversal frequencies (Hz, NaN for none) of each run's samples:
    ``samples.csv`` holds the runs one after the other, each restarting
    ``sample`` at 0."""
    table = result["samples"]
    starts = np.flatnonzero(np.asarray(table["sample"]) == 0)
    return np.split(np.asarray(table["reversal_hz"], dtype=float), starts[1:])


def _group_title(run: Mapping[str, Any]) -> str:
    """``group of ratio 1.48 ± 0.08`` (from the run's ratio input), or the
    run's label."""
    for given in run["inputs"]:
        if given["parameter"] == "ratio":
            return f"group of ratio {given['mean']:g} ± {given['sd']:g}"
    return f"group {run['label']}"


def _histogram(ax: Axes, run: Mapping[str, Any], values: np.ndarray, bins: int) -> None:
    """Draws one run: the in-band reversal frequencies as a histogram, the
    model's mean and 5 / 95 % quantiles, the measured value ± sd shaded,
    and the legend to the right of the axes."""
    low, high = run["band_hz"]
    inside = values[np.isfinite(values) & (values >= low) & (values <= high)]
    stats = run["reversal_in_band_hz"]
    ax.hist(inside, bins=bins, color="#9ebfe6", edgecolor="#223f99", label=f"{len(inside)} values in {bins} bins")
    if stats.get("mean") is not None:
        ax.axvline(stats["mean"], color=COLOURS[0], label=f"model mean {stats['mean']:.3f} Hz, sd {stats['sd']:.3f} Hz")
        ax.axvline(stats["q05"], color=COLOURS[1], label=f"model 5 % / 95 %: {stats['q05']:.3f} / {stats['q95']:.3f} Hz")
        ax.axvline(stats["q95"], color=COLOURS[1])
    measured, sd = run.get("measured_reversal_hz"), run.get("measured_sd_hz")
    if measured is not None:
        sd = sd or 0.0
        ax.axvspan(measured - sd, measured + sd, color="0.8", zorder=0, label=f"measured {measured:g} ± {sd:g} Hz (± sd shaded)")
        ax.axvline(measured, color=MEASURED)
    else:
        ax.plot([], [], " ", label="no measured reversal frequency")
    share = 100.0 * len(inside) / len(values) if len(values) else 0.0
    ax.plot([], [], " ", label=f"{len(inside)} of {len(values)} reverse in the {low:g}-{high:g} Hz band ({share:.1f} %)")
    ax.set_xlabel("reversal frequency (Hz)")
    ax.set_ylabel("count")
    ax.set_title(f"reversal frequency in the drive band, {_group_title(run)}")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize="small")


def uncertainty(result: Mapping[str, Any], bins: int = 40) -> Figure:
    """The Monte Carlo reversal frequencies, one panel per group.

    Parameters
    ----------
    result : dict
        What :func:`twotail.uncertainty` returns (``runs`` and
        ``samples``).
    bins : int, optional
        Histogram bins over the in-band values; default 40 (the command
        line's).

    Returns
    -------
    matplotlib.figure.Figure
        ``fig.axes[k]`` is ``result["runs"][k]``: a histogram of the
        samples whose reversal (Hz) is in the drive band (counts summing
        to the run's ``in_band``), the model's mean (red) and 5 % and
        95 % quantiles (blue) of them, the measured value (black) with
        ± its sd shaded grey, and the share of samples reversing in the
        band; the legend, every number with its unit, is to the right of
        the data.
    """
    runs = result["runs"]
    fig, axes = _plt.subplots(len(runs), 1, figsize=(11.0, 3.2 * len(runs)), constrained_layout=True, squeeze=False)
    for ax, run, values in zip(axes[:, 0], runs, _run_samples(result)):
        _histogram(ax, run, values, bins)
    return fig


# The coils' field --------------------------------------------------------------------


def _field_ticks(low: float, high: float) -> List[float]:
    """Colour bar ticks (mT) of a log scale: the ends, and the 1, 2, 5 x
    10^k values between them not too close to an end."""
    inner = [c * 10.0**k for k in range(math.floor(math.log10(low)), math.ceil(math.log10(high)) + 1) for c in (1, 2, 5)]
    inner = [v for v in inner if low * 1.3 < v < high / 1.3]
    return [low] + inner + [high]


def _field_arrows(ax: Axes, u: np.ndarray, v: np.ndarray, b: np.ndarray, axes: Tuple[int, int], middle: float) -> None:
    """Draws the in-plane direction of the field ``b`` (mT, components
    ``axes`` in the plane) as unit arrows on about 15 x 15 of the grid's
    points (none inside a winding): black where ``|B|`` is above
    ``middle`` (mT), white below."""
    every = max(1, len(u) // 15)
    bu, bv = b[::every, ::every, axes[0]], b[::every, ::every, axes[1]]
    length = np.hypot(bu, bv)
    with np.errstate(invalid="ignore", divide="ignore"):
        du, dv = bu / length, bv / length
    uu, vv = np.meshgrid(u[::every], v[::every])
    ok = np.isfinite(du) & np.isfinite(dv)
    bright = np.linalg.norm(b[::every, ::every], axis=-1) > middle
    for colour, where in (("black", ok & bright), ("white", ok & ~bright)):
        ax.quiver(uu[where], vv[where], du[where], dv[where], color=colour, pivot="middle", scale=30, width=0.003)


def field_map(result: Mapping[str, np.ndarray], arrows: bool = True, ax: Optional[Axes] = None) -> Axes:
    """The magnitude of the coils' field over a plane, on a log colour
    scale.

    Parameters
    ----------
    result : dict
        What :func:`twotail.field_map` returns: its two axes (mm, e.g.
        ``x_mm`` and ``y_mm``) and ``b_mt`` (mT), shape (n_v, n_u, 3).
    arrows : bool, optional
        Also draw the in-plane direction of the field as white unit arrows
        on a coarser grid (about 15 per side; black on bright colours,
        white on dark); default True.
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        ``|B|`` (mT) as ``ax.collections[0]`` (a QuadMesh of shape
        (n_v, n_u)), log colours from its least value (but at least a
        thousandth of the largest, as the command line's picture; less is
        drawn in the lowest colour) to its largest, the colour bar
        labelled at both ends and at round values; points inside a winding
        (NaN) are left blank. Axes in mm, equal scales.
    """
    ax = _axes(ax, (6.6, 5.4))
    u_name, v_name = [n for n in result if n != "b_mt"]
    u, v, b = np.asarray(result[u_name]), np.asarray(result[v_name]), np.asarray(result["b_mt"])
    magnitude = np.linalg.norm(b, axis=-1)
    high = float(np.nanmax(magnitude))
    low = max(float(np.nanmin(magnitude)), high / 1000.0)
    norm = _colors.LogNorm(vmin=low, vmax=high)
    mesh = ax.pcolormesh(u, v, np.ma.masked_invalid(magnitude), cmap="viridis", norm=norm, shading="nearest")
    ticks = _field_ticks(low, high)
    bar = ax.figure.colorbar(mesh, ax=ax, ticks=ticks)
    bar.ax.minorticks_off()
    bar.ax.set_yticklabels([f"{t:.3g}" for t in ticks])
    bar.set_label("|B| (mT), log scale")
    if arrows:
        axis = {"x": 0, "y": 1, "z": 2}
        _field_arrows(ax, u, v, b, (axis[u_name[0]], axis[v_name[0]]), math.sqrt(low * high))
    ax.set_aspect("equal")
    ax.set_xlabel(f"{u_name[0]} (mm)")
    ax.set_ylabel(f"{v_name[0]} (mm)")
    ax.set_title(f"|B| over the {u_name[0]}{v_name[0]} plane")
    return ax


# One robot in the time domain ------------------------------------------------------------


def strobe(result: Mapping[str, Any]) -> Figure:
    """A time-domain run: the head's path and its angle over time, in two
    panels (the run's result holds the head, not the tail shapes).

    Parameters
    ----------
    result : dict
        What :func:`twotail.simulate` returns (``time_s``, ``x_um``,
        ``y_um``, ``head_angle_rad`` and the summary's numbers).

    Returns
    -------
    matplotlib.figure.Figure
        Left (``fig.axes[0]``): the head centre's path ``y_um`` against
        ``x_um`` (µm, equal scales) at every accepted step, its start (open
        circle) and end (triangle) labelled with their times (s). Right
        (``fig.axes[1]``): the body axis's angle from +x (rad) against time
        (s), the last period shaded for a run at one frequency. The title
        gives the frequency (Hz), the mean velocity (µm/s) and the head
        angle amplitude (rad) when the run has them.
    """
    t, x, y = result["time_s"], result["x_um"], result["y_um"]
    fig, (path, angle) = _plt.subplots(1, 2, figsize=(12.0, 4.8), constrained_layout=True)
    path.plot(x, y, "-", color=COLOURS[1], linewidth=1.2, label="head centre")
    path.plot(x[:1], y[:1], "o", markerfacecolor="none", color="black", label=f"start, t = {t[0]:.2f} s")
    path.plot(x[-1:], y[-1:], "^", color="black", label=f"end, t = {t[-1]:.2f} s")
    path.set_aspect("equal", adjustable="datalim")
    path.set_xlabel("x (µm)")
    path.set_ylabel("y (µm)")
    path.set_title("head path")
    path.legend(loc="best")
    angle.plot(t, result["head_angle_rad"], "-", color=COLOURS[0], linewidth=1.2)
    if "frequency_hz" in result:
        angle.axvspan(t[-1] - 1.0 / result["frequency_hz"], t[-1], color="0.85", zorder=0, label="last period")
        angle.legend(loc="best")
    angle.set_xlabel("time (s)")
    angle.set_ylabel("head angle from +x (rad)")
    angle.set_title("head angle")
    fig.suptitle(_run_title(result))
    return fig


def _run_title(result: Mapping[str, Any]) -> str:
    """``time-domain model, 2 Hz: 0.933 µm/s, head angle amplitude 0.102
    rad`` from the numbers the run has."""
    parts = [f"time-domain model, {result['frequency_hz']:g} Hz" if "frequency_hz" in result else "time-domain model"]
    numbers = []
    if "mean_velocity_um_s" in result:
        numbers.append(f"{result['mean_velocity_um_s']:.3f} µm/s")
    if "head_angle_amplitude_rad" in result:
        numbers.append(f"head angle amplitude {result['head_angle_amplitude_rad']:.3f} rad")
    return parts[0] + (": " + ", ".join(numbers) if numbers else "")


# Designs ---------------------------------------------------------------------------------------


def _robot_label(k: int, robot: Mapping[str, Any]) -> str:
    """``robot 1: ratio 1.700, tails 160/272 µm``."""
    return f"robot {k}: ratio {robot['ratio']:.3f}, tails {robot['short_length_um']:.0f}/{robot['long_length_um']:.0f} µm"


def design_steer(result: Mapping[str, Any], rank: int = 1, ax: Optional[Axes] = None) -> Axes:
    """A steering pair's frequency windows and its two robots' speeds in
    them.

    Parameters
    ----------
    result : dict
        What :func:`twotail.design_steer` returns (``pairs``).
    rank : int, optional
        Which pair, 1 the first reported (the widest windows); default 1.
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.

    Returns
    -------
    matplotlib.axes.Axes
        Window A (robot 1 forward, robot 2 back) shaded red and window B
        (the reverse) shaded blue, with their edges (Hz) in the legend;
        each robot's mean velocity (µm/s) at the centre of each window
        (the numbers the design reports, not a curve: robot 1 red, robot 2
        blue, ``ax.lines[0]`` and ``ax.lines[1]``), and its reversal
        frequencies in the band as crosses on the zero line.
    """
    ax = _axes(ax)
    pair = result["pairs"][rank - 1]
    windows = [(n, pair[f"window_{n.lower()}"]) for n in ("A", "B") if pair.get(f"window_{n.lower()}")]
    say = {"A": "robot 1 forward, robot 2 back", "B": "robot 1 back, robot 2 forward"}
    for k in (1, 2):
        centres = [0.5 * (w["low_hz"] + w["high_hz"]) for _, w in windows]
        speeds = [w[f"velocity_{k}_um_s"] for _, w in windows]
        ax.plot(centres, speeds, "o", color=COLOURS[k - 1], markersize=7, label=_robot_label(k, pair[f"robot_{k}"]))
    for k in (1, 2):
        found = pair[f"robot_{k}"]["reversals_hz"]
        ax.plot(found, [0.0] * len(found), "x", color=COLOURS[k - 1], markersize=9, markeredgewidth=2)
    for (name, w), colour in zip(windows, COLOURS):
        label = f"window {name}, {w['low_hz']:.2f}–{w['high_hz']:.2f} Hz: {say[name]}"
        ax.axvspan(w["low_hz"], w["high_hz"], color=colour, alpha=0.15, zorder=0, label=label)
    ax.axhline(0.0, color="black", linestyle=":", linewidth=1)
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("mean velocity at the window centre (µm/s)")
    ax.set_title(f"two robots steered by frequency alone (pair {rank}); x: reversal frequencies")
    ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.15), fontsize="small")
    return ax

