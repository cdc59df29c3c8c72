"""Capacitive tactile array on the fingertip: forward model, calibration, localisation (Sec. 4.2).

Split by concept; every public name is re-exported here, so ``from tactstiff import tactile;
tactile.render_frame(...)`` works as before:

- :mod:`tactstiff.tactile.checks`: the argument checks shared by the modules below and the
  bounds they enforce (:func:`max_contact_force_n`, Hertz's range).
- :mod:`tactstiff.tactile.forward`: array geometry, the sympy derivations (:func:`derivation`,
  :func:`kernel_derivation`) and the Hertz + Flamant forward model (:func:`ideal_frame`).
- :mod:`tactstiff.tactile.sensor`: read-out and two-load calibration, the per-finger sensors
  and the full chain (:func:`render_frame`); it re-exports the names of ``checks`` and
  ``forward``.
- :mod:`tactstiff.tactile.localisation`: :class:`ContactEstimate`, the ``locate_*`` schemes
  (:data:`SCHEMES`, :func:`locate`) and orientation from touch (Sec. 3.3,
  :func:`orientation_from_touch`).
- :mod:`tactstiff.tactile.analysis`: error analysis, re-exporting :mod:`.trials`
  (:func:`random_contacts`), :mod:`.touch` (:func:`orientation_error_from_touch`, the bound of
  its error), :mod:`.errors` (:func:`localisation_errors`, :func:`scheme_comparison`,
  :func:`contact_angle_sigma_deg`, the sweeps :func:`error_vs_position` and
  :func:`error_sweeps`) and :mod:`.bias` (the centroid's closed-form bias and noise).

The modules depend one way: ``checks`` <- ``forward`` <- ``sensor`` <- ``localisation``, and
the analysis modules on them, ``trials`` <- ``touch`` <- ``errors`` (``bias`` beside them);
``analysis`` only re-exports. The analysis names are loaded on first access, so importing the
package (or :mod:`.localisation`) does not import :mod:`.analysis`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .localisation import (
    SCHEMES,
    ContactEstimate,
    OrientationEstimate,
    locate,
    locate_centroid,
    locate_fit,
    locate_peak,
    locate_thresholded_centroid,
    orientation_from_touch,
)
from .sensor import (
    RNG,
    KernelDerivation,
    TactileDerivation,
    TactileSensor,
    angle_to_arc_mm,
    arc_mm_of_angle_rad,
    arc_to_angle_deg,
    correct,
    default_sensor,
    derivation,
    element_centres_mm,
    hertz_half_width_mm,
    ideal_frame,
    kernel_derivation,
    make_sensor,
    max_contact_force_n,
    read_raw,
    render_frame,
    scan_times,
    two_load_calibration,
)

if TYPE_CHECKING:
    from .analysis import (
        ARC_HALF_RANGE_MM,
        AXIAL_HALF_RANGE_MM,
        COMPARED,
        TILT_HALF_RANGE_DEG,
        ErrorSweeps,
        LocalisationErrors,
        OrientationError,
        PositionErrors,
        centroid_bias_closed_form,
        centroid_bias_model,
        centroid_noise_std,
        contact_angle_sigma_deg,
        error_sweeps,
        error_vs_position,
        localisation_errors,
        orientation_error_from_touch,
        random_contacts,
        scheme_comparison,
    )

_ANALYSIS = (
    "ARC_HALF_RANGE_MM",
    "AXIAL_HALF_RANGE_MM",
    "COMPARED",
    "TILT_HALF_RANGE_DEG",
    "ErrorSweeps",
    "LocalisationErrors",
    "OrientationError",
    "PositionErrors",
    "centroid_bias_closed_form",
    "centroid_bias_model",
    "centroid_noise_std",
    "contact_angle_sigma_deg",
    "error_sweeps",
    "error_vs_position",
    "localisation_errors",
    "orientation_error_from_touch",
    "random_contacts",
    "scheme_comparison",
)
"""Names re-exported from :mod:`.analysis`, loaded on first access."""


def __getattr__(name: str) -> Any:
    if name in _ANALYSIS:
        from . import analysis

        return getattr(analysis, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_ANALYSIS))


__all__ = [
    "ARC_HALF_RANGE_MM",
    "AXIAL_HALF_RANGE_MM",
    "COMPARED",
    "RNG",
    "SCHEMES",
    "TILT_HALF_RANGE_DEG",
    "ContactEstimate",
    "ErrorSweeps",
    "KernelDerivation",
    "LocalisationErrors",
    "OrientationError",
    "OrientationEstimate",
    "PositionErrors",
    "TactileDerivation",
    "TactileSensor",
    "angle_to_arc_mm",
    "arc_mm_of_angle_rad",
    "arc_to_angle_deg",
    "centroid_bias_closed_form",
    "centroid_bias_model",
    "centroid_noise_std",
    "contact_angle_sigma_deg",
    "correct",
    "default_sensor",
    "derivation",
    "element_centres_mm",
    "error_sweeps",
    "error_vs_position",
    "hertz_half_width_mm",
    "ideal_frame",
    "kernel_derivation",
    "localisation_errors",
    "locate",
    "locate_centroid",
    "locate_fit",
    "locate_peak",
    "locate_thresholded_centroid",
    "make_sensor",
    "max_contact_force_n",
    "orientation_error_from_touch",
    "orientation_from_touch",
    "random_contacts",
    "read_raw",
    "render_frame",
    "scan_times",
    "scheme_comparison",
    "two_load_calibration",
]
