"""Studies: one function per analysis behind a figure or table, each returning a frozen result.

A result holds its arrays and the parameters that produced it, ``columns()`` (the CSV table
the pipeline writes) and ``plot(ax=None)`` (drawn by :mod:`tactstiff.plots`). Nothing here
draws or writes files. One module per part of the paper:

- :mod:`.friction`: Sec. 2, Figure 2 (:func:`~.friction.orientation_uncertainty`);
- :mod:`.stiffness`: Sec. 3.2, the stiffness error E, its coupling, the serial finger;
- :mod:`.tactile`: Sec. 4.2, the array, its frames, bias, localisation errors, schemes;
- :mod:`.simulation`: Sec. 5.1, Figures 5 and 6;
- :mod:`.stability`: Sec. 5.2, the stiffness limit and the jitter against the tactile update
  rate;
- :mod:`.insertion`: Sec. 5.2, the hold error, the tolerance budget, tip error, success rate.
"""

from . import friction, insertion, simulation, stability, stiffness, tactile
from .base import Result

__all__ = ["Result", "friction", "insertion", "simulation", "stability", "stiffness", "tactile"]
