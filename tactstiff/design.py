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
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, replace

import numpy as np

from . import stats
from . import validation as v
from .params import MM, TACTILE_ARRAY, TactileModel
from .seeds import identity_seed
from .setup import current, per_setup
from .sweep import point_seed
from .tactile import readout

COVERAGE_MM = TACTILE_ARRAY.rows * TACTILE_ARRAY.pitch / MM
"""Side of the square the paper's array covers, mm (8 x 2 mm = 16 mm); the study uses the
setup in force's, :func:`coverage_mm`."""


def coverage_mm() -> float:
    """Side of the square the arrays cover, mm: the configured array's rows x pitch (the
    paper's 8 x 2 mm = 16 mm, :data:`COVERAGE_MM`), of the setup in force
    (:func:`tactstiff.setup.current`)."""
    array = current().tactile_array
    return array.rows * array.pitch / MM


def contact_half_range_mm() -> float:
    """Half range of the contacts about the centre, mm: ``coverage_mm() / 2 - 2`` (+-6 mm
    for the paper's 16 mm), half the coarsest pitch (4 mm, the 4 x 4 array) in from the edge,
    so every design is judged on the same contacts."""
    return coverage_mm() / 2 - 2.0


CONTACTS = 200
"""Random contacts per design point for the localisation error."""

SEEDS = 32
"""Seeds (sensor pattern, contacts, noise and grasps) per array."""

SUCCESS_TRIALS = 20_000
"""Sampled grasps per seed for the insertion success (:data:`SEEDS` x this per point)."""

CONFIDENCE = 0.95
"""Level of every interval of the design study."""

HOLD_REPLICATES = 8
"""Seeded grasp simulations per analysable rate for the controller's hold error."""

STIFFNESS_RATES = ("analysable", "study")
"""The rate sets a point's ``stiffness_rates`` names: :func:`analysable_rates` (default) or
:func:`study_rates`."""


@per_setup
def hold_terms(rate_hz: float, n_rows: int = 8, n_cols: int = 8) -> tuple[tuple[float, float], ...]:
    """Per-replicate hold deflection and jitter of scheme (a) with an ``n_rows x n_cols``
    array, degrees: ``((deflection, jitter), ...)``.

    :func:`tactstiff.simulation.hold_error` over :data:`HOLD_REPLICATES` seeded grasps of
    the hand in force (the paper's, Sec. 5.1-5.2) reading the design's own array and read-out
    (:func:`sensor_model`) at ``rate_hz`` (at most the servo rate: the controller cannot use
    frames faster than it runs). The paper's 8 x 8 array at 25 or 200 Hz reuses the
    replicates of :func:`tactstiff.simulation.paper_runs`.

    The bias kept is each replicate's *deflection*, calculated - desired: the stiffness
    controller's static offset. The rest of the simulated bias, actual - calculated, is that
    grasp's tactile estimate error, one draw of what the design's touch error
    (:func:`localisation`) already describes; leaving it out counts the touch error once.
    The jitter (RMS about the replicate's mean over the hold) is where the rate enters: a
    slower array holds a staler estimate.

    Parameters
    ----------
    rate_hz : float
        The array's update rate, Hz, > 0.
    n_rows, n_cols : int
        Elements of the array; its longer side spans :func:`coverage_mm` (one pitch for both
        directions: a non-square array covers less along its shorter side), 2..64.

    Returns
    -------
    tuple of (float, float)
        One ``(deflection_deg, jitter_deg)`` per replicate.
    """
    from .simulation import ArraySensor, hold_error

    rate = min(v.scalar_in("rate_hz", rate_hz, 1e-3, 1e6), current().hand.servo_rate)
    n_rows, n_cols = v.integer("n_rows", n_rows, 2, 64), v.integer("n_cols", n_cols, 2, 64)
    sensor = ArraySensor(_array(n_rows, n_cols), sensor_model(n_rows, n_cols))
    h = hold_error(rate, replicates=HOLD_REPLICATES, sensor=sensor)
    return tuple(
        (float(b), float(j))
        for b, j in zip(h.per_trial_deflection_deg, h.per_trial_jitter_deg, strict=True)
    )


MAX_HYPERPERIOD_TICKS = 20
"""Longest frame-and-servo schedule (ticks) of a rate the design study analyses above 25 Hz
(longer schedules cost seconds per gain; slower rates are one frame per ``k`` ticks)."""


MAX_SERVO_RATE_HZ = 1.0e5
"""Fastest servo rate :func:`analysable_rates` takes, Hz (it takes 1 Hz up: 100 kHz is far
beyond any hand's servo, and the rates stay well inside float range)."""


def analysable_rates(servo_rate_hz: float | None = None) -> tuple[float, ...]:
    """Rates the design study's stability analysis takes, Hz, ascending.

    ``servo_rate_hz`` is the hand's servo rate, Hz, in [1, :data:`MAX_SERVO_RATE_HZ`]
    (default: the setup in force, :func:`tactstiff.setup.current`).

    A rate ``servo p / q`` (``p`` frames every ``q`` servo ticks, in lowest terms) can be
    analysed when ``q`` divides the warm-up of the setup in force
    (:func:`~tactstiff.simulation.stability.warmup_ticks`, 200 ticks for the paper's hand, as
    the stability analysis runs at its servo rate); the study keeps
    ``q <= MAX_HYPERPERIOD_TICKS`` (every multiple of 25 Hz, and 62.5, 187.5 Hz, ...) and the
    slow rates ``servo / k`` (20, 12.5, 10, 5, 2.5 Hz).
    """
    from math import gcd

    from .simulation.stability import warmup_ticks

    ticks = warmup_ticks()
    servo_rate_hz = current().hand.servo_rate if servo_rate_hz is None else servo_rate_hz
    servo_rate_hz = v.scalar("servo_rate_hz", servo_rate_hz)
    v.in_closed_interval("servo_rate_hz", servo_rate_hz, 1.0, MAX_SERVO_RATE_HZ)
    rates = set()
    for q in range(1, ticks + 1):
        if ticks % q:
            continue
        for p in range(1, q + 1):
            if gcd(p, q) == 1 and (q <= MAX_HYPERPERIOD_TICKS or p == 1):
                rates.add(servo_rate_hz * p / q)
    return tuple(sorted(rates))


def study_rates() -> tuple[float, ...]:
    """The Sec. 5.2 stiffness study's rates and the servo rate in force, Hz: 25, 50, 100,
    200, 500 for the paper's hand.

    The cheap set of :func:`analysis_rate`: the pipeline has the limits at the first four
    already (:func:`tactstiff.simulation.stability.paper_stiffness_limits`), so only the
    servo rate is analysed anew. Below 25 Hz nothing is analysed (NaN).
    """
    from .simulation.stability import RATES_HZ

    return (*RATES_HZ, current().hand.servo_rate)


def analysis_rate(rate_hz: float, rates: str = "analysable") -> float:
    """The largest rate of the set ``rates`` at most ``rate_hz``, Hz.

    A rounding down. For scheme (a) it is conservative at and above 25 Hz: its limit grows
    with the rate there (Fig. 7; 0.29 N m/rad at 25 Hz to 1.6 at 500 Hz), so the rounded
    value understates it. Scheme (b)'s limit falls from 50 Hz up (the recorded Sec. 5.2
    departure), and scheme (a)'s is not monotone below 25 Hz: there the rounding can
    overstate the limit. NaN below the slowest rate of the set.

    Parameters
    ----------
    rate_hz : float
        The array's update rate, Hz, in [0, 1e6] (rates above the servo rate are the servo's).
    rates : {"analysable", "study"}
        :func:`analysable_rates` (2.5 Hz up) or :func:`study_rates` (25 Hz up).

    Returns
    -------
    float
    """
    rate = min(v.scalar_in("rate_hz", rate_hz, 0.0, 1e6), current().hand.servo_rate)
    which = v.one_of("rates", rates, STIFFNESS_RATES)
    ladder = analysable_rates() if which == "analysable" else study_rates()
    below = [r for r in ladder if r <= rate * (1 + 1e-12)]
    return max(below) if below else float("nan")


@per_setup
def stiffness_limit(scheme: str, rate_hz: float) -> tuple[float, float]:
    """The stiffness bracket of ``scheme`` at ``rate_hz``, N m/rad (Sec. 5.2).

    ``(k_max, k_unstable)``: the largest gain found stable and the smallest found unstable
    (``inf`` when none in the searched range is: ``k_max`` is then a lower bound).

    Cached per setup in this process and on disk beside the derivations (a plain ``.npz``
    keyed by the package's sources, the parameters in force, the scheme and the rate), so the
    workers of a sweep share each analysis instead of each redoing all of them.
    """
    from .codegen import disk_cached
    from .io import read_npz, write_npz
    from .simulation import max_stable_stiffness

    def compute() -> tuple[float, float]:
        limits = max_stable_stiffness((scheme,), (rate_hz,))
        return float(limits.k_max[0, 0]), float(limits.k_unstable[0, 0])

    def load(path) -> tuple[float, float]:
        k = read_npz(path)["limit"]
        return float(k[0]), float(k[1])

    return disk_cached(
        "stiffness-limit",
        compute,
        lambda path, out: write_npz(path, limit=np.array(out)),
        load,
        scheme,
        float(rate_hz),
    )


def known_limits(limits) -> dict[tuple[str, float], tuple[float, float]]:
    """``{(scheme, rate): (k_max, k_unstable)}`` of a computed stiffness study.

    Parameters
    ----------
    limits : tactstiff.simulation.stability.StiffnessLimits
        E.g. :func:`~tactstiff.simulation.stability.paper_stiffness_limits`. Each (scheme,
        rate) pair of :func:`~tactstiff.simulation.max_stable_stiffness` is refined on its
        own, so its bracket is the one :func:`stiffness_limit` computes for the pair alone.

    Returns
    -------
    dict
        N m/rad, for :func:`evaluate`'s ``limits``.
    """
    from .simulation.stability import StiffnessLimits

    if not isinstance(limits, StiffnessLimits):
        raise ValueError(f"limits must be a StiffnessLimits (got {v.show(limits)})")
    return {
        (str(s), float(r)): (float(limits.k_max[i, j]), float(limits.k_unstable[i, j]))
        for i, s in enumerate(limits.schemes)
        for j, r in enumerate(limits.rates)
    }


def _array(n_rows: int, n_cols: int):
    """The array of ``n_rows x n_cols`` square elements whose longer side spans
    :func:`coverage_mm`: one pitch ``coverage_mm() / max(rows, cols)``, so a non-square array
    covers ``rows x pitch`` by ``cols x pitch`` (an 8 x 4 array 16 x 8 mm); the other
    fields are the configured array's."""
    pitch = coverage_mm() / max(n_rows, n_cols) * MM
    return replace(current().tactile_array, rows=n_rows, cols=n_cols, pitch=pitch)


def sensor_model(n_rows: int, n_cols: int, electronics_scale: str = "pressure") -> TactileModel:
    """The read-out of an ``n_rows x n_cols`` design: elements that fill the pitch.

    *Assumed*: each element is as wide as the pitch, as the paper's 2 mm elements at 2 mm
    pitch are (no overlap below 2 mm, no dead band above). Its electronics either keep the
    paper's full-scale *pressure* (``"pressure"``, default: the gain is set so that an element
    reaches ADC full scale at the paper's 1 N per 4 mm^2, so the full-scale, calibration and
    detection forces scale with the element's area and the 1-count noise stays the same
    fraction of the signal), or the paper's per-element *force* scale (``"force"``: counts per
    newton unchanged, so a finer array's smaller elements read less over the same noise; from
    24 x 24 the peak element falls below the 0.04 N detection force and the contact is lost).
    :func:`localisation` compares both (the sensitivity of the design answer to it). The
    reference element is the sensor model of the setup in force
    (:func:`tactstiff.setup.current`; the paper's 2 mm element by default).

    Parameters
    ----------
    n_rows, n_cols : int
        Elements of the array over :func:`coverage_mm`.
    electronics_scale : {"pressure", "force"}
        What the element electronics keep from the paper's array.

    Returns
    -------
    tactstiff.params.TactileModel
    """
    if electronics_scale not in ELECTRONICS_SCALES:
        raise ValueError(
            f"electronics_scale must be one of {ELECTRONICS_SCALES} "
            f"(got {v.show(electronics_scale)})"
        )
    pitch = _array(n_rows, n_cols).pitch
    base = current().tactile_model
    model = replace(base, element_width=pitch)
    if electronics_scale == "force":
        return model
    area = (pitch / base.element_width) ** 2
    return replace(
        model,
        full_scale_force=base.full_scale_force * area,
        calibration_force=base.calibration_force * area,
        detection_force=base.detection_force * area,
    )


ELECTRONICS_SCALES = ("pressure", "force")
"""What a design's element electronics keep from the paper's array (:func:`sensor_model`)."""


def _seeds(n_rows: int, n_cols: int) -> tuple[int, ...]:
    """The :data:`SEEDS` localisation seeds of an array (from its geometry alone)."""
    geometry = {"rows": n_rows, "cols": n_cols}
    return tuple(point_seed(geometry, salt=r) for r in range(SEEDS))


THRESHOLDS = tuple(round(0.05 * k, 2) for k in range(1, 13))
"""Thresholds (fractions of the peak element) a design's calibration chooses from: 0.05-0.6."""

CALIBRATION_SEEDS = 16
"""Seeds of a design's threshold calibration (contacts, pattern and noise of their own)."""


def _calibration_seeds(n_rows: int, n_cols: int) -> tuple[int, ...]:
    """Seeds of the threshold calibration: disjoint from the evaluation seeds (:func:`_seeds`)."""
    geometry = {"rows": n_rows, "cols": n_cols, "use": "threshold calibration"}
    return tuple(point_seed(geometry, salt=r) for r in range(CALIBRATION_SEEDS))


@per_setup
def calibrated_threshold(n_rows: int, n_cols: int) -> float:
    """The thresholded centroid's threshold of an ``n_rows x n_cols`` design (Sec. 4.2).

    The rule, the same for every design: of :data:`THRESHOLDS`, the one with the smallest
    arc RMS error (mean over :data:`CALIBRATION_SEEDS` calibration seeds of
    :func:`localisation`'s contacts, sensor patterns and noise, drawn apart from the
    evaluation seeds) at the design's pitch. The paper's 0.3 was chosen for its 2 mm array
    (chapter 03); a coarser array keeps more of its few elements with a lower threshold, so
    each design is judged at its own best rather than at the 2 mm array's.

    Parameters
    ----------
    n_rows, n_cols : int
        Elements of the array, 2..64.

    Returns
    -------
    float
        The threshold, a fraction of the frame's peak element.
    """
    from .codegen import disk_cached
    from .io import read_npz, write_npz

    n_rows, n_cols = v.integer("n_rows", n_rows, 2, 64), v.integer("n_cols", n_cols, 2, 64)

    def compute() -> float:
        seeds = _calibration_seeds(n_rows, n_cols)
        rms = []
        for t in THRESHOLDS:
            errors = [_seed_errors(n_rows, n_cols, q, threshold=t)[0] for q in seeds]
            rms.append(np.nanmean(errors) if np.isfinite(errors).any() else math.inf)
        return float(THRESHOLDS[int(np.argmin(rms))])

    return disk_cached(
        "calibrated-threshold",
        compute,
        lambda path, t: write_npz(path, threshold=np.array([t])),
        lambda path: float(read_npz(path)["threshold"][0]),
        n_rows,
        n_cols,
    )


@per_setup
def _seed_errors(
    n_rows: int,
    n_cols: int,
    seed: int,
    electronics_scale: str = "pressure",
    threshold: float | None = None,
) -> tuple[float, float, float]:
    """(RMS, 95th percentile of ``|arc error|`` in mm, found fraction) of one seed, at the
    given threshold (default the configured sensor's)."""
    from .tactile import locate, make_sensor, render_frame

    array, model = _array(n_rows, n_cols), sensor_model(n_rows, n_cols, electronics_scale)
    if threshold is not None:
        model = replace(model, threshold=threshold)
    rng = np.random.default_rng(seed)
    half = contact_half_range_mm()
    arc = rng.uniform(-half, half, CONTACTS)
    axial = rng.uniform(-half, half, CONTACTS)
    sensor = make_sensor(rng, model=model, array=array)
    frames = render_frame(
        arc, axial, model.nominal_force, rng=rng, sensor=sensor, model=model, array=array
    )
    est = locate(frames, "thresholded_centroid", model=model, array=array)
    found = np.asarray(est.found, dtype=bool)
    if not found.any():  # every contact lost (only with electronics_scale="force")
        return math.nan, math.nan, 0.0
    err = np.abs(np.asarray(est.arc_mm)[found] - arc[found])
    return float(np.sqrt(np.mean(err**2))), float(np.percentile(err, 95)), float(found.mean())


def electronics_sensitivity(
    sizes: tuple[int, ...] = (4, 8, 16, 24, 32), seeds: int = 8
) -> dict[str, np.ndarray]:
    """How the design's localisation depends on the element electronics (:func:`sensor_model`).

    For square arrays of ``sizes`` elements per side: the arc RMS error (mean over the first
    ``seeds`` seeds of :func:`localisation`, mm, over the contacts found) and the fraction of
    contacts found, with the full-scale pressure kept (the design study's assumption) and with
    the paper's per-element force scale.

    Parameters
    ----------
    sizes : tuple of int
        Elements per side, 2..64.
    seeds : int
        Seeds per array, 1..:data:`SEEDS`.

    Returns
    -------
    dict of numpy.ndarray
        ``n``, ``arc_rms_pressure_mm``, ``found_pressure``, ``arc_rms_force_mm``,
        ``found_force`` (NaN RMS where no contact is found).
    """
    sizes = tuple(v.integer("sizes", n, 2, 64) for n in sizes)
    seeds = v.integer("seeds", seeds, 1, SEEDS)
    out: dict[str, list] = {"n": list(sizes)}
    for scale in ELECTRONICS_SCALES:
        rows = [
            np.array([_seed_errors(n, n, q, scale) for q in _seeds(n, n)[:seeds]]) for n in sizes
        ]
        out[f"arc_rms_{scale}_mm"] = [
            float(np.mean(r[r[:, 2] > 0, 0])) if (r[:, 2] > 0).any() else math.nan for r in rows
        ]
        out[f"found_{scale}"] = [float(r[:, 2].mean()) for r in rows]
    return {k: np.asarray(x) for k, x in out.items()}


@per_setup
def localisation(
    n_rows: int, n_cols: int, seeds: tuple[int, ...], threshold: float | None = None
) -> dict[str, float]:
    """Arc error of the thresholded centroid on an ``n_rows x n_cols`` array, mm (Sec. 4.2).

    Per seed: :data:`CONTACTS` contacts uniform within :func:`contact_half_range_mm` of the
    centre (the same region for every array; the same positions for every array with that
    seed), at the array's nominal force, read through a sensor pattern of
    :func:`tactstiff.tactile.make_sensor` for that array with read-out noise. The RMS and
    the 95th percentile of ``|arc error|`` of each seed are averaged over the seeds, with a
    95 % t-interval (:func:`tactstiff.simulation.mean_ci`): it covers the sensor pattern and
    the contacts. The threshold is the design's own (:func:`calibrated_threshold`) unless
    one is given; it is returned as ``threshold``.
    """
    from .simulation import mean_ci

    t = calibrated_threshold(n_rows, n_cols) if threshold is None else float(threshold)
    per_seed = np.array([_seed_errors(n_rows, n_cols, s, threshold=t) for s in seeds])
    out = {"threshold": t, "found_fraction": float(per_seed[:, 2].mean()), "seeds": len(seeds)}
    for name, values in (("arc_rms", per_seed[:, 0]), ("arc_p95", per_seed[:, 1])):
        if len(values) > 1:
            mean, (low, high) = mean_ci(values, CONFIDENCE)
        else:
            mean = low = high = float(values[0])
        out |= {f"{name}_mm": mean, f"{name}_low_mm": low, f"{name}_high_mm": high}
    return out


def touch_tilt_deg(arc_rms_mm: float) -> float:
    """Tilt error from touch of an arc RMS, degrees (Sec. 3.3).

    The arc on the sensing radius ``R_s`` as an angle, two fingers averaged:
    ``degrees(arc / R_s) / sqrt(2)``.

    Parameters
    ----------
    arc_rms_mm : float
        RMS arc error of the contact localisation, mm, in [0, 100].

    Returns
    -------
    float
    """
    arc = v.scalar_in("arc_rms_mm", arc_rms_mm, 0.0, 100.0)
    return math.degrees(arc * MM / current().fingertip.sensor_radius) / math.sqrt(2)


@dataclass(frozen=True)
class InsertionSuccess:
    """First-attempt insertion probability of one array over its seeds (Sec. 5.2).

    Attributes
    ----------
    probability : float
        Mean over the seeds of each seed's fraction of successful grasps.
    seeds_t : (float, float)
        95 % Student-t interval of the per-seed fractions over the seeds (clipped to
        [0, 1]): it covers the seed-to-seed variation of the touch error (sensor pattern,
        contacts, noise) and the sampling of the grasps; zero width when every seed gives
        the same fraction.
    wilson : (float, float)
        95 % Wilson interval of the pooled successes over all seeds' grasps: the grasp
        sampling alone, never of zero width.
    low, high : float
        The reported interval: the hull of the two (the lower of the lows, the higher of
        the highs). A design meets a target when ``low`` reaches it.
    per_seed : tuple of float
        Each seed's fraction.
    touch_deg : tuple of float
        Each seed's touch error RMS, degrees (:func:`touch_tilt_deg` of its arc RMS).
    trials : int
        Grasps per seed.
    found : tuple of float
        Each seed's fraction of contacts the array found. A grasp whose contact is lost
        gives no tilt reading: it is not inserted on the first attempt (the hand regrasps),
        so each seed's successes are thinned by its found fraction (a seeded binomial draw;
        nothing changes where every contact is found).
    """

    probability: float
    seeds_t: tuple[float, float]
    wilson: tuple[float, float]
    per_seed: tuple[float, ...]
    touch_deg: tuple[float, ...]
    trials: int
    found: tuple[float, ...] = ()

    @property
    def low(self) -> float:
        """Lower end of the hull interval."""
        return min(self.seeds_t[0], self.wilson[0])

    @property
    def high(self) -> float:
        """Upper end of the hull interval."""
        return max(self.seeds_t[1], self.wilson[1])


def insertion_success(
    n_rows: int,
    n_cols: int,
    chamfer_mm: float | None = None,
    lever_arm_mm: float | None = None,
    hold_bias_deg: float = 0.0,
    hold_jitter_deg: float = 0.0,
    threshold: float | None = None,
    hold_replicates: tuple[tuple[float, float], ...] | None = None,
) -> InsertionSuccess:
    """P(first-attempt insertion) with an ``n_rows x n_cols`` array's touch error (Sec. 5.2).

    For each of the array's :data:`SEEDS` seeds, :data:`SUCCESS_TRIALS` grasps of
    :func:`tactstiff.budget.success_rate` (the configured friction, tactile) with a normal
    touch error of that seed's RMS (:func:`touch_tilt_deg` of the seed's arc RMS,
    :func:`localisation`) and the given hold terms; each seed's grasps have their own
    stream, from the geometry, the task and the seed's index. The probability is the mean
    over the seeds, reported with the hull of the t-interval over the seeds and the pooled
    Wilson interval (:class:`InsertionSuccess`). Given as scalars the hold terms' own
    uncertainty is not included; given per replicate (``hold_replicates``) it is, through
    the interval over the seeds.

    Parameters
    ----------
    n_rows, n_cols : int
        Elements, 2..64 each (the longer side spans :func:`coverage_mm`; one pitch for both
        directions, so a non-square array covers ``rows x pitch`` by ``cols x pitch``).
    chamfer_mm : float, optional
        Chamfer, mm, in [0, 20] (default: the peg of the setup in force,
        :func:`tactstiff.setup.current`).
    lever_arm_mm : float, optional
        Grasp-to-tip lever arm, mm, in [1, 1000] (default: the task of the setup in force,
        :func:`tactstiff.setup.current`).
    hold_bias_deg, hold_jitter_deg : float
        The controller's hold bias (signed, in [-10, 10]) and jitter RMS (in [0, 10]),
        degrees; 0: from touch alone.
    threshold : float, optional
        The thresholded centroid's threshold, in [0, 0.95] of the peak (default the design's
        own, :func:`calibrated_threshold`).
    hold_replicates : tuple of (float, float), optional
        Per-replicate ``(bias, jitter)`` in degrees (:func:`hold_terms`) instead of the two
        scalars: seed ``r`` uses replicate ``r mod len``, so the interval over the seeds
        covers the hold's replicate-to-replicate spread.

    Returns
    -------
    InsertionSuccess
    """
    s = current()
    chamfer_mm = s.peg.chamfer / MM if chamfer_mm is None else chamfer_mm
    lever_arm_mm = s.insertion.lever_arm / MM if lever_arm_mm is None else lever_arm_mm
    if threshold is not None:
        threshold = v.scalar_in("threshold", threshold, 0.0, 0.95)
    if hold_replicates is None:
        hold = (
            (
                v.scalar_in("hold_bias_deg", hold_bias_deg, -10.0, 10.0),
                v.scalar_in("hold_jitter_deg", hold_jitter_deg, 0.0, 10.0),
            ),
        )
    else:
        if not isinstance(hold_replicates, tuple) or not hold_replicates:
            raise ValueError(
                "hold_replicates must be a non-empty tuple of (bias, jitter) pairs, degrees"
            )
        hold = tuple(
            (
                v.scalar_in("hold_replicates bias", b, -10.0, 10.0),
                v.scalar_in("hold_replicates jitter", j, 0.0, 10.0),
            )
            for b, j in hold_replicates
        )
    n_rows, n_cols = v.integer("n_rows", n_rows, 2, 64), v.integer("n_cols", n_cols, 2, 64)
    return _insertion_success(
        n_rows,
        n_cols,
        v.scalar_in("chamfer_mm", chamfer_mm, 0.0, 20.0),
        v.scalar_in("lever_arm_mm", lever_arm_mm, 1.0, 1000.0),
        hold,
        calibrated_threshold(n_rows, n_cols) if threshold is None else threshold,
    )


@per_setup
def _insertion_success(
    n_rows: int,
    n_cols: int,
    chamfer: float,
    lever: float,
    hold: tuple[tuple[float, float], ...],
    threshold: float,
) -> InsertionSuccess:
    """:func:`insertion_success`, cached per setup in this process and on disk (a plain ``.npz``
    keyed by the sources, the parameters in force and these arguments), so the processes
    of ``make test`` (tests, notebooks, the data check) compute each array once."""
    from .codegen import disk_cached

    task = (n_rows, n_cols, chamfer, lever, hold, threshold)
    return disk_cached(
        "insertion-success",
        lambda: _compute_insertion_success(task),
        _save_success,
        _load_success,
        *task,
    )


def _save_success(path, s: InsertionSuccess) -> None:
    from .io import write_npz

    write_npz(
        path,
        scalars=np.array([s.probability, *s.seeds_t, *s.wilson, s.trials], dtype=float),
        per_seed=np.asarray(s.per_seed, dtype=float),
        touch_deg=np.asarray(s.touch_deg, dtype=float),
        found=np.asarray(s.found, dtype=float),
    )


def _load_success(path) -> InsertionSuccess:
    from .io import read_npz

    z = read_npz(path)
    p, t_low, t_high, w_low, w_high, trials = (float(x) for x in z["scalars"])
    return InsertionSuccess(
        probability=p,
        seeds_t=(t_low, t_high),
        wilson=(w_low, w_high),
        per_seed=tuple(float(x) for x in z["per_seed"]),
        touch_deg=tuple(float(x) for x in z["touch_deg"]),
        trials=int(trials),
        found=tuple(float(x) for x in z["found"]),
    )


def _compute_insertion_success(task: tuple) -> InsertionSuccess:
    """The Monte Carlo of :func:`_insertion_success` for ``task``, its arguments in order."""
    n_rows, n_cols, chamfer, lever, hold, threshold = task
    from . import budget
    from .simulation import mean_ci

    s = current()
    peg = replace(s.peg, chamfer=chamfer * MM)
    setup = replace(s.insertion, lever_arm=lever * MM)
    task = {"rows": n_rows, "cols": n_cols, "chamfer_mm": chamfer, "lever_arm_mm": lever}
    mu = budget.friction.configured_friction()
    successes, touch, found = [], [], []
    for r, seed in enumerate(_seeds(n_rows, n_cols)):
        rms, _, found_fraction = _seed_errors(n_rows, n_cols, seed, threshold=threshold)
        touch.append(touch_tilt_deg(rms))
        found.append(found_fraction)
        sr = budget.success_rate(
            mu,
            tactile=True,
            trials=SUCCESS_TRIALS,
            seed=point_seed(task, salt=r) % 2**32,
            peg=peg,
            setup=setup,
            touch_error_deg=touch[-1],
            hold_bias_deg=hold[r % len(hold)][0],
            hold_jitter_deg=hold[r % len(hold)][1],
        )
        lost = np.random.default_rng(identity_seed("lost contacts", task, r))
        successes.append(int(lost.binomial(int(sr.successes), min(1.0, found_fraction))))
    k = np.array(successes)
    fractions = k / SUCCESS_TRIALS
    mean, (t_low, t_high) = mean_ci(fractions, CONFIDENCE)
    w_low, w_high = stats.wilson_interval(k.sum(), k.size * SUCCESS_TRIALS, CONFIDENCE)
    return InsertionSuccess(
        probability=float(mean),
        seeds_t=(max(float(t_low), 0.0), min(float(t_high), 1.0)),
        wilson=(float(w_low), float(w_high)),
        per_seed=tuple(float(f) for f in fractions),
        touch_deg=tuple(touch),
        trials=SUCCESS_TRIALS,
        found=tuple(found),
    )


def touch_success_exact(
    touch_error_deg: float,
    chamfer_mm: float | None = None,
    lever_arm_mm: float | None = None,
) -> float:
    """Closed form of the touch-only success probability, no hold error (checks the Monte Carlo).

    With the tilt sensed (the initial tilt uniform in ``+-xi_max``, sensed within the
    array's half range ``h``: a fraction ``min(1, h / xi_max)``) and compensated, the tilt
    left is a normal touch error ``t`` of RMS ``s``; the tip error ``L sin t + u`` adds a
    positioning error ``u`` uniform in ``+-e``. The peg crosses the chamfer allowance ``A``
    and is inserted below ``theta_m`` and below Whitney's wedging tilt ``theta_w`` (above it
    the peg can wedge and counts as jammed, as in :func:`tactstiff.budget.success_rate`);
    with ``theta_m`` standing for ``min(theta_m, theta_w)``,

    .. math::

        P = \\min(1, h / \\xi_{max}) \\frac{1}{2e} \\int_{-e}^{e}
            \\Phi\\left(\\frac{\\min(\\theta_m, \\operatorname{asin}((A - u) / L))}{s}\\right)
            - \\Phi\\left(\\frac{\\max(-\\theta_m, \\operatorname{asin}((-A - u) / L))}{s}
            \\right) du

    (Gauss-Legendre quadrature, 64 nodes; the plain average of ``Phi`` when ``e = 0``).

    Parameters
    ----------
    touch_error_deg : float
        RMS of the touch error, degrees, in (0, 90].
    chamfer_mm : float, optional
        Chamfer, mm, in [0, 20] (default: the peg of the setup in force,
        :func:`tactstiff.setup.current`).
    lever_arm_mm : float, optional
        Grasp-to-tip lever arm, mm, in [1, 1000] (default: the task of the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    float
    """
    from scipy.special import ndtr

    from . import budget, friction, insertion

    setup = current()
    peg, task = setup.peg, setup.insertion
    chamfer_mm = peg.chamfer / MM if chamfer_mm is None else chamfer_mm
    lever_arm_mm = task.lever_arm / MM if lever_arm_mm is None else lever_arm_mm
    s = math.radians(v.scalar_in("touch_error_deg", touch_error_deg, 0.0, 90.0))
    if not s > 0:
        raise ValueError("touch_error_deg must be positive (got 0)")
    chamfer = v.scalar_in("chamfer_mm", chamfer_mm, 0.0, 20.0) * MM
    lever = v.scalar_in("lever_arm_mm", lever_arm_mm, 1.0, 1000.0) * MM
    allowance = float(insertion.chamfer_allowance(chamfer, peg.diameter, peg.clearance))
    theta_m = math.radians(float(insertion.max_entry_tilt(peg.diameter, peg.clearance)))
    # a tilt above Whitney's wedging tilt can wedge: jammed (budget.success_rate's P(inserted))
    theta_m = min(
        theta_m,
        math.radians(
            float(insertion.wedging_tilt(peg.diameter, peg.clearance, task.slot_friction))
        ),
    )
    mu = friction.configured_friction()
    tip = setup.fingertip.contact_radius
    xi_max = float(friction.limiting_orientation(mu, peg.handle_width, tip))
    sensed = min(1.0, budget.array_half_range_deg() / xi_max) if xi_max > 0 else 1.0
    e = task.positioning_error
    nodes, weights = np.polynomial.legendre.leggauss(64)
    u, w = (e * nodes, weights / 2) if e > 0 else (np.zeros(1), np.ones(1))
    high = np.minimum(theta_m, np.arcsin(np.clip((allowance - u) / lever, -1, 1)))
    low = np.maximum(-theta_m, np.arcsin(np.clip((-allowance - u) / lever, -1, 1)))
    inside = np.clip(ndtr(high / s) - ndtr(low / s), 0.0, 1.0)
    return float(sensed * np.sum(w * inside))


def limit_at(
    scheme: str,
    rate_hz: float,
    limits: Mapping[tuple[str, float], tuple[float, float]] | None = None,
) -> tuple[float, float]:
    """``(k_max, k_unstable)`` of ``scheme`` at an analysis rate, N m/rad (Sec. 5.2).

    Parameters
    ----------
    scheme : str
        A Sec. 5.2 scheme (:data:`~tactstiff.simulation.stability.SCHEMES`).
    rate_hz : float
        An analysis rate (:func:`analysis_rate`), Hz; NaN: not analysed, NaN limits.
    limits : mapping, optional
        Brackets already computed (:func:`known_limits`): used where they hold the pair,
        else :func:`stiffness_limit` computes it.

    Returns
    -------
    (float, float)
    """
    if not math.isfinite(rate_hz):
        return float("nan"), float("nan")
    if limits is not None and (scheme, rate_hz) in limits:
        k_max, k_unstable = limits[(scheme, rate_hz)]
        return float(k_max), float(k_unstable)
    return stiffness_limit(scheme, rate_hz)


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
    loc = localisation(n_rows, n_cols, _seeds(n_rows, n_cols))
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
