"""Sec. 5.1: the friction-cone margin along the runs and in closed form, and the calculated
orientation's offset from the rigid-model coupling E[tau, f_z] against the stiffness."""

from dataclasses import replace

import numpy as np
import pytest

from tactstiff import friction, grasp, simulation, stiffness
from tactstiff.params import SIMULATION

M = SIMULATION
WEIGHT = M.peg_mass * M.gravity
RATIO = 1 + 2 * M.tip_radius / M.handle_width  # (d + 2 r_f) / d = 2.57


@pytest.fixture(scope="module")
def paper():
    return simulation.paper_runs()  # cached: the batch every Sec. 5 test shares


@pytest.fixture(scope="module")
def margin(paper):
    return simulation.friction_margin(paper)


# --- the cone in closed form ----------------------------------------------------------------


def test_cone_without_weight_is_figure_2():
    free = replace(M, gravity=0.0)
    mu = simulation.default_mu(free)
    # the Figure 2 bound the friction was chosen for (Sec. 5.1): 10 deg, used up exactly
    assert simulation.usable_relative_tilt_deg(model=free) == pytest.approx(10.0, abs=1e-9)
    assert simulation.cone_utilisation(10.0, model=free) == pytest.approx(1.0, abs=1e-9)
    # eq 1 by hand: f_t / f_n = (1 + 2 r_f / d) tan xi
    assert simulation.cone_utilisation(4.0, model=free) == pytest.approx(
        RATIO * np.tan(np.radians(4.0)) / mu, rel=1e-12
    )


@pytest.mark.parametrize("force", [1.5, 2.0, 3.0, 5.0])
def test_weight_narrows_the_cone(force):
    mu = simulation.default_mu(M)
    left = mu - WEIGHT / (2 * force)
    # by hand: (1 + 2 r_f / d) tan xi + W / 2F = mu
    expected = np.degrees(np.arctan(left / RATIO))
    assert simulation.usable_relative_tilt_deg(force) == pytest.approx(expected, rel=1e-12)
    assert simulation.cone_utilisation(expected, force) == pytest.approx(1.0, abs=1e-12)
    assert friction.limiting_orientation(mu, M.handle_width, M.tip_radius) > expected


def test_weight_alone_beyond_friction_has_no_usable_tilt():
    force = WEIGHT / (2 * simulation.default_mu(M)) * 0.9
    assert np.isnan(simulation.usable_relative_tilt_deg(force))


def test_rotation_amplitude_from_rolling():
    # the tip line turns d / (d + 2 r_f) as fast as the peg: the relative tilt moves the rest
    rate = simulation.relative_tilt_rate(M)
    assert rate == pytest.approx(1 - 1 / RATIO, rel=1e-12)
    assert rate == pytest.approx(0.611, abs=1e-3)
    usable = simulation.usable_relative_tilt_deg()
    assert simulation.max_rotation_amplitude_deg(usable - 1.0) == pytest.approx(1.0 / rate)
    assert simulation.max_rotation_amplitude_deg(usable + 0.5) < 0


# --- the margin along the paper's runs ------------------------------------------------------


def test_paper_runs_stay_inside_the_cone_while_carried(paper, margin):
    # every contact sticks from the end of the lift to the end of the run, weight included
    assert margin.min_margin[0] > 0.01
    assert margin.min_margin[1] > 0.01
    tactile = np.concatenate([simulation.paper_replicates(r) for r in simulation.PAPER_RATES_HZ])
    assert np.all(margin.min_margin[tactile] > 0.01)
    # the squeeze starts outside the cone (14 deg) and slides: the window excludes it
    squeeze = simulation.friction_margin(paper, start="grasp")
    assert squeeze.min_margin[0] < 1e-9
    # the lift hands the weight from the table to the tips: the contacts slide once
    assert margin.lift_min_margin[0] < 1e-9


def test_simulated_cone_use_is_the_quasi_static_closed_form(paper, margin):
    # carried and slow: the contact forces are those of eq 1 plus W/2 per contact (Sec. 2)
    for k in (0, 1, *simulation.paper_replicates(25.0)[:4]):
        w = margin.window[:, k]
        sim, pred = margin.utilisation[w, :, k], margin.predicted_utilisation[w, :, k]
        np.testing.assert_allclose(sim, pred, atol=0.03)


def test_the_rotation_keeps_the_closed_form_amplitude(paper):
    # the Figure 5 grasp after the lift: the amplitude it may rotate by is above the model's
    s = simulation.summarize(paper, 0)
    rel = simulation.relative_tilt_deg(paper)[paper.at(paper.t_grasp_s[0] + 2.2), 0]
    a_max = simulation.max_rotation_amplitude_deg(rel, paper.contact_normal_n[-1, :, 0].mean())
    assert M.rotation_amplitude_deg < 0.8 * a_max
    assert s.persistence > 0.99  # no contact slides in the rotation: the error is kept


@pytest.fixture(scope="module")
def too_large():
    model = replace(M, rotation_amplitude_deg=6.0)
    trials = simulation.make_trials("none", noise=False, model=model)
    return model, simulation.simulate(trials, model=model)


def test_too_large_an_amplitude_slides(too_large, paper):
    model, run = too_large
    rel = simulation.relative_tilt_deg(run)[run.at(run.t_grasp_s[0] + 2.2), 0]
    assert simulation.max_rotation_amplitude_deg(rel, model.grasp_force) < 6.0
    m = simulation.friction_margin(run, model=model)
    assert m.min_margin[0] < 1e-9  # a contact reaches the cone and slides
    s = simulation.summarize(run, 0, model)
    # the same grasp to the end of the lift, then part of the error goes with the slip
    assert s.lifted_error_deg == pytest.approx(simulation.summarize(paper, 0).lifted_error_deg)
    assert s.persistence < 0.9


# --- the calculated orientation's offset ------------------------------------------------------


def test_leading_term_is_the_rigid_E_entry():
    e_deg, k, f = 7.0, 0.3, 2.0
    E = stiffness.stiffness_error(e_deg, M.tip_radius, M.handle_width)  # rigid, xi_calc = 0
    # E[tau, f_z] = -2 r_f sin e; the stiffness balances it: k (theta_d - theta_c) = -E f_z
    lead = simulation.calculated_offset_deg(e_deg, 0.0, k, f, corrections=False)
    assert lead == pytest.approx(-np.degrees(-E[2, 3] * f / k), rel=1e-12)
    assert lead == pytest.approx(-np.degrees(2 * M.tip_radius * f * np.sin(np.radians(7)) / k))


def test_full_balance_is_the_torque_balance_of_the_grasp_maps():
    rigid = replace(M, gravity=0.0, contact_stiffness=1e12)
    e_deg, k, f = 6.0, 0.3, 2.0
    # level tips with the faces d apart; the controller assumes the contacts at phi = 0 from
    # the same tip centres, the peg is turned e (clockwise) from that
    r, d = M.tip_radius, M.handle_width
    xi = -np.radians(e_deg)
    a = (d / 2 + r) / np.cos(xi)
    n = np.array([np.cos(xi), np.sin(xi)])
    c1, c2 = np.array([-a, 0.0]), np.array([a, 0.0])
    act = (c1 + r * n, c2 - r * n)
    x = np.array([1.0, 0.0])
    calc = (c1 + r * x, c2 - r * x)
    E = grasp.grasp_map(*act) @ grasp.grasp_map_transpose(*calc)  # eq 11, CC at the origin
    tau = -E[2, 3] * f / E[2, 2]  # the torque the stiffness must command for balance
    full = simulation.calculated_offset_deg(e_deg, 0.0, k, f, model=rigid)
    assert full == pytest.approx(np.degrees(tau / k), rel=1e-6)
    # the squeeze's couple is the rigid E[tau, f_z] of Sec. 3.2
    rigid_E = stiffness.stiffness_error(np.degrees(xi), r, d)  # counter-clockwise
    assert E[2, 3] == pytest.approx(rigid_E[2, 3], rel=1e-12)
    # the cover's indentation ignored makes a couple even with no estimate error, once the
    # tip line is off square to the faces (the hold bias of the tactile runs)
    tilted = simulation.calculated_offset_deg(0.0, 0.0, 0.06, f, tip_line_deg=1.5, model=M)
    square = simulation.calculated_offset_deg(0.0, 0.0, 0.06, f, tip_line_deg=0.0, model=M)
    assert abs(square) < 1e-9 and tilted < -0.05


@pytest.mark.parametrize("trial", [0, 1])  # Figure 5 at 1x and at 4x the stiffness
def test_simulated_offset_is_the_closed_form(paper, trial):
    ph = simulation.phase_times(paper.t_grasp_s[trial])
    i = paper.at(ph.rotation_start - 0.05)  # carried, after the lift
    act, calc = paper.actual_deg[i, trial], paper.calculated_deg[i, trial]
    rel = simulation.relative_tilt_deg(paper)[i, trial]
    sim = calc - paper.desired_deg[i, trial]
    force = paper.contact_normal_n[i, :, trial].mean()
    k = paper.trials.k_theta[trial]
    full = simulation.calculated_offset_deg(act, calc, k, force, tip_line_deg=act - rel)
    lead = simulation.calculated_offset_deg(act, calc, k, corrections=False)
    assert sim == pytest.approx(full, rel=0.10)
    assert sim == pytest.approx(lead, rel=0.10)
    assert sim < 0  # on the far side of the desired orientation from the actual


def test_offset_shrinks_with_the_gain(paper):
    s1, s4 = simulation.summarize(paper, 0), simulation.summarize(paper, 1)
    # delta ~ 2 r_f f_z sin e / k: 4x the gain with a smaller e
    expected = 4 * np.sin(np.radians(s1.lifted_error_deg)) / np.sin(np.radians(s4.lifted_error_deg))
    assert s1.calculated_offset_deg / s4.calculated_offset_deg == pytest.approx(expected, rel=0.1)


def test_invalid_margin_window(paper):
    with pytest.raises(ValueError, match="start"):
        simulation.friction_margin(paper, start="never")
