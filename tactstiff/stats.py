"""Statistics of noise-dependent numbers: the intervals every study reports.

A number that depends on random draws is a mean (or a proportion) with its 95 % interval:
:func:`mean_ci` (Student t, checked), :func:`t_interval` (Student t along the last axis of an
array a study built) and :func:`wilson_interval` (a binomial proportion, Wilson score).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import ndtri, stdtrit

from . import validation as v

MAX_VALUES = 1_000_000
"""Most values :func:`mean_ci` takes (the trials of one batch)."""


def mean_ci(values: ArrayLike, level: float = 0.95) -> tuple[float, tuple[float, float]]:
    """Mean of ``values`` with its Student-t confidence interval.

    Parameters
    ----------
    values : array_like
        Independent per-trial numbers (NaN and infinite values are dropped), each at most
        :data:`MEAN_CI_LIMIT` in magnitude; at most :data:`MAX_VALUES` of them.
    level : float
        Confidence level, strictly between 0 and 1 (0.95: the 95 % interval).

    Returns
    -------
    mean : float
        NaN for no finite value.
    interval : (float, float)
        ``mean -+ t_{(1+level)/2, n-1} s / sqrt(n)``; NaN for fewer than two finite values.

    Raises
    ------
    ValueError
        Naming ``values`` (not numbers, or too large) or ``level`` (out of (0, 1), or so
        close to 1 that the t quantile is infinite).
    """
    x = _reals("values", values).ravel()
    if x.size > MAX_VALUES:
        raise ValueError(f"values has {x.size} entries, more than {MAX_VALUES}")
    level = v.scalar("level", level)
    if not 0 < level < 1:
        raise ValueError(f"level must lie strictly between 0 and 1 (got {level:g})")
    x = x[np.isfinite(x)]
    if (np.abs(x) > MEAN_CI_LIMIT).any():
        raise ValueError(f"values must lie within -+{MEAN_CI_LIMIT:g} (the sums would overflow)")
    if x.size < 2:
        m = float(x.mean()) if x.size else float("nan")
        return m, (float("nan"), float("nan"))
    q = stdtrit(x.size - 1, 0.5 + level / 2)
    if not np.isfinite(q):
        raise ValueError(f"level {level!r} is too close to 1: its t quantile is infinite")
    m = float(x.mean())
    half = float(q * x.std(ddof=1) / np.sqrt(x.size))
    return m, (m - half, m + half)


MEAN_CI_LIMIT = 1e150
"""Largest magnitude of a value :func:`mean_ci` accepts (per-trial numbers are degrees or
forces; beyond this the sums of squares could overflow)."""


def _reals(name: str, values: object) -> np.ndarray:
    """``values`` as a float array, NaN and infinity kept; anything else named."""
    try:
        arr = np.asarray(values)
        if arr.dtype.kind in "biuf":
            return arr.astype(float)
        if arr.dtype.kind == "O":
            return arr.astype(float)
    except (TypeError, ValueError):
        pass
    raise ValueError(f"{name} must be real numbers (got {v.show(values)})")


def t_interval(x: np.ndarray, level: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over the last axis and its Student-t interval (as :func:`mean_ci`; unchecked, for
    the arrays a study built)."""
    n = x.shape[-1]
    mean = x.mean(axis=-1)
    half = stdtrit(n - 1, 0.5 + level / 2) * x.std(axis=-1, ddof=1) / np.sqrt(n)
    return mean, mean - half, mean + half


MAX_CONFIDENCE = 1 - 1e-12
"""Highest confidence level of :func:`wilson_interval` (its normal quantile is 7.1)."""


def wilson_interval(
    successes: ArrayLike, trials: ArrayLike, confidence: float = 0.95
) -> tuple[np.ndarray, np.ndarray]:
    """Wilson score interval for a binomial proportion; returns ``(low, high)`` arrays.

    ``successes`` in ``[0, trials]``, ``trials`` in ``[1, 1e15]`` (broadcast together),
    ``confidence`` in (0, :data:`MAX_CONFIDENCE`].
    """
    k = v.nonnegative("successes", successes)
    n = v.in_closed_interval("trials", trials, 1.0, 1e15)
    k, n = v.broadcast(successes=k, trials=n)
    if np.any(k > n):
        raise ValueError("successes must not exceed trials")
    conf = float(v.in_open_interval("confidence", v.scalar("confidence", confidence), 0.0, 1.0))
    if conf > MAX_CONFIDENCE:  # the normal quantile overflows as the level nears 1
        raise ValueError(
            f"confidence must lie in (0, {MAX_CONFIDENCE}] (got {confidence!r}: no finite "
            "interval that close to 1)"
        )
    z = ndtri(0.5 + conf / 2)
    p = k / n
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z / (1 + z**2 / n) * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    # The interval contains p and lies in [0, 1]; the clip removes rounding at k = 0 or n.
    return np.clip(np.minimum(centre - half, p), 0, 1), np.clip(np.maximum(centre + half, p), 0, 1)
