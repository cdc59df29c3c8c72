"""The design study's plot: resolution against update rate, success and stiffness marked."""

from __future__ import annotations

from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .style import style

if TYPE_CHECKING:
    from ..studies.design import DesignTradeoff

LABELLED_SCHEME = "tactile_filtered"
"""The control scheme whose stiffness limit labels each point (it depends most on the rate)."""

MARKERS = {
    ("paper", "serial"): "o",
    ("paper", "row_parallel"): "s",
    ("improved", "serial"): "^",
    ("improved", "row_parallel"): "D",
}


def plot_design_tradeoff(result: DesignTradeoff, ax: Axes | None = None) -> Figure:
    """Each array: elements per side against update rate, coloured by P(success).

    Parameters
    ----------
    result : DesignTradeoff
        From :func:`tactstiff.studies.design.design_tradeoff`.
    ax : matplotlib.axes.Axes, optional
        Draw into this Axes; default a new 9 x 5.2 in figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    designs = result.designs()
    with style():
        if ax is None:
            fig, ax = plt.subplots(figsize=(9.0, 5.2))
        else:
            fig = ax.figure
        norm = plt.Normalize(0.0, 1.0)
        for (electronics, readout), marker in MARKERS.items():
            ds = [d for d in designs if (d["electronics"], d["readout"]) == (electronics, readout)]
            if not ds:
                continue
            side = np.sqrt([d["elements"] for d in ds])
            rate = [d["rate_hz"] for d in ds]
            p = [d["p"] for d in ds]
            edge = ["k" if d["meets"] else "none" for d in ds]
            sc = ax.scatter(
                side,
                rate,
                c=p,
                cmap="viridis",
                norm=norm,
                marker=marker,
                s=70,
                edgecolors=edge,
                linewidths=1.2,
                label=f"{electronics} electronics, {readout.replace('_', '-')} read-out",
            )
            for d, x, y in zip(ds, side, rate, strict=True):
                k = d["k_max"].get(LABELLED_SCHEME, np.nan)
                if np.isfinite(k):
                    ax.annotate(
                        f"{k:.2g}", (x, y), textcoords="offset points", xytext=(6, -3), fontsize=7
                    )
        front = result.pareto()
        ax.scatter(
            np.sqrt([d["elements"] for d in front]),
            [d["rate_hz"] for d in front],
            s=190,
            facecolors="none",
            edgecolors="C3",
            linewidths=1.0,
            label="Pareto front (elements, rate, P)",
        )
        paper = result.design(8, 8, "paper")
        improved = result.design(8, 8, "improved")
        for d, text in ((paper, "paper's 8 x 8 at 25 Hz"), (improved, "improved, 200 Hz")):
            ax.annotate(
                text,
                (8, d["rate_hz"]),
                textcoords="offset points",
                xytext=(12, 10),
                fontsize=8,
                arrowprops={"arrowstyle": "-", "lw": 0.6},
            )
        source = "with the hold error" if designs[0]["with_hold"] else "from touch alone"
        fig.colorbar(sc, ax=ax, label=f"P(first-attempt insertion), {source}")
        ax.set_xscale("log", base=2)
        sizes = sorted({d["rows"] for d in designs if d["rows"] == d["cols"]})
        ax.set_xticks(sizes, [str(n) for n in sizes])
        ax.minorticks_off()
        ax.set_yscale("log")
        ax.set_xlabel("elements per side, sqrt(rows x cols) (16 mm square: pitch = 16 mm / n)")
        ax.set_ylabel("array update rate (Hz)")
        ax.set_title(
            "Sec. 5.2-6: resolution vs update rate; outlined: meets "
            f"P ≥ {result.target:g} (95 % lower bound)\nlabels: K_max of the {LABELLED_SCHEME} "
            "scheme (N m/rad)"
        )
        ax.legend(loc="upper left", bbox_to_anchor=(0.0, -0.14), ncol=2, fontsize=8)
        fig.subplots_adjust(bottom=0.27)
    return fig
