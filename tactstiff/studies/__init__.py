"""Studies: one function per analysis behind a figure or table, each returning a frozen result.

A result holds its arrays and the parameters that produced it, ``columns()`` (the CSV table
the pipeline writes) and ``plot(ax=None)`` (drawn by :mod:`tactstiff.plots`). Nothing here
draws or writes files. One module per part of the paper:

- :mod:`.friction`: Sec. 2, Figure 2 (:func:`~.friction.orientation_uncertainty`);
- :mod:`.stiffness`: Sec. 3.2, the stiffness error E, its coupling, the serial finger;
- :mod:`.tactile`: Sec. 4.2, the array, its frames, bias, localisation errors, schemes;
- :mod:`.simulation`: Sec. 5.1-5.2, Figures 5 and 6, stiffness vs tactile update rate, the
  hold error;
- :mod:`.insertion`: Sec. 5.2, the tolerance budget, tip error, success rate.
"""

from . import friction, insertion, simulation, stiffness, tactile
from .base import Result

__all__ = ["Result", "friction", "insertion", "simulation", "stiffness", "tactile"]
