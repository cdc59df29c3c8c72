"""Monte Carlo success rate of the peg insertion and its closed forms (Sec. 5.2).

Holds :func:`success_rate`, the probability that a sampled grasp inserts the peg on the first
attempt along the analytic chain (initial tilt within the friction cones, sensed and
compensated or not, touch and hold errors, positioning error, chamfer, entry and wedging), its
outcome :class:`SuccessRate`, and the closed forms that check it: the no-tactile success
without positioning error (:func:`no_tactile_success_exact`) and the fraction of tilts beyond
the array's edge (:func:`not_sensed_exact`, :func:`array_half_range_deg`). The error terms come
from :mod:`tactstiff.error_sources`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from . import friction
from . import validation as v
from .error_sources import TouchError, hold_terms, touch_samples
from .insertion import chamfer_allowance, max_entry_tilt, wedging_tilt
from .params import MM, Insertion, Peg
from .seeds import identity_seed
from .setup import current
from .stats import wilson_interval

if TYPE_CHECKING:
    from .simulation import HoldError
    from .tactile import OrientationError


@dataclass(frozen=True)
class SuccessRate:
    """Monte Carlo outcome of sampled grasps, arrays over the sweep.

    Every grasp ends in one outcome: *inserted*; *jammed* (it crossed the chamfer but its
    tilt could not enter or could wedge); *missed* (the tip missed the chamfer); or *not
    sensed* (tactile cases only: the contact lay beyond the array's edge, the hand knows it
    has no tilt reading and regrasps instead of inserting; see :func:`success_rate`).

    Attributes
    ----------
    probability, low, high : numpy.ndarray
        P(inserted): the fraction of grasps that insert on the first attempt, jamming
        counted, with its Wilson 95 % band.
    successes : numpy.ndarray
        Number of insertions.
    trials : int
        Grasps per point.
    not_sensed : numpy.ndarray
        Number of grasps not sensed (zeros without tactile sensing).
    crossed : numpy.ndarray
        Number of grasps whose tip crossed the chamfer (inserted or jammed).
    """

    probability: np.ndarray
    low: np.ndarray
    high: np.ndarray
    successes: np.ndarray
    trials: int
    not_sensed: np.ndarray
    crossed: np.ndarray

    @property
    def jammed(self) -> np.ndarray:
        """Number of grasps that crossed the chamfer but jammed or could wedge."""
        return self.crossed - self.successes

    @property
    def p_crosses(self) -> np.ndarray:
        """P(the tip crosses the chamfer)."""
        return self.crossed / self.trials

    @property
    def p_jams(self) -> np.ndarray:
        """P(crosses the chamfer, then jams or can wedge)."""
        return self.jammed / self.trials

    @property
    def failed(self) -> np.ndarray:
        """Number of failed insertions: ``trials - successes - not_sensed``."""
        return self.trials - self.successes - self.not_sensed

    @property
    def success_after_regrasp(self) -> np.ndarray:
        """Success fraction when every not-sensed grasp is retried until sensed,
        ``successes / (trials - not_sensed)`` (NaN where nothing was sensed)."""
        sensed = self.trials - self.not_sensed
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(sensed > 0, self.successes / sensed, np.nan)


def array_half_range_deg() -> float:
    """Largest contact angle the array sees from its centre: ``(rows p / 2) / r_sensor``, for
    the array and fingertip of the setup in force (:func:`tactstiff.setup.current`; the
    paper's 8-row array: 34.46 deg)."""
    from .tactile import arc_to_angle_deg

    s = current()
    half_arc_mm = s.tactile_array.rows * s.tactile_array.pitch / 2 / MM
    return float(arc_to_angle_deg(half_arc_mm, s.fingertip))


MIN_D_OVER_RF = 1 / friction.MAX_RADIUS_RATIO
"""Smallest object width over tip radius accepted (the flat-jaw limit of Figure 2)."""


def mu_and_ratio(mu: ArrayLike, ratio: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Checked, broadcast friction coefficients and ``d / r_f`` ratios (``inf`` allowed)."""
    mu = v.nonnegative("mu", mu, allow_inf=True)
    ratio = v.positive("d_over_rf", ratio, allow_inf=True)
    if (ratio < MIN_D_OVER_RF).any():
        raise ValueError(f"d_over_rf must be >= {MIN_D_OVER_RF:g} (got {ratio.min():g})")
    return v.broadcast(mu=mu, d_over_rf=ratio)


def not_sensed_exact(mu: ArrayLike, *, d_over_rf: ArrayLike | None = None) -> np.ndarray:
    """Closed-form fraction of grasps whose tilt lies beyond the array's edge.

    With the tilt uniform in ``+-xi_max(mu, d, r_f)`` (eqs 1-2), ``1 - min(1, h / xi_max)``
    with ``h`` the array's half-range (:func:`array_half_range_deg`, 34.46 deg): zero up to
    the friction whose cone reaches the array's edge (``mu`` = 1.76 at the paper's ``d/r_f``).
    The tip radius and the default ``d_over_rf`` are those of the setup in force
    (:func:`tactstiff.setup.current`). Checks the not-sensed counts of :func:`success_rate`.
    """
    s = current()
    r_f = s.fingertip.contact_radius
    ratio = s.peg.handle_width / r_f if d_over_rf is None else d_over_rf
    mu, ratio = mu_and_ratio(mu, ratio)
    xi_max = np.asarray(friction.limiting_orientation(mu, ratio * r_f, r_f), dtype=float)
    h = array_half_range_deg()
    with np.errstate(divide="ignore"):
        return 1.0 - np.minimum(1.0, np.where(xi_max > 0, h / xi_max, np.inf))


def _point_seed(seed: int, mu: float, ratio: float) -> np.random.SeedSequence:
    """The random stream of one Monte Carlo point, from its identity ``(seed, mu, d/r_f)``:
    a point computed alone equals the same point inside a sweep. ``mu`` and ``d/r_f`` enter
    rounded to 10 significant digits (:func:`tactstiff.seeds.identity_seed`), so a computed
    ``mu`` one ulp off on another processor draws the same grasps."""
    return np.random.SeedSequence([int(seed), identity_seed("insertion", mu, ratio)])


MAX_TRIALS = 10_000_000
"""Most sampled grasps per point of :func:`success_rate` (a few arrays of this length)."""


def success_rate(
    mu: ArrayLike,
    *,
    d_over_rf: ArrayLike | None = None,
    tactile: bool = False,
    scan_rate: float | None = None,
    trials: int = 100_000,
    seed: int = 0,
    peg: Peg | None = None,
    setup: Insertion | None = None,
    touch: TouchError | OrientationError | None = None,
    touch_error_deg: float | None = None,
    hold: HoldError | None = None,
    hold_bias_deg: float | None = None,
    hold_jitter_deg: float | None = None,
    initial_tilt_deg: float | None = None,
    require_no_wedging: bool = True,
) -> SuccessRate:
    """Probability that a grasp inserts the peg on the first attempt, by Monte Carlo (Sec. 5.2).

    The analytic chain, per sampled grasp: initial tilt uniform in ``+-xi_max(mu, d, r_f)``
    (eqs 1-2: every tilt inside the friction cones is an equilibrium, and nothing in the paper
    favours one), or the given ``initial_tilt_deg``; without tactile sensing it stays
    (Sec. 5.1). With it, the tilt is sensed and compensated, leaving actual - desired
    ``= -e + b + s z``: minus a touch error ``e`` resampled, with its sign, from the errors
    ``tactstiff.tactile`` measured (or normal with the RMS of :func:`touch_tilt_error`
    without them), plus the hold bias ``b`` (a constant shift with its sign) and the hold
    jitter (zero-mean normal of RMS ``s``), both from :func:`tactstiff.simulation.hold_error`.
    The tip error adds a uniform positioning error within ``+-setup.positioning_error``.
    Three outcomes of a sensed grasp: it **crosses the chamfer** (the tip within the
    allowance); of those, it **jams or wedges** when its tilt is at or above ``theta_m`` (it
    cannot enter) or above Whitney's wedging tilt ``theta_w`` (:func:`wedging_tilt`: two-point
    contact shallower than ``mu D``, where the insertion force can wedge it); otherwise it is
    **inserted**. The wedging rule is conservative: the stiffness-controlled peg's compliance
    may let a wedged peg recover, which this chain does not model, so every grasp that can
    wedge counts as jammed. ``probability`` is P(inserted) (``require_no_wedging=False``
    counts crossing and entering alone, the looser criterion used before).

    Tilts beyond the array's edge (``|tilt|`` above :func:`array_half_range_deg`, 34.46 deg:
    friction above 1.76 at the paper's ``d/r_f``) put the contact off the sensing rows. The
    hand then has no tilt reading and knows it (no element above the detection threshold, or
    the peak on the edge row), so it does not insert: the grasp is counted as *not sensed*,
    a third outcome (``SuccessRate.not_sensed``), neither a success nor a failed insertion;
    a hand that regrasps until it senses the tilt succeeds with
    ``SuccessRate.success_after_regrasp``. The touch errors are those of tilts within the
    Sec. 5.1 friction bound (10 deg, contacts a pitch inside the array); the edge rows'
    larger errors at tilts near 34 deg are not modelled.

    The analytic chain rather than the batched simulation: every step has a closed form, so
    10^5 grasps per point take milliseconds and the result has no time-step error; the
    simulation supplies the hold error that enters it. Each point's random stream comes from
    its identity ``(seed, mu, d/r_f)``, and the draws do not depend on the error sizes, so
    cases run with one seed share their grasps (common random numbers: the 25 and 200 Hz
    cases differ only by their hold errors).

    Parameters
    ----------
    mu : float or array_like
        Finger-handle friction coefficient(s), >= 0: one Monte Carlo point each.
    d_over_rf : float or array_like, optional
        Handle width over tip radius (default the setup's, the paper's 20 / 15.7); the tip
        radius stays the setup's (15.7 mm in the paper). Broadcast against ``mu``.
    tactile : bool
        Whether the tilt is sensed by touch.
    scan_rate : float, optional
        Tactile update rate, Hz (default the setup's array's, the paper's 25 Hz; the 200 Hz of
        an improved sensor, Sec. 5.2). This and ``touch``, ``touch_error_deg``, ``hold``,
        ``hold_bias_deg`` and ``hold_jitter_deg`` describe the sensing, so they are refused
        without ``tactile``.
    trials : int
        Grasps per point (10^5).
    seed : int
        Seed of the points' streams (with each point's ``mu`` and ``d/r_f``).
    touch : TouchError or tactstiff.tactile.OrientationError, optional
        The measured touch error whose samples are resampled (default measured by
        :func:`touch_tilt_error`).
    touch_error_deg : float, optional
        Override the touch error: normal with this RMS instead of the samples.
    hold : tactstiff.simulation.HoldError, optional
        The hold error at ``scan_rate`` (default simulated by :func:`hold_tilt_error`).
    hold_bias_deg, hold_jitter_deg : float, optional
        Override the hold bias (signed) or jitter RMS, degrees (e.g. an end of the bias's
        interval, as a sensitivity).
    initial_tilt_deg : float, optional
        A fixed initial tilt instead of the uniform draw (the persistent no-tactile tilt).
    require_no_wedging : bool
        Count a grasp whose tilt could wedge as jammed (default: P(inserted)).
    peg, setup : Peg, Insertion, optional
        Geometry and error parameters (SI; default: the setup in force
        (:func:`tactstiff.setup.current`), which also supplies the tip radius and the array).

    Returns
    -------
    SuccessRate
    """
    s = current()
    peg = s.peg if peg is None else peg
    setup = s.insertion if setup is None else setup
    trials = v.integer("trials", trials, 1, MAX_TRIALS, why="memory: one array per point")
    seed = v.integer("seed", seed, 0, 2**63 - 1, why="a numpy seed")
    v.flag("tactile", tactile)
    v.flag("require_no_wedging", require_no_wedging)
    sensing = {
        "scan_rate": scan_rate,
        "touch": touch,
        "touch_error_deg": touch_error_deg,
        "hold": hold,
        "hold_bias_deg": hold_bias_deg,
        "hold_jitter_deg": hold_jitter_deg,
    }
    given = [name for name, value in sensing.items() if value is not None]
    if given and not tactile:
        verb = "is a tactile-sensing option" if len(given) == 1 else "are tactile-sensing options"
        raise ValueError(f"{', '.join(given)} {verb}: pass tactile=True or leave them out")
    scan_rate = s.tactile_array.scan_rate if scan_rate is None else scan_rate
    scan_rate = float(v.positive("scan_rate", v.scalar("scan_rate", scan_rate)))
    r_f = s.fingertip.contact_radius
    ratio = peg.handle_width / r_f if d_over_rf is None else d_over_rf
    mu, ratio = mu_and_ratio(mu, ratio)
    xi_max = np.radians(np.asarray(friction.limiting_orientation(mu, ratio * r_f, r_f)))
    fixed = None
    if initial_tilt_deg is not None:
        fixed = np.radians(v.scalar_in("initial_tilt_deg", initial_tilt_deg, -90.0, 90.0))
    if tactile:
        sigma, samples = touch_samples(touch, touch_error_deg, setup)
        bias, jitter = (
            np.radians(x) for x in hold_terms(scan_rate, hold, hold_bias_deg, hold_jitter_deg)
        )
        edge = np.radians(array_half_range_deg())
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    theta_m = np.radians(max_entry_tilt(peg.diameter, peg.clearance))
    theta_w = np.radians(wedging_tilt(peg.diameter, peg.clearance, setup.slot_friction))
    successes = np.empty(mu.size, dtype=np.int64)
    crossed = np.empty(mu.size, dtype=np.int64)
    not_sensed = np.zeros(mu.size, dtype=np.int64)
    points = zip(mu.ravel(), ratio.ravel(), xi_max.ravel(), strict=True)
    for i, (m, q, limit) in enumerate(points):
        rng = np.random.default_rng(_point_seed(seed, float(m), float(q)))
        unit = rng.random(trials)
        tilt = np.full(trials, fixed) if fixed is not None else limit * (2 * unit - 1)
        shift = setup.positioning_error * (2 * rng.random(trials) - 1)
        sensed = np.ones(trials, dtype=bool)
        if tactile:
            if samples is None:
                e = sigma * rng.standard_normal(trials)
            else:
                e = samples[rng.integers(0, samples.size, trials)]
            sensed = np.abs(tilt) <= edge
            tilt = np.where(sensed, bias - e + jitter * rng.standard_normal(trials), tilt)
            not_sensed[i] = trials - np.count_nonzero(sensed)
        tip = setup.lever_arm * np.sin(tilt) + shift
        crosses = sensed & (np.abs(tip) <= allowance)
        ok = crosses & (np.abs(tilt) < theta_m)
        if require_no_wedging:
            ok &= np.abs(tilt) <= theta_w
        successes[i] = np.count_nonzero(ok)
        crossed[i] = np.count_nonzero(crosses)
    successes = successes.reshape(mu.shape)
    crossed = crossed.reshape(mu.shape)
    not_sensed = not_sensed.reshape(mu.shape)
    low, high = wilson_interval(successes, trials)
    return SuccessRate(
        successes / trials,
        np.asarray(low),
        np.asarray(high),
        successes,
        trials,
        not_sensed,
        crossed,
    )


def no_tactile_success_exact(
    mu: ArrayLike,
    *,
    d_over_rf: ArrayLike | None = None,
    peg: Peg | None = None,
    setup: Insertion | None = None,
    require_no_wedging: bool = True,
) -> np.ndarray:
    """Closed-form success probability without tactile sensing and without positioning error.

    With the tilt uniform in ``+-xi_max`` the tip crosses the chamfer when
    ``|theta| <= asin(A / L)``; the peg enters when ``|theta| < theta_m`` and cannot wedge
    when ``|theta| <= theta_w`` (with ``require_no_wedging``, the default, as
    :func:`success_rate`); so ``P = min(1, min(asin(A / L), theta_m, theta_w) / xi_max)``.
    ``peg``, ``setup`` and the tip radius default to the setup in force
    (:func:`tactstiff.setup.current`). Checks :func:`success_rate`.
    """
    s = current()
    peg = s.peg if peg is None else peg
    setup = s.insertion if setup is None else setup
    r_f = s.fingertip.contact_radius
    ratio = peg.handle_width / r_f if d_over_rf is None else d_over_rf
    mu, ratio = mu_and_ratio(mu, ratio)
    xi_max = np.radians(np.asarray(friction.limiting_orientation(mu, np.multiply(ratio, r_f), r_f)))
    allowance = chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    tilt_ok = min(
        np.arcsin(min(allowance / setup.lever_arm, 1.0)),
        np.radians(max_entry_tilt(peg.diameter, peg.clearance)),
    )
    if v.flag("require_no_wedging", require_no_wedging):
        tilt_ok = min(
            tilt_ok, np.radians(wedging_tilt(peg.diameter, peg.clearance, setup.slot_friction))
        )
    with np.errstate(divide="ignore"):
        return np.minimum(1.0, np.where(xi_max > 0, tilt_ok / xi_max, np.inf))


def without_positioning_error(setup: Insertion | None = None) -> Insertion:
    """``setup`` with the positioning error set to zero (for the closed-form checks; default:
    the setup in force, :func:`tactstiff.setup.current`)."""
    setup = current().insertion if setup is None else setup
    return replace(setup, positioning_error=0.0)
