"""Type stubs of twotail.plot (matplotlib pictures of the results)."""

from typing import Any, List, Mapping, Optional

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ._results import SweepResult

__all__ = ["compare", "design_steer", "field_map", "fit", "reversal", "strobe", "sweep", "uncertainty"]

COLOURS: List[str]
MEASURED: str
ABSENT: str

def sweep(result: SweepResult, reversals: Optional[Mapping[str, np.ndarray]] = None, paper: bool = False, ax: Optional[Axes] = None) -> Axes: ...

def reversal(table: Mapping[str, np.ndarray], ax: Optional[Axes] = None) -> Axes: ...

def compare(result: Mapping[str, Any]) -> Figure: ...

def fit(result: Mapping[str, Any], ax: Optional[Axes] = None) -> Axes: ...

def uncertainty(result: Mapping[str, Any], bins: int = 40) -> Figure: ...

def field_map(result: Mapping[str, np.ndarray], arrows: bool = True, ax: Optional[Axes] = None) -> Axes: ...

def strobe(result: Mapping[str, Any]) -> Figure: ...

def design_steer(result: Mapping[str, Any], rank: int = 1, ax: Optional[Axes] = None) -> Axes: ...
