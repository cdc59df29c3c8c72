"""Sec. 5: trial-steps per second of the batched simulation, and Figures 5 + 6 wall time."""

import time

import numpy as np
from run import report

from tactstiff import simulation
from tactstiff.params import SIMULATION


def main() -> None:
    duration = 1.0
    steps = duration / SIMULATION.dt
    for n in (1, 100, 10_000):
        trials = simulation.make_trials("none", offset=np.linspace(5e-3, 15e-3, n), noise=False)
        simulation.simulate(trials, duration=0.01)  # compile / warm caches
        t0 = time.perf_counter()
        simulation.simulate(trials, duration=duration, record_every=10)
        rate = n * steps / (time.perf_counter() - t0)
        report(
            f"simulate, N = {n} (no tactile, recording 50 Hz), trial-steps/s",
            rate,
            "steps/s",
            "(target >= 1e7 at N = 10,000)" if n == 10_000 else "",
        )
    trials = simulation.make_trials(
        "tactile_filtered", offset=np.full(100, 12e-3), seed=np.arange(100)
    )
    t0 = time.perf_counter()
    simulation.simulate(trials, duration=duration)
    report(
        "simulate, N = 100 noisy tactile trials, trial-steps/s",
        100 * steps / (time.perf_counter() - t0),
        "steps/s",
    )
    simulation.paper_runs.cache_clear()
    t0 = time.perf_counter()
    simulation.paper_runs()
    report(
        "Figures 5 + 6 (one batch of 3 trials, 8.7 s simulated)",
        time.perf_counter() - t0,
        "s",
        "(target < 5 s)",
    )
