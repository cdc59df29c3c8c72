"""Figure functions: files written, data consistent with the package, reruns identical."""

import numpy as np
import pytest

from tactstiff import figures, friction, io


@pytest.fixture
def outdirs(tmp_path):
    return {"figures_dir": tmp_path / "fig", "data_dir": tmp_path / "data"}


def test_figure2_writes_files_with_package_values(outdirs):
    fig = figures.figure2(**outdirs)
    ax = fig.axes[0]
    assert "Figure 2" in ax.get_title()
    assert "deg" in ax.get_ylabel() and ax.get_xlabel()
    for ext in ("png", "svg"):
        assert (outdirs["figures_dir"] / f"fig2_orientation_uncertainty.{ext}").stat().st_size > 0
    table = io.read_csv(outdirs["data_dir"] / "fig2_orientation_uncertainty.csv")
    finite = np.isfinite(table["d_over_rf"]) & (table["d_over_rf"] > 0)
    expected = friction.limiting_orientation(table["mu"][finite], table["d_over_rf"][finite], 1.0)
    np.testing.assert_allclose(table["limiting_orientation_deg"][finite], expected, rtol=1e-9)
    point = np.isinf(table["d_over_rf"])
    np.testing.assert_allclose(table["limiting_orientation_deg"][point],
                               np.degrees(np.arctan(table["mu"][point])), rtol=1e-9)  # fmt: skip


def test_figures_are_reproducible(tmp_path):
    a = {"figures_dir": tmp_path / "a", "data_dir": tmp_path / "a"}
    b = {"figures_dir": tmp_path / "b", "data_dir": tmp_path / "b"}
    figures.figure2(**a)
    figures.figure2(**b)
    for f in sorted((tmp_path / "a").iterdir()):
        assert f.read_bytes() == (tmp_path / "b" / f.name).read_bytes(), f.name
