"""Atomic writes: an interrupted write leaves the previous file intact and no debris."""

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
