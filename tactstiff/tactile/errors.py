"""Localisation error studies of the tactile array (Sec. 4.2).

Simulated contacts (:func:`~.trials.random_contacts`) are rendered through the forward model and
the read-out chain (:mod:`.sensor`) and located (:mod:`.localisation`): estimate minus truth
(:func:`localisation_errors`), the RMS contact-angle error of the paper's thresholded centroid
(:func:`contact_angle_sigma_deg`), every scheme side by side with the tilt error of
:mod:`.touch` (:data:`COMPARED`, :func:`scheme_comparison`), and the error of every scheme vs
the true position (:func:`error_vs_position`) and vs threshold, force and noise
(:func:`error_sweeps`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache

import numpy as np
from numpy.typing import ArrayLike

from .. import validation as v
from ..params import TactileModel as _Model
from ..setup import Setup, current, using
from .checks import (
    RNG,
    as_generator,
    check_contacts,
    check_frame_count,
    check_model,
    check_position,
    check_scalar,
)
from .forward import arc_to_angle_deg, hertz_half_width_mm
from .localisation import SCHEMES, ContactEstimate, locate
from .sensor import TactileSensor, render_frame
from .touch import orientation_error_from_touch
from .trials import (
    MAX_CONTACTS,
    check_count,
    check_optional_force,
    check_seed,
    random_contacts,
)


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
    return _contact_angle_sigma_deg(current(), check_count("n", n), check_seed("seed", seed))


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
    n_noisy = check_count("n_noisy", n_noisy)
    force = check_optional_force("force_n", force_n, model.nominal_force, model)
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
    n = check_count("n", n, MAX_CONTACTS // 22)
    seed = check_seed("seed", seed)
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
