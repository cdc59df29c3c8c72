"""Fuzz the insertion budget of Sec. 5.2 (see ``tests/fuzzing.py`` for the property).

:func:`~tactstiff.budget.hold_tilt_error` without a ``hold`` runs the Sec. 5 simulation
(about 15 s), so it is fuzzed only through its refusals in ``tests/test_hardening.py``.
"""

import numpy as np
import pytest
from fuzzing import Spec, arrays_of, fuzz_ids, reals
from hypothesis import strategies as st

from tactstiff import budget

MU = reals(0.05, 2.0)
RATIO = reals(0.1, 10.0)
DEG = reals(0.0, 2.0)


def _probability(result, kwargs):
    p = np.asarray(result)
    assert np.all((p >= 0) & (p <= 1)), p


def _rate(result, kwargs):
    p = np.asarray(result.probability)
    assert np.all((0 <= p) & (p <= 1))
    assert np.all((result.low <= p) & (p <= result.high))


def _interval(result, kwargs):
    low, high = result
    assert np.all((0 <= low) & (low <= high) & (high <= 1))


SPECS = [
    Spec(budget.coverage_percentile, {"coverage": reals(0.1, 8.0)}),
    Spec(budget.touch_tilt_error, {"localisation_error_rms": reals(1e-6, 1e-3)}),
    Spec(budget.friction_limited_tilt, {"mu": MU}),
    Spec(
        budget.paper_finger_friction,
        {"width": reals(5e-3, 0.1), "tip_radius": reals(1e-3, 0.05)},
    ),
    Spec(
        budget.allowable_localisation_error,
        {"hold_bias_deg": reals(-1, 1), "hold_jitter_deg": reals(0, 1)},
    ),
    Spec(
        budget.wilson_interval,
        {
            "successes": st.integers(0, 50),
            "trials": st.just(50),
            "confidence": reals(0.5, 0.999),
        },
        check=_interval,
    ),
    Spec(
        budget.not_sensed_exact,
        {"mu": arrays_of(MU), "d_over_rf": RATIO},
        check=_probability,
    ),
    Spec(
        budget.no_tactile_success_exact,
        {"mu": arrays_of(MU), "d_over_rf": RATIO},
        check=_probability,
    ),
    Spec(
        budget.success_rate,
        {
            "mu": MU,
            "d_over_rf": RATIO,
            "scan_rate": st.sampled_from([25.0, 200.0]),
            "trials": st.integers(1, 300),
            "seed": st.integers(0, 2**32),
            "touch_error_deg": DEG,
            "hold_bias_deg": reals(-1, 1),
            "hold_jitter_deg": DEG,
            "initial_tilt_deg": reals(-10, 10),
            "require_no_wedging": st.booleans(),
        },
        fixed={"tactile": True},
        check=_rate,
    ),
    Spec(
        budget.success_rate,
        {"mu": MU, "d_over_rf": RATIO, "trials": st.integers(1, 300), "seed": st.integers(0, 9)},
        fixed={"tactile": False},
        check=_rate,
        weight=0.5,
        name="success_rate_no_touch",
    ),
    Spec(
        budget.failure_causes,
        {
            "mu": MU,
            "d_over_rf": RATIO,
            "scan_rate": st.sampled_from([25.0, 200.0]),
            "hold_bias_deg": reals(-1, 1),
            "hold_jitter_deg": DEG,
            "n_boot": st.integers(10, 60),
            "seed": st.integers(0, 9),
        },
        fixed={"hold_bias_ci_deg": (-0.2, 0.2), "touch": budget.touch_tilt_error(1e-4)},
    ),
    Spec(
        budget.settled_tilt,
        {
            "time_s": st.just(np.linspace(0.0, 2.0, 21)),
            "actual_deg": st.just(np.full(21, 6.5)),
            "desired_deg": st.just(np.zeros(21)),
            "calculated_deg": st.just(np.full(21, 3.0)),
        },
    ),
    Spec(
        budget.budget_totals,
        {"rows": st.just([]), "mode": st.sampled_from(["worst", "rss"])},
    ),
]


@pytest.mark.parametrize("spec", SPECS, ids=fuzz_ids(SPECS))
def test_fuzz(spec):
    spec.run()
