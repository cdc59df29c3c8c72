"""The usable stiffness: the largest gain at which the whole task still succeeds."""

import numpy as np

from tactstiff.simulation import make_trials, simulate, trial_seed
from tactstiff.simulation.controller import FINAL_HOLD, phase_times
from tactstiff.simulation.outcomes import trial_outcomes
from tactstiff.simulation.usable import paper_usable_stiffness, tilt_allowance_deg


def _direct(gain: float, scheme="tactile_filtered", rate=25.0, seeds=32):
    """32 noisy full-scenario trials at one gain, judged here from the traces."""
    trials = make_trials(
        [scheme] * seeds,
        k_theta=gain,
        tactile_rate=rate,
        seed=[trial_seed(scheme, rate, 0, r) for r in range(seeds)],
    )
    run = simulate(trials, progress=False)
    held = [o.held for o in trial_outcomes(run)]
    end = np.asarray(phase_times(run.t_grasp_s).end)
    hold = (run.time_s[:, None] >= end - FINAL_HOLD - 1e-9) & (run.time_s[:, None] <= end + 1e-9)
    err = (run.actual_deg - run.desired_deg)[hold]
    return all(held), 3 * float(np.sqrt(np.nanmean(err**2)))


def test_the_usable_bracket_of_scheme_a_at_25_hz_holds_against_a_direct_simulation():
    u = paper_usable_stiffness()
    i, j = u.schemes.index("tactile_filtered"), 0
    low, high = float(u.low[0, i, j]), float(u.high[0, i, j])
    limit = u.shares[0] * u.allowance_deg
    assert u.allowance_deg == tilt_allowance_deg() and 0.6 < u.allowance_deg < 0.7
    held, three_sigma = _direct(low)
    assert held and three_sigma <= limit
    held, three_sigma = _direct(high)
    assert not (held and three_sigma <= limit)
    assert 0 < low < high <= 1.2 * low  # a bracket of at most 20 %


def test_the_usable_stiffness_lies_below_the_stability_ceiling():
    from tactstiff.simulation.stability import paper_stiffness_limits

    u, lim = paper_usable_stiffness(), paper_stiffness_limits()
    finite = np.isfinite(u.low[0])
    assert finite.any()
    assert np.all(u.low[0][finite] <= lim.k_unstable[finite])
    # the looser threshold allows at least as much
    both = finite & np.isfinite(u.low[1])
    assert np.all(u.low[1][both] >= u.low[0][both])
