"""Interactive explorers of chapters 01-04: ipywidgets panels over the studies (Sec. 2-5).

Each builder returns an :class:`Explorer`: sliders (units in their descriptions), a readout of
the numbers and the figure, drawn by the same study and plot functions as ``make figures``:

- :func:`friction_cone` (Sec. 2, eqs 1-2, Figure 2): friction ``mu``, handle width ``d`` and tip
  radius ``r_f`` move Figure 2's marker and the limiting orientation
  ``xi_max = atan(mu d / (d + 2 r_f))``.
- :func:`stiffness_error` (Sec. 3.2, eqs 8-11): the actual and the assumed tilt move the stiffness
  error matrix ``E`` (``K_act = E K_obj``) and its largest coupling term ``(E - I) K_obj``.
- :func:`tactile_frame` (Sec. 4.2): the contact's arc and axial position, its force and the
  read-out noise seed move the rendered frame and each localisation scheme's estimate.
- :func:`grasp_trial` (Sec. 5.1-5.2, Figures 5-6): the sensing scheme, gain, tactile rate,
  noise seed and grasp tilt rerun a whole grasp-lift-rotate trial (milliseconds, compiled).

:meth:`Explorer.update` is the panel's callback and a pure function of its settings: it
recomputes, redraws the panel's figure and returns the numbers the readout shows, so a test (or a
script) can drive the panel without a browser. A panel keeps the setup in force when it was
built (:func:`tactstiff.setup.current`): its sliders' ranges and every later move use it.
``ipywidgets`` is imported by the builders only; importing this module (and :mod:`tactstiff`)
stays cheap.
"""

from __future__ import annotations

import html
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from . import params
from . import validation as v
from .params import MM
from .setup import current, using

if TYPE_CHECKING:
    from .plots.style import Figure

SCHEME_NAMES = {
    "centroid": "centroid, all elements",
    "thresholded_centroid": "thresholded centroid (paper)",
    "peak": "peak element",
    "fit": "parabolic fit about the peak",
}
"""Readout names of the localisation schemes (:data:`tactstiff.tactile.SCHEMES`)."""

E_ROWS = ("f_x", "f_y", "τ", "f_z")
"""Rows of E: the wrench the object feels, ``[f_x, f_y, tau, f_z]`` (Sec. 3.2)."""

E_COLUMNS = ("x", "y", "θ", "1")
"""Columns of E: the displacement ``dx_obj = [x, y, theta, 1]`` (Sec. 3.2)."""

_ROW_MEANING = ("x force", "y force", "torque", "grasp force")


TILT_MAX_DEG = 30.0
"""Largest actual tilt of the stiffness explorer's figure and slider, degrees."""

COUPLING_FREE = 1e-12
"""Largest ``|E - I|`` entry (SI) the stiffness explorer reports as no coupling (rounding)."""


@dataclass(frozen=True)
class Control:
    """One input of a panel: a slider (or a choice) and the range :meth:`Explorer.update` accepts.

    Attributes
    ----------
    name : str
        Keyword of :meth:`Explorer.update`.
    description : str
        Slider label, with the unit.
    low, high : float
        Closed range of a numeric control (``None`` for a choice).
    step : float
        Slider step (1 for an integer control).
    options : tuple of str
        The choices of a choice control (empty for a numeric one).
    integer : bool
        An integer control (a seed).
    readout_format : str
        Format of a float slider's readout.
    """

    name: str
    description: str
    low: float | None = None
    high: float | None = None
    step: float = 0.1
    options: tuple[str, ...] = ()
    integer: bool = False
    readout_format: str = ".2f"

    def check(self, value: Any) -> Any:
        """``value`` checked against the control's range or choices (ValueError naming it)."""
        if self.options:
            return v.one_of(self.name, value, self.options)
        if self.integer:
            return v.integer(self.name, value, int(self.low), int(self.high))
        return v.scalar_in(self.name, value, self.low, self.high)

    def build(self, value: Any) -> Any:
        """The ipywidgets control, set to ``value``."""
        import ipywidgets as w

        style = {"description_width": "initial"}
        if self.options:
            return w.ToggleButtons(
                options=list(self.options), value=value, description=self.description, style=style
            )
        common = {
            "value": value,
            "min": self.low,
            "max": self.high,
            "step": self.step,
            "description": self.description,
            "continuous_update": False,
            "style": style,
            "layout": w.Layout(width="420px"),
        }
        if self.integer:
            return w.IntSlider(**common)
        return w.FloatSlider(readout_format=self.readout_format, **common)


class Explorer:
    """An interactive panel: controls, a readout and a figure drawn by the package's plots.

    Built by :func:`friction_cone`, :func:`stiffness_error`, :func:`tactile_frame` and
    :func:`grasp_trial`.

    Attributes
    ----------
    name : str
        The builder's name.
    setup : tactstiff.setup.Setup
        The setup in force when the panel was built; :meth:`update` computes under it (a
        slider's callback runs outside any :func:`tactstiff.setup.using` block).
    values : dict
        The current settings, keyed by the controls' names.
    numbers : dict
        What the last :meth:`update` returned (the readout's numbers).
    result : tactstiff.studies.base.Result
        The study result the figure shows.
    figure : matplotlib.figure.Figure
        The current figure (detached from pyplot: the panel's ``Output`` shows it).
    controls : dict of str to ipywidgets.Widget
        The sliders (and choices), keyed like ``values``.
    readout : ipywidgets.HTML
        The numbers of :meth:`update`, as a small table.
    output : ipywidgets.Output
        Where the figure is drawn.
    widget : ipywidgets.VBox
        The panel: controls, readout, figure. Display it in a notebook (last expression of a
        cell).
    """

    def __init__(
        self,
        name: str,
        controls: Sequence[Control],
        values: Mapping[str, Any],
        compute: Callable[..., tuple[dict, Any]],
        readout: Callable[[dict], str],
        draw: Callable[[Any], Figure] | None = None,
    ) -> None:
        import ipywidgets as w

        self.name = name
        self.setup = current()
        self._specs = {c.name: c for c in controls}
        self._compute = compute
        self._readout = readout
        self._plot = _plot_detached if draw is None else draw
        self._syncing = False
        checked = {k: self._specs[k].check(values[k]) for k in self._specs}
        self.controls = {k: self._specs[k].build(checked[k]) for k in self._specs}
        for key, control in self.controls.items():
            control.observe(self._on_change(key), names="value")
        self.readout = w.HTML()
        self.output = w.Output()
        self.widget = w.VBox([*self.controls.values(), self.readout, self.output])
        self.values = checked
        self.numbers: dict = {}
        self.result: Any = None
        self.figure: Figure | None = None
        self.update()

    def _on_change(self, key: str) -> Callable[[dict], None]:
        def handler(change: dict) -> None:
            if not self._syncing:
                self.update(**{key: change["new"]})

        return handler

    def update(self, **values: Any) -> dict:
        """Set some controls, recompute, redraw the figure; return the readout's numbers.

        Parameters
        ----------
        **values
            New settings, keyed by the controls' names (see :attr:`values`); each within its
            slider's range (ValueError otherwise, and nothing changes).

        Returns
        -------
        dict
            The numbers the readout shows (the builder's documentation lists them).
        """
        unknown = sorted(set(values) - set(self._specs))
        if unknown:
            raise ValueError(
                f"{self.name}: unknown setting {', '.join(unknown)} "
                f"(settings: {', '.join(self._specs)})"
            )
        new = {**self.values, **{k: self._specs[k].check(x) for k, x in values.items()}}
        with using(self.setup):
            numbers, result = self._compute(**new)
            self.values, self.numbers, self.result = new, numbers, result
            self._syncing = True
            try:
                for key, control in self.controls.items():
                    control.value = new[key]
            finally:
                self._syncing = False
            self.readout.value = self._readout(numbers)
            self._draw(result)
        return dict(numbers)

    def _draw(self, result: Any) -> None:
        """Replace the figure: the study's ``plot`` draws it, detached from pyplot (so neither
        pyplot nor the inline backend keeps the replaced one), and it becomes the one output of
        :attr:`output` when a kernel runs the panel.

        The output is set as the widget's state (``Output.outputs``), not printed into it, so
        it never reaches the cell's own output (nbval sees the panel's view only) and a callback
        (a slider, outside any cell) redraws it the same way.
        """
        from IPython import get_ipython

        self.figure = self._plot(result)
        shell = get_ipython()
        if shell is None or getattr(shell, "kernel", None) is None:
            return  # a script or a test: no front end to show it
        data, metadata = shell.display_formatter.format(self.figure)
        self.output.outputs = ({"output_type": "display_data", "data": data, "metadata": metadata},)

    def _repr_mimebundle_(self, **kwargs: Any) -> dict:
        """Display the panel itself when the explorer is a cell's last expression."""
        return self.widget._repr_mimebundle_(**kwargs)


def _plot_detached(result: Any) -> Figure:
    """The study's figure, closed in pyplot as soon as it is drawn (``plot(close=True)``)."""
    return result.plot(close=True)


def _plot_figure_2(result: Any) -> Figure:
    """Figure 2 by :func:`tactstiff.plots.friction.plot_orientation_uncertainty`, detached from
    pyplot (the panel replaces it on every move)."""
    return result.plot(close=True)


def _mm(metres: float) -> float:
    """A length in mm, to 12 significant digits (15.7, not 15.699999999999998)."""
    return float(f"{metres / MM:.12g}")


def _table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """A small HTML table (escaped cells)."""

    def cells(tag: str, items: Sequence[str]) -> str:
        return "".join(
            f"<{tag} style='padding:1px 8px;text-align:right'>{html.escape(x)}</{tag}>"
            for x in items
        )

    body = "".join(f"<tr>{cells('td', r)}</tr>" for r in rows)
    return f"<table><tr>{cells('th', header)}</tr>{body}</table>"


# --- Sec. 2: the friction cone (Figure 2) -------------------------------------------------------


def _friction_numbers(
    mu: float, width_mm: float, tip_radius_mm: float, *, mu_max: float
) -> tuple[dict, Any]:
    from .studies import friction as study

    result = study.orientation_uncertainty(
        mu_max, hand_mu=mu, hand_width=width_mm * MM, hand_tip_radius=tip_radius_mm * MM
    )
    numbers = {
        "mu": float(result.hand_mu),
        "width_mm": width_mm,
        "tip_radius_mm": tip_radius_mm,
        "d_over_rf": float(result.hand_d_over_rf),
        "limit_deg": float(result.hand_deg),
        "point_contact_deg": math.degrees(math.atan(mu)),
    }
    return numbers, result


def _friction_readout(n: dict) -> str:
    return (
        f"<b>ξ<sub>max</sub> = {n['limit_deg']:.2f}°</b> for μ = {n['mu']:.3f}, "
        f"d = {n['width_mm']:g} mm, r<sub>f</sub> = {n['tip_radius_mm']:g} mm "
        f"(d/r<sub>f</sub> = {n['d_over_rf']:.3f}; eqs 1-2: "
        f"ξ<sub>max</sub> = atan(μ d / (d + 2 r<sub>f</sub>))); "
        f"a point contact would allow atan(μ) = {n['point_contact_deg']:.2f}°"
    )


def friction_cone(
    mu: float | None = None, width_mm: float | None = None, tip_radius_mm: float | None = None
) -> Explorer:
    """Sec. 2 (eqs 1-2, Figure 2): how far friction lets a grasped object stay tilted.

    Sliders for the friction coefficient ``mu``, the object (handle) width ``d`` and the
    fingertip radius ``r_f`` move Figure 2's marker
    (:func:`tactstiff.studies.friction.orientation_uncertainty` with ``hand_mu``,
    ``hand_width``, ``hand_tip_radius``) and the limit ``xi_max = atan(mu d / (d + 2 r_f))``.

    The sliders span ``mu`` in [0, 2] (Figure 2's axis), ``d`` in [1, 100] mm and ``r_f`` in
    [1, 50] mm, widened where the setup in force (:func:`tactstiff.setup.current`) needs it:
    to twice its ``d`` or ``r_f``, and ``mu`` (with Figure 2's axis) to 1.25 times its
    friction, rounded up to 0.5.

    Parameters
    ----------
    mu : float, optional
        Friction coefficient; default: the setup in force (:func:`tactstiff.setup.current`),
        :func:`tactstiff.simulation.default_mu` (the paper's: the friction at which Figure 2
        bounds the handle's tilt at 10 deg, Sec. 5.1).
    width_mm : float, optional
        Object width ``d``, mm; default: the setup in force's handle,
        :attr:`tactstiff.params.Peg.handle_width` (the paper's 20 mm, Sec. 4.1).
    tip_radius_mm : float, optional
        Fingertip radius ``r_f``, mm; default: the setup in force's fingertip contact radius,
        :attr:`tactstiff.params.Fingertip.contact_radius` (the paper's 15.7 mm, Sec. 4.2).

    Returns
    -------
    Explorer
        ``update(mu=..., width_mm=..., tip_radius_mm=...)`` returns ``mu``, ``width_mm``,
        ``tip_radius_mm``, ``d_over_rf``, ``limit_deg`` (``xi_max``, degrees) and
        ``point_contact_deg`` (``atan(mu)``, the friction cone half-angle, degrees).
    """
    from .simulation import default_mu

    s = current()
    hand_mu = default_mu()
    hand_d = _mm(s.peg.handle_width)
    hand_r = _mm(s.fingertip.contact_radius)
    mu_max = max(2.0, math.ceil(2.5 * hand_mu) / 2)  # Figure 2's axis, or 1.25 x a larger mu
    controls = (
        Control("mu", "friction coefficient μ (–)", 0.0, mu_max, 0.005, readout_format=".3f"),
        Control(
            "width_mm",
            "object width d (mm)",
            1.0,
            max(100.0, 2 * hand_d),
            0.5,
            readout_format=".1f",
        ),
        Control(
            "tip_radius_mm",
            "tip radius r_f (mm)",
            1.0,
            max(50.0, 2 * hand_r),
            0.1,
            readout_format=".1f",
        ),
    )
    values = {
        "mu": hand_mu if mu is None else mu,
        "width_mm": hand_d if width_mm is None else width_mm,
        "tip_radius_mm": hand_r if tip_radius_mm is None else tip_radius_mm,
    }

    def compute(**values: Any) -> tuple[dict, Any]:
        return _friction_numbers(**values, mu_max=mu_max)

    return Explorer("friction_cone", controls, values, compute, _friction_readout, _plot_figure_2)


# --- Sec. 3.2: the stiffness error matrix E -----------------------------------------------------


def _coupling_name(i: int, j: int) -> tuple[str, str]:
    """Name and units of coupling term ``(E - I)[i, j] k_j`` per mm (x, y) or degree (theta)."""
    meaning = _ROW_MEANING[i] + (" error" if i == j else "")
    per = "per degree of θ" if j == 2 else f"per mm of {E_COLUMNS[j]}"
    units = ("N m" if i == 2 else "N") + (" per deg" if j == 2 else " per mm")
    return f"{E_ROWS[i]}/{E_COLUMNS[j]}: {meaning} {per}", units


def _stiffness_numbers(
    tilt_deg: float,
    assumed_tilt_deg: float,
    convention: str,
    tip_radius_mm: float,
    width_mm: float,
    *,
    translational_stiffness: float,
    rotational_stiffness: float,
) -> tuple[dict, Any]:
    from . import stiffness
    from .studies import stiffness as study

    result = study.stiffness_error_entries(
        TILT_MAX_DEG,
        assumed_tilt_deg=assumed_tilt_deg,
        marker_tilt_deg=tilt_deg,
        tip_radius_m=tip_radius_mm * MM,
        width_m=width_mm * MM,
    )
    E = result.marker_E_paper if convention == "paper" else result.marker_E_rigid
    C = stiffness.coupling_terms(
        E,
        translational_stiffness,
        rotational_stiffness,
        length_unit=MM,
        angle_unit=math.pi / 180,
    )
    i, j = np.unravel_index(int(np.argmax(np.abs(C))), C.shape)
    name, units = _coupling_name(int(i), int(j))
    if np.allclose(E, np.eye(4), rtol=0, atol=COUPLING_FREE):
        name = "none (E = I: the assumed tilt is the actual one)"
    numbers = {
        "tilt_deg": tilt_deg,
        "assumed_tilt_deg": assumed_tilt_deg,
        "convention": convention,
        "tip_radius_mm": tip_radius_mm,
        "width_mm": width_mm,
        "E": np.array(E),
        "E_cm": stiffness.in_length_unit(E, 0.01),
        "coupling": C,
        "largest_coupling": float(C[i, j]),
        "largest_coupling_entry": (int(i), int(j)),
        "largest_coupling_name": name,
        "largest_coupling_units": units,
        "translational_stiffness": translational_stiffness,
        "rotational_stiffness": rotational_stiffness,
    }
    return numbers, result


def _stiffness_readout(n: dict) -> str:
    E = n["E_cm"]
    rows = [[E_ROWS[i], *(f"{E[i, j] + 0.0:.3f}" for j in range(4))] for i in range(4)]
    value = n["largest_coupling"] * 1e3
    shown = n["largest_coupling_units"].replace("N m", "N mm", 1)
    if shown == n["largest_coupling_units"]:
        shown = shown.replace("N", "mN", 1)
    kt, kr = n["translational_stiffness"], n["rotational_stiffness"]
    return (
        f"<b>E</b> ({n['convention']} convention), actual tilt {n['tilt_deg']:g}°, "
        f"assumed {n['assumed_tilt_deg']:g}°; r<sub>f</sub> = {n['tip_radius_mm']:g} mm, "
        f"d = {n['width_mm']:g} mm, CC midway (eq 11; torque row in cm, θ column in 1/cm, as "
        "printed in Sec. 3.2)"
        + _table(["", *E_COLUMNS], rows)
        + f"largest coupling in (E − I) K<sub>obj</sub> (k<sub>t</sub> = {kt:g} N/m, "
        f"k<sub>θ</sub> = {kr:g} N m/rad): <b>{html.escape(n['largest_coupling_name'])} = "
        f"{value:.3g} {shown}</b>"
    )


def _start_geometry_mm() -> tuple[float, float]:
    """The stiffness explorer's starting (r_f, d), mm: the Sec. 3.2 example's for the paper's
    setup, else the configured hand's contact radius and object width."""
    from .studies.stiffness import example_geometry

    ex = example_geometry()
    return _mm(ex.tip_radius), _mm(ex.width)


def stiffness_error(
    tilt_deg: float = 5.0,
    assumed_tilt_deg: float = 0.0,
    convention: str = "rigid",
    *,
    tip_radius_mm: float | None = None,
    width_mm: float | None = None,
    translational_stiffness: float = 1000.0,
    rotational_stiffness: float = 1.0,
) -> Explorer:
    """Sec. 3.2 (eqs 8-11): the stiffness error matrix E of a wrongly assumed tilt.

    Sliders for the actual tilt ``xi`` and the tilt the controller assumes ``xi_calc`` (0: no
    tactile sensing) move the entries of ``E`` (``K_act = E K_obj``, eq 11) on the figure of
    :func:`tactstiff.studies.stiffness.stiffness_error_entries` (a marker at ``xi``) and the
    readout: the 4 x 4 matrix of the chosen convention and its largest coupling term, the entry
    of ``(E - I) K_obj`` (:func:`tactstiff.stiffness.coupling_terms`) largest in magnitude, per mm
    of ``x``, ``y`` and per degree of ``theta``. Sliders also move the geometry; it starts at
    the Sec. 3.2 example for the paper's setup (:data:`tactstiff.params.STIFFNESS_EXAMPLE`:
    ``r_f`` = 1.5 cm, ``d`` = 2 cm) and at the configured hand's contact radius and object
    width otherwise (CC midway, parallel finger).

    Parameters
    ----------
    tilt_deg : float
        Actual object tilt ``xi``, degrees, in [0, 30] (the paper's example: 5).
    assumed_tilt_deg : float
        Tilt the controller assumes ``xi_calc``, degrees, in [-30, 30] (0: no tactile sensing).
    convention : {"rigid", "paper"}
        Geometry of E (:data:`tactstiff.stiffness.CONVENTIONS`): ``rigid`` (default, as the
        ``stiffness-error`` command's) is the rigid object between level fingertips, ``paper``
        reproduces the matrix printed in Sec. 3.2.
    tip_radius_mm, width_mm : float, optional
        Starting fingertip radius and object width, mm, in [1, 100] (default above).
    translational_stiffness, rotational_stiffness : float
        Diagonal ``K_obj``: ``k_t`` in N/m and ``k_theta`` in N m/rad (fixed for the panel).

    Returns
    -------
    Explorer
        ``update(tilt_deg=..., assumed_tilt_deg=..., convention=...)`` returns ``E`` (4 x 4,
        SI: torque row in m, theta column in 1/m, as :func:`tactstiff.stiffness.stiffness_error`),
        ``E_cm`` (lengths in cm, as printed), ``coupling`` (the 4 x 3 terms, N or N m per mm or
        per degree), ``largest_coupling`` (the term largest in magnitude, signed, in
        ``largest_coupling_units``), ``largest_coupling_entry`` (its row and column),
        ``largest_coupling_name``, and the settings.
    """
    kt = v.scalar_in("translational_stiffness", translational_stiffness, 0.0, 1e12)
    kr = v.scalar_in("rotational_stiffness", rotational_stiffness, 0.0, 1e12)
    controls = (
        Control("tilt_deg", "actual tilt ξ (deg)", 0.0, TILT_MAX_DEG, 0.1, readout_format=".1f"),
        Control(
            "assumed_tilt_deg",
            "assumed tilt ξ_calc (deg)",
            -TILT_MAX_DEG,
            TILT_MAX_DEG,
            0.1,
            readout_format=".1f",
        ),
        Control("convention", "convention of E", options=("rigid", "paper")),
        Control("tip_radius_mm", "fingertip radius r_f (mm)", 1.0, 100.0, 0.1),
        Control("width_mm", "object width d (mm)", 1.0, 100.0, 0.1),
    )

    def compute(**values: Any) -> tuple[dict, Any]:
        return _stiffness_numbers(**values, translational_stiffness=kt, rotational_stiffness=kr)

    r_f, d = _start_geometry_mm()
    values = {
        "tilt_deg": tilt_deg,
        "assumed_tilt_deg": assumed_tilt_deg,
        "convention": convention,
        "tip_radius_mm": r_f if tip_radius_mm is None else tip_radius_mm,
        "width_mm": d if width_mm is None else width_mm,
    }
    return Explorer("stiffness_error", controls, values, compute, _stiffness_readout)


# --- Sec. 4.2: a tactile frame and the localisation schemes -------------------------------------


def _tactile_numbers(arc_mm: float, axial_mm: float, force_n: float, seed: int) -> tuple[dict, Any]:
    from .studies import tactile as study

    result = study.tactile_frames(arc_mm, axial_mm, force_n, seed)
    estimates = {}
    for scheme, est in result.estimates.items():
        estimates[scheme] = {
            "arc_mm": float(est.arc_mm),
            "axial_mm": float(est.axial_mm),
            "angle_deg": float(est.angle_deg),
            "force_n": float(est.force_n),
            "found": bool(est.found),
            "arc_error_mm": float(est.arc_mm) - arc_mm,
            "axial_error_mm": float(est.axial_mm) - axial_mm,
            "force_error_n": float(est.force_n) - force_n,
        }
    numbers = {
        "arc_mm": arc_mm,
        "axial_mm": axial_mm,
        "force_n": force_n,
        "seed": seed,
        "peak_element_n": float(result.corrected_n.max()),
        "estimates": estimates,
    }
    return numbers, result


def _tactile_readout(n: dict) -> str:
    rows = [
        [
            SCHEME_NAMES.get(s, s),
            f"{e['arc_mm']:.3f}",
            f"{e['axial_mm']:.3f}",
            f"{e['force_n']:.3f}",
            f"{e['arc_error_mm']:+.3f}",
            f"{e['axial_error_mm']:+.3f}",
        ]
        for s, e in n["estimates"].items()
    ]
    return (
        f"<b>true contact</b>: arc {n['arc_mm']:g} mm, axial {n['axial_mm']:g} mm, "
        f"{n['force_n']:g} N (read-out noise seed {n['seed']}; peak element "
        f"{n['peak_element_n']:.3f} N after correction, Sec. 4.2)"
        + _table(
            ["scheme", "arc (mm)", "axial (mm)", "force (N)", "arc error (mm)", "axial error (mm)"],
            rows,
        )
    )


def tactile_frame(
    arc_mm: float = 1.3, axial_mm: float = -0.7, force_n: float = 2.0, seed: int = 4
) -> Explorer:
    """Sec. 4.2: one line contact on the 8 x 8 array and where each scheme locates it.

    Sliders for the contact's position on the sensing layer (arc around the circumference,
    axial along the cylinder), its force and the read-out noise seed move the rendered frames
    (ideal, raw ADC counts, corrected: :func:`tactstiff.studies.tactile.tactile_frames`) and each
    scheme's estimate (:func:`tactstiff.tactile.locate` on the corrected frame, which is
    :func:`tactstiff.tactile.render_frame` with ``noise=True, rng=seed``).

    Parameters
    ----------
    arc_mm, axial_mm : float
        Contact position on the sensing layer, mm from the array centre, each within the
        array's edges (+-8 mm for the paper's 8 x 8 array at 2 mm; at least +-8 mm for the
        array of the setup in force, :func:`tactstiff.setup.current`).
    force_n : float
        Contact force, N, in [0.1, 8].
    seed : int
        Read-out noise seed, in [0, 100].

    Returns
    -------
    Explorer
        ``update(arc_mm=..., axial_mm=..., force_n=..., seed=...)`` returns the settings,
        ``peak_element_n`` and ``estimates``: per scheme (:data:`tactstiff.tactile.SCHEMES`) its
        ``arc_mm``, ``axial_mm``, ``angle_deg``, ``force_n`` (the frame's total), ``found`` and
        the errors ``arc_error_mm``, ``axial_error_mm``, ``force_error_n`` (estimate minus truth;
        NaN where not found).
    """
    array = current().tactile_array
    arc_edge = max(8.0, _mm(array.rows * array.pitch / 2))
    axial_edge = max(8.0, _mm(array.cols * array.pitch / 2))
    controls = (
        Control("arc_mm", "arc position (mm)", -arc_edge, arc_edge, 0.05),
        Control("axial_mm", "axial position (mm)", -axial_edge, axial_edge, 0.05),
        Control("force_n", "contact force (N)", 0.1, 8.0, 0.1),
        Control("seed", "noise seed", 0, 100, 1, integer=True),
    )
    values = {"arc_mm": arc_mm, "axial_mm": axial_mm, "force_n": force_n, "seed": seed}
    return Explorer("tactile_frame", controls, values, _tactile_numbers, _tactile_readout)


# --- Sec. 5.1-5.2: one grasp-lift-rotate trial, rerun live ----------------------------------------

GRASP_SCHEMES = ("none", "tactile_filtered", "tactile_interpolated", "model", "perfect")
"""The sensing schemes of the grasp explorer (:data:`tactstiff.simulation.SENSING`)."""


def _grasp_numbers(
    sensing: str, k_theta: float, tactile_rate_hz: float, seed: int, initial_tilt_deg: float
) -> tuple[dict, Any]:
    from .studies import simulation as study

    result = study.grasp_trial(sensing, k_theta, tactile_rate_hz, seed, initial_tilt_deg)
    s = result.summary
    bias, jitter = result.hold_error_deg
    numbers = {
        "sensing": sensing,
        "k_theta": k_theta,
        "tactile_rate_hz": tactile_rate_hz,
        "seed": seed,
        "initial_tilt_deg": float(s.initial_tilt_deg),
        "settled_tilt_deg": float(s.settled_tilt_deg),
        "lifted_error_deg": float(s.lifted_error_deg),
        "persistent_error_deg": float(s.persistent_error_deg),
        "hold_bias_deg": bias,
        "hold_jitter_deg": jitter,
        "tracking_rms_deg": float(s.tracking_rms_deg),
        "min_friction_margin": float(result.min_friction_margin),
        "diverged_s": float(result.diverged_s),
        "outcome": result.outcome,
        "outcome_detail": result.outcome_detail,
    }
    if result.outcome != "held":  # no hold numbers for a peg that was not held
        for key in ("persistent_error_deg", "hold_bias_deg", "hold_jitter_deg", "tracking_rms_deg"):
            numbers[key] = math.nan
    return numbers, result


def _grasp_readout(n: dict) -> str:
    rows = [
        ["tilt when the grasp closes (paper: 14)", f"{n['initial_tilt_deg']:.2f}"],
        ["tilt after the squeeze, before the lift", f"{n['settled_tilt_deg']:.2f}"],
        ["actual − calculated after the lift", f"{n['lifted_error_deg']:+.3f}"],
        ["actual − calculated at the end", f"{n['persistent_error_deg']:+.3f}"],
        ["actual − desired over the final hold: mean", f"{n['hold_bias_deg']:+.3f}"],
        ["actual − desired over the final hold: RMS jitter", f"{n['hold_jitter_deg']:.3f}"],
        ["RMS tracking error over the rotation", f"{n['tracking_rms_deg']:.3f}"],
    ]
    if n.get("outcome", "held") == "held":
        state = f"held; least friction-cone margin while carried {n['min_friction_margin']:.3f}"
    elif n["outcome"] == "diverged":
        state = f"<b>unstable</b>: the motion diverged at {n['diverged_s']:.2f} s (Sec. 5.2)"
    else:
        state = f"<b>{n['outcome']}</b>: {n['outcome_detail']} (no hold numbers)"
    return (
        f"<b>{n['sensing']}</b>, k_theta {n['k_theta']:g} N m/rad, "
        f"{n['tactile_rate_hz']:g} Hz, seed {n['seed']}; {state}"
        + _table(["Sec. 5.1 number", "degrees"], rows)
    )


def _tilt_slider_max() -> float:
    """Top of the grasp explorer's tilt slider, degrees: 20, or the friction bound (eqs 1-2)
    of the setup in force (:func:`tactstiff.setup.current`) plus 5 when that is larger
    (25.6 deg: 31 for a 0.8-friction hand)."""
    from .tactile.analysis import TILT_HALF_RANGE_DEG  # read now: the setup in force's

    return float(max(20.0, math.ceil(TILT_HALF_RANGE_DEG + 5.0)))


def grasp_trial(
    sensing: str = "tactile_filtered",
    k_theta: float | None = None,
    tactile_rate_hz: float | None = None,
    seed: int = 0,
    initial_tilt_deg: float = params.PAPER.initial_tilt_deg,
) -> Explorer:
    """Sec. 5.1-5.2: one grasp-lift-rotate trial (Figures 5 and 6), rerun on every move.

    The compiled simulation runs the 8.75 s scenario in a few milliseconds, so each slider
    move reruns the whole trial (:func:`tactstiff.studies.simulation.grasp_trial`): the
    sensing scheme (``none`` is Figure 5's rolling model, ``tactile_filtered`` Figure 6's
    scheme (a)), the rotational stiffness, the tactile update rate, the read-out noise seed and
    the tilt the grasp closes at.

    Parameters
    ----------
    sensing : str
        One of :data:`GRASP_SCHEMES`.
    k_theta : float, optional
        Rotational stiffness, N m/rad, in [0.01, 2] (beyond a scheme's limit at its rate the
        grasp goes unstable: Sec. 5.2); default: the setup in force
        (:func:`tactstiff.setup.current`), its ``k_theta_tactile`` (Figure 6's gain).
    tactile_rate_hz : float, optional
        Tactile update rate, Hz, in [5, 500]; default: the setup in force, its array's scan
        rate (the paper's 25).
    seed : int
        Read-out noise seed, in [0, 100].
    initial_tilt_deg : float
        Tilt when the grasp closes, degrees, from 0 to the larger of 20 and the configured
        hand's friction bound plus 5 (:func:`_tilt_slider_max`; default the paper's 14).

    Returns
    -------
    Explorer
        ``update(...)`` returns the settings and the trial's Sec. 5.1 numbers (degrees):
        ``initial_tilt_deg``, ``settled_tilt_deg``, ``lifted_error_deg``,
        ``persistent_error_deg``, ``hold_bias_deg``, ``hold_jitter_deg``, ``tracking_rms_deg``,
        ``min_friction_margin`` and ``diverged_s`` (inf unless the gain made the trial
        unstable; its numbers are then NaN).
    """
    s = current()
    k_theta = s.simulation.k_theta_tactile if k_theta is None else k_theta
    tactile_rate_hz = s.tactile_array.scan_rate if tactile_rate_hz is None else tactile_rate_hz
    controls = (
        Control("sensing", "sensing scheme", options=GRASP_SCHEMES),
        Control("k_theta", "rotational stiffness k_theta (N m/rad)", 0.01, 2.0, 0.01),
        Control(
            "tactile_rate_hz", "tactile update rate (Hz)", 5.0, 500.0, 5.0, readout_format=".0f"
        ),
        Control("seed", "noise seed", 0, 100, 1, integer=True),
        Control(
            "initial_tilt_deg", "tilt when the grasp closes (deg)", 0.0, _tilt_slider_max(), 0.5
        ),
    )
    values = {
        "sensing": sensing,
        "k_theta": k_theta,
        "tactile_rate_hz": tactile_rate_hz,
        "seed": seed,
        "initial_tilt_deg": initial_tilt_deg,
    }
    return Explorer("grasp_trial", controls, values, _grasp_numbers, _grasp_readout)
