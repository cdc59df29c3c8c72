"""Sec. 5: the batched grasp simulation against the friction cone, rolling kinematics, the
sampled-data analysis and the paper's Sec. 5.1 numbers."""

from dataclasses import replace

import numpy as np
import pytest

from tactstiff import friction, simulation
from tactstiff.params import PAPER, SIMULATION
from tactstiff.simulation import physics, stability

FREE = replace(SIMULATION, gravity=0.0)  # Sec. 2 is a pure squeeze: no gravity


def limit_deg(mu, model=SIMULATION):
    return friction.limiting_orientation(mu, model.handle_width, model.tip_radius)


def test_grasp_inside_the_cone_holds_without_creep():
    # 8 deg with mu for a 10 deg limit: inside the cone; hold 5 s after the force has risen
    trials = simulation.make_trials("none", noise=False, model=FREE)
    run = simulation.squeeze(trials, 8.0, duration=5.5, rise_time=0.5, model=FREE)
    held = run.time_s >= 0.5
    drift = np.ptp(run.actual_deg[held, 0])
    assert drift < 0.05  # no creep: < 0.05 deg over 5 s
    # only the stick springs' elastic stretch under the 3 N squeeze moves it (< 0.25 deg)
    assert run.actual_deg[-1, 0] == pytest.approx(8.0, abs=0.25)


def test_grasp_outside_the_cone_slides_back_inside():
    # Coulomb friction without viscous loss: slips past the limit, at most as far below it as
    # it started above (energy: the driving torque is ~linear about the limit)
    mu = np.array([simulation.default_mu(FREE), 0.6])
    trials = simulation.make_trials(["none", "none"], mu=mu, noise=False, model=FREE)
    run = simulation.squeeze(trials, 14.0, duration=1.5, rise_time=0.05, model=FREE)
    final, lim = run.actual_deg[-1], limit_deg(mu)
    assert np.all(final <= lim + 0.05)
    assert np.all(final >= lim - (14.0 - lim) - 0.5)
    assert np.all(final < 14.0 - 0.5)


def test_slow_squeeze_settles_at_the_friction_limit():
    # quasi-static: sliding damping dominates the peg's inertia, so it creeps to the limit
    model = replace(FREE, sliding_damping=3.0)
    mu = np.array([simulation.default_mu(model), 0.6])
    trials = simulation.make_trials(["none", "none"], mu=mu, noise=False, model=model)
    run = simulation.squeeze(trials, 14.0, duration=3.5, rise_time=3.0, model=model)
    np.testing.assert_allclose(run.actual_deg[-1], limit_deg(mu, model), atol=0.2)


def _differential_motion(h_max, mu=5.0, duration=2.0):
    """Finger 1 up, finger 2 down by h (slow), squeeze 2 N, no gravity: pure rolling."""
    trials = simulation.make_trials("none", mu=mu, noise=False, model=FREE)
    s = simulation.grasped_state(trials, 0.0, FREE, squeeze=2.0)
    p = physics.model_vector(FREE)
    normal, cmd = np.zeros((2, 1)), np.zeros((2, 2, 1))
    y0 = s.tip[:, 1].copy()
    rolled, theta0 = 0.0, s.theta[0]
    for tick in range(int(duration * 500)):
        h = h_max * np.sin(np.pi / 2 * min(tick / 500, 1.0))
        cmd[0, 0], cmd[1, 0] = 2.0, -2.0
        cmd[:, 1] = 3000 * (y0 + np.array([[h], [-h]]) - s.tip[:, 1]) - 17 * s.tip_vel[:, 1]
        rolled += simulation.rolling_rate(s.tip, s.tip_vel, s.theta, FREE.handle_width)[0] / 500
        physics.advance_state(s, 4, cmd, trials.mu, p, normal)
    line = s.tip[1, :, 0] - s.tip[0, :, 0]
    return s.theta[0] - theta0, rolled, np.arctan2(line[1], line[0]), np.hypot(*line)


def test_rolling_kinematics_match_the_closed_form():
    # small motion: a flat face rolling on two translating circles turns D/d times faster
    # than the line between the tip centres (D their distance, d the width)
    dtheta, rolled, beta, span = _differential_motion(0.2e-3)
    assert dtheta / beta == pytest.approx(span / FREE.handle_width, rel=0.02)
    # large motion (about 20 deg): the rolling-rate model integrates to the true rotation
    dtheta, rolled, beta, _ = _differential_motion(4e-3)
    assert abs(np.degrees(dtheta)) > 15
    assert rolled == pytest.approx(dtheta, rel=0.03)


def test_batched_runs_equal_trials_run_one_by_one():
    trials = simulation.make_trials(
        ["none", "tactile_filtered", "tactile_interpolated"],
        k_theta=[0.3, 0.06, 0.3],
        seed=[3, 4, 5],
    )
    batch = simulation.simulate(trials, duration=2.0)
    for k in range(trials.n):
        alone = simulation.simulate(trials.take(k), duration=2.0)
        # equal to rounding: numpy's reductions order sums differently for other lengths
        np.testing.assert_allclose(alone.actual_deg[:, 0], batch.actual_deg[:, k], atol=1e-9)
        np.testing.assert_allclose(
            alone.calculated_deg[:, 0], batch.calculated_deg[:, k], atol=1e-9
        )


def test_phase_times_follow_the_desired_trajectory():
    # the desired orientation is vertical between the end of the lift and the rotation start,
    # and the pause is the model's rotation_pause
    for pause in (SIMULATION.rotation_pause, 0.6):
        model = replace(SIMULATION, rotation_pause=pause)
        ph = simulation.phase_times(0.0, model)
        assert ph.rotation_start - ph.lift_end == pytest.approx(pause)
        t = np.linspace(ph.lift_end, ph.rotation_end, 2001)
        _, theta = simulation.desired_trajectory(t, 0.1, model)
        held = t <= ph.rotation_start
        np.testing.assert_allclose(theta[held], 0.0, atol=1e-12)
        amplitude = np.radians(model.rotation_amplitude_deg)
        assert np.abs(theta[~held]).max() == pytest.approx(amplitude, rel=1e-3)
        # the scenario ends FINAL_HOLD after the rotation
        approach = (model.approach_gap + model.handle_width) / model.approach_speed
        assert simulation.scenario_duration(model) == simulation.phase_times(approach, model).end
        assert ph.end - ph.rotation_end == pytest.approx(simulation.FINAL_HOLD)


def test_perfect_contact_information_tracks_the_trajectory():
    trials = simulation.make_trials(simulation.Sensing.PERFECT, noise=False)
    run = simulation.simulate(trials)
    summary = simulation.summarize(run, 0)
    assert summary.tracking_rms_deg < 0.5
    assert abs(summary.residual_error_deg) < 0.2


@pytest.fixture(scope="module")
def paper():
    return simulation.paper_runs()


def test_paper_scenario_reproduces_sec_5_1(paper):
    none, gain4, touch = (simulation.summarize(paper, k) for k in range(3))
    # the scenario is set up to tip the peg to the paper's 14 deg before the grasp closes
    assert none.initial_tilt_deg == pytest.approx(PAPER.initial_tilt_deg, abs=1.0)
    # a grasp-force step: the squeeze leaves about the paper's 6.5 deg, inside Figure 2's 10
    assert 5.8 <= none.settled_tilt_deg <= 7.5
    assert none.settled_tilt_deg < PAPER.predicted_max_tilt_deg
    # the error the controller cannot see persists: still there at the end, at both gains
    assert 2.0 < none.lifted_error_deg < PAPER.predicted_max_tilt_deg
    assert none.persistence >= 0.7 and gain4.persistence >= 0.7
    assert gain4.persistent_error_deg > 0.7 * none.persistent_error_deg  # gain does not help
    assert abs(touch.residual_error_deg) < 0.5  # touch compensates the tilt
    assert abs(touch.persistent_error_deg) < 0.5


def test_summary_windows_read_the_run(paper):
    s = simulation.summarize(paper, 0)
    ph = simulation.phase_times(paper.t_grasp_s[0])
    hold = simulation.final_hold(paper, 0)
    assert paper.time_s[hold][-1] == pytest.approx(ph.end, abs=2e-3)
    assert np.ptp(paper.time_s[hold]) == pytest.approx(simulation.FINAL_HOLD, abs=2e-3)
    err = paper.actual_deg[:, 0] - paper.calculated_deg[:, 0]
    assert s.persistent_error_deg == pytest.approx(np.mean(err[hold]), rel=1e-12)
    i = paper.at(ph.rotation_start - 0.05)
    assert s.lifted_error_deg == err[i]
    assert s.persistence == pytest.approx(s.persistent_error_deg / s.lifted_error_deg)


# --- seeds, intervals and the hold error -----------------------------------------------------


def test_trial_seed_is_the_trials_identity():
    seed = simulation.trial_seed("tactile_filtered", 25.0, 0, 3)
    assert seed == simulation.trial_seed(simulation.Sensing.TACTILE_FILTERED, 25.0, 0, 3)
    assert 0 <= seed < 2**63
    others = {
        simulation.trial_seed("tactile_interpolated", 25.0, 0, 3),
        simulation.trial_seed("tactile_filtered", 200.0, 0, 3),
        simulation.trial_seed("tactile_filtered", 25.0, 1, 3),
        simulation.trial_seed("tactile_filtered", 25.0, 0, 4),
    }
    assert seed not in others and len(others) == 4
    for bad in ({"scheme": "telepathy"}, {"rate_hz": 0.0}, {"replicate": -1}, {"gain_index": 0.5}):
        args = {"scheme": "model", "rate_hz": 25.0, "gain_index": 0, "replicate": 0} | bad
        with pytest.raises(ValueError, match=next(iter(bad))):
            simulation.trial_seed(**args)


def test_paper_replicates_are_seeded_by_identity(paper):
    for rate in simulation.PAPER_RATES_HZ:
        idx = simulation.paper_replicates(rate)
        assert idx.size == simulation.PAPER_REPLICATES >= 32
        expected = [simulation.trial_seed("tactile_filtered", rate, 0, r) for r in range(idx.size)]
        assert paper.trials.seed[idx].tolist() == expected
        assert np.all(paper.trials.tactile_rate[idx] == rate) and paper.trials.noise[idx].all()
    assert not paper.trials.noise[:2].any()  # Figure 5 is noise-free
    with pytest.raises(ValueError, match="rate_hz"):
        simulation.paper_replicates(50.0)


def test_mean_ci_is_the_student_t_interval():
    from scipy import stats

    x = np.random.default_rng(4).normal(1.0, 0.3, 32)
    mean, (lo, hi) = simulation.mean_ci(x)
    ref = stats.t.interval(0.95, x.size - 1, loc=x.mean(), scale=stats.sem(x))
    assert mean == pytest.approx(x.mean()) and (lo, hi) == pytest.approx(ref, rel=1e-12)
    assert np.isnan(simulation.mean_ci([1.0])[1][0])


@pytest.mark.parametrize("rate", [25.0, 200.0])
def test_hold_error_is_a_static_bias_with_its_cause(paper, rate):
    h = simulation.hold_error(rate)
    idx = simulation.paper_replicates(rate)
    assert h.rate_hz == rate and h.per_trial_bias_deg.size == h.seeds.size == 32
    assert h.seeds.tolist() == paper.trials.seed[idx].tolist()  # the paper batch, no re-run
    # per trial, by hand over the final hold
    hold = simulation.final_hold(paper, idx[0])
    err = paper.actual_deg[hold, idx[0]] - paper.desired_deg[hold, idx[0]]
    assert h.per_trial_bias_deg[0] == pytest.approx(err.mean(), rel=1e-12)
    assert h.per_trial_jitter_deg[0] == pytest.approx(err.std(), rel=1e-9)
    assert h.bias_ci_deg[0] < h.bias_deg < h.bias_ci_deg[1]
    # static: the bias is many times the jitter and its interval excludes zero
    assert abs(h.bias_deg) > 3 * h.jitter_deg and (h.bias_ci_deg[1] < 0 or h.bias_ci_deg[0] > 0)
    # its cause: bias = the estimate's error + the controller's deflection, and the
    # deflection is the closed-form couple against k_theta (within 20 %: measured 16 % at
    # 25 Hz since the desired is latched after the squeeze, the couple's closed form taking
    # the latched tilt for the whole hold)
    assert h.bias_deg == pytest.approx(h.estimate_error_deg + h.deflection_deg, abs=1e-9)
    assert h.deflection_deg == pytest.approx(h.deflection_predicted_deg, rel=0.20)
    assert "indentation" in h.cause
    assert simulation.tracking_error_deg(rate) == pytest.approx(
        np.sqrt(np.mean(h.per_trial_bias_deg**2 + h.per_trial_jitter_deg**2))
    )


def test_hold_error_arguments():
    with pytest.raises(ValueError, match="replicates"):
        simulation.hold_error(25.0, replicates=1)
    with pytest.raises(ValueError, match="scan_rate"):
        simulation.hold_error(0.0)


def test_grasp_force_step_gives_the_papers_squeeze(paper):
    s = simulation.squeeze_sensitivity(
        rise_times_s=(SIMULATION.grasp_rise_time, 0.3), k_xy=(100.0,)
    )
    step, ramp = s.tilt_vs_rise_deg
    # the step is the model's own: the same tilt as the paper run (a separate simulation)
    assert step == pytest.approx(simulation.summarize(paper, 0).settled_tilt_deg, abs=1e-6)
    assert 5.8 <= step <= 7.5  # the paper's "about 6.5 degrees"
    # a slow ramp lets the peg creep towards the cone's edge instead
    assert step + 2.0 < ramp < PAPER.initial_tilt_deg
    # and a softer hand lets the squeeze roll it further
    assert s.tilt_vs_k_xy_deg[0] < step - 1.0


def test_analytic_limit_matches_damper_bound_at_25_hz():
    # with 40 ms frames the axis is damper dominated: roots and closed form agree to 10 %
    _, damping = stability.axis_parameters()
    roots = stability.sampled_data_limit("tactile_filtered", 25.0)
    bound = stability.damper_dominated_bound(damping, 1 / 25.0, 1)
    assert roots == pytest.approx(bound, rel=0.1)
    assert stability.spectral_radius(0.9 * roots, "tactile_filtered", 25.0) < 1
    assert stability.spectral_radius(1.1 * roots, "tactile_filtered", 25.0) > 1


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"sensing": "telepathy"}, "sensing"),
        ({"mu": -0.1}, "mu"),
        ({"k_theta": 0.0}, "k_theta"),
        ({"tactile_rate": 0.0}, "tactile_rate"),
        ({"offset": 1.0}, "offset"),
    ],
)
def test_invalid_trials_name_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=name):
        simulation.make_trials(**kwargs)


def test_invalid_run_arguments():
    trials = simulation.make_trials("none")
    with pytest.raises(ValueError, match="duration"):
        simulation.simulate(trials, duration=0.0)
    with pytest.raises(ValueError, match="dt"):
        simulation.simulate(trials, model=replace(SIMULATION, dt=0.3e-3))


def test_cli_stiffness_limit_and_simulate(capsys):
    from tactstiff.__main__ import main

    assert main(["stiffness-limit", "--rate", "25"]) == 0
    out = capsys.readouterr().out
    snapshot = stability.sampled_data_limit("tactile_filtered", 25.0)
    rows = stability.sampled_data_limit("tactile_filtered", 25.0, scan=stability.SCAN)
    lim = stability.paper_stiffness_limits()
    j = list(lim.rates).index(25.0)
    assert f"stability ceiling        {lim.k_max[0, j]:.3g}-{lim.k_unstable[0, j]:.3g}" in out
    from tactstiff.simulation.usable import paper_usable_stiffness

    u = paper_usable_stiffness()
    assert f"usable for the task      {u.low[0, 0, j]:.3g}-{u.high[0, 0, j]:.3g}" in out
    assert f"{rows:.3g} (rows read over the frame), {snapshot:.3g} (snapshot)" in out
    assert main(["simulate", "--quiet", "--no-noise"]) == 0
    out = capsys.readouterr().out
    assert "tilt when the grasp closes" in out and "(paper 14)" in out
    assert main(["simulate", "--gain", "-1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "--gain" in err and err.count("\n") == 1
