"""Intervals of noise-dependent numbers (tactstiff.stats) against independent computations."""

import numpy as np
import pytest
from scipy import stats as sps

from tactstiff import stats


def test_mean_ci_is_scipys_student_t_interval():
    x = np.random.default_rng(3).normal(2.0, 0.5, 40)
    mean, (low, high) = stats.mean_ci(x)
    ref = sps.t.interval(0.95, x.size - 1, loc=x.mean(), scale=sps.sem(x))
    assert mean == pytest.approx(x.mean(), rel=1e-14)
    assert (low, high) == pytest.approx(ref, rel=1e-12)


def test_t_interval_along_the_last_axis_matches_mean_ci():
    x = np.random.default_rng(4).normal(0.0, 1.0, (3, 25))
    mean, low, high = stats.t_interval(x, 0.95)
    for row, m, lo, hi in zip(x, mean, low, high, strict=True):
        ref_mean, (ref_lo, ref_hi) = stats.mean_ci(row)
        assert (m, lo, hi) == pytest.approx((ref_mean, ref_lo, ref_hi), rel=1e-12)


def test_wilson_interval_is_the_score_interval():
    """Closed form (Wilson 1927): 50 of 100 at 95 % is 0.5 -+ 0.0961...; 0 of 100 starts at 0."""
    low, high = stats.wilson_interval(50, 100)
    z = sps.norm.ppf(0.975)
    half = z / (1 + z**2 / 100) * np.sqrt(0.25 / 100 + z**2 / (4 * 100**2))
    assert (float(low), float(high)) == pytest.approx((0.5 - half, 0.5 + half), rel=1e-12)
    low0, high0 = stats.wilson_interval(0, 100)
    assert float(low0) == 0.0 and float(high0) == pytest.approx(z**2 / (100 + z**2), rel=1e-12)


def test_the_old_homes_are_the_same_functions():
    from tactstiff import budget
    from tactstiff.simulation import scenario

    assert budget.wilson_interval is stats.wilson_interval
    assert scenario.mean_ci is stats.mean_ci
