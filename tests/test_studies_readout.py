"""The read-out model study (Sec. 5.2): its table, its sidecar and its figure."""

import json

import matplotlib
import numpy as np
import pytest

from tactstiff.studies import readout as study
from tactstiff.studies.base import Result
from tactstiff.tactile import readout

matplotlib.use("Agg")


@pytest.fixture(scope="module")
def result():
    return study.readout_model()


def test_the_columns_are_equal_length_one_row_per_size_electronics_readout(result):
    cols = result.columns()
    assert tuple(cols) == study.COLUMNS
    # the rate and noise of both models, per size, electronics and read-out
    assert {"rate_coupled_hz", "rate_decoupled_hz", "noise_coupled_counts"} <= set(cols)
    lengths = {k: np.shape(c) for k, c in cols.items()}
    assert set(lengths.values()) == {(len(study.SIZES) * 2 * 2,)}, lengths
    assert isinstance(result, Result) and result.stem == "readout_model"
    json.dumps(result.parameters)  # a JSON sidecar


def test_the_rows_are_the_model(result):
    t = result.columns()
    np.testing.assert_allclose(t["pitch_mm"], 16.0 / t["n"], rtol=1e-12)
    np.testing.assert_array_equal(t["noise_coupled_counts"], 1.0)
    np.testing.assert_allclose(
        t["noise_at_reference_time_counts"], (t["n"] / 8.0) ** 2, rtol=1e-12
    )  # noise_ref / a, a = (2 mm / pitch)**-2 = (8 / n)**2
    at8 = t["n"] == 8
    np.testing.assert_allclose(t["rate_coupled_hz"][at8], t["rate_decoupled_hz"][at8], rtol=1e-9)
    for i in np.flatnonzero(t["n"] == 16):
        e, m = str(t["electronics"][i]), str(t["readout"][i])
        d = readout.design_readout(16, 16, 1.0, e, m)
        assert t["rate_coupled_hz"][i] == pytest.approx(d.rate_hz, rel=1e-12)
        assert t["rate_decoupled_hz"][i] == pytest.approx(readout.update_rate(16, 16, e, m))
        assert t["element_time_coupled_us"][i] == pytest.approx(d.element_time_s * 1e6)
    n, rate = result.curve("paper", "serial", "rate_coupled_hz")
    assert list(n) == sorted(study.SIZES)
    assert rate[list(n).index(8)] == pytest.approx(25.0, rel=1e-9)


def test_bad_sizes_name_the_argument():
    for bad in ([], [1, 8], [8, 8], [2.5], "8"):
        with pytest.raises(ValueError, match="sizes"):
            study.readout_model(bad)


def test_the_plot_has_two_labelled_panels(result):
    import matplotlib.pyplot as plt

    fig = result.plot()
    try:
        axes = fig.axes
        assert len(axes) == 2
        assert "Hz" in axes[0].get_ylabel() and "counts" in axes[1].get_ylabel()
        assert axes[0].get_yscale() == "log" and axes[0].get_xscale() == "log"
        assert all(ax.get_legend() is not None for ax in axes)
        assert "Sec. 5.2" in fig.get_suptitle()
    finally:
        plt.close(fig)
    fig, pair = plt.subplots(1, 2)
    try:
        assert result.plot(pair) is fig
        with pytest.raises(ValueError, match="2 axes"):
            result.plot([pair[0]])
    finally:
        plt.close(fig)
