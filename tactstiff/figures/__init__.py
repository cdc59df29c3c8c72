"""One function per figure: each returns the matplotlib Figure and (by default) writes it.

Every figure function ``figureN(..., save=True)`` computes its data through the package,
draws it in the shared :data:`STYLE`, and when ``save`` is true writes
``figures/<stem>.png|svg`` and ``data/<stem>.csv`` (+ ``.json`` parameters) atomically.
``make figures`` calls :func:`make_all`; the notebooks call the same functions with
``save=False``. One module per part of the paper: :mod:`.friction` (Sec. 2),
:mod:`.stiffness` (Sec. 3), :mod:`.tactile` (Sec. 4.2), :mod:`.simulation` (Sec. 5.1-5.2),
:mod:`.insertion` (Sec. 5.2); :mod:`.common` holds the style and the save step.
"""

from __future__ import annotations

from collections.abc import Callable

import matplotlib.pyplot as plt

from ..io import DATA_DIR, FIGURES_DIR
from .common import STYLE, style
from .friction import FIG2_RATIOS, figure2
from .insertion import figure_insertion_success, figure_tip_error, peg_ratio
from .simulation import figure5, figure6, figure_stiffness_vs_rate
from .stiffness import (
    COUPLING_RATIOS,
    figure_serial_finger_coupling,
    figure_stiffness_coupling,
    figure_stiffness_error_entries,
)
from .tactile import (
    TACTILE_LABELS,
    figure_tactile_bias,
    figure_tactile_frames,
    figure_tactile_geometry,
    figure_tactile_position,
    figure_tactile_schemes,
    figure_tactile_sweeps,
)

ALL_FIGURES: dict[str, Callable] = {
    "fig2": figure2,
    # Sec. 3 figures (issue 3)
    "sec3_entries": figure_stiffness_error_entries,
    "sec3_coupling": figure_stiffness_coupling,
    "sec3_serial": figure_serial_finger_coupling,
    # Sec. 4.2 figures (issue 4)
    "sec42_geometry": figure_tactile_geometry,
    "sec42_frames": figure_tactile_frames,
    "sec42_bias": figure_tactile_bias,
    "sec42_error_position": figure_tactile_position,
    "sec42_error_sweeps": figure_tactile_sweeps,
    "sec42_schemes": figure_tactile_schemes,
    # Sec. 5 figures (issue 5)
    "fig5": figure5,
    "fig6": figure6,
    "sec52_stiffness_vs_rate": figure_stiffness_vs_rate,
    # Sec. 5.2 insertion figures (issue 6)
    "sec52_tip_error": figure_tip_error,
    "sec52_insertion_success": figure_insertion_success,
}
"""Every figure of the toolkit, in paper order; :func:`make_all` regenerates them all."""


def make_all(figures_dir=FIGURES_DIR, data_dir=DATA_DIR, *, progress: bool = True) -> list[str]:
    """Regenerate every figure and data file; return the names done."""
    done = []
    for i, (name, func) in enumerate(ALL_FIGURES.items(), start=1):
        if progress:
            print(f"[{i}/{len(ALL_FIGURES)}] {name} ...", flush=True)
        fig = func(save=True, figures_dir=figures_dir, data_dir=data_dir)
        plt.close(fig)
        done.append(name)
    return done


__all__ = [
    "ALL_FIGURES", "COUPLING_RATIOS", "FIG2_RATIOS", "STYLE", "TACTILE_LABELS", "figure2",
    "figure5", "figure6", "figure_insertion_success", "figure_serial_finger_coupling",
    "figure_stiffness_coupling", "figure_stiffness_error_entries", "figure_stiffness_vs_rate",
    "figure_tactile_bias", "figure_tactile_frames", "figure_tactile_geometry",
    "figure_tactile_position", "figure_tactile_schemes", "figure_tactile_sweeps",
    "figure_tip_error", "make_all", "peg_ratio", "style",
]  # fmt: skip
