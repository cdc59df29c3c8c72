"""Sec. 3.2 studies: the stiffness error matrix E, its coupling, the serial finger (eq 11)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import stiffness
from .. import validation as v
from ..params import STIFFNESS_EXAMPLE, FingerLinkage, StiffnessExample
from ..setup import current

if TYPE_CHECKING:
    from ..plots.style import Figure

COUPLING_RATIOS = (0.5, 1.0, 4.0 / 3.0, 2.0, 5.0)
"""Object-width to tip-radius ratios d/r_f of the coupling figure (4/3 is the Sec. 3.2 example)."""

_LINKAGE_FIELDS = ("proximal_length", "distal_length", "base_x", "base_y", "elbow_out")


# --- entries of E -------------------------------------------------------------------------------


@dataclass(frozen=True)
class StiffnessErrorEntries:
    """Sec. 3.2: the entries of E vs actual tilt, paper geometry, both conventions (eq 11).

    The controller assumes tilt 0 (no tactile sensing); parallel-linkage finger, CC midway
    between the contacts.

    Attributes
    ----------
    tilt_deg : numpy.ndarray, shape (n,)
        Actual object tilt, degrees, 0 to ``tilt_max_deg``.
    E_rigid, E_paper : numpy.ndarray, shape (n, 4, 4)
        E in SI (entries ``[2, j]`` in m, ``[j, 2]`` in 1/m) in the ``rigid`` and ``paper``
        conventions (:data:`tactstiff.stiffness.CONVENTIONS`).
    printed_tilt_deg : float
        Tilt of the matrix printed in Sec. 3.2, degrees (5 deg).
    printed_E : numpy.ndarray, shape (4, 4)
        That matrix as printed (lengths in cm).
    tip_radius, width : float
        Fingertip radius ``r_f`` and object width ``d``, m (the Sec. 3.2 example).
    tilt_max_deg : float
        Largest tilt.
    parameters : dict
        The inputs, as written to the JSON sidecar.
    assumed_tilt_deg : float
        Tilt the controller assumes, degrees (0: no tactile sensing, the paper's case).
    marker_tilt_deg : float or None
        One actual tilt to mark on the figure (None: no marker), degrees.
    marker_E_rigid, marker_E_paper : numpy.ndarray, shape (4, 4), or None
        E at ``marker_tilt_deg`` in each convention, SI (None without a marker).
    """

    stem: ClassVar[str] = "sec3_stiffness_error_entries"
    tilt_deg: np.ndarray
    E_rigid: np.ndarray
    E_paper: np.ndarray
    printed_tilt_deg: float
    printed_E: np.ndarray
    tip_radius: float
    width: float
    tilt_max_deg: float
    parameters: dict
    assumed_tilt_deg: float = 0.0
    marker_tilt_deg: float | None = None
    marker_E_rigid: np.ndarray | None = None
    marker_E_paper: np.ndarray | None = None

    def error_matrix(self, convention: str) -> np.ndarray:
        """E of one convention (``"rigid"`` or ``"paper"``), shape (n, 4, 4)."""
        return {"rigid": self.E_rigid, "paper": self.E_paper}[convention]

    def columns(self) -> dict[str, Sequence]:
        """CSV table: one row per (convention, tilt), convention-major; every entry of E in SI."""
        conventions = stiffness.CONVENTIONS
        cols = {
            "tilt_deg": np.tile(self.tilt_deg, len(conventions)),
            "convention": np.repeat(conventions, self.tilt_deg.size),
        }
        for i in range(4):
            for j in range(4):
                cols[f"E{i}{j}_SI"] = np.concatenate(
                    [self.error_matrix(c)[:, i, j] for c in conventions]
                )
        return cols

    def plot(self, ax=None, *, close: bool = False) -> Figure:
        """Draw (:func:`tactstiff.plots.stiffness.plot_stiffness_error_entries`); ``close``
        detaches the figure from pyplot (an explorer's panel shows it itself)."""
        from ..plots.stiffness import plot_stiffness_error_entries

        return plot_stiffness_error_entries(self, ax, close=close)


def _tilt_max(tilt_max_deg: float) -> float:
    """The upper end of a tilt axis, degrees, in (0, 45]."""
    tilt = v.scalar("tilt_max_deg", tilt_max_deg)
    if not 0 < tilt <= 45:
        raise ValueError(f"tilt_max_deg must lie in (0, 45] deg (got {tilt:g})")
    return tilt


def example_geometry() -> StiffnessExample:
    """The Sec. 3 studies' grasp: the Sec. 3.2 example (``r_f`` = 1.5 cm, ``d`` = 2 cm,
    :data:`tactstiff.params.STIFFNESS_EXAMPLE`) for the paper's setup, else the contact radius
    and object width of the setup in force (:func:`tactstiff.setup.current`; the example's
    tilt and printed matrix kept)."""
    s = current()
    if s.is_paper:
        return STIFFNESS_EXAMPLE
    return replace(
        STIFFNESS_EXAMPLE, tip_radius=s.fingertip.contact_radius, width=s.peg.handle_width
    )


def stiffness_error_entries(
    tilt_max_deg: float = 20.0,
    *,
    assumed_tilt_deg: float = 0.0,
    marker_tilt_deg: float | None = None,
    tip_radius_m: float | None = None,
    width_m: float | None = None,
) -> StiffnessErrorEntries:
    """Sec. 3.2: entries of E vs actual tilt, both conventions (eq 11), for the Sec. 3.2
    example's geometry (``r_f`` = 1.5 cm, ``d`` = 2 cm) or a given one.

    Parameters
    ----------
    tilt_max_deg : float
        Largest actual tilt, in (0, 45] deg (201 points from 0).
    assumed_tilt_deg : float
        Tilt the controller assumes, in (-90, 90) deg (``xi_calc`` of eqs 8-11; default 0: no
        tactile sensing, the paper's example). E is the identity where the actual tilt equals it.
    marker_tilt_deg : float, optional
        One actual tilt, in (-90, 90) deg, whose E (both conventions) the result carries and the
        figure marks (the explorer's slider, :func:`tactstiff.explore.stiffness_error`).
    tip_radius_m, width_m : float, optional
        Fingertip radius and object width, m, in (0, 1] (default :func:`example_geometry`:
        the Sec. 3.2 example's for the paper's setup, else the configured hand's).

    Returns
    -------
    StiffnessErrorEntries
    """
    ex = example_geometry()
    if tip_radius_m is not None or width_m is not None:
        ex = replace(
            ex,
            tip_radius=ex.tip_radius
            if tip_radius_m is None
            else v.scalar_in("tip_radius_m", tip_radius_m, 1e-6, 1.0),
            width=ex.width if width_m is None else v.scalar_in("width_m", width_m, 1e-6, 1.0),
        )
    tilt_max_deg = _tilt_max(tilt_max_deg)
    assumed = float(
        v.in_open_interval(
            "assumed_tilt_deg", v.scalar("assumed_tilt_deg", assumed_tilt_deg), -90.0, 90.0
        )
    )
    xi = np.linspace(0.0, tilt_max_deg, 201)

    def error(tilt, convention):
        return stiffness.stiffness_error(
            tilt, ex.tip_radius, ex.width, assumed_tilt_deg=assumed, convention=convention
        )

    E = {c: error(xi, c) for c in stiffness.CONVENTIONS}
    parameters = {
        "tip_radius_m": ex.tip_radius,
        "width_m": ex.width,
        "equation": "eq 11",
        "finger": "parallel",
        "units": "SI (m, 1/m)",
    }
    marker: dict = {}
    if assumed != 0:
        parameters["assumed_tilt_deg"] = assumed
    if marker_tilt_deg is not None:
        tilt = float(
            v.in_open_interval(
                "marker_tilt_deg", v.scalar("marker_tilt_deg", marker_tilt_deg), -90.0, 90.0
            )
        )
        parameters["marker_tilt_deg"] = tilt
        marker = {
            "marker_tilt_deg": tilt,
            "marker_E_rigid": error(tilt, "rigid"),
            "marker_E_paper": error(tilt, "paper"),
        }
    return StiffnessErrorEntries(
        tilt_deg=xi,
        E_rigid=E["rigid"],
        E_paper=E["paper"],
        printed_tilt_deg=ex.tilt_deg,
        printed_E=np.asarray(ex.printed_E),
        tip_radius=ex.tip_radius,
        width=ex.width,
        tilt_max_deg=tilt_max_deg,
        parameters=parameters,
        assumed_tilt_deg=assumed,
        **marker,
    )


# --- coupling in K_act ----------------------------------------------------------------------


@dataclass(frozen=True)
class StiffnessCoupling:
    """Sec. 3.2: parasitic torque and grasp-force change with a diagonal K_obj (eq 11).

    ``K_act = E K_obj`` with ``K_obj = diag(k_t, k_t, k_theta, .)``; the terms are entries of
    ``(E - I) K_obj`` (:func:`tactstiff.stiffness.coupling_terms`) per mm of translation and
    per degree of rotation of the object, for several ``d / r_f`` at fixed ``d``. Every term
    array has shape ``(n_ratios, n_conventions, n_tilt)``.

    Attributes
    ----------
    ratios : tuple of float
        ``d / r_f``.
    conventions : tuple of str
        Conventions of E, ``("rigid", "paper")``.
    tilt_deg : numpy.ndarray, shape (n_tilt,)
        Actual tilt, degrees (the controller assumes 0).
    torque_per_x : numpy.ndarray
        ``dtau / dx`` = ``k_t E[2, 0]``, N mm per mm of ``x``.
    grasp_force_per_y : numpy.ndarray
        ``df_z / dy`` = ``k_t E[3, 1]``, mN per mm of ``y``.
    torque_error_per_theta : numpy.ndarray
        ``k_theta (E[2, 2] - 1)``, N mm per degree of ``theta``.
    grasp_force_per_theta : numpy.ndarray
        ``df_z / dtheta`` = ``k_theta E[3, 2]``, mN per degree of ``theta``.
    width : float
        Object width ``d``, m.
    translational_stiffness, rotational_stiffness : float
        ``k_t`` in N/m and ``k_theta`` in N m/rad.
    tilt_max_deg : float
        Largest tilt.
    parameters : dict
        The inputs, as written to the JSON sidecar.
    """

    stem: ClassVar[str] = "sec3_stiffness_coupling"
    ratios: tuple[float, ...]
    conventions: tuple[str, ...]
    tilt_deg: np.ndarray
    torque_per_x: np.ndarray
    grasp_force_per_y: np.ndarray
    torque_error_per_theta: np.ndarray
    grasp_force_per_theta: np.ndarray
    width: float
    translational_stiffness: float
    rotational_stiffness: float
    tilt_max_deg: float
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """CSV table: one row per (ratio, convention, tilt), in that nesting order."""
        n, n_conv = self.tilt_deg.size, len(self.conventions)
        return {
            "d_over_rf": [r for r in self.ratios for _ in range(n_conv * n)],
            "convention": [c for _ in self.ratios for c in self.conventions for _ in range(n)],
            "tilt_deg": np.tile(self.tilt_deg, len(self.ratios) * n_conv),
            "dtau_dx_Nmm_per_mm": self.torque_per_x.ravel(),
            "dfz_dy_mN_per_mm": self.grasp_force_per_y.ravel(),
            "dtau_err_dtheta_Nmm_per_deg": self.torque_error_per_theta.ravel(),
            "dfz_dtheta_mN_per_deg": self.grasp_force_per_theta.ravel(),
        }

    def plot(self, ax=None) -> Figure:
        """Draw (:func:`tactstiff.plots.stiffness.plot_stiffness_coupling`)."""
        from ..plots.stiffness import plot_stiffness_coupling

        return plot_stiffness_coupling(self, ax)


def stiffness_coupling(
    ratios: Sequence[float] = COUPLING_RATIOS,
    width: float | None = None,
    tilt_max_deg: float = 20.0,
    translational_stiffness: float = 1000.0,
    rotational_stiffness: float = 1.0,
) -> StiffnessCoupling:
    """Sec. 3.2: parasitic torque and grasp-force change with a diagonal K_obj (eq 11).

    ``K_act = E K_obj`` with ``K_obj = diag(k_t, k_t, k_theta, .)``; the off-diagonal terms of
    ``K_act`` give the torque and grasp-force change per mm of translation and per degree of
    rotation of the object, for several ``d / r_f`` (``d`` fixed).

    Parameters
    ----------
    ratios : sequence of float
        ``d / r_f``, each in [0.01, 100].
    width : float, optional
        Object width ``d``, m, in [1e-12, 1e6] (default :func:`example_geometry`'s: the
        paper's 20 mm, or the configured object's).
    tilt_max_deg : float
        Largest actual tilt, in (0, 45] deg (161 points from 0; the controller assumes 0).
    translational_stiffness, rotational_stiffness : float
        ``k_t`` in N/m and ``k_theta`` in N m/rad, each in [0, 1e12].

    Returns
    -------
    StiffnessCoupling
    """
    ratios = v.real_sequence("ratios", ratios, 0.01, 100.0)
    width = example_geometry().width if width is None else width
    width = float(v.length("width", v.scalar("width", width)))
    if width / max(ratios) < v.MIN_LENGTH or width / min(ratios) > v.MAX_LENGTH:
        raise ValueError("ratios and width give a tip radius width / ratio outside [1e-12, 1e6] m")
    tilt_max_deg = _tilt_max(tilt_max_deg)
    kt = v.scalar_in("translational_stiffness", translational_stiffness, 0, stiffness.MAX_STIFFNESS)
    kr = v.scalar_in("rotational_stiffness", rotational_stiffness, 0, stiffness.MAX_STIFFNESS)
    conventions = stiffness.CONVENTIONS
    xi = np.linspace(0.0, tilt_max_deg, 161)
    shape = (len(ratios), len(conventions), xi.size)
    terms = {k: np.empty(shape) for k in ("tau_x", "fz_y", "tau_theta", "fz_theta")}
    for a, ratio in enumerate(ratios):
        for b, conv in enumerate(conventions):
            E = stiffness.stiffness_error(xi, width / ratio, width, convention=conv)
            # (E - I) K_obj per mm of x, y and per degree of theta; N m, N -> N mm, mN
            C = stiffness.coupling_terms(E, kt, kr, length_unit=1e-3, angle_unit=np.pi / 180)
            terms["tau_x"][a, b] = C[:, 2, 0] * 1e3
            terms["fz_y"][a, b] = C[:, 3, 1] * 1e3
            terms["tau_theta"][a, b] = C[:, 2, 2] * 1e3
            terms["fz_theta"][a, b] = C[:, 3, 2] * 1e3
    parameters = {
        "ratios": list(ratios),
        "width_m": width,
        "k_t_N_per_m": kt,
        "k_theta_Nm_per_rad": kr,
        "equation": "eq 11",
        "finger": "parallel",
    }
    return StiffnessCoupling(
        ratios=ratios,
        conventions=conventions,
        tilt_deg=xi,
        torque_per_x=terms["tau_x"],
        grasp_force_per_y=terms["fz_y"],
        torque_error_per_theta=terms["tau_theta"],
        grasp_force_per_theta=terms["fz_theta"],
        width=width,
        translational_stiffness=kt,
        rotational_stiffness=kr,
        tilt_max_deg=tilt_max_deg,
        parameters=parameters,
    )


# --- the serial finger ----------------------------------------------------------------------


@dataclass(frozen=True)
class SerialFingerCoupling:
    """Sec. 3.2: translational coupling of a serial 2R finger (rotating tip), rigid convention.

    The paper: "If the finger tips of this manipulator rotated during manipulation ... non-zero
    terms would also appear in the upper half of the E matrix". Paper geometry (the Sec. 3.2
    example), controller assuming tilt 0, CC midway.

    Attributes
    ----------
    tilt_deg : numpy.ndarray, shape (n,)
        Actual tilt, degrees.
    E_serial, E_parallel : numpy.ndarray, shape (n, 4, 4)
        E of the serial 2R finger and of the parallel-linkage finger, SI.
    serial_deviation, parallel_deviation : numpy.ndarray, shape (n, 4, 4)
        ``E - I`` of each (the parallel finger's top two rows are exactly 0).
    tip_radius, width : float
        ``r_f`` and ``d``, m.
    linkage : FingerLinkage
        Finger links of the serial finger.
    tilt_max_deg : float
        Largest tilt.
    parameters : dict
        The inputs, as written to the JSON sidecar.
    """

    stem: ClassVar[str] = "sec3_serial_finger_coupling"
    tilt_deg: np.ndarray
    E_serial: np.ndarray
    E_parallel: np.ndarray
    serial_deviation: np.ndarray
    parallel_deviation: np.ndarray
    tip_radius: float
    width: float
    linkage: FingerLinkage
    tilt_max_deg: float
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """CSV table: tilt and the top two rows of ``E - I`` of both fingers."""
        cols = {"tilt_deg": self.tilt_deg}
        for i in range(2):
            for j in range(4):
                cols[f"serial_E{i}{j}_minus_I"] = self.serial_deviation[:, i, j]
                cols[f"parallel_E{i}{j}_minus_I"] = self.parallel_deviation[:, i, j]
        return cols

    def plot(self, ax=None) -> Figure:
        """Draw (:func:`tactstiff.plots.stiffness.plot_serial_finger_coupling`)."""
        from ..plots.stiffness import plot_serial_finger_coupling

        return plot_serial_finger_coupling(self, ax)


def serial_finger_coupling(tilt_max_deg: float = 20.0) -> SerialFingerCoupling:
    """Sec. 3.2: translational coupling of a serial 2R finger (rotating tip), rigid convention.

    Top two rows of E minus the identity, the geometry of :func:`example_geometry`, the finger
    links of the setup in force (:attr:`tactstiff.setup.Setup.finger_linkage`; the paper's
    :data:`~tactstiff.params.FINGER_LINKAGE`); the parallel finger alongside.

    Parameters
    ----------
    tilt_max_deg : float
        Largest actual tilt, in (0, 45] deg (161 points from 0; the controller assumes 0).

    Returns
    -------
    SerialFingerCoupling
    """
    ex, link = example_geometry(), current().finger_linkage
    tilt_max_deg = _tilt_max(tilt_max_deg)
    xi = np.linspace(0.0, tilt_max_deg, 161)
    E = stiffness.stiffness_error(xi, ex.tip_radius, ex.width, finger="serial", linkage=link)
    Ep = stiffness.stiffness_error(xi, ex.tip_radius, ex.width, finger="parallel", linkage=link)
    linkage = {k: getattr(link, k) for k in _LINKAGE_FIELDS}
    parameters = {
        "tip_radius_m": ex.tip_radius,
        "width_m": ex.width,
        "equation": "eq 11",
        "convention": "rigid",
        "linkage": linkage,
    }
    return SerialFingerCoupling(
        tilt_deg=xi,
        E_serial=E,
        E_parallel=Ep,
        serial_deviation=E - np.eye(4),
        parallel_deviation=Ep - np.eye(4),
        tip_radius=ex.tip_radius,
        width=ex.width,
        linkage=link,
        tilt_max_deg=tilt_max_deg,
        parameters=parameters,
    )
