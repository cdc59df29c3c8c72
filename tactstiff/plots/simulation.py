"""Sec. 5.1-5.2 plots: Figures 5 and 6, and stiffness vs tactile update rate."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .style import StudyResult, style


def _deg(x: float, digits: int = 2) -> str:
    """The one format of an angle in Figures 5 and 6: degrees, 2 decimals (3 for a mean and
    its interval over replicates), a sign only when negative."""
    return f"{x:.{digits}f}°".replace("-", "−")


def _grasp_axes(axes: Sequence[Axes] | None, ratios: Sequence[float]) -> list[Axes]:
    """The stacked panels of Figure 5 or 6 sharing the time axis: given, or a new figure."""
    if axes is None:
        _, axes = plt.subplots(
            len(ratios),
            1,
            figsize=(8.6, 1.0 + 1.35 * sum(ratios)),
            sharex=True,
            gridspec_kw={"height_ratios": list(ratios), "hspace": 0.12},
        )
    axes = list(axes)
    if len(axes) != len(ratios):
        raise ValueError(f"give {len(ratios)} axes (got {len(axes)})")
    return axes


def _draw_events(result: StudyResult, ax: Axes, offsets: dict[str, tuple[float, float]]) -> None:
    """The paper's numbered events, each label offset (points) clear of the traces."""
    for label, (te, ye) in result.events.items():
        ax.annotate(
            label,
            (te, ye),
            xytext=offsets.get(label, (0, 16)),
            textcoords="offset points",
            ha="center",
            va="bottom",
            fontsize=9,
            fontweight="bold",
            arrowprops={"arrowstyle": "-", "color": "0.35", "lw": 0.8},
        )


def _draw_phases(result: StudyResult, axes: Sequence[Axes]) -> None:
    """Light spans for the lift and the rotation on every panel."""
    ph = result.phase_s
    for a in axes:
        a.axvspan(ph["lift_start"], ph["lift_end"], color="0.5", alpha=0.08, lw=0)
        a.axvspan(ph["rotation_start"], ph["rotation_end"], color="C0", alpha=0.06, lw=0)


def _draw_orientation(result: StudyResult, ax: Axes) -> None:
    t = result.time_s
    ph = result.phase_s
    for x0, x1, name in (
        (ph["lift_start"], ph["lift_end"], "lift"),
        (ph["rotation_start"], ph["rotation_end"], "rotation"),
    ):
        ax.text(
            (x0 + x1) / 2,
            0.01,
            name,
            transform=ax.get_xaxis_transform(),
            ha="center",
            va="bottom",
            fontsize=8,
            color="0.35",
        )
    ax.plot(t, result.desired_deg, "k--", lw=1.3, label="desired")
    ax.plot(t, result.calculated_deg, color="C0", label="controller's calculated")
    ax.plot(t, result.actual_deg, color="C1", lw=2.0, label="actual (simulated tracker)")
    ax.set_ylabel("peg orientation\nfrom vertical (deg)")


def _draw_force(result: StudyResult, axf: Axes) -> Axes:
    """Grasp force (left axis) and the friction-cone use of the more loaded contact (right)."""
    t = result.time_s
    axf.plot(t, result.grasp_force_n, color="C2", label="grasp force")
    axf.set_ylabel("grasp force (N)", color="C2")
    axf.set_ylim(0, 1.25 * max(float(np.nanmax(result.grasp_force_n)), 1e-9))
    axf.set_xlabel("time (s)")
    axf.set_xlim(t[0], t[-1])
    axu = axf.twinx()
    axu.spines["right"].set_visible(True)
    axu.grid(False)
    axu.plot(t, result.cone_use, color="C4", lw=1.1, label="friction-cone use")
    axu.axhline(1.0, color="C4", ls=":", lw=0.9)
    axu.set_ylim(0, 1.15)
    axu.set_ylabel(r"cone use $|f_t|/\mu f_n$", color="C4")
    h1, l1 = axf.get_legend_handles_labels()
    h2, l2 = axu.get_legend_handles_labels()
    axf.legend(
        h1 + h2,
        [*l1, f"{l2[0]} (1: slides); carried, least margin {result.min_friction_margin:.3f}"],
        loc="lower right",
        ncols=2,
    )
    return axu


def plot_grasp_trial(
    result: StudyResult, ax: Sequence[Axes] | None = None, *, close: bool = False
) -> Figure:
    """One grasp-lift-rotate trial of any scheme (Sec. 5.1-5.2; the chapter 04 explorer).

    Panels: desired, calculated and actual orientation, with actual - desired over the final
    hold in the title; grasp force and friction-cone use. Shaded: the lift, then the rotation.

    Parameters
    ----------
    result : tactstiff.studies.simulation.LiveGrasp
    ax : two Axes, optional
        Orientation and force axes; default a new figure.
    close : bool
        Detach the figure from pyplot before returning it (``plt.close``), as the explorers do.
    """
    with style():
        ax, axf = _grasp_axes(ax, (3.0, 1.1))
        _draw_phases(result, (ax, axf))
        _draw_orientation(result, ax)
        bias, jitter = result.hold_error_deg
        touch = (
            f"{result.sensing} at {result.tactile_rate_hz:g} Hz, noise seed {result.seed}"
            if result.sensing != "none"
            else "no tactile sensing (rolling model from the grasp)"
        )
        outcome = (
            f"over the final hold actual − desired {_deg(bias)} (mean), {_deg(jitter, 3)} "
            "(RMS jitter)"
            if not np.isfinite(result.diverged_s)
            else f"unstable: the motion diverged at {result.diverged_s:.2f} s (Sec. 5.2)"
        )
        ax.set_title(
            f"Grasp-lift-rotate (simulated, Sec. 5.1): {touch}\n"
            f"k_theta {result.k_theta:g} N m/rad; {outcome}"
        )
        ax.legend(loc="upper right")
        _draw_force(result, axf)
        ax.figure.align_ylabels([ax, axf])
    if close:
        plt.close(ax.figure)
    return ax.figure


def plot_grasp_no_tactile(result: StudyResult, ax: Sequence[Axes] | None = None) -> Figure:
    """Figure 5 (Sec. 5.1): desired, calculated and actual orientation without tactile sensing.

    Panels, top to bottom: the paper's traces and the same grasp at four times the
    rotational stiffness (dotted); the kinematic error actual - calculated; the controller's
    deflection calculated - desired beside its closed form (``E[tau, f_z]`` against the
    stiffness); grasp force and friction-cone use. Shaded: the lift, then the rotation.

    Parameters
    ----------
    result : tactstiff.studies.simulation.GraspNoTactile
    ax : four Axes, optional
        Orientation, kinematic-error, offset and force axes; default a new figure.
    """
    with style():
        ax, axe, axo, axf = _grasp_axes(ax, (3.0, 1.3, 1.3, 1.1))
        t = result.time_s
        s, s4 = result.summary, result.summary_4x_gain
        k4 = result.k_theta_4x_gain
        grasped = t >= result.phase_s["grasp"]
        _draw_phases(result, (ax, axe, axo, axf))
        _draw_orientation(result, ax)
        ax.plot(t, result.calculated_deg_4x_gain, color="C0", lw=1.0, ls=":")
        ax.plot(
            t,
            result.actual_deg_4x_gain,
            color="C1",
            lw=1.1,
            ls=":",
            label=f"the same at 4x rotational stiffness, {k4:g} N m/rad (dotted)",
        )
        _draw_events(result, ax, {"(1)": (-22, 10), "(2)": (0, 18), "(3)": (0, 18)})
        ax.set_title(
            "Figure 5: grasp-lift-rotate without tactile sensing (simulated, noise-free)\n"
            f'the squeeze leaves {_deg(s.settled_tilt_deg)} (paper: "about 6.5 degrees"); '
            f"{k4 / 4:g} N m/rad, grasp force {result.grasp_force_n[-1]:.1f} N"
        )
        ax.legend(loc="upper right")

        axe.axhline(0.0, color="0.6", lw=0.8)
        axe.plot(
            t,
            np.where(grasped, result.kinematic_error_deg, np.nan),
            color="C3",
            label=f"actual − calculated: {_deg(s.lifted_error_deg)} after the lift, "
            f"{_deg(s.persistent_error_deg)} at the end",
        )
        axe.plot(
            t,
            np.where(grasped, result.kinematic_error_deg_4x_gain, np.nan),
            color="C3",
            lw=1.0,
            ls=":",
            label=f"at 4x: {_deg(s4.lifted_error_deg)} after the lift, "
            f"{_deg(s4.persistent_error_deg)} at the end",
        )
        axe.set_ylabel("kinematic error\n(deg)")
        hi = float(np.nanmax(np.where(grasped, result.kinematic_error_deg, np.nan)))
        axe.set_ylim(-0.1 * hi, 1.4 * hi)
        axe.legend(loc="upper right", fontsize=7.5)

        r1, r4 = result.offset_ratio
        axo.axhline(0.0, color="0.6", lw=0.8)
        axo.plot(
            t,
            np.where(grasped, result.offset_deg, np.nan),
            color="C0",
            label=f"calculated − desired: {_deg(s.calculated_offset_deg)} after the lift",
        )
        axo.plot(
            t,
            np.where(grasped, result.offset_deg_4x_gain, np.nan),
            color="C0",
            lw=1.0,
            ls=":",
            label=f"at 4x: {_deg(s4.calculated_offset_deg)}",
        )
        axo.plot(
            t,
            result.offset_closed_form_deg,
            color="k",
            lw=1.2,
            ls=(0, (4, 3)),
            label=r"closed form, $E[\tau,f_z]\,f_z$ against $k_\theta$"
            f" (simulated / closed form {r1:.2f}, at 4x {r4:.2f})",
        )
        axo.plot(t, result.offset_closed_form_deg_4x_gain, color="k", lw=1.0, ls=(0, (4, 3)))
        axo.set_ylabel("calculated offset\n(deg)")
        lo = float(np.nanmin(np.where(grasped, result.offset_deg, np.nan)))
        axo.set_ylim(2.4 * lo, -0.45 * lo)
        axo.legend(loc="lower right", fontsize=7.5)
        _draw_force(result, axf)
    return ax.figure


def plot_grasp_tactile(result: StudyResult, ax: Sequence[Axes] | None = None) -> Figure:
    """Figure 6 (Sec. 5.1): the same task with tactile sensing, scheme (a) at the run's
    tactile rate (the paper's 25 Hz).

    Panels, top to bottom: the paper's traces of one seeded replicate; actual - desired once
    the peg is carried, that replicate and the 2.5-97.5 % band over all replicates, with the
    end error's mean and 95 % interval; grasp force and friction-cone use. Shaded: the lift,
    then the rotation.

    Parameters
    ----------
    result : tactstiff.studies.simulation.GraspTactile
    ax : three Axes, optional
        Orientation, error and force axes; default a new figure.
    """
    with style():
        ax, axe, axf = _grasp_axes(ax, (3.0, 1.6, 1.1))
        t = result.time_s
        n = result.end_error_deg.size
        _draw_phases(result, (ax, axe, axf))
        _draw_orientation(result, ax)
        _draw_events(result, ax, {"(1,2)": (-26, 8), "(3)": (34, 12)})
        rate = float(result.parameters["tactile_rate"][0])
        ax.set_title(
            "Figure 6: grasp-lift-rotate with tactile sensing (simulated, scheme (a) at "
            f"{rate:g} Hz)\n"
            f"{result.k_theta:g} N m/rad, grasp force {result.grasp_force_n[-1]:.1f} N; "
            f"replicate 0 of {n} seeded replicates"
        )
        ax.legend(loc="upper right")

        carried = t >= result.phase_s["lift_end"]
        err = np.where(carried, result.actual_deg - result.desired_deg, np.nan)
        low_band = np.where(carried, result.error_low_deg, np.nan)
        high_band = np.where(carried, result.error_high_deg, np.nan)
        axe.axhline(0.0, color="0.6", lw=0.8)
        width = float(np.nanmax(high_band - low_band))
        axe.fill_between(
            t, low_band, high_band, color="C1", alpha=0.35, lw=0,
            label=f"2.5–97.5 % over {n} replicates (at most {_deg(width, 3)} wide)",
        )  # fmt: skip
        axe.plot(t, np.where(carried, result.error_mean_deg, np.nan), color="C1", lw=1.0,
                 label="mean over the replicates")  # fmt: skip
        axe.plot(t, err, color="k", lw=0.7, ls="--", label="replicate 0")
        hold = result.phase_s["end"] - 0.25
        b, (b_lo, b_hi) = result.end_bias_mean_deg, result.end_bias_ci_deg
        low, high = result.end_error_ci_deg
        axe.errorbar(
            [hold],
            [b],
            yerr=[[b - b_lo], [b_hi - b]],
            fmt="D",
            color="C3",
            ms=4,
            capsize=3,
            label=f"final hold: mean {_deg(b, 3)} (95 % interval {_deg(b_lo, 3)} to "
            f"{_deg(b_hi, 3)});\nmean |actual − desired| {_deg(result.end_error_mean_deg, 3)} "
            f"({_deg(low, 3)} to {_deg(high, 3)})",
        )
        axe.set_ylabel("actual − desired,\ncarried (deg)")
        lo = min(float(np.nanmin(low_band)), 0.0)
        hi = max(float(np.nanmax(high_band)), 0.0)
        span = hi - lo
        axe.set_ylim(lo - 1.25 * span, hi + 0.15 * span)
        axe.legend(loc="lower center", fontsize=7.5, ncols=2)
        _draw_force(result, axf)
    return ax.figure
