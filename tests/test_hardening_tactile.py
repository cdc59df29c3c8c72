"""Regression tests of the tactile package's hardening (Sec. 4.2; issue "Hardening").

Each case failed before: a traceback from inside numpy, a message naming no argument, a
RuntimeWarning, or a plausible-looking NaN/infinite result.
"""

import warnings
from dataclasses import replace

import numpy as np
import pytest

from tactstiff import tactile
from tactstiff.params import TACTILE_ARRAY
from tactstiff.tactile import analysis


@pytest.fixture(autouse=True)
def _warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


def _one_line_naming(call, *names, error=ValueError):
    with pytest.raises(error) as info:
        call()
    message = str(info.value)
    assert "\n" not in message, message
    for name in names:
        assert name in message, message
    return message


# --- the cases ----------------------------------------------------------------------


@pytest.mark.parametrize("scheme", tactile.SCHEMES)
def test_locate_refuses_a_frame_of_huge_values(scheme):
    """It returned found=True with NaN estimates (the sums overflowed)."""
    for frame in (np.full((8, 8), 1e308), np.full((3, 8, 8), -1e300)):
        message = _one_line_naming(lambda f=frame: tactile.locate(f, scheme), "frame")
        assert "1e+06 N" in message


@pytest.mark.parametrize("scheme", tactile.SCHEMES)
def test_locate_on_an_empty_batch_returns_an_empty_estimate(scheme):
    """It failed inside numpy (reshape of an empty stack); now documented: empty arrays."""
    est = tactile.locate(np.empty((0, 8, 8)), scheme)
    for field in ("arc_mm", "axial_mm", "angle_deg", "force_n", "found"):
        assert getattr(est, field).shape == (0,)
    assert est.found.dtype == bool
    empty = tactile.render_frame(np.empty(0), 0.0, 2.0, rng=0)
    assert empty.shape == (0, 8, 8)
    assert tactile.locate(empty, scheme).found.shape == (0,)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"raw_low": np.full((8, 8), np.nan)}, "raw_low"),
        ({"raw_high": np.full((4, 8, 8), np.nan)}, "raw_high"),
        ({"force_low": np.nan}, "force_low"),
        ({"force_high": np.nan}, "force_high"),
        ({"raw_low": np.empty((0, 8, 8))}, "raw_low"),  # the mean of no frames
        ({"raw_low": np.full((8, 8), -5.0)}, "raw_low"),  # counts are >= 0
        ({"force_high": 0.1 + 1e-12}, "force_high"),  # the sensitivity would blow up
        ({"force_low": [0.0, 0.1]}, "force_low"),
    ],
)
def test_two_load_calibration_refuses_nan_and_degenerate_loads(kwargs, name):
    """NaN passed straight through to the sensitivity and offset."""
    args = {"raw_low": np.full((8, 8), 30.0), "raw_high": np.full((8, 8), 150.0)}
    args |= {"force_low": 0.1, "force_high": 0.6} | kwargs
    _one_line_naming(lambda: tactile.two_load_calibration(**args), name)


@pytest.mark.parametrize(
    ("call", "names"),
    [
        (lambda: tactile.ideal_frame([0.0, 1.0], [0.0, 1.0, 2.0], 1.0), ("arc_mm", "axial_mm")),
        (lambda: tactile.render_frame(0.0, [0.0, 1.0], [1.0, 2.0, 3.0]), ("axial_mm", "force_n")),
        (
            lambda: tactile.render_frame([0.0, 1.0], 0.0, [1.0, 2.0, 3.0], noise=False),
            ("arc_mm", "force_n"),
        ),
        (
            lambda: tactile.localisation_errors([0.0, 1.0], [0.0, 1.0, 2.0], 2.0),
            ("arc_mm", "axial_mm"),
        ),
        (
            lambda: tactile.orientation_from_touch([1.0, 2.0], [1.0, 2.0, 3.0]),
            ("angle_1_deg", "angle_2_deg"),
        ),
        (
            lambda: tactile.orientation_from_touch([1.0, 2.0], [1.0, 2.0], [0.1, 0.2, 0.3]),
            ("angle_1_deg", "angle_sigma_deg"),
        ),
        (
            lambda: tactile.orientation_from_touch(1.0, 2.0, ([0.1, 0.2], [0.1, 0.2, 0.3])),
            ("angle_sigma_deg[0]", "angle_sigma_deg[1]"),
        ),
        (
            lambda: tactile.two_load_calibration(np.ones((8, 8)), np.ones((2, 4, 8)), 0.0, 0.5),
            ("raw_low", "raw_high"),
        ),
    ],
)
def test_broadcast_mismatch_names_both_arguments(call, names):
    """They surfaced as numpy's "operands could not be broadcast together"."""
    _one_line_naming(call, *names)


# --- found by the fuzz suite ----------------------------------------------------------------


@pytest.mark.parametrize(
    ("call", "name"),
    [
        (lambda: tactile.render_frame(0.0, 0.0, 1.0, rng=np.ones((2, 3))), "rng"),
        (lambda: tactile.render_frame(0.0, 0.0, 1.0, noise=np.ones((2, 3))), "noise"),
        (lambda: tactile.locate(np.ones((8, 8)), np.ones((2, 3))), "scheme"),
        (lambda: tactile.default_sensor(np.ones((2, 3))), "finger"),
    ],
)
def test_messages_about_arrays_are_one_line(call, name):
    """The array's multi-line repr went into the message."""
    _one_line_naming(call, name, error=(ValueError, TypeError))


@pytest.mark.parametrize(
    ("call", "name"),
    [
        # unhashable arguments of the cached functions: "unhashable type: 'list'"
        (lambda: tactile.default_sensor([1]), "finger"),
        (lambda: tactile.contact_angle_sigma_deg([100]), "n"),
        (lambda: tactile.contact_angle_sigma_deg(100, seed=-1), "seed"),
        # arrays where one number is meant: "only 0-dimensional arrays can be converted"
        (lambda: tactile.scan_times(np.empty(0)), "duration_s"),
        (lambda: tactile.scan_times(1.0, np.ones(2)), "rate_hz"),
        (lambda: tactile.centroid_bias_closed_form(0.1, [1.0, 2.0]), "force_n"),
        # overflow to infinity (with a RuntimeWarning)
        (lambda: tactile.arc_to_angle_deg(1e308), "arc_mm"),
        (lambda: tactile.hertz_half_width_mm(1e308), "force_n"),
        (lambda: tactile.ideal_frame(1e308, 0.0, 1.0), "arc_mm"),
        (lambda: tactile.orientation_from_touch(1.0, 2.0, 1e308), "angle_sigma_deg"),
        (lambda: tactile.centroid_noise_std(np.zeros((8, 8))), "frame"),  # 0 / 0
        # wrong types and values numpy or the code tripped over
        (lambda: tactile.orientation_from_touch(1.0, 2.0, (0.1, 0.2, 0.3)), "angle_sigma_deg"),
        (lambda: tactile.arc_mm_of_angle_rad("x"), "angle_rad"),
        (lambda: tactile.arc_mm_of_angle_rad(np.nan), "angle_rad"),
        (lambda: tactile.make_sensor(-1), "rng"),
        (lambda: tactile.render_frame(0.0, 0.0, 1.0, rng=True), "rng"),
        (lambda: tactile.element_centres_mm(2.0), "array"),
        (lambda: tactile.read_raw(np.ones(64), tactile.default_sensor(1)), "forces"),
        (lambda: tactile.read_raw(np.ones((8, 8)), "sensor"), "sensor"),
        (lambda: tactile.correct(np.full((8, 8), 300.0), tactile.default_sensor(1)), "raw"),
        (lambda: tactile.random_contacts(2.5), "n"),  # was truncated to 2
        (lambda: tactile.random_contacts(10, arc_half_range_mm=-1.0), "arc_half_range_mm"),
        (lambda: tactile.random_contacts(10**7), "n"),
        (lambda: tactile.orientation_error_from_touch(n=10**7), "n"),
        (lambda: tactile.orientation_error_from_touch("median"), "scheme"),
        (lambda: tactile.error_vs_position(position_mm=np.ones((2, 2))), "position_mm"),
        (lambda: tactile.error_vs_position(n_noisy=10**5), "n_noisy"),
        (lambda: tactile.error_sweeps(10**6), "n"),
        (lambda: tactile.centroid_bias_model(0.1, 0.0), "force_n"),  # reads nothing: NaN
        (lambda: tactile.centroid_bias_model(0.1, 1.0, rows=2.5), "rows"),
        (lambda: analysis.touch_error_bound(["a", "b"]), "errors_deg"),
        (lambda: analysis.touch_error_bound([0.1, 0.2], seed=-1), "seed"),
        (lambda: analysis.touch_error_bound(np.ones(10**5), percentile=1.0), "n_boot"),
    ],
)
def test_bad_input_is_one_named_error(call, name):
    _one_line_naming(call, name, error=(ValueError, TypeError))


def test_a_half_range_of_minus_zero_is_zero():
    """numpy's Generator.uniform refused the range [0, -0]: "high - low < 0"."""
    arc, axial, _ = tactile.random_contacts(3, 0, arc_half_range_mm=-0.0, axial_half_range_mm=-0.0)
    assert (arc == 0).all() and (axial == 0).all()
    err = tactile.orientation_error_from_touch(n=3, axial_half_range_mm=-0.0, noise=False)
    assert err.found_fraction == 1.0


def test_huge_forces_saturate_the_adc_without_overflow():
    sensor = tactile.default_sensor(1)
    high = tactile.read_raw(np.full((8, 8), 1e300), sensor, rng=0)
    low = tactile.read_raw(np.full((8, 8), -1e300), sensor, rng=0)
    assert (high == sensor.model.adc_max).all() and (low == 0).all()


def test_plain_centroid_of_a_cancelling_frame_is_not_a_location():
    """A total of 5e-324 made the centroid overflow (a RuntimeWarning) to -inf mm."""
    frame = np.zeros((8, 8))
    frame[0, 0], frame[7, 0], frame[7, 7] = 0.05, -0.05, 5e-324
    est = tactile.locate_centroid(frame)
    assert est.found is False and np.isnan(est.arc_mm) and np.isnan(est.angle_deg)
    near = frame.copy()
    near[7, 7] = 1e-12  # a total of 1e-12 N: the centroid 7e11 mm off, not a location either
    assert tactile.locate_centroid(near).found is False


def test_nothing_found_gives_nan_statistics_without_warnings():
    """nanmean / nanmax of all-NaN errors warned "Mean of empty slice"."""
    far = tactile.error_vs_position(2, 0, position_mm=[0.0, 60.0])
    assert (
        np.isnan(far.noisy_rms_mm[0, :, 1]).all() and np.isfinite(far.noisy_rms_mm[0, :, 0]).all()
    )
    table = tactile.scheme_comparison(5, 0, force_n=1e-6)
    assert np.isnan(table["rms_arc_mm"]).all() and table["found_fraction"] == [0.0] * 10
    err = tactile.orientation_error_from_touch(n=5, force_n=1e-6)
    assert err.found_fraction == 0.0 and np.isnan(err.rms_deg)


def test_shapes_that_failed_inside_numpy_now_work():
    bias = tactile.centroid_bias_model(np.zeros((2, 3)), 1.0, rows=41)
    assert bias.shape == (2, 3) and np.allclose(bias, 0.0, atol=1e-9)
    errors = tactile.localisation_errors(1.0, 0.0, 2.0, noise=False)
    assert errors.arc_mm.shape == errors.found.shape == (1,)
    est = tactile.orientation_from_touch(1.0, 3.0, [0.1, 0.2, 0.3])
    assert np.shape(est.xi_deg) == np.shape(est.sigma_deg) == (3,)


def test_default_sensor_is_one_object_however_it_is_called():
    assert tactile.default_sensor(1) is tactile.default_sensor(1.0)
    assert tactile.default_sensor(2) is tactile.default_sensor(np.int64(2), array=TACTILE_ARRAY)
    with pytest.raises(ValueError, match="finger"):
        tactile.default_sensor(True)


@pytest.mark.parametrize("scheme", ["centroid", "thresholded_centroid", "peak", "fit"])
def test_a_uniform_frame_has_no_contact(scheme):
    # a load spread evenly over the array has no location: the peak must stand above the
    # frame's median by the detection force (it reported found at the corner element)
    frame = np.full((8, 8), 0.5)
    est = tactile.locate(frame, scheme)
    assert not est.found and np.isnan(est.arc_mm)
    # the same load plus a contact is found where the contact is
    contact = tactile.render_frame(1.0, 0.5, 2.0, noise=False) + 0.01
    assert tactile.locate(contact, scheme).found


# --- Hertz's range, the frame's sum and the two-load calibration -------------------------------


def test_the_hertz_limit_is_half_the_tip_radius():
    """Closed form: at max_contact_force_n the half-width is R/2 (R = 15.7 mm)."""
    top = tactile.max_contact_force_n()
    assert top == pytest.approx(41.10, abs=0.01)
    assert tactile.hertz_half_width_mm(top) == pytest.approx(15.7 / 2, rel=1e-12)


@pytest.mark.parametrize(
    "call",
    [
        lambda: tactile.ideal_frame(0.0, 0.0, 100.0),
        lambda: tactile.ideal_frame([0.0, 1.0], 0.0, [2.0, 1e6]),
        lambda: tactile.render_frame(0.0, 0.0, 42.0, rng=0),
        lambda: tactile.hertz_half_width_mm(1e6),
        lambda: tactile.localisation_errors(0.0, 0.0, 50.0, rng=0),
        lambda: tactile.orientation_error_from_touch(n=2, force_n=100.0, rng=0),
    ],
)
def test_contact_forces_past_hertz_range_are_refused(call):
    """They were accepted up to 1e6 N: a 1.2 m half-width, a frame summing to 0.03 N."""
    message = _one_line_naming(call, "force_n", "41.1", "Hertz")
    assert "half the tip's radius" in message


@pytest.mark.parametrize("force", [0.5, 2.0, 10.0, 41.0])
def test_a_large_array_reads_the_whole_load(force):
    """Conservation: the Flamant kernel and the Hertz profile each integrate to one, so an
    array far wider than the contact and the cover reads the whole force (the 16 mm array
    reads 96.7 % of 2 N, the rest spreads past its edges; 92 % of 41 N)."""
    wide = replace(TACTILE_ARRAY, rows=40, cols=40)
    assert tactile.ideal_frame(0.0, 0.0, force, array=wide).sum() == pytest.approx(force, rel=2e-3)
    small = tactile.ideal_frame(0.0, 0.0, force).sum()
    assert 0.85 * force < small < force


@pytest.mark.parametrize(
    ("low", "high"),
    [(150.0, 30.0), (30.0, 30.0)],  # the loads swapped; a dead element
)
def test_two_load_calibration_refuses_readings_that_do_not_rise(low, high):
    """They gave a sensitivity of -240 or 0 counts/N, which write_calibration then refused."""
    raw_high = np.full((8, 8), 150.0)
    raw_low = np.full((8, 8), 30.0)
    raw_low[2, 3], raw_high[2, 3] = low, high
    message = _one_line_naming(
        lambda: tactile.two_load_calibration(raw_low, raw_high, 0.1, 0.6), "raw_high", "raw_low"
    )
    assert "1 of 64" in message and "(2, 3)" in message
