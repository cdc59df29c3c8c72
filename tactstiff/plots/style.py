"""The shared figure style of every tactstiff plot."""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from typing import Any

import matplotlib as mpl
from matplotlib.figure import Figure

__all__ = ["STYLE", "Figure", "StudyResult", "style"]  # Figure: every plot's return type

StudyResult = Any
"""What a plot draws: a study's frozen result (each plot's docstring names its class in
:mod:`tactstiff.studies`). Plots do not import the studies, not even for type checking: a
result's ``.plot()`` calls its plot, so an import back would close a cycle."""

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
def style() -> Iterator[None]:
    """Context manager applying :data:`STYLE`."""
    with mpl.rc_context(STYLE):
        yield
