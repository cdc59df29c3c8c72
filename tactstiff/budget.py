"""Peg-insertion tolerance budget and Monte Carlo success rate (Sec. 5.2).

Combines the conditions of :mod:`tactstiff.insertion` with the error sources the other parts
of the toolkit measure: the tilt error of orientation from touch (:mod:`tactstiff.tactile`,
Sec. 3.3, 4.2), the hold error of the tactile controller split into a static bias and a random
jitter, and the persistent no-tactile error (:mod:`tactstiff.simulation`, Sec. 5.1), and the
friction-cone limit (:mod:`tactstiff.friction`, Sec. 2). Three cases: no tactile sensing,
tactile at 25 Hz, tactile at 200 Hz.

The error sources and how each enters:

* **touch error** ``e = xi_hat - xi``: a stated percentile of ``|e|`` with its bootstrap
  interval in the budget (:func:`tactstiff.tactile.analysis.touch_error_bound`, at the
  budget's coverage, :func:`coverage_percentile`); resampled, with its sign, in the Monte
  Carlo;
* **hold bias** ``b``: the mean over seeds of actual - desired over the final hold
  (:func:`tactstiff.simulation.hold_error`), signed, with its cause: in the budget at its
  magnitude, added linearly in both totals (a systematic error does not average out); in the
  Monte Carlo a constant shift of the residual tilt with the sign it has (its 95 % interval as
  a sensitivity, :func:`failure_causes`). The bias is mostly the stiffness controller's
  deflection, calculated - desired; it also holds the simulated grasp's own tactile estimate
  error, actual - calculated (``HoldError.estimate_error_deg``), one draw of what the touch
  error describes, so that one grasp's error is counted twice: conservative by that amount;
* **hold jitter** ``s``: the mean over seeds of the RMS about each trial's mean: in the budget
  at ``coverage x s``; in the Monte Carlo zero-mean normal with RMS ``s``;
* **finger positioning error**: a bound (assumed), uniform within it in the Monte Carlo.

After compensation the peg's tilt off the slot axis is actual - desired
``= -e + b + jitter``: the controller drives its estimate ``xi_hat`` to the desired
orientation, so the true tilt is off by minus the touch error.

The measured inputs flow in memory: every function that needs one takes it as an argument
(``touch``: the measured touch error, ``hold``: the simulated hold error per scan rate,
``settled``: the persistent no-tactile tilt of the Figure 5 run) and computes it through the
domain function only when it is not given. Nothing here reads or writes files
(:mod:`tactstiff.studies.insertion` builds the budget table, the pipeline writes it).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from math import erf, sqrt
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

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
from .params import MM, Insertion, Peg
from .seeds import identity_seed
from .setup import current, per_setup
from .stats import wilson_interval

if TYPE_CHECKING:
    from .simulation import HoldError, Run
    from .tactile import OrientationError
    from .tactile.analysis import ErrorBound

# --- error sources measured by the other modules --------------------------------------------


@dataclass(frozen=True)
class Sourced:
    """A number and where it came from (``source`` is printed in the budget)."""

    value: float
    source: str


def coverage_percentile(coverage: float | None = None) -> float:
    """Percentile of ``|error|`` a normal error covers at ``coverage`` standard deviations.

    ``100 erf(k / sqrt 2)``: 99.73 at the budget's ``k = 3`` (``Insertion.coverage``; default:
    the setup in force (:func:`tactstiff.setup.current`)). The measured touch error enters the
    budget at this percentile of its own distribution (:func:`touch_tilt_error`), so it stands
    on the same footing as the random errors known only as an RMS, which enter at ``k x RMS``.
    """
    coverage = current().insertion.coverage if coverage is None else coverage
    k = float(v.positive("coverage", v.scalar("coverage", coverage)))
    return 100.0 * erf(k / sqrt(2.0))


@dataclass(frozen=True)
class TouchError:
    """Error of the tilt sensed by touch, degrees (see :func:`touch_tilt_error`).

    Attributes
    ----------
    rms_deg : float
        RMS error.
    bound_deg : float
        Budget entry: the :func:`coverage_percentile` of the measured ``|error|``
        (``bound.value_deg``), or ``coverage x RMS`` for a given RMS.
    samples_deg : numpy.ndarray or None
        Measured signed errors ``xi_hat - xi`` the Monte Carlo resamples; None: it draws
        normal errors of ``rms_deg``.
    source : str
    bound : tactstiff.tactile.analysis.ErrorBound or None
        The measured percentile with its 95 % bootstrap interval; None for a given RMS.
    """

    rms_deg: float
    bound_deg: float
    samples_deg: np.ndarray | None
    source: str
    bound: ErrorBound | None = None


MAX_LOCALISATION_ERROR = 0.01
"""Largest RMS contact arc error accepted by :func:`touch_tilt_error`, m (the array spans
16 mm of arc)."""

MEASURED_TOUCH_SOURCE = (
    "measured: tactile.touch_error_bound(tactile.orientation_error_from_touch())"
)
"""Budget source of a touch error from :func:`tactstiff.tactile.orientation_error_from_touch`
(the percentile and its interval follow it in :attr:`TouchError.source`)."""


@per_setup
def _measured_touch_error() -> OrientationError:
    from . import tactile

    return tactile.orientation_error_from_touch()


def touch_tilt_error(
    localisation_error_rms: float | None = None,
    *,
    measured: OrientationError | None = None,
    setup: Insertion | None = None,
) -> TouchError:
    """Error of the tilt sensed by touch (Sec. 3.3), degrees.

    Parameters
    ----------
    localisation_error_rms : float, optional
        A given RMS contact arc error ``sigma_s``, m, in [0, 0.01]: it converts to a contact
        angle on the array's radius (:func:`tactstiff.tactile.arc_to_angle_deg`), averaged over
        the two fingers' independent estimates (``/ sqrt(2)``), with the bound
        ``setup.coverage`` times that RMS; the Monte Carlo then draws normal errors.
    measured : tactstiff.tactile.OrientationError, optional
        The measured tilt error from touch (:func:`tactstiff.tactile.orientation_error_from_touch`:
        the paper's thresholded centroid, both fingers, noisy frames): its RMS, the
        :func:`coverage_percentile` of its ``|error|`` with a bootstrap interval
        (:func:`tactstiff.tactile.analysis.touch_error_bound`) and the finite samples. With
        neither argument it is measured here (once per setup and session).
    setup : Insertion, optional
        Supplies ``coverage`` (default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    TouchError
    """
    s = current()
    setup = s.insertion if setup is None else setup
    if localisation_error_rms is None:
        from .tactile.analysis import touch_error_bound

        from_touch = _measured_touch_error() if measured is None else measured
        samples = np.asarray(from_touch.errors_deg, dtype=float)
        samples = samples[np.isfinite(samples)]
        bound = touch_error_bound(samples, percentile=coverage_percentile(setup.coverage))
        low, high = bound.ci_deg
        return TouchError(
            float(from_touch.rms_deg),
            bound.value_deg,
            samples,
            f"{MEASURED_TOUCH_SOURCE}: {bound.percentile:.2f}th percentile of |error| "
            f"{bound.value_deg:.3f} deg, 95 % [{low:.3f}, {high:.3f}], {bound.n} grasps",
            bound,
        )
    from .tactile import arc_to_angle_deg

    sigma_s = v.scalar("localisation_error_rms", localisation_error_rms)
    v.in_closed_interval("localisation_error_rms", sigma_s, 0.0, MAX_LOCALISATION_ERROR)
    rms = float(arc_to_angle_deg(sigma_s * 1e3, s.fingertip) / np.sqrt(2))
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


def hold_tilt_error(scan_rate: float, hold: HoldError | None = None) -> HoldError:
    """The hold error of the tactile controller at ``scan_rate`` (Sec. 5.1-5.2).

    The orientation error actual - desired over the final hold before the insertion, split
    into its static bias (signed, with its cause) and its random jitter, each the mean over
    seeded replicates with a 95 % interval (:func:`tactstiff.simulation.hold_error`).
    ``hold``, if given, is that result already computed (the insertion studies compute it
    once per rate and pass it on); otherwise it is simulated here.

    Raises
    ------
    ValueError
        If ``hold`` was simulated at another rate, or its jitter is negative.
    """
    rate = float(v.positive("scan_rate", v.scalar("scan_rate", scan_rate)))
    if hold is None:
        from . import simulation

        hold = simulation.hold_error(rate)
    if not np.isclose(float(hold.rate_hz), rate, rtol=1e-12, atol=0.0):
        raise ValueError(f"hold was simulated at {hold.rate_hz:g} Hz, not at {rate:g} Hz")
    v.as_real("hold.bias_deg", hold.bias_deg)
    v.nonnegative("hold.jitter_deg", hold.jitter_deg)
    return hold


def _hold_source(hold: HoldError, what: str) -> str:
    """Budget source text of the hold bias or jitter."""
    n = len(hold.seeds)
    if what == "bias":
        low, high = hold.bias_ci_deg
        return (
            f"simulation.hold_error({hold.rate_hz:g}): mean actual - desired over the final "
            f"hold {hold.bias_deg:+.3f} deg, 95 % [{low:+.3f}, {high:+.3f}] over {n} seeds; "
            f"cause: {hold.cause}"
        )
    low, high = hold.jitter_ci_deg
    return (
        f"simulation.hold_error({hold.rate_hz:g}): RMS about each trial's mean "
        f"{hold.jitter_deg:.3f} deg, 95 % [{low:.3f}, {high:.3f}] over {n} seeds"
    )


SETTLED_SOURCE = "simulated Figure 5 run: mean actual - desired over the final hold"
"""Budget source of :func:`settled_tilt` (its split follows in :attr:`Sourced.source`)."""


def settled_tilt(
    run: Run | None = None,
    *,
    time_s: ArrayLike | None = None,
    actual_deg: ArrayLike | None = None,
    desired_deg: ArrayLike | None = None,
    calculated_deg: ArrayLike | None = None,
) -> Sourced:
    """The persistent no-tactile tilt when the peg reaches the slot, degrees (Sec. 5.1).

    "Persistent" means still there at the end: the mean of actual - desired orientation over
    the final hold of the Figure 5 run (the last :data:`tactstiff.simulation.FINAL_HOLD`
    seconds, after the rotation, when the hand would carry the peg to the slot), signed. That
    is the peg's tilt off the slot axis (the desired orientation is vertical there), the same
    quantity as the tactile cases' hold error, so every case of the budget answers one
    question. It is the sum of the kinematic error the hand does not sense, actual -
    calculated (Figure 5's gap), and the stiffness controller's deflection, calculated -
    desired; both are reported in the source when ``calculated_deg`` is known. Not the
    largest error after the lift: the contacts slip during the rotation and part of it goes.

    Parameters
    ----------
    run : tactstiff.simulation.Run, optional
        The simulated run; its trial 0 is the no-tactile grasp. Default
        :func:`tactstiff.simulation.paper_runs`.
    time_s, actual_deg, desired_deg : array_like, optional
        Instead of ``run``: the Figure 5 trial's time (s) and orientations (deg), equally
        long (the :class:`tactstiff.studies.simulation.GraspNoTactile` fields).
    calculated_deg : array_like, optional
        The controller's estimate, for the split in the source.

    Returns
    -------
    Sourced
        The signed tilt and where it comes from.
    """
    from .simulation import FINAL_HOLD

    given = [x is not None for x in (time_s, actual_deg, desired_deg)]
    if any(given):
        if not all(given):
            raise ValueError("give time_s, actual_deg and desired_deg together, or none")
        if run is not None:
            raise ValueError("give either run or time_s/actual_deg/desired_deg, not both")
        t = np.asarray(v.as_real("time_s", time_s), dtype=float).ravel()
        act = np.asarray(v.as_real("actual_deg", actual_deg), dtype=float).ravel()
        des = np.asarray(v.as_real("desired_deg", desired_deg), dtype=float).ravel()
        calc = None
        if calculated_deg is not None:
            calc = np.asarray(v.as_real("calculated_deg", calculated_deg), dtype=float).ravel()
        if t.size == 0 or act.shape != t.shape or des.shape != t.shape:
            raise ValueError(
                "time_s, actual_deg and desired_deg must be non-empty and equally long"
            )
        if calc is not None and calc.shape != t.shape:
            raise ValueError("calculated_deg must be as long as time_s")
    else:
        if run is None:
            from . import simulation

            run = simulation.paper_runs()
        t = np.asarray(run.time_s, dtype=float)
        act = np.asarray(run.actual_deg, dtype=float)[:, 0]
        des = np.asarray(run.desired_deg, dtype=float)[:, 0]
        calc = np.asarray(run.calculated_deg, dtype=float)[:, 0]
    hold = t >= t[-1] - FINAL_HOLD
    tilt = float(np.mean((act - des)[hold]))
    source = f"{SETTLED_SOURCE} ({FINAL_HOLD:g} s)"
    if calc is not None:
        kin = float(np.mean((act - calc)[hold]))
        source += (
            f" = actual - calculated {kin:+.2f} deg (not sensed) + calculated - desired "
            f"{tilt - kin:+.2f} deg (stiffness deflection)"
        )
    return Sourced(tilt, source)


def friction_limited_tilt(mu: float | None = None, *, peg: Peg | None = None) -> Sourced:
    """Friction-cone limit on the handle's tilt (Sec. 2, eqs 1-2), degrees.

    With ``mu`` None, the configured fingertip friction of the setup in force
    (:func:`tactstiff.setup.current`), or, unset, the friction coefficient that makes the
    limit the paper's 10 deg for the handle and tips (Sec. 5.1; 2 cm and 15.7 mm in the
    paper), :func:`paper_finger_friction`. ``peg`` defaults to the setup in force.
    """
    s = current()
    peg = s.peg if peg is None else peg
    d, r_f = peg.handle_width, s.fingertip.contact_radius
    if mu is not None:
        mu = float(v.nonnegative("mu", v.scalar("mu", mu)))
    if mu is None:
        if s.contact.friction is None:
            mu, src = paper_finger_friction(handle_width=d), "mu for the paper's 10 deg bound"
        else:
            mu, src = friction.configured_friction(), "the configured fingertip friction"
    else:
        src = "given mu"
    tilt = friction.limiting_orientation(mu, d, r_f)
    return Sourced(float(tilt), f"friction.limiting_orientation(mu={float(mu):.3f}), {src}")


def paper_finger_friction(
    *, handle_width: float | None = None, tip_radius: float | None = None
) -> float:
    """Finger-handle friction that makes Figure 2's limit the paper's 10 deg (Sec. 5.1).

    The paper states the 10 deg prediction but not ``mu``; inverting eqs 1-2
    (:func:`tactstiff.friction.friction_for_orientation`) for the handle width and the tip
    radius (default: the setup in force, :func:`tactstiff.setup.current`; the paper's 20 mm
    handle and 15.7 mm tips give 0.453).
    """
    return friction.paper_bound_friction(handle_width, tip_radius)


# --- the budget -----------------------------------------------------------------------------


@dataclass(frozen=True)
class ErrorContributions:
    """The error sources of one case (tilts in degrees, ``positioning_error`` in m).

    ``random`` names the entries that are RMS values of random errors; the budget multiplies
    them by ``Insertion.coverage``. ``systematic`` names the entries that are fixed, signed
    offsets: they add linearly (at their magnitude) in both totals. The rest are bounds of
    random errors: added in the worst case, root-sum-squared in the RSS total.
    """

    initial_tilt_deg: float = 0.0
    localisation_tilt_deg: float = 0.0
    hold_bias_deg: float = 0.0
    hold_jitter_deg: float = 0.0
    positioning_error: float = 0.0
    sources: Mapping[str, str] = field(default_factory=dict)
    random: tuple[str, ...] = ("hold_jitter_deg",)
    systematic: tuple[str, ...] = ("hold_bias_deg",)


CONTRIBUTIONS = {
    "initial_tilt_deg": "initial orientation uncertainty",
    "localisation_tilt_deg": "contact localisation (as tilt)",
    "hold_bias_deg": "hold bias (static, signed)",
    "hold_jitter_deg": "hold jitter (random)",
    "positioning_error": "finger positioning error",
}
"""Budget rows, in order: field of :class:`ErrorContributions` -> row label."""


def default_cases(
    *,
    mu: float | None = None,
    peg: Peg | None = None,
    setup: Insertion | None = None,
    touch: TouchError | OrientationError | None = None,
    hold: Mapping[float, HoldError] | None = None,
    settled: Sourced | None = None,
) -> dict[str, ErrorContributions]:
    """The paper's cases, every number computed by the package.

    * ``no tactile, friction limit``: the tilt can be anything up to the Sec. 2 limit and is
      not sensed (Sec. 5.1);
    * ``no tactile, settled``: the simulated persistent tilt (:func:`settled_tilt`), a
      systematic entry;
    * ``tactile 25 Hz`` / ``tactile 200 Hz``: the tilt is sensed and compensated, leaving the
      touch error (its :func:`coverage_percentile`), the hold bias and the hold jitter at the
      array's scan rate and its improved one (25 and 200 Hz in the paper).

    Parameters
    ----------
    mu : float, optional
        Finger-handle friction of the friction-limit case (default as
        :func:`friction_limited_tilt`).
    peg, setup : Peg, Insertion, optional
        Geometry and error parameters (SI; default: the setup in force
        (:func:`tactstiff.setup.current`)).
    touch : TouchError or tactstiff.tactile.OrientationError, optional
        The measured touch error (default measured by :func:`touch_tilt_error`).
    hold : mapping of float to tactstiff.simulation.HoldError, optional
        Scan rate (Hz) -> simulated hold error (:func:`tactstiff.simulation.hold_error`);
        missing rates are simulated.
    settled : Sourced, optional
        The persistent no-tactile tilt (default :func:`settled_tilt` of the paper's run).
    """
    s = current()
    peg = s.peg if peg is None else peg
    setup = s.insertion if setup is None else setup
    pos = setup.positioning_error
    pos_src = "assumed (Insertion.positioning_error)"
    limit = friction_limited_tilt(mu, peg=peg)
    settled = settled_tilt() if settled is None else settled
    touch = _as_touch(touch, setup)
    hold = {} if hold is None else {float(r): h for r, h in hold.items()}
    cases = {
        "no tactile, friction limit": ErrorContributions(
            initial_tilt_deg=limit.value,
            positioning_error=pos,
            sources={"initial_tilt_deg": limit.source, "positioning_error": pos_src},
            random=(),
            systematic=(),
        ),
        "no tactile, settled": ErrorContributions(
            initial_tilt_deg=settled.value,
            positioning_error=pos,
            sources={"initial_tilt_deg": settled.source, "positioning_error": pos_src},
            random=(),
            systematic=("initial_tilt_deg",),
        ),
    }
    for rate in (s.tactile_array.scan_rate, s.tactile_array.improved_scan_rate):
        h = hold_tilt_error(rate, hold.get(float(rate)))
        cases[f"tactile {rate:g} Hz"] = ErrorContributions(
            localisation_tilt_deg=touch.bound_deg,
            hold_bias_deg=float(h.bias_deg),
            hold_jitter_deg=float(h.jitter_deg),
            positioning_error=pos,
            sources={
                "initial_tilt_deg": "sensed and compensated (Sec. 3.3)",
                "localisation_tilt_deg": touch.source,
                "hold_bias_deg": _hold_source(h, "bias"),
                "hold_jitter_deg": _hold_source(h, "jitter"),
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
    peg: Peg | None = None,
    setup: Insertion | None = None,
    combine: str | Sequence[str] = ("worst", "rss"),
    touch: TouchError | OrientationError | None = None,
    hold: Mapping[float, HoldError] | None = None,
    settled: Sourced | None = None,
) -> list[dict]:
    """Tolerance budget of the insertion: one row per error source and a total per case.

    Each tilt contribution moves the tip by ``L sin(tilt)`` (Sec. 5.2); the positioning error
    moves it directly. Random entries (``ErrorContributions.random``) enter at
    ``setup.coverage`` times their RMS; systematic entries (``ErrorContributions.systematic``,
    the hold bias, the persistent no-tactile tilt) keep their sign on their row. The total
    tilt adds every entry's magnitude (``"worst"``), or adds the systematic magnitudes to the
    root-sum-square of the rest (``"rss"``: a fixed offset does not average out); the total
    tip error adds the positioning error the same way (linearly, or in quadrature). The total
    row is checked against the chamfer allowance, the entry limit ``theta_m`` and Whitney's
    wedging tilt (see the condition functions).

    Parameters
    ----------
    cases : mapping of str to ErrorContributions, optional
        Default :func:`default_cases` (with ``touch``, ``hold`` and ``settled``).
    peg, setup : Peg, Insertion, optional
        Geometry and error parameters (SI; default: the setup in force
        (:func:`tactstiff.setup.current`)).
    combine : {"worst", "rss"} or sequence of them
        How the contributions add; one total row per mode (default both: the worst-case
        stack-up and the root-sum-square).
    touch, hold, settled : optional
        The measured inputs of :func:`default_cases` (used only when ``cases`` is None).

    Returns
    -------
    list of dict
        Rows with the keys :data:`BUDGET_COLUMNS`; lengths in mm (tip errors as magnitudes);
        the pass/fail columns are empty strings on the contribution rows.
    """
    s = current()
    peg = s.peg if peg is None else peg
    setup = s.insertion if setup is None else setup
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
        fixed, spread, positioning = [], [], 0.0
        for name, label in CONTRIBUTIONS.items():
            value = float(v.as_real(name, getattr(contrib, name)))
            if name in contrib.random:
                value = abs(value) * setup.coverage
                label = f"{label}, {setup.coverage:g} x RMS"
            elif name not in contrib.systematic:
                value = abs(value)
            if name == "positioning_error":
                tilt, tip = 0.0, value
                positioning = value
            else:
                tilt, tip = value, abs(tip_lateral_error(value, setup.lever_arm))
                (fixed if name in contrib.systematic else spread).append(abs(value))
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
            rows.append(_total_row(case, mode, fixed, spread, positioning, allowance, peg, setup))
    return rows


_ADD = {"worst": lambda xs: float(np.sum(xs)), "rss": lambda xs: float(np.hypot.reduce(xs))}


def _total_row(case, mode, fixed, spread, positioning, allowance, peg, setup) -> dict:
    total_tilt = float(np.sum(fixed)) + _ADD[mode]([0.0, *spread])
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
    v.one_of("mode", mode, ("worst", "rss"))
    rows = _budget_rows(rows)
    return {r["case"]: r for r in rows if r["contribution"] == f"total ({mode})"}


def _budget_rows(rows) -> list[Mapping]:
    """Check that ``rows`` is a sequence of :func:`insertion_budget` rows."""
    if isinstance(rows, (str, bytes, Mapping)) or not isinstance(rows, Sequence):
        raise ValueError(f"rows must be a list of insertion_budget rows (got {v.show(rows)})")
    for r in rows:
        if not isinstance(r, Mapping) or not {"case", "contribution"} <= set(r):
            raise ValueError(
                "rows must be a list of insertion_budget rows, mappings with 'case' and "
                f"'contribution' (got {v.show(r)})"
            )
    return list(rows)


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
    for r in _budget_rows(rows):
        total = r["contribution"].startswith("total")

        def num(x, fmt, bold=total):
            s = "" if x == "" else format(x, fmt)
            return f"**{s}**" if bold and s else s

        signed = "+.2f" if r["tilt_deg"] != "" and float(r["tilt_deg"]) < 0 else ".2f"
        cells = [
            r["case"],
            r["contribution"],
            num(r["tilt_deg"], signed),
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
    *,
    hold_bias_deg: float = 0.0,
    hold_jitter_deg: float = 0.0,
    peg: Peg | None = None,
    setup: Insertion | None = None,
) -> float:
    """Largest RMS contact-localisation error (m of arc) for which the tactile case passes.

    Inverts the worst-case budget: the tilt left for touch is ``asin((allowance - e_pos) /
    L)`` minus the hold bias's magnitude and ``setup.coverage`` times the hold jitter, divided
    by ``setup.coverage``; times ``sqrt(2)`` (two fingers) and the array's radius. ``peg``,
    ``setup`` and the fingertip default to the setup in force (:func:`tactstiff.setup.current`).
    """
    s = current()
    peg = s.peg if peg is None else peg
    setup = s.insertion if setup is None else setup
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    room = allowance - setup.positioning_error
    if room <= 0:
        return 0.0
    bias = abs(v.scalar_in("hold_bias_deg", hold_bias_deg, -90.0, 90.0))
    jitter = v.scalar_in("hold_jitter_deg", hold_jitter_deg, 0.0, 90.0)
    tilt = np.radians(tilt_for_tip_error(min(room, setup.lever_arm), setup.lever_arm))
    tilt -= np.radians(bias + setup.coverage * jitter)
    return max(0.0, float(tilt / setup.coverage * np.sqrt(2) * s.fingertip.sensor_radius))


# --- Monte Carlo ----------------------------------------------------------------------------


@dataclass(frozen=True)
class SuccessRate:
    """Monte Carlo outcome of sampled grasps, arrays over the sweep.

    Every grasp ends in one outcome: *inserted*; *jammed* (it crossed the chamfer but its
    tilt could not enter or could wedge); *missed* (the tip missed the chamfer); or *not
    sensed* (tactile cases only: the contact lay beyond the array's edge, the hand knows it
    has no tilt reading and regrasps instead of inserting; see :func:`success_rate`).

    Attributes
    ----------
    probability, low, high : numpy.ndarray
        P(inserted): the fraction of grasps that insert on the first attempt, jamming
        counted, with its Wilson 95 % band.
    successes : numpy.ndarray
        Number of insertions.
    trials : int
        Grasps per point.
    not_sensed : numpy.ndarray
        Number of grasps not sensed (zeros without tactile sensing).
    crossed : numpy.ndarray
        Number of grasps whose tip crossed the chamfer (inserted or jammed).
    """

    probability: np.ndarray
    low: np.ndarray
    high: np.ndarray
    successes: np.ndarray
    trials: int
    not_sensed: np.ndarray
    crossed: np.ndarray

    @property
    def jammed(self) -> np.ndarray:
        """Number of grasps that crossed the chamfer but jammed or could wedge."""
        return self.crossed - self.successes

    @property
    def p_crosses(self) -> np.ndarray:
        """P(the tip crosses the chamfer)."""
        return self.crossed / self.trials

    @property
    def p_jams(self) -> np.ndarray:
        """P(crosses the chamfer, then jams or can wedge)."""
        return self.jammed / self.trials

    @property
    def failed(self) -> np.ndarray:
        """Number of failed insertions: ``trials - successes - not_sensed``."""
        return self.trials - self.successes - self.not_sensed

    @property
    def success_after_regrasp(self) -> np.ndarray:
        """Success fraction when every not-sensed grasp is retried until sensed,
        ``successes / (trials - not_sensed)`` (NaN where nothing was sensed)."""
        sensed = self.trials - self.not_sensed
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(sensed > 0, self.successes / sensed, np.nan)


def array_half_range_deg() -> float:
    """Largest contact angle the array sees from its centre: ``(rows p / 2) / r_sensor``, for
    the array and fingertip of the setup in force (:func:`tactstiff.setup.current`; the
    paper's 8-row array: 34.46 deg)."""
    from .tactile import arc_to_angle_deg

    s = current()
    half_arc_mm = s.tactile_array.rows * s.tactile_array.pitch / 2 / MM
    return float(arc_to_angle_deg(half_arc_mm, s.fingertip))


MIN_D_OVER_RF = 1 / friction.MAX_RADIUS_RATIO
"""Smallest object width over tip radius accepted (the flat-jaw limit of Figure 2)."""


def _mu_and_ratio(mu: ArrayLike, ratio: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Checked, broadcast friction coefficients and ``d / r_f`` ratios (``inf`` allowed)."""
    mu = v.nonnegative("mu", mu, allow_inf=True)
    ratio = v.positive("d_over_rf", ratio, allow_inf=True)
    if (ratio < MIN_D_OVER_RF).any():
        raise ValueError(f"d_over_rf must be >= {MIN_D_OVER_RF:g} (got {ratio.min():g})")
    return v.broadcast(mu=mu, d_over_rf=ratio)


def not_sensed_exact(mu: ArrayLike, *, d_over_rf: ArrayLike | None = None) -> np.ndarray:
    """Closed-form fraction of grasps whose tilt lies beyond the array's edge.

    With the tilt uniform in ``+-xi_max(mu, d, r_f)`` (eqs 1-2), ``1 - min(1, h / xi_max)``
    with ``h`` the array's half-range (:func:`array_half_range_deg`, 34.46 deg): zero up to
    the friction whose cone reaches the array's edge (``mu`` = 1.76 at the paper's ``d/r_f``).
    The tip radius and the default ``d_over_rf`` are those of the setup in force
    (:func:`tactstiff.setup.current`). Checks the not-sensed counts of :func:`success_rate`.
    """
    s = current()
    r_f = s.fingertip.contact_radius
    ratio = s.peg.handle_width / r_f if d_over_rf is None else d_over_rf
    mu, ratio = _mu_and_ratio(mu, ratio)
    xi_max = np.asarray(friction.limiting_orientation(mu, ratio * r_f, r_f), dtype=float)
    h = array_half_range_deg()
    with np.errstate(divide="ignore"):
        return 1.0 - np.minimum(1.0, np.where(xi_max > 0, h / xi_max, np.inf))


def _point_seed(seed: int, mu: float, ratio: float) -> np.random.SeedSequence:
    """The random stream of one Monte Carlo point, from its identity ``(seed, mu, d/r_f)``:
    a point computed alone equals the same point inside a sweep. ``mu`` and ``d/r_f`` enter
    rounded to 10 significant digits (:func:`tactstiff.seeds.identity_seed`), so a computed
    ``mu`` one ulp off on another processor draws the same grasps."""
    return np.random.SeedSequence([int(seed), identity_seed("insertion", mu, ratio)])


def _hold_terms(
    scan_rate: float,
    hold: HoldError | None,
    hold_bias_deg: float | None,
    hold_jitter_deg: float | None,
) -> tuple[float, float]:
    """Signed hold bias and jitter RMS (deg): the given values, else from the hold error."""
    if hold_bias_deg is None or hold_jitter_deg is None:
        h = hold_tilt_error(scan_rate, hold)
        hold_bias_deg = h.bias_deg if hold_bias_deg is None else hold_bias_deg
        hold_jitter_deg = h.jitter_deg if hold_jitter_deg is None else hold_jitter_deg
    bias = v.scalar_in("hold_bias_deg", hold_bias_deg, -90.0, 90.0)
    return bias, v.scalar_in("hold_jitter_deg", hold_jitter_deg, 0.0, 90.0)


def _touch_samples(
    touch: TouchError | OrientationError | None, touch_error_deg: float | None, setup: Insertion
) -> tuple[float, np.ndarray | None]:
    """RMS (rad) and signed samples (rad, or None: normal errors of that RMS) of the touch error."""
    samples = None
    if touch_error_deg is None:
        measured = _as_touch(touch, setup)
        sigma, samples = measured.rms_deg, measured.samples_deg
    else:
        sigma = touch_error_deg
    sigma = np.radians(v.scalar_in("touch_error_deg", sigma, 0.0, 90.0))
    samples = None if samples is None or samples.size == 0 else np.radians(samples)
    return float(sigma), samples


MAX_TRIALS = 10_000_000
"""Most sampled grasps per point of :func:`success_rate` (a few arrays of this length)."""


def success_rate(
    mu: ArrayLike,
    *,
    d_over_rf: ArrayLike | None = None,
    tactile: bool = False,
    scan_rate: float | None = None,
    trials: int = 100_000,
    seed: int = 0,
    peg: Peg | None = None,
    setup: Insertion | None = None,
    touch: TouchError | OrientationError | None = None,
    touch_error_deg: float | None = None,
    hold: HoldError | None = None,
    hold_bias_deg: float | None = None,
    hold_jitter_deg: float | None = None,
    initial_tilt_deg: float | None = None,
    require_no_wedging: bool = True,
) -> SuccessRate:
    """Probability that a grasp inserts the peg on the first attempt, by Monte Carlo (Sec. 5.2).

    The analytic chain, per sampled grasp: initial tilt uniform in ``+-xi_max(mu, d, r_f)``
    (eqs 1-2: every tilt inside the friction cones is an equilibrium, and nothing in the paper
    favours one), or the given ``initial_tilt_deg``; without tactile sensing it stays
    (Sec. 5.1). With it, the tilt is sensed and compensated, leaving actual - desired
    ``= -e + b + s z``: minus a touch error ``e`` resampled, with its sign, from the errors
    ``tactstiff.tactile`` measured (or normal with the RMS of :func:`touch_tilt_error`
    without them), plus the hold bias ``b`` (a constant shift with its sign) and the hold
    jitter (zero-mean normal of RMS ``s``), both from :func:`tactstiff.simulation.hold_error`.
    The tip error adds a uniform positioning error within ``+-setup.positioning_error``.
    Three outcomes of a sensed grasp: it **crosses the chamfer** (the tip within the
    allowance); of those, it **jams or wedges** when its tilt is at or above ``theta_m`` (it
    cannot enter) or above Whitney's wedging tilt ``theta_w`` (:func:`wedging_tilt`: two-point
    contact shallower than ``mu D``, where the insertion force can wedge it); otherwise it is
    **inserted**. The wedging rule is conservative: the stiffness-controlled peg's compliance
    may let a wedged peg recover, which this chain does not model, so every grasp that can
    wedge counts as jammed. ``probability`` is P(inserted) (``require_no_wedging=False``
    counts crossing and entering alone, the looser criterion used before).

    Tilts beyond the array's edge (``|tilt|`` above :func:`array_half_range_deg`, 34.46 deg:
    friction above 1.76 at the paper's ``d/r_f``) put the contact off the sensing rows. The
    hand then has no tilt reading and knows it (no element above the detection threshold, or
    the peak on the edge row), so it does not insert: the grasp is counted as *not sensed*,
    a third outcome (``SuccessRate.not_sensed``), neither a success nor a failed insertion;
    a hand that regrasps until it senses the tilt succeeds with
    ``SuccessRate.success_after_regrasp``. The touch errors are those of tilts within the
    Sec. 5.1 friction bound (10 deg, contacts a pitch inside the array); the edge rows'
    larger errors at tilts near 34 deg are not modelled.

    The analytic chain rather than the batched simulation: every step has a closed form, so
    10^5 grasps per point take milliseconds and the result has no time-step error; the
    simulation supplies the hold error that enters it. Each point's random stream comes from
    its identity ``(seed, mu, d/r_f)``, and the draws do not depend on the error sizes, so
    cases run with one seed share their grasps (common random numbers: the 25 and 200 Hz
    cases differ only by their hold errors).

    Parameters
    ----------
    mu : float or array_like
        Finger-handle friction coefficient(s), >= 0: one Monte Carlo point each.
    d_over_rf : float or array_like, optional
        Handle width over tip radius (default the setup's, the paper's 20 / 15.7); the tip
        radius stays the setup's (15.7 mm in the paper). Broadcast against ``mu``.
    tactile : bool
        Whether the tilt is sensed by touch.
    scan_rate : float, optional
        Tactile update rate, Hz (default the setup's array's, the paper's 25 Hz; the 200 Hz of
        an improved sensor, Sec. 5.2). This and ``touch``, ``touch_error_deg``, ``hold``,
        ``hold_bias_deg`` and ``hold_jitter_deg`` describe the sensing, so they are refused
        without ``tactile``.
    trials : int
        Grasps per point (10^5).
    seed : int
        Seed of the points' streams (with each point's ``mu`` and ``d/r_f``).
    touch : TouchError or tactstiff.tactile.OrientationError, optional
        The measured touch error whose samples are resampled (default measured by
        :func:`touch_tilt_error`).
    touch_error_deg : float, optional
        Override the touch error: normal with this RMS instead of the samples.
    hold : tactstiff.simulation.HoldError, optional
        The hold error at ``scan_rate`` (default simulated by :func:`hold_tilt_error`).
    hold_bias_deg, hold_jitter_deg : float, optional
        Override the hold bias (signed) or jitter RMS, degrees (e.g. an end of the bias's
        interval, as a sensitivity).
    initial_tilt_deg : float, optional
        A fixed initial tilt instead of the uniform draw (the persistent no-tactile tilt).
    require_no_wedging : bool
        Count a grasp whose tilt could wedge as jammed (default: P(inserted)).
    peg, setup : Peg, Insertion, optional
        Geometry and error parameters (SI; default: the setup in force
        (:func:`tactstiff.setup.current`), which also supplies the tip radius and the array).

    Returns
    -------
    SuccessRate
    """
    s = current()
    peg = s.peg if peg is None else peg
    setup = s.insertion if setup is None else setup
    trials = v.integer("trials", trials, 1, MAX_TRIALS, why="memory: one array per point")
    seed = v.integer("seed", seed, 0, 2**63 - 1, why="a numpy seed")
    v.flag("tactile", tactile)
    v.flag("require_no_wedging", require_no_wedging)
    sensing = {
        "scan_rate": scan_rate,
        "touch": touch,
        "touch_error_deg": touch_error_deg,
        "hold": hold,
        "hold_bias_deg": hold_bias_deg,
        "hold_jitter_deg": hold_jitter_deg,
    }
    given = [name for name, value in sensing.items() if value is not None]
    if given and not tactile:
        verb = "is a tactile-sensing option" if len(given) == 1 else "are tactile-sensing options"
        raise ValueError(f"{', '.join(given)} {verb}: pass tactile=True or leave them out")
    scan_rate = s.tactile_array.scan_rate if scan_rate is None else scan_rate
    scan_rate = float(v.positive("scan_rate", v.scalar("scan_rate", scan_rate)))
    r_f = s.fingertip.contact_radius
    ratio = peg.handle_width / r_f if d_over_rf is None else d_over_rf
    mu, ratio = _mu_and_ratio(mu, ratio)
    xi_max = np.radians(np.asarray(friction.limiting_orientation(mu, ratio * r_f, r_f)))
    fixed = None
    if initial_tilt_deg is not None:
        fixed = np.radians(v.scalar_in("initial_tilt_deg", initial_tilt_deg, -90.0, 90.0))
    if tactile:
        sigma, samples = _touch_samples(touch, touch_error_deg, setup)
        bias, jitter = (
            np.radians(x) for x in _hold_terms(scan_rate, hold, hold_bias_deg, hold_jitter_deg)
        )
        edge = np.radians(array_half_range_deg())
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = np.radians(max_entry_tilt(peg.diameter, peg.clearance))
    theta_w = np.radians(wedging_tilt(peg.diameter, peg.clearance, setup.slot_friction))
    successes = np.empty(mu.size, dtype=np.int64)
    crossed = np.empty(mu.size, dtype=np.int64)
    not_sensed = np.zeros(mu.size, dtype=np.int64)
    points = zip(mu.ravel(), ratio.ravel(), xi_max.ravel(), strict=True)
    for i, (m, q, limit) in enumerate(points):
        rng = np.random.default_rng(_point_seed(seed, float(m), float(q)))
        unit = rng.random(trials)
        tilt = np.full(trials, fixed) if fixed is not None else limit * (2 * unit - 1)
        shift = setup.positioning_error * (2 * rng.random(trials) - 1)
        sensed = np.ones(trials, dtype=bool)
        if tactile:
            if samples is None:
                e = sigma * rng.standard_normal(trials)
            else:
                e = samples[rng.integers(0, samples.size, trials)]
            sensed = np.abs(tilt) <= edge
            tilt = np.where(sensed, bias - e + jitter * rng.standard_normal(trials), tilt)
            not_sensed[i] = trials - np.count_nonzero(sensed)
        tip = setup.lever_arm * np.sin(tilt) + shift
        crosses = sensed & (np.abs(tip) <= allowance)
        ok = crosses & (np.abs(tilt) < theta_m)
        if require_no_wedging:
            ok &= np.abs(tilt) <= theta_w
        successes[i] = np.count_nonzero(ok)
        crossed[i] = np.count_nonzero(crosses)
    successes = successes.reshape(mu.shape)
    crossed = crossed.reshape(mu.shape)
    not_sensed = not_sensed.reshape(mu.shape)
    low, high = wilson_interval(successes, trials)
    return SuccessRate(
        successes / trials,
        np.asarray(low),
        np.asarray(high),
        successes,
        trials,
        not_sensed,
        crossed,
    )


def no_tactile_success_exact(
    mu: ArrayLike,
    *,
    d_over_rf: ArrayLike | None = None,
    peg: Peg | None = None,
    setup: Insertion | None = None,
    require_no_wedging: bool = True,
) -> np.ndarray:
    """Closed-form success probability without tactile sensing and without positioning error.

    With the tilt uniform in ``+-xi_max`` the tip crosses the chamfer when
    ``|theta| <= asin(A / L)``; the peg enters when ``|theta| < theta_m`` and cannot wedge
    when ``|theta| <= theta_w`` (with ``require_no_wedging``, the default, as
    :func:`success_rate`); so ``P = min(1, min(asin(A / L), theta_m, theta_w) / xi_max)``.
    ``peg``, ``setup`` and the tip radius default to the setup in force
    (:func:`tactstiff.setup.current`). Checks :func:`success_rate`.
    """
    s = current()
    peg = s.peg if peg is None else peg
    setup = s.insertion if setup is None else setup
    r_f = s.fingertip.contact_radius
    ratio = peg.handle_width / r_f if d_over_rf is None else d_over_rf
    mu, ratio = _mu_and_ratio(mu, ratio)
    xi_max = np.radians(np.asarray(friction.limiting_orientation(mu, np.multiply(ratio, r_f), r_f)))
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    tilt_ok = min(
        np.arcsin(min(allowance / setup.lever_arm, 1.0)),
        np.radians(max_entry_tilt(peg.diameter, peg.clearance)),
    )
    if v.flag("require_no_wedging", require_no_wedging):
        tilt_ok = min(
            tilt_ok, np.radians(wedging_tilt(peg.diameter, peg.clearance, setup.slot_friction))
        )
    with np.errstate(divide="ignore"):
        return np.minimum(1.0, np.where(xi_max > 0, tilt_ok / xi_max, np.inf))


def without_positioning_error(setup: Insertion | None = None) -> Insertion:
    """``setup`` with the positioning error set to zero (for the closed-form checks; default:
    the setup in force, :func:`tactstiff.setup.current`)."""
    setup = current().insertion if setup is None else setup
    return replace(setup, positioning_error=0.0)


# --- failures by cause ----------------------------------------------------------------------

FAILURE_CAUSES = ("not sensed", "touch tail", "hold bias", "hold jitter")
"""The causes of :func:`failure_causes`, in the order they are added."""


@dataclass(frozen=True)
class FailureCauses:
    """``1 - P(success)`` of a tactile case split by cause (Sec. 5.2), see :func:`failure_causes`.

    Attributes
    ----------
    mu, d_over_rf, scan_rate_hz : float
        The grasp's friction and width ratio, and the tactile scan rate.
    causes : tuple of str
        :data:`FAILURE_CAUSES`.
    probability : numpy.ndarray
        ``(4,)``: each cause's share of ``1 - P(success)``; they add up to ``failure``. The
        bias and jitter shares are increments and can be negative (a shift towards the
        lighter tail of the touch error rescues grasps).
    ci : numpy.ndarray
        ``(4, 2)``: 95 % bootstrap interval of each share over the touch-error samples (the
        not-sensed share is exact).
    failure : float
        ``1 - P(success)``, not-sensed grasps included.
    failure_ci : (float, float)
        Its 95 % bootstrap interval.
    failure_boot : numpy.ndarray
        ``(n_boot,)``: the bootstrap replicates of ``failure``. Two calls with the same touch
        samples, ``n_boot`` and ``seed`` resample the same grasps, so the difference of their
        replicates is a paired bootstrap of the difference (e.g. 200 Hz minus 25 Hz).
    bias_deg, bias_ci_deg, jitter_deg : float, (float, float), float
        The hold bias (signed) with its interval over seeds, and the jitter RMS.
    failure_at_bias_ci : (float, float)
        ``failure`` with the bias at each end of its interval (the sensitivity).
    n_touch : int
        Number of touch-error samples.
    """

    mu: float
    d_over_rf: float
    scan_rate_hz: float
    causes: tuple[str, ...]
    probability: np.ndarray
    ci: np.ndarray
    failure: float
    failure_ci: tuple[float, float]
    failure_boot: np.ndarray
    bias_deg: float
    bias_ci_deg: tuple[float, float]
    jitter_deg: float
    failure_at_bias_ci: tuple[float, float]
    n_touch: int

    def table(self) -> dict[str, list]:
        """One row per cause: ``cause, probability, low, high`` (and a ``total`` row)."""
        return {
            "cause": [*self.causes, "total"],
            "probability": [*map(float, self.probability), self.failure],
            "low": [*map(float, self.ci[:, 0]), self.failure_ci[0]],
            "high": [*map(float, self.ci[:, 1]), self.failure_ci[1]],
        }


_JITTER_NODES = np.linspace(-6.0, 6.0, 241)
"""Standard-normal nodes of the jitter integral (trapezoid weights, 0.05 sigma apart)."""


def _success_given_tilt(tilt: np.ndarray, peg: Peg, setup: Insertion) -> np.ndarray:
    """Exact probability over the uniform positioning error that a tilt (rad) inserts."""
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = np.radians(max_entry_tilt(peg.diameter, peg.clearance))
    tip = setup.lever_arm * np.sin(tilt)
    p = setup.positioning_error
    if p > 0:
        inside = np.clip(np.minimum(allowance - tip, p) - np.maximum(-allowance - tip, -p), 0, None)
        ok = inside / (2 * p)
    else:
        ok = (np.abs(tip) <= allowance).astype(float)
    return np.where(np.abs(tilt) < theta_m, ok, 0.0)


def failure_causes(
    mu: float | None = None,
    *,
    d_over_rf: float | None = None,
    scan_rate: float | None = None,
    touch: TouchError | OrientationError | None = None,
    hold: HoldError | None = None,
    hold_bias_deg: float | None = None,
    hold_bias_ci_deg: tuple[float, float] | None = None,
    hold_jitter_deg: float | None = None,
    peg: Peg | None = None,
    setup: Insertion | None = None,
    n_boot: int = 1000,
    seed: int = 0,
) -> FailureCauses:
    """Why a tactile grasp misses the chamfer: ``1 - P(crosses)`` split into its causes (Sec. 5.2).

    The chamfer-crossing part of :func:`success_rate` (``require_no_wedging=False``: the
    jammed grasps, which crossed, are not decomposed here), computed exactly instead of
    sampled: the
    positioning error is integrated in closed form, the jitter by quadrature, the touch error
    averaged over its measured samples. The causes are added one at a time, each share the
    increase of ``1 - P(success)`` it brings:

    1. *not sensed*: ``1 - min(1, h / xi_max)``, the tilt beyond the array's edge
       (:func:`not_sensed_exact`);
    2. *touch tail*: the sensed grasps that fail with the touch error alone (``-e``, with the
       positioning error): its tail beyond the allowance;
    3. *hold bias*: the extra failures when the residual is shifted by the signed bias
       (``-e + b``): a shift moves the touch error's tail over the allowance on one side;
    4. *hold jitter*: the extra failures of the zero-mean normal jitter (``-e + b + s z``).

    The intervals are bootstrap intervals over the touch-error samples (the tail rests on a
    few of them); ``failure_at_bias_ci`` repeats the total at the ends of the bias's interval
    over the simulation's seeds.

    Parameters
    ----------
    mu : float, optional
        Finger-handle friction (default the setup's,
        :func:`tactstiff.friction.configured_friction`).
    d_over_rf : float, optional
        Handle width over tip radius (default the setup's, the paper's 20 / 15.7).
    scan_rate : float, optional
        Tactile update rate, Hz (default the setup's array's, the paper's 25 Hz).
    touch : TouchError or tactstiff.tactile.OrientationError, optional
        The measured touch error (default :func:`touch_tilt_error`); it must have samples.
    hold : tactstiff.simulation.HoldError, optional
        The hold error at ``scan_rate`` (default simulated by :func:`hold_tilt_error`).
    hold_bias_deg, hold_bias_ci_deg, hold_jitter_deg : optional
        Override the bias (signed), its interval, or the jitter RMS, degrees.
    peg, setup : Peg, Insertion, optional
        Default: the setup in force (:func:`tactstiff.setup.current`).
    n_boot : int
        Bootstrap resamples of the touch errors.
    seed : int
        Seed of the bootstrap.

    Returns
    -------
    FailureCauses
    """
    here = current()
    peg = here.peg if peg is None else peg
    setup = here.insertion if setup is None else setup
    scan_rate = here.tactile_array.scan_rate if scan_rate is None else scan_rate
    mu = (
        friction.configured_friction()
        if mu is None
        else float(v.nonnegative("mu", v.scalar("mu", mu)))
    )
    d_default = here.peg.handle_width / here.fingertip.contact_radius
    ratio = d_default if d_over_rf is None else d_over_rf
    mu, ratio = (float(x) for x in _mu_and_ratio(mu, v.scalar("d_over_rf", ratio, allow_inf=True)))
    _, samples = _touch_samples(touch, None, setup)
    if samples is None:
        raise ValueError("touch must carry measured samples (a TouchError from a measurement)")
    bias_deg, jitter_deg = _hold_terms(scan_rate, hold, hold_bias_deg, hold_jitter_deg)
    if hold_bias_ci_deg is None:
        if hold is None and hold_bias_deg is not None:
            hold_bias_ci_deg = (bias_deg, bias_deg)
        else:
            hold_bias_ci_deg = tuple(hold_tilt_error(scan_rate, hold).bias_ci_deg)
    lo_b, hi_b = (float(x) for x in v.as_real("hold_bias_ci_deg", hold_bias_ci_deg))
    sensed = 1.0 - float(not_sensed_exact(mu, d_over_rf=ratio))
    nodes = _JITTER_NODES
    weights = np.exp(-0.5 * nodes**2)
    weights /= weights.sum()

    def stages(b_deg: float) -> np.ndarray:
        b, s = np.radians(b_deg), np.radians(jitter_deg)
        f0 = _success_given_tilt(-samples, peg, setup)
        f1 = _success_given_tilt(b - samples, peg, setup)
        f2 = _success_given_tilt(b - samples[:, None] + s * nodes, peg, setup) @ weights
        return np.stack([f0, f1, f2])

    f = stages(bias_deg)

    def shares(means: np.ndarray) -> np.ndarray:
        m0, m1, m2 = means
        return np.stack(
            [
                np.full_like(m0, 1.0 - sensed),
                sensed * (1.0 - m0),
                sensed * (m0 - m1),
                sensed * (m1 - m2),
            ]
        )

    probability = shares(f.mean(axis=1))
    gen = np.random.default_rng(v.integer("seed", seed, 0, 2**63 - 1, why="a numpy seed"))
    idx = gen.integers(0, samples.size, (v.integer("n_boot", n_boot, 1, 100_000), samples.size))
    boot = shares(np.stack([row[idx].mean(axis=1) for row in f]))
    ci = np.percentile(boot, [2.5, 97.5], axis=1).T
    total_boot = boot.sum(axis=0)
    failure = float(probability.sum())
    at_ci = tuple(float(1.0 - sensed * stages(b)[2].mean()) for b in (lo_b, hi_b))
    return FailureCauses(
        mu=mu,
        d_over_rf=ratio,
        scan_rate_hz=float(scan_rate),
        causes=FAILURE_CAUSES,
        probability=probability,
        ci=ci,
        failure=failure,
        failure_ci=tuple(float(x) for x in np.percentile(total_boot, [2.5, 97.5])),
        failure_boot=total_boot,
        bias_deg=bias_deg,
        bias_ci_deg=(lo_b, hi_b),
        jitter_deg=jitter_deg,
        failure_at_bias_ci=at_ci,
        n_touch=int(samples.size),
    )
