"""The values of the Sec. 5.1 and 5.2 simulation claims: the grasp and the stiffness limits.

Sec. 5.1: the simulated grasp without touch (Figure 5: the initial and the settled tilt, the
persisting error, the calculated offset against its closed form, the friction margin) and
with touch (Figure 6: the peg rolled upright). Sec. 5.2: the stiffness limits of the tactile
schemes (their order at 25 and 100 Hz, the usable stiffness, the model scheme's independence
of the rate, the faster sensor's stiffness and jitter). Each function returns the
:class:`~tactstiff.claim_types.Value` of one claim of :mod:`tactstiff.claims`.
"""

from __future__ import annotations

import numpy as np

from .claim_inputs import sensitivity_study
from .claim_types import Value
from .graph import compute
from .setup import per_setup

# --- Sec. 5.1 -------------------------------------------------------------------------------


def _fig5():
    return compute("fig5_grasp_no_tactile")


def _fig6():
    return compute("fig6_grasp_tactile")


def initial_tilt() -> Value:
    """Sec. 5.1: the simulated tilt when the grasp closes."""
    s5 = _fig5().summary
    return Value(s5.initial_tilt_deg, f"{s5.initial_tilt_deg:.2f} deg")


def settled_near_paper() -> Value:
    """Sec. 5.1: the settled tilt near the paper's 6.5 deg, over the plausible box."""
    s5 = _fig5().summary
    study = sensitivity_study()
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


def error_persists() -> Value:
    """Sec. 5.1, Fig. 5: the share of the kinematic error that persists, 1x and 4x."""
    r = _fig5()
    s5, s4 = r.summary, r.summary_4x_gain
    return Value(
        min(s5.persistence, s4.persistence),
        f"actual − calculated {s5.lifted_error_deg:.2f} deg after the lift, "
        f"{s5.persistent_error_deg:.2f} deg over the final hold; at 4x stiffness "
        f"{s4.lifted_error_deg:.2f} → {s4.persistent_error_deg:.2f} deg",
    )


def offset_closed_form() -> Value:
    """Sec. 5.1, Fig. 5: the calculated offset against its closed form."""
    r = _fig5()
    ratios = r.offset_ratio
    worst = float(max(abs(x - 1.0) for x in ratios))
    return Value(
        worst,
        f"simulated / closed form {ratios[0]:.3f} (1x), {ratios[1]:.3f} (4x); offset "
        f"{r.summary.calculated_offset_deg:.3f} deg at 1x",
    )


def friction_margin() -> Value:
    """Sec. 5.1: the smallest friction margin of the carried peg."""
    r = _fig5()
    margin = min(r.min_friction_margin, r.min_friction_margin_4x_gain)
    return Value(
        margin,
        f"smallest margin 1 − |f_t|/(mu f_n) {margin:.3f} from the end of the lift to the end "
        "(the lift itself slides once, as the weight moves from the table to the tips)",
    )


def tactile_upright() -> Value:
    """Sec. 5.1, Fig. 6: the touch controller's residual over the final hold."""
    r = _fig6()
    low, high = r.end_error_ci_deg
    return Value(
        max(abs(low), abs(high)),
        f"|actual − desired| over the final hold {r.end_error_mean_deg:.3f} deg "
        f"[{low:.3f}, {high:.3f}], mean of {r.seeds.size} seeds",
    )


# --- Sec. 5.2: the stiffness limits ---------------------------------------------------------


def _stiffness_limits():
    return compute("stiffness_limits")


def _rate_index(rate: float) -> int:
    lim = _stiffness_limits()
    return int(np.argmin(np.abs(lim.rates - rate)))


def rate_order(rate: float) -> Value:
    """Sec. 5.2: whether the schemes' stiffness brackets at ``rate`` are ordered."""
    lim = _stiffness_limits()
    j = _rate_index(rate)
    lo, hi = lim.k_max[:, j], lim.k_unstable[:, j]
    text = ", ".join(
        f"{name} {a:.3g}–{b:.3g}" for name, a, b in zip(("(a)", "(b)", "(c)"), lo, hi, strict=True)
    )
    # strict order: each scheme's bracket lies wholly below the next one's
    ordered = bool(hi[0] < lo[1] and hi[1] < lo[2])
    return Value(ordered, f"{text} N m/rad (5 % brackets)")


def _usable():
    return compute("sec52_stiffness_vs_rate")


def usable_order(rate: float) -> Value:
    """Sec. 5.2: whether the schemes' usable stiffness at ``rate`` is ordered."""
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


def model_rate_free() -> Value:
    """Sec. 5.2: whether the model scheme's brackets overlap at every rate."""
    lim = _stiffness_limits()
    k = lim.schemes.index("model")
    overlap = bool(lim.k_max[k].max() <= lim.k_unstable[k].min())
    return Value(
        overlap,
        f"(c) {lim.k_max[k].min():.3g}–{lim.k_unstable[k].max():.3g} N m/rad at "
        f"{', '.join(f'{r:g}' for r in lim.rates)} Hz",
    )


def interpolated_faster() -> Value:
    """Sec. 5.2: the interpolated scheme's limit at 200 Hz over 25 Hz."""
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


def jitter_faster() -> Value:
    """Sec. 5.2: whether the filtered scheme jitters less at 200 Hz than at 25 Hz."""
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


def filtered_lowest() -> Value:
    """Sec. 5.2: the filtered scheme's limit over the model scheme's."""
    lim = _stiffness_limits()
    ratio = float((lim.k_unstable[0] / lim.k_max[2]).max())
    return Value(
        ratio,
        f"(a)/(c) at most {ratio:.2f} over {', '.join(f'{r:g}' for r in lim.rates)} Hz",
    )
