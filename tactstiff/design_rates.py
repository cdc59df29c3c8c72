"""What a tactile-array design's update rate gives the controller (Sec. 5.1-5.2).

The rates the stability analysis takes (:func:`analysable_rates`, the cheaper
:func:`study_rates`) and the rounding of a design's rate down to one of them
(:func:`analysis_rate`); the largest stable rotational stiffness of a scheme at that rate
(:func:`stiffness_limit`, :func:`known_limits`, :func:`limit_at`); and the controller's hold
deflection and jitter with the design's own array at its own rate (:func:`hold_terms`). Every
parameter is read from the setup in force at call time (:func:`tactstiff.setup.current`); the
study that uses these is :mod:`tactstiff.design`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from . import validation as v
from .design_localisation import design_array, sensor_model
from .setup import current, per_setup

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
    sensor = ArraySensor(design_array(n_rows, n_cols), sensor_model(n_rows, n_cols))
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
