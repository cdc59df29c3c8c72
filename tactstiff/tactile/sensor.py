"""Tactile read-out, two-load calibration and the per-finger sensors (Sec. 4.2).

Read-out (Sec. 4.2, "gain and offset correction is applied"): per-element gain and offset
spread, additive read-out noise, ADC quantisation (and saturation), then the correction from a
two-load calibration (:func:`two_load_calibration`). Every random draw takes an ``rng``
argument (``numpy.random.Generator`` or seed); there is no global random state.

The geometry and the forward model (:mod:`.forward`) and the argument checks
(:mod:`.checks`) were split off; their public names are re-exported here, so
``tactstiff.tactile.sensor.ideal_frame`` or ``sensor.check_array`` work as before.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from numpy.typing import ArrayLike

from .. import validation as v
from ..params import Fingertip, TactileArray
from ..params import TactileModel as _Model
from ..setup import current
from .checks import (
    HERTZ_MAX_HALF_WIDTH_RATIO,
    MAX_ARRAY_SIDE,
    MAX_FORCE_N,
    MAX_FRAME_ELEMENTS,
    MAX_POSITION_MM,
    RNG,
    as_generator,
    check_array,
    check_contact_force,
    check_contacts,
    check_fingertip,
    check_force,
    check_frame_count,
    check_instance,
    check_model,
    check_position,
    check_rng,
    check_scalar,
    max_contact_force_n,
    resolve_parts,
)
from .forward import (
    MAX_SCAN_DURATION_S,
    KernelDerivation,
    RowModel,
    TactileDerivation,
    angle_deg_of_arc,
    angle_to_arc_mm,
    arc_mm_of_angle_rad,
    arc_to_angle_deg,
    derivation,
    element_centres_mm,
    hertz_half_width_mm,
    ideal_frame,
    kernel_derivation,
    line_contact_frames,
    row_model,
    scan_times,
)

__all__ = [
    "HERTZ_MAX_HALF_WIDTH_RATIO",
    "MAX_ARRAY_SIDE",
    "MAX_COUNTS",
    "MAX_FORCE_N",
    "MAX_FRAME_ELEMENTS",
    "MAX_POSITION_MM",
    "MAX_SCAN_DURATION_S",
    "MIN_CALIBRATION_STEP_N",
    "RNG",
    "KernelDerivation",
    "RowModel",
    "TactileDerivation",
    "TactileSensor",
    "angle_deg_of_arc",
    "angle_to_arc_mm",
    "arc_mm_of_angle_rad",
    "arc_to_angle_deg",
    "as_generator",
    "check_array",
    "check_contact_force",
    "check_contacts",
    "check_fingertip",
    "check_force",
    "check_frame_count",
    "check_instance",
    "check_model",
    "check_position",
    "check_rng",
    "check_scalar",
    "correct",
    "default_sensor",
    "derivation",
    "element_centres_mm",
    "hertz_half_width_mm",
    "ideal_frame",
    "kernel_derivation",
    "line_contact_frames",
    "make_sensor",
    "max_contact_force_n",
    "read_raw",
    "render_frame",
    "resolve_parts",
    "row_model",
    "scan_times",
    "two_load_calibration",
]

MAX_COUNTS = 2.0**32
"""Largest ADC reading :func:`two_load_calibration` accepts, counts (a 32-bit converter)."""

MIN_CALIBRATION_STEP_N = 1e-6
"""Smallest ``force_high - force_low`` of :func:`two_load_calibration`, N (keeps the
sensitivity finite)."""


# --- sensor read-out and calibration --------------------------------------------------------


@dataclass(frozen=True, eq=False)
class TactileSensor:
    """One physical array: true per-element gain/offset and their calibrated estimates.

    Attributes
    ----------
    gain : numpy.ndarray
        True relative gain of each element (``rows, cols``; nominal 1).
    offset : numpy.ndarray
        True unloaded reading of each element, ADC counts.
    gain_estimate, offset_estimate : numpy.ndarray
        The two-load calibration's estimates (:func:`two_load_calibration`).
    model : TactileModel
        Read-out parameters (noise, ADC, sensitivity); not given (None): the setup in force's
        when the sensor is made (:func:`tactstiff.setup.current`).
    """

    gain: np.ndarray
    offset: np.ndarray
    gain_estimate: np.ndarray
    offset_estimate: np.ndarray
    model: _Model = None  # type: ignore[assignment]  # None: the setup in force's, below

    def __post_init__(self) -> None:
        if self.model is None:
            object.__setattr__(self, "model", current().tactile_model)


def read_raw(
    forces: ArrayLike, sensor: TactileSensor, *, rng: RNG = None, noise: bool = True
) -> np.ndarray:
    """ADC readings of element forces: ``offset + gain * S * f + noise``, rounded and clipped.

    Parameters
    ----------
    forces : array_like
        Element forces, N, finite, shape ``(..., rows, cols)`` of the sensor. Any finite force
        reads: beyond the ADC's range it saturates (0 or ``adc_max``).
    sensor : TactileSensor
        The array read.
    rng : numpy.random.Generator, int or None
        Source of the read-out noise (an int seed >= 0; None: a fresh unseeded generator).
    noise : bool
        Add the read-out noise (quantisation and saturation always apply).

    Returns
    -------
    numpy.ndarray
        ADC counts in ``[0, adc_max]``, the shape of ``forces``.
    """
    check_instance("sensor", sensor, TactileSensor)
    f = v.trailing_shape("forces", v.as_real("forces", forces), sensor.gain.shape)
    noise = v.flag("noise", noise)
    check_rng(rng)
    m = sensor.model
    with np.errstate(over="ignore"):  # a huge force saturates the ADC (clipped below)
        raw = sensor.offset + sensor.gain * m.counts_per_newton * f
        if noise and m.noise_counts > 0:
            raw = raw + m.noise_counts * as_generator(rng).standard_normal(raw.shape)
    return np.clip(np.rint(raw), 0, m.adc_max)


def two_load_calibration(
    raw_low: ArrayLike, raw_high: ArrayLike, force_low: float, force_high: float
) -> tuple[np.ndarray, np.ndarray]:
    """Per-element gain and offset from readings at two known uniform loads (Sec. 4.2).

    ``S g = (r_high - r_low) / (f_high - f_low)``, ``o = r_low - S g f_low``, from the mean
    of the frames given at each load.

    Parameters
    ----------
    raw_low, raw_high : array_like
        ADC frames at each load, counts in [0, :data:`MAX_COUNTS`], shape ``(rows, cols)`` or
        ``(M, rows, cols)`` with ``M >= 1`` (averaged); the same frame shape for both, the
        mean of ``raw_high`` above that of ``raw_low`` at every element (sensitivity > 0).
    force_low, force_high : float
        The known per-element forces, N, in [0, :data:`MAX_FORCE_N`], ``force_high`` above
        ``force_low`` by at least :data:`MIN_CALIBRATION_STEP_N`.

    Returns
    -------
    sensitivity, offset : numpy.ndarray
        Counts per N of each element (``S g``) and its offset, counts, ``(rows, cols)``.
    """
    check_scalar("force_low", force_low)
    check_scalar("force_high", force_high)
    lo = float(check_force("force_low", force_low))
    hi = float(check_force("force_high", force_high))
    if not hi - lo >= MIN_CALIBRATION_STEP_N:
        raise ValueError(
            f"force_high must exceed force_low by at least {MIN_CALIBRATION_STEP_N:g} N "
            f"(got {hi:g} and {lo:g})"
        )
    r_lo = _calibration_frames("raw_low", raw_low)
    r_hi = _calibration_frames("raw_high", raw_high)
    if r_lo.shape[-2:] != r_hi.shape[-2:]:
        raise ValueError(
            f"raw_low (frame shape {r_lo.shape[-2:]}) and raw_high (frame shape "
            f"{r_hi.shape[-2:]}) must have the same frame shape"
        )
    r_lo = r_lo.mean(axis=0) if r_lo.ndim == 3 else r_lo
    r_hi = r_hi.mean(axis=0) if r_hi.ndim == 3 else r_hi
    flat = ~(r_hi > r_lo)
    if flat.any():
        first = tuple(int(i) for i in np.argwhere(flat)[0])
        raise ValueError(
            f"raw_high must read more than raw_low at every element ({int(flat.sum())} of "
            f"{flat.size} do not, first at {first}: a dead element or the loads swapped)"
        )
    sens = (r_hi - r_lo) / (hi - lo)
    return sens, r_lo - sens * lo


def _calibration_frames(name: str, raw: ArrayLike) -> np.ndarray:
    """ADC frames ``(rows, cols)`` or ``(M >= 1, rows, cols)`` in [0, MAX_COUNTS] counts."""
    arr = v.in_closed_interval(name, raw, 0.0, MAX_COUNTS)
    if arr.ndim not in (2, 3) or 0 in arr.shape:
        raise ValueError(
            f"{name} must have shape (rows, cols) or (M, rows, cols) with M, rows, cols >= 1 "
            f"(got shape {arr.shape})"
        )
    return arr


def make_sensor(
    rng: RNG = None, *, model: _Model | None = None, array: TactileArray | None = None
) -> TactileSensor:
    """Draw an array's gain/offset pattern and calibrate it from two known loads.

    Gains are log-normal (``sigma = model.gain_spread``), offsets normal; the calibration
    averages ``model.calibration_frames`` noisy frames unloaded and at
    ``model.calibration_force`` per element.

    Parameters
    ----------
    rng : numpy.random.Generator, int or None
        Source of the pattern and the calibration noise (an int seed >= 0).
    model : TactileModel, optional
        Read-out parameters (default: the setup in force, :func:`tactstiff.setup.current`).
    array : TactileArray, optional
        The array's size (its ``calibration_frames`` frames must fit
        :data:`MAX_FRAME_ELEMENTS`; default: the setup in force).

    Returns
    -------
    TactileSensor
        Gains, offsets and their estimates of shape ``(rows, cols)``.
    """
    s = current()
    model = s.tactile_model if model is None else model
    array = s.tactile_array if array is None else array
    check_model(model)
    check_array(array)
    check_frame_count("model.calibration_frames", model.calibration_frames, array)
    gen = as_generator(rng)
    shape = (array.rows, array.cols)
    gain = np.exp(model.gain_spread * gen.standard_normal(shape))
    offset = model.offset_mean_counts + model.offset_spread_counts * gen.standard_normal(shape)
    uncal = TactileSensor(gain, offset, np.ones(shape), offset, model)
    frames = (model.calibration_frames, *shape)
    low = read_raw(np.zeros(frames), uncal, rng=gen)
    high = read_raw(np.full(frames, model.calibration_force), uncal, rng=gen)
    sens, off = two_load_calibration(low, high, 0.0, model.calibration_force)
    est = sens / model.counts_per_newton
    for a in (gain, offset, est, off):
        a.flags.writeable = False
    return TactileSensor(gain, offset, est, off, model)


def default_sensor(
    finger: int = 1, model: _Model | None = None, array: TactileArray | None = None
) -> TactileSensor:
    """The reproducible sensor of finger 1 or 2 (seed ``model.sensor_seed + finger - 1``).

    ``finger`` the integer 1 or 2; ``model`` and ``array`` default: the setup in force
    (:func:`tactstiff.setup.current`). Cached per ``(finger, model, array)`` (the defaults
    resolved): the same object on every call.
    """
    s = current()
    model = s.tactile_model if model is None else model
    array = s.tactile_array if array is None else array
    finger = v.integer("finger", finger, 1, 2, why="the hand's two fingers")
    check_model(model)
    check_array(array)
    return _default_sensor(finger, model, array)


@cache
def _default_sensor(finger: int, model: _Model, array: TactileArray) -> TactileSensor:
    return make_sensor(model.sensor_seed + finger - 1, model=model, array=array)


def correct(raw: ArrayLike, sensor: TactileSensor) -> np.ndarray:
    """Gain and offset correction: element forces, N, from ADC frames (Sec. 4.2).

    ``raw`` ADC counts in ``[0, adc_max]`` of the sensor's model, shape ``(..., rows, cols)``
    of the sensor; returns element forces, N, of the same shape.
    """
    check_instance("sensor", sensor, TactileSensor)
    m = sensor.model
    counts = v.in_closed_interval("raw", raw, 0.0, float(m.adc_max))
    counts = v.trailing_shape("raw", counts, sensor.gain_estimate.shape)
    return (counts - sensor.offset_estimate) / (sensor.gain_estimate * m.counts_per_newton)


def render_frame(
    arc_mm: ArrayLike,
    axial_mm: ArrayLike,
    force_n: ArrayLike,
    *,
    noise: bool = True,
    rng: RNG = None,
    sensor: TactileSensor | None = None,
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> np.ndarray:
    """A calibrated tactile frame of a line contact, N per element (Sec. 4.2).

    Parameters
    ----------
    arc_mm, axial_mm : float or array_like
        Contact position, mm from the array centre, arc measured on the sensing layer
        (contact angle ``arc / 13.3 mm``), ``|.|`` <= :data:`MAX_POSITION_MM`; broadcast with
        ``force_n``.
    force_n : float or array_like
        Normal contact force, N, in [0, :func:`max_contact_force_n`] (41 N on the paper's tip).
    noise : bool
        True: the full read-out chain (gain/offset spread, read-out noise, ADC, two-load
        correction). False: the ideal element forces (:func:`ideal_frame`).
    rng : numpy.random.Generator, int or None
        Read-out noise source (an int seed >= 0; None: fresh unseeded generator).
    sensor : TactileSensor, optional
        The array (default: :func:`default_sensor` of finger 1 for ``model``); its frame shape
        must be ``array``'s.
    model, array, fingertip : TactileModel, TactileArray, Fingertip, optional
        The sensor's model, the array and the tip (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    numpy.ndarray
        ``(rows, cols)`` for scalar input, ``(N, rows, cols)`` for arrays of contacts.
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    noise = v.flag("noise", noise)
    check_rng(rng)
    check_array(array)
    if sensor is not None:
        check_instance("sensor", sensor, TactileSensor)
        if sensor.gain.shape != (array.rows, array.cols):
            raise ValueError(
                f"sensor (frame shape {sensor.gain.shape}) does not match array "
                f"({array.rows} x {array.cols})"
            )
    frame = ideal_frame(arc_mm, axial_mm, force_n, model=model, array=array, fingertip=fingertip)
    if not noise:
        return frame
    sensor = default_sensor(1, model, array) if sensor is None else sensor
    return correct(read_raw(frame, sensor, rng=rng), sensor)
