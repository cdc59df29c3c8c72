"""The CLI: answers on stdout, one-line errors with exit status 2, no traceback."""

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
        ["limit", "--mu", "1"],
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
    assert proc.stderr == "error: mu must be >= 0 (got -1)\n"
    assert "Traceback" not in proc.stderr


def test_help_on_every_command():
    for argv in (["--help"], ["limit", "--help"], ["figures", "--help"]):
        with pytest.raises(SystemExit) as exc:
            main(argv)
        assert exc.value.code == 0
