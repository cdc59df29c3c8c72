"""Command-line interface: ``python -m tactstiff <command> --help``.

Each command parses its options, calls one package function and prints the answer. Invalid
input prints a single ``error: ...`` line to stderr and exits with status 2.
"""

from __future__ import annotations

import argparse
import sys

UNITS = {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "in": 25.4e-3}
"""Length units accepted by ``--units`` (value: metres per unit)."""


class UsageError(Exception):
    """Raised instead of argparse's multi-line usage exit."""


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def _add_units(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--units",
        choices=sorted(UNITS),
        default="mm",
        help="length unit of the options (default mm)",
    )


def _cmd_limit(args) -> str:
    from .friction import limiting_orientation

    xi = limiting_orientation(args.mu, args.width, args.tip_radius)
    return (
        f"limiting orientation xi_max = {xi:.2f} deg  "
        f"(mu = {args.mu:g}, d = {args.width:g} {args.units}, "
        f"r_f = {args.tip_radius:g} {args.units}; eqs 1-2)"
    )


def _cmd_figures(args) -> str:
    from .figures import make_all

    done = make_all(progress=not args.quiet)
    return f"wrote {len(done)} figures with their data: {', '.join(done)}"


# Sec. 3 commands (issue 3)

# Sec. 4.2 commands (issue 4)

# Sec. 5 commands (issue 5)

# Sec. 5.2 insertion commands (issue 6)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="tactstiff",
        description="Son, Monteverde & Howe (1996): tactile sensing and stiffness control.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("limit", help="friction-limited object orientation (Sec. 2, eqs 1-2)")
    p.add_argument("--mu", type=float, required=True, help="friction coefficient (>= 0)")
    p.add_argument(
        "--width", type=float, required=True, help="object width d between the flat faces"
    )
    p.add_argument("--tip-radius", type=float, required=True, help="fingertip radius r_f")
    _add_units(p)
    p.set_defaults(func=_cmd_limit)

    # Sec. 3 subparsers (issue 3)

    # Sec. 4.2 subparsers (issue 4)

    # Sec. 5 subparsers (issue 5)

    # Sec. 5.2 insertion subparsers (issue 6)

    p = sub.add_parser("figures", help="regenerate every figure and data file")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=_cmd_figures)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return the exit status (0 ok, 2 bad input)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
        print(args.func(args))
    except (UsageError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
