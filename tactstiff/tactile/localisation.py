"""Contact localisation from a tactile frame and object orientation from touch (Sec. 3.3, 4.2).

Localisation (:func:`locate_centroid`, :func:`locate_thresholded_centroid` (the paper's),
:func:`locate_peak`, :func:`locate_fit`) returns a :class:`ContactEstimate`; orientation from
touch (Sec. 3.3) is :func:`orientation_from_touch`. All are vectorised over a leading frame axis;
an empty stack ``(0, rows, cols)`` gives an empty estimate (arrays of length 0). A ``model``,
``array`` or ``fingertip`` left out (None) is the setup in force's
(:func:`tactstiff.setup.current`), read at call time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .. import validation as v
from ..params import MM, Fingertip, TactileArray
from ..params import TactileModel as _Model
from .sensor import (
    MAX_FORCE_N,
    MAX_POSITION_MM,
    angle_deg_of_arc,
    check_array,
    check_fingertip,
    check_model,
    element_centres_mm,
    resolve_parts,
)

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
        False where no element exceeds ``model.detection_force`` (and where the weights'
        total is not positive or the estimate runs off beyond
        :data:`~tactstiff.tactile.sensor.MAX_POSITION_MM`).
    """

    arc_mm: float | np.ndarray
    axial_mm: float | np.ndarray
    angle_deg: float | np.ndarray
    force_n: float | np.ndarray
    found: bool | np.ndarray


def check_frame(frame: ArrayLike, array: TactileArray) -> np.ndarray:
    """``frame`` as floats of shape ``(rows, cols)`` or ``(N, rows, cols)``, else ValueError.

    Every element finite with ``|f|`` <= :data:`~tactstiff.tactile.sensor.MAX_FORCE_N` N (so
    the frame's sums and moments stay finite); ``N`` may be 0.
    """
    check_array(array)
    arr = v.as_real("frame", frame)
    shape = (array.rows, array.cols)
    if arr.ndim not in (2, 3) or arr.shape[-2:] != shape:
        raise ValueError(
            f"frame must have shape {shape} or (N, {shape[0]}, {shape[1]}) (got {arr.shape})"
        )
    if arr.size and (arr.max() > MAX_FORCE_N or arr.min() < -MAX_FORCE_N):
        worst = arr.max() if arr.max() > MAX_FORCE_N else arr.min()
        raise ValueError(
            f"frame must hold element forces within +-{MAX_FORCE_N:g} N (got {worst:g})"
        )
    return arr


def _estimate(arc, axial, frames, found, scalar, fingertip) -> ContactEstimate:
    # a plain centroid of a frame whose total nearly cancels can run off: not a location
    found = found & (np.abs(arc) <= MAX_POSITION_MM) & (np.abs(axial) <= MAX_POSITION_MM)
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
    # one BLAS call: (N, 3); the explicit size keeps an empty stack (0, rows, cols) valid
    moments = weights.reshape(weights.shape[0], array.rows * array.cols) @ basis
    total = moments[:, 2]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        return moments[:, 0] / total, moments[:, 1] / total, total


def _prepare(frame, array, model, fingertip):
    check_model(model)
    check_fingertip(fingertip)
    arr = check_frame(frame, array)
    frames = arr[None] if arr.ndim == 2 else arr
    peak = frames.max(axis=(-1, -2))
    # a contact stands out of its frame: a uniform load (or a flat frame) has no location, so
    # the peak must exceed the frame's median, as well as zero, by the detection force
    median = np.median(frames.reshape(frames.shape[0], frames.shape[-2] * frames.shape[-1]), axis=1)
    found = (peak > model.detection_force) & (peak - median > model.detection_force)
    return frames, peak, arr.ndim == 2, found


def locate_centroid(
    frame: ArrayLike,
    *,
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> ContactEstimate:
    """Plain centroid of all elements, ``x = sum x_i f_i / sum f_i`` (negative noise included).

    Parameters
    ----------
    frame : array_like
        Calibrated frame(s), N per element (finite, ``|f|`` <= 1e6 N), shape
        ``(rows, cols)`` or ``(N, rows, cols)`` (``N`` >= 0).
    model, array, fingertip : TactileModel, TactileArray, Fingertip, optional
        The sensor, the array and the tip (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    ContactEstimate
        Floats for one frame, arrays of length ``N`` for a stack; not found where the peak
        is at most ``model.detection_force``, the total is not positive, or the estimate lies
        beyond :data:`~tactstiff.tactile.sensor.MAX_POSITION_MM` (a near-cancelling total).
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    frames, _, scalar, found = _prepare(frame, array, model, fingertip)
    arc, axial, total = _weighted_centroid(frames, array)
    return _estimate(arc, axial, frames, found & (total > 0), scalar, fingertip)


def locate_thresholded_centroid(
    frame: ArrayLike,
    threshold: float | None = None,
    *,
    subtract: bool = True,
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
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
        Calibrated frame(s), N per element (finite, ``|f|`` <= 1e6 N), shape
        ``(rows, cols)`` or ``(N, rows, cols)`` (``N`` >= 0).
    threshold : float, optional
        Fraction of the frame's peak element in [0, 1] (``< 1`` with ``subtract``); default
        ``model.threshold``.
    subtract : bool
        Weight by ``f_i - threshold * max(f)`` (True) or by ``f_i`` (False).
    model, array, fingertip : TactileModel, TactileArray, Fingertip, optional
        As :func:`locate_centroid` (default: the setup in force).

    Returns
    -------
    ContactEstimate
        As :func:`locate_centroid`.
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    check_model(model)
    subtract = v.flag("subtract", subtract)
    thr = model.threshold if threshold is None else threshold
    thr = float(v.in_closed_interval("threshold", thr, 0.0, 1.0))
    if subtract and thr >= 1.0:
        raise ValueError(f"threshold must be < 1 with subtract=True (got {thr:g})")
    frames, peak, scalar, found = _prepare(frame, array, model, fingertip)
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
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> ContactEstimate:
    """Centre of the largest element (resolution one pitch).

    ``frame``, ``model``, ``array`` and ``fingertip`` as in :func:`locate_centroid` (default:
    the setup in force); returns a :class:`ContactEstimate`.
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    frames, _, scalar, found = _prepare(frame, array, model, fingertip)
    rows_mm, cols_mm = element_centres_mm(array)
    idx = frames.reshape(frames.shape[0], array.rows * array.cols).argmax(axis=1)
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
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        delta = np.where(interior, 0.5 * (fm - fp) / curv, 0.0)
    return centres_mm[i] + np.clip(delta, -0.5, 0.5) * pitch_mm


def locate_fit(
    frame: ArrayLike,
    *,
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> ContactEstimate:
    """Sub-element parabolic interpolation about the peak of each marginal profile.

    The arc comes from the row sums, the axial position from the column sums: a parabola
    through the peak and its neighbours, vertex clipped to +-half a pitch; a peak on the
    border element is reported at that element's centre. ``frame``, ``model``, ``array`` and
    ``fingertip`` as in :func:`locate_centroid` (default: the setup in force); returns a
    :class:`ContactEstimate`.
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    frames, _, scalar, found = _prepare(frame, array, model, fingertip)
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
    """Dispatch to ``locate_<scheme>`` (one of :data:`SCHEMES`); ``kwargs`` pass through.

    ``frame`` as in :func:`locate_centroid`: ``(rows, cols)`` or ``(N, rows, cols)``, finite,
    ``|f|`` <= 1e6 N per element; an empty stack (``N`` = 0) gives an empty estimate.
    """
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
        Sensed contact angles on finger 1 and finger 2, degrees in [-90, 90]; broadcast
        together (and with ``angle_sigma_deg``).
    angle_sigma_deg : float, array_like or (float, float), optional
        Standard uncertainty of each sensed angle, degrees in [0, 180] (a pair: per finger).
        The estimate's ``sigma_deg`` comes only from this argument: not given (None), it is
        NaN (unknown).
        For the model's value pass
        :func:`tactstiff.tactile.analysis.contact_angle_sigma_deg` (the RMS angle error of the
        paper's thresholded centroid with read-out noise, a Monte Carlo over random contacts).

    Returns
    -------
    OrientationEstimate
        Floats for scalar input, else arrays of the broadcast shape.
    """
    a1 = v.in_closed_interval("angle_1_deg", angle_1_deg, -90.0, 90.0)
    a2 = v.in_closed_interval("angle_2_deg", angle_2_deg, -90.0, 90.0)
    if angle_sigma_deg is None:
        s1 = s2 = np.nan
        named = {}
    elif isinstance(angle_sigma_deg, tuple):
        if len(angle_sigma_deg) != 2:
            raise ValueError(
                f"angle_sigma_deg must be one value or a pair (finger 1, finger 2) "
                f"(got a tuple of {len(angle_sigma_deg)})"
            )
        s1, s2 = (_angle_sigma(s) for s in angle_sigma_deg)
        named = {"angle_sigma_deg[0]": s1, "angle_sigma_deg[1]": s2}
    else:
        s1 = s2 = _angle_sigma(angle_sigma_deg)
        named = {"angle_sigma_deg": s1}
    shape = v.broadcast(angle_1_deg=a1, angle_2_deg=a2, **named)[0].shape
    a1, a2 = np.broadcast_to(a1, shape), np.broadcast_to(a2, shape)
    xi = (a1 + a2) / 2
    sigma = np.sqrt(s1**2 + s2**2) / 2 * np.ones_like(xi)
    return OrientationEstimate(
        v.scalar_or_array(xi), v.scalar_or_array(sigma), v.scalar_or_array(a1 - a2)
    )


def _angle_sigma(value: ArrayLike) -> np.ndarray:
    return v.in_closed_interval("angle_sigma_deg", value, 0.0, 180.0)
