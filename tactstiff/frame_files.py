"""Frame, timestamp and calibration files on disk: the readers and writers (Sec. 4.2).

The file formats of :mod:`tactstiff.recordings` (its module docstring describes them): the
``.npy`` and ``.csv`` frames readers (:func:`read_frames_npy`, :func:`read_frames_csv`), the
timestamps reader (:func:`read_timestamps`), the calibration ``.npz`` reader
(:func:`read_calibration_npz`), the in-memory ``.npy`` and ``.npz`` writers
(:func:`npy_bytes`, :func:`npz_bytes`; the files are written by :mod:`tactstiff.io`), and the
checks they and the recording containers share: the frame shape of the setup in force's array
(:func:`frame_shape`, (8, 8) for the paper's 8 x 8, Sec. 4.2), the frame limit
(:func:`max_frames`), finite frames, strictly increasing times, and the one-line
``ValueError`` messages naming the file (and, for a CSV, the line and field).
"""

from __future__ import annotations

import array
import csv
import math
import os
import re
import zipfile
from io import BytesIO
from pathlib import Path
from typing import IO, Any

import numpy as np
from numpy.lib import format as npy_format

from . import params
from . import validation as v
from .setup import current
from .tactile.sensor import MAX_COUNTS, MAX_FRAME_ELEMENTS


def frame_shape() -> tuple[int, int]:
    """Frame shape of the sensor's array, ``(rows, cols)``, of the setup in force
    (:func:`tactstiff.setup.current`; (8, 8) for the paper's, Sec. 4.2)."""
    array = current().tactile_array
    return (array.rows, array.cols)


def max_frames() -> int:
    """Most frames a recording may hold: :data:`~tactstiff.tactile.sensor.MAX_FRAME_ELEMENTS`
    over the elements of :func:`frame_shape` (10^6 frames of 8 x 8, 512 MB as floats: memory;
    11 h at 25 Hz)."""
    rows, cols = frame_shape()
    return MAX_FRAME_ELEMENTS // (rows * cols)


_ELEMENT = re.compile(r"e_([0-9]+)_([0-9]+)")
_NPY_VERSIONS = {
    (1, 0): npy_format.read_array_header_1_0,
    (2, 0): npy_format.read_array_header_2_0,
}
_ZIP_TIME = (1980, 1, 1, 0, 0, 0)  # fixed member time stamps: byte-identical archives


def array_source() -> str:
    """Where the sensor's array comes from, for messages and the estimates' time source."""
    if current().tactile_array == params.TACTILE_ARRAY:  # the paper's array: its outputs' label
        return "params.TACTILE_ARRAY"
    return "the configured [sensor]"


def path_arg(name: str, value: object) -> str | os.PathLike:
    """``value`` if it is a path (str or os.PathLike), else a ``TypeError`` naming ``name``."""
    if not isinstance(value, (str, os.PathLike)):
        raise TypeError(f"{name} must be a path (str or os.PathLike) (got {v.show(value)})")
    return value


def file_label(path: Path) -> str:
    """The file's name for a one-line message (repr if it holds control characters)."""
    text = str(path)
    return text if text.isprintable() else repr(text)


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if len(text) <= 200 else text[:197] + "..."


def check_suffix(path: Path, allowed: tuple[str, ...], label: str) -> str:
    """The file's suffix, lower case, if one of ``allowed``; else a ``ValueError``."""
    suffix = path.suffix.lower()
    if suffix not in allowed:
        raise ValueError(
            f"{label}: unsupported file type {path.suffix or '(none)'!r} (expected "
            f"{' or '.join(allowed)})"
        )
    return suffix


def _check_readable(path: Path, label: str) -> None:
    if not path.exists():
        raise ValueError(f"{label}: no such file")
    if not path.is_file():
        raise ValueError(f"{label}: not a regular file")


def check_frames(arr: np.ndarray, prefix: str) -> np.ndarray:
    """``arr`` as ``(N, rows, cols)`` of the sensor, 1 <= N <= max_frames(), every value finite."""
    if arr.ndim not in (2, 3):
        shape = frame_shape()
        raise ValueError(
            f"{prefix}frames must have shape (N, {shape[0]}, {shape[1]}) or {shape} (got "
            f"{arr.ndim}-d shape {arr.shape})"
        )
    _check_frame_shape(arr.shape, prefix)
    frames = arr[None] if arr.ndim == 2 else arr
    bad = ~np.isfinite(frames)
    if bad.any():
        k, r, c = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(f"{prefix}frame {k}, element ({r}, {c}) is {frames[k, r, c]} (not finite)")
    return frames


def _check_frame_shape(shape: tuple[int, ...], prefix: str) -> None:
    """Shape checks that need no data: sensor frame shape, at least one frame, memory."""
    rows, cols = frame_shape()
    if tuple(shape[-2:]) != (rows, cols):
        raise ValueError(
            f"{prefix}frames are {shape[-2]} x {shape[-1]} elements (shape {tuple(shape)}), the "
            f"sensor's array is {rows} x {cols} ({array_source()}; "
            "another array: --config with its [sensor] rows and cols)"
        )
    n = 1 if len(shape) == 2 else shape[0]
    if n == 0:
        raise ValueError(f"{prefix}no frames (shape {tuple(shape)})")
    limit = max_frames()
    if n > limit:
        raise ValueError(f"{prefix}{n} frames, more than {limit} (memory)")


def check_times(times: np.ndarray, n: int, prefix: str, where: Any, frames_name: str) -> None:
    """Finite, strictly increasing, one per frame; ``where(k)`` names entry ``k``."""
    bad = ~np.isfinite(times)
    if bad.any():
        k = int(np.argmax(bad))
        raise ValueError(f"{prefix}{where(k)}: time {times[k]} is not finite")
    if len(times) != n:
        raise ValueError(f"{prefix}{len(times)} timestamps for {n} frames of {frames_name}")
    steps = np.diff(times)
    if (steps <= 0).any():
        k = int(np.argmax(steps <= 0)) + 1
        raise ValueError(
            f"{prefix}{where(k)}: times must increase strictly ({times[k]:g} s after "
            f"{times[k - 1]:g} s)"
        )


def check_calibration(
    sens: np.ndarray, off: np.ndarray, prefix: str
) -> tuple[np.ndarray, np.ndarray]:
    """``sensitivity`` and ``offset`` checked against the sensor's array, as floats."""
    shape = frame_shape()
    for name, arr in (("sensitivity", sens), ("offset", off)):
        if arr.shape != shape:
            raise ValueError(
                f"{prefix}{name} must have the sensor's shape {shape} ({array_source()}; got "
                f"shape {arr.shape})"
            )
        bad = ~np.isfinite(arr)
        if bad.any():
            r, c = (int(i) for i in np.argwhere(bad)[0])
            raise ValueError(f"{prefix}{name} element ({r}, {c}) is {arr[r, c]} (not finite)")
    bad = ~(sens > 0)
    if bad.any():
        r, c = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{prefix}sensitivity must be > 0 counts per N (element ({r}, {c}) is {sens[r, c]:g})"
        )
    bad = np.abs(off) > MAX_COUNTS
    if bad.any():
        r, c = (int(i) for i in np.argwhere(bad)[0])
        raise ValueError(
            f"{prefix}offset must lie within +-{MAX_COUNTS:g} counts (element ({r}, {c}) is "
            f"{off[r, c]:g})"
        )
    return sens.astype(float), off.astype(float)


def _open_text(path: Path, label: str) -> IO[str]:
    _check_readable(path, label)
    try:
        return open(path, encoding="utf-8-sig", newline="")  # the caller closes it
    except OSError as exc:
        raise ValueError(f"{label}: cannot read ({exc.strerror or _one_line(exc)})") from None


def _open_binary(path: Path, label: str) -> IO[bytes]:
    _check_readable(path, label)
    try:
        return open(path, "rb")  # the caller closes it
    except OSError as exc:
        raise ValueError(f"{label}: cannot read ({exc.strerror or _one_line(exc)})") from None


# .npy -----------------------------------------------------------------------------------------


def _npy_header(fh: IO[bytes], label: str) -> tuple[tuple[int, ...], np.dtype, bool]:
    """Shape, dtype and Fortran order from a ``.npy`` header; refuse non-real dtypes."""
    try:
        version = npy_format.read_magic(fh)
        reader = _NPY_VERSIONS.get(version)
        if reader is None:
            raise ValueError(f"unsupported .npy format version {version[0]}.{version[1]}")
        shape, fortran, dtype = reader(fh)
    except Exception as exc:  # numpy's header parser: any failure is a bad file
        raise ValueError(f"{label}: not a readable .npy file ({_one_line(exc)})") from None
    if dtype.kind not in "fiu" or dtype.fields is not None or dtype.subdtype is not None:
        raise ValueError(f"{label}: dtype {dtype} is not a real number type (float or integer)")
    shape = tuple(int(s) for s in shape)
    if any(s < 0 for s in shape):
        raise ValueError(f"{label}: not a readable .npy file (negative dimension in shape {shape})")
    return shape, dtype, bool(fortran)


def _npy_data(
    fh: IO[bytes], label: str, shape: tuple[int, ...], dtype: np.dtype, fortran: bool
) -> np.ndarray:
    """The array data after the header: exactly ``prod(shape) * itemsize`` bytes, as floats."""
    count = math.prod(shape)
    nbytes = count * dtype.itemsize
    data = fh.read(nbytes)
    if len(data) < nbytes:
        raise ValueError(
            f"{label}: truncated: shape {shape} needs {nbytes} bytes of data, the file holds "
            f"{len(data)}"
        )
    if fh.read(1):
        raise ValueError(f"{label}: extra bytes after the {nbytes} bytes of shape {shape}")
    arr = np.frombuffer(data, dtype=dtype, count=count).reshape(
        shape, order="F" if fortran else "C"
    )
    with np.errstate(over="ignore"):  # a float128 beyond float64's range becomes inf: refused
        return arr.astype(float)


def read_frames_npy(path: Path, label: str) -> np.ndarray:
    """The checked ``(N, rows, cols)`` frames, as floats, of a ``.npy`` frames file."""
    with _open_binary(path, label) as fh:
        shape, dtype, fortran = _npy_header(fh, label)
        if len(shape) not in (2, 3):
            want = frame_shape()
            raise ValueError(
                f"{label}: frames must have shape (N, {want[0]}, {want[1]}) or {want} (got "
                f"{len(shape)}-d shape {shape})"
            )
        _check_frame_shape(shape, f"{label}: ")
        try:
            arr = _npy_data(fh, label, shape, dtype, fortran)
        except OSError as exc:
            raise ValueError(f"{label}: cannot read ({_one_line(exc)})") from None
    return check_frames(arr, f"{label}: ")


def read_calibration_npz(path: Path, label: str) -> tuple[np.ndarray, np.ndarray]:
    """The checked ``sensitivity`` and ``offset`` arrays, as floats, of a calibration ``.npz``."""
    _check_readable(path, label)
    arrays = {}
    try:
        with zipfile.ZipFile(path) as archive:
            members = set(archive.namelist())
            for name in ("sensitivity", "offset"):
                if f"{name}.npy" not in members:
                    have = ", ".join(sorted(m.removesuffix(".npy") for m in members)) or "none"
                    raise ValueError(f"{label}: no array {name!r} (arrays: {have})")
                with archive.open(f"{name}.npy") as fh:
                    shape, dtype, fortran = _npy_header(fh, f"{label}: array {name!r}")
                    if shape != frame_shape():
                        raise ValueError(
                            f"{label}: array {name!r} has shape {shape}, the sensor's array is "
                            f"{frame_shape()} ({array_source()}; "
                            "another array: --config with its [sensor] rows and cols)"
                        )
                    arrays[name] = _npy_data(fh, f"{label}: array {name!r}", shape, dtype, fortran)
    except ValueError:
        raise
    except (OSError, zipfile.BadZipFile, zipfile.LargeZipFile, EOFError, RuntimeError) as exc:
        raise ValueError(f"{label}: not a readable .npz archive ({_one_line(exc)})") from None
    return check_calibration(arrays["sensitivity"], arrays["offset"], f"{label}: ")


def npy_bytes(arr: np.ndarray) -> bytes:
    """``arr`` as the bytes of a ``.npy`` file (format version 1.0, no pickles)."""
    buf = BytesIO()
    npy_format.write_array(buf, np.ascontiguousarray(arr), version=(1, 0), allow_pickle=False)
    return buf.getvalue()


def npz_bytes(arrays: dict[str, np.ndarray]) -> bytes:
    """A ``.npz`` archive (stored members ``<name>.npy``) with fixed time stamps."""
    buf = BytesIO()
    with zipfile.ZipFile(buf, mode="w", compression=zipfile.ZIP_STORED) as archive:
        for name, arr in arrays.items():
            info = zipfile.ZipInfo(f"{name}.npy", date_time=_ZIP_TIME)
            info.external_attr = 0o644 << 16
            archive.writestr(info, npy_bytes(arr))
    return buf.getvalue()


# CSV ------------------------------------------------------------------------------------------


def _csv_rows(path: Path, label: str):
    """Yield ``(line, fields)`` of the non-empty rows; csv and decoding errors are named."""
    with _open_text(path, label) as fh:
        reader = csv.reader(fh)
        try:
            for row in reader:
                if row:
                    yield reader.line_num, [cell.strip() for cell in row]
        except csv.Error as exc:
            raise ValueError(
                f"{label}: line {reader.line_num + 1}: malformed CSV ({_one_line(exc)})"
            ) from None
        except UnicodeDecodeError as exc:
            byte = exc.object[exc.start : exc.start + 1]
            raise ValueError(f"{label}: not UTF-8 text (undecodable byte {byte!r})") from None
        except OSError as exc:
            raise ValueError(f"{label}: cannot read ({_one_line(exc)})") from None


def _frame_header(names: list[str], label: str) -> bool:
    """Check the frames header; return whether it starts with ``time_s``."""
    has_time = bool(names) and names[0] == "time_s"
    elements = names[1:] if has_time else names
    index = []
    for i, name in enumerate(elements, start=2 if has_time else 1):
        m = _ELEMENT.fullmatch(name)
        if m is None:
            where = "must be the first column" if name == "time_s" else "is not e_<row>_<col>"
            raise ValueError(
                f"{label}: line 1, field {i}: {v.show(name)} {where} (header: optional time_s, "
                "then e_<row>_<col> for every element in row-major order)"
            )
        index.append((int(m[1]), int(m[2])))
    if not index:
        raise ValueError(f"{label}: line 1: no element columns e_<row>_<col> in the header")
    rows = max(r for r, _ in index) + 1
    cols = max(c for _, c in index) + 1
    want = frame_shape()
    if (rows, cols) != want:
        raise ValueError(
            f"{label}: line 1: the header names {rows} x {cols} elements, the sensor's array "
            f"is {want[0]} x {want[1]} ({array_source()}; "
            "another array: --config with its [sensor] rows and cols)"
        )
    expected = [f"e_{r}_{c}" for r in range(rows) for c in range(cols)]
    for i, want in enumerate(expected):
        got = elements[i] if i < len(elements) else None
        if got != want:
            field = i + 1 + has_time
            found = "missing" if got is None else f"got {v.show(got)}"
            raise ValueError(
                f"{label}: line 1, field {field}: expected {want!r}, {found} (every element in "
                "row-major order e_0_0, e_0_1, ...)"
            )
    if len(elements) > len(expected):
        field = len(expected) + 1 + has_time
        raise ValueError(f"{label}: line 1, field {field}: extra column {v.show(elements[-1])}")
    return has_time


def _parse_row(line: int, row: list[str], names: list[str], label: str) -> list[float]:
    if len(row) != len(names):
        raise ValueError(
            f"{label}: line {line} has {len(row)} fields, the header {len(names)} "
            f"({'missing' if len(row) < len(names) else 'extra'} fields: truncated or "
            "malformed row)"
        )
    try:
        return [float(cell) for cell in row]
    except ValueError:
        for name, cell in zip(names, row, strict=True):
            try:
                float(cell)
            except ValueError:
                raise ValueError(
                    f"{label}: line {line}, field {name}: not a number ({v.show(cell)})"
                ) from None
        raise


def _read_csv_table(path: Path, label: str, header_check: Any) -> tuple:
    """Rows of numbers as a ``(rows, fields)`` array, the header and each row's line number."""
    rows = _csv_rows(path, label)
    try:
        first = next(rows, None)
        if first is None:
            raise ValueError(f"{label}: empty file (no header)")
        _, names = first
        extra = header_check(names)
        values = array.array("d")
        lines = []
        limit = max_frames()
        for line, row in rows:
            if len(lines) >= limit:
                raise ValueError(f"{label}: more than {limit} rows (memory)")
            values.extend(_parse_row(line, row, names, label))
            lines.append(line)
    finally:
        rows.close()  # closes the file now, also on an error
    table = np.frombuffer(values, dtype=float).reshape(len(lines), len(names))
    bad = ~np.isfinite(table)
    if bad.any():
        i, j = (int(k) for k in np.argwhere(bad)[0])
        raise ValueError(f"{label}: line {lines[i]}, field {names[j]}: {table[i, j]} is not finite")
    return table, names, lines, extra


def read_frames_csv(path: Path, label: str) -> tuple[np.ndarray, np.ndarray | None]:
    """The checked frames of a ``.csv`` frames file and its ``time_s`` column (or None)."""
    table, _, lines, has_time = _read_csv_table(
        path, label, lambda names: _frame_header(names, label)
    )
    if not len(lines):
        raise ValueError(f"{label}: no frames (a header and no rows)")
    frames = table[:, int(has_time) :].reshape(len(lines), *frame_shape())
    times = None
    if has_time:
        times = table[:, 0].copy()
        check_times(times, len(lines), f"{label}: ", time_where(lines), label)
    return frames, times


def time_where(lines: list[int] | None) -> Any:
    """Names entry ``k`` of a time column: its CSV line (``lines``) or its index (None)."""
    if lines is None:
        return lambda k: f"entry {k}"
    return lambda k: f"line {lines[k]}, field time_s"


def _timestamps_header(names: list[str], label: str) -> None:
    if names != ["time_s"]:
        raise ValueError(
            f"{label}: line 1: a timestamps CSV has the one column 'time_s' (got header "
            f"{v.show(','.join(names))})"
        )


def read_timestamps(path: Path, n: int, frames_label: str) -> np.ndarray:
    """The checked times, s, of a timestamps file (``.npy`` or CSV): one for each of ``n``."""
    label = file_label(path)
    if path.suffix.lower() == ".npy":
        with _open_binary(path, label) as fh:
            shape, dtype, fortran = _npy_header(fh, label)
            if len(shape) != 1:
                raise ValueError(f"{label}: timestamps must have shape (N,) (got shape {shape})")
            limit = max_frames()
            if shape[0] > limit:
                raise ValueError(f"{label}: {shape[0]} timestamps, more than {limit} (memory)")
            times = _npy_data(fh, label, shape, dtype, fortran)
        lines = None
    else:
        table, _, lines, _ = _read_csv_table(
            path, label, lambda names: _timestamps_header(names, label)
        )
        times = table[:, 0].copy()
    check_times(times, n, f"{label}: ", time_where(lines), frames_label)
    return times
