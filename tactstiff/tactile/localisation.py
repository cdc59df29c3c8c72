"""Contact localisation from a tactile frame and object orientation from touch (Sec. 3.3, 4.2).

Localisation (:func:`locate_centroid`, :func:`locate_thresholded_centroid` (the paper's),
:func:`locate_peak`, :func:`locate_fit`) returns a :class:`ContactEstimate`; orientation from
touch (Sec. 3.3) is :func:`orientation_from_touch`. All are vectorised over a leading frame axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .. import validation as v
from ..params import FINGERTIP, MM, TACTILE_ARRAY, TACTILE_MODEL, Fingertip, TactileArray
from ..params import TactileModel as _Model
from .sensor import angle_deg_of_arc, element_centres_mm

SCHEMES = ("centroid", "thresholded_centroid", "peak", "fit")
"""Names of the localisation schemes, as accepted by :func:`locate`."""


# --- localisation ---------------------------------------------------------------------------


@dataclass(frozen=True)
class ContactEstimate:
    """A located contact (floats for one frame, arrays for a stack).

    Attributes
    ----------
    arc_mm, axial_mm : float or numpy.ndarray
        Estimated position on the sensing layer, mm from the array centre (NaN if not found).
    angle_deg : float or numpy.ndarray
        Contact angle on the tip, ``arc / R_s``, degrees (NaN if not found).
    force_n : float or numpy.ndarray
        Total force seen by the array (sum of the frame), N.
    found : bool or numpy.ndarray
        False where no element exceeds ``model.detection_force``.
    """

    arc_mm: float | np.ndarray
    axial_mm: float | np.ndarray
    angle_deg: float | np.ndarray
    force_n: float | np.ndarray
    found: bool | np.ndarray


def check_frame(frame: ArrayLike, array: TactileArray) -> np.ndarray:
    """``frame`` as floats of shape ``(rows, cols)`` or ``(N, rows, cols)``, else ValueError."""
    arr = v.as_real("frame", frame)
    shape = (array.rows, array.cols)
    if arr.ndim not in (2, 3) or arr.shape[-2:] != shape:
        raise ValueError(
            f"frame must have shape {shape} or (N, {shape[0]}, {shape[1]}) (got {arr.shape})"
        )
    return arr


def _estimate(arc, axial, frames, found, scalar, fingertip) -> ContactEstimate:
    arc = np.where(found, arc, np.nan)
    axial = np.where(found, axial, np.nan)
    angle = angle_deg_of_arc(arc, fingertip)  # arc_to_angle_deg, NaN where not found
    force = frames.sum(axis=(-1, -2))
    if scalar:
        return ContactEstimate(
            float(arc[0]), float(axial[0]), float(angle[0]), float(force[0]), bool(found[0])
        )
    return ContactEstimate(arc, axial, angle, force, found)


def _weighted_centroid(weights, array):
    rows_mm, cols_mm = element_centres_mm(array)
    basis = np.stack(
        [
            np.repeat(rows_mm, array.cols),
            np.tile(cols_mm, array.rows),
            np.ones(array.rows * array.cols),
        ],
        axis=1,
    )
    moments = weights.reshape(weights.shape[0], -1) @ basis  # one BLAS call: (N, 3)
    total = moments[:, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        return moments[:, 0] / total, moments[:, 1] / total, total


def _prepare(frame, array, model):
    arr = check_frame(frame, array)
    frames = arr[None] if arr.ndim == 2 else arr
    peak = frames.max(axis=(-1, -2))
    return frames, peak, arr.ndim == 2, peak > model.detection_force


def locate_centroid(
    frame: ArrayLike,
    *,
    model: _Model = TACTILE_MODEL,
    array: TactileArray = TACTILE_ARRAY,
    fingertip: Fingertip = FINGERTIP,
) -> ContactEstimate:
    """Plain centroid of all elements, ``x = sum x_i f_i / sum f_i`` (negative noise included).

    Parameters
    ----------
    frame : array_like
        Calibrated frame(s), N per element, shape ``(rows, cols)`` or ``(N, rows, cols)``.
    """
    frames, _, scalar, found = _prepare(frame, array, model)
    arc, axial, total = _weighted_centroid(frames, array)
    return _estimate(arc, axial, frames, found & (total > 0), scalar, fingertip)


def locate_thresholded_centroid(
    frame: ArrayLike,
    threshold: float | None = None,
    *,
    subtract: bool = True,
    model: _Model = TACTILE_MODEL,
    array: TactileArray = TACTILE_ARRAY,
    fingertip: Fingertip = FINGERTIP,
) -> ContactEstimate:
    """The paper's thresholded centroid: centroid of the elements above a threshold (Sec. 4.2).

    Only elements with ``f_i >= threshold * max(f)`` count. With ``subtract=True`` (default)
    they enter with weight ``f_i - threshold * max(f)``, so the estimate is continuous as
    elements cross the threshold; with ``subtract=False`` (the most literal reading of the
    paper, which does not say) with weight ``f_i``, which adds a +-0.1 mm sawtooth bias at
    2 N (notebook 03).

    Parameters
    ----------
    frame : array_like
        Calibrated frame(s), shape ``(rows, cols)`` or ``(N, rows, cols)``.
    threshold : float, optional
        Fraction of the frame's peak element in [0, 1] (``< 1`` with ``subtract``); default
        ``model.threshold``.
    """
    thr = model.threshold if threshold is None else threshold
    thr = float(v.in_closed_interval("threshold", thr, 0.0, 1.0))
    if subtract and thr >= 1.0:
        raise ValueError(f"threshold must be < 1 with subtract=True (got {thr:g})")
    frames, peak, scalar, found = _prepare(frame, array, model)
    level = (thr * peak)[:, None, None]
    if subtract:
        weights = np.maximum(frames - level, 0.0)
    else:
        weights = np.where(frames >= level, frames, 0.0)
    arc, axial, total = _weighted_centroid(weights, array)
    return _estimate(arc, axial, frames, found & (total > 0), scalar, fingertip)


def locate_peak(
    frame: ArrayLike,
    *,
    model: _Model = TACTILE_MODEL,
    array: TactileArray = TACTILE_ARRAY,
    fingertip: Fingertip = FINGERTIP,
) -> ContactEstimate:
    """Centre of the largest element (resolution one pitch)."""
    frames, _, scalar, found = _prepare(frame, array, model)
    rows_mm, cols_mm = element_centres_mm(array)
    idx = frames.reshape(frames.shape[0], -1).argmax(axis=1)
    r, c = np.divmod(idx, array.cols)
    return _estimate(rows_mm[r], cols_mm[c], frames, found, scalar, fingertip)


def _parabolic_peak(profile, centres_mm, pitch_mm):
    """Vertex of the parabola through the marginal's peak and its two neighbours."""
    n = profile.shape[1]
    i = profile.argmax(axis=1)
    rows = np.arange(profile.shape[0])
    f0 = profile[rows, i]
    fm = profile[rows, np.maximum(i - 1, 0)]
    fp = profile[rows, np.minimum(i + 1, n - 1)]
    curv = fm - 2 * f0 + fp
    interior = (i > 0) & (i < n - 1) & (curv < 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        delta = np.where(interior, 0.5 * (fm - fp) / curv, 0.0)
    return centres_mm[i] + np.clip(delta, -0.5, 0.5) * pitch_mm


def locate_fit(
    frame: ArrayLike,
    *,
    model: _Model = TACTILE_MODEL,
    array: TactileArray = TACTILE_ARRAY,
    fingertip: Fingertip = FINGERTIP,
) -> ContactEstimate:
    """Sub-element parabolic interpolation about the peak of each marginal profile.

    The arc comes from the row sums, the axial position from the column sums: a parabola
    through the peak and its neighbours, vertex clipped to +-half a pitch; a peak on the
    border element is reported at that element's centre.
    """
    frames, _, scalar, found = _prepare(frame, array, model)
    rows_mm, cols_mm = element_centres_mm(array)
    pitch = array.pitch / MM
    arc = _parabolic_peak(frames.sum(axis=-1), rows_mm, pitch)
    axial = _parabolic_peak(frames.sum(axis=-2), cols_mm, pitch)
    return _estimate(arc, axial, frames, found, scalar, fingertip)


_LOCATORS = {
    "centroid": locate_centroid,
    "thresholded_centroid": locate_thresholded_centroid,
    "peak": locate_peak,
    "fit": locate_fit,
}


def locate(frame: ArrayLike, scheme: str = "thresholded_centroid", **kwargs) -> ContactEstimate:
    """Dispatch to ``locate_<scheme>`` (one of :data:`SCHEMES`); ``kwargs`` pass through."""
    return _LOCATORS[v.one_of("scheme", scheme, SCHEMES)](frame, **kwargs)


# --- orientation from touch (Sec. 3.3) ------------------------------------------------------


@dataclass(frozen=True)
class OrientationEstimate:
    """Object tilt from the two sensed contact angles.

    Attributes
    ----------
    xi_deg : float or numpy.ndarray
        Estimated tilt ``(alpha_1 + alpha_2) / 2``, degrees.
    sigma_deg : float or numpy.ndarray
        Its standard uncertainty ``sqrt(s_1^2 + s_2^2) / 2``, degrees.
    mismatch_deg : float or numpy.ndarray
        ``alpha_1 - alpha_2``: zero for an exactly parallel-sided object and exact sensing.
    """

    xi_deg: float | np.ndarray
    sigma_deg: float | np.ndarray
    mismatch_deg: float | np.ndarray


def orientation_from_touch(
    angle_1_deg: ArrayLike,
    angle_2_deg: ArrayLike,
    angle_sigma_deg: ArrayLike | tuple[ArrayLike, ArrayLike] | None = None,
) -> OrientationEstimate:
    """Tilt of a parallel-sided object from the contact angles on both round tips (Sec. 3.3).

    A flat face with normal ``n = (cos xi, sin xi)`` touches a round tip where ``n`` passes
    through the tip centre (``tactstiff.friction.derivation()``: ``p1 = c1 + r_f n``,
    ``p2 = c2 - r_f n``), so each tip reads the contact at angle ``xi``. Angles are measured
    on each tip from the direction pointing at the other finger, counter-clockwise in the
    grasp plane (the same sense on both tips; a mirrored array reads ``-arc``). The two
    readings are averaged; each finger's error is independent, so the uncertainty is
    ``sqrt(s_1^2 + s_2^2) / 2``.

    Parameters
    ----------
    angle_1_deg, angle_2_deg : float or array_like
        Sensed contact angles on finger 1 and finger 2, degrees in [-90, 90].
    angle_sigma_deg : float, array_like or (float, float), optional
        Standard uncertainty of each sensed angle, degrees (a pair: per finger). The estimate's
        ``sigma_deg`` comes only from this argument: not given (None), it is NaN (unknown).
        For the model's value pass
        :func:`tactstiff.tactile.analysis.contact_angle_sigma_deg` (the RMS angle error of the
        paper's thresholded centroid with read-out noise, a Monte Carlo over random contacts).

    Returns
    -------
    OrientationEstimate
    """
    a1 = v.in_closed_interval("angle_1_deg", angle_1_deg, -90.0, 90.0)
    a2 = v.in_closed_interval("angle_2_deg", angle_2_deg, -90.0, 90.0)
    if angle_sigma_deg is None:
        s1 = s2 = np.nan
    elif isinstance(angle_sigma_deg, tuple):
        s1, s2 = (v.nonnegative("angle_sigma_deg", s) for s in angle_sigma_deg)
    else:
        s1 = s2 = v.nonnegative("angle_sigma_deg", angle_sigma_deg)
    xi = (a1 + a2) / 2
    sigma = np.sqrt(s1**2 + s2**2) / 2 * np.ones_like(xi)
    return OrientationEstimate(
        v.scalar_or_array(xi), v.scalar_or_array(sigma), v.scalar_or_array(a1 - a2)
    )
