"""Sec. 5.2 plot: the stiffness limit and the noise-driven jitter against the tactile rate."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from ..setup import current
from .style import StudyResult, style

_MARKERS = ("o", "s", "^")


def _axes(ax: Sequence[Axes] | None) -> tuple[Axes, Axes]:
    """The limit (left) and jitter (right) axes: given, or a new figure."""
    if ax is None:
        _, (left, right) = plt.subplots(1, 2, figsize=(12.4, 4.9))
        return left, right
    if len(ax) != 2:
        raise ValueError(f"plot_stiffness_vs_rate draws into 2 axes (got {len(ax)})")
    return ax[0], ax[1]


def _rate_axis(ax: Axes, rates: np.ndarray) -> None:
    ax.set_xscale("log")
    ax.set_xticks(rates, [f"{r:g}" for r in rates])
    ax.minorticks_off()
    ax.set_xlabel("tactile update rate (Hz)")


def plot_stiffness_vs_rate(result: StudyResult, ax: Sequence[Axes] | None = None) -> Figure:
    """Sec. 5.2: the largest stable rotational stiffness and the jitter vs the tactile rate.

    Left: each scheme's bracketed limit (bars from the largest stable to the smallest unstable
    gain), with the one-axis sampled-data model of scheme (a), its closed-form bound and the
    one-axis servo limit of (b) and (c). Right: the RMS orientation jitter the sensor noise
    drives at the Figure 6 gain, mean over seeds with its 95 % interval.

    Parameters
    ----------
    result : tactstiff.studies.stability.StiffnessVsRate
    ax : pair of Axes, optional
        The limit and jitter axes; default a new figure.

    Returns
    -------
    Figure
    """
    with style():
        left, right = _axes(ax)
        rates = result.rates_hz
        for i, label in enumerate(result.labels):
            lo, hi = result.k_max_low[i], result.k_max_high[i]
            centre = np.sqrt(lo * hi)
            left.plot(rates, centre, "-", color=f"C{i}", lw=1.2, zorder=2)
            left.errorbar(
                rates,
                centre,
                yerr=[centre - lo, hi - centre],
                fmt=_MARKERS[i],
                color=f"C{i}",
                ms=5,
                mfc="white",
                elinewidth=2.2,
                capsize=5,
                zorder=3,
                label=f"{label}: full model, bracket",
            )
        for i, label in enumerate(result.labels):
            u = result.usable_low[i]
            if np.isfinite(u).any():
                left.plot(
                    rates,
                    u,
                    _MARKERS[i],
                    color=f"C{i}",
                    ms=7,
                    mec="black",
                    mew=0.6,
                    ls=":",
                    lw=1.0,
                    zorder=4,
                    label=f"{label.split()[0]} usable for the task (32 noisy trials)",
                )
        left.plot(
            result.curve_rates_hz,
            result.curve_sampled_data,
            "--",
            color="C0",
            lw=1.1,
            label="(a) one-axis model, rows read over the frame",
        )
        left.plot(
            result.curve_rates_hz,
            result.damper_bound,
            ":",
            color="C0",
            lw=1.3,
            label=r"(a) damper bound $(2b/T)\sin(\pi/6)$, snapshot",
        )
        left.axhline(
            result.servo_limit,
            color="0.45",
            ls="-.",
            lw=1.1,
            label=f"(b), (c) one-axis model: {current().hand.servo_rate:g} Hz servo limit",
        )
        j = int(np.argmin(rates))
        brackets = ""
        for i, lab in enumerate(result.labels):
            if i:  # "<" when the brackets are apart, "~" when they share a 5 % step
                apart = result.k_max_high[i - 1, j] <= result.k_max_low[i, j] * (1 - 1e-9)
                brackets += " < " if apart else " ~ "
            brackets += (
                f"{lab.split()[0]} {result.k_max_low[i, j]:.2f}-{result.k_max_high[i, j]:.2f}"
            )
        left.text(
            0.02,
            0.97,
            f"brackets at {rates[j]:g} Hz (N m/rad):\n{brackets}",
            transform=left.transAxes,
            va="top",
            fontsize=8,
        )
        if "tactile_interpolated" in result.schemes:
            left.text(
                0.98,
                0.25,
                "(b)'s ceiling falls with the rate: set by the\n"
                "tip-handle stick spring, not the frame latency\n"
                "(c) usable at no gain: its one frame\nprecedes the squeeze slide",
                transform=left.transAxes,
                va="top",
                ha="right",
                fontsize=7.5,
                color="C1",
            )
        _rate_axis(left, np.union1d(rates, result.curve_rates_hz[[0, -1]]))
        left.set_yscale("log")
        left.set_ylim(top=10 * float(np.nanmax(result.k_max_high)))
        left.set_ylabel("rotational stiffness (N m/rad)")
        left.set_title(
            "Sec. 5.2: stability ceiling (open: no growth, noise-free)\n"
            "and usable stiffness (filled: the task still succeeds)",
            fontsize=10,
        )
        handles, labels = left.get_legend_handles_labels()
        n = len(result.labels)
        order = [*range(len(handles) - n, len(handles)), *range(len(handles) - n)]
        left.legend(
            [handles[k] for k in order],
            [labels[k] for k in order],
            loc="upper center",
            bbox_to_anchor=(0.5, -0.13),
            ncol=2,
            fontsize=7.5,
        )

        for i, label in enumerate(result.labels):
            mean = result.jitter_rms_deg[i] * 1e3
            low, high = result.jitter_low_deg[i] * 1e3, result.jitter_high_deg[i] * 1e3
            right.fill_between(rates, low, high, color=f"C{i}", alpha=0.2, lw=0)
            right.plot(rates, mean, _MARKERS[i] + "-", color=f"C{i}", ms=6, label=label)
        c = result.schemes.index("model") if "model" in result.schemes else None
        if c is not None:
            sd = float(np.mean(result.offset_sd_deg[c])) * 1e3
            right.text(
                0.97,
                0.09,
                "(c) reads only its first frame:\nits noise is a static offset\n"
                f"(SD over seeds {sd:.1f} mdeg), not jitter",
                transform=right.transAxes,
                ha="right",
                va="bottom",
                fontsize=8,
                color="C2",
            )
        _rate_axis(right, rates)
        right.set_ylim(bottom=0)
        right.set_ylabel("RMS orientation jitter (mdeg)")
        right.set_title(
            f"Sec. 5.2: noise-driven jitter at {result.jitter_gain:g} N m/rad "
            f"({result.seeds} seeds, 95 % interval)"
        )
        right.legend(loc="upper right", fontsize=7.5)
        left.figure.tight_layout()
    return left.figure
