"""Error analysis of tactile localisation and of orientation from touch (Sec. 3.3, 4.2).

Simulated contacts (:func:`random_contacts`) are rendered through the forward model and the
read-out chain (:mod:`tactstiff.tactile.sensor`) and located
(:mod:`tactstiff.tactile.localisation`): :func:`localisation_errors`,
:func:`orientation_error_from_touch`, :func:`scheme_comparison`; closed forms for the plain
centroid's periodic bias (:func:`centroid_bias_closed_form`) and its noise
(:func:`centroid_noise_std`).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from .. import validation as v
from ..params import FINGERTIP, MM, TACTILE_ARRAY, TACTILE_MODEL, Fingertip, TactileArray
from ..params import TactileModel as _Model
from .localisation import _check_frame, locate
from .sensor import (
    TactileSensor,
    _generator,
    default_sensor,
    derivation,
    element_centres_mm,
    hertz_half_width_mm,
    render_frame,
)

# --- error analysis -------------------------------------------------------------------------


@dataclass(frozen=True)
class LocalisationErrors:
    """Estimate minus truth for a batch of contacts (NaN where not found), mm."""

    arc_mm: np.ndarray
    axial_mm: np.ndarray
    found: np.ndarray


def random_contacts(n: int, rng=0, *, arc_half_range_mm: float = 6.0,
                    axial_half_range_mm: float = 2.0, force_n: float | None = None):  # fmt: skip
    """``n`` contacts uniform over the array: arc in +-6 mm, axial in +-2 mm, nominal force.

    The default ranges keep the contact at least a pitch inside the array (rows span +-8 mm;
    the 10 mm strip's ends stay 1 mm inside the +-8 mm columns); the edge effects beyond are
    shown separately (notebook 03). Returns ``(arc_mm, axial_mm, force_n)``.
    """
    gen = _generator(rng)
    n = int(v.positive("n", n))
    force = TACTILE_MODEL.nominal_force if force_n is None else force_n
    arc = gen.uniform(-arc_half_range_mm, arc_half_range_mm, n)
    axial = gen.uniform(-axial_half_range_mm, axial_half_range_mm, n)
    return arc, axial, np.full(n, force)


def localisation_errors(
    arc_mm,
    axial_mm,
    force_n,
    *,
    scheme: str = "thresholded_centroid",
    noise: bool = True,
    rng=None,
    sensor: TactileSensor | None = None,
    model: _Model = TACTILE_MODEL,
    **locate_kwargs,
) -> LocalisationErrors:
    """Render frames of the given contacts, locate them, return estimate minus truth, mm."""
    arc, axial, _ = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in
                                          (arc_mm, axial_mm, force_n)))  # fmt: skip
    frames = render_frame(arc_mm, axial_mm, force_n, noise=noise, rng=rng, sensor=sensor,
                          model=model)  # fmt: skip
    est = locate(frames, scheme, model=model, **locate_kwargs)
    return LocalisationErrors(est.arc_mm - arc.ravel(), est.axial_mm - axial.ravel(), est.found)


@cache
def _default_angle_sigma_deg() -> float:
    """RMS contact-angle error of the paper's thresholded centroid with read-out noise, deg.

    The default ``angle_sigma_deg`` of
    :func:`~tactstiff.tactile.localisation.orientation_from_touch` (4000 random contacts).
    """
    err = localisation_errors(*random_contacts(4000, rng=0), scheme="thresholded_centroid",
                              noise=True, rng=1)  # fmt: skip
    return float(np.degrees(np.sqrt(np.nanmean(err.arc_mm**2)) * MM / FINGERTIP.sensor_radius))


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
    rng=0,
    *,
    tilt_half_range_deg: float = 10.0,
    axial_half_range_mm: float = 2.0,
    force_n: float | None = None,
    model: _Model = TACTILE_MODEL,
    **locate_kwargs,
) -> OrientationError:
    """Error of the tilt ``xi`` estimated from touch by both fingers (Sec. 3.3, 4.2).

    Each grasp has a tilt uniform in +-``tilt_half_range_deg`` (default 10 deg, the
    friction bound of Sec. 5.1), so both tips touch at angle ``xi`` (arc ``R_s xi``), at one
    random axial position. Each finger has its own sensor (:func:`default_sensor` 1 and 2)
    and independent read-out noise; :func:`orientation_from_touch` combines them.

    Parameters
    ----------
    scheme : str
        Localisation scheme (:data:`SCHEMES`).
    noise : bool
        Full read-out chain (True) or ideal frames.
    n : int
        Number of simulated grasps.
    rng : numpy.random.Generator or int
        Source of the grasps and the noise (default seed 0: reproducible numbers).
    force_n : float, optional
        Normal force at each tip, N (default ``model.nominal_force``).
    """
    gen = _generator(rng)
    n = int(v.positive("n", n))
    half = float(v.in_open_interval("tilt_half_range_deg", tilt_half_range_deg, 0.0, 30.0))
    force = model.nominal_force if force_n is None else float(v.nonnegative("force_n", force_n))
    xi = gen.uniform(-half, half, n)
    axial = gen.uniform(-axial_half_range_mm, axial_half_range_mm, n)
    arc = np.radians(xi) * FINGERTIP.sensor_radius / MM
    angles = []
    for finger in (1, 2):
        frames = render_frame(arc, axial, force, noise=noise, rng=gen,
                              sensor=default_sensor(finger, model), model=model)  # fmt: skip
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


COMPARED = (
    ("centroid", "centroid", {}),
    ("thresholded_centroid", "thresholded_centroid", {}),
    ("thresholded_centroid_unsubtracted", "thresholded_centroid", {"subtract": False}),
    ("peak", "peak", {}),
    ("fit", "fit", {}),
)
"""Rows of :func:`scheme_comparison`: (label, scheme, keyword arguments)."""


def scheme_comparison(n: int = 4000, rng=0, *, force_n: float | None = None,
                      model: _Model = TACTILE_MODEL) -> dict[str, list]:  # fmt: skip
    """RMS and worst localisation and tilt error of every scheme, with and without noise.

    The same ``n`` contacts (:func:`random_contacts`) are used for every scheme (rows of
    :data:`COMPARED`); the tilt columns come from :func:`orientation_error_from_touch` with
    the same ``n`` and one seed for every scheme.

    Returns
    -------
    dict of lists
        Columns ``scheme, noise, rms_arc_mm, worst_arc_mm, rms_axial_mm, worst_axial_mm,
        rms_tilt_deg, worst_tilt_deg, found_fraction``, one row per (scheme, noise).
    """
    gen = _generator(rng)
    arc, axial, force = random_contacts(n, gen, force_n=force_n)
    seeds = [int(s) for s in gen.integers(0, 2**32, size=2)]
    table = {k: [] for k in ("scheme", "noise", "rms_arc_mm", "worst_arc_mm", "rms_axial_mm",
                             "worst_axial_mm", "rms_tilt_deg", "worst_tilt_deg",
                             "found_fraction")}  # fmt: skip
    frames = {
        False: render_frame(arc, axial, force, noise=False, model=model),
        True: render_frame(arc, axial, force, noise=True, rng=seeds[0], model=model),
    }
    for noisy in (False, True):
        for label, scheme, kwargs in COMPARED:
            est = locate(frames[noisy], scheme, model=model, **kwargs)
            ea, ex = est.arc_mm - arc, est.axial_mm - axial
            tilt = orientation_error_from_touch(scheme, noisy, n, seeds[1], force_n=force_n,
                                                model=model, **kwargs)  # fmt: skip
            for key, value in (("scheme", label), ("noise", noisy),
                               ("rms_arc_mm", np.sqrt(np.nanmean(ea**2))),
                               ("worst_arc_mm", np.nanmax(np.abs(ea))),
                               ("rms_axial_mm", np.sqrt(np.nanmean(ex**2))),
                               ("worst_axial_mm", np.nanmax(np.abs(ex))),
                               ("rms_tilt_deg", tilt.rms_deg), ("worst_tilt_deg", tilt.worst_deg),
                               ("found_fraction", float(np.mean(est.found)))):  # fmt: skip
                table[key].append(value)
    return table


@cache
def _bias_numeric(area: bool, hertz: bool):
    """Lambdify the centroid bias ``(1/pi) G'(1/p) sin(2 pi s0 / p)`` for one choice of ``G``."""
    dv = derivation()
    g = dv.kernel_ft
    if hertz:
        g = g * dv.pressure_ft
    if area:
        g = g * dv.element_ft
    expr = sp.diff(g, dv.f).subs(dv.f, 1 / dv.p) / sp.pi * sp.sin(2 * sp.pi * dv.s0 / dv.p)
    return sp.lambdify((dv.s0, dv.z, dv.p, dv.w, dv.b), expr, ["scipy", "numpy"])


def centroid_bias_closed_form(offset_mm, force_n=0.0, *, point_sampling: bool = False,
                              model: _Model = TACTILE_MODEL, array: TactileArray = TACTILE_ARRAY,
                              fingertip: Fingertip = FINGERTIP):  # fmt: skip
    """First-harmonic periodic bias of the plain centroid on an infinite array, mm.

    Poisson summation gives ``x_hat - x0 ~ (1/pi) G'(1/p) sin(2 pi s0 / p)``, ``G`` the
    Fourier transform of (Flamant kernel * Hertz profile * element box) and ``s0`` the
    contact's offset from the nearest element centre (:attr:`TactileDerivation.centroid_bias`).
    For a point load sampled at points this is ``-(4 pi z^2/p) exp(-2 pi z/p) sin(2 pi s0/p)``.

    Parameters
    ----------
    offset_mm : float or array_like
        Contact offset from an element centre, mm.
    force_n : float
        Contact force, sets the Hertz half-width (0: line load).
    point_sampling : bool
        Elements read the stress at their centre (True) or integrate it over
        ``model.element_width`` (False, the model of :func:`render_frame`).
    """
    s0 = v.as_real("offset_mm", offset_mm)
    b = float(hertz_half_width_mm(force_n, model, fingertip))
    w = 0.0 if point_sampling else model.element_width / MM
    func = _bias_numeric(w > 0, b > 0)
    z, p = fingertip.cover_thickness / MM, array.pitch / MM
    return v.scalar_or_array(np.asarray(func(s0, z, p, w, b), dtype=float) * np.ones_like(s0))


def centroid_noise_std(frame, sensor: TactileSensor | None = None, *,
                       array: TactileArray = TACTILE_ARRAY):  # fmt: skip
    """Linearised standard deviation of the plain centroid from read-out noise, mm.

    ``var(x_hat) = sum sigma_i^2 (x_i - x_hat)^2 / (sum f_i)^2`` with the per-element noise
    ``sigma_i = sqrt(noise^2 + 1/12) / (g_i S)`` in N (read-out noise plus quantisation, divided
    by the calibrated gain).

    Parameters
    ----------
    frame : array_like
        Mean (noise-free) calibrated frame, ``(rows, cols)``.
    sensor : TactileSensor, optional
        Default :func:`default_sensor` (finger 1).

    Returns
    -------
    (float, float)
        Standard deviations of the arc and axial estimates, mm.
    """
    f = _check_frame(frame, array)
    if f.ndim != 2:
        raise ValueError(f"frame must be one ({array.rows}, {array.cols}) frame (got {f.shape})")
    sensor = default_sensor(1, TACTILE_MODEL, array) if sensor is None else sensor
    m = sensor.model
    sigma2 = (m.noise_counts**2 + 1 / 12) / (sensor.gain_estimate * m.counts_per_newton) ** 2
    rows_mm, cols_mm = element_centres_mm(array)
    total = f.sum()
    arc = (f.sum(axis=1) @ rows_mm) / total
    axial = (f.sum(axis=0) @ cols_mm) / total
    var_arc = np.sum(sigma2 * (rows_mm[:, None] - arc) ** 2) / total**2
    var_axial = np.sum(sigma2 * (cols_mm[None, :] - axial) ** 2) / total**2
    return float(np.sqrt(var_arc)), float(np.sqrt(var_axial))
