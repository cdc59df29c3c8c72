"""Fuzz the Sec. 2, 3 and 5.2 model functions (see ``tests/fuzzing.py`` for the property)."""

import numpy as np
import pytest
from fuzzing import Spec, arrays_of, fuzz_ids, reals
from hypothesis import strategies as st

from tactstiff import friction, grasp, insertion, stiffness

LENGTH = reals(1e-3, 0.1)  # m
TILT = arrays_of(reals(-30, 30))  # deg
POINT = st.tuples(reals(-0.05, 0.05), reals(-0.05, 0.05)).map(np.array)
FINGER = st.sampled_from(["parallel", "serial"])
E_MATRIX = st.just(np.eye(4))


def _shape(*dims):
    def check(result, kwargs):
        assert np.shape(result)[-len(dims) :] == dims, np.shape(result)

    return check


def _depth_sentinels(result, kwargs):
    """NaN exactly where the peg does not fit; inf only at (numerically) zero tilt."""
    r = np.asarray(result)
    tilt = np.broadcast_to(kwargs["tilt_deg"], r.shape)
    theta_m = insertion.max_entry_tilt(kwargs["peg_diameter"], kwargs["slot_clearance"])
    assert np.array_equal(np.isnan(r), tilt >= theta_m)
    assert np.all(tilt[np.isinf(r)] < 1e-300)
    assert np.all(r[np.isfinite(r)] > 0)


def _wedging_sentinels(result, kwargs):
    """inf exactly where mu <= sin(theta_m): the peg cannot wedge at any tilt that fits."""
    r = np.asarray(result)
    c = insertion.clearance_ratio(kwargs["peg_diameter"], kwargs["slot_clearance"])
    assert np.array_equal(np.isinf(r), np.asarray(kwargs["mu"]) ** 2 <= 2 * c - c**2)
    assert not np.isnan(r).any()


def _in_range(low, high):
    def check(result, kwargs):
        assert np.all((np.asarray(result) >= low) & (np.asarray(result) <= high)), result

    return check


SPECS = [
    # Sec. 2
    Spec(
        friction.limiting_orientation,
        {"mu": arrays_of(reals(0, 3)), "width": arrays_of(LENGTH), "tip_radius": LENGTH},
        check=_in_range(0, 90),
    ),
    Spec(
        friction.friction_for_orientation,
        {"tilt_deg": arrays_of(reals(-80, 80)), "width": LENGTH, "tip_radius": LENGTH},
        check=_in_range(0, np.inf),
    ),
    Spec(
        friction.grasp_force_angle,
        {"tilt_deg": arrays_of(reals(-80, 80)), "width": LENGTH, "tip_radius": LENGTH},
    ),
    Spec(
        friction.paper_bound_friction,
        {"width": LENGTH, "tip_radius": LENGTH},
        check=_in_range(0, np.inf),
    ),
    # Sec. 3
    Spec(grasp.grasp_map, {"p1": POINT, "p2": POINT, "cc": POINT}, check=_shape(4, 4)),
    Spec(grasp.grasp_map_transpose, {"p1": POINT, "p2": POINT, "cc": POINT}, check=_shape(4, 4)),
    Spec(
        grasp.tip_forces,
        {"f_obj": st.just(np.array([0.0, 1.0, 0.01])), "p1": POINT, "p2": POINT, "cc": POINT},
    ),
    Spec(
        grasp.object_wrench,
        {"f_tip": st.just(np.array([0.0, 1.0, 0.0, -1.0])), "p1": POINT, "p2": POINT},
        check=_shape(4),
    ),
    Spec(grasp.grasp_geometry, {"tilt_deg": TILT, "tip_radius": LENGTH, "width": LENGTH}),
    Spec(
        grasp.finger_forward_kinematics,
        {"q": st.tuples(reals(-2, 2), reals(-2, 2)).map(np.array), "finger": FINGER},
    ),
    Spec(
        grasp.finger_jacobian,
        {"q": st.tuples(reals(-2, 2), reals(-2, 2)).map(np.array), "finger": FINGER},
        check=_shape(2, 2),
    ),
    Spec(
        grasp.finger_inverse_kinematics,
        {"tip": st.tuples(reals(0.0, 0.05), reals(0.0, 0.04)).map(np.array)},
        fixed={"finger": "planar"},
    ),
    Spec(
        stiffness.stiffness_error,
        {
            "tilt_deg": TILT,
            "tip_radius": LENGTH,
            "width": LENGTH,
            "assumed_tilt_deg": reals(-30, 30),
            "finger": FINGER,
            "convention": st.sampled_from(["rigid", "paper"]),
        },
        check=_shape(4, 4),
        weight=2,
    ),
    Spec(
        stiffness.actual_stiffness,
        {
            "K_obj": st.just(np.diag([500.0, 500.0, 1.0])),
            "tilt_deg": TILT,
            "tip_radius": LENGTH,
            "width": LENGTH,
        },
    ),
    Spec(
        stiffness.restoring_wrench,
        {
            "K_obj": st.just(np.diag([500.0, 500.0, 1.0])),
            "displacement": st.just(np.array([1e-3, 0.0, 0.01])),
            "tilt_deg": TILT,
            "tip_radius": LENGTH,
            "width": LENGTH,
        },
    ),
    Spec(
        stiffness.coupling_terms,
        {
            "E": E_MATRIX,
            "translational_stiffness": reals(1, 1e4),
            "rotational_stiffness": reals(0.01, 100),
            "length_unit": reals(1e-3, 1),
            "angle_unit": reals(1e-3, 1),
        },
    ),
    Spec(
        stiffness.in_length_unit,
        {"E": E_MATRIX, "metres_per_unit": reals(1e-6, 1)},
        check=_shape(4, 4),
    ),
    Spec(
        stiffness.stiffness_error_from_contacts,
        {
            "p_act": st.tuples(POINT, POINT),
            "p_calc": st.tuples(POINT, POINT),
            "cc": POINT,
        },
    ),
    # Sec. 5.2 insertion
    Spec(insertion.clearance_ratio, {"peg_diameter": LENGTH, "slot_clearance": reals(0, 1e-3)}),
    Spec(insertion.tip_lateral_error, {"tilt_deg": TILT, "lever_arm": LENGTH}),
    Spec(insertion.tilt_for_tip_error, {"tip_error": reals(0, 1e-3), "lever_arm": LENGTH}),
    Spec(
        insertion.lever_arm_from_paper, {"tilt_deg": reals(0.5, 30), "tip_error": reals(1e-4, 1e-2)}
    ),
    Spec(
        insertion.chamfer_allowance,
        {"chamfer": reals(0, 1e-3), "peg_diameter": LENGTH, "slot_clearance": reals(0, 1e-3)},
    ),
    Spec(
        insertion.crosses_chamfer,
        {
            "tip_error": reals(0, 1e-2),
            "chamfer": reals(0, 1e-3),
            "peg_diameter": LENGTH,
            "slot_clearance": reals(0, 1e-3),
        },
    ),
    Spec(
        insertion.max_entry_tilt,
        {"peg_diameter": LENGTH, "slot_clearance": reals(0, 1e-3), "small_angle": st.booleans()},
    ),
    Spec(
        insertion.two_point_contact_depth,
        {"tilt_deg": reals(0, 5), "peg_diameter": LENGTH, "slot_clearance": reals(1e-6, 1e-3)},
        finite=False,  # documented: inf at zero tilt, NaN where the peg does not fit
        check=_depth_sentinels,
    ),
    Spec(
        insertion.wedging_tilt,
        {"peg_diameter": LENGTH, "slot_clearance": reals(1e-6, 1e-3), "mu": reals(0.01, 2)},
        finite=False,  # documented: inf where the peg cannot wedge at any tilt that fits
        check=_wedging_sentinels,
    ),
    Spec(
        insertion.wedging_possible,
        {
            "tilt_deg": reals(0, 5),
            "peg_diameter": LENGTH,
            "slot_clearance": reals(1e-6, 1e-3),
            "mu": reals(0.01, 2),
        },
    ),
    Spec(
        insertion.check_insertion,
        {"tilt_deg": reals(-30, 30), "positioning_error": reals(0, 1e-3)},
    ),
]


@pytest.mark.parametrize("spec", SPECS, ids=fuzz_ids(SPECS))
def test_fuzz(spec):
    spec.run()
