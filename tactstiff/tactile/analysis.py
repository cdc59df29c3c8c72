"""Error analysis of tactile localisation and of orientation from touch (Sec. 3.3, 4.2).

Simulated contacts (:func:`random_contacts`) are rendered through the forward model and the
read-out chain (:mod:`tactstiff.tactile.sensor`) and located
(:mod:`tactstiff.tactile.localisation`): :func:`localisation_errors`,
:func:`contact_angle_sigma_deg`, :func:`orientation_error_from_touch`,
:func:`scheme_comparison`; the bound of the touch error, a stated percentile with its bootstrap
interval (:func:`touch_error_bound`, used by the insertion budget, the scheme table and the
claims); the error of every scheme vs the true position
(:func:`error_vs_position`) and vs threshold, force and noise (:func:`error_sweeps`); the
plain centroid's periodic bias, simulated (:func:`centroid_bias_model`) and in closed form
(:func:`centroid_bias_closed_form`), and its noise (:func:`centroid_noise_std`).

Every ``model``, ``array`` or ``fingertip`` argument left out (None) is the setup in force's
(:func:`tactstiff.setup.current`), read at call time. So is ``TILT_HALF_RANGE_DEG``, the default
tilt half-range of :func:`orientation_error_from_touch`: the friction bound of the hand in force
(eqs 1-2; the paper's 10 deg of Sec. 5.1), :func:`default_tilt_half_range_deg`; the module
attribute is computed on each access.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache
from math import erf, sqrt
from typing import TYPE_CHECKING, Any

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from .. import validation as v
from ..codegen import NumericFunction, lambdify_one
from ..params import MM, Fingertip, TactileArray
from ..params import TactileModel as _Model
from ..setup import Setup, current, per_setup, using
from .localisation import (
    SCHEMES,
    ContactEstimate,
    check_frame,
    locate,
    locate_centroid,
)
from .sensor import (
    MAX_ARRAY_SIDE,
    MAX_POSITION_MM,
    RNG,
    TactileSensor,
    angle_to_arc_mm,
    arc_to_angle_deg,
    as_generator,
    check_array,
    check_contact_force,
    check_contacts,
    check_fingertip,
    check_frame_count,
    check_instance,
    check_model,
    check_position,
    check_scalar,
    default_sensor,
    derivation,
    element_centres_mm,
    hertz_half_width_mm,
    max_contact_force_n,
    render_frame,
)

ARC_HALF_RANGE_MM = 6.0
"""Default arc half-range of :func:`random_contacts`, mm (a pitch inside the +-8 mm rows)."""

AXIAL_HALF_RANGE_MM = 2.0
"""Default axial half-range of :func:`random_contacts`, mm (the 10 mm strip stays on the array)."""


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


def __getattr__(name: str) -> Any:
    # TILT_HALF_RANGE_DEG follows the setup in force: it is computed on access, not at import
    if name == "TILT_HALF_RANGE_DEG":
        return default_tilt_half_range_deg()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


if TYPE_CHECKING:
    TILT_HALF_RANGE_DEG: float

MAX_CONTACTS = 10**6
"""Most simulated contacts (or grasps) per call: 10^6 frames of the 8 x 8 array are 512 MB."""

MAX_SEED = 2**63 - 4
"""Largest ``seed`` accepted (a 64-bit seed; :func:`error_sweeps` also seeds ``seed + 3``)."""

MIN_BIAS_FORCE_N = 1e-12
"""Smallest force of :func:`centroid_bias_model`, N (a smaller one underflows the frame)."""

MAX_BOOT_DRAWS = 5 * 10**7
"""Most exponential draws of :func:`touch_error_bound`'s bootstrap (400 MB: memory)."""


def _count(name: str, value: object, high: int = MAX_CONTACTS) -> int:
    return v.integer(name, value, 1, high, why="memory")


def _seed(name: str, value: object) -> int:
    return v.integer(name, value, 0, MAX_SEED, why="a 64-bit seed")


def _half_range(name: str, value: object) -> float:
    check_scalar(name, value)
    # + 0.0: a half-range of -0.0 is 0 (Generator.uniform refuses the range [0, -0])
    return float(v.in_closed_interval(name, value, 0.0, MAX_POSITION_MM)) + 0.0


def _optional_force(name: str, value: object, default: float, model=None) -> float:
    """``value`` checked as a contact force (``model`` None: the setup in force's), or
    ``default`` if None."""
    if value is None:
        return default
    check_scalar(name, value)
    return float(check_contact_force(name, value, model))


def _nan_rms(x: np.ndarray) -> float:
    """``sqrt(nanmean(x^2))``; NaN (and no warning) when every entry is NaN."""
    return np.sqrt(np.nanmean(x**2)) if (~np.isnan(x)).any() else np.nan


def _nan_worst(x: np.ndarray) -> float:
    """``nanmax(|x|)``; NaN (and no warning) when every entry is NaN."""
    return np.nanmax(np.abs(x)) if (~np.isnan(x)).any() else np.nan


# --- error analysis -------------------------------------------------------------------------


@dataclass(frozen=True)
class LocalisationErrors:
    """Estimate minus truth for a batch of contacts (NaN where not found), mm."""

    arc_mm: np.ndarray
    axial_mm: np.ndarray
    found: np.ndarray


def random_contacts(
    n: int,
    rng: RNG = 0,
    *,
    arc_half_range_mm: float = ARC_HALF_RANGE_MM,
    axial_half_range_mm: float = AXIAL_HALF_RANGE_MM,
    force_n: float | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``n`` contacts uniform over the array: arc in +-6 mm, axial in +-2 mm, nominal force.

    The default ranges keep the contact at least a pitch inside the array (rows span +-8 mm;
    the 10 mm strip's ends stay 1 mm inside the +-8 mm columns); the edge effects beyond are
    shown separately (notebook 03). Returns ``(arc_mm, axial_mm, force_n)``, each ``(n,)``.

    Parameters
    ----------
    n : int
        Number of contacts, 1 to :data:`MAX_CONTACTS` (memory).
    rng : numpy.random.Generator, int or None
        Source of the positions (an int seed >= 0).
    arc_half_range_mm, axial_half_range_mm : float
        Half-ranges, mm, in [0, 1000].
    force_n : float, optional
        The force of every contact, N, in [0, the Hertz limit
        :func:`~tactstiff.tactile.sensor.max_contact_force_n`] (default the nominal force of
        the setup in force, :func:`tactstiff.setup.current`).
    """
    gen = as_generator(rng)
    n = _count("n", n)
    arc_half = _half_range("arc_half_range_mm", arc_half_range_mm)
    axial_half = _half_range("axial_half_range_mm", axial_half_range_mm)
    force = _optional_force("force_n", force_n, current().tactile_model.nominal_force)
    arc = gen.uniform(-arc_half, arc_half, n)
    axial = gen.uniform(-axial_half, axial_half, n)
    return arc, axial, np.full(n, force)


def localisation_errors(
    arc_mm: ArrayLike,
    axial_mm: ArrayLike,
    force_n: ArrayLike,
    *,
    scheme: str = "thresholded_centroid",
    noise: bool = True,
    rng: RNG = None,
    sensor: TactileSensor | None = None,
    model: _Model | None = None,
    **locate_kwargs,
) -> LocalisationErrors:
    """Render frames of the given contacts, locate them, return estimate minus truth, mm.

    Parameters
    ----------
    arc_mm, axial_mm, force_n : float or array_like
        The contacts, as in :func:`~tactstiff.tactile.sensor.render_frame` (positions within
        +-1000 mm, forces in [0, the Hertz limit, 41 N], broadcast together; at most
        :data:`MAX_CONTACTS`).
    scheme : str
        One of :data:`~tactstiff.tactile.localisation.SCHEMES`.
    noise, rng, sensor, model
        As in :func:`~tactstiff.tactile.sensor.render_frame` (``model`` default: the setup in
        force, :func:`tactstiff.setup.current`; the array is the setup in force's).

    Returns
    -------
    LocalisationErrors
        Arrays of shape ``(N,)`` (the broadcast contacts, raveled); NaN where not found.
    """
    s = current()
    model = s.tactile_model if model is None else model
    v.one_of("scheme", scheme, SCHEMES)
    arc, axial, _, _ = check_contacts(arc_mm, axial_mm, force_n, s.tactile_array, model)
    frames = render_frame(
        arc_mm, axial_mm, force_n, noise=noise, rng=rng, sensor=sensor, model=model
    )
    est = locate(frames, scheme, model=model, **locate_kwargs)
    return LocalisationErrors(
        est.arc_mm - arc, est.axial_mm - axial, np.atleast_1d(np.asarray(est.found))
    )


def contact_angle_sigma_deg(n: int = 4000, seed: int = 0) -> float:
    """RMS contact-angle error of the paper's thresholded centroid with read-out noise, deg.

    A Monte Carlo (Sec. 4.2): ``n`` contacts of :func:`random_contacts` (seed ``seed``) are
    rendered with the full read-out chain (noise seed ``seed + 1``) and located by the
    thresholded centroid; the RMS arc error becomes an angle, ``arc / R_s``
    (:func:`~tactstiff.tactile.sensor.arc_to_angle_deg`). Pass it as ``angle_sigma_deg`` of
    :func:`~tactstiff.tactile.localisation.orientation_from_touch` for the model's per-finger
    uncertainty. For the setup in force (:func:`tactstiff.setup.current`); cached per
    ``(setup, n, seed)``; about a second at the default 4000 contacts.

    Parameters
    ----------
    n : int
        Number of simulated contacts, 1 to :data:`MAX_CONTACTS`.
    seed : int
        Seed of the contacts, 0 to :data:`MAX_SEED`; the read-out noise uses ``seed + 1``.

    Returns
    -------
    float
        RMS error of the sensed contact angle, degrees.
    """
    return _contact_angle_sigma_deg(current(), _count("n", n), _seed("seed", seed))


@cache
def _contact_angle_sigma_deg(setup: Setup, n: int, seed: int) -> float:
    # keyed by the setup explicitly (not per_setup): the cache_info of a plain cache is public
    with using(setup):
        err = localisation_errors(
            *random_contacts(n, rng=seed), scheme="thresholded_centroid", noise=True, rng=seed + 1
        )
        return float(arc_to_angle_deg(_nan_rms(err.arc_mm)))


contact_angle_sigma_deg.cache_info = _contact_angle_sigma_deg.cache_info  # type: ignore[attr-defined]
contact_angle_sigma_deg.cache_clear = _contact_angle_sigma_deg.cache_clear  # type: ignore[attr-defined]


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
    n = _count("n", n)
    check_scalar("tilt_half_range_deg", tilt_half_range_deg)
    half = float(v.in_open_interval("tilt_half_range_deg", tilt_half_range_deg, 0.0, 45.0))
    axial_half_range_mm = _half_range("axial_half_range_mm", axial_half_range_mm)
    force = _optional_force("force_n", force_n, model.nominal_force, model)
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
    n_boot = _count("n_boot", n_boot, MAX_BOOT_DRAWS)
    seed = _seed("seed", seed)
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


COMPARED = (
    ("centroid", "centroid", {}),
    ("thresholded_centroid", "thresholded_centroid", {}),
    ("thresholded_centroid_unsubtracted", "thresholded_centroid", {"subtract": False}),
    ("peak", "peak", {}),
    ("fit", "fit", {}),
)
"""Rows of :func:`scheme_comparison`: (label, scheme, keyword arguments)."""


def scheme_comparison(
    n: int = 4000, rng: RNG = 0, *, force_n: float | None = None, model: _Model | None = None
) -> dict[str, list]:
    """RMS and worst localisation and tilt error of every scheme, with and without noise.

    The same ``n`` contacts (:func:`random_contacts`) are used for every scheme (rows of
    :data:`COMPARED`); the tilt columns come from :func:`orientation_error_from_touch` with
    the same ``n`` and one seed for every scheme.

    Parameters
    ----------
    n : int
        Number of contacts (and of grasps), 1 to :data:`MAX_CONTACTS`.
    rng : numpy.random.Generator, int or None
        Source of the contacts and the noise seeds (an int seed >= 0).
    force_n : float, optional
        Contact force, N, in [0, the Hertz limit
        :func:`~tactstiff.tactile.sensor.max_contact_force_n`] (default ``model.nominal_force``).
    model : TactileModel, optional
        The sensor's model (default: the setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    dict of lists
        Columns ``scheme, noise, rms_arc_mm, worst_arc_mm, rms_axial_mm, worst_axial_mm,
        rms_tilt_deg, worst_tilt_deg, found_fraction``, one row per (scheme, noise)
        (``2 * len(COMPARED)`` rows); the error columns are NaN where nothing was found.
    """
    model = current().tactile_model if model is None else model
    check_model(model)
    gen = as_generator(rng)
    arc, axial, force = random_contacts(n, gen, force_n=force_n)
    seeds = [int(s) for s in gen.integers(0, 2**32, size=2)]
    table = {
        k: []
        for k in (
            "scheme",
            "noise",
            "rms_arc_mm",
            "worst_arc_mm",
            "rms_axial_mm",
            "worst_axial_mm",
            "rms_tilt_deg",
            "worst_tilt_deg",
            "found_fraction",
        )
    }
    frames = {
        False: render_frame(arc, axial, force, noise=False, model=model),
        True: render_frame(arc, axial, force, noise=True, rng=seeds[0], model=model),
    }
    for noisy in (False, True):
        for label, scheme, kwargs in COMPARED:
            est = locate(frames[noisy], scheme, model=model, **kwargs)
            ea, ex = est.arc_mm - arc, est.axial_mm - axial
            tilt = orientation_error_from_touch(
                scheme, noisy, n, seeds[1], force_n=force_n, model=model, **kwargs
            )
            for key, value in (
                ("scheme", label),
                ("noise", noisy),
                ("rms_arc_mm", _nan_rms(ea)),
                ("worst_arc_mm", _nan_worst(ea)),
                ("rms_axial_mm", _nan_rms(ex)),
                ("worst_axial_mm", _nan_worst(ex)),
                ("rms_tilt_deg", tilt.rms_deg),
                ("worst_tilt_deg", tilt.worst_deg),
                ("found_fraction", float(np.mean(est.found))),
            ):
                table[key].append(value)
    return table


# --- error vs position, threshold, force and noise -------------------------------------------


def _rms_arc(est: ContactEstimate, arc_mm: np.ndarray) -> float:
    """RMS arc error of an estimate over the found contacts, mm (NaN if none is found)."""
    return float(_nan_rms(est.arc_mm - arc_mm))


@dataclass(frozen=True)
class PositionErrors:
    """Localisation error of every scheme vs the true contact position (Sec. 4.2).

    Attributes
    ----------
    position_mm : numpy.ndarray
        True position along the swept coordinate, mm from the array centre, shape ``(P,)``.
    sweeps : tuple of str
        The swept coordinate of each sweep, ``("arc", "axial")``.
    schemes : tuple of str
        Labels of :data:`COMPARED`, in its order.
    noiseless_error_mm : numpy.ndarray
        Estimate minus truth from noiseless frames (sub-pitch bias and edge effects), mm,
        shape ``(len(sweeps), len(schemes), P)``; NaN where not found.
    noisy_rms_mm : numpy.ndarray
        RMS error over ``n_noisy`` frames with read-out noise per position, mm, same shape.
    fixed_mm : float
        The coordinate held fixed in each sweep (the axial position in the arc sweep and the
        arc in the axial sweep), mm.
    force_n : float
        Contact force, N.
    n_noisy : int
        Noisy frames per position.
    """

    position_mm: np.ndarray
    sweeps: tuple[str, ...]
    schemes: tuple[str, ...]
    noiseless_error_mm: np.ndarray
    noisy_rms_mm: np.ndarray
    fixed_mm: float
    force_n: float
    n_noisy: int


def error_vs_position(
    n_noisy: int = 300,
    rng: RNG = 0,
    *,
    position_mm: ArrayLike | None = None,
    fixed_mm: float = 0.3,
    force_n: float | None = None,
    model: _Model | None = None,
) -> PositionErrors:
    """Error of every scheme (:data:`COMPARED`) vs true position, across and past the array.

    Two sweeps (Sec. 4.2): the arc at axial ``fixed_mm``, then the axial position at arc
    ``fixed_mm``. Each renders one noiseless frame per position and ``n_noisy`` frames with
    the read-out chain (finger 1's sensor), the noise drawn from ``rng`` in that order (arc
    sweep first).

    Parameters
    ----------
    n_noisy : int
        Noisy frames per position, >= 1; ``n_noisy`` times the number of positions at most
        :data:`MAX_CONTACTS` (memory).
    rng : numpy.random.Generator, int or None
        Source of the read-out noise (default seed 0).
    position_mm : float or array_like, optional
        True positions, mm, a scalar or 1-d, within +-1000 mm (default 145 points over +-9 mm:
        past the +-8 mm array).
    fixed_mm : float
        The other coordinate, mm, within +-1000 mm.
    force_n : float, optional
        Contact force, N, in [0, the Hertz limit
        :func:`~tactstiff.tactile.sensor.max_contact_force_n`] (default ``model.nominal_force``).
    model : TactileModel, optional
        The sensor's model (default: the setup in force, :func:`tactstiff.setup.current`; the
        array is the setup in force's).

    Returns
    -------
    PositionErrors
        Errors of shape ``(2, len(COMPARED), P)``; NaN where not found (the noisy RMS: where no
        frame at that position is found).
    """
    s = current()
    model = s.tactile_model if model is None else model
    check_model(model)
    gen = as_generator(rng)
    n_noisy = _count("n_noisy", n_noisy)
    force = _optional_force("force_n", force_n, model.nominal_force, model)
    check_scalar("fixed_mm", fixed_mm)
    check_position("fixed_mm", fixed_mm)
    if position_mm is None:
        pos = np.linspace(-9.0, 9.0, 145)
    else:
        pos = np.atleast_1d(check_position("position_mm", position_mm))
        if pos.ndim != 1 or pos.size == 0:
            raise ValueError(
                f"position_mm must be a number or a non-empty 1-d array (got shape {pos.shape})"
            )
    check_frame_count("position_mm and n_noisy", pos.size * n_noisy, s.tactile_array)
    sweeps = ("arc", "axial")
    shape = (len(sweeps), len(COMPARED), pos.size)
    noiseless, noisy_rms = np.empty(shape), np.empty(shape)
    for i, sweep in enumerate(sweeps):
        arc, axial = (pos, fixed_mm) if sweep == "arc" else (fixed_mm, pos)
        ideal = render_frame(arc, axial, force, noise=False, model=model)
        rep = np.repeat(pos, n_noisy)
        arc, axial = (rep, fixed_mm) if sweep == "arc" else (fixed_mm, rep)
        noisy = render_frame(arc, axial, force, rng=gen, model=model)
        for j, (_, scheme, kw) in enumerate(COMPARED):
            e0 = getattr(locate(ideal, scheme, model=model, **kw), f"{sweep}_mm") - pos
            en = getattr(locate(noisy, scheme, model=model, **kw), f"{sweep}_mm") - rep
            noiseless[i, j] = e0
            noisy_rms[i, j] = _nan_rms_rows(en.reshape(pos.size, n_noisy))
    return PositionErrors(
        position_mm=pos,
        sweeps=sweeps,
        schemes=tuple(label for label, _, _ in COMPARED),
        noiseless_error_mm=noiseless,
        noisy_rms_mm=noisy_rms,
        fixed_mm=float(fixed_mm),
        force_n=force,
        n_noisy=n_noisy,
    )


def _nan_rms_rows(x: np.ndarray) -> np.ndarray:
    """``sqrt(nanmean(x^2, axis=1))``; NaN (and no warning) for a row of NaN only."""
    out = np.full(x.shape[0], np.nan)
    some = (~np.isnan(x)).any(axis=1)
    if some.all():
        return np.sqrt(np.nanmean(x**2, axis=1))
    out[some] = np.sqrt(np.nanmean(x[some] ** 2, axis=1))
    return out


@dataclass(frozen=True)
class ErrorSweeps:
    """RMS arc error with read-out noise vs threshold, contact force and noise (Sec. 4.2).

    All over the same ``n`` contacts of :func:`random_contacts`.

    Attributes
    ----------
    threshold : numpy.ndarray
        Thresholds of the thresholded centroid, fraction of the peak element, ``(T,)``.
    threshold_schemes : tuple of str
        Rows of ``threshold_rms_mm``: ``("thresholded_centroid",
        "thresholded_centroid_unsubtracted")`` (threshold subtracted, not subtracted).
    threshold_rms_mm : numpy.ndarray
        RMS arc error, mm, ``(2, T)``, at the nominal force and noise.
    schemes : tuple of str
        Labels of :data:`COMPARED` (rows of ``force_rms_mm`` and ``noise_rms_mm``).
    force_n : numpy.ndarray
        Contact forces, N, ``(F,)``.
    force_rms_mm : numpy.ndarray
        RMS arc error per scheme and force, mm, ``(len(schemes), F)``.
    hertz_half_width_mm : numpy.ndarray
        Hertz half-width ``b`` at each force, mm, ``(F,)``.
    noise_counts : numpy.ndarray
        Read-out noise levels, ADC counts rms, ``(L,)``.
    noise_rms_mm : numpy.ndarray
        RMS arc error per scheme and noise level, mm, ``(len(schemes), L)``, at the nominal
        force (each level has its own calibrated sensor).
    default_threshold : float
        ``model.threshold``, the paper's value.
    n : int
        Number of contacts.
    """

    threshold: np.ndarray
    threshold_schemes: tuple[str, ...]
    threshold_rms_mm: np.ndarray
    schemes: tuple[str, ...]
    force_n: np.ndarray
    force_rms_mm: np.ndarray
    hertz_half_width_mm: np.ndarray
    noise_counts: np.ndarray
    noise_rms_mm: np.ndarray
    default_threshold: float
    n: int


def error_sweeps(n: int = 3000, seed: int = 0, *, model: _Model | None = None) -> ErrorSweeps:
    """RMS arc error of the schemes vs threshold, grasp force and read-out noise (Sec. 4.2).

    ``n`` contacts of :func:`random_contacts` (seed ``seed``; arc +-6 mm, axial +-2 mm) are
    rendered with the read-out chain: at the nominal force (noise seed ``seed + 1``) for 37
    thresholds in [0, 0.9] of the thresholded centroid with and without subtraction; at 14
    forces over 0.6-10 N (noise seed ``seed + 2`` each) and at 7 noise levels over 0-8
    counts (noise seed ``seed + 3`` each) for every scheme of :data:`COMPARED`.

    Parameters
    ----------
    n : int
        Number of contacts, 1 to :data:`MAX_CONTACTS` // 22 (memory: the 22 noisy stacks of
        ``n`` frames are held at once).
    seed : int
        Seed of the contacts, 0 to :data:`MAX_SEED`; the noise seeds follow from it.
    model : TactileModel, optional
        The sensor's model (default: the setup in force, :func:`tactstiff.setup.current`).

    Returns
    -------
    ErrorSweeps
    """
    model = current().tactile_model if model is None else model
    check_model(model)
    n = _count("n", n, MAX_CONTACTS // 22)
    seed = _seed("seed", seed)
    arc, axial, _ = random_contacts(n, seed)

    def rms(frames: np.ndarray, scheme: str, **kwargs) -> float:
        return _rms_arc(locate(frames, scheme, **kwargs), arc)

    noisy = render_frame(arc, axial, model.nominal_force, rng=seed + 1, model=model)
    thresholds = np.linspace(0.0, 0.9, 37)
    threshold_rms = [
        [
            rms(noisy, "thresholded_centroid", threshold=t, subtract=sub, model=model)
            for t in thresholds
        ]
        for sub in (True, False)
    ]
    forces = np.geomspace(0.6, 10.0, 14)
    frames_f = [render_frame(arc, axial, f, rng=seed + 2, model=model) for f in forces]
    levels = np.array([0.0, 0.5, 1.0, 2.0, 3.0, 5.0, 8.0])
    models = [replace(model, noise_counts=float(level)) for level in levels]
    frames_n = [render_frame(arc, axial, m.nominal_force, rng=seed + 3, model=m) for m in models]
    force_rms = [
        [rms(fr, scheme, model=model, **kw) for fr in frames_f] for _, scheme, kw in COMPARED
    ]
    noise_rms = [
        [rms(fr, scheme, model=m, **kw) for m, fr in zip(models, frames_n, strict=True)]
        for _, scheme, kw in COMPARED
    ]
    return ErrorSweeps(
        threshold=thresholds,
        threshold_schemes=("thresholded_centroid", "thresholded_centroid_unsubtracted"),
        threshold_rms_mm=np.array(threshold_rms),
        schemes=tuple(label for label, _, _ in COMPARED),
        force_n=forces,
        force_rms_mm=np.array(force_rms),
        hertz_half_width_mm=np.asarray(hertz_half_width_mm(forces, model), dtype=float),
        noise_counts=levels,
        noise_rms_mm=np.array(noise_rms),
        default_threshold=float(model.threshold),
        n=int(n),
    )


@cache
def _bias_numeric(area: bool, hertz: bool) -> NumericFunction:
    """The centroid bias ``(1/pi) G'(1/p) sin(2 pi s0 / p)`` for one choice of ``G``, numeric.

    ``G = k^`` times ``P^`` (Hertz profile, ``hertz``) times ``B^`` (element box, ``area``):
    :attr:`~tactstiff.tactile.sensor.TactileDerivation.centroid_bias` with the factors that
    vanish for a line load or point sampling dropped.
    """
    dv = derivation()
    g = dv.kernel_ft
    if hertz:
        g = g * dv.pressure_ft
    if area:
        g = g * dv.element_ft
    expr = sp.diff(g, dv.f).subs(dv.f, 1 / dv.p) / sp.pi * sp.sin(2 * sp.pi * dv.s0 / dv.p)
    return lambdify_one(
        "centroid_bias",
        expr,
        {"s0": dv.s0, "z": dv.z, "p": dv.p, "w": dv.w, "b": dv.b},
        "(1/pi) G'(1/p) sin(2 pi s0 / p), first-harmonic centroid bias (Sec. 4.2)",
        modules=("scipy", "numpy"),
    )


def centroid_bias_closed_form(
    offset_mm: ArrayLike,
    force_n: float = 0.0,
    *,
    point_sampling: bool = False,
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> float | np.ndarray:
    """First-harmonic periodic bias of the plain centroid on an infinite array, mm.

    Poisson summation gives ``x_hat - x0 ~ (1/pi) G'(1/p) sin(2 pi s0 / p)``, ``G`` the
    Fourier transform of (Flamant kernel * Hertz profile * element box) and ``s0`` the
    contact's offset from the nearest element centre (:attr:`TactileDerivation.centroid_bias`).
    For a point load sampled at points this is ``-(4 pi z^2/p) exp(-2 pi z/p) sin(2 pi s0/p)``.

    Parameters
    ----------
    offset_mm : float or array_like
        Contact offset from an element centre, mm, within +-1000 mm (the result has its
        shape).
    force_n : float
        Contact force, N, in [0, the Hertz limit
        :func:`~tactstiff.tactile.sensor.max_contact_force_n`]; sets the Hertz half-width (0:
        line load).
    point_sampling : bool
        Elements read the stress at their centre (True) or integrate it over
        ``model.element_width`` (False, the model of :func:`render_frame`).
    model, array, fingertip : TactileModel, TactileArray, Fingertip, optional
        The sensor, the array (its pitch) and the tip (its cover); default: the setup in
        force (:func:`tactstiff.setup.current`).
    """
    s = current()
    model = s.tactile_model if model is None else model
    array = s.tactile_array if array is None else array
    fingertip = s.fingertip if fingertip is None else fingertip
    s0 = check_position("offset_mm", offset_mm)
    check_scalar("force_n", force_n)
    point_sampling = v.flag("point_sampling", point_sampling)
    check_model(model)
    check_array(array)
    check_fingertip(fingertip)
    b = float(hertz_half_width_mm(force_n, model, fingertip))
    w = 0.0 if point_sampling else model.element_width / MM
    func = _bias_numeric(w > 0, b > 0)
    z, p = fingertip.cover_thickness / MM, array.pitch / MM
    bias = func(s0=s0, z=z, p=p, w=w, b=b)
    return v.scalar_or_array(np.asarray(bias, dtype=float) * np.ones_like(s0))


def centroid_bias_model(
    offset_mm: ArrayLike,
    force_n: float = 0.0,
    *,
    point_sampling: bool = False,
    rows: int = 201,
    model: _Model | None = None,
    array: TactileArray | None = None,
) -> float | np.ndarray:
    """Plain-centroid bias of the forward model on a long array, noiseless, mm (Sec. 4.2).

    The simulated counterpart of :func:`centroid_bias_closed_form`: the contact at arc
    ``offset_mm`` (axial 0) is rendered without noise (:func:`render_frame`) on ``array``
    with ``rows`` rows (201: no edge effect near the centre) and located by the plain
    centroid with no detection threshold; the result is estimate minus truth.

    Parameters
    ----------
    offset_mm : float or array_like
        Contact offset from the centre element's centre, mm, within +-1000 mm (the result has
        its shape).
    force_n : float
        Contact force, N, in [:data:`MIN_BIAS_FORCE_N`, the Hertz limit] (a tiny force
        approximates a line load; zero reads nothing).
    point_sampling : bool
        Elements read the stress at their centre (``element_width`` 0) or integrate it over
        ``model.element_width`` (False).
    rows : int
        Number of rows of the long array, 1 to
        :data:`~tactstiff.tactile.sensor.MAX_ARRAY_SIDE`.
    model, array : TactileModel, TactileArray, optional
        The sensor and the array lengthened to ``rows`` (default: the setup in force,
        :func:`tactstiff.setup.current`; so is the tip).
    """
    s = current()
    model = s.tactile_model if model is None else model
    array = s.tactile_array if array is None else array
    check_scalar("force_n", force_n)
    v.in_closed_interval("force_n", force_n, MIN_BIAS_FORCE_N, max_contact_force_n(model))
    point_sampling = v.flag("point_sampling", point_sampling)
    check_model(model)
    check_array(array)
    wide = replace(array, rows=v.integer("rows", rows, 1, MAX_ARRAY_SIDE, why="memory"))
    check_array(wide)
    line = replace(model, detection_force=0.0)
    if point_sampling:
        line = replace(line, element_width=0.0)
    x0 = check_position("offset_mm", offset_mm)
    check_frame_count("offset_mm", x0.size, wide)
    frames = render_frame(x0, 0.0, force_n, noise=False, model=line, array=wide)
    arc = locate_centroid(frames, model=line, array=wide).arc_mm
    return v.scalar_or_array(arc - x0 if x0.ndim == 0 else (arc - x0.ravel()).reshape(x0.shape))


def centroid_noise_std(
    frame: ArrayLike, sensor: TactileSensor | None = None, *, array: TactileArray | None = None
) -> tuple[float, float]:
    """Linearised standard deviation of the plain centroid from read-out noise, mm.

    ``var(x_hat) = sum sigma_i^2 (x_i - x_hat)^2 / (sum f_i)^2`` with the per-element noise
    ``sigma_i = sqrt(noise^2 + 1/12) / (g_i S)`` in N (read-out noise plus quantisation, divided
    by the calibrated gain).

    Parameters
    ----------
    frame : array_like
        Mean (noise-free) calibrated frame, ``(rows, cols)``, elements within +-1e6 N, total
        above the sensor model's ``detection_force`` (a contact).
    sensor : TactileSensor, optional
        Default :func:`default_sensor` (finger 1, the model of the setup in force); its frame
        shape must be ``array``'s.
    array : TactileArray, optional
        Default: the setup in force (:func:`tactstiff.setup.current`).

    Returns
    -------
    (float, float)
        Standard deviations of the arc and axial estimates, mm.
    """
    s = current()
    array = s.tactile_array if array is None else array
    f = check_frame(frame, array)
    if f.ndim != 2:
        raise ValueError(f"frame must be one ({array.rows}, {array.cols}) frame (got {f.shape})")
    if sensor is None:
        sensor = default_sensor(1, s.tactile_model, array)
    else:
        check_instance("sensor", sensor, TactileSensor)
        if sensor.gain_estimate.shape != f.shape:
            raise ValueError(
                f"sensor (frame shape {sensor.gain_estimate.shape}) does not match frame "
                f"(shape {f.shape})"
            )
    m = sensor.model
    sigma2 = (m.noise_counts**2 + 1 / 12) / (sensor.gain_estimate * m.counts_per_newton) ** 2
    rows_mm, cols_mm = element_centres_mm(array)
    total = f.sum()
    if not total > m.detection_force:
        raise ValueError(
            f"frame must hold a contact: its total force must exceed the detection force "
            f"{m.detection_force:g} N (got {total:g})"
        )
    arc = (f.sum(axis=1) @ rows_mm) / total
    axial = (f.sum(axis=0) @ cols_mm) / total
    var_arc = np.sum(sigma2 * (rows_mm[:, None] - arc) ** 2) / total**2
    var_axial = np.sum(sigma2 * (cols_mm[None, :] - axial) ** 2) / total**2
    return float(np.sqrt(var_arc)), float(np.sqrt(var_axial))
