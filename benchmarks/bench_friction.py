"""Sec. 2: the vectorised closed form of eqs 1-2."""

import numpy as np
from run import best_of, report

from tactstiff import friction


def main() -> None:
    rng = np.random.default_rng(0)
    n = 1_000_000
    mu = rng.uniform(0.0, 3.0, n)
    ratio = rng.uniform(0.1, 10.0, n)  # d / r_f
    friction.limiting_orientation(1.0, 1.0, 1.0)  # lambdify once, outside the timing
    t = best_of(lambda: friction.limiting_orientation(mu, ratio, 1.0))
    report("limiting_orientation, 10^6 (mu, d/r_f) pairs", t * 1e3, "ms", "(target < 20 ms)")
