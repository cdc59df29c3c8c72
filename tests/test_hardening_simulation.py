"""Bad input to the Sec. 5 simulation package: one ValueError (or TypeError) naming the
argument and its valid range, no warning, and unchanged numbers for valid input.

Each case gave a plausible number, a crash inside numpy or a bare numpy message before."""

import warnings

import numpy as np
import pytest

from tactstiff import simulation
from tactstiff.params import SIMULATION
from tactstiff.simulation import stability

TRIALS = simulation.make_trials(["none", "tactile_filtered"], seed=[1, 2])


def _raises(call, *names, error=ValueError):
    """``call()`` raises ``error`` with a one-line message naming every one of ``names``."""
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(error) as info:
            call()
    message = str(info.value)
    assert "\n" not in message, message
    for name in names:
        assert name in message, (name, message)
    return message


# --- the stability analysis: plausible numbers or crashes before ---------------------------


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: simulation.spectral_radius(0.1, "bogus", 25.0), "scheme"),
        (lambda: simulation.spectral_radius(0.1, "tactile_filtered", 0.0), "rate"),
        (lambda: simulation.spectral_radius(0.1, "tactile_filtered", -25.0), "rate"),
        (lambda: simulation.spectral_radius(0.1, "tactile_filtered", np.inf), "rate"),  # Overflow
        (lambda: simulation.spectral_radius(0.1, "tactile_filtered", 1e-4), "rate"),  # 0 mHz
        (lambda: simulation.spectral_radius(1e308, "model", 25.0), "k_theta"),  # overflow
        (lambda: simulation.spectral_radius(0.1, "model", 25.0, latency_frames=2.5), "latency"),
        (lambda: simulation.sampled_data_limit("bogus", 25.0), "scheme"),
        (
            lambda: simulation.sampled_data_limit("tactile_filtered", 25.0, k_range=(1e3, 1e-4)),
            "k_range",
        ),
        (lambda: simulation.sampled_data_limit("model", 25.0, k_range=(10.0, 10.0)), "k_range"),
        # the lower end already unstable: it returned that end as the limit
        (lambda: simulation.sampled_data_limit("model", 25.0, k_range=(10.0, 100.0)), "k_range"),
        (lambda: simulation.damper_dominated_bound(1.0, 1e-308), "frame_period"),  # overflow
        (lambda: simulation.damper_dominated_bound(1.0, 0.04, 1e308), "delay_frames"),
        (lambda: simulation.damper_dominated_bound(1.0, 0.04, 1.5), "delay_frames"),
        # one name alone was split into letters
        (lambda: stability.max_stable_stiffness("bogus", (100.0,)), "schemes"),
        (lambda: stability.max_stable_stiffness(("model",), (np.inf,)), "rates"),  # Overflow
        (lambda: stability.max_stable_stiffness(("model",), (np.nan,)), "rates"),
        (lambda: stability.max_stable_stiffness(("model",), (100.0,), k_range=(3, 1)), "k_range"),
        (lambda: stability.max_stable_stiffness(("model",), (100.0,), grid=2.5), "grid"),
        (lambda: stability.max_stable_stiffness(("model",), (100.0,), ratio=1.0), "ratio"),
    ],
)
def test_stability_arguments_are_checked(call, name):
    _raises(call, name)


def test_a_limit_below_the_range_is_bracketed_from_zero():
    # (c) at 100 Hz holds up to about 5 N m/rad: a range from 20 is unstable throughout, so
    # the limit lies below it, [0, 20] (another hand's grasp can be unstable at every gain)
    lim = stability.max_stable_stiffness(
        ("model",), (100.0,), k_range=(20.0, 30.0), grid=2, ratio=2.0
    )
    assert lim.k_max[0, 0] == 0.0 and lim.k_unstable[0, 0] == 20.0
    assert np.isnan(lim.radius_low[0, 0]) and lim.radius_high[0, 0] >= 1.0


def test_spectral_radius_numbers_are_unchanged():
    # the rescaled product only enters far beyond the limit: these are the old values, to a
    # deterministic chain's tolerance (another processor's libm moves the last digits)
    assert simulation.spectral_radius(0.1, "tactile_filtered", 25.0) == pytest.approx(
        0.9190574991058399, rel=1e-9
    )
    assert simulation.sampled_data_limit("tactile_filtered", 25.0) == pytest.approx(
        0.12306902131714614, rel=1e-9
    )
    # far beyond the limit the product is rescaled: the same radius to rounding
    assert simulation.spectral_radius(1e3, "model", 5.0) == pytest.approx(2.6237547467642726e166)
    # and where the growth exceeds the float range (an overflow warning before), k_theta named
    _raises(lambda: simulation.spectral_radius(1e3, "model", 2.5), "k_theta", "rate")


def test_paper_stiffness_limits_refuses_a_non_model():
    _raises(lambda: simulation.paper_stiffness_limits([1]), "model", error=TypeError)


# --- the controller ------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: simulation.desired_trajectory(np.nan, 0.1), "t_since_grasp"),  # NaN through
        (lambda: simulation.desired_trajectory(1.0, np.nan), "theta_at_grasp"),
        (lambda: simulation.desired_trajectory(1e308, 0.1), "t_since_grasp"),  # overflow
        (lambda: simulation.desired_trajectory(1.0, 2.0), "theta_at_grasp"),  # beyond 45 deg
        (lambda: simulation.phase_times(np.nan), "t_grasp"),  # NaN phases before
        (lambda: simulation.phase_times(-1.0), "t_grasp"),
        (
            lambda: simulation.rolling_rate(np.zeros((2, 2, 2)), np.zeros((2, 2, 2)), 0.0, 0.0),
            "width",
        ),
    ],
)
def test_controller_arguments_are_checked(call, name):
    _raises(call, name)


def test_rolling_rate_with_one_orientation_for_every_trial():
    # a scalar theta was broadcast over the xy axis, mixing cos and sin across the trials
    tip = np.array([[[0.0, 0.0], [0.0, 0.0]], [[0.05, 0.05], [0.0, 0.01]]])
    vel = np.array([1.0, -1.0])[:, None, None] * np.full((2, 2, 2), 0.01)
    one = simulation.rolling_rate(tip, vel, 0.1, 0.02)
    each = simulation.rolling_rate(tip, vel, np.array([0.1, 0.1]), 0.02)
    np.testing.assert_array_equal(one, each)


# --- trials, seeds and runs ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: simulation.make_trials(2.7), "sensing"),  # silently truncated to 2
        (lambda: simulation.make_trials([1, 2.5]), "sensing"),
        (lambda: simulation.make_trials(5), "sensing codes"),
        (lambda: simulation.make_trials(True), "sensing"),
        (lambda: simulation.make_trials("telepathy"), "sensing"),
        (lambda: simulation.make_trials([]), "sensing"),  # an empty batch
        (lambda: simulation.make_trials("none", mu=np.ones((2, 3))), "mu"),  # 2-d trials
        (lambda: simulation.make_trials("none", mu="x"), "mu"),
        (lambda: simulation.make_trials("none", mu=1e308), "mu"),
        (lambda: simulation.make_trials("none", k_theta=1e308), "k_theta"),  # overflow warning
        (lambda: simulation.make_trials("tactile_filtered", noise=np.nan), "noise"),  # True
        (lambda: simulation.make_trials("tactile_filtered", tactile_rate=1e3), "tactile_rate"),
        (lambda: simulation.trial_seed(2.7, 25.0, 0, 0), "scheme"),  # silently truncated
        (lambda: simulation.trial_seed("model", "x", 0, 0), "rate_hz"),
        (lambda: simulation.trial_seed("model", 1e308, 0, 0), "rate_hz"),  # OverflowError
        (lambda: simulation.trial_seed("model", 25.0, 0, np.nan), "replicate"),
        (lambda: simulation.trial_seed("model", 25.0, "x", 0), "gain_index"),
        (lambda: simulation.is_tactile(2.7), "sensing"),  # False before
        (lambda: simulation.is_tactile(True), "sensing"),  # True before
        (lambda: simulation.mean_ci([1.0, 2.0], level=1.0), "level"),  # an infinite interval
        (lambda: simulation.mean_ci([1.0, 2.0], level=2.0), "level"),  # NaN
        (lambda: simulation.mean_ci([1e308, -1e308, 1e308]), "values"),  # overflow warning
        (lambda: simulation.mean_ci(["a", "b"]), "values"),
        (lambda: simulation.paper_replicates("x"), "rate_hz"),
        (lambda: simulation.hold_error("x"), "scan_rate"),
        (lambda: simulation.hold_error(25.0, replicates=10**12), "replicates"),  # memory
        (lambda: simulation.tracking_error_deg("x"), "scan_rate"),
        (lambda: simulation.grasped_state(TRIALS, 90.0), "tilt_deg"),
        (lambda: simulation.grasped_state(TRIALS, 2.0, squeeze=-1.0), "squeeze"),
        (lambda: simulation.offset_for_initial_tilt(10.0, model="x"), "model"),
    ],
)
def test_scenario_arguments_are_checked(call, name):
    _raises(call, name, error=TypeError if name == "model" else ValueError)


@pytest.mark.parametrize(
    ("call", "name"),
    [
        # below one servo tick the run recorded nothing and failed inside numpy
        (lambda: simulation.simulate(TRIALS, duration=1e-4), "duration"),
        (lambda: simulation.squeeze(TRIALS, 5.0, duration=1e-4, rise_time=0.01), "duration"),
        (lambda: simulation.squeeze(TRIALS, 5.0, duration="x", rise_time=0.01), "duration"),
        (lambda: simulation.squeeze(TRIALS, 5.0, duration=0.1, rise_time=0.0), "rise_time"),
        (
            lambda: simulation.squeeze(
                TRIALS, 5.0, duration=0.1, rise_time=0.01, hold_stiffness=1e308
            ),
            "hold_stiffness",
        ),
        (lambda: simulation.simulate(TRIALS, duration=0.1, record_every=0), "record_every"),
        # memory: 600 s of 2000 trials would record 6e8 samples
        (
            lambda: simulation.simulate(simulation.make_trials(["none"] * 2000), duration=600.0),
            "duration",
        ),
        (lambda: simulation.simulate("trials"), "trials"),
        (lambda: simulation.simulate(TRIALS, state="s"), "state"),
    ],
)
def test_simulation_arguments_are_checked(call, name):
    _raises(call, name, error=TypeError if name in ("trials", "state") else ValueError)


def test_a_state_of_other_trials_names_both():
    state = simulation.grasped_state(simulation.make_trials(["none"] * 3))
    _raises(lambda: simulation.simulate(TRIALS, duration=0.01, state=state), "state", "trials")


def test_final_hold_and_summarize_name_the_trial():
    run = simulation.simulate(TRIALS, duration=0.01)
    _raises(lambda: simulation.final_hold(run, 2.5), "trial")  # IndexError before
    _raises(lambda: simulation.final_hold(run, 7), "trial")
    _raises(lambda: simulation.summarize(run, 0.5), "trial")
    _raises(lambda: simulation.final_hold("run"), "run", error=TypeError)
    _raises(lambda: simulation.friction_margin(run, start=["grasp"]), "start")


def test_squeeze_sensitivity_takes_any_sequence():
    # a list was unhashable for the cache: a TypeError naming nothing
    _raises(lambda: simulation.squeeze_sensitivity([0.01], [1e308]), "k_xy")
    _raises(lambda: simulation.squeeze_sensitivity([1e-308]), "rise_times_s")
    _raises(lambda: simulation.squeeze_sensitivity([]), "rise_times_s")


# --- the margins ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: simulation.cone_utilisation(95.0), "relative_tilt_deg"),  # named xi_deg before
        (lambda: simulation.cone_utilisation(5.0, 1e-308), "grasp_force"),  # 8.7e307
        (lambda: simulation.cone_utilisation(5.0, mu=1e-308), "mu"),
        (lambda: simulation.usable_relative_tilt_deg(1e-308), "grasp_force"),
        (lambda: simulation.max_rotation_amplitude_deg(np.nan), "relative_tilt_deg"),
        (lambda: simulation.calculated_offset_deg(1.0, 0.0, 1e-320), "k_theta"),  # overflow
        (lambda: simulation.calculated_offset_deg(np.nan, 0.0, 0.3), "actual_deg"),
        (lambda: simulation.calculated_offset_deg(1.0, 0.0, 0.3, corrections="x"), "corrections"),
        (lambda: simulation.relative_tilt_deg(3.0), "run"),
    ],
)
def test_margin_arguments_are_checked(call, name):
    _raises(call, name, error=TypeError if name in ("run", "corrections") else ValueError)


# --- broadcast mismatches name both arguments (bare numpy messages before) ------------------


@pytest.mark.parametrize(
    ("call", "names"),
    [
        (lambda: simulation.make_trials(["none", "none"], mu=[0.3] * 3), ("sensing", "mu")),
        (lambda: simulation.make_trials("none", mu=[0.3] * 2, seed=[1, 2, 3]), ("mu", "seed")),
        (
            lambda: simulation.calculated_offset_deg([1.0, 2.0], [1.0, 2.0, 3.0], 0.3),
            ("actual_deg", "calculated_deg"),
        ),
        (
            lambda: simulation.calculated_offset_deg(1.0, 0.0, [0.3] * 2, [2.0] * 3),
            ("k_theta", "grasp_force"),
        ),
        (
            lambda: simulation.damper_dominated_bound([1.0, 2.0], [0.1, 0.2, 0.3]),
            ("damping", "frame_period"),
        ),
        (
            lambda: simulation.cone_utilisation([1.0, 2.0], [2.0, 2.0, 2.0]),
            ("relative_tilt_deg", "grasp_force"),
        ),
        (
            lambda: simulation.usable_relative_tilt_deg([2.0, 3.0], mu=[0.4] * 3),
            ("grasp_force", "mu"),
        ),
        (
            lambda: simulation.max_rotation_amplitude_deg([1.0, 2.0], mu=[0.4] * 3),
            ("relative_tilt_deg", "mu"),
        ),
        (
            lambda: simulation.desired_trajectory([0.0, 1.0], [0.1, 0.2, 0.3]),
            ("t_since_grasp", "theta_at_grasp"),
        ),
        (lambda: simulation.grasped_state(TRIALS, [1.0, 2.0, 3.0]), ("tilt_deg", "trials")),
        (
            lambda: simulation.contact_wrench(
                simulation.grasped_state(TRIALS), [0.3] * 3, SIMULATION
            ),
            ("mu", "s"),
        ),
        (
            lambda: simulation.rolling_rate(np.zeros((2, 2, 2)), np.zeros((2, 2, 3)), 0.0, 0.02),
            ("tip", "tip_vel"),
        ),
        (
            lambda: simulation.rolling_rate(
                np.zeros((2, 2, 2)), np.zeros((2, 2, 2)), [0.0] * 3, 0.02
            ),
            ("theta", "tip"),
        ),
    ],
)
def test_broadcast_mismatch_names_both_arguments(call, names):
    _raises(call, *names)


def test_valid_input_gives_no_warning_and_the_old_numbers():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        trials = simulation.make_trials(["none", "model"], k_theta=[0.3, 0.06], seed=[0, 5])
        assert trials.sensing.tolist() == [0, 3] and trials.seed.tolist() == [0, 5]
        assert simulation.make_trials(2.0).sensing.tolist() == [2]  # an integral float
        mean, (lo, hi) = simulation.mean_ci([1.0, 2.0, 4.0])
        assert mean == pytest.approx(7 / 3) and lo < mean < hi
        assert np.isnan(simulation.mean_ci([np.nan, 1.0])[1][0])  # NaN dropped, as documented
        lift, theta = simulation.desired_trajectory(0.0, 0.1)
        assert lift == 0.0 and theta == 0.1
