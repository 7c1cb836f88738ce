"""Type stubs of twotail's table and sweep results."""

from typing import Any, Dict, Optional

import numpy as np

class Table(Dict[str, np.ndarray]):
    manifest: Optional[Dict[str, Any]]
    def __init__(self, columns: Dict[str, np.ndarray], manifest: Optional[Dict[str, Any]] = None) -> None: ...
    def to_pandas(self) -> Any: ...

class SweepResult(Table):
    ratio: np.ndarray
    freq: np.ndarray
    def __init__(self, columns: Dict[str, np.ndarray], manifest: Dict[str, Any]) -> None: ...
    def grid(self, name: str) -> np.ndarray: ...
    def to_xarray(self) -> Any: ...
