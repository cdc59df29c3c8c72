"""Orientation from touch: the tilt error of both fingers and its stated bound (Sec. 3.3, 4.2).

:func:`orientation_error_from_touch` simulates grasps at a tilt ``xi`` within the friction bound
of the hand in force (:func:`default_tilt_half_range_deg`), renders both fingertips' frames
(:mod:`.sensor`) and combines their located contact angles (:mod:`.localisation`);
:func:`touch_error_bound` states a percentile of the error's magnitude with its bootstrap
interval (:class:`ErrorBound`, used by the insertion budget, the scheme table and the claims).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import erf, sqrt

import numpy as np
from numpy.typing import ArrayLike

from .. import validation as v
from ..params import TactileModel as _Model
from ..setup import current, per_setup
from .checks import RNG, as_generator, check_model, check_scalar
from .forward import angle_to_arc_mm
from .localisation import SCHEMES, locate
from .sensor import default_sensor, render_frame
from .trials import (
    AXIAL_HALF_RANGE_MM,
    check_count,
    check_half_range,
    check_optional_force,
    check_seed,
)

MAX_BOOT_DRAWS = 5 * 10**7
"""Most exponential draws of :func:`touch_error_bound`'s bootstrap (400 MB: memory)."""


@per_setup
def default_tilt_half_range_deg() -> float:
    """Default tilt half-range of :func:`orientation_error_from_touch`, degrees: the friction
    bound of the hand in force (eqs 1-2, 9 decimals; the paper's 10 deg of Sec. 5.1).

    Also the module attribute ``TILT_HALF_RANGE_DEG`` (computed on each access, for the setup in
    force, :func:`tactstiff.setup.current`). Cached per setup.
    """
    from .. import friction

    s = current()
    mu = friction.configured_friction()
    bound = friction.limiting_orientation(mu, s.peg.handle_width, s.fingertip.contact_radius)
    return round(float(bound), 9)


@dataclass(frozen=True)
class OrientationError:
    """Tilt error from touch over many simulated grasps, degrees.

    Attributes
    ----------
    rms_deg, worst_deg, mean_deg : float
        RMS, largest absolute and mean of ``xi_hat - xi`` over the found grasps.
    found_fraction : float
        Fraction of grasps where both fingers found the contact.
    errors_deg : numpy.ndarray
        Per-grasp errors (NaN where not found).
    """

    rms_deg: float
    worst_deg: float
    mean_deg: float
    found_fraction: float
    errors_deg: np.ndarray


def orientation_error_from_touch(
    scheme: str = "thresholded_centroid",
    noise: bool = True,
    n: int = 4000,
    rng: RNG = 0,
    *,
    tilt_half_range_deg: float | None = None,
    axial_half_range_mm: float = AXIAL_HALF_RANGE_MM,
    force_n: float | None = None,
    model: _Model | None = None,
    **locate_kwargs,
) -> OrientationError:
    """Error of the tilt ``xi`` estimated from touch by both fingers (Sec. 3.3, 4.2).

    Each grasp has a tilt uniform in +-``tilt_half_range_deg`` (default the friction bound of
    the hand in force, :func:`default_tilt_half_range_deg`: the paper's 10 deg), so both tips
    touch at angle ``xi`` (arc ``R_s xi``), at one random axial position. Each finger has its
    own sensor (:func:`default_sensor` 1 and 2) and independent read-out noise;
    :func:`orientation_from_touch` combines them.

    Parameters
    ----------
    scheme : str
        Localisation scheme (:data:`SCHEMES`).
    noise : bool
        Full read-out chain (True) or ideal frames.
    n : int
        Number of simulated grasps, 1 to :data:`MAX_CONTACTS`.
    rng : numpy.random.Generator or int
        Source of the grasps and the noise (default seed 0: reproducible numbers).
    tilt_half_range_deg : float, optional
        Tilt half-range, degrees, in (0, 45) (default :func:`default_tilt_half_range_deg`).
    axial_half_range_mm : float
        Axial half-range, mm, in [0, 1000].
    force_n : float, optional
        Normal force at each tip, N, in (0, the Hertz limit
        :func:`~tactstiff.tactile.sensor.max_contact_force_n`] (default ``model.nominal_force``).
    model : TactileModel, optional
        The sensors' model (default: the setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    OrientationError
        ``errors_deg`` of shape ``(n,)``; the summary statistics are NaN when no grasp is
        found (a force too small to detect).
    """
    model = current().tactile_model if model is None else model
    if tilt_half_range_deg is None:
        tilt_half_range_deg = default_tilt_half_range_deg()
    v.one_of("scheme", scheme, SCHEMES)
    noise = v.flag("noise", noise)
    check_model(model)
    gen = as_generator(rng)
    n = check_count("n", n)
    check_scalar("tilt_half_range_deg", tilt_half_range_deg)
    half = float(v.in_open_interval("tilt_half_range_deg", tilt_half_range_deg, 0.0, 45.0))
    axial_half_range_mm = check_half_range("axial_half_range_mm", axial_half_range_mm)
    force = check_optional_force("force_n", force_n, model.nominal_force, model)
    if not force > 0:
        raise ValueError(
            "force_n must be positive (got 0 N: the fingertips touch nothing, so there is no "
            "tilt to estimate)"
        )
    xi = gen.uniform(-half, half, n)
    axial = gen.uniform(-axial_half_range_mm, axial_half_range_mm, n)
    arc = angle_to_arc_mm(xi)
    angles = []
    for finger in (1, 2):
        frames = render_frame(
            arc,
            axial,
            force,
            noise=noise,
            rng=gen,
            sensor=default_sensor(finger, model),
            model=model,
        )
        angles.append(locate(frames, scheme, model=model, **locate_kwargs).angle_deg)
    found = np.isfinite(angles[0]) & np.isfinite(angles[1])
    xi_hat = np.where(found, (np.nan_to_num(angles[0]) + np.nan_to_num(angles[1])) / 2, np.nan)
    err = xi_hat - xi
    ok = err[found]
    return OrientationError(
        rms_deg=float(np.sqrt(np.mean(ok**2))) if ok.size else np.nan,
        worst_deg=float(np.max(np.abs(ok))) if ok.size else np.nan,
        mean_deg=float(np.mean(ok)) if ok.size else np.nan,
        found_fraction=float(found.mean()),
        errors_deg=err,
    )


TOUCH_BOUND_PERCENTILE = 100.0 * erf(3.0 / sqrt(2.0))
"""Default percentile of :func:`touch_error_bound`, 99.73: the two-sided coverage of 3 standard
deviations of a normal error, the coverage at which the insertion budget enters every random
error given as an RMS (``Insertion.coverage`` = 3)."""


@dataclass(frozen=True)
class ErrorBound:
    """A stated percentile of an error's magnitude with its 95 % bootstrap interval.

    Attributes
    ----------
    value_deg : float
        The ``percentile``-th percentile of ``|error|`` over the finite samples, degrees
        (:func:`numpy.percentile`, linear interpolation).
    ci_deg : (float, float)
        Its 95 % bootstrap percentile interval (low, high), degrees.
    percentile : float
        The percentile, in (0, 100].
    n : int
        Number of finite samples it was computed from.
    """

    value_deg: float
    ci_deg: tuple[float, float]
    percentile: float
    n: int


def touch_error_bound(
    errors_deg: ArrayLike | None = None,
    *,
    percentile: float = TOUCH_BOUND_PERCENTILE,
    n_boot: int = 2000,
    seed: int = 0,
) -> ErrorBound:
    """Bound of the tilt error from touch: a stated percentile of ``|error|`` with its interval.

    The error a budget can stand on is a percentile of the measured distribution (Sec. 3.3,
    4.2: the tilt ``xi`` sensed by both fingers, :func:`orientation_error_from_touch`), not its
    largest sample: the maximum of ``n`` draws grows with ``n`` and has no interval (the
    bootstrap cannot bound an extreme). The default percentile, 99.73
    (:data:`TOUCH_BOUND_PERCENTILE`), is the coverage of ``3 sigma`` of a normal error, the
    coverage at which the insertion budget (Sec. 5.2) enters every random error it knows only
    as an RMS (``Insertion.coverage``): the measured touch error then enters the same budget
    on the same footing, distribution-free. With the 4000 grasps of
    :func:`orientation_error_from_touch` about 11 lie beyond it, enough for a bootstrap
    interval of useful width; a 99.9th percentile would rest on 4 samples.

    The interval is the 2.5th to 97.5th percentile of the statistic over ``n_boot`` bootstrap
    resamples of the errors. The statistic depends only on two order statistics of each
    resample, so the resamples are drawn as order statistics (Renyi's representation of the
    largest uniform order statistics, mapped to the ranks of the sorted sample): the same
    distribution as resampling all ``n`` errors with replacement and taking
    :func:`numpy.percentile`, at ``O(n_boot (n - rank))`` instead of ``O(n_boot n)``.

    Parameters
    ----------
    errors_deg : array_like, optional
        Signed errors, degrees, NaN (not found, dropped) or finite; at least 2 finite. Default
        the errors of :func:`orientation_error_from_touch` (the paper's thresholded centroid
        with read-out noise, 4000 grasps, seed 0, the setup in force).
    percentile : float
        Percentile of ``|error|``, in (0, 100].
    n_boot : int
        Number of bootstrap resamples, >= 1; ``n_boot`` times the resampled tail (the errors
        at and above the percentile) at most :data:`MAX_BOOT_DRAWS` (memory).
    seed : int
        Seed of the resampling (:func:`numpy.random.default_rng`), 0 to :data:`MAX_SEED`.

    Returns
    -------
    ErrorBound
    """
    check_scalar("percentile", percentile)
    pct = float(v.in_closed_interval("percentile", percentile, 0.0, 100.0))
    if pct == 0.0:
        raise ValueError("percentile must lie in (0, 100] (got 0)")
    n_boot = check_count("n_boot", n_boot, MAX_BOOT_DRAWS)
    seed = check_seed("seed", seed)
    if errors_deg is None:
        errors_deg = orientation_error_from_touch().errors_deg
    try:
        raw = np.asarray(errors_deg, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(
            f"errors_deg must be an array of real numbers (got {v.show(errors_deg)})"
        ) from None
    x = np.sort(np.abs(v.as_real("errors_deg", raw[~np.isnan(raw)])))
    n = x.size
    if n < 2:
        raise ValueError(f"errors_deg must hold at least 2 finite errors (got {n})")
    value = float(np.percentile(x, pct))
    # numpy's linear rule: position h = (n - 1) p / 100 between order statistics j and j + 1
    h = (n - 1) * pct / 100.0
    j = min(int(np.floor(h)), n - 1)
    frac = h - j
    # descending uniform order statistics U_(n) > U_(n-1) > ... (Renyi): column i is the
    # ascending order statistic n - 1 - i; ranks floor(n U) are iid uniform on 0..n-1
    m = n - j
    if n_boot * m > MAX_BOOT_DRAWS:
        raise ValueError(
            f"n_boot times the resampled tail must be at most {MAX_BOOT_DRAWS:g} (memory; got "
            f"{n_boot} x {m} at percentile {pct:g} of {n} errors)"
        )
    gen = np.random.default_rng(seed)
    steps = gen.standard_exponential((n_boot, m)) / (n - np.arange(m))
    ranks = np.minimum(np.floor(n * np.exp(-np.cumsum(steps, axis=1))), n - 1).astype(np.intp)
    boot = x[ranks[:, m - 1]]
    if frac > 0.0 and m >= 2:
        boot = boot + frac * (x[ranks[:, m - 2]] - boot)
    low, high = np.percentile(boot, [2.5, 97.5])
    return ErrorBound(value, (float(low), float(high)), pct, int(n))
