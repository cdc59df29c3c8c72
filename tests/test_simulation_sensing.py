"""Sec. 5.1-5.2 sensing schemes: the enum, the names the CLI takes, the frame schedule."""

import json

import numpy as np
import pytest

from tactstiff import simulation
from tactstiff.params import HAND, TACTILE_ARRAY
from tactstiff.simulation import sensing, stability
from tactstiff.simulation.sensing import Sensing


def test_enum_matches_the_sensing_names():
    assert {name: int(s) for name, s in simulation.SENSING.items()} == {
        "none": 0,
        "tactile_filtered": 1,
        "tactile_interpolated": 2,
        "model": 3,
        "perfect": 4,
    }
    for member in Sensing:
        assert simulation.SENSING[member.name.lower()] is member
    assert simulation.SENSING is sensing.SENSING
    assert simulation.controller.SENSING is sensing.SENSING  # old import path


def test_schemes_are_the_tactile_names_in_the_papers_order():
    assert stability.SCHEMES == ("tactile_filtered", "tactile_interpolated", "model")
    assert all(type(s) is str for s in stability.SCHEMES)
    assert [s.uses_tactile for s in Sensing] == [False, True, True, True, False]
    codes = np.array([int(s) for s in Sensing])
    np.testing.assert_array_equal(sensing.is_tactile(codes), [False, True, True, True, False])


def test_trials_store_plain_int_codes():
    trials = simulation.make_trials(["none", Sensing.MODEL, 4, "tactile_filtered"])
    assert trials.sensing.dtype == np.int64
    codes = trials.sensing.tolist()
    assert codes == [0, 3, 4, 1] and all(type(c) is int for c in codes)
    assert json.dumps(codes) == "[0, 3, 4, 1]"
    with pytest.raises(ValueError, match="sensing codes"):
        simulation.make_trials(5)


def test_frame_schedule_and_filter_gain():
    ticks = np.arange(200)
    due = sensing.frame_due(ticks, TACTILE_ARRAY.scan_rate)
    assert due.sum() == 200 * TACTILE_ARRAY.scan_rate / HAND.servo_rate
    np.testing.assert_array_equal(np.flatnonzero(due), np.arange(0, 200, 20))  # 25 Hz: 20 ticks
    assert sensing.frame_due(ticks, HAND.servo_rate).all()
    alpha = sensing.filter_gain()
    assert alpha == pytest.approx(1 - np.exp(-2 * np.pi * 100.0 / 500.0))


def test_spectral_radius_names_the_scheme():
    with pytest.raises(ValueError, match="scheme"):
        stability.spectral_radius(0.1, "telepathy", 25.0)


# --- the row-by-row scan (Sec. 4.2, 5.2) ----------------------------------------------------


def test_scan_timing_rows_and_time_stamp():
    rows = TACTILE_ARRAY.rows
    scan = sensing.ScanTiming(0.5)
    np.testing.assert_allclose(scan.row_offsets(), 0.5 * np.arange(rows) / rows)
    # the time stamp is the mean row time
    assert scan.reference_offset() == pytest.approx(np.mean(scan.row_offsets()), abs=1e-15)
    assert sensing.SNAPSHOT.reference_offset() == 0.0
    np.testing.assert_allclose(
        sensing.row_times([0, 3], 25.0, sensing.SCAN),
        (np.array([[0], [3]]) + np.arange(rows) / rows) / 25.0,
    )
    with pytest.raises(ValueError, match="scan_fraction"):
        sensing.ScanTiming(1.5)
    # a spread scan cannot be delivered in the frame it is read
    with pytest.raises(ValueError, match="latency"):
        simulation.controller.ControllerState.start(3, 0, sensing.SCAN)
    simulation.controller.ControllerState.start(3, 0, sensing.SNAPSHOT)


def _held(schemes, tilt_deg, model=None):
    """A held grasp of the stiffness study at tick 0 (first controller tick run)."""
    from tactstiff.params import SIMULATION
    from tactstiff.simulation import physics

    m = stability.hold_model(SIMULATION if model is None else model)
    trials = simulation.make_trials(schemes, k_theta=0.1, noise=False, model=m)
    s = simulation.grasped_state(trials, tilt_deg, m)
    c = simulation.controller.ControllerState.start(trials.n, m.tactile_latency_frames)
    normal = np.zeros((2, trials.n))
    p, mu = physics.model_vector(m), np.ascontiguousarray(trials.mu)
    physics.advance_state(s, 0, c.command, mu, p, normal)
    simulation.controller.controller_tick(0, 0.0, s, normal, c, trials, [None] * trials.n, m)
    return m, trials, s, c, normal, (p, mu)


def _tick(j, m, trials, s, c, normal, pm):
    from tactstiff.simulation import physics

    p, mu = pm
    physics.advance_state(s, round(1 / (m.dt * HAND.servo_rate)), c.command, mu, p, normal)
    return simulation.controller.controller_tick(
        j, j / HAND.servo_rate, s, normal, c, trials, [None] * trials.n, m
    )


def test_frame_is_delivered_one_frame_after_its_scan_starts():
    # 25 Hz, rows over the whole 40 ms frame: frame 0 is read from 0 to 35 ms and reaches the
    # controller at 40 ms (tick 20), when frame 1 starts; then every 20 ticks
    from tactstiff import tactile

    m, trials, s, c, normal, pm = _held(["tactile_filtered"], 0.5)
    held, theta, load = [], [s.theta[0]], [normal[:, 0].copy()]
    for j in range(1, 61):
        _tick(j, m, trials, s, c, normal, pm)
        held.append((bool(c.have_frame[0]), float(c.held[0, 0])))
        theta.append(s.theta[0])
        load.append(normal[:, 0].copy())
    assert [h[0] for h in held].index(True) == 19  # tick 20
    changes = [j + 1 for j in range(1, 60) if held[j][1] != held[j - 1][1]]
    assert changes == [20, 40, 60]

    # the peg rolls upright meanwhile: row r of frame 0 read the contact as it was at its own
    # time r T / 8 (interpolated between the servo ticks around it)
    m, trials, s, c, normal, pm = _held(["tactile_filtered"], 0.5)
    theta, load = [s.theta[0]], [normal[:, 0].copy()]
    for j in range(1, 19):  # the last row (35 ms) is read by tick 18
        _tick(j, m, trials, s, c, normal, pm)
        theta.append(s.theta[0])
        load.append(normal[:, 0].copy())
    ticks = sensing.row_times(0, 25.0) * HAND.servo_rate
    th = np.interp(ticks, np.arange(19), theta)
    f = np.array([np.interp(ticks, np.arange(19), [q[tip] for q in load]) for tip in (0, 1)])
    arc = tactile.arc_mm_of_angle_rad(th)
    assert np.ptp(np.degrees(th)) > 0.1  # the peg moved during the scan
    for tip in (0, 1):
        np.testing.assert_allclose(c.rows[0, 0, tip, :, 0], arc, rtol=1e-12)
        np.testing.assert_allclose(c.rows[0, 1, tip, :, 0], f[tip], rtol=1e-12)


def test_sensed_contact_separation_is_width_free():
    # level tips indenting the cover by delta: the contacts sensed at r_f from the tip centres
    # are d - 2 delta apart, along the face normal
    from tactstiff.params import SIMULATION as M

    trials = simulation.make_trials("none", noise=False)
    s = simulation.grasped_state(trials, 0.0)
    delta = M.grasp_force / M.contact_stiffness
    r12 = simulation.controller.sensed_contact_separation(s.tip, 0.0, 0.0, M.tip_radius)
    np.testing.assert_allclose(r12[:, 0], [M.handle_width - 2 * delta, 0.0], atol=1e-12)
    # with the exact contact vector the small-displacement model is the rolling model
    rng = np.random.default_rng(0)
    tip = s.tip + rng.normal(0, 1e-3, (2, 2, 4))
    vel = rng.normal(0, 1e-2, (2, 2, 4))
    theta = rng.normal(0, 0.05, 4)
    n = np.array([np.cos(theta), np.sin(theta)])
    span = tip[1] - tip[0]
    exact = span - (np.sum(span * n, axis=0) - M.handle_width) * n
    np.testing.assert_allclose(
        simulation.controller.small_displacement_rotation(exact, vel),
        simulation.rolling_rate(tip, vel, theta, M.handle_width),
        rtol=1e-12,
    )


def test_scheme_b_does_not_know_the_width_and_c_does():
    from dataclasses import replace

    m, trials, s, c, normal, pm = _held(["tactile_interpolated", "model"], 1.0)
    for j in range(1, 26):  # frame 0 delivered at tick 20; the peg rolls upright meanwhile
        _tick(j, m, trials, s, c, normal, pm)
    from tactstiff.simulation import physics

    p, mu = pm
    physics.advance_state(s, round(1 / (m.dt * HAND.servo_rate)), c.command, mu, p, normal)
    wide = replace(m, handle_width=1.3 * m.handle_width)
    out = []
    for model in (m, wide):  # the same tick, the controller told another width
        sc, cc = s.copy(), c.take(np.arange(trials.n))
        est, _, _ = simulation.controller.controller_tick(
            26, 26 / HAND.servo_rate, sc, normal.copy(), cc, trials, [None] * 2, model
        )
        out.append((est, cc.command))
    assert out[0][0][0] == out[1][0][0]  # (b): estimate and command unchanged
    np.testing.assert_array_equal(out[0][1][..., 0], out[1][1][..., 0])
    assert out[0][0][1] != out[1][0][1]  # (c): its rolling model uses the width


def test_vectorised_read_out_is_the_sensors_read_out():
    from tactstiff import tactile

    sensor = tactile.default_sensor(2)
    frame = tactile.ideal_frame(1.3, 0.0, 2.5)
    z = np.random.default_rng(7).standard_normal(frame.shape)
    expected = tactile.correct(tactile.read_raw(frame, sensor, rng=7), sensor)
    np.testing.assert_array_equal(simulation.controller.read_frames(frame, sensor, z), expected)
    quiet = simulation.controller.read_frames(frame, sensor, None)
    np.testing.assert_array_equal(
        quiet, tactile.correct(tactile.read_raw(frame, sensor, noise=False), sensor)
    )
