"""Object stiffness controller of the planar hand at the 500 Hz servo rate (Sec. 3.1, 5.1-5.2).

Cartesian object stiffness control, eq 7, with the grasp force as the 4th wrench component
(``dx_obj[3] = 1``) and gravity compensation; tip forces from the grasp map of
:mod:`tactstiff.grasp` (eq 4). The object location ``x_obj = g(f(q))`` (eq 6) comes from one
of the :class:`~.sensing.Sensing` schemes. The tactile ones read the arrays row by row at the
scan rate (:class:`~.sensing.ScanTiming`: each row rendered from the contact at its own read
time), localise the finished frame (:mod:`tactstiff.tactile`) and receive it
``tactile_latency_frames`` frame periods after its scan started. Scheme (a) filters the sensed
orientation; scheme (b) moves the last frame on with the width-free small-displacement model
(:func:`small_displacement_rotation` with :func:`sensed_contact_separation`); scheme (c)
integrates the rolling model with the known width (:func:`rolling_rate`) from the first frame.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from enum import IntEnum
from functools import cache
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .. import grasp, tactile
from .. import validation as v
from ..params import SimulationModel, TactileArray
from ..setup import current
from ..tactile.sensor import line_contact_frames
from .physics import (
    DIVERGED_TILT_RAD,
    POSITION_LIMIT_M,
    State,
    check_model,
    scalar,
    theta_from_clockwise_deg,
)
from .sensing import SCAN, SENSING, ScanTiming, Sensing, filter_gain, frame_due, is_tactile

if TYPE_CHECKING:
    from .trials import Trials

__all__ = [
    "FINAL_HOLD",
    "FRAME_FIELDS",
    "SENSING",
    "ControllerState",
    "Mode",
    "Phases",
    "Sensing",
    "approach_half_span",
    "controller_tick",
    "desired_trajectory",
    "phase_times",
    "read_frames",
    "rolling_rate",
    "sensed_contact_separation",
    "small_displacement_rotation",
]

THETA_LIMIT = np.pi / 4
"""Largest orientation from vertical the controller's public functions accept, rad: the
(-45, 45) deg tilts of the grasp (beyond, the peg leans on a finger's edge)."""

TIME_LIMIT_S = 1e6
"""Largest time (either side of the grasp) :func:`desired_trajectory` accepts, s: far beyond
any run (at most ten minutes), and small enough that the phase arithmetic cannot overflow."""

TIP_SPEED_LIMIT = 1e3
"""Largest tip speed (or displacement) :func:`rolling_rate` accepts, m/s (m)."""

WIDTH_RANGE_M = (1e-4, 1.0)
"""Handle widths :func:`rolling_rate` accepts, m: 0.1 mm to 1 m."""

SQUEEZE_SETTLE_S = 0.1
"""Time after the grasp closes by which the squeeze slide has settled, s: the peg slides from
14 to 7 deg within 0.05 s of the switch at the 4 ms force rise (Figure 5's run); 0.1 s leaves
a margin. A tactile scheme takes its desired orientation from the first frame scanned wholly
after it (:func:`latch_delay`), so the desired is an orientation the peg can hold."""


def latch_delay(tactile_rate: float | np.ndarray, latency_frames: float) -> float | np.ndarray:
    """Time after the grasp closes at which the delivered frame was scanned wholly after the
    squeeze settled: ``SQUEEZE_SETTLE_S + (latency + 1) / rate`` (a frame is scanned over
    one period and delivered ``latency`` periods later), s."""
    return SQUEEZE_SETTLE_S + (latency_frames + 1) / tactile_rate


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


def phase_times(t_grasp: float | np.ndarray = 0.0, m: SimulationModel | None = None) -> Phases:
    """The phases of :func:`desired_trajectory` for a grasp that closed at ``t_grasp``.

    Parameters
    ----------
    t_grasp : float or array
        Time of the switch to stiffness control, s: finite and >= 0.
    m : SimulationModel, optional
        Trajectory timing (``settle_time``, ``lift_time``, ``rotation_pause``,
        ``rotation_time``; default: the setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    Phases

    Raises
    ------
    ValueError, TypeError
        Naming ``t_grasp`` (NaN, infinite or negative) or ``m`` (not a model).
    """
    m = current().simulation if m is None else m
    check_model("m", m)
    return unchecked_phase_times(v.scalar_or_array(v.nonnegative("t_grasp", t_grasp)), m)


def unchecked_phase_times(t_grasp: float | np.ndarray, m: SimulationModel) -> Phases:
    """:func:`phase_times` without the checks: an infinite ``t_grasp`` (a trial of a run
    whose grasp never closed) gives infinite phases.

    Parameters
    ----------
    t_grasp : float or array
        Time of the switch to stiffness control, s.
    m : SimulationModel
        Trajectory timing.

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
    t_since_grasp: ArrayLike, theta_at_grasp: ArrayLike, m: SimulationModel | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Desired CC lift and orientation after the grasp switch (Sec. 5.1).

    Hold the grasp orientation while the grasp force rises (``settle_time``); then lift by
    ``lift_height`` and, over the same time, turn the desired orientation to vertical; hold
    ``rotation_pause``; then rotate 0 -> +A -> -A -> 0 (clockwise first) in
    ``rotation_time`` (the phases of :func:`phase_times`).

    Parameters
    ----------
    t_since_grasp : array_like
        Time since the switch to stiffness control, s, within -+:data:`TIME_LIMIT_S` (before
        the switch the grasp orientation is held).
    theta_at_grasp : array_like
        Desired orientation held at the switch, rad, counter-clockwise, strictly between
        -pi/4 and pi/4 (the (-45, 45) deg tilts of the grasp). Broadcast with
        ``t_since_grasp``.
    m : SimulationModel, optional
        Trajectory parameters (default: the setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    lift : numpy.ndarray
        Desired lift of the centre of compliance, m (shaped as ``t_since_grasp``).
    theta : numpy.ndarray
        Desired orientation, rad, counter-clockwise (the two arguments broadcast).

    Raises
    ------
    ValueError, TypeError
        Naming the argument: NaN or infinity, an orientation out of range, shapes that do
        not broadcast (both named), ``m`` not a model.
    """
    m = current().simulation if m is None else m
    check_model("m", m)
    t = v.in_closed_interval("t_since_grasp", t_since_grasp, -TIME_LIMIT_S, TIME_LIMIT_S)
    theta = v.in_open_interval("theta_at_grasp", theta_at_grasp, -THETA_LIMIT, THETA_LIMIT)
    v.broadcast(t_since_grasp=t, theta_at_grasp=theta)
    return _desired_trajectory(t, theta, m)


def _desired_trajectory(
    t_since_grasp: ArrayLike, theta_at_grasp: ArrayLike, m: SimulationModel
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`desired_trajectory` without the checks (the controller's servo tick)."""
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
    t: float | np.ndarray, m: SimulationModel | None = None
) -> float | np.ndarray:
    """Target distance of each tip centre from the fingers' midline during the approach, m.

    The fingers start ``approach_gap`` clear of the centred handle (``t = 0``) and close at
    ``approach_speed`` (Sec. 5.1).

    Parameters
    ----------
    t : float or array
        Time since the start of the run, s.
    m : SimulationModel, optional
        Geometry and approach parameters (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    float or numpy.ndarray
    """
    m = current().simulation if m is None else m
    return m.handle_width / 2 + m.tip_radius + m.approach_gap - m.approach_speed * t


FRAME_FIELDS = ("theta", "r12_x", "r12_y", "tip1_x", "tip1_y", "tip2_x", "tip2_y", "rolled")
"""What a finished tactile frame gives the controller (rows of ``ControllerState.held``):
the sensed orientation (Sec. 3.3), the contact separation ``r12`` from the two sensed
contacts, the tip centres and the rolled angle at the frame's time stamp
(:meth:`~.sensing.ScanTiming.reference_offset`)."""

_F_THETA, _F_R12, _F_TIPS, _F_ROLLED = 0, slice(1, 3), slice(3, 7), 7


@cache
def _one_row(array: TactileArray) -> TactileArray:
    """One row of ``array``, centred on the arc origin (the scan renders row by row)."""
    return replace(array, rows=1)


_PREV_FIELDS = 8  # theta, normal 1, normal 2, tip1 x, y, tip2 x, y, rolled at the last tick
_P_THETA, _P_NORMAL, _P_TIPS, _P_ROLLED = 0, slice(1, 3), slice(3, 7), 7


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
        Rolling angle from the tip displacements each servo period (the rolling model).
    prev : (8, N) array
        At the last servo tick: true orientation, the two tip normal forces, the tip centres
        and ``rolled``, to place the rows read between two ticks (:class:`~.sensing.ScanTiming`)
        and to advance the rolling model by the tips' displacement.
    ticked : (N,) bool array
        Whether ``prev`` holds a servo tick (False before the first).
    rows : (2, 2, 2, R, N) array
        The frames being scanned (slot ``k % 2`` for frame ``k``): contact arc on the sensing
        layer (mm) and normal force (N) on each tip at the read time of each row.
    ref : (2, 5, N) array
        Tip centres and ``rolled`` at each scanned frame's time stamp.
    pipeline : (latency + 1, 8, N) array
        Finished frames (:data:`FRAME_FIELDS`) not yet delivered, slot ``k % (latency + 1)``.
    pipeline_frame : (latency + 1, N) int array
        Index of the frame in each pipeline slot (-1: empty).
    held : (8, N) array
        The last delivered frame (:data:`FRAME_FIELDS`).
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
    latency : int
        Frame periods from the start of a frame's scan to its delivery.
    scan : ScanTiming
        When the rows are read.
    """

    mode: np.ndarray
    t_switch: np.ndarray
    des: np.ndarray
    des_pending: np.ndarray
    theta_est: np.ndarray
    rolled: np.ndarray
    prev: np.ndarray
    ticked: np.ndarray
    rows: np.ndarray
    ref: np.ndarray
    pipeline: np.ndarray
    pipeline_frame: np.ndarray
    held: np.ndarray
    have_frame: np.ndarray
    filtered: np.ndarray
    model_offset: np.ndarray
    model_ready: np.ndarray
    command: np.ndarray
    latency: int = 1
    scan: ScanTiming = SCAN

    @classmethod
    def start(
        cls, n: int, latency: int, scan: ScanTiming = SCAN, rows: int | None = None
    ) -> ControllerState:
        """Memory of ``n`` trials in the approach, with ``latency`` frames of delay.

        Parameters
        ----------
        n : int
            Number of trials.
        latency : int
            Frame periods from the start of a frame's scan to its delivery to the controller
            (the model's ``tactile_latency_frames``); the scan must end by then.
        scan : ScanTiming
            When the rows are read (default :data:`~.sensing.SCAN`).
        rows : int, optional
            Rows of the tactile array (default: the array of the setup in force,
            :func:`tactstiff.setup.current`; the paper's 8).

        Returns
        -------
        ControllerState
        """
        rows = current().tactile_array.rows if rows is None else rows
        latency = int(latency)
        last_row = scan.row_offsets(rows)[-1]
        if latency < 0 or last_row > latency:
            raise ValueError(
                f"tactile latency must be >= 0 frames and the scan (rows read over "
                f"{scan.scan_fraction:g} of the frame) must end by the delivery (got {latency})"
            )
        z = np.zeros(n)
        return cls(
            mode=np.full(n, int(Mode.APPROACH)),
            t_switch=np.full(n, np.inf),
            des=np.zeros((3, n)),
            des_pending=np.zeros(n, bool),
            theta_est=z.copy(),
            rolled=z.copy(),
            prev=np.zeros((_PREV_FIELDS, n)),
            ticked=np.zeros(n, bool),
            rows=np.zeros((2, 2, 2, rows, n)),
            ref=np.zeros((2, 5, n)),
            pipeline=np.full((latency + 1, len(FRAME_FIELDS), n), np.nan),
            pipeline_frame=np.full((latency + 1, n), -1, dtype=np.int64),
            held=np.zeros((len(FRAME_FIELDS), n)),
            have_frame=np.zeros(n, bool),
            filtered=z.copy(),
            model_offset=z.copy(),
            model_ready=np.zeros(n, bool),
            command=np.zeros((2, 2, n)),
            latency=latency,
            scan=scan,
        )

    def take(self, index: ArrayLike) -> ControllerState:
        """The trials selected by ``index`` (a copy; for replicating a trial's memory).

        Parameters
        ----------
        index : array_like of int
            Trial indices, repeats allowed.

        Returns
        -------
        ControllerState
        """
        idx = np.atleast_1d(index)
        arrays = {
            f: np.array(getattr(self, f)[..., idx])
            for f in self.__dataclass_fields__
            if f not in ("latency", "scan")
        }
        return ControllerState(**arrays, latency=self.latency, scan=self.scan)


def rolling_rate(
    tip: np.ndarray, tip_vel: np.ndarray, theta: ArrayLike, width: float
) -> np.ndarray:
    """Object angular velocity if both contacts roll without slipping (rad/s; scheme (c)).

    The tips translate, so the object's material points at the contacts move with the tip
    centres: ``omega = (r12 x (v2 - v1)) / |r12|^2``, ``r12 = p2 - p1`` the vector between the
    contacts. With the face normal ``n(theta)`` through both tip centres and the known width
    ``d``, ``r12 = (c2 - c1) - ((c2 - c1).n - d) n``. For level tips and a square object
    ``|r12| = d`` while the tip centres are ``d + 2 r_f`` apart, so the object turns
    ``(d + 2 r_f) / d`` times faster than the line between the tips.

    Parameters
    ----------
    tip, tip_vel : (finger, xy, N) arrays
        Tip centres (m, each coordinate within :data:`~.physics.POSITION_LIMIT_M` of the
        origin) and their velocities (m/s, at most :data:`TIP_SPEED_LIMIT`), of one shape.
    theta : array_like
        Estimated object orientation, rad, counter-clockwise, strictly between -pi/4 and
        pi/4; a scalar or one per trial.
    width : float
        Handle width ``d``, m, in [:data:`WIDTH_RANGE_M`].

    Returns
    -------
    numpy.ndarray
        Shape ``(N,)``.

    Raises
    ------
    ValueError
        Naming the argument: shapes (``tip`` and ``tip_vel``, or ``theta`` and ``tip``,
        named together), NaN, infinity or a value out of range.
    """
    tip = v.shaped("tip", tip, (2, 2, None))
    tip_vel = v.shaped("tip_vel", tip_vel, (2, 2, None))
    if tip.shape != tip_vel.shape:
        raise ValueError(
            f"tip (shape {tip.shape}) and tip_vel (shape {tip_vel.shape}) must have one shape"
        )
    v.in_closed_interval("tip", tip, -POSITION_LIMIT_M, POSITION_LIMIT_M)
    v.in_closed_interval("tip_vel", tip_vel, -TIP_SPEED_LIMIT, TIP_SPEED_LIMIT)
    theta = v.in_open_interval("theta", theta, -THETA_LIMIT, THETA_LIMIT)
    n = tip.shape[2]
    if theta.shape not in ((), (1,), (n,)):
        raise ValueError(
            f"theta (shape {theta.shape}) must be a scalar or one value per trial of tip "
            f"(shape {tip.shape})"
        )
    width = float(v.in_closed_interval("width", scalar("width", width), *WIDTH_RANGE_M))
    return _rolling_rate(tip, tip_vel, np.broadcast_to(theta, (n,)), width)


def _rolling_rate(
    tip: np.ndarray, tip_vel: np.ndarray, theta: ArrayLike, width: float
) -> np.ndarray:
    """:func:`rolling_rate` without the checks (the controller's servo tick)."""
    n = np.array([np.cos(theta), np.sin(theta)])
    span = tip[1] - tip[0]
    r12 = span - (np.sum(span * n, axis=0) - width) * n
    return _cross(r12, tip_vel[1] - tip_vel[0]) / np.sum(r12 * r12, axis=0)


def sensed_contact_separation(
    tip: np.ndarray, angle_1: ArrayLike, angle_2: ArrayLike, tip_radius: float
) -> np.ndarray:
    """Vector between the two contacts from the sensed contact angles (scheme (b), Sec. 5.2).

    A flat face touches a round tip of radius ``r_f`` where the face normal passes through
    the tip centre (Sec. 2), so the sensed contact angles ``alpha_i`` place the contacts at
    ``p1 = c1 + r_f n(alpha_1)`` and ``p2 = c2 - r_f n(alpha_2)``, ``n(a) = (cos a, sin a)``:
    ``r12 = p2 - p1`` needs the tip centres (joint encoders) and the tip radius, not the
    object's width ("does not require a priori knowledge of the object width").

    Parameters
    ----------
    tip : (finger, xy, N) array
        Tip centres, m.
    angle_1, angle_2 : array_like
        Sensed contact angles on finger 1 and 2, rad, counter-clockwise (broadcast to the
        trials).
    tip_radius : float
        Contact radius of the tips, m.

    Returns
    -------
    numpy.ndarray
        Shape ``(2, N)``, m.
    """
    a1, a2 = (
        np.broadcast_to(np.asarray(a, dtype=float), tip.shape[2:]) for a in (angle_1, angle_2)
    )
    n1 = np.array([np.cos(a1), np.sin(a1)])
    n2 = np.array([np.cos(a2), np.sin(a2)])
    return (tip[1] - tip_radius * n2) - (tip[0] + tip_radius * n1)


def small_displacement_rotation(r12: np.ndarray, d_tip: np.ndarray) -> np.ndarray:
    """Object rotation for small tip displacements with the contacts rolling (scheme (b)).

    Linearised about a sensed grasp: the object's material points at the contacts move with
    the translating tip centres, so a displacement ``dc_i`` of the tips turns the object by
    ``(r12 x (dc2 - dc1)) / |r12|^2`` for the sensed contact separation ``r12``
    (:func:`sensed_contact_separation`). Exact to first order in the displacement; with
    velocities in place of displacements it gives the rate.

    Parameters
    ----------
    r12 : (2, N) array
        Contact separation at the sensed frame, m.
    d_tip : (finger, xy, N) array
        Tip displacements (m) or velocities (m/s) since the frame.

    Returns
    -------
    numpy.ndarray
        Rotation, rad (or rad/s), counter-clockwise; shape ``(N,)``.
    """
    return _cross(r12, d_tip[1] - d_tip[0]) / np.sum(r12 * r12, axis=0)


def read_frames(
    frames: np.ndarray, sensor: tactile.TactileSensor, z: np.ndarray | None
) -> np.ndarray:
    """Calibrated frames of the read-out chain with given standard-normal noise (Sec. 4.2).

    :func:`tactstiff.tactile.read_raw` then :func:`tactstiff.tactile.correct`, vectorised
    over trials that each draw ``z`` from their own generator (so a trial's noise does not
    depend on the batch): ``offset + gain S f + noise z``, rounded and clipped to the ADC,
    corrected with the calibrated gain and offset.

    Parameters
    ----------
    frames : (..., rows, cols) array
        Element forces, N.
    sensor : tactstiff.tactile.TactileSensor
        The array read.
    z : array like ``frames`` or None
        Standard-normal draws (None: no read-out noise; quantisation still applies).

    Returns
    -------
    numpy.ndarray
        Element forces, N.
    """
    m = sensor.model
    raw = sensor.offset + sensor.gain * m.counts_per_newton * np.asarray(frames, dtype=float)
    if z is not None and m.noise_counts > 0:
        raw = raw + m.noise_counts * z
    return tactile.correct(np.clip(np.rint(raw), 0, m.adc_max), sensor)


def _record_rows(j, s, normal, c: ControllerState, trials, idx) -> np.ndarray:
    """Record the rows read since the last tick for tactile trials ``idx``; return the frame
    index each of them finished this tick (-1: none)."""
    setup = current()
    servo, fingertip = setup.hand.servo_rate, setup.fingertip
    rows = setup.tactile_array.rows
    t, t_prev = j / servo, (j - 1) / servo
    rate = trials.tactile_rate[idx]
    arc = tactile.arc_mm_of_angle_rad(
        np.clip(s.theta[idx], -DIVERGED_TILT_RAD, DIVERGED_TILT_RAD), fingertip
    )
    arc_prev = tactile.arc_mm_of_angle_rad(
        np.clip(c.prev[_P_THETA, idx], -DIVERGED_TILT_RAD, DIVERGED_TILT_RAD), fingertip
    )
    now = np.array([arc, normal[0, idx], normal[1, idx]])
    before = np.array([arc_prev, c.prev[_P_NORMAL.start, idx], c.prev[_P_NORMAL.start + 1, idx]])
    offsets = c.scan.row_offsets(rows)
    finished = np.full(idx.size, -1, dtype=np.int64)
    for r, off in enumerate(offsets):
        k = np.floor(t * rate - off + 1e-9)
        tau = (k + off) / rate
        got = (k >= 0) & (tau > t_prev + 1e-12)
        if not got.any():
            continue
        w = np.clip((tau - t_prev) * servo, 0.0, 1.0)[got]
        val = before[:, got] + w * (now[:, got] - before[:, got])  # arc, normal 1, normal 2
        slot, cols = k[got].astype(np.int64) % 2, idx[got]
        c.rows[slot, 0, :, r, cols] = val[0][:, None]  # the same contact arc on both tips
        c.rows[slot, 1, 0, r, cols] = val[1]
        c.rows[slot, 1, 1, r, cols] = val[2]
        if r == offsets.size - 1:
            finished[got] = k[got].astype(np.int64)
    # the frame's time stamp: tip centres and rolled angle there
    off = c.scan.reference_offset(rows)
    k = np.floor(t * rate - off + 1e-9)
    tau = (k + off) / rate
    got = (k >= 0) & (tau > t_prev + 1e-12)
    if got.any():
        w = np.clip((tau - t_prev) * servo, 0.0, 1.0)[got]
        cols = idx[got]
        cur = np.concatenate([s.tip[:, :, cols].reshape(4, -1), c.rolled[None, cols]])
        old = c.prev[_P_TIPS.start :, cols]
        c.ref[k[got].astype(np.int64) % 2, :, cols] = (old + w * (cur - old)).T
    return finished


def _render_rows(c: ControllerState, trials, gens, idx, slot) -> np.ndarray:
    """Assemble and localise the finished frames in ``slot`` of trials ``idx``: the sensed
    contact angle on each tip, rad, (2, k) (NaN where no contact is found): the array, read-out
    and tips of the setup in force (:func:`tactstiff.setup.current`)."""
    setup = current()
    arr, model, fingertip = setup.tactile_array, setup.tactile_model, setup.fingertip
    rows, cols = arr.rows, arr.cols
    k = idx.size
    out = np.full((2, k), np.nan)
    noisy = trials.noise[idx]
    z = np.zeros((k, 2, rows, cols))
    for q in np.flatnonzero(noisy):  # each noisy trial draws from its own generator
        z[q] = gens[idx[q]].standard_normal((2, rows, cols))
    centres, _ = tactile.element_centres_mm(arr)
    for tip in range(2):
        arc = c.rows[slot, 0, tip, :, idx]  # (k, rows): contact at each row's read time
        force = np.maximum(c.rows[slot, 1, tip, :, idx], 0.0)
        # row r as it read the contact at its own time: the forward model is invariant along
        # the arc, so it is the one-row array's reading of the contact shifted by -y_r
        # unchecked: the compiled kernel renders the same model for any force, so must this
        frames = line_contact_frames(
            (arc - centres).ravel(),
            np.zeros(arc.size),
            force.ravel(),
            model=model,
            array=_one_row(arr),
            fingertip=fingertip,
        ).reshape(k, rows, cols)
        if noisy.any():
            sensor = tactile.default_sensor(tip + 1, model, arr)
            frames[noisy] = read_frames(frames[noisy], sensor, z[noisy, tip])
        est = tactile.locate_thresholded_centroid(
            frames, model=model, array=arr, fingertip=fingertip
        )
        out[tip] = np.where(est.found, np.radians(est.angle_deg), np.nan)
    return out


def _scan_and_deliver(tick, s, normal, c: ControllerState, trials, gens, m) -> None:
    """Read the rows that are due, finish frames, deliver them after the latency (Sec. 5.2)."""
    # scheme (c) uses only its first frame: once its model is started it reads no more
    done_model = (trials.sensing == Sensing.MODEL) & c.model_ready
    idx = np.flatnonzero(is_tactile(trials.sensing) & ~done_model)
    if idx.size:
        finished = _record_rows(tick, s, normal, c, trials, idx)
        done = finished >= 0
        if done.any():
            fi, frame = idx[done], finished[done]
            slot = frame % 2
            angles = np.full((2, fi.size), np.nan)
            for sl in (0, 1):
                q = slot == sl
                if q.any():
                    angles[:, q] = _render_rows(c, trials, gens, fi[q], sl)
            ok = np.isfinite(angles).all(axis=0)
            theta = np.full(fi.size, np.nan)
            theta[ok] = np.radians(
                tactile.orientation_from_touch(
                    np.degrees(angles[0, ok]), np.degrees(angles[1, ok]), angle_sigma_deg=0.0
                ).xi_deg
            )
            ref = c.ref[slot, :, fi].T  # (5, k): tip centres, rolled at the time stamp
            tips = ref[:4].reshape(2, 2, -1)
            r12 = sensed_contact_separation(tips, angles[0], angles[1], m.tip_radius)
            result = np.concatenate([theta[None], r12, ref[:4], ref[4:]])
            p = frame % c.pipeline.shape[0]
            c.pipeline[p, :, fi] = result.T
            c.pipeline_frame[p, fi] = frame
        # deliver the frame scanned ``latency`` frame periods ago
        servo = current().hand.servo_rate
        due = idx[frame_due(tick, trials.tactile_rate[idx], servo)]
        if due.size:
            k = np.floor(tick * trials.tactile_rate[due] / servo + 1e-9).astype(int)
            k -= c.latency
            p = k % c.pipeline.shape[0]
            delivered = c.pipeline[p, :, due].T
            ok = (k >= 0) & (c.pipeline_frame[p, due] == k) & np.isfinite(delivered[_F_THETA])
            upd = due[ok]
            first = upd[~c.have_frame[upd]]
            c.held[:, upd] = delivered[:, ok]
            c.have_frame[upd] = True
            c.filtered[first] = c.held[_F_THETA, first]  # start the filter at the first reading
    c.prev[_P_THETA] = s.theta
    c.prev[_P_NORMAL] = normal
    c.prev[_P_TIPS] = s.tip.reshape(4, -1)
    c.prev[_P_ROLLED] = c.rolled
    c.ticked[:] = True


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
    roll_rate = _rolling_rate(tips, tip_vel, c.theta_est, m.handle_width)
    # the rolling model advances by the rotation of the tips' displacement over the last servo
    # period (the joint encoders' increments, Sec. 5.2 "rolling kinematics from joint angles")
    d_tip = np.where(c.ticked, tips - c.prev[_P_TIPS].reshape(2, 2, -1), 0.0)
    c.rolled += _rolling_rate(tips, d_tip, c.theta_est, m.handle_width)

    _scan_and_deliver(tick, s, normal, c, trials, gens, m)
    held_theta = c.held[_F_THETA]
    c.filtered += filter_gain() * (held_theta - c.filtered) * c.have_frame
    # scheme (b): the last frame moved on by the small-displacement model of the tip
    # displacements since its time stamp, with the sensed contact separation (no width)
    r12 = c.held[_F_R12]
    d_tip = tips - c.held[_F_TIPS].reshape(2, 2, -1)
    with np.errstate(invalid="ignore", divide="ignore"):
        interpolated = held_theta + small_displacement_rotation(r12, d_tip)
        interpolated_rate = small_displacement_rotation(r12, tip_vel)
    line_rate = small_displacement_rotation(line, tip_vel)
    # rolling model (no tactile and scheme (c)): orientation = offset + rolled angle. Without
    # touch the offset assumes contact at phi = 0 when the grasp closes (Sec. 5.1); scheme (c)
    # takes it from the first tactile frame after the grasp.
    code = trials.sensing
    closing = (normal > m.contact_threshold).all(axis=0) & (c.mode == Mode.APPROACH)
    start_none = (code == Sensing.NONE) & closing
    start_touch = (code == Sensing.MODEL) & (c.mode == Mode.GRASP) & c.have_frame & ~c.model_ready
    c.model_offset = np.where(start_none, beta - c.rolled, c.model_offset)
    c.model_offset = np.where(start_touch, held_theta - c.held[_F_ROLLED], c.model_offset)
    c.model_ready |= start_none | start_touch
    rolling_model = np.where(c.model_ready, c.model_offset + c.rolled, beta)

    perfect = code == Sensing.PERFECT
    interp = code == Sensing.TACTILE_INTERPOLATED
    theta_est = np.select(
        [code == Sensing.TACTILE_FILTERED, interp, perfect],
        [
            np.where(c.have_frame, c.filtered, beta),
            np.where(c.have_frame, interpolated, beta),
            s.theta,
        ],
        rolling_model,
    )
    interp_rate = np.where(c.have_frame, interpolated_rate, line_rate)
    theta_rate = np.select([perfect, interp], [s.omega, interp_rate], roll_rate)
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
    # tactile schemes hold the first grasp orientation sensed after the squeeze (Sec. 5.1,
    # Fig. 6): the first frame scanned wholly after the squeeze slide settled
    c.des_pending |= both & is_tactile(code) & m.hold_grasp_orientation
    settled = t - c.t_switch >= latch_delay(trials.tactile_rate, m.tactile_latency_frames)
    # until then the desired follows the estimate: no orientation torque during the squeeze
    c.des[2, c.des_pending] = theta_est[c.des_pending]
    c.des_pending &= ~(c.have_frame & settled)

    grasping = c.mode == Mode.GRASP
    since = np.where(grasping, t - c.t_switch, 0.0)
    lift, theta_des = _desired_trajectory(since, c.des[2], m)
    rise = np.clip(since / m.grasp_rise_time, 0.0, 1.0)
    wrench = np.array(
        [
            m.k_xy * (c.des[0] - cc[0]) - m.b_xy * cc_vel[0],
            m.k_xy * (c.des[1] + lift - cc[1]) - m.b_xy * cc_vel[1] + m.peg_mass * m.gravity,
            trials.k_theta * (theta_des - theta_est) - m.b_theta * theta_rate,
            m.contact_threshold + (m.grasp_force - m.contact_threshold) * rise,
        ]
    )  # eq 7 with grasp-force and gravity compensation
    f_tip = grasp.tip_forces(wrench.T, p1.T, p2.T, cc.T, check=False).T.reshape(2, 2, -1)  # eq 4

    # approach: both fingers close on position targets at the approach speed
    half = approach_half_span(t, m)
    target = np.array([[-half, m.grasp_height], [half, m.grasp_height]])[..., None]
    approach = m.approach_kp * (target - tips) - m.approach_kd * tip_vel
    c.command = np.where(grasping, f_tip, approach)
    c.command[:, 1] += m.finger_mass * m.gravity
    c.command[..., c.mode == Mode.STOPPED] = 0.0  # trials stopped after diverging
    return theta_est, np.where(grasping, theta_des, theta_est), np.where(grasping, lift, 0.0)
