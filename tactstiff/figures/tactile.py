"""Sec. 4.2 figures: the tactile array, its frames and the localisation errors."""

from __future__ import annotations

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

from ..io import DATA_DIR, FIGURES_DIR
from ..params import PAPER
from .common import _finish, style


def _chamfer_tilt_allowance_deg() -> float:
    """Tilt whose tip error uses up the chamfer allowance, degrees (Sec. 5.2, insertion)."""
    from .. import insertion
    from ..params import INSERTION, PEG

    allowance = insertion.chamfer_allowance(PEG.chamfer, PEG.diameter, PEG.clearance)
    return float(insertion.tilt_for_tip_error(allowance, INSERTION.lever_arm))

TACTILE_LABELS = {
    "centroid": "centroid, all elements",
    "thresholded_centroid": "thresholded centroid (paper), 0.3 of peak subtracted",
    "thresholded_centroid_unsubtracted": "thresholded centroid, 0.3 of peak, not subtracted",
    "peak": "peak element",
    "fit": "parabolic fit about the peak",
}
"""Legend text of the localisation schemes in the Sec. 4.2 figures."""

_SCHEME_STYLE = {"centroid": ("C0", "-"), "thresholded_centroid": ("C3", "-"),
                 "thresholded_centroid_unsubtracted": ("C1", "--"), "peak": ("C7", ":"),
                 "fit": ("C2", "-.")}  # fmt: skip


def _tactile_variants():
    from .. import tactile

    return [(label, scheme, kw) for label, scheme, kw in tactile.COMPARED]


def figure_tactile_geometry(*, save: bool = True, figures_dir=FIGURES_DIR, data_dir=DATA_DIR):
    """Sec. 4.2: the 8 x 8 array to scale on the covered fingertip, and unrolled with a contact.

    Left: cross-section in the grasp plane (core 12.7 mm, sensing layer at 13.3 mm, cover to
    15.7 mm) with a flat face tilted by 6.5 deg touching at contact angle 6.5 deg. Right: the
    array unrolled on the sensing layer with the Hertz footprint of a 2 N, 10 mm line contact.
    """
    from matplotlib.patches import Rectangle, Wedge

    from .. import tactile
    from ..params import FINGERTIP, MM, TACTILE_ARRAY, TACTILE_MODEL

    rows_mm, cols_mm = tactile.element_centres_mm()
    r_core, r_s, r_c = (FINGERTIP.core_radius / MM, FINGERTIP.sensor_radius / MM,
                        FINGERTIP.contact_radius / MM)  # fmt: skip
    pitch = TACTILE_ARRAY.pitch / MM
    xi = PAPER.settled_tilt_deg
    with style():
        fig, (ax, ax2) = plt.subplots(1, 2, figsize=(11.0, 5.0),
                                      gridspec_kw={"width_ratios": [1.25, 1]})  # fmt: skip
        ax.add_patch(Wedge((0, 0), r_core, -90, 90, color="0.75", label="rigid core, r = 12.7 mm"))
        ax.add_patch(Wedge((0, 0), r_c, -90, 90, width=r_c - r_s, color="#9ecae1", alpha=0.6,
                           label="silicone cover 2.4 mm (outer r = 15.7 mm)"))  # fmt: skip
        ax.add_patch(Wedge((0, 0), r_s, -90, 90, width=r_s - r_core, color="0.45"))
        cmap = plt.get_cmap("viridis")
        for i, s in enumerate(rows_mm):
            lo, hi = np.degrees((s - pitch / 2) / r_s), np.degrees((s + pitch / 2) / r_s)
            ax.add_patch(Wedge((0, 0), r_s + 0.25, lo + 0.4, hi - 0.4, width=0.85,
                               color=cmap(i / 7), label="8 sensing rows, 2 mm arc pitch, 0.6 mm"
                               if i == 0 else None))  # fmt: skip
        a = np.radians(xi)
        n = np.array([np.cos(a), np.sin(a)])
        t = np.array([-np.sin(a), np.cos(a)])
        face = np.array([r_c * n + s * t for s in (-12, 12)])
        ax.plot(*face.T, color="k", lw=2.5, label=f"flat handle face tilted ξ = {xi:g}°")
        ax.plot([0, r_c * n[0] + 2], [0, r_c * n[1] + 2 * np.tan(a)], "k:", lw=1)
        ax.plot(*(r_c * n), "o", color="C3", ms=6, label="contact, angle α = ξ on the tip")
        ax.plot(*(r_s * n), "s", color="C3", mfc="w", ms=6,
                label=f"its image on the sensing layer: arc R_s α = {r_s * a:.2f} mm")
        ax.annotate("", xy=(r_c + 3, 0), xytext=(0, 0),
                    arrowprops={"arrowstyle": "->", "color": "0.3"})  # fmt: skip
        ax.text(r_c + 3.2, -0.9, "towards the\nother finger", fontsize=8, va="top")
        ax.set_aspect("equal")
        ax.set_xlim(-3, 26)
        ax.set_ylim(-17, 17)
        ax.set_xlabel("x (mm), grasp plane")
        ax.set_ylabel("y (mm)")
        ax.set_title("cross-section of the fingertip, to scale")
        ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.13), ncol=2, fontsize=8)
        # unrolled array with a contact footprint
        arc0, ax0, force = r_s * a, 0.6, TACTILE_MODEL.nominal_force
        b = tactile.hertz_half_width_mm(force)
        for s in rows_mm:
            for y in cols_mm:
                ax2.add_patch(Rectangle((y - pitch / 2 + 0.1, s - pitch / 2 + 0.1),
                                        pitch - 0.2, pitch - 0.2, fc="0.85", ec="0.5"))  # fmt: skip
        length = TACTILE_MODEL.contact_length / MM
        ax2.add_patch(Rectangle((ax0 - length / 2, arc0 - b), length, 2 * b, fc="C3", alpha=0.45,
                                label=f"Hertz footprint, {force:g} N: 2b = {2 * b:.2f} mm x "
                                      f"L = {length:g} mm"))  # fmt: skip
        ax2.plot(ax0, arc0, "+", color="k", ms=10, label="contact centre")
        ax2.set_xlim(-9, 9)
        ax2.set_ylim(-9, 9)
        ax2.set_aspect("equal")
        ax2.grid(False)
        ax2.set_xlabel("axial position along the cylinder (mm), columns")
        ax2.set_ylabel("arc on the sensing layer (mm), rows")
        ax2.set_title("array unrolled (8 x 8, 2 mm pitch)")
        ax2.legend(loc="upper left", bbox_to_anchor=(0.0, -0.13), fontsize=8)
        fig.suptitle("Sec. 4.2: capacitive tactile array on the semi-cylindrical fingertip")
    rr, cc = np.meshgrid(np.arange(8), np.arange(8), indexing="ij")
    columns = {"row": rr, "col": cc, "arc_mm": rows_mm[rr], "axial_mm": cols_mm[cc],
               "angle_deg": np.degrees(rows_mm[rr] / r_s)}  # fmt: skip
    parameters = {"sensor_radius_mm": r_s, "contact_radius_mm": r_c, "pitch_mm": pitch,
                  "example_tilt_deg": xi, "section": "Sec. 4.2"}  # fmt: skip
    return _finish(fig, "sec42_tactile_geometry", save, figures_dir, data_dir, columns, parameters)


def figure_tactile_frames(arc_mm: float = 1.3, axial_mm: float = -0.7, force_n: float = 2.0,
                          seed: int = 4, *, save: bool = True, figures_dir=FIGURES_DIR,
                          data_dir=DATA_DIR):  # fmt: skip
    """Sec. 4.2: one contact seen as taxels: ideal element forces, raw ADC counts, corrected.

    The raw frame shows the per-element gain and offset spread; the corrected frame (the
    paper's gain and offset correction from the two-load calibration) is what the schemes
    locate; markers show the true contact and each scheme's estimate.
    """
    from .. import tactile

    sensor = tactile.default_sensor(1)
    ideal = tactile.render_frame(arc_mm, axial_mm, force_n, noise=False)
    raw = tactile.read_raw(ideal, sensor, rng=seed)
    corrected = tactile.correct(raw, sensor)
    extent = (-8, 8, -8, 8)
    panels = [("ideal element force (N)", ideal), ("raw ADC reading (counts)", raw),
              ("after gain/offset correction (N)", corrected)]  # fmt: skip
    marks = {"peak": ("s", "k"), "fit": ("D", "C2"), "centroid": ("^", "C0"),
             "thresholded_centroid": ("o", "C3")}  # fmt: skip
    with style():
        fig, axes = plt.subplots(1, 3, figsize=(13.0, 4.6))
        for ax, (title, frame) in zip(axes, panels, strict=True):
            im = ax.imshow(frame, origin="lower", extent=extent, cmap="magma",
                           interpolation="nearest")  # fmt: skip
            fig.colorbar(im, ax=ax, shrink=0.82)
            ax.set_xticks(np.arange(-8, 9, 2))
            ax.set_yticks(np.arange(-8, 9, 2))
            ax.grid(False)
            ax.set_title(title)
            ax.set_xlabel("axial (mm)")
            ax.plot(axial_mm, arc_mm, "+", color="c", ms=14, mew=2, label="true contact")
        axes[0].set_ylabel("arc on the sensing layer (mm)")
        for scheme, (m, c) in marks.items():
            est = tactile.locate(corrected, scheme)
            axes[2].plot(est.axial_mm, est.arc_mm, m, mfc="none", mec=c, ms=9, mew=1.6,
                         label=f"{scheme}: ({est.axial_mm:.2f}, {est.arc_mm:.2f}) mm")
        axes[2].legend(loc="upper left", bbox_to_anchor=(1.28, 1.0), fontsize=8)
        fig.suptitle(f"Sec. 4.2: tactile frames of a {force_n:g} N line contact at arc "
                     f"{arc_mm:g} mm, axial {axial_mm:g} mm (noise seed {seed})")  # fmt: skip
    rr, cc = np.meshgrid(np.arange(8), np.arange(8), indexing="ij")
    rows_mm, cols_mm = tactile.element_centres_mm()
    columns = {"row": rr, "col": cc, "arc_mm": rows_mm[rr], "axial_mm": cols_mm[cc],
               "ideal_n": ideal, "raw_counts": raw, "corrected_n": corrected}  # fmt: skip
    parameters = {"arc_mm": arc_mm, "axial_mm": axial_mm, "force_n": force_n, "seed": seed,
                  "sensor": "default_sensor(1)"}  # fmt: skip
    return _finish(fig, "sec42_tactile_frames", save, figures_dir, data_dir, columns, parameters)


def figure_tactile_bias(*, save: bool = True, figures_dir=FIGURES_DIR, data_dir=DATA_DIR):
    """Sec. 4.2: periodic plain-centroid bias on an infinite array, model vs closed form.

    The issue's ``-(4 pi z^2/p) exp(-2 pi z/p) sin(2 pi x0/p)`` holds for point sampling of a
    line load; elements integrating over the full pitch null the kernel's first harmonic and
    leave ``-(p/pi)(1 + 2 pi z/p) exp(-2 pi z/p) sin``; the 2 N Hertz width shrinks (and flips)
    it further. Model: 201-row array (no edge effect), noiseless.
    """
    from dataclasses import replace

    from .. import tactile
    from ..params import TACTILE_ARRAY, TACTILE_MODEL

    wide = replace(TACTILE_ARRAY, rows=201)
    line = replace(TACTILE_MODEL, detection_force=0.0)
    x0 = np.linspace(-1.0, 1.0, 41)
    xs = np.linspace(-1.0, 1.0, 401)
    cases = [("point sampling, line load", replace(line, element_width=0.0), 1e-6, True, "C0"),
             ("2 mm elements, line load", line, 1e-6, False, "C1"),
             ("2 mm elements, 2 N Hertz contact", line, 2.0, False, "C3")]  # fmt: skip
    columns = {"case": [], "offset_mm": [], "model_bias_um": [], "closed_form_um": []}
    with style():
        fig, ax = plt.subplots(figsize=(8.6, 4.6))
        for label, model, force, point, color in cases:
            frames = tactile.render_frame(x0, 0.0, force, noise=False, model=model, array=wide)
            bias = tactile.locate_centroid(frames, model=model, array=wide).arc_mm - x0
            closed = tactile.centroid_bias_closed_form(xs, force, point_sampling=point)
            amp = np.abs(closed).max() * 1e3
            ax.plot(xs, closed * 1e3, color=color, label=f"closed form, {label} "
                    f"(amplitude {amp:.2f} µm)")  # fmt: skip
            ax.plot(x0, bias * 1e3, "o", color=color, ms=4, mfc="none", label=f"model, {label}")
            columns["case"] += [label] * x0.size
            columns["offset_mm"] += list(x0)
            columns["model_bias_um"] += list(bias * 1e3)
            columns["closed_form_um"] += list(
                tactile.centroid_bias_closed_form(x0, force, point_sampling=point) * 1e3)
        ax.axhline(0, color="0.5", lw=0.8)
        ax.set_xlabel("contact offset from an element centre $x_0$ (mm)")
        ax.set_ylabel("plain-centroid bias (µm)")
        ax.set_title("Sec. 4.2: centroid bias on an infinite array (z = 2.4 mm, p = 2 mm)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    parameters = {"rows": 201, "z_mm": 2.4, "pitch_mm": 2.0, "noise": False}
    return _finish(fig, "sec42_tactile_bias", save, figures_dir, data_dir, columns, parameters)


def figure_tactile_position(n_noisy: int = 300, seed: int = 0, *, save: bool = True,
                            figures_dir=FIGURES_DIR, data_dir=DATA_DIR):  # fmt: skip
    """Sec. 4.2: localisation error per scheme vs true position, across and past the array.

    Solid: noiseless error (sub-pitch bias and edge effects); dashed: RMS with read-out noise
    over ``n_noisy`` frames per position. Left: arc sweep (axial 0.3 mm); right: axial sweep
    (arc 0.3 mm), 2 N.
    """
    from .. import tactile
    from ..params import TACTILE_MODEL

    force = TACTILE_MODEL.nominal_force
    pos = np.linspace(-9.0, 9.0, 145)
    gen = np.random.default_rng(seed)
    columns = {"sweep": [], "scheme": [], "position_mm": [], "noiseless_error_mm": [],
               "noisy_rms_mm": []}  # fmt: skip
    with style():
        fig, axes = plt.subplots(2, 2, figsize=(12.0, 7.4), sharex=True, sharey="row")
        for col, sweep in enumerate(("arc", "axial")):
            arc, axial = (pos, 0.3) if sweep == "arc" else (0.3, pos)
            ideal = tactile.render_frame(arc, axial, force, noise=False)
            rep = np.repeat(pos, n_noisy)
            noisy = tactile.render_frame(*((rep, 0.3) if sweep == "arc" else (0.3, rep)), force,
                                         rng=gen)  # fmt: skip
            for label, scheme, kw in _tactile_variants():
                e0 = getattr(tactile.locate(ideal, scheme, **kw), f"{sweep}_mm") - pos
                en = getattr(tactile.locate(noisy, scheme, **kw), f"{sweep}_mm") - rep
                rms = np.sqrt(np.nanmean(en.reshape(pos.size, n_noisy) ** 2, axis=1))
                color, ls = _SCHEME_STYLE[label]
                faint = {"alpha": 0.45, "lw": 1.0} if label == "peak" else {}
                axes[0, col].plot(pos, e0, color=color, ls=ls, label=TACTILE_LABELS[label],
                                  **faint)  # fmt: skip
                axes[1, col].plot(pos, rms, color=color, ls=ls, **faint)
                for key, val in (("position_mm", pos), ("noiseless_error_mm", e0),
                                 ("noisy_rms_mm", rms)):  # fmt: skip
                    columns[key] += list(val)
                columns["sweep"] += [sweep] * pos.size
                columns["scheme"] += [label] * pos.size
            half = 6.0 if sweep == "arc" else 2.0  # the ranges of random_contacts
            for ax in axes[:, col]:
                ax.axvspan(-8, 8, color="0.93", zorder=0)
                ax.axvline(-half, color="0.6", lw=0.8, ls=":")
                ax.axvline(half, color="0.6", lw=0.8, ls=":")
            axes[1, col].set_xlabel(f"true {sweep} position (mm); shaded: the array (±8 mm)")
            axes[0, col].set_title(f"{sweep} sweep" + (" (10 mm line contact along the axis)"
                                                       if sweep == "axial" else ""))  # fmt: skip
        axes[0, 0].set_ylim(-1.1, 1.1)
        axes[1, 0].set_ylim(0, 1.1)
        axes[0, 0].set_ylabel("noiseless error, estimate − truth (mm)")
        axes[1, 0].set_ylabel(f"RMS error with noise (mm), {n_noisy} frames")
        axes[0, 1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
        fig.suptitle(f"Sec. 4.2: localisation error vs contact position, {force:g} N "
                     "(dotted: the scheme table's ranges, arc ±6, axial ±2 mm)")  # fmt: skip
    parameters = {"force_n": force, "n_noisy": n_noisy, "seed": seed}
    return _finish(fig, "sec42_tactile_error_position", save, figures_dir, data_dir, columns,
                   parameters)  # fmt: skip


def figure_tactile_sweeps(n: int = 3000, seed: int = 0, *, save: bool = True,
                          figures_dir=FIGURES_DIR, data_dir=DATA_DIR):  # fmt: skip
    """Sec. 4.2: noisy RMS arc error per scheme vs threshold, grasp force and noise level.

    Contacts uniform over arc +-6 mm, axial +-2 mm (:func:`tactstiff.tactile.random_contacts`);
    nominal 2 N, 1 count rms noise unless swept.
    """
    from dataclasses import replace

    from .. import tactile
    from ..params import TACTILE_MODEL

    arc, axial, _ = tactile.random_contacts(n, seed)
    columns = {"sweep": [], "x": [], "scheme": [], "rms_arc_mm": []}

    def record(sweep, x, label, values):
        columns["sweep"] += [sweep] * len(x)
        columns["x"] += list(x)
        columns["scheme"] += [label] * len(x)
        columns["rms_arc_mm"] += list(values)

    def rms(est):
        return float(np.sqrt(np.nanmean((est.arc_mm - arc) ** 2)))

    with style():
        fig, axes = plt.subplots(1, 3, figsize=(14.0, 4.4), sharey=True)
        noisy = tactile.render_frame(arc, axial, TACTILE_MODEL.nominal_force, rng=seed + 1)
        thr = np.linspace(0.0, 0.9, 37)
        for subtract, label in ((True, "thresholded_centroid"),
                                (False, "thresholded_centroid_unsubtracted")):  # fmt: skip
            vals = [rms(tactile.locate_thresholded_centroid(noisy, t, subtract=subtract))
                    for t in thr]  # fmt: skip
            color, ls = _SCHEME_STYLE[label]
            axes[0].plot(thr, vals, color=color, ls=ls, label=TACTILE_LABELS[label].split(",")[0]
                         + (", subtracted" if subtract else ", not subtracted"))  # fmt: skip
            record("threshold", thr, label, vals)
        axes[0].axvline(TACTILE_MODEL.threshold, color="0.5", lw=1, ls=":",
                        label=f"default {TACTILE_MODEL.threshold:g}")  # fmt: skip
        axes[0].set_xlabel("threshold (fraction of the peak element)")
        axes[0].legend(loc="upper center", fontsize=8)
        forces = np.geomspace(0.6, 10.0, 14)
        frames_f = [tactile.render_frame(arc, axial, f, rng=seed + 2) for f in forces]
        levels = np.array([0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0])
        frames_n = []
        for level in levels:
            model = replace(TACTILE_MODEL, noise_counts=float(level))
            frames_n.append((model, tactile.render_frame(arc, axial, model.nominal_force,
                                                         rng=seed + 3, model=model)))  # fmt: skip
        for label, scheme, kw in _tactile_variants():
            color, ls = _SCHEME_STYLE[label]
            vf = [rms(tactile.locate(fr, scheme, **kw)) for fr in frames_f]
            vn = [rms(tactile.locate(fr, scheme, model=m, **kw)) for m, fr in frames_n]
            axes[1].plot(forces, vf, color=color, ls=ls, marker=".", label=TACTILE_LABELS[label])
            axes[2].plot(levels, vn, color=color, ls=ls, marker=".")
            record("force_n", forces, label, vf)
            record("noise_counts", levels, label, vn)
        b = [tactile.hertz_half_width_mm(f) for f in (forces[0], forces[-1])]
        axes[1].set_xscale("log")
        axes[1].set_xlabel(f"contact force (N); Hertz 2b = {2 * b[0]:.1f}–{2 * b[1]:.1f} mm")
        axes[1].legend(loc="upper left", bbox_to_anchor=(0.0, -0.17), ncol=2, fontsize=8)
        axes[2].set_xlabel("read-out noise (ADC counts rms; 1 count ≈ 4.3 mN)")
        axes[0].set_ylabel("RMS arc error (mm), with noise")
        axes[0].set_ylim(0, 0.7)
        for ax, title in zip(axes, ("vs threshold", "vs grasp force", "vs noise level"),
                             strict=True):  # fmt: skip
            ax.set_title(title)
        fig.suptitle(f"Sec. 4.2: RMS arc localisation error over {n} contacts across the array")
    parameters = {"n": n, "seed": seed, "arc_half_range_mm": 6.0, "axial_half_range_mm": 2.0}
    return _finish(fig, "sec42_tactile_error_sweeps", save, figures_dir, data_dir, columns,
                   parameters)  # fmt: skip


def figure_tactile_schemes(n: int = 4000, seed: int = 0, *, save: bool = True,
                           figures_dir=FIGURES_DIR, data_dir=DATA_DIR):  # fmt: skip
    """Sec. 4.2: scheme comparison, RMS and worst arc and tilt error, with and without noise.

    The data file ``sec42_tactile_schemes.csv`` is the table of
    :func:`tactstiff.tactile.scheme_comparison` (contacts over arc +-6 mm, axial +-2 mm;
    tilt from both fingers over +-10 deg).
    """
    from matplotlib.patches import Patch

    from .. import tactile
    from ..params import FINGERTIP, MM

    table = tactile.scheme_comparison(n, seed)
    labels = [lab for lab, _, _ in tactile.COMPARED]
    noise = np.array(table["noise"])
    k = np.arange(len(labels))
    with style():
        fig, axes = plt.subplots(1, 2, figsize=(12.0, 4.8), gridspec_kw={"wspace": 0.3})
        short = {"centroid": "centroid", "thresholded_centroid": "thresholded\ncentroid\n(paper)",
                 "thresholded_centroid_unsubtracted": "thresholded,\nnot\nsubtracted",
                 "peak": "peak", "fit": "parabolic\nfit"}  # fmt: skip
        for ax, (rms_key, worst_key) in zip(
                axes, (("rms_arc_mm", "worst_arc_mm"), ("rms_tilt_deg", "worst_tilt_deg")),
                strict=True):  # fmt: skip
            for j, (noisy, hatch) in enumerate(((False, ""), (True, "//"))):
                sel = noise == noisy
                rms = np.array(table[rms_key])[sel]
                worst = np.array(table[worst_key])[sel]
                colors = [_SCHEME_STYLE[lab][0] for lab in labels]
                x = k + (j - 0.5) * 0.38
                ax.bar(x, worst, 0.36, color=colors, alpha=0.3, hatch=hatch, ec="k", lw=0.5)
                ax.bar(x, rms, 0.36, color=colors, hatch=hatch, ec="k", lw=0.5)
                for xi, r in zip(x, rms, strict=True):
                    ax.text(xi, r, f"{r:.2f}", ha="center", va="bottom", fontsize=7)
            ax.set_xticks(k)
            ax.set_xticklabels([short[lab] for lab in labels], fontsize=8)
            ax.set_yscale("log")
            ax.yaxis.set_major_formatter(mpl.ticker.FormatStrFormatter("%g"))
            ax.yaxis.set_minor_formatter(mpl.ticker.NullFormatter())
            lims = ax.get_ylim()
            ax.set_yticks([0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5])
            ax.set_ylim(lims)
            ax.grid(axis="x", visible=False)
        axes[0].set_ylabel("arc error (mm): solid RMS, pale worst")
        axes[1].set_ylabel("tilt ξ error from two fingers (deg): solid RMS, pale worst")
        allow = _chamfer_tilt_allowance_deg()
        axes[1].axhline(allow, color="k", ls="--", lw=1,
                        label=f"{allow:.2f}° chamfer tilt allowance (Sec. 5.2)")  # fmt: skip
        axes[0].axhline(np.radians(allow) * FINGERTIP.sensor_radius / MM, color="k", ls="--",
                        lw=1, label=f"{allow:.2f}° as arc on the sensing layer")  # fmt: skip
        for ax in axes:
            handles, _ = ax.get_legend_handles_labels()
            handles += [Patch(fc="w", ec="k", label="noiseless"),
                        Patch(fc="w", ec="k", hatch="//", label="with read-out noise")]
            ax.legend(handles=handles, loc="upper left", fontsize=8)
        axes[0].set_title(f"contact localisation, {n} contacts across the array")
        axes[1].set_title(f"orientation from touch, {n} grasps, |ξ| ≤ 10°")
        fig.suptitle("Sec. 4.2: localisation schemes compared (2 N, 8 x 8 array, z = 2.4 mm)")
    parameters = {"n": n, "seed": seed, "arc_half_range_mm": 6.0, "axial_half_range_mm": 2.0,
                  "tilt_half_range_deg": 10.0}  # fmt: skip
    return _finish(fig, "sec42_tactile_schemes", save, figures_dir, data_dir, table, parameters)
