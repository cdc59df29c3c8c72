"""Sec. 3: grasp map, finger Jacobians and E, against independent numpy builds and the paper."""

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp

from tactstiff import friction, grasp
from tactstiff.params import FINGER_LINKAGE, STIFFNESS_EXAMPLE

EX = STIFFNESS_EXAMPLE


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


def E_np(xi, xi_c, r_f, d, cc):
    act, calc = contacts_np(xi, r_f, d), contacts_np(xi_c, r_f, d)
    return W_np(act[0], act[1], cc) @ np.linalg.inv(W_np(calc[0], calc[1], cc))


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


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: grasp.grasp_map([0.01, 0.0], [0.01, 0.0]), "coincide"),
        (lambda: grasp.grasp_map([0.01, 0.0, 1.0], [0.0, 0.0]), "p1 must have shape"),
        (lambda: grasp.stiffness_error(5, 0.015, 0.0), "width must be > 0"),
        (lambda: grasp.stiffness_error(5, 0.015, -0.02), "width must be > 0"),
        (lambda: grasp.stiffness_error(90, 0.015, 0.02), "xi_deg"),
        (lambda: grasp.stiffness_error(5, -0.015, 0.02), "tip_radius"),
        (lambda: grasp.stiffness_error(5, 0.015, 0.02, convention="x"), "convention"),
        (lambda: grasp.stiffness_error(5, 0.015, 0.02, finger="x"), "finger"),
        (lambda: grasp.stiffness_error(5, 0.015, 0.02, finger="serial", convention="paper"),
         "parallel finger only"),
        (lambda: grasp.finger_jacobian([0.3, 0.3], "parallel"), "singularity"),
        (lambda: grasp.finger_jacobian([0.3, 0.0], "serial"), "singularity"),
        (lambda: grasp.finger_inverse_kinematics([0.0, 0.5], side=1), "reach"),
        (lambda: grasp.finger_forward_kinematics([0.1, 0.2], side=3), "side"),
    ],
)  # fmt: skip
def test_singular_and_invalid_inputs_raise(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --- finger kinematics ----------------------------------------------------------------------


@pytest.mark.parametrize("finger", grasp.FINGERS)
@pytest.mark.parametrize("side", [1, 2])
def test_inverse_forward_kinematics_round_trip(finger, side):
    sign = -1 if side == 1 else 1
    tips = np.stack([sign * np.linspace(0.015, 0.04, 6), np.linspace(-0.02, 0.02, 6)], axis=-1)
    q = grasp.finger_inverse_kinematics(tips, finger, side=side)
    np.testing.assert_allclose(grasp.finger_forward_kinematics(q, finger, side=side), tips,
                               atol=1e-14)  # fmt: skip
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
    np.testing.assert_allclose(grasp.finger_forward_kinematics(q, "serial", side=1),
                               point(q) - offset, atol=1e-15)  # fmt: skip


# --- E: closed forms against the numpy build ------------------------------------------------


def test_rigid_closed_form_matches_numpy_over_grid():
    grid = [(xi, r_f, d, cc) for xi in (-25.0, -5.0, 0.0, 3.0, 12.0, 40.0)
            for r_f in (0.0, 0.005, 0.015) for d in (0.005, 0.02, 0.06)
            for cc in ((0.0, 0.0), (0.004, -0.01), (-0.02, 0.03))]  # fmt: skip
    xi, r_f, d = (np.array([g[i] for g in grid]) for i in range(3))
    cc = np.array([g[3] for g in grid])
    E = grasp.stiffness_error(xi, r_f, d, cc=cc)
    ref = np.array([E_np(g[0], 0.0, g[1], g[2], np.array(g[3])) for g in grid])
    np.testing.assert_allclose(E, ref, atol=1e-12, rtol=0)


def test_rigid_general_assumed_tilt_matches_numpy():
    for xi, xi_c in ((5.0, 2.0), (-10.0, 7.0), (20.0, -3.0)):
        for cc in ((0.0, 0.0), (0.003, 0.02)):
            E = grasp.stiffness_error(xi, 0.015, 0.02, xi_calc_deg=xi_c, cc=cc)
            np.testing.assert_allclose(E, E_np(xi, xi_c, 0.015, 0.02, np.array(cc)),
                                       atol=1e-12, rtol=0)  # fmt: skip


@pytest.mark.parametrize(
    ("convention", "finger"), [("rigid", "parallel"), ("rigid", "serial"), ("paper", "parallel")]
)
def test_E_is_identity_when_actual_equals_calculated(convention, finger):
    xi = np.array([-12.0, 0.0, 5.0, 17.0])
    E = grasp.stiffness_error(xi, 0.015, 0.02, xi_calc_deg=xi, finger=finger,
                              convention=convention, cc=(0.002, -0.004))  # fmt: skip
    np.testing.assert_allclose(E, np.broadcast_to(np.eye(4), E.shape), atol=1e-12)


def test_parallel_top_rows_exact_identity_serial_not():
    xi = np.linspace(-20, 20, 9)
    for conv in grasp.CONVENTIONS:
        E = grasp.stiffness_error(xi, 0.015, 0.02, convention=conv, cc=(0.003, -0.002))
        assert np.array_equal(E[:, :2], np.broadcast_to(np.eye(4)[:2], E[:, :2].shape))
    Es = grasp.stiffness_error(5.0, 0.015, 0.02, finger="serial")
    # the paper's remark: rotating tips couple translational forces (> 1 % here)
    assert np.abs(Es[:2] - np.eye(4)[:2]).max() > 0.01


def test_paper_convention_reproduces_printed_matrix_to_3dp():
    E = grasp.stiffness_error(EX.tilt_deg, EX.tip_radius, EX.width, convention="paper")
    np.testing.assert_allclose(grasp.in_length_unit(E, 0.01), EX.printed_E, atol=5e-4, rtol=0)
    assert np.abs(grasp.in_length_unit(E, 0.01) - EX.printed_E).max() < 5e-4


def test_paper_closed_form_rows_as_stated():
    xi, r_f, d = np.radians(7.0), 0.012, 0.03
    E = grasp.stiffness_error(7.0, r_f, d, convention="paper")
    np.testing.assert_allclose(E[2], [r_f * np.sin(xi), -r_f * (1 - np.cos(xi)), 1, 0],
                               atol=1e-15)  # fmt: skip
    np.testing.assert_allclose(E[3], [0, np.sin(xi) / 2, -np.sin(xi) / d, np.cos(xi)],
                               atol=1e-15)  # fmt: skip


def test_rigid_example_values_against_closed_forms_and_eq2():
    xi_deg, r_f, d = EX.tilt_deg, EX.tip_radius, EX.width
    xi = np.radians(xi_deg)
    E = grasp.stiffness_error(xi_deg, r_f, d)
    expected_22 = (d + 2 * r_f * np.sin(xi) ** 2) / (d * np.cos(xi))
    assert E[2, 2] == pytest.approx(expected_22, rel=1e-14)
    assert round(E[2, 2], 3) == 1.015
    assert E[2, 3] == pytest.approx(-2 * r_f * np.sin(xi), rel=1e-14)  # -2.615 mm
    # grasp-force row from eq 2's grasp-line angle phi (Sec. 2 module, independent path)
    phi = np.radians(friction.grasp_force_angle(xi_deg, d, r_f))
    np.testing.assert_allclose(E[3], [0, 0, np.sin(phi) / d, np.cos(phi)], atol=1e-14)
    np.testing.assert_allclose(E[2, :2], 0, atol=1e-16)


def test_rigid_symbolic_handedness_invariance():
    dv = grasp.derivation()
    assert sp.simplify(dv.rigid_E_midpoint - dv.rigid_E_clockwise) == sp.zeros(4, 4)


def test_vectorised_over_tilts():
    xi = np.linspace(0, 20, 1001)
    E = grasp.stiffness_error(xi, 0.015, 0.02)
    assert E.shape == (1001, 4, 4)
    np.testing.assert_allclose(E[500], grasp.stiffness_error(xi[500], 0.015, 0.02), atol=0)


# --- K_act against a simulation of the controller on the actual contacts --------------------


def simulate_wrench(K_obj, dx, xi, r_f, d, finger):
    """Eqs 3-5 on the calculated model, then the physics of the actual contacts (CC at 0)."""
    L, cc = FINGER_LINKAGE, np.zeros(2)
    act, calc = contacts_np(xi, r_f, d), contacts_np(0.0, r_f, d)
    f_cmd = K_obj @ dx  # eq 3
    f_tip = np.linalg.inv(W_np(calc[0], calc[1], cc)) @ f_cmd  # eq 4 on the assumed contacts
    forces = []
    for i, sign in ((0, -1.0), (1, 1.0)):
        base = np.array([sign * L.base_x, L.base_y])
        q = grasp.finger_inverse_kinematics(act[2 + i], finger, side=i + 1)
        s = q.sum()
        R_T = np.array([[np.cos(s), np.sin(s)], [-np.sin(s), np.cos(s)]])

        def point(x, offset, base=base, R_T=R_T):
            if finger == "parallel":  # tip translates: every tip point moves with the centre
                c = base + L.proximal_length * np.array([np.cos(x[0]), np.sin(x[0])])
                return c + L.distal_length * np.array([np.cos(x[1]), np.sin(x[1])]) + offset
            return serial_contact_point(x, R_T @ offset, base, L.proximal_length,
                                        L.distal_length)  # fmt: skip

        off_calc, off_act = calc[i] - calc[2 + i], act[i] - act[2 + i]
        J_calc = fd_jacobian(lambda x, o=off_calc: point(x, o), q)  # the assumed contact
        J_act = fd_jacobian(lambda x, o=off_act: point(x, o), q)
        tau = J_calc.T @ f_tip[2 * i : 2 * i + 2]  # eq 5 with the controller's J
        forces.append(np.linalg.solve(J_act.T, tau))  # what the actual contact transmits
    u = (act[1] - act[0]) / np.linalg.norm(act[1] - act[0])
    net = forces[0] + forces[1]
    tau = cross(act[0] - cc, forces[0]) + cross(act[1] - cc, forces[1])
    squeeze = (forces[0] - forces[1]) @ u / 2
    return np.array([net[0], net[1], tau, squeeze])


@pytest.mark.parametrize("finger", grasp.FINGERS)
def test_K_act_equals_simulated_controller_wrench(finger):
    K_obj = np.diag([800.0, 600.0, 2.0, 5.0])  # N/m, N/m, N m/rad, grasp force set-point N
    K_obj[0, 1] = K_obj[1, 0] = 50.0
    for xi in (3.0, 9.0):
        for dx in ([0.002, -0.001, 0.03, 1.0], [0.0, 0.004, -0.02, 1.0]):
            got = grasp.restoring_wrench(K_obj, dx, xi, 0.015, 0.02, finger=finger)
            ref = simulate_wrench(K_obj, np.array(dx), xi, 0.015, 0.02, finger)
            np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-8)


def test_in_length_unit_rescales_torque_entries():
    E = np.arange(16.0).reshape(4, 4)
    Ecm = grasp.in_length_unit(E, 0.01)
    assert Ecm[2, 0] == 800 and Ecm[0, 2] == pytest.approx(0.02) and Ecm[2, 2] == 10
    assert Ecm[1, 3] == 7


def test_import_runs_no_sympy_derivation():
    code = ("import tactstiff, tactstiff.grasp as g, tactstiff.figures, tactstiff.__main__; "
            "assert g.derivation.cache_info().currsize == 0; "
            "assert g._numeric.cache_info().currsize == 0")  # fmt: skip
    subprocess.run([sys.executable, "-c", code], check=True)


# --- CLI ------------------------------------------------------------------------------------


def test_cli_stiffness_error_prints_paper_matrix_in_cm(capsys):
    from tactstiff.__main__ import main

    argv = ["stiffness-error", "--tilt", "5", "--tip-radius", "1.5", "--width", "2",
            "--units", "cm", "--convention", "paper"]  # fmt: skip
    assert main(argv) == 0
    out = capsys.readouterr().out
    rows = [line.split()[1:] for line in out.splitlines()
            if line.split()[:1] in (["f_x"], ["f_y"], ["tau"], ["f_z"])]  # fmt: skip
    np.testing.assert_array_equal(np.array(rows, dtype=float), EX.printed_E)
    assert "in cm" in out and "1/cm" in out and "x 1.307" in out  # 0.131 cm = 1.31 mm


def test_cli_stiffness_error_default_mm_rigid(capsys):
    from tactstiff.__main__ import main

    assert main(["stiffness-error", "--tilt", "5", "--tip-radius", "15", "--width", "20"]) == 0
    out = capsys.readouterr().out
    tau = next(line for line in out.splitlines() if line.startswith("tau")).split()[1:]
    assert float(tau[3]) == pytest.approx(-2 * 15 * np.sin(np.radians(5)), abs=5e-4)  # mm
    assert float(tau[2]) == pytest.approx(1.015, abs=5e-4)
    assert "in mm" in out


@pytest.mark.parametrize(
    "argv",
    [["stiffness-error", "--tilt", "5", "--tip-radius", "15", "--width", "0"],
     ["stiffness-error", "--tilt", "95", "--tip-radius", "15", "--width", "20"],
     ["stiffness-error", "--tilt", "5", "--tip-radius", "15", "--width", "20",
      "--finger", "serial", "--convention", "paper"]],
)  # fmt: skip
def test_cli_stiffness_error_bad_input_one_line(argv, capsys):
    from tactstiff.__main__ import main

    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1


# --- figures --------------------------------------------------------------------------------


def test_sec3_figures_write_package_values(tmp_path):
    import matplotlib.pyplot as plt

    from tactstiff import figures, io

    dirs = {"figures_dir": tmp_path, "data_dir": tmp_path}
    for func, stem in ((figures.figure_stiffness_error_entries, "sec3_stiffness_error_entries"),
                       (figures.figure_stiffness_coupling, "sec3_stiffness_coupling"),
                       (figures.figure_serial_finger_coupling, "sec3_serial_finger_coupling")):
        fig = func(**dirs)
        assert "Sec. 3" in fig.get_suptitle()
        assert all(ax.get_ylabel() for ax in fig.axes)  # x labels on the bottom row
        bottom = [ax for ax in fig.axes if ax.get_subplotspec().is_last_row()]
        assert bottom and all("deg" in ax.get_xlabel() for ax in bottom)
        assert (tmp_path / f"{stem}.png").stat().st_size > 0
        plt.close(fig)
    t = io.read_csv(tmp_path / "sec3_serial_finger_coupling.csv")
    E = grasp.stiffness_error(t["tilt_deg"], EX.tip_radius, EX.width, finger="serial")
    np.testing.assert_allclose(t["serial_E03_minus_I"], E[:, 0, 3], rtol=1e-9, atol=1e-15)
    np.testing.assert_array_equal(t["parallel_E10_minus_I"], 0.0)
