"""``python -m solver`` is ``imu-solve``."""

import sys

from .cli import main

sys.exit(main())
