"""``python -m premo``: the same as the ``premo`` command."""

import sys

from premo.cli.main import main

sys.exit(main())
