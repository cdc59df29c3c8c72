"""The values of the Sec. 2-4 claims: the friction limit, the stiffness error and touch.

Sec. 2: the limiting tilt of eqs 1-2 (point contact, flat jaws, the typical and the
configured hand's tilt) and the friction giving Figure 2's bound; Sec. 3: the stiffness error
matrix E against the printed one and its closed forms; Sec. 3.3 and 4.2: the fingertip's
contact radius, the centroid bias against its closed form, the contact localisation and the
tilt error from touch. Each function returns the :class:`~tactstiff.claim_types.Value` of one
claim of :mod:`tactstiff.claims`.
"""

from __future__ import annotations

import numpy as np

from .claim_inputs import chamfer_arc_mm, chamfer_tilt_deg, paper_mu, touch_estimate
from .claim_types import Value
from .graph import compute
from .setup import current

# --- Sec. 2 ---------------------------------------------------------------------------------


def point_contact() -> Value:
    """Sec. 2: eqs 1-2 against atan(mu) for point contact, mu 0.25-3."""
    from . import friction

    mu = np.array([0.25, 0.5, 1.0, 2.0, 3.0])
    diff = np.abs(friction.limiting_orientation(mu, np.inf, 1.0) - np.degrees(np.arctan(mu)))
    return Value(float(diff.max()), f"atan(mu) to {diff.max():.0e} deg (mu 0.25–3)")


def flat_jaws() -> Value:
    """Sec. 2: the limiting tilt of flat jaws (d/r_f = 1e-4, mu = 3)."""
    from . import friction

    xi = float(friction.limiting_orientation(3.0, 1e-4, 1.0))
    return Value(xi, f"{xi:.4f} deg at d/r_f = 1e-4, mu = 3")


def typical_tilt() -> Value:
    """Sec. 2: the limiting tilt for r_f = d at the paper's typical mu."""
    from . import friction
    from .params import PAPER

    xi = float(friction.limiting_orientation(PAPER.typical_mu, 1.0, 1.0))
    return Value(xi, f"{xi:.2f} deg")


def hand_tilt() -> Value:
    """Sec. 2: Figure 2's marker against atan(mu d / (d + 2 r_f)) for the hand."""
    import math

    from .studies.friction import orientation_uncertainty

    r = orientation_uncertainty()
    d, r_f = current().peg.handle_width, current().fingertip.contact_radius
    closed = math.degrees(math.atan(r.hand_mu * d / (d + 2 * r_f)))
    return Value(
        abs(r.hand_deg - closed),
        f"marker {r.hand_deg:.4f} deg for mu = {r.hand_mu:.3f}, d = {d * 1e3:g} mm, "
        f"r_f = {r_f * 1e3:g} mm; atan(mu d / (d + 2 r_f)) = {closed:.4f} deg",
    )


def _bound(worst: float, tolerance: float) -> str:
    """A difference at rounding level as the bound it meets (the digits of a rounding error
    differ between processors, so the text states the bound, not them)."""
    return f"< {tolerance:.0e}" if worst < tolerance else f"= {worst:.1e}"


def opposed_3d_reduction() -> Value:
    """Sec. 2 in 3D: the opposed-finger limit about axes normal to the grasp axis against
    eqs 1-2, over a grid of friction and width-to-radius ratios."""
    import numpy as np

    from . import friction, grasp3d

    worst = 0.0
    for mu in (0.1, 0.4531603404, 1.0, 2.0):
        for ratio in (0.2, 1.0, 20 / 15.7, 5.0):
            paper = friction.limiting_orientation(mu, ratio, 1.0)
            for axis in ((0, 0, 1), (0, 1, 0), (0, np.sqrt(0.5), np.sqrt(0.5))):
                worst = max(
                    worst, abs(grasp3d.opposed_tilt_limit_deg(mu, ratio, 1.0, axis) - paper)
                )
    free = grasp3d.opposed_tilt_limit_deg(0.45, 20.0, 15.7, (1, 0, 0))
    return Value(
        worst,
        f"|3D − eqs 1-2| {_bound(worst, 1e-12)} deg over 48 cases; about the grasp axis: "
        f"{free} (free)",
    )


def grasp_matrix_planar_reduction() -> Value:
    """Sec. 3.1 in 3D: the 3D grasp matrix restricted to the plane and two fingers against
    the package's net-wrench map (eq 4's first rows)."""
    import numpy as np
    import sympy as sp

    from . import grasp, grasp3d

    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(20):
        p = rng.normal(scale=0.02, size=(2, 2))
        normals = np.column_stack([rng.normal(size=(2, 2)), np.zeros(2)])
        points = np.column_stack([p, np.zeros(2)])
        G = grasp3d.grasp_matrix(points, normals)
        n, t1, t2 = grasp3d.contact_frames(normals)
        to_contact = np.zeros((6, 6))
        for i in range(2):
            to_contact[3 * i : 3 * i + 3, 3 * i : 3 * i + 3] = np.column_stack(
                [n[i], t1[i], t2[i]]
            ).T
        planar = grasp.net_wrench_map(sp.Matrix(p[0]), sp.Matrix(p[1]), sp.Matrix([0.0, 0.0]))
        diff = (G @ to_contact)[np.ix_([0, 1, 5], [0, 1, 3, 4])] - np.array(planar, dtype=float)
        worst = max(worst, float(np.abs(diff).max()))
    return Value(worst, f"|G − A| {_bound(worst, 1e-15)} over 20 random two-finger grasps")


def stiffness_error_3d_reduction() -> Value:
    """Sec. 3.2 in 3D: the 7 x 7 E of two fingers restricted to the plane against the
    package's 4 x 4 E (rigid convention) over tilts and geometries."""
    import numpy as np

    from . import grasp, grasp3d, stiffness

    worst = 0.0
    keep = [0, 1, 5, 6]
    for tilt in (-10.0, -5.0, 2.0, 5.0, 10.0):
        for r_f, d in ((0.015, 0.02), (0.0157, 0.02), (0.005, 0.04)):
            act, calc = grasp.grasp_geometry(tilt, r_f, d), grasp.grasp_geometry(0.0, r_f, d)
            pa = np.column_stack([np.array([act.p1, act.p2]), np.zeros(2)])
            pc = np.column_stack([np.array([calc.p1, calc.p2]), np.zeros(2)])
            E7 = grasp3d.stiffness_error_3d(pa, pc, squeeze=True)
            planar = stiffness.stiffness_error(tilt, r_f, d)
            worst = max(worst, float(np.abs(E7[np.ix_(keep, keep)] - planar).max()))
            (qa, ha), (qc, hc) = _paper_pair(tilt, r_f, d), _paper_pair(0.0, r_f, d)
            E7 = grasp3d.stiffness_error_3d(qa, qc, internal=(ha, hc))
            clockwise = np.diag([1.0, 1.0, -1.0, 1.0])
            paper = stiffness.stiffness_error(tilt, r_f, d, convention="paper")
            E = clockwise @ E7[np.ix_(keep, keep)] @ clockwise
            worst = max(worst, float(np.abs(E - paper).max()))
    return Value(
        worst, f"|E_3D − E| {_bound(worst, 1e-12)} over 15 tilted grasps, both conventions"
    )


def _paper_pair(tilt_deg: float, r_f: float, d: float):
    """The paper convention's contacts in 3D (finger 1 on the right, the pair moved by finger
    1's contact error r_f (e_x - n)) and its squeeze row (finger 1 along its face normal)."""
    import numpy as np

    t = np.radians(tilt_deg)
    n = np.array([np.cos(t), -np.sin(t)])
    shift = r_f * (np.array([1.0, 0.0]) - n)
    a1, a2 = np.array([d / 2, 0.0]) + shift, np.array([-d / 2, 0.0]) + shift
    return np.array([[*a1, 0.0], [*a2, 0.0]]), np.array([[-n[0], -n[1], 0, 0, 0, 0]])


def mu_for_bound() -> Value:
    """Sec. 5.1: eqs 1-2 at the friction giving Figure 2's bound."""
    from . import friction

    mu = paper_mu()
    d, r_f = current().peg.handle_width, current().fingertip.contact_radius
    back = float(friction.limiting_orientation(mu, d, r_f))
    return Value(back, f"mu = {mu:.3f}; eqs 1-2 at that mu give {back:.6f} deg")


def settled_within_bound() -> Value:
    """Sec. 5.1: the friction the settled 6.5 deg tilt needs."""
    from . import friction
    from .params import PAPER

    need = float(
        friction.friction_for_orientation(
            PAPER.settled_tilt_deg, current().peg.handle_width, current().fingertip.contact_radius
        )
    )
    return Value(need, f"6.5 deg needs mu ≥ {need:.3f}, below the bound's {paper_mu():.3f}")


def initial_outside_cone() -> Value:
    """Sec. 5.1: the friction the 14 deg first-touch tilt needs."""
    from . import friction
    from .params import PAPER

    need = float(
        friction.friction_for_orientation(
            PAPER.initial_tilt_deg, current().peg.handle_width, current().fingertip.contact_radius
        )
    )
    return Value(need, f"14 deg needs mu ≥ {need:.3f}, above the bound's {paper_mu():.3f}")


# --- Sec. 3 ---------------------------------------------------------------------------------


def _E(convention: str) -> np.ndarray:
    from . import stiffness
    from .params import STIFFNESS_EXAMPLE as EX

    E = stiffness.stiffness_error(EX.tilt_deg, EX.tip_radius, EX.width, convention=convention)
    return stiffness.in_length_unit(E, 0.01)  # the paper prints cm


def E_paper() -> Value:
    """Sec. 3.2: E in the paper's convention against the printed matrix."""
    from .params import STIFFNESS_EXAMPLE as EX

    E = _E("paper")
    diff = float(np.abs(E - EX.printed_E).max())
    same = int((np.round(E, 3) == EX.printed_E).sum())
    return Value(diff, f"{same}/16 entries equal at 3 dp (max diff {diff:.1e})")


def E_rigid() -> Value:
    """Sec. 3.2: E of the rigid tilted grasp against the printed matrix."""
    from .params import STIFFNESS_EXAMPLE as EX

    E = _E("rigid")
    diff = float(np.abs(E - EX.printed_E).max())
    same = int((np.round(E, 3) == EX.printed_E).sum())
    return Value(
        diff,
        f"{same}/16 entries agree; largest difference {diff:.3f} "
        f"(E[tau,f_z] = {E[2, 3]:.3f} cm vs printed 0)",
    )


def E_rigid_closed_form() -> Value:
    """Sec. 3.2: the rigid E[tau,theta] and E[tau,f_z] against their closed forms."""
    from .params import STIFFNESS_EXAMPLE as EX

    E = _E("rigid")
    xi, r, d = np.radians(EX.tilt_deg), EX.tip_radius, EX.width
    closed = (d + 2 * r * np.sin(xi) ** 2) / (d * np.cos(xi))
    diff = max(abs(E[2, 2] - closed), abs(E[2, 3] - (-2 * r * np.sin(xi) / 0.01)))
    return Value(float(diff), f"E[tau,theta] = {E[2, 2]:.3f}, E[tau,f_z] = {E[2, 3]:.3f} cm")


def top_rows() -> Value:
    """Sec. 3.2: the top rows of E, parallel against rotating-tip (serial) finger."""
    from . import stiffness
    from .params import STIFFNESS_EXAMPLE as EX

    Ep = stiffness.stiffness_error(EX.tilt_deg, EX.tip_radius, EX.width, finger="parallel")
    Es = stiffness.stiffness_error(EX.tilt_deg, EX.tip_radius, EX.width, finger="serial")
    parallel = float(np.abs(Ep[:2] - np.eye(4)[:2]).max())
    serial = float(np.abs(Es[:2] - np.eye(4)[:2]).max())
    ok = parallel < 1e-12 and serial > 1e-3
    return Value(
        ok, f"parallel: identity to {parallel:.0e}; serial 2R: E[f_x,f_z] = {Es[0, 3]:.3f}"
    )


# --- Sec. 4.2 -------------------------------------------------------------------------------


def _tactile_bias():
    return compute("sec42_tactile_bias")


def _schemes():
    return compute("sec42_tactile_schemes")


def contact_radius() -> Value:
    """Sec. 4.2: the fingertip's contact radius, mm."""
    tip = current().fingertip
    r = tip.contact_radius * 1e3
    return Value(r, f"{r:.1f} mm; the array at R_s = {tip.sensor_radius * 1e3:.1f} mm")


BIAS_FLOOR_UM = 0.05
"""Absolute floor of the centroid-bias model checks, um: 1/1000 of the arc localisation
error of a good array (about 0.05 mm), where a relative test degenerates (a fine pitch under
a thick cover leaves a bias amplitude of nanometres)."""


def centroid_bias(index: int, relative: float) -> Value:
    """Sec. 4.2: case ``index`` of the centroid bias against its closed form."""
    res = _tactile_bias()
    case = res.cases[index]
    sel = np.asarray(res.columns()["case"]) == case
    model = np.asarray(res.columns()["model_bias_um"])[sel]
    closed = np.asarray(res.columns()["closed_form_um"])[sel]
    amplitude = float(np.abs(closed).max())
    worst = float(np.abs(model - closed).max())
    rel = worst / amplitude
    ok = rel < relative or worst < BIAS_FLOOR_UM
    return Value(
        ok,
        f"{case}: amplitude {amplitude:.4g} um; model within {worst:.3g} um, {100 * rel:.1f} % "
        f"of it (z = {res.cover_thickness_mm:g} mm, p = {res.pitch_mm:g} mm)",
    )


def localisation_rms() -> Value:
    """Sec. 4.2: the thresholded centroid's RMS arc error with read-out noise."""
    table = _schemes().columns()
    row = next(
        i
        for i, (s, n) in enumerate(zip(table["scheme"], table["noise"], strict=True))
        if s == "thresholded_centroid" and n
    )
    rms = float(table["rms_arc_mm"][row])
    allow = chamfer_arc_mm()
    return Value(
        rms, f"RMS {rms:.3f} mm arc (the chamfer's {chamfer_tilt_deg():.2f} deg is {allow:.3f} mm)"
    )


def touch_tilt() -> Value:
    """Sec. 3.3, 4.2: the upper 95 % bound of the 3-sigma tilt error from touch."""
    from .tactile.analysis import touch_error_bound

    t = touch_estimate()
    bound = touch_error_bound(t.errors_deg)
    low, high = bound.ci_deg
    return Value(
        float(high),
        f"RMS {t.rms_deg:.3g} deg; {bound.percentile:g}th percentile {bound.value_deg:.3g} deg "
        f"[{low:.3g}, {high:.3g}] over {bound.n} grasps",
    )


def tilt_range() -> float:
    """Sec. 3.3: the half range of tilts the touch estimate covers (the friction bound), deg."""
    from .tactile.analysis import TILT_HALF_RANGE_DEG

    return TILT_HALF_RANGE_DEG
