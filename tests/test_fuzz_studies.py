"""Fuzz the studies that take arguments (see ``tests/fuzzing.py`` for the property).

The Sec. 5 studies run the simulation (seconds to minutes) and take only results of other
studies; they are exercised by ``tests/test_studies_*.py`` and the pipeline tests.
"""

import numpy as np
import pytest
from fuzzing import Spec, fuzz_ids, reals
from hypothesis import strategies as st

from tactstiff.studies import friction, stiffness, tactile

RATIOS = st.lists(
    st.one_of(reals(0.1, 20.0), st.sampled_from([0.0, np.inf])), min_size=1, max_size=4
).map(tuple)
TILT_MAX = reals(0.5, 40.0)


def _frames_finite_where_found(result, kwargs):
    """The frames are finite; an estimate is NaN exactly where it is not found (documented)."""
    for name in ("ideal_n", "raw_counts", "corrected_n"):
        assert np.isfinite(getattr(result, name)).all(), name
    for scheme, e in result.estimates.items():
        for value in (e.arc_mm, e.axial_mm, e.angle_deg):
            assert np.array_equal(np.isnan(value), ~np.asarray(e.found)), scheme
        assert np.isfinite(e.force_n).all(), scheme


SPECS = [
    Spec(
        friction.orientation_uncertainty,
        {"mu_max": reals(0.1, 5.0), "ratios": RATIOS},
        finite=False,  # ratios may hold inf (the point contact); the curves must be finite
        check=lambda r, kw: np.isfinite(r.limiting_orientation_deg).all(),
    ),
    Spec(stiffness.stiffness_error_entries, {"tilt_max_deg": TILT_MAX}),
    Spec(
        stiffness.stiffness_coupling,
        {
            "ratios": st.lists(reals(0.1, 10.0), min_size=1, max_size=3).map(tuple),
            "width": reals(5e-3, 0.1),
            "tilt_max_deg": TILT_MAX,
            "translational_stiffness": reals(1.0, 1e4),
            "rotational_stiffness": reals(0.01, 10.0),
        },
    ),
    Spec(stiffness.serial_finger_coupling, {"tilt_max_deg": TILT_MAX}, weight=0.5),
    Spec(
        tactile.tactile_frames,
        {
            "arc_mm": reals(-6.0, 6.0),
            "axial_mm": reals(-6.0, 6.0),
            "force_n": reals(0.5, 10.0),
            "seed": st.integers(0, 2**32),
        },
        finite=False,
        check=_frames_finite_where_found,
    ),
    Spec(
        tactile.tactile_error_position,
        {"n_noisy": st.integers(2, 40), "seed": st.integers(0, 99)},
        weight=0.5,
    ),
    Spec(
        tactile.tactile_error_sweeps,
        {"n": st.integers(10, 200), "seed": st.integers(0, 99)},
        weight=0.5,
    ),
    Spec(
        tactile.tactile_schemes,
        {"n": st.integers(50, 300), "seed": st.integers(0, 99), "percentile": reals(50, 99.9)},
        weight=0.5,
    ),
]


@pytest.mark.parametrize("spec", SPECS, ids=fuzz_ids(SPECS))
def test_fuzz(spec):
    spec.run()
