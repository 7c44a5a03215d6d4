"""``python -m explorer`` is ``imu-explorer``."""

import sys

from .cli import main

sys.exit(main())
