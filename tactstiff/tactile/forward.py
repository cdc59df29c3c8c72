"""Tactile array geometry, its derivations and the Hertz + Flamant forward model (Sec. 4.2).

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

The sympy derivations (:func:`kernel_derivation`, :func:`derivation`) give the closed forms;
:func:`ideal_frame` checks the contacts and renders them, :func:`line_contact_frames` renders
contacts already checked (the simulation's scan) and :func:`row_model` tabulates one row for the
compiled renderer. The read-out chain on top is :mod:`.sensor` (:func:`~.sensor.render_frame`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache
from typing import NamedTuple

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from .. import validation as v
from ..codegen import NumericFunctions, cached_derivation, lambdify_named, lambdify_one
from ..params import MM, Fingertip, TactileArray
from ..params import TactileModel as _Model
from ..setup import current
from .checks import (
    check_array,
    check_contact_force,
    check_contacts,
    check_fingertip,
    check_model,
    check_position,
    check_scalar,
    resolve_parts,
)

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


@cached_derivation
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
    return KernelDerivation(
        u=u, x=x, z=z, kernel=kernel, kernel_cdf=cdf, kernel_cdf_antiderivative=cdf_anti
    )


@cached_derivation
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
        u=u,
        x=x,
        z=z,
        f=f,
        p=p,
        w=w,
        b=b,
        s0=s0,
        force_per_length=fp,
        radius=radius,
        contact_modulus=e_star,
        kernel=kernel,
        kernel_cdf=kd.kernel_cdf,
        kernel_cdf_antiderivative=kd.kernel_cdf_antiderivative,
        kernel_ft=kernel_ft,
        hertz_half_width=half_width,
        hertz_peak=peak,
        pressure_ft=pressure_ft,
        element_ft=element_ft,
        centroid_bias=bias(kernel_ft * pressure_ft * element_ft),
        centroid_bias_point=sp.simplify(bias(kernel_ft)),
        centroid_bias_area_line=sp.simplify(bias(kernel_ft * element_ft.subs(w, p))),
    )


@cache
def kernel_numeric() -> NumericFunctions:
    """The Flamant kernel, its CDF and the CDF's antiderivative as named numpy functions.

    ``kernel(u, z)``, ``kernel_cdf(x, z)`` and ``kernel_cdf_antiderivative(x, z)`` evaluate
    the closed forms of :func:`kernel_derivation` (Sec. 4.2 forward model).
    """
    dv = kernel_derivation()
    integrals = lambdify_named(
        {"kernel_cdf": dv.kernel_cdf, "kernel_cdf_antiderivative": dv.kernel_cdf_antiderivative},
        {"x": dv.x, "z": dv.z},
        docs={
            "kernel_cdf": "K(x) = int_-oo^x k du, the fraction of a line load left of x",
            "kernel_cdf_antiderivative": "int K dx, the element integral along the axis",
        },
    )
    kernel = lambdify_one(
        "kernel",
        dv.kernel,
        {"u": dv.u, "z": dv.z},
        "k(u) = 2 z^3 / (pi (z^2 + u^2)^2), sigma_z per unit line load",
    )
    return NumericFunctions({**integrals, "kernel": kernel})


def kernel_cdf(x: ArrayLike, z: float) -> np.ndarray:
    """Fast form of :attr:`TactileDerivation.kernel_cdf`: ``1/2 + (atan(x/z) + xz/(x^2+z^2))/pi``.

    Algebraically equal to the sympy result (checked in the tests); fewer operations on the
    hot path of :func:`render_frame`.
    """
    return 0.5 + (np.arctan(x / z) + x * z / (x * x + z * z)) / np.pi


# --- geometry -------------------------------------------------------------------------------


def element_centres_mm(array: TactileArray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Arc (rows) and axial (columns) element-centre positions, mm from the array centre.

    ``array`` a :class:`~tactstiff.params.TactileArray` of 1 to :data:`MAX_ARRAY_SIDE` rows
    and columns (default: the setup in force, :func:`tactstiff.setup.current`); returns arrays
    of shape ``(rows,)`` and ``(cols,)``.
    """
    array = current().tactile_array if array is None else array
    check_array(array)
    pitch = array.pitch / MM
    return (
        (np.arange(array.rows) - (array.rows - 1) / 2) * pitch,
        (np.arange(array.cols) - (array.cols - 1) / 2) * pitch,
    )


def angle_deg_of_arc(arc_mm: np.ndarray, fingertip: Fingertip) -> np.ndarray:
    """Contact angle ``alpha = arc / R_s``, degrees, unchecked: NaN passes (a contact not found).

    :func:`arc_to_angle_deg` is the checked version for user input.
    """
    return np.degrees(arc_mm * MM / fingertip.sensor_radius)


def arc_to_angle_deg(arc_mm: ArrayLike, fingertip: Fingertip | None = None) -> float | np.ndarray:
    """Contact angle on the tip, degrees, from the arc on the sensing layer (radius 13.3 mm).

    ``alpha = arc / R_s`` (Sec. 4.2): the contact and its image on the sensing layer lie on one
    radius of the tip. ``arc_mm`` finite, ``|arc_mm|`` <= :data:`MAX_POSITION_MM` (1000 mm);
    ``fingertip`` a :class:`~tactstiff.params.Fingertip` with positive dimensions (default: the
    setup in force, :func:`tactstiff.setup.current`).
    """
    fingertip = current().fingertip if fingertip is None else fingertip
    arc = check_position("arc_mm", arc_mm)
    return v.scalar_or_array(angle_deg_of_arc(arc, check_fingertip(fingertip)))


def angle_to_arc_mm(angle_deg: ArrayLike, fingertip: Fingertip | None = None) -> float | np.ndarray:
    """Arc on the sensing layer, mm from the array centre, of a contact at ``angle_deg``.

    ``arc = R_s alpha`` (Sec. 4.2), the inverse of :func:`arc_to_angle_deg`; ``angle_deg`` in
    [-90, 90] (the semi-cylindrical tip); ``fingertip`` default: the setup in force
    (:func:`tactstiff.setup.current`).
    """
    fingertip = current().fingertip if fingertip is None else fingertip
    a = v.in_closed_interval("angle_deg", angle_deg, -90.0, 90.0)
    return v.scalar_or_array(np.radians(a) * check_fingertip(fingertip).sensor_radius / MM)


def arc_mm_of_angle_rad(
    angle_rad: ArrayLike, fingertip: Fingertip | None = None
) -> float | np.ndarray:
    """Arc on the sensing layer, mm, of a contact at ``angle_rad`` (radians).

    ``arc = R_s alpha`` (Sec. 4.2) for the controller's internal angles: ``angle_rad`` in
    [-pi/2, pi/2] (the semi-cylindrical tip); :func:`angle_to_arc_mm` takes degrees.
    ``fingertip`` default: the setup in force (:func:`tactstiff.setup.current`).
    """
    fingertip = current().fingertip if fingertip is None else fingertip
    a = v.in_closed_interval("angle_rad", angle_rad, -np.pi / 2, np.pi / 2)
    return v.scalar_or_array(a * check_fingertip(fingertip).sensor_radius * 1e3)  # m -> mm


def hertz_half_width_mm(
    force_n: ArrayLike, model: _Model | None = None, fingertip: Fingertip | None = None
) -> float | np.ndarray:
    """Hertz line-contact half-width ``b = sqrt(4 F' R / (pi E*))``, mm (``R`` = 15.7 mm).

    ``force_n`` in [0, :func:`max_contact_force_n`] N (a float or an array; the result has
    its shape); ``model`` and ``fingertip`` default: the setup in force
    (:func:`tactstiff.setup.current`).
    """
    s = current()
    model = s.tactile_model if model is None else model
    fingertip = s.fingertip if fingertip is None else fingertip
    force = check_contact_force("force_n", force_n, model, fingertip)
    return v.scalar_or_array(_half_width_mm(force, model, fingertip))


def _half_width_mm(force: np.ndarray, model: _Model, fingertip: Fingertip) -> np.ndarray:
    fp = force / model.contact_length
    return np.sqrt(4 * fp * fingertip.contact_radius / (np.pi * model.contact_modulus)) / MM


MAX_SCAN_DURATION_S = 3600.0
"""Longest duration :func:`scan_times` lists frames for, s (an hour of frames: memory)."""


def scan_times(duration_s: float, rate_hz: float | None = None) -> np.ndarray:
    """Frame time stamps ``k / rate`` in [0, duration), s (25 Hz scan, Sec. 4.2 and 5.2).

    ``duration_s`` in [0, :data:`MAX_SCAN_DURATION_S`]; ``rate_hz`` finite, > 0 and at most
    the 500 Hz servo rate (single numbers; default the scan rate of the setup in force,
    :func:`tactstiff.setup.current`).
    """
    check_scalar("duration_s", duration_s)
    if rate_hz is not None:
        check_scalar("rate_hz", rate_hz)
    rate = (
        current().tactile_array.scan_rate
        if rate_hz is None
        else float(v.in_open_interval("rate_hz", rate_hz, 0.0, 500.000001))
    )
    duration = float(v.in_closed_interval("duration_s", duration_s, 0.0, MAX_SCAN_DURATION_S))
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
        kern = kernel_numeric().kernel
        vals = kern(centres_mm[None, None, :] - t[:, :, None], z_mm) * pitch_mm
        return np.einsum("k,nkr->nr", weights, vals)
    edges = np.concatenate([centres_mm - width_mm / 2, centres_mm + width_mm / 2])
    edges = np.unique(np.round(edges, 12))  # shared edges when the elements fill the pitch
    cum = np.einsum("k,nke->ne", weights, kernel_cdf(edges - t[:, :, None], z_mm))
    lo = np.searchsorted(edges, np.round(centres_mm - width_mm / 2, 12))
    hi = np.searchsorted(edges, np.round(centres_mm + width_mm / 2, 12))
    return cum[:, hi] - cum[:, lo]


def _axial_profile(contact_mm, length_mm, centres_mm, width_mm, z_mm, pitch_mm):
    """Fraction of the uniform strip read by each element along the axis, (N, cols)."""
    anti = kernel_numeric().kernel_cdf_antiderivative
    cdf = kernel_cdf
    a = (contact_mm - length_mm / 2)[:, None]
    c = (contact_mm + length_mm / 2)[:, None]
    if width_mm == 0:
        return (cdf(centres_mm - a, z_mm) - cdf(centres_mm - c, z_mm)) * pitch_mm / length_mm
    lo = centres_mm - width_mm / 2
    hi = centres_mm + width_mm / 2
    return (
        anti(hi - a, z_mm) - anti(lo - a, z_mm) - anti(hi - c, z_mm) + anti(lo - c, z_mm)
    ) / length_mm


def ideal_frame(
    arc_mm: ArrayLike,
    axial_mm: ArrayLike,
    force_n: ArrayLike,
    *,
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> np.ndarray:
    """Noiseless element forces of a line contact, N per element (Hertz + Flamant, Sec. 4.2).

    Parameters
    ----------
    arc_mm, axial_mm : float or array_like
        Contact position on the sensing layer, mm from the array centre (arc around the
        circumference, axial along the cylinder), finite, ``|.|`` <= :data:`MAX_POSITION_MM`
        (1000 mm; far off the array a contact reads nothing); broadcast together with
        ``force_n``.
    force_n : float or array_like
        Normal contact force, N, in [0, :func:`max_contact_force_n`] (41 N on the paper's tip).
    model, array, fingertip : TactileModel, TactileArray, Fingertip, optional
        The sensor, the array and the tip (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    numpy.ndarray
        ``(rows, cols)`` for scalar input, else ``(N, rows, cols)`` (inputs raveled; an empty
        input gives ``(0, rows, cols)``). At most :data:`MAX_FRAME_ELEMENTS` elements (memory).
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    check_model(model)
    check_fingertip(fingertip)
    arc, axial, force, scalar = check_contacts(arc_mm, axial_mm, force_n, array, model, fingertip)
    out = line_contact_frames(arc, axial, force, model=model, array=array, fingertip=fingertip)
    return out[0] if scalar else out


def line_contact_frames(
    arc: np.ndarray,
    axial: np.ndarray,
    force: np.ndarray,
    *,
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> np.ndarray:
    """:func:`ideal_frame` of ``(N,)`` float arrays, unchecked, ``(N, rows, cols)``, N.

    For callers that hold checked contacts, such as the simulation's scan, which renders the
    model for any force the dynamics produce, as its compiled kernel does. ``model``,
    ``array`` and ``fingertip`` default: the setup in force (:func:`tactstiff.setup.current`).
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    b = _half_width_mm(force, model, fingertip)
    rows_mm, cols_mm = element_centres_mm(array)
    pitch, width = array.pitch / MM, model.element_width / MM
    z, length = fingertip.cover_thickness / MM, model.contact_length / MM
    out = np.empty((arc.size, array.rows, array.cols))
    for s in range(0, arc.size, _CHUNK):
        sl = slice(s, s + _CHUNK)
        across = _arc_profile(arc[sl], b[sl], rows_mm, width, z, pitch)
        # the axial profile depends on the axial position only: compute it once per position
        axial_u, which = np.unique(axial[sl], return_inverse=True)
        along = _axial_profile(axial_u, length, cols_mm, width, z, pitch)[which]
        np.multiply((force[sl, None] * across)[:, :, None], along[:, None, :], out=out[sl])
    return out


class RowModel(NamedTuple):
    """The forward model of one array row, tabulated for a compiled renderer.

    A row reads the same as a one-row array centred on it (the model is invariant along the
    arc), so the simulation's row-by-row scan (:mod:`tactstiff.simulation.kernel`) renders
    row ``r`` from ``x = arc - row_centre``: across the arc, the Gauss-Chebyshev sum over the
    Hertz profile of the element's kernel CDF between ``edges``; along the axis, ``along``.

    Attributes
    ----------
    nodes, weights : (K,) arrays
        Quadrature across the Hertz half-width (weights sum 1).
    edges : (2,) array
        The element's edges across the arc about its centre, mm.
    along : (cols,) array
        Fraction of the load each column reads for a contact centred on the axis.
    """

    nodes: np.ndarray
    weights: np.ndarray
    edges: np.ndarray
    along: np.ndarray


def row_model(
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> RowModel:
    """:class:`RowModel` of ``array``'s rows (what :func:`ideal_frame` computes per row).

    Parameters
    ----------
    model, array, fingertip
        The sensor, the array and the tip (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    RowModel
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    check_model(model)
    array = check_array(array)
    check_fingertip(fingertip)
    one_row = replace(array, rows=1)
    _, cols_mm = element_centres_mm(one_row)
    width = model.element_width / MM
    along = _axial_profile(
        np.zeros(1),
        model.contact_length / MM,
        cols_mm,
        width,
        fingertip.cover_thickness / MM,
        one_row.pitch / MM,
    )[0]
    nodes, weights = _gauss_chebyshev(_QUAD_NODES)
    edges = np.round(np.array([-width / 2, width / 2]), 12)
    return RowModel(nodes.copy(), weights.copy(), edges, along)
