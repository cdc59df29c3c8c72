"""Tactile array geometry, forward model, read-out and calibration (Sec. 4.2).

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

Argument checks (shared by :mod:`.localisation` and :mod:`.analysis`): every entry point refuses
bad input with one ``ValueError`` naming the argument and its range (through
:mod:`tactstiff.validation`): positions within +-:data:`MAX_POSITION_MM`, contact forces in
[0, :func:`max_contact_force_n`] (Hertz's range), element forces in [0, :data:`MAX_FORCE_N`],
``rng`` a Generator, an int seed >= 0 or None, flags True or False,
stacks of frames at most :data:`MAX_FRAME_ELEMENTS` elements (memory); a ``model``, ``array``,
``fingertip`` or ``sensor`` of the wrong class is a ``TypeError``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache
from typing import NamedTuple, TypeAlias

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from .. import validation as v
from ..codegen import NumericFunctions, cached_derivation, lambdify_named, lambdify_one
from ..params import FINGERTIP, MM, TACTILE_ARRAY, Fingertip, TactileArray
from ..params import TactileModel as _Model
from ..setup import current

RNG: TypeAlias = np.random.Generator | int | None
"""What every ``rng`` argument accepts: a generator, an integer seed or None (fresh, unseeded)."""

_QUAD_NODES = 8
"""Gauss-Chebyshev (2nd kind) nodes across the Hertz profile (element fractions within 5e-9
of a 40-node rule at 2 N, 1.3e-6 at 5 N)."""

_CHUNK = 8192
"""Frames rendered per block (bounds the temporary arrays to a few MB)."""

MAX_POSITION_MM = 1000.0
"""Largest ``|arc|`` or ``|axial|`` contact position accepted, mm: a metre, far past any array
(such a contact reads nothing); it keeps the kernel's squares and the angles finite."""

MAX_FORCE_N = 1.0e6
"""Largest element force in a frame, and largest calibration load, accepted, N: far above any
grasp (the 8-bit ADC saturates near 1 N per element); it keeps every frame sum finite. A contact
force is bounded more tightly, by :func:`max_contact_force_n`."""

HERTZ_MAX_HALF_WIDTH_RATIO = 0.5
"""Largest Hertz half-width accepted, as a fraction of the tip's contact radius. Hertz theory
takes the contact small against the radius (Johnson, *Contact Mechanics*, 1985, sec. 4.1); at
``b = R/2`` the contact already spans 60 deg of the tip (41 N on the paper's tip), and past
``b = R`` a flat contact is not even geometrically possible."""

MAX_FRAME_ELEMENTS = 64 * 10**6
"""Most elements a stack of frames may hold (10^6 frames of the 8 x 8 array, 512 MB: memory)."""

MAX_ARRAY_SIDE = 10_000
"""Most rows or columns of a :class:`~tactstiff.params.TactileArray` accepted (memory)."""

MAX_COUNTS = 2.0**32
"""Largest ADC reading :func:`two_load_calibration` accepts, counts (a 32-bit converter)."""

MIN_CALIBRATION_STEP_N = 1e-6
"""Smallest ``force_high - force_low`` of :func:`two_load_calibration`, N (keeps the
sensitivity finite)."""


# --- argument checks ------------------------------------------------------------------------


def check_instance(name: str, value: object, cls: type) -> None:
    """TypeError naming ``name`` unless ``value`` is a ``cls``."""
    v.instance(name, value, cls)


def check_scalar(name: str, value: object) -> None:
    """ValueError naming ``name`` unless ``value`` is a single number (not an array)."""
    try:
        shape = np.shape(value)
    except ValueError:  # a ragged sequence
        raise ValueError(f"{name} must be a single number (got {v.show(value)})") from None
    if shape != ():
        raise ValueError(f"{name} must be a single number (got shape {shape})")


def check_rng(rng: object) -> None:
    """ValueError unless ``rng`` is a numpy Generator, an int seed >= 0 or None."""
    if rng is None or isinstance(rng, np.random.Generator):
        return
    if isinstance(rng, (int, np.integer)) and not isinstance(rng, (bool, np.bool_)) and rng >= 0:
        return
    raise ValueError(f"rng must be a numpy Generator, an int seed >= 0 or None (got {v.show(rng)})")


def check_array(array: object) -> TactileArray:
    """``array`` if it is a :class:`~tactstiff.params.TactileArray` of a sane size and pitch."""
    if array is TACTILE_ARRAY:  # the paper's array, known sane: skip the checks
        return array
    check_instance("array", array, TactileArray)
    why = "memory"
    v.integer("array.rows", array.rows, 1, MAX_ARRAY_SIDE, why=why)
    v.integer("array.cols", array.cols, 1, MAX_ARRAY_SIDE, why=why)
    if array.rows * array.cols > MAX_FRAME_ELEMENTS:
        raise ValueError(
            f"array must have at most {MAX_FRAME_ELEMENTS:g} elements (memory; got "
            f"{array.rows} x {array.cols})"
        )
    v.in_open_interval("array.pitch", array.pitch, 0.0, 1.0)
    return array


def check_fingertip(fingertip: object) -> Fingertip:
    """``fingertip`` if it is a :class:`~tactstiff.params.Fingertip` with positive dimensions."""
    if fingertip is FINGERTIP:  # the paper's tip, known sane: skip the checks
        return fingertip
    check_instance("fingertip", fingertip, Fingertip)
    for field in ("core_diameter", "sensor_thickness", "cover_thickness"):
        v.in_open_interval(f"fingertip.{field}", getattr(fingertip, field), 0.0, 1.0)
    return fingertip


def check_model(model: object) -> _Model:
    """``model`` if it is a :class:`~tactstiff.params.TactileModel`."""
    check_instance("model", model, _Model)
    return model


def check_position(name: str, value: ArrayLike) -> np.ndarray:
    """A contact position, mm, as floats in [-:data:`MAX_POSITION_MM`, :data:`MAX_POSITION_MM`]."""
    return v.in_closed_interval(name, value, -MAX_POSITION_MM, MAX_POSITION_MM)


def check_force(name: str, value: ArrayLike) -> np.ndarray:
    """An element or calibration force, N, as floats in [0, :data:`MAX_FORCE_N`]."""
    return v.in_closed_interval(name, value, 0.0, MAX_FORCE_N)


def max_contact_force_n(model: _Model | None = None, fingertip: Fingertip | None = None) -> float:
    """Largest contact force the Hertz line-contact model holds for, N (41.1 N on the paper's
    tip; :meth:`~tactstiff.params.TactileModel.max_contact_force`).

    ``model`` and ``fingertip`` default: the setup in force (:func:`tactstiff.setup.current`).
    """
    s = current()
    model = s.tactile_model if model is None else model
    fingertip = s.fingertip if fingertip is None else fingertip
    check_model(model)
    check_fingertip(fingertip)
    return model.max_contact_force(fingertip.contact_radius)


def check_contact_force(
    name: str,
    value: ArrayLike,
    model: _Model | None = None,
    fingertip: Fingertip | None = None,
) -> np.ndarray:
    """A contact force, N, as floats in [0, :func:`max_contact_force_n`] (Hertz's range).

    ``model`` and ``fingertip`` default: the setup in force (:func:`tactstiff.setup.current`).
    """
    top = max_contact_force_n(model, fingertip)
    return v.in_closed_interval(
        name, value, 0.0, top, why="the Hertz contact no wider than half the tip's radius"
    )


def resolve_parts(
    model: _Model | None, array: TactileArray | None, fingertip: Fingertip | None
) -> tuple[_Model, TactileArray, Fingertip]:
    """``model``, ``array`` and ``fingertip``, each None replaced by the setup in force's."""
    if model is None or array is None or fingertip is None:
        s = current()
        model = s.tactile_model if model is None else model
        array = s.tactile_array if array is None else array
        fingertip = s.fingertip if fingertip is None else fingertip
    return model, array, fingertip


def check_frame_count(names: str, n: int, array: TactileArray) -> None:
    """ValueError naming ``names`` if ``n`` frames of ``array`` exceed the memory bound."""
    if n * array.rows * array.cols > MAX_FRAME_ELEMENTS:
        raise ValueError(
            f"{names} must give at most {MAX_FRAME_ELEMENTS // (array.rows * array.cols)} "
            f"frames of {array.rows} x {array.cols} elements (memory; got {n})"
        )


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
def _kernel_numeric() -> NumericFunctions:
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


def _kernel_cdf(x: ArrayLike, z: float) -> np.ndarray:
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


def check_contacts(
    arc_mm: ArrayLike,
    axial_mm: ArrayLike,
    force_n: ArrayLike,
    array: TactileArray,
    model: _Model | None = None,
    fingertip: Fingertip | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
    """The checked contacts of :func:`ideal_frame`, broadcast and raveled, and whether scalar.

    ``model`` and ``fingertip`` default: the setup in force (:func:`tactstiff.setup.current`).
    """
    arc = check_position("arc_mm", arc_mm)
    axial = check_position("axial_mm", axial_mm)
    force = check_contact_force("force_n", force_n, model, fingertip)
    check_array(array)
    scalar = arc.ndim == axial.ndim == force.ndim == 0
    arc, axial, force = v.broadcast(arc_mm=arc, axial_mm=axial, force_n=force)
    check_frame_count("arc_mm, axial_mm and force_n", arc.size, array)
    return arc.ravel(), axial.ravel(), force.ravel(), scalar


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
        kern = _kernel_numeric().kernel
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
    anti = _kernel_numeric().kernel_cdf_antiderivative
    cdf = _kernel_cdf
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


# --- sensor read-out and calibration --------------------------------------------------------


def as_generator(rng: RNG) -> np.random.Generator:
    """A numpy Generator from a Generator, an int seed >= 0 or None (fresh entropy)."""
    check_rng(rng)
    if isinstance(rng, np.random.Generator):
        return rng
    return np.random.default_rng(rng)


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
        Read-out parameters (noise, ADC, sensitivity); not given (None): the setup in force's
        when the sensor is made (:func:`tactstiff.setup.current`).
    """

    gain: np.ndarray
    offset: np.ndarray
    gain_estimate: np.ndarray
    offset_estimate: np.ndarray
    model: _Model = None  # type: ignore[assignment]  # None: the setup in force's, below

    def __post_init__(self) -> None:
        if self.model is None:
            object.__setattr__(self, "model", current().tactile_model)


def read_raw(
    forces: ArrayLike, sensor: TactileSensor, *, rng: RNG = None, noise: bool = True
) -> np.ndarray:
    """ADC readings of element forces: ``offset + gain * S * f + noise``, rounded and clipped.

    Parameters
    ----------
    forces : array_like
        Element forces, N, finite, shape ``(..., rows, cols)`` of the sensor. Any finite force
        reads: beyond the ADC's range it saturates (0 or ``adc_max``).
    sensor : TactileSensor
        The array read.
    rng : numpy.random.Generator, int or None
        Source of the read-out noise (an int seed >= 0; None: a fresh unseeded generator).
    noise : bool
        Add the read-out noise (quantisation and saturation always apply).

    Returns
    -------
    numpy.ndarray
        ADC counts in ``[0, adc_max]``, the shape of ``forces``.
    """
    check_instance("sensor", sensor, TactileSensor)
    f = v.trailing_shape("forces", v.as_real("forces", forces), sensor.gain.shape)
    noise = v.flag("noise", noise)
    check_rng(rng)
    m = sensor.model
    with np.errstate(over="ignore"):  # a huge force saturates the ADC (clipped below)
        raw = sensor.offset + sensor.gain * m.counts_per_newton * f
        if noise and m.noise_counts > 0:
            raw = raw + m.noise_counts * as_generator(rng).standard_normal(raw.shape)
    return np.clip(np.rint(raw), 0, m.adc_max)


def two_load_calibration(
    raw_low: ArrayLike, raw_high: ArrayLike, force_low: float, force_high: float
) -> tuple[np.ndarray, np.ndarray]:
    """Per-element gain and offset from readings at two known uniform loads (Sec. 4.2).

    ``S g = (r_high - r_low) / (f_high - f_low)``, ``o = r_low - S g f_low``, from the mean
    of the frames given at each load.

    Parameters
    ----------
    raw_low, raw_high : array_like
        ADC frames at each load, counts in [0, :data:`MAX_COUNTS`], shape ``(rows, cols)`` or
        ``(M, rows, cols)`` with ``M >= 1`` (averaged); the same frame shape for both, the
        mean of ``raw_high`` above that of ``raw_low`` at every element (sensitivity > 0).
    force_low, force_high : float
        The known per-element forces, N, in [0, :data:`MAX_FORCE_N`], ``force_high`` above
        ``force_low`` by at least :data:`MIN_CALIBRATION_STEP_N`.

    Returns
    -------
    sensitivity, offset : numpy.ndarray
        Counts per N of each element (``S g``) and its offset, counts, ``(rows, cols)``.
    """
    check_scalar("force_low", force_low)
    check_scalar("force_high", force_high)
    lo = float(check_force("force_low", force_low))
    hi = float(check_force("force_high", force_high))
    if not hi - lo >= MIN_CALIBRATION_STEP_N:
        raise ValueError(
            f"force_high must exceed force_low by at least {MIN_CALIBRATION_STEP_N:g} N "
            f"(got {hi:g} and {lo:g})"
        )
    r_lo = _calibration_frames("raw_low", raw_low)
    r_hi = _calibration_frames("raw_high", raw_high)
    if r_lo.shape[-2:] != r_hi.shape[-2:]:
        raise ValueError(
            f"raw_low (frame shape {r_lo.shape[-2:]}) and raw_high (frame shape "
            f"{r_hi.shape[-2:]}) must have the same frame shape"
        )
    r_lo = r_lo.mean(axis=0) if r_lo.ndim == 3 else r_lo
    r_hi = r_hi.mean(axis=0) if r_hi.ndim == 3 else r_hi
    flat = ~(r_hi > r_lo)
    if flat.any():
        first = tuple(int(i) for i in np.argwhere(flat)[0])
        raise ValueError(
            f"raw_high must read more than raw_low at every element ({int(flat.sum())} of "
            f"{flat.size} do not, first at {first}: a dead element or the loads swapped)"
        )
    sens = (r_hi - r_lo) / (hi - lo)
    return sens, r_lo - sens * lo


def _calibration_frames(name: str, raw: ArrayLike) -> np.ndarray:
    """ADC frames ``(rows, cols)`` or ``(M >= 1, rows, cols)`` in [0, MAX_COUNTS] counts."""
    arr = v.in_closed_interval(name, raw, 0.0, MAX_COUNTS)
    if arr.ndim not in (2, 3) or 0 in arr.shape:
        raise ValueError(
            f"{name} must have shape (rows, cols) or (M, rows, cols) with M, rows, cols >= 1 "
            f"(got shape {arr.shape})"
        )
    return arr


def make_sensor(
    rng: RNG = None, *, model: _Model | None = None, array: TactileArray | None = None
) -> TactileSensor:
    """Draw an array's gain/offset pattern and calibrate it from two known loads.

    Gains are log-normal (``sigma = model.gain_spread``), offsets normal; the calibration
    averages ``model.calibration_frames`` noisy frames unloaded and at
    ``model.calibration_force`` per element.

    Parameters
    ----------
    rng : numpy.random.Generator, int or None
        Source of the pattern and the calibration noise (an int seed >= 0).
    model : TactileModel, optional
        Read-out parameters (default: the setup in force, :func:`tactstiff.setup.current`).
    array : TactileArray, optional
        The array's size (its ``calibration_frames`` frames must fit
        :data:`MAX_FRAME_ELEMENTS`; default: the setup in force).

    Returns
    -------
    TactileSensor
        Gains, offsets and their estimates of shape ``(rows, cols)``.
    """
    s = current()
    model = s.tactile_model if model is None else model
    array = s.tactile_array if array is None else array
    check_model(model)
    check_array(array)
    check_frame_count("model.calibration_frames", model.calibration_frames, array)
    gen = as_generator(rng)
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


def default_sensor(
    finger: int = 1, model: _Model | None = None, array: TactileArray | None = None
) -> TactileSensor:
    """The reproducible sensor of finger 1 or 2 (seed ``model.sensor_seed + finger - 1``).

    ``finger`` the integer 1 or 2; ``model`` and ``array`` default: the setup in force
    (:func:`tactstiff.setup.current`). Cached per ``(finger, model, array)`` (the defaults
    resolved): the same object on every call.
    """
    s = current()
    model = s.tactile_model if model is None else model
    array = s.tactile_array if array is None else array
    finger = v.integer("finger", finger, 1, 2, why="the hand's two fingers")
    check_model(model)
    check_array(array)
    return _default_sensor(finger, model, array)


@cache
def _default_sensor(finger: int, model: _Model, array: TactileArray) -> TactileSensor:
    return make_sensor(model.sensor_seed + finger - 1, model=model, array=array)


def correct(raw: ArrayLike, sensor: TactileSensor) -> np.ndarray:
    """Gain and offset correction: element forces, N, from ADC frames (Sec. 4.2).

    ``raw`` ADC counts in ``[0, adc_max]`` of the sensor's model, shape ``(..., rows, cols)``
    of the sensor; returns element forces, N, of the same shape.
    """
    check_instance("sensor", sensor, TactileSensor)
    m = sensor.model
    counts = v.in_closed_interval("raw", raw, 0.0, float(m.adc_max))
    counts = v.trailing_shape("raw", counts, sensor.gain_estimate.shape)
    return (counts - sensor.offset_estimate) / (sensor.gain_estimate * m.counts_per_newton)


def render_frame(
    arc_mm: ArrayLike,
    axial_mm: ArrayLike,
    force_n: ArrayLike,
    *,
    noise: bool = True,
    rng: RNG = None,
    sensor: TactileSensor | None = None,
    model: _Model | None = None,
    array: TactileArray | None = None,
    fingertip: Fingertip | None = None,
) -> np.ndarray:
    """A calibrated tactile frame of a line contact, N per element (Sec. 4.2).

    Parameters
    ----------
    arc_mm, axial_mm : float or array_like
        Contact position, mm from the array centre, arc measured on the sensing layer
        (contact angle ``arc / 13.3 mm``), ``|.|`` <= :data:`MAX_POSITION_MM`; broadcast with
        ``force_n``.
    force_n : float or array_like
        Normal contact force, N, in [0, :func:`max_contact_force_n`] (41 N on the paper's tip).
    noise : bool
        True: the full read-out chain (gain/offset spread, read-out noise, ADC, two-load
        correction). False: the ideal element forces (:func:`ideal_frame`).
    rng : numpy.random.Generator, int or None
        Read-out noise source (an int seed >= 0; None: fresh unseeded generator).
    sensor : TactileSensor, optional
        The array (default: :func:`default_sensor` of finger 1 for ``model``); its frame shape
        must be ``array``'s.
    model, array, fingertip : TactileModel, TactileArray, Fingertip, optional
        The sensor's model, the array and the tip (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    numpy.ndarray
        ``(rows, cols)`` for scalar input, ``(N, rows, cols)`` for arrays of contacts.
    """
    model, array, fingertip = resolve_parts(model, array, fingertip)
    noise = v.flag("noise", noise)
    check_rng(rng)
    check_array(array)
    if sensor is not None:
        check_instance("sensor", sensor, TactileSensor)
        if sensor.gain.shape != (array.rows, array.cols):
            raise ValueError(
                f"sensor (frame shape {sensor.gain.shape}) does not match array "
                f"({array.rows} x {array.cols})"
            )
    frame = ideal_frame(arc_mm, axial_mm, force_n, model=model, array=array, fingertip=fingertip)
    if not noise:
        return frame
    sensor = default_sensor(1, model, array) if sensor is None else sensor
    return correct(read_raw(frame, sensor, rng=rng), sensor)
