"""The box of assumed parameters and the Sec. 5 headline numbers at one point of it (Sec. 5).

The box is every :data:`tactstiff.params.ASSUMED` entry with ``sensitivity=True``, each over
its plausible range (:func:`box`; a point's keys :func:`key`, the values in force
:func:`nominal_point`, SALib's problem :func:`problem`). :func:`headlines` computes the
headline numbers (:data:`HEADLINES`) at one point: three noise-free simulated grasps, the
stability brackets of the three schemes and two insertion probabilities. How each parameter
reaches the headlines, and what the study cannot vary (:data:`NOTES`), is told in
:mod:`tactstiff.sensitivity`, which screens and apportions them over the box.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import replace

import numpy as np

from . import params
from .seeds import identity_seed
from .setup import current

HEADLINES: dict[str, str] = {
    "prelift_tilt_deg": "deg",
    "persisting_error_deg": "deg",
    "fig6_residual_deg": "deg",
    "kmax_a_25": "N m/rad",
    "kmax_b_25": "N m/rad",
    "kmax_c_25": "N m/rad",
    "kmax_a_200": "N m/rad",
    "kmax_b_200": "N m/rad",
    "kmax_c_200": "N m/rad",
    "p_insert_25": "1",
    "p_insert_200": "1",
}
"""The Sec. 5 headline numbers and their units, in order:

* ``prelift_tilt_deg``: the peg's tilt after the squeeze, before the lift, without touch
  (paper: about 6.5 deg; :attr:`~tactstiff.simulation.scenario.GraspSummary.settled_tilt_deg`);
* ``persisting_error_deg``: actual minus calculated orientation over the final hold without
  touch (Figure 5, "persists"; ``persistent_error_deg``);
* ``fig6_residual_deg``: actual minus desired over the final hold of a noise-free
  ``tactile_filtered`` trial at ``k_theta_tactile`` and 25 Hz (``residual_error_deg``);
* ``kmax_<s>_<r>``: the largest stable rotational stiffness of scheme (a) ``tactile_filtered``,
  (b) ``tactile_interpolated``, (c) ``model`` at 25 and 200 Hz (the lower end of its 5 %
  bracket, :func:`tactstiff.simulation.stability.max_stable_stiffness`);
* ``p_insert_<r>``: P(first-attempt insertion) with touch at 25 and 200 Hz
  (:func:`tactstiff.budget.success_rate`, the hold bias of the noise-free tactile trial at
  that rate, no jitter, the touch error measured with the point's sensor noise)."""

HEADLINE_LABELS: dict[str, str] = {
    "prelift_tilt_deg": "tilt before the lift, no touch",
    "persisting_error_deg": "persisting error, no touch",
    "fig6_residual_deg": "Fig. 6 residual, 25 Hz, noise-free",
    "kmax_a_25": "K_max (a) filtered, 25 Hz",
    "kmax_b_25": "K_max (b) interpolated, 25 Hz",
    "kmax_c_25": "K_max (c) model, 25 Hz",
    "kmax_a_200": "K_max (a) filtered, 200 Hz",
    "kmax_b_200": "K_max (b) interpolated, 200 Hz",
    "kmax_c_200": "K_max (c) model, 200 Hz",
    "p_insert_25": "P(insertion), touch, 25 Hz",
    "p_insert_200": "P(insertion), touch, 200 Hz",
}
"""A short description of each headline (figure titles, summaries)."""

KMAX_SCHEMES = ("tactile_filtered", "tactile_interpolated", "model")
"""The schemes (a), (b), (c) of the ``kmax`` headlines."""

RATES_HZ = (25.0, 200.0)
"""The tactile rates of the headlines: the paper's 25 Hz and the improved sensor's 200 Hz."""

INSERTION_TRIALS = 20_000
"""Monte Carlo grasps of each insertion probability."""

INSERTION_SEED = identity_seed("sensitivity", "insertion")
"""The one seed of every insertion Monte Carlo (common random numbers: P varies only through
the parameters, and through ``mu``, which is part of a point's stream identity)."""

TOUCH_SEED = 0
"""Seed of the measured touch error (that of the insertion study's default touch error)."""

MIN_LATENCY_FRAMES = 1
"""The smallest tactile latency the simulation accepts, frames: the rows are read over the
whole frame, so a frame is complete one frame after its scan starts
(:meth:`tactstiff.simulation.controller.ControllerState.start` refuses 0)."""

NOTES = (
    "SIMULATION.tactile_latency_frames is rounded to an integer (1 or 2 frames; at least "
    f"{MIN_LATENCY_FRAMES}: the simulation's row scan needs the whole frame before delivery)",
    "CONTACT.friction does not reach the kmax headlines: "
    "tactstiff.simulation.stability.max_stable_stiffness takes the configured friction "
    "(default_mu) and has no argument for another; its Morris and Sobol indices there are 0",
    "TACTILE_MODEL.noise_counts reaches only p_insert_25 and p_insert_200 (the measured touch "
    "error); the simulated trials of the other headlines are noise-free",
)
"""What the study cannot vary, and why."""

_LATENCY = "tactile_latency_frames"
_SIM_TRIALS = ("none", "tactile_filtered", "tactile_filtered")
_TOUCH_HEADLINES = ("p_insert_25", "p_insert_200")


def key(assumption: params.Assumption) -> str:
    """A parameter's point key, ``"owner.name"`` (e.g. ``"SIMULATION.peg_mass"``).

    Parameters
    ----------
    assumption : tactstiff.params.Assumption

    Returns
    -------
    str
    """
    return f"{assumption.owner}.{assumption.name}"


def box() -> tuple[params.Assumption, ...]:
    """The assumed parameters the study varies: :data:`~tactstiff.params.ASSUMED` entries with
    ``sensitivity=True``, in that order.

    Returns
    -------
    tuple of tactstiff.params.Assumption
    """
    return tuple(a for a in params.ASSUMED if a.sensitivity)


def box_by_key() -> dict[str, params.Assumption]:
    """The box's parameters by point key (:func:`key`), in :func:`box`'s order."""
    return {key(a): a for a in box()}


def nominal_value(assumption: params.Assumption) -> float:
    """A box parameter's value in the setup in force (:func:`tactstiff.setup.current`), SI;
    an unset friction is the assumption's own nominal (the paper's 10 deg bound friction)."""
    value = getattr(getattr(current(), assumption.owner.lower()), assumption.name)
    return assumption.nominal if value is None else float(value)


def nominal_point() -> dict[str, float]:
    """Every box parameter at the value in force (read now: the setup in force,
    :func:`tactstiff.setup.current`).

    Returns
    -------
    dict of str to float
    """
    return {key(a): nominal_value(a) for a in box()}


def problem(names: Sequence[str] | None = None) -> dict:
    """SALib's problem over ``names`` (default the whole box), bounds the plausible ranges.

    Parameters
    ----------
    names : sequence of str, optional
        Point keys of box parameters.

    Returns
    -------
    dict
        ``num_vars``, ``names`` and ``bounds``.
    """
    by_key = box_by_key()
    names = list(by_key) if names is None else list(names)
    unknown = [n for n in names if n not in by_key]
    if unknown or not names or len(set(names)) != len(names):
        raise ValueError(f"names must be distinct box parameters {sorted(by_key)} (got {names!r})")
    return {
        "num_vars": len(names),
        "names": names,
        "bounds": [[by_key[n].low, by_key[n].high] for n in names],
    }


def _models(point: Mapping[str, float]) -> tuple[params.SimulationModel, object, float]:
    """The simulation model, the tactile model and the friction of a point (the box
    parameters it omits at the setup in force)."""
    by_key = box_by_key()
    unknown = sorted(set(point) - set(by_key))
    if unknown:
        raise ValueError(f"point has keys outside the box: {unknown} (box: {sorted(by_key)})")
    values = {k: float(x) for k, x in point.items()}
    for k, x in values.items():
        if not math.isfinite(x):
            raise ValueError(f"point[{k!r}] must be finite (got {x!r})")
    sim: dict[str, float | int] = {}
    for k, x in values.items():
        owner, name = k.split(".", 1)
        if owner == "SIMULATION":
            sim[name] = max(round(x), MIN_LATENCY_FRAMES) if name == _LATENCY else x
    s = current()
    model = replace(s.simulation, **sim)
    tactile = s.tactile_model
    if "TACTILE_MODEL.noise_counts" in values:
        tactile = replace(tactile, noise_counts=values["TACTILE_MODEL.noise_counts"])
    mu = values.get("CONTACT.friction", nominal_value(by_key["CONTACT.friction"]))
    return model, tactile, mu


def _grasp_headlines(model: params.SimulationModel, mu: float) -> dict[str, float]:
    """The three simulated-grasp headlines and the hold bias at each rate (NaN on failure)."""
    from .simulation.scenario import make_trials, simulate, summarize

    out = dict.fromkeys(
        ("prelift_tilt_deg", "persisting_error_deg", "fig6_residual_deg", "bias_25", "bias_200"),
        math.nan,
    )
    try:
        trials = make_trials(
            list(_SIM_TRIALS),
            mu=mu,
            k_theta=[model.k_theta, model.k_theta_tactile, model.k_theta_tactile],
            tactile_rate=[RATES_HZ[0], RATES_HZ[0], RATES_HZ[1]],
            noise=False,
            model=model,
        )
        run = simulate(trials, model=model)
    except (ValueError, FloatingPointError, ArithmeticError):
        return out
    summaries = []
    for k in range(trials.n):
        try:
            summaries.append(summarize(run, k, model))
        except (ValueError, FloatingPointError, ArithmeticError):
            summaries.append(None)
    none, fig6, fast = summaries
    if none is not None:
        out["prelift_tilt_deg"] = none.settled_tilt_deg
        out["persisting_error_deg"] = none.persistent_error_deg
    if fig6 is not None:
        out["fig6_residual_deg"] = out["bias_25"] = fig6.residual_error_deg
    if fast is not None:
        out["bias_200"] = fast.residual_error_deg
    return {k: float(x) if math.isfinite(x) else math.nan for k, x in out.items()}


def _kmax_headlines(model: params.SimulationModel) -> dict[str, float]:
    """The six stability limits, N m/rad (NaN if the bracketing fails)."""
    from .simulation.stability import max_stable_stiffness

    names = [f"kmax_{s}_{r:g}" for s in "abc" for r in RATES_HZ]
    try:
        limits = max_stable_stiffness(schemes=KMAX_SCHEMES, rates=RATES_HZ, model=model)
    except (ValueError, FloatingPointError, ArithmeticError):
        return dict.fromkeys(names, math.nan)
    k_max = np.asarray(limits.k_max, dtype=float)
    return {
        f"kmax_{s}_{r:g}": float(k_max[i, j]) if np.isfinite(k_max[i, j]) else math.nan
        for i, s in enumerate("abc")
        for j, r in enumerate(RATES_HZ)
    }


def _insertion_headlines(tactile: object, mu: float, biases: Sequence[float]) -> dict[str, float]:
    """P(first-attempt insertion) with touch at each rate, given the hold biases."""
    from . import budget
    from .tactile import orientation_error_from_touch

    out = dict.fromkeys(_TOUCH_HEADLINES, math.nan)
    try:
        measured = orientation_error_from_touch(rng=TOUCH_SEED, model=tactile)
        touch = budget.touch_tilt_error(measured=measured)
    except (ValueError, FloatingPointError, ArithmeticError):
        return out
    for name, rate, bias in zip(_TOUCH_HEADLINES, RATES_HZ, biases, strict=True):
        if not math.isfinite(bias):
            continue
        try:
            p = budget.success_rate(
                mu,
                tactile=True,
                scan_rate=rate,
                trials=INSERTION_TRIALS,
                seed=INSERTION_SEED,
                touch=touch,
                hold_bias_deg=bias,
                hold_jitter_deg=0.0,
            )
        except (ValueError, FloatingPointError, ArithmeticError):
            continue
        out[name] = float(p.probability)
    return out


def headlines(point: Mapping[str, float]) -> dict[str, float]:
    """The Sec. 5 headline numbers (:data:`HEADLINES`) at one point of the box.

    Three noise-free trials in one batch (no touch at 25 Hz, ``tactile_filtered`` at
    ``k_theta_tactile`` at 25 and 200 Hz), the stability brackets of the three schemes at 25
    and 200 Hz, and the two insertion probabilities. About 0.8 s (measured; most of it the
    brackets). A headline whose computation fails (the grasp never closes, the run ends
    before the final hold, the motion diverges, the lowest gain is unstable) is NaN; the
    function never raises for a point inside the box.

    Parameters
    ----------
    point : mapping of str to float
        Values of box parameters by point key (``"SIMULATION.peg_mass"``, :func:`key`); the
        box parameters it omits take the values in force. ``SIMULATION.tactile_latency_frames``
        is rounded to an integer, at least :data:`MIN_LATENCY_FRAMES`.

    Returns
    -------
    dict of str to float
        One value per :data:`HEADLINES` key, in that order (NaN where it failed).

    Raises
    ------
    ValueError
        If the point has a key outside the box or a non-finite value.
    """
    model, tactile, mu = _models(point)
    grasp = _grasp_headlines(model, mu)
    out = {
        "prelift_tilt_deg": grasp["prelift_tilt_deg"],
        "persisting_error_deg": grasp["persisting_error_deg"],
        "fig6_residual_deg": grasp["fig6_residual_deg"],
    }
    out.update(_kmax_headlines(model))
    out.update(_insertion_headlines(tactile, mu, (grasp["bias_25"], grasp["bias_200"])))
    return {name: out[name] for name in HEADLINES}
