"""Figure regression (pytest-mpl, baseline images with an RMS tolerance).

Every figure output of :data:`tactstiff.pipeline.OUTPUTS` is computed by its study and drawn
by its plot function exactly as `make figures` draws it; with ``--mpl`` pytest-mpl renders it
to PNG and compares it with the committed baseline ``tests/figure_baselines/<test>.png`` by
the RMS difference of the pixels (0-255 scale), failing above :data:`TOLERANCE`.

Why images with a tolerance and not pixel hashes: a hash fails on one anti-aliased pixel, and
another processor moves a curve's last digits (numpy's AVX2 and AVX-512 ``sin``/``exp``
kernels round differently), so the hashes broke on a machine other than the developers'.
Text is rendered by the pinned matplotlib with its bundled DejaVu fonts and freetype
(``style="default"``), so the font stack does not vary. A real change (a moved curve, a lost
label, a changed number in a legend) is far above the tolerance: see
``test_the_tolerance_catches_a_moved_curve``. After an *intended* change, regenerate the
baselines with ``make mpl-baseline``, look at them, and commit them with the change. Without
``--mpl`` the tests only check that the figures draw.
"""

from pathlib import Path

import numpy as np
import pytest

from tactstiff import pipeline

BASELINES = Path(__file__).with_name("figure_baselines")
TOLERANCE = 1.0
"""Largest RMS pixel difference (0-255 scale) from the baseline. Measured between this
machine's default code paths and numpy without AVX-512 (``NPY_DISABLE_CPU_FEATURES``), numba
for a generic CPU and one thread: 0.0 for all 16 figures. Measured on Figure 2: a curve moved
by 0.2 % of the axis height gives 7.2, one character added to an axis label 7.0."""
compare = pytest.mark.mpl_image_compare(
    baseline_dir=str(BASELINES),
    tolerance=TOLERANCE,
    style="default",
    deterministic=True,
    savefig_kwargs={"dpi": 100},
)
FIGURES = [name for name, out in pipeline.DEFAULT_OUTPUTS.items() if out.files == "figure"]
_RESULTS: dict = {}  # one computation of each study for the whole module


@compare
@pytest.mark.parametrize("name", FIGURES)
def test_figure(name):
    return pipeline.compute(name, _RESULTS).plot()


def _pixels(fig):
    import io

    from matplotlib import image

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    buf.seek(0)
    return (image.imread(buf)[..., :3] * 255).astype(float)


def _rms(a, b) -> float:
    from matplotlib.testing.compare import calculate_rms

    return float(calculate_rms(a, b))


def test_the_tolerance_catches_a_moved_curve_and_a_changed_label():
    import matplotlib.pyplot as plt

    with plt.style.context("default"):
        fig = pipeline.compute("fig2_orientation_uncertainty", _RESULTS).plot()
        ax = fig.axes[0]
        base = _pixels(fig)
        assert _rms(base, _pixels(fig)) == 0  # exact: the same figure rendered twice
        line = max(ax.get_lines(), key=lambda ln: len(ln.get_xdata()))
        y = line.get_ydata().copy()
        span = float(np.ptp(ax.get_ylim()))
        line.set_ydata(y + 0.01 * span)  # one per cent of the axis height
        moved = _rms(base, _pixels(fig))
        line.set_ydata(y)
        ax.set_xlabel(ax.get_xlabel() + "8")  # one character more in a label
        relabelled = _rms(base, _pixels(fig))
        plt.close(fig)
    assert moved > 2 * TOLERANCE
    assert relabelled > TOLERANCE
