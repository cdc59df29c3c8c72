"""Sec. 2 studies: the orientation uncertainty friction leaves in a two-finger grasp (Fig. 2)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, ClassVar

import numpy as np

from .. import friction
from .. import validation as v
from ..params import PAPER
from ..setup import current

if TYPE_CHECKING:
    from ..plots.style import Figure

FIG2_RATIOS = (np.inf, 10.0, 5.0, 2.0, 1.0, 0.5, 0.2, 0.0)
"""Object-width to tip-radius ratios d/r_f drawn in Figure 2 (inf: point contact, 0: flat jaw)."""

FLAT_JAW_RATIO = 1e-12
"""``d / r_f`` evaluated for the flat-jaw limit ``d / r_f -> 0`` (``r_f >> d``)."""


@dataclass(frozen=True)
class OrientationUncertainty:
    """Figure 2: limiting object orientation vs friction coefficient, per ``d / r_f`` (eqs 1-2).

    Attributes
    ----------
    mu : numpy.ndarray, shape (n_mu,)
        Friction coefficients, 0 to ``mu_max``.
    ratios : tuple of float
        Object-width to fingertip-radius ratios ``d / r_f``, one curve each; ``inf`` is the
        point-contact limit ``atan(mu)``, ``0`` the flat parallel-jaw limit (evaluated at
        ``d / r_f`` = :data:`FLAT_JAW_RATIO`).
    limiting_orientation_deg : numpy.ndarray, shape (n_ratios, n_mu)
        ``xi_max(mu)`` for each ratio, degrees.
    typical_mu : float
        The paper's typical friction coefficient (Sec. 2: ``mu ~ 1``).
    typical_deg : float
        ``xi_max`` at ``r_f = d`` and ``typical_mu``, degrees (18.4 deg).
    paper_band_deg : tuple of float
        The range the paper states for that hand, ``(low, high)`` degrees (15-20 deg).
    mu_max : float
        Upper end of the friction-coefficient axis.
    hand_mu, hand_d_over_rf, hand_deg : float
        The configured hand's marker: its fingertip friction, ``d / r_f`` and ``xi_max``
        (degrees); for the paper's, the 10 deg Figure 2 predicts for the 20 mm handle and
        15.7 mm tips (Sec. 5.1).
    parameters : dict
        The inputs, as written to the JSON sidecar.
    """

    stem: ClassVar[str] = "fig2_orientation_uncertainty"
    mu: np.ndarray
    ratios: tuple[float, ...]
    limiting_orientation_deg: np.ndarray
    typical_mu: float
    typical_deg: float
    paper_band_deg: tuple[float, float]
    mu_max: float
    parameters: dict
    hand_mu: float = float("nan")
    hand_d_over_rf: float = float("nan")
    hand_deg: float = float("nan")

    def columns(self) -> dict[str, Sequence]:
        """CSV table: one row per (ratio, mu), ratio-major."""
        n = self.mu.size
        return {
            "d_over_rf": [r for r in self.ratios for _ in range(n)],
            "mu": np.tile(self.mu, len(self.ratios)),
            "limiting_orientation_deg": self.limiting_orientation_deg.ravel(),
        }

    def plot(self, ax=None, *, close: bool = False) -> Figure:
        """Draw Figure 2 (:func:`tactstiff.plots.friction.plot_orientation_uncertainty`)."""
        from ..plots.friction import plot_orientation_uncertainty

        return plot_orientation_uncertainty(self, ax, close=close)


def orientation_uncertainty(
    mu_max: float = 2.0,
    ratios: Sequence[float] = FIG2_RATIOS,
    *,
    hand_mu: float | None = None,
    hand_width: float | None = None,
    hand_tip_radius: float | None = None,
) -> OrientationUncertainty:
    """Figure 2: limiting object orientation vs friction coefficient, per d/r_f (eqs 1-2).

    Parameters
    ----------
    mu_max : float
        Upper end of the friction-coefficient axis (201 points from 0), in [0.01, 100].
    ratios : sequence of float
        Object-width to fingertip-radius ratios ``d / r_f``; ``inf`` is the point-contact
        limit ``atan(mu)``, ``0`` the flat parallel-jaw limit (zero); the others in
        [1e-12, 1e6].
    hand_mu, hand_width, hand_tip_radius : float, optional
        The marked hand: fingertip friction, object width ``d`` and tip radius ``r_f`` (m);
        default: the setup in force (:func:`tactstiff.setup.current`; its friction
        :func:`tactstiff.friction.configured_friction`, handle width and tip contact radius).

    Returns
    -------
    OrientationUncertainty
    """
    mu_max = float(v.in_closed_interval("mu_max", v.scalar("mu_max", mu_max), 0.01, 100.0))
    ratios = v.real_sequence("ratios", ratios, 0.0, 1e6, allow_inf=True)
    if any(0 < r < FLAT_JAW_RATIO for r in ratios):
        raise ValueError(f"ratios entries must be 0, inf or in [{FLAT_JAW_RATIO:g}, 1e6]")
    mu = np.linspace(0.0, mu_max, 201)
    curves = []
    for ratio in ratios:
        # d / r_f with r_f = 1: inf is the point contact, 0 the flat jaws (r_f >> d)
        width = FLAT_JAW_RATIO if ratio == 0 else ratio
        curves.append(friction.limiting_orientation(mu, width, 1.0))
    lo, hi = PAPER.typical_band_deg
    typical = friction.limiting_orientation(PAPER.typical_mu, 1.0, 1.0)
    s = current()
    h_mu = friction.configured_friction() if hand_mu is None else hand_mu
    h_mu = float(v.in_closed_interval("hand_mu", v.scalar("hand_mu", h_mu), 0.0, 100.0))
    h_d = s.peg.handle_width if hand_width is None else hand_width
    h_d = float(v.length("hand_width", v.scalar("hand_width", h_d)))
    h_r = s.fingertip.contact_radius if hand_tip_radius is None else hand_tip_radius
    h_r = float(v.length("hand_tip_radius", v.scalar("hand_tip_radius", h_r), allow_zero=True))
    hand = float(friction.limiting_orientation(h_mu, h_d, h_r))
    parameters = {"mu_max": mu_max, "ratios": [str(r) for r in ratios], "equation": "eqs 1-2"}
    return OrientationUncertainty(
        mu=mu,
        ratios=ratios,
        limiting_orientation_deg=np.array(curves).reshape(len(ratios), mu.size),
        typical_mu=PAPER.typical_mu,
        typical_deg=typical,
        paper_band_deg=(lo, hi),
        mu_max=mu_max,
        parameters=parameters,
        hand_mu=h_mu,
        hand_d_over_rf=h_d / h_r if h_r > 0 else float("inf"),
        hand_deg=hand,
    )
