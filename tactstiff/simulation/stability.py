"""How slow tactile updates limit the object stiffness (Sec. 5.2), by linearising the full
simulated loop, and the noise-driven precision that remains below the limit.

The paper used tactile data three ways: (a) "this contact centroid information was directly
incorporated into the controller" after a one-pole 100 Hz filter, (b) "updates the tactile
sensory information at 25 Hz, while using a small displacement model to interpolate between
the sensed data points ... which does not require a priori knowledge of the object width",
and (c) "the pure model based scheme" (rolling kinematics with the known width). It reports
that (b)'s "stiffness gain could be set higher than the previous filtered sensing method, but
it did not approach that of the pure model based scheme": (a) < (b) < (c).

Stability here means no growth: the held grasp (peg clear of the table, desired orientation
vertical, :func:`hold_model`) is an equilibrium of the noise-free sampled-data loop, and it is
stable when every perturbation decays. :func:`loop_growth` linearises the *full* simulated
model (contacts with stick springs, fingers, 500 Hz controller, row-by-row tactile scan,
localisation, latency) about that equilibrium: it perturbs each state component, simulates
one period of the tactile and servo schedules noise-free (all perturbations in one batch),
builds the monodromy matrix by central differences and takes its spectral radius, with the
equilibrium's neutral directions removed (:data:`NEUTRAL_MODES`). :func:`max_stable_stiffness`
brackets the gain at which the radius crosses 1 to 5 %. :func:`jitter` measures, separately,
the RMS orientation jitter the sensor noise drives at a fixed stable gain, over seeds derived
from each trial's identity (:func:`noise_seed`).

The one-axis sampled-data model (:func:`sampled_data_limit`, :func:`damper_dominated_bound`)
stays as the analytic comparison.

The parts live in their own modules, re-exported here:

* :mod:`.hold`: the held grasp, its warm-up, the noise seeds and the servo-tick loop;
* :mod:`.floquet`: the Floquet analysis (:func:`loop_growth`) and the evidence from a run
  (:func:`hold_response`, :func:`envelope_growth_rate`);
* :mod:`.limits`: the stiffness limits (:func:`max_stable_stiffness`,
  :func:`paper_stiffness_limits`) and their disk cache;
* :mod:`.jitter`: the noise-driven jitter (:func:`jitter`, :func:`paper_jitter`);
* :mod:`.axis`: the one-axis sampled-data model;
* this module: the sensitivities of the limits to the stick spring and the scan
  (:func:`stick_spring_sensitivity`, :func:`scan_sensitivity`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from numpy.typing import ArrayLike

from ..params import SimulationModel
from ..setup import current
from .axis import (
    MAX_DAMPING,
    MAX_DELAY_FRAMES,
    MAX_HYPERPERIOD_TICKS,
    MAX_LATENCY_FRAMES,
    axis_parameters,
    damper_dominated_bound,
    sampled_data_limit,
    spectral_radius,
)
from .floquet import (
    CLEARLY_UNSTABLE,
    EQUILIBRIUM_TOLERANCE,
    NEWTON_ITERATIONS,
    TRUST,
    HoldResponse,
    LoopGrowth,
    check_analysable_rate,
    envelope_growth_rate,
    hold_response,
    loop_growth,
)
from .hold import (
    NEUTRAL_MODES,
    RATES_HZ,
    SCHEMES,
    STABILITY_DT,
    STEP_DEG,
    WARMUP_GAIN,
    WARMUP_S,
    WARMUP_TICKS,
    hold_model,
    noise_seed,
    servo_rate,
    stability_dt,
    step_response,
    warmup_ticks,
)
from .jitter import (
    JITTER_GAINS,
    JITTER_SEEDS,
    JITTER_SETTLE_S,
    JITTER_WINDOW_S,
    Jitter,
    jitter,
    jitter_gains,
    paper_jitter,
)
from .limits import (
    BRACKET_RATIO,
    GAIN_LIMITS,
    GAIN_RANGE,
    MAX_GRID,
    MAX_PAIRS,
    RATIO_RANGE,
    STABILITY_CRITERION,
    StiffnessLimits,
    max_stable_stiffness,
    paper_stiffness_limits,
)
from .sensing import SCAN, ScanTiming

__all__ = [
    "BRACKET_RATIO",
    "CLEARLY_UNSTABLE",
    "EQUILIBRIUM_TOLERANCE",
    "GAIN_LIMITS",
    "GAIN_RANGE",
    "JITTER_GAINS",
    "JITTER_SEEDS",
    "JITTER_SETTLE_S",
    "JITTER_WINDOW_S",
    "MAX_DAMPING",
    "MAX_DELAY_FRAMES",
    "MAX_GRID",
    "MAX_HYPERPERIOD_TICKS",
    "MAX_LATENCY_FRAMES",
    "MAX_PAIRS",
    "NEUTRAL_MODES",
    "NEWTON_ITERATIONS",
    "RATES_HZ",
    "RATIO_RANGE",
    "SCAN",
    "SCAN_FRACTIONS",
    "SCHEMES",
    "STABILITY_CRITERION",
    "STABILITY_DT",
    "STEP_DEG",
    "STICK_SPRING_VALUES",
    "TRUST",
    "WARMUP_GAIN",
    "WARMUP_S",
    "WARMUP_TICKS",
    "HoldResponse",
    "Jitter",
    "LoopGrowth",
    "Sensitivity",
    "StiffnessLimits",
    "axis_parameters",
    "check_analysable_rate",
    "damper_dominated_bound",
    "envelope_growth_rate",
    "hold_model",
    "hold_response",
    "jitter",
    "jitter_gains",
    "loop_growth",
    "max_stable_stiffness",
    "noise_seed",
    "paper_jitter",
    "paper_stiffness_limits",
    "sampled_data_limit",
    "scan_sensitivity",
    "servo_rate",
    "spectral_radius",
    "stability_dt",
    "step_response",
    "stick_spring_sensitivity",
    "warmup_ticks",
]


@dataclass(frozen=True)
class Sensitivity:
    """Stiffness limits as one model parameter varies (:func:`stick_spring_sensitivity`,
    :func:`scan_sensitivity`).

    Attributes
    ----------
    parameter : str
        The parameter varied.
    values : (V,) array
        Its values.
    limits : tuple of StiffnessLimits
        :func:`max_stable_stiffness` at each value.
    """

    parameter: str
    values: np.ndarray
    limits: tuple

    @property
    def k_max(self) -> np.ndarray:
        """``(V, S, R)``: lower bracket ends, N m/rad."""
        return np.array([lim.k_max for lim in self.limits])

    @property
    def frequency_hz(self) -> np.ndarray:
        """``(V, S, R)``: frequency of the mode that goes unstable, Hz."""
        return np.array([lim.frequency_hz for lim in self.limits])


STICK_SPRING_VALUES = (1.0e4, 2.0e4, 4.0e4)
"""Tangential stick-spring stiffnesses of :func:`stick_spring_sensitivity`, N/m: half, the
model's and twice (stiffer still, the 500 Hz servo loop itself goes unstable at every gain:
at 8e4 N/m the held grasp oscillates at the servo's Nyquist rate)."""


def stick_spring_sensitivity(
    values: ArrayLike = STICK_SPRING_VALUES,
    schemes: tuple[str, ...] = ("tactile_interpolated",),
    rates: ArrayLike = (25.0, 200.0),
    *,
    model: SimulationModel | None = None,
) -> Sensitivity:
    """Stiffness limits against the tangential stick-spring stiffness (Sec. 5.2 evidence).

    Scheme (b) re-anchors its estimate to each delivered frame. The frame sees the true
    orientation, including the peg's rotation on the compliant stick springs that the
    width-free kinematic model cannot see, one frame late; the faster the frames, the more of
    that compliant mode enters the loop with the delay. If that is why (b)'s limit falls with
    the rate, a stiffer stick spring raises the 200 Hz limit towards the 25 Hz one.

    Parameters
    ----------
    values : array_like
        ``tangential_stiffness``, N/m.
    schemes : tuple of str
        Schemes.
    rates : array_like
        Tactile rates, Hz.
    model : SimulationModel, optional
        The model whose ``tangential_stiffness`` is varied (default: the setup in force
        (:func:`tactstiff.setup.current`)).

    Returns
    -------
    Sensitivity
    """
    model = current().simulation if model is None else model
    values = np.atleast_1d(np.asarray(values, dtype=float))
    limits = tuple(
        max_stable_stiffness(schemes, rates, model=replace(model, tangential_stiffness=float(v)))
        for v in values
    )
    return Sensitivity("tangential_stiffness", values, limits)


SCAN_FRACTIONS = (0.0, 0.5, 1.0)
"""Scan fractions of :func:`scan_sensitivity`: the snapshot, half the frame, the whole frame."""


def scan_sensitivity(
    fractions: ArrayLike = SCAN_FRACTIONS,
    schemes: tuple[str, ...] = ("tactile_filtered", "tactile_interpolated"),
    rates: ArrayLike = (25.0, 200.0),
    *,
    model: SimulationModel | None = None,
) -> Sensitivity:
    """Stiffness limits against the assumed :attr:`~.sensing.ScanTiming.scan_fraction`.

    Parameters
    ----------
    fractions : array_like
        Fractions of the frame period the row scan occupies, in [0, 1].
    schemes : tuple of str
        Schemes.
    rates : array_like
        Tactile rates, Hz.
    model : SimulationModel, optional
        The model (default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    Sensitivity
    """
    model = current().simulation if model is None else model
    fractions = np.atleast_1d(np.asarray(fractions, dtype=float))
    limits = tuple(
        max_stable_stiffness(schemes, rates, model=model, scan=ScanTiming(float(f)))
        for f in fractions
    )
    return Sensitivity("scan_fraction", fractions, limits)
