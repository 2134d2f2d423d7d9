"""``python -m slungload``: the ``slungload`` command (as ``python -m slungload.cli``)."""

import slungload.cli.__main__  # noqa: F401  (runs the command and exits)
