"""The command-line program: the parser of every command, and :func:`main`.

Each command parses its options, calls one package function and prints the answer. Invalid
input prints a single ``error: ...`` line to stderr and exits with status 2. The commands
live by paper section in :mod:`.geometry` (Secs 2-3), :mod:`.touch` (Sec. 4.2),
:mod:`.control` (Sec. 5) and :mod:`.outputs` (the pipeline and the committed data).
"""

from __future__ import annotations

import argparse
import sys

from ..setup import current
from . import control, geometry, multifinger, outputs, touch
from .arguments import UsageError
from .outputs import DataMismatch


class _Parser(argparse.ArgumentParser):
    """Errors as one line (exit 2), and no abbreviated flags: ``--conf`` is refused, never
    read as ``--config`` by argparse while the configuration step did not see it."""

    def __init__(self, *args, **kwargs):
        kwargs.setdefault("allow_abbrev", False)
        super().__init__(*args, **kwargs)

    def error(self, message):
        raise UsageError(f"{self.prog}: {message}")


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="tactstiff",
        description="Son, Monteverde & Howe (1996): tactile sensing and stiffness control.",
    )
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    # in the order of `tactstiff --help`
    geometry.add_parsers(sub)
    multifinger.add_parsers(sub)
    touch.add_parsers(sub)
    control.add_parsers(sub)
    outputs.add_parsers(sub)
    control.add_design_parser(sub)
    outputs.add_config_parser(sub)

    parser.add_argument(
        "--config",
        metavar="FILE",
        help="a hand/object/sensor/task configuration (TOML; default the paper's); also "
        "accepted after the command",
    )
    summaries = {action.dest: action.help for action in sub._choices_actions}
    for name, command in sub.choices.items():
        command.add_argument(
            "--config",
            metavar="FILE",
            help="a hand/object/sensor/task configuration (TOML; default the paper's)",
        )
        if command.description is None and summaries.get(name):
            command.description = summaries[name][0].upper() + summaries[name][1:] + "."
    return parser


def _as_flags(message: str, api_flags: dict[str, str]) -> str:
    """Name the flag, not the function argument, at the start of an API error message."""
    message = " ".join(message.split())
    for name, flag in api_flags.items():
        if message.startswith((f"{name} ", f"{name}:", f"{name}[")):
            return flag + message[len(name) :]
    return message


def _config_argument(argv: list[str]) -> str | None:
    """The value of ``--config`` in ``argv`` (before parsing: it must act before imports).

    Raises
    ------
    UsageError
        ``--config`` given twice (which file would hold is not what a user expects), or
        without a value.
    """
    found = []
    for i, arg in enumerate(argv):
        if arg == "--":
            break
        if arg == "--config":
            if i + 1 >= len(argv) or argv[i + 1].startswith("-"):
                raise UsageError("tactstiff: --config needs a FILE")
            found.append(argv[i + 1])
        elif arg.startswith("--config="):
            found.append(arg.split("=", 1)[1])
    if len(found) > 1:
        raise UsageError(f"tactstiff: --config given {len(found)} times: give one file")
    return found[0] if found else None


def main(argv: list[str] | None = None) -> int:
    """Run the CLI; return the exit status (0 ok, 2 bad input)."""
    from ..setup import Setup, using

    argv = sys.argv[1:] if argv is None else list(argv)
    try:
        path = _config_argument(argv)
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    chosen = None
    if path is not None:
        try:
            chosen = Setup.load(path)
        except ValueError as exc:
            print(f"error: tactstiff: --config: {' '.join(str(exc).split())}", file=sys.stderr)
            return 2
    with using(chosen):
        return _run(argv)


def _run(argv: list[str]) -> int:
    """Parse ``argv`` and run its command under the setup in force."""
    parser = build_parser()
    args = argparse.Namespace(command="")
    try:
        args = parser.parse_args(argv)
        _refuse_committed_outputs(args)
        print(args.func(args))
    except BrokenPipeError:  # the reader (e.g. `head`) closed the pipe: not an error
        import os

        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 0
    except UsageError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except DataMismatch as exc:
        print(exc)
        return 1
    except KeyboardInterrupt:
        command = getattr(args, "command", "") or "tactstiff"
        print(
            f"interrupted: tactstiff {command} stopped (a cached sweep resumes where it "
            "stopped when run again)",
            file=sys.stderr,
        )
        return 130
    except ValueError as exc:
        message = _as_flags(str(exc), getattr(args, "api_flags", {}))
        print(f"error: tactstiff {args.command}: {message}", file=sys.stderr)
        return 2
    except OSError as exc:  # the file system refused a path: one line naming it
        where = exc.filename if exc.filename is not None else ""
        reason = exc.strerror or str(exc)
        print(f"error: tactstiff {args.command}: {where}: {reason}", file=sys.stderr)
        return 2
    return 0


_WRITE_FLAGS = {
    "out": "--out",
    "write_example": "--write-example",
    "cache": "--cache",
    "write": "--write",
}
"""The flags that name a file or folder to write (by their argparse ``dest``)."""


def _refuse_committed_outputs(args) -> None:
    """With a configuration other than the paper's, no write flag may point into the committed
    ``figures/`` or ``data/``, whatever it holds (the paper's set lives there)."""

    if current().configuration.is_paper:
        return
    from ..pipeline import refuse_committed

    for dest, flag in _WRITE_FLAGS.items():
        value = getattr(args, dest, None)
        if isinstance(value, str) and value.strip():
            try:
                refuse_committed(flag, value)
            except ValueError as exc:
                raise UsageError(f"tactstiff {args.command}: {exc}") from None
