"""The stiffness limits of Sec. 5.2: the largest stable rotational stiffness per scheme and
tactile rate, bracketed from the Floquet analysis of the full simulated loop (:mod:`.floquet`).

:func:`max_stable_stiffness` brackets the gain at which the held grasp's spectral radius
crosses 1 to 5 % (:class:`StiffnessLimits`); :func:`paper_stiffness_limits` is that for the
paper's three schemes at :data:`~.hold.RATES_HZ`, cached per setup in the process and on disk
beside the derivations. :data:`STABILITY_CRITERION` states the criterion for the sidecars.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..params import SimulationModel
from ..setup import current, per_setup
from ..validation import as_real
from .axis import gain_bracket
from .floquet import EQUILIBRIUM_TOLERANCE, check_rate, growth, predict, sweep
from .hold import RATES_HZ, SCHEMES, session
from .physics import check_model, choice, describe, scalar, whole
from .sensing import SCAN, ScanTiming

GAIN_RANGE = (0.03, 30.0)
"""Gains the stability bracket searches, N m/rad."""

BRACKET_RATIO = 1.05
"""Each stiffness limit is bracketed to 5 %: ``k_max_high / k_max_low <= 1.05``."""


@dataclass(frozen=True)
class StiffnessLimits:
    """Largest stable rotational stiffness per scheme and tactile rate (N m/rad, Sec. 5.2).

    Stable: every perturbation of the noise-free held grasp decays (:func:`~.floquet.loop_growth`).

    Attributes
    ----------
    schemes : tuple of str
        Scheme names (:data:`SCHEMES`), ``S`` of them.
    rates : (R,) array
        Tactile rates, Hz.
    k_max : (S, R) array
        Lower end of each bracket: the largest gain found stable, every grid gain below it
        stable too.
    k_unstable : (S, R) array
        Upper end: the smallest gain found unstable (``k_unstable / k_max <= 1.05``); inf
        where every gain searched was stable (then ``radius_high`` and ``frequency_hz`` are
        NaN).
    radius_low, radius_high : (S, R) arrays
        Spectral radius per frame at the two ends (< 1 and >= 1; NaN at an end where no
        equilibrium was found, far beyond the limit).
    frequency_hz : (S, R) array
        Frequency of the mode that goes unstable, at ``k_unstable``, Hz.
    restabilises : (S, R) bool array
        Whether a gain of the initial grid above ``k_unstable`` was stable again.
    grid : (G,) array
        The initial geometric grid of gains, N m/rad.
    grid_radius : (S, R, G) array
        Radius per frame on that grid; NaN at a gain so far beyond the limit that the
        equilibrium's Newton iteration left the region where the period map is smooth (no
        equilibrium: unstable).
    """

    schemes: tuple
    rates: np.ndarray
    k_max: np.ndarray
    k_unstable: np.ndarray
    radius_low: np.ndarray
    radius_high: np.ndarray
    frequency_hz: np.ndarray
    restabilises: np.ndarray
    grid: np.ndarray
    grid_radius: np.ndarray

    @property
    def bracket(self) -> np.ndarray:
        """The upper end of each bracket (``k_unstable``), N m/rad."""
        return self.k_unstable


def max_stable_stiffness(
    schemes: tuple[str, ...] = SCHEMES,
    rates: ArrayLike = RATES_HZ,
    *,
    k_range: tuple[float, float] = GAIN_RANGE,
    grid: int = 12,
    ratio: float = BRACKET_RATIO,
    model: SimulationModel | None = None,
    scan: ScanTiming = SCAN,
) -> StiffnessLimits:
    """Bracket the gain at which the held grasp's spectral radius crosses 1, per scheme and rate.

    Each gain is judged by the radius of :func:`~.floquet.loop_growth` (its equilibrium
    continued from the lower gains, linearly in ``1 / gain``). A geometric grid of ``grid``
    gains over ``k_range``, then rounds of interior points between the largest stable gain
    below the first unstable one and that gain, until the bracket ratio is at most ``ratio``.
    Each (scheme, rate) pair is refined on its own, so its limit does not depend on which
    other pairs share the batch. About 2 s for the paper's three schemes at four rates.

    Parameters
    ----------
    schemes : tuple of str
        Scheme names (:data:`SCHEMES`; one name alone is one scheme).
    rates : array_like
        Tactile rates, Hz, each in (0, servo rate] with a period of the tactile and servo
        schedules that divides :func:`~.hold.warmup_ticks` (e.g. 25, 50, 100, 200 Hz). At most
        :data:`MAX_PAIRS` (scheme, rate) pairs.
    k_range : (float, float)
        Gains searched ``(low, high)``, N m/rad, ``low < high`` inside
        :data:`GAIN_LIMITS`. A pair unstable already at the lowest gain gets the bracket
        ``[0, low]`` (its limit is below the range: another hand's grasp can be).
    grid : int
        Gains of the initial grid, 2 to :data:`MAX_GRID`.
    ratio : float
        Largest bracket ratio ``k_unstable / k_max``, in :data:`RATIO_RANGE`.
    model : SimulationModel, optional
        The model before :func:`~.hold.hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    scan : ScanTiming
        When the tactile rows are read.

    Returns
    -------
    StiffnessLimits

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range, or ``k_range`` if its lowest gain is unstable.
    """
    model = current().simulation if model is None else model
    schemes = _scheme_names("schemes", schemes)
    rates = _study_rates("rates", rates)
    if len(schemes) * rates.size > MAX_PAIRS:
        raise ValueError(
            f"schemes and rates make {len(schemes) * rates.size} pairs, more than {MAX_PAIRS}"
        )
    lo, hi = gain_bracket("k_range", k_range, GAIN_LIMITS)
    grid = whole("grid", grid, 2, MAX_GRID, why="each gain a batch of the full model")
    ratio = scalar("ratio", ratio)
    if not RATIO_RANGE[0] <= ratio <= RATIO_RANGE[1]:
        raise ValueError(
            f"ratio must lie in [{RATIO_RANGE[0]:g}, {RATIO_RANGE[1]:g}] (got {ratio:g}): "
            "the bracket is refined to it"
        )
    check_model("model", model)
    if not isinstance(scan, ScanTiming):
        raise TypeError(f"scan must be a ScanTiming (got {describe(scan)})")
    pairs = [(s, float(r)) for s in schemes for r in rates]
    gains = np.geomspace(lo, hi, grid)
    with session():
        return _bracket(schemes, rates, pairs, gains, ratio, model, scan)


GAIN_LIMITS = (1e-3, 100.0)
"""Gains :func:`max_stable_stiffness` may search, N m/rad (the limits found are 0.3-6)."""

MAX_GRID = 64
"""Most gains of :func:`max_stable_stiffness`'s initial grid."""

MAX_PAIRS = 64
"""Most (scheme, rate) pairs of one :func:`max_stable_stiffness` call."""

RATIO_RANGE = (1.001, 100.0)
"""Bracket ratios :func:`max_stable_stiffness` refines to (finer than 0.1 % is below the
resolution of the equilibrium's Newton iteration)."""


def _scheme_names(name: str, schemes: object) -> tuple[str, ...]:
    """A non-empty tuple of :data:`SCHEMES` names (one name alone is one scheme)."""
    if isinstance(schemes, str):
        schemes = (schemes,)
    if not isinstance(schemes, (tuple, list, np.ndarray)) or np.ndim(schemes) != 1:
        raise ValueError(
            f"{name} must be a sequence of names of {', '.join(SCHEMES)} (got {describe(schemes)})"
        )
    if len(schemes) == 0:
        raise ValueError(f"{name} must name at least one scheme")
    return tuple(choice(name, str(s) if isinstance(s, np.str_) else s, SCHEMES) for s in schemes)


def _study_rates(name: str, rates: object) -> np.ndarray:
    """A non-empty 1-d float array of rates each accepted by :func:`check_rate`."""
    arr = np.atleast_1d(as_real(name, rates))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(
            f"{name} must be one rate or a 1-d sequence of them (got shape {arr.shape})"
        )
    for r in arr:
        check_rate(r, name)
    return arr


def _bracket(schemes, rates, pairs, gains, ratio, model, scan) -> StiffnessLimits:
    """The search of :func:`max_stable_stiffness`."""
    grid = gains.size
    res, known = sweep(pairs, gains, model, scan)
    radius = np.array([[o[0] for o in row] for row in res])
    freq = np.array([[o[2] for o in row] for row in res])
    unstable = ~(radius < 1.0)  # unstable, or no equilibrium found
    # a pair unstable already at the lowest gain (another hand's grasp can be): its limit is
    # below the range, bracketed as [0, lowest gain], not refined
    below = unstable[:, 0]
    n = len(pairs)
    first = np.where(unstable.any(axis=1), np.argmax(unstable, axis=1), grid)
    last = np.minimum(first, grid - 1)
    lo = np.where(below, 0.0, gains[np.maximum(first - 1, 0)])
    hi = np.where(first < grid, gains[last], np.inf)
    r_lo = np.where(below, np.nan, radius[np.arange(n), np.maximum(first - 1, 0)])
    r_hi = np.where(first < grid, radius[np.arange(n), last], np.nan)
    f_hi = np.where(first < grid, freq[np.arange(n), last], np.nan)
    restab = np.array([(radius[i, first[i] :] < 1.0).any() for i in range(n)])
    while True:
        with np.errstate(divide="ignore"):
            open_ = ~below & np.isfinite(hi) & (hi / lo > ratio)
        if not open_.any():
            break
        # interior points: one round reaches the ratio, or narrows the bracket 5x
        n_in = np.clip(np.ceil(np.log(hi / lo) / np.log(ratio)) - 1, 1, 4).astype(int)
        items, guesses, owner = [], [], []
        for i in np.flatnonzero(open_):
            for g in np.geomspace(lo[i], hi[i], n_in[i] + 2)[1:-1]:
                items.append((*pairs[i], float(g)))
                guesses.append(predict(float(g), known[i]))
                owner.append(i)
        out = growth(items, guesses, model, scan)
        owner = np.array(owner)
        for i in np.flatnonzero(open_):
            mine = np.flatnonzero(owner == i)
            g = np.array([items[q][2] for q in mine])
            rad = np.array([out[q][0] for q in mine])
            for q in mine:
                if out[q][4] <= EQUILIBRIUM_TOLERANCE:
                    known[i].append((items[q][2], out[q][5]))
            bad = ~(rad < 1.0)
            if bad.any():
                j = int(np.argmax(bad))
                hi[i], r_hi[i], f_hi[i] = g[j], rad[j], out[mine[j]][2]
                if j > 0:
                    lo[i], r_lo[i] = g[j - 1], rad[j - 1]
            else:
                lo[i], r_lo[i] = g[-1], rad[-1]
    shape = (len(schemes), rates.size)
    return StiffnessLimits(
        schemes,
        rates,
        lo.reshape(shape),
        hi.reshape(shape),
        r_lo.reshape(shape),
        r_hi.reshape(shape),
        f_hi.reshape(shape),
        restab.reshape(shape),
        gains,
        radius.reshape(*shape, grid),
    )


STABILITY_CRITERION = (
    "noise-free held grasp; stable if the spectral radius of the loop over one tactile frame, "
    "linearised from the full simulated model (neutral equilibrium directions removed), is < 1; "
    "each limit bracketed to 5 %"
)
"""The stability criterion of :func:`max_stable_stiffness` (sidecar text)."""


def paper_stiffness_limits(model: SimulationModel | None = None) -> StiffnessLimits:
    """:func:`max_stable_stiffness` for the paper's three schemes at :data:`RATES_HZ`
    (Sec. 5.2; cached per setup; about 2 s).

    Parameters
    ----------
    model : SimulationModel, optional
        The model before :func:`~.hold.hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).

    Returns
    -------
    StiffnessLimits

    Raises
    ------
    TypeError
        If ``model`` is not a :class:`~tactstiff.params.SimulationModel`.
    """
    model = current().simulation if model is None else model
    return _paper_stiffness_limits(check_model("model", model))


@per_setup
def _paper_stiffness_limits(model: SimulationModel) -> StiffnessLimits:
    """:func:`paper_stiffness_limits`, cached on the setup in force and the model in this
    process and, for the setup's own model, on disk beside the derivations as a plain
    ``.npz`` keyed by the sources and every parameter in force
    (:func:`tactstiff.codegen.result_cache_path`), so the processes of ``make test`` and of a
    configured report (pipeline, notebooks, claims) compute it once per machine and code."""
    from ..codegen import disk_cached

    if model != current().simulation:  # the disk key holds the setup in force, not this model
        return max_stable_stiffness(model=model)
    return disk_cached(
        "stiffness-limits", lambda: max_stable_stiffness(model=model), _save_limits, _load_limits
    )


_LIMIT_ARRAYS = (
    "rates",
    "k_max",
    "k_unstable",
    "radius_low",
    "radius_high",
    "frequency_hz",
    "restabilises",
    "grid",
    "grid_radius",
)


def _save_limits(path, limits: StiffnessLimits) -> None:
    from ..io import write_npz

    write_npz(
        path,
        schemes=np.asarray(limits.schemes, dtype=str),
        **{k: np.asarray(getattr(limits, k)) for k in _LIMIT_ARRAYS},
    )


def _load_limits(path) -> StiffnessLimits:
    from ..io import read_npz

    z = read_npz(path)
    return StiffnessLimits(
        schemes=tuple(str(x) for x in z["schemes"]), **{k: z[k] for k in _LIMIT_ARRAYS}
    )
