"""`make bench`: run every benchmarks/bench_*.py and print its figures.

Benchmarks print measured numbers next to their targets; they never fail a build (the
targets are documented goals, not unit tests).
"""

import importlib.util
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent


def best_of(func, repeat: int = 5) -> float:
    """Best wall time of ``func()`` over ``repeat`` runs, seconds."""
    best = float("inf")
    for _ in range(repeat):
        t0 = time.perf_counter()
        func()
        best = min(best, time.perf_counter() - t0)
    return best


def report(name: str, value: float, unit: str, target: str = "") -> None:
    """Print one benchmark line."""
    print(f"  {name:<58s} {value:12.4g} {unit:<14s} {target}", flush=True)


def main() -> int:
    sys.path.insert(0, str(HERE))
    for path in sorted(HERE.glob("bench_*.py")):
        print(f"{path.stem}:", flush=True)
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        module.main()
    return 0


if __name__ == "__main__":
    sys.exit(main())
