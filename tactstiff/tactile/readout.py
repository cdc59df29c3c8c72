"""Scan-time models of a tactile array's read-out: how resolution costs update rate (Sec. 5.2).

The paper ends on "a fundamental tradeoff between increasing spatial resolution (i.e. number
of array elements) and increasing update rates" without a model. The array is read element by
element (``"serial"``), or a row at a time with one converter per column (``"row_parallel"``),
and each frame also costs processing time::

    1 / rate = n_read * t_element + t_processing,   n_read = rows * cols (serial) or rows

Two electronics are calibrated on the paper's 8 x 8 array, 2 mm pitch, 16 mm square
(:class:`~tactstiff.params.TactileArray`): the paper's, which reads it at 25 Hz, and the
"improved version" that "should attain 200 Hz" (Sec. 5.2). The processing times are *assumed*
(2 ms and 1 ms; the paper gives only the rates), so the reference element time follows,
``t_ref = (1 / rate - t_processing) / 64``: 0.594 ms and 62.5 us (:func:`calibrated`).

Two models of how a design of another pitch is read (:data:`READOUT_MODELS`,
:func:`design_readout`):

``"coupled"`` (default): the physics of a capacitive element read by an integrating charge
amplifier. The element's signal (its capacitance change) scales with its area times the
pressure, and the amplifier's noise falls as one over the square root of the integration
time. With the elements filling the pitch, as the paper's do, the area ratio to the paper's
2 mm element is ``a = (pitch / 2 mm)**2``, and at the gain that maps the paper's full-scale
pressure to ADC full scale the noise is::

    noise = noise_ref / a * sqrt(t_ref / t_int)      (ADC counts rms)

``noise_ref`` is the paper's element's noise at ``t_ref`` (:attr:`~tactstiff.params.
TactileModel.noise_counts`, 1 count, *assumed*). The design keeps the paper's signal to noise
(the rule: integrate long enough to hold ``noise = noise_ref``), so::

    t_int = t_ref / a**2,       t_processing = t_fixed + rows * cols * t_corr,
    t_fixed = t_processing_ref - 64 * t_corr

``t_corr`` is the per-element gain and offset correction (*assumed* 10 us for the paper's
electronics, 4 us for the improved on the 8 x 8, set as a share of the processing time,
:attr:`~tactstiff.params.TactileArray.correction_share`);
``t_fixed`` keeps the 8 x 8's total processing, so the 8 x 8 gives exactly 25 Hz and 200 Hz.
A finer array pays twice: more elements, each integrated longer (a serial scan grows as
``n**6`` for ``n x n`` over the same square).

``"decoupled"``: the element time ``t_ref`` and the processing time at every element size
(:func:`update_rate`), with the noise also held at ``noise_ref``. That needs electronics whose
gain per area rises as the element shrinks at no cost in time; it is the alternative the
design study has used. What its element time would really give, by the coupled physics, is
:func:`noise_at_reference_time`, ``noise_ref / a``.

Also *assumed*: each electronics reaches ``noise_ref`` at its own ``t_ref`` (the improved
electronics' faster conversion is a better amplifier, not a noisier one), the noise is white
(no 1/f floor that a longer integration cannot beat), and the element time has no floor
(settling, multiplexer switching) below ``t_ref``.

The hand's 500 Hz controller uses the newest frame at every servo tick, so a frame need not
arrive on a whole tick (the simulation's tactile schedule, :mod:`tactstiff.simulation`).

An ``array`` or ``noise_counts`` left out (None) is the setup in force's
(:func:`tactstiff.setup.current`: for the paper's setup the 8 x 8 array and 1 count), read at
call time.
"""

from __future__ import annotations

from dataclasses import dataclass

from .. import validation as v
from ..params import MM, TactileArray
from ..setup import current

READOUTS = ("serial", "row_parallel")
"""How elements are converted: one at a time, or a row at a time (a converter per column)."""


@dataclass(frozen=True)
class Electronics:
    """Read-out timing of one electronics, calibrated on an array (s).

    Attributes
    ----------
    name : str
        ``"paper"`` (25 Hz on the 8 x 8 array) or ``"improved"`` (200 Hz).
    element_time : float
        Time to convert one element, s.
    processing_time : float
        Per-frame time outside the scan, s (*assumed*).
    """

    name: str
    element_time: float
    processing_time: float


def calibrated(name: str = "paper", array: TactileArray | None = None) -> Electronics:
    """The electronics whose serial scan of ``array`` gives its stated rate.

    ``t_element = (1 / rate - t_processing) / (rows * cols)`` with the paper's rate and the
    assumed processing time (:class:`~tactstiff.params.TactileArray`).

    Parameters
    ----------
    name : {"paper", "improved"}
        The paper's electronics (``array.scan_rate``, 25 Hz) or the improved (200 Hz).
    array : TactileArray, optional
        The array it is calibrated on (default: the setup in force,
        :func:`tactstiff.setup.current`; the paper's 8 x 8 for the paper's setup).

    Returns
    -------
    Electronics
    """
    array = current().tactile_array if array is None else array
    v.one_of("name", name, ("paper", "improved"))
    v.instance("array", array, TactileArray)
    rate = array.scan_rate if name == "paper" else array.improved_scan_rate
    t_p = array.processing_time if name == "paper" else array.improved_processing_time
    scan = 1.0 / rate - t_p
    if not scan > 0:
        raise ValueError(
            f"array: the {name} processing time {t_p * 1e3:g} ms leaves no time to scan at "
            f"{rate:g} Hz"
        )
    return Electronics(name, scan / (array.rows * array.cols), t_p)


def update_rate(
    rows: int, cols: int, electronics: str | Electronics = "paper", readout: str = "serial"
) -> float:
    """Whole-array update rate of a ``rows x cols`` array, Hz (the scan-time model).

    ``1 / (n_read t_element + t_processing)`` with ``n_read = rows cols`` (serial) or ``rows``
    (row-parallel).

    Parameters
    ----------
    rows, cols : int
        Elements around the circumference and along the axis, 1 to 1024 each.
    electronics : {"paper", "improved"} or Electronics
        The read-out timing (:func:`calibrated`; a name: calibrated on the array of the setup
        in force, :func:`tactstiff.setup.current`).
    readout : {"serial", "row_parallel"}
        One converter, or one per column.

    Returns
    -------
    float
        Hz.

    Examples
    --------
    >>> round(update_rate(8, 8), 6), round(update_rate(8, 8, "improved"), 6)
    (25.0, 200.0)
    """
    r = v.integer("rows", rows, 1, 1024)
    c = v.integer("cols", cols, 1, 1024)
    v.one_of("readout", readout, READOUTS)
    if isinstance(electronics, str):
        electronics = calibrated(v.one_of("electronics", electronics, ("paper", "improved")))
    e = electronics
    v.instance("electronics", e, Electronics)
    n_read = r * c if readout == "serial" else r
    return 1.0 / (n_read * e.element_time + e.processing_time)


READOUT_MODELS = ("coupled", "decoupled")
"""How a design's element time and noise follow its element size.

``"coupled"``: the element's signal scales with its area and the integrating amplifier's noise
as ``1 / sqrt(t_int)``; the element is integrated long enough (``t_ref / a**2``) to keep the
paper's signal to noise, and the per-element correction scales the processing time.
``"decoupled"``: the paper's element and processing times at every size (:func:`update_rate`),
the noise held by an unstated rise of the gain per area.
"""

ELECTRONICS = ("paper", "improved")
"""The calibrated electronics: the paper's (25 Hz on the 8 x 8) and the improved (200 Hz)."""

PITCH_RANGE_MM = (0.01, 100.0)
"""Pitches :func:`design_readout` accepts, mm."""


@dataclass(frozen=True)
class ReadoutDesign:
    """The read-out of one array design under one model.

    Attributes
    ----------
    rows, cols : int
        Elements around the circumference and along the axis.
    pitch_mm : float
        Element pitch (and width: the elements fill it), mm.
    electronics : str
        ``"paper"`` or ``"improved"`` (:func:`calibrated`).
    readout : str
        ``"serial"`` or ``"row_parallel"`` (:data:`READOUTS`).
    model : str
        ``"coupled"`` or ``"decoupled"`` (:data:`READOUT_MODELS`).
    rate_hz : float
        Whole-array update rate, Hz.
    noise_counts : float
        Read-out noise per element and frame, ADC counts rms, at the gain that maps the paper's
        full-scale pressure to ADC full scale (both models hold it at the reference).
    element_time_s : float
        Conversion (integration) time of one element, s.
    processing_time_s : float
        Per-frame time outside the element scan, s.
    """

    rows: int
    cols: int
    pitch_mm: float
    electronics: str
    readout: str
    model: str
    rate_hz: float
    noise_counts: float
    element_time_s: float
    processing_time_s: float


def _area_ratio(pitch_mm, array: TactileArray) -> float:
    """``(pitch / array.pitch)**2``: the element's area relative to the reference element."""
    pitch = v.scalar_in("pitch_mm", pitch_mm, *PITCH_RANGE_MM)
    return (pitch * MM / array.pitch) ** 2


def _reference_noise(noise_counts) -> float:
    """``noise_counts`` checked, or (None) the read-out noise of the setup in force's model."""
    if noise_counts is None:
        return float(current().tactile_model.noise_counts)
    return float(v.nonnegative("noise_counts", v.scalar("noise_counts", noise_counts)))


def correction_times(
    electronics: str = "paper", array: TactileArray | None = None
) -> tuple[float, float]:
    """The coupled model's split of the processing time: ``(t_corr, t_fixed)``, s.

    ``t_corr = share t_processing / (rows cols)`` is the per-element gain and offset
    correction (the share :attr:`~tactstiff.params.TactileArray.correction_share` or
    ``improved_correction_share``) and ``t_fixed = t_processing - rows cols t_corr`` the rest,
    on ``array``.

    Parameters
    ----------
    electronics : {"paper", "improved"}
        The electronics (:func:`calibrated`).
    array : TactileArray, optional
        The array they are calibrated on (default: the setup in force,
        :func:`tactstiff.setup.current`; the paper's 8 x 8 for the paper's setup).

    Returns
    -------
    (float, float)
        ``t_corr`` and ``t_fixed``, s.

    Examples
    --------
    >>> [round(t * 1e6, 6) for t in correction_times()]
    [10.0, 1360.0]
    """
    array = current().tactile_array if array is None else array
    e = calibrated(v.one_of("electronics", electronics, ELECTRONICS), array)
    share = array.correction_share if e.name == "paper" else array.improved_correction_share
    if not 0.0 <= share <= 1.0:
        raise ValueError(
            f"array: the {e.name} correction share must lie in [0, 1] (got {v.show(share)})"
        )
    t_corr = float(share) * e.processing_time / (array.rows * array.cols)
    return t_corr, e.processing_time - array.rows * array.cols * t_corr


def design_readout(
    rows: int,
    cols: int,
    pitch_mm: float,
    electronics: str = "paper",
    readout: str = "serial",
    model: str = "coupled",
    *,
    noise_counts: float | None = None,
    array: TactileArray | None = None,
) -> ReadoutDesign:
    """The read-out of a ``rows x cols`` array of ``pitch_mm`` elements: rate, noise, times.

    ``"coupled"``: ``t_int = t_ref / a**2`` with ``a = (pitch / array.pitch)**2``, which holds
    the noise ``noise_ref / a * sqrt(t_ref / t_int)`` at ``noise_ref``; ``t_processing =
    t_fixed + rows cols t_corr``. ``"decoupled"``: ``t_ref`` and the calibrated processing time
    (:func:`update_rate`). Either way ``rate = 1 / (n_read t_element + t_processing)`` with
    ``n_read = rows cols`` (serial) or ``rows`` (row-parallel); see the module docstring.

    Parameters
    ----------
    rows, cols : int
        Elements around the circumference and along the axis, 1 to 1024 each.
    pitch_mm : float
        Element pitch, mm (0.01 to 100); the elements fill it.
    electronics : {"paper", "improved"}
        The electronics, calibrated on ``array`` (:func:`calibrated`).
    readout : {"serial", "row_parallel"}
        One converter, or one per column.
    model : {"coupled", "decoupled"}
        The read-out model (:data:`READOUT_MODELS`).
    noise_counts : float, optional
        The reference noise ``noise_ref``: the reference element's at its calibrated element
        time, ADC counts rms, >= 0 (default :attr:`~tactstiff.params.TactileModel.
        noise_counts` of the setup in force, :func:`tactstiff.setup.current`; 1 count for the
        paper's).
    array : TactileArray, optional
        The reference array the electronics are calibrated on (default: the setup in force;
        the paper's 8 x 8 of 2 mm elements for the paper's setup).

    Returns
    -------
    ReadoutDesign

    Examples
    --------
    >>> d = design_readout(8, 8, 2.0)
    >>> round(d.rate_hz, 9), round(d.element_time_s * 1e6, 3), d.noise_counts
    (25.0, 593.75, 1.0)
    >>> round(design_readout(16, 16, 1.0).rate_hz, 4), round(update_rate(16, 16), 4)
    (0.4105, 6.4935)
    """
    r = v.integer("rows", rows, 1, 1024)
    c = v.integer("cols", cols, 1, 1024)
    e_name = v.one_of("electronics", electronics, ELECTRONICS)
    mode = v.one_of("readout", readout, READOUTS)
    m = v.one_of("model", model, READOUT_MODELS)
    array = current().tactile_array if array is None else array
    v.instance("array", array, TactileArray)
    a = _area_ratio(pitch_mm, array)
    noise = _reference_noise(noise_counts)
    ref = calibrated(e_name, array)
    n_read = r * c if mode == "serial" else r
    if m == "coupled":
        t_corr, t_fixed = correction_times(e_name, array)
        t_element = ref.element_time / a**2
        t_processing = t_fixed + r * c * t_corr
    else:
        t_element, t_processing = ref.element_time, ref.processing_time
    return ReadoutDesign(
        rows=r,
        cols=c,
        pitch_mm=v.scalar_in("pitch_mm", pitch_mm, *PITCH_RANGE_MM),
        electronics=e_name,
        readout=mode,
        model=m,
        rate_hz=1.0 / (n_read * t_element + t_processing),
        noise_counts=noise,
        element_time_s=t_element,
        processing_time_s=t_processing,
    )


def noise_at_reference_time(
    pitch_mm: float, *, noise_counts: float | None = None, array: TactileArray | None = None
) -> float:
    """The noise of a ``pitch_mm`` element integrated for the reference time ``t_ref``.

    ``noise_ref / a`` with ``a = (pitch / array.pitch)**2`` (the coupled physics at
    ``t_int = t_ref``): what the decoupled model's element time would really give, ADC counts
    rms at the gain that maps the paper's full-scale pressure to ADC full scale. The same for
    both electronics (each reaches ``noise_ref`` at its own ``t_ref``).

    Parameters
    ----------
    pitch_mm : float
        Element pitch, mm (0.01 to 100); the elements fill it.
    noise_counts : float, optional
        ``noise_ref``, ADC counts rms, >= 0 (default :attr:`~tactstiff.params.TactileModel.
        noise_counts` of the setup in force, :func:`tactstiff.setup.current`).
    array : TactileArray, optional
        The reference array (default: the setup in force; the paper's 2 mm elements for the
        paper's setup).

    Returns
    -------
    float
        ADC counts rms.

    Examples
    --------
    >>> noise_at_reference_time(1.0, noise_counts=1.0), noise_at_reference_time(4.0)
    (4.0, 0.25)
    """
    array = current().tactile_array if array is None else array
    v.instance("array", array, TactileArray)
    a = _area_ratio(pitch_mm, array)
    return _reference_noise(noise_counts) / a
