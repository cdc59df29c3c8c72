"""Sec. 4.2 plots: the tactile array, its frames and the localisation errors.

Each ``plot_*`` draws a result of :mod:`tactstiff.studies.tactile` and computes nothing.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle, Wedge

from ..params import MM
from ..setup import current
from .style import StudyResult, style


def tactile_labels() -> dict[str, str]:
    """Legend text of the localisation schemes (labels of :data:`tactstiff.tactile.COMPARED`),
    with the threshold of the setup in force (:func:`tactstiff.setup.current`; the paper's
    0.3 of the peak)."""
    t = f"{current().tactile_model.threshold:g}"
    return {
        "centroid": "centroid, all elements",
        "thresholded_centroid": f"thresholded centroid (paper), {t} of peak subtracted",
        "thresholded_centroid_unsubtracted": f"thresholded centroid, {t} of peak, not subtracted",
        "peak": "peak element",
        "fit": "parabolic fit about the peak",
    }


SCHEME_STYLE = {
    "centroid": ("C0", "-"),
    "thresholded_centroid": ("C3", "-"),
    "thresholded_centroid_unsubtracted": ("C1", "--"),
    "peak": ("C7", ":"),
    "fit": ("C2", "-."),
}
"""Colour and line style of each localisation scheme in the Sec. 4.2 figures."""

FRAME_MARKS = {
    "peak": ("s", "k"),
    "fit": ("D", "C2"),
    "centroid": ("^", "C0"),
    "thresholded_centroid": ("o", "C3"),
}
"""Marker and colour of each scheme's estimate on the corrected frame (legend order)."""

BIAS_COLORS = ("C0", "C1", "C3")
"""Colour of each case of the centroid-bias figure."""

_SHORT_LABELS = {
    "centroid": "centroid",
    "thresholded_centroid": "thresholded\ncentroid\n(paper)",
    "thresholded_centroid_unsubtracted": "thresholded,\nnot\nsubtracted",
    "peak": "peak",
    "fit": "parabolic\nfit",
}

AxesArg = Axes | Sequence[Axes] | np.ndarray | None


def _axes(ax: Axes | Sequence[Axes] | np.ndarray, shape: tuple[int, ...]) -> np.ndarray:
    """The given Axes as an object array of ``shape`` (raises if the shape is wrong)."""
    axes = np.asarray(ax, dtype=object)
    if axes.shape != shape:
        raise ValueError(f"ax must be an array of Axes of shape {shape} (got {axes.shape})")
    return axes


def plot_tactile_geometry(result: StudyResult, ax: AxesArg = None) -> Figure:
    """Sec. 4.2: the array to scale on the covered fingertip, and unrolled with a contact.

    Left: cross-section in the grasp plane (core, sensing layer, cover) with a flat face
    tilted by ``xi`` touching at contact angle ``xi``. Right: the array unrolled on the sensing
    layer with the Hertz footprint of the line contact.

    Parameters
    ----------
    result : tactstiff.studies.tactile.TactileGeometry
    ax : pair of Axes, optional
        Cross-section and unrolled-array axes; default a new figure.
    """
    rows_mm, cols_mm = result.row_arc_mm, result.col_axial_mm
    r_core, r_s, r_c = result.core_radius_mm, result.sensor_radius_mm, result.contact_radius_mm
    pitch = result.pitch_mm
    xi = result.tilt_deg
    n_rows, n_cols = rows_mm.size, cols_mm.size
    with style():
        if ax is None:
            fig, (ax, ax2) = plt.subplots(
                1, 2, figsize=(11.0, 6.6), gridspec_kw={"width_ratios": [1.25, 1]}
            )
            fig.subplots_adjust(left=0.07, right=0.98, top=0.9, bottom=0.3)  # legends below
        else:
            ax, ax2 = _axes(ax, (2,))
            fig = ax.figure
        ax.add_patch(
            Wedge((0, 0), r_core, -90, 90, color="0.75", label=f"rigid core, r = {r_core:g} mm")
        )
        ax.add_patch(
            Wedge(
                (0, 0),
                r_c,
                -90,
                90,
                width=r_c - r_s,
                color="#9ecae1",
                alpha=0.6,
                label=f"silicone cover {r_c - r_s:g} mm (outer r = {r_c:g} mm)",
            )
        )
        ax.add_patch(Wedge((0, 0), r_s, -90, 90, width=r_s - r_core, color="0.45"))
        cmap = plt.get_cmap("viridis")
        for i, (lo, hi) in enumerate(result.row_edge_angle_deg):
            ax.add_patch(
                Wedge(
                    (0, 0),
                    r_s + 0.25,
                    lo + 0.4,
                    hi - 0.4,
                    width=0.85,
                    color=cmap(i / (n_rows - 1)),
                    label=f"{n_rows} sensing rows, {pitch:g} mm arc pitch, "
                    f"on a {r_s - r_core:g} mm layer"
                    if i == 0
                    else None,
                )
            )
        a = np.radians(xi)
        n = np.array([np.cos(a), np.sin(a)])
        t = np.array([-np.sin(a), np.cos(a)])
        face = np.array([r_c * n + s * t for s in (-12, 12)])
        ax.plot(*face.T, color="k", lw=2.5, label=f"flat handle face tilted ξ = {xi:g}°")
        ax.plot([0, r_c * n[0] + 2], [0, r_c * n[1] + 2 * np.tan(a)], "k:", lw=1)
        ax.plot(*(r_c * n), "o", color="C3", ms=6, label="contact, angle α = ξ on the tip")
        ax.plot(
            *(r_s * n),
            "s",
            color="C3",
            mfc="w",
            ms=6,
            label=f"its image on the sensing layer: arc R_s α = {result.contact_arc_mm:.2f} mm",
        )
        ax.annotate(
            "", xy=(r_c + 3, 0), xytext=(0, 0), arrowprops={"arrowstyle": "->", "color": "0.3"}
        )
        ax.text(r_c + 3.2, -0.9, "towards the\nother finger", fontsize=8, va="top")
        ax.set_aspect("equal")
        ax.set_xlim(-3, 26)
        ax.set_ylim(-17, 17)
        ax.set_xlabel("x (mm), grasp plane")
        ax.set_ylabel("y (mm)")
        ax.set_title("cross-section of the fingertip, to scale")
        ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.13), fontsize=8)
        # unrolled array with a contact footprint
        arc0, ax0, force = result.contact_arc_mm, result.contact_axial_mm, result.force_n
        b = result.hertz_half_width_mm
        for s in rows_mm:
            for y in cols_mm:
                ax2.add_patch(
                    Rectangle(
                        (y - pitch / 2 + 0.1, s - pitch / 2 + 0.1),
                        pitch - 0.2,
                        pitch - 0.2,
                        fc="0.85",
                        ec="0.5",
                    )
                )
        length = result.contact_length_mm
        ax2.add_patch(
            Rectangle(
                (ax0 - length / 2, arc0 - b),
                length,
                2 * b,
                fc="C3",
                alpha=0.45,
                label=f"Hertz footprint, {force:g} N: 2b = {2 * b:.2f} mm x L = {length:g} mm",
            )
        )
        ax2.plot(ax0, arc0, "+", color="k", ms=10, label="contact centre")
        ax2.set_xlim(-9, 9)
        ax2.set_ylim(-9, 9)
        ax2.set_aspect("equal")
        ax2.grid(False)
        ax2.set_xlabel("axial position along the cylinder (mm), columns")
        ax2.set_ylabel("arc on the sensing layer (mm), rows")
        ax2.set_title(f"array unrolled ({n_rows} x {n_cols}, {pitch:g} mm pitch)")
        ax2.legend(loc="upper left", bbox_to_anchor=(0.0, -0.13), fontsize=8)
        fig.suptitle("Sec. 4.2: capacitive tactile array on the semi-cylindrical fingertip")
    return fig


def plot_tactile_frames(result: StudyResult, ax: AxesArg = None, *, close: bool = False) -> Figure:
    """Sec. 4.2: one contact seen as taxels: ideal element forces, raw ADC counts, corrected.

    The raw frame shows the per-element gain and offset spread; the corrected frame (the
    paper's gain and offset correction) is what the schemes locate; markers show the true
    contact and each scheme's estimate.

    Parameters
    ----------
    result : tactstiff.studies.tactile.TactileFrames
    ax : three Axes, optional
        Ideal, raw and corrected panels; default a new figure.
    close : bool
        Detach the figure from pyplot before returning it (``plt.close``): it is not shown
        again by the inline backend; ``IPython.display.display(fig)`` still draws it.
    """
    rows, cols = np.asarray(result.row_arc_mm), np.asarray(result.col_axial_mm)
    pitch_r = float(rows[1] - rows[0]) if rows.size > 1 else 2.0
    pitch_c = float(cols[1] - cols[0]) if cols.size > 1 else 2.0
    extent = (
        float(cols[0] - pitch_c / 2),
        float(cols[-1] + pitch_c / 2),
        float(rows[0] - pitch_r / 2),
        float(rows[-1] + pitch_r / 2),
    )
    panels = [
        ("ideal element force (N)", result.ideal_n),
        ("raw ADC reading (counts)", result.raw_counts),
        ("after gain/offset correction (N)", result.corrected_n),
    ]
    with style():
        if ax is None:
            fig, axes = plt.subplots(1, 3, figsize=(13.0, 4.6))
        else:
            axes = _axes(ax, (3,))
            fig = axes[0].figure
        for ax, (title, frame) in zip(axes, panels, strict=True):
            im = ax.imshow(
                frame, origin="lower", extent=extent, cmap="magma", interpolation="nearest"
            )
            fig.colorbar(im, ax=ax, shrink=0.82)
            ax.set_xticks(np.arange(extent[0], extent[1] + pitch_c / 2, pitch_c))
            ax.set_yticks(np.arange(extent[2], extent[3] + pitch_r / 2, pitch_r))
            ax.grid(False)
            ax.set_title(title)
            ax.set_xlabel("axial (mm)")
            ax.plot(
                result.axial_mm, result.arc_mm, "+", color="c", ms=14, mew=2, label="true contact"
            )
        axes[0].set_ylabel("arc on the sensing layer (mm)")
        for scheme, (m, c) in FRAME_MARKS.items():
            est = result.estimates[scheme]
            axes[2].plot(
                est.axial_mm,
                est.arc_mm,
                m,
                mfc="none",
                mec=c,
                ms=9,
                mew=1.6,
                label=f"{scheme}: ({est.axial_mm:.2f}, {est.arc_mm:.2f}) mm",
            )
        axes[2].legend(loc="upper left", bbox_to_anchor=(1.28, 1.0), fontsize=8)
        fig.suptitle(
            f"Sec. 4.2: tactile frames of a {result.force_n:g} N line contact at arc "
            f"{result.arc_mm:g} mm, axial {result.axial_mm:g} mm "
            f"(noise seed {result.seed})"
        )
    if close:
        plt.close(fig)
    return fig


def plot_tactile_bias(result: StudyResult, ax: Axes | None = None) -> Figure:
    """Sec. 4.2: periodic plain-centroid bias on an infinite array, model vs closed form.

    Parameters
    ----------
    result : tactstiff.studies.tactile.TactileBias
    ax : Axes, optional
        Default a new figure.
    """
    x0, xs = result.offset_mm, result.dense_offset_mm
    with style():
        if ax is None:
            fig, ax = plt.subplots(figsize=(8.6, 4.6))
        else:
            fig = ax.figure
        for k, label in enumerate(result.cases):
            color = BIAS_COLORS[k % len(BIAS_COLORS)]
            amp = result.amplitude_mm[k] * 1e3
            ax.plot(
                xs,
                result.dense_closed_form_mm[k] * 1e3,
                color=color,
                label=f"closed form, {label} (amplitude {amp:.2f} µm)",
            )
            ax.plot(
                x0,
                result.model_bias_mm[k] * 1e3,
                "o",
                color=color,
                ms=4,
                mfc="none",
                label=f"model, {label}",
            )
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlabel("contact offset from an element centre $x_0$ (mm)")
        ax.set_ylabel("plain-centroid bias (µm)")
        ax.set_title(
            f"Sec. 4.2: centroid bias on an infinite array "
            f"(z = {result.cover_thickness_mm:g} mm, p = {result.pitch_mm:g} mm)"
        )
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    return fig


def plot_tactile_error_position(result: StudyResult, ax: AxesArg = None) -> Figure:
    """Sec. 4.2: localisation error per scheme vs true position, across and past the array.

    Top: noiseless error (sub-pitch bias and edge effects); bottom: RMS with read-out noise.
    Left: arc sweep; right: axial sweep.

    Parameters
    ----------
    result : tactstiff.studies.tactile.TactileErrorPosition
    ax : 2 x 2 array of Axes, optional
        Rows (noiseless, noisy) by columns (sweeps); default a new figure (shared axes).
    """
    pos = result.position_mm
    labels = tactile_labels()
    length = current().tactile_model.contact_length / MM
    with style():
        if ax is None:
            fig, axes = plt.subplots(2, 2, figsize=(12.0, 7.4), sharex=True, sharey="row")
        else:
            axes = _axes(ax, (2, 2))
            fig = axes[0, 0].figure
        for col, sweep in enumerate(result.sweeps):
            for j, label in enumerate(result.schemes):
                color, ls = SCHEME_STYLE[label]
                faint = {"alpha": 0.45, "lw": 1.0} if label == "peak" else {}
                axes[0, col].plot(
                    pos,
                    result.noiseless_error_mm[col, j],
                    color=color,
                    ls=ls,
                    label=labels[label],
                    **faint,
                )
                axes[1, col].plot(pos, result.noisy_rms_mm[col, j], color=color, ls=ls, **faint)
            half = result.table_half_range_mm[sweep]
            edge = result.array_half_extent_mm[col]
            for ax in axes[:, col]:
                ax.axvspan(-edge, edge, color="0.93", zorder=0)
                ax.axvline(-half, color="0.6", lw=0.8, ls=":")
                ax.axvline(half, color="0.6", lw=0.8, ls=":")
            axes[1, col].set_xlabel(f"true {sweep} position (mm); shaded: the array (±{edge:g} mm)")
            axes[0, col].set_title(
                f"{sweep} sweep"
                + (f" ({length:g} mm line contact along the axis)" if sweep == "axial" else "")
            )
        axes[0, 0].set_ylim(-1.1, 1.1)
        axes[1, 0].set_ylim(0, 1.1)
        axes[0, 0].set_ylabel("noiseless error, estimate − truth (mm)")
        axes[1, 0].set_ylabel(f"RMS error with noise (mm), {result.n_noisy} frames")
        axes[0, 1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
        arc_half, axial_half = (result.table_half_range_mm[s] for s in ("arc", "axial"))
        fig.suptitle(
            f"Sec. 4.2: localisation error vs contact position, {result.force_n:g} N "
            f"(dotted: the scheme table's ranges, arc ±{arc_half:g}, "
            f"axial ±{axial_half:g} mm)"
        )
    return fig


def plot_tactile_error_sweeps(result: StudyResult, ax: AxesArg = None) -> Figure:
    """Sec. 4.2: noisy RMS arc error per scheme vs threshold, grasp force and noise level.

    Parameters
    ----------
    result : tactstiff.studies.tactile.TactileErrorSweeps
    ax : three Axes, optional
        Threshold, force and noise panels; default a new figure (shared y axis).
    """
    labels = tactile_labels()
    with style():
        if ax is None:
            fig, axes = plt.subplots(1, 3, figsize=(14.0, 4.4), sharey=True)
        else:
            axes = _axes(ax, (3,))
            fig = axes[0].figure
        for subtract, label, vals in zip(
            (True, False), result.threshold_schemes, result.threshold_rms_mm, strict=True
        ):
            color, ls = SCHEME_STYLE[label]
            axes[0].plot(
                result.threshold,
                vals,
                color=color,
                ls=ls,
                label=labels[label].split(",")[0]
                + (", subtracted" if subtract else ", not subtracted"),
            )
        axes[0].axvline(
            result.default_threshold,
            color="0.5",
            lw=1,
            ls=":",
            label=f"default {result.default_threshold:g}",
        )
        axes[0].set_xlabel("threshold (fraction of the peak element)")
        axes[0].legend(loc="upper center", fontsize=8)
        for k, label in enumerate(result.schemes):
            color, ls = SCHEME_STYLE[label]
            axes[1].plot(
                result.force_n,
                result.force_rms_mm[k],
                color=color,
                ls=ls,
                marker=".",
                label=labels[label],
            )
            axes[2].plot(
                result.noise_counts, result.noise_rms_mm[k], color=color, ls=ls, marker="."
            )
        b = result.hertz_half_width_mm[[0, -1]]
        axes[1].set_xscale("log")
        axes[1].set_xlabel(f"contact force (N); Hertz 2b = {2 * b[0]:.1f}–{2 * b[1]:.1f} mm")
        axes[1].legend(loc="upper left", bbox_to_anchor=(0.0, -0.17), ncol=2, fontsize=8)
        axes[2].set_xlabel(
            f"read-out noise (ADC counts rms; 1 count ≈ {result.newton_per_count * 1e3:.1f} mN)"
        )
        axes[0].set_ylabel("RMS arc error (mm), with noise")
        axes[0].set_ylim(0, 0.7)
        for ax, title in zip(
            axes, ("vs threshold", "vs grasp force", "vs noise level"), strict=True
        ):
            ax.set_title(title)
        fig.suptitle(
            f"Sec. 4.2: RMS arc localisation error over {result.n} contacts across the array"
        )
    return fig


def plot_tactile_schemes(result: StudyResult, ax: AxesArg = None) -> Figure:
    """Sec. 4.2: scheme comparison, RMS and bound of the arc and tilt error, noise off and on.

    Bars per scheme (noiseless, hatched: with read-out noise; solid: RMS; pale: the bound,
    the stated percentile of ``|error|``, with its 95 % bootstrap interval as an error bar)
    on a log scale, with the Sec. 5.2 chamfer tilt allowance (and its arc on the sensing
    layer).

    Parameters
    ----------
    result : tactstiff.studies.tactile.TactileSchemes
    ax : pair of Axes, optional
        Arc and tilt panels; default a new figure.
    """
    table = result.table
    labels = list(result.schemes)
    noise = np.array(table["noise"])
    k = np.arange(len(labels))
    pct = f"{result.percentile:.4g}th percentile"
    with style():
        if ax is None:
            fig, axes = plt.subplots(1, 2, figsize=(12.0, 5.8), gridspec_kw={"wspace": 0.3})
            fig.subplots_adjust(left=0.07, right=0.98, top=0.88, bottom=0.27)  # legend below
        else:
            axes = _axes(ax, (2,))
            fig = axes[0].figure
        for ax, (key, unit) in zip(axes, (("arc", "mm"), ("tilt", "deg")), strict=True):
            for j, (noisy, hatch) in enumerate(((False, ""), (True, "//"))):
                sel = noise == noisy
                rms = np.array(table[f"rms_{key}_{unit}"])[sel]
                bound = np.array(table[f"bound_{key}_{unit}"])[sel]
                low = np.array(table[f"bound_{key}_low_{unit}"])[sel]
                high = np.array(table[f"bound_{key}_high_{unit}"])[sel]
                colors = [SCHEME_STYLE[lab][0] for lab in labels]
                x = k + (j - 0.5) * 0.38
                ax.bar(x, bound, 0.36, color=colors, alpha=0.3, hatch=hatch, ec="k", lw=0.5)
                ax.errorbar(
                    x, bound, [bound - low, high - bound], fmt="none", ecolor="k", lw=0.8, capsize=2
                )
                ax.bar(x, rms, 0.36, color=colors, hatch=hatch, ec="k", lw=0.5)
                for xi, r in zip(x, rms, strict=True):
                    ax.text(xi, r, f"{r:.2f}", ha="center", va="bottom", fontsize=7)
            ax.set_xticks(k)
            ax.set_xticklabels([_SHORT_LABELS[lab] for lab in labels], fontsize=8)
            ax.set_yscale("log")
            ax.yaxis.set_major_formatter(mpl.ticker.FormatStrFormatter("%g"))
            ax.yaxis.set_minor_formatter(mpl.ticker.NullFormatter())
            lims = ax.get_ylim()
            ax.set_yticks([0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5])
            ax.set_ylim(lims)
            ax.grid(axis="x", visible=False)
        axes[0].set_ylabel("arc error (mm)")
        axes[1].set_ylabel("tilt ξ error from two fingers (deg)")
        allow = result.tilt_allowance_deg
        axes[1].axhline(
            allow, color="k", ls="--", lw=1, label=f"{allow:.2f}° chamfer tilt allowance (Sec. 5.2)"
        )
        axes[0].axhline(
            result.tilt_allowance_arc_mm,
            color="k",
            ls="--",
            lw=1,
            label=f"{allow:.2f}° as arc on the sensing layer",
        )
        handles = [h for a in axes for h in a.get_legend_handles_labels()[0]]
        handles += [
            Patch(fc="0.35", ec="k", label="solid: RMS"),
            Patch(fc="0.35", alpha=0.3, ec="k", label=f"pale: {pct} of |error|"),
            Line2D(
                [], [], color="k", lw=0.8, marker="_", ms=6, label="its 95 % bootstrap interval"
            ),
            Patch(fc="w", ec="k", label="noiseless"),
            Patch(fc="w", ec="k", hatch="//", label="with read-out noise"),
        ]
        fig.legend(
            handles=handles,
            loc="lower center",
            bbox_to_anchor=(0.5, 0.01),
            ncol=4,
            fontsize=8.5,
        )
        rows, cols = result.array_shape
        axes[0].set_title(f"contact localisation, {result.n} contacts across the array")
        axes[1].set_title(
            f"orientation from touch, {result.n} grasps, |ξ| ≤ {result.tilt_half_range_deg:g}°"
        )
        fig.suptitle(
            f"Sec. 4.2: localisation schemes compared ({result.force_n:g} N, "
            f"{rows} x {cols} array, z = {result.cover_thickness_mm:g} mm)"
        )
    return fig
