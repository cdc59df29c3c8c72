"""Plots: ``plot_*(result, ax=None) -> Figure``; they draw a study result and compute nothing."""
