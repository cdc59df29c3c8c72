"""The servo loop compiled end to end: controller, tactile scan, localisation and physics.

:func:`.scenario.simulate` runs every servo tick of every trial here: the controller of
:mod:`.controller` (eq 6 and 7 with the sensing schemes of Sec. 5.2), the row-by-row tactile
scan at the array's rate with its read-out (Sec. 4.2: the Hertz + Flamant forward model,
per-element gain and offset, noise, ADC, the calibration's correction), the thresholded
centroid, the frame latency, and the contact mechanics of :mod:`.physics` between ticks. One
trial runs its whole time loop in one thread (``prange`` over trials), so a trial's result
does not depend on the batch around it or on the thread that ran it.

:func:`.controller.controller_tick` is the same controller written with numpy over the trial
axis: the readable reference that the tests hold this kernel to (1e-9 over the Figure 5 and 6
scenario and every scheme), and what the period-map analysis of :mod:`.stability` perturbs.
Eq 4 and the Flamant kernel come from the sympy derivations through the generated
:mod:`._closed_forms`, so the two paths share one source for each closed form.

Tactile noise: each noisy trial draws its standard-normal read-out noise from its own
generator, ``2 x rows x cols`` values per rendered frame in the order finger, row, column, the
same stream as the numpy path. :class:`NoiseFrames` draws the frames a chunk of ticks can use
ahead and keeps the draws a chunk did not use for the next, so chunking changes nothing.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np
from numba import njit, prange

from .. import tactile
from ..params import MM, SimulationModel
from ..setup import current
from ..tactile import sensor as _sensor
from ._closed_forms import kernel, kernel_cdf, tip_forces
from .controller import FRAME_FIELDS, SQUEEZE_SETTLE_S, ControllerState, Mode
from .physics import (
    DIVERGED_RATE_RAD_S,
    DIVERGED_TILT_RAD,
    DIVERGED_TIP_TRAVEL_M,
    HOLD_DIVERGED_TILT_RAD,
    HOLD_DIVERGED_TIP_TRAVEL_M,
    OUT_NORMAL,
    OUT_POINT,
    OUT_SIZE,
    OUT_TIP_FORCE,
    P_COM_HEIGHT,
    State,
    advance_trial,
    contact_forces,
    model_vector,
)
from .sensing import ArraySensor, Sensing, filter_gain

CONTROLLER_FIELDS = (
    "handle_width",
    "tip_radius",
    "contact_threshold",
    "hold_grasp_orientation",
    "settle_time",
    "lift_time",
    "lift_height",
    "rotation_pause",
    "rotation_time",
    "rotation_amplitude",
    "grasp_rise_time",
    "k_xy",
    "b_xy",
    "b_theta",
    "peg_mass",
    "gravity",
    "grasp_force",
    "approach_kp",
    "approach_kd",
    "grasp_height",
    "approach_start",
    "approach_speed",
    "finger_mass",
    "filter_gain",
    "servo_rate",
    "reference_offset",
    "sensor_radius",
    "counts_per_newton",
    "noise_counts",
    "adc_max",
    "detection_force",
    "threshold",
    "contact_length",
    "contact_radius",
    "contact_modulus",
    "element_width",
    "cover_depth",
    "pitch",
    "edge_low",
    "edge_high",
    "mm",
    "substeps",
    "latency",
    "squeeze_settle",
)
"""The controller and sensor parameters of the kernel's vector (:func:`controller_vector`),
SI unless the name says otherwise (``element_width``, ``cover_depth``, ``pitch`` and the
element's edges in mm, as the forward model of :mod:`tactstiff.tactile.sensor` has them)."""

_Q = {name: i for i, name in enumerate(CONTROLLER_FIELDS)}
Q_WIDTH, Q_TIP_R, Q_CONTACT, Q_HOLD = (_Q[k] for k in CONTROLLER_FIELDS[:4])
Q_SETTLE, Q_LIFT_T, Q_LIFT_H, Q_PAUSE, Q_ROT_T, Q_AMP, Q_RISE = (
    _Q[k] for k in CONTROLLER_FIELDS[4:11]
)
Q_KXY, Q_BXY, Q_BTH, Q_MP, Q_G, Q_FGRASP = (_Q[k] for k in CONTROLLER_FIELDS[11:17])
Q_KP, Q_KD, Q_GRASP_H, Q_APP0, Q_APP_V, Q_MF = (_Q[k] for k in CONTROLLER_FIELDS[17:23])
Q_FILTER, Q_SERVO, Q_REF, Q_RS = (_Q[k] for k in CONTROLLER_FIELDS[23:27])
Q_CPN, Q_NOISE, Q_ADC, Q_DETECT, Q_THR = (_Q[k] for k in CONTROLLER_FIELDS[27:32])
Q_LEN, Q_RC, Q_EMOD, Q_EW, Q_Z, Q_PITCH, Q_ELO, Q_EHI, Q_MM = (
    _Q[k] for k in CONTROLLER_FIELDS[32:41]
)
Q_SUB, Q_LAT, Q_SQUEEZE = _Q["substeps"], _Q["latency"], _Q["squeeze_settle"]

_NONE, _FILTERED, _INTERP = (
    int(Sensing.NONE),
    int(Sensing.TACTILE_FILTERED),
    int(Sensing.TACTILE_INTERPOLATED),
)
_MODEL, _PERFECT = int(Sensing.MODEL), int(Sensing.PERFECT)
_APPROACH, _GRASP, _STOPPED = int(Mode.APPROACH), int(Mode.GRASP), int(Mode.STOPPED)
_F_ROLLED = FRAME_FIELDS.index("rolled")
MAX_POSITION_MM = _sensor.MAX_POSITION_MM


def controller_vector(
    m: SimulationModel, substeps: int, sensor: ArraySensor | None = None
) -> np.ndarray:
    """The controller, scan and read-out parameters as the float vector the kernel reads.

    The servo rate, the centroid filter and the fingertip are those of the setup in force
    (:func:`tactstiff.setup.current`): the compiled loop reads them from this vector, never
    from a global bound when it was compiled.

    Parameters
    ----------
    m : SimulationModel
        Controller parameters.
    substeps : int
        Integration steps per servo tick.
    sensor : ArraySensor, optional
        The tactile array and its read-out (default: the setup in force's, ``ArraySensor()``).

    Returns
    -------
    numpy.ndarray
        Shape ``(len(CONTROLLER_FIELDS),)``, in that order.
    """
    setup = current()
    sensor = ArraySensor() if sensor is None else sensor
    model, tip, servo_rate = sensor.model, setup.fingertip, setup.hand.servo_rate
    width = model.element_width / MM
    values = {
        "handle_width": m.handle_width,
        "tip_radius": m.tip_radius,
        "contact_threshold": m.contact_threshold,
        "hold_grasp_orientation": float(bool(m.hold_grasp_orientation)),
        "settle_time": m.settle_time,
        "lift_time": m.lift_time,
        "lift_height": m.lift_height,
        "rotation_pause": m.rotation_pause,
        "rotation_time": m.rotation_time,
        "rotation_amplitude": float(-np.radians(m.rotation_amplitude_deg)),
        "grasp_rise_time": m.grasp_rise_time,
        "k_xy": m.k_xy,
        "b_xy": m.b_xy,
        "b_theta": m.b_theta,
        "peg_mass": m.peg_mass,
        "gravity": m.gravity,
        "grasp_force": m.grasp_force,
        "approach_kp": m.approach_kp,
        "approach_kd": m.approach_kd,
        "grasp_height": m.grasp_height,
        "approach_start": m.handle_width / 2 + m.tip_radius + m.approach_gap,
        "approach_speed": m.approach_speed,
        "finger_mass": m.finger_mass,
        "filter_gain": filter_gain(servo_rate),
        "servo_rate": servo_rate,
        "reference_offset": 0.0,  # set per scan timing by :func:`inputs`
        "sensor_radius": tip.sensor_radius,
        "counts_per_newton": model.counts_per_newton,
        "noise_counts": model.noise_counts,
        "adc_max": float(model.adc_max),
        "detection_force": model.detection_force,
        "threshold": model.threshold,
        "contact_length": model.contact_length,
        "contact_radius": tip.contact_radius,
        "contact_modulus": model.contact_modulus,
        "element_width": width,
        "cover_depth": tip.cover_thickness / MM,
        "pitch": sensor.array.pitch / MM,
        "edge_low": 0.0,  # set from the row model by :func:`inputs`
        "edge_high": 0.0,
        "mm": MM,
        "substeps": float(substeps),
        "latency": float(m.tactile_latency_frames),
        "squeeze_settle": SQUEEZE_SETTLE_S,
    }
    return np.array([values[k] for k in CONTROLLER_FIELDS], dtype=float)


def inputs(
    trials,
    model: SimulationModel,
    ctl: ControllerState,
    substeps: int,
    sensor: ArraySensor | None = None,
) -> tuple:
    """Everything the kernel reads besides the state: parameters, the array and the sensors.

    Parameters
    ----------
    trials : Trials
        Per-trial settings.
    model : SimulationModel
        Physical and controller parameters.
    ctl : ControllerState
        Its scan timing and latency.
    substeps, sensor
        As :func:`controller_vector` (``sensor`` default: the setup in force's).

    Returns
    -------
    tuple
        ``(p, q, settings, array)`` as :func:`run_ticks` takes them.
    """
    sensor = ArraySensor() if sensor is None else sensor
    arr = sensor.array
    p = model_vector(model)
    q = controller_vector(model, substeps, sensor)
    q[Q_REF] = ctl.scan.reference_offset(arr.rows)
    q[Q_LAT] = ctl.latency
    settings = (
        np.ascontiguousarray(trials.sensing, dtype=np.int64),
        np.ascontiguousarray(trials.mu, dtype=float),
        np.ascontiguousarray(trials.k_theta, dtype=float),
        np.ascontiguousarray(trials.tactile_rate, dtype=float),
    )
    rows_mm, cols_mm = tactile.element_centres_mm(arr)
    row = _sensor.row_model(sensor.model, arr, current().fingertip)
    q[Q_ELO], q[Q_EHI] = row.edges
    sensors = [tactile.default_sensor(f, model=sensor.model, array=arr) for f in (1, 2)]
    array = (
        np.ascontiguousarray(ctl.scan.row_offsets(arr.rows), dtype=float),
        np.ascontiguousarray(rows_mm, dtype=float),
        np.ascontiguousarray(cols_mm, dtype=float),
        np.ascontiguousarray(row.along, dtype=float),
        np.ascontiguousarray(row.nodes, dtype=float),
        np.ascontiguousarray(row.weights, dtype=float),
        np.stack([s.gain for s in sensors]).astype(float),
        np.stack([s.offset for s in sensors]).astype(float),
        np.stack([s.gain_estimate for s in sensors]).astype(float),
        np.stack([s.offset_estimate for s in sensors]).astype(float),
    )
    return p, q, settings, array


def state_arrays(s: State) -> tuple:
    """The fields of ``s`` in the kernel's order (the arrays themselves, updated in place)."""
    return (s.com, s.vel, s.theta, s.omega, s.tip, s.tip_vel, s.stick_tip, s.stick_table)


def controller_arrays(c: ControllerState) -> tuple:
    """The arrays of ``c`` in the kernel's order (updated in place)."""
    return (
        c.mode,
        c.t_switch,
        c.des,
        c.des_pending,
        c.theta_est,
        c.rolled,
        c.prev,
        c.ticked,
        c.rows,
        c.ref,
        c.pipeline,
        c.pipeline_frame,
        c.held,
        c.have_frame,
        c.filtered,
        c.model_offset,
        c.model_ready,
        c.command,
    )


class NoiseFrames:
    """The read-out noise of the noisy tactile trials, drawn ahead for a chunk of ticks.

    Each noisy trial has its own generator; a rendered frame takes the next ``(2, rows,
    cols)`` standard-normal block of it. :meth:`buffer` draws the blocks a chunk can use at
    most, after the ones the last chunk left (each generator fills its own trial's blocks,
    on numba's threads: the draws do not depend on which thread made them); :meth:`keep` keeps
    the unused ones. The servo rate that sizes a chunk's draws is the hand's of the setup in
    force when the buffer is made (:func:`tactstiff.setup.current`).

    Parameters
    ----------
    gens : list
        One :class:`numpy.random.Generator` per trial, None where a trial draws no noise.
    rates : (N,) array
        Tactile rate of each trial, Hz (how many frames a chunk can finish).
    sensor : ArraySensor, optional
        The array (its rows and columns set the block shape; default: the setup in force's,
        ``ArraySensor()``).
    """

    THREADED = 1_000_000
    """Draws above which the buffer is filled on numba's threads
    (:func:`numba.get_num_threads`; below, starting them costs more than it saves)."""

    def __init__(self, gens: list, rates: np.ndarray, sensor: ArraySensor | None = None) -> None:
        sensor = ArraySensor() if sensor is None else sensor
        self.servo_rate = current().hand.servo_rate
        self.rows = np.array([-1 if g is None else 0 for g in gens], dtype=np.int64)
        self.noisy = np.flatnonzero(self.rows >= 0)
        self.rows[self.noisy] = np.arange(self.noisy.size)
        self.gens = [gens[i] for i in self.noisy]
        self.rates = np.asarray(rates, dtype=float)[self.noisy]
        self.shape = (2, sensor.array.rows, sensor.array.cols)
        self.left = np.zeros(self.noisy.size, dtype=np.int64)  # unused blocks at the front
        self.z = np.zeros((self.noisy.size, 0, *self.shape))
        self.used = np.zeros(len(gens), dtype=np.int64)

    def blocks(self, ticks: int) -> int:
        """Most frames one noisy trial can finish in ``ticks`` servo ticks."""
        if not self.noisy.size:
            return 1
        return int(np.ceil(ticks * self.rates.max() / self.servo_rate)) + 2

    def buffer(self, ticks: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(z, rows, used)`` for a chunk of ``ticks`` ticks: ``z[rows[i], used[i]]`` is the
        next block of trial ``i`` (``rows[i] = -1``: no noise)."""
        need = max(self.blocks(ticks), int(self.left.max(initial=0)))
        if self.z.shape[1] < need:
            grown = np.empty((self.noisy.size, need, *self.shape))
            grown[:, : self.z.shape[1]] = self.z
            self.z = grown
        self.need = need
        threads = numba.get_num_threads()  # the caller's budget (one on a sweep worker)
        if self.z[:, :need].size > self.THREADED and threads > 1:
            parts = [range(k, len(self.gens), threads) for k in range(threads)]
            with ThreadPoolExecutor(threads) as pool:
                list(pool.map(self._fill, parts))
        else:
            self._fill(range(len(self.gens)))
        self.used = np.zeros(self.rows.size, dtype=np.int64)
        return self.z, self.rows, self.used

    def _fill(self, part: range) -> None:
        for q in part:
            self.gens[q].standard_normal(out=self.z[q, self.left[q] : self.need])

    def keep(self) -> None:
        """Keep the blocks of the last :meth:`buffer` that its chunk did not use."""
        used = self.used[self.noisy]
        if np.any(used > self.need):  # pragma: no cover - a sizing bug, not an input error
            raise RuntimeError("a chunk rendered more noisy frames than were drawn for it")
        for q in np.flatnonzero(used):
            self.z[q, : self.need - used[q]] = self.z[q, used[q] : self.need].copy()
        self.left = self.need - used


# --- the compiled controller -----------------------------------------------------------------


@njit(cache=True, inline="always", error_model="numpy")
def _smoothstep(x):
    """0 -> 1 cosine ramp on [0, 1], clipped outside (:func:`.controller._smoothstep`)."""
    return 0.5 * (1 - math.cos(math.pi * min(max(x, 0.0), 1.0)))


@njit(cache=True, inline="always", error_model="numpy")
def _cross_rate(rx, ry, dx, dy):
    """``(r x d) / |r|^2``: the rotation of the line ``r`` for the relative displacement
    ``d`` (:func:`.controller.small_displacement_rotation`, :func:`.controller.rolling_rate`)."""
    return (rx * dy - ry * dx) / (rx * rx + ry * ry)


@njit(cache=True, inline="always", error_model="numpy")
def _rolling(tip, i, theta, width, dx, dy):
    """:func:`.controller._rolling_rate` of trial ``i`` for the relative tip velocity or
    displacement ``(dx, dy)`` of finger 2 from finger 1."""
    nx, ny = math.cos(theta), math.sin(theta)
    sx, sy = tip[1, 0, i] - tip[0, 0, i], tip[1, 1, i] - tip[0, 1, i]
    along = sx * nx + sy * ny - width
    rx, ry = sx - along * nx, sy - along * ny
    return _cross_rate(rx, ry, dx, dy)


@njit(cache=True, error_model="numpy")
def _render(i, tip_index, slot, rows, array, q, frame):
    """Row-by-row ideal frame of tip ``tip_index`` from the recorded rows (the one-row
    array's reading of each row's contact, shifted to the row; Sec. 4.2 forward model)."""
    rows_mm, cols_mm, along, nodes, weights = array[1:6]
    n_rows, n_cols = rows_mm.shape[0], cols_mm.shape[0]
    z, width, pitch = q[Q_Z], q[Q_EW], q[Q_PITCH]
    for r in range(n_rows):
        x = rows[slot, 0, tip_index, r, i] - rows_mm[r]
        force = max(rows[slot, 1, tip_index, r, i], 0.0)
        fp = force / q[Q_LEN]
        b = math.sqrt(4 * fp * q[Q_RC] / (math.pi * q[Q_EMOD])) / q[Q_MM]
        across = 0.0
        if width == 0:
            for k in range(nodes.shape[0]):
                across += weights[k] * (kernel(0.0 - (x + b * nodes[k]), z)[0] * pitch)
        else:
            hi, lo = 0.0, 0.0
            for k in range(nodes.shape[0]):
                t = x + b * nodes[k]
                hi += weights[k] * kernel_cdf(q[Q_EHI] - t, z)[0]
                lo += weights[k] * kernel_cdf(q[Q_ELO] - t, z)[0]
            across = hi - lo
        for c in range(n_cols):
            frame[r, c] = (force * across) * along[c]


@njit(cache=True, error_model="numpy")
def _read_out(tip_index, frame, z, q, array):
    """:func:`.controller.read_frames` of one frame in place: gain, offset, noise ``z`` (or
    none), rounding to the ADC and the calibration's correction."""
    gain, offset, gain_est, offset_est = array[6], array[7], array[8], array[9]
    cpn, noise, adc = q[Q_CPN], q[Q_NOISE], q[Q_ADC]
    for r in range(frame.shape[0]):
        for c in range(frame.shape[1]):
            raw = offset[tip_index, r, c] + gain[tip_index, r, c] * cpn * frame[r, c]
            if noise > 0:
                raw = raw + noise * z[tip_index, r, c]
            counts = min(max(np.rint(raw), 0.0), adc)
            frame[r, c] = (counts - offset_est[tip_index, r, c]) / (gain_est[tip_index, r, c] * cpn)


@njit(cache=True, error_model="numpy")
def _locate(frame, q, array):
    """Thresholded centroid of one frame, the contact angle in rad or NaN
    (:func:`tactstiff.tactile.locate_thresholded_centroid`, weights ``f - thr max f``)."""
    rows_mm, cols_mm = array[1], array[2]
    peak = -np.inf
    for r in range(frame.shape[0]):
        for c in range(frame.shape[1]):
            peak = max(peak, frame[r, c])
    level = q[Q_THR] * peak
    m_arc, m_axial, total = 0.0, 0.0, 0.0
    for r in range(frame.shape[0]):
        for c in range(frame.shape[1]):
            w = max(frame[r, c] - level, 0.0)
            m_arc += w * rows_mm[r]
            m_axial += w * cols_mm[c]
            total += w
    arc, axial = m_arc / total, m_axial / total
    found = peak > q[Q_DETECT] and total > 0
    found = found and abs(arc) <= MAX_POSITION_MM and abs(axial) <= MAX_POSITION_MM
    if not found:
        return np.nan
    return math.radians(math.degrees(arc * q[Q_MM] / q[Q_RS]))


@njit(cache=True, error_model="numpy")
def _sensed_angle(i, tip_index, slot, rows, array, q, frame, z, zrow, zused):
    """The contact angle (rad, NaN if none) of one tip's finished frame: rendered, read out
    (with the trial's next noise block if it is noisy) and localised."""
    _render(i, tip_index, slot, rows, array, q, frame)
    if zrow[i] >= 0:
        _read_out(tip_index, frame, z[zrow[i], zused[i]], q, array)
    return _locate(frame, q, array)


@njit(cache=True, inline="always", error_model="numpy")
def _read_since(t, t_prev, rate, offset, servo):
    """The frame whose instant ``offset`` (frame periods after its start) fell in
    ``(t_prev, t]``, and where in that servo period it fell (0..1); ``(-1, 0)`` if none."""
    k = math.floor(t * rate - offset + 1e-9)
    tau = (k + offset) / rate
    if k >= 0 and tau > t_prev + 1e-12:
        return int(k), min(max((tau - t_prev) * servo, 0.0), 1.0)
    return -1, 0.0


@njit(cache=True, error_model="numpy")
def _scan(i, tick, st, cs, settings, q, array, normal, z, zrow, zused, frame):
    """Rows due, frames finished and delivered for trial ``i`` (the per-trial body of
    :func:`.controller._scan_and_deliver`)."""
    theta, tip = st[2], st[4]
    rows, ref, pipeline, pipeline_frame = cs[8], cs[9], cs[10], cs[11]
    prev, rolled, held, have_frame, filtered = cs[6], cs[5], cs[12], cs[13], cs[14]
    row_offsets = array[0]
    servo = q[Q_SERVO]
    rate = settings[3][i]
    t, t_prev = tick / servo, (tick - 1) / servo
    arc = min(max(theta[i], -DIVERGED_TILT_RAD), DIVERGED_TILT_RAD) * q[Q_RS] * 1e3
    arc_prev = min(max(prev[0, i], -1.5), 1.5) * q[Q_RS] * 1e3
    now = (arc, normal[0, i], normal[1, i])
    before = (arc_prev, prev[1, i], prev[2, i])
    n_rows = row_offsets.shape[0]
    finished = -1
    for r in range(n_rows):
        k, w = _read_since(t, t_prev, rate, row_offsets[r], servo)
        if k >= 0:
            slot = k % 2
            v0 = before[0] + w * (now[0] - before[0])
            rows[slot, 0, 0, r, i] = v0
            rows[slot, 0, 1, r, i] = v0
            rows[slot, 1, 0, r, i] = before[1] + w * (now[1] - before[1])
            rows[slot, 1, 1, r, i] = before[2] + w * (now[2] - before[2])
            if r == n_rows - 1:
                finished = k
    k, w = _read_since(t, t_prev, rate, q[Q_REF], servo)  # the frame's time stamp
    if k >= 0:
        slot = k % 2
        for f in range(2):
            for x in range(2):
                old = prev[3 + 2 * f + x, i]
                ref[slot, 2 * f + x, i] = old + w * (tip[f, x, i] - old)
        ref[slot, 4, i] = prev[7, i] + w * (rolled[i] - prev[7, i])
    slots = pipeline.shape[0]
    if finished >= 0:
        slot = finished % 2
        a1 = _sensed_angle(i, 0, slot, rows, array, q, frame, z, zrow, zused)
        a2 = _sensed_angle(i, 1, slot, rows, array, q, frame, z, zrow, zused)
        if zrow[i] >= 0:
            zused[i] += 1
        theta_sensed = np.nan
        if math.isfinite(a1) and math.isfinite(a2):
            theta_sensed = math.radians((math.degrees(a1) + math.degrees(a2)) / 2)  # Sec. 3.3
        r_f = q[Q_TIP_R]
        n1x, n1y = math.cos(a1), math.sin(a1)
        n2x, n2y = math.cos(a2), math.sin(a2)
        c1x, c1y, c2x, c2y = ref[slot, 0, i], ref[slot, 1, i], ref[slot, 2, i], ref[slot, 3, i]
        p = finished % slots
        pipeline[p, 0, i] = theta_sensed
        pipeline[p, 1, i] = (c2x - r_f * n2x) - (c1x + r_f * n1x)
        pipeline[p, 2, i] = (c2y - r_f * n2y) - (c1y + r_f * n1y)
        for j in range(5):
            pipeline[p, 3 + j, i] = ref[slot, j, i]
        pipeline_frame[p, i] = finished
    now_frame = math.floor(tick * rate / servo + 1e-9)
    due = now_frame > math.floor((tick - 1) * rate / servo + 1e-9) or tick == 0
    if due:
        k = int(now_frame) - int(q[Q_LAT])
        p = k % slots
        if k >= 0 and pipeline_frame[p, i] == k and math.isfinite(pipeline[p, 0, i]):
            first = not have_frame[i]
            for j in range(held.shape[0]):
                held[j, i] = pipeline[p, j, i]
            have_frame[i] = True
            if first:
                filtered[i] = held[0, i]


@njit(cache=True, error_model="numpy")
def _tick(i, tick, t, st, cs, settings, q, normal, array, z, zrow, zused, frame):
    """One servo tick of trial ``i`` (:func:`.controller.controller_tick`); returns the
    estimate, the desired orientation and the desired lift."""
    theta, omega, tip, tip_vel = st[2], st[3], st[4], st[5]
    mode, t_switch, des, des_pending, theta_est, rolled, prev, ticked = cs[:8]
    held, have_frame, filtered, model_offset, model_ready, command = cs[12:]
    code, k_theta = settings[0][i], settings[2][i]
    width, r_f = q[Q_WIDTH], q[Q_TIP_R]
    lx, ly = tip[1, 0, i] - tip[0, 0, i], tip[1, 1, i] - tip[0, 1, i]
    beta = math.atan2(ly, lx)
    v1x, v1y, v2x, v2y = tip_vel[0, 0, i], tip_vel[0, 1, i], tip_vel[1, 0, i], tip_vel[1, 1, i]
    dvx, dvy = v2x - v1x, v2y - v1y
    roll_rate = _rolling(tip, i, theta_est[i], width, dvx, dvy)
    if ticked[i]:  # the rolling model moves on by the tips' displacement since the last tick
        d1x, d1y = tip[0, 0, i] - prev[3, i], tip[0, 1, i] - prev[4, i]
        d2x, d2y = tip[1, 0, i] - prev[5, i], tip[1, 1, i] - prev[6, i]
        rolled[i] += _rolling(tip, i, theta_est[i], width, d2x - d1x, d2y - d1y)
    else:
        rolled[i] += _rolling(tip, i, theta_est[i], width, 0.0, 0.0)

    tactile = code == _FILTERED or code == _INTERP or code == _MODEL
    if tactile and not (code == _MODEL and model_ready[i]):
        _scan(i, tick, st, cs, settings, q, array, normal, z, zrow, zused, frame)
    prev[0, i] = theta[i]
    prev[1, i], prev[2, i] = normal[0, i], normal[1, i]
    for f in range(2):
        for x in range(2):
            prev[3 + 2 * f + x, i] = tip[f, x, i]
    prev[7, i] = rolled[i]
    ticked[i] = True

    hf = have_frame[i]
    held_theta = held[0, i]
    filtered[i] += q[Q_FILTER] * (held_theta - filtered[i]) * (1.0 if hf else 0.0)
    r12x, r12y = held[1, i], held[2, i]
    ddx = (tip[1, 0, i] - held[5, i]) - (tip[0, 0, i] - held[3, i])
    ddy = (tip[1, 1, i] - held[6, i]) - (tip[0, 1, i] - held[4, i])
    interpolated = held_theta + _cross_rate(r12x, r12y, ddx, ddy)
    interpolated_rate = _cross_rate(r12x, r12y, dvx, dvy)
    line_rate = _cross_rate(lx, ly, dvx, dvy)
    closing = normal[0, i] > q[Q_CONTACT] and normal[1, i] > q[Q_CONTACT] and mode[i] == _APPROACH
    start_none = code == _NONE and closing
    start_touch = code == _MODEL and mode[i] == _GRASP and hf and not model_ready[i]
    if start_none:
        model_offset[i] = beta - rolled[i]
    if start_touch:
        model_offset[i] = held_theta - held[_F_ROLLED, i]
    model_ready[i] = model_ready[i] or start_none or start_touch
    rolling_model = model_offset[i] + rolled[i] if model_ready[i] else beta

    if code == _FILTERED:
        est = filtered[i] if hf else beta
    elif code == _INTERP:
        est = interpolated if hf else beta
    elif code == _PERFECT:
        est = theta[i]
    else:
        est = rolling_model
    if code == _PERFECT:
        est_rate = omega[i]
    elif code == _INTERP:
        est_rate = interpolated_rate if hf else line_rate
    else:
        est_rate = roll_rate
    theta_est[i] = est
    nx, ny = math.cos(est), math.sin(est)
    p1x, p1y = tip[0, 0, i] + r_f * nx, tip[0, 1, i] + r_f * ny
    p2x, p2y = tip[1, 0, i] - r_f * nx, tip[1, 1, i] - r_f * ny
    ccx, ccy = (p1x + p2x) / 2, (p1y + p2y) / 2
    ccvx, ccvy = (v1x + v2x) / 2, (v1y + v2y) / 2

    if closing:
        t_switch[i] = t
        des[0, i], des[1, i], des[2, i] = ccx, ccy, est
        mode[i] = _GRASP
    if closing and tactile and q[Q_HOLD] != 0:
        des_pending[i] = True
    if des_pending[i]:
        # the desired follows the estimate until the first frame scanned wholly after the
        # squeeze settled (controller.latch_delay), then holds it
        des[2, i] = est
        if hf and t - t_switch[i] >= q[Q_SQUEEZE] + (q[Q_LAT] + 1) / settings[3][i]:
            des_pending[i] = False

    grasping = mode[i] == _GRASP
    since = t - t_switch[i] if grasping else 0.0
    lift_phase = (since - q[Q_SETTLE]) / q[Q_LIFT_T]
    lift = q[Q_LIFT_H] * _smoothstep(lift_phase)
    theta_des = des[2, i] * (1 - _smoothstep(lift_phase))
    t_rot = (since - q[Q_SETTLE] - q[Q_LIFT_T] - q[Q_PAUSE]) / q[Q_ROT_T]
    if t_rot < 0.25:
        shape = _smoothstep(4 * t_rot)
    elif t_rot < 0.75:
        shape = 1 - 2 * _smoothstep(2 * (t_rot - 0.25))
    else:
        shape = -1 + _smoothstep(4 * (t_rot - 0.75))
    theta_des = theta_des + q[Q_AMP] * shape
    rise = min(max(since / q[Q_RISE], 0.0), 1.0)
    if grasping:
        f1x, f1y, f2x, f2y = tip_forces(
            q[Q_KXY] * (des[0, i] - ccx) - q[Q_BXY] * ccvx,
            q[Q_KXY] * (des[1, i] + lift - ccy) - q[Q_BXY] * ccvy + q[Q_MP] * q[Q_G],
            k_theta * (theta_des - est) - q[Q_BTH] * est_rate,
            q[Q_CONTACT] + (q[Q_FGRASP] - q[Q_CONTACT]) * rise,
            p1x,
            p1y,
            p2x,
            p2y,
            ccx,
            ccy,
        )  # eq 7 with grasp-force and gravity compensation, then eq 4
        command[0, 0, i], command[0, 1, i], command[1, 0, i], command[1, 1, i] = f1x, f1y, f2x, f2y
    else:
        half = q[Q_APP0] - q[Q_APP_V] * t
        kp, kd, height = q[Q_KP], q[Q_KD], q[Q_GRASP_H]
        command[0, 0, i] = kp * (-half - tip[0, 0, i]) - kd * v1x
        command[0, 1, i] = kp * (height - tip[0, 1, i]) - kd * v1y
        command[1, 0, i] = kp * (half - tip[1, 0, i]) - kd * v2x
        command[1, 1, i] = kp * (height - tip[1, 1, i]) - kd * v2y
    for f in range(2):
        command[f, 1, i] += q[Q_MF] * q[Q_G]
    if mode[i] == _STOPPED:
        for f in range(2):
            command[f, 0, i] = 0.0
            command[f, 1, i] = 0.0
    if grasping:
        return est, theta_des, lift
    return est, est, 0.0


@njit(cache=True, error_model="numpy")
def _record(i, row, est, des, lift, st, mu, p, out, rec):
    """Write trial ``i``'s traces of one recorded tick into row ``row`` of ``rec`` (the
    :class:`.scenario.Run` fields before the conversion to degrees)."""
    com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table = st
    r_des, r_calc, r_act, r_force, r_normal, r_tang, r_point, r_tip, r_lift, r_base = rec
    contact_forces(
        i, com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table, mu, p, False, out
    )
    c, s = math.cos(theta[i]), math.sin(theta[i])
    r_des[row, i], r_calc[row, i], r_act[row, i] = des, est, theta[i]
    r_force[row, i] = (out[OUT_NORMAL] + out[OUT_NORMAL + 1]) / 2
    for f in range(2):
        r_normal[row, f, i] = out[OUT_NORMAL + f]
        fx, fy = out[OUT_TIP_FORCE + 2 * f], out[OUT_TIP_FORCE + 2 * f + 1]
        r_tang[row, f, i] = -(-fx * s + fy * c)
        for x in range(2):
            r_point[row, f, x, i] = out[OUT_POINT + 2 * f + x]
            r_tip[row, f, x, i] = tip[f, x, i]
    r_lift[row, i] = lift
    r_base[row, i] = com[1, i] - p[P_COM_HEIGHT] * math.cos(theta[i])


@njit(cache=True, error_model="numpy")
def _diverged(i, st, start):
    """Whether trial ``i`` left the valid range (non-finite, spinning or flung away; the
    check of :func:`.runs._restore_diverged`)."""
    com, theta, omega, tip = st[0], st[2], st[3], st[4]
    ok = math.isfinite(theta[i]) and math.isfinite(com[0, i]) and math.isfinite(com[1, i])
    ok = ok and abs(theta[i]) < DIVERGED_TILT_RAD and abs(omega[i]) < DIVERGED_RATE_RAD_S
    for f in range(2):
        for x in range(2):
            travel = abs(tip[f, x, i] - start[4][f, x, i])
            ok = ok and math.isfinite(tip[f, x, i]) and travel < DIVERGED_TIP_TRAVEL_M
    return not ok


@njit(cache=True, error_model="numpy")
def _restore(i, st, start, normal):
    """Put trial ``i`` back to its starting state, tip forces zero."""
    com, vel, theta, omega, tip, tip_vel, stick_tip, stick_table = st
    com0, vel0, theta0, omega0, tip0, tip_vel0, stick_tip0, stick_table0 = start
    theta[i], omega[i] = theta0[i], omega0[i]
    for a in range(2):
        com[a, i], vel[a, i] = com0[a, i], vel0[a, i]
        stick_tip[a, i], stick_table[a, i] = stick_tip0[a, i], stick_table0[a, i]
        normal[a, i] = 0.0
        for x in range(2):
            tip[a, x, i], tip_vel[a, x, i] = tip0[a, x, i], tip_vel0[a, x, i]


# parallel=True rather than threads over nogil functions: numba outlines the prange body with its
# array arguments marked noalias, which doubles the per-trial speed (measured); the price is about
# 16 s of compilation per loop, once per machine (cached).
@njit(cache=True, error_model="numpy", parallel=True)
def run_ticks(
    tick0, tick1, record_every, st, start, cs, settings, p, q, array, normal, z, zrow, zused,
    diverged, rec,
) -> None:  # fmt: skip
    """Run servo ticks ``tick0 .. tick1 - 1`` of every trial (controller, record, physics).

    Each trial runs its ticks in one thread: the controller tick (:func:`_tick`), its traces
    into ``rec`` at every ``record_every``-th tick (row ``tick // record_every``), the
    physics' ``substeps`` steps (:func:`.physics.advance_trial`), and the divergence check
    (a diverged trial is put back to ``start``, stopped, and its time noted in ``diverged``).

    Parameters
    ----------
    tick0, tick1 : int
        The ticks to run.
    record_every : int
        Record every k-th tick.
    st, start : tuple of arrays
        :func:`state_arrays` of the state (updated) and of the starting state.
    cs : tuple of arrays
        :func:`controller_arrays` (updated).
    settings, p, q, array
        From :func:`inputs`.
    normal : (2, N) array
        Tip normal forces at the current state (updated).
    z, zrow, zused
        :meth:`NoiseFrames.buffer` (``zused`` updated).
    diverged : (N,) array
        Time each trial diverged, s (inf: never; updated).
    rec : tuple of arrays
        The traces (see :func:`_record`).
    """
    n = st[2].shape[0]
    servo = q[Q_SERVO]
    sub = int(q[Q_SUB])
    mu = settings[1]
    frames = np.empty((n, array[1].shape[0], array[2].shape[0]))
    outs = np.empty((n, OUT_SIZE))
    for i in prange(n):  # trials are independent: threads cannot change results
        frame, out = frames[i], outs[i]
        for tick in range(tick0, tick1):
            t = tick / servo
            est, des, lift = _tick(
                i, tick, t, st, cs, settings, q, normal, array, z, zrow, zused, frame
            )
            if tick % record_every == 0:
                _record(i, tick // record_every, est, des, lift, st, mu, p, out, rec)
            advance_trial(
                i, sub, st[0], st[1], st[2], st[3], st[4], st[5], st[6], st[7], cs[17], mu, p,
                normal, out,
            )  # fmt: skip
            if _diverged(i, st, start):
                _restore(i, st, start, normal)
                if not math.isfinite(diverged[i]):
                    diverged[i] = t + 1 / servo
                cs[0][i] = _STOPPED


@njit(cache=True, error_model="numpy", parallel=True)
def hold_ticks(
    tick0, tick1, base, limit, st, start, cs, settings, p, q, array, normal, z, zrow, zused,
    failed, trace,
) -> None:  # fmt: skip
    """Servo ticks ``tick0 .. tick1 - 1`` of a held grasp, physics first (the loop of the
    period-map analysis, :func:`.hold.run_ticks`).

    Each tick: the physics' substeps; a trial that left the valid range (non-finite,
    ``|theta| >= 1`` rad, spinning, or a tip 5 cm from its start) is put back to ``start``
    and ``failed[i]`` set to the tick after ``base`` if it was above ``limit``; the
    controller tick; a failed trial's command zeroed; ``trace[tick - base - 1, i]`` the
    orientation after the physics (if ``trace`` has rows).
    """
    n = st[2].shape[0]
    servo = q[Q_SERVO]
    sub = int(q[Q_SUB])
    mu = settings[1]
    theta, omega, tip = st[2], st[3], st[4]
    frames = np.empty((n, array[1].shape[0], array[2].shape[0]))
    outs = np.empty((n, OUT_SIZE))
    for i in prange(n):  # trials are independent: threads cannot change results
        frame, out = frames[i], outs[i]
        for j in range(tick0, tick1):
            advance_trial(
                i, sub, st[0], st[1], st[2], st[3], st[4], st[5], st[6], st[7], cs[17], mu, p,
                normal, out,
            )  # fmt: skip
            ok = math.isfinite(theta[i]) and abs(theta[i]) < HOLD_DIVERGED_TILT_RAD
            ok = ok and abs(omega[i]) < DIVERGED_RATE_RAD_S
            for f in range(2):
                for x in range(2):
                    ok = ok and abs(tip[f, x, i] - start[4][f, x, i]) < HOLD_DIVERGED_TIP_TRAVEL_M
            if not ok:
                _restore(i, st, start, normal)
                if failed[i] > limit:
                    failed[i] = j - base
            _tick(i, j, j / servo, st, cs, settings, q, normal, array, z, zrow, zused, frame)
            if failed[i] <= limit:
                cs[17][0, 0, i], cs[17][0, 1, i] = 0.0, 0.0
                cs[17][1, 0, i], cs[17][1, 1, i] = 0.0, 0.0
            if trace.shape[0] > 0:
                trace[j - base - 1, i] = theta[i]


_ANNOUNCED = [False]


def announce_compile(stream=None) -> bool:
    """Print one line before numba compiles the loop for the first time on this machine.

    The compiled loop is cached in ``__pycache__`` (``kernel.*.nbi`` index files, valid while
    they are newer than this source file); without a valid cache the first call compiles for
    about a minute. Returns whether it printed.
    """
    import sys
    from pathlib import Path

    if _ANNOUNCED[0]:
        return False
    _ANNOUNCED[0] = True
    here = Path(__file__)
    index = list((here.parent / "__pycache__").glob("kernel.*.nbi"))
    fresh = [p for p in index if p.stat().st_mtime >= here.stat().st_mtime]
    if fresh:
        return False
    print(
        "compiling the simulation once (about a minute; cached for later runs)",
        file=sys.stderr if stream is None else stream,
        flush=True,
    )
    return True
