"""Argument types and helpers shared by the command-line commands.

The option types (finite numbers and integers in a range, lengths in ``--units``, numpy
seeds), :class:`UsageError` (one ``error: ...`` line, exit status 2), ``--units`` and the
configured hand's geometry that the Secs 2-3 commands fall back on.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable

from ..setup import current

UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "in": 25.4e-3}
"""Length units accepted by ``--units`` (value: metres per unit)."""


def number(
    low: float | None,
    high: float | None,
    *,
    open_low: bool = False,
    open_high: bool = False,
    unit: str = "",
) -> Callable[[str], float]:
    """An argparse type: a finite real number in a range, refused with the range as typed."""
    lo_b, hi_b = "(" if open_low else "[", ")" if open_high else "]"
    u = f" {unit}" if unit else ""
    lo_s = "-inf" if low is None else f"{low:g}"
    hi_s = "inf" if high is None else f"{high:g}"
    where = f"must be a finite number in {lo_b}{lo_s}, {hi_s}{hi_b}{u}"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{where} (got {text!r})") from None
        bad = not math.isfinite(value)
        if low is not None:
            bad |= value <= low if open_low else value < low
        if high is not None:
            bad |= value >= high if open_high else value > high
        if bad:
            raise argparse.ArgumentTypeError(f"{where} (got {text})")
        return value

    return parse


def integer(low: int, high: int, what: str = "") -> Callable[[str], int]:
    """An argparse type: an integer in ``[low, high]``."""
    reason = f" ({what})" if what else ""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"must be an integer in [{low}, {high}]{reason} (got {text!r})"
            ) from None
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"must be an integer in [{low}, {high}]{reason} (got {text})"
            )
        return value

    return parse


# A length in any of UNITS: 1e-9 of the smallest unit (mm) is the package's 1e-12 m floor.
LENGTH = number(1e-9, 1e6, unit="in --units")
SEED = integer(0, 2**63 - 1, "a numpy seed")


class UsageError(Exception):
    """Raised instead of argparse's multi-line usage exit."""


def add_units(p: argparse.ArgumentParser) -> None:
    """Add the ``--units`` option (the length unit of the other options) to ``p``."""
    p.add_argument(
        "--units",
        choices=sorted(UNITS),
        default="mm",
        help="length unit of the options (default mm)",
    )


def configured_geometry(args, names: tuple[str, ...]) -> dict[str, tuple[float, str]]:
    """Each of ``names`` ("mu", "width", "tip_radius") as given on the command line, or the
    configured hand's (in ``args.units``): ``{name: (value, "given" | "configured")}``."""
    from .. import friction
    from ..setup import current

    unit = UNITS[args.units]
    configured = {
        "mu": lambda: float(friction.configured_friction()),
        "width": lambda: current().peg.handle_width / unit,
        "tip_radius": lambda: current().fingertip.contact_radius / unit,
    }
    out = {}
    for name in names:
        given = getattr(args, name)
        out[name] = (given, "given") if given is not None else (configured[name](), "configured")
    return out


def source_text(values: dict[str, tuple[float, str]]) -> str:
    """The "; --flags from <configuration>" note for the values taken from the setup."""
    configured = [n for n, (_, how) in values.items() if how == "configured"]
    if not configured:
        return ""
    where = "the paper's hand" if current().configuration.is_paper else current().configuration.name
    flags = ", ".join("--" + n.replace("_", "-") for n in configured)
    return f"; {flags} from {where}"
