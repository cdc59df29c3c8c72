"""Sec. 3.2 plots: the stiffness error matrix E, its coupling, the serial finger."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .style import StudyResult, style

_E_ROWS = ("fx", "fy", r"\tau", "fz")
_E_COLS = ("x", "y", r"\theta", "1")
_TILT_LABEL = r"actual tilt $\xi$ (deg), controller assumes 0"


def _entry(i: int, j: int) -> str:
    """Mathtext label of entry (i, j) of E: row = wrench component, column = displacement."""
    return "$E_{" + _E_ROWS[i] + "," + _E_COLS[j] + "}$"


def _axes_array(ax, shape: tuple[int, ...]) -> np.ndarray:
    """``ax`` (a sequence or array of Axes) as an object array of ``shape``."""
    axes = np.asarray(ax, dtype=object)
    if axes.size != int(np.prod(shape)):
        raise ValueError(
            f"ax must hold {int(np.prod(shape))} Axes, shape {shape} (got {axes.size})"
        )
    return axes.reshape(shape)


def plot_stiffness_error_entries(
    result: StudyResult, ax: Axes | np.ndarray | None = None, *, close: bool = False
) -> Figure:
    """Sec. 3.2: entries of E vs actual tilt, both conventions, with the printed matrix (eq 11).

    Three panels: dimensionless entries, torque per force (mm), force per torque (1/m). The
    printed matrix (assumed tilt 0) is marked when the result's controller assumes 0; a
    result with a marker tilt (:attr:`~tactstiff.studies.stiffness.StiffnessErrorEntries.
    marker_tilt_deg`) gets a vertical line there and its E entries as dots.

    Parameters
    ----------
    result : StiffnessErrorEntries
        From :func:`tactstiff.studies.stiffness.stiffness_error_entries`.
    ax : sequence of 3 matplotlib.axes.Axes, optional
        Draw into these Axes; default a new 12.5 x 4.2 in figure with three panels.
    close : bool
        Detach the figure from pyplot before returning it (``plt.close``): it is not shown
        again by the inline backend; ``IPython.display.display(fig)`` still draws it.

    Returns
    -------
    matplotlib.figure.Figure
    """
    r = result
    panels = [
        ("dimensionless", [(2, 2), (3, 3), (3, 1)], 1.0, "E entry (–)", 1.0),
        ("torque per force", [(2, 0), (2, 1), (2, 3)], 1e3, "E entry (mm)", 10.0),
        ("force per torque", [(3, 2)], 1.0, "E entry (1/m)", 100.0),
    ]  # (title, entries, SI -> shown, label, printed cm -> shown)
    assumed = r.assumed_tilt_deg
    xlabel = (
        _TILT_LABEL
        if assumed == 0
        else rf"actual tilt $\xi$ (deg), controller assumes {assumed:g}°"
    )
    with style():
        if ax is None:
            fig, axes = plt.subplots(1, 3, figsize=(12.5, 4.2), layout="constrained")
        else:
            axes = _axes_array(ax, (3,))
            fig = axes[0].figure
        for a, (title, entries, scale, ylabel, pscale) in zip(axes, panels, strict=True):
            for k, (i, j) in enumerate(entries):
                color = f"C{k}"
                a.plot(
                    r.tilt_deg,
                    r.E_rigid[:, i, j] * scale,
                    color=color,
                    label=f"{_entry(i, j)} rigid",
                )
                a.plot(
                    r.tilt_deg,
                    r.E_paper[:, i, j] * scale,
                    color=color,
                    ls="--",
                    label=f"{_entry(i, j)} paper convention",
                )
                if assumed == 0:
                    a.plot(
                        r.printed_tilt_deg,
                        r.printed_E[i, j] * pscale,
                        "x",
                        color="k",
                        ms=7,
                        mew=1.5,
                        label="printed in Sec. 3.2" if k == 0 else None,
                    )
                if r.marker_tilt_deg is not None:
                    for E, fill in ((r.marker_E_rigid, color), (r.marker_E_paper, "w")):
                        a.plot(
                            r.marker_tilt_deg,
                            E[i, j] * scale,
                            "o",
                            color=color,
                            mfc=fill,
                            ms=6,
                            zorder=4,
                        )
            if r.marker_tilt_deg is not None:
                a.axvline(r.marker_tilt_deg, color="0.4", lw=1, ls=":")
            a.set_title(title)
            a.set_xlabel(xlabel)
            a.set_ylabel(ylabel)
            a.set_xlim(0, r.tilt_max_deg)
            a.legend(loc="best")
        title = (
            "Sec. 3.2: stiffness error matrix E vs object tilt "
            f"($r_f$ = {r.tip_radius * 100:g} cm, $d$ = {r.width * 100:g} cm, CC midway; "
            "rows $f_x$, $f_y$ are identity)"
        )
        if r.marker_tilt_deg is not None:
            title += (
                f"\ndotted: actual tilt $\\xi$ = {r.marker_tilt_deg:g}°, controller assumes "
                f"{assumed:g}° (dots: E there, filled rigid, open paper convention)"
            )
        fig.suptitle(title)
    if close:
        plt.close(fig)
    return fig


def plot_stiffness_coupling(result: StudyResult, ax: Axes | np.ndarray | None = None) -> Figure:
    """Sec. 3.2: parasitic torque and grasp-force change in ``K_act = E K_obj`` (eq 11).

    A 2 x 2 grid: translation (left) and rotation (right), torque (top) and grasp-force
    change (bottom); solid lines rigid convention, dashed paper convention.

    Parameters
    ----------
    result : StiffnessCoupling
        From :func:`tactstiff.studies.stiffness.stiffness_coupling`.
    ax : 2 x 2 array of matplotlib.axes.Axes, optional
        Draw into these Axes; default a new 11.5 x 7.4 in figure (shared x axes).

    Returns
    -------
    matplotlib.figure.Figure
    """
    r = result
    # (row, col): (term, ylabel), in the order of the CSV columns
    panels = {
        (0, 0): (r.torque_per_x, "torque per mm of $x$ (N mm)"),
        (1, 0): (r.grasp_force_per_y, "grasp-force change per mm of $y$ (mN)"),
        (0, 1): (r.torque_error_per_theta, r"torque error per degree of $\theta$ (N mm)"),
        (1, 1): (r.grasp_force_per_theta, r"grasp-force change per degree of $\theta$ (mN)"),
    }
    styles = {"rigid": "-", "paper": "--"}
    with style():
        if ax is None:
            fig, axes = plt.subplots(2, 2, figsize=(11.5, 7.4), layout="constrained", sharex=True)
        else:
            axes = _axes_array(ax, (2, 2))
            fig = axes[0, 0].figure
        cmap = plt.get_cmap("viridis")
        for k, ratio in enumerate(r.ratios):
            color = cmap(0.9 * k / max(len(r.ratios) - 1, 1))
            for b, conv in enumerate(r.conventions):
                for (row, col), (term, ylabel) in panels.items():
                    a = axes[row, col]
                    a.plot(
                        r.tilt_deg,
                        term[k, b],
                        color=color,
                        ls=styles[conv],
                        label=f"$d/r_f$ = {ratio:.3g}, {conv}",
                    )
                    a.set_ylabel(ylabel)
        for a in axes[1]:
            a.set_xlabel(_TILT_LABEL)
        axes[0, 0].set_title("translation (rigid: none for a parallel finger)")
        axes[0, 1].set_title("rotation")
        axes[0, 1].legend(
            loc="upper left",
            bbox_to_anchor=(1.02, 1.0),
            borderaxespad=0,
            title="solid: rigid, dashed: paper",
        )
        kt, kr = r.translational_stiffness, r.rotational_stiffness
        fig.suptitle(
            f"Sec. 3.2: coupling in $K_{{act}} = E K_{{obj}}$, diagonal $K_{{obj}}$ "
            f"($k_t$ = {kt / 1e3:g} N/mm, $k_\\theta$ = {kr:g} N m/rad, "
            f"$d$ = {r.width * 1e3:g} mm)"
        )
    return fig


def plot_serial_finger_coupling(result: StudyResult, ax: Axes | np.ndarray | None = None) -> Figure:
    """Sec. 3.2: a serial 2R finger couples the translational forces (top rows of E - I).

    Left: force per force (rows ``f_x``, ``f_y``) in %; right: force per torque (column
    ``theta``) in 1/m; the parallel finger's zero alongside.

    Parameters
    ----------
    result : SerialFingerCoupling
        From :func:`tactstiff.studies.stiffness.serial_finger_coupling`.
    ax : sequence of 2 matplotlib.axes.Axes, optional
        Draw into these Axes; default a new 11.5 x 4.3 in figure with two panels.

    Returns
    -------
    matplotlib.figure.Figure
    """
    r = result
    dev = r.serial_deviation
    with style():
        if ax is None:
            fig, (a1, a2) = plt.subplots(1, 2, figsize=(11.5, 4.3), layout="constrained")
        else:
            a1, a2 = _axes_array(ax, (2,))
            fig = a1.figure
        for k, (i, j) in enumerate([(0, 0), (0, 1), (0, 3), (1, 0), (1, 1), (1, 3)]):
            label = _entry(i, j) + (" − 1" if i == j else "")
            a1.plot(r.tilt_deg, dev[:, i, j] * 100, color=f"C{k}", label=label)
        for k, (i, j) in enumerate([(0, 2), (1, 2)]):
            a2.plot(r.tilt_deg, r.E_serial[:, i, j], color=f"C{k + 6}", label=_entry(i, j))
        for a in (a1, a2):
            a.axhline(0, color="k", lw=1, ls=":", label="parallel finger (exactly 0)")
            a.set_xlabel(_TILT_LABEL)
            a.set_xlim(0, r.tilt_max_deg)
            a.legend(loc="best")
        a1.set_ylabel("E entry − identity (%)")
        a1.set_title("force per force (rows $f_x$, $f_y$)")
        a2.set_ylabel("E entry (1/m): force per torque")
        a2.set_title(r"force per torque (column $\theta$)")
        L = r.linkage
        fig.suptitle(
            "Sec. 3.2: a serial 2R finger couples the translational forces "
            f"(links {L.proximal_length * 1e3:g} + {L.distal_length * 1e3:g} mm, "
            f"$r_f$ = {r.tip_radius * 100:g} cm, $d$ = {r.width * 100:g} cm)"
        )
    return fig
