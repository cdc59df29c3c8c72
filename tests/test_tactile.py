"""Sec. 4.2: the array forward model against quadrature and closed forms, and the schemes."""

import subprocess
import sys
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad

from tactstiff import friction, tactile
from tactstiff.__main__ import main
from tactstiff.params import FINGERTIP, MM, TACTILE_ARRAY, TACTILE_MODEL
from tactstiff.tactile import analysis as tactile_analysis
from tactstiff.tactile import forward as tactile_forward

Z = FINGERTIP.cover_thickness / MM  # 2.4 mm
P = TACTILE_ARRAY.pitch / MM  # 2 mm
LINE = replace(TACTILE_MODEL, detection_force=0.0)  # locate the tiny loads of the line-load limit


def flamant(u, z=Z):
    """Unit line-load kernel sigma_z / P = 2 z^3 / (pi r^4), r^2 = z^2 + u^2, written directly."""
    return 2 * z**3 / (np.pi * (z * z + u * u) ** 2)


def hertz_half_width(force):
    e_star = TACTILE_MODEL.elastic_modulus / (1 - TACTILE_MODEL.poisson_ratio**2)
    fp = force / TACTILE_MODEL.contact_length
    return np.sqrt(4 * fp * FINGERTIP.contact_radius / (np.pi * e_star)) / MM


# --- derivation ------------------------------------------------------------------------------


def test_kernel_integrals_are_consistent():
    dv = tactile.derivation()
    assert sp.simplify(sp.diff(dv.kernel_cdf, dv.x) - dv.kernel.subs(dv.u, dv.x)) == 0
    assert sp.simplify(sp.diff(dv.kernel_cdf_antiderivative, dv.x) - dv.kernel_cdf) == 0
    assert sp.limit(dv.kernel_cdf, dv.x, sp.oo) == 1
    x = np.linspace(-30, 30, 601)
    cdf = tactile_forward.kernel_numeric().kernel_cdf
    np.testing.assert_allclose(tactile_forward.kernel_cdf(x, Z), cdf(x=x, z=Z), atol=1e-14)
    kern = tactile_forward.kernel_numeric().kernel
    np.testing.assert_allclose(kern(u=x, z=Z), flamant(x), rtol=1e-14)


def test_cheap_kernel_cdf_is_the_definite_integral_and_render_needs_only_it():
    kd = tactile.kernel_derivation()
    definite = sp.simplify(sp.integrate(kd.kernel, (kd.u, -sp.oo, kd.x)))
    assert kd.kernel_cdf == definite  # the same expression, so the same numerics
    assert tactile.derivation().kernel_cdf == kd.kernel_cdf
    code = (
        "import tactstiff.tactile as t; t.render_frame(1.0, 0.5, 2.0, noise=False); "
        "assert t.derivation.cache_info().currsize == 0"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.mark.parametrize("f", [0.1, 0.5, 1 / P, 0.8])
def test_kernel_fourier_transform_vs_quadrature(f):
    dv = tactile.derivation()
    closed = float(dv.kernel_ft.subs({dv.f: f, dv.z: Z}))
    numeric = 2 * quad(flamant, 0, np.inf, weight="cos", wvar=2 * np.pi * f)[0]  # QAWF
    assert closed == pytest.approx(numeric, rel=1e-6, abs=1e-10)


def test_bias_closed_forms_are_the_named_limits():
    dv = tactile.derivation()
    issue_form = (
        -(4 * sp.pi * dv.z**2 / dv.p)
        * sp.exp(-2 * sp.pi * dv.z / dv.p)
        * sp.sin(2 * sp.pi * dv.s0 / dv.p)
    )
    assert sp.simplify(dv.centroid_bias_point - issue_form) == 0


# --- forward model ---------------------------------------------------------------------------


@pytest.mark.parametrize("force", [0.5, 2.0, 5.0])
def test_flamant_spreading_over_elements_vs_quadrature(force):
    """Element forces vs nested scipy quadrature of Hertz pressure * Flamant kernel."""
    arc0, ax0 = 1.3, -0.7
    frame = tactile.render_frame(arc0, ax0, force, noise=False)
    b = hertz_half_width(force)
    length = TACTILE_MODEL.contact_length / MM
    rows, cols = tactile.element_centres_mm()

    def sigma_across(x):  # stress at the sensing layer per unit total force, 1/mm
        hertz = lambda t: (2 / (np.pi * b)) * np.sqrt(1 - ((t - arc0) / b) ** 2)  # noqa: E731
        return quad(lambda t: hertz(t) * flamant(x - t), arc0 - b, arc0 + b, epsabs=1e-13)[0]

    def sigma_along(y):
        return quad(
            lambda t: flamant(y - t) / length, ax0 - length / 2, ax0 + length / 2, epsabs=1e-13
        )[0]

    for i in (2, 4, 5, 7):
        across = quad(sigma_across, rows[i] - P / 2, rows[i] + P / 2, epsabs=1e-12)[0]
        for j in (0, 3, 6):
            along = quad(sigma_along, cols[j] - P / 2, cols[j] + P / 2, epsabs=1e-12)[0]
            assert frame[i, j] == pytest.approx(force * across * along, rel=2e-6, abs=1e-10)


def test_wide_array_collects_the_whole_load():
    wide = replace(TACTILE_ARRAY, rows=401, cols=401)
    frame = tactile.render_frame(0.3, -0.2, 2.0, noise=False, array=wide)
    # Tail beyond +-400 mm of the u^-4 kernel: ~ z^3 / (3 pi 400^3) per side, negligible.
    assert frame.sum() == pytest.approx(2.0, rel=1e-6)


def test_vectorised_render_equals_single_frames():
    arc = np.array([-5.0, 0.0, 2.3, 7.9])
    axial = np.array([1.0, -3.0, 0.0, 0.5])
    force = np.array([0.5, 2.0, 4.0, 1.0])
    stack = tactile.render_frame(arc, axial, force, noise=False)
    assert stack.shape == (4, 8, 8)
    for k in range(4):
        single = tactile.render_frame(arc[k], axial[k], force[k], noise=False)
        assert single.shape == (8, 8)
        np.testing.assert_allclose(stack[k], single, rtol=1e-13)
    est = tactile.locate_thresholded_centroid(stack)
    for k in range(4):
        one = tactile.locate_thresholded_centroid(stack[k])
        assert est.arc_mm[k] == pytest.approx(one.arc_mm) and est.found[k] == one.found


def test_noise_is_seeded_and_reproducible():
    a = tactile.render_frame(1.0, 0.0, 2.0, rng=np.random.default_rng(5))
    b = tactile.render_frame(1.0, 0.0, 2.0, rng=np.random.default_rng(5))
    c = tactile.render_frame(1.0, 0.0, 2.0, rng=np.random.default_rng(6))
    np.testing.assert_array_equal(a, b)
    assert np.abs(a - c).max() > 0


def test_scan_times_at_25_hz():
    t = tactile.scan_times(1.0)
    assert t.size == 25 and np.allclose(np.diff(t), 0.04)


# --- calibration and noise ---------------------------------------------------------------------


def test_two_load_calibration_is_exact_on_linear_readings():
    rng = np.random.default_rng(0)
    sens, off = rng.uniform(100, 300, (8, 8)), rng.uniform(10, 40, (8, 8))
    est_sens, est_off = tactile.two_load_calibration(off + sens * 0.1, off + sens * 0.6, 0.1, 0.6)
    np.testing.assert_allclose(est_sens, sens, rtol=1e-12)
    np.testing.assert_allclose(est_off, off, rtol=1e-12)


def test_calibration_recovers_gains_and_offsets_noiseless():
    model = replace(TACTILE_MODEL, noise_counts=0.0)
    s = tactile.make_sensor(3, model=model)
    # Each averaged reading is off by at most half a count (rounding).
    gain_bound = 1.0 / (model.counts_per_newton * model.calibration_force)
    assert np.abs(s.gain_estimate - s.gain).max() <= gain_bound + 1e-12
    assert np.abs(s.offset_estimate - s.offset).max() <= 0.5 + 1e-12
    assert s.gain.std() > 0.08  # the spread being corrected is real (15 % rms)


def test_calibration_error_with_noise_matches_prediction():
    m = TACTILE_MODEL
    s = tactile.make_sensor(11, model=m)
    mean_sd = np.sqrt((m.noise_counts**2 + 1 / 12) / m.calibration_frames)
    gain_sd = np.sqrt(2) * mean_sd / (m.counts_per_newton * m.calibration_force)
    rms_gain = np.sqrt(np.mean((s.gain_estimate - s.gain) ** 2))
    rms_off = np.sqrt(np.mean((s.offset_estimate - s.offset) ** 2))
    # 64 elements: the RMS of 64 normal draws is within +-30 % of sigma with p > 0.99.
    assert rms_gain == pytest.approx(gain_sd, rel=0.3)
    assert rms_off == pytest.approx(mean_sd, rel=0.3)


def test_corrected_frame_removes_gain_and_offset_spread():
    ideal = tactile.render_frame(-2.0, 1.0, 2.0, noise=False)
    sensor = tactile.default_sensor(1)
    raw = tactile.read_raw(ideal, sensor, noise=False)
    uncorrected = (raw - TACTILE_MODEL.offset_mean_counts) / TACTILE_MODEL.counts_per_newton
    corrected = tactile.correct(raw, sensor)
    assert np.abs(corrected - ideal).max() < 0.25 * np.abs(uncorrected - ideal).max()


def test_centroid_noise_statistics_vs_linearised_prediction():
    n = 20000
    rng = np.random.default_rng(42)
    arc = np.full(n, 1.3)
    frames = tactile.render_frame(arc, -0.7, 2.0, rng=rng)
    est = tactile.locate_centroid(frames)
    sd_arc, sd_axial = tactile.centroid_noise_std(frames.mean(axis=0))
    # Sample sd of 20000 draws: relative standard error 0.5 %; quantisation is modelled as
    # uniform noise of 1/12 count^2, which holds to a few % at 1 count rms noise.
    assert est.arc_mm.std() == pytest.approx(sd_arc, rel=0.04)
    assert est.axial_mm.std() == pytest.approx(sd_axial, rel=0.04)


# --- localisation ----------------------------------------------------------------------------


@pytest.mark.parametrize("scheme", tactile.SCHEMES)
def test_symmetric_contact_on_element_centre_located_exactly(scheme):
    """On a 9 x 9 array the centre is an element centre and the frame is exactly symmetric."""
    odd = replace(TACTILE_ARRAY, rows=9, cols=9)
    frame = tactile.render_frame(0.0, 0.0, 2.0, noise=False, array=odd)
    est = tactile.locate(frame, scheme, array=odd)
    assert est.found
    assert est.arc_mm == pytest.approx(0.0, abs=1e-12)
    assert est.axial_mm == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("scheme", ["thresholded_centroid", "peak", "fit"])
@pytest.mark.parametrize("arc", [-5.0, -3.0, -1.0, 1.0, 3.0, 5.0])
@pytest.mark.parametrize("axial", [-1.0, 1.0])
def test_element_centre_exact_on_the_paper_array(scheme, arc, axial):
    """Schemes that use a window about the peak are exact on every interior element centre."""
    frame = tactile.render_frame(arc, axial, 2.0, noise=False)
    est = tactile.locate(frame, scheme)
    assert est.arc_mm == pytest.approx(arc, abs=1e-9)
    assert est.axial_mm == pytest.approx(axial, abs=1e-9)


def test_plain_centroid_at_array_centre_exact_and_edge_truncation_bias():
    """The 8x8 plain centroid is exact only at the array centre. At an element centre x0 an
    infinite array would be exact by symmetry, so the error is the moment of the elements the
    finite array lacks: -sum_missing (x_i - x0) f_i / sum_present f_i (line load). Its
    continuum form -(z^3/pi)[1/(z^2+(D-x0)^2) - 1/(z^2+(D+x0)^2)] (D = 8 mm) is within 5 %."""
    est = tactile.locate_centroid(tactile.render_frame(0.0, 0.0, 2.0, noise=False))
    assert est.arc_mm == pytest.approx(0.0, abs=1e-12)
    x0 = np.array([1.0, 3.0, 5.0])
    frame = tactile.render_frame(x0, 0.0, 1e-4, noise=False)
    est = tactile.locate_centroid(frame, model=LINE)
    d = TACTILE_ARRAY.rows / 2 * P
    cdf = tactile_forward.kernel_cdf
    k = np.arange(1, 20001) * P  # missing element centres beyond the edges, distance from D
    missing = []
    for x in x0:
        centres = np.concatenate([d - P / 2 + k, -d + P / 2 - k])
        f = cdf(centres + P / 2 - x, Z) - cdf(centres - P / 2 - x, Z)
        missing.append(-np.sum((centres - x) * f) / (1 - f.sum()))
    np.testing.assert_allclose(est.arc_mm - x0, missing, atol=2e-5)
    on_array = cdf(d - x0, Z) - cdf(-d - x0, Z)
    continuum = -(Z**3 / np.pi) * (1 / (Z**2 + (d - x0) ** 2) - 1 / (Z**2 + (d + x0) ** 2))
    np.testing.assert_allclose(est.arc_mm - x0, continuum / on_array, rtol=0.05)
    assert np.all(est.arc_mm - x0 < -0.03)


@pytest.mark.parametrize("x0", [0.2, 0.5, 0.7, -0.35])
def test_centroid_bias_point_sampling_matches_the_issue_closed_form(x0):
    """Point sampling of a line load on an effectively infinite array reproduces
    -(4 pi z^2/p) exp(-2 pi z/p) sin(2 pi x0/p) (0.0192 mm amplitude) within 2 % of it."""
    wide = replace(TACTILE_ARRAY, rows=201)
    point = replace(TACTILE_MODEL, element_width=0.0)
    frame = tactile.render_frame(x0, 0.0, 1e-6, noise=False, model=point, array=wide)
    est = tactile.locate_centroid(frame, model=replace(point, detection_force=0.0), array=wide)
    issue = -(4 * np.pi * Z**2 / P) * np.exp(-2 * np.pi * Z / P) * np.sin(2 * np.pi * x0 / P)
    amplitude = (4 * np.pi * Z**2 / P) * np.exp(-2 * np.pi * Z / P)
    assert est.arc_mm - x0 == pytest.approx(issue, abs=0.02 * amplitude)
    assert tactile.centroid_bias_closed_form(x0, 0.0, point_sampling=True) == pytest.approx(issue)


@pytest.mark.parametrize("force", [1e-6, 2.0])
@pytest.mark.parametrize("x0", [0.25, 0.5, 0.8])
def test_centroid_bias_area_integrated_matches_generalised_closed_form(force, x0):
    """Elements integrating over the full pitch null the first harmonic of the kernel, so the
    model's bias is (1/pi) d/df[k^ P^ B^] at 1/p: 0.0029 mm for a line load, 0.0004 mm at 2 N,
    6.7x and 53x below the point-sampling formula. Checked within 3 % of its amplitude."""
    wide = replace(TACTILE_ARRAY, rows=201)
    frame = tactile.render_frame(x0, 0.0, force, noise=False, array=wide)
    est = tactile.locate_centroid(frame, model=LINE, array=wide)
    predicted = tactile.centroid_bias_closed_form(x0, force)
    amplitude = abs(tactile.centroid_bias_closed_form(P / 4, force))
    assert est.arc_mm - x0 == pytest.approx(predicted, abs=0.03 * amplitude + 1e-7)
    point = abs(tactile.centroid_bias_closed_form(P / 4, 0.0, point_sampling=True))
    assert amplitude < point / 6


@pytest.mark.parametrize("scheme", tactile.SCHEMES)
def test_no_contact_returns_flag_not_a_location(scheme):
    frames = tactile.render_frame([0.0, 1.0], 0.0, [0.0, 2.0], rng=3)
    est = tactile.locate(frames, scheme)
    assert list(est.found) == [False, True]
    assert np.isnan(est.arc_mm[0]) and np.isnan(est.angle_deg[0]) and np.isfinite(est.arc_mm[1])
    single = tactile.locate(np.zeros((8, 8)), scheme)
    assert single.found is False and np.isnan(single.arc_mm)


def test_angle_from_arc_uses_sensing_layer_radius():
    est = tactile.locate_peak(tactile.render_frame(3.0, 0.0, 2.0, noise=False))
    assert est.angle_deg == pytest.approx(np.degrees(3.0e-3 / 13.3e-3))
    assert tactile.angle_to_arc_mm(est.angle_deg) == pytest.approx(3.0)


def test_force_estimate_is_the_frame_sum():
    frame = tactile.render_frame(0.0, 0.0, 2.0, noise=False)
    assert tactile.locate_fit(frame).force_n == pytest.approx(frame.sum())
    assert 0.9 * 2.0 < frame.sum() < 2.0  # a few % of the spread load falls off the array


# --- orientation from touch -------------------------------------------------------------------


def _tip_angles_from_friction_geometry(xi_deg, width=20.0, tip_radius=15.7):
    """Contact angles on both tips from tactstiff.friction.derivation() contact points."""
    dv = friction.derivation()
    subs = {dv.r_f: tip_radius, dv.d: width}
    a = sp.lambdify(dv.xi, dv.half_span.subs(subs))
    p1 = sp.lambdify(dv.xi, dv.contact_1.subs(subs))
    p2 = sp.lambdify(dv.xi, dv.contact_2.subs(subs))
    out = []
    for xi in np.radians(np.atleast_1d(xi_deg)):
        half = float(a(xi))
        v1 = np.ravel(p1(xi)).astype(float) - [-half, 0.0]  # from tip-1 centre to contact
        v2 = [half, 0.0] - np.ravel(p2(xi)).astype(float)  # tip 2: contact seen from inward
        out.append((np.degrees(np.arctan2(v1[1], v1[0])), np.degrees(np.arctan2(v2[1], v2[0]))))
    return np.array(out).T


def test_orientation_from_touch_recovers_tilt_from_friction_geometry():
    xi = np.array([-10.0, -6.5, 0.0, 3.0, 14.0])
    a1, a2 = _tip_angles_from_friction_geometry(xi)
    est = tactile.orientation_from_touch(a1, a2, angle_sigma_deg=0.4)
    np.testing.assert_allclose(est.xi_deg, xi, atol=1e-10)
    np.testing.assert_allclose(est.mismatch_deg, 0.0, atol=1e-10)
    np.testing.assert_allclose(est.sigma_deg, 0.4 / np.sqrt(2))
    assert tactile.orientation_from_touch(2.0, 4.0, (0.3, 0.4)).sigma_deg == pytest.approx(0.25)


def test_orientation_through_the_sensor_chain():
    """Friction-geometry contacts -> frames -> thresholded centroid -> tilt (noiseless)."""
    xi = np.array([-10.0, -6.5, 0.0, 3.0, 9.0])
    a1, a2 = _tip_angles_from_friction_geometry(xi)
    sensed = [
        tactile.locate_thresholded_centroid(
            tactile.render_frame(tactile.angle_to_arc_mm(a), 0.0, 2.0, noise=False)
        ).angle_deg
        for a in (a1, a2)
    ]
    est = tactile.orientation_from_touch(*sensed, angle_sigma_deg=0.0)
    # Noiseless thresholded-centroid arc error is < 0.08 mm inside the array: 0.35 deg.
    assert np.abs(est.xi_deg - xi).max() < 0.35


def test_orientation_error_from_touch_is_reproducible_and_consistent():
    a = tactile.orientation_error_from_touch(n=500, rng=7)
    b = tactile.orientation_error_from_touch(n=500, rng=7)
    assert a.rms_deg == b.rms_deg and a.found_fraction == 1.0
    assert abs(a.mean_deg) <= a.rms_deg <= a.worst_deg
    # Read-out noise only adds error (same grasps, same scheme).
    assert a.rms_deg > tactile.orientation_error_from_touch(noise=False, n=500, rng=7).rms_deg
    # The per-finger model sigma / sqrt(2) is the tilt uncertainty if fingers are independent.
    sigma = tactile.contact_angle_sigma_deg()
    assert tactile.orientation_from_touch(0.0, 0.0, sigma).sigma_deg == pytest.approx(
        sigma / np.sqrt(2)
    )


def test_orientation_sigma_comes_only_from_the_caller():
    """Not given, the uncertainty is unknown (NaN); nothing runs a Monte Carlo behind it."""
    est = tactile.orientation_from_touch([1.0, 2.0], [3.0, 2.0])
    np.testing.assert_array_equal(est.xi_deg, [2.0, 2.0])
    assert np.isnan(est.sigma_deg).all()
    code = (
        "import tactstiff.tactile as t; t.orientation_from_touch(1.0, 2.0); "
        "from tactstiff.tactile import analysis as a; "
        "assert a.contact_angle_sigma_deg.cache_info().currsize == 0"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_contact_angle_sigma_is_the_rms_angle_error_of_the_thresholded_centroid():
    arc, axial, force = tactile.random_contacts(4000, rng=0)
    frames = tactile.render_frame(arc, axial, force, rng=1)
    err = tactile.locate_thresholded_centroid(frames).angle_deg - np.degrees(
        arc * MM / FINGERTIP.sensor_radius
    )
    expected = np.sqrt(np.nanmean(err**2))
    assert tactile.contact_angle_sigma_deg() == pytest.approx(expected, rel=1e-9)
    assert tactile.contact_angle_sigma_deg(4000, 0) == tactile.contact_angle_sigma_deg()
    assert 0.05 < expected < 1.0  # a fraction of the 8.6 deg pitch


# --- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: tactile.render_frame(0.0, 0.0, -1.0), "force_n"),
        (lambda: tactile.render_frame(np.nan, 0.0, 1.0), "arc_mm"),
        (lambda: tactile.render_frame(0.0, np.inf, 1.0), "axial_mm"),
        (lambda: tactile.locate_thresholded_centroid(np.ones((8, 8)), 1.5), "threshold"),
        (lambda: tactile.locate_thresholded_centroid(np.ones((8, 8)), -0.1), "threshold"),
        (lambda: tactile.locate_centroid(np.ones((8, 7))), "frame"),
        (lambda: tactile.locate_peak(np.ones(64)), "frame"),
        (lambda: tactile.locate_fit(np.full((8, 8), np.nan)), "frame"),
        (lambda: tactile.locate(np.ones((8, 8)), "median"), "scheme"),
        (lambda: tactile.orientation_from_touch(95.0, 0.0), "angle_1_deg"),
        (lambda: tactile.orientation_from_touch(0.0, 0.0, -1.0), "angle_sigma_deg"),
        (lambda: tactile.render_frame(0.0, 0.0, 1.0, rng="seed"), "rng"),
        (lambda: tactile.default_sensor(3), "finger"),
        (lambda: tactile.two_load_calibration(0, 1, 0.5, 0.5), "force_high"),
    ],
)
def test_bad_input_raises_value_error_naming_argument(call, name):
    with pytest.raises(ValueError, match=name):
        call()


# --- CLI -------------------------------------------------------------------------------------


def test_cli_locate_prints_estimate(capsys):
    assert main(["locate", "--arc", "1.0", "--axial", "1.0", "--force", "2", "--no-noise"]) == 0
    out = capsys.readouterr().out
    assert "arc 1.000 mm" in out and "axial 1.000 mm" in out and "4.31 deg" in out


def test_cli_touch_error_and_bad_input(capsys):
    assert main(["touch-error", "--n", "300", "--seed", "1"]) == 0
    expected = tactile.orientation_error_from_touch(n=300, rng=1)
    assert f"RMS {expected.rms_deg:.3f} deg" in capsys.readouterr().out
    assert main(["locate", "--arc", "0", "--axial", "0", "--force", "-1"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and "--force" in err and err.count("\n") == 1


# --- module structure ------------------------------------------------------------------------


def test_localisation_does_not_import_analysis():
    code = (
        "import sys, tactstiff.tactile.localisation as loc; "
        "loc.locate(loc.np.zeros((8, 8))); "
        "assert 'tactstiff.tactile.analysis' not in sys.modules, 'analysis imported'; "
        "import tactstiff.tactile as t; t.random_contacts; "
        "assert 'tactstiff.tactile.analysis' in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_package_exports_public_names_only():
    assert all(not name.startswith("_") for name in tactile.__all__)
    for name in tactile.__all__:
        assert getattr(tactile, name) is not None
    assert set(tactile.__all__) <= set(dir(tactile))
    assert tactile.scheme_comparison is tactile_analysis.scheme_comparison
    with pytest.raises(AttributeError):
        tactile._numeric  # noqa: B018


def test_estimate_angle_is_arc_to_angle():
    frames = tactile.render_frame([-4.0, 0.7, 3.3], 0.5, [2.0, 2.0, 0.0], rng=2)
    est = tactile.locate_fit(frames)
    assert list(est.found) == [True, True, False]
    np.testing.assert_array_equal(est.angle_deg[:2], tactile.arc_to_angle_deg(est.arc_mm[:2]))
    assert np.isnan(est.angle_deg[2])


# --- error analysis ----------------------------------------------------------------------------


def test_centroid_bias_model_is_the_plain_centroid_on_a_long_array():
    x0 = np.array([-0.6, 0.25, 0.5])
    wide = replace(TACTILE_ARRAY, rows=201)
    frame = tactile.render_frame(x0, 0.0, 2.0, noise=False, array=wide)
    expected = tactile.locate_centroid(frame, model=LINE, array=wide).arc_mm - x0
    np.testing.assert_array_equal(tactile.centroid_bias_model(x0, 2.0), expected)
    closed = tactile.centroid_bias_closed_form(x0, 2.0)
    amplitude = abs(tactile.centroid_bias_closed_form(P / 4, 2.0))
    np.testing.assert_allclose(expected, closed, atol=0.03 * amplitude + 1e-7)
    assert isinstance(tactile.centroid_bias_model(0.5, 1e-6, point_sampling=True), float)


def test_error_vs_position_matches_direct_rendering():
    pos = np.array([-8.5, -3.2, 0.0, 1.1, 7.0])
    res = tactile.error_vs_position(4, 3, position_mm=pos)
    labels = [label for label, _, _ in tactile.COMPARED]
    assert res.sweeps == ("arc", "axial") and list(res.schemes) == labels
    assert res.noiseless_error_mm.shape == res.noisy_rms_mm.shape == (2, 5, 5)
    j = labels.index("thresholded_centroid")
    ideal = tactile.render_frame(0.3, pos, 2.0, noise=False)
    np.testing.assert_array_equal(
        res.noiseless_error_mm[1, j], tactile.locate_thresholded_centroid(ideal).axial_mm - pos
    )
    gen = np.random.default_rng(3)
    rep = np.repeat(pos, 4)
    noisy_arc = tactile.render_frame(rep, 0.3, 2.0, rng=gen)
    k = labels.index("fit")
    err = (tactile.locate_fit(noisy_arc).arc_mm - rep).reshape(5, 4)
    np.testing.assert_allclose(
        res.noisy_rms_mm[0, k], np.sqrt(np.nanmean(err**2, axis=1)), rtol=1e-12
    )


def test_error_sweeps_match_direct_rendering():
    res = tactile.error_sweeps(150, 2)
    labels = [label for label, _, _ in tactile.COMPARED]
    assert res.threshold_rms_mm.shape == (2, 37)
    assert res.force_rms_mm.shape == (5, 14) and res.noise_rms_mm.shape == (5, 7)
    arc, axial, _ = tactile.random_contacts(150, 2)
    frames = tactile.render_frame(arc, axial, 2.0, rng=3)
    est = tactile.locate_thresholded_centroid(frames, res.threshold[12], subtract=False)
    assert res.threshold_rms_mm[1, 12] == pytest.approx(
        np.sqrt(np.nanmean((est.arc_mm - arc) ** 2)), rel=1e-12
    )
    frames = tactile.render_frame(arc, axial, res.force_n[-1], rng=4)
    est = tactile.locate_centroid(frames)
    assert res.force_rms_mm[labels.index("centroid"), -1] == pytest.approx(
        np.sqrt(np.nanmean((est.arc_mm - arc) ** 2)), rel=1e-12
    )
    quiet = replace(TACTILE_MODEL, noise_counts=0.0)
    frames = tactile.render_frame(arc, axial, 2.0, rng=5, model=quiet)
    est = tactile.locate_peak(frames, model=quiet)
    assert res.noise_counts[0] == 0.0
    assert res.noise_rms_mm[labels.index("peak"), 0] == pytest.approx(
        np.sqrt(np.nanmean((est.arc_mm - arc) ** 2)), rel=1e-12
    )
    np.testing.assert_allclose(res.hertz_half_width_mm, hertz_half_width(res.force_n), rtol=1e-12)


# --- the touch-error bound ---------------------------------------------------------------------


def test_touch_error_bound_is_the_stated_percentile_of_the_magnitude():
    rng = np.random.default_rng(3)
    errors = rng.normal(0.0, 1.0, 5000)
    errors[::50] = np.nan  # not found: dropped
    b = tactile_analysis.touch_error_bound(errors, percentile=99.0)
    finite = np.abs(errors[np.isfinite(errors)])
    assert b.value_deg == pytest.approx(np.percentile(finite, 99.0), rel=1e-12)
    assert (b.percentile, b.n) == (99.0, finite.size)
    # the 99th percentile of |N(0, 1)| is 2.5758
    assert b.ci_deg[0] < 2.5758 < b.ci_deg[1] and b.ci_deg[1] - b.ci_deg[0] < 0.3
    default = tactile_analysis.TOUCH_BOUND_PERCENTILE
    assert default == pytest.approx(99.730020, abs=1e-6)  # 3 sigma of a normal, two-sided
    assert tactile_analysis.touch_error_bound(errors) == tactile_analysis.touch_error_bound(
        errors, percentile=default, n_boot=2000, seed=0
    )


def test_touch_error_bound_interval_is_the_exact_bootstrap_of_an_order_statistic():
    """n = 1001, p = 99: the statistic is the 991st smallest |error| exactly (no interpolation).
    Its bootstrap distribution is binomial: P(x*_(991) <= x_(r)) = P(Bin(n, (r+1)/n) >= 991)."""
    from scipy.stats import binom

    n = 1001
    x = np.sort(np.abs(np.random.default_rng(6).normal(size=n)))
    b = tactile_analysis.touch_error_bound(x, percentile=99.0, n_boot=40_000, seed=2)
    assert b.value_deg == x[990]
    cdf = binom.sf(990, n, (np.arange(n) + 1) / n)
    for q, end in ((0.025, b.ci_deg[0]), (0.975, b.ci_deg[1])):
        r = int(np.searchsorted(cdf, q))  # the exact bootstrap quantile is x[r]
        assert x[r - 1] <= end <= x[r + 1]


def test_touch_error_bound_interval_matches_brute_force_resampling():
    """The order-statistic draws have the distribution of np.percentile over resamples."""
    x = np.random.default_rng(7).standard_t(4, 800)
    for pct in (90.0, 99.5):
        b = tactile_analysis.touch_error_bound(x, percentile=pct, n_boot=20_000, seed=1)
        idx = np.random.default_rng(9).integers(0, x.size, (20_000, x.size))
        brute = np.percentile(np.percentile(np.abs(x)[idx], pct, axis=1), [2.5, 97.5])
        np.testing.assert_allclose(b.ci_deg, brute, rtol=0.03)


def test_touch_error_bound_of_the_measured_touch_error():
    err = tactile.orientation_error_from_touch()
    b = tactile_analysis.touch_error_bound()
    assert b == tactile_analysis.touch_error_bound(err.errors_deg)
    assert b.n == np.isfinite(err.errors_deg).sum() == 4000
    # below the largest draw, above the RMS; the chamfer's 0.64 deg lies above the interval
    assert err.rms_deg < b.ci_deg[0] <= b.value_deg <= b.ci_deg[1] <= err.worst_deg
    assert b.ci_deg[1] < 0.64


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"errors_deg": [0.1], "percentile": 99.0}, "at least 2"),
        ({"errors_deg": [0.1, np.inf]}, "errors_deg"),
        ({"errors_deg": [0.1, 0.2], "percentile": 0.0}, "percentile"),
        ({"errors_deg": [0.1, 0.2], "percentile": 100.5}, "percentile"),
        ({"errors_deg": [0.1, 0.2], "n_boot": 0}, "n_boot"),
    ],
)
def test_touch_error_bound_bad_input(kwargs, name):
    with pytest.raises(ValueError, match=name):
        tactile_analysis.touch_error_bound(**kwargs)
