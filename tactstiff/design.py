"""The resolution-rate trade-off of a tactile array as a design question (Sec. 5.2, Sec. 6).

The paper closes on "a fundamental tradeoff between increasing spatial resolution (i.e.
number of array elements) and increasing update rates". This module answers it for one
design point at a time, so a sweep (:func:`tactstiff.sweep.run_sweep`) can cover a grid:

* the update rate of the array (:func:`tactstiff.tactile.readout.update_rate`) and the
  rate the stability analysis uses: the largest analysable rate at most that one
  (:func:`analysis_rate`, a conservative rounding; the 500 Hz controller takes the newest
  frame at every servo tick, so frames need not arrive on whole ticks);
* the localisation error of the array (RMS and 95th percentile of ``|arc error|``, each the
  mean over :data:`SEEDS` seeds with a 95 % interval) over random contacts, and the tilt
  error it gives from touch (two fingers averaged, Sec. 3.3);
* the largest stable rotational stiffness of the control scheme at that rate
  (:func:`tactstiff.simulation.max_stable_stiffness`, noise-free linearised analysis of the
  paper's hand: it depends on the rate and the scheme, not on the array's geometry);
* the probability that the peg crosses the chamfer and enters on the first attempt with
  that touch error (:func:`tactstiff.budget.success_rate`): *from touch alone*, and, with
  the point's ``hold`` set, with the controller's hold bias and jitter at the design's
  analysable rate (:func:`hold_terms`: simulated with the paper's sensor, an approximation
  for other arrays; both numbers are kept, so the hold's effect is visible).

Every array covers the paper's 16 mm x 16 mm (8 x 8 elements at 2 mm): ``pitch = 16 mm / n``.
Seeds come from each point's identity (:func:`tactstiff.sweep.point_seed`), and the
localisation draws depend only on the geometry, so the electronics and schemes of one array
share their contacts (common random numbers).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import replace
from functools import cache

import numpy as np

from . import validation as v
from .params import FINGERTIP, HAND, INSERTION, MM, PEG, TACTILE_ARRAY, TACTILE_MODEL
from .sweep import point_seed
from .tactile import readout

COVERAGE_MM = TACTILE_ARRAY.rows * TACTILE_ARRAY.pitch / MM
"""Side of the square the arrays cover, mm (the paper's 8 x 2 mm = 16 mm)."""

CONTACT_HALF_RANGE_MM = COVERAGE_MM / 2 - 2.0
"""Contacts are drawn within +-6 mm of the centre for every array: half the coarsest pitch
(4 mm, the 4 x 4 array) in from the edge, so every design is judged on the same contacts."""

CONTACTS = 200
"""Random contacts per design point for the localisation error."""

SEEDS = 32
"""Seeds (sensor pattern, contacts and noise) per array for the localisation error."""

SUCCESS_TRIALS = 20_000
"""Sampled grasps per design point for the insertion success (Wilson interval)."""

HOLD_REPLICATES = 8
"""Seeded grasp simulations per analysable rate for the controller's hold error."""


@cache
def hold_terms(rate_hz: float) -> tuple[float, float]:
    """Hold bias and jitter of scheme (a) at ``rate_hz``, degrees (Sec. 5.1-5.2).

    :func:`tactstiff.simulation.hold_error` over :data:`HOLD_REPLICATES` seeded grasps of
    the paper's hand and 8 x 8 sensor: the rate is the design's, the sensor noise the
    paper's (an approximation for other arrays, stated in the results).
    """
    from .simulation import hold_error

    h = hold_error(rate_hz, replicates=HOLD_REPLICATES)
    return float(h.bias_deg), float(h.jitter_deg)


MAX_HYPERPERIOD_TICKS = 20
"""Longest frame-and-servo schedule (ticks) of a rate the design study analyses above 25 Hz
(longer schedules cost seconds per gain; slower rates are one frame per ``k`` ticks)."""


def analysable_rates(servo_rate_hz: float = HAND.servo_rate) -> tuple[float, ...]:
    """Rates the design study's stability analysis takes, Hz, ascending.

    A rate ``servo p / q`` (``p`` frames every ``q`` servo ticks, in lowest terms) can be
    analysed when ``q`` divides the warm-up (:data:`~tactstiff.simulation.stability.
    WARMUP_TICKS`); the study keeps ``q <= MAX_HYPERPERIOD_TICKS`` (every multiple of 25 Hz,
    and 62.5, 187.5 Hz, ...) and the slow rates ``servo / k`` (20, 12.5, 10, 5, 2.5 Hz).
    """
    from math import gcd

    from .simulation.stability import WARMUP_TICKS

    rates = set()
    for q in range(1, WARMUP_TICKS + 1):
        if WARMUP_TICKS % q:
            continue
        for p in range(1, q + 1):
            if gcd(p, q) == 1 and (q <= MAX_HYPERPERIOD_TICKS or p == 1):
                rates.add(servo_rate_hz * p / q)
    return tuple(sorted(rates))


def analysis_rate(rate_hz: float) -> float:
    """The largest analysable rate (:func:`analysable_rates`) at most ``rate_hz``, Hz.

    A conservative rounding: a slower tactile update never allows a stiffer grasp (Fig. 7).
    NaN below the slowest (2.5 Hz: one frame per 200-tick warm-up).

    Parameters
    ----------
    rate_hz : float
        The array's update rate, Hz, in [0, 1e6] (rates above the servo rate are the servo's).

    Returns
    -------
    float
    """
    rate = min(v.scalar_in("rate_hz", rate_hz, 0.0, 1e6), HAND.servo_rate)
    below = [r for r in analysable_rates() if r <= rate * (1 + 1e-12)]
    return max(below) if below else float("nan")


@cache
def stiffness_limit(scheme: str, rate_hz: float) -> tuple[float, float]:
    """The stiffness bracket of ``scheme`` at ``rate_hz``, N m/rad (Sec. 5.2).

    ``(k_max, k_unstable)``: the largest gain found stable and the smallest found unstable
    (``inf`` when none in the searched range is: ``k_max`` is then a lower bound).
    """
    from .simulation import max_stable_stiffness

    limits = max_stable_stiffness((scheme,), (rate_hz,))
    return float(limits.k_max[0, 0]), float(limits.k_unstable[0, 0])


def _array(n_rows: int, n_cols: int):
    pitch = COVERAGE_MM / max(n_rows, n_cols) * MM
    return replace(TACTILE_ARRAY, rows=n_rows, cols=n_cols, pitch=pitch)


@cache
def localisation(n_rows: int, n_cols: int, seeds: tuple[int, ...]) -> dict[str, float]:
    """Arc error of the thresholded centroid on an ``n_rows x n_cols`` array, mm (Sec. 4.2).

    Per seed: :data:`CONTACTS` contacts uniform within :data:`CONTACT_HALF_RANGE_MM` of the
    centre (the same region for every array; the same positions for every array with that
    seed), at the array's nominal force, read through a sensor pattern of
    :func:`tactstiff.tactile.make_sensor` for that array with read-out noise. The RMS and
    the 95th percentile of ``|arc error|`` of each seed are averaged over the seeds, with a
    95 % t-interval (:func:`tactstiff.simulation.mean_ci`): it covers the sensor pattern and
    the contacts.
    """
    from .simulation import mean_ci
    from .tactile import locate, make_sensor, render_frame

    array = _array(n_rows, n_cols)
    rms, p95, found_fraction = [], [], []
    for seed in seeds:
        rng = np.random.default_rng(seed)
        half = CONTACT_HALF_RANGE_MM
        arc = rng.uniform(-half, half, CONTACTS)
        axial = rng.uniform(-half, half, CONTACTS)
        sensor = make_sensor(rng, array=array)
        frames = render_frame(
            arc, axial, TACTILE_MODEL.nominal_force, rng=rng, sensor=sensor, array=array
        )
        est = locate(frames, "thresholded_centroid", array=array)
        found = np.asarray(est.found, dtype=bool)
        err = np.abs(np.asarray(est.arc_mm)[found] - arc[found])
        rms.append(float(np.sqrt(np.mean(err**2))))
        p95.append(float(np.percentile(err, 95)))
        found_fraction.append(float(found.mean()))
    out = {"found_fraction": float(np.mean(found_fraction)), "seeds": len(seeds)}
    for name, values in (("arc_rms", rms), ("arc_p95", p95)):
        if len(values) > 1:
            mean, (low, high) = mean_ci(values)
        else:
            mean = low = high = values[0]
        out |= {f"{name}_mm": mean, f"{name}_low_mm": low, f"{name}_high_mm": high}
    return out


def evaluate(point: Mapping[str, object]) -> dict[str, float | int | bool | str]:
    """Every metric of one design point (a top-level function for the sweep).

    Parameters
    ----------
    point : mapping
        ``rows``, ``cols`` (int, 2..64; the array covers 16 mm x 16 mm), ``electronics``
        (``"paper"`` or ``"improved"``), ``readout`` (``"serial"`` or ``"row_parallel"``),
        ``scheme`` (a Sec. 5.2 control scheme), and the task: ``chamfer_mm`` and
        ``lever_arm_mm``; optional ``hold`` (bool): include the controller's hold error.

    Returns
    -------
    dict
        ``rate_hz``, ``analysis_rate_hz`` (NaN below 2.5 Hz); the localisation error
        (``arc_rms_mm``, ``arc_p95_mm`` and their ``_low``/``_high`` 95 % bounds over
        ``seeds`` seeds, ``found_fraction``); ``touch_tilt_deg``; ``k_max`` and
        ``k_unstable`` (N m/rad, NaN where not analysable; ``k_unstable`` inf: ``k_max`` is a
        lower bound); ``p_success_touch_only`` with ``p_low_touch_only`` and
        ``p_high_touch_only`` (Wilson 95 %); with ``hold`` true, ``hold_bias_deg``,
        ``hold_jitter_deg`` (:func:`hold_terms`) and ``p_success`` with them (NaN without);
        ``p_low``/``p_high``: the interval of ``p_success`` where computed, else of the
        touch-only value.
    """
    from . import budget
    from .simulation.stability import SCHEMES

    n_rows = v.integer("rows", point.get("rows"), 2, 64)
    n_cols = v.integer("cols", point.get("cols"), 2, 64)
    electronics = v.one_of("electronics", point.get("electronics"), ("paper", "improved"))
    mode = v.one_of("readout", point.get("readout"), readout.READOUTS)
    scheme = v.one_of("scheme", point.get("scheme"), SCHEMES)
    chamfer = v.scalar_in("chamfer_mm", point.get("chamfer_mm", PEG.chamfer / MM), 0.0, 20.0)
    lever = v.scalar_in(
        "lever_arm_mm", point.get("lever_arm_mm", INSERTION.lever_arm / MM), 1.0, 1000.0
    )

    rate = readout.update_rate(n_rows, n_cols, electronics, mode)
    analysed = analysis_rate(rate)
    geometry = {"rows": n_rows, "cols": n_cols}
    loc = localisation(n_rows, n_cols, tuple(point_seed(geometry, salt=r) for r in range(SEEDS)))
    touch_deg = math.degrees(loc["arc_rms_mm"] * MM / FINGERTIP.sensor_radius) / math.sqrt(2)
    with_hold = v.flag("hold", point.get("hold", False))
    peg = replace(PEG, chamfer=chamfer * MM)
    setup = replace(INSERTION, lever_arm=lever * MM)

    def success(bias: float, jitter: float):
        return budget.success_rate(
            budget.friction.configured_friction(),
            tactile=True,
            scan_rate=min(rate, HAND.servo_rate),
            trials=SUCCESS_TRIALS,
            seed=point_seed({**geometry, "chamfer_mm": chamfer, "lever_arm_mm": lever}) % 2**32,
            peg=peg,
            setup=setup,
            touch_error_deg=touch_deg,
            hold_bias_deg=bias,
            hold_jitter_deg=jitter,
        )

    touch_only = success(0.0, 0.0)
    nan = float("nan")
    bias, jitter = hold_terms(analysed) if with_hold and math.isfinite(analysed) else (nan, nan)
    full = success(bias, jitter) if math.isfinite(bias) else None
    nan = float("nan")
    k_max, k_unstable = stiffness_limit(scheme, analysed) if math.isfinite(analysed) else (nan, nan)
    return {
        "pitch_mm": COVERAGE_MM / max(n_rows, n_cols),
        "elements": n_rows * n_cols,
        "rate_hz": rate,
        "analysis_rate_hz": analysed,
        **loc,
        "touch_tilt_deg": touch_deg,
        "k_max": k_max,
        "k_unstable": k_unstable,
        "p_success_touch_only": float(touch_only.probability),
        "p_low_touch_only": float(touch_only.low),
        "p_high_touch_only": float(touch_only.high),
        "hold_bias_deg": bias,
        "hold_jitter_deg": jitter,
        "p_success": nan if full is None else float(full.probability),
        "p_low": float(touch_only.low) if full is None else float(full.low),
        "p_high": float(touch_only.high) if full is None else float(full.high),
    }
