"""Type stubs of the native part of twotail (use the package itself)."""

from typing import Any, Dict, List

__all__ = ["__version__", "MAX_THREADS", "REVERSAL_ROW", "SPEED_ROW", "study"]

__version__: str
MAX_THREADS: int
REVERSAL_ROW: List[str]
SPEED_ROW: List[str]

def study(name: str, kw: Dict[str, Any]) -> Any: ...
