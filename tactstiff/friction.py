"""Friction-cone limits on the orientation of a grasped object (Sec. 2, eqs 1-2, Fig. 2).

Geometry (Fig. 1), in the plane of the grasp:

* two cylindrical fingertips of radius ``r_f`` whose centres lie on one horizontal line,
  symmetric about the origin, at ``(-a, 0)`` and ``(+a, 0)``;
* an object with two flat parallel faces a distance ``d`` apart, tilted by ``xi`` so that the
  face normal is ``n = (cos xi, sin xi)`` (``xi`` measured from the horizontal, i.e. the
  object's long axis is ``xi`` from vertical);
* each tip touches its face where the face normal passes through the tip centre, so the
  contacts are ``p1 = c1 + r_f n`` and ``p2 = c2 - r_f n``; the fingers close until the
  faces are ``d`` apart, which fixes ``a``.

The grasp force acts along the line ``p1 -> p2`` at angle ``phi`` below the horizontal
(eq 2). It lies inside both friction cones (half-angle ``psi = atan(mu)``) when
``psi >= phi + xi`` (eq 1). Assumptions: rigid bodies, planar quasi-static equilibrium,
two-finger squeeze only (no gravity or external load), Coulomb friction with one ``mu`` at
both contacts.

The sympy derivation in :func:`derivation` is the single source of truth: the numeric
functions below are generated from it on first use (:func:`tactstiff.codegen.lambdify_named`).
Only the ratio ``r_f / d`` matters, so the numeric API accepts any one length unit for
``width`` and ``tip_radius``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from . import validation as v
from .codegen import NumericFunctions, cached_derivation, lambdify_named
from .setup import current


@dataclass(frozen=True)
class FrictionDerivation:
    """Symbols and results of the Sec. 2 derivation (all sympy objects).

    Attributes
    ----------
    xi, phi, mu, r_f, d, rho : sympy.Symbol
        Object tilt, grasp-force angle, friction coefficient, tip radius, object width,
        and the ratio ``rho = r_f / d``.
    normal, tangent : sympy.Matrix
        Unit face normal and tangent of the tilted object.
    half_span : sympy.Expr
        ``a``, half the distance between the tip centres when the faces are ``d`` apart.
    contact_1, contact_2 : sympy.Matrix
        Contact points on finger 1 (left) and finger 2 (right).
    r12 : sympy.Expr
        Distance between the contact points.
    phi_eq2 : sympy.Expr
        Grasp-force angle, eq 2: ``asin(2 r_f sin xi / r12)``.
    tan_cone_angle : sympy.Expr
        ``tan(phi + xi)``: the angle between the grasp line and the face normal, from the
        components of ``p2 - p1`` along the face.
    stability : sympy.Rel
        Eq 1 in the form ``tan(psi) >= tan(phi + xi)``, i.e. ``mu >= ...``.
    xi_max : sympy.Expr
        Closed form of the limiting orientation ``xi_max(mu, d, r_f)``.
    xi_max_ratio : sympy.Expr
        The same in terms of ``rho = r_f / d`` (finite for ``d -> oo``).
    mu_min_ratio : sympy.Expr
        Smallest friction coefficient that holds a tilt ``xi`` (the inverse).
    phi_ratio : sympy.Expr
        Eq 2 in terms of ``rho``.
    """

    xi: sp.Symbol
    phi: sp.Symbol
    mu: sp.Symbol
    r_f: sp.Symbol
    d: sp.Symbol
    rho: sp.Symbol
    normal: sp.Matrix
    tangent: sp.Matrix
    half_span: sp.Expr
    contact_1: sp.Matrix
    contact_2: sp.Matrix
    r12: sp.Expr
    phi_eq2: sp.Expr
    tan_cone_angle: sp.Expr
    stability: sp.Rel
    xi_max: sp.Expr
    xi_max_ratio: sp.Expr
    mu_min_ratio: sp.Expr
    phi_ratio: sp.Expr


@cached_derivation
def derivation() -> FrictionDerivation:
    """Derive contact points, eq 2, eq 1 and the limiting orientation symbolically.

    Returns
    -------
    FrictionDerivation
        The symbolic objects; cached, so the (sub-second) derivation runs once.
    """
    xi, phi, a = sp.symbols("xi phi a", real=True)
    mu, r_f, d, rho = sp.symbols("mu r_f d rho", nonnegative=True)
    n = sp.Matrix([sp.cos(xi), sp.sin(xi)])
    t = sp.Matrix([-sp.sin(xi), sp.cos(xi)])
    c1, c2 = sp.Matrix([-a, 0]), sp.Matrix([a, 0])
    p1, p2 = c1 + r_f * n, c2 - r_f * n
    # Fingers close until the faces, through p1 and p2 with normal n, are d apart.
    half_span = sp.solve(sp.Eq(((p2 - p1).T * n)[0], d), a)[0]
    p1, p2 = p1.subs(a, half_span), p2.subs(a, half_span)
    r12_vec = p2 - p1
    r12 = sp.sqrt(sp.trigsimp(sp.expand(r12_vec.dot(r12_vec))))
    phi_eq2 = sp.asin(2 * r_f * sp.sin(xi) / r12)
    # Angle between the grasp line and the face normal: tan = (along-face) / (normal) part.
    tan_cone_angle = sp.simplify(-r12_vec.dot(t) / r12_vec.dot(n))
    stability = sp.Ge(mu, tan_cone_angle)
    tan_xi = sp.Symbol("T")
    xi_max = sp.atan(sp.solve(sp.Eq(tan_cone_angle.subs(sp.tan(xi), tan_xi), mu), tan_xi)[0])
    xi_max = sp.simplify(xi_max)
    xi_max_ratio = sp.simplify(xi_max.subs(r_f, rho * d))
    mu_min_ratio = sp.simplify(tan_cone_angle.subs(r_f, rho * d))
    phi_ratio = sp.simplify(phi_eq2.subs(r_f, rho * d))
    return FrictionDerivation(
        xi=xi,
        phi=phi,
        mu=mu,
        r_f=r_f,
        d=d,
        rho=rho,
        normal=n,
        tangent=t,
        half_span=sp.simplify(half_span),
        contact_1=sp.simplify(p1),
        contact_2=sp.simplify(p2),
        r12=sp.simplify(r12),
        phi_eq2=phi_eq2,
        tan_cone_angle=tan_cone_angle,
        stability=stability,
        xi_max=xi_max,
        xi_max_ratio=xi_max_ratio,
        mu_min_ratio=mu_min_ratio,
        phi_ratio=phi_ratio,
    )


@cache
def _numeric() -> NumericFunctions:
    """The derived closed forms as named numpy functions, generated once."""
    dv = derivation()
    limit = lambdify_named(
        {"xi_max": dv.xi_max_ratio},
        {"mu": dv.mu, "rho": dv.rho},
        docs={"xi_max": "eqs 1-2: limiting tilt (rad) for friction mu and rho = r_f / d"},
    )
    # phi_ratio still contains d (it cancels only in the ratio); evaluate with d = 1.
    tilt = lambdify_named(
        {"mu_min": dv.mu_min_ratio, "phi": dv.phi_ratio.subs(dv.d, 1)},
        {"xi": dv.xi, "rho": dv.rho},
        docs={
            "mu_min": "eq 1 at equality: smallest mu that holds tilt xi (rad)",
            "phi": "eq 2: grasp-force angle (rad) at tilt xi (rad)",
        },
    )
    return NumericFunctions({**limit, **tilt})


MAX_RADIUS_RATIO = 1e15
"""Largest ``r_f / d`` accepted (Figure 2 draws the flat jaw as ``r_f / d = 1e12``)."""


def _ratio(width: ArrayLike, tip_radius: ArrayLike) -> np.ndarray:
    """``rho = r_f / d``; the point-contact limits (``r_f = 0`` or ``d = inf``) give 0."""
    d = v.positive("width", width, allow_inf=True)
    r = v.nonnegative("tip_radius", tip_radius)  # finite, so r / inf is exactly 0
    d, r = v.broadcast(width=d, tip_radius=r)
    with np.errstate(over="ignore"):
        rho = r / d
    if (rho > MAX_RADIUS_RATIO).any():
        raise ValueError(
            f"tip_radius / width must be <= {MAX_RADIUS_RATIO:g} (got {np.max(rho):g})"
        )
    return rho


def limiting_orientation(
    mu: ArrayLike, width: ArrayLike, tip_radius: ArrayLike
) -> float | np.ndarray:
    """Largest object tilt held by friction, in degrees (eqs 1-2, Fig. 2).

    ``xi_max = atan(mu d / (d + 2 r_f))``: at this tilt the grasp line meets the face normal
    at the friction-cone half-angle ``atan(mu)``.

    Parameters
    ----------
    mu : float or array_like
        Coulomb friction coefficient, >= 0.
    width : float or array_like
        Object width ``d`` between the flat faces, > 0 (``inf`` allowed: point contact).
    tip_radius : float or array_like
        Fingertip radius ``r_f``, >= 0, same unit as ``width`` (0: point contact), with
        ``r_f / d <= 1e15``.

    Returns
    -------
    float or numpy.ndarray
        ``xi_max`` in degrees, broadcast over the inputs.

    Examples
    --------
    >>> round(limiting_orientation(1.0, 20, 20), 2)  # r_f = d, mu = 1 (Sec. 2)
    18.43
    """
    mu = v.nonnegative("mu", mu, allow_inf=True)
    v.broadcast(mu=mu, width=width, tip_radius=tip_radius)
    rho = _ratio(width, tip_radius)
    return v.scalar_or_array(np.degrees(_numeric().xi_max(mu=mu, rho=rho)))


def friction_for_orientation(
    tilt_deg: ArrayLike, width: ArrayLike, tip_radius: ArrayLike
) -> float | np.ndarray:
    """Smallest friction coefficient that holds a tilt ``xi`` (inverse of eq 1 at equality).

    ``mu_min = (1 + 2 r_f / d) tan|xi|``.

    Parameters
    ----------
    tilt_deg : float or array_like
        Object tilt ``xi`` from the horizontal grasp line, degrees, in (-90, 90).
    width, tip_radius : float or array_like
        As in :func:`limiting_orientation`.

    Returns
    -------
    float or numpy.ndarray
        The friction coefficient at which ``xi`` is the limiting orientation.
    """
    xi = np.radians(np.abs(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0)))
    v.broadcast(tilt_deg=xi, width=width, tip_radius=tip_radius)
    rho = _ratio(width, tip_radius)
    return v.scalar_or_array(np.asarray(_numeric().mu_min(xi=xi, rho=rho), dtype=float))


def grasp_force_angle(
    tilt_deg: ArrayLike, width: ArrayLike, tip_radius: ArrayLike
) -> float | np.ndarray:
    """Angle of the grasp force below the horizontal, in degrees (eq 2).

    ``phi = asin(2 r_f sin xi / r12)`` with ``r12`` the distance between the contacts; the
    sign of ``phi`` follows the sign of ``xi`` (it tilts the grasp line against the object).

    Parameters
    ----------
    tilt_deg : float or array_like
        Object tilt ``xi`` from the horizontal grasp line, degrees, in (-90, 90).
    width, tip_radius : float or array_like
        As in :func:`limiting_orientation`.

    Returns
    -------
    float or numpy.ndarray
        ``phi`` in degrees.
    """
    xi = np.radians(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0))
    v.broadcast(tilt_deg=xi, width=width, tip_radius=tip_radius)
    rho = _ratio(width, tip_radius)
    phi = _numeric().phi(xi=xi, rho=rho)
    return v.scalar_or_array(np.degrees(np.asarray(phi, dtype=float)))


def paper_bound_friction(width: float | None = None, tip_radius: float | None = None) -> float:
    """Friction coefficient at which eqs 1-2 give the paper's 10 deg bound (Sec. 5.1).

    The paper states the "maximum orientation angle error of 10 degrees predicted by Figure 2"
    for its 2 cm handle and 15.7 mm covered tips, but not ``mu``; inverting eqs 1-2
    (:func:`friction_for_orientation`) gives 0.453. The one definition used by the
    simulation (:func:`tactstiff.simulation.default_mu`) and the insertion budget.

    Parameters
    ----------
    width, tip_radius : float, optional
        Object width ``d`` and fingertip radius ``r_f``, m (default: the peg and fingertip of
        the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    float
    """
    from .params import PAPER

    s = current()
    d = s.peg.handle_width if width is None else v.scalar("width", width)
    r_f = s.fingertip.contact_radius if tip_radius is None else v.scalar("tip_radius", tip_radius)
    v.length("width", d)
    v.length("tip_radius", r_f, allow_zero=True)
    return float(friction_for_orientation(PAPER.predicted_max_tilt_deg, d, r_f))


def configured_friction() -> float:
    """The fingertip-object friction of the setup in force (its ``contact``,
    :func:`tactstiff.setup.current`).

    The paper's configuration leaves it unset: then :func:`paper_bound_friction`, the value at
    which eqs 1-2 give Figure 2's 10 deg bound (Sec. 5.1, *assumed*) for the setup's peg and
    tips.

    Returns
    -------
    float
    """
    mu = current().contact.friction
    return paper_bound_friction() if mu is None else float(mu)
