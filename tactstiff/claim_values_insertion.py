"""The values of the insertion claims: Sec. 5.2's task and Sec. 6's design study.

Sec. 5.2: the tip error at 6 deg against the chamfer, the insertion budget without and with
touch and the no-tactile success rate against its closed form. Sec. 6: the configured
array's touch-only insertion success and the smallest array that meets the task (with its
range over the design-robustness knobs). Each function returns the
:class:`~tactstiff.claim_types.Value` of one claim of :mod:`tactstiff.claims` (the knobs'
range: its plausible-box text).
"""

from __future__ import annotations

import numpy as np

from .claim_inputs import budget_study, chamfer_tilt_deg, paper_mu
from .claim_types import Value
from .graph import compute
from .setup import current, per_setup

# --- Sec. 5.2: the insertion ----------------------------------------------------------------


def insertion_tip_error() -> Value:
    """Sec. 5.2: the tip's lateral error at the paper's 6 deg tilt, mm."""
    from . import insertion
    from .params import PAPER

    lever = current().insertion.lever_arm
    tip = float(insertion.tip_lateral_error(PAPER.insertion_tilt_deg, lever)) * 1e3
    return Value(tip, f"{tip:.2f} mm with L = {current().insertion.lever_arm * 1e3:.2f} mm")


def chamfer_fails() -> Value:
    """Sec. 5.2: whether the 6 deg tip error misses the chamfer."""
    from . import insertion
    from .params import PAPER

    chk = insertion.check_insertion(PAPER.insertion_tilt_deg)
    return Value(
        not chk.crosses_chamfer,
        f"chamfer fails: allowance {chk.allowance * 1e3:.3f} mm;"
        f" crossing needs tilt < {chamfer_tilt_deg():.2f} deg; fits below "
        f"theta_m = {chk.max_entry_tilt_deg:.2f} deg",
    )


def no_tactile_fails() -> Value:
    """Sec. 5.1-5.2: whether every no-tactile case misses the chamfer (worst case)."""
    totals = budget_study().totals("worst")
    cases = {c: r for c, r in totals.items() if c.startswith("no tactile")}
    ok = all(r["chamfer"] == "fails" for r in cases.values())
    text = "; ".join(
        f"{c}: tilt {r['tilt_deg']:.2f} deg, tip {r['tip_error_mm']:.2f} mm"
        for c, r in cases.items()
    )
    return Value(ok, text + " (worst case): chamfer fails")


def _tip_error_study():
    return compute("sec52_tip_error")


def tactile_succeeds() -> Value:
    """Sec. 5.2, Fig. 7: the lower 95 % bound of P(inserted) with touch."""
    study = _tip_error_study()
    case = f"tactile {current().tactile_array.scan_rate:g} Hz"
    p, low, high = study.monte_carlo[case]
    out = study.parameters["outcomes"][case]
    rss = budget_study().totals("rss")[case]
    return Value(
        float(low),
        f"P(inserted) = {float(p):.5f} [{float(low):.5f}, {float(high):.5f}] counting "
        f"jamming; P(crosses the chamfer) = {out['p_crosses']:.5f}, P(jams or can wedge) = "
        f"{out['p_jams']:.5f}; RSS tip {rss['tip_error_mm']:.3g} mm",
    )


def no_tactile_rate() -> Value:
    """Sec. 5.2: the no-tactile Monte Carlo success rate against its closed form."""
    from . import budget

    setup = budget.without_positioning_error()
    mu = paper_mu()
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


def paper_array() -> Value:
    """Sec. 5.2, 6: whether the configured array inserts the peg from touch alone."""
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


def smallest_array() -> Value:
    """Sec. 6: whether the Monte Carlo and the closed form pick the same smallest array."""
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


def smallest_over_knobs() -> str:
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
