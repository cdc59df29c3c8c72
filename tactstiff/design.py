"""The resolution-rate trade-off of a tactile array as a design question (Sec. 5.2, Sec. 6).

The paper closes on "a fundamental tradeoff between increasing spatial resolution (i.e.
number of array elements) and increasing update rates". This module answers it for one
design point at a time, so a sweep (:func:`tactstiff.sweep.run_sweep`) can cover a grid:

* the update rate of the array (:func:`tactstiff.tactile.readout.design_readout`: by default
  the coupled model, where a smaller element integrates longer to keep the paper's signal to
  noise and the per-element correction grows with the elements) and the
  rate the stability analysis uses: the largest rate of a set at most that one
  (:func:`analysis_rate`, a rounding down; the 500 Hz controller takes the newest frame at
  every servo tick, so frames need not arrive on whole ticks). The set is every analysable
  rate (:func:`analysable_rates`, the full sweep) or, cheaper, the Sec. 5.2 study's rates
  and the servo rate (:func:`study_rates`, what ``make figures`` draws);
* the localisation error of the array (RMS and 95th percentile of ``|arc error|``, each the
  mean over :data:`SEEDS` seeds with a 95 % interval) over random contacts at the design's
  own threshold (:func:`calibrated_threshold`, chosen on calibration seeds of its own), and
  the tilt error it gives from touch (two fingers averaged, Sec. 3.3);
* the largest stable rotational stiffness of the control scheme at that rate
  (:func:`tactstiff.simulation.max_stable_stiffness`, noise-free linearised analysis of the
  hand in force, the paper's by default: it depends on the rate and the scheme, not on the
  array's geometry);
* the probability that the peg crosses the chamfer and enters on the first attempt with
  that touch error (:func:`insertion_success`, over the same seeds; a lost contact is a
  failed first attempt, jamming counted): *from touch alone*, and, with the point's
  ``hold`` set, with the controller's hold deflection and jitter per replicate
  (:func:`hold_terms`: the grasp simulated reading the design's own array at its own rate,
  its own tactile estimate error left out so the touch error counts once; both numbers are
  kept, so the hold's effect is visible).

A square array covers the configured array's square (:func:`coverage_mm`; the paper's 16 mm x
16 mm, 8 x 8 elements at 2 mm): ``pitch = 16 mm / n``; a non-square array has one pitch,
``16 mm / max(rows, cols)``, so its shorter side covers less (an 8 x 4 array covers 16 x 8 mm).
Every parameter is read from the setup in force at call time (:func:`tactstiff.setup.current`).
Seeds come from each point's identity (:func:`tactstiff.sweep.point_seed`), and the
localisation draws depend only on the geometry, so the electronics and schemes of one array
share their contacts (common random numbers).

The parts live by job: the geometry, the threshold and the localisation in
:mod:`tactstiff.design_localisation`, the rates, stiffness limits and hold terms in
:mod:`tactstiff.design_rates`, the insertion success in :mod:`tactstiff.design_success`; this
module evaluates a design point (:func:`evaluate`) and re-exports them.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from . import validation as v
from .design_localisation import (
    CALIBRATION_SEEDS,
    CONFIDENCE,
    CONTACTS,
    COVERAGE_MM,
    ELECTRONICS_SCALES,
    SEEDS,
    THRESHOLDS,
    calibrated_threshold,
    contact_half_range_mm,
    coverage_mm,
    electronics_sensitivity,
    evaluation_seeds,
    localisation,
    sensor_model,
    touch_tilt_deg,
)
from .design_rates import (
    HOLD_REPLICATES,
    MAX_HYPERPERIOD_TICKS,
    MAX_SERVO_RATE_HZ,
    STIFFNESS_RATES,
    analysable_rates,
    analysis_rate,
    hold_terms,
    known_limits,
    limit_at,
    stiffness_limit,
    study_rates,
)
from .design_success import (
    SUCCESS_TRIALS,
    InsertionSuccess,
    insertion_success,
    touch_success_exact,
)
from .params import MM
from .setup import current
from .tactile import readout

__all__ = [
    "CALIBRATION_SEEDS",
    "CONFIDENCE",
    "CONTACTS",
    "COVERAGE_MM",
    "ELECTRONICS_SCALES",
    "HOLD_REPLICATES",
    "MAX_HYPERPERIOD_TICKS",
    "MAX_SERVO_RATE_HZ",
    "SEEDS",
    "STIFFNESS_RATES",
    "SUCCESS_TRIALS",
    "THRESHOLDS",
    "InsertionSuccess",
    "analysable_rates",
    "analysis_rate",
    "calibrated_threshold",
    "contact_half_range_mm",
    "coverage_mm",
    "electronics_sensitivity",
    "evaluate",
    "hold_terms",
    "insertion_success",
    "known_limits",
    "limit_at",
    "localisation",
    "readout_of",
    "sensor_model",
    "stiffness_limit",
    "study_rates",
    "touch_success_exact",
    "touch_tilt_deg",
]


def readout_of(
    n_rows: int,
    n_cols: int,
    electronics: str = "paper",
    mode: str = "serial",
    model: str = "coupled",
) -> readout.ReadoutDesign:
    """The read-out of a design over :func:`coverage_mm` (its pitch from its longer side):
    :func:`tactstiff.tactile.readout.design_readout` with the configured read-out noise."""
    pitch = coverage_mm() / max(n_rows, n_cols)
    return readout.design_readout(n_rows, n_cols, pitch, electronics, mode, model)


def _success_columns(prefix: str, s: InsertionSuccess | None) -> dict[str, float]:
    nan = float("nan")
    values = (nan,) * 5 if s is None else (s.probability, *s.seeds_t, *s.wilson)
    names = ("", "_seeds_t_low", "_seeds_t_high", "_wilson_low", "_wilson_high")
    return {f"{prefix}{n}": x for n, x in zip(names, values, strict=True)}


def evaluate(
    point: Mapping[str, object],
    *,
    limits: Mapping[tuple[str, float], tuple[float, float]] | None = None,
) -> dict[str, float | int | bool | str]:
    """Every metric of one design point (a top-level function for the sweep).

    Parameters
    ----------
    point : mapping
        ``rows``, ``cols`` (int, 2..64; the array covers 16 mm x 16 mm), ``electronics``
        (``"paper"`` or ``"improved"``), ``readout`` (``"serial"`` or ``"row_parallel"``),
        ``scheme`` (a Sec. 5.2 control scheme), and the task: ``chamfer_mm`` and
        ``lever_arm_mm`` (default: the setup in force's, :func:`tactstiff.setup.current`);
        optional ``readout_model`` (``"coupled"``, default, or
        ``"decoupled"``: :data:`tactstiff.tactile.readout.READOUT_MODELS`); optional ``hold``
        (bool): include the controller's hold error;
        optional ``stiffness_rates`` (``"analysable"``, default, or ``"study"``): the rate
        set of :func:`analysis_rate`.
    limits : mapping, optional
        Stiffness brackets already computed, ``{(scheme, rate): (k_max, k_unstable)}``
        (:func:`known_limits`), used instead of computing them again; they must be those of
        the same analysis (the rows are then identical).

    Returns
    -------
    dict
        ``pitch_mm``, ``elements``, ``rate_hz``, ``noise_counts`` and ``element_time_us``
        (the read-out model's), ``analysis_rate_hz`` (NaN below the rate set); the
        ``threshold`` (:func:`calibrated_threshold`); the localisation error (``arc_rms_mm``,
        ``arc_p95_mm`` and their
        ``_low``/``_high`` 95 % bounds over ``seeds`` seeds, ``found_fraction``);
        ``touch_tilt_deg``; ``k_max`` and ``k_unstable`` (N m/rad, NaN where not analysed;
        ``k_unstable`` inf: ``k_max`` is a lower bound); the insertion probability from
        touch alone, ``p_touch_only``, with its 95 % intervals ``p_touch_only_seeds_t_low``
        / ``_high`` (Student-t over the seeds) and ``p_touch_only_wilson_low`` / ``_high``
        (pooled grasps), see :func:`insertion_success`; with ``hold`` true,
        ``hold_deflection_deg``, ``hold_jitter_deg`` (means over the replicates of
        :func:`hold_terms`; P uses each replicate's own) and the same five
        ``p_with_hold`` columns (NaN without); ``p_success`` (with the hold where computed,
        else from touch alone) and its reported interval ``p_hull_low`` / ``p_hull_high``,
        the hull of its t and Wilson intervals.
    """
    from .simulation.stability import SCHEMES

    s = current()
    n_rows = v.integer("rows", point.get("rows"), 2, 64)
    n_cols = v.integer("cols", point.get("cols"), 2, 64)
    electronics = v.one_of("electronics", point.get("electronics"), ("paper", "improved"))
    mode = v.one_of("readout", point.get("readout"), readout.READOUTS)
    scheme = v.one_of("scheme", point.get("scheme"), SCHEMES)
    chamfer = v.scalar_in("chamfer_mm", point.get("chamfer_mm", s.peg.chamfer / MM), 0.0, 20.0)
    lever = v.scalar_in(
        "lever_arm_mm", point.get("lever_arm_mm", s.insertion.lever_arm / MM), 1.0, 1000.0
    )
    rate_set = v.one_of(
        "stiffness_rates", point.get("stiffness_rates", "analysable"), STIFFNESS_RATES
    )
    with_hold = v.flag("hold", point.get("hold", False))
    if limits is not None and not isinstance(limits, Mapping):
        raise ValueError(f"limits must be a mapping or None (got {v.show(limits)})")

    model = v.one_of("readout_model", point.get("readout_model", "coupled"), readout.READOUT_MODELS)
    read = readout_of(n_rows, n_cols, electronics, mode, model)
    rate = read.rate_hz
    analysed = analysis_rate(rate, rate_set)
    loc = localisation(n_rows, n_cols, evaluation_seeds(n_rows, n_cols))
    touch_only = insertion_success(n_rows, n_cols, chamfer, lever)
    nan = float("nan")
    full, bias, jitter = None, nan, nan
    if with_hold:
        replicates = hold_terms(rate, n_rows, n_cols)
        bias, jitter = (float(np.mean(x)) for x in zip(*replicates, strict=True))
        full = insertion_success(n_rows, n_cols, chamfer, lever, hold_replicates=replicates)
    k_max, k_unstable = limit_at(scheme, analysed, limits)
    reported = touch_only if full is None else full
    return {
        "pitch_mm": coverage_mm() / max(n_rows, n_cols),
        "elements": n_rows * n_cols,
        "rate_hz": rate,
        "noise_counts": read.noise_counts,
        "element_time_us": read.element_time_s * 1e6,
        "analysis_rate_hz": analysed,
        **loc,
        "touch_tilt_deg": touch_tilt_deg(loc["arc_rms_mm"]),
        "k_max": k_max,
        "k_unstable": k_unstable,
        **_success_columns("p_touch_only", touch_only),
        "hold_deflection_deg": bias,
        "hold_jitter_deg": jitter,
        **_success_columns("p_with_hold", full),
        "p_success": reported.probability,
        "p_hull_low": reported.low,
        "p_hull_high": reported.high,
    }
