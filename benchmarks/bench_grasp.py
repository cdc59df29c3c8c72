"""Sec. 3: the one-off sympy derivation, and E for 10^6 tilts (vectorised)."""

import subprocess
import sys

import numpy as np
from run import best_of, report

from tactstiff import grasp

_COLD = (
    "import time; t0 = time.perf_counter(); import tactstiff.grasp as g; t1 = time.perf_counter();"
    " g.derivation(); t2 = time.perf_counter(); g._numeric(); t3 = time.perf_counter();"
    " print(t1 - t0, t2 - t1, t3 - t2)"
)


def main() -> None:
    out = subprocess.run([sys.executable, "-c", _COLD], capture_output=True, text=True, check=True)
    t_import, t_derive, t_lambdify = map(float, out.stdout.split())
    report("import tactstiff.grasp (fresh process, no sympy work)", t_import * 1e3, "ms")
    report("grasp.derivation() once (sympy, cached)", t_derive, "s", "(one-off, target < 10 s)")
    report("lambdify the closed forms once", t_lambdify, "s")

    n = 1_000_000
    xi = np.random.default_rng(0).uniform(-20.0, 20.0, n)
    grasp.stiffness_error(1.0, 0.015, 0.02)  # derive + lambdify outside the timing
    for conv in grasp.CONVENTIONS:
        t = best_of(lambda conv=conv: grasp.stiffness_error(xi, 0.015, 0.02, convention=conv),
                    repeat=3)  # fmt: skip
        report(f"stiffness_error, 10^6 tilts, {conv} (4x4 each)", t * 1e3, "ms",
               "(target < 500 ms)")  # fmt: skip
    m = 10_000
    t = best_of(lambda: grasp.stiffness_error(xi[:m], 0.015, 0.02, finger="serial"), repeat=3)
    report("stiffness_error, 10^4 tilts, serial finger", t * 1e3, "ms")
