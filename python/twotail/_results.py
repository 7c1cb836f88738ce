"""The results of tables and maps: dicts of numpy arrays (a CSV's columns,
in its order and units) that also give their grid and convert to pandas
and xarray when those are installed."""

from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np


class Table(Dict[str, np.ndarray]):
    """A table's columns, one numpy array per CSV column, in order.

    Attributes
    ----------
    manifest : dict or None
        The study's specification as run (a parts folder's
        ``manifest.json``), for a sweep or a reversal search.
    """

    manifest: Optional[Dict[str, Any]]

    def __init__(self, columns: Dict[str, np.ndarray], manifest: Optional[Dict[str, Any]] = None) -> None:
        super().__init__(columns)
        self.manifest = manifest

    def to_pandas(self) -> Any:
        """The columns as a ``pandas.DataFrame`` (needs pandas)."""
        import pandas

        return pandas.DataFrame(dict(self))


class SweepResult(Table):
    """A sweep over ratio x frequency: the flat columns of ``twotail
    sweep``'s CSV (one entry per point, the ratio varying slowest), and
    their grid.

    Attributes
    ----------
    ratio : numpy.ndarray
        The ratios of the grid, shape (n_ratio,).
    freq : numpy.ndarray
        The frequencies of the grid (Hz), shape (n_freq,).
    """

    ratio: np.ndarray
    freq: np.ndarray

    def __init__(self, columns: Dict[str, np.ndarray], manifest: Dict[str, Any]) -> None:
        super().__init__(columns, manifest)
        job = manifest["job"]
        self.ratio = np.asarray(job["ratios"], dtype=np.float64)
        self.freq = np.asarray(job["frequencies"], dtype=np.float64)

    def grid(self, name: str) -> np.ndarray:
        """The column ``name`` as a 2-D array of shape (n_ratio, n_freq):
        ``grid("velocity_um_s")[i, j]`` is at ``ratio[i]``, ``freq[j]``."""
        return self[name].reshape(len(self.ratio), len(self.freq))

    def to_xarray(self) -> Any:
        """The columns as an ``xarray.Dataset`` over the dimensions
        ``ratio`` and ``frequency_hz`` (needs xarray)."""
        import xarray

        dims = ("ratio", "frequency_hz")
        data = {n: (dims, self.grid(n)) for n in self if n not in dims}
        return xarray.Dataset(data, coords={"ratio": self.ratio, "frequency_hz": self.freq})
