"""The scan-time model of the tactile read-out (Sec. 5.2's resolution-rate trade-off)."""

import itertools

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


# The read-out models where resolution costs time (coupled) or does not (decoupled)

T_REF = {"paper": (1 / 25 - 2e-3) / 64, "improved": (1 / 200 - 1e-3) / 64}  # 0.594 ms, 62.5 us
T_CORR = {"paper": 10e-6, "improved": 4e-6}  # the assumed per-element correction times
T_PROC = {"paper": 2e-3, "improved": 1e-3}


@pytest.mark.parametrize("model", readout.READOUT_MODELS)
@pytest.mark.parametrize(("electronics", "rate"), [("paper", 25.0), ("improved", 200.0)])
def test_both_models_give_the_papers_rates_on_the_8x8(model, electronics, rate):
    d = readout.design_readout(8, 8, 2.0, electronics, model=model)
    assert d.rate_hz == pytest.approx(rate, rel=1e-9)
    assert d.element_time_s == pytest.approx(T_REF[electronics], rel=1e-9)
    assert d.processing_time_s == pytest.approx(T_PROC[electronics], rel=1e-9)
    assert d.noise_counts == 1.0  # the reference noise (TACTILE_MODEL.noise_counts)


def test_the_correction_split_keeps_the_8x8_processing():
    for e in ("paper", "improved"):
        t_corr, t_fixed = readout.correction_times(e)
        assert t_corr == pytest.approx(T_CORR[e], rel=1e-12)
        assert t_fixed + 64 * t_corr == pytest.approx(T_PROC[e], rel=1e-12)
    assert readout.correction_times("paper")[1] == pytest.approx(1.36e-3, rel=1e-12)


@pytest.mark.parametrize("electronics", ["paper", "improved"])
def test_coupled_16x16_is_the_closed_form(electronics):
    # 1 mm elements: a = 1/4, so t_int = 16 t_ref; processing t_fixed + 256 t_corr
    t_ref, t_corr = T_REF[electronics], T_CORR[electronics]
    t_fixed = T_PROC[electronics] - 64 * t_corr
    serial = readout.design_readout(16, 16, 1.0, electronics)
    assert serial.rate_hz == pytest.approx(
        1 / (256 * t_ref * 16 + t_fixed + 256 * t_corr), rel=1e-12
    )
    assert serial.element_time_s == pytest.approx(16 * t_ref, rel=1e-12)
    assert serial.noise_counts == 1.0  # held at the reference
    rows = readout.design_readout(16, 16, 1.0, electronics, "row_parallel")
    assert rows.rate_hz == pytest.approx(1 / (16 * t_ref * 16 + t_fixed + 256 * t_corr), rel=1e-12)
    if electronics == "paper":  # 1 / (2.432 s + 3.92 ms)
        assert serial.rate_hz == pytest.approx(0.410523, rel=1e-5)


def test_decoupled_is_the_scan_time_model():
    for n in (4, 5, 8, 16, 32):
        for e in ("paper", "improved"):
            for m in readout.READOUTS:
                d = readout.design_readout(n, n, 16 / n, e, m, "decoupled")
                assert d.rate_hz == pytest.approx(readout.update_rate(n, n, e, m), rel=1e-12)
                assert d.element_time_s == pytest.approx(T_REF[e], rel=1e-12)


def test_coupled_holds_the_noise_and_scales_it_with_the_given_reference():
    for n in (4, 8, 16, 32):
        assert readout.design_readout(n, n, 16 / n).noise_counts == 1.0
        assert readout.design_readout(n, n, 16 / n, noise_counts=2.5).noise_counts == 2.5
    # a 4 mm element (a = 4) integrates t_ref / 16
    coarse = readout.design_readout(4, 4, 4.0)
    assert coarse.element_time_s == pytest.approx(T_REF["paper"] / 16, rel=1e-12)


def test_noise_at_reference_time_is_noise_ref_over_the_area_ratio():
    assert readout.noise_at_reference_time(1.0, noise_counts=1.0) == pytest.approx(4.0, rel=1e-12)
    assert readout.noise_at_reference_time(4.0, noise_counts=1.0) == pytest.approx(0.25, rel=1e-12)
    assert readout.noise_at_reference_time(2.0) == pytest.approx(1.0, rel=1e-12)
    assert readout.noise_at_reference_time(0.5, noise_counts=2.0) == pytest.approx(32.0, rel=1e-12)


@pytest.mark.parametrize("electronics", ["paper", "improved"])
@pytest.mark.parametrize("mode", readout.READOUTS)
def test_coupled_rate_falls_faster_than_decoupled_above_8(electronics, mode):
    def rates(model):
        return [
            readout.design_readout(n, n, 16 / n, electronics, mode, model).rate_hz
            for n in (8, 10, 12, 16, 24, 32)
        ]

    coupled, decoupled = rates("coupled"), rates("decoupled")
    assert coupled == sorted(coupled, reverse=True)
    ratio = [c / d for c, d in zip(coupled, decoupled, strict=True)]
    assert ratio[0] == pytest.approx(1.0, rel=1e-9)
    assert all(b < a for a, b in itertools.pairwise(ratio))  # the gap widens


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: readout.design_readout(0, 8, 2.0), "rows"),
        (lambda: readout.design_readout(8, 1025, 2.0), "cols"),
        (lambda: readout.design_readout(8, 8, 0.0), "pitch_mm"),
        (lambda: readout.design_readout(8, 8, float("nan")), "pitch_mm"),
        (lambda: readout.design_readout(8, 8, 2.0, "fast"), "electronics"),
        (lambda: readout.design_readout(8, 8, 2.0, readout="diagonal"), "readout"),
        (lambda: readout.design_readout(8, 8, 2.0, model="both"), "model"),
        (lambda: readout.design_readout(8, 8, 2.0, noise_counts=-1.0), "noise_counts"),
        (lambda: readout.noise_at_reference_time(200.0), "pitch_mm"),
        (lambda: readout.noise_at_reference_time(1.0, noise_counts="1"), "noise_counts"),
        (lambda: readout.correction_times("fast"), "electronics"),
    ],
)
def test_bad_design_input_names_the_argument(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_a_correction_share_outside_0_1_is_refused_and_any_array_calibrates():
    from dataclasses import replace

    slow = replace(TACTILE_ARRAY, correction_share=1.5)
    with pytest.raises(ValueError, match="array: the paper correction share"):
        readout.design_readout(8, 8, 2.0, array=slow)
    # the decoupled model does not use it
    assert readout.design_readout(8, 8, 2.0, model="decoupled", array=slow).rate_hz == (
        pytest.approx(25.0, rel=1e-9)
    )
    # a configured 16 x 16 at 100 Hz calibrates: its own rate at its own pitch
    hand = replace(TACTILE_ARRAY, rows=16, cols=16, pitch=1e-3, scan_rate=100.0)
    assert readout.design_readout(16, 16, 1.0, array=hand).rate_hz == pytest.approx(100.0)
    t_corr, t_fixed = readout.correction_times("paper", hand)
    assert t_corr == pytest.approx(0.32 * 2e-3 / 256) and t_fixed == pytest.approx(0.68 * 2e-3)
    with pytest.raises(TypeError, match="array"):
        readout.design_readout(8, 8, 2.0, array="paper")
