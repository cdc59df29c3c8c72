"""Sec. 5.1 studies: Figures 5 and 6 against the simulation itself."""

from dataclasses import asdict

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from tactstiff import simulation
from tactstiff.params import SIMULATION
from tactstiff.studies import simulation as studies


@pytest.fixture(scope="module")
def run():
    return simulation.paper_runs()  # cached: the same batch for every test


@pytest.fixture(scope="module")
def fig5(run):
    return studies.grasp_no_tactile(run)


@pytest.fixture(scope="module")
def fig6(run):
    return studies.grasp_tactile(run)


def test_fig5_table_is_the_run_decimated(run, fig5):
    cols = fig5.columns()
    assert list(cols) == [
        "time_s",
        "desired_deg",
        "calculated_deg",
        "actual_deg",
        "grasp_force_n",
        "cone_use",
        "contact1_x_mm",
        "contact1_y_mm",
        "contact2_x_mm",
        "contact2_y_mm",
        "actual_deg_4x_gain",
        "calculated_deg_4x_gain",
        "kinematic_error_deg",
        "offset_deg",
        "offset_closed_form_deg",
        "offset_deg_4x_gain",
        "offset_closed_form_deg_4x_gain",
    ]
    np.testing.assert_array_equal(cols["time_s"], run.time_s[::5])
    for name in ("desired_deg", "calculated_deg", "actual_deg", "grasp_force_n"):
        np.testing.assert_array_equal(cols[name], getattr(run, name)[::5, 0])
    np.testing.assert_array_equal(cols["actual_deg_4x_gain"], run.actual_deg[::5, 1])
    np.testing.assert_array_equal(
        cols["kinematic_error_deg"], (run.actual_deg - run.calculated_deg)[::5, 0]
    )
    np.testing.assert_array_equal(cols["contact2_y_mm"], run.contact_point_m[::5, 1, 1, 0] * 1e3)
    np.testing.assert_array_equal(cols["contact1_x_mm"], run.contact_point_m[::5, 0, 0, 0] * 1e3)
    margin = simulation.friction_margin(run)
    np.testing.assert_array_equal(cols["cone_use"], 1 - margin.margin[::5, 0])
    assert np.diff(cols["time_s"][:3]) == pytest.approx([0.01, 0.01])  # 100 Hz
    assert fig5.k_theta_4x_gain == pytest.approx(4 * SIMULATION.k_theta)


def test_fig5_events_and_summary(run, fig5):
    assert list(fig5.events) == ["(1)", "(2)", "(3)"]
    ph = simulation.phase_times(run.t_grasp_s[0])
    for label, t in (("(2)", ph.lift_end), ("(3)", ph.end - 0.25)):
        te, ye = fig5.events[label]
        assert te == pytest.approx(t, abs=1e-12)
        assert ye == run.actual_deg[run.at(t), 0]
    tipped = run.time_s[np.flatnonzero(np.abs(run.actual_deg[:, 0]) > 0.5)[0]]
    assert fig5.events["(1)"][0] == pytest.approx(tipped + 0.2, abs=1e-12)
    assert fig5.summary == simulation.summarize(run, 0)
    assert fig5.summary_4x_gain == simulation.summarize(run, 1)


def test_fig5_shows_what_the_paper_says(fig5):
    s = fig5.summary
    # the squeeze, before the lift: about the paper's 6.5 deg
    assert 5.8 <= s.settled_tilt_deg <= 7.5
    # the error persists: still there at the end (>= 70 % of its value after the lift)
    assert s.persistent_error_deg >= 0.7 * s.lifted_error_deg > 1.0
    assert fig5.summary_4x_gain.persistent_error_deg >= 0.7 * s.persistent_error_deg
    # the calculated offset is the closed form, at 1x and at 4x the gain (within 10 %)
    r1, r4 = fig5.offset_ratio
    assert r1 == pytest.approx(1.0, abs=0.10) and r4 == pytest.approx(1.0, abs=0.10)
    # the carried peg's contacts stick (the lift's weight transfer slides them once)
    assert fig5.min_friction_margin > 0 and fig5.min_friction_margin_4x_gain > 0
    assert fig5.lift_friction_margin < 1e-9
    summary = fig5.parameters["summary"]
    assert summary["offset_ratio_sim_to_closed_form"] == r1
    assert summary["settled_tilt_deg"] == s.settled_tilt_deg
    assert summary["noise"].startswith("none")


def test_fig5_budget_statistics(run, fig5):
    err = np.abs(run.actual_deg[::5, 0] - run.calculated_deg[::5, 0])
    assert fig5.budget_window_max_error_deg == np.max(err[err.size // 2 :])
    hold = simulation.final_hold(run, 0)
    assert fig5.final_hold_error_deg == pytest.approx(
        np.mean(run.actual_deg[hold, 0] - run.desired_deg[hold, 0]), rel=1e-12
    )


def test_fig6_is_the_tactile_replicates(run, fig6):
    cols = fig6.columns()
    assert "actual_deg_4x_gain" not in cols
    assert list(cols)[-3:] == ["error_mean_deg", "error_p2_5_deg", "error_p97_5_deg"]
    np.testing.assert_array_equal(cols["actual_deg"], run.actual_deg[::5, 2])
    np.testing.assert_array_equal(cols["calculated_deg"], run.calculated_deg[::5, 2])
    assert fig6.k_theta == run.trials.k_theta[2] == SIMULATION.k_theta_tactile
    assert list(fig6.events) == ["(1,2)", "(3)"]
    t3 = run.t_grasp_s[2] + SIMULATION.settle_time + 0.5
    assert fig6.events["(3)"][0] == pytest.approx(t3, abs=1e-12)
    assert fig6.summary == simulation.summarize(run, 2)
    idx = simulation.paper_replicates(25.0)
    assert fig6.seeds.tolist() == run.trials.seed[idx].tolist()
    err = run.actual_deg[:, idx] - run.desired_deg[:, idx]
    np.testing.assert_allclose(fig6.error_mean_deg, err.mean(axis=1), rtol=1e-12)
    assert np.all(fig6.error_low_deg <= fig6.error_high_deg)


def test_fig6_end_error_over_seeds(run, fig6):
    # |actual - desired| at the end <= 0.5 deg: mean over >= 32 seeds with its interval
    assert fig6.end_error_deg.size >= 32
    low, high = fig6.end_error_ci_deg
    assert low < fig6.end_error_mean_deg < high <= 0.5
    idx = simulation.paper_replicates(25.0)
    hold = simulation.final_hold(run, idx[5])
    by_hand = np.mean(np.abs(run.actual_deg[hold, idx[5]] - run.desired_deg[hold, idx[5]]))
    assert fig6.end_error_deg[5] == pytest.approx(by_hand, rel=1e-12)
    # the signed end error is the hold error's bias
    h = simulation.hold_error(25.0)
    np.testing.assert_allclose(fig6.end_bias_deg, h.per_trial_bias_deg, rtol=1e-12)
    summary = fig6.parameters["summary"]
    assert summary["end_error_deg"] == fig6.end_error_deg.tolist()
    assert summary["end_error_ci_deg"] == list(fig6.end_error_ci_deg)
    assert fig6.min_friction_margin_all > 0


def test_hold_errors_are_the_simulation_hold_errors():
    from tactstiff.studies.insertion import hold_errors

    holds = hold_errors()
    assert list(holds) == [25.0, 200.0]
    for rate, h in holds.items():
        assert h is simulation.hold_error(rate)


def test_sidecar_records_the_model_and_trials(run, fig5, fig6):
    for result in (fig5, fig6):
        p = result.parameters
        assert p["model"] == asdict(SIMULATION)
        assert p["model"]["rotation_pause"] == SIMULATION.rotation_pause
    assert fig5.parameters["k_theta"] == run.trials.k_theta[:2].tolist()
    assert fig5.parameters["noise"] == [False, False]
    assert fig6.parameters["seed"] == fig6.seeds.tolist()
    assert fig5.stem == "fig5_grasp_no_tactile" and fig6.stem == "fig6_grasp_tactile"


def test_default_run_is_the_paper_run(fig5):
    again = studies.grasp_no_tactile()
    np.testing.assert_array_equal(again.actual_deg, fig5.actual_deg)


# --- plots: one light test each -------------------------------------------------------------


def test_plot_grasp_no_tactile(fig5):
    fig = fig5.plot()
    assert isinstance(fig, Figure)
    ax, axe, axo, axf, axu = fig.axes  # orientation, kinematic error, offset, force, cone use
    assert ax.get_title().startswith("Figure 5")
    assert ax.get_ylabel() and axe.get_ylabel() and axo.get_ylabel() and axu.get_ylabel()
    assert axf.get_xlabel() == "time (s)" and axf.get_ylabel()
    # desired, calculated, actual, and the 4x-gain calculated and actual
    assert len(ax.get_lines()) == 5
    labels = [t.get_text() for t in axo.get_legend().get_texts()]
    assert any(label.startswith("closed form") for label in labels)
    plt.close(fig)


def test_plot_grasp_tactile_into_given_axes(fig6):
    fig, axes = plt.subplots(3, 1)
    assert studies.GraspTactile.plot(fig6, axes) is fig
    assert axes[0].get_title().startswith("Figure 6")
    assert axes[0].get_ylabel() and axes[1].get_ylabel() and axes[2].get_xlabel()
    labels = [t.get_text() for t in axes[1].get_legend().get_texts()]
    assert any("95 % interval" in label for label in labels)
    with pytest.raises(ValueError, match="3 axes"):
        studies.GraspTactile.plot(fig6, axes[:2])
    plt.close(fig)


def test_fig6_labels_do_not_overlap(fig6):
    fig = fig6.plot()
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    boxes = [a.get_window_extent(renderer) for a in ax.texts if a.get_text().startswith("(")]
    boxes.append(ax.get_legend().get_window_extent(renderer))
    for i, a in enumerate(boxes):
        for b in boxes[i + 1 :]:
            assert not a.overlaps(b)
    plt.close(fig)
