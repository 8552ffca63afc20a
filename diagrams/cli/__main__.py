"""``python -m incapability.diagrams.cli``: the same as ``incapability``."""

import sys

from incapability.diagrams.cli.launch import main

sys.exit(main())
