"""The error sources of the peg-insertion budget, measured by the other modules (Sec. 5.2).

Holds what :mod:`tactstiff.budget`, :mod:`tactstiff.insertion_success` and
:mod:`tactstiff.failures` take in: the tilt error of orientation from touch
(:mod:`tactstiff.tactile`, Sec. 3.3, 4.2) and the percentile it enters the budget at
(:func:`coverage_percentile`), the hold error of the tactile controller split into a static
bias and a random jitter (:mod:`tactstiff.simulation`, Sec. 5.1-5.2), the persistent
no-tactile tilt of the Figure 5 run (Sec. 5.1), the friction-cone limit on the handle's tilt
(:mod:`tactstiff.friction`, Sec. 2), and the touch and hold error terms the Monte Carlo and
the failure causes draw from (:func:`touch_samples`, :func:`hold_terms`). Each measured input
is taken as an argument and computed through its domain function only when it is not given;
nothing here reads or writes files.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import erf, sqrt
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from . import friction
from . import validation as v
from .params import Insertion, Peg
from .setup import current, per_setup

if TYPE_CHECKING:
    from .simulation import HoldError, Run
    from .tactile import OrientationError
    from .tactile.analysis import ErrorBound


@dataclass(frozen=True)
class Sourced:
    """A number and where it came from (``source`` is printed in the budget)."""

    value: float
    source: str


def coverage_percentile(coverage: float | None = None) -> float:
    """Percentile of ``|error|`` a normal error covers at ``coverage`` standard deviations.

    ``100 erf(k / sqrt 2)``: 99.73 at the budget's ``k = 3`` (``Insertion.coverage``; default:
    the setup in force (:func:`tactstiff.setup.current`)). The measured touch error enters the
    budget at this percentile of its own distribution (:func:`touch_tilt_error`), so it stands
    on the same footing as the random errors known only as an RMS, which enter at ``k x RMS``.
    """
    coverage = current().insertion.coverage if coverage is None else coverage
    k = float(v.positive("coverage", v.scalar("coverage", coverage)))
    return 100.0 * erf(k / sqrt(2.0))


@dataclass(frozen=True)
class TouchError:
    """Error of the tilt sensed by touch, degrees (see :func:`touch_tilt_error`).

    Attributes
    ----------
    rms_deg : float
        RMS error.
    bound_deg : float
        Budget entry: the :func:`coverage_percentile` of the measured ``|error|``
        (``bound.value_deg``), or ``coverage x RMS`` for a given RMS.
    samples_deg : numpy.ndarray or None
        Measured signed errors ``xi_hat - xi`` the Monte Carlo resamples; None: it draws
        normal errors of ``rms_deg``.
    source : str
    bound : tactstiff.tactile.analysis.ErrorBound or None
        The measured percentile with its 95 % bootstrap interval; None for a given RMS.
    """

    rms_deg: float
    bound_deg: float
    samples_deg: np.ndarray | None
    source: str
    bound: ErrorBound | None = None


MAX_LOCALISATION_ERROR = 0.01
"""Largest RMS contact arc error accepted by :func:`touch_tilt_error`, m (the array spans
16 mm of arc)."""

MEASURED_TOUCH_SOURCE = (
    "measured: tactile.touch_error_bound(tactile.orientation_error_from_touch())"
)
"""Budget source of a touch error from :func:`tactstiff.tactile.orientation_error_from_touch`
(the percentile and its interval follow it in :attr:`TouchError.source`)."""


@per_setup
def _measured_touch_error() -> OrientationError:
    from . import tactile

    return tactile.orientation_error_from_touch()


def touch_tilt_error(
    localisation_error_rms: float | None = None,
    *,
    measured: OrientationError | None = None,
    setup: Insertion | None = None,
) -> TouchError:
    """Error of the tilt sensed by touch (Sec. 3.3), degrees.

    Parameters
    ----------
    localisation_error_rms : float, optional
        A given RMS contact arc error ``sigma_s``, m, in [0, 0.01]: it converts to a contact
        angle on the array's radius (:func:`tactstiff.tactile.arc_to_angle_deg`), averaged over
        the two fingers' independent estimates (``/ sqrt(2)``), with the bound
        ``setup.coverage`` times that RMS; the Monte Carlo then draws normal errors.
    measured : tactstiff.tactile.OrientationError, optional
        The measured tilt error from touch (:func:`tactstiff.tactile.orientation_error_from_touch`:
        the paper's thresholded centroid, both fingers, noisy frames): its RMS, the
        :func:`coverage_percentile` of its ``|error|`` with a bootstrap interval
        (:func:`tactstiff.tactile.analysis.touch_error_bound`) and the finite samples. With
        neither argument it is measured here (once per setup and session).
    setup : Insertion, optional
        Supplies ``coverage`` (default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    TouchError
    """
    s = current()
    setup = s.insertion if setup is None else setup
    if localisation_error_rms is None:
        from .tactile.analysis import touch_error_bound

        from_touch = _measured_touch_error() if measured is None else measured
        samples = np.asarray(from_touch.errors_deg, dtype=float)
        samples = samples[np.isfinite(samples)]
        bound = touch_error_bound(samples, percentile=coverage_percentile(setup.coverage))
        low, high = bound.ci_deg
        return TouchError(
            float(from_touch.rms_deg),
            bound.value_deg,
            samples,
            f"{MEASURED_TOUCH_SOURCE}: {bound.percentile:.2f}th percentile of |error| "
            f"{bound.value_deg:.3f} deg, 95 % [{low:.3f}, {high:.3f}], {bound.n} grasps",
            bound,
        )
    from .tactile import arc_to_angle_deg

    sigma_s = v.scalar("localisation_error_rms", localisation_error_rms)
    v.in_closed_interval("localisation_error_rms", sigma_s, 0.0, MAX_LOCALISATION_ERROR)
    rms = float(arc_to_angle_deg(sigma_s * 1e3, s.fingertip) / np.sqrt(2))
    return TouchError(
        rms,
        setup.coverage * rms,
        None,
        f"{setup.coverage:g} x ({sigma_s * 1e3:.3g} mm / r_sensor / sqrt 2), given",
    )


def as_touch(touch: TouchError | OrientationError | None, setup: Insertion) -> TouchError:
    """A :class:`TouchError` from a given one, a measured ``OrientationError`` or the default."""
    if isinstance(touch, TouchError):
        return touch
    return touch_tilt_error(measured=touch, setup=setup)


def hold_tilt_error(scan_rate: float, hold: HoldError | None = None) -> HoldError:
    """The hold error of the tactile controller at ``scan_rate`` (Sec. 5.1-5.2).

    The orientation error actual - desired over the final hold before the insertion, split
    into its static bias (signed, with its cause) and its random jitter, each the mean over
    seeded replicates with a 95 % interval (:func:`tactstiff.simulation.hold_error`).
    ``hold``, if given, is that result already computed (the insertion studies compute it
    once per rate and pass it on); otherwise it is simulated here.

    Raises
    ------
    ValueError
        If ``hold`` was simulated at another rate, or its jitter is negative.
    """
    rate = float(v.positive("scan_rate", v.scalar("scan_rate", scan_rate)))
    if hold is None:
        from . import simulation

        hold = simulation.hold_error(rate)
    if not np.isclose(float(hold.rate_hz), rate, rtol=1e-12, atol=0.0):
        raise ValueError(f"hold was simulated at {hold.rate_hz:g} Hz, not at {rate:g} Hz")
    v.as_real("hold.bias_deg", hold.bias_deg)
    v.nonnegative("hold.jitter_deg", hold.jitter_deg)
    return hold


SETTLED_SOURCE = "simulated Figure 5 run: mean actual - desired over the final hold"
"""Budget source of :func:`settled_tilt` (its split follows in :attr:`Sourced.source`)."""


def settled_tilt(
    run: Run | None = None,
    *,
    time_s: ArrayLike | None = None,
    actual_deg: ArrayLike | None = None,
    desired_deg: ArrayLike | None = None,
    calculated_deg: ArrayLike | None = None,
) -> Sourced:
    """The persistent no-tactile tilt when the peg reaches the slot, degrees (Sec. 5.1).

    "Persistent" means still there at the end: the mean of actual - desired orientation over
    the final hold of the Figure 5 run (the last :data:`tactstiff.simulation.FINAL_HOLD`
    seconds, after the rotation, when the hand would carry the peg to the slot), signed. That
    is the peg's tilt off the slot axis (the desired orientation is vertical there), the same
    quantity as the tactile cases' hold error, so every case of the budget answers one
    question. It is the sum of the kinematic error the hand does not sense, actual -
    calculated (Figure 5's gap), and the stiffness controller's deflection, calculated -
    desired; both are reported in the source when ``calculated_deg`` is known. Not the
    largest error after the lift: the contacts slip during the rotation and part of it goes.

    Parameters
    ----------
    run : tactstiff.simulation.Run, optional
        The simulated run; its trial 0 is the no-tactile grasp. Default
        :func:`tactstiff.simulation.paper_runs`.
    time_s, actual_deg, desired_deg : array_like, optional
        Instead of ``run``: the Figure 5 trial's time (s) and orientations (deg), equally
        long (the :class:`tactstiff.studies.simulation.GraspNoTactile` fields).
    calculated_deg : array_like, optional
        The controller's estimate, for the split in the source.

    Returns
    -------
    Sourced
        The signed tilt and where it comes from.
    """
    from .simulation import FINAL_HOLD

    given = [x is not None for x in (time_s, actual_deg, desired_deg)]
    if any(given):
        if not all(given):
            raise ValueError("give time_s, actual_deg and desired_deg together, or none")
        if run is not None:
            raise ValueError("give either run or time_s/actual_deg/desired_deg, not both")
        t = np.asarray(v.as_real("time_s", time_s), dtype=float).ravel()
        act = np.asarray(v.as_real("actual_deg", actual_deg), dtype=float).ravel()
        des = np.asarray(v.as_real("desired_deg", desired_deg), dtype=float).ravel()
        calc = None
        if calculated_deg is not None:
            calc = np.asarray(v.as_real("calculated_deg", calculated_deg), dtype=float).ravel()
        if t.size == 0 or act.shape != t.shape or des.shape != t.shape:
            raise ValueError(
                "time_s, actual_deg and desired_deg must be non-empty and equally long"
            )
        if calc is not None and calc.shape != t.shape:
            raise ValueError("calculated_deg must be as long as time_s")
    else:
        if run is None:
            from . import simulation

            run = simulation.paper_runs()
        t = np.asarray(run.time_s, dtype=float)
        act = np.asarray(run.actual_deg, dtype=float)[:, 0]
        des = np.asarray(run.desired_deg, dtype=float)[:, 0]
        calc = np.asarray(run.calculated_deg, dtype=float)[:, 0]
    hold = t >= t[-1] - FINAL_HOLD
    tilt = float(np.mean((act - des)[hold]))
    source = f"{SETTLED_SOURCE} ({FINAL_HOLD:g} s)"
    if calc is not None:
        kin = float(np.mean((act - calc)[hold]))
        source += (
            f" = actual - calculated {kin:+.2f} deg (not sensed) + calculated - desired "
            f"{tilt - kin:+.2f} deg (stiffness deflection)"
        )
    return Sourced(tilt, source)


def friction_limited_tilt(mu: float | None = None, *, peg: Peg | None = None) -> Sourced:
    """Friction-cone limit on the handle's tilt (Sec. 2, eqs 1-2), degrees.

    With ``mu`` None, the configured fingertip friction of the setup in force
    (:func:`tactstiff.setup.current`), or, unset, the friction coefficient that makes the
    limit the paper's 10 deg for the handle and tips (Sec. 5.1; 2 cm and 15.7 mm in the
    paper), :func:`paper_finger_friction`. ``peg`` defaults to the setup in force.
    """
    s = current()
    peg = s.peg if peg is None else peg
    d, r_f = peg.handle_width, s.fingertip.contact_radius
    if mu is not None:
        mu = float(v.nonnegative("mu", v.scalar("mu", mu)))
    if mu is None:
        if s.contact.friction is None:
            mu, src = paper_finger_friction(width=d), "mu for the paper's 10 deg bound"
        else:
            mu, src = friction.configured_friction(), "the configured fingertip friction"
    else:
        src = "given mu"
    tilt = friction.limiting_orientation(mu, d, r_f)
    return Sourced(float(tilt), f"friction.limiting_orientation(mu={float(mu):.3f}), {src}")


def paper_finger_friction(*, width: float | None = None, tip_radius: float | None = None) -> float:
    """Finger-handle friction that makes Figure 2's limit the paper's 10 deg (Sec. 5.1).

    The paper states the 10 deg prediction but not ``mu``; inverting eqs 1-2
    (:func:`tactstiff.friction.friction_for_orientation`) for the handle width ``width`` and
    the tip radius ``tip_radius``, m (default: the setup in force,
    :func:`tactstiff.setup.current`; the paper's 20 mm handle and 15.7 mm tips give 0.453).
    """
    return friction.paper_bound_friction(width, tip_radius)


def hold_terms(
    scan_rate: float,
    hold: HoldError | None,
    hold_bias_deg: float | None,
    hold_jitter_deg: float | None,
) -> tuple[float, float]:
    """Signed hold bias and jitter RMS (deg): the given values, else from the hold error."""
    if hold_bias_deg is None or hold_jitter_deg is None:
        h = hold_tilt_error(scan_rate, hold)
        hold_bias_deg = h.bias_deg if hold_bias_deg is None else hold_bias_deg
        hold_jitter_deg = h.jitter_deg if hold_jitter_deg is None else hold_jitter_deg
    bias = v.scalar_in("hold_bias_deg", hold_bias_deg, -90.0, 90.0)
    return bias, v.scalar_in("hold_jitter_deg", hold_jitter_deg, 0.0, 90.0)


def touch_samples(
    touch: TouchError | OrientationError | None, touch_error_deg: float | None, setup: Insertion
) -> tuple[float, np.ndarray | None]:
    """RMS (rad) and signed samples (rad, or None: normal errors of that RMS) of the touch error."""
    samples = None
    if touch_error_deg is None:
        measured = as_touch(touch, setup)
        sigma, samples = measured.rms_deg, measured.samples_deg
    else:
        sigma = touch_error_deg
    sigma = np.radians(v.scalar_in("touch_error_deg", sigma, 0.0, 90.0))
    samples = None if samples is None or samples.size == 0 else np.radians(samples)
    return float(sigma), samples
