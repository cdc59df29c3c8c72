"""N fingers in 3D: contact wrenches, friction cones, the grasp matrix and force closure, and
the friction-limited orientation of two opposed rounded fingertips (Secs 2 and 3.1 beyond the
paper's planar two-fingered hand).

A contact ``i`` at ``p_i`` (m, from the object's reference point) pushes along its unit normal
``n_i`` (into the object). Its contact frame is ``(n_i, t1_i, t2_i)``. A *point contact with
friction* transmits a force ``f_i = c_n n + c_1 t1 + c_2 t2`` with ``sqrt(c_1^2 + c_2^2) <= mu
c_n``; a *soft finger* also a torque ``c_t n`` about the normal with ``|c_t| <= mu_t c_n``. The
object wrench is ``w = G c`` with the grasp matrix ``G = [G_1 ... G_N]`` (6 x 3N or 6 x 4N),
each block the wrenches ``[f; p x f]`` of the frame's unit components (:func:`derivation`,
sympy; the numeric blocks are generated from it). Restricted to the plane and two fingers,
``G`` in world components is the package's net-wrench map (:func:`tactstiff.grasp.net_wrench_map`).

Friction-limited orientation (Sec. 2): two opposed rounded tips (radius ``r_f``, closing along
the grasp axis ``x``) squeeze an object between parallel faces ``d`` apart. After a rotation
``R`` of the object the grasp line lies in the plane of the axis and the rotated face normal
``R e_x``, so equilibrium depends only on the angle ``beta`` between them: the grasp holds
while ``beta <= xi_max`` (eqs 1-2). About an axis ``a`` by ``theta``,
``cos beta = cos theta + (1 - cos theta) a_x^2`` (Rodrigues), so the largest tilt is
``theta_max = acos((cos xi_max - a_x^2) / (1 - a_x^2))``: eqs 1-2 for an axis normal to the
grasp axis, and no limit about the grasp axis itself (every rotation about it is an
equilibrium; a soft finger's torsional friction resists a torque there but bounds no angle).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from . import validation as v
from .codegen import NumericFunctions, lambdify_named

ContactsOfPose = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]
"""``contacts(R) -> (points, normals)``: a grasp's contacts after the object is rotated by ``R``."""

CONTACT_MODELS = ("point", "soft")
"""Contact models: point contact with friction (3 wrench columns), soft finger (4)."""

CONE_EDGES = 8
"""Edges of the polyhedral friction cone inscribed in the circular one (force closure)."""

MAX_CONTACTS = 64
"""Most contacts a grasp may have (the LP grows with them)."""


@dataclass(frozen=True)
class Grasp3DDerivation:
    """The symbolic objects of the 3D contact model (:func:`derivation`)."""

    p: sp.Matrix
    n: sp.Matrix
    t1: sp.Matrix
    t2: sp.Matrix
    point_block: sp.Matrix
    soft_block: sp.Matrix
    theta: sp.Symbol
    axis_x: sp.Symbol
    xi_max: sp.Symbol
    cos_beta: sp.Expr
    theta_max: sp.Expr


@cache
def derivation() -> Grasp3DDerivation:
    """Derive the contact blocks of ``G`` and the opposed-finger tilt limit symbolically.

    Returns
    -------
    Grasp3DDerivation
        ``point_block`` (6 x 3) and ``soft_block`` (6 x 4): the object wrenches ``[f; p x f]``
        of the unit normal and tangential forces (and the unit torque about the normal);
        ``cos_beta`` the cosine of the angle between the grasp axis and the rotated face
        normal; ``theta_max`` the largest rotation about an axis with ``x`` component
        ``axis_x`` at which the grasp still holds (eqs 1-2 at ``beta = xi_max``).
    """
    p = sp.Matrix(sp.symbols("p_x p_y p_z", real=True))
    n = sp.Matrix(sp.symbols("n_x n_y n_z", real=True))
    t1 = sp.Matrix(sp.symbols("t1_x t1_y t1_z", real=True))
    t2 = sp.Matrix(sp.symbols("t2_x t2_y t2_z", real=True))

    def wrench(force: sp.Matrix) -> sp.Matrix:
        return sp.Matrix.vstack(force, p.cross(force))

    point = sp.Matrix.hstack(wrench(n), wrench(t1), wrench(t2))
    soft = sp.Matrix.hstack(point, sp.Matrix.vstack(sp.zeros(3, 1), n))
    theta, axis_x, xi_max = sp.symbols("theta a_x xi_max", real=True)
    e_x = sp.Matrix([1, 0, 0])
    a = sp.Matrix([axis_x, *sp.symbols("a_y a_z", real=True)])
    # Rodrigues: e_x . R(a, theta) e_x for a unit axis a
    rotated = (
        e_x * sp.cos(theta) + a.cross(e_x) * sp.sin(theta) + a * (a.dot(e_x)) * (1 - sp.cos(theta))
    )
    cos_beta = sp.expand(e_x.dot(rotated))
    limit = sp.solve(sp.Eq(cos_beta.subs(sp.cos(theta), sp.Symbol("C")), sp.cos(xi_max)), "C")[0]
    return Grasp3DDerivation(
        p, n, t1, t2, point, soft, theta, axis_x, xi_max, cos_beta, sp.acos(sp.simplify(limit))
    )


@cache
def _numeric() -> NumericFunctions:
    dv = derivation()
    args = {
        **{f"p_{c}": s for c, s in zip("xyz", dv.p, strict=True)},
        **{f"n_{c}": s for c, s in zip("xyz", dv.n, strict=True)},
        **{f"t1_{c}": s for c, s in zip("xyz", dv.t1, strict=True)},
        **{f"t2_{c}": s for c, s in zip("xyz", dv.t2, strict=True)},
    }
    return lambdify_named(
        {"point_block": dv.point_block, "soft_block": dv.soft_block},
        args,
        docs={
            "point_block": "a point contact's grasp-matrix block (6 x 3)",
            "soft_block": "a soft finger's grasp-matrix block (6 x 4)",
        },
    )


@cache
def _tilt_numeric() -> NumericFunctions:
    dv = derivation()
    return lambdify_named(
        {"theta_max": dv.theta_max},
        {"a_x": dv.axis_x, "xi_max": dv.xi_max},
        docs={"theta_max": "largest tilt about an axis of the opposed grasp (eqs 1-2 in 3D)"},
    )


def contact_frames(normals: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Unit normals and two unit tangents completing each right-handed contact frame.

    Parameters
    ----------
    normals : array_like, shape (N, 3)
        Contact normals (any length > 0; normalised here).

    Returns
    -------
    n, t1, t2 : numpy.ndarray, shape (N, 3)
        ``t1`` normal to ``n`` and to the coordinate axis least aligned with it; ``t2 = n x t1``.
    """
    n = v.shaped("normals", normals, (None, 3))
    length = np.linalg.norm(n, axis=1)
    if not (length > 1e-12).all():
        raise ValueError("normals must be nonzero vectors")
    n = n / length[:, None]
    least = np.eye(3)[np.argmin(np.abs(n), axis=1)]
    t1 = np.cross(n, least)
    t1 /= np.linalg.norm(t1, axis=1)[:, None]
    return n, t1, np.cross(n, t1)


def _contacts(points: ArrayLike, normals: ArrayLike):
    p = v.shaped("points", points, (None, 3))
    n, t1, t2 = contact_frames(normals)
    if p.shape != n.shape:
        raise ValueError(f"points (shape {p.shape}) and normals (shape {n.shape}) must match")
    if not 1 <= p.shape[0] <= MAX_CONTACTS:
        raise ValueError(f"a grasp has 1 to {MAX_CONTACTS} contacts (got {p.shape[0]})")
    v.bounded("points", p, 1e6, "m")
    return p, n, t1, t2


def grasp_matrix(points: ArrayLike, normals: ArrayLike, model: str = "point") -> np.ndarray:
    """The grasp matrix ``G``: contact force components to the object wrench ``[f; tau]``.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        Contact points, m, from the object's reference point (the wrench's torque is about it).
    normals : array_like, shape (N, 3)
        Contact normals into the object.
    model : {"point", "soft"}
        Point contact with friction (columns ``c_n, c_1, c_2`` per contact) or soft finger (and
        ``c_t``, the torque about the normal).

    Returns
    -------
    numpy.ndarray, shape (6, 3N) or (6, 4N)
        Rows ``f_x, f_y, f_z, tau_x, tau_y, tau_z`` (N, N m).
    """
    v.one_of("model", model, CONTACT_MODELS)
    p, n, t1, t2 = _contacts(points, normals)
    block = getattr(_numeric(), f"{model}_block")
    blocks = []
    for i in range(p.shape[0]):
        kw = {
            f"{name}_{c}": vec[i, k]
            for name, vec in (("p", p), ("n", n), ("t1", t1), ("t2", t2))
            for k, c in enumerate("xyz")
        }
        blocks.append(np.asarray(block(**kw), dtype=float))
    return np.hstack(blocks)


@dataclass(frozen=True)
class ForceClosure:
    """Whether a grasp is force closure, and why (:func:`force_closure`).

    Attributes
    ----------
    holds : bool
        True when the contacts resist every object wrench (with the inscribed cones).
    margin : float
        The largest smallest edge weight of a squeeze that balances (0 when none does).
    reason : str
        One line: why it holds or not.
    """

    holds: bool
    margin: float
    reason: str


def force_closure(
    points: ArrayLike,
    normals: ArrayLike,
    mu: float,
    model: str = "point",
    torsion: float = 0.0,
    edges: int = CONE_EDGES,
) -> ForceClosure:
    """Force closure of a grasp with friction, by linear programming on inscribed cones.

    The grasp is force closure when the wrenches of the cone edges span all six directions and
    a squeeze with every edge strictly positive balances (``G_e lambda = 0``, ``lambda > 0``):
    the classic test (Murray, Li and Sastry, *A Mathematical Introduction to Robotic
    Manipulation*, 1994, sec. 5.3). The cones are the pyramids inscribed in the circular ones,
    so a grasp found closed is closed.

    Parameters
    ----------
    points, normals, model
        As in :func:`grasp_matrix`.
    mu : float
        Coulomb friction coefficient, >= 0.
    torsion : float
        A soft finger's torsional friction coefficient ``mu_t``, m (``|c_t| <= mu_t c_n``).
    edges : int
        Edges of each inscribed pyramid, 3 to 64.

    Returns
    -------
    ForceClosure
    """
    from scipy.optimize import linprog

    v.one_of("model", model, CONTACT_MODELS)
    mu = float(v.nonnegative("mu", v.scalar("mu", mu)))
    torsion = float(v.nonnegative("torsion", v.scalar("torsion", torsion)))
    edges = v.integer("edges", edges, 3, 64)
    p, n, t1, t2 = _contacts(points, normals)
    columns = list(_edge_wrenches(p, n, t1, t2, mu, edges).T)
    if model == "soft":
        for i in range(p.shape[0]):
            for s in (1.0, -1.0):
                columns.append(np.concatenate([n[i], np.cross(p[i], n[i]) + s * torsion * n[i]]))
    wrenches = np.array(columns).T  # (6, M)
    rank = int(np.linalg.matrix_rank(wrenches, tol=1e-9 * max(1.0, np.abs(wrenches).max())))
    if rank < 6:
        return ForceClosure(
            False,
            0.0,
            f"the contact wrenches span {rank} of the 6 directions: some object "
            "motion meets no resistance (more contacts, friction or a soft finger)",
        )
    m = wrenches.shape[1]
    # variables: lambda (m), d; maximise d s.t. W lambda = 0, sum lambda = 1, lambda_j >= d
    cost = np.zeros(m + 1)
    cost[-1] = -1.0
    a_eq = np.vstack([np.hstack([wrenches, np.zeros((6, 1))]), np.append(np.ones(m), 0.0)])
    b_eq = np.append(np.zeros(6), 1.0)
    a_ub = np.hstack([-np.eye(m), np.ones((m, 1))])
    res = linprog(
        cost,
        A_ub=a_ub,
        b_ub=np.zeros(m),
        A_eq=a_eq,
        b_eq=b_eq,
        bounds=[(0, None)] * m + [(None, None)],
    )
    margin = float(-res.fun) if res.status == 0 else 0.0
    if margin > 1e-9 / m:
        return ForceClosure(True, margin, "a squeeze inside every friction cone balances")
    return ForceClosure(
        False,
        0.0,
        f"no squeeze balances inside the friction cones (mu = {mu:g}): the fingers cannot press "
        "without pushing the object away",
    )


def opposed_tilt_limit_deg(
    mu: ArrayLike, width: ArrayLike, tip_radius: ArrayLike, axis: ArrayLike
) -> float | np.ndarray:
    """Largest rotation of a squeezed object about ``axis`` held by friction, degrees.

    Two opposed rounded tips close along ``x`` on parallel faces ``width`` apart (Sec. 2 in
    3D): ``theta_max = acos((cos xi_max - a_x^2) / (1 - a_x^2))`` with ``xi_max`` of eqs 1-2
    (:func:`tactstiff.friction.limiting_orientation`) and ``a_x`` the axis's ``x`` component.

    Parameters
    ----------
    mu, width, tip_radius : float or array_like
        As in :func:`tactstiff.friction.limiting_orientation` (same length unit).
    axis : array_like, shape (3,)
        The rotation axis (any length > 0).

    Returns
    -------
    float or numpy.ndarray
        Degrees; ``inf`` where no rotation about the axis leaves the cones (the grasp axis).
    """
    from .friction import limiting_orientation

    a = v.shaped("axis", axis, (3,))
    length = float(np.linalg.norm(a))
    if not length > 1e-12:
        raise ValueError("axis must be a nonzero vector")
    a_x = a[0] / length
    xi = np.radians(np.asarray(limiting_orientation(mu, width, tip_radius), dtype=float))
    if 1.0 - a_x**2 < 1e-15:
        return v.scalar_or_array(np.full(np.shape(xi), np.inf))
    cos_limit = (np.cos(xi) - a_x**2) / (1.0 - a_x**2)
    with np.errstate(invalid="ignore"):
        theta = np.degrees(np.asarray(_tilt_numeric().theta_max(a_x=a_x, xi_max=xi), dtype=float))
    return v.scalar_or_array(np.where(cos_limit <= -1.0, np.inf, theta))


# --- the friction-limited tilt of N fingers (Sec. 2 generalised) ---------------------------


def opposed_contacts(width: float, tip_radius: float) -> ContactsOfPose:
    """Contacts of two rounded tips closing along ``x`` on parallel faces ``width`` apart.

    Returns ``contacts(R) -> (points, normals)``: after the object (faces normal to ``x``,
    centred on the origin) is rotated by ``R`` (3 x 3), each tip closes along ``x`` until it
    touches its face; the contacts and the normals into the object (same length unit).
    """
    d = float(v.length("width", v.scalar("width", width)))
    r_f = float(v.length("tip_radius", v.scalar("tip_radius", tip_radius), allow_zero=True))

    def contacts(rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        n = rotation @ np.array([1.0, 0.0, 0.0])
        a = (d / 2 + r_f) / n[0]
        c1, c2 = np.array([-a, 0.0, 0.0]), np.array([a, 0.0, 0.0])
        return np.array([c1 + r_f * n, c2 - r_f * n]), np.array([n, -n])

    return contacts


def ring_contacts(cylinder_radius: float, tip_radius: float, fingers: int = 3) -> ContactsOfPose:
    """Contacts of ``fingers`` rounded tips spaced evenly around a cylinder (axis ``z``).

    Returns ``contacts(R) -> (points, normals)``: after the cylinder is rotated by ``R`` about
    its centre, each tip closes along its radial line (in the ``xy`` plane) until it touches
    the surface; the contacts and the normals into the cylinder (same length unit).
    """
    radius = float(v.length("cylinder_radius", v.scalar("cylinder_radius", cylinder_radius)))
    r_f = float(v.length("tip_radius", v.scalar("tip_radius", tip_radius), allow_zero=True))
    count = v.integer("fingers", fingers, 2, MAX_CONTACTS)
    angles = 2 * np.pi * np.arange(count) / count
    radial = np.column_stack([np.cos(angles), np.sin(angles), np.zeros(count)])

    def contacts(rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = rotation @ np.array([0.0, 0.0, 1.0])
        along = radial @ k
        off_axis = radial - along[:, None] * k  # each radial direction off the cylinder axis
        reach = np.linalg.norm(off_axis, axis=1)
        out = off_axis / reach[:, None]
        centres = ((radius + r_f) / reach)[:, None] * radial
        return centres - r_f * out, -out

    return contacts


@dataclass(frozen=True)
class TiltLimit:
    """The friction-limited tilt about one axis, certified between two bounds, degrees.

    Attributes
    ----------
    low : float
        The grasp holds at every tilt up to it with the pyramids inscribed in the cones (so it
        holds with the circular cones).
    high : float
        Beyond it no squeeze balances even with the circumscribed pyramids (so none does with
        the circular cones); ``inf`` when none was found up to the search's end.
    """

    low: float
    high: float

    @property
    def value(self) -> float:
        """The middle of the bracket, degrees."""
        return 0.5 * (self.low + self.high)


def _edge_wrenches(p, n, t1, t2, mu: float, edges: int) -> np.ndarray:
    """The object wrenches ``[f; p x f]`` of each contact's friction-pyramid edges
    ``f = n + mu (cos a t1 + sin a t2)``, contact by contact: shape (6, N edges)."""
    angles = 2 * np.pi * np.arange(edges) / edges
    columns = []
    for i in range(p.shape[0]):
        for a in angles:
            f = n[i] + mu * (np.cos(a) * t1[i] + np.sin(a) * t2[i])
            columns.append(np.concatenate([f, np.cross(p[i], f)]))
    return np.array(columns).T


def _balances(points: np.ndarray, normals: np.ndarray, mu: float, edges: int) -> bool:
    """Whether a squeeze (every normal component >= 1) balances inside pyramids of ``mu``."""
    from scipy.optimize import linprog

    wrenches = _edge_wrenches(points, *contact_frames(normals), mu, edges)
    owner = np.repeat(np.arange(points.shape[0]), edges)
    # the normal component of contact i is the sum of its edge weights: each >= 1
    a_ub = -np.array([(owner == i).astype(float) for i in range(points.shape[0])])
    res = linprog(
        np.zeros(len(owner)),
        A_ub=a_ub,
        b_ub=-np.ones(points.shape[0]),
        A_eq=wrenches,
        b_eq=np.zeros(6),
        bounds=[(0, None)] * len(owner),
    )
    return res.status == 0


def tilt_limit_deg(
    contacts: ContactsOfPose,
    mu: float,
    axis: ArrayLike,
    *,
    edges: int = 64,
    search_deg: float = 89.0,
    step_deg: float = 0.5,
    tolerance_deg: float = 1e-6,
) -> TiltLimit:
    """Largest rotation about ``axis`` at which a squeezed grasp still holds, certified.

    At each tilt the grasp holds when a squeeze with every finger pressing balances the object
    with every contact force inside its friction cone (Sec. 2: ``psi >= phi + xi`` for two
    fingers). The cone is bracketed by the inscribed and the circumscribed pyramid of
    ``edges`` sides (linear programs), and each bound found by bisection from no tilt, so the
    exact limit lies in ``[low, high]`` (up to ``tolerance_deg``). The bound is the first loss
    of equilibrium tilting away from the grasped pose, on a grid of ``step_deg`` refined by
    bisection (a narrower window of equilibrium inside one step would be missed).

    Parameters
    ----------
    contacts : callable
        ``contacts(R) -> (points, normals)`` for a rotation matrix ``R``
        (:func:`opposed_contacts`, :func:`ring_contacts`).
    mu : float
        Coulomb friction coefficient, > 0.
    axis : array_like, shape (3,)
        Rotation axis (any length > 0).
    edges : int
        Sides of the pyramids, 4 to 256.
    search_deg, step_deg, tolerance_deg : float
        Largest tilt searched, degrees, in (0, 89.9]; the grid step and the bisection
        tolerance, degrees.

    Returns
    -------
    TiltLimit
    """
    from scipy.spatial.transform import Rotation

    mu = float(v.positive("mu", v.scalar("mu", mu)))
    a = v.shaped("axis", axis, (3,))
    if not np.linalg.norm(a) > 1e-12:
        raise ValueError("axis must be a nonzero vector")
    a = a / np.linalg.norm(a)
    edges = v.integer("edges", edges, 4, 256)
    top = float(v.in_open_interval("search_deg", v.scalar("search_deg", search_deg), 0.0, 89.91))
    tol = float(v.positive("tolerance_deg", v.scalar("tolerance_deg", tolerance_deg)))
    step = float(v.in_open_interval("step_deg", v.scalar("step_deg", step_deg), 0.0, top))

    def holds(theta_deg: float, cone_mu: float) -> bool:
        rotation = Rotation.from_rotvec(np.radians(theta_deg) * a).as_matrix()
        points, normals = contacts(rotation)
        return _balances(np.asarray(points, float), np.asarray(normals, float), cone_mu, edges)

    def bound(cone_mu: float) -> float:
        if not holds(0.0, cone_mu):
            return 0.0
        # the first tilt on a grid that no longer holds, then bisection inside that step: the
        # held set need not be an interval (far out, a degenerate pose can balance again)
        grid = np.arange(step, top + step / 2, step)
        failing = next((float(t) for t in grid if not holds(float(t), cone_mu)), None)
        if failing is None:
            return math.inf
        lo, hi = failing - step, failing
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if holds(mid, cone_mu) else (lo, mid)
        return lo

    return TiltLimit(bound(mu), bound(mu / math.cos(math.pi / edges)))


# --- the stiffness error of N fingers (Sec. 3.2 generalised) -------------------------------


def world_grasp_matrix(points: ArrayLike) -> np.ndarray:
    """``G`` in world force components: ``[f; tau]`` from the tip forces ``[f_1 ... f_N]``.

    Parameters
    ----------
    points : array_like, shape (N, 3)
        Contact points, m, from the centre of compliance.

    Returns
    -------
    numpy.ndarray, shape (6, 3N)
        Blocks ``[I; [p_i]x]`` (the cross-product matrix of each contact point).
    """
    p = v.shaped("points", points, (None, 3))
    if not 1 <= p.shape[0] <= MAX_CONTACTS:
        raise ValueError(f"a grasp has 1 to {MAX_CONTACTS} contacts (got {p.shape[0]})")
    blocks = []
    for q in p:
        cross = np.array([[0.0, -q[2], q[1]], [q[2], 0.0, -q[0]], [-q[1], q[0], 0.0]])
        blocks.append(np.vstack([np.eye(3), cross]))
    return np.hstack(blocks)


def squeeze_coordinate(points: ArrayLike) -> np.ndarray:
    """The grasp (internal) force of two fingers, ``f_z = (f_1 - f_2) . u / 2`` (eq 8), as a
    row over the tip forces; ``u`` the unit vector from contact 1 to contact 2. Shape (1, 6)."""
    p = v.shaped("points", points, (2, 3))
    u = (p[1] - p[0]) / np.linalg.norm(p[1] - p[0])
    return np.concatenate([u, -u])[None, :] / 2


def stiffness_error_3d(
    points_act: ArrayLike,
    points_calc: ArrayLike,
    *,
    squeeze: bool = False,
    internal: tuple[ArrayLike, ArrayLike] | None = None,
) -> np.ndarray:
    """The stiffness error ``E`` (eq 11) of N translating fingertips in 3D: ``K_act = E K_obj``.

    The controller maps the commanded object wrench to the tip forces with the calculated
    contacts (the least-norm tip forces, ``G_calc^+``: no internal force is commanded by a
    wrench) and the fingers apply them at the actual contacts:
    ``E = G_act G_calc^+`` (6 x 6). With ``squeeze`` (two fingers), the grasp force ``f_z`` of
    eq 8 is a seventh coordinate, ``E = M_act M_calc^+`` with ``M = [G; f_z]`` (7 x 7), whose
    rows and columns ``f_x, f_y, tau_z, f_z`` in the plane are the package's 4 x 4 E
    (:func:`tactstiff.stiffness.stiffness_error_from_contacts`, rigid convention).

    Parameters
    ----------
    points_act, points_calc : array_like, shape (N, 3)
        Actual and calculated contact points, m, from the centre of compliance.
    squeeze : bool
        Add the two-finger grasp force as a coordinate.
    internal : tuple of two array_like, shape (m, 3N), optional
        Other internal-force coordinates, rows over the tip forces, actual and calculated
        (e.g. the paper's convention, finger 1's squeeze along its face normal); instead of
        ``squeeze``.

    Returns
    -------
    numpy.ndarray, shape (6 + m, 6 + m)
        Rows and columns ``f_x, f_y, f_z, tau_x, tau_y, tau_z`` (and the internal forces).
    """
    act, calc = world_grasp_matrix(points_act), world_grasp_matrix(points_calc)
    if act.shape != calc.shape:
        raise ValueError(
            f"points_act ({act.shape[1] // 3} contacts) and points_calc "
            f"({calc.shape[1] // 3}) must have the same contacts"
        )
    if squeeze and internal is not None:
        raise ValueError("give squeeze or internal, not both")
    if squeeze:
        internal = (squeeze_coordinate(points_act), squeeze_coordinate(points_calc))
    if internal is not None:
        rows = [
            v.shaped(name, h, (None, act.shape[1]))
            for name, h in zip(("internal[0]", "internal[1]"), internal, strict=True)
        ]
        if rows[0].shape != rows[1].shape:
            raise ValueError("internal[0] and internal[1] must have the same shape")
        act, calc = np.vstack([act, rows[0]]), np.vstack([calc, rows[1]])
    return act @ np.linalg.pinv(calc)
