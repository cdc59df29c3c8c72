"""Command-line interface: ``python -m tactstiff <command> --help``.

Each command parses its options, calls one package function and prints the answer. Invalid
input prints a single ``error: ...`` line to stderr and exits with status 2. The program
lives in :mod:`tactstiff.cli`; this module runs it.
"""

from __future__ import annotations

import sys

from .cli.app import build_parser, main
from .cli.arguments import UNITS, UsageError
from .cli.outputs import DataMismatch

__all__ = ["UNITS", "DataMismatch", "UsageError", "build_parser", "main"]

if __name__ == "__main__":
    sys.exit(main())
