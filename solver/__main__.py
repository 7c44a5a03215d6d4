"""``python -m solver`` is ``imu-solve``."""

import sys

from .cli import main

# Guarded: the study's worker processes import this module again (multiprocessing's spawn).
if __name__ == "__main__":
    sys.exit(main())
