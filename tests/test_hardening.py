"""Bad input to the public API: one ValueError naming the argument and its valid range."""

import numpy as np
import pytest

from tactstiff import budget, simulation, stiffness, tactile, validation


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
