"""Object stiffness controller of the planar hand at the 500 Hz servo rate (Sec. 3.1, 5.1-5.2).

Cartesian object stiffness control, eq 7, with the grasp force as the 4th wrench component
(``dx_obj[3] = 1``) and gravity compensation; tip forces from the grasp map of
:mod:`tactstiff.grasp` (eq 4). The object location ``x_obj = g(f(q))`` (eq 6) comes from one
of the :class:`~.sensing.Sensing` schemes; the tactile ones render and localise
:mod:`tactstiff.tactile` frames at the scan rate and receive them after
``tactile_latency_frames`` frames.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .. import grasp, tactile
from ..params import FINGERTIP, HAND, SIMULATION, TACTILE_ARRAY, SimulationModel
from .physics import State, theta_from_clockwise_deg
from .sensing import SENSING, Sensing, filter_gain, frame_due, is_tactile

if TYPE_CHECKING:
    from .scenario import Trials

__all__ = [
    "FINAL_HOLD",
    "SENSING",
    "ControllerState",
    "Mode",
    "Phases",
    "Sensing",
    "approach_half_span",
    "controller_tick",
    "desired_trajectory",
    "phase_times",
    "rolling_rate",
]

FINAL_HOLD = 0.5
"""Hold after the rotation to the end of the Sec. 5.1 scenario, s (the window over which
:func:`~.scenario.tracking_error_deg` measures the error left for the insertion)."""


class Mode(IntEnum):
    """Controller mode of a trial."""

    STOPPED = -1
    """Stopped after its motion diverged: no command."""

    APPROACH = 0
    """Fingers closing on position targets (before both tips touch)."""

    GRASP = 1
    """Object stiffness control (eq 7) after both tips touch (Sec. 5.1)."""


def _cross(r, f):
    return r[0] * f[1] - r[1] * f[0]


def _smoothstep(x):
    """0 -> 1 cosine ramp on [0, 1], clipped outside."""
    return 0.5 * (1 - np.cos(np.pi * np.clip(x, 0.0, 1.0)))


@dataclass(frozen=True)
class Phases:
    """Times of the Sec. 5.1 scenario's phases after the grasp closes, s.

    The grasp force rises and the grasp settles until ``lift_start``; the lift runs to
    ``lift_end``; the hand holds for ``rotation_pause``; the rotation runs from
    ``rotation_start`` to ``rotation_end``; the run ends :data:`FINAL_HOLD` later at ``end``.
    Each is a float or an array like the grasp time it was built from.
    """

    grasp: float | np.ndarray
    lift_start: float | np.ndarray
    lift_end: float | np.ndarray
    rotation_start: float | np.ndarray
    rotation_end: float | np.ndarray
    end: float | np.ndarray


def phase_times(t_grasp: float | np.ndarray = 0.0, m: SimulationModel = SIMULATION) -> Phases:
    """The phases of :func:`desired_trajectory` for a grasp that closed at ``t_grasp``.

    Parameters
    ----------
    t_grasp : float or array
        Time of the switch to stiffness control, s.
    m : SimulationModel
        Trajectory timing (``settle_time``, ``lift_time``, ``rotation_pause``,
        ``rotation_time``).

    Returns
    -------
    Phases
    """
    lift_start = t_grasp + m.settle_time
    lift_end = lift_start + m.lift_time
    rotation_start = lift_end + m.rotation_pause
    rotation_end = rotation_start + m.rotation_time
    return Phases(
        t_grasp, lift_start, lift_end, rotation_start, rotation_end, rotation_end + FINAL_HOLD
    )


def desired_trajectory(
    t_since_grasp: ArrayLike, theta_at_grasp: ArrayLike, m: SimulationModel = SIMULATION
) -> tuple[np.ndarray, np.ndarray]:
    """Desired CC lift and orientation after the grasp switch (Sec. 5.1).

    Hold the grasp orientation while the grasp force rises (``settle_time``); then lift by
    ``lift_height`` and, over the same time, turn the desired orientation to vertical; hold
    ``rotation_pause``; then rotate 0 -> +A -> -A -> 0 (clockwise first) in
    ``rotation_time`` (the phases of :func:`phase_times`).

    Parameters
    ----------
    t_since_grasp : array_like
        Time since the switch to stiffness control, s.
    theta_at_grasp : array_like
        Desired orientation held at the switch, rad, counter-clockwise.
    m : SimulationModel
        Trajectory parameters.

    Returns
    -------
    lift : numpy.ndarray
        Desired lift of the centre of compliance, m.
    theta : numpy.ndarray
        Desired orientation, rad, counter-clockwise.
    """
    t = np.asarray(t_since_grasp, dtype=float)
    lift_phase = (t - m.settle_time) / m.lift_time
    lift = m.lift_height * _smoothstep(lift_phase)
    theta = theta_at_grasp * (1 - _smoothstep(lift_phase))
    t_rot = (t - m.settle_time - m.lift_time - m.rotation_pause) / m.rotation_time
    amp = theta_from_clockwise_deg(m.rotation_amplitude_deg)  # clockwise first
    theta = theta + amp * np.where(
        t_rot < 0.25,
        _smoothstep(4 * t_rot),
        np.where(
            t_rot < 0.75,
            1 - 2 * _smoothstep(2 * (t_rot - 0.25)),
            -1 + _smoothstep(4 * (t_rot - 0.75)),
        ),
    )
    return lift, theta


def approach_half_span(
    t: float | np.ndarray, m: SimulationModel = SIMULATION
) -> float | np.ndarray:
    """Target distance of each tip centre from the fingers' midline during the approach, m.

    The fingers start ``approach_gap`` clear of the centred handle (``t = 0``) and close at
    ``approach_speed`` (Sec. 5.1).

    Parameters
    ----------
    t : float or array
        Time since the start of the run, s.
    m : SimulationModel
        Geometry and approach parameters.

    Returns
    -------
    float or numpy.ndarray
    """
    return m.handle_width / 2 + m.tip_radius + m.approach_gap - m.approach_speed * t


@dataclass
class ControllerState:
    """Controller memory, arrays over trials (angles in rad, counter-clockwise).

    Attributes
    ----------
    mode : (N,) int array
        :class:`Mode` of each trial.
    t_switch : (N,) array
        Time of the switch to stiffness control, s (inf before).
    des : (3, N) array
        CC x, CC y and orientation at the switch.
    des_pending : (N,) bool array
        Grasped, waiting for the first frame to set the desired tilt.
    theta_est : (N,) array
        Last estimate (its contacts give ``r12`` for the rolling model).
    rolled : (N,) array
        Integrated rolling angle from the joint velocities (the rolling model).
    pipeline : (latency, 2, N) array
        Scanned, not yet delivered: sensed orientation and rolled angle at the scan.
    held : (2, N) array
        Delivered tactile orientation and the rolled angle at its scan time.
    have_frame : (N,) bool array
        Whether a frame has been delivered.
    filtered : (N,) array
        One-pole filtered tactile orientation (scheme (a)).
    model_offset : (N,) array
        ``theta - rolled``: from the grasp (no tactile) or the first frame (scheme (c)).
    model_ready : (N,) bool array
        Whether ``model_offset`` is set.
    command : (2, 2, N) array
        Finger forces, N.
    """

    mode: np.ndarray
    t_switch: np.ndarray
    des: np.ndarray
    des_pending: np.ndarray
    theta_est: np.ndarray
    rolled: np.ndarray
    pipeline: np.ndarray
    held: np.ndarray
    have_frame: np.ndarray
    filtered: np.ndarray
    model_offset: np.ndarray
    model_ready: np.ndarray
    command: np.ndarray

    @classmethod
    def start(cls, n: int, latency: int) -> ControllerState:
        """Memory of ``n`` trials in the approach, with ``latency`` frames of delay.

        Parameters
        ----------
        n : int
            Number of trials.
        latency : int
            Frames between a scan and its delivery to the controller.

        Returns
        -------
        ControllerState
        """
        z = np.zeros(n)
        return cls(
            mode=np.full(n, int(Mode.APPROACH)),
            t_switch=np.full(n, np.inf),
            des=np.zeros((3, n)),
            des_pending=np.zeros(n, bool),
            theta_est=z.copy(),
            rolled=z.copy(),
            pipeline=np.full((latency, 2, n), np.nan),
            held=np.zeros((2, n)),
            have_frame=np.zeros(n, bool),
            filtered=z.copy(),
            model_offset=z.copy(),
            model_ready=np.zeros(n, bool),
            command=np.zeros((2, 2, n)),
        )


def rolling_rate(
    tip: np.ndarray, tip_vel: np.ndarray, theta: ArrayLike, width: float
) -> np.ndarray:
    """Object angular velocity if both contacts roll without slipping (rad/s).

    The tips translate, so the object's material points at the contacts move with the tip
    centres: ``omega = (r12 x (v2 - v1)) / |r12|^2``, ``r12 = p2 - p1`` the vector between the
    contacts. With the face normal ``n(theta)`` through both tip centres and the known width
    ``d``, ``r12 = (c2 - c1) - ((c2 - c1).n - d) n``. For level tips and a square object
    ``|r12| = d`` while the tip centres are ``d + 2 r_f`` apart, so the object turns
    ``(d + 2 r_f) / d`` times faster than the line between the tips.

    Parameters
    ----------
    tip, tip_vel : (finger, xy, N) arrays
        Tip centres (m) and their velocities (m/s).
    theta : array_like
        Estimated object orientation, rad, counter-clockwise.
    width : float
        Handle width ``d``, m.

    Returns
    -------
    numpy.ndarray
        Shape ``(N,)``.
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
    arc_mm = tactile.arc_mm_of_angle_rad(np.clip(theta[idx], -1.5, 1.5), FINGERTIP)
    noisy = trials.noise[idx]
    for tip in range(2):
        sensor = tactile.default_sensor(tip + 1)
        frames = np.empty((idx.size, TACTILE_ARRAY.rows, TACTILE_ARRAY.cols))
        if (~noisy).any():
            frames[~noisy] = tactile.render_frame(
                arc_mm[~noisy], 0.0, normal[tip, idx[~noisy]], noise=False
            )
        for k in np.flatnonzero(noisy):
            frames[k] = tactile.render_frame(
                arc_mm[k], 0.0, normal[tip, idx[k]], rng=gens[idx[k]], sensor=sensor
            )
        est = tactile.locate_thresholded_centroid(frames)
        out[tip] = np.where(est.found, np.radians(est.angle_deg), np.nan)
    return out


def _scan_and_deliver(tick, s, normal, c: ControllerState, trials, gens):
    """Scan the arrays that are due and deliver frames after the latency (Sec. 5.2)."""
    due = np.flatnonzero(is_tactile(trials.sensing) & frame_due(tick, trials.tactile_rate))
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


def controller_tick(
    tick: int,
    t: float,
    s: State,
    normal: np.ndarray,
    c: ControllerState,
    trials: Trials,
    gens: list,
    m: SimulationModel,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One 500 Hz servo tick: sense, estimate the object location (eq 6), command (eq 7).

    Updates ``c`` in place, its ``command`` the finger forces for the next servo period.

    Parameters
    ----------
    tick : int
        Servo tick index.
    t : float
        Time of the tick, s.
    s : State
        Mechanical state (the joint encoders and forward kinematics give the tips exactly).
    normal : (2, N) array
        The fingertip force sensors (tip normal forces), used to detect contact and as the
        load of the tactile frames.
    c : ControllerState
        Controller memory, updated in place.
    trials : Trials
        Per-trial sensing scheme, gain and tactile rate.
    gens : list
        One :class:`numpy.random.Generator` per noisy tactile trial, None for the others.
    m : SimulationModel
        Controller parameters.

    Returns
    -------
    theta_est : numpy.ndarray
        Orientation estimate, rad, counter-clockwise.
    theta_des : numpy.ndarray
        Desired orientation (the estimate during the approach).
    lift : numpy.ndarray
        Desired lift, m (0 during the approach).
    """
    tips, tip_vel = s.tip, s.tip_vel  # joint encoders + forward kinematics: exact
    line = tips[1] - tips[0]
    beta = np.arctan2(line[1], line[0])  # tilt of the line between the tip centres
    roll_rate = rolling_rate(tips, tip_vel, c.theta_est, m.handle_width)
    c.rolled += roll_rate / HAND.servo_rate

    _scan_and_deliver(tick, s, normal, c, trials, gens)
    c.filtered += filter_gain() * (c.held[0] - c.filtered) * c.have_frame
    interpolated = c.held[0] + c.rolled - c.held[1]
    # rolling model (no tactile and scheme (c)): orientation = offset + rolled angle. Without
    # touch the offset assumes contact at phi = 0 when the grasp closes (Sec. 5.1); scheme (c)
    # takes it from the first tactile frame after the grasp.
    code = trials.sensing
    closing = (normal > m.contact_threshold).all(axis=0) & (c.mode == Mode.APPROACH)
    start_none = (code == Sensing.NONE) & closing
    start_touch = (code == Sensing.MODEL) & (c.mode == Mode.GRASP) & c.have_frame & ~c.model_ready
    c.model_offset = np.where(start_none, beta - c.rolled, c.model_offset)
    c.model_offset = np.where(start_touch, c.held[0] - c.held[1], c.model_offset)
    c.model_ready |= start_none | start_touch
    rolling_model = np.where(c.model_ready, c.model_offset + c.rolled, beta)

    perfect = code == Sensing.PERFECT
    theta_est = np.select(
        [code == Sensing.TACTILE_FILTERED, code == Sensing.TACTILE_INTERPOLATED, perfect],
        [
            np.where(c.have_frame, c.filtered, beta),
            np.where(c.have_frame, interpolated, beta),
            s.theta,
        ],
        rolling_model,
    )
    theta_rate = np.where(perfect, s.omega, roll_rate)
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
    c.mode = np.where(both, int(Mode.GRASP), c.mode)
    # tactile schemes hold the first sensed grasp orientation (Sec. 5.1, Fig. 6)
    c.des_pending |= both & is_tactile(code) & ~c.have_frame & m.hold_grasp_orientation
    late = c.des_pending & c.have_frame
    c.des[2, late] = theta_est[late]
    c.des_pending &= ~late

    grasping = c.mode == Mode.GRASP
    since = np.where(grasping, t - c.t_switch, 0.0)
    lift, theta_des = desired_trajectory(since, c.des[2], m)
    rise = np.clip(since / m.grasp_rise_time, 0.0, 1.0)
    wrench = np.array(
        [
            m.k_xy * (c.des[0] - cc[0]) - m.b_xy * cc_vel[0],
            m.k_xy * (c.des[1] + lift - cc[1]) - m.b_xy * cc_vel[1] + m.peg_mass * m.gravity,
            trials.k_theta * (theta_des - theta_est) - m.b_theta * theta_rate,
            m.contact_threshold + (m.grasp_force - m.contact_threshold) * rise,
        ]
    )  # eq 7 with grasp-force and gravity compensation
    f_tip = grasp.tip_forces(wrench.T, p1.T, p2.T, cc.T).T.reshape(2, 2, -1)  # eq 4

    # approach: both fingers close on position targets at the approach speed
    half = approach_half_span(t, m)
    target = np.array([[-half, m.grasp_height], [half, m.grasp_height]])[..., None]
    approach = m.approach_kp * (target - tips) - m.approach_kd * tip_vel
    c.command = np.where(grasping, f_tip, approach)
    c.command[:, 1] += m.finger_mass * m.gravity
    c.command[..., c.mode == Mode.STOPPED] = 0.0  # trials stopped after diverging
    return theta_est, np.where(grasping, theta_des, theta_est), np.where(grasping, lift, 0.0)
