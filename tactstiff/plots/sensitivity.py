"""Sec. 5 plot: the headlines' Sobol indices over the assumed parameters, a tornado each."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from .style import style

if TYPE_CHECKING:
    from ..sensitivity import SensitivityResult

TITLE = "Sec. 5 headlines: sensitivity to the assumed parameters (Sobol indices, 95 % intervals)"

_ROWS, _COLS = 4, 3
_ST_COLOR, _S1_COLOR = "C0", "C1"
_SHORT = {
    "TACTILE_MODEL.noise_counts": "sensor noise",
    "SIMULATION.peg_mass": "peg mass",
    "SIMULATION.finger_mass": "finger mass",
    "SIMULATION.finger_damping": "finger damping",
    "SIMULATION.contact_stiffness": "contact stiffness",
    "SIMULATION.contact_damping": "contact damping",
    "SIMULATION.tangential_stiffness": "stick spring",
    "SIMULATION.table_mu": "table friction",
    "SIMULATION.grasp_force": "grasp force",
    "SIMULATION.grasp_rise_time": "grasp rise time",
    "SIMULATION.b_theta": "b_theta",
    "SIMULATION.k_xy": "k_xy",
    "SIMULATION.tactile_latency_frames": "tactile latency",
    "CONTACT.friction": "tip friction",
}


def _label(name: str, unit: str) -> str:
    """A parameter's short label with its unit (none for a pure number)."""
    short = _SHORT.get(name, name.rpartition(".")[2].replace("_", " "))
    return short if unit in ("1", "") else f"{short} ({unit})"


def _value(x: float, unit: str) -> str:
    """A headline value for a panel title."""
    if not math.isfinite(x):
        return "nan"
    return f"{x:.3f}" if unit == "1" else f"{x:.3g}"


def _axes(ax: Sequence[Axes] | None, n: int) -> tuple[Figure, list[Axes]]:
    """One axes per headline and one for the key: given, or a new 4 x 3 figure."""
    if ax is None:
        fig, grid = plt.subplots(_ROWS, _COLS, figsize=(15.5, 13.5), layout="constrained")
        return fig, list(np.ravel(grid))
    axes = list(np.ravel(np.asarray(ax, dtype=object)))
    if len(axes) < n + 1:
        raise ValueError(f"plot_sensitivity draws into {n + 1} axes (got {len(axes)})")
    return axes[0].figure, axes


def plot_sensitivity(result: SensitivityResult, ax: Sequence[Axes] | None = None) -> Figure:
    """Sec. 5: a tornado of each headline's Sobol indices over the assumed parameters.

    One panel per headline: horizontal bars of the total index ``ST`` and, beside each, the
    first-order ``S1``, with their 95 % bootstrap intervals, the parameters ordered by ``ST``
    (largest on top); the title gives the headline's nominal value and its range over the box.
    The last panel is the key: the Sobol set, the box's other parameters (held at their
    nominal values in the Sobol design) and the notes.

    Parameters
    ----------
    result : tactstiff.sensitivity.SensitivityResult
    ax : sequence of Axes, optional
        At least one axes per headline plus one (the key); default a new 4 x 3 figure.

    Returns
    -------
    Figure
    """
    from ..sensitivity import HEADLINE_LABELS

    sobol = result.sobol
    units = dict(zip(result.box, result.box_units, strict=True))
    with style():
        fig, axes = _axes(ax, len(result.headlines))
        for h, name in enumerate(result.headlines):
            a = axes[h]
            unit = result.units[h]
            shown = "" if unit == "1" else f" {unit}"
            a.set_title(
                f"{HEADLINE_LABELS[name]}\nnominal {_value(result.nominal[h], unit)}, box "
                f"{_value(result.range_low[h], unit)} to "
                f"{_value(result.range_high[h], unit)}{shown}",
                fontsize=9.5,
            )
            st, s1 = sobol.st[h], sobol.s1[h]
            if not np.isfinite(st).any():
                a.text(
                    0.5,
                    0.5,
                    "constant over the Sobol set:\nindices undefined",
                    ha="center",
                    va="center",
                    transform=a.transAxes,
                    fontsize=9,
                )
                a.set_yticks([])
                a.set_xlim(0, 1)
                continue
            order = np.argsort(-np.where(np.isfinite(st), st, -np.inf), kind="stable")
            y = np.arange(order.size)[::-1].astype(float)
            for shift, index, conf, colour in (
                (0.19, st, sobol.st_conf, _ST_COLOR),
                (-0.19, s1, sobol.s1_conf, _S1_COLOR),
            ):
                a.barh(
                    y + shift,
                    index[order],
                    height=0.38,
                    xerr=conf[h, order],
                    color=colour,
                    error_kw={"elinewidth": 1.0, "capsize": 2.5},
                )
            a.set_yticks(
                y, [_label(sobol.parameters[q], units[sobol.parameters[q]]) for q in order]
            )
            a.tick_params(axis="y", labelsize=8.5)
            a.axvline(0.0, color="0.3", lw=0.8)
            ends = np.concatenate(
                [st + sobol.st_conf[h], s1 + sobol.s1_conf[h], st - sobol.st_conf[h]]
            )
            ends = np.concatenate([s1 - sobol.s1_conf[h], ends])
            ends = ends[np.isfinite(ends)]
            lo, hi = min(0.0, float(ends.min())), max(1.0, float(ends.max()))
            a.set_xlim(lo - 0.06 * (hi - lo), hi + 0.06 * (hi - lo))
            a.set_ylim(-0.7, order.size - 0.3)
            a.grid(axis="y", visible=False)
            if h >= len(result.headlines) - _COLS:
                a.set_xlabel("Sobol index")
        key = axes[len(result.headlines)]
        key.axis("off")
        others = [p for p in result.box if p not in sobol.parameters]
        key.legend(
            handles=[
                Patch(color=_ST_COLOR, label="total index ST"),
                Patch(color=_S1_COLOR, label="first-order index S1"),
            ],
            loc="upper left",
            fontsize=9,
        )
        text = (
            f"Sobol N = {sobol.n} over {len(sobol.parameters)} parameters "
            f"({sobol.y.shape[0]} points),\nchosen by Morris screening "
            f"(r = {result.morris.r}, {result.morris.y.shape[0]} points)\nof the "
            f"{len(result.box)} assumed parameters.\nHeld at nominal in the Sobol design:\n"
            + "\n".join(
                "  " + ", ".join(_SHORT.get(p, p) for p in others[i : i + 3])
                for i in range(0, len(others), 3)
            )
            + f"\nRange: over all {result.points} points;\n"
            f"{result.failed_points} with a failed headline (dropped)."
        )
        key.text(0.0, 0.72, text, transform=key.transAxes, va="top", fontsize=8.5)
        for extra in axes[len(result.headlines) + 1 :]:
            extra.axis("off")
        fig.suptitle(TITLE, fontsize=12)
    return fig
