"""The held grasp of the Sec. 5.2 stiffness study: its model, its warm-up and the servo-tick
loop that the Floquet analysis (:mod:`.floquet`) and the jitter runs (:mod:`.jitter`) step.

The held grasp (peg clear of the table, desired orientation vertical, :func:`hold_model`) is
an equilibrium of the noise-free sampled-data loop. This module holds what every part of the
study shares:

* the study's schemes and rates (:data:`SCHEMES`, :data:`RATES_HZ`), its servo rate and
  integration step (:func:`servo_rate`, :func:`stability_dt`) and the neutral directions of
  the equilibrium (:data:`NEUTRAL_MODES`);
* each trial's noise seed from its identity (:func:`noise_seed`) and the released-tilt run
  (:func:`step_response`);
* the warm-up of the held grasp (:func:`warmup_ticks` at :data:`WARMUP_GAIN`), memoised per
  public computation (:func:`session`, :func:`warm`, :func:`warm_up`);
* the state components the rest of the loop reads after a controller tick
  (:func:`layout`, :func:`read_state`, :func:`write_state`), and
  :func:`run_ticks`, which advances a batch of held grasps tick by tick, noise-free or noisy,
  compiled (:func:`.kernel.hold_ticks`) or with the numpy controller.
"""

from __future__ import annotations

import contextlib
import contextvars
from collections.abc import Iterator
from dataclasses import replace
from math import gcd

import numpy as np
from numpy.typing import ArrayLike

from ..params import HAND, SimulationModel  # the paper's: its constants only
from ..setup import current
from . import kernel
from .controller import FRAME_FIELDS, ControllerState, controller_tick
from .physics import (
    DIVERGED_RATE_RAD_S,
    HOLD_DIVERGED_TILT_RAD,
    HOLD_DIVERGED_TIP_TRAVEL_M,
    State,
    advance_state,
    model_vector,
)
from .runs import Run, grasped_state, simulate
from .sensing import SENSING, TACTILE_SCHEMES, ScanTiming, Sensing
from .trials import Trials, make_trials, trial_seed

SCHEMES = tuple(scheme.name.lower() for scheme in TACTILE_SCHEMES)
"""Names of the paper's three ways of using tactile data (Sec. 5.2), in its order (a), (b),
(c): ``("tactile_filtered", "tactile_interpolated", "model")``."""

RATES_HZ = (25.0, 50.0, 100.0, 200.0)
"""Tactile rates of the stiffness study, Hz: the paper's 25 Hz, the improved sensor's 200 Hz
(Sec. 5.2) and two between. Each period of the tactile and servo schedules divides
:func:`warmup_ticks`."""

STEP_DEG = 2.0
"""Initial tilt of :func:`step_response`, degrees."""

WARMUP_S = 0.4
"""Time the held grasp settles, noise-free at :data:`WARMUP_GAIN`, before the equilibrium is
refined by Newton iterations on the period map (:func:`~.floquet.loop_growth`), s."""


def _warmup_ticks(servo_rate_hz: float) -> int:
    """:data:`WARMUP_S` in servo ticks, rounded up to a whole number of every
    :data:`RATES_HZ` schedule period (200 at the paper's 500 Hz, 160 at 400 Hz)."""
    from math import lcm

    servo = round(servo_rate_hz * 1000)
    periods = [servo // gcd(round(r * 1000), servo) for r in RATES_HZ if r <= servo_rate_hz]
    step = lcm(*periods) if periods else 1
    ticks = round(WARMUP_S * servo_rate_hz)
    return -(-ticks // step) * step


WARMUP_TICKS = _warmup_ticks(HAND.servo_rate)
"""Servo ticks of the paper's warm-up (:func:`_warmup_ticks`: 200 at its 500 Hz servo); the
study reads :func:`warmup_ticks`, that of the setup in force."""


def servo_rate() -> float:
    """The servo rate of the setup in force, Hz (:func:`tactstiff.setup.current`)."""
    return current().hand.servo_rate


def warmup_ticks(servo_rate_hz: float | None = None) -> int:
    """Servo ticks of the warm-up at ``servo_rate_hz``, Hz (:func:`_warmup_ticks`; default:
    the servo rate of the setup in force, :func:`tactstiff.setup.current`;
    :data:`WARMUP_TICKS` for the paper's)."""
    return _warmup_ticks(servo_rate() if servo_rate_hz is None else servo_rate_hz)


WARMUP_GAIN = 0.03
"""Rotational stiffness of the warm-up, N m/rad: stable for every scheme and rate studied."""

NEUTRAL_MODES = {"tactile_filtered": 2, "tactile_interpolated": 2, "model": 3}
"""Eigenvalues exactly 1 of the held grasp's monodromy matrix, per scheme: the equilibrium is
not isolated. Friction fixes only the stretch of the tangential stick springs, not where on the
faces the tips hold, so the peg may sit anywhere along its faces (1) and the two tips at any
offset from each other along the faces (2), with the same forces; scheme (c) integrates the
rolling model, so any offset of its estimate is held as well (3). These directions neither
grow nor decay; :func:`~.floquet.loop_growth` removes the eigenvalues nearest 1 in this number and
reports how far from 1 they were (``neutral_error``)."""


_WARM: contextvars.ContextVar[dict] = contextvars.ContextVar("tactstiff_stability_warm")
"""The warm-ups of the :func:`session` in force: (scheme, rate, model, scan, setup) -> settled
(State, ControllerState). A context variable, so two computations in two threads keep their
own."""

_WARM_OUTSIDE: dict = {}  # the warm-ups of calls outside any session (same key)


def _warm_memo() -> dict:
    """The warm-ups of the session in force (outside any, one module-wide memo)."""
    return _WARM.get(_WARM_OUTSIDE)


@contextlib.contextmanager
def session() -> Iterator[None]:
    """One public computation: its own warm-ups, memoised only inside it, so a result never
    depends on what ran before."""
    token = _WARM.set({})
    try:
        yield
    finally:
        _WARM.reset(token)


# --- trials and their identity ----------------------------------------------------------


def noise_seed(scheme: str, rate: float, replicate: int) -> int:
    """Seed of a trial's tactile noise from its identity (scheme, rate, gain, replicate).

    :func:`~.scenario.trial_seed` with gain index 0 for every gain: the trials of one scheme,
    rate and replicate share their noise across gains (common random numbers), so a change
    with the gain is not a re-draw; nothing depends on the trial's position in a batch.

    Parameters
    ----------
    scheme : str
        A name of :data:`~.sensing.SENSING`.
    rate : float
        Tactile rate, Hz.
    replicate : int
        Replicate index, >= 0.

    Returns
    -------
    int
    """
    return trial_seed(scheme, rate, 0, replicate)


STABILITY_DT = 1 / (64 * HAND.servo_rate)
"""Integration step of the stiffness study at the paper's 500 Hz servo, s (31.25 us: 64 steps
per servo period); the study reads :func:`stability_dt`, that of the setup in force.

The limits of schemes (b) and (c) are set by a mode at the servo's Nyquist rate (250 Hz),
where the contacts' semi-implicit Euler integration at the model's 0.5 ms step is not
converged: their brackets fall from 6.4 N m/rad at 0.5 ms to 5.6 at 0.25 ms, 5.2 at
0.125 ms and 5.0-5.2 at 62.5, 31.25 and 15.6 us, towards the one-axis servo limit (5.1). The
limits of scheme (a) and of (b) at 100-200 Hz do not move with the step. Checked in
``tests/test_stability.py`` (half the step moves no bracket by more than one 5 % step)."""


def stability_dt() -> float:
    """Integration step of the stiffness study for the setup in force, s: 64 steps per servo
    period (:data:`STABILITY_DT` for the paper's)."""
    return 1 / (64 * servo_rate())


def hold_model(model: SimulationModel | None = None) -> SimulationModel:
    """The model of the stiffness study: grasp held (no lift), desired orientation vertical,
    full grasp force from the start, integrated at :func:`stability_dt` (when finer than
    the model's step).

    Parameters
    ----------
    model : SimulationModel, optional
        The model to modify (default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    SimulationModel
    """
    model = current().simulation if model is None else model
    return replace(
        model,
        settle_time=1e6,
        hold_grasp_orientation=False,
        grasp_rise_time=1e-3,
        dt=min(model.dt, stability_dt()),
    )


def step_response(
    schemes: str | ArrayLike,
    rates: ArrayLike,
    k_theta: ArrayLike,
    *,
    step_deg: float = STEP_DEG,
    duration: float = 2.5,
    noise: bool = True,
    replicate: ArrayLike = 0,
    model: SimulationModel | None = None,
    progress: bool = False,
) -> Run:
    """Release a peg held ``step_deg`` off vertical and let each controller roll it upright.

    Parameters
    ----------
    schemes : str or array_like
        Sensing scheme names (:data:`~.sensing.SENSING`).
    rates : array_like
        Tactile scan rates, Hz.
    k_theta : array_like
        Rotational stiffness, N m/rad. ``schemes``, ``rates``, ``k_theta`` and ``replicate``
        broadcast to one trial axis.
    step_deg : float
        Initial tilt, degrees.
    duration : float
        Simulated time, s.
    noise : bool
        Whether the tactile frames carry the sensor's read-out noise, seeded from each trial's
        identity (:func:`noise_seed`).
    replicate : array_like of int
        Replicate index of each trial (its noise seed).
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    progress : bool
        Show a progress bar.

    Returns
    -------
    Run
    """
    model = current().simulation if model is None else model
    m = hold_model(model)
    b = np.broadcast_arrays(np.asarray(schemes, dtype=object), rates, k_theta, replicate)
    names, rates, gains, reps = (np.asarray(x).ravel() for x in b)
    seeds = [
        noise_seed(str(n), float(r), int(q)) for n, r, q in zip(names, rates, reps, strict=True)
    ]
    trials = make_trials(
        list(names), k_theta=gains, tactile_rate=rates, noise=noise, seed=seeds, model=m
    )
    state = grasped_state(trials, step_deg, m)
    return simulate(trials, duration=duration, model=m, state=state, progress=progress)


# --- the period map of the held grasp ---------------------------------------------------------

_MECH = (
    *(("s", "com", (i,)) for i in range(2)),
    *(("s", "vel", (i,)) for i in range(2)),
    ("s", "theta", ()),
    ("s", "omega", ()),
    *(("s", "tip", (f, x)) for f in range(2) for x in range(2)),
    *(("s", "tip_vel", (f, x)) for f in range(2) for x in range(2)),
    *(("s", "stick_tip", (i,)) for i in range(2)),
    *(("c", "command", (f, x)) for f in range(2) for x in range(2)),
    ("c", "theta_est", ()),
)
_FRAME = range(7)  # frame fields without the rolled angle (FRAME_FIELDS[:7])
_PREV = range(7)  # previous-tick values without the rolled angle


def period_ticks(rate: float) -> int:
    """Servo ticks after which the tactile and servo schedules repeat."""
    r, s = round(rate * 1000), round(servo_rate() * 1000)
    return s // gcd(r, s)


def layout(scheme: str, c: ControllerState, trial: int, tick: int, rate: float) -> list:
    """The state components of one trial after the controller tick ``tick``: those the rest
    of the loop reads (memory written before it is read, or never read, is left out)."""
    lay = list(_MECH)
    if SENSING[scheme] is Sensing.MODEL:
        return [*lay, ("c", "rolled", ()), *(("c", "prev", (i,)) for i in range(3, 7))]
    lay += [("c", "filtered", ()), *(("c", "held", (i,)) for i in _FRAME)]
    lay += [("c", "prev", (i,)) for i in _PREV]
    setup = current()
    rows = setup.tactile_array.rows
    t = tick / setup.hand.servo_rate
    k = int(np.floor(t * rate + 1e-9))  # the frame being scanned
    offsets = c.scan.row_offsets(rows)
    read = (k + offsets) / rate <= t + 1e-12
    if not read.all():  # rows already read of an unfinished frame
        for r in np.flatnonzero(read):
            lay += [("c", "rows", (k % 2, q, tip, int(r))) for q in range(2) for tip in range(2)]
        if (k + c.scan.reference_offset(rows)) / rate <= t + 1e-12:
            lay += [("c", "ref", (k % 2, q)) for q in range(4)]
    slots = c.pipeline.shape[0]
    for f in range(k - c.latency + 1, k + 1):  # finished, not yet delivered
        if f >= 0 and c.pipeline_frame[f % slots, trial] == f:
            lay += [("c", "pipeline", (f % slots, q)) for q in _FRAME]
    return lay


def read_state(s: State, c: ControllerState, lay: list, idx: np.ndarray) -> np.ndarray:
    """The components ``lay`` (:func:`layout`) of trials ``idx``: one row per component."""
    return np.array([getattr(s if o == "s" else c, f)[(*sub, idx)] for o, f, sub in lay])


def write_state(s: State, c: ControllerState, lay: list, idx: np.ndarray, x: np.ndarray) -> None:
    """Set the components ``lay`` (:func:`layout`) of trials ``idx`` to the rows of ``x``."""
    for (o, f, sub), v in zip(lay, x, strict=True):
        getattr(s if o == "s" else c, f)[(*sub, idx)] = v


def run_ticks(
    s: State,
    c: ControllerState,
    trials: Trials,
    m: SimulationModel,
    tick0: int,
    ticks: int,
    at=None,
    gens: list | None = None,
    *,
    stops: tuple[int, ...] | None = None,
    trace: np.ndarray | None = None,
    engine: str = "compiled",
) -> np.ndarray:
    """Advance ``ticks`` servo periods from just after the controller tick ``tick0``,
    noise-free unless ``gens`` gives the noisy trials their generators; ``s`` and ``c`` updated
    in place.

    ``at(k)`` is called after the k-th tick for each ``k`` of ``stops`` (every tick if None);
    ``trace`` (``(ticks, N)``), if given, receives the orientation after each tick's physics.
    ``engine="numpy"`` steps the batch with :func:`.controller.controller_tick` per tick (the
    reference the tests hold the compiled loop of :func:`.kernel.hold_ticks` to).

    Returns the tick (after ``tick0``) at which each trial left the valid range (non-finite,
    spinning or flung away; ``ticks + 1`` if never): such a trial is put back to its starting
    state and its command zeroed, so the batch runs on.
    """
    servo = servo_rate()
    sub = round(1 / (m.dt * servo))
    normal = np.zeros((2, trials.n))
    gens = [None] * trials.n if gens is None else gens
    start = s.copy()
    failed = np.full(trials.n, ticks + 1)
    if engine == "numpy":
        p, mu = model_vector(m), np.ascontiguousarray(trials.mu, dtype=float)
        for j in range(tick0 + 1, tick0 + ticks + 1):
            advance_state(s, sub, c.command, mu, p, normal)
            with np.errstate(invalid="ignore"):
                ok = np.isfinite(s.theta) & (np.abs(s.theta) < HOLD_DIVERGED_TILT_RAD)
                bad = ~(ok & (np.abs(s.omega) < DIVERGED_RATE_RAD_S))
                bad |= ~(np.abs(s.tip - start.tip) < HOLD_DIVERGED_TIP_TRAVEL_M).all(axis=(0, 1))
            if bad.any():
                for f in State.__dataclass_fields__:
                    getattr(s, f)[..., bad] = getattr(start, f)[..., bad]
                normal[:, bad] = 0.0
                failed = np.where(bad & (failed > ticks), j - tick0, failed)
            controller_tick(j, j / servo, s, normal, c, trials, gens, m)
            c.command[..., failed <= ticks] = 0.0
            if trace is not None:
                trace[j - tick0 - 1] = s.theta
            if at is not None and (stops is None or j - tick0 in stops):
                at(j - tick0)
        return failed
    p, q, settings, array = kernel.inputs(trials, m, c, sub)
    noise = kernel.NoiseFrames(gens, trials.tactile_rate)
    st, st0, cs = kernel.state_arrays(s), kernel.state_arrays(start), kernel.controller_arrays(c)
    rows = np.zeros((0, trials.n)) if trace is None else trace
    every = range(1, ticks + 1) if stops is None else stops
    points = sorted({k for k in every if 1 <= k <= ticks} | {ticks}) if at else [ticks]
    done = 0
    for k in points:
        z, zrow, zused = noise.buffer(k - done)
        kernel.hold_ticks(tick0 + done + 1, tick0 + k + 1, tick0, ticks, st, st0, cs, settings,
                          p, q, array, normal, z, zrow, zused, failed, rows)  # fmt: skip
        noise.keep()
        done = k
        if at is not None and (stops is None or k in stops):
            at(k)
    return failed


def _start(trials: Trials, m: SimulationModel, scan: ScanTiming) -> tuple:
    """The held grasp at tick 0: vertical peg between level tips, first controller tick run."""
    s = grasped_state(trials, 0.0, m)
    c = ControllerState.start(trials.n, m.tactile_latency_frames, scan)
    normal = np.zeros((2, trials.n))
    advance_state(s, 0, c.command, np.ascontiguousarray(trials.mu), model_vector(m), normal)
    controller_tick(0, 0.0, s, normal, c, trials, [None] * trials.n, m)
    return s, c


def warm(scheme: str, rate: float, model: SimulationModel, scan: ScanTiming) -> tuple:
    """The held grasp of one scheme and rate after :func:`warmup_ticks` at
    :data:`WARMUP_GAIN` (memoised in the :func:`session`, per setup; :func:`warm_up`
    computes several in one batch)."""
    memo = _warm_memo()
    key = (scheme, float(rate), model, scan, current())
    if key not in memo:
        warm_up([(scheme, rate)], model, scan)
    return memo[key]


def warm_up(pairs: list, model: SimulationModel, scan: ScanTiming) -> None:
    """Settle the held grasp of every ``(scheme, rate)`` not yet memoised, in one batch (each
    trial is independent of the others, so the result is that of a batch of one)."""
    memo, setup = _warm_memo(), current()
    todo = sorted(
        {(s, float(r)) for s, r in pairs} - {k[:2] for k in memo if k[2:] == (model, scan, setup)}
    )
    if not todo:
        return
    m = hold_model(model)
    # scheme (c) settles under the filtered centroid, then starts its rolling model from the
    # last frame delivered: its offset is that of a settled grasp, not of the first transient
    model_pair = np.array([SENSING[s] is Sensing.MODEL for s, _ in todo])
    trials = make_trials(
        [SCHEMES[0] if mp else s for (s, _), mp in zip(todo, model_pair, strict=True)],
        k_theta=WARMUP_GAIN,
        tactile_rate=[r for _, r in todo],
        noise=False,
        model=m,
    )
    s, c = _start(trials, m, scan)
    run_ticks(s, c, trials, m, 0, warmup_ticks())
    theta, rolled = FRAME_FIELDS.index("theta"), FRAME_FIELDS.index("rolled")
    c.model_offset[model_pair] = c.held[theta, model_pair] - c.held[rolled, model_pair]
    c.model_ready[model_pair] = True
    c.theta_est[model_pair] = c.model_offset[model_pair] + c.rolled[model_pair]
    for i, (scheme, rate) in enumerate(todo):
        memo[(scheme, rate, model, scan, setup)] = (s.take([i]), c.take([i]))


def concat_states(parts: list) -> State:
    """The states ``parts`` joined along the trial axis, in order."""
    fields = State.__dataclass_fields__
    return State(*(np.concatenate([getattr(p, f) for p in parts], axis=-1) for f in fields))


def concat_controllers(parts: list) -> ControllerState:
    """The controller states ``parts`` (one latency and scan) joined along the trial axis."""
    fields = [f for f in ControllerState.__dataclass_fields__ if f not in ("latency", "scan")]
    arrays = {f: np.concatenate([getattr(p, f) for p in parts], axis=-1) for f in fields}
    return ControllerState(**arrays, latency=parts[0].latency, scan=parts[0].scan)


def warm_vector(scheme: str, rate: float, model: SimulationModel, scan: ScanTiming) -> np.ndarray:
    """The components (:func:`layout`) of the warmed-up held grasp (:func:`warm`)."""
    s0, c0 = warm(scheme, rate, model, scan)
    return read_state(s0, c0, layout(scheme, c0, 0, warmup_ticks(), rate), np.zeros(1, int))[:, 0]
