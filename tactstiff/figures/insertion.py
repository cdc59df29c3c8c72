"""Sec. 5.2 figures: tip error vs tilt with the budgets, and the success rate."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..io import DATA_DIR, FIGURES_DIR
from ..params import PAPER
from .common import _finish, style


def figure_tip_error(
    *,
    save: bool = True,
    figures_dir=FIGURES_DIR,
    data_dir=DATA_DIR,
):
    """Sec. 5.2: tip lateral error vs orientation error, the chamfer band and the budgets.

    Draws ``L sin(theta)`` (Sec. 5.2) with the chamfer allowance ``w + (D - d)/2``, the paper's
    6 deg / 4.7 mm point, the entry limit ``theta_m`` and Whitney's wedging tilt, and the total
    (worst-case) of each budget case of :func:`tactstiff.budget.insertion_budget`. With
    ``save`` it also writes ``data/insertion_budget.csv|md``.
    """
    from .. import budget, insertion
    from ..params import INSERTION, PEG

    tilt = np.geomspace(0.02, 30.0, 400)
    tip = insertion.tip_lateral_error(tilt, INSERTION.lever_arm)
    allowance = insertion.chamfer_allowance(PEG.chamfer, PEG.diameter, PEG.clearance)
    theta_m = insertion.max_entry_tilt(PEG.diameter, PEG.clearance)
    theta_w = insertion.wedging_tilt(PEG.diameter, PEG.clearance, INSERTION.slot_friction)
    rows = budget.insertion_budget()
    totals = budget.budget_totals(rows)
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
        budget.write_budget(rows, data_dir)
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
    (:func:`tactstiff.budget.success_rate`).
    """
    from .. import budget

    mu = np.linspace(0.01, 2.0, 34)
    ratio = np.geomspace(0.2, 10.0, 30)
    mu_paper = budget.paper_finger_friction()
    cases = [("no tactile", {"tactile": False}, "C3"),
             ("tactile 25 Hz", {"tactile": True, "scan_rate": 25.0}, "C0"),
             ("tactile 200 Hz", {"tactile": True, "scan_rate": 200.0}, "C2")]
    columns = {"sweep": [], "x": [], "case": [], "probability": [], "low": [], "high": []}
    with style():
        fig, axes = plt.subplots(1, 2, figsize=(10.5, 4.4), sharey=True)
        for ax, sweep, x in ((axes[0], "mu", mu), (axes[1], "d_over_rf", ratio)):
            for k, (label, kw, color) in enumerate(cases):
                args = {"mu": x} if sweep == "mu" else {"mu": mu_paper, "d_over_rf": x}
                r = budget.success_rate(**args, **kw, trials=trials, seed=k)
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
            exact = budget.no_tactile_success_exact(
                **({"mu": x} if sweep == "mu" else {"mu": mu_paper, "d_over_rf": x}),
                setup=budget.without_positioning_error())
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
                  "model": "analytic chain, tactstiff.budget.success_rate"}
    return _finish(fig, "sec52_insertion_success", save, figures_dir, data_dir, columns,
                   parameters)


def peg_ratio() -> float:
    """The paper's handle width over tip radius, d/r_f (2 cm / 15.7 mm, Sec. 4.1-4.2)."""
    from ..params import FINGERTIP, PEG

    return PEG.handle_width / FINGERTIP.contact_radius
