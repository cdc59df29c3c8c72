"""Bad input to the public API: one ValueError naming the argument and its valid range."""

import numpy as np
import pytest

from tactstiff import budget, friction, grasp, insertion, simulation, stiffness, tactile, validation


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: tactile.scan_times(1e308), "duration_s"),
        (lambda: tactile.scan_times(1e12), "duration_s"),
        (lambda: tactile.scan_times(1.0, np.inf), "rate_hz"),
        (lambda: budget.success_rate(0.45, trials=10**12), "trials"),
        (lambda: budget.success_rate(0.45, trials=2.5), "trials"),
        (lambda: stiffness.in_length_unit([1, 2, 3, 4], 0.01), "E"),
        (lambda: simulation.make_trials("none", seed=2**63), "seed"),
        (lambda: simulation.make_trials("none", seed=-1), "seed"),
        (lambda: simulation.make_trials("none", seed=1.5), "seed"),
        (lambda: simulation.simulate(simulation.make_trials("none"), duration=np.inf), "duration"),
        (lambda: simulation.simulate(simulation.make_trials("none"), duration=1e7), "duration"),
        (
            lambda: simulation.simulate(simulation.make_trials("none"), record_every=1.5),
            "record_every",
        ),
        (
            lambda: simulation.squeeze(
                simulation.make_trials("none"), 8.0, duration=np.inf, rise_time=0.01
            ),
            "duration",
        ),
        (lambda: simulation.offset_for_initial_tilt(90.0), "tilt_deg"),
        (lambda: simulation.offset_for_initial_tilt(np.nan), "tilt_deg"),
        (
            lambda: simulation.squeeze(
                simulation.make_trials("none"), 95.0, duration=0.1, rise_time=0.01
            ),
            "tilt_deg",
        ),
        (
            lambda: simulation.squeeze(
                simulation.make_trials("none"), np.nan, duration=0.1, rise_time=0.01
            ),
            "tilt_deg",
        ),
        (
            lambda: simulation.squeeze(
                simulation.make_trials("none"), 8.0, duration=0.1, rise_time=0.01, force=-5.0
            ),
            "force",
        ),
        (lambda: tactile.read_raw(np.full((8, 8), np.nan), tactile.default_sensor(1)), "forces"),
        (lambda: tactile.correct(np.full((8, 8), np.nan), tactile.default_sensor(1)), "raw"),
    ],
)
def test_bad_argument_is_a_value_error_naming_it(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_summarize_names_a_trial_outside_the_run():
    run = simulation.paper_runs()
    with pytest.raises(ValueError, match=r"trial must be an integer in \[0, 65\]"):
        simulation.summarize(run, 66)


def test_integer_check():
    assert validation.integer("n", 3.0, 1, 5) == 3
    assert validation.integer("n", np.int64(5), 1, 5) == 5
    for bad in (0, 6, 2.5, float("nan"), "3", True, None):
        with pytest.raises(ValueError, match=r"n must be an integer in \[1, 5\]"):
            validation.integer("n", bad, 1, 5)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: friction.limiting_orientation([1.0, 2.0], [1.0, 2.0, 3.0], 1.0),
            r"mu \(shape \(2,\)\) and width \(shape \(3,\)\) do not broadcast together",
        ),
        (
            lambda: insertion.tip_lateral_error([1.0, 2.0], [0.04, 0.05, 0.06]),
            r"tilt_deg .* and lever_arm .* do not broadcast together",
        ),
        (
            lambda: grasp.grasp_map(np.zeros((2, 2)), np.ones((3, 2))),
            r"p1 .* and p2 .* do not broadcast together",
        ),
        (
            lambda: budget.wilson_interval([1, 2], [5, 5, 5]),
            r"successes .* and trials .* do not broadcast together",
        ),
    ],
)
def test_broadcast_mismatch_names_both_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: stiffness.stiffness_error(5.0, 0.015, 1e308), r"width must be a length in"),
        (lambda: stiffness.stiffness_error(5.0, 0.015, 1e-308), r"width must be a length in"),
        (lambda: stiffness.in_length_unit(np.eye(4), [1e-3, 1e-2]), r"metres_per_unit must be a"),
        (lambda: friction.limiting_orientation(1.0, 1e-308, 1.0), r"tip_radius / width must be"),
        (lambda: friction.paper_bound_friction(np.nan), r"handle_width must not be NaN"),
        (lambda: insertion.max_entry_tilt(0.0127, 1e-5, small_angle=[]), r"small_angle must be"),
        (lambda: insertion.check_insertion(np.array([1.0, 2.0])), r"tilt_deg must be a single"),
        (lambda: budget.budget_totals(float("nan")), r"rows must be a list"),
        (lambda: budget.success_rate(0.45, trials=10, seed=np.nan), r"seed must be an integer"),
        (lambda: budget.touch_tilt_error(2.0), r"localisation_error_rms must lie in \[0, 0.01\]"),
        (
            lambda: stiffness.stiffness_error(5.0, 0.015, 0.02, finger=np.ones((2, 3))),
            r"^finger must be one of parallel, serial \(got an array of shape \(2, 3\)\)$",
        ),
    ],
)
def test_refused_with_the_range(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_wilson_interval_holds_the_proportion_at_the_ends():
    low, high = budget.wilson_interval([0, 50], [50, 50])
    assert low[0] == 0.0 and high[1] == 1.0
    assert np.all(low <= [0.0, 1.0]) and np.all(high >= [0.0, 1.0])
