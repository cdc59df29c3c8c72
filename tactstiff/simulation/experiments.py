"""The paper's runs of Sec. 5.1-5.2: Figures 5 and 6, the hold error, the squeeze's tilt.

* :class:`GraspSummary`, :func:`summarize` and :func:`final_hold`: the Sec. 5.1 numbers of
  one trial of a run.
* :func:`paper_runs`: Figures 5 and 6 and the seeded tactile replicates in one batch
  (:data:`PAPER_TRIALS`, :func:`paper_rates_hz`, :func:`paper_replicates`).
* :class:`HoldError`, :func:`hold_error` and :func:`tracking_error_deg`: the tactile
  controller's error over the final hold before the insertion, its bias and jitter over
  seeded replicates, and the measured cause of the bias.
* :class:`SqueezeSensitivity` and :func:`squeeze_sensitivity`: the tilt the squeeze leaves
  on the table against the grasp-force rise time and the hand's Cartesian stiffness.

Above :mod:`.trials` and :mod:`.runs`; re-exported by :mod:`.scenario`.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from .. import validation as v
from ..params import TACTILE_ARRAY, SimulationModel
from ..setup import current, per_setup
from ..stats import mean_ci
from .controller import FINAL_HOLD, unchecked_phase_times
from .physics import check_model, describe, scalar, whole
from .runs import Run, check_run, simulate
from .sensing import ArraySensor, Sensing
from .trials import Trials, make_trials, trial_seed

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
