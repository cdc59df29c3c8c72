"""Beyond the paper, N fingers in 3D: a ring of rounded tips around a cylinder.

:func:`ring_grasp` answers, for a hand of ``N`` fingers spaced evenly around a cylinder, the
paper's two questions in 3D: how far friction lets the grasped object tilt (Sec. 2: the
friction-limited tilt about every axis, certified between the friction pyramids; the worst
axis) and what a given orientation error does to a commanded object stiffness (Sec. 3.2: the
6 x 6 stiffness error E of translating fingertips). A grasp that is not force closure is
refused with the reason (:func:`tactstiff.grasp3d.force_closure`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .. import grasp3d
from .. import validation as v

if TYPE_CHECKING:
    from ..plots.style import Figure

AZIMUTHS = 7
"""Tilt axes searched in the plane of the fingers, over one period of the ring's symmetry."""


@dataclass(frozen=True)
class RingGrasp:
    """A ring of ``fingers`` rounded tips on a cylinder: closure, tilt limits and E.

    Attributes
    ----------
    fingers : int
        Fingers, evenly spaced around the cylinder (the first along ``x``).
    cylinder_radius, tip_radius : float
        Object and fingertip radii, m.
    mu : float
        Finger-object friction coefficient.
    closure : tactstiff.grasp3d.ForceClosure
        Force closure of the untilted grasp (point contacts).
    azimuths_deg : (A,) numpy.ndarray
        Tilt axes in the plane of the fingers, deg from the first finger.
    limits : tuple of tactstiff.grasp3d.TiltLimit
        The certified friction-limited tilt about each, deg.
    error_deg : float
        Orientation error of the estimated contacts, about the worst axis, deg.
    E : (6, 6) numpy.ndarray
        The stiffness error at that error (rows and columns ``f_x, f_y, f_z, tau_x, tau_y,
        tau_z``; SI).
    sweep_deg : (S,) numpy.ndarray
        Orientation errors about the worst axis, deg (0.5 to 10).
    deviation : (S,) numpy.ndarray
        The largest ``|E - I|`` entry at each (the torque-torque block; SI, dimensionless).
    """

    fingers: int
    cylinder_radius: float
    tip_radius: float
    mu: float
    closure: grasp3d.ForceClosure
    azimuths_deg: np.ndarray
    limits: tuple[grasp3d.TiltLimit, ...]
    error_deg: float
    E: np.ndarray
    sweep_deg: np.ndarray
    deviation: np.ndarray

    def plot(self, ax=None) -> Figure:
        """The tilt limits against the axis and the stiffness error against the orientation
        error (:func:`tactstiff.plots.multifinger.plot_ring_grasp`)."""
        from ..plots.multifinger import plot_ring_grasp

        return plot_ring_grasp(self, ax)

    @property
    def worst(self) -> tuple[float, grasp3d.TiltLimit]:
        """The azimuth (deg) and limit of the axis about which the grasp tilts least."""
        k = int(np.argmin([lim.value for lim in self.limits]))
        return float(self.azimuths_deg[k]), self.limits[k]

    @property
    def best(self) -> tuple[float, grasp3d.TiltLimit]:
        """The azimuth (deg) and limit of the axis about which the grasp tilts most."""
        k = int(np.argmax([lim.value for lim in self.limits]))
        return float(self.azimuths_deg[k]), self.limits[k]


def ring_grasp(
    fingers: int = 3,
    cylinder_radius: float = 0.010,
    tip_radius: float = 0.0157,
    mu: float = 0.5,
    error_deg: float = 5.0,
) -> RingGrasp:
    """Friction-limited tilt and stiffness error of ``fingers`` tips around a cylinder.

    Parameters
    ----------
    fingers : int
        2 to 12 fingers.
    cylinder_radius, tip_radius : float
        m (the defaults: a 20 mm cylinder in the paper's 15.7 mm tips).
    mu : float
        Friction coefficient, > 0.
    error_deg : float
        Orientation error of the estimated contacts for E, deg, in (-45, 45), about the worst
        tilt axis.

    Returns
    -------
    RingGrasp

    Raises
    ------
    ValueError
        When the grasp is not force closure (the reason in one line).
    """
    fingers = v.integer("fingers", fingers, 2, 12)
    mu = float(v.positive("mu", v.scalar("mu", mu)))
    error = float(v.in_open_interval("error_deg", v.scalar("error_deg", error_deg), -45.0, 45.0))
    ring = grasp3d.ring_contacts(cylinder_radius, tip_radius, fingers)
    points, normals = ring(np.eye(3))
    closure = grasp3d.force_closure(points, normals, mu)
    if not closure.holds:
        raise ValueError(
            f"{fingers} fingers at mu = {mu:g} are not force closure: {closure.reason}"
        )
    azimuths = np.linspace(0.0, 180.0 / fingers, AZIMUTHS)
    limits = tuple(grasp3d.tilt_limit_deg(ring, mu, _axis(a)) for a in azimuths)
    worst = azimuths[int(np.argmin([lim.value for lim in limits]))]
    from scipy.spatial.transform import Rotation

    def stiffness_error(error_deg: float) -> np.ndarray:
        tilted = Rotation.from_rotvec(math.radians(error_deg) * _axis(worst)).as_matrix()
        return grasp3d.stiffness_error_3d(ring(tilted)[0], points)

    sweep = np.linspace(0.5, 10.0, 20)
    deviation = np.array([np.abs(stiffness_error(e) - np.eye(6)).max() for e in sweep])
    return RingGrasp(
        fingers,
        float(cylinder_radius),
        float(tip_radius),
        mu,
        closure,
        azimuths,
        limits,
        error,
        stiffness_error(error),
        sweep,
        deviation,
    )


def _axis(azimuth_deg: float) -> np.ndarray:
    a = math.radians(azimuth_deg)
    return np.array([math.cos(a), math.sin(a), 0.0])
