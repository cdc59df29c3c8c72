"""Capacitive tactile array on the fingertip: forward model, calibration, localisation (Sec. 4.2).

Geometry (Sec. 4.2, :class:`~tactstiff.params.Fingertip`, :class:`~tactstiff.params.TactileArray`):
an 8 x 8 array at 2 mm pitch is wrapped on the 25.4 mm semi-cylindrical core, so its sensing
layer lies at radius ``R_s = 12.7 + 0.6 = 13.3 mm`` under a 2.4 mm silicone cover (contact
surface radius 15.7 mm). **Rows** run around the circumference, **columns** along the cylinder
axis. Frames are arrays ``(..., rows, cols)``; row ``i`` is centred at arc
``(i - 3.5) * 2 mm`` and column ``j`` at axial ``(j - 3.5) * 2 mm``, both measured on the
sensing layer from the array centre. ``arc_mm`` is always the arc length **on the sensing
layer**, and the contact angle on the tip is ``alpha = arc_mm / R_s`` (the contact, its
pressure centre at the surface and its image on the sensing layer lie on one radius).

Forward model (:func:`render_frame`): a flat face pressed with normal force ``F`` at contact
angle ``alpha`` makes a line contact of length ``L`` along the axis. Across it the surface
pressure is Hertzian, ``p(t) = p0 sqrt(1 - t^2/b^2)`` with ``b = sqrt(4 F' R / (pi E*))``,
``F' = F / L``, ``R`` = 15.7 mm. It spreads through the cover to the sensing layer at depth
``z`` = 2.4 mm by superposing the elastic half-space line-load (Flamant) solution
``sigma_z = -(2 P / pi) z^3 / r^4``, i.e. the unit kernel ``k(u) = 2 z^3 / (pi (z^2 + u^2)^2)``.
Each element reads the force on its area: the kernel is integrated over the element width in
closed form (its CDF, :attr:`TactileDerivation.kernel_cdf`) and over the Hertz profile by
Gauss-Chebyshev quadrature. Along the axis the uniform strip is spread by the same kernel and
integrated over the element in closed form (the CDF's antiderivative). Approximations: the
cover is treated as a flat half-space (``z / R`` = 0.15, curvature and the rigid backing
neglected) and the 3-D spreading as separable (exact across an infinitely long strip; a
product approximation at the strip ends).

Read-out (Sec. 4.2, "gain and offset correction is applied"): per-element gain and offset
spread, additive read-out noise, ADC quantisation (and saturation), then the correction from a
two-load calibration (:func:`two_load_calibration`). Every random draw takes an ``rng``
argument (``numpy.random.Generator`` or seed); there is no global random state.

Localisation (:func:`locate_centroid`, :func:`locate_thresholded_centroid` (the paper's),
:func:`locate_peak`, :func:`locate_fit`) returns a :class:`ContactEstimate`; orientation from
touch (Sec. 3.3) is :func:`orientation_from_touch`; the error analysis is
:func:`localisation_errors`, :func:`scheme_comparison` and
:func:`orientation_error_from_touch`. All are vectorised over a leading frame axis.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp

from . import validation as v
from .params import FINGERTIP, MM, TACTILE_ARRAY, TACTILE_MODEL, Fingertip, TactileArray
from .params import TactileModel as _Model

SCHEMES = ("centroid", "thresholded_centroid", "peak", "fit")
"""Names of the localisation schemes, as accepted by :func:`locate`."""

_QUAD_NODES = 8
"""Gauss-Chebyshev (2nd kind) nodes across the Hertz profile (element fractions within 5e-9
of a 40-node rule at 2 N, 1.3e-6 at 5 N)."""

_CHUNK = 8192
"""Frames rendered per block (bounds the temporary arrays to a few MB)."""


# --- derivation -----------------------------------------------------------------------------


@dataclass(frozen=True)
class TactileDerivation:
    """Symbols and closed forms of the Sec. 4.2 forward model (all sympy objects).

    Attributes
    ----------
    u, x, z, f, p, w, b, s0 : sympy.Symbol
        Lateral offset from a line load, integration limit, depth of the sensing layer,
        spatial frequency, pitch, element width, Hertz half-width, contact offset from the
        nearest element centre.
    force_per_length, radius, contact_modulus : sympy.Symbol
        ``F'``, ``R``, ``E*`` of the Hertz line contact.
    kernel : sympy.Expr
        Flamant unit kernel ``k(u) = 2 z^3 / (pi (z^2 + u^2)^2)`` (``sigma_z`` per unit load).
    kernel_cdf : sympy.Expr
        ``int_-oo^x k du``: the fraction of a line load landing left of ``x``.
    kernel_cdf_antiderivative : sympy.Expr
        ``int K dx`` (used for the element integral along the axis).
    kernel_ft : sympy.Expr
        Fourier transform ``k^(f) = (1 + 2 pi z f) exp(-2 pi z f)`` (f >= 0).
    hertz_half_width, hertz_peak : sympy.Expr
        ``b = sqrt(4 F' R / (pi E*))`` and ``p0 = 2 F' / (pi b)``.
    pressure_ft, element_ft : sympy.Expr
        Fourier transforms of the unit Hertz profile ``2 J1(2 pi b f) / (2 pi b f)`` and of a
        unit box of width ``w`` ``sin(pi w f) / (pi w f)``.
    centroid_bias : sympy.Expr
        First-harmonic (Poisson-summation) bias of the plain centroid on an infinite array,
        ``(1/pi) G'(1/p) sin(2 pi s0 / p)`` with ``G = k^ P^ B^``.
    centroid_bias_point : sympy.Expr
        The same for point sampling of a line load (``w, b -> 0``):
        ``-(4 pi z^2 / p) exp(-2 pi z / p) sin(2 pi s0 / p)``.
    centroid_bias_area_line : sympy.Expr
        The same for a line load on elements that fill the pitch (``w = p``, ``b -> 0``):
        ``-(p / pi)(1 + 2 pi z / p) exp(-2 pi z / p) sin(2 pi s0 / p)``.
    """

    u: sp.Symbol
    x: sp.Symbol
    z: sp.Symbol
    f: sp.Symbol
    p: sp.Symbol
    w: sp.Symbol
    b: sp.Symbol
    s0: sp.Symbol
    force_per_length: sp.Symbol
    radius: sp.Symbol
    contact_modulus: sp.Symbol
    kernel: sp.Expr
    kernel_cdf: sp.Expr
    kernel_cdf_antiderivative: sp.Expr
    kernel_ft: sp.Expr
    hertz_half_width: sp.Expr
    hertz_peak: sp.Expr
    pressure_ft: sp.Expr
    element_ft: sp.Expr
    centroid_bias: sp.Expr
    centroid_bias_point: sp.Expr
    centroid_bias_area_line: sp.Expr


@dataclass(frozen=True)
class KernelDerivation:
    """The Flamant kernel and the two integrals :func:`render_frame` needs (sympy objects).

    Attributes
    ----------
    u, x, z : sympy.Symbol
        Lateral offset from a line load, integration limit, depth of the sensing layer.
    kernel, kernel_cdf, kernel_cdf_antiderivative : sympy.Expr
        As in :class:`TactileDerivation`.
    """

    u: sp.Symbol
    x: sp.Symbol
    z: sp.Symbol
    kernel: sp.Expr
    kernel_cdf: sp.Expr
    kernel_cdf_antiderivative: sp.Expr


@cache
def kernel_derivation() -> KernelDerivation:
    """Derive the Flamant kernel, its CDF and the CDF's antiderivative symbolically.

    The CDF is the indefinite integral minus its limit at ``-oo`` (the same expression as the
    definite integral from ``-oo``, checked in the tests, without its cost).

    Returns
    -------
    KernelDerivation
        Cached; a fraction of a second (all the forward model of :func:`render_frame` needs).
    """
    u, x = sp.symbols("u x", real=True)
    z = sp.Symbol("z", positive=True)
    kernel = 2 * z**3 / (sp.pi * (z**2 + u**2) ** 2)
    primitive = sp.integrate(kernel, u)
    cdf = sp.simplify(primitive.subs(u, x) - sp.limit(primitive, u, -sp.oo))
    cdf_anti = sp.simplify(sp.integrate(cdf, x))
    return KernelDerivation(u=u, x=x, z=z, kernel=kernel, kernel_cdf=cdf,
                            kernel_cdf_antiderivative=cdf_anti)  # fmt: skip


@cache
def derivation() -> TactileDerivation:
    """Derive the kernel integrals and the centroid's periodic bias symbolically.

    Builds on :func:`kernel_derivation` (the forward model) with the Fourier transforms.

    Returns
    -------
    TactileDerivation
        Cached; takes about a second (the kernel's Fourier transform is integrated by sympy).
    """
    kd = kernel_derivation()
    u, x, z, kernel = kd.u, kd.x, kd.z, kd.kernel
    s0 = sp.Symbol("s_0", real=True)
    f, p, w, b = sp.symbols("f p w b", positive=True)
    fp, radius, e_star = sp.symbols("F' R E^*", positive=True)
    kernel_ft = sp.simplify(
        sp.integrate(kernel * sp.cos(2 * sp.pi * f * u), (u, -sp.oo, sp.oo)).rewrite(sp.exp)
    )
    half_width = sp.sqrt(4 * fp * radius / (sp.pi * e_star))
    peak = 2 * fp / (sp.pi * b)
    pressure_ft = 2 * sp.besselj(1, 2 * sp.pi * b * f) / (2 * sp.pi * b * f)
    element_ft = sp.sin(sp.pi * w * f) / (sp.pi * w * f)
    phase = sp.sin(2 * sp.pi * s0 / p)

    def bias(transform):
        return sp.diff(transform, f).subs(f, 1 / p) / sp.pi * phase

    return TactileDerivation(
        u=u, x=x, z=z, f=f, p=p, w=w, b=b, s0=s0, force_per_length=fp, radius=radius,
        contact_modulus=e_star, kernel=kernel, kernel_cdf=kd.kernel_cdf,
        kernel_cdf_antiderivative=kd.kernel_cdf_antiderivative,
        kernel_ft=kernel_ft, hertz_half_width=half_width, hertz_peak=peak,
        pressure_ft=pressure_ft, element_ft=element_ft,
        centroid_bias=bias(kernel_ft * pressure_ft * element_ft),
        centroid_bias_point=sp.simplify(bias(kernel_ft)),
        centroid_bias_area_line=sp.simplify(bias(kernel_ft * element_ft.subs(w, p))),
    )  # fmt: skip


@cache
def _numeric():
    """Lambdify the kernel, its CDF and the CDF's antiderivative (numpy backend)."""
    dv = kernel_derivation()
    cdf = sp.lambdify((dv.x, dv.z), dv.kernel_cdf, "numpy")
    anti = sp.lambdify((dv.x, dv.z), dv.kernel_cdf_antiderivative, "numpy")
    kern = sp.lambdify((dv.u, dv.z), dv.kernel, "numpy")
    return cdf, anti, kern


def _kernel_cdf(x, z):
    """Fast form of :attr:`TactileDerivation.kernel_cdf`: ``1/2 + (atan(x/z) + xz/(x^2+z^2))/pi``.

    Algebraically equal to the sympy result (checked in the tests); fewer operations on the
    hot path of :func:`render_frame`.
    """
    return 0.5 + (np.arctan(x / z) + x * z / (x * x + z * z)) / np.pi


@cache
def _bias_numeric(area: bool, hertz: bool):
    dv = derivation()
    g = dv.kernel_ft
    if hertz:
        g = g * dv.pressure_ft
    if area:
        g = g * dv.element_ft
    expr = sp.diff(g, dv.f).subs(dv.f, 1 / dv.p) / sp.pi * sp.sin(2 * sp.pi * dv.s0 / dv.p)
    return sp.lambdify((dv.s0, dv.z, dv.p, dv.w, dv.b), expr, ["scipy", "numpy"])


# --- geometry -------------------------------------------------------------------------------


def element_centres_mm(array: TactileArray = TACTILE_ARRAY) -> tuple[np.ndarray, np.ndarray]:
    """Arc (rows) and axial (columns) element-centre positions, mm from the array centre."""
    pitch = array.pitch / MM
    return ((np.arange(array.rows) - (array.rows - 1) / 2) * pitch,
            (np.arange(array.cols) - (array.cols - 1) / 2) * pitch)  # fmt: skip


def arc_to_angle_deg(arc_mm, fingertip: Fingertip = FINGERTIP):
    """Contact angle on the tip, degrees, from the arc on the sensing layer (radius 13.3 mm)."""
    arc = v.as_real("arc_mm", arc_mm)
    return v.scalar_or_array(np.degrees(arc * MM / fingertip.sensor_radius))


def angle_to_arc_mm(angle_deg, fingertip: Fingertip = FINGERTIP):
    """Arc on the sensing layer, mm from the array centre, of a contact at ``angle_deg``."""
    a = v.in_closed_interval("angle_deg", angle_deg, -90.0, 90.0)
    return v.scalar_or_array(np.radians(a) * fingertip.sensor_radius / MM)


def hertz_half_width_mm(force_n, model: _Model = TACTILE_MODEL, fingertip: Fingertip = FINGERTIP):
    """Hertz line-contact half-width ``b = sqrt(4 F' R / (pi E*))``, mm (``R`` = 15.7 mm)."""
    force = v.nonnegative("force_n", force_n)
    fp = force / model.contact_length
    b = np.sqrt(4 * fp * fingertip.contact_radius / (np.pi * model.contact_modulus))
    return v.scalar_or_array(b / MM)


def scan_times(duration_s: float, rate_hz: float | None = None) -> np.ndarray:
    """Frame time stamps ``k / rate`` in [0, duration), s (25 Hz scan, Sec. 4.2 and 5.2)."""
    rate = TACTILE_ARRAY.scan_rate if rate_hz is None else float(v.positive("rate_hz", rate_hz))
    duration = float(v.nonnegative("duration_s", duration_s))
    return np.arange(int(np.ceil(duration * rate - 1e-9))) / rate


# --- forward model --------------------------------------------------------------------------


@cache
def _gauss_chebyshev(n: int):
    """Nodes and weights with ``sum w g(u) ~ (2/pi) int sqrt(1-u^2) g(u) du`` (weights sum 1)."""
    k = np.arange(1, n + 1)
    theta = k * np.pi / (n + 1)
    return np.cos(theta), (2 / (n + 1)) * np.sin(theta) ** 2


def _arc_profile(contact_mm, half_width_mm, centres_mm, width_mm, z_mm, pitch_mm):
    """Fraction of the unit line load read by each element across the contact, (N, rows)."""
    nodes, weights = _gauss_chebyshev(_QUAD_NODES)
    t = contact_mm[:, None] + half_width_mm[:, None] * nodes  # (N, K) load positions
    if width_mm == 0:  # point sampling: sigma at the centre times the element pitch
        _, _, kern = _numeric()
        vals = kern(centres_mm[None, None, :] - t[:, :, None], z_mm) * pitch_mm
        return np.einsum("k,nkr->nr", weights, vals)
    edges = np.concatenate([centres_mm - width_mm / 2, centres_mm + width_mm / 2])
    edges = np.unique(np.round(edges, 12))  # shared edges when the elements fill the pitch
    cum = np.einsum("k,nke->ne", weights, _kernel_cdf(edges - t[:, :, None], z_mm))
    lo = np.searchsorted(edges, np.round(centres_mm - width_mm / 2, 12))
    hi = np.searchsorted(edges, np.round(centres_mm + width_mm / 2, 12))
    return cum[:, hi] - cum[:, lo]


def _axial_profile(contact_mm, length_mm, centres_mm, width_mm, z_mm, pitch_mm):
    """Fraction of the uniform strip read by each element along the axis, (N, cols)."""
    _, anti, _ = _numeric()
    cdf = _kernel_cdf
    a = (contact_mm - length_mm / 2)[:, None]
    c = (contact_mm + length_mm / 2)[:, None]
    if width_mm == 0:
        return (cdf(centres_mm - a, z_mm) - cdf(centres_mm - c, z_mm)) * pitch_mm / length_mm
    lo = centres_mm - width_mm / 2
    hi = centres_mm + width_mm / 2
    return (anti(hi - a, z_mm) - anti(lo - a, z_mm) - anti(hi - c, z_mm)
            + anti(lo - c, z_mm)) / length_mm  # fmt: skip


def ideal_frame(
    arc_mm,
    axial_mm,
    force_n,
    *,
    model: _Model = TACTILE_MODEL,
    array: TactileArray = TACTILE_ARRAY,
    fingertip: Fingertip = FINGERTIP,
):
    """Noiseless element forces of a line contact, N per element (Hertz + Flamant, Sec. 4.2).

    Parameters
    ----------
    arc_mm, axial_mm : float or array_like
        Contact position on the sensing layer, mm from the array centre (arc around the
        circumference, axial along the cylinder); broadcast together with ``force_n``.
    force_n : float or array_like
        Normal contact force, N, >= 0.

    Returns
    -------
    numpy.ndarray
        ``(rows, cols)`` for scalar input, else ``(N, rows, cols)`` (inputs raveled).
    """
    arc = v.as_real("arc_mm", arc_mm)
    axial = v.as_real("axial_mm", axial_mm)
    force = v.nonnegative("force_n", force_n)
    scalar = arc.ndim == axial.ndim == force.ndim == 0
    arc, axial, force = (x.ravel() for x in np.broadcast_arrays(arc, axial, force))
    b = np.asarray(hertz_half_width_mm(force, model, fingertip), dtype=float).ravel()
    rows_mm, cols_mm = element_centres_mm(array)
    pitch, width = array.pitch / MM, model.element_width / MM
    z, length = fingertip.cover_thickness / MM, model.contact_length / MM
    out = np.empty((arc.size, array.rows, array.cols))
    for s in range(0, arc.size, _CHUNK):
        sl = slice(s, s + _CHUNK)
        across = _arc_profile(arc[sl], b[sl], rows_mm, width, z, pitch)
        along = _axial_profile(axial[sl], length, cols_mm, width, z, pitch)
        np.multiply((force[sl, None] * across)[:, :, None], along[:, None, :], out=out[sl])
    return out[0] if scalar else out


# --- sensor read-out and calibration --------------------------------------------------------


def _generator(rng) -> np.random.Generator:
    if isinstance(rng, np.random.Generator):
        return rng
    if rng is None or isinstance(rng, (int, np.integer)):
        return np.random.default_rng(rng)
    raise ValueError(f"rng must be a numpy Generator, an int seed or None (got {rng!r})")


@dataclass(frozen=True, eq=False)
class TactileSensor:
    """One physical array: true per-element gain/offset and their calibrated estimates.

    Attributes
    ----------
    gain : numpy.ndarray
        True relative gain of each element (``rows, cols``; nominal 1).
    offset : numpy.ndarray
        True unloaded reading of each element, ADC counts.
    gain_estimate, offset_estimate : numpy.ndarray
        The two-load calibration's estimates (:func:`two_load_calibration`).
    model : TactileModel
        Read-out parameters (noise, ADC, sensitivity).
    """

    gain: np.ndarray
    offset: np.ndarray
    gain_estimate: np.ndarray
    offset_estimate: np.ndarray
    model: _Model = TACTILE_MODEL


def read_raw(forces, sensor: TactileSensor, *, rng=None, noise: bool = True) -> np.ndarray:
    """ADC readings of element forces: ``offset + gain * S * f + noise``, rounded and clipped.

    Parameters
    ----------
    forces : array_like
        Element forces, N, shape ``(..., rows, cols)``.
    sensor : TactileSensor
        The array read.
    rng : numpy.random.Generator, int or None
        Source of the read-out noise (None: a fresh unseeded generator).
    noise : bool
        Add the read-out noise (quantisation and saturation always apply).
    """
    m = sensor.model
    raw = sensor.offset + sensor.gain * m.counts_per_newton * np.asarray(forces, dtype=float)
    if noise and m.noise_counts > 0:
        raw = raw + m.noise_counts * _generator(rng).standard_normal(raw.shape)
    return np.clip(np.rint(raw), 0, m.adc_max)


def two_load_calibration(raw_low, raw_high, force_low: float, force_high: float):
    """Per-element gain and offset from readings at two known uniform loads (Sec. 4.2).

    ``S g = (r_high - r_low) / (f_high - f_low)``, ``o = r_low - S g f_low``, from the mean
    of the frames given at each load.

    Parameters
    ----------
    raw_low, raw_high : array_like
        ADC frames at each load, shape ``(rows, cols)`` or ``(M, rows, cols)`` (averaged).
    force_low, force_high : float
        The known per-element forces, N, ``force_high > force_low``.

    Returns
    -------
    sensitivity, offset : numpy.ndarray
        Counts per N of each element (``S g``) and its offset, counts.
    """
    lo = float(v.nonnegative("force_low", force_low))
    hi = float(v.as_real("force_high", force_high))
    if hi <= lo:
        raise ValueError(f"force_high must be > force_low (got {hi:g} <= {lo:g})")
    r_lo = np.asarray(raw_low, dtype=float)
    r_hi = np.asarray(raw_high, dtype=float)
    r_lo = r_lo.mean(axis=0) if r_lo.ndim == 3 else r_lo
    r_hi = r_hi.mean(axis=0) if r_hi.ndim == 3 else r_hi
    sens = (r_hi - r_lo) / (hi - lo)
    return sens, r_lo - sens * lo


def make_sensor(rng=None, *, model: _Model = TACTILE_MODEL, array: TactileArray = TACTILE_ARRAY):
    """Draw an array's gain/offset pattern and calibrate it from two known loads.

    Gains are log-normal (``sigma = model.gain_spread``), offsets normal; the calibration
    averages ``model.calibration_frames`` noisy frames unloaded and at
    ``model.calibration_force`` per element.

    Parameters
    ----------
    rng : numpy.random.Generator, int or None
        Source of the pattern and the calibration noise.
    """
    gen = _generator(rng)
    shape = (array.rows, array.cols)
    gain = np.exp(model.gain_spread * gen.standard_normal(shape))
    offset = model.offset_mean_counts + model.offset_spread_counts * gen.standard_normal(shape)
    uncal = TactileSensor(gain, offset, np.ones(shape), offset, model)
    frames = (model.calibration_frames, *shape)
    low = read_raw(np.zeros(frames), uncal, rng=gen)
    high = read_raw(np.full(frames, model.calibration_force), uncal, rng=gen)
    sens, off = two_load_calibration(low, high, 0.0, model.calibration_force)
    est = sens / model.counts_per_newton
    for a in (gain, offset, est, off):
        a.flags.writeable = False
    return TactileSensor(gain, offset, est, off, model)


@cache
def default_sensor(finger: int = 1, model: _Model = TACTILE_MODEL,
                   array: TactileArray = TACTILE_ARRAY) -> TactileSensor:  # fmt: skip
    """The reproducible sensor of finger 1 or 2 (seed ``model.sensor_seed + finger - 1``)."""
    if finger not in (1, 2):
        raise ValueError(f"finger must be 1 or 2 (got {finger!r})")
    return make_sensor(model.sensor_seed + finger - 1, model=model, array=array)


def correct(raw, sensor: TactileSensor) -> np.ndarray:
    """Gain and offset correction: element forces, N, from ADC frames (Sec. 4.2)."""
    m = sensor.model
    return (np.asarray(raw, dtype=float) - sensor.offset_estimate) / (
        sensor.gain_estimate * m.counts_per_newton
    )


def render_frame(
    arc_mm,
    axial_mm,
    force_n,
    *,
    noise: bool = True,
    rng=None,
    sensor: TactileSensor | None = None,
    model: _Model = TACTILE_MODEL,
    array: TactileArray = TACTILE_ARRAY,
    fingertip: Fingertip = FINGERTIP,
):
    """A calibrated tactile frame of a line contact, N per element (Sec. 4.2).

    Parameters
    ----------
    arc_mm, axial_mm : float or array_like
        Contact position, mm from the array centre, arc measured on the sensing layer
        (contact angle ``arc / 13.3 mm``); broadcast with ``force_n``.
    force_n : float or array_like
        Normal contact force, N, >= 0.
    noise : bool
        True: the full read-out chain (gain/offset spread, read-out noise, ADC, two-load
        correction). False: the ideal element forces (:func:`ideal_frame`).
    rng : numpy.random.Generator, int or None
        Read-out noise source (None: fresh unseeded generator).
    sensor : TactileSensor, optional
        The array (default: :func:`default_sensor` of finger 1 for ``model``).

    Returns
    -------
    numpy.ndarray
        ``(rows, cols)`` for scalar input, ``(N, rows, cols)`` for arrays of contacts.
    """
    frame = ideal_frame(arc_mm, axial_mm, force_n, model=model, array=array, fingertip=fingertip)
    if not noise:
        return frame
    sensor = default_sensor(1, model, array) if sensor is None else sensor
    return correct(read_raw(frame, sensor, rng=rng), sensor)


# --- localisation ---------------------------------------------------------------------------


@dataclass(frozen=True)
class ContactEstimate:
    """A located contact (floats for one frame, arrays for a stack).

    Attributes
    ----------
    arc_mm, axial_mm : float or numpy.ndarray
        Estimated position on the sensing layer, mm from the array centre (NaN if not found).
    angle_deg : float or numpy.ndarray
        Contact angle on the tip, ``arc / R_s``, degrees (NaN if not found).
    force_n : float or numpy.ndarray
        Total force seen by the array (sum of the frame), N.
    found : bool or numpy.ndarray
        False where no element exceeds ``model.detection_force``.
    """

    arc_mm: float | np.ndarray
    axial_mm: float | np.ndarray
    angle_deg: float | np.ndarray
    force_n: float | np.ndarray
    found: bool | np.ndarray


def _check_frame(frame, array: TactileArray) -> np.ndarray:
    arr = v.as_real("frame", frame)
    shape = (array.rows, array.cols)
    if arr.ndim not in (2, 3) or arr.shape[-2:] != shape:
        raise ValueError(
            f"frame must have shape {shape} or (N, {shape[0]}, {shape[1]}) (got {arr.shape})"
        )
    return arr


def _estimate(arc, axial, frames, found, scalar, fingertip) -> ContactEstimate:
    arc = np.where(found, arc, np.nan)
    axial = np.where(found, axial, np.nan)
    angle = np.degrees(arc * MM / fingertip.sensor_radius)
    force = frames.sum(axis=(-1, -2))
    if scalar:
        return ContactEstimate(float(arc[0]), float(axial[0]), float(angle[0]), float(force[0]),
                               bool(found[0]))  # fmt: skip
    return ContactEstimate(arc, axial, angle, force, found)


def _weighted_centroid(weights, array):
    rows_mm, cols_mm = element_centres_mm(array)
    basis = np.stack([np.repeat(rows_mm, array.cols), np.tile(cols_mm, array.rows),
                      np.ones(array.rows * array.cols)], axis=1)  # fmt: skip
    moments = weights.reshape(weights.shape[0], -1) @ basis  # one BLAS call: (N, 3)
    total = moments[:, 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        return moments[:, 0] / total, moments[:, 1] / total, total


def _prepare(frame, array, model):
    arr = _check_frame(frame, array)
    frames = arr[None] if arr.ndim == 2 else arr
    peak = frames.max(axis=(-1, -2))
    return frames, peak, arr.ndim == 2, peak > model.detection_force


def locate_centroid(frame, *, model: _Model = TACTILE_MODEL, array: TactileArray = TACTILE_ARRAY,
                    fingertip: Fingertip = FINGERTIP) -> ContactEstimate:  # fmt: skip
    """Plain centroid of all elements, ``x = sum x_i f_i / sum f_i`` (negative noise included).

    Parameters
    ----------
    frame : array_like
        Calibrated frame(s), N per element, shape ``(rows, cols)`` or ``(N, rows, cols)``.
    """
    frames, _, scalar, found = _prepare(frame, array, model)
    arc, axial, total = _weighted_centroid(frames, array)
    return _estimate(arc, axial, frames, found & (total > 0), scalar, fingertip)


def locate_thresholded_centroid(
    frame,
    threshold: float | None = None,
    *,
    subtract: bool = True,
    model: _Model = TACTILE_MODEL,
    array: TactileArray = TACTILE_ARRAY,
    fingertip: Fingertip = FINGERTIP,
) -> ContactEstimate:
    """The paper's thresholded centroid: centroid of the elements above a threshold (Sec. 4.2).

    Only elements with ``f_i >= threshold * max(f)`` count. With ``subtract=True`` (default)
    they enter with weight ``f_i - threshold * max(f)``, so the estimate is continuous as
    elements cross the threshold; with ``subtract=False`` (the most literal reading of the
    paper, which does not say) with weight ``f_i``, which adds a +-0.1 mm sawtooth bias at
    2 N (notebook 03).

    Parameters
    ----------
    frame : array_like
        Calibrated frame(s), shape ``(rows, cols)`` or ``(N, rows, cols)``.
    threshold : float, optional
        Fraction of the frame's peak element in [0, 1] (``< 1`` with ``subtract``); default
        ``model.threshold``.
    """
    thr = model.threshold if threshold is None else threshold
    thr = float(v.in_closed_interval("threshold", thr, 0.0, 1.0))
    if subtract and thr >= 1.0:
        raise ValueError(f"threshold must be < 1 with subtract=True (got {thr:g})")
    frames, peak, scalar, found = _prepare(frame, array, model)
    level = (thr * peak)[:, None, None]
    if subtract:
        weights = np.maximum(frames - level, 0.0)
    else:
        weights = np.where(frames >= level, frames, 0.0)
    arc, axial, total = _weighted_centroid(weights, array)
    return _estimate(arc, axial, frames, found & (total > 0), scalar, fingertip)


def locate_peak(frame, *, model: _Model = TACTILE_MODEL, array: TactileArray = TACTILE_ARRAY,
                fingertip: Fingertip = FINGERTIP) -> ContactEstimate:  # fmt: skip
    """Centre of the largest element (resolution one pitch)."""
    frames, _, scalar, found = _prepare(frame, array, model)
    rows_mm, cols_mm = element_centres_mm(array)
    idx = frames.reshape(frames.shape[0], -1).argmax(axis=1)
    r, c = np.divmod(idx, array.cols)
    return _estimate(rows_mm[r], cols_mm[c], frames, found, scalar, fingertip)


def _parabolic_peak(profile, centres_mm, pitch_mm):
    """Vertex of the parabola through the marginal's peak and its two neighbours."""
    n = profile.shape[1]
    i = profile.argmax(axis=1)
    rows = np.arange(profile.shape[0])
    f0 = profile[rows, i]
    fm = profile[rows, np.maximum(i - 1, 0)]
    fp = profile[rows, np.minimum(i + 1, n - 1)]
    curv = fm - 2 * f0 + fp
    interior = (i > 0) & (i < n - 1) & (curv < 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        delta = np.where(interior, 0.5 * (fm - fp) / curv, 0.0)
    return centres_mm[i] + np.clip(delta, -0.5, 0.5) * pitch_mm


def locate_fit(frame, *, model: _Model = TACTILE_MODEL, array: TactileArray = TACTILE_ARRAY,
               fingertip: Fingertip = FINGERTIP) -> ContactEstimate:  # fmt: skip
    """Sub-element parabolic interpolation about the peak of each marginal profile.

    The arc comes from the row sums, the axial position from the column sums: a parabola
    through the peak and its neighbours, vertex clipped to +-half a pitch; a peak on the
    border element is reported at that element's centre.
    """
    frames, _, scalar, found = _prepare(frame, array, model)
    rows_mm, cols_mm = element_centres_mm(array)
    pitch = array.pitch / MM
    arc = _parabolic_peak(frames.sum(axis=-1), rows_mm, pitch)
    axial = _parabolic_peak(frames.sum(axis=-2), cols_mm, pitch)
    return _estimate(arc, axial, frames, found, scalar, fingertip)


_LOCATORS = {
    "centroid": locate_centroid,
    "thresholded_centroid": locate_thresholded_centroid,
    "peak": locate_peak,
    "fit": locate_fit,
}


def locate(frame, scheme: str = "thresholded_centroid", **kwargs) -> ContactEstimate:
    """Dispatch to ``locate_<scheme>`` (one of :data:`SCHEMES`); ``kwargs`` pass through."""
    if scheme not in _LOCATORS:
        raise ValueError(f"scheme must be one of {', '.join(SCHEMES)} (got {scheme!r})")
    return _LOCATORS[scheme](frame, **kwargs)


# --- orientation from touch (Sec. 3.3) ------------------------------------------------------


@dataclass(frozen=True)
class OrientationEstimate:
    """Object tilt from the two sensed contact angles.

    Attributes
    ----------
    xi_deg : float or numpy.ndarray
        Estimated tilt ``(alpha_1 + alpha_2) / 2``, degrees.
    sigma_deg : float or numpy.ndarray
        Its standard uncertainty ``sqrt(s_1^2 + s_2^2) / 2``, degrees.
    mismatch_deg : float or numpy.ndarray
        ``alpha_1 - alpha_2``: zero for an exactly parallel-sided object and exact sensing.
    """

    xi_deg: float | np.ndarray
    sigma_deg: float | np.ndarray
    mismatch_deg: float | np.ndarray


def orientation_from_touch(angle_1_deg, angle_2_deg, angle_sigma_deg=None) -> OrientationEstimate:
    """Tilt of a parallel-sided object from the contact angles on both round tips (Sec. 3.3).

    A flat face with normal ``n = (cos xi, sin xi)`` touches a round tip where ``n`` passes
    through the tip centre (``tactstiff.friction.derivation()``: ``p1 = c1 + r_f n``,
    ``p2 = c2 - r_f n``), so each tip reads the contact at angle ``xi``. Angles are measured
    on each tip from the direction pointing at the other finger, counter-clockwise in the
    grasp plane (the same sense on both tips; a mirrored array reads ``-arc``). The two
    readings are averaged; each finger's error is independent, so the uncertainty is
    ``sqrt(s_1^2 + s_2^2) / 2``.

    Parameters
    ----------
    angle_1_deg, angle_2_deg : float or array_like
        Sensed contact angles on finger 1 and finger 2, degrees in [-90, 90].
    angle_sigma_deg : float, array_like or (float, float), optional
        Standard uncertainty of each sensed angle, degrees (a pair: per finger). Default: the
        RMS angle error of the paper's thresholded centroid with read-out noise, from
        :func:`localisation_errors` (cached).

    Returns
    -------
    OrientationEstimate
    """
    a1 = v.in_closed_interval("angle_1_deg", angle_1_deg, -90.0, 90.0)
    a2 = v.in_closed_interval("angle_2_deg", angle_2_deg, -90.0, 90.0)
    if angle_sigma_deg is None:
        s1 = s2 = _default_angle_sigma_deg()
    elif isinstance(angle_sigma_deg, tuple):
        s1, s2 = (v.nonnegative("angle_sigma_deg", s) for s in angle_sigma_deg)
    else:
        s1 = s2 = v.nonnegative("angle_sigma_deg", angle_sigma_deg)
    xi = (a1 + a2) / 2
    sigma = np.sqrt(s1**2 + s2**2) / 2 * np.ones_like(xi)
    return OrientationEstimate(v.scalar_or_array(xi), v.scalar_or_array(sigma),
                               v.scalar_or_array(a1 - a2))  # fmt: skip


@cache
def _default_angle_sigma_deg() -> float:
    err = localisation_errors(*random_contacts(4000, rng=0), scheme="thresholded_centroid",
                              noise=True, rng=1)  # fmt: skip
    return float(np.degrees(np.sqrt(np.nanmean(err.arc_mm**2)) * MM / FINGERTIP.sensor_radius))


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
