"""Sec. 2 plots: Figure 2, the orientation uncertainty from friction."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .style import StudyResult, style


def plot_orientation_uncertainty(
    result: StudyResult, ax: Axes | None = None, *, close: bool = False
) -> Figure:
    """Figure 2: limiting object orientation vs friction coefficient, per d/r_f (eqs 1-2).

    Parameters
    ----------
    result : OrientationUncertainty
        From :func:`tactstiff.studies.friction.orientation_uncertainty`.
    ax : matplotlib.axes.Axes, optional
        Draw into this Axes; default a new 8.6 x 4.4 in figure.
    close : bool
        Detach the figure from pyplot before returning it (``plt.close``), as the explorers do.

    Returns
    -------
    matplotlib.figure.Figure
    """
    r = result
    with style():
        if ax is None:
            fig, ax = plt.subplots(figsize=(8.6, 4.4))
        else:
            fig = ax.figure
        cmap = plt.get_cmap("viridis")
        finite = [q for q in r.ratios if np.isfinite(q) and q > 0]
        for ratio, xi in zip(r.ratios, r.limiting_orientation_deg, strict=True):
            if np.isinf(ratio):
                label = r"$d/r_f \to \infty$ (point contact, $\tan^{-1}\mu$)"
                kw = {"color": "k", "ls": "--"}
            elif ratio == 0:
                label, kw = r"$d/r_f \to 0$ (flat parallel jaws)", {"color": "0.5", "ls": ":"}
            else:
                shade = finite.index(ratio) / max(len(finite) - 1, 1)
                label, kw = rf"$d/r_f = {ratio:g}$", {"color": cmap(0.9 * shade)}
            ax.plot(r.mu, xi, label=label, **kw)
        lo, hi = r.paper_band_deg
        ax.errorbar(
            r.typical_mu,
            (lo + hi) / 2,
            yerr=(hi - lo) / 2,
            fmt="none",
            ecolor="C3",
            capsize=4,
            lw=2,
            label=f"paper, Sec. 2: $r_f \\approx d$, $\\mu \\approx 1$: {lo:g}–{hi:g}°",
        )
        ax.plot(
            r.typical_mu,
            r.typical_deg,
            "o",
            color="C3",
            ms=5,
            label=f"$r_f = d$, $\\mu = 1$: {r.typical_deg:.1f}°",
        )
        if np.isfinite(r.hand_deg):
            ax.plot(
                r.hand_mu,
                r.hand_deg,
                "*",
                color="C1",
                ms=11,
                mec="k",
                mew=0.6,
                label=(
                    f"this hand: $\\mu$ = {r.hand_mu:.3g}, $d/r_f$ = {r.hand_d_over_rf:.3g}: "
                    f"{r.hand_deg:.1f}°"
                ),
            )
        ax.set_xlim(0, r.mu_max)
        ax.set_ylim(0, None)
        ax.set_xlabel(r"friction coefficient $\mu$")
        ax.set_ylabel(r"limiting object orientation $\xi_{max}$ (deg)")
        ax.set_title("Figure 2: orientation uncertainty from friction")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    if close:
        plt.close(fig)
    return fig
