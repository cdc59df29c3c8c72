"""The design study's robustness: the smallest array that meets, per knob setting."""

import numpy as np
import pytest

from tactstiff import design, io, reproducibility
from tactstiff.studies.design import TARGET
from tactstiff.studies.design_robustness import (
    KNOBS,
    NOMINAL,
    DesignRobustness,
    success_by_size,
)

SIZES = (4, 8, 12)


def _study(p_low: np.ndarray, nominal=None) -> DesignRobustness:
    settings = ((NOMINAL, "every parameter at its value in force"), ("noise_counts", "2 counts"))
    p = p_low + 0.01
    return DesignRobustness(
        sizes=SIZES,
        target=TARGET,
        settings=settings,
        p=p if nominal is None else np.vstack([nominal[:, 0], p[1]]),
        p_low=p_low if nominal is None else np.vstack([nominal[:, 1], p_low[1]]),
        p_high=p + 0.01 if nominal is None else np.vstack([nominal[:, 2], p[1] + 0.01]),
        threshold=np.full(p.shape, 0.3)
        if nominal is None
        else np.vstack([nominal[:, 3], [0.3] * 3]),
        parameters={"coverage_mm": 16.0},
    )


def test_the_smallest_array_and_its_range_over_the_settings():
    r = _study(np.array([[0.5, 0.96, 0.99], [0.2, 0.6, 0.9]]))
    assert r.smallest() == [8, None]
    assert r.answer_range() == (8, 8, None)  # a setting where none meets: beyond the grid
    cols = r.columns()
    assert len({len(c) for c in cols.values()}) == 1 and len(cols["n"]) == 6
    assert cols["smallest_meeting_n"] == [8, 8, 8, -1, -1, -1]
    assert cols["pitch_mm"][:3] == [4.0, 2.0, 16 / 12]


def test_the_committed_form_reads_back(tmp_path):
    r = _study(np.array([[0.5, 0.96, 0.99], [0.2, 0.6, 0.96]]))
    io.write_csv(tmp_path / "design_robustness.csv", r.columns(), parameters={})
    back = io.read_design_robustness(tmp_path)
    assert back["sizes"] == list(SIZES)
    assert back["smallest"] == [
        (NOMINAL, "every parameter at its value in force", 8),
        ("noise_counts", "2 counts", 12),
    ]


def test_the_nominal_row_is_the_design_studys_insertion_success():
    rows = success_by_size(SIZES)
    for n, (p, low, high, t) in zip(SIZES, rows, strict=True):
        s = design.insertion_success(n, n)
        assert (p, low, high) == (s.probability, s.low, s.high)
        assert t == design.calibrated_threshold(n, n)
    fixed = success_by_size((8,), threshold=0.3)[0]
    assert fixed[3] == 0.3 and fixed[0] == design.insertion_success(8, 8, threshold=0.3).probability


def test_the_data_check_recomputes_the_nominal_row(tmp_path):
    nominal = np.array(success_by_size(SIZES))
    r = _study(np.array([[0.0] * 3, [0.2, 0.6, 0.96]]), nominal=nominal)
    io.write_csv(tmp_path / "design_robustness.csv", r.columns(), parameters={})
    check = reproducibility.check_design_robustness(tmp_path)
    assert check is not None and not check.mismatches and check.cells == 4 * len(SIZES)
    edited = r.columns()
    edited["p"][1] += 0.01  # one nominal P moved by a hundredth
    io.write_csv(tmp_path / "design_robustness.csv", edited, parameters={})
    check = reproducibility.check_design_robustness(tmp_path)
    assert len(check.mismatches) == 1 and "nominal 8 x 8 p" in check.mismatches[0]
    assert reproducibility.check_design_robustness(tmp_path / "absent") is None


def test_the_knobs_are_the_plausible_ranges_of_the_assumed_parameters():
    from tactstiff.params import ASSUMED

    ranges = {(a.owner, a.name): (a.low, a.high) for a in ASSUMED}
    noise = [v for k, _, _, v in KNOBS if k == "noise_counts"]
    assert tuple(noise) == ranges[("TACTILE_MODEL", "noise_counts")]
    slot = [v for k, _, _, v in KNOBS if k == "slot_friction"]
    assert tuple(slot) == ranges[("INSERTION", "slot_friction")]
    positioning = [v * 1e-3 for k, _, _, v in KNOBS if k == "positioning_error_mm"]
    assert tuple(positioning) == pytest.approx(ranges[("INSERTION", "positioning_error")])
    thresholds = [v for k, _, _, v in KNOBS if k == "threshold"]
    low, high = ranges[("TACTILE_MODEL", "threshold")]
    assert min(thresholds) == low and max(thresholds) == high
