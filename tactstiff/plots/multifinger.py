"""Beyond the paper: a ring of fingers around a cylinder in 3D (tilt limits and E)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .style import StudyResult, style


def plot_ring_grasp(result: StudyResult, ax: Axes | None = None) -> Figure:
    """The friction-limited tilt against the tilt axis, and the stiffness error against the
    orientation error (Secs 2 and 3.2 for N fingers in 3D).

    Parameters
    ----------
    result : RingGrasp
        From :func:`tactstiff.studies.multifinger.ring_grasp`.
    ax : matplotlib.axes.Axes, optional
        Ignored when given (the figure has two panels); for the plots' common signature.

    Returns
    -------
    matplotlib.figure.Figure
    """
    with style():
        fig, (left, right) = plt.subplots(1, 2, figsize=(9.0, 3.8), constrained_layout=True)
        low = np.array([lim.low for lim in result.limits])
        high = np.array([lim.high for lim in result.limits])
        az = result.azimuths_deg
        width = float((high - low).max())
        left.fill_between(
            az, low, high, color="C0", alpha=0.3, label=f"certified bracket (≤ {width:.2f}°)"
        )
        left.plot(az, 0.5 * (low + high), "o-", color="C0", label="friction-limited tilt")
        worst_az, worst = result.worst
        left.plot([worst_az], [worst.value], "s", color="C3", label="worst axis")
        left.set_xlabel("tilt axis in the fingers' plane, deg from finger 1")
        left.set_ylabel("largest tilt held by friction (deg)")
        left.set_title(
            f"{result.fingers} tips (r_f = {result.tip_radius * 1e3:g} mm) on a "
            f"{2 * result.cylinder_radius * 1e3:g} mm cylinder, μ = {result.mu:g}"
        )
        left.set_ylim(0, 1.25 * float(high.max()))
        left.legend(loc="lower right")
        right.plot(result.sweep_deg, result.deviation, color="C2", label="largest |E − I|")
        right.axvline(
            result.error_deg, color="0.5", ls="--", lw=1, label=f"{result.error_deg:g}° (E shown)"
        )
        right.legend(loc="upper left")
        right.set_xlabel("orientation error about the worst axis (deg)")
        right.set_ylabel("largest |E − I| entry (torque block)")
        right.set_title("stiffness error E (eq 11 in 3D, translating tips)")
        right.set_xlim(0, float(result.sweep_deg.max()))
        right.set_ylim(0, 1.1 * float(result.deviation.max()))
        fig.suptitle("Beyond the paper: N fingers in 3D (Secs 2 and 3.2 generalised)")
    return fig
