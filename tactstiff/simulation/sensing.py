"""Contact sensing schemes of the controller and the tactile frame schedule (Sec. 5.1-5.2).

:class:`Sensing` names the ways the controller learns where the contacts are, and so the
object's orientation (eq 6). Trials store a scheme as its integer value (the ``sensing`` array
of :class:`~tactstiff.simulation.Trials`, plain ints in JSON); :data:`SENSING` maps the names
that :func:`~tactstiff.simulation.make_trials` and the command line accept to the members.
The tactile schemes scan the arrays at the tactile rate (:func:`frame_due`) and, for scheme
(a), smooth the sensed orientation with the one-pole filter of :func:`filter_gain`.
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np
from numpy.typing import ArrayLike

from ..params import HAND, TACTILE_ARRAY


class Sensing(IntEnum):
    """How the controller estimates the contact locations and the object orientation."""

    NONE = 0
    """No tactile sensing: the rolling model, started with contact at ``phi = 0`` when the
    grasp closes, as in the paper's Figure 5 experiment (Sec. 5.1)."""

    TACTILE_FILTERED = 1
    """Scheme (a): the scanned thresholded centroid through a one-pole 100 Hz filter, fed
    directly to the controller (Sec. 5.2; the Figure 6 experiment, Sec. 5.1)."""

    TACTILE_INTERPOLATED = 2
    """Scheme (b): the scanned samples, with the small-displacement rolling model
    interpolating between frames (Sec. 5.2)."""

    MODEL = 3
    """Scheme (c): rolling kinematics from the joint velocities, its offset taken from the
    first tactile frame after the grasp (Sec. 5.2)."""

    PERFECT = 4
    """The true contact locations: a reference no sensor achieves (not in the paper)."""

    @property
    def uses_tactile(self) -> bool:
        """Whether the scheme scans the tactile arrays (schemes (a), (b) and (c), Sec. 5.2)."""
        return self in TACTILE_SCHEMES


TACTILE_SCHEMES = (Sensing.TACTILE_FILTERED, Sensing.TACTILE_INTERPOLATED, Sensing.MODEL)
"""The schemes that use tactile frames, in the paper's order (a), (b), (c) (Sec. 5.2)."""

SENSING = {scheme.name.lower(): scheme for scheme in Sensing}
"""Scheme names accepted by :func:`~tactstiff.simulation.make_trials` and the command line."""


def is_tactile(sensing: ArrayLike) -> np.ndarray:
    """Which trials use tactile frames (schemes (a), (b), (c) of Sec. 5.2).

    Parameters
    ----------
    sensing : array_like of int
        Scheme values of :class:`Sensing`, one per trial.

    Returns
    -------
    numpy.ndarray of bool
        Same shape as ``sensing``.
    """
    return np.isin(sensing, [int(scheme) for scheme in TACTILE_SCHEMES])


def frame_due(tick: ArrayLike, rate: ArrayLike, servo_rate: float = HAND.servo_rate) -> np.ndarray:
    """Whether a tactile scan is due at servo tick ``tick`` (Sec. 4.2, 5.2).

    Frame ``k`` is scanned at the first servo tick at or after ``k / rate``; tick 0 always
    scans.

    Parameters
    ----------
    tick : array_like of int
        Servo tick index (0 at the start of the run).
    rate : array_like of float
        Tactile scan rate, Hz.
    servo_rate : float
        Servo rate, Hz (500 Hz, Sec. 4.1).

    Returns
    -------
    numpy.ndarray of bool
        ``tick`` and ``rate`` broadcast together.
    """
    tick = np.asarray(tick)
    now = np.floor(tick * rate / servo_rate + 1e-9)
    before = np.floor((tick - 1) * rate / servo_rate + 1e-9)
    return (now > before) | (tick == 0)


def filter_gain(servo_rate: float = HAND.servo_rate) -> float:
    """Per-tick gain ``alpha`` of scheme (a)'s one-pole centroid filter (Sec. 5.2).

    The filter steps ``y += alpha (x - y)`` once per servo tick;
    ``alpha = 1 - exp(-2 pi f_c / f_servo)`` for the cutoff ``f_c`` of
    :attr:`~tactstiff.params.TactileArray.centroid_filter_cutoff`.

    Parameters
    ----------
    servo_rate : float
        Servo rate, Hz.

    Returns
    -------
    float
    """
    return float(1 - np.exp(-2 * np.pi * TACTILE_ARRAY.centroid_filter_cutoff / servo_rate))
