"""``python -m entrain`` is the ``entrain`` command."""

import sys

from entrain.scenarios.cli import main

sys.exit(main())
