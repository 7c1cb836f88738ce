"""twotail: soft, magnetically driven, two-tailed microrobots at low
Reynolds number, from Python.

Every command of the ``twotail`` command line is a function here, over the
same library study, with the same numbers to the last digit: tables come
back as dicts of numpy arrays (a CSV's columns, in its order and units),
JSON documents as dicts. Units are in the names (``velocity_um_s``,
``freq`` in Hz). An argument left at ``None`` takes the library's default,
which each docstring states.

Robots and settings
    default_robot, named_robot, robot_names, load_robot, robot
Maps over ratio x frequency
    sweep, reversal
One robot in the time domain
    simulate
The four-coil electromagnet
    field, field_map, coils
Studies
    fit, uncertainty, compare, indent, design_reversal, design_steer
Runs
    run (any library job), merge (sharded runs' parts folders)

Measurements (``reversals=``, ``speeds=``, ``groups=``) are taken as a CSV
path, a dict of columns, a sequence of rows, a numpy structured array or a
pandas DataFrame. Long calls report progress to ``progress=`` (a callable
``(done, total)``; by default a tqdm bar in a Jupyter notebook when tqdm is
installed). Errors: ``ValueError`` for bad input (naming the argument, its
value and the valid range), ``TypeError`` for a value of the wrong kind,
``OSError`` for a file, ``RuntimeError`` for a numerical failure and
``KeyboardInterrupt`` on Ctrl-C, which stops the call within a step.
"""

from __future__ import annotations

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike

from . import _convert as _c
from . import _native
from ._results import SweepResult, Table

__version__: str = _native.__version__

PathArg = Union[str, "os.PathLike[str]"]
#: A robot: a robot file's dict, a path or a shipped robot's name; None the default.
RobotArg = Union[Mapping[str, Any], str, "os.PathLike[str]", None]
#: A grid: numbers, or the command line's text ("1:20:191"); None the default.
GridArg = Union[str, Sequence[float], ArrayLike, None]
#: A measurement table: a path, a dict of columns, rows, a structured array or a DataFrame.
Measurements = Union[str, "os.PathLike[str]", Mapping[str, Any], Sequence[Sequence[Optional[float]]], np.ndarray, Any, None]
#: A progress callback (done, total), True for a bar, False for none, None for the default.
ProgressArg = Union[Callable[[int, int], object], bool, None]

__all__ = [
    "SweepResult",
    "Table",
    "compare",
    "coils",
    "default_robot",
    "design_reversal",
    "design_steer",
    "discriminate",
    "field",
    "field_map",
    "fit",
    "indent",
    "load_robot",
    "merge",
    "named_robot",
    "reversal",
    "robot",
    "robot_names",
    "run",
    "simulate",
    "sweep",
    "uncertainty",
]


def _call(name: str, kw: Dict[str, Any], progress: Any = False) -> Any:
    """Runs the native study ``name`` with the keywords that are not None."""
    bar = _c.progress(progress)
    kw = {k: v for k, v in kw.items() if v is not None}
    if bar is not None:
        kw["progress"] = bar
    try:
        return _native.study(name, kw)
    finally:
        close = getattr(bar, "close", None)
        if close is not None:
            close()


def _document(files: Dict[str, Any]) -> Dict[str, Any]:
    """A study's main JSON document (its first), with each of its tables
    under the table's file stem."""
    out: Dict[str, Any] = {}
    for name, value in files.items():
        stem, ext = os.path.splitext(name)
        if ext == ".json" and not out:
            out.update(value)
        elif ext == ".csv":
            out[stem] = Table(value)
    return out


def _job(result: Dict[str, Any]) -> Dict[str, Any]:
    """A job's result: a table's ``columns`` and ``manifest``, or the
    document of its files ([`_document`])."""
    if "columns" in result:
        return result
    job = result.pop("job")
    out = _document(result)
    out["job"] = job
    return out


# Robots ---------------------------------------------------------------------


def default_robot() -> Dict[str, Any]:
    """The default robot, the paper's Figure 2a robot, as a robot file's dict.

    Returns
    -------
    dict
        ``head``, ``tails``, ``fluid``, ``drive``, as a robot file holds
        them (``named_robot("figure2a")`` is the same robot with its
        ``provenance``).
    """
    return _native.study("robot", {})


def named_robot(name: str) -> Dict[str, Any]:
    """A robot shipped with twotail, as a dict.

    Parameters
    ----------
    name : str
        One of :func:`robot_names` (``figure2a``, ``figure4``, ``figure5``).
    """
    return _native.study("named_robot", {"name": _c.text("name", name)})


def robot_names() -> List[str]:
    """The names of the robots shipped with twotail."""
    return _native.study("robot_names", {})


def load_robot(path: PathArg) -> Dict[str, Any]:
    """The robot file at ``path``, validated, as a dict (every field filled in)."""
    return _native.study("load_robot", {"path": _c.path("path", path)})


def robot(robot: RobotArg = None, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]:
    """A robot as every study takes it, with settings changed, as a dict
    (what ``twotail params --set`` prints).

    Parameters
    ----------
    robot : dict, str or path, optional
        A robot file's dict, a path or a shipped robot's name; default the
        default robot (Figure 2a).
    set : dict, optional
        Settings to change, ``{name: value}``: a setting's path in the file
        (``"tails.radius_um"``) or, where only one setting has it, its last
        part (``"radius_um"``); ``None`` leaves an optional one out
        (``long_radius_um``, ``wall_distance_um``); ``drive.band_hz`` a pair.
        Checked as the edited file would be; errors name ``set``.
    """
    kw: Dict[str, Any] = {}
    _c.robot(kw, robot, set)
    return _native.study("robot", kw)


# Maps -------------------------------------------------------------------------


def _map_kw(ratio, freq, robot, set, model, beam, hydro, segments, threads) -> Dict[str, Any]:
    kw = {
        "ratio": _c.grid("ratio", ratio),
        "freq": _c.grid("freq", freq),
        "model": _c.text("model", model),
        "beam": _c.text("beam", beam),
        "hydro": _c.text("hydro", hydro),
        "segments": _c.whole("segments", segments),
        "threads": _c.threads(threads),
    }
    _c.robot(kw, robot, set)
    return kw


def sweep(
    ratio: GridArg = None,
    freq: GridArg = None,
    robot: RobotArg = None,
    model: Optional[str] = None,
    beam: Optional[str] = None,
    hydro: Optional[str] = None,
    segments: Optional[int] = None,
    threads: Optional[int] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
    progress: ProgressArg = None,
) -> SweepResult:
    """The mean velocity over length ratio x frequency, as ``twotail sweep``.

    Parameters
    ----------
    ratio : sequence of float or str, optional
        Tail length ratios (long / short, each in [1, 100], increasing):
        numbers, or the command line's text (``"1.25,1.5"``,
        ``"START:STOP:COUNT"``). Default ``"1:2:101"``.
    freq : sequence of float or str, optional
        Drive frequencies (Hz, each in (0, 1e4], increasing), as ``ratio``.
        Default ``"1:20:191"``.
    robot : dict, str or path, optional
        A robot file's dict, a path or a shipped robot's name (see
        :func:`robot_names`). Default the paper's Figure 2a robot.
    model : {"steady", "nonlinear"}, optional
        The frequency-domain model or the time-domain one; default steady.
    beam : {"timoshenko-rayleigh", "euler-bernoulli"}, optional
        The steady model's beam; default the model's own
        (Timoshenko-Rayleigh).
    hydro : {"rft", "nonlocal"}, optional
        The steady model's hydrodynamics: resistive-force theory (the
        default) or nonlocal (every body's flow on every other, exact wall
        images; about 0.2 ms a point and 0.1 s a robot).
    segments : int, optional
        Segments per tail of the nonlinear model, in [2, 400]; default the
        model's own (24).
    threads : int, optional
        Worker threads, in [1, 1024]; default one per core. The numbers do
        not depend on it; one pool per count is kept and reused.
    set : dict, optional
        Robot settings to change (see :func:`robot`).
    progress : callable, bool or None, optional
        ``progress(done, total)`` called as points finish (counts
        increasing, the last with ``done == total``); ``False`` for none;
        default a tqdm bar in a Jupyter notebook when tqdm is installed.

    Returns
    -------
    SweepResult
        A dict of numpy arrays, the CSV's columns (``ratio``,
        ``frequency_hz``, ``velocity_um_s``, ...), one entry per point,
        the ratio varying slowest; ``.ratio`` and ``.freq`` its axes,
        ``.grid(name)`` a column as an (n_ratio, n_freq) array,
        ``.to_xarray()`` and ``.to_pandas()``.
    """
    kw = _map_kw(ratio, freq, robot, set, model, beam, hydro, segments, threads)
    out = _call("sweep", kw, progress)
    return SweepResult(out["columns"], out["manifest"])


def reversal(
    ratio: GridArg = None,
    freq: GridArg = None,
    robot: RobotArg = None,
    model: Optional[str] = None,
    beam: Optional[str] = None,
    hydro: Optional[str] = None,
    segments: Optional[int] = None,
    threads: Optional[int] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
    progress: ProgressArg = None,
) -> Table:
    """The reversal frequencies at each ratio, as ``twotail reversal --out``.

    Parameters are those of :func:`sweep`; ``freq`` is the scan that
    brackets the reversals (default ``"1:20:191"``).

    Returns
    -------
    Table
        Numpy arrays ``ratio`` and ``reversal_hz`` (Hz): a ratio with
        several reversals appears once per reversal, one without any in the
        scan has ``reversal_hz`` NaN (the CSV's empty cell).
    """
    kw = _map_kw(ratio, freq, robot, set, model, beam, hydro, segments, threads)
    out = _call("reversal", kw, progress)
    return Table(out["columns"], out["manifest"])


def run(job: Mapping[str, Any], threads: Optional[int] = None, *, progress: ProgressArg = None) -> Dict[str, Any]:
    """Runs any library job: the JSON of the library's ``JobSpec``, as a
    parts folder's ``manifest.json`` records it under ``job``.

    Parameters
    ----------
    job : dict
        ``{"job": "sweep" | "reversal" | "monte-carlo" | "steer", ...}``.
    threads : int, optional
        Worker threads, in [1, 1024]; default one per core.
    progress : callable, bool or None, optional
        As :func:`sweep`'s.

    Returns
    -------
    dict
        ``job`` (its name) and, for a sweep or reversal search, ``columns``
        (the CSV's) and ``manifest``; for a Monte Carlo what
        :func:`uncertainty` gives; for a steering search what
        :func:`design_steer` gives.
    """
    if not isinstance(job, Mapping):
        raise TypeError(f"job: expected a dict (a JobSpec's JSON), not {type(job).__name__}")
    kw = {"job": _c.robot_json("job", job), "threads": _c.threads(threads)}
    return _job(_call("run", kw, progress))


# One robot in the time domain ---------------------------------------------------


def simulate(
    freq: Optional[float] = None,
    robot: RobotArg = None,
    ratio: Optional[float] = None,
    schedule: Union[PathArg, ArrayLike, None] = None,
    periods: Optional[int] = None,
    segments: Optional[int] = None,
    rel_tol: Optional[float] = None,
    drive: Optional[str] = None,
    coils: Optional[PathArg] = None,
    layout: Optional[str] = None,
    winding: Optional[str] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """One robot in the time domain (geometrically nonlinear), as
    ``twotail simulate``.

    Parameters
    ----------
    freq : float, optional
        Drive frequency (Hz, in (0, 1e4]): run to the periodic state, or
        ``periods`` periods. Either ``freq`` or ``schedule``.
    robot : dict, str or path, optional
        As :func:`sweep`'s.
    ratio : float, optional
        Tail length ratio, in place of the robot's.
    schedule : path or sequence of rows, optional
        A CSV (``duration_s,frequency_hz,omega_z_rad``) or rows of those
        three numbers.
    periods : int, optional
        Periods to run; default until the periodic state.
    segments : int, optional
        Segments per tail, in [2, 400]; default the model's own (24).
    rel_tol : float, optional
        Relative tolerance of the integration; default the model's own.
    drive : {"ideal", "coils", "coils-taylor"}, optional
        The field: ideal (the default), or the coils' (``coils`` file or
        ``layout``, with ``winding``).
    coils : path, optional
        A coils file (``twotail coils`` prints one).
    layout : {"iron-core", "air-core-compact"}, optional
        The four coils' layout; default iron-core.
    winding : {"turns", "pack"}, optional
        The winding model; default turns.
    set : dict, optional
        Robot settings to change (see :func:`robot`).

    Returns
    -------
    dict
        The summary's numbers (``mean_velocity_um_s``,
        ``periodic_error_um_s``, ..., or per segment of a schedule) and the
        trajectory as numpy arrays ``time_s``, ``x_um``, ``y_um``,
        ``head_angle_rad``: the head centre and the body axis's angle from
        +x in the coils' lab frame, at every accepted step.
    """
    sched = schedule
    if schedule is not None and not isinstance(schedule, (str, os.PathLike)):
        sched = _c.rows("schedule", schedule, 3)
    kw = {
        "freq": _c.real("freq", freq),
        "ratio": _c.real("ratio", ratio),
        "schedule": _c.path("schedule", sched) if isinstance(sched, (str, os.PathLike)) else sched,
        "periods": _c.whole("periods", periods),
        "segments": _c.whole("segments", segments),
        "rel_tol": _c.real("rel_tol", rel_tol),
        "drive": _c.text("drive", drive),
        "coils": _c.path("coils", coils),
        "layout": _c.text("layout", layout),
        "winding": _c.text("winding", winding),
    }
    _c.robot(kw, robot, set)
    return _call("simulate", kw)


# The four coils -------------------------------------------------------------------


def _signal(omega_z_rad, freq, time_s, imax_a, swing_rad) -> Dict[str, Any]:
    return {
        "omega_z_rad": _c.real("omega_z_rad", omega_z_rad),
        "freq": _c.real("freq", freq),
        "time_s": _c.real("time_s", time_s),
        "imax_a": _c.real("imax_a", imax_a),
        "swing_rad": _c.real("swing_rad", swing_rad),
    }


_SIGNAL_DOC = """omega_z_rad : float, optional
        Heading, the mean field direction from +y (rad), in [-1e3, 1e3];
        default 0.
    freq : float, optional
        Drive frequency (Hz), in [0, 1e6] (0: a still field); default 1.
    time_s : float, optional
        Time (s); default 0.
    imax_a : float, optional
        Peak current (A), in (0, 1e6]; default 1.
    swing_rad : float, optional
        Swing of the field direction (rad), in [1e-6, pi/2]; default pi/4."""


def field(
    points_mm: ArrayLike,
    coils: Optional[PathArg] = None,
    time_s: Optional[float] = None,
    freq: Optional[float] = None,
    layout: Optional[str] = None,
    winding: Optional[str] = None,
    omega_z_rad: Optional[float] = None,
    imax_a: Optional[float] = None,
    swing_rad: Optional[float] = None,
    tolerance: Optional[float] = None,
) -> Tuple[np.ndarray, np.ndarray]:
    """The four-coil electromagnet's field and its gradient at points, as
    ``twotail field``.

    Parameters
    ----------
    points_mm : array_like, shape (n, 3)
        Points x, y, z in mm, in the coils' lab frame.
    coils : path, optional
        A coils file (its own currents); otherwise ``layout`` driven by
        paper Eqs. 11-12 at ``time_s``.
    layout : {"iron-core", "air-core-compact"}, optional
        Default iron-core.
    winding : {"turns", "pack"}, optional
        Default turns.
    {signal}
    tolerance : float, optional
        Relative accuracy of the winding pack's quadrature, in
        [1e-14, 1e-3] (``winding="pack"`` only); default 1e-10.

    Returns
    -------
    b_mt : numpy.ndarray, shape (n, 3)
        The field (mT).
    grad_t_m : numpy.ndarray, shape (n, 3, 3)
        Its gradient (T/m), ``grad[k, i, j] = dB_i/dx_j``.
    """
    kw = _signal(omega_z_rad, freq, time_s, imax_a, swing_rad)
    kw.update(
        points_mm=_c.rows("points_mm", points_mm, 3),
        coils=_c.path("coils", coils),
        layout=_c.text("layout", layout),
        winding=_c.text("winding", winding),
        tolerance=_c.real("tolerance", tolerance),
    )
    return _call("field", kw)


def coils(
    layout: Optional[str] = None,
    omega_z_rad: Optional[float] = None,
    freq: Optional[float] = None,
    time_s: Optional[float] = None,
    imax_a: Optional[float] = None,
    swing_rad: Optional[float] = None,
) -> Dict[str, Any]:
    """A layout of the four coils at the signal's currents, as ``twotail
    coils`` prints it: a coils file to edit and pass as ``coils=``.

    Parameters
    ----------
    layout : {"iron-core", "air-core-compact"}, optional
        Default iron-core.
    {signal}

    Returns
    -------
    dict
        The coils file (its coils, currents and winding).
    """
    kw = _signal(omega_z_rad, freq, time_s, imax_a, swing_rad)
    kw["layout"] = _c.text("layout", layout)
    return _call("coils", kw)


def field_map(
    coils: Optional[PathArg] = None,
    layout: Optional[str] = None,
    winding: Optional[str] = None,
    plane: Optional[str] = None,
    extent_mm: Optional[float] = None,
    resolution: Optional[int] = None,
    omega_z_rad: Optional[float] = None,
    freq: Optional[float] = None,
    time_s: Optional[float] = None,
    imax_a: Optional[float] = None,
    swing_rad: Optional[float] = None,
) -> Dict[str, np.ndarray]:
    """The coil field over a plane through the centre, as ``twotail
    field-map`` draws it.

    Parameters
    ----------
    coils, layout, winding
        As :func:`field`'s.
    plane : {"xy", "xz", "yz"}, optional
        Default xy.
    extent_mm : float, optional
        Half-width of the mapped square (mm), in (0, 1e4]; default 100.
    resolution : int, optional
        Grid points along each side, in [2, 2000]; default 101.
    {signal}

    Returns
    -------
    dict
        The axes (``x_mm`` and ``y_mm`` for the xy plane, ``x_mm`` and
        ``z_mm`` for xz, ...) and ``b_mt``, the field (mT) of shape
        (n_v, n_u, 3): ``b_mt[j, i]`` is at the second axis's ``j``-th
        value and the first's ``i``-th; NaN inside a winding.
    """
    kw = _signal(omega_z_rad, freq, time_s, imax_a, swing_rad)
    kw.update(
        coils=_c.path("coils", coils),
        layout=_c.text("layout", layout),
        winding=_c.text("winding", winding),
        plane=_c.text("plane", plane),
        extent_mm=_c.real("extent_mm", extent_mm),
        resolution=_c.whole("resolution", resolution),
    )
    return _call("field_map", kw)


for _f in (field, coils, field_map):
    _f.__doc__ = _f.__doc__.replace("{signal}", _SIGNAL_DOC)  # type: ignore[union-attr]


# Studies ----------------------------------------------------------------------------


_TABLE_DOC = """a CSV path, a dict of columns, a sequence of rows (cells in
        the shipped file's order: {order}), a numpy structured array or a
        pandas DataFrame; NaN or None for an empty cell"""


def fit(
    robot: RobotArg = None,
    reversals: Measurements = None,
    speeds: Measurements = None,
    speeds_robot: RobotArg = None,
    fit: Union[str, Sequence[str], None] = None,
    bounds: Optional[Mapping[str, Tuple[float, float]]] = None,
    geometry: Union[str, Sequence[str], None] = None,
    sd: Optional[str] = None,
    model: Optional[str] = None,
    beam: Optional[str] = None,
    hydro: Optional[str] = None,
    segments: Optional[int] = None,
    leave_one_out: Optional[bool] = None,
    threads: Optional[int] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """Calibrates robot parameters to measurements (Levenberg-Marquardt),
    as ``twotail fit``.

    Parameters
    ----------
    robot : dict, str or path, optional
        The reference robot (its values start the fit); default Figure 2a.
    reversals : path, dict, rows, structured array or DataFrame, optional
        Measured reversal frequencies (``ratio``, ``reversal_hz``, ``sd_hz``
        and optional ``ratio_sd``, ``n``, ``short_length_um``,
        ``long_length_um``): {reversals}. With neither table: the paper's
        Figure 6.
    speeds : as ``reversals``, optional
        Measured speeds (``ratio``, ``frequency_hz``, ``velocity_um_s``,
        ``sd_um_s``, optional lengths): {speeds}.
    speeds_robot : dict, str or path, optional
        The speeds' own robot, for a joint fit.
    fit : str or list of str, optional
        The fitted parameters; default ``"radius_um"``.
    bounds : dict, optional
        ``{name: (lower, upper)}`` for fitted parameters.
    geometry : str or list of str, optional
        Hypotheses of how the tail lengths follow the ratio: fixed-short
        (the default), fixed-long, fixed-total, explicit.
    sd : {"spread", "mean"}, optional
        What the sds stand for: the between-robot spread (the default) or
        the error of the group mean.
    model, beam, hydro, segments
        As :func:`sweep`'s.
    leave_one_out : bool, optional
        One refit per observation; default True.
    threads : int, optional
        Worker threads, in [1, 1024]; default one per core.
    set : dict, optional
        Reference robot settings to change (see :func:`robot`).

    Returns
    -------
    dict
        The content of ``fit.json`` (the best hypothesis, every hypothesis
        under ``hypotheses``, statistics, leave-one-out) and
        ``fitted_robot``, the best hypothesis's robot as a robot file's
        dict (``fit --robot-out``).
    """
    kw = {
        "reversals": _c.table("reversals", reversals, _native.REVERSAL_ROW),
        "speeds": _c.table("speeds", speeds, _native.SPEED_ROW),
        "fit": _c.texts("fit", fit),
        "geometry": _c.texts("geometry", geometry),
        "sd": _c.text("sd", sd),
        "model": _c.text("model", model),
        "beam": _c.text("beam", beam),
        "hydro": _c.text("hydro", hydro),
        "segments": _c.whole("segments", segments),
        "leave_one_out": _c.flag("leave_one_out", leave_one_out),
        "threads": _c.threads(threads),
    }
    if bounds is not None:
        if not isinstance(bounds, Mapping):
            raise TypeError("bounds: expected a dict {name: (lower, upper)}")
        pairs = []
        for name, pair in bounds.items():
            values = _c.number_list(f"bounds[{name!r}]", pair)
            if len(values) != 2:
                raise TypeError(f"bounds[{name!r}]: expected (lower, upper)")
            pairs.append((_c.text("bounds", name), tuple(values)))
        kw["bounds"] = pairs
    _c.robot(kw, robot, set)
    _c.robot(kw, speeds_robot, None, "speeds_robot")
    files = _call("fit", kw)
    out = dict(files["fit.json"])
    out["fitted_robot"] = files["robot.json"]
    return out


def uncertainty(
    vary: Union[str, Sequence[str], None] = None,
    groups: Measurements = None,
    robot: RobotArg = None,
    geometry: Optional[str] = None,
    samples: Optional[int] = None,
    seed: Optional[int] = None,
    speed_at: GridArg = None,
    bins: Optional[int] = None,
    model: Optional[str] = None,
    beam: Optional[str] = None,
    hydro: Optional[str] = None,
    segments: Optional[int] = None,
    threads: Optional[int] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
    progress: ProgressArg = None,
) -> Dict[str, Any]:
    """Propagates measurement spreads by Monte Carlo, as ``twotail
    uncertainty``.

    Parameters
    ----------
    vary : str or list of str, optional
        Uncertain parameters, ``"NAME=MEAN:SD"`` or
        ``"NAME=MEAN:SD:uniform"``.
    groups : "paper", path, dict, rows, structured array or DataFrame, optional
        The groups, a reversal table: ``"paper"`` (Figure 6) or
        {reversals}. With neither ``vary`` nor ``groups``: the paper's own
        spreads on the Figure 6 groups.
    robot : dict, str or path, optional
        The reference robot; default Figure 2a.
    geometry : {"fixed-short", "fixed-long", "fixed-total"}, optional
        How the tail lengths follow a drawn ratio; default fixed-short.
    samples : int, optional
        Samples per run; default 2000.
    seed : int, optional
        Seed of the random streams; default 1.
    speed_at : sequence of float or str, optional
        Frequencies (Hz) at which to report the speed.
    bins : int, optional
        Histogram bins; default 40.
    model, beam, hydro, segments, threads, progress
        As :func:`sweep`'s.
    set : dict, optional
        Robot settings to change (see :func:`robot`).

    Returns
    -------
    dict
        The content of ``summary.json`` (``produced_by``, ``runs``) and
        ``samples``, the columns of ``samples.csv`` as numpy arrays.
    """
    kw = {
        "vary": _c.text_list("vary", vary),
        "groups": _c.table("groups", groups, _native.REVERSAL_ROW),
        "geometry": _c.text("geometry", geometry),
        "samples": _c.whole("samples", samples),
        "seed": _c.whole("seed", seed),
        "speed_at": _c.grid("speed_at", speed_at),
        "bins": _c.whole("bins", bins),
        "model": _c.text("model", model),
        "beam": _c.text("beam", beam),
        "hydro": _c.text("hydro", hydro),
        "segments": _c.whole("segments", segments),
        "threads": _c.threads(threads),
    }
    _c.robot(kw, robot, set)
    return _job(_call("uncertainty", kw, progress))


def compare(
    robot: RobotArg = None,
    reversals: Measurements = None,
    speeds: Measurements = None,
    speeds_robot: Optional[PathArg] = None,
    models: Union[str, Sequence[str], None] = None,
    geometry: Union[str, Sequence[str], None] = None,
    segments: Optional[int] = None,
    sd: Optional[str] = None,
    threads: Optional[int] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """The measurements, the paper's model and this project's models side
    by side, as ``twotail compare``.

    Parameters
    ----------
    robot : dict, str or path, optional
        The robot of the reversal frequencies; default Figure 2a.
    reversals : path, dict, rows, structured array or DataFrame, optional
        Measured reversal frequencies: {reversals}. Default Figure 6.
    speeds : as ``reversals``, optional
        Measured speeds: {speeds}. Default Figure 5.
    speeds_robot : str or path, optional
        The robot of the speeds, a file or a shipped name; default figure5.
    models : str or list of str, optional
        ``"steady"``, ``"nonlinear"`` or both (the default; the time-domain
        model takes about 2 s on two cores for the paper's data).
    geometry : str or list of str, optional
        Hypotheses as :func:`fit`'s; default fixed-short.
    segments : int, optional
        Segments per tail of the time-domain model, in [2, 400]; default 24.
    sd : {"spread", "mean"}, optional
        As :func:`fit`'s; default spread.
    threads : int, optional
        Worker threads, in [1, 1024]; default one per core.
    set : dict, optional
        Settings of ``robot`` to change (see :func:`robot`).

    Returns
    -------
    dict
        The content of ``compare.json``, and its tables as
        :class:`Table` columns: ``compare_reversals`` and
        ``compare_speeds``.
    """
    kw = {
        "reversals": _c.table("reversals", reversals, _native.REVERSAL_ROW),
        "speeds": _c.table("speeds", speeds, _native.SPEED_ROW),
        "speeds_robot": _c.path("speeds_robot", speeds_robot),
        "models": _c.texts("models", models),
        "geometry": _c.texts("geometry", geometry),
        "segments": _c.whole("segments", segments),
        "sd": _c.text("sd", sd),
        "threads": _c.threads(threads),
    }
    _c.robot(kw, robot, set)
    return _document(_call("compare", kw))


def discriminate(
    robot: RobotArg = None,
    reversals: Measurements = None,
    speeds: Measurements = None,
    speeds_robot: Optional[PathArg] = None,
    model: Optional[str] = None,
    segments: Optional[int] = None,
    geometry: Union[str, Sequence[str], None] = None,
    sets: Union[str, Sequence[Union[str, Sequence[str]]], None] = None,
    fluid: Union[str, Sequence[str], None] = None,
    wall_start_um: Optional[float] = None,
    speed_sd_um_s: Optional[Sequence[float]] = None,
    leave_one_out: Optional[bool] = None,
    sd: Optional[str] = None,
    threads: Optional[int] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
    progress: ProgressArg = None,
) -> Dict[str, Any]:
    """Which model explains the measurements, as ``twotail discriminate``:
    every variant (geometry x fluid x fitted set) fitted to the reversal
    frequencies alone, the speeds alone and jointly at each assumed speed
    sd, with chi2, dof, p, AIC, leave-one-out and the verdict on the groups
    measured without a reversal.

    Parameters
    ----------
    robot : dict, str or path, optional
        The robot of the reversal frequencies; default Figure 2a.
    reversals, speeds : as :func:`compare`'s, optional
        Default Figure 6 and Figure 5.
    speeds_robot : str or path, optional
        The robot of the speeds, a file or a shipped name; default figure5.
    model : {"steady", "nonlinear"}, optional
        Default steady (the time-domain model takes about 20 s a fit at 20
        segments, the steady one 0.06 s: give a few sets).
    segments : int, optional
        Segments per tail of the time-domain model, in [2, 400]; default 24.
    geometry : str or list of str, optional
        Hypotheses as :func:`fit`'s; default all three.
    sets : str or list, optional
        ``"all"`` (the default: the radius and every pair of the fittable
        parameters), ``"paper"``, ``"quick"``, or sets, each a string
        ``"radius_um+viscosity_pa_s"`` or a list of names.
    fluid : str or list of str, optional
        ``"unbounded"``, ``"near-wall"`` or both (the default).
    wall_start_um : float, optional
        Where the near-wall fits start, um above the wall; default 40.
    speed_sd_um_s : list of float, optional
        The speeds' sds of the joint fits; default 2, 5 and 10 um/s when
        the data's are assumed (the paper's), else the data's own.
    leave_one_out : bool, optional
        Refit without each observation in turn; default True.
    sd : {"spread", "mean"}, optional
        As :func:`fit`'s; default spread.
    threads : int, optional
        Worker threads, in [1, 1024]; default one per core.
    set : dict, optional
        Settings of ``robot`` to change (see :func:`robot`).
    progress : callable, bool or None, optional
        ``progress(done, total)`` as variants finish.

    Returns
    -------
    dict
        The content of ``discriminate.json``: ``variants`` (each with its
        ``fits``), ``best`` per data set, ``produced_by``.
    """
    if sets is not None and not isinstance(sets, str):
        sets = [s if isinstance(s, str) else "+".join(_c.text_list("sets", s) or []) for s in sets]
    kw = {
        "reversals": _c.table("reversals", reversals, _native.REVERSAL_ROW),
        "speeds": _c.table("speeds", speeds, _native.SPEED_ROW),
        "speeds_robot": _c.path("speeds_robot", speeds_robot),
        "model": _c.text("model", model),
        "segments": _c.whole("segments", segments),
        "geometry": _c.texts("geometry", geometry),
        "sets": _c.texts("sets", sets),
        "fluid": _c.texts("fluid", fluid),
        "wall_start_um": _c.real("wall_start_um", wall_start_um),
        "speed_sd_um_s": None if speed_sd_um_s is None else _c.number_list("speed_sd_um_s", speed_sd_um_s),
        "leave_one_out": _c.flag("leave_one_out", leave_one_out),
        "sd": _c.text("sd", sd),
        "threads": _c.threads(threads),
    }
    _c.robot(kw, robot, set)
    return _document(_call("discriminate", kw, progress))


def indent(
    curves: Union[PathArg, Sequence[PathArg]],
    tip: Optional[str] = None,
    tip_radius_um: Optional[float] = None,
    tip_modulus_pa: Optional[float] = None,
    tip_poisson: Optional[float] = None,
    sample_poisson: Optional[float] = None,
    epsilon: Optional[float] = None,
    fit_fraction: Optional[float] = None,
    robot: RobotArg = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """The tail modulus from nanoindentation curves (Oliver-Pharr, paper
    Eqs. 4-5), as ``twotail indent``.

    Parameters
    ----------
    curves : path or list of paths
        Curves: CSVs with columns ``depth_nm,load_un``.
    tip : {"sphere", "paraboloid", "berkovich"}, optional
        Tip shape; default sphere.
    tip_radius_um : float, optional
        Tip radius (um) of a sphere or paraboloid, in (0, 1e4]; default 25.
    tip_modulus_pa : float, optional
        Tip Young's modulus (Pa), > 0; default 1.141e12 (diamond).
    tip_poisson : float, optional
        Tip Poisson ratio, in (-1, 0.5]; default 0.07.
    sample_poisson : float, optional
        Sample Poisson ratio, in (-1, 0.5]; default 0.2.
    epsilon : float, optional
        Contact-depth geometry factor, in (0, 1]; default 0.75.
    fit_fraction : float, optional
        Fraction of the unloading fitted, from the top, in (0, 1]; default 0.8.
    robot : dict, str or path, optional
        The robot given the mean modulus; default Figure 2a.
    set : dict, optional
        Robot settings to change (not the modulus).

    Returns
    -------
    dict
        ``file`` (the curves' names) and the columns of the command's
        ``--out`` CSV as numpy arrays (``stiffness_n_m``,
        ``contact_depth_nm``, ..., ``youngs_modulus_pa``, ...), one entry
        per curve, and ``robot``, the robot with the mean modulus
        (``--robot-out``).
    """
    given = [curves] if isinstance(curves, (str, os.PathLike)) else list(curves)
    kw = {
        "curves": [_c.path("curves", p) for p in given],
        "tip": _c.text("tip", tip),
        "tip_radius_um": _c.real("tip_radius_um", tip_radius_um),
        "tip_modulus_pa": _c.real("tip_modulus_pa", tip_modulus_pa),
        "tip_poisson": _c.real("tip_poisson", tip_poisson),
        "sample_poisson": _c.real("sample_poisson", sample_poisson),
        "epsilon": _c.real("epsilon", epsilon),
        "fit_fraction": _c.real("fit_fraction", fit_fraction),
    }
    _c.robot(kw, robot, set)
    files = _call("indent", kw)
    out: Dict[str, Any] = {"file": files["file"]}
    out.update(files["indent.csv"])
    out["robot"] = files["robot.json"]
    return out


def design_reversal(
    target_hz: float,
    robot: RobotArg = None,
    geometry: Optional[str] = None,
    max_ratio: Optional[float] = None,
    model: Optional[str] = None,
    beam: Optional[str] = None,
    hydro: Optional[str] = None,
    segments: Optional[int] = None,
    threads: Optional[int] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
) -> Dict[str, Any]:
    """The length ratio that puts the reversal at a target frequency, with
    its sensitivities, as ``twotail design reversal``.

    Parameters
    ----------
    target_hz : float
        The target reversal frequency (Hz), in [1e-6, 1e6].
    robot : dict, str or path, optional
        The reference robot (its ratio is the one found); default Figure 2a.
    geometry : {"fixed-short", "fixed-long", "fixed-total"}, optional
        What stays fixed as the ratio changes; default fixed-short.
    max_ratio : float, optional
        The largest ratio searched, in (1.02, 100]; default 3.
    model, beam, hydro, segments, threads
        As :func:`sweep`'s.
    set : dict, optional
        Robot settings to change (not the ratio).

    Returns
    -------
    dict
        The content of ``design_reversal.json``, and its table as
        :class:`Table` columns under ``design_reversal`` (one row per
        design; empty when no ratio reverses at the target).
    """
    kw = {
        "target_hz": _c.real("target_hz", target_hz),
        "geometry": _c.text("geometry", geometry),
        "max_ratio": _c.real("max_ratio", max_ratio),
        "model": _c.text("model", model),
        "beam": _c.text("beam", beam),
        "hydro": _c.text("hydro", hydro),
        "segments": _c.whole("segments", segments),
        "threads": _c.threads(threads),
    }
    _c.robot(kw, robot, set)
    return _document(_call("design_reversal", kw))


def design_steer(
    ratio: GridArg = None,
    short_um: GridArg = None,
    keep: Optional[int] = None,
    robot: RobotArg = None,
    model: Optional[str] = None,
    beam: Optional[str] = None,
    hydro: Optional[str] = None,
    segments: Optional[int] = None,
    threads: Optional[int] = None,
    *,
    set: Optional[Mapping[str, Any]] = None,
    progress: ProgressArg = None,
) -> Dict[str, Any]:
    """Two robots steered independently by frequency alone, as ``twotail
    design steer``: the ratios and short tails that maximise the windows
    where they swim opposite ways.

    Parameters
    ----------
    ratio : sequence of float or str, optional
        Candidate ratios, each in (1, 100]: numbers or the command line's
        text (``START:STOP:COUNT``); default ``"1.1:3:20"``.
    short_um : sequence of float or str, optional
        Candidate short-tail lengths (um), each in (0, 1e4], as ``ratio``;
        default ``"100:400:16"``.
    keep : int, optional
        How many of the best pairs to report, in [1, 1000]; default 5.
    robot : dict, str or path, optional
        The reference robot (its head, radii, material, fluid and band are
        kept); default Figure 2a.
    model, beam, hydro, segments, threads, progress
        As :func:`sweep`'s.
    set : dict, optional
        Robot settings to change (not the ratio or the short tail).

    Returns
    -------
    dict
        The content of ``design_steering.json`` (``pairs``, ...), its
        table as :class:`Table` columns under ``design_steering``, and
        ``job``.
    """
    kw = {
        "ratio": _c.grid_text("ratio", ratio),
        "short_um": _c.grid_text("short_um", short_um),
        "keep": _c.whole("keep", keep),
        "model": _c.text("model", model),
        "beam": _c.text("beam", beam),
        "hydro": _c.text("hydro", hydro),
        "segments": _c.whole("segments", segments),
        "threads": _c.threads(threads),
    }
    _c.robot(kw, robot, set)
    return _job(_call("design_steer", kw, progress))


def merge(
    parts: Union[PathArg, Sequence[PathArg]],
    out: PathArg,
    plot: Optional[PathArg] = None,
    threads: Optional[int] = None,
    *,
    progress: ProgressArg = None,
) -> str:
    """Joins the parts folders of a sharded ``sweep``, ``reversal``,
    ``uncertainty`` or ``design steer`` into its output, byte for byte that
    of one unsharded run, as ``twotail merge``; refuses incomplete or
    mismatched sets.

    Parameters
    ----------
    parts : path or list of paths
        The parts folders (one shared folder, or one per shard).
    out : path
        The output: the sweep's or reversal search's CSV, or the
        uncertainty's or design's folder.
    plot : path, optional
        A merged sweep's picture (SVG or PNG); default none.
    threads : int, optional
        Worker threads of a sweep's reversal refinement, in [1, 1024];
        default one per core.
    progress : callable, bool or None, optional
        As :func:`sweep`'s (the refinement of a sweep's reversals).

    Returns
    -------
    str
        The lines the command prints (``wrote ...``).
    """
    given = [parts] if isinstance(parts, (str, os.PathLike)) else list(parts)
    kw = {
        "parts": [_c.path("parts", p) for p in given],
        "out": _c.path("out", out),
        "plot": _c.path("plot", plot),
        "threads": _c.threads(threads),
    }
    return _call("merge", kw, progress)


for _f in (fit, uncertainty, compare):
    _f.__doc__ = _f.__doc__.replace(  # type: ignore[union-attr]
        "{reversals}", _TABLE_DOC.format(order=",".join(_native.REVERSAL_ROW))
    ).replace("{speeds}", _TABLE_DOC.format(order=",".join(_native.SPEED_ROW)))
del _f
