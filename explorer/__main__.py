"""``python -m explorer`` is ``imu-explorer``."""

import sys

from .app import main

sys.exit(main())
