"""What happened to the peg in a simulated grasp: held, slid, dropped, a limit cycle, diverged.

A summary number (a tilt, a hold bias, a jitter, a stiffness limit) only means something for a
grasp that held the peg. :func:`trial_outcome` reads it from the trajectory of one trial:

- **diverged**: the controller went unstable and the run was stopped (``Run.diverged_s``);
- **not grasped**: the grasp never closed;
- **dropped**: after the lift the peg is back near the table (its base below
  :data:`DROP_HEIGHT_SHARE` of the lift) or a fingertip lost the contact (its normal force
  below :data:`CONTACT_LOST_SHARE` of the grasp force for :data:`CONTACT_LOST_S`); a peg that
  never left the table (it could not be lifted) counts as dropped at the end of the lift;
- **slid**: the peg slid down between the tips by more than :data:`SLIDE_TOLERANCE_M`
  between the end of the lift and the end of the run (the lift's own settling is not a slide);
- **limit cycle**: the orientation over the final hold swings by more than
  :data:`LIMIT_CYCLE_DEG` peak to peak (a sustained oscillation that did not diverge);
- **held** otherwise.

The outcomes are checked in this order, and the first that applies is the trial's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..params import SimulationModel
from ..setup import current
from .controller import FINAL_HOLD, unchecked_phase_times

HELD, SLID, DROPPED, LIMIT_CYCLE, DIVERGED, NOT_GRASPED = (
    "held",
    "slid",
    "dropped",
    "limit cycle",
    "diverged",
    "not grasped",
)
OUTCOMES = (HELD, SLID, DROPPED, LIMIT_CYCLE, DIVERGED, NOT_GRASPED)
"""Every outcome, the good one first."""

DROP_HEIGHT_SHARE = 0.5
"""A lifted peg whose base is below this share of the lift height is back on the table."""
CONTACT_LOST_SHARE = 0.1
"""A fingertip normal force below this share of the grasp force has lost the contact."""
CONTACT_LOST_S = 0.02
"""How long a contact must stay lost to count (10 servo ticks: not a single bounce), s."""
SLIDE_TOLERANCE_M = 1e-3
"""Slide of the peg between the tips, after the lift, that counts as a slip (1 mm: the
insertion's chamfer is 0.5 mm wide, so a 1 mm change of the grasp point is not negligible)."""
LIMIT_CYCLE_DEG = 1.0
"""Peak-to-peak orientation over the final hold of a sustained oscillation, degrees (above
the chamfer's 0.64 deg tilt allowance)."""


@dataclass(frozen=True)
class TrialOutcome:
    """What happened to the peg in one trial.

    Attributes
    ----------
    outcome : str
        One of :data:`OUTCOMES`.
    when_s : float
        When it happened, s (NaN for ``held``).
    slide_mm : float
        How far the peg slid down between the tips from the end of the lift to the end of
        the run (or to the event), mm (NaN when the grasp never closed).
    detail : str
        One line saying what happened and when.
    """

    outcome: str
    when_s: float
    slide_mm: float
    detail: str

    @property
    def held(self) -> bool:
        """True when the grasp held the peg through the run."""
        return self.outcome == HELD


def _first_run(mask: np.ndarray, samples: int) -> int | None:
    """Index of the first sample of the first run of at least ``samples`` True values."""
    if samples <= 1:
        idx = np.flatnonzero(mask)
        return int(idx[0]) if idx.size else None
    run = np.convolve(mask.astype(int), np.ones(samples, dtype=int), "valid")
    idx = np.flatnonzero(run == samples)
    return int(idx[0]) if idx.size else None


def trial_outcome(run, trial: int = 0, model: SimulationModel | None = None) -> TrialOutcome:
    """Classify one trial of a :class:`~.scenario.Run` (module docstring for the rules).

    Parameters
    ----------
    run : Run
        A simulated batch.
    trial : int
        The trial's index in the batch.
    model : SimulationModel, optional
        The model the run used (its phase timing, grasp force and lift height; default: the
        setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    TrialOutcome
    """
    model = current().simulation if model is None else model
    t = run.time_s
    t_grasp = float(run.t_grasp_s[trial])
    diverged = float(run.diverged_s[trial])
    if np.isfinite(diverged):
        return TrialOutcome(
            DIVERGED, diverged, np.nan, f"the grasp went unstable at t = {diverged:.2f} s"
        )
    if not np.isfinite(t_grasp):
        return TrialOutcome(NOT_GRASPED, np.nan, np.nan, "the grasp never closed")
    phases = unchecked_phase_times(t_grasp, model)
    lift_end, end = float(phases.lift_end), float(phases.end)
    height = run.peg_height_m[:, trial]
    gap = run.lift_m[:, trial] - height  # how far the peg hangs below the carried lift
    after = t >= lift_end - 1e-9
    i_lift = int(np.argmax(after))
    slide = gap - gap[i_lift]
    normal = run.contact_normal_n[:, :, trial]
    lost = (normal.min(axis=1) < CONTACT_LOST_SHARE * model.grasp_force) & (t > t_grasp + 0.05)
    samples = max(1, round(CONTACT_LOST_S / float(np.median(np.diff(t)))))
    i_lost = _first_run(lost, samples)
    low = after & (height < DROP_HEIGHT_SHARE * model.lift_height)
    i_low = int(np.argmax(low)) if low.any() else None
    events = [i for i in (i_lost, i_low) if i is not None]
    if events:
        i = min(events)
        why = "a fingertip lost the contact" if i == i_lost else "the peg is back on the table"
        if i == i_low and i == i_lift and height[i_lift] < DROP_HEIGHT_SHARE * model.lift_height:
            why = "the peg never left the table (it could not be lifted)"
        return TrialOutcome(
            DROPPED,
            float(t[i]),
            float(slide[min(i, slide.size - 1)] * 1e3) if i >= i_lift else np.nan,
            f"dropped the peg at t = {t[i]:.2f} s: {why}",
        )
    slid = after & (slide > SLIDE_TOLERANCE_M)
    if slid.any():
        i = int(np.argmax(slid))
        return TrialOutcome(
            SLID,
            float(t[i]),
            float(np.nanmax(slide[after]) * 1e3),
            f"the peg slid down between the tips from t = {t[i]:.2f} s, "
            f"{np.nanmax(slide[after]) * 1e3:.1f} mm by the end",
        )
    hold = (t >= end - FINAL_HOLD - 1e-9) & (t <= end + 1e-9)
    swing = float(np.ptp(run.actual_deg[hold, trial])) if hold.any() else np.nan
    if swing > LIMIT_CYCLE_DEG:
        start = float(t[np.argmax(hold)])
        return TrialOutcome(
            LIMIT_CYCLE,
            start,
            float(slide[-1] * 1e3),
            f"a sustained oscillation of {swing:.2f} deg peak to peak over the final hold",
        )
    return TrialOutcome(
        HELD, np.nan, float(slide[-1] * 1e3), "held the peg through the lift, rotation and hold"
    )


def trial_outcomes(run, model: SimulationModel | None = None) -> tuple[TrialOutcome, ...]:
    """:func:`trial_outcome` of every trial of ``run`` (``model`` default: the setup in force,
    :func:`tactstiff.setup.current`)."""
    model = current().simulation if model is None else model
    return tuple(trial_outcome(run, k, model) for k in range(run.t_grasp_s.size))
