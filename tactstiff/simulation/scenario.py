"""The Sec. 5.1 experiment: trials, initial states, and the batched grasp-lift-rotate run."""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np

from .. import friction
from ..params import HAND, PAPER, SIMULATION, TACTILE_ARRAY, SimulationModel
from .controller import SENSING, ControllerState, controller_tick
from .physics import State, advance, model_vector


@dataclass(frozen=True)
class Trials:
    """Per-trial settings, each an array of shape ``(N,)``.

    Attributes
    ----------
    sensing : int array
        Scheme code from :data:`SENSING`.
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

    def take(self, index) -> Trials:
        """The trials selected by ``index`` (for running them one by one)."""
        idx = np.atleast_1d(index)
        return Trials(*(getattr(self, f)[idx] for f in self.__dataclass_fields__))


def make_trials(
    sensing="none",
    *,
    mu=None,
    offset=None,
    k_theta=None,
    tactile_rate=None,
    noise=True,
    seed=0,
    model: SimulationModel = SIMULATION,
) -> Trials:
    """Build :class:`Trials`, broadcasting every argument to one trial axis.

    ``sensing`` takes names or codes of :data:`SENSING`. ``None`` takes the defaults: the
    ``mu`` at which Figure 2 bounds the handle's tilt at 10 deg (Sec. 5.1, see
    :func:`default_mu`), the offset that tips the peg to the paper's 14 deg, the model's
    rotational stiffness and the 25 Hz scan rate (Sec. 4.2).
    """
    names = np.atleast_1d(np.asarray(sensing, dtype=object))
    try:
        codes = np.array([SENSING[s] if isinstance(s, str) else int(s) for s in names.ravel()])
    except KeyError as exc:
        raise ValueError(
            f"sensing must be one of {sorted(SENSING)} (got {exc.args[0]!r})"
        ) from None
    if np.any((codes < 0) | (codes > max(SENSING.values()))):
        raise ValueError(f"sensing codes must lie in 0..{max(SENSING.values())}")
    mu = default_mu(model) if mu is None else mu
    offset = offset_for_initial_tilt(PAPER.initial_tilt_deg, model) if offset is None else offset
    k_theta = model.k_theta if k_theta is None else k_theta
    rate = TACTILE_ARRAY.scan_rate if tactile_rate is None else tactile_rate
    arrays = np.broadcast_arrays(
        codes, *(np.asarray(a, dtype=float) for a in (mu, offset, k_theta, rate)),
        np.asarray(noise, dtype=bool), np.asarray(seed, dtype=np.int64),
    )  # fmt: skip
    codes, mu, offset, k_theta, rate, noise, seed = (np.array(a) for a in arrays)
    if np.any(~np.isfinite(mu)) or np.any(mu < 0):
        raise ValueError("mu must be finite and >= 0")
    if np.any(~np.isfinite(offset)) or np.any(np.abs(offset) >= model.handle_width):
        raise ValueError(f"offset must be finite and smaller than the handle width "
                         f"{model.handle_width * 1e3:g} mm")  # fmt: skip
    if np.any(~np.isfinite(k_theta)) or np.any(k_theta <= 0):
        raise ValueError("k_theta must be finite and > 0 (N m/rad)")
    if np.any(~np.isfinite(rate)) or np.any(rate <= 0) or np.any(rate > HAND.servo_rate):
        raise ValueError(f"tactile_rate must lie in (0, {HAND.servo_rate:g}] Hz (the servo rate)")
    return Trials(codes, mu, offset, k_theta, rate, noise, seed)


def default_mu(model: SimulationModel = SIMULATION) -> float:
    """Friction coefficient at which Figure 2 bounds the handle's tilt at 10 deg (Sec. 5.1).

    The paper states the 10 deg prediction but not ``mu``; inverting eqs 1-2 for the 20 mm
    handle and 15.7 mm tips gives 0.453.
    """
    return float(
        friction.friction_for_orientation(
            PAPER.predicted_max_tilt_deg, model.handle_width, model.tip_radius
        )
    )


def offset_for_initial_tilt(tilt_deg, model: SimulationModel = SIMULATION):
    """Base offset at which finger 1 has tipped the peg to ``tilt_deg`` when finger 2 touches.

    Rigid geometry: the peg pivots on its base corner; with both tips level and touching, the
    handle's mid-plane passes through the midpoint of the tip centres at the grasp height
    ``h``, so ``x0 = w (1 - cos t) + tan t (h - w sin t)`` for base half-width ``w``.
    """
    t = np.radians(tilt_deg)
    w, h = model.base_half_width, model.grasp_height
    return w * (1 - np.cos(t)) + np.tan(t) * (h - w * np.sin(t))


def scenario_duration(m: SimulationModel = SIMULATION) -> float:
    """Length of the Sec. 5.1 scenario, s: approach, grasp, lift, rotation, 0.5 s margin."""
    approach = (m.approach_gap + m.handle_width) / m.approach_speed
    return approach + m.settle_time + m.lift_time + 0.25 + m.rotation_time + 0.5


def standing_state(trials: Trials, m: SimulationModel = SIMULATION) -> State:
    """Peg upright on the table at its offset, fingers open and level (start of Sec. 5.1)."""
    n = trials.n
    com = np.array(
        [
            -trials.offset,
            np.full(n, m.com_height - m.peg_mass * m.gravity / (2 * m.table_stiffness)),
        ]
    )
    tip = np.zeros((2, 2, n))
    half = m.handle_width / 2 + m.tip_radius + m.approach_gap
    tip[0, 0], tip[1, 0] = -half, half
    tip[:, 1] = m.grasp_height
    zeros = np.zeros((2, n))
    return State(com, zeros.copy(), np.zeros(n), np.zeros(n), tip, np.zeros((2, 2, n)),
                 zeros.copy(), zeros.copy())  # fmt: skip


def grasped_state(trials: Trials, tilt_deg=0.0, m: SimulationModel = SIMULATION, *,
                  squeeze: float | None = None) -> State:  # fmt: skip
    """Peg held clear of the table between level tips at ``tilt_deg`` (clockwise), the cover
    indented by ``squeeze`` (N, default the grasp force); for the stiffness study and tests."""
    n = trials.n
    theta = -np.radians(np.broadcast_to(np.asarray(tilt_deg, dtype=float), (n,)))
    indent = (m.grasp_force if squeeze is None else squeeze) / m.contact_stiffness
    half_span = (m.handle_width / 2 + m.tip_radius - indent) / np.cos(theta)
    tip = np.zeros((2, 2, n))
    tip[0, 0], tip[1, 0] = -half_span, half_span
    tip[:, 1] = m.grasp_height
    # mid-plane through the midpoint of the tips at the grasp height (friction.derivation)
    ey = np.array([-np.sin(theta), np.cos(theta)])
    offset_along_axis = m.com_height - m.grasp_height
    com = np.array([np.zeros(n), np.full(n, m.grasp_height)]) + offset_along_axis * ey
    com[1] += 0.05  # lifted clear of the table
    tip[:, 1] += 0.05
    zeros = np.zeros((2, n))
    return State(com, zeros.copy(), theta, np.zeros(n), tip, np.zeros((2, 2, n)),
                 zeros.copy(), zeros.copy())  # fmt: skip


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
        """Index of the sample nearest ``t_s``."""
        return int(np.argmin(np.abs(self.time_s - t_s)))


class _Recorder:
    def __init__(self):
        self.rows = {k: [] for k in ("t", "des", "calc", "act", "force", "point", "lift", "base")}

    def add(self, t, s: State, normal, theta_des, theta_est, lift, m: SimulationModel):
        r = self.rows
        r["t"].append(t)
        r["des"].append(theta_des)
        r["calc"].append(theta_est)
        r["act"].append(s.theta.copy())
        r["force"].append(normal.mean(axis=0))
        r["point"].append(contact_points(s, m))
        r["lift"].append(lift)
        r["base"].append(s.com[1] - m.com_height * np.cos(s.theta))

    def run(self, t_grasp, trials, diverged=None) -> Run:
        r = {k: np.array(v) for k, v in self.rows.items()}
        diverged = np.full(trials.n, np.inf) if diverged is None else diverged
        dead = r["t"][:, None] >= diverged[None, :]
        for k in ("des", "calc", "act", "force", "lift", "base"):
            r[k] = np.where(dead, np.nan, r[k])
        r["point"] = np.where(dead[:, None, None, :], np.nan, r["point"])
        return Run(
            time_s=r["t"], desired_deg=-np.degrees(r["des"]), calculated_deg=-np.degrees(r["calc"]),
            actual_deg=-np.degrees(r["act"]), grasp_force_n=r["force"], contact_point_m=r["point"],
            lift_m=r["lift"], peg_height_m=r["base"], t_grasp_s=t_grasp, diverged_s=diverged,
            trials=trials,
        )  # fmt: skip


def contact_points(s: State, m: SimulationModel) -> np.ndarray:
    """Contact point on each handle face, (finger, xy, N), m: the foot of the perpendicular
    from the tip centre (where the face normal passes through it, Sec. 2)."""
    c, sn = np.cos(s.theta), np.sin(s.theta)
    bx, by = s.com[0] + m.com_height * sn, s.com[1] - m.com_height * c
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
    sub = round(1 / (model.dt * HAND.servo_rate))
    if sub < 1 or abs(sub * model.dt * HAND.servo_rate - 1) > 1e-9:
        raise ValueError("model.dt must divide the servo period (2 ms at 500 Hz)")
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
    noisy = trials.noise & (trials.sensing >= 1) & (trials.sensing <= 3)
    gens = [np.random.default_rng(int(seed)) if use else None
            for seed, use in zip(trials.seed, noisy, strict=True)]  # fmt: skip
    p = model_vector(model)
    mu = np.ascontiguousarray(trials.mu, dtype=float)
    normal = np.zeros((2, n))
    advance(0, s.com, s.vel, s.theta, s.omega, s.tip, s.tip_vel, s.stick_tip, s.stick_table,
            ctl.command, mu, p, normal)  # fmt: skip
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
        advance(sub, s.com, s.vel, s.theta, s.omega, s.tip, s.tip_vel, s.stick_tip,
                s.stick_table, ctl.command, mu, p, normal)  # fmt: skip
        _freeze_diverged(s, start, normal, ctl, diverged, t + 1 / HAND.servo_rate)
        bar(1)
    bar(None)
    return rec.run(ctl.t_switch.copy(), trials, diverged)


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
    ctl.mode[bad] = -1  # neither approach nor grasp: no command
    diverged[bad & ~np.isfinite(diverged)] = t


def squeeze(trials: Trials, tilt_deg, *, duration: float, rise_time: float,
            force: float | None = None, model: SimulationModel = SIMULATION,
            hold_stiffness: float = 2.0e4, hold_damping: float = 40.0) -> Run:  # fmt: skip
    """The Sec. 2 experiment: level tips close on a tilted peg held clear of the table.

    Each tip pushes horizontally with a force rising linearly from 0 to ``force`` (default
    ``model.grasp_force``) in ``rise_time``, while a stiff servo, updated every integration
    step, holds its height, so the tip centres stay on one horizontal line as in Fig. 1.
    Set ``model.gravity = 0`` for the pure friction-cone case. ``desired_deg`` and
    ``calculated_deg`` of the result are NaN; samples at the 500 Hz servo rate.
    """
    m = model
    if not (duration > 0 and rise_time > 0):
        raise ValueError("duration and rise_time must be > 0 s")
    force = m.grasp_force if force is None else float(force)
    s = grasped_state(trials, tilt_deg, m, squeeze=0.0)
    height = s.tip[:, 1].copy()
    sub = round(1 / (m.dt * HAND.servo_rate))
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
        advance(1, s.com, s.vel, s.theta, s.omega, s.tip, s.tip_vel, s.stick_tip,
                s.stick_table, command, mu, p, normal)  # fmt: skip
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
    """The Sec. 5.1 numbers of ``trial`` (see :class:`GraspSummary`)."""
    t, k = run.time_s, trial
    t0 = run.t_grasp_s[k]
    if not np.isfinite(t0):
        raise ValueError(f"trial {k} never closed its grasp")
    lift_start = t0 + model.settle_time
    rot_start = lift_start + model.lift_time + 0.25
    rot = (t >= rot_start) & (t <= rot_start + model.rotation_time)
    act, calc, des = run.actual_deg[:, k], run.calculated_deg[:, k], run.desired_deg[:, k]
    return GraspSummary(
        initial_tilt_deg=float(act[run.at(t0)]),
        settled_tilt_deg=float(act[run.at(lift_start - 0.05)]),
        lifted_tilt_deg=float(act[run.at(rot_start - 0.05)]),
        persistent_error_deg=float(np.mean((act - calc)[rot])),
        residual_error_deg=float(act[-1] - des[-1]),
        tracking_rms_deg=float(np.sqrt(np.mean((act - des)[rot] ** 2))),
    )


PAPER_TRIALS = ("no tactile", "no tactile, 4x gain", "tactile")
"""Trials of :func:`paper_runs`: Figure 5, Figure 5 with four times the rotational
stiffness, and Figure 6."""


@cache
def paper_runs(model: SimulationModel = SIMULATION) -> Run:
    """Figures 5 and 6 in one batch: no tactile (gain ``k_theta`` and 4x) and tactile (a),
    the filtered 25 Hz thresholded centroid, at ``k_theta_tactile``. Seeded; cached."""
    trials = make_trials(
        ["none", "none", "tactile_filtered"],
        k_theta=[model.k_theta, 4 * model.k_theta, model.k_theta_tactile],
        seed=[0, 1, 2], model=model,
    )  # fmt: skip
    return simulate(trials, model=model)


@cache
def tracking_error_deg(scan_rate: float = TACTILE_ARRAY.scan_rate,
                       model: SimulationModel = SIMULATION) -> float:  # fmt: skip
    """Orientation error (deg, RMS of actual minus desired) while the hand holds the peg
    upright after the Sec. 5.1 rotation, with tactile feedback (a) at ``scan_rate`` and the
    Figure 6 gain: the error left when the peg approaches the slot (insertion budget)."""
    trials = make_trials("tactile_filtered", k_theta=model.k_theta_tactile,
                         tactile_rate=scan_rate, seed=2, model=model)  # fmt: skip
    run = simulate(trials, model=model)
    hold = run.time_s >= run.time_s[-1] - 0.5
    return float(np.sqrt(np.mean((run.actual_deg - run.desired_deg)[hold, 0] ** 2)))
