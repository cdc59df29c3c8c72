"""Atomic writes: an interrupted write leaves the previous file intact and no debris."""

import csv
import json
import os

import numpy as np
import pytest

from tactstiff import io


def test_write_csv_round_trip_and_sidecar(tmp_path):
    path = io.write_csv(
        tmp_path / "t.csv",
        {"a": [1.0, 2.5], "b": np.array([3, 4])},
        parameters={"mu": np.float64(0.5), "shape": np.arange(2)},
    )
    back = io.read_csv(path)
    np.testing.assert_array_equal(back["a"], [1.0, 2.5])
    np.testing.assert_array_equal(back["b"], [3, 4])
    meta = json.loads((tmp_path / "t.json").read_text())
    assert meta == {"columns": ["a", "b"], "parameters": {"mu": 0.5, "shape": [0, 1]}}


def test_unequal_columns_rejected(tmp_path):
    with pytest.raises(ValueError, match="equal length"):
        io.write_csv(tmp_path / "t.csv", {"a": [1, 2], "b": [1]})


def test_interrupted_write_keeps_old_file(tmp_path, monkeypatch):
    target = tmp_path / "fig.csv"
    target.write_text("old\n")

    def boom(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        io.atomic_write_text(target, "new\n" * 1000)
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["fig.csv"]  # temp file removed


def test_text_cells_are_quoted_and_read_back(tmp_path):
    text = ["plain", "a, b", 'say "hi"', "two\nlines", "ünïcödé, µm", ""]
    path = io.write_csv(
        tmp_path / "t.csv",
        {"label": text, "x": np.arange(6) / 4, "ok": [True, False] * 3},
    )
    back = io.read_csv(path)
    assert back["label"].tolist() == text
    np.testing.assert_array_equal(back["x"], np.arange(6) / 4)
    assert back["ok"].tolist() == [True, False] * 3
    with open(path, encoding="utf-8", newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert [r["label"] for r in rows] == text and all(len(r) == 3 for r in rows)


def test_plain_numbers_are_not_quoted(tmp_path):
    path = io.write_csv(tmp_path / "t.csv", {"a": [1.5, 2.0], "b": ["x", "y"]})
    assert path.read_text(encoding="utf-8") == "a,b\n1.5,x\n2,y\n"


def test_a_malformed_file_is_one_clear_error(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n3,4,5\n", encoding="utf-8")
    with pytest.raises(ValueError, match="line 3 has 3 fields, the header 2"):
        io.read_csv(bad)


@pytest.mark.parametrize("path", sorted(io.DATA_DIR.glob("*.csv")), ids=lambda p: p.name)
def test_every_committed_csv_is_well_formed(path):
    with open(path, encoding="utf-8", newline="") as fh:
        reader = csv.DictReader(fh)
        header = reader.fieldnames
        for row in reader:
            assert None not in row and len(row) == len(header), row
    table = io.read_csv(path)
    assert list(table) == header


def _dead_pid() -> int:
    pid = 2**22 - 1
    while True:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return pid
        except PermissionError:
            pass
        pid -= 1


def test_stale_temporaries_of_a_killed_run_are_removed(tmp_path):
    target = tmp_path / "t.csv"
    stale = tmp_path / f".t.csv.{_dead_pid()}.abc123.tmp"
    live = tmp_path / f".t.csv.{os.getppid()}.def456.tmp"  # a concurrent run's, still alive
    stale.write_text("half a file")
    live.write_text("being written")
    io.atomic_write_text(target, "a\n1\n")
    assert target.read_text() == "a\n1\n"
    assert not stale.exists() and live.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([target.name, live.name])
