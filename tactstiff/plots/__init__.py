"""Plots: ``plot_*(result, ax=None) -> Figure``; they draw a study result and compute nothing.

One module per part of the paper, mirroring :mod:`tactstiff.studies`; :mod:`.style` holds the
shared rcParams. Usually reached through a result's ``plot()``; the pipeline saves them.
"""

from . import friction, insertion, simulation, stability, stiffness, style, tactile

__all__ = ["friction", "insertion", "simulation", "stability", "stiffness", "style", "tactile"]
