"""Sec. 5.2: the Monte Carlo success rate (analytic chain) and the budget."""

import numpy as np
from run import best_of, report

from tactstiff import budget


def main() -> None:
    budget.success_rate(0.5, trials=10)  # lambdify once
    budget.touch_tilt_error()  # the tactile model's measured error, computed once
    mu = np.linspace(0.01, 2.0, 10)
    t = best_of(lambda: budget.success_rate(mu, trials=100_000), repeat=3)
    report("success_rate, no tactile, 10 points x 10^5 grasps", t * 1e3, "ms", "(target < 200 ms)")
    t = best_of(lambda: budget.success_rate(mu, tactile=True, trials=100_000), repeat=3)
    report("success_rate, tactile, 10 points x 10^5 grasps", t * 1e3, "ms", "(target < 300 ms)")
    t = best_of(budget.insertion_budget)
    report("insertion_budget (4 cases)", t * 1e3, "ms", "(target < 20 ms)")
