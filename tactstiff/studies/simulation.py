"""Sec. 5.1 studies: Figures 5 and 6 (grasp-lift-rotate, without and with touch).

* :func:`grasp_no_tactile` (Figure 5) and :func:`grasp_tactile` (Figure 6) take trials of
  :func:`tactstiff.simulation.paper_runs` (pass the same run to both): Figure 5 the
  noise-free no-tactile grasp at two gains, with its kinematic error, the controller's
  deflection against the closed form and the friction-cone margin; Figure 6 the first of the
  seeded tactile replicates, with the spread and the end error over all of them.

The stiffness-vs-rate study is :mod:`tactstiff.studies.stability`; the hold error before the
insertion, :func:`tactstiff.studies.insertion.hold_errors`.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from types import SimpleNamespace
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import validation as v
from ..params import PAPER, SimulationModel
from ..setup import current

if TYPE_CHECKING:
    from ..plots.style import Figure
    from ..simulation import GraspSummary, Run

# --- Figures 5 and 6 ---

FIG5_TRIAL = 0
"""Trial of :func:`tactstiff.simulation.paper_runs` drawn in Figure 5 (no tactile sensing)."""
FIG5_4X_TRIAL = 1
"""The same grasp with four times the rotational stiffness (Figure 5's dotted lines)."""
FIG6_TRIAL = 2
"""Trial drawn in Figure 6: replicate 0 of tactile scheme (a) at 25 Hz."""
TABLE_DECIMATION = 5
"""The Figure 5/6 tables keep every 5th servo sample (500 Hz -> 100 Hz)."""
BUDGET_DECIMATION = 5
"""Rows of the Figure 5 table the budget's former window statistic read (every 5th sample)."""


@dataclass(frozen=True)
class GraspTrial:
    """One simulated grasp-lift-rotate trial at the 500 Hz servo rate (Sec. 5.1).

    Orientations in degrees from vertical, positive clockwise (the peg leaning towards
    finger 2); shapes ``(T,)`` unless stated.

    Attributes
    ----------
    time_s : numpy.ndarray
        Time, s.
    desired_deg, calculated_deg, actual_deg : numpy.ndarray
        Desired orientation, the controller's estimate (eq 6) and the true peg orientation.
    grasp_force_n : numpy.ndarray
        Mean of the two tip normal forces, N.
    contact_point_m : numpy.ndarray
        ``(T, 2, 2)``: true contact point on each tip (finger, xy), m, hand frame.
    cone_use : numpy.ndarray
        ``(T,)``: friction-cone use ``|f_t| / (mu f_n)`` of the more loaded contact (1: it
        slides; :func:`tactstiff.simulation.friction_margin`).
    events : mapping of str to (float, float)
        The paper's numbered events: label -> (time s, actual orientation deg) of the marker.
    summary : tactstiff.simulation.GraspSummary
        The Sec. 5.1 numbers of the trial (:func:`tactstiff.simulation.summarize`).
    min_friction_margin : float
        Smallest friction-cone margin from the end of the lift to the end (> 0: the
        carried peg's contacts stick throughout the rotation and hold).
    phase_s : mapping of str to float
        Times of the phases (grasp, lift start and end, rotation start and end, end), s.
    parameters : dict
        The simulation model, the batch's trials and the summary numbers (the JSON sidecar).
    """

    decimate: ClassVar[int] = TABLE_DECIMATION

    time_s: np.ndarray
    desired_deg: np.ndarray
    calculated_deg: np.ndarray
    actual_deg: np.ndarray
    grasp_force_n: np.ndarray
    contact_point_m: np.ndarray
    cone_use: np.ndarray
    events: Mapping[str, tuple[float, float]]
    summary: GraspSummary
    min_friction_margin: float
    phase_s: Mapping[str, float]
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """The 100 Hz table (every :data:`TABLE_DECIMATION`-th sample); lengths in mm."""
        sl = slice(None, None, self.decimate)
        pts = self.contact_point_m[sl] * 1e3
        return {
            "time_s": self.time_s[sl],
            "desired_deg": self.desired_deg[sl],
            "calculated_deg": self.calculated_deg[sl],
            "actual_deg": self.actual_deg[sl],
            "grasp_force_n": self.grasp_force_n[sl],
            "cone_use": self.cone_use[sl],
            "contact1_x_mm": pts[:, 0, 0],
            "contact1_y_mm": pts[:, 0, 1],
            "contact2_x_mm": pts[:, 1, 0],
            "contact2_y_mm": pts[:, 1, 1],
        }


@dataclass(frozen=True)
class LiveGrasp(GraspTrial):
    """One grasp-lift-rotate trial of any scheme, gain, rate and noise seed (Sec. 5.1-5.2).

    The fields of :class:`GraspTrial`, and the settings that made it; drawn by
    :func:`tactstiff.plots.simulation.plot_grasp_trial`. Built by :func:`grasp_trial` (a few
    milliseconds of compiled simulation: the chapter 04 explorer reruns it live).
    """

    sensing: str = "tactile_filtered"
    k_theta: float = 0.0
    tactile_rate_hz: float = 25.0
    seed: int = 0
    final_hold: np.ndarray | None = None
    """``(T,)`` bool: the final hold (:func:`tactstiff.simulation.final_hold`)."""
    diverged_s: float = math.inf
    """When the trial went unstable (a gain beyond the scheme's limit), s; inf if never."""
    outcome: str = "held"
    """What happened to the peg (:mod:`tactstiff.simulation.outcomes`)."""
    outcome_detail: str = ""
    """One line saying what happened and when."""

    @property
    def hold_error_deg(self) -> tuple[float, float]:
        """Actual - desired over the final hold: its mean and RMS about the mean, degrees."""
        err = self.actual_deg[self.final_hold] - self.desired_deg[self.final_hold]
        if not np.isfinite(err).all():  # went unstable before the hold
            return math.nan, math.nan
        return float(np.mean(err)), float(np.std(err))

    def plot(self, ax=None, *, close: bool = False) -> Figure:
        """Draw the trial (:func:`tactstiff.plots.simulation.plot_grasp_trial`)."""
        from ..plots.simulation import plot_grasp_trial

        return plot_grasp_trial(self, ax, close=close)


@dataclass(frozen=True)
class GraspNoTactile(GraspTrial):
    """Figure 5: grasp-lift-rotate without tactile sensing (Sec. 5.1). Noise-free: without
    touch the controller reads only its joint encoders and force sensors, which carry no
    modelled noise.

    The fields of :class:`GraspTrial` for trial 0 of :func:`tactstiff.simulation.paper_runs`
    (the rolling model started at phi = 0), events (1) finger 1 tips the peg, (2) after
    lifting actual and calculated differ, (3) the error persists to the end; and the same
    grasp with four times the rotational stiffness, which leaves the error in place.

    Attributes
    ----------
    actual_deg_4x_gain : numpy.ndarray
        ``(T,)``: actual orientation with four times the rotational stiffness, deg.
    calculated_deg_4x_gain : numpy.ndarray
        ``(T,)``: its calculated orientation, deg.
    k_theta_4x_gain : float
        That stiffness, N m/rad.
    offset_closed_form_deg, offset_closed_form_deg_4x_gain : numpy.ndarray
        ``(T,)``: calculated - desired predicted in closed form from the simulated state
        (:func:`tactstiff.simulation.calculated_offset_deg`: ``E[tau, f_z]`` against the
        stiffness), NaN until the lift has ended (on the table the table's forces take part).
    summary_4x_gain : tactstiff.simulation.GraspSummary
        The Sec. 5.1 numbers of the 4x-gain trial.
    offset_leading_deg, offset_leading_deg_4x_gain : float
        The leading term ``2 r_f f_z sin e / k_theta`` after the lift, deg.
    min_friction_margin_4x_gain : float
        The 4x-gain trial's smallest margin while carried.
    lift_friction_margin : float
        Smallest margin during the lift (0: the contacts slid as the table handed the weight
        to them).
    budget_window_max_error_deg : float
        The largest ``|actual - calculated|`` over the last half of the 100 Hz table (the
        statistic the insertion budget used to take).
    final_hold_error_deg : float
        Mean actual - desired over the final hold (the peg's tilt off the slot axis).
    """

    stem: ClassVar[str] = "fig5_grasp_no_tactile"

    actual_deg_4x_gain: np.ndarray
    calculated_deg_4x_gain: np.ndarray
    k_theta_4x_gain: float
    offset_closed_form_deg: np.ndarray
    offset_closed_form_deg_4x_gain: np.ndarray
    summary_4x_gain: GraspSummary
    offset_leading_deg: float
    offset_leading_deg_4x_gain: float
    min_friction_margin_4x_gain: float
    lift_friction_margin: float
    budget_window_max_error_deg: float
    final_hold_error_deg: float

    @property
    def kinematic_error_deg(self) -> np.ndarray:
        """``(T,)``: actual - calculated, the error the controller cannot see, deg."""
        return self.actual_deg - self.calculated_deg

    @property
    def kinematic_error_deg_4x_gain(self) -> np.ndarray:
        """``(T,)``: the same at four times the rotational stiffness, deg."""
        return self.actual_deg_4x_gain - self.calculated_deg_4x_gain

    @property
    def offset_deg(self) -> np.ndarray:
        """``(T,)``: calculated - desired (simulated), deg."""
        return self.calculated_deg - self.desired_deg

    @property
    def offset_deg_4x_gain(self) -> np.ndarray:
        """``(T,)``: the same at four times the rotational stiffness, deg."""
        return self.calculated_deg_4x_gain - self.desired_deg

    @property
    def offset_ratio(self) -> tuple[float, float]:
        """Simulated / closed-form calculated offset after the lift, at 1x and 4x gain."""
        i = int(np.argmin(np.abs(self.time_s - self.phase_s["read_lifted"])))
        return (
            float(self.offset_deg[i] / self.offset_closed_form_deg[i]),
            float(self.offset_deg_4x_gain[i] / self.offset_closed_form_deg_4x_gain[i]),
        )

    def columns(self) -> dict[str, Sequence]:
        """The 100 Hz table of :class:`GraspTrial`, the 4x-gain trial and the closed form."""
        cols = super().columns()
        sl = slice(None, None, self.decimate)
        cols["actual_deg_4x_gain"] = self.actual_deg_4x_gain[sl]
        cols["calculated_deg_4x_gain"] = self.calculated_deg_4x_gain[sl]
        cols["kinematic_error_deg"] = self.kinematic_error_deg[sl]
        cols["offset_deg"] = self.offset_deg[sl]
        cols["offset_closed_form_deg"] = self.offset_closed_form_deg[sl]
        cols["offset_deg_4x_gain"] = self.offset_deg_4x_gain[sl]
        cols["offset_closed_form_deg_4x_gain"] = self.offset_closed_form_deg_4x_gain[sl]
        return cols

    def plot(self, ax=None) -> Figure:
        """Draw Figure 5 (:func:`tactstiff.plots.simulation.plot_grasp_no_tactile`)."""
        from ..plots.simulation import plot_grasp_no_tactile

        return plot_grasp_no_tactile(self, ax)


@dataclass(frozen=True)
class GraspTactile(GraspTrial):
    """Figure 6: the same task with tactile sensing (Sec. 5.1), over seeded replicates.

    The fields of :class:`GraspTrial` for replicate 0 of the 25 Hz tactile trials of
    :func:`tactstiff.simulation.paper_runs`: the filtered 25 Hz thresholded centroid
    (scheme a) gives the controller the contact locations, so it holds the sensed grasp
    orientation while the grasp force rises and then rolls the peg upright before the
    rotation. Events: (1,2) the peg is tipped, (3) the tilt is compensated. Every replicate
    draws its own sensor noise (:func:`tactstiff.simulation.trial_seed`).

    Attributes
    ----------
    k_theta : float
        Rotational stiffness of the tactile trials, N m/rad.
    error_mean_deg, error_low_deg, error_high_deg : numpy.ndarray
        ``(T,)``: mean, 2.5th and 97.5th percentile of actual - desired over the replicates.
    seeds : numpy.ndarray
        ``(R,)``: each replicate's seed.
    end_error_deg : numpy.ndarray
        ``(R,)``: each replicate's mean ``|actual - desired|`` over the final hold, deg.
    end_error_mean_deg : float
        Their mean, deg.
    end_error_ci_deg : (float, float)
        Its 95 % interval (:func:`tactstiff.simulation.mean_ci`).
    end_bias_deg : numpy.ndarray
        ``(R,)``: each replicate's signed mean actual - desired over the final hold, deg (the
        hold error's bias, :func:`tactstiff.simulation.hold_error`).
    end_bias_mean_deg : float
        Their mean, deg.
    end_bias_ci_deg : (float, float)
        Its 95 % interval.
    min_friction_margin_all : float
        Smallest carried-peg friction margin over all replicates.
    """

    stem: ClassVar[str] = "fig6_grasp_tactile"

    k_theta: float
    error_mean_deg: np.ndarray
    error_low_deg: np.ndarray
    error_high_deg: np.ndarray
    seeds: np.ndarray
    end_error_deg: np.ndarray
    end_error_mean_deg: float
    end_error_ci_deg: tuple[float, float]
    end_bias_deg: np.ndarray
    end_bias_mean_deg: float
    end_bias_ci_deg: tuple[float, float]
    min_friction_margin_all: float

    def columns(self) -> dict[str, Sequence]:
        """The 100 Hz table of :class:`GraspTrial` and the band over the replicates (the
        per-replicate end errors and seeds are in the JSON sidecar)."""
        cols = super().columns()
        sl = slice(None, None, self.decimate)
        cols["error_mean_deg"] = self.error_mean_deg[sl]
        cols["error_p2_5_deg"] = self.error_low_deg[sl]
        cols["error_p97_5_deg"] = self.error_high_deg[sl]
        return cols

    def plot(self, ax=None) -> Figure:
        """Draw Figure 6 (:func:`tactstiff.plots.simulation.plot_grasp_tactile`)."""
        from ..plots.simulation import plot_grasp_tactile

        return plot_grasp_tactile(self, ax)


def _simulation_parameters(run: Run, model: SimulationModel, trials) -> dict:
    from ..simulation.outcomes import trial_outcome

    tr = run.trials
    idx = np.atleast_1d(trials)
    outcomes = [trial_outcome(run, int(k), model) for k in idx]
    return {
        "outcome": [o.outcome for o in outcomes],
        "outcome_detail": [o.detail for o in outcomes],
        "model": asdict(model),
        "trials": idx.tolist(),
        "sensing": tr.sensing[idx].tolist(),
        "mu": tr.mu[idx].tolist(),
        "k_theta": tr.k_theta[idx].tolist(),
        "tactile_rate": tr.tactile_rate[idx].tolist(),
        "noise": tr.noise[idx].tolist(),
        "seed": tr.seed[idx].tolist(),
        "offset_m": tr.offset[idx].tolist(),
    }


def _phases(run: Run, k: int, model: SimulationModel) -> dict[str, float]:
    from ..simulation import phase_times
    from ..simulation.scenario import READ_BEFORE

    ph = phase_times(float(run.t_grasp_s[k]), model)
    return {
        "grasp": ph.grasp,
        "lift_start": ph.lift_start,
        "lift_end": ph.lift_end,
        "rotation_start": ph.rotation_start,
        "rotation_end": ph.rotation_end,
        "end": ph.end,
        "read_settled": ph.lift_start - READ_BEFORE,
        "read_lifted": ph.rotation_start - READ_BEFORE,
    }


def _events(run: Run, k: int, phase: Mapping[str, float], figure: int) -> dict:
    """Marker positions of the paper's numbered events in trial ``k`` (Figure 5 or 6)."""
    act = run.actual_deg[:, k]
    first = run.time_s[np.argmax(np.abs(act) > 0.5)]
    i = run.at
    t_tip = first + 0.2
    if figure == 5:
        t_lift, t_end = phase["lift_end"], phase["end"] - 0.25
        return {
            "(1)": (t_tip, act[i(t_tip)]),
            "(2)": (t_lift, act[i(t_lift)]),
            "(3)": (t_end, act[i(t_end)]),
        }
    t_comp = phase["lift_start"] + 0.5
    return {"(1,2)": (t_tip, act[i(t_tip)]), "(3)": (t_comp, act[i(t_comp)])}


def _trial_fields(run: Run, k: int, model: SimulationModel, figure: int, margin) -> dict:
    from .. import simulation

    phase = _phases(run, k, model)
    return dict(
        time_s=run.time_s,
        desired_deg=run.desired_deg[:, k],
        calculated_deg=run.calculated_deg[:, k],
        actual_deg=run.actual_deg[:, k],
        grasp_force_n=run.grasp_force_n[:, k],
        contact_point_m=run.contact_point_m[:, :, :, k],
        cone_use=1.0 - margin.margin[:, k],
        events=_events(run, k, phase, figure),
        summary=simulation.summarize(run, k, model),
        min_friction_margin=float(margin.min_margin[k]),
        phase_s=phase,
    )


def _closed_form_offset(run: Run, k: int, model: SimulationModel, lift_end: float) -> np.ndarray:
    """Calculated - desired from :func:`tactstiff.simulation.calculated_offset_deg` along
    trial ``k``, NaN before the end of the lift."""
    from .. import simulation

    carried = run.time_s >= lift_end
    rel = simulation.relative_tilt_deg(run)[carried, k]
    act, calc = run.actual_deg[carried, k], run.calculated_deg[carried, k]
    out = np.full(run.time_s.shape, np.nan)
    out[carried] = simulation.calculated_offset_deg(
        act,
        calc,
        run.trials.k_theta[k],
        run.contact_normal_n[carried, :, k].mean(axis=1),
        tip_line_deg=act - rel,
        model=model,
    )
    return out


def grasp_no_tactile(run: Run | None = None) -> GraspNoTactile:
    """Figure 5: peg orientation during grasp-lift-rotate without tactile sensing (Sec. 5.1).

    Besides the paper's traces: the kinematic error actual - calculated (at both gains), the
    controller's deflection calculated - desired beside its closed form
    (:func:`tactstiff.simulation.calculated_offset_deg`), and the friction-cone use of the
    more loaded contact (:func:`tactstiff.simulation.friction_margin`). Noise-free.

    Parameters
    ----------
    run : tactstiff.simulation.Run, optional
        The batch of :func:`tactstiff.simulation.paper_runs` (computed, cached, when None);
        trials 0 (no tactile) and 1 (four times the rotational stiffness) are used.

    Returns
    -------
    GraspNoTactile
    """
    from .. import simulation

    model = current().simulation
    run = simulation.paper_runs() if run is None else run
    k, k4 = FIG5_TRIAL, FIG5_4X_TRIAL
    margin = simulation.friction_margin(run, model=model)
    fields = _trial_fields(run, k, model, 5, margin)
    phase = fields["phase_s"]
    s, s4 = fields["summary"], simulation.summarize(run, k4, model)
    lifted = run.at(phase["read_lifted"])

    def leading(j):
        return float(
            simulation.calculated_offset_deg(
                run.actual_deg[lifted, j],
                run.calculated_deg[lifted, j],
                run.trials.k_theta[j],
                model=model,
                corrections=False,
            )
        )

    err = np.abs(
        run.actual_deg[::BUDGET_DECIMATION, k] - run.calculated_deg[::BUDGET_DECIMATION, k]
    )
    hold = simulation.final_hold(run, k, model)
    result = dict(
        **fields,
        actual_deg_4x_gain=run.actual_deg[:, k4],
        calculated_deg_4x_gain=run.calculated_deg[:, k4],
        k_theta_4x_gain=float(run.trials.k_theta[k4]),
        offset_closed_form_deg=_closed_form_offset(run, k, model, phase["lift_end"]),
        offset_closed_form_deg_4x_gain=_closed_form_offset(run, k4, model, phase["lift_end"]),
        summary_4x_gain=s4,
        offset_leading_deg=leading(k),
        offset_leading_deg_4x_gain=leading(k4),
        min_friction_margin_4x_gain=float(margin.min_margin[k4]),
        lift_friction_margin=float(margin.lift_min_margin[k]),
        budget_window_max_error_deg=float(np.max(err[err.size // 2 :])),
        final_hold_error_deg=float(np.mean((run.actual_deg - run.desired_deg)[hold, k])),
    )
    out = GraspNoTactile(**result, parameters={})
    params = _simulation_parameters(run, model, [k, k4])
    ratio, ratio4 = out.offset_ratio
    params["summary"] = {
        **{f"{n}": float(x) for n, x in asdict(s).items()},
        "summary_4x_gain": {n: float(x) for n, x in asdict(s4).items()},
        "offset_closed_form_deg": float(out.offset_closed_form_deg[lifted]),
        "offset_closed_form_deg_4x_gain": float(out.offset_closed_form_deg_4x_gain[lifted]),
        "offset_ratio_sim_to_closed_form": ratio,
        "offset_ratio_sim_to_closed_form_4x_gain": ratio4,
        "offset_leading_deg": out.offset_leading_deg,
        "offset_leading_deg_4x_gain": out.offset_leading_deg_4x_gain,
        "min_friction_margin": out.min_friction_margin,
        "min_friction_margin_4x_gain": out.min_friction_margin_4x_gain,
        "lift_friction_margin": out.lift_friction_margin,
        "budget_window_max_error_deg": out.budget_window_max_error_deg,
        "final_hold_error_deg": out.final_hold_error_deg,
        "noise": "none (no tactile sensing: no modelled sensor noise)",
    }
    return GraspNoTactile(**result, parameters=params)


def grasp_tactile(run: Run | None = None) -> GraspTactile:
    """Figure 6: grasp-lift-rotate with tactile sensing, scheme (a) at 25 Hz (Sec. 5.1).

    The traces of replicate 0 and, over all :data:`tactstiff.simulation.PAPER_REPLICATES`
    seeded replicates, the band of actual - desired and each replicate's end error (mean
    ``|actual - desired|`` over the final hold), with the mean and its 95 % interval.

    Parameters
    ----------
    run : tactstiff.simulation.Run, optional
        The batch of :func:`tactstiff.simulation.paper_runs` (computed, cached, when None);
        its 25 Hz tactile replicates are used.

    Returns
    -------
    GraspTactile
    """
    from .. import simulation

    model = current().simulation
    run = simulation.paper_runs() if run is None else run
    idx = simulation.paper_replicates(current().tactile_array.scan_rate)
    margin = simulation.friction_margin(run, model=model)
    fields = _trial_fields(run, FIG6_TRIAL, model, 6, margin)
    err = run.actual_deg[:, idx] - run.desired_deg[:, idx]
    hold = simulation.final_hold(run, None, model)[:, idx]
    end = np.array([np.mean(np.abs(err[hold[:, j], j])) for j in range(idx.size)])
    bias = np.array([np.mean(err[hold[:, j], j]) for j in range(idx.size)])
    mean, ci = simulation.mean_ci(end)
    bias_mean, bias_ci = simulation.mean_ci(bias)
    params = _simulation_parameters(run, model, idx)
    params["summary"] = {
        **{n: float(x) for n, x in asdict(fields["summary"]).items()},
        "end_error_mean_deg": mean,
        "end_error_ci_deg": list(ci),
        "end_error_deg": end.tolist(),
        "end_bias_mean_deg": bias_mean,
        "end_bias_ci_deg": list(bias_ci),
        "end_bias_deg": bias.tolist(),
        "replicates": int(idx.size),
        "min_friction_margin_all": float(np.nanmin(margin.min_margin[idx])),
    }
    return GraspTactile(
        **fields,
        parameters=params,
        k_theta=float(run.trials.k_theta[FIG6_TRIAL]),
        error_mean_deg=np.mean(err, axis=1),
        error_low_deg=np.percentile(err, 2.5, axis=1),
        error_high_deg=np.percentile(err, 97.5, axis=1),
        seeds=run.trials.seed[idx].copy(),
        end_error_deg=end,
        end_error_mean_deg=mean,
        end_error_ci_deg=ci,
        end_bias_deg=bias,
        end_bias_mean_deg=bias_mean,
        end_bias_ci_deg=bias_ci,
        min_friction_margin_all=float(np.nanmin(margin.min_margin[idx])),
    )


def grasp_trial(
    sensing: str = "tactile_filtered",
    k_theta: float | None = None,
    tactile_rate_hz: float = 25.0,
    seed: int = 0,
    initial_tilt_deg: float | None = None,
) -> LiveGrasp:
    """One Sec. 5.1 grasp-lift-rotate trial of any sensing scheme, gain, rate and seed.

    Parameters
    ----------
    sensing : str
        A scheme of :data:`tactstiff.simulation.SENSING` (``"none"``: Figure 5's rolling
        model; ``"tactile_filtered"``: Figure 6's scheme (a)).
    k_theta : float, optional
        Rotational stiffness, N m/rad, in [0.001, 10] (default: Figure 5's gain without touch,
        Figure 6's with it).
    tactile_rate_hz : float
        Tactile update rate, Hz, in [1, 500] (the paper's 25; ignored without touch).
    seed : int
        Read-out noise seed, 0 to 10**6 (ignored without touch: no sensor, no noise).
    initial_tilt_deg : float, optional
        Tilt the grasp closes at, degrees, in [0, 25] (default the paper's 14).

    Returns
    -------
    LiveGrasp
    """
    from .. import simulation

    model = current().simulation
    sensing = v.one_of("sensing", sensing, tuple(simulation.SENSING))
    tactile = simulation.SENSING[sensing].uses_tactile
    default_k = model.k_theta_tactile if tactile else model.k_theta
    k = default_k if k_theta is None else v.scalar_in("k_theta", k_theta, 1e-3, 10.0)
    rate = v.scalar_in("tactile_rate_hz", tactile_rate_hz, 1.0, 500.0)
    seed = v.integer("seed", seed, 0, 10**6)
    tilt = PAPER.initial_tilt_deg if initial_tilt_deg is None else initial_tilt_deg
    tilt = v.scalar_in("initial_tilt_deg", tilt, 0.0, 25.0)
    trials = simulation.make_trials(
        sensing,
        k_theta=k,
        tactile_rate=rate,
        noise=tactile,
        seed=seed,
        offset=simulation.offset_for_initial_tilt(tilt, model),
        model=model,
    )
    from ..simulation.outcomes import trial_outcome

    run = simulation.simulate(trials, model=model)
    diverged = float(run.diverged_s[0])
    if math.isfinite(diverged):  # an unstable gain: traces NaN from then on, no margin
        nan = np.full((run.time_s.size, 1), np.nan)
        margin = SimpleNamespace(margin=nan, min_margin=np.array([np.nan]))
    else:
        margin = simulation.friction_margin(run, model=model)
    fields = _trial_fields(run, 0, model, 6 if tactile else 5, margin)
    fields_outcome = trial_outcome(run, 0, model)
    return LiveGrasp(
        **fields,
        parameters=_simulation_parameters(run, model, 0),
        sensing=sensing,
        k_theta=float(k),
        tactile_rate_hz=float(rate),
        seed=seed,
        final_hold=simulation.final_hold(run, 0, model),
        diverged_s=diverged,
        outcome=fields_outcome.outcome,
        outcome_detail=fields_outcome.detail,
    )
