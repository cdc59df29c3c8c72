"""Failures of the tactile insertion split by cause (Sec. 5.2).

Holds :func:`failure_causes`: ``1 - P(crosses the chamfer)`` of a tactile case computed
exactly (positioning error in closed form, jitter by quadrature, touch error averaged over its
measured samples) and split into its causes, not sensed, touch tail, hold bias and hold jitter
(:data:`FAILURE_CAUSES`), each with a bootstrap interval over the touch-error samples, in a
:class:`FailureCauses`. The error terms come from :mod:`tactstiff.error_sources`, the
not-sensed fraction from :mod:`tactstiff.insertion_success`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from . import friction
from . import validation as v
from .error_sources import TouchError, hold_terms, hold_tilt_error, touch_samples
from .insertion import chamfer_allowance, max_entry_tilt
from .insertion_success import mu_and_ratio, not_sensed_exact
from .params import Insertion, Peg
from .setup import current

if TYPE_CHECKING:
    from .simulation import HoldError
    from .tactile import OrientationError

FAILURE_CAUSES = ("not sensed", "touch tail", "hold bias", "hold jitter")
"""The causes of :func:`failure_causes`, in the order they are added."""


@dataclass(frozen=True)
class FailureCauses:
    """``1 - P(success)`` of a tactile case split by cause (Sec. 5.2), see :func:`failure_causes`.

    Attributes
    ----------
    mu, d_over_rf, scan_rate_hz : float
        The grasp's friction and width ratio, and the tactile scan rate.
    causes : tuple of str
        :data:`FAILURE_CAUSES`.
    probability : numpy.ndarray
        ``(4,)``: each cause's share of ``1 - P(success)``; they add up to ``failure``. The
        bias and jitter shares are increments and can be negative (a shift towards the
        lighter tail of the touch error rescues grasps).
    ci : numpy.ndarray
        ``(4, 2)``: 95 % bootstrap interval of each share over the touch-error samples (the
        not-sensed share is exact).
    failure : float
        ``1 - P(success)``, not-sensed grasps included.
    failure_ci : (float, float)
        Its 95 % bootstrap interval.
    failure_boot : numpy.ndarray
        ``(n_boot,)``: the bootstrap replicates of ``failure``. Two calls with the same touch
        samples, ``n_boot`` and ``seed`` resample the same grasps, so the difference of their
        replicates is a paired bootstrap of the difference (e.g. 200 Hz minus 25 Hz).
    bias_deg, bias_ci_deg, jitter_deg : float, (float, float), float
        The hold bias (signed) with its interval over seeds, and the jitter RMS.
    failure_at_bias_ci : (float, float)
        ``failure`` with the bias at each end of its interval (the sensitivity).
    n_touch : int
        Number of touch-error samples.
    """

    mu: float
    d_over_rf: float
    scan_rate_hz: float
    causes: tuple[str, ...]
    probability: np.ndarray
    ci: np.ndarray
    failure: float
    failure_ci: tuple[float, float]
    failure_boot: np.ndarray
    bias_deg: float
    bias_ci_deg: tuple[float, float]
    jitter_deg: float
    failure_at_bias_ci: tuple[float, float]
    n_touch: int

    def table(self) -> dict[str, list]:
        """One row per cause: ``cause, probability, low, high`` (and a ``total`` row)."""
        return {
            "cause": [*self.causes, "total"],
            "probability": [*map(float, self.probability), self.failure],
            "low": [*map(float, self.ci[:, 0]), self.failure_ci[0]],
            "high": [*map(float, self.ci[:, 1]), self.failure_ci[1]],
        }


_JITTER_NODES = np.linspace(-6.0, 6.0, 241)
"""Standard-normal nodes of the jitter integral (trapezoid weights, 0.05 sigma apart)."""


def _success_given_tilt(tilt: np.ndarray, peg: Peg, setup: Insertion) -> np.ndarray:
    """Exact probability over the uniform positioning error that a tilt (rad) inserts."""
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = np.radians(max_entry_tilt(peg.diameter, peg.clearance))
    tip = setup.lever_arm * np.sin(tilt)
    p = setup.positioning_error
    if p > 0:
        inside = np.clip(np.minimum(allowance - tip, p) - np.maximum(-allowance - tip, -p), 0, None)
        ok = inside / (2 * p)
    else:
        ok = (np.abs(tip) <= allowance).astype(float)
    return np.where(np.abs(tilt) < theta_m, ok, 0.0)


def failure_causes(
    mu: float | None = None,
    *,
    d_over_rf: float | None = None,
    scan_rate: float | None = None,
    touch: TouchError | OrientationError | None = None,
    hold: HoldError | None = None,
    hold_bias_deg: float | None = None,
    hold_bias_ci_deg: tuple[float, float] | None = None,
    hold_jitter_deg: float | None = None,
    peg: Peg | None = None,
    setup: Insertion | None = None,
    n_boot: int = 1000,
    seed: int = 0,
) -> FailureCauses:
    """Why a tactile grasp misses the chamfer: ``1 - P(crosses)`` split into its causes (Sec. 5.2).

    The chamfer-crossing part of :func:`success_rate` (``require_no_wedging=False``: the
    jammed grasps, which crossed, are not decomposed here), computed exactly instead of
    sampled: the
    positioning error is integrated in closed form, the jitter by quadrature, the touch error
    averaged over its measured samples. The causes are added one at a time, each share the
    increase of ``1 - P(success)`` it brings:

    1. *not sensed*: ``1 - min(1, h / xi_max)``, the tilt beyond the array's edge
       (:func:`not_sensed_exact`);
    2. *touch tail*: the sensed grasps that fail with the touch error alone (``-e``, with the
       positioning error): its tail beyond the allowance;
    3. *hold bias*: the extra failures when the residual is shifted by the signed bias
       (``-e + b``): a shift moves the touch error's tail over the allowance on one side;
    4. *hold jitter*: the extra failures of the zero-mean normal jitter (``-e + b + s z``).

    The intervals are bootstrap intervals over the touch-error samples (the tail rests on a
    few of them); ``failure_at_bias_ci`` repeats the total at the ends of the bias's interval
    over the simulation's seeds.

    Parameters
    ----------
    mu : float, optional
        Finger-handle friction (default the setup's,
        :func:`tactstiff.friction.configured_friction`).
    d_over_rf : float, optional
        Handle width over tip radius (default the setup's, the paper's 20 / 15.7).
    scan_rate : float, optional
        Tactile update rate, Hz (default the setup's array's, the paper's 25 Hz).
    touch : TouchError or tactstiff.tactile.OrientationError, optional
        The measured touch error (default :func:`touch_tilt_error`); it must have samples.
    hold : tactstiff.simulation.HoldError, optional
        The hold error at ``scan_rate`` (default simulated by :func:`hold_tilt_error`).
    hold_bias_deg, hold_bias_ci_deg, hold_jitter_deg : optional
        Override the bias (signed), its interval, or the jitter RMS, degrees.
    peg, setup : Peg, Insertion, optional
        Default: the setup in force (:func:`tactstiff.setup.current`).
    n_boot : int
        Bootstrap resamples of the touch errors.
    seed : int
        Seed of the bootstrap.

    Returns
    -------
    FailureCauses
    """
    here = current()
    peg = here.peg if peg is None else peg
    setup = here.insertion if setup is None else setup
    scan_rate = here.tactile_array.scan_rate if scan_rate is None else scan_rate
    mu = (
        friction.configured_friction()
        if mu is None
        else float(v.nonnegative("mu", v.scalar("mu", mu)))
    )
    d_default = here.peg.handle_width / here.fingertip.contact_radius
    ratio = d_default if d_over_rf is None else d_over_rf
    mu, ratio = (float(x) for x in mu_and_ratio(mu, v.scalar("d_over_rf", ratio, allow_inf=True)))
    _, samples = touch_samples(touch, None, setup)
    if samples is None:
        raise ValueError("touch must carry measured samples (a TouchError from a measurement)")
    bias_deg, jitter_deg = hold_terms(scan_rate, hold, hold_bias_deg, hold_jitter_deg)
    if hold_bias_ci_deg is None:
        if hold is None and hold_bias_deg is not None:
            hold_bias_ci_deg = (bias_deg, bias_deg)
        else:
            hold_bias_ci_deg = tuple(hold_tilt_error(scan_rate, hold).bias_ci_deg)
    lo_b, hi_b = (float(x) for x in v.as_real("hold_bias_ci_deg", hold_bias_ci_deg))
    sensed = 1.0 - float(not_sensed_exact(mu, d_over_rf=ratio))
    nodes = _JITTER_NODES
    weights = np.exp(-0.5 * nodes**2)
    weights /= weights.sum()

    def stages(b_deg: float) -> np.ndarray:
        b, s = np.radians(b_deg), np.radians(jitter_deg)
        f0 = _success_given_tilt(-samples, peg, setup)
        f1 = _success_given_tilt(b - samples, peg, setup)
        f2 = _success_given_tilt(b - samples[:, None] + s * nodes, peg, setup) @ weights
        return np.stack([f0, f1, f2])

    f = stages(bias_deg)

    def shares(means: np.ndarray) -> np.ndarray:
        m0, m1, m2 = means
        return np.stack(
            [
                np.full_like(m0, 1.0 - sensed),
                sensed * (1.0 - m0),
                sensed * (m0 - m1),
                sensed * (m1 - m2),
            ]
        )

    probability = shares(f.mean(axis=1))
    gen = np.random.default_rng(v.integer("seed", seed, 0, 2**63 - 1, why="a numpy seed"))
    idx = gen.integers(0, samples.size, (v.integer("n_boot", n_boot, 1, 100_000), samples.size))
    boot = shares(np.stack([row[idx].mean(axis=1) for row in f]))
    ci = np.percentile(boot, [2.5, 97.5], axis=1).T
    total_boot = boot.sum(axis=0)
    failure = float(probability.sum())
    at_ci = tuple(float(1.0 - sensed * stages(b)[2].mean()) for b in (lo_b, hi_b))
    return FailureCauses(
        mu=mu,
        d_over_rf=ratio,
        scan_rate_hz=float(scan_rate),
        causes=FAILURE_CAUSES,
        probability=probability,
        ci=ci,
        failure=failure,
        failure_ci=tuple(float(x) for x in np.percentile(total_boot, [2.5, 97.5])),
        failure_boot=total_boot,
        bias_deg=bias_deg,
        bias_ci_deg=(lo_b, hi_b),
        jitter_deg=jitter_deg,
        failure_at_bias_ci=at_ci,
        n_touch=int(samples.size),
    )
