"""Floquet stability analysis of the held grasp (Sec. 5.2): the growth of perturbations of the
noise-free sampled-data loop, linearised from the full simulated model.

:func:`loop_growth` perturbs each state component of the held equilibrium
(:func:`.hold.layout`), simulates one period of the tactile and servo schedules noise-free
(all perturbations in one batch), builds the monodromy matrix by central differences and takes
its spectral radius, with the equilibrium's neutral directions removed
(:data:`~.hold.NEUTRAL_MODES`). The equilibrium at each gain is refined by Newton iterations
on the period map (:func:`growth`), continued from gain to gain (:func:`predict`,
:func:`sweep`). :func:`check_analysable_rate` refuses a rate the analysis cannot use.

The evidence from a run: :func:`hold_response` tilts the equilibrium and simulates on, and
:func:`envelope_growth_rate` measures the growth or decay of the response, independently of
the monodromy matrix.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..params import SimulationModel
from ..setup import current
from ..validation import one_of
from .hold import (
    NEUTRAL_MODES,
    SCHEMES,
    WARMUP_GAIN,
    concat_controllers,
    concat_states,
    hold_model,
    layout,
    period_ticks,
    read_state,
    run_ticks,
    servo_rate,
    session,
    warm,
    warm_up,
    warm_vector,
    warmup_ticks,
    write_state,
)
from .physics import clockwise_deg, scalar
from .sensing import SCAN, SENSING, ScanTiming, Sensing
from .trials import make_trials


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


def _evaluate(items: list, model: SimulationModel, scan: ScanTiming, jacobian: bool) -> list:
    """Period map (and, with ``jacobian``, its central-difference Jacobian) of each item
    ``(scheme, rate, gain, x)``, all in one noise-free batch; each item is read after its own
    period (:func:`period_ticks`)."""
    m = hold_model(model)
    warm_ticks, servo = warmup_ticks(), servo_rate()
    idx, blocks, states, ctrls = [], [], [], []
    for q, (scheme, rate, _, x) in enumerate(items):
        s0, c0 = warm(scheme, rate, model, scan)
        lay = layout(scheme, c0, 0, warm_ticks, rate)
        steps = np.array([_step(e) for e in lay])
        cols = 2 * len(lay) + 1 if jacobian else 1
        xs = np.repeat(np.asarray(x, dtype=float)[:, None], cols, axis=1)
        if jacobian:
            xs[np.arange(len(lay)), 1 + 2 * np.arange(len(lay))] += steps
            xs[np.arange(len(lay)), 2 + 2 * np.arange(len(lay))] -= steps
        s, c = s0.take(np.zeros(cols, int)), c0.take(np.zeros(cols, int))
        write_state(s, c, lay, np.arange(cols), xs)
        blocks.append((q, lay, steps, len(idx), cols, period_ticks(rate)))
        idx += [q] * cols
        states.append(s)
        ctrls.append(c)
    out: list = [None] * len(items)
    if not items:
        return out
    s, c = concat_states(states), concat_controllers(ctrls)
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
            x_end = read_state(s, c, end, np.arange(first, first + cols))
            jac = (x_end[:, 1::2] - x_end[:, 2::2]) / (2 * steps) if jacobian else None
            out[q] = (lay, steps, x_end[:, 0], jac, ticks)

    periods = tuple(sorted({b[5] for b in blocks}))
    failed = run_ticks(s, c, trials, m, warm_ticks, periods[-1], read, stops=periods)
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


def growth(items: list, guesses: list, model: SimulationModel, scan: ScanTiming) -> list[tuple]:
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


def predict(k_theta: float, known: list) -> np.ndarray:
    """Initial guess of the equilibrium at the rotational stiffness ``k_theta``, N m/rad, from
    the equilibria ``(gain, x)`` found: linear in ``1 / gain`` (the estimate's offset is a
    torque over the stiffness) through the two nearest (extrapolating at most 1.5 intervals),
    or the nearest alone."""
    latest = dict(known)  # one equilibrium per gain, the last found
    near = sorted(latest.items(), key=lambda gx: abs(np.log(gx[0] / k_theta)))[:2]
    if len(near) < 2 or near[0][0] == k_theta:
        return near[0][1]
    (g1, x1), (g2, x2) = near
    w = np.clip((1 / k_theta - 1 / g1) / (1 / g2 - 1 / g1), -1.5, 2.5)
    return x1 + w * (x2 - x1)


def sweep(pairs: list, k_theta: np.ndarray, model, scan) -> tuple:
    """:func:`growth` of every pair at every rotational stiffness of ``k_theta``, N m/rad. The
    two lowest gains run first, one after the other (the first from the warm-up); every other
    gain then starts from the equilibrium predicted linearly in ``1 / gain`` from those two
    (:func:`predict`), all in one batch."""
    order = np.argsort(k_theta)
    warm_up(pairs, model, scan)
    known = [[(WARMUP_GAIN, warm_vector(s, r, model, scan))] for s, r in pairs]
    res: list = [[None] * k_theta.size for _ in pairs]
    levels = [[j] for j in order[:2]] + ([list(order[2:])] if k_theta.size > 2 else [])
    for level in levels:
        items, guesses, where = [], [], []
        for i in range(len(pairs)):
            for j in level:
                items.append((*pairs[i], float(k_theta[j])))
                guesses.append(predict(float(k_theta[j]), known[i]))
                where.append((i, j))
        out = growth(items, guesses, model, scan)
        for (i, j), o in zip(where, out, strict=True):
            res[i][j] = o
            if o[4] <= EQUILIBRIUM_TOLERANCE:
                known[i].append((float(k_theta[j]), o[5]))
    return res, known


def _checked_gains(scheme: str, rate: float, gains: ArrayLike) -> np.ndarray:
    """Check one (scheme, rate) pair of the held-grasp analysis; the gains as a 1-d array."""
    one_of("scheme", scheme, SCHEMES)
    check_rate(rate)
    return np.atleast_1d(np.asarray(gains, dtype=float))


def loop_growth(
    scheme: str,
    rate: float,
    k_theta: ArrayLike,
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
    k_theta : array_like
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
    gains = _checked_gains(scheme, rate, k_theta)
    with session():
        res, _ = sweep([(scheme, float(rate))], gains, model, scan)
    cols = np.array([o[:5] for o in res[0]]).T
    return LoopGrowth(scheme, float(rate), gains, *cols)


def check_analysable_rate(rate: float) -> None:
    """Refuse a tactile rate, Hz, that the Floquet analysis cannot use (``ValueError``): not in
    (0, servo rate] Hz, below 1 mHz, or with a period that does not divide
    :func:`warmup_ticks`."""
    check_rate(rate)


def check_rate(rate: float, name: str = "rate") -> None:
    """:func:`check_analysable_rate`, naming the argument ``name`` in the message."""
    r = scalar(name, rate)
    servo = servo_rate()
    if not 0 < r <= servo:
        raise ValueError(f"{name} must lie in (0, {servo:g}] Hz (the servo rate) (got {r:g})")
    where = "" if name == "rate" else f" (in {name})"
    if not round(r * 1000):
        raise ValueError(f"rate {r:g} Hz{where} is below 1 mHz, the schedules' resolution")
    ticks = period_ticks(r)
    warm_ticks = warmup_ticks()
    if warm_ticks % ticks:
        raise ValueError(
            f"rate {r:g} Hz{where} repeats with the {servo:g} Hz servo every {ticks} ticks, "
            f"which does not divide the {warm_ticks}-tick warm-up; use e.g. 25, 50, 100, "
            "200 Hz"
        )


# --- evidence: the decay or growth in a run --------------------------------------------------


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
    k_theta: ArrayLike,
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
    k_theta : array_like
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
    gains = _checked_gains(scheme, rate, k_theta)
    servo, warm_ticks = servo_rate(), warmup_ticks()
    with session():
        res, _ = sweep([(scheme, float(rate))], gains, model, scan)
        s0, c0 = warm(scheme, rate, model, scan)
        lay = layout(scheme, c0, 0, warm_ticks, rate)
        n = gains.size
        s, c = s0.take(np.zeros(n, int)), c0.take(np.zeros(n, int))
        write_state(s, c, lay, np.arange(n), np.array([o[5] for o in res[0]]).T)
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
        run_ticks(s, c, trials, m, warm_ticks, ticks, trace=trace)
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
