"""Sec. 3.2: the stiffness error matrix E and K_act, against numpy builds, a simulated
controller and the paper's printed matrix."""

import numpy as np
import pytest
import sympy as sp
from test_grasp import W_np, contacts_np, cross, fd_jacobian, serial_contact_point

from tactstiff import friction, grasp, stiffness
from tactstiff.params import FINGER_LINKAGE, STIFFNESS_EXAMPLE

EX = STIFFNESS_EXAMPLE


def E_np(xi, xi_c, r_f, d, cc):
    act, calc = contacts_np(xi, r_f, d), contacts_np(xi_c, r_f, d)
    return W_np(act[0], act[1], cc) @ np.linalg.inv(W_np(calc[0], calc[1], cc))


@pytest.mark.parametrize(
    ("call", "match"),
    [
        (lambda: stiffness.stiffness_error(5, 0.015, 0.0), "width must be a length in"),
        (lambda: stiffness.stiffness_error(5, 0.015, -0.02), "width must be a length in"),
        (lambda: stiffness.stiffness_error(90, 0.015, 0.02), "^tilt_deg"),
        (lambda: stiffness.stiffness_error(5, -0.015, 0.02), "tip_radius"),
        (lambda: stiffness.stiffness_error(5, 0.015, 0.02, convention="x"), "convention"),
        (lambda: stiffness.stiffness_error(5, 0.015, 0.02, finger="x"), "finger"),
        (
            lambda: stiffness.stiffness_error(5, 0.015, 0.02, finger="serial", convention="paper"),
            "parallel finger only",
        ),
        (
            lambda: stiffness.stiffness_error_from_contacts(
                ([-0.01, 0.0], [0.01, 0.0]),
                ([-0.01, 0.0], [0.01, 0.0]),
                jacobians_act=(np.eye(2), np.eye(2)),
            ),
            "together",
        ),
    ],
)
def test_invalid_inputs_raise(call, match):
    with pytest.raises(ValueError, match=match):
        call()


# --- E: closed forms against the numpy build ------------------------------------------------


def test_rigid_closed_form_matches_numpy_over_grid():
    grid = [
        (xi, r_f, d, cc)
        for xi in (-25.0, -5.0, 0.0, 3.0, 12.0, 40.0)
        for r_f in (0.0, 0.005, 0.015)
        for d in (0.005, 0.02, 0.06)
        for cc in ((0.0, 0.0), (0.004, -0.01), (-0.02, 0.03))
    ]
    xi, r_f, d = (np.array([g[i] for g in grid]) for i in range(3))
    cc = np.array([g[3] for g in grid])
    E = stiffness.stiffness_error(xi, r_f, d, cc=cc)
    ref = np.array([E_np(g[0], 0.0, g[1], g[2], np.array(g[3])) for g in grid])
    np.testing.assert_allclose(E, ref, atol=1e-12, rtol=0)


def test_rigid_general_assumed_tilt_matches_numpy():
    for xi, xi_c in ((5.0, 2.0), (-10.0, 7.0), (20.0, -3.0)):
        for cc in ((0.0, 0.0), (0.003, 0.02)):
            E = stiffness.stiffness_error(xi, 0.015, 0.02, assumed_tilt_deg=xi_c, cc=cc)
            np.testing.assert_allclose(
                E, E_np(xi, xi_c, 0.015, 0.02, np.array(cc)), atol=1e-12, rtol=0
            )


@pytest.mark.parametrize(
    ("convention", "finger"), [("rigid", "parallel"), ("rigid", "serial"), ("paper", "parallel")]
)
def test_E_is_identity_when_actual_equals_calculated(convention, finger):
    xi = np.array([-12.0, 0.0, 5.0, 17.0])
    E = stiffness.stiffness_error(
        xi,
        0.015,
        0.02,
        assumed_tilt_deg=xi,
        finger=finger,
        convention=convention,
        cc=(0.002, -0.004),
    )
    np.testing.assert_allclose(E, np.broadcast_to(np.eye(4), E.shape), atol=1e-12)


def test_parallel_top_rows_exact_identity_serial_not():
    xi = np.linspace(-20, 20, 9)
    for conv in stiffness.CONVENTIONS:
        E = stiffness.stiffness_error(xi, 0.015, 0.02, convention=conv, cc=(0.003, -0.002))
        assert np.array_equal(E[:, :2], np.broadcast_to(np.eye(4)[:2], E[:, :2].shape))
    Es = stiffness.stiffness_error(5.0, 0.015, 0.02, finger="serial")
    # the paper's remark: rotating tips couple translational forces (> 1 % here)
    assert np.abs(Es[:2] - np.eye(4)[:2]).max() > 0.01


def test_paper_convention_reproduces_printed_matrix_to_3dp():
    E = stiffness.stiffness_error(EX.tilt_deg, EX.tip_radius, EX.width, convention="paper")
    np.testing.assert_allclose(stiffness.in_length_unit(E, 0.01), EX.printed_E, atol=5e-4, rtol=0)
    assert np.abs(stiffness.in_length_unit(E, 0.01) - EX.printed_E).max() < 5e-4


def test_paper_closed_form_rows_as_stated():
    xi, r_f, d = np.radians(7.0), 0.012, 0.03
    E = stiffness.stiffness_error(7.0, r_f, d, convention="paper")
    np.testing.assert_allclose(E[2], [r_f * np.sin(xi), -r_f * (1 - np.cos(xi)), 1, 0], atol=1e-15)
    np.testing.assert_allclose(E[3], [0, np.sin(xi) / 2, -np.sin(xi) / d, np.cos(xi)], atol=1e-15)


def test_rigid_example_values_against_closed_forms_and_eq2():
    xi_deg, r_f, d = EX.tilt_deg, EX.tip_radius, EX.width
    xi = np.radians(xi_deg)
    E = stiffness.stiffness_error(xi_deg, r_f, d)
    expected_22 = (d + 2 * r_f * np.sin(xi) ** 2) / (d * np.cos(xi))
    assert E[2, 2] == pytest.approx(expected_22, rel=1e-14)
    assert round(E[2, 2], 3) == 1.015
    assert E[2, 3] == pytest.approx(-2 * r_f * np.sin(xi), rel=1e-14)  # -2.615 mm
    # grasp-force row from eq 2's grasp-line angle phi (Sec. 2 module, independent path)
    phi = np.radians(friction.grasp_force_angle(xi_deg, d, r_f))
    np.testing.assert_allclose(E[3], [0, 0, np.sin(phi) / d, np.cos(phi)], atol=1e-14)
    np.testing.assert_allclose(E[2, :2], 0, atol=1e-16)


def test_rigid_symbolic_handedness_invariance():
    dv = stiffness.derivation()
    assert sp.simplify(dv.rigid_E_midpoint - dv.rigid_E_clockwise) == sp.zeros(4, 4)


def test_vectorised_over_tilts():
    xi = np.linspace(0, 20, 1001)
    E = stiffness.stiffness_error(xi, 0.015, 0.02)
    assert E.shape == (1001, 4, 4)
    np.testing.assert_allclose(E[500], stiffness.stiffness_error(xi[500], 0.015, 0.02), atol=0)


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
            return serial_contact_point(x, R_T @ offset, base, L.proximal_length, L.distal_length)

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
            got = stiffness.restoring_wrench(K_obj, dx, xi, 0.015, 0.02, finger=finger)
            ref = simulate_wrench(K_obj, np.array(dx), xi, 0.015, 0.02, finger)
            np.testing.assert_allclose(got, ref, rtol=1e-6, atol=1e-8)


def test_coupling_terms_are_K_act_minus_K_obj_for_diagonal_K_obj():
    kt, kr = 1200.0, 0.7
    K_obj = np.diag([kt, kt, kr, 4.0])  # grasp-force set-point in the last column
    xi = np.array([2.0, 9.0, 15.0])
    for conv in stiffness.CONVENTIONS:
        E = stiffness.stiffness_error(xi, 0.015, 0.02, convention=conv)
        K_act = stiffness.actual_stiffness(K_obj, xi, 0.015, 0.02, convention=conv)
        C = stiffness.coupling_terms(E, kt, kr)
        assert C.shape == (3, 4, 3)
        np.testing.assert_allclose(C, (K_act - K_obj)[..., :3], rtol=1e-12, atol=1e-12)
        # per mm and per degree: the SI terms times the unit
        C_mm = stiffness.coupling_terms(E, kt, kr, length_unit=1e-3, angle_unit=np.pi / 180)
        np.testing.assert_allclose(C_mm[..., :2], C[..., :2] * 1e-3, rtol=1e-12)
        np.testing.assert_allclose(C_mm[..., 2], C[..., 2] * np.pi / 180, rtol=1e-12)
    # the paper convention's parasitic torque per x is k_t r_f sin(xi) (printed row 3)
    E = stiffness.stiffness_error(5.0, 0.015, 0.02, convention="paper")
    assert stiffness.coupling_terms(E, kt, kr)[2, 0] == pytest.approx(
        kt * 0.015 * np.sin(np.radians(5.0)), rel=1e-12
    )


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"E": np.eye(3)}, "E must have shape"),
        ({"E": np.eye(4), "length_unit": 0.0}, "length_unit"),
        ({"E": np.eye(4), "translational_stiffness": np.nan}, "translational_stiffness"),
    ],
)
def test_coupling_terms_rejects_bad_input(kwargs, match):
    args = {"translational_stiffness": 1.0, "rotational_stiffness": 1.0, **kwargs}
    E = args.pop("E")
    with pytest.raises(ValueError, match=match):
        stiffness.coupling_terms(E, **args)


def test_generated_E_functions_keyword_equals_positional_and_name_eq11():
    funcs = stiffness._numeric()
    assert set(funcs) == {"rigid_E", "paper_E"}
    xi, r_f, d = np.radians([3.0, 11.0]), 0.015, 0.02
    kw = funcs.rigid_E(xi=xi, r_f=r_f, d=d, cx=0.001, cy=-0.002)
    np.testing.assert_array_equal(kw, funcs.rigid_E(xi, r_f, d, 0.001, -0.002))
    assert kw.shape == (2, 4, 4)
    np.testing.assert_array_equal(
        funcs.paper_E(xi=xi, xi_c=0.0, r_f=r_f, d=d, cx=0.0, cy=0.0),
        funcs.paper_E(xi, 0.0, r_f, d, 0.0, 0.0),
    )
    for f in funcs.values():
        assert "eq 11" in f.__doc__
    with pytest.raises(TypeError, match="unexpected"):
        funcs.rigid_E(xi=xi, r_f=r_f, d=d, cx=0.0, c_y=0.0)


def test_in_length_unit_rescales_torque_entries():
    E = np.arange(16.0).reshape(4, 4)
    Ecm = stiffness.in_length_unit(E, 0.01)
    assert Ecm[2, 0] == 800 and Ecm[0, 2] == pytest.approx(0.02) and Ecm[2, 2] == 10
    assert Ecm[1, 3] == 7


# --- CLI ------------------------------------------------------------------------------------


def test_cli_stiffness_error_prints_paper_matrix_in_cm(capsys):
    from tactstiff.__main__ import main

    argv = [
        "stiffness-error",
        "--tilt",
        "5",
        "--tip-radius",
        "1.5",
        "--width",
        "2",
        "--units",
        "cm",
        "--convention",
        "paper",
    ]
    assert main(argv) == 0
    out = capsys.readouterr().out
    rows = [
        line.split()[1:]
        for line in out.splitlines()
        if line.split()[:1] in (["f_x"], ["f_y"], ["tau"], ["f_z"])
    ]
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
    [
        ["stiffness-error", "--tilt", "5", "--tip-radius", "15", "--width", "0"],
        ["stiffness-error", "--tilt", "95", "--tip-radius", "15", "--width", "20"],
        [
            "stiffness-error",
            "--tilt",
            "5",
            "--tip-radius",
            "15",
            "--width",
            "20",
            "--finger",
            "serial",
            "--convention",
            "paper",
        ],
    ],
)
def test_cli_stiffness_error_bad_input_one_line(argv, capsys):
    from tactstiff.__main__ import main

    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1
