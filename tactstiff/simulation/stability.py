"""How slow tactile updates limit the object stiffness (Sec. 5.2), by simulation and analysis.

The paper used tactile data three ways: (a) the filtered 25 Hz centroid fed directly to the
controller, (b) 25 Hz samples with a small-displacement rolling model interpolating between
them, and (c) a pure model-based scheme (rolling kinematics from joint angles). It reports
(a) < (b) < (c) for the highest usable stiffness. Here:

* :func:`max_stable_stiffness` finds, by batched simulation and bisection on the gain, the
  largest rotational stiffness each scheme holds stable at each tactile rate;
* :func:`sampled_data_limit` finds the same limit for a one-axis sampled-data model (ZOH at
  the servo rate, frame scan and delay, one-pole filter) from the discrete-time
  characteristic roots, and :func:`damper_dominated_bound` gives the closed-form bound for a
  damper-dominated axis.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache
from math import gcd

import numpy as np
from numpy.typing import ArrayLike

from ..params import HAND, SIMULATION, SimulationModel
from ..validation import one_of
from .scenario import Run, grasped_state, make_trials, simulate
from .sensing import SENSING, TACTILE_SCHEMES, Sensing, filter_gain, frame_due

SCHEMES = tuple(scheme.name.lower() for scheme in TACTILE_SCHEMES)
"""Names of the paper's three ways of using tactile data (Sec. 5.2), in its order (a), (b),
(c): ``("tactile_filtered", "tactile_interpolated", "model")``."""

STEP_DEG = 2.0
"""Initial tilt of the stiffness study's step response, degrees (:func:`step_response`)."""


# --- simulation ---------------------------------------------------------------------------


def hold_model(model: SimulationModel = SIMULATION) -> SimulationModel:
    """The model for the stiffness study: grasp held (no lift), desired orientation vertical,
    full grasp force from the start.

    Parameters
    ----------
    model : SimulationModel
        The model to modify.

    Returns
    -------
    SimulationModel
    """
    return replace(model, settle_time=1e6, hold_grasp_orientation=False, grasp_rise_time=1e-3)


def step_response(
    schemes: str | ArrayLike,
    rates: ArrayLike,
    gains: ArrayLike,
    *,
    step_deg: float = STEP_DEG,
    duration: float = 2.5,
    noise: bool = True,
    seed: int = 0,
    model: SimulationModel = SIMULATION,
    progress: bool = False,
) -> Run:
    """Release a peg held ``step_deg`` off vertical and let each controller roll it upright.

    Parameters
    ----------
    schemes : str or array_like
        Sensing scheme names (:data:`~.sensing.SENSING`) or values.
    rates : array_like
        Tactile scan rates, Hz.
    gains : array_like
        Rotational stiffness, N m/rad. ``schemes``, ``rates`` and ``gains`` broadcast to one
        trial axis.
    step_deg : float
        Initial tilt, degrees.
    duration : float
        Simulated time, s.
    noise : bool
        Whether the tactile frames carry the sensor's read-out noise; trial ``i`` is seeded
        ``seed + i``, so the result is reproducible.
    seed : int
        Seed of the first trial.
    model : SimulationModel
        The model before :func:`hold_model`.
    progress : bool
        Show a progress bar.

    Returns
    -------
    Run
    """
    m = hold_model(model)
    shape = np.broadcast(np.asarray(schemes, dtype=object), rates, gains).shape
    seeds = seed + np.arange(int(np.prod(shape))).reshape(shape)
    trials = make_trials(
        schemes, k_theta=gains, tactile_rate=rates, noise=noise, seed=seeds, model=m
    )
    state = grasped_state(trials, step_deg, m)
    return simulate(trials, duration=duration, model=m, state=state, progress=progress)


def is_stable(
    run: Run,
    step_deg: float = STEP_DEG,
    *,
    window: float = 0.4,
    fraction: float = 0.25,
    overshoot: float = 2.5,
) -> np.ndarray:
    """Stability criterion for :func:`step_response`.

    Stable when the run did not diverge, the orientation error never exceeded
    ``overshoot`` times the step, over the last ``window`` seconds it varies by less than
    ``fraction`` of the step (peak to peak: a steady offset left by friction is not
    instability), and both tips still touch the peg.

    Parameters
    ----------
    run : Run
        From :func:`step_response`.
    step_deg : float
        The step the run started from, degrees.
    window : float
        Final window, s.
    fraction : float
        Largest peak-to-peak error over the window, as a fraction of the step.
    overshoot : float
        Largest error, as a multiple of the step.

    Returns
    -------
    numpy.ndarray of bool
        One per trial.
    """
    error = run.actual_deg - run.desired_deg
    late = run.time_s >= run.time_s[-1] - window
    with np.errstate(invalid="ignore"):
        bounded = np.nanmax(np.abs(error), axis=0) <= overshoot * step_deg
        settled = np.ptp(error[late], axis=0) < fraction * step_deg
        holding = run.grasp_force_n[late].min(axis=0) > 0
    return np.isinf(run.diverged_s) & bounded & settled & holding


@dataclass(frozen=True)
class StiffnessLimits:
    """Largest stable rotational stiffness per scheme and tactile rate (N m/rad).

    Attributes
    ----------
    schemes : tuple of str
        Scheme names (:data:`SCHEMES`).
    rates : (R,) array
        Tactile rates, Hz.
    k_max : (S, R) array
        ``k_max[i, j]``: the largest stable gain for ``schemes[i]`` at ``rates[j]``.
    bracket : (S, R) array
        The unstable gain above each limit (the bisection's upper end).
    """

    schemes: tuple
    rates: np.ndarray
    k_max: np.ndarray
    bracket: np.ndarray


def max_stable_stiffness(
    schemes: tuple[str, ...] = SCHEMES,
    rates: ArrayLike = (25.0, 100.0, 200.0),
    *,
    k_range: tuple[float, float] = (0.01, 30.0),
    grid: int = 8,
    rounds: int = 3,
    noise: bool = True,
    model: SimulationModel = SIMULATION,
    progress: bool = False,
) -> StiffnessLimits:
    """Bisect (on a geometric grid, all configurations in one batch) for the stability limit.

    Each round runs ``grid`` gains for every (scheme, rate) pair in one batched simulation
    (:func:`step_response`, criterion :func:`is_stable`) and narrows each bracket to the
    interval between the last stable and first unstable gain.

    Parameters
    ----------
    schemes : tuple of str
        Scheme names.
    rates : array_like
        Tactile rates, Hz.
    k_range : (float, float)
        Initial bracket, N m/rad.
    grid : int
        Gains per bracket and round.
    rounds : int
        Bisection rounds.
    noise : bool
        Noisy tactile frames (seeded per round).
    model : SimulationModel
        The model before :func:`hold_model`.
    progress : bool
        Print the round.

    Returns
    -------
    StiffnessLimits
    """
    schemes = tuple(schemes)
    rates = np.asarray(rates, dtype=float)
    lo = np.full((len(schemes), rates.size), float(k_range[0]))
    hi = np.full_like(lo, float(k_range[1]))
    s_idx, r_idx = np.meshgrid(np.arange(len(schemes)), np.arange(rates.size), indexing="ij")
    for k in range(rounds):
        if progress:
            print(f"stiffness limits: round {k + 1}/{rounds}", flush=True)
        frac = np.linspace(0.0, 1.0, grid)
        gains = np.exp(np.log(lo)[..., None] + (np.log(hi) - np.log(lo))[..., None] * frac)
        names = np.array(schemes, dtype=object)[s_idx][..., None].repeat(grid, axis=-1)
        trial_rates = np.broadcast_to(rates[r_idx][..., None], gains.shape).ravel()
        run = step_response(
            names.ravel(), trial_rates, gains.ravel(), noise=noise, seed=100 * k, model=model
        )
        stable = is_stable(run).reshape(gains.shape)
        # largest gain below which every grid gain is stable
        first_bad = np.where(stable.all(axis=-1), grid, np.argmin(stable, axis=-1))
        last_good = np.take_along_axis(gains, np.maximum(first_bad - 1, 0)[..., None], -1)[..., 0]
        bad = np.take_along_axis(gains, np.minimum(first_bad, grid - 1)[..., None], -1)[..., 0]
        lo, hi = np.where(first_bad > 0, last_good, lo / 4), np.where(first_bad < grid, bad, hi * 4)
    return StiffnessLimits(schemes, rates, lo, hi)


@cache
def paper_stiffness_limits(model: SimulationModel = SIMULATION) -> StiffnessLimits:
    """:func:`max_stable_stiffness` for the paper's three schemes at 25, 100 and 200 Hz
    (Sec. 5.2; cached: about 20 s).

    Parameters
    ----------
    model : SimulationModel
        The model before :func:`hold_model`.

    Returns
    -------
    StiffnessLimits
    """
    return max_stable_stiffness(model=model)


# --- one-axis sampled-data analysis ----------------------------------------------------------


def axis_parameters(model: SimulationModel = SIMULATION) -> tuple[float, float]:
    """Effective inertia (kg m^2) and damping (N m s/rad) of the rolling axis.

    Rolling without slip turns the peg at ``omega`` while each tip moves ``d/2 omega`` across
    the grasp, so the fingers add ``2 m_f (d/2)^2`` to the peg's inertia and their drive
    damping adds ``2 b_f (d/2)^2`` to the commanded rotational damping.

    Parameters
    ----------
    model : SimulationModel
        Peg, finger and controller parameters.

    Returns
    -------
    inertia : float
        kg m^2.
    damping : float
        N m s/rad.
    """
    arm = (model.handle_width / 2) ** 2
    inertia = model.peg_inertia + 2 * model.finger_mass * arm
    damping = model.b_theta + 2 * model.finger_damping * arm
    return inertia, damping


def _hyperperiod_ticks(rate: float, servo_rate: float) -> int:
    r, s = round(rate * 1000), round(servo_rate * 1000)
    return s // gcd(r, s)


def spectral_radius(
    k_theta: float,
    scheme: str,
    rate: float,
    *,
    model: SimulationModel = SIMULATION,
    latency_frames: int | None = None,
) -> float:
    """Largest characteristic-root magnitude of the one-axis loop over one hyperperiod.

    State ``[theta, omega, filter, held, pipeline...]``. Each 500 Hz tick: a frame due at this
    tick delivers the oldest pipeline sample (scanned ``latency`` frames ago) to ``held`` and
    scans ``theta``; the one-pole filter steps towards ``held``; the torque
    ``-K est - B omega`` is held over the tick (ZOH) on ``I theta'' = tau``. ``est`` is the
    filter output for scheme (a) and ``theta`` itself for (b) and (c): with rigid rolling the
    interpolating model is exact, so in this model (b) equals (c).

    Parameters
    ----------
    k_theta : float
        Rotational stiffness, N m/rad.
    scheme : str
        A name of :data:`~.sensing.SENSING`; every scheme but (a) feeds ``theta`` back.
    rate : float
        Tactile scan rate, Hz (its hyperperiod with the servo must be at most 2000 ticks).
    model : SimulationModel
        Axis parameters (:func:`axis_parameters`) and tactile latency.
    latency_frames : int, optional
        Frames of delay (default ``model.tactile_latency_frames``).

    Returns
    -------
    float
    """
    filtered = SENSING[one_of("scheme", scheme, SENSING)] is Sensing.TACTILE_FILTERED
    inertia, damping = axis_parameters(model)
    n = model.tactile_latency_frames if latency_frames is None else int(latency_frames)
    T = 1 / HAND.servo_rate
    alpha = filter_gain(HAND.servo_rate)
    TH, OM, F, H, PIPE = 0, 1, 2, 3, 4  # theta, omega, filter, held, oldest pipeline sample
    size = PIPE + n
    ticks = _hyperperiod_ticks(rate, HAND.servo_rate)
    if ticks > 2000:
        raise ValueError(
            f"rate {rate:g} Hz has a hyperperiod of {ticks} servo ticks with the "
            f"{HAND.servo_rate:g} Hz servo; use a rate like 25, 100, 200 or 250 Hz"
        )
    M = np.eye(size)
    for j in range(ticks):
        A = np.eye(size)
        if frame_due(j, rate, HAND.servo_rate):
            S = np.zeros((size, size))
            S[TH, TH] = S[OM, OM] = S[F, F] = 1
            if n:
                S[H, PIPE] = 1  # oldest scanned sample delivered
                for q in range(PIPE, size - 1):
                    S[q, q + 1] = 1
                S[size - 1, TH] = 1  # scan now
            else:
                S[H, TH] = 1
            A = S @ A
        Fm = np.eye(size)
        Fm[F, F], Fm[F, H] = 1 - alpha, alpha
        A = Fm @ A
        est = np.zeros(size)
        est[F if filtered else TH] = 1.0
        tau = -k_theta * est
        tau[OM] -= damping
        P = np.eye(size)
        P[TH] += T * np.eye(size)[OM] + T**2 / (2 * inertia) * tau
        P[OM] += T / inertia * tau
        M = P @ A @ M
    return float(np.max(np.abs(np.linalg.eigvals(M))))


def sampled_data_limit(
    scheme: str,
    rate: float,
    *,
    model: SimulationModel = SIMULATION,
    k_range: tuple[float, float] = (1e-4, 1e3),
) -> float:
    """Largest stiffness with all characteristic roots inside the unit circle (Sec. 5.2).

    Bisection on a geometric scale over ``k_range`` of :func:`spectral_radius`.

    Parameters
    ----------
    scheme : str
        A name of :data:`~.sensing.SENSING`.
    rate : float
        Tactile scan rate, Hz.
    model : SimulationModel
        Axis parameters and tactile latency.
    k_range : (float, float)
        Search bracket, N m/rad.

    Returns
    -------
    float
        N m/rad.
    """
    lo, hi = k_range
    if spectral_radius(hi, scheme, rate, model=model) < 1:
        return float(hi)
    for _ in range(60):
        mid = np.sqrt(lo * hi)
        lo, hi = (mid, hi) if spectral_radius(mid, scheme, rate, model=model) < 1 else (lo, mid)
    return float(lo)


def damper_dominated_bound(
    damping: ArrayLike, frame_period: ArrayLike, delay_frames: ArrayLike = 1
) -> np.ndarray:
    """Closed-form stiffness limit of a damper-dominated axis with delayed samples (Sec. 5.2).

    ``K_max ~ (2 b / T) sin(pi / (2 (2 n + 1)))`` for ``b theta' = -K theta(t - n T)``
    sampled with a hold of period ``T`` and ``n`` frames of delay (inertia negligible).

    Parameters
    ----------
    damping : array_like
        Damping ``b``, N m s/rad.
    frame_period : array_like
        Frame period ``T``, s.
    delay_frames : array_like
        Frames of delay ``n``.

    Returns
    -------
    numpy.ndarray
        N m/rad.
    """
    n = np.asarray(delay_frames, dtype=float)
    return 2 * np.asarray(damping) / np.asarray(frame_period) * np.sin(np.pi / (2 * (2 * n + 1)))
