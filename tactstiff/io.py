"""Atomic file writing: figures, CSV tables and their JSON parameter sidecars.

Every generated file is written to a temporary file in the destination folder and renamed
into place (``os.replace`` is atomic on POSIX), so an interrupted run leaves either the old
file or the new one, never half of one.
"""

from __future__ import annotations

import csv
import glob
import io
import json
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FIGURES_DIR = ROOT / "figures"
DATA_DIR = ROOT / "data"


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` through a temporary file and an atomic rename.

    The temporary file ``.<name>.<pid>.<random>.tmp`` is removed on any failure; one left
    behind by a killed run (its process no longer alive) is removed by the next write.
    """
    given = str(path)
    if given.strip() == "":
        raise ValueError("an empty file name")
    path = Path(path)
    try:
        _check_location(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        remove_stale_temporaries(path)
        prefix = f".{path.name[:100]}.{os.getpid()}."
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=prefix, suffix=".tmp")
    except OSError as exc:  # name the file the caller asked for, not a temporary
        raise OSError(exc.errno, exc.strerror or str(exc), given) from None
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise OSError(exc.errno, exc.strerror or str(exc), given) from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def _check_location(path: Path) -> None:
    """Refuse, naming ``path``, a folder where the file goes or a file where a folder of its
    path goes (``mkdir`` would only say "File exists")."""
    if path.is_dir():
        raise IsADirectoryError(21, "a folder is in the way", str(path))
    for parent in path.parents:
        if parent.exists():
            if not parent.is_dir():
                raise NotADirectoryError(20, f"Not a directory ({parent} is a file)", str(path))
            break


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


def remove_stale_temporaries(path: str | os.PathLike) -> list[Path]:
    """Remove the temporary files of writes to ``path`` whose process was killed.

    A temporary file of a live process (a concurrent run) is left alone. Returns the removed
    paths.
    """
    path = Path(path)
    removed = []
    for tmp in path.parent.glob(f".{glob.escape(path.name)}.*.tmp"):
        pid = tmp.name[len(path.name) + 2 :].split(".", 1)[0]
        if pid.isdigit() and int(pid) != os.getpid() and not _alive(int(pid)):
            tmp.unlink(missing_ok=True)
            removed.append(tmp)
    return removed


def atomic_write_text(path: str | os.PathLike, text: str) -> Path:
    """Write UTF-8 ``text`` atomically."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def _format(value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return str(bool(value)).lower()
    if isinstance(value, (float, np.floating)):
        return f"{float(value):.{SIGNIFICANT_DIGITS}g}"
    return str(value)


def create_private_file(path: str | os.PathLike, data: bytes) -> bool:
    """Create ``path`` readable and writable by this user only (mode 0600) holding ``data``;
    False when it exists already (never overwritten, so two processes agree on one file)."""
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
    except FileExistsError:
        return False
    with os.fdopen(fd, "wb") as fh:
        fh.write(data)
    return True


def writable_folder(name: str, folder: str | os.PathLike) -> Path:
    """``folder``, created if missing and checked writable before any work is done.

    Raises
    ------
    ValueError
        One line naming ``name`` (the parameter or flag) and the folder as given.
    """
    path = Path(folder)
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(
            f"{name} {str(folder)!r}: cannot create the folder ({exc.strerror or exc})"
        ) from None
    if not os.access(path, os.W_OK):
        raise ValueError(f"{name} {str(folder)!r}: not writable")
    return path


def write_csv(
    path: str | os.PathLike,
    columns: Mapping[str, np.ndarray],
    *,
    parameters: Mapping | None = None,
) -> Path:
    """Write equal-length ``columns`` as CSV (10 significant digits) and a JSON sidecar.

    The sidecar ``<name>.json`` records ``parameters`` (the inputs that produced the table)
    and the column names, so a table can be traced back to the call that made it.
    """
    names = list(columns)
    # a list mixing numbers and text ("" for a blank cell) stays a list of objects, so each
    # number keeps its 10 digits (numpy would turn the whole column into repr strings)
    arrays = [
        columns[n].ravel() if isinstance(columns[n], np.ndarray) else _objects(columns[n])
        for n in names
    ]
    lengths = {len(a) for a in arrays}
    if len(lengths) > 1:
        raise ValueError(f"columns must have equal length (got {sorted(lengths)})")
    buf = io.StringIO()
    writer = csv.writer(buf, lineterminator="\n")  # quotes a field only where it must
    writer.writerow(names)
    for row in zip(*arrays, strict=True):
        writer.writerow([_format(v) for v in row])
    path = Path(path)
    sidecar = {"columns": names, "parameters": dict(parameters or {})}
    write_together(
        {
            path: buf.getvalue().encode("utf-8"),
            path.with_suffix(".json"): json_text(sidecar).encode(),
        }
    )
    return path


def write_together(files: Mapping[Path, bytes]) -> list[Path]:
    """Write several files (a table and its sidecar) all or none: every location is checked
    and every temporary written first, then each is renamed into place.

    Raises
    ------
    OSError
        Naming the first path that cannot be written (a folder in its place, no permission);
        nothing is replaced then.
    """
    staged: list[tuple[str, Path]] = []
    current = None
    try:
        for path in files:
            _check_location(Path(path))
        for path, data in files.items():
            path = current = Path(path)
            path.parent.mkdir(parents=True, exist_ok=True)
            remove_stale_temporaries(path)
            fd, tmp = tempfile.mkstemp(
                dir=path.parent, prefix=f".{path.name[:100]}.{os.getpid()}.", suffix=".tmp"
            )
            staged.append((tmp, path))
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
                fh.flush()
                os.fsync(fh.fileno())
            os.chmod(tmp, 0o644)
        for tmp, path in staged:
            current = path
            os.replace(tmp, path)
    except BaseException as exc:
        for tmp, _ in staged:
            Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError) and current is not None and exc.filename != str(current):
            raise OSError(exc.errno, exc.strerror or str(exc), str(current)) from None
        raise
    return [Path(p) for p in files]


SIGNIFICANT_DIGITS = 10
"""Significant digits of every float written to a CSV or JSON file: the digits beyond are
rounding noise that differs between processors (:mod:`tactstiff.reproducibility`)."""


def json_text(value) -> str:
    """``value`` as indented JSON with sorted keys and floats at 10 significant digits."""
    return json.dumps(_rounded(value), indent=2, sort_keys=True, default=_json) + "\n"


def _rounded(value):
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (float, np.floating)):
        x = float(value)
        return float(f"{x:.{SIGNIFICANT_DIGITS}g}") if np.isfinite(x) else x
    if isinstance(value, Mapping):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_rounded(v) for v in value]
    if isinstance(value, np.ndarray):
        return _rounded(value.tolist())
    return value


def _objects(values) -> np.ndarray:
    arr = np.asarray(values)
    if arr.ndim == 1 and arr.dtype.kind == "U" and any(isinstance(x, float) for x in values):
        arr = np.empty(len(values), dtype=object)
        arr[:] = list(values)
    return arr.ravel()


def _json(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def read_csv(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Read a CSV written by :func:`write_csv` back into columns.

    A column whose every cell is a number (empty cells read as NaN) becomes a float array; one
    of ``true``/``false`` cells a bool array; any other a string array. Raises ``ValueError``
    naming the file and the line when a row's field count differs from the header's.
    """
    with open(path, encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{path}: empty CSV file (no header)")
    names, body = rows[0], rows[1:]
    for line, row in enumerate(body, start=2):
        if len(row) != len(names):
            raise ValueError(f"{path}: line {line} has {len(row)} fields, the header {len(names)}")
    return {name: _column([r[i] for r in body]) for i, name in enumerate(names)}


def _column(cells: list[str]) -> np.ndarray:
    if cells and all(c in ("true", "false") for c in cells):
        return np.array([c == "true" for c in cells])
    try:
        return np.array([float(c) if c != "" else np.nan for c in cells], dtype=float)
    except ValueError:
        return np.array(cells, dtype=str)


def save_figure(fig, stem: str, figures_dir: str | os.PathLike = FIGURES_DIR) -> list[Path]:
    """Save ``fig`` as ``<stem>.png`` and ``<stem>.svg`` atomically; return the paths."""
    paths = []
    for fmt in ("png", "svg"):
        buf = io.BytesIO()
        fig.savefig(buf, format=fmt, metadata=_METADATA[fmt])
        paths.append(atomic_write_bytes(Path(figures_dir) / f"{stem}.{fmt}", buf.getvalue()))
    return paths


# Fixed metadata so that re-running `make figures` gives byte-identical files.
_METADATA = {"png": {"Software": "tactstiff"}, "svg": {"Date": None, "Creator": "tactstiff"}}


def read_design_robustness(data_dir: str | os.PathLike = DATA_DIR) -> dict | None:
    """The committed design-robustness study (``make sensitivity``), or None when absent.

    Returns
    -------
    dict or None
        ``{"sizes": [n, ...], "smallest": [(knob, setting, n or None), ...]}`` in the
        study's order, the nominal first (None: no size meets at that setting).
    """
    path = Path(data_dir) / "design_robustness.csv"
    if not path.is_file():
        return None
    cols = read_csv(path)
    smallest: dict[tuple[str, str], int | None] = {}
    for knob, setting, n in zip(
        cols["knob"], cols["setting"], cols["smallest_meeting_n"], strict=True
    ):
        smallest[(str(knob), str(setting))] = None if int(n) < 0 else int(n)
    sizes = sorted({int(n) for n in cols["n"]})
    return {"sizes": sizes, "smallest": [(k, s, n) for (k, s), n in smallest.items()]}


def read_sensitivity(data_dir: str | os.PathLike = DATA_DIR) -> dict | None:
    """The committed sensitivity study (``make sensitivity``), or None when it is absent.

    Returns
    -------
    dict or None
        ``{"headlines": {name: {"nominal", "p05", "p95", "range_low", "range_high", "unit",
        "top": (parameter, ST)}}, "fractions": {statement: {"fraction", "points"}},
        "box": [parameter keys]}``.
    """
    path = Path(data_dir) / "sec5_sensitivity.csv"
    if not path.is_file():
        return None
    cols = read_csv(path)
    sidecar = json.loads(path.with_suffix(".json").read_text(encoding="utf-8"))
    headlines: dict[str, dict] = {}
    for i, name in enumerate(cols["headline"]):
        entry = headlines.setdefault(
            str(name),
            {k: float(cols[k][i]) for k in ("nominal", "p05", "p95", "range_low", "range_high")}
            | {"unit": str(cols["unit"][i]), "top": ("", -1.0)},
        )
        st = float(cols["st"][i])
        if st == st and st > entry["top"][1]:
            entry["top"] = (str(cols["parameter"][i]), st)
    return {
        "headlines": headlines,
        "fractions": sidecar["parameters"].get("box_fractions", {}),
        "box": sorted({str(x) for x in cols["parameter"]}),
    }


def write_npz(path: str | os.PathLike, **arrays: np.ndarray) -> Path:
    """Write numpy ``arrays`` as an ``.npz`` file atomically (read back without pickle)."""
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return atomic_write_bytes(path, buf.getvalue())


def read_npz(path: str | os.PathLike) -> dict[str, np.ndarray]:
    """Read an ``.npz`` file written by :func:`write_npz` (``allow_pickle=False``)."""
    with np.load(path, allow_pickle=False) as z:
        return {k: np.array(z[k]) for k in z.files}
