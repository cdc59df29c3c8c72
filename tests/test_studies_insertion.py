"""Sec. 5.2 studies: the budget table, tip error and success rate against independent sums."""

from dataclasses import asdict
from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from tactstiff import budget, friction, simulation
from tactstiff.params import FINGERTIP, INSERTION, PEG
from tactstiff.studies import insertion as studies
from tactstiff.studies.simulation import grasp_no_tactile
from tactstiff.tactile import OrientationError

TOUCH = OrientationError(0.2, 0.55, 0.01, 0.9, np.array([0.1, -0.3, np.nan, 0.2, 0.05]))
HOLD = {25.0: 0.07, 200.0: 0.14}


@pytest.fixture(scope="module")
def fig5():
    return grasp_no_tactile(simulation.paper_runs())  # cached run


@pytest.fixture(scope="module")
def table(fig5):
    return studies.insertion_budget(fig5, TOUCH, HOLD)


def test_budget_settled_tilt_from_the_figure5_table(fig5, table):
    cols = fig5.columns()
    err = np.abs(cols["actual_deg"] - cols["calculated_deg"])
    assert table.settled.value == np.max(err[err.size // 2 :])
    # the run itself gives the same number (trial 0, every 5th sample)
    run = simulation.paper_runs()
    assert studies.insertion_budget(run, TOUCH, HOLD).settled.value == table.settled.value
    row = table.totals()["no tactile, settled"]
    assert row["tilt_deg"] == table.settled.value


def test_budget_uses_the_given_touch_and_hold(table):
    assert table.hold == HOLD
    assert table.touch.bound_deg == 0.55 and table.touch.rms_deg == 0.2
    np.testing.assert_array_equal(table.touch.samples_deg, [0.1, -0.3, 0.2, 0.05])
    for rate, hold in HOLD.items():
        case = table.cases[f"tactile {rate:g} Hz"]
        assert (case.localisation_tilt_deg, case.tracking_tilt_deg) == (0.55, hold)
    worst = table.totals("worst")["tactile 25 Hz"]
    assert worst["tilt_deg"] == pytest.approx(0.55 + 0.07, rel=1e-12)


def test_budget_table_files(table):
    cols = table.columns()
    assert tuple(cols) == budget.BUDGET_COLUMNS
    assert len(cols["case"]) == 4 * 6  # four cases: four contributions and two totals each
    assert table.markdown() == budget.budget_markdown(table.rows)
    assert table.markdown().count("\n") == len(table.rows) + 2
    assert table.parameters == {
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
    act = np.zeros((20, 3))
    act[10:, 0] = 2.5
    run = SimpleNamespace(actual_deg=act, calculated_deg=np.zeros((20, 3)))
    assert studies.insertion_budget(run, TOUCH, HOLD).settled.value == 2.5


@pytest.fixture(scope="module")
def tip(table):
    return studies.tip_error(table)


def test_tip_error_curve_is_l_sin_theta(tip, table):
    cols = tip.columns()
    expected = 1e3 * INSERTION.lever_arm * np.sin(np.radians(cols["tilt_deg"]))
    np.testing.assert_allclose(cols["tip_error_mm"], expected, rtol=1e-12)
    assert cols["tilt_deg"][0] == pytest.approx(0.02) and cols["tilt_deg"][-1] == pytest.approx(30)
    assert tip.allowance_m == pytest.approx(PEG.chamfer + PEG.clearance / 2, rel=1e-12)
    assert np.cos(np.radians(tip.theta_m_deg)) == pytest.approx(
        PEG.diameter / (PEG.diameter + PEG.clearance), rel=1e-12
    )
    assert tip.totals == table.totals("worst")
    assert tip.parameters["lever_arm_m"] == INSERTION.lever_arm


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
        assert inside.mean() >= 0.9  # a 95 % band
        low, high = budget.wilson_interval(mc.successes, success.trials, confidence=0.9999)
        assert np.all((low <= exact) & (exact <= high + 1e-12))


def test_success_tactile_cases_resample_the_given_touch_error(success):
    # tactile beats no tactile at the paper's friction (index of mu nearest mu_paper)
    i = np.argmin(np.abs(success.mu - success.mu_paper))
    no, t25, t200 = (r.probability[i] for r in success.by_mu)
    assert t25 > 0.99 and t200 > 0.99 and no < 0.2
    # all-zero touch and hold errors: every sensed grasp passes
    perfect = OrientationError(0.0, 0.0, 0.0, 1.0, np.zeros(3))
    r = studies.insertion_success(trials=2000, touch=perfect, hold={25.0: 0.0, 200.0: 0.0})
    xi_max = friction.limiting_orientation(success.mu, PEG.handle_width, FINGERTIP.contact_radius)
    on_array = xi_max <= budget.array_half_range_deg()  # every grasp is sensed
    assert on_array.sum() > 20
    np.testing.assert_array_equal(r.by_mu[1].probability[on_array], 1.0)


def test_success_columns_and_parameters(success):
    cols = success.columns()
    n = 3 * (success.mu.size + success.d_over_rf.size)
    assert list(cols) == ["sweep", "x", "case", "probability", "low", "high"]
    assert all(len(c) == n for c in cols.values())
    assert cols["sweep"][0] == "mu" and cols["sweep"][-1] == "d_over_rf"
    assert cols["case"][: success.mu.size] == ["no tactile"] * success.mu.size
    assert success.cases == ("no tactile", "tactile 25 Hz", "tactile 200 Hz")
    assert success.parameters["seeds"] == [0, 1, 2] and success.parameters["trials"] == 20_000
    assert success.mu_paper == budget.paper_finger_friction()
    assert success.floor == 0.5 / 20_000


# --- plots: one light test each -------------------------------------------------------------


def test_plot_tip_error(tip):
    fig = tip.plot()
    assert isinstance(fig, Figure)
    (ax,) = fig.axes
    assert ax.get_title().startswith("Sec. 5.2")
    assert ax.get_xlabel() and ax.get_ylabel()
    plt.close(fig)


def test_plot_insertion_success(success):
    fig = success.plot()
    assert isinstance(fig, Figure)
    left, right = fig.axes
    assert fig.get_suptitle().startswith("Sec. 5.2")
    assert left.get_xlabel() and left.get_ylabel() and right.get_xlabel()
    plt.close(fig)
    fig, axes = plt.subplots(1, 2)
    assert success.plot(axes) is fig
    plt.close(fig)
