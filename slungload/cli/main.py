"""The ``slungload`` command.

Each subcommand is one module of :mod:`slungload.cli` with two functions:
``register(subparsers)`` adds its parser (setting ``func`` to a callable taking the parsed
arguments and returning an exit status), and ``run(args)``; the module is listed in
``COMMANDS`` below. Argument parsing and exit codes live here, the work below.

Bad input anywhere (a ``ValueError`` with a message naming the field, a missing file) ends
the process with one line on stderr and exit status 2, never a traceback; so does a
command that needs an optional extra that is not installed (the line says what to install).
"""

from __future__ import annotations

import argparse
import importlib
import signal
import sys
import threading

from slungload import _vector_width
from slungload.validation import MissingExtra

__all__ = ["main", "build_parser", "UsageError", "COMMANDS"]

#: Subcommand modules, in the order ``--help`` lists them.
COMMANDS = (
    "slungload.cli.verify",
    "slungload.cli.run",
    "slungload.cli.reproduce",
    "slungload.cli.shaper",
    "slungload.cli.modes",
    "slungload.cli.sweep",
    "slungload.cli.compare",
    "slungload.cli.animate",
    "slungload.cli.report",
)

EXIT_BAD_INPUT = 2
#: Longest error line printed (characters).
MAX_MESSAGE = 400


class UsageError(ValueError):
    """Bad input on the command line; the message is printed as one line."""


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser with every subcommand.

    Returns
    -------
    argparse.ArgumentParser
        The ``slungload`` parser.
    """
    parser = _Parser(
        prog="slungload",
        description="Model, simulate and control a quadrotor carrying a cable-suspended load.",
    )
    from slungload import __version__

    parser.add_argument("--version", action="version", version=f"slungload {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name in COMMANDS:
        importlib.import_module(name).register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line.

    Parameters
    ----------
    argv : list of str, optional
        The arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 success, 1 a flight event or a failed check, 2 bad input.
    """
    try:  # the vector width the user asked for, before any compiled function is defined
        _vector_width.request()
    except ValueError as exc:
        print(f"slungload: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    parser = build_parser()
    args = parser.parse_args(argv)
    previous = None
    if threading.current_thread() is threading.main_thread():
        previous = signal.signal(signal.SIGTERM, _terminated)  # unwind, as Ctrl-C does
    try:
        return int(args.func(args) or 0)
    except Terminated:
        return 128 + signal.SIGTERM
    except (ValueError, OSError, MissingExtra) as exc:
        msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        if len(msg) > MAX_MESSAGE:  # a safety net: the checks cut what they echo already
            msg = msg[:MAX_MESSAGE - 3] + "..."
        print(f"slungload: error: {msg}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        return 130
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


class Terminated(SystemExit):
    """SIGTERM arrived: raised where the command was, so that what it was writing is
    removed on the way out; a ``kill``, like Ctrl-C, leaves no half-written file (exit
    status 143)."""


def _terminated(signum: int, frame: object) -> None:
    raise Terminated(128 + signum)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
