"""Sec. 5.2 plots: tip error vs tilt with the budgets, and the insertion failure rate."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .style import style

if TYPE_CHECKING:
    from ..studies.insertion import InsertionSuccess, TipError

MM = 1e3
"""Metres to millimetres."""

CASE_COLORS = ("C3", "C0", "C2")
"""Colour of each case of the success-rate figure (no tactile, 25 Hz, 200 Hz)."""

BUDGET_MARKERS = ("o", "s", "^", "v")
"""Marker of each budget case on the tip-error figure."""


def plot_tip_error(result: TipError, ax: Axes | None = None) -> Figure:
    """Sec. 5.2: ``L sin(theta)`` with the chamfer band, the entry and wedging limits, the
    paper's 6 deg / 4.7 mm point and the worst-case total of each budget case."""
    with style():
        if ax is None:
            _, ax = plt.subplots(figsize=(8.6, 4.8))
        allowance = result.allowance_m
        ax.axhspan(
            1e-3,
            allowance * MM,
            color="C2",
            alpha=0.15,
            label=f"crosses the chamfer: tip error < w + (D-d)/2 = {allowance * MM:.3f} mm",
        )
        tilt, tip = result.tilt_deg, result.tip_error_m
        lever = result.lever_arm_m * MM
        ax.loglog(tilt, tip * MM, "k", label=f"$L \\sin\\theta$, L = {lever:.1f} mm (inferred)")
        ax.loglog(
            tilt,
            (tip + result.positioning_error_m) * MM,
            "k:",
            lw=1.2,
            label=f"+ {result.positioning_error_m * MM:g} mm finger positioning error",
        )
        ax.axvline(
            result.theta_m_deg,
            color="C3",
            ls="--",
            lw=1.2,
            label=f"entry limit $\\theta_m$ = acos(d/D) = {result.theta_m_deg:.2f}°",
        )
        ax.axvline(
            result.wedging_tilt_deg,
            color="C1",
            ls="-.",
            lw=1.2,
            label=f"wedging possible above c/μ ≈ {result.wedging_tilt_deg:.2f}° "
            f"(μ = {result.slot_friction:g})",
        )
        ax.plot(
            result.paper_tilt_deg,
            result.paper_tip_error_m * MM,
            "*",
            ms=14,
            color="C3",
            mec="k",
            label="paper, Sec. 5.2: 6° → 4.7 mm",
        )
        for (case, row), marker in zip(result.totals.items(), BUDGET_MARKERS, strict=False):
            ax.plot(
                row["tilt_deg"],
                row["tip_error_mm"],
                marker,
                ms=8,
                mec="k",
                label=f"{case}: {row['tilt_deg']:.2f}°, {row['tip_error_mm']:.2f} mm "
                f"(chamfer {row['chamfer']})",
            )
        ax.set_xlim(tilt[0], tilt[-1])
        ax.set_ylim(0.01, 30)
        ax.set_xlabel(r"peg orientation error $\theta$ (deg)")
        ax.set_ylabel("lateral tip error (mm)")
        ax.set_title("Sec. 5.2: tip error vs orientation error, and the budgets (worst case)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    return ax.figure


def plot_insertion_success(result: InsertionSuccess, ax: Sequence[Axes] | None = None) -> Figure:
    """Sec. 5.2: Monte Carlo probability of a failed insertion, ``1 - P(success)``, 95 % bands.

    Failure rather than success is drawn, on a log axis, so that the tactile cases (success
    above 99 %) stay distinguishable. Left: against the finger friction; right: against
    ``d/r_f``.

    Parameters
    ----------
    result : tactstiff.studies.insertion.InsertionSuccess
    ax : pair of Axes, optional
        The two panels (sharing the y axis); default a new figure.
    """
    trials, floor = result.trials, result.floor
    with style():
        if ax is None:
            fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.4), sharey=True)
        else:
            axes = ax
            fig = axes[0].figure
        panels = (
            (axes[0], result.mu, result.by_mu, result.exact_by_mu),
            (axes[1], result.d_over_rf, result.by_d_over_rf, result.exact_by_d_over_rf),
        )
        for a, x, rates, exact in panels:
            for label, r, color in zip(result.cases, rates, CASE_COLORS, strict=True):
                a.fill_between(
                    x, np.maximum(1 - r.high, floor), 1 - r.low, color=color, alpha=0.25, lw=0
                )
                a.plot(
                    x,
                    np.maximum(1 - r.probability, floor),
                    color=color,
                    label=f"{label} (Monte Carlo, {trials:.0e} grasps)",
                )
            a.plot(
                x, 1 - exact, "k--", lw=1, label="no tactile, closed form (no positioning error)"
            )
            a.set_yscale("log")
        mu_paper, ratio = result.mu_paper, result.d_over_rf_paper
        axes[0].axvline(mu_paper, color="0.4", lw=1, ls=":")
        axes[0].annotate(
            f"μ = {mu_paper:.3f}\n(10° bound)",
            (mu_paper, 0.02),
            xytext=(5, 0),
            textcoords="offset points",
            fontsize=8.5,
        )
        axes[0].set_xlabel(rf"finger-handle friction $\mu$ ($d/r_f$ = {ratio:.2f})")
        axes[1].set_xscale("log")
        axes[1].axvline(ratio, color="0.4", lw=1, ls=":")
        axes[1].set_xlabel(rf"object width / tip radius $d/r_f$ ($\mu$ = {mu_paper:.3f})")
        axes[0].set_ylabel("probability of a failed insertion, 1 − P(success)")
        axes[0].set_ylim(0.3 / trials, 1.5)
        axes[1].legend(loc="center left", bbox_to_anchor=(1.02, 0.5), borderaxespad=0)
        fig.suptitle(
            "Sec. 5.2: insertion failure rate from 10^5 sampled grasps per point, 95 % Wilson bands"
        )
    return fig
