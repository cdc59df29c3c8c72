"""Peg insertion: chamfer, entry and wedging conditions, budget and Monte Carlo (Sec. 5.2).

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
forms and the numeric functions are lambdified from it. Length arguments accept any one
consistent unit; angles are in degrees.

Integration points (filled from the other modules when they exist, with a stated fallback):
:func:`touch_tilt_error` (``tactstiff.tactile``), :func:`tracking_tilt_error` and
:func:`settled_tilt` (``tactstiff.simulation`` or its ``data/fig5|6_*.csv``).
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import cache
from pathlib import Path

import numpy as np
import sympy as sp
from scipy.special import ndtri

from . import friction
from . import validation as v
from .io import DATA_DIR, atomic_write_text, read_csv, write_csv
from .params import FINGERTIP, INSERTION, PAPER, PEG, TACTILE_ARRAY, Insertion, Peg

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


@cache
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
        theta=th, L=L, d=d, D=D, c=c, mu=mu, l=l, tip_error=tip_error,
        tip_error_small=L * th, two_point=two_point, depth=depth,
        depth_small=sp.simplify(depth_small), theta_max=theta_max, theta_max_c=theta_max_c,
        theta_max_small=theta_max_small, wedge_tilt=sp.simplify(wedge_tilt),
        wedge_tilt_small=sp.simplify(wedge_tilt_small),
    )  # fmt: skip


@cache
def _numeric():
    """Lambdify the closed forms once (numpy backend)."""
    dv = derivation()
    depth = sp.lambdify((dv.theta, dv.d, dv.D), dv.depth, "numpy")
    theta_max = sp.lambdify((dv.c,), dv.theta_max_c, "numpy")
    wedge = sp.lambdify((dv.c, dv.mu), dv.wedge_tilt, "numpy")
    return depth, theta_max, wedge


# --- geometry and conditions ----------------------------------------------------------------


def _slot(peg_diameter, slot_clearance):
    d = v.positive("peg_diameter", peg_diameter)
    clearance = v.nonnegative("slot_clearance", slot_clearance)
    return d, d + clearance


def clearance_ratio(peg_diameter, slot_clearance):
    """Whitney's clearance ratio ``c = (D - d) / D`` with ``D = d + slot_clearance``.

    Parameters
    ----------
    peg_diameter : float or array_like
        Peg diameter ``d``, > 0.
    slot_clearance : float or array_like
        Diametral clearance ``D - d``, >= 0, same unit.
    """
    d, big_d = _slot(peg_diameter, slot_clearance)
    return v.scalar_or_array((big_d - d) / big_d)


def tip_lateral_error(tilt_deg, lever_arm):
    """Lateral error of the peg tip from an orientation error, ``L sin(theta)`` (Sec. 5.2).

    Parameters
    ----------
    tilt_deg : float or array_like
        Orientation error, degrees, in (-90, 90).
    lever_arm : float or array_like
        Distance from the grasp to the tip, > 0 (any length unit; the result has it).
    """
    theta = np.radians(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0))
    return v.scalar_or_array(v.positive("lever_arm", lever_arm) * np.sin(theta))


def tilt_for_tip_error(tip_error, lever_arm):
    """Orientation error that moves the tip by ``tip_error``: ``asin(e / L)``, degrees.

    Parameters
    ----------
    tip_error : float or array_like
        Lateral tip error, in [-L, L].
    lever_arm : float or array_like
        Distance from the grasp to the tip, > 0, same unit.
    """
    e = v.as_real("tip_error", tip_error)
    lever = v.positive("lever_arm", lever_arm)
    if np.any(np.abs(e) > lever):
        raise ValueError("tip_error must not exceed lever_arm in magnitude")
    return v.scalar_or_array(np.degrees(np.arcsin(e / lever)))


def lever_arm_from_paper(tilt_deg=PAPER.insertion_tilt_deg, tip_error=PAPER.insertion_tip_error):
    """The lever arm the paper's Sec. 5.2 numbers imply: ``L = e / sin(theta)``.

    With the defaults (6 deg, 4.7 mm) it returns 44.96 mm (in m): the paper states the tip
    error is proportional to the sine of the orientation error, so this is the grasp-to-tip
    distance of its setup. It is an inference; :class:`tactstiff.params.Insertion` lets a user
    set their own.
    """
    theta = np.radians(v.in_open_interval("tilt_deg", tilt_deg, 0.0, 90.0))
    return v.scalar_or_array(v.positive("tip_error", tip_error) / np.sin(theta))


def chamfer_allowance(chamfer, peg_diameter, slot_clearance):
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
    """
    w = v.nonnegative("chamfer", chamfer)
    d, big_d = _slot(peg_diameter, slot_clearance)
    return v.scalar_or_array(w + (big_d - d) / 2)


def crosses_chamfer(tip_error, chamfer, peg_diameter, slot_clearance):
    """True where ``|tip_error| <= w + (D - d) / 2`` (chamfer crossing, Whitney 1982)."""
    e = v.as_real("tip_error", tip_error)
    return np.abs(e) <= chamfer_allowance(chamfer, peg_diameter, slot_clearance)


def max_entry_tilt(peg_diameter, slot_clearance, *, small_angle=False):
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
    """
    c = np.asarray(clearance_ratio(peg_diameter, slot_clearance))
    theta = np.sqrt(2 * c) if small_angle else _numeric()[1](c)
    return v.scalar_or_array(np.degrees(theta))


def two_point_contact_depth(tilt_deg, peg_diameter, slot_clearance, *, small_angle=False):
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
    """
    theta = np.radians(v.in_closed_interval("tilt_deg", tilt_deg, 0.0, 90.0))
    if np.any(theta >= np.pi / 2):
        raise ValueError("tilt_deg must be < 90")
    d, big_d = _slot(peg_diameter, slot_clearance)
    theta_m = np.arccos(d / big_d)
    with np.errstate(divide="ignore", invalid="ignore"):
        if small_angle:
            depth = (big_d - d) / theta
        else:
            depth = _numeric()[0](theta, d, big_d)
        depth = np.where(theta == 0, np.inf, depth)
    return v.scalar_or_array(np.where(theta >= theta_m, np.nan, depth))


def wedging_tilt(peg_diameter, slot_clearance, mu, *, small_angle=False):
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
        Peg-slot friction coefficient, > 0.
    small_angle : bool
        Return ``c / mu``.
    """
    c = np.asarray(clearance_ratio(peg_diameter, slot_clearance))
    mu = v.positive("mu", mu)
    if small_angle:
        theta = c / mu
    else:
        with np.errstate(invalid="ignore"):
            theta = _numeric()[2](c, mu)
        theta = np.where(mu**2 > 2 * c - c**2, theta, np.inf)
    return v.scalar_or_array(np.degrees(theta))


def wedging_possible(tilt_deg, peg_diameter, slot_clearance, mu):
    """True where a peg entering with this tilt can wedge: ``wedging_tilt < |theta| < theta_m``."""
    tilt = np.abs(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0))
    theta_w = wedging_tilt(peg_diameter, slot_clearance, mu)
    theta_m = max_entry_tilt(peg_diameter, slot_clearance)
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


def check_insertion(tilt_deg, *, peg: Peg = PEG, setup: Insertion = INSERTION,
                    positioning_error=0.0) -> InsertionCheck:  # fmt: skip
    """Apply every condition to one orientation error, for a peg and slot (SI lengths).

    Parameters
    ----------
    tilt_deg : float
        Orientation error of the peg, degrees.
    peg : Peg
        Peg diameter, slot clearance and chamfer (default: the paper's, Sec. 4.1, 5.2).
    setup : Insertion
        Lever arm and peg-slot friction (default :data:`tactstiff.params.INSERTION`).
    positioning_error : float
        Lateral translation error of the peg added to the tilt's tip error, m.
    """
    tilt = float(v.in_open_interval("tilt_deg", tilt_deg, -90.0, 90.0))
    pos = float(v.nonnegative("positioning_error", positioning_error))
    tip = abs(tip_lateral_error(tilt, setup.lever_arm)) + pos
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = max_entry_tilt(peg.diameter, peg.clearance)
    theta_w = wedging_tilt(peg.diameter, peg.clearance, setup.slot_friction)
    return InsertionCheck(
        tilt_deg=tilt, tip_error=tip, allowance=allowance, margin=allowance - tip,
        crosses_chamfer=bool(tip <= allowance), max_entry_tilt_deg=theta_m,
        enters=bool(abs(tilt) < theta_m), wedging_tilt_deg=theta_w,
        wedging_possible=bool(theta_w < abs(tilt) < theta_m),
    )  # fmt: skip


# --- error sources: integration points with the tactile and simulation modules --------------


@dataclass(frozen=True)
class Sourced:
    """A number and where it came from (``source`` is printed in the budget)."""

    value: float
    source: str


def _optional(module: str):
    """Import ``tactstiff.<module>`` if it exists and imports cleanly, else None."""
    try:
        return importlib.import_module(f"tactstiff.{module}")
    except Exception:  # a half-built sibling module must not break the budget
        return None


@dataclass(frozen=True)
class TouchError:
    """Error of the tilt sensed by touch, degrees (see :func:`touch_tilt_error`).

    Attributes
    ----------
    rms_deg : float
        RMS error.
    bound_deg : float
        Budget entry: the worst error measured by ``tactstiff.tactile``, or ``coverage x RMS``.
    samples_deg : numpy.ndarray or None
        Measured errors the Monte Carlo resamples; None: it draws normal errors of ``rms_deg``.
    source : str
    """

    rms_deg: float
    bound_deg: float
    samples_deg: np.ndarray | None
    source: str


@cache
def _tactile_touch_error():
    tactile = _optional("tactile")
    func = getattr(tactile, "orientation_error_from_touch", None)
    if func is None:
        return None
    try:
        return func()
    except Exception:  # the sibling module may be mid-edit
        return None


def touch_tilt_error(localisation_error_rms=None, *, setup: Insertion = INSERTION) -> TouchError:
    """Error of the tilt sensed by touch (Sec. 3.3), degrees.

    If ``localisation_error_rms`` is None and ``tactstiff.tactile`` provides
    ``orientation_error_from_touch()`` (the paper's thresholded centroid, both fingers, noisy
    frames), its measured RMS, worst error and samples are used (computed once per session).
    Otherwise the contact arc error ``sigma_s`` (``localisation_error_rms`` or
    ``setup.localisation_error_rms``, m) converts to a contact angle on the array's radius,
    ``sigma_s / r_sensor``, averaged over the two fingers' independent estimates
    (``/ sqrt(2)``), with the bound ``setup.coverage`` times that RMS.
    """
    if localisation_error_rms is None:
        measured = _tactile_touch_error()
        if measured is not None:
            samples = np.asarray(measured.errors_deg, dtype=float)
            samples = samples[np.isfinite(samples)]
            return TouchError(float(measured.rms_deg), float(measured.worst_deg), samples,
                              "measured: tactile.orientation_error_from_touch()")  # fmt: skip
        sigma_s, src = setup.localisation_error_rms, "assumed (Insertion.localisation_error_rms)"
    else:
        sigma_s = float(v.nonnegative("localisation_error_rms", localisation_error_rms))
        src = "given"
    rms = float(np.degrees(sigma_s / FINGERTIP.sensor_radius) / np.sqrt(2))
    return TouchError(rms, setup.coverage * rms, None,
                      f"{setup.coverage:g} x ({sigma_s * 1e3:.3g} mm / r_sensor / sqrt 2), {src}")


def tracking_tilt_error(scan_rate, *, setup: Insertion = INSERTION, data_dir=DATA_DIR) -> Sourced:
    """Bound on the tilt error from stale tactile data during the approach, degrees.

    Uses ``tactstiff.simulation.tracking_error_deg(scan_rate)`` when it exists; at 25 Hz, else
    the simulated Figure 6 (``data/fig6_grasp_tactile.csv``: the largest
    ``|calculated_deg - desired_deg|`` over the last half of the run, the controller's own
    tracking error, without the sensing error counted separately). Otherwise the
    sample-and-hold estimate: data are up to one frame ``1 / scan_rate`` plus the one-pole
    filter's time constant ``1 / (2 pi f_c)`` old (Sec. 5.2), so a peg rotating at
    ``setup.approach_rotation_rate_deg_s`` is off by ``rate * (1 / f_s + 1 / (2 pi f_c))``.
    """
    rate = float(v.positive("scan_rate", scan_rate))
    func = getattr(_optional("simulation"), "tracking_error_deg", None)
    if func is not None:
        return Sourced(float(func(rate)), f"tactstiff.simulation.tracking_error_deg({rate:g})")
    path = Path(data_dir) / "fig6_grasp_tactile.csv"
    if rate == TACTILE_ARRAY.scan_rate and path.exists():
        try:
            table = read_csv(path)
            err = np.abs(table["calculated_deg"] - table["desired_deg"])
            return Sourced(float(np.max(err[err.size // 2 :])), f"simulated ({path.name})")
        except (KeyError, ValueError, IndexError):
            pass
    latency = 1.0 / rate + 1.0 / (2 * np.pi * TACTILE_ARRAY.centroid_filter_cutoff)
    return Sourced(
        setup.approach_rotation_rate_deg_s * latency,
        f"{setup.approach_rotation_rate_deg_s:g} deg/s x {latency * 1e3:.1f} ms latency (assumed)",
    )


def settled_tilt(data_dir=DATA_DIR) -> Sourced:
    """The persistent no-tactile orientation error after grasping, degrees (Sec. 5.1).

    From the simulated Figure 5 (``data/fig5_grasp_no_tactile.csv``: the largest
    ``|actual_deg - calculated_deg|`` over the last half of the run) when that file exists,
    else the paper's observed 6.5 deg.
    """
    path = Path(data_dir) / "fig5_grasp_no_tactile.csv"
    if path.exists():
        try:
            table = read_csv(path)
            err = np.abs(table["actual_deg"] - table["calculated_deg"])
            return Sourced(float(np.max(err[err.size // 2 :])), f"simulated ({path.name})")
        except (KeyError, ValueError, IndexError):
            pass
    return Sourced(PAPER.settled_tilt_deg, "paper, Sec. 5.1 (observed)")


def friction_limited_tilt(mu=None, *, peg: Peg = PEG) -> Sourced:
    """Friction-cone limit on the handle's tilt (Sec. 2, eqs 1-2), degrees.

    With ``mu`` None, the friction coefficient is the one that makes the limit the paper's
    10 deg for the 2 cm handle and 15.7 mm tips (Sec. 5.1), from
    :func:`tactstiff.friction.friction_for_orientation`.
    """
    d, r_f = peg.handle_width, FINGERTIP.contact_radius
    if mu is None:
        mu, src = paper_finger_friction(peg=peg), "mu for the paper's 10 deg bound"
    else:
        src = "given mu"
    tilt = friction.limiting_orientation(mu, d, r_f)
    return Sourced(float(tilt), f"friction.limiting_orientation(mu={float(mu):.3f}), {src}")


def paper_finger_friction(*, peg: Peg = PEG) -> float:
    """Finger-handle friction that makes Figure 2's limit the paper's 10 deg (Sec. 5.1)."""
    return float(friction.friction_for_orientation(
        PAPER.predicted_max_tilt_deg, peg.handle_width, FINGERTIP.contact_radius))  # fmt: skip


# --- the budget -----------------------------------------------------------------------------


@dataclass(frozen=True)
class ErrorContributions:
    """The error sources of one case (tilts in degrees, ``positioning_error`` in m).

    ``random`` names the entries that are RMS values of random errors; the budget multiplies
    them by ``Insertion.coverage``. The rest are bounds.
    """

    initial_tilt_deg: float = 0.0
    localisation_tilt_deg: float = 0.0
    tracking_tilt_deg: float = 0.0
    positioning_error: float = 0.0
    sources: Mapping[str, str] = field(default_factory=dict)
    random: tuple[str, ...] = ()


CONTRIBUTIONS = {
    "initial_tilt_deg": "initial orientation uncertainty",
    "localisation_tilt_deg": "contact localisation (as tilt)",
    "tracking_tilt_deg": "tracking error during approach",
    "positioning_error": "finger positioning error",
}
"""Budget rows, in order: field of :class:`ErrorContributions` -> row label."""


def default_cases(*, mu=None, peg: Peg = PEG, setup: Insertion = INSERTION,
                  data_dir=DATA_DIR) -> dict[str, ErrorContributions]:  # fmt: skip
    """The paper's cases, every number computed by the package.

    * ``no tactile, friction limit``: the tilt can be anything up to the Sec. 2 limit and is
      not sensed (Sec. 5.1);
    * ``no tactile, settled``: the simulated (or the observed 6.5 deg) settled tilt;
    * ``tactile 25 Hz`` / ``tactile 200 Hz``: the tilt is sensed and compensated, leaving the
      touch error and the stale-data tracking error at the paper's and the improved scan rate.
    """
    pos = setup.positioning_error
    pos_src = "assumed (Insertion.positioning_error)"
    limit, settled = friction_limited_tilt(mu, peg=peg), settled_tilt(data_dir)
    touch = touch_tilt_error(setup=setup)
    cases = {
        "no tactile, friction limit": ErrorContributions(
            initial_tilt_deg=limit.value, positioning_error=pos,
            sources={"initial_tilt_deg": limit.source, "positioning_error": pos_src}),
        "no tactile, settled": ErrorContributions(
            initial_tilt_deg=settled.value, positioning_error=pos,
            sources={"initial_tilt_deg": settled.source, "positioning_error": pos_src}),
    }  # fmt: skip
    for rate in (TACTILE_ARRAY.scan_rate, TACTILE_ARRAY.improved_scan_rate):
        track = tracking_tilt_error(rate, setup=setup, data_dir=data_dir)
        cases[f"tactile {rate:g} Hz"] = ErrorContributions(
            localisation_tilt_deg=touch.bound_deg, tracking_tilt_deg=track.value,
            positioning_error=pos,
            sources={"initial_tilt_deg": "sensed and compensated (Sec. 3.3)",
                     "localisation_tilt_deg": touch.source, "tracking_tilt_deg": track.source,
                     "positioning_error": pos_src},
        )  # fmt: skip
    return cases


BUDGET_COLUMNS = ("case", "contribution", "tilt_deg", "tip_error_mm", "allowance_mm",
                  "margin_mm", "chamfer", "entry", "wedging", "source")  # fmt: skip
"""Columns of the budget table (lengths in mm, tilts in degrees)."""


def insertion_budget(cases: Mapping[str, ErrorContributions] | None = None, *, peg: Peg = PEG,
                     setup: Insertion = INSERTION, combine=("worst", "rss")) -> list[dict]:
    """Tolerance budget of the insertion: one row per error source and a total per case.

    Each tilt contribution moves the tip by ``L sin(tilt)`` (Sec. 5.2); the positioning error
    moves it directly. Random entries (``ErrorContributions.random``) enter at
    ``setup.coverage`` times their RMS. The total tilt is the sum of the tilt entries
    (``"worst"``) or their root-sum-square (``"rss"``); the total tip error adds the
    positioning error the same way. The total row is checked against the chamfer allowance,
    the entry limit ``theta_m`` and Whitney's wedging tilt (see the condition functions).

    Parameters
    ----------
    cases : mapping of str to ErrorContributions, optional
        Default :func:`default_cases`.
    peg, setup : Peg, Insertion
        Geometry and error parameters (SI).
    combine : {"worst", "rss"} or sequence of them
        How the contributions add; one total row per mode (default both: the worst-case
        stack-up and the root-sum-square).

    Returns
    -------
    list of dict
        Rows with the keys :data:`BUDGET_COLUMNS`; lengths in mm; the pass/fail columns are
        empty strings on the contribution rows.
    """
    modes = (combine,) if isinstance(combine, str) else tuple(combine)
    if not modes or any(m not in _ADD for m in modes):
        raise ValueError(f"combine must be 'worst', 'rss' or both (got {combine!r})")
    cases = default_cases(peg=peg, setup=setup) if cases is None else cases
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    rows = []
    for case, contrib in cases.items():
        tilts, tips = [], []
        for name, label in CONTRIBUTIONS.items():
            value = abs(float(v.as_real(name, getattr(contrib, name))))
            if name in contrib.random:
                value *= setup.coverage
                label = f"{label}, {setup.coverage:g} x RMS"
            if name == "positioning_error":
                tilt, tip = 0.0, value
            else:
                tilt, tip = value, abs(tip_lateral_error(value, setup.lever_arm))
                tilts.append(tilt)
            tips.append(tip)
            rows.append(dict(case=case, contribution=label, tilt_deg=tilt, tip_error_mm=tip * 1e3,
                             allowance_mm="", margin_mm="", chamfer="", entry="", wedging="",
                             source=contrib.sources.get(name, "")))  # fmt: skip
        for mode in modes:
            rows.append(_total_row(case, mode, tilts, tips[-1], allowance, peg, setup))
    return rows


_ADD = {"worst": lambda xs: float(np.sum(xs)), "rss": lambda xs: float(np.hypot.reduce(xs))}


def _total_row(case, mode, tilts, positioning, allowance, peg, setup) -> dict:
    total_tilt = _ADD[mode](tilts)
    check = check_insertion(total_tilt, peg=peg, setup=setup)
    total_tip = _ADD[mode]([check.tip_error, positioning])
    return dict(
        case=case, contribution=f"total ({mode})", tilt_deg=total_tilt,
        tip_error_mm=total_tip * 1e3, allowance_mm=allowance * 1e3,
        margin_mm=(allowance - total_tip) * 1e3,
        chamfer="passes" if total_tip <= allowance else "fails",
        entry="passes" if check.enters else "fails",
        wedging="possible" if check.wedging_possible else "no",
        source=f"theta_m = {check.max_entry_tilt_deg:.2f} deg, "
               f"wedging above {check.wedging_tilt_deg:.2f} deg",
    )  # fmt: skip


def budget_totals(rows, mode: str = "worst") -> dict[str, dict]:
    """The ``total (mode)`` row of each case of an :func:`insertion_budget` table, by case."""
    return {r["case"]: r for r in rows if r["contribution"] == f"total ({mode})"}


def budget_markdown(rows) -> str:
    """The budget as a Markdown table (lengths in mm, tilts in degrees)."""
    head = ["case", "contribution", "tilt (deg)", "tip error (mm)", "allowance (mm)",
            "margin (mm)", "chamfer", "entry", "wedging"]  # fmt: skip
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        total = r["contribution"].startswith("total")

        def num(x, fmt, bold=total):
            s = "" if x == "" else format(x, fmt)
            return f"**{s}**" if bold and s else s

        cells = [r["case"], r["contribution"], num(r["tilt_deg"], ".2f"),
                 num(r["tip_error_mm"], ".3f"), num(r["allowance_mm"], ".3f", False),
                 num(r["margin_mm"], "+.3f"), r["chamfer"], r["entry"], r["wedging"]]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def write_budget(rows=None, data_dir=DATA_DIR, *, peg: Peg = PEG, setup: Insertion = INSERTION):
    """Write ``insertion_budget.csv`` (+ ``.json`` parameters) and ``insertion_budget.md``.

    Returns the two paths.
    """
    rows = insertion_budget(peg=peg, setup=setup) if rows is None else rows
    columns = {k: [r[k] for r in rows] for k in BUDGET_COLUMNS}
    parameters = {"peg": _asdict(peg), "setup": _asdict(setup), "units": "mm, deg",
                  "conditions": "Sec. 5.2; Whitney (1982)"}  # fmt: skip
    csv = write_csv(Path(data_dir) / "insertion_budget.csv", columns, parameters=parameters)
    md = atomic_write_text(Path(data_dir) / "insertion_budget.md", budget_markdown(rows))
    return csv, md


def _asdict(obj) -> dict:
    return {k: getattr(obj, k) for k in obj.__dataclass_fields__}


def allowable_localisation_error(*, tracking_tilt_deg=0.0, peg: Peg = PEG,
                                 setup: Insertion = INSERTION) -> float:  # fmt: skip
    """Largest RMS contact-localisation error (m of arc) for which the tactile case passes.

    Inverts the budget: the tilt left for touch is ``asin((allowance - e_pos) / L)`` minus the
    tracking error, divided by ``setup.coverage``; times ``sqrt(2)`` (two fingers) and the
    array's radius.
    """
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    room = allowance - setup.positioning_error
    if room <= 0:
        return 0.0
    tilt = np.radians(tilt_for_tip_error(min(room, setup.lever_arm), setup.lever_arm))
    tilt -= np.radians(float(v.nonnegative("tracking_tilt_deg", tracking_tilt_deg)))
    return max(0.0, float(tilt / setup.coverage * np.sqrt(2) * FINGERTIP.sensor_radius))


# --- Monte Carlo ----------------------------------------------------------------------------


def wilson_interval(successes, trials, confidence=0.95):
    """Wilson score interval for a binomial proportion; returns ``(low, high)`` arrays."""
    k = v.nonnegative("successes", successes)
    n = v.positive("trials", trials)
    if np.any(k > n):
        raise ValueError("successes must not exceed trials")
    conf = float(v.in_open_interval("confidence", confidence, 0.0, 1.0))
    z = ndtri(0.5 + conf / 2)
    p = k / n
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z / (1 + z**2 / n) * np.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    return centre - half, centre + half


@dataclass(frozen=True)
class SuccessRate:
    """Monte Carlo success probability with its Wilson 95 % band (arrays over the sweep)."""

    probability: np.ndarray
    low: np.ndarray
    high: np.ndarray
    successes: np.ndarray
    trials: int


def array_half_range_deg() -> float:
    """Largest contact angle the 8-row array sees from its centre: ``(rows p / 2) / r_sensor``."""
    half_arc = TACTILE_ARRAY.rows * TACTILE_ARRAY.pitch / 2
    return float(np.degrees(half_arc / FINGERTIP.sensor_radius))


def success_rate(mu, *, d_over_rf=None, tactile=False, scan_rate=TACTILE_ARRAY.scan_rate,
                 trials=100_000, seed=0, peg: Peg = PEG, setup: Insertion = INSERTION,
                 touch_error_deg=None, tracking_error_deg=None,
                 require_no_wedging=False) -> SuccessRate:  # fmt: skip
    """Probability that a grasp ends in a successful insertion, by Monte Carlo (Sec. 5.2).

    The analytic chain, per sampled grasp: initial tilt uniform in ``+-xi_max(mu, d, r_f)``
    (eqs 1-2: every tilt inside the friction cones is an equilibrium, and nothing in the paper
    favours one); without tactile sensing it stays (Sec. 5.1); with it, the tilt is sensed and
    compensated unless it lies beyond the array (:func:`array_half_range_deg`), leaving a touch
    error resampled from the errors ``tactstiff.tactile`` measured (or normal with the RMS of
    :func:`touch_tilt_error` without them) plus a uniform stale-data error within
    ``+-`` :func:`tracking_tilt_error`. The tip error adds a uniform positioning error within
    ``+-setup.positioning_error``. Success: the tip crosses the chamfer and the tilt is below
    ``theta_m`` (and, if asked, below the wedging tilt). The analytic chain rather than the
    batched simulation: every step has a closed form, so 10^5 grasps per point take
    milliseconds and the result has no time-step error; the simulation supplies the tracking
    error that enters it.

    Parameters
    ----------
    mu : float or array_like
        Finger-handle friction coefficient(s), >= 0: one Monte Carlo point each.
    d_over_rf : float or array_like, optional
        Handle width over tip radius (default the paper's 20 / 15.7); the tip radius stays
        15.7 mm. Broadcast against ``mu``.
    tactile : bool
        Whether the tilt is sensed by touch.
    scan_rate : float
        Tactile update rate, Hz (25 Hz, or the 200 Hz of an improved sensor, Sec. 5.2).
    trials : int
        Grasps per point (10^5).
    seed : int
        Seed of :func:`numpy.random.default_rng`; points use independent streams.
    touch_error_deg, tracking_error_deg : float, optional
        Override the touch error (then normal with this RMS) and the tracking bound (defaults
        from the integration points).
    require_no_wedging : bool
        Count a grasp whose tilt could wedge as a failure.

    Returns
    -------
    SuccessRate
    """
    trials = int(v.positive("trials", trials))
    r_f = FINGERTIP.contact_radius
    ratio = peg.handle_width / r_f if d_over_rf is None else d_over_rf
    mu, ratio = np.broadcast_arrays(v.nonnegative("mu", mu),
                                    v.positive("d_over_rf", ratio, allow_inf=True))  # fmt: skip
    xi_max = np.radians(np.asarray(friction.limiting_orientation(mu, ratio * r_f, r_f)))
    if tactile:
        touch = touch_tilt_error(setup=setup)
        samples = None
        if touch_error_deg is None:
            sigma, samples = touch.rms_deg, touch.samples_deg
        else:
            sigma = touch_error_deg
        sigma = np.radians(float(v.nonnegative("touch_error_deg", sigma)))
        samples = None if samples is None or samples.size == 0 else np.radians(samples)
        track = (tracking_tilt_error(scan_rate, setup=setup).value
                 if tracking_error_deg is None else tracking_error_deg)  # fmt: skip
        track = np.radians(float(v.nonnegative("tracking_error_deg", track)))
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = np.radians(max_entry_tilt(peg.diameter, peg.clearance))
    theta_w = np.radians(wedging_tilt(peg.diameter, peg.clearance, setup.slot_friction))
    seeds = np.random.SeedSequence(seed).spawn(mu.size)
    successes = np.empty(mu.size, dtype=np.int64)
    for i, (s, limit) in enumerate(zip(seeds, xi_max.ravel(), strict=True)):
        rng = np.random.default_rng(s)
        tilt = rng.uniform(-limit, limit, trials)
        if tactile:
            seen = np.abs(tilt) <= np.radians(array_half_range_deg())
            sensed = (rng.normal(0.0, sigma, trials) if samples is None
                      else rng.choice(samples, trials))  # fmt: skip
            residual = sensed + rng.uniform(-track, track, trials)
            tilt = np.where(seen, residual, tilt)
        tip = setup.lever_arm * np.sin(tilt)
        tip = tip + rng.uniform(-setup.positioning_error, setup.positioning_error, trials)
        ok = (np.abs(tip) <= allowance) & (np.abs(tilt) < theta_m)
        if require_no_wedging:
            ok &= np.abs(tilt) <= theta_w
        successes[i] = np.count_nonzero(ok)
    successes = successes.reshape(mu.shape)
    low, high = wilson_interval(successes, trials)
    return SuccessRate(successes / trials, np.asarray(low), np.asarray(high), successes, trials)


def no_tactile_success_exact(mu, *, d_over_rf=None, peg: Peg = PEG,
                             setup: Insertion = INSERTION) -> np.ndarray:  # fmt: skip
    """Closed-form success probability without tactile sensing and without positioning error.

    With the tilt uniform in ``+-xi_max`` the tip crosses the chamfer when
    ``|theta| <= asin(A / L)``; the peg enters when ``|theta| < theta_m``; so
    ``P = min(1, min(asin(A / L), theta_m) / xi_max)``. Checks :func:`success_rate`.
    """
    r_f = FINGERTIP.contact_radius
    ratio = peg.handle_width / r_f if d_over_rf is None else d_over_rf
    xi_max = np.radians(np.asarray(friction.limiting_orientation(mu, np.multiply(ratio, r_f), r_f)))
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    tilt_ok = min(np.arcsin(min(allowance / setup.lever_arm, 1.0)),
                  np.radians(max_entry_tilt(peg.diameter, peg.clearance)))  # fmt: skip
    with np.errstate(divide="ignore"):
        return np.minimum(1.0, np.where(xi_max > 0, tilt_ok / xi_max, np.inf))


def without_positioning_error(setup: Insertion = INSERTION) -> Insertion:
    """``setup`` with the positioning error set to zero (for the closed-form checks)."""
    return replace(setup, positioning_error=0.0)
