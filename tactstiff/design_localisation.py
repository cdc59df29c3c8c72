"""A tactile-array design's geometry and localisation (Sec. 4.2, Sec. 5.2).

The square the arrays cover (:func:`coverage_mm`) and the contacts they are judged on
(:func:`contact_half_range_mm`); an ``n_rows x n_cols`` design's array (:func:`design_array`)
and read-out model (:func:`sensor_model`, with the electronics assumption it rests on,
:func:`electronics_sensitivity`); its seeds (:func:`evaluation_seeds`), its own threshold
(:func:`calibrated_threshold`), its arc error over random contacts (:func:`localisation`) and
the tilt error that gives from touch (:func:`touch_tilt_deg`, Sec. 3.3). Every parameter is
read from the setup in force at call time (:func:`tactstiff.setup.current`); the study that
uses these is :mod:`tactstiff.design`.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from . import validation as v
from .params import MM, TACTILE_ARRAY, TactileArray, TactileModel
from .setup import current, per_setup
from .sweep import point_seed

COVERAGE_MM = TACTILE_ARRAY.rows * TACTILE_ARRAY.pitch / MM
"""Side of the square the paper's array covers, mm (8 x 2 mm = 16 mm); the study uses the
setup in force's, :func:`coverage_mm`."""


def coverage_mm() -> float:
    """Side of the square the arrays cover, mm: the configured array's rows x pitch (the
    paper's 8 x 2 mm = 16 mm, :data:`COVERAGE_MM`), of the setup in force
    (:func:`tactstiff.setup.current`)."""
    array = current().tactile_array
    return array.rows * array.pitch / MM


def contact_half_range_mm() -> float:
    """Half range of the contacts about the centre, mm: ``coverage_mm() / 2 - 2`` (+-6 mm
    for the paper's 16 mm), half the coarsest pitch (4 mm, the 4 x 4 array) in from the edge,
    so every design is judged on the same contacts."""
    return coverage_mm() / 2 - 2.0


CONTACTS = 200
"""Random contacts per design point for the localisation error."""

SEEDS = 32
"""Seeds (sensor pattern, contacts, noise and grasps) per array."""

CONFIDENCE = 0.95
"""Level of every interval of the design study."""


def design_array(n_rows: int, n_cols: int) -> TactileArray:
    """The array of ``n_rows x n_cols`` square elements whose longer side spans
    :func:`coverage_mm`: one pitch ``coverage_mm() / max(rows, cols)``, so a non-square array
    covers ``rows x pitch`` by ``cols x pitch`` (an 8 x 4 array 16 x 8 mm); the other
    fields are the configured array's."""
    pitch = coverage_mm() / max(n_rows, n_cols) * MM
    return replace(current().tactile_array, rows=n_rows, cols=n_cols, pitch=pitch)


def sensor_model(n_rows: int, n_cols: int, electronics_scale: str = "pressure") -> TactileModel:
    """The read-out of an ``n_rows x n_cols`` design: elements that fill the pitch.

    *Assumed*: each element is as wide as the pitch, as the paper's 2 mm elements at 2 mm
    pitch are (no overlap below 2 mm, no dead band above). Its electronics either keep the
    paper's full-scale *pressure* (``"pressure"``, default: the gain is set so that an element
    reaches ADC full scale at the paper's 1 N per 4 mm^2, so the full-scale, calibration and
    detection forces scale with the element's area and the 1-count noise stays the same
    fraction of the signal), or the paper's per-element *force* scale (``"force"``: counts per
    newton unchanged, so a finer array's smaller elements read less over the same noise; from
    24 x 24 the peak element falls below the 0.04 N detection force and the contact is lost).
    :func:`localisation` compares both (the sensitivity of the design answer to it). The
    reference element is the sensor model of the setup in force
    (:func:`tactstiff.setup.current`; the paper's 2 mm element by default).

    Parameters
    ----------
    n_rows, n_cols : int
        Elements of the array over :func:`coverage_mm`.
    electronics_scale : {"pressure", "force"}
        What the element electronics keep from the paper's array.

    Returns
    -------
    tactstiff.params.TactileModel
    """
    if electronics_scale not in ELECTRONICS_SCALES:
        raise ValueError(
            f"electronics_scale must be one of {ELECTRONICS_SCALES} "
            f"(got {v.show(electronics_scale)})"
        )
    pitch = design_array(n_rows, n_cols).pitch
    base = current().tactile_model
    model = replace(base, element_width=pitch)
    if electronics_scale == "force":
        return model
    area = (pitch / base.element_width) ** 2
    return replace(
        model,
        full_scale_force=base.full_scale_force * area,
        calibration_force=base.calibration_force * area,
        detection_force=base.detection_force * area,
    )


ELECTRONICS_SCALES = ("pressure", "force")
"""What a design's element electronics keep from the paper's array (:func:`sensor_model`)."""


def evaluation_seeds(n_rows: int, n_cols: int) -> tuple[int, ...]:
    """The :data:`SEEDS` localisation seeds of an array (from its geometry alone)."""
    geometry = {"rows": n_rows, "cols": n_cols}
    return tuple(point_seed(geometry, salt=r) for r in range(SEEDS))


THRESHOLDS = tuple(round(0.05 * k, 2) for k in range(1, 13))
"""Thresholds (fractions of the peak element) a design's calibration chooses from: 0.05-0.6."""

CALIBRATION_SEEDS = 16
"""Seeds of a design's threshold calibration (contacts, pattern and noise of their own)."""


def _calibration_seeds(n_rows: int, n_cols: int) -> tuple[int, ...]:
    """Seeds of the threshold calibration: disjoint from the evaluation seeds
    (:func:`evaluation_seeds`)."""
    geometry = {"rows": n_rows, "cols": n_cols, "use": "threshold calibration"}
    return tuple(point_seed(geometry, salt=r) for r in range(CALIBRATION_SEEDS))


@per_setup
def calibrated_threshold(n_rows: int, n_cols: int) -> float:
    """The thresholded centroid's threshold of an ``n_rows x n_cols`` design (Sec. 4.2).

    The rule, the same for every design: of :data:`THRESHOLDS`, the one with the smallest
    arc RMS error (mean over :data:`CALIBRATION_SEEDS` calibration seeds of
    :func:`localisation`'s contacts, sensor patterns and noise, drawn apart from the
    evaluation seeds) at the design's pitch. The paper's 0.3 was chosen for its 2 mm array
    (chapter 03); a coarser array keeps more of its few elements with a lower threshold, so
    each design is judged at its own best rather than at the 2 mm array's.

    Parameters
    ----------
    n_rows, n_cols : int
        Elements of the array, 2..64.

    Returns
    -------
    float
        The threshold, a fraction of the frame's peak element.
    """
    from .codegen import disk_cached
    from .io import read_npz, write_npz

    n_rows, n_cols = v.integer("n_rows", n_rows, 2, 64), v.integer("n_cols", n_cols, 2, 64)

    def compute() -> float:
        seeds = _calibration_seeds(n_rows, n_cols)
        rms = []
        for t in THRESHOLDS:
            errors = [seed_errors(n_rows, n_cols, q, threshold=t)[0] for q in seeds]
            rms.append(np.nanmean(errors) if np.isfinite(errors).any() else math.inf)
        return float(THRESHOLDS[int(np.argmin(rms))])

    return disk_cached(
        "calibrated-threshold",
        compute,
        lambda path, t: write_npz(path, threshold=np.array([t])),
        lambda path: float(read_npz(path)["threshold"][0]),
        n_rows,
        n_cols,
    )


@per_setup
def seed_errors(
    n_rows: int,
    n_cols: int,
    seed: int,
    electronics_scale: str = "pressure",
    threshold: float | None = None,
) -> tuple[float, float, float]:
    """(RMS, 95th percentile of ``|arc error|`` in mm, found fraction) of one seed, at the
    given threshold (default the configured sensor's)."""
    from .tactile import locate, make_sensor, render_frame

    array, model = design_array(n_rows, n_cols), sensor_model(n_rows, n_cols, electronics_scale)
    if threshold is not None:
        model = replace(model, threshold=threshold)
    rng = np.random.default_rng(seed)
    half = contact_half_range_mm()
    arc = rng.uniform(-half, half, CONTACTS)
    axial = rng.uniform(-half, half, CONTACTS)
    sensor = make_sensor(rng, model=model, array=array)
    frames = render_frame(
        arc, axial, model.nominal_force, rng=rng, sensor=sensor, model=model, array=array
    )
    est = locate(frames, "thresholded_centroid", model=model, array=array)
    found = np.asarray(est.found, dtype=bool)
    if not found.any():  # every contact lost (only with electronics_scale="force")
        return math.nan, math.nan, 0.0
    err = np.abs(np.asarray(est.arc_mm)[found] - arc[found])
    return float(np.sqrt(np.mean(err**2))), float(np.percentile(err, 95)), float(found.mean())


def electronics_sensitivity(
    sizes: tuple[int, ...] = (4, 8, 16, 24, 32), seeds: int = 8
) -> dict[str, np.ndarray]:
    """How the design's localisation depends on the element electronics (:func:`sensor_model`).

    For square arrays of ``sizes`` elements per side: the arc RMS error (mean over the first
    ``seeds`` seeds of :func:`localisation`, mm, over the contacts found) and the fraction of
    contacts found, with the full-scale pressure kept (the design study's assumption) and with
    the paper's per-element force scale.

    Parameters
    ----------
    sizes : tuple of int
        Elements per side, 2..64.
    seeds : int
        Seeds per array, 1..:data:`SEEDS`.

    Returns
    -------
    dict of numpy.ndarray
        ``n``, ``arc_rms_pressure_mm``, ``found_pressure``, ``arc_rms_force_mm``,
        ``found_force`` (NaN RMS where no contact is found).
    """
    sizes = tuple(v.integer("sizes", n, 2, 64) for n in sizes)
    seeds = v.integer("seeds", seeds, 1, SEEDS)
    out: dict[str, list] = {"n": list(sizes)}
    for scale in ELECTRONICS_SCALES:
        rows = [
            np.array([seed_errors(n, n, q, scale) for q in evaluation_seeds(n, n)[:seeds]])
            for n in sizes
        ]
        out[f"arc_rms_{scale}_mm"] = [
            float(np.mean(r[r[:, 2] > 0, 0])) if (r[:, 2] > 0).any() else math.nan for r in rows
        ]
        out[f"found_{scale}"] = [float(r[:, 2].mean()) for r in rows]
    return {k: np.asarray(x) for k, x in out.items()}


@per_setup
def localisation(
    n_rows: int, n_cols: int, seeds: tuple[int, ...], threshold: float | None = None
) -> dict[str, float]:
    """Arc error of the thresholded centroid on an ``n_rows x n_cols`` array, mm (Sec. 4.2).

    Per seed: :data:`CONTACTS` contacts uniform within :func:`contact_half_range_mm` of the
    centre (the same region for every array; the same positions for every array with that
    seed), at the array's nominal force, read through a sensor pattern of
    :func:`tactstiff.tactile.make_sensor` for that array with read-out noise. The RMS and
    the 95th percentile of ``|arc error|`` of each seed are averaged over the seeds, with a
    95 % t-interval (:func:`tactstiff.simulation.mean_ci`): it covers the sensor pattern and
    the contacts. The threshold is the design's own (:func:`calibrated_threshold`) unless
    one is given; it is returned as ``threshold``.
    """
    from .simulation import mean_ci

    t = calibrated_threshold(n_rows, n_cols) if threshold is None else float(threshold)
    per_seed = np.array([seed_errors(n_rows, n_cols, s, threshold=t) for s in seeds])
    out = {"threshold": t, "found_fraction": float(per_seed[:, 2].mean()), "seeds": len(seeds)}
    for name, values in (("arc_rms", per_seed[:, 0]), ("arc_p95", per_seed[:, 1])):
        if len(values) > 1:
            mean, (low, high) = mean_ci(values, CONFIDENCE)
        else:
            mean = low = high = float(values[0])
        out |= {f"{name}_mm": mean, f"{name}_low_mm": low, f"{name}_high_mm": high}
    return out


def touch_tilt_deg(arc_rms_mm: float) -> float:
    """Tilt error from touch of an arc RMS, degrees (Sec. 3.3).

    The arc on the sensing radius ``R_s`` as an angle, two fingers averaged:
    ``degrees(arc / R_s) / sqrt(2)``.

    Parameters
    ----------
    arc_rms_mm : float
        RMS arc error of the contact localisation, mm, in [0, 100].

    Returns
    -------
    float
    """
    arc = v.scalar_in("arc_rms_mm", arc_rms_mm, 0.0, 100.0)
    return math.degrees(arc * MM / current().fingertip.sensor_radius) / math.sqrt(2)
