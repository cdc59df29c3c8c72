"""Sec. 3: first use of the grasp map (500 Hz controller), the E derivation, E for 10^6 tilts."""

import subprocess
import sys

import numpy as np
from run import best_of, report

from tactstiff import stiffness

_COLD = (
    "import time; t0 = time.perf_counter(); import tactstiff.grasp as g; t1 = time.perf_counter();"
    " g.tip_forces([1.0, 2.0, 0.1, 3.0], [-0.01, 0.0], [0.01, 0.0]); t2 = time.perf_counter();"
    " import tactstiff.stiffness as s; s.derivation(); t3 = time.perf_counter(); s._numeric();"
    " t4 = time.perf_counter(); s.derivation.derive(); t5 = time.perf_counter();"
    " print(t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4)"
)


def main() -> None:
    out = subprocess.run([sys.executable, "-c", _COLD], capture_output=True, text=True, check=True)
    t_import, t_tip, t_cached, t_lambdify, t_derive = map(float, out.stdout.split())
    report("import tactstiff.grasp (fresh process, no sympy work)", t_import * 1e3, "ms")
    report(
        "grasp.tip_forces first call (grasp map derived + lambdified)",
        t_tip * 1e3,
        "ms",
        "(target < 300 ms)",
    )
    report("stiffness.derivation() fresh (sympy)", t_derive, "s", "(one-off, target < 10 s)")
    report("stiffness.derivation() from the disk cache", t_cached, "s")
    report("lambdify E once", t_lambdify, "s")

    n = 1_000_000
    xi = np.random.default_rng(0).uniform(-20.0, 20.0, n)
    stiffness.stiffness_error(1.0, 0.015, 0.02)  # derive + lambdify outside the timing
    for conv in stiffness.CONVENTIONS:
        t = best_of(
            lambda conv=conv: stiffness.stiffness_error(xi, 0.015, 0.02, convention=conv), repeat=3
        )
        report(
            f"stiffness_error, 10^6 tilts, {conv} (4x4 each)", t * 1e3, "ms", "(target < 500 ms)"
        )
    m = 10_000
    t = best_of(lambda: stiffness.stiffness_error(xi[:m], 0.015, 0.02, finger="serial"), repeat=3)
    report("stiffness_error, 10^4 tilts, serial finger", t * 1e3, "ms")
