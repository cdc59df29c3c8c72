"""The vocabulary of the claims registry: criteria, claims, values and evaluations.

A :class:`Criterion` judges a computed value (:func:`within`, :func:`between`,
:func:`below`, :func:`above`, :func:`holds`); a :class:`Claim` holds one statement of the
paper (any section) with the function computing its reproduction, which returns a
:class:`Value`; an :class:`Evaluation` is a claim with its computed value and verdict.
:data:`KINDS` names the kinds of claim and :data:`NOT_JUDGED` the verdict of a reproduction
claim under another configuration. The registry itself is :mod:`tactstiff.claims`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .setup import current

# --- criteria -------------------------------------------------------------------------------


@dataclass(frozen=True)
class Criterion:
    """How a computed value is judged: ``test(value)``; ``describe()`` states it."""

    describe: Callable[[], str]
    test: Callable[[Any], bool]

    @property
    def text(self) -> str:
        """The criterion as one line of text."""
        return self.describe()


def _limit(limit: float | Callable[[], float]) -> Callable[[], float]:
    return limit if callable(limit) else (lambda: float(limit))


def _unit(unit: str) -> str:
    return f" {unit}" if unit else ""


def within(target: float, tolerance: float, unit: str = "") -> Criterion:
    """``|value - target| <= tolerance``."""
    return Criterion(
        lambda: f"|x − {target:g}| ≤ {tolerance:g}{_unit(unit)}",
        lambda x: bool(abs(float(x) - target) <= tolerance),
    )


def between(low: float, high: float, unit: str = "") -> Criterion:
    """``low <= value <= high``."""
    return Criterion(
        lambda: f"{low:g} ≤ x ≤ {high:g}{_unit(unit)}", lambda x: bool(low <= float(x) <= high)
    )


def _compare(sign: str, limit, unit: str, what: str, bound: str) -> Callable[[], str]:
    get = _limit(limit)

    def describe() -> str:
        value = f"{get():.3g}{_unit(unit)}"
        return f"{what} {sign} {bound} ({value})" if bound else f"{what} {sign} {value}"

    return describe


def below(
    limit: float | Callable[[], float], unit: str = "", what: str = "x", bound: str = ""
) -> Criterion:
    """``value < limit``; ``limit`` may be a function computing it (from the paper's data).

    ``what`` names the computed quantity and ``bound`` the limit in the criterion's text.
    """
    get = _limit(limit)
    return Criterion(_compare("<", get, unit, what, bound), lambda x: bool(float(x) < get()))


def above(
    limit: float | Callable[[], float], unit: str = "", what: str = "x", bound: str = ""
) -> Criterion:
    """``value > limit``; ``limit`` may be a function computing it (see :func:`below`)."""
    get = _limit(limit)
    return Criterion(_compare(">", get, unit, what, bound), lambda x: bool(float(x) > get()))


def holds(text: str) -> Criterion:
    """The computed value is a boolean: the statement ``text`` holds."""
    return Criterion(lambda: text, lambda x: bool(x))


# --- claims ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class Value:
    """A computed reproduction: the number judged and its one-line statement."""

    value: Any
    text: str


@dataclass(frozen=True)
class Claim:
    """One statement of the paper (or headline number of the toolkit) and its reproduction.

    Attributes
    ----------
    id : str
        Stable identifier (``sec2-typical-tilt``): the test name.
    section : str
        The paper's section (``"2"``, ``"5.1, Fig. 5"``).
    quantity : str
        What is compared.
    paper : str
        The paper's statement or value as printed (``"not stated"`` for toolkit numbers).
    criterion : Criterion
        How the computed value is judged.
    compute : callable
        ``() -> Value``: tactstiff's reproduction.
    how : str
        The function or command that reproduces it.
    departure : str
        Empty when the reproduction agrees; otherwise the recorded cause of the difference
        (the criterion is then expected to fail).
    box : callable, optional
        ``() -> str``: for a Sec. 5 claim, whether its statement survives the plausible range
        of the assumed parameters (the committed sensitivity study, ``make sensitivity``).
    kind : {"reproduction", "model", "task"}
        What the claim answers (:data:`KINDS`): a number the paper states, judged only for
        the paper's setup; a model check (closed form against simulation or Monte Carlo),
        valid for any hand; or a verdict on the configured hand's task.
    """

    id: str
    section: str
    quantity: str
    paper: str
    criterion: Criterion
    compute: Callable[[], Value]
    how: str
    departure: str = ""
    box: Callable[[], str] | None = None
    kind: str = "reproduction"


KINDS = {
    "reproduction": "Reproduction: the paper's numbers, judged for the paper's setup only",
    "model": "Model checks: closed form against simulation or Monte Carlo, for any hand",
    "task": "Task verdicts: does the configured hand do the task",
}
"""The kinds of claim and the heading of each group of the claims table."""

NOT_JUDGED = "paper's setup only"
"""The verdict of a reproduction claim under another configuration (not computed)."""


@dataclass(frozen=True)
class Evaluation:
    """A claim with its computed value and verdict."""

    claim: Claim
    value: Any
    text: str
    passes: bool
    judged: bool = True

    @property
    def box(self) -> str:
        """Whether the statement survives the plausible box (Sec. 5 claims; else empty)."""
        if not self.judged:
            return ""
        return "" if self.claim.box is None else self.claim.box()

    @property
    def verdict(self) -> str:
        """``agrees``, ``departs`` (recorded), a failure that a test reports, or
        :data:`NOT_JUDGED` (a reproduction claim under another configuration). A task
        verdict under another configuration is ``passes`` or ``FAILS`` (no recorded
        departure applies: it was recorded for the paper's hand)."""
        if not self.judged:
            return NOT_JUDGED
        if self.claim.kind == "task" and not is_paper():
            return "passes" if self.passes else "FAILS"
        if self.claim.departure:
            return "departs" if not self.passes else "DEPARTURE NOW AGREES"
        return "agrees" if self.passes else "FAILS"

    @property
    def as_expected(self) -> bool:
        """True when an agreeing claim passes or a recorded departure still departs."""
        return self.passes != bool(self.claim.departure)


def is_paper() -> bool:
    """True when the setup in force is the paper's configuration."""
    return current().configuration.is_paper
