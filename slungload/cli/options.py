"""Helpers shared by the subcommands: names typed loosely, errors under the option's name."""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

from slungload import validation as check
from slungload.cli.main import UsageError

__all__ = ["loose", "as_option", "refuse_to_replace"]


def loose(choices: Iterable[str]) -> Callable[[str], str]:
    """An argparse ``type`` matching names loosely against ``choices``.

    Parameters
    ----------
    choices : iterable of str
        The option's choices (also given to ``add_argument(choices=...)``).

    Returns
    -------
    callable
        Text -> the choice it names (case, spaces, hyphens and underscores aside), or the
        text unchanged, which argparse then refuses quoting what was typed.
    """
    names = tuple(choices)

    def parse(text: str) -> str:
        try:
            return check.lookup("", text, names)
        except ValueError:
            return text

    parse.__name__ = "name"
    return parse


@contextmanager
def as_option(option: str, field: str) -> Iterator[None]:
    """Report an error about an API field, raised inside, under the option's name.

    ``cable_length = 0.0: must be > 0 (m)`` becomes ``--cable-length = 0.0: must be > 0
    (m)``; other errors (about something else) pass unchanged.

    Parameters
    ----------
    option : str
        The command-line option (``"--cable-length"``).
    field : str
        The name the library's checks use for it (``"cable_length"``).

    Yields
    ------
    None
        Inside, a ``ValueError`` about ``field`` is re-raised as a :class:`UsageError`.
    """
    try:
        yield
    except ValueError as exc:
        msg = str(exc)
        if not msg.startswith(f"{field} = "):
            raise
        raise UsageError(f"{option} = " + msg[len(field) + 3:]) from None


def refuse_to_replace(out: Path, force: bool, option: str = "--out") -> None:
    """Refuse an output file that exists, unless ``--force`` says to replace it.

    Parameters
    ----------
    out : Path
        The file ``option`` names.
    force : bool
        ``--force`` was given.
    option : str
        The option that names it, for the message.

    Raises
    ------
    UsageError
        If ``out`` exists and ``force`` is false.
    """
    if out.exists() and not force:
        raise UsageError(f"{option} {out}: exists; --force replaces it")

