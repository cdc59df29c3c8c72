"""Argument checks of the tactile modules, and the bounds they enforce (Sec. 4.2).

Shared by :mod:`.forward`, :mod:`.sensor`, :mod:`.localisation` and :mod:`.analysis`: every entry
point refuses bad input with one ``ValueError`` naming the argument and its range (through
:mod:`tactstiff.validation`): positions within +-:data:`MAX_POSITION_MM`, contact forces in
[0, :func:`max_contact_force_n`] (Hertz's range), element forces in [0, :data:`MAX_FORCE_N`],
``rng`` a Generator, an int seed >= 0 or None, flags True or False,
stacks of frames at most :data:`MAX_FRAME_ELEMENTS` elements (memory); a ``model``, ``array``,
``fingertip`` or ``sensor`` of the wrong class is a ``TypeError``. :func:`resolve_parts` and
:func:`as_generator` turn the arguments left out into the setup in force's and an ``rng`` into
a generator.
"""

from __future__ import annotations

from typing import TypeAlias

import numpy as np
from numpy.typing import ArrayLike

from .. import validation as v
from ..params import FINGERTIP, TACTILE_ARRAY, Fingertip, TactileArray
from ..params import TactileModel as _Model
from ..setup import current

RNG: TypeAlias = np.random.Generator | int | None
"""What every ``rng`` argument accepts: a generator, an integer seed or None (fresh, unseeded)."""

MAX_POSITION_MM = 1000.0
"""Largest ``|arc|`` or ``|axial|`` contact position accepted, mm: a metre, far past any array
(such a contact reads nothing); it keeps the kernel's squares and the angles finite."""

MAX_FORCE_N = 1.0e6
"""Largest element force in a frame, and largest calibration load, accepted, N: far above any
grasp (the 8-bit ADC saturates near 1 N per element); it keeps every frame sum finite. A contact
force is bounded more tightly, by :func:`max_contact_force_n`."""

HERTZ_MAX_HALF_WIDTH_RATIO = 0.5
"""Largest Hertz half-width accepted, as a fraction of the tip's contact radius. Hertz theory
takes the contact small against the radius (Johnson, *Contact Mechanics*, 1985, sec. 4.1); at
``b = R/2`` the contact already spans 60 deg of the tip (41 N on the paper's tip), and past
``b = R`` a flat contact is not even geometrically possible."""

MAX_FRAME_ELEMENTS = 64 * 10**6
"""Most elements a stack of frames may hold (10^6 frames of the 8 x 8 array, 512 MB: memory)."""

MAX_ARRAY_SIDE = 10_000
"""Most rows or columns of a :class:`~tactstiff.params.TactileArray` accepted (memory)."""


# --- argument checks ------------------------------------------------------------------------


def check_instance(name: str, value: object, cls: type) -> None:
    """TypeError naming ``name`` unless ``value`` is a ``cls``."""
    v.instance(name, value, cls)


def check_scalar(name: str, value: object) -> None:
    """ValueError naming ``name`` unless ``value`` is a single number (not an array)."""
    try:
        shape = np.shape(value)
    except ValueError:  # a ragged sequence
        raise ValueError(f"{name} must be a single number (got {v.show(value)})") from None
    if shape != ():
        raise ValueError(f"{name} must be a single number (got shape {shape})")


def check_rng(rng: object) -> None:
    """ValueError unless ``rng`` is a numpy Generator, an int seed >= 0 or None."""
    if rng is None or isinstance(rng, np.random.Generator):
        return
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, (bool, np.bool_)) and rng >= 0:
        return
    raise ValueError(f"rng must be a numpy Generator, an int seed >= 0 or None (got {v.show(rng)})")


def check_array(array: object) -> TactileArray:
    """``array`` if it is a :class:`~tactstiff.params.TactileArray` of a sane size and pitch."""
    if array is TACTILE_ARRAY:  # the paper's array, known sane: skip the checks
        return array
    check_instance("array", array, TactileArray)
    why = "memory"
    v.integer("array.rows", array.rows, 1, MAX_ARRAY_SIDE, why=why)
    v.integer("array.cols", array.cols, 1, MAX_ARRAY_SIDE, why=why)
    if array.rows * array.cols > MAX_FRAME_ELEMENTS:
        raise ValueError(
            f"array must have at most {MAX_FRAME_ELEMENTS:g} elements (memory; got "
            f"{array.rows} x {array.cols})"
        )
    v.in_open_interval("array.pitch", array.pitch, 0.0, 1.0)
    return array


def check_fingertip(fingertip: object) -> Fingertip:
    """``fingertip`` if it is a :class:`~tactstiff.params.Fingertip` with positive dimensions."""
    if fingertip is FINGERTIP:  # the paper's tip, known sane: skip the checks
        return fingertip
    check_instance("fingertip", fingertip, Fingertip)
    for field in ("core_diameter", "sensor_thickness", "cover_thickness"):
        v.in_open_interval(f"fingertip.{field}", getattr(fingertip, field), 0.0, 1.0)
    return fingertip


def check_model(model: object) -> _Model:
    """``model`` if it is a :class:`~tactstiff.params.TactileModel`."""
    check_instance("model", model, _Model)
    return model


def check_position(name: str, value: ArrayLike) -> np.ndarray:
    """A contact position, mm, as floats in [-:data:`MAX_POSITION_MM`, :data:`MAX_POSITION_MM`]."""
    return v.in_closed_interval(name, value, -MAX_POSITION_MM, MAX_POSITION_MM)


def check_force(name: str, value: ArrayLike) -> np.ndarray:
    """An element or calibration force, N, as floats in [0, :data:`MAX_FORCE_N`]."""
    return v.in_closed_interval(name, value, 0.0, MAX_FORCE_N)


def max_contact_force_n(model: _Model | None = None, fingertip: Fingertip | None = None) -> float:
    """Largest contact force the Hertz line-contact model holds for, N (41.1 N on the paper's
    tip; :meth:`~tactstiff.params.TactileModel.max_contact_force`).

    ``model`` and ``fingertip`` default: the setup in force (:func:`tactstiff.setup.current`).
    """
    s = current()
    model = s.tactile_model if model is None else model
    fingertip = s.fingertip if fingertip is None else fingertip
    check_model(model)
    check_fingertip(fingertip)
    return model.max_contact_force(fingertip.contact_radius)


def check_contact_force(
    name: str,
    value: ArrayLike,
    model: _Model | None = None,
    fingertip: Fingertip | None = None,
) -> np.ndarray:
    """A contact force, N, as floats in [0, :func:`max_contact_force_n`] (Hertz's range).

    ``model`` and ``fingertip`` default: the setup in force (:func:`tactstiff.setup.current`).
    """
    top = max_contact_force_n(model, fingertip)
    return v.in_closed_interval(
        name, value, 0.0, top, why="the Hertz contact no wider than half the tip's radius"
    )


def resolve_parts(
    model: _Model | None, array: TactileArray | None, fingertip: Fingertip | None
) -> tuple[_Model, TactileArray, Fingertip]:
    """``model``, ``array`` and ``fingertip``, each None replaced by the setup in force's."""
    if model is None or array is None or fingertip is None:
        s = current()
        model = s.tactile_model if model is None else model
        array = s.tactile_array if array is None else array
        fingertip = s.fingertip if fingertip is None else fingertip
    return model, array, fingertip


def check_frame_count(names: str, n: int, array: TactileArray) -> None:
    """ValueError naming ``names`` if ``n`` frames of ``array`` exceed the memory bound."""
    if n * array.rows * array.cols > MAX_FRAME_ELEMENTS:
        raise ValueError(
            f"{names} must give at most {MAX_FRAME_ELEMENTS // (array.rows * array.cols)} "
            f"frames of {array.rows} x {array.cols} elements (memory; got {n})"
        )


def check_contacts(
    arc_mm: ArrayLike,
    axial_mm: ArrayLike,
    force_n: ArrayLike,
    array: TactileArray,
    model: _Model | None = None,
    fingertip: Fingertip | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """The checked contacts of :func:`ideal_frame`, broadcast and raveled, and whether scalar.

    ``model`` and ``fingertip`` default: the setup in force (:func:`tactstiff.setup.current`).
    """
    arc = check_position("arc_mm", arc_mm)
    axial = check_position("axial_mm", axial_mm)
    force = check_contact_force("force_n", force_n, model, fingertip)
    check_array(array)
    scalar = arc.ndim == axial.ndim == force.ndim == 0
    arc, axial, force = v.broadcast(arc_mm=arc, axial_mm=axial, force_n=force)
    check_frame_count("arc_mm, axial_mm and force_n", arc.size, array)
    return arc.ravel(), axial.ravel(), force.ravel(), scalar


def as_generator(rng: RNG) -> np.random.Generator:
    """A numpy Generator from a Generator, an int seed >= 0 or None (fresh entropy)."""
    check_rng(rng)
    if isinstance(rng, np.random.Generator):
        return rng
    return np.random.default_rng(rng)
