"""``python -m slungload.cli``: the ``slungload`` command."""

import sys

from slungload.cli.main import main

sys.exit(main())
