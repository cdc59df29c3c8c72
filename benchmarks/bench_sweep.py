"""The design study's full grid (`make sweep`): two Dask workers against one process.

Each run starts from empty caches (derivations, stiffness limits, sweep chunks), so the
workers pay their own start-up and share the stiffness analyses through the disk cache.
"""

import os
import subprocess
import sys
import tempfile
import time

from run import report

SIZES = ["4", "5", "6", "8", "12", "16", "20", "24", "32"]


def _time(*mode: str) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        env = {**os.environ, "TACTSTIFF_CACHE": os.path.join(tmp, "derivations")}
        command = [sys.executable, "-m", "tactstiff", "design", "--all-shapes", "--sizes"]
        command += [*SIZES, *mode, "--cache", os.path.join(tmp, "sweep")]
        t0 = time.perf_counter()
        subprocess.run(command, env=env, check=True, capture_output=True)
        return time.perf_counter() - t0


def main() -> None:
    inline = _time("--scheduler", "inline")
    workers = _time("--workers", "2")
    report("make sweep grid, one process (inline), cold caches", inline, "s")
    report("make sweep grid, two Dask workers, cold caches", workers, "s")
    report("two workers' speed-up over inline", inline / workers, "x", "target > 1")
