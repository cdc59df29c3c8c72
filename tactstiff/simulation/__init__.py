"""Planar grasp-lift-rotate simulation with and without tactile feedback (Sec. 5.1-5.2, Figs 5-6).

* :mod:`.physics`: peg, fingertips and table; compliant contacts with stick-slip friction;
  the compiled inner loop.
* :mod:`.sensing`: the sensing schemes (:class:`Sensing`) and the tactile frame schedule.
* :mod:`.controller`: object stiffness control (eq 7) at 500 Hz with the sensing schemes;
  the desired trajectory and its phases.
* :mod:`.scenario`: trials and their identity seeds, initial states, the batched run of
  Sec. 5.1 (Figures 5 and 6 with their seeded replicates), the hold error before the
  insertion, and the Sec. 2 squeeze.
* :mod:`.margins`: the friction-cone margin along a run and in closed form (with the
  peg's weight), and the calculated orientation's offset from the rigid-model coupling
  ``E[tau, f_z]`` against the rotational stiffness.
* :mod:`.stability`: the stiffness limits of Sec. 5.2, by simulation and analysis.

Everything runs on a leading trial axis: one call simulates ``N`` independent trials.
Orientation at the interface: degrees from vertical, positive clockwise (the peg leaning
towards finger 2).
"""

from .controller import FINAL_HOLD, Phases, desired_trajectory, phase_times, rolling_rate
from .margins import (
    FrictionMargin,
    calculated_offset_deg,
    cone_utilisation,
    friction_margin,
    max_rotation_amplitude_deg,
    relative_tilt_deg,
    relative_tilt_rate,
    usable_relative_tilt_deg,
)
from .physics import State, contact_wrench
from .scenario import (
    PAPER_RATES_HZ,
    PAPER_REPLICATES,
    PAPER_TRIALS,
    GraspSummary,
    HoldError,
    Run,
    SqueezeSensitivity,
    Trials,
    contact_points,
    default_mu,
    final_hold,
    grasped_state,
    hold_error,
    make_trials,
    mean_ci,
    offset_for_initial_tilt,
    paper_rates_hz,
    paper_replicates,
    paper_runs,
    scenario_duration,
    simulate,
    squeeze,
    squeeze_sensitivity,
    standing_state,
    summarize,
    tracking_error_deg,
    trial_seed,
)
from .sensing import PAPER_SENSOR, SENSING, TACTILE_SCHEMES, ArraySensor, Sensing, is_tactile
from .stability import (
    SCHEMES,
    StiffnessLimits,
    damper_dominated_bound,
    max_stable_stiffness,
    paper_stiffness_limits,
    sampled_data_limit,
    spectral_radius,
)

__all__ = [
    "FINAL_HOLD",
    "PAPER_RATES_HZ",
    "PAPER_REPLICATES",
    "PAPER_SENSOR",
    "PAPER_TRIALS",
    "SCHEMES",
    "SENSING",
    "TACTILE_SCHEMES",
    "ArraySensor",
    "FrictionMargin",
    "GraspSummary",
    "HoldError",
    "Phases",
    "Run",
    "Sensing",
    "SqueezeSensitivity",
    "State",
    "StiffnessLimits",
    "Trials",
    "calculated_offset_deg",
    "cone_utilisation",
    "contact_points",
    "contact_wrench",
    "damper_dominated_bound",
    "default_mu",
    "desired_trajectory",
    "final_hold",
    "friction_margin",
    "grasped_state",
    "hold_error",
    "is_tactile",
    "make_trials",
    "max_rotation_amplitude_deg",
    "max_stable_stiffness",
    "mean_ci",
    "offset_for_initial_tilt",
    "paper_rates_hz",
    "paper_replicates",
    "paper_runs",
    "paper_stiffness_limits",
    "phase_times",
    "relative_tilt_deg",
    "relative_tilt_rate",
    "rolling_rate",
    "sampled_data_limit",
    "scenario_duration",
    "simulate",
    "spectral_radius",
    "squeeze",
    "squeeze_sensitivity",
    "standing_state",
    "summarize",
    "tracking_error_deg",
    "trial_seed",
    "usable_relative_tilt_deg",
]
