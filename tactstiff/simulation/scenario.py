"""The Sec. 5.1 experiment: trials, initial states, and the batched grasp-lift-rotate run."""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from numpy.typing import ArrayLike

from .. import friction
from .. import validation as v
from ..params import PAPER, TACTILE_ARRAY, SimulationModel
from ..setup import current, per_setup
from ..stats import mean_ci
from . import kernel
from .controller import (
    FINAL_HOLD,
    ControllerState,
    Mode,
    approach_half_span,
    controller_tick,
    unchecked_phase_times,
)
from .physics import (
    K_THETA_RANGE,
    MAX_FORCE_N,
    MU_MAX,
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
from .sensing import SENSING, ArraySensor, Sensing, is_tactile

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


MAX_TRIALS = 1_000_000
"""Most trials of one :class:`Trials` (each run records a few hundred bytes per trial and
servo tick)."""


def make_trials(
    sensing: str | int | ArrayLike = "none",
    *,
    mu: ArrayLike | None = None,
    offset: ArrayLike | None = None,
    k_theta: ArrayLike | None = None,
    tactile_rate: ArrayLike | None = None,
    noise: ArrayLike = True,
    seed: ArrayLike = 0,
    model: SimulationModel | None = None,
) -> Trials:
    """Build :class:`Trials`, broadcasting every argument to one trial axis.

    Every argument is a scalar or a 1-d sequence (one value per trial); the lengths must
    agree (or be 1), and there are 1 to :data:`MAX_TRIALS` trials.

    Parameters
    ----------
    sensing : str, int or array_like of them
        Names of :data:`SENSING` or :class:`~.sensing.Sensing` members / values (integers
        0..4; a float only if integral).
    mu : array_like, optional
        Tip-handle friction coefficient in [0, :data:`~.physics.MU_MAX`] (default
        :func:`default_mu`: the ``mu`` at which Figure 2 bounds the handle's tilt at 10 deg,
        Sec. 5.1).
    offset : array_like, optional
        Peg base offset, m, smaller in magnitude than the handle width (default: the offset
        that tips the peg to the paper's 14 deg, :func:`offset_for_initial_tilt`).
    k_theta : array_like, optional
        Rotational stiffness, N m/rad, in :data:`K_THETA_RANGE` (default the model's
        ``k_theta``).
    tactile_rate : array_like, optional
        Tactile scan rate, Hz, in (0, servo rate] (default: the array's of the setup in force,
        :func:`tactstiff.setup.current`; the paper's 25 Hz, Sec. 4.2).
    noise : array_like of bool
        Whether the tactile frames carry sensor noise (booleans, or the integers 0 and 1).
    seed : array_like of int
        Seed of each trial's tactile noise generator, 0 to 2**63 - 1.
    model : SimulationModel, optional
        Model the defaults and the checks refer to (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    Trials

    Raises
    ------
    ValueError
        Naming the argument that is out of range, not 1-d, or (with the other argument)
        whose length does not match.
    TypeError
        If ``model`` is not a :class:`~tactstiff.params.SimulationModel`.
    """
    setup = current()
    model = setup.simulation if model is None else model
    servo = setup.hand.servo_rate
    check_model("model", model)
    codes = _sensing_codes(sensing)
    mu = default_mu(model) if mu is None else mu
    offset = offset_for_initial_tilt(PAPER.initial_tilt_deg, model) if offset is None else offset
    k_theta = model.k_theta if k_theta is None else k_theta
    rate = setup.tactile_array.scan_rate if tactile_rate is None else tactile_rate
    seed_cells = np.asarray(seed, dtype=object)
    seed = np.array(
        [whole("seed", x, 0, 2**63 - 1, why="a numpy seed") for x in seed_cells.ravel()],
        dtype=np.int64,
    ).reshape(seed_cells.shape)
    named = {
        "sensing": codes,
        "mu": v.as_real("mu", mu),
        "offset": v.as_real("offset", offset),
        "k_theta": v.as_real("k_theta", k_theta),
        "tactile_rate": v.as_real("tactile_rate", rate),
        "noise": _flags("noise", noise),
        "seed": seed,
    }
    for name, arr in named.items():
        if arr.ndim > 1:
            raise ValueError(f"{name} must be a scalar or a 1-d sequence (got shape {arr.shape})")
        if arr.size == 0:
            raise ValueError(f"{name} is empty: give one value for all trials or one per trial")
        if arr.size > MAX_TRIALS:
            raise ValueError(
                f"{name} has {arr.size} values: at most {MAX_TRIALS} trials (memory of a run)"
            )
    arrays = v.broadcast(**named)
    codes, mu, offset, k_theta, rate, noise, seed = (np.array(a) for a in arrays)
    if np.any(mu < 0) or np.any(mu > MU_MAX):
        raise ValueError(
            f"mu must lie in [0, {MU_MAX:g}] (got {_first(mu, (mu < 0) | (mu > MU_MAX))})"
        )
    too_far = np.abs(offset) >= model.handle_width
    if too_far.any():
        raise ValueError(
            f"offset must be finite and smaller than the handle width "
            f"{model.handle_width * 1e3:g} mm (got {_first(offset, too_far)} m)"
        )
    lo, hi = K_THETA_RANGE
    if np.any(k_theta < lo) or np.any(k_theta > hi):
        raise ValueError(
            f"k_theta must lie in [{lo:g}, {hi:g}] N m/rad "
            f"(got {_first(k_theta, (k_theta < lo) | (k_theta > hi))})"
        )
    if np.any(rate <= 0) or np.any(rate > servo):
        raise ValueError(
            f"tactile_rate must lie in (0, {servo:g}] Hz (the servo rate) "
            f"(got {_first(rate, (rate <= 0) | (rate > servo))})"
        )
    return Trials(codes, mu, offset, k_theta, rate, noise, seed)


def _first(arr: np.ndarray, bad: np.ndarray) -> str:
    """The first offending value of ``arr``, for a message."""
    return f"{arr[bad].flat[0]:g}"


def _sensing_codes(sensing: object) -> np.ndarray:
    """The :class:`~.sensing.Sensing` values of :func:`make_trials`' ``sensing``."""
    try:
        names = np.atleast_1d(np.asarray(sensing, dtype=object))
    except ValueError:
        raise ValueError(
            f"sensing must be a name, a code or a 1-d sequence of them (got {describe(sensing)})"
        ) from None
    if names.ndim > 1:
        raise ValueError(f"sensing must be a scalar or a 1-d sequence (got shape {names.shape})")
    values = [int(scheme) for scheme in Sensing]
    codes = []
    for s in names:
        if isinstance(s, str):
            if s not in SENSING:
                raise ValueError(f"sensing must be one of {sorted(SENSING)} (got {s!r})")
            codes.append(int(SENSING[s]))
            continue
        code = whole("sensing codes", s, min(values), max(values), why="the Sensing values")
        if code not in values:
            raise ValueError(f"sensing codes must be Sensing values {values} (got {code})")
        codes.append(code)
    return np.array(codes, dtype=np.int64)


def _flags(name: str, value: object) -> np.ndarray:
    """``value`` as a bool array: booleans, or the integers 0 and 1."""
    try:
        arr = np.asarray(value)
    except ValueError:
        raise ValueError(f"{name} must be booleans (got {describe(value)})") from None
    if arr.dtype.kind == "b":
        return arr
    if arr.dtype.kind in "iu" and np.isin(arr, (0, 1)).all():
        return arr.astype(bool)
    raise ValueError(f"{name} must be booleans (got {describe(value)})")


def check_trials(name: str, trials: object) -> Trials:
    """``trials`` itself if it is a :class:`Trials` (:func:`make_trials`).

    Else a ``TypeError`` naming ``name``.
    """
    return v.instance(name, trials, Trials, "make_trials")


def check_run(name: str, run: object) -> Run:
    """``run`` itself if it is a :class:`Run` (:func:`simulate`, :func:`squeeze`).

    Else a ``TypeError`` naming ``name``.
    """
    return v.instance(name, run, Run, "simulate")


def default_mu(model: SimulationModel | None = None) -> float:
    """The fingertip-handle friction coefficient of the simulation (Sec. 5.1).

    The setup's (``[contact] friction_coefficient``, the ``contact`` of the setup in force,
    :func:`tactstiff.setup.current`) if set; else the paper's, which states the 10 deg
    prediction of Figure 2 but not ``mu``: inverting eqs 1-2 for the model's handle and tips
    (20 mm, 15.7 mm) gives 0.453.

    Parameters
    ----------
    model : SimulationModel, optional
        Handle width and tip radius (default: the setup in force).

    Returns
    -------
    float
    """
    setup = current()
    model = setup.simulation if model is None else model
    check_model("model", model)
    if setup.contact.friction is not None:
        return float(setup.contact.friction)
    return friction.paper_bound_friction(model.handle_width, model.tip_radius)


def offset_for_initial_tilt(
    tilt_deg: ArrayLike, model: SimulationModel | None = None
) -> np.ndarray:
    """Base offset at which finger 1 has tipped the peg to ``tilt_deg`` when finger 2 touches.

    Rigid geometry: the peg pivots on its base corner; with both tips level and touching, the
    handle's mid-plane passes through the midpoint of the tip centres at the grasp height
    ``h``, so ``x0 = w (1 - cos t) + tan t (h - w sin t)`` for base half-width ``w``.

    Parameters
    ----------
    tilt_deg : array_like
        Tilt when the grasp closes, degrees, strictly between -45 and 45.
    model : SimulationModel, optional
        Base half-width and grasp height (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    numpy.ndarray
        Offset towards finger 1, m.
    """
    model = current().simulation if model is None else model
    check_model("model", model)
    t = np.radians(v.in_open_interval("tilt_deg", tilt_deg, -45.0, 45.0))
    w, h = model.base_half_width, model.grasp_height
    return w * (1 - np.cos(t)) + np.tan(t) * (h - w * np.sin(t))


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
        ok &= (np.abs(s.theta) < 1.5) & (np.abs(s.omega) < 1e3)
        ok &= (np.abs(s.tip - start.tip) < 0.5).all(axis=(0, 1))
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


# --- seeds and intervals -----------------------------------------------------------------------


def trial_seed(scheme: str | int, rate_hz: float, gain_index: int, replicate: int) -> int:
    """Seed of a trial's tactile noise from the trial's identity, never its batch position.

    ``numpy.random.SeedSequence([scheme, rate in mHz, gain_index, replicate])``: a trial is
    the same draw whichever batch it runs in and whatever runs beside it, so a scheme run
    alone and in a full batch sees the same noise, and the gains of one (scheme, rate,
    replicate) share it (common random numbers across gains).

    Parameters
    ----------
    scheme : str or int
        Sensing scheme, a name of :data:`~.sensing.SENSING` or a
        :class:`~.sensing.Sensing` value (an integer 0..4).
    rate_hz : float
        Tactile update rate, Hz, in (0, servo rate] (its identity is the rate rounded to
        1 mHz).
    gain_index : int
        Index of the trial's gain in its study's list of gains (0 for a single gain), 0 to
        2**63 - 1.
    replicate : int
        Replicate number, from 0 (to 2**63 - 1).

    Returns
    -------
    int
        A non-negative 63-bit seed for :func:`numpy.random.default_rng`.

    Raises
    ------
    ValueError
        Naming the argument that is out of range.
    """
    if isinstance(scheme, str):
        if scheme not in SENSING:
            raise ValueError(f"scheme must be one of {sorted(SENSING)} (got {scheme!r})")
        code = int(SENSING[scheme])
    else:
        values = [int(s) for s in Sensing]
        code = whole("scheme", scheme, min(values), max(values), why="a Sensing value")
    rate = scalar("rate_hz", rate_hz)
    servo = current().hand.servo_rate
    if not 0 < rate <= servo:
        raise ValueError(f"rate_hz must lie in (0, {servo:g}] Hz (the servo rate) (got {rate:g})")
    gain_index = whole("gain_index", gain_index, 0, 2**63 - 1)
    replicate = whole("replicate", replicate, 0, 2**63 - 1)
    entropy = [code, round(rate * 1000), int(gain_index), int(replicate)]
    state = np.random.SeedSequence(entropy).generate_state(1, dtype=np.uint64)[0]
    return int(state >> np.uint64(1))


# --- the paper's experiment (Figs 5 and 6) ----------------------------------------------------


READ_BEFORE = 0.05
"""The Sec. 5.1 tilts are read this long (s) before the lift and before the rotation start."""


@dataclass(frozen=True)
class GraspSummary:
    """The numbers of Sec. 5.1 for one trial of a :class:`Run` (degrees from vertical,
    clockwise).

    "After the squeeze" is :data:`READ_BEFORE` before the lift, "after the lift" as long
    before the rotation starts, "at the end" the mean over the final hold
    (:data:`~.controller.FINAL_HOLD`).

    Attributes
    ----------
    initial_tilt_deg : float
        Tilt when the second finger touches and the grasp closes (paper: 14).
    settled_tilt_deg : float
        Tilt after the squeeze, on the table before the lift (paper: about 6.5).
    lifted_tilt_deg : float
        Tilt after the lift.
    lifted_error_deg : float
        Kinematic error, actual minus calculated orientation, after the lift (no tactile:
        the error the controller cannot see, Figure 5 event 2).
    persistent_error_deg : float
        The same at the end of the run ("persists", Figure 5 event 3: still there at the end).
    persistence : float
        ``persistent_error_deg / lifted_error_deg``: the part of the error left at the end.
    calculated_offset_deg : float
        Calculated minus desired orientation after the lift: the stiffness controller's
        steady deflection (:func:`~.margins.calculated_offset_deg`).
    residual_error_deg : float
        Actual minus desired orientation at the end (signed).
    tracking_rms_deg : float
        RMS of actual minus desired orientation over the rotation.
    """

    initial_tilt_deg: float
    settled_tilt_deg: float
    lifted_tilt_deg: float
    lifted_error_deg: float
    persistent_error_deg: float
    persistence: float
    calculated_offset_deg: float
    residual_error_deg: float
    tracking_rms_deg: float


def final_hold(
    run: Run, trial: int | None = None, model: SimulationModel | None = None
) -> np.ndarray:
    """Which samples of ``run`` lie in the final hold after the rotation.

    Parameters
    ----------
    run : Run
        A simulated batch.
    trial : int, optional
        One trial, an index into the run (default every trial).
    model : SimulationModel, optional
        The timing the run used (default: the setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    numpy.ndarray of bool
        ``(T,)`` for one trial, ``(T, N)`` for all: the last
        :data:`~.controller.FINAL_HOLD` seconds before each trial's scenario ends (none for
        a trial whose grasp never closed).

    Raises
    ------
    ValueError, TypeError
        Naming ``trial`` (not an index of the run), ``run`` or ``model`` (wrong type).
    """
    model = current().simulation if model is None else model
    check_run("run", run)
    check_model("model", model)
    if trial is not None:
        trial = whole("trial", trial, 0, run.t_grasp_s.size - 1, why="a trial of the run")
    end = np.asarray(unchecked_phase_times(run.t_grasp_s, model).end)
    t = run.time_s[:, None]
    hold = (t >= end[None, :] - FINAL_HOLD - 1e-9) & (t <= end[None, :] + 1e-9)
    return hold if trial is None else hold[:, trial]


def summarize(run: Run, trial: int = 0, model: SimulationModel | None = None) -> GraspSummary:
    """The Sec. 5.1 numbers of one trial.

    Parameters
    ----------
    run : Run
        From :func:`simulate`.
    trial : int
        Trial index in the batch.
    model : SimulationModel, optional
        The trajectory timing the run used (:func:`~.controller.phase_times`; default: the
        setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    GraspSummary
    """
    model = current().simulation if model is None else model
    check_run("run", run)
    check_model("model", model)
    t = run.time_s
    k = whole("trial", trial, 0, run.t_grasp_s.size - 1, why="a trial of the run")
    if not np.isfinite(run.t_grasp_s[k]):
        raise ValueError(f"trial {k} never closed its grasp")
    phases = unchecked_phase_times(run.t_grasp_s[k], model)
    rot = (t >= phases.rotation_start) & (t <= phases.rotation_end)
    hold = final_hold(run, k, model)
    if not hold.any():
        raise ValueError(f"the run ends before trial {k}'s final hold")
    act, calc, des = run.actual_deg[:, k], run.calculated_deg[:, k], run.desired_deg[:, k]
    lifted = run.at(phases.rotation_start - READ_BEFORE)
    lifted_error = float(act[lifted] - calc[lifted])
    persistent = float(np.mean((act - calc)[hold]))
    return GraspSummary(
        initial_tilt_deg=float(act[run.at(phases.grasp)]),
        settled_tilt_deg=float(act[run.at(phases.lift_start - READ_BEFORE)]),
        lifted_tilt_deg=float(act[lifted]),
        lifted_error_deg=lifted_error,
        persistent_error_deg=persistent,
        persistence=persistent / lifted_error if abs(lifted_error) > 1e-9 else float("nan"),
        calculated_offset_deg=float(calc[lifted] - des[lifted]),
        residual_error_deg=float(np.mean((act - des)[hold])),
        tracking_rms_deg=float(np.sqrt(np.mean((act - des)[rot] ** 2))),
    )


PAPER_TRIALS = ("no tactile", "no tactile, 4x gain", "tactile")
"""The kinds of trial of :func:`paper_runs`, in batch order: trial 0 is Figure 5, trial 1 the
same grasp at four times the rotational stiffness, and from trial 2 on
:data:`PAPER_REPLICATES` seeded replicates of tactile scheme (a) at each rate of
:func:`paper_rates_hz` (:func:`paper_replicates`); Figure 6 draws the first one at the
array's scan rate (the paper's 25 Hz)."""

PAPER_REPLICATES = 32
"""Seeded replicates of the tactile trials of :func:`paper_runs` at each rate: the Figure 6
statistics and the hold errors (:func:`hold_error`) are means over them with 95 % intervals."""

PAPER_RATES_HZ = (TACTILE_ARRAY.scan_rate, TACTILE_ARRAY.improved_scan_rate)
"""The paper's tactile rates, whatever the setup in force: its 25 Hz and the 200 Hz an
improved sensor "should attain" (Sec. 5.2); :func:`paper_runs` runs its replicates at the
setup's (:func:`paper_rates_hz`), these for the paper's setup."""


def paper_rates_hz() -> tuple[float, ...]:
    """Tactile rates of :func:`paper_runs`' replicates: the scan rate and the improved scan
    rate of the array of the setup in force (:func:`tactstiff.setup.current`; for the
    paper's, :data:`PAPER_RATES_HZ`), once each.

    Returns
    -------
    tuple of float
        Hz, the scan rate first.
    """
    array = current().tactile_array
    return tuple(dict.fromkeys(float(r) for r in (array.scan_rate, array.improved_scan_rate)))


def paper_replicates(rate_hz: float | None = None) -> np.ndarray:
    """Indices in :func:`paper_runs` of the tactile replicates at ``rate_hz``.

    Parameters
    ----------
    rate_hz : float, optional
        One of :func:`paper_rates_hz` (default: the array's scan rate of the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    numpy.ndarray of int
        :data:`PAPER_REPLICATES` indices, replicate 0 first.
    """
    rate_hz = current().tactile_array.scan_rate if rate_hz is None else rate_hz
    rates = list(paper_rates_hz())
    if scalar("rate_hz", rate_hz) not in rates:
        raise ValueError(f"rate_hz must be one of {rates} Hz (got {rate_hz!r})")
    start = 2 + rates.index(float(rate_hz)) * PAPER_REPLICATES
    return np.arange(start, start + PAPER_REPLICATES)


def _replicate_trials(rate_hz: float, replicates: int, model: SimulationModel) -> Trials:
    """Tactile scheme (a) at ``rate_hz`` and the Figure 6 gain, seeded by identity."""
    scheme = Sensing.TACTILE_FILTERED
    return make_trials(
        scheme,
        k_theta=model.k_theta_tactile,
        tactile_rate=rate_hz,
        seed=[trial_seed(scheme, rate_hz, 0, r) for r in range(replicates)],
        model=model,
    )


def paper_runs(model: SimulationModel | None = None) -> Run:
    """Figures 5 and 6 and the tactile replicates in one batch (seeded by identity; cached).

    Trials (:data:`PAPER_TRIALS`): no tactile sensing at gain ``k_theta`` and at four times
    it (noise-free: without touch there is no sensor noise), then
    :data:`PAPER_REPLICATES` replicates of tactile scheme (a), the filtered thresholded
    centroid, at ``k_theta_tactile``, at each rate of :func:`paper_rates_hz`, each seeded
    :func:`trial_seed` ``("tactile_filtered", rate, 0, replicate)``. One batch shares the
    servo loop's per-tick cost. The hand, sensor and rates are those of the setup in force
    (:func:`tactstiff.setup.current`); the batch is cached per setup.

    Parameters
    ----------
    model : SimulationModel, optional
        Physical and controller parameters (default: the setup in force).

    Returns
    -------
    Run
    """
    model = current().simulation if model is None else model
    return _paper_runs(check_model("model", model))


@per_setup
def _paper_runs(model: SimulationModel) -> Run:
    """:func:`paper_runs`, cached on the setup and the model alone (however the caller spelt
    it)."""
    none = [Sensing.NONE, Sensing.NONE]
    scan_rate = current().tactile_array.scan_rate
    figure5 = make_trials(
        none,
        k_theta=[model.k_theta, 4 * model.k_theta],
        noise=False,
        seed=[trial_seed(Sensing.NONE, scan_rate, g, 0) for g in (0, 1)],
        model=model,
    )
    batches = [figure5] + [
        _replicate_trials(rate, PAPER_REPLICATES, model) for rate in paper_rates_hz()
    ]
    trials = Trials(
        *(np.concatenate([getattr(b, f) for b in batches]) for f in Trials.__dataclass_fields__)
    )
    return simulate(trials, model=model)


# --- the hold error before the insertion --------------------------------------------------------


@dataclass(frozen=True)
class HoldError:
    """Orientation error of the tactile controller over the final hold, before the insertion
    (Sec. 5.1-5.2): a static bias and a random jitter, each over seeded replicates.

    Attributes
    ----------
    rate_hz : float
        Tactile scan rate, Hz.
    bias_deg : float
        Mean over the replicates of each trial's mean actual - desired orientation over the
        final hold (:data:`~.controller.FINAL_HOLD`), signed, degrees clockwise.
    bias_ci_deg : (float, float)
        Its 95 % interval (:func:`mean_ci`).
    jitter_deg : float
        Mean over the replicates of each trial's RMS about its own mean over the hold.
    jitter_ci_deg : (float, float)
        Its 95 % interval.
    per_trial_bias_deg, per_trial_jitter_deg : numpy.ndarray
        The per-trial numbers, one per replicate.
    seeds : numpy.ndarray
        Each replicate's seed (:func:`trial_seed`).
    cause : str
        Why there is a static bias, with the measured split.
    deflection_deg : float
        Mean calculated - desired over the hold: the stiffness controller's deflection.
    deflection_predicted_deg : float
        The same from the closed form at the held state
        (:func:`~.margins.calculated_offset_deg`: squeeze coupling, the cover's indentation,
        the tip line's tilt, the weight).
    estimate_error_deg : float
        Mean actual - calculated over the hold: the tactile estimate's error.
    per_trial_deflection_deg : numpy.ndarray
        Each replicate's calculated - desired over the hold (the bias without the tactile
        estimate's error: the part of the hold error a touch error does not already describe).
    """

    rate_hz: float
    bias_deg: float
    bias_ci_deg: tuple[float, float]
    jitter_deg: float
    jitter_ci_deg: tuple[float, float]
    per_trial_bias_deg: np.ndarray
    per_trial_jitter_deg: np.ndarray
    seeds: np.ndarray
    cause: str
    deflection_deg: float = float("nan")
    deflection_predicted_deg: float = float("nan")
    estimate_error_deg: float = float("nan")
    per_trial_deflection_deg: np.ndarray = field(default_factory=lambda: np.zeros(0))


def _replicate_run(
    rate_hz: float, replicates: int, model: SimulationModel, sensor: ArraySensor
) -> tuple[Run, np.ndarray]:
    """The run holding the replicates and their indices: :func:`paper_runs` when it has them
    (at the rates of the setup in force and with its sensor)."""
    paper_rate = float(rate_hz) in paper_rates_hz()
    if paper_rate and replicates <= PAPER_REPLICATES and sensor == ArraySensor():
        return paper_runs(model), paper_replicates(rate_hz)[:replicates]
    run = _own_replicates(float(rate_hz), int(replicates), model, sensor)
    return run, np.arange(int(replicates))


@per_setup
def _own_replicates(
    rate_hz: float, replicates: int, model: SimulationModel, sensor: ArraySensor
) -> Run:
    trials = _replicate_trials(rate_hz, replicates, model)
    return simulate(trials, model=model, sensor=sensor)


def hold_error(
    scan_rate: float | None = None,
    *,
    replicates: int = PAPER_REPLICATES,
    model: SimulationModel | None = None,
    sensor: ArraySensor | None = None,
) -> HoldError:
    """Hold error of tactile scheme (a) at ``scan_rate`` over seeded replicates (cached).

    Each replicate runs the Sec. 5.1 scenario (grasp, lift, rotation, final hold) at the
    Figure 6 gain ``k_theta_tactile``; over its final hold the mean of actual - desired is
    its bias and the RMS about that mean its jitter. At the rates of :func:`paper_rates_hz`
    the replicates are those of :func:`paper_runs` (no extra simulation); other rates run
    their own batch with the same identity seeds.

    The bias is static, and its cause is measured: it is split into the controller's
    deflection (calculated - desired) and the tactile estimate's error (actual -
    calculated), and the deflection is compared with the closed form of
    :func:`~.margins.calculated_offset_deg` at the held state.

    Parameters
    ----------
    scan_rate : float, optional
        Tactile scan rate, Hz, in (0, servo rate] (default: the array's of the setup in force,
        :func:`tactstiff.setup.current`; the paper's 25 Hz).
    replicates : int
        Number of seeded replicates, 2 to :data:`MAX_REPLICATES`.
    model : SimulationModel, optional
        Physical and controller parameters (default: the setup in force).
    sensor : ArraySensor, optional
        The tactile array read (default: the setup in force's, ``ArraySensor()``; another
        array runs its own batch).

    Returns
    -------
    HoldError

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range (or ``model`` not a model).
    """
    setup = current()
    scan_rate = setup.tactile_array.scan_rate if scan_rate is None else scan_rate
    model = setup.simulation if model is None else model
    sensor = ArraySensor() if sensor is None else sensor
    check_model("model", model)
    replicates = whole(
        "replicates", replicates, 2, MAX_REPLICATES, why="each one a full run of the scenario"
    )
    rate = scalar("scan_rate", scan_rate)
    servo = setup.hand.servo_rate
    if not 0 < rate <= servo:
        raise ValueError(f"scan_rate must lie in (0, {servo:g}] Hz (got {rate:g})")
    if not isinstance(sensor, ArraySensor):
        raise TypeError(f"sensor must be an ArraySensor (got {describe(sensor)})")
    return _hold_error(rate, replicates, model, sensor)


MAX_REPLICATES = 1024
"""Most replicates of :func:`hold_error` (each is a full run of the Sec. 5.1 scenario)."""


@per_setup
def _hold_error(
    scan_rate: float, replicates: int, model: SimulationModel, sensor: ArraySensor
) -> HoldError:
    """:func:`hold_error`, cached on the setup in force and its normalised arguments."""
    from . import margins

    run, idx = _replicate_run(scan_rate, replicates, model, sensor)
    hold = final_hold(run, None, model)[:, idx]
    act, des = run.actual_deg[:, idx], run.desired_deg[:, idx]
    calc = run.calculated_deg[:, idx]

    def held_mean(x):
        return np.array([np.mean(x[hold[:, j], j]) for j in range(idx.size)])

    err = act - des
    bias = held_mean(err)
    jitter = np.sqrt(held_mean((err - bias[None, :]) ** 2))
    deflection = held_mean(calc - des)
    estimate = held_mean(act - calc)
    tip_line = held_mean(act - margins.relative_tilt_deg(run)[:, idx])
    force = held_mean(run.contact_normal_n[:, :, idx].mean(axis=1))
    predicted = margins.calculated_offset_deg(
        held_mean(act),
        held_mean(calc),
        model.k_theta_tactile,
        force,
        tip_line_deg=tip_line,
        model=model,
    )
    squeeze_only = margins.calculated_offset_deg(
        held_mean(act), held_mean(calc), model.k_theta_tactile, force, model=model
    )
    b, b_ci = mean_ci(bias)
    j, j_ci = mean_ci(jitter)
    relative = float(np.mean(held_mean(margins.relative_tilt_deg(run)[:, idx])))
    indent = float(np.mean(force)) / model.contact_stiffness
    indentation = float(np.mean(predicted - squeeze_only))
    cause = (
        f"the squeeze, commanded along the contact line the controller assumes with the "
        f"cover's {indent * 1e3:.2f} mm indentation ignored, makes a couple on the peg, held "
        f"{abs(relative):.2f} deg off square to the tip line where rolling it upright left "
        f"it, that k_theta = {model.k_theta_tactile:g} N m/rad yields to: {indentation:+.3f} deg "
        f"(closed form). The tactile estimate's error, actual - calculated "
        f"{np.mean(estimate):+.3f} deg, adds little: the squeeze couple of that error "
        f"({np.mean(squeeze_only):+.3f} deg) pulls the peg onto the estimate. Measured: "
        f"calculated - desired {np.mean(deflection):+.3f} deg against "
        f"{np.mean(predicted):+.3f} deg in closed form"
    )
    return HoldError(
        rate_hz=float(scan_rate),
        bias_deg=b,
        bias_ci_deg=b_ci,
        jitter_deg=j,
        jitter_ci_deg=j_ci,
        per_trial_bias_deg=bias,
        per_trial_jitter_deg=jitter,
        seeds=run.trials.seed[idx].copy(),
        cause=cause,
        deflection_deg=float(np.mean(deflection)),
        deflection_predicted_deg=float(np.mean(predicted)),
        estimate_error_deg=float(np.mean(estimate)),
        per_trial_deflection_deg=deflection,
    )


def tracking_error_deg(
    scan_rate: float | None = None, model: SimulationModel | None = None
) -> float:
    """RMS of actual - desired orientation over the final hold, degrees (Sec. 5.1-5.2).

    Over every replicate of :func:`hold_error` (bias and jitter together,
    ``sqrt(mean(bias_i^2 + jitter_i^2))``); kept for callers that want one number.
    :func:`hold_error` splits it into its static bias and its jitter.

    Parameters
    ----------
    scan_rate : float, optional
        Tactile scan rate, Hz, in (0, servo rate] (default: the array's of the setup in force,
        :func:`tactstiff.setup.current`).
    model : SimulationModel, optional
        Physical and controller parameters (default: the setup in force).

    Returns
    -------
    float
        Degrees.

    Raises
    ------
    ValueError, TypeError
        As :func:`hold_error`.
    """
    h = hold_error(scan_rate, model=model)
    return float(np.sqrt(np.mean(h.per_trial_bias_deg**2 + h.per_trial_jitter_deg**2)))


# --- what sets the squeeze's tilt ---------------------------------------------------------------


@dataclass(frozen=True)
class SqueezeSensitivity:
    """Tilt the squeeze leaves on the table against two assumed parameters (Sec. 5.1).

    Attributes
    ----------
    rise_time_s : (R,) array
        Grasp-force rise times, s (:attr:`~tactstiff.params.SimulationModel.grasp_rise_time`).
    tilt_vs_rise_deg : (R,) array
        Tilt :data:`READ_BEFORE` before the lift, degrees, at the model's ``k_xy``.
    k_xy : (K,) array
        Commanded Cartesian stiffness of the hand, N/m.
    tilt_vs_k_xy_deg : (K,) array
        The same tilt at the model's rise time.
    model : SimulationModel
        The model varied.
    """

    rise_time_s: np.ndarray
    tilt_vs_rise_deg: np.ndarray
    k_xy: np.ndarray
    tilt_vs_k_xy_deg: np.ndarray
    model: SimulationModel


RISE_TIMES_S = (0.002, 0.004, 0.01, 0.03, 0.1, 0.3)
"""Grasp-force rise times of :func:`squeeze_sensitivity`, s: one servo tick to a 0.3 s ramp."""

K_XY_N_PER_M = (100.0, 300.0, 1000.0)
"""Cartesian stiffnesses of :func:`squeeze_sensitivity`, N/m."""


def _squeezed_tilt(model: SimulationModel) -> float:
    """Tilt of the no-tactile grasp :data:`READ_BEFORE` before the lift, degrees."""
    trials = make_trials("none", noise=False, model=model)
    approach = (model.approach_gap + model.handle_width) / model.approach_speed
    run = simulate(trials, duration=approach + model.settle_time, model=model)
    t = unchecked_phase_times(run.t_grasp_s[0], model).lift_start - READ_BEFORE
    return float(run.actual_deg[run.at(t), 0])


RISE_TIME_RANGE_S = (1e-4, 10.0)
"""Grasp-force rise times :func:`squeeze_sensitivity` accepts, s: from a step (a twentieth
of a servo tick) to ten times the settle before the lift."""

K_XY_RANGE = (1.0, 1e4)
"""Cartesian stiffnesses :func:`squeeze_sensitivity` accepts, N/m (the 500 Hz servo holding
the 50 g fingers goes unstable above about 5e4)."""

MAX_SENSITIVITY_VALUES = 64
"""Most values of each parameter of :func:`squeeze_sensitivity` (one run each)."""


def squeeze_sensitivity(
    rise_times_s: tuple[float, ...] = RISE_TIMES_S,
    k_xy: tuple[float, ...] = K_XY_N_PER_M,
    model: SimulationModel | None = None,
) -> SqueezeSensitivity:
    """Tilt after the squeeze against the grasp-force rise time and ``k_xy`` (cached).

    The squeeze starts outside the friction cone (14 deg, Sec. 5.1) and the peg slides. How
    far it slides depends on how fast the force rises: a step overshoots into the cone (a
    free peg squeezed by a step settles at 6.56 deg, as far inside the 10 deg edge as it
    started outside), a slow ramp lets it creep quasi-statically to the edge. On the table
    the base's friction and the hand's Cartesian stiffness ``k_xy`` take part too. One
    no-tactile run to the lift per value (about 0.5 s each), one parameter at a time.

    Parameters
    ----------
    rise_times_s : sequence of float
        Rise times, s, in :data:`RISE_TIME_RANGE_S`; 1 to :data:`MAX_SENSITIVITY_VALUES`.
    k_xy : sequence of float
        Cartesian stiffnesses, N/m, in :data:`K_XY_RANGE`; 1 to
        :data:`MAX_SENSITIVITY_VALUES`.
    model : SimulationModel, optional
        The model varied (default: the setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    SqueezeSensitivity

    Raises
    ------
    ValueError, TypeError
        Naming the argument that is empty, too long, out of range or not a model.
    """
    model = current().simulation if model is None else model
    check_model("model", model)
    rise = _values("rise_times_s", rise_times_s, RISE_TIME_RANGE_S)
    kxy = _values("k_xy", k_xy, K_XY_RANGE)
    return _squeeze_sensitivity(rise, kxy, model)


def _values(name: str, values: object, bounds: tuple[float, float]) -> tuple[float, ...]:
    """A 1-d sequence of 1 to :data:`MAX_SENSITIVITY_VALUES` numbers in ``bounds``."""
    arr = np.atleast_1d(v.in_closed_interval(name, values, *bounds))
    if arr.ndim != 1 or not 1 <= arr.size <= MAX_SENSITIVITY_VALUES:
        raise ValueError(
            f"{name} must be 1 to {MAX_SENSITIVITY_VALUES} numbers (got shape {arr.shape})"
        )
    return tuple(float(x) for x in arr)


@per_setup
def _squeeze_sensitivity(
    rise_times_s: tuple[float, ...], k_xy: tuple[float, ...], model: SimulationModel
) -> SqueezeSensitivity:
    """:func:`squeeze_sensitivity`, cached on the setup in force and its normalised
    arguments."""
    rise = np.array([float(r) for r in rise_times_s])
    kxy = np.array([float(k) for k in k_xy])
    return SqueezeSensitivity(
        rise_time_s=rise,
        tilt_vs_rise_deg=np.array(
            [_squeezed_tilt(replace(model, grasp_rise_time=r)) for r in rise]
        ),
        k_xy=kxy,
        tilt_vs_k_xy_deg=np.array([_squeezed_tilt(replace(model, k_xy=k)) for k in kxy]),
        model=model,
    )
