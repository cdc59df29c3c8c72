"""Fuzz the Sec. 4.2 tactile package (see ``tests/fuzzing.py`` for the property).

One spec per public function of :mod:`tactstiff.tactile` (the sympy builders ``derivation``
and ``kernel_derivation`` take no input and are left out), plus ``analysis.touch_error_bound``.
Valid strategies span the physical ranges: contacts on the 8 x 8 array (arc +-7.5 mm, axial
+-3 mm), forces 0.01-20 N, ADC counts 0-255, small batches.

A spec has ``finite=False`` only where NaN is the documented answer: a contact that is not
found (``ContactEstimate``, ``LocalisationErrors``, the RMS columns built on them) or an
uncertainty that was not given (``orientation_from_touch`` without ``angle_sigma_deg``). Its
``check`` then asserts where the NaN may be and that nothing is infinite.
"""

import math
from functools import partial

import numpy as np
import pytest
from fuzzing import Spec, arrays_of, fuzz_ids, reals
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from tactstiff import tactile
from tactstiff.params import FINGERTIP, MM, TACTILE_ARRAY, TACTILE_MODEL, Fingertip, TactileArray
from tactstiff.tactile import analysis, readout

ROWS, COLS = TACTILE_ARRAY.rows, TACTILE_ARRAY.cols
HALF_ARRAY_MM = ROWS * TACTILE_ARRAY.pitch / 2e-3  # 8 mm: the array's edge

ARC = reals(-7.5, 7.5)
AXIAL = reals(-3.0, 3.0)
FORCE = reals(0.01, 20.0)
SEED = st.integers(0, 2**32)
RNG = st.one_of(SEED, SEED.map(np.random.default_rng))
FLAG = st.booleans()
SENSORS = st.sampled_from([tactile.default_sensor(1), tactile.default_sensor(2)])
FINGERTIPS = st.sampled_from([FINGERTIP, Fingertip(cover_thickness=3.0e-3)])
ARRAYS = st.sampled_from([TACTILE_ARRAY, TactileArray(rows=12, cols=5), TactileArray(rows=1)])
SCHEME = st.sampled_from(tactile.SCHEMES)


# --- frames ---------------------------------------------------------------------------------


def _stack_shape(max_frames: int = 4) -> st.SearchStrategy:
    return st.one_of(
        st.just((ROWS, COLS)), st.integers(1, max_frames).map(lambda k: (k, ROWS, COLS))
    )


def _rendered(contacts, noise, seed):
    arc, axial, force = np.array(contacts, dtype=float).reshape(-1, 3).T
    return tactile.render_frame(arc, axial, force, noise=noise, rng=seed)


CONTACT = st.tuples(ARC, AXIAL, FORCE)
FRAMES = st.one_of(
    st.builds(
        lambda c, noise, seed: tactile.render_frame(*c, noise=noise, rng=seed), CONTACT, FLAG, SEED
    ),
    st.builds(_rendered, st.lists(CONTACT, min_size=0, max_size=5), FLAG, SEED),
    _stack_shape().flatmap(lambda s: hnp.arrays(float, s, elements=reals(-1.0, 5.0))),
)
"""Calibrated frames: rendered (one, a stack, an empty stack) or arbitrary element forces."""

COUNTS = _stack_shape().flatmap(
    lambda s: hnp.arrays(float, s, elements=st.integers(0, 255).map(float))
)
"""ADC frames, counts in [0, 255]."""

FORCES = _stack_shape().flatmap(lambda s: hnp.arrays(float, s, elements=reals(0.0, 5.0)))
"""Element forces, N."""


# --- checks ---------------------------------------------------------------------------------


def _n_contacts(kw, *names):
    return int(np.broadcast(*(np.asarray(kw[n], dtype=float) for n in names)).size)


def _no_inf(value):
    arr = np.asarray(value, dtype=float)
    assert not np.isinf(arr).any(), f"infinite entry in {value!r}"


def check_estimate(est, kw, scheme=None):
    """A ContactEstimate: the frame's shape; NaN exactly where not found, finite elsewhere."""
    assert isinstance(est, tactile.ContactEstimate)
    frame = np.asarray(kw["frame"], dtype=float)
    if frame.ndim == 2:
        assert isinstance(est.found, bool)
        assert all(isinstance(x, float) for x in (est.arc_mm, est.axial_mm, est.angle_deg))
    found = np.atleast_1d(est.found)
    assert found.shape == (1 if frame.ndim == 2 else frame.shape[0],)
    for x in (est.arc_mm, est.axial_mm, est.angle_deg):
        x = np.atleast_1d(x)
        assert x.shape == found.shape
        assert np.isfinite(x[found]).all() and np.isnan(x[~found]).all()
    assert np.isfinite(est.force_n).all()
    np.testing.assert_allclose(est.force_n, frame.sum(axis=(-1, -2)))
    if (scheme or kw["scheme"]) != "centroid":  # every other scheme stays on the array
        assert (np.abs(np.atleast_1d(est.arc_mm)[found]) <= HALF_ARRAY_MM).all()
        assert (np.abs(np.atleast_1d(est.axial_mm)[found]) <= HALF_ARRAY_MM).all()


def check_frame_stack(r, kw):
    array = kw.get("array", TACTILE_ARRAY)
    names = ("arc_mm", "axial_mm", "force_n")
    scalar = all(np.ndim(kw[n]) == 0 for n in names)
    n = _n_contacts(kw, *names)
    assert r.shape == ((array.rows, array.cols) if scalar else (n, array.rows, array.cols))


def check_ideal(r, kw):
    check_frame_stack(r, kw)
    assert (r >= 0).all()
    contacts = (np.asarray(kw[n], dtype=float) for n in ("arc_mm", "axial_mm", "force_n"))
    force = np.broadcast_arrays(*contacts)[2].ravel()
    assert (r.reshape(-1, r.shape[-2] * r.shape[-1]).sum(axis=1) <= force * (1 + 1e-12)).all()


def check_hertz_limit(r, kw):
    """At the limit the Hertz half-width is half the contact radius."""
    radius_mm = kw.get("fingertip", FINGERTIP).contact_radius / MM
    assert tactile.hertz_half_width_mm(r, fingertip=kw.get("fingertip", FINGERTIP)) == (
        pytest.approx(radius_mm / 2, rel=1e-12)
    )


def check_same_shape(arg, expected=None, bound=math.inf):
    """The result has ``kw[arg]``'s shape (a float for a scalar), equals ``expected(kw)`` if
    given and lies within ``+-bound``."""

    def check(r, kw):
        assert np.shape(r) == np.shape(kw[arg])
        assert isinstance(r, float) == (np.ndim(kw[arg]) == 0)
        assert np.all(np.abs(r) <= bound)
        if expected is not None:
            np.testing.assert_allclose(r, expected(kw), rtol=1e-12, atol=1e-12)

    return check


def _radius_mm(kw):
    return kw.get("fingertip", FINGERTIP).sensor_radius / MM


def check_localisation_errors(r, kw):
    assert isinstance(r, analysis.LocalisationErrors)
    n = _n_contacts(kw, "arc_mm", "axial_mm", "force_n")
    assert r.arc_mm.shape == r.axial_mm.shape == r.found.shape == (n,)
    for x in (r.arc_mm, r.axial_mm):
        assert np.isfinite(x[r.found]).all() and np.isnan(x[~r.found]).all()


def check_orientation(r, kw):
    """Finite tilt and mismatch of the broadcast shape; sigma NaN exactly when not given."""
    assert isinstance(r, tactile.OrientationEstimate)
    shape = np.broadcast_shapes(np.shape(kw["angle_1_deg"]), np.shape(kw["angle_2_deg"]))
    assert np.shape(r.xi_deg) == np.shape(r.mismatch_deg) == np.shape(r.sigma_deg)
    assert np.shape(r.xi_deg) == np.broadcast_shapes(shape, np.shape(r.xi_deg))
    assert np.isfinite(r.xi_deg).all() and np.isfinite(r.mismatch_deg).all()
    assert np.all(np.abs(r.xi_deg) <= 90)
    if kw["angle_sigma_deg"] is None:
        assert np.isnan(r.sigma_deg).all()
    else:
        assert np.isfinite(r.sigma_deg).all()


def check_orientation_error(r, kw):
    assert isinstance(r, tactile.OrientationError)
    assert r.errors_deg.shape == (kw["n"],)
    assert 0.0 <= r.found_fraction <= 1.0
    _no_inf(r.errors_deg)
    stats = (r.rms_deg, r.worst_deg, r.mean_deg)
    assert all(np.isfinite(stats)) == (r.found_fraction > 0)
    if r.found_fraction > 0:
        assert abs(r.mean_deg) <= r.rms_deg * (1 + 1e-12) <= r.worst_deg * (1 + 1e-12)


def check_scheme_table(r, kw):
    rows = 2 * len(tactile.COMPARED)
    assert all(len(column) == rows for column in r.values())
    for key, column in r.items():
        if key not in ("scheme", "noise"):
            _no_inf(column)
    for i, fraction in enumerate(r["found_fraction"]):
        assert 0.0 <= fraction <= 1.0
        assert np.isfinite(r["rms_arc_mm"][i]) == (fraction > 0)


def check_position_errors(r, kw):
    assert isinstance(r, tactile.PositionErrors)
    p = np.size(kw["position_mm"])
    assert r.position_mm.shape == (p,)
    assert r.noiseless_error_mm.shape == r.noisy_rms_mm.shape == (2, len(tactile.COMPARED), p)
    _no_inf(r.noiseless_error_mm)
    _no_inf(r.noisy_rms_mm)


def check_sweeps(r, kw):
    assert isinstance(r, tactile.ErrorSweeps)
    assert r.threshold_rms_mm.shape == (2, r.threshold.size)
    assert r.force_rms_mm.shape == (len(tactile.COMPARED), r.force_n.size)
    assert r.noise_rms_mm.shape == (len(tactile.COMPARED), r.noise_counts.size)
    assert r.n == kw["n"]


def check_calibration(r, kw):
    sens, off = r
    assert sens.shape == off.shape == np.shape(kw["raw_low"])[-2:]


def check_sensor(r, kw):
    assert isinstance(r, tactile.TactileSensor)
    for a in (r.gain, r.offset, r.gain_estimate, r.offset_estimate):
        assert a.shape == (ROWS, COLS)
    assert (r.gain > 0).all()


def check_contacts(r, kw):
    arc, axial, force = r
    n = kw["n"]
    assert arc.shape == axial.shape == force.shape == (n,)
    assert (np.abs(arc) <= kw["arc_half_range_mm"]).all()
    assert (np.abs(axial) <= kw["axial_half_range_mm"]).all()
    expected = TACTILE_MODEL.nominal_force if kw["force_n"] is None else kw["force_n"]
    assert (force == expected).all()


def check_raw(r, kw):
    assert r.shape == np.shape(kw["forces"])
    assert ((r >= 0) & (r <= TACTILE_MODEL.adc_max) & (r == np.rint(r))).all()


def check_scan_times(r, kw):
    assert r.ndim == 1 and (np.diff(r) > 0).all()
    assert r.size == 0 or (r[0] == 0 and r[-1] < kw["duration_s"])


def check_centres(r, kw):
    rows_mm, cols_mm = r
    array = kw["array"]
    assert rows_mm.shape == (array.rows,) and cols_mm.shape == (array.cols,)
    np.testing.assert_allclose(rows_mm.mean() + 1.0, 1.0)


def check_noise_std(r, kw):
    assert isinstance(r, tuple) and len(r) == 2
    assert all(isinstance(x, float) and x >= 0 for x in r)


def check_sigma(r, kw):
    assert isinstance(r, float) and 0 < r < 5  # a fraction of the 8.6 deg pitch


def check_corrected(r, kw):
    assert r.shape == np.shape(kw["raw"])


def check_bound(r, kw):
    assert isinstance(r, analysis.ErrorBound)
    low, high = r.ci_deg
    assert 0 <= low <= high and r.value_deg >= 0 and r.n >= 2


# --- specs ----------------------------------------------------------------------------------


SPECS = [
    Spec(
        readout.update_rate,
        {
            "rows": st.integers(1, 64),
            "cols": st.integers(1, 64),
            "electronics": st.sampled_from(["paper", "improved"]),
            "readout": st.sampled_from(list(readout.READOUTS)),
        },
        check=lambda r, kw: 0 < r < 1e4,
    ),
    Spec(readout.calibrated, {"name": st.sampled_from(["paper", "improved"])}),
    Spec(
        tactile.angle_to_arc_mm,
        {"angle_deg": arrays_of(reals(-90.0, 90.0)), "fingertip": FINGERTIPS},
        check=check_same_shape(
            "angle_deg",
            lambda kw: np.radians(np.asarray(kw["angle_deg"], dtype=float)) * _radius_mm(kw),
        ),
    ),
    Spec(
        tactile.arc_mm_of_angle_rad,
        {"angle_rad": arrays_of(reals(-np.pi / 2, np.pi / 2)), "fingertip": FINGERTIPS},
        check=check_same_shape(
            "angle_rad", lambda kw: np.asarray(kw["angle_rad"], dtype=float) * _radius_mm(kw)
        ),
    ),
    Spec(
        tactile.arc_to_angle_deg,
        {"arc_mm": arrays_of(reals(-20.8, 20.8)), "fingertip": FINGERTIPS},
        check=check_same_shape(
            "arc_mm", lambda kw: np.degrees(np.asarray(kw["arc_mm"], dtype=float) / _radius_mm(kw))
        ),
    ),
    Spec(
        tactile.centroid_bias_closed_form,
        {
            "offset_mm": arrays_of(reals(-1.0, 1.0)),
            "force_n": reals(0.0, 20.0),
            "point_sampling": FLAG,
        },
        check=check_same_shape("offset_mm", bound=0.1),  # the amplitude is below 0.02 mm
    ),
    Spec(
        tactile.centroid_bias_model,
        {
            "offset_mm": arrays_of(reals(-1.0, 1.0), max_size=3),
            "force_n": reals(1e-6, 20.0),
            "point_sampling": FLAG,
            "rows": st.integers(9, 61),
        },
        check=check_same_shape("offset_mm"),
        weight=0.7,
    ),
    Spec(
        tactile.centroid_noise_std,
        {
            "frame": st.builds(
                lambda c: tactile.render_frame(*c, noise=False),
                st.tuples(ARC, AXIAL, reals(0.5, 20.0)),
            ),
            "sensor": st.one_of(st.none(), SENSORS),
        },
        check=check_noise_std,
    ),
    Spec(
        tactile.contact_angle_sigma_deg,
        {"n": st.integers(1, 200), "seed": st.integers(0, 10**6)},
        check=check_sigma,
        weight=0.7,
    ),
    Spec(
        tactile.correct,
        {"raw": COUNTS, "sensor": SENSORS},
        check=check_corrected,
    ),
    Spec(tactile.default_sensor, {"finger": st.sampled_from([1, 2])}, check=check_sensor),
    Spec(tactile.element_centres_mm, {"array": ARRAYS}, check=check_centres),
    Spec(
        tactile.error_sweeps,
        {"n": st.integers(1, 20), "seed": st.integers(0, 1000), "model": st.just(TACTILE_MODEL)},
        check=check_sweeps,
        weight=0.5,
    ),
    Spec(
        tactile.error_vs_position,
        {
            "n_noisy": st.integers(1, 5),
            "rng": RNG,
            "position_mm": arrays_of(reals(-7.0, 7.0)),
            "fixed_mm": reals(-2.0, 2.0),
            "force_n": reals(0.5, 20.0),
        },
        check=check_position_errors,
        finite=False,  # NaN where a contact is not found (documented), e.g. a tiny force
        weight=0.5,
    ),
    Spec(
        tactile.max_contact_force_n,
        {"model": st.just(TACTILE_MODEL), "fingertip": FINGERTIPS},
        check=check_hertz_limit,
    ),
    Spec(
        tactile.hertz_half_width_mm,
        {"force_n": arrays_of(reals(0.0, 20.0)), "model": st.just(TACTILE_MODEL)},
        check=check_same_shape("force_n"),
    ),
    Spec(
        tactile.ideal_frame,
        {
            "arc_mm": arrays_of(ARC),
            "axial_mm": arrays_of(AXIAL),
            "force_n": arrays_of(FORCE),
            "array": ARRAYS,
        },
        check=check_ideal,
    ),
    Spec(
        tactile.localisation_errors,
        {
            "arc_mm": arrays_of(ARC),
            "axial_mm": arrays_of(AXIAL),
            "force_n": arrays_of(FORCE),
            "scheme": SCHEME,
            "noise": FLAG,
            "rng": RNG,
        },
        check=check_localisation_errors,
        finite=False,  # NaN where a contact is not found (documented)
    ),
    Spec(
        tactile.locate,
        {"frame": FRAMES, "scheme": SCHEME},
        check=check_estimate,
        finite=False,  # NaN position where not found (documented)
    ),
    *(
        Spec(
            getattr(tactile, f"locate_{scheme}"),
            {"frame": FRAMES},
            check=partial(check_estimate, scheme=scheme),
            finite=False,
        )
        for scheme in ("centroid", "fit", "peak")
    ),
    Spec(
        tactile.locate_thresholded_centroid,
        {"frame": FRAMES, "threshold": reals(0.0, 0.95), "subtract": FLAG},
        check=lambda r, kw: check_estimate(r, kw, "thresholded_centroid"),
        finite=False,
    ),
    Spec(tactile.make_sensor, {"rng": RNG}, check=check_sensor),
    Spec(
        tactile.orientation_error_from_touch,
        {
            "scheme": SCHEME,
            "noise": FLAG,
            "n": st.integers(1, 60),
            "rng": RNG,
            "tilt_half_range_deg": reals(0.1, 29.9),
            "axial_half_range_mm": reals(0.0, 2.0),
            "force_n": FORCE,
        },
        check=check_orientation_error,
        finite=False,  # NaN statistics when no grasp is found (a force below detection)
        weight=0.7,
    ),
    Spec(
        tactile.orientation_from_touch,
        {
            "angle_1_deg": arrays_of(reals(-90.0, 90.0)),
            "angle_2_deg": arrays_of(reals(-90.0, 90.0)),
            "angle_sigma_deg": st.one_of(
                st.none(),
                arrays_of(reals(0.0, 5.0)),
                st.tuples(reals(0.0, 5.0), reals(0.0, 5.0)),
            ),
        },
        check=check_orientation,
        finite=False,  # sigma_deg is NaN (unknown) when no angle_sigma_deg is given (documented)
    ),
    Spec(
        tactile.random_contacts,
        {
            "n": st.integers(1, 300),
            "rng": RNG,
            "arc_half_range_mm": reals(0.0, 8.0),
            "axial_half_range_mm": reals(0.0, 3.0),
            "force_n": st.one_of(st.none(), FORCE),
        },
        check=check_contacts,
    ),
    Spec(
        tactile.read_raw,
        {"forces": FORCES, "sensor": SENSORS, "rng": RNG, "noise": FLAG},
        check=check_raw,
    ),
    Spec(
        tactile.render_frame,
        {
            "arc_mm": arrays_of(ARC),
            "axial_mm": arrays_of(AXIAL),
            "force_n": arrays_of(FORCE),
            "noise": FLAG,
            "rng": RNG,
            "sensor": st.one_of(st.none(), SENSORS),
        },
        check=check_frame_stack,
    ),
    Spec(
        tactile.scan_times,
        {"duration_s": reals(0.0, 10.0), "rate_hz": st.one_of(st.none(), reals(1.0, 500.0))},
        check=check_scan_times,
    ),
    Spec(
        tactile.scheme_comparison,
        {"n": st.integers(1, 20), "rng": RNG, "force_n": st.one_of(st.none(), reals(0.5, 20.0))},
        check=check_scheme_table,
        finite=False,  # NaN error columns where nothing is found (documented)
        weight=0.5,
    ),
    Spec(
        tactile.two_load_calibration,
        {
            "raw_low": COUNTS,
            "raw_high": COUNTS,
            "force_low": reals(0.0, 1.0),
            "force_high": reals(1.5, 5.0),
        },
        check=check_calibration,
    ),
    Spec(
        analysis.touch_error_bound,
        {
            "errors_deg": st.lists(reals(-1.0, 1.0), min_size=2, max_size=200).map(np.array),
            "percentile": reals(0.1, 100.0),
            "n_boot": st.integers(1, 500),
            "seed": st.integers(0, 1000),
        },
        check=check_bound,
    ),
]


@pytest.mark.parametrize("spec", SPECS, ids=fuzz_ids(SPECS))
def test_fuzz(spec):
    spec.run()


def test_every_public_function_has_a_spec():
    covered = {s.func.__name__ for s in SPECS}
    builders = {"derivation", "kernel_derivation"}  # sympy, no user input
    public = {
        name
        for name in tactile.__all__
        if callable(getattr(tactile, name)) and not isinstance(getattr(tactile, name), type)
    }
    assert public - builders <= covered, sorted(public - builders - covered)
