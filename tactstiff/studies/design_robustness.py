"""How robust the design study's answer is: the smallest array that meets the task, per knob.

The design study (:mod:`tactstiff.studies.design`) names the smallest square array over the
16 mm square whose first-attempt insertion probability reaches the target from touch alone.
That answer rests on assumed sensor and task parameters. This study moves one knob at a
time to the ends of its plausible range (:data:`tactstiff.params.ASSUMED`, or a designer's
choice where the paper gives the value) and reports, per setting, P at every size and the
smallest array that meets, so the claim can be worded as what survives.

Knobs: the threshold rule (each design's own calibrated threshold, the nominal; or one
fixed threshold at every pitch, the old rule), the read-out noise, the finger positioning
error, the cover thickness and the slot friction (which sets Whitney's wedging tilt, so
P(inserted)). A configured knob computes with its own setup in force
(:func:`tactstiff.setup.using`), in a spawned worker process that receives the setup; two run
at a time.
"""

from __future__ import annotations

import multiprocessing
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import validation as v
from ..setup import Setup, current, using

if TYPE_CHECKING:
    from ..plots.style import Figure

SIZES = (4, 5, 6, 7, 8, 10, 12, 16)
"""Elements per side the study evaluates."""

NOMINAL = "nominal"
"""The knob name of the nominal row (every parameter at its value in force)."""

KNOBS: tuple[tuple[str, str, str | None, float], ...] = (
    ("threshold", "0.2 at every pitch", None, 0.2),
    ("threshold", "0.3 at every pitch (the 2 mm array's)", None, 0.3),
    ("threshold", "0.4 at every pitch", None, 0.4),
    ("noise_counts", "0.5 counts", "sensor", 0.5),
    ("noise_counts", "2 counts", "sensor", 2.0),
    ("positioning_error_mm", "0.05 mm", "task", 0.05),
    ("positioning_error_mm", "0.2 mm", "task", 0.2),
    ("cover_thickness_mm", "1.5 mm", "sensor", 1.5),
    ("cover_thickness_mm", "3.0 mm", "sensor", 3.0),
    ("slot_friction", "0.1", "task", 0.1),
    ("slot_friction", "0.3", "task", 0.3),
)
"""``(key, setting, config section or None, value)``: the threshold is a rule of the study
(None: set in this process); the others are configuration keys at the ends of their
plausible ranges (noise 0.5-2 counts, positioning 0.05-0.2 mm, slot friction 0.1-0.3 from
:data:`tactstiff.params.ASSUMED`; the cover, which the paper gives as 2.4 mm, at a
designer's thinner and thicker choice)."""


KNOB_LABELS = {
    "threshold": "threshold",
    "noise_counts": "noise",
    "positioning_error_mm": "positioning error",
    "cover_thickness_mm": "cover",
    "slot_friction": "slot friction",
}
"""Short name of each knob, for tables and the figure."""


def success_by_size(
    sizes: Sequence[int] = SIZES, threshold: float | None = None
) -> list[tuple[float, float, float, float]]:
    """``(P, low, high, threshold)`` of each square array with the parameters in force.

    :func:`tactstiff.design.insertion_success` from touch alone, the configured task, at
    each design's calibrated threshold (or at ``threshold`` for every size).
    """
    from .. import design

    out = []
    for n in sizes:
        t = design.calibrated_threshold(n, n) if threshold is None else threshold
        s = design.insertion_success(n, n, threshold=t)
        out.append((s.probability, s.low, s.high, float(t)))
    return out


@dataclass(frozen=True)
class DesignRobustness:
    """P per array size and the smallest array that meets, for each knob setting.

    Attributes
    ----------
    sizes : tuple of int
        Elements per side.
    target : float
        The insertion probability a design must reach by the lower end of its interval.
    settings : tuple of (str, str)
        ``(knob, setting)`` per row of the arrays, the nominal first.
    p, p_low, p_high, threshold : numpy.ndarray
        ``(settings, sizes)``: P(inserted) from touch alone with its 95 % interval, and the
        threshold used.
    parameters : dict
        The inputs and the rule, for the JSON sidecar.
    """

    stem: ClassVar[str] = "design_robustness"
    sizes: tuple[int, ...]
    target: float
    settings: tuple[tuple[str, str], ...]
    p: np.ndarray
    p_low: np.ndarray
    p_high: np.ndarray
    threshold: np.ndarray
    parameters: dict

    @property
    def labels(self) -> dict[str, str]:
        """Short name of each knob (:data:`KNOB_LABELS`)."""
        return dict(KNOB_LABELS)

    def smallest(self) -> list[int | None]:
        """Per setting, the smallest size that meets (None: none of :attr:`sizes`)."""
        out: list[int | None] = []
        for row in self.p_low:
            meets = [n for n, low in zip(self.sizes, row, strict=True) if low >= self.target]
            out.append(meets[0] if meets else None)
        return out

    def answer_range(self) -> tuple[int | None, int | None, int | None]:
        """``(nominal, smallest, largest)`` of the smallest meeting size over the settings
        (a setting where none meets counts as beyond the largest size: None)."""
        found = self.smallest()
        known = [n for n in found if n is not None]
        largest = None if None in found or not known else max(known)
        return found[0], (min(known) if known else None), largest

    def columns(self) -> dict[str, list]:
        """CSV table: one row per setting and size."""
        smallest = self.smallest()
        cols: dict[str, list] = {
            k: [] for k in ("knob", "setting", "n", "pitch_mm", "threshold", "p", "p_low", "p_high")
        }
        cols["meets"], cols["smallest_meeting_n"] = [], []
        for i, (knob, setting) in enumerate(self.settings):
            for j, n in enumerate(self.sizes):
                cols["knob"].append(knob)
                cols["setting"].append(setting)
                cols["n"].append(n)
                cols["pitch_mm"].append(self.parameters["coverage_mm"] / n)
                cols["threshold"].append(float(self.threshold[i, j]))
                cols["p"].append(float(self.p[i, j]))
                cols["p_low"].append(float(self.p_low[i, j]))
                cols["p_high"].append(float(self.p_high[i, j]))
                cols["meets"].append(bool(self.p_low[i, j] >= self.target))
                cols["smallest_meeting_n"].append(-1 if smallest[i] is None else smallest[i])
        return cols

    def plot(self, ax=None) -> Figure:
        """Draw the study (:func:`tactstiff.plots.design.plot_design_robustness`)."""
        from ..plots.design import plot_design_robustness

        return plot_design_robustness(self, ax)


def _configured_row(setup: Setup, sizes: tuple[int, ...]) -> list:
    """:func:`success_by_size` with ``setup`` in force (a worker process's task: it
    receives the setup, so it needs nothing of its parent's state)."""
    with using(setup):
        return success_by_size(sizes)


def design_robustness(
    sizes: Sequence[int] = SIZES, *, workers: int = 2, progress: bool = True
) -> DesignRobustness:
    """The smallest array that meets the task at every knob setting of :data:`KNOBS`.

    Parameters
    ----------
    sizes : sequence of int
        Elements per side, ascending, 2..64.
    workers : int
        Configured knob settings computed at once, each in a spawned worker process, 1..8.
    progress : bool
        Print one line per finished setting.

    Returns
    -------
    DesignRobustness

    Raises
    ------
    ValueError
        When the setup in force was built in code rather than read from a configuration:
        the knob settings are configurations on top of it.
    """
    from .. import design, tasks
    from .design import success_target

    sizes = tuple(v.integer("sizes", n, 2, 64) for n in v.real_sequence("sizes", sizes, 1, 64))
    if list(sizes) != sorted(set(sizes)):
        raise ValueError(f"sizes must be ascending without repeats (got {list(sizes)})")
    workers = v.integer("workers", workers, 1, 8)
    setup = current()
    if not tasks.carried(setup):
        raise ValueError(
            "design_robustness needs a setup read from a configuration (Setup.load, "
            "Setup.from_config): its knob settings are configurations on top of it"
        )
    base = {s: dict(k) for s, k in setup.configuration.overrides.items() if k}
    settings = [(NOMINAL, "every parameter at its value in force")]
    jobs: list = [lambda: success_by_size(sizes)]
    knob_setups: dict[int, Setup] = {}
    for i, (key, setting, section, value) in enumerate(KNOBS, start=1):
        settings.append((key, setting))
        if section is None:
            jobs.append(lambda value=value: success_by_size(sizes, threshold=value))
        else:
            overrides = {**base, section: {**base.get(section, {}), key: value}}
            knob_setups[i] = Setup.from_mapping(overrides, "design robustness")
            jobs.append(None)
    rows: list = [None] * len(jobs)
    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(workers, mp_context=spawn) as pool:
        futures = {i: pool.submit(_configured_row, s, sizes) for i, s in knob_setups.items()}
        for i in range(len(jobs)):
            if i not in futures:
                rows[i] = jobs[i]()
        for i, f in futures.items():
            rows[i] = f.result()
            if progress:
                print(f"design robustness: {settings[i][0]} {settings[i][1]} done", flush=True)
    arr = np.array(rows, dtype=float)  # (settings, sizes, 4)
    return DesignRobustness(
        sizes=sizes,
        target=success_target(),
        settings=tuple(settings),
        p=arr[:, :, 0],
        p_low=arr[:, :, 1],
        p_high=arr[:, :, 2],
        threshold=arr[:, :, 3],
        parameters={
            "sizes": list(sizes),
            "target": success_target(),
            "coverage_mm": design.coverage_mm(),
            "seeds": design.SEEDS,
            "success_trials_per_seed": design.SUCCESS_TRIALS,
            "p": "P(inserted) from touch alone, jamming and lost contacts counted "
            "(tactstiff.design.insertion_success); p_low/p_high the hull of the 95 % t "
            "interval over the seeds and the pooled Wilson interval",
            "threshold_rule": "nominal: each design's own threshold, the one of "
            f"{list(design.THRESHOLDS)} with the smallest arc RMS on "
            f"{design.CALIBRATION_SEEDS} calibration seeds apart from the evaluation seeds",
            "meets": "p_low >= target",
            "knobs": [
                {"key": k, "setting": s, "section": sec, "value": val} for k, s, sec, val in KNOBS
            ],
        },
    )
