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
import re
import signal
import sys
import threading
import warnings
from typing import Any

from slungload import _vector_width
from slungload.validation import InputWarning, MissingExtra

__all__ = ["main", "build_parser", "UsageError", "COMMANDS", "flush_warnings"]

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


#: argparse's message for a value outside an option's choices.
_INVALID_CHOICE = re.compile(r"^argument (?P<name>\S+?)(?:/\S+)?: invalid choice: "
                             r"(?P<value>.*) \(choose from (?P<choices>.*)\)$")


def _as_project_message(message: str) -> str:
    """argparse's "argument --case: invalid choice: 'kik' (choose from 'hover', ...)" in
    the project's form, "--case = 'kik': allowed are hover, ..."; others unchanged."""
    m = _INVALID_CHOICE.match(message)
    if m is None:
        return message
    choices = ", ".join(c.strip().strip("'") for c in m["choices"].split(","))
    return f"{m['name']} = {m['value']}: allowed are {choices}"


class _Parser(argparse.ArgumentParser):
    def error(self, message: str) -> None:  # one line, exit 2
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {_as_project_message(message)}\n")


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
    with warnings.catch_warnings():
        shown = warnings.showwarning
        warnings.filterwarnings("default", category=DeprecationWarning,
                                module=r"slungload(\.|$)")

        def held(message: Warning | str, category: type[Warning], *rest: Any,
                 **kw: Any) -> None:
            if issubclass(category, InputWarning | DeprecationWarning):
                _PENDING.append(" ".join(str(message).split()))
            else:
                shown(message, category, *rest, **kw)

        warnings.showwarning = held
        _PENDING.clear()
        try:
            status = int(args.func(args) or 0)
            flush_warnings()
            return status
        except Terminated:
            return 128 + signal.SIGTERM
        except (ValueError, OSError, MissingExtra) as exc:
            msg = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
            if len(msg) > MAX_MESSAGE:  # a safety net: the checks cut what they echo already
                msg = msg[:MAX_MESSAGE - 3] + "..."
            _PENDING.clear()  # refused: the one line says why
            print(f"slungload: error: {msg}", file=sys.stderr)
            return EXIT_BAD_INPUT
        except KeyboardInterrupt:
            return 130
        finally:
            _PENDING.clear()
            if previous is not None:
                signal.signal(signal.SIGTERM, previous)


#: The warnings of the command under way, not printed yet (:func:`flush_warnings`).
_PENDING: list[str] = []


def flush_warnings() -> None:
    """Print the warnings held so far, one line each (``slungload: warning: ...``).

    A command's warnings (:class:`~slungload.validation.InputWarning`, a deprecated name)
    are held until its input has been accepted, so that bad input still gets one line:
    ``run`` prints them before the flight, every command at its end.
    """
    for line in _PENDING:
        print(f"slungload: warning: {line}", file=sys.stderr)
    _PENDING.clear()



class Terminated(SystemExit):
    """SIGTERM arrived: raised where the command was, so that what it was writing is
    removed on the way out; a ``kill``, like Ctrl-C, leaves no half-written file (exit
    status 143)."""


def _terminated(signum: int, frame: object) -> None:
    raise Terminated(128 + signum)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
