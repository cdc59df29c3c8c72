"""The design study: which tactile array, read how fast, with which scheme (Sec. 5.2, 6).

A grid of arrays (rows x cols over the paper's 16 mm square), electronics (the paper's and
the improved, :mod:`tactstiff.tactile.readout`), read-out (serial or row-parallel) and
Sec. 5.2 control scheme, each point evaluated by :func:`tactstiff.design.evaluate` and the
grid run by :func:`tactstiff.sweep.run_sweep` (Dask, cached and resumable; or in this
process). :func:`design_tradeoff_figure` is the small grid ``make figures`` draws.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import partial
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import validation as v
from ..params import INSERTION, MM
from ..setup import current, reference_name

if TYPE_CHECKING:
    from ..plots.style import Figure
    from ..simulation.stability import StiffnessLimits

SIZES = (4, 5, 6, 8, 12, 16, 24, 32)
"""Elements per side of the square arrays of the default grid."""

FIGURE_SIZES = (4, 5, 6, 7, 8, 10, 12, 16, 24, 32)
"""Elements per side of the square arrays ``make figures`` draws."""

FIGURE_SCHEME = "tactile_filtered"
"""The control scheme of the figure's stiffness map: (a), the filtered centroid of Fig. 6,
whose limit depends most on the rate ((b) and (c) reach the servo loop's limit)."""

TARGET = INSERTION.success_target
"""First-attempt insertion probability a design must reach (by its lower 95 % bound): the
paper's task's one target (:attr:`tactstiff.params.Insertion.success_target`, 0.95); the
study uses the setup in force's, :func:`success_target`."""


def success_target() -> float:
    """The insertion probability a design must reach (by its lower 95 % bound): the task's
    :attr:`~tactstiff.params.Insertion.success_target` in the setup in force
    (:func:`tactstiff.setup.current`; the paper's 0.95, :data:`TARGET`)."""
    return current().insertion.success_target


def _reference_array() -> tuple[int, int]:
    """Rows and cols of the configured array (the setup in force's; the paper's 8 x 8)."""
    array = current().tactile_array
    return (array.rows, array.cols)


MIN_RATE_HZ = 25.0
"""Slowest update rate a design may have, Hz: the paper's 25 Hz, the slowest rate the Sec. 5.2
controller ran with touch and its stability analysis covers (a slower array has no analysed
stable stiffness, and the coupled read-out model makes fine arrays that slow)."""


@dataclass(frozen=True)
class DesignTradeoff:
    """The resolution-rate trade-off over a grid of design points.

    Attributes
    ----------
    table : dict of str to numpy.ndarray
        One entry per point: the point's keys (``rows``, ``cols``, ``electronics``,
        ``readout``, ``scheme``, the task, ``hold``, ``stiffness_rates``) and every metric
        of :func:`tactstiff.design.evaluate`.
    target : float
        The insertion probability a design must reach (by the lower end of its interval).
    chamfer_mm, lever_arm_mm : float
        The task.
    parameters : dict
        The inputs, as written to the JSON sidecar.
    curves : dict of str to (numpy.ndarray, numpy.ndarray)
        ``"<electronics> <readout>"`` -> (elements per side, update rate in Hz): the
        read-out model over every whole size of the grid's span.
    stiffness_map : dict or None
        ``scheme``, ``rates_hz`` (the rate set of :func:`tactstiff.design.study_rates`)
        and ``k_max`` (N m/rad at each): the limit of every rate from one of them to the
        next (the rounding of :func:`tactstiff.design.analysis_rate`); None when the points
        use every analysable rate (the map would need them all).
    reference : (int, int)
        Rows and cols of the configured array (the paper's 8 x 8), marked in the figure;
        default: the setup in force's (:func:`tactstiff.setup.current`).
    min_rate_hz : float
        The slowest rate a design that meets may have (:data:`MIN_RATE_HZ`).
    reference_name : str
        How labels name the configured array (:func:`tactstiff.setup.reference_name`).
    """

    stem: ClassVar[str] = "design_tradeoff"
    table: dict
    target: float
    chamfer_mm: float
    lever_arm_mm: float
    parameters: dict
    curves: dict
    stiffness_map: dict | None = None
    reference: tuple[int, int] = field(default_factory=_reference_array)
    min_rate_hz: float = MIN_RATE_HZ
    reference_name: str = "the paper's"

    def columns(self) -> dict[str, Sequence]:
        """CSV table: one row per design point."""
        return dict(self.table)

    def meets(self) -> np.ndarray:
        """Which points reach :attr:`target` by the lower end of their interval at a rate of
        at least :attr:`min_rate_hz`."""
        t = self.table
        return (np.asarray(t["p_hull_low"]) >= self.target) & (
            np.asarray(t["rate_hz"]) >= self.min_rate_hz
        )

    def reason(self, design: dict) -> str:
        """Why a design of :meth:`designs` does not meet (empty when it does)."""
        why = []
        if design["p_low"] < self.target:
            why.append(f"P's lower end {design['p_low']:.4f} < {self.target:g}")
        if design["rate_hz"] < self.min_rate_hz:
            why.append(f"{design['rate_hz']:.3g} Hz < {self.min_rate_hz:g} Hz")
        return "; ".join(why)

    def designs(self) -> list[dict]:
        """One entry per array (rows, cols, electronics, readout), fewest elements first.

        Its pitch, rate, read-out noise, threshold, touch error, found fraction, P(success)
        (``p``) with its interval (``p_low``, ``p_high``: the hull of the t-interval over
        seeds and the Wilson interval), whether it meets the task (P and the rate floor), and
        ``k_max`` of every scheme.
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
                    "analysis_rate_hz": float(t["analysis_rate_hz"][i]),
                    "touch_tilt_deg": float(t["touch_tilt_deg"][i]),
                    "found_fraction": float(t["found_fraction"][i]),
                    "threshold": float(t["threshold"][i]),
                    "noise_counts": float(t["noise_counts"][i]),
                    "p": float(t["p_success"][i]),
                    "with_hold": bool(np.isfinite(t["p_with_hold"][i])),
                    "p_low": float(t["p_hull_low"][i]),
                    "p_high": float(t["p_hull_high"][i]),
                    "meets": bool(
                        t["p_hull_low"][i] >= self.target and t["rate_hz"][i] >= self.min_rate_hz
                    ),
                    "k_max": {},
                    "k_bounded": {},
                },
            )
            scheme = str(t["scheme"][i])
            entry["k_max"][scheme] = float(t["k_max"][i])
            entry["k_bounded"][scheme] = bool(np.isfinite(t["k_unstable"][i]))
        return sorted(designs.values(), key=lambda d: (d["elements"], -d["rate_hz"]))

    def pareto(self) -> list[dict]:
        """The designs that meet the task and that no other meeting design beats on all of:
        fewer elements, a higher update rate and a higher P (ties do not dominate)."""
        ds = [d for d in self.designs() if d["meets"]]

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
    chamfer_mm: float | None = None,
    lever_arm_mm: float | None = None,
    hold: bool = False,
    schemes: Sequence[str] | None = None,
    readouts: Sequence[str] | None = None,
    stiffness_rates: str = "analysable",
    readout_model: str = "coupled",
) -> list[dict]:
    """The grid: arrays (square, or every rows x cols) x electronics x read-out x scheme.

    ``schemes`` and ``readouts`` default to all (:data:`~tactstiff.simulation.stability.
    SCHEMES`, :data:`~tactstiff.tactile.readout.READOUTS`); ``stiffness_rates`` is the rate
    set of :func:`tactstiff.design.analysis_rate` (``"analysable"`` or ``"study"``);
    ``readout_model`` the read-out model of every point
    (:data:`~tactstiff.tactile.readout.READOUT_MODELS`); ``chamfer_mm`` and ``lever_arm_mm``,
    the task of every point, default to the setup in force's (:func:`tactstiff.setup.current`).
    """
    from ..design import STIFFNESS_RATES
    from ..simulation.stability import SCHEMES
    from ..tactile.readout import READOUT_MODELS, READOUTS

    s = current()
    chamfer_mm = s.peg.chamfer / MM if chamfer_mm is None else chamfer_mm
    lever_arm_mm = s.insertion.lever_arm / MM if lever_arm_mm is None else lever_arm_mm
    sizes = [v.integer("sizes", n, 2, 64) for n in v.real_sequence("sizes", sizes, 2, 64)]
    arrays = [(n, n) for n in sizes] if square else [(r, c) for r in sizes for c in sizes]
    schemes = _names("schemes", SCHEMES if schemes is None else schemes, SCHEMES)
    readouts = _names("readouts", READOUTS if readouts is None else readouts, READOUTS)
    rate_set = v.one_of("stiffness_rates", stiffness_rates, STIFFNESS_RATES)
    model = v.one_of("readout_model", readout_model, READOUT_MODELS)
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
            "stiffness_rates": rate_set,
            "readout_model": model,
        }
        for r, c in arrays
        for e in ("paper", "improved")
        for m in readouts
        for s in schemes
    ]


def _names(name: str, values, allowed: Sequence[str]) -> tuple[str, ...]:
    """A non-empty tuple of distinct names from ``allowed`` (one name alone is one)."""
    values = (values,) if isinstance(values, str) else values
    if not isinstance(values, (tuple, list)) or not values:
        raise ValueError(f"{name} must be a non-empty list of {', '.join(allowed)}")
    out = tuple(v.one_of(name, x, allowed) for x in values)
    if len(set(out)) != len(out):
        raise ValueError(f"{name} must not repeat a name (got {v.show(values)})")
    return out


def design_tradeoff(
    sizes: Sequence[int] = SIZES,
    *,
    square: bool = True,
    chamfer_mm: float | None = None,
    lever_arm_mm: float | None = None,
    target: float | None = None,
    hold: bool = False,
    schemes: Sequence[str] | None = None,
    readouts: Sequence[str] | None = None,
    stiffness_rates: str = "analysable",
    readout_model: str = "coupled",
    limits: StiffnessLimits | None = None,
    scheduler: str | None = None,
    workers: int = 2,
    cache_dir: str | None = None,
    progress: bool = True,
) -> DesignTradeoff:
    """Evaluate the design grid (on Dask, or in this process) and return the trade-off.

    Parameters
    ----------
    sizes : sequence of int
        Elements per side (2..64).
    square : bool
        Square arrays only (else every rows x cols pair).
    chamfer_mm, lever_arm_mm : float, optional
        The task, mm (default: the setup in force's peg chamfer and lever arm,
        :func:`tactstiff.setup.current`; the paper's 0.5 mm and 44.96 mm).
    target : float, optional
        Insertion probability to reach, in (0, 1), by the lower end of the interval
        (default: the setup in force's, :func:`success_target`).
    hold : bool
        Include the controller's hold error in P(success) (a grasp simulation per rate).
    schemes, readouts : sequence of str, optional
        The Sec. 5.2 schemes and the read-outs of the grid (default all of each).
    stiffness_rates : {"analysable", "study"}
        The rate set of :func:`tactstiff.design.analysis_rate`; with ``"study"`` the result
        has a stiffness map of scheme (a) over the rates (:attr:`DesignTradeoff.
        stiffness_map`), if (a) is in ``schemes``.
    readout_model : {"coupled", "decoupled"}
        How each design's rate follows from its size
        (:func:`tactstiff.tactile.readout.design_readout`; default the coupled model, where a
        smaller element integrates longer to keep the paper's signal to noise).
    limits : tactstiff.simulation.stability.StiffnessLimits, optional
        Stiffness brackets already computed (e.g. the pipeline's
        :func:`~tactstiff.simulation.stability.paper_stiffness_limits`): their (scheme,
        rate) pairs are not computed again (the rows are the same). Not with ``cache_dir``.
    scheduler, workers, cache_dir, progress
        As in :func:`tactstiff.sweep.run_sweep` (default a 2-worker LocalCluster;
        ``"inline"``: this process).

    Returns
    -------
    DesignTradeoff
    """
    from .. import design
    from ..sweep import run_sweep

    setup = current()
    chamfer_mm = setup.peg.chamfer / MM if chamfer_mm is None else chamfer_mm
    lever_arm_mm = setup.insertion.lever_arm / MM if lever_arm_mm is None else lever_arm_mm
    target = setup.insertion.success_target if target is None else target
    chamfer = v.scalar_in("chamfer_mm", chamfer_mm, 0.0, 20.0)
    lever = v.scalar_in("lever_arm_mm", lever_arm_mm, 1.0, 1000.0)
    goal = float(v.in_open_interval("target", v.scalar("target", target), 0.0, 1.0))
    points = design_points(
        sizes,
        square=v.flag("square", square),
        chamfer_mm=chamfer,
        lever_arm_mm=lever,
        hold=v.flag("hold", hold),
        schemes=schemes,
        readouts=readouts,
        stiffness_rates=stiffness_rates,
        readout_model=readout_model,
    )
    known = None
    if limits is not None:
        if cache_dir is not None:
            raise ValueError(
                "limits and cache_dir: give one (the cache identifies the function by name)"
            )
        known = design.known_limits(limits)
    from .. import tasks

    if known is None and tasks.carried(setup):
        # the configuration travels with every point (and keys the cache)
        points = tasks.with_config(points, setup.configuration)
        function = tasks.design_point
    else:  # the setup travels with the function (a setup built in code keys no cache)
        if cache_dir is not None:
            raise ValueError(
                "cache_dir needs a setup read from a configuration (Setup.load, "
                "Setup.from_config): a setup built in code does not key the cache"
            )
        function = partial(tasks.evaluate_in, setup, limits=known)
    result = run_sweep(
        function,
        points,
        chunk_size=6,
        cache_dir=cache_dir,
        key="design-v9",  # v9: per-design threshold, coupled read-out, hold per replicate
        scheduler=scheduler,
        workers=workers,
        progress=progress,
        validate=valid_row,
        prepare=partial(tasks.prepare_design, points[0]) if points[0]["hold"] else None,
    )
    table = {k: np.asarray(col) for k, col in result.columns().items()}
    used_schemes = tuple(dict.fromkeys(p["scheme"] for p in points))
    used_readouts = tuple(dict.fromkeys(p["readout"] for p in points))
    side = np.sqrt(table["elements"].astype(float))
    n = np.arange(int(np.floor(side.min())), int(np.ceil(side.max())) + 1)
    model = points[0]["readout_model"]
    curves = {}
    for e in ("paper", "improved"):
        for m in used_readouts:
            rates = [design.readout_of(int(k), int(k), e, m, model).rate_hz for k in n]
            curves[f"{e} {m}"] = (n.astype(float), np.array(rates))
    stiffness_map = None
    if points[0]["stiffness_rates"] == "study" and FIGURE_SCHEME in used_schemes:
        rates = np.array(design.study_rates())
        from ..simulation.usable import usable_at

        k = [design.limit_at(FIGURE_SCHEME, float(r), known)[0] for r in rates]
        usable = [usable_at(FIGURE_SCHEME, float(r))[0] for r in rates]
        stiffness_map = {
            "scheme": FIGURE_SCHEME,
            "rates_hz": rates,
            "k_max": np.array(k),
            "k_usable": np.array(usable),
        }
    parameters = {
        "sizes": [int(n) for n in sizes],
        "square": square,
        "chamfer_mm": chamfer,
        "lever_arm_mm": lever,
        "target": goal,
        "schemes": list(used_schemes),
        "readouts": list(used_readouts),
        "stiffness_rates": points[0]["stiffness_rates"],
        "readout_model": model,
        "threshold": "per design: tactstiff.design.calibrated_threshold (the smallest arc RMS "
        "of 0.05-0.6 on calibration seeds apart from the evaluation seeds)",
        "coverage_mm": design.coverage_mm(),
        "contacts": design.CONTACTS,
        "seeds": design.SEEDS,
        "success_trials_per_seed": design.SUCCESS_TRIALS,
        "p_success": "with the hold error: each replicate's deflection (calculated - "
        "desired) and jitter of the grasp simulated with the design's own array at its own "
        "rate, the touch error counted once (from the localisation)"
        if hold
        else "from touch alone: the controller's hold error is not included",
        "p_interval": "p_hull_low/high: the hull of the 95 % Student-t interval of the "
        "per-seed success fractions over the seeds (touch error's seed-to-seed variation "
        "and grasp sampling) and the 95 % Wilson interval of the pooled grasps",
        "min_rate_hz": MIN_RATE_HZ,
        "meets": "p_hull_low >= target and rate_hz >= min_rate_hz",
    }
    if stiffness_map is not None:
        parameters["stiffness_map"] = {
            "scheme": FIGURE_SCHEME,
            "rates_hz": stiffness_map["rates_hz"].tolist(),
            "k_max": stiffness_map["k_max"].tolist(),
            "k_usable": stiffness_map["k_usable"].tolist(),
            "k_usable_rule": "tactstiff.simulation.usable: 32 noisy full trials per gain, none "
            "dropped or slid, 3 sigma within half the chamfer's tilt allowance",
        }
    array = setup.tactile_array
    parameters["reference_array"] = {
        "name": reference_name(),
        "rows": array.rows,
        "cols": array.cols,
        "pitch_mm": array.pitch / MM,
        "scan_rate_hz": array.scan_rate,
        "improved_scan_rate_hz": array.improved_scan_rate,
    }
    return DesignTradeoff(
        table,
        goal,
        chamfer,
        lever,
        parameters,
        curves,
        stiffness_map,
        reference=(array.rows, array.cols),
        reference_name=reference_name(),
    )


def valid_row(row) -> bool:
    """Whether a (cached) design row is plausible: probabilities in [0, 1] with
    ``p_hull_low <= p_success <= p_hull_high``, a found fraction in [0, 1], a positive rate
    and pitch (an edited or corrupted cache row fails and is recomputed)."""
    p, low, high = (float(row[k]) for k in ("p_success", "p_hull_low", "p_hull_high"))
    found = float(row["found_fraction"])
    return bool(
        0.0 <= low <= p <= high <= 1.0
        and 0.0 <= found <= 1.0
        and float(row["rate_hz"]) > 0
        and float(row["pitch_mm"]) > 0
    )


def design_tradeoff_figure(limits: StiffnessLimits | None = None) -> DesignTradeoff:
    """The trade-off ``make figures`` draws, computed in this process in about 2 s.

    Square arrays of :data:`FIGURE_SIZES` elements per side over the 16 mm square, both
    electronics and read-outs, scheme (a) only, the configured task (the paper's 0.5 mm
    chamfer and 44.96 mm lever arm), P(success) from touch alone, and the stiffness limit at
    the study's rates (:func:`tactstiff.design.study_rates`: 25-500 Hz, rounded down; none
    below 25 Hz). ``make sweep`` runs the full grid.

    Parameters
    ----------
    limits : tactstiff.simulation.stability.StiffnessLimits, optional
        The Sec. 5.2 limits already computed (the pipeline passes
        :func:`~tactstiff.simulation.stability.paper_stiffness_limits`); only the servo
        rate's is then computed.

    Returns
    -------
    DesignTradeoff
    """
    return design_tradeoff(
        FIGURE_SIZES,
        schemes=(FIGURE_SCHEME,),
        stiffness_rates="study",
        limits=limits,
        scheduler="inline",
        progress=False,
    )
