"""Sec. 5.2: the tolerance budget and the Monte Carlo success rate against closed forms.

The measured inputs (touch error, hold error, settled tilt) are given in memory, so these
tests run no simulation and no tactile model.
"""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.stats import binomtest

from tactstiff import budget, friction, insertion
from tactstiff.params import FINGERTIP, INSERTION, PAPER, PEG, SIMULATION
from tactstiff.tactile import OrientationError

D_PEG, CLEAR = PEG.diameter, PEG.clearance
L = INSERTION.lever_arm

TOUCH = budget.TouchError(0.2, 0.6, np.array([0.1, -0.2, 0.3]), "test touch")
HOLD = {25.0: 0.07, 200.0: 0.14}
SETTLED = budget.Sourced(4.0, "test settled")


def measured_inputs(**overrides):
    return {"touch": TOUCH, "hold": HOLD, "settled": SETTLED} | overrides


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


@pytest.mark.parametrize("tilt", [0.3, 4.0])
def test_given_settled_tilt_moves_the_no_tactile_tip_error(tilt):
    rows = budget.insertion_budget(**measured_inputs(settled=budget.Sourced(tilt, "given")))
    settled = [r for r in rows if r["case"] == "no tactile, settled"]
    first = settled[0]
    assert first["tilt_deg"] == tilt and first["source"] == "given"
    assert first["tip_error_mm"] == pytest.approx(1e3 * L * np.sin(np.radians(tilt)), rel=1e-12)
    worst = budget.budget_totals(rows)["no tactile, settled"]
    tip = L * np.sin(np.radians(tilt)) + INSERTION.positioning_error
    assert worst["tip_error_mm"] == pytest.approx(tip * 1e3, rel=1e-12)
    assert worst["chamfer"] == ("passes" if tip <= 0.505e-3 else "fails")


def test_given_touch_and_hold_errors_enter_the_tactile_cases():
    cases = budget.default_cases(**measured_inputs())
    for rate, hold in HOLD.items():
        case = cases[f"tactile {rate:g} Hz"]
        assert case.localisation_tilt_deg == TOUCH.bound_deg
        assert case.tracking_tilt_deg == hold
        assert (
            case.sources["tracking_tilt_deg"]
            == f"tactstiff.simulation.tracking_error_deg({rate:g})"
        )
        assert case.sources["localisation_tilt_deg"] == "test touch"
    rss = budget.budget_totals(budget.insertion_budget(cases), "rss")["tactile 25 Hz"]
    tilt = np.hypot(TOUCH.bound_deg, HOLD[25.0])
    assert rss["tilt_deg"] == pytest.approx(tilt, rel=1e-12)
    tip = np.hypot(L * np.sin(np.radians(tilt)), INSERTION.positioning_error)
    assert rss["tip_error_mm"] == pytest.approx(tip * 1e3, rel=1e-12)


def test_budget_totals_add_the_rows():
    cases = {"x": budget.ErrorContributions(0.1, 0.2, 0.3, 0.05e-3)}
    rows = budget.insertion_budget(cases)
    worst = budget.budget_totals(rows, "worst")["x"]
    rss = budget.budget_totals(rows, "rss")["x"]
    assert worst["tilt_deg"] == pytest.approx(0.6, rel=1e-12)
    assert rss["tilt_deg"] == pytest.approx(np.sqrt(0.01 + 0.04 + 0.09), rel=1e-12)
    tip = 1e3 * L * np.sin(np.radians(0.6)) + 0.05
    assert worst["tip_error_mm"] == pytest.approx(tip, rel=1e-12)
    assert worst["margin_mm"] == pytest.approx(0.505 - tip, rel=1e-9)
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


def test_settled_tilt_is_the_late_persistent_error():
    act = np.array([0.0, 9.0, 1.0, 2.0, 3.0, 2.5])
    calc = np.array([0.0, 0.0, 0.5, 0.0, 1.0, 2.0])
    s = budget.settled_tilt(actual_deg=act, calculated_deg=calc)
    assert s.value == 2.0  # the 9 deg of the first half is ignored
    # a run: trial 0, every 5th sample (the Figure 5 table's 100 Hz rows)
    rng = np.random.default_rng(1)
    a, c = rng.normal(size=(2, 101, 3))
    run = SimpleNamespace(actual_deg=a, calculated_deg=c)
    expected = budget.settled_tilt(actual_deg=a[::5, 0], calculated_deg=c[::5, 0]).value
    assert budget.settled_tilt(run).value == expected
    with pytest.raises(ValueError, match="both"):
        budget.settled_tilt(actual_deg=act)
    with pytest.raises(ValueError, match="equally long"):
        budget.settled_tilt(actual_deg=act, calculated_deg=calc[:-1])


def test_touch_error_from_a_given_localisation_error():
    t = budget.touch_tilt_error(0.2e-3)
    assert t.rms_deg == pytest.approx(np.degrees(0.2 / 13.3) / np.sqrt(2), rel=1e-12)
    assert t.bound_deg == pytest.approx(INSERTION.coverage * t.rms_deg, rel=1e-12)
    assert t.samples_deg is None


def test_touch_error_from_a_measured_orientation_error():
    errors = np.array([0.1, np.nan, -0.4, 0.2])
    measured = OrientationError(0.3, 0.4, -0.03, 0.75, errors)
    t = budget.touch_tilt_error(measured=measured)
    assert (t.rms_deg, t.bound_deg) == (0.3, 0.4)
    np.testing.assert_array_equal(t.samples_deg, [0.1, -0.4, 0.2])
    assert t.source == budget.MEASURED_TOUCH_SOURCE


def test_tracking_error_given():
    s = budget.tracking_tilt_error(200.0, 0.125)
    assert s == budget.Sourced(0.125, "tactstiff.simulation.tracking_error_deg(200)")
    with pytest.raises(ValueError, match="hold_error_deg"):
        budget.tracking_tilt_error(25.0, -1.0)


def test_paper_finger_friction_is_the_simulation_default():
    from tactstiff.simulation import default_mu

    mu = budget.paper_finger_friction()
    assert mu == pytest.approx(0.453, abs=5e-4)
    assert mu == default_mu()
    assert (
        budget.paper_finger_friction(
            handle_width=SIMULATION.handle_width, tip_radius=SIMULATION.tip_radius
        )
        == default_mu()
    )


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
    r = budget.success_rate(
        0.453,
        tactile=True,
        trials=100_000,
        seed=5,
        setup=setup,
        touch_error_deg=sigma,
        tracking_error_deg=0.0,
    )
    allowance = insertion.chamfer_allowance(PEG.chamfer, D_PEG, CLEAR)
    a = np.degrees(np.arcsin(allowance / setup.lever_arm))
    p = erf(a / (sigma * np.sqrt(2)))
    assert r.low <= p <= r.high


@pytest.mark.parametrize(("error_deg", "expected"), [(0.1, 1.0), (3.0, 0.0)])
def test_monte_carlo_resamples_the_given_touch_samples(error_deg, expected):
    """Every grasp inside the array is sensed with the given error: 0.1 deg always passes,
    3 deg (beyond theta_m = 2.27 deg) never; the same through an OrientationError."""
    mu = [0.1, 0.453]  # tilts within +-10 deg: always on the array
    touch = budget.TouchError(1.0, 1.0, np.array([error_deg, -error_deg]), "test")
    r = budget.success_rate(
        mu, tactile=True, trials=5000, seed=1, touch=touch, tracking_error_deg=0.0
    )
    np.testing.assert_array_equal(r.probability, expected)
    measured = OrientationError(1.0, 1.0, 0.0, 1.0, np.array([error_deg, np.nan, -error_deg]))
    r2 = budget.success_rate(
        mu, tactile=True, trials=5000, seed=1, touch=measured, tracking_error_deg=0.0
    )
    np.testing.assert_array_equal(r2.successes, r.successes)


def test_monte_carlo_is_seeded():
    a = budget.success_rate([0.2, 0.5], trials=1000, seed=9)
    b = budget.success_rate([0.2, 0.5], trials=1000, seed=9)
    np.testing.assert_array_equal(a.successes, b.successes)
