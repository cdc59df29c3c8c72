"""How slow tactile updates limit the object stiffness (Sec. 5.2), by linearising the full
simulated loop, and the noise-driven precision that remains below the limit.

The paper used tactile data three ways: (a) "this contact centroid information was directly
incorporated into the controller" after a one-pole 100 Hz filter, (b) "updates the tactile
sensory information at 25 Hz, while using a small displacement model to interpolate between
the sensed data points ... which does not require a priori knowledge of the object width",
and (c) "the pure model based scheme" (rolling kinematics with the known width). It reports
that (b)'s "stiffness gain could be set higher than the previous filtered sensing method, but
it did not approach that of the pure model based scheme": (a) < (b) < (c).

Stability here means no growth: the held grasp (peg clear of the table, desired orientation
vertical, :func:`hold_model`) is an equilibrium of the noise-free sampled-data loop, and it is
stable when every perturbation decays. :func:`loop_growth` linearises the *full* simulated
model (contacts with stick springs, fingers, 500 Hz controller, row-by-row tactile scan,
localisation, latency) about that equilibrium: it perturbs each state component, simulates
one period of the tactile and servo schedules noise-free (all perturbations in one batch),
builds the monodromy matrix by central differences and takes its spectral radius, with the
equilibrium's neutral directions removed (:data:`NEUTRAL_MODES`). :func:`max_stable_stiffness`
brackets the gain at which the radius crosses 1 to 5 %. :func:`jitter` measures, separately,
the RMS orientation jitter the sensor noise drives at a fixed stable gain, over seeds derived
from each trial's identity (:func:`noise_seed`).

The one-axis sampled-data model (:func:`sampled_data_limit`, :func:`damper_dominated_bound`)
stays as the analytic comparison.
"""

from __future__ import annotations

import contextlib
import contextvars
import itertools
from collections.abc import Iterator
from dataclasses import dataclass, replace
from math import gcd

import numpy as np
from numpy.typing import ArrayLike

from ..params import HAND, SIMULATION, SimulationModel  # the paper's: its constants only
from ..setup import current, per_setup
from ..stats import t_interval
from ..validation import as_real, broadcast, in_closed_interval, one_of, positive
from . import kernel
from .controller import FRAME_FIELDS, ControllerState, controller_tick
from .physics import (
    K_THETA_RANGE,
    State,
    advance_state,
    check_model,
    choice,
    clockwise_deg,
    describe,
    model_vector,
    scalar,
    whole,
)
from .scenario import Run, Trials, grasped_state, make_trials, simulate, trial_seed
from .sensing import (
    SCAN,
    SENSING,
    SNAPSHOT,
    TACTILE_SCHEMES,
    ScanTiming,
    Sensing,
    filter_gain,
    frame_due,
)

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
refined by Newton iterations on the period map (:func:`loop_growth`), s."""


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
grow nor decay; :func:`loop_growth` removes the eigenvalues nearest 1 in this number and
reports how far from 1 they were (``neutral_error``)."""

GAIN_RANGE = (0.03, 30.0)
"""Gains the stability bracket searches, N m/rad."""

BRACKET_RATIO = 1.05
"""Each stiffness limit is bracketed to 5 %: ``k_max_high / k_max_low <= 1.05``."""

JITTER_GAINS = (SIMULATION.k_theta_tactile,)
"""The paper's gains of the jitter study, N m/rad: the Figure 6 gain, stable for every scheme
and rate; the study reads :func:`jitter_gains`, those of the setup in force."""


def jitter_gains() -> tuple[float, ...]:
    """Gains of the jitter study for the setup in force, N m/rad: its simulation's
    ``k_theta_tactile`` (:data:`JITTER_GAINS` for the paper's)."""
    return (current().simulation.k_theta_tactile,)


JITTER_SEEDS = 32
"""Replicates (noise seeds) per scheme, rate and gain of :func:`jitter`."""

JITTER_SETTLE_S, JITTER_WINDOW_S = 0.2, 1.0
"""The jitter run starts at the noise-free equilibrium, lets the noise act for
``JITTER_SETTLE_S`` and measures over the next ``JITTER_WINDOW_S`` (about 12 closed-loop
time constants ``b / k`` at the Figure 6 gain)."""

_WARM: contextvars.ContextVar[dict] = contextvars.ContextVar("tactstiff_stability_warm")
"""The warm-ups of the :func:`_session` in force: (scheme, rate, model, scan, setup) -> settled
(State, ControllerState). A context variable, so two computations in two threads keep their
own."""

_WARM_OUTSIDE: dict = {}  # the warm-ups of calls outside any session (same key)


def _warm_memo() -> dict:
    """The warm-ups of the session in force (outside any, one module-wide memo)."""
    return _WARM.get(_WARM_OUTSIDE)


@contextlib.contextmanager
def _session() -> Iterator[None]:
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
    gains: ArrayLike,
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
    gains : array_like
        Rotational stiffness, N m/rad. ``schemes``, ``rates``, ``gains`` and ``replicate``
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
    b = np.broadcast_arrays(np.asarray(schemes, dtype=object), rates, gains, replicate)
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


def _period_ticks(rate: float) -> int:
    """Servo ticks after which the tactile and servo schedules repeat."""
    r, s = round(rate * 1000), round(servo_rate() * 1000)
    return s // gcd(r, s)


def _layout(scheme: str, c: ControllerState, trial: int, tick: int, rate: float) -> list:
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


def _shift(entry: tuple, frames: int, slots: int) -> tuple:
    """The same component ``frames`` frames later (frame memory lives in slot ``k % n``)."""
    obj, field, sub = entry
    if field in ("rows", "ref"):
        return obj, field, ((sub[0] + frames) % 2, *sub[1:])
    if field == "pipeline":
        return obj, field, ((sub[0] + frames) % slots, *sub[1:])
    return entry


def _step(entry: tuple) -> float:
    """Central-difference step of a component: 1e-8 m, 1e-7 rad, 1e-6 m/s, rad/s or N."""
    _, field, sub = entry
    if field in ("vel", "tip_vel", "omega", "command"):
        return 1e-6
    if field in ("com", "tip", "stick_tip", "ref"):
        return 1e-8
    if field in ("held", "pipeline") and sub[-1] > 0:
        return 1e-8  # r12 and tip centres
    if field == "prev":
        return 1e-6 if sub[0] in (1, 2) else (1e-8 if sub[0] > 2 else 1e-7)
    if field == "rows":
        return 1e-5 if sub[1] == 0 else 1e-6  # arc, mm; force, N
    return 1e-7


def _read(s: State, c: ControllerState, lay: list, idx: np.ndarray) -> np.ndarray:
    return np.array([getattr(s if o == "s" else c, f)[(*sub, idx)] for o, f, sub in lay])


def _write(s: State, c: ControllerState, lay: list, idx: np.ndarray, x: np.ndarray) -> None:
    for (o, f, sub), v in zip(lay, x, strict=True):
        getattr(s if o == "s" else c, f)[(*sub, idx)] = v


def _run(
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
                bad = ~(np.isfinite(s.theta) & (np.abs(s.theta) < 1.0) & (np.abs(s.omega) < 1e3))
                bad |= ~(np.abs(s.tip - start.tip) < 0.05).all(axis=(0, 1))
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


def _warm(scheme: str, rate: float, model: SimulationModel, scan: ScanTiming) -> tuple:
    """The held grasp of one scheme and rate after :func:`warmup_ticks` at
    :data:`WARMUP_GAIN` (memoised in the :func:`_session`, per setup; :func:`_warm_up`
    computes several in one batch)."""
    memo = _warm_memo()
    key = (scheme, float(rate), model, scan, current())
    if key not in memo:
        _warm_up([(scheme, rate)], model, scan)
    return memo[key]


def _warm_up(pairs: list, model: SimulationModel, scan: ScanTiming) -> None:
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
    _run(s, c, trials, m, 0, warmup_ticks())
    theta, rolled = FRAME_FIELDS.index("theta"), FRAME_FIELDS.index("rolled")
    c.model_offset[model_pair] = c.held[theta, model_pair] - c.held[rolled, model_pair]
    c.model_ready[model_pair] = True
    c.theta_est[model_pair] = c.model_offset[model_pair] + c.rolled[model_pair]
    for i, (scheme, rate) in enumerate(todo):
        memo[(scheme, rate, model, scan, setup)] = (s.take([i]), c.take([i]))


def _evaluate(items: list, model: SimulationModel, scan: ScanTiming, jacobian: bool) -> list:
    """Period map (and, with ``jacobian``, its central-difference Jacobian) of each item
    ``(scheme, rate, gain, x)``, all in one noise-free batch; each item is read after its own
    period (:func:`_period_ticks`)."""
    m = hold_model(model)
    warm_ticks, servo = warmup_ticks(), servo_rate()
    idx, blocks, states, ctrls = [], [], [], []
    for q, (scheme, rate, _, x) in enumerate(items):
        s0, c0 = _warm(scheme, rate, model, scan)
        lay = _layout(scheme, c0, 0, warm_ticks, rate)
        steps = np.array([_step(e) for e in lay])
        cols = 2 * len(lay) + 1 if jacobian else 1
        xs = np.repeat(np.asarray(x, dtype=float)[:, None], cols, axis=1)
        if jacobian:
            xs[np.arange(len(lay)), 1 + 2 * np.arange(len(lay))] += steps
            xs[np.arange(len(lay)), 2 + 2 * np.arange(len(lay))] -= steps
        s, c = s0.take(np.zeros(cols, int)), c0.take(np.zeros(cols, int))
        _write(s, c, lay, np.arange(cols), xs)
        blocks.append((q, lay, steps, len(idx), cols, _period_ticks(rate)))
        idx += [q] * cols
        states.append(s)
        ctrls.append(c)
    out: list = [None] * len(items)
    if not items:
        return out
    s, c = _concat_states(states), _concat_controllers(ctrls)
    trials = make_trials(
        [items[q][0] for q in idx],
        k_theta=[items[q][2] for q in idx],
        tactile_rate=[items[q][1] for q in idx],
        noise=False,
        model=m,
    )

    def read(ticks: int) -> None:
        for q, lay, steps, first, cols, period in blocks:
            if period != ticks:
                continue
            frames = round(ticks * items[q][1] / servo)
            end = [_shift(e, frames, c.pipeline.shape[0]) for e in lay]
            x_end = _read(s, c, end, np.arange(first, first + cols))
            jac = (x_end[:, 1::2] - x_end[:, 2::2]) / (2 * steps) if jacobian else None
            out[q] = (lay, steps, x_end[:, 0], jac, ticks)

    periods = tuple(sorted({b[5] for b in blocks}))
    failed = _run(s, c, trials, m, warm_ticks, periods[-1], read, stops=periods)
    for q, _, _, first, cols, period in blocks:  # left the valid range within its period
        if (failed[first : first + cols] <= period).any():
            out[q] = None
    return out


def _evaluate_safe(items: list, model, scan, jacobian: bool) -> list:
    """:func:`_evaluate`, with an item whose state leaves the valid range (non-finite forces)
    returned as None instead of stopping the batch."""
    ok = [q for q, it in enumerate(items) if np.isfinite(it[3]).all()]
    out: list = [None] * len(items)
    try:
        for q, r in zip(ok, _evaluate([items[q] for q in ok], model, scan, jacobian), strict=True):
            out[q] = r
    except ValueError:
        for q in ok:
            try:
                out[q] = _evaluate([items[q]], model, scan, jacobian)[0]
            except ValueError:
                out[q] = None
    return out


def _concat_states(parts: list) -> State:
    fields = State.__dataclass_fields__
    return State(*(np.concatenate([getattr(p, f) for p in parts], axis=-1) for f in fields))


def _concat_controllers(parts: list) -> ControllerState:
    fields = [f for f in ControllerState.__dataclass_fields__ if f not in ("latency", "scan")]
    arrays = {f: np.concatenate([getattr(p, f) for p in parts], axis=-1) for f in fields}
    return ControllerState(**arrays, latency=parts[0].latency, scan=parts[0].scan)


@dataclass(frozen=True)
class LoopGrowth:
    """Growth of perturbations of the held grasp, noise-free, per gain (:func:`loop_growth`).

    Attributes
    ----------
    scheme : str
        Sensing scheme (:data:`SCHEMES`).
    rate_hz : float
        Tactile rate, Hz.
    gains : (G,) array
        Rotational stiffness, N m/rad.
    radius : (G,) array
        Spectral radius of the monodromy matrix over one tactile frame (the period's radius
        to the power ``1 / frames``), neutral modes removed: < 1 stable, > 1 unstable.
    growth_rate : (G,) array
        ``ln(radius) * rate``: exponential growth (> 0) or decay (< 0) rate of the slowest
        mode, 1/s.
    frequency_hz : (G,) array
        Frequency of that mode from its eigenvalue's argument over the period, Hz (0 for a
        real eigenvalue; aliased above half the period's rate).
    neutral_error : (G,) array
        Largest distance from 1 of the :data:`NEUTRAL_MODES` eigenvalues removed.
    residual : (G,) array
        Largest change of the refined equilibrium over one period, in units of each
        component's difference step (an equilibrium: << 1).
    """

    scheme: str
    rate_hz: float
    gains: np.ndarray
    radius: np.ndarray
    growth_rate: np.ndarray
    frequency_hz: np.ndarray
    neutral_error: np.ndarray
    residual: np.ndarray


TRUST = 1e5
"""Largest Newton step per component, in units of its difference step (1 mm, 0.01 rad,
0.1 m/s, 0.1 N): keeps the iteration inside the region where the period map is smooth."""


def _newton(steps, x, f, jac, neutral: int) -> np.ndarray:
    """A Newton step towards the fixed point ``x = F(x)`` in step-scaled coordinates.

    ``I - J`` is singular along the ``neutral`` directions of the equilibrium family
    (:data:`NEUTRAL_MODES`): its smallest ``neutral`` singular values are dropped (no step
    along the family), and the step is kept inside :data:`TRUST`.
    """
    js = jac * steps[None, :] / steps[:, None]
    u, sv, vt = np.linalg.svd(np.eye(steps.size) - js)
    keep = sv.size - neutral
    dy = vt[:keep].T @ ((u[:, :keep].T @ ((f - x) / steps)) / sv[:keep])
    dy *= min(1.0, TRUST / max(float(np.max(np.abs(dy))), 1e-300))
    return x + steps * dy


EQUILIBRIUM_TOLERANCE = 0.05
"""An equilibrium moves less than this over one period, in units of each component's
difference step (so the Jacobian is taken at the equilibrium to second order)."""

NEWTON_ITERATIONS = 6
"""Most Newton iterations on the period map per gain."""

CLEARLY_UNSTABLE = 1.5
"""A radius per frame above this is unstable whatever the residual of the equilibrium: the
Newton iteration stops there (near an equilibrium the radius moves by far less)."""


def _warm_vector(scheme: str, rate: float, model: SimulationModel, scan: ScanTiming):
    s0, c0 = _warm(scheme, rate, model, scan)
    return _read(s0, c0, _layout(scheme, c0, 0, warmup_ticks(), rate), np.zeros(1, int))[:, 0]


def _growth(items: list, guesses: list, model: SimulationModel, scan: ScanTiming) -> list[tuple]:
    """For each ``(scheme, rate, gain)`` from its initial guess: radius, growth rate,
    frequency, neutral error, equilibrium residual (:class:`LoopGrowth` fields) and the
    equilibrium.

    Newton iterations, each a batch of the period map with its central-difference Jacobian,
    until the residual is below :data:`EQUILIBRIUM_TOLERANCE`; the eigenvalues are those of
    the last Jacobian. Each item iterates on its own, so its result does not depend on the
    others in the batch.
    """
    x = [np.array(g, dtype=float) for g in guesses]
    result: list = [None] * len(items)
    todo = list(range(len(items)))
    for it in range(NEWTON_ITERATIONS):
        ev = _evaluate_safe([(*items[q], x[q]) for q in todo], model, scan, jacobian=True)
        left = []
        for q, e in zip(todo, ev, strict=True):
            if e is None or not np.isfinite(e[3]).all():
                result[q] = None  # the iteration left the smooth region: no equilibrium found
                continue
            _, steps, f, jac, ticks = e
            resid = float(np.max(np.abs((f - x[q]) / steps)))
            result[q] = _spectrum(items[q], steps, jac, ticks, resid, x[q].copy())
            clearly_unstable = result[q][0] > CLEARLY_UNSTABLE
            if resid > EQUILIBRIUM_TOLERANCE and not clearly_unstable:
                if it < NEWTON_ITERATIONS - 1:
                    x[q] = _newton(steps, x[q], f, jac, NEUTRAL_MODES[items[q][0]])
                    left.append(q)
        todo = left
        if not todo:
            break
    nan = (np.nan, np.nan, np.nan, np.nan, np.inf, None)
    return [nan if r is None else r for r in result]


def _spectrum(item: tuple, steps, jac, ticks: int, resid: float, x) -> tuple:
    """Radius per frame, growth rate, frequency and neutral error of one monodromy matrix."""
    scheme, rate, _ = item
    lam = np.linalg.eigvals(jac * steps[None, :] / steps[:, None])
    neutral = NEUTRAL_MODES[scheme]
    order = np.argsort(np.abs(lam - 1.0))
    rest = lam[order[neutral:]]
    top = rest[np.argmax(np.abs(rest))]
    servo = servo_rate()
    period = ticks / servo
    return (
        float(np.abs(top)) ** (servo / (ticks * rate)),
        float(np.log(np.abs(top)) / period),
        float(abs(np.angle(top)) / (2 * np.pi * period)),
        float(np.max(np.abs(lam[order[:neutral]] - 1.0))),
        resid,
        x,
    )


def _predict(gain: float, known: list) -> np.ndarray:
    """Initial guess of the equilibrium at ``gain`` from the equilibria ``(gain, x)`` found:
    linear in ``1 / gain`` (the estimate's offset is a torque over the stiffness) through the
    two nearest (extrapolating at most 1.5 intervals), or the nearest alone."""
    latest = dict(known)  # one equilibrium per gain, the last found
    near = sorted(latest.items(), key=lambda gx: abs(np.log(gx[0] / gain)))[:2]
    if len(near) < 2 or near[0][0] == gain:
        return near[0][1]
    (g1, x1), (g2, x2) = near
    w = np.clip((1 / gain - 1 / g1) / (1 / g2 - 1 / g1), -1.5, 2.5)
    return x1 + w * (x2 - x1)


def _sweep(pairs: list, gains: np.ndarray, model, scan) -> tuple:
    """:func:`_growth` of every pair at every gain. The two lowest gains run first, one after
    the other (the first from the warm-up); every other gain then starts from the
    equilibrium predicted linearly in ``1 / gain`` from those two (:func:`_predict`), all in
    one batch."""
    order = np.argsort(gains)
    _warm_up(pairs, model, scan)
    known = [[(WARMUP_GAIN, _warm_vector(s, r, model, scan))] for s, r in pairs]
    res: list = [[None] * gains.size for _ in pairs]
    levels = [[j] for j in order[:2]] + ([list(order[2:])] if gains.size > 2 else [])
    for level in levels:
        items, guesses, where = [], [], []
        for i in range(len(pairs)):
            for j in level:
                items.append((*pairs[i], float(gains[j])))
                guesses.append(_predict(float(gains[j]), known[i]))
                where.append((i, j))
        out = _growth(items, guesses, model, scan)
        for (i, j), o in zip(where, out, strict=True):
            res[i][j] = o
            if o[4] <= EQUILIBRIUM_TOLERANCE:
                known[i].append((float(gains[j]), o[5]))
    return res, known


def _checked_gains(scheme: str, rate: float, gains: ArrayLike) -> np.ndarray:
    """Check one (scheme, rate) pair of the held-grasp analysis; the gains as a 1-d array."""
    one_of("scheme", scheme, SCHEMES)
    _check_rate(rate)
    return np.atleast_1d(np.asarray(gains, dtype=float))


def loop_growth(
    scheme: str,
    rate: float,
    gains: ArrayLike,
    *,
    model: SimulationModel | None = None,
    scan: ScanTiming = SCAN,
) -> LoopGrowth:
    """Spectral radius of the held grasp's sampled-data loop, linearised from the full model.

    The grasp settles noise-free for :func:`warmup_ticks` at :data:`WARMUP_GAIN`
    (:func:`hold_model`); at each gain the equilibrium is refined by chord-Newton steps on the
    period map ``x -> F(x)`` over one period of the tactile and servo schedules (20 servo
    ticks at 25 Hz, 5 at 100 and 200 Hz), and ``F`` is differentiated by central differences
    in every state component the loop reads (mechanical state, finger commands, the
    controller's estimate, filter, delivered and scanned frames). The monodromy matrix's
    eigenvalues, without the :data:`NEUTRAL_MODES`, give the radius per frame and the growth
    rate of the slowest mode.

    Parameters
    ----------
    scheme : str
        A name of :data:`SCHEMES`.
    rate : float
        Tactile rate, Hz (its period with the servo must divide :func:`warmup_ticks`).
    gains : array_like
        Rotational stiffness, N m/rad.
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    scan : ScanTiming
        When the tactile rows are read.

    Returns
    -------
    LoopGrowth
    """
    model = current().simulation if model is None else model
    gains = _checked_gains(scheme, rate, gains)
    with _session():
        res, _ = _sweep([(scheme, float(rate))], gains, model, scan)
    cols = np.array([o[:5] for o in res[0]]).T
    return LoopGrowth(scheme, float(rate), gains, *cols)


def check_analysable_rate(rate: float) -> None:
    """Refuse a tactile rate, Hz, that the Floquet analysis cannot use (``ValueError``): not in
    (0, servo rate] Hz, below 1 mHz, or with a period that does not divide
    :func:`warmup_ticks`."""
    _check_rate(rate)


def _check_rate(rate: float, name: str = "rate") -> None:
    r = scalar(name, rate)
    servo = servo_rate()
    if not 0 < r <= servo:
        raise ValueError(f"{name} must lie in (0, {servo:g}] Hz (the servo rate) (got {r:g})")
    where = "" if name == "rate" else f" (in {name})"
    if not round(r * 1000):
        raise ValueError(f"rate {r:g} Hz{where} is below 1 mHz, the schedules' resolution")
    ticks = _period_ticks(r)
    warm_ticks = warmup_ticks()
    if warm_ticks % ticks:
        raise ValueError(
            f"rate {r:g} Hz{where} repeats with the {servo:g} Hz servo every {ticks} ticks, "
            f"which does not divide the {warm_ticks}-tick warm-up; use e.g. 25, 50, 100, "
            "200 Hz"
        )


@dataclass(frozen=True)
class StiffnessLimits:
    """Largest stable rotational stiffness per scheme and tactile rate (N m/rad, Sec. 5.2).

    Stable: every perturbation of the noise-free held grasp decays (:func:`loop_growth`).

    Attributes
    ----------
    schemes : tuple of str
        Scheme names (:data:`SCHEMES`), ``S`` of them.
    rates : (R,) array
        Tactile rates, Hz.
    k_max : (S, R) array
        Lower end of each bracket: the largest gain found stable, every grid gain below it
        stable too.
    k_unstable : (S, R) array
        Upper end: the smallest gain found unstable (``k_unstable / k_max <= 1.05``); inf
        where every gain searched was stable (then ``radius_high`` and ``frequency_hz`` are
        NaN).
    radius_low, radius_high : (S, R) arrays
        Spectral radius per frame at the two ends (< 1 and >= 1; NaN at an end where no
        equilibrium was found, far beyond the limit).
    frequency_hz : (S, R) array
        Frequency of the mode that goes unstable, at ``k_unstable``, Hz.
    restabilises : (S, R) bool array
        Whether a gain of the initial grid above ``k_unstable`` was stable again.
    grid : (G,) array
        The initial geometric grid of gains, N m/rad.
    grid_radius : (S, R, G) array
        Radius per frame on that grid; NaN at a gain so far beyond the limit that the
        equilibrium's Newton iteration left the region where the period map is smooth (no
        equilibrium: unstable).
    """

    schemes: tuple
    rates: np.ndarray
    k_max: np.ndarray
    k_unstable: np.ndarray
    radius_low: np.ndarray
    radius_high: np.ndarray
    frequency_hz: np.ndarray
    restabilises: np.ndarray
    grid: np.ndarray
    grid_radius: np.ndarray

    @property
    def bracket(self) -> np.ndarray:
        """The upper end of each bracket (``k_unstable``), N m/rad."""
        return self.k_unstable


def max_stable_stiffness(
    schemes: tuple[str, ...] = SCHEMES,
    rates: ArrayLike = RATES_HZ,
    *,
    k_range: tuple[float, float] = GAIN_RANGE,
    grid: int = 12,
    ratio: float = BRACKET_RATIO,
    model: SimulationModel | None = None,
    scan: ScanTiming = SCAN,
) -> StiffnessLimits:
    """Bracket the gain at which the held grasp's spectral radius crosses 1, per scheme and rate.

    Each gain is judged by the radius of :func:`loop_growth` (its equilibrium continued from
    the lower gains, linearly in ``1 / gain``). A geometric grid of ``grid`` gains over
    ``k_range``, then rounds of interior points between the largest stable gain below the
    first unstable one and that gain, until the bracket ratio is at most ``ratio``. Each
    (scheme, rate) pair is refined on its own, so its limit does not depend on which other
    pairs share the batch. About 2 s for the paper's three schemes at four rates.

    Parameters
    ----------
    schemes : tuple of str
        Scheme names (:data:`SCHEMES`; one name alone is one scheme).
    rates : array_like
        Tactile rates, Hz, each in (0, servo rate] with a period of the tactile and servo
        schedules that divides :func:`warmup_ticks` (e.g. 25, 50, 100, 200 Hz). At most
        :data:`MAX_PAIRS` (scheme, rate) pairs.
    k_range : (float, float)
        Gains searched ``(low, high)``, N m/rad, ``low < high`` inside
        :data:`GAIN_LIMITS`. A pair unstable already at the lowest gain gets the bracket
        ``[0, low]`` (its limit is below the range: another hand's grasp can be).
    grid : int
        Gains of the initial grid, 2 to :data:`MAX_GRID`.
    ratio : float
        Largest bracket ratio ``k_unstable / k_max``, in :data:`RATIO_RANGE`.
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    scan : ScanTiming
        When the tactile rows are read.

    Returns
    -------
    StiffnessLimits

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range, or ``k_range`` if its lowest gain is unstable.
    """
    model = current().simulation if model is None else model
    schemes = _scheme_names("schemes", schemes)
    rates = _study_rates("rates", rates)
    if len(schemes) * rates.size > MAX_PAIRS:
        raise ValueError(
            f"schemes and rates make {len(schemes) * rates.size} pairs, more than {MAX_PAIRS}"
        )
    lo, hi = _gain_bracket("k_range", k_range, GAIN_LIMITS)
    grid = whole("grid", grid, 2, MAX_GRID, why="each gain a batch of the full model")
    ratio = scalar("ratio", ratio)
    if not RATIO_RANGE[0] <= ratio <= RATIO_RANGE[1]:
        raise ValueError(
            f"ratio must lie in [{RATIO_RANGE[0]:g}, {RATIO_RANGE[1]:g}] (got {ratio:g}): "
            "the bracket is refined to it"
        )
    check_model("model", model)
    if not isinstance(scan, ScanTiming):
        raise TypeError(f"scan must be a ScanTiming (got {describe(scan)})")
    pairs = [(s, float(r)) for s in schemes for r in rates]
    gains = np.geomspace(lo, hi, grid)
    with _session():
        return _bracket(schemes, rates, pairs, gains, ratio, model, scan)


GAIN_LIMITS = (1e-3, 100.0)
"""Gains :func:`max_stable_stiffness` may search, N m/rad (the limits found are 0.3-6)."""

MAX_GRID = 64
"""Most gains of :func:`max_stable_stiffness`'s initial grid."""

MAX_PAIRS = 64
"""Most (scheme, rate) pairs of one :func:`max_stable_stiffness` call."""

RATIO_RANGE = (1.001, 100.0)
"""Bracket ratios :func:`max_stable_stiffness` refines to (finer than 0.1 % is below the
resolution of the equilibrium's Newton iteration)."""


def _scheme_names(name: str, schemes: object) -> tuple[str, ...]:
    """A non-empty tuple of :data:`SCHEMES` names (one name alone is one scheme)."""
    if isinstance(schemes, str):
        schemes = (schemes,)
    if not isinstance(schemes, (tuple, list, np.ndarray)) or np.ndim(schemes) != 1:
        raise ValueError(
            f"{name} must be a sequence of names of {', '.join(SCHEMES)} (got {describe(schemes)})"
        )
    if len(schemes) == 0:
        raise ValueError(f"{name} must name at least one scheme")
    return tuple(choice(name, str(s) if isinstance(s, np.str_) else s, SCHEMES) for s in schemes)


def _study_rates(name: str, rates: object) -> np.ndarray:
    """A non-empty 1-d float array of rates each accepted by :func:`_check_rate`."""
    arr = np.atleast_1d(as_real(name, rates))
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(
            f"{name} must be one rate or a 1-d sequence of them (got shape {arr.shape})"
        )
    for r in arr:
        _check_rate(r, name)
    return arr


def _bracket(schemes, rates, pairs, gains, ratio, model, scan) -> StiffnessLimits:
    """The search of :func:`max_stable_stiffness`."""
    grid = gains.size
    res, known = _sweep(pairs, gains, model, scan)
    radius = np.array([[o[0] for o in row] for row in res])
    freq = np.array([[o[2] for o in row] for row in res])
    unstable = ~(radius < 1.0)  # unstable, or no equilibrium found
    # a pair unstable already at the lowest gain (another hand's grasp can be): its limit is
    # below the range, bracketed as [0, lowest gain], not refined
    below = unstable[:, 0]
    n = len(pairs)
    first = np.where(unstable.any(axis=1), np.argmax(unstable, axis=1), grid)
    last = np.minimum(first, grid - 1)
    lo = np.where(below, 0.0, gains[np.maximum(first - 1, 0)])
    hi = np.where(first < grid, gains[last], np.inf)
    r_lo = np.where(below, np.nan, radius[np.arange(n), np.maximum(first - 1, 0)])
    r_hi = np.where(first < grid, radius[np.arange(n), last], np.nan)
    f_hi = np.where(first < grid, freq[np.arange(n), last], np.nan)
    restab = np.array([(radius[i, first[i] :] < 1.0).any() for i in range(n)])
    while True:
        with np.errstate(divide="ignore"):
            open_ = ~below & np.isfinite(hi) & (hi / lo > ratio)
        if not open_.any():
            break
        # interior points: one round reaches the ratio, or narrows the bracket 5x
        n_in = np.clip(np.ceil(np.log(hi / lo) / np.log(ratio)) - 1, 1, 4).astype(int)
        items, guesses, owner = [], [], []
        for i in np.flatnonzero(open_):
            for g in np.geomspace(lo[i], hi[i], n_in[i] + 2)[1:-1]:
                items.append((*pairs[i], float(g)))
                guesses.append(_predict(float(g), known[i]))
                owner.append(i)
        out = _growth(items, guesses, model, scan)
        owner = np.array(owner)
        for i in np.flatnonzero(open_):
            mine = np.flatnonzero(owner == i)
            g = np.array([items[q][2] for q in mine])
            rad = np.array([out[q][0] for q in mine])
            for q in mine:
                if out[q][4] <= EQUILIBRIUM_TOLERANCE:
                    known[i].append((items[q][2], out[q][5]))
            bad = ~(rad < 1.0)
            if bad.any():
                j = int(np.argmax(bad))
                hi[i], r_hi[i], f_hi[i] = g[j], rad[j], out[mine[j]][2]
                if j > 0:
                    lo[i], r_lo[i] = g[j - 1], rad[j - 1]
            else:
                lo[i], r_lo[i] = g[-1], rad[-1]
    shape = (len(schemes), rates.size)
    return StiffnessLimits(
        schemes,
        rates,
        lo.reshape(shape),
        hi.reshape(shape),
        r_lo.reshape(shape),
        r_hi.reshape(shape),
        f_hi.reshape(shape),
        restab.reshape(shape),
        gains,
        radius.reshape(*shape, grid),
    )


STABILITY_CRITERION = (
    "noise-free held grasp; stable if the spectral radius of the loop over one tactile frame, "
    "linearised from the full simulated model (neutral equilibrium directions removed), is < 1; "
    "each limit bracketed to 5 %"
)
"""The stability criterion of :func:`max_stable_stiffness` (sidecar text)."""


def paper_stiffness_limits(model: SimulationModel | None = None) -> StiffnessLimits:
    """:func:`max_stable_stiffness` for the paper's three schemes at :data:`RATES_HZ`
    (Sec. 5.2; cached per setup; about 2 s).

    Parameters
    ----------
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).

    Returns
    -------
    StiffnessLimits

    Raises
    ------
    TypeError
        If ``model`` is not a :class:`~tactstiff.params.SimulationModel`.
    """
    model = current().simulation if model is None else model
    return _paper_stiffness_limits(check_model("model", model))


@per_setup
def _paper_stiffness_limits(model: SimulationModel) -> StiffnessLimits:
    """:func:`paper_stiffness_limits`, cached on the setup in force and the model in this
    process and, for the setup's own model, on disk beside the derivations as a plain
    ``.npz`` keyed by the sources and every parameter in force
    (:func:`tactstiff.codegen.result_cache_path`), so the processes of ``make test`` and of a
    configured report (pipeline, notebooks, claims) compute it once per machine and code."""
    from ..codegen import disk_cached

    if model != current().simulation:  # the disk key holds the setup in force, not this model
        return max_stable_stiffness(model=model)
    return disk_cached(
        "stiffness-limits", lambda: max_stable_stiffness(model=model), _save_limits, _load_limits
    )


_LIMIT_ARRAYS = (
    "rates",
    "k_max",
    "k_unstable",
    "radius_low",
    "radius_high",
    "frequency_hz",
    "restabilises",
    "grid",
    "grid_radius",
)


def _save_limits(path, limits: StiffnessLimits) -> None:
    from ..io import write_npz

    write_npz(
        path,
        schemes=np.asarray(limits.schemes, dtype=str),
        **{k: np.asarray(getattr(limits, k)) for k in _LIMIT_ARRAYS},
    )


def _load_limits(path) -> StiffnessLimits:
    from ..io import read_npz

    z = read_npz(path)
    return StiffnessLimits(
        schemes=tuple(str(x) for x in z["schemes"]), **{k: z[k] for k in _LIMIT_ARRAYS}
    )


# --- evidence: the decay or growth in a run, and the sensitivities --------------------------


@dataclass(frozen=True)
class HoldResponse:
    """Noise-free response of the held grasp to a small tilt (:func:`hold_response`).

    Attributes
    ----------
    time_s : (T,) array
        Time since the perturbation, s, at the servo rate (500 Hz for the paper's hand).
    deviation_deg : (T, N) array
        Peg orientation minus its equilibrium value, degrees, one column per gain.
    gains : (N,) array
        Rotational stiffness, N m/rad.
    growth_rate : (N,) array
        The monodromy matrix's prediction for each gain, 1/s (:func:`loop_growth`).
    """

    time_s: np.ndarray
    deviation_deg: np.ndarray
    gains: np.ndarray
    growth_rate: np.ndarray


def hold_response(
    scheme: str,
    rate: float,
    gains: ArrayLike,
    *,
    tilt_deg: float = 1e-3,
    duration: float = 4.0,
    model: SimulationModel | None = None,
    scan: ScanTiming = SCAN,
) -> HoldResponse:
    """Tilt the peg of the noise-free held equilibrium by ``tilt_deg`` and simulate on.

    The equilibrium at each gain is the one :func:`loop_growth` finds; the tilt is small
    enough that the loop stays linear (the contacts keep sticking), so the deviation grows or
    decays at the rate of the slowest mode, which :func:`envelope_growth_rate` measures
    independently of the monodromy matrix. Scheme (c)'s estimate is tilted with the peg: a
    tilt of the peg alone would move it along its family of equilibria (a new offset of the
    rolling model, :data:`NEUTRAL_MODES`), which neither grows nor decays.

    Parameters
    ----------
    scheme : str
        A name of :data:`SCHEMES`.
    rate : float
        Tactile rate, Hz.
    gains : array_like
        Rotational stiffness, N m/rad.
    tilt_deg : float
        Initial tilt of the peg away from its equilibrium, degrees.
    duration : float
        Simulated time, s.
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    scan : ScanTiming
        When the tactile rows are read.

    Returns
    -------
    HoldResponse
    """
    model = current().simulation if model is None else model
    gains = _checked_gains(scheme, rate, gains)
    servo, warm_ticks = servo_rate(), warmup_ticks()
    with _session():
        res, _ = _sweep([(scheme, float(rate))], gains, model, scan)
        s0, c0 = _warm(scheme, rate, model, scan)
        lay = _layout(scheme, c0, 0, warm_ticks, rate)
        n = gains.size
        s, c = s0.take(np.zeros(n, int)), c0.take(np.zeros(n, int))
        _write(s, c, lay, np.arange(n), np.array([o[5] for o in res[0]]).T)
        base = s.theta.copy()
        s.theta -= np.radians(tilt_deg)  # clockwise, as the interface counts
        if SENSING[scheme] is Sensing.MODEL:  # tilt its estimate too: not along the family
            s_est = np.radians(tilt_deg)
            c.rolled -= s_est
            c.theta_est -= s_est
        m = hold_model(model)
        trials = make_trials(scheme, k_theta=gains, tactile_rate=rate, noise=False, model=m)
        ticks = round(duration * servo)
        trace = np.empty((ticks, n))
        _run(s, c, trials, m, warm_ticks, ticks, trace=trace)
        trace -= base
    return HoldResponse(
        np.arange(1, ticks + 1) / servo,
        clockwise_deg(trace),
        gains,
        np.array([o[1] for o in res[0]]),
    )


def envelope_growth_rate(
    time_s: ArrayLike,
    deviation: ArrayLike,
    *,
    window: float = 0.1,
    start: float = 0.1,
    saturation: float = np.inf,
) -> np.ndarray:
    """Exponential growth rate of a signal's envelope, 1/s (> 0 grows, < 0 decays).

    The envelope is the largest ``|deviation|`` in consecutive windows; the rate is the
    least-squares slope of its logarithm against the window centres, over the windows from
    ``start`` up to the first whose envelope exceeds ``saturation`` (where a growing
    oscillation would leave the linear range).

    Parameters
    ----------
    time_s : (T,) array_like
        Time, s.
    deviation : (T,) or (T, N) array_like
        The signal, any unit.
    window : float
        Window length, s (longer than the oscillation's period).
    start : float
        Time the fit starts, s (after the faster modes have died out).
    saturation : float
        Envelope above which the fit stops, in the unit of ``deviation``.

    Returns
    -------
    numpy.ndarray
        One rate per column.
    """
    t = np.asarray(time_s, dtype=float)
    x = np.asarray(deviation, dtype=float).reshape(t.size, -1)
    edges = np.arange(start, t[-1] + 1e-12, window)
    rates = []
    for col in x.T:
        centres, env = [], []
        for lo, hi in itertools.pairwise(edges):
            sel = (t >= lo) & (t < hi)
            peak = float(np.abs(col[sel]).max())
            if peak > saturation:
                break
            centres.append((lo + hi) / 2)
            env.append(peak)
        if len(env) < 2:
            raise ValueError("fewer than two windows below the saturation: shorten the window")
        rates.append(np.polyfit(centres, np.log(env), 1)[0])
    return np.array(rates)


@dataclass(frozen=True)
class Sensitivity:
    """Stiffness limits as one model parameter varies (:func:`stick_spring_sensitivity`,
    :func:`scan_sensitivity`).

    Attributes
    ----------
    parameter : str
        The parameter varied.
    values : (V,) array
        Its values.
    limits : tuple of StiffnessLimits
        :func:`max_stable_stiffness` at each value.
    """

    parameter: str
    values: np.ndarray
    limits: tuple

    @property
    def k_max(self) -> np.ndarray:
        """``(V, S, R)``: lower bracket ends, N m/rad."""
        return np.array([lim.k_max for lim in self.limits])

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(V, S, R)``: frequency of the mode that goes unstable, Hz."""
        return np.array([lim.frequency_hz for lim in self.limits])


STICK_SPRING_VALUES = (1.0e4, 2.0e4, 4.0e4)
"""Tangential stick-spring stiffnesses of :func:`stick_spring_sensitivity`, N/m: half, the
model's and twice (stiffer still, the 500 Hz servo loop itself goes unstable at every gain:
at 8e4 N/m the held grasp oscillates at the servo's Nyquist rate)."""


def stick_spring_sensitivity(
    values: ArrayLike = STICK_SPRING_VALUES,
    schemes: tuple[str, ...] = ("tactile_interpolated",),
    rates: ArrayLike = (25.0, 200.0),
    *,
    model: SimulationModel | None = None,
) -> Sensitivity:
    """Stiffness limits against the tangential stick-spring stiffness (Sec. 5.2 evidence).

    Scheme (b) re-anchors its estimate to each delivered frame. The frame sees the true
    orientation, including the peg's rotation on the compliant stick springs that the
    width-free kinematic model cannot see, one frame late; the faster the frames, the more of
    that compliant mode enters the loop with the delay. If that is why (b)'s limit falls with
    the rate, a stiffer stick spring raises the 200 Hz limit towards the 25 Hz one.

    Parameters
    ----------
    values : array_like
        ``tangential_stiffness``, N/m.
    schemes : tuple of str
        Schemes.
    rates : array_like
        Tactile rates, Hz.
    model : SimulationModel, optional
        The model whose ``tangential_stiffness`` is varied (default: the setup in force
        (:func:`tactstiff.setup.current`)).

    Returns
    -------
    Sensitivity
    """
    model = current().simulation if model is None else model
    values = np.atleast_1d(np.asarray(values, dtype=float))
    limits = tuple(
        max_stable_stiffness(schemes, rates, model=replace(model, tangential_stiffness=float(v)))
        for v in values
    )
    return Sensitivity("tangential_stiffness", values, limits)


SCAN_FRACTIONS = (0.0, 0.5, 1.0)
"""Scan fractions of :func:`scan_sensitivity`: the snapshot, half the frame, the whole frame."""


def scan_sensitivity(
    fractions: ArrayLike = SCAN_FRACTIONS,
    schemes: tuple[str, ...] = ("tactile_filtered", "tactile_interpolated"),
    rates: ArrayLike = (25.0, 200.0),
    *,
    model: SimulationModel | None = None,
) -> Sensitivity:
    """Stiffness limits against the assumed :attr:`~.sensing.ScanTiming.scan_fraction`.

    Parameters
    ----------
    fractions : array_like
        Fractions of the frame period the row scan occupies, in [0, 1].
    schemes : tuple of str
        Schemes.
    rates : array_like
        Tactile rates, Hz.
    model : SimulationModel, optional
        The model (default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    Sensitivity
    """
    model = current().simulation if model is None else model
    fractions = np.atleast_1d(np.asarray(fractions, dtype=float))
    limits = tuple(
        max_stable_stiffness(schemes, rates, model=model, scan=ScanTiming(float(f)))
        for f in fractions
    )
    return Sensitivity("scan_fraction", fractions, limits)


# --- noise-driven precision ------------------------------------------------------------------


@dataclass(frozen=True)
class Jitter:
    """Orientation jitter driven by the tactile read-out noise at fixed stable gains (Sec. 5.2).

    Each trial starts at the noise-free held equilibrium of its scheme, rate and gain, runs
    :data:`JITTER_SETTLE_S` with the noise on, then records the peg's true orientation over
    :data:`JITTER_WINDOW_S`. Scheme (c) draws its rolling model's offset from the first noisy
    frame (then reads no more), so its noise is a static offset, not jitter.

    Attributes
    ----------
    schemes : tuple of str
        ``S`` schemes.
    rates : (R,) array
        Tactile rates, Hz.
    gains : (G,) array
        Rotational stiffness, N m/rad.
    seeds : (S, R, G, n) int array
        Each trial's seed (:func:`noise_seed`: scheme, rate and replicate, the same at every
        gain).
    rms_deg : (S, R, G, n) array
        Per trial: RMS of the orientation about its own mean over the window, degrees.
    offset_deg : (S, R, G, n) array
        Per trial: mean orientation error (actual minus desired) over the window, degrees.
    """

    schemes: tuple
    rates: np.ndarray
    gains: np.ndarray
    seeds: np.ndarray
    rms_deg: np.ndarray
    offset_deg: np.ndarray

    def mean_interval(self, level: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean RMS jitter over the replicates and its ``level`` Student-t interval, degrees.

        Parameters
        ----------
        level : float
            Confidence level of the two-sided interval.

        Returns
        -------
        mean, low, high : (S, R, G) arrays
        """
        return t_interval(self.rms_deg, level)

    def offset_interval(self, level: float = 0.95) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Mean static offset over the replicates and its ``level`` Student-t interval, deg.

        Parameters
        ----------
        level : float
            Confidence level.

        Returns
        -------
        mean, low, high : (S, R, G) arrays
        """
        return t_interval(self.offset_deg, level)


def jitter(
    schemes: tuple[str, ...] = SCHEMES,
    rates: ArrayLike = RATES_HZ,
    gains: ArrayLike | None = None,
    replicates: int = JITTER_SEEDS,
    *,
    first_replicate: int = 0,
    model: SimulationModel | None = None,
    scan: ScanTiming = SCAN,
) -> Jitter:
    """RMS orientation jitter from the tactile read-out noise, per scheme, rate and gain.

    Every (scheme, rate, gain, replicate) is one trial of one batch, seeded from its
    identity (:func:`noise_seed`); the same replicate has the same noise at every gain
    (common random numbers), so a change with the gain is not a re-draw.

    Parameters
    ----------
    schemes : tuple of str
        Scheme names.
    rates : array_like
        Tactile rates, Hz.
    gains : array_like, optional
        Rotational stiffness, N m/rad; each must be stable for every scheme and rate
        (default: :func:`jitter_gains`, those of the setup in force
        (:func:`tactstiff.setup.current`)).
    replicates : int
        Noise seeds per (scheme, rate, gain).
    first_replicate : int
        Index of the first replicate (the replicates are ``first_replicate`` onwards).
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    scan : ScanTiming
        When the tactile rows are read.

    Returns
    -------
    Jitter
    """
    gains = jitter_gains() if gains is None else gains
    model = current().simulation if model is None else model
    schemes = tuple(one_of("scheme", s, SCHEMES) for s in schemes)
    rates = np.atleast_1d(np.asarray(rates, dtype=float))
    gains = np.atleast_1d(np.asarray(gains, dtype=float))
    for r in rates:
        _check_rate(r)
    combos = [(s, float(r), float(g)) for s in schemes for r in rates for g in gains]
    with _session():
        _warm_up([c[:2] for c in combos], model, scan)
        guesses = [_warm_vector(s, r, model, scan) for s, r, _ in combos]
        eq = _growth(combos, guesses, model, scan)
        if not all(o[0] < 1.0 for o in eq):
            bad = [c for c, o in zip(combos, eq, strict=True) if not o[0] < 1.0]
            raise ValueError(f"the jitter gains must be stable; unstable: {bad}")
        return _noisy_hold(
            schemes, rates, gains, replicates, first_replicate, combos, eq, model, scan
        )


def _noisy_hold(schemes, rates, gains, n, first, combos, eq, model, scan) -> Jitter:
    """The noisy runs of :func:`jitter` from the noise-free equilibria ``eq``."""
    m = hold_model(model)
    servo, warm_ticks = servo_rate(), warmup_ticks()
    states, ctrls, names, k, r, seeds = [], [], [], [], [], []
    for (scheme, rate, gain), o in zip(combos, eq, strict=True):
        s0, c0 = _warm(scheme, rate, model, scan)
        s, c = s0.take(np.zeros(n, int)), c0.take(np.zeros(n, int))
        _write(s, c, _layout(scheme, c0, 0, warm_ticks, rate), np.arange(n), o[5][:, None])
        if SENSING[scheme] is Sensing.MODEL:  # its offset comes from the next, noisy frame
            c.model_ready[:] = False
            c.have_frame[:] = False
            c.pipeline_frame[:] = -1
        states.append(s)
        ctrls.append(c)
        names += [scheme] * n
        k += [gain] * n
        r += [rate] * n
        seeds += [noise_seed(scheme, rate, first + q) for q in range(n)]
    s, c = _concat_states(states), _concat_controllers(ctrls)
    trials = make_trials(names, k_theta=k, tactile_rate=r, noise=True, seed=seeds, model=m)
    gens = [np.random.default_rng(int(q)) for q in seeds]
    settle = round(JITTER_SETTLE_S * servo)
    window = round(JITTER_WINDOW_S * servo)
    trace = np.empty((settle + window, trials.n))
    failed = _run(s, c, trials, m, warm_ticks, settle + window, gens=gens, trace=trace)
    record = trace[settle:]
    if (failed <= settle + window).any():
        raise ValueError("a noisy hold left the valid range: lower the jitter gains")
    deg = clockwise_deg(record)  # desired orientation: vertical (hold_model)
    shape = (len(schemes), rates.size, gains.size, n)
    return Jitter(
        schemes,
        rates,
        gains,
        np.array(seeds, dtype=np.int64).reshape(shape),
        deg.std(axis=0).reshape(shape),
        deg.mean(axis=0).reshape(shape),
    )


@per_setup
def paper_jitter(model: SimulationModel | None = None) -> Jitter:
    """:func:`jitter` for the paper's three schemes at :data:`RATES_HZ` and
    :func:`jitter_gains`, :data:`JITTER_SEEDS` seeds each (Sec. 5.2; cached per setup;
    about 1 s).

    Parameters
    ----------
    model : SimulationModel, optional
        The model before :func:`hold_model` (default: the setup in force
        (:func:`tactstiff.setup.current`)).

    Returns
    -------
    Jitter
    """
    model = current().simulation if model is None else model
    return jitter(model=model)


# --- one-axis sampled-data analysis ----------------------------------------------------------


def axis_parameters(model: SimulationModel | None = None) -> tuple[float, float]:
    """Effective inertia (kg m^2) and damping (N m s/rad) of the rolling axis.

    Rolling without slip turns the peg at ``omega`` while each tip moves ``d/2 omega`` across
    the grasp, so the fingers add ``2 m_f (d/2)^2`` to the peg's inertia and their drive
    damping adds ``2 b_f (d/2)^2`` to the commanded rotational damping.

    Parameters
    ----------
    model : SimulationModel, optional
        Peg, finger and controller parameters (default: the setup in force
        (:func:`tactstiff.setup.current`)).

    Returns
    -------
    inertia : float
        kg m^2.
    damping : float
        N m s/rad.
    """
    model = current().simulation if model is None else model
    arm = (model.handle_width / 2) ** 2
    inertia = model.peg_inertia + 2 * model.finger_mass * arm
    damping = model.b_theta + 2 * model.finger_damping * arm
    return inertia, damping


def _hyperperiod_ticks(rate: float, servo_rate: float) -> int:
    r, s = round(rate * 1000), round(servo_rate * 1000)
    return s // gcd(r, s)


MAX_HYPERPERIOD_TICKS = 2000
"""Longest hyperperiod of the tactile and servo schedules :func:`spectral_radius` builds, servo
ticks (4 s)."""

MAX_LATENCY_FRAMES = 16
"""Most frames of tactile latency :func:`spectral_radius` accepts (one state per frame)."""

_RESCALE = 1e100
"""Entry of the monodromy product above which :func:`spectral_radius` rescales it (only far
beyond the stability limit; the radius then carries the scale)."""


def spectral_radius(
    k_theta: float,
    scheme: str,
    rate: float,
    *,
    model: SimulationModel | None = None,
    latency_frames: int | None = None,
    scan: ScanTiming = SNAPSHOT,
) -> float:
    """Largest characteristic-root magnitude of the one-axis loop over one hyperperiod.

    State ``[theta, omega, filter, held, theta at the last tick, pipeline...]``. Each 500 Hz
    tick: a frame due at this tick delivers the oldest pipeline sample to ``held``; the frame
    whose time stamp (:meth:`~.sensing.ScanTiming.reference_offset`: the frame's start for the
    snapshot, the mean row time for a spread scan) fell since the last tick is sampled,
    interpolated linearly between the two ticks; the one-pole filter steps towards ``held``;
    the torque ``-K est - B omega`` is held over the tick (ZOH) on ``I theta'' = tau``.
    ``est`` is the filter output for scheme (a) and ``theta`` itself for (b) and (c): with
    rigid rolling and no compliance the interpolating models are exact, so in this model (b)
    equals (c).

    Parameters
    ----------
    k_theta : float
        Rotational stiffness, N m/rad, in :data:`~.physics.K_THETA_RANGE`.
    scheme : str
        A name of :data:`~.sensing.SENSING`; every scheme but (a) feeds ``theta`` back.
    rate : float
        Tactile scan rate, Hz, in (0, servo rate]; its hyperperiod with the servo (the rate
        taken to 1 mHz) must be at most :data:`MAX_HYPERPERIOD_TICKS` ticks.
    model : SimulationModel, optional
        Axis parameters (:func:`axis_parameters`) and tactile latency (default: the setup in
        force (:func:`tactstiff.setup.current`)).
    latency_frames : int, optional
        Frame periods from the frame's start to its delivery, 0 to
        :data:`MAX_LATENCY_FRAMES` (default ``model.tactile_latency_frames``).
    scan : ScanTiming
        When the frame samples the axis (default :data:`~.sensing.SNAPSHOT`: at its start).

    Returns
    -------
    float

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range; or ``k_theta`` when the gain is so far beyond the
        stability limit that the growth over the hyperperiod exceeds the float range.
    """
    model = current().simulation if model is None else model
    k, scheme, rate, n = _axis_arguments(k_theta, scheme, rate, model, latency_frames, scan)
    radius = _radius(k, scheme, rate, model, n, scan)
    if not np.isfinite(radius):
        raise ValueError(
            f"k_theta = {k:g} N m/rad at rate {rate:g} Hz is so far beyond the stability "
            "limit that the loop's growth over the hyperperiod exceeds the float range"
        )
    return radius


def _axis_arguments(k_theta, scheme, rate, model, latency_frames, scan) -> tuple:
    """The checked arguments of :func:`spectral_radius`: gain, scheme, rate, latency."""
    scheme = choice("scheme", scheme, tuple(SENSING))
    check_model("model", model)
    if not isinstance(scan, ScanTiming):
        raise TypeError(f"scan must be a ScanTiming (got {describe(scan)})")
    k = float(in_closed_interval("k_theta", scalar("k_theta", k_theta), *K_THETA_RANGE))
    rate = _axis_rate("rate", rate)
    if latency_frames is None:
        n = model.tactile_latency_frames
    else:
        n = whole("latency_frames", latency_frames, 0, MAX_LATENCY_FRAMES)
    if n < 1 and scan.scan_fraction > 0:
        raise ValueError("latency_frames: a spread scan needs at least one frame of latency")
    return k, scheme, rate, n


def _axis_rate(name: str, rate: object) -> float:
    """A tactile rate in (0, servo] whose hyperperiod with the servo is short enough."""
    r = scalar(name, rate)
    servo = servo_rate()
    if not 0 < r <= servo:
        raise ValueError(f"{name} must lie in (0, {servo:g}] Hz (the servo rate) (got {r:g})")
    ticks = _hyperperiod_ticks(r, servo) if round(r * 1000) else None
    if ticks is None or ticks > MAX_HYPERPERIOD_TICKS:
        period = "no" if ticks is None else f"a hyperperiod of {ticks} servo ticks,"
        raise ValueError(
            f"{name} {r:g} Hz has {period} hyperperiod with the {servo:g} Hz servo "
            f"(at most {MAX_HYPERPERIOD_TICKS} ticks); use a rate like 25, 100, 200 or 250 Hz"
        )
    return r


def _radius(
    k_theta: float, scheme: str, rate: float, model: SimulationModel, n: int, scan: ScanTiming
) -> float:
    """:func:`spectral_radius` of checked arguments; infinite when it exceeds the float range."""
    filtered = SENSING[scheme] is Sensing.TACTILE_FILTERED
    inertia, damping = axis_parameters(model)
    setup = current()
    servo = setup.hand.servo_rate
    T = 1 / servo
    alpha = filter_gain(servo)
    TH, OM, F, H, PR, PIPE = 0, 1, 2, 3, 4, 5  # ..., theta at the last tick, oldest sample
    size = PIPE + n
    ticks = _hyperperiod_ticks(rate, servo)
    ref = scan.reference_offset(setup.tactile_array.rows)
    eye = np.eye(size)
    M = np.eye(size)
    log_scale = 0.0  # M is the product over the ticks divided by exp(log_scale)
    for j in range(ticks):
        A = np.eye(size)
        if frame_due(j, rate, servo) and n:
            S = np.eye(size)
            S[H] = eye[PIPE]  # oldest sample delivered
            for q in range(PIPE, size - 1):
                S[q] = eye[q + 1]
            A = S @ A
        k = np.floor(j * T * rate - ref + 1e-9)
        tau_s = (k + ref) / rate  # time stamp of the latest frame
        if tau_s > (j - 1) * T + 1e-12:
            w = min(max((tau_s - (j - 1) * T) / T, 0.0), 1.0)
            S = np.eye(size)
            sample = (1 - w) * eye[PR] + w * eye[TH]
            S[H if n == 0 else size - 1] = sample
            A = S @ A
        Fm = np.eye(size)
        Fm[F, F], Fm[F, H] = 1 - alpha, alpha
        A = Fm @ A
        est = np.zeros(size)
        est[F if filtered else TH] = 1.0
        tau = -k_theta * est
        tau[OM] -= damping
        P = np.eye(size)
        P[PR] = eye[TH]
        P[TH] += T * eye[OM] + T**2 / (2 * inertia) * tau
        P[OM] += T / inertia * tau
        M = P @ A @ M
        peak = float(np.max(np.abs(M)))
        if peak > _RESCALE:
            M /= peak
            log_scale += np.log(peak)
    radius = float(np.max(np.abs(np.linalg.eigvals(M))))
    if log_scale == 0.0 or radius == 0.0:
        return radius
    log_radius = np.log(radius) + log_scale
    return float(np.exp(log_radius)) if log_radius < np.log(np.finfo(float).max) else np.inf


def sampled_data_limit(
    scheme: str,
    rate: float,
    *,
    model: SimulationModel | None = None,
    k_range: tuple[float, float] = (1e-4, 1e3),
    scan: ScanTiming = SNAPSHOT,
) -> float:
    """Largest stiffness with all characteristic roots inside the unit circle (Sec. 5.2).

    Bisection on a geometric scale over ``k_range`` of :func:`spectral_radius` (to a relative
    1e-6).

    Parameters
    ----------
    scheme : str
        A name of :data:`~.sensing.SENSING`.
    rate : float
        Tactile scan rate, Hz, as in :func:`spectral_radius`.
    model : SimulationModel, optional
        Axis parameters and tactile latency (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    k_range : (float, float)
        Search bracket ``(low, high)``, N m/rad, ``low < high`` inside
        :data:`~.physics.K_THETA_RANGE`; ``low`` must be stable.
    scan : ScanTiming
        When the frame samples the axis (:func:`spectral_radius`).

    Returns
    -------
    float
        N m/rad (``high`` if the whole bracket is stable).

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range, a reversed or degenerate ``k_range``, or a
        ``k_range`` whose lower end is already unstable.
    """
    model = current().simulation if model is None else model
    lo, hi = _gain_bracket("k_range", k_range)
    _, scheme, rate, n = _axis_arguments(lo, scheme, rate, model, None, scan)

    def stable(k: float) -> bool:
        return _radius(k, scheme, rate, model, n, scan) < 1

    if stable(hi):
        return float(hi)
    if not stable(lo):
        raise ValueError(
            f"k_range starts at {lo:g} N m/rad, already unstable for {scheme} at {rate:g} Hz: "
            "lower its first entry"
        )
    while hi / lo > 1 + 1e-6:
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return float(lo)


def _gain_bracket(name: str, k_range: object, bounds=K_THETA_RANGE) -> tuple[float, float]:
    """``(low, high)`` gains, N m/rad, ``bounds[0] <= low < high <= bounds[1]``."""
    want = f"{name} must be (low, high) with {bounds[0]:g} <= low < high <= {bounds[1]:g} N m/rad"
    if isinstance(k_range, (str, bytes, dict, set)):
        raise ValueError(f"{want} (got {describe(k_range)})")
    arr = as_real(name, k_range)
    if arr.shape != (2,):
        raise ValueError(f"{want} (got shape {arr.shape})")
    lo, hi = float(arr[0]), float(arr[1])
    if not bounds[0] <= lo < hi <= bounds[1]:
        raise ValueError(f"{want} (got ({lo:g}, {hi:g}))")
    return lo, hi


def damper_dominated_bound(
    damping: ArrayLike, frame_period: ArrayLike, delay_frames: ArrayLike = 1
) -> np.ndarray:
    """Closed-form stiffness limit of a damper-dominated axis with delayed samples (Sec. 5.2).

    ``K_max ~ (2 b / T) sin(pi / (2 (2 n + 1)))`` for ``b theta' = -K theta(t - n T)``
    sampled with a hold of period ``T`` and ``n`` frames of delay (inertia negligible).

    Parameters
    ----------
    damping : array_like
        Damping ``b``, N m s/rad, in (0, :data:`MAX_DAMPING`].
    frame_period : array_like
        Frame period ``T``, s: finite and at least one servo period (a tactile rate up to
        the servo rate).
    delay_frames : array_like
        Frames of delay ``n``, integers 0 to :data:`MAX_DELAY_FRAMES`.

    Returns
    -------
    numpy.ndarray
        N m/rad; the three arguments broadcast together.

    Raises
    ------
    ValueError
        Naming the argument out of range, or two whose shapes do not broadcast.
    """
    b = positive("damping", damping)
    if (b > MAX_DAMPING).any():
        raise ValueError(f"damping must lie in (0, {MAX_DAMPING:g}] N m s/rad")
    period = as_real("frame_period", frame_period)
    servo = servo_rate()
    short = period < 1 / servo
    if short.any():
        got = period[short].flat[0] if period.ndim else float(period)
        raise ValueError(
            f"frame_period must be at least one servo period, {1 / servo:g} s (got {got:g})"
        )
    n = in_closed_interval("delay_frames", delay_frames, 0, MAX_DELAY_FRAMES)
    if (n != np.round(n)).any():
        raise ValueError("delay_frames must be whole frames (integers)")
    broadcast(damping=b, frame_period=period, delay_frames=n)
    return 2 * b / period * np.sin(np.pi / (2 * (2 * n + 1)))


MAX_DAMPING = 1e6
"""Largest damping :func:`damper_dominated_bound` accepts, N m s/rad (the axis has 0.005)."""

MAX_DELAY_FRAMES = 1000
"""Most frames of delay :func:`damper_dominated_bound` accepts."""
