"""Grasp kinematics and the stiffness error matrix E (Sec. 3, eqs 3-11).

A Cartesian object stiffness controller (Salisbury) commands an object wrench
``f_obj = K_obj dx_obj`` (eq 3), maps it to fingertip forces with the transpose of the grasp
matrix, ``f_tip = G^T f_obj`` (eq 4), and to joint torques with ``tau = J^T f_tip`` (eq 5).
It computes ``G`` and ``J`` from where it *believes* the contacts are ("calc"); the object feels
the torques through the *actual* contacts ("act"), so

    f_obj = G_act^{-T} J_act^{-T} J_calc^T G_calc^T K_obj dx_obj = E K_obj dx_obj   (eqs 10-11).

Eq 8 as printed reads ``G_act^{-T} J_act^T tau``; mapping joint torques back to tip forces
needs the inverse transpose ``J_act^{-T}``, which is what is meant and what is used here.

Vectors and frames: the plane of the grasp, x to the right (towards finger 2), y up, origin
midway between the two level tip centres. Object wrench ``f_obj = [f_x, f_y, tau, f_z]``
(``tau`` about the centre of compliance CC, ``f_z`` the grasp force); tip forces
``f_tip = [f1x, f1y, f2x, f2y]``, each the force a finger applies to the object;
displacement ``dx_obj = [x, y, theta, 1]`` (the 1 carries the grasp-force set-point in the
last column of ``K_obj``). Lengths are metres everywhere (the public functions take metres),
joint angles radians, object tilts degrees.

Two geometric conventions for E (parallel-linkage finger, controller assuming ``xi_calc``):

``rigid`` (default)
    A rigid object of width ``d`` tilted by ``xi`` (counter-clockwise positive) between level
    tip centres; actual contacts ``p1 = c1 + r_f n``, ``p2 = c2 - r_f n`` from
    :func:`tactstiff.friction.derivation`; the controller's model is the same grasp at
    ``xi_calc`` (``(-d/2, 0)``, ``(d/2, 0)`` for ``xi_calc = 0``), the CC at the midpoint of the
    contacts (the origin, for actual and calculated alike). The grasp force is the internal
    force: equal and opposite tip forces along the line between the contacts,
    ``f_z = (f_1 - f_2) . u / 2`` with ``u = (p2 - p1) / |p2 - p1|``. It is the null space of the
    net-wrench map, so ``G^T = [A^+ | N]`` (minimum-norm distribution of ``f_x, f_y, tau`` plus
    the squeeze ``N = [u, -u]``) and ``W = G^{-T} = [A; N^T / 2]``. At the symmetric CC the
    matrix is the same in clockwise conventions.

``paper``
    The convention that reproduces the matrix printed in Sec. 3.2: finger 1 is the right
    finger and ``f_z`` its squeeze (normal) force, ``f_x`` is carried by finger 2, ``f_y`` is
    split equally; the actual contact pair is the assumed pair translated rigidly by finger 1's
    contact-location error ``r_f (e_x - n)`` (so it stays level and ``d`` apart); tilt and
    torque are clockwise positive.

The sympy derivation (:func:`derivation`, cached) is the single source of truth; the numeric
functions are lambdified from it on first use. Importing this module runs no sympy.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import NamedTuple

import numpy as np
import sympy as sp

from . import friction
from . import validation as v
from .params import FINGER_LINKAGE, FingerLinkage

FINGERS = ("parallel", "serial")
"""Finger types: ``parallel`` (tip translates, Sec. 4.1) and ``serial`` (2R, tip rotates)."""

CONVENTIONS = ("rigid", "paper")
"""Geometric conventions of :func:`stiffness_error` (see the module docstring)."""

_SINGULAR_RTOL = 1e-9


# --- symbolic derivation --------------------------------------------------------------------


@dataclass(frozen=True)
class GraspDerivation:
    """Symbols and results of the Sec. 3 derivation (all sympy objects).

    Attributes
    ----------
    xi, xi_c, r_f, d : sympy.Symbol
        Actual and calculated (assumed) tilt, tip radius, object width (``xi``, ``r_f``, ``d``
        are the symbols of :func:`tactstiff.friction.derivation`).
    x1, y1, x2, y2, c_x, c_y : sympy.Symbol
        Coordinates of contacts 1, 2 and of the CC, for the general grasp map.
    net_wrench_map : sympy.Matrix
        ``A`` (3x4): tip forces to ``[f_x, f_y, tau]`` about the CC (tau counter-clockwise).
    squeeze : sympy.Matrix
        ``N = [u, -u]`` (4x1), the internal-force direction, ``u`` the unit vector p1 -> p2.
    grasp_map : sympy.Matrix
        ``W = G^{-T} = [A; N^T/2]`` (4x4): tip forces to the object wrench (eq 8).
    grasp_map_transpose : sympy.Matrix
        ``G^T = [A^+ | N]`` (4x4): object wrench to tip forces (eq 4).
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
    rigid_contacts_actual, rigid_contacts_calc : tuple of sympy.Matrix
        ``(p1, p2)`` at ``xi`` and at ``xi_c`` (rigid convention).
    rigid_E : sympy.Matrix
        Closed form of E, rigid convention, parallel finger, ``xi_c = 0``, CC at ``(c_x, c_y)``
        (simplified; valid for ``|xi| < 90 deg``).
    rigid_E_midpoint : sympy.Matrix
        ``rigid_E`` with the CC at the contact midpoint.
    rigid_E_clockwise : sympy.Matrix
        The midpoint matrix re-derived with tilt and torque clockwise positive (equals
        ``rigid_E_midpoint``: the rigid result does not depend on the handedness).
    paper_grasp_map : sympy.Matrix
        ``W`` of the paper convention at tilt ``xi`` (rows f_x, f_y, tau_cw, squeeze of finger 1).
    paper_E : sympy.Matrix
        E of the paper convention for any ``xi``, ``xi_c``, CC (simplified).
    paper_E_midpoint : sympy.Matrix
        ``paper_E`` at ``xi_c = 0`` and the CC at the origin: the printed Sec. 3.2 matrix.
    """

    xi: sp.Symbol
    xi_c: sp.Symbol
    r_f: sp.Symbol
    d: sp.Symbol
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
    rigid_contacts_actual: tuple
    rigid_contacts_calc: tuple
    rigid_E: sp.Matrix
    rigid_E_midpoint: sp.Matrix
    rigid_E_clockwise: sp.Matrix
    paper_grasp_map: sp.Matrix
    paper_E: sp.Matrix
    paper_E_midpoint: sp.Matrix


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


def _simplify_entries(m: sp.Matrix) -> sp.Matrix:
    # |cos xi| = cos xi on the valid range |xi| < 90 deg.
    return m.applyfunc(lambda e: sp.simplify(e).replace(sp.Abs, lambda a: a))


@cache
def derivation() -> GraspDerivation:
    """Derive G, G^{-T}, the finger Jacobians and E in both conventions symbolically.

    Returns
    -------
    GraspDerivation
        The symbolic objects; cached (about 2 s the first time, mostly ``simplify``).
    """
    fr = friction.derivation()
    xi, r_f, d = fr.xi, fr.r_f, fr.d
    xi_c = sp.Symbol("xi_c", real=True)
    x1, y1, x2, y2, c_x, c_y = sp.symbols("x_1 y_1 x_2 y_2 c_x c_y", real=True)
    P1, P2, C = sp.Matrix([x1, y1]), sp.Matrix([x2, y2]), sp.Matrix([c_x, c_y])

    # Grasp map for arbitrary contacts (eq 4): net wrench + internal (squeeze) force.
    A = _net_wrench_map(P1, P2, C)
    u = (P2 - P1) / sp.sqrt((x2 - x1) ** 2 + (y2 - y1) ** 2)
    N = sp.Matrix([u[0], u[1], -u[0], -u[1]])
    A_pinv = sp.simplify(A.T * (A * A.T).inv())  # minimum-norm; A N = 0, so W G^T = I
    GT = A_pinv.row_join(N)
    W = A.col_join(N.T / 2)

    # Finger kinematics: parallel linkage (absolute link angles) and serial 2R.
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

    # Rigid convention: contacts from Sec. 2 at xi (actual) and xi_c (calculated).
    p1, p2 = fr.contact_1, fr.contact_2
    q1c, q2c = p1.subs(xi, xi_c), p2.subs(xi, xi_c)

    def at(m, a, b):
        return m.subs({x1: a[0], y1: a[1], x2: b[0], y2: b[1]})

    E_level = at(W, p1, p2) * at(GT, q1c, q2c).subs(xi_c, 0)
    rigid_E = _simplify_entries(E_level)
    rigid_mid = rigid_E.subs({c_x: 0, c_y: 0})
    # Same physics, clockwise tilt and torque: mirror the tilt, flip the torque sign.
    p1w, p2w = p1.subs(xi, -xi), p2.subs(xi, -xi)
    origin = sp.Matrix([0, 0])

    def w_clockwise(a, b):
        uu = (b - a) / sp.sqrt((b - a).dot(b - a))
        return _net_wrench_map(a, b, origin, clockwise=True).col_join(
            sp.Matrix([[uu[0], uu[1], -uu[0], -uu[1]]]) / 2
        )

    Wcw_act = w_clockwise(p1w, p2w)
    Wcw_calc = w_clockwise(p1w.subs(xi, 0), p2w.subs(xi, 0))
    rigid_cw = _simplify_entries(Wcw_act * Wcw_calc.inv())

    # Paper convention: finger 1 on the right, clockwise tilt and torque, pair translated
    # by finger 1's contact error, f_z = finger 1's squeeze along its face normal.
    def paper_w(t):
        n = sp.Matrix([sp.cos(t), -sp.sin(t)])  # clockwise tilt
        shift = r_f * (sp.Matrix([1, 0]) - n)  # finger 1's error c1 - r_f n - (c1 - r_f e_x)
        a1, a2 = sp.Matrix([d / 2, 0]) + shift, sp.Matrix([-d / 2, 0]) + shift
        return _net_wrench_map(a1, a2, C, clockwise=True).col_join(
            sp.Matrix([[-n[0], -n[1], 0, 0]])
        )

    paper_W = paper_w(xi)
    paper_E = _simplify_entries(paper_W * paper_w(xi_c).inv())
    paper_mid = sp.simplify(paper_E.subs({xi_c: 0, c_x: 0, c_y: 0}))
    return GraspDerivation(
        xi=xi, xi_c=xi_c, r_f=r_f, d=d, x1=x1, y1=y1, x2=x2, y2=y2, c_x=c_x, c_y=c_y,
        net_wrench_map=A, squeeze=N, grasp_map=W, grasp_map_transpose=GT,
        theta1=theta1, theta2=theta2, q1=q1, q2=q2, l1=l1, l2=l2, b_x=b_x, b_y=b_y,
        o_x=o_x, o_y=o_y, parallel_tip=par_tip, parallel_jacobian=par_J, serial_tip=ser_tip,
        serial_jacobian=ser_J, serial_contact_jacobian=ser_Jc,
        rigid_contacts_actual=(p1, p2), rigid_contacts_calc=(q1c, q2c), rigid_E=rigid_E,
        rigid_E_midpoint=rigid_mid, rigid_E_clockwise=rigid_cw, paper_grasp_map=paper_W,
        paper_E=paper_E, paper_E_midpoint=paper_mid,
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


@dataclass(frozen=True)
class _Numeric:
    contacts: object
    half_span: object
    grasp_map: object
    grasp_map_transpose: object
    rigid_E: object
    paper_E: object
    parallel_tip: object
    parallel_jacobian: object
    serial_tip: object
    serial_contact_jacobian: object


@cache
def _numeric() -> _Numeric:
    """Lambdify the derived closed forms once (numpy backend)."""
    dv = derivation()
    fr = friction.derivation()
    g = (dv.x1, dv.y1, dv.x2, dv.y2, dv.c_x, dv.c_y)
    p1, p2 = dv.rigid_contacts_actual
    geo = (dv.xi, dv.r_f, dv.d)
    fin = (dv.l1, dv.l2, dv.b_x, dv.b_y)
    return _Numeric(
        contacts=_matrix_function(p1.row_join(p2), geo),
        half_span=sp.lambdify(geo, fr.half_span, "numpy"),
        grasp_map=_matrix_function(dv.grasp_map, g),
        grasp_map_transpose=_matrix_function(dv.grasp_map_transpose, g),
        rigid_E=_matrix_function(dv.rigid_E, (*geo, dv.c_x, dv.c_y)),
        paper_E=_matrix_function(dv.paper_E, (dv.xi, dv.xi_c, dv.r_f, dv.d, dv.c_x, dv.c_y)),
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
    return _numeric().grasp_map(*_grasp_args(p1, p2, cc))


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
    return _numeric().grasp_map_transpose(*_grasp_args(p1, p2, cc))


def tip_forces(f_obj, p1, p2, cc=None) -> np.ndarray:
    """Tip forces ``f_tip = G^T f_obj`` (eq 4), shape (..., 4), N; ``f_obj`` shape (..., 4)."""
    f_obj = v.as_real("f_obj", f_obj)
    return np.einsum("...ij,...j->...i", grasp_map_transpose(p1, p2, cc), f_obj)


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
    pts = _numeric().contacts(xi, r_f, d)
    a = np.asarray(_numeric().half_span(xi, r_f, d), dtype=float)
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
    f = _numeric().parallel_tip if finger == "parallel" else _numeric().serial_tip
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
        J = _numeric().parallel_jacobian(t1, t2, *fin)
    else:
        o = _points("contact_offset", (0.0, 0.0) if contact_offset is None else contact_offset)
        J = _numeric().serial_contact_jacobian(t1, t2, *fin, o[..., 0], o[..., 1])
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


# --- stiffness error ------------------------------------------------------------------------


def stiffness_error_from_contacts(
    p_act, p_calc, cc=None, *, jacobians_act=None, jacobians_calc=None
) -> np.ndarray:
    """E for arbitrary actual and calculated contacts (eq 11, rigid-convention grasp maps).

    ``E = W(p_act) J_act^{-T} J_calc^T G^T(p_calc)`` with ``J = blockdiag(J_1, J_2)``.

    Parameters
    ----------
    p_act, p_calc : tuple of two array_like, shape (..., 2)
        ``(p1, p2)`` actual and calculated contact points, m.
    cc : array_like, shape (..., 2), optional
        Centre of compliance, m (default the origin), the same point for both.
    jacobians_act, jacobians_calc : tuple of two array_like, shape (..., 2, 2), optional
        Contact Jacobians of fingers 1 and 2; omitted: equal (``J_act^{-T} J_calc^T = I``).

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)
    """
    W = grasp_map(*p_act, cc)
    GT = grasp_map_transpose(*p_calc, cc)
    if jacobians_act is None and jacobians_calc is None:
        return W @ GT
    if jacobians_act is None or jacobians_calc is None:
        raise ValueError("jacobians_act and jacobians_calc must be given together")
    T = np.zeros((*np.broadcast_shapes(W.shape[:-2], np.shape(jacobians_act[0])[:-2]), 4, 4))
    for i in range(2):
        Ja, Jc = np.asarray(jacobians_act[i], float), np.asarray(jacobians_calc[i], float)
        # J_act^{-T} J_calc^T = solve(J_act^T, J_calc^T)
        T[..., 2 * i : 2 * i + 2, 2 * i : 2 * i + 2] = np.linalg.solve(
            np.swapaxes(Ja, -1, -2), np.swapaxes(Jc, -1, -2)
        )
    return W @ T @ GT


def _serial_E(xi, xi_c, r_f, d, cc, linkage):
    """Rigid convention with the serial finger: same measured q, different contact offsets."""
    deg = np.degrees
    act = grasp_geometry(deg(xi), r_f, d)
    calc = grasp_geometry(deg(xi_c), r_f, d)
    Ja, Jc = [], []
    for side, p_a, c_a, p_c, c_c in ((1, act.p1, act.c1, calc.p1, calc.c1),
                                     (2, act.p2, act.c2, calc.p2, calc.c2)):  # fmt: skip
        q = finger_inverse_kinematics(c_a, "serial", side=side, linkage=linkage)
        Ja.append(finger_jacobian(q, "serial", side=side, contact_offset=p_a - c_a,
                                  linkage=linkage))  # fmt: skip
        Jc.append(finger_jacobian(q, "serial", side=side, contact_offset=p_c - c_c,
                                  linkage=linkage))  # fmt: skip
    return stiffness_error_from_contacts(
        (act.p1, act.p2), (calc.p1, calc.p2), cc, jacobians_act=Ja, jacobians_calc=Jc
    )


def stiffness_error(
    xi_deg,
    tip_radius,
    width,
    *,
    xi_calc_deg=0.0,
    finger: str = "parallel",
    convention: str = "rigid",
    cc=None,
    linkage: FingerLinkage = FINGER_LINKAGE,
) -> np.ndarray:
    """Stiffness error matrix E, ``K_act = E K_obj`` (eqs 8-11).

    Parameters
    ----------
    xi_deg : float or array_like
        Actual object tilt, degrees, in (-90, 90) (counter-clockwise positive for ``rigid``,
        clockwise for ``paper``, as the paper; at the default CC the rigid E is the same in
        both).
    tip_radius, width : float or array_like
        Fingertip radius ``r_f >= 0`` and object width ``d > 0``, m.
    xi_calc_deg : float or array_like
        Tilt the controller assumes, degrees (0: no tactile information, Sec. 3.2).
    finger : {"parallel", "serial"}
        Parallel-linkage finger (tip translates, Sec. 4.1) or serial 2R finger (tip rotates
        with the distal link, the contact location enters J).
    convention : {"rigid", "paper"}
        Geometry (module docstring); ``paper`` reproduces the matrix printed in Sec. 3.2 and
        is defined for the parallel finger only.
    cc : array_like, shape (..., 2), optional
        Centre of compliance in the hand frame, m (default the origin: the midpoint of the
        contacts, as in Sec. 3.2).
    linkage : FingerLinkage
        Finger geometry, used by the serial finger (the parallel finger's J cancels).

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)
        E in SI: entries ``[2, j]`` (torque per force) in m, ``[j, 2]`` in 1/m; use
        :func:`in_length_unit` to show them in mm or cm.

    Examples
    --------
    >>> E = stiffness_error(5, 0.015, 0.02, convention="paper")
    >>> in_length_unit(E, 0.01).round(3)[2:] + 0.0  # the paper prints cm
    array([[ 0.131, -0.006,  1.   ,  0.   ],
           [ 0.   ,  0.044, -0.044,  0.996]])
    """
    _choice("finger", finger, FINGERS)
    _choice("convention", convention, CONVENTIONS)
    xi = np.radians(v.in_open_interval("xi_deg", xi_deg, -90.0, 90.0))
    xi_c = np.radians(v.in_open_interval("xi_calc_deg", xi_calc_deg, -90.0, 90.0))
    r_f = v.nonnegative("tip_radius", tip_radius)
    d = v.positive("width", width)
    c = _points("cc", (0.0, 0.0) if cc is None else cc)
    if convention == "paper":
        if finger != "parallel":
            raise ValueError(
                "convention 'paper' is defined for the parallel finger only (it reproduces the "
                "printed Sec. 3.2 matrix); use convention 'rigid' for the serial finger"
            )
        return _numeric().paper_E(xi, xi_c, r_f, d, c[..., 0], c[..., 1])
    if finger == "serial":
        return _serial_E(xi, xi_c, r_f, d, c, linkage)
    if np.all(xi_c == 0):
        return _numeric().rigid_E(xi, r_f, d, c[..., 0], c[..., 1])
    deg = np.degrees
    act, calc = grasp_geometry(deg(xi), r_f, d), grasp_geometry(deg(xi_c), r_f, d)
    return stiffness_error_from_contacts((act.p1, act.p2), (calc.p1, calc.p2), c)


def actual_stiffness(K_obj, xi_deg, tip_radius, width, **kwargs) -> np.ndarray:
    """``K_act = E K_obj`` (eq 11), shape (..., 4, 4), SI.

    Parameters
    ----------
    K_obj : array_like, shape (..., 4, 4)
        Desired stiffness at the CC, acting on ``dx_obj = [x, y, theta, 1]`` (m, m, rad, -):
        N/m, N/rad, N m/m, ..., with the grasp-force set-point (N) in the last column.
    xi_deg, tip_radius, width, **kwargs
        As in :func:`stiffness_error`.
    """
    K = v.as_real("K_obj", K_obj)
    if K.shape[-2:] != (4, 4):
        raise ValueError(f"K_obj must have shape (..., 4, 4) (got {K.shape})")
    return stiffness_error(xi_deg, tip_radius, width, **kwargs) @ K


def restoring_wrench(K_obj, displacement, xi_deg, tip_radius, width, **kwargs) -> np.ndarray:
    """Wrench the object actually feels for a displacement, ``E K_obj dx_obj`` (eqs 3, 10).

    Parameters
    ----------
    K_obj : array_like, shape (..., 4, 4)
        Desired stiffness (see :func:`actual_stiffness`).
    displacement : array_like, shape (..., 4)
        ``dx_obj = [x, y, theta, 1]``: CC location error in m and rad, and the constant 1.
    xi_deg, tip_radius, width, **kwargs
        As in :func:`stiffness_error`.

    Returns
    -------
    numpy.ndarray, shape (..., 4)
        ``[f_x, f_y, tau, f_z]`` in N, N, N m, N.
    """
    dx = v.as_real("displacement", displacement)
    if dx.shape[-1:] != (4,):
        raise ValueError(
            f"displacement must have shape (..., 4): [x, y, theta, 1] (got {dx.shape})"
        )
    K_act = actual_stiffness(K_obj, xi_deg, tip_radius, width, **kwargs)
    return np.einsum("...ij,...j->...i", K_act, dx)


def in_length_unit(E, metres_per_unit: float) -> np.ndarray:
    """E with its length-carrying entries in another unit (``0.01``: cm, ``1e-3``: mm).

    Rescales the torque unit: entries ``[2, j]`` (m) are divided by ``metres_per_unit`` and
    entries ``[j, 2]`` (1/m) multiplied by it; the diagonal and the rest are unchanged.
    """
    u = v.positive("metres_per_unit", metres_per_unit)
    E = np.array(v.as_real("E", E), dtype=float)
    E[..., 2, :] /= u
    E[..., :, 2] *= u
    return E
