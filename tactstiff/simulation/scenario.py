"""The Sec. 5.1 experiment: trials, initial states, and the batched grasp-lift-rotate run.

The names of the experiment, gathered from the modules that hold them:

* :mod:`.trials`: the per-trial settings (:class:`~.trials.Trials`,
  :func:`~.trials.make_trials`), their Sec. 5.1 defaults and their identity seeds
  (:func:`~.trials.trial_seed`).
* :mod:`.runs`: the initial states, the batched servo loop (:func:`~.runs.simulate`) and its
  traces (:class:`~.runs.Run`), and the Sec. 2 squeeze (:func:`~.runs.squeeze`).
* :mod:`.experiments`: the paper's runs (Figures 5 and 6 with their seeded replicates,
  :func:`~.experiments.paper_runs`), the per-trial summary, the hold error before the
  insertion (:func:`~.experiments.hold_error`) and the squeeze's sensitivity to the
  grasp-force rise time and ``k_xy``.
"""

from __future__ import annotations

from ..stats import mean_ci
from .experiments import (
    K_XY_N_PER_M,
    K_XY_RANGE,
    MAX_REPLICATES,
    MAX_SENSITIVITY_VALUES,
    PAPER_RATES_HZ,
    PAPER_REPLICATES,
    PAPER_TRIALS,
    READ_BEFORE,
    RISE_TIME_RANGE_S,
    RISE_TIMES_S,
    GraspSummary,
    HoldError,
    SqueezeSensitivity,
    final_hold,
    hold_error,
    paper_rates_hz,
    paper_replicates,
    paper_runs,
    squeeze_sensitivity,
    summarize,
    tracking_error_deg,
)
from .runs import (
    ENGINES,
    MAX_DURATION_S,
    MAX_HOLD_DAMPING,
    MAX_HOLD_STIFFNESS,
    MAX_SAMPLES,
    Run,
    check_run,
    contact_points,
    grasped_state,
    min_duration_s,
    scenario_duration,
    simulate,
    squeeze,
    standing_state,
)
from .trials import (
    MAX_TRIALS,
    Trials,
    check_trials,
    default_mu,
    make_trials,
    offset_for_initial_tilt,
    trial_seed,
)

__all__ = [
    "ENGINES",
    "K_XY_N_PER_M",
    "K_XY_RANGE",
    "MAX_DURATION_S",
    "MAX_HOLD_DAMPING",
    "MAX_HOLD_STIFFNESS",
    "MAX_REPLICATES",
    "MAX_SAMPLES",
    "MAX_SENSITIVITY_VALUES",
    "MAX_TRIALS",
    "PAPER_RATES_HZ",
    "PAPER_REPLICATES",
    "PAPER_TRIALS",
    "READ_BEFORE",
    "RISE_TIMES_S",
    "RISE_TIME_RANGE_S",
    "GraspSummary",
    "HoldError",
    "Run",
    "SqueezeSensitivity",
    "Trials",
    "check_run",
    "check_trials",
    "contact_points",
    "default_mu",
    "final_hold",
    "grasped_state",
    "hold_error",
    "make_trials",
    "mean_ci",
    "min_duration_s",
    "offset_for_initial_tilt",
    "paper_rates_hz",
    "paper_replicates",
    "paper_runs",
    "scenario_duration",
    "simulate",
    "squeeze",
    "squeeze_sensitivity",
    "standing_state",
    "summarize",
    "tracking_error_deg",
    "trial_seed",
]
