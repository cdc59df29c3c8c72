"""First-attempt insertion success of a tactile-array design (Sec. 5.2).

:func:`insertion_success`: the probability that the peg crosses the chamfer and enters on the
first attempt with a design's touch error (and, given, the controller's hold terms), over the
design's seeds, with the hull of a Student-t and a Wilson interval
(:class:`InsertionSuccess`; cached per setup and on disk), and its closed form for the touch
error alone (:func:`touch_success_exact`, which checks the Monte Carlo). Every parameter is
read from the setup in force at call time (:func:`tactstiff.setup.current`); the study that
uses these is :mod:`tactstiff.design`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from . import stats
from . import validation as v
from .design_localisation import (
    CONFIDENCE,
    calibrated_threshold,
    evaluation_seeds,
    seed_errors,
    touch_tilt_deg,
)
from .params import MM
from .seeds import identity_seed
from .setup import current, per_setup
from .sweep import point_seed

SUCCESS_TRIALS = 20_000
"""Sampled grasps per seed for the insertion success (:data:`SEEDS` x this per point)."""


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
    for r, seed in enumerate(evaluation_seeds(n_rows, n_cols)):
        rms, _, found_fraction = seed_errors(n_rows, n_cols, seed, threshold=threshold)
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
