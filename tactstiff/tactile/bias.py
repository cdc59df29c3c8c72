"""The plain centroid's periodic bias and its noise (Sec. 4.2).

The bias simulated through the noiseless forward model on a long array
(:func:`centroid_bias_model`) and in its first-harmonic closed form from Poisson summation
(:func:`centroid_bias_closed_form`,
:attr:`~tactstiff.tactile.forward.TactileDerivation.centroid_bias`), and the centroid's
linearised standard deviation from read-out noise (:func:`centroid_noise_std`).
"""

from __future__ import annotations

from dataclasses import replace
from functools import cache

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from .. import validation as v
from ..codegen import NumericFunction, lambdify_one
from ..params import MM, Fingertip, TactileArray
from ..params import TactileModel as _Model
from ..setup import current
from .checks import (
    MAX_ARRAY_SIDE,
    check_array,
    check_fingertip,
    check_frame_count,
    check_instance,
    check_model,
    check_position,
    check_scalar,
    max_contact_force_n,
)
from .forward import derivation, element_centres_mm, hertz_half_width_mm
from .localisation import check_frame, locate_centroid
from .sensor import TactileSensor, default_sensor, render_frame

MIN_BIAS_FORCE_N = 1e-12
"""Smallest force of :func:`centroid_bias_model`, N (a smaller one underflows the frame)."""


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
