"""The Sec. 5.1 experiment: trials, initial states, and the batched grasp-lift-rotate run."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
from numpy.typing import ArrayLike

from .. import friction
from ..params import HAND, PAPER, SIMULATION, TACTILE_ARRAY, SimulationModel
from .controller import (
    FINAL_HOLD,
    ControllerState,
    Mode,
    approach_half_span,
    controller_tick,
    phase_times,
)
from .physics import (
    State,
    advance_state,
    clockwise_deg,
    model_vector,
    theta_from_clockwise_deg,
)
from .sensing import SENSING, Sensing, is_tactile

_HELD_CLEARANCE = 0.05
"""Height by which :func:`grasped_state` lifts the peg and tips clear of the table, m."""


@dataclass(frozen=True)
class Trials:
    """Per-trial settings, each an array of shape ``(N,)``.

    Attributes
    ----------
    sensing : int array
        Sensing scheme, the value of a :class:`~.sensing.Sensing` member.
    mu : array
        Tip-handle friction coefficient.
    offset : array
        Peg base offset from the fingers' midline towards finger 1, m (sets the initial tilt).
    k_theta : array
        Commanded object rotational stiffness, N m/rad.
    tactile_rate : array
        Tactile array update rate, Hz (25 in the paper, 200 for the improved sensor).
    noise : bool array
        Whether the tactile frames carry sensor noise.
    seed : int array
        Seed of the trial's tactile noise generator.
    """

    sensing: np.ndarray
    mu: np.ndarray
    offset: np.ndarray
    k_theta: np.ndarray
    tactile_rate: np.ndarray
    noise: np.ndarray
    seed: np.ndarray

    @property
    def n(self) -> int:
        """Number of trials."""
        return self.sensing.shape[0]

    def take(self, index: ArrayLike) -> Trials:
        """The trials selected by ``index`` (for running them one by one)."""
        idx = np.atleast_1d(index)
        return Trials(*(getattr(self, f)[idx] for f in self.__dataclass_fields__))


def make_trials(
    sensing: str | int | ArrayLike = "none",
    *,
    mu: ArrayLike | None = None,
    offset: ArrayLike | None = None,
    k_theta: ArrayLike | None = None,
    tactile_rate: ArrayLike | None = None,
    noise: ArrayLike = True,
    seed: ArrayLike = 0,
    model: SimulationModel = SIMULATION,
) -> Trials:
    """Build :class:`Trials`, broadcasting every argument to one trial axis.

    Parameters
    ----------
    sensing : str, int or array_like of them
        Names of :data:`SENSING` or :class:`~.sensing.Sensing` members / values.
    mu : array_like, optional
        Tip-handle friction coefficient (default :func:`default_mu`: the ``mu`` at which
        Figure 2 bounds the handle's tilt at 10 deg, Sec. 5.1).
    offset : array_like, optional
        Peg base offset, m (default: the offset that tips the peg to the paper's 14 deg,
        :func:`offset_for_initial_tilt`).
    k_theta : array_like, optional
        Rotational stiffness, N m/rad (default the model's ``k_theta``).
    tactile_rate : array_like, optional
        Tactile scan rate, Hz (default the 25 Hz of Sec. 4.2).
    noise : array_like of bool
        Whether the tactile frames carry sensor noise.
    seed : array_like of int
        Seed of each trial's tactile noise generator.
    model : SimulationModel
        Model the defaults and the checks refer to.

    Returns
    -------
    Trials

    Raises
    ------
    ValueError
        Naming the argument that is out of range.
    """
    names = np.atleast_1d(np.asarray(sensing, dtype=object))
    try:
        codes = np.array(
            [int(SENSING[s]) if isinstance(s, str) else int(s) for s in names.ravel()],
            dtype=np.int64,
        )
    except KeyError as exc:
        raise ValueError(
            f"sensing must be one of {sorted(SENSING)} (got {exc.args[0]!r})"
        ) from None
    if not np.isin(codes, [int(scheme) for scheme in Sensing]).all():
        raise ValueError(f"sensing codes must lie in {min(Sensing):d}..{max(Sensing):d}")
    mu = default_mu(model) if mu is None else mu
    offset = offset_for_initial_tilt(PAPER.initial_tilt_deg, model) if offset is None else offset
    k_theta = model.k_theta if k_theta is None else k_theta
    rate = TACTILE_ARRAY.scan_rate if tactile_rate is None else tactile_rate
    arrays = np.broadcast_arrays(
        codes,
        *(np.asarray(a, dtype=float) for a in (mu, offset, k_theta, rate)),
        np.asarray(noise, dtype=bool),
        np.asarray(seed, dtype=np.int64),
    )
    codes, mu, offset, k_theta, rate, noise, seed = (np.array(a) for a in arrays)
    if np.any(~np.isfinite(mu)) or np.any(mu < 0):
        raise ValueError("mu must be finite and >= 0")
    if np.any(~np.isfinite(offset)) or np.any(np.abs(offset) >= model.handle_width):
        raise ValueError(
            f"offset must be finite and smaller than the handle width "
            f"{model.handle_width * 1e3:g} mm"
        )
    if np.any(~np.isfinite(k_theta)) or np.any(k_theta <= 0):
        raise ValueError("k_theta must be finite and > 0 (N m/rad)")
    if np.any(~np.isfinite(rate)) or np.any(rate <= 0) or np.any(rate > HAND.servo_rate):
        raise ValueError(f"tactile_rate must lie in (0, {HAND.servo_rate:g}] Hz (the servo rate)")
    return Trials(codes, mu, offset, k_theta, rate, noise, seed)


def default_mu(model: SimulationModel = SIMULATION) -> float:
    """Friction coefficient at which Figure 2 bounds the handle's tilt at 10 deg (Sec. 5.1).

    The paper states the 10 deg prediction but not ``mu``; inverting eqs 1-2 for the 20 mm
    handle and 15.7 mm tips gives 0.453.

    Parameters
    ----------
    model : SimulationModel
        Handle width and tip radius.

    Returns
    -------
    float
    """
    return friction.paper_bound_friction(model.handle_width, model.tip_radius)


def offset_for_initial_tilt(tilt_deg: ArrayLike, model: SimulationModel = SIMULATION) -> np.ndarray:
    """Base offset at which finger 1 has tipped the peg to ``tilt_deg`` when finger 2 touches.

    Rigid geometry: the peg pivots on its base corner; with both tips level and touching, the
    handle's mid-plane passes through the midpoint of the tip centres at the grasp height
    ``h``, so ``x0 = w (1 - cos t) + tan t (h - w sin t)`` for base half-width ``w``.

    Parameters
    ----------
    tilt_deg : array_like
        Tilt when the grasp closes, degrees.
    model : SimulationModel
        Base half-width and grasp height.

    Returns
    -------
    numpy.ndarray
        Offset towards finger 1, m.
    """
    t = np.radians(tilt_deg)
    w, h = model.base_half_width, model.grasp_height
    return w * (1 - np.cos(t)) + np.tan(t) * (h - w * np.sin(t))


def scenario_duration(m: SimulationModel = SIMULATION) -> float:
    """Length of the Sec. 5.1 scenario, s: approach, then the phases of
    :func:`~.controller.phase_times` to the end of the final hold.

    Parameters
    ----------
    m : SimulationModel
        Approach and trajectory timing.

    Returns
    -------
    float
    """
    approach = (m.approach_gap + m.handle_width) / m.approach_speed
    return phase_times(approach, m).end


def _level_tips(half_span, height: float, n: int) -> np.ndarray:
    """Tip centres (finger, xy, N) at ``-+half_span`` from the midline, at ``height``."""
    tip = np.zeros((2, 2, n))
    tip[0, 0], tip[1, 0] = -half_span, half_span
    tip[:, 1] = height
    return tip


def standing_state(trials: Trials, m: SimulationModel = SIMULATION) -> State:
    """Peg upright on the table at its offset, fingers open and level (start of Sec. 5.1).

    Parameters
    ----------
    trials : Trials
        Per-trial base offsets.
    m : SimulationModel
        Geometry.

    Returns
    -------
    State
    """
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
    m: SimulationModel = SIMULATION,
    *,
    squeeze: float | None = None,
) -> State:
    """Peg held clear of the table between level tips, for the stiffness study and tests.

    Parameters
    ----------
    trials : Trials
        Sets the number of trials.
    tilt_deg : array_like
        Peg tilt, degrees from vertical, positive clockwise.
    m : SimulationModel
        Geometry and contact stiffness.
    squeeze : float, optional
        Normal force whose indentation of the cover the tips start at, N (default the grasp
        force).

    Returns
    -------
    State
    """
    n = trials.n
    theta = theta_from_clockwise_deg(np.broadcast_to(np.asarray(tilt_deg, dtype=float), (n,)))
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
    contact_point_m : (T, 2, 2, N) array
        True contact point on each tip (finger, xy), m, in the hand frame.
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
    contact_point_m: np.ndarray
    lift_m: np.ndarray
    peg_height_m: np.ndarray
    t_grasp_s: np.ndarray
    diverged_s: np.ndarray
    trials: Trials

    def at(self, t_s: float) -> int:
        """Index of the sample nearest ``t_s`` (s)."""
        return int(np.argmin(np.abs(self.time_s - t_s)))


class _Recorder:
    """Collects the traces of a batch, one row per recorded servo tick."""

    def __init__(self) -> None:
        self.rows: dict[str, list] = {
            k: [] for k in ("t", "des", "calc", "act", "force", "point", "lift", "base")
        }

    def add(
        self,
        t: float,
        s: State,
        normal: np.ndarray,
        theta_des: np.ndarray,
        theta_est: np.ndarray,
        lift: np.ndarray,
        m: SimulationModel,
    ) -> None:
        """Record one servo tick (angles in rad, counter-clockwise)."""
        r = self.rows
        r["t"].append(t)
        r["des"].append(theta_des)
        r["calc"].append(theta_est)
        r["act"].append(s.theta.copy())
        r["force"].append(normal.mean(axis=0))
        r["point"].append(contact_points(s, m))
        r["lift"].append(lift)
        r["base"].append(_base_centre(s, m)[1])

    def run(self, t_grasp: np.ndarray, trials: Trials, diverged: np.ndarray | None = None) -> Run:
        """The recorded traces as a :class:`Run`, NaN after each trial's divergence."""
        r = {k: np.array(v) for k, v in self.rows.items()}
        diverged = np.full(trials.n, np.inf) if diverged is None else diverged
        dead = r["t"][:, None] >= diverged[None, :]
        for k in ("des", "calc", "act", "force", "lift", "base"):
            r[k] = np.where(dead, np.nan, r[k])
        r["point"] = np.where(dead[:, None, None, :], np.nan, r["point"])
        return Run(
            time_s=r["t"],
            desired_deg=clockwise_deg(r["des"]),
            calculated_deg=clockwise_deg(r["calc"]),
            actual_deg=clockwise_deg(r["act"]),
            grasp_force_n=r["force"],
            contact_point_m=r["point"],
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
    """
    c, sn = np.cos(s.theta), np.sin(s.theta)
    bx, by = _base_centre(s, m)
    side = np.array([[-1.0], [1.0]])
    gap = side * ((s.tip[:, 0] - bx) * c + (s.tip[:, 1] - by) * sn) - m.handle_width / 2
    return np.stack([s.tip[:, 0] - side * gap * c, s.tip[:, 1] - side * gap * sn], axis=1)


def simulate(
    trials: Trials,
    *,
    duration: float | None = None,
    model: SimulationModel = SIMULATION,
    state: State | None = None,
    record_every: int = 1,
    progress: bool = False,
) -> Run:
    """Run every trial of ``trials`` at once through the Sec. 5.1 scenario.

    Parameters
    ----------
    trials : Trials
        From :func:`make_trials`.
    duration : float, optional
        Simulated time, s (default :func:`scenario_duration`).
    model : SimulationModel
        Physical and controller parameters.
    state : State, optional
        Initial state (default :func:`standing_state`: the peg upright on the table). A state
        whose tips already press harder than the contact threshold switches to stiffness
        control at the first tick.
    record_every : int
        Record every k-th servo tick (1: 500 Hz).
    progress : bool
        Show a progress bar (tqdm, stderr).

    Returns
    -------
    Run
    """
    sub = _substeps(model)
    duration = scenario_duration(model) if duration is None else float(duration)
    if not duration > 0:
        raise ValueError(f"duration must be > 0 s (got {duration})")
    if int(record_every) < 1:
        raise ValueError("record_every must be >= 1")
    n = trials.n
    s = standing_state(trials, model) if state is None else state.copy()
    if s.theta.shape != (n,):
        raise ValueError(f"state has {s.theta.shape[0]} trials, trials has {n}")
    ctl = ControllerState.start(n, model.tactile_latency_frames)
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
    ticks = round(duration * HAND.servo_rate)
    start = s.copy()
    diverged = np.full(n, np.inf)
    rec = _Recorder()
    bar = _progress(ticks, progress, f"simulate {n} trial(s)")
    for tick in range(ticks):
        t = tick / HAND.servo_rate
        theta_est, theta_des, lift = controller_tick(tick, t, s, normal, ctl, trials, gens, model)
        if tick % record_every == 0:
            rec.add(t, s, normal, theta_des, theta_est, lift, model)
        advance_state(s, sub, ctl.command, mu, p, normal)
        _freeze_diverged(s, start, normal, ctl, diverged, t + 1 / HAND.servo_rate)
        bar(1)
    bar(None)
    return rec.run(ctl.t_switch.copy(), trials, diverged)


def _substeps(m: SimulationModel) -> int:
    """Integration steps per servo tick; ``m.dt`` must divide the servo period."""
    sub = round(1 / (m.dt * HAND.servo_rate))
    if sub < 1 or abs(sub * m.dt * HAND.servo_rate - 1) > 1e-9:
        raise ValueError(
            f"model.dt must divide the servo period ({1e3 / HAND.servo_rate:g} ms at "
            f"{HAND.servo_rate:g} Hz)"
        )
    return sub


def _freeze_diverged(s: State, start: State, normal, ctl, diverged, t) -> None:
    """Stop trials whose motion blew up (non-finite, spinning or flung away): restore their
    starting state, zero their command and note the time, so the rest of the batch runs on."""
    ok = np.isfinite(s.theta) & np.isfinite(s.tip).all(axis=(0, 1)) & np.isfinite(s.com).all(0)
    with np.errstate(invalid="ignore"):
        ok &= (np.abs(s.theta) < 1.5) & (np.abs(s.omega) < 1e3)
        ok &= (np.abs(s.tip - start.tip) < 0.5).all(axis=(0, 1))
    bad = ~ok
    if not bad.any():
        return
    for f in s.__dataclass_fields__:
        getattr(s, f)[..., bad] = getattr(start, f)[..., bad]
    normal[:, bad] = 0.0
    ctl.mode[bad] = Mode.STOPPED
    diverged[bad & ~np.isfinite(diverged)] = t


def squeeze(
    trials: Trials,
    tilt_deg: ArrayLike,
    *,
    duration: float,
    rise_time: float,
    force: float | None = None,
    model: SimulationModel = SIMULATION,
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
        Initial tilt, degrees from vertical, positive clockwise.
    duration : float
        Simulated time, s.
    rise_time : float
        Time for the squeeze force to rise to ``force``, s.
    force : float, optional
        Final squeeze force of each tip, N (default ``model.grasp_force``).
    model : SimulationModel
        Physical parameters.
    hold_stiffness, hold_damping : float
        Servo holding each tip's height, N/m and N s/m.

    Returns
    -------
    Run
        Samples at the 500 Hz servo rate; ``desired_deg`` and ``calculated_deg`` are NaN.
    """
    m = model
    if not (duration > 0 and rise_time > 0):
        raise ValueError("duration and rise_time must be > 0 s")
    force = m.grasp_force if force is None else float(force)
    s = grasped_state(trials, tilt_deg, m, squeeze=0.0)
    height = s.tip[:, 1].copy()
    sub = _substeps(m)
    p = model_vector(m)
    mu = np.ascontiguousarray(trials.mu, dtype=float)
    normal = np.zeros((2, trials.n))
    command = np.zeros_like(s.tip)
    rec = _Recorder()
    nan = np.full(trials.n, np.nan)
    for k in range(round(duration / m.dt)):
        t = k * m.dt
        push = force * min(t / rise_time, 1.0)
        command[0, 0], command[1, 0] = push, -push
        command[:, 1] = hold_stiffness * (height - s.tip[:, 1]) - hold_damping * s.tip_vel[:, 1]
        command[:, 1] += m.finger_mass * m.gravity
        if k % sub == 0:
            rec.add(t, s, normal, nan, nan, np.zeros(trials.n), m)
        advance_state(s, 1, command, mu, p, normal)
    return rec.run(np.zeros(trials.n), trials)


def _progress(total: int, enabled: bool, desc: str):
    """Progress callback: a tqdm bar when enabled, else a no-op; ``cb(None)`` closes it."""
    if not enabled:
        return lambda k: None
    from tqdm import tqdm

    bar = tqdm(total=total, desc=desc, unit="tick", mininterval=0.5, leave=False)
    return lambda k: bar.close() if k is None else bar.update(k)


# --- the paper's experiment (Figs 5 and 6) ----------------------------------------------------


@dataclass(frozen=True)
class GraspSummary:
    """The numbers of Sec. 5.1 for one trial of a :class:`Run` (degrees from vertical).

    Attributes
    ----------
    initial_tilt_deg : float
        Tilt when the second finger touches and the grasp closes (paper: 14).
    settled_tilt_deg : float
        Tilt once the grasp force has risen, before lifting (paper: about 6.5).
    lifted_tilt_deg : float
        Tilt after the lift, before the rotation.
    persistent_error_deg : float
        Mean of actual minus calculated orientation over the rotation (no tactile: the
        error the controller cannot see).
    residual_error_deg : float
        Actual minus desired orientation at the end of the run.
    tracking_rms_deg : float
        RMS of actual minus desired orientation over the rotation.
    """

    initial_tilt_deg: float
    settled_tilt_deg: float
    lifted_tilt_deg: float
    persistent_error_deg: float
    residual_error_deg: float
    tracking_rms_deg: float


def summarize(run: Run, trial: int = 0, model: SimulationModel = SIMULATION) -> GraspSummary:
    """The Sec. 5.1 numbers of one trial.

    Parameters
    ----------
    run : Run
        From :func:`simulate`.
    trial : int
        Trial index in the batch.
    model : SimulationModel
        The trajectory timing the run used (:func:`~.controller.phase_times`).

    Returns
    -------
    GraspSummary
        The tilts are read 50 ms before the lift and before the rotation start.
    """
    t, k = run.time_s, trial
    if not np.isfinite(run.t_grasp_s[k]):
        raise ValueError(f"trial {k} never closed its grasp")
    phases = phase_times(run.t_grasp_s[k], model)
    before = 0.05  # s: tilts read just before the lift and the rotation start
    rot = (t >= phases.rotation_start) & (t <= phases.rotation_end)
    act, calc, des = run.actual_deg[:, k], run.calculated_deg[:, k], run.desired_deg[:, k]
    return GraspSummary(
        initial_tilt_deg=float(act[run.at(phases.grasp)]),
        settled_tilt_deg=float(act[run.at(phases.lift_start - before)]),
        lifted_tilt_deg=float(act[run.at(phases.rotation_start - before)]),
        persistent_error_deg=float(np.mean((act - calc)[rot])),
        residual_error_deg=float(act[-1] - des[-1]),
        tracking_rms_deg=float(np.sqrt(np.mean((act - des)[rot] ** 2))),
    )


PAPER_TRIALS = ("no tactile", "no tactile, 4x gain", "tactile")
"""Trials of :func:`paper_runs`: Figure 5, Figure 5 with four times the rotational
stiffness, and Figure 6."""


@cache
def paper_runs(model: SimulationModel = SIMULATION) -> Run:
    """Figures 5 and 6 in one batch (seeded; cached).

    Trials :data:`PAPER_TRIALS`: no tactile sensing at gain ``k_theta`` and at four times
    it, and tactile scheme (a), the filtered 25 Hz thresholded centroid, at
    ``k_theta_tactile``.

    Parameters
    ----------
    model : SimulationModel
        Physical and controller parameters.

    Returns
    -------
    Run
    """
    trials = make_trials(
        [Sensing.NONE, Sensing.NONE, Sensing.TACTILE_FILTERED],
        k_theta=[model.k_theta, 4 * model.k_theta, model.k_theta_tactile],
        seed=[0, 1, 2],
        model=model,
    )
    return simulate(trials, model=model)


@cache
def tracking_error_deg(
    scan_rate: float = TACTILE_ARRAY.scan_rate, model: SimulationModel = SIMULATION
) -> float:
    """Orientation error left when the peg approaches the slot (insertion budget, Sec. 5.2).

    RMS of actual minus desired orientation over the final hold after the Sec. 5.1 rotation
    (:data:`~.controller.FINAL_HOLD`), with tactile scheme (a) at ``scan_rate`` and the
    Figure 6 gain. Seeded; cached.

    Parameters
    ----------
    scan_rate : float
        Tactile scan rate, Hz.
    model : SimulationModel
        Physical and controller parameters.

    Returns
    -------
    float
        Degrees.
    """
    trials = make_trials(
        Sensing.TACTILE_FILTERED,
        k_theta=model.k_theta_tactile,
        tactile_rate=scan_rate,
        seed=2,
        model=model,
    )
    run = simulate(trials, model=model)
    hold = run.time_s >= run.time_s[-1] - FINAL_HOLD
    return float(np.sqrt(np.mean((run.actual_deg - run.desired_deg)[hold, 0] ** 2)))
