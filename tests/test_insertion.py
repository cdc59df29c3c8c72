"""Sec. 5.2: insertion conditions vs independent geometry, the paper's number, the CLI."""

import numpy as np
import pytest
from scipy.optimize import brentq

from tactstiff import insertion
from tactstiff.__main__ import main
from tactstiff.params import INSERTION, MM, PAPER, PEG

D_PEG, CLEAR = PEG.diameter, PEG.clearance


def test_paper_six_degrees_gives_4_7_mm():
    lever = insertion.lever_arm_from_paper()
    assert lever == pytest.approx(44.96e-3, abs=0.01e-3)  # 4.7 / sin 6 deg
    assert INSERTION.lever_arm == pytest.approx(lever, rel=1e-15)
    tip = insertion.tip_lateral_error(PAPER.insertion_tilt_deg, INSERTION.lever_arm)
    assert tip == pytest.approx(PAPER.insertion_tip_error, abs=0.05 * MM)
    assert not insertion.crosses_chamfer(tip, PEG.chamfer, D_PEG, CLEAR)
    assert tip / PEG.chamfer > 9  # "far exceeds the chamfer width of 0.5 mm"


def test_tilt_for_tip_error_inverts_tip_error():
    tilt = np.linspace(-30, 30, 61)
    e = insertion.tip_lateral_error(tilt, 45.0)
    np.testing.assert_allclose(insertion.tilt_for_tip_error(e, 45.0), tilt, atol=1e-12)


def test_small_angle_tip_error_within_theta2_over_6():
    dv = insertion.derivation()
    for deg in (1.0, 6.0, 10.0):
        th = np.radians(deg)
        exact = float(dv.tip_error.subs({dv.theta: th, dv.L: 1}))
        small = float(dv.tip_error_small.subs({dv.theta: th, dv.L: 1}))
        assert small / exact - 1 == pytest.approx(th**2 / 6, rel=0.02)  # Taylor of th / sin th


def section_width(theta, d):
    """Independent: width, across the slot, of the horizontal section of a tilted cylinder.

    The cylinder (diameter d) has its axis through the origin along a = (sin t, 0, cos t),
    tilted about y (parallel to the slot walls). A point (x, 0, 0) of the horizontal plane
    is on the surface when its distance from the axis, |p - (p.a) a|, is d/2; root-find x.
    """
    axis = np.array([np.sin(theta), 0.0, np.cos(theta)])

    def gap(x):
        p = np.array([x, 0.0, 0.0])
        return np.linalg.norm(p - (p @ axis) * axis) - d / 2

    return 2 * brentq(gap, 0.0, 100 * d, xtol=1e-14)


@pytest.mark.parametrize("clear", [0.01, 0.3, 2.0])
def test_entry_limit_matches_tilted_cylinder_geometry(clear):
    d = 10.0
    theta_m = np.radians(insertion.max_entry_tilt(d, clear))
    root = brentq(lambda th: section_width(th, d) - (d + clear), 0.0, 1.5, xtol=1e-14)
    assert root == pytest.approx(theta_m, abs=1e-9)


@pytest.mark.parametrize("c", [1e-4, 7.9e-4, 1e-2, 3e-2])
def test_entry_limit_small_angle_form(c):
    d = 12.7
    big_d = d / (1 - c)
    exact = insertion.max_entry_tilt(d, big_d - d)
    small = insertion.max_entry_tilt(d, big_d - d, small_angle=True)
    assert exact == pytest.approx(np.degrees(np.arccos(1 - c)), rel=1e-12)
    assert exact / small - 1 == pytest.approx(c / 12, rel=0.05)  # next series term


def two_point_depth_by_vectors(theta, d, big_d):
    """Independent: place the tip corner on the right wall, find the depth l by root finding."""
    u = np.array([-np.sin(theta), np.cos(theta)])  # peg axis, tip -> grasp
    n = np.array([np.cos(theta), np.sin(theta)])  # across the peg
    corner = np.array([big_d / 2, 0.0])
    other = corner - d * n  # second tip corner

    def x_at(lam):  # x of the point on the far side of the peg at distance lam from the tip
        return (other + lam * u)[0] + big_d / 2

    return brentq(x_at, 0.0, 1e6 * big_d)


@pytest.mark.parametrize("deg", [0.05, 0.2, 1.0, 2.0])
def test_two_point_depth_matches_vectors_and_small_angle(deg):
    d, clear = D_PEG, CLEAR
    theta = np.radians(deg)
    big_d = d + clear
    depth = insertion.two_point_contact_depth(deg, d, clear)
    assert depth == pytest.approx(two_point_depth_by_vectors(theta, d, big_d), rel=1e-9)
    small = insertion.two_point_contact_depth(deg, d, clear, small_angle=True)
    # l = c D / theta + theta (D/2 - c D / 3) + O(theta^3): the difference is the second term
    assert depth - small == pytest.approx(theta * big_d / 2, rel=0.01)


def test_two_point_depth_limits():
    theta_m = insertion.max_entry_tilt(D_PEG, CLEAR)
    out = insertion.two_point_contact_depth([0.0, theta_m * 1.01], D_PEG, CLEAR)
    assert np.isinf(out[0]) and np.isnan(out[1])


@pytest.mark.parametrize("mu", [0.05, 0.2, 1.0])
@pytest.mark.parametrize("c", [1e-4, 7.9e-4, 1e-3])
def test_wedging_tilt_is_where_depth_equals_mu_d(mu, c):
    d = 12.7
    clear = d * c / (1 - c)
    theta_w = insertion.wedging_tilt(d, clear, mu)
    depth = insertion.two_point_contact_depth(theta_w, d, clear)
    assert depth == pytest.approx(mu * (d + clear), rel=1e-9)  # Whitney: l / D = mu
    small = insertion.wedging_tilt(d, clear, mu, small_angle=True)
    assert small == pytest.approx(np.degrees(c / mu), rel=1e-12)
    # depth / D ~ c / theta + theta / 2 gives theta_w ~ (c / mu)(1 + k), k = c / (2 mu^2)
    k = c / (2 * mu**2)
    assert k * (1 - 1e-6) <= theta_w / small - 1 <= k + 5 * k**2
    just_above, just_below = theta_w * 1.001, theta_w * 0.999
    assert insertion.wedging_possible(just_above, d, clear, mu)
    assert not insertion.wedging_possible(just_below, d, clear, mu)


def test_no_wedging_when_friction_below_sin_theta_m():
    c = insertion.clearance_ratio(D_PEG, CLEAR)
    mu = 0.9 * np.sqrt(2 * c - c**2)
    assert np.isinf(insertion.wedging_tilt(D_PEG, CLEAR, mu))
    tilts = np.linspace(0.01, insertion.max_entry_tilt(D_PEG, CLEAR) * 0.999, 50)
    assert not insertion.wedging_possible(tilts, D_PEG, CLEAR, mu).any()


def test_chamfer_allowance_is_chamfer_plus_radial_clearance():
    assert insertion.chamfer_allowance(0.5, 12.7, 0.01) == pytest.approx(0.505, rel=1e-12)
    assert insertion.crosses_chamfer([0.504, -0.504], 0.5, 12.7, 0.01).all()
    assert not insertion.crosses_chamfer(0.506, 0.5, 12.7, 0.01)


@pytest.mark.parametrize(
    ("func", "args", "name"),
    [
        (insertion.tip_lateral_error, (6.0, -1.0), "lever_arm"),
        (insertion.tip_lateral_error, (95.0, 45.0), "tilt_deg"),
        (insertion.max_entry_tilt, (0.0, 0.01), "peg_diameter"),
        (insertion.max_entry_tilt, (12.7, -0.01), "slot_clearance"),
        (insertion.wedging_tilt, (12.7, 0.01, 0.0), "mu"),
        (insertion.chamfer_allowance, (-0.5, 12.7, 0.01), "chamfer"),
        (insertion.tilt_for_tip_error, (50.0, 45.0), "tip_error"),
    ],
)
def test_bad_arguments_name_themselves(func, args, name):
    with pytest.raises(ValueError, match=name):
        func(*args)


# --- CLI --------------------------------------------------------------------------------------


def test_cli_budget_paper_tilt(capsys):
    assert main(["budget", "--tilt", "6"]) == 0
    out = capsys.readouterr().out
    assert "tip lateral error = 4.7 mm" in out
    assert "chamfer: fails" in out and "entry: fails" in out


def test_cli_budget_own_peg_in_inches(capsys):
    assert (
        main(
            [
                "budget",
                "--tilt",
                "0.3",
                "--units",
                "in",
                "--diameter",
                "0.5",
                "--clearance",
                "0.001",
                "--lever-arm",
                "2",
                "--chamfer",
                "0.02",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert f"tip lateral error = {2 * np.sin(np.radians(0.3)):.4g} in" in out
    assert "chamfer: passes" in out


@pytest.mark.parametrize(
    "argv",
    [
        ["budget", "--tilt", "95"],
        ["budget", "--tilt", "6", "--diameter", "-1"],
        ["budget", "--tilt", "6", "--slot-friction", "0"],
        ["budget", "--tilt", "6", "--lever-arm", "abc"],
        ["budget"],
    ],
)
def test_cli_budget_bad_input_one_line_exit_2(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1


def test_generated_functions_keyword_equals_positional():
    funcs = insertion._numeric()
    assert set(funcs) == {"depth", "theta_max", "wedge_tilt"}
    theta, c, mu = np.radians([0.1, 0.5, 1.0]), np.array([1e-4, 1e-3, 1e-2]), 0.2
    d, big_d = 12.7, 12.71
    depth = funcs.depth(theta=theta, d=d, D=big_d)
    np.testing.assert_array_equal(depth, funcs.depth(theta, d, big_d))
    np.testing.assert_array_equal(funcs.theta_max(c=c), funcs.theta_max(c))
    np.testing.assert_array_equal(funcs.wedge_tilt(mu=mu, c=c), funcs.wedge_tilt(c, mu))
    assert all("Whitney 1982" in f.__doc__ for f in funcs.values())
