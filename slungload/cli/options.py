"""Helpers shared by the subcommands: names typed loosely, errors under the option's name."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

from slungload import validation as check
from slungload.cli.main import UsageError

__all__ = ["registry_name", "as_option"]


def registry_name(text: str) -> str:
    """An argparse ``type`` for registry names: case, spaces and hyphens do not matter.

    Parameters
    ----------
    text : str
        The option's text.

    Returns
    -------
    str
        :func:`slungload.validation.name_key` of it (then matched against ``choices``).
    """
    return check.name_key(text)


@contextmanager
def as_option(option: str, field: str) -> Iterator[None]:
    """Report an error about an API field, raised inside, under the option's name.

    ``cable_length = 0.0: must be > 0 (m)`` becomes ``--cable-length = 0.0: must be > 0
    (m)``; other errors get the option as a prefix.

    Parameters
    ----------
    option : str
        The command-line option (``"--cable-length"``).
    field : str
        The name the library's checks use for it (``"cable_length"``).

    Yields
    ------
    None
        Inside, any ``ValueError`` is re-raised as a :class:`UsageError`.
    """
    try:
        yield
    except ValueError as exc:
        msg = str(exc)
        if msg.startswith(f"{field} = "):
            msg = f"{option} = " + msg[len(field) + 3:]
        elif not msg.startswith(option):
            msg = f"{option}: {msg}"
        raise UsageError(msg) from None
