"""The stiffness error matrix E from wrong contact locations (Sec. 3.2, eqs 8-11).

The controller of Sec. 3.1 (:mod:`tactstiff.grasp`) computes ``G`` and ``J`` from where it
*believes* the contacts are ("calc"); the object feels the torques through the *actual*
contacts ("act"), so

    f_obj = G_act^{-T} J_act^{-T} J_calc^T G_calc^T K_obj dx_obj = E K_obj dx_obj   (eqs 10-11).

Eq 8 as printed reads ``G_act^{-T} J_act^T tau``; mapping joint torques back to tip forces
needs the inverse transpose ``J_act^{-T}``, which is what is meant and what is used here.

Displacement ``dx_obj = [x, y, theta, 1]`` (the 1 carries the grasp-force set-point in the
last column of ``K_obj``); wrench, frames and units as in :mod:`tactstiff.grasp` (metres,
object tilts in degrees).

Two geometric conventions for E (parallel-linkage finger, controller assuming ``xi_calc``):

``rigid`` (default)
    A rigid object of width ``d`` tilted by ``xi`` (counter-clockwise positive) between level
    tip centres; actual contacts ``p1 = c1 + r_f n``, ``p2 = c2 - r_f n`` from
    :func:`tactstiff.friction.derivation`; the controller's model is the same grasp at
    ``xi_calc`` (``(-d/2, 0)``, ``(d/2, 0)`` for ``xi_calc = 0``), the CC at the midpoint of the
    contacts (the origin, for actual and calculated alike). The grasp maps are those of
    :func:`tactstiff.grasp.derivation` (internal grasp force). At the symmetric CC the matrix
    is the same in clockwise conventions.

``paper``
    The convention that reproduces the matrix printed in Sec. 3.2: finger 1 is the right
    finger and ``f_z`` its squeeze (normal) force, ``f_x`` is carried by finger 2, ``f_y`` is
    split equally; the actual contact pair is the assumed pair translated rigidly by finger 1's
    contact-location error ``r_f (e_x - n)`` (so it stays level and ``d`` apart); tilt and
    torque are clockwise positive.

The sympy derivation (:func:`derivation`, cached, built on :func:`tactstiff.grasp.derivation`)
is the single source of truth; the numeric functions are generated from it on first use
(:func:`tactstiff.codegen.lambdify_named`). Importing this module runs no sympy.

What the error does to a diagonal desired stiffness, the coupling terms ``(E - I) K_obj`` of
``K_act`` (parasitic torque and grasp-force change per unit displacement), is
:func:`coupling_terms`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from . import friction, grasp
from . import validation as v
from .codegen import NumericFunctions, cached_derivation, lambdify_one
from .grasp import (
    FINGERS,
    as_points,
    finger_inverse_kinematics,
    finger_jacobian,
    grasp_geometry,
    grasp_map,
    grasp_map_transpose,
    net_wrench_map,
)
from .params import FingerLinkage
from .setup import current

CONVENTIONS = ("rigid", "paper")
"""Geometric conventions of :func:`stiffness_error` (see the module docstring)."""


# --- symbolic derivation --------------------------------------------------------------------


@dataclass(frozen=True)
class StiffnessDerivation:
    """Symbols and results of the Sec. 3.2 derivation of E (all sympy objects).

    Attributes
    ----------
    xi, xi_c, r_f, d : sympy.Symbol
        Actual and calculated (assumed) tilt, tip radius, object width (``xi``, ``r_f``, ``d``
        are the symbols of :func:`tactstiff.friction.derivation`).
    c_x, c_y : sympy.Symbol
        The CC (the symbols of :func:`tactstiff.grasp.derivation`).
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
    c_x: sp.Symbol
    c_y: sp.Symbol
    rigid_contacts_actual: tuple
    rigid_contacts_calc: tuple
    rigid_E: sp.Matrix
    rigid_E_midpoint: sp.Matrix
    rigid_E_clockwise: sp.Matrix
    paper_grasp_map: sp.Matrix
    paper_E: sp.Matrix
    paper_E_midpoint: sp.Matrix


def _simplify_entries(m: sp.Matrix) -> sp.Matrix:
    # |cos xi| = cos xi on the valid range |xi| < 90 deg.
    return m.applyfunc(lambda e: sp.simplify(e).replace(sp.Abs, lambda a: a))


@cached_derivation
def derivation() -> StiffnessDerivation:
    """Derive E in both conventions symbolically (eqs 8-11).

    Returns
    -------
    StiffnessDerivation
        The symbolic objects; cached (a few seconds the first time, mostly ``simplify``).
    """
    fr = friction.derivation()
    gd = grasp.derivation()
    xi, r_f, d = fr.xi, fr.r_f, fr.d
    xi_c = sp.Symbol("xi_c", real=True)
    x1, y1, x2, y2, c_x, c_y = gd.x1, gd.y1, gd.x2, gd.y2, gd.c_x, gd.c_y
    C = sp.Matrix([c_x, c_y])
    W, GT = gd.grasp_map, gd.grasp_map_transpose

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
        return net_wrench_map(a, b, origin, clockwise=True).col_join(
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
        return net_wrench_map(a1, a2, C, clockwise=True).col_join(sp.Matrix([[-n[0], -n[1], 0, 0]]))

    paper_W = paper_w(xi)
    paper_E = _simplify_entries(paper_W * paper_w(xi_c).inv())
    paper_mid = sp.simplify(paper_E.subs({xi_c: 0, c_x: 0, c_y: 0}))
    return StiffnessDerivation(
        xi=xi,
        xi_c=xi_c,
        r_f=r_f,
        d=d,
        c_x=c_x,
        c_y=c_y,
        rigid_contacts_actual=(p1, p2),
        rigid_contacts_calc=(q1c, q2c),
        rigid_E=rigid_E,
        rigid_E_midpoint=rigid_mid,
        rigid_E_clockwise=rigid_cw,
        paper_grasp_map=paper_W,
        paper_E=paper_E,
        paper_E_midpoint=paper_mid,
    )


@cache
def _numeric() -> NumericFunctions:
    """``rigid_E`` and ``paper_E`` generated from :func:`derivation` (numpy backend).

    Keyword arguments: tilts ``xi`` (and ``xi_c`` for the paper convention) in rad, ``r_f``,
    ``d`` and the CC ``cx, cy`` in m; both broadcast to ``(..., 4, 4)``.
    """
    dv = derivation()
    geometry = {"r_f": dv.r_f, "d": dv.d, "cx": dv.c_x, "cy": dv.c_y}
    rigid = lambdify_one(
        "rigid_E",
        dv.rigid_E,
        {"xi": dv.xi, **geometry},
        "eq 11: E, rigid convention, parallel finger, assumed tilt 0",
    )
    paper = lambdify_one(
        "paper_E",
        dv.paper_E,
        {"xi": dv.xi, "xi_c": dv.xi_c, **geometry},
        "eq 11: E, paper convention (the matrix printed in Sec. 3.2)",
    )
    return NumericFunctions({"rigid_E": rigid, "paper_E": paper})


# --- stiffness error ------------------------------------------------------------------------


def stiffness_error_from_contacts(
    p_act: tuple[ArrayLike, ArrayLike],
    p_calc: tuple[ArrayLike, ArrayLike],
    cc: ArrayLike | None = None,
    *,
    jacobians_act: tuple[ArrayLike, ArrayLike] | None = None,
    jacobians_calc: tuple[ArrayLike, ArrayLike] | None = None,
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
    W = _named(grasp_map, "p_act", _pair("p_act", p_act), cc)
    GT = _named(grasp_map_transpose, "p_calc", _pair("p_calc", p_calc), cc)
    W, GT = v.broadcast(p_act=W, p_calc=GT)
    if jacobians_act is None and jacobians_calc is None:
        return W @ GT
    if jacobians_act is None or jacobians_calc is None:
        raise ValueError("jacobians_act and jacobians_calc must be given together")
    Ja = [
        v.trailing_shape("jacobians_act", J, (2, 2)) for J in _pair("jacobians_act", jacobians_act)
    ]
    Jc = [
        v.trailing_shape("jacobians_calc", J, (2, 2))
        for J in _pair("jacobians_calc", jacobians_calc)
    ]
    v.broadcast(jacobians_act=Ja[0][..., :1, :1], p_act=W[..., :1, :1])
    T = np.zeros((*np.broadcast_shapes(W.shape[:-2], Ja[0].shape[:-2]), 4, 4))
    for i in range(2):
        # J_act^{-T} J_calc^T = solve(J_act^T, J_calc^T)
        try:
            T[..., 2 * i : 2 * i + 2, 2 * i : 2 * i + 2] = np.linalg.solve(
                np.swapaxes(Ja[i], -1, -2), np.swapaxes(Jc[i], -1, -2)
            )
        except np.linalg.LinAlgError:
            raise ValueError(
                f"jacobians_act[{i}] is singular (the finger is at a singularity)"
            ) from None
    return W @ T @ GT


def _pair(name: str, value) -> tuple:
    """Check that ``value`` is a pair (finger 1, finger 2)."""
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or len(value) != 2:
        raise ValueError(f"{name} must be a pair (finger 1, finger 2) (got {v.show(value)})")
    return tuple(value)


def _named(func, name: str, pair: tuple, cc):
    """Call ``func(*pair, cc)``; an error names the pair's argument."""
    try:
        return func(*pair, cc)
    except ValueError as exc:
        if "cc" in str(exc).split()[0]:
            raise
        raise ValueError(f"{name}: {exc}") from None


def _serial_E(xi, xi_c, r_f, d, cc, linkage: FingerLinkage) -> np.ndarray:
    """Rigid convention with the serial finger: same measured q, different contact offsets."""
    deg = np.degrees
    act = grasp_geometry(deg(xi), r_f, d)
    calc = grasp_geometry(deg(xi_c), r_f, d)
    Ja, Jc = [], []
    for side, p_a, c_a, p_c, c_c in (
        (1, act.p1, act.c1, calc.p1, calc.c1),
        (2, act.p2, act.c2, calc.p2, calc.c2),
    ):
        try:
            q = finger_inverse_kinematics(c_a, "serial", side=side, linkage=linkage)
        except ValueError:
            raise ValueError(
                f"tip_radius and width put fingertip {side}'s centre out of the serial finger's "
                f"reach (links {linkage.proximal_length * 1e3:g} mm and "
                f"{linkage.distal_length * 1e3:g} mm; the paper's object is 20 mm wide)"
            ) from None
        Ja.append(
            finger_jacobian(q, "serial", side=side, contact_offset=p_a - c_a, linkage=linkage)
        )
        Jc.append(
            finger_jacobian(q, "serial", side=side, contact_offset=p_c - c_c, linkage=linkage)
        )
    return stiffness_error_from_contacts(
        (act.p1, act.p2), (calc.p1, calc.p2), cc, jacobians_act=Ja, jacobians_calc=Jc
    )


def stiffness_error(
    tilt_deg: ArrayLike,
    tip_radius: ArrayLike,
    width: ArrayLike,
    *,
    assumed_tilt_deg: ArrayLike = 0.0,
    finger: str = "parallel",
    convention: str = "rigid",
    cc: ArrayLike | None = None,
    linkage: FingerLinkage | None = None,
) -> np.ndarray:
    """Stiffness error matrix E, ``K_act = E K_obj`` (eqs 8-11).

    Parameters
    ----------
    tilt_deg : float or array_like
        Actual object tilt ``xi``, degrees, in (-90, 90) (counter-clockwise positive for
        ``rigid``, clockwise for ``paper``, as the paper; at the default CC the rigid E is the
        same in both).
    tip_radius, width : float or array_like
        Fingertip radius ``r_f``, 0 or in [1e-12, 1e6] m, and object width ``d`` in
        [1e-12, 1e6] m.
    assumed_tilt_deg : float or array_like
        Tilt the controller assumes, ``xi_calc``, degrees (0: no tactile information,
        Sec. 3.2).
    finger : {"parallel", "serial"}
        Parallel-linkage finger (tip translates, Sec. 4.1) or serial 2R finger (tip rotates
        with the distal link, the contact location enters J).
    convention : {"rigid", "paper"}
        Geometry (module docstring); ``paper`` reproduces the matrix printed in Sec. 3.2 and
        is defined for the parallel finger only.
    cc : array_like, shape (..., 2), optional
        Centre of compliance in the hand frame, m (default the origin: the midpoint of the
        contacts, as in Sec. 3.2).
    linkage : FingerLinkage, optional
        Finger geometry, used by the serial finger (the parallel finger's J cancels; default:
        the setup in force (:func:`tactstiff.setup.current`)).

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
    linkage = current().finger_linkage if linkage is None else linkage
    v.one_of("finger", finger, FINGERS)
    v.one_of("convention", convention, CONVENTIONS)
    xi = np.radians(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0))
    xi_c = np.radians(v.in_open_interval("assumed_tilt_deg", assumed_tilt_deg, -90.0, 90.0))
    r_f = v.length("tip_radius", tip_radius, allow_zero=True)
    d = v.length("width", width)
    c = as_points("cc", (0.0, 0.0) if cc is None else cc)
    v.broadcast(tilt_deg=xi, assumed_tilt_deg=xi_c, tip_radius=r_f, width=d, cc=c[..., 0])
    if convention == "paper":
        if finger != "parallel":
            raise ValueError(
                "convention 'paper' is defined for the parallel finger only (it reproduces the "
                "printed Sec. 3.2 matrix); use convention 'rigid' for the serial finger"
            )
        return _numeric().paper_E(xi=xi, xi_c=xi_c, r_f=r_f, d=d, cx=c[..., 0], cy=c[..., 1])
    if finger == "serial":
        return _serial_E(xi, xi_c, r_f, d, c, linkage)
    if np.all(xi_c == 0):
        return _numeric().rigid_E(xi=xi, r_f=r_f, d=d, cx=c[..., 0], cy=c[..., 1])
    deg = np.degrees
    act, calc = grasp_geometry(deg(xi), r_f, d), grasp_geometry(deg(xi_c), r_f, d)
    return stiffness_error_from_contacts((act.p1, act.p2), (calc.p1, calc.p2), c)


def actual_stiffness(
    K_obj: ArrayLike, tilt_deg: ArrayLike, tip_radius: ArrayLike, width: ArrayLike, **kwargs
) -> np.ndarray:
    """``K_act = E K_obj`` (eq 11), shape (..., 4, 4), SI.

    Parameters
    ----------
    K_obj : array_like, shape (..., 4, 4)
        Desired stiffness at the CC, acting on ``dx_obj = [x, y, theta, 1]`` (m, m, rad, -):
        N/m, N/rad, N m/m, ..., with the grasp-force set-point (N) in the last column.
    tilt_deg, tip_radius, width, **kwargs
        As in :func:`stiffness_error`.

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)
    """
    K = v.as_real("K_obj", K_obj)
    if K.shape[-2:] != (4, 4):
        raise ValueError(f"K_obj must have shape (..., 4, 4) (got {K.shape})")
    return stiffness_error(tilt_deg, tip_radius, width, **kwargs) @ K


def restoring_wrench(
    K_obj: ArrayLike,
    displacement: ArrayLike,
    tilt_deg: ArrayLike,
    tip_radius: ArrayLike,
    width: ArrayLike,
    **kwargs,
) -> np.ndarray:
    """Wrench the object actually feels for a displacement, ``E K_obj dx_obj`` (eqs 3, 10).

    Parameters
    ----------
    K_obj : array_like, shape (..., 4, 4)
        Desired stiffness (see :func:`actual_stiffness`).
    displacement : array_like, shape (..., 4)
        ``dx_obj = [x, y, theta, 1]``: CC location error in m and rad, and the constant 1.
    tilt_deg, tip_radius, width, **kwargs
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
    K_act = actual_stiffness(K_obj, tilt_deg, tip_radius, width, **kwargs)
    return np.einsum("...ij,...j->...i", K_act, dx)


def coupling_terms(
    E: ArrayLike,
    translational_stiffness: ArrayLike,
    rotational_stiffness: ArrayLike,
    *,
    length_unit: float = 1.0,
    angle_unit: float = 1.0,
) -> np.ndarray:
    """Coupling in ``K_act = E K_obj`` for a diagonal desired stiffness (eq 11).

    With ``K_obj = diag(k_t, k_t, k_theta, .)`` the actual stiffness differs from the desired
    one by ``K_act - K_obj = (E - I) K_obj``: column ``j`` of ``E - I`` times the stiffness of
    displacement ``j``. Its off-diagonal entries are the couplings the controller does not
    intend, e.g. ``[2, 0]`` the torque per unit of ``x`` and ``[3, 2]`` the grasp-force change
    per unit of ``theta``; the diagonal ``[2, 2]`` is the torque error per unit of ``theta``.

    Parameters
    ----------
    E : array_like, shape (..., 4, 4)
        Stiffness error matrix (:func:`stiffness_error`), SI.
    translational_stiffness : float or array_like
        ``k_t`` for ``x`` and ``y``, N/m, at most 1e12 in magnitude.
    rotational_stiffness : float or array_like
        ``k_theta`` for ``theta``, N m/rad, at most 1e12 in magnitude.
    length_unit : float
        Displacement unit of the ``x``, ``y`` columns, in m (``1e-3``: per mm).
    angle_unit : float
        Displacement unit of the ``theta`` column, in rad (``pi / 180``: per degree).

    Returns
    -------
    numpy.ndarray, shape (..., 4, 3)
        ``(E - I)[..., :, j] * k_j * unit_j`` for the displacement columns ``x, y, theta``;
        rows ``[f_x, f_y, tau, f_z]`` in N and N m per displacement unit.

    Examples
    --------
    >>> E = stiffness_error(5, 0.015, 0.02, convention="paper")
    >>> C = coupling_terms(E, 1000.0, 1.0, length_unit=1e-3)
    >>> round(float(C[2, 0]) * 1e3, 3)  # torque per mm of x, N mm (= k_t E[2, 0])
    1.307
    """
    E = v.trailing_shape("E", v.as_real("E", E), (4, 4))
    k_t = v.bounded("translational_stiffness", translational_stiffness, MAX_STIFFNESS, "N/m")
    k_theta = v.bounded("rotational_stiffness", rotational_stiffness, MAX_STIFFNESS, "N m/rad")
    l_unit = v.length("length_unit", length_unit)
    a_unit = v.length("angle_unit", angle_unit)
    v.broadcast(
        translational_stiffness=k_t,
        rotational_stiffness=k_theta,
        length_unit=l_unit,
        angle_unit=a_unit,
    )
    per_length, per_angle = k_t * l_unit, k_theta * a_unit
    scale = np.stack(np.broadcast_arrays(per_length, per_length, per_angle), axis=-1)
    v.broadcast(E=E[..., 0, :3], translational_stiffness=scale)
    with np.errstate(over="ignore", invalid="ignore"):
        terms = (E[..., :, :3] - np.eye(4)[:, :3]) * scale[..., None, :]
    if not np.isfinite(terms).all():
        raise ValueError("E times the stiffnesses overflows: E's entries are too large")
    return terms


MAX_STIFFNESS = 1e12
"""Largest stiffness accepted by :func:`coupling_terms`, N/m or N m/rad."""


def in_length_unit(E: ArrayLike, metres_per_unit: float) -> np.ndarray:
    """E with its length-carrying entries in another unit (``0.01``: cm, ``1e-3``: mm).

    Rescales the torque unit: entries ``[2, j]`` (m) are divided by ``metres_per_unit`` and
    entries ``[j, 2]`` (1/m) multiplied by it; the diagonal and the rest are unchanged.

    Parameters
    ----------
    E : array_like, shape (..., 4, 4)
        Stiffness error matrix in SI (:func:`stiffness_error`).
    metres_per_unit : float
        The new length unit in m, in [1e-12, 1e6].

    Returns
    -------
    numpy.ndarray, shape (..., 4, 4)
    """
    u = v.length("metres_per_unit", v.scalar("metres_per_unit", metres_per_unit))
    E = np.array(v.trailing_shape("E", v.as_real("E", E), (4, 4)), dtype=float)
    with np.errstate(over="ignore"):
        E[..., 2, :] /= u
        E[..., :, 2] *= u
    if not np.isfinite(E).all():
        raise ValueError(f"E is too large to express in a unit of {u:g} m: it overflows")
    return E
