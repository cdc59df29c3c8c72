"""Peg-insertion tolerance budget and Monte Carlo success rate (Sec. 5.2).

Combines the conditions of :mod:`tactstiff.insertion` with the error sources the other parts
of the toolkit measure: the tilt error of orientation from touch (:mod:`tactstiff.tactile`,
Sec. 3.3, 4.2), the hold error of the tactile controller and the persistent no-tactile error
(:mod:`tactstiff.simulation`, Sec. 5.1), and the friction-cone limit (:mod:`tactstiff.friction`,
Sec. 2). Three cases: no tactile sensing, tactile at 25 Hz, tactile at 200 Hz.

The measured inputs flow in memory: every function that needs one takes it as an argument
(``touch``: the measured touch error, ``hold``: the simulated hold error per scan rate,
``settled``: the settled no-tactile tilt of the Figure 5 run) and computes it through the
domain function only when it is not given. Nothing here reads or writes files
(:mod:`tactstiff.studies.insertion` builds the budget table, the pipeline writes it).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.special import ndtri

from . import friction
from . import validation as v
from .insertion import (
    chamfer_allowance,
    check_insertion,
    max_entry_tilt,
    tilt_for_tip_error,
    tip_lateral_error,
    wedging_tilt,
)
from .params import FINGERTIP, INSERTION, MM, PEG, TACTILE_ARRAY, Insertion, Peg

if TYPE_CHECKING:
    from .simulation import Run
    from .tactile import OrientationError

# --- error sources measured by the other modules --------------------------------------------


@dataclass(frozen=True)
class Sourced:
    """A number and where it came from (``source`` is printed in the budget)."""

    value: float
    source: str


@dataclass(frozen=True)
class TouchError:
    """Error of the tilt sensed by touch, degrees (see :func:`touch_tilt_error`).

    Attributes
    ----------
    rms_deg : float
        RMS error.
    bound_deg : float
        Budget entry: the worst error measured by ``tactstiff.tactile``, or ``coverage x RMS``.
    samples_deg : numpy.ndarray or None
        Measured errors the Monte Carlo resamples; None: it draws normal errors of ``rms_deg``.
    source : str
    """

    rms_deg: float
    bound_deg: float
    samples_deg: np.ndarray | None
    source: str


MEASURED_TOUCH_SOURCE = "measured: tactile.orientation_error_from_touch()"
"""Budget source of a touch error from :func:`tactstiff.tactile.orientation_error_from_touch`."""


@cache
def _measured_touch_error() -> OrientationError:
    from . import tactile

    return tactile.orientation_error_from_touch()


def touch_tilt_error(
    localisation_error_rms: float | None = None,
    *,
    measured: OrientationError | None = None,
    setup: Insertion = INSERTION,
) -> TouchError:
    """Error of the tilt sensed by touch (Sec. 3.3), degrees.

    Parameters
    ----------
    localisation_error_rms : float, optional
        A given RMS contact arc error ``sigma_s`` (m): it converts to a contact angle on the
        array's radius (:func:`tactstiff.tactile.arc_to_angle_deg`), averaged over the two
        fingers' independent estimates (``/ sqrt(2)``), with the bound ``setup.coverage``
        times that RMS; the Monte Carlo then draws normal errors.
    measured : tactstiff.tactile.OrientationError, optional
        The measured tilt error from touch (:func:`tactstiff.tactile.orientation_error_from_touch`:
        the paper's thresholded centroid, both fingers, noisy frames): its RMS, worst error and
        the finite samples. With neither argument it is measured here (once per session).
    setup : Insertion
        Supplies ``coverage``.

    Returns
    -------
    TouchError
    """
    if localisation_error_rms is None:
        from_touch = _measured_touch_error() if measured is None else measured
        samples = np.asarray(from_touch.errors_deg, dtype=float)
        return TouchError(
            float(from_touch.rms_deg),
            float(from_touch.worst_deg),
            samples[np.isfinite(samples)],
            MEASURED_TOUCH_SOURCE,
        )
    from .tactile import arc_to_angle_deg

    sigma_s = float(v.nonnegative("localisation_error_rms", localisation_error_rms))
    rms = float(arc_to_angle_deg(sigma_s * 1e3) / np.sqrt(2))
    return TouchError(
        rms,
        setup.coverage * rms,
        None,
        f"{setup.coverage:g} x ({sigma_s * 1e3:.3g} mm / r_sensor / sqrt 2), given",
    )


def _as_touch(touch: TouchError | OrientationError | None, setup: Insertion) -> TouchError:
    """A :class:`TouchError` from a given one, a measured ``OrientationError`` or the default."""
    if isinstance(touch, TouchError):
        return touch
    return touch_tilt_error(measured=touch, setup=setup)


def tracking_tilt_error(scan_rate: float, hold_error_deg: float | None = None) -> Sourced:
    """Orientation error the tactile controller leaves while holding the peg for the
    approach, degrees: :func:`tactstiff.simulation.tracking_error_deg` at ``scan_rate``.

    ``hold_error_deg``, if given, is that simulated hold error already computed (the
    insertion study computes it once per rate and passes it on); otherwise it is simulated
    here.
    """
    rate = float(v.positive("scan_rate", scan_rate))
    if hold_error_deg is None:
        from . import simulation

        hold_error_deg = simulation.tracking_error_deg(rate)
    value = float(v.nonnegative("hold_error_deg", hold_error_deg))
    return Sourced(value, f"tactstiff.simulation.tracking_error_deg({rate:g})")


SETTLED_DECIMATION = 5
"""The Figure 5 table keeps every 5th servo sample (100 Hz); :func:`settled_tilt` uses its rows."""


def settled_tilt(
    run: Run | None = None,
    *,
    actual_deg: ArrayLike | None = None,
    calculated_deg: ArrayLike | None = None,
) -> Sourced:
    """The persistent no-tactile orientation error after grasping, degrees (Sec. 5.1).

    The largest ``|actual - calculated|`` orientation over the last half of the Figure 5
    table's rows (trial 0 of :func:`tactstiff.simulation.paper_runs`, every
    :data:`SETTLED_DECIMATION`-th sample), i.e. after the lift, through the rotation, to the
    hold before insertion.

    Parameters
    ----------
    run : tactstiff.simulation.Run, optional
        The simulated run; its trial 0 is the no-tactile grasp. Default
        :func:`tactstiff.simulation.paper_runs`.
    actual_deg, calculated_deg : array_like, optional
        Instead of ``run``: the Figure 5 table's 100 Hz columns (the
        :class:`tactstiff.studies.simulation.GraspNoTactile` result's ``columns()``).

    Returns
    -------
    Sourced
        The tilt and where it comes from.
    """
    if (actual_deg is None) != (calculated_deg is None):
        raise ValueError("give both actual_deg and calculated_deg, or neither")
    if actual_deg is not None:
        if run is not None:
            raise ValueError("give either run or actual_deg/calculated_deg, not both")
        act = np.asarray(v.as_real("actual_deg", actual_deg), dtype=float).ravel()
        calc = np.asarray(v.as_real("calculated_deg", calculated_deg), dtype=float).ravel()
        if act.shape != calc.shape or act.size == 0:
            raise ValueError("actual_deg and calculated_deg must be non-empty and equally long")
    else:
        if run is None:
            from . import simulation

            run = simulation.paper_runs()
        act = run.actual_deg[::SETTLED_DECIMATION, 0]
        calc = run.calculated_deg[::SETTLED_DECIMATION, 0]
    err = np.abs(act - calc)
    source = "simulated Figure 5 run: largest |actual - calculated| after the lift"
    return Sourced(float(np.max(err[err.size // 2 :])), source)


def friction_limited_tilt(mu: float | None = None, *, peg: Peg = PEG) -> Sourced:
    """Friction-cone limit on the handle's tilt (Sec. 2, eqs 1-2), degrees.

    With ``mu`` None, the friction coefficient is the one that makes the limit the paper's
    10 deg for the 2 cm handle and 15.7 mm tips (Sec. 5.1), :func:`paper_finger_friction`.
    """
    d, r_f = peg.handle_width, FINGERTIP.contact_radius
    if mu is None:
        mu, src = paper_finger_friction(handle_width=d), "mu for the paper's 10 deg bound"
    else:
        src = "given mu"
    tilt = friction.limiting_orientation(mu, d, r_f)
    return Sourced(float(tilt), f"friction.limiting_orientation(mu={float(mu):.3f}), {src}")


def paper_finger_friction(
    *, handle_width: float = PEG.handle_width, tip_radius: float = FINGERTIP.contact_radius
) -> float:
    """Finger-handle friction that makes Figure 2's limit the paper's 10 deg (Sec. 5.1).

    The paper states the 10 deg prediction but not ``mu``; inverting eqs 1-2
    (:func:`tactstiff.friction.friction_for_orientation`) for the 20 mm handle
    (``PEG.handle_width``) and the 15.7 mm tips (``FINGERTIP.contact_radius``) gives 0.453.
    """
    return friction.paper_bound_friction(handle_width, tip_radius)


# --- the budget -----------------------------------------------------------------------------


@dataclass(frozen=True)
class ErrorContributions:
    """The error sources of one case (tilts in degrees, ``positioning_error`` in m).

    ``random`` names the entries that are RMS values of random errors; the budget multiplies
    them by ``Insertion.coverage``. The rest are bounds.
    """

    initial_tilt_deg: float = 0.0
    localisation_tilt_deg: float = 0.0
    tracking_tilt_deg: float = 0.0
    positioning_error: float = 0.0
    sources: Mapping[str, str] = field(default_factory=dict)
    random: tuple[str, ...] = ()


CONTRIBUTIONS = {
    "initial_tilt_deg": "initial orientation uncertainty",
    "localisation_tilt_deg": "contact localisation (as tilt)",
    "tracking_tilt_deg": "tracking error during approach",
    "positioning_error": "finger positioning error",
}
"""Budget rows, in order: field of :class:`ErrorContributions` -> row label."""


def default_cases(
    *,
    mu: float | None = None,
    peg: Peg = PEG,
    setup: Insertion = INSERTION,
    touch: TouchError | OrientationError | None = None,
    hold: Mapping[float, float] | None = None,
    settled: Sourced | None = None,
) -> dict[str, ErrorContributions]:
    """The paper's cases, every number computed by the package.

    * ``no tactile, friction limit``: the tilt can be anything up to the Sec. 2 limit and is
      not sensed (Sec. 5.1);
    * ``no tactile, settled``: the simulated settled tilt (:func:`settled_tilt`);
    * ``tactile 25 Hz`` / ``tactile 200 Hz``: the tilt is sensed and compensated, leaving the
      touch error and the stale-data tracking error at the paper's and the improved scan rate.

    Parameters
    ----------
    mu : float, optional
        Finger-handle friction of the friction-limit case (default :func:`paper_finger_friction`).
    peg, setup : Peg, Insertion
        Geometry and error parameters (SI).
    touch : TouchError or tactstiff.tactile.OrientationError, optional
        The measured touch error (default measured by :func:`touch_tilt_error`).
    hold : mapping of float to float, optional
        Scan rate (Hz) -> simulated hold error (deg,
        :func:`tactstiff.simulation.tracking_error_deg`); missing rates are simulated.
    settled : Sourced, optional
        The settled no-tactile tilt (default :func:`settled_tilt` of the paper's run).
    """
    pos = setup.positioning_error
    pos_src = "assumed (Insertion.positioning_error)"
    limit = friction_limited_tilt(mu, peg=peg)
    settled = settled_tilt() if settled is None else settled
    touch = _as_touch(touch, setup)
    hold = {} if hold is None else hold
    cases = {
        "no tactile, friction limit": ErrorContributions(
            initial_tilt_deg=limit.value,
            positioning_error=pos,
            sources={"initial_tilt_deg": limit.source, "positioning_error": pos_src},
        ),
        "no tactile, settled": ErrorContributions(
            initial_tilt_deg=settled.value,
            positioning_error=pos,
            sources={"initial_tilt_deg": settled.source, "positioning_error": pos_src},
        ),
    }
    for rate in (TACTILE_ARRAY.scan_rate, TACTILE_ARRAY.improved_scan_rate):
        track = tracking_tilt_error(rate, hold.get(rate))
        cases[f"tactile {rate:g} Hz"] = ErrorContributions(
            localisation_tilt_deg=touch.bound_deg,
            tracking_tilt_deg=track.value,
            positioning_error=pos,
            sources={
                "initial_tilt_deg": "sensed and compensated (Sec. 3.3)",
                "localisation_tilt_deg": touch.source,
                "tracking_tilt_deg": track.source,
                "positioning_error": pos_src,
            },
        )
    return cases


BUDGET_COLUMNS = (
    "case",
    "contribution",
    "tilt_deg",
    "tip_error_mm",
    "allowance_mm",
    "margin_mm",
    "chamfer",
    "entry",
    "wedging",
    "source",
)
"""Columns of the budget table (lengths in mm, tilts in degrees)."""


def insertion_budget(
    cases: Mapping[str, ErrorContributions] | None = None,
    *,
    peg: Peg = PEG,
    setup: Insertion = INSERTION,
    combine: str | Sequence[str] = ("worst", "rss"),
    touch: TouchError | OrientationError | None = None,
    hold: Mapping[float, float] | None = None,
    settled: Sourced | None = None,
) -> list[dict]:
    """Tolerance budget of the insertion: one row per error source and a total per case.

    Each tilt contribution moves the tip by ``L sin(tilt)`` (Sec. 5.2); the positioning error
    moves it directly. Random entries (``ErrorContributions.random``) enter at
    ``setup.coverage`` times their RMS. The total tilt is the sum of the tilt entries
    (``"worst"``) or their root-sum-square (``"rss"``); the total tip error adds the
    positioning error the same way. The total row is checked against the chamfer allowance,
    the entry limit ``theta_m`` and Whitney's wedging tilt (see the condition functions).

    Parameters
    ----------
    cases : mapping of str to ErrorContributions, optional
        Default :func:`default_cases` (with ``touch``, ``hold`` and ``settled``).
    peg, setup : Peg, Insertion
        Geometry and error parameters (SI).
    combine : {"worst", "rss"} or sequence of them
        How the contributions add; one total row per mode (default both: the worst-case
        stack-up and the root-sum-square).
    touch, hold, settled : optional
        The measured inputs of :func:`default_cases` (used only when ``cases`` is None).

    Returns
    -------
    list of dict
        Rows with the keys :data:`BUDGET_COLUMNS`; lengths in mm; the pass/fail columns are
        empty strings on the contribution rows.
    """
    modes = (combine,) if isinstance(combine, str) else tuple(combine)
    if not modes:
        raise ValueError("combine must name at least one of worst, rss")
    for mode in modes:
        v.one_of("combine", mode, _ADD)
    if cases is None:
        cases = default_cases(peg=peg, setup=setup, touch=touch, hold=hold, settled=settled)
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    rows = []
    for case, contrib in cases.items():
        tilts, tips = [], []
        for name, label in CONTRIBUTIONS.items():
            value = abs(float(v.as_real(name, getattr(contrib, name))))
            if name in contrib.random:
                value *= setup.coverage
                label = f"{label}, {setup.coverage:g} x RMS"
            if name == "positioning_error":
                tilt, tip = 0.0, value
            else:
                tilt, tip = value, abs(tip_lateral_error(value, setup.lever_arm))
                tilts.append(tilt)
            tips.append(tip)
            rows.append(
                dict(
                    case=case,
                    contribution=label,
                    tilt_deg=tilt,
                    tip_error_mm=tip * 1e3,
                    allowance_mm="",
                    margin_mm="",
                    chamfer="",
                    entry="",
                    wedging="",
                    source=contrib.sources.get(name, ""),
                )
            )
        for mode in modes:
            rows.append(_total_row(case, mode, tilts, tips[-1], allowance, peg, setup))
    return rows


_ADD = {"worst": lambda xs: float(np.sum(xs)), "rss": lambda xs: float(np.hypot.reduce(xs))}


def _total_row(case, mode, tilts, positioning, allowance, peg, setup) -> dict:
    total_tilt = _ADD[mode](tilts)
    check = check_insertion(total_tilt, peg=peg, setup=setup)
    total_tip = _ADD[mode]([check.tip_error, positioning])
    return dict(
        case=case,
        contribution=f"total ({mode})",
        tilt_deg=total_tilt,
        tip_error_mm=total_tip * 1e3,
        allowance_mm=allowance * 1e3,
        margin_mm=(allowance - total_tip) * 1e3,
        chamfer="passes" if total_tip <= allowance else "fails",
        entry="passes" if check.enters else "fails",
        wedging="possible" if check.wedging_possible else "no",
        source=f"theta_m = {check.max_entry_tilt_deg:.2f} deg, "
        f"wedging above {check.wedging_tilt_deg:.2f} deg",
    )


def budget_totals(rows: Sequence[Mapping], mode: str = "worst") -> dict[str, Mapping]:
    """The ``total (mode)`` row of each case of an :func:`insertion_budget` table, by case."""
    return {r["case"]: r for r in rows if r["contribution"] == f"total ({mode})"}


def budget_markdown(rows: Sequence[Mapping]) -> str:
    """The budget as a Markdown table (lengths in mm, tilts in degrees)."""
    head = [
        "case",
        "contribution",
        "tilt (deg)",
        "tip error (mm)",
        "allowance (mm)",
        "margin (mm)",
        "chamfer",
        "entry",
        "wedging",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        total = r["contribution"].startswith("total")

        def num(x, fmt, bold=total):
            s = "" if x == "" else format(x, fmt)
            return f"**{s}**" if bold and s else s

        cells = [
            r["case"],
            r["contribution"],
            num(r["tilt_deg"], ".2f"),
            num(r["tip_error_mm"], ".3f"),
            num(r["allowance_mm"], ".3f", False),
            num(r["margin_mm"], "+.3f"),
            r["chamfer"],
            r["entry"],
            r["wedging"],
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def allowable_localisation_error(
    *, tracking_tilt_deg: float = 0.0, peg: Peg = PEG, setup: Insertion = INSERTION
) -> float:
    """Largest RMS contact-localisation error (m of arc) for which the tactile case passes.

    Inverts the budget: the tilt left for touch is ``asin((allowance - e_pos) / L)`` minus the
    tracking error, divided by ``setup.coverage``; times ``sqrt(2)`` (two fingers) and the
    array's radius.
    """
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    room = allowance - setup.positioning_error
    if room <= 0:
        return 0.0
    tilt = np.radians(tilt_for_tip_error(min(room, setup.lever_arm), setup.lever_arm))
    tilt -= np.radians(float(v.nonnegative("tracking_tilt_deg", tracking_tilt_deg)))
    return max(0.0, float(tilt / setup.coverage * np.sqrt(2) * FINGERTIP.sensor_radius))


# --- Monte Carlo ----------------------------------------------------------------------------


def wilson_interval(
    successes: ArrayLike, trials: ArrayLike, confidence: float = 0.95
) -> tuple[np.ndarray, np.ndarray]:
    """Wilson score interval for a binomial proportion; returns ``(low, high)`` arrays."""
    k = v.nonnegative("successes", successes)
    n = v.positive("trials", trials)
    if np.any(k > n):
        raise ValueError("successes must not exceed trials")
    conf = float(v.in_open_interval("confidence", confidence, 0.0, 1.0))
    z = ndtri(0.5 + conf / 2)
    p = k / n
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z / (1 + z**2 / n) * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    return centre - half, centre + half


@dataclass(frozen=True)
class SuccessRate:
    """Monte Carlo success probability with its Wilson 95 % band (arrays over the sweep)."""

    probability: np.ndarray
    low: np.ndarray
    high: np.ndarray
    successes: np.ndarray
    trials: int


def array_half_range_deg() -> float:
    """Largest contact angle the 8-row array sees from its centre: ``(rows p / 2) / r_sensor``."""
    from .tactile import arc_to_angle_deg

    half_arc_mm = TACTILE_ARRAY.rows * TACTILE_ARRAY.pitch / 2 / MM
    return float(arc_to_angle_deg(half_arc_mm, FINGERTIP))


def success_rate(
    mu: ArrayLike,
    *,
    d_over_rf: ArrayLike | None = None,
    tactile: bool = False,
    scan_rate: float = TACTILE_ARRAY.scan_rate,
    trials: int = 100_000,
    seed: int = 0,
    peg: Peg = PEG,
    setup: Insertion = INSERTION,
    touch: TouchError | OrientationError | None = None,
    touch_error_deg: float | None = None,
    tracking_error_deg: float | None = None,
    require_no_wedging: bool = False,
) -> SuccessRate:
    """Probability that a grasp ends in a successful insertion, by Monte Carlo (Sec. 5.2).

    The analytic chain, per sampled grasp: initial tilt uniform in ``+-xi_max(mu, d, r_f)``
    (eqs 1-2: every tilt inside the friction cones is an equilibrium, and nothing in the paper
    favours one); without tactile sensing it stays (Sec. 5.1); with it, the tilt is sensed and
    compensated unless it lies beyond the array (:func:`array_half_range_deg`), leaving a touch
    error resampled from the errors ``tactstiff.tactile`` measured (or normal with the RMS of
    :func:`touch_tilt_error` without them) plus a uniform stale-data error within
    ``+-`` :func:`tracking_tilt_error`. The tip error adds a uniform positioning error within
    ``+-setup.positioning_error``. Success: the tip crosses the chamfer and the tilt is below
    ``theta_m`` (and, if asked, below the wedging tilt). The analytic chain rather than the
    batched simulation: every step has a closed form, so 10^5 grasps per point take
    milliseconds and the result has no time-step error; the simulation supplies the tracking
    error that enters it.

    Parameters
    ----------
    mu : float or array_like
        Finger-handle friction coefficient(s), >= 0: one Monte Carlo point each.
    d_over_rf : float or array_like, optional
        Handle width over tip radius (default the paper's 20 / 15.7); the tip radius stays
        15.7 mm. Broadcast against ``mu``.
    tactile : bool
        Whether the tilt is sensed by touch.
    scan_rate : float
        Tactile update rate, Hz (25 Hz, or the 200 Hz of an improved sensor, Sec. 5.2).
    trials : int
        Grasps per point (10^5).
    seed : int
        Seed of :func:`numpy.random.default_rng`; points use independent streams.
    touch : TouchError or tactstiff.tactile.OrientationError, optional
        The measured touch error whose samples are resampled (default measured by
        :func:`touch_tilt_error`).
    touch_error_deg : float, optional
        Override the touch error: normal with this RMS instead of the samples.
    tracking_error_deg : float, optional
        The hold error bound at ``scan_rate`` (default simulated by
        :func:`tracking_tilt_error`).
    require_no_wedging : bool
        Count a grasp whose tilt could wedge as a failure.

    Returns
    -------
    SuccessRate
    """
    trials = int(v.positive("trials", trials))
    r_f = FINGERTIP.contact_radius
    ratio = peg.handle_width / r_f if d_over_rf is None else d_over_rf
    mu, ratio = np.broadcast_arrays(
        v.nonnegative("mu", mu), v.positive("d_over_rf", ratio, allow_inf=True)
    )
    xi_max = np.radians(np.asarray(friction.limiting_orientation(mu, ratio * r_f, r_f)))
    if tactile:
        samples = None
        if touch_error_deg is None:
            measured = _as_touch(touch, setup)
            sigma, samples = measured.rms_deg, measured.samples_deg
        else:
            sigma = touch_error_deg
        sigma = np.radians(float(v.nonnegative("touch_error_deg", sigma)))
        samples = None if samples is None or samples.size == 0 else np.radians(samples)
        if tracking_error_deg is None:
            track = tracking_tilt_error(scan_rate).value
        else:
            track = tracking_error_deg
        track = np.radians(float(v.nonnegative("tracking_error_deg", track)))
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = np.radians(max_entry_tilt(peg.diameter, peg.clearance))
    theta_w = np.radians(wedging_tilt(peg.diameter, peg.clearance, setup.slot_friction))
    seeds = np.random.SeedSequence(seed).spawn(mu.size)
    successes = np.empty(mu.size, dtype=np.int64)
    for i, (s, limit) in enumerate(zip(seeds, xi_max.ravel(), strict=True)):
        rng = np.random.default_rng(s)
        tilt = rng.uniform(-limit, limit, trials)
        if tactile:
            seen = np.abs(tilt) <= np.radians(array_half_range_deg())
            if samples is None:
                sensed = rng.normal(0.0, sigma, trials)
            else:
                sensed = rng.choice(samples, trials)
            residual = sensed + rng.uniform(-track, track, trials)
            tilt = np.where(seen, residual, tilt)
        tip = setup.lever_arm * np.sin(tilt)
        tip = tip + rng.uniform(-setup.positioning_error, setup.positioning_error, trials)
        ok = (np.abs(tip) <= allowance) & (np.abs(tilt) < theta_m)
        if require_no_wedging:
            ok &= np.abs(tilt) <= theta_w
        successes[i] = np.count_nonzero(ok)
    successes = successes.reshape(mu.shape)
    low, high = wilson_interval(successes, trials)
    return SuccessRate(successes / trials, np.asarray(low), np.asarray(high), successes, trials)


def no_tactile_success_exact(
    mu: ArrayLike,
    *,
    d_over_rf: ArrayLike | None = None,
    peg: Peg = PEG,
    setup: Insertion = INSERTION,
) -> np.ndarray:
    """Closed-form success probability without tactile sensing and without positioning error.

    With the tilt uniform in ``+-xi_max`` the tip crosses the chamfer when
    ``|theta| <= asin(A / L)``; the peg enters when ``|theta| < theta_m``; so
    ``P = min(1, min(asin(A / L), theta_m) / xi_max)``. Checks :func:`success_rate`.
    """
    r_f = FINGERTIP.contact_radius
    ratio = peg.handle_width / r_f if d_over_rf is None else d_over_rf
    xi_max = np.radians(np.asarray(friction.limiting_orientation(mu, np.multiply(ratio, r_f), r_f)))
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    tilt_ok = min(
        np.arcsin(min(allowance / setup.lever_arm, 1.0)),
        np.radians(max_entry_tilt(peg.diameter, peg.clearance)),
    )
    with np.errstate(divide="ignore"):
        return np.minimum(1.0, np.where(xi_max > 0, tilt_ok / xi_max, np.inf))


def without_positioning_error(setup: Insertion = INSERTION) -> Insertion:
    """``setup`` with the positioning error set to zero (for the closed-form checks)."""
    return replace(setup, positioning_error=0.0)
