"""Shared figure style and the save step every figure function ends with."""

from __future__ import annotations

import contextlib
from pathlib import Path

import matplotlib as mpl

from ..io import save_figure, write_csv

STYLE = {
    "figure.figsize": (6.4, 4.4),
    "figure.dpi": 100,
    "savefig.dpi": 150,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.05,
    "font.size": 10,
    "axes.titlesize": 11,
    "axes.labelsize": 10,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "legend.fontsize": 8.5,
    "legend.frameon": False,
    "lines.linewidth": 1.6,
    "svg.hashsalt": "tactstiff",
    "svg.fonttype": "path",
}
"""Shared matplotlib rcParams for every tactstiff figure."""


@contextlib.contextmanager
def style():
    """Context manager applying :data:`STYLE`."""
    with mpl.rc_context(STYLE):
        yield


def _finish(fig, stem: str, save: bool, figures_dir, data_dir, columns, parameters):
    if save:
        with style():  # savefig.* and svg.hashsalt are read at save time
            save_figure(fig, stem, figures_dir)
        write_csv(Path(data_dir) / f"{stem}.csv", columns, parameters=parameters)
    return fig


