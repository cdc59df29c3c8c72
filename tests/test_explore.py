"""The chapter 01-03 explorers: each callback's numbers against independent computations.

The panels are driven without a browser: :meth:`tactstiff.explore.Explorer.update` is the
callback the sliders call, and setting a slider's value calls it too.
"""

import math
import subprocess
import sys

import matplotlib.pyplot as plt
import numpy as np
import pytest

from tactstiff import explore, params, stiffness, tactile
from tactstiff.simulation import default_mu

MM = 1e-3


def _limit_deg(mu, d, r):
    """Eqs 1-2 in closed form: ``xi_max = atan(mu d / (d + 2 r_f))``."""
    return math.degrees(math.atan(mu * d / (d + 2 * r)))


def _slider(panel, name):
    c = panel.controls[name]
    return c.min, c.max, c.value


# --- Sec. 2: friction cone ------------------------------------------------------------------------


@pytest.fixture(scope="module")
def cone():
    return explore.friction_cone()


def test_friction_cone_defaults_are_the_configured_hand(cone):
    n = cone.numbers
    assert n["mu"] == pytest.approx(default_mu(), abs=1e-12)
    assert n["width_mm"] == pytest.approx(params.PEG.handle_width / MM, abs=1e-12)
    assert n["tip_radius_mm"] == pytest.approx(params.FINGERTIP.contact_radius / MM, abs=1e-12)
    # the configured friction is the one at which Figure 2 bounds the handle at 10 deg (Sec. 5.1)
    assert n["limit_deg"] == pytest.approx(params.PAPER.predicted_max_tilt_deg, abs=1e-6)


@pytest.mark.parametrize(
    "mu, width_mm, tip_radius_mm",
    [(0.453, 20.0, 15.7), (1.0, 20.0, 20.0), (1.6, 8.5, 33.0), (0.0, 50.0, 5.0)],
)
def test_friction_cone_limit_is_the_closed_form(cone, mu, width_mm, tip_radius_mm):
    n = cone.update(mu=mu, width_mm=width_mm, tip_radius_mm=tip_radius_mm)
    assert n["limit_deg"] == pytest.approx(_limit_deg(mu, width_mm, tip_radius_mm), abs=1e-9)
    assert n["d_over_rf"] == pytest.approx(width_mm / tip_radius_mm, rel=1e-12)
    assert n["point_contact_deg"] == pytest.approx(math.degrees(math.atan(mu)), abs=1e-12)
    # Figure 2's marker is the same number, and the readout shows it
    assert cone.result.hand_deg == pytest.approx(n["limit_deg"], abs=1e-12)
    assert f"{n['limit_deg']:.2f}°" in cone.readout.value


def test_friction_cone_r_equal_d_mu_1_is_the_papers_typical_case(cone):
    n = cone.update(mu=1.0, width_mm=15.0, tip_radius_mm=15.0)
    assert n["limit_deg"] == pytest.approx(math.degrees(math.atan(1 / 3)), abs=1e-9)  # 18.43
    lo, hi = params.PAPER.typical_band_deg
    assert lo <= n["limit_deg"] <= hi


def test_friction_cone_sliders(cone):
    cone.update(mu=0.8, width_mm=20.0, tip_radius_mm=10.0)
    assert _slider(cone, "mu") == (0.0, 2.0, 0.8)
    assert _slider(cone, "width_mm") == (1.0, 100.0, 20.0)
    assert _slider(cone, "tip_radius_mm") == (1.0, 50.0, 10.0)
    for name, unit in (("mu", "(–)"), ("width_mm", "(mm)"), ("tip_radius_mm", "(mm)")):
        assert cone.controls[name].description.endswith(unit)
    # moving a slider runs the callback
    cone.controls["mu"].value = 1.2
    assert cone.numbers["mu"] == 1.2
    assert cone.numbers["limit_deg"] == pytest.approx(_limit_deg(1.2, 20.0, 10.0), abs=1e-9)


def test_friction_cone_figure_is_figure_2(cone):
    cone.update(mu=0.6)
    fig = cone.figure
    ax = fig.axes[0]
    assert "Figure 2" in ax.get_title()
    assert ax.get_xlabel() and "(deg)" in ax.get_ylabel()


# --- Sec. 3.2: stiffness error matrix -------------------------------------------------------------


@pytest.fixture(scope="module")
def error_panel():
    return explore.stiffness_error()


def _E(tilt, assumed, convention):
    ex = params.STIFFNESS_EXAMPLE
    return stiffness.stiffness_error(
        tilt, ex.tip_radius, ex.width, assumed_tilt_deg=assumed, convention=convention
    )


def test_stiffness_error_default_is_the_printed_matrix(error_panel):
    n = error_panel.update(tilt_deg=5.0, assumed_tilt_deg=0.0, convention="paper")
    np.testing.assert_array_equal(np.round(n["E_cm"], 3) + 0.0, params.STIFFNESS_EXAMPLE.printed_E)


@pytest.mark.parametrize(
    "tilt, assumed, convention",
    [(5.0, 0.0, "paper"), (5.0, 0.0, "rigid"), (12.0, 4.0, "rigid"), (20.0, -3.0, "paper")],
)
def test_stiffness_error_matrix_and_largest_coupling(error_panel, tilt, assumed, convention):
    n = error_panel.update(tilt_deg=tilt, assumed_tilt_deg=assumed, convention=convention)
    E = _E(tilt, assumed, convention)
    np.testing.assert_allclose(n["E"], E, rtol=0, atol=1e-15)
    np.testing.assert_allclose(n["E_cm"], stiffness.in_length_unit(E, 0.01), rtol=0, atol=1e-13)
    C = stiffness.coupling_terms(E, 1000.0, 1.0, length_unit=1e-3, angle_unit=math.pi / 180)
    np.testing.assert_allclose(n["coupling"], C, rtol=0, atol=1e-15)
    assert abs(n["largest_coupling"]) == pytest.approx(np.abs(C).max(), rel=1e-12)
    i, j = n["largest_coupling_entry"]
    assert n["largest_coupling"] == C[i, j]
    assert n["largest_coupling_units"] == ("N m" if i == 2 else "N") + (
        " per deg" if j == 2 else " per mm"
    )
    # the figure marks the same matrix
    marked = error_panel.result.marker_E_paper if convention == "paper" else None
    marked = error_panel.result.marker_E_rigid if marked is None else marked
    np.testing.assert_array_equal(marked, n["E"])
    assert error_panel.result.assumed_tilt_deg == assumed


def test_stiffness_error_paper_case_largest_coupling_is_grasp_force_per_theta(error_panel):
    # paper convention, 5 deg: k_theta E[f_z, theta] per degree = 1 N m/rad x -4.4 /m x pi/180
    n = error_panel.update(tilt_deg=5.0, assumed_tilt_deg=0.0, convention="paper")
    assert n["largest_coupling_entry"] == (3, 2)
    E = _E(5.0, 0.0, "paper")
    assert n["largest_coupling"] == pytest.approx(E[3, 2] * math.pi / 180, rel=1e-12)
    assert "grasp force" in n["largest_coupling_name"]
    assert "mN per deg" in error_panel.readout.value


@pytest.mark.parametrize("convention", ["paper", "rigid"])
def test_stiffness_error_vanishes_when_the_assumed_tilt_is_right(error_panel, convention):
    n = error_panel.update(tilt_deg=7.5, assumed_tilt_deg=7.5, convention=convention)
    np.testing.assert_allclose(n["E"], np.eye(4), atol=1e-12)
    assert abs(n["largest_coupling"]) < 1e-12


def test_stiffness_error_sliders(error_panel):
    error_panel.update(tilt_deg=10.0, assumed_tilt_deg=2.0, convention="rigid")
    assert _slider(error_panel, "tilt_deg") == (0.0, 30.0, 10.0)
    assert _slider(error_panel, "assumed_tilt_deg") == (-30.0, 30.0, 2.0)
    assert error_panel.controls["convention"].value == "rigid"
    assert tuple(error_panel.controls["convention"].options) == ("rigid", "paper")
    # the geometry starts at the Sec. 3.2 example (the paper's setup) and moves E
    assert _slider(error_panel, "tip_radius_mm")[2] == 15.0
    assert _slider(error_panel, "width_mm")[2] == 20.0
    n = error_panel.update(tip_radius_mm=10.0, width_mm=30.0)
    E = stiffness.stiffness_error(10.0, 10e-3, 30e-3, assumed_tilt_deg=2.0, convention="rigid")
    np.testing.assert_allclose(n["E"], E, atol=1e-15)
    error_panel.update(tip_radius_mm=15.0, width_mm=20.0)
    assert "(deg)" in error_panel.controls["tilt_deg"].description
    error_panel.controls["tilt_deg"].value = 14.0  # the slider runs the callback
    np.testing.assert_allclose(error_panel.numbers["E"], _E(14.0, 2.0, "rigid"), atol=1e-15)


def test_stiffness_error_figure_marks_the_tilt(error_panel):
    error_panel.update(tilt_deg=12.0, assumed_tilt_deg=4.0, convention="paper")
    fig = error_panel.figure
    assert len(fig.axes) == 3
    assert all("controller assumes 4°" in a.get_xlabel() for a in fig.axes)
    assert r"actual tilt $\xi$ = 12°" in fig.get_suptitle()


# --- Sec. 4.2: tactile frame ----------------------------------------------------------------------


@pytest.fixture(scope="module")
def frame_panel():
    return explore.tactile_frame()


@pytest.mark.parametrize(
    "arc, axial, force, seed",
    [(1.3, -0.7, 2.0, 4), (-5.5, 3.0, 4.0, 17), (0.2, 6.5, 0.8, 0), (7.9, -7.9, 1.5, 99)],
)
def test_tactile_frame_estimates_are_locate_on_render_frame(frame_panel, arc, axial, force, seed):
    n = frame_panel.update(arc_mm=arc, axial_mm=axial, force_n=force, seed=seed)
    frame = tactile.render_frame(arc, axial, force, noise=True, rng=seed)
    np.testing.assert_array_equal(frame_panel.result.corrected_n, frame)
    assert set(n["estimates"]) == set(tactile.SCHEMES)
    for scheme in tactile.SCHEMES:
        est = tactile.locate(frame, scheme)
        got = n["estimates"][scheme]
        assert got["found"] == est.found
        np.testing.assert_equal(
            [got["arc_mm"], got["axial_mm"], got["angle_deg"], got["force_n"]],
            [est.arc_mm, est.axial_mm, est.angle_deg, est.force_n],
        )
        np.testing.assert_equal(
            [got["arc_error_mm"], got["axial_error_mm"], got["force_error_n"]],
            [est.arc_mm - arc, est.axial_mm - axial, est.force_n - force],
        )
    assert n["peak_element_n"] == frame.max()
    assert f"{n['estimates']['peak']['arc_mm']:.3f}" in frame_panel.readout.value


def test_tactile_frame_default_is_the_chapter_figure(frame_panel):
    n = frame_panel.update(arc_mm=1.3, axial_mm=-0.7, force_n=2.0, seed=4)
    # the paper's thresholded centroid finds the 2 N contact within a tenth of the 2 mm pitch
    paper = n["estimates"]["thresholded_centroid"]
    assert abs(paper["arc_error_mm"]) < 0.2 and abs(paper["axial_error_mm"]) < 0.2
    # the peak element snaps to an element centre (odd mm)
    assert n["estimates"]["peak"]["arc_mm"] == 1.0


def test_tactile_frame_sliders(frame_panel):
    frame_panel.update(arc_mm=-2.0, axial_mm=1.0, force_n=3.0, seed=5)
    assert _slider(frame_panel, "arc_mm") == (-8.0, 8.0, -2.0)
    assert _slider(frame_panel, "axial_mm") == (-8.0, 8.0, 1.0)
    assert _slider(frame_panel, "force_n") == (0.1, 8.0, 3.0)
    assert _slider(frame_panel, "seed") == (0, 100, 5)
    assert frame_panel.controls["force_n"].description.endswith("(N)")
    frame_panel.controls["seed"].value = 6  # the slider runs the callback
    frame = tactile.render_frame(-2.0, 1.0, 3.0, noise=True, rng=6)
    np.testing.assert_array_equal(frame_panel.result.corrected_n, frame)


# --- the panels -----------------------------------------------------------------------------------


def test_update_refuses_bad_settings_and_keeps_the_state(frame_panel):
    before = dict(frame_panel.values)
    with pytest.raises(ValueError, match="arc_mm must lie in"):
        frame_panel.update(arc_mm=9.0)
    with pytest.raises(ValueError, match="unknown setting tilt_deg"):
        frame_panel.update(tilt_deg=1.0)
    with pytest.raises(ValueError, match="seed must be an integer"):
        frame_panel.update(seed=1.5)
    assert frame_panel.values == before
    with pytest.raises(ValueError, match="convention must be one of"):
        explore.stiffness_error(convention="serial")
    with pytest.raises(ValueError, match="mu must lie in"):
        explore.friction_cone(mu=2.5)


def test_panels_leave_no_pyplot_figures():
    before = set(plt.get_fignums())
    for panel in (explore.friction_cone(), explore.stiffness_error(), explore.tactile_frame()):
        first = panel.figure
        panel.update(**{next(iter(panel.values)): next(iter(panel.values.values()))})
        assert panel.figure is not first  # redrawn
        assert set(plt.get_fignums()) == before
        children = panel.widget.children
        assert children[-2] is panel.readout and children[-1] is panel.output
        assert list(children[:-2]) == list(panel.controls.values())


CONFIGURED = """
import math, sys
import tactstiff.setup
tactstiff.setup.set_default(sys.argv[1])
from tactstiff import explore
cone = explore.friction_cone()
n = cone.numbers
assert (n["mu"], n["width_mm"], n["tip_radius_mm"]) == (3.0, 150.0, 60.0), n
assert abs(n["limit_deg"] - math.degrees(math.atan(3.0 * 150 / (150 + 2 * 60)))) < 1e-9
c = cone.controls
assert (c["mu"].max, c["width_mm"].max, c["tip_radius_mm"].max) == (4.0, 300.0, 120.0)
assert cone.result.mu_max == 4.0
frame = explore.tactile_frame()
assert (frame.controls["arc_mm"].max, frame.controls["axial_mm"].max) == (24.0, 12.0)
frame.update(arc_mm=20.0)
assert abs(frame.numbers["estimates"]["thresholded_centroid"]["arc_error_mm"]) < 0.5
"""


def test_panels_follow_a_configured_hand(tmp_path):
    # a wide handle, big tips, high friction and a 16 x 8 array at 3 mm (tactstiff.config)
    toml = tmp_path / "hand.toml"
    toml.write_text(
        "[hand]\ntip_radius_mm = 60.0\n[object]\nwidth_mm = 150.0\n"
        "[sensor]\nrows = 16\npitch_mm = 3.0\n[contact]\nfriction_coefficient = 3.0\n",
        encoding="utf-8",
    )
    subprocess.run([sys.executable, "-c", CONFIGURED, str(toml)], check=True)


def test_importing_explore_is_cheap():
    code = (
        "import sys, tactstiff.explore; "
        "assert 'ipywidgets' not in sys.modules and 'matplotlib' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.fixture(scope="module")
def grasp_panel():
    return explore.grasp_trial()


def test_grasp_trial_is_figure_6_replicate_0(grasp_panel):
    """The default panel is Figure 6's trial: scheme (a) at 25 Hz, the Figure 6 gain, seed of
    replicate 0 aside (the panel's seed is its own), and its numbers are the run's."""
    from tactstiff import simulation

    n = grasp_panel.numbers
    assert n["sensing"] == "tactile_filtered" and n["tactile_rate_hz"] == 25.0
    run = simulation.simulate(
        simulation.make_trials(
            "tactile_filtered", k_theta=params.SIMULATION.k_theta_tactile, seed=0
        )
    )
    hold = simulation.final_hold(run, 0)
    err = run.actual_deg[hold, 0] - run.desired_deg[hold, 0]
    assert n["hold_bias_deg"] == pytest.approx(float(np.mean(err)), abs=1e-12)
    assert n["hold_jitter_deg"] == pytest.approx(float(np.std(err)), abs=1e-12)
    assert n["initial_tilt_deg"] == pytest.approx(params.PAPER.initial_tilt_deg, abs=1.5)


def test_grasp_trial_without_touch_keeps_its_kinematic_error(grasp_panel):
    none = grasp_panel.update(sensing="none", k_theta=params.SIMULATION.k_theta)
    touch = grasp_panel.update(sensing="tactile_filtered", k_theta=0.06)
    # Figure 5: the rolling model's error persists; Figure 6: touch removes it
    assert abs(none["persistent_error_deg"]) > 5 * abs(touch["persistent_error_deg"])
    assert grasp_panel.figure.axes[0].get_ylabel().startswith("peg orientation")
    with pytest.raises(ValueError, match="k_theta"):
        grasp_panel.update(k_theta=5.0)
    assert grasp_panel.values["k_theta"] == 0.06  # a refused setting changes nothing


def test_grasp_trial_beyond_the_stiffness_limit_reports_the_divergence(grasp_panel):
    n = grasp_panel.update(sensing="tactile_filtered", tactile_rate_hz=25.0, k_theta=1.0)
    assert 1.0 < n["diverged_s"] < 8.75 and math.isnan(n["hold_bias_deg"])
    assert "unstable" in grasp_panel.readout.value
    assert "diverged" in grasp_panel.figure.axes[0].get_title()
    grasp_panel.update(k_theta=0.06)
