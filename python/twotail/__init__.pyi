"""Type stubs of twotail (the package's functions, over its native part)."""

import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
from numpy.typing import ArrayLike

from ._results import SweepResult as SweepResult, Table as Table

__version__: str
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

PathArg = Union[str, os.PathLike[str]]
#: A robot: a robot file's dict, a path or a shipped robot's name; None the default.
RobotArg = Union[Mapping[str, Any], str, os.PathLike[str], None]
#: A grid: numbers, or the command line's text ("1:20:191"); None the default.
GridArg = Union[str, Sequence[float], ArrayLike, None]
#: A measurement table: a path, a dict of columns, rows, a structured array or a DataFrame.
Measurements = Union[str, os.PathLike[str], Mapping[str, Any], Sequence[Sequence[Optional[float]]], np.ndarray, Any, None]
#: A progress callback (done, total), True for a bar, False for none, None for the default.
ProgressArg = Union[Callable[[int, int], object], bool, None]

def default_robot() -> Dict[str, Any]: ...

def named_robot(name: str) -> Dict[str, Any]: ...

def robot_names() -> List[str]: ...

def load_robot(path: PathArg) -> Dict[str, Any]: ...

def robot(robot: RobotArg = None, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]: ...

def sweep(ratio: GridArg = None, freq: GridArg = None, robot: RobotArg = None, model: Optional[str] = None, beam: Optional[str] = None, hydro: Optional[str] = None, segments: Optional[int] = None, threads: Optional[int] = None, *, set: Optional[Mapping[str, Any]] = None, progress: ProgressArg = None) -> SweepResult: ...

def reversal(ratio: GridArg = None, freq: GridArg = None, robot: RobotArg = None, model: Optional[str] = None, beam: Optional[str] = None, hydro: Optional[str] = None, segments: Optional[int] = None, threads: Optional[int] = None, *, set: Optional[Mapping[str, Any]] = None, progress: ProgressArg = None) -> Table: ...

def run(job: Mapping[str, Any], threads: Optional[int] = None, *, progress: ProgressArg = None) -> Dict[str, Any]: ...

def simulate(freq: Optional[float] = None, robot: RobotArg = None, ratio: Optional[float] = None, schedule: Union[PathArg, ArrayLike, None] = None, periods: Optional[int] = None, segments: Optional[int] = None, rel_tol: Optional[float] = None, drive: Optional[str] = None, coils: Optional[PathArg] = None, layout: Optional[str] = None, winding: Optional[str] = None, *, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]: ...

def field(points_mm: ArrayLike, coils: Optional[PathArg] = None, time_s: Optional[float] = None, freq: Optional[float] = None, layout: Optional[str] = None, winding: Optional[str] = None, omega_z_rad: Optional[float] = None, imax_a: Optional[float] = None, swing_rad: Optional[float] = None, tolerance: Optional[float] = None) -> Tuple[np.ndarray, np.ndarray]: ...

def coils(layout: Optional[str] = None, omega_z_rad: Optional[float] = None, freq: Optional[float] = None, time_s: Optional[float] = None, imax_a: Optional[float] = None, swing_rad: Optional[float] = None) -> Dict[str, Any]: ...

def field_map(coils: Optional[PathArg] = None, layout: Optional[str] = None, winding: Optional[str] = None, plane: Optional[str] = None, extent_mm: Optional[float] = None, resolution: Optional[int] = None, omega_z_rad: Optional[float] = None, freq: Optional[float] = None, time_s: Optional[float] = None, imax_a: Optional[float] = None, swing_rad: Optional[float] = None) -> Dict[str, np.ndarray]: ...

def fit(robot: RobotArg = None, reversals: Measurements = None, speeds: Measurements = None, speeds_robot: RobotArg = None, fit: Union[str, Sequence[str], None] = None, bounds: Optional[Mapping[str, Tuple[float, float]]] = None, geometry: Union[str, Sequence[str], None] = None, sd: Optional[str] = None, model: Optional[str] = None, beam: Optional[str] = None, hydro: Optional[str] = None, segments: Optional[int] = None, leave_one_out: Optional[bool] = None, threads: Optional[int] = None, *, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]: ...

def uncertainty(vary: Union[str, Sequence[str], None] = None, groups: Measurements = None, robot: RobotArg = None, geometry: Optional[str] = None, samples: Optional[int] = None, seed: Optional[int] = None, speed_at: GridArg = None, bins: Optional[int] = None, model: Optional[str] = None, beam: Optional[str] = None, hydro: Optional[str] = None, segments: Optional[int] = None, threads: Optional[int] = None, *, set: Optional[Mapping[str, Any]] = None, progress: ProgressArg = None) -> Dict[str, Any]: ...

def compare(robot: RobotArg = None, reversals: Measurements = None, speeds: Measurements = None, speeds_robot: Optional[PathArg] = None, models: Union[str, Sequence[str], None] = None, geometry: Union[str, Sequence[str], None] = None, segments: Optional[int] = None, sd: Optional[str] = None, threads: Optional[int] = None, *, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]: ...

def discriminate(robot: RobotArg = None, reversals: Measurements = None, speeds: Measurements = None, speeds_robot: Optional[PathArg] = None, model: Optional[str] = None, segments: Optional[int] = None, geometry: Union[str, Sequence[str], None] = None, sets: Union[str, Sequence[Union[str, Sequence[str]]], None] = None, fluid: Union[str, Sequence[str], None] = None, wall_start_um: Optional[float] = None, speed_sd_um_s: Optional[Sequence[float]] = None, leave_one_out: Optional[bool] = None, sd: Optional[str] = None, threads: Optional[int] = None, *, set: Optional[Mapping[str, Any]] = None, progress: ProgressArg = None) -> Dict[str, Any]: ...

def indent(curves: Union[PathArg, Sequence[PathArg]], tip: Optional[str] = None, tip_radius_um: Optional[float] = None, tip_modulus_pa: Optional[float] = None, tip_poisson: Optional[float] = None, sample_poisson: Optional[float] = None, epsilon: Optional[float] = None, fit_fraction: Optional[float] = None, robot: RobotArg = None, *, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]: ...

def design_reversal(target_hz: float, robot: RobotArg = None, geometry: Optional[str] = None, max_ratio: Optional[float] = None, model: Optional[str] = None, beam: Optional[str] = None, hydro: Optional[str] = None, segments: Optional[int] = None, threads: Optional[int] = None, *, set: Optional[Mapping[str, Any]] = None) -> Dict[str, Any]: ...

def design_steer(ratio: GridArg = None, short_um: GridArg = None, keep: Optional[int] = None, robot: RobotArg = None, model: Optional[str] = None, beam: Optional[str] = None, hydro: Optional[str] = None, segments: Optional[int] = None, threads: Optional[int] = None, *, set: Optional[Mapping[str, Any]] = None, progress: ProgressArg = None) -> Dict[str, Any]: ...

def merge(parts: Union[PathArg, Sequence[PathArg]], out: PathArg, plot: Optional[PathArg] = None, threads: Optional[int] = None, *, progress: ProgressArg = None) -> str: ...
