"""``python -m wmds`` runs the command line."""

import sys

from wmds.cli import main

sys.exit(main())
