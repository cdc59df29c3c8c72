"""Bad input to the public API: one ValueError naming the argument and its valid range."""

import argparse
import subprocess
import sys

import numpy as np
import pytest

from tactstiff import budget, friction, grasp, insertion, simulation, stiffness, tactile, validation


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: tactile.scan_times(1e308), "duration_s"),
        (lambda: tactile.scan_times(1e12), "duration_s"),
        (lambda: tactile.scan_times(1.0, np.inf), "rate_hz"),
        (lambda: budget.success_rate(0.45, trials=10**12), "trials"),
        (lambda: budget.success_rate(0.45, trials=2.5), "trials"),
        (lambda: stiffness.in_length_unit([1, 2, 3, 4], 0.01), "E"),
        (lambda: simulation.make_trials("none", seed=2**63), "seed"),
        (lambda: simulation.make_trials("none", seed=-1), "seed"),
        (lambda: simulation.make_trials("none", seed=1.5), "seed"),
        (lambda: simulation.simulate(simulation.make_trials("none"), duration=np.inf), "duration"),
        (lambda: simulation.simulate(simulation.make_trials("none"), duration=1e7), "duration"),
        (
            lambda: simulation.simulate(simulation.make_trials("none"), record_every=1.5),
            "record_every",
        ),
        (
            lambda: simulation.squeeze(
                simulation.make_trials("none"), 8.0, duration=np.inf, rise_time=0.01
            ),
            "duration",
        ),
        (lambda: simulation.offset_for_initial_tilt(90.0), "tilt_deg"),
        (lambda: simulation.offset_for_initial_tilt(np.nan), "tilt_deg"),
        (
            lambda: simulation.squeeze(
                simulation.make_trials("none"), 95.0, duration=0.1, rise_time=0.01
            ),
            "tilt_deg",
        ),
        (
            lambda: simulation.squeeze(
                simulation.make_trials("none"), np.nan, duration=0.1, rise_time=0.01
            ),
            "tilt_deg",
        ),
        (
            lambda: simulation.squeeze(
                simulation.make_trials("none"), 8.0, duration=0.1, rise_time=0.01, force=-5.0
            ),
            "force",
        ),
        (lambda: tactile.read_raw(np.full((8, 8), np.nan), tactile.default_sensor(1)), "forces"),
        (lambda: tactile.correct(np.full((8, 8), np.nan), tactile.default_sensor(1)), "raw"),
    ],
)
def test_bad_argument_is_a_value_error_naming_it(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_summarize_names_a_trial_outside_the_run():
    run = simulation.paper_runs()
    with pytest.raises(ValueError, match=r"trial must be an integer in \[0, 65\]"):
        simulation.summarize(run, 66)


def test_integer_check():
    assert validation.integer("n", 3.0, 1, 5) == 3
    assert validation.integer("n", np.int64(5), 1, 5) == 5
    for bad in (0, 6, 2.5, float("nan"), "3", True, None):
        with pytest.raises(ValueError, match=r"n must be an integer in \[1, 5\]"):
            validation.integer("n", bad, 1, 5)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (
            lambda: friction.limiting_orientation([1.0, 2.0], [1.0, 2.0, 3.0], 1.0),
            r"mu \(shape \(2,\)\) and width \(shape \(3,\)\) do not broadcast together",
        ),
        (
            lambda: insertion.tip_lateral_error([1.0, 2.0], [0.04, 0.05, 0.06]),
            r"tilt_deg .* and lever_arm .* do not broadcast together",
        ),
        (
            lambda: grasp.grasp_map(np.zeros((2, 2)), np.ones((3, 2))),
            r"p1 .* and p2 .* do not broadcast together",
        ),
        (
            lambda: budget.wilson_interval([1, 2], [5, 5, 5]),
            r"successes .* and trials .* do not broadcast together",
        ),
    ],
)
def test_broadcast_mismatch_names_both_arguments(call, message):
    with pytest.raises(ValueError, match=message):
        call()


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: stiffness.stiffness_error(5.0, 0.015, 1e308), r"width must be a length in"),
        (lambda: stiffness.stiffness_error(5.0, 0.015, 1e-308), r"width must be a length in"),
        (lambda: stiffness.in_length_unit(np.eye(4), [1e-3, 1e-2]), r"metres_per_unit must be a"),
        (lambda: friction.limiting_orientation(1.0, 1e-308, 1.0), r"tip_radius / width must be"),
        (lambda: friction.paper_bound_friction(np.nan), r"^width must not be NaN"),
        (lambda: insertion.max_entry_tilt(0.0127, 1e-5, small_angle=[]), r"small_angle must be"),
        (lambda: insertion.check_insertion(np.array([1.0, 2.0])), r"tilt_deg must be a single"),
        (lambda: budget.budget_totals(float("nan")), r"rows must be a list"),
        (lambda: budget.success_rate(0.45, trials=10, seed=np.nan), r"seed must be an integer"),
        (lambda: budget.touch_tilt_error(2.0), r"localisation_error_rms must lie in \[0, 0.01\]"),
        (
            lambda: stiffness.stiffness_error(5.0, 0.015, 0.02, finger=np.ones((2, 3))),
            r"^finger must be one of parallel, serial \(got an array of shape \(2, 3\)\)$",
        ),
    ],
)
def test_refused_with_the_range(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_wilson_interval_holds_the_proportion_at_the_ends():
    low, high = budget.wilson_interval([0, 50], [50, 50])
    assert low[0] == 0.0 and high[1] == 1.0
    assert np.all(low <= [0.0, 1.0]) and np.all(high >= [0.0, 1.0])


# --- flags as a user types them: no abbreviation read as another flag ---------------------------


def test_no_parser_accepts_an_abbreviated_flag():
    # the class rule: argparse's prefix matching is off in every parser, so a shortened flag
    # is refused rather than read as another (``--conf`` as ``--config`` after the
    # configuration step had not seen it)
    from tactstiff.__main__ import build_parser

    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert parser.allow_abbrev is False
    assert all(p.allow_abbrev is False for p in sub.choices.values())


def test_a_shortened_or_repeated_config_is_refused_and_one_before_the_command_is_read(
    tmp_path, capsys
):
    from tactstiff.__main__ import main

    hand = tmp_path / "hand.toml"
    hand.write_text("[task]\nchamfer_mm = 2.0\n")
    for argv in (["--conf", str(hand)], ["--co", str(hand)]):
        assert main(["budget", "--tilt", "6", *argv]) == 2
        assert "unrecognized arguments: " + argv[0] in capsys.readouterr().err
    assert main(["budget", "--tilt", "6", "--config", str(hand), "--config", str(hand)]) == 2
    assert "--config given 2 times" in capsys.readouterr().err
    proc = subprocess.run(
        [sys.executable, "-m", "tactstiff", "--config", str(hand), "budget", "--tilt", "6"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0 and "allowance w + (D - d)/2 = 2.005 mm" in proc.stdout


# --- output locations: checked before computing; the committed set never overwritten -------------


@pytest.mark.parametrize(
    ("out", "message"),
    [
        ("", "an empty path"),
        ("FILE", "cannot create the folder (Not a directory)"),
        ("/proc/tactstiff", "cannot create the folder"),
        ("ROOT", "is the committed figures/"),
        # it wrote figures/figures/, figures/data/ and figures/claims.md
        ("FIGURES", "is the committed figures/"),
        ("DATA_SUB", "is inside the committed data/"),
    ],
)
def test_a_bad_out_folder_is_refused_before_any_work(tmp_path, out, message):
    from tactstiff.io import ROOT

    hand = tmp_path / "hand.toml"
    hand.write_text("[task]\nchamfer_mm = 2.0\n")
    (tmp_path / "FILE").write_text("x")
    named = {
        "FILE": str(tmp_path / "FILE"),
        "ROOT": str(ROOT),
        "FIGURES": str(ROOT / "figures"),
        "DATA_SUB": str(ROOT / "data" / "mine"),
    }
    out = named.get(out, out)
    before = {p: p.stat().st_mtime_ns for p in (ROOT / "figures").glob("*.png")}
    proc = subprocess.run(
        [sys.executable, "-m", "tactstiff", "figures", "--config", str(hand), "--out", out],
        capture_output=True,
        text=True,
        check=False,
        timeout=60,
    )
    assert proc.returncode == 2 and message in proc.stderr, proc.stderr
    assert proc.stderr.count("\n") == 1 and "[1/" not in proc.stderr  # nothing computed
    assert before == {p: p.stat().st_mtime_ns for p in (ROOT / "figures").glob("*.png")}


@pytest.mark.parametrize(
    "argv",
    [
        ["locate", "--write-example", "data/example.npy"],
        ["config", "--write", "figures/hand.toml"],
        ["design", "--cache", "data/cache"],
        ["locate", "--frames", "X.npy", "--out", "figures/estimates.csv"],
    ],
)
def test_no_write_flag_reaches_the_committed_folders_for_another_hand(tmp_path, argv):
    """Every flag that names a file or folder to write, whatever the command."""
    from tactstiff.io import ROOT

    hand = tmp_path / "hand.toml"
    hand.write_text("[task]\nchamfer_mm = 2.0\n")
    argv = [str(ROOT / a) if a.startswith(("data/", "figures/")) else a for a in argv]
    proc = subprocess.run(
        [sys.executable, "-m", "tactstiff", *argv, "--config", str(hand)],
        capture_output=True,
        text=True,
        check=False,
        timeout=60,
        cwd=tmp_path,
    )
    assert proc.returncode == 2 and "holds the paper's set" in proc.stderr, proc.stderr
    assert proc.stderr.count("\n") == 1


def test_the_pipeline_refuses_the_committed_folders_for_another_hand(tmp_path):
    from tactstiff import pipeline

    with pytest.raises(ValueError, match="holds the paper's set"):
        pipeline.check_destinations(pipeline.FIGURES_DIR, tmp_path, paper=False)
    with pytest.raises(ValueError, match="data_dir: an empty path"):
        pipeline.check_destinations(tmp_path, "", paper=True)


# --- the configuration loader's limits -----------------------------------------------------------


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[task]\nchamfer_mm = 1" + "0" * 400 + "\n", r"chamfer_mm must be a number in \[0, 20\]"),
        ("a = " + "[" * 3000 + "]" * 3000 + "\n", "nested too deep"),
        ("[task]\n" + "".join(f"k{i} = {i}\n" for i in range(20000)), "more than a configuration"),
    ],
)
def test_the_config_loader_refuses_huge_or_deep_input_in_one_line(tmp_path, text, message):
    from tactstiff import config

    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ValueError, match=message) as err:
        config.load(path)
    assert len(str(err.value)) < 300
    with pytest.raises(ValueError, match="a table of sections"):
        config.from_mapping([], "api")


@pytest.mark.parametrize(
    ("argv", "flag"),
    [
        (["--write-example", "EX", "--no-noise"], "--no-noise"),
        (["--write-example", "EX", "--threshold", "0.2"], "--threshold"),
        (["--write-example", "EX", "--scheme", "peak"], "--scheme"),
        (["--frames", "REC", "--no-noise"], "--no-noise"),
        (["--frames", "REC", "--seed", "3"], "--seed"),
    ],
)
def test_locate_refuses_options_it_would_ignore(tmp_path, capsys, argv, flag):
    from tactstiff.__main__ import main

    rec = tmp_path / "rec.npy"
    assert main(["locate", "--write-example", str(rec)]) == 0
    capsys.readouterr()
    argv = [{"EX": str(tmp_path / "ex.npy"), "REC": str(rec)}.get(a, a) for a in argv]
    assert main(["locate", *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"error: {flag} ") and err.count("\n") == 1
    assert not (tmp_path / "ex.npy").exists()


def test_a_chamfer_wider_than_the_peg_and_a_missing_peg_are_named(capsys):
    from tactstiff.__main__ import main

    assert main(["budget", "--tilt", "6", "--diameter", "1", "--chamfer", "5"]) == 2
    err = capsys.readouterr().err
    assert "--chamfer 5 mm must be less than the peg's radius 0.5 mm" in err
    assert err.count("\n") == 1
    with pytest.raises(TypeError, match=r"peg must be a tactstiff\.params\.Peg"):
        insertion.check_insertion(6, peg="a peg")


@pytest.mark.parametrize(
    ("value", "word"),
    [
        (0.5 + 1j, "a complex number"),
        (np.array([0.5 + 0j]), "a complex number"),
        (np.datetime64("2020-01-01"), "a date"),
        (np.timedelta64(3, "s"), "a time span"),
    ],
)
def test_numbers_that_are_not_real_are_refused_not_cast(value, word):
    # the class: every public function reads its numbers through validation.as_real, which
    # used to drop an imaginary part (with a ComplexWarning) and take a date as a number
    for call in (
        lambda x: validation.as_real("mu", x),
        lambda x: friction.limiting_orientation(x, 0.02, 0.0157),
        lambda x: insertion.tip_lateral_error(x, 0.045),
    ):
        with pytest.raises(ValueError, match=word):
            call(value)
    masked = np.ma.masked_array([0.5, 0.7], mask=[False, True])
    with pytest.raises(ValueError, match="not a masked array"):
        friction.limiting_orientation(masked, 0.02, 0.0157)


@pytest.mark.parametrize(
    ("target", "message"),
    [
        ("", "--write '': an empty file name"),
        ("/proc/tactstiff.toml", "/proc/tactstiff.toml: No such file or directory"),
        ("LONG", "File name too long"),
        ("DIR", "a folder is in the way"),
        ("UNDER_FILE", "Not a directory"),
    ],
)
def test_a_file_system_refusal_is_one_line_naming_the_path(tmp_path, capsys, target, message):
    from tactstiff.__main__ import main

    (tmp_path / "file").write_text("x")
    target = {
        "LONG": str(tmp_path / ("a" * 300 + ".toml")),
        "DIR": str(tmp_path),
        "UNDER_FILE": str(tmp_path / "file" / "hand.toml"),
    }.get(target, target)
    assert main(["config", "--write", target]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and ".tmp" not in err


def test_a_table_and_its_sidecar_are_written_together_or_not_at_all(tmp_path):
    from tactstiff import io

    (tmp_path / "t.json").mkdir()  # a folder where the sidecar should go
    with pytest.raises(IsADirectoryError, match="a folder is in the way"):
        io.write_csv(tmp_path / "t.csv", {"x": np.arange(3.0)}, parameters={})
    assert not (tmp_path / "t.csv").exists()  # no table without its sidecar
    assert not list(tmp_path.glob(".*.tmp"))


def test_a_zero_force_and_a_confidence_next_to_one_are_refused_not_nan():
    with pytest.raises(ValueError, match="force_n must be positive"):
        tactile.orientation_error_from_touch(force_n=0, n=10)
    with pytest.raises(ValueError, match=r"confidence must lie in \(0, 0\.999999999999\]"):
        budget.wilson_interval(5, 10, 0.9999999999999999)
    low, high = budget.wilson_interval(5, 10, budget.MAX_CONFIDENCE)
    assert 0 < low < 0.5 < high < 1


@pytest.mark.parametrize(
    "kwargs",
    [
        {"scan_rate": 200.0},
        {"hold_bias_deg": 0.1},
        {"touch_error_deg": 0.2, "hold_jitter_deg": 0.0},
    ],
)
def test_success_rate_refuses_sensing_options_without_tactile(kwargs):
    """They were accepted and ignored: an array of rates gave the no-tactile answer."""
    with pytest.raises(ValueError, match="tactile-sensing option") as err:
        budget.success_rate(0.45, trials=10, **kwargs)
    assert all(name in str(err.value) for name in kwargs)


def test_success_rate_checks_the_scan_rate_even_with_given_hold_terms():
    with pytest.raises(ValueError, match="scan_rate must be a single number"):
        budget.success_rate(
            0.45,
            tactile=True,
            trials=10,
            scan_rate=[25.0, 200.0],
            hold_bias_deg=0.0,
            hold_jitter_deg=0.0,
            touch_error_deg=0.1,
        )


def test_a_broadcast_too_large_for_memory_is_refused():
    """A 1e5 x 1e5 broadcast was a MemoryError from inside numpy."""
    with pytest.raises(ValueError, match=r"broadcast to \(100000, 100000\).*memory"):
        friction.limiting_orientation(
            np.full((100_000, 1), 0.3), np.full((1, 100_000), 0.02), 0.0157
        )


@pytest.mark.parametrize(
    ("call", "name"),
    [
        # a Python int beyond float range was an OverflowError from float()
        (lambda: insertion.lever_arm_from_paper(tilt_deg=10**400), "tilt_deg"),
        (lambda: budget.coverage_percentile(10**400), "coverage"),
        # a ragged list was numpy's "inhomogeneous shape" message, naming nothing
        (
            lambda: tactile.orientation_error_from_touch(tilt_half_range_deg=[[1.0], [1.0, 2.0]]),
            "tilt_half_range_deg",
        ),
        (lambda: tactile.analysis.touch_error_bound(percentile=[[1.0], [1.0, 2.0]]), "percentile"),
        # unchecked: a string was a TypeError from inside the arithmetic
        (lambda: __import__("tactstiff.design").design.analysable_rates("500"), "servo_rate_hz"),
        (lambda: __import__("tactstiff.design").design.analysable_rates(0.0), "servo_rate_hz"),
        # a width of 9.2e18 m passed; every other length stops at 1e6
        (lambda: budget.paper_finger_friction(width=np.uint64(2**63)), "width"),
    ],
)
def test_a_fresh_list_of_bad_numbers_is_one_named_error(call, name):
    with pytest.raises(ValueError, match=name) as err:
        call()
    assert "\n" not in str(err.value)
