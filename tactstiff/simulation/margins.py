"""What the Sec. 5.1 runs owe to friction and to the stiffness controller, measured and in
closed form.

* :func:`friction_margin`: how much of each contact's friction cone a simulated run uses,
  step by step (``|f_t| / (mu f_n)``), and the smallest margin left while the peg is carried;
* :func:`cone_utilisation`, :func:`usable_relative_tilt_deg` and
  :func:`max_rotation_amplitude_deg`: the same cone in closed form (Sec. 2, eqs 1-2, with
  the peg's weight), the amplitude the Sec. 5.1 rotation can have before a contact slides;
* :func:`calculated_offset_deg`: the steady offset of the controller's calculated
  orientation from the desired one, from the rigid-model coupling ``E[tau, f_z]`` of
  Sec. 3.2 balanced against the commanded rotational stiffness;
* the tilt the squeeze leaves against the grasp-force rise time and the hand's Cartesian
  stiffness is :func:`~.scenario.squeeze_sensitivity` (it runs the scenario).

Orientations at the interface in degrees from vertical, positive clockwise (as
:class:`~.scenario.Run`); SI inside.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from .. import friction, stiffness
from .. import validation as v
from ..params import SimulationModel
from ..setup import current
from .controller import unchecked_phase_times
from .physics import (
    K_THETA_RANGE,
    MAX_FORCE_N,
    MU_MAX,
    check_model,
    choice,
    describe,
    theta_from_clockwise_deg,
)

if TYPE_CHECKING:
    from .runs import Run

__all__ = [
    "FrictionMargin",
    "calculated_offset_deg",
    "cone_utilisation",
    "friction_margin",
    "max_rotation_amplitude_deg",
    "relative_tilt_deg",
    "relative_tilt_rate",
    "usable_relative_tilt_deg",
]


CONE_MU_MIN = 1e-3
"""Smallest friction coefficient of the closed forms, :func:`cone_utilisation` and the
tilts it bounds (below it the contact is frictionless and the utilisation unbounded)."""

TILT_LIMIT_DEG = 45.0
"""Largest orientation from vertical :func:`calculated_offset_deg` accepts, degrees (the
grasp's geometric range, as :func:`~.scenario.offset_for_initial_tilt`)."""

_RUN_FIELDS = ("time_s", "actual_deg", "tip_m", "contact_normal_n", "contact_tangential_n")


def _check_run(run: object) -> None:
    """Refuse anything but a :class:`~.scenario.Run` (by its traces: this module is below
    :mod:`.scenario`)."""
    ok = all(isinstance(getattr(run, f, None), np.ndarray) for f in _RUN_FIELDS)
    if not ok or not hasattr(run, "trials") or not hasattr(run, "t_grasp_s"):
        raise TypeError(f"run must be a Run from simulate (got {describe(run)})")


def _grasp_force(grasp_force: ArrayLike | None, model: SimulationModel) -> np.ndarray:
    """The tip normal force of the closed forms, in [contact threshold, :data:`MAX_FORCE_N`]."""
    force = v.as_real("grasp_force", model.grasp_force if grasp_force is None else grasp_force)
    low = model.contact_threshold
    bad = (force < low) | (force > MAX_FORCE_N)
    if bad.any():
        raise ValueError(
            f"grasp_force must lie in [{low:g}, {MAX_FORCE_N:g}] N (got "
            f"{force[bad].flat[0] if force.ndim else float(force):g}): below the contact "
            "threshold a tip does not hold the peg"
        )
    return force


def _cone_mu(mu: ArrayLike | None, model: SimulationModel) -> np.ndarray | float:
    """The friction of the closed forms, in [:data:`CONE_MU_MIN`, MU_MAX] (default the
    Figure 2 friction)."""
    if mu is None:
        return _paper_mu(model)
    return v.in_closed_interval("mu", mu, CONE_MU_MIN, MU_MAX)


def _paper_mu(model: SimulationModel) -> float:
    """The Figure 2 friction of :func:`~.scenario.default_mu` (the 10 deg bound, Sec. 5.1)."""
    return friction.paper_bound_friction(model.handle_width, model.tip_radius)


# --- the friction cone along a run ----------------------------------------------------------


@dataclass(frozen=True)
class FrictionMargin:
    """Friction-cone use of the two tip contacts along a :class:`~.scenario.Run`.

    Attributes
    ----------
    time_s : (T,) array
        Time, s.
    utilisation : (T, 2, N) array
        ``|f_t| / (mu f_n)`` of each contact (finger 1, finger 2): 1 on the cone (sliding),
        NaN where the tip does not press (normal force below the contact threshold).
    margin : (T, N) array
        ``1 - max(utilisation)`` over the two contacts: the fraction of the cone left at the
        contact nearer to sliding.
    window : (T, N) bool array
        The samples the summary is taken over (:func:`friction_margin`'s ``start``).
    min_margin : (N,) array
        Smallest ``margin`` in the window (> 0: both contacts stick throughout).
    t_min_s : (N,) array
        When it occurs, s.
    lift_min_margin : (N,) array
        Smallest margin during the lift, when the table hands the peg's weight to the
        tips (0: a contact slid as the weight entered the cone).
    predicted_utilisation : (T, 2, N) array
        The quasi-static closed form of the same quantity at the simulated relative tilt
        and normal forces (:func:`cone_utilisation`), for the carried peg.
    """

    time_s: np.ndarray
    utilisation: np.ndarray
    margin: np.ndarray
    window: np.ndarray
    min_margin: np.ndarray
    t_min_s: np.ndarray
    lift_min_margin: np.ndarray
    predicted_utilisation: np.ndarray


def relative_tilt_deg(run: Run) -> np.ndarray:
    """Peg tilt relative to the line between the tip centres, degrees clockwise (Sec. 2).

    The friction cone of eqs 1-2 is set by this angle, not by the tilt from vertical: the
    squeeze acts along the tip line.

    Parameters
    ----------
    run : Run
        A simulated batch.

    Returns
    -------
    numpy.ndarray
        Shape (T, N) (NaN where the run's traces are, after a trial diverged).

    Raises
    ------
    TypeError
        If ``run`` is not a :class:`~.scenario.Run`.
    """
    _check_run(run)
    line = run.tip_m[:, 1] - run.tip_m[:, 0]
    beta_cw = -np.degrees(np.arctan2(line[:, 1], line[:, 0]))
    return run.actual_deg - beta_cw


def friction_margin(
    run: Run, *, start: str = "lift_end", model: SimulationModel | None = None
) -> FrictionMargin:
    """Friction-cone margin of each trial of ``run``, step by step.

    At each recorded servo tick and contact the utilisation ``u = |f_t| / (mu f_n)`` of the
    simulated contact forces (:attr:`~.scenario.Run.contact_tangential_n`,
    :attr:`~.scenario.Run.contact_normal_n`); the contact sticks while ``u < 1`` and slides
    on the cone (``u = 1``, Coulomb clipping). The margin is ``1 - max(u1, u2)``.

    Parameters
    ----------
    run : Run
        A simulated batch (:func:`~.scenario.simulate`).
    start : {"lift_end", "lift_start", "grasp"}
        Where the summary window starts, per trial (:func:`~.controller.phase_times`): at the
        end of the lift (default: the carried peg, rotation and final hold), at its start,
        or when the grasp closes (the squeeze, which starts outside the cone at 14 deg and
        must slide, is then included).
    model : SimulationModel, optional
        The model the run used (timing, weight, contact threshold; default: the setup in
        force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    FrictionMargin

    Raises
    ------
    ValueError, TypeError
        Naming ``start`` (not one of the three), ``run`` or ``model`` (wrong type).
    """
    _check_run(run)
    model = current().simulation if model is None else model
    check_model("model", model)
    choice("start", start, ("lift_end", "lift_start", "grasp"))
    mu = run.trials.mu[None, None, :]
    normal, tangential = run.contact_normal_n, run.contact_tangential_n
    pressing = normal > model.contact_threshold
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.where(pressing, np.abs(tangential) / (mu * normal), np.nan)
        margin = 1.0 - np.nanmax(np.where(np.isnan(u), -np.inf, u), axis=1)
    margin = np.where(np.isfinite(margin), margin, np.nan)
    t = run.time_s[:, None]
    ph = unchecked_phase_times(run.t_grasp_s, model)
    t0 = {"lift_end": ph.lift_end, "lift_start": ph.lift_start, "grasp": ph.grasp}[start]
    window = (t >= np.asarray(t0)[None, :]) & np.isfinite(margin)
    lift = (t >= np.asarray(ph.lift_start)[None, :]) & (t <= np.asarray(ph.lift_end)[None, :])
    masked = np.where(window, margin, np.inf)
    i_min = np.argmin(masked, axis=0)
    n = run.trials.n
    min_margin = masked[i_min, np.arange(n)]
    min_margin = np.where(np.isfinite(min_margin), min_margin, np.nan)
    lift_min = np.where(lift & np.isfinite(margin), margin, np.inf).min(axis=0)
    lift_min = np.where(np.isfinite(lift_min), lift_min, np.nan)
    weight = model.peg_mass * model.gravity
    rel = relative_tilt_deg(run)
    with np.errstate(invalid="ignore", divide="ignore"):
        squeeze_part = friction.friction_for_orientation(
            np.clip(rel, -89.0, 89.0), model.handle_width, model.tip_radius
        )
        # the weight's share adds at the contact the squeeze loads upwards, subtracts at the
        # other (finger 1 for a clockwise relative tilt)
        sign = np.where(rel >= 0, 1.0, -1.0)
        pred = (
            np.stack(
                [
                    np.abs(squeeze_part + sign * weight / (2 * normal[:, 0])),
                    np.abs(squeeze_part - sign * weight / (2 * normal[:, 1])),
                ],
                axis=1,
            )
            / run.trials.mu[None, None, :]
        )
    pred = np.where(pressing, pred, np.nan)
    return FrictionMargin(
        time_s=run.time_s,
        utilisation=u,
        margin=margin,
        window=window,
        min_margin=min_margin,
        t_min_s=run.time_s[i_min],
        lift_min_margin=lift_min,
        predicted_utilisation=pred,
    )


# --- the cone in closed form ----------------------------------------------------------------


def cone_utilisation(
    relative_tilt_deg: ArrayLike,
    grasp_force: ArrayLike | None = None,
    *,
    mu: ArrayLike | None = None,
    model: SimulationModel | None = None,
) -> np.ndarray:
    r"""Friction-cone use of the more loaded contact of the carried peg, quasi-static.

    Sec. 2 (eqs 1-2) without the weight: a squeeze along the tip line of a peg tilted ``xi``
    relative to that line needs ``f_t / f_n = (1 + 2 r_f / d) tan|xi|``
    (:func:`tactstiff.friction.friction_for_orientation`). Carrying the peg, the two
    contacts also hold its weight ``W = m g``, ``W/2`` each along the near-vertical faces; it
    adds to the squeeze's share at one contact and subtracts at the other, so

    .. math:: u = \frac{(1 + 2 r_f / d) \tan|\xi| + W / (2 F)}{\mu}

    for the grasp force ``F`` at each tip; the contact slides at ``u = 1``.

    Parameters
    ----------
    relative_tilt_deg : array_like
        Peg tilt relative to the tip line, degrees, strictly between -90 and 90
        (:func:`relative_tilt_deg`).
    grasp_force : array_like, optional
        Normal force at each tip, N, from the model's contact threshold to
        :data:`~.physics.MAX_FORCE_N` (default ``model.grasp_force``).
    mu : array_like, optional
        Tip-handle friction in [:data:`CONE_MU_MIN`, :data:`~.physics.MU_MAX`] (default
        :func:`~.scenario.default_mu`, the Figure 2 bound).
    model : SimulationModel, optional
        Geometry and weight (default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    numpy.ndarray
        The three arguments broadcast together.

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range, or two whose shapes do not broadcast.
    """
    model = current().simulation if model is None else model
    check_model("model", model)
    tilt = v.in_open_interval("relative_tilt_deg", relative_tilt_deg, -90.0, 90.0)
    force = _grasp_force(grasp_force, model)
    mu = _cone_mu(mu, model)
    v.broadcast(relative_tilt_deg=tilt, grasp_force=force, mu=mu)
    need = friction.friction_for_orientation(tilt, model.handle_width, model.tip_radius)
    return (need + model.peg_mass * model.gravity / (2 * force)) / mu


def usable_relative_tilt_deg(
    grasp_force: ArrayLike | None = None,
    *,
    mu: ArrayLike | None = None,
    model: SimulationModel | None = None,
) -> np.ndarray:
    """Largest tilt relative to the tip line at which the carried peg still sticks, degrees.

    :func:`cone_utilisation` ``= 1``: the Figure 2 limit (eqs 1-2) for the friction left
    after the weight, ``xi_max(mu - W / (2 F))`` (10 deg without the weight, 7.1 deg for the
    80 g peg at 3 N).

    Parameters
    ----------
    grasp_force : array_like, optional
        Normal force at each tip, N, as in :func:`cone_utilisation` (default
        ``model.grasp_force``).
    mu : array_like, optional
        Tip-handle friction, as in :func:`cone_utilisation` (default
        :func:`~.scenario.default_mu`).
    model : SimulationModel, optional
        Geometry and weight (default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    numpy.ndarray
        NaN where the weight alone exceeds the friction (``W / 2F >= mu``).

    Raises
    ------
    ValueError, TypeError
        As :func:`cone_utilisation`.
    """
    model = current().simulation if model is None else model
    check_model("model", model)
    force = _grasp_force(grasp_force, model)
    mu = _cone_mu(mu, model)
    v.broadcast(grasp_force=force, mu=mu)
    left = np.asarray(mu - model.peg_mass * model.gravity / (2 * force), dtype=float)
    with np.errstate(invalid="ignore"):
        tilt = friction.limiting_orientation(
            np.maximum(left, 0.0), model.handle_width, model.tip_radius
        )
    return np.where(left > 0, tilt, np.nan)


def relative_tilt_rate(model: SimulationModel | None = None) -> float:
    """Change of the tilt relative to the tip line per unit of peg rotation, by rolling.

    A flat face rolling on two translating round tips turns ``(d + 2 r_f) / d`` times faster
    than the line between the tips (:func:`~.controller.rolling_rate`), so the tilt relative
    to that line changes by ``1 - d / (d + 2 r_f) = 2 r_f / (d + 2 r_f)`` per unit of
    rotation: 0.61 for the 20 mm handle and 15.7 mm tips.

    Parameters
    ----------
    model : SimulationModel, optional
        Geometry (default: the setup in force (:func:`tactstiff.setup.current`)).

    Returns
    -------
    float
    """
    model = current().simulation if model is None else model
    check_model("model", model)
    r, d = model.tip_radius, model.handle_width
    return 2 * r / (d + 2 * r)


def max_rotation_amplitude_deg(
    relative_tilt_deg: ArrayLike,
    grasp_force: ArrayLike | None = None,
    *,
    mu: ArrayLike | None = None,
    model: SimulationModel | None = None,
) -> np.ndarray:
    r"""Largest rotation amplitude the carried peg takes without a contact sliding, degrees.

    Rotating the peg by ``A`` moves its tilt relative to the tip line by
    ``A`` :func:`relative_tilt_rate`; the excursion towards the side it already leans to
    must stay inside :func:`usable_relative_tilt_deg`:

    .. math:: A_{max} = \frac{\xi_{max}(\mu - W/2F) - |\xi_0|}{2 r_f / (d + 2 r_f)}

    Parameters
    ----------
    relative_tilt_deg : array_like
        Relative tilt ``xi_0`` before the rotation, degrees, strictly between -90 and 90.
    grasp_force, mu, model
        As in :func:`usable_relative_tilt_deg`.

    Returns
    -------
    numpy.ndarray
        Negative where the carried peg already slides; NaN where the weight alone exceeds
        the friction (:func:`usable_relative_tilt_deg`).

    Raises
    ------
    ValueError, TypeError
        As :func:`cone_utilisation`.
    """
    model = current().simulation if model is None else model
    check_model("model", model)
    tilt = v.in_open_interval("relative_tilt_deg", relative_tilt_deg, -90.0, 90.0)
    v.broadcast(
        relative_tilt_deg=tilt,
        grasp_force=_grasp_force(grasp_force, model),
        mu=1.0 if mu is None else _cone_mu(mu, model),
    )
    usable = usable_relative_tilt_deg(grasp_force, mu=mu, model=model)
    return (usable - np.abs(tilt)) / relative_tilt_rate(model)


# --- the calculated orientation's offset ----------------------------------------------------


def calculated_offset_deg(
    actual_deg: ArrayLike,
    calculated_deg: ArrayLike,
    k_theta: ArrayLike,
    grasp_force: ArrayLike | None = None,
    *,
    tip_line_deg: ArrayLike = 0.0,
    model: SimulationModel | None = None,
    corrections: bool = True,
) -> np.ndarray:
    r"""Steady offset of the calculated orientation from the desired one, degrees (Sec. 3.2).

    The controller commands its squeeze ``f_z`` along the line between the contacts it
    *assumes* (eq 7 through the grasp map of eq 4 at the calculated orientation
    ``theta_c``). On the peg, tilted ``e = theta_a - theta_c`` from that, the tip forces act
    at the actual contacts, ``2 r_f sin e`` apart across the line, and make a couple: the
    rigid-model entry ``E[tau, f_z] = -2 r_f sin e`` of the stiffness error matrix (eq 11,
    :func:`tactstiff.stiffness.stiffness_error`; the paper's printed E sets it to 0). The
    carried peg turns until the commanded restoring torque ``k_theta (theta_d - theta_c)``,
    felt as ``E[tau, tau]`` times itself, balances the couple and the weight's torque about
    the centre of compliance:

    .. math::

        E_{\tau\tau}\, k_\theta (\theta_d - \theta_c)
            + E_{\tau f_y} W + E_{\tau f_z} f_z - W l \sin\theta_a = 0,
        \qquad
        \theta_c - \theta_d \approx -\frac{2 r_f f_z \sin e}{k_\theta}

    (angles counter-clockwise in the equation, ``l`` the centre of mass's distance below the
    grasp). The leading term (``corrections=False``) is the right-hand form: level tips,
    undeformed cover, no weight. With ``corrections`` the whole balance is evaluated on the
    geometry of the grasp, E from :func:`tactstiff.stiffness.stiffness_error_from_contacts`:
    tip centres on a line at ``tip_line_deg``, the faces ``d`` apart, the actual contacts at
    the indented radius ``r_f - f_z / k_c`` (the controller assumes the undeformed ``r_f``:
    with the cover's indentation ignored the squeeze makes a couple even when ``e = 0``, if
    the tip line is not square to the faces), the assumed ones at ``r_f`` and
    ``theta_c``, the centre of compliance midway between them, ``l = grasp_height -
    com_height``. Quasi-static, rigid, the peg off the table.

    Parameters
    ----------
    actual_deg, calculated_deg : array_like
        Actual and calculated orientation, degrees from vertical, clockwise, strictly
        between -45 and 45 (:data:`TILT_LIMIT_DEG`).
    k_theta : array_like
        Commanded rotational stiffness, N m/rad, in :data:`~.physics.K_THETA_RANGE`.
    grasp_force : array_like, optional
        Normal force at each tip ``f_z``, N, in (0, :data:`~.physics.MAX_FORCE_N`] (default
        ``model.grasp_force``).
    tip_line_deg : array_like
        Tilt of the line between the tip centres, degrees clockwise (0: level tips),
        strictly between -45 and 45.
    model : SimulationModel, optional
        Geometry, cover stiffness and weight (default: the setup in force
        (:func:`tactstiff.setup.current`)).
    corrections : bool
        Evaluate the whole balance (default) or give the leading term only.

    Returns
    -------
    numpy.ndarray
        ``calculated - desired``, degrees clockwise: the calculated orientation sits on the
        far side of the desired one from the actual. The arguments broadcast together.

    Raises
    ------
    ValueError, TypeError
        Naming the argument out of range, or two whose shapes do not broadcast.
    """
    model = current().simulation if model is None else model
    check_model("model", model)
    if not isinstance(corrections, (bool, np.bool_)):
        raise TypeError(f"corrections must be True or False (got {describe(corrections)})")
    lim = TILT_LIMIT_DEG
    angles = {
        "actual_deg": v.in_open_interval("actual_deg", actual_deg, -lim, lim),
        "calculated_deg": v.in_open_interval("calculated_deg", calculated_deg, -lim, lim),
        "tip_line_deg": v.in_open_interval("tip_line_deg", tip_line_deg, -lim, lim),
    }
    k = v.in_closed_interval("k_theta", k_theta, *K_THETA_RANGE)
    force = model.grasp_force if grasp_force is None else grasp_force
    f_z = v.positive("grasp_force", force)
    v.in_closed_interval("grasp_force", f_z, 0.0, MAX_FORCE_N)
    v.broadcast(**angles, k_theta=k, grasp_force=f_z)
    a = theta_from_clockwise_deg(angles["actual_deg"])
    c = theta_from_clockwise_deg(angles["calculated_deg"])
    r, d = model.tip_radius, model.handle_width
    if not corrections:
        # theta_d - theta_c (counter-clockwise) = calculated - desired (clockwise)
        return np.degrees(2 * r * f_z * np.sin(a - c) / k)
    b = theta_from_clockwise_deg(angles["tip_line_deg"])
    a, c, b, f_z, k = np.broadcast_arrays(a, c, b, f_z, k)
    r_act = r - f_z / model.contact_stiffness

    def unit(angle):
        return np.stack([np.cos(angle), np.sin(angle)], axis=-1)

    half = ((d + 2 * r_act) / np.cos(a - b) / 2)[..., None] * unit(b)
    n_a, n_c = unit(a), unit(c)
    p_act = (-half + r_act[..., None] * n_a, half - r_act[..., None] * n_a)
    p_calc = (-half + r * n_c, half - r * n_c)
    E = stiffness.stiffness_error_from_contacts(p_act, p_calc, (p_calc[0] + p_calc[1]) / 2)
    weight = model.peg_mass * model.gravity
    lever = model.grasp_height - model.com_height
    torque_weight = -weight * lever * np.sin(a)
    torque = -(E[..., 2, 1] * weight + E[..., 2, 3] * f_z + torque_weight) / E[..., 2, 2]
    return np.degrees(torque / k)
