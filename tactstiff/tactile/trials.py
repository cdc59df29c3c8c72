"""Simulated contacts of the tactile error studies and the checks of their sizes (Sec. 4.2).

:func:`random_contacts` draws contacts uniform over the array (half-ranges
:data:`ARC_HALF_RANGE_MM` and :data:`AXIAL_HALF_RANGE_MM`). The studies of :mod:`.errors` and
:mod:`.touch` check their numbers of contacts or grasps here (:func:`check_count`, at most
:data:`MAX_CONTACTS`), and their seeds (:func:`check_seed`), half-ranges
(:func:`check_half_range`) and optional forces (:func:`check_optional_force`).
"""

from __future__ import annotations

import numpy as np

from .. import validation as v
from ..setup import current
from .checks import (
    MAX_POSITION_MM,
    RNG,
    as_generator,
    check_contact_force,
    check_scalar,
)

ARC_HALF_RANGE_MM = 6.0
"""Default arc half-range of :func:`random_contacts`, mm (a pitch inside the +-8 mm rows)."""

AXIAL_HALF_RANGE_MM = 2.0
"""Default axial half-range of :func:`random_contacts`, mm (the 10 mm strip stays on the array)."""

MAX_CONTACTS = 10**6
"""Most simulated contacts (or grasps) per call: 10^6 frames of the 8 x 8 array are 512 MB."""

MAX_SEED = 2**63 - 4
"""Largest ``seed`` accepted (a 64-bit seed; :func:`error_sweeps` also seeds ``seed + 3``)."""


def check_count(name: str, value: object, high: int = MAX_CONTACTS) -> int:
    """``value`` checked as a count, an integer in [1, ``high``] (memory)."""
    return v.integer(name, value, 1, high, why="memory")


def check_seed(name: str, value: object) -> int:
    """``value`` checked as a seed, an integer in [0, :data:`MAX_SEED`]."""
    return v.integer(name, value, 0, MAX_SEED, why="a 64-bit seed")


def check_half_range(name: str, value: object) -> float:
    """``value`` checked as a half-range, mm, a single number in [0, :data:`MAX_POSITION_MM`]."""
    check_scalar(name, value)
    # + 0.0: a half-range of -0.0 is 0 (Generator.uniform refuses the range [0, -0])
    return float(v.in_closed_interval(name, value, 0.0, MAX_POSITION_MM)) + 0.0


def check_optional_force(name: str, value: object, default: float, model=None) -> float:
    """``value`` checked as a contact force (``model`` None: the setup in force's), or
    ``default`` if None."""
    if value is None:
        return default
    check_scalar(name, value)
    return float(check_contact_force(name, value, model))


def random_contacts(
    n: int,
    rng: RNG = 0,
    *,
    arc_half_range_mm: float = ARC_HALF_RANGE_MM,
    axial_half_range_mm: float = AXIAL_HALF_RANGE_MM,
    force_n: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` contacts uniform over the array: arc in +-6 mm, axial in +-2 mm, nominal force.

    The default ranges keep the contact at least a pitch inside the array (rows span +-8 mm;
    the 10 mm strip's ends stay 1 mm inside the +-8 mm columns); the edge effects beyond are
    shown separately (notebook 03). Returns ``(arc_mm, axial_mm, force_n)``, each ``(n,)``.

    Parameters
    ----------
    n : int
        Number of contacts, 1 to :data:`MAX_CONTACTS` (memory).
    rng : numpy.random.Generator, int or None
        Source of the positions (an int seed >= 0).
    arc_half_range_mm, axial_half_range_mm : float
        Half-ranges, mm, in [0, 1000].
    force_n : float, optional
        The force of every contact, N, in [0, the Hertz limit
        :func:`~tactstiff.tactile.sensor.max_contact_force_n`] (default the nominal force of
        the setup in force, :func:`tactstiff.setup.current`).
    """
    gen = as_generator(rng)
    n = check_count("n", n)
    arc_half = check_half_range("arc_half_range_mm", arc_half_range_mm)
    axial_half = check_half_range("axial_half_range_mm", axial_half_range_mm)
    force = check_optional_force("force_n", force_n, current().tactile_model.nominal_force)
    arc = gen.uniform(-arc_half, arc_half, n)
    axial = gen.uniform(-axial_half, axial_half, n)
    return arc, axial, np.full(n, force)
