"""The only writer of ``figures/`` and ``data/``: study -> result -> CSV/JSON + PNG/SVG.

(The registry of outputs and ``make_all`` follow; :func:`write_result` is the save step.)
"""

from __future__ import annotations

import os
from pathlib import Path

from .io import DATA_DIR, FIGURES_DIR, save_figure, write_csv


def write_result(result, figures_dir: str | os.PathLike = FIGURES_DIR,
                 data_dir: str | os.PathLike = DATA_DIR) -> list[Path]:  # fmt: skip
    """Draw ``result`` and write ``<stem>.png|svg`` and ``<stem>.csv|json`` atomically."""
    import matplotlib.pyplot as plt

    from .plots.style import style

    fig = result.plot()
    try:
        with style():  # savefig.* and svg.hashsalt are read at save time
            paths = save_figure(fig, result.stem, figures_dir)
    finally:
        plt.close(fig)
    paths.append(write_csv(Path(data_dir) / f"{result.stem}.csv", result.columns(),
                           parameters=result.parameters))  # fmt: skip
    return paths
