"""Sec. 5.2 studies: the insertion tolerance budget, tip error vs tilt, and the success rate.

The measured inputs flow in memory from the other studies (the pipeline passes them):

* ``no_tactile``: the Figure 5 result (:func:`tactstiff.studies.simulation.grasp_no_tactile`)
  or the :class:`tactstiff.simulation.Run` it came from, for the persistent no-tactile tilt;
* ``touch``: the measured tilt error from touch,
  :func:`tactstiff.tactile.orientation_error_from_touch`;
* ``hold``: scan rate (Hz) -> the simulated hold error, its static bias and its jitter
  (:class:`tactstiff.simulation.HoldError`, :func:`tactstiff.simulation.hold_error`).

Each is computed here through the same domain function when it is not given.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, field, replace
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import budget as bud
from .. import friction, insertion
from .. import validation as v
from ..params import INSERTION, PAPER, TACTILE_ARRAY
from ..setup import current
from .simulation import GraspNoTactile

if TYPE_CHECKING:
    from ..plots.style import Figure
    from ..simulation import HoldError, Run
    from ..tactile import OrientationError

BUDGET_RATES_HZ = (TACTILE_ARRAY.scan_rate, TACTILE_ARRAY.improved_scan_rate)
"""The paper's tactile scan rates of the budget's and the success rate's tactile cases (25,
200 Hz); the studies read the rates in force, :func:`budget_rates_hz`."""


def budget_rates_hz() -> tuple[float, float]:
    """Tactile scan rates of the budget's and the success rate's tactile cases, Hz: the
    array's and its improved electronics' of the setup in force (:func:`tactstiff.setup.
    current`; the paper's 25 and 200 Hz, :data:`BUDGET_RATES_HZ`)."""
    array = current().tactile_array
    return (array.scan_rate, array.improved_scan_rate)


def _settled(no_tactile: GraspNoTactile | Run | None) -> bud.Sourced:
    """The persistent no-tactile tilt from the Figure 5 result, its run, or the paper's run."""
    if no_tactile is None:
        return bud.settled_tilt()
    if isinstance(no_tactile, GraspNoTactile):
        return bud.settled_tilt(
            time_s=no_tactile.time_s,
            actual_deg=no_tactile.actual_deg,
            desired_deg=no_tactile.desired_deg,
            calculated_deg=no_tactile.calculated_deg,
        )
    return bud.settled_tilt(no_tactile)


def hold_errors(rates: Sequence[float] | None = None) -> dict[float, HoldError]:
    """The hold error of the tactile controller per scan rate (Sec. 5.1-5.2), the budget's and
    the success rate's ``hold`` input: rate (Hz) -> :func:`tactstiff.simulation.hold_error`
    (its static bias and its jitter over seeded replicates; cached there). ``rates``: default
    :func:`budget_rates_hz`, the setup in force (:func:`tactstiff.setup.current`)."""
    from ..simulation import hold_error

    rates = budget_rates_hz() if rates is None else rates
    return {float(r): hold_error(float(r)) for r in rates}


def _hold(hold: Mapping[float, HoldError] | None) -> dict[float, HoldError]:
    """Hold error per budget rate: the given ones, the missing ones simulated."""
    hold = {} if hold is None else {float(r): h for r, h in hold.items()}
    return {r: bud.hold_tilt_error(r, hold.get(r)) for r in budget_rates_hz()}


def _hold_parameters(hold: Mapping[float, HoldError]) -> dict:
    """The hold errors for a JSON sidecar: rate -> bias and jitter with their intervals."""
    return {
        f"{r:g}": {
            "bias_deg": float(h.bias_deg),
            "bias_ci_deg": [float(x) for x in h.bias_ci_deg],
            "jitter_deg": float(h.jitter_deg),
            "jitter_ci_deg": [float(x) for x in h.jitter_ci_deg],
            "replicates": len(h.seeds),
            "cause": h.cause,
        }
        for r, h in hold.items()
    }


def _bound_parameters(touch: bud.TouchError) -> dict:
    """The touch-error bound for a JSON sidecar."""
    if touch.bound is None:
        return {"bound_deg": touch.bound_deg, "rms_deg": touch.rms_deg}
    return {
        "bound_deg": touch.bound.value_deg,
        "bound_ci_deg": list(touch.bound.ci_deg),
        "percentile": touch.bound.percentile,
        "n": touch.bound.n,
        "rms_deg": touch.rms_deg,
    }


# --- the tolerance budget ---


@dataclass(frozen=True)
class InsertionBudget:
    """Sec. 5.2: the peg-insertion tolerance budget (a table, no figure).

    The pipeline writes ``data/insertion_budget.csv`` (:meth:`columns`), its JSON sidecar
    (:attr:`parameters`) and ``data/insertion_budget.md`` (:meth:`markdown`).

    Attributes
    ----------
    rows : tuple of dict
        The rows of :func:`tactstiff.budget.insertion_budget` (keys
        :data:`tactstiff.budget.BUDGET_COLUMNS`; lengths in mm, tilts in degrees).
    cases : mapping of str to tactstiff.budget.ErrorContributions
        The error sources of each case (:func:`tactstiff.budget.default_cases`).
    settled : tactstiff.budget.Sourced
        The persistent no-tactile tilt, deg, signed (:func:`tactstiff.budget.settled_tilt`).
    touch : tactstiff.budget.TouchError
        The tilt error from touch, deg, with its stated-percentile bound.
    hold : dict of float to tactstiff.simulation.HoldError
        Scan rate (Hz) -> hold error of the tactile controller (bias and jitter, deg).
    parameters : dict
        Peg and setup parameters, the touch bound and the hold errors (the JSON sidecar).
    outcomes : dict of str to dict
        Case -> the Monte Carlo's three outcomes at the paper's friction, ``p_crosses`` (the
        tip crosses the chamfer), ``p_jams`` (crosses, then cannot enter or can wedge) and
        ``p_inserted`` (:func:`tactstiff.budget.success_rate`, :data:`BUDGET_TRIALS` grasps,
        the seeds of :func:`tip_error`).
    """

    stem: ClassVar[str] = "insertion_budget"

    rows: tuple[dict, ...]
    cases: Mapping[str, bud.ErrorContributions]
    settled: bud.Sourced
    touch: bud.TouchError
    hold: dict[float, HoldError]
    parameters: dict
    outcomes: dict = field(default_factory=dict)

    def columns(self) -> dict[str, Sequence]:
        """The budget table, :data:`tactstiff.budget.BUDGET_COLUMNS`, and on each case's
        ``total (rss)`` row the Monte Carlo's P(crosses), P(jams) and P(inserted)."""
        cols = {k: [r[k] for r in self.rows] for k in bud.BUDGET_COLUMNS}
        for key in ("p_crosses", "p_jams", "p_inserted"):
            cols[key] = [
                self.outcomes.get(r["case"], {}).get(key, "")
                if r["contribution"] == "total (rss)"
                else ""
                for r in self.rows
            ]
        return cols

    def markdown(self) -> str:
        """The budget as a Markdown table (:func:`tactstiff.budget.budget_markdown`)."""
        return bud.budget_markdown(self.rows)

    def totals(self, mode: str = "worst") -> dict[str, Mapping]:
        """The ``total (mode)`` row of each case, by case; ``mode`` "worst" or "rss"."""
        return bud.budget_totals(self.rows, v.one_of("mode", mode, ("worst", "rss")))


def insertion_budget(
    no_tactile: GraspNoTactile | Run | None = None,
    touch: OrientationError | None = None,
    hold: Mapping[float, HoldError] | None = None,
) -> InsertionBudget:
    """Sec. 5.2: tolerance budget of the insertion for the paper's cases.

    No tactile sensing (the friction-cone limit of Sec. 2, and the persistent tilt of the
    Figure 5 run over its final hold), tactile sensing at 25 and 200 Hz (the touch error at
    the budget's coverage percentile, the hold bias and the hold jitter); worst-case and
    root-sum-square totals, checked against the chamfer, the entry limit ``theta_m`` and
    Whitney's wedging tilt (:func:`tactstiff.budget.insertion_budget`).

    Parameters
    ----------
    no_tactile : GraspNoTactile or tactstiff.simulation.Run, optional
        The Figure 5 result or its run (default :func:`tactstiff.simulation.paper_runs`).
    touch : tactstiff.tactile.OrientationError, optional
        Measured tilt error from touch (default
        :func:`tactstiff.tactile.orientation_error_from_touch`).
    hold : mapping of float to tactstiff.simulation.HoldError, optional
        Scan rate (25.0, 200.0 Hz) -> hold error; missing rates are simulated with
        :func:`tactstiff.simulation.hold_error`.

    Returns
    -------
    InsertionBudget
    """
    s = current()
    settled = _settled(no_tactile)
    touch_error = bud.touch_tilt_error(measured=touch)
    hold = _hold(hold)
    cases = bud.default_cases(touch=touch_error, hold=hold, settled=settled)
    parameters = {
        "peg": asdict(s.peg),
        "setup": asdict(s.insertion),
        "units": "mm, deg",
        "conditions": "Sec. 5.2; Whitney (1982)",
        "touch": _bound_parameters(touch_error),
        "hold": _hold_parameters(hold),
        "settled": {"tilt_deg": settled.value, "source": settled.source},
    }
    table = InsertionBudget(
        rows=tuple(bud.insertion_budget(cases)),
        cases=cases,
        settled=settled,
        touch=touch_error,
        hold=hold,
        parameters=parameters,
    )
    mu = friction.configured_friction()
    outcomes = {}
    for case in cases:
        sr = _case_success(case, table, mu, BUDGET_TRIALS)
        if sr is not None:
            outcomes[case] = {
                "p_crosses": float(sr.p_crosses),
                "p_jams": float(sr.p_jams),
                "p_inserted": float(sr.probability),
            }
    return replace(table, outcomes=outcomes)


BUDGET_TRIALS = 100_000
"""Monte Carlo grasps per case of the budget's outcome columns (as :func:`tip_error`)."""


# --- tip error vs tilt ---

SUCCESS_LEVEL = INSERTION.success_target
"""The paper's task's target, 0.95; the studies read the one in force, :func:`success_level`."""


def success_level() -> float:
    """A case "inserts" when the lower 95 % bound of its Monte Carlo P(inserted) is at least
    this: the task's one target (:attr:`tactstiff.params.Insertion.success_target` of the setup
    in force, :func:`tactstiff.setup.current`; the paper's 0.95, :data:`SUCCESS_LEVEL`), as in
    the design study and the claims."""
    return current().insertion.success_target


MC_SEEDS = {"no tactile": 0, "tactile": 1}
"""Monte Carlo seed of the no-tactile and of the tactile cases; the tactile cases share one
(common random numbers: 25 and 200 Hz differ only by their hold errors)."""


def _case_success(
    case: str, budget: InsertionBudget, mu: float, trials: int
) -> bud.SuccessRate | None:
    """Monte Carlo success of one budget case at friction ``mu`` (None for an unknown case)."""
    if case == "no tactile, friction limit":
        return bud.success_rate(mu, trials=trials, seed=MC_SEEDS["no tactile"])
    if case == "no tactile, settled":
        return bud.success_rate(
            mu,
            trials=trials,
            seed=MC_SEEDS["no tactile"],
            initial_tilt_deg=budget.settled.value,
        )
    for rate in budget.hold:
        if case == f"tactile {rate:g} Hz":
            return bud.success_rate(
                mu,
                tactile=True,
                scan_rate=rate,
                trials=trials,
                seed=MC_SEEDS["tactile"],
                touch=budget.touch,
                hold=budget.hold[rate],
            )
    return None


@dataclass(frozen=True)
class TipError:
    """Sec. 5.2: tip lateral error vs orientation error, the chamfer band and the verdicts.

    Attributes
    ----------
    tilt_deg : numpy.ndarray
        ``(400,)``: orientation error, deg (geometric, 0.02 to 30).
    tip_error_m : numpy.ndarray
        ``(400,)``: ``L sin(theta)`` (Sec. 5.2), m.
    lever_arm_m, positioning_error_m : float
        ``L`` (inferred from the paper's 6 deg -> 4.7 mm) and the assumed finger positioning
        error, m.
    allowance_m : float
        Chamfer allowance ``w + (D - d)/2``, m.
    theta_m_deg, wedging_tilt_deg : float
        Entry limit ``acos(d/D)`` and Whitney's wedging tilt ``c / mu``, deg.
    slot_friction : float
        Peg-slot friction of the wedging tilt.
    paper_tilt_deg, paper_tip_error_m : float
        The paper's point, 6 deg -> 4.7 mm.
    totals : mapping of str to mapping
        Worst-case total row of each budget case (:meth:`InsertionBudget.totals`).
    totals_rss : mapping of str to mapping
        Root-sum-square total row of each case.
    monte_carlo : mapping of str to (float, float, float)
        Each case's Monte Carlo P(success) at ``mu_paper`` with its Wilson 95 % band
        ``(p, low, high)`` (:func:`tactstiff.budget.success_rate`; the settled no-tactile case
        at its fixed persistent tilt).
    verdicts : mapping of str to str
        ``"inserts"`` when the band's low end reaches :func:`success_level`, else ``"fails"``.
    mu_paper : float
        Friction of the paper's 10 deg bound, where the Monte Carlo is run.
    trials : int
        Sampled grasps per case.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec52_tip_error"

    tilt_deg: np.ndarray
    tip_error_m: np.ndarray
    lever_arm_m: float
    positioning_error_m: float
    allowance_m: float
    theta_m_deg: float
    wedging_tilt_deg: float
    slot_friction: float
    paper_tilt_deg: float
    paper_tip_error_m: float
    totals: Mapping[str, Mapping]
    totals_rss: Mapping[str, Mapping]
    monte_carlo: Mapping[str, tuple[float, float, float]]
    verdicts: Mapping[str, str]
    mu_paper: float
    trials: int
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """The curve ``L sin(theta)``: tilt (deg) and tip error (mm)."""
        return {"tilt_deg": self.tilt_deg, "tip_error_mm": self.tip_error_m * 1e3}

    def plot(self, ax=None) -> Figure:
        """Draw the figure (:func:`tactstiff.plots.insertion.plot_tip_error`)."""
        from ..plots.insertion import plot_tip_error

        return plot_tip_error(self, ax)


def tip_error(budget: InsertionBudget | None = None, trials: int = 100_000) -> TipError:
    """Sec. 5.2: tip lateral error ``L sin(theta)`` against the orientation error.

    With the chamfer allowance ``w + (D - d)/2``, the paper's 6 deg / 4.7 mm point, the entry
    limit ``theta_m`` and Whitney's wedging tilt; and, per case of the budget, the three
    verdicts: the worst-case and the root-sum-square totals (:meth:`InsertionBudget.totals`)
    and the Monte Carlo P(success) at the paper's friction (:func:`tactstiff.budget.
    success_rate`, ``trials`` grasps, seeds :data:`MC_SEEDS`; the inputs are the budget's own
    touch and hold errors).

    Parameters
    ----------
    budget : InsertionBudget, optional
        The budget whose totals are marked (default :func:`insertion_budget`).
    trials : int
        Sampled grasps per case.

    Returns
    -------
    TipError
    """
    s = current()
    peg, task, level = s.peg, s.insertion, success_level()
    budget = insertion_budget() if budget is None else budget
    trials = int(v.positive("trials", trials))
    tilt = np.geomspace(0.02, 30.0, 400)
    tip = insertion.tip_lateral_error(tilt, task.lever_arm)
    allowance = insertion.chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = insertion.max_entry_tilt(peg.diameter, peg.clearance)
    theta_w = insertion.wedging_tilt(peg.diameter, peg.clearance, task.slot_friction)
    mu = friction.configured_friction()
    monte_carlo, verdicts, outcomes = {}, {}, {}
    for case in budget.cases:
        sr = _case_success(case, budget, mu, trials)
        if sr is not None:
            monte_carlo[case] = (float(sr.probability), float(sr.low), float(sr.high))
            verdicts[case] = "inserts" if float(sr.low) >= level else "fails"
            outcomes[case] = {
                "p_crosses": float(sr.p_crosses),
                "p_jams": float(sr.p_jams),
                "p_inserted": float(sr.probability),
            }
    parameters = {
        "lever_arm_m": task.lever_arm,
        "allowance_m": allowance,
        "theta_m_deg": theta_m,
        "wedging_tilt_deg": theta_w,
        "mu_paper": mu,
        "trials": trials,
        "seeds": MC_SEEDS,
        "success_level": level,
        "monte_carlo": {c: list(p) for c, p in monte_carlo.items()},
        "outcomes": outcomes,
        "wedging_rule": "a grasp that crosses the chamfer tilted above Whitney's wedging tilt "
        "(or at theta_m) counts as jammed: conservative, the controller's compliance is not "
        "modelled",
        "equation": "Sec. 5.2",
    }
    return TipError(
        tilt_deg=tilt,
        tip_error_m=tip,
        lever_arm_m=task.lever_arm,
        positioning_error_m=task.positioning_error,
        allowance_m=allowance,
        theta_m_deg=theta_m,
        wedging_tilt_deg=theta_w,
        slot_friction=task.slot_friction,
        paper_tilt_deg=PAPER.insertion_tilt_deg,
        paper_tip_error_m=PAPER.insertion_tip_error,
        totals=budget.totals("worst"),
        totals_rss=budget.totals("rss"),
        monte_carlo=monte_carlo,
        verdicts=verdicts,
        mu_paper=mu,
        trials=trials,
        parameters=parameters,
    )


# --- Monte Carlo success rate ---


def success_cases() -> tuple[str, ...]:
    """Cases of :func:`insertion_success`: no tactile sensing, tactile at the rates in force
    (:func:`budget_rates_hz`; the paper's ``"tactile 25 Hz"``, ``"tactile 200 Hz"``)."""
    return ("no tactile", *(f"tactile {r:g} Hz" for r in budget_rates_hz()))


@dataclass(frozen=True)
class InsertionSuccess:
    """Sec. 5.2: Monte Carlo outcome of sampled grasps, with 95 % Wilson bands.

    Two sweeps: the finger friction ``mu`` at the paper's ``d/r_f``, and ``d/r_f`` at the
    friction that gives the paper's 10 deg bound; three cases each (:func:`success_cases`).
    A tactile grasp whose tilt lies beyond the array's edge is *not sensed*: the hand has no
    tilt reading, knows it, and regrasps instead of inserting (:func:`tactstiff.budget.
    success_rate`); it is its own outcome, neither a success nor a failed insertion.

    Attributes
    ----------
    trials : int
        Sampled grasps per point.
    seeds : tuple of int
        Seed of each case (the same in both sweeps; the tactile cases share one).
    cases : tuple of str
        Case labels.
    mu : numpy.ndarray
        ``(34,)``: friction coefficients of the first sweep.
    d_over_rf : numpy.ndarray
        ``(30,)``: handle width over tip radius of the second sweep.
    mu_paper : float
        Friction of the paper's 10 deg bound (:func:`tactstiff.budget.paper_finger_friction`).
    d_over_rf_paper : float
        The handle width over tip radius in force (:func:`peg_ratio`; the paper's
        20 mm / 15.7 mm).
    by_mu, by_d_over_rf : tuple of tactstiff.budget.SuccessRate
        Monte Carlo result of each case along each sweep.
    exact_by_mu, exact_by_d_over_rf : numpy.ndarray
        Closed-form no-tactile success without positioning error along each sweep
        (:func:`tactstiff.budget.no_tactile_success_exact`).
    not_sensed_exact_by_mu, not_sensed_exact_by_d_over_rf : numpy.ndarray
        Closed-form fraction of tactile grasps beyond the array's edge
        (:func:`tactstiff.budget.not_sensed_exact`).
    half_range_deg : float
        The array's half-range, deg (:func:`tactstiff.budget.array_half_range_deg`).
    mu_edge : float
        Friction whose cone reaches the array's edge at the paper's ``d/r_f``.
    causes : mapping of str to tactstiff.budget.FailureCauses
        Each tactile case's failures split by cause at ``mu_paper``
        (:func:`tactstiff.budget.failure_causes`).
    floor : float
        Probability drawn for zero counts: half a count, ``0.5 / trials``.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec52_insertion_success"

    trials: int
    seeds: tuple[int, ...]
    cases: tuple[str, ...]
    mu: np.ndarray
    d_over_rf: np.ndarray
    mu_paper: float
    d_over_rf_paper: float
    by_mu: tuple[bud.SuccessRate, ...]
    by_d_over_rf: tuple[bud.SuccessRate, ...]
    exact_by_mu: np.ndarray
    exact_by_d_over_rf: np.ndarray
    not_sensed_exact_by_mu: np.ndarray
    not_sensed_exact_by_d_over_rf: np.ndarray
    half_range_deg: float
    mu_edge: float
    causes: Mapping[str, bud.FailureCauses]
    floor: float
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """One row per (sweep, case, point): P(inserted) (jamming counted) with its Wilson
        band, P(crosses the chamfer), P(jams or can wedge), and the fractions of failed
        insertions and of grasps not sensed."""
        columns = {
            "sweep": [],
            "x": [],
            "case": [],
            "probability": [],
            "low": [],
            "high": [],
            "p_crosses": [],
            "p_jams": [],
            "failed": [],
            "not_sensed": [],
        }
        for sweep, x, rates in (
            ("mu", self.mu, self.by_mu),
            ("d_over_rf", self.d_over_rf, self.by_d_over_rf),
        ):
            for label, r in zip(self.cases, rates, strict=True):
                for key, val in (
                    ("x", x),
                    ("probability", r.probability),
                    ("low", r.low),
                    ("high", r.high),
                    ("p_crosses", r.p_crosses),
                    ("p_jams", r.p_jams),
                    ("failed", r.failed / r.trials),
                    ("not_sensed", r.not_sensed / r.trials),
                ):
                    columns[key] += list(val)
                columns["sweep"] += [sweep] * x.size
                columns["case"] += [label] * x.size
        return columns

    def plot(self, ax=None) -> Figure:
        """Draw the figure (:func:`tactstiff.plots.insertion.plot_insertion_success`)."""
        from ..plots.insertion import plot_insertion_success

        return plot_insertion_success(self, ax)


def peg_ratio() -> float:
    """The handle width over tip radius of the setup in force, d/r_f
    (:func:`tactstiff.setup.current`; the paper's 2 cm / 15.7 mm, Sec. 4.1-4.2)."""
    s = current()
    return s.peg.handle_width / s.fingertip.contact_radius


def insertion_success(
    trials: int = 100_000,
    touch: OrientationError | None = None,
    hold: Mapping[float, HoldError] | None = None,
) -> InsertionSuccess:
    """Sec. 5.2: Monte Carlo probability of a successful insertion (the analytic chain).

    Against the finger friction coefficient at the paper's ``d/r_f`` = 20/15.7, and against
    ``d/r_f`` at the friction that gives the paper's 10 deg bound; without tactile sensing
    (with the closed form) and with it at 25 and 200 Hz (:func:`tactstiff.budget.success_rate`,
    seeds :data:`MC_SEEDS`: the tactile cases share their grasps). The tactile cases' residual
    tilt is minus the resampled touch error plus the signed hold bias plus normal jitter;
    grasps beyond the array's edge are counted as not sensed (the hand regrasps), with their
    closed form. At the paper's friction each tactile case's failures are split by cause
    (:func:`tactstiff.budget.failure_causes`).

    Parameters
    ----------
    trials : int
        Sampled grasps per point (10^5).
    touch : tactstiff.tactile.OrientationError, optional
        Measured tilt error from touch, resampled by the tactile cases (default
        :func:`tactstiff.tactile.orientation_error_from_touch`).
    hold : mapping of float to tactstiff.simulation.HoldError, optional
        Scan rate (25.0, 200.0 Hz) -> hold error; missing rates are simulated with
        :func:`tactstiff.simulation.hold_error`.

    Returns
    -------
    InsertionSuccess
    """
    from .. import friction

    s = current()
    rates = budget_rates_hz()
    trials = int(v.positive("trials", trials))
    mu = np.linspace(0.01, 2.0, 34)
    ratio = np.geomspace(0.2, 10.0, 30)
    mu_paper = friction.configured_friction()
    touch_error = bud.touch_tilt_error(measured=touch)
    hold = _hold(hold)
    kinds = [{"tactile": False}] + [
        {"tactile": True, "scan_rate": r, "touch": touch_error, "hold": hold[r]} for r in rates
    ]
    seeds = (MC_SEEDS["no tactile"],) + (MC_SEEDS["tactile"],) * len(rates)
    sweeps = {}
    for sweep, x in (("mu", mu), ("d_over_rf", ratio)):
        args = {"mu": x} if sweep == "mu" else {"mu": mu_paper, "d_over_rf": x}
        sweeps[sweep] = (
            tuple(
                bud.success_rate(**args, **kw, trials=trials, seed=k)
                for k, kw in zip(seeds, kinds, strict=True)
            ),
            bud.no_tactile_success_exact(**args, setup=bud.without_positioning_error()),
            bud.not_sensed_exact(**args),
        )
    half = bud.array_half_range_deg()
    mu_edge = float(
        friction.friction_for_orientation(half, s.peg.handle_width, s.fingertip.contact_radius)
    )
    causes = {
        f"tactile {r:g} Hz": bud.failure_causes(
            mu_paper, scan_rate=r, touch=touch_error, hold=hold[r]
        )
        for r in rates
    }
    parameters = {
        "trials": trials,
        "seeds": list(seeds),
        "mu_paper": mu_paper,
        "model": "analytic chain, tactstiff.budget.success_rate",
        "residual": "actual - desired = -touch error + hold bias + normal(0, hold jitter)",
        "not_sensed": f"|tilt| > {half:.2f} deg (array half-range): no tilt reading, the hand "
        "regrasps instead of inserting",
        "mu_edge": mu_edge,
        "touch": _bound_parameters(touch_error),
        "hold": _hold_parameters(hold),
        "causes_at_mu_paper": {case: fc.table() for case, fc in causes.items()},
    }
    return InsertionSuccess(
        trials=trials,
        seeds=seeds,
        cases=success_cases(),
        mu=mu,
        d_over_rf=ratio,
        mu_paper=mu_paper,
        d_over_rf_paper=peg_ratio(),
        by_mu=sweeps["mu"][0],
        by_d_over_rf=sweeps["d_over_rf"][0],
        exact_by_mu=sweeps["mu"][1],
        exact_by_d_over_rf=sweeps["d_over_rf"][1],
        not_sensed_exact_by_mu=sweeps["mu"][2],
        not_sensed_exact_by_d_over_rf=sweeps["d_over_rf"][2],
        half_range_deg=half,
        mu_edge=mu_edge,
        causes=causes,
        floor=0.5 / trials,
        parameters=parameters,
    )
