"""Sec. 5.2: the tolerance budget and the Monte Carlo success rate against closed forms.

The measured inputs (touch error, hold error, settled tilt) are given in memory, so these
tests run no simulation; only the tests of the measured touch error run the tactile model.
"""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.special import erf
from scipy.stats import binomtest, norm

from tactstiff import budget, friction, insertion
from tactstiff.params import FINGERTIP, INSERTION, PAPER, PEG, SIMULATION
from tactstiff.simulation import HoldError
from tactstiff.tactile import OrientationError

D_PEG, CLEAR = PEG.diameter, PEG.clearance
L = INSERTION.lever_arm
ALLOWANCE = insertion.chamfer_allowance(PEG.chamfer, D_PEG, CLEAR)
A_TILT = np.degrees(np.arcsin(ALLOWANCE / L))  # 0.6435 deg: the chamfer's tilt, no e_pos


def hold(rate, bias, jitter, ci=0.01, cause="test cause"):
    """A hand-built hold error with 32 replicates."""
    n = 32
    return HoldError(
        rate_hz=rate,
        bias_deg=bias,
        bias_ci_deg=(bias - ci, bias + ci),
        jitter_deg=jitter,
        jitter_ci_deg=(0.9 * jitter, 1.1 * jitter),
        per_trial_bias_deg=np.full(n, bias),
        per_trial_jitter_deg=np.full(n, jitter),
        seeds=np.arange(n),
        cause=cause,
    )


TOUCH = budget.TouchError(0.2, 0.6, np.array([0.1, -0.2, 0.3]), "test touch")
HOLD = {25.0: hold(25.0, -0.07, 0.02, cause="deflection"), 200.0: hold(200.0, -0.14, 0.01)}
SETTLED = budget.Sourced(4.0, "test settled")


def measured_inputs(**overrides):
    return {"touch": TOUCH, "hold": HOLD, "settled": SETTLED} | overrides


# --- the budget table -----------------------------------------------------------------------


def test_budget_no_tactile_uses_friction_package_and_fails():
    rows = budget.insertion_budget(**measured_inputs())
    totals = budget.budget_totals(rows)
    limit = totals["no tactile, friction limit"]
    mu = friction.friction_for_orientation(
        PAPER.predicted_max_tilt_deg, PEG.handle_width, FINGERTIP.contact_radius
    )
    expected = friction.limiting_orientation(mu, PEG.handle_width, FINGERTIP.contact_radius)
    assert limit["tilt_deg"] == pytest.approx(expected, rel=1e-12)
    assert limit["tilt_deg"] == pytest.approx(PAPER.predicted_max_tilt_deg, rel=1e-9)
    tip = insertion.tip_lateral_error(expected, L) + INSERTION.positioning_error
    assert limit["tip_error_mm"] == pytest.approx(tip * 1e3, rel=1e-12)
    assert limit["chamfer"] == "fails" and limit["entry"] == "fails"
    assert totals["no tactile, settled"]["chamfer"] == "fails"


@pytest.mark.parametrize("tilt", [0.3, -0.3, 4.0])
def test_given_settled_tilt_moves_the_no_tactile_tip_error(tilt):
    rows = budget.insertion_budget(**measured_inputs(settled=budget.Sourced(tilt, "given")))
    settled = [r for r in rows if r["case"] == "no tactile, settled"]
    first = settled[0]
    assert first["tilt_deg"] == tilt and first["source"] == "given"  # signed on its row
    tip = L * np.sin(np.radians(abs(tilt)))
    assert first["tip_error_mm"] == pytest.approx(1e3 * tip, rel=1e-12)
    for mode, total in (
        ("worst", tip + INSERTION.positioning_error),
        ("rss", np.hypot(tip, INSERTION.positioning_error)),
    ):
        row = budget.budget_totals(rows, mode)["no tactile, settled"]
        assert row["tilt_deg"] == pytest.approx(abs(tilt), rel=1e-12)
        assert row["tip_error_mm"] == pytest.approx(total * 1e3, rel=1e-12)
        assert row["chamfer"] == ("passes" if total <= ALLOWANCE else "fails")


def test_hold_bias_and_jitter_enter_the_tactile_cases_separately():
    cases = budget.default_cases(**measured_inputs())
    rows = budget.insertion_budget(cases)
    k = INSERTION.coverage
    for rate, h in HOLD.items():
        case = cases[f"tactile {rate:g} Hz"]
        assert case.localisation_tilt_deg == TOUCH.bound_deg
        assert (case.hold_bias_deg, case.hold_jitter_deg) == (h.bias_deg, h.jitter_deg)
        assert f"cause: {h.cause}" in case.sources["hold_bias_deg"]
        assert f"{h.bias_deg:+.3f} deg" in case.sources["hold_bias_deg"]
        assert "32 seeds" in case.sources["hold_jitter_deg"]
        assert case.sources["localisation_tilt_deg"] == "test touch"
        mine = {r["contribution"]: r for r in rows if r["case"] == f"tactile {rate:g} Hz"}
        bias_row = mine["hold bias (static, signed)"]
        jitter_row = mine[f"hold jitter (random), {k:g} x RMS"]
        assert bias_row["tilt_deg"] == h.bias_deg  # keeps its sign
        assert bias_row["tip_error_mm"] == pytest.approx(1e3 * L * np.sin(np.radians(-h.bias_deg)))
        assert jitter_row["tilt_deg"] == pytest.approx(k * h.jitter_deg, rel=1e-12)
        # worst case adds every magnitude; RSS adds the bias to the RSS of the random terms
        worst = mine["total (worst)"]
        tilt = TOUCH.bound_deg + abs(h.bias_deg) + k * h.jitter_deg
        assert worst["tilt_deg"] == pytest.approx(tilt, rel=1e-12)
        tip = L * np.sin(np.radians(tilt)) + INSERTION.positioning_error
        assert worst["tip_error_mm"] == pytest.approx(tip * 1e3, rel=1e-12)
        rss = mine["total (rss)"]
        tilt = abs(h.bias_deg) + np.hypot(TOUCH.bound_deg, k * h.jitter_deg)
        assert rss["tilt_deg"] == pytest.approx(tilt, rel=1e-12)
        tip = np.hypot(L * np.sin(np.radians(tilt)), INSERTION.positioning_error)
        assert rss["tip_error_mm"] == pytest.approx(tip * 1e3, rel=1e-12)


def test_budget_totals_add_the_rows():
    cases = {
        "x": budget.ErrorContributions(
            initial_tilt_deg=0.1,
            localisation_tilt_deg=0.2,
            hold_bias_deg=-0.3,
            hold_jitter_deg=0.05,
            positioning_error=0.05e-3,
        )
    }
    rows = budget.insertion_budget(cases)
    worst = budget.budget_totals(rows, "worst")["x"]
    rss = budget.budget_totals(rows, "rss")["x"]
    assert worst["tilt_deg"] == pytest.approx(0.1 + 0.2 + 0.3 + 0.15, rel=1e-12)
    assert rss["tilt_deg"] == pytest.approx(0.3 + np.sqrt(0.01 + 0.04 + 0.0225), rel=1e-12)
    tip = 1e3 * L * np.sin(np.radians(0.75)) + 0.05
    assert worst["tip_error_mm"] == pytest.approx(tip, rel=1e-12)
    assert worst["margin_mm"] == pytest.approx(0.505 - tip, rel=1e-9)
    assert len(rows) == len(budget.CONTRIBUTIONS) + 2
    with pytest.raises(ValueError, match="combine must be one of"):
        budget.insertion_budget(cases, combine="max")
    with pytest.raises(ValueError, match="combine"):
        budget.insertion_budget(cases, combine=())


def test_budget_markdown():
    rows = budget.insertion_budget(**measured_inputs())
    text = budget.budget_markdown(rows)
    assert text.count("\n") == len(rows) + 2
    assert "| no tactile, friction limit | total (worst) | **10.00** |" in text
    assert "| no tactile, settled | initial orientation uncertainty | 4.00 |" in text
    assert "| tactile 25 Hz | hold bias (static, signed) | -0.07 |" in text


def test_settled_tilt_is_the_mean_error_over_the_final_hold():
    from tactstiff.simulation import FINAL_HOLD

    t = np.linspace(0.0, 3.0, 301)  # 10 ms steps: the final hold is the last 51 samples
    des = np.zeros_like(t)
    act = np.where(t < 2.0, 9.0, 2.0) + np.where(t >= 3.0 - FINAL_HOLD, 0.5 * np.sin(40 * t), 0)
    calc = np.full_like(t, -1.0)
    s = budget.settled_tilt(time_s=t, actual_deg=act, desired_deg=des, calculated_deg=calc)
    hold_ = t >= t[-1] - FINAL_HOLD
    assert s.value == pytest.approx(np.mean(act[hold_]), rel=1e-12)  # the 9 deg is gone
    assert abs(s.value - 2.0) < 0.1
    assert "actual - calculated +3." in s.source and "calculated - desired -1.00" in s.source
    # a run: trial 0 at the full rate, the same number
    run = SimpleNamespace(
        time_s=t,
        actual_deg=np.stack([act, act + 5], axis=1),
        desired_deg=np.zeros((t.size, 2)),
        calculated_deg=np.stack([calc, calc], axis=1),
    )
    assert budget.settled_tilt(run).value == s.value
    with pytest.raises(ValueError, match="together"):
        budget.settled_tilt(actual_deg=act)
    with pytest.raises(ValueError, match="equally long"):
        budget.settled_tilt(time_s=t, actual_deg=act, desired_deg=des[:-1])
    with pytest.raises(ValueError, match="not both"):
        budget.settled_tilt(run, time_s=t, actual_deg=act, desired_deg=des)


# --- the error sources ----------------------------------------------------------------------


def test_coverage_percentile_is_the_normal_coverage():
    assert budget.coverage_percentile(3.0) == pytest.approx(100 * (2 * norm.cdf(3) - 1), rel=1e-12)
    assert budget.coverage_percentile(1.0) == pytest.approx(68.2689, abs=1e-4)
    with pytest.raises(ValueError, match="coverage"):
        budget.coverage_percentile(0.0)


def test_touch_error_from_a_given_localisation_error():
    t = budget.touch_tilt_error(0.2e-3)
    assert t.rms_deg == pytest.approx(np.degrees(0.2 / 13.3) / np.sqrt(2), rel=1e-12)
    assert t.bound_deg == pytest.approx(INSERTION.coverage * t.rms_deg, rel=1e-12)
    assert t.samples_deg is None and t.bound is None


def test_touch_error_from_a_measured_orientation_error_is_its_coverage_percentile():
    rng = np.random.default_rng(4)
    errors = rng.normal(0.0, 0.2, 3000)
    errors[::100] = np.nan  # not found
    measured = OrientationError(0.2, 0.9, 0.0, 0.99, errors)
    t = budget.touch_tilt_error(measured=measured)
    finite = errors[np.isfinite(errors)]
    np.testing.assert_array_equal(t.samples_deg, finite)
    assert t.rms_deg == 0.2
    assert t.bound_deg == pytest.approx(np.percentile(np.abs(finite), 99.73002), rel=1e-4)
    assert t.bound.percentile == pytest.approx(budget.coverage_percentile(), rel=1e-12)
    low, high = t.bound.ci_deg
    assert low < t.bound_deg < high
    assert low < 3 * 0.2 < high  # the normal's own 3 sigma lies in the interval
    assert t.source.startswith(budget.MEASURED_TOUCH_SOURCE) and "99.73th" in t.source


def test_hold_tilt_error_is_checked():
    h = HOLD[200.0]
    assert budget.hold_tilt_error(200.0, h) is h
    with pytest.raises(ValueError, match="200 Hz, not at 25 Hz"):
        budget.hold_tilt_error(25.0, h)
    with pytest.raises(ValueError, match="jitter"):
        budget.hold_tilt_error(25.0, hold(25.0, 0.0, -1.0))


def test_paper_finger_friction_is_the_simulation_default():
    from tactstiff.simulation import default_mu

    mu = budget.paper_finger_friction()
    assert mu == pytest.approx(0.453, abs=5e-4)
    assert mu == default_mu()
    assert (
        budget.paper_finger_friction(
            width=SIMULATION.handle_width, tip_radius=SIMULATION.tip_radius
        )
        == default_mu()
    )


def test_allowable_localisation_error_inverts_the_worst_case_budget():
    sigma = budget.allowable_localisation_error(hold_bias_deg=-0.07, hold_jitter_deg=0.02)
    touch = budget.touch_tilt_error(sigma)
    h = {25.0: hold(25.0, -0.07, 0.02), 200.0: hold(200.0, -0.07, 0.02)}
    worst = budget.budget_totals(budget.insertion_budget(touch=touch, hold=h, settled=SETTLED))
    assert worst["tactile 25 Hz"]["margin_mm"] == pytest.approx(0.0, abs=1e-9)
    assert budget.allowable_localisation_error(hold_bias_deg=5.0) == 0.0


# --- Monte Carlo ----------------------------------------------------------------------------


def test_wilson_interval_known_values():
    low, high = budget.wilson_interval(50, 100)
    assert (low, high) == pytest.approx((0.4038, 0.5962), abs=1e-4)  # textbook: p=0.5, n=100
    low, high = budget.wilson_interval(0, 100)
    assert low == pytest.approx(0.0, abs=1e-12) and high == pytest.approx(0.0370, abs=1e-4)


@pytest.mark.parametrize("mu", [0.05, 0.453, 1.5])
def test_monte_carlo_no_tactile_matches_closed_form(mu):
    setup = budget.without_positioning_error()
    r = budget.success_rate(mu, trials=100_000, seed=3, setup=setup)
    p = budget.no_tactile_success_exact(mu, setup=setup)
    assert r.low <= p <= r.high
    assert binomtest(int(r.successes), r.trials, float(p)).pvalue > 1e-3
    assert r.not_sensed == 0


@pytest.mark.parametrize(("bias", "jitter"), [(0.0, 0.0), (-0.15, 0.0), (0.1, 0.2)])
def test_monte_carlo_tactile_normal_errors_match_the_normal_cdf(bias, jitter):
    """Normal touch error sigma, bias b, jitter s, no positioning error: the residual is
    normal with mean b and sd sqrt(sigma^2 + s^2), P = Phi((a - b)/sd) - Phi((-a - b)/sd)."""
    setup = budget.without_positioning_error()
    sigma = 0.3
    kw = dict(
        tactile=True,
        trials=200_000,
        seed=5,
        setup=setup,
        touch_error_deg=sigma,
        hold_bias_deg=bias,
        hold_jitter_deg=jitter,
    )
    r = budget.success_rate(0.453, **kw, require_no_wedging=False)
    sd = np.hypot(sigma, jitter)
    p = norm.cdf((A_TILT - bias) / sd) - norm.cdf((-A_TILT - bias) / sd)
    if bias == 0.0 and jitter == 0.0:
        assert p == pytest.approx(erf(A_TILT / (sigma * np.sqrt(2))), rel=1e-12)
    # within 3.29 standard errors (99.9 %: six such checks would fail one seed in four at 95 %)
    assert abs(float(r.probability) - p) <= 3.29 * np.sqrt(p * (1 - p) / r.trials)
    # P(crosses the chamfer) is the same number; P(inserted), jamming counted, caps the tilt
    # at Whitney's wedging tilt
    assert int(r.crossed) == int(r.successes)
    jam = budget.success_rate(0.453, **kw)
    w = min(
        A_TILT, float(insertion.wedging_tilt(PEG.diameter, PEG.clearance, INSERTION.slot_friction))
    )
    q = norm.cdf((w - bias) / sd) - norm.cdf((-w - bias) / sd)
    assert abs(float(jam.probability) - q) <= 3.29 * np.sqrt(q * (1 - q) / jam.trials)
    assert int(jam.crossed) == int(r.crossed) and int(jam.jammed) == int(
        r.successes - jam.successes
    )


@pytest.mark.parametrize(("bias", "expected"), [(0.2, 1.0), (-0.2, 0.0)])
def test_monte_carlo_residual_is_minus_the_touch_error_plus_the_bias(bias, expected):
    """Every sensed touch error is +0.5 deg: the peg sits at -0.5 + b. With b = +0.2 it is
    -0.3 deg (inserts); with b = -0.2 it is -0.7 deg, beyond the 0.64 deg chamfer tilt."""
    setup = budget.without_positioning_error()
    touch = budget.TouchError(0.5, 0.5, np.array([0.5, 0.5]), "one-sided")
    r = budget.success_rate(
        [0.1, 0.453],
        tactile=True,
        trials=5000,
        seed=1,
        setup=setup,
        touch=touch,
        hold_bias_deg=bias,
        hold_jitter_deg=0.0,
        require_no_wedging=False,
    )
    np.testing.assert_array_equal(r.probability, expected)
    measured = OrientationError(0.5, 0.5, 0.5, 2 / 3, np.array([0.5, np.nan, 0.5]))
    r2 = budget.success_rate(
        [0.1, 0.453],
        tactile=True,
        trials=5000,
        seed=1,
        setup=setup,
        touch=measured,
        hold=hold(25.0, bias, 0.0),
        require_no_wedging=False,
    )
    np.testing.assert_array_equal(r2.successes, r.successes)


def test_tilts_beyond_the_array_are_not_sensed():
    mu = np.array([1.0, 1.9, 2.5])
    r = budget.success_rate(
        mu,
        tactile=True,
        trials=50_000,
        seed=2,
        touch=TOUCH,
        hold=HOLD[25.0],
        require_no_wedging=False,
    )
    exact = budget.not_sensed_exact(mu)
    xi_max = friction.limiting_orientation(mu, PEG.handle_width, FINGERTIP.contact_radius)
    np.testing.assert_allclose(exact, 1 - np.minimum(1, budget.array_half_range_deg() / xi_max))
    assert exact[0] == 0.0 and r.not_sensed[0] == 0
    for k, p in zip(r.not_sensed[1:], exact[1:], strict=True):
        assert binomtest(int(k), r.trials, float(p)).pvalue > 1e-3
    # TOUCH's errors (|e| <= 0.3) always insert once sensed: every grasp succeeds or is
    # not sensed, and a regrasp until sensed always succeeds
    np.testing.assert_array_equal(r.successes + r.not_sensed, r.trials)
    np.testing.assert_array_equal(r.failed, 0)
    np.testing.assert_array_equal(r.success_after_regrasp, 1.0)
    # the edge sits where the cone reaches the array's half-range
    edge = friction.friction_for_orientation(
        budget.array_half_range_deg(), PEG.handle_width, FINGERTIP.contact_radius
    )
    assert edge == pytest.approx(1.7639, abs=1e-4)
    assert budget.not_sensed_exact(edge * 0.999) == 0.0 < budget.not_sensed_exact(edge * 1.01)


def test_monte_carlo_points_are_seeded_by_their_identity():
    """A point computed alone equals the same point in a sweep; the tactile cases share their
    grasps (the same seed and no hold error give the same counts at both rates)."""
    sweep = budget.success_rate([0.2, 0.5, 1.9], trials=2000, seed=9)
    alone = budget.success_rate(0.5, trials=2000, seed=9)
    assert alone.successes == sweep.successes[1]
    again = budget.success_rate([0.2, 0.5, 1.9], trials=2000, seed=9)
    np.testing.assert_array_equal(again.successes, sweep.successes)
    kw = dict(tactile=True, trials=2000, seed=1, touch=TOUCH, hold_bias_deg=0.0)
    a = budget.success_rate([0.5, 1.9], scan_rate=25.0, hold_jitter_deg=0.0, **kw)
    b = budget.success_rate([0.5, 1.9], scan_rate=200.0, hold_jitter_deg=0.0, **kw)
    np.testing.assert_array_equal(a.successes, b.successes)
    np.testing.assert_array_equal(a.not_sensed, b.not_sensed)


# --- failures by cause ----------------------------------------------------------------------


def test_failure_causes_by_hand_for_one_touch_error():
    """Every touch error +0.55 deg, no bias or jitter: the peg sits at -0.55 deg, its tip at
    L sin 0.55 = 0.4316 mm; with e_pos uniform in +-0.1 mm it crosses when the shift is below
    0.505 - 0.4316 = 0.0734 mm: P(fail) = (0.1 - 0.0734) / 0.2."""
    touch = budget.TouchError(0.55, 0.55, np.full(10, 0.55), "one value")
    fc = budget.failure_causes(
        0.453, touch=touch, hold_bias_deg=0.0, hold_jitter_deg=0.0, n_boot=50
    )
    tip = L * np.sin(np.radians(0.55))
    p_fail = (INSERTION.positioning_error - (ALLOWANCE - tip)) / (2 * INSERTION.positioning_error)
    assert fc.causes == ("not sensed", "touch tail", "hold bias", "hold jitter")
    np.testing.assert_allclose(fc.probability, [0.0, p_fail, 0.0, 0.0], atol=1e-12)
    assert fc.failure == pytest.approx(p_fail, rel=1e-12)
    np.testing.assert_allclose(fc.ci[1], p_fail, rtol=1e-12)  # one value: no spread
    table = fc.table()
    assert table["cause"][-1] == "total" and table["probability"][-1] == fc.failure


def test_failure_causes_agree_with_the_monte_carlo():
    rng = np.random.default_rng(8)
    touch = budget.TouchError(0.2, 0.6, rng.normal(0.02, 0.2, 4000), "normal samples")
    h = hold(25.0, -0.1, 0.05, ci=0.03)
    for mu in (0.453, 1.9):
        fc = budget.failure_causes(mu, touch=touch, hold=h, n_boot=200)
        r = budget.success_rate(
            mu,
            tactile=True,
            trials=400_000,
            seed=3,
            touch=touch,
            hold=h,
            require_no_wedging=False,
        )  # the causes decompose 1 - P(crosses the chamfer)
        low, high = budget.wilson_interval(r.successes, r.trials, confidence=0.999)
        assert 1 - high <= fc.failure <= 1 - low
        assert fc.probability.sum() == pytest.approx(fc.failure, rel=1e-12)
        assert fc.probability[0] == pytest.approx(float(budget.not_sensed_exact(mu)), abs=1e-15)
        assert np.all(fc.ci[:, 0] <= fc.probability + 1e-15)
        assert np.all(fc.probability <= fc.ci[:, 1] + 1e-15)
        # a negative bias moves the heavier, positive tail of the touch error out: it adds
        assert fc.probability[2] > 0
        at_minus_013, at_minus_007 = fc.failure_at_bias_ci  # a larger shift fails more
        assert at_minus_013 > fc.failure > at_minus_007
    no_shift = budget.failure_causes(
        0.453, touch=touch, hold_bias_deg=0.0, hold_jitter_deg=0.0, n_boot=50
    )
    assert no_shift.probability[2] == 0.0 and no_shift.probability[3] == 0.0
    assert no_shift.failure == pytest.approx(fc_touch_only(touch), rel=1e-3)
    with pytest.raises(ValueError, match="samples"):
        budget.failure_causes(touch=budget.touch_tilt_error(0.1e-3), hold=h)


def test_failure_causes_paired_bootstrap_of_a_difference():
    """Same touch samples, n_boot and seed: the replicates resample the same grasps, so a
    larger bias's extra failures show in every replicate."""
    rng = np.random.default_rng(8)
    touch = budget.TouchError(0.2, 0.6, rng.normal(0.02, 0.2, 4000), "normal samples")
    small = budget.failure_causes(0.453, touch=touch, hold=hold(25.0, -0.10, 0.01), n_boot=300)
    large = budget.failure_causes(0.453, touch=touch, hold=hold(25.0, -0.12, 0.01), n_boot=300)
    again = budget.failure_causes(0.453, touch=touch, hold=hold(25.0, -0.10, 0.01), n_boot=300)
    np.testing.assert_array_equal(small.failure_boot, again.failure_boot)
    assert small.failure_boot.shape == (300,)
    diff = large.failure_boot - small.failure_boot
    assert np.all(diff > 0)  # the shift adds failures in every resample
    assert np.mean(diff) == pytest.approx(large.failure - small.failure, rel=0.05)


def fc_touch_only(touch):
    """Failure with the touch error alone, straight from the definition (mu 0.453: every grasp
    sensed): the fraction of a fine grid of positioning shifts that miss, per sample."""
    tip = np.abs(L * np.sin(np.radians(touch.samples_deg)))
    p = INSERTION.positioning_error
    unsure = np.abs(tip - ALLOWANCE) < p  # the others always cross (or always miss)
    shifts = np.linspace(-p, p, 20_001)
    miss = np.mean(np.abs(tip[unsure, None] + shifts) > ALLOWANCE, axis=1)
    return (np.sum(miss) + np.count_nonzero(tip - p > ALLOWANCE)) / tip.size
