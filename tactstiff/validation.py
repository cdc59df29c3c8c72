"""Input checks shared by the public numeric functions.

Each check converts its argument to a float array and raises ``ValueError`` naming the
argument and its valid range, so the CLI can print the message as one line.
"""

from __future__ import annotations

import numpy as np


def show(value) -> str:
    """A short one-line description of ``value`` for an error message."""
    if isinstance(value, np.ndarray) and value.size > 4:
        return f"an array of shape {value.shape}"
    if isinstance(value, (list, tuple)) and len(value) > 4:
        return f"a {type(value).__name__} of length {len(value)}"
    text = " ".join(repr(value).split())
    return text if len(text) <= 60 else text[:57] + "..."


def as_real(name: str, value, *, allow_inf: bool = False) -> np.ndarray:
    """Return ``value`` as a float array; reject NaN (and infinity unless allowed)."""
    if isinstance(value, (str, bytes)) or value is None:
        raise ValueError(f"{name} must be a real number (got {show(value)})")
    if isinstance(value, np.ma.MaskedArray):
        raise ValueError(
            f"{name} must be a plain array, not a masked array (its mask would be lost)"
        )
    try:
        raw = np.asarray(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number (got {show(value)})") from None
    if raw.dtype.kind not in "biuf":  # complex, datetime, timedelta, object, text
        kinds = {"c": "a complex number", "M": "a date", "m": "a time span"}
        got = kinds.get(raw.dtype.kind)
        if got is not None or raw.dtype.kind in "US":
            raise ValueError(f"{name} must be a real number (got {got or 'text'}: {show(value)})")
    try:
        arr = np.asarray(raw, dtype=float)
    except OverflowError:  # a Python int beyond float range
        raise ValueError(
            f"{name} must be a real number within float range (+-1.8e308; got {show(value)})"
        ) from None
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number (got {show(value)})") from None
    if np.isnan(arr).any():
        raise ValueError(f"{name} must not be NaN")
    if not allow_inf and np.isinf(arr).any():
        raise ValueError(f"{name} must be finite")
    return arr


MAX_LENGTH = 1e6
"""Largest length accepted, in the caller's unit (a million metres or millimetres is no hand)."""

MIN_LENGTH = 1e-12
"""Smallest positive length accepted (below it, squares and ratios underflow)."""


def length(name: str, value, *, allow_zero: bool = False) -> np.ndarray:
    """Check a length: finite, in ``[MIN_LENGTH, MAX_LENGTH]`` (``[0, MAX_LENGTH]`` where
    ``allow_zero``: a length that is only added, such as a clearance, may be tiny)."""
    arr = as_real(name, value)
    ok = (arr >= (0.0 if allow_zero else MIN_LENGTH)) & (arr <= MAX_LENGTH)
    if not ok.all():
        low = "0" if allow_zero else f"{MIN_LENGTH:g}"
        raise ValueError(
            f"{name} must be a length in [{low}, {MAX_LENGTH:g}] (got {_describe(arr, ~ok)})"
        )
    return arr


def bounded(name: str, value, limit: float, unit: str = "") -> np.ndarray:
    """Check ``|value| <= limit`` (finite); ``unit`` is named in the message."""
    arr = as_real(name, value)
    bad = np.abs(arr) > limit
    if bad.any():
        u = f" {unit}" if unit else ""
        raise ValueError(
            f"{name} must lie in [-{limit:g}, {limit:g}]{u} (got {_describe(arr, bad)})"
        )
    return arr


def flag(name: str, value) -> bool:
    """Check that ``value`` is a bool (``True``/``False``, numpy's included)."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False (got {show(value)})")
    return bool(value)


def real_sequence(
    name: str, value, low: float, high: float, *, max_len: int = 100, allow_inf: bool = False
) -> tuple[float, ...]:
    """A non-empty 1-d sequence of reals in ``[low, high]`` (``inf`` where allowed)."""
    arr = as_real(name, value, allow_inf=allow_inf)
    if arr.ndim != 1 or not 1 <= arr.size <= max_len:
        raise ValueError(
            f"{name} must be a sequence of 1 to {max_len} numbers (got shape {arr.shape})"
        )
    finite = arr[np.isfinite(arr)]
    bad = (finite < low) | (finite > high)
    if bad.any() or (allow_inf and (arr == -np.inf).any()):
        shown = finite[bad][0] if bad.any() else -np.inf
        raise ValueError(
            f"{name} entries must lie in [{low:g}, {high:g}]"
            + (" or be inf" if allow_inf else "")
            + f" (got {shown:g})"
        )
    return tuple(float(x) for x in arr)


def instance(name: str, value, cls: type, made_by: str = "") -> object:
    """Return ``value`` if it is a ``cls``, else a ``TypeError`` naming the argument."""
    if not isinstance(value, cls):
        source = f" from {made_by}" if made_by else ""
        raise TypeError(f"{name} must be a {cls.__name__}{source} (got {show(value)})")
    return value


def scalar_in(name: str, value, low: float, high: float) -> float:
    """A single finite number in ``[low, high]``, as a Python float."""
    return float(in_closed_interval(name, scalar(name, value), low, high))


def scalar(name: str, value, *, allow_inf: bool = False) -> float:
    """Return ``value`` as a Python float; refuse arrays, NaN (and infinity unless allowed)."""
    arr = as_real(name, value, allow_inf=allow_inf)
    if arr.ndim:
        raise ValueError(f"{name} must be a single number (got shape {arr.shape})")
    return float(arr)


def _describe(arr: np.ndarray, bad: np.ndarray) -> str:
    return f"{arr[bad].flat[0]:g}" if arr.ndim else f"{float(arr):g}"


def nonnegative(name: str, value, *, allow_inf: bool = False) -> np.ndarray:
    """Check ``value >= 0``."""
    arr = as_real(name, value, allow_inf=allow_inf)
    bad = arr < 0
    if bad.any():
        raise ValueError(f"{name} must be >= 0 (got {_describe(arr, bad)})")
    return arr


def positive(name: str, value, *, allow_inf: bool = False) -> np.ndarray:
    """Check ``value > 0``."""
    arr = as_real(name, value, allow_inf=allow_inf)
    bad = arr <= 0
    if bad.any():
        raise ValueError(f"{name} must be > 0 (got {_describe(arr, bad)})")
    return arr


def in_open_interval(name: str, value, low: float, high: float) -> np.ndarray:
    """Check ``low < value < high``."""
    arr = as_real(name, value)
    bad = (arr <= low) | (arr >= high)
    if bad.any():
        raise ValueError(
            f"{name} must lie strictly between {low:g} and {high:g} (got {_describe(arr, bad)})"
        )
    return arr


def in_closed_interval(name: str, value, low: float, high: float, *, why: str = "") -> np.ndarray:
    """Check ``low <= value <= high`` (``why``: the reason for the range, shown with it)."""
    arr = as_real(name, value)
    bad = (arr < low) | (arr > high)
    if bad.any():
        reason = f", {why}" if why else ""
        raise ValueError(
            f"{name} must lie in [{low:g}, {high:g}]{reason} (got {_describe(arr, bad)})"
        )
    return arr


def scalar_or_array(x: np.ndarray) -> float | np.ndarray:
    """Return a Python float for 0-d results, the array otherwise."""
    return float(x) if np.ndim(x) == 0 else x


def one_of(name: str, value, allowed) -> str:
    """Check that ``value`` is one of ``allowed`` (strings); return it."""
    allowed = tuple(allowed)
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(
            f"{name} must be one of {', '.join(map(str, allowed))} (got {show(value)})"
        )
    return value


def integer(name: str, value, low: int, high: int, *, why: str = "") -> int:
    """Check that ``value`` is an integer (a float only if integral) in ``[low, high]``."""
    reason = f" ({why})" if why else ""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer, float, np.floating)):
        raise ValueError(
            f"{name} must be an integer in [{low}, {high}]{reason} (got {show(value)})"
        )
    if isinstance(value, (float, np.floating)) and not (
        np.isfinite(value) and float(value).is_integer()
    ):
        raise ValueError(
            f"{name} must be an integer in [{low}, {high}]{reason} (got {show(value)})"
        )
    if not low <= int(value) <= high:
        raise ValueError(
            f"{name} must be an integer in [{low}, {high}]{reason} (got {show(value)})"
        )
    return int(value)


MAX_BROADCAST_ELEMENTS = 10**7
"""Most values the arguments of one call may broadcast to (80 MB per float array, and the
computation holds several: memory)."""


def broadcast(**named) -> tuple[np.ndarray, ...]:
    """Broadcast the named arrays together; a mismatch names both arguments and their shapes.

    Examples
    --------
    >>> broadcast(mu=[1.0, 2.0], width=[1.0, 2.0, 3.0])
    Traceback (most recent call last):
    ...
    ValueError: mu (shape (2,)) and width (shape (3,)) do not broadcast together
    """
    arrays = {k: np.asarray(a) for k, a in named.items()}
    try:
        out = tuple(np.broadcast_arrays(*arrays.values()))
    except ValueError:
        pass
    else:
        size = out[0].size if out else 0
        if size > MAX_BROADCAST_ELEMENTS:
            shapes = " and ".join(f"{k} (shape {a.shape})" for k, a in arrays.items())
            raise ValueError(
                f"{shapes} broadcast to {out[0].shape}, {size:.3g} values: at most "
                f"{MAX_BROADCAST_ELEMENTS:.0e} (memory)"
            )
        return out
    names = list(arrays)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            try:
                np.broadcast_shapes(arrays[a].shape, arrays[b].shape)
            except ValueError:
                raise ValueError(
                    f"{a} (shape {arrays[a].shape}) and {b} (shape {arrays[b].shape}) "
                    "do not broadcast together"
                ) from None
    shapes = ", ".join(f"{k} {arrays[k].shape}" for k in names)
    raise ValueError(f"the shapes of {shapes} do not broadcast together")


def shaped(name: str, value, shape: tuple[int | None, ...], *, dtype=float) -> np.ndarray:
    """Return ``value`` as an array whose trailing axes match ``shape`` (None: any length).

    Leading axes beyond ``len(shape)`` are not allowed; use :func:`trailing_shape` for batches.
    """
    try:
        arr = np.asarray(value, dtype=dtype)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a numeric array of shape {_shape_text(shape)}") from None
    if arr.ndim != len(shape) or any(
        want is not None and got != want for got, want in zip(arr.shape, shape, strict=True)
    ):
        raise ValueError(f"{name} must have shape {_shape_text(shape)} (got shape {arr.shape})")
    return arr


def trailing_shape(name: str, value, shape: tuple[int | None, ...]) -> np.ndarray:
    """Return ``value`` as a float array of shape ``(..., *shape)`` (None: any length)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name} must be a numeric array of shape (..., {_shape_text(shape)[1:]}"
        ) from None
    tail = arr.shape[arr.ndim - len(shape) :] if arr.ndim >= len(shape) else None
    if tail is None or any(
        want is not None and got != want for got, want in zip(tail, shape, strict=True)
    ):
        raise ValueError(
            f"{name} must have shape (..., {_shape_text(shape)[1:]} (got shape {arr.shape})"
        )
    return arr


def _shape_text(shape: tuple[int | None, ...]) -> str:
    parts = ["n" if s is None else str(s) for s in shape]
    return "(" + ", ".join(parts) + ("," if len(parts) == 1 else "") + ")"


def finite(name: str, value) -> np.ndarray:
    """Check every element of ``value`` is finite (NaN and infinity refused)."""
    return as_real(name, value)
