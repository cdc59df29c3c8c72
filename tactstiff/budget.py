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

The parts live in their own modules and are re-exported here: the error sources in
:mod:`tactstiff.error_sources`, the Monte Carlo success rate and its closed forms in
:mod:`tactstiff.insertion_success`, the failures by cause in :mod:`tactstiff.failures`, the
Wilson interval in :mod:`tactstiff.stats`. This module holds the budget table.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from . import friction as friction  # re-exported: ``budget.friction``
from . import validation as v
from .error_sources import (
    MAX_LOCALISATION_ERROR,
    MEASURED_TOUCH_SOURCE,
    SETTLED_SOURCE,
    Sourced,
    TouchError,
    as_touch,
    coverage_percentile,
    friction_limited_tilt,
    hold_tilt_error,
    paper_finger_friction,
    settled_tilt,
    touch_tilt_error,
)
from .failures import FAILURE_CAUSES, FailureCauses, failure_causes
from .insertion import chamfer_allowance, check_insertion, tilt_for_tip_error, tip_lateral_error
from .insertion_success import (
    MAX_TRIALS,
    MIN_D_OVER_RF,
    SuccessRate,
    array_half_range_deg,
    no_tactile_success_exact,
    not_sensed_exact,
    success_rate,
    without_positioning_error,
)
from .params import Insertion, Peg
from .setup import current
from .stats import MAX_CONFIDENCE, wilson_interval

if TYPE_CHECKING:
    from .simulation import HoldError
    from .tactile import OrientationError

__all__ = [
    "BUDGET_COLUMNS",
    "CONTRIBUTIONS",
    "FAILURE_CAUSES",
    "MAX_CONFIDENCE",
    "MAX_LOCALISATION_ERROR",
    "MAX_TRIALS",
    "MEASURED_TOUCH_SOURCE",
    "MIN_D_OVER_RF",
    "SETTLED_SOURCE",
    "ErrorContributions",
    "FailureCauses",
    "Sourced",
    "SuccessRate",
    "TouchError",
    "allowable_localisation_error",
    "array_half_range_deg",
    "budget_markdown",
    "budget_totals",
    "coverage_percentile",
    "default_cases",
    "failure_causes",
    "friction_limited_tilt",
    "hold_tilt_error",
    "insertion_budget",
    "no_tactile_success_exact",
    "not_sensed_exact",
    "paper_finger_friction",
    "settled_tilt",
    "success_rate",
    "touch_tilt_error",
    "wilson_interval",
    "without_positioning_error",
]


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
    touch = as_touch(touch, setup)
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
