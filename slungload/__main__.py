"""``python -m slungload``: the ``slungload`` command."""

import sys

from slungload.cli.main import main

sys.exit(main())
