"""Sec. 5.2 study: the read-out model where resolution costs time.

Square arrays of ``n x n`` elements over the paper's 16 mm square (pitch ``16 mm / n``), both
electronics and both read-outs, each under the two read-out models of
:mod:`tactstiff.tactile.readout`: ``"coupled"`` (the element integrated long enough to keep
the paper's signal to noise, the per-element correction scaling the processing) and
``"decoupled"`` (the paper's element and processing times at every size). The decoupled
model's element time, by the coupled physics, would give :func:`~tactstiff.tactile.readout.
noise_at_reference_time` instead of the reference noise.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import validation as v
from ..params import MM
from ..setup import current, reference_name

if TYPE_CHECKING:
    from ..plots.style import Figure

SIZES = (4, 5, 6, 7, 8, 10, 12, 16, 24, 32)
"""Elements per side of the square arrays of the default study (the design figure's)."""


def coverage_mm() -> float:
    """Side of the square every array covers, mm: the configured array's rows x pitch (the
    paper's 8 x 2 mm = 16 mm), of the setup in force (:func:`tactstiff.setup.current`)."""
    array = current().tactile_array
    return array.rows * array.pitch / MM


RULE = (
    "coupled: element signal ~ area x pressure, integrating-amplifier noise ~ 1/sqrt(t_int); "
    "t_int = t_ref / a**2 with a = (pitch / reference pitch)**2 holds the noise at noise_ref; "
    "t_processing = t_fixed + rows cols t_corr with t_fixed = t_processing_ref - reference "
    "rows x cols t_corr (64 t_corr for the 8 x 8). decoupled: t_ref and t_processing_ref at "
    "every size, noise held at noise_ref (its element time really gives noise_ref / a). "
    "rate = 1 / (n_read t_element + t_processing), n_read = rows cols (serial) or rows "
    "(row_parallel)"
)
"""The rule of the two models, for the JSON sidecar."""


COLUMNS = (
    "n",
    "pitch_mm",
    "electronics",
    "readout",
    "rate_coupled_hz",
    "rate_decoupled_hz",
    "noise_coupled_counts",
    "noise_at_reference_time_counts",
    "element_time_coupled_us",
    "processing_time_coupled_ms",
)
"""Columns of :meth:`ReadoutModel.columns`, in order."""


@dataclass(frozen=True)
class ReadoutModel:
    """Update rate and read-out noise against resolution under the two read-out models.

    Attributes
    ----------
    table : dict of str to numpy.ndarray
        One entry per (size, electronics, read-out), the columns of :meth:`columns`: ``n``
        (elements per side), ``pitch_mm``, ``electronics``, ``readout``, ``rate_coupled_hz``,
        ``rate_decoupled_hz``, ``noise_coupled_counts`` (ADC counts rms, held at the
        reference), ``noise_at_reference_time_counts`` (what the decoupled model's element time
        really gives), ``element_time_coupled_us`` and ``processing_time_coupled_ms``.
    noise_ref_counts : float
        The reference noise: the paper's element at its calibrated element time, ADC counts
        rms.
    paper_rate_hz, improved_rate_hz : float
        The paper's 25 Hz and the improved 200 Hz on the reference array (Sec. 5.2).
    servo_rate_hz : float
        The hand's servo rate, Hz (500 Hz, Sec. 5.2).
    reference : (int, int)
        Rows and cols of the reference array (the paper's 8 x 8), marked in the figure.
    parameters : dict
        The inputs and the rule, as written to the JSON sidecar.
    reference_name : str
        How labels name the reference array (:func:`tactstiff.setup.reference_name`).
    """

    stem: ClassVar[str] = "readout_model"
    table: dict
    noise_ref_counts: float
    paper_rate_hz: float
    improved_rate_hz: float
    servo_rate_hz: float
    reference: tuple[int, int]
    parameters: dict
    reference_name: str = "the paper's"

    def columns(self) -> dict[str, Sequence]:
        """CSV table: one row per (size, electronics, read-out)."""
        return dict(self.table)

    def curve(self, electronics: str, readout: str, column: str) -> tuple[np.ndarray, np.ndarray]:
        """``(n, column)`` of one electronics and read-out, by elements per side."""
        t = self.table
        keep = (t["electronics"] == electronics) & (t["readout"] == readout)
        if not keep.any():
            raise ValueError(f"no rows for {electronics} electronics, {readout} read-out")
        if column not in t:
            raise ValueError(f"column must be one of {', '.join(t)} (got {v.show(column)})")
        order = np.argsort(t["n"][keep], kind="stable")
        return t["n"][keep][order], t[column][keep][order]

    def plot(self, ax=None) -> Figure:
        """Draw the two panels (:func:`tactstiff.plots.readout.plot_readout_model`)."""
        from ..plots.readout import plot_readout_model

        return plot_readout_model(self, ax)


def readout_model(sizes: Sequence[int] = SIZES) -> ReadoutModel:
    """The read-out of square ``n x n`` arrays over the 16 mm square under both models.

    The square is the configured array's (:func:`coverage_mm`; the paper's 16 mm) and every
    parameter the setup in force's (:func:`tactstiff.setup.current`). Pitch ``16 mm / n``
    (elements filling it); for each, both electronics (the paper's and
    the improved, :func:`~tactstiff.tactile.readout.calibrated`) and read-outs (serial and
    row-parallel), the coupled and the decoupled :func:`~tactstiff.tactile.readout.
    design_readout` and :func:`~tactstiff.tactile.readout.noise_at_reference_time`, at the
    configured reference noise (:attr:`~tactstiff.params.TactileModel.noise_counts`).

    Parameters
    ----------
    sizes : sequence of int
        Elements per side, 2 to 64 each, distinct (drawn in increasing order).

    Returns
    -------
    ReadoutModel
    """
    from ..tactile import readout as ro

    values = v.real_sequence("sizes", sizes, 2, 64)
    ns = sorted(v.integer("sizes", n, 2, 64) for n in values)
    if len(set(ns)) != len(ns):
        raise ValueError(f"sizes must not repeat a size (got {v.show(sizes)})")
    setup = current()
    array, model = setup.tactile_array, setup.tactile_model
    coverage = coverage_mm()
    rows: dict[str, list] = {k: [] for k in COLUMNS}
    for n in ns:
        pitch = coverage / n
        for e in ro.ELECTRONICS:
            for mode in ro.READOUTS:
                c = ro.design_readout(n, n, pitch, e, mode, "coupled")
                d = ro.design_readout(n, n, pitch, e, mode, "decoupled")
                rows["n"].append(n)
                rows["pitch_mm"].append(pitch)
                rows["electronics"].append(e)
                rows["readout"].append(mode)
                rows["rate_coupled_hz"].append(c.rate_hz)
                rows["rate_decoupled_hz"].append(d.rate_hz)
                rows["noise_coupled_counts"].append(c.noise_counts)
                rows["noise_at_reference_time_counts"].append(ro.noise_at_reference_time(pitch))
                rows["element_time_coupled_us"].append(c.element_time_s * 1e6)
                rows["processing_time_coupled_ms"].append(c.processing_time_s * 1e3)
    table = {k: np.asarray(col) for k, col in rows.items()}
    timing = {}
    for e in ro.ELECTRONICS:
        ref = ro.calibrated(e)
        t_corr, t_fixed = ro.correction_times(e)
        timing[e] = {
            "element_time_ref_us": ref.element_time * 1e6,
            "processing_time_ref_ms": ref.processing_time * 1e3,
            "correction_time_us": t_corr * 1e6,
            "fixed_processing_time_ms": t_fixed * 1e3,
        }
    parameters = {
        "sizes": ns,
        "coverage_mm": coverage,
        "pitch_rule": "pitch = coverage / n; elements fill the pitch",
        "reference_array": [array.rows, array.cols],
        "reference_pitch_mm": array.pitch / MM,
        "noise_ref_counts": float(model.noise_counts),
        "electronics": timing,
        "readouts": list(ro.READOUTS),
        "models": list(ro.READOUT_MODELS),
        "rule": RULE,
    }
    return ReadoutModel(
        table=table,
        noise_ref_counts=float(model.noise_counts),
        paper_rate_hz=float(array.scan_rate),
        improved_rate_hz=float(array.improved_scan_rate),
        servo_rate_hz=float(setup.hand.servo_rate),
        reference=(array.rows, array.cols),
        parameters=parameters,
        reference_name=reference_name(),
    )
