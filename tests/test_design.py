"""The design study's point evaluation: rates, localisation, stiffness limit, success."""

import math

import numpy as np
import pytest

from tactstiff import design
from tactstiff.params import FINGERTIP, MM
from tactstiff.simulation import max_stable_stiffness
from tactstiff.studies.design import DesignTradeoff, design_points

PAPER_ARRAY = {
    "rows": 8,
    "cols": 8,
    "electronics": "paper",
    "readout": "serial",
    "scheme": "tactile_filtered",
    "chamfer_mm": 0.5,
    "lever_arm_mm": 45.0,
}


def test_analysable_rates_hold_the_papers_and_round_down():
    rates = design.analysable_rates()
    assert {25.0, 50.0, 100.0, 200.0, 500.0, 2.5} <= set(rates)
    assert design.analysis_rate(25.0) == 25.0
    assert design.analysis_rate(148.15) == 125.0  # 148 Hz is analysed at 125 Hz (slower)
    assert design.analysis_rate(666.7) == 500.0  # the servo rate caps it
    assert math.isnan(design.analysis_rate(1.6))


@pytest.fixture(scope="module")
def paper_point():
    return design.evaluate(PAPER_ARRAY)


def test_the_papers_array_at_25_hz(paper_point):
    r = paper_point
    assert r["rate_hz"] == pytest.approx(25.0, rel=1e-12)
    assert r["analysis_rate_hz"] == 25.0 and r["pitch_mm"] == 2.0 and r["elements"] == 64
    limits = max_stable_stiffness(("tactile_filtered",), (25.0,))
    assert r["k_max"] == float(limits.k_max[0, 0])
    # touch error: the arc RMS on the sensing radius, averaged over two fingers (Sec. 3.3)
    closed = math.degrees(r["arc_rms_mm"] * MM / FINGERTIP.sensor_radius) / math.sqrt(2)
    assert r["touch_tilt_deg"] == pytest.approx(closed, rel=1e-12)
    assert r["arc_rms_low_mm"] <= r["arc_rms_mm"] <= r["arc_rms_high_mm"]
    assert r["arc_p95_low_mm"] <= r["arc_p95_mm"] <= r["arc_p95_high_mm"]
    assert r["seeds"] == design.SEEDS == 32
    assert r["p_low"] <= r["p_success_touch_only"] <= r["p_high"]
    assert math.isnan(r["p_success"]) and math.isnan(r["hold_bias_deg"])  # no hold asked
    # the paper's 8 x 8 over +-6 mm: near Sec. 4.2's 0.05 mm central value, far below the pitch
    assert 0.02 < r["arc_rms_mm"] < 0.2


def test_electronics_share_the_contacts_of_one_array(paper_point):
    improved = design.evaluate({**PAPER_ARRAY, "electronics": "improved"})
    assert improved["rate_hz"] == pytest.approx(200.0, rel=1e-12)
    assert improved["arc_rms_mm"] == paper_point["arc_rms_mm"]  # common random numbers
    assert improved["p_success_touch_only"] == paper_point["p_success_touch_only"]


@pytest.mark.parametrize(
    ("change", "name"),
    [({"rows": 1}, "rows"), ({"electronics": "fast"}, "electronics"), ({"scheme": "x"}, "scheme")],
)
def test_a_bad_point_names_the_key(change, name):
    with pytest.raises(ValueError, match=name):
        design.evaluate({**PAPER_ARRAY, **change})


def test_ranking_and_the_papers_entry():
    points = design_points((4, 8))
    rows = []
    for p in points:  # a synthetic table: success grows with elements, 8 x 8 paper meets
        meets = p["rows"] == 8
        rows.append(
            {
                **p,
                "elements": p["rows"] * p["cols"],
                "pitch_mm": 16 / p["rows"],
                "rate_hz": 25.0 if p["electronics"] == "paper" else 200.0,
                "touch_tilt_deg": 0.3,
                "p_success_touch_only": 0.97 if meets else 0.5,
                "p_success": float("nan"),
                "p_low": 0.96 if meets else 0.45,
                "p_high": 0.98 if meets else 0.55,
                "k_max": 0.3,
                "k_unstable": 0.31,
            }
        )
    table = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    result = DesignTradeoff(table, 0.95, 0.5, 45.0, {})
    ranked = result.ranked()
    assert {(d["rows"], d["electronics"]) for d in ranked} == {(8, "paper"), (8, "improved")}
    assert ranked[0]["rate_hz"] == 200.0  # same elements: the faster first
    paper = result.design(8, 8, "paper")
    assert paper["meets"] and set(paper["k_max"]) == {
        "tactile_filtered",
        "tactile_interpolated",
        "model",
    }
    assert not result.design(4, 4, "paper")["meets"]
    # the 4 x 4 arrays have fewer elements, the 8 x 8 improved the rate and P: both fronts
    front = {(d["rows"], d["electronics"]) for d in result.pareto()}
    assert (8, "improved") in front and (4, "improved") in front
    assert (8, "paper") not in front  # the improved 8 x 8 beats it on rate, ties on the rest


def test_the_hold_error_lowers_or_keeps_the_success():
    # at 25 Hz the hold replicates are the paper runs' (computed once per session)
    r = design.evaluate({**PAPER_ARRAY, "hold": True})
    assert r["analysis_rate_hz"] == 25.0
    bias, jitter = design.hold_terms(25.0)
    assert (r["hold_bias_deg"], r["hold_jitter_deg"]) == (bias, jitter)
    assert abs(bias) < 0.5 and 0 < jitter < 0.1  # small beside the 0.35 deg touch error
    assert r["p_low"] <= r["p_success"] <= r["p_high"]
    # the same grasps (common random numbers): adding an error cannot help much
    assert r["p_success"] <= r["p_success_touch_only"] + 0.01


def test_finer_arrays_localise_better_over_the_same_contacts():
    errors = [
        design.localisation(n, n, (0,))["arc_rms_mm"] for n in (4, 8, 16)
    ]  # one seed for all: the same contact positions (the draws come first)
    assert errors[0] > errors[1] > errors[2]
