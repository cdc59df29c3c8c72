"""What happened to the peg: held, slid, dropped, limit cycle, diverged (from the trajectory)."""

import numpy as np
import pytest

from tactstiff.__main__ import main
from tactstiff.simulation import make_trials, simulate
from tactstiff.simulation.outcomes import DROPPED, HELD, trial_outcome, trial_outcomes


@pytest.fixture(scope="module")
def run():
    # (a) at 25 Hz: 0.06 N m/rad (the Fig. 6 gain) holds; 0.3 N m/rad (above the usable
    # stiffness, at the stability ceiling) drops the peg; no touch at 0.3 holds
    trials = make_trials(
        ["tactile_filtered", "tactile_filtered", "none"], k_theta=[0.06, 0.3, 0.3], seed=[1, 1, 0]
    )
    return simulate(trials, progress=False)


def test_a_held_grasp_and_a_dropped_peg_are_told_apart(run):
    held, dropped, untouched = trial_outcomes(run)
    assert held.outcome == HELD and untouched.outcome == HELD
    assert held.slide_mm < 0.5  # mm: the peg stayed where it was grasped
    assert dropped.outcome == DROPPED and 3.0 < dropped.when_s < 8.75
    # independent: the dropped peg's base is back near the table after the event
    t = run.time_s
    after = t > dropped.when_s
    assert np.nanmin(run.peg_height_m[after, 1]) < 0.5 * 0.03
    assert np.nanmin(run.peg_height_m[t > 3.0, 0]) > 0.9 * 0.03  # the held one stays lifted


def test_a_diverged_trial_says_so():
    trials = make_trials("tactile_filtered", k_theta=20.0, seed=0)
    o = trial_outcome(simulate(trials, progress=False), 0)
    assert o.outcome == "diverged" and np.isfinite(o.when_s)


def test_simulate_reports_the_drop_and_prints_no_hold_numbers(capsys):
    assert main(["simulate", "--sensing", "tactile_filtered", "--gain", "0.3", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "dropped the peg at t = " in out
    assert "final hold" not in out and "tracking RMS" not in out


def test_an_unliftable_object_is_refused_at_load(tmp_path, capsys):
    path = tmp_path / "heavy.toml"
    path.write_text("[object]\nmass_kg = 0.25\n")
    assert main(["simulate", "--config", str(path), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "cannot lift" in err[0] and "mass_kg" in err[0]
    assert "grasp_force_n" in err[0] and "friction_coefficient" in err[0]
