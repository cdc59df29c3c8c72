"""Input checks shared by the public numeric functions.

Each check converts its argument to a float array and raises ``ValueError`` naming the
argument and its valid range, so the CLI can print the message as one line.
"""

from __future__ import annotations

import numpy as np


def as_real(name: str, value, *, allow_inf: bool = False) -> np.ndarray:
    """Return ``value`` as a float array; reject NaN (and infinity unless allowed)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number (got {value!r})") from None
    if np.isnan(arr).any():
        raise ValueError(f"{name} must not be NaN")
    if not allow_inf and np.isinf(arr).any():
        raise ValueError(f"{name} must be finite")
    return arr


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


def in_closed_interval(name: str, value, low: float, high: float) -> np.ndarray:
    """Check ``low <= value <= high``."""
    arr = as_real(name, value)
    bad = (arr < low) | (arr > high)
    if bad.any():
        raise ValueError(f"{name} must lie in [{low:g}, {high:g}] (got {_describe(arr, bad)})")
    return arr


def scalar_or_array(x: np.ndarray) -> float | np.ndarray:
    """Return a Python float for 0-d results, the array otherwise."""
    return float(x) if np.ndim(x) == 0 else x


def one_of(name: str, value, allowed) -> str:
    """Check that ``value`` is one of ``allowed`` (strings); return it."""
    allowed = tuple(allowed)
    if not isinstance(value, str) or value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(str, allowed))} (got {value!r})")
    return value


def integer(name: str, value, low: int, high: int, *, why: str = "") -> int:
    """Check that ``value`` is an integer (a float only if integral) in ``[low, high]``."""
    reason = f" ({why})" if why else ""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer, float, np.floating)):
        raise ValueError(f"{name} must be an integer in [{low}, {high}]{reason} (got {value!r})")
    if isinstance(value, (float, np.floating)) and not (
        np.isfinite(value) and float(value).is_integer()
    ):
        raise ValueError(f"{name} must be an integer in [{low}, {high}]{reason} (got {value!r})")
    if not low <= int(value) <= high:
        raise ValueError(f"{name} must be an integer in [{low}, {high}]{reason} (got {value!r})")
    return int(value)
