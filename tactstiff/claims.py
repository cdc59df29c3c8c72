"""The registry of the paper's statements and the toolkit's headline numbers.

Each :class:`Claim` holds what the paper says (section, statement, value), a function that
computes tactstiff's reproduction, the criterion the reproduction is judged by (a tolerance
from the paper, a closed form or an independent computation) and, where tactstiff is known
to depart from the paper, the recorded cause. :func:`evaluate` computes every claim;
:func:`markdown` renders the table that the README, the overview notebook and the report
show, and ``tests/test_claims.py`` asserts each claim's verdict: an agreeing claim must keep
agreeing, and a recorded departure must keep departing (so a regression and an unnoticed fix
both fail loudly).

Computing every claim runs the Sec. 5 simulations once (cached by the domain modules).

This module holds the registry (:data:`CLAIMS`, :func:`registry`, :func:`claim`),
:func:`evaluate` and the tables (:func:`markdown`, :func:`summary`, :func:`text_table`). The
criteria and the types are in :mod:`tactstiff.claim_types` (re-exported here), the inputs
several claims share in :mod:`tactstiff.claim_inputs`, and the functions computing each
claim's value by paper section in :mod:`tactstiff.claim_values_analysis` (Sec. 2-4),
:mod:`tactstiff.claim_values_simulation` (Sec. 5.1-5.2) and
:mod:`tactstiff.claim_values_insertion` (Sec. 5.2's insertion, Sec. 6).
"""

from __future__ import annotations

from collections.abc import Iterable

from .claim_inputs import chamfer_arc_mm, chamfer_tilt_deg, over_box, paper_mu
from .claim_types import (
    KINDS,
    NOT_JUDGED,
    Claim,
    Criterion,
    Evaluation,
    Value,
    above,
    below,
    between,
    holds,
    is_paper,
    within,
)
from .claim_values_analysis import (
    BIAS_FLOOR_UM,
    E_paper,
    E_rigid,
    E_rigid_closed_form,
    centroid_bias,
    contact_radius,
    flat_jaws,
    grasp_matrix_planar_reduction,
    hand_tilt,
    initial_outside_cone,
    localisation_rms,
    mu_for_bound,
    opposed_3d_reduction,
    point_contact,
    settled_within_bound,
    stiffness_error_3d_reduction,
    tilt_range,
    top_rows,
    touch_tilt,
    typical_tilt,
)
from .claim_values_insertion import (
    chamfer_fails,
    insertion_tip_error,
    no_tactile_fails,
    no_tactile_rate,
    paper_array,
    smallest_array,
    smallest_over_knobs,
    tactile_succeeds,
)
from .claim_values_simulation import (
    error_persists,
    filtered_lowest,
    friction_margin,
    initial_tilt,
    interpolated_faster,
    jitter_faster,
    model_rate_free,
    offset_closed_form,
    rate_order,
    settled_near_paper,
    tactile_upright,
    usable_order,
)
from .params import MM
from .setup import PAPER_SETUP, Setup, current, per_setup

__all__ = [
    "BIAS_FLOOR_UM",
    "CLAIMS",
    "KINDS",
    "NOT_JUDGED",
    "Claim",
    "Criterion",
    "Evaluation",
    "Value",
    "above",
    "below",
    "between",
    "claim",
    "evaluate",
    "evaluate_all",
    "holds",
    "markdown",
    "registry",
    "summary",
    "text_table",
    "within",
]


def _registry(setup: Setup) -> tuple[Claim, ...]:
    """Every claim, in paper order, its statements worded for ``setup``."""
    rate = setup.tactile_array.scan_rate
    target = setup.insertion.success_target
    array = setup.tactile_array
    array_text = f"{array.rows} x {array.cols} / {array.pitch / MM:g} mm array read at {rate:g} Hz"
    peg, task_setup = setup.peg, setup.insertion
    task = f"{peg.chamfer / MM:g} mm chamfer, {task_setup.lever_arm / MM:.4g} mm lever arm"
    return (
        Claim(
            id="sec2-point-contact",
            section="2",
            quantity="limiting tilt, point contact (r_f << d)",
            paper="atan(mu)",
            criterion=below(1e-9, "deg", "largest |xi_max − atan(mu)|"),
            compute=point_contact,
            how="`friction.limiting_orientation(mu, inf, r_f)`",
            kind="model",
        ),
        Claim(
            id="sec2-flat-jaws",
            section="2",
            quantity="limiting tilt, flat jaws (r_f >> d)",
            paper="0",
            criterion=below(0.01, "deg"),
            compute=flat_jaws,
            how="closed-form limit of eqs 1-2",
            kind="model",
        ),
        Claim(
            id="sec2-typical-tilt",
            section="2",
            quantity="limiting tilt, r_f = d, mu = 1",
            paper="15–20 deg",
            criterion=between(15.0, 20.0, "deg"),
            compute=typical_tilt,
            how="`atan(mu d / (d + 2 r_f))`",
        ),
        Claim(
            id="sec2-hand-tilt",
            section="2, 5.1",
            quantity="Figure 2's marker: the configured hand's limiting tilt",
            paper="10 deg for the 20 mm handle and 15.7 mm tips",
            criterion=below(1e-9, "deg", "|marker − atan(mu d / (d + 2 r_f))|"),
            compute=hand_tilt,
            how="`studies.friction.orientation_uncertainty().hand_deg`",
            kind="model",
        ),
        Claim(
            id="sec2-3d-opposed-reduction",
            section="2 (beyond)",
            quantity="N fingers in 3D: two opposed tips tilted about an axis normal to the grasp "
            "axis",
            paper="eqs 1-2 (the planar case)",
            criterion=below(1e-12, "deg", "largest |3D limit − eqs 1-2|"),
            compute=opposed_3d_reduction,
            how="`grasp3d.opposed_tilt_limit_deg(mu, d, r_f, axis)`",
            kind="model",
        ),
        Claim(
            id="sec3.1-3d-grasp-matrix-reduction",
            section="3.1 (beyond)",
            quantity="the 3D grasp matrix restricted to the plane and two fingers",
            paper="the planar net-wrench map of eq 4",
            criterion=below(1e-15, "", "largest |G − A| (N, N m)"),
            compute=grasp_matrix_planar_reduction,
            how="`grasp3d.grasp_matrix(points, normals)`",
            kind="model",
        ),
        Claim(
            id="sec3.2-3d-E-reduction",
            section="3.2 (beyond)",
            quantity="the 3D stiffness error of two fingers, E = M_act M_calc^+ with the grasp "
            "force, restricted to the plane",
            paper="the 4x4 E of eq 11 (both conventions; the printed matrix)",
            criterion=below(1e-12, "", "largest |E_3D − E|"),
            compute=stiffness_error_3d_reduction,
            how="`grasp3d.stiffness_error_3d(points_act, points_calc, squeeze=True)`",
            kind="model",
        ),
        Claim(
            id="sec5.1-friction-for-bound",
            section="5.1",
            quantity="friction giving Figure 2's 10 deg bound (20 mm handle, 15.7 mm tips)",
            paper="10 deg (mu not stated)",
            criterion=within(10.0, 1e-9, "deg"),
            compute=mu_for_bound,
            how="`friction.friction_for_orientation(10, 20, 15.7)`",
        ),
        Claim(
            id="sec5.1-settled-within-bound",
            section="5.1",
            quantity="observed 6.5 deg lies inside the 10 deg bound",
            paper="6.5 deg < 10 deg",
            criterion=below(paper_mu, "", "mu needed", "the bound's mu"),
            compute=settled_within_bound,
            how="`friction.friction_for_orientation(6.5, 20, 15.7)`",
        ),
        Claim(
            id="sec5.1-initial-outside-cone",
            section="5.1",
            quantity="the 14 deg first-touch tilt lies outside the cone, so it slides back",
            paper="14 deg, slides back",
            criterion=above(paper_mu, "", "mu needed", "the bound's mu"),
            compute=initial_outside_cone,
            how="`friction.friction_for_orientation(14, 20, 15.7)`",
        ),
        Claim(
            id="sec3.2-E-paper-convention",
            section="3.2",
            quantity="E for r_f = 1.5 cm, d = 2 cm, tilt 5 deg, the paper's convention",
            paper="printed 4x4 (cm, 3 dp)",
            criterion=below(5e-4, "cm", "max |E − printed|"),
            compute=E_paper,
            how="`stiffness.stiffness_error(5, 0.015, 0.02, convention='paper')`",
        ),
        Claim(
            id="sec3.2-E-rigid",
            section="3.2",
            quantity="same E, rigid-object geometry",
            paper="printed 4x4 (cm, 3 dp)",
            criterion=below(5e-4, "cm", "max |E − printed|"),
            compute=E_rigid,
            how="`stiffness.stiffness_error(5, 0.015, 0.02)`",
            departure="the printed matrix is not the rigid tilted grasp: it moves the assumed "
            "contact pair rigidly by finger 1's contact-location error r_f (e_x - n), so the pair "
            "stays level. That shift adds entries the rigid E has as 0 (E[tau,x] 0.131 cm and "
            "E[tau,y] -0.006 cm, the shifted pair's moment arms; E[f_z,y] 0.044 /cm), and the pair "
            "not rotating leaves out the tilted contact line's terms (E[tau,theta] 1, rigid 1.015; "
            "E[tau,f_z] 0, rigid -2 r_f sin xi = -0.261 cm; E[f_z,theta] -0.044, rigid +0.064; "
            "E[f_z,f_z] cos xi = 0.996, rigid 0.992). The paper convention reproduces every "
            "printed entry (the claim above; notebook 02 entry by entry)",
        ),
        Claim(
            id="sec3.2-E-rigid-closed-form",
            section="3.2",
            quantity="rigid E[tau,theta], E[tau,f_z] against their closed forms",
            paper="not printed",
            criterion=below(1e-9, "", "largest difference"),
            compute=E_rigid_closed_form,
            how="(d + 2 r_f sin² xi)/(d cos xi), −2 r_f sin xi",
            kind="model",
        ),
        Claim(
            id="sec3.2-top-rows",
            section="3.2",
            quantity="top rows of E, parallel vs rotating-tip finger",
            paper="identity; non-zero if the tips rotate",
            criterion=holds("parallel exactly identity, serial not"),
            compute=top_rows,
            how="`stiffness_error(..., finger='serial')` (assumed 70 + 70 mm links)",
            kind="model",
        ),
        Claim(
            id="sec4.2-contact-radius",
            section="4.2",
            quantity="fingertip contact radius 12.7 + 0.6 + 2.4 mm",
            paper="15.7 mm (1.5 cm in Sec. 3.2)",
            criterion=within(15.7, 1e-9, "mm"),
            compute=contact_radius,
            how="`params.FINGERTIP`",
        ),
        Claim(
            id="sec4.2-centroid-bias-point",
            section="4.2",
            quantity="plain-centroid periodic bias, point sampling of a line load (the configured "
            "cover "
            "z and pitch p)",
            paper="-(4π z²/p) e^(-2π z/p) sin(2π x0/p)",
            criterion=holds(
                "max |model − closed form| / amplitude < 0.02, or below "
                f"{BIAS_FLOOR_UM:g} um where the amplitude is too small for a relative test"
            ),
            compute=lambda: centroid_bias(0, 0.02),
            how="`tactile.centroid_bias_closed_form(x0, 0, point_sampling=True)`, 201-row array",
            kind="model",
        ),
        Claim(
            id="sec4.2-centroid-bias-elements",
            section="4.2",
            quantity="same bias with elements integrating over the pitch",
            paper="not stated",
            criterion=holds(
                "max |model − closed form| / amplitude < 0.05, or below "
                f"{BIAS_FLOOR_UM:g} um where the amplitude is too small for a relative test"
            ),
            compute=lambda: centroid_bias(1, 0.05),
            how="`tactile.centroid_bias_closed_form(x0, 0)`",
            kind="model",
        ),
        Claim(
            id="sec4.2-localisation",
            section="4.2",
            quantity="contact localisation, thresholded centroid, "
            f"{setup.tactile_model.nominal_force:g} N, "
            "with read-out noise",
            paper="not stated",
            criterion=below(chamfer_arc_mm, "mm", "RMS arc error", "the chamfer's tilt as arc"),
            compute=localisation_rms,
            how="`studies.tactile.tactile_schemes()` (assumed noise)",
            kind="task",
        ),
        Claim(
            id="sec3.3-tilt-from-touch",
            section="3.3, 4.2",
            quantity="tilt error from touch, both fingers, |xi| within the hand's friction bound "
            f"({tilt_range():.3g} deg)",
            paper="'can effectively determine the initial orientation'",
            criterion=below(
                chamfer_tilt_deg,
                "deg",
                "upper 95 % bound of the 3-sigma (99.73 %) tilt error",
                "the chamfer's tilt allowance",
            ),
            compute=touch_tilt,
            how="`tactile.orientation_error_from_touch()`, `python -m tactstiff touch-error`",
            kind="task",
        ),
        Claim(
            id="sec5.1-initial-tilt",
            section="5.1",
            quantity="tilt when the grasp closes, simulated",
            paper="14 deg",
            criterion=within(14.0, 1.0, "deg"),
            compute=initial_tilt,
            how="`simulation.paper_runs()` (base offset set from the rigid tipping geometry)",
        ),
        Claim(
            id="sec5.1-settled-tilt",
            section="5.1",
            quantity="tilt at the end of the squeeze, before the lift, simulated",
            paper="about 6.5 deg",
            criterion=holds(
                "the paper's 6.5 deg lies inside the model's 5-95 % range over the plausible box "
                "of the assumed parameters, and the nominal within 1 deg of it"
            ),
            compute=settled_near_paper,
            how="`studies.simulation.grasp_no_tactile()`; `python -m tactstiff sensitivity`",
            box=over_box("prelift_near_6_5", "within 1 deg of 6.5", "prelift_tilt_deg"),
        ),
        Claim(
            id="sec5.1-fig5-error-persists",
            section="5.1, Fig. 5",
            quantity="no touch: the kinematic error persists to the end, also at 4x stiffness",
            paper="persists",
            criterion=above(0.7, "", "error over the final hold / error after the lift"),
            compute=error_persists,
            how="`studies.simulation.grasp_no_tactile()`",
            box=over_box("error_persists", "more than 1 deg persists", "persisting_error_deg"),
        ),
        Claim(
            id="sec5.1-fig5-calculated-offset",
            section="5.1, Fig. 5",
            quantity="no touch: the calculated orientation's offset from desired, against its "
            "closed form "
            "(the squeeze couple 2 r_f f_z sin e of E[tau,f_z] over k_theta)",
            paper="not stated (the printed E sets E[tau,f_z] to 0)",
            criterion=below(0.1, "", "largest |simulated / closed form − 1| at 1x and 4x"),
            compute=offset_closed_form,
            how="`simulation.calculated_offset_deg`",
            kind="model",
        ),
        Claim(
            id="sec5.1-fig5-inside-cone",
            section="5.1",
            quantity="the carried peg stays inside the weight-narrowed friction cones (rotation "
            "±1.5 deg)",
            paper="the grasp holds the peg by friction",
            criterion=above(0.0, "", "smallest friction margin"),
            compute=friction_margin,
            how="`simulation.friction_margin`",
            kind="task",
        ),
        Claim(
            id="sec5.1-fig6-upright",
            section="5.1, Fig. 6",
            quantity="touch: the controller rolls the peg upright",
            paper="near desired",
            criterion=below(0.5, "deg", "largest |end of the 95 % interval|"),
            compute=tactile_upright,
            how="`studies.simulation.grasp_tactile()` (filtered 25 Hz centroid, 32 seeds)",
            box=over_box("fig6_upright", "|residual| < 0.5 deg", "fig6_residual_deg"),
            kind="task",
        ),
        Claim(
            id="sec5.2-rate-order-25hz",
            section="5.2",
            quantity="stiffness limit at 25 Hz: (a) filtered < (b) interpolated < (c) model",
            paper="(a) < (b) < (c)",
            criterion=holds("the brackets are strictly ordered"),
            compute=lambda: rate_order(25.0),
            how="`simulation.stability.paper_stiffness_limits()` (noise-free spectral radius per "
            "frame)",
            departure="(a) is far below (b) as the paper says, but (b) reaches (c): at 25 Hz both "
            "sit at the servo's damping ceiling 2 (b_theta + b_drive d^2 / 2) / T = 2 (0.005 + "
            "0.0001) / 0.002 = 5.10 N m/rad (tactstiff.contact), set by the assumed servo design "
            "b_theta = d^2 m_f / (2 T), not by touch; at 50 Hz (b) 5.17-5.39 even lies one "
            "bracket above (c) 4.96-5.17",
            box=over_box("order_25", "(a) < (b) < (c) by more than a bracket"),
        ),
        Claim(
            id="sec5.2-usable-order-25hz",
            section="5.2",
            quantity="usable stiffness for the task at 25 Hz: (a) < (b) < (c)",
            paper="(a) < (b) < (c)",
            criterion=holds("the usable brackets are ordered, every scheme usable at some gain"),
            compute=lambda: usable_order(25.0),
            how="`simulation.usable.paper_usable_stiffness()` (32 noisy full lift-rotate-hold "
            "trials "
            "per gain)",
            departure="(a) < (b) holds, far apart as the paper says, but (c) is usable at no "
            "gain: it reads one frame, scanned before the squeeze slides the peg from 14 to 7 deg, "
            "so its estimate is off by the slide at every gain (it cannot detect slips); the "
            "noise-free ceiling, 4.96-5.17 for (b) and (c), is 2 to 30 times the usable stiffness",
        ),
        Claim(
            id="sec5.2-rate-order-100hz",
            section="5.2",
            quantity="same at 100 Hz",
            paper="(a) < (b) < (c)",
            criterion=holds("the brackets are strictly ordered"),
            compute=lambda: rate_order(100.0),
            how="`simulation.stability.paper_stiffness_limits()`",
            box=over_box("order_200", "at 200 Hz (the study's faster rate), (a) < (b) < (c)"),
        ),
        Claim(
            id="sec5.2-model-rate-free",
            section="5.2",
            quantity="the model scheme (c) does not depend on the tactile rate",
            paper="(c) uses no tactile data after the first contact",
            criterion=holds("the brackets at every rate overlap"),
            compute=model_rate_free,
            how="`simulation.stability.paper_stiffness_limits()`",
            box=over_box("c_rate_free", "(c) the same at 25 and 200 Hz", "kmax_c_25"),
        ),
        Claim(
            id="sec5.2-faster-sensor-stiffer",
            section="5.2",
            quantity="the improved 200 Hz sensor allows a stiffer interpolated scheme (b) than 25 "
            "Hz",
            paper="'should attain 200 Hz' to raise the stiffness",
            criterion=above(1.0, "", "upper bracket at 200 Hz / lower bracket at 25 Hz"),
            compute=interpolated_faster,
            how="`simulation.stability.stick_spring_sensitivity()`",
            departure="the 200 Hz limit is set by the assumed tip-handle stick spring k_t, not by "
            "the frame latency: k_t 5e3 / 1e4 / 2e4 / 4e4 N/m gives 0.89 / 1.41 / 2.15 / 3.13 "
            "N m/rad (the unstable mode 23 / 29 / 36 / 42 Hz), while one more frame of latency "
            "raises it (1 frame 2.15-2.24, 2 frames 2.43-2.54); at the cover's derived "
            "G A_eff / h = 1.7e4 N/m (tactstiff.contact) it is 1.97-2.06, below 25 Hz's 4.96 "
            "either way",
            box=over_box("b_faster_stiffer", "(b) stiffer at 200 Hz than at 25 Hz", "kmax_b_200"),
        ),
        Claim(
            id="sec5.2-faster-sensor-precise",
            section="5.2",
            quantity="the improved 200 Hz sensor reduces the noise-driven jitter of scheme (a)",
            paper="not stated (beyond the paper)",
            criterion=holds("the 95 % intervals at 25 and 200 Hz are disjoint, 200 Hz lower"),
            compute=jitter_faster,
            how="`simulation.stability.paper_jitter()`",
        ),
        Claim(
            id="sec5.2-filtered-lowest",
            section="5.2",
            quantity="the filtered centroid limits the stiffness most",
            paper="could not be increased to the level possible without tactile feedback",
            criterion=below(0.25, "", "largest (a) upper / (c) lower bracket over the rates"),
            compute=filtered_lowest,
            how="`simulation.stability.paper_stiffness_limits()`",
            box=over_box(
                "a_limits_most", "(a) below a quarter of (c) at 25 and 200 Hz", "kmax_a_25"
            ),
        ),
        Claim(
            id="sec5.2-tip-error",
            section="5.2",
            quantity="tip error at 6 deg tilt",
            paper="4.7 mm",
            criterion=within(4.7, 0.05, "mm"),
            compute=insertion_tip_error,
            how="`insertion.tip_lateral_error(6, L)`; L inferred from this statement",
        ),
        Claim(
            id="sec5.2-chamfer-exceeded",
            section="5.2",
            quantity="4.7 mm vs the 0.5 mm chamfer",
            paper="'far exceeds'",
            criterion=holds("the 6 deg tip error does not cross the chamfer"),
            compute=chamfer_fails,
            how="`insertion.check_insertion(6)`",
        ),
        Claim(
            id="sec5.2-no-tactile-fails",
            section="5.1-5.2",
            quantity="no tactile: friction-limited and simulated settled tilt",
            paper="insertion needs compensation",
            criterion=holds("both fail the chamfer"),
            compute=no_tactile_fails,
            how="`studies.insertion.insertion_budget()`",
            kind="task",
        ),
        Claim(
            id="sec5.2-tactile-succeeds",
            section="5.2, Fig. 7",
            quantity=f"tactile at {rate:g} Hz brings the peg in ({task})",
            paper="succeeded (at 25 Hz)",
            criterion=above(target, "", "lower 95 % bound of P(inserted)"),
            compute=tactile_succeeds,
            how="`budget.success_rate(mu, tactile=True)`, 10^5 grasps",
            departure="the tip crosses the chamfer in 99.9 % of grasps, but the touch error "
            "(3 sigma 0.47 deg) often leaves the peg tilted above Whitney's wedging tilt "
            "(0.23 deg at mu = 0.2), where two-point contact is shallow enough to wedge: about a "
            "quarter of first attempts count as jammed. The rule is conservative (the stiffness "
            "controller's compliance, which can free a wedged peg, is not modelled); the paper's "
            "peg went in, so its hand either had a smaller tilt error or did not wedge",
            box=over_box("inserts_25", f"P(insertion) >= {target:g} at 25 Hz", "p_insert_25"),
            kind="task",
        ),
        Claim(
            id="sec5.2-no-tactile-rate",
            section="5.2",
            quantity="no-tactile success rate at the bound's mu (beyond the paper)",
            paper="not stated",
            criterion=holds(
                "|Monte Carlo - closed form| within 3.29 standard errors (the 99.9 % band)"
            ),
            compute=no_tactile_rate,
            how="`budget.success_rate`, `budget.no_tactile_success_exact`",
            kind="model",
        ),
        Claim(
            id="design-paper-array",
            section="5.2, 6",
            quantity=f"the configured {array_text} inserts the peg ({task}) on the first attempt, "
            "from "
            "touch alone",
            paper="succeeded at 25 Hz; the resolution-rate trade-off is not quantified",
            criterion=holds(
                "the lower end of P's 95 % interval (hull of the t-interval over the seeds and "
                f"Wilson) ≥ {target:g}, and the closed form lies inside the interval"
            ),
            compute=paper_array,
            how=f"`design.insertion_success({array.rows}, {array.cols})`, "
            "`design.touch_success_exact`; "
            "`python -m tactstiff design`",
            departure="P is P(inserted), jamming counted: the 8 x 8 array's touch error crosses "
            "the chamfer almost always, but the grasps P misses leave the peg above Whitney's "
            "wedging tilt (0.23 deg), so P falls below the 0.95 target (crossing alone gave "
            "0.9998); at its own calibrated threshold (0.25) it comes closer than at the 0.3 "
            "chosen in chapter 03 for 0.5-5 N",
            kind="task",
        ),
        Claim(
            id="design-smallest-array",
            section="6",
            quantity=f"the smallest square array over {array.rows * array.pitch / MM:g} mm "
            "(4 to 32 per side) that meets the same task",
            paper="not stated (the trade-off the paper leaves open)",
            criterion=holds(
                "the Monte Carlo and the closed form over the seeds pick the same array"
            ),
            compute=smallest_array,
            how="`studies.design.design_tradeoff_figure()` (`make figures`: design_tradeoff); "
            "the range: `python -m tactstiff design-robustness`",
            box=smallest_over_knobs,
            kind="model",
        ),
    )


CLAIMS: tuple[Claim, ...] = _registry(PAPER_SETUP)
"""Every claim, in paper order, worded for the paper's setup (:func:`registry`: for the setup
in force)."""


@per_setup
def registry() -> tuple[Claim, ...]:
    """Every claim, in paper order, worded for the setup in force."""
    return _registry(current())


def claim(claim_id: str) -> Claim:
    """The claim with identifier ``claim_id``."""
    for c in registry():
        if c.id == claim_id:
            return c
    names = ", ".join(c.id for c in registry())
    raise ValueError(f"unknown claim {claim_id!r}; choose from {names}")


def evaluate(claims: Iterable[Claim] | None = None) -> list[Evaluation]:
    """Compute every claim; return the evaluations in order.

    Under a configuration other than the paper's, a reproduction claim is not computed (its
    criterion is the paper's number for the paper's setup): its verdict is
    :data:`NOT_JUDGED`.
    """
    paper = is_paper()
    out = []
    for c in registry() if claims is None else claims:
        if c.kind == "reproduction" and not paper:
            text = "not judged: the paper's number, for the paper's setup"
            out.append(Evaluation(c, None, text, False, judged=False))
            continue
        result = c.compute()
        out.append(Evaluation(c, result.value, result.text, c.criterion.test(result.value)))
    return out


def _as_json(value: object) -> object:
    """A claim's value as JSON (a number, a flag or text; anything else as None: the table
    shows the text, which says the value)."""
    if isinstance(value, (bool, int, float, str)):
        return value
    item = getattr(value, "item", None)
    if callable(item) and getattr(value, "size", 0) == 1:
        return _as_json(item())
    return None


def evaluate_all() -> list[Evaluation]:
    """:func:`evaluate` of every claim, kept per setup in this process and on disk beside the
    derivations (a plain ``.npz`` holding JSON, keyed by the package's sources and the setup's
    parameters: :func:`tactstiff.codegen.disk_cached`). So the overview notebook, the README
    table and the report reuse the claims the tests computed instead of computing them again.
    A value that is not a number, a flag or text comes back as None (its text says it)."""
    return list(_evaluate_all())


@per_setup
def _evaluate_all() -> tuple[Evaluation, ...]:
    import json

    import numpy as np

    from .codegen import disk_cached
    from .io import read_npz, write_npz

    def save(path, evaluations) -> None:
        rows = [[e.claim.id, _as_json(e.value), e.text, e.passes, e.judged] for e in evaluations]
        write_npz(path, table=np.array(json.dumps(rows)))

    def load(path) -> tuple[Evaluation, ...]:
        rows = json.loads(str(read_npz(path)["table"]))
        by_id = {c.id: c for c in registry()}
        if [r[0] for r in rows] != list(by_id):
            raise ValueError("the cached claims are not this registry's")
        return tuple(Evaluation(by_id[i], v, t, bool(p), bool(j)) for i, v, t, p, j in rows)

    return disk_cached("claims", lambda: tuple(evaluate()), save, load)


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def markdown(evaluations: Iterable[Evaluation] | None = None) -> str:
    """The claims table in Markdown, as the README, the overview and the report show it
    (default: :func:`evaluate_all`)."""
    evaluations = list(evaluate_all() if evaluations is None else evaluations)
    header = [
        "| Sec. | quantity | paper | tactstiff | criterion | verdict | over the plausible box "
        "| how |",
        "|---|---|---|---|---|---|---|---|",
    ]
    if not evaluations:
        return "\n".join(header) + "\n"
    lines: list[str] = []
    for kind, heading in KINDS.items():
        group = [e for e in evaluations if e.claim.kind == kind]
        if not group:
            continue
        lines += ["", f"**{heading}**", "", *header]
        for e in group:
            c = e.claim
            recorded = c.departure and e.judged and e.verdict in ("departs", "DEPARTURE NOW AGREES")
            verdict = f"{e.verdict}: {c.departure}" if recorded else e.verdict
            cells = (
                c.section,
                c.quantity,
                c.paper,
                e.text,
                c.criterion.text,
                verdict,
                e.box,
                c.how,
            )
            lines.append("| " + " | ".join(_cell(x) for x in cells) + " |")
    return "\n".join(lines[1:] if lines and lines[0] == "" else lines) + "\n"


def summary(evaluations: Iterable[Evaluation]) -> str:
    """One line: the verdicts counted per kind of claim."""
    evaluations = list(evaluations)
    parts = []
    for kind in KINDS:
        group = [e.verdict for e in evaluations if e.claim.kind == kind]
        if not group:
            continue
        counts = {v: group.count(v) for v in dict.fromkeys(group)}
        parts.append(
            f"{kind} {len(group)} (" + ", ".join(f"{n} {v}" for v, n in counts.items()) + ")"
        )
    return f"{len(evaluations)} claims: " + "; ".join(parts)


def text_table(evaluations: Iterable[Evaluation] | None = None) -> str:
    """The claims as plain text, one claim per line (``python -m tactstiff claims``)."""
    evaluations = evaluate_all() if evaluations is None else evaluations
    lines = []
    for e in evaluations:
        c = e.claim
        lines.append(
            f"[{e.verdict}] {c.kind}, Sec. {c.section}: {c.quantity}. paper: {c.paper}; "
            f"tactstiff: {e.text}; criterion: {c.criterion.text}"
            + (f"; over the plausible box: {e.box}" if e.box else "")
        )
    return "\n".join(lines)
