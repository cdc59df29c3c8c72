"""Sec. 5: trial-steps per second of the compiled servo loop, beside the numpy reference loop
measured on the same machine in the same run, and the Figures 5 + 6 wall time.

A trial-step is one physics step of one trial (``SIMULATION.dt`` = 0.5 ms, four per servo tick).
"""

import time

import numpy as np
from run import best_of, report

from tactstiff import simulation
from tactstiff.params import SIMULATION
from tactstiff.simulation import experiments, scenario

STEPS_PER_S = 1 / SIMULATION.dt


def _rate(trials, duration: float, engine: str = "compiled", repeat: int = 3) -> float:
    simulation.simulate(trials, duration=0.01, engine=engine)  # load the compiled kernel
    wall = best_of(
        lambda: simulation.simulate(trials, duration=duration, record_every=10, engine=engine),
        repeat,
    )
    return trials.n * duration * STEPS_PER_S / wall


def main() -> None:
    offsets = lambda n: np.linspace(5e-3, 15e-3, n)  # noqa: E731
    for n in (1, 100, 10_000):
        trials = simulation.make_trials("none", offset=offsets(n), noise=False)
        report(
            f"no tactile, N = {n}, trial-steps/s",
            _rate(trials, 1.0, repeat=3 if n < 10_000 else 2),
            "steps/s",
            "(target >= 1e7 at N = 10,000)" if n == 10_000 else "",
        )
    for n in (1, 100, 10_000):
        trials = simulation.make_trials("tactile_filtered", offset=offsets(n), seed=np.arange(n))
        report(
            f"noisy tactile (scheme (a), 25 Hz), N = {n}, trial-steps/s",
            _rate(trials, 1.0, repeat=3 if n < 10_000 else 2),
            "steps/s",
            "(target >= 5e6 at N = 10,000)" if n == 10_000 else "",
        )
    for n in (1, 100):
        trials = simulation.make_trials("tactile_filtered", offset=offsets(n), seed=np.arange(n))
        report(
            f"  beside it: the numpy reference loop, N = {n}, trial-steps/s",
            _rate(trials, 0.5, engine="numpy", repeat=1),
            "steps/s",
        )

    one = simulation.make_trials("none", k_theta=SIMULATION.k_theta, noise=False)
    wall = best_of(lambda: simulation.simulate(one), 5)
    report(
        f"one Figure 5 trial ({scenario.scenario_duration():.2f} s simulated)",
        wall,
        "s",
        "(target < 0.2 s)",
    )
    report(
        "  = trial-steps/s of one trial",
        scenario.scenario_duration() * STEPS_PER_S / wall,
        "steps/s",
    )

    mixed = simulation.make_trials(
        ["none", "tactile_filtered", "tactile_interpolated", "model", "perfect"],
        seed=[1, 2, 3, 4, 5],
    )
    batch = simulation.simulate(mixed)
    alone = [simulation.simulate(mixed.take([k])) for k in range(mixed.n)]
    worst = max(
        np.nanmax(np.abs(a.actual_deg[:, 0] - batch.actual_deg[:, k])) for k, a in enumerate(alone)
    )
    report("batched vs single trials, max |actual| difference", worst, "deg", "(target <= 1e-9)")
    reference = simulation.simulate(mixed, engine="numpy")
    report(
        "compiled vs numpy reference, max |calculated| difference",
        float(np.nanmax(np.abs(batch.calculated_deg - reference.calculated_deg))),
        "deg",
        "(target <= 1e-9)",
    )

    experiments._paper_runs.cache_clear()
    t0 = time.perf_counter()
    simulation.paper_runs()
    report(
        "Figures 5 + 6 (2 + tactile replicates, 8.7 s simulated)",
        time.perf_counter() - t0,
        "s",
        "(target < 5 s)",
    )
