"""The design study's point evaluation: rates, localisation, stiffness limit, success."""

import itertools
import math

import numpy as np
import pytest
from scipy import stats

from tactstiff import budget, design, design_localisation
from tactstiff.params import FINGERTIP, MM
from tactstiff.simulation import max_stable_stiffness
from tactstiff.studies.design import (
    FIGURE_SIZES,
    TARGET,
    DesignTradeoff,
    design_points,
    design_tradeoff_figure,
)
from tactstiff.sweep import canonical_json, run_sweep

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
    p = r["p_touch_only"]
    assert r["p_touch_only_seeds_t_low"] <= p <= r["p_touch_only_seeds_t_high"]
    assert r["p_touch_only_wilson_low"] <= p <= r["p_touch_only_wilson_high"]
    assert r["p_success"] == p  # no hold asked: the reported P is the touch-only one
    assert r["p_hull_low"] == min(r["p_touch_only_seeds_t_low"], r["p_touch_only_wilson_low"])
    assert r["p_hull_high"] == max(r["p_touch_only_seeds_t_high"], r["p_touch_only_wilson_high"])
    assert math.isnan(r["p_with_hold"]) and math.isnan(r["hold_deflection_deg"])
    assert r["threshold"] == design.calibrated_threshold(8, 8)
    assert r["noise_counts"] == 1.0  # the coupled read-out holds the paper's noise
    # the paper's 8 x 8 over +-6 mm: near Sec. 4.2's 0.05 mm central value, far below the pitch
    assert 0.02 < r["arc_rms_mm"] < 0.2


def test_electronics_share_the_contacts_of_one_array(paper_point):
    improved = design.evaluate({**PAPER_ARRAY, "electronics": "improved"})
    assert improved["rate_hz"] == pytest.approx(200.0, rel=1e-12)
    assert improved["arc_rms_mm"] == paper_point["arc_rms_mm"]  # common random numbers
    assert improved["p_touch_only"] == paper_point["p_touch_only"]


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
                "found_fraction": 1.0,
                "threshold": 0.25,
                "noise_counts": 1.0,
                "analysis_rate_hz": 25.0 if p["electronics"] == "paper" else 200.0,
                "p_success": 0.97 if meets else 0.5,
                "p_with_hold": float("nan"),
                "p_hull_low": 0.96 if meets else 0.45,
                "p_hull_high": 0.98 if meets else 0.55,
                "k_max": 0.3,
                "k_unstable": 0.31,
            }
        )
    table = {k: np.array([r[k] for r in rows]) for k in rows[0]}
    result = DesignTradeoff(table, 0.95, 0.5, 45.0, {}, {})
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
    # the front is over the designs that meet the task only: the failing 4 x 4 arrays have
    # fewer elements but are not on it; among the meeting 8 x 8 the improved dominates
    front = {(d["rows"], d["electronics"]) for d in result.pareto()}
    assert front == {(8, "improved")}
    assert (8, "paper") not in front  # the improved 8 x 8 beats it on rate, ties on the rest


def test_the_hold_error_lowers_or_keeps_the_success():
    # at 25 Hz the hold replicates are the paper runs' (computed once per session)
    r = design.evaluate({**PAPER_ARRAY, "hold": True})
    assert r["analysis_rate_hz"] == 25.0
    replicates = design.hold_terms(25.0)
    assert len(replicates) == design.HOLD_REPLICATES
    deflection, jitter = (np.mean(x) for x in zip(*replicates, strict=True))
    assert r["hold_deflection_deg"] == pytest.approx(deflection, abs=1e-12)
    assert r["hold_jitter_deg"] == pytest.approx(jitter, abs=1e-12)
    # the deflection (calculated - desired) is the squeeze couple's closed form at the held
    # state (margins.calculated_offset_deg), within 0.02 deg; the tactile estimate's own
    # error is left out, so the touch error is counted once
    from tactstiff.simulation import ArraySensor, hold_error

    sensor = ArraySensor(design_localisation.design_array(8, 8), design.sensor_model(8, 8))
    h = hold_error(25.0, replicates=design.HOLD_REPLICATES, sensor=sensor)
    assert deflection == pytest.approx(h.deflection_predicted_deg, abs=0.02)
    assert deflection == pytest.approx(h.bias_deg - h.estimate_error_deg, abs=1e-9)
    assert abs(deflection) < 0.5 and 0 < jitter < 0.1
    assert r["p_hull_low"] <= r["p_with_hold"] <= r["p_hull_high"]
    assert r["p_success"] == r["p_with_hold"]
    # the same grasps (common random numbers): adding an error cannot help much
    assert r["p_with_hold"] <= r["p_touch_only"] + 0.01


def test_finer_arrays_localise_better_over_the_same_contacts():
    errors = [
        design.localisation(n, n, (0,))["arc_rms_mm"] for n in (4, 8, 16)
    ]  # one seed for all: the same contact positions (the draws come first)
    assert errors[0] > errors[1] > errors[2]


def test_the_study_rates_round_down_to_the_sec52_rates_and_the_servo():
    assert design.study_rates() == (25.0, 50.0, 100.0, 200.0, 500.0)
    assert design.analysis_rate(148.15, "study") == 100.0
    assert design.analysis_rate(666.7, "study") == 500.0
    assert math.isnan(design.analysis_rate(24.9, "study"))  # nothing analysed below 25 Hz
    with pytest.raises(ValueError, match="rates"):
        design.analysis_rate(25.0, "coarse")


def test_success_interval_is_the_hull_of_the_seeds_t_and_wilson():
    s = design.insertion_success(5, 5)  # the touch error there sits on the chamfer's edge
    n = len(s.per_seed)
    assert n == design.SEEDS and s.trials == design.SUCCESS_TRIALS
    per_seed = np.array(s.per_seed)
    assert s.probability == pytest.approx(per_seed.mean(), rel=1e-12)
    half = stats.t.ppf(0.975, n - 1) * per_seed.std(ddof=1) / math.sqrt(n)
    assert s.seeds_t == pytest.approx((per_seed.mean() - half, per_seed.mean() + half), rel=1e-9)
    pooled = np.round(per_seed * s.trials).sum()
    low, high = budget.wilson_interval(pooled, n * s.trials)
    assert s.wilson == pytest.approx((float(low), float(high)), rel=1e-12)
    assert (s.low, s.high) == (min(s.seeds_t[0], s.wilson[0]), max(s.seeds_t[1], s.wilson[1]))
    # the sensor seeds' spread of the touch error dominates the grasp sampling here: the
    # Wilson interval alone (the former report) would be several times too narrow
    assert s.seeds_t[1] - s.seeds_t[0] > 3 * (s.wilson[1] - s.wilson[0])
    assert np.ptp(s.touch_deg) > 0.01


def test_success_at_a_saturated_array_keeps_a_wilson_width():
    s = design.insertion_success(24, 24)
    assert s.seeds_t[1] - s.seeds_t[0] < 1e-4  # every seed (nearly) always succeeds
    assert s.low < s.probability <= s.high <= 1.0 and s.low == s.wilson[0] < 1.0


def test_closed_form_success_matches_the_monte_carlo():
    mu = budget.friction.configured_friction()
    for sigma in (0.2, 0.35, 0.6):  # degrees: across the chamfer's 0.64 deg allowance
        mc = budget.success_rate(
            mu,
            tactile=True,
            trials=200_000,
            seed=3,
            touch_error_deg=sigma,
            hold_bias_deg=0.0,
            hold_jitter_deg=0.0,
        )
        exact = design.touch_success_exact(sigma)
        # within 3.29 standard errors (the 99.9 % band: a correct Monte Carlo fails one
        # seed in a thousand per sigma; the 95 % band fails one in seven over three sigmas)
        se = np.sqrt(exact * (1 - exact) / 200_000)
        assert abs(float(mc.probability) - exact) <= 3.29 * se, sigma
    # limits: a tiny touch error always crosses (positioning 0.1 mm < 0.505 mm allowance)
    assert design.touch_success_exact(1e-6) == pytest.approx(1.0, abs=1e-12)
    # P falls with the touch error
    values = [design.touch_success_exact(x) for x in (0.1, 0.2, 0.4, 0.8)]
    assert values == sorted(values, reverse=True) and values[-1] < 0.6
    with pytest.raises(ValueError, match="touch_error_deg"):
        design.touch_success_exact(0.0)


def test_known_limits_give_the_rows_computed_alone():
    limits = max_stable_stiffness(("tactile_filtered",), (25.0,))
    known = design.known_limits(limits)
    assert known == {("tactile_filtered", 25.0): design.stiffness_limit("tactile_filtered", 25.0)}
    alone = canonical_json(design.evaluate(PAPER_ARRAY))
    assert canonical_json(design.evaluate(PAPER_ARRAY, limits=known)) == alone
    sentinel = {("tactile_filtered", 25.0): (0.125, 0.25)}  # a given pair is used, not redone
    row = design.evaluate(PAPER_ARRAY, limits=sentinel)
    assert (row["k_max"], row["k_unstable"]) == (0.125, 0.25)
    with pytest.raises(ValueError, match="limits"):
        design.known_limits({"k": 1})


def test_inline_rows_are_bit_identical_to_a_one_worker_cluster():
    points = design_points(
        (6, 8), schemes=("tactile_filtered",), readouts=("serial",), stiffness_rates="study"
    )
    kw = {"chunk_size": 2, "progress": False}
    inline = run_sweep(design.evaluate, points, scheduler="inline", **kw)
    cluster = run_sweep(design.evaluate, points, workers=1, **kw)
    assert cluster.scheduler == "LocalCluster(1 worker)" and inline.scheduler.startswith("inline")
    assert canonical_json(inline.rows) == canonical_json(cluster.rows)
    # the coupled read-out: the 6 x 6's larger elements integrate shorter (118 and 625 Hz,
    # analysed at 100 and 500 Hz); the 8 x 8 is the calibration (25 and 200 Hz)
    expected = [
        design.analysis_rate(design.readout_of(n, n, e).rate_hz, "study")
        for n in (6, 8)
        for e in ("paper", "improved")
    ]
    assert [r["analysis_rate_hz"] for r in inline.rows] == expected == [100.0, 500.0, 25.0, 200.0]


@pytest.fixture(scope="module")
def figure_result():
    return design_tradeoff_figure()


def test_the_figure_study(figure_result):
    r = figure_result
    assert sorted({d["rows"] for d in r.designs()}) == list(FIGURE_SIZES)
    assert set(r.table["scheme"]) == {"tactile_filtered"}
    assert set(r.table["stiffness_rates"]) == {"study"}
    smap = r.stiffness_map
    np.testing.assert_array_equal(smap["rates_hz"], design.study_rates())
    expected = [design.stiffness_limit("tactile_filtered", x)[0] for x in design.study_rates()]
    np.testing.assert_array_equal(smap["k_max"], expected)
    assert np.all(np.diff(smap["k_max"]) > 0)  # scheme (a): stiffer with every faster rate
    paper, improved = r.design(8, 8, "paper"), r.design(8, 8, "improved")
    assert paper["rate_hz"] == pytest.approx(25.0) and improved["rate_hz"] == pytest.approx(200.0)
    s88 = design.insertion_success(8, 8)
    assert paper["p"] == s88.probability and paper["meets"] == (s88.low >= TARGET)
    assert paper["k_max"]["tactile_filtered"] == smap["k_max"][0]
    assert improved["k_max"]["tactile_filtered"] == smap["k_max"][3]
    ranked = r.ranked()
    # the smallest meeting array is the closed form's too (claim design-smallest-array)
    exact = [
        n
        for n in FIGURE_SIZES
        if np.mean(
            [design.touch_success_exact(t) for t in design.insertion_success(n, n).touch_deg]
        )
        >= TARGET
    ]
    assert ranked[0]["rows"] == exact[0] and ranked[0]["readout"] == "row_parallel"
    assert not r.design(4, 4, "paper")["meets"]
    # each curve is the scan-time model: it passes through its arrays' rates
    n, rate = r.curves["paper serial"]
    assert np.interp(np.log(8.0), np.log(n), np.log(rate)) == pytest.approx(np.log(25.0), 1e-3)
    front = r.pareto()
    assert {d["electronics"] for d in front} == {"improved"}  # the fast electronics dominate
    assert r.parameters["p_interval"].startswith("p_hull_low/high: the hull")


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: design_points((8,), schemes=("fast",)), "schemes"),
        (lambda: design_points((8,), schemes=()), "schemes"),
        (lambda: design_points((8,), readouts=("serial", "serial")), "readouts"),
        (lambda: design_points((8,), stiffness_rates="all"), "stiffness_rates"),
        (lambda: design.insertion_success(1, 8), r"n_rows must be an integer in \[2, 64\]"),
        (lambda: design.insertion_success(8, 8, chamfer_mm=-1), "chamfer_mm"),
        (lambda: design.insertion_success(8, 8, hold_jitter_deg=-0.1), "hold_jitter_deg"),
        (lambda: design.evaluate({**PAPER_ARRAY, "stiffness_rates": "x"}), "stiffness_rates"),
        (lambda: design.evaluate(PAPER_ARRAY, limits=[1]), "limits"),
    ],
)
def test_bad_design_inputs_name_the_parameter(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_limits_and_a_cache_are_refused_together(tmp_path):
    from tactstiff.studies.design import design_tradeoff

    limits = max_stable_stiffness(("tactile_filtered",), (25.0,))
    with pytest.raises(ValueError, match="limits and cache_dir"):
        design_tradeoff((8,), limits=limits, cache_dir=str(tmp_path), scheduler="inline")


def test_elements_fill_the_pitch_and_the_electronics_assumption_matters_only_for_fine_arrays():
    paper = design.sensor_model(8, 8)
    assert paper == design.sensor_model(8, 8, "force")  # the paper's array: both the same
    assert design.sensor_model(16, 16).element_width == pytest.approx(1e-3)
    assert design.sensor_model(16, 16).full_scale_force == pytest.approx(0.25)  # area 1/4
    s = design.electronics_sensitivity((8, 24), seeds=2)
    assert s["arc_rms_pressure_mm"][0] == s["arc_rms_force_mm"][0]  # identical models at 8 x 8
    assert s["found_pressure"][1] == 1.0 and s["found_force"][1] < 0.5  # 0.67 mm elements
    assert s["arc_rms_pressure_mm"][1] < s["arc_rms_pressure_mm"][0] / 2
    with pytest.raises(ValueError, match="electronics_scale"):
        design.sensor_model(8, 8, "current")


def test_a_configured_design_sweep_gives_the_same_rows_inline_and_on_workers(tmp_path):
    """The configuration travels with each point (tactstiff.tasks): a worker process
    computes for the caller's hand, not the paper's."""
    import subprocess
    import sys

    cfg = tmp_path / "noise2.toml"
    cfg.write_text("[sensor]\nnoise_counts = 2.0\n")

    def rows(*args):
        out = subprocess.run(
            [sys.executable, "-m", "tactstiff", "design", "--sizes", "5", *args],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        return sorted(line for line in out.splitlines() if " x " in line and " P " in line)

    inline = rows("--config", str(cfg), "--scheduler", "inline")
    workers = rows("--config", str(cfg), "--workers", "1")
    paper = rows("--scheduler", "inline")
    assert inline and inline == workers
    assert inline != paper  # the louder read-out localises worse: another P


def test_each_design_is_localised_at_its_own_calibrated_threshold():
    # the rule, recomputed: the threshold of THRESHOLDS with the smallest mean arc RMS over
    # the calibration seeds, which are apart from the evaluation seeds
    for n in (4, 8):
        seeds = design_localisation._calibration_seeds(n, n)
        assert not set(seeds) & set(design_localisation.evaluation_seeds(n, n))
        rms = {
            t: np.mean([design_localisation.seed_errors(n, n, q, threshold=t)[0] for q in seeds])
            for t in design.THRESHOLDS
        }
        best = design.calibrated_threshold(n, n)
        assert rms[best] == min(rms.values())
    # a 4 mm array keeps more of its few elements than the paper's 0.3 allows
    assert design.calibrated_threshold(4, 4) < 0.3


def test_with_each_designs_threshold_a_finer_array_is_never_significantly_worse():
    # with one fixed threshold P was not monotone in the pitch (7 x 7 below 6 x 6); at each
    # design's own threshold the finer array's upper bound reaches the coarser's lower one
    sizes = (4, 5, 6, 7, 8, 10, 12)
    s = [design.insertion_success(n, n) for n in sizes]
    for coarse, fine in itertools.pairwise(s):
        assert fine.high >= coarse.low
    assert s[-1].probability - s[0].probability > 0.3


def test_a_design_row_reports_the_read_out_model():
    row = design.evaluate({**PAPER_ARRAY, "rows": 16, "cols": 16, "readout": "row_parallel"})
    coupled = design.readout_of(16, 16, "paper", "row_parallel")
    assert row["rate_hz"] == coupled.rate_hz and row["noise_counts"] == coupled.noise_counts
    assert row["element_time_us"] == pytest.approx(coupled.element_time_s * 1e6, rel=1e-12)
    old = design.evaluate(
        {
            **PAPER_ARRAY,
            "rows": 16,
            "cols": 16,
            "readout": "row_parallel",
            "readout_model": "decoupled",
        }
    )
    # a 1 mm element integrates 16 x longer in the coupled model: slower than the decoupled
    assert old["rate_hz"] > row["rate_hz"]
    assert old["arc_rms_mm"] == row["arc_rms_mm"]  # both hold the noise: same localisation


def test_a_design_slower_than_the_floor_does_not_meet_and_says_why(figure_result):
    r = figure_result
    slow = r.design(32, 32, "paper")
    assert slow["p_low"] >= r.target and slow["rate_hz"] < r.min_rate_hz
    assert not slow["meets"] and "Hz <" in r.reason(slow)
    fast = r.design(10, 10, "paper", "row_parallel")
    assert fast["meets"] == (fast["p_low"] >= r.target) and r.reason(fast) == ""
    assert all(d["rate_hz"] >= r.min_rate_hz for d in r.pareto())
