"""The one-axis sampled-data model of Sec. 5.2, the analytic comparison of the stiffness limits.

The rolling axis's effective inertia and damping (:func:`axis_parameters`), the largest
characteristic-root magnitude of its sampled-data loop over one hyperperiod of the tactile and
servo schedules (:func:`spectral_radius`), the stiffness at which it crosses 1
(:func:`sampled_data_limit`), and the closed-form limit of a damper-dominated axis with
delayed samples (:func:`damper_dominated_bound`).
"""

from __future__ import annotations

from math import gcd

import numpy as np
from numpy.typing import ArrayLike

from ..params import SimulationModel
from ..setup import current
from ..validation import as_real, broadcast, in_closed_interval, positive
from .hold import servo_rate
from .physics import K_THETA_RANGE, check_model, choice, describe, scalar, whole
from .sensing import SENSING, SNAPSHOT, ScanTiming, Sensing, filter_gain, frame_due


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
    lo, hi = gain_bracket("k_range", k_range)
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


def gain_bracket(name: str, k_range: object, bounds=K_THETA_RANGE) -> tuple[float, float]:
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
