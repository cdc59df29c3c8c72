"""`make bench`'s report: a pass or miss per target and a summary (timing is not a test)."""

import importlib.util
from pathlib import Path

import pytest

_SPEC = importlib.util.spec_from_file_location(
    "bench_run", Path(__file__).resolve().parents[1] / "benchmarks" / "run.py"
)
run = importlib.util.module_from_spec(_SPEC)
_SPEC.loader.exec_module(run)


@pytest.mark.parametrize(
    ("value", "unit", "target", "met"),
    [
        (59.0, "ms", "(target < 20 ms)", False),
        (0.15, "s", "(target < 200 ms)", True),  # converted: 150 ms
        (41.8, "s", "(target < 15 s)", False),
        (1.11, "x", "target > 1", True),
        (2.8e6, "trial-steps/s", "(target >= 5e6 at N = 10,000)", False),
        (1e-10, "deg", "(target <= 1e-9)", True),
        (3.0, "x", "", None),
    ],
)
def test_a_target_is_judged_in_its_unit(value, unit, target, met):
    assert run.verdict(value, unit, target) is met


def test_each_line_says_pass_or_miss_and_the_summary_counts(capsys, monkeypatch):
    monkeypatch.setattr(run, "VERDICTS", [])
    run.report("fast enough", 10.0, "ms", "(target < 20 ms)")
    run.report("too slow", 30.0, "ms", "(target < 20 ms)")
    run.report("untargeted", 1.0, "x")
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].split()[0] == "pass" and lines[1].split()[0] == "MISS"
    assert lines[2].split()[0] == "untargeted"
    assert run.summary().startswith("2 targets: 1 met, 1 missed (too slow).")


def test_the_summary_of_make_bench_counts_the_benchmarks_verdicts(tmp_path):
    """Run as a script, run.py is __main__ while the benchmarks import `run`: their verdicts
    went to a second copy and the summary read "0 targets"."""
    import shutil
    import subprocess
    import sys

    shutil.copy(_SPEC.origin, tmp_path / "run.py")
    (tmp_path / "bench_fake.py").write_text(
        "from run import report\n\n\ndef main():\n"
        '    report("quick", 10.0, "ms", "(target < 20 ms)")\n'
        '    report("slow", 30.0, "ms", "(target < 20 ms)")\n'
    )
    out = subprocess.run(
        [sys.executable, str(tmp_path / "run.py")], capture_output=True, text=True, check=True
    ).stdout
    assert "2 targets: 1 met, 1 missed (slow)." in out
