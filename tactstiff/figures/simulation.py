"""Sec. 5.1-5.2 figures: Figures 5 and 6, and stiffness vs tactile update rate."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..io import DATA_DIR, FIGURES_DIR
from .common import _finish, style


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

    from ..params import SIMULATION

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
    from .. import simulation
    from ..params import SIMULATION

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
    from .. import simulation
    from ..params import SIMULATION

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
    from ..simulation import stability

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
