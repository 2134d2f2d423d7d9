"""The ``slungload`` command: one module per subcommand; :func:`main` is the entry point."""

from slungload.cli.main import main

__all__ = ["main"]
