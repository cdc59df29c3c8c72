"""Sec. 5.2: the tolerance budget and the Monte Carlo success rate against closed forms."""

import numpy as np
import pytest
from scipy.stats import binomtest

from tactstiff import budget, friction, insertion
from tactstiff.params import FINGERTIP, INSERTION, PAPER, PEG

D_PEG, CLEAR = PEG.diameter, PEG.clearance


def test_budget_no_tactile_uses_friction_package_and_fails():
    rows = budget.insertion_budget()
    totals = budget.budget_totals(rows)
    limit = totals["no tactile, friction limit"]
    mu = friction.friction_for_orientation(PAPER.predicted_max_tilt_deg, PEG.handle_width,
                                           FINGERTIP.contact_radius)  # fmt: skip
    expected = friction.limiting_orientation(mu, PEG.handle_width, FINGERTIP.contact_radius)
    assert limit["tilt_deg"] == pytest.approx(expected, rel=1e-12)
    assert limit["tilt_deg"] == pytest.approx(PAPER.predicted_max_tilt_deg, rel=1e-9)
    tip = insertion.tip_lateral_error(expected, INSERTION.lever_arm) + INSERTION.positioning_error
    assert limit["tip_error_mm"] == pytest.approx(tip * 1e3, rel=1e-12)
    assert limit["chamfer"] == "fails" and limit["entry"] == "fails"
    assert totals["no tactile, settled"]["chamfer"] == "fails"


def test_budget_totals_add_the_rows():
    cases = {"x": budget.ErrorContributions(0.1, 0.2, 0.3, 0.05e-3)}
    rows = budget.insertion_budget(cases)
    worst = budget.budget_totals(rows, "worst")["x"]
    rss = budget.budget_totals(rows, "rss")["x"]
    assert worst["tilt_deg"] == pytest.approx(0.6, rel=1e-12)
    assert rss["tilt_deg"] == pytest.approx(np.sqrt(0.01 + 0.04 + 0.09), rel=1e-12)
    tip = 1e3 * INSERTION.lever_arm * np.sin(np.radians(0.6)) + 0.05
    assert worst["tip_error_mm"] == pytest.approx(tip, rel=1e-12)
    assert worst["margin_mm"] == pytest.approx(0.505 - tip, rel=1e-9)
    with pytest.raises(ValueError, match="combine"):
        budget.insertion_budget(cases, combine="max")


def test_budget_writers(tmp_path):
    csv, md = budget.write_budget(data_dir=tmp_path)
    text = md.read_text()
    assert text.count("\n") == len(budget.insertion_budget()) + 2
    assert "| no tactile, friction limit | total (worst) | **10.00** |" in text
    assert csv.read_text().splitlines()[0] == ",".join(budget.BUDGET_COLUMNS)


def test_touch_error_from_a_given_localisation_error():
    t = budget.touch_tilt_error(0.2e-3)
    assert t.rms_deg == pytest.approx(np.degrees(0.2 / 13.3) / np.sqrt(2), rel=1e-12)
    assert t.bound_deg == pytest.approx(INSERTION.coverage * t.rms_deg, rel=1e-12)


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


def test_monte_carlo_tactile_normal_error_matches_erf():
    """Gaussian touch error, no tracking or positioning error: P = erf(a / (sigma sqrt 2))."""
    from scipy.special import erf

    setup = budget.without_positioning_error()
    sigma = 0.5
    r = budget.success_rate(0.453, tactile=True, trials=100_000, seed=5, setup=setup,
                               touch_error_deg=sigma, tracking_error_deg=0.0)  # fmt: skip
    allowance = insertion.chamfer_allowance(PEG.chamfer, D_PEG, CLEAR)
    a = np.degrees(np.arcsin(allowance / setup.lever_arm))
    p = erf(a / (sigma * np.sqrt(2)))
    assert r.low <= p <= r.high


def test_monte_carlo_is_seeded():
    a = budget.success_rate([0.2, 0.5], trials=1000, seed=9)
    b = budget.success_rate([0.2, 0.5], trials=1000, seed=9)
    np.testing.assert_array_equal(a.successes, b.successes)
