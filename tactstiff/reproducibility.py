"""The reproducibility contract of the committed data: what is identical where, and within what.

On one machine ``make figures`` gives byte-identical files, run after run. On another
processor the last digits of a computed float may differ (numpy dispatches ``sin``, ``exp``
and sums to AVX2 or AVX-512 kernels that round differently; a finite difference or a root
find amplifies an ulp to about 1e-8), so :func:`compare_data` compares a regenerated data
folder with the committed one cell by cell:

- text cells and JSON keys are equal;
- a number agrees within ``max(RTOL * max(|a|, |b|), SCALE_TOL * scale, ABS_TOL)``, with
  ``scale`` the largest magnitude of its column (or of its JSON array), so a value that is
  zero in exact arithmetic and written as ``1e-17`` on one machine and ``-3e-16`` on another
  agrees;
- an eigenvalue of the Sec. 5.2 period map (:data:`PERIOD_MAP`) within
  :data:`PERIOD_MAP_RTOL`;
- a Monte Carlo cell (a probability, its interval, a count of grasps: :data:`MONTE_CARLO`)
  agrees within :data:`MONTE_CARLO_RTOL`, a million times below the Monte Carlo's own
  standard error, so any re-drawn sample fails the check (seeds come from integer identities
  and rounded values, :mod:`tactstiff.seeds`).

``python -m tactstiff check-data`` regenerates every output into a temporary folder and runs
the comparison; ``make test`` runs it, and so does ``make test-portable`` under other code
paths (one thread, numpy without AVX-512, numba for a generic CPU, no derivation cache).
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from decimal import Decimal
from pathlib import Path

RTOL = 1e-6
"""Relative tolerance of a deterministic number (a finite difference or a root find
amplifies the processor's ulps to about 1e-8; 1e-6 leaves a margin)."""
SCALE_TOL = 1e-9
"""Absolute tolerance as a share of the column's largest magnitude (values that are zero in
exact arithmetic)."""
ABS_TOL = 1e-12
"""Absolute floor in the file's own unit (an all-zero column written as rounding noise)."""
MONTE_CARLO_RTOL = 1e-9
"""Relative tolerance of a Monte Carlo cell: equal to its written digits (a different draw
moves a probability by about its standard error, 1e-3 at 10^5 grasps)."""
MONTE_CARLO = re.compile(
    r"^(probability|low|high|failed|not_sensed|successes|trials|p_.*|found_fraction|n|monte_carlo)$"
)
"""Column and JSON key names of Monte Carlo cells (probabilities, their intervals, counts)."""

PERIOD_MAP = re.compile(r"^(radius_low|radius_high|unstable_mode_hz)$")
"""Columns of the Sec. 5.2 period map's eigenvalues (spectral radius at a bracket's ends, the
unstable mode's frequency), compared within :data:`PERIOD_MAP_RTOL`."""
PERIOD_MAP_RTOL = 1e-4
"""Relative tolerance of an eigenvalue of the period map: the map is nearly defective (an
eigenvalue of a Jordan-like block of size m moves by about eps^(1/m)), so one processor's
last-bit change moves these by up to 1.1e-5 (measured between two processors: the 25 Hz
model-scheme mode 0.5187434 vs 0.5187491 Hz, the 50 Hz interpolated radius 0.86552881 vs
0.86552642)."""

_NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


@dataclass(frozen=True)
class FileCheck:
    """The comparison of one file.

    Attributes
    ----------
    name : str
        File name inside the data folder.
    cells : int
        Numbers compared.
    mismatches : tuple of str
        One line per cell outside its tolerance (empty when the file agrees).
    worst : float
        Largest ``|a - b| / tolerance`` over the numbers (below 1 when the file agrees).
    """

    name: str
    cells: int
    mismatches: tuple[str, ...] = ()
    worst: float = 0.0

    @property
    def ok(self) -> bool:
        """True when every cell lies within its tolerance."""
        return not self.mismatches


@dataclass(frozen=True)
class DataCheck:
    """The comparison of a regenerated data folder with the committed one."""

    files: tuple[FileCheck, ...] = field(default_factory=tuple)

    @property
    def ok(self) -> bool:
        """True when every file agrees."""
        return all(f.ok for f in self.files)

    def lines(self) -> list[str]:
        """One line per file and a summary."""
        out = []
        for f in self.files:
            if f.ok:
                out.append(f"ok    {f.name}: {f.cells} numbers, worst {f.worst:.2g} of tolerance")
            else:
                out.append(f"FAILS {f.name}: {len(f.mismatches)} cells outside tolerance")
                out += [f"      {m}" for m in f.mismatches[:10]]
        bad = sum(not f.ok for f in self.files)
        verdict = "every file within tolerance" if bad == 0 else f"{bad} files outside tolerance"
        worst = max(self.files, key=lambda f: f.worst, default=None)
        if worst is not None and worst.worst > 0:
            verdict += f" (closest: {worst.name}, {worst.worst:.2g} of its tolerance)"
        out.append(f"{len(self.files)} files compared: {verdict}")
        return out


def _tolerance(a: float, b: float, scale: float, kind: str) -> float:
    rtol = {"monte_carlo": MONTE_CARLO_RTOL, "period_map": PERIOD_MAP_RTOL}.get(kind, RTOL)
    if kind == "monte_carlo":
        return max(rtol * max(abs(a), abs(b)), ABS_TOL)
    return max(rtol * max(abs(a), abs(b)), SCALE_TOL * scale, ABS_TOL)


def _kind(name: str) -> str:
    if MONTE_CARLO.match(name):
        return "monte_carlo"
    return "period_map" if PERIOD_MAP.match(name) else "number"


class _Comparison:
    def __init__(self) -> None:
        self.cells = 0
        self.worst = 0.0
        self.mismatches: list[str] = []

    def numbers(self, where: str, a: float, b: float, scale: float, kind: str) -> None:
        self.cells += 1
        if math.isnan(a) or math.isnan(b) or math.isinf(a) or math.isinf(b):
            if not (a == b or (math.isnan(a) and math.isnan(b))):
                self.mismatches.append(f"{where}: committed {a!r}, regenerated {b!r}")
            return
        tol = _tolerance(a, b, scale, kind)
        ratio = abs(a - b) / tol
        self.worst = max(self.worst, ratio)
        if ratio > 1:
            label = {"monte_carlo": "Monte Carlo ", "period_map": "period-map "}.get(kind, "")
            self.mismatches.append(
                f"{where}: committed {a!r}, regenerated {b!r} ({label}tolerance {tol:.2g})"
            )

    def text(self, where: str, a: str, b: str) -> None:
        if a != b:
            self.mismatches.append(f"{where}: committed {a!r}, regenerated {b!r}")


def _as_number(cell: str) -> float | None:
    try:
        return float(cell)
    except ValueError:
        return None


def _csv_rows(path: Path) -> list[list[str]]:
    import csv

    with open(path, encoding="utf-8", newline="") as fh:
        return list(csv.reader(fh))


def compare_csv(committed: Path, fresh: Path) -> FileCheck:
    """Compare two CSV files cell by cell (module docstring for the tolerances)."""
    c = _Comparison()
    a_rows, b_rows = _csv_rows(committed), _csv_rows(fresh)
    if not a_rows or not b_rows or a_rows[0] != b_rows[0] or len(a_rows) != len(b_rows):
        c.mismatches.append(f"header or row count differs ({len(a_rows)} vs {len(b_rows)} lines)")
        return FileCheck(committed.name, 0, tuple(c.mismatches))
    names = a_rows[0]
    body_a, body_b = a_rows[1:], b_rows[1:]
    for j, name in enumerate(names):
        col_a = [r[j] if j < len(r) else "" for r in body_a]
        nums = [_as_number(x) for x in col_a]
        finite = [abs(x) for x in nums if x is not None and math.isfinite(x)]
        scale = max(finite, default=0.0)
        kind = _kind(name)
        for i, (x, row_b) in enumerate(zip(col_a, body_b, strict=True), start=2):
            y = row_b[j] if j < len(row_b) else ""
            where = f"line {i}, {name}"
            na, nb = _as_number(x), _as_number(y)
            if na is not None and nb is not None:
                c.numbers(where, na, nb, scale, kind)
            else:
                c.text(where, x, y)
    return FileCheck(committed.name, c.cells, tuple(c.mismatches), c.worst)


def _json_scale(value) -> float:
    if isinstance(value, bool):
        return 0.0
    if isinstance(value, (int, float)):
        return abs(float(value)) if math.isfinite(float(value)) else 0.0
    if isinstance(value, list):
        return max((_json_scale(v) for v in value), default=0.0)
    return 0.0


def _walk(c: _Comparison, where: str, a, b, scale: float, kind: str) -> None:
    if isinstance(a, bool) or isinstance(b, bool):
        c.text(where, repr(a), repr(b))
    elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
        c.numbers(where, float(a), float(b), scale, kind)
    elif isinstance(a, dict) and isinstance(b, dict):
        if sorted(a) != sorted(b):
            c.mismatches.append(f"{where}: keys differ ({sorted(set(a) ^ set(b))})")
            return
        for k in sorted(a):
            inner = kind if kind != "number" else _kind(k)
            _walk(c, f"{where}.{k}", a[k], b[k], _json_scale(a[k]), inner)
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b):
            c.mismatches.append(f"{where}: {len(a)} vs {len(b)} items")
            return
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _walk(c, f"{where}[{i}]", x, y, scale, kind)
    elif isinstance(a, str) and isinstance(b, str):
        _text_with_numbers(c, where, a, b)
    else:
        c.text(where, repr(a), repr(b))


def _text_with_numbers(c: _Comparison, where: str, a: str, b: str) -> None:
    """Text equal outside its numbers, and each number within the numeric tolerance."""
    if _NUMBER.sub("#", a) != _NUMBER.sub("#", b):
        c.text(where, a, b)
        return
    for x, y in zip(_NUMBER.findall(a), _NUMBER.findall(b), strict=True):
        c.cells += 1
        if x != y:
            # a printed number may move by one unit of its last printed digit (a value at a
            # rounding boundary), never more
            step = 10.0 ** int(Decimal(x).as_tuple().exponent)
            if abs(float(x) - float(y)) > step * (1 + 1e-9):
                c.mismatches.append(f"{where}: committed {x}, regenerated {y}")


def compare_json(committed: Path, fresh: Path) -> FileCheck:
    """Compare two JSON files key by key (module docstring for the tolerances)."""
    c = _Comparison()
    a = json.loads(committed.read_text(encoding="utf-8"))
    b = json.loads(fresh.read_text(encoding="utf-8"))
    _walk(c, "$", a, b, _json_scale(a), "number")
    return FileCheck(committed.name, c.cells, tuple(c.mismatches), c.worst)


def compare_text(committed: Path, fresh: Path) -> FileCheck:
    """Compare two text files (Markdown) line by line, numbers within one in their last digit."""
    c = _Comparison()
    a = committed.read_text(encoding="utf-8").splitlines()
    b = fresh.read_text(encoding="utf-8").splitlines()
    if len(a) != len(b):
        c.mismatches.append(f"{len(a)} vs {len(b)} lines")
    else:
        for i, (x, y) in enumerate(zip(a, b, strict=True), start=1):
            _text_with_numbers(c, f"line {i}", x, y)
    return FileCheck(committed.name, c.cells, tuple(c.mismatches), c.worst)


_COMPARE = {".csv": compare_csv, ".json": compare_json, ".md": compare_text}


def compare_data(
    committed_dir: str | Path,
    fresh_dir: str | Path,
    names: Iterable[str] | None = None,
    *,
    skip: Iterable[str] = (),
) -> DataCheck:
    """Compare every CSV, JSON and Markdown file of ``committed_dir`` with ``fresh_dir``.

    Parameters
    ----------
    committed_dir, fresh_dir : path
        The committed data folder and a regenerated one.
    names : iterable of str, optional
        File names to compare (default every ``.csv``, ``.json`` and ``.md`` file of either
        folder); a file present in one folder only is a mismatch.
    skip : iterable of str
        File stems left out (outputs not regenerated, e.g. the on-demand sensitivity study,
        checked by :func:`check_sensitivity` instead).

    Returns
    -------
    DataCheck
        One :class:`FileCheck` per file, in name order.
    """
    committed_dir, fresh_dir = Path(committed_dir), Path(fresh_dir)
    if names is None:
        found = {
            p.name for d in (committed_dir, fresh_dir) for p in d.iterdir() if p.suffix in _COMPARE
        }
        skipped = set(skip)
        names = sorted(n for n in found if Path(n).stem not in skipped)
    checks = []
    for name in sorted(names):
        a, b = committed_dir / name, fresh_dir / name
        if not a.is_file() or not b.is_file():
            missing = "committed" if not a.is_file() else "regenerated"
            checks.append(FileCheck(name, 0, (f"no {missing} file",)))
            continue
        checks.append(_COMPARE[Path(name).suffix](a, b))
    return DataCheck(tuple(checks))


def check_sensitivity(committed_dir: str | Path) -> FileCheck | None:
    """The committed sensitivity study's nominal headlines against a fresh computation.

    The full study takes minutes (``make sensitivity``); its nominal column is the headlines
    at the values in force, recomputed here in about 2 s (:func:`tactstiff.sensitivity.headlines`)
    and compared within the tolerances above (stiffness limits and probabilities as numbers of
    their kind). A stale file (another box or other nominal values) fails. None when the
    study is not committed.
    """
    from . import io, sensitivity

    path = Path(committed_dir) / "sec5_sensitivity.csv"
    study = io.read_sensitivity(committed_dir)
    if study is None:
        return None
    fresh = sensitivity.headlines(sensitivity.nominal_point())
    c = _Comparison()
    for name, h in study["headlines"].items():
        kind = "monte_carlo" if name.startswith("p_") else "number"
        c.numbers(f"nominal {name}", h["nominal"], float(fresh[name]), 0.0, kind)
    box = {sensitivity.key(a) for a in sensitivity.box()}
    committed_box = set(study["box"])
    if box != committed_box:
        c.mismatches.append(f"the box differs from params.ASSUMED: {sorted(box ^ committed_box)}")
    return FileCheck(f"{path.name} (nominal headlines)", c.cells, tuple(c.mismatches), c.worst)


def check_design_robustness(committed_dir: str | Path) -> FileCheck | None:
    """The committed design-robustness study's nominal row against a fresh computation.

    The full study runs configured processes (``make sensitivity``, about 20 s); its nominal
    row, P(inserted) of every size with the parameters in force, is recomputed here in about
    4 s (:func:`tactstiff.studies.design_robustness.success_by_size`) and compared as Monte
    Carlo numbers; the thresholds must be equal. None when the study is not committed.
    """
    from . import io
    from .studies.design_robustness import NOMINAL, success_by_size

    path = Path(committed_dir) / "design_robustness.csv"
    if not path.is_file():
        return None
    cols = io.read_csv(path)
    rows = [i for i, k in enumerate(cols["knob"]) if str(k) == NOMINAL]
    sizes = [int(cols["n"][i]) for i in rows]
    fresh = success_by_size(sizes)
    c = _Comparison()
    for i, n, (p, low, high, threshold) in zip(rows, sizes, fresh, strict=True):
        for name, value in (("p", p), ("p_low", low), ("p_high", high)):
            c.numbers(f"nominal {n} x {n} {name}", float(cols[name][i]), value, 0.0, "monte_carlo")
        c.numbers(
            f"nominal {n} x {n} threshold", float(cols["threshold"][i]), threshold, 0.0, "number"
        )
    return FileCheck(f"{path.name} (nominal row)", c.cells, tuple(c.mismatches), c.worst)
