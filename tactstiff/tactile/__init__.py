"""Capacitive tactile array on the fingertip: forward model, calibration, localisation (Sec. 4.2).

Split by concept; every name is re-exported here, so ``from tactstiff import tactile;
tactile.render_frame(...)`` works as before:

- :mod:`tactstiff.tactile.sensor`: array geometry, the sympy derivations (:func:`derivation`,
  :func:`kernel_derivation`), the Hertz + Flamant forward model (:func:`ideal_frame`,
  :func:`render_frame`), read-out and two-load calibration, the per-finger sensors.
- :mod:`tactstiff.tactile.localisation`: :class:`ContactEstimate`, the ``locate_*`` schemes
  (:data:`SCHEMES`, :func:`locate`) and orientation from touch (Sec. 3.3,
  :func:`orientation_from_touch`).
- :mod:`tactstiff.tactile.analysis`: error analysis (:func:`localisation_errors`,
  :func:`orientation_error_from_touch`, :func:`scheme_comparison`) and the centroid's
  closed-form bias and noise.

The private helpers ``_numeric``, ``_kernel_cdf`` (sensor) and ``_default_angle_sigma_deg``
(analysis) stay reachable here as they were on the single-file module.
"""

from .analysis import (
    COMPARED,
    LocalisationErrors,
    OrientationError,
    centroid_bias_closed_form,
    centroid_noise_std,
    localisation_errors,
    orientation_error_from_touch,
    random_contacts,
    scheme_comparison,
)
from .analysis import _default_angle_sigma_deg as _default_angle_sigma_deg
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
    KernelDerivation,
    TactileDerivation,
    TactileSensor,
    angle_to_arc_mm,
    arc_to_angle_deg,
    correct,
    default_sensor,
    derivation,
    element_centres_mm,
    hertz_half_width_mm,
    ideal_frame,
    kernel_derivation,
    make_sensor,
    read_raw,
    render_frame,
    scan_times,
    two_load_calibration,
)
from .sensor import _kernel_cdf as _kernel_cdf
from .sensor import _numeric as _numeric

__all__ = [
    "COMPARED",
    "SCHEMES",
    "ContactEstimate",
    "KernelDerivation",
    "LocalisationErrors",
    "OrientationError",
    "OrientationEstimate",
    "TactileDerivation",
    "TactileSensor",
    "angle_to_arc_mm",
    "arc_to_angle_deg",
    "centroid_bias_closed_form",
    "centroid_noise_std",
    "correct",
    "default_sensor",
    "derivation",
    "element_centres_mm",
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
    "orientation_error_from_touch",
    "orientation_from_touch",
    "random_contacts",
    "read_raw",
    "render_frame",
    "scan_times",
    "scheme_comparison",
    "two_load_calibration",
]
