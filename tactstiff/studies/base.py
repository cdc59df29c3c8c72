"""What every study returns: a frozen result that knows its table and how it is drawn."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, runtime_checkable

if TYPE_CHECKING:
    from ..plots.style import Figure


@runtime_checkable
class Result(Protocol):
    """A study's result: arrays, the parameters that produced them, a table and a plot.

    Attributes
    ----------
    stem : str
        Output name: ``figures/<stem>.png|svg`` and ``data/<stem>.csv|json``.
    parameters : mapping
        The inputs that produced the result (written to the JSON sidecar).
    """

    stem: ClassVar[str]
    parameters: Mapping[str, Any]

    def columns(self) -> Mapping[str, Sequence]:
        """Equal-length columns of the CSV table."""
        ...

    def plot(self, ax=None) -> Figure:
        """Draw the result (:mod:`tactstiff.plots`); return the matplotlib Figure."""
        ...
