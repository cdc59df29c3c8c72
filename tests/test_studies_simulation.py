"""Sec. 5.1-5.2 studies: Figures 5 and 6 and stiffness vs rate against the simulation itself."""

from dataclasses import asdict

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.figure import Figure

from tactstiff import simulation
from tactstiff.params import SIMULATION
from tactstiff.simulation import stability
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
        "contact1_x_mm",
        "contact1_y_mm",
        "contact2_x_mm",
        "contact2_y_mm",
        "actual_deg_4x_gain",
    ]
    np.testing.assert_array_equal(cols["time_s"], run.time_s[::5])
    for name in ("desired_deg", "calculated_deg", "actual_deg", "grasp_force_n"):
        np.testing.assert_array_equal(cols[name], getattr(run, name)[::5, 0])
    np.testing.assert_array_equal(cols["actual_deg_4x_gain"], run.actual_deg[::5, 1])
    np.testing.assert_array_equal(cols["contact2_y_mm"], run.contact_point_m[::5, 1, 1, 0] * 1e3)
    np.testing.assert_array_equal(cols["contact1_x_mm"], run.contact_point_m[::5, 0, 0, 0] * 1e3)
    assert np.diff(cols["time_s"][:3]) == pytest.approx([0.01, 0.01])  # 100 Hz
    assert fig5.k_theta_4x_gain == pytest.approx(4 * SIMULATION.k_theta)


def test_fig5_events_and_summary(run, fig5):
    assert list(fig5.events) == ["(1)", "(2)", "(3)"]
    t0 = run.t_grasp_s[0]
    t_lift = t0 + SIMULATION.settle_time + SIMULATION.lift_time
    t_rot = t_lift + SIMULATION.rotation_pause + SIMULATION.rotation_time / 2
    for label, t in (("(2)", t_lift), ("(3)", t_rot)):
        te, ye = fig5.events[label]
        assert te == pytest.approx(t, abs=1e-12)
        i = np.argmin(np.abs(run.time_s - t))
        assert ye == run.actual_deg[i, 0]
    tipped = run.time_s[np.flatnonzero(np.abs(run.actual_deg[:, 0]) > 0.5)[0]]
    assert fig5.events["(1)"][0] == pytest.approx(tipped + 0.2, abs=1e-12)
    assert fig5.summary == simulation.summarize(run, 0)
    # the paper's observation: the error persists (several degrees after the lift)
    assert abs(fig5.summary.persistent_error_deg) > 1.0


def test_fig6_is_the_tactile_trial(run, fig6):
    cols = fig6.columns()
    assert "actual_deg_4x_gain" not in cols
    np.testing.assert_array_equal(cols["actual_deg"], run.actual_deg[::5, 2])
    np.testing.assert_array_equal(cols["calculated_deg"], run.calculated_deg[::5, 2])
    assert fig6.k_theta == run.trials.k_theta[2] == SIMULATION.k_theta_tactile
    assert list(fig6.events) == ["(1,2)", "(3)"]
    t3 = run.t_grasp_s[2] + SIMULATION.settle_time + 0.5
    assert fig6.events["(3)"][0] == pytest.approx(t3, abs=1e-12)
    assert fig6.summary == simulation.summarize(run, 2)
    assert abs(fig6.summary.residual_error_deg) < abs(
        simulation.summarize(run, 0).residual_error_deg
    )


def test_sidecar_records_the_model_and_trials(run, fig5, fig6):
    for result in (fig5, fig6):
        p = result.parameters
        assert p["model"] == asdict(SIMULATION)
        assert p["model"]["rotation_pause"] == SIMULATION.rotation_pause
        assert p["k_theta"] == run.trials.k_theta.tolist()
        assert p["seed"] == [0, 1, 2]
    assert fig5.stem == "fig5_grasp_no_tactile" and fig6.stem == "fig6_grasp_tactile"


def test_default_run_is_the_paper_run(fig5):
    again = studies.grasp_no_tactile()
    np.testing.assert_array_equal(again.actual_deg, fig5.actual_deg)


# --- stiffness vs rate: the study's assembly, on small stand-in limits ----------------------


@pytest.fixture(scope="module")
def stiffness():
    """The study on stand-in simulated limits (the bisection is tested in test_simulation)."""
    fake = stability.StiffnessLimits(
        schemes=stability.SCHEMES,
        rates=np.array([25.0, 100.0]),
        k_max=np.array([[0.1, 0.5], [1.0, 2.0], [3.0, 4.0]]),
        bracket=np.array([[0.2, 0.6], [1.1, 2.1], [3.1, 4.1]]),
    )
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(stability, "paper_stiffness_limits", lambda: fake)
        return studies.stiffness_vs_rate()


def test_stiffness_vs_rate_columns_and_models(stiffness):
    cols = stiffness.columns()
    assert list(cols) == ["scheme", "rate_hz", "k_max_sim", "k_unstable_sim", "k_max_sampled_data"]
    assert cols["scheme"] == ["tactile_filtered"] * 2 + ["tactile_interpolated"] * 2 + ["model"] * 2
    assert cols["rate_hz"] == [25.0, 100.0] * 3
    assert cols["k_max_sim"] == [0.1, 0.5, 1.0, 2.0, 3.0, 4.0]
    assert cols["k_unstable_sim"][-1] == 4.1
    assert cols["k_max_sampled_data"][3] == stability.sampled_data_limit(
        "tactile_interpolated", 100.0
    )
    rates = np.array(studies.CURVE_RATES_HZ)
    np.testing.assert_array_equal(stiffness.curve_rates_hz, rates)
    inertia, damping = stability.axis_parameters()
    # (2 b / T) sin(pi / 6) = b * rate
    np.testing.assert_allclose(stiffness.damper_bound, damping * rates, rtol=1e-12)
    assert stiffness.curve_sampled_data[3] == stability.sampled_data_limit("tactile_filtered", 25.0)
    assert stiffness.servo_limit == stability.sampled_data_limit("model", 25.0)
    assert stiffness.labels[0].startswith("(a)") and stiffness.labels[2].startswith("(c)")
    assert stiffness.parameters["inertia_kg_m2"] == inertia
    assert stiffness.parameters["damping_n_m_s"] == damping
    assert "2 deg step" in stiffness.parameters["criterion"]


# --- plots: one light test each -------------------------------------------------------------


def test_plot_grasp_no_tactile(fig5):
    fig = fig5.plot()
    assert isinstance(fig, Figure)
    ax, axf = fig.axes
    assert ax.get_title().startswith("Figure 5")
    assert ax.get_ylabel() and axf.get_xlabel() == "time (s)" and axf.get_ylabel()
    assert len(ax.get_lines()) == 4  # desired, calculated, actual, actual with 4x stiffness
    plt.close(fig)


def test_plot_grasp_tactile_into_given_axes(fig6):
    fig, axes = plt.subplots(2, 1)
    assert studies.GraspTactile.plot(fig6, axes) is fig
    assert axes[0].get_title().startswith("Figure 6")
    assert axes[0].get_ylabel() and axes[1].get_xlabel()
    plt.close(fig)


def test_plot_stiffness_vs_rate(stiffness):
    fig = stiffness.plot()
    assert isinstance(fig, Figure)
    (ax,) = fig.axes
    assert ax.get_title().startswith("Sec. 5.2")
    assert ax.get_xlabel() and ax.get_ylabel() and ax.get_xscale() == "log"
    plt.close(fig)
