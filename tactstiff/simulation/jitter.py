"""The noise-driven precision that remains below the stiffness limit (Sec. 5.2).

:func:`jitter` measures the RMS orientation jitter the tactile read-out noise drives at fixed
stable gains (:func:`jitter_gains`), each trial starting at the noise-free held equilibrium
(:func:`.floquet.growth`) and seeded from its identity (:func:`~.hold.noise_seed`), with the
Student-t intervals over the seeds (:class:`Jitter`); :func:`paper_jitter` is that for the
paper's three schemes and rates.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..params import SIMULATION, SimulationModel  # the paper's: its constants only
from ..setup import current, per_setup
from ..stats import t_interval
from ..validation import one_of
from .floquet import check_rate, growth
from .hold import (
    RATES_HZ,
    SCHEMES,
    concat_controllers,
    concat_states,
    hold_model,
    layout,
    noise_seed,
    run_ticks,
    servo_rate,
    session,
    warm,
    warm_up,
    warm_vector,
    warmup_ticks,
    write_state,
)
from .physics import clockwise_deg
from .sensing import SCAN, SENSING, ScanTiming, Sensing
from .trials import make_trials

JITTER_GAINS = (SIMULATION.k_theta_tactile,)
"""The paper's gains of the jitter study, N m/rad: the Figure 6 gain, stable for every scheme
and rate; the study reads :func:`jitter_gains`, those of the setup in force."""


def jitter_gains() -> tuple[float, ...]:
    """Gains of the jitter study for the setup in force, N m/rad: its simulation's
    ``k_theta_tactile`` (:data:`JITTER_GAINS` for the paper's)."""
    return (current().simulation.k_theta_tactile,)


JITTER_SEEDS = 32
"""Replicates (noise seeds) per scheme, rate and gain of :func:`jitter`."""

JITTER_SETTLE_S, JITTER_WINDOW_S = 0.2, 1.0
"""The jitter run starts at the noise-free equilibrium, lets the noise act for
``JITTER_SETTLE_S`` and measures over the next ``JITTER_WINDOW_S`` (about 12 closed-loop
time constants ``b / k`` at the Figure 6 gain)."""


@dataclass(frozen=True)
class Jitter:
    """Orientation jitter driven by the tactile read-out noise at fixed stable gains (Sec. 5.2).

    Each trial starts at the noise-free held equilibrium of its scheme, rate and gain, runs
    :data:`JITTER_SETTLE_S` with the noise on, then records the peg's true orientation over
    :data:`JITTER_WINDOW_S`. Scheme (c) draws its rolling model's offset from the first noisy
    frame (then reads no more), so its noise is a static offset, not jitter.

    Attributes
    ----------
    schemes : tuple of str
        ``S`` schemes.
    rates : (R,) array
        Tactile rates, Hz.
    gains : (G,) array
        Rotational stiffness, N m/rad.
    seeds : (S, R, G, n) int array
        Each trial's seed (:func:`noise_seed`: scheme, rate and replicate, the same at every
        gain).
    rms_deg : (S, R, G, n) array
        Per trial: RMS of the orientation about its own mean over the window, degrees.
    offset_deg : (S, R, G, n) array
        Per trial: mean orientation error (actual minus desired) over the window, degrees.
    """

    schemes: tuple
    rates: np.ndarray
    gains: np.ndarray
    seeds: np.ndarray
    rms_deg: np.ndarray
    offset_deg: np.ndarray

    def mean_interval(self, level: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean RMS jitter over the replicates and its ``level`` Student-t interval, degrees.

        Parameters
        ----------
        level : float
            Confidence level of the two-sided interval.

        Returns
        -------
        mean, low, high : (S, R, G) arrays
        """
        return t_interval(self.rms_deg, level)

    def offset_interval(self, level: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean static offset over the replicates and its ``level`` Student-t interval, deg.

        Parameters
        ----------
        level : float
            Confidence level.

        Returns
        -------
        mean, low, high : (S, R, G) arrays
        """
        return t_interval(self.offset_deg, level)


def jitter(
    schemes: tuple[str, ...] = SCHEMES,
    rates: ArrayLike = RATES_HZ,
    k_theta: ArrayLike | None = None,
    replicates: int = JITTER_SEEDS,
    *,
    first_replicate: int = 0,
    model: SimulationModel | None = None,
    scan: ScanTiming = SCAN,
) -> Jitter:
    """RMS orientation jitter from the tactile read-out noise, per scheme, rate and gain.

    Every (scheme, rate, gain, replicate) is one trial of one batch, seeded from its
    identity (:func:`noise_seed`); the same replicate has the same noise at every gain
    (common random numbers), so a change with the gain is not a re-draw.

    Parameters
    ----------
    schemes : tuple of str
        Scheme names.
    rates : array_like
        Tactile rates, Hz.
    k_theta : array_like, optional
        Rotational stiffness, N m/rad; each must be stable for every scheme and rate
        (default: :func:`jitter_gains`, those of the setup in force
        (:func:`tactstiff.setup.current`)).
    replicates : int
        Noise seeds per (scheme, rate, gain).
    first_replicate : int
        Index of the first replicate (the replicates are ``first_replicate`` onwards).
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    scan : ScanTiming
        When the tactile rows are read.

    Returns
    -------
    Jitter
    """
    gains = jitter_gains() if k_theta is None else k_theta
    model = current().simulation if model is None else model
    schemes = tuple(one_of("scheme", s, SCHEMES) for s in schemes)
    rates = np.atleast_1d(np.asarray(rates, dtype=float))
    gains = np.atleast_1d(np.asarray(gains, dtype=float))
    for r in rates:
        check_rate(r)
    combos = [(s, float(r), float(g)) for s in schemes for r in rates for g in gains]
    with session():
        warm_up([c[:2] for c in combos], model, scan)
        guesses = [warm_vector(s, r, model, scan) for s, r, _ in combos]
        eq = growth(combos, guesses, model, scan)
        if not all(o[0] < 1.0 for o in eq):
            bad = [c for c, o in zip(combos, eq, strict=True) if not o[0] < 1.0]
            raise ValueError(f"k_theta must be stable at every scheme and rate; unstable: {bad}")
        return _noisy_hold(
            schemes, rates, gains, replicates, first_replicate, combos, eq, model, scan
        )


def _noisy_hold(schemes, rates, gains, n, first, combos, eq, model, scan) -> Jitter:
    """The noisy runs of :func:`jitter` from the noise-free equilibria ``eq``."""
    m = hold_model(model)
    servo, warm_ticks = servo_rate(), warmup_ticks()
    states, ctrls, names, k, r, seeds = [], [], [], [], [], []
    for (scheme, rate, gain), o in zip(combos, eq, strict=True):
        s0, c0 = warm(scheme, rate, model, scan)
        s, c = s0.take(np.zeros(n, int)), c0.take(np.zeros(n, int))
        write_state(s, c, layout(scheme, c0, 0, warm_ticks, rate), np.arange(n), o[5][:, None])
        if SENSING[scheme] is Sensing.MODEL:  # its offset comes from the next, noisy frame
            c.model_ready[:] = False
            c.have_frame[:] = False
            c.pipeline_frame[:] = -1
        states.append(s)
        ctrls.append(c)
        names += [scheme] * n
        k += [gain] * n
        r += [rate] * n
        seeds += [noise_seed(scheme, rate, first + q) for q in range(n)]
    s, c = concat_states(states), concat_controllers(ctrls)
    trials = make_trials(names, k_theta=k, tactile_rate=r, noise=True, seed=seeds, model=m)
    gens = [np.random.default_rng(int(q)) for q in seeds]
    settle = round(JITTER_SETTLE_S * servo)
    window = round(JITTER_WINDOW_S * servo)
    trace = np.empty((settle + window, trials.n))
    failed = run_ticks(s, c, trials, m, warm_ticks, settle + window, gens=gens, trace=trace)
    record = trace[settle:]
    if (failed <= settle + window).any():
        raise ValueError("a noisy hold left the valid range: lower the jitter gains")
    deg = clockwise_deg(record)  # desired orientation: vertical (hold_model)
    shape = (len(schemes), rates.size, gains.size, n)
    return Jitter(
        schemes,
        rates,
        gains,
        np.array(seeds, dtype=np.int64).reshape(shape),
        deg.std(axis=0).reshape(shape),
        deg.mean(axis=0).reshape(shape),
    )


@per_setup
def paper_jitter(model: SimulationModel | None = None) -> Jitter:
    """:func:`jitter` for the paper's three schemes at :data:`RATES_HZ` and
    :func:`jitter_gains`, :data:`JITTER_SEEDS` seeds each (Sec. 5.2; cached per setup;
    about 1 s).

    Parameters
    ----------
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).

    Returns
    -------
    Jitter
    """
    model = current().simulation if model is None else model
    return jitter(model=model)
