"""Running the Sec. 5.1 scenario and the Sec. 2 squeeze: initial states, the servo loop, traces.

* :func:`scenario_duration`, :func:`standing_state` and :func:`grasped_state`: the length of
  the scenario and the states it starts from (the peg upright on the table, or held clear of
  it between level tips).
* :class:`Run`: the traces of a batch at the servo rate; :func:`contact_points`.
* :func:`simulate`: every trial of a batch at once through the scenario, in the compiled
  kernel or the numpy reference loop, stopping trials whose motion diverges.
* :func:`squeeze`: the Sec. 2 experiment, level tips closing on a tilted peg.

Above :mod:`.trials`, below :mod:`.experiments`; re-exported by :mod:`.scenario`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .. import validation as v
from ..params import SimulationModel
from ..setup import current
from . import kernel
from .controller import (
    ControllerState,
    Mode,
    approach_half_span,
    controller_tick,
    unchecked_phase_times,
)
from .physics import (
    DIVERGED_RATE_RAD_S,
    DIVERGED_TILT_RAD,
    DIVERGED_TIP_TRAVEL_M,
    MAX_FORCE_N,
    State,
    advance_state,
    check_model,
    check_state,
    choice,
    clockwise_deg,
    describe,
    model_vector,
    scalar,
    theta_from_clockwise_deg,
    unchecked_contact_wrench,
    whole,
)
from .sensing import ArraySensor, is_tactile
from .trials import Trials, check_trials

_HELD_CLEARANCE = 0.05
"""Height by which :func:`grasped_state` lifts the peg and tips clear of the table, m."""


def scenario_duration(m: SimulationModel | None = None) -> float:
    """Length of the Sec. 5.1 scenario, s: approach, then the phases of
    :func:`~.controller.phase_times` to the end of the final hold.

    Parameters
    ----------
    m : SimulationModel, optional
        Approach and trajectory timing (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    float
    """
    m = current().simulation if m is None else m
    check_model("m", m)
    approach = (m.approach_gap + m.handle_width) / m.approach_speed
    return unchecked_phase_times(approach, m).end


def _level_tips(half_span, height: float, n: int) -> np.ndarray:
    """Tip centres (finger, xy, N) at ``-+half_span`` from the midline, at ``height``."""
    tip = np.zeros((2, 2, n))
    tip[0, 0], tip[1, 0] = -half_span, half_span
    tip[:, 1] = height
    return tip


def standing_state(trials: Trials, m: SimulationModel | None = None) -> State:
    """Peg upright on the table at its offset, fingers open and level (start of Sec. 5.1).

    Parameters
    ----------
    trials : Trials
        Per-trial base offsets.
    m : SimulationModel, optional
        Geometry (default: the setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    State
    """
    m = current().simulation if m is None else m
    check_trials("trials", trials)
    check_model("m", m)
    n = trials.n
    com = np.array(
        [
            -trials.offset,
            np.full(n, m.com_height - m.peg_mass * m.gravity / (2 * m.table_stiffness)),
        ]
    )
    tip = _level_tips(approach_half_span(0.0, m), m.grasp_height, n)
    return State.at_rest(com, np.zeros(n), tip)


def grasped_state(
    trials: Trials,
    tilt_deg: ArrayLike = 0.0,
    m: SimulationModel | None = None,
    *,
    squeeze: float | None = None,
) -> State:
    """Peg held clear of the table between level tips, for the stiffness study and tests.

    Parameters
    ----------
    trials : Trials
        Sets the number of trials.
    tilt_deg : array_like
        Peg tilt, degrees from vertical, positive clockwise, strictly between -45 and 45; a
        scalar or one per trial.
    m : SimulationModel, optional
        Geometry and contact stiffness (default: the setup in force,
        :func:`tactstiff.setup.current`).
    squeeze : float, optional
        Normal force whose indentation of the cover the tips start at, N, in [0,
        :data:`MAX_FORCE_N`] (default the grasp force).

    Returns
    -------
    State

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range, or ``tilt_deg`` and ``trials`` when the tilts are
        not one per trial.
    """
    m = current().simulation if m is None else m
    check_trials("trials", trials)
    check_model("m", m)
    n = trials.n
    tilt = v.in_open_interval("tilt_deg", tilt_deg, -45.0, 45.0)
    if tilt.shape not in ((), (1,), (n,)):
        raise ValueError(
            f"tilt_deg (shape {tilt.shape}) must be a scalar or one tilt per trial of trials ({n})"
        )
    if squeeze is not None:
        squeeze = float(v.in_closed_interval("squeeze", scalar("squeeze", squeeze), 0, MAX_FORCE_N))
    theta = theta_from_clockwise_deg(np.broadcast_to(tilt, (n,)))
    indent = (m.grasp_force if squeeze is None else squeeze) / m.contact_stiffness
    half_span = (m.handle_width / 2 + m.tip_radius - indent) / np.cos(theta)
    tip = _level_tips(half_span, m.grasp_height, n)
    # mid-plane through the midpoint of the tips at the grasp height (friction.derivation)
    ey = np.array([-np.sin(theta), np.cos(theta)])
    offset_along_axis = m.com_height - m.grasp_height
    com = np.array([np.zeros(n), np.full(n, m.grasp_height)]) + offset_along_axis * ey
    com[1] += _HELD_CLEARANCE
    tip[:, 1] += _HELD_CLEARANCE
    return State.at_rest(com, theta, tip)


@dataclass(frozen=True)
class Run:
    """Recorded traces of a batch at the servo rate; orientations in degrees from vertical,
    positive clockwise.

    Attributes
    ----------
    time_s : (T,) array
    desired_deg, calculated_deg, actual_deg : (T, N) arrays
        Desired orientation, the controller's estimate (eq 6) and the true peg orientation.
    grasp_force_n : (T, N) array
        Mean of the two tip normal forces.
    contact_normal_n : (T, 2, N) array
        Normal force of each tip on the handle (finger 1, finger 2), N.
    contact_tangential_n : (T, 2, N) array
        Friction force of each tip on the handle along the face, towards the peg's top
        (``+y`` of the body frame), N; the friction-cone check of
        :func:`~.margins.friction_margin` compares it with ``mu`` times the normal force.
    contact_point_m : (T, 2, 2, N) array
        True contact point on each tip (finger, xy), m, in the hand frame.
    tip_m : (T, 2, 2, N) array
        Tip centres (finger, xy), m, in the hand frame.
    lift_m : (T, N) array
        Desired lift of the centre of compliance.
    peg_height_m : (T, N) array
        Height of the peg's base centre above the table.
    t_grasp_s : (N,) array
        Time of the switch to stiffness control (both tips in contact).
    diverged_s : (N,) array
        Time at which a trial's motion diverged (an unstable controller), inf if never; its
        traces are NaN from then on.
    trials : Trials
    """

    time_s: np.ndarray
    desired_deg: np.ndarray
    calculated_deg: np.ndarray
    actual_deg: np.ndarray
    grasp_force_n: np.ndarray
    contact_normal_n: np.ndarray
    contact_tangential_n: np.ndarray
    contact_point_m: np.ndarray
    tip_m: np.ndarray
    lift_m: np.ndarray
    peg_height_m: np.ndarray
    t_grasp_s: np.ndarray
    diverged_s: np.ndarray
    trials: Trials

    def at(self, t_s: float) -> int:
        """Index of the sample nearest ``t_s`` (s)."""
        return int(np.argmin(np.abs(self.time_s - t_s)))


def check_run(name: str, run: object) -> Run:
    """``run`` itself if it is a :class:`Run` (:func:`simulate`, :func:`squeeze`).

    Else a ``TypeError`` naming ``name``.
    """
    return v.instance(name, run, Run, "simulate")


class _Recorder:
    """Collects the traces of a batch, one row per recorded servo tick."""

    _PER_TRIAL = ("des", "calc", "act", "force", "lift", "base")
    _PER_CONTACT = ("normal", "tangential")
    _PER_POINT = ("point", "tip")

    def __init__(self) -> None:
        self.rows: dict[str, list] = {
            k: [] for k in ("t", *self._PER_TRIAL, *self._PER_CONTACT, *self._PER_POINT)
        }

    def add(
        self,
        t: float,
        s: State,
        mu: np.ndarray,
        theta_des: np.ndarray,
        theta_est: np.ndarray,
        lift: np.ndarray,
        m: SimulationModel,
    ) -> None:
        """Record one servo tick (angles in rad, counter-clockwise)."""
        r = self.rows
        w = unchecked_contact_wrench(s, mu, m)
        # friction force on the peg along the face tangent t = (-sin, cos): -(tip force . t)
        c, sn = np.cos(s.theta), np.sin(s.theta)
        tangential = -(-w["force_tip"][:, 0] * sn + w["force_tip"][:, 1] * c)
        r["t"].append(t)
        r["des"].append(theta_des)
        r["calc"].append(theta_est)
        r["act"].append(s.theta.copy())
        r["force"].append(w["normal"].mean(axis=0))
        r["normal"].append(w["normal"])
        r["tangential"].append(tangential)
        r["point"].append(w["point"])
        r["tip"].append(s.tip.copy())
        r["lift"].append(lift)
        r["base"].append(_base_centre(s, m)[1])

    def run(self, t_grasp: np.ndarray, trials: Trials, diverged: np.ndarray | None = None) -> Run:
        """The recorded traces as a :class:`Run`, NaN after each trial's divergence."""
        r = {k: np.array(v) for k, v in self.rows.items()}
        diverged = np.full(trials.n, np.inf) if diverged is None else diverged
        dead = r["t"][:, None] >= diverged[None, :]
        for k in self._PER_TRIAL:
            r[k] = np.where(dead, np.nan, r[k])
        for k in self._PER_CONTACT:
            r[k] = np.where(dead[:, None, :], np.nan, r[k])
        for k in self._PER_POINT:
            r[k] = np.where(dead[:, None, None, :], np.nan, r[k])
        return Run(
            time_s=r["t"],
            desired_deg=clockwise_deg(r["des"]),
            calculated_deg=clockwise_deg(r["calc"]),
            actual_deg=clockwise_deg(r["act"]),
            grasp_force_n=r["force"],
            contact_normal_n=r["normal"],
            contact_tangential_n=r["tangential"],
            contact_point_m=r["point"],
            tip_m=r["tip"],
            lift_m=r["lift"],
            peg_height_m=r["base"],
            t_grasp_s=t_grasp,
            diverged_s=diverged,
            trials=trials,
        )


def _base_centre(s: State, m: SimulationModel) -> tuple[np.ndarray, np.ndarray]:
    """Centre of the peg's base (x, y), m (as the compiled contact model computes it)."""
    return s.com[0] + m.com_height * np.sin(s.theta), s.com[1] - m.com_height * np.cos(s.theta)


def contact_points(s: State, m: SimulationModel) -> np.ndarray:
    """Contact point on each handle face: the foot of the perpendicular from the tip centre
    (where the face normal passes through it, Sec. 2), as the compiled contact model has it.

    Parameters
    ----------
    s : State
        Mechanical state.
    m : SimulationModel
        Geometry.

    Returns
    -------
    numpy.ndarray
        Shape (finger, xy, N), m.

    Raises
    ------
    ValueError, TypeError
        If ``s`` is not a finite :class:`State` or ``m`` not a model.
    """
    check_state("s", s)
    check_model("m", m)
    c, sn = np.cos(s.theta), np.sin(s.theta)
    bx, by = _base_centre(s, m)
    side = np.array([[-1.0], [1.0]])
    gap = side * ((s.tip[:, 0] - bx) * c + (s.tip[:, 1] - by) * sn) - m.handle_width / 2
    return np.stack([s.tip[:, 0] - side * gap * c, s.tip[:, 1] - side * gap * sn], axis=1)


MAX_DURATION_S = 600.0
"""Longest simulated time of one call, s (ten minutes: a run of that length takes minutes)."""


def min_duration_s() -> float:
    """Shortest simulated time of one call, s: one servo tick of the hand of the setup in
    force (:func:`tactstiff.setup.current`), so a run records a sample."""
    return 1 / current().hand.servo_rate


MAX_SAMPLES = 10_000_000
"""Most recorded samples (servo ticks recorded times trials) of one run: each takes about
150 bytes of traces, so this bounds a run's memory near 1.5 GB."""

MAX_HOLD_STIFFNESS = 1e5
"""Stiffest height servo of :func:`squeeze`, N/m."""

MAX_HOLD_DAMPING = 100.0
"""Most damped height servo of :func:`squeeze`, N s/m."""


def simulate(
    trials: Trials,
    *,
    duration: float | None = None,
    model: SimulationModel | None = None,
    state: State | None = None,
    record_every: int = 1,
    progress: bool = False,
    engine: str = "compiled",
    sensor: ArraySensor | None = None,
) -> Run:
    """Run every trial of ``trials`` at once through the Sec. 5.1 scenario.

    Parameters
    ----------
    trials : Trials
        From :func:`make_trials`.
    duration : float, optional
        Simulated time, s, in [:func:`min_duration_s`, :data:`MAX_DURATION_S`] (default
        :func:`scenario_duration`).
    model : SimulationModel, optional
        Physical and controller parameters (default: the setup in force,
        :func:`tactstiff.setup.current`, whose hand also sets the servo rate).
    state : State, optional
        Initial state (default :func:`standing_state`: the peg upright on the table), finite,
        one column per trial. A state whose tips already press harder than the contact
        threshold switches to stiffness control at the first tick.
    record_every : int
        Record every k-th servo tick (1: 500 Hz), 1 to 10**6; the recorded samples times
        the trials must not exceed :data:`MAX_SAMPLES`.
    progress : bool
        Show a progress bar (tqdm, stderr).
    engine : {"compiled", "numpy"}
        ``"compiled"``: the servo loop of :mod:`.kernel` (controller, tactile scan and
        physics in one compiled loop per trial). ``"numpy"``: the reference loop, the
        controller of :func:`.controller.controller_tick` stepping the whole batch per tick
        (about a hundred times slower; the tests hold the two to 1e-9).
    sensor : ArraySensor, optional
        The tactile array on each fingertip and its read-out (default: the setup in force's,
        ``ArraySensor()``; the paper's 8 x 8; another array than the setup's needs the
        compiled engine).

    Returns
    -------
    Run
        A trial whose motion diverged has NaN traces from :attr:`Run.diverged_s` on.

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range (or ``state`` and ``trials`` whose trials differ).
    """
    model = current().simulation if model is None else model
    sensor = ArraySensor() if sensor is None else sensor
    servo = current().hand.servo_rate
    check_trials("trials", trials)
    check_model("model", model)
    sub = _substeps(model)
    duration = scenario_duration(model) if duration is None else _duration("duration", duration)
    record_every = whole("record_every", record_every, 1, 10**6)
    n = trials.n
    ticks = round(duration * servo)
    samples = -(-ticks // record_every) * n
    if samples > MAX_SAMPLES:
        raise ValueError(
            f"duration, record_every and trials would record {samples} samples, more than "
            f"{MAX_SAMPLES} (memory): shorten the run, record less often or split the trials"
        )
    if state is not None:
        check_state("state", state)
        if state.theta.shape != (n,):
            raise ValueError(f"state has {state.theta.shape[0]} trials, trials has {n}")
    if not isinstance(sensor, ArraySensor):
        raise TypeError(f"sensor must be an ArraySensor (got {describe(sensor)})")
    engine = choice("engine", engine, ENGINES)
    if engine == "numpy" and sensor != ArraySensor():
        raise ValueError(
            "engine='numpy' reads the array of the setup in force only: use engine='compiled'"
        )
    s = standing_state(trials, model) if state is None else state.copy()
    ctl = ControllerState.start(n, model.tactile_latency_frames, rows=sensor.array.rows)
    # one generator per noisy tactile trial, so a trial's noise does not depend on the batch
    noisy = trials.noise & is_tactile(trials.sensing)
    gens = [
        np.random.default_rng(int(seed)) if use else None
        for seed, use in zip(trials.seed, noisy, strict=True)
    ]
    p = model_vector(model)
    mu = np.ascontiguousarray(trials.mu, dtype=float)
    normal = np.zeros((2, n))
    advance_state(s, 0, ctl.command, mu, p, normal)
    start = s.copy()
    diverged = np.full(n, np.inf)
    bar = _progress(ticks, progress, f"simulate {n} trial(s)")
    if engine == "compiled":
        return _simulate_compiled(s, start, ctl, normal, trials, gens, model, ticks, sub,
                                  record_every, diverged, bar if progress else None,
                                  sensor)  # fmt: skip
    rec = _Recorder()
    for tick in range(ticks):
        t = tick / servo
        theta_est, theta_des, lift = controller_tick(tick, t, s, normal, ctl, trials, gens, model)
        if tick % record_every == 0:
            rec.add(t, s, mu, theta_des, theta_est, lift, model)
        advance_state(s, sub, ctl.command, mu, p, normal)
        _freeze_diverged(s, start, normal, ctl, diverged, t + 1 / servo)
        bar(1)
    bar(None)
    return rec.run(ctl.t_switch.copy(), trials, diverged)


ENGINES = ("compiled", "numpy")
"""The servo loops of :func:`simulate`: the compiled kernel and the numpy reference."""

_NOISE_CHUNK_BYTES = 64 * 2**20
"""Largest read-out noise drawn ahead for one chunk of ticks of :func:`simulate`, bytes."""


def _simulate_compiled(
    s, start, ctl, normal, trials, gens, model, ticks, sub, record_every, diverged, bar, sensor
) -> Run:
    """:func:`simulate`'s servo loop in the compiled kernel, in chunks of ticks (the noise
    each chunk may use is drawn ahead; the progress bar moves per chunk)."""
    n = trials.n
    servo = current().hand.servo_rate
    if bar is not None:
        kernel.announce_compile()
    p, q, settings, array = kernel.inputs(trials, model, ctl, sub, sensor)
    noise = kernel.NoiseFrames(gens, trials.tactile_rate, sensor)
    rows = -(-ticks // record_every)
    shapes = [(), (), (), (), (2,), (2,), (2, 2), (2, 2), (), ()]
    rec = tuple(np.full((rows, *sh, n), np.nan) for sh in shapes)
    chunk = ticks
    if noise.noisy.size:  # noise drawn ahead: about rate / servo blocks per trial and tick
        block = np.prod(noise.shape) * 8 * noise.rates.max() / servo
        chunk = max(1, int(_NOISE_CHUNK_BYTES / (block * noise.noisy.size)))
    if bar is not None:
        chunk = min(chunk, max(1, -(-ticks // 20)))  # at least 20 progress updates
    st, st0, cs = kernel.state_arrays(s), kernel.state_arrays(start), kernel.controller_arrays(ctl)
    for tick0 in range(0, ticks, chunk):
        tick1 = min(ticks, tick0 + chunk)
        z, zrow, zused = noise.buffer(tick1 - tick0)
        kernel.run_ticks(tick0, tick1, record_every, st, st0, cs, settings, p, q, array, normal,
                         z, zrow, zused, diverged, rec)  # fmt: skip
        noise.keep()
        if bar is not None:
            bar(tick1 - tick0)
    if bar is not None:
        bar(None)
    des, calc, act, force, nrm, tang, point, tip, lift, base = rec
    time_s = np.arange(0, ticks, record_every) / servo
    dead = time_s[:, None] >= diverged[None, :]
    nan_after = lambda a: np.where(dead.reshape(dead.shape[0], *([1] * (a.ndim - 2)), n), np.nan, a)  # noqa: E731
    return Run(
        time_s=time_s,
        desired_deg=clockwise_deg(nan_after(des)),
        calculated_deg=clockwise_deg(nan_after(calc)),
        actual_deg=clockwise_deg(nan_after(act)),
        grasp_force_n=nan_after(force),
        contact_normal_n=nan_after(nrm),
        contact_tangential_n=nan_after(tang),
        contact_point_m=nan_after(point),
        tip_m=nan_after(tip),
        lift_m=nan_after(lift),
        peg_height_m=nan_after(base),
        t_grasp_s=ctl.t_switch.copy(),
        diverged_s=diverged,
        trials=trials,
    )


def _duration(name: str, value: object) -> float:
    """A simulated time in [:func:`min_duration_s`, :data:`MAX_DURATION_S`], s."""
    t = scalar(name, value)
    shortest = min_duration_s()
    if not shortest <= t <= MAX_DURATION_S:
        raise ValueError(
            f"{name} must lie in [{shortest:g}, {MAX_DURATION_S:g}] s (got {t:g}): at "
            "least one servo tick, and longer runs take hours"
        )
    return t


def _substeps(m: SimulationModel) -> int:
    """Integration steps per servo tick (the hand's of the setup in force); ``m.dt`` must
    divide the servo period."""
    servo = current().hand.servo_rate
    sub = round(1 / (m.dt * servo))
    if sub < 1 or abs(sub * m.dt * servo - 1) > 1e-9:
        raise ValueError(
            f"model.dt must divide the servo period ({1e3 / servo:g} ms at {servo:g} Hz)"
        )
    return sub


def _freeze_diverged(s: State, start: State, normal, ctl, diverged, t) -> None:
    """Stop trials whose motion blew up (non-finite, spinning or flung away): restore their
    starting state, zero their command and note the time, so the rest of the batch runs on."""
    bad = _restore_diverged(s, start, normal, diverged, t)
    if bad is not None:
        ctl.mode[bad] = Mode.STOPPED


def _restore_diverged(
    s: State, start: State, normal, diverged, t, *, velocities: bool = False
) -> np.ndarray | None:
    """Put the trials whose motion blew up back to ``start`` and note the time; the mask of
    them, or None. With ``velocities`` a non-finite velocity counts too (the squeeze's
    servo reads the tip velocities)."""
    ok = np.isfinite(s.theta) & np.isfinite(s.tip).all(axis=(0, 1)) & np.isfinite(s.com).all(0)
    if velocities:
        ok &= np.isfinite(s.vel).all(0) & np.isfinite(s.tip_vel).all(axis=(0, 1))
    with np.errstate(invalid="ignore"):
        ok &= (np.abs(s.theta) < DIVERGED_TILT_RAD) & (np.abs(s.omega) < DIVERGED_RATE_RAD_S)
        ok &= (np.abs(s.tip - start.tip) < DIVERGED_TIP_TRAVEL_M).all(axis=(0, 1))
    bad = ~ok
    if not bad.any():
        return None
    for f in s.__dataclass_fields__:
        getattr(s, f)[..., bad] = getattr(start, f)[..., bad]
    normal[:, bad] = 0.0
    diverged[bad & ~np.isfinite(diverged)] = t
    return bad


def squeeze(
    trials: Trials,
    tilt_deg: ArrayLike,
    *,
    duration: float,
    rise_time: float,
    force: float | None = None,
    model: SimulationModel | None = None,
    hold_stiffness: float = 2.0e4,
    hold_damping: float = 40.0,
) -> Run:
    """The Sec. 2 experiment: level tips close on a tilted peg held clear of the table.

    Each tip pushes horizontally with a force rising linearly from 0 to ``force`` in
    ``rise_time``, while a stiff servo, updated every integration step, holds its height, so
    the tip centres stay on one horizontal line as in Fig. 1. Set ``model.gravity = 0`` for
    the pure friction-cone case.

    Parameters
    ----------
    trials : Trials
        Friction coefficients (the sensing scheme is not used).
    tilt_deg : array_like
        Initial tilt, degrees from vertical, positive clockwise, strictly between -45 and
        45; a scalar or one per trial.
    duration : float
        Simulated time, s, in [:func:`min_duration_s`, :data:`MAX_DURATION_S`].
    rise_time : float
        Time for the squeeze force to rise to ``force``, s, in (0, :data:`MAX_DURATION_S`].
    force : float, optional
        Final squeeze force of each tip, N, in [0, :data:`MAX_FORCE_N`] (default
        ``model.grasp_force``).
    model : SimulationModel, optional
        Physical parameters (default: the setup in force, :func:`tactstiff.setup.current`).
    hold_stiffness, hold_damping : float
        Servo holding each tip's height, N/m in (0, :data:`MAX_HOLD_STIFFNESS`] and N s/m in
        [0, :data:`MAX_HOLD_DAMPING`] (stiffer or more damped, the servo updated every
        integration step goes unstable).

    Returns
    -------
    Run
        Samples at the 500 Hz servo rate; ``desired_deg`` and ``calculated_deg`` are NaN
        (there is no controller). A trial whose motion left the valid range (the peg
        squirted out of the grasp, spun or was flung away: a hard squeeze far outside the
        friction cone) has NaN traces from :attr:`Run.diverged_s` on, as in :func:`simulate`.

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range (or ``tilt_deg`` and ``trials`` when the tilts are
        not one per trial).
    """
    model = current().simulation if model is None else model
    m = check_model("model", model)
    check_trials("trials", trials)
    duration = _duration("duration", duration)
    rise_time = scalar("rise_time", rise_time)
    if not 0 < rise_time <= MAX_DURATION_S:
        raise ValueError(f"rise_time must lie in (0, {MAX_DURATION_S:g}] s (got {rise_time:g})")
    if force is None:
        force = m.grasp_force
    else:
        force = float(v.in_closed_interval("force", scalar("force", force), 0, MAX_FORCE_N))
    hold_stiffness = scalar("hold_stiffness", hold_stiffness)
    if not 0 < hold_stiffness <= MAX_HOLD_STIFFNESS:
        raise ValueError(
            f"hold_stiffness must lie in (0, {MAX_HOLD_STIFFNESS:g}] N/m (got {hold_stiffness:g})"
        )
    hold_damping = float(
        v.in_closed_interval(
            "hold_damping", scalar("hold_damping", hold_damping), 0, MAX_HOLD_DAMPING
        )
    )
    if trials.n * round(duration * current().hand.servo_rate) > MAX_SAMPLES:
        raise ValueError(
            f"duration and trials would record more than {MAX_SAMPLES} samples (memory)"
        )
    v.in_open_interval("tilt_deg", tilt_deg, -45.0, 45.0)
    s = grasped_state(trials, tilt_deg, m, squeeze=0.0)
    height = s.tip[:, 1].copy()
    sub = _substeps(m)
    p = model_vector(m)
    mu = np.ascontiguousarray(trials.mu, dtype=float)
    normal = np.zeros((2, trials.n))
    command = np.zeros_like(s.tip)
    rec = _Recorder()
    nan = np.full(trials.n, np.nan)
    start = s.copy()
    diverged = np.full(trials.n, np.inf)
    for k in range(round(duration / m.dt)):
        t = k * m.dt
        push = force * min(t / rise_time, 1.0)
        command[0, 0], command[1, 0] = push, -push
        command[:, 1] = hold_stiffness * (height - s.tip[:, 1]) - hold_damping * s.tip_vel[:, 1]
        command[:, 1] += m.finger_mass * m.gravity
        if k % sub == 0:
            rec.add(t, s, mu, nan, nan, np.zeros(trials.n), m)
        advance_state(s, 1, command, mu, p, normal)
        _restore_diverged(s, start, normal, diverged, t + m.dt, velocities=True)
    return rec.run(np.zeros(trials.n), trials, diverged)


def _progress(total: int, enabled: bool, desc: str):
    """Progress callback: a tqdm bar when enabled, else a no-op; ``cb(None)`` closes it."""
    if not enabled:
        return lambda k: None
    from tqdm import tqdm

    bar = tqdm(total=total, desc=desc, unit="tick", mininterval=0.5, leave=False)
    return lambda k: bar.close() if k is None else bar.update(k)
