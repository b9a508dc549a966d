"""``python -m netc``: the ``netc`` command."""

import sys

from netc.cli import main

sys.exit(main())
