"""Planar grasp-lift-rotate simulation with and without tactile feedback (Sec. 5.1-5.2, Figs 5-6).

* :mod:`.physics`: peg, fingertips and table; compliant contacts with stick-slip friction;
  the compiled inner loop.
* :mod:`.sensing`: the sensing schemes (:class:`Sensing`) and the tactile frame schedule.
* :mod:`.controller`: object stiffness control (eq 7) at 500 Hz with the sensing schemes;
  the desired trajectory and its phases.
* :mod:`.scenario`: trials, initial states, the batched run of Sec. 5.1 and the Sec. 2
  squeeze.
* :mod:`.stability`: the stiffness limits of Sec. 5.2, by simulation and analysis.

Everything runs on a leading trial axis: one call simulates ``N`` independent trials.
Orientation at the interface: degrees from vertical, positive clockwise (the peg leaning
towards finger 2).
"""

from .controller import FINAL_HOLD, Phases, desired_trajectory, phase_times, rolling_rate
from .physics import State, contact_wrench
from .scenario import (
    PAPER_TRIALS,
    GraspSummary,
    Run,
    Trials,
    contact_points,
    default_mu,
    grasped_state,
    make_trials,
    offset_for_initial_tilt,
    paper_runs,
    scenario_duration,
    simulate,
    squeeze,
    standing_state,
    summarize,
    tracking_error_deg,
)
from .sensing import SENSING, TACTILE_SCHEMES, Sensing, is_tactile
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
    "PAPER_TRIALS",
    "SCHEMES",
    "SENSING",
    "TACTILE_SCHEMES",
    "GraspSummary",
    "Phases",
    "Run",
    "Sensing",
    "State",
    "StiffnessLimits",
    "Trials",
    "contact_points",
    "contact_wrench",
    "damper_dominated_bound",
    "default_mu",
    "desired_trajectory",
    "grasped_state",
    "is_tactile",
    "make_trials",
    "max_stable_stiffness",
    "offset_for_initial_tilt",
    "paper_runs",
    "paper_stiffness_limits",
    "phase_times",
    "rolling_rate",
    "sampled_data_limit",
    "scenario_duration",
    "simulate",
    "spectral_radius",
    "squeeze",
    "standing_state",
    "summarize",
    "tracking_error_deg",
]
