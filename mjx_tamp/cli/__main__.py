"""`python -m mjx_tamp.cli` runs the command line (as the `mjx-tamp` script does)."""

import sys

from mjx_tamp.cli import main

sys.exit(main())
