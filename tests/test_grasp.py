"""Sec. 3.1: grasp map, contact geometry and finger Jacobians, against independent numpy builds."""

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from tactstiff import grasp
from tactstiff.params import FINGER_LINKAGE

# --- independent numpy constructions (vectors, cross products, numpy.linalg) ----------------


def cross(r, f):
    return r[0] * f[1] - r[1] * f[0]


def contacts_np(xi_deg, r_f, d):
    """Fig. 1 geometry from vectors: level tip centres closed until the faces are d apart."""
    xi = np.radians(xi_deg)
    n = np.array([np.cos(xi), np.sin(xi)])
    a = (d / 2 + r_f) / np.cos(xi)
    c1, c2 = np.array([-a, 0.0]), np.array([a, 0.0])
    p1, p2 = c1 + r_f * n, c2 - r_f * n
    assert np.isclose((p2 - p1) @ n, d)
    return p1, p2, c1, c2


def W_np(p1, p2, cc):
    """Tip forces -> [f_x, f_y, tau (ccw, about cc), squeeze along p1 -> p2]."""
    u = (p2 - p1) / np.linalg.norm(p2 - p1)
    W = np.zeros((4, 4))
    for i, p in enumerate((p1, p2)):
        for k, f in enumerate(np.eye(2)):
            col = 2 * i + k
            W[0:2, col] = f
            W[2, col] = cross(p - cc, f)
            W[3, col] = (1 if i == 0 else -1) * (f @ u) / 2
    return W


def serial_contact_point(q, offset_body, base, l1, l2):
    s = q[0] + q[1]
    c = base + l1 * np.array([np.cos(q[0]), np.sin(q[0])]) + l2 * np.array([np.cos(s), np.sin(s)])
    R = np.array([[np.cos(s), -np.sin(s)], [np.sin(s), np.cos(s)]])
    return c + R @ offset_body


def fd_jacobian(f, q, h=1e-6):
    return np.column_stack([(f(q + h * e) - f(q - h * e)) / (2 * h) for e in np.eye(2)])


# --- grasp map ------------------------------------------------------------------------------


def test_grasp_map_matches_vector_build_and_inverts():
    rng = np.random.default_rng(1)
    p1, p2, cc = rng.normal(0, 0.03, (3, 50, 2))
    W = grasp.grasp_map(p1, p2, cc)
    GT = grasp.grasp_map_transpose(p1, p2, cc)
    assert W.shape == GT.shape == (50, 4, 4)
    for k in range(50):
        np.testing.assert_allclose(W[k], W_np(p1[k], p2[k], cc[k]), atol=1e-12)
        # G^T = [A^+ | N]: minimum-norm net-wrench distribution plus the squeeze
        np.testing.assert_allclose(GT[k][:, :3], np.linalg.pinv(W[k][:3]), atol=1e-9)
    np.testing.assert_allclose(W @ GT, np.broadcast_to(np.eye(4), W.shape), atol=1e-10)


def test_tip_forces_eq4_level_grasp():
    p1, p2 = np.array([-0.01, 0.0]), np.array([0.01, 0.0])
    f = grasp.tip_forces([2.0, 4.0, 0.1, 3.0], p1, p2)
    # f_x, f_y split equally, torque by a vertical couple tau / d, squeeze +-3 N along x
    np.testing.assert_allclose(f, [1 + 3, 2 - 5, 1 - 3, 2 + 5], atol=1e-12)
    np.testing.assert_allclose(grasp.object_wrench(f, p1, p2), [2, 4, 0.1, 3], atol=1e-12)


def test_grasp_map_broadcasts_contact_arrays():
    p1 = np.stack([np.linspace(-0.02, -0.01, 7), np.zeros(7)], axis=-1)
    assert grasp.grasp_map(p1, [0.01, 0.0]).shape == (7, 4, 4)


def test_grasp_map_transpose_is_the_simplified_pseudo_inverse():
    """The cheap exact route gives exactly the expression sympy.simplify gives (same numerics)."""
    dv = grasp.derivation()
    A = dv.net_wrench_map
    assert dv.grasp_map_transpose[:, :3] == sp.simplify(A.T * (A * A.T).inv())
    assert sp.simplify(dv.grasp_map * dv.grasp_map_transpose) == sp.eye(4)


def test_grasp_geometry_contacts_and_centres():
    for xi in (-12.0, 0.0, 5.0):
        geo = grasp.grasp_geometry(xi, 0.015, 0.02)
        for got, ref in zip(geo, contacts_np(xi, 0.015, 0.02), strict=True):
            np.testing.assert_allclose(got, ref, atol=1e-15)


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: grasp.grasp_map([0.01, 0.0], [0.01, 0.0]), "coincide"),
        (lambda: grasp.grasp_map([0.01, 0.0, 1.0], [0.0, 0.0]), "p1 must have shape"),
        (lambda: grasp.grasp_geometry(90, 0.015, 0.02), "^tilt_deg"),
        (lambda: grasp.finger_jacobian([0.3, 0.3], "parallel"), "singularity"),
        (lambda: grasp.finger_jacobian([0.3, 0.0], "serial"), "singularity"),
        (lambda: grasp.finger_inverse_kinematics([0.0, 0.5], side=1), "reach"),
        (lambda: grasp.finger_forward_kinematics([0.1, 0.2], side=3), "side"),
        (lambda: grasp.finger_jacobian([0.1, 0.2], "x"), "finger must be one of parallel, serial"),
        (lambda: grasp.as_points("tip", [[0.0, 1.0, 2.0]]), r"tip must have shape \(\.\.\., 2\)"),
    ],
)
def test_singular_and_invalid_inputs_raise(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_net_wrench_map_is_the_top_of_the_grasp_map_and_flips_with_handedness():
    dv = grasp.derivation()
    p1, p2 = sp.Matrix([dv.x1, dv.y1]), sp.Matrix([dv.x2, dv.y2])
    cc = sp.Matrix([dv.c_x, dv.c_y])
    A = grasp.net_wrench_map(p1, p2, cc)
    assert A == dv.net_wrench_map == dv.grasp_map[:3, :]
    A_cw = grasp.net_wrench_map(p1, p2, cc, clockwise=True)
    assert A_cw[:2, :] == A[:2, :] and A_cw[2, :] == -A[2, :]
    # numbers in: the torque row is r x f about the CC
    num = grasp.net_wrench_map(sp.Matrix([-1, 2]), sp.Matrix([3, 0]), sp.Matrix([0, 0]))
    rows = np.array(num, dtype=float)
    torques = [cross(p, f) for p in ([-1, 2], [3, 0]) for f in ([1, 0], [0, 1])]
    np.testing.assert_array_equal(rows[2], torques)


def test_generated_functions_keyword_equals_positional():
    rng = np.random.default_rng(3)
    x1, y1, x2, y2, cx, cy = rng.normal(0, 0.03, (6, 5))
    maps = grasp._grasp_map_numeric()
    np.testing.assert_array_equal(
        maps.grasp_map(x1=x1, y1=y1, x2=x2, y2=y2, cx=cx, cy=cy),
        maps.grasp_map(x1, y1, x2, y2, cx, cy),
    )
    assert "eq 8" in maps.grasp_map.__doc__ and "eq 4" in maps.grasp_map_transpose.__doc__
    fin = grasp._finger_numeric()
    links = {"l_1": 0.05, "l_2": 0.04, "b_x": 0.01, "b_y": -0.06}
    J = fin.serial_contact_jacobian(q_1=1.2, q_2=0.9, **links, o_x=0.01, o_y=-0.003)
    positional = fin.serial_contact_jacobian(1.2, 0.9, *links.values(), 0.01, -0.003)
    np.testing.assert_array_equal(J, positional)
    assert J.shape == (2, 2) and "eq 5" in fin.serial_contact_jacobian.__doc__
    f_obj = rng.normal(0, 2, (5, 4))
    p1, p2, cc = np.stack([x1, y1], -1), np.stack([x2, y2], -1), np.stack([cx, cy], -1)
    tips = grasp.tip_forces(f_obj, p1, p2, cc)
    GT = maps.grasp_map_transpose(x1, y1, x2, y2, cx, cy)
    np.testing.assert_allclose(tips, np.einsum("...ij,...j->...i", GT, f_obj), atol=1e-12)


# --- finger kinematics ----------------------------------------------------------------------


@pytest.mark.parametrize("finger", grasp.FINGERS)
@pytest.mark.parametrize("side", [1, 2])
def test_inverse_forward_kinematics_round_trip(finger, side):
    sign = -1 if side == 1 else 1
    tips = np.stack([sign * np.linspace(0.015, 0.04, 6), np.linspace(-0.02, 0.02, 6)], axis=-1)
    q = grasp.finger_inverse_kinematics(tips, finger, side=side)
    np.testing.assert_allclose(
        grasp.finger_forward_kinematics(q, finger, side=side), tips, atol=1e-14
    )
    # elbow out: finger 1's elbow lies left of the base -> tip line, finger 2's right
    base = np.array([sign * FINGER_LINKAGE.base_x, FINGER_LINKAGE.base_y])
    shoulder = q[..., 0]
    elbow = base + FINGER_LINKAGE.proximal_length * np.stack(
        [np.cos(shoulder), np.sin(shoulder)], axis=-1
    )
    side_of_line = np.sign(cross((tips - base).T, (elbow - base).T))
    assert np.all(side_of_line == -sign)


def test_parallel_jacobian_is_fd_of_forward_kinematics():
    q = np.array([1.9, 0.8])

    def fk(x):
        return grasp.finger_forward_kinematics(x, "parallel")

    J = grasp.finger_jacobian(q, "parallel", contact_offset=[0.01, 0.005])
    np.testing.assert_allclose(J, fd_jacobian(fk, q), atol=1e-8)


def test_serial_contact_jacobian_is_fd_of_a_point_on_the_distal_link():
    q = np.array([1.2, 0.9])
    L = FINGER_LINKAGE
    base = np.array([-L.base_x, L.base_y])
    offset = np.array([0.012, -0.007])  # contact - tip centre, in the hand frame, now
    s = q.sum()
    offset_body = np.array([[np.cos(s), np.sin(s)], [-np.sin(s), np.cos(s)]]) @ offset

    def point(x):
        return serial_contact_point(x, offset_body, base, L.proximal_length, L.distal_length)

    J = grasp.finger_jacobian(q, "serial", side=1, contact_offset=offset)
    np.testing.assert_allclose(J, fd_jacobian(point, q), atol=1e-8)
    np.testing.assert_allclose(
        grasp.finger_forward_kinematics(q, "serial", side=1), point(q) - offset, atol=1e-15
    )


def test_import_runs_no_sympy_derivation_and_tip_forces_only_the_grasp_map():
    code = (
        "import tactstiff, tactstiff.grasp as g, tactstiff.stiffness as s, tactstiff.plots, "
        "tactstiff.pipeline, tactstiff.claims, "
        "tactstiff.__main__, tactstiff.studies.friction, tactstiff.studies.stiffness; "
        "caches = (g.derivation, g.finger_derivation, g._grasp_map_numeric, "
        "g._contacts_numeric, g._finger_numeric, s.derivation, s._numeric); "
        "assert all(c.cache_info().currsize == 0 for c in caches); "
        "g.tip_forces([1.0, 2.0, 0.1, 3.0], [-0.01, 0.0], [0.01, 0.0]); "
        "assert g.derivation.cache_info().currsize == 1; "
        "assert all(c.cache_info().currsize == 0 for c in caches[1:2] + caches[3:])"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_unchecked_tip_forces_are_the_checked_ones():
    """check=False (the servo tick's call) skips the validation, not the arithmetic."""
    rng = np.random.default_rng(0)
    f_obj, p1, p2, cc = (rng.normal(size=(7, n)) for n in (4, 2, 2, 2))
    np.testing.assert_array_equal(
        grasp.tip_forces(f_obj, p1, p2, cc, check=False), grasp.tip_forces(f_obj, p1, p2, cc)
    )
