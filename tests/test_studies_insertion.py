"""Sec. 5.2 studies: the budget table, tip error and success rate against independent sums."""

from dataclasses import asdict
from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure
from scipy.stats import binomtest

from tactstiff import budget, friction, simulation
from tactstiff.params import FINGERTIP, INSERTION, PEG
from tactstiff.simulation import HoldError
from tactstiff.studies import insertion as studies
from tactstiff.studies.simulation import grasp_no_tactile
from tactstiff.tactile import OrientationError


def hold(rate, bias, jitter, cause="test cause"):
    n = 32
    return HoldError(
        rate, bias, (bias - 0.01, bias + 0.01), jitter, (0.9 * jitter, 1.1 * jitter),
        np.full(n, bias), np.full(n, jitter), np.arange(n), cause,
    )  # fmt: skip


RNG = np.random.default_rng(11)
TOUCH = OrientationError(0.15, 0.5, 0.0, 0.999, np.append(RNG.normal(0.0, 0.15, 999), np.nan))
HOLD = {25.0: hold(25.0, -0.07, 0.02), 200.0: hold(200.0, -0.14, 0.01)}
K = INSERTION.coverage


@pytest.fixture(scope="module")
def fig5():
    return grasp_no_tactile(simulation.paper_runs())  # cached run


@pytest.fixture(scope="module")
def table(fig5):
    return studies.insertion_budget(fig5, TOUCH, HOLD)


def test_budget_settled_tilt_is_the_figure5_error_over_the_final_hold(fig5, table):
    hold_ = fig5.time_s >= fig5.time_s[-1] - simulation.FINAL_HOLD
    expected = np.mean((fig5.actual_deg - fig5.desired_deg)[hold_])
    assert table.settled.value == pytest.approx(expected, rel=1e-12)
    # the run itself gives the same number (trial 0)
    run = simulation.paper_runs()
    assert studies.insertion_budget(run, TOUCH, HOLD).settled.value == table.settled.value
    row = table.totals()["no tactile, settled"]
    assert row["tilt_deg"] == pytest.approx(abs(table.settled.value), rel=1e-12)
    assert row["chamfer"] == "fails"


def test_budget_uses_the_given_touch_and_hold(table):
    assert table.hold == HOLD
    finite = TOUCH.errors_deg[np.isfinite(TOUCH.errors_deg)]
    np.testing.assert_array_equal(table.touch.samples_deg, finite)
    bound = np.percentile(np.abs(finite), budget.coverage_percentile())
    assert table.touch.bound_deg == pytest.approx(bound, rel=1e-12) and table.touch.rms_deg == 0.15
    for rate, h in HOLD.items():
        case = table.cases[f"tactile {rate:g} Hz"]
        assert case.localisation_tilt_deg == table.touch.bound_deg
        assert (case.hold_bias_deg, case.hold_jitter_deg) == (h.bias_deg, h.jitter_deg)
    worst = table.totals("worst")["tactile 25 Hz"]
    assert worst["tilt_deg"] == pytest.approx(bound + 0.07 + K * 0.02, rel=1e-12)
    assert table.parameters["hold"]["25"]["bias_deg"] == -0.07
    assert table.parameters["touch"]["percentile"] == pytest.approx(99.73, abs=1e-3)


def test_budget_table_files(table):
    cols = table.columns()
    assert tuple(cols) == (*budget.BUDGET_COLUMNS, "p_crosses", "p_jams", "p_inserted")
    assert len(cols["case"]) == 4 * 7  # four cases: five contributions and two totals each
    # the three outcomes on each case's RSS total: inserted + jammed = crossed
    for i, row in enumerate(table.rows):
        if row["contribution"] == "total (rss)":
            crosses, jams, inserted = (cols[k][i] for k in ("p_crosses", "p_jams", "p_inserted"))
            assert inserted + jams == pytest.approx(crosses, abs=1e-12)
        else:
            assert cols["p_inserted"][i] == ""
    assert table.markdown() == budget.budget_markdown(table.rows)
    assert table.markdown().count("\n") == len(table.rows) + 2
    assert {k: table.parameters[k] for k in ("peg", "setup", "units", "conditions")} == {
        "peg": asdict(PEG),
        "setup": asdict(INSERTION),
        "units": "mm, deg",
        "conditions": "Sec. 5.2; Whitney (1982)",
    }
    assert table.stem == "insertion_budget"
    assert not hasattr(table, "plot")  # a table: csv + json + md, no figure
    assert set(table.totals("rss")) == set(table.cases)
    with pytest.raises(ValueError, match="mode must be one of"):
        table.totals("max")


def test_budget_accepts_a_run_like_object():
    t = np.linspace(0.0, 2.0, 21)
    act = np.zeros((21, 3))
    act[15:, 0] = 2.5
    z = np.zeros((21, 3))
    run = SimpleNamespace(time_s=t, actual_deg=act, desired_deg=z, calculated_deg=z)
    assert studies.insertion_budget(run, TOUCH, HOLD).settled.value == pytest.approx(2.5)


@pytest.fixture(scope="module")
def tip(table):
    return studies.tip_error(table, trials=20_000)


def test_tip_error_curve_is_l_sin_theta(tip, table):
    cols = tip.columns()
    expected = 1e3 * INSERTION.lever_arm * np.sin(np.radians(cols["tilt_deg"]))
    np.testing.assert_allclose(cols["tip_error_mm"], expected, rtol=1e-12)
    assert cols["tilt_deg"][0] == pytest.approx(0.02) and cols["tilt_deg"][-1] == pytest.approx(30)
    assert tip.allowance_m == pytest.approx(PEG.chamfer + PEG.clearance / 2, rel=1e-12)
    assert np.cos(np.radians(tip.theta_m_deg)) == pytest.approx(
        PEG.diameter / (PEG.diameter + PEG.clearance), rel=1e-12
    )
    assert tip.totals == table.totals("worst") and tip.totals_rss == table.totals("rss")
    assert tip.parameters["lever_arm_m"] == INSERTION.lever_arm


def test_tip_error_verdicts_from_the_monte_carlo(tip, table):
    mu = budget.paper_finger_friction()
    assert set(tip.monte_carlo) == set(table.cases) == set(tip.verdicts)
    # the friction-limit case: the no-tactile closed form (positioning only shifts the window)
    exact = float(budget.no_tactile_success_exact(mu, setup=budget.without_positioning_error()))
    p = tip.monte_carlo["no tactile, friction limit"][0]
    lo999, hi999 = budget.wilson_interval(round(p * tip.trials), tip.trials, confidence=0.999)
    assert lo999 <= exact <= hi999
    # the settled tilt is fixed and beyond theta_m: it never enters
    assert abs(table.settled.value) > tip.theta_m_deg
    assert tip.monte_carlo["no tactile, settled"][0] == 0.0
    # the tactile cases are the success rate at the budget's own inputs (seed 1)
    for rate in HOLD:
        r = budget.success_rate(
            mu,
            tactile=True,
            scan_rate=rate,
            trials=tip.trials,
            seed=1,
            touch=table.touch,
            hold=HOLD[rate],
        )
        assert tip.monte_carlo[f"tactile {rate:g} Hz"] == (
            float(r.probability),
            float(r.low),
            float(r.high),
        )
    for case, (_, low, _) in tip.monte_carlo.items():
        assert tip.verdicts[case] == ("inserts" if low >= studies.SUCCESS_LEVEL else "fails")
    assert tip.verdicts["no tactile, friction limit"] == "fails"
    # touch crosses the chamfer; jamming (the wedging rule) is what fails the tactile cases
    out = tip.parameters["outcomes"]["tactile 25 Hz"]
    assert out["p_crosses"] > 0.99 and out["p_crosses"] == pytest.approx(
        out["p_inserted"] + out["p_jams"], abs=1e-12
    )


@pytest.fixture(scope="module")
def success():
    return studies.insertion_success(trials=20_000, touch=TOUCH, hold=HOLD)


def test_success_no_tactile_closed_form_inside_the_wilson_band(success):
    """A symmetric uniform positioning error shifts the tip's window without changing its
    length, so the closed form (no positioning error) holds to sampling error."""
    for rates, exact in (
        (success.by_mu, success.exact_by_mu),
        (success.by_d_over_rf, success.exact_by_d_over_rf),
    ):
        mc = rates[0]
        inside = (mc.low <= exact) & (exact <= mc.high + 1e-12)
        # a 95 % band: not implausibly few points inside
        assert binomtest(int(inside.sum()), inside.size, 0.95, alternative="less").pvalue > 1e-3
        low, high = budget.wilson_interval(mc.successes, success.trials, confidence=0.9999)
        assert np.all((low <= exact) & (exact <= high + 1e-12))


def test_success_tactile_cases_and_the_array_edge(success):
    # tactile beats no tactile at the paper's friction (index of mu nearest mu_paper)
    i = np.argmin(np.abs(success.mu - success.mu_paper))
    no, t25, t200 = (r.probability[i] for r in success.by_mu)
    # P(inserted) counts jamming: touch crosses the chamfer almost always, then about a
    # quarter of the grasps are tilted above the wedging tilt
    assert t25 > 10 * no and t200 > 10 * no and no < 0.2
    assert success.by_mu[1].p_crosses[i] > 0.99 and success.by_mu[2].p_crosses[i] > 0.99
    for r in success.by_mu:
        np.testing.assert_array_equal(r.successes + r.jammed, r.crossed)
    # beyond the edge friction the tactile grasps not sensed follow the closed form
    beyond = success.mu > success.mu_edge
    assert beyond.sum() >= 3 and np.all(success.not_sensed_exact_by_mu[~beyond] == 0)
    for r in success.by_mu[1:]:
        np.testing.assert_array_equal(r.not_sensed[~beyond], 0)
        low, high = budget.wilson_interval(r.not_sensed, r.trials, confidence=0.9999)
        exact = success.not_sensed_exact_by_mu
        assert np.all((low <= exact + 1e-12) & (exact <= high + 1e-12))
    assert np.all(success.by_mu[0].not_sensed == 0)
    assert success.mu_edge == pytest.approx(
        friction.friction_for_orientation(
            success.half_range_deg, PEG.handle_width, FINGERTIP.contact_radius
        )
    )
    # all-zero touch and hold errors: every sensed grasp passes
    perfect = OrientationError(0.0, 0.0, 0.0, 1.0, np.zeros(3))
    zero = {r: hold(r, 0.0, 0.0) for r in (25.0, 200.0)}
    r = studies.insertion_success(trials=2000, touch=perfect, hold=zero)
    np.testing.assert_array_equal(r.by_mu[1].successes + r.by_mu[1].not_sensed, 2000)


def test_success_causes_explain_the_rate_dependence(success):
    for rate, h in HOLD.items():
        fc = success.causes[f"tactile {rate:g} Hz"]
        assert (fc.mu, fc.scan_rate_hz, fc.bias_deg) == (success.mu_paper, rate, h.bias_deg)
        assert fc.probability.sum() == pytest.approx(fc.failure, rel=1e-12)
    c25, c200 = success.causes["tactile 25 Hz"], success.causes["tactile 200 Hz"]
    # same touch errors at both rates: the touch-tail share is identical
    assert c25.probability[1] == c200.probability[1]
    # the larger bias at 200 Hz brings the larger bias share
    assert c200.probability[2] > c25.probability[2]


def test_success_columns_and_parameters(success):
    cols = success.columns()
    n = 3 * (success.mu.size + success.d_over_rf.size)
    assert list(cols) == [
        "sweep",
        "x",
        "case",
        "probability",
        "low",
        "high",
        "p_crosses",
        "p_jams",
        "failed",
        "not_sensed",
    ]
    assert all(len(c) == n for c in cols.values())
    total = np.array(cols["probability"]) + np.array(cols["failed"]) + np.array(cols["not_sensed"])
    np.testing.assert_allclose(total, 1.0, rtol=1e-12)
    assert cols["sweep"][0] == "mu" and cols["sweep"][-1] == "d_over_rf"
    assert cols["case"][: success.mu.size] == ["no tactile"] * success.mu.size
    assert success.cases == ("no tactile", "tactile 25 Hz", "tactile 200 Hz")
    assert success.parameters["seeds"] == [0, 1, 1] and success.parameters["trials"] == 20_000
    assert success.mu_paper == budget.paper_finger_friction()
    assert success.floor == 0.5 / 20_000


# --- plots: one light test each -------------------------------------------------------------


def test_plot_tip_error(tip):
    fig = tip.plot()
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    assert ax.get_title().startswith("Sec. 5.2")
    assert ax.get_xlabel() and ax.get_ylabel()
    texts = [t.get_text() for leg in ax.findobj(plt.matplotlib.legend.Legend) for t in leg.texts]
    for case, verdict in tip.verdicts.items():
        assert any(t.startswith(f"{case}: {verdict.upper()}") for t in texts)
    plt.close(fig)


def test_plot_insertion_success(success):
    fig = success.plot()
    assert isinstance(fig, Figure)
    left, middle, causes = fig.axes
    assert fig.get_suptitle().startswith("Sec. 5.2")
    assert left.get_xlabel() and left.get_ylabel() and middle.get_xlabel()
    assert causes.get_ylabel() and "cause" in causes.get_title()
    plt.close(fig)
    fig, axes = plt.subplots(1, 3)
    assert success.plot(axes) is fig
    plt.close(fig)
