"""One function per figure: each returns the matplotlib Figure and (by default) writes it.

Every figure function ``figureN(..., save=True)`` computes its data through the package,
draws it in the shared :data:`STYLE`, and when ``save`` is true writes
``figures/<stem>.png|svg`` and ``data/<stem>.csv`` (+ ``.json`` parameters) atomically.
``make figures`` calls :func:`make_all`; the notebooks call the same functions with
``save=False``.
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable
from pathlib import Path

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np

from . import friction, stiffness
from .io import DATA_DIR, FIGURES_DIR, save_figure, write_csv
from .params import FINGER_LINKAGE, PAPER, STIFFNESS_EXAMPLE

STYLE = {
    "figure.figsize": (6.4, 4.4),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.05,
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.fontsize": 8.5,
    "legend.frameon": False,
    "lines.linewidth": 1.6,
    "svg.hashsalt": "tactstiff",
    "svg.fonttype": "path",
}
"""Shared matplotlib rcParams for every tactstiff figure."""


@contextlib.contextmanager
def style():
    """Context manager applying :data:`STYLE`."""
    with mpl.rc_context(STYLE):
        yield


def _finish(fig, stem: str, save: bool, figures_dir, data_dir, columns, parameters):
    if save:
        with style():  # savefig.* and svg.hashsalt are read at save time
            save_figure(fig, stem, figures_dir)
        write_csv(Path(data_dir) / f"{stem}.csv", columns, parameters=parameters)
    return fig


# --- Section 2: friction-cone orientation limits ------------------------------------------

FIG2_RATIOS = (np.inf, 10.0, 5.0, 2.0, 1.0, 0.5, 0.2, 0.0)
"""Object-width to tip-radius ratios d/r_f drawn in Figure 2 (inf: point contact, 0: flat jaw)."""


def figure2(
    mu_max: float = 2.0,
    ratios=FIG2_RATIOS,
    *,
    save: bool = True,
    figures_dir=FIGURES_DIR,
    data_dir=DATA_DIR,
):
    """Figure 2: limiting object orientation vs friction coefficient, per d/r_f (eqs 1-2).

    Parameters
    ----------
    mu_max : float
        Upper end of the friction-coefficient axis.
    ratios : sequence of float
        Object-width to fingertip-radius ratios ``d / r_f``; ``inf`` is the point-contact
        limit ``atan(mu)``, ``0`` the flat parallel-jaw limit (zero).
    save : bool
        Write ``fig2_orientation_uncertainty.png|svg`` and its CSV.
    """
    mu = np.linspace(0.0, mu_max, 201)
    rows = {"d_over_rf": [], "mu": [], "limiting_orientation_deg": []}
    with style():
        fig, ax = plt.subplots(figsize=(8.6, 4.4))
        cmap = plt.get_cmap("viridis")
        finite = [r for r in ratios if np.isfinite(r) and r > 0]
        for ratio in ratios:
            if np.isinf(ratio):
                xi = friction.limiting_orientation(mu, np.inf, 1.0)
                label, kw = (
                    r"$d/r_f \to \infty$ (point contact, $\tan^{-1}\mu$)",
                    {
                        "color": "k",
                        "ls": "--",
                    },
                )
            elif ratio == 0:
                xi = friction.limiting_orientation(mu, 1e-12, 1.0)  # r_f >> d: flat jaws
                label, kw = r"$d/r_f \to 0$ (flat parallel jaws)", {"color": "0.5", "ls": ":"}
            else:
                xi = friction.limiting_orientation(mu, ratio, 1.0)
                shade = finite.index(ratio) / max(len(finite) - 1, 1)
                label, kw = rf"$d/r_f = {ratio:g}$", {"color": cmap(0.9 * shade)}
            ax.plot(mu, xi, label=label, **kw)
            rows["d_over_rf"] += [ratio] * mu.size
            rows["mu"] += list(mu)
            rows["limiting_orientation_deg"] += list(xi)
        lo, hi = PAPER.typical_band_deg
        typical = friction.limiting_orientation(PAPER.typical_mu, 1.0, 1.0)
        ax.errorbar(
            PAPER.typical_mu, (lo + hi) / 2, yerr=(hi - lo) / 2, fmt="none", ecolor="C3",
            capsize=4, lw=2, label="paper, Sec. 2: $r_f \\approx d$, $\\mu \\approx 1$: 15–20°",
        )  # fmt: skip
        ax.plot(PAPER.typical_mu, typical, "o", color="C3", ms=5,
                label=f"$r_f = d$, $\\mu = 1$: {typical:.1f}°")  # fmt: skip
        ax.set_xlim(0, mu_max)
        ax.set_ylim(0, None)
        ax.set_xlabel(r"friction coefficient $\mu$")
        ax.set_ylabel(r"limiting object orientation $\xi_{max}$ (deg)")
        ax.set_title("Figure 2: orientation uncertainty from friction")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    parameters = {"mu_max": mu_max, "ratios": [str(r) for r in ratios], "equation": "eqs 1-2"}
    return _finish(fig, "fig2_orientation_uncertainty", save, figures_dir, data_dir, rows,
                   parameters)  # fmt: skip


# --- Section 3: grasp kinematics and the stiffness error matrix (issue 3) -----------------

_E_ROWS = ("fx", "fy", r"\tau", "fz")
_E_COLS = ("x", "y", r"\theta", "1")


def _entry(i: int, j: int) -> str:
    """Mathtext label of entry (i, j) of E: row = wrench component, column = displacement."""
    return "$E_{" + _E_ROWS[i] + "," + _E_COLS[j] + "}$"


def figure_stiffness_error_entries(
    tilt_max_deg: float = 20.0, *, save: bool = True, figures_dir=FIGURES_DIR, data_dir=DATA_DIR
):
    """Sec. 3.2: entries of E vs actual tilt, paper geometry, both conventions (eq 11).

    Parameters
    ----------
    tilt_max_deg : float
        Largest actual tilt; the controller assumes 0 (no tactile sensing).
    save : bool
        Write ``sec3_stiffness_error_entries.png|svg`` and its CSV.
    """
    ex = STIFFNESS_EXAMPLE
    xi = np.linspace(0.0, tilt_max_deg, 201)
    E = {c: stiffness.stiffness_error(xi, ex.tip_radius, ex.width, convention=c)
         for c in stiffness.CONVENTIONS}  # fmt: skip
    printed = ex.printed_E
    panels = [
        ("dimensionless", [(2, 2), (3, 3), (3, 1)], 1.0, "E entry (–)", 1.0),
        ("torque per force", [(2, 0), (2, 1), (2, 3)], 1e3, "E entry (mm)", 10.0),
        ("force per torque", [(3, 2)], 1.0, "E entry (1/m)", 100.0),
    ]  # (title, entries, SI -> shown, label, printed cm -> shown)
    rows = {"tilt_deg": np.tile(xi, 2), "convention": np.repeat(stiffness.CONVENTIONS, xi.size)}
    for i in range(4):
        for j in range(4):
            rows[f"E{i}{j}_SI"] = np.concatenate([E[c][:, i, j] for c in stiffness.CONVENTIONS])
    with style():
        fig, axes = plt.subplots(1, 3, figsize=(12.5, 4.2), layout="constrained")
        for ax, (title, entries, scale, ylabel, pscale) in zip(axes, panels, strict=True):
            for k, (i, j) in enumerate(entries):
                color = f"C{k}"
                ax.plot(xi, E["rigid"][:, i, j] * scale, color=color,
                        label=f"{_entry(i, j)} rigid")  # fmt: skip
                ax.plot(xi, E["paper"][:, i, j] * scale, color=color, ls="--",
                        label=f"{_entry(i, j)} paper convention")  # fmt: skip
                ax.plot(ex.tilt_deg, printed[i, j] * pscale, "x", color="k", ms=7, mew=1.5,
                        label="printed in Sec. 3.2" if k == 0 else None)  # fmt: skip
            ax.set_title(title)
            ax.set_xlabel(r"actual tilt $\xi$ (deg), controller assumes 0")
            ax.set_ylabel(ylabel)
            ax.set_xlim(0, tilt_max_deg)
            ax.legend(loc="best")
        fig.suptitle(
            "Sec. 3.2: stiffness error matrix E vs object tilt "
            f"($r_f$ = {ex.tip_radius * 100:g} cm, $d$ = {ex.width * 100:g} cm, CC midway; "
            "rows $f_x$, $f_y$ are identity)"
        )
    parameters = {"tip_radius_m": ex.tip_radius, "width_m": ex.width, "equation": "eq 11",
                  "finger": "parallel", "units": "SI (m, 1/m)"}  # fmt: skip
    return _finish(fig, "sec3_stiffness_error_entries", save, figures_dir, data_dir, rows,
                   parameters)  # fmt: skip


COUPLING_RATIOS = (0.5, 1.0, 4.0 / 3.0, 2.0, 5.0)
"""Object-width to tip-radius ratios d/r_f of the coupling figure (4/3 is the Sec. 3.2 example)."""


def figure_stiffness_coupling(
    ratios=COUPLING_RATIOS,
    width: float = 0.02,
    tilt_max_deg: float = 20.0,
    translational_stiffness: float = 1000.0,
    rotational_stiffness: float = 1.0,
    *,
    save: bool = True,
    figures_dir=FIGURES_DIR,
    data_dir=DATA_DIR,
):
    """Sec. 3.2: parasitic torque and grasp-force change with a diagonal K_obj (eq 11).

    ``K_act = E K_obj`` with ``K_obj = diag(k_t, k_t, k_theta, .)``; the off-diagonal terms of
    ``K_act`` give the torque and grasp-force change per mm of translation and per degree of
    rotation of the object, for several ``d / r_f`` (``d`` fixed).

    Parameters
    ----------
    ratios : sequence of float
        ``d / r_f``.
    width : float
        Object width ``d``, m.
    tilt_max_deg : float
        Largest actual tilt (the controller assumes 0).
    translational_stiffness, rotational_stiffness : float
        ``k_t`` in N/m and ``k_theta`` in N m/rad.
    save : bool
        Write ``sec3_stiffness_coupling.png|svg`` and its CSV.
    """
    xi = np.linspace(0.0, tilt_max_deg, 161)
    kt, kr = translational_stiffness, rotational_stiffness
    per_deg = np.pi / 180
    # (row, col): (E entry, stiffness, displacement unit) -> shown in N mm or mN
    panels = {
        (0, 0): ((2, 0), kt * 1e-3, 1e3, "torque per mm of $x$ (N mm)"),
        (1, 0): ((3, 1), kt * 1e-3, 1e3, "grasp-force change per mm of $y$ (mN)"),
        (0, 1): ((2, 2), kr * per_deg, 1e3, r"torque error per degree of $\theta$ (N mm)"),
        (1, 1): ((3, 2), kr * per_deg, 1e3, r"grasp-force change per degree of $\theta$ (mN)"),
    }
    rows = {"d_over_rf": [], "convention": [], "tilt_deg": [], "dtau_dx_Nmm_per_mm": [],
            "dfz_dy_mN_per_mm": [], "dtau_err_dtheta_Nmm_per_deg": [],
            "dfz_dtheta_mN_per_deg": []}  # fmt: skip
    keys = list(rows)[3:]
    with style():
        fig, axes = plt.subplots(2, 2, figsize=(11.5, 7.4), layout="constrained", sharex=True)
        cmap = plt.get_cmap("viridis")
        for k, ratio in enumerate(ratios):
            color = cmap(0.9 * k / max(len(ratios) - 1, 1))
            for conv, ls in (("rigid", "-"), ("paper", "--")):
                E = stiffness.stiffness_error(xi, width / ratio, width, convention=conv)
                for key, ((r, c), ((i, j), stiff, shown, ylabel)) in zip(
                    keys, panels.items(), strict=True
                ):
                    y = (E[:, i, j] - (i == j)) * stiff * shown
                    ax = axes[r, c]
                    ax.plot(xi, y, color=color, ls=ls,
                            label=f"$d/r_f$ = {ratio:.3g}, {conv}")  # fmt: skip
                    ax.set_ylabel(ylabel)
                    rows[key] += list(y)
                rows["d_over_rf"] += [ratio] * xi.size
                rows["convention"] += [conv] * xi.size
                rows["tilt_deg"] += list(xi)
        for ax in axes[1]:
            ax.set_xlabel(r"actual tilt $\xi$ (deg), controller assumes 0")
        axes[0, 0].set_title("translation (rigid: none for a parallel finger)")
        axes[0, 1].set_title("rotation")
        axes[0, 1].legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0,
                          title="solid: rigid, dashed: paper")  # fmt: skip
        fig.suptitle(
            f"Sec. 3.2: coupling in $K_{{act}} = E K_{{obj}}$, diagonal $K_{{obj}}$ "
            f"($k_t$ = {kt / 1e3:g} N/mm, $k_\\theta$ = {kr:g} N m/rad, $d$ = {width * 1e3:g} mm)"
        )
    parameters = {"ratios": list(ratios), "width_m": width, "k_t_N_per_m": kt,
                  "k_theta_Nm_per_rad": kr, "equation": "eq 11", "finger": "parallel"}  # fmt: skip
    return _finish(fig, "sec3_stiffness_coupling", save, figures_dir, data_dir, rows, parameters)


def figure_serial_finger_coupling(
    tilt_max_deg: float = 20.0, *, save: bool = True, figures_dir=FIGURES_DIR, data_dir=DATA_DIR
):
    """Sec. 3.2: translational coupling of a serial 2R finger (rotating tip), rigid convention.

    The paper: "If the finger tips of this manipulator rotated during manipulation ... non-zero
    terms would also appear in the upper half of the E matrix". Top two rows of E minus the
    identity, paper geometry, links of :data:`~tactstiff.params.FINGER_LINKAGE`.

    Parameters
    ----------
    tilt_max_deg : float
        Largest actual tilt (the controller assumes 0).
    save : bool
        Write ``sec3_serial_finger_coupling.png|svg`` and its CSV.
    """
    ex = STIFFNESS_EXAMPLE
    xi = np.linspace(0.0, tilt_max_deg, 161)
    E = stiffness.stiffness_error(xi, ex.tip_radius, ex.width, finger="serial")
    Ep = stiffness.stiffness_error(xi, ex.tip_radius, ex.width, finger="parallel")
    rows = {"tilt_deg": xi}
    for i in range(2):
        for j in range(4):
            rows[f"serial_E{i}{j}_minus_I"] = E[:, i, j] - (i == j)
            rows[f"parallel_E{i}{j}_minus_I"] = Ep[:, i, j] - (i == j)
    with style():
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11.5, 4.3), layout="constrained")
        for k, (i, j) in enumerate([(0, 0), (0, 1), (0, 3), (1, 0), (1, 1), (1, 3)]):
            a1.plot(xi, (E[:, i, j] - (i == j)) * 100, color=f"C{k}",
                    label=_entry(i, j) + (" − 1" if i == j else ""))  # fmt: skip
        for k, (i, j) in enumerate([(0, 2), (1, 2)]):
            a2.plot(xi, E[:, i, j], color=f"C{k + 6}", label=_entry(i, j))
        for ax in (a1, a2):
            ax.axhline(0, color="k", lw=1, ls=":", label="parallel finger (exactly 0)")
            ax.set_xlabel(r"actual tilt $\xi$ (deg), controller assumes 0")
            ax.set_xlim(0, tilt_max_deg)
            ax.legend(loc="best")
        a1.set_ylabel("E entry − identity (%)")
        a1.set_title("force per force (rows $f_x$, $f_y$)")
        a2.set_ylabel("E entry (1/m): force per torque")
        a2.set_title(r"force per torque (column $\theta$)")
        L = FINGER_LINKAGE
        fig.suptitle(
            "Sec. 3.2: a serial 2R finger couples the translational forces "
            f"(links {L.proximal_length * 1e3:g} + {L.distal_length * 1e3:g} mm, "
            f"$r_f$ = {ex.tip_radius * 100:g} cm, $d$ = {ex.width * 100:g} cm)"
        )
    linkage = {k: getattr(L, k)
               for k in ("proximal_length", "distal_length", "base_x", "base_y", "elbow_out")}
    parameters = {"tip_radius_m": ex.tip_radius, "width_m": ex.width, "equation": "eq 11",
                  "convention": "rigid", "linkage": linkage}  # fmt: skip
    return _finish(fig, "sec3_serial_finger_coupling", save, figures_dir, data_dir, rows,
                   parameters)  # fmt: skip



# --- Section 4.2: tactile array sensor (issue 4) -------------------------------------------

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
    from . import tactile

    return [(label, scheme, kw) for label, scheme, kw in tactile.COMPARED]


def figure_tactile_geometry(*, save: bool = True, figures_dir=FIGURES_DIR, data_dir=DATA_DIR):
    """Sec. 4.2: the 8 x 8 array to scale on the covered fingertip, and unrolled with a contact.

    Left: cross-section in the grasp plane (core 12.7 mm, sensing layer at 13.3 mm, cover to
    15.7 mm) with a flat face tilted by 6.5 deg touching at contact angle 6.5 deg. Right: the
    array unrolled on the sensing layer with the Hertz footprint of a 2 N, 10 mm line contact.
    """
    from matplotlib.patches import Rectangle, Wedge

    from . import tactile
    from .params import FINGERTIP, MM, TACTILE_ARRAY, TACTILE_MODEL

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
    from . import tactile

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

    from . import tactile
    from .params import TACTILE_ARRAY, TACTILE_MODEL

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
    from . import tactile
    from .params import TACTILE_MODEL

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

    from . import tactile
    from .params import TACTILE_MODEL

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

    from . import tactile
    from .params import FINGERTIP, MM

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
        budget = 0.6
        axes[1].axhline(budget, color="k", ls="--", lw=1,
                        label="≈0.6° chamfer tilt allowance (Sec. 5.2, issue 6)")  # fmt: skip
        axes[0].axhline(np.radians(budget) * FINGERTIP.sensor_radius / MM, color="k", ls="--",
                        lw=1, label="0.6° as arc on the sensing layer")  # fmt: skip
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


# --- Section 5.1-5.2: grasp-lift-rotate simulation (issue 5) -------------------------------


def _grasp_columns(run, k, decimate=5, extra=None):
    """CSV columns of one trial of a simulation run (100 Hz)."""
    sl = slice(None, None, decimate)
    pts = run.contact_point_m[sl, :, :, k] * 1e3
    cols = {
        "time_s": run.time_s[sl],
        "desired_deg": run.desired_deg[sl, k],
        "calculated_deg": run.calculated_deg[sl, k],
        "actual_deg": run.actual_deg[sl, k],
        "grasp_force_n": run.grasp_force_n[sl, k],
        "contact1_x_mm": pts[:, 0, 0], "contact1_y_mm": pts[:, 0, 1],
        "contact2_x_mm": pts[:, 1, 0], "contact2_y_mm": pts[:, 1, 1],
    }  # fmt: skip
    cols.update(extra or {})
    return cols


def _grasp_axes(run, k, title, events):
    """Orientation traces (top) and grasp force (bottom) of trial ``k``, with event marks."""
    fig, (ax, axf) = plt.subplots(2, 1, figsize=(8.6, 5.6), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1]})  # fmt: skip
    t = run.time_s
    ax.plot(t, run.desired_deg[:, k], "k--", lw=1.3, label="desired")
    ax.plot(t, run.calculated_deg[:, k], color="C0", label="controller's calculated")
    ax.plot(t, run.actual_deg[:, k], color="C1", lw=2.0, label="actual (simulated tracker)")
    for label, (te, ye) in events.items():
        ax.annotate(label, (te, ye), xytext=(0, 14), textcoords="offset points", ha="center",
                    fontsize=9, fontweight="bold",
                    arrowprops={"arrowstyle": "-", "color": "0.4", "lw": 0.8})  # fmt: skip
    ax.set_ylabel("peg orientation from vertical (deg)")
    ax.set_title(title)
    axf.plot(t, run.grasp_force_n[:, k], color="C2")
    axf.set_ylabel("grasp force (N)")
    axf.set_xlabel("time (s)")
    axf.set_xlim(t[0], t[-1])
    return fig, ax


def _simulation_parameters(run):
    from dataclasses import asdict

    from .params import SIMULATION

    tr = run.trials
    return {"model": asdict(SIMULATION), "sensing": tr.sensing.tolist(), "mu": tr.mu.tolist(),
            "k_theta": tr.k_theta.tolist(), "tactile_rate": tr.tactile_rate.tolist(),
            "seed": tr.seed.tolist(), "offset_m": tr.offset.tolist()}  # fmt: skip


def _events(run, k, model, kind):
    t0 = run.t_grasp_s[k]
    act = run.actual_deg[:, k]
    first = run.time_s[np.argmax(np.abs(act) > 0.5)]
    t_lift = t0 + model.settle_time + model.lift_time
    t_rot = t_lift + 0.25 + model.rotation_time * 0.5
    i = run.at
    if kind == "fig5":
        return {"(1)": (first + 0.2, act[i(first + 0.2)]), "(2)": (t_lift, act[i(t_lift)]),
                "(3)": (t_rot, act[i(t_rot)])}  # fmt: skip
    return {"(1,2)": (first + 0.2, act[i(first + 0.2)]),
            "(3)": (t0 + model.settle_time + 0.5, act[i(t0 + model.settle_time + 0.5)])}


def figure5(*, save: bool = True, figures_dir=FIGURES_DIR, data_dir=DATA_DIR):
    """Figure 5: peg orientation during grasp-lift-rotate without tactile sensing (Sec. 5.1).

    Desired, calculated (the rolling model started at phi = 0) and actual orientation from
    :func:`tactstiff.simulation.paper_runs`; the thin line repeats the run with four times
    the rotational stiffness, which leaves the error in place. Events: (1) finger 1 tips the
    peg, (2) after lifting, actual and calculated differ, (3) the error persists.
    """
    from . import simulation
    from .params import SIMULATION

    run = simulation.paper_runs()
    summary = simulation.summarize(run, 0)
    with style():
        fig, ax = _grasp_axes(run, 0, "Figure 5: grasp-lift-rotate without tactile sensing "
                              "(simulated)", _events(run, 0, SIMULATION, "fig5"))  # fmt: skip
        ax.plot(run.time_s, run.actual_deg[:, 1], color="C1", lw=0.9, ls=":",
                label=f"actual, rotational stiffness x4 ({run.trials.k_theta[1]:g} N m/rad)")
        ax.text(0.99, 0.03, f"settled {summary.settled_tilt_deg:.1f}°, after lift "
                f"{summary.lifted_tilt_deg:.1f}°; mean error in rotation "
                f"{summary.persistent_error_deg:.1f}°", transform=ax.transAxes, ha="right",
                fontsize=8.5)  # fmt: skip
        ax.legend(loc="upper right")
    columns = _grasp_columns(run, 0, extra={"actual_deg_4x_gain": run.actual_deg[::5, 1]})
    return _finish(fig, "fig5_grasp_no_tactile", save, figures_dir, data_dir, columns,
                   _simulation_parameters(run))  # fmt: skip


def figure6(*, save: bool = True, figures_dir=FIGURES_DIR, data_dir=DATA_DIR):
    """Figure 6: the same task with tactile sensing (Sec. 5.1): the filtered 25 Hz
    thresholded centroid (scheme a) gives the controller the contact locations, so it holds
    the sensed grasp orientation while the grasp force rises and then rolls the peg upright
    before the rotation. Events: (1,2) the peg is tipped, (3) the tilt is compensated.
    """
    from . import simulation
    from .params import SIMULATION

    run = simulation.paper_runs()
    summary = simulation.summarize(run, 2)
    with style():
        fig, ax = _grasp_axes(run, 2, "Figure 6: grasp-lift-rotate with tactile sensing "
                              "(simulated)", _events(run, 2, SIMULATION, "fig6"))  # fmt: skip
        ax.text(0.99, 0.03, f"rotational stiffness {run.trials.k_theta[2]:g} N m/rad; "
                f"residual {summary.residual_error_deg:+.2f}°, tracking RMS "
                f"{summary.tracking_rms_deg:.2f}°", transform=ax.transAxes, ha="right",
                fontsize=8.5)  # fmt: skip
        ax.legend(loc="upper right")
    return _finish(fig, "fig6_grasp_tactile", save, figures_dir, data_dir,
                   _grasp_columns(run, 2), _simulation_parameters(run))  # fmt: skip


def figure_stiffness_vs_rate(*, save: bool = True, figures_dir=FIGURES_DIR, data_dir=DATA_DIR):
    """Sec. 5.2: largest stable rotational stiffness vs tactile update rate, per scheme.

    Markers: batched simulation with bisection on the gain
    (:func:`tactstiff.simulation.paper_stiffness_limits`); lines: the one-axis sampled-data
    model's characteristic roots (:func:`tactstiff.simulation.sampled_data_limit`), and the
    damper-dominated bound for scheme (a).
    """
    from .simulation import stability

    limits = stability.paper_stiffness_limits()
    rates = np.array([10.0, 12.5, 20.0, 25.0, 50.0, 62.5, 100.0, 125.0, 200.0, 250.0])
    inertia, damping = stability.axis_parameters()
    labels = {"tactile_filtered": "(a) filtered centroid",
              "tactile_interpolated": "(b) samples + rolling model",
              "model": "(c) rolling model only"}  # fmt: skip
    analytic = {s: np.array([stability.sampled_data_limit(s, r) for r in limits.rates])
                for s in limits.schemes}  # fmt: skip
    with style():
        fig, ax = plt.subplots(figsize=(7.6, 4.6))
        for i, scheme in enumerate(limits.schemes):
            ax.plot(limits.rates, limits.k_max[i], "o-", color=f"C{i}", ms=6,
                    label=f"{labels[scheme]}: simulation")  # fmt: skip
        curve_a = [stability.sampled_data_limit("tactile_filtered", r) for r in rates]
        ax.plot(rates, curve_a, "--", color="C0", lw=1.2,
                label="(a) one-axis sampled-data model (roots)")  # fmt: skip
        ax.plot(rates, stability.damper_dominated_bound(damping, 1 / rates), ":", color="C0",
                label=r"(a) damper bound $(2b/T)\sin(\pi/6)$, 1 frame delay")  # fmt: skip
        ax.axhline(stability.sampled_data_limit("model", 25.0), color="C2", ls="--", lw=1.2,
                   label="(b), (c) one-axis model: servo (500 Hz) limit")  # fmt: skip
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("tactile update rate (Hz)")
        ax.set_ylabel("largest stable rotational stiffness (N m/rad)")
        ax.set_title("Sec. 5.2: slow tactile updates limit the object stiffness")
        ax.legend(loc="lower right", fontsize=7.5)
    columns = {"scheme": [], "rate_hz": [], "k_max_sim": [], "k_unstable_sim": [],
               "k_max_sampled_data": []}  # fmt: skip
    for i, scheme in enumerate(limits.schemes):
        for j, rate in enumerate(limits.rates):
            columns["scheme"].append(scheme)
            columns["rate_hz"].append(rate)
            columns["k_max_sim"].append(limits.k_max[i, j])
            columns["k_unstable_sim"].append(limits.bracket[i, j])
            columns["k_max_sampled_data"].append(analytic[scheme][j])
    parameters = {"inertia_kg_m2": inertia, "damping_n_m_s": damping,
                  "criterion": "2 deg step; stable if no divergence, |error| <= 5 deg, "
                               "peak-to-peak error < 0.5 deg over the last 0.4 s of 2.5 s"}
    return _finish(fig, "sec52_stiffness_vs_rate", save, figures_dir, data_dir, columns,
                   parameters)  # fmt: skip


# --- Section 5.2: peg insertion budget (issue 6) -------------------------------------------


def figure_tip_error(
    *,
    save: bool = True,
    figures_dir=FIGURES_DIR,
    data_dir=DATA_DIR,
):
    """Sec. 5.2: tip lateral error vs orientation error, the chamfer band and the budgets.

    Draws ``L sin(theta)`` (Sec. 5.2) with the chamfer allowance ``w + (D - d)/2``, the paper's
    6 deg / 4.7 mm point, the entry limit ``theta_m`` and Whitney's wedging tilt, and the total
    (worst-case) of each budget case of :func:`tactstiff.insertion.insertion_budget`. With
    ``save`` it also writes ``data/insertion_budget.csv|md``.
    """
    from . import insertion
    from .params import INSERTION, PEG

    tilt = np.geomspace(0.02, 30.0, 400)
    tip = insertion.tip_lateral_error(tilt, INSERTION.lever_arm)
    allowance = insertion.chamfer_allowance(PEG.chamfer, PEG.diameter, PEG.clearance)
    theta_m = insertion.max_entry_tilt(PEG.diameter, PEG.clearance)
    theta_w = insertion.wedging_tilt(PEG.diameter, PEG.clearance, INSERTION.slot_friction)
    rows = insertion.insertion_budget()
    totals = insertion.budget_totals(rows)
    mm = 1e3
    with style():
        fig, ax = plt.subplots(figsize=(8.6, 4.8))
        ax.axhspan(1e-3, allowance * mm, color="C2", alpha=0.15,
                   label=f"crosses the chamfer: tip error < w + (D-d)/2 = {allowance * mm:.3f} mm")
        lever = INSERTION.lever_arm * mm
        ax.loglog(tilt, tip * mm, "k", label=f"$L \\sin\\theta$, L = {lever:.1f} mm (inferred)")
        ax.loglog(tilt, (tip + INSERTION.positioning_error) * mm, "k:", lw=1.2,
                  label=f"+ {INSERTION.positioning_error * mm:g} mm finger positioning error")
        ax.axvline(theta_m, color="C3", ls="--", lw=1.2,
                   label=f"entry limit $\\theta_m$ = acos(d/D) = {theta_m:.2f}°")
        ax.axvline(theta_w, color="C1", ls="-.", lw=1.2,
                   label=f"wedging possible above c/μ ≈ {theta_w:.2f}° "
                         f"(μ = {INSERTION.slot_friction:g})")
        ax.plot(PAPER.insertion_tilt_deg, PAPER.insertion_tip_error * mm, "*", ms=14, color="C3",
                mec="k", label="paper, Sec. 5.2: 6° → 4.7 mm")
        markers = ("o", "s", "^", "v")
        for (case, row), marker in zip(totals.items(), markers, strict=False):
            ax.plot(row["tilt_deg"], row["tip_error_mm"], marker, ms=8, mec="k",
                    label=f"{case}: {row['tilt_deg']:.2f}°, {row['tip_error_mm']:.2f} mm "
                          f"(chamfer {row['chamfer']})")
        ax.set_xlim(tilt[0], tilt[-1])
        ax.set_ylim(0.01, 30)
        ax.set_xlabel(r"peg orientation error $\theta$ (deg)")
        ax.set_ylabel("lateral tip error (mm)")
        ax.set_title("Sec. 5.2: tip error vs orientation error, and the budgets (worst case)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    if save:
        insertion.write_budget(rows, data_dir)
    columns = {"tilt_deg": tilt, "tip_error_mm": tip * mm}
    parameters = {"lever_arm_m": INSERTION.lever_arm, "allowance_m": allowance,
                  "theta_m_deg": theta_m, "wedging_tilt_deg": theta_w, "equation": "Sec. 5.2"}
    return _finish(fig, "sec52_tip_error", save, figures_dir, data_dir, columns, parameters)


def figure_insertion_success(
    trials: int = 100_000,
    *,
    save: bool = True,
    figures_dir=FIGURES_DIR,
    data_dir=DATA_DIR,
):
    """Sec. 5.2: Monte Carlo probability of a failed insertion, ``1 - P(success)``, 95 % bands.

    Failure rather than success is drawn, on a log axis, so that the tactile cases (success
    above 99 %) stay distinguishable. Left: against the finger friction coefficient at the
    paper's d/r_f = 20/15.7; right: against d/r_f at the friction that gives the paper's
    10 deg bound; without tactile sensing (with the closed form) and with it at 25 and 200 Hz
    (:func:`tactstiff.insertion.success_rate`).
    """
    from . import insertion

    mu = np.linspace(0.01, 2.0, 34)
    ratio = np.geomspace(0.2, 10.0, 30)
    mu_paper = insertion.paper_finger_friction()
    cases = [("no tactile", {"tactile": False}, "C3"),
             ("tactile 25 Hz", {"tactile": True, "scan_rate": 25.0}, "C0"),
             ("tactile 200 Hz", {"tactile": True, "scan_rate": 200.0}, "C2")]
    columns = {"sweep": [], "x": [], "case": [], "probability": [], "low": [], "high": []}
    with style():
        fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.4), sharey=True)
        for ax, sweep, x in ((axes[0], "mu", mu), (axes[1], "d_over_rf", ratio)):
            for k, (label, kw, color) in enumerate(cases):
                args = {"mu": x} if sweep == "mu" else {"mu": mu_paper, "d_over_rf": x}
                r = insertion.success_rate(**args, **kw, trials=trials, seed=k)
                floor = 0.5 / trials  # zero failures drawn at half a count
                ax.fill_between(x, np.maximum(1 - r.high, floor), 1 - r.low, color=color,
                                alpha=0.25, lw=0)
                ax.plot(x, np.maximum(1 - r.probability, floor), color=color,
                        label=f"{label} (Monte Carlo, {trials:.0e} grasps)")
                for key, val in (("x", x), ("probability", r.probability), ("low", r.low),
                                 ("high", r.high)):
                    columns[key] += list(val)
                columns["sweep"] += [sweep] * x.size
                columns["case"] += [label] * x.size
            exact = insertion.no_tactile_success_exact(
                **({"mu": x} if sweep == "mu" else {"mu": mu_paper, "d_over_rf": x}),
                setup=insertion.without_positioning_error())
            ax.plot(x, 1 - exact, "k--", lw=1,
                    label="no tactile, closed form (no positioning error)")
            ax.set_yscale("log")
        axes[0].axvline(mu_paper, color="0.4", lw=1, ls=":")
        axes[0].annotate(f"μ = {mu_paper:.3f}\n(10° bound)", (mu_paper, 0.02), xytext=(5, 0),
                         textcoords="offset points", fontsize=8.5)
        axes[0].set_xlabel(rf"finger-handle friction $\mu$ ($d/r_f$ = {peg_ratio():.2f})")
        axes[1].set_xscale("log")
        axes[1].axvline(peg_ratio(), color="0.4", lw=1, ls=":")
        axes[1].set_xlabel(rf"object width / tip radius $d/r_f$ ($\mu$ = {mu_paper:.3f})")
        axes[0].set_ylabel("probability of a failed insertion, 1 − P(success)")
        axes[0].set_ylim(0.3 / trials, 1.5)
        axes[1].legend(loc="center left", bbox_to_anchor=(1.02, 0.5), borderaxespad=0)
        fig.suptitle("Sec. 5.2: insertion failure rate from 10^5 sampled grasps per point, "
                     "95 % Wilson bands")
    parameters = {"trials": trials, "seeds": [0, 1, 2], "mu_paper": mu_paper,
                  "model": "analytic chain, tactstiff.insertion.success_rate"}
    return _finish(fig, "sec52_insertion_success", save, figures_dir, data_dir, columns,
                   parameters)


def peg_ratio() -> float:
    """The paper's handle width over tip radius, d/r_f (2 cm / 15.7 mm, Sec. 4.1-4.2)."""
    from .params import FINGERTIP, PEG

    return PEG.handle_width / FINGERTIP.contact_radius



# --- registry used by `make figures` --------------------------------------------------------

ALL_FIGURES: dict[str, Callable] = {
    "fig2": figure2,
    # Sec. 3 figures (issue 3)
    "sec3_entries": figure_stiffness_error_entries,
    "sec3_coupling": figure_stiffness_coupling,
    "sec3_serial": figure_serial_finger_coupling,
    # Sec. 4.2 figures (issue 4)
    "sec42_geometry": figure_tactile_geometry,
    "sec42_frames": figure_tactile_frames,
    "sec42_bias": figure_tactile_bias,
    "sec42_error_position": figure_tactile_position,
    "sec42_error_sweeps": figure_tactile_sweeps,
    "sec42_schemes": figure_tactile_schemes,
    # Sec. 5 figures (issue 5)
    "fig5": figure5,
    "fig6": figure6,
    "sec52_stiffness_vs_rate": figure_stiffness_vs_rate,
    # Sec. 5.2 insertion figures (issue 6)
    "sec52_tip_error": figure_tip_error,
    "sec52_insertion_success": figure_insertion_success,
}
"""Every figure of the toolkit, in paper order; :func:`make_all` regenerates them all."""


def make_all(figures_dir=FIGURES_DIR, data_dir=DATA_DIR, *, progress: bool = True) -> list[str]:
    """Regenerate every figure and data file; return the names done."""
    done = []
    for i, (name, func) in enumerate(ALL_FIGURES.items(), start=1):
        if progress:
            print(f"[{i}/{len(ALL_FIGURES)}] {name} ...", flush=True)
        fig = func(save=True, figures_dir=figures_dir, data_dir=data_dir)
        plt.close(fig)
        done.append(name)
    return done
