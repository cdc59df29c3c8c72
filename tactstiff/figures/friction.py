"""Figure 2: limiting object orientation vs friction coefficient (Sec. 2, eqs 1-2)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .. import friction
from ..io import DATA_DIR, FIGURES_DIR
from ..params import PAPER
from .common import _finish, style

FIG2_RATIOS = (np.inf, 10.0, 5.0, 2.0, 1.0, 0.5, 0.2, 0.0)
"""Object-width to tip-radius ratios d/r_f drawn in Figure 2 (inf: point contact, 0: flat jaw)."""


def figure2(
    mu_max: float = 2.0,
    ratios=FIG2_RATIOS,
    *,
    save: bool = True,
    figures_dir=FIGURES_DIR,
    data_dir=DATA_DIR,
):
    """Figure 2: limiting object orientation vs friction coefficient, per d/r_f (eqs 1-2).

    Parameters
    ----------
    mu_max : float
        Upper end of the friction-coefficient axis.
    ratios : sequence of float
        Object-width to fingertip-radius ratios ``d / r_f``; ``inf`` is the point-contact
        limit ``atan(mu)``, ``0`` the flat parallel-jaw limit (zero).
    save : bool
        Write ``fig2_orientation_uncertainty.png|svg`` and its CSV.
    """
    mu = np.linspace(0.0, mu_max, 201)
    rows = {"d_over_rf": [], "mu": [], "limiting_orientation_deg": []}
    with style():
        fig, ax = plt.subplots(figsize=(8.6, 4.4))
        cmap = plt.get_cmap("viridis")
        finite = [r for r in ratios if np.isfinite(r) and r > 0]
        for ratio in ratios:
            if np.isinf(ratio):
                xi = friction.limiting_orientation(mu, np.inf, 1.0)
                label, kw = (
                    r"$d/r_f \to \infty$ (point contact, $\tan^{-1}\mu$)",
                    {
                        "color": "k",
                        "ls": "--",
                    },
                )
            elif ratio == 0:
                xi = friction.limiting_orientation(mu, 1e-12, 1.0)  # r_f >> d: flat jaws
                label, kw = r"$d/r_f \to 0$ (flat parallel jaws)", {"color": "0.5", "ls": ":"}
            else:
                xi = friction.limiting_orientation(mu, ratio, 1.0)
                shade = finite.index(ratio) / max(len(finite) - 1, 1)
                label, kw = rf"$d/r_f = {ratio:g}$", {"color": cmap(0.9 * shade)}
            ax.plot(mu, xi, label=label, **kw)
            rows["d_over_rf"] += [ratio] * mu.size
            rows["mu"] += list(mu)
            rows["limiting_orientation_deg"] += list(xi)
        lo, hi = PAPER.typical_band_deg
        typical = friction.limiting_orientation(PAPER.typical_mu, 1.0, 1.0)
        ax.errorbar(
            PAPER.typical_mu, (lo + hi) / 2, yerr=(hi - lo) / 2, fmt="none", ecolor="C3",
            capsize=4, lw=2, label="paper, Sec. 2: $r_f \\approx d$, $\\mu \\approx 1$: 15–20°",
        )  # fmt: skip
        ax.plot(PAPER.typical_mu, typical, "o", color="C3", ms=5,
                label=f"$r_f = d$, $\\mu = 1$: {typical:.1f}°")  # fmt: skip
        ax.set_xlim(0, mu_max)
        ax.set_ylim(0, None)
        ax.set_xlabel(r"friction coefficient $\mu$")
        ax.set_ylabel(r"limiting object orientation $\xi_{max}$ (deg)")
        ax.set_title("Figure 2: orientation uncertainty from friction")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), borderaxespad=0)
    parameters = {"mu_max": mu_max, "ratios": [str(r) for r in ratios], "equation": "eqs 1-2"}
    return _finish(fig, "fig2_orientation_uncertainty", save, figures_dir, data_dir, rows,
                   parameters)  # fmt: skip
