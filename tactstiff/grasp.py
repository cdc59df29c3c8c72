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
object, :func:`tactstiff.friction.derivation`. Each numeric function lambdifies only the one it
needs on first use. Importing this module runs no sympy.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import NamedTuple

import numpy as np
import sympy as sp
from sympy.polys.matrices import DomainMatrix

from . import friction
from . import validation as v
from .params import FINGER_LINKAGE, FingerLinkage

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


def _net_wrench_map(p1, p2, cc, clockwise=False):
    """``A``: rows f_x, f_y, tau about ``cc`` (2-D cross product r x f)."""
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


@cache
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
    A = _net_wrench_map(P1, P2, C)
    u = (P2 - P1) / sp.sqrt((x2 - x1) ** 2 + (y2 - y1) ** 2)
    N = sp.Matrix([u[0], u[1], -u[0], -u[1]])
    # Minimum-norm A^+ = A^T (A A^T)^{-1}, computed over the field of rational functions (its
    # entries come out cancelled); A N = 0, so W G^T = I.
    dA = DomainMatrix.from_Matrix(A).to_field()
    A_pinv = (dA.transpose() * (dA * dA.transpose()).inv()).to_Matrix()
    A_pinv = A_pinv.applyfunc(_primitive_denominator)
    return GraspDerivation(
        x1=x1, y1=y1, x2=x2, y2=y2, c_x=c_x, c_y=c_y, net_wrench_map=A, squeeze=N,
        grasp_map=A.col_join(N.T / 2), grasp_map_transpose=A_pinv.row_join(N),
    )  # fmt: skip


@cache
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
    par_tip = base + l1 * sp.Matrix([sp.cos(theta1), sp.sin(theta1)]) + l2 * sp.Matrix(
        [sp.cos(theta2), sp.sin(theta2)]
    )
    par_J = par_tip.jacobian([theta1, theta2])
    ser_tip = base + l1 * sp.Matrix([sp.cos(q1), sp.sin(q1)]) + l2 * sp.Matrix(
        [sp.cos(q1 + q2), sp.sin(q1 + q2)]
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
        theta1=theta1, theta2=theta2, q1=q1, q2=q2, l1=l1, l2=l2, b_x=b_x, b_y=b_y,
        o_x=o_x, o_y=o_y, parallel_tip=par_tip, parallel_jacobian=par_J, serial_tip=ser_tip,
        serial_jacobian=ser_J, serial_contact_jacobian=ser_Jc,
    )  # fmt: skip


# --- lambdified numerics --------------------------------------------------------------------


def _matrix_function(m: sp.Matrix, args):
    """Lambdify every entry of ``m``; the result broadcasts to ``(..., rows, cols)``."""
    rows, cols = m.shape
    f = sp.lambdify(args, list(m), "numpy", cse=True)

    def evaluate(*values):
        entries = [np.asarray(e, dtype=float) for e in f(*values)]
        entries = np.broadcast_arrays(*entries, *[np.asarray(x, dtype=float) for x in values])
        out = np.stack(entries[: rows * cols], axis=-1)
        return out.reshape((*out.shape[:-1], rows, cols))

    return evaluate


@cache
def _grasp_map_numeric():
    """``(W, G^T)`` lambdified from :func:`derivation`, arguments ``(x1, y1, x2, y2, cx, cy)``."""
    dv = derivation()
    g = (dv.x1, dv.y1, dv.x2, dv.y2, dv.c_x, dv.c_y)
    return _matrix_function(dv.grasp_map, g), _matrix_function(dv.grasp_map_transpose, g)


@cache
def _tip_forces_numeric():
    """``G^T f_obj`` as four lambdified entries of ``(f_x, f_y, tau, f_z, x1, y1, x2, y2, cx,
    cy)``: the product taken symbolically, so no 4x4 matrix is built per call."""
    dv = derivation()
    f = sp.symbols("f_x f_y tau f_z", real=True)
    product = dv.grasp_map_transpose * sp.Matrix(f)
    return sp.lambdify((*f, dv.x1, dv.y1, dv.x2, dv.y2, dv.c_x, dv.c_y), list(product),
                       "numpy", cse=True)  # fmt: skip


@cache
def _contacts_numeric():
    """Contacts ``[p1 | p2]`` and tip-centre half-span of :func:`tactstiff.friction.derivation`."""
    fr = friction.derivation()
    geo = (fr.xi, fr.r_f, fr.d)
    return (_matrix_function(fr.contact_1.row_join(fr.contact_2), geo),
            sp.lambdify(geo, fr.half_span, "numpy"))  # fmt: skip


@dataclass(frozen=True)
class _FingerNumeric:
    parallel_tip: object
    parallel_jacobian: object
    serial_tip: object
    serial_contact_jacobian: object


@cache
def _finger_numeric() -> _FingerNumeric:
    """Lambdify :func:`finger_derivation` (numpy backend)."""
    dv = finger_derivation()
    fin = (dv.l1, dv.l2, dv.b_x, dv.b_y)
    return _FingerNumeric(
        parallel_tip=_matrix_function(dv.parallel_tip, (dv.theta1, dv.theta2, *fin)),
        parallel_jacobian=_matrix_function(dv.parallel_jacobian, (dv.theta1, dv.theta2, *fin)),
        serial_tip=_matrix_function(dv.serial_tip, (dv.q1, dv.q2, *fin)),
        serial_contact_jacobian=_matrix_function(
            dv.serial_contact_jacobian, (dv.q1, dv.q2, *fin, dv.o_x, dv.o_y)
        ),
    )


# --- input checks ---------------------------------------------------------------------------


def _points(name: str, value) -> np.ndarray:
    arr = v.as_real(name, value)
    if arr.shape[-1:] != (2,):
        raise ValueError(f"{name} must have shape (..., 2): (x, y) in metres (got {arr.shape})")
    return arr


def _choice(name: str, value: str, allowed) -> str:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(allowed)} (got {value!r})")
    return value


def _side(side) -> int:
    if side not in (1, 2):
        raise ValueError(f"side must be 1 (left finger) or 2 (right finger) (got {side!r})")
    return side


def _contact_pair(p1, p2, cc):
    p1, p2 = _points("p1", p1), _points("p2", p2)
    cc = _points("cc", (0.0, 0.0) if cc is None else cc)
    sep = np.hypot(*np.moveaxis(p2 - p1, -1, 0))
    scale = np.maximum(np.maximum(np.abs(p1).max(axis=-1), np.abs(p2).max(axis=-1)), sep)
    bad = sep <= 1e-12 * np.maximum(scale, 1e-300)
    if np.any(bad):
        raise ValueError("contacts p1 and p2 coincide: the grasp map is singular")
    return p1, p2, cc


# --- grasp map ------------------------------------------------------------------------------


def _grasp_args(p1, p2, cc):
    p1, p2, cc = _contact_pair(p1, p2, cc)
    return (p1[..., 0], p1[..., 1], p2[..., 0], p2[..., 1], cc[..., 0], cc[..., 1])


def grasp_map(p1, p2, cc=None) -> np.ndarray:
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
    return _grasp_map_numeric()[0](*_grasp_args(p1, p2, cc))


def grasp_map_transpose(p1, p2, cc=None) -> np.ndarray:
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
    return _grasp_map_numeric()[1](*_grasp_args(p1, p2, cc))


def tip_forces(f_obj, p1, p2, cc=None) -> np.ndarray:
    """Tip forces ``f_tip = G^T f_obj`` (eq 4), shape (..., 4), N; ``f_obj`` shape (..., 4)."""
    f_obj = v.as_real("f_obj", f_obj)
    if f_obj.shape[-1:] != (4,):
        raise ValueError(f"f_obj must have shape (..., 4), [f_x, f_y, tau, f_z] (got "
                         f"{f_obj.shape})")  # fmt: skip
    args = _grasp_args(p1, p2, cc)
    entries = _tip_forces_numeric()(*np.moveaxis(f_obj, -1, 0), *args)
    return np.stack(np.broadcast_arrays(*entries), axis=-1)


def object_wrench(f_tip, p1, p2, cc=None) -> np.ndarray:
    """Object wrench ``f_obj = G^{-T} f_tip``, shape (..., 4) ([N, N, N m, N])."""
    f_tip = v.as_real("f_tip", f_tip)
    return np.einsum("...ij,...j->...i", grasp_map(p1, p2, cc), f_tip)


class GraspGeometry(NamedTuple):
    """Rigid grasp of Sec. 2: contact points ``p1, p2`` and tip centres ``c1, c2``, m."""

    p1: np.ndarray
    p2: np.ndarray
    c1: np.ndarray
    c2: np.ndarray


def grasp_geometry(xi_deg, tip_radius, width) -> GraspGeometry:
    """Contacts and tip centres of a width-``d`` object tilted by ``xi`` (Sec. 2, Fig. 1).

    From :func:`tactstiff.friction.derivation`: tip centres ``(-+a, 0)``,
    ``a = (d/2 + r_f)/cos xi``; contacts ``p1 = c1 + r_f n``, ``p2 = c2 - r_f n``.

    Parameters
    ----------
    xi_deg : float or array_like
        Object tilt, degrees, counter-clockwise positive, in (-90, 90).
    tip_radius, width : float or array_like
        ``r_f >= 0`` and ``d > 0``, m.

    Returns
    -------
    GraspGeometry
        Arrays of shape (..., 2).
    """
    xi = np.radians(v.in_open_interval("xi_deg", xi_deg, -90.0, 90.0))
    r_f = v.nonnegative("tip_radius", tip_radius)
    d = v.positive("width", width)
    contacts, half_span = _contacts_numeric()
    pts = contacts(xi, r_f, d)
    a = np.asarray(half_span(xi, r_f, d), dtype=float)
    zero = np.zeros_like(a)
    c1, c2 = np.stack([-a, zero], axis=-1), np.stack([a, zero], axis=-1)
    return GraspGeometry(pts[..., 0], pts[..., 1], *np.broadcast_arrays(c1, c2))


# --- finger kinematics ----------------------------------------------------------------------


def _base(side: int, linkage: FingerLinkage) -> tuple[float, float]:
    sign = -1.0 if _side(side) == 1 else 1.0
    return sign * linkage.base_x, linkage.base_y


def _joints(q) -> tuple[np.ndarray, np.ndarray]:
    q = v.as_real("q", q)
    if q.shape[-1:] != (2,):
        raise ValueError(f"q must have shape (..., 2): two joint angles in radians (got {q.shape})")
    return q[..., 0], q[..., 1]


def finger_forward_kinematics(
    q, finger: str = "parallel", *, side: int = 1, linkage: FingerLinkage = FINGER_LINKAGE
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
    linkage : FingerLinkage
        Link lengths and base position (assumed; :class:`~tactstiff.params.FingerLinkage`).
    """
    _choice("finger", finger, FINGERS)
    t1, t2 = _joints(q)
    fin = (linkage.proximal_length, linkage.distal_length, *_base(side, linkage))
    f = _finger_numeric().parallel_tip if finger == "parallel" else _finger_numeric().serial_tip
    return f(t1, t2, *fin)[..., 0]


def finger_jacobian(
    q,
    finger: str = "parallel",
    *,
    side: int = 1,
    contact_offset=None,
    linkage: FingerLinkage = FINGER_LINKAGE,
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
    linkage : FingerLinkage

    Raises
    ------
    ValueError
        If the finger is at a kinematic singularity (``det J = 0``).
    """
    _choice("finger", finger, FINGERS)
    t1, t2 = _joints(q)
    fin = (linkage.proximal_length, linkage.distal_length, *_base(side, linkage))
    if finger == "parallel":
        J = _finger_numeric().parallel_jacobian(t1, t2, *fin)
    else:
        o = _points("contact_offset", (0.0, 0.0) if contact_offset is None else contact_offset)
        J = _finger_numeric().serial_contact_jacobian(t1, t2, *fin, o[..., 0], o[..., 1])
    det = np.linalg.det(J)
    if np.any(np.abs(det) <= _SINGULAR_RTOL * linkage.proximal_length * linkage.distal_length):
        raise ValueError(
            f"finger {side} ({finger}) is at a kinematic singularity (det J = 0): "
            "its links are aligned with the contact, no tip force can be resolved"
        )
    return J


def finger_inverse_kinematics(
    tip, finger: str = "parallel", *, side: int = 1, linkage: FingerLinkage = FINGER_LINKAGE
) -> np.ndarray:
    """Joint angles that put the tip centre at ``tip``, rad, shape (..., 2).

    The elbow branch follows ``linkage.elbow_out`` (elbows away from the grasp).

    Parameters
    ----------
    tip : array_like, shape (..., 2)
        Tip-centre position, m, in the hand frame.
    finger, side, linkage
        As in :func:`finger_forward_kinematics`.

    Raises
    ------
    ValueError
        If ``tip`` is out of the finger's reach.
    """
    _choice("finger", finger, FINGERS)
    tip = _points("tip", tip)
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
