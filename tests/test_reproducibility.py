"""The data check: what agrees within which tolerance, and what must be identical."""

import json
import shutil

import pytest

from tactstiff import io, reproducibility
from tactstiff.__main__ import main


def _write(path, text):
    path.write_text(text, encoding="utf-8")
    return path


@pytest.fixture
def folders(tmp_path):
    a, b = tmp_path / "committed", tmp_path / "fresh"
    a.mkdir()
    b.mkdir()
    return a, b


def _check(folders, name, committed, fresh):
    a, b = folders
    _write(a / name, committed)
    _write(b / name, fresh)
    return reproducibility.compare_data(a, b)


def test_last_digit_noise_and_zero_noise_agree(folders):
    committed = "x,y,case\n0.9870145708,1.758866985e-17,a\n0.5,0.002,b\n"
    fresh = "x,y,case\n0.9870145793,-3.1e-16,a\n0.5,0.002,b\n"  # 8.6e-9 relative; zero noise
    assert _check(folders, "t.csv", committed, fresh).ok


def test_a_real_change_text_change_or_redrawn_monte_carlo_fails(folders):
    moved = _check(folders, "t.csv", "x\n1.0\n", "x\n1.00001\n")  # 1e-5 relative
    assert not moved.ok and "tolerance" in moved.files[0].mismatches[0]
    text = _check(folders, "t.csv", "case,x\na,1\n", "case,x\nb,1\n")
    assert not text.ok
    # a re-drawn Monte Carlo probability moves by ~1e-5 at least: refused (1e-9)
    redrawn = _check(folders, "t.csv", "probability\n0.99848\n", "probability\n0.99847\n")
    assert not redrawn.ok and "Monte Carlo" in redrawn.files[0].mismatches[0]


def test_period_map_eigenvalues_get_their_looser_tolerance(folders):
    ok = _check(
        folders, "t.csv", "unstable_mode_hz\n0.5187434362\n", "unstable_mode_hz\n0.5187490613\n"
    )
    assert ok.ok
    far = _check(folders, "t.csv", "unstable_mode_hz\n0.5187\n", "unstable_mode_hz\n0.5197\n")
    assert not far.ok


def test_json_numbers_keys_and_monte_carlo_branches(folders):
    a = {"parameters": {"monte_carlo": {"tactile": [0.99848, 0.9982, 0.9987]}, "mu": 0.45}}
    b = json.loads(json.dumps(a))
    b["parameters"]["mu"] = 0.45 * (1 + 1e-9)
    assert _check(folders, "t.json", json.dumps(a), json.dumps(b)).ok
    b["parameters"]["monte_carlo"]["tactile"][0] = 0.99847
    assert not _check(folders, "t.json", json.dumps(a), json.dumps(b)).ok
    b = json.loads(json.dumps(a))
    b["parameters"]["extra"] = 1
    assert not _check(folders, "t.json", json.dumps(a), json.dumps(b)).ok


def test_printed_numbers_in_text_move_by_one_in_their_last_digit_at_most(folders):
    assert _check(folders, "t.md", "| 0.463 mm |\n", "| 0.464 mm |\n").ok
    assert not _check(folders, "t.md", "| 0.463 mm |\n", "| 0.465 mm |\n").ok
    assert not _check(folders, "t.md", "| 0.463 mm |\n", "| 0.463 cm |\n").ok


def test_a_missing_file_is_a_mismatch(folders):
    a, b = folders
    _write(a / "only.csv", "x\n1\n")
    check = reproducibility.compare_data(a, b)
    assert not check.ok and "no regenerated file" in check.files[0].mismatches[0]


def test_the_committed_data_agree_with_themselves_and_the_cli_exits_1_on_a_redraw(tmp_path, capsys):
    fresh = tmp_path / "data"
    shutil.copytree(io.DATA_DIR, fresh)
    assert main(["check-data", "--regenerated", str(fresh)]) == 0
    assert "every file within tolerance" in capsys.readouterr().out
    path = fresh / "sec52_insertion_success.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    row = lines[1].split(",")
    j = header.index("probability")
    row[j] = repr(float(row[j]) + 1e-4)
    path.write_text("\n".join([lines[0], ",".join(row), *lines[2:]]) + "\n")
    assert main(["check-data", "--regenerated", str(fresh)]) == 1
    out = capsys.readouterr().out
    assert "FAILS sec52_insertion_success.csv" in out and "1 files outside tolerance" in out


def test_check_data_names_a_missing_folder(capsys):
    assert main(["check-data", "--regenerated", "/nonexistent/folder"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--regenerated /nonexistent/folder" in err[0]


def test_the_committed_sensitivity_nominal_matches_a_fresh_computation():
    check = reproducibility.check_sensitivity(io.DATA_DIR)
    assert check is not None and check.ok, check.mismatches if check else "not committed"
    from tactstiff import sensitivity

    assert check.cells == len(sensitivity.HEADLINES)  # every headline compared
