"""The design study: which tactile array, read how fast, with which scheme (Sec. 5.2, 6).

A grid of arrays (rows x cols over the paper's 16 mm square), electronics (the paper's and
the improved, :mod:`tactstiff.tactile.readout`), read-out (serial or row-parallel) and
Sec. 5.2 control scheme, each point evaluated by :func:`tactstiff.design.evaluate` and the
grid run by :func:`tactstiff.sweep.run_sweep` (Dask; cached and resumable).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import validation as v
from ..params import INSERTION, MM, PEG

if TYPE_CHECKING:
    from ..plots.style import Figure

SIZES = (4, 6, 8, 12, 16, 24, 32)
"""Elements per side of the square arrays of the default grid."""

TARGET = 0.95
"""First-attempt insertion probability a design must reach (its Wilson lower bound)."""


@dataclass(frozen=True)
class DesignTradeoff:
    """The resolution-rate trade-off over a grid of design points.

    Attributes
    ----------
    table : dict of str to numpy.ndarray
        One entry per point: the point's keys (``rows``, ``cols``, ``electronics``,
        ``readout``, ``scheme``, the task) and every metric of
        :func:`tactstiff.design.evaluate`.
    target : float
        The insertion probability a design must reach (by its 95 % lower bound).
    chamfer_mm, lever_arm_mm : float
        The task.
    parameters : dict
        The inputs, as written to the JSON sidecar.
    """

    stem: ClassVar[str] = "design_tradeoff"
    table: dict
    target: float
    chamfer_mm: float
    lever_arm_mm: float
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """CSV table: one row per design point."""
        return dict(self.table)

    def meets(self) -> np.ndarray:
        """Which points reach :attr:`target` by the lower bound of their interval."""
        return np.asarray(self.table["p_low"]) >= self.target

    def designs(self) -> list[dict]:
        """One entry per array (rows, cols, electronics, readout), fewest elements first.

        Its pitch, rate, touch error, P(success) with its interval, whether it meets the
        target, and ``k_max`` of every scheme.
        """
        t = self.table
        keys = ("rows", "cols", "electronics", "readout")
        designs: dict[tuple, dict] = {}
        for i in range(len(t["rows"])):
            key = tuple(t[k][i].item() for k in keys)
            entry = designs.setdefault(
                key,
                {
                    **dict(zip(keys, key, strict=True)),
                    "elements": int(t["elements"][i]),
                    "pitch_mm": float(t["pitch_mm"][i]),
                    "rate_hz": float(t["rate_hz"][i]),
                    "touch_tilt_deg": float(t["touch_tilt_deg"][i]),
                    "p": float(
                        t["p_success"][i]
                        if np.isfinite(t["p_success"][i])
                        else t["p_success_touch_only"][i]
                    ),
                    "with_hold": bool(np.isfinite(t["p_success"][i])),
                    "p_low": float(t["p_low"][i]),
                    "p_high": float(t["p_high"][i]),
                    "meets": bool(t["p_low"][i] >= self.target),
                    "k_max": {},
                },
            )
            entry["k_max"][str(t["scheme"][i])] = float(t["k_max"][i])
            entry.setdefault("k_bounded", {})[str(t["scheme"][i])] = bool(
                np.isfinite(t["k_unstable"][i])
            )
        return sorted(designs.values(), key=lambda d: (d["elements"], -d["rate_hz"]))

    def pareto(self) -> list[dict]:
        """The designs no other design beats on all of: fewer elements, a higher update rate
        and a higher P(success) (ties do not dominate)."""
        ds = self.designs()

        def beats(a, b) -> bool:
            no_worse = (
                a["elements"] <= b["elements"] and a["rate_hz"] >= b["rate_hz"] and a["p"] >= b["p"]
            )
            better = a["elements"] < b["elements"] or a["rate_hz"] > b["rate_hz"] or a["p"] > b["p"]
            return no_worse and better

        return [b for b in ds if not any(beats(a, b) for a in ds)]

    def ranked(self) -> list[dict]:
        """The arrays that meet the task, fewest elements first, then fastest."""
        return [d for d in self.designs() if d["meets"]]

    def design(self, rows: int, cols: int, electronics: str, readout: str = "serial") -> dict:
        """The entry of one array (met or not), e.g. the paper's 8 x 8 at 25 Hz."""
        for d in self.designs():
            if (d["rows"], d["cols"], d["electronics"], d["readout"]) == (
                rows,
                cols,
                electronics,
                readout,
            ):
                return d
        raise ValueError(f"no design {rows} x {cols} {electronics} {readout} in the grid")

    def plot(self, ax=None) -> Figure:
        """Draw the trade-off (:func:`tactstiff.plots.design.plot_design_tradeoff`)."""
        from ..plots.design import plot_design_tradeoff

        return plot_design_tradeoff(self, ax)


def design_points(
    sizes: Sequence[int] = SIZES,
    *,
    square: bool = True,
    chamfer_mm: float = PEG.chamfer / MM,
    lever_arm_mm: float = INSERTION.lever_arm / MM,
    hold: bool = False,
) -> list[dict]:
    """The grid: arrays (square, or every rows x cols) x electronics x read-out x scheme."""
    from ..simulation.stability import SCHEMES
    from ..tactile.readout import READOUTS

    sizes = [v.integer("sizes", n, 2, 64) for n in v.real_sequence("sizes", sizes, 2, 64)]
    arrays = [(n, n) for n in sizes] if square else [(r, c) for r in sizes for c in sizes]
    return [
        {
            "rows": r,
            "cols": c,
            "electronics": e,
            "readout": m,
            "scheme": s,
            "chamfer_mm": float(chamfer_mm),
            "lever_arm_mm": float(lever_arm_mm),
            "hold": bool(hold),
        }
        for r, c in arrays
        for e in ("paper", "improved")
        for m in READOUTS
        for s in SCHEMES
    ]


def design_tradeoff(
    sizes: Sequence[int] = SIZES,
    *,
    square: bool = True,
    chamfer_mm: float = PEG.chamfer / MM,
    lever_arm_mm: float = INSERTION.lever_arm / MM,
    target: float = TARGET,
    hold: bool = False,
    scheduler: str | None = None,
    workers: int = 2,
    cache_dir: str | None = None,
    progress: bool = True,
) -> DesignTradeoff:
    """Evaluate the design grid on Dask and return the trade-off.

    Parameters
    ----------
    sizes : sequence of int
        Elements per side (2..64).
    square : bool
        Square arrays only (else every rows x cols pair).
    chamfer_mm, lever_arm_mm : float
        The task (default the paper's 0.5 mm chamfer and 44.96 mm lever arm).
    target : float
        Insertion probability to reach, in (0, 1).
    hold : bool
        Include the controller's hold error in P(success) (a grasp simulation per rate).
    scheduler, workers, cache_dir, progress
        As in :func:`tactstiff.sweep.run_sweep` (default a 2-worker LocalCluster).

    Returns
    -------
    DesignTradeoff
    """
    from .. import design
    from ..sweep import run_sweep

    chamfer = v.scalar_in("chamfer_mm", chamfer_mm, 0.0, 20.0)
    lever = v.scalar_in("lever_arm_mm", lever_arm_mm, 1.0, 1000.0)
    goal = float(v.in_open_interval("target", v.scalar("target", target), 0.0, 1.0))
    points = design_points(
        sizes,
        square=v.flag("square", square),
        chamfer_mm=chamfer,
        lever_arm_mm=lever,
        hold=v.flag("hold", hold),
    )
    result = run_sweep(
        design.evaluate,
        points,
        chunk_size=6,
        cache_dir=cache_dir,
        key="design-v4",
        scheduler=scheduler,
        workers=workers,
        progress=progress,
    )
    table = {k: np.asarray(col) for k, col in result.columns().items()}
    parameters = {
        "sizes": [int(n) for n in sizes],
        "square": square,
        "chamfer_mm": chamfer,
        "lever_arm_mm": lever,
        "target": goal,
        "coverage_mm": design.COVERAGE_MM,
        "contacts": design.CONTACTS,
        "seeds": design.SEEDS,
        "success_trials": design.SUCCESS_TRIALS,
        "p_success": "with the hold error (paper's sensor at each rate)"
        if hold
        else "from touch alone: the controller's hold error is not included",
    }
    return DesignTradeoff(table, goal, chamfer, lever, parameters)
