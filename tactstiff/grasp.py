"""Grasp map, contact geometry and finger kinematics (Sec. 3.1, eqs 4-6).

A Cartesian object stiffness controller (Salisbury) maps the commanded object wrench to
fingertip forces with the transpose of the grasp matrix, ``f_tip = G^T f_obj`` (eq 4), and to
joint torques with ``tau = J^T f_tip`` (eq 5); the contact locations (eq 6) enter both. What
the object feels when those locations are wrong, the stiffness error matrix E (Sec. 3.2, eqs
8-11), is :mod:`tactstiff.stiffness`, built on this module.

Vectors and frames: the plane of the grasp, x to the right (towards finger 2), y up, origin
midway between the two level tip centres. Object wrench ``f_obj = [f_x, f_y, tau, f_z]``
(``tau`` about the centre of compliance CC, counter-clockwise positive, ``f_z`` the grasp
force); tip forces ``f_tip = [f1x, f1y, f2x, f2y]``, each the force a finger applies to the
object. Lengths are metres everywhere (the public functions take metres), joint angles
radians, object tilts degrees.

The grasp force is the internal force: equal and opposite tip forces along the line between
the contacts, ``f_z = (f_1 - f_2) . u / 2`` with ``u = (p2 - p1) / |p2 - p1|``. It is the null
space of the net-wrench map ``A``, so ``G^T = [A^+ | N]`` (minimum-norm distribution of
``f_x, f_y, tau`` plus the squeeze ``N = [u, -u]``) and ``W = G^{-T} = [A; N^T / 2]``.

Three small cached sympy derivations are the single source of truth: :func:`derivation` (the
grasp map), :func:`finger_derivation` (the finger Jacobians) and, for the contacts of a tilted
object, :func:`tactstiff.friction.derivation`. Each numeric function generates code
(:func:`tactstiff.codegen.lambdify_named`) only from the one it needs, on first use. Importing
this module runs no sympy.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import NamedTuple

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike
from sympy.polys.matrices import DomainMatrix

from . import friction
from . import validation as v
from .codegen import (
    NumericFunction,
    NumericFunctions,
    cached_derivation,
    lambdify_named,
    lambdify_one,
    scalar_source,
)
from .params import FingerLinkage
from .setup import current

FINGERS = ("parallel", "serial")
"""Finger types: ``parallel`` (tip translates, Sec. 4.1) and ``serial`` (2R, tip rotates)."""

_SINGULAR_RTOL = 1e-9


# --- symbolic derivations -------------------------------------------------------------------


@dataclass(frozen=True)
class GraspDerivation:
    """Symbols and results of the grasp-map derivation, eq 4 (all sympy objects).

    Attributes
    ----------
    x1, y1, x2, y2, c_x, c_y : sympy.Symbol
        Coordinates of contacts 1, 2 and of the CC.
    net_wrench_map : sympy.Matrix
        ``A`` (3x4): tip forces to ``[f_x, f_y, tau]`` about the CC (tau counter-clockwise).
    squeeze : sympy.Matrix
        ``N = [u, -u]`` (4x1), the internal-force direction, ``u`` the unit vector p1 -> p2.
    grasp_map : sympy.Matrix
        ``W = G^{-T} = [A; N^T/2]`` (4x4): tip forces to the object wrench (eq 8).
    grasp_map_transpose : sympy.Matrix
        ``G^T = [A^+ | N]`` (4x4): object wrench to tip forces (eq 4).
    """

    x1: sp.Symbol
    y1: sp.Symbol
    x2: sp.Symbol
    y2: sp.Symbol
    c_x: sp.Symbol
    c_y: sp.Symbol
    net_wrench_map: sp.Matrix
    squeeze: sp.Matrix
    grasp_map: sp.Matrix
    grasp_map_transpose: sp.Matrix


@dataclass(frozen=True)
class FingerDerivation:
    """Forward kinematics and Jacobians of the two finger types, eq 5 (sympy objects).

    Attributes
    ----------
    theta1, theta2, q1, q2, l1, l2, b_x, b_y, o_x, o_y : sympy.Symbol
        Parallel-finger link angles (absolute), serial-finger joint angles (q2 relative), link
        lengths, base position and contact offset from the tip centre.
    parallel_tip, parallel_jacobian : sympy.Matrix
        Forward kinematics of the tip centre and its 2x2 Jacobian; the tip does not rotate,
        so the Jacobian of any point of the tip (any contact) is the same.
    serial_tip, serial_jacobian : sympy.Matrix
        The same for the serial 2R finger at the tip centre.
    serial_contact_jacobian : sympy.Matrix
        Jacobian of the tip point at offset ``(o_x, o_y)`` from the centre: the contact enters J.
    """

    theta1: sp.Symbol
    theta2: sp.Symbol
    q1: sp.Symbol
    q2: sp.Symbol
    l1: sp.Symbol
    l2: sp.Symbol
    b_x: sp.Symbol
    b_y: sp.Symbol
    o_x: sp.Symbol
    o_y: sp.Symbol
    parallel_tip: sp.Matrix
    parallel_jacobian: sp.Matrix
    serial_tip: sp.Matrix
    serial_jacobian: sp.Matrix
    serial_contact_jacobian: sp.Matrix


def net_wrench_map(
    p1: sp.Matrix, p2: sp.Matrix, cc: sp.Matrix, *, clockwise: bool = False
) -> sp.Matrix:
    """Symbolic net-wrench map ``A`` (3x4): tip forces to ``[f_x, f_y, tau]`` about ``cc``.

    The first three rows of the grasp map of eq 4 (``W = G^{-T} = [A; N^T / 2]``): the net
    force of the two tip forces and their torque about the CC, ``tau = sum r_i x f_i`` with
    ``r_i = p_i - cc`` (the 2-D cross product).

    Parameters
    ----------
    p1, p2 : sympy.Matrix, shape (2, 1)
        Contact points of finger 1 and finger 2 (symbols or numbers).
    cc : sympy.Matrix, shape (2, 1)
        Centre of compliance.
    clockwise : bool
        Torque clockwise positive (the sign convention the paper prints in Sec. 3.2) instead of
        counter-clockwise.

    Returns
    -------
    sympy.Matrix, shape (3, 4)
        Columns ``[f1x, f1y, f2x, f2y]``; rows ``f_x``, ``f_y``, ``tau``.
    """
    r1, r2 = p1 - cc, p2 - cc
    sign = -1 if clockwise else 1
    return sp.Matrix(
        [
            [1, 0, 1, 0],
            [0, 1, 0, 1],
            [-sign * r1[1], sign * r1[0], -sign * r2[1], sign * r2[0]],
        ]
    )


def _primitive_denominator(e: sp.Expr) -> sp.Expr:
    """A cancelled ``p / q`` with the integer content of ``q`` moved into ``p``: the form
    ``sympy.simplify`` gives these entries (checked in the tests), in milliseconds."""
    num, den = sp.fraction(e)
    content, den = den.as_content_primitive()
    return sp.expand(num / content) / den


@cached_derivation
def derivation() -> GraspDerivation:
    """Derive ``A``, ``N``, ``W = G^{-T}`` and ``G^T`` for arbitrary contacts and CC (eq 4).

    Returns
    -------
    GraspDerivation
        The symbolic objects; cached (a few hundredths of a second: the pseudo-inverse is
        computed exactly over the field of rational functions).
    """
    x1, y1, x2, y2, c_x, c_y = sp.symbols("x_1 y_1 x_2 y_2 c_x c_y", real=True)
    P1, P2, C = sp.Matrix([x1, y1]), sp.Matrix([x2, y2]), sp.Matrix([c_x, c_y])
    A = net_wrench_map(P1, P2, C)
    u = (P2 - P1) / sp.sqrt((x2 - x1) ** 2 + (y2 - y1) ** 2)
    N = sp.Matrix([u[0], u[1], -u[0], -u[1]])
    # Minimum-norm A^+ = A^T (A A^T)^{-1}, computed over the field of rational functions (its
    # entries come out cancelled); A N = 0, so W G^T = I.
    dA = DomainMatrix.from_Matrix(A).to_field()
    A_pinv = (dA.transpose() * (dA * dA.transpose()).inv()).to_Matrix()
    A_pinv = A_pinv.applyfunc(_primitive_denominator)
    return GraspDerivation(
        x1=x1,
        y1=y1,
        x2=x2,
        y2=y2,
        c_x=c_x,
        c_y=c_y,
        net_wrench_map=A,
        squeeze=N,
        grasp_map=A.col_join(N.T / 2),
        grasp_map_transpose=A_pinv.row_join(N),
    )


@cached_derivation
def finger_derivation() -> FingerDerivation:
    """Derive the parallel-linkage and serial 2R finger kinematics and Jacobians (eq 5).

    Returns
    -------
    FingerDerivation
        Cached (a fraction of a second, mostly ``simplify`` of the serial contact Jacobian).
    """
    theta1, theta2, q1, q2 = sp.symbols("theta_1 theta_2 q_1 q_2", real=True)
    l1, l2 = sp.symbols("l_1 l_2", positive=True)
    b_x, b_y, o_x, o_y = sp.symbols("b_x b_y o_x o_y", real=True)
    base = sp.Matrix([b_x, b_y])
    par_tip = (
        base
        + l1 * sp.Matrix([sp.cos(theta1), sp.sin(theta1)])
        + l2 * sp.Matrix([sp.cos(theta2), sp.sin(theta2)])
    )
    par_J = par_tip.jacobian([theta1, theta2])
    ser_tip = (
        base
        + l1 * sp.Matrix([sp.cos(q1), sp.sin(q1)])
        + l2 * sp.Matrix([sp.cos(q1 + q2), sp.sin(q1 + q2)])
    )
    ser_J = ser_tip.jacobian([q1, q2])
    # A point of the distal link at body offset o_b turns with it (angle q1 + q2); its
    # Jacobian, with o_b = R^T o for the current hand-frame offset o, is J_c + [-o_y, o_x]^T [1 1].
    o_body = sp.Matrix(sp.symbols("ob_x ob_y", real=True))
    rot = sp.Matrix([[sp.cos(q1 + q2), -sp.sin(q1 + q2)], [sp.sin(q1 + q2), sp.cos(q1 + q2)]])
    offset_now = rot.T * sp.Matrix([o_x, o_y])
    ser_Jc = sp.simplify(
        (ser_tip + rot * o_body).jacobian([q1, q2]).subs(dict(zip(o_body, offset_now, strict=True)))
    )
    return FingerDerivation(
        theta1=theta1,
        theta2=theta2,
        q1=q1,
        q2=q2,
        l1=l1,
        l2=l2,
        b_x=b_x,
        b_y=b_y,
        o_x=o_x,
        o_y=o_y,
        parallel_tip=par_tip,
        parallel_jacobian=par_J,
        serial_tip=ser_tip,
        serial_jacobian=ser_J,
        serial_contact_jacobian=ser_Jc,
    )


# --- generated numerics ---------------------------------------------------------------------


@cache
def _grasp_map_numeric() -> NumericFunctions:
    """``grasp_map`` (W) and ``grasp_map_transpose`` (G^T) generated from :func:`derivation`."""
    dv = derivation()
    return lambdify_named(
        {"grasp_map": dv.grasp_map, "grasp_map_transpose": dv.grasp_map_transpose},
        _grasp_symbols(dv),
        docs={
            "grasp_map": "eq 8: W = G^{-T}, tip forces to the object wrench, (..., 4, 4)",
            "grasp_map_transpose": "eq 4: G^T, object wrench to tip forces, (..., 4, 4)",
        },
    )


def _grasp_symbols(dv: GraspDerivation) -> dict[str, sp.Symbol]:
    """Keyword names of the contact and CC coordinates of the generated grasp-map functions."""
    return {"x1": dv.x1, "y1": dv.y1, "x2": dv.x2, "y2": dv.y2, "cx": dv.c_x, "cy": dv.c_y}


@cache
def _tip_forces_numeric() -> NumericFunction:
    """``G^T f_obj`` generated as one (4, 1) matrix: the product is taken symbolically, so no
    4x4 matrix is built per call."""
    dv = derivation()
    names = ("f_x", "f_y", "tau", "f_z")
    f = dict(zip(names, sp.symbols(names, real=True), strict=True))
    product = dv.grasp_map_transpose * sp.Matrix(list(f.values()))
    args = {**f, **_grasp_symbols(dv)}
    return lambdify_one("tip_forces", product, args, "eq 4: f_tip = G^T f_obj, (..., 4, 1)")


def tip_forces_source(name: str = "tip_forces") -> str:
    """Scalar Python source of ``f_tip = G^T f_obj`` (eq 4), for the compiled simulation.

    The same symbolic product as :func:`tip_forces`, printed by
    :func:`tactstiff.codegen.scalar_source`: arguments ``(f_x, f_y, tau, f_z, x1, y1, x2, y2,
    cx, cy)``, returns ``(f1x, f1y, f2x, f2y)``, N.
    """
    numeric = _tip_forces_numeric()
    dv = derivation()
    names = ("f_x", "f_y", "tau", "f_z")
    symbols = {**dict(zip(names, sp.symbols(names, real=True), strict=True)), **_grasp_symbols(dv)}
    return scalar_source(name, list(numeric.expr), symbols, "eq 4: f_tip = G^T f_obj")


@cache
def _contacts_numeric() -> NumericFunctions:
    """Contacts ``[p1 | p2]`` and tip-centre half-span of :func:`tactstiff.friction.derivation`."""
    fr = friction.derivation()
    return lambdify_named(
        {"contacts": fr.contact_1.row_join(fr.contact_2), "half_span": fr.half_span},
        {"xi": fr.xi, "r_f": fr.r_f, "d": fr.d},
        docs={
            "contacts": "Sec. 2, Fig. 1: contact points [p1 | p2] (columns), (..., 2, 2)",
            "half_span": "Sec. 2, Fig. 1: half the distance between the tip centres",
        },
    )


@cache
def _finger_numeric() -> NumericFunctions:
    """Forward kinematics and Jacobians of :func:`finger_derivation` (eq 5), generated once.

    Keyword arguments: joint angles ``theta_1, theta_2`` (parallel, absolute) or ``q_1, q_2``
    (serial, q_2 relative), links ``l_1, l_2``, base ``b_x, b_y`` and, for the serial contact
    Jacobian, the contact offset ``o_x, o_y``.
    """
    dv = finger_derivation()
    fin = {"l_1": dv.l1, "l_2": dv.l2, "b_x": dv.b_x, "b_y": dv.b_y}
    parallel = {"theta_1": dv.theta1, "theta_2": dv.theta2, **fin}
    serial = {"q_1": dv.q1, "q_2": dv.q2, **fin}
    parallel_functions = lambdify_named(
        {"parallel_tip": dv.parallel_tip, "parallel_jacobian": dv.parallel_jacobian},
        parallel,
        docs={
            "parallel_tip": "parallel finger: tip centre, (..., 2, 1)",
            "parallel_jacobian": "eq 5: parallel finger Jacobian, (..., 2, 2)",
        },
    )
    serial_tip = lambdify_one(
        "serial_tip", dv.serial_tip, serial, "serial 2R finger: tip centre, (..., 2, 1)"
    )
    serial_contact_jacobian = lambdify_one(
        "serial_contact_jacobian",
        dv.serial_contact_jacobian,
        {**serial, "o_x": dv.o_x, "o_y": dv.o_y},
        "eq 5: serial 2R finger Jacobian of the contact at offset (o_x, o_y), (..., 2, 2)",
    )
    return NumericFunctions(
        {
            **parallel_functions,
            "serial_tip": serial_tip,
            "serial_contact_jacobian": serial_contact_jacobian,
        }
    )


# --- input checks ---------------------------------------------------------------------------


def as_points(name: str, value: ArrayLike) -> np.ndarray:
    """Check that ``value`` holds planar points, shape ``(..., 2)`` (x, y in metres).

    Parameters
    ----------
    name : str
        Argument name, for the error message.
    value : array_like
        The points.

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        ``value`` as a float array.

    Raises
    ------
    ValueError
        If ``value`` is not real, is NaN or infinite, exceeds 1e6 m in magnitude, or its last
        axis is not of length 2.
    """
    arr = v.bounded(name, value, v.MAX_LENGTH, "m")
    if arr.shape[-1:] != (2,):
        raise ValueError(f"{name} must have shape (..., 2): (x, y) in metres (got {arr.shape})")
    return arr


MAX_FORCE = 1e9
"""Largest force or torque component accepted, N or N m (no hand comes near it)."""


def _side(side: int) -> int:
    if side not in (1, 2):
        raise ValueError(f"side must be 1 (left finger) or 2 (right finger) (got {side!r})")
    return side


def _contact_pair(p1: ArrayLike, p2: ArrayLike, cc: ArrayLike | None):
    p1, p2 = as_points("p1", p1), as_points("p2", p2)
    cc = as_points("cc", (0.0, 0.0) if cc is None else cc)
    p1, p2, cc = v.broadcast(p1=p1, p2=p2, cc=cc)
    sep = np.hypot(*np.moveaxis(p2 - p1, -1, 0))
    scale = np.maximum(np.maximum(np.abs(p1).max(axis=-1), np.abs(p2).max(axis=-1)), sep)
    bad = sep < np.maximum(1e-12 * scale, v.MIN_LENGTH)
    if np.any(bad):
        raise ValueError(
            f"contacts p1 and p2 coincide (closer than {v.MIN_LENGTH:g} m or 1e-12 of their "
            "distance from the origin): the grasp map is singular"
        )
    return p1, p2, cc


# --- grasp map ------------------------------------------------------------------------------


def _grasp_args(p1: ArrayLike, p2: ArrayLike, cc: ArrayLike | None) -> dict[str, np.ndarray]:
    """Checked keyword arguments of the generated grasp-map functions."""
    p1, p2, cc = _contact_pair(p1, p2, cc)
    x1, y1, x2, y2 = p1[..., 0], p1[..., 1], p2[..., 0], p2[..., 1]
    return {"x1": x1, "y1": y1, "x2": x2, "y2": y2, "cx": cc[..., 0], "cy": cc[..., 1]}


def grasp_map(p1: ArrayLike, p2: ArrayLike, cc: ArrayLike | None = None) -> np.ndarray:
    """``W = G^{-T}``: tip forces ``[f1x, f1y, f2x, f2y]`` to ``f_obj = [f_x, f_y, tau, f_z]``.

    Rows: net force, torque about ``cc`` (counter-clockwise positive), and the grasp
    (internal) force ``f_z = (f_1 - f_2) . u / 2``, ``u`` the unit vector from contact 1 to
    contact 2 (eq 8, rigid convention).

    Parameters
    ----------
    p1, p2 : array_like, shape (..., 2)
        Contact points of finger 1 and finger 2, m, in the hand frame.
    cc : array_like, shape (..., 2), optional
        Centre of compliance, m (default the origin).

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)

    Raises
    ------
    ValueError
        If the contacts coincide (the map is singular).
    """
    return _grasp_map_numeric().grasp_map(**_grasp_args(p1, p2, cc))


def grasp_map_transpose(p1: ArrayLike, p2: ArrayLike, cc: ArrayLike | None = None) -> np.ndarray:
    """``G^T``: object wrench ``[f_x, f_y, tau, f_z]`` to tip forces ``[f1x, f1y, f2x, f2y]``.

    Eq 4, ``f_tip = G^T f_obj``: the minimum-norm tip forces that produce ``[f_x, f_y, tau]``
    about ``cc``, plus the squeeze ``f_z`` along the line between the contacts (finger 1
    pushes towards contact 2 with ``f_z u``, finger 2 with ``-f_z u``). Inverse of
    :func:`grasp_map`.

    Parameters
    ----------
    p1, p2 : array_like, shape (..., 2)
        Contact points, m.
    cc : array_like, shape (..., 2), optional
        Centre of compliance, m (default the origin).

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)
    """
    return _grasp_map_numeric().grasp_map_transpose(**_grasp_args(p1, p2, cc))


def tip_forces(
    f_obj: ArrayLike,
    p1: ArrayLike,
    p2: ArrayLike,
    cc: ArrayLike | None = None,
    *,
    check: bool = True,
) -> np.ndarray:
    """Tip forces ``f_tip = G^T f_obj`` (eq 4).

    Parameters
    ----------
    f_obj : array_like, shape (..., 4)
        Commanded object wrench ``[f_x, f_y, tau, f_z]``, N, N, N m, N; each
        at most 1e9 in magnitude.
    p1, p2 : array_like, shape (..., 2)
        Contact points, m.
    cc : array_like, shape (..., 2), optional
        Centre of compliance, m (default the origin).

    check : bool
        Validate the arguments (a person's call). False for a caller that holds float arrays
        of the stated shapes already, such as the simulation's servo tick (``cc`` given).

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        ``[f1x, f1y, f2x, f2y]``, N.
    """
    if not check:
        f_x, f_y, tau, f_z = np.moveaxis(f_obj, -1, 0)
        points = {"x1": p1[..., 0], "y1": p1[..., 1], "x2": p2[..., 0], "y2": p2[..., 1]}
        centre = {"cx": cc[..., 0], "cy": cc[..., 1]}
        return _tip_forces_numeric()(f_x=f_x, f_y=f_y, tau=tau, f_z=f_z, **points, **centre)[..., 0]
    f_obj = v.trailing_shape("f_obj", v.bounded("f_obj", f_obj, MAX_FORCE, "N"), (4,))
    f_x, f_y, tau, f_z = np.moveaxis(f_obj, -1, 0)
    product = _tip_forces_numeric()(f_x=f_x, f_y=f_y, tau=tau, f_z=f_z, **_grasp_args(p1, p2, cc))
    return product[..., 0]


def object_wrench(
    f_tip: ArrayLike, p1: ArrayLike, p2: ArrayLike, cc: ArrayLike | None = None
) -> np.ndarray:
    """Object wrench ``f_obj = G^{-T} f_tip`` (eqs 4 and 8).

    Parameters
    ----------
    f_tip : array_like, shape (..., 4)
        Tip forces ``[f1x, f1y, f2x, f2y]``, N, each at most 1e9 in
        magnitude.
    p1, p2, cc : array_like, shape (..., 2)
        As in :func:`grasp_map`.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        ``[f_x, f_y, tau, f_z]``, N, N, N m, N.
    """
    f_tip = v.trailing_shape("f_tip", v.bounded("f_tip", f_tip, MAX_FORCE, "N"), (4,))
    W = grasp_map(p1, p2, cc)
    v.broadcast(f_tip=f_tip[..., None, :], p1=W)
    return np.einsum("...ij,...j->...i", W, f_tip)


class GraspGeometry(NamedTuple):
    """Rigid grasp of Sec. 2: contact points ``p1, p2`` and tip centres ``c1, c2``, m."""

    p1: np.ndarray
    p2: np.ndarray
    c1: np.ndarray
    c2: np.ndarray


def grasp_geometry(tilt_deg: ArrayLike, tip_radius: ArrayLike, width: ArrayLike) -> GraspGeometry:
    """Contacts and tip centres of a width-``d`` object tilted by ``xi`` (Sec. 2, Fig. 1).

    From :func:`tactstiff.friction.derivation`: tip centres ``(-+a, 0)``,
    ``a = (d/2 + r_f)/cos xi``; contacts ``p1 = c1 + r_f n``, ``p2 = c2 - r_f n``.

    Parameters
    ----------
    tilt_deg : float or array_like
        Object tilt ``xi``, degrees, counter-clockwise positive, in (-90, 90).
    tip_radius, width : float or array_like
        ``r_f``, 0 or in [1e-12, 1e6], and ``d`` in [1e-12, 1e6], m.

    Returns
    -------
    GraspGeometry
        Arrays of shape (..., 2).
    """
    xi = np.radians(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0))
    r_f = v.length("tip_radius", tip_radius, allow_zero=True)
    d = v.length("width", width)
    xi, r_f, d = v.broadcast(tilt_deg=xi, tip_radius=r_f, width=d)
    numeric = _contacts_numeric()
    pts = numeric.contacts(xi=xi, r_f=r_f, d=d)
    a = np.asarray(numeric.half_span(xi=xi, r_f=r_f, d=d), dtype=float)
    zero = np.zeros_like(a)
    c1, c2 = np.stack([-a, zero], axis=-1), np.stack([a, zero], axis=-1)
    return GraspGeometry(pts[..., 0], pts[..., 1], *np.broadcast_arrays(c1, c2))


# --- finger kinematics ----------------------------------------------------------------------


def _base(side: int, linkage: FingerLinkage) -> tuple[float, float]:
    sign = -1.0 if _side(side) == 1 else 1.0
    return sign * linkage.base_x, linkage.base_y


def _links(side: int, linkage: FingerLinkage) -> dict[str, float]:
    """Link and base keyword arguments of the generated finger functions."""
    b_x, b_y = _base(side, linkage)
    return {"l_1": linkage.proximal_length, "l_2": linkage.distal_length, "b_x": b_x, "b_y": b_y}


def _joints(q: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    q = v.as_real("q", q)
    if q.shape[-1:] != (2,):
        raise ValueError(f"q must have shape (..., 2): two joint angles in radians (got {q.shape})")
    return q[..., 0], q[..., 1]


def finger_forward_kinematics(
    q: ArrayLike,
    finger: str = "parallel",
    *,
    side: int = 1,
    linkage: FingerLinkage | None = None,
) -> np.ndarray:
    """Tip-centre position of one finger, m, shape (..., 2).

    Parameters
    ----------
    q : array_like, shape (..., 2)
        Joint angles, rad. ``parallel``: absolute angles of the proximal and distal links from
        +x (each set by a base motor through the parallelogram, Sec. 4.1); ``serial``:
        shoulder angle from +x and elbow angle relative to the proximal link.
    finger : {"parallel", "serial"}
    side : {1, 2}
        Finger 1 (left, base at ``(-base_x, base_y)``) or 2 (right).
    linkage : FingerLinkage, optional
        Link lengths and base position (assumed; :class:`~tactstiff.params.FingerLinkage`;
        default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    numpy.ndarray, shape (..., 2)
    """
    v.one_of("finger", finger, FINGERS)
    linkage = current().finger_linkage if linkage is None else linkage
    t1, t2 = _joints(q)
    fin = _links(side, linkage)
    if finger == "parallel":
        return _finger_numeric().parallel_tip(theta_1=t1, theta_2=t2, **fin)[..., 0]
    return _finger_numeric().serial_tip(q_1=t1, q_2=t2, **fin)[..., 0]


def finger_jacobian(
    q: ArrayLike,
    finger: str = "parallel",
    *,
    side: int = 1,
    contact_offset: ArrayLike | None = None,
    linkage: FingerLinkage | None = None,
) -> np.ndarray:
    """Jacobian of the contact point, ``v_contact = J q_dot``, shape (..., 2, 2), m/rad.

    ``tau = J^T f_tip`` (eq 5). For the parallel finger the tip does not rotate, so J is the
    tip-centre Jacobian whatever the contact location; for the serial finger the contact,
    a point of the distal link at ``contact_offset`` from the tip centre, enters J:
    ``J = J_c + [-o_y, o_x]^T [1, 1]``.

    Parameters
    ----------
    q : array_like, shape (..., 2)
        Joint angles, rad (see :func:`finger_forward_kinematics`).
    finger : {"parallel", "serial"}
    side : {1, 2}
    contact_offset : array_like, shape (..., 2), optional
        Contact minus tip centre, m, in the hand frame (default: the tip centre).
    linkage : FingerLinkage, optional
        As in :func:`finger_forward_kinematics`.

    Returns
    -------
    numpy.ndarray, shape (..., 2, 2)

    Raises
    ------
    ValueError
        If the finger is at a kinematic singularity (``det J = 0``).
    """
    v.one_of("finger", finger, FINGERS)
    linkage = current().finger_linkage if linkage is None else linkage
    t1, t2 = _joints(q)
    fin = _links(side, linkage)
    if finger == "parallel":
        J = _finger_numeric().parallel_jacobian(theta_1=t1, theta_2=t2, **fin)
    else:
        o = as_points("contact_offset", (0.0, 0.0) if contact_offset is None else contact_offset)
        J = _finger_numeric().serial_contact_jacobian(
            q_1=t1, q_2=t2, **fin, o_x=o[..., 0], o_y=o[..., 1]
        )
    det = np.linalg.det(J)
    if np.any(np.abs(det) <= _SINGULAR_RTOL * linkage.proximal_length * linkage.distal_length):
        raise ValueError(
            f"finger {side} ({finger}) is at a kinematic singularity (det J = 0): "
            "its links are aligned with the contact, no tip force can be resolved"
        )
    return J


def finger_inverse_kinematics(
    tip: ArrayLike,
    finger: str = "parallel",
    *,
    side: int = 1,
    linkage: FingerLinkage | None = None,
) -> np.ndarray:
    """Joint angles that put the tip centre at ``tip``, rad, shape (..., 2).

    The elbow branch follows ``linkage.elbow_out`` (elbows away from the grasp).

    Parameters
    ----------
    tip : array_like, shape (..., 2)
        Tip-centre position, m, in the hand frame.
    finger, side, linkage
        As in :func:`finger_forward_kinematics`.

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        ``[theta_1, theta_2]`` (parallel) or ``[q_1, q_2]`` (serial), rad.

    Raises
    ------
    ValueError
        If ``tip`` is out of the finger's reach.
    """
    v.one_of("finger", finger, FINGERS)
    linkage = current().finger_linkage if linkage is None else linkage
    tip = as_points("tip", tip)
    bx, by = _base(side, linkage)
    l1, l2 = linkage.proximal_length, linkage.distal_length
    dx, dy = tip[..., 0] - bx, tip[..., 1] - by
    cos_elbow = (dx**2 + dy**2 - l1**2 - l2**2) / (2 * l1 * l2)
    if np.any(np.abs(cos_elbow) > 1):
        raise ValueError(f"tip is out of the reach of finger {side} (links {l1:g} m, {l2:g} m)")
    outward = -1.0 if side == 1 else 1.0  # finger 1's elbow to the left: clockwise bend
    elbow = (outward if linkage.elbow_out else -outward) * np.arccos(cos_elbow)
    shoulder = np.arctan2(dy, dx) - np.arctan2(l2 * np.sin(elbow), l1 + l2 * np.cos(elbow))
    if finger == "parallel":
        return np.stack([shoulder, shoulder + elbow], axis=-1)
    return np.stack([shoulder, elbow], axis=-1)
