"""Sec. 5.1-5.2 plots: Figures 5 and 6, and stiffness vs tactile update rate."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .style import style

if TYPE_CHECKING:
    from ..studies.simulation import GraspNoTactile, GraspTactile, GraspTrial, StiffnessVsRate


def _grasp_axes(axes: Sequence[Axes] | None) -> tuple[Axes, Axes]:
    """The orientation (top) and grasp-force (bottom) axes: given, or a new figure."""
    if axes is None:
        _, (ax, axf) = plt.subplots(
            2, 1, figsize=(8.6, 5.6), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
        )
        return ax, axf
    ax, axf = axes
    return ax, axf


def _draw_grasp(result: GraspTrial, ax: Axes, axf: Axes, title: str) -> None:
    """Orientation traces with the event marks, and the grasp force, of one trial."""
    t = result.time_s
    ax.plot(t, result.desired_deg, "k--", lw=1.3, label="desired")
    ax.plot(t, result.calculated_deg, color="C0", label="controller's calculated")
    ax.plot(t, result.actual_deg, color="C1", lw=2.0, label="actual (simulated tracker)")
    for label, (te, ye) in result.events.items():
        ax.annotate(
            label,
            (te, ye),
            xytext=(0, 14),
            textcoords="offset points",
            ha="center",
            fontsize=9,
            fontweight="bold",
            arrowprops={"arrowstyle": "-", "color": "0.4", "lw": 0.8},
        )
    ax.set_ylabel("peg orientation from vertical (deg)")
    ax.set_title(title)
    axf.plot(t, result.grasp_force_n, color="C2")
    axf.set_ylabel("grasp force (N)")
    axf.set_xlabel("time (s)")
    axf.set_xlim(t[0], t[-1])


def plot_grasp_no_tactile(result: GraspNoTactile, ax: Sequence[Axes] | None = None) -> Figure:
    """Figure 5 (Sec. 5.1): desired, calculated and actual orientation without tactile sensing.

    Parameters
    ----------
    result : tactstiff.studies.simulation.GraspNoTactile
    ax : pair of Axes, optional
        Orientation and grasp-force axes; default a new figure.
    """
    with style():
        ax, axf = _grasp_axes(ax)
        _draw_grasp(
            result, ax, axf, "Figure 5: grasp-lift-rotate without tactile sensing (simulated)"
        )
        s = result.summary
        ax.plot(
            result.time_s,
            result.actual_deg_4x_gain,
            color="C1",
            lw=0.9,
            ls=":",
            label=f"actual, rotational stiffness x4 ({result.k_theta_4x_gain:g} N m/rad)",
        )
        ax.text(
            0.99,
            0.03,
            f"settled {s.settled_tilt_deg:.1f}°, after lift "
            f"{s.lifted_tilt_deg:.1f}°; mean error in rotation "
            f"{s.persistent_error_deg:.1f}°",
            transform=ax.transAxes,
            ha="right",
            fontsize=8.5,
        )
        ax.legend(loc="upper right")
    return ax.figure


def plot_grasp_tactile(result: GraspTactile, ax: Sequence[Axes] | None = None) -> Figure:
    """Figure 6 (Sec. 5.1): the same task with tactile sensing, scheme (a) at 25 Hz.

    Parameters
    ----------
    result : tactstiff.studies.simulation.GraspTactile
    ax : pair of Axes, optional
        Orientation and grasp-force axes; default a new figure.
    """
    with style():
        ax, axf = _grasp_axes(ax)
        _draw_grasp(result, ax, axf, "Figure 6: grasp-lift-rotate with tactile sensing (simulated)")
        s = result.summary
        ax.text(
            0.99,
            0.03,
            f"rotational stiffness {result.k_theta:g} N m/rad; "
            f"residual {s.residual_error_deg:+.2f}°, tracking RMS "
            f"{s.tracking_rms_deg:.2f}°",
            transform=ax.transAxes,
            ha="right",
            fontsize=8.5,
        )
        ax.legend(loc="upper right")
    return ax.figure


def plot_stiffness_vs_rate(result: StiffnessVsRate, ax: Axes | None = None) -> Figure:
    """Sec. 5.2: largest stable rotational stiffness vs tactile update rate, per scheme.

    Markers: the batched simulation; lines: the one-axis sampled-data model of scheme (a),
    its damper-dominated bound, and the servo-rate limit of schemes (b), (c).
    """
    with style():
        if ax is None:
            _, ax = plt.subplots(figsize=(7.6, 4.6))
        for i, label in enumerate(result.labels):
            ax.plot(
                result.rates_hz,
                result.k_max_sim[i],
                "o-",
                color=f"C{i}",
                ms=6,
                label=f"{label}: simulation",
            )
        ax.plot(
            result.curve_rates_hz,
            result.curve_sampled_data,
            "--",
            color="C0",
            lw=1.2,
            label="(a) one-axis sampled-data model (roots)",
        )
        ax.plot(
            result.curve_rates_hz,
            result.damper_bound,
            ":",
            color="C0",
            label=r"(a) damper bound $(2b/T)\sin(\pi/6)$, 1 frame delay",
        )
        ax.axhline(
            result.servo_limit,
            color="C2",
            ls="--",
            lw=1.2,
            label="(b), (c) one-axis model: servo (500 Hz) limit",
        )
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("tactile update rate (Hz)")
        ax.set_ylabel("largest stable rotational stiffness (N m/rad)")
        ax.set_title("Sec. 5.2: slow tactile updates limit the object stiffness")
        ax.legend(loc="lower right", fontsize=7.5)
    return ax.figure
