"""Peg insertion: chamfer, entry and wedging conditions (Sec. 5.2).

The paper's one number: "six degrees of object orientation error results in a tip positional
error of 4.7 mm which far exceeds the chamfer width of 0.5 mm" (Sec. 5.2). This module turns it
into conditions a user can rerun for their own peg.

Geometry, in the plane of the hand (the plane of Fig. 3): a peg of diameter ``d`` held at a
lever arm ``L`` above its tip, tilted by ``theta`` from the slot axis, over a slot of width
``D = d + clearance`` whose mouth has a chamfer of width ``w``. The peg's tip moves laterally by
``L sin(theta)`` (Sec. 5.2: "proportional to the sine of this angle"). The entry conditions are
Whitney's quasi-static rigid-part conditions (D. E. Whitney, "Quasi-static assembly of
compliantly supported rigid parts", ASME J. Dyn. Syst. Meas. Control 104, 65-77, 1982), with
clearance ratio ``c = (D - d) / D``.

As in :mod:`tactstiff.friction`, :func:`derivation` (sympy) is the single source of the closed
forms and the numeric functions are generated from it (:func:`tactstiff.codegen.lambdify_named`).
Length arguments accept any one consistent unit; angles are in degrees.

The tolerance budget and the Monte Carlo success rate that combine these conditions with the
error sources of the other modules live in :mod:`tactstiff.budget`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import sympy as sp
from numpy.typing import ArrayLike

from . import validation as v
from .codegen import NumericFunctions, cached_derivation, lambdify_one
from .params import PAPER, Insertion, Peg
from .setup import current

# --- the closed forms -----------------------------------------------------------------------


@dataclass(frozen=True)
class InsertionDerivation:
    """Symbols and closed forms of the insertion conditions (all sympy objects).

    Attributes
    ----------
    theta, L, d, D, c, mu, l : sympy.Symbol
        Tilt from the slot axis, lever arm, peg and slot diameters, clearance ratio, peg-slot
        friction, insertion depth.
    tip_error, tip_error_small : sympy.Expr
        Lateral tip error ``L sin(theta)`` (Sec. 5.2) and its small-angle form ``L theta``.
    two_point : sympy.Eq
        Two-point contact geometry (Whitney 1982), derived from vectors:
        ``l sin(theta) + d cos(theta) = D``.
    depth, depth_small : sympy.Expr
        Two-point-contact depth ``l(theta)`` and its leading small-angle term ``c D / theta``.
    theta_max, theta_max_c, theta_max_small : sympy.Expr
        Largest tilt at which the peg fits the slot, ``acos(d / D)``; in terms of ``c``; and
        its leading term ``sqrt(2 c)``.
    wedge_tilt, wedge_tilt_small : sympy.Expr
        Tilt above which two-point contact can wedge (``l / D < mu``, Whitney 1982), exact, and
        its small-angle form ``c / mu``.
    """

    theta: sp.Symbol
    L: sp.Symbol
    d: sp.Symbol
    D: sp.Symbol
    c: sp.Symbol
    mu: sp.Symbol
    l: sp.Symbol  # noqa: E741 - Whitney's name for the insertion depth
    tip_error: sp.Expr
    tip_error_small: sp.Expr
    two_point: sp.Eq
    depth: sp.Expr
    depth_small: sp.Expr
    theta_max: sp.Expr
    theta_max_c: sp.Expr
    theta_max_small: sp.Expr
    wedge_tilt: sp.Expr
    wedge_tilt_small: sp.Expr


@cached_derivation
def derivation() -> InsertionDerivation:
    """Derive the tip error, two-point-contact depth, entry limit and wedging tilt.

    Returns
    -------
    InsertionDerivation
        The symbolic objects; cached (the derivation takes well under a second).
    """
    th, L, d, D, c, mu, l = sp.symbols("theta L d D c mu l", positive=True)  # noqa: E741
    # Peg axis (tip -> grasp) u and the across-peg direction n, tilted by theta.
    u = sp.Matrix([-sp.sin(th), sp.cos(th)])
    n = sp.Matrix([sp.cos(th), sp.sin(th)])
    tip_error = L * sp.sin(th)  # lateral component of the tip's displacement, L * (0,-1) rotated
    # Two-point contact: leading tip corner A on the right wall x = D/2; the other side of the
    # peg (through A - d n, along u) meets the left mouth corner (x = -D/2) after depth l.
    a = sp.Matrix([D / 2, 0])
    b = a - d * n + l * u
    two_point = sp.Eq(sp.expand(-b[0]), D / 2)  # b_x = -D/2
    depth = sp.simplify(sp.solve(two_point, l)[0])
    two_point = sp.Eq(l * sp.sin(th) + d * sp.cos(th), D)
    with_c = {d: D * (1 - c)}
    depth_small = sp.series(depth.subs(with_c), th, 0, 1).removeO()
    # Horizontal section of a cylinder tilted by theta: d / cos(theta) across; it fits if <= D.
    roots = sp.solve(sp.Eq(d / sp.cos(th), D), th)
    theta_max = next(r for r in roots if 0 < float(r.subs({d: 1, D: 1.01})) < sp.pi / 2)
    theta_max_c = theta_max.subs(with_c)
    theta_max_small = sp.series(sp.acos(1 - c), c, 0, 1).removeO()
    # Wedging possible when two-point contact happens shallower than l = mu D (Whitney 1982).
    roots = sp.solve(sp.Eq(depth.subs(with_c) / D, mu), th)
    wedge_tilt = min(roots, key=lambda r: float(r.subs({c: sp.Rational(1, 1000), mu: 0.2})))
    wedge_tilt_small = sp.series(wedge_tilt, c, 0, 2).removeO()
    return InsertionDerivation(
        theta=th,
        L=L,
        d=d,
        D=D,
        c=c,
        mu=mu,
        l=l,
        tip_error=tip_error,
        tip_error_small=L * th,
        two_point=two_point,
        depth=depth,
        depth_small=sp.simplify(depth_small),
        theta_max=theta_max,
        theta_max_c=theta_max_c,
        theta_max_small=theta_max_small,
        wedge_tilt=sp.simplify(wedge_tilt),
        wedge_tilt_small=sp.simplify(wedge_tilt_small),
    )


@cache
def _numeric() -> NumericFunctions:
    """The closed forms as named numpy functions, generated once (angles in rad)."""
    dv = derivation()
    depth = lambdify_one(
        "depth",
        dv.depth,
        {"theta": dv.theta, "d": dv.d, "D": dv.D},
        "Whitney 1982: two-point-contact depth l = (D - d cos theta) / sin theta",
    )
    theta_max = lambdify_one(
        "theta_max", dv.theta_max_c, {"c": dv.c}, "Whitney 1982: largest entry tilt acos(1 - c)"
    )
    wedge = lambdify_one(
        "wedge_tilt",
        dv.wedge_tilt,
        {"c": dv.c, "mu": dv.mu},
        "Whitney 1982: tilt above which two-point contact can wedge (l / D < mu)",
    )
    return NumericFunctions({"depth": depth, "theta_max": theta_max, "wedge_tilt": wedge})


# --- geometry and conditions ----------------------------------------------------------------


def _slot(peg_diameter: ArrayLike, slot_clearance: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    d = v.length("peg_diameter", peg_diameter)
    clearance = v.length("slot_clearance", slot_clearance, allow_zero=True)
    d, clearance = v.broadcast(peg_diameter=d, slot_clearance=clearance)
    return d, d + clearance


def clearance_ratio(peg_diameter: ArrayLike, slot_clearance: ArrayLike) -> float | np.ndarray:
    """Whitney's clearance ratio ``c = (D - d) / D`` with ``D = d + slot_clearance``.

    Parameters
    ----------
    peg_diameter : float or array_like
        Peg diameter ``d``, in [1e-12, 1e6] (any length unit).
    slot_clearance : float or array_like
        Diametral clearance ``D - d``, 0 or in [1e-12, 1e6], same unit.

    Returns
    -------
    float or numpy.ndarray
        ``c``, dimensionless, in [0, 1).
    """
    d, big_d = _slot(peg_diameter, slot_clearance)
    return v.scalar_or_array((big_d - d) / big_d)


def tip_lateral_error(tilt_deg: ArrayLike, lever_arm: ArrayLike) -> float | np.ndarray:
    """Lateral error of the peg tip from an orientation error, ``L sin(theta)`` (Sec. 5.2).

    Parameters
    ----------
    tilt_deg : float or array_like
        Orientation error, degrees, in (-90, 90).
    lever_arm : float or array_like
        Distance from the grasp to the tip, in [1e-12, 1e6] (any length unit; the result
        has it).

    Returns
    -------
    float or numpy.ndarray
        Lateral tip error, signed as the tilt, in the unit of ``lever_arm``.
    """
    theta = np.radians(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0))
    lever = v.length("lever_arm", lever_arm)
    theta, lever = v.broadcast(tilt_deg=theta, lever_arm=lever)
    return v.scalar_or_array(lever * np.sin(theta))


def tilt_for_tip_error(tip_error: ArrayLike, lever_arm: ArrayLike) -> float | np.ndarray:
    """Orientation error that moves the tip by ``tip_error``: ``asin(e / L)``, degrees.

    Parameters
    ----------
    tip_error : float or array_like
        Lateral tip error, in [-L, L].
    lever_arm : float or array_like
        Distance from the grasp to the tip, in [1e-12, 1e6], same unit.

    Returns
    -------
    float or numpy.ndarray
        Orientation error, degrees.
    """
    e = v.as_real("tip_error", tip_error)
    lever = v.length("lever_arm", lever_arm)
    e, lever = v.broadcast(tip_error=e, lever_arm=lever)
    if np.any(np.abs(e) > lever):
        raise ValueError("tip_error must not exceed lever_arm in magnitude")
    return v.scalar_or_array(np.degrees(np.arcsin(e / lever)))


def lever_arm_from_paper(
    tilt_deg: ArrayLike = PAPER.insertion_tilt_deg,
    tip_error: ArrayLike = PAPER.insertion_tip_error,
) -> float | np.ndarray:
    """The lever arm the paper's Sec. 5.2 numbers imply: ``L = e / sin(theta)``.

    With the defaults (6 deg, 4.7 mm) it returns 44.96 mm (in m): the paper states the tip
    error is proportional to the sine of the orientation error, so this is the grasp-to-tip
    distance of its setup. It is an inference; :class:`tactstiff.params.Insertion` lets a user
    set their own.

    Parameters
    ----------
    tilt_deg : float or array_like
        Orientation error, degrees, in (0, 90).
    tip_error : float or array_like
        The lateral tip error it causes, > 0.

    Returns
    -------
    float or numpy.ndarray
        ``L``, in the unit of ``tip_error``.
    """
    theta = np.radians(v.in_open_interval("tilt_deg", tilt_deg, 0.0, 90.0))
    e = v.length("tip_error", tip_error)
    theta, e = v.broadcast(tilt_deg=theta, tip_error=e)
    with np.errstate(over="ignore"):
        lever = e / np.sin(theta)
    if not np.isfinite(lever).all():
        raise ValueError("tilt_deg is too small for tip_error: the lever arm overflows")
    return v.scalar_or_array(lever)


def chamfer_allowance(
    chamfer: ArrayLike, peg_diameter: ArrayLike, slot_clearance: ArrayLike
) -> float | np.ndarray:
    """Largest lateral tip error that still lands on the chamfer: ``w + (D - d) / 2``.

    Chamfer-crossing condition of Whitney (1982): the lateral error of the peg tip relative to
    the slot axis must be smaller than the chamfer width plus the radial clearance, else the tip
    lands on the flat beside the slot.

    Parameters
    ----------
    chamfer : float or array_like
        Chamfer width ``w``, >= 0.
    peg_diameter, slot_clearance : float or array_like
        As in :func:`clearance_ratio`, same unit.

    Returns
    -------
    float or numpy.ndarray
        The allowance, same unit.
    """
    w = v.length("chamfer", chamfer, allow_zero=True)
    d, big_d = _slot(peg_diameter, slot_clearance)
    v.broadcast(chamfer=w, peg_diameter=d)
    return v.scalar_or_array(w + (big_d - d) / 2)


def crosses_chamfer(
    tip_error: ArrayLike, chamfer: ArrayLike, peg_diameter: ArrayLike, slot_clearance: ArrayLike
) -> np.bool_ | np.ndarray:
    """True where ``|tip_error| <= w + (D - d) / 2`` (chamfer crossing, Whitney 1982).

    Parameters
    ----------
    tip_error : float or array_like
        Lateral tip error.
    chamfer, peg_diameter, slot_clearance : float or array_like
        As in :func:`chamfer_allowance`, same unit.

    Returns
    -------
    numpy.bool_ or numpy.ndarray of bool
    """
    e = v.as_real("tip_error", tip_error)
    allowance = chamfer_allowance(chamfer, peg_diameter, slot_clearance)
    v.broadcast(tip_error=e, chamfer=allowance)
    return np.abs(e) <= allowance


def max_entry_tilt(
    peg_diameter: ArrayLike, slot_clearance: ArrayLike, *, small_angle: bool = False
) -> float | np.ndarray:
    """Largest tilt at which the peg fits into the slot at all, degrees (Whitney 1982).

    ``theta_m = acos(d / D)``: the horizontal section of the tilted peg is ``d / cos(theta)``
    wide and must not exceed ``D``. Small clearance: ``theta_m ~ sqrt(2 c)`` (relative error
    ``c / 12``).

    Parameters
    ----------
    peg_diameter, slot_clearance : float or array_like
        As in :func:`clearance_ratio`.
    small_angle : bool
        Return ``sqrt(2 c)`` instead of the exact form.

    Returns
    -------
    float or numpy.ndarray
        ``theta_m``, degrees.
    """
    c = np.asarray(clearance_ratio(peg_diameter, slot_clearance))
    theta = np.sqrt(2 * c) if v.flag("small_angle", small_angle) else _numeric().theta_max(c=c)
    return v.scalar_or_array(np.degrees(theta))


def two_point_contact_depth(
    tilt_deg: ArrayLike,
    peg_diameter: ArrayLike,
    slot_clearance: ArrayLike,
    *,
    small_angle: bool = False,
) -> float | np.ndarray:
    """Insertion depth at which a tilted peg makes two-point contact (Whitney 1982).

    From ``l sin(theta) + d cos(theta) = D``: ``l = (D - d cos(theta)) / sin(theta)``; small
    angle ``l ~ c D / theta``. Tilts at or above :func:`max_entry_tilt` give NaN (the peg does
    not fit); zero tilt gives ``inf`` (no two-point contact).

    Parameters
    ----------
    tilt_deg : float or array_like
        Tilt from the slot axis, degrees, in [0, 90).
    peg_diameter, slot_clearance : float or array_like
        As in :func:`clearance_ratio`; the depth has their unit.
    small_angle : bool
        Return ``c D / theta``.

    Returns
    -------
    float or numpy.ndarray
        ``l``, in the unit of the diameters (``inf`` at zero tilt, NaN where the peg does not
        fit).
    """
    theta = np.radians(v.in_closed_interval("tilt_deg", tilt_deg, 0.0, 90.0))
    if np.any(theta >= np.pi / 2):
        raise ValueError("tilt_deg must be < 90")
    small_angle = v.flag("small_angle", small_angle)
    d, big_d = _slot(peg_diameter, slot_clearance)
    theta, d, big_d = v.broadcast(tilt_deg=theta, peg_diameter=d, slot_clearance=big_d)
    theta_m = np.arccos(d / big_d)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        if small_angle:
            depth = (big_d - d) / theta
        else:
            depth = _numeric().depth(theta=theta, d=d, D=big_d)
        depth = np.where(theta == 0, np.inf, depth)
    return v.scalar_or_array(np.where(theta >= theta_m, np.nan, depth))


def wedging_tilt(
    peg_diameter: ArrayLike, slot_clearance: ArrayLike, mu: ArrayLike, *, small_angle: bool = False
) -> float | np.ndarray:
    """Tilt above which two-point contact can wedge, degrees (Whitney 1982).

    Wedging is possible when two-point contact occurs at a depth ``l < mu D``. With
    :func:`two_point_contact_depth` this is a tilt threshold; the exact root is
    ``2 atan((mu - sqrt(mu^2 - 2c + c^2)) / (2 - c))`` and the small-angle form is ``c / mu``.
    If ``mu <= sin(theta_m)`` the peg cannot wedge at any tilt that fits: ``inf``.

    Parameters
    ----------
    peg_diameter, slot_clearance : float or array_like
        As in :func:`clearance_ratio`.
    mu : float or array_like
        Peg-slot friction coefficient, in (0, 1e6).
    small_angle : bool
        Return ``c / mu``.

    Returns
    -------
    float or numpy.ndarray
        Wedging tilt, degrees (``inf``: no wedging at any tilt that fits).
    """
    c = np.asarray(clearance_ratio(peg_diameter, slot_clearance))
    mu = v.in_open_interval("mu", mu, 0.0, 1e6)
    c, mu = v.broadcast(slot_clearance=c, mu=mu)
    if v.flag("small_angle", small_angle):
        theta = c / mu
    else:
        with np.errstate(invalid="ignore"):
            theta = _numeric().wedge_tilt(c=c, mu=mu)
        theta = np.where(mu**2 > 2 * c - c**2, theta, np.inf)
    return v.scalar_or_array(np.degrees(theta))


def wedging_possible(
    tilt_deg: ArrayLike, peg_diameter: ArrayLike, slot_clearance: ArrayLike, mu: ArrayLike
) -> np.bool_ | np.ndarray:
    """True where a peg entering with this tilt can wedge: ``wedging_tilt < |theta| < theta_m``.

    Parameters
    ----------
    tilt_deg : float or array_like
        Tilt from the slot axis, degrees, in (-90, 90).
    peg_diameter, slot_clearance, mu : float or array_like
        As in :func:`wedging_tilt`.

    Returns
    -------
    numpy.bool_ or numpy.ndarray of bool
    """
    tilt = np.abs(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0))
    theta_w = wedging_tilt(peg_diameter, slot_clearance, mu)
    theta_m = max_entry_tilt(peg_diameter, slot_clearance)
    v.broadcast(tilt_deg=tilt, mu=theta_w)
    return (tilt > theta_w) & (tilt < theta_m)


@dataclass(frozen=True)
class InsertionCheck:
    """Outcome of :func:`check_insertion` for one tilt (lengths in m, angles in degrees)."""

    tilt_deg: float
    tip_error: float
    allowance: float
    margin: float
    crosses_chamfer: bool
    max_entry_tilt_deg: float
    enters: bool
    wedging_tilt_deg: float
    wedging_possible: bool


def check_insertion(
    tilt_deg: float,
    *,
    peg: Peg | None = None,
    setup: Insertion | None = None,
    positioning_error: float = 0.0,
) -> InsertionCheck:
    """Apply every condition to one orientation error, for a peg and slot (SI lengths).

    Parameters
    ----------
    tilt_deg : float
        Orientation error of the peg, degrees.
    peg : Peg, optional
        Peg diameter, slot clearance and chamfer (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    setup : Insertion, optional
        Lever arm and peg-slot friction (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    positioning_error : float
        Lateral translation error of the peg added to the tilt's tip error, m.

    Returns
    -------
    InsertionCheck
    """
    s = current()
    peg = s.peg if peg is None else peg
    setup = s.insertion if setup is None else setup
    tilt = float(v.in_open_interval("tilt_deg", v.scalar("tilt_deg", tilt_deg), -90.0, 90.0))
    pos = float(
        v.length(
            "positioning_error", v.scalar("positioning_error", positioning_error), allow_zero=True
        )
    )
    if not isinstance(peg, Peg):
        raise TypeError(f"peg must be a tactstiff.params.Peg (got {type(peg).__name__})")
    if not isinstance(setup, Insertion):
        raise TypeError(f"setup must be a tactstiff.params.Insertion (got {type(setup).__name__})")
    if peg.chamfer >= peg.diameter / 2:
        raise ValueError(
            f"chamfer {peg.chamfer * 1e3:g} mm must be less than the peg's radius "
            f"{peg.diameter / 2 * 1e3:g} mm (a chamfer is cut into the peg's rim)"
        )
    tip = abs(tip_lateral_error(tilt, setup.lever_arm)) + pos
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = max_entry_tilt(peg.diameter, peg.clearance)
    theta_w = wedging_tilt(peg.diameter, peg.clearance, setup.slot_friction)
    return InsertionCheck(
        tilt_deg=tilt,
        tip_error=tip,
        allowance=allowance,
        margin=allowance - tip,
        crosses_chamfer=bool(tip <= allowance),
        max_entry_tilt_deg=theta_m,
        enters=bool(abs(tilt) < theta_m),
        wedging_tilt_deg=theta_w,
        wedging_possible=bool(theta_w < abs(tilt) < theta_m),
    )
