"""Sec. 5.1-5.2 studies: Figures 5 and 6 (grasp-lift-rotate) and stiffness vs tactile rate.

* :func:`grasp_no_tactile` (Figure 5) and :func:`grasp_tactile` (Figure 6) take one trial of
  :func:`tactstiff.simulation.paper_runs` each (pass the same run to both);
* :func:`stiffness_vs_rate` (Sec. 5.2): the largest stable rotational stiffness against the
  tactile update rate, simulated and from the one-axis sampled-data model.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from ..params import SIMULATION, SimulationModel

if TYPE_CHECKING:
    from ..plots.style import Figure
    from ..simulation import GraspSummary, Run

# --- Figures 5 and 6 ---

FIG5_TRIAL = 0
"""Trial of :func:`tactstiff.simulation.paper_runs` drawn in Figure 5 (no tactile sensing)."""
FIG5_4X_TRIAL = 1
"""The same grasp with four times the rotational stiffness (Figure 5's dotted line)."""
FIG6_TRIAL = 2
"""Trial drawn in Figure 6 (tactile sensing, scheme a at 25 Hz)."""
TABLE_DECIMATION = 5
"""The Figure 5/6 tables keep every 5th servo sample (500 Hz -> 100 Hz)."""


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
    events : mapping of str to (float, float)
        The paper's numbered events: label -> (time s, actual orientation deg) of the marker.
    summary : tactstiff.simulation.GraspSummary
        The Sec. 5.1 numbers of the trial (:func:`tactstiff.simulation.summarize`).
    parameters : dict
        The simulation model and the batch's trials (the JSON sidecar).
    """

    decimate: ClassVar[int] = TABLE_DECIMATION

    time_s: np.ndarray
    desired_deg: np.ndarray
    calculated_deg: np.ndarray
    actual_deg: np.ndarray
    grasp_force_n: np.ndarray
    contact_point_m: np.ndarray
    events: Mapping[str, tuple[float, float]]
    summary: GraspSummary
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
            "contact1_x_mm": pts[:, 0, 0],
            "contact1_y_mm": pts[:, 0, 1],
            "contact2_x_mm": pts[:, 1, 0],
            "contact2_y_mm": pts[:, 1, 1],
        }


@dataclass(frozen=True)
class GraspNoTactile(GraspTrial):
    """Figure 5: grasp-lift-rotate without tactile sensing (Sec. 5.1).

    The fields of :class:`GraspTrial` for trial 0 of :func:`tactstiff.simulation.paper_runs`
    (the rolling model started at phi = 0), events (1) finger 1 tips the peg, (2) after
    lifting actual and calculated differ, (3) the error persists; and the same grasp with
    four times the rotational stiffness, which leaves the error in place.

    Attributes
    ----------
    actual_deg_4x_gain : numpy.ndarray
        ``(T,)``: actual orientation with four times the rotational stiffness, deg.
    k_theta_4x_gain : float
        That stiffness, N m/rad.
    """

    stem: ClassVar[str] = "fig5_grasp_no_tactile"

    actual_deg_4x_gain: np.ndarray
    k_theta_4x_gain: float

    def columns(self) -> dict[str, Sequence]:
        """The 100 Hz table of :class:`GraspTrial` and ``actual_deg_4x_gain``."""
        cols = super().columns()
        cols["actual_deg_4x_gain"] = self.actual_deg_4x_gain[:: self.decimate]
        return cols

    def plot(self, ax=None) -> Figure:
        """Draw Figure 5 (:func:`tactstiff.plots.simulation.plot_grasp_no_tactile`)."""
        from ..plots.simulation import plot_grasp_no_tactile

        return plot_grasp_no_tactile(self, ax)


@dataclass(frozen=True)
class GraspTactile(GraspTrial):
    """Figure 6: the same task with tactile sensing (Sec. 5.1).

    The fields of :class:`GraspTrial` for trial 2 of :func:`tactstiff.simulation.paper_runs`:
    the filtered 25 Hz thresholded centroid (scheme a) gives the controller the contact
    locations, so it holds the sensed grasp orientation while the grasp force rises and then
    rolls the peg upright before the rotation. Events: (1,2) the peg is tipped, (3) the tilt
    is compensated.

    Attributes
    ----------
    k_theta : float
        Rotational stiffness of the tactile trial, N m/rad.
    """

    stem: ClassVar[str] = "fig6_grasp_tactile"

    k_theta: float

    def plot(self, ax=None) -> Figure:
        """Draw Figure 6 (:func:`tactstiff.plots.simulation.plot_grasp_tactile`)."""
        from ..plots.simulation import plot_grasp_tactile

        return plot_grasp_tactile(self, ax)


def _simulation_parameters(run: Run, model: SimulationModel) -> dict:
    tr = run.trials
    return {
        "model": asdict(model),
        "sensing": tr.sensing.tolist(),
        "mu": tr.mu.tolist(),
        "k_theta": tr.k_theta.tolist(),
        "tactile_rate": tr.tactile_rate.tolist(),
        "seed": tr.seed.tolist(),
        "offset_m": tr.offset.tolist(),
    }


def _events(run: Run, k: int, model: SimulationModel, figure: int) -> dict:
    """Marker positions of the paper's numbered events in trial ``k`` (Figure 5 or 6)."""
    t0 = run.t_grasp_s[k]
    act = run.actual_deg[:, k]
    first = run.time_s[np.argmax(np.abs(act) > 0.5)]
    t_lift = t0 + model.settle_time + model.lift_time
    t_rot = t_lift + model.rotation_pause + model.rotation_time * 0.5
    i = run.at
    if figure == 5:
        return {
            "(1)": (first + 0.2, act[i(first + 0.2)]),
            "(2)": (t_lift, act[i(t_lift)]),
            "(3)": (t_rot, act[i(t_rot)]),
        }
    t_comp = t0 + model.settle_time + 0.5
    return {"(1,2)": (first + 0.2, act[i(first + 0.2)]), "(3)": (t_comp, act[i(t_comp)])}


def _trial_fields(run: Run, k: int, model: SimulationModel, figure: int) -> dict:
    from .. import simulation

    return dict(
        time_s=run.time_s,
        desired_deg=run.desired_deg[:, k],
        calculated_deg=run.calculated_deg[:, k],
        actual_deg=run.actual_deg[:, k],
        grasp_force_n=run.grasp_force_n[:, k],
        contact_point_m=run.contact_point_m[:, :, :, k],
        events=_events(run, k, model, figure),
        summary=simulation.summarize(run, k),
        parameters=_simulation_parameters(run, model),
    )


def grasp_no_tactile(run: Run | None = None) -> GraspNoTactile:
    """Figure 5: peg orientation during grasp-lift-rotate without tactile sensing (Sec. 5.1).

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

    run = simulation.paper_runs() if run is None else run
    return GraspNoTactile(
        **_trial_fields(run, FIG5_TRIAL, SIMULATION, 5),
        actual_deg_4x_gain=run.actual_deg[:, FIG5_4X_TRIAL],
        k_theta_4x_gain=float(run.trials.k_theta[FIG5_4X_TRIAL]),
    )


def grasp_tactile(run: Run | None = None) -> GraspTactile:
    """Figure 6: grasp-lift-rotate with tactile sensing, scheme (a) at 25 Hz (Sec. 5.1).

    Parameters
    ----------
    run : tactstiff.simulation.Run, optional
        The batch of :func:`tactstiff.simulation.paper_runs` (computed, cached, when None);
        trial 2 is used.

    Returns
    -------
    GraspTactile
    """
    from .. import simulation

    run = simulation.paper_runs() if run is None else run
    return GraspTactile(
        **_trial_fields(run, FIG6_TRIAL, SIMULATION, 6),
        k_theta=float(run.trials.k_theta[FIG6_TRIAL]),
    )


# --- stiffness vs tactile update rate (Sec. 5.2) ---

SCHEME_LABELS = {
    "tactile_filtered": "(a) filtered centroid",
    "tactile_interpolated": "(b) samples + rolling model",
    "model": "(c) rolling model only",
}
"""Legend label of each sensing scheme of :data:`tactstiff.simulation.SCHEMES`."""

CURVE_RATES_HZ = (10.0, 12.5, 20.0, 25.0, 50.0, 62.5, 100.0, 125.0, 200.0, 250.0)
"""Tactile rates (Hz) of the one-axis model's curves: divisors of the 500 Hz servo rate."""

STABILITY_CRITERION = (
    "2 deg step; stable if no divergence, |error| <= 5 deg, "
    "peak-to-peak error < 0.5 deg over the last 0.4 s of 2.5 s"
)
"""The stability test of :func:`tactstiff.simulation.max_stable_stiffness` (sidecar text)."""


@dataclass(frozen=True)
class StiffnessVsRate:
    """Sec. 5.2: largest stable rotational stiffness vs tactile update rate, per scheme.

    Attributes
    ----------
    schemes : tuple of str
        Sensing schemes, ``S`` of them (:data:`tactstiff.simulation.SCHEMES`).
    labels : tuple of str
        Legend label of each scheme (:data:`SCHEME_LABELS`).
    rates_hz : numpy.ndarray
        ``(R,)``: simulated tactile rates, Hz.
    k_max_sim : numpy.ndarray
        ``(S, R)``: largest stable stiffness from the batched simulation, N m/rad
        (:func:`tactstiff.simulation.paper_stiffness_limits`).
    k_unstable_sim : numpy.ndarray
        ``(S, R)``: the unstable gain above each limit (the bisection's upper end), N m/rad.
    k_max_sampled_data : numpy.ndarray
        ``(S, R)``: the one-axis sampled-data model's limit at the same points, N m/rad
        (:func:`tactstiff.simulation.sampled_data_limit`).
    curve_rates_hz : numpy.ndarray
        ``(C,)``: rates of the model curves, Hz (:data:`CURVE_RATES_HZ`).
    curve_sampled_data : numpy.ndarray
        ``(C,)``: the sampled-data limit of scheme (a) at ``curve_rates_hz``, N m/rad.
    damper_bound : numpy.ndarray
        ``(C,)``: the damper-dominated bound ``(2 b / T) sin(pi / 6)`` (one frame of delay) at
        ``curve_rates_hz``, N m/rad (:func:`tactstiff.simulation.damper_dominated_bound`).
    servo_limit : float
        Limit of schemes (b) and (c) in the one-axis model (the 500 Hz servo loop), N m/rad.
    inertia_kg_m2, damping_n_m_s : float
        Effective inertia and damping of the rolling axis
        (:func:`tactstiff.simulation.stability.axis_parameters`).
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec52_stiffness_vs_rate"

    schemes: tuple[str, ...]
    labels: tuple[str, ...]
    rates_hz: np.ndarray
    k_max_sim: np.ndarray
    k_unstable_sim: np.ndarray
    k_max_sampled_data: np.ndarray
    curve_rates_hz: np.ndarray
    curve_sampled_data: np.ndarray
    damper_bound: np.ndarray
    servo_limit: float
    inertia_kg_m2: float
    damping_n_m_s: float
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """One row per (scheme, simulated rate): the simulated and the model limits."""
        columns = {
            "scheme": [],
            "rate_hz": [],
            "k_max_sim": [],
            "k_unstable_sim": [],
            "k_max_sampled_data": [],
        }
        for i, scheme in enumerate(self.schemes):
            for j, rate in enumerate(self.rates_hz):
                columns["scheme"].append(scheme)
                columns["rate_hz"].append(rate)
                columns["k_max_sim"].append(self.k_max_sim[i, j])
                columns["k_unstable_sim"].append(self.k_unstable_sim[i, j])
                columns["k_max_sampled_data"].append(self.k_max_sampled_data[i, j])
        return columns

    def plot(self, ax=None) -> Figure:
        """Draw the figure (:func:`tactstiff.plots.simulation.plot_stiffness_vs_rate`)."""
        from ..plots.simulation import plot_stiffness_vs_rate

        return plot_stiffness_vs_rate(self, ax)


def stiffness_vs_rate() -> StiffnessVsRate:
    """Sec. 5.2: slow tactile updates limit the object stiffness.

    The simulated limits by bisection on the gain
    (:func:`tactstiff.simulation.paper_stiffness_limits`, cached; about 20 s), the one-axis
    sampled-data model's characteristic roots at the same points and along
    :data:`CURVE_RATES_HZ` for scheme (a) (:func:`tactstiff.simulation.sampled_data_limit`),
    the damper-dominated bound for scheme (a) and the servo-rate limit of schemes (b), (c).

    Returns
    -------
    StiffnessVsRate
    """
    from ..simulation import stability

    limits = stability.paper_stiffness_limits()
    curve_rates = np.array(CURVE_RATES_HZ)
    inertia, damping = stability.axis_parameters()
    analytic = np.array(
        [[stability.sampled_data_limit(s, r) for r in limits.rates] for s in limits.schemes]
    )
    curve_a = np.array([stability.sampled_data_limit("tactile_filtered", r) for r in curve_rates])
    return StiffnessVsRate(
        schemes=tuple(limits.schemes),
        labels=tuple(SCHEME_LABELS[s] for s in limits.schemes),
        rates_hz=limits.rates,
        k_max_sim=limits.k_max,
        k_unstable_sim=limits.bracket,
        k_max_sampled_data=analytic,
        curve_rates_hz=curve_rates,
        curve_sampled_data=curve_a,
        damper_bound=stability.damper_dominated_bound(damping, 1 / curve_rates),
        servo_limit=stability.sampled_data_limit("model", 25.0),
        inertia_kg_m2=inertia,
        damping_n_m_s=damping,
        parameters={
            "inertia_kg_m2": inertia,
            "damping_n_m_s": damping,
            "criterion": STABILITY_CRITERION,
        },
    )


# --- hold error before the insertion ---


def hold_errors(
    rates: Sequence[float] | None = None, model: SimulationModel = SIMULATION
) -> dict[float, float]:
    """Hold error of the tactile controller per scan rate, degrees RMS (Sec. 5.1-5.2).

    :func:`tactstiff.simulation.tracking_error_deg`: the orientation error the filtered
    centroid (scheme a) leaves while the hand holds the peg upright after the rotation, the
    error that remains when the peg approaches the slot.

    Parameters
    ----------
    rates : sequence of float, optional
        Tactile update rates, Hz (default the paper's 25 Hz and the improved sensor's 200 Hz).
    model : SimulationModel
        The simulated hand and peg.

    Returns
    -------
    dict of float to float
        Rate (Hz) -> hold error (deg).
    """
    from ..params import TACTILE_ARRAY
    from ..simulation import tracking_error_deg

    if rates is None:
        rates = (TACTILE_ARRAY.scan_rate, TACTILE_ARRAY.improved_scan_rate)
    return {float(r): tracking_error_deg(float(r), model) for r in rates}
