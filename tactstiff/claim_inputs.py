"""The inputs several claims share: the plausible-box study and the once-per-setup runs.

:func:`sensitivity_study` reads the committed sensitivity study and :func:`over_box` words
whether a Sec. 5 statement survives the plausible box of the assumed parameters. The shared
computations are each run once per setup (cached): the paper's Sec. 5.1 simulations
(:func:`paper_runs`), the touch estimate of Sec. 3.3 and 4.2 (:func:`touch_estimate`), the
Sec. 5.2 insertion budget (:func:`budget_study`), the chamfer's tilt allowance
(:func:`chamfer_tilt_deg`, :func:`chamfer_arc_mm`) and the friction giving Figure 2's bound
(:func:`paper_mu`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from .graph import compute
from .setup import current, per_setup

if TYPE_CHECKING:
    from .simulation import GraspSummary, Run
    from .studies.insertion import InsertionBudget
    from .tactile import OrientationError

# --- the Sec. 5 claims over the plausible box of the assumed parameters ----------------------


@per_setup
def sensitivity_study() -> dict | None:
    """The committed sensitivity study, for the paper's setup only (another hand's box would
    need its own ``make sensitivity``)."""
    from . import io

    return io.read_sensitivity() if current().configuration.is_paper else None


def _verdict(fraction: float) -> str:
    if fraction >= 0.99:
        return "holds everywhere"
    if fraction <= 0.01:
        return "fails everywhere"
    return "holds for a sub-range"


def over_box(statement: str, what: str, headline: str | None = None) -> Callable[[], str]:
    """``() -> str``: how often ``what`` holds over the box, and the headline's spread."""

    def text() -> str:
        study = sensitivity_study()
        if study is None:
            return "not studied (run `make sensitivity`)"
        f = study["fractions"].get(statement)
        if f is None:
            return "not in the committed study (rerun `make sensitivity`)"
        out = f"{_verdict(f['fraction'])}: {what} at {f['fraction']:.0%} of {f['points']} points"
        if headline is not None:
            h = study["headlines"][headline]
            unit = "" if h["unit"] == "1" else f" {h['unit']}"
            top, st = h["top"]
            out += (
                f"; nominal {h['nominal']:.3g}{unit}, 5-95 % {h['p05']:.3g} to {h['p95']:.3g}{unit}"
            )
            if top:
                out += f", carried most by {top.split('.')[-1]} (total Sobol index {st:.2f})"
        return out

    return text


# --- shared computations (each once per process) ---------------------------------------------


@per_setup
def paper_runs() -> tuple[Run, tuple[GraspSummary, ...]]:
    """Sec. 5.1: the paper's simulated runs (the study graph's ``paper_runs``) and the summary
    of each of their three trials."""
    from . import simulation

    run = compute("paper_runs")
    return run, tuple(simulation.summarize(run, k) for k in range(3))


def touch_estimate() -> OrientationError:
    """Sec. 3.3, 4.2: the tilt error of the estimate from touch (both fingers; the study
    graph's ``touch_error``)."""
    return compute("touch_error")


def budget_study() -> InsertionBudget:
    """Sec. 5.2: the insertion's tolerance budget (the study graph's ``insertion_budget``, the
    one the pipeline writes)."""
    return compute("insertion_budget")


def chamfer_tilt_deg() -> float:
    """The largest tilt whose tip error still crosses the chamfer, deg."""
    from . import insertion

    peg = current().peg
    allowance = insertion.chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    return float(insertion.tilt_for_tip_error(allowance, current().insertion.lever_arm))


def chamfer_arc_mm() -> float:
    """The chamfer's tilt allowance as arc on the fingertip's sensor, mm."""
    from .tactile import angle_to_arc_mm

    return float(angle_to_arc_mm(chamfer_tilt_deg(), current().fingertip))


def paper_mu() -> float:
    """The finger friction giving Figure 2's 10 deg bound."""
    from . import budget

    return budget.paper_finger_friction()
