"""Contact sensing schemes of the controller and the tactile frame schedule (Sec. 5.1-5.2).

:class:`Sensing` names the ways the controller learns where the contacts are, and so the
object's orientation (eq 6). Trials store a scheme as its integer value (the ``sensing`` array
of :class:`~tactstiff.simulation.Trials`, plain ints in JSON); :data:`SENSING` maps the names
that :func:`~tactstiff.simulation.make_trials` and the command line accept to the members.
The tactile schemes scan the arrays at the tactile rate (:func:`frame_due`), one row after
another across the frame (:class:`ScanTiming`, :func:`row_times`), and, for scheme (a), smooth
the sensed orientation with the one-pole filter of :func:`filter_gain`.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike

from ..params import TACTILE_ARRAY, TACTILE_MODEL, TactileArray, TactileModel
from ..setup import current


class Sensing(IntEnum):
    """How the controller estimates the contact locations and the object orientation."""

    NONE = 0
    """No tactile sensing: the rolling model, started with contact at ``phi = 0`` when the
    grasp closes, as in the paper's Figure 5 experiment (Sec. 5.1)."""

    TACTILE_FILTERED = 1
    """Scheme (a): "the centroid signal was digitally filtered at 100 Hz using a one-pole low
    pass filter ... this contact centroid information was directly incorporated into the
    controller" (Sec. 5.2; the Figure 6 experiment, Sec. 5.1): the thresholded centroid of
    each delivered frame through the filter."""

    TACTILE_INTERPOLATED = 2
    """Scheme (b): "updates the tactile sensory information at 25 Hz, while using a small
    displacement model to interpolate between the sensed data points ... a model of the
    object which does not require a priori knowledge of the object width" (Sec. 5.2). Each
    delivered frame gives the orientation and, from the two sensed contacts and the tip
    centres, the contact separation ``r12``; between frames the orientation moves by
    ``r12 x (dc2 - dc1) / |r12|^2`` for the tip displacements ``dc`` since the frame
    (:func:`~.controller.small_displacement_rotation`)."""

    MODEL = 3
    """Scheme (c): "the pure model based scheme" (Sec. 5.2): rolling kinematics with the known
    object width (:func:`~.controller.rolling_rate`), advanced each servo period by the
    tips' displacement (the joint encoders), its offset taken from the first tactile frame
    after the grasp; it reads no frame after that."""

    PERFECT = 4
    """The true contact locations: a reference no sensor achieves (not in the paper)."""

    @property
    def uses_tactile(self) -> bool:
        """Whether the scheme scans the tactile arrays (schemes (a), (b) and (c), Sec. 5.2)."""
        return self in TACTILE_SCHEMES


TACTILE_SCHEMES = (Sensing.TACTILE_FILTERED, Sensing.TACTILE_INTERPOLATED, Sensing.MODEL)
"""The schemes that use tactile frames, in the paper's order (a), (b), (c) (Sec. 5.2)."""

SENSING = {scheme.name.lower(): scheme for scheme in Sensing}
"""Scheme names accepted by :func:`~tactstiff.simulation.make_trials` and the command line."""


def is_tactile(sensing: ArrayLike) -> np.ndarray:
    """Which trials use tactile frames (schemes (a), (b), (c) of Sec. 5.2).

    Parameters
    ----------
    sensing : array_like of int
        Scheme values of :class:`Sensing` (integers 0..4; a float only if integral), one per
        trial.

    Returns
    -------
    numpy.ndarray of bool
        Same shape as ``sensing``.

    Raises
    ------
    ValueError
        Naming ``sensing`` if it holds anything but :class:`Sensing` values.
    """
    return np.isin(scheme_codes("sensing", sensing), [int(scheme) for scheme in TACTILE_SCHEMES])


def scheme_codes(name: str, codes: ArrayLike) -> np.ndarray:
    """``codes`` as an int64 array of :class:`Sensing` values, or a ValueError naming ``name``.

    Parameters
    ----------
    name : str
        The argument's name, for the message.
    codes : array_like
        Integers (or integral floats) among the :class:`Sensing` values.

    Returns
    -------
    numpy.ndarray of int64
        Same shape as ``codes``.
    """
    values = [int(scheme) for scheme in Sensing]
    want = f"{name} must hold Sensing values, integers in {min(values)}..{max(values)}"
    arr = np.asarray(codes) if isinstance(codes, np.ndarray) else None
    if arr is None:
        try:
            arr = np.asarray(codes)
        except ValueError:  # ragged
            raise ValueError(f"{want} (got a ragged sequence)") from None
    if arr.dtype.kind in "iu":
        ok = np.isin(arr, values)
    elif arr.dtype.kind == "f" or (arr.dtype.kind == "O" and arr.size == 0):
        with np.errstate(invalid="ignore"):
            ok = np.isin(arr, values)  # NaN, infinity and fractions are no value
    else:
        raise ValueError(f"{want} (got dtype {arr.dtype})")
    if not ok.all():
        bad = arr.reshape(-1)[~ok.reshape(-1)][0].item()
        raise ValueError(f"{want} (got {bad!r})")
    return arr.astype(np.int64)


@dataclass(frozen=True)
class ScanTiming:
    """When the rows of a tactile frame are read (Sec. 4.2, 5.2).

    "Due to limitations in the tactile array scanning electronics and the time required for
    sensor signal processing, the rate for determining the contact locations is currently
    limited to 25 Hz" (Sec. 5.2): the array is multiplexed, so its rows are not read at one
    instant. Row ``r`` (of ``R``) of frame ``k`` is read at ``(k + f r / R) / rate``: the scan
    occupies the fraction ``f`` of the frame period, one row after another, the same row on
    both fingers at once. The finished frame reaches the controller
    ``tactile_latency_frames`` frame periods after its scan started (the model's
    ``tactile_latency_frames``, 1: when the next scan starts), so its rows are between
    ``(1 - f (R-1)/R)`` and 1 frame old when it arrives. The controller time-stamps a frame
    at the mean of its row times (:meth:`reference_offset`): a contact near the array's
    centre is read then.

    Attributes
    ----------
    scan_fraction : float
        ``f``: fraction of the frame period the scan of the rows occupies, in [0, 1].
        *Assumed* 1: the scanning electronics are what limit the rate (Sec. 5.2), so the
        rows are spread over the whole frame and the centroid is updated as the rows come
        in. ``f = 0`` is the snapshot model (every row read at the frame's start, one frame
        of latency); the sensitivity of the stiffness limits to ``f`` is
        :func:`tactstiff.simulation.stability.scan_sensitivity`.
    """

    scan_fraction: float = 1.0

    def __post_init__(self) -> None:
        if not 0.0 <= self.scan_fraction <= 1.0:
            raise ValueError(f"scan_fraction must lie in [0, 1] (got {self.scan_fraction!r})")

    def row_offsets(self, rows: int | None = None) -> np.ndarray:
        """Read time of each row after the frame's start, in frame periods: ``f r / R``.

        Parameters
        ----------
        rows : int, optional
            Rows of the array ``R`` (default: the array of the setup in force,
            :func:`tactstiff.setup.current`).

        Returns
        -------
        numpy.ndarray
            Shape ``(rows,)``, in ``[0, f)``.
        """
        rows = current().tactile_array.rows if rows is None else rows
        return self.scan_fraction * np.arange(rows) / rows

    def reference_offset(self, rows: int | None = None) -> float:
        """The frame's time stamp after its start, in frame periods: the mean row time,
        ``f (R - 1) / (2 R)``.

        Parameters
        ----------
        rows : int, optional
            Rows of the array ``R`` (default: the array of the setup in force,
            :func:`tactstiff.setup.current`).

        Returns
        -------
        float
        """
        rows = current().tactile_array.rows if rows is None else rows
        return float(self.scan_fraction * (rows - 1) / (2 * rows))


SCAN = ScanTiming()
"""The sensor's scan timing (:class:`ScanTiming`): rows spread over the whole frame."""

SNAPSHOT = ScanTiming(0.0)
"""Every row read at the frame's start: the timing of the one-axis sampled-data model
(:func:`~tactstiff.simulation.stability.spectral_radius`) and of the closed-form bound."""


def row_times(
    frame: ArrayLike, rate: ArrayLike, timing: ScanTiming = SCAN, rows: int | None = None
) -> np.ndarray:
    """Read times of the rows of tactile frame ``frame`` (s; :class:`ScanTiming`, Sec. 5.2).

    Parameters
    ----------
    frame : array_like of int
        Frame index ``k`` (frame ``k`` starts at ``k / rate``).
    rate : array_like of float
        Tactile frame rate, Hz.
    timing : ScanTiming
        When the rows are read.
    rows : int, optional
        Rows of the array (default: the array of the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    numpy.ndarray
        ``frame`` and ``rate`` broadcast, with a trailing axis of ``rows``.
    """
    rows = current().tactile_array.rows if rows is None else rows
    k = np.asarray(frame, dtype=float)[..., None]
    return (k + timing.row_offsets(rows)) / np.asarray(rate, dtype=float)[..., None]


def frame_due(tick: ArrayLike, rate: ArrayLike, servo_rate: float | None = None) -> np.ndarray:
    """Whether a tactile frame period starts at servo tick ``tick`` (Sec. 4.2, 5.2).

    Frame ``k`` starts at ``k / rate`` (its rows are then read over the frame,
    :class:`ScanTiming`); at the first servo tick at or after that time the controller
    receives the frame that started ``tactile_latency_frames`` periods earlier. Tick 0 always
    starts a frame.

    Parameters
    ----------
    tick : array_like of int
        Servo tick index (0 at the start of the run).
    rate : array_like of float
        Tactile scan rate, Hz.
    servo_rate : float, optional
        Servo rate, Hz (default: the hand's of the setup in force,
        :func:`tactstiff.setup.current`; the paper's 500 Hz, Sec. 4.1).

    Returns
    -------
    numpy.ndarray of bool
        ``tick`` and ``rate`` broadcast together.
    """
    servo_rate = current().hand.servo_rate if servo_rate is None else servo_rate
    tick = np.asarray(tick)
    now = np.floor(tick * rate / servo_rate + 1e-9)
    before = np.floor((tick - 1) * rate / servo_rate + 1e-9)
    return (now > before) | (tick == 0)


def filter_gain(servo_rate: float | None = None) -> float:
    """Per-tick gain ``alpha`` of scheme (a)'s one-pole centroid filter (Sec. 5.2).

    The filter steps ``y += alpha (x - y)`` once per servo tick;
    ``alpha = 1 - exp(-2 pi f_c / f_servo)`` for the cutoff ``f_c`` of
    :attr:`~tactstiff.params.TactileArray.centroid_filter_cutoff` of the array of the setup
    in force (:func:`tactstiff.setup.current`).

    Parameters
    ----------
    servo_rate : float, optional
        Servo rate, Hz (default: the hand's of the setup in force).

    Returns
    -------
    float
    """
    s = current()
    servo_rate = s.hand.servo_rate if servo_rate is None else servo_rate
    cutoff = s.tactile_array.centroid_filter_cutoff
    return float(1 - np.exp(-2 * np.pi * cutoff / servo_rate))


@dataclass(frozen=True)
class ArraySensor:
    """The tactile array the controller reads on each fingertip, and its read-out (Sec. 4.2).

    The simulation renders every row of this array from the contact at the row's read time,
    reads it out through the model's gain/offset pattern, noise, ADC and calibration
    (:func:`tactstiff.tactile.default_sensor` of this model and array) and localises it with
    the thresholded centroid. The default is the array and read-out of the setup in force
    (:func:`tactstiff.setup.current`, the paper's 8 x 8 / 2 mm array by default), taken when
    the sensor is made; the design study passes its own arrays.

    Attributes
    ----------
    array : tactstiff.params.TactileArray
        Rows, columns and pitch (1 to 64 elements per side; default: the setup in force's).
    model : tactstiff.params.TactileModel
        Read-out, threshold and detection force (default: the setup in force's).
    """

    array: TactileArray | None = None
    model: TactileModel | None = None

    def __post_init__(self) -> None:
        if self.array is None or self.model is None:
            s = current()
            if self.array is None:
                object.__setattr__(self, "array", s.tactile_array)
            if self.model is None:
                object.__setattr__(self, "model", s.tactile_model)
        if not isinstance(self.array, TactileArray) or not isinstance(self.model, TactileModel):
            raise TypeError("ArraySensor takes a TactileArray and a TactileModel")
        if not (1 <= self.array.rows <= 64 and 1 <= self.array.cols <= 64):
            raise ValueError(
                f"the array must have 1 to 64 rows and columns (got {self.array.rows} x "
                f"{self.array.cols})"
            )


PAPER_SENSOR = ArraySensor(TACTILE_ARRAY, TACTILE_MODEL)
"""The paper's 8 x 8 / 2 mm array with its read-out, whatever the setup in force (a
simulation's default is the setup's own, ``ArraySensor()``)."""
