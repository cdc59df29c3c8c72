"""Scan-time model of a tactile array's read-out: how resolution costs update rate (Sec. 5.2).

The paper ends on "a fundamental tradeoff between increasing spatial resolution (i.e. number
of array elements) and increasing update rates" without a model. This module's model: the
array is read element by element (or a row at a time, with one converter per column), and
each frame also costs a fixed processing time::

    1 / rate = n_read * t_element + t_processing,   n_read = rows * cols (serial) or rows

Two electronics are calibrated on the paper's 8 x 8 array (:class:`~tactstiff.params.
TactileArray`): the paper's, which reads it at 25 Hz, and the "improved version" that
"should attain 200 Hz" (Sec. 5.2). The processing times are *assumed* (2 ms and 1 ms; the
paper gives only the rates), so ``t_element`` follows: 0.594 ms and 62.5 us.

The hand's 500 Hz controller uses the newest frame at every servo tick, so a frame need not
arrive on a whole tick (the simulation's tactile schedule, :mod:`tactstiff.simulation`).
"""

from __future__ import annotations

from dataclasses import dataclass

from .. import validation as v
from ..params import TACTILE_ARRAY, TactileArray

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


def calibrated(name: str = "paper", array: TactileArray = TACTILE_ARRAY) -> Electronics:
    """The electronics whose serial scan of ``array`` gives its stated rate.

    ``t_element = (1 / rate - t_processing) / (rows * cols)`` with the paper's rate and the
    assumed processing time (:class:`~tactstiff.params.TactileArray`).

    Parameters
    ----------
    name : {"paper", "improved"}
        The paper's electronics (``array.scan_rate``, 25 Hz) or the improved (200 Hz).
    array : TactileArray
        The array it is calibrated on (default the paper's 8 x 8).

    Returns
    -------
    Electronics
    """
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
        The read-out timing (:func:`calibrated`).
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
