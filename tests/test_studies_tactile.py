"""Sec. 4.2 studies and plots: each result's data against independent computations, and plots."""

import subprocess
import sys

import numpy as np
import pytest
from matplotlib.figure import Figure

from tactstiff import tactile
from tactstiff.params import FINGERTIP, INSERTION, MM, PEG, TACTILE_MODEL
from tactstiff.plots import tactile as plots
from tactstiff.studies import tactile as studies
from tactstiff.studies.base import Result

LABELS = [label for label, _, _ in tactile.COMPARED]


@pytest.fixture(scope="module")
def results():
    """Every study once, with small Monte Carlo sizes where the study takes one."""
    return {
        "geometry": studies.tactile_geometry(),
        "frames": studies.tactile_frames(),
        "bias": studies.tactile_bias(),
        "position": studies.tactile_error_position(n_noisy=4, seed=1),
        "sweeps": studies.tactile_error_sweeps(n=120, seed=1),
        "schemes": studies.tactile_schemes(n=200, seed=0),
    }


def _lengths(columns):
    return {len(np.ravel(np.asarray(c))) for c in columns.values()}


def test_results_follow_the_protocol(results):
    stems = {r.stem for r in results.values()}
    assert stems == {
        "sec42_tactile_geometry",
        "sec42_tactile_frames",
        "sec42_tactile_bias",
        "sec42_tactile_error_position",
        "sec42_tactile_error_sweeps",
        "sec42_tactile_schemes",
    }
    for r in results.values():
        assert isinstance(r, Result)
        assert len(_lengths(r.columns())) == 1
        with pytest.raises(AttributeError):
            r.parameters = {}


def test_studies_do_not_import_matplotlib():
    code = (
        "import sys; from tactstiff.studies import tactile as s; s.tactile_geometry(); "
        "s.tactile_frames(); assert 'matplotlib' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


# --- data against independent computations ------------------------------------------------------


def test_geometry_data(results):
    r = results["geometry"]
    rows, cols = tactile.element_centres_mm()
    np.testing.assert_array_equal(r.row_arc_mm, rows)
    np.testing.assert_array_equal(r.col_axial_mm, cols)
    r_s = FINGERTIP.sensor_radius / MM
    np.testing.assert_allclose(r.row_angle_deg, np.degrees(rows / r_s), rtol=1e-14)
    np.testing.assert_allclose(
        r.row_edge_angle_deg[:, 1] - r.row_edge_angle_deg[:, 0], np.degrees(2.0 / r_s), rtol=1e-12
    )
    assert r.contact_arc_mm == pytest.approx(r_s * np.radians(6.5), rel=1e-14)
    assert r.hertz_half_width_mm == pytest.approx(tactile.hertz_half_width_mm(2.0))
    assert (r.core_radius_mm, r.sensor_radius_mm, r.contact_radius_mm) == pytest.approx(
        (12.7, 13.3, 15.7)
    )
    columns = r.columns()
    assert list(columns) == ["row", "col", "arc_mm", "axial_mm", "angle_deg"]
    assert _lengths(columns) == {64}


def test_frames_data(results):
    r = results["frames"]
    ideal = tactile.render_frame(1.3, -0.7, 2.0, noise=False)
    np.testing.assert_array_equal(r.ideal_n, ideal)
    sensor = tactile.default_sensor(1)
    raw = tactile.read_raw(ideal, sensor, rng=4)
    np.testing.assert_array_equal(r.raw_counts, raw)
    np.testing.assert_array_equal(r.corrected_n, tactile.correct(raw, sensor))
    assert set(r.estimates) == set(tactile.SCHEMES)
    for scheme, est in r.estimates.items():
        assert est == tactile.locate(r.corrected_n, scheme)
    assert r.estimates["thresholded_centroid"].arc_mm == pytest.approx(1.3, abs=0.3)
    np.testing.assert_array_equal(np.asarray(r.columns()["ideal_n"]).ravel(), ideal.ravel())


def test_bias_data(results):
    r = results["bias"]
    assert r.model_bias_mm.shape == r.closed_form_mm.shape == (3, 41)
    for k, (force, point) in enumerate(zip(r.force_n, r.point_sampling, strict=True)):
        np.testing.assert_array_equal(
            r.model_bias_mm[k],
            tactile.centroid_bias_model(r.offset_mm, force, point_sampling=point),
        )
        closed = tactile.centroid_bias_closed_form(r.dense_offset_mm, force, point_sampling=point)
        np.testing.assert_array_equal(r.dense_closed_form_mm[k], closed)
        assert r.amplitude_mm[k] == np.abs(closed).max()
    # the point-sampling formula of a line load: -(4 pi z^2/p) exp(-2 pi z/p) sin(2 pi x0/p)
    z, p = 2.4, 2.0
    amp = 4 * np.pi * z**2 / p * np.exp(-2 * np.pi * z / p)
    assert r.amplitude_mm[0] == pytest.approx(amp, rel=1e-3)
    assert _lengths(r.columns()) == {123}


def test_error_position_data(results):
    r = results["position"]
    pos = r.position_mm
    assert r.noiseless_error_mm.shape == (2, 5, pos.size) and r.n_noisy == 4
    j = LABELS.index("peak")
    ideal = tactile.render_frame(pos, 0.3, 2.0, noise=False)
    np.testing.assert_array_equal(
        r.noiseless_error_mm[0, j], tactile.locate_peak(ideal).arc_mm - pos
    )
    gen = np.random.default_rng(1)
    rep = np.repeat(pos, 4)
    tactile.render_frame(rep, 0.3, 2.0, rng=gen)  # the arc sweep draws first
    noisy = tactile.render_frame(0.3, rep, 2.0, rng=gen)
    k = LABELS.index("thresholded_centroid")
    err = (tactile.locate_thresholded_centroid(noisy).axial_mm - rep).reshape(pos.size, 4)
    np.testing.assert_allclose(
        r.noisy_rms_mm[1, k], np.sqrt(np.nanmean(err**2, axis=1)), rtol=1e-12
    )
    assert r.table_half_range_mm == {"arc": 6.0, "axial": 2.0}
    assert _lengths(r.columns()) == {2 * 5 * pos.size}


def test_error_sweeps_data(results):
    r = results["sweeps"]
    sweeps = tactile.error_sweeps(120, 1)
    np.testing.assert_array_equal(r.threshold_rms_mm, sweeps.threshold_rms_mm)
    np.testing.assert_array_equal(r.force_rms_mm, sweeps.force_rms_mm)
    np.testing.assert_array_equal(r.noise_rms_mm, sweeps.noise_rms_mm)
    arc, axial, _ = tactile.random_contacts(120, 1)
    frames = tactile.render_frame(arc, axial, 2.0, rng=2)
    est = tactile.locate_thresholded_centroid(frames, r.threshold[0])
    assert r.threshold_rms_mm[0, 0] == pytest.approx(np.sqrt(np.nanmean((est.arc_mm - arc) ** 2)))
    assert r.newton_per_count == pytest.approx(1 / TACTILE_MODEL.counts_per_newton)
    columns = r.columns()
    assert _lengths(columns) == {2 * 37 + 5 * (14 + 7)}
    assert columns["sweep"][: 2 * 37] == ["threshold"] * 74
    assert columns["sweep"][74:95] == ["force_n"] * 14 + ["noise_counts"] * 7


def test_schemes_data(results):
    r = results["schemes"]
    assert tuple(r.columns()) == studies.SCHEME_COLUMNS
    table = tactile.scheme_comparison(200, 0)  # the same contacts, noise and grasps
    assert r.table["scheme"] == table["scheme"] and r.table["noise"] == table["noise"]
    for key in ("rms_arc_mm", "rms_axial_mm", "rms_tilt_deg", "found_fraction"):
        np.testing.assert_allclose(r.table[key], table[key], rtol=1e-12)
    assert list(r.schemes) == LABELS
    assert r.percentile == pytest.approx(99.73, abs=1e-3)
    # the bound of the noiseless peak arc error, from the frames directly
    arc, axial, force = tactile.random_contacts(200, np.random.default_rng(0))
    peak = tactile.locate_peak(tactile.render_frame(arc, axial, force, noise=False))
    row = r.table["scheme"].index("peak")  # the noiseless block comes first
    err = np.abs(peak.arc_mm - arc)
    assert r.table["bound_arc_mm"][row] == pytest.approx(np.percentile(err, r.percentile))
    for key, unit in (("arc", "mm"), ("axial", "mm"), ("tilt", "deg")):
        low = np.array(r.table[f"bound_{key}_low_{unit}"])
        bound = np.array(r.table[f"bound_{key}_{unit}"])
        high = np.array(r.table[f"bound_{key}_high_{unit}"])
        assert np.all((low <= bound) & (bound <= high))
        assert np.all(np.array(r.table[f"rms_{key}_{unit}"]) <= bound)
    tip = PEG.chamfer + PEG.clearance / 2  # chamfer width plus the radial clearance
    allow = np.degrees(np.arcsin(tip / INSERTION.lever_arm))
    assert r.tilt_allowance_deg == pytest.approx(allow, rel=1e-12)
    assert r.tilt_allowance_arc_mm == pytest.approx(
        np.radians(allow) * FINGERTIP.sensor_radius / MM, rel=1e-12
    )
    assert r.parameters["n"] == 200 and r.parameters["tilt_half_range_deg"] == 10.0


# --- plots ---------------------------------------------------------------------------------------

PLOTS = [
    ("geometry", plots.plot_tactile_geometry),
    ("frames", plots.plot_tactile_frames),
    ("bias", plots.plot_tactile_bias),
    ("position", plots.plot_tactile_error_position),
    ("sweeps", plots.plot_tactile_error_sweeps),
    ("schemes", plots.plot_tactile_schemes),
]


def _titles(fig):
    suptitle = fig._suptitle.get_text() if fig._suptitle is not None else ""
    return [suptitle] + [a.get_title() for a in fig.axes]


@pytest.mark.parametrize(("key", "plot"), PLOTS, ids=[k for k, _ in PLOTS])
def test_plot_draws_a_labelled_sec42_figure(results, key, plot):
    import matplotlib.pyplot as plt

    fig = plot(results[key])
    try:
        assert isinstance(fig, Figure)
        assert any("Sec. 4.2" in t for t in _titles(fig))
        main = [a for a in fig.axes if a.get_label() != "<colorbar>"]
        assert main
        for a in main:
            xlabel = a.get_xlabel()
            assert xlabel == "" or "(" in xlabel  # every axis label names its unit
            if a.get_ylabel():
                assert "(" in a.get_ylabel()
        assert any(a.get_ylabel() for a in main)
        if key != "schemes":  # the scheme bars have named categories on x, not a quantity
            assert any(a.get_xlabel() for a in main)
    finally:
        plt.close(fig)


def test_plots_draw_into_given_axes(results):
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    try:
        assert plots.plot_tactile_bias(results["bias"], ax) is fig
        assert len(ax.lines) == 7  # 3 x (closed form, model) + the zero line
    finally:
        plt.close(fig)
    fig, axes = plt.subplots(2, 2)
    try:
        assert plots.plot_tactile_error_position(results["position"], axes) is fig
        assert "Sec. 4.2" in fig._suptitle.get_text()
        with pytest.raises(ValueError, match="ax"):
            plots.plot_tactile_error_position(results["position"], axes[0])
    finally:
        plt.close(fig)
    fig = results["frames"].plot()
    assert isinstance(fig, Figure) and len(fig.axes) == 6  # three panels, three colorbars
    plt.close(fig)


def test_geometry_legends_do_not_overlap(results):
    import matplotlib.pyplot as plt

    fig = results["geometry"].plot()
    try:
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        boxes = [a.get_legend().get_window_extent(renderer) for a in fig.axes]
        assert len(boxes) == 2 and not boxes[0].overlaps(boxes[1])
        for a in fig.axes:  # each legend stays under its own panel
            assert a.get_legend().get_window_extent(renderer).y1 < a.get_window_extent(renderer).y0
    finally:
        plt.close(fig)
