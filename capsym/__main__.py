"""``python -m capsym``: the same as the ``capsym`` command."""

import sys

from capsym.cli import main

sys.exit(main())
