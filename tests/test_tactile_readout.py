"""The scan-time model of the tactile read-out (Sec. 5.2's resolution-rate trade-off)."""

import pytest

from tactstiff.params import TACTILE_ARRAY
from tactstiff.tactile import readout


def test_calibration_reproduces_the_papers_rates():
    # the paper: 25 Hz today, 200 Hz for the improved version, on the 8 x 8 array (Sec. 5.2)
    assert readout.update_rate(8, 8, "paper") == pytest.approx(TACTILE_ARRAY.scan_rate, rel=1e-12)
    assert readout.update_rate(8, 8, "improved") == pytest.approx(200.0, rel=1e-12)
    e = readout.calibrated("paper")
    assert 64 * e.element_time + e.processing_time == pytest.approx(1 / 25, rel=1e-12)


def test_rate_falls_with_resolution_and_row_parallel_reads_faster():
    serial = [readout.update_rate(n, n) for n in (4, 8, 16, 32)]
    assert serial == sorted(serial, reverse=True)
    e = readout.calibrated("paper")
    # 16 x 16 serial: 256 elements; row-parallel: 16 conversions (closed form)
    assert readout.update_rate(16, 16) == pytest.approx(1 / (256 * e.element_time + 2e-3))
    assert readout.update_rate(16, 16, readout="row_parallel") == pytest.approx(
        1 / (16 * e.element_time + 2e-3)
    )


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: readout.update_rate(0, 8), "rows"),
        (lambda: readout.update_rate(8, 2.5), "cols"),
        (lambda: readout.update_rate(8, 8, "fast"), "electronics"),
        (lambda: readout.update_rate(8, 8, readout="diagonal"), "readout"),
    ],
)
def test_bad_input_names_the_argument(call, name):
    with pytest.raises(ValueError, match=name):
        call()
