"""Sec. 3.2 figures: the stiffness error matrix E, its coupling, the serial finger."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .. import stiffness
from ..io import DATA_DIR, FIGURES_DIR
from ..params import FINGER_LINKAGE, STIFFNESS_EXAMPLE
from .common import _finish, style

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
