"""Error analysis of tactile localisation and of orientation from touch (Sec. 3.3, 4.2).

Simulated contacts (:func:`random_contacts`) are rendered through the forward model and the
read-out chain (:mod:`tactstiff.tactile.sensor`) and located
(:mod:`tactstiff.tactile.localisation`): :func:`localisation_errors`,
:func:`contact_angle_sigma_deg`, :func:`orientation_error_from_touch`,
:func:`scheme_comparison`; the bound of the touch error, a stated percentile with its bootstrap
interval (:func:`touch_error_bound`, used by the insertion budget, the scheme table and the
claims); the error of every scheme vs the true position
(:func:`error_vs_position`) and vs threshold, force and noise (:func:`error_sweeps`); the
plain centroid's periodic bias, simulated (:func:`centroid_bias_model`) and in closed form
(:func:`centroid_bias_closed_form`), and its noise (:func:`centroid_noise_std`).

Every ``model``, ``array`` or ``fingertip`` argument left out (None) is the setup in force's
(:func:`tactstiff.setup.current`), read at call time. So is ``TILT_HALF_RANGE_DEG``, the default
tilt half-range of :func:`orientation_error_from_touch`: the friction bound of the hand in force
(eqs 1-2; the paper's 10 deg of Sec. 5.1), :func:`default_tilt_half_range_deg`; the module
attribute is computed on each access.

Split by job, every public name re-exported here (``tactile.analysis.touch_error_bound`` works
as before): :mod:`.trials` (:func:`random_contacts`, the checks of counts, seeds and ranges),
:mod:`.touch` (:func:`orientation_error_from_touch`, :func:`touch_error_bound`), :mod:`.errors`
(the localisation error studies) and :mod:`.bias` (the centroid's bias and noise). They depend
one way: ``trials`` <- ``touch`` <- ``errors``; ``bias`` stands alone.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .bias import (
    MIN_BIAS_FORCE_N,
    centroid_bias_closed_form,
    centroid_bias_model,
    centroid_noise_std,
)
from .errors import (
    COMPARED,
    ErrorSweeps,
    LocalisationErrors,
    PositionErrors,
    contact_angle_sigma_deg,
    error_sweeps,
    error_vs_position,
    localisation_errors,
    scheme_comparison,
)
from .touch import (
    MAX_BOOT_DRAWS,
    TOUCH_BOUND_PERCENTILE,
    ErrorBound,
    OrientationError,
    default_tilt_half_range_deg,
    orientation_error_from_touch,
    touch_error_bound,
)
from .trials import (
    ARC_HALF_RANGE_MM,
    AXIAL_HALF_RANGE_MM,
    MAX_CONTACTS,
    MAX_SEED,
    random_contacts,
)

__all__ = [
    "ARC_HALF_RANGE_MM",
    "AXIAL_HALF_RANGE_MM",
    "COMPARED",
    "MAX_BOOT_DRAWS",
    "MAX_CONTACTS",
    "MAX_SEED",
    "MIN_BIAS_FORCE_N",
    "TILT_HALF_RANGE_DEG",
    "TOUCH_BOUND_PERCENTILE",
    "ErrorBound",
    "ErrorSweeps",
    "LocalisationErrors",
    "OrientationError",
    "PositionErrors",
    "centroid_bias_closed_form",
    "centroid_bias_model",
    "centroid_noise_std",
    "contact_angle_sigma_deg",
    "default_tilt_half_range_deg",
    "error_sweeps",
    "error_vs_position",
    "localisation_errors",
    "orientation_error_from_touch",
    "random_contacts",
    "scheme_comparison",
    "touch_error_bound",
]


def __getattr__(name: str) -> Any:
    # TILT_HALF_RANGE_DEG follows the setup in force: it is computed on access, not at import
    if name == "TILT_HALF_RANGE_DEG":
        return default_tilt_half_range_deg()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


if TYPE_CHECKING:
    TILT_HALF_RANGE_DEG: float
