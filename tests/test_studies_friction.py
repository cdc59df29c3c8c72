"""Sec. 2 study (Figure 2): the result's data against the package, and a light plot check."""

import numpy as np
import pytest

from tactstiff import friction
from tactstiff.params import PAPER
from tactstiff.studies import friction as study
from tactstiff.studies.base import Result


@pytest.fixture(scope="module")
def fig2():
    return study.orientation_uncertainty()


def test_result_shape_and_protocol(fig2):
    assert isinstance(fig2, Result)
    assert fig2.stem == "fig2_orientation_uncertainty"
    assert fig2.ratios == study.FIG2_RATIOS
    assert fig2.mu.shape == (201,) and fig2.mu[0] == 0 and fig2.mu[-1] == 2.0
    assert fig2.limiting_orientation_deg.shape == (len(study.FIG2_RATIOS), 201)
    assert fig2.parameters == {
        "mu_max": 2.0,
        "ratios": [str(r) for r in study.FIG2_RATIOS],
        "equation": "eqs 1-2",
    }
    with pytest.raises(AttributeError):
        fig2.mu_max = 3.0  # frozen


def test_curves_equal_package_limits(fig2):
    for ratio, xi in zip(fig2.ratios, fig2.limiting_orientation_deg, strict=True):
        if np.isinf(ratio):  # point contact: the friction-cone angle
            np.testing.assert_allclose(xi, np.degrees(np.arctan(fig2.mu)), atol=1e-12)
        elif ratio == 0:  # flat jaws: zero (r_f >> d)
            assert np.abs(xi).max() < 1e-9
        else:  # d / r_f with r_f = 20 mm: only the ratio matters
            ref = friction.limiting_orientation(fig2.mu, 20.0 * ratio, 20.0)
            np.testing.assert_allclose(xi, ref, rtol=1e-12, atol=1e-12)


def test_typical_hand_marker_and_paper_band(fig2):
    assert fig2.typical_mu == PAPER.typical_mu
    assert fig2.paper_band_deg == PAPER.typical_band_deg
    assert fig2.typical_deg == pytest.approx(np.degrees(np.arctan(1 / 3)), abs=1e-12)
    lo, hi = fig2.paper_band_deg
    assert lo <= fig2.typical_deg <= hi


def test_columns_are_the_curves_ratio_major(fig2):
    cols = fig2.columns()
    assert list(cols) == ["d_over_rf", "mu", "limiting_orientation_deg"]
    n = fig2.mu.size
    assert all(len(c) == n * len(fig2.ratios) for c in cols.values())
    ratio = np.asarray(cols["d_over_rf"])
    np.testing.assert_array_equal(ratio, np.repeat(fig2.ratios, n))
    np.testing.assert_array_equal(cols["mu"], np.tile(fig2.mu, len(fig2.ratios)))
    k = fig2.ratios.index(2.0)
    rows = ratio == 2.0
    np.testing.assert_array_equal(
        np.asarray(cols["limiting_orientation_deg"])[rows], fig2.limiting_orientation_deg[k]
    )


def test_custom_inputs():
    r = study.orientation_uncertainty(mu_max=1.0, ratios=[3.0, np.inf])
    assert r.ratios == (3.0, np.inf) and r.mu[-1] == 1.0
    assert r.parameters["ratios"] == ["3.0", "inf"]
    np.testing.assert_allclose(
        r.limiting_orientation_deg[0], friction.limiting_orientation(r.mu, 3.0, 1.0)
    )


def test_plot_returns_figure_with_title_and_labels(fig2):
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    fig = fig2.plot()
    try:
        assert isinstance(fig, Figure)
        ax = fig.axes[0]
        assert "Figure 2" in ax.get_title()
        assert ax.get_xlabel() and "deg" in ax.get_ylabel()
        texts = [t.get_text() for t in ax.get_legend().texts]
        # the curves, the paper band, the typical marker and the configured hand's marker
        assert len(texts) == len(fig2.ratios) + 3
        assert any(f"{fig2.typical_deg:.1f}°" in t for t in texts)
        assert any("this hand" in t and f"{fig2.hand_deg:.1f}°" in t for t in texts)
        assert any("15–20°" in t for t in texts)
    finally:
        plt.close(fig)
    fig, ax = plt.subplots()
    try:
        assert fig2.plot(ax) is fig
    finally:
        plt.close(fig)
