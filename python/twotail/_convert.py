"""Python values into the kinds the native module takes, and its results
into Python values: the package's one conversion layer.

Nothing here computes, defaults or checks a range: the library does (its
messages name the argument). What is refused here is a value of the wrong
kind (a bool or a string where a number is expected: ``TypeError``) or an
integer that no whole-number setting could hold (``ValueError``).
"""

from __future__ import annotations

import json
import math
import numbers
import operator
import os
import sys
from typing import Any, Callable, Mapping, Optional

import numpy as np

from . import _native

#: The largest unsigned integer the library takes (64 bits).
_U64_MAX = 2**64 - 1


def real(name: str, value: Any) -> Optional[float]:
    """A real number (a float, an int, a numpy scalar) as a float."""
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name}: expected a number, not {type(value).__name__} {value!r}")
    return float(value)


def whole(name: str, value: Any, expected: str = "a whole number >= 0") -> Optional[int]:
    """A whole number as an int; ``ValueError`` if no 64-bit setting holds it."""
    if value is None:
        return None
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name}: expected a whole number, not {type(value).__name__} {value!r}")
    value = int(value)
    if not 0 <= value <= _U64_MAX:
        raise ValueError(f"{name} = {value} is out of range: expected {expected}")
    return value


def threads(value: Any) -> Optional[int]:
    """``threads=``: ``None`` (one per core) or a whole number."""
    return whole("threads", value, f"a whole number in [1, {_native.MAX_THREADS}]")


def flag(name: str, value: Any) -> Optional[bool]:
    """A boolean (``True``, ``False``, a numpy bool)."""
    if value is None:
        return None
    if not isinstance(value, (bool, np.bool_)):
        raise TypeError(f"{name}: expected True or False, not {type(value).__name__} {value!r}")
    return bool(value)


def text(name: str, value: Any) -> Optional[str]:
    """A string (a choice's name, a list as the command line writes it)."""
    if value is None or isinstance(value, str):
        return value
    raise TypeError(f"{name}: expected a string, not {type(value).__name__} {value!r}")


def path(name: str, value: Any) -> Optional[str]:
    """A path (a string or an ``os.PathLike``)."""
    if value is None:
        return None
    if isinstance(value, (str, os.PathLike)):
        return os.fspath(value)
    raise TypeError(f"{name}: expected a path, not {type(value).__name__} {value!r}")


def texts(name: str, value: Any) -> Optional[str]:
    """A list of names (a string, or strings) as the command line's
    comma-separated text."""
    items = text_list(name, value)
    return None if items is None else ",".join(items)


def text_list(name: str, value: Any) -> Optional[list]:
    """Strings (one string, or a sequence of them) as a list."""
    if value is None or isinstance(value, str):
        return None if value is None else [value]
    if not isinstance(value, (list, tuple)):
        raise TypeError(f"{name}: expected a string or a list of strings, not {type(value).__name__} {value!r}")
    return [text(name, v) for v in value]


def number_list(name: str, value: Any) -> list:
    """Numbers (a list, a tuple, a one-dimensional array, one number) as
    a list of floats, refusing booleans and strings."""
    array = np.asarray(value)
    if array.dtype.kind not in "iuf" or array.dtype == np.bool_:
        if array.dtype.kind == "O":
            return [real(name, v) for v in array.ravel().tolist()]
        raise TypeError(f"{name}: expected numbers, not {array.dtype} values ({value!r})")
    if array.ndim > 1:
        raise ValueError(f"{name}: expected a one-dimensional sequence of numbers")
    return array.astype(np.float64).ravel().tolist()


def grid(name: str, value: Any) -> Any:
    """A grid: ``None``, the command line's text (``"1:20:191"``) or numbers."""
    if value is None or isinstance(value, str):
        return value
    return number_list(name, value)


def grid_text(name: str, value: Any) -> Optional[str]:
    """A grid as the command line's text (numbers written exactly), or
    None (the library's default)."""
    if value is None or isinstance(value, str):
        return value
    return ",".join(repr(v) for v in number_list(name, value))


def rows(name: str, value: Any, width: int) -> list:
    """Rows of ``width`` numbers (an (n, width) array or nested lists)."""
    array = np.asarray(value)
    if array.dtype.kind not in "iuf" or array.dtype == np.bool_:
        raise TypeError(f"{name}: expected numbers, not {array.dtype} values")
    if array.ndim != 2 or array.shape[1] != width:
        raise ValueError(f"{name}: expected an (n, {width}) array, not one of shape {array.shape}")
    return array.astype(np.float64).tolist()


def settings(value: Optional[Mapping[str, Any]]) -> list:
    """``set={"tails.radius_um": 2.5}`` as the library's ``NAME=VALUE``
    texts: a number as written exactly, ``None`` as ``none``, a pair (the
    drive's band) as ``LOW,HIGH``."""
    if value is None:
        return []
    if not isinstance(value, Mapping):
        raise TypeError(f"set: expected a dict {{name: value}}, not {type(value).__name__}")
    out = []
    for key, item in value.items():
        text("set", key)
        if item is None:
            out.append(f"{key}=none")
        elif isinstance(item, str):
            out.append(f"{key}={item}")
        elif isinstance(item, numbers.Real) and not isinstance(item, (bool, np.bool_)):
            out.append(f"{key}={float(item)!r}" if not isinstance(item, numbers.Integral) else f"{key}={int(item)}")
        elif isinstance(item, (bool, np.bool_)):
            raise TypeError(f"set[{key!r}]: expected a number or a string, not {item!r}")
        else:
            out.append(f"{key}=" + ",".join(repr(v) for v in number_list(f"set[{key!r}]", item)))
    return out


def robot_json(name: str, robot: Any) -> Optional[str]:
    """A robot dict's JSON text (numpy values as their values); NaN and
    infinities refused: no robot takes them."""
    if not isinstance(robot, Mapping):
        return None
    try:
        return json.dumps(robot, allow_nan=False, default=operator.methodcaller("tolist"))
    except ValueError as e:
        raise ValueError(f"{name}: {e}: a robot or job takes finite numbers only (a NaN or an infinity is there)") from None


def robot(kw: dict, robot: Any, set: Any, name: str = "robot") -> None:
    """Puts ``robot=`` (None, a dict, a path, a shipped name) and ``set=``
    into the call's keywords."""
    if robot is not None and not isinstance(robot, (Mapping, str, os.PathLike)):
        raise TypeError(f"{name}: expected None, a dict (a robot file's content), a path or a shipped robot's name")
    text_ = robot_json(name, robot)
    if text_ is not None:
        kw[f"{name}_json"] = text_
    elif isinstance(robot, (str, os.PathLike)):
        kw[name] = os.fspath(robot)
    if set is not None:
        kw["set"] = settings(set)


def _cell(name: str, value: Any) -> Optional[float]:
    """One cell of a measurement table: a number, or ``None`` / NaN for an
    empty cell."""
    if value is None:
        return None
    number = real(name, value)
    return None if number is None or math.isnan(number) else number


def _column(name: str, values: Any) -> list:
    """A column of a measurement table as floats and ``None``s."""
    if isinstance(values, (str, bytes)):
        raise TypeError(f"{name}: expected a column of numbers, not a string")
    array = np.asarray(values)
    if array.ndim != 1:
        raise ValueError(f"{name}: expected a column of numbers (one dimension), not shape {array.shape}")
    if array.dtype.kind in "iuf" and array.dtype != np.bool_:
        return [None if math.isnan(v) else v for v in array.astype(np.float64).tolist()]
    return [_cell(name, v) for v in array.tolist()]


def table(name: str, value: Any, order: list) -> Any:
    """A measurement table as the native module takes it: a path as given,
    or ``{column: [number or None]}`` from a dict of columns, a pandas
    DataFrame, a numpy structured array or a sequence of rows (their cells
    in the order of the shipped file, ``order``)."""
    if value is None or isinstance(value, (str, os.PathLike)):
        return path(name, value)
    if isinstance(value, np.ndarray) and value.dtype.names:
        value = {n: value[n] for n in value.dtype.names}
    elif hasattr(value, "columns") and hasattr(value, "to_numpy"):
        value = {str(c): value[c].to_numpy() for c in value.columns}
    if isinstance(value, Mapping):
        return {text(name, k): _column(f"{name}[{k!r}]", v) for k, v in value.items()}
    given = [list(r) for r in value]
    widths = {len(r) for r in given}
    if len(widths) > 1 or (widths and not 1 <= widths.pop() <= len(order)):
        raise ValueError(f"{name}: rows of one length each, of the columns {','.join(order)} in that order")
    width = len(given[0]) if given else 0
    return {c: [_cell(f"{name}[{c!r}]", r[i]) for r in given] for i, c in enumerate(order[:width])}


def progress(value: Any) -> Optional[Callable[[int, int], Any]]:
    """``progress=``: a callable ``(done, total)``, ``False`` for none, or
    ``None``: a tqdm bar in a Jupyter notebook when tqdm is installed,
    nothing elsewhere."""
    if value is False:
        return None
    if value is not None and value is not True:
        if not callable(value):
            raise TypeError(f"progress: expected a callable (done, total), True, False or None, not {value!r}")
        return value
    if value is None and not _in_notebook():
        return None
    try:
        from tqdm.auto import tqdm  # type: ignore[import-untyped, import-not-found, unused-ignore]
    except ImportError:
        return None
    return _Bar(tqdm)


def _in_notebook() -> bool:
    """True in a Jupyter kernel (where a bar is drawn as a widget). IPython
    is not imported here: a kernel has it already, and importing it at
    every call would cost a quarter of a second."""
    ipython = sys.modules.get("IPython")
    shell = getattr(ipython, "get_ipython", lambda: None)()
    return type(shell).__name__ == "ZMQInteractiveShell"


class _Bar:
    """A tqdm bar fed by the library's counts."""

    def __init__(self, tqdm: Any) -> None:
        self._tqdm, self._bar = tqdm, None

    def __call__(self, done: int, total: int) -> None:
        if self._bar is None:
            self._bar = self._tqdm(total=total, unit="unit", leave=False)
        self._bar.total = total
        self._bar.update(done - self._bar.n)
        if done >= total:
            self.close()

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()
            self._bar = None
