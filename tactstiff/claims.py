"""The registry of the paper's statements and the toolkit's headline numbers.

Each :class:`Claim` holds what the paper says (section, statement, value), a function that
computes tactstiff's reproduction, the criterion the reproduction is judged by (a tolerance
from the paper, a closed form or an independent computation) and, where tactstiff is known
to depart from the paper, the recorded cause. :func:`evaluate` computes every claim;
:func:`markdown` renders the table that the README, the overview notebook and the report
show, and ``tests/test_claims.py`` asserts each claim's verdict: an agreeing claim must keep
agreeing, and a recorded departure must keep departing (so a regression and an unnoticed fix
both fail loudly).

Computing every claim runs the Sec. 5 simulations once (cached by the domain modules).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .params import MM
from .setup import PAPER_SETUP, Setup, current, per_setup

# --- criteria -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Criterion:
    """How a computed value is judged: ``test(value)``; ``describe()`` states it."""

    describe: Callable[[], str]
    test: Callable[[Any], bool]

    @property
    def text(self) -> str:
        """The criterion as one line of text."""
        return self.describe()


def _limit(limit: float | Callable[[], float]) -> Callable[[], float]:
    return limit if callable(limit) else (lambda: float(limit))


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


def within(target: float, tolerance: float, unit: str = "") -> Criterion:
    """``|value - target| <= tolerance``."""
    return Criterion(
        lambda: f"|x − {target:g}| ≤ {tolerance:g}{_unit(unit)}",
        lambda x: bool(abs(float(x) - target) <= tolerance),
    )


def between(low: float, high: float, unit: str = "") -> Criterion:
    """``low <= value <= high``."""
    return Criterion(
        lambda: f"{low:g} ≤ x ≤ {high:g}{_unit(unit)}", lambda x: bool(low <= float(x) <= high)
    )


def _compare(sign: str, limit, unit: str, what: str, bound: str) -> Callable[[], str]:
    get = _limit(limit)

    def describe() -> str:
        value = f"{get():.3g}{_unit(unit)}"
        return f"{what} {sign} {bound} ({value})" if bound else f"{what} {sign} {value}"

    return describe


def below(
    limit: float | Callable[[], float], unit: str = "", what: str = "x", bound: str = ""
) -> Criterion:
    """``value < limit``; ``limit`` may be a function computing it (from the paper's data).

    ``what`` names the computed quantity and ``bound`` the limit in the criterion's text.
    """
    get = _limit(limit)
    return Criterion(_compare("<", get, unit, what, bound), lambda x: bool(float(x) < get()))


def above(
    limit: float | Callable[[], float], unit: str = "", what: str = "x", bound: str = ""
) -> Criterion:
    """``value > limit``; ``limit`` may be a function computing it (see :func:`below`)."""
    get = _limit(limit)
    return Criterion(_compare(">", get, unit, what, bound), lambda x: bool(float(x) > get()))


def holds(text: str) -> Criterion:
    """The computed value is a boolean: the statement ``text`` holds."""
    return Criterion(lambda: text, lambda x: bool(x))


# --- the Sec. 5 claims over the plausible box of the assumed parameters ----------------------


@per_setup
def _sensitivity() -> dict | None:
    """The committed sensitivity study, for the paper's setup only (another hand's box would
    need its own ``make sensitivity``)."""
    from . import io

    return io.read_sensitivity() if current().configuration.is_paper else None


def _verdict(fraction: float) -> str:
    if fraction >= 0.99:
        return "holds everywhere"
    if fraction <= 0.01:
        return "fails everywhere"
    return "holds for a sub-range"


def _over_box(statement: str, what: str, headline: str | None = None) -> Callable[[], str]:
    """``() -> str``: how often ``what`` holds over the box, and the headline's spread."""

    def text() -> str:
        study = _sensitivity()
        if study is None:
            return "not studied (run `make sensitivity`)"
        f = study["fractions"].get(statement)
        if f is None:
            return "not in the committed study (rerun `make sensitivity`)"
        out = f"{_verdict(f['fraction'])}: {what} at {f['fraction']:.0%} of {f['points']} points"
        if headline is not None:
            h = study["headlines"][headline]
            unit = "" if h["unit"] == "1" else f" {h['unit']}"
            top, st = h["top"]
            out += (
                f"; nominal {h['nominal']:.3g}{unit}, 5-95 % {h['p05']:.3g} to {h['p95']:.3g}{unit}"
            )
            if top:
                out += f", carried most by {top.split('.')[-1]} (total Sobol index {st:.2f})"
        return out

    return text


def _settled_near_paper() -> Value:
    s5 = _fig5().summary
    study = _sensitivity()
    x = s5.settled_tilt_deg
    text = (
        f"{x:.2f} deg at the end of the squeeze (grasp force stepped at contact), "
        f"{s5.lifted_tilt_deg:.2f} deg after the lift"
    )
    if study is None:
        return Value(abs(x - 6.5) <= 1.0, text + " (no sensitivity study: nominal only)")
    h = study["headlines"]["prelift_tilt_deg"]
    inside = h["p05"] <= 6.5 <= h["p95"]
    text += f"; over the plausible box 5-95 % {h['p05']:.1f} to {h['p95']:.1f} deg"
    return Value(bool(inside and abs(x - 6.5) <= 1.0), text)


# --- claims ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Value:
    """A computed reproduction: the number judged and its one-line statement."""

    value: Any
    text: str


@dataclass(frozen=True)
class Claim:
    """One statement of the paper (or headline number of the toolkit) and its reproduction.

    Attributes
    ----------
    id : str
        Stable identifier (``sec2-typical-tilt``): the test name.
    section : str
        The paper's section (``"2"``, ``"5.1, Fig. 5"``).
    quantity : str
        What is compared.
    paper : str
        The paper's statement or value as printed (``"not stated"`` for toolkit numbers).
    criterion : Criterion
        How the computed value is judged.
    compute : callable
        ``() -> Value``: tactstiff's reproduction.
    how : str
        The function or command that reproduces it.
    departure : str
        Empty when the reproduction agrees; otherwise the recorded cause of the difference
        (the criterion is then expected to fail).
    box : callable, optional
        ``() -> str``: for a Sec. 5 claim, whether its statement survives the plausible range
        of the assumed parameters (the committed sensitivity study, ``make sensitivity``).
    kind : {"reproduction", "model", "task"}
        What the claim answers (:data:`KINDS`): a number the paper states, judged only for
        the paper's setup; a model check (closed form against simulation or Monte Carlo),
        valid for any hand; or a verdict on the configured hand's task.
    """

    id: str
    section: str
    quantity: str
    paper: str
    criterion: Criterion
    compute: Callable[[], Value]
    how: str
    departure: str = ""
    box: Callable[[], str] | None = None
    kind: str = "reproduction"


KINDS = {
    "reproduction": "Reproduction: the paper's numbers, judged for the paper's setup only",
    "model": "Model checks: closed form against simulation or Monte Carlo, for any hand",
    "task": "Task verdicts: does the configured hand do the task",
}
"""The kinds of claim and the heading of each group of the claims table."""

NOT_JUDGED = "paper's setup only"
"""The verdict of a reproduction claim under another configuration (not computed)."""


@dataclass(frozen=True)
class Evaluation:
    """A claim with its computed value and verdict."""

    claim: Claim
    value: Any
    text: str
    passes: bool
    judged: bool = True

    @property
    def box(self) -> str:
        """Whether the statement survives the plausible box (Sec. 5 claims; else empty)."""
        if not self.judged:
            return ""
        return "" if self.claim.box is None else self.claim.box()

    @property
    def verdict(self) -> str:
        """``agrees``, ``departs`` (recorded), a failure that a test reports, or
        :data:`NOT_JUDGED` (a reproduction claim under another configuration). A task
        verdict under another configuration is ``passes`` or ``FAILS`` (no recorded
        departure applies: it was recorded for the paper's hand)."""
        if not self.judged:
            return NOT_JUDGED
        if self.claim.kind == "task" and not _is_paper():
            return "passes" if self.passes else "FAILS"
        if self.claim.departure:
            return "departs" if not self.passes else "DEPARTURE NOW AGREES"
        return "agrees" if self.passes else "FAILS"

    @property
    def as_expected(self) -> bool:
        """True when an agreeing claim passes or a recorded departure still departs."""
        return self.passes != bool(self.claim.departure)


def _is_paper() -> bool:

    return current().configuration.is_paper


# --- shared computations (each once per process) ---------------------------------------------


@per_setup
def _paper_runs():
    from . import simulation

    run = simulation.paper_runs()
    return run, tuple(simulation.summarize(run, k) for k in range(3))


@per_setup
def _touch():
    from . import tactile

    return tactile.orientation_error_from_touch()


@per_setup
def _hold() -> dict:
    from .studies.insertion import hold_errors

    return hold_errors()


@per_setup
def _budget():
    from .studies.insertion import insertion_budget
    from .studies.simulation import grasp_no_tactile

    run, _ = _paper_runs()
    return insertion_budget(no_tactile=grasp_no_tactile(run), touch=_touch(), hold=_hold())


@per_setup
def _stiffness_limits():
    from .simulation import stability

    return stability.paper_stiffness_limits()


@per_setup
def _tactile_bias():
    from .studies.tactile import tactile_bias

    return tactile_bias()


@per_setup
def _schemes():
    from .studies.tactile import tactile_schemes

    return tactile_schemes()


def _chamfer_tilt_deg() -> float:
    from . import insertion

    peg = current().peg
    allowance = insertion.chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    return float(insertion.tilt_for_tip_error(allowance, current().insertion.lever_arm))


def _chamfer_arc_mm() -> float:
    from .tactile import angle_to_arc_mm

    return float(angle_to_arc_mm(_chamfer_tilt_deg(), current().fingertip))


def _paper_mu() -> float:
    from . import budget

    return budget.paper_finger_friction()


# --- Sec. 2 ---------------------------------------------------------------------------------


def _point_contact() -> Value:
    from . import friction

    mu = np.array([0.25, 0.5, 1.0, 2.0, 3.0])
    diff = np.abs(friction.limiting_orientation(mu, np.inf, 1.0) - np.degrees(np.arctan(mu)))
    return Value(float(diff.max()), f"atan(mu) to {diff.max():.0e} deg (mu 0.25–3)")


def _flat_jaws() -> Value:
    from . import friction

    xi = float(friction.limiting_orientation(3.0, 1e-4, 1.0))
    return Value(xi, f"{xi:.4f} deg at d/r_f = 1e-4, mu = 3")


def _typical() -> Value:
    from . import friction
    from .params import PAPER

    xi = float(friction.limiting_orientation(PAPER.typical_mu, 1.0, 1.0))
    return Value(xi, f"{xi:.2f} deg")


def _hand_tilt() -> Value:
    import math

    from .studies.friction import orientation_uncertainty

    r = orientation_uncertainty()
    d, r_f = current().peg.handle_width, current().fingertip.contact_radius
    closed = math.degrees(math.atan(r.hand_mu * d / (d + 2 * r_f)))
    return Value(
        abs(r.hand_deg - closed),
        f"marker {r.hand_deg:.4f} deg for mu = {r.hand_mu:.3f}, d = {d * 1e3:g} mm, "
        f"r_f = {r_f * 1e3:g} mm; atan(mu d / (d + 2 r_f)) = {closed:.4f} deg",
    )


def _mu_for_bound() -> Value:
    from . import friction

    mu = _paper_mu()
    d, r_f = current().peg.handle_width, current().fingertip.contact_radius
    back = float(friction.limiting_orientation(mu, d, r_f))
    return Value(back, f"mu = {mu:.3f}; eqs 1-2 at that mu give {back:.6f} deg")


def _settled_within_bound() -> Value:
    from . import friction
    from .params import PAPER

    need = float(
        friction.friction_for_orientation(
            PAPER.settled_tilt_deg, current().peg.handle_width, current().fingertip.contact_radius
        )
    )
    return Value(need, f"6.5 deg needs mu ≥ {need:.3f}, below the bound's {_paper_mu():.3f}")


def _initial_outside_cone() -> Value:
    from . import friction
    from .params import PAPER

    need = float(
        friction.friction_for_orientation(
            PAPER.initial_tilt_deg, current().peg.handle_width, current().fingertip.contact_radius
        )
    )
    return Value(need, f"14 deg needs mu ≥ {need:.3f}, above the bound's {_paper_mu():.3f}")


# --- Sec. 3 ---------------------------------------------------------------------------------


def _E(convention: str) -> np.ndarray:
    from . import stiffness
    from .params import STIFFNESS_EXAMPLE as EX

    E = stiffness.stiffness_error(EX.tilt_deg, EX.tip_radius, EX.width, convention=convention)
    return stiffness.in_length_unit(E, 0.01)  # the paper prints cm


def _E_paper() -> Value:
    from .params import STIFFNESS_EXAMPLE as EX

    E = _E("paper")
    diff = float(np.abs(E - EX.printed_E).max())
    same = int((np.round(E, 3) == EX.printed_E).sum())
    return Value(diff, f"{same}/16 entries equal at 3 dp (max diff {diff:.1e})")


def _E_rigid() -> Value:
    from .params import STIFFNESS_EXAMPLE as EX

    E = _E("rigid")
    diff = float(np.abs(E - EX.printed_E).max())
    same = int((np.round(E, 3) == EX.printed_E).sum())
    return Value(
        diff,
        f"{same}/16 entries agree; largest difference {diff:.3f} "
        f"(E[tau,f_z] = {E[2, 3]:.3f} cm vs printed 0)",
    )


def _E_rigid_closed_form() -> Value:
    from .params import STIFFNESS_EXAMPLE as EX

    E = _E("rigid")
    xi, r, d = np.radians(EX.tilt_deg), EX.tip_radius, EX.width
    closed = (d + 2 * r * np.sin(xi) ** 2) / (d * np.cos(xi))
    diff = max(abs(E[2, 2] - closed), abs(E[2, 3] - (-2 * r * np.sin(xi) / 0.01)))
    return Value(float(diff), f"E[tau,theta] = {E[2, 2]:.3f}, E[tau,f_z] = {E[2, 3]:.3f} cm")


def _top_rows() -> Value:
    from . import stiffness
    from .params import STIFFNESS_EXAMPLE as EX

    Ep = stiffness.stiffness_error(EX.tilt_deg, EX.tip_radius, EX.width, finger="parallel")
    Es = stiffness.stiffness_error(EX.tilt_deg, EX.tip_radius, EX.width, finger="serial")
    parallel = float(np.abs(Ep[:2] - np.eye(4)[:2]).max())
    serial = float(np.abs(Es[:2] - np.eye(4)[:2]).max())
    ok = parallel < 1e-12 and serial > 1e-3
    return Value(
        ok, f"parallel: identity to {parallel:.0e}; serial 2R: E[f_x,f_z] = {Es[0, 3]:.3f}"
    )


# --- Sec. 4.2 -------------------------------------------------------------------------------


def _contact_radius() -> Value:

    tip = current().fingertip
    r = tip.contact_radius * 1e3
    return Value(r, f"{r:.1f} mm; the array at R_s = {tip.sensor_radius * 1e3:.1f} mm")


BIAS_FLOOR_UM = 0.05
"""Absolute floor of the centroid-bias model checks, um: 1/1000 of the arc localisation
error of a good array (about 0.05 mm), where a relative test degenerates (a fine pitch under
a thick cover leaves a bias amplitude of nanometres)."""


def _bias(index: int, relative: float) -> Value:
    res = _tactile_bias()
    case = res.cases[index]
    sel = np.asarray(res.columns()["case"]) == case
    model = np.asarray(res.columns()["model_bias_um"])[sel]
    closed = np.asarray(res.columns()["closed_form_um"])[sel]
    amplitude = float(np.abs(closed).max())
    worst = float(np.abs(model - closed).max())
    rel = worst / amplitude
    ok = rel < relative or worst < BIAS_FLOOR_UM
    return Value(
        ok,
        f"{case}: amplitude {amplitude:.4g} um; model within {worst:.3g} um, {100 * rel:.1f} % "
        f"of it (z = {res.cover_thickness_mm:g} mm, p = {res.pitch_mm:g} mm)",
    )


def _localisation_rms() -> Value:
    table = _schemes().columns()
    row = next(
        i
        for i, (s, n) in enumerate(zip(table["scheme"], table["noise"], strict=True))
        if s == "thresholded_centroid" and n
    )
    rms = float(table["rms_arc_mm"][row])
    allow = _chamfer_arc_mm()
    return Value(
        rms, f"RMS {rms:.3f} mm arc (the chamfer's {_chamfer_tilt_deg():.2f} deg is {allow:.3f} mm)"
    )


def _touch_tilt() -> Value:
    from .tactile.analysis import touch_error_bound

    t = _touch()
    bound = touch_error_bound(t.errors_deg)
    low, high = bound.ci_deg
    return Value(
        float(high),
        f"RMS {t.rms_deg:.3g} deg; {bound.percentile:g}th percentile {bound.value_deg:.3g} deg "
        f"[{low:.3g}, {high:.3g}] over {bound.n} grasps",
    )


# --- Sec. 5.1 -------------------------------------------------------------------------------


@per_setup
def _fig5():
    from .studies.simulation import grasp_no_tactile

    return grasp_no_tactile(_paper_runs()[0])


@per_setup
def _fig6():
    from .studies.simulation import grasp_tactile

    return grasp_tactile(_paper_runs()[0])


def _initial_tilt() -> Value:
    s5 = _fig5().summary
    return Value(s5.initial_tilt_deg, f"{s5.initial_tilt_deg:.2f} deg")


def _persists() -> Value:
    r = _fig5()
    s5, s4 = r.summary, r.summary_4x_gain
    return Value(
        min(s5.persistence, s4.persistence),
        f"actual − calculated {s5.lifted_error_deg:.2f} deg after the lift, "
        f"{s5.persistent_error_deg:.2f} deg over the final hold; at 4x stiffness "
        f"{s4.lifted_error_deg:.2f} → {s4.persistent_error_deg:.2f} deg",
    )


def _offset_closed_form() -> Value:
    r = _fig5()
    ratios = r.offset_ratio
    worst = float(max(abs(x - 1.0) for x in ratios))
    return Value(
        worst,
        f"simulated / closed form {ratios[0]:.3f} (1x), {ratios[1]:.3f} (4x); offset "
        f"{r.summary.calculated_offset_deg:.3f} deg at 1x",
    )


def _friction_margin() -> Value:
    r = _fig5()
    margin = min(r.min_friction_margin, r.min_friction_margin_4x_gain)
    return Value(
        margin,
        f"smallest margin 1 − |f_t|/(mu f_n) {margin:.3f} from the end of the lift to the end "
        "(the lift itself slides once, as the weight moves from the table to the tips)",
    )


def _tactile_upright() -> Value:
    r = _fig6()
    low, high = r.end_error_ci_deg
    return Value(
        max(abs(low), abs(high)),
        f"|actual − desired| over the final hold {r.end_error_mean_deg:.3f} deg "
        f"[{low:.3f}, {high:.3f}], mean of {r.seeds.size} seeds",
    )


# --- Sec. 5.2 -------------------------------------------------------------------------------


def _rate_index(rate: float) -> int:
    lim = _stiffness_limits()
    return int(np.argmin(np.abs(lim.rates - rate)))


def _rate_order(rate: float) -> Value:
    lim = _stiffness_limits()
    j = _rate_index(rate)
    lo, hi = lim.k_max[:, j], lim.k_unstable[:, j]
    text = ", ".join(
        f"{name} {a:.3g}–{b:.3g}" for name, a, b in zip(("(a)", "(b)", "(c)"), lo, hi, strict=True)
    )
    # strict order: each scheme's bracket lies wholly below the next one's
    ordered = bool(hi[0] < lo[1] and hi[1] < lo[2])
    return Value(ordered, f"{text} N m/rad (5 % brackets)")


@per_setup
def _usable():
    from .studies.stability import stiffness_vs_rate

    return stiffness_vs_rate()


def _usable_order(rate: float) -> Value:
    r = _usable()
    j = int(np.flatnonzero(r.rates_hz == rate)[0])
    lo, hi = r.usable_low[:, j], r.usable_high[:, j]
    whole_lo = r.usable_whole_low[:, j]
    parts = []
    for name, a, b, why in zip(("(a)", "(b)", "(c)"), lo, hi, r.usable_failure[:, j], strict=True):
        if np.isfinite(a):
            parts.append(f"{name} {a:.3g}–{b:.3g}")
        else:
            parts.append(f"{name} none ({why})")
    whole = ", ".join(
        f"{n} {w:.3g}" if np.isfinite(w) else f"{n} none"
        for n, w in zip("abc", whole_lo, strict=True)
    )
    ordered = bool(np.all(np.isfinite(lo)) and hi[0] <= lo[1] and hi[1] <= lo[2])
    return Value(
        ordered,
        f"{'; '.join(parts)} N m/rad (3 sigma within half the 0.64 deg allowance, 32 noisy "
        f"trials, none dropped or slid); with the whole allowance {whole}",
    )


def _model_rate_free() -> Value:
    lim = _stiffness_limits()
    k = lim.schemes.index("model")
    overlap = bool(lim.k_max[k].max() <= lim.k_unstable[k].min())
    return Value(
        overlap,
        f"(c) {lim.k_max[k].min():.3g}–{lim.k_unstable[k].max():.3g} N m/rad at "
        f"{', '.join(f'{r:g}' for r in lim.rates)} Hz",
    )


def _interpolated_faster() -> Value:
    lim = _stiffness_limits()
    k = lim.schemes.index("tactile_interpolated")
    j25, j200 = _rate_index(25.0), _rate_index(200.0)
    return Value(
        float(lim.k_unstable[k, j200] / lim.k_max[k, j25]),
        f"(b) {lim.k_max[k, j25]:.3g}–{lim.k_unstable[k, j25]:.3g} at 25 Hz, "
        f"{lim.k_max[k, j200]:.3g}–{lim.k_unstable[k, j200]:.3g} N m/rad at 200 Hz",
    )


@per_setup
def _jitter():
    from .simulation import stability

    return stability.paper_jitter()


def _jitter_faster() -> Value:
    jit = _jitter()
    mean, low, high = jit.mean_interval()
    k = list(jit.schemes).index("tactile_filtered")
    rates = list(jit.rates)
    j25, j200 = rates.index(25.0), rates.index(200.0)
    better = bool(high[k, j200, 0] < low[k, j25, 0])
    return Value(
        better,
        f"(a) at 0.06 N m/rad: {1e3 * mean[k, j25, 0]:.2f} [{1e3 * low[k, j25, 0]:.2f}, "
        f"{1e3 * high[k, j25, 0]:.2f}] mdeg RMS at 25 Hz, {1e3 * mean[k, j200, 0]:.2f} "
        f"[{1e3 * low[k, j200, 0]:.2f}, {1e3 * high[k, j200, 0]:.2f}] at 200 Hz, "
        f"{jit.seeds.shape[-1]} seeds",
    )


def _filtered_lowest() -> Value:
    lim = _stiffness_limits()
    ratio = float((lim.k_unstable[0] / lim.k_max[2]).max())
    return Value(
        ratio,
        f"(a)/(c) at most {ratio:.2f} over {', '.join(f'{r:g}' for r in lim.rates)} Hz",
    )


def _tip_error() -> Value:
    from . import insertion
    from .params import PAPER

    lever = current().insertion.lever_arm
    tip = float(insertion.tip_lateral_error(PAPER.insertion_tilt_deg, lever)) * 1e3
    return Value(tip, f"{tip:.2f} mm with L = {current().insertion.lever_arm * 1e3:.2f} mm")


def _chamfer_fails() -> Value:
    from . import insertion
    from .params import PAPER

    chk = insertion.check_insertion(PAPER.insertion_tilt_deg)
    return Value(
        not chk.crosses_chamfer,
        f"chamfer fails: allowance {chk.allowance * 1e3:.3f} mm;"
        f" crossing needs tilt < {_chamfer_tilt_deg():.2f} deg; fits below "
        f"theta_m = {chk.max_entry_tilt_deg:.2f} deg",
    )


def _no_tactile_fails() -> Value:
    totals = _budget().totals("worst")
    cases = {c: r for c, r in totals.items() if c.startswith("no tactile")}
    ok = all(r["chamfer"] == "fails" for r in cases.values())
    text = "; ".join(
        f"{c}: tilt {r['tilt_deg']:.2f} deg, tip {r['tip_error_mm']:.2f} mm"
        for c, r in cases.items()
    )
    return Value(ok, text + " (worst case): chamfer fails")


@per_setup
def _tip_error_study():
    from .studies.insertion import tip_error

    return tip_error(_budget())


def _tilt_range() -> float:
    from .tactile.analysis import TILT_HALF_RANGE_DEG

    return TILT_HALF_RANGE_DEG


def _tactile_succeeds() -> Value:
    study = _tip_error_study()
    case = f"tactile {current().tactile_array.scan_rate:g} Hz"
    p, low, high = study.monte_carlo[case]
    out = study.parameters["outcomes"][case]
    rss = _budget().totals("rss")[case]
    return Value(
        float(low),
        f"P(inserted) = {float(p):.5f} [{float(low):.5f}, {float(high):.5f}] counting "
        f"jamming; P(crosses the chamfer) = {out['p_crosses']:.5f}, P(jams or can wedge) = "
        f"{out['p_jams']:.5f}; RSS tip {rss['tip_error_mm']:.3g} mm",
    )


def _no_tactile_rate() -> Value:
    from . import budget

    setup = budget.without_positioning_error()
    mu = _paper_mu()
    trials = 100_000
    sr = budget.success_rate(mu, trials=trials, seed=1, setup=setup)
    exact = float(budget.no_tactile_success_exact(mu, setup=setup))
    # the Monte Carlo's standard error at the closed form's p; |z| <= 3.29 is the 99.9 %
    # two-sided band, so a correct Monte Carlo fails this for one seed in a thousand (the
    # 95 % band failed for one in twenty: seed 1 of the 10-digit seeds gives z = -2.09)
    z = (float(sr.probability) - exact) / np.sqrt(exact * (1 - exact) / trials)
    return Value(
        bool(abs(z) <= 3.29),
        f"Monte Carlo {float(sr.probability):.4f} [{float(sr.low):.4f}, "
        f"{float(sr.high):.4f}], closed form {exact:.4f} (z = {z:+.2f})",
    )


# --- Sec. 6: the design study ---------------------------------------------------------------


@per_setup
def _array_success(n: int):
    """Touch-only insertion success of the n x n array over 16 mm, the configured task."""
    from . import design

    return design.insertion_success(n, n)


def _exact_meets(n: int) -> tuple[float, float]:
    """The closed form over the same seeds' touch errors: mean and the lower end of its
    95 % t-interval over the seeds (the Monte Carlo's grasps replaced by the integral)."""
    from . import design
    from .simulation import mean_ci

    s = _array_success(n)
    exact = [design.touch_success_exact(t) * f for t, f in zip(s.touch_deg, s.found, strict=True)]
    mean, (low, _) = mean_ci(exact, design.CONFIDENCE)
    return float(mean), float(low)


def _success_text(s) -> str:
    return f"P = {s.probability:.5f} [{s.low:.5f}, {s.high:.5f}]"


def _paper_array() -> Value:
    TARGET = current().insertion.success_target
    from .tactile import readout

    rows, cols = current().tactile_array.rows, current().tactile_array.cols
    s = _array_success(rows)
    mean, _ = _exact_meets(rows)
    ok = s.low >= TARGET and s.low <= mean <= s.high
    rate = readout.update_rate(rows, cols)
    return Value(
        ok,
        f"{_success_text(s)} over {len(s.per_seed)} seeds x {s.trials} grasps at "
        f"{rate:.1f} Hz; closed form over the seeds' touch errors {mean:.5f}",
    )


def _smallest_array() -> Value:
    from . import design
    from .design import coverage_mm
    from .studies.design import FIGURE_SIZES

    TARGET = current().insertion.success_target
    from .tactile import readout

    meets = [n for n in FIGURE_SIZES if _array_success(n).low >= TARGET]
    exact = [n for n in FIGURE_SIZES if _exact_meets(n)[1] >= TARGET]
    if not meets:
        return Value(
            not exact,
            f"none of {', '.join(map(str, FIGURE_SIZES))} per side meets the task by the Monte "
            + (
                "Carlo, nor by the closed form"
                if not exact
                else f"Carlo; the closed form: {exact[0]}"
            ),
        )
    n = meets[0]
    smaller = [m for m in FIGURE_SIZES if m < n]
    fails = [m for m in FIGURE_SIZES if m > n and m not in meets]
    rates = ", ".join(
        f"{design.readout_of(n, n, e, m).rate_hz:.3g} Hz {e} {m.replace('_', '-')}"
        for e in ("paper", "improved")
        for m in readout.READOUTS
    )
    parts = [
        f"{n} x {n} ({coverage_mm() / n:.2f} mm pitch, threshold "
        f"{design.calibrated_threshold(n, n):.2f}; coupled read-out {rates}): "
        f"{_success_text(_array_success(n))}"
    ]
    if smaller:
        m = smaller[-1]
        parts.append(f"{m} x {m}: {_success_text(_array_success(m))}")
    parts += [f"{m} x {m} does not: {_success_text(_array_success(m))}" for m in fails]
    parts.append(f"closed form: {exact[0]} x {exact[0]}" if exact else "closed form: none")
    return Value(bool(exact) and exact[0] == n, "; ".join(parts))


def _smallest_over_knobs() -> str:
    """The committed design-robustness study: the smallest array's range over the knobs."""
    from . import io

    study = io.read_design_robustness() if current().configuration.is_paper else None
    if study is None:
        return "not studied (run `make sensitivity`)"
    rows = study["smallest"]
    nominal = rows[0][2]
    known = [n for _, _, n in rows if n is not None]

    from .studies.design_robustness import KNOB_LABELS

    def where(n):
        return "; ".join(
            f"{KNOB_LABELS.get(k, k)} {s.split(' (')[0]}" for k, s, m in rows[1:] if m == n
        )

    low = min(known)
    if any(n is None for _, _, n in rows):
        high_text = f"none of {study['sizes'][0]}-{study['sizes'][-1]} ({where(None)})"
    else:
        high = max(known)
        high_text = f"{high} x {high} ({where(high)})"
    survives = sum(1 for _, _, n in rows[1:] if n == nominal)
    beyond = max(study["sizes"]) * 2  # a setting where none meets, for the spread
    spread: dict[str, list[int]] = {}
    for k, _, n in rows[1:]:
        spread.setdefault(k, []).append(beyond if n is None else n)
    widest = max(spread, key=lambda k: max(spread[k]) - min(spread[k]))
    return (
        f"nominal {nominal} x {nominal}; over {len(rows) - 1} one-at-a-time settings from "
        f"{low} x {low} ({where(low)}) to {high_text}; {survives} settings keep {nominal} x "
        f"{nominal}; moved most by the {KNOB_LABELS.get(widest, widest)}"
    )


def _registry(setup: Setup) -> tuple[Claim, ...]:
    """Every claim, in paper order, its statements worded for ``setup``."""
    rate = setup.tactile_array.scan_rate
    target = setup.insertion.success_target
    array = setup.tactile_array
    array_text = f"{array.rows} x {array.cols} / {array.pitch / MM:g} mm array read at {rate:g} Hz"
    peg, task_setup = setup.peg, setup.insertion
    task = f"{peg.chamfer / MM:g} mm chamfer, {task_setup.lever_arm / MM:.4g} mm lever arm"
    return (
        Claim(
            id="sec2-point-contact",
            section="2",
            quantity="limiting tilt, point contact (r_f << d)",
            paper="atan(mu)",
            criterion=below(1e-9, "deg", "largest |xi_max − atan(mu)|"),
            compute=_point_contact,
            how="`friction.limiting_orientation(mu, inf, r_f)`",
            kind="model",
        ),
        Claim(
            id="sec2-flat-jaws",
            section="2",
            quantity="limiting tilt, flat jaws (r_f >> d)",
            paper="0",
            criterion=below(0.01, "deg"),
            compute=_flat_jaws,
            how="closed-form limit of eqs 1-2",
            kind="model",
        ),
        Claim(
            id="sec2-typical-tilt",
            section="2",
            quantity="limiting tilt, r_f = d, mu = 1",
            paper="15–20 deg",
            criterion=between(15.0, 20.0, "deg"),
            compute=_typical,
            how="`atan(mu d / (d + 2 r_f))`",
        ),
        Claim(
            id="sec2-hand-tilt",
            section="2, 5.1",
            quantity="Figure 2's marker: the configured hand's limiting tilt",
            paper="10 deg for the 20 mm handle and 15.7 mm tips",
            criterion=below(1e-9, "deg", "|marker − atan(mu d / (d + 2 r_f))|"),
            compute=_hand_tilt,
            how="`studies.friction.orientation_uncertainty().hand_deg`",
            kind="model",
        ),
        Claim(
            id="sec5.1-friction-for-bound",
            section="5.1",
            quantity="friction giving Figure 2's 10 deg bound (20 mm handle, 15.7 mm tips)",
            paper="10 deg (mu not stated)",
            criterion=within(10.0, 1e-9, "deg"),
            compute=_mu_for_bound,
            how="`friction.friction_for_orientation(10, 20, 15.7)`",
        ),
        Claim(
            id="sec5.1-settled-within-bound",
            section="5.1",
            quantity="observed 6.5 deg lies inside the 10 deg bound",
            paper="6.5 deg < 10 deg",
            criterion=below(_paper_mu, "", "mu needed", "the bound's mu"),
            compute=_settled_within_bound,
            how="`friction.friction_for_orientation(6.5, 20, 15.7)`",
        ),
        Claim(
            id="sec5.1-initial-outside-cone",
            section="5.1",
            quantity="the 14 deg first-touch tilt lies outside the cone, so it slides back",
            paper="14 deg, slides back",
            criterion=above(_paper_mu, "", "mu needed", "the bound's mu"),
            compute=_initial_outside_cone,
            how="`friction.friction_for_orientation(14, 20, 15.7)`",
        ),
        Claim(
            id="sec3.2-E-paper-convention",
            section="3.2",
            quantity="E for r_f = 1.5 cm, d = 2 cm, tilt 5 deg, the paper's convention",
            paper="printed 4x4 (cm, 3 dp)",
            criterion=below(5e-4, "cm", "max |E − printed|"),
            compute=_E_paper,
            how="`stiffness.stiffness_error(5, 0.015, 0.02, convention='paper')`",
        ),
        Claim(
            id="sec3.2-E-rigid",
            section="3.2",
            quantity="same E, rigid-object geometry",
            paper="printed 4x4 (cm, 3 dp)",
            criterion=below(5e-4, "cm", "max |E − printed|"),
            compute=_E_rigid,
            how="`stiffness.stiffness_error(5, 0.015, 0.02)`",
            departure="the printed matrix is not the rigid tilted grasp: it moves the assumed "
            "contact pair rigidly by finger 1's contact-location error r_f (e_x - n), so the pair "
            "stays level. That shift adds entries the rigid E has as 0 (E[tau,x] 0.131 cm and "
            "E[tau,y] -0.006 cm, the shifted pair's moment arms; E[f_z,y] 0.044 /cm), and the pair "
            "not rotating leaves out the tilted contact line's terms (E[tau,theta] 1, rigid 1.015; "
            "E[tau,f_z] 0, rigid -2 r_f sin xi = -0.261 cm; E[f_z,theta] -0.044, rigid +0.064; "
            "E[f_z,f_z] cos xi = 0.996, rigid 0.992). The paper convention reproduces every "
            "printed entry (the claim above; notebook 02 entry by entry)",
        ),
        Claim(
            id="sec3.2-E-rigid-closed-form",
            section="3.2",
            quantity="rigid E[tau,theta], E[tau,f_z] against their closed forms",
            paper="not printed",
            criterion=below(1e-9, "", "largest difference"),
            compute=_E_rigid_closed_form,
            how="(d + 2 r_f sin² xi)/(d cos xi), −2 r_f sin xi",
            kind="model",
        ),
        Claim(
            id="sec3.2-top-rows",
            section="3.2",
            quantity="top rows of E, parallel vs rotating-tip finger",
            paper="identity; non-zero if the tips rotate",
            criterion=holds("parallel exactly identity, serial not"),
            compute=_top_rows,
            how="`stiffness_error(..., finger='serial')` (assumed 70 + 70 mm links)",
            kind="model",
        ),
        Claim(
            id="sec4.2-contact-radius",
            section="4.2",
            quantity="fingertip contact radius 12.7 + 0.6 + 2.4 mm",
            paper="15.7 mm (1.5 cm in Sec. 3.2)",
            criterion=within(15.7, 1e-9, "mm"),
            compute=_contact_radius,
            how="`params.FINGERTIP`",
        ),
        Claim(
            id="sec4.2-centroid-bias-point",
            section="4.2",
            quantity="plain-centroid periodic bias, point sampling of a line load (the configured "
            "cover "
            "z and pitch p)",
            paper="-(4π z²/p) e^(-2π z/p) sin(2π x0/p)",
            criterion=holds(
                "max |model − closed form| / amplitude < 0.02, or below "
                f"{BIAS_FLOOR_UM:g} um where the amplitude is too small for a relative test"
            ),
            compute=lambda: _bias(0, 0.02),
            how="`tactile.centroid_bias_closed_form(x0, 0, point_sampling=True)`, 201-row array",
            kind="model",
        ),
        Claim(
            id="sec4.2-centroid-bias-elements",
            section="4.2",
            quantity="same bias with elements integrating over the pitch",
            paper="not stated",
            criterion=holds(
                "max |model − closed form| / amplitude < 0.05, or below "
                f"{BIAS_FLOOR_UM:g} um where the amplitude is too small for a relative test"
            ),
            compute=lambda: _bias(1, 0.05),
            how="`tactile.centroid_bias_closed_form(x0, 0)`",
            kind="model",
        ),
        Claim(
            id="sec4.2-localisation",
            section="4.2",
            quantity="contact localisation, thresholded centroid, "
            f"{setup.tactile_model.nominal_force:g} N, "
            "with read-out noise",
            paper="not stated",
            criterion=below(_chamfer_arc_mm, "mm", "RMS arc error", "the chamfer's tilt as arc"),
            compute=_localisation_rms,
            how="`studies.tactile.tactile_schemes()` (assumed noise)",
            kind="task",
        ),
        Claim(
            id="sec3.3-tilt-from-touch",
            section="3.3, 4.2",
            quantity="tilt error from touch, both fingers, |xi| within the hand's friction bound "
            f"({_tilt_range():.3g} deg)",
            paper="'can effectively determine the initial orientation'",
            criterion=below(
                _chamfer_tilt_deg,
                "deg",
                "upper 95 % bound of the 3-sigma (99.73 %) tilt error",
                "the chamfer's tilt allowance",
            ),
            compute=_touch_tilt,
            how="`tactile.orientation_error_from_touch()`, `python -m tactstiff touch-error`",
            kind="task",
        ),
        Claim(
            id="sec5.1-initial-tilt",
            section="5.1",
            quantity="tilt when the grasp closes, simulated",
            paper="14 deg",
            criterion=within(14.0, 1.0, "deg"),
            compute=_initial_tilt,
            how="`simulation.paper_runs()` (base offset set from the rigid tipping geometry)",
        ),
        Claim(
            id="sec5.1-settled-tilt",
            section="5.1",
            quantity="tilt at the end of the squeeze, before the lift, simulated",
            paper="about 6.5 deg",
            criterion=holds(
                "the paper's 6.5 deg lies inside the model's 5-95 % range over the plausible box "
                "of the assumed parameters, and the nominal within 1 deg of it"
            ),
            compute=_settled_near_paper,
            how="`studies.simulation.grasp_no_tactile()`; `python -m tactstiff sensitivity`",
            box=_over_box("prelift_near_6_5", "within 1 deg of 6.5", "prelift_tilt_deg"),
        ),
        Claim(
            id="sec5.1-fig5-error-persists",
            section="5.1, Fig. 5",
            quantity="no touch: the kinematic error persists to the end, also at 4x stiffness",
            paper="persists",
            criterion=above(0.7, "", "error over the final hold / error after the lift"),
            compute=_persists,
            how="`studies.simulation.grasp_no_tactile()`",
            box=_over_box("error_persists", "more than 1 deg persists", "persisting_error_deg"),
        ),
        Claim(
            id="sec5.1-fig5-calculated-offset",
            section="5.1, Fig. 5",
            quantity="no touch: the calculated orientation's offset from desired, against its "
            "closed form "
            "(the squeeze couple 2 r_f f_z sin e of E[tau,f_z] over k_theta)",
            paper="not stated (the printed E sets E[tau,f_z] to 0)",
            criterion=below(0.1, "", "largest |simulated / closed form − 1| at 1x and 4x"),
            compute=_offset_closed_form,
            how="`simulation.calculated_offset_deg`",
            kind="model",
        ),
        Claim(
            id="sec5.1-fig5-inside-cone",
            section="5.1",
            quantity="the carried peg stays inside the weight-narrowed friction cones (rotation "
            "±1.5 deg)",
            paper="the grasp holds the peg by friction",
            criterion=above(0.0, "", "smallest friction margin"),
            compute=_friction_margin,
            how="`simulation.friction_margin`",
            kind="task",
        ),
        Claim(
            id="sec5.1-fig6-upright",
            section="5.1, Fig. 6",
            quantity="touch: the controller rolls the peg upright",
            paper="near desired",
            criterion=below(0.5, "deg", "largest |end of the 95 % interval|"),
            compute=_tactile_upright,
            how="`studies.simulation.grasp_tactile()` (filtered 25 Hz centroid, 32 seeds)",
            box=_over_box("fig6_upright", "|residual| < 0.5 deg", "fig6_residual_deg"),
            kind="task",
        ),
        Claim(
            id="sec5.2-rate-order-25hz",
            section="5.2",
            quantity="stiffness limit at 25 Hz: (a) filtered < (b) interpolated < (c) model",
            paper="(a) < (b) < (c)",
            criterion=holds("the brackets are strictly ordered"),
            compute=lambda: _rate_order(25.0),
            how="`simulation.stability.paper_stiffness_limits()` (noise-free spectral radius per "
            "frame)",
            departure="(a) is far below (b) as the paper says, but (b) reaches (c): at 25 Hz both "
            "sit at the servo's damping ceiling 2 (b_theta + b_drive d^2 / 2) / T = 2 (0.005 + "
            "0.0001) / 0.002 = 5.10 N m/rad (tactstiff.contact), set by the assumed servo design "
            "b_theta = d^2 m_f / (2 T), not by touch; at 50 Hz (b) 5.17-5.39 even lies one "
            "bracket above (c) 4.96-5.17",
            box=_over_box("order_25", "(a) < (b) < (c) by more than a bracket"),
        ),
        Claim(
            id="sec5.2-usable-order-25hz",
            section="5.2",
            quantity="usable stiffness for the task at 25 Hz: (a) < (b) < (c)",
            paper="(a) < (b) < (c)",
            criterion=holds("the usable brackets are ordered, every scheme usable at some gain"),
            compute=lambda: _usable_order(25.0),
            how="`simulation.usable.paper_usable_stiffness()` (32 noisy full lift-rotate-hold "
            "trials "
            "per gain)",
            departure="(a) < (b) holds, far apart as the paper says, but (c) is usable at no "
            "gain: it reads one frame, scanned before the squeeze slides the peg from 14 to 7 deg, "
            "so its estimate is off by the slide at every gain (it cannot detect slips); the "
            "noise-free ceiling, 4.96-5.17 for (b) and (c), is 2 to 30 times the usable stiffness",
        ),
        Claim(
            id="sec5.2-rate-order-100hz",
            section="5.2",
            quantity="same at 100 Hz",
            paper="(a) < (b) < (c)",
            criterion=holds("the brackets are strictly ordered"),
            compute=lambda: _rate_order(100.0),
            how="`simulation.stability.paper_stiffness_limits()`",
            box=_over_box("order_200", "at 200 Hz (the study's faster rate), (a) < (b) < (c)"),
        ),
        Claim(
            id="sec5.2-model-rate-free",
            section="5.2",
            quantity="the model scheme (c) does not depend on the tactile rate",
            paper="(c) uses no tactile data after the first contact",
            criterion=holds("the brackets at every rate overlap"),
            compute=_model_rate_free,
            how="`simulation.stability.paper_stiffness_limits()`",
            box=_over_box("c_rate_free", "(c) the same at 25 and 200 Hz", "kmax_c_25"),
        ),
        Claim(
            id="sec5.2-faster-sensor-stiffer",
            section="5.2",
            quantity="the improved 200 Hz sensor allows a stiffer interpolated scheme (b) than 25 "
            "Hz",
            paper="'should attain 200 Hz' to raise the stiffness",
            criterion=above(1.0, "", "upper bracket at 200 Hz / lower bracket at 25 Hz"),
            compute=_interpolated_faster,
            how="`simulation.stability.stick_spring_sensitivity()`",
            departure="the 200 Hz limit is set by the assumed tip-handle stick spring k_t, not by "
            "the frame latency: k_t 5e3 / 1e4 / 2e4 / 4e4 N/m gives 0.89 / 1.41 / 2.15 / 3.13 "
            "N m/rad (the unstable mode 23 / 29 / 36 / 42 Hz), while one more frame of latency "
            "raises it (1 frame 2.15-2.24, 2 frames 2.43-2.54); at the cover's derived "
            "G A_eff / h = 1.7e4 N/m (tactstiff.contact) it is 1.97-2.06, below 25 Hz's 4.96 "
            "either way",
            box=_over_box("b_faster_stiffer", "(b) stiffer at 200 Hz than at 25 Hz", "kmax_b_200"),
        ),
        Claim(
            id="sec5.2-faster-sensor-precise",
            section="5.2",
            quantity="the improved 200 Hz sensor reduces the noise-driven jitter of scheme (a)",
            paper="not stated (beyond the paper)",
            criterion=holds("the 95 % intervals at 25 and 200 Hz are disjoint, 200 Hz lower"),
            compute=_jitter_faster,
            how="`simulation.stability.paper_jitter()`",
        ),
        Claim(
            id="sec5.2-filtered-lowest",
            section="5.2",
            quantity="the filtered centroid limits the stiffness most",
            paper="could not be increased to the level possible without tactile feedback",
            criterion=below(0.25, "", "largest (a) upper / (c) lower bracket over the rates"),
            compute=_filtered_lowest,
            how="`simulation.stability.paper_stiffness_limits()`",
            box=_over_box(
                "a_limits_most", "(a) below a quarter of (c) at 25 and 200 Hz", "kmax_a_25"
            ),
        ),
        Claim(
            id="sec5.2-tip-error",
            section="5.2",
            quantity="tip error at 6 deg tilt",
            paper="4.7 mm",
            criterion=within(4.7, 0.05, "mm"),
            compute=_tip_error,
            how="`insertion.tip_lateral_error(6, L)`; L inferred from this statement",
        ),
        Claim(
            id="sec5.2-chamfer-exceeded",
            section="5.2",
            quantity="4.7 mm vs the 0.5 mm chamfer",
            paper="'far exceeds'",
            criterion=holds("the 6 deg tip error does not cross the chamfer"),
            compute=_chamfer_fails,
            how="`insertion.check_insertion(6)`",
        ),
        Claim(
            id="sec5.2-no-tactile-fails",
            section="5.1-5.2",
            quantity="no tactile: friction-limited and simulated settled tilt",
            paper="insertion needs compensation",
            criterion=holds("both fail the chamfer"),
            compute=_no_tactile_fails,
            how="`studies.insertion.insertion_budget()`",
            kind="task",
        ),
        Claim(
            id="sec5.2-tactile-succeeds",
            section="5.2, Fig. 7",
            quantity=f"tactile at {rate:g} Hz brings the peg in ({task})",
            paper="succeeded (at 25 Hz)",
            criterion=above(target, "", "lower 95 % bound of P(inserted)"),
            compute=_tactile_succeeds,
            how="`budget.success_rate(mu, tactile=True)`, 10^5 grasps",
            departure="the tip crosses the chamfer in 99.9 % of grasps, but the touch error "
            "(3 sigma 0.47 deg) often leaves the peg tilted above Whitney's wedging tilt "
            "(0.23 deg at mu = 0.2), where two-point contact is shallow enough to wedge: about a "
            "quarter of first attempts count as jammed. The rule is conservative (the stiffness "
            "controller's compliance, which can free a wedged peg, is not modelled); the paper's "
            "peg went in, so its hand either had a smaller tilt error or did not wedge",
            box=_over_box("inserts_25", f"P(insertion) >= {target:g} at 25 Hz", "p_insert_25"),
            kind="task",
        ),
        Claim(
            id="sec5.2-no-tactile-rate",
            section="5.2",
            quantity="no-tactile success rate at the bound's mu (beyond the paper)",
            paper="not stated",
            criterion=holds(
                "|Monte Carlo - closed form| within 3.29 standard errors (the 99.9 % band)"
            ),
            compute=_no_tactile_rate,
            how="`budget.success_rate`, `budget.no_tactile_success_exact`",
            kind="model",
        ),
        Claim(
            id="design-paper-array",
            section="5.2, 6",
            quantity=f"the configured {array_text} inserts the peg ({task}) on the first attempt, "
            "from "
            "touch alone",
            paper="succeeded at 25 Hz; the resolution-rate trade-off is not quantified",
            criterion=holds(
                "the lower end of P's 95 % interval (hull of the t-interval over the seeds and "
                f"Wilson) ≥ {target:g}, and the closed form lies inside the interval"
            ),
            compute=_paper_array,
            how=f"`design.insertion_success({array.rows}, {array.cols})`, "
            "`design.touch_success_exact`; "
            "`python -m tactstiff design`",
            departure="P is P(inserted), jamming counted: the 8 x 8 array's touch error crosses "
            "the chamfer almost always, but the grasps P misses leave the peg above Whitney's "
            "wedging tilt (0.23 deg), so P falls below the 0.95 target (crossing alone gave "
            "0.9998); at its own calibrated threshold (0.25) it comes closer than at the 0.3 "
            "chosen in chapter 03 for 0.5-5 N",
            kind="task",
        ),
        Claim(
            id="design-smallest-array",
            section="6",
            quantity=f"the smallest square array over {array.rows * array.pitch / MM:g} mm "
            "(4 to 32 per side) that meets the same task",
            paper="not stated (the trade-off the paper leaves open)",
            criterion=holds(
                "the Monte Carlo and the closed form over the seeds pick the same array"
            ),
            compute=_smallest_array,
            how="`studies.design.design_tradeoff_figure()` (`make figures`: design_tradeoff); "
            "the range: `python -m tactstiff design-robustness`",
            box=_smallest_over_knobs,
            kind="model",
        ),
    )


CLAIMS: tuple[Claim, ...] = _registry(PAPER_SETUP)
"""Every claim, in paper order, worded for the paper's setup (:func:`registry`: for the setup
in force)."""


@per_setup
def registry() -> tuple[Claim, ...]:
    """Every claim, in paper order, worded for the setup in force."""
    return _registry(current())


def claim(claim_id: str) -> Claim:
    """The claim with identifier ``claim_id``."""
    for c in registry():
        if c.id == claim_id:
            return c
    names = ", ".join(c.id for c in registry())
    raise ValueError(f"unknown claim {claim_id!r}; choose from {names}")


def evaluate(claims: Iterable[Claim] | None = None) -> list[Evaluation]:
    """Compute every claim; return the evaluations in order.

    Under a configuration other than the paper's, a reproduction claim is not computed (its
    criterion is the paper's number for the paper's setup): its verdict is
    :data:`NOT_JUDGED`.
    """
    paper = _is_paper()
    out = []
    for c in registry() if claims is None else claims:
        if c.kind == "reproduction" and not paper:
            text = "not judged: the paper's number, for the paper's setup"
            out.append(Evaluation(c, None, text, False, judged=False))
            continue
        result = c.compute()
        out.append(Evaluation(c, result.value, result.text, c.criterion.test(result.value)))
    return out


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def markdown(evaluations: Iterable[Evaluation] | None = None) -> str:
    """The claims table in Markdown, as the README, the overview and the report show it."""
    evaluations = list(evaluate() if evaluations is None else evaluations)
    header = [
        "| Sec. | quantity | paper | tactstiff | criterion | verdict | over the plausible box "
        "| how |",
        "|---|---|---|---|---|---|---|---|",
    ]
    if not evaluations:
        return "\n".join(header) + "\n"
    lines: list[str] = []
    for kind, heading in KINDS.items():
        group = [e for e in evaluations if e.claim.kind == kind]
        if not group:
            continue
        lines += ["", f"**{heading}**", "", *header]
        for e in group:
            c = e.claim
            recorded = c.departure and e.judged and e.verdict in ("departs", "DEPARTURE NOW AGREES")
            verdict = f"{e.verdict}: {c.departure}" if recorded else e.verdict
            cells = (
                c.section,
                c.quantity,
                c.paper,
                e.text,
                c.criterion.text,
                verdict,
                e.box,
                c.how,
            )
            lines.append("| " + " | ".join(_cell(x) for x in cells) + " |")
    return "\n".join(lines[1:] if lines and lines[0] == "" else lines) + "\n"


def summary(evaluations: Iterable[Evaluation]) -> str:
    """One line: the verdicts counted per kind of claim."""
    evaluations = list(evaluations)
    parts = []
    for kind in KINDS:
        group = [e.verdict for e in evaluations if e.claim.kind == kind]
        if not group:
            continue
        counts = {v: group.count(v) for v in dict.fromkeys(group)}
        parts.append(
            f"{kind} {len(group)} (" + ", ".join(f"{n} {v}" for v, n in counts.items()) + ")"
        )
    return f"{len(evaluations)} claims: " + "; ".join(parts)


def text_table(evaluations: Iterable[Evaluation] | None = None) -> str:
    """The claims as plain text, one claim per line (``python -m tactstiff claims``)."""
    evaluations = evaluate() if evaluations is None else evaluations
    lines = []
    for e in evaluations:
        c = e.claim
        lines.append(
            f"[{e.verdict}] {c.kind}, Sec. {c.section}: {c.quantity}. paper: {c.paper}; "
            f"tactstiff: {e.text}; criterion: {c.criterion.text}"
            + (f"; over the plausible box: {e.box}" if e.box else "")
        )
    return "\n".join(lines)
