"""Sec. 2: the closed form against an independent vector computation and the paper's claims."""

import numpy as np
import pytest
from scipy.optimize import brentq

from tactstiff import friction
from tactstiff.params import PAPER


def contact_geometry(xi, width, tip_radius):
    """Contact points built directly from vectors (no closed form).

    The faces are the lines {x : n.x = -d/2} and {x : n.x = +d/2}; each tip centre sits on the
    horizontal line y = 0 at distance r_f from its face, found by root finding, and the contact
    is the foot of the perpendicular from the centre to the face.
    """
    n = np.array([np.cos(xi), np.sin(xi)])

    def centre(side):
        # signed distance of (x, 0) from the face, outside the object, minus r_f
        def gap(x):
            return side * (n @ np.array([x, 0.0])) - width / 2 - tip_radius

        return np.array([brentq(gap, 0.0, side * 1e3 * (width + tip_radius)), 0.0])

    c1, c2 = centre(-1.0), centre(+1.0)
    p1 = c1 - (n @ c1 + width / 2) * n  # projection onto the left face
    p2 = c2 - (n @ c2 - width / 2) * n
    return p1, p2, n


def cone_angle(xi, width, tip_radius):
    """Angle between the grasp line p1->p2 and the face normal, from dot products."""
    p1, p2, n = contact_geometry(xi, width, tip_radius)
    u = (p2 - p1) / np.linalg.norm(p2 - p1)
    return np.arccos(np.clip(u @ n, -1, 1))


def limit_by_root_finding(mu, width, tip_radius):
    """Solve psi = phi + xi for xi numerically."""
    psi = np.arctan(mu)
    if mu == 0:
        return 0.0
    return brentq(
        lambda xi: cone_angle(xi, width, tip_radius) - psi, 1e-12, np.radians(89.0), xtol=1e-14
    )


@pytest.mark.parametrize("mu", np.linspace(0.0, 3.0, 13))
@pytest.mark.parametrize("d_over_rf", [0.1, 0.3, 1.0, 1.274, 3.0, 10.0])
def test_closed_form_matches_vector_root_finding(mu, d_over_rf):
    width, tip_radius = d_over_rf * 7.0, 7.0
    expected = limit_by_root_finding(mu, width, tip_radius)
    got = np.radians(friction.limiting_orientation(mu, width, tip_radius))
    assert got == pytest.approx(expected, abs=1e-9)


@pytest.mark.parametrize("xi_deg", [-30.0, -5.0, 0.0, 5.0, 14.0, 45.0, 80.0])
@pytest.mark.parametrize("d_over_rf", [0.1, 1.0, 10.0])
def test_grasp_force_angle_eq2_matches_vectors(xi_deg, d_over_rf):
    width, tip_radius = d_over_rf * 3.0, 3.0
    p1, p2, _ = contact_geometry(np.radians(xi_deg), width, tip_radius)
    phi_vec = np.degrees(np.arctan2(p1[1] - p2[1], p2[0] - p1[0]))  # below the horizontal
    assert friction.grasp_force_angle(xi_deg, width, tip_radius) == pytest.approx(phi_vec, abs=1e-9)


def test_eq2_form_of_derivation_equals_printed_eq2():
    dv = friction.derivation()
    import sympy as sp

    vals = {dv.xi: 0.3, dv.r_f: 1.5, dv.d: 2.0}
    r12 = float(dv.r12.subs(vals))
    p1, p2 = (
        np.array(dv.contact_1.subs(vals), dtype=float).ravel(),
        np.array(dv.contact_2.subs(vals), dtype=float).ravel(),
    )
    assert r12 == pytest.approx(np.linalg.norm(p2 - p1), rel=1e-12)
    assert float(dv.phi_eq2.subs(vals)) == pytest.approx(np.arcsin(2 * 1.5 * np.sin(0.3) / r12))
    # the closed form the paper implies: tan(phi + xi) = (1 + 2 r_f / d) tan xi
    assert sp.simplify(dv.tan_cone_angle - (1 + 2 * dv.r_f / dv.d) * sp.tan(dv.xi)) == 0


def test_point_contact_limit_is_friction_cone_angle():
    mu = np.linspace(0, 3, 31)
    expected = np.degrees(np.arctan(mu))
    np.testing.assert_allclose(friction.limiting_orientation(mu, 1.0, 0.0), expected, atol=1e-12)
    np.testing.assert_allclose(friction.limiting_orientation(mu, np.inf, 5.0), expected, atol=1e-12)
    # r_f << d: within 0.2 deg of atan(mu) at d/r_f = 1000
    np.testing.assert_allclose(friction.limiting_orientation(mu, 1000.0, 1.0), expected, atol=0.2)


def test_flat_jaw_limit_is_zero():
    # r_f >> d: d/r_f = 1e-4 leaves less than 0.01 deg at mu = 3
    assert friction.limiting_orientation(3.0, 1e-4, 1.0) < 0.01


def test_typical_hand_lies_in_paper_band():
    lo, hi = PAPER.typical_band_deg
    xi = friction.limiting_orientation(PAPER.typical_mu, 20.0, 20.0)
    assert lo <= xi <= hi
    assert xi == pytest.approx(np.degrees(np.arctan(1 / 3)), abs=1e-12)  # 18.43 deg


def test_inverse_round_trip():
    xi = np.linspace(0.5, 60, 25)
    mu = friction.friction_for_orientation(xi, 20.0, 15.7)
    np.testing.assert_allclose(friction.limiting_orientation(mu, 20.0, 15.7), xi, atol=1e-10)
    assert friction.friction_for_orientation(-10.0, 20, 15.7) == friction.friction_for_orientation(
        10.0, 20, 15.7
    )


def test_broadcasting_shapes():
    mu = np.linspace(0, 1, 5)[:, None]
    ratio = np.array([0.5, 1, 2])[None, :]
    out = friction.limiting_orientation(mu, ratio, 1.0)
    assert out.shape == (5, 3)
    assert isinstance(friction.limiting_orientation(1.0, 2.0, 1.0), float)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"mu": -1.0, "width": 2.0, "tip_radius": 1.0}, "mu"),
        ({"mu": np.nan, "width": 2.0, "tip_radius": 1.0}, "mu"),
        ({"mu": 1.0, "width": 0.0, "tip_radius": 1.0}, "width"),
        ({"mu": 1.0, "width": -2.0, "tip_radius": 1.0}, "width"),
        ({"mu": 1.0, "width": 2.0, "tip_radius": -1.0}, "tip_radius"),
        ({"mu": [0.5, -0.1], "width": 2.0, "tip_radius": 1.0}, "mu"),
    ],
)
def test_invalid_input_names_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=name):
        friction.limiting_orientation(**kwargs)


@pytest.mark.parametrize("xi", [90.0, -90.0, 120.0, np.nan])
def test_tilt_without_equilibrium_is_rejected(xi):
    with pytest.raises(ValueError, match=r"^tilt_deg"):
        friction.grasp_force_angle(xi, 2.0, 1.0)
    with pytest.raises(ValueError, match=r"^tilt_deg"):
        friction.friction_for_orientation(xi, 2.0, 1.0)


def test_generated_functions_keyword_equals_positional_and_name_the_equation():
    funcs = friction._numeric()
    assert set(funcs) == {"xi_max", "mu_min", "phi"}
    mu, xi, rho = np.linspace(0, 2, 7), np.radians(np.linspace(-40, 40, 7)), 0.75
    np.testing.assert_array_equal(funcs.xi_max(mu=mu, rho=rho), funcs.xi_max(mu, rho))
    np.testing.assert_array_equal(funcs.mu_min(xi=xi, rho=rho), funcs.mu_min(xi, rho))
    np.testing.assert_array_equal(funcs.phi(rho=rho, xi=xi), funcs.phi(xi, rho))
    assert "eqs 1-2" in funcs.xi_max.__doc__ and "eq 2" in funcs.phi.__doc__
    assert funcs.xi_max.arg_names == ("mu", "rho")
    with pytest.raises(TypeError, match="missing rho"):
        funcs.xi_max(mu=1.0)
