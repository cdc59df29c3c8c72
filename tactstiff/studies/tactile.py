"""Sec. 4.2 studies: the tactile array, its frames and the localisation errors.

One function per output, each returning a frozen result (:class:`~.base.Result`):

* :func:`tactile_geometry`: the 8 x 8 array on the covered fingertip and a contact footprint;
* :func:`tactile_frames`: one contact seen as taxels (ideal, raw ADC, corrected) and where
  each localisation scheme puts it;
* :func:`tactile_bias`: the plain centroid's periodic bias on an infinite array, simulated and
  in closed form;
* :func:`tactile_error_position`: error of every scheme vs the true position
  (:func:`tactstiff.tactile.analysis.error_vs_position`);
* :func:`tactile_error_sweeps`: RMS arc error vs threshold, force and noise
  (:func:`tactstiff.tactile.analysis.error_sweeps`);
* :func:`tactile_schemes`: the scheme comparison table (RMS and a stated-percentile bound with
  its bootstrap interval, :func:`tactstiff.tactile.analysis.touch_error_bound`) against the
  Sec. 5.2 chamfer allowance.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from .. import insertion
from ..params import MM, PAPER
from ..setup import current
from ..tactile import analysis, localisation, sensor

if TYPE_CHECKING:
    from ..plots.style import Figure

BIAS_ROWS = 201
"""Rows of the long array of :func:`tactile_bias` (no edge effect near its centre)."""


def _element_grid(rows: int, cols: int) -> tuple[np.ndarray, np.ndarray]:
    """Row and column index of every element, ``(rows, cols)`` each (the CSV layout)."""
    return np.meshgrid(np.arange(rows), np.arange(cols), indexing="ij")


# --- geometry ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class TactileGeometry:
    """Sec. 4.2: the array on the semi-cylindrical fingertip, to scale, and a contact on it.

    Lengths in mm, angles in degrees.

    Attributes
    ----------
    row_arc_mm, col_axial_mm : numpy.ndarray
        Element-centre arc (rows, around the circumference) and axial position (columns),
        from the array centre, ``(rows,)`` and ``(cols,)``.
    row_angle_deg : numpy.ndarray
        Contact angle ``arc / R_s`` of each row centre, ``(rows,)``.
    row_edge_angle_deg : numpy.ndarray
        Angles of each row's two edges (centre -+ half a pitch), ``(rows, 2)``.
    core_radius_mm, sensor_radius_mm, contact_radius_mm : float
        Rigid core (12.7), sensing layer ``R_s`` (13.3) and cover surface (15.7) radii.
    pitch_mm : float
        Element pitch.
    tilt_deg : float
        Example face tilt ``xi`` (the paper's settled 6.5 deg), so the contact angle too.
    contact_arc_mm, contact_axial_mm : float
        The example contact on the sensing layer: arc ``R_s xi`` and axial position.
    force_n : float
        Its normal force (nominal 2 N).
    hertz_half_width_mm : float
        Hertz half-width ``b`` at that force.
    contact_length_mm : float
        Length ``L`` of the line contact along the axis.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec42_tactile_geometry"

    row_arc_mm: np.ndarray
    col_axial_mm: np.ndarray
    row_angle_deg: np.ndarray
    row_edge_angle_deg: np.ndarray
    core_radius_mm: float
    sensor_radius_mm: float
    contact_radius_mm: float
    pitch_mm: float
    tilt_deg: float
    contact_arc_mm: float
    contact_axial_mm: float
    force_n: float
    hertz_half_width_mm: float
    contact_length_mm: float
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """One row per element: ``row, col, arc_mm, axial_mm, angle_deg``."""
        rr, cc = _element_grid(self.row_arc_mm.size, self.col_axial_mm.size)
        return {
            "row": rr,
            "col": cc,
            "arc_mm": self.row_arc_mm[rr],
            "axial_mm": self.col_axial_mm[cc],
            "angle_deg": self.row_angle_deg[rr],
        }

    def plot(self, ax=None) -> Figure:
        """Draw it (:func:`tactstiff.plots.tactile.plot_tactile_geometry`)."""
        from ..plots.tactile import plot_tactile_geometry

        return plot_tactile_geometry(self, ax)


def tactile_geometry() -> TactileGeometry:
    """Sec. 4.2: the 8 x 8 array on the covered fingertip, and a 2 N contact at 6.5 deg.

    The face is tilted by the paper's settled tilt (:attr:`~tactstiff.params.PaperClaims.
    settled_tilt_deg`), so it touches at contact angle ``xi``, arc ``R_s xi`` on the sensing
    layer (:func:`~tactstiff.tactile.sensor.angle_to_arc_mm`), axial 0.6 mm; the footprint
    is the Hertz half-width of the nominal force times the contact length.
    """
    s = current()
    tip, model = s.fingertip, s.tactile_model
    rows_mm, cols_mm = sensor.element_centres_mm()
    r_core, r_s, r_c = (
        tip.core_radius / MM,
        tip.sensor_radius / MM,
        tip.contact_radius / MM,
    )
    pitch = s.tactile_array.pitch / MM
    xi = PAPER.settled_tilt_deg  # the paper's example tilt on any hand (documented)
    edges = np.stack([rows_mm - pitch / 2, rows_mm + pitch / 2], axis=1)
    force = model.nominal_force
    return TactileGeometry(
        row_arc_mm=rows_mm,
        col_axial_mm=cols_mm,
        row_angle_deg=sensor.arc_to_angle_deg(rows_mm),
        row_edge_angle_deg=sensor.arc_to_angle_deg(edges),
        core_radius_mm=r_core,
        sensor_radius_mm=r_s,
        contact_radius_mm=r_c,
        pitch_mm=pitch,
        tilt_deg=xi,
        contact_arc_mm=float(sensor.angle_to_arc_mm(xi)),
        contact_axial_mm=0.6,
        force_n=force,
        hertz_half_width_mm=float(sensor.hertz_half_width_mm(force)),
        contact_length_mm=model.contact_length / MM,
        parameters={
            "sensor_radius_mm": r_s,
            "contact_radius_mm": r_c,
            "pitch_mm": pitch,
            "example_tilt_deg": xi,
            "section": "Sec. 4.2",
        },
    )


# --- frames -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class TactileFrames:
    """Sec. 4.2: one line contact seen as taxels, and each scheme's estimate of it.

    Attributes
    ----------
    arc_mm, axial_mm : float
        True contact position on the sensing layer, mm from the array centre.
    force_n : float
        Contact force, N.
    seed : int
        Seed of the read-out noise.
    row_arc_mm, col_axial_mm : numpy.ndarray
        Element-centre positions, mm, ``(rows,)`` and ``(cols,)``.
    ideal_n : numpy.ndarray
        Noiseless element forces, N, ``(rows, cols)`` (:func:`~tactstiff.tactile.render_frame`).
    raw_counts : numpy.ndarray
        ADC reading of finger 1's sensor, counts (gain/offset spread, noise, quantisation).
    corrected_n : numpy.ndarray
        After the two-load gain and offset correction, N: the frame the schemes locate.
    estimates : mapping of str to ContactEstimate
        Each scheme of :data:`~tactstiff.tactile.SCHEMES` applied to ``corrected_n``.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec42_tactile_frames"

    arc_mm: float
    axial_mm: float
    force_n: float
    seed: int
    row_arc_mm: np.ndarray
    col_axial_mm: np.ndarray
    ideal_n: np.ndarray
    raw_counts: np.ndarray
    corrected_n: np.ndarray
    estimates: Mapping[str, localisation.ContactEstimate]
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """One row per element: position and the ideal, raw and corrected readings."""
        rr, cc = _element_grid(self.row_arc_mm.size, self.col_axial_mm.size)
        return {
            "row": rr,
            "col": cc,
            "arc_mm": self.row_arc_mm[rr],
            "axial_mm": self.col_axial_mm[cc],
            "ideal_n": self.ideal_n,
            "raw_counts": self.raw_counts,
            "corrected_n": self.corrected_n,
        }

    def plot(self, ax=None, *, close: bool = False) -> Figure:
        """Draw it (:func:`tactstiff.plots.tactile.plot_tactile_frames`); ``close`` detaches
        the figure from pyplot (an explorer's panel shows it itself)."""
        from ..plots.tactile import plot_tactile_frames

        return plot_tactile_frames(self, ax, close=close)


def tactile_frames(
    arc_mm: float = 1.3, axial_mm: float = -0.7, force_n: float = 2.0, seed: int = 4
) -> TactileFrames:
    """Sec. 4.2: ideal element forces, raw ADC counts and the corrected frame of one contact.

    Finger 1's sensor (:func:`~tactstiff.tactile.default_sensor`) reads the noiseless frame
    with read-out noise seeded ``seed``; the paper's gain and offset correction gives the
    frame every scheme locates.

    Parameters
    ----------
    arc_mm, axial_mm : float
        Contact position on the sensing layer, mm from the array centre.
    force_n : float
        Contact force, N.
    seed : int
        Read-out noise seed.
    """
    finger_1 = sensor.default_sensor(1)
    ideal = sensor.render_frame(arc_mm, axial_mm, force_n, noise=False)
    raw = sensor.read_raw(ideal, finger_1, rng=seed)
    corrected = sensor.correct(raw, finger_1)
    rows_mm, cols_mm = sensor.element_centres_mm()
    return TactileFrames(
        arc_mm=arc_mm,
        axial_mm=axial_mm,
        force_n=force_n,
        seed=seed,
        row_arc_mm=rows_mm,
        col_axial_mm=cols_mm,
        ideal_n=ideal,
        raw_counts=raw,
        corrected_n=corrected,
        estimates={s: localisation.locate(corrected, s) for s in localisation.SCHEMES},
        parameters={
            "arc_mm": arc_mm,
            "axial_mm": axial_mm,
            "force_n": force_n,
            "seed": seed,
            "sensor": "default_sensor(1)",
        },
    )


# --- centroid bias ----------------------------------------------------------------------------


@dataclass(frozen=True)
class TactileBias:
    """Sec. 4.2: periodic plain-centroid bias on an infinite array, model vs closed form.

    Biases in mm; case ``k`` is row ``k`` of every ``(cases, ...)`` array.

    Attributes
    ----------
    cases : tuple of str
        ``point sampling, line load``; ``2 mm elements, line load``; ``2 mm elements, 2 N
        Hertz contact``.
    force_n : tuple of float
        Force of each case, N (1e-6 N: a line load).
    point_sampling : tuple of bool
        Whether the elements read the stress at their centre.
    offset_mm : numpy.ndarray
        Offsets from an element centre where the model is rendered, ``(41,)``.
    model_bias_mm : numpy.ndarray
        Simulated bias (:func:`~tactstiff.tactile.analysis.centroid_bias_model`),
        ``(cases, 41)``.
    closed_form_mm : numpy.ndarray
        Closed form (:func:`~tactstiff.tactile.centroid_bias_closed_form`) at ``offset_mm``.
    dense_offset_mm : numpy.ndarray
        Finer offsets for the closed-form curve, ``(401,)``.
    dense_closed_form_mm : numpy.ndarray
        Closed form at ``dense_offset_mm``, ``(cases, 401)``.
    amplitude_mm : numpy.ndarray
        Largest ``|closed form|`` on the dense grid per case, ``(cases,)``.
    cover_thickness_mm, pitch_mm : float
        Depth ``z`` of the sensing layer and the element pitch ``p``.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec42_tactile_bias"

    cases: tuple[str, ...]
    force_n: tuple[float, ...]
    point_sampling: tuple[bool, ...]
    offset_mm: np.ndarray
    model_bias_mm: np.ndarray
    closed_form_mm: np.ndarray
    dense_offset_mm: np.ndarray
    dense_closed_form_mm: np.ndarray
    amplitude_mm: np.ndarray
    cover_thickness_mm: float
    pitch_mm: float
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """One row per (case, offset): model and closed-form bias in micrometres."""
        columns: dict[str, list[Any]] = {
            "case": [],
            "offset_mm": [],
            "model_bias_um": [],
            "closed_form_um": [],
        }
        for k, label in enumerate(self.cases):
            columns["case"] += [label] * self.offset_mm.size
            columns["offset_mm"] += list(self.offset_mm)
            columns["model_bias_um"] += list(self.model_bias_mm[k] * 1e3)
            columns["closed_form_um"] += list(self.closed_form_mm[k] * 1e3)
        return columns

    def plot(self, ax=None) -> Figure:
        """Draw it (:func:`tactstiff.plots.tactile.plot_tactile_bias`)."""
        from ..plots.tactile import plot_tactile_bias

        return plot_tactile_bias(self, ax)


def tactile_bias() -> TactileBias:
    """Sec. 4.2: the plain centroid's periodic bias, simulated and in closed form.

    ``-(4 pi z^2/p) exp(-2 pi z/p) sin(2 pi x0/p)`` holds for point sampling of a line load;
    elements integrating over the full pitch null the kernel's first harmonic and leave
    ``-(p/pi)(1 + 2 pi z/p) exp(-2 pi z/p) sin``; the nominal force's Hertz width (2 N:
    the paper's) shrinks (and flips) it
    further. Model: a 201-row array (no edge effect), noiseless
    (:func:`~tactstiff.tactile.analysis.centroid_bias_model`).
    """
    s = current()
    pitch, force = s.tactile_array.pitch / MM, s.tactile_model.nominal_force
    cover = s.fingertip.cover_thickness / MM
    cases = (
        ("point sampling, line load", 1e-6, True),
        (f"{pitch:g} mm elements, line load", 1e-6, False),
        (f"{pitch:g} mm elements, {force:g} N Hertz contact", force, False),
    )
    x0 = np.linspace(-1.0, 1.0, 41)
    xs = np.linspace(-1.0, 1.0, 401)
    model, closed, dense = [], [], []
    for _, force, point in cases:
        model.append(analysis.centroid_bias_model(x0, force, point_sampling=point, rows=BIAS_ROWS))
        dense.append(analysis.centroid_bias_closed_form(xs, force, point_sampling=point))
        closed.append(analysis.centroid_bias_closed_form(x0, force, point_sampling=point))
    dense_closed = np.array(dense)
    return TactileBias(
        cases=tuple(label for label, _, _ in cases),
        force_n=tuple(force for _, force, _ in cases),
        point_sampling=tuple(point for _, _, point in cases),
        offset_mm=x0,
        model_bias_mm=np.array(model),
        closed_form_mm=np.array(closed),
        dense_offset_mm=xs,
        dense_closed_form_mm=dense_closed,
        amplitude_mm=np.abs(dense_closed).max(axis=1),
        cover_thickness_mm=cover,
        pitch_mm=pitch,
        parameters={
            "rows": BIAS_ROWS,
            "z_mm": cover,
            "pitch_mm": pitch,
            "noise": False,
        },
    )


# --- error vs position ------------------------------------------------------------------------


@dataclass(frozen=True)
class TactileErrorPosition:
    """Sec. 4.2: localisation error per scheme vs true position, across and past the array.

    Attributes
    ----------
    position_mm : numpy.ndarray
        True position along the swept coordinate, mm, ``(P,)``.
    sweeps : tuple of str
        ``("arc", "axial")``: the arc sweep (axial 0.3 mm) and the axial sweep (arc 0.3 mm).
    schemes : tuple of str
        Labels of :data:`~tactstiff.tactile.COMPARED`.
    noiseless_error_mm : numpy.ndarray
        Estimate minus truth, noiseless frames, mm, ``(sweeps, schemes, P)``.
    noisy_rms_mm : numpy.ndarray
        RMS error over ``n_noisy`` noisy frames per position, mm, same shape.
    table_half_range_mm : mapping of str to float
        The ranges of :func:`~tactstiff.tactile.random_contacts` (the scheme table's
        contacts) per sweep: arc +-6, axial +-2 mm.
    force_n : float
        Contact force, N.
    n_noisy : int
        Noisy frames per position.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec42_tactile_error_position"

    position_mm: np.ndarray
    sweeps: tuple[str, ...]
    schemes: tuple[str, ...]
    noiseless_error_mm: np.ndarray
    noisy_rms_mm: np.ndarray
    table_half_range_mm: Mapping[str, float]
    force_n: float
    n_noisy: int
    parameters: dict
    array_half_extent_mm: tuple[float, float] = (8.0, 8.0)

    def columns(self) -> dict[str, Sequence]:
        """One row per (sweep, scheme, position): noiseless error and noisy RMS, mm."""
        columns: dict[str, list[Any]] = {
            "sweep": [],
            "scheme": [],
            "position_mm": [],
            "noiseless_error_mm": [],
            "noisy_rms_mm": [],
        }
        pos = self.position_mm
        for i, sweep in enumerate(self.sweeps):
            for j, label in enumerate(self.schemes):
                columns["position_mm"] += list(pos)
                columns["noiseless_error_mm"] += list(self.noiseless_error_mm[i, j])
                columns["noisy_rms_mm"] += list(self.noisy_rms_mm[i, j])
                columns["sweep"] += [sweep] * pos.size
                columns["scheme"] += [label] * pos.size
        return columns

    def plot(self, ax=None) -> Figure:
        """Draw it (:func:`tactstiff.plots.tactile.plot_tactile_error_position`)."""
        from ..plots.tactile import plot_tactile_error_position

        return plot_tactile_error_position(self, ax)


def tactile_error_position(n_noisy: int = 300, seed: int = 0) -> TactileErrorPosition:
    """Sec. 4.2: error of every scheme vs true position (:func:`~tactstiff.tactile.analysis.
    error_vs_position`), nominal force, ``n_noisy`` noisy frames per position (seed ``seed``).
    """
    array = current().tactile_array
    errors = analysis.error_vs_position(n_noisy, seed)
    return TactileErrorPosition(
        position_mm=errors.position_mm,
        sweeps=errors.sweeps,
        schemes=errors.schemes,
        noiseless_error_mm=errors.noiseless_error_mm,
        noisy_rms_mm=errors.noisy_rms_mm,
        table_half_range_mm={
            "arc": analysis.ARC_HALF_RANGE_MM,
            "axial": analysis.AXIAL_HALF_RANGE_MM,
        },
        force_n=errors.force_n,
        n_noisy=errors.n_noisy,
        parameters={"force_n": errors.force_n, "n_noisy": n_noisy, "seed": seed},
        array_half_extent_mm=(
            array.rows * array.pitch / MM / 2,
            array.cols * array.pitch / MM / 2,
        ),
    )


# --- error vs threshold, force and noise ------------------------------------------------------


@dataclass(frozen=True)
class TactileErrorSweeps:
    """Sec. 4.2: noisy RMS arc error per scheme vs threshold, grasp force and noise level.

    Attributes
    ----------
    threshold : numpy.ndarray
        Thresholds, fraction of the peak element, ``(T,)``.
    threshold_schemes : tuple of str
        Rows of ``threshold_rms_mm``: threshold subtracted, not subtracted.
    threshold_rms_mm : numpy.ndarray
        RMS arc error, mm, ``(2, T)``.
    default_threshold : float
        The model's (paper's) threshold, 0.3.
    schemes : tuple of str
        Labels of :data:`~tactstiff.tactile.COMPARED` (rows of the next two arrays).
    force_n : numpy.ndarray
        Contact forces, N, ``(F,)``.
    force_rms_mm : numpy.ndarray
        RMS arc error, mm, ``(schemes, F)``.
    hertz_half_width_mm : numpy.ndarray
        Hertz half-width ``b`` at each force, mm, ``(F,)``.
    noise_counts : numpy.ndarray
        Read-out noise levels, ADC counts rms, ``(L,)``.
    noise_rms_mm : numpy.ndarray
        RMS arc error, mm, ``(schemes, L)``.
    newton_per_count : float
        Element force of one ADC count, N (the noise axis in force units).
    n : int
        Number of contacts.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec42_tactile_error_sweeps"

    threshold: np.ndarray
    threshold_schemes: tuple[str, ...]
    threshold_rms_mm: np.ndarray
    default_threshold: float
    schemes: tuple[str, ...]
    force_n: np.ndarray
    force_rms_mm: np.ndarray
    hertz_half_width_mm: np.ndarray
    noise_counts: np.ndarray
    noise_rms_mm: np.ndarray
    newton_per_count: float
    n: int
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """One row per (sweep, x, scheme): ``sweep, x, scheme, rms_arc_mm``."""
        columns: dict[str, list[Any]] = {"sweep": [], "x": [], "scheme": [], "rms_arc_mm": []}

        def record(sweep: str, x: np.ndarray, label: str, values: np.ndarray) -> None:
            columns["sweep"] += [sweep] * len(x)
            columns["x"] += list(x)
            columns["scheme"] += [label] * len(x)
            columns["rms_arc_mm"] += list(values)

        for label, values in zip(self.threshold_schemes, self.threshold_rms_mm, strict=True):
            record("threshold", self.threshold, label, values)
        for k, label in enumerate(self.schemes):
            record("force_n", self.force_n, label, self.force_rms_mm[k])
            record("noise_counts", self.noise_counts, label, self.noise_rms_mm[k])
        return columns

    def plot(self, ax=None) -> Figure:
        """Draw it (:func:`tactstiff.plots.tactile.plot_tactile_error_sweeps`)."""
        from ..plots.tactile import plot_tactile_error_sweeps

        return plot_tactile_error_sweeps(self, ax)


def tactile_error_sweeps(n: int = 3000, seed: int = 0) -> TactileErrorSweeps:
    """Sec. 4.2: RMS arc error vs threshold, force and noise over ``n`` contacts
    (:func:`~tactstiff.tactile.analysis.error_sweeps`; arc +-6 mm, axial +-2 mm; nominal 2 N,
    1 count rms noise unless swept).
    """
    sweeps = analysis.error_sweeps(n, seed)
    return TactileErrorSweeps(
        threshold=sweeps.threshold,
        threshold_schemes=sweeps.threshold_schemes,
        threshold_rms_mm=sweeps.threshold_rms_mm,
        default_threshold=sweeps.default_threshold,
        schemes=sweeps.schemes,
        force_n=sweeps.force_n,
        force_rms_mm=sweeps.force_rms_mm,
        hertz_half_width_mm=sweeps.hertz_half_width_mm,
        noise_counts=sweeps.noise_counts,
        noise_rms_mm=sweeps.noise_rms_mm,
        newton_per_count=1 / current().tactile_model.counts_per_newton,
        n=sweeps.n,
        parameters={
            "n": n,
            "seed": seed,
            "arc_half_range_mm": analysis.ARC_HALF_RANGE_MM,
            "axial_half_range_mm": analysis.AXIAL_HALF_RANGE_MM,
        },
    )


# --- scheme comparison ------------------------------------------------------------------------


SCHEME_COLUMNS = (
    "scheme",
    "noise",
    "rms_arc_mm",
    "bound_arc_mm",
    "bound_arc_low_mm",
    "bound_arc_high_mm",
    "rms_axial_mm",
    "bound_axial_mm",
    "bound_axial_low_mm",
    "bound_axial_high_mm",
    "rms_tilt_deg",
    "bound_tilt_deg",
    "bound_tilt_low_deg",
    "bound_tilt_high_deg",
    "found_fraction",
)
"""Columns of the scheme table: RMS and bound (the stated percentile of the error's magnitude,
:func:`~tactstiff.tactile.analysis.touch_error_bound`, with its 95 % bootstrap interval)."""


@dataclass(frozen=True)
class TactileSchemes:
    """Sec. 4.2: the schemes compared, RMS and bound of the arc and tilt error, noise off and on.

    The bound is a stated percentile of ``|error|`` with its 95 % bootstrap interval
    (:func:`~tactstiff.tactile.analysis.touch_error_bound`, the function the insertion budget
    uses for the touch error), not the largest of the draws.

    Attributes
    ----------
    table : mapping of str to list
        Columns :data:`SCHEME_COLUMNS`, one row per (noise, scheme); the RMS columns are those
        of :func:`~tactstiff.tactile.scheme_comparison`.
    schemes : tuple of str
        Labels of :data:`~tactstiff.tactile.COMPARED`, the order of each noise block.
    percentile : float
        The percentile of the bound columns (99.73, the budget's coverage).
    tilt_allowance_deg : float
        Tilt whose tip error uses up the chamfer allowance (Sec. 5.2):
        ``asin((w + (D - d)/2) / L)``.
    tilt_allowance_arc_mm : float
        That tilt as arc on the sensing layer, ``R_s xi``, mm.
    n : int
        Contacts (and grasps) per scheme.
    tilt_half_range_deg : float
        The grasps' tilts are uniform in +- this, degrees.
    force_n : float
        Contact force, N.
    array_shape : tuple of int
        Rows and columns of the array.
    cover_thickness_mm : float
        Depth ``z`` of the sensing layer, mm.
    parameters : dict
        The JSON sidecar.
    """

    stem: ClassVar[str] = "sec42_tactile_schemes"

    table: Mapping[str, list]
    schemes: tuple[str, ...]
    percentile: float
    tilt_allowance_deg: float
    tilt_allowance_arc_mm: float
    n: int
    tilt_half_range_deg: float
    force_n: float
    array_shape: tuple[int, int]
    cover_thickness_mm: float
    parameters: dict

    def columns(self) -> dict[str, Sequence]:
        """The scheme comparison table."""
        return {key: list(values) for key, values in self.table.items()}

    def plot(self, ax=None) -> Figure:
        """Draw it (:func:`tactstiff.plots.tactile.plot_tactile_schemes`)."""
        from ..plots.tactile import plot_tactile_schemes

        return plot_tactile_schemes(self, ax)


def chamfer_tilt_allowance_deg() -> float:
    """Tilt whose tip error uses up the chamfer allowance, degrees (Sec. 5.2).

    The chamfer allowance ``w + (D - d) / 2`` (:func:`tactstiff.insertion.chamfer_allowance`
    of the peg in force) over the insertion task's lever arm, both of the setup in force
    (:func:`tactstiff.setup.current`; :func:`tactstiff.insertion.tilt_for_tip_error`).
    """
    s = current()
    peg = s.peg
    allowance = insertion.chamfer_allowance(peg.chamfer, peg.diameter, peg.clearance)
    return float(insertion.tilt_for_tip_error(allowance, s.insertion.lever_arm))


def _scheme_table(n: int, seed: int, percentile: float) -> dict[str, list]:
    """The scheme comparison with bounds: the contacts, noise and grasps of
    :func:`~tactstiff.tactile.scheme_comparison` (same seeds, so the same RMS columns), each
    error's per-sample values bounded by :func:`~tactstiff.tactile.analysis.touch_error_bound`
    (the arc and axial bounds in mm: the bound is a percentile, it keeps the unit)."""
    gen = sensor.as_generator(seed)
    arc, axial, force = analysis.random_contacts(n, gen)
    seeds = [int(s) for s in gen.integers(0, 2**32, size=2)]
    frames = {
        False: sensor.render_frame(arc, axial, force, noise=False),
        True: sensor.render_frame(arc, axial, force, noise=True, rng=seeds[0]),
    }
    table: dict[str, list] = {key: [] for key in SCHEME_COLUMNS}

    def record(key: str, errors: np.ndarray, unit: str) -> None:
        ok = errors[np.isfinite(errors)]
        bound = analysis.touch_error_bound(ok, percentile=percentile)
        table[f"rms_{key}_{unit}"].append(float(np.sqrt(np.mean(ok**2))))
        table[f"bound_{key}_{unit}"].append(bound.value_deg)
        table[f"bound_{key}_low_{unit}"].append(bound.ci_deg[0])
        table[f"bound_{key}_high_{unit}"].append(bound.ci_deg[1])

    for noisy in (False, True):
        for label, scheme, kwargs in analysis.COMPARED:
            est = localisation.locate(frames[noisy], scheme, **kwargs)
            tilt = analysis.orientation_error_from_touch(scheme, noisy, n, seeds[1], **kwargs)
            table["scheme"].append(label)
            table["noise"].append(noisy)
            record("arc", est.arc_mm - arc, "mm")
            record("axial", est.axial_mm - axial, "mm")
            record("tilt", tilt.errors_deg, "deg")
            table["found_fraction"].append(float(np.mean(est.found)))
    return table


def tactile_schemes(
    n: int = 4000, seed: int = 0, percentile: float = analysis.TOUCH_BOUND_PERCENTILE
) -> TactileSchemes:
    """Sec. 4.2: the scheme comparison (the contacts, noise and grasps of
    :func:`~tactstiff.tactile.scheme_comparison`: arc +-6 mm, axial +-2 mm; tilt from both
    fingers over +-10 deg), each error's RMS and its bound, the ``percentile``-th percentile
    of ``|error|`` with a 95 % bootstrap interval
    (:func:`~tactstiff.tactile.analysis.touch_error_bound`; 99.73, the insertion budget's
    coverage), against the Sec. 5.2 chamfer allowance.
    """
    s = current()
    array = s.tactile_array
    allow = chamfer_tilt_allowance_deg()
    return TactileSchemes(
        table=_scheme_table(n, seed, percentile),
        schemes=tuple(label for label, _, _ in analysis.COMPARED),
        percentile=float(percentile),
        tilt_allowance_deg=allow,
        tilt_allowance_arc_mm=float(sensor.angle_to_arc_mm(allow)),
        n=n,
        tilt_half_range_deg=analysis.TILT_HALF_RANGE_DEG,
        force_n=s.tactile_model.nominal_force,
        array_shape=(array.rows, array.cols),
        cover_thickness_mm=s.fingertip.cover_thickness / MM,
        parameters={
            "n": n,
            "seed": seed,
            "percentile": float(percentile),
            "bound": "percentile of |error|, 95 % bootstrap interval "
            "(tactile.analysis.touch_error_bound, 2000 resamples, seed 0)",
            "arc_half_range_mm": analysis.ARC_HALF_RANGE_MM,
            "axial_half_range_mm": analysis.AXIAL_HALF_RANGE_MM,
            "tilt_half_range_deg": analysis.TILT_HALF_RANGE_DEG,
        },
    )
