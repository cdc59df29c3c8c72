"""Sec. 5.2 plots: tip error vs tilt with each case's verdicts, and the insertion outcomes.

Numbers in titles and legends: lengths and angles to three significant figures, probabilities
to five decimals (:func:`_num`, :func:`_prob`).
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from .style import StudyResult, style

MM = 1e3
"""Metres to millimetres."""

CASE_COLORS = ("C3", "C0", "C2")
"""Colour of each case of the success-rate figure (no tactile, 25 Hz, 200 Hz)."""

BUDGET_COLORS = ("C0", "C1", "C2", "C4")
"""Colour of each budget case on the tip-error figure."""

BUDGET_MARKERS = ("o", "s", "^", "v")
"""Marker of each budget case on the tip-error figure (filled: worst case, open: RSS)."""

CAUSE_COLORS = ("0.6", "C0", "C3", "C1")
"""Colour of each failure cause (not sensed, touch tail, hold bias, hold jitter)."""


def _num(x: float) -> str:
    """A length or angle to three significant figures (trailing zeros kept)."""
    return f"{x:#.3g}".rstrip(".")


def _prob(p: float) -> str:
    """A probability to five decimals."""
    return f"{p:.5f}"


def _power_of_ten(n: int) -> str:
    """``n`` as mathtext ``10^k`` when it is a power of ten, else the integer."""
    k = round(float(np.log10(n))) if n > 0 else 0
    return f"$10^{{{k}}}$" if 10**k == n else f"{n:d}"


def plot_tip_error(result: StudyResult, ax: Axes | None = None) -> Figure:
    """Sec. 5.2: ``L sin(theta)`` with the chamfer band, the entry and wedging limits, the
    paper's 6 deg / 4.7 mm point, and per budget case its three verdicts: the worst-case
    total (filled marker), the root-sum-square total (open marker) and the Monte Carlo
    P(success) at the paper's friction with its Wilson band (legend)."""
    with style():
        if ax is None:
            fig, ax = plt.subplots(figsize=(14.5, 6.0))
            fig.subplots_adjust(left=0.06, right=0.56, top=0.93, bottom=0.1)  # legends right
        allowance = result.allowance_m
        ax.axhspan(
            1e-3,
            allowance * MM,
            color="C2",
            alpha=0.15,
            label=f"crosses the chamfer: tip error < w + (D−d)/2 = {_num(allowance * MM)} mm",
        )
        tilt, tip = result.tilt_deg, result.tip_error_m
        lever = result.lever_arm_m * MM
        ax.loglog(tilt, tip * MM, "k", label=f"$L \\sin\\theta$, L = {_num(lever)} mm (inferred)")
        ax.loglog(
            tilt,
            (tip + result.positioning_error_m) * MM,
            "k:",
            lw=1.2,
            label=f"+ {_num(result.positioning_error_m * MM)} mm finger positioning error",
        )
        ax.axvline(
            result.theta_m_deg,
            color="C3",
            ls="--",
            lw=1.2,
            label=f"entry limit $\\theta_m$ = acos(d/D) = {_num(result.theta_m_deg)}°",
        )
        ax.axvline(
            result.wedging_tilt_deg,
            color="C1",
            ls="-.",
            lw=1.2,
            label=f"wedging possible above c/μ = {_num(result.wedging_tilt_deg)}° "
            f"(μ = {_num(result.slot_friction)})",
        )
        ax.plot(
            result.paper_tilt_deg,
            result.paper_tip_error_m * MM,
            "*",
            ms=14,
            color="C3",
            mec="k",
            label=f"paper, Sec. 5.2: {_num(result.paper_tilt_deg)}° → "
            f"{_num(result.paper_tip_error_m * MM)} mm",
        )
        case_handles, zoomed = [], []
        for k, (case, worst) in enumerate(result.totals.items()):
            color = BUDGET_COLORS[k % len(BUDGET_COLORS)]
            marker = BUDGET_MARKERS[k % len(BUDGET_MARKERS)]
            rss = result.totals_rss.get(case)
            xs, ys = [worst["tilt_deg"]], [worst["tip_error_mm"]]
            if rss is not None:
                xs.append(rss["tilt_deg"])
                ys.append(rss["tip_error_mm"])
                ax.plot(xs, ys, "-", color=color, lw=0.8, zorder=3)
                ax.plot(*xs[1:], *ys[1:], marker, ms=8, mfc="w", mec=color, mew=1.6, zorder=4)
            ax.plot(xs[0], ys[0], marker, ms=8, color=color, mec="k", zorder=5)
            if max(xs) < 2 * result.theta_m_deg / 3:
                zoomed.append((xs, ys, color, marker))
            lines = [
                f"worst {_num(worst['tilt_deg'])}°, {_num(worst['tip_error_mm'])} mm: "
                f"chamfer {worst['chamfer']}"
            ]
            if rss is not None:
                lines[0] += (
                    f"; RSS {_num(rss['tilt_deg'])}°, {_num(rss['tip_error_mm'])} mm: "
                    f"{rss['chamfer']}"
                )
            verdict = result.verdicts.get(case)
            if case in result.monte_carlo:
                p, low, high = result.monte_carlo[case]
                lines.append(f"Monte Carlo P(inserted) = {_prob(p)} [{_prob(low)}, {_prob(high)}]")
            head = f"{case}: {verdict.upper()}" if verdict else case
            case_handles.append(
                Line2D(
                    [],
                    [],
                    ls="none",
                    marker=marker,
                    ms=8,
                    color=color,
                    mec="k",
                    label="\n".join([head, *lines]),
                )
            )
        ax.set_xlim(tilt[0], tilt[-1])
        ax.set_ylim(0.01, 30)
        if zoomed:
            _zoom(ax, result, zoomed)
        ax.set_xlabel(r"peg orientation error $\theta$ (deg)")
        ax.set_ylabel("lateral tip error (mm)")
        ax.set_title(
            "Sec. 5.2: tip error vs orientation error; each case's worst-case and RSS totals "
            "and Monte Carlo verdict"
        )
        geometry = ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
        ax.add_artist(geometry)
        style_handles = [
            Line2D([], [], ls="none", marker="o", ms=7, color="0.5", mec="k", label="worst case"),
            Line2D([], [], ls="none", marker="o", ms=7, mfc="w", mec="0.5", mew=1.6, label="RSS"),
        ]
        level = result.parameters.get("success_level")
        rule = (
            f"INSERTS when the 95 % band's low end ≥ {level:g} "
            f"(Monte Carlo at μ = {_num(result.mu_paper)}, {_power_of_ten(result.trials)} grasps)"
            if level is not None
            else ""
        )
        ax.legend(
            handles=case_handles + style_handles,
            loc="upper left",
            bbox_to_anchor=(1.02, 0.6),
            borderaxespad=0,
            labelspacing=0.9,
            title=rule,
            title_fontsize=8,
            alignment="left",
        )
    return ax.figure


def _zoom(ax: Axes, result: StudyResult, points: list) -> None:
    """Linear inset around the chamfer allowance with the cases whose totals lie near it."""
    xs = np.concatenate([p[0] for p in points])
    ys = np.concatenate([p[1] for p in points])
    allowance = result.allowance_m * MM
    x0, x1 = 0.85 * xs.min(), 1.1 * xs.max()
    y0, y1 = 0.85 * min(ys.min(), allowance), 1.1 * max(ys.max(), allowance)
    inset = ax.inset_axes([0.075, 0.56, 0.24, 0.38])
    theta = np.linspace(x0, x1, 50)
    tip = result.lever_arm_m * MM * np.sin(np.radians(theta))
    inset.axhspan(y0, allowance, color="C2", alpha=0.15)
    inset.plot(theta, tip, "k", lw=1.2)
    inset.plot(theta, tip + result.positioning_error_m * MM, "k:", lw=1.0)
    for px, py, color, marker in points:
        inset.plot(px, py, "-", color=color, lw=0.8)
        inset.plot(px[1:], py[1:], marker, ms=7, mfc="w", mec=color, mew=1.5)
        inset.plot(px[0], py[0], marker, ms=7, color=color, mec="k")
    inset.set_xlim(x0, x1)
    inset.set_ylim(y0, y1)
    inset.tick_params(labelsize=7.5)
    inset.set_xlabel("θ (deg)", fontsize=7.5, labelpad=1)
    inset.set_ylabel("tip error (mm)", fontsize=7.5, labelpad=1)
    inset.set_title("tactile cases (linear)", fontsize=8, pad=2)
    inset.set_zorder(6)
    ax.indicate_inset_zoom(inset, edgecolor="0.4")


def plot_insertion_success(result: StudyResult, ax: Sequence[Axes] | None = None) -> Figure:
    """Sec. 5.2: Monte Carlo probability that a grasp does not insert, ``1 - P(success)``.

    Drawn on a log axis, so that the tactile cases (success above 99 %) stay distinguishable,
    with 95 % Wilson bands. Left: against the finger friction; middle: against ``d/r_f``;
    dashed, the share of tactile grasps *not sensed* (the tilt beyond the array's edge: the
    hand has no reading and regrasps), with its closed form: it is the whole rise above the
    edge friction. Right: the failures of each tactile case at the paper's friction split by
    cause (:func:`tactstiff.budget.failure_causes`), which explains the rate dependence.

    Parameters
    ----------
    result : tactstiff.studies.insertion.InsertionSuccess
    ax : three Axes, optional
        The two sweeps (sharing the y axis) and the causes; default a new figure.
    """
    trials, floor = result.trials, result.floor
    with style():
        if ax is None:
            fig, axes = plt.subplots(
                1, 3, figsize=(15.5, 5.0), gridspec_kw={"width_ratios": [1, 1, 0.8], "wspace": 0.3}
            )
            fig.subplots_adjust(left=0.06, right=0.97, top=0.87, bottom=0.11)
            axes[1].sharey(axes[0])
        else:
            axes = ax
            fig = axes[0].figure
        panels = (
            (axes[0], result.mu, result.by_mu, result.exact_by_mu, result.not_sensed_exact_by_mu),
            (
                axes[1],
                result.d_over_rf,
                result.by_d_over_rf,
                result.exact_by_d_over_rf,
                result.not_sensed_exact_by_d_over_rf,
            ),
        )
        grasps = _power_of_ten(trials)
        for a, x, rates, exact, unsensed in panels:
            for label, r, color in zip(result.cases, rates, CASE_COLORS, strict=True):
                a.fill_between(
                    x, np.maximum(1 - r.high, floor), 1 - r.low, color=color, alpha=0.25, lw=0
                )
                a.plot(x, np.maximum(1 - r.probability, floor), color=color, label=label)
                if np.any(r.not_sensed):
                    a.plot(
                        x,
                        np.where(r.not_sensed > 0, r.not_sensed / r.trials, np.nan),
                        "--",
                        color=color,
                        lw=1.2,
                    )
            a.plot(x, 1 - exact, "k--", lw=0.9)
            a.plot(x, np.where(unsensed > 0, unsensed, np.nan), color="0.55", lw=3.5, zorder=1)
            a.set_yscale("log")
        mu_paper, ratio = result.mu_paper, result.d_over_rf_paper
        axes[0].axvline(mu_paper, color="0.4", lw=1, ls=":")
        axes[0].annotate(
            f"μ = {_num(mu_paper)}\n(10° bound)",
            (mu_paper, 1.5e-5),
            xytext=(5, 0),
            textcoords="offset points",
            fontsize=8.5,
        )
        axes[0].axvline(result.mu_edge, color="0.4", lw=1, ls=":")
        axes[0].annotate(
            f"array edge, μ = {_num(result.mu_edge)}:\n|ξ| > {_num(result.half_range_deg)}° is "
            "not sensed,\nthe hand regrasps",
            (result.mu_edge, 1.5e-4),
            xytext=(-4, 0),
            textcoords="offset points",
            ha="right",
            fontsize=8.5,
        )
        axes[0].set_xlabel(rf"finger-handle friction $\mu$ ($d/r_f$ = {_num(ratio)})")
        axes[1].set_xscale("log")
        axes[1].axvline(ratio, color="0.4", lw=1, ls=":")
        axes[1].set_xlabel(rf"object width / tip radius $d/r_f$ ($\mu$ = {_num(mu_paper)})")
        axes[0].set_ylabel("1 − P(inserted): grasps that do not insert")
        axes[0].set_ylim(0.3 / trials, 1.5)
        axes[1].tick_params(labelleft=False)
        style_handles = [
            Line2D([], [], color="0.3", label=f"Monte Carlo, {grasps} grasps per point, 95 % band"),
            Line2D([], [], color="0.3", ls="--", lw=1.2, label="of which not sensed (Monte Carlo)"),
            Line2D([], [], color="0.55", lw=3.5, label="not sensed, closed form"),
            Line2D(
                [], [], color="k", ls="--", lw=0.9, label="no tactile, closed form (no positioning)"
            ),
        ]
        handles, _ = axes[0].get_legend_handles_labels()
        axes[1].legend(
            handles=handles + style_handles,
            loc="lower right",
            fontsize=8,
            framealpha=0.9,
            frameon=True,
        )
        _plot_causes(axes[2], result)
        fig.suptitle(
            f"Sec. 5.2: insertion outcome from {grasps} sampled grasps per point, "
            "95 % Wilson bands; tactile failures by cause"
        )
    return fig


def _plot_causes(ax: Axes, result: StudyResult) -> None:
    """Stacked shares of ``1 - P(success)`` by cause per tactile case (in units of 10^-3),
    with the total's bootstrap interval and the bias's sensitivity."""
    cases = list(result.causes)
    scale = 1e3
    seen = set()
    spacing = 1.5  # room for each bar's annotation on its right
    for k, case in zip(spacing * np.arange(len(cases)), cases, strict=True):
        fc = result.causes[case]
        bottom = 0.0
        for j, (cause, share) in enumerate(zip(fc.causes, fc.probability, strict=True)):
            if share <= 0:
                continue
            ax.bar(
                k,
                share * scale,
                0.45,
                bottom=bottom,
                color=CAUSE_COLORS[j % len(CAUSE_COLORS)],
                ec="k",
                lw=0.5,
                label=None if cause in seen else cause,
            )
            seen.add(cause)
            bottom += share * scale
        low, high = fc.failure_ci
        ax.errorbar(
            k,
            fc.failure * scale,
            [[(fc.failure - low) * scale], [(high - fc.failure) * scale]],
            color="k",
            capsize=4,
        )
        b_low, b_high = sorted(fc.failure_at_bias_ci)
        ax.plot([k + 0.29] * 2, [b_low * scale, b_high * scale], color="C3", lw=3)
        ax.annotate(
            f"1 − P = {_prob(fc.failure)}\nbias {fc.bias_deg:+#.3g}°\n"
            f"jitter {_num(fc.jitter_deg)}°",
            (k + 0.33, fc.failure * scale),
            xytext=(4, 0),
            textcoords="offset points",
            ha="left",
            va="center",
            fontsize=8,
        )
    ax.set_xticks(spacing * np.arange(len(cases)))
    ax.set_xticklabels(cases)
    ax.set_xlim(-0.45, spacing * (len(cases) - 1) + 1.05)
    top = max(result.causes[c].failure_ci[1] for c in cases) * scale
    ax.set_ylim(0, 1.7 * top if top > 0 else 1.0)  # no failure at all: an axis to 1e-3
    ax.set_ylabel("1 − P(crosses the chamfer) at the hand's friction (×10⁻³)")
    ax.set_title(f"tactile failures by cause, μ = {_num(result.mu_paper)}")
    handles, _ = ax.get_legend_handles_labels()
    handles += [
        Line2D([], [], color="k", marker="_", ms=8, label="total, 95 % bootstrap (touch errors)"),
        Line2D([], [], color="C3", lw=3, label="total over the bias's 95 % interval"),
    ]
    ax.legend(handles=handles, loc="upper left", fontsize=8)
