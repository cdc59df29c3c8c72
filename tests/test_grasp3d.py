"""N fingers in 3D (tactstiff.grasp3d) against vector-built wrenches, the planar package and a
direct search over rotations."""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

from tactstiff import friction, grasp, grasp3d


def _random_contacts(rng, n):
    points = rng.normal(scale=0.02, size=(n, 3))
    normals = rng.normal(size=(n, 3))
    return points, normals


@pytest.mark.parametrize("model", grasp3d.CONTACT_MODELS)
def test_the_grasp_matrix_is_the_sum_of_the_contact_wrenches(model):
    """G c against sum_i [f_i; p_i x f_i (+ c_t n_i)] built from vectors."""
    rng = np.random.default_rng(1)
    points, normals = _random_contacts(rng, 4)
    G = grasp3d.grasp_matrix(points, normals, model)
    width = 3 if model == "point" else 4
    assert G.shape == (6, width * 4)
    c = rng.normal(size=(4, width))
    n, t1, t2 = grasp3d.contact_frames(normals)
    wrench = np.zeros(6)
    for i in range(4):
        f = c[i, 0] * n[i] + c[i, 1] * t1[i] + c[i, 2] * t2[i]
        torque = np.cross(points[i], f) + (c[i, 3] * n[i] if model == "soft" else 0.0)
        wrench += np.concatenate([f, torque])
    np.testing.assert_allclose(G @ c.ravel(), wrench, rtol=0, atol=1e-15)


def test_contact_frames_are_right_handed_and_orthonormal():
    n, t1, t2 = grasp3d.contact_frames(np.random.default_rng(2).normal(size=(20, 3)))
    for a, b in ((n, t1), (n, t2), (t1, t2)):
        np.testing.assert_allclose(np.einsum("ij,ij->i", a, b), 0.0, atol=1e-15)
    np.testing.assert_allclose(np.cross(n, t1), t2, atol=1e-15)


def test_in_the_plane_with_two_fingers_it_is_the_packages_net_wrench_map():
    """World force components (x, y of each contact), rows f_x, f_y, tau_z: exactly
    :func:`tactstiff.grasp.net_wrench_map` (counter-clockwise torque, about the origin)."""
    p1, p2 = np.array([-0.021, 0.003]), np.array([0.019, -0.004])
    normals = np.array([[1.0, 0.2, 0.0], [-1.0, 0.1, 0.0]])
    points = np.array([[*p1, 0.0], [*p2, 0.0]])
    G = grasp3d.grasp_matrix(points, normals)
    n, t1, t2 = grasp3d.contact_frames(normals)
    frames = [np.column_stack([n[i], t1[i], t2[i]]) for i in range(2)]
    # world components = frame @ contact components, so G_world = G @ blockdiag(frame^T)
    to_contact = np.zeros((6, 6))
    for i, f in enumerate(frames):
        to_contact[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] = f.T
    G_world = G @ to_contact
    planar = grasp.net_wrench_map(sp.Matrix(p1), sp.Matrix(p2), sp.Matrix([0.0, 0.0]))
    planar = np.array(planar.evalf(), dtype=float)
    rows, cols = [0, 1, 5], [0, 1, 3, 4]
    np.testing.assert_allclose(G_world[np.ix_(rows, cols)], planar, rtol=0, atol=1e-15)


@pytest.mark.parametrize(
    ("mu", "d", "r_f"), [(0.4531603404, 20, 15.7), (1.0, 20, 20), (0.2, 5, 30)]
)
def test_the_opposed_limit_about_an_axis_normal_to_the_grasp_axis_is_eqs_1_and_2(mu, d, r_f):
    paper = friction.limiting_orientation(mu, d, r_f)
    for axis in ([0, 0, 1], [0, 1, 0], [0, 0.6, -0.8]):
        assert grasp3d.opposed_tilt_limit_deg(mu, d, r_f, axis) == pytest.approx(paper, abs=1e-12)
    assert grasp3d.opposed_tilt_limit_deg(mu, d, r_f, [2.0, 0, 0]) == math.inf  # the grasp axis


def _cone_angle(rotation, d, r_f):
    """Angle between the grasp line and the rotated face normal, from vectors (Sec. 2 in 3D)."""
    e_x = np.array([1.0, 0.0, 0.0])
    n = rotation.apply(e_x)
    a = (d / 2 + r_f) / n[0]  # the tips close until the faces are d apart along n
    r12 = 2 * a * e_x - 2 * r_f * n  # p2 - p1 with p1 = -a e_x + r_f n, p2 = a e_x - r_f n
    return math.atan2(np.linalg.norm(np.cross(r12, n)), r12 @ n)


def test_the_opposed_limit_about_any_axis_matches_a_direct_search_over_rotations():
    rng = np.random.default_rng(5)
    mu, d, r_f = 0.45, 20.0, 15.7
    for _ in range(6):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        closed = grasp3d.opposed_tilt_limit_deg(mu, d, r_f, axis)

        def excess(theta_deg, axis=axis):
            rot = Rotation.from_rotvec(np.radians(theta_deg) * axis)
            return _cone_angle(rot, d, r_f) - math.atan(mu)

        if math.isinf(closed):
            assert excess(89.0) < 0
            continue
        assert excess(closed - 1e-3) < 0 < excess(closed + 1e-3)
        assert brentq(excess, 1e-6, closed + 5, xtol=1e-13) == pytest.approx(closed, abs=1e-9)


def test_two_opposed_point_contacts_are_not_force_closure_and_say_why():
    points, normals = [[-0.02, 0, 0], [0.02, 0, 0]], [[1, 0, 0], [-1, 0, 0]]
    point = grasp3d.force_closure(points, normals, 0.5)
    assert not point.holds and "5 of the 6 directions" in point.reason
    soft = grasp3d.force_closure(points, normals, 0.5, model="soft", torsion=0.005)
    assert soft.holds and soft.margin > 0


def test_a_tripod_on_a_cylinder_is_force_closure_with_friction_only():
    """Three contacts 120 deg apart on a 20 mm cylinder: closed at mu = 0.5; frictionless, the
    three normals meet on the axis and nothing resists sliding along it."""
    u = np.array([[math.cos(a), math.sin(a), 0.0] for a in (0, 2 * math.pi / 3, 4 * math.pi / 3)])
    assert grasp3d.force_closure(0.01 * u, -u, 0.5).holds
    frictionless = grasp3d.force_closure(0.01 * u, -u, 0.0)
    assert not frictionless.holds and "directions" in frictionless.reason


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: grasp3d.grasp_matrix([[0, 0, 0]], [[0, 0, 0]]), "normals"),
        (lambda: grasp3d.grasp_matrix([[0, 0, 0]], [[1, 0, 0], [0, 1, 0]]), "points"),
        (lambda: grasp3d.grasp_matrix([[0, 0, 0]], [[1, 0, 0]], "rigid"), "model"),
        (lambda: grasp3d.force_closure([[0, 0, 0]], [[1, 0, 0]], -1.0), "mu"),
        (lambda: grasp3d.opposed_tilt_limit_deg(0.5, 20, 15.7, [0, 0, 0]), "axis"),
    ],
)
def test_bad_input_is_one_named_error(call, name):
    with pytest.raises(ValueError, match=name):
        call()


def test_the_lp_bracket_of_two_opposed_fingers_holds_eqs_1_and_2():
    """The general N-finger search, for two fingers, brackets the closed form of Sec. 2."""
    limit = grasp3d.tilt_limit_deg(grasp3d.opposed_contacts(20.0, 15.7), 0.45, [0, 0, 1])
    paper = friction.limiting_orientation(0.45, 20.0, 15.7)
    assert limit.low - 1e-5 <= paper <= limit.high and limit.high - limit.low < 0.02


def _exact_cone_margin(points, normals, mu):
    """max over balancing squeezes (sum of normal components 1) of min_i (mu c_n - |c_t|):
    exact circular cones, a concave maximisation over the null space of G (SLSQP), so
    independent of the linear programs on pyramids."""
    from scipy.optimize import minimize

    G = grasp3d.grasp_matrix(points, normals)
    _, s, vt = np.linalg.svd(G)
    null = vt[np.sum(s > 1e-12 * s[0]) :].T  # (3N, k)
    k = points.shape[0]

    def components(y):
        return (null @ y).reshape(k, 3)

    def margin(y):
        c = components(y)
        return np.min(mu * c[:, 0] - np.hypot(c[:, 1], c[:, 2]))

    normal_sum = {"type": "eq", "fun": lambda y: components(y)[:, 0].sum() - 1.0}
    best = -np.inf
    for start in np.random.default_rng(0).normal(size=(8, null.shape[1])):
        res = minimize(lambda y: -margin(y), start, constraints=[normal_sum], method="SLSQP")
        if res.success or res.status in (8, 9):
            best = max(best, margin(res.x))
    return best


def test_a_tripod_on_a_cylinder_tilts_furthest_about_an_axis_through_a_finger():
    """Three 15.7 mm tips 120 deg apart on a 20 mm cylinder at mu = 0.5: about the cylinder's
    axis the grasp is free; the tilt limit is 3-fold symmetric and mirror symmetric, worst
    (11.0 deg) about the axis normal to a finger's radial line; an exact-cone computation
    holds just inside the bracket and fails just outside it."""
    ring = grasp3d.ring_contacts(10.0, 15.7, 3)
    assert grasp3d.tilt_limit_deg(ring, 0.5, [0, 0, 1]).low == math.inf

    def about(azimuth_deg):
        a = math.radians(azimuth_deg)
        return grasp3d.tilt_limit_deg(ring, 0.5, [math.cos(a), math.sin(a), 0.0])

    worst, best, mirrored = about(30.0), about(0.0), about(60.0)
    assert worst.value == pytest.approx(11.016, abs=0.01) and best.value > worst.value + 2
    assert mirrored.low == pytest.approx(best.low, abs=1e-5)
    axis = np.array([math.cos(math.radians(30)), math.sin(math.radians(30)), 0.0])
    for theta, inside in ((worst.low - 0.05, True), (worst.high + 0.05, False)):
        rotation = Rotation.from_rotvec(math.radians(theta) * axis).as_matrix()
        points, normals = ring(rotation)
        assert (_exact_cone_margin(points, normals, 0.5) > 0) == inside, theta


@pytest.mark.parametrize(
    ("tilt", "r_f", "d"), [(5.0, 0.015, 0.02), (-8.0, 0.0157, 0.02), (3.0, 0.01, 0.04)]
)
def test_in_the_plane_with_two_fingers_the_3d_E_is_the_packages_4x4(tilt, r_f, d):
    """Rows and columns f_x, f_y, tau_z and the grasp force f_z of the 7 x 7 E: the package's
    rigid-convention E (eq 11) entry by entry."""
    from tactstiff import stiffness

    act, calc = grasp.grasp_geometry(tilt, r_f, d), grasp.grasp_geometry(0.0, r_f, d)

    def in_3d(g):
        return np.column_stack([np.array([g.p1, g.p2]), np.zeros(2)])

    E7 = grasp3d.stiffness_error_3d(in_3d(act), in_3d(calc), squeeze=True)
    planar = stiffness.stiffness_error(tilt, r_f, d)
    keep = [0, 1, 5, 6]
    np.testing.assert_allclose(E7[np.ix_(keep, keep)], planar, rtol=0, atol=1e-12)


def _restoring_wrench(points_act, points_calc, commanded):
    """The wrench the fingers apply for a commanded one, from vectors: the least-norm tip
    forces solving sum f_i = f, sum p_calc_i x f_i = tau (numpy lstsq on equations built
    with np.cross), applied at the actual contacts."""
    n = points_calc.shape[0]
    rows = []
    for axis in np.eye(3):  # sum of forces along each axis
        rows.append(np.concatenate([axis] * n))
    for axis in np.eye(3):  # torque about each axis: (p x f) . e = f . (e x p)
        rows.append(np.concatenate([np.cross(axis, p) for p in points_calc]))
    forces = np.linalg.lstsq(np.array(rows), commanded, rcond=None)[0].reshape(n, 3)
    torque = sum(np.cross(p, f) for p, f in zip(points_act, forces, strict=True))
    return np.concatenate([forces.sum(axis=0), torque])


def test_the_tripods_E_at_a_5_deg_error_matches_finite_differences_of_the_restoring_wrench():
    """A 20 mm cylinder in three 15.7 mm tips, the estimate 5 deg off about the worst axis:
    E against central differences of the wrench the fingers apply (K_obj = I); the error
    couples only the torques (translating tips: the forces are exact)."""
    ring = grasp3d.ring_contacts(0.010, 0.0157, 3)
    axis = np.array([math.cos(math.pi / 6), math.sin(math.pi / 6), 0.0])
    actual, _ = ring(Rotation.from_rotvec(math.radians(5) * axis).as_matrix())
    calculated, _ = ring(np.eye(3))
    E = grasp3d.stiffness_error_3d(actual, calculated)
    h = 1e-3
    fd = np.column_stack(
        [
            (
                _restoring_wrench(actual, calculated, h * e)
                - _restoring_wrench(actual, calculated, -h * e)
            )
            / (2 * h)
            for e in np.eye(6)
        ]
    )
    np.testing.assert_allclose(E, fd, rtol=0, atol=1e-12)
    np.testing.assert_allclose(E[:3], np.eye(6)[:3], atol=1e-12)
    assert np.abs(E[3:, 3:] - np.eye(3)).max() > 0.01  # the torques are corrupted


def _paper_pair(tilt_deg, r_f, d):
    """The paper convention's contacts (Sec. 3.2): finger 1 on the right, the pair moved by
    finger 1's contact error r_f (e_x - n), and f_z finger 1's squeeze along its face normal
    (clockwise tilt)."""
    t = math.radians(tilt_deg)
    n = np.array([math.cos(t), -math.sin(t)])
    shift = r_f * (np.array([1.0, 0.0]) - n)
    a1, a2 = np.array([d / 2, 0.0]) + shift, np.array([-d / 2, 0.0]) + shift
    return np.array([[*a1, 0.0], [*a2, 0.0]]), np.array([[-n[0], -n[1], 0, 0, 0, 0]])


def test_with_the_papers_convention_the_3d_E_gives_the_printed_matrix():
    """The printed 4 x 4 of Sec. 3.2 (r_f = 1.5 cm, d = 2 cm, 5 deg): the 3D E with the paper
    convention's contacts and squeeze coordinate, its torque clockwise, is the package's paper
    E to 1e-12 and the printed entries to their 3 decimals (cm)."""
    from tactstiff import stiffness

    (pa, ha), (pc, hc) = _paper_pair(5.0, 0.015, 0.02), _paper_pair(0.0, 0.015, 0.02)
    E7 = grasp3d.stiffness_error_3d(pa, pc, internal=(ha, hc))
    keep, clockwise = [0, 1, 5, 6], np.diag([1.0, 1.0, -1.0, 1.0])
    E = clockwise @ E7[np.ix_(keep, keep)] @ clockwise
    paper = stiffness.stiffness_error(5.0, 0.015, 0.02, convention="paper")
    np.testing.assert_allclose(E, paper, rtol=0, atol=1e-12)
    printed = np.array(
        [[1, 0, 0, 0], [0, 1, 0, 0], [0.131, -0.006, 1, 0], [0, 0.044, -0.044, 0.996]]
    )
    np.testing.assert_allclose(stiffness.in_length_unit(E, 0.01), printed, atol=5e-4)
