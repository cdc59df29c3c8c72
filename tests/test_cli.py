"""The CLI: answers on stdout, one-line errors with exit status 2, no traceback."""

import math
import subprocess
import sys

import pytest

from tactstiff.__main__ import main


def test_limit_prints_paper_value(capsys):
    assert main(["limit", "--mu", "1", "--width", "20", "--tip-radius", "20"]) == 0
    assert "18.43 deg" in capsys.readouterr().out


def test_limit_units_do_not_change_the_ratio(capsys):
    main(["limit", "--mu", "1", "--width", "2", "--tip-radius", "2", "--units", "cm"])
    assert "18.43 deg" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv",
    [
        ["limit", "--mu", "-1", "--width", "20", "--tip-radius", "20"],
        ["limit", "--mu", "1", "--width", "0", "--tip-radius", "20"],
        ["limit", "--mu", "abc", "--width", "20", "--tip-radius", "20"],
        ["no-such-command"],
    ],
)
def test_bad_input_one_line_exit_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ")
    assert err.count("\n") == 1


def test_module_entry_point_no_traceback():
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "tactstiff",
            "limit",
            "--mu",
            "-1",
            "--width",
            "20",
            "--tip-radius",
            "20",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr == (
        "error: tactstiff limit: argument --mu: must be a finite number in [0, 1000] (got -1)\n"
    )
    assert "Traceback" not in proc.stderr


def test_help_on_every_command():
    for argv in (["--help"], ["limit", "--help"], ["figures", "--help"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 0


@pytest.mark.parametrize(
    ("command", "flag"),
    [
        ("stiffness-limit --rate 0", "--rate"),
        ("stiffness-limit --rate inf", "--rate"),
        ("stiffness-limit --rate -inf", "--rate"),
        ("stiffness-limit --rate 1e308", "--rate"),
        ("stiffness-limit --rate -1", "--rate"),
        ("stiffness-limit --rate 1000", "--rate"),
        ("stiffness-limit --rate nan", "--rate"),
        ("simulate --seed 9223372036854775808", "--seed"),
        ("simulate --gain 1e308", "--gain"),
        ("simulate --rate 100", "--rate"),
        ("touch-error --n 99999999999999", "--n"),
        ("stiffness-error --tilt 5 --tip-radius 15 --width 1e308", "--width"),
        ("stiffness-error --tilt 5 --tip-radius 15 --width -1", "--width"),
        ("stiffness-error --tilt 5 --tip-radius 15 --width 20 --decimals -1", "--decimals"),
        ("stiffness-error --tilt 5 --tip-radius 15 --width 20 --decimals 100000", "--decimals"),
        ("stiffness-error --tilt 89.9 --tip-radius 15 --width 20", "--tilt"),
        ("stiffness-error --tilt 5 --tip-radius 15 --width 20 --assumed-tilt 99", "--assumed-tilt"),
        ("budget --tilt 6 --slot-friction 1e308", "--slot-friction"),
        ("locate --arc 1 --axial 0 --force 1e30", "--force"),
        ("locate --arc 1e308 --axial 0 --force 2", "--arc"),
        ("locate --scheme peak --threshold 0.9 --arc 1 --axial 0 --force 2", "--threshold"),
    ],
)
def test_bad_flag_is_one_line_naming_the_flag(command, flag, capsys):
    assert main(command.split()) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert captured.err.startswith("error: ") and captured.err.count("\n") == 1
    assert flag in captured.err


def test_budget_without_wedging_prints_no_infinity(capsys):
    assert main(["budget", "--tilt", "2", "--slot-friction", "0.03"]) == 0
    out = capsys.readouterr().out
    assert "no tilt that fits wedges" in out and "inf" not in out


def test_an_api_error_names_the_flag(capsys):
    # 1 Hz is inside --rate's range but the stability analysis needs a rate whose period
    # divides the warm-up: the package's message comes back naming --rate, not `rates`.
    assert main(["stiffness-limit", "--rate", "1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: tactstiff stiffness-limit: --rate ") and err.count("\n") == 1


def test_an_unstable_simulation_says_so_instead_of_printing_nan(capsys):
    argv = "simulate --quiet --sensing tactile_filtered --gain 1 --rate 2.5 --no-noise"
    assert main(argv.split()) == 0
    out = capsys.readouterr().out
    assert "the grasp went unstable at t = " in out and "nan" not in out


def test_an_unstable_run_suggests_only_a_command_that_runs(capsys):
    """At 3 Hz it suggested `stiffness-limit --rate 3`, which is then refused (the period
    of 3 Hz does not divide the warm-up)."""
    argv = "simulate --quiet --sensing tactile_filtered --gain 5 --rate 3 --no-noise"
    assert main(argv.split()) == 0
    out = capsys.readouterr().out
    assert "went unstable" in out and "--rate 3" not in out
    assert "25, 50, 100, 200 Hz" in out
    assert main(["stiffness-limit", "--rate", "3"]) == 2


def test_an_unstable_run_without_touch_blames_no_tactile_rate(capsys):
    assert main("simulate --quiet --gain 1000".split()) == 0
    out = capsys.readouterr().out
    assert "went unstable" in out and "Hz" not in out.split("\n")[0]
    assert "tactile rate" not in out and "stiffness-limit" not in out


def test_a_rate_too_slow_for_one_frame_says_so(capsys):
    argv = "simulate --quiet --sensing tactile_filtered --rate 0.001 --no-noise"
    assert main(argv.split()) == 0
    assert "no tactile frame arrived" in capsys.readouterr().out


def test_the_gain_range_is_the_models(capsys):
    """argparse said (0, 100], then the model refused 1e-300 naming [1e-06, 1000]."""
    from tactstiff.simulation.physics import K_THETA_RANGE

    for gain in ("1e-300", "2000"):
        assert main(["simulate", "--gain", gain]) == 2
        err = capsys.readouterr().err
        assert f"[{K_THETA_RANGE[0]:g}, {K_THETA_RANGE[1]:g}] N m/rad" in err, err
        assert err.count("\n") == 1


def test_serial_finger_out_of_reach_names_the_flags(capsys):
    argv = "stiffness-error --tilt 0 --tip-radius 1 --width 1 --finger serial --units m"
    assert main(argv.split()) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: tactstiff stiffness-error: --tip-radius and --width put")


def test_locate_frames_reproduces_the_api_estimates(tmp_path, capsys):
    import numpy as np

    from tactstiff import io, recordings

    rec, out = tmp_path / "rec.npy", tmp_path / "est.csv"
    assert main(["locate", "--write-example", str(rec)]) == 0
    assert main(["locate", "--frames", str(rec), "--out", str(out)]) == 0
    assert "contact found in 50 of 50 frames" in capsys.readouterr().out
    api = recordings.locate_recording(recordings.read_frames(rec))
    got = io.read_csv(out)
    for name in ("arc_mm", "axial_mm", "angle_deg", "force_n"):
        # the CSV keeps 10 significant digits (io.write_csv)
        np.testing.assert_allclose(got[name], getattr(api, name), rtol=5e-10, atol=0)
    assert np.array_equal(got["found"], api.found)


@pytest.mark.parametrize("damage", ["truncate", "nan"])
def test_locate_frames_on_a_bad_file_is_one_line(tmp_path, capsys, damage):
    import numpy as np

    rec = tmp_path / "rec.npy"
    assert main(["locate", "--write-example", str(rec)]) == 0
    if damage == "truncate":
        rec.write_bytes(rec.read_bytes()[:300])
    else:
        frames = np.load(rec)
        frames[3, 2, 2] = np.nan
        np.save(rec, frames)
    capsys.readouterr()
    assert main(["locate", "--frames", str(rec), "--out", str(tmp_path / "est.csv")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and "rec.npy" in err
    assert not (tmp_path / "est.csv").exists()


def test_design_ranks_arrays_and_answers_for_the_papers(tmp_path, capfd):
    import re

    argv = ["design", "--sizes", "8", "--quiet", "--cache", str(tmp_path / "cache")]
    assert main([*argv, "--chamfer", "0.5", "--lever-arm", "45"]) == 0
    out = capfd.readouterr().out
    assert "the paper's 8 x 8 / 2 mm array at 25 Hz" in out
    line = out.strip().splitlines()[-1]
    p, low, high = map(float, re.search(r"P ([\d.]+) \[([\d.]+), ([\d.]+)\]", line).groups())
    assert low <= p <= high and "25.0 Hz" in line and "tactile_filtered" in line
    # the rerun reuses every cached chunk and prints the same answer
    assert main([*argv, "--chamfer", "0.5", "--lever-arm", "45"]) == 0
    assert capfd.readouterr().out == out


def test_design_without_the_papers_array_and_below_the_analysable_rates(capfd):
    argv = ["design", "--sizes", "32", "--quiet", "--scheduler", "inline"]
    assert main([*argv, "--chamfer", "0.5", "--lever-arm", "45"]) == 0
    out = capfd.readouterr().out
    assert out.strip().endswith("the paper's 8 x 8 array is not in this grid (--sizes 8)")
    # 32 x 32 in the coupled read-out: 0.5 mm elements integrate 256 x longer than the
    # paper's, 0.00642 Hz serially; it fails for its rate and says so
    slow = next(x for x in out.splitlines() if "paper    serial" in x)
    from tactstiff import design

    rate = design.readout_of(32, 32).rate_hz
    assert f"{rate:.3g} Hz" in slow and rate < 0.01
    assert "not analysed (below 2.5 Hz)" in slow and "nan" not in slow
    assert slow.endswith(f"{rate:.3g} Hz < 25 Hz")


def test_design_defaults_are_the_configured_task(tmp_path):
    config = tmp_path / "task.toml"
    config.write_text("[task]\nchamfer_mm = 1.25\nlever_arm_mm = 60.0\n")
    proc = subprocess.run(
        [sys.executable, "-m", "tactstiff", "design", "--config", str(config), "--help"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    text = " ".join(proc.stdout.split())
    assert "peg chamfer, mm (default 1.25)" in text and "grasp-to-tip, mm (default 60)" in text


def test_ctrl_c_is_one_line_and_exit_130(monkeypatch, capsys):
    import tactstiff.cli.app as cli

    def interrupted(args):
        raise KeyboardInterrupt

    parser = cli.build_parser()
    monkeypatch.setattr(cli, "build_parser", lambda: parser)
    parser._subparsers._group_actions[0].choices["limit"].set_defaults(func=interrupted)
    assert cli.main(["limit", "--mu", "1", "--width", "20", "--tip-radius", "20"]) == 130
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("interrupted: tactstiff limit")


def test_limit_and_stiffness_error_take_the_configured_hand(tmp_path, capsys):
    hand = tmp_path / "hand.toml"
    hand.write_text(
        "[hand]\ntip_radius_mm = 10.0\n[object]\nwidth_mm = 30.0\n"
        "[contact]\nfriction_coefficient = 0.8\n"
    )
    proc = subprocess.run(
        [sys.executable, "-m", "tactstiff", "limit", "--config", str(hand)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    # eqs 1-2 with the contact radius of the 10 mm tip: atan(0.8 * 30 / (30 + 2 * 10))
    assert f"xi_max = {math.degrees(math.atan(0.8 * 30 / 50)):.2f} deg" in proc.stdout
    assert "xi_max = 25.64 deg" in proc.stdout
    assert "--mu, --width, --tip-radius from hand" in proc.stdout
    # an explicit flag still wins, and the output says which came from where
    assert main(["limit", "--mu", "1"]) == 0
    out = capsys.readouterr().out
    assert "mu = 1," in out and "--width, --tip-radius from the paper's hand" in out
    assert main(["stiffness-error", "--tilt", "5"]) == 0
    out = capsys.readouterr().out
    assert "r_f = 15.7 mm, d = 20 mm" in out and "rows f_x, f_y, f_z in 1/mm" in out
