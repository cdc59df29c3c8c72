"""Random seeds from a trial's identity, the same on every machine.

A Monte Carlo point's random stream is seeded from what the point *is* (its scheme, grid
index, replicate, friction, geometry), never from its position in a batch and never from the
bits of a computed float: a friction coefficient computed through ``tan`` or ``atan`` can
differ in its last bit between processors (numpy dispatches those ufuncs to AVX2 or AVX-512
kernels of different rounding), and one flipped bit would seed a different draw.

So every float that enters a seed is first rounded to :data:`SEED_DIGITS` significant
decimal digits (correctly rounded by Python's formatting, so identical everywhere), and the
identity is hashed with sha256 (Python's ``hash`` is salted per process). A value whose
rounding lies within an ulp of a decimal boundary could still flip; with 10 digits that is
about one value in 10^6 per ulp of perturbation.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping

SEED_DIGITS = 10
"""Significant decimal digits kept of a float before it enters a seed."""


def rounded(value: float, digits: int = SEED_DIGITS) -> float:
    """``value`` rounded to ``digits`` significant decimal digits (``-0.0`` becomes ``0.0``).

    Examples
    --------
    >>> rounded(0.45320000000000005) == rounded(0.4532) == 0.4532
    True
    """
    x = float(value)
    if not math.isfinite(x):
        return x
    return float(f"{x:.{digits}g}") + 0.0


def canonical(value: object) -> object:
    """``value`` with every float rounded (:func:`rounded`), through dicts, lists and tuples.

    Booleans, integers and strings are kept as they are, so ``1``, ``1.0`` and ``True`` stay
    different identities.
    """
    if isinstance(value, bool) or isinstance(value, (int, str)) or value is None:
        return value
    if isinstance(value, float):
        return rounded(value)
    if isinstance(value, Mapping):
        return {str(k): canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [canonical(v) for v in value]
    raise TypeError(f"a seed identity holds bool, int, float, str, lists and dicts (got {value!r})")


def identity_seed(*identity: object) -> int:
    """A seed in ``[0, 2**63)`` from an identity: the sha256 of its canonical JSON.

    Parameters
    ----------
    *identity : bool, int, float, str, list or dict
        What the trial is; floats are rounded to :data:`SEED_DIGITS` digits first.

    Returns
    -------
    int
        A seed for :func:`numpy.random.default_rng`.

    Examples
    --------
    >>> import numpy as np
    >>> identity_seed("budget", 0.4532) == identity_seed("budget", np.nextafter(0.4532, 1.0))
    True
    >>> identity_seed("budget", 0.4532) != identity_seed("budget", 0.4533)
    True
    """
    text = json.dumps(
        canonical(list(identity)), sort_keys=True, separators=(",", ":"), ensure_ascii=True
    )
    digest = hashlib.sha256(text.encode()).digest()
    return int.from_bytes(digest[:8], "big") >> 1
