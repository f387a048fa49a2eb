"""``python -m forkride.cli``: the command line (:func:`forkride.cli.main`)."""

import sys

from forkride.cli import main

sys.exit(main())
