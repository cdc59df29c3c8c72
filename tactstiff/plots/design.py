"""The design study's plot: resolution against update rate, success and stiffness mapped."""

from __future__ import annotations

import textwrap
from functools import partial

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch

from .style import StudyResult, style

COLOURS = {"paper": "#1a1a1a", "improved": "#6a3d9a"}
"""Line colour of each electronics."""

LINESTYLES = {"serial": "-", "row_parallel": "--"}
"""Line style of each read-out."""

MARKERS = {"serial": "o", "row_parallel": "s"}
"""Marker of each read-out."""

P_LEVELS = (0.5, 0.9, 0.99, 0.999)
"""Boundaries of the P(success) map besides 0, 1 and the target."""

RATE_RANGE_HZ = (3e-3, 4000.0)
"""The rate axis, Hz."""

REFERENCE_LABELS = {"paper": (4.25, 5.0), "improved": (5.3, 2200.0)}
"""Where the labels of the paper's array go (elements per side, Hz), per electronics."""

K_COLOUR = "#08519c"
"""Colour of the stiffness contours."""


def _label(electronics: str, readout: str) -> str:
    return f"{electronics} electronics, {readout.replace('_', '-')} read-out"


def plot_design_tradeoff(result: StudyResult, ax: Axes | None = None) -> Figure:
    """Elements per side against update rate: P(success) as a filled map, the stiffness
    limit as contours, each electronics' scan-time curve with its arrays, the Pareto front
    and the paper's array marked.

    Parameters
    ----------
    result : DesignTradeoff
        From :func:`tactstiff.studies.design.design_tradeoff`.
    ax : matplotlib.axes.Axes, optional
        Draw into this Axes; default a new 10 x 8 in figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    designs = result.designs()
    sides = sorted({d["rows"] for d in designs if d["rows"] == d["cols"]})
    with style():
        if ax is None:
            fig, ax = plt.subplots(figsize=(10.0, 8.8))
            fig.subplots_adjust(left=0.08, right=0.97, top=0.87, bottom=0.36)
        else:
            fig = ax.figure
        x_range = (min(sides) / 1.08, max(sides) * 1.08)
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")  # before the secondary axes, which take the scales
        ax.set_xlim(*x_range)
        ax.set_ylim(*RATE_RANGE_HZ)
        ax.grid(False)
        handles = _success_map(fig, ax, result, designs)
        handles += _stiffness_contours(ax, result)
        handles += _curves(ax, result, designs)
        front = result.pareto()
        ax.scatter(
            np.sqrt([d["elements"] for d in front]),
            [d["rate_hz"] for d in front],
            s=230,
            facecolors="none",
            edgecolors="crimson",
            linewidths=1.4,
            zorder=4,
        )
        handles.append(
            Line2D(
                [],
                [],
                ls="none",
                marker="o",
                ms=13,
                mfc="none",
                mec="crimson",
                label="Pareto front of the designs that meet: none has fewer elements, rate and P",
            )
        )
        handles += _reference(ax, result)
        ax.set_xticks(sides, [str(n) for n in sides])
        ax.minorticks_off()
        coverage = float(result.parameters.get("coverage_mm", 16.0))
        side = f"{coverage:g} mm"
        ax.set_xlabel(f"elements per side n (an n x n array over {side} x {side})")
        model = result.parameters.get("readout_model", "coupled")
        ax.set_ylabel(f"array update rate (Hz), {model} read-out model")
        ax.axhline(result.min_rate_hz, color="0.2", lw=1.0, ls=":", zorder=2)
        handles.append(
            Line2D(
                [],
                [],
                color="0.2",
                lw=1.0,
                ls=":",
                label=f"slowest rate a design may have: {result.min_rate_hz:g} Hz",
            )
        )
        pitch = partial(_inverse, coverage)
        top = ax.secondary_xaxis("top", functions=(pitch, pitch))
        top.set_xticks([coverage / n for n in sides], [f"{coverage / n:.2g}" for n in sides])
        top.minorticks_off()
        top.set_xlabel("pitch (mm)")
        source = "with the hold error" if designs[0]["with_hold"] else "from touch alone"
        ax.set_title(
            "Tactile array design (Sec. 5.2, 6): resolution against update rate\n"
            f"task: {result.chamfer_mm:g} mm chamfer at a {result.lever_arm_mm:.3g} mm lever "
            f"arm; P(first-attempt insertion) {source}",
            pad=34,
        )
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(-0.07, -0.09), ncol=2)
        fig.text(0.02, 0.01, _caption(result), fontsize=7.5, va="bottom")
    return fig


def _inverse(scale: float, x):
    """``scale / x`` (the pitch of n elements, and back), inf at 0."""
    with np.errstate(divide="ignore"):
        return scale / np.asarray(x, dtype=float)


def _success_map(fig: Figure, ax: Axes, result: StudyResult, designs: list[dict]) -> list:
    """The lower 95 % bound of P(success) of each square array as a column over the rates."""
    square = {d["rows"]: d for d in designs if d["rows"] == d["cols"]}
    sides = np.array(sorted(square), dtype=float)
    p_low = np.array([square[n]["p_low"] for n in sorted(square)])
    mids = np.sqrt(sides[1:] * sides[:-1])
    edges = np.concatenate([[sides[0] / 1.08], mids, [sides[-1] * 1.08]])
    levels = sorted({0.0, *P_LEVELS, result.target, 0.999, 1.0})
    colours = plt.get_cmap("RdYlGn")(np.linspace(0.05, 0.9, len(levels) - 1))
    cmap = ListedColormap(colours)
    norm = BoundaryNorm(levels, cmap.N)
    mesh = ax.pcolormesh(
        edges, np.array(RATE_RANGE_HZ), p_low[None, :], cmap=cmap, norm=norm, alpha=0.4, zorder=0
    )
    bar = fig.colorbar(mesh, ax=ax, pad=0.16, fraction=0.03, ticks=levels)
    bar.ax.set_yticklabels([f"{x:g}" for x in levels])
    bar.set_label("P(first-attempt insertion): lower end of its 95 % interval")
    bar.ax.axhline(result.target, color="k", lw=1.2)
    return [
        Patch(
            facecolor=colours[levels.index(result.target)],
            alpha=0.6,
            label=f"columns: P's lower bound (colour bar); meets the task from {result.target:g}",
        )
    ]


def _stiffness_contours(ax: Axes, result: StudyResult) -> list:
    """K_max of the map's scheme: constant from each of the map's rates to the next; the
    values on a right-hand axis at those rates."""
    smap = result.stiffness_map
    if smap is None:
        return []
    rates = np.asarray(smap["rates_hz"], dtype=float)
    k = np.asarray(smap["k_max"], dtype=float)
    usable = np.asarray(smap.get("k_usable", np.full(k.shape, np.nan)), dtype=float)
    for r in rates:
        ax.axhline(r, color=K_COLOUR, lw=1.0, zorder=2)
    right = ax.secondary_yaxis("right")
    right.set_yticks(
        rates,
        [
            f"{u:.2f} ({c:.2f})" if np.isfinite(u) else f"none ({c:.2f})"
            for u, c in zip(usable, k, strict=True)
        ],
    )
    right.minorticks_off()
    right.tick_params(colors=K_COLOUR)
    right.set_ylabel("usable (ceiling) K of (a) from this rate up (N m/rad)")
    right.yaxis.label.set_color(K_COLOUR)
    return [
        Line2D(
            [],
            [],
            color=K_COLOUR,
            lw=1.0,
            label="usable stiffness of (a) for the task (in brackets its noise-free ceiling)",
        )
    ]


def _curves(ax: Axes, result: StudyResult, designs: list[dict]) -> list:
    """Each electronics' scan-time curve, with its computed arrays (filled: meets)."""
    handles = []
    for name, (n, rate) in result.curves.items():
        electronics, readout = name.split(" ")
        colour = COLOURS[electronics]
        ax.plot(n, rate, color=colour, ls=LINESTYLES[readout], lw=1.3, zorder=3)
        ds = [d for d in designs if (d["electronics"], d["readout"]) == (electronics, readout)]
        for meets in (True, False):
            pick = [d for d in ds if d["meets"] is meets]
            ax.scatter(
                np.sqrt([d["elements"] for d in pick]),
                [d["rate_hz"] for d in pick],
                marker=MARKERS[readout],
                s=42,
                facecolors=colour if meets else "white",
                edgecolors=colour,
                linewidths=1.2,
                zorder=5,
            )
        handles.append(
            Line2D(
                [],
                [],
                color=colour,
                ls=LINESTYLES[readout],
                marker=MARKERS[readout],
                label=_label(electronics, readout),
            )
        )
    handles += [
        Line2D([], [], ls="none", marker="o", mfc="#3b3b3b", mec="#3b3b3b", label="meets"),
        Line2D([], [], ls="none", marker="o", mfc="white", mec="#3b3b3b", label="fails"),
    ]
    return handles


def _reference(ax: Axes, result: StudyResult) -> list:
    """Mark the configured array with the paper's and the improved electronics."""
    rows, cols = result.reference
    marked = False
    for electronics, where in REFERENCE_LABELS.items():
        try:
            d = result.design(rows, cols, electronics)
        except ValueError:
            continue
        marked = True
        k = d["k_max"].get("tactile_filtered", np.nan)
        k_text = f"ceiling K_max(a) {k:.2f} N m/rad" if np.isfinite(k) else "K_max not analysed"
        smap = result.stiffness_map
        if smap is not None and "k_usable" in smap:
            at = np.flatnonzero(np.isclose(np.asarray(smap["rates_hz"]), d["analysis_rate_hz"]))
            if at.size and np.isfinite(smap["k_usable"][at[0]]):
                k_text = f"usable (a) {smap['k_usable'][at[0]]:.2f}, {k_text}"
        what = result.reference_name if electronics == "paper" else "its improved version:"
        verdict = "meets" if d["meets"] else "fails"
        ax.annotate(
            f"{what} {rows} x {cols}, {d['pitch_mm']:g} mm, {d['rate_hz']:.0f} Hz: {verdict}\n"
            f"P = {d['p']:.4f} [{d['p_low']:.4f}, {d['p_high']:.4f}], {k_text}",
            (np.sqrt(d["elements"]), d["rate_hz"]),
            xytext=where,
            textcoords="data",
            fontsize=8,
            ha="left",
            va="center",
            bbox={"boxstyle": "round,pad=0.3", "fc": "white", "ec": "0.5", "lw": 0.6},
            arrowprops={"arrowstyle": "->", "lw": 0.9, "color": "0.15"},
            zorder=7,
        )
        ax.scatter(
            [np.sqrt(d["elements"])],
            [d["rate_hz"]],
            marker="*",
            s=190,
            facecolors="gold",
            edgecolors="k",
            linewidths=0.8,
            zorder=7,
        )
    if not marked:
        return []
    return [
        Line2D(
            [],
            [],
            ls="none",
            marker="*",
            ms=12,
            mfc="gold",
            mec="k",
            label=f"{result.reference_name} {rows} x {cols} array, with its and the improved "
            "electronics",
        )
    ]


def _caption(result: StudyResult) -> str:
    p = result.parameters
    ref = p.get("reference_array", {})
    name, pitch = result.reference_name, float(ref.get("pitch_mm", 2.0))
    smap = result.stiffness_map
    if smap is None:
        stiffness = "K_max of every design: the CSV."
    else:
        rates = [f"{r:g}" for r in smap["rates_hz"]]
        stiffness = (
            "K_max: the largest stable rotational stiffness of scheme (a) (noise-free "
            f"linearised analysis, Sec. 5.2) at the largest of {', '.join(rates)} Hz at most "
            f"the array's rate (rounded down; none below {rates[0]} Hz)."
        )
    text = (
        f"{stiffness} P(inserted; jammed grasps and lost contacts fail): the mean over "
        f"{p.get('seeds')} sensor seeds (pattern, "
        f"contacts, noise) x {p.get('success_trials_per_seed')} sampled grasps; its 95 % "
        "interval is the hull of the t-interval over the seeds and the Wilson interval of "
        "the pooled grasps; a design meets the task when the interval's lower end reaches "
        f"{result.target:g} at {result.min_rate_hz:g} Hz or faster. Threshold: each design's "
        "own (the smallest arc RMS on calibration seeds). Rates: 1 / (n_read t_element + "
        f"t_processing), calibrated to {ref.get('scan_rate_hz', 25.0):g} Hz ({name} "
        f"electronics) and {ref.get('improved_scan_rate_hz', 200.0):g} Hz (the improved) on "
        f"{name} {ref.get('rows', 8)} x {ref.get('cols', 8)} array; row-parallel reads a row "
        "at a time; "
        + (
            f"coupled model: an element of area a (relative to {pitch:g} mm x {pitch:g} mm) "
            f"integrates t_element = t_ref / a^2 to keep {name} signal to noise (signal ~ area, "
            "noise "
            "~ 1 / sqrt(time)), and t_processing has a per-element correction term "
            "(tactile.readout.design_readout)."
            if p.get("readout_model", "coupled") == "coupled"
            else "decoupled model: the same element time and noise at every size."
        )
    )
    return "\n".join(textwrap.wrap(text, 175))


ROBUSTNESS_COLOURS = ("#1b9e77", "#d95f02", "#7570b3")
"""Line colours of a knob's settings in the robustness panels."""

KNOB_TITLES = {
    "threshold": "threshold rule (nominal: each pitch's own)",
    "noise_counts": "read-out noise, ADC counts rms",
    "positioning_error_mm": "finger positioning error",
    "cover_thickness_mm": "cover thickness (paper 2.4 mm)",
    "slot_friction": "slot friction (Whitney's wedging tilt)",
}
"""Panel title of each knob."""


def plot_design_robustness(result: StudyResult, ax: Axes | None = None) -> Figure:
    """One panel per knob: P(inserted) (lower 95 % bound) against elements per side for each
    setting, the nominal in grey and the target dashed; a last panel summarises the smallest
    array that meets at every setting.

    Parameters
    ----------
    result : DesignRobustness
        From :func:`tactstiff.studies.design_robustness.design_robustness`.
    ax : matplotlib.axes.Axes, optional
        Ignored unless a figure of six axes is wanted elsewhere: a new 13 x 8 in figure of
        six panels is drawn (a single Axes cannot hold them).

    Returns
    -------
    matplotlib.figure.Figure
    """
    with style():
        fig, axes = plt.subplots(2, 3, figsize=(13, 8), sharex=False, layout="constrained")
        knobs = list(dict.fromkeys(k for k, _ in result.settings[1:]))
        n = np.asarray(result.sizes)
        smallest = result.smallest()
        for panel, knob in zip(axes.flat, knobs, strict=False):
            panel.axhline(result.target, color="0.3", ls="--", lw=1)
            panel.plot(n, result.p_low[0], "-o", color="0.6", ms=4, label="nominal")
            rows = [i for i, (k, _) in enumerate(result.settings) if k == knob]
            for colour, i in zip(ROBUSTNESS_COLOURS, rows, strict=False):
                label = result.settings[i][1].split(" (")[0]
                s = smallest[i]
                label += f": {s} x {s}" if s is not None else ": none meets"
                panel.plot(n, result.p_low[i], "-o", color=colour, ms=4, label=label)
            panel.set_xscale("log", base=2)
            panel.set_xticks(n, [str(x) for x in n])
            panel.minorticks_off()
            panel.set_ylim(0.0, 1.02)
            panel.set_xlabel("elements per side (16 mm square)")
            panel.set_ylabel("P(inserted), lower 95 % bound")
            panel.set_title(KNOB_TITLES.get(knob, knob))
            panel.legend(loc="lower right", fontsize=8)
            if np.allclose(result.p_low[rows], result.p_low[0]):
                panel.text(
                    0.97,
                    0.45,
                    "every setting gives the nominal's P:\nthe wedging tilt, not the\n"
                    "chamfer, limits the insertion",
                    transform=panel.transAxes,
                    ha="right",
                    fontsize=8,
                )
        summary = axes.flat[len(knobs)]
        labels = [
            "nominal" if k == "nominal" else f"{result.labels.get(k, k)} {s.split(' (')[0]}"
            for k, s in result.settings
        ]
        values = [np.nan if s is None else s for s in smallest]
        y = np.arange(len(labels))[::-1]
        colours = ["0.4" if i == 0 else "#1f78b4" for i in range(len(labels))]
        summary.barh(y, values, color=colours)
        for yi, val in zip(y, values, strict=True):
            text = "none" if np.isnan(val) else f"{int(val)} x {int(val)}"
            summary.text(0.3 if np.isnan(val) else val + 0.3, yi, text, va="center", fontsize=8)
        summary.set_yticks(y, labels, fontsize=8)
        summary.set_xlim(0, max(result.sizes) + 4)
        summary.set_xlabel("smallest array that meets, per side")
        summary.set_title("the answer at each setting")
        for extra in list(axes.flat)[len(knobs) + 1 :]:
            extra.set_visible(False)
        fig.suptitle(
            "Design study robustness (Sec. 5.2, 6): the smallest array that inserts the peg "
            f"with P >= {result.target:g} from touch alone, one knob at a time"
        )
    return fig
