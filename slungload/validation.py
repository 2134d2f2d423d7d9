"""Checks of user input: numbers, vectors, arrays and names, in one place.

Every checker of the package calls these. Each raises the error class its caller names
(``ValueError`` by default; :class:`~slungload.params.ParamError`,
``TrajectoryError``, ``GainError``, ... are subclasses of it) with one line that names the
field, what was received and what is allowed, for example
``cable_length = 0.0: must be > 0 (m)`` or ``q: expected shape (8,), got (7,)``.

A number is a real number: an ``int``, a ``float`` or a numpy integer or floating scalar
(or a 0-d array of one). Booleans, strings and ``None`` are not numbers.
"""

from __future__ import annotations

import importlib
import math
import numbers
import re
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

__all__ = [
    "show",
    "is_number",
    "real",
    "positive",
    "nonnegative",
    "in_range",
    "integer",
    "as_vector",
    "array",
    "choice",
    "is_sequence",
    "name_key",
    "lookup",
    "load_classes",
    "MissingExtra",
    "require",
    "InputWarning",
]


class InputWarning(UserWarning):
    """Input that is accepted but is likely not what was meant (an angle in radians
    beyond a full turn, a wind on a load with no drag); the message names the field.
    ``slungload`` prints it as one line, ``slungload: warning: ...``."""


def show(value: Any, limit: int = 80) -> str:
    """A one-line repr of a value for an error message, at most ``limit`` characters.

    Parameters
    ----------
    value : object
        Anything; numpy arrays are shown as lists and numpy scalars as Python numbers
        (``-1.0``, not ``np.float64(-1.0)``).
    limit : int
        Largest length of the text.

    Returns
    -------
    str
        The repr, whitespace collapsed, cut with ``...`` if longer than ``limit``.
    """
    text = repr(value.tolist()) if isinstance(value, np.ndarray | np.generic) else repr(value)
    text = " ".join(text.split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def is_number(value: Any) -> bool:
    """True for a real number (not a boolean, a string or None).

    Parameters
    ----------
    value : object
        What to test.

    Returns
    -------
    bool
        Whether ``value`` is an int, a float, a numpy real scalar or a 0-d real array.
    """
    if isinstance(value, bool | np.bool_):
        return False
    if isinstance(value, numbers.Real):
        return True
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in "iuf"


def _unit(unit: str) -> str:
    return f" ({unit})" if unit else ""


def real(name: str, value: Any, unit: str = "", *, error: type[ValueError] = ValueError
         ) -> float:
    """A finite real number, as a float.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : object
        The value to check.
    unit : str
        Its unit, for the message (e.g. ``"m"``); empty for none.
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        (of class ``error``) if ``value`` is not a number or not finite.
    """
    if not is_number(value):
        raise error(f"{name} = {show(value)}: must be a real number{_unit(unit)}")
    try:
        v = float(value)
    except OverflowError:  # an int beyond the float range (TOML and Python allow them)
        raise error(f"{name} = {show(value)}: too large for a float (|x| < 1.8e308)"
                    f"{_unit(unit)}") from None
    if not math.isfinite(v):
        raise error(f"{name} = {show(value)}: must be a finite number{_unit(unit)}")
    return v


def positive(name: str, value: Any, unit: str = "", *, error: type[ValueError] = ValueError
             ) -> float:
    """A finite number > 0, as a float.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : object
        The value to check.
    unit : str
        Its unit, for the message; empty for none.
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        (of class ``error``) if ``value`` is not a finite number > 0.
    """
    v = real(name, value, unit, error=error)
    if v <= 0.0:
        raise error(f"{name} = {show(value)}: must be > 0{_unit(unit)}")
    return v


def nonnegative(name: str, value: Any, unit: str = "", *,
                error: type[ValueError] = ValueError) -> float:
    """A finite number >= 0, as a float.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : object
        The value to check.
    unit : str
        Its unit, for the message; empty for none.
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        (of class ``error``) if ``value`` is not a finite number >= 0.
    """
    v = real(name, value, unit, error=error)
    if v < 0.0:
        raise error(f"{name} = {show(value)}: must be >= 0{_unit(unit)}")
    return v


def in_range(name: str, value: Any, low: float, high: float, unit: str = "", *,
             low_open: bool = False, high_open: bool = False,
             error: type[ValueError] = ValueError) -> float:
    """A finite number in an interval, as a float.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : object
        The value to check.
    low, high : float
        The interval's ends (same unit as ``value``).
    unit : str
        Its unit, for the message; empty for none.
    low_open, high_open : bool
        Whether each end is excluded.
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    float
        ``float(value)``.

    Raises
    ------
    ValueError
        (of class ``error``) if ``value`` is not a number in the interval.
    """
    v = real(name, value, unit, error=error)
    ok_low = v > low if low_open else v >= low
    ok_high = v < high if high_open else v <= high
    if not (ok_low and ok_high):
        interval = f"{'(' if low_open else '['}{low:.10g}, {high:.10g}{')' if high_open else ']'}"
        raise error(f"{name} = {show(value)}: must be in {interval}{_unit(unit)}")
    return v


def integer(name: str, value: Any, minimum: int | None = None, *,
            error: type[ValueError] = ValueError) -> int:
    """An integer (not a boolean), optionally at least ``minimum``.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : object
        The value to check: an int or a numpy integer.
    minimum : int, optional
        Smallest value allowed.
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    int
        ``int(value)``.

    Raises
    ------
    ValueError
        (of class ``error``) if ``value`` is not an integer or is below ``minimum``.
    """
    ok = isinstance(value, int | np.integer) and not isinstance(value, bool | np.bool_)
    if not ok or (minimum is not None and value < minimum):
        bound = "" if minimum is None else f" >= {minimum}"
        raise error(f"{name} = {show(value)}: must be an integer{bound}")
    return int(value)


def as_vector(name: str, value: object, size: int, *,
              error: type[ValueError] = ValueError) -> np.ndarray:
    """Convert ``value`` to a finite float64 vector of length ``size``, or raise.

    Parameters
    ----------
    name : str
        Argument name used in the error message.
    value : array_like
        Real numbers: a numpy array, a list or a tuple of ints and floats (booleans and
        strings are refused).
    size : int
        Required length.
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    ndarray, shape (size,)
        A contiguous float64 array (a copy unless ``value`` already was one).

    Raises
    ------
    ValueError
        If ``value`` is not numeric, not real, not of shape ``(size,)`` or not finite.
    """
    if isinstance(value, list | tuple) and not _leaves_are_numbers(value):
        raise error(f"{name}: expected {size} real numbers, got {show(value)}")
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError, OverflowError):  # ragged sequences, huge ints
        raise error(f"{name}: expected {size} real numbers, got {show(value)}") from None
    if arr.dtype.kind not in "iuf":
        raise error(f"{name}: expected real numbers, got an array of dtype {arr.dtype} "
                    f"({show(value, 60)})")
    if arr.shape != (size,):
        raise error(f"{name}: expected shape ({size},), got {arr.shape}")
    arr = np.ascontiguousarray(arr, dtype=np.float64)
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise error(
            f"{name}: contains NaN or inf at index {int(bad[0])} (value {arr[bad[0]]}); "
            "all entries must be finite"
        )
    return arr


def array(name: str, value: Any, shape: tuple[int | None, ...], what: str, *,
          error: type[ValueError] = ValueError) -> np.ndarray:
    """A finite float array of a given shape.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : array_like
        Numbers, nested as ``shape`` says.
    shape : tuple of int or None
        Required shape; None on an axis allows any length >= 1 there.
    what : str
        What is allowed, in words, for the message (e.g. ``"three numbers [x, y, z] (m)"``).
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    ndarray
        A new float64 array.

    Raises
    ------
    ValueError
        (of class ``error``) if ``value`` is not numbers of that shape, all finite.
    """
    if isinstance(value, np.ndarray):
        ok = value.dtype.kind in "iuf"
    else:
        ok = _all_numbers(value, len(shape))
    if not ok:
        raise error(f"{name} = {show(value)}: must be {what}")
    try:
        a = np.array(value, dtype=float)
    except (TypeError, ValueError, OverflowError):  # ragged nesting, huge ints
        raise error(f"{name} = {show(value)}: must be {what}") from None
    ok = a.ndim == len(shape) and all(
        (n is None and m >= 1) or m == n for m, n in zip(a.shape, shape, strict=False)
    )
    if not ok:
        raise error(f"{name} = {show(value)}: must be {what}, got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise error(f"{name} = {show(value)}: must contain only finite numbers")
    return a


def name_key(text: str) -> str:
    """The form in which names are compared: lower case, spaces and hyphens as ``_``.

    ``"2-hump EI"``, ``"2_hump_ei"`` and ``" 2-hump-ei "`` all give ``"2_hump_ei"``;
    ``"Line-Curve-Line"`` gives ``"line_curve_line"``. Every registry of names
    (scenarios, trajectories, controllers, models, shapers) looks names up this way.

    Parameters
    ----------
    text : str
        A name as a user typed it.

    Returns
    -------
    str
        Stripped, lower case, each run of spaces, hyphens and underscores one ``_``.
    """
    return re.sub(r"[\s_\-]+", "_", text.strip().lower())


def lookup(name: str, value: Any, table: Iterable[str], *,
           error: type[ValueError] = ValueError) -> str:
    """The entry of ``table`` that ``value`` names, compared by :func:`name_key`.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : object
        The name given.
    table : iterable of str
        The names allowed (their canonical spelling, listed in the message).
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    str
        The canonical name from ``table``.

    Raises
    ------
    ValueError
        (of class ``error``) if ``value`` is not a string naming an entry of ``table``.
    """
    names = tuple(table)
    if isinstance(value, str):
        keys = {name_key(n): n for n in names}
        key = name_key(value)
        if key in keys:
            return keys[key]
    raise error(f"{name} = {show(value)}: allowed are " + ", ".join(names))


def is_sequence(value: Any) -> bool:
    """True for a list, a tuple or a 1-d numpy array (not a string or a mapping).

    Parameters
    ----------
    value : object
        What to test.

    Returns
    -------
    bool
        Whether ``value`` is a sequence of items that may be numbers.
    """
    if isinstance(value, np.ndarray):
        return value.ndim == 1
    return isinstance(value, list | tuple)


def _all_numbers(value: Any, depth: int) -> bool:
    """Whether ``value`` is nested sequences ``depth`` deep with numbers at the bottom."""
    if depth == 0:
        return is_number(value)
    if isinstance(value, str | bytes | Mapping) or not isinstance(value, Iterable):
        return False
    return all(_all_numbers(v, depth - 1) for v in value)


def _leaves_are_numbers(value: Any, depth: int = 8) -> bool:
    """Whether nested lists and tuples (any shape, at most ``depth`` deep) hold only numbers."""
    if isinstance(value, list | tuple):
        return depth > 0 and all(_leaves_are_numbers(v, depth - 1) for v in value)
    return is_number(value) or (isinstance(value, np.ndarray) and value.dtype.kind in "iuf")


def choice(name: str, value: Any, allowed: Iterable[str], *,
           error: type[ValueError] = ValueError) -> str:
    """One of a set of names.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : object
        The value to check.
    allowed : iterable of str
        The names accepted, in the order the message lists them.
    error : type
        The ``ValueError`` subclass to raise.

    Returns
    -------
    str
        ``value``.

    Raises
    ------
    ValueError
        (of class ``error``) if ``value`` is not one of ``allowed``.
    """
    names = tuple(allowed)
    if not isinstance(value, str) or value not in names:
        raise error(f"{name} = {show(value)}: allowed are " + ", ".join(names))
    return value


def load_classes(table: Mapping[str, str]) -> dict[str, type]:
    """Resolve a registry's ``name -> "package.module:Class"`` table into classes.

    Each class must carry its registry name as its ``name`` attribute (results and files
    are labelled by it).

    Parameters
    ----------
    table : mapping of str to str
        Registry names and where each class lives.

    Returns
    -------
    dict of str to type
        The same names, in the same order, to the imported classes.

    Raises
    ------
    ValueError
        If an entry is not ``"module:Class"``, names no such class, or the class's
        ``name`` differs from its key. (An error raised inside the module while it is
        imported propagates as it is.)
    """
    out: dict[str, type] = {}
    for name, where in table.items():
        module, _, attr = where.partition(":")
        if not module or not attr:
            raise ValueError(f"registry entry {name!r} = {where!r}: expected "
                             "'package.module:Class'")
        mod = importlib.import_module(module)
        if not hasattr(mod, attr):
            raise ValueError(f"registry entry {name!r} = {where!r}: module {module!r} has no "
                             f"{attr!r}")
        cls = getattr(mod, attr)
        if getattr(cls, "name", name) != name:
            raise ValueError(f"registry entry {name!r} = {where!r}: the class's name is "
                             f"{cls.name!r}; make its name attribute {name!r}")
        out[name] = cls
    return out


class MissingExtra(ImportError):
    """An optional dependency is not installed; the message says which extra brings it."""


def require(module: str, extra: str, what: str) -> Any:
    """Import an optional dependency, or say in one line how to install it.

    Parameters
    ----------
    module : str
        The module to import (``"pyarrow"``, ``"dask.distributed"``, ...).
    extra : str
        The package's extra that installs it (``pip install "slungload[EXTRA]"``).
    what : str
        What needs it, for the message.

    Returns
    -------
    module
        The imported module.

    Raises
    ------
    MissingExtra
        If it cannot be imported.
    """
    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise MissingExtra(f"{what} needs {module.partition('.')[0]}, which is not installed "
                           f"({exc}); install it with: pip install \"slungload[{extra}]\""
                           ) from None
