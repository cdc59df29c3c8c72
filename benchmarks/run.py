"""`make bench`: run every benchmarks/bench_*.py and print its figures.

Benchmarks print measured numbers next to their targets; they never fail a build (the
targets are documented goals, not unit tests).
"""

import importlib.util
import re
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


TARGET = re.compile(r"target\s*(<=|>=|<|>)\s*([-+0-9.eE]+)\s*(ms|us|s)?\b")
"""A target in a report's text: ``target < 15 s``, ``target >= 5e6``, ``target <= 1e-9``."""

SECONDS = {"s": 1.0, "ms": 1e-3, "us": 1e-6}

VERDICTS: list[tuple[str, bool]] = []
"""``(benchmark, met)`` of every line with a target, in order (the summary counts them)."""


def verdict(value: float, unit: str, target: str) -> bool | None:
    """Whether ``value`` (in ``unit``) meets the target written in ``target``; None when the
    text names no target. A target in another time unit (s, ms, us) is converted."""
    m = TARGET.search(target)
    if m is None:
        return None
    op, number, target_unit = m.group(1), float(m.group(2)), m.group(3)
    unit_word = unit.split()[0] if unit.split() else ""
    if target_unit and unit_word in SECONDS and target_unit in SECONDS:
        number *= SECONDS[target_unit] / SECONDS[unit_word]
    return {
        "<": value < number,
        "<=": value <= number,
        ">": value > number,
        ">=": value >= number,
    }[op]


def report(name: str, value: float, unit: str, target: str = "") -> None:
    """Print one benchmark line, with ``pass`` or ``MISS`` where the text names a target."""
    met = verdict(value, unit, target)
    mark = "" if met is None else ("pass" if met else "MISS")
    if met is not None:
        VERDICTS.append((name, met))
    print(f"  {mark:<4s} {name:<58s} {value:12.4g} {unit:<14s} {target}", flush=True)


def summary() -> str:
    """One line: how many targets were met, and which were missed."""
    missed = [name for name, met in VERDICTS if not met]
    line = f"{len(VERDICTS)} targets: {len(VERDICTS) - len(missed)} met, {len(missed)} missed"
    if missed:
        line += " (" + "; ".join(missed) + ")"
    return line + ". Timings depend on the machine and its load: a miss is not a test failure."


def main() -> int:
    sys.path.insert(0, str(HERE))
    # the benchmarks `from run import report`: run as a script this module is __main__, so
    # make that import find it (else their verdicts land in a second copy and go uncounted)
    sys.modules.setdefault("run", sys.modules[__name__])
    for path in sorted(HERE.glob("bench_*.py")):
        print(f"{path.stem}:", flush=True)
        spec = importlib.util.spec_from_file_location(path.stem, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        module.main()
    print(summary(), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
