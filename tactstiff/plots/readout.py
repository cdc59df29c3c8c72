"""Sec. 5.2 plot: the read-out models, update rate and noise against resolution."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, NullLocator

from .style import StudyResult, style

COLOURS = {
    ("paper", "serial"): "#1a1a1a",
    ("paper", "row_parallel"): "#8c8c8c",
    ("improved", "serial"): "#6a3d9a",
    ("improved", "row_parallel"): "#e08214",
}
"""Line colour of each (electronics, read-out)."""

MARKERS = {"serial": "o", "row_parallel": "s"}
"""Marker of each read-out."""

MODEL_STYLES = {"coupled": "-", "decoupled": "--"}
"""Line style of each read-out model."""

REFERENCE_COLOUR = "#b2182b"
"""Colour of the reference lines (the paper's rate, the servo rate) and the paper's array."""

TITLE = "Sec. 5.2: resolution against update rate when the read-out noise is held"
"""The figure's title (its first line; the second names the models' physics)."""


def _axes(ax: Sequence[Axes] | None) -> tuple[Figure, Axes, Axes]:
    """The rate (left) and noise (right) axes: given, or a new figure with legends below."""
    if ax is None:
        fig, (left, right) = plt.subplots(
            1, 2, figsize=(12.4, 6.0), gridspec_kw={"width_ratios": [1.35, 1]}
        )
        fig.subplots_adjust(left=0.07, right=0.98, top=0.87, bottom=0.33, wspace=0.22)
        return fig, left, right
    if len(ax) != 2:
        raise ValueError(f"plot_readout_model draws into 2 axes (got {len(ax)})")
    return ax[0].figure, ax[0], ax[1]


def _size_axis(ax: Axes, sizes: np.ndarray, coverage_mm: float) -> None:
    ax.set_xscale("log")
    ax.set_xlim(sizes.min() / 1.1, sizes.max() * 1.1)
    ax.xaxis.set_major_locator(FixedLocator(sizes))
    ax.xaxis.set_major_formatter(lambda x, _: f"{x:g}")
    ax.xaxis.set_minor_locator(NullLocator())
    c = f"{coverage_mm:g} mm"
    ax.set_xlabel(f"elements per side n (n x n over {c}; pitch {c} / n)")


def _mark_reference(ax: Axes, x: list, y: list) -> None:
    """The reference array's star(s)."""
    ax.plot(x, y, "*", ms=15, mfc="none", mec=REFERENCE_COLOUR, mew=1.4, zorder=5)


def _legend_below(ax: Axes, handles: list, labels: list[str], ncol: int = 1) -> None:
    """A legend under the panel, left-aligned with it."""
    ax.legend(
        handles, labels, loc="upper left", bbox_to_anchor=(0.0, -0.14), ncol=ncol, borderaxespad=0.0
    )


def _label(electronics: str, readout: str) -> str:
    return f"{electronics} electronics, {readout.replace('_', '-')}"


def plot_readout_model(result: StudyResult, ax: Sequence[Axes] | None = None) -> Figure:
    """Update rate and read-out noise against elements per side under the two models.

    (a) The update rate of each electronics and read-out, coupled (solid: the element
    integrated long enough to keep the paper's signal to noise) and decoupled (dashed: the
    paper's element time at every size), with the paper's 25 Hz, the 500 Hz servo rate and
    the paper's 8 x 8 marked. (b) The read-out noise: held at the reference by the coupled
    design, and what the decoupled model's element time really gives (``noise_ref / a``).

    Parameters
    ----------
    result : tactstiff.studies.readout.ReadoutModel
        From :func:`tactstiff.studies.readout.readout_model`.
    ax : pair of Axes, optional
        The rate and noise axes; default a new figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = result.table
    sizes = np.unique(t["n"])
    rows, cols = result.reference
    name = result.reference_name
    coverage = float(result.parameters.get("coverage_mm", 16.0))
    area = f"a = (pitch / {float(result.parameters.get('reference_pitch_mm', 2.0)):g} mm)²"
    with style():
        fig, left, right = _axes(ax)
        # (a) the update rate
        combos = list(dict.fromkeys(zip(t["electronics"], t["readout"], strict=True)))
        for e, m in combos:
            colour, marker = COLOURS.get((e, m), "0.5"), MARKERS.get(m, "o")
            for model in ("coupled", "decoupled"):
                n, rate = result.curve(e, m, f"rate_{model}_hz")
                left.plot(
                    n,
                    rate,
                    MODEL_STYLES[model],
                    color=colour,
                    marker=marker,
                    ms=4.5 if model == "coupled" else 3.5,
                    mfc=colour if model == "coupled" else "white",
                )
        left.set_yscale("log")
        left.axhline(result.paper_rate_hz, color=REFERENCE_COLOUR, lw=1.0, ls=":")
        left.axhline(result.servo_rate_hz, color=REFERENCE_COLOUR, lw=1.0, ls="-.")
        if rows == cols:
            _mark_reference(left, [rows, rows], [result.paper_rate_hz, result.improved_rate_hz])
        _size_axis(left, sizes, coverage)
        low = min(t["rate_coupled_hz"].min(), t["rate_decoupled_hz"].min())
        high = max(t["rate_coupled_hz"].max(), t["rate_decoupled_hz"].max(), result.servo_rate_hz)
        left.set_ylim(low / 3, high * 3)
        left.set_ylabel("whole-array update rate (Hz)")
        left.set_title("(a) update rate", loc="left")
        # (b) the noise
        _, held = result.curve(*combos[0], "noise_coupled_counts")
        n, raw = result.curve(*combos[0], "noise_at_reference_time_counts")
        right.plot(n, held, "-", color="#1a1a1a", marker="o", ms=4.5)
        right.plot(n, raw, "--", color="#1a1a1a", marker="o", ms=3.5, mfc="white")
        if rows == cols:
            _mark_reference(right, [rows], [result.noise_ref_counts])
        right.set_yscale("log")
        _size_axis(right, sizes, coverage)
        positive = np.concatenate([held[held > 0], raw[raw > 0]])
        if positive.size:
            lo, hi = positive.min() / 1.6, positive.max() * 1.6
            right.set_ylim(lo, hi)
            ticks = 2.0 ** np.arange(np.ceil(np.log2(lo)), np.floor(np.log2(hi)) + 1)
            right.yaxis.set_major_locator(FixedLocator(ticks))
            right.yaxis.set_major_formatter(lambda x, _: f"{x:g}")
            right.yaxis.set_minor_locator(NullLocator())
        right.set_ylabel("read-out noise (ADC counts rms)")
        right.set_title("(b) read-out noise per element", loc="left")
        # legends below the panels
        rate_handles = [
            Line2D([], [], color=COLOURS.get((e, m), "0.5"), marker=MARKERS.get(m, "o"), ms=4.5)
            for e, m in combos
        ]
        rate_labels = [_label(e, m) for e, m in combos]
        rate_handles += [
            Line2D([], [], color="0.3", ls="-"),
            Line2D([], [], color="0.3", ls="--", marker="o", ms=3.5, mfc="white"),
            Line2D([], [], color=REFERENCE_COLOUR, lw=1.0, ls=":"),
            Line2D([], [], color=REFERENCE_COLOUR, lw=1.0, ls="-."),
            Line2D([], [], color=REFERENCE_COLOUR, ls="none", marker="*", ms=12, mfc="none"),
        ]
        rate_labels += [
            "coupled: t_int = t_ref / a², correction per element",
            "decoupled: t_ref and processing at every size",
            f"{name} rate, {result.paper_rate_hz:g} Hz",
            f"servo rate, {result.servo_rate_hz:g} Hz",
            f"{name} {rows} x {cols}: {result.paper_rate_hz:g} Hz, improved "
            f"{result.improved_rate_hz:g} Hz",
        ]
        _legend_below(left, rate_handles, rate_labels, ncol=2)
        noise_handles = [
            Line2D([], [], color="#1a1a1a", marker="o", ms=4.5),
            Line2D([], [], color="#1a1a1a", ls="--", marker="o", ms=3.5, mfc="white"),
            Line2D([], [], color=REFERENCE_COLOUR, ls="none", marker="*", ms=12, mfc="none"),
        ]
        noise_labels = [
            "coupled: held at the reference (t_int = t_ref / a²)",
            "decoupled's element time t_ref: noise_ref / a",
            f"{name} {rows} x {cols}: {result.noise_ref_counts:g} count rms",
        ]
        _legend_below(right, noise_handles, noise_labels)
        fig.suptitle(
            f"{TITLE}\ncoupled: signal ~ element area {area}, noise ~ 1 / sqrt(t_int); "
            f"decoupled: {name} t_ref at every size"
        )
    return fig
