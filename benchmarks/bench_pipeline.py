"""`make figures` wall time: the whole pipeline in a fresh process, cold and warm.

Cold is the first run in this environment (numba compiles the kernel and caches it on disk);
warm is the second, which is what a user rerunning `make figures` waits for. Each output's
own time is read from the pipeline's progress lines.
"""

import re
import subprocess
import sys
import tempfile
import time

from run import report


def _run(out: str) -> tuple[float, dict[str, float]]:
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "tactstiff", "figures", "--out", out],
        capture_output=True,
        text=True,
        check=True,
    )
    took = time.perf_counter() - t0
    steps = dict(re.findall(r"\] (\S+): ([\d.]+) s", proc.stderr))
    return took, {k: float(v) for k, v in steps.items()}


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        cold, _ = _run(f"{tmp}/cold")
        warm, steps = _run(f"{tmp}/warm")
    report("make figures, first run in a fresh process (cold)", cold, "s")
    report("make figures, rerun (warm)", warm, "s", "(target < 15 s)")
    for name, took in sorted(steps.items(), key=lambda kv: -kv[1])[:5]:
        report(f"  of which {name}", took, "s")
