"""Sec. 2: vectorised closed form, and the wall time of the whole pipeline (`make figures`)."""

import tempfile
import time

import numpy as np
from run import best_of, report

from tactstiff import friction, pipeline


def main() -> None:
    rng = np.random.default_rng(0)
    n = 1_000_000
    mu = rng.uniform(0.0, 3.0, n)
    ratio = rng.uniform(0.1, 10.0, n)  # d / r_f
    friction.limiting_orientation(1.0, 1.0, 1.0)  # lambdify once, outside the timing
    t = best_of(lambda: friction.limiting_orientation(mu, ratio, 1.0))
    report("limiting_orientation, 10^6 (mu, d/r_f) pairs", t * 1e3, "ms", "(target < 20 ms)")

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        pipeline.run(figures_dir=tmp, data_dir=tmp, progress=False)
        report("make figures (every output, in-process)", time.perf_counter() - t0, "s")
