"""Trials of the Sec. 5.1 experiment: per-trial settings and their identity seeds.

* :class:`Trials` and :func:`make_trials`: the per-trial settings (sensing scheme,
  friction, base offset, rotational stiffness, tactile rate, noise, seed) on one trial
  axis, checked and broadcast.
* :func:`default_mu` and :func:`offset_for_initial_tilt`: the defaults of Sec. 5.1 (the
  Figure 2 friction and the offset that tips the peg to 14 deg).
* :func:`trial_seed`: a trial's noise seed from its identity, never its batch position.

Below :mod:`.runs` and :mod:`.experiments`; re-exported by :mod:`.scenario`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from .. import friction
from .. import validation as v
from ..params import PAPER, SimulationModel
from ..setup import current
from .physics import K_THETA_RANGE, MU_MAX, check_model, describe, scalar, whole
from .sensing import SENSING, Sensing


@dataclass(frozen=True)
class Trials:
    """Per-trial settings, each an array of shape ``(N,)``.

    Attributes
    ----------
    sensing : int array
        Sensing scheme, the value of a :class:`~.sensing.Sensing` member.
    mu : array
        Tip-handle friction coefficient.
    offset : array
        Peg base offset from the fingers' midline towards finger 1, m (sets the initial tilt).
    k_theta : array
        Commanded object rotational stiffness, N m/rad.
    tactile_rate : array
        Tactile array update rate, Hz (25 in the paper, 200 for the improved sensor).
    noise : bool array
        Whether the tactile frames carry sensor noise.
    seed : int array
        Seed of the trial's tactile noise generator.
    """

    sensing: np.ndarray
    mu: np.ndarray
    offset: np.ndarray
    k_theta: np.ndarray
    tactile_rate: np.ndarray
    noise: np.ndarray
    seed: np.ndarray

    @property
    def n(self) -> int:
        """Number of trials."""
        return self.sensing.shape[0]

    def take(self, index: ArrayLike) -> Trials:
        """The trials selected by ``index`` (for running them one by one)."""
        idx = np.atleast_1d(index)
        return Trials(*(getattr(self, f)[idx] for f in self.__dataclass_fields__))


MAX_TRIALS = 1_000_000
"""Most trials of one :class:`Trials` (each run records a few hundred bytes per trial and
servo tick)."""


def make_trials(
    sensing: str | int | ArrayLike = "none",
    *,
    mu: ArrayLike | None = None,
    offset: ArrayLike | None = None,
    k_theta: ArrayLike | None = None,
    tactile_rate: ArrayLike | None = None,
    noise: ArrayLike = True,
    seed: ArrayLike = 0,
    model: SimulationModel | None = None,
) -> Trials:
    """Build :class:`Trials`, broadcasting every argument to one trial axis.

    Every argument is a scalar or a 1-d sequence (one value per trial); the lengths must
    agree (or be 1), and there are 1 to :data:`MAX_TRIALS` trials.

    Parameters
    ----------
    sensing : str, int or array_like of them
        Names of :data:`SENSING` or :class:`~.sensing.Sensing` members / values (integers
        0..4; a float only if integral).
    mu : array_like, optional
        Tip-handle friction coefficient in [0, :data:`~.physics.MU_MAX`] (default
        :func:`default_mu`: the ``mu`` at which Figure 2 bounds the handle's tilt at 10 deg,
        Sec. 5.1).
    offset : array_like, optional
        Peg base offset, m, smaller in magnitude than the handle width (default: the offset
        that tips the peg to the paper's 14 deg, :func:`offset_for_initial_tilt`).
    k_theta : array_like, optional
        Rotational stiffness, N m/rad, in :data:`K_THETA_RANGE` (default the model's
        ``k_theta``).
    tactile_rate : array_like, optional
        Tactile scan rate, Hz, in (0, servo rate] (default: the array's of the setup in force,
        :func:`tactstiff.setup.current`; the paper's 25 Hz, Sec. 4.2).
    noise : array_like of bool
        Whether the tactile frames carry sensor noise (booleans, or the integers 0 and 1).
    seed : array_like of int
        Seed of each trial's tactile noise generator, 0 to 2**63 - 1.
    model : SimulationModel, optional
        Model the defaults and the checks refer to (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    Trials

    Raises
    ------
    ValueError
        Naming the argument that is out of range, not 1-d, or (with the other argument)
        whose length does not match.
    TypeError
        If ``model`` is not a :class:`~tactstiff.params.SimulationModel`.
    """
    setup = current()
    model = setup.simulation if model is None else model
    servo = setup.hand.servo_rate
    check_model("model", model)
    codes = _sensing_codes(sensing)
    mu = default_mu(model) if mu is None else mu
    offset = offset_for_initial_tilt(PAPER.initial_tilt_deg, model) if offset is None else offset
    k_theta = model.k_theta if k_theta is None else k_theta
    rate = setup.tactile_array.scan_rate if tactile_rate is None else tactile_rate
    seed_cells = np.asarray(seed, dtype=object)
    seed = np.array(
        [whole("seed", x, 0, 2**63 - 1, why="a numpy seed") for x in seed_cells.ravel()],
        dtype=np.int64,
    ).reshape(seed_cells.shape)
    named = {
        "sensing": codes,
        "mu": v.as_real("mu", mu),
        "offset": v.as_real("offset", offset),
        "k_theta": v.as_real("k_theta", k_theta),
        "tactile_rate": v.as_real("tactile_rate", rate),
        "noise": _flags("noise", noise),
        "seed": seed,
    }
    for name, arr in named.items():
        if arr.ndim > 1:
            raise ValueError(f"{name} must be a scalar or a 1-d sequence (got shape {arr.shape})")
        if arr.size == 0:
            raise ValueError(f"{name} is empty: give one value for all trials or one per trial")
        if arr.size > MAX_TRIALS:
            raise ValueError(
                f"{name} has {arr.size} values: at most {MAX_TRIALS} trials (memory of a run)"
            )
    arrays = v.broadcast(**named)
    codes, mu, offset, k_theta, rate, noise, seed = (np.array(a) for a in arrays)
    if np.any(mu < 0) or np.any(mu > MU_MAX):
        raise ValueError(
            f"mu must lie in [0, {MU_MAX:g}] (got {_first(mu, (mu < 0) | (mu > MU_MAX))})"
        )
    too_far = np.abs(offset) >= model.handle_width
    if too_far.any():
        raise ValueError(
            f"offset must be finite and smaller than the handle width "
            f"{model.handle_width * 1e3:g} mm (got {_first(offset, too_far)} m)"
        )
    lo, hi = K_THETA_RANGE
    if np.any(k_theta < lo) or np.any(k_theta > hi):
        raise ValueError(
            f"k_theta must lie in [{lo:g}, {hi:g}] N m/rad "
            f"(got {_first(k_theta, (k_theta < lo) | (k_theta > hi))})"
        )
    if np.any(rate <= 0) or np.any(rate > servo):
        raise ValueError(
            f"tactile_rate must lie in (0, {servo:g}] Hz (the servo rate) "
            f"(got {_first(rate, (rate <= 0) | (rate > servo))})"
        )
    return Trials(codes, mu, offset, k_theta, rate, noise, seed)


def _first(arr: np.ndarray, bad: np.ndarray) -> str:
    """The first offending value of ``arr``, for a message."""
    return f"{arr[bad].flat[0]:g}"


def _sensing_codes(sensing: object) -> np.ndarray:
    """The :class:`~.sensing.Sensing` values of :func:`make_trials`' ``sensing``."""
    try:
        names = np.atleast_1d(np.asarray(sensing, dtype=object))
    except ValueError:
        raise ValueError(
            f"sensing must be a name, a code or a 1-d sequence of them (got {describe(sensing)})"
        ) from None
    if names.ndim > 1:
        raise ValueError(f"sensing must be a scalar or a 1-d sequence (got shape {names.shape})")
    values = [int(scheme) for scheme in Sensing]
    codes = []
    for s in names:
        if isinstance(s, str):
            if s not in SENSING:
                raise ValueError(f"sensing must be one of {sorted(SENSING)} (got {s!r})")
            codes.append(int(SENSING[s]))
            continue
        code = whole("sensing codes", s, min(values), max(values), why="the Sensing values")
        if code not in values:
            raise ValueError(f"sensing codes must be Sensing values {values} (got {code})")
        codes.append(code)
    return np.array(codes, dtype=np.int64)


def _flags(name: str, value: object) -> np.ndarray:
    """``value`` as a bool array: booleans, or the integers 0 and 1."""
    try:
        arr = np.asarray(value)
    except ValueError:
        raise ValueError(f"{name} must be booleans (got {describe(value)})") from None
    if arr.dtype.kind == "b":
        return arr
    if arr.dtype.kind in "iu" and np.isin(arr, (0, 1)).all():
        return arr.astype(bool)
    raise ValueError(f"{name} must be booleans (got {describe(value)})")


def check_trials(name: str, trials: object) -> Trials:
    """``trials`` itself if it is a :class:`Trials` (:func:`make_trials`).

    Else a ``TypeError`` naming ``name``.
    """
    return v.instance(name, trials, Trials, "make_trials")


def default_mu(model: SimulationModel | None = None) -> float:
    """The fingertip-handle friction coefficient of the simulation (Sec. 5.1).

    The setup's (``[contact] friction_coefficient``, the ``contact`` of the setup in force,
    :func:`tactstiff.setup.current`) if set; else the paper's, which states the 10 deg
    prediction of Figure 2 but not ``mu``: inverting eqs 1-2 for the model's handle and tips
    (20 mm, 15.7 mm) gives 0.453.

    Parameters
    ----------
    model : SimulationModel, optional
        Handle width and tip radius (default: the setup in force).

    Returns
    -------
    float
    """
    setup = current()
    model = setup.simulation if model is None else model
    check_model("model", model)
    if setup.contact.friction is not None:
        return float(setup.contact.friction)
    return friction.paper_bound_friction(model.handle_width, model.tip_radius)


def offset_for_initial_tilt(
    tilt_deg: ArrayLike, model: SimulationModel | None = None
) -> np.ndarray:
    """Base offset at which finger 1 has tipped the peg to ``tilt_deg`` when finger 2 touches.

    Rigid geometry: the peg pivots on its base corner; with both tips level and touching, the
    handle's mid-plane passes through the midpoint of the tip centres at the grasp height
    ``h``, so ``x0 = w (1 - cos t) + tan t (h - w sin t)`` for base half-width ``w``.

    Parameters
    ----------
    tilt_deg : array_like
        Tilt when the grasp closes, degrees, strictly between -45 and 45.
    model : SimulationModel, optional
        Base half-width and grasp height (default: the setup in force,
        :func:`tactstiff.setup.current`).

    Returns
    -------
    numpy.ndarray
        Offset towards finger 1, m.
    """
    model = current().simulation if model is None else model
    check_model("model", model)
    t = np.radians(v.in_open_interval("tilt_deg", tilt_deg, -45.0, 45.0))
    w, h = model.base_half_width, model.grasp_height
    return w * (1 - np.cos(t)) + np.tan(t) * (h - w * np.sin(t))


# --- seeds and intervals -----------------------------------------------------------------------


def trial_seed(scheme: str | int, rate_hz: float, gain_index: int, replicate: int) -> int:
    """Seed of a trial's tactile noise from the trial's identity, never its batch position.

    ``numpy.random.SeedSequence([scheme, rate in mHz, gain_index, replicate])``: a trial is
    the same draw whichever batch it runs in and whatever runs beside it, so a scheme run
    alone and in a full batch sees the same noise, and the gains of one (scheme, rate,
    replicate) share it (common random numbers across gains).

    Parameters
    ----------
    scheme : str or int
        Sensing scheme, a name of :data:`~.sensing.SENSING` or a
        :class:`~.sensing.Sensing` value (an integer 0..4).
    rate_hz : float
        Tactile update rate, Hz, in (0, servo rate] (its identity is the rate rounded to
        1 mHz).
    gain_index : int
        Index of the trial's gain in its study's list of gains (0 for a single gain), 0 to
        2**63 - 1.
    replicate : int
        Replicate number, from 0 (to 2**63 - 1).

    Returns
    -------
    int
        A non-negative 63-bit seed for :func:`numpy.random.default_rng`.

    Raises
    ------
    ValueError
        Naming the argument that is out of range.
    """
    if isinstance(scheme, str):
        if scheme not in SENSING:
            raise ValueError(f"scheme must be one of {sorted(SENSING)} (got {scheme!r})")
        code = int(SENSING[scheme])
    else:
        values = [int(s) for s in Sensing]
        code = whole("scheme", scheme, min(values), max(values), why="a Sensing value")
    rate = scalar("rate_hz", rate_hz)
    servo = current().hand.servo_rate
    if not 0 < rate <= servo:
        raise ValueError(f"rate_hz must lie in (0, {servo:g}] Hz (the servo rate) (got {rate:g})")
    gain_index = whole("gain_index", gain_index, 0, 2**63 - 1)
    replicate = whole("replicate", replicate, 0, 2**63 - 1)
    entropy = [code, round(rate * 1000), int(gain_index), int(replicate)]
    state = np.random.SeedSequence(entropy).generate_state(1, dtype=np.uint64)[0]
    return int(state >> np.uint64(1))
