"""Recorded tactile frames: read a recording, localise each frame, write the estimates (Sec. 4.2).

The package's localisation schemes (:func:`tactstiff.tactile.locate`) applied to frames from a
file rather than from the forward model, so a recording of a real 8 x 8 array
(:data:`tactstiff.params.TACTILE_ARRAY`, 2 mm pitch, scanned at 25 Hz) can be run through the
paper's thresholded centroid. The sensor (its array's shape and scan rate, its model's
threshold and nominal force) is the setup in force's (:func:`tactstiff.setup.current`), read at
call time: the paper's 8 x 8 at 25 Hz unless another setup is in force.

Frame files (:func:`read_frames`)
---------------------------------
Rows of the array run around the fingertip's circumference (arc), columns along its axis, as
everywhere in :mod:`tactstiff.tactile`; a frame is ``(rows, cols)`` = ``(8, 8)``.

``.npy``
    A numpy array of float or integer dtype, shape ``(N, rows, cols)`` (``N >= 1`` frames) or
    ``(rows, cols)`` (one frame). Object, complex, string, bool, structured and datetime
    dtypes are refused; the file must hold exactly the bytes its header promises.
``.csv``
    UTF-8 text (a byte-order mark is allowed), one frame a row, a header row naming the
    columns: optionally ``time_s`` first (the frame's time, s), then ``e_<row>_<col>`` for
    every element in row-major order::

        time_s,e_0_0,e_0_1,...,e_0_7,e_1_0,...,e_7_7
        0,0.0012,0.0031,...
        0.04,...

    The array's rows and columns are read from the header (the largest ``<row>`` and
    ``<col>`` plus one), and must be the sensor's. Spaces around header names and cells are
    ignored, and so are empty lines (as :class:`csv.DictReader` does); every other row must
    have one number (Python ``float`` syntax) per header field.

Values are element forces, N, or raw ADC counts with a calibration (below). Every value must
be finite. A ``time_s`` column, or a separate timestamps file (``read_frames(path,
timestamps=PATH)``: a ``.npy`` array of shape ``(N,)`` or a one-column CSV with the header
``time_s``), must be finite and strictly increasing, one time per frame; without either, frame
``k`` is taken at ``k / 25 Hz`` (the scan rate of the setup in force, the paper's 25 Hz). A frames
file with its own ``time_s`` column and a separate timestamps file is refused (ambiguous).

Calibration files (:func:`read_calibration`, :func:`write_calibration`)
-----------------------------------------------------------------------
A ``.npz`` (numpy zip archive) holding the arrays ``sensitivity`` (counts per N, every element
finite and > 0) and ``offset`` (counts, finite), each of shape ``(rows, cols)``: what
:func:`tactstiff.tactile.two_load_calibration` returns (Sec. 4.2: "gain and offset correction
is applied"). Other arrays in the archive are ignored. With a calibration, a frame of counts
``c`` becomes element forces ``(c - offset) / sensitivity``, N; without one, the frames are
taken as element forces, N, already (raw counts without a calibration are not detected).

Estimates (:func:`write_estimates`)
-----------------------------------
A CSV written by :func:`tactstiff.io.write_csv` (10 significant digits; ``nan`` where no
contact was found; ``found`` is ``true``/``false``) with the columns :data:`ESTIMATE_COLUMNS`
``time_s, arc_mm, axial_mm, angle_deg, force_n, found``, and its JSON sidecar
``<name>.json`` holding :attr:`RecordingEstimates.parameters` (scheme, threshold, source and
calibration files, time source, frame count).

Errors: a bad file gives one ``ValueError`` whose one-line message starts with the file's
name (and, for a CSV, the line and field), and nothing is returned or written; a bad argument
gives a ``ValueError`` (or ``TypeError`` for the wrong kind of object) naming the argument.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from . import io
from . import validation as v
from .frame_files import (
    array_source,
    check_calibration,
    check_frames,
    check_suffix,
    check_times,
    file_label,
    npy_bytes,
    npz_bytes,
    path_arg,
    read_calibration_npz,
    read_frames_csv,
    read_frames_npy,
    read_timestamps,
    time_where,
)
from .frame_files import frame_shape as frame_shape
from .frame_files import max_frames as max_frames
from .setup import current
from .tactile import SCHEMES, default_sensor, ideal_frame, locate, read_raw, render_frame
from .tactile.sensor import MAX_FORCE_N

PathLike = str | os.PathLike
"""What every path argument accepts."""


MAX_EXAMPLE_FRAMES = 100_000
"""Most frames :func:`write_example` renders (an example, not a data set: run time)."""

FRAME_SUFFIXES = (".npy", ".csv")
"""File types :func:`read_frames` and :func:`write_example` accept."""

ESTIMATE_COLUMNS = ("time_s", "arc_mm", "axial_mm", "angle_deg", "force_n", "found")
"""Columns of the estimates CSV, in order (s, mm, mm, degrees, N, bool)."""

EXAMPLE_ARC_MM = (-4.0, 4.0)
"""First and last arc of the example's rolling contact, mm on the sensing layer."""

EXAMPLE_AXIAL_MM = -1.0
"""Axial position of the example's contact, mm from the array centre."""


def example_force_n() -> float:
    """Normal force of the example's contact, N: the nominal grasp force of the setup in
    force's model (:func:`tactstiff.setup.current`; the paper's 2 N)."""
    return current().tactile_model.nominal_force


# --- containers -----------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Recording:
    """A recording of tactile frames (Sec. 4.2), as read by :func:`read_frames`.

    Attributes
    ----------
    frames : numpy.ndarray
        ``(N, rows, cols)`` floats, ``N >= 1``, read-only: element forces, N, or raw ADC counts
        (to be converted with a calibration by :func:`locate_recording`).
    time_s : numpy.ndarray or None
        ``(N,)`` frame times, s, finite and strictly increasing (read-only), or None if the
        file gives none.
    source : pathlib.Path or None
        The frames file (None for a recording built in memory).
    timestamps_source : pathlib.Path or None
        The separate timestamps file, if the times came from one.
    """

    frames: np.ndarray
    time_s: np.ndarray | None = None
    source: Path | None = None
    timestamps_source: Path | None = None

    def __post_init__(self) -> None:
        frames = check_frames(v.as_real("frames", self.frames).copy(), "frames: ")
        frames.flags.writeable = False
        object.__setattr__(self, "frames", frames)
        if self.time_s is not None:
            times = v.as_real("time_s", self.time_s).copy()
            if times.ndim != 1:
                raise ValueError(f"time_s must have shape (N,) (got shape {times.shape})")
            check_times(times, len(frames), "time_s: ", time_where(None), "frames")
            times.flags.writeable = False
            object.__setattr__(self, "time_s", times)
        for name in ("source", "timestamps_source"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, Path(path_arg(name, value)))

    @property
    def n_frames(self) -> int:
        """Number of frames ``N``."""
        return int(self.frames.shape[0])


@dataclass(frozen=True, eq=False)
class Calibration:
    """Per-element gain and offset of the array (Sec. 4.2), as read by :func:`read_calibration`.

    Attributes
    ----------
    sensitivity : numpy.ndarray
        Counts per N of each element, ``(rows, cols)``, finite and > 0 (read-only).
    offset : numpy.ndarray
        Unloaded reading of each element, counts, ``(rows, cols)``, finite (read-only).
    source : pathlib.Path or None
        The calibration file (None for one built in memory).
    """

    sensitivity: np.ndarray
    offset: np.ndarray
    source: Path | None = None

    def __post_init__(self) -> None:
        sens, off = check_calibration(
            v.as_real("sensitivity", self.sensitivity), v.as_real("offset", self.offset), ""
        )
        for name, arr in (("sensitivity", sens), ("offset", off)):
            arr = arr.copy()
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        if self.source is not None:
            object.__setattr__(self, "source", Path(path_arg("source", self.source)))

    def forces(self, counts: ArrayLike) -> np.ndarray:
        """Element forces, N, of frames of ADC counts: ``(counts - offset) / sensitivity``.

        ``counts`` of shape ``(..., rows, cols)``; no range check (see
        :func:`locate_recording`).
        """
        counts = v.trailing_shape("counts", v.as_real("counts", counts), frame_shape())
        with np.errstate(over="ignore", invalid="ignore"):
            return (counts - self.offset) / self.sensitivity


@dataclass(frozen=True, eq=False)
class RecordingEstimates:
    """Contact estimates of every frame of a recording (Sec. 4.2), from :func:`locate_recording`.

    Attributes
    ----------
    time_s : numpy.ndarray
        ``(N,)`` frame times, s: the recording's, else ``k / 25 Hz`` (see
        ``parameters["time_source"]``).
    arc_mm, axial_mm : numpy.ndarray
        ``(N,)`` estimated contact position on the sensing layer, mm from the array centre
        (arc around the circumference, axial along the cylinder; NaN where not found).
    angle_deg : numpy.ndarray
        ``(N,)`` contact angle on the tip, ``arc / R_s``, degrees (NaN where not found).
    force_n : numpy.ndarray
        ``(N,)`` total force seen by the array (the frame's sum), N.
    found : numpy.ndarray
        ``(N,)`` bool: a contact was detected (see :class:`tactstiff.tactile.ContactEstimate`).
    scheme : str
        The localisation scheme (one of :data:`tactstiff.tactile.SCHEMES`).
    parameters : dict
        ``scheme``, ``threshold`` (the fraction of the peak used; None for the other schemes),
        ``source`` (frames file or None), ``calibration`` (file, ``"in memory"`` or None),
        ``timestamps`` (file or None), ``time_source`` (in words), ``n_frames``,
        ``paper_section``; the JSON sidecar of :func:`write_estimates`.
    """

    time_s: np.ndarray
    arc_mm: np.ndarray
    axial_mm: np.ndarray
    angle_deg: np.ndarray
    force_n: np.ndarray
    found: np.ndarray
    scheme: str
    parameters: dict[str, Any]

    def columns(self) -> dict[str, np.ndarray]:
        """The estimates CSV's columns :data:`ESTIMATE_COLUMNS`, name -> ``(N,)`` array."""
        return {name: getattr(self, name) for name in ESTIMATE_COLUMNS}

    def summary(self) -> str:
        """A few lines: frames, found fraction, position and angle mean and range, force."""
        n = len(self.found)
        found = self.found
        k = int(found.sum())
        span = float(self.time_s[-1] - self.time_s[0]) if n else 0.0
        thr = self.parameters.get("threshold")
        scheme = self.scheme + (f" (threshold {thr:g} of the peak)" if thr is not None else "")
        cal = self.parameters.get("calibration")
        lines = [
            f"{self.parameters.get('source') or 'recording'}: {n} frames over {span:.3f} s "
            f"(time: {self.parameters.get('time_source')})",
            f"scheme {scheme}; "
            + (f"calibration {cal}" if cal else "no calibration (frames read as forces, N)"),
            f"contact found in {k} of {n} frames ({100.0 * k / n if n else 0.0:.1f} %)",
        ]
        if k:
            for label, values, unit in (
                ("arc", self.arc_mm, "mm"),
                ("axial", self.axial_mm, "mm"),
                ("angle", self.angle_deg, "deg"),
            ):
                x = values[found]
                lines.append(
                    f"{label:<6}mean {x.mean():+.3f} {unit}, range [{x.min():+.3f}, "
                    f"{x.max():+.3f}] {unit} (found frames)"
                )
        else:
            lines.append("no contact found: no position statistics")
        f = self.force_n if n else np.zeros(1)
        lines.append(
            f"{'force':<6}mean {f.mean():.3f} N, range [{f.min():.3f}, {f.max():.3f}] N "
            "(all frames; Sec. 4.2)"
        )
        return "\n".join(lines)


# --- reading --------------------------------------------------------------------------------


def read_frames(path: PathLike, timestamps: PathLike | None = None) -> Recording:
    """Read a recording of tactile frames from a ``.npy`` or ``.csv`` file (Sec. 4.2).

    Parameters
    ----------
    path : str or os.PathLike
        The frames file; its format is in the module docstring. Frames must be
        ``(rows, cols)`` of the setup in force's array (:func:`frame_shape`; (8, 8) for the
        paper's), finite, at least one and at most :func:`max_frames`.
    timestamps : str or os.PathLike, optional
        A separate timestamps file: ``.npy`` of shape ``(N,)`` or a one-column CSV
        ``time_s``; finite, strictly increasing, s, one per frame. Refused if the frames CSV
        has its own ``time_s`` column.

    Returns
    -------
    Recording
        The frames as floats (counts or N, as written) and their times, s (or None).

    Raises
    ------
    ValueError
        One line naming the file (and the CSV line and field): missing or unreadable file,
        wrong suffix, dtype, ndim or shape, a frame shape other than the sensor's, NaN or
        infinity, no frames, a truncated file or row, a non-numeric cell, timestamps not
        strictly increasing or of the wrong length.
    """
    path = Path(path_arg("path", path))
    tpath = None if timestamps is None else Path(path_arg("timestamps", timestamps))
    label = file_label(path)
    suffix = check_suffix(path, FRAME_SUFFIXES, label)
    if tpath is not None:
        check_suffix(tpath, (".npy", ".csv"), file_label(tpath))
    if suffix == ".npy":
        frames, times = read_frames_npy(path, label), None
    else:
        frames, times = read_frames_csv(path, label)
    if tpath is not None:
        if times is not None:
            raise ValueError(
                f"{file_label(tpath)}: the frames file {label} has its own time_s column; give "
                "the times once"
            )
        times = read_timestamps(tpath, len(frames), label)
    return Recording(frames, times, path, tpath)


def read_calibration(path: PathLike) -> Calibration:
    """Read a per-element gain and offset calibration from a ``.npz`` file (Sec. 4.2).

    Parameters
    ----------
    path : str or os.PathLike
        A numpy ``.npz`` archive with the arrays ``sensitivity`` (counts per N, > 0) and
        ``offset`` (counts), each ``(rows, cols)`` of the sensor's array, float or integer,
        finite (what :func:`tactstiff.tactile.two_load_calibration` returns; other arrays
        are ignored).

    Returns
    -------
    Calibration

    Raises
    ------
    ValueError
        One line naming the file: missing, not a ``.npz``, not a zip archive, an array
        missing, truncated, of the wrong dtype or shape, not finite, a sensitivity <= 0.
    """
    path = Path(path_arg("path", path))
    label = file_label(path)
    check_suffix(path, (".npz",), label)
    sens, off = read_calibration_npz(path, label)
    return Calibration(sens, off, path)


# --- writing --------------------------------------------------------------------------------


def write_calibration(path: PathLike, sensitivity: ArrayLike, offset: ArrayLike) -> Path:
    """Write a calibration ``.npz`` (``sensitivity``, counts per N; ``offset``, counts).

    Written atomically (:func:`tactstiff.io.atomic_write_bytes`) from an in-memory archive
    with fixed member time stamps, so the same arrays give byte-identical files; it reads back
    with :func:`read_calibration` and ``numpy.load``.

    Parameters
    ----------
    path : str or os.PathLike
        Destination, ending in ``.npz``.
    sensitivity, offset : array_like
        ``(rows, cols)`` of the sensor's array, finite; ``sensitivity`` > 0 (as returned by
        :func:`tactstiff.tactile.two_load_calibration`).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = Path(path_arg("path", path))
    check_suffix(path, (".npz",), "path " + file_label(path))
    sens, off = check_calibration(
        v.as_real("sensitivity", sensitivity), v.as_real("offset", offset), ""
    )
    return io.atomic_write_bytes(path, npz_bytes({"sensitivity": sens, "offset": off}))


def write_estimates(path: PathLike, estimates: RecordingEstimates) -> Path:
    """Write the estimates as CSV (:data:`ESTIMATE_COLUMNS`) and its JSON sidecar.

    Through :func:`tactstiff.io.write_csv`: atomic, 10 significant digits, ``nan`` where no
    contact was found, ``found`` as ``true``/``false``; the sidecar ``<name>.json`` records
    ``estimates.parameters``.

    Parameters
    ----------
    path : str or os.PathLike
        Destination, ending in ``.csv``.
    estimates : RecordingEstimates

    Returns
    -------
    pathlib.Path
        The CSV written.
    """
    path = Path(path_arg("path", path))
    v.instance("estimates", estimates, RecordingEstimates, "locate_recording")
    check_suffix(path, (".csv",), "path " + file_label(path))
    return io.write_csv(path, estimates.columns(), parameters=estimates.parameters)


def example_contacts(n_frames: int = 50) -> dict[str, np.ndarray]:
    """The known contact trajectory of :func:`write_example`: a contact rolling across the array.

    Arc from -4 to +4 mm (evenly, on the sensing layer), axial -1 mm, 2 N
    (:func:`example_force_n`), one frame per 25 Hz scan (Sec. 4.2; the force and the scan rate
    of the setup in force, :func:`tactstiff.setup.current`).

    Parameters
    ----------
    n_frames : int
        Frames, 1 to :data:`MAX_EXAMPLE_FRAMES`.

    Returns
    -------
    dict
        ``time_s`` (s), ``arc_mm``, ``axial_mm`` (mm), ``force_n`` (N), each ``(n_frames,)``.
    """
    n = v.integer("n_frames", n_frames, 1, MAX_EXAMPLE_FRAMES, why="an example: run time")
    return {
        "time_s": np.arange(n) / current().tactile_array.scan_rate,
        "arc_mm": np.linspace(*EXAMPLE_ARC_MM, n),
        "axial_mm": np.full(n, EXAMPLE_AXIAL_MM),
        "force_n": np.full(n, example_force_n()),
    }


def example_calibration_path(path: PathLike) -> Path:
    """Where :func:`write_example` with ``raw=True`` puts the calibration, beside ``path``.

    ``<stem>.calibration.npz``: ``rec.npy`` -> ``rec.calibration.npz``.
    """
    path = Path(path_arg("path", path))
    return path.with_name(f"{path.stem}.calibration.npz")


def write_example(path: PathLike, *, n_frames: int = 50, seed: int = 0, raw: bool = False) -> Path:
    """Write an example recording made by the package's own sensor model (Sec. 4.2).

    The contact of :func:`example_contacts` (arc -4 to +4 mm, axial -1 mm, 2 N, 25 Hz) is
    rendered through the full read-out chain of the default sensor of finger 1 (gain and
    offset spread, read-out noise drawn from ``seed``, 8-bit ADC; the setup in force's sensor,
    :func:`tactstiff.setup.current`): with ``raw=False`` the
    calibrated element forces, N (:func:`tactstiff.tactile.render_frame` with
    ``rng=seed``); with ``raw=True`` the ADC counts (:func:`tactstiff.tactile.read_raw`,
    stored as integers) and, beside them at :func:`example_calibration_path`, the sensor's
    calibration: its own two-load calibration (:func:`tactstiff.tactile.two_load_calibration`
    as the sensor stores it, ``sensitivity = gain_estimate * counts_per_newton``, ``offset =
    offset_estimate``), so ``(counts - offset) / sensitivity`` reproduces the ``raw=False``
    frames of the same seed. The same arguments give byte-identical files.

    Parameters
    ----------
    path : str or os.PathLike
        Destination: ``.npy`` (``(N, rows, cols)``) or ``.csv`` (with ``time_s``; written by
        :func:`tactstiff.io.write_csv`, 10 significant digits, with a JSON sidecar
        ``<name>.json`` recording the trajectory and seed).
    n_frames : int
        Frames, 1 to :data:`MAX_EXAMPLE_FRAMES`.
    seed : int
        Read-out noise seed, >= 0.
    raw : bool
        Write ADC counts and the calibration file instead of element forces.

    Returns
    -------
    pathlib.Path
        The frames file (with ``raw=True`` the calibration is at
        ``example_calibration_path(path)``).
    """
    path = Path(path_arg("path", path))
    suffix = check_suffix(path, FRAME_SUFFIXES, "path " + file_label(path))
    contacts = example_contacts(n_frames)
    seed = v.integer("seed", seed, 0, 2**63 - 1, why="a noise seed")
    raw = v.flag("raw", raw)
    arc, axial, force = contacts["arc_mm"], contacts["axial_mm"], contacts["force_n"]
    if raw:
        sensor = default_sensor(1)
        frames = read_raw(ideal_frame(arc, axial, force), sensor, rng=seed).astype(np.int64)
        sensitivity = sensor.gain_estimate * sensor.model.counts_per_newton
        write_calibration(example_calibration_path(path), sensitivity, sensor.offset_estimate)
    else:
        frames = render_frame(arc, axial, force, rng=seed)
    if suffix == ".npy":
        return io.atomic_write_bytes(path, npy_bytes(frames))
    columns = {"time_s": contacts["time_s"]}
    rows, cols = frame_shape()
    for r in range(rows):
        for c in range(cols):
            columns[f"e_{r}_{c}"] = frames[:, r, c]
    parameters = {
        "what": "example tactile recording (tactstiff.recordings.write_example, Sec. 4.2)",
        "units": "ADC counts" if raw else "element forces, N",
        "calibration": example_calibration_path(path).name if raw else None,
        "n_frames": len(frames),
        "seed": seed,
        "raw": raw,
        "arc_mm": list(EXAMPLE_ARC_MM),
        "axial_mm": EXAMPLE_AXIAL_MM,
        "force_n": example_force_n(),
        "scan_rate_hz": current().tactile_array.scan_rate,
        "sensor": "default_sensor(1)",
    }
    return io.write_csv(path, columns, parameters=parameters)


# --- localisation ---------------------------------------------------------------------------


def locate_recording(
    recording: Recording,
    *,
    scheme: str = "thresholded_centroid",
    threshold: float | None = None,
    calibration: Calibration | tuple[ArrayLike, ArrayLike] | None = None,
) -> RecordingEstimates:
    """Localise the contact in every frame of a recording (Sec. 4.2).

    Each frame goes through :func:`tactstiff.tactile.locate` on its own, so a frame's estimate
    is exactly that of ``locate(frame)`` and does not depend on the other frames of the file
    (a stacked call's matrix product can differ in the last bit with the stack's length);
    about 50 us per frame.

    Parameters
    ----------
    recording : Recording
        From :func:`read_frames` (or built in memory).
    scheme : str
        One of :data:`tactstiff.tactile.SCHEMES` (default the paper's thresholded centroid).
    threshold : float, optional
        Thresholded centroid only: fraction of the frame's peak in [0, 1) (default the
        threshold of the setup in force's model, :func:`tactstiff.setup.current`; the paper's
        0.3); refused with any other scheme.
    calibration : Calibration or (sensitivity, offset), optional
        Convert the frames from ADC counts to element forces, ``(counts - offset) /
        sensitivity``, N (a :func:`read_calibration` result, or the pair that
        :func:`tactstiff.tactile.two_load_calibration` returns). Without one, the frames are
        element forces, N.

    Returns
    -------
    RecordingEstimates
        Times are the recording's, else ``k / scan_rate`` of the setup in force's array (the
        paper's 25 Hz), as ``parameters["time_source"]`` says.

    Raises
    ------
    ValueError
        A bad scheme or threshold (named), or element forces (after calibration) not finite or
        beyond +-1e6 N (naming the recording's file).
    """
    v.instance("recording", recording, Recording, "read_frames")
    kwargs = _scheme_kwargs(scheme, threshold)
    cal = _as_calibration(calibration)
    forces = _element_forces(recording, cal)
    n = recording.n_frames
    arc, axial, angle, force = (np.empty(n) for _ in range(4))
    found = np.empty(n, dtype=bool)
    for k in range(n):
        est = locate(forces[k], scheme, **kwargs)
        arc[k], axial[k], angle[k] = est.arc_mm, est.axial_mm, est.angle_deg
        force[k], found[k] = est.force_n, est.found
    if recording.time_s is not None:
        times = recording.time_s.copy()
        if recording.timestamps_source is not None:
            time_source = f"timestamps file {recording.timestamps_source}"
        else:
            time_source = "the recording's time_s column"
    else:
        rate = current().tactile_array.scan_rate
        time_source = f"frame index / {rate:g} Hz scan rate, {array_source()} (Sec. 4.2)"
        times = np.arange(n) / rate
    for a in (times, arc, axial, angle, force, found):
        a.flags.writeable = False
    thr = kwargs.get("threshold")
    parameters = {
        "scheme": scheme,
        "threshold": None if thr is None else float(thr),
        "source": None if recording.source is None else str(recording.source),
        "calibration": None if cal is None else str(cal.source or "in memory"),
        "timestamps": (
            None if recording.timestamps_source is None else str(recording.timestamps_source)
        ),
        "time_source": time_source,
        "n_frames": n,
        "paper_section": "4.2",
    }
    return RecordingEstimates(times, arc, axial, angle, force, found, scheme, parameters)


def locate_file(
    frames_path: PathLike,
    out_path: PathLike | None = None,
    *,
    scheme: str = "thresholded_centroid",
    threshold: float | None = None,
    timestamps_path: PathLike | None = None,
    calibration_path: PathLike | None = None,
) -> RecordingEstimates:
    """Read a recording, localise every frame, write the estimates CSV if asked (Sec. 4.2).

    :func:`read_frames`, :func:`read_calibration`, :func:`locate_recording`, then
    :func:`write_estimates`; every check runs before anything is written, so a failure leaves
    no output file.

    Parameters
    ----------
    frames_path : str or os.PathLike
        The frames file (``.npy`` or ``.csv``).
    out_path : str or os.PathLike, optional
        The estimates CSV (``.csv``; its sidecar ``<name>.json`` beside it); must not be one
        of the input files.
    scheme, threshold
        As :func:`locate_recording`.
    timestamps_path : str or os.PathLike, optional
        A separate timestamps file (see :func:`read_frames`).
    calibration_path : str or os.PathLike, optional
        A calibration ``.npz`` (see :func:`read_calibration`): the frames are ADC counts.

    Returns
    -------
    RecordingEstimates
    """
    frames_path = Path(path_arg("frames_path", frames_path))
    inputs = [frames_path]
    for name, p in (("timestamps_path", timestamps_path), ("calibration_path", calibration_path)):
        if p is not None:
            inputs.append(Path(path_arg(name, p)))
    out = None
    if out_path is not None:
        out = Path(path_arg("out_path", out_path))
        check_suffix(out, (".csv",), "out_path " + file_label(out))
        for target in (out, out.with_suffix(".json")):
            for p in inputs:
                if _same_file(target, p):
                    raise ValueError(
                        f"out_path {file_label(out)} would overwrite the input file {file_label(p)}"
                    )
    _scheme_kwargs(scheme, threshold)
    recording = read_frames(frames_path, timestamps=timestamps_path)
    calibration = None if calibration_path is None else read_calibration(calibration_path)
    estimates = locate_recording(
        recording, scheme=scheme, threshold=threshold, calibration=calibration
    )
    if out is not None:
        write_estimates(out, estimates)
    return estimates


# --- helpers --------------------------------------------------------------------------------


def _same_file(a: Path, b: Path) -> bool:
    try:
        if a.exists() and b.exists():
            return os.path.samefile(a, b)
    except OSError:
        pass
    return a.resolve() == b.resolve()


def _scheme_kwargs(scheme: object, threshold: object) -> dict[str, Any]:
    """``locate``'s keyword arguments for ``scheme``; ``threshold`` refused unless thresholded."""
    v.one_of("scheme", scheme, SCHEMES)
    if scheme != "thresholded_centroid":
        if threshold is not None:
            raise ValueError(
                f"threshold applies only to scheme 'thresholded_centroid' (got scheme "
                f"{scheme!r} with threshold {v.show(threshold)})"
            )
        return {}
    if threshold is None:
        return {"threshold": current().tactile_model.threshold}
    thr = v.scalar_in("threshold", threshold, 0.0, 1.0)
    if thr >= 1.0:
        raise ValueError(f"threshold must be < 1 (got {thr:g})")
    return {"threshold": thr}


def _as_calibration(calibration: object) -> Calibration | None:
    if calibration is None or isinstance(calibration, Calibration):
        return calibration
    if isinstance(calibration, tuple) and len(calibration) == 2:
        return Calibration(*calibration)
    raise TypeError(
        "calibration must be a Calibration from read_calibration or a (sensitivity, offset) "
        f"pair (got {v.show(calibration)})"
    )


def _element_forces(recording: Recording, cal: Calibration | None) -> np.ndarray:
    """The recording's element forces, N: converted with ``cal``, checked finite and in range."""
    who = file_label(recording.source) if recording.source is not None else "recording"
    if cal is None:
        forces, what = recording.frames, "reads"
        hint = " (raw ADC counts need a calibration)"
    else:
        forces, what = cal.forces(recording.frames), "reads, after calibration,"
        hint = f" (is the calibration{'' if cal.source is None else ' ' + file_label(cal.source)} "
        hint += "this array's?)"
    bad = ~(np.abs(forces) <= MAX_FORCE_N)
    if bad.any():
        k, r, c = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{who}: frame {k}, element ({r}, {c}) {what} {forces[k, r, c]:g} N, beyond "
            f"+-{MAX_FORCE_N:g} N{hint}"
        )
    return forces
