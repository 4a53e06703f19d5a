"""``python -m bubblerep`` runs the command line (what the Snakemake rules call)."""

import sys

from .cli import main

sys.exit(main())
