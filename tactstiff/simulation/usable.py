"""The usable rotational stiffness: the largest gain at which the task still succeeds (Sec. 5.2).

The noise-free stability ceiling (:func:`~.stability.max_stable_stiffness`) says where the
held grasp's perturbations stop decaying. The task needs more: over the full
lift-rotate-hold with sensor noise, no trial may drop or slide the peg
(:mod:`~.outcomes`), and the orientation error at the insertion must stay inside the chamfer's
tilt allowance with margin. A gain is **usable** when, over :data:`SEEDS` noisy trials of the
whole Sec. 5.1 scenario,

- every trial held the peg (no drop, no slide, no limit cycle, no divergence), and
- three times the RMS of ``actual - desired`` over the final holds (bias and jitter together,
  pooled over the trials) is at most :data:`ERROR_SHARE` of the chamfer's tilt allowance
  (0.644 deg for the paper's peg: :func:`tactstiff.insertion.tilt_for_tip_error`). Half the
  allowance leaves the other half to the touch error of the insertion budget; the study also
  reports :data:`ALTERNATIVE_SHARE` (the whole allowance) to show the threshold's effect.

The usable stiffness is bracketed on a geometric ladder of gains (ratio :data:`LADDER`) up to
the stability ceiling, refined with :data:`REFINE` gains: the largest usable gain and the next
gain tried above it. Too soft a gain fails too (the peg deflects under its own weight and the
squeeze couple), so the usable gains form a band; its upper end is the usable stiffness.
Seeds come from each trial's identity (scheme, rate, replicate) and are shared by the gains
(common random numbers). About 25 s for the paper's three schemes at four rates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..params import Insertion, Peg, SimulationModel
from ..setup import current, per_setup
from .controller import FINAL_HOLD, unchecked_phase_times
from .outcomes import trial_outcomes
from .runs import simulate
from .trials import make_trials, trial_seed

SEEDS = 32
"""Noisy trials per gain."""
ERROR_SHARE = 0.5
"""Share of the chamfer's tilt allowance the 3-sigma orientation error may take."""
ALTERNATIVE_SHARE = 1.0
"""The looser threshold reported beside it (the whole allowance)."""
LADDER = 2.0
"""Ratio of the coarse ladder of gains."""
REFINE = 3
"""Gains tried between the last usable and the first unusable gain of the ladder (so the
bracket's ratio is ``LADDER ** (1 / (REFINE + 1))``, 1.19)."""
LOWEST_GAIN = 0.03
"""Lowest gain tried, N m/rad."""


def tilt_allowance_deg(peg: Peg | None = None, setup: Insertion | None = None) -> float:
    """The chamfer's tilt allowance: the tilt whose tip error equals the chamfer allowance.

    ``peg`` and ``setup`` (the insertion task) default: the setup in force
    (:func:`tactstiff.setup.current`)."""
    from ..insertion import chamfer_allowance, tilt_for_tip_error

    in_force = current()
    peg = in_force.peg if peg is None else peg
    setup = in_force.insertion if setup is None else setup

    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    return float(tilt_for_tip_error(allowance, setup.lever_arm))


@dataclass(frozen=True)
class GainTrials:
    """The noisy full-scenario trials of one (scheme, rate, gain).

    Attributes
    ----------
    held : int
        Trials that held the peg.
    outcomes : dict of str to int
        Trials per outcome.
    error_rms_deg : float
        RMS of ``actual - desired`` over the final holds of the trials that held, pooled, deg.
    error_rms_low_deg, error_rms_high_deg : float
        Its 95 % interval over the trials (bootstrap of the per-trial mean squares).
    """

    held: int
    outcomes: dict
    error_rms_deg: float
    error_rms_low_deg: float
    error_rms_high_deg: float


def _evaluate(
    scheme: str, rate: float, gains: list[float], seeds: int, model: SimulationModel
) -> list[GainTrials]:
    n = len(gains)
    reps = [trial_seed(scheme, rate, 0, r) for r in range(seeds)]
    trials = make_trials(
        [scheme] * (n * seeds),
        k_theta=np.repeat(gains, seeds),
        tactile_rate=rate,
        noise=True,
        seed=np.tile(reps, n),
        model=model,
    )
    run = simulate(trials, model=model, progress=False)
    outs = trial_outcomes(run, model)
    end = np.asarray(unchecked_phase_times(run.t_grasp_s, model).end)
    t = run.time_s[:, None]
    hold = (t >= end[None, :] - FINAL_HOLD - 1e-9) & (t <= end[None, :] + 1e-9)
    err = run.actual_deg - run.desired_deg
    rng = np.random.default_rng(0)
    result = []
    for g in range(n):
        ks = range(g * seeds, (g + 1) * seeds)
        counts: dict[str, int] = {}
        for k in ks:
            counts[outs[k].outcome] = counts.get(outs[k].outcome, 0) + 1
        held = [k for k in ks if outs[k].held]
        ms = np.array([np.mean(err[hold[:, k], k] ** 2) for k in held])
        if ms.size:
            boot = rng.choice(ms, size=(2000, ms.size)).mean(axis=1)
            rms = float(np.sqrt(ms.mean()))
            lo, hi = (float(np.sqrt(q)) for q in np.percentile(boot, [2.5, 97.5]))
        else:
            rms = lo = hi = np.nan
        result.append(GainTrials(len(held), counts, rms, lo, hi))
    return result


@dataclass(frozen=True)
class UsableStiffness:
    """The usable stiffness per scheme and rate, at two error thresholds.

    Attributes
    ----------
    schemes : tuple of str
    rates : (R,) array
    shares : tuple of float
        The thresholds, as shares of the tilt allowance (:data:`ERROR_SHARE`,
        :data:`ALTERNATIVE_SHARE`).
    allowance_deg : float
        The chamfer's tilt allowance.
    low, high : (K, S, R) arrays
        The bracket per threshold: the largest usable gain and the next gain tried above it
        (inf where every gain up to the ceiling was usable; NaN where none was).
    error_3sigma_deg, error_3sigma_high_deg : (K, S, R) arrays
        Three times the RMS error at ``low`` and the upper end of its 95 % interval.
    failure : (K, S, R) array of str
        Why the gain at ``high`` is not usable (the outcomes that occurred, or the error).
    seeds : int
    """

    schemes: tuple
    rates: np.ndarray
    shares: tuple
    allowance_deg: float
    low: np.ndarray
    high: np.ndarray
    error_3sigma_deg: np.ndarray
    error_3sigma_high_deg: np.ndarray
    failure: np.ndarray
    seeds: int


def _usable(g: GainTrials, seeds: int, limit_deg: float) -> bool:
    return g.held == seeds and 3 * g.error_rms_deg <= limit_deg


def _why(g: GainTrials, seeds: int, limit_deg: float) -> str:
    bad = {k: v for k, v in g.outcomes.items() if k != "held"}
    if bad:
        return ", ".join(f"{v} of {seeds} {k}" for k, v in sorted(bad.items()))
    return f"3-sigma error {3 * g.error_rms_deg:.2f} deg > {limit_deg:.2f} deg"


@per_setup
def paper_usable_stiffness() -> UsableStiffness:
    """:func:`usable_stiffness` of the configured hand's schemes and rates (about 25 s).

    Cached per process and setup (:func:`tactstiff.setup.current`) and on disk beside the
    derivations (:func:`tactstiff.codegen.cache_dir`; ``TACTSTIFF_CACHE=off`` computes every
    time) as a plain ``.npz`` (no pickle), keyed by the package's sources and every parameter
    object in force, so ``make test``'s processes (the tests, the notebooks, the data check)
    compute it once per machine and code.
    """
    from ..codegen import disk_cached
    from .stability import paper_stiffness_limits

    return disk_cached(
        "usable-stiffness",
        lambda: usable_stiffness(ceilings=paper_stiffness_limits().k_unstable),
        _save,
        _load,
    )


@per_setup
def usable_at(scheme: str, rate_hz: float) -> tuple[float, float]:
    """The usable bracket ``(low, high)`` of one scheme at one rate at the stated threshold
    (:data:`ERROR_SHARE`), N m/rad: from :func:`paper_usable_stiffness` at its rates, else
    computed for this pair (a few seconds; cached per process and setup)."""
    u = paper_usable_stiffness()
    if scheme in u.schemes and rate_hz in u.rates:
        i, j = u.schemes.index(scheme), int(np.flatnonzero(u.rates == rate_hz)[0])
        return float(u.low[0, i, j]), float(u.high[0, i, j])
    one = usable_stiffness((scheme,), (rate_hz,), shares=(ERROR_SHARE,))
    return float(one.low[0, 0, 0]), float(one.high[0, 0, 0])


_ARRAYS = ("low", "high", "error_3sigma_deg", "error_3sigma_high_deg", "rates")


def _save(path, u: UsableStiffness) -> None:
    from ..io import write_npz

    write_npz(
        path,
        **{k: getattr(u, k) for k in _ARRAYS},
        failure=np.asarray(u.failure, dtype=str),
        schemes=np.asarray(u.schemes, dtype=str),
        shares=np.asarray(u.shares, dtype=float),
        scalars=np.array([u.allowance_deg, u.seeds], dtype=float),
    )


def _load(path) -> UsableStiffness:
    from ..io import read_npz

    z = read_npz(path)
    allowance, seeds = (float(x) for x in z["scalars"])
    return UsableStiffness(
        schemes=tuple(str(x) for x in z["schemes"]),
        shares=tuple(float(x) for x in z["shares"]),
        allowance_deg=allowance,
        failure=np.array(z["failure"], dtype=object),
        seeds=int(seeds),
        **{k: z[k] for k in _ARRAYS},
    )


def usable_stiffness(
    schemes: tuple[str, ...] = ("tactile_filtered", "tactile_interpolated", "model"),
    rates: tuple[float, ...] = (25.0, 50.0, 100.0, 200.0),
    *,
    ceilings: np.ndarray | None = None,
    seeds: int = SEEDS,
    shares: tuple[float, ...] = (ERROR_SHARE, ALTERNATIVE_SHARE),
    model: SimulationModel | None = None,
) -> UsableStiffness:
    """Bracket the usable stiffness per scheme, rate and threshold (module docstring).

    Parameters
    ----------
    schemes, rates : tuple
        Sec. 5.2 schemes and tactile rates, Hz.
    ceilings : (S, R) array, optional
        The stability ceiling of each pair (the upper end of its bracket, N m/rad), the top
        of the ladder (default computed with
        :func:`~.stability.max_stable_stiffness`).
    seeds : int
        Noisy trials per gain.
    shares : tuple of float
        Error thresholds as shares of the chamfer's tilt allowance (:func:`tilt_allowance_deg`
        of the setup in force).
    model : SimulationModel, optional
        Default: the setup in force (:func:`tactstiff.setup.current`).

    Returns
    -------
    UsableStiffness
    """
    model = current().simulation if model is None else model
    if ceilings is None:
        from .stability import max_stable_stiffness

        ceilings = max_stable_stiffness(schemes, rates, model=model).k_unstable
    allowance = tilt_allowance_deg()
    shape = (len(shares), len(schemes), len(rates))
    low, high = np.full(shape, np.nan), np.full(shape, np.nan)
    e3, e3_high = np.full(shape, np.nan), np.full(shape, np.nan)
    failure = np.full(shape, "", dtype=object)
    for i, scheme in enumerate(schemes):
        for j, rate in enumerate(rates):
            top = float(ceilings[i, j]) if np.isfinite(ceilings[i, j]) else 10.0
            ladder = list(LOWEST_GAIN * LADDER ** np.arange(64))
            ladder = [g for g in ladder if g < top] + [top]
            evaluated = dict(
                zip(ladder, _evaluate(scheme, rate, ladder, seeds, model), strict=True)
            )
            for q, share in enumerate(shares):
                limit = share * allowance
                gains = sorted(evaluated)
                ok = [g for g in gains if _usable(evaluated[g], seeds, limit)]
                best = ok[-1] if ok else np.nan
                above = [g for g in gains if np.isfinite(best) and g > best]
                first_bad = above[0] if above else (np.inf if ok else np.nan)
                if np.isfinite(best) and np.isfinite(first_bad):
                    # refine between the largest usable gain and the next one tried
                    fine = [
                        g
                        for g in np.geomspace(best, first_bad, REFINE + 2)[1:-1]
                        if g not in evaluated
                    ]
                    if fine:
                        evaluated.update(
                            zip(fine, _evaluate(scheme, rate, fine, seeds, model), strict=True)
                        )
                    for g in sorted(g for g in evaluated if best < g < first_bad):
                        if _usable(evaluated[g], seeds, limit):
                            best = g
                        else:
                            first_bad = g
                            break
                low[q, i, j], high[q, i, j] = best, first_bad
                if np.isfinite(best):
                    e3[q, i, j] = 3 * evaluated[best].error_rms_deg
                    e3_high[q, i, j] = 3 * evaluated[best].error_rms_high_deg
                if np.isfinite(first_bad):
                    failure[q, i, j] = _why(evaluated[first_bad], seeds, limit)
                elif np.isfinite(best):
                    failure[q, i, j] = "usable up to the stability ceiling"
                else:
                    closest = min(
                        gains, key=lambda g: np.nan_to_num(evaluated[g].error_rms_deg, nan=np.inf)
                    )
                    failure[q, i, j] = f"no gain usable; closest {closest:.3g} N m/rad: " + _why(
                        evaluated[closest], seeds, limit
                    )
    return UsableStiffness(
        schemes=tuple(schemes),
        rates=np.asarray(rates, dtype=float),
        shares=tuple(shares),
        allowance_deg=allowance,
        low=low,
        high=high,
        error_3sigma_deg=e3,
        error_3sigma_high_deg=e3_high,
        failure=failure,
        seeds=int(seeds),
    )
