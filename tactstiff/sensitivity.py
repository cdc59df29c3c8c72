"""Sensitivity of the Sec. 5 headline numbers to the assumed parameters: Morris, then Sobol.

The box is every :data:`tactstiff.params.ASSUMED` entry with ``sensitivity=True``, each over
its plausible range (:func:`box`). :func:`headlines` computes the Sec. 5 headline numbers
(:data:`HEADLINES`) at one point of the box; :func:`morris` screens all of the box's
parameters (SALib's Morris elementary effects), :func:`sobol` estimates first-order and total
Sobol indices (Saltelli sampling) over the few that matter, and :func:`sensitivity` runs both
with the headlines' nominal values and ranges over the box. Every point is evaluated through
:func:`tactstiff.sweep.run_sweep` (inline by default, optionally cached and resumable).

How each parameter reaches the headlines:

* the ``SIMULATION`` fields enter the simulated grasp (:func:`tactstiff.simulation.
  scenario.simulate`) and the stability brackets
  (:func:`tactstiff.simulation.stability.max_stable_stiffness`);
* ``CONTACT.friction`` is the trials' tip-handle friction ``mu`` (:func:`~tactstiff.
  simulation.scenario.make_trials`) and the friction of the insertion Monte Carlo
  (:func:`tactstiff.budget.success_rate`); the stability brackets take the configured
  friction (:func:`~tactstiff.simulation.scenario.default_mu`) and cannot be given another
  one, so the six ``kmax`` headlines do not see it (:data:`NOTES`);
* ``TACTILE_MODEL.noise_counts`` enters only the touch error of the two insertion
  probabilities (:func:`tactstiff.tactile.orientation_error_from_touch` with that noise): the
  simulated trials here are noise-free.

Nominal values are read when a point is evaluated, never copied: a point gives only the
parameters it varies, the others take the values in force (the setup in force,
:func:`tactstiff.setup.current`; a sweep's workers evaluate under the caller's setup).

The box and the headlines at a point are in :mod:`tactstiff.headlines` (re-exported here);
this module holds the designs over the box, their sweeps and the study's result.
"""

from __future__ import annotations

import functools
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TextIO

import numpy as np

from .headlines import (
    HEADLINE_LABELS,
    HEADLINES,
    INSERTION_SEED,
    INSERTION_TRIALS,
    KMAX_SCHEMES,
    MIN_LATENCY_FRAMES,
    NOTES,
    RATES_HZ,
    TOUCH_SEED,
    box,
    headlines,
    key,
    nominal_point,
    nominal_value,
    problem,
)
from .seeds import identity_seed
from .setup import PAPER_SETUP, Setup, current, using
from .sweep import INLINE, run_sweep

__all__ = [
    "ANALYSIS_SEED",
    "BRACKET",
    "CONF_LEVEL",
    "HEADLINES",
    "HEADLINE_LABELS",
    "INSERTION_SEED",
    "INSERTION_TRIALS",
    "KMAX_SCHEMES",
    "MIN_LATENCY_FRAMES",
    "MORRIS_SEED",
    "NOTES",
    "RATES_HZ",
    "SOBOL_SEED",
    "SWEEP_KEY",
    "TOUCH_SEED",
    "MorrisResult",
    "SensitivityResult",
    "SobolResult",
    "box",
    "box_fractions",
    "headlines",
    "important_parameters",
    "key",
    "morris",
    "nominal_point",
    "problem",
    "sensitivity",
    "sobol",
]

MORRIS_SEED = identity_seed("sensitivity", "morris")
SOBOL_SEED = identity_seed("sensitivity", "sobol")
ANALYSIS_SEED = identity_seed("sensitivity", "bootstrap")
"""Seeds of the Morris design, the Saltelli design and the analyses' bootstrap intervals."""

CONF_LEVEL = 0.95
"""Level of the bootstrap intervals of the indices."""

SWEEP_KEY = "tactstiff.sensitivity headlines 3"
"""Version of :func:`headlines` in the sweep cache's key (with the parameters in force); 3:
Fig. 6 latched after the squeeze, P(insertion) counts jamming."""


# --- sweeps ----------------------------------------------------------------------------------


def _sweep_key() -> str:
    """The cache key: :data:`SWEEP_KEY` and every parameter in force (a changed nominal, in the
    box or not, recomputes): the simulation, tactile model and contact of the setup in force
    and, when any other part differs from the paper's, every part (so the paper's key is
    unchanged)."""
    s = current()
    state = [repr(s.simulation), repr(s.tactile_model), repr(s.contact)]
    rest = s.replace(
        simulation=PAPER_SETUP.simulation,
        tactile_model=PAPER_SETUP.tactile_model,
        contact=PAPER_SETUP.contact,
    )
    if not rest.is_paper:
        state += [repr(part) for part in s.parameters()]
    return f"{SWEEP_KEY} {identity_seed(*state)}"


def _headlines_in(setup: Setup, point: Mapping[str, float]) -> dict[str, float]:
    """:func:`headlines` at ``point`` under ``setup`` (a sweep's worker process starts with
    the paper's setup in force)."""
    with using(setup):
        return headlines(point)


def _headlines_function():
    """:func:`headlines` bound to the setup in force, for :func:`tactstiff.sweep.run_sweep`:
    picklable, and named as :func:`headlines` (the sweep cache's identity)."""
    function = functools.update_wrapper(functools.partial(_headlines_in, current()), headlines)
    function.__module__ = __name__  # the cache's identity: tactstiff.sensitivity.headlines
    return function


def _evaluate(
    names: Sequence[str],
    x: np.ndarray,
    *,
    cache_dir: str | os.PathLike | None,
    scheduler: str | None,
    workers: int,
    progress: bool,
    stream: TextIO | None,
) -> tuple[np.ndarray, float]:
    """``(n, H)`` headlines at the rows of ``x`` (columns ``names``; every other box parameter
    at its value in force), and the sweep's wall-clock time, s."""
    fixed = nominal_point()
    points = []
    for row in x:
        point = dict(fixed)
        point.update({n: float(value) for n, value in zip(names, row, strict=True)})
        points.append(point)
    result = run_sweep(
        _headlines_function(),
        points,
        cache_dir=cache_dir,
        key=_sweep_key(),
        scheduler=scheduler,
        workers=workers,
        progress=progress,
        stream=stream,
    )
    y = np.array(
        [[float(row.get(h, math.nan)) for h in HEADLINES] for row in result.rows], dtype=float
    )
    return y, float(result.elapsed_s)


def _designed(
    parameters: Sequence[str] | None, draw, sweep: dict
) -> tuple[dict, np.ndarray, np.ndarray, float]:
    """A design over ``parameters`` and its headlines: ``(problem, x, y, elapsed_s)``, with
    ``x = draw(problem)`` and ``y`` from :func:`_evaluate` (``sweep``: its options)."""
    prob = problem(parameters)
    x = draw(prob)
    y, elapsed = _evaluate(tuple(prob["names"]), x, **sweep)
    return prob, x, y, elapsed


def _per_headline(
    y: np.ndarray, block: int, p: int, analyse, keys: tuple[str, ...]
) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Indices ``keys`` per headline: ``y``'s column cut into blocks of ``block`` points
    (a Morris trajectory, a Saltelli base sample), the blocks with a NaN dropped for that
    headline only, ``analyse(keep, values)`` on the rest (None: left NaN). Returns the
    ``(H, p)`` arrays and the blocks used per headline."""
    out = {k: np.full((len(HEADLINES), p), np.nan) for k in keys}
    used = np.zeros(len(HEADLINES), dtype=int)
    for h in range(len(HEADLINES)):
        blocks = y[:, h].reshape(-1, block)
        keep = np.isfinite(blocks).all(axis=1)
        used[h] = int(keep.sum())
        if used[h] < 2:
            continue
        res = analyse(keep, blocks[keep].ravel())
        if res is not None:
            for k in keys:
                out[k][h] = res[k]
    return out, used


@dataclass(frozen=True)
class MorrisResult:
    """Morris screening of the headlines over the box (:func:`morris`).

    Arrays are ``(H, P)`` over :data:`HEADLINES` and the parameters unless stated.

    Attributes
    ----------
    parameters : tuple of str
        Point keys of the screened parameters, ``P`` of them.
    headlines : tuple of str
        :data:`HEADLINES`' names, ``H`` of them.
    mu_star, mu_star_conf : numpy.ndarray
        Mean absolute elementary effect (headline units per full range of the parameter:
        SALib's effects on the unit-scaled box) and its 95 % bootstrap half-width.
    mu, sigma : numpy.ndarray
        Mean (signed) elementary effect and the standard deviation of the effects.
    x : numpy.ndarray
        ``(n, P)``: the design, ``r (P + 1)`` points.
    y : numpy.ndarray
        ``(n, H)``: the headlines at each point (NaN where it failed).
    r : int
        Trajectories.
    used_trajectories : numpy.ndarray
        ``(H,)``: trajectories analysed per headline (a trajectory with a NaN is dropped for
        that headline).
    num_levels, seed : int
        Grid levels and the design's seed.
    elapsed_s : float
        Wall-clock time of the evaluations, s.
    """

    parameters: tuple[str, ...]
    headlines: tuple[str, ...]
    mu_star: np.ndarray
    mu_star_conf: np.ndarray
    mu: np.ndarray
    sigma: np.ndarray
    x: np.ndarray
    y: np.ndarray
    r: int
    used_trajectories: np.ndarray
    num_levels: int
    seed: int
    elapsed_s: float

    @property
    def failed_points(self) -> int:
        """Points at which at least one headline is NaN."""
        return int(np.count_nonzero(~np.isfinite(self.y).all(axis=1)))


def morris(
    r: int = 8,
    *,
    parameters: Sequence[str] | None = None,
    num_levels: int = 4,
    seed: int = MORRIS_SEED,
    cache_dir: str | os.PathLike | None = None,
    scheduler: str | None = INLINE,
    workers: int = 2,
    progress: bool = True,
    stream: TextIO | None = None,
) -> MorrisResult:
    """Morris screening (elementary effects) of every headline over the box.

    ``SALib.sample.morris.sample(problem, N=r, num_levels, seed)``: ``r (P + 1)`` points
    (120 for the 14 parameters at ``r = 8``), evaluated by :func:`headlines` through
    :func:`tactstiff.sweep.run_sweep`, then ``SALib.analyze.morris.analyze`` per headline. A
    trajectory with a NaN headline is dropped for that headline only. About 0.8 s per point
    inline: some 100 s at the defaults.

    Parameters
    ----------
    r : int
        Trajectories, >= 2.
    parameters : sequence of str, optional
        Point keys of the parameters to screen (default the whole box); the others stay at
        the values in force.
    num_levels : int
        Levels of the Morris grid (even, >= 2).
    seed : int
        Seed of the design.
    cache_dir : path, optional
        Cache of the sweep (resumable; keyed by the parameters in force).
    scheduler : str, optional
        :func:`~tactstiff.sweep.run_sweep`'s scheduler: ``"inline"`` (default), None for a
        local cluster, or an address.
    workers : int
        Workers of a local cluster.
    progress : bool
        Progress lines of the sweep.
    stream : text file, optional
        Where the progress goes (default ``sys.stderr``).

    Returns
    -------
    MorrisResult
    """
    from SALib.analyze import morris as analyze
    from SALib.sample import morris as sample

    r = int(r)
    if r < 2:
        raise ValueError(f"r must be at least 2 trajectories (got {r})")
    sweep = dict(
        cache_dir=cache_dir, scheduler=scheduler, workers=workers, progress=progress, stream=stream
    )
    prob, x, y, elapsed = _designed(
        parameters,
        lambda prob: sample.sample(prob, N=r, num_levels=num_levels, seed=int(seed)),
        sweep,
    )
    names = tuple(prob["names"])
    p = len(names)

    def analyse(keep: np.ndarray, values: np.ndarray) -> dict | None:
        xs = x.reshape(r, p + 1, p)[keep].reshape(-1, p)
        return analyze.analyze(
            prob, xs, values, conf_level=CONF_LEVEL, num_levels=num_levels, seed=ANALYSIS_SEED
        )

    idx, used = _per_headline(y, p + 1, p, analyse, ("mu_star", "mu_star_conf", "mu", "sigma"))
    return MorrisResult(
        parameters=names,
        headlines=tuple(HEADLINES),
        **idx,
        x=x,
        y=y,
        r=r,
        used_trajectories=used,
        num_levels=int(num_levels),
        seed=int(seed),
        elapsed_s=elapsed,
    )


def important_parameters(
    screening: MorrisResult, top: int = 4, max_parameters: int = 5
) -> tuple[str, ...]:
    """The parameters that matter: the union over the headlines of each one's ``top`` by Morris
    ``mu_star``, at most ``max_parameters`` of them.

    When the union is larger, the parameters are ranked by their best rank over the headlines
    (a headline's first parameter before any second), ties broken by the sum over the
    headlines of ``mu_star`` over that headline's largest ``mu_star``.

    Parameters
    ----------
    screening : MorrisResult
    top : int
        Parameters per headline, >= 1.
    max_parameters : int
        Most parameters returned, >= 1.

    Returns
    -------
    tuple of str
        Point keys, most important first.
    """
    top, max_parameters = int(top), int(max_parameters)
    if top < 1 or max_parameters < 1:
        raise ValueError(f"top and max_parameters must be >= 1 (got {top}, {max_parameters})")
    names = screening.parameters
    best = np.full(len(names), np.inf)
    weight = np.zeros(len(names))
    for row in screening.mu_star:
        if not np.isfinite(row).any() or np.nanmax(row) <= 0:
            continue
        score = np.where(np.isfinite(row), row, -1.0)
        order = np.argsort(-score, kind="stable")
        for rank, j in enumerate(order[:top]):
            if score[j] > 0:
                best[j] = min(best[j], rank)
        weight += np.where(np.isfinite(row), row, 0.0) / np.nanmax(row)
    chosen = [j for j in range(len(names)) if np.isfinite(best[j])]
    chosen.sort(key=lambda j: (best[j], -weight[j], j))
    if not chosen:
        raise ValueError("no parameter has a finite, non-zero Morris effect on any headline")
    return tuple(names[j] for j in chosen[:max_parameters])


@dataclass(frozen=True)
class SobolResult:
    """First-order and total Sobol indices of the headlines (:func:`sobol`).

    Arrays are ``(H, Q)`` over :data:`HEADLINES` and the varied parameters unless stated.

    Attributes
    ----------
    parameters : tuple of str
        Point keys of the varied parameters, ``Q`` of them (the rest of the box at the
        values in force).
    headlines : tuple of str
        :data:`HEADLINES`' names.
    s1, s1_conf, st, st_conf : numpy.ndarray
        First-order and total indices and their 95 % bootstrap half-widths; NaN for a
        headline that does not vary over the samples (the indices are undefined).
    x : numpy.ndarray
        ``(n, Q)``: the Saltelli design, ``N (Q + 2)`` points.
    y : numpy.ndarray
        ``(n, H)``: the headlines (NaN where it failed).
    n : int
        Base samples ``N``.
    used_samples : numpy.ndarray
        ``(H,)``: base samples analysed per headline (a block of ``Q + 2`` points with a NaN
        is dropped for that headline).
    seed : int
        Seed of the design.
    elapsed_s : float
        Wall-clock time of the evaluations, s.
    """

    parameters: tuple[str, ...]
    headlines: tuple[str, ...]
    s1: np.ndarray
    s1_conf: np.ndarray
    st: np.ndarray
    st_conf: np.ndarray
    x: np.ndarray
    y: np.ndarray
    n: int
    used_samples: np.ndarray
    seed: int
    elapsed_s: float

    @property
    def failed_points(self) -> int:
        """Points at which at least one headline is NaN."""
        return int(np.count_nonzero(~np.isfinite(self.y).all(axis=1)))

    @property
    def constant(self) -> tuple[str, ...]:
        """Headlines that do not vary over the design (their indices are NaN)."""
        out = []
        for h, name in enumerate(self.headlines):
            col = self.y[:, h][np.isfinite(self.y[:, h])]
            if col.size == 0 or np.ptp(col) <= 1e-12 * max(1.0, float(np.abs(col).max())):
                out.append(name)
        return tuple(out)


def sobol(
    parameters: Sequence[str] | None = None,
    *,
    screening: MorrisResult | None = None,
    top: int = 4,
    max_parameters: int = 5,
    n: int = 32,
    seed: int = SOBOL_SEED,
    cache_dir: str | os.PathLike | None = None,
    scheduler: str | None = INLINE,
    workers: int = 2,
    progress: bool = True,
    stream: TextIO | None = None,
) -> SobolResult:
    """First-order and total Sobol indices of every headline over the parameters that matter.

    ``SALib.sample.sobol.sample(problem, n, calc_second_order=False, seed)``: ``n (Q + 2)``
    points (224 for 5 parameters at ``n = 32``), evaluated by :func:`headlines`, then
    ``SALib.analyze.sobol.analyze(..., calc_second_order=False, conf_level=0.95, seed)`` per
    headline. A base sample whose block has a NaN is dropped for that headline only. About
    0.8 s per point inline: some 3 minutes at the defaults.

    Parameters
    ----------
    parameters : sequence of str, optional
        Point keys of the parameters to vary; default :func:`important_parameters` of
        ``screening`` (``top`` per headline, at most ``max_parameters``).
    screening : MorrisResult, optional
        The Morris screening that picks the parameters (default :func:`morris` at its
        defaults, with the same ``cache_dir`` and scheduler) when ``parameters`` is None.
    top, max_parameters : int
        See :func:`important_parameters`.
    n : int
        Base samples, a power of 2, >= 2.
    seed : int
        Seed of the design (scrambled Sobol' sequence).
    cache_dir, scheduler, workers, progress, stream
        As for :func:`morris`.

    Returns
    -------
    SobolResult
    """
    from SALib.analyze import sobol as analyze
    from SALib.sample import sobol as sample

    n = int(n)
    if n < 2 or n & (n - 1):
        raise ValueError(f"n must be a power of 2, at least 2 (got {n})")
    sweep = dict(
        cache_dir=cache_dir, scheduler=scheduler, workers=workers, progress=progress, stream=stream
    )
    if parameters is None:
        if screening is None:
            screening = morris(**sweep)
        parameters = important_parameters(screening, top, max_parameters)
    prob, x, y, elapsed = _designed(
        parameters,
        lambda prob: sample.sample(prob, n, calc_second_order=False, seed=int(seed)),
        sweep,
    )
    names = tuple(prob["names"])
    q = len(names)

    def analyse(keep: np.ndarray, values: np.ndarray) -> dict | None:
        if np.ptp(values) <= 1e-12 * max(1.0, float(np.abs(values).max())):
            return None  # a constant headline: the indices are undefined
        with np.errstate(divide="ignore", invalid="ignore"):
            res = analyze.analyze(
                prob, values, calc_second_order=False, conf_level=CONF_LEVEL, seed=ANALYSIS_SEED
            )
        return {
            "s1": res["S1"],
            "s1_conf": res["S1_conf"],
            "st": res["ST"],
            "st_conf": res["ST_conf"],
        }

    idx, used = _per_headline(y, q + 2, q, analyse, ("s1", "s1_conf", "st", "st_conf"))
    return SobolResult(
        parameters=names,
        headlines=tuple(HEADLINES),
        **idx,
        x=x,
        y=y,
        n=n,
        used_samples=used,
        seed=int(seed),
        elapsed_s=elapsed,
    )


# --- both, with the headlines' nominal values and ranges --------------------------------------


@dataclass(frozen=True)
class SensitivityResult:
    """The headlines' nominal values, their ranges over the box, and their sensitivities.

    Arrays are ``(H,)`` over :data:`HEADLINES` unless stated.

    Attributes
    ----------
    headlines : tuple of str
        :data:`HEADLINES`' names.
    units : tuple of str
        Their units.
    nominal : numpy.ndarray
        Each headline at the values in force.
    range_low, range_high : numpy.ndarray
        Smallest and largest value over every evaluated point (Morris and Sobol; NaN
        ignored).
    p05, p95 : numpy.ndarray
        The 5th and 95th percentiles over the same points.
    box : tuple of str
        Point keys of the box's parameters, ``P`` of them.
    bounds : numpy.ndarray
        ``(P, 2)``: their plausible ranges.
    box_nominal : numpy.ndarray
        ``(P,)``: their values in force.
    box_units : tuple of str
        Their units.
    morris : MorrisResult
    sobol : SobolResult
    notes : tuple of str
        What the study cannot vary (:data:`NOTES`) and how failed points were handled.
    """

    headlines: tuple[str, ...]
    units: tuple[str, ...]
    nominal: np.ndarray
    range_low: np.ndarray
    range_high: np.ndarray
    p05: np.ndarray
    p95: np.ndarray
    box: tuple[str, ...]
    bounds: np.ndarray
    box_nominal: np.ndarray
    box_units: tuple[str, ...]
    morris: MorrisResult
    sobol: SobolResult
    notes: tuple[str, ...]

    @property
    def points(self) -> int:
        """Points evaluated (Morris and Sobol; the nominal point not counted)."""
        return int(self.morris.y.shape[0] + self.sobol.y.shape[0])

    @property
    def failed_points(self) -> int:
        """Points of either design at which at least one headline is NaN."""
        return self.morris.failed_points + self.sobol.failed_points


def sensitivity(
    r: int = 8,
    n: int = 32,
    *,
    sobol_parameters: Sequence[str] | None = None,
    top: int = 4,
    max_parameters: int = 5,
    cache_dir: str | os.PathLike | None = None,
    scheduler: str | None = INLINE,
    workers: int = 2,
    progress: bool = True,
    stream: TextIO | None = None,
) -> SensitivityResult:
    """Morris over the box, then Sobol over the parameters that matter, with the headlines'
    nominal values and their ranges over the box.

    At the defaults 120 Morris points and ``32 (Q + 2)`` Sobol points (224 for ``Q = 5``), each
    about 0.8 s inline (measured): some 5 minutes in all, less from a warm ``cache_dir``.

    Parameters
    ----------
    r : int
        Morris trajectories (:func:`morris`).
    n : int
        Sobol base samples (:func:`sobol`).
    sobol_parameters : sequence of str, optional
        The Sobol parameters (default :func:`important_parameters` of the screening).
    top, max_parameters : int
        See :func:`important_parameters`.
    cache_dir, scheduler, workers, progress, stream
        As for :func:`morris`.

    Returns
    -------
    SensitivityResult
    """
    sweep = {
        "cache_dir": cache_dir,
        "scheduler": scheduler,
        "workers": workers,
        "progress": progress,
        "stream": stream,
    }
    screening = morris(r, **sweep)
    indices = sobol(
        sobol_parameters,
        screening=screening,
        top=top,
        max_parameters=max_parameters,
        n=n,
        **sweep,
    )
    nominal = headlines(nominal_point())
    y = np.vstack([screening.y, indices.y])
    with np.errstate(all="ignore"):
        finite = [y[:, h][np.isfinite(y[:, h])] for h in range(y.shape[1])]
        low = np.array([c.min() if c.size else np.nan for c in finite])
        high = np.array([c.max() if c.size else np.nan for c in finite])
        p05 = np.array([np.percentile(c, 5) if c.size else np.nan for c in finite])
        p95 = np.array([np.percentile(c, 95) if c.size else np.nan for c in finite])
    parts = box()
    notes = [
        *NOTES,
        f"{screening.failed_points} of {screening.y.shape[0]} Morris points and "
        f"{indices.failed_points} of {indices.y.shape[0]} Sobol points have a NaN headline; "
        "their trajectory (Morris) or base-sample block (Sobol) is dropped for that headline "
        "only, never replaced",
    ]
    if indices.constant:
        notes.append(
            "constant over the Sobol design (indices undefined, NaN): "
            + ", ".join(indices.constant)
        )
    return SensitivityResult(
        headlines=tuple(HEADLINES),
        units=tuple(HEADLINES.values()),
        nominal=np.array([nominal[h] for h in HEADLINES], dtype=float),
        range_low=low,
        range_high=high,
        p05=p05,
        p95=p95,
        box=tuple(key(a) for a in parts),
        bounds=np.array([[a.low, a.high] for a in parts], dtype=float),
        box_nominal=np.array([nominal_value(a) for a in parts], dtype=float),
        box_units=tuple(a.unit for a in parts),
        morris=screening,
        sobol=indices,
        notes=tuple(notes),
    )


BRACKET = 1.05
"""Ratio by which two stiffness limits must differ to count as ordered (the brackets of
:func:`tactstiff.simulation.stability.max_stable_stiffness` are 5 % wide)."""


def box_fractions(result: SensitivityResult) -> dict[str, dict[str, float]]:
    """Over the evaluated points of the box, how often each Sec. 5 statement holds.

    The points are every Morris point (all box parameters on a 4-level grid) and every
    Saltelli point (the Sobol parameters, the rest nominal); a point where a statement's
    headlines are NaN does not count.

    Returns
    -------
    dict
        Statement -> ``{"fraction": f, "points": n}``: ``order_25`` and ``order_200``, the
        paper's (a) < (b) < (c) (each by more than :data:`BRACKET`); ``b_faster_stiffer`` and
        ``a_faster_stiffer``, the 200 Hz limit above the 25 Hz one; ``c_rate_free``, (c) the
        same at 25 and 200 Hz (within 5 %); ``a_limits_most``, (a) below a quarter of (c) at
        both rates; ``prelift_near_6_5``, the
        pre-lift tilt within 1 deg of the paper's "about 6.5"; ``error_persists``, a kinematic
        error of more than 1 deg over the final hold without touch; ``fig6_upright``,
        ``|Fig. 6 residual| < 0.5 deg``; ``inserts_25`` and ``inserts_200``, P(insertion)
        at least the task's target (:attr:`tactstiff.params.Insertion.success_target` of the
        setup in force, :func:`tactstiff.setup.current`).
    """
    y = np.vstack([result.morris.y, result.sobol.y])
    col = {name: y[:, i] for i, name in enumerate(result.headlines)}
    target = current().insertion.success_target

    def order(rate: int) -> np.ndarray:
        a, b, c = (col[f"kmax_{s}_{rate}"] for s in "abc")
        return (a * BRACKET < b) & (b * BRACKET < c)

    tests = {
        "order_25": (order(25), ("kmax_a_25", "kmax_b_25", "kmax_c_25")),
        "order_200": (order(200), ("kmax_a_200", "kmax_b_200", "kmax_c_200")),
        "b_faster_stiffer": (
            col["kmax_b_200"] > BRACKET * col["kmax_b_25"],
            ("kmax_b_25", "kmax_b_200"),
        ),
        "a_faster_stiffer": (
            col["kmax_a_200"] > BRACKET * col["kmax_a_25"],
            ("kmax_a_25", "kmax_a_200"),
        ),
        "c_rate_free": (
            np.abs(col["kmax_c_200"] / col["kmax_c_25"] - 1) < BRACKET - 1,
            ("kmax_c_25", "kmax_c_200"),
        ),
        "a_limits_most": (
            (col["kmax_a_25"] < 0.25 * col["kmax_c_25"])
            & (col["kmax_a_200"] < 0.25 * col["kmax_c_200"]),
            ("kmax_a_25", "kmax_c_25", "kmax_a_200", "kmax_c_200"),
        ),
        "prelift_near_6_5": (np.abs(col["prelift_tilt_deg"] - 6.5) <= 1.0, ("prelift_tilt_deg",)),
        "error_persists": (col["persisting_error_deg"] > 1.0, ("persisting_error_deg",)),
        "fig6_upright": (np.abs(col["fig6_residual_deg"]) < 0.5, ("fig6_residual_deg",)),
        "inserts_25": (col["p_insert_25"] >= target, ("p_insert_25",)),
        "inserts_200": (col["p_insert_200"] >= target, ("p_insert_200",)),
    }
    out = {}
    for name, (holds, needs) in tests.items():
        valid = np.all(np.isfinite(np.column_stack([col[n] for n in needs])), axis=1)
        n = int(valid.sum())
        out[name] = {"fraction": float(holds[valid].mean()) if n else math.nan, "points": n}
    return out
