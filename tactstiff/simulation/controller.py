"""Object stiffness controller of the planar hand at the 500 Hz servo rate (Sec. 3.1, 5.1-5.2).

Cartesian object stiffness control, eq 7, with the grasp force as the 4th wrench component
(``dx_obj[3] = 1``) and gravity compensation; tip forces from the grasp map of
:mod:`tactstiff.grasp` (eq 4). The object location ``x_obj = g(f(q))`` (eq 6) comes from one
of the :data:`SENSING` schemes; the tactile ones render and localise :mod:`tactstiff.tactile`
frames at the scan rate and receive them after ``tactile_latency_frames`` frames.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import grasp, tactile
from ..params import FINGERTIP, HAND, SIMULATION, TACTILE_ARRAY, SimulationModel

SENSING = {
    "none": 0,  # no tactile: rolling model started at phi = 0 when the grasp closes (Sec. 5.1)
    "tactile_filtered": 1,  # (a) scanned centroid, one-pole 100 Hz filter (Sec. 5.2)
    "tactile_interpolated": 2,  # (b) scanned samples + small-displacement rolling model
    "model": 3,  # (c) rolling kinematics from joint velocities, offset from the first touch
    "perfect": 4,  # true contact locations (reference)
}
"""Sensing schemes for the controller's contact and object-orientation estimate."""

APPROACH, GRASP = 0, 1


def _cross(r, f):
    return r[0] * f[1] - r[1] * f[0]


def _smoothstep(x):
    """0 -> 1 cosine ramp on [0, 1], clipped outside."""
    return 0.5 * (1 - np.cos(np.pi * np.clip(x, 0.0, 1.0)))


def desired_trajectory(t_since_grasp, theta_at_grasp, m: SimulationModel = SIMULATION):
    """Desired CC lift (m) and orientation (rad, counter-clockwise) after the grasp switch.

    Hold the grasp orientation while the grasp force rises (``settle_time``); then lift by
    ``lift_height`` and, over the same time, turn the desired orientation to vertical; hold a
    quarter second; then rotate 0 -> +A -> -A -> 0 (clockwise first) in ``rotation_time``.
    """
    t = np.asarray(t_since_grasp, dtype=float)
    lift_phase = (t - m.settle_time) / m.lift_time
    lift = m.lift_height * _smoothstep(lift_phase)
    theta = theta_at_grasp * (1 - _smoothstep(lift_phase))
    t_rot = (t - m.settle_time - m.lift_time - 0.25) / m.rotation_time
    amp = -np.radians(m.rotation_amplitude_deg)  # clockwise positive at the interface
    theta = theta + amp * np.where(
        t_rot < 0.25, _smoothstep(4 * t_rot),
        np.where(t_rot < 0.75, 1 - 2 * _smoothstep(2 * (t_rot - 0.25)),
                 -1 + _smoothstep(4 * (t_rot - 0.75)))
    )  # fmt: skip
    return lift, theta


@dataclass
class ControllerState:
    """Controller memory, arrays over trials (angles in rad, counter-clockwise)."""

    mode: np.ndarray
    t_switch: np.ndarray
    des: np.ndarray  # CC x, CC y, orientation at the switch
    des_pending: np.ndarray  # grasped, waiting for the first frame to set the desired tilt
    theta_est: np.ndarray  # last estimate (its contacts give r12 for the rolling model)
    rolled: np.ndarray  # integrated rolling angle from joint velocities (the model)
    pipeline: np.ndarray  # scanned, not yet delivered: (latency, [tilt, rolled], N)
    held: np.ndarray  # delivered tactile orientation; rolled angle at its scan time (2, N)
    have_frame: np.ndarray
    filtered: np.ndarray  # one-pole filtered tactile orientation (scheme a)
    model_offset: np.ndarray  # theta - rolled from the first frame after the grasp (scheme c)
    model_ready: np.ndarray
    command: np.ndarray  # finger forces (2, 2, N)

    @classmethod
    def start(cls, n: int, latency: int) -> ControllerState:
        z = np.zeros(n)
        return cls(
            mode=np.full(n, APPROACH), t_switch=np.full(n, np.inf), des=np.zeros((3, n)),
            des_pending=np.zeros(n, bool), theta_est=z.copy(), rolled=z.copy(),
            pipeline=np.full((latency, 2, n), np.nan), held=np.zeros((2, n)),
            have_frame=np.zeros(n, bool), filtered=z.copy(), model_offset=z.copy(),
            model_ready=np.zeros(n, bool), command=np.zeros((2, 2, n)),
        )  # fmt: skip


def rolling_rate(tip, tip_vel, theta, width):
    """Object angular velocity if both contacts roll without slipping (rad/s).

    The tips translate, so the object's material points at the contacts move with the tip
    centres: ``omega = (r12 x (v2 - v1)) / |r12|^2``, ``r12 = p2 - p1`` the vector between the
    contacts. With the face normal ``n(theta)`` through both tip centres and the known width
    ``d``, ``r12 = (c2 - c1) - ((c2 - c1).n - d) n``. For level tips and a square object
    ``|r12| = d`` while the tip centres are ``d + 2 r_f`` apart, so the object turns
    ``(d + 2 r_f) / d`` times faster than the line between the tips.
    """
    n = np.array([np.cos(theta), np.sin(theta)])
    span = tip[1] - tip[0]
    r12 = span - (np.sum(span * n, axis=0) - width) * n
    return _cross(r12, tip_vel[1] - tip_vel[0]) / np.sum(r12 * r12, axis=0)


def _tactile_scan(theta, normal, trials, gens, idx) -> np.ndarray:
    """Render and localise frames on both tips for trials ``idx``: sensed angles, rad (2, k).

    Noise-free trials are rendered in one vectorised call; a noisy trial draws from its own
    generator so its result does not depend on the rest of the batch.
    """
    out = np.full((2, idx.size), np.nan)
    # a flat face touches each round tip at the face-normal angle: theta on both (Sec. 3.3)
    arc_mm = np.clip(theta[idx], -1.5, 1.5) * FINGERTIP.sensor_radius * 1e3
    noisy = trials.noise[idx]
    for tip in range(2):
        sensor = tactile.default_sensor(tip + 1)
        frames = np.empty((idx.size, TACTILE_ARRAY.rows, TACTILE_ARRAY.cols))
        if (~noisy).any():
            frames[~noisy] = tactile.render_frame(
                arc_mm[~noisy], 0.0, normal[tip, idx[~noisy]], noise=False
            )
        for k in np.flatnonzero(noisy):
            frames[k] = tactile.render_frame(arc_mm[k], 0.0, normal[tip, idx[k]],
                                             rng=gens[idx[k]], sensor=sensor)  # fmt: skip
        est = tactile.locate_thresholded_centroid(frames)
        out[tip] = np.where(est.found, np.radians(est.angle_deg), np.nan)
    return out


def _scan_and_deliver(tick, s, normal, c: ControllerState, trials, gens):
    """Scan the arrays that are due and deliver frames after the latency (Sec. 5.2)."""
    # a scan is due at the first servo tick at or after each frame time k / rate
    frames_now = np.floor(tick * trials.tactile_rate / HAND.servo_rate + 1e-9)
    frames_before = np.floor((tick - 1) * trials.tactile_rate / HAND.servo_rate + 1e-9)
    tactile_trials = (trials.sensing >= 1) & (trials.sensing <= 3)
    due = np.flatnonzero(tactile_trials & ((frames_now > frames_before) | (tick == 0)))
    if not due.size:
        return
    angles = _tactile_scan(s.theta, normal, trials, gens, due)
    ok = np.isfinite(angles).all(axis=0)
    theta = np.full(due.size, np.nan)
    theta[ok] = np.radians(
        tactile.orientation_from_touch(
            np.degrees(angles[0, ok]), np.degrees(angles[1, ok]), angle_sigma_deg=0.0
        ).xi_deg
    )
    sample = np.array([theta, c.rolled[due]])
    if c.pipeline.shape[0]:
        delivered = c.pipeline[0][:, due]
        c.pipeline[:-1, :, due] = c.pipeline[1:, :, due]
        c.pipeline[-1, :, due] = sample.T
    else:
        delivered = sample
    ok = np.isfinite(delivered[0])
    upd = due[ok]
    first = upd[~c.have_frame[upd]]
    c.held[:, upd] = delivered[:2, ok]
    c.have_frame[upd] = True
    c.filtered[first] = c.held[0, first]  # start the filter at the first reading


def controller_tick(tick, t, s, normal, c: ControllerState, trials, gens, m: SimulationModel):
    """One 500 Hz servo tick: sense, estimate the object location (eq 6), command (eq 7).

    ``normal`` (2, N): the fingertip force sensors (tip normal forces), used to detect contact
    and as the load of the tactile frames. Updates ``c`` in place; returns the orientation
    estimate, the desired orientation and the desired lift.
    """
    tips, tip_vel = s.tip, s.tip_vel  # joint encoders + forward kinematics: exact
    line = tips[1] - tips[0]
    beta = np.arctan2(line[1], line[0])  # tilt of the line between the tip centres
    roll_rate = rolling_rate(tips, tip_vel, c.theta_est, m.handle_width)
    c.rolled += roll_rate / HAND.servo_rate

    _scan_and_deliver(tick, s, normal, c, trials, gens)
    alpha = 1 - np.exp(-2 * np.pi * TACTILE_ARRAY.centroid_filter_cutoff / HAND.servo_rate)
    c.filtered += alpha * (c.held[0] - c.filtered) * c.have_frame
    interpolated = c.held[0] + c.rolled - c.held[1]
    # rolling model (schemes none and c): orientation = offset + rolled angle. Without touch
    # the offset assumes contact at phi = 0 when the grasp closes (Sec. 5.1); scheme (c)
    # takes it from the first tactile frame after the grasp.
    code = trials.sensing
    closing = (normal > m.contact_threshold).all(axis=0) & (c.mode == APPROACH)
    start_none = (code == 0) & closing
    start_touch = (code == 3) & (c.mode == GRASP) & c.have_frame & ~c.model_ready
    c.model_offset = np.where(start_none, beta - c.rolled, c.model_offset)
    c.model_offset = np.where(start_touch, c.held[0] - c.held[1], c.model_offset)
    c.model_ready |= start_none | start_touch
    rolling_model = np.where(c.model_ready, c.model_offset + c.rolled, beta)

    theta_est = np.select(
        [code == 1, code == 2, code == 4],
        [np.where(c.have_frame, c.filtered, beta), np.where(c.have_frame, interpolated, beta),
         s.theta],
        rolling_model,
    )  # fmt: skip
    theta_rate = np.where(code == 4, s.omega, roll_rate)
    c.theta_est = theta_est
    # contacts where the estimated face normal passes through each tip centre (Sec. 2)
    face_normal = np.array([np.cos(theta_est), np.sin(theta_est)])
    p1 = tips[0] + m.tip_radius * face_normal
    p2 = tips[1] - m.tip_radius * face_normal
    cc = (p1 + p2) / 2  # CC symmetrically between the tips (Sec. 3.2)
    cc_vel = (tip_vel[0] + tip_vel[1]) / 2

    # contact detection by the fingertip force sensors; switch to stiffness control
    both = closing
    c.t_switch = np.where(both, t, c.t_switch)
    c.des[:, both] = np.vstack([cc[:, both], theta_est[both][None]])
    c.mode = np.where(both, GRASP, c.mode)
    # tactile schemes hold the first sensed grasp orientation (Sec. 5.1, Fig. 6)
    tactile_trials = (code >= 1) & (code <= 3)
    c.des_pending |= both & tactile_trials & ~c.have_frame & m.hold_grasp_orientation
    late = c.des_pending & c.have_frame
    c.des[2, late] = theta_est[late]
    c.des_pending &= ~late

    grasping = c.mode == GRASP
    since = np.where(grasping, t - c.t_switch, 0.0)
    lift, theta_des = desired_trajectory(since, c.des[2], m)
    rise = np.clip(since / m.grasp_rise_time, 0.0, 1.0)
    wrench = np.array([
        m.k_xy * (c.des[0] - cc[0]) - m.b_xy * cc_vel[0],
        m.k_xy * (c.des[1] + lift - cc[1]) - m.b_xy * cc_vel[1] + m.peg_mass * m.gravity,
        trials.k_theta * (theta_des - theta_est) - m.b_theta * theta_rate,
        m.contact_threshold + (m.grasp_force - m.contact_threshold) * rise,
    ])  # eq 7 with grasp-force and gravity compensation  # fmt: skip
    f_tip = grasp.tip_forces(wrench.T, p1.T, p2.T, cc.T).T.reshape(2, 2, -1)  # eq 4

    # approach: both fingers close on position targets at the approach speed
    half = m.handle_width / 2 + m.tip_radius + m.approach_gap - m.approach_speed * t
    target = np.array([[-half, m.grasp_height], [half, m.grasp_height]])[..., None]
    approach = m.approach_kp * (target - tips) - m.approach_kd * tip_vel
    c.command = np.where(grasping, f_tip, approach)
    c.command[:, 1] += m.finger_mass * m.gravity
    c.command[..., c.mode < 0] = 0.0  # trials stopped after diverging
    return theta_est, np.where(grasping, theta_des, theta_est), np.where(grasping, lift, 0.0)
