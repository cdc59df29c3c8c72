"""Sec. 5.2 study: how the tactile update rate limits the object stiffness, and the precision
the sensor noise leaves below the limit.

:func:`stiffness_vs_rate` takes the bracketed stability limits of the full simulated loop
(:func:`tactstiff.simulation.stability.paper_stiffness_limits`: the spectral radius of the
noise-free held grasp's monodromy matrix crosses 1), the one-axis sampled-data model as the
analytic comparison, and the noise-driven RMS jitter at the Figure 6 gain with its 95 %
interval over seeds (:func:`tactstiff.simulation.stability.paper_jitter`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

if TYPE_CHECKING:
    from ..plots.style import Figure

SCHEME_LABELS = {
    "tactile_filtered": "(a) filtered centroid",
    "tactile_interpolated": "(b) samples + small-displacement model",
    "model": "(c) rolling model only",
}
"""Legend label of each sensing scheme of :data:`tactstiff.simulation.SCHEMES`."""

CURVE_RATES_HZ = (10.0, 12.5, 20.0, 25.0, 50.0, 62.5, 100.0, 125.0, 200.0, 250.0)
"""Tactile rates (Hz) of the one-axis model's curves: divisors of the 500 Hz servo rate."""

CONFIDENCE = 0.95
"""Level of the jitter's interval over seeds (Student t)."""


@dataclass(frozen=True)
class StiffnessVsRate:
    """Sec. 5.2: largest stable rotational stiffness and noise-driven jitter vs tactile rate.

    Stable means the noise-free held grasp does not grow: the spectral radius of its
    sampled-data loop over one frame, linearised from the full simulated model, is below 1.
    Arrays are ``(S, R)`` over schemes and simulated rates unless stated.

    Attributes
    ----------
    schemes : tuple of str
        Sensing schemes (:data:`tactstiff.simulation.SCHEMES`).
    labels : tuple of str
        Legend label of each scheme (:data:`SCHEME_LABELS`).
    rates_hz : numpy.ndarray
        ``(R,)``: simulated tactile rates, Hz.
    k_max_low, k_max_high : numpy.ndarray
        The bracket of each limit, N m/rad: the largest gain found stable and the smallest
        found unstable (``k_max_high / k_max_low <= 1.05``).
    radius_low, radius_high : numpy.ndarray
        Spectral radius per frame at the two ends of the bracket.
    unstable_mode_hz : numpy.ndarray
        Frequency of the mode that goes unstable, Hz (aliased above half the period's rate).
    k_max_sampled_data : numpy.ndarray
        The one-axis sampled-data model's limit at the same points with the sensor's row scan,
        N m/rad (:func:`tactstiff.simulation.sampled_data_limit`).
    curve_rates_hz : numpy.ndarray
        ``(C,)``: rates of the model curves, Hz (:data:`CURVE_RATES_HZ`).
    curve_sampled_data : numpy.ndarray
        ``(C,)``: the one-axis limit of scheme (a) with the sensor's row scan, N m/rad.
    curve_snapshot : numpy.ndarray
        ``(C,)``: the same with every row read at the frame's start (the snapshot), N m/rad.
    damper_bound : numpy.ndarray
        ``(C,)``: the closed-form bound ``(2 b / T) sin(pi / 6)`` of a damper-dominated axis
        with a snapshot and one frame of delay, N m/rad.
    servo_limit : float
        The one-axis limit of schemes (b) and (c) (the 500 Hz servo loop), N m/rad.
    jitter_gain : float
        Rotational stiffness of the jitter runs, N m/rad (the Figure 6 gain).
    jitter_rms_deg, jitter_low_deg, jitter_high_deg : numpy.ndarray
        RMS orientation jitter, mean over seeds and its 95 % interval, degrees.
    offset_mean_deg, offset_sd_deg : numpy.ndarray
        The static orientation error of the same runs: mean and spread over seeds, degrees.
    seeds : int
        Seeds per scheme and rate.
    usable_low, usable_high : numpy.ndarray
        The usable stiffness (:mod:`tactstiff.simulation.usable`): the largest gain at which
        32 noisy trials of the whole lift-rotate-hold all held the peg and 3 sigma of the
        orientation error stayed within half the chamfer's tilt allowance, and the next gain
        tried above it (NaN where no gain was usable), N m/rad.
    usable_error_3sigma_deg, usable_error_3sigma_high_deg : numpy.ndarray
        The 3-sigma error at ``usable_low`` and the upper end of its 95 % interval.
    usable_failure : numpy.ndarray of str
        What went wrong at ``usable_high``.
    usable_whole_low, usable_whole_high : numpy.ndarray
        The same bracket with the whole allowance as the threshold.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec52_stiffness_vs_rate"

    schemes: tuple[str, ...]
    labels: tuple[str, ...]
    rates_hz: np.ndarray
    k_max_low: np.ndarray
    k_max_high: np.ndarray
    radius_low: np.ndarray
    radius_high: np.ndarray
    unstable_mode_hz: np.ndarray
    k_max_sampled_data: np.ndarray
    curve_rates_hz: np.ndarray
    curve_sampled_data: np.ndarray
    curve_snapshot: np.ndarray
    damper_bound: np.ndarray
    servo_limit: float
    jitter_gain: float
    jitter_rms_deg: np.ndarray
    jitter_low_deg: np.ndarray
    jitter_high_deg: np.ndarray
    offset_mean_deg: np.ndarray
    offset_sd_deg: np.ndarray
    seeds: int
    usable_low: np.ndarray
    usable_high: np.ndarray
    usable_error_3sigma_deg: np.ndarray
    usable_error_3sigma_high_deg: np.ndarray
    usable_failure: np.ndarray
    usable_whole_low: np.ndarray
    usable_whole_high: np.ndarray
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """One row per (scheme, simulated rate): the bracketed limit, the one-axis model's
        limit, the jitter with its interval and the static offset."""
        fields = {
            "k_max_low": self.k_max_low,
            "k_max_high": self.k_max_high,
            "k_max_sampled_data": self.k_max_sampled_data,
            "jitter_rms_deg": self.jitter_rms_deg,
            "jitter_low_deg": self.jitter_low_deg,
            "jitter_high_deg": self.jitter_high_deg,
            "offset_mean_deg": self.offset_mean_deg,
            "offset_sd_deg": self.offset_sd_deg,
            "radius_low": self.radius_low,
            "radius_high": self.radius_high,
            "unstable_mode_hz": self.unstable_mode_hz,
            "usable_low": self.usable_low,
            "usable_high": self.usable_high,
            "usable_error_3sigma_deg": self.usable_error_3sigma_deg,
            "usable_error_3sigma_high_deg": self.usable_error_3sigma_high_deg,
            "usable_whole_allowance_low": self.usable_whole_low,
            "usable_whole_allowance_high": self.usable_whole_high,
        }
        columns: dict[str, list] = {"scheme": [], "rate_hz": [], **{k: [] for k in fields}}
        columns["usable_failure"] = []
        for i, scheme in enumerate(self.schemes):
            for j, rate in enumerate(self.rates_hz):
                columns["scheme"].append(scheme)
                columns["rate_hz"].append(float(rate))
                for k, v in fields.items():
                    columns[k].append(float(v[i, j]))
                columns["usable_failure"].append(str(self.usable_failure[i, j]))
        return columns

    def plot(self, ax=None) -> Figure:
        """Draw the figure (:func:`tactstiff.plots.stability.plot_stiffness_vs_rate`)."""
        from ..plots.stability import plot_stiffness_vs_rate

        return plot_stiffness_vs_rate(self, ax)


def stiffness_vs_rate() -> StiffnessVsRate:
    """Sec. 5.2: slow tactile updates limit the object stiffness; noise limits the precision.

    The bracketed limits of the linearised full model
    (:func:`tactstiff.simulation.stability.paper_stiffness_limits`, cached), the one-axis
    sampled-data model at the same points and along :data:`CURVE_RATES_HZ`
    (:func:`tactstiff.simulation.sampled_data_limit`), the damper-dominated bound, the
    servo-rate limit of schemes (b) and (c), and the jitter at the Figure 6 gain
    (:func:`tactstiff.simulation.stability.paper_jitter`, cached), and the usable stiffness
    of the task (:func:`tactstiff.simulation.usable.paper_usable_stiffness`, cached).
    About 3 s plus 25 s for the usable stiffness.

    Returns
    -------
    StiffnessVsRate
    """
    from ..simulation import sensing, stability, usable

    limits = stability.paper_stiffness_limits()
    jit = stability.paper_jitter()
    use = usable.paper_usable_stiffness()
    scan = sensing.SCAN
    curve_rates = np.array(CURVE_RATES_HZ)
    inertia, damping = stability.axis_parameters()
    analytic = np.array(
        [
            [stability.sampled_data_limit(s, r, scan=scan) for r in limits.rates]
            for s in limits.schemes
        ]
    )
    curve = [stability.sampled_data_limit("tactile_filtered", r, scan=scan) for r in curve_rates]
    snapshot = [stability.sampled_data_limit("tactile_filtered", r) for r in curve_rates]
    if not np.array_equal(jit.rates, limits.rates) or jit.schemes != limits.schemes:
        raise ValueError("the jitter and the limits must cover the same schemes and rates")
    mean, low, high = (a[..., 0] for a in jit.mean_interval(CONFIDENCE))
    return StiffnessVsRate(
        schemes=tuple(limits.schemes),
        labels=tuple(SCHEME_LABELS[s] for s in limits.schemes),
        rates_hz=limits.rates,
        k_max_low=limits.k_max,
        k_max_high=limits.k_unstable,
        radius_low=limits.radius_low,
        radius_high=limits.radius_high,
        unstable_mode_hz=limits.frequency_hz,
        k_max_sampled_data=analytic,
        curve_rates_hz=curve_rates,
        curve_sampled_data=np.array(curve),
        curve_snapshot=np.array(snapshot),
        damper_bound=stability.damper_dominated_bound(damping, 1 / curve_rates),
        servo_limit=stability.sampled_data_limit("model", 25.0),
        jitter_gain=float(jit.gains[0]),
        jitter_rms_deg=mean,
        jitter_low_deg=low,
        jitter_high_deg=high,
        offset_mean_deg=jit.offset_deg[..., 0, :].mean(axis=-1),
        offset_sd_deg=jit.offset_deg[..., 0, :].std(axis=-1, ddof=1),
        seeds=int(jit.rms_deg.shape[-1]),
        usable_low=use.low[0],
        usable_high=use.high[0],
        usable_error_3sigma_deg=use.error_3sigma_deg[0],
        usable_error_3sigma_high_deg=use.error_3sigma_high_deg[0],
        usable_failure=use.failure[0],
        usable_whole_low=use.low[1],
        usable_whole_high=use.high[1],
        parameters={
            "usable": {
                "seeds": use.seeds,
                "error_shares_of_allowance": list(use.shares),
                "tilt_allowance_deg": use.allowance_deg,
                "criterion": "every trial held (no drop, slide, limit cycle or divergence) "
                "and 3 x RMS(actual - desired) over the final holds <= share x allowance",
                "failure_whole_allowance": [[str(x) for x in row] for row in use.failure[1]],
            },
            "inertia_kg_m2": inertia,
            "damping_n_m_s": damping,
            "criterion": stability.STABILITY_CRITERION,
            "bracket_ratio": stability.BRACKET_RATIO,
            "gain_grid_n_m_rad": limits.grid.tolist(),
            "scan_fraction": scan.scan_fraction,
            "jitter_gain_n_m_rad": float(jit.gains[0]),
            "jitter_seeds": int(jit.rms_deg.shape[-1]),
            "jitter_settle_s": stability.JITTER_SETTLE_S,
            "jitter_window_s": stability.JITTER_WINDOW_S,
            "confidence": CONFIDENCE,
            "restabilises": limits.restabilises.tolist(),
        },
    )
